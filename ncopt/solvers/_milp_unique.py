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

When the optimum of the SDP is small, SCS's answer (accurate to about 1e-4 relative)
can miss the cone: at k = 100 (seed 1 of the benchmark) ``lambda_min(A) = -1.7e-5``
against a best margin near 1e-6.  :func:`polish_certificate` then repairs it with the
projected-gradient ascent of :func:`._milp_quad.find_quadratic` started from SCS's
(G, R), with a first smoothing of the size of the defect and ``G q' >= 1e-9 q'`` kept at
every step (each row projected onto the sign pattern and that half-space), so the
polished pair meets the sign pattern and ``g > 0`` by construction and only has to
pass the same proof.  The polish changes the proposal, never the proof.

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
from ._milp_quad import find_quadratic, single_threaded_blas, verify_quadratic

__all__ = ["pivot_transform", "polish_certificate", "propose_certificate", "prove_unique"]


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


def polish_certificate(M: np.ndarray, q: np.ndarray, G: np.ndarray, R: np.ndarray,
                       deadline: Deadline | None = None, max_iter: int = 1000):
    """``(G, R)`` repaired from a proposal that misses the cone (see the module): the
    ascent of :func:`._milp_quad.find_quadratic` from ``(G, R) / ||G||_F`` with
    ``G q >= 1e-9 q`` kept (q > 0), first smoothing ``|lambda_min(A)|`` (at least 1e-9
    of the spread of A's eigenvalues).  Still a proposal: :func:`prove_unique` proves
    it or refuses it.  None when the ascent finds no positive lambda_min."""
    M = np.asarray(M, dtype=float)
    q = np.asarray(q, dtype=float)
    n = float(np.linalg.norm(G))
    if not (n > 0.0 and np.isfinite(n) and np.all(q > 0.0)):
        return None
    G, R = np.asarray(G, dtype=float) / n, np.asarray(R, dtype=float) / n
    with single_threaded_blas():
        lam = np.linalg.eigvalsh(0.5 * (G @ M + M.T @ G.T) - R)
    mu = max(abs(float(lam[0])), 1e-9 * float(lam[-1] - lam[0]))
    if not mu > 0.0:
        return None
    Gp, Rp, lam_min = find_quadratic(M, deadline, max_iter=max_iter, start=(G, R), mu=mu, q=q)
    return (Gp, Rp) if lam_min > 0.0 else None


def _check(data, G, R):
    """(proven?, reason, mu) of a certificate for the transformed data."""
    with single_threaded_blas():
        quad = verify_quadratic(data, G, R)
    if quad is None:
        return False, "A not proven positive definite", None
    if not np.all(quad.g - quad.err_g > 0.0):
        return False, "g > 0 not proven", None
    return True, "principal pivot transform and a proven quadratic", quad.mu


def prove_unique(lcp, support, deadline: Deadline | None = None, G=None, R=None,
                 polish: bool = True) -> dict:
    """Try to prove that the nondegenerate solution with ``support`` is the only one.

    Returns a dict with ``"proven"`` (bool) and ``"reason"``; proven only when the
    certificate passes the checks of the module for the exact data.  ``G, R`` given:
    that certificate (for the transformed data) is checked instead of solving the SDP,
    whose own certificate is for the transformed data equilibrated by powers of two
    (:func:`._milp_data.prepare`: the same solutions, scaled, so the same proof).
    A certificate that fails is polished (:func:`polish_certificate`; ``polish=False``:
    not) and the polished one checked the same way (``"polished": True``, and the
    first failure in ``"unpolished"``).  SCS is given 75% of the time (it overruns by its
    set-up, about 2.5 s at k = 100), the polish the rest.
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
        left = deadline.remaining()
        got = propose_certificate(data.M, data.q, None if left is None else 0.75 * left)
        if got is None:
            return {"proven": False, "reason": "the SDP found no certificate"}
        G, R = got
    ok, reason, mu = _check(data, G, R)
    if ok or not polish:
        return {"proven": ok, "reason": reason, "mu": mu} if ok else {"proven": False,
                                                                      "reason": reason}
    first = reason
    got = polish_certificate(data.M, data.q, G, R, deadline)
    if got is None:
        return {"proven": False, "reason": f"{first}; the polish found no certificate",
                "unpolished": first}
    ok, reason, mu = _check(data, *got)
    out = {"proven": ok, "reason": reason if ok else f"{first}; polished: {reason}",
           "polished": True, "unpolished": first}
    if ok:
        out["mu"] = mu
    return out
