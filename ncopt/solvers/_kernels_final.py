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
allocated (one buffer from the caller).  Two Dot2 passes over all k rows do the three
of ``verify_core``: ``q' + M'_(:,a) u~`` is minus the residual ``b - K u~`` in the rows
a; ``q' + M'_(:,a) (u~ + y)`` is minus the residual of ``u~ + y`` in the rows a and
``E (u~ + y) + e`` in the others.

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

_scale = sibling(__name__, __file__, "ncopt.solvers._kernels_scale")
_verify = sibling(__name__, __file__, "ncopt.solvers._kernels_verify")

__all__ = ["verify_basis", "work_size"]

_U, _SMALL, _LARGE, _SPLIT = _verify.U, _verify.SMALL, _verify.LARGE, _verify.SPLIT


@_jit
def work_size(k):
    """The floats of work space :func:`verify_basis` needs for k pairs."""
    return k * k + 9 * k + 8 * k


@_jit
def _dot2_rows(MsT, a, n, x, y, two, c, out, low, bound, s, comp, mag):
    """``c + M'_(:,a) x (+ M'_(:,a) y when two)`` over all k rows in twice the working
    precision, as ``out + low`` with ``bound >= |out + low - exact|``: the Dot2 of
    :mod:`._kernels_verify` (``_dot2``) with the transposed matrix's rows ``a[:n]``
    read in place (``s``, ``comp``, ``mag``: k floats each of work space)."""
    k = MsT.shape[1]
    g = _verify.gam(2 * n + 1)
    g2 = g * g
    for i in range(k):
        s[i] = c[i]
        comp[i] = 0.0
        mag[i] = abs(c[i])
    for j in range(n):
        aj = a[j]
        for rep in range(2 if two else 1):
            xj = x[j] if rep == 0 else y[j]
            cb = _SPLIT * xj
            bh = cb - (cb - xj)
            bl = xj - bh
            for i in range(k):
                v = MsT[aj, i]
                p = v * xj
                e = _verify.prod_err(v, xj, bh, bl, p)
                t = s[i] + p
                z = t - s[i]
                comp[i] += ((s[i] - (t - z)) + (p - z)) + e
                s[i] = t
                mag[i] += abs(p)
    for i in range(k):
        hi, lo = _verify.two_sum(s[i], comp[i])
        out[i] = hi
        low[i] = lo
        bound[i] = _verify.up(2.0 * g2 * _verify.up(mag[i], 2 * n + 1)
                              + 4.0 * _U * abs(lo), 6)


@_jit
def verify_basis(MsT, qs, T, S, scaling, t, a, n, where, W, values):
    """Verify the pattern ``a[:n]`` (ascending) of Lemke's final basis in place.

    ``MsT`` is ``M'^T`` and ``qs`` q' (the scaled data; r, c, t in ``scaling[:k]``,
    ``scaling[k:2k]`` and ``t``: :func:`ncopt.solvers._kernels_scale.scale_into`),
    ``T``, ``S`` the final tableau and state on them (:mod:`._kernels_lemke`),
    ``where[j]`` the tableau row of z_j (j in a) or -1, ``W`` :func:`work_size` floats
    of work space.

    Returns ``(code, floats_ok, fallback)``: code and floats_ok those of
    :func:`ncopt.solvers._kernels_lemke.verify_final_pattern` (``signed`` False); on
    code 1 the unscaled z (on a) and w (off a) are written into ``values = [z, w]``.
    ``fallback`` True: the tableau's inverse did not serve (``beta >= 1`` or an entry
    out of range) and nothing is decided -- the caller runs the LU path.
    """
    # the work arrays carved here, in code without branches, where numba drops the
    # reference counting of the views (in the kernel below each would cost ~15 ns)
    k = MsT.shape[0]
    o = n * n
    p = o + 9 * n
    return _verify_basis(MsT, qs, T, S, scaling, t, a, n, where, values, W[:o],
                         W[o:o + n], W[o + n:o + 2 * n], W[o + 2 * n:o + 3 * n],
                         W[o + 3 * n:o + 4 * n], W[o + 4 * n:o + 5 * n],
                         W[o + 5 * n:o + 6 * n], W[o + 6 * n:o + 7 * n],
                         W[o + 7 * n:o + 8 * n], W[o + 8 * n:p], W[p:p + k],
                         W[p + k:p + 2 * k], W[p + 2 * k:p + 3 * k], W[p + 3 * k:p + 4 * k],
                         W[p + 4 * k:p + 5 * k], W[p + 5 * k:p + 6 * k],
                         W[p + 6 * k:p + 7 * k])


