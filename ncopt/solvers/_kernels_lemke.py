"""Compiled Lemke pivots on a condensed tableau, and the one-call fast path.

:func:`lemke_fast` does in one compiled call what ``solve(lcp, method="lemke")`` needs
for float data: the power-of-two scaling (:mod:`._kernels_scale`), the lexicographic
complementary pivots, the verified solve of the final basis's pattern read in place
from the final tableau (:mod:`._kernels_final`; :mod:`._kernels_verify` when its
inverse does not serve) and the residual, on one work array; :func:`lemke_fast_work`
(the lean path's, k <= 62) on the caller's arrays.  Every kernel of that path
allocates nothing and is compiled without reference counting (``jit_for(...,
borrowing=True)``): numba counts a reference to each array argument of a call and
each view, an atomic operation each (15-30 ns a view or argument; two calls a pivot
with three or four arrays each cost as much as the pivot at k = 5).

References
----------
C. E. Lemke, "Bimatrix equilibrium points and mathematical programming", Management
Sci. 11 (1965); R. W. Cottle, J.-S. Pang, R. E. Stone, *The Linear Complementarity
Problem* (1992), sections 4.4 and 4.9 (lexicographic degeneracy resolution).
"""

from __future__ import annotations

import math

import numpy as np

from ._jitting import jit_for, sibling

_jit = jit_for(__name__)
#: the kernels that allocate no array: no reference counting of their arguments
_borrow = jit_for(__name__, borrowing=True)

_scale = sibling(__name__, __file__, "ncopt.solvers._kernels_scale")
_verify = sibling(__name__, __file__, "ncopt.solvers._kernels_verify")
_final = sibling(__name__, __file__, "ncopt.solvers._kernels_final")

__all__ = ["lemke_tableau", "lemke_state", "lemke_start", "lemke_run", "lemke_solution",
           "verify_pattern", "verify_final_pattern", "lcp_residual", "lemke_fast",
           "lemke_fast_work", "lemke_fallback", "work_size",
           "LEMKE_CONTINUE", "LEMKE_SOLUTION", "LEMKE_RAY", "LEMKE_MAX_PIVOTS",
           "LEMKE_NONFINITE"]

LEMKE_CONTINUE, LEMKE_SOLUTION, LEMKE_RAY, LEMKE_MAX_PIVOTS, LEMKE_NONFINITE = 0, 1, 2, 3, 4


# -- Lemke ----------------------------------------------------------------------------------
# The tableau is condensed: only the k + 1 nonbasic columns of ``B^-1 [I | -M | -1]`` are
# stored, then ``B^-1 q`` (a basic variable's column is a unit vector), so a pivot updates
# k (k + 2) entries instead of k (2k + 2), with the same operations on them as the full
# tableau (the same path, bit for bit).  It is stored transposed, ``T[c, i]`` the entry of
# row i in column c: the ratio tests and the pivot read columns, which are then
# contiguous, and the update runs down columns (both vectorise).  Variables: w_i = i,
# z_j = k + j, z0 = 2k.  The state ``S`` (one int array): ``S[0]`` the entering
# variable, ``S[1]`` the pivots so far, ``S[2:2+k]`` the basic variable of each row,
# ``S[2+k:]`` where each variable is: its tableau column (>= 0), or ``-1 - row`` when it
# is basic.
@_jit
def lemke_tableau(Ms, qs):
    """``[-M | -1 | q]`` transposed, the initial condensed tableau (all w basic)."""
    k = Ms.shape[0]
    T = np.empty((k + 2, k))
    for j in range(k):
        for i in range(k):
            T[j, i] = -Ms[i, j]
    for i in range(k):
        T[k, i] = -1.0
        T[k + 1, i] = qs[i]
    return T


@_jit
def lemke_state(k):
    """The state ``S`` of the initial tableau (see the notes above)."""
    S = np.empty(3 * k + 3, np.int64)
    _init_state(S, k)
    return S


@_borrow
def _init_state(S, k):
    S[0] = 2 * k
    S[1] = 0
    for i in range(k):
        S[2 + i] = i
        S[2 + k + i] = -1 - i
        S[2 + 2 * k + i] = i
    S[2 + 3 * k] = k


