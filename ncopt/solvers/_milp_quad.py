"""A convex quadratic inequality that every solution satisfies, and the cuts it proves.

The inequality
--------------
For a solution of ``w = M z + q`` (the MILP's scaled data, :mod:`._milp_data`), every
product ``z_i w_j`` (i != j) and ``z_i z_j`` is >= 0 and ``z_i w_i = 0``.  So for any G
with ``G_ij <= 0`` off the diagonal (any diagonal) and any symmetric R >= 0,

    z^T G w - z^T R z = sum_{i != j} G_ij z_i w_j - z^T R z <= 0,

and with ``w = M z + q`` this reads

    f(z) = z^T A z + g^T z <= 0,     A = sym(G M) - R,   g = G q.              (Q)

When A is positive definite, (Q) is an ellipsoid holding every solution: a node of the
branch and bound whose LP polytope misses it holds none.  (Q) is a Lagrangian (S-lemma)
aggregate of the products of the complementarity constraints -- the certificate that
the doubly nonnegative (Shor) relaxation of the LCP is bounded.

Finding G and R
---------------
``max lambda_min(sym(G M) - R)`` over ``||G||_F <= 1``, ``G_ij <= 0``, ``R >= 0`` is a
semidefinite program; an interior-point solver needs minutes at k = 60 (its Schur
complement is k^2/2 square).  :func:`find_quadratic` runs an accelerated projected
gradient on the soft-min ``-mu log sum exp(-lambda_i / mu)`` of the eigenvalues (one
``k x k`` eigendecomposition per step) with mu halved as it goes.  Its output is only a
proposal: :func:`verify_quadratic` proves it.

What is proven
--------------
:func:`verify_quadratic` bounds ``|fl(A) - A_exact|`` entrywise (every rounding of the
products ``G M``, and the data's own rounding when the scaled floats are not the exact
data), factors ``fl(A) - s I = L L^T`` in floats, bounds the residual
``fl(A) - s I - L L^T`` with the rounding of ``L L^T``, and concludes
``lambda_min(A_exact) >= mu = s - ||residual|| - ||fl(A) - A_exact|| > 0`` (for a
symmetric E, ``||E||_2 <= ||E||_inf``).  A tampered or indefinite A fails here.

Cuts
----
f is convex, so at any point z0, for every solution z,

    f(z) = f(z0) + c^T (z - z0) + (z - z0)^T A (z - z0),   c = 2 A z0 + g,

and f(z) <= 0 gives ``c^T z <= z0^T A z0 - mu |z - z0|^2``.  The float row
``c~ = fl(c)`` differs from the exact c by at most ``dc`` (bounded entrywise), so for
z >= 0, ``c~^T z <= z0^T A z0 + dc^T z0 + |dc| |z - z0| - mu |z - z0|^2 <=
z0^T A z0 + dc^T z0 + |dc|^2 / (4 mu)``: :meth:`Quadratic.cut` returns ``(c~, beta)``
with beta that bound (and the rounding of ``z0^T A z0``) rounded up.  The pair of floats
is an exact linear inequality valid for every solution of the exact data; the node LP
takes it as one more row, and its Farkas certificates then carry a multiplier on it
(:mod:`._milp_lp`).

The node test
-------------
:meth:`Quadratic.node_minimum` minimises f over a node's polytope (a least-distance
problem after ``u = L^T (z - centre)``, solved by NNLS; Lawson and Hanson, ch. 23).  A
positive minimum means the node holds no solution; the tangent cut at the minimiser
proves it (the LP with that row is infeasible).  The float minimiser only proposes the
cut: the proof is the cut's validity and the LP's checked Farkas certificate.

References
----------
A. Ben-Tal, A. Nemirovski, *Lectures on Modern Convex Optimization* (2001), 4.3
(S-lemma, Lagrangian relaxation of quadratic constraints); Y. Nesterov, "Smooth
minimization of non-smooth functions", Math. Prog. 103 (2005) (smoothing of
lambda_min); S. M. Rump, "Verification of positive definiteness", BIT 46 (2006);
C. L. Lawson, R. J. Hanson, *Solving Least Squares Problems* (1974), ch. 23 (LDP by NNLS);
J. E. Kelley, "The cutting-plane method for solving convex programs", J. SIAM 8 (1960).
"""

