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

__all__ = ["ldexp", "equilibrate_exponents", "scale_data"]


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
def _exponent_table(M, q):
    """``math.frexp(v)[1]`` of every entry of ``[M q]`` (k x (k + 1); ``_NONE`` for
    zeros), from the bits where v is normal."""
    k = M.shape[0]
    ex = np.empty((k, k + 1), np.int64)
    mb = np.ascontiguousarray(M).reshape(k * k).view(np.int64)
    qb = np.ascontiguousarray(q).view(np.int64)
    sub = False
    for i in range(k):
        # branch-free over a row (vectorises): the biased exponent, zero for 0 and for
        # subnormals, which a second pass (rare) tells apart
        for j in range(k):
            b = (mb[i * k + j] >> 52) & 0x7FF
            ex[i, j] = b - 1022 if b != 0 else _NONE
            sub |= (b == 0) & (M[i, j] != 0.0)
        b = (qb[i] >> 52) & 0x7FF
        ex[i, k] = b - 1022 if b != 0 else _NONE
        sub |= (b == 0) & (q[i] != 0.0)
    if sub:
        for i in range(k):
            for j in range(k + 1):
                v = q[i] if j == k else M[i, j]
                if ex[i, j] == _NONE and v != 0.0:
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
    fb = f.view(np.int64)  # f_j = 2^(r_i + c_j) built from its bits (vectorises)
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
                fb[j] = (ri + cc[j] + 1023) << 52  # a normal power of two: -1022..1023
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
            else:
                Ms[i, j] = s
    return r, cc[:k].copy(), cc[k], Ms, qs, exact

