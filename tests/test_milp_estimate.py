"""Knuth's estimate of the MILP search tree (ncopt/solvers/_milp_estimate.py).

The estimate is a measurement (bench_milp.py --estimate), never part of a proof; these
tests check that it estimates the tree the search explores: a closed-form tree, and
random trees counted node by node.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import ncopt
from ncopt.solvers._milp_data import prepare
from ncopt.solvers._milp_estimate import branching_pair, estimate_tree
from ncopt.solvers._milp_lp import NodeLP
from ncopt.studies.bench import multibody_problem


def test_closed_form_tree_of_the_identity():
    """``M = I``, ``q = -1`` (k = 3): the tree has 2k + 1 = 7 nodes, and each dive's
    value has a known law.

    Derivation: at any node the LP ``min sum z + sum w`` over ``z >= 0``, ``w = z - 1 >= 0``
    (with the fixings) has the point z = 1, w = 0: no pair is violated, so the node
    branches on the free pair with the largest ``z_j + w_j = 1``, the first one.  Its
    child ``z_j = 0`` has ``w_j = -1 < 0``: empty (the Farkas vector ``e_j``), a leaf; its
    child ``w_j = 0`` is the point again, one pair fewer.  So the tree is a spine of
    depth k with one empty leaf at each level and the full pattern at the bottom:
    1 + 2k nodes.  A dive stops at level d < k with probability 2^-d and reaches level
    k with probability 2^-(k-1); its value is ``2^(d+1) - 1``: 3, 7, 15 with probabilities
    1/2, 1/4, 1/4 for k = 3, mean ``1.5 + 1.75 + 3.75 = 7``.
    """
    k = 3
    lcp = ncopt.LCP(np.eye(k), -np.ones(k))
    res = ncopt.solve(lcp, method="milp", cuts="off")
    assert res.complete and res.count == 1
    assert res.info["nodes"] == 2 * k + 1
    e = estimate_tree(lcp, 4000, seed=3)
    assert e["dives"] == 4000 and e["depth_min"] == 1 and e["depth_max"] == k
    # the mean of 4000 dives of variance 22 (E X^2 = 4.5 + 12.25 + 56.25 = 73): se 0.074
    assert abs(e["mean"] - 7.0) < 5 * 0.074
    assert e["median"] in (3.0, 7.0)


def _count_tree(data, tol=1e-9) -> int:
    """The tree of the search's node rule counted node by node (depth first, each LP
    solved from its parent's basis, as the estimate and the search do)."""
    k = data.k
    lp = NodeLP(data, tol)

    def count(b, basis) -> int:
        if basis is not None:
            lp.warm_start(basis)
        status, x = lp.solve(b)
        free = np.flatnonzero(b < 0)
        if (status == "infeasible" and x is not None) or not free.size:
            return 1
        mine = lp.basis() if status == "optimal" else None
        j = branching_pair(free, x[:k], x[k:2 * k]) if status == "optimal" else int(free[0])
        total = 1
        for v in (0, 1):
            c = b.copy()
            c[j] = v
            total += count(c, mine)
        return total

    return count(np.full(k, -1, dtype=np.int8), None)


@pytest.mark.parametrize("seed", [1, 4, 7])
def test_estimate_matches_the_tree_counted_node_by_node(seed):
    """On contact-like problems (k = 9) the estimate's mean is within five standard
    errors of the tree's node count, and that count is the search's (cuts="off")."""
    lcp = multibody_problem(k=9, mu_max=1.5, seed=seed).lcp()
    n = _count_tree(prepare(lcp, True))
    assert n > 3
    e = estimate_tree(lcp, 2000, seed=seed)
    assert abs(e["mean"] - n) <= 5 * e["stderr"] + 1e-9
    assert e["depth_max"] <= 9 and e["lp_solves"] > e["dives"]
    res = ncopt.solve(lcp, method="milp", cuts="off")
    assert res.complete
    assert res.info["nodes"] == n


def test_an_empty_root_is_one_node_and_the_time_limit_is_kept():
    """``w = -z - 1`` has no point with ``w >= 0``: the root is a leaf and every dive is 1."""
    e = estimate_tree(ncopt.LCP([[-1.0]], [-1.0]), 50)
    assert e["mean"] == 1.0 and e["stderr"] == 0.0 and e["depth_max"] == 0
    lcp = multibody_problem(k=30, mu_max=1.0, seed=0).lcp()
    e = estimate_tree(lcp, 10 ** 6, time_limit=0.5)
    assert 0 < e["dives"] < 10 ** 6 and math.isfinite(e["mean"])
