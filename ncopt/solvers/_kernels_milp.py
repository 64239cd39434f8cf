"""The node LP's interval certificate as loops: plain Python or compiled by numba.

:class:`ncopt.solvers._milp_lp.NodeLP` proves an infeasible node empty from HiGHS's dual
ray y and final basis (its module, step 1).  This module is that step: the basic targets
t (:func:`targets`), an approximate inverse X of the basis matrix A (:func:`invert`,
Gauss-Jordan with partial pivoting), two Newton steps on y, the bound
``g >= ||I - X A_exact||_inf``, the enclosure radius ``dy >= ||y* - y||_inf`` of the
exact solution y* of ``A_exact y*_R = t_Z + M_exact[W, Z]^T y*_W`` and the sign checks
of every free column and of ``q^T y*`` (:func:`interval_proves`).  It is written in the
subset of Python numba compiles and loaded twice (:mod:`._jitting`): the same loops,
the same floating-point operations in the same order, so the two copies return the
same floats, bit for bit; :func:`pick` chooses the copy.

Why the bounds hold for these loops (N the number of rows of the extended data, ``u =
eps / 2`` the unit roundoff, ``gamma = 2 (N + 4) eps = 4 (N + 4) u``, ``eta = 4 (N + 2)
ETA`` the underflow allowance of the caller):

* A dot product of at most N + 1 terms summed in *any* order, with or without fused
  multiply-adds, has ``|fl(x^T y) - x^T y| <= gamma_(N+1) |x|^T |y|`` with
  ``gamma_n = n u / (1 - n u)`` plus an underflow term (Higham, Accuracy and Stability of
  Numerical Algorithms, 2002, section 3.1; the bound is written for any order), and a
  sum of nonnegative terms computed in any order is within a factor ``1 +- gamma_(2N)``
  of its exact value; ``gamma >= 4 gamma_(N+4)``, so gamma times a *computed* bound
  covers gamma_(N+1) times the exact one with room for the rounding of the bound itself.
  The loops below sum sequentially where :mod:`numpy` sums pairwise or in BLAS blocks:
  the same bounds hold.
* Products of a computed bound by the enclosure radius (``|M|^T reach``,
  ``dM^T (|y| + reach)``, ``|q|^T reach``, ``dq^T (|y| + reach)``) and the radius
  ``dy = ||X|| rho / (1 - g)`` itself are multiplied by ``1 + gamma``: their own
  rounding (relative, at most ``gamma_(2N)``) is then covered.  (The numpy version
  multiplied dy by ``1 + 4 eps`` and left those products bare: every bound here is the
  same or larger.)

References
----------
S. M. Rump, "Verification methods: rigorous results using floating-point arithmetic",
Acta Numerica 19 (2010), section 10; N. J. Higham (2002), section 3.1 and chapter 14
(Gauss-Jordan elimination).
"""

from __future__ import annotations

import numpy as np

from ._jitting import is_twin, jit_for, twin_of

__all__ = ["targets", "invert", "enclosure", "farkas_bounds", "interval_proves",
           "interval_either", "node_bounds", "basic_mask", "pick", "COMPILED"]

_jit = jit_for(__name__)
_TWIN = "ncopt.solvers._kernels_milp_compiled"
#: Whether this copy of the kernels is compiled.
COMPILED = is_twin(__name__)
#: A rounding-level value: a target ``|c_j| <= ZERO (sum_i |M_ij|) max|y|`` is set to 0.
ZERO = 1e-9


@_jit
def _top(a, b):
    """``max(a, b)`` that keeps a NaN in either (the builtin drops a NaN second
    argument: a bound that overflowed must not read as small)."""
    return a if (a >= b or a != a) else b


@_jit
def targets(MT, colsum, free, basic, y, t, Z, W):
    """The basic ``E_j^T y`` with rounding-level values set to 0, in ``t``: first the
    basic z columns (``c_j = -(M^T y)_j``, their indices in ``Z``), then the basic w
    columns (``c_i = y_i``, indices in ``W``).  ``MT`` is ``M_ext^T`` (k x N), ``colsum``
    the column sums of ``|M_ext|``, ``free``/``basic`` masks over the 2k + m columns.

    Returns ``(nz, nw)``, the counts, or ``(-1, 0)`` when a free basic target is
    negative (then no Farkas vector has these targets)."""
    k, rows = MT.shape
    ymax = 0.0
    for i in range(rows):
        a = abs(y[i])
        if a > ymax:
            ymax = a
    nz = 0
    for j in range(k):
        if basic[j]:
            s = 0.0
            for i in range(rows):
                s += MT[j, i] * y[i]
            c = -s
            if abs(c) <= ZERO * (colsum[j] * ymax):
                c = 0.0
            if free[j] and c < 0.0:
                return -1, 0
            Z[nz] = j
            t[nz] = c
            nz += 1
    nw = 0
    for i in range(rows):
        if basic[k + i]:
            v = y[i]
            if abs(v) <= ZERO * ymax:
                v = 0.0
            if free[k + i] and v < 0.0:
                return -1, 0
            W[nw] = i
            t[nz + nw] = v
            nw += 1
    return nz, nw


