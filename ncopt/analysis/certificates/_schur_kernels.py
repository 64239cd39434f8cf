"""Compiled depth-first walk of the Tsatsomeros-Li tree (numba, ``cache=True``, GIL released).

The loop behind :class:`~ncopt.analysis.certificates.exhaustive.SchurTree` below its breadth-first
top levels: the numpy walk's design -- a batch of ``nb`` nodes of one depth, the node
index on the last (contiguous) axis, walked depth first, "exclude the next index, then
include it" -- compiled, so that a step costs no call overhead and the working set of a
batch (``nb sum_m m^2`` doubles) stays in the L2 cache.

State.  The batch on the current path at depth d has its matrices in the buffer of
depth ``L = Lv[d] <= d`` (the last batch of pivoted children computed at that depth,
``(k - L)^2`` rows of ``nb`` columns) at offset ``j = d - L`` (the exclusions taken
since): entry (a, b) of column i is ``buf[off[L] + ((a + j) ld + b + j) nb + i]``,
``ld = k - L``.  Its radii, bounds and index sets are row L of ``rho``, ``mu``,
``mask`` (exclusion changes none of them).  ``phase[d]``: 0 pivots undecided, 1
decided positive, 2 excluding child done, 3 done.  A batch of pivoted children at
depth d + 1 is written into the buffer of depth d + 1, which no batch on the path uses.

Below a batch of 5 x 5 nodes the walk does not descend: :func:`below5` decides the
30 nodes under each column in registers (the excluding and the pivoted child of a
node and their children, down to the leaves), and the loop over the columns is
vectorised.

The walk returns to the caller, its state kept in the arrays so that it resumes where
it stopped, after ``budget`` nodes (time limit, progress bar) and with the columns
(``flags[:st[COUNT]]``) that floats do not settle:

``FAIL``
    a pivot certainly not positive (``st[RESULT_MASK]`` the failing index set);
``DOUBT``
    pivots within their radius: the caller decides them in balls or rationals, moving
    the batch into the buffer of its own depth first when it is a view;
``EXACT_CHILD``
    pivoted children that floats cannot bound (the parent's pivot not above its
    radius, a value near overflow, a NaN): the caller recomputes those columns;
``SMALL``
    5 x 5 nodes below which not every node is certainly positive (or not every value
    finite): the caller decides those 30 nodes by the reference numpy walk.

Rigorous radii.  With float midpoints S (pivot ``p > rho``, column c, row d, every
``|S_ab| <= mu``), ``q = fl(1/p)``, ``C = max|c|``, ``D = max|d|``, ``cd = fl(C fl(D q))``
and the child ``S' = fl(S[1:, 1:] - fl(c fl(d q)))``: by monotonicity of rounding every
computed ``|c_a fl(d_b q)| <= cd`` and ``|S'_ab| <= fl(mu + cd)``, and every exact
entry of the child is within

    rho' = rho + (rho (C + D + rho + cd) + 2^-1074) / (p - rho) + 5 u (mu + cd)

of its midpoint: ``|c^ d^/p^ - c d/p| <= (C rho + rho (D + rho) + (C D / p) rho) /
(p - rho)`` for exact values within ``rho`` of the midpoints (``p^ >= p - rho``), and
the rounding of ``q``, ``fl(d q)``, the product and the difference is at most
``u |S| + (3u + O(u^2)) C D / p``.  Every term is a nonnegative product, sum or
quotient, so evaluated in floats it is exact within a factor ``(1 + u)`` per
operation: the inflation ``1 + 64 u`` covers that.  An underflowing operation errs by
at most ``2^-1075`` instead: in the numerator, divided by ``p - rho`` afterwards, the
added ``2^-1074`` covers it; in ``fl(d q)``, times ``|c| <= mu``, the slack of
``5u mu`` over the ``u mu`` needed; elsewhere the floor ``2^-900``.  A child whose
``mu'`` reaches ``2^1000`` is left to the caller, so every midpoint of a batch the walk
computes is finite.

Leaves.  The pivoted leaf of a 2 x 2 node ``[[p, d], [c, s]]`` is ``s - c d / p``,
with the sign of ``det = p s - c d`` (exact ``p^ > 0``): for exact entries within
``rho``, ``|p^ s^ - c^ d^ - (p s - c d)| <= rho (|p| + |s| + |c| + |d| + 2 rho)`` and
``fl(fl(p s) - fl(c d))`` is within ``(2u + u^2)(|p s| + |c d|)`` of ``p s - c d``:
no division.  A NaN or an infinity among a node's entries makes some comparison below
it false, so :func:`below5` answers "not clean", never a wrong "positive".
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["DONE", "BUDGET", "FAIL", "DOUBT", "EXACT_CHILD", "SMALL", "DEPTH", "NODES",
           "COUNT", "RESULT_MASK", "buffer_offsets", "walk"]

DONE, BUDGET, FAIL, DOUBT, EXACT_CHILD, SMALL = 0, 1, 2, 3, 4, 5
#: Indices into the walk's integer state ``st``.
DEPTH, NODES, COUNT, RESULT_MASK = 0, 1, 2, 3

_U = 2.0 ** -53
_INFLATE = 1.0 + 64 * _U
_TINY = 2.0 ** -900
_SUB = 2.0 ** -1074  # the smallest subnormal
_BIG = 2.0 ** 1000
_MU_UP = 1.0 + 16 * _U
_U3 = 3 * _U
_U5 = 5 * _U

# error_model="numpy": no ZeroDivisionError branch, so that divisions vectorise
_jit = numba.njit(cache=True, nogil=True, error_model="numpy")
# the helpers inlined in numba's IR, so that LLVM vectorises the loops that call them
_inline = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")


def buffer_offsets(k: int, depth0: int, nb: int) -> np.ndarray:
    """Offsets of the buffers of depths ``depth0 .. k - 1`` (``(k - l)^2 nb`` doubles
    each) in one flat array; entry ``k``: its size."""
    off = np.zeros(k + 1, dtype=np.int64)
    for lev in range(depth0, k):
        off[lev + 1] = off[lev] + (k - lev) ** 2 * nb
    return off


@_inline
def leaves2(p, d, c, s, r):
    """Both leaves of a 2 x 2 node ``[[p, d], [c, s]]`` (exact pivot positive, entries
    within ``r``) certainly positive: ``s``, and ``s - c d / p`` by the sign of
    ``p s - c d`` (see the module notes)."""
    ps = p * s
    pc = c * d
    e = (r * (abs(p) + abs(s) + abs(c) + abs(d) + 2.0 * r)
         + _U3 * (abs(ps) + abs(pc))) * _INFLATE + _TINY
    return (s > r) & (ps - pc > e)


@_inline
def child_bounds(p, q, C, D, r, mu):
    """Radius and bound of a pivoted child (module notes), and whether floats bound it:
    ``p > r`` and ``mu' < 2^1000``."""
    cd = C * (D * q)
    mu2 = (mu + cd) * _MU_UP
    r2 = (r + (r * (C + D + r + cd) + _SUB) / (p - r) + _U5 * (mu + cd)) * _INFLATE + _TINY
    return r2, mu2, (p > r) & (mu2 < _BIG)


