"""Uniqueness of a found solution: a principal pivot transform and a proven quadratic.

The transform
-------------
Let ``(z*, w*)`` be a nondegenerate solution of ``w = M z + q`` (``z*_i + w*_i > 0``
for every i) with support a = {i : z*_i > 0} and b its complement.  The principal pivot
transform on a (Cottle, Pang, Stone, *The Linear Complementarity Problem* (1992),
sec. 2.3) swaps ``z_a <-> w_a``:

    M' = [[M_aa^-1, -M_aa^-1 M_ab], [M_ba M_aa^-1, M_bb - M_ba M_aa^-1 M_ab]],
    q' = (-M_aa^-1 q_a, q_b - M_ba M_aa^-1 q_a) = (z*_a, w*_b) > 0,

and the solutions of LCP(M', q') are those of LCP(M, q) with ``z_a, w_a`` exchanged;
``(z*, w*)`` becomes ``z' = 0``.  M' is computed in exact rational arithmetic
(python-flint), its float view beside it (:meth:`ncopt.LCP.exactly`).

The certificate
---------------
The quadratic (Q) of :mod:`._milp_quad` for the transformed data,
``z'^T A z' + g^T z' <= 0`` for every solution, with ``A = sym(G M') - R``, G with
nonpositive off-diagonal, R >= 0, and ``g = G q'``.  If A is positive definite and
``g > 0`` entrywise, every ``z' >= 0`` with ``z' != 0`` has ``z'^T A z' + g^T z' > 0``:
``z' = 0`` is the only solution, so ``(z*, w*)`` is the only solution of the original
problem.  The pair (G, R) is proposed by a semidefinite program solved in floats
(``max lambda`` subject to ``A - lambda I >= 0``, ``G q' >= 0``, the sign pattern and
``trace G = 1``; SCS through cvxpy) and then *proven*: :func:`._milp_quad.verify_quadratic`
bounds lambda_min(A) below for the exact M', and ``fl(g) - err_g > 0`` bounds the exact
g below.  A solution set with two or more points can never pass (the second point
would violate the proven strict inequality), and a degenerate solution is not tried.

References
----------
R. W. Cottle, J.-S. Pang, R. E. Stone, *The Linear Complementarity Problem* (1992),
sec. 2.3 (principal pivoting), 3.8 (copositivity and uniqueness for q >= 0);
B. O'Donoghue, E. Chu, N. Parikh, S. Boyd, "Conic optimization via operator splitting
and homogeneous self-dual embedding", JOTA 169 (2016) (SCS).
"""

from __future__ import annotations

import warnings

import numpy as np

from .._common.deadline import Deadline
from ._milp_data import prepare
from ._milp_quad import single_threaded_blas, verify_quadratic

__all__ = ["pivot_transform", "propose_certificate", "prove_unique"]


def pivot_transform(lcp, support):
    """The exact principal pivot transform of ``lcp`` on ``support`` as an LCP with
    exact data (:meth:`ncopt.LCP.exactly`), or None when ``M_aa`` is singular."""
    import flint

    from ..lcp.data import LCP
    from ..lcp.exact import ExactMatrix, fmpq_of, to_float

    em, eq = lcp.exact
    k = lcp.k
    a = [int(i) for i in support]
    in_a = set(a)
    b = [i for i in range(k) if i not in in_a]
    E = em.entries
    q = [fmpq_of(v) for v in eq]
    M = [[fmpq_of(v) for v in row] for row in E]
    out = [[flint.fmpq(0)] * k for _ in range(k)]
    qp = list(q)
    if a:
        na = len(a)
        Maa = flint.fmpq_mat(na, na, [M[i][j] for i in a for j in a])
        try:
            Ai = Maa.inv()
        except ZeroDivisionError:
            return None
        Mab = flint.fmpq_mat(na, len(b), [M[i][j] for i in a for j in b])
        Mba = flint.fmpq_mat(len(b), na, [M[i][j] for i in b for j in a])
        qa = flint.fmpq_mat(na, 1, [q[i] for i in a])
        T = Mba * Ai
        blocks = (Ai, -(Ai * Mab), T, T * Mab)
        qpa, qtb = -(Ai * qa), T * qa
        for r, i in enumerate(a):
            qp[i] = qpa[r, 0]
            for c, j in enumerate(a):
                out[i][j] = blocks[0][r, c]
            for c, j in enumerate(b):
                out[i][j] = blocks[1][r, c]
        for r, i in enumerate(b):
            qp[i] = q[i] - qtb[r, 0]
            for c, j in enumerate(a):
                out[i][j] = blocks[2][r, c]
            for c, j in enumerate(b):
                out[i][j] = M[i][j] - blocks[3][r, c]
    else:
        out = M
    exact = flint.fmpq_mat(k, k, [v for row in out for v in row])
    Mf = np.array([[to_float(v) for v in row] for row in out], dtype=float)
    qf = np.array([to_float(v) for v in qp], dtype=float)
    return LCP.exactly(Mf, qf, exact_M=ExactMatrix.from_fmpq_mat(exact), exact_q=qp)