from __future__ import annotations

import contextlib
import ctypes
import math
from dataclasses import dataclass

import numpy as np

from .._common.deadline import Deadline
from ._milp_data import ETA, MilpData

__all__ = ["Quadratic", "find_quadratic", "verify_quadratic"]

_EPS = np.finfo(float).eps
_U = _EPS / 2


# -- BLAS threads --------------------------------------------------------------------------
def _openblas_local():
    """numpy's OpenBLAS ``openblas_set_num_threads_local`` (None when not found)."""
    import os
    from pathlib import Path

    try:
        # the copy numpy has loaded already (RTLD_NOLOAD: never a second one)
        libs = Path(np.__file__).resolve().parent.parent / "numpy.libs"
        mode = getattr(os, "RTLD_NOLOAD", 0) | getattr(os, "RTLD_LAZY", 1)
        for path in sorted(libs.glob("libscipy_openblas*.so*")):
            lib = ctypes.CDLL(str(path), mode=mode)
            fn = getattr(lib, "openblas_set_num_threads_local", None)
            if fn is not None:
                fn.restype = ctypes.c_int
                fn.argtypes = [ctypes.c_int]
                return fn
    except (OSError, ImportError, AttributeError):  # pragma: no cover - other builds
        return None
    return None


_SET_LOCAL = None
_LOOKED = False


@contextlib.contextmanager
def single_threaded_blas():
    """numpy's BLAS on one thread here (restored after).

    A k x k eigendecomposition on several OpenBLAS threads of a busy machine is 30 to 80
    times slower than on one (measured: 45 ms against 1.3 ms at k = 60) -- the threads
    wait for cores.  The thread-local setting leaves every other thread alone.
    """
    global _SET_LOCAL, _LOOKED
    if not _LOOKED:
        _SET_LOCAL, _LOOKED = _openblas_local(), True
    fn = _SET_LOCAL
    if fn is None:  # pragma: no cover
        yield
        return
    old = fn(1)
    try:
        yield
    finally:
        fn(max(int(old), 1))


# -- finding G and R -----------------------------------------------------------------------
#: gradient step ``_STEP mu / lip`` of :func:`find_quadratic` (lip bounds ``||M||_2^2``-ish:
#: the soft-min's gradient is ``lip / mu``-Lipschitz, and the accelerated method with
#: restarts tolerates a long step; measured at k = 28 to 60: 128 with mu halved every 75
#: steps reaches lambda_min within 10% of the 64 / 150 schedule in half the steps)
_STEP = 128.0
#: :func:`find_quadratic` stops once a positive lambda_min gains less than this factor
#: over ``2 halve_every`` steps
_STOP_GAIN = 1.05


def _floor_rows(G: np.ndarray, q: np.ndarray, floor: np.ndarray) -> np.ndarray:
    """The nearest matrix (Frobenius) to G with a nonpositive off-diagonal and
    ``G q >= floor`` (q > 0), row by row.

    Row i's projection is ``x(tau) = P(G_i + tau q)`` (P clips the off-diagonal at 0) with
    the least ``tau >= 0`` such that ``x(tau) q >= floor_i``: the KKT conditions of the
    projection onto a box intersected with one half-space.  ``x(tau) q`` increases (the
    diagonal alone gives slope ``q_i^2``), so tau is found by bisection on
    ``[0, (floor_i - x(0) q) / q_i^2]``, where the upper end is feasible.
    """
    k = q.size
    off = ~np.eye(k, dtype=bool)

    def at(tau):
        X = G + tau[:, None] * q[None, :]
        return np.where(off, np.minimum(X, 0.0), X)

    X = at(np.zeros(k))
    short = X @ q < floor
    if not short.any():
        return X
    lo = np.zeros(k)
    hi = np.where(short, (floor - X @ q) / (q * q), 0.0)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        ok = at(mid) @ q >= floor
        hi = np.where(ok, mid, hi)
        lo = np.where(ok, lo, mid)
    return at(hi)