@_inline
def max2(a, b):
    return a if a > b else b


@_inline
def below3(p, d1, d2, c1, s11, s12, c2, s21, s22, r, mu):
    """The 6 nodes below a 3 x 3 node ``[[p, d1, d2], [c1, s11, s12], [c2, s21, s22]]``
    (pivot decided positive) certainly positive, in registers: the excluding child
    ``S[1:, 1:]`` and the pivoted one ``T``, each with its leaves."""
    ok = (s11 > r) & leaves2(s11, s12, s21, s22, r)
    q = 1.0 / p
    e1 = d1 * q
    e2 = d2 * q
    r2, mu2, fine = child_bounds(p, q, max2(abs(c1), abs(c2)), max2(abs(d1), abs(d2)), r, mu)
    t11 = s11 - c1 * e1
    return ok & fine & (t11 > r2) & leaves2(t11, s12 - c1 * e2, s21 - c2 * e1,
                                            s22 - c2 * e2, r2)


@_inline
def below4(p, d1, d2, d3, c1, s11, s12, s13, c2, s21, s22, s23, c3, s31, s32, s33, r, mu):
    """The 14 nodes below a 4 x 4 node (pivot decided positive) certainly positive:
    :func:`below3` on ``S[1:, 1:]`` and on the pivoted child, after their pivots."""
    ok = (s11 > r) & below3(s11, s12, s13, s21, s22, s23, s31, s32, s33, r, mu)
    q = 1.0 / p
    e1 = d1 * q
    e2 = d2 * q
    e3 = d3 * q
    r2, mu2, fine = child_bounds(p, q, max2(max2(abs(c1), abs(c2)), abs(c3)),
                                 max2(max2(abs(d1), abs(d2)), abs(d3)), r, mu)
    t11 = s11 - c1 * e1
    return ok & fine & (t11 > r2) & below3(
        t11, s12 - c1 * e2, s13 - c1 * e3,
        s21 - c2 * e1, s22 - c2 * e2, s23 - c2 * e3,
        s31 - c3 * e1, s32 - c3 * e2, s33 - c3 * e3, r2, mu2)