def propose_certificate(M: np.ndarray, q: np.ndarray, time_limit: float | None = None):
    """``(G, R)`` in floats from the SDP of the module (a proposal; None on failure).

    Returned for the data ``(M, q)`` themselves: the SDP is solved for ``M / max|M|``
    and R is scaled back.  Every ``g_i = (G q)_i`` is lifted to at least ``1e-9 q_i``
    by raising ``G_ii`` (q > 0), so the rounding of the SDP's constraint ``G q >= 0``
    does not leave a negative entry.
    """
    import cvxpy as cp

    k = len(q)
    sc = float(np.abs(M).max())
    if not sc > 0.0 or not np.all(q > 0.0):
        return None
    Ms = M / sc
    G = cp.Variable((k, k))
    R = cp.Variable((k, k), symmetric=True)
    lam = cp.Variable()
    off = ~np.eye(k, dtype=bool)
    A = 0.5 * (G @ Ms + Ms.T @ G.T) - R
    cons = [A - lam * np.eye(k) >> 0, cp.multiply(off, G) <= 0, R >= 0, cp.diag(R) == 0,
            G @ q >= 0, cp.trace(G) == 1]
    opts = {} if time_limit is None else {"time_limit_secs": max(float(time_limit), 0.1)}
    try:
        with warnings.catch_warnings():
            # an inaccurate SCS answer is only a proposal like any other: the proof decides
            warnings.simplefilter("ignore")
            cp.Problem(cp.Maximize(lam), cons).solve(solver=cp.SCS, **opts)
    except (cp.error.SolverError, ValueError):
        return None
    if G.value is None or R.value is None or lam.value is None or not lam.value > 0:
        return None
    Gv = np.asarray(G.value, dtype=float)
    d = np.diag(Gv).copy()
    Gv = np.minimum(Gv, 0.0)
    np.fill_diagonal(Gv, d)
    Rv = np.maximum(0.5 * (R.value + R.value.T), 0.0)
    np.fill_diagonal(Rv, 0.0)
    g = Gv @ q
    idx = np.arange(k)
    Gv[idx, idx] += np.maximum(1e-9 * q - g, 0.0) / q + 1e-9
    return Gv, Rv * sc


def prove_unique(lcp, support, deadline: Deadline | None = None, G=None, R=None) -> dict:
    """Try to prove that the nondegenerate solution with ``support`` is the only one.

    Returns a dict with ``"proven"`` (bool) and ``"reason"``; proven only when the
    certificate passes the checks of the module for the exact data.  ``G, R`` given:
    that certificate (for the transformed data) is checked instead of solving the SDP,
    whose own certificate is for the transformed data equilibrated by powers of two
    (:func:`._milp_data.prepare`: the same solutions, scaled, so the same proof).
    """
    deadline = deadline if deadline is not None else Deadline.none()
    pt = pivot_transform(lcp, support)
    if pt is None:
        return {"proven": False, "reason": "singular pivot block"}
    em, eq = pt.exact
    if not all(v > 0 for v in eq):
        return {"proven": False, "reason": "degenerate solution (q' has a zero)"}
    # the SDP's own certificate is for the power-of-two equilibrated data (the same
    # solutions, scaled): unscaled, an M' mixing 2^200 and 2^-200 blocks (a pivot of data
    # scaled so) makes SCS take a minute and fail; a given (G, R) is for M' itself
    data = prepare(pt, equilibrate=G is None)
    if G is None:
        got = propose_certificate(data.M, data.q, deadline.remaining())
        if got is None:
            return {"proven": False, "reason": "the SDP found no certificate"}
        G, R = got
    with single_threaded_blas():
        quad = verify_quadratic(data, G, R)
    if quad is None:
        return {"proven": False, "reason": "A not proven positive definite"}
    if not np.all(quad.g - quad.err_g > 0.0):
        return {"proven": False, "reason": "g > 0 not proven"}
    return {"proven": True, "reason": "principal pivot transform and a proven quadratic",
            "mu": quad.mu}
