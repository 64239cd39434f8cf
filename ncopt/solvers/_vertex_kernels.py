"""Compiled loop of the vertex enumeration of bipartite LCPs (:mod:`._bimatrix`).

One polyhedron ``X = {u in R^d : u >= 0, A u + h >= 0}`` with its ``d + nc`` constraints
called *labels* (0..d-1 the coordinates, d..d+nc-1 the rows of A).  A *basis* is a set
N of d labels (a bit mask) whose constraints are tight and independent: with
``S = {coordinates not in N}`` and ``C = {rows in N}`` (|S| = |C| = s) the vertex is
``u_S = -A_CS^-1 h_C``, zero elsewhere.  The dictionary of N expresses the other
labels' slacks through N's: ``s_B = beta + D s_N``.

:func:`traverse` walks the graph of lexicographically feasible bases (Dantzig's
perturbation ``h_r -> h_r + eps^pi(r)``, pi putting the rows before the coordinates):
for each basis on its stack it solves the dictionary afresh (an s x s inverse, so no
error accumulates along the walk), checks that every basic slack is clearly positive,
and for every nonbasic label makes the ratio test; each neighbour not seen before is
put on the stack.  A decision within its error estimate -- a slack, a pivot entry or two
ratios within ``SAFETY eps k cond mag`` of each other, with cond = ``||A_CS||
||A_CS^-1||`` and mag the largest entry of the dictionary -- is not made: the basis is
handed back to the caller, which decides it in rational arithmetic.  This is the error
model of the principal-pivot tree of :mod:`.enumerate_`.

The same source runs as plain Python (small problems: no numba start-up) and compiled
(``_vertex_kernels_compiled``), like :mod:`._kernels`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["traverse", "rehash", "insert", "pick", "SAFETY", "DONE", "FULL", "PAUSED"]

_TWIN = "ncopt.solvers._vertex_kernels_compiled"
if __name__ == _TWIN:
    import numba as _numba
else:
    _numba = None

#: A float decision must clear its error estimate by this factor (as in the tree).
SAFETY = 1e4
_EPS = 2.0 ** -52
#: traverse's return codes: stack empty; hash table at half load (grow and call again);
#: paused after ``budget`` bases (the caller checks its deadline and calls again)
DONE, FULL, PAUSED = 0, 1, 2
#: a splitmix-style mix of the bit masks (odd multipliers below 2^63: int64 wraps)
_MULT = 0x5851F42D4C957F2D
_MULT2 = 0x14057B7EF767814F


def _jit(fn):
    return fn if _numba is None else _numba.njit(cache=True, nogil=True)(fn)


@_jit
def _slot(table, key):
    """Index of ``key`` in the open-addressing table, or of the empty slot it goes to."""
    cap = table.shape[0]
    x = key * _MULT
    x ^= x >> 31
    x *= _MULT2
    x ^= x >> 29
    i = x & (cap - 1)
    while table[i] != -1 and table[i] != key:
        i = (i + 1) & (cap - 1)
    return i


@_jit
def insert(table, key):
    """Put ``key`` in the table; True when it was not there before."""
    i = _slot(table, key)
    if table[i] == key:
        return False
    table[i] = key
    return True


@_jit
def rehash(old, new):
    for key in old:
        if key != -1:
            new[_slot(new, key)] = key


@_jit
def _dictionary(A, h, d, nc, mask, D, beta, rowlab, collab):
    """The dictionary of basis ``mask`` into D (nc x d), beta (nc), with the labels of
    its rows and columns; returns ``(ok, tol)`` (ok False: numerically singular)."""
    one = np.int64(1)
    S = np.empty(d, np.int64)
    C = np.empty(d, np.int64)
    s = 0
    c = 0
    nb = 0
    nn = 0
    for lab in range(d + nc):
        inside = (mask >> lab) & one
        if inside:
            collab[nn] = lab
            nn += 1
            if lab >= d:
                C[c] = lab - d
                c += 1
        else:
            rowlab[nb] = lab
            nb += 1
            if lab < d:
                S[s] = lab
                s += 1
    if s != c or nn != d:
        return False, 0.0
    # W = A_CS^-1 by Gauss-Jordan with partial pivoting
    W = np.zeros((s, 2 * s))
    norm_b = 0.0
    for a in range(s):
        rs = 0.0
        for b in range(s):
            W[a, b] = A[C[a], S[b]]
            rs += abs(W[a, b])
        W[a, s + a] = 1.0
        norm_b = max(norm_b, rs)
    for col in range(s):
        p = col
        for r in range(col + 1, s):
            if abs(W[r, col]) > abs(W[p, col]):
                p = r
        if not abs(W[p, col]) > 0.0:
            return False, 0.0
        if p != col:
            for t in range(2 * s):
                W[p, t], W[col, t] = W[col, t], W[p, t]
        piv = W[col, col]
        for t in range(2 * s):
            W[col, t] /= piv
        for r in range(s):
            if r != col:
                f = W[r, col]
                if f != 0.0:
                    for t in range(2 * s):
                        W[r, t] -= f * W[col, t]
    norm_w = 0.0
    for a in range(s):
        rs = 0.0
        for b in range(s):
            rs += abs(W[a, s + b])
        norm_w = max(norm_w, rs)
    # u_S and the directions DS[:, j] of the nonbasic labels, restricted to S
    u = np.zeros(s)
    for a in range(s):
        acc = 0.0
        for b in range(s):
            acc -= W[a, s + b] * h[C[b]]
        u[a] = acc
    DS = np.zeros((s, d))
    pos = 0
    for j in range(d):
        lab = collab[j]
        if lab >= d:
            # a tight row of C: its position among C
            r = lab - d
            for b in range(s):
                if C[b] == r:
                    pos = b
            for a in range(s):
                DS[a, j] = W[a, s + pos]
        else:
            for a in range(s):
                acc = 0.0
                for b in range(s):
                    acc -= W[a, s + b] * A[C[b], lab]
                DS[a, j] = acc
    mag = 0.0
    si = 0
    for r in range(nc):
        lab = rowlab[r]
        if lab < d:
            # a basic coordinate: its own row of DS
            while S[si] != lab:
                si += 1
            beta[r] = u[si]
            for j in range(d):
                D[r, j] = DS[si, j]
        else:
            row = lab - d
            acc = h[row]
            for b in range(s):
                acc += A[row, S[b]] * u[b]
            beta[r] = acc
            for j in range(d):
                cl = collab[j]
                v = A[row, cl] if cl < d else 0.0
                for b in range(s):
                    v += A[row, S[b]] * DS[b, j]
                D[r, j] = v
        mag = max(mag, abs(beta[r]))
        for j in range(d):
            mag = max(mag, abs(D[r, j]))
    cond = max(1.0, norm_b * norm_w)
    tol = SAFETY * _EPS * (d + nc) * cond * max(mag, 1.0)
    if not (tol < 1e300 and mag < 1e300):
        return False, 0.0
    return True, tol


@_jit
def traverse(A, h, d, nc, table, count, stack, top, vert, nvert, amb, namb, budget):
    """Walk the lexicographic basis graph from the bases on ``stack[:top]``.

    ``table`` holds every basis seen (``count`` of them; -1 marks an empty slot).
    Bases decided in floats -- every basic slack clearly positive: a nondegenerate
    vertex whose labels are exactly N -- go to ``vert``; bases with an undecided slack
    (or numerically singular) to ``amb`` (the caller decides them exactly and pushes
    their neighbours); bases with a slack clearly negative are dropped (a candidate
    pushed by an undecided ratio test that is no vertex).  Returns ``(code, count,
    top, nvert, namb, visited)`` with code :data:`DONE`, :data:`FULL` (the table is
    half full, or ``vert``/``amb`` are: grow them) or :data:`PAUSED` (``budget`` bases
    done).
    """
    one = np.int64(1)
    D = np.empty((nc, d))
    beta = np.empty(nc)
    rowlab = np.empty(nc, np.int64)
    collab = np.empty(d, np.int64)
    cap = table.shape[0]
    done = 0
    while top > 0:
        if 2 * (count + d * nc) >= cap or nvert >= vert.shape[0] or namb >= amb.shape[0]:
            return FULL, count, top, nvert, namb, done
        if done >= budget:
            return PAUSED, count, top, nvert, namb, done
        top -= 1
        mask = stack[top]
        done += 1
        ok, tol = _dictionary(A, h, d, nc, mask, D, beta, rowlab, collab)
        infeasible = False
        if ok:
            for r in range(nc):
                if beta[r] < -tol:
                    infeasible = True
                elif not beta[r] > tol:
                    ok = False
        if infeasible and ok:
            continue
        if not ok:
            amb[namb] = mask
            namb += 1
            continue
        # one ratio test per nonbasic label.  Where floats cannot tell which row leaves
        # (ratios within their error, or a pivot entry within its error of zero), every
        # candidate is pushed: the lexicographic one is among them, and a candidate that
        # is no lexicographically feasible basis is refused when it is decided itself.
        vert[nvert] = mask
        nvert += 1
        for j in range(d):
            rho1 = np.inf
            err1 = 0.0
            for r in range(nc):
                v = D[r, j]
                if v < -tol:
                    rho = beta[r] / -v
                    if rho < rho1:
                        rho1, err1 = rho, (tol + rho * tol) / -v
            out = mask & ~(one << collab[j])
            for r in range(nc):
                v = D[r, j]
                if v < -tol:
                    rho = beta[r] / -v
                    if rho - rho1 > err1 + (tol + rho * tol) / -v:
                        continue
                elif v <= tol:
                    if (beta[r] - tol) / tol > rho1 + err1:
                        continue  # even if negative, its ratio is beyond the minimum
                else:
                    continue
                key = out | (one << rowlab[r])
                if insert(table, key):
                    count += 1
                    stack[top] = key
                    top += 1
    return DONE, count, top, nvert, namb, done


def _quiet(fn):
    """Plain Python computes with numpy scalars, which warn where int64 arithmetic
    wraps (the hash) or a float overflows (decided by the caller); compiled code does
    neither."""
    import functools

    @functools.wraps(fn)
    def run(*args):
        with np.errstate(all="ignore"):
            return fn(*args)
    return run


if _numba is None:
    traverse, rehash, insert = _quiet(traverse), _quiet(rehash), _quiet(insert)


# -- which copy to run ---------------------------------------------------------------------
#: Polyhedra with at least this many labels run the compiled twin (plain Python below,
#: unless the twin is loaded already), the threshold of :mod:`._kernels`.
COMPILE_FROM = 12


def _twin():
    from ._kernels import twin_of

    return twin_of(_TWIN, __file__)


def pick(k: int):
    """This module (plain Python) or its compiled twin, by size (``NCOPT_KERNELS``
    forces one, as for :mod:`._kernels`)."""
    import os
    import sys

    force = os.environ.get("NCOPT_KERNELS", "auto")
    if force == "python" or _numba is not None:
        return sys.modules[__name__]
    if force == "compiled" or k >= COMPILE_FROM or _TWIN in sys.modules:
        return _twin() or sys.modules[__name__]
    return sys.modules[__name__]
