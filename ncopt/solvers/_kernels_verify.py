"""Compiled verified solves: signs of ``K^-1 b`` and ``E K^-1 b + e`` proven in floats.

Loaded plain and compiled (:mod:`._jitting`), like every kernels module: the loops are
per matrix entry, where numpy's call overhead dominates at contact sizes (k <= 100).

:func:`verify_system` is the verified solve behind ncopt's exact answers at float
speed.  For a nonsingular float matrix K (exact data) it proves, in floating point
with rigorous rounding-error bounds, that the exact solution ``u* = K^-1 b`` is
strictly positive and that ``E u* + e`` is strictly positive -- for the system of one
complementary pattern, that the pattern carries exactly one solution and that it is
strictly complementary.  The bound is the classical one (Rump's verification, via
Krawczyk's operator): with R ~ K^-1 and ``beta >= ||I - R K||_inf`` below 1,

    |u* - u~|  <=  d + (|C| 1) ||d||_inf / (1 - beta),    d >= |R| |b - K u~|,

the residual computed in twice the working precision (TwoProduct, TwoSum: Ogita, Rump
and Oishi's Dot2), so that u~ is usually the correctly rounded exact value and the
bound says so.  Every float quantity in a bound is rounded up by a factor covering
its own rounding (``_up``); entries are required to lie in [2^-400, 2^400] (or be
zero), so that no product underflows or overflows and the bounds need no underflow
terms.  Anything outside these conditions returns "inconclusive", and the caller
decides in rational arithmetic.

References
----------
S. M. Rump, "Verification methods: rigorous results using floating-point arithmetic",
Acta Numerica 19 (2010), section 10; T. Ogita, S. M. Rump, S. Oishi, "Accurate sum and
dot product", SIAM J. Sci. Comput. 26 (2005); N. J. Higham, *Accuracy and Stability
of Numerical Algorithms* (2002), Thm 9.3 (LU backward error); C. E. Lemke (1965).
"""

from __future__ import annotations

import math

import numpy as np

from ._jitting import is_twin, jit_for, sibling

_jit = jit_for(__name__)

_scale = sibling(__name__, __file__, "ncopt.solvers._kernels_scale")

__all__ = ["verify_system", "verify_core", "basis_sign", "verify_mapping", "in_range",
           "gap_below", "gam", "up", "in_range_bits", "prod_err", "two_sum",
           "rounds_to_itself", "SMALL", "LARGE", "U", "SPLIT"]

_U = 2.0 ** -53
_SMALL = 2.0 ** -400
_LARGE = 2.0 ** 400
_SPLIT = 134217729.0  # 2^27 + 1 (Veltkamp/Dekker)
_TINY = 2.0 ** -1074


@_jit
def _gam(n):
    """gamma_n = n u / (1 - n u) (Higham), slightly rounded up."""
    return (n * _U / (1.0 - n * _U)) * (1.0 + 4.0 * _U)


@_jit
def _up(x, n):
    """An upper bound of a nonnegative quantity computed by n rounded operations."""
    return x * (1.0 + 4.0 * (n + 2) * _U)


@_jit
def in_range(x):
    a = abs(x)
    return a == 0.0 or (_SMALL <= a <= _LARGE)


@_jit
def _in_range_bits(x):
    """:func:`in_range` without branches (NaN is out of range in both)."""
    a = abs(x)
    return (a == 0.0) | ((a >= _SMALL) & (a <= _LARGE))


if is_twin(__name__):
    from numba import types as _types
    from numba.extending import intrinsic as _intrinsic

    @_intrinsic
    def _fma(typingctx, a, b, c):
        """``a b + c`` rounded once (LLVM's fma: the FMA instruction where the CPU has
        one, else a correctly rounded library call)."""
        sig = _types.float64(_types.float64, _types.float64, _types.float64)

        def codegen(context, builder, signature, args):
            return builder.fma(*args)
        return sig, codegen

    @_jit
    def _prod_err(a, b, bh, bl, p):
        """The exact error ``a b - p`` of the product ``p = fl(a b)``: one fma."""
        return _fma(a, b, -p)