# The work space of the pivots, no views (numba keeps the reference counting of a view
# made in a kernel with branches, 15-30 ns each, as much as a row of a pivot at k = 5):
# ``I`` an int array, the candidate rows at ``I[co:co + k]``; ``W`` a float array of
# rows (at least 5, k + 2 wide), ratios in ``W[_VALS]``, the pivot row ``W[_PROW]``
# and column ``W[_PCOL]`` (rows 0 and 1 serve the scaling: q', then 2^(r_i + c_j)).
_QS, _POWS, _VALS, _PROW, _PCOL = range(5)


@_borrow
def _lexmin(T, S, tol, I, co, W):
    """Lexicographically smallest row of ``(q~_i, (B^-1)_i)`` among all rows (Lemke's
    first pivot: the divisors are d_i = 1); ties within ``tol`` (relative) go to the
    next column."""
    k = T.shape[1]
    m = math.inf
    for i in range(k):
        I[co + i] = i
        v = T[k + 1, i]
        W[_VALS, i] = v
        if v < m:
            m = v
    return _lex_ties(T, S, I, co, k, k, tol, -1, True, W, m)


@_borrow
def _lex_ties(T, S, I, co, nc, a, tol, prefer, first, W, m):
    """:func:`_lexmin` from its first column's ratios: ``W[_VALS, :nc]`` of the rows
    ``I[co:co + nc]``, ``m`` their least (so that Lemke's loop computes them while it
    picks the candidate rows), divisors the tableau's column ``T[a]`` (unless
    ``first``); ``prefer`` wins a first-column tie."""
    k = T.shape[1]
    for col in range(k + 1):
        if col > 0:
            # column l >= 1 is column l - 1 of B^-1: the tableau's column of w_(l-1)
            # when it is nonbasic, the unit vector of its row when it is basic
            src = S[2 + k + col - 1]
            unit = -1 - src if src < 0 else -1
            m = math.inf
            for t in range(nc):
                i = I[co + t]
                x = T[src, i] if src >= 0 else (1.0 if i == unit else 0.0)
                v = x / (1.0 if first else T[a, i])
                W[_VALS, t] = v
                if v < m:
                    m = v
        lim = m + tol * max(1.0, abs(m))
        nn = 0
        for t in range(nc):
            if W[_VALS, t] <= lim:
                I[co + nn] = I[co + t]
                nn += 1
        nc = nn
        if col == 0 and prefer >= 0:
            for t in range(nc):
                if I[co + t] == prefer:
                    return prefer
        if nc == 1:
            break
    return I[co]


@_borrow
def _pivot_on(T, S, row, entering, W):
    """Exchange ``entering`` with the basic variable of ``row`` (the rows k + 2 on of
    T, if any, are not the tableau's: left alone)."""
    k = T.shape[1]
    m = k + 2
    ce = S[2 + k + entering]
    left = S[2 + row]
    piv = T[ce, row]
    # the normalised pivot row in its own buffer (divided, not multiplied by 1/piv: no
    # overflow) and the pivot column in another: no aliasing with the entries updated;
    # column ce then holds the leaving variable's column, 1/piv in the pivot row
    for j in range(m):
        W[_PROW, j] = T[j, row] / piv
    inv = 1.0 / piv
    W[_PROW, ce] = inv
    for i in range(k):
        W[_PCOL, i] = T[ce, i]
    W[_PCOL, row] = 0.0  # the pivot row is written apart
    for j in range(m):
        p = W[_PROW, j]
        if j == ce:
            for i in range(k):
                f = W[_PCOL, i]
                T[j, i] = -(f * inv) if f != 0.0 else 0.0
        elif p != 0.0:
            # rows with f = 0 keep their entry (a select: the loop still vectorises)
            for i in range(k):
                f = W[_PCOL, i]
                T[j, i] = T[j, i] - f * p if f != 0.0 else T[j, i]
        T[j, row] = p
    S[2 + row] = entering
    S[2 + k + entering] = -1 - row
    S[2 + k + left] = ce


@_jit
def lemke_start(T, S, tol):
    """First pivot of Lemke's method: z0 enters where ``q_i`` is lexicographically most
    negative."""
    k = T.shape[1]
    _start(T, S, tol, np.empty(k, np.int64), 0, np.empty((5, k + 2)))


@_borrow
def _start(T, S, tol, I, co, W):
    """:func:`lemke_start` with its work space (see the notes above)."""
    k = T.shape[1]
    leave = _lexmin(T, S, tol, I, co, W)
    _pivot_on(T, S, leave, 2 * k, W)
    S[0] = leave + k  # the complement of the w that left
    S[1] = 1


