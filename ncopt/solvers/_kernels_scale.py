"""Compiled power-of-two scaling of LCP data: ``ldexp`` with one overflow behaviour,
the exponent table of ``[M q]`` and its row/column equilibration (Ruiz half-steps on
exponents), and the scaled data with a flag saying whether they are exact.

Loaded plain and compiled (:mod:`._jitting`); called by the verification
(:mod:`._kernels_verify`) and by Lemke's kernels (:mod:`._kernels_lemke`).

References
----------
D. Ruiz, "A scaling algorithm to equilibrate both rows and columns norms in matrices",
RAL-TR-2001-034 (2001).
"""

from __future__ import annotations

import math

import numpy as np

from ._jitting import is_twin, jit_for

_jit = jit_for(__name__)
#: the kernels that allocate no array: no reference counting of their arguments
_borrow = jit_for(__name__, borrowing=True)

__all__ = ["ldexp", "equilibrate_exponents", "scale_data", "scale_into", "float_bits",
           "pow2"]


#: 2^e for e = -1022 .. 1023 (index e + 1022); a constant inside compiled code
_POW2 = np.ldexp(1.0, np.arange(-1022, 1024))
_MIN_NORMAL = 2.0 ** -1022


if is_twin(__name__):
    from llvmlite import ir as _ir
    from numba import types as _types
    from numba.extending import intrinsic as _intrinsic

    @_intrinsic
    def _bits(typingctx, x):
        """The bits of the float x as an int64 (a bitcast: no array view, whose
        reference counting costs more than a row of the table at k = 5)."""
        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], _ir.IntType(64))
        return _types.int64(_types.float64), codegen

    @_intrinsic
    def _pow2(typingctx, e):
        """``2^e`` for a normal exponent e (-1022 .. 1023), built from its bits."""
        def codegen(context, builder, signature, args):
            bits = builder.shl(builder.add(args[0], _ir.Constant(_ir.IntType(64), 1023)),
                               _ir.Constant(_ir.IntType(64), 52))
            return builder.bitcast(bits, _ir.DoubleType())
        return _types.float64(_types.int64), codegen
else:
    def _bits(x):
        """The bits of the float x as an int64."""
        return int(np.float64(x).view(np.int64))

    def _pow2(e):
        """``2^e`` for a normal exponent e (-1022 .. 1023)."""
        return _POW2[e + 1022]


@_jit
def ldexp(x, e):
    """``x 2^e`` correctly rounded, ``+-inf`` on overflow (plain Python's ``math.ldexp``
    raises there; numba's returns inf: one behaviour for both copies)."""
    if -1022 <= e <= 1023:
        # a product by a power of two is exact when it is normal: one multiplication
        # instead of two library calls (the common case)
        y = x * _pow2(e)
        if _MIN_NORMAL <= abs(y) < math.inf:
            return y
    if x == 0.0 or x != x or abs(x) == math.inf:
        return x
    if math.frexp(x)[1] + e > 1024:
        return math.copysign(math.inf, x)
    return math.ldexp(x, e)



# -- equilibration ------------------------------------------------------------------------
#: exponent of a zero entry in :func:`_exponent_table` (sums with any scaling exponent
#: stay below _NONE // 2, so maxima need no test for zeros)
_NONE = -(1 << 30)


@_borrow
def _exponent_table(M, q, E):
    """``math.frexp(v)[1]`` of every entry of ``[M q]`` into ``E[:k]`` (k x (k + 1);
    ``_NONE`` for zeros), from the bits where v is normal; ``E[k, i]`` the exponent
    taking row i's largest entry to [1, 2) (0 for a zero row)."""
    k = M.shape[0]
    sub = False
    for i in range(k):
        # branch-free over a row (vectorises): the biased exponent, zero for 0 and for
        # subnormals, which a second pass (rare) tells apart
        big = _NONE
        for j in range(k):
            b = (_bits(M[i, j]) >> 52) & 0x7FF
            x = b - 1022 if b != 0 else _NONE
            E[i, j] = x
            big = max(big, x)
            sub |= (b == 0) & (M[i, j] != 0.0)
        b = (_bits(q[i]) >> 52) & 0x7FF
        x = b - 1022 if b != 0 else _NONE
        E[i, k] = x
        big = max(big, x)
        sub |= (b == 0) & (q[i] != 0.0)
        E[k, i] = 1 - big if big > _NONE else 0
    if sub:
        for i in range(k):
            big = _NONE
            for j in range(k + 1):
                v = q[i] if j == k else M[i, j]
                if E[i, j] == _NONE and v != 0.0:
                    E[i, j] = math.frexp(v)[1]
                big = max(big, E[i, j])
            E[k, i] = 1 - big if big > _NONE else 0