else:
    def _prod_err(a, b, bh, bl, p):
        """The exact error ``a b - p`` of ``p = fl(a b)`` by Dekker's TwoProduct, with b
        split as ``bh + bl`` (Veltkamp).  The compiled copy takes one fma instead: both
        are error-free (no entry under- or overflows here), so both give this same
        float and the two copies agree bit for bit."""
        ca = _SPLIT * a
        ah = ca - (ca - a)
        al = a - ah
        return ((ah * bh - p) + ah * bl + al * bh) + al * bl


@_jit
def _dot2(AT, x, y, two, c, out, low, bound, scratch):
    """``c + A x (+ A y when two)`` in twice the working precision, as ``out + low`` (a
    TwoSum pair), with ``bound >= |out + low - exact|``; ``AT`` is A transposed.

    Dot2 of Ogita-Rump-Oishi, one row per output (the rows advance together, so the
    loop vectorises): before its final rounding the compensated sum is within
    ``gamma_N^2 sum |terms|`` of the exact dot product; with every entry in range no
    product underflows, so TwoProduct (an fma, or Dekker's) is error-free.  ``scratch``: 3m floats.
    """
    n, m = AT.shape
    g2 = _gam(2 * n + 1) ** 2
    s = scratch[:m]
    comp = scratch[m:2 * m]
    mag = scratch[2 * m:3 * m]
    for i in range(m):
        s[i] = c[i]
        comp[i] = 0.0
        mag[i] = abs(c[i])
    for j in range(n):
        for rep in range(2 if two else 1):
            xj = x[j] if rep == 0 else y[j]
            cb = _SPLIT * xj
            bh = cb - (cb - xj)
            bl = xj - bh
            for i in range(m):
                a = AT[j, i]
                p = a * xj
                e = _prod_err(a, xj, bh, bl, p)
                t = s[i] + p
                z = t - s[i]
                comp[i] += ((s[i] - (t - z)) + (p - z)) + e
                s[i] = t
                mag[i] += abs(p)
    for i in range(m):
        hi, lo = _two_sum(s[i], comp[i])
        out[i] = hi
        low[i] = lo
        bound[i] = _up(2.0 * g2 * _up(mag[i], 2 * n + 1) + 4.0 * _U * abs(lo), 6)


@_jit
def _two_sum(a, b):
    s = a + b
    z = s - a
    return s, (a - (s - z)) + (b - z)


@_jit
def _rounds_to_itself(x, err):
    """Is every real within ``err`` of the float x rounded to x (nearest, ties even)?"""
    if not (err < math.inf and abs(x) < math.inf):
        return False
    return err < 0.5 * gap_below(x)


@_jit
def gap_below(x):
    """The distance from the finite float ``|x|`` to the next float toward zero (2^-1074
    for zero): the smaller of x's two gaps to its neighbours, from frexp (numba's scalar
    ``np.nextafter`` costs a quarter of a microsecond a call)."""
    a = abs(x)
    if a == 0.0:
        return _TINY
    m, e = math.frexp(a)  # a = m 2^e, 1/2 <= m < 1: the gap above is 2^(e - 53)
    return math.ldexp(1.0, max(e - (54 if m == 0.5 else 53), -1074))


# -- verified solve ----------------------------------------------------------------------
@_jit
def _lu(A, perm, prow):
    """In-place LU with partial pivoting, P A = L U (L unit lower, stored below the
    diagonal); returns the permutation's parity, or 0 when a pivot is zero.  ``prow``:
    an n-vector of work space."""
    n = A.shape[0]
    parity = 1
    for j in range(n):
        p = j
        best = abs(A[j, j])
        for i in range(j + 1, n):
            if abs(A[i, j]) > best:
                best = abs(A[i, j])
                p = i
        if best == 0.0 or not best < math.inf:
            return 0
        if p != j:
            for c in range(n):
                tmp = A[j, c]
                A[j, c] = A[p, c]
                A[p, c] = tmp
            tp = perm[j]
            perm[j] = perm[p]
            perm[p] = tp
            parity = -parity
        piv = A[j, j]
        for c in range(j + 1, n):  # the pivot row apart: the update loop vectorises
            prow[c] = A[j, c]
        for i in range(j + 1, n):
            A[i, j] /= piv
            f = A[i, j]
            if f != 0.0:
                # unsigned bounds: numba then drops the negative-index test, so the loop
                # vectorises (about 2x at n = 30)
                for c in range(np.uint64(j + 1), np.uint64(n)):
                    A[i, c] -= f * prow[c]
    return parity


