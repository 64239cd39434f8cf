"""Batched float decisions: the mapping (2.3) -> A* = A1^-1 A2 at every point of a
chunk, then the principal minors, the singularity case or the solution count, each with
a relative margin; a point within the margin is marked doubtful (decided exactly per
point by the caller)."""

from __future__ import annotations

import itertools

import numpy as np

from ...analysis.sectors import classify_k2_batch
from ...mechanics.reduction import (
    FAITHFUL,
    defining_mappings,
    hadamard_ratio,
    scaled_min_eigenvalue,
)
from ._space import Points

__all__ = ["batched_lcps", "lcp_of_mapping", "lcp_of_entries", "take", "decide", "minor_signs",
           "subsets", "cancelled_diagonal", "MARGIN", "A1_RATIO"]

#: Decisions closer to zero than this (relative to their Hadamard scale) are redone exactly.
MARGIN = 1e-8
#: A1 whose Hadamard ratio |det| / prod(column norms) is below this is treated per point
#: (above it the rounding error of A* = A1^-1 A2 stays far below MARGIN).
A1_RATIO = 1e-6
_BATCH_SOLVE_MAX_K = 4  # batched enumeration of 2^k bases for what="solve"
_BATCH_MINORS_MAX_K = 8


def take(A: np.ndarray, points: np.ndarray) -> np.ndarray:
    """``A[points]`` along the first axis; a broadcast array (one matrix for every
    point: a sweep over friction and loads) stays a broadcast, not a copy."""
    if A.ndim and A.shape[0] and A.strides[0] == 0:
        return np.broadcast_to(A[0], (len(points),) + A.shape[1:])
    return A[points]


def batched_lcps(kinds, space: Points, points: np.ndarray, *, loads: bool = True):
    """(2.3) -> (3.2) at ``points`` of a chunk, grouped by which contacts are eliminated.

    Yields ``(points, M, q, doubtful)`` per group; M has shape (n, k', k') with k' the
    number of complementary pairs (possibly 0); q is None unless ``loads`` (certify and
    classify read M only).
    """
    W, H, c = take(space.W, points), space.H[points], space.c[points]
    # nearly redundant contacts: the float Delassus matrix has lost its smallest
    # eigenvalue, the per-point path recomputes it exactly (or refuses the point)
    if W.shape[0] and W.strides[0] == 0:
        unresolved = np.broadcast_to(scaled_min_eigenvalue(W[:1]) <= FAITHFUL, (len(points),))
    else:
        unresolved = scaled_min_eigenvalue(W) <= FAITHFUL
    for g in defining_mappings(kinds, W, H, c, guard=A1_RATIO):
        pts, doubtful = points[g.points], g.doubtful | unresolved[g.points]
        if not g.roles:
            yield pts, np.zeros((len(pts), 0, 0)), np.zeros((len(pts), 0)), doubtful
            continue
        M, q, singular = lcp_of_mapping(g.A1, g.A2, g.B if loads else None)
        absolute = list(defining_mappings(kinds, np.abs(W[g.points]), np.abs(H[g.points]),
                                          np.abs(c[g.points])))
        if len(absolute) != 1 or absolute[0].A2.shape != g.A2.shape:
            cancelled = np.ones(len(pts), dtype=bool)  # another structure: per point
        else:
            cancelled = cancelled_diagonal(g.A1, absolute[0].A2, M, singular)
        yield pts, M, q, doubtful | singular | cancelled


def cancelled_diagonal(A1, A2_terms, M, singular) -> np.ndarray:
    """Points where a diagonal entry of A* (a 1 x 1 principal minor) is a cancellation of
    much larger terms: near a threshold ``1 + cos(th) (cos(th) - mu sin(th))`` is a
    difference of terms of size 1, so floats may have lost its sign while the minor's own
    size (its margin's scale) cannot show it.  ``A2_terms`` bounds the magnitudes of the
    terms of A2's entries (the mapping of |W|, |H|, |c|, or the affine parts' moduli);
    such points are decided per point, for the exact mechanism (issue 19)."""
    A1 = np.where(singular[:, None, None], np.eye(A1.shape[1]), A1)
    terms = np.einsum("nii->ni", np.abs(np.linalg.inv(A1)) @ np.abs(A2_terms))
    diag = np.abs(np.einsum("nii->ni", _array(M)))
    return (diag <= MARGIN * terms).any(axis=1)