@_jit
def _verify_basis(MsT, qs, T, S, scaling, t, a, n, where, values, RT, u, y, ct, srow, rk,
                  crow, d, err, rho, acc, out, low, bnd, s1, s2, s3):
    """:func:`verify_basis` on its work space: ``RT[x n + s] = R[s, x]`` (R ~ K^-1,
    minus a block of B^-1), n-vectors u .. rho, k-vectors acc .. s3."""
    k = MsT.shape[0]
    last = T.shape[0] - 1
    # every entry of K, b, E, e in range (without branches: vectorises), and the row
    # sums of |K| (column sums of the rows a of M'^T, accumulated in verify_core's order)
    ok = True
    for i in range(k):
        ok &= _verify.in_range_bits(qs[i])
        acc[i] = 0.0
    for x in range(n):
        ax = a[x]
        for i in range(k):
            v = MsT[ax, i]
            ok &= _verify.in_range_bits(v)
            acc[i] += abs(v)
    if not ok:
        return 0, False, False
    # R and u~ from the tableau: R[s, x] = -(B^-1)[row of z_(a_s), a_x], the column of
    # the nonbasic w_(a_x); entries below 2^-400 dropped (any R will do)
    for x in range(n):
        col = S[2 + k + a[x]]
        if col < 0:
            return 0, False, True
        for s in range(n):
            v = -T[col, where[a[s]]]
            RT[x * n + s] = v if abs(v) >= _SMALL else 0.0
            ok &= abs(v) <= _LARGE
    if not ok:
        return 0, False, True
    for s in range(n):
        v = T[last, where[a[s]]]
        u[s] = v if abs(v) >= _SMALL else 0.0
    # beta >= ||I - R K||_inf row by row (verify_core's bound): column j of C~ = R K
    # is sum_l K_lj R[:, l], K_lj = M'^T[a_j, a_l]
    for i in range(n):
        srow[i] = 0.0
        rk[i] = 0.0
    for j in range(n):
        aj = a[j]
        for i in range(n):
            ct[i] = 0.0
        for l in range(n):
            f = MsT[aj, a[l]]
            if f != 0.0:
                for i in range(n):
                    ct[i] += RT[l * n + i] * f
        kj = _verify.up(acc[aj], n)
        for i in range(n):
            srow[i] += abs((1.0 if i == j else 0.0) - ct[i])
            rk[i] += abs(RT[j * n + i]) * kj
    beta = 0.0
    for i in range(n):
        crow[i] = _verify.up(_verify.up(srow[i], n)
                             + _verify.gam(n + 2) * (1.0 + _verify.up(rk[i], 2 * n)), 4)
        beta = max(beta, crow[i])
    if not beta < 1.0:
        return 0, False, True
    # u~ refined: y = R (b - K u~), b - K u~ = -(out + low) in the rows a
    _dot2_rows(MsT, a, n, u, u, False, qs, out, low, bnd, s1, s2, s3)
    for i in range(n):
        y[i] = 0.0
    for j in range(n):
        g = -(out[a[j]] + low[a[j]])
        for i in range(n):
            y[i] += RT[j * n + i] * g
    for j in range(n):
        if not (_verify.in_range(u[j]) and _verify.in_range(y[j])):
            return 0, False, False
    _dot2_rows(MsT, a, n, u, y, True, qs, out, low, bnd, s1, s2, s3)
    # |u* - (u~ + y)| <= d + crow ||d|| / (1 - beta),  d >= |R| (|r~| + rb)
    for i in range(n):
        d[i] = 0.0
    for j in range(n):
        aj = a[j]
        rho[j] = _verify.up(abs(out[aj]) + abs(low[aj]) + bnd[aj], 2)
    for j in range(n):
        g = rho[j]
        for i in range(n):
            d[i] += abs(RT[j * n + i]) * g
    dmax = 0.0
    for i in range(n):
        d[i] = _verify.up(d[i], 2 * n + 1)
        dmax = max(dmax, d[i])
    delta = _verify.up(dmax / ((1.0 - beta) * (1.0 - 4.0 * _U)), 2)
    for i in range(n):
        err[i] = _verify.up(d[i] + crow[i] * delta, 3)
    # signs of u* in s + t + [-err, err] (s + t = u~ + y exactly)
    rounded = True
    pos = True
    neg = False
    for i in range(n):
        s, tt = _verify.two_sum(u[i], y[i])
        b = _verify.up(err[i] + abs(tt), 2)
        u[i] = s
        if not s > b:
            pos = False
        if s < -b:
            neg = True
        if not _verify.rounds_to_itself(s, b):
            rounded = False
    # then of E u* + e: the rows off a, |E| err accumulated in verify_core's order
    for i in range(k):
        acc[i] = 0.0
    for j in range(n):
        aj = a[j]
        g = err[j]
        for i in range(k):
            acc[i] += abs(MsT[aj, i]) * g
    for i in range(k):
        if where[i] < 0:
            b = _verify.up(bnd[i] + _verify.up(acc[i], 2 * n) + abs(low[i]), 2)
            v = out[i]
            if not v > b:
                pos = False
            if v < -b:
                neg = True
            if not _verify.rounds_to_itself(v, b):
                rounded = False
    code = 1 if pos else (-1 if neg else 0)
    # unscaled (z_j = 2^(c_j - t) z'_j, w_i = 2^(-r_i - t) w'_i): proven correct
    # roundings only if normal floats
    tiny = 2.0 ** -1022
    for s in range(n):
        x = _scale.ldexp(u[s], int(scaling[k + a[s]] - t))
        if code == 1:
            values[a[s]] = x
        if not (abs(x) >= tiny and abs(x) < math.inf):
            rounded = False
    for i in range(k):
        if where[i] < 0:
            x = _scale.ldexp(out[i], int(-scaling[i] - t))
            if code == 1:
                values[k + i] = x
            if not (abs(x) >= tiny and abs(x) < math.inf):
                rounded = False
    return code, rounded, False
