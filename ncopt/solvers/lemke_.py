"""Lemke's complementary pivoting: one solution, the baseline users know.

The augmented system ``w - M z - d z0 = q`` (covering vector d = 1 after
equilibration) starts from the basis of all w with z0 just large enough to make every
w nonnegative, and then pivots complementarily: the variable that enters is the
complement of the one that left, until z0 leaves (a solution) or the entering column
has no positive entry (*secondary ray*: the method stops without a solution; for a
copositive-plus M this even proves that none exists, which this backend does not
claim).

Ties in the ratio test are broken lexicographically: rows are compared as the vectors
``(q~_i, (B^-1)_i) / a_i``, which are never equal for two rows, so no basis repeats and
the method cannot cycle on degenerate problems.  Float ratios closer than ``pivot_tol``
(relative) count as ties.

The float pivoting only proposes the final basis; the solution reported is that
basis's solution computed and checked in exact arithmetic
(:func:`ncopt.solvers._exactcheck.polish`).  If no nearby active set verifies, the float
point is reported with ``exact_z=None`` and ``info["inaccurate"] = True``.

References
----------
C. E. Lemke, "Bimatrix equilibrium points and mathematical programming", Management
Sci. 11 (1965); R. W. Cottle, J.-S. Pang, R. E. Stone, *The Linear Complementarity
Problem* (1992), sections 4.4 (Lemke's method) and 4.9 (lexicographic degeneracy
resolution).
"""

from __future__ import annotations

import time

import numpy as np

from ..errors import ProblemError
from ..lcp import LCP
from ._backend import BackendResult, FoundSolution, Status
from ._exactcheck import equilibrate as _equilibrate
from ._exactcheck import found_solution, polish

__all__ = ["lemke_"]


def lemke_(lcp: LCP, *, time_limit: float | None = None, pivot_tol: float = 1e-12,
           max_pivots: int | None = None, equilibrate: bool = True) -> BackendResult:
    """One solution of ``w = M z + q`` by Lemke's method with lexicographic pivoting.

    Parameters
    ----------
    lcp : LCP
    time_limit : float, optional
        Seconds; checked every pivot.
    pivot_tol : float, optional
        Smallest pivot accepted, relative to the largest entry of the entering column,
        and the relative tolerance under which ratios tie (default 1e-12, between 1e-15
        and 1e-3).
    max_pivots : int, optional
        Default ``50 k + 1000``.
    equilibrate : bool, optional
        Power-of-two row and column scaling first (default True).

    Returns
    -------
    BackendResult
        ``Status.SOLVED`` with one solution (``complete=False``); ``Status.FAILED``
        on a secondary ray (``info["termination"] == "ray"``); ``Status.LIMIT_REACHED``
        when ``max_pivots`` or ``time_limit`` stops it.  ``info``: ``pivots``,
        ``verified`` (the solution was confirmed exactly), ``inaccurate`` and ``raw_z``
        (the float point before polishing).

    Examples
    --------
    >>> import ncopt
    >>> sols = ncopt.solve(ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0]), method="lemke")
    >>> [float(v) for v in sols[0].z], sols.complete
    ([1.3333333333333333, 2.3333333333333335], False)
    """
    if not isinstance(pivot_tol, int | float) or not 1e-15 <= pivot_tol <= 1e-3:
        raise ProblemError(f"pivot_tol must be a number in [1e-15, 1e-3], got {pivot_tol!r}")
    k = lcp.k
    if max_pivots is None:
        max_pivots = 50 * k + 1000
    if isinstance(max_pivots, bool) or not isinstance(max_pivots, int) or max_pivots < 1:
        raise ProblemError(f"max_pivots must be a positive integer, got {max_pivots!r}")
    deadline = None if time_limit is None else time.perf_counter() + float(time_limit)
    M, q = np.asarray(lcp.M, dtype=float), np.asarray(lcp.q, dtype=float)
    if equilibrate:
        Ms, qs, _, c, ct = _equilibrate(M, q)
    else:
        Ms, qs, c, ct = M, q, np.ones(k), 1.0
    termination, zs, pivots = _pivot(Ms, qs, float(pivot_tol), max_pivots, deadline)
    info = {"pivots": pivots, "termination": termination}
    if termination == "ray":
        info["message"] = ("secondary ray: Lemke's method stopped without a solution (the "
                           "LCP may have none; for a copositive-plus M it has none)")
        return BackendResult(Status.FAILED, (), complete=False, degenerate=False, info=info)
    if termination != "solution":
        return BackendResult(Status.LIMIT_REACHED, (), complete=False, degenerate=False,
                             info=info)
    z = c * zs / ct  # back to the unscaled variables
    info["raw_z"] = (z,)
    piece = polish(lcp, z)
    if piece is not None:
        info.update(verified=True, inaccurate=False)
        f = found_solution(piece)
        status = Status.CONTINUUM if piece.kind == "continuum" else Status.SOLVED
        return BackendResult(status, (f,), complete=False,
                             degenerate=f.degenerate or piece.index == 0,
                             continuum=piece.kind == "continuum", info=info)
    info.update(verified=False, inaccurate=True,
                message="the final basis did not verify in exact arithmetic; the float "
                        "point is reported as is")
    return BackendResult(Status.SOLVED, (FoundSolution(z=z, degenerate=True),), complete=False,
                         degenerate=True, info=info)


