"""Solver backends behind one signature, selected by name (the way qpsolvers does it).

Each backend lives in ``solvers/<name>_.py`` and is registered in :data:`SOLVERS`
below; it is imported only when used.  Every backend has the signature::

    backend(lcp: LCP, *, time_limit: float | None = None, **options) -> BackendResult
"""

from __future__ import annotations

import importlib
import inspect
import time

import numpy as np

from ..errors import ProblemError, SolverNotFoundError
from ._backend import BackendResult, FoundSolution, Status

__all__ = ["SOLVERS", "solve", "available_methods", "Status", "BackendResult", "FoundSolution"]

#: method name -> (module, function, one-line description)
SOLVERS: dict[str, tuple[str, str, str]] = {
    "enumerate": ("ncopt.solvers.enumerate_", "enumerate_",
                  "every complementary basis along a principal-pivot tree; exact, complete"),
    "milp": ("ncopt.solvers.milp_", "milp_",
             "homogenised mixed-integer program, certified branch and bound; complete"),
    "mpcc": ("ncopt.solvers.mpcc_", "mpcc_",
             "complementarity-constrained NLP (CasADi/IPOPT), Scholtes homotopy, "
             "multistart, exact polish; never complete"),
    "lemke": ("ncopt.solvers.lemke_", "lemke_",
              "Lemke's complementary pivoting, lexicographic; one solution, exact polish"),
}


def available_methods() -> tuple[str, ...]:
    return tuple(SOLVERS)


def _backend(method: str):
    if not isinstance(method, str) or method not in SOLVERS:
        raise SolverNotFoundError(
            f"method must be one of {', '.join(map(repr, SOLVERS))}, got {method!r}")
    module, name, _ = SOLVERS[method]
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise SolverNotFoundError(f"method {method!r} needs a package that is not "
                                  f"installed: {exc}") from exc
    return getattr(mod, name)


def _check_options(method: str, fn, options: dict) -> None:
    params = inspect.signature(fn).parameters
    allowed = [n for n, p in params.items() if p.kind is inspect.Parameter.KEYWORD_ONLY]
    for key in options:
        if key not in allowed:
            raise ProblemError(f"unknown option {key!r} for method {method!r}; "
                               f"it takes: {', '.join(allowed) or 'no options'}")


def solve(obj, method: str = "enumerate", **options):
    """Every solution of the fundamental problem (or of an LCP), by the chosen method.

    Parameters
    ----------
    obj : LCP, DefiningMapping or ContactProblem
        An LCP ``w = M z + q``; the paper's system (2.3) ``A1 x - A2 y = B``; or a
        contact problem from a scene (``scene.problem(...)``).
    method : str, optional
        A key of :data:`SOLVERS`; ``"enumerate"`` (the default) is exact and complete.
    **options
        Keyword options of the method (e.g. ``time_limit=`` seconds).

    Returns
    -------
    Solutions
        ``count`` (``math.inf`` for a continuum), ``complete``, ``degenerate``,
        ``solutions`` (each with ``z``, ``w`` and, for a ContactProblem,
        ``reactions`` and ``accelerations``), ``residual`` and ``time``.

    Examples
    --------
    >>> import ncopt
    >>> sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]))   # a fold: two solutions
    >>> sols.count, sols.complete
    (2, True)
    >>> [float(s.z[0]) for s in sols]
    [0.0, 1.0]

    References
    ----------
    Ivanov (2003), (2.3), (3.2) and Proposition 1.
    """
    from ..lcp import LCP, DefiningMapping
    from ..results import Solution, Solutions

    fn = _backend(method)
    _check_options(method, fn, options)

    if isinstance(obj, LCP):
        lcp, to_solution = obj, _lcp_solution(obj, Solution)
    elif isinstance(obj, DefiningMapping):
        lcp, to_solution = _mapping_form(obj, None, Solution)
    elif hasattr(obj, "mapping") and hasattr(obj, "physical"):
        if not obj.pair_contacts:
            return _linear_problem(obj, method, Solution, Solutions)
        lcp, to_solution = _mapping_form(obj.mapping(), obj, Solution)
    else:
        raise ProblemError("obj must be an LCP, a DefiningMapping or a ContactProblem, "
                           f"got {type(obj).__name__}")

    t0 = time.perf_counter()
    raw: BackendResult = fn(lcp, **options)
    elapsed = time.perf_counter() - t0
    sols = tuple(to_solution(f) for f in raw.solutions)
    return Solutions(problem=obj, lcp=lcp, method=method, status=raw.status, solutions=sols,
                     complete=raw.complete, degenerate=raw.degenerate, time=elapsed,
                     info=dict(raw.info))


def _linear_problem(prob, method, Solution, Solutions):
    """Every contact frictionless and bilateral: a linear system, one solution."""
    t0 = time.perf_counter()
    empty = np.zeros(0)
    phys = prob.physical(empty, empty)
    res = prob.residual(phys["reactions"], phys["gap_accelerations"], phys["accelerations"])
    sol = Solution(z=empty, w=empty, index=1, x=empty, y=empty, residual=res, **phys)
    return Solutions(problem=prob, lcp=None, method=method, status=Status.SOLVED,
                     solutions=(sol,), complete=True, degenerate=False,
                     time=time.perf_counter() - t0, info={"pairs": 0})


def _w_of(lcp, f: FoundSolution) -> np.ndarray:
    """``w = M z + q``, exactly (then rounded) when the method gave an exact z."""
    if f.exact_z is None:
        return lcp.M @ np.asarray(f.z, dtype=float) + lcp.q
    from ..exact import fmpq_of

    em, eq = lcp.exact
    z = [fmpq_of(v) for v in f.exact_z]
    nz = [j for j, v in enumerate(z) if v != 0]
    return np.array([float(eq[i] + sum((em.entries[i][j] * z[j] for j in nz), 0))
                     for i in range(lcp.k)]) + 0.0


def _lcp_solution(lcp, Solution):
    def make(f: FoundSolution):
        z = np.asarray(f.z, dtype=float) + 0.0
        w = _w_of(lcp, f)
        return Solution(z=z, w=w, index=f.index, exact=f.exact_z, degenerate=f.degenerate,
                        residual=lcp.residual(z, w))
    return make


def _mapping_form(dm, problem, Solution):
    swap = dm.nonsingular_swap()
    lcp = dm.pivoted_lcp(swap)

    def make(f: FoundSolution):
        zp = np.asarray(f.z, dtype=float) + 0.0
        x, y = dm.unswap(swap, zp, _w_of(lcp, f))
        residual = dm.residual(x, y)
        extra = {}
        if problem is not None:
            extra = problem.physical(x, y)
            residual = max(residual, problem.residual(extra["reactions"],
                                                      extra["gap_accelerations"],
                                                      extra["accelerations"]))
        return Solution(z=y, w=x, index=f.index, exact=f.exact_z if not swap else None,
                        degenerate=f.degenerate, x=x, y=y, residual=residual, **extra)
    return lcp, make
