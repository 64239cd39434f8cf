"""Compiled Lemke pivots on a condensed tableau, and the one-call fast path.

:func:`lemke_fast` does in one compiled call what ``solve(lcp, method="lemke")`` needs
for float data: the power-of-two scaling (:mod:`._kernels_scale`), the lexicographic
complementary pivots, the verified solve of the final basis's pattern started from the
final tableau's inverse (:mod:`._kernels_verify`) and the residual.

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

_scale = sibling(__name__, __file__, "ncopt.solvers._kernels_scale")
_verify = sibling(__name__, __file__, "ncopt.solvers._kernels_verify")
_final = sibling(__name__, __file__, "ncopt.solvers._kernels_final")

__all__ = ["lemke_tableau", "lemke_state", "lemke_start", "lemke_run", "lemke_solution",
           "verify_pattern", "verify_final_pattern", "lcp_residual", "lemke_fast",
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


@_jit
def _init_state(S, k):
    S[0] = 2 * k
    S[1] = 0
    for i in range(k):
        S[2 + i] = i
        S[2 + k + i] = -1 - i
        S[2 + 2 * k + i] = i
    S[2 + 3 * k] = k


@_jit
def _lexmin(T, S, rows, nrows, a, tol, prefer, first, cand, vals):
    """Lexicographically smallest row of ``(q~_i, (B^-1)_i) / a_i`` among ``rows[:nrows]``
    (a the tableau's column ``T[a]``);
    ties within ``tol`` (relative) go to the next column; ``prefer`` wins a first-column
    tie.  ``first``: the initial pivot, whose divisor is d_i = 1.  ``cand`` (int) and
    ``vals`` (float): k-vectors of work space."""
    last = T.shape[0] - 1
    m = math.inf
    for t in range(nrows):
        i = rows[t]
        cand[t] = i
        v = T[last, i] / (1.0 if first else T[a, i])
        vals[t] = v
        if v < m:
            m = v
    return _lex_ties(T, S, cand, nrows, a, tol, prefer, first, vals, m)


@_jit
def _lex_ties(T, S, cand, nc, a, tol, prefer, first, vals, m):
    """:func:`_lexmin` from its first column's ratios: ``vals[:nc]`` of the rows
    ``cand[:nc]``, ``m`` their least (so that Lemke's loop computes them while it picks
    the candidate rows).  No array is made here (nor in any kernel with branches: numba
    then keeps a view's reference counting, ~15 ns a view)."""
    k = T.shape[1]
    for col in range(k + 1):
        if col > 0:
            # column l >= 1 is column l - 1 of B^-1: the tableau's column of w_(l-1)
            # when it is nonbasic, the unit vector of its row when it is basic
            src = S[2 + k + col - 1]
            unit = -1 - src if src < 0 else -1
            m = math.inf
            for t in range(nc):
                i = cand[t]
                x = T[src, i] if src >= 0 else (1.0 if i == unit else 0.0)
                v = x / (1.0 if first else T[a, i])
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
    m, k = T.shape
    ce = S[2 + k + entering]
    left = S[2 + row]
    piv = T[ce, row]
    # the normalised pivot row in its own buffer (divided, not multiplied by 1/piv: no
    # overflow) and the pivot column in another: no aliasing with the entries updated;
    # column ce then holds the leaving variable's column, 1/piv in the pivot row
    for j in range(m):
        prow[j] = T[j, row] / piv
    inv = 1.0 / piv
    prow[ce] = inv
    for i in range(k):
        col[i] = T[ce, i]
    col[row] = 0.0  # the pivot row is written apart
    for j in range(m):
        p = prow[j]
        if j == ce:
            for i in range(k):
                f = col[i]
                T[j, i] = -(f * inv) if f != 0.0 else 0.0
        elif p != 0.0:
            # rows with f = 0 keep their entry (a select: the loop still vectorises)
            for i in range(k):
                f = col[i]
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
    work = np.empty(3 * k + 2)
    _start(T, S, tol, np.empty(2 * k, np.int64), work[:k], work[k:2 * k + 2],
           work[2 * k + 2:])


@_jit
def _start(T, S, tol, rows, vals, prow, col):
    """:func:`lemke_start` with its work space: ``rows`` 2k ints, ``vals`` k, ``prow``
    k + 2 and ``col`` k floats."""
    k = T.shape[1]
    for i in range(k):  # (no np.arange: slow in numba)
        rows[i] = i
    leave = _lexmin(T, S, rows[:k], k, k, tol, -1, True, rows[k:], vals)  # (divisors unused)
    _pivot_on(T, S, leave, 2 * k, prow, col)
    S[0] = leave + k  # the complement of the w that left
    S[1] = 1


@_jit
def lemke_run(T, S, tol, max_pivots, chunk):
    """Up to ``chunk`` complementary pivots; returns a LEMKE_* code (CONTINUE when the
    chunk ran out, so the caller can look at its clock)."""
    k = T.shape[1]
    work = np.empty(3 * k + 2)
    return _run(T, S, tol, max_pivots, chunk, np.empty(k, np.int64), work[:k],
                work[k:2 * k + 2], work[2 * k + 2:])


@_jit
def _run(T, S, tol, max_pivots, chunk, cand, vals, prow, col):
    """:func:`lemke_run` with its work space: ``cand`` k ints, ``vals`` k, ``prow``
    k + 2 and ``col`` k floats."""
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
                cand[nr] = i
                vals[nr] = v
                nr += 1
                if v < m:
                    m = v
                if i == z0_row:
                    prefer = i
        if nr == 0:
            return LEMKE_RAY
        leave = _lex_ties(T, S, cand, nr, a, tol, prefer, False, vals, m)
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
    return _residual(M, q, z, w, np.empty(M.shape[0], np.int64))


@_jit
def _residual(M, q, z, w, nz):
    """:func:`lcp_residual`; ``nz``: k ints of work space."""
    k = M.shape[0]
    zmax = 0.0
    n = 0  # the support of z: a zero z_j adds a zero term (M finite; only the sign of a
    #        zero sum may differ, and |.| drops it)
    for i in range(k):
        zmax = max(zmax, abs(z[i]))
        if z[i] != 0.0:
            nz[n] = i
            n += 1
    worst = 0.0
    for i in range(k):
        s = q[i]
        terms = abs(q[i])  # the size of what w_i is made of
        for u in range(n):
            j = nz[u]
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
    k = M.shape[0]
    # five allocations serve every step (at k = 5 each costs as much as a pivot): ints
    # (the scaling's, the state, the pivots' and the pattern's), floats (q', the
    # scaling's, the pivots'), the exponent table, the tableau above M'^T above the
    # verification's work space, and the values; carved here, in code without
    # branches, where numba drops the reference counting of the views (in a kernel
    # with branches each costs ~15 ns)
    ints = np.empty(10 * k + 5, np.int64)
    floats = np.empty(5 * k + 3)
    TM = np.empty((3 * k + 18, k))
    values = np.zeros(2 * k)
    a = ints[6 * k + 5:7 * k + 5]
    code, vcode, sign, ok, pivots, residual, n = _fast(
        M, q, tol, max_pivots, chunk, iterations, verify, np.empty((k, k + 1), np.int64),
        ints[:3 * k + 2], ints[3 * k + 2:6 * k + 5], ints[6 * k + 5:8 * k + 5], a,
        ints[8 * k + 5:9 * k + 5], ints[9 * k + 5:], floats[:k], floats[k:2 * k + 1],
        floats[2 * k + 1:3 * k + 1], floats[3 * k + 1:4 * k + 3], floats[4 * k + 3:5 * k + 3],
        TM[:k + 2], TM[k + 2:2 * k + 2], TM[2 * k + 2:], values, values[:k], values[k:])
    support = np.empty(n, np.int64)
    for s in range(n):
        support[s] = a[s]
    return code, vcode, sign, ok, pivots, residual, values, support


@_jit
def _fast(M, q, tol, max_pivots, chunk, iterations, verify, ex, scaling, S, rows, a,
          where, nz, qs, f, vals, prow, col, T, MsT, V, values, z, w):
    """:func:`lemke_fast` on its work space; returns its scalars and the support's size
    (the support in ``a``)."""
    k = M.shape[0]
    exact = _scale.scale_into(M, q, iterations, ex, scaling, f, MsT, qs, True)
    t = scaling[2 * k]
    residual = math.nan
    trivial = True
    for i in range(k):
        where[i] = -1
        if not qs[i] >= 0.0:
            trivial = False
    code = LEMKE_SOLUTION
    pivots = 0
    n = 0
    if not trivial:
        for j in range(k):  # the tableau [-M' | -1 | q'] transposed
            for i in range(k):
                T[j, i] = -MsT[j, i]
        for i in range(k):
            T[k, i] = -1.0
            T[k + 1, i] = qs[i]
        _init_state(S, k)
        _start(T, S, tol, rows, vals, prow, col)
        code = _run(T, S, tol, max_pivots, chunk, rows, vals, prow, col)
        pivots = S[1]
        if code == LEMKE_SOLUTION:
            for i in range(k):
                v = S[2 + i]
                if k <= v < 2 * k:
                    where[v - k] = i
            for j in range(k):
                if where[j] >= 0:
                    a[n] = j
                    n += 1
                    values[j] = _scale.ldexp(max(T[k + 1, where[j]], 0.0),
                                             int(scaling[k + j] - t))
    vcode, sign, ok = 0, 0, False
    if code == LEMKE_SOLUTION and exact and verify:
        vcode, ok, fallback = _final.verify_basis(MsT, qs, T, S, scaling, t, a, n, where,
                                                  V, values)
        if fallback:  # the tableau's inverse did not serve: the LU path
            vcode, sign, ok = _lu_fallback(MsT, qs, where, scaling, t, values)
        if vcode == 1:
            residual = _residual(M, q, z, w, nz)
    return code, vcode, sign, ok, pivots, residual, n


@_jit
def _lu_fallback(MsT, qs, where, scaling, t, values):
    """:func:`verify_final_pattern` by its LU path, into ``values`` on code 1."""
    k = MsT.shape[0]
    inside = np.empty(k, np.bool_)
    for i in range(k):
        inside[i] = where[i] >= 0
    vcode, z, w, sign, ok = verify_final_pattern(
        np.ascontiguousarray(MsT.T), qs, inside, scaling[:k], scaling[k:2 * k], t,
        np.empty((0, 0)), np.empty(0, np.int64), False)
    if vcode == 1:
        for i in range(k):
            values[i] = z[i]
            values[k + i] = w[i]
    return vcode, sign, ok