@_jit
def invert(A, X):
    """X <- an approximate inverse of the square A (Gauss-Jordan, partial pivoting; A
    is overwritten).  False when a pivot is zero or not finite, or X is not finite.
    Any X serves the enclosure: its quality enters only through the proven g."""
    n = A.shape[0]
    for r in range(n):
        for j in range(n):
            X[r, j] = 0.0
        X[r, r] = 1.0
    for c in range(n):
        p = c
        best = abs(A[c, c])
        for r in range(c + 1, n):
            v = abs(A[r, c])
            if v > best:
                best = v
                p = r
        if not (best > 0.0 and best < np.inf):
            return False
        if p != c:
            for j in range(n):
                A[c, j], A[p, j] = A[p, j], A[c, j]
                X[c, j], X[p, j] = X[p, j], X[c, j]
        piv = A[c, c]
        for r in range(n):
            if r != c:
                f = A[r, c] / piv
                if f != 0.0:
                    for j in range(c, n):
                        A[r, j] -= f * A[c, j]
                    for j in range(n):
                        X[r, j] -= f * X[c, j]
    for r in range(n):
        d = A[r, r]
        for j in range(n):
            X[r, j] /= d
            if not abs(X[r, j]) < np.inf:
                return False
    return True


@_jit
def enclosure(MT, absMT, dMT, has_dM, colsum, free, basic, y0, gamma, eta, y, R):
    """The exact y* of the basis, enclosed: ``|y* - y| <= dy`` on the rows ``R[:n]``,
    ``y* = y`` on the others.

    A basic w_i column is ``e_i``, so ``y*_i = t_i`` exactly on the basic rows W; the
    others R solve ``A y*_R = t_Z + M[W, Z]^T t_W`` with ``A = -M[R, Z]^T`` (Z the
    basic z columns, t their targets, :func:`targets`).  With X ~ A^-1 and the proven
    ``g >= ||I - X A_exact||_inf``, ``g < 1/2``, A_exact is nonsingular and
    ``||y* - y||_inf <= ||X|| ||t_Z + M_exact[:, Z]^T y||_inf / (1 - g)`` (Rump 2010,
    section 10, in the inf-norm).  ``dMT``: a bound on ``|exact - float|`` of
    ``M_ext^T`` (``has_dM`` False: the data are exact floats).

    Fills y (y0 after two Newton steps, the targets on W) and R; returns ``(dy, n)``,
    ``dy = -1`` when there is no enclosure (a negative free basic target, a singular or
    ill-conditioned basis, a non-square one)."""
    k, rows = MT.shape
    t = np.empty(rows)
    Z = np.empty(rows, np.int64)
    W = np.empty(rows, np.int64)
    n, nw = targets(MT, colsum, free, basic, y0, t, Z, W)
    if n < 0:
        return -1.0, 0
    nr = 0
    for i in range(rows):
        if not basic[k + i]:
            R[nr] = i
            nr += 1
    if nr != n:
        return -1.0, 0
    for i in range(rows):
        y[i] = y0[i]
    for b in range(nw):
        y[W[b]] = t[n + b]  # exact, by the identity columns
    absy = np.empty(rows)
    dy = 0.0
    if n:
        A = np.empty((n, n))
        for a in range(n):
            for b in range(n):
                A[a, b] = -MT[Z[a], R[b]]
        X = np.empty((n, n))
        LU = A.copy()
        if not invert(LU, X):
            return -1.0, 0
        # Newton steps on the basis system: HiGHS's ray is accurate to its tolerances,
        # and an enclosure around a y with a 1e-10 residual cannot prove a reduced cost
        # of 1e-10 (cut rows make such ties)
        res = np.empty(n)
        for _ in range(2):
            for a in range(n):
                s = t[a]
                for i in range(rows):
                    s += MT[Z[a], i] * y[i]
                res[a] = s
            for b in range(n):
                s = 0.0
                for a in range(n):
                    s += X[b, a] * res[a]
                y[R[b]] += s
        for i in range(rows):
            absy[i] = abs(y[i])
            if not absy[i] < np.inf:
                return -1.0, 0
        # g = ||I - X A|| + gamma (|| |X| |A| || + 1) + n eta (+ ||X|| ||dA||)
        arow = np.empty(n)  # row sums of |A|
        for a in range(n):
            s = 0.0
            for b in range(n):
                s += abs(A[a, b])
            arow[a] = s
        acc = np.empty(n)
        worst = 0.0
        nX = 0.0
        xa = 0.0
        for b in range(n):
            for c in range(n):
                acc[c] = 0.0
            sx = 0.0
            sd = 0.0
            for a in range(n):
                xba = X[b, a]
                if xba != 0.0:
                    for c in range(n):
                        acc[c] += xba * A[a, c]
                sx += abs(xba)
                sd += abs(xba) * arow[a]
            s = 0.0
            for c in range(n):
                s += abs((1.0 if c == b else 0.0) - acc[c])
            worst = _top(worst, s)
            nX = _top(nX, sx)
            xa = _top(xa, sd)
        g = worst + gamma * (xa + 1.0) + n * eta
        if has_dM:
            da = 0.0
            for a in range(n):
                s = 0.0
                for b in range(n):
                    s += dMT[Z[a], R[b]]
                da = _top(da, s)
            g += nX * da  # ||X|| ||dA||_inf
        if not g < 0.5:
            return -1.0, 0
        # the residual t_Z + M[:, Z]^T y, its rounding and the data error
        rho = 0.0
        for a in range(n):
            j = Z[a]
            s = t[a]
            e = 0.0
            for i in range(rows):
                s += MT[j, i] * y[i]
                e += absMT[j, i] * absy[i]
            err = gamma * (e + abs(t[a]))
            if has_dM:
                d = 0.0
                for i in range(rows):
                    d += dMT[j, i] * absy[i]
                err = err + d
            rho = _top(rho, abs(s) + err)
        rho += eta
        dy = nX / (1.0 - g) * rho * (1.0 + gamma)
        if not dy < np.inf:
            return -1.0, 0
    return dy, n


