"""Batched float decisions: the mapping (2.3) -> A* = A1^-1 A2 at every point of a
chunk, then the principal minors, the singularity case or the solution count, each with
a relative margin; a point within the margin is marked doubtful (decided exactly per
point by the caller)."""

from __future__ import annotations

import itertools

import numpy as np

from ...mechanics.reduction import (
    FAITHFUL,
    defining_mappings,
    hadamard_ratio,
    scaled_min_eigenvalue,
)
from ._space import Points

__all__ = ["batched_lcps", "decide", "minor_signs", "subsets", "small_inverse", "MARGIN",
           "A1_RATIO"]

#: Decisions closer to zero than this (relative to their Hadamard scale) are redone exactly.
MARGIN = 1e-8
#: A1 whose Hadamard ratio |det| / prod(column norms) is below this is treated per point
#: (above it the rounding error of A* = A1^-1 A2 stays far below MARGIN).
A1_RATIO = 1e-6
_BATCH_SOLVE_MAX_K = 4  # batched enumeration of 2^k bases for what="solve"
_BATCH_MINORS_MAX_K = 8


def batched_lcps(kinds, space: Points, points: np.ndarray):
    """(2.3) -> (3.2) at ``points`` of a chunk, grouped by which contacts are eliminated.

    Yields ``(points, M, q, doubtful)`` per group; M has shape (n, k', k') with k' the
    number of complementary pairs (possibly 0).
    """
    every = len(points) == space.c.shape[0]
    W, H, c = (space.W, space.H, space.c) if every else \
        (space.W[points], space.H[points], space.c[points])
    # nearly redundant contacts: the float Delassus matrix has lost its smallest
    # eigenvalue, the per-point path recomputes it exactly (or refuses the point)
    unresolved = scaled_min_eigenvalue(W) <= FAITHFUL
    for g in defining_mappings(kinds, W, H, c, guard=A1_RATIO):
        pts, doubtful = points[g.points], g.doubtful | unresolved[g.points]
        kr = len(g.roles)
        if kr == 0:
            yield pts, np.zeros((len(pts), 0, 0)), np.zeros((len(pts), 0)), doubtful
            continue
        doubtful |= hadamard_ratio(g.A1) <= A1_RATIO
        A1s = np.where(doubtful[:, None, None], np.eye(kr), g.A1)
        A1inv = small_inverse(A1s)
        M = A1inv @ g.A2
        q = np.einsum("nij,nj->ni", A1inv, g.B)
        yield pts, M, q, doubtful


def small_inverse(A: np.ndarray) -> np.ndarray:
    """Batched inverse; closed forms for 1 x 1 and 2 x 2 (the common sweeps) are faster."""
    k = A.shape[1]
    if k == 1:
        return 1.0 / A
    if k == 2:
        det = A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0]
        inv = np.empty_like(A)
        inv[:, 0, 0], inv[:, 1, 1] = A[:, 1, 1] / det, A[:, 0, 0] / det
        inv[:, 0, 1], inv[:, 1, 0] = -A[:, 0, 1] / det, -A[:, 1, 0] / det
        return inv
    return np.linalg.inv(A)


def subsets(k: int):
    return [a for s in range(1, k + 1) for a in itertools.combinations(range(k), s)]


def minor_signs(M: np.ndarray):
    """Signs of every principal minor, batched; 0 where within the margin (doubtful)."""
    out = {}
    for a in subsets(M.shape[1]):
        sub = M[:, list(a)][:, :, list(a)]
        det = np.linalg.det(sub)
        scale = np.linalg.norm(sub, axis=2).prod(axis=1)
        sign = np.sign(det).astype(np.int8)
        sign[np.abs(det) <= MARGIN * np.maximum(scale, 1e-300)] = 0
        out[a] = sign
    return out


def decide(what: str, M: np.ndarray, q: np.ndarray):
    """Batched decision for one structure group; k' = 0 (no pairs) is always regular."""
    n, k = q.shape
    if k == 0:
        return ({"is_p": np.ones(n)} if what == "certify" else
                {"kind": np.full(n, "regular"), "case": np.full(n, "")} if what == "classify"
                else {"count": np.ones(n), "complete": np.ones(n, dtype=bool)}), \
            np.zeros(n, dtype=bool)
    if what == "certify":
        if k > _BATCH_MINORS_MAX_K:
            return {"is_p": np.zeros(n)}, np.ones(n, dtype=bool)
        return _decide_certify(M)
    if what == "classify":
        return _decide_classify(M)
    return _decide_solve(M, q)


def _decide_certify(M):
    signs = minor_signs(M)
    stack = np.stack(list(signs.values()))
    doubtful = (stack == 0).any(axis=0) & ~(stack < 0).any(axis=0)
    is_p = np.where((stack > 0).all(axis=0), 1.0, 0.0)
    return {"is_p": is_p}, doubtful


def _decide_classify(M):
    k = M.shape[1]
    n = M.shape[0]
    kind = np.full(n, "", dtype="<U11")
    case = np.full(n, "", dtype="<U1")
    if k == 1:
        a = M[:, 0, 0]
        kind[:] = np.where(a > 0, "regular", "fold")  # the paper's k = 1: A1 A2 < 0 folds
        return {"kind": kind, "case": case}, np.abs(a) <= MARGIN
    if k == 2:
        from ...analysis.singularities import classify_k2_batch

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