@_jit
def lemke_run(T, S, tol, max_pivots, chunk):
    """Up to ``chunk`` complementary pivots; returns a LEMKE_* code (CONTINUE when the
    chunk ran out, so the caller can look at its clock)."""
    k = T.shape[1]
    return _run(T, S, tol, max_pivots, chunk, np.empty(k, np.int64), 0,
                np.empty((5, k + 2)))


@_borrow
def _run(T, S, tol, max_pivots, chunk, I, co, W):
    """:func:`lemke_run` with its work space (see the notes above)."""
    k = T.shape[1]
    z0 = 2 * k
    for _ in range(chunk):
        if S[1] >= max_pivots:
            return LEMKE_MAX_PIVOTS
        entering = S[0]
        a = S[2 + k + entering]  # its column in the tableau
        amax = 0.0
        for i in range(k):
            amax = max(amax, abs(T[a, i]))
        if not amax < math.inf:
            return LEMKE_NONFINITE
        thr = tol * max(amax, 1e-300)
        z0_row = -1 - S[2 + k + z0]  # z0 is basic until it leaves
        # the candidate rows, their first ratios q~_i / a_i and the least, in one pass
        prefer = -1
        nr = 0
        m = math.inf
        for i in range(k):
            x = T[a, i]
            if x > thr:
                v = T[k + 1, i] / x  # q~_i / a_i
                I[co + nr] = i
                W[_VALS, nr] = v
                nr += 1
                if v < m:
                    m = v
                if i == z0_row:
                    prefer = i
        if nr == 0:
            return LEMKE_RAY
        leave = _lex_ties(T, S, I, co, nr, a, tol, prefer, False, W, m)
        left = S[2 + leave]
        _pivot_on(T, S, leave, entering, W)
        S[1] += 1
        if left == z0:
            return LEMKE_SOLUTION
        S[0] = left + k if left < k else left - k
    return LEMKE_CONTINUE


@_jit
def lemke_solution(T, S):
    """The z of the final basis (``max(value, 0)``) and its support mask."""
    k = T.shape[1]
    z = np.zeros(k)
    inside = np.zeros(k, np.bool_)
    for i in range(k):
        v = S[2 + i]
        if k <= v < 2 * k:
            z[v - k] = max(T[k + 1, i], 0.0)
            inside[v - k] = True
    return z, inside



# -- whole steps, so that the Python side makes one call each ------------------------------
@_jit
def verify_pattern(Ms, qs, inside, r, c, t):
    """:func:`verify_system` for the pattern ``a = {i : inside[i]}`` of the scaled LCP:
    ``K = M'_aa``, ``b = -q'_a``, ``E = M'_ra``, ``e = q'_r``.

    Returns ``(code, z, w, sign, floats_ok)`` with z, w unscaled (``z_j = 2^(c_j - t)
    z'_j``, ``w_i = 2^(-r_i - t) w'_i``; zero off the support, resp. on a) and
    ``floats_ok``: every value is the proven correct rounding and a normal float.
    """
    return verify_final_pattern(Ms, qs, inside, r, c, t, np.empty((0, 0)),
                                np.empty(0, np.int64), True)


@_jit
def verify_final_pattern(Ms, qs, inside, r, c, t, T, S, signed=True):
    """:func:`verify_pattern`; with Lemke's final tableau ``T`` and state ``S`` (not
    empty) on the same scaled data, the verification starts from the inverse and the
    solution they hold: ``(M'_aa)^-1`` is minus the block of ``B^-1`` in the rows of
    z_a and the columns of w_a, and ``z'_a`` the basic values.  ``signed`` False: the
    sign is not computed (0), see :func:`ncopt.solvers._kernels_verify.verify_core`."""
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
    if T.shape[1] == k and n:
        R0 = np.empty((n, n))
        u0 = np.empty(n)
        last = T.shape[0] - 1
        for s in range(n):
            row = -1 - S[2 + 2 * k + a[s]]  # the row of z_(a_s)
            col_ok = row >= 0
            for x in range(n):
                col = S[2 + k + a[x]]  # the column of w_(a_x)
                col_ok = col_ok and col >= 0
                R0[s, x] = -T[col, row] if col_ok else 0.0
            u0[s] = T[last, row] if col_ok else 0.0
            if not col_ok:
                R0 = np.empty((0, 0))
                break
    code, u, v, sign, rounded = _verify.verify_core(K, b, E, e, R0, u0, signed)
    z = np.zeros(k)
    w = np.zeros(k)
    ok = rounded
    tiny = 2.0 ** -1022
    for s in range(n):
        x = _scale.ldexp(u[s], int(c[a[s]] - t))
        z[a[s]] = x
        if not (abs(x) >= tiny and abs(x) < math.inf):
            ok = False
    for s in range(k - n):
        x = _scale.ldexp(v[s], int(-r[rest[s]] - t))
        w[rest[s]] = x
        if not (abs(x) >= tiny and abs(x) < math.inf):
            ok = False
    return code, z, w, sign, ok