def _project(G: np.ndarray, R: np.ndarray, q: np.ndarray | None = None):
    if q is None:
        d = np.diag(G).copy()
        G = np.minimum(G, 0.0)
        np.fill_diagonal(G, d)
    else:
        G = _floor_rows(G, q, 1e-9 * q)
    n = float(np.linalg.norm(G))
    if n > 1.0:
        G = G / n  # G q >= 1e-9 q / n stays >= 0
    R = np.maximum(0.5 * (R + R.T), 0.0)
    np.fill_diagonal(R, 0.0)
    return G, R


def find_quadratic(M: np.ndarray, deadline: Deadline | None = None, max_iter: int = 2000,
                   halve_every: int = 75, *, start=None, mu: float | None = None,
                   q: np.ndarray | None = None):
    """``(G, R, lambda_min)`` from the smoothed eigenvalue maximisation (see the module),
    the best iterate found; lambda_min <= 0 means no ellipsoid was found.

    Accelerated projected gradient ascent (FISTA with adaptive restart) on
    ``F_mu(G, R) = -mu log sum_i exp(-lambda_i(A) / mu)``, whose gradient is
    ``(W M^T, -W)`` with W the soft-min eigenprojector; mu is halved every
    ``halve_every`` steps.  It stops when lambda_min has been positive and has gained
    less than 5% over the last ``2 halve_every`` steps, when (started from scratch) it
    is still negative and has gained less than a tenth of its size over them, at
    ``max_iter``, or at the deadline.

    ``start=(G, R)`` starts from another proposal (scaled to ``||G||_F <= 1``; a polish
    of an SDP solver's answer), ``mu`` sets the first smoothing (default
    ``0.1 max |lambda(sym M)| / sqrt(k)``), and ``q`` (> 0) keeps ``G q >= 1e-9 q`` at
    every iterate (the uniqueness proof's ``g > 0``, :mod:`._milp_unique`).
    """
    deadline = deadline if deadline is not None else Deadline.none()
    M = np.asarray(M, dtype=float)
    k = M.shape[0]
    if start is None:
        G, R = np.eye(k) / math.sqrt(k), np.zeros((k, k))
    else:
        G, R = (np.array(v, dtype=float) for v in start)
    if q is not None:
        q = np.asarray(q, dtype=float)
    G, R = _project(G, R, q)
    lip = (float(np.linalg.norm(M, 2)) + 1.0) ** 2
    with single_threaded_blas():
        if mu is None:
            lam0 = np.linalg.eigvalsh(0.5 * (M + M.T))
            mu = 0.1 * float(np.abs(lam0).max()) / math.sqrt(k)
        if not mu > 0.0:
            return G, R, -math.inf
        Gy, Ry, t, F_prev = G, R, 1.0, -math.inf
        best = (-math.inf, G, R)
        mark = (0, -math.inf)
        for it in range(max_iter):
            if it % 16 == 0 and deadline.expired():
                break
            A = 0.5 * (Gy @ M + M.T @ Gy.T) - Ry
            lam, V = np.linalg.eigh(A)
            a = -(lam - lam[0]) / mu
            wts = np.exp(a)
            s = float(wts.sum())
            F = float(lam[0]) - mu * math.log(s)
            if lam[0] > best[0]:
                best = (float(lam[0]), Gy, Ry)
            if F < F_prev:
                t = 1.0  # adaptive restart of the momentum
            F_prev = F
            W = (V * (wts / s)) @ V.T
            step = _STEP * mu / lip
            Gn, Rn = _project(Gy + step * (W @ M.T), Ry - step * W, q)
            tn = 0.5 * (1.0 + math.sqrt(1.0 + 4.0 * t * t))
            Gy = Gn + ((t - 1.0) / tn) * (Gn - G)
            Ry = Rn + ((t - 1.0) / tn) * (Rn - R)
            G, R, t = Gn, Rn, tn
            if it % halve_every == halve_every - 1:
                mu *= 0.5
                F_prev = -math.inf
            if it - mark[0] >= 2 * halve_every:
                if best[0] > 0.0 and best[0] < _STOP_GAIN * mark[1]:
                    break
                # still negative and gaining less than a tenth of its size: give up
                # (measured: an ascent that ends positive gains >= 70% a window then)
                if (start is None and mark[0] > 0 and best[0] <= 0.0
                        and best[0] - mark[1] < 0.1 * -mark[1]):
                    break
                mark = (it, best[0])
        # the iterates y are extrapolations: project the best one and measure it again
        G, R = _project(best[1], best[2], q)
        lam_best = float(np.linalg.eigvalsh(0.5 * (G @ M + M.T @ G.T) - R)[0])
    return G, R, lam_best


