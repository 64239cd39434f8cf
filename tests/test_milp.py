"""method="milp": the homogenised mixed-integer program, cross-checked against enumeration."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys
from fractions import Fraction

import flint
import numpy as np
import pytest
from conftest import (
    SICONOS,
    assert_solution,
    exact_solution_set,
    ill_conditioned_lcp,
    random_float_lcp,
    random_integer_lcp,
    solution_set,
)
from test_siconos import COUNTS

import ncopt
from ncopt.solvers._exactcheck import analyse_pattern
from ncopt.solvers._milp_lp import NodeLP
from ncopt.solvers.milp_ import BY_UNIQUENESS
from ncopt.studies.bench import multibody_problem


def _agrees_with_brute_force(lcp, **options):
    sols = ncopt.solve(lcp, method="milp", **options)
    ref, continuum = exact_solution_set(lcp)
    # engine="highs" rests on HiGHS's tolerances: the same list, never called complete
    assert sols.complete is (options.get("engine", "bnb") == "bnb"), sols.info
    if continuum:
        assert sols.count == math.inf and sols.degenerate
        assert sols.status is ncopt.Status.CONTINUUM
    else:
        assert sols.count == len(ref), (sols.count, len(ref), sols.info)
        assert solution_set(sols) == ref
    for s in sols.solutions:
        assert_solution(lcp, s.z)
    return sols


def test_fold_k1_two_solutions_and_none():
    sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]), method="milp")
    assert (sols.count, sols.complete) == (2, True)
    assert sorted(s.exact for s in sols) == [(Fraction(0),), (Fraction(1),)]
    none = ncopt.solve(ncopt.LCP([[-1.0]], [-1.0]), method="milp")
    assert none.count == 0 and none.complete and none.status is ncopt.Status.NO_SOLUTION


# The seeded brute-force families (integer, float, ill-conditioned; both engines) are
# tests/test_contract.py's, run for every method: not repeated here.


@pytest.mark.parametrize("seed", range(6))
def test_badly_scaled_lcps_match_enumeration(seed):
    # Row and column scales from 1e-8 to 1e8: equilibration makes them harmless.
    rng = np.random.default_rng(3000 + seed)
    k = 7
    D1 = np.diag(10.0 ** rng.uniform(-8, 8, k))
    D2 = np.diag(10.0 ** rng.uniform(-8, 8, k))
    M = D1 @ (rng.standard_normal((k, k)) + 0.5 * np.eye(k)) @ D2
    lcp = ncopt.LCP(M, D1 @ rng.standard_normal(k))
    ref = ncopt.solve(lcp)
    for eq in (True, False):
        sols = ncopt.solve(lcp, method="milp", equilibrate=eq)
        assert sols.complete and solution_set(sols) == solution_set(ref)


@pytest.mark.parametrize("name", sorted(COUNTS))
def test_siconos_counts(name):
    k, count, _ = COUNTS[name]
    lcp = ncopt.LCP.from_siconos(SICONOS / name)
    sols = ncopt.solve(lcp, method="milp")
    assert sols.complete and (lcp.k, sols.count) == (k, count)
    if count != math.inf:
        assert solution_set(sols) == solution_set(ncopt.solve(lcp))


@pytest.mark.parametrize("name", sorted(set(COUNTS) - {"lcp_enum_fails.dat"}))
def test_siconos_counts_highs_engine(name):
    # lcp_enum_fails has hundreds of ray patterns: one MIP solve each (about a minute).
    k, count, _ = COUNTS[name]
    sols = ncopt.solve(ncopt.LCP.from_siconos(SICONOS / name), method="milp", engine="highs")
    assert not sols.complete and sols.count == count and sols.info["certified"] is False
    assert "not proven" in sols.info["completeness"]


def test_siconos_mmc_k26_one_solution():
    # 2^26 bases for enumeration (about 20 s); the branch and bound needs ~75 nodes.
    lcp = ncopt.LCP.from_siconos(SICONOS / "lcp_mmc.dat")
    sols = ncopt.solve(lcp, method="milp")
    assert (lcp.k, sols.count, sols.complete) == (26, 1, True)
    assert_solution(lcp, sols[0].z)
    assert sols.info["nodes"] < 1000


@pytest.mark.slow
def test_siconos_tobenna_k40_continuum_proven_complete():
    # k = 40, a polymatrix-game LCP: 2^40 bases are out of reach of enumeration.  The
    # search proves the list complete: 15 strictly complementary (isolated) equilibria
    # and a continuum of solutions through a degenerate one.
    lcp = ncopt.LCP.from_siconos(SICONOS / "lcp_tobenna.dat")
    sols = ncopt.solve(lcp, method="milp")
    assert lcp.k == 40 and sols.complete and sols.status is ncopt.Status.CONTINUUM
    assert sols.count == math.inf and sols.degenerate
    assert sum(not s.degenerate for s in sols) == 15
    em, eq = lcp.exact
    for s in sols:
        z = [flint.fmpq(v.numerator, v.denominator) for v in s.exact]
        w = [eq[i] + sum((em.entries[i][j] * z[j] for j in range(40)), flint.fmpq(0))
             for i in range(40)]
        assert all(v >= 0 for v in z) and all(v >= 0 for v in w)
        assert all(z[i] * w[i] == 0 for i in range(40))
    # The continuum, checked independently: a degenerate solution with one pair
    # z_d = w_d = 0 and a direction d (d_d = 1, (M d)_P = 0) along which z + eps d solves.
    seg = 0
    for s in sols:
        z = [flint.fmpq(v.numerator, v.denominator) for v in s.exact]
        w = [eq[i] + sum((em.entries[i][j] * z[j] for j in range(40)), flint.fmpq(0))
             for i in range(40)]
        P = [i for i in range(40) if z[i] > 0]
        D = [i for i in range(40) if z[i] == 0 and w[i] == 0]
        if len(D) != 1 or em.sub(P, P).det() == 0:
            continue
        dP = em.sub(P, P).solve(em.sub(P, D))
        d = [flint.fmpq(0)] * 40
        d[D[0]] = flint.fmpq(1)
        for t, i in enumerate(P):
            d[i] = -dP[t, 0]
        for eps in (flint.fmpq(1, 10 ** 6), flint.fmpq(1, 10 ** 3)):
            z2 = [z[i] + eps * d[i] for i in range(40)]
            w2 = [eq[i] + sum((em.entries[i][j] * z2[j] for j in range(40)), flint.fmpq(0))
                  for i in range(40)]
            assert all(v >= 0 for v in z2) and all(v >= 0 for v in w2)
            assert all(z2[i] * w2[i] == 0 for i in range(40))
        seg += 1
    assert seg >= 1


def test_contact_lcp_k40_beyond_enumeration():
    # A contact-like LCP with k = 40 (benchmarks/bench_milp.py): proven complete in
    # seconds, while enumeration's 2^40 bases do not fit a time limit.
    lcp = multibody_problem(k=40, cond=1e2, mu_max=1.0, seed=0).lcp()
    sols = ncopt.solve(lcp, method="milp", time_limit=120)
    assert sols.complete and sols.count == 1 and sols.info["uncertified_infeasible"] == 0
    assert_solution(lcp, sols[0].z)
    enum = ncopt.solve(lcp, method="enumerate", time_limit=1.0)  # auto would run the MILP
    assert not enum.complete


def test_contact_problem_from_a_scene_matches_enumeration():
    scene = ncopt.load_scene("problems/painleve_klein.py", contacts=("unilateral", "unilateral"))
    for mu1, mu2 in [(0.3, 0.2), (2.0, 1.5), (5.0, 0.1)]:
        prob = scene.problem(mu1=mu1, mu2=mu2)
        a, b = ncopt.solve(prob), ncopt.solve(prob, method="milp")
        assert b.complete and a.count == b.count
        ra = np.array(sorted(tuple(s.reactions) for s in a))
        rb = np.array(sorted(tuple(s.reactions) for s in b))
        np.testing.assert_allclose(ra, rb, rtol=1e-12, atol=1e-12)


def test_degenerate_solution_is_counted_once():
    # q on a cone boundary: z = 0, w = (0, 1); patterns {} and {0} carry the same point.
    sols = ncopt.solve(ncopt.LCP([[1.0, 0.0], [0.0, 1.0]], [0.0, 1.0]), method="milp")
    assert sols.count == 1 and sols.degenerate and sols[0].degenerate and sols.complete


def test_isolated_degenerate_solution_settles_its_patterns():
    # q = 0, M = I: z = 0 is the only solution, and every one of the 2^8 patterns passes
    # through it; proving it isolated (LCP(I, 0) has only the trivial solution) prunes
    # them all at once -- the solution-level no-good cut.
    k = 8
    sols = ncopt.solve(ncopt.LCP(np.eye(k), np.zeros(k)), method="milp")
    assert sols.count == 1 and sols.complete and sols.degenerate
    assert sols.info["pruned_isolated"] > 0 and sols.info["nodes"] < 2 ** k


def test_degenerate_point_on_a_continuum_is_not_taken_for_isolated():
    # w = (z2, z1) + (0, 0)... M = [[0, 1], [0, 0]], q = 0: z = (s, 0) solves for every
    # s >= 0 (w = (0, 0)); the point z = 0 is degenerate and *not* isolated.
    sols = ncopt.solve(ncopt.LCP([[0.0, 1.0], [0.0, 0.0]], [0.0, 0.0]), method="milp")
    assert sols.status is ncopt.Status.CONTINUUM and sols.complete


def test_a_pattern_reached_only_at_t0_is_a_ray_not_a_solution():
    # w = 0 z - 1: no solution; the homogeneous w = 0 z has the ray z = 1 (pattern {0},
    # reached only at t = 0).  The MIP engine meets it and reports it as a ray.
    lcp = ncopt.LCP([[0.0]], [-1.0])
    mip = ncopt.solve(lcp, method="milp", engine="highs")
    assert mip.count == 0 and not mip.complete and mip.status is ncopt.Status.NO_SOLUTION
    assert mip.info["rays"] == 1 and mip.info["ray_patterns"] == ((0,),)
    bnb = ncopt.solve(lcp, method="milp")
    assert bnb.count == 0 and bnb.complete and bnb.status is ncopt.Status.NO_SOLUTION


def test_unbounded_pattern_is_a_continuum():
    # w1 = z1 - z2 ... M = [[1, -1], [-1, 1]], q = (0, 0): z = (s, s) for all s >= 0, a
    # pattern reached at t > 0 and at t = 0.
    for engine in ("bnb", "highs"):
        sols = ncopt.solve(ncopt.LCP([[1.0, -1.0], [-1.0, 1.0]], [0.0, 0.0]), method="milp",
                           engine=engine)
        assert sols.status is ncopt.Status.CONTINUUM and sols.count == math.inf


def test_uncertified_lp_verdicts_are_not_trusted(monkeypatch):
    # If no infeasibility certificate checks, the search branches down to leaves and
    # decides them exactly: slower, never wrong.
    monkeypatch.setattr(NodeLP, "_certify", lambda self: None)
    rng = np.random.default_rng(11)
    for _ in range(5):
        k = 5
        lcp = ncopt.LCP(rng.standard_normal((k, k)), rng.standard_normal(k))
        sols = _agrees_with_brute_force(lcp)
        assert sols.info["pruned_certified"] == 0


def test_farkas_certificates_prune_and_hold_exactly():
    # Every pruning of a contact-like problem is a proof for the exact data; here the
    # verified inclusion proves them all (no rational fallback needed).
    lcp = multibody_problem(k=16, mu_max=1.5, seed=3).lcp()
    sols = ncopt.solve(lcp, method="milp")
    assert sols.complete and sols.info["pruned_certified"] > 0
    assert sum(sols.info["proofs"].values()) == sols.info["pruned_certified"]
    assert sols.info["proofs"]["interval"] == sols.info["pruned_certified"]
    assert sols.count == ncopt.solve(lcp).count


def test_limits_report_an_incomplete_list():
    lcp = multibody_problem(k=30, seed=1).lcp()
    for opts in ({"time_limit": 0.0}, {"max_nodes": 5}):
        sols = ncopt.solve(lcp, method="milp", **opts)
        assert not sols.complete and sols.status is ncopt.Status.LIMIT_REACHED
        assert "stopped" in sols.info and "missed solution has t <=" in sols.info["completeness"]


def test_options_are_checked():
    lcp = ncopt.LCP([[1.0]], [1.0])
    with pytest.raises(ncopt.OptionError, match="engine must be one of"):
        ncopt.solve(lcp, method="milp", engine="cplex")
    with pytest.raises(ncopt.OptionError, match="feasibility_tol"):
        ncopt.solve(lcp, method="milp", feasibility_tol=1.0)
    with pytest.raises(ncopt.OptionError, match="max_nodes"):
        ncopt.solve(lcp, method="milp", max_nodes=0)
    with pytest.raises(ncopt.OptionError, match="unknown option"):
        ncopt.solve(lcp, method="milp", tolerance=1e-3)


@pytest.mark.slow
def test_highs_banner_does_not_reach_stdout():
    # HiGHS prints a banner to the C-level stdout on its first instance; it must not
    # end up in `ncopt solve --json`.
    code = ("from ncopt._common.highs import new_highs; new_highs(); new_highs(); "
            "print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout == "ok\n"
    proc = subprocess.run([sys.executable, "-m", "ncopt.cli", "solve",
                           str(SICONOS / "lcp_CPS_3.dat"), "--method", "milp", "--json"],
                          capture_output=True, text=True)
    data = json.loads(proc.stdout)
    assert data["count"] == 3 and data["complete"] is True


def test_no_certificate_is_accepted_for_a_feasible_node():
    # A feasible node has no Farkas vector, so every check must refuse every candidate
    # y -- random ones, and HiGHS's own rays from infeasible nodes nearby (the
    # perturbations a wrong error bound would let through).
    from ncopt.solvers._milp_data import prepare

    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(4):
        k = 3
        lcp = ncopt.LCP(rng.standard_normal((k, k)), rng.standard_normal(k))
        lp = NodeLP(prepare(lcp), 1e-9)
        rays = []
        for b in itertools.product((-1, 0, 1), repeat=k):
            b = np.array(b, dtype=np.int8)
            status, _ = lp.solve(b)
            if status == "infeasible":
                rays.append(np.asarray(lp.h.getDualRay()[2], dtype=float))
        for b in itertools.product((-1, 0, 1), repeat=k):
            b = np.array(b, dtype=np.int8)
            if lp.solve(b)[0] != "optimal":
                continue
            basic = lp._basic()
            for y in rays + list(rng.standard_normal((6, k))):
                for cand in (y, y * (1 + 1e-12), -y):
                    assert not (basic is not None and lp._interval(cand, basic))
                    assert not lp._log2_radius(cand) > lp.log2_bound
                    assert not (basic is not None and lp._exact_basis(cand, basic))
                    assert not lp._rational(cand)
                    checked += 1
    assert checked > 100


def test_farkas_vectors_found_are_exact_certificates():
    # Every infeasible node's proof, re-checked independently: the exact y of the basis
    # has q^T y < 0 and E_j^T y >= 0 on the free columns, in plain Fractions.
    from ncopt.solvers._milp_data import prepare

    rng = np.random.default_rng(8)
    lcp = ncopt.LCP(rng.standard_normal((5, 5)), rng.standard_normal(5))
    data = prepare(lcp)
    lp = NodeLP(data, 1e-9)
    proven = 0
    for b in itertools.product((-1, 0, 1), repeat=5):
        status, proof = lp.solve(np.array(b, dtype=np.int8))
        if status != "infeasible" or proof is None:
            continue
        proven += 1
        assert proof in ("interval", "radius", "exact", "rational")
        # the node is really empty: no pattern inside it carries a solution
        free = [i for i in range(5) if b[i] < 0]
        ones = [i for i in range(5) if b[i] == 1]
        for r in range(len(free) + 1):
            for extra in itertools.combinations(free, r):
                piece = analyse_pattern(lcp, tuple(sorted(ones + list(extra))))
                assert piece.kind in ("empty", "ray"), (b, extra)
    assert proven > 10


def test_highs_time_limit_is_per_solve_not_per_instance():
    # HiGHS measures time_limit on the instance's cumulative run clock: setting "the
    # seconds left" made warm-started node LPs stop at once after a while (kTimeLimit,
    # then branched blindly down to exactly decided leaves).
    import highspy

    from ncopt._common.highs import new_highs, set_time_limit

    h = new_highs()
    k = 30
    M = np.random.default_rng(0).standard_normal((k, k))
    h.addVars(k, np.zeros(k), np.full(k, highspy.kHighsInf))
    h.changeColsCost(k, np.arange(k, dtype=np.int32), np.ones(k))
    for i in range(k):
        h.addRow(-1.0, highspy.kHighsInf, k, np.arange(k, dtype=np.int32), M[i])
    budget = 0.02
    while h.getRunTime() < 5 * budget:
        h.clearSolver()
        set_time_limit(h, budget * 50)  # far more than one solve needs
        h.run()
        assert h.getModelStatus() != highspy.HighsModelStatus.kTimeLimit
    h.setOptionValue("time_limit", budget)  # the old way: already used up
    h.clearSolver()
    h.run()
    assert h.getModelStatus() == highspy.HighsModelStatus.kTimeLimit


def test_highs_statuses_map_onto_what_the_backends_decide():
    """Only an optimum is "optimal" and only a proven infeasibility "infeasible"; every
    budget stop is a "limit" (never read as an answer), everything else "failed"."""
    import highspy

    from ncopt._common.highs import status_kind

    S = highspy.HighsModelStatus
    limits = {S.kTimeLimit, S.kIterationLimit, S.kSolutionLimit, S.kInterrupt,
              S.kMemoryLimit, S.kObjectiveBound, S.kObjectiveTarget}
    for name, status in S.__members__.items():
        want = ("optimal" if status == S.kOptimal else "infeasible"
                if status == S.kInfeasible else "limit" if status in limits else "failed")
        assert status_kind(status) == want, name
    assert status_kind(S.kUnboundedOrInfeasible) == "failed"  # not a proof of emptiness


# -- the quadratic inequality (Q) and its cuts (ncopt/solvers/_milp_quad.py) ---------------
# Contact-like problems where the search finds a proven ellipsoid and the list has several
# solutions (k, mu_max, seed), found by a scan; every claim below is re-derived exactly.
QUAD_CASES = [(6, 1.0, 7), (8, 1.5, 7), (10, 1.5, 6), (10, 1.5, 10)]


def _quad_of(lcp):
    from ncopt.solvers._milp_data import prepare
    from ncopt.solvers._milp_quad import find_quadratic, verify_quadratic

    data = prepare(lcp, equilibrate=False)  # unscaled: the rounded exact data
    G, R, lam = find_quadratic(data.M)
    return data, G, R, lam, verify_quadratic(data, G, R)


def _fq(v):
    return flint.fmpq(Fraction(float(v)).numerator, Fraction(float(v)).denominator)


def _exact_A(lcp, G, R):
    """A = sym(G M) - R and g = G q in rational arithmetic, for the LCP's exact data
    (``lcp.exact``: for a contact problem the exact A1^-1 A2 of its exact reduction, of
    which ``lcp.M`` is only the float view).  At an exact solution z, with
    w = M z + q >= 0 and z.w = 0, f(z) = z^T A z + g^T z = z^T G w - z^T R z
    = sum_{i != j} G_ij z_i w_j - z^T R z <= 0 (G_ij <= 0 off the diagonal, R >= 0):
    exactly, with the exact M and q only."""
    k = lcp.k
    em, eq = lcp.exact
    Mx = [list(row) for row in em.entries]
    qx = list(eq)
    Gx = [[_fq(v) for v in row] for row in G]
    GM = [[sum((Gx[i][l] * Mx[l][j] for l in range(k)), flint.fmpq(0)) for j in range(k)]
          for i in range(k)]
    A = [[(GM[i][j] + GM[j][i]) / 2 - _fq(R[i, j]) for j in range(k)] for i in range(k)]
    g = [sum((Gx[i][l] * qx[l] for l in range(k)), flint.fmpq(0)) for i in range(k)]
    return A, g


def _exact_solutions(lcp):
    ref, continuum = exact_solution_set(lcp)
    assert not continuum
    return [[flint.fmpq(v.numerator, v.denominator) for v in z] for z in ref]


@pytest.mark.parametrize("case", QUAD_CASES)
def test_quadratic_mu_bounds_the_exact_smallest_eigenvalue(case):
    # mu is claimed to be <= lambda_min(A_exact): then A_exact - mu I is positive
    # semidefinite, which Sylvester's criterion on A_exact - (mu/2) I checks exactly.
    k, mu_max, seed = case
    lcp = multibody_problem(k=k, mu_max=mu_max, seed=seed).lcp()
    data, G, R, lam, quad = _quad_of(lcp)
    assert quad is not None and 0 < quad.mu <= lam
    A, _ = _exact_A(lcp, G, R)
    half = _fq(quad.mu) / 2
    S = flint.fmpq_mat(k, k, [A[i][j] - (half if i == j else 0) for i in range(k)
                              for j in range(k)])
    for n in range(1, k + 1):
        assert S.sub(list(range(n)), list(range(n))).det() > 0 if hasattr(S, "sub") else \
            flint.fmpq_mat(n, n, [S[i, j] for i in range(n) for j in range(n)]).det() > 0


def test_quadratic_refuses_tampered_certificates():
    lcp = multibody_problem(k=8, mu_max=1.5, seed=7).lcp()
    data, G, R, lam, quad = _quad_of(lcp)
    from ncopt.solvers._milp_quad import verify_quadratic

    assert quad is not None
    bad_G = G.copy()
    bad_G[0, 1] = abs(bad_G[0, 1]) + 1e-3  # z_0 w_1 >= 0 needs G_01 <= 0
    assert verify_quadratic(data, bad_G, R) is None
    bad_R = R.copy()
    bad_R[2, 3] = bad_R[3, 2] = -1e-3  # z_2 z_3 >= 0 needs R_23 >= 0
    assert verify_quadratic(data, G, bad_R) is None
    asym = R.copy()
    asym[1, 2] += 1e-3
    assert verify_quadratic(data, G, asym) is None
    # G = I, R = 0: A = sym(M) is indefinite for this problem
    assert np.linalg.eigvalsh(0.5 * (data.M + data.M.T))[0] < 0
    assert verify_quadratic(data, np.eye(8), np.zeros((8, 8))) is None
    # A positive definite, but its smallest eigenvalue far below the rounding error of
    # the check: not proven (and proven once it is above it, with mu <= it)
    from ncopt.solvers._milp_data import prepare

    for small, provable in ((1e-20, False), (1e-3, True)):
        d2 = prepare(ncopt.LCP([[1.0, 0.5], [0.5, 0.25 + small]], [1.0, 1.0]), False)
        got = verify_quadratic(d2, np.eye(2), np.zeros((2, 2)))
        assert (got is not None) is provable
        if provable:
            assert 0 < got.mu <= np.linalg.eigvalsh(d2.M)[0]


@pytest.mark.parametrize("case", QUAD_CASES)
def test_every_solution_is_in_the_ellipsoid_and_satisfies_every_cut(case):
    # f(z) = z^T A z + g^T z <= 0 and |z| <= ball_radius at every exact solution, and
    # every cut (c, beta) at points near, on and far from the solutions holds exactly.
    k, mu_max, seed = case
    lcp = multibody_problem(k=k, mu_max=mu_max, seed=seed).lcp()
    data, G, R, lam, quad = _quad_of(lcp)
    A, g = _exact_A(lcp, G, R)
    sols = _exact_solutions(lcp)
    assert len(sols) >= 2
    rng = np.random.default_rng(seed)
    points = [np.array([float(v) for v in z]) for z in sols]
    points += [p + 1e-9 * rng.standard_normal(k) for p in points]
    points += [np.abs(rng.standard_normal(k)) * 10.0 ** e for e in (-3, 0, 2)]
    radius2 = _fq(quad.ball_radius()) ** 2
    for z in sols:
        f = sum((z[i] * A[i][j] * z[j] for i in range(k) for j in range(k)), flint.fmpq(0))
        f += sum((g[i] * z[i] for i in range(k)), flint.fmpq(0))
        assert f <= 0
        assert sum((v * v for v in z), flint.fmpq(0)) <= radius2
        for p in points:
            c, beta = quad.cut(p)
            lhs = sum((_fq(c[i]) * z[i] for i in range(k)), flint.fmpq(0))
            assert lhs <= _fq(beta)
    # ... and the tests would see an invalid cut: at a solution z0 the cut's gap is
    # beta - c^T z0 = -f(z0) (plus a rounding-sized slack), so a beta below c^T z0
    # cuts the solution off
    z0 = points[0]
    c, beta = quad.cut(z0)
    lhs = float(c @ z0)
    assert abs((beta - lhs) + quad.value(z0)) < 1e-9 * (1 + abs(beta))
    bad = lhs - 1e-12 * (1 + abs(lhs))
    assert sum((_fq(c[i]) * sols[0][i] for i in range(k)), flint.fmpq(0)) > _fq(bad)


@pytest.mark.parametrize("case", QUAD_CASES + [(10, 1.5, 0), (10, 1.5, 2)])
def test_search_with_the_quadratic_matches_brute_force(case):
    # cuts="on": the quadratic from the root (found or not: seeds 0 and 2 at k = 10 have
    # none and the search goes on without); the same exact list, complete.
    k, mu_max, seed = case
    lcp = multibody_problem(k=k, mu_max=mu_max, seed=seed).lcp()
    sols = _agrees_with_brute_force(lcp, cuts="on")
    assert sols.info["uncertified_infeasible"] == 0
    expect = "proven" if case in QUAD_CASES else ("not found", "not proven")
    assert sols.info["quadratic"] in expect


@pytest.mark.parametrize("seed", range(12))
def test_quadratic_on_random_lcps_matches_brute_force(seed):
    # random and integer data: (Q) rarely exists; when it does, the answers must agree
    for lcp in (random_float_lcp(seed), random_integer_lcp(seed), ill_conditioned_lcp(seed)):
        _agrees_with_brute_force(lcp, cuts="on")


def test_an_invalid_cut_would_be_caught(monkeypatch):
    # The search trusts each cut's validity; a cut that cuts off a true solution loses
    # it, and the comparison with brute force sees that -- the cut proofs carry weight.
    from ncopt.solvers import _milp_quad

    lcp = multibody_problem(k=10, mu_max=1.5, seed=6).lcp()
    ref, _ = exact_solution_set(lcp)
    real = _milp_quad.Quadratic.cut

    def shallow(self, z0):
        c, beta = real(self, z0)
        return c, beta - 1.0 * (1.0 + abs(beta))  # far too deep: not valid

    monkeypatch.setattr(_milp_quad.Quadratic, "cut", shallow)
    sols = ncopt.solve(lcp, method="milp", cuts="on")
    assert sols.info["cuts_added"] > 0 and sols.count < len(ref)


def test_cut_rows_enter_the_farkas_certificates_exactly():
    # A node LP with a cut row: the infeasibility it proves needs the cut (without it
    # the node's polytope is nonempty), and the exact Farkas vector carries a positive
    # multiplier on the cut row; dropping that multiplier breaks the certificate.
    from ncopt.solvers._milp_lp import NodeLP

    lcp = multibody_problem(k=10, mu_max=1.5, seed=6).lcp()
    data, G, R, lam, quad = _quad_of(lcp)
    lp = NodeLP(data, 1e-9)
    rng = np.random.default_rng(1)
    shown = 0
    for _ in range(300):
        b = rng.choice([-1, 0, 1], size=10, p=[0.6, 0.2, 0.2]).astype(np.int8)
        if lp.m:
            lp.delete_cuts(np.arange(lp.m))
        if lp.solve(b)[0] != "optimal":
            continue
        val, zq = quad.node_minimum(data.M, data.q, b)
        if zq is None or not val > 1e-6:
            continue
        lp.add_cut(*quad.cut(zq))
        status, proof = lp.solve(b)
        if status != "infeasible" or proof is None:
            continue
        basic = lp._basic()
        _, _, y = lp.h.getDualRay()
        y = np.asarray(y)
        for s in (1.0, -1.0):
            tc = lp._targets(s * y / np.abs(y).max(), basic)
            if tc is None:
                continue
            t, Z, W = tc
            # the exact basis solution, checked with and without its cut multiplier
            assert lp._exact_basis(s * y / np.abs(y).max(), basic)
            yv = _exact_basis_vector(lp, s * y / np.abs(y).max(), basic)
            assert lp.is_farkas(yv) and yv[-1] > 0
            yv[-1] = flint.fmpq(0)
            assert not lp.is_farkas(yv)
            shown += 1
        if shown >= 3:
            break
    assert shown >= 3


def _exact_basis_vector(lp, y, basic):
    """The exact y* of NodeLP._exact_basis, returned (for the test above)."""
    captured = {}
    real = lp.is_farkas

    def grab(yv):
        captured["y"] = list(yv)
        return real(yv)

    lp.is_farkas = grab
    try:
        lp._exact_basis(y, basic)
    finally:
        lp.is_farkas = real
    return captured["y"]


def test_no_certificate_accepted_for_a_node_holding_a_solution_with_cuts():
    # Nodes whose patterns contain a true solution: with cut rows and the proven bound
    # on solutions, no candidate y (HiGHS's rays of other nodes, random, perturbed) may
    # pass any check.
    from ncopt.solvers._milp_lp import NodeLP

    lcp = multibody_problem(k=8, mu_max=1.5, seed=7).lcp()
    data, G, R, lam, quad = _quad_of(lcp)
    lp = NodeLP(data, 1e-9)
    lp.set_solution_bound(quad.ball_radius())
    sols = _exact_solutions(lcp)
    rng = np.random.default_rng(2)
    for _ in range(6):
        lp.add_cut(*quad.cut(np.abs(rng.standard_normal(8))))
    rays = []
    for _ in range(200):
        b = rng.choice([-1, 0, 1], size=8).astype(np.int8)
        if lp.solve(b)[0] == "infeasible":
            rays.append(np.asarray(lp.h.getDualRay()[2], dtype=float))
    assert rays
    checked = 0
    for z in sols:
        zf = np.array([float(v) for v in z])
        wf = data.M @ zf + data.q
        for _ in range(10):
            # a node consistent with z: fix some z_j = 0 where z_j = 0, w_i = 0 where w_i = 0
            b = np.full(8, -1, dtype=np.int8)
            pick = rng.random(8) < 0.5
            b[pick & (zf == 0)] = 0
            b[pick & (zf > 0) & (np.abs(wf) < 1e-12)] = 1
            if lp.solve(b)[0] != "optimal":
                continue
            basic = lp._basic()
            for y in rays + list(rng.standard_normal((4, 8 + lp.m))):
                for cand in (y, -y, y * (1 + 1e-12)):
                    assert not (basic is not None and lp._interval(cand, basic))
                    assert not lp._radius_proves(cand)
                    assert not (basic is not None and lp._exact_basis(cand, basic))
                    assert not lp._rational(cand)
                    checked += 1
    assert checked > 100


@pytest.mark.slow
def test_contact_lcp_k60_proven_complete_with_the_quadratic(monkeypatch):
    # k = 60 (benchmarks/bench_milp.py, seed 1): out of reach without (Q) in a minute;
    # with it, every prune certified and the list proven complete.  The uniqueness
    # proof is switched off to test the tree alone.
    import ncopt.solvers.milp_ as milp_module

    monkeypatch.setattr(milp_module, "prove_unique",
                        lambda *a, **kw: {"proven": False, "reason": "off in this test"})
    lcp = multibody_problem(k=60, cond=1e2, mu_max=1.0, seed=1).lcp()
    sols = ncopt.solve(lcp, method="milp", time_limit=300)
    assert sols.complete and sols.count == 1 and sols.info["uncertified_infeasible"] == 0
    assert sols.info["quadratic"] == "proven" and sols.info["pruned_quadratic"] > 0
    assert_solution(lcp, sols[0].z)


@pytest.mark.slow
def test_contact_lcp_k60_closed_by_the_uniqueness_proof():
    # k = 60, seed 0: after 4000 nodes with one nondegenerate solution found, its
    # uniqueness is proven for the exact data (_milp_unique: the pivot transform at it
    # and a quadratic with A > 0, g > 0) and the search stops, complete.
    lcp = multibody_problem(k=60, cond=1e2, mu_max=1.0, seed=0).lcp()
    sols = ncopt.solve(lcp, method="milp", time_limit=300)
    assert sols.complete and sols.count == 1
    assert sols.info["complete_by"] == BY_UNIQUENESS
    assert "uniqueness" in sols.info["completeness"]
    assert_solution(lcp, sols[0].z)


def test_minimiser_multipliers_prove_nodes_empty_exactly():
    # A node whose minimum of f is positive: the QP's KKT multipliers with 1 on the
    # tangent cut at the minimiser are a Farkas vector of the node LP (derivation in
    # _milp_quad.Quadratic.node_minimum).  prove_empty accepts them, and HiGHS agrees
    # the node LP is infeasible; without the cut multiplier, or with the multipliers
    # negated, it is refused.  Nodes holding a solution are never proven empty this way.
    from ncopt.solvers._milp_lp import NodeLP

    lcp = multibody_problem(k=10, mu_max=1.5, seed=6).lcp()
    data, G, R, lam, quad = _quad_of(lcp)
    lp = NodeLP(data, 1e-9)
    lp.set_solution_bound(quad.ball_radius())
    sols = [np.array([float(v) for v in z]) for z in _exact_solutions(lcp)]
    rng = np.random.default_rng(3)
    proven = 0
    for _ in range(400):
        b = rng.choice([-1, 0, 1], size=10, p=[0.6, 0.2, 0.2]).astype(np.int8)
        val, zq, mult = quad.node_minimum(data.M, data.q, b, multipliers=True)
        if zq is None or not val > 1e-6:
            continue
        holds = any(np.all(z[b == 0] == 0) and np.all(np.abs((data.M @ z + data.q)[b == 1])
                                                       < 1e-12) for z in sols)
        lp.add_cut(*quad.cut(zq))
        y = np.zeros(lp.k + lp.m)
        y[:lp.k] = mult
        y[-1] = 1.0
        ok = lp.prove_empty(b, y)
        assert not (ok and holds)
        if ok:
            proven += 1
            # an independent verdict: HiGHS finds the node LP with the cut infeasible
            assert lp.solve(b)[0] == "infeasible"
            y0 = y.copy()
            y0[-1] = 0.0
            assert not lp.prove_empty(b, y0)
            assert not lp.prove_empty(b, -y)
        lp.delete_cuts(np.arange(lp.m))
    assert proven >= 5
