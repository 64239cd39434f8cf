"""Compiled inner loops: power-of-two equilibration, Lemke's pivots, verified solves.

These are the loops whose cost is per pivot or per matrix entry, where numpy's call
overhead dominates at the sizes of contact problems (k <= 100).  They are written in
the subset of Python that numba compiles (``cache=True``: compiled once per machine);
without numba they run as plain Python -- the same code, slower.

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

#: The kernels callers use (through :func:`pick`).
KERNELS = ("equilibrate_exponents", "scale_data", "verify_system", "verify_pattern",
           "verify_mapping", "basis_sign", "lcp_residual", "lemke_tableau", "lemke_state",
           "lemke_start", "lemke_run", "lemke_solution", "lemke_fast")

__all__ = ["COMPILED", "COMPILE_FROM", "pick", "compiled", "twin_of", *KERNELS,
           "LEMKE_CONTINUE", "LEMKE_SOLUTION", "LEMKE_RAY", "LEMKE_MAX_PIVOTS",
           "LEMKE_NONFINITE"]

_U = 2.0 ** -53
_SMALL = 2.0 ** -400
_LARGE = 2.0 ** 400
_SPLIT = 134217729.0  # 2^27 + 1 (Veltkamp/Dekker)

LEMKE_CONTINUE, LEMKE_SOLUTION, LEMKE_RAY, LEMKE_MAX_PIVOTS, LEMKE_NONFINITE = 0, 1, 2, 3, 4

#: This file is loaded twice: as ``_kernels``, plain Python without numba (small problems,
#: where importing numba and loading compiled code -- about a second per process -- costs
#: far more than it saves), and as its compiled twin ``_kernels_compiled`` (numba, loaded
#: by :func:`pick` on first use by a large problem, and by :func:`compiled` for Lemke's
#: method at every size).  The same source, so one behaviour.  numba's cache checks only
#: this file's time stamp: keep every kernel a compiled kernel calls in this file.
_TWIN = "ncopt.solvers._kernels_compiled"
if __name__ == _TWIN:
    import numba as _numba
else:
    _numba = None

#: Whether this copy of the kernels is compiled.
COMPILED = _numba is not None


def _jit(fn):
    """``fn`` compiled by numba (nopython, cached on disk) in the twin, ``fn`` itself here."""
    return fn if _numba is None else _numba.njit(cache=True, nogil=True)(fn)


# -- small pieces -------------------------------------------------------------------------
@_jit
def _ldexp(x, e):
    """``x 2^e`` correctly rounded, ``+-inf`` on overflow (plain Python's ``math.ldexp``
    raises there; numba's returns inf: one behaviour for both copies)."""
    if x == 0.0 or x != x or abs(x) == math.inf:
        return x
    if math.frexp(x)[1] + e > 1024:
        return math.copysign(math.inf, x)
    return math.ldexp(x, e)


@_jit
def _gam(n):
    """gamma_n = n u / (1 - n u) (Higham), slightly rounded up."""
    return (n * _U / (1.0 - n * _U)) * (1.0 + 4.0 * _U)


@_jit
def _up(x, n):
    """An upper bound of a nonnegative quantity computed by n rounded operations."""
    return x * (1.0 + 4.0 * (n + 2) * _U)


@_jit
def _in_range(x):
    a = abs(x)
    return a == 0.0 or (_SMALL <= a <= _LARGE)


@_jit
def _two_prod(a, b):
    p = a * b
    c = _SPLIT * a
    ah = c - (c - a)
    al = a - ah
    c = _SPLIT * b
    bh = c - (c - b)
    bl = b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


@_jit
def _dot2(AT, x, y, two, c, out, low, bound, scratch):
    """``c + A x (+ A y when two)`` in twice the working precision, as ``out + low`` (a
    TwoSum pair), with ``bound >= |out + low - exact|``; ``AT`` is A transposed.

    Dot2 of Ogita-Rump-Oishi, one row per output (the rows advance together, so the
    loop vectorises): before its final rounding the compensated sum is within
    ``gamma_N^2 sum |terms|`` of the exact dot product; with every entry in range no
    product underflows, so TwoProduct (Dekker) is error-free.  ``scratch``: 3m floats.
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
                ca = _SPLIT * a
                ah = ca - (ca - a)
                al = a - ah
                e = ((ah * bh - p) + ah * bl + al * bh) + al * bl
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
    if not err < math.inf:
        return False
    lo = x - np.nextafter(x, -math.inf)
    hi = np.nextafter(x, math.inf) - x
    return err < 0.5 * min(lo, hi)


# -- equilibration ------------------------------------------------------------------------
#: exponent of a zero entry in :func:`_exponent_table` (sums with any scaling exponent
#: stay below _NONE // 2, so maxima need no test for zeros)
_NONE = -(1 << 30)


@_jit
def _exponent_table(M, q):
    """``math.frexp(v)[1]`` of every entry of ``[M q]`` (k x (k + 1); ``_NONE`` for
    zeros), from the bits where v is normal."""
    k = M.shape[0]
    ex = np.empty((k, k + 1), np.int64)
    mb = np.ascontiguousarray(M).reshape(k * k).view(np.int64)
    qb = np.ascontiguousarray(q).view(np.int64)
    for i in range(k):
        for j in range(k + 1):
            v = q[i] if j == k else M[i, j]
            b = ((qb[i] if j == k else mb[i * k + j]) >> 52) & 0x7FF
            if v == 0.0:
                ex[i, j] = _NONE
            elif b != 0:
                ex[i, j] = b - 1022
            else:
                ex[i, j] = math.frexp(v)[1]
    return ex


@_jit
def _balance(ex, iterations):
    """The exponents (r, c, t) of :func:`equilibrate_exponents` from the exponent table."""
    k = ex.shape[0]
    r = np.zeros(k, np.int64)
    cc = np.zeros(k + 1, np.int64)  # c, then t
    # rows to [1, 2) (full step: exact covariance under uniform scaling)
    for i in range(k):
        big = _NONE
        for j in range(k + 1):
            big = max(big, ex[i, j])
        if big > _NONE:
            r[i] = 1 - big
    best = np.empty(k + 1, np.int64)
    for _ in range(iterations):
        changed = False
        # columns (and the load column), half steps; rows advance together (vectorised)
        best[:] = _NONE
        for i in range(k):
            for j in range(k + 1):
                best[j] = max(best[j], ex[i, j] + r[i] + cc[j])
        for j in range(k + 1):
            step = -(best[j] // 2) if best[j] > _NONE // 2 else 0
            if step != 0:
                changed = True
                cc[j] += step
        # rows, half steps
        for i in range(k):
            b = _NONE
            for j in range(k + 1):
                b = max(b, ex[i, j] + cc[j])
            b += r[i]
            step = -(b // 2) if b > _NONE // 2 else 0
            if step != 0:
                changed = True
                r[i] += step
        if not changed:
            break
    return r, cc


#: 2^e for e = -1022 .. 1023 (index e + 1022); a constant inside compiled code
_POW2 = np.ldexp(1.0, np.arange(-1022, 1024))


@_jit
def equilibrate_exponents(M, q, iterations):
    """Integer exponents (r, c, t) of a power-of-two scaling of ``[M q]``.

    ``M' = 2^r_i M_ij 2^c_j`` and ``q' = 2^(r_i + t) q_i``.  The first step makes every
    row's largest entry lie in [1, 2), so a matrix scaled by any power of two (from
    2^-1074 to 2^1023) gives the same scaled matrix (and data of size 1 are left
    alone); Ruiz half-steps on rows and columns follow.  No exponent is clipped: the
    caller rounds the scaled entries that leave the normal range (and knows the scaled
    data are then not exact).
    """
    k = M.shape[0]
    r, cc = _balance(_exponent_table(M, q), iterations)
    return r, cc[:k].copy(), cc[k]


@_jit
def scale_data(M, q, iterations):
    """``(r, c, t, M', q', exact)``: the exponents of :func:`equilibrate_exponents`, the
    scaled data (``ldexp``, correctly rounded) and whether they are exact."""
    k = M.shape[0]
    ex = _exponent_table(M, q)
    r, cc = _balance(ex, iterations)
    Ms = np.empty((k, k))
    qs = np.empty(k)
    exact = True
    lo = cc.min()
    hi = cc.max()
    f = np.empty(k + 1)
    for i in range(k):
        ri = r[i]
        fast = -1020 <= ri + lo and ri + hi <= 1023
        if fast:
            # in the normal range scaling is an exact multiplication: whole rows at once
            bad = False
            for j in range(k + 1):
                e = ex[i, j] + ri + cc[j]
                bad |= (e > 1023) | ((e < -1020) & (e > _NONE // 2))
            fast = not bad
        if fast:
            for j in range(k + 1):
                f[j] = _POW2[ri + cc[j] + 1022]
            for j in range(k):
                Ms[i, j] = M[i, j] * f[j]
            qs[i] = q[i] * f[k]
            continue
        for j in range(k + 1):
            # ldexp rounds outside the normal range; the round trip tells whether exact
            v = q[i] if j == k else M[i, j]
            e = ri + cc[j]
            s = _ldexp(v, int(e))
            if v != 0.0 and _ldexp(s, int(-e)) != v:
                exact = False
            if j == k:
                qs[i] = s
            else:
                Ms[i, j] = s
    return r, cc[:k].copy(), cc[k], Ms, qs, exact


# -- Lemke ----------------------------------------------------------------------------------
# The tableau is condensed: only the k + 1 nonbasic columns of ``B^-1 [I | -M | -1]`` are
# stored, then ``B^-1 q`` (a basic variable's column is a unit vector), so a pivot updates
# k (k + 2) entries instead of k (2k + 2), with the same operations on them as the full
# tableau (the same path, bit for bit).  Variables: w_i = i, z_j = k + j, z0 = 2k.  The
# state ``S`` (one int array): ``S[0]`` the entering variable, ``S[1]`` the pivots so
# far, ``S[2:2+k]`` the basic variable of each row, ``S[2+k:]`` where each variable is:
# its tableau column (>= 0), or ``-1 - row`` when it is basic.
@_jit
def lemke_tableau(Ms, qs):
    """``[-M | -1 | q]``, the initial condensed tableau (all w basic)."""
    k = Ms.shape[0]
    T = np.empty((k, k + 2))
    for i in range(k):
        for j in range(k):
            T[i, j] = -Ms[i, j]
        T[i, k] = -1.0
        T[i, k + 1] = qs[i]
    return T


@_jit
def lemke_state(k):
    """The state ``S`` of the initial tableau (see the notes above)."""
    S = np.empty(3 * k + 3, np.int64)
    S[0] = 2 * k
    S[1] = 0
    for i in range(k):
        S[2 + i] = i
        S[2 + k + i] = -1 - i
        S[2 + 2 * k + i] = i
    S[2 + 3 * k] = k
    return S


@_jit
def _lexmin(T, S, rows, nrows, a, tol, prefer, first, cand, vals):
    """Lexicographically smallest row of ``(q~_i, (B^-1)_i) / a_i`` among ``rows[:nrows]``;
    ties within ``tol`` (relative) go to the next column; ``prefer`` wins a first-column
    tie.  ``first``: the initial pivot, whose divisor is d_i = 1.  ``cand`` (int) and
    ``vals`` (float): k-vectors of work space."""
    k = T.shape[0]
    last = T.shape[1] - 1
    for t in range(nrows):
        cand[t] = rows[t]
    nc = nrows
    for col in range(k + 1):
        # column l >= 1 is column l - 1 of B^-1: the tableau's column of w_(l-1) when it
        # is nonbasic, the unit vector of its row when it is basic
        src = last
        unit = -1
        if col > 0:
            src = S[2 + k + col - 1]
            if src < 0:
                unit = -1 - src
        m = math.inf
        for t in range(nc):
            i = cand[t]
            x = T[i, src] if src >= 0 else (1.0 if i == unit else 0.0)
            v = x / (1.0 if first else a[i])
            vals[t] = v
            if v < m:
                m = v
        lim = m + tol * max(1.0, abs(m))
        nn = 0
        for t in range(nc):
            if vals[t] <= lim:
                cand[nn] = cand[t]
                nn += 1
        nc = nn
        if col == 0 and prefer >= 0:
            for t in range(nc):
                if cand[t] == prefer:
                    return prefer
        if nc == 1:
            break
    return cand[0]


@_jit
def _pivot_on(T, S, row, entering, prow, col):
    """Exchange ``entering`` with the basic variable of ``row`` (``prow``, ``col``: work
    space for a row and a column)."""
    k, m = T.shape
    ce = S[2 + k + entering]
    left = S[2 + row]
    piv = T[row, ce]
    # the normalised pivot row in its own buffer: no aliasing with the rows updated, so
    # the update loop vectorises (divided, not multiplied by 1/piv: no overflow); column
    # ce then holds the leaving variable's column, 1/piv in the pivot row
    for j in range(m):
        prow[j] = T[row, j] / piv
    inv = 1.0 / piv
    prow[ce] = inv
    for i in range(k):
        col[i] = T[i, ce]
    for j in range(m):
        T[row, j] = prow[j]
    for i in range(k):
        if i != row:
            f = col[i]
            if f != 0.0:
                for j in range(m):
                    T[i, j] -= f * prow[j]
                T[i, ce] = -(f * inv)
            else:
                T[i, ce] = 0.0
    S[2 + row] = entering
    S[2 + k + entering] = -1 - row
    S[2 + k + left] = ce


@_jit
def lemke_start(T, S, tol):
    """First pivot of Lemke's method: z0 enters where ``q_i`` is lexicographically most
    negative."""
    k = T.shape[0]
    rows = np.arange(k)
    work = np.empty(3 * k + 2)
    leave = _lexmin(T, S, rows, k, T[:, k], tol, -1, True, rows.copy(),
                    work[:k])  # (divisors unused)
    _pivot_on(T, S, leave, 2 * k, work[k:2 * k + 2], work[2 * k + 2:])
    S[0] = leave + k  # the complement of the w that left
    S[1] = 1


@_jit
def lemke_run(T, S, tol, max_pivots, chunk):
    """Up to ``chunk`` complementary pivots; returns a LEMKE_* code (CONTINUE when the
    chunk ran out, so the caller can look at its clock)."""
    k = T.shape[0]
    z0 = 2 * k
    rows = np.empty(2 * k, np.int64)
    work = np.empty(3 * k + 2)
    vals, prow, col = work[:k], work[k:2 * k + 2], work[2 * k + 2:]
    cand = rows[k:]
    for _ in range(chunk):
        if S[1] >= max_pivots:
            return LEMKE_MAX_PIVOTS
        entering = S[0]
        a = T[:, S[2 + k + entering]]
        amax = 0.0
        for i in range(k):
            amax = max(amax, abs(a[i]))
        if not amax < math.inf:
            return LEMKE_NONFINITE
        thr = tol * max(amax, 1e-300)
        nr = 0
        for i in range(k):
            if a[i] > thr:
                rows[nr] = i
                nr += 1
        if nr == 0:
            return LEMKE_RAY
        z0_row = -1 - S[2 + k + z0]  # z0 is basic until it leaves
        prefer = -1
        for t in range(nr):
            if rows[t] == z0_row:
                prefer = z0_row
        leave = _lexmin(T, S, rows, nr, a, tol, prefer, False, cand, vals)
        left = S[2 + leave]
        _pivot_on(T, S, leave, entering, prow, col)
        S[1] += 1
        if left == z0:
            return LEMKE_SOLUTION
        S[0] = left + k if left < k else left - k
    return LEMKE_CONTINUE


@_jit
def lemke_solution(T, S):
    """The z of the final basis (``max(value, 0)``) and its support mask."""
    k = T.shape[0]
    z = np.zeros(k)
    inside = np.zeros(k, np.bool_)
    for i in range(k):
        v = S[2 + i]
        if k <= v < 2 * k:
            z[v - k] = max(T[i, k + 1], 0.0)
            inside[v - k] = True
    return z, inside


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
    return _verify(K, b, E, e, np.empty((0, 0)), np.empty(0))


@_jit
def _verify(K, b, E, e, R0, u0):
    """:func:`verify_system`, trying first the approximate inverse ``R0`` and solution
    ``u0`` when given (n x n and n: Lemke's final tableau holds ``K^-1`` for free).  The
    bounds hold for any R and u~, only their quality matters; without them, or when
    ``R0`` does not give ``||I - R0 K|| < 1``, both come from the LU.  The work arrays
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
    vecs = W[o:o + 15 * n].reshape((15, n))
    o += 15 * n
    u, prow, kabs, crow, zero, y, r, rl, rb, negu, negy, d, err, ut, lut = (
        vecs[0], vecs[1], vecs[2], vecs[3], vecs[4], vecs[5], vecs[6], vecs[7], vecs[8],
        vecs[9], vecs[10], vecs[11], vecs[12], vecs[13], vecs[14])
    mvecs = W[o:o + 3 * m].reshape((3, m))
    o += 3 * m
    v, vb, vl = mvecs[0], mvecs[1], mvecs[2]
    scratch = W[o:o + 3 * max(n, m)]
    u[:] = 0.0
    v[:] = 0.0
    for i in range(n):
        if not _in_range(b[i]):
            return 0, u, v, 0, False
        for j in range(n):
            if not _in_range(K[i, j]):
                return 0, u, v, 0, False
    for i in range(m):
        if not _in_range(e[i]):
            return 0, u, v, 0, False
        for j in range(n):
            if not _in_range(E[i, j]):
                return 0, u, v, 0, False
    LU[:, :] = K
    perm = np.arange(n)
    parity = _lu(LU, perm, prow) if n else 1
    if parity == 0:
        return 0, u, v, 0, False
    for i in range(n):
        for j in range(n):
            if not _in_range(LU[i, j]):
                return 0, u, v, 0, False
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
                    ok = ok and abs(x) <= _LARGE
            if not ok:
                continue
        else:
            _lu_inverse(LU, perm, R)
            for i in range(n):
                for j in range(n):
                    if not _in_range(R[i, j]):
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
    zero[:] = 0.0
    for j in range(n):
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
        if not (_in_range(u[j]) and _in_range(y[j])):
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
    sign = 0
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
    if pos and sign != 0:
        return 1, u, v, sign, rounded
    if neg:
        return -1, u, v, sign, rounded
    return 0, u, v, sign, rounded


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


# -- whole steps, so that the Python side makes one call each ------------------------------
@_jit
def verify_pattern(Ms, qs, inside, r, c, t):
    """:func:`verify_system` for the pattern ``a = {i : inside[i]}`` of the scaled LCP:
    ``K = M'_aa``, ``b = -q'_a``, ``E = M'_ra``, ``e = q'_r``.

    Returns ``(code, z, w, sign, floats_ok)`` with z, w unscaled (``z_j = 2^(c_j - t)
    z'_j``, ``w_i = 2^(-r_i - t) w'_i``; zero off the support, resp. on a) and
    ``floats_ok``: every value is the proven correct rounding and a normal float.
    """
    return _verify_pattern(Ms, qs, inside, r, c, t, np.empty((0, 0)), np.empty(0, np.int64))


@_jit
def _verify_pattern(Ms, qs, inside, r, c, t, T, S):
    """:func:`verify_pattern`; with Lemke's final tableau ``T`` and state ``S`` (not
    empty) on the same scaled data, the verification starts from the inverse and the
    solution they hold: ``(M'_aa)^-1`` is minus the block of ``B^-1`` in the rows of
    z_a and the columns of w_a, and ``z'_a`` the basic values."""
    k = Ms.shape[0]
    n = 0
    for i in range(k):
        if inside[i]:
            n += 1
    a = np.empty(n, np.int64)
    rest = np.empty(k - n, np.int64)
    na = 0
    nr = 0
    for i in range(k):
        if inside[i]:
            a[na] = i
            na += 1
        else:
            rest[nr] = i
            nr += 1
    K = np.empty((n, n))
    b = np.empty(n)
    E = np.empty((k - n, n))
    e = np.empty(k - n)
    for s in range(n):
        b[s] = -qs[a[s]]
        for u in range(n):
            K[s, u] = Ms[a[s], a[u]]
    for s in range(k - n):
        e[s] = qs[rest[s]]
        for u in range(n):
            E[s, u] = Ms[rest[s], a[u]]
    R0 = np.empty((0, 0))
    u0 = np.empty(0)
    if T.shape[0] == k and n:
        R0 = np.empty((n, n))
        u0 = np.empty(n)
        last = T.shape[1] - 1
        for s in range(n):
            row = -1 - S[2 + 2 * k + a[s]]  # the row of z_(a_s)
            col_ok = row >= 0
            for x in range(n):
                col = S[2 + k + a[x]]  # the column of w_(a_x)
                col_ok = col_ok and col >= 0
                R0[s, x] = -T[row, col] if col_ok else 0.0
            u0[s] = T[row, last] if col_ok else 0.0
            if not col_ok:
                R0 = np.empty((0, 0))
                break
    code, u, v, sign, rounded = _verify(K, b, E, e, R0, u0)
    z = np.zeros(k)
    w = np.zeros(k)
    ok = rounded
    tiny = 2.0 ** -1022
    for s in range(n):
        x = _ldexp(u[s], int(c[a[s]] - t))
        z[a[s]] = x
        if not (abs(x) >= tiny and abs(x) < math.inf):
            ok = False
    for s in range(k - n):
        x = _ldexp(v[s], int(-r[rest[s]] - t))
        w[rest[s]] = x
        if not (abs(x) >= tiny and abs(x) < math.inf):
            ok = False
    return code, z, w, sign, ok


@_jit
def lcp_residual(M, q, z, w):
    """:meth:`ncopt.LCP.residual` in one pass (nan when something overflows; the caller
    then takes the overflow-proof path): each row's error and w_i relative to the size
    of that row's terms, z relative to max |z|."""
    k = M.shape[0]
    zmax = 0.0
    for i in range(k):
        zmax = max(zmax, abs(z[i]))
    worst = 0.0
    for i in range(k):
        s = q[i]
        terms = abs(q[i])  # the size of what w_i is made of
        for j in range(k):
            t = M[i, j] * z[j]
            s += t
            terms += abs(t)
        err = abs(w[i] - s)
        scale = max(terms, abs(w[i]))
        if not (err < math.inf and scale < math.inf):
            return math.nan
        zr = abs(z[i]) / zmax if zmax > 0 else 0.0
        wr = abs(w[i]) / scale if scale > 0 else 0.0
        v = min(zr, wr)
        if z[i] < 0:
            v = max(v, zr)
        if w[i] < 0:
            v = max(v, wr)
        if scale > 0:
            v = max(v, err / (terms + abs(w[i])))
        worst = max(worst, v)
    return worst


@_jit
def lemke_fast(M, q, tol, max_pivots, chunk, iterations, verify):
    """Scaling, Lemke's pivots (up to ``chunk``), the verified solve and the residual, in
    one call.

    Returns ``(code, vcode, sign, floats_ok, pivots, residual, values, support)``
    (scalars, then two arrays: what a compiled function hands back costs a boxing
    each): ``code`` a LEMKE_* code (on CONTINUE the caller goes on with the chunked
    path); ``vcode, sign, floats_ok`` those of :func:`verify_pattern` for the final
    basis, started from its tableau (``vcode = 0`` when it did not run: ``verify``
    False, or the scaled data are not exact); ``residual`` :func:`lcp_residual` of the
    verified z, w on the unscaled data (NaN when not verified); ``values = [z, w]``
    unscaled (z the basis's values, the verified ones when verified); ``support`` the
    final basis's support, ascending.
    """
    r, c, t, Ms, qs, exact = scale_data(M, q, iterations)
    k = M.shape[0]
    values = np.zeros(2 * k)
    residual = math.nan
    trivial = True
    for i in range(k):
        if not qs[i] >= 0.0:
            trivial = False
    inside = np.zeros(k, np.bool_)
    code = LEMKE_SOLUTION
    pivots = 0
    T = np.empty((0, 0))
    S = np.empty(0, np.int64)
    if not trivial:
        T = lemke_tableau(Ms, qs)
        S = lemke_state(k)
        lemke_start(T, S, tol)
        code = lemke_run(T, S, tol, max_pivots, chunk)
        pivots = S[1]
        if code == LEMKE_SOLUTION:
            zs, inside = lemke_solution(T, S)
            for i in range(k):
                values[i] = _ldexp(zs[i], int(c[i] - t))
    vcode, sign, ok = 0, 0, False
    if code == LEMKE_SOLUTION and exact and verify:
        vcode, z, w, sign, ok = _verify_pattern(Ms, qs, inside, r, c, t, T, S)
        if vcode == 1:
            for i in range(k):
                values[i] = z[i]
                values[k + i] = w[i]
            residual = lcp_residual(M, q, z, w)
    n = 0
    for i in range(k):
        if inside[i]:
            n += 1
    support = np.empty(n, np.int64)
    n = 0
    for i in range(k):
        if inside[i]:
            support[n] = i
            n += 1
    return code, vcode, sign, ok, pivots, residual, values, support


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
            bs[i] = _ldexp(bs[i], int(e))
            for j in range(n):
                Ks[i, j] = _ldexp(Ks[i, j], int(e))
    ce = np.zeros(n, np.int64)
    for j in range(n):
        big = 0.0
        for i in range(n):
            big = max(big, abs(Ks[i, j]))
        if big > 0.0 and big < math.inf:
            ce[j] = 1 - math.frexp(big)[1]
            for i in range(n):
                Ks[i, j] = _ldexp(Ks[i, j], int(ce[j]))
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
        val = _ldexp(x[i], int(ce[i]))
        if not (abs(val) >= tiny and abs(val) < math.inf):
            ok = False
        if inside[i]:
            z[i] = val
        else:
            w[i] = val
    return code, z, w, sign, ok


# -- which copy to run ---------------------------------------------------------------------
#: Problems with at least this many pairs run the compiled twin; smaller ones run plain
#: Python unless the twin is already loaded in this process.
COMPILE_FROM = 12
#: ``NCOPT_KERNELS=python`` or ``compiled`` forces one copy (tests, benchmarks).
_FORCE = __import__("os").environ.get("NCOPT_KERNELS", "auto")


def twin_of(name: str, path: str):
    """The module at ``path`` loaded (once) a second time as ``name`` -- the compiled twin
    of a kernels module that compiles itself under that name -- or None without numba."""
    import importlib.util
    import sys

    mod = sys.modules.get(name)
    if mod is None:
        spec = importlib.util.spec_from_file_location(name, path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        try:
            spec.loader.exec_module(mod)
        except ImportError:  # pragma: no cover - numba is a dependency
            del sys.modules[name]
            return None
    return mod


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


if not COMPILED:
    for _name in KERNELS:
        globals()[_name] = _quiet(globals()[_name])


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