# -- proving it ----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Quadratic:
    """A verified (Q): floats G, R; fl(A), fl(g) with entrywise error bounds; mu <= the
    exact lambda_min(A); the ellipsoid's centre and Cholesky factor for the node test."""

    G: np.ndarray
    R: np.ndarray
    A: np.ndarray
    g: np.ndarray
    err_A: np.ndarray
    err_g: np.ndarray
    mu: float
    gamma: float

    def ball_radius(self) -> float:
        """A bound on ``|z|_2`` over every solution: ``mu |z|^2 <= z^T A z <= -g^T z``.

        So ``|z| <= |g_exact| / mu`` with ``|g_exact| <= |fl(g)| + |err_g|``, rounded up.
        """
        k = self.A.shape[0]
        gn = float(np.sqrt(self.g @ self.g)) * (1.0 + 2.0 * (k + 2) * _EPS)
        en = float(np.sqrt(self.err_g @ self.err_g)) * (1.0 + 2.0 * (k + 2) * _EPS)
        return (gn + en) / self.mu * (1.0 + 8.0 * _EPS)

    def value(self, z: np.ndarray) -> float:
        """f(z) in floats (for decisions only; proofs use :meth:`cut`)."""
        return float(z @ (self.A @ z) + self.g @ z)

    def cut(self, z0: np.ndarray):
        """``(c, beta)``: floats with ``c^T z <= beta`` for every solution z (exact data).

        See the module: c = fl(2 A z0 + g); beta = fl(z0^T A z0) plus the bound on every
        rounding, plus ``dc^T |z0| + |dc|^2 / (4 mu)``, rounded up.
        """
        z0 = np.asarray(z0, dtype=float)
        az = np.abs(z0)
        Az = self.A @ z0
        c = 2.0 * Az + self.g
        absA_z = np.abs(self.A) @ az
        # |fl(c) - c_exact|: fl(A) vs A_exact, the product's rounding, g's, the sum's
        dc = (2.0 * (self.err_A @ az) + 2.0 * self.gamma * absA_z + self.err_g
              + 2.0 * _U * np.abs(c) + 3.0 * ETA) * (1.0 + 8.0 * _EPS)
        beta = float(z0 @ Az)
        dbeta = (float(az @ (self.err_A @ az)) + 2.0 * self.gamma * float(az @ absA_z)
                 + (self.A.shape[0] + 2) * ETA)
        dcn = float(np.sqrt(dc @ dc)) * (1.0 + 4.0 * _EPS)
        slack = dbeta + float(dc @ az) + dcn * dcn / (4.0 * self.mu)
        bound = (beta + slack * (1.0 + 8.0 * _EPS)) + 4.0 * ETA
        bound = float(np.nextafter(bound + abs(bound) * 4.0 * _EPS, math.inf))
        return c, bound


    def node_minimum(self, M: np.ndarray, q: np.ndarray, b: np.ndarray,
                     multipliers: bool = False):
        """``(min f, z*)`` over the node polytope ``{z >= 0, w = M z + q >= 0}`` with
        ``z_j = 0`` where ``b_j = 0`` and ``w_i = 0`` where ``b_i = 1`` (floats; a
        proposal), or None when the float solve fails.  ``(inf, None)``: the polytope
        looked empty.  With ``multipliers=True`` a third entry: the KKT multipliers
        lambda of the rows ``w = M z + q`` at z*, or with ``(inf, None)`` a proposed
        Farkas vector of the node's polytope (None when there is neither).

        With S the columns not fixed, ``A_SS = L L^T`` and centre ``c`` (the minimiser
        of f on the subspace), ``z_S = c + L^-T u`` turns min f into the least-distance
        problem ``min |u|^2 - rho`` over ``G u >= h``, solved by NNLS on
        ``[G^T; h^T] lam ~ e``: a nonzero residual r gives ``u = -r[:-1] / r[-1]``
        (Lawson and Hanson, 23.4), with multipliers ``2 lam / -r[-1]`` of ``G u >= h``
        for ``min |u|^2``.  Since ``grad f = 2 L u`` and ``G = D K L^-T`` (K the rows
        ``z_S >= 0``, ``w_ineq >= 0``, ``+-w_eq >= 0`` in z; D their scaling), the
        multipliers in z are ``D mu``: ``grad f(z*)_S = nu + M_S^T lambda`` with
        ``nu, lambda_ineq >= 0`` -- exactly the Farkas vector ``(lambda, 1)`` of the
        node LP with the tangent cut at z* (:meth:`._milp_lp.NodeLP.prove_empty`).
        """
        from scipy.optimize import nnls

        k = self.A.shape[0]
        S = np.flatnonzero(b != 0)
        z = np.zeros(k)
        if not S.size:
            w = q
            if np.all(w[b == 1] == 0.0) and np.all(w >= 0.0):
                return (0.0, z, None) if multipliers else (0.0, z)
            return (math.inf, None, None) if multipliers else (math.inf, None)
        with single_threaded_blas():
            AS = self.A[np.ix_(S, S)]
            gS = self.g[S]
            try:
                L = np.linalg.cholesky(AS)
            except np.linalg.LinAlgError:
                return None
            # LAPACK's triangular inverse: a quarter of a general inverse's time
            Li, info = _dtrtri(L)
            if info != 0 or not np.all(np.isfinite(Li)):
                return None
            Zi = Li.T  # z_S = c + Zi u
            c = -(Zi @ (Zi.T @ gS)) / 2.0
            rho = -float(gS @ c) / 2.0
            MS = M[:, S]
            W = MS @ Zi
            wc = MS @ c + q
            eq = np.flatnonzero(b == 1)
            ineq = np.flatnonzero(b != 1)
            Gm = np.vstack([Zi, W[ineq], W[eq], -W[eq]])
            h = np.concatenate([-c, -wc[ineq], -wc[eq], wc[eq]])
            scale = np.maximum(np.abs(Gm).max(axis=1), 1e-300)
            Gm, h = Gm / scale[:, None], h / scale
            E = np.vstack([Gm.T, h[None, :]])
            e = np.zeros(S.size + 1)
            e[-1] = 1.0
            try:
                lam, rn = nnls(E, e, maxiter=20 * E.shape[1])
            except RuntimeError:
                return None
            r = E @ lam - e
        def rows_of(dmu):  # the multipliers of the rows w = M z + q
            n_s, n_i, n_e = S.size, ineq.size, eq.size
            rows = np.zeros(k)
            rows[ineq] = dmu[n_s:n_s + n_i]
            rows[eq] = dmu[n_s + n_i:n_s + n_i + n_e] - dmu[n_s + n_i + n_e:]
            return rows

        if not (rn > 1e-12 and r[-1] < -1e-12):
            if not multipliers:
                return math.inf, None
            # E lam = e: lam >= 0, G^T lam = 0, h^T lam = 1 -- the LDP is infeasible, and
            # lam in z is a Farkas vector of the node LP (:mod:`._milp_qnode`)
            return math.inf, None, rows_of(lam / scale) if rn <= 1e-12 else None
        u = -r[:-1] / r[-1]
        z[S] = np.maximum(c + Zi @ u, 0.0)
        if not multipliers:
            return float(u @ u) - rho, z
        return float(u @ u) - rho, z, rows_of((2.0 / -float(r[-1])) * lam / scale)

