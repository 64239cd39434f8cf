"""Structure of M that enumeration exploits, found exactly and cheaply.

* :func:`bipartition` -- pairs R, C with ``M_RR = 0`` and ``M_CC = 0`` (a bimatrix game's
  LCP): every pattern is then decided from the vertices of two polyhedra
  (:mod:`._bimatrix`);
* :func:`duplicate_columns` -- equal columns of M: every index set holding both is
  singular, and is decided from the set without one of them (:mod:`.enumerate_`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["bipartition", "duplicate_columns", "EqualColumns", "MAX_LABELS"]

#: label sets are int64 bit masks
MAX_LABELS = 62


def bipartition(lcp):
    """``(R, C)``: index arrays with ``M_RR = 0`` and ``M_CC = 0`` (exactly), both
    nonempty, or None when the LCP has no such split (or its floats are not its exact
    data, or k exceeds :data:`MAX_LABELS`)."""
    if not lcp.exact_in_floats or lcp.k < 2 or lcp.k > MAX_LABELS:
        return None
    M = np.asarray(lcp.M)
    nz = (M != 0) | (M.T != 0)
    if nz.diagonal().any():
        return None
    k = lcp.k
    colour = np.full(k, -1)
    for root in range(k):
        if colour[root] >= 0:
            continue
        colour[root] = 0
        todo = [root]
        while todo:
            i = todo.pop()
            for j in np.flatnonzero(nz[i]):
                if colour[j] < 0:
                    colour[j] = 1 - colour[i]
                    todo.append(j)
                elif colour[j] == colour[i]:
                    return None
    R, C = np.flatnonzero(colour == 0), np.flatnonzero(colour == 1)
    if not len(R) or not len(C):
        return None
    return R, C


def duplicate_columns(lcp) -> list[tuple[int, int, int]]:
    """``(i, j, 2^i + 2^j)`` for i < j with column j of M equal to column i (exactly)."""
    if lcp.exact_in_floats:
        cols = [tuple(c) for c in np.asarray(lcp.M).T.tolist()]
    else:
        em, _ = lcp.exact
        cols = [tuple(row[j] for row in em.entries) for j in range(lcp.k)]
    first: dict[tuple, int] = {}
    out = []
    for j, c in enumerate(cols):
        if c in first:
            out.append((first[c], j, (1 << first[c]) | (1 << j)))
        else:
            first[c] = j
    return out


class EqualColumns:
    """The principal-pivot tree's handling of equal columns i, j of M (a mixin of the
    enumerator: it uses the tree's ``merge``, ``duplicates``, scaled ``M``, ``q``,
    ``stats``, ``_tick``, ``_singular`` and ``_tolerance``).  z_i and z_j enter
    ``w = M z + q`` only as z_i + z_j, so the solutions with a pattern a holding both
    are those of ``a - {j}`` with ``w_j = 0`` (z_i split between i and j)."""

    def _decide_merged(self, batch, tol: np.ndarray) -> None:
        """The sets ``b + {j}`` of the nodes b holding i but not j (columns i, j of M
        equal): pattern ``b + {j}`` carries the solutions of b with ``w_j = 0`` (z_i
        split between i and j), so it is empty when b's basic solution is clearly
        infeasible elsewhere or has w_j clearly nonzero; else decided exactly."""
        i, j = self.merge
        sets = batch.sets
        rows = np.flatnonzero(((sets >> i) & 1 == 1) & ((sets >> j) & 1 == 0))
        if not len(rows):
            return
        self._tick(len(rows))
        Q = batch.Q[:, rows]
        wj = Q[j].copy()
        Q = np.delete(Q, j, axis=0)
        t = tol[rows]
        empty = (Q.min(axis=0, initial=np.inf) < -t) | (np.abs(wj) > t)
        self.stats["singular_by_duplicates"] += int(empty.sum())
        for b in rows[~empty]:
            self._singular(int(sets[b]) | (1 << j))

    def _merged_is_empty(self, b: list[int], j: int, cond_exact: float) -> bool:
        """Is the basic solution of the pattern b (floats, decided with the error
        estimate of the tree) clearly infeasible or clearly ``w_j != 0``?  False when
        floats cannot tell."""
        M, q = self.M, self.q
        Mbb = M[np.ix_(b, b)]
        cond = np.linalg.cond(Mbb) if b else 1.0
        if not (np.isfinite(cond) and cond < cond_exact):
            return False
        u = np.linalg.solve(Mbb, -q[b]) if b else np.zeros(0)
        w = M[:, b] @ u + q
        w[b] = 0.0
        mag = max(self.mag0, float(np.max(np.abs(u), initial=0.0)), float(np.max(np.abs(w))))
        tol = self._tolerance(np.array([mag]), np.array([max(1.0, cond)]))[0]
        return bool(np.any(u < -tol) or np.any(w < -tol) or abs(w[j]) > tol)

    def _children(self, mask: int, F: list[int]) -> list[int]:
        """The children of a node decided on its own (singular), without the set with
        both equal columns, which is decided from this one (:meth:`_decide_merged`)."""
        if self.merge is not None and (mask >> self.merge[0]) & 1:
            i, j = self.merge
            if not (mask >> j) & 1:
                self._tick(1)
                self._singular(mask | (1 << j))
            F = [p for p in F if p != j]
        return [mask | (1 << p) for p in F]

    def _duplicate_pair(self, mask: int):
        for i, j, bits in self.duplicates:
            if mask & bits == bits:
                return i, j
        return None