@_jit
def farkas_bounds(MT, absMT, dMT, has_dM, q, dq, y, reach, gamma, eta, low):
    """Bounds for every y* with ``|y* - y| <= reach`` entrywise: ``low[j] <= c_j(y*) =
    -(M_exact^T y*)_j`` for every z column j (into low, k entries) and the returned
    ``>= q_exact^T y*`` (``dMT``, ``dq``: bounds on ``|exact - float|``).  The rounding
    of each computed bound is covered by the module's argument."""
    k, rows = MT.shape
    grow = 1.0 + gamma
    absy = np.empty(rows)
    for i in range(rows):
        absy[i] = abs(y[i])
    for j in range(k):
        c = 0.0
        e = 0.0
        r = 0.0
        for i in range(rows):
            c += MT[j, i] * y[i]
            e += absMT[j, i] * absy[i]
            r += absMT[j, i] * reach[i]
        err = gamma * e + eta + grow * r
        if has_dM:
            d = 0.0
            for i in range(rows):
                d += dMT[j, i] * (absy[i] + reach[i])
            err = err + grow * d
        low[j] = -c - err
    qy = 0.0
    qa = 0.0
    qr = 0.0
    qd = 0.0
    for i in range(rows):
        aq = abs(q[i])
        qy += q[i] * y[i]
        qa += aq * absy[i]
        qr += aq * reach[i]
        qd += dq[i] * (absy[i] + reach[i])
    return qy + gamma * qa + eta + grow * qr + grow * qd


@_jit
def interval_proves(MT, absMT, dMT, has_dM, q, dq, colsum, free, basic, y0, gamma, eta):
    """Does an exact Farkas vector y* exist next to y0 (the module's step 1)?  y* is
    :func:`enclosure`'s; the lower bounds of ``c_j(y*)`` on the free non-basic z
    columns and of ``y*_i`` on the free w columns of R, and the upper bound of
    ``q_exact^T y*`` (:func:`farkas_bounds`) decide; on the basic columns y* meets its
    targets, nonnegative where free, exactly."""
    k, rows = MT.shape
    y = np.empty(rows)
    R = np.empty(rows, np.int64)
    dy, n = enclosure(MT, absMT, dMT, has_dM, colsum, free, basic, y0, gamma, eta, y, R)
    if dy < 0.0:
        return False
    for b in range(n):
        i = R[b]
        # (y_i - dy rounded has the sign of the exact difference)
        if free[k + i] and not y[i] - dy >= 0.0:
            return False
    reach = np.zeros(rows)  # y* - y lives on R only, within dy
    for b in range(n):
        reach[R[b]] = dy
    low = np.empty(k)
    qup = farkas_bounds(MT, absMT, dMT, has_dM, q, dq, y, reach, gamma, eta, low)
    if not qup < 0.0:
        return False
    for j in range(k):
        if free[j] and not basic[j] and not low[j] >= 0.0:  # (a NaN proves nothing)
            return False
    return True


