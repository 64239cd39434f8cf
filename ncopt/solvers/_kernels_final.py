"""The verified solve of Lemke's final basis, read in place from the tableau.

:func:`verify_basis` proves what :func:`ncopt.solvers._kernels_verify.verify_core`
proves for the pattern of Lemke's final basis -- ``u* = K^-1 b > 0`` and
``E u* + e > 0`` for ``K = M'_aa``, ``b = -q'_a``, ``E = M'_ra``, ``e = q'_r`` of the
scaled LCP -- with the same bounds, computed by the same floating-point operations on
the same numbers, so that it returns the same floats, bit for bit.  What differs is only
where the numbers are read: K and E from the rows ``a`` of the transposed scaled matrix
``M'^T`` (row ``a_x`` of ``M'^T`` is column ``a_x`` of ``M'``: the column x of K and of
E, contiguous over all k rows), the approximate inverse ``R ~ K^-1`` and the solution
u~ from Lemke's final tableau, nothing gathered into K, E, R0 copies and no work array
allocated (the work space rows of the caller's arrays).  Two Dot2 passes over all k
rows do the three of ``verify_core``: ``q' + M'_(:,a) u~`` is minus the residual
``b - K u~`` in the rows a; ``q' + M'_(:,a) (u~ + y)`` is minus the residual of
``u~ + y`` in the rows a and ``E (u~ + y) + e`` in the others.

Why the same bounds hold (so the proof is the one of :mod:`._kernels_verify`):

* Negation is exact and rounding to nearest is symmetric, so ``fl(-x) = -fl(x)`` for
  every operation of Dot2 (TwoProduct, TwoSum, the Veltkamp split): the pass on
  ``(q', u~)`` returns exactly the negatives of ``verify_core``'s pass on
  ``(b, -u~)``, with the same bound; every later use takes ``-(out + low)`` or
  absolute values.
* ``C~ = R K`` is summed over l in the same order (``K_lj R_il`` instead of
  ``R_il K_lj``: the same products); a zero factor skips a term, which adds an exact
  zero.  ``beta`` and ``crow`` are then the same floats as in ``verify_core``; its
  bound ``|C~ - C| <= gamma_(n+1) (I + |R| |K|)`` holds for any order anyway.
* The rows of E are the rows off a of the full pass, with their Dot2 bound
  (``gamma_(2n+1)^2`` for n columns, as for E alone).

When the tableau's inverse does not give ``beta < 1`` (or an entry of it is out of
range) the caller falls back to ``verify_core``'s LU (:func:`verify_final_pattern`).
"""

from __future__ import annotations

import math

from ._jitting import jit_for, sibling

_jit = jit_for(__name__)
#: the kernels that take arrays (and allocate none): no reference counting of them
_borrow = jit_for(__name__, borrowing=True)

_scale = sibling(__name__, __file__, "ncopt.solvers._kernels_scale")
_verify = sibling(__name__, __file__, "ncopt.solvers._kernels_verify")

__all__ = ["verify_basis"]

_U, _SMALL, _LARGE, _SPLIT = _verify.U, _verify.SMALL, _verify.LARGE, _verify.SPLIT

#: the rows ``3k + 2 + _NAME`` of the work space of :func:`verify_basis`: u~, y, a
#: column of R K, the row sums of |I - R K| and of |R| |K|, crow, d, err, rho
#: (n-vectors); the sums of |K| and |E| err, Dot2's out, low, bound and work space
#: (k-vectors).  ``_QS``: the row of q' in the pivots' float work space ``W``.
(_UT, _Y, _CT, _SROW, _RK, _CROW, _D, _ERR, _RHO, _ACC, _OUT, _LOW, _BND, _SUM, _COMP,
 _MAG) = range(16)
_QS = 0


@_jit
def _rounds_to_itself(x, err):
    """:func:`ncopt.solvers._kernels_verify.rounds_to_itself` (is every real within
    ``err`` of x rounded to x?) from the bits of x instead of frexp and ldexp (library
    calls, ~20 ns each per entry).  The gap below |x|: for a normal x with biased
    exponent ``be`` the spacing of its binade is ``2^(be - 1075)``, half that below a
    power of two (the binade below), never under 2^-1074; for zero and subnormals
    2^-1074 -- ``gap_below``'s values, so the decisions are the same."""
    if not (err < math.inf and abs(x) < math.inf):
        return False
    b = _scale.float_bits(x) & 0x7FFFFFFFFFFFFFFF
    be = b >> 52
    e = -1074
    if be > 0:
        e = max(be - (1076 if (b & 0xFFFFFFFFFFFFF) == 0 else 1075), -1074)
    # 2^e exactly: built from its bits where normal, else scaled down from 2^(e + 200)
    gap = _scale.pow2(e) if e >= -1022 else _scale.pow2(e + 200) * 2.0 ** -200
    return err < 0.5 * gap