def _dtrtri(L: np.ndarray):
    """``(L^-1, info)`` of a lower triangular L (LAPACK dtrtri)."""
    from scipy.linalg import lapack

    return lapack.dtrtri(L, lower=1)


def _abs_product_bound(absG: np.ndarray, absM: np.ndarray, gamma: float) -> np.ndarray:
    # fl(|G| |M|) is a nonnegative sum: (1 + gamma) bounds its own rounding
    return (absG @ absM) * (1.0 + gamma)


def verify_quadratic(data: MilpData, G: np.ndarray, R: np.ndarray) -> Quadratic | None:
    """The proven :class:`Quadratic` of (G, R) for the exact scaled data, or None when
    G or R break the sign pattern or ``lambda_min(A_exact) > 0`` is not proven."""
    k = data.k
    G = np.asarray(G, dtype=float)
    R = np.asarray(R, dtype=float)
    off = ~np.eye(k, dtype=bool)
    if (G.shape != (k, k) or R.shape != (k, k) or not np.all(np.isfinite(G))
            or not np.all(np.isfinite(R)) or np.any(G[off] > 0.0) or np.any(R < 0.0)
            or not np.array_equal(R, R.T)):
        return None
    M, q = data.M, data.q
    gamma = 2.0 * (k + 4) * _EPS
    absG = np.abs(G)
    with single_threaded_blas():
        GM = G @ M
        A = 0.5 * (GM + GM.T) - R
        g = G @ q
        P = _abs_product_bound(absG, np.abs(M), gamma)
        err_A = gamma * 0.5 * (P + P.T) + 2.0 * _U * (np.abs(A) + R) + 2.0 * ETA * (k + 2)
        err_g = gamma * (absG @ np.abs(q)) * (1.0 + gamma) + 2.0 * _U * np.abs(g) + (k + 2) * ETA
        if not data.exact_float:
            dM = data.data_error(np.abs(M))
            GdM = absG @ dM
            err_A = err_A + 0.5 * (GdM + GdM.T) * (1.0 + gamma)
            err_g = err_g + (absG @ data.data_error(np.abs(q))) * (1.0 + gamma)
        err_A = err_A * (1.0 + 8.0 * _EPS)
        err_g = err_g * (1.0 + 8.0 * _EPS)
        eA = float(err_A.sum(axis=1).max()) * (1.0 + 2.0 * (k + 2) * _EPS)
        try:
            lam = float(np.linalg.eigvalsh(A)[0])
        except np.linalg.LinAlgError:
            return None
        if not lam > 0.0:
            return None
        s = 0.5 * lam
        B = A - s * np.eye(k)
        try:
            L = np.linalg.cholesky(B)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(L)):
            return None
        LLt = L @ L.T
        absL = np.abs(L)
        res = np.abs(B - LLt) + gamma * (absL @ absL.T) * (1.0 + gamma) \
            + 2.0 * _U * (np.abs(B) + np.abs(LLt)) + _U * s + 2.0 * ETA * (k + 2)
        eC = float(res.sum(axis=1).max()) * (1.0 + 2.0 * (k + 4) * _EPS)
    mu = (s - eC - eA) * (1.0 - 4.0 * _EPS)
    if not mu > 0.0:
        return None
    return Quadratic(G=G, R=R, A=A, g=g, err_A=err_A, err_g=err_g, mu=mu, gamma=gamma)
