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

from ._jitting import jit_for

_jit = jit_for(__name__)

__all__ = ["ldexp", "equilibrate_exponents", "scale_data", "scale_into"]


#: 2^e for e = -1022 .. 1023 (index e + 1022); a constant inside compiled code
_POW2 = np.ldexp(1.0, np.arange(-1022, 1024))
_MIN_NORMAL = 2.0 ** -1022


@_jit
def ldexp(x, e):
    """``x 2^e`` correctly rounded, ``+-inf`` on overflow (plain Python's ``math.ldexp``
    raises there; numba's returns inf: one behaviour for both copies)."""
    if -1022 <= e <= 1023:
        # a product by a power of two is exact when it is normal: one multiplication
        # instead of two library calls (the common case)
        y = x * _POW2[e + 1022]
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


@_jit
def _exponent_table(M, q, mb, qb, ex, r):
    """``math.frexp(v)[1]`` of every entry of ``[M q]`` into ``ex`` (k x (k + 1);
    ``_NONE`` for zeros), from the bits ``mb``, ``qb`` (int64 views of M, q) where v is
    normal; ``r[i]`` the exponent taking row i's largest entry to [1, 2) (0 for a zero
    row)."""
    k = M.shape[0]
    sub = False
    for i in range(k):
        # branch-free over a row (vectorises): the biased exponent, zero for 0 and for
        # subnormals, which a second pass (rare) tells apart
        big = _NONE
        for j in range(k):
            b = (mb[i, j] >> 52) & 0x7FF
            x = b - 1022 if b != 0 else _NONE
            ex[i, j] = x
            big = max(big, x)
            sub |= (b == 0) & (M[i, j] != 0.0)
        b = (qb[i] >> 52) & 0x7FF
        x = b - 1022 if b != 0 else _NONE
        ex[i, k] = x
        big = max(big, x)
        sub |= (b == 0) & (q[i] != 0.0)
        r[i] = 1 - big if big > _NONE else 0
    if sub:
        for i in range(k):
            big = _NONE
            for j in range(k + 1):
                v = q[i] if j == k else M[i, j]
                if ex[i, j] == _NONE and v != 0.0:
                    ex[i, j] = math.frexp(v)[1]
                big = max(big, ex[i, j])
            r[i] = 1 - big if big > _NONE else 0


@_jit
def _balance(ex, iterations, r, cc, best):
    """The exponents of :func:`equilibrate_exponents` from the exponent table ``ex``
    (k x (k + 1)) and the rows' first step ``r`` (:func:`_exponent_table`; rows to
    [1, 2), a full step: exact covariance under uniform scaling): r updated, c then t
    into ``cc`` (k + 1); ``best``: k + 1 ints of work space."""
    k = r.shape[0]
    for j in range(k + 1):
        cc[j] = 0
    for _ in range(iterations):
        changed = False
        # columns (and the load column), half steps; rows advance together (vectorised)
        for j in range(k + 1):
            best[j] = _NONE
        for i in range(k):
            ri = r[i]
            for j in range(k + 1):
                best[j] = max(best[j], ex[i, j] + ri)
        for j in range(k + 1):
            b = best[j] + cc[j]
            step = -(b // 2) if b > _NONE // 2 else 0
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
    ex = np.empty((k, k + 1), np.int64)
    r = np.empty(k, np.int64)
    cc = np.empty(2 * k + 2, np.int64)
    _exponent_table(M, q, _bits(M), _bits(q), ex, r)
    _balance(ex, iterations, r, cc[:k + 1], cc[k + 1:])
    return r, cc[:k].copy(), cc[k]


@_jit
def scale_data(M, q, iterations):
    """``(r, c, t, M', q', exact)``: the exponents of :func:`equilibrate_exponents`, the
    scaled data (``ldexp``, correctly rounded) and whether they are exact."""
    k = M.shape[0]
    ints = np.empty(3 * k + 2, np.int64)
    Ms = np.empty((k, k))
    qs = np.empty(k)
    exact = scale_into(M, q, iterations, np.empty((k, k + 1), np.int64), ints,
                       np.empty(k + 1), Ms, qs, False)
    return ints[:k].copy(), ints[k:2 * k].copy(), ints[2 * k], Ms, qs, exact


@_jit
def scale_into(M, q, iterations, ex, ints, f, Ms, qs, transposed):
    """:func:`scale_data` into given arrays: r into ``ints[:k]``, c then t into
    ``ints[k:2k+1]``, the scaled matrix into ``Ms`` (k x k; its transpose when
    ``transposed``) and ``qs``; returns whether the scaled data are exact.  Work space
    (one caller's allocations serve every step): ``ex`` k x (k + 1) ints, ``ints`` at
    least 3k + 2 ints, ``f`` k + 1 floats."""
    # the views made here, in code without branches, where numba drops their reference
    # counting (in a kernel with branches each costs ~15 ns)
    k = M.shape[0]
    r = ints[:k]
    cc = ints[k:2 * k + 1]
    _exponent_table(M, q, _bits(M), _bits(q), ex, r)
    _balance(ex, iterations, r, cc, ints[2 * k + 1:3 * k + 2])
    return _scaled(M, q, ex, r, cc, f, f.view(np.int64), Ms, qs, transposed)


@_jit
def _bits(x):
    """The int64 view of the bits of a contiguous float array."""
    return np.ascontiguousarray(x).view(np.int64)


@_jit
def _scaled(M, q, ex, r, cc, f, fb, Ms, qs, transposed):
    """The scaled data of :func:`scale_into` from the exponents (``fb``: f's bits)."""
    k = M.shape[0]
    exact = True
    lo = cc[0]
    hi = cc[0]
    for j in range(k + 1):
        lo = min(lo, cc[j])
        hi = max(hi, cc[j])
    for i in range(k):  # f_j = 2^(r_i + c_j) built from its bits (vectorises)
        ri = r[i]
        if -1020 <= ri + lo and ri + hi <= 1023:
            # in the normal range scaling is an exact multiplication: whole rows at
            # once, undone below when an entry leaves the normal range
            bad = False
            for j in range(k + 1):
                e = ex[i, j] + ri + cc[j]
                bad |= (e > 1023) | ((e < -1020) & (e > _NONE // 2))
                fb[j] = (ri + cc[j] + 1023) << 52  # a normal power of two: -1022..1023
            if not bad:
                if transposed:
                    for j in range(k):
                        Ms[j, i] = M[i, j] * f[j]
                else:
                    for j in range(k):
                        Ms[i, j] = M[i, j] * f[j]
                qs[i] = q[i] * f[k]
                continue
        for j in range(k + 1):
            # ldexp rounds outside the normal range; the round trip tells whether exact
            v = q[i] if j == k else M[i, j]
            e = ri + cc[j]
            s = ldexp(v, int(e))
            if v != 0.0 and ldexp(s, int(-e)) != v:
                exact = False
            if j == k:
                qs[i] = s
            elif transposed:
                Ms[j, i] = s
            else:
                Ms[i, j] = s
    return exact