def lcp_of_mapping(A1: np.ndarray, A2: np.ndarray, B: np.ndarray | None):
    """``M = A1^-1 A2`` and ``q = A1^-1 B`` (the LCP (3.2) of the mapping (2.3)), batched.

    Returns ``(M, q, singular)``: ``singular`` marks the points whose A1 has a Hadamard
    ratio ``|det A1| / prod(column norms)`` at most :data:`A1_RATIO` (those carry the
    identity in place of A1; the caller decides them exactly).  For one and two pairs
    (the common sweeps) in closed form on the entries: numpy's batched matmul, inverse
    and small-axis reductions cost several times more than the arithmetic.
    """
    n, kr = A1.shape[:2]
    if kr == 1:
        a = A1[:, 0, 0]
        singular = ~(np.abs(a) > 0)  # the ratio of a 1 x 1 matrix is 1 or 0
        inv = 1.0 / np.where(singular, 1.0, a)
        M = A2 * inv[:, None, None]
        return M, None if B is None else B * inv[:, None], singular
    if kr == 2:
        comps = [[A1[:, i, j] for j in range(2)] for i in range(2)]
        rhs = [[A2[:, i, j] for j in range(2)] for i in range(2)]
        M, q, singular = lcp_of_entries(comps, rhs, None if B is None else [B[:, 0], B[:, 1]])
        return _array(M), q, singular
    singular = hadamard_ratio(A1) <= A1_RATIO
    A1inv = np.linalg.inv(np.where(singular[:, None, None], np.eye(kr), A1))
    M = A1inv @ A2
    return M, None if B is None else np.einsum("nij,nj->ni", A1inv, B), singular


def lcp_of_entries(A1, A2, B):
    """:func:`lcp_of_mapping` for two pairs, from the entries: ``A1[i][j]`` and
    ``A2[i][j]`` are arrays over the points (``B[i]`` too, or None).  Returns ``(M, q,
    singular)`` with M as the nested list of its entries (what :func:`decide` reads
    fastest) and q of shape (n, 2)."""
    (a, b), (c, d) = A1
    det = a * d - b * c
    # the Hadamard ratio |det| / (|col 1| |col 2|) above A1_RATIO, squared (no roots)
    singular = ~(det * det > A1_RATIO ** 2 * ((a * a + c * c) * (b * b + d * d)))
    if singular.any():
        a, d = np.where(singular, 1.0, a), np.where(singular, 1.0, d)
        b, c = np.where(singular, 0.0, b), np.where(singular, 0.0, c)
        det = np.where(singular, 1.0, det)
    r = 1.0 / det
    i00, i01, i10, i11 = d * r, -b * r, -c * r, a * r
    (e00, e01), (e10, e11) = A2
    M = [[i00 * e00 + i01 * e10, i00 * e01 + i01 * e11],
         [i10 * e00 + i11 * e10, i10 * e01 + i11 * e11]]
    if B is None:
        return M, None, singular
    q = np.empty((len(det), 2))
    q[:, 0] = i00 * B[0] + i01 * B[1]
    q[:, 1] = i10 * B[0] + i11 * B[1]
    return M, q, singular


def _shape(M) -> tuple[int, int]:
    """(points, pairs) of a batch of matrices: an (n, k, k) array, or (k = 2) the
    nested list of its entries over the points (:func:`lcp_of_entries`)."""
    if isinstance(M, list):
        return len(M[0][0]), len(M)
    return M.shape[0], M.shape[1]


def _entry(M, i: int, j: int) -> np.ndarray:
    return M[i][j] if isinstance(M, list) else M[:, i, j]


def _array(M) -> np.ndarray:
    if not isinstance(M, list):
        return M
    out = np.empty((len(M[0][0]), len(M), len(M)))
    for i, row in enumerate(M):
        for j, v in enumerate(row):
            out[:, i, j] = v
    return out


def subsets(k: int):
    return [a for s in range(1, k + 1) for a in itertools.combinations(range(k), s)]


def minor_signs(M: np.ndarray):
    """Signs of every principal minor, batched; 0 where within the margin (doubtful).

    The margin of ``det M_aa`` is relative to the product of the norms of the rows
    ``M[i, :]``, i in a, whole: every entry of M carries a rounding error of the size of
    its row (M = A1^-1 A2 is computed), so a minor small against its rows -- a 1 x 1
    minor m_ii near 0 beside large entries of its row -- is doubtful, not trusted by its
    own size (which trusted every nonzero diagonal entry).
    """
    _, k = _shape(M)
    rows = []
    for i in range(k):
        sq = _entry(M, i, 0) ** 2
        for j in range(1, k):
            sq = sq + _entry(M, i, j) ** 2
        rows.append(np.sqrt(sq))
    out = {}
    for a in subsets(k):
        if len(a) == 1:  # closed forms
            det = _entry(M, a[0], a[0])
        elif len(a) == 2:
            (i, j) = a
            det = _entry(M, i, i) * _entry(M, j, j) - _entry(M, i, j) * _entry(M, j, i)
        else:
            det = np.linalg.det(M[:, list(a)][:, :, list(a)])
        scale = rows[a[0]]
        for i in a[1:]:
            scale = scale * rows[i]
        sign = np.sign(det).astype(np.int8)
        sign[np.abs(det) <= MARGIN * np.maximum(scale, 1e-300)] = 0
        out[a] = sign
    return out


