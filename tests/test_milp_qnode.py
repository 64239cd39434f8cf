"""The quadratic node test's Farkas vector from the NNLS (ncopt/solvers/_milp_qnode.py).

When the least-distance problem of a node is infeasible, the NNLS solution lam
(``E lam = e``) is read as a Farkas vector y of the node LP (the module's derivation:
``q^T y = -h^T lam = -1 < 0`` and ``(M^T y)_S = -nu <= 0``, ``y >= 0`` on the free w
rows).  These tests check that derivation on many nodes, that every node it proves
empty holds no exact solution, and that the check refuses such vectors at nodes that
do hold one.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from conftest import exact_solution_set, solution_set

import ncopt
from ncopt.solvers._milp_data import prepare
from ncopt.solvers._milp_lp import NodeLP
from ncopt.solvers._milp_quad import find_quadratic, verify_quadratic
from ncopt.studies.bench import multibody_problem

# contact-like problems with a proven (Q) and several solutions (test_milp.QUAD_CASES)
CASES = [(6, 1.0, 7), (8, 1.5, 7), (10, 1.5, 6), (10, 1.5, 10)]


def _setup(case):
    k, mu_max, seed = case
    lcp = multibody_problem(k=k, mu_max=mu_max, seed=seed).lcp()
    data = prepare(lcp, equilibrate=True)
    G, R, lam = find_quadratic(data.M)
    quad = verify_quadratic(data, G, R)
    assert quad is not None
    # every exact solution with its exact w (the LCP's exact data, not the float view)
    em, eq = lcp.exact
    Mx, qx = [list(row) for row in em.entries], list(eq)
    sols = []
    for z in exact_solution_set(lcp)[0]:
        w = [sum((_fr(Mx[i][j]) * z[j] for j in range(k)), _fr(qx[i])) for i in range(k)]
        sols.append((z, w))
    assert len(sols) >= 2
    lp = NodeLP(data, 1e-9)
    lp.set_solution_bound(quad.ball_radius())  # as the search does once (Q) is proven
    return k, data, quad, lp, sols


def _fr(v) -> Fraction:
    return Fraction(int(v.p), int(v.q))  # a flint fmpq


def _holds_a_solution(b, sols) -> bool:
    """Does node b (z_j = 0 where b_j = 0, w_i = 0 where b_i = 1) hold an exact solution?"""
    return any(all((b[j] != 0 or z[j] == 0) and (b[j] != 1 or w[j] == 0)
                   for j in range(len(b))) for z, w in sols)


def _empty_claims(k, data, quad, n, seed):
    """Random nodes where the node test claims an empty polytope, with its vector."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        b = rng.choice([-1, 0, 1], size=k, p=[0.4, 0.3, 0.3]).astype(np.int8)
        got = quad.node_minimum(data.M, data.q, b, multipliers=True)
        if got is not None and got[1] is None and got[2] is not None:
            out.append((b, got[2]))
    return out


@pytest.mark.parametrize("case", CASES)
def test_nnls_farkas_vectors_prove_only_empty_nodes(case):
    k, data, quad, lp, sols = _setup(case)
    claims = _empty_claims(k, data, quad, 300, seed=case[2])
    assert len(claims) >= 10
    proven = 0
    for b, y in claims:
        # the derivation, in floats: q^T y < 0, -(M^T y)_j >= 0 on the free z columns,
        # y_i >= 0 on the free w rows (to rounding)
        scale = float(np.abs(y).max()) * (1.0 + float(np.abs(data.M).max()))
        assert float(data.q @ y) < 0.0
        assert np.all(-(data.M.T @ y)[b != 0] >= -1e-9 * scale)
        assert np.all(y[b != 1] >= -1e-9 * scale)
        yy = np.zeros(lp.k + lp.m)
        yy[:k] = y
        if lp.prove_empty(b, yy):
            proven += 1
            # the claim the search rests on: no exact solution in that node
            assert not _holds_a_solution(b, sols), (b, y)
    assert proven >= 0.9 * len(claims)


