"""How large is the MILP's branch-and-bound tree?  Knuth's estimate from random dives.

The tree of ``engine="bnb"`` with ``cuts="off"`` (:mod:`.milp_`) is fixed by its node
rule: a node's LP (:class:`._milp_lp.NodeLP`) is infeasible (a leaf), or every pair is
fixed (a leaf), or the node branches on :func:`branching_pair` of its LP point into two
children.  A *dive* starts at the root and descends into one child chosen with
probability 1/2 until it reaches a leaf at depth d; it returns
``X = 1 + 2 + 4 + ... + 2^d`` -- each level's node counted ``2^level`` times, the
inverse of the probability of reaching it.

Unbiasedness (Knuth 1975, Theorem 1), by induction on the subtree of a node v: with
``N(v)`` its number of nodes and ``X(v)`` the dive's value from v, ``X(v) = 1 + 2 X(c)``
for the child c chosen, so ``E X(v) = 1 + 2 (E X(c0) + E X(c1)) / 2 = 1 + N(c0) + N(c1)
= N(v)``, and at a leaf ``X = 1 = N``.  The mean of independent dives estimates the
size of the whole tree with standard error ``std / sqrt(dives)``; the distribution is
heavy-tailed (rare deep dives weigh ``2^d``), so the median is far below the mean and a
few hundred dives give the order of magnitude (measured at k = 40: 1.02e4 +- 0.28e4
estimated against 9,615 nodes explored, 1.2e4 +- 0.38e4 against 11,203).
At k = 100 (``bench_milp.py --large 100 --estimate 300``, seeds 0-2) it gives 8e6 to
2e7 nodes (1.97e5 to 2.62e5 median dive, depths 9-31): some 1e4 s of LP solves, where a
120 s search explores 2e4 to 4e4 nodes -- why those problems are closed by the
uniqueness proof (:mod:`._milp_unique`) or not at all.

Every LP is solved from its parent's final basis (the root's for a dive's first step),
so a node's LP point -- and with it the tree -- does not depend on the dives before.
The estimate is a measurement of the search's work, never part of a proof: it ignores
what the search adds on top of this rule (the quadratic of :mod:`._milp_quad`, the
isolated degenerate solutions, the uniqueness proof).

References
----------
D. E. Knuth, "Estimating the efficiency of backtrack programs", Math. Comp. 29 (1975)
121-136; P. Kilby, J. Slaney, S. Thiebaux, T. Walsh, "Estimating search tree size",
AAAI 2006.
"""

from __future__ import annotations

import math

import numpy as np

from .._common.deadline import Deadline, TimeLimitReached
from ._milp_data import prepare
from ._milp_lp import NodeLP

__all__ = ["branching_pair", "estimate_tree"]


def branching_pair(idx: np.ndarray, z: np.ndarray, w: np.ndarray,
                   gdiag: np.ndarray | None = None) -> int:
    """The pair the branch and bound branches on, among the free pairs ``idx``.

    The largest complementarity violation ``z_j w_j`` of the LP point, weighted by
    ``G_jj`` (``gdiag``, the term ``G_jj z_j w_j`` of the quadratic (Q) that both
    children remove; measured: 25% fewer nodes at k = 60 than the product alone) when
    that weighting leaves a positive score; the largest ``z_j + w_j`` when no pair is
    violated.
    """
    zi, wi = np.maximum(z[idx], 0.0), np.maximum(w[idx], 0.0)
    score = zi * wi
    if gdiag is not None:
        weighted = score * np.maximum(gdiag[idx], 0.0)
        if weighted.max() > 0:
            score = weighted
    if score.max() > 0:
        return int(idx[np.argmax(score)])
    return int(idx[np.argmax(zi + wi)])


def estimate_tree(lcp, dives: int = 200, *, seed: int = 0, feasibility_tol: float = 1e-9,
                  time_limit: float | None = None) -> dict:
    """Knuth's estimate of the node count of the ``cuts="off"`` search tree (see the
    module).

    Parameters
    ----------
    lcp : LCP
    dives : int
        Random root-to-leaf dives (fewer when ``time_limit`` strikes first).
    seed : int
        Seed of the coin flips.
    feasibility_tol : float
        The node LP's tolerance (as ``milp_``'s option).
    time_limit : float, optional
        Seconds; the dives finished by then are used.

    Returns
    -------
    dict
        ``mean`` (the estimate), ``stderr``, ``median``, ``dives`` (done), ``depth_min``,
        ``depth_mean``, ``depth_max`` and ``lp_solves``.
    """
    deadline = Deadline(time_limit)
    data = prepare(lcp, True)
    k = data.k
    lp = NodeLP(data, feasibility_tol, deadline)
    rng = np.random.default_rng(seed)
    root = np.full(k, -1, dtype=np.int8)
    values, depths, solves = [], [], [0]
    try:
        root_got = lp.solve(root)
        root_basis = lp.basis() if root_got[0] == "optimal" else None
        solves[0] += 1
        while len(values) < dives and not deadline.expired():
            total, depth = _dive(lp, rng, root, root_got, root_basis, solves)
            values.append(total)
            depths.append(depth)
    except TimeLimitReached:
        pass  # the dive under way is dropped: the finished ones are the estimate
    v = np.asarray(values, dtype=float)
    n = v.size
    return {"mean": float(v.mean()) if n else math.nan,
            "stderr": float(v.std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan,
            "median": float(np.median(v)) if n else math.nan, "dives": n,
            "depth_min": min(depths, default=0), "depth_max": max(depths, default=0),
            "depth_mean": float(np.mean(depths)) if n else math.nan, "lp_solves": solves[0]}


def _dive(lp: NodeLP, rng, root, root_got, root_basis, solves: list) -> tuple[float, int]:
    """One dive from the root: ``(1 + 2 + ... + 2^d, d)`` (see the module)."""
    k = lp.k
    b, (status, x), basis = root.copy(), root_got, root_basis
    depth, total = 0, 1.0
    while True:
        free = np.flatnonzero(b < 0)
        if (status == "infeasible" and x is not None) or not free.size:
            return total, depth
        if status == "optimal":
            j = branching_pair(free, x[:k], x[k:2 * k])
        else:  # an unproven verdict: the search branches on the first free pair
            j = int(free[0])
        b = b.copy()
        b[j] = int(rng.integers(0, 2))
        depth += 1
        total += math.ldexp(1.0, depth)
        if basis is not None:
            lp.warm_start(basis)
        status, x = lp.solve(b)
        solves[0] += 1
        basis = lp.basis() if status == "optimal" else None