@_jit
def _lu_solve(LU, perm, b, x):
    n = LU.shape[0]
    for i in range(n):
        s = b[perm[i]]
        for j in range(i):
            s -= LU[i, j] * x[j]
        x[i] = s
    for i in range(n - 1, -1, -1):
        s = x[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * x[j]
        x[i] = s / LU[i, i]


@_jit
def _lu_inverse(LU, perm, X):
    """``X ~ (P^T L U)^-1`` by row operations (contiguous, vectorisable)."""
    n = LU.shape[0]
    for i in range(n):
        for c in range(n):
            X[i, c] = 0.0
        X[i, perm[i]] = 1.0
        for j in range(i):
            f = LU[i, j]
            if f != 0.0:
                for c in range(n):
                    X[i, c] -= f * X[j, c]
    for i in range(n - 1, -1, -1):
        for j in range(i + 1, n):
            f = LU[i, j]
            if f != 0.0:
                for c in range(n):
                    X[i, c] -= f * X[j, c]
        d = LU[i, i]
        for c in range(n):
            X[i, c] /= d


@_jit
def verify_system(K, b, E, e):
    """Prove ``u* = K^-1 b > 0`` and ``E u* + e > 0`` (strictly), in floats.

    Returns ``(code, u, v, sign, rounded)``: code 1 -- verified (K nonsingular, both
    strictly positive); -1 -- verified that some entry of u* or ``E u* + e`` is
    strictly negative (K nonsingular); 0 -- inconclusive (decide exactly).  ``u`` and
    ``v`` are floats near the exact values (``v = E u + e``), ``sign`` is
    ``sign det K`` (0 when not proven), ``rounded`` whether every entry of u and v is
    proven to be the correct rounding of its exact value.

    The exact solution is enclosed as ``u~ + y + [-err, err]``: u~ from the LU, refined
    with Dot2 residuals, y the correction ``R (b - K u~)``, err the bound of the module
    notes applied to the residual of ``u~ + y`` (so err is far below an ulp of u~ for a
    well-conditioned K, and the correct rounding of u* is decided).
    """
    return verify_core(K, b, E, e, np.empty((0, 0)), np.empty(0), True)


@_jit
def verify_core(K, b, E, e, R0, u0, signed):
    """:func:`verify_system`, trying first the approximate inverse ``R0`` and solution
    ``u0`` when given (n x n and n: Lemke's final tableau holds ``K^-1`` for free).  The
    bounds hold for any R and u~, only their quality matters; without them, or when
    ``R0`` does not give ``||I - R0 K|| < 1``, both come from the LU.  ``signed`` False:
    ``sign det K`` is not asked for (returned 0; code 1 needs no sign: ``beta < 1``
    proves K nonsingular), and without the fallback no LU is computed at all.  The work arrays
    are carved from one buffer (at k = 5 allocations would cost more than the algebra)."""
    n = K.shape[0]
    m = E.shape[0]
    W = np.empty(4 * n * n + m * n + 15 * n + 3 * m + 3 * max(n, m))
    o = 0
    LU = W[o:o + n * n].reshape((n, n))
    o += n * n
    R = W[o:o + n * n].reshape((n, n))
    o += n * n
    RK = W[o:o + n * n].reshape((n, n))
    o += n * n
    KT = W[o:o + n * n].reshape((n, n))
    o += n * n
    ET = W[o:o + m * n].reshape((n, m))
    o += m * n
    # vectors as flat slices (a reshape and its row views cost ~40 ns each, as much as
    # the whole algebra at k = 5)
    u = W[o:o + n]
    prow = W[o + 1 * n:o + 2 * n]
    kabs = W[o + 2 * n:o + 3 * n]
    crow = W[o + 3 * n:o + 4 * n]
    zero = W[o + 4 * n:o + 5 * n]
    y = W[o + 5 * n:o + 6 * n]
    r = W[o + 6 * n:o + 7 * n]
    rl = W[o + 7 * n:o + 8 * n]
    rb = W[o + 8 * n:o + 9 * n]
    negu = W[o + 9 * n:o + 10 * n]
    negy = W[o + 10 * n:o + 11 * n]
    d = W[o + 11 * n:o + 12 * n]
    err = W[o + 12 * n:o + 13 * n]
    ut = W[o + 13 * n:o + 14 * n]
    lut = W[o + 14 * n:o + 15 * n]
    o += 15 * n
    v = W[o:o + m]
    vb = W[o + 1 * m:o + 2 * m]
    vl = W[o + 2 * m:o + 3 * m]
    o += 3 * m
    scratch = W[o:o + 3 * max(n, m)]
    for i in range(n):
        u[i] = 0.0
    for i in range(m):
        v[i] = 0.0
    ok = True  # every entry in range (accumulated without branches: vectorises)
    for i in range(n):
        ok &= _in_range_bits(b[i])
        for j in range(n):
            x = K[i, j]
            ok &= _in_range_bits(x)
            LU[i, j] = x
    for i in range(m):
        ok &= _in_range_bits(e[i])
        for j in range(n):
            ok &= _in_range_bits(E[i, j])
    if not ok:
        return 0, u, v, 0, False
    perm = np.empty(n, np.int64)  # (numba's np.arange: about 0.4 us a call)
    for i in range(n):
        perm[i] = i
    parity = 1
    have_lu = False
    if signed or not (n and R0.shape[0] == n):
        parity = _factor_in_range(LU, perm, prow)
        if parity == 0:
            return 0, u, v, 0, False
        have_lu = True
    for l in range(n):
        s = 0.0
        for j in range(n):
            s += abs(K[l, j])
        kabs[l] = _up(s, n)
    beta = 1.0
    for attempt in range(2):
        if attempt == 0:
            if not (n and R0.shape[0] == n):
                continue
            ok = True
            for i in range(n):
                u[i] = u0[i] if abs(u0[i]) >= _SMALL else 0.0
                for j in range(n):
                    x = R0[i, j]
                    R[i, j] = x if abs(x) >= _SMALL else 0.0  # any R will do: no underflow
                    ok &= abs(x) <= _LARGE
            if not ok:
                continue
        else:
            if not have_lu:
                parity = _factor_in_range(LU, perm, prow)
                if parity == 0:
                    return 0, u, v, 0, False
                have_lu = True
            _lu_inverse(LU, perm, R)
            ok = True
            for i in range(n):
                for j in range(n):
                    ok &= _in_range_bits(R[i, j])
            if not ok:
                return 0, u, v, 0, False
            _lu_solve(LU, perm, b, u)
        # beta >= ||I - R K||_inf, row by row: |C~| plus the rounding of C~ = I - R K
        # (any summation order and FMA keep |C~ - C| <= gamma_{n+1} (I + |R| |K|))
        _matmul(R, K, RK)
        beta = 0.0
        for i in range(n):
            srow = 0.0
            rk = 0.0
            for j in range(n):
                srow += abs((1.0 if i == j else 0.0) - RK[i, j])
                rk += abs(R[i, j]) * kabs[j]
            # |(I - RK~)_ij| is itself rounded once more than RK~: gamma_{n+2}
            crow[i] = _up(_up(srow, n) + _gam(n + 2) * (1.0 + _up(rk, 2 * n)), 4)
            beta = max(beta, crow[i])
        if beta < 1.0:
            break
    if not beta < 1.0:
        return 0, u, v, 0, False
    # u~ refined with Dot2 residuals: the correction y = R (b - K u~)
    for j in range(n):
        zero[j] = 0.0
        negu[j] = -u[j]
        for i in range(n):
            KT[j, i] = K[i, j]
    _dot2(KT, negu, zero, False, b, r, rl, rb, scratch)  # r + rl = b - K u~
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += R[i, j] * (r[j] + rl[j])
        y[i] = s
    for j in range(n):
        if not (in_range(u[j]) and in_range(y[j])):
            return 0, u, v, 0, False
        negu[j] = -u[j]
        negy[j] = -y[j]
    _dot2(KT, negu, negy, True, b, r, rl, rb, scratch)  # the residual of u~ + y
    # |u* - (u~ + y)| <= d + crow ||d|| / (1 - beta),  d >= |R| (|r~| + rb)
    dmax = 0.0
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += abs(R[i, j]) * _up(abs(r[j]) + abs(rl[j]) + rb[j], 2)
        d[i] = _up(s, 2 * n + 1)
        dmax = max(dmax, d[i])
    delta = _up(dmax / ((1.0 - beta) * (1.0 - 4.0 * _U)), 2)
    for i in range(n):
        err[i] = _up(d[i] + crow[i] * delta, 3)
    # sign det K: det(R K) > 0 (beta < 1), and det(R P^T L U) > 0 when also
    # ||R (K - P^T L U)|| < 1 (|K - P^T L U| <= gamma_n P^T |L| |U|): sign det K is then
    # the parity of P times the signs of U's diagonal.
    sign = 0
    if signed:
        for i in range(n):
            s = 0.0
            for j in range(i, n):
                s += abs(LU[i, j])
            ut[i] = s
        for i in range(n):
            s = ut[i]
            for j in range(i):
                s += abs(LU[i, j]) * ut[j]
            lut[perm[i]] = _up(s, 2 * n)
        worst = 0.0
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += abs(R[i, j]) * lut[j]
            worst = max(worst, _up(s, 2 * n))
        if beta + _up(_gam(n) * worst, 2) < 1.0:
            sign = parity
            for i in range(n):
                if LU[i, i] < 0.0:
                    sign = -sign
    # signs of u* in s + t + [-err, err] (s + t = u~ + y exactly), then of E u* + e
    rounded = True
    pos = True
    neg = False
    for i in range(n):
        s, t = _two_sum(u[i], y[i])
        bnd = _up(err[i] + abs(t), 2)
        u[i] = s
        if not s > bnd:
            pos = False
        if s < -bnd:
            neg = True
        if not _rounds_to_itself(s, bnd):
            rounded = False
    if m:
        for j in range(n):
            negu[j] = -negu[j]  # u~ again (u now holds the rounded sum)
            negy[j] = -negy[j]
            for i in range(m):
                ET[j, i] = E[i, j]
        _dot2(ET, negu, negy, True, e, v, vl, vb, scratch)  # v + vl = e + E u~ + E y
        for i in range(m):
            s = 0.0
            for j in range(n):
                s += abs(E[i, j]) * err[j]
            bnd = _up(vb[i] + _up(s, 2 * n) + abs(vl[i]), 2)
            if not v[i] > bnd:
                pos = False
            if v[i] < -bnd:
                neg = True
            if not _rounds_to_itself(v[i], bnd):
                rounded = False
    if pos and (sign != 0 or not signed):
        return 1, u, v, sign, rounded
    if neg:
        return -1, u, v, sign, rounded
    return 0, u, v, sign, rounded


@_jit
def _factor_in_range(LU, perm, prow):
    """:func:`_lu` of the n x n ``LU`` (K copied in) and its entries checked in range:
    the parity, or 0 (singular, or an entry out of range: inconclusive)."""
    n = LU.shape[0]
    if n == 0:
        return 1
    parity = _lu(LU, perm, prow)
    if parity == 0:
        return 0
    ok = True
    for i in range(n):
        for j in range(n):
            ok &= _in_range_bits(LU[i, j])
    return parity if ok else 0


@_jit
def _matmul(A, B, C):
    """``C = A B`` (n x n); row by row, the inner loop over contiguous rows of B and C
    (vectorises), no BLAS call: at contact sizes its overhead is the larger cost."""
    n = A.shape[0]
    for i in range(n):
        for j in range(n):
            C[i, j] = 0.0
        for l in range(n):
            a = A[i, l]
            if a != 0.0:
                for j in range(n):
                    C[i, j] += a * B[l, j]


@_jit
def _balanced(K, b):
    """Rows of ``[K b]``, then columns of K, scaled by powers of two to a largest entry
    in [1, 2); returns ``(K', b', column exponents)`` with ``K' = R K C``, ``b' = R b``
    (so ``K u = b`` iff ``K' u' = b'`` with ``u = C u'``).  Exact in the normal range;
    the verification rejects what left it."""
    n = K.shape[0]
    Ks = K.copy()
    bs = b.copy()
    for i in range(n):
        big = abs(bs[i])
        for j in range(n):
            big = max(big, abs(Ks[i, j]))
        if big > 0.0 and big < math.inf:
            e = 1 - math.frexp(big)[1]
            bs[i] = _scale.ldexp(bs[i], int(e))
            for j in range(n):
                Ks[i, j] = _scale.ldexp(Ks[i, j], int(e))
    ce = np.zeros(n, np.int64)
    for j in range(n):
        big = 0.0
        for i in range(n):
            big = max(big, abs(Ks[i, j]))
        if big > 0.0 and big < math.inf:
            ce[j] = 1 - math.frexp(big)[1]
            for i in range(n):
                Ks[i, j] = _scale.ldexp(Ks[i, j], int(ce[j]))
    return Ks, bs, ce


@_jit
def basis_sign(Bs):
    """``sign det Bs`` proven in floats (0 when the bound cannot tell)."""
    n = Bs.shape[0]
    Ks, bs, ce = _balanced(Bs, np.ones(n))
    code, u, v, sign, rounded = verify_system(Ks, bs, np.zeros((0, n)), np.zeros(0))
    return sign


@_jit
def verify_mapping(Bs, Ns, B, inside):
    """The pattern ``a = {i : inside[i]}`` of the LCP ``u = Bs^-1 Ns v + Bs^-1 B``
    verified on ``Bs u - Ns v = B`` itself: the unknowns are v_i (i in a) and u_i
    (i not in a), the system ``K x = B`` with column i of K ``-Ns[:, i]`` or
    ``Bs[:, i]``.  Proven ``x > 0`` is a strictly complementary solution.

    Returns ``(code, z, w, sign_K, floats_ok)`` (z = v, w = u; see :func:`verify_system`;
    ``sign_K = sign det K``, and ``det K = det Bs (-1)^|a| det (Bs^-1 Ns)_aa``).
    """
    k = Bs.shape[0]
    K = np.empty((k, k))
    for i in range(k):
        for j in range(k):
            K[i, j] = -Ns[i, j] if inside[j] else Bs[i, j]
    Ks, bs, ce = _balanced(K, B)
    code, x, v, sign, rounded = verify_system(Ks, bs, np.zeros((0, k)), np.zeros(0))
    z = np.zeros(k)
    w = np.zeros(k)
    ok = rounded
    tiny = 2.0 ** -1022
    for i in range(k):
        val = _scale.ldexp(x[i], int(ce[i]))
        if not (abs(val) >= tiny and abs(val) < math.inf):
            ok = False
        if inside[i]:
            z[i] = val
        else:
            w[i] = val
    return code, z, w, sign, ok


# the error-free transformations and bounds, for the verification of Lemke's final basis
# in place (:mod:`._kernels_final`)
gam, up, in_range_bits, prod_err, two_sum, rounds_to_itself = (
    _gam, _up, _in_range_bits, _prod_err, _two_sum, _rounds_to_itself)
U, SMALL, LARGE, SPLIT = _U, _SMALL, _LARGE, _SPLIT