@_inline
def below5(p, d1, d2, d3, d4, c1, s11, s12, s13, s14, c2, s21, s22, s23, s24,
           c3, s31, s32, s33, s34, c4, s41, s42, s43, s44, r, mu):
    """The 30 nodes below a 5 x 5 node (pivot decided positive) certainly positive:
    :func:`below4` on ``S[1:, 1:]`` and on the pivoted child, after their pivots."""
    ok = (s11 > r) & below4(s11, s12, s13, s14, s21, s22, s23, s24, s31, s32, s33, s34,
                            s41, s42, s43, s44, r, mu)
    q = 1.0 / p
    e1 = d1 * q
    e2 = d2 * q
    e3 = d3 * q
    e4 = d4 * q
    C = max2(max2(abs(c1), abs(c2)), max2(abs(c3), abs(c4)))
    D = max2(max2(abs(d1), abs(d2)), max2(abs(d3), abs(d4)))
    r2, mu2, fine = child_bounds(p, q, C, D, r, mu)
    t11 = s11 - c1 * e1
    return ok & fine & (t11 > r2) & below4(
        t11, s12 - c1 * e2, s13 - c1 * e3, s14 - c1 * e4,
        s21 - c2 * e1, s22 - c2 * e2, s23 - c2 * e3, s24 - c2 * e4,
        s31 - c3 * e1, s32 - c3 * e2, s33 - c3 * e3, s34 - c3 * e4,
        s41 - c4 * e1, s42 - c4 * e2, s43 - c4 * e3, s44 - c4 * e4, r2, mu2)


@_inline
def bad_columns(ok, flags, nb):
    """Write the columns i with ``ok[i] == 0`` to the front of ``flags`` (``ok`` may be
    ``flags`` itself: entry n <= i is written after entry i is read); their count."""
    n = 0
    for i in range(nb):
        if ok[i] == 0:
            flags[n] = i
            n += 1
    return n