@_borrow
def _balance(E, iterations):
    """The exponents of :func:`equilibrate_exponents` from the exponent table ``E[:k]``
    and the rows' first step ``E[k, :k]`` (:func:`_exponent_table`; rows to [1, 2), a
    full step: exact covariance under uniform scaling): r updated in ``E[k, :k]``, c
    then t into ``E[k + 1]``; ``E[k + 2]`` work space."""
    k = E.shape[1] - 1
    for j in range(k + 1):
        E[k + 1, j] = 0
    for it in range(iterations):
        changed = False
        # columns (and the load column), half steps; rows advance together (vectorised)
        for j in range(k + 1):
            E[k + 2, j] = _NONE
        for i in range(k):
            ri = E[k, i]
            for j in range(k + 1):
                E[k + 2, j] = max(E[k + 2, j], E[i, j] + ri)
        for j in range(k + 1):
            b = E[k + 2, j] + E[k + 1, j]
            step = -(b // 2) if b > _NONE // 2 else 0
            if step != 0:
                changed = True
                E[k + 1, j] += step
        if it == 0 and not changed:
            # the rows' first step put each row's largest exponent (c = 0) at 1, so
            # their half steps -(1 // 2) are all 0 (a zero row's too): nothing changes
            break
        # rows, half steps
        for i in range(k):
            b = _NONE
            for j in range(k + 1):
                b = max(b, E[i, j] + E[k + 1, j])
            b += E[k, i]
            step = -(b // 2) if b > _NONE // 2 else 0
            if step != 0:
                changed = True
                E[k, i] += step
        if not changed:
            break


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
    E = np.empty((k + 3, k + 1), np.int64)
    _exponent_table(M, q, E)
    _balance(E, iterations)
    return E[k, :k].copy(), E[k + 1, :k].copy(), E[k + 1, k]


@_jit
def scale_data(M, q, iterations):
    """``(r, c, t, M', q', exact)``: the exponents of :func:`equilibrate_exponents`, the
    scaled data (``ldexp``, correctly rounded) and whether they are exact."""
    k = M.shape[0]
    E = np.empty((k + 3, k + 1), np.int64)
    Ms = np.empty((k, k))
    F = np.empty((2, k + 1))
    exact = scale_into(M, q, iterations, E, F, Ms, 0, False)
    return (E[k, :k].copy(), E[k + 1, :k].copy(), E[k + 1, k], Ms, F[0, :k].copy(),
            exact)


@_borrow
def scale_into(M, q, iterations, E, F, Ms, o, transposed):
    """:func:`scale_data` into given arrays, no view made (each would cost ~15-30 ns):
    the exponents into ``E`` ((k + 3) x (k + 1) ints: the table, then r, then c and t,
    then work space), the scaled matrix into the rows ``o .. o + k - 1`` of ``Ms`` (its
    transpose when ``transposed``), q' into ``F[0, :k]``; returns whether the scaled
    data are exact."""
    k = M.shape[0]
    _exponent_table(M, q, E)
    _balance(E, iterations)
    exact = True
    lo = E[k + 1, 0]
    hi = E[k + 1, 0]
    for j in range(k + 1):
        lo = min(lo, E[k + 1, j])
        hi = max(hi, E[k + 1, j])
    # the rows whose every entry scales exactly by one multiplication (in the normal
    # range), flagged in E[k + 2] (work space), and their q'_i
    for i in range(k):
        ri = E[k, i]
        fast = -1020 <= ri + lo and ri + hi <= 1023
        if fast:
            bad = False
            for j in range(k + 1):
                e = E[i, j] + ri + E[k + 1, j]
                bad |= (e > 1023) | ((e < -1020) & (e > _NONE // 2))
            fast = not bad
        E[k + 2, i] = fast
        if fast:
            F[0, i] = q[i] * _pow2(ri + E[k + 1, k])
    i0 = 0
    if transposed:
        # four such rows at a time: the transposed entries of four rows are adjacent,
        # one short contiguous store a column instead of four strided ones
        while i0 + 4 <= k and E[k + 2, i0] + E[k + 2, i0 + 1] + E[k + 2, i0 + 2] \
                + E[k + 2, i0 + 3] == 4:
            r0, r1, r2, r3 = E[k, i0], E[k, i0 + 1], E[k, i0 + 2], E[k, i0 + 3]
            for j in range(k):
                cj = E[k + 1, j]
                Ms[o + j, i0] = M[i0, j] * _pow2(r0 + cj)
                Ms[o + j, i0 + 1] = M[i0 + 1, j] * _pow2(r1 + cj)
                Ms[o + j, i0 + 2] = M[i0 + 2, j] * _pow2(r2 + cj)
                Ms[o + j, i0 + 3] = M[i0 + 3, j] * _pow2(r3 + cj)
            i0 += 4
    for i in range(i0, k):
        ri = E[k, i]
        if E[k + 2, i]:
            if transposed:
                for j in range(k):
                    Ms[o + j, i] = M[i, j] * _pow2(ri + E[k + 1, j])
            else:
                for j in range(k):
                    Ms[o + i, j] = M[i, j] * _pow2(ri + E[k + 1, j])
            continue
        for j in range(k + 1):
            # ldexp rounds outside the normal range; the round trip tells whether exact
            v = q[i] if j == k else M[i, j]
            e = ri + E[k + 1, j]
            s = ldexp(v, int(e))
            if v != 0.0 and ldexp(s, int(-e)) != v:
                exact = False
            if j == k:
                F[0, i] = s
            elif transposed:
                Ms[o + j, i] = s
            else:
                Ms[o + i, j] = s
    return exact


#: the bits of a float (int64) and ``2^e`` from its bits, for other kernels modules
float_bits, pow2 = _bits, _pow2