@_jit
def lcp_residual(M, q, z, w):
    """:meth:`ncopt.LCP.residual` in one pass (nan when something overflows; the caller
    then takes the overflow-proof path): each row's error and w_i relative to the size
    of that row's terms, z relative to max |z|."""
    return _residual(M, q, z, 0, w, 0, np.empty(M.shape[0], np.int64), 0)


@_borrow
def _residual(M, q, Z, zo, W, wo, I, no):
    """:func:`lcp_residual` of ``z = Z[zo:zo + k]``, ``w = W[wo:wo + k]`` (no views
    made), ``I[no:no + k]`` ints of work space."""
    k = M.shape[0]
    zmax = 0.0
    n = 0  # the support of z: a zero z_j adds a zero term (M finite; only the sign of a
    #        zero sum may differ, and |.| drops it)
    for i in range(k):
        zmax = max(zmax, abs(Z[zo + i]))
        if Z[zo + i] != 0.0:
            I[no + n] = i
            n += 1
    worst = 0.0
    for i0 in range(0, k, 4):
        # four rows at a time (the last repeated past k): four independent chains of
        # additions, each row's terms in its own order (the floats of one at a time)
        i1, i2, i3 = min(i0 + 1, k - 1), min(i0 + 2, k - 1), min(i0 + 3, k - 1)
        s0, s1, s2, s3 = q[i0], q[i1], q[i2], q[i3]
        # the size of what w_i is made of
        t0, t1, t2, t3 = abs(q[i0]), abs(q[i1]), abs(q[i2]), abs(q[i3])
        for u in range(n):
            j = I[no + u]
            zj = Z[zo + j]
            x0, x1, x2, x3 = M[i0, j] * zj, M[i1, j] * zj, M[i2, j] * zj, M[i3, j] * zj
            s0, s1, s2, s3 = s0 + x0, s1 + x1, s2 + x2, s3 + x3
            t0, t1, t2, t3 = t0 + abs(x0), t1 + abs(x1), t2 + abs(x2), t3 + abs(x3)
        for r in range(min(4, k - i0)):
            s = s0 if r == 0 else (s1 if r == 1 else (s2 if r == 2 else s3))
            terms = t0 if r == 0 else (t1 if r == 1 else (t2 if r == 2 else t3))
            wi = W[wo + i0 + r]
            zi = Z[zo + i0 + r]
            err = abs(wi - s)
            scale = max(terms, abs(wi))
            if not (err < math.inf and scale < math.inf):
                return math.nan
            zr = abs(zi) / zmax if zmax > 0 else 0.0
            wr = abs(wi) / scale if scale > 0 else 0.0
            v = min(zr, wr)
            if zi < 0:
                v = max(v, zr)
            if wi < 0:
                v = max(v, wr)
            if scale > 0:
                v = max(v, err / (terms + abs(wi)))
            worst = max(worst, v)
    return worst


# The work space of the one-call path is ONE float array (an allocation costs ~40 ns, a
# tenth of a pivot), carved by :func:`_fast_work` -- views made in a borrowing kernel
# cost nothing -- into four: the tableau above M'^T above the verification's work space
# (``TM``), the floats of the scaling and the pivots (``W``), and, in the same bytes
# read as ints, the state at 0, then the candidate rows, the pattern a, where each z_j
# is basic and the residual's work space (``IW``), then the exponents (``E``).
@_jit
def work_size(k):
    """Floats (8 bytes each) of the work space of :func:`_fast_work` for k pairs."""
    return (3 * k + 18) * k + 5 * (k + 2) + 7 * k + 3 + (k + 3) * (k + 1)