@_jit
def walk(k, nb, depth0, buf, off, rho, mu, mask, Lv, phase, st, flags, budget,
         Q, CC, DD, NS, E):
    """Walk the batch whose roots (depth ``depth0``, pivots decided positive) are in
    the buffer of ``depth0``, resuming the state in ``Lv, phase, st``; returns a code
    (module constants) with ``st`` and ``flags`` telling where it stopped."""
    nodes = st[NODES]
    stop = nodes + budget
    d = st[DEPTH]
    # (slices rather than offsets in the loops: numba's negative-index wraparound on
    # computed offsets blocks vectorising)
    while True:
        ph = phase[d]
        if ph == 0:  # the batch's pivots
            if nodes >= stop:
                st[DEPTH], st[NODES] = d, nodes
                return BUDGET
            L = Lv[d]
            j = d - L
            ld = k - L
            o = off[L] + (j * ld + j) * nb
            pv = buf[o:o + nb]
            r_ = rho[L]
            nodes += nb
            bad = 0
            for i in range(nb):
                bad += 0 if pv[i] > r_[i] else 1
            if bad:
                st[DEPTH], st[NODES] = d, nodes
                n = 0
                for i in range(nb):
                    p = pv[i]
                    r = r_[i]
                    if p < -r or (p == 0.0 and r == 0.0):
                        st[RESULT_MASK] = mask[L, i] | (np.int64(1) << np.int64(d))
                        return FAIL
                    if not p > r:
                        flags[n] = i
                        n += 1
                st[COUNT] = n
                return DOUBT
            phase[d] = 1
        elif ph == 1:  # the excluding children: a view
            phase[d] = 2
            m = k - d
            if m == 1:
                phase[d] = 3
            elif m == 5:  # the 30 nodes below, in registers, one column at a time
                phase[d] = 3
                L = Lv[d]
                j = d - L
                ld = k - L
                o = off[L] + (j * ld + j) * nb
                x0 = buf[o:o + 5 * nb]  # rows 0 .. 4 of the node
                x1 = buf[o + ld * nb:o + (ld + 5) * nb]
                x2 = buf[o + 2 * ld * nb:o + (2 * ld + 5) * nb]
                x3 = buf[o + 3 * ld * nb:o + (3 * ld + 5) * nb]
                x4 = buf[o + 4 * ld * nb:o + (4 * ld + 5) * nb]
                r_ = rho[L]
                v_ = mu[L]
                bad = 0
                for i in range(nb):
                    ok = below5(
                        x0[i], x0[nb + i], x0[2 * nb + i], x0[3 * nb + i], x0[4 * nb + i],
                        x1[i], x1[nb + i], x1[2 * nb + i], x1[3 * nb + i], x1[4 * nb + i],
                        x2[i], x2[nb + i], x2[2 * nb + i], x2[3 * nb + i], x2[4 * nb + i],
                        x3[i], x3[nb + i], x3[2 * nb + i], x3[3 * nb + i], x3[4 * nb + i],
                        x4[i], x4[nb + i], x4[2 * nb + i], x4[3 * nb + i], x4[4 * nb + i],
                        r_[i], v_[i])
                    flags[i] = ok
                    bad += 0 if ok else 1
                nodes += 30 * (nb - bad)
                if bad:
                    st[DEPTH], st[NODES], st[COUNT] = d, nodes, bad_columns(flags, flags, nb)
                    return SMALL
            else:
                Lv[d + 1] = Lv[d]
                phase[d + 1] = 0
                d += 1
        elif ph == 2:  # the pivoted children, into the buffer of depth d + 1
            phase[d] = 3
            L = Lv[d]
            j = d - L
            ld = k - L
            m = k - d
            n1 = m - 1
            o = off[L] + (j * ld + j) * nb
            out = off[d + 1]
            p_ = buf[o:o + nb]
            r_ = rho[L]
            v_ = mu[L]
            q_ = Q[:nb]
            C_ = CC[:nb]
            D_ = DD[:nb]
            N_ = NS[:nb]
            for i in range(nb):
                q_[i] = 1.0 / p_[i]
                C_[i] = 0.0
                D_[i] = 0.0
                N_[i] = 0.0
            for b in range(1, m):
                x_ = buf[o + b * nb:o + (b + 1) * nb]
                e_ = E[(b - 1) * nb:b * nb]
                for i in range(nb):
                    x = x_[i]
                    e_[i] = x * q_[i]
                    a_ = abs(x)
                    D_[i] = a_ if a_ > D_[i] else D_[i]
                    N_[i] += a_  # a NaN stays: max() would pass it over
            for a in range(1, m):
                row = o + a * ld * nb
                c_ = buf[row:row + nb]
                for i in range(nb):
                    a_ = abs(c_[i])
                    C_[i] = a_ if a_ > C_[i] else C_[i]
                    N_[i] += a_
                for b in range(1, m):
                    x_ = buf[row + b * nb:row + (b + 1) * nb]
                    e_ = E[(b - 1) * nb:b * nb]
                    do = out + ((a - 1) * n1 + b - 1) * nb
                    y_ = buf[do:do + nb]
                    for i in range(nb):
                        y_[i] = x_[i] - c_[i] * e_[i]
            r2 = rho[d + 1]
            v2 = mu[d + 1]
            bad = 0
            for i in range(nb):
                r2[i], v2[i], fine = child_bounds(p_[i], q_[i], C_[i], D_[i], r_[i], v_[i])
                fine &= N_[i] == N_[i]
                N_[i] = 1.0 if fine else 0.0
                bad += 0 if fine else 1
            bit = np.int64(1) << np.int64(d)
            for i in range(nb):
                mask[d + 1, i] = mask[L, i] | bit
            Lv[d + 1] = d + 1
            phase[d + 1] = 0
            d += 1
            if bad:
                st[DEPTH], st[NODES], st[COUNT] = d, nodes, bad_columns(N_, flags, nb)
                return EXACT_CHILD
        else:  # done: up
            if d == depth0:
                st[DEPTH], st[NODES] = d, nodes
                return DONE
            d -= 1