@_jit
def interval_either(MT, absMT, dMT, has_dM, q, dq, colsum, free, basic, y, gamma, eta):
    """:func:`interval_proves` for y and for -y, the sign with ``q^T y < 0`` first (both
    when neither has it): 1 or -1, the sign it proved, or 0."""
    rows = y.shape[0]
    qy = 0.0
    for i in range(rows):
        qy += q[i] * y[i]
    neg = -y
    if qy < 0.0 or not (-qy < 0.0):
        if interval_proves(MT, absMT, dMT, has_dM, q, dq, colsum, free, basic, y,
                           gamma, eta):
            return 1
    if -qy < 0.0 or not (qy < 0.0):
        if interval_proves(MT, absMT, dMT, has_dM, q, dq, colsum, free, basic, neg,
                           gamma, eta):
            return -1
    return 0


@_jit
def node_bounds(b, free, q, inf, zc, zup, rc, rlo, rup):
    """A node's fixings (``b_j = 0``: ``z_j = 0``; ``b_j = 1``: ``w_j = 0``; -1 free) as
    the bound changes from the columns now free (``free``, updated in place): the z
    columns ``zc[:nz]`` get upper bound ``zup`` (inf or 0), the rows ``rc[:nr]`` bounds
    ``[rlo, rup]`` (``[-q_i, inf)`` or ``[-q_i, -q_i]``).  Returns ``(nz, nr)``."""
    k = b.shape[0]
    nz = 0
    nr = 0
    for j in range(k):
        zf = b[j] != 0
        if zf != free[j]:
            zc[nz] = j
            zup[nz] = inf if zf else 0.0
            free[j] = zf
            nz += 1
        wf = b[j] != 1
        if wf != free[k + j]:
            lo = -q[j]
            rc[nr] = j
            rlo[nr] = lo
            rup[nr] = inf if wf else lo
            free[k + j] = wf
            nr += 1
    return nz, nr


@_jit
def basic_mask(idx, k, basic):
    """``basic`` (2k + m entries, cleared here) marks HiGHS's basic variables ``idx``
    (a column j as j, the slack of row r as ``-1 - r``): z column j, or w/cut column
    ``k + r``.  Returns how many distinct columns it marked."""
    for i in range(basic.shape[0]):
        basic[i] = False
    count = 0
    for v in idx:
        c = v if v >= 0 else k - 1 - v
        if c < 0 or c >= basic.shape[0]:
            return -1
        if not basic[c]:
            basic[c] = True
            count += 1
    return count


def _quiet(fn):
    """The plain copies compute with numpy scalars, which warn on overflow where the
    compiled ones do not; the kernels decide overflow themselves."""
    import functools

    @functools.wraps(fn)
    def run(*args):
        with np.errstate(all="ignore"):
            return fn(*args)
    return run


if not COMPILED:
    targets, invert, enclosure, farkas_bounds, interval_proves, interval_either = (
        _quiet(targets), _quiet(invert), _quiet(enclosure), _quiet(farkas_bounds),
        _quiet(interval_proves), _quiet(interval_either))
    node_bounds, basic_mask = _quiet(node_bounds), _quiet(basic_mask)


# -- which copy to run ---------------------------------------------------------------------
def pick(k: int):
    """This module (plain Python) or its compiled twin: compiled for k >=
    :data:`._kernels.COMPILE_FROM` or once numba is loaded in the process (the MILP's
    Lemke seed loads it at every size); ``NCOPT_KERNELS`` forces one, as for
    :mod:`._kernels`."""
    import os
    import sys

    from ._kernels import COMPILE_FROM

    force = os.environ.get("NCOPT_KERNELS", "auto")
    if force == "python" or COMPILED:
        return sys.modules[__name__]
    if force == "compiled" or k >= COMPILE_FROM or "numba" in sys.modules:
        return twin_of(_TWIN, __file__) or sys.modules[__name__]
    return sys.modules[__name__]
