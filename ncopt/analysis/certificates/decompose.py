"""The block-triangular form: reducible matrices are P iff their diagonal blocks are.

If the pairs split into blocks ``b_1, ..., b_m`` with ``M[b_j, b_i] = 0`` for every
``j > i`` (M block upper triangular after a symmetric permutation), then for any index
set a the principal submatrix ``M[a, a]`` is block triangular too, with the diagonal
blocks ``M[a & b_i, a & b_i]``, so

    det M[a, a] = prod_i det M[a & b_i, a & b_i],

and M is a P-matrix iff every ``M[b_i, b_i]`` is.  A failing index set of a block is a
failing index set of M.  The finest such split is given by the strongly connected
components of the digraph with an arc ``i -> j`` whenever ``m_ij != 0`` (decided
exactly), listed in a topological order of the condensation (arcs only run from
earlier to later blocks).  Independent bodies, a chain of bodies that push only one
way, and many contact-like matrices with one-way coupling are reducible; the cost of
certifying them drops from ``2^k`` to ``sum_i 2^|b_i|``.

References
----------
R. A. Horn and C. R. Johnson, *Matrix Analysis* (2nd ed., 2013), section 6.2
(reducible matrices and the Frobenius normal form).
"""

from __future__ import annotations

import heapq

import numpy as np

__all__ = ["block_triangular", "is_block_triangular"]


def block_triangular(rows) -> list[tuple[int, ...]]:
    """The irreducible diagonal blocks of the block upper-triangular form of ``rows``.

    Parameters
    ----------
    rows : sequence of sequences of rationals
        The exact matrix (zero is decided exactly: a float rounding that underflows to
        zero is not a zero entry).

    Returns
    -------
    list of tuple of int
        The strongly connected components of the nonzero pattern, each ascending, in
        an order with ``M[b_j, b_i] = 0`` for ``j > i`` (ties broken by the smallest
        index, so the order is deterministic).

    Examples
    --------
    >>> block_triangular([[1, 4, 5], [7, 2, 0], [0, 0, 3]])  # 0 <-> 1 coupled, 0 -> 2
    [(0, 1), (2,)]
    >>> block_triangular([[1, 0, 5], [7, 2, 0], [0, 0, 3]])  # 1 -> 0 -> 2 only
    [(1,), (0,), (2,)]
    """
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    k = len(rows)
    pattern = np.array([[v != 0 for v in row] for row in rows], dtype=bool).reshape(k, k)
    np.fill_diagonal(pattern, False)
    n, label = connected_components(csr_matrix(pattern), directed=True, connection="strong")
    members: list[list[int]] = [[] for _ in range(n)]
    for i, c in enumerate(label):
        members[c].append(i)
    src, dst = np.nonzero(pattern)
    arcs = {(int(a), int(b)) for a, b in zip(label[src], label[dst], strict=True) if a != b}
    succ: list[list[int]] = [[] for _ in range(n)]
    indeg = [0] * n
    for a, b in arcs:
        succ[a].append(b)
        indeg[b] += 1
    # Kahn's algorithm on the condensation (a DAG), smallest first index first.
    ready = [(members[c][0], c) for c in range(n) if indeg[c] == 0]
    heapq.heapify(ready)
    order = []
    while ready:
        _, c = heapq.heappop(ready)
        order.append(tuple(members[c]))
        for b in succ[c]:
            indeg[b] -= 1
            if indeg[b] == 0:
                heapq.heappush(ready, (members[b][0], b))
    return order


def is_block_triangular(rows, blocks) -> bool:
    """``blocks`` partition the pairs and ``rows[b_j][b_i]`` is exactly zero for j > i.

    This is all the determinant factorisation needs (the blocks need not be
    irreducible); it is what :meth:`ncopt.Certificate.verify` re-checks.
    """
    k = len(rows)
    seen = [i for b in blocks for i in b]
    if sorted(seen) != list(range(k)) or any(len(b) == 0 for b in blocks):
        return False
    if not all(isinstance(i, int) for i in seen):
        return False
    for j, later in enumerate(blocks):
        earlier = [i for b in blocks[:j] for i in b]
        if any(rows[r][c] != 0 for r in later for c in earlier):
            return False
    return True