@_jit
def _signed(x, b, pos, neg, rounded):
    """The flags updated by an entry x within b of its exact value: all positive so
    far, some negative, every entry its value's correct rounding."""
    return pos and x > b, neg or x < -b, rounded and _rounds_to_itself(x, b)


@_jit
def _term(sm, cp, mg, v, x, xh, xl):
    """One term ``v x`` of Dot2: the running sum, its compensation and the sum of the
    terms' magnitudes updated (TwoProduct, then TwoSum)."""
    p = v * x
    e = _verify.prod_err(v, x, xh, xl, p)
    t = sm + p
    z = t - sm
    return t, cp + (((sm - (t - z)) + (p - z)) + e), mg + abs(p)


@_borrow
def _dot2_rows(TM, IW, ao, n, two, W):
    """``c + M'_(:,a) x (+ M'_(:,a) y when two)`` over all k rows in twice the working
    precision, as ``out + low`` with ``bound >= |out + low - exact|``: the Dot2 of
    :mod:`._kernels_verify` (``_dot2``) with the transposed matrix's rows ``a[:n]``
    read in place (c = q' in ``W[_QS]``; x, y, out, low, bound and work space in the
    rows of V: see :func:`verify_basis`)."""
    k = TM.shape[1]
    mo = k + 2
    w = 3 * k + 2
    g = _verify.gam(2 * n + 1)
    g2 = g * g
    for i in range(k):
        TM[w + _SUM, i] = W[_QS, i]
        TM[w + _COMP, i] = 0.0
        TM[w + _MAG, i] = abs(W[_QS, i])
    for j in range(n):
        aj = IW[ao + j]
        xj = TM[w + _UT, j]
        yj = TM[w + _Y, j] if two else 0.0
        cb = _SPLIT * xj
        xh = cb - (cb - xj)
        xl = xj - xh
        cb = _SPLIT * yj
        yh = cb - (cb - yj)
        yl = yj - yh
        # the terms of x_j, then of y_j, row by row in one pass (the same operations in
        # the same order as two passes: the same floats, half the loads and stores)
        for i in range(k):
            v = TM[mo + aj, i]
            sm, cp, mg = _term(TM[w + _SUM, i], TM[w + _COMP, i], TM[w + _MAG, i], v, xj,
                               xh, xl)
            if two:
                sm, cp, mg = _term(sm, cp, mg, v, yj, yh, yl)
            TM[w + _SUM, i] = sm
            TM[w + _COMP, i] = cp
            TM[w + _MAG, i] = mg
    for i in range(k):
        hi, lo = _verify.two_sum(TM[w + _SUM, i], TM[w + _COMP, i])
        TM[w + _OUT, i] = hi
        TM[w + _LOW, i] = lo
        TM[w + _BND, i] = _verify.up(2.0 * g2 * _verify.up(TM[w + _MAG, i], 2 * n + 1)
                                     + 4.0 * _U * abs(lo), 6)


