"""ncopt: every solution of the fundamental problem of dynamics with Coulomb friction.

At an instant of sliding motion with k bilateral or unilateral contacts, the
accelerations and contact reactions solve a linear complementarity problem that can
have no solution, one, or several (Painleve's paradoxes).  ncopt finds every
solution and proves the list complete, certifies the principal-minor criterion,
classifies the singularity and finds the loads that break uniqueness.

Nothing heavy is imported here: CasADi, cvxpy, flint and matplotlib load on first use.

References
----------
A. P. Ivanov, "Singularities in the dynamics of systems with non-ideal constraints",
J. Appl. Math. Mech. 67 (2003).
"""

from .analysis.adversary import (
    AdversarialLoad,
    AdversarialLoads,
    ConeEvidence,
    LoadFamily,
    NoSolutionCertificate,
    adversarial_loads,
)
from .analysis.certificates import (
    BlockCertificate,
    Certificate,
    PhysicalSpectrum,
    Witness,
    WitnessSolution,
    certify,
)
from .analysis.certificates import Method as CertificateMethod
from .analysis.load_bands import LoadBands, load_bands
from .analysis.singularities import Sector, Singularity, classify
from .analysis.thresholds import Threshold, Thresholds, thresholds
from .errors import (
    NcoptError,
    OptionError,
    ProblemError,
    SceneError,
    SolverError,
    SolverNotFoundError,
)
from .lcp.data import LCP, DefiningMapping
from .lcp.view import Criterion, ProblemView, as_problem
from .mechanics import (
    Contact,
    ContactProblem,
    FrameContact,
    FrictionLaw,
    Parameters,
    Scene,
    load_scene,
)
from .solvers import MethodInfo, MethodVariant, available_methods, method_info, solve
from .solvers.pieces import Component, Piece
from .solvers.results import Physics, Solution, Solutions, Status
from .studies.sweeps import sweep

__version__ = "0.1.0"


def __getattr__(name: str):
    # ``ncopt.plot`` (figures, needs matplotlib) is loaded on first use, not by ``import ncopt``
    if name == "plot":
        import importlib

        return importlib.import_module(".studies.plot", __name__)
    raise AttributeError(f"module 'ncopt' has no attribute {name!r}")

__all__ = [
    "LCP",
    "DefiningMapping",
    "Scene",
    "Contact",
    "FrameContact",
    "FrictionLaw",
    "load_bands",
    "LoadBands",
    "Parameters",
    "ContactProblem",
    "load_scene",
    "solve",
    "sweep",
    "available_methods",
    "method_info",
    "MethodInfo",
    "MethodVariant",
    "as_problem",
    "ProblemView",
    "Criterion",
    "certify",
    "thresholds",
    "Threshold",
    "Thresholds",
    "Certificate",
    "Witness",
    "WitnessSolution",
    "BlockCertificate",
    "PhysicalSpectrum",
    "CertificateMethod",
    "Solution",
    "Solutions",
    "Physics",
    "Status",
    "Piece",
    "Component",
    "classify",
    "Singularity",
    "Sector",
    "adversarial_loads",
    "AdversarialLoads",
    "AdversarialLoad",
    "LoadFamily",
    "NoSolutionCertificate",
    "ConeEvidence",
    "NcoptError",
    "OptionError",
    "ProblemError",
    "SceneError",
    "SolverError",
    "SolverNotFoundError",
]