def _lexmin(rows: np.ndarray, keys: np.ndarray, tol: float, prefer: int | None) -> int:
    """The row of ``keys`` (one per candidate) that is lexicographically smallest,
    ties within ``tol`` (relative) passed to the next column; ``prefer`` wins a tie
    on the first column."""
    cand = np.arange(len(rows))
    for col in range(keys.shape[1]):
        v = keys[cand, col]
        m = v.min()
        cand = cand[v <= m + tol * max(1.0, abs(m))]
        if col == 0 and prefer is not None and prefer in rows[cand]:
            return int(prefer)
        if len(cand) == 1:
            break
    return int(rows[cand[0]])


def _pivot(M: np.ndarray, q: np.ndarray, tol: float, max_pivots: int, deadline):
    """Lemke's method on the dense tableau ``[I | -M | -d | q]`` (d = 1).

    Variables 0..k-1 are w, k..2k-1 are z, 2k is z0.  Returns
    ``(termination, z, pivots)``, termination one of "solution", "ray", "max_pivots",
    "time_limit".
    """
    k = M.shape[0]
    if np.all(q >= 0):
        return "solution", np.zeros(k), 0
    T = np.hstack([np.eye(k), -M, -np.ones((k, 1)), q[:, None]])
    basis = np.arange(k)  # w basic
    z0 = 2 * k

    def do_pivot(row: int, col: int) -> None:
        T[row] /= T[row, col]
        others = np.arange(k) != row
        T[others] -= np.outer(T[others, col], T[row])
        basis[row] = col

    # First pivot: z0 enters where q_i / d_i is most negative (lexicographically).
    rows = np.arange(k)
    keys = np.hstack([q[:, None], np.eye(k)])  # (q_i, e_i) / d_i with d = 1
    leave = _lexmin(rows, keys, tol, None)
    do_pivot(leave, z0)
    entering = leave + k  # complement of the w that left
    pivots = 1
    while True:
        if pivots >= max_pivots:
            return "max_pivots", None, pivots
        if deadline is not None and time.perf_counter() > deadline:
            return "time_limit", None, pivots
        a = T[:, entering]
        amax = float(np.abs(a).max())
        rows = np.flatnonzero(a > tol * max(amax, 1e-300))
        if rows.size == 0:
            return "ray", None, pivots
        keys = np.hstack([T[rows, -1:], T[rows, :k]]) / a[rows, None]
        z0_row = int(np.flatnonzero(basis == z0)[0])
        leave = _lexmin(rows, keys, tol, z0_row if z0_row in rows else None)
        left = int(basis[leave])
        do_pivot(leave, entering)
        pivots += 1
        if left == z0:
            z = np.zeros(k)
            for i, v in enumerate(basis):
                if k <= v < 2 * k:
                    z[v - k] = max(T[i, -1], 0.0)
            return "solution", z, pivots
        entering = left + k if left < k else left - k