@_borrow
def verify_basis(TM, W, IW, ao, wo, E, n, values):
    """Verify the pattern ``a = IW[ao:ao + n]`` (ascending) of Lemke's final basis in
    place.

    ``TM`` holds Lemke's final tableau in its rows ``0 .. k + 1`` (the state in
    ``IW[:3k + 3]``, :mod:`._kernels_lemke`), ``M'^T`` (the scaled matrix, transposed)
    in its rows ``k + 2 .. 2k + 1``, then the work space: ``TM[2k + 2 + x, s] =
    R[s, x]`` (R ~ K^-1, minus a block of B^-1) for x, s < n, and from row
    ``3k + 2`` on one vector a row (the rows ``_UT`` .. ``_MAG`` below).  q' is
    ``W[_QS, :k]``, the exponents (r, c, t) in ``E[k, :k]``, ``E[k + 1, :k]`` and
    ``E[k + 1, k]`` (:func:`ncopt.solvers._kernels_scale.scale_into`),
    ``IW[wo + j]`` the tableau row of z_j (j in a) or -1, ``IW[ao - k:ao]`` ints of
    work space (``ao >= k``).  Compiled without reference counting (it allocates
    nothing; numba would count each array argument, 15-30 ns each).

    Returns ``(code, floats_ok, fallback)``: code and floats_ok those of
    :func:`ncopt.solvers._kernels_lemke.verify_final_pattern` (``signed`` False); on
    code 1 the unscaled z (on a) and w (off a) are written into ``values = [z, w]``.
    ``fallback`` True: the tableau's inverse did not serve (``beta >= 1`` or an entry
    out of range) and nothing is decided -- the caller runs the LU path.
    """
    k = TM.shape[1]
    last = k + 1  # the tableau's q~
    mo = k + 2  # M'^T
    vo = 2 * k + 2  # R^T
    w = 3 * k + 2  # the vectors
    t = E[k + 1, k]
    # every entry of K, b, E, e in range (without branches: vectorises), and the row
    # sums of |K| (column sums of the rows a of M'^T, accumulated in verify_core's order)
    ok = True
    for i in range(k):
        ok &= _verify.in_range_bits(W[_QS, i])
        TM[w + _ACC, i] = 0.0
    for x in range(n):
        ax = IW[ao + x]
        for i in range(k):
            v = TM[mo + ax, i]
            ok &= _verify.in_range_bits(v)
            TM[w + _ACC, i] += abs(v)
    if not ok:
        return 0, False, False
    # R and u~ from the tableau: R[s, x] = -(B^-1)[row of z_(a_s), a_x], the column of
    # the nonbasic w_(a_x); entries below 2^-400 dropped (any R will do)
    # (the tableau rows of z_(a_s) listed first in IW[ao - k:], the pivots' candidate
    # rows, free now: one indirection per entry instead of two)
    ro = ao - k
    for s in range(n):
        IW[ro + s] = IW[wo + IW[ao + s]]
    for x in range(n):
        col = IW[2 + k + IW[ao + x]]
        if col < 0:
            return 0, False, True
        for s in range(n):
            v = -TM[col, IW[ro + s]]
            TM[vo + x, s] = v if abs(v) >= _SMALL else 0.0
            ok &= abs(v) <= _LARGE
    if not ok:
        return 0, False, True
    for s in range(n):
        v = TM[last, IW[ro + s]]
        TM[w + _UT, s] = v if abs(v) >= _SMALL else 0.0
    # beta >= ||I - R K||_inf row by row (verify_core's bound): column j of C~ = R K
    # is sum_l K_lj R[:, l], K_lj = M'^T[a_j, a_l]
    for i in range(n):
        TM[w + _SROW, i] = 0.0
        TM[w + _RK, i] = 0.0
    # four columns at a time (rows _CT, _D, _ERR, _RHO, free until later; the last
    # block repeats column n - 1): the loops over i are short (n), their overhead is
    # the cost, and each term is the same float in the same order as column by column
    # (a zero K_lj adds an exact zero: C~ is never -0, R finite)
    for j0 in range(0, n, 4):
        j1, j2, j3 = min(j0 + 1, n - 1), min(j0 + 2, n - 1), min(j0 + 3, n - 1)
        a0, a1, a2, a3 = IW[ao + j0], IW[ao + j1], IW[ao + j2], IW[ao + j3]
        for i in range(n):
            TM[w + _CT, i] = 0.0
            TM[w + _D, i] = 0.0
            TM[w + _ERR, i] = 0.0
            TM[w + _RHO, i] = 0.0
        for l in range(n):
            al = IW[ao + l]
            f0, f1, f2, f3 = (TM[mo + a0, al], TM[mo + a1, al], TM[mo + a2, al],
                              TM[mo + a3, al])
            for i in range(n):
                x = TM[vo + l, i]
                TM[w + _CT, i] += x * f0
                TM[w + _D, i] += x * f1
                TM[w + _ERR, i] += x * f2
                TM[w + _RHO, i] += x * f3
        for j in range(j0, min(j0 + 4, n)):
            row = w + (_CT if j == j0 else (_D if j == j1 else (_ERR if j == j2 else _RHO)))
            kj = _verify.up(TM[w + _ACC, IW[ao + j]], n)
            for i in range(n):
                TM[w + _SROW, i] += abs((1.0 if i == j else 0.0) - TM[row, i])
                TM[w + _RK, i] += abs(TM[vo + j, i]) * kj
    beta = 0.0
    for i in range(n):
        TM[w + _CROW, i] = _verify.up(_verify.up(TM[w + _SROW, i], n) + _verify.gam(n + 2)
                                     * (1.0 + _verify.up(TM[w + _RK, i], 2 * n)), 4)
        beta = max(beta, TM[w + _CROW, i])
    if not beta < 1.0:
        return 0, False, True
    # u~ refined: y = R (b - K u~), b - K u~ = -(out + low) in the rows a
    _dot2_rows(TM, IW, ao, n, False, W)
    for i in range(n):
        TM[w + _Y, i] = 0.0
    for j in range(n):
        g = -(TM[w + _OUT, IW[ao + j]] + TM[w + _LOW, IW[ao + j]])
        for i in range(n):
            TM[w + _Y, i] += TM[vo + j, i] * g
    for j in range(n):
        if not (_verify.in_range(TM[w + _UT, j]) and _verify.in_range(TM[w + _Y, j])):
            return 0, False, False
    _dot2_rows(TM, IW, ao, n, True, W)
    # |u* - (u~ + y)| <= d + crow ||d|| / (1 - beta),  d >= |R| (|r~| + rb)
    for i in range(n):
        TM[w + _D, i] = 0.0
    for j in range(n):
        aj = IW[ao + j]
        TM[w + _RHO, j] = _verify.up(abs(TM[w + _OUT, aj]) + abs(TM[w + _LOW, aj])
                                    + TM[w + _BND, aj], 2)
    for j in range(n):
        g = TM[w + _RHO, j]
        for i in range(n):
            TM[w + _D, i] += abs(TM[vo + j, i]) * g
    dmax = 0.0
    for i in range(n):
        TM[w + _D, i] = _verify.up(TM[w + _D, i], 2 * n + 1)
        dmax = max(dmax, TM[w + _D, i])
    delta = _verify.up(dmax / ((1.0 - beta) * (1.0 - 4.0 * _U)), 2)
    for i in range(n):
        TM[w + _ERR, i] = _verify.up(TM[w + _D, i] + TM[w + _CROW, i] * delta, 3)
    # signs of u* in s + t + [-err, err] (s + t = u~ + y exactly)
    rounded = True
    pos = True
    neg = False
    for i in range(n):
        s, tt = _verify.two_sum(TM[w + _UT, i], TM[w + _Y, i])
        b = _verify.up(TM[w + _ERR, i] + abs(tt), 2)
        TM[w + _UT, i] = s
        pos, neg, rounded = _signed(s, b, pos, neg, rounded)
    # then of E u* + e: the rows off a, |E| err accumulated in verify_core's order
    for i in range(k):
        TM[w + _ACC, i] = 0.0
    for j in range(n):
        aj = IW[ao + j]
        g = TM[w + _ERR, j]
        for i in range(k):
            TM[w + _ACC, i] += abs(TM[mo + aj, i]) * g
    for i in range(k):
        if IW[wo + i] < 0:
            b = _verify.up(TM[w + _BND, i] + _verify.up(TM[w + _ACC, i], 2 * n)
                           + abs(TM[w + _LOW, i]), 2)
            pos, neg, rounded = _signed(TM[w + _OUT, i], b, pos, neg, rounded)
    code = 1 if pos else (-1 if neg else 0)
    # unscaled (z_j = 2^(c_j - t) z'_j, w_i = 2^(-r_i - t) w'_i): proven correct
    # roundings only if normal floats
    tiny = 2.0 ** -1022
    for s in range(n):
        x = _scale.ldexp(TM[w + _UT, s], int(E[k + 1, IW[ao + s]] - t))
        if code == 1:
            values[IW[ao + s]] = x
        if not (abs(x) >= tiny and abs(x) < math.inf):
            rounded = False
    for i in range(k):
        if IW[wo + i] < 0:
            x = _scale.ldexp(TM[w + _OUT, i], int(-E[k, i] - t))
            if code == 1:
                values[k + i] = x
            if not (abs(x) >= tiny and abs(x) < math.inf):
                rounded = False
    return code, rounded, False
