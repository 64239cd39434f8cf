"""The compiled inner loops, one namespace: power-of-two scaling, Lemke's pivots, verified
solves -- and which copy (plain Python or numba) a caller runs.

The kernels live in four modules, each loaded plain and compiled (:mod:`._jitting`):
:mod:`._kernels_scale` (equilibration), :mod:`._kernels_verify` (signs of the solution
of one pattern proven in floats: Rump's verification with Dot2 residuals),
:mod:`._kernels_final` (the same verification for Lemke's final basis, read in place
from the tableau) and :mod:`._kernels_lemke` (the condensed tableau's pivots and the
one-call fast path).
This module, loaded the same two ways (plain as ``_kernels``, compiled as
``_kernels_compiled``), gathers the copies of its own kind, so ``pick(k).scale_data``
and ``compiled().lemke_fast`` name one kernel of one kind.
"""

from __future__ import annotations

import numpy as np

from ._jitting import is_twin, sibling, twin_of

#: The kernels callers use (through :func:`pick`).
KERNELS = ("equilibrate_exponents", "scale_data", "ldexp", "verify_system",
           "verify_pattern", "verify_final_pattern", "verify_mapping", "basis_sign",
           "lcp_residual", "lemke_tableau", "lemke_state", "lemke_start", "lemke_run",
           "lemke_solution", "lemke_fast", "lemke_fast_work",
           "lemke_fallback", "work_size")

__all__ = ["COMPILED", "COMPILE_FROM", "pick", "compiled", "twin_of", *KERNELS,
           "LEMKE_CONTINUE", "LEMKE_SOLUTION", "LEMKE_RAY", "LEMKE_MAX_PIVOTS",
           "LEMKE_NONFINITE"]

_TWIN = "ncopt.solvers._kernels_compiled"
#: Whether this copy of the kernels is compiled.
COMPILED = is_twin(__name__)

_scale = sibling(__name__, __file__, "ncopt.solvers._kernels_scale")
_verify = sibling(__name__, __file__, "ncopt.solvers._kernels_verify")
_lemke = sibling(__name__, __file__, "ncopt.solvers._kernels_lemke")

LEMKE_CONTINUE, LEMKE_SOLUTION, LEMKE_RAY, LEMKE_MAX_PIVOTS, LEMKE_NONFINITE = (
    _lemke.LEMKE_CONTINUE, _lemke.LEMKE_SOLUTION, _lemke.LEMKE_RAY,
    _lemke.LEMKE_MAX_PIVOTS, _lemke.LEMKE_NONFINITE)

# -- which copy to run ---------------------------------------------------------------------
#: Problems with at least this many pairs run the compiled twin; smaller ones run plain
#: Python unless the twin is already loaded in this process.
COMPILE_FROM = 12
#: ``NCOPT_KERNELS=python`` or ``compiled`` forces one copy (tests, benchmarks).
_FORCE = __import__("os").environ.get("NCOPT_KERNELS", "auto")


def _twin():
    return twin_of(_TWIN, __file__)


def _quiet(fn):
    """Plain-Python kernels compute with numpy scalars, which warn on overflow where the
    compiled ones do not; overflow is decided by the callers, never a warning."""
    import functools

    @functools.wraps(fn)
    def run(*args):
        with np.errstate(all="ignore"):
            return fn(*args)
    return run


for _name in KERNELS:
    _fn = next(getattr(m, _name) for m in (_scale, _verify, _lemke) if hasattr(m, _name))
    globals()[_name] = _fn if COMPILED else _quiet(_fn)


def pick(k: int):
    """The kernels for a problem with k pairs: this module (plain Python) or its
    compiled twin (numba) -- for k >= :data:`COMPILE_FROM`, or once the twin is loaded."""
    import sys

    if _FORCE == "python" or COMPILED:
        return sys.modules[__name__]
    if _FORCE == "compiled" or k >= COMPILE_FROM or _TWIN in sys.modules:
        return _twin() or sys.modules[__name__]
    return sys.modules[__name__]


def compiled():
    """The compiled twin for every size (plain Python only under ``NCOPT_KERNELS=python``
    or without numba): Lemke's method, whose plain-Python path is 10-100x slower from
    k = 5 on.  Its first use in a process costs numba's import and the loading of the
    cached machine code (about a second; compiling, once per installation, more)."""
    import sys

    if _FORCE == "python" or COMPILED:
        return sys.modules[__name__]
    mod = sys.modules.get(_TWIN)
    return mod if mod is not None else (_twin() or sys.modules[__name__])