def decide(what: str, M: np.ndarray, q: np.ndarray):
    """Batched decision for one structure group; k' = 0 (no pairs) is always regular.
    ``q`` (the loads) is read by ``what="solve"`` only; M is an (n, k, k) array or, for
    two pairs, the nested list of its entries (:func:`lcp_of_entries`)."""
    n, k = _shape(M)
    if k == 0:
        return ({"is_p": np.ones(n)} if what == "certify" else
                {"kind": np.full(n, "regular"), "case": np.full(n, "")} if what == "classify"
                else {"count": np.ones(n), "complete": np.ones(n, dtype=bool)}), \
            np.zeros(n, dtype=bool)
    # a point whose float M (or, to solve, q) overflowed -- A1^-1 A2, A1^-1 B beyond the
    # float range, inf - inf = NaN -- is decided by no float test: per point, exactly
    if isinstance(M, list):  # the nested entries of k = 2 (lcp_of_entries)
        lost = ~np.logical_and.reduce([np.isfinite(v) for row in M for v in row])
    else:
        lost = ~np.isfinite(M).all(axis=(1, 2))
    if what == "solve":
        lost |= ~np.isfinite(q).all(axis=1)
    vals, doubtful = _decide(what, M, q, n, k)
    return vals, doubtful | lost


def _decide(what: str, M, q, n: int, k: int):
    if what == "certify":
        if k > _BATCH_MINORS_MAX_K:
            return {"is_p": np.zeros(n)}, np.ones(n, dtype=bool)
        return _decide_certify(M)
    if what == "classify":
        return _decide_classify(M)
    return _decide_solve(_array(M), q)


def _decide_certify(M):
    signs = minor_signs(M)
    stack = np.stack(list(signs.values()))
    doubtful = (stack == 0).any(axis=0) & ~(stack < 0).any(axis=0)
    is_p = np.where((stack > 0).all(axis=0), 1.0, 0.0)
    return {"is_p": is_p}, doubtful


def _decide_classify(M):
    n, k = _shape(M)
    kind = np.full(n, "", dtype="<U11")
    case = np.full(n, "", dtype="<U1")
    if k == 1:
        a = _entry(M, 0, 0)
        kind[:] = np.where(a > 0, "regular", "fold")  # the paper's k = 1: A1 A2 < 0 folds
        return {"kind": kind, "case": case}, np.abs(a) <= MARGIN
    if k == 2:
        kind, case, doubtful = classify_k2_batch(M, margin=MARGIN)
        return {"kind": kind, "case": case}, doubtful
    return {"kind": kind, "case": case}, np.ones(n, dtype=bool)


def _decide_solve(M, q):
    """Count the feasible complementary bases of small LCPs, batched."""
    n, k = q.shape
    count = np.zeros(n)
    doubtful = np.zeros(n, dtype=bool)
    if k > _BATCH_SOLVE_MAX_K:
        return {"count": count, "complete": np.ones(n, bool)}, np.ones(n, dtype=bool)
    scale = 1.0 + np.abs(q).max(axis=1)
    low = q.min(axis=1)  # the empty support: z = 0, w = q
    count += low > MARGIN * scale
    doubtful |= np.abs(low) <= MARGIN * scale
    for a in subsets(k):
        a = list(a)
        Maa = M[:, a][:, :, a]
        ratio = hadamard_ratio(np.swapaxes(Maa, 1, 2))
        bad = ratio <= A1_RATIO
        doubtful |= bad
        Msafe = np.where(bad[:, None, None], np.eye(len(a)), Maa)
        za = np.linalg.solve(Msafe, -q[:, a][:, :, None])[:, :, 0]
        z = np.zeros_like(q)
        z[:, a] = za
        w = np.einsum("nij,nj->ni", M, z) + q
        w[:, a] = 0.0
        zs = 1.0 + np.abs(z).max(axis=1) * np.abs(M).max(axis=(1, 2)) + np.abs(q).max(axis=1)
        lo = np.minimum(za.min(axis=1), np.delete(w, a, axis=1).min(axis=1, initial=np.inf))
        count += (lo > MARGIN * zs) & ~bad
        doubtful |= (np.abs(lo) <= MARGIN * zs) & ~bad
    return {"count": count, "complete": np.ones(n, dtype=bool)}, doubtful