@pytest.mark.parametrize("case", CASES[1:3])
def test_farkas_vectors_are_refused_at_nodes_holding_a_solution(case):
    # Each vector that proved some node empty, offered at nodes that hold an exact
    # solution (random fixings consistent with its pattern): the check must refuse it,
    # and its negation -- a check that ignored signs or the free columns would not.
    k, data, quad, lp, sols = _setup(case)
    claims = _empty_claims(k, data, quad, 200, seed=1)
    rng = np.random.default_rng(2)
    offered = 0
    for z, w in sols:
        for _ in range(6):
            b = np.full(k, -1, dtype=np.int8)
            pick = rng.random(k) < 0.5
            b[pick & np.array([v > 0 for v in z])] = 1  # z_j > 0: w_j = 0
            b[pick & np.array([v > 0 for v in w])] = 0  # w_j > 0: z_j = 0
            assert _holds_a_solution(b, sols)
            for _, y in claims:
                for s in (1.0, -1.0):
                    yy = np.zeros(lp.k + lp.m)
                    yy[:k] = s * y
                    assert not lp.prove_empty(b, yy)
                    offered += 1
    assert offered >= 100


@pytest.mark.slow
def test_search_prunes_by_nnls_farkas_and_keeps_every_solution():
    # the whole search with the quadratic from the root: the NNLS route prunes, and the
    # list is brute force's, complete
    used = 0
    for case in CASES:
        k, mu_max, seed = case
        lcp = multibody_problem(k=k, mu_max=mu_max, seed=seed).lcp()
        sols = ncopt.solve(lcp, method="milp", cuts="on")
        ref, continuum = exact_solution_set(lcp)
        assert sols.complete and not continuum
        assert solution_set(sols) == ref
        used += sols.info["pruned_by_nnls_farkas"]
    assert used > 0


def test_a_hopeless_ascent_gives_up_early(monkeypatch):
    """Two ascents that can never end positive stop well before max_iter and are refused.

    (1) M = P (I + S0) P with P = I - e e^T / k, S0 skew: z = e has z >= 0, M z = 0 and
    z^T M z = 0, so for every admissible (G, R) (off-diagonal G <= 0, R >= 0), with
    w = M z = 0, z^T A z = z^T G w - z^T R z = -z^T R z <= 0: lambda_min(A) > 0 is
    impossible (a float eigenvalue may still round to +1e-17; the proof refuses it).
    (2) the k = 40 benchmark problem of seed 0, whose ascent stalls near -4e-5: without
    the rule for a stalled negative ascent it would spend every one of the 3000 steps.
    """
    from ncopt.solvers import _milp_quad

    calls = []
    real = np.linalg.eigh
    monkeypatch.setattr(_milp_quad.np.linalg, "eigh", lambda a: calls.append(1) or real(a))
    k = 12
    rng = np.random.default_rng(3)
    S0 = rng.standard_normal((k, k))
    P = np.eye(k) - np.ones((k, k)) / k
    M = P @ (np.eye(k) + (S0 - S0.T)) @ P
    G, R, lam = find_quadratic(M, max_iter=3000)
    assert lam < 1e-12 and 0 < len(calls) < 1500
    data = prepare(ncopt.LCP(M, np.ones(k)), equilibrate=False)
    assert verify_quadratic(data, G, R) is None
    calls.clear()
    data = prepare(multibody_problem(k=40, cond=1e2, mu_max=1.0, seed=0).lcp(), True)
    G, R, lam = find_quadratic(data.M, max_iter=3000)
    assert lam < 0.0 and len(calls) < 2000
    assert verify_quadratic(data, G, R) is None


@pytest.mark.parametrize("start, used", [(5, True), (10 ** 6, False)])
def test_auto_starts_the_quadratic_at_the_node_count(monkeypatch, start, used):
    """cuts="auto" starts the quadratic at AUTO_CUT_NODES nodes (recorded in
    info["quadratic_started_at"]) and not before; a search shorter than that never pays
    for it.  Either way the list is brute force's."""
    import ncopt.solvers.milp_ as milp_module

    monkeypatch.setattr(milp_module, "AUTO_CUT_NODES", start)
    lcp = multibody_problem(k=10, mu_max=1.5, seed=6).lcp()
    sols = ncopt.solve(lcp, method="milp")
    assert sols.info["nodes"] > 5
    if used:
        assert sols.info["quadratic_started_at"] == start
        assert sols.info["quadratic"] == "proven" and sols.info["quadratic_tests"] > 0
    else:
        assert sols.info["quadratic"] == "not used" and "quadratic_started_at" not in sols.info
    ref, _ = exact_solution_set(lcp)
    assert sols.complete and solution_set(sols) == ref