@_borrow
def _fast_work(M, q, tol, max_pivots, chunk, iterations, verify, B, values):
    """:func:`_fast` on the work space ``B`` (:func:`work_size` floats), the values
    into ``values`` (2k floats, zeroed here); returns its scalars, the support's size
    and, for k <= 62, its bit mask (bit j set iff j is in it; else 0)."""
    k = M.shape[0]
    nt, nw, ni = (3 * k + 18) * k, 5 * (k + 2), 7 * k + 3
    TM = B[:nt].reshape((3 * k + 18, k))
    W = B[nt:nt + nw].reshape((5, k + 2))
    ints = B[nt + nw:].view(np.int64)
    IW = ints[:ni]
    E = ints[ni:].reshape((k + 3, k + 1))
    for i in range(2 * k):
        values[i] = 0.0
    code, vcode, ok, fallback, pivots, residual, n = _fast(M, q, tol, max_pivots, chunk,
                                                           iterations, verify, IW, E, TM,
                                                           W, values)
    mask = 0
    if k <= 62:
        for s in range(n):
            mask |= 1 << int(IW[4 * k + 3 + s])  # int: a Python int in the plain copy
    return code, vcode, ok, fallback, pivots, residual, n, mask


@_jit
def _fallback(M, q, B, values):
    """The LU path (it allocates) when the tableau's inverse did not serve
    :func:`_fast_work`, on its work space ``B``: ``(vcode, sign, floats_ok,
    residual)``."""
    k = M.shape[0]
    nt, nw, ni = (3 * k + 18) * k, 5 * (k + 2), 7 * k + 3
    TM = B[:nt].reshape((3 * k + 18, k))
    W = B[nt:nt + nw].reshape((5, k + 2))
    ints = B[nt + nw:].view(np.int64)
    E = ints[ni:].reshape((k + 3, k + 1))
    vcode, sign, ok = _lu_fallback(TM, W, ints, 5 * k + 3, E, values)
    residual = math.nan
    if vcode == 1:
        residual = _residual(M, q, values, 0, values, k, ints, 6 * k + 3)
    return vcode, sign, ok, residual


@_jit
def lemke_fast(M, q, tol, max_pivots, chunk, iterations, verify):
    """Scaling, Lemke's pivots (up to ``chunk``), the verified solve and the residual, in
    one call.

    Returns ``(code, vcode, sign, floats_ok, pivots, residual, values, support)``
    (scalars, then two arrays: what a compiled function hands back costs a boxing
    each): ``code`` a LEMKE_* code (on CONTINUE the caller goes on with the chunked
    path); ``vcode, sign, floats_ok`` those of :func:`verify_pattern` for the final
    basis, started from its tableau (``vcode = 0`` when it did not run: ``verify``
    False, or the scaled data are not exact; ``sign`` 0 unless the LU path ran) --
    computed in place by :func:`ncopt.solvers._kernels_final.verify_basis`, which
    returns the same floats as ``verify_final_pattern(..., T, S, False)``, and by that
    LU path when the tableau's inverse does not serve; ``residual`` :func:`lcp_residual` of the
    verified z, w on the unscaled data (NaN when not verified); ``values = [z, w]``
    unscaled (z the basis's values, the verified ones when verified); ``support`` the
    final basis's support, ascending.
    """
    k = M.shape[0]
    values = np.empty(2 * k)
    B = np.empty(work_size(k))
    code, vcode, ok, fallback, pivots, residual, n, _ = _fast_work(
        M, q, tol, max_pivots, chunk, iterations, verify, B, values)
    sign = 0
    if fallback:
        vcode, sign, ok, residual = _fallback(M, q, B, values)
    ints = B[(3 * k + 18) * k + 5 * (k + 2):].view(np.int64)
    support = np.empty(n, np.int64)
    for s in range(n):
        support[s] = ints[4 * k + 3 + s]
    return code, vcode, sign, ok, pivots, residual, values, support


@_borrow
def lemke_fast_work(M, q, tol, max_pivots, chunk, iterations, values, work):
    """:func:`lemke_fast` (``verify`` True) for k <= 62 with the least to box: the
    caller's arrays ``values`` (2k floats: the values, written here) and ``work``
    (:func:`work_size` floats of work space) -- so that nothing is allocated and the
    kernel, compiled without reference counting, takes its arrays as they are (an
    array that numba must count costs ~0.1 us to take, one made here ~0.3 to hand
    back).  Returns ``(code, vcode, floats_ok, fallback, pivots, residual, mask)``,
    scalars only: ``residual`` NaN (not computed: :func:`lcp_residual` of the values,
    the same floats, is the caller's when it needs it -- Lemke's lean path on first
    read of its solution) unless the LU path ran; ``mask`` the support (bit j set iff
    j is in it); ``fallback`` True
    when the tableau's inverse did not serve the verification, which then is the
    caller's to finish with :func:`lemke_fallback` (the LU path allocates)."""
    k = M.shape[0]
    if not (k <= 62 and values.shape[0] == 2 * k and work.shape[0] >= work_size(k)
            and q.shape[0] == k and M.shape[1] == k):
        # (an internal invariant: the kernel writes where it is told, nothing counted)
        raise AssertionError("lemke_fast_work: k <= 62, 2k values and work_size(k) floats")
    code, vcode, ok, fallback, pivots, residual, n, mask = _fast_work(
        M, q, tol, max_pivots, chunk, iterations, 2, work, values)
    return code, vcode, ok, fallback, pivots, residual, mask


@_jit
def lemke_fallback(M, q, work, values):
    """The LU path after :func:`lemke_fast_work` answered ``fallback``, on its work
    space and values: ``(vcode, sign, floats_ok, residual)``, the values rewritten on
    vcode 1."""
    return _fallback(M, q, work, values)


@_borrow
def _fast(M, q, tol, max_pivots, chunk, iterations, verify, IW, E, TM, W, values):
    """:func:`lemke_fast` on its work space, allocating nothing (so compiled without
    reference counting); returns its scalars, ``fallback`` (the tableau's inverse did
    not serve the verification: the caller runs the LU path) and the support's size
    (the support in ``IW[4k + 3:]``).  ``verify``: False, True, or 2 to verify without
    the residual (NaN)."""
    k = M.shape[0]
    co, ao, wo, no = 3 * k + 3, 4 * k + 3, 5 * k + 3, 6 * k + 3
    exact = _scale.scale_into(M, q, iterations, E, W, TM, k + 2, True)
    t = E[k + 1, k]
    residual = math.nan
    trivial = True
    for i in range(k):
        IW[wo + i] = -1
        if not W[_QS, i] >= 0.0:
            trivial = False
    code = LEMKE_SOLUTION
    pivots = 0
    n = 0
    if not trivial:
        for j in range(k):  # the tableau [-M' | -1 | q'] transposed
            for i in range(k):
                TM[j, i] = -TM[k + 2 + j, i]
        for i in range(k):
            TM[k, i] = -1.0
            TM[k + 1, i] = W[_QS, i]
        _init_state(IW, k)
        _start(TM, IW, tol, IW, co, W)
        code = _run(TM, IW, tol, max_pivots, chunk, IW, co, W)
        pivots = IW[1]
        if code == LEMKE_SOLUTION:
            for i in range(k):
                v = IW[2 + i]
                if k <= v < 2 * k:
                    IW[wo + v - k] = i
            for j in range(k):
                row = IW[wo + j]
                if row >= 0:
                    IW[ao + n] = j
                    n += 1
                    values[j] = _scale.ldexp(max(TM[k + 1, row], 0.0), int(E[k + 1, j] - t))
    vcode, ok, fallback = 0, False, False
    if code == LEMKE_SOLUTION and exact and verify:
        vcode, ok, fallback = _final.verify_basis(TM, W, IW, ao, wo, E, n, values)
        if vcode == 1 and verify != 2:
            residual = _residual(M, q, values, 0, values, k, IW, no)
    return code, vcode, ok, fallback, pivots, residual, n


@_jit
def _lu_fallback(TM, W, IW, wo, E, values):
    """:func:`verify_final_pattern` by its LU path, into ``values`` on code 1."""
    k = TM.shape[1]
    inside = np.empty(k, np.bool_)
    for i in range(k):
        inside[i] = IW[wo + i] >= 0
    vcode, z, w, sign, ok = verify_final_pattern(
        np.ascontiguousarray(TM[k + 2:2 * k + 2].T), W[_QS, :k].copy(), inside,
        E[k, :k].copy(), E[k + 1, :k].copy(), E[k + 1, k], np.empty((0, 0)),
        np.empty(0, np.int64), False)
    if vcode == 1:
        for i in range(k):
            values[i] = z[i]
            values[k + i] = w[i]
    return vcode, sign, ok
