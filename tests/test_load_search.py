"""Adversarial loads beyond the cell enumeration (issue 12.1) and count bounds (12.2).

Every load is re-solved by an independent method (brute force basis by basis for
small k, the principal-pivot enumeration where the search used the MILP), margins are
probed with loads inside the ball, and every expected value is derived in a comment.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest
from conftest import PROBLEMS
from test_adversary import ball_points, lcp
from test_adversary import independent_count as brute_count

import ncopt
from ncopt.analysis.adversary.load_search import (
    ExactFamily,
    box_lcp,
    float_generators,
    pattern_milp,
)
from ncopt.analysis.cones import ConeSystem

ZIGZAG = PROBLEMS / "zigzag.py"


def mechanics(k: int, seed: int, mu: float = 2.0) -> np.ndarray:
    """A contact-like A* = G + H (contact space of (1.4)): G = J C^-1 J^T with a random
    SPD mass matrix C, H = -J C^-1 T^T diag(mu_j sign v_j) for sliding contacts."""
    rng = np.random.default_rng(seed)
    n = k + 3
    A = rng.standard_normal((n, n))
    Ci = np.linalg.inv(A @ A.T + n * np.eye(n))
    J, T = rng.standard_normal((k, n)), rng.standard_normal((k, n))
    signs = mu * rng.uniform(0.2, 1.0, k) * rng.choice([-1.0, 1.0], k)
    return J @ Ci @ J.T - J @ Ci @ T.T @ np.diag(signs)


# -- the pieces ----------------------------------------------------------------------------
def test_pattern_milp_cusp_finds_three_cones_and_no_four():
    # case b, M = [[1, 2], [2, 1]]: counts {1, 3}, so some load lies in 3 cones, none in 4
    cs = ConeSystem(lcp([[1.0, 2.0], [2.0, 1.0]]))
    P, N = float_generators(cs)
    out = pattern_milp(P, N, np.eye(2), 3)
    assert out.status in ("optimal", "feasible") and out.depth > 0
    assert len(set(out.patterns)) == 3
    q = out.u / np.linalg.norm(out.u)
    assert brute_count(cs.lcp.M, q) == 3
    assert pattern_milp(P, N, np.eye(2), 4).status == "infeasible"
    # one more cone next to two given ones: the patterns of the 3-solution wedge
    fixed = tuple(sorted(out.patterns)[:2])
    more = pattern_milp(P, N, np.eye(2), 3, fixed=fixed)
    assert more.patterns[:2] == fixed and more.patterns[2] not in fixed


def test_exact_family_distances_in_a_plane_of_R3():
    # V = span(e1, e1 + e2) = the (x, y)-plane; the hyperplane x = y meets V in a line at
    # distance |x - y| / sqrt(2) from (x, y, 0); the normal (1, -1, 5) projects to (1, -1, 0)
    fam = ExactFamily(3, [[1, 1], [0, 1], [0, 0]])
    q = (Fraction(3), Fraction(1), Fraction(0))
    d = fam.distance_to_hyperplane((1, -1, 5), q)
    assert d <= 2 / math.sqrt(2) and d == pytest.approx(2 / math.sqrt(2), rel=1e-14)
    assert fam.norm_sq((1, -1, 5)) == 2 and fam.project((1, -1, 5)) == (1, -1, 0)
    assert fam.distance_to_hyperplane((0, 0, 1), q) == math.inf


def test_box_lcp_fold_has_no_solution_iff_the_box_stays_below_zero():
    # M = -1: the load q' has a solution iff q' >= 0, so the box [-1 - rho, -1 + rho] has
    # none iff rho < 1
    cs = ConeSystem(lcp([[-1.0]]))
    for rho, solvable in ((Fraction(1, 2), False), (Fraction(99, 100), False),
                          (Fraction(1), True), (Fraction(3, 2), True)):
        sols = ncopt.solve(box_lcp(cs, np.eye(1), (Fraction(-1),), rho), method="milp")
        assert sols.complete and (sols.count > 0) == solvable


# -- adversarial loads for any k ---------------------------------------------------------
def test_minus_identity_k5_orthant_loads_and_the_half_space():
    # M = -I: every complementary cone is the orthant (generators e_i and -M e_i = e_i), so
    # a load inside it has 2^5 = 32 solutions, the deepest being (1, ..., 1)/sqrt(5) with
    # margin 1/sqrt(5); y = e_1 >= 0 has M^T y = -e_1 <= 0, so q = -e_1 is at distance 1
    # from every load with a solution (the largest margin there is: 0 solves 0)
    adv = ncopt.adversarial_loads(lcp(-np.eye(5)))
    m, z = adv.multiple, adv.no_solution
    assert m.search == "milp" and m.count == 32 == adv.count_upper and m.optimal
    assert m.margin == pytest.approx(1 / math.sqrt(5), rel=1e-6) and m.margin <= 1 / math.sqrt(5)
    assert brute_count(-np.eye(5), m.q) == 32
    assert z.count == 0 and z.certificate.common_y is not None and z.certificate.verify()
    assert 1 - 1e-9 <= z.margin <= 1 and brute_count(-np.eye(5), z.q) == 0
    assert adv.counts is None and not adv.counts_exact and adv.counts_lower == (0, 32)
    assert adv.verify()


def test_common_farkas_vector_tampered_fails():
    adv = ncopt.adversarial_loads(lcp(-np.eye(5)))
    cert = adv.no_solution.certificate
    y = list(cert.common_y)
    y[0] = -y[0] if y[0] else Fraction(-1)
    import dataclasses

    assert not dataclasses.replace(cert, common_y=tuple(y)).verify()


def test_sampled_no_solution_with_a_box_margin(monkeypatch, rng):
    # case e, M = [[-1, 1], [1, 1]], is an S-matrix (M (0, 1) = (1, 1) > 0): no single
    # Farkas vector exists, yet the open wedge from e2' (90 deg) to s2 = (-1, -1) (225 deg)
    # has no solution.  Forced onto the large-k path, the margin comes from box proofs and
    # must not exceed the true distance to the wedge's sides.
    import ncopt.analysis.adversary as adversary
    from ncopt.analysis.adversary import milp_search

    monkeypatch.setattr(adversary, "SMALL_K", 0)
    monkeypatch.setattr(milp_search, "SMALL_K", 0)
    M = np.array([[-1.0, 1.0], [1.0, 1.0]])
    adv = ncopt.adversarial_loads(lcp(M), search="milp")
    z = adv.no_solution
    assert z.certificate is None and z.margin_proof is not None and z.margin_proof.complete
    theta = math.atan2(z.q[1], z.q[0]) % (2 * math.pi)
    assert math.pi / 2 < theta < 5 * math.pi / 4
    true = min(math.sin(theta - math.pi / 2), math.sin(5 * math.pi / 4 - theta))
    assert 0 < z.margin <= true
    for p in ball_points(z.q, 0.99 * z.margin, rng, 30):
        assert brute_count(M, p) == 0
    assert adv.verify()


def test_degree_one_means_no_load_without_a_solution():
    # case b (degree 1): every generic load has an odd number of solutions
    adv = ncopt.adversarial_loads(lcp([[1.0, 2.0], [2.0, 1.0]]), search="milp")
    assert adv.no_solution is None and adv.multiple.count == 3
    assert any("degree is 1" in n for n in adv.notes)
    assert "no solution: no such load" in adv.summary()


def test_p_matrix_on_the_milp_path_has_no_adversarial_load():
    adv = ncopt.adversarial_loads(lcp(4 * np.eye(6) + 1))
    assert adv.counts == (1,) and adv.multiple is None and adv.no_solution is None


def _check_multiple(M, adv, rng, n=12):
    m = adv.multiple
    assert m is not None and m.count >= 2 and m.search == "milp"
    independent = ncopt.solve(ncopt.LCP(M, m.q), method="enumerate")  # the search used milp
    assert independent.complete and independent.count == m.count
    for p in ball_points(m.q, 0.99 * m.margin, rng, n):
        assert ncopt.solve(ncopt.LCP(M, p), method="milp").count >= m.count
    assert m.verify()


@pytest.mark.slow
def test_ten_contacts_verified_worst_load(rng):
    M = mechanics(10, seed=1)
    adv = ncopt.adversarial_loads(lcp(M), time_limit=30)
    _check_multiple(M, adv, rng)
    # degree 1 (no minor vanishes): every generic count is odd, so "several" means >= 3,
    # and no load lacks a solution
    assert adv.multiple.count >= 3 and adv.multiple.count % 2 == 1
    assert adv.no_solution is None and any("degree is 1" in n for n in adv.notes)
    assert adv.multiple.count <= adv.count_upper


@pytest.mark.slow
def test_twenty_contacts_verified_worst_load(rng):
    M = mechanics(20, seed=2)
    adv = ncopt.adversarial_loads(lcp(M), time_limit=20)
    _check_multiple(M, adv, rng, n=6)
    z = adv.no_solution
    if z is not None:  # an S-matrix: a sampled load, its margin proven by a box search
        assert z.count == 0 and z.margin > 0 and z.verify()
        assert ncopt.solve(ncopt.LCP(M, z.q), method="enumerate").count == 0


def test_time_limit_zero_returns_quickly_with_nothing_claimed():
    adv = ncopt.adversarial_loads(lcp(mechanics(10, seed=1)), time_limit=0)
    assert adv.multiple is None and adv.no_solution is None and not adv.counts_exact
    assert "none found" in adv.summary() and any("time_limit" in n for n in adv.notes)


@pytest.mark.parametrize("kwargs, fragment", [
    (dict(time_limit=-1), "time_limit"), (dict(search="fast"), "search must be one of"),
    (dict(max_copies=1), "max_copies must be at least 2"), (dict(samples=1.5), "samples"),
])
def test_bad_search_options_name_the_argument(kwargs, fragment):
    with pytest.raises(ncopt.OptionError, match=fragment):
        ncopt.adversarial_loads(lcp(-np.eye(2)), **kwargs)


def test_cells_refused_when_not_affordable():
    with pytest.raises(ncopt.OptionError, match="search='cells' cannot be used here: .*max_cells"):
        ncopt.adversarial_loads(lcp(mechanics(4, seed=3)), search="cells", max_cells=3)


# -- count bounds beyond the cell enumeration ----------------------------------------------
# A 5 x 5 matrix with exactly one negative principal minor ({0}) and none zero: N- = 1,
# N+ = 31, so a generic count n+ + n- with n+ - n- = d is d or d + 2 -- two values.
ONE_NEGATIVE = [[-1, -3, 3, 2, -3], [3, 2, 2, 3, -3], [-2, -2, 3, -2, 0], [-2, -2, 2, 2, 3],
                [2, 1, 1, -2, 4]]


def test_one_negative_minor_is_what_the_test_says():
    M = np.array(ONE_NEGATIVE, dtype=float)
    minors = [np.linalg.det(M[np.ix_(a, a)]) for r in range(1, 6)
              for a in itertools.combinations(range(5), r)]
    assert sum(m < 0 for m in minors) == 1 and min(abs(m) for m in minors) > 0.5


def test_bounds_that_leave_no_other_count_are_exact():
    s = ncopt.classify(lcp(ONE_NEGATIVE))  # k = 5 > max_k = 4: bounds
    assert s.counts_exact and s.counts == (1, 3) and s.degree == 1
    assert s.counts_lower == (1, 3) and s.count_upper == 3
    assert "leave no other count" in s.reason and s.verify()


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_bounds_agree_with_the_exact_cells_k4(seed):
    # k = 4: the cells (max_k = 4) are exact; the bounds (max_k = 3) must contain them
    M = mechanics(4, seed=seed, mu=2.5)
    exact = ncopt.classify(lcp(M))
    bounds = ncopt.classify(lcp(M), max_k=3, samples=24)
    assert exact.counts_exact and not (bounds.counts_exact and bounds.counts != exact.counts)
    assert set(bounds.counts_lower) <= set(exact.counts)
    assert max(exact.counts) <= bounds.count_upper
    assert bounds.degree == exact.degree


def test_bounds_are_marked_and_contained_in_the_spectrum():
    # fold (0, 2) x double fold (0, 2, 4) x a P block: counts {0, 4, 8} (products), k = 5
    M = np.zeros((5, 5))
    M[0, 0] = -1.0
    M[1:3, 1:3] = [[-1.0, 0.5], [0.5, -1.0]]
    M[3:, 3:] = [[2.0, 1.0], [0.0, 1.0]]
    s = ncopt.classify(lcp(M), samples=40)
    assert s.counts is None and not s.counts_exact and s.kind == "singular"
    assert set(s.counts_lower) <= {0, 4, 8} and {0, 8} <= set(s.counts_lower)
    assert s.count_upper >= 8 and s.degree == 0
    for c, load in s.witnesses.items():
        assert brute_count(M, np.array([float(v) for v in load])) == c
    assert "(bounds)" in s.summary() and s.as_dict()["counts"] is None


def test_cell_budget_and_time_limit_fall_back_to_bounds():
    M = mechanics(5, seed=4)
    s = ncopt.classify(lcp(M), max_k=5, max_cells=50, time_limit=3)
    assert "exceeds max_cells = 50" in s.reason and s.counts_lower
    t = ncopt.classify(lcp(M), max_k=5, max_cells=10**9, time_limit=0.5)
    assert ("did not finish within time_limit" in t.reason or
            "not attempted" in t.reason) and not t.counts_exact


def test_progress_bar_for_sampled_loads(capsys):
    ncopt.classify(lcp(-np.eye(3)), max_k=2, progress=True, samples=8, time_limit=2)
    assert "classify: sampled loads" in capsys.readouterr().err


@pytest.mark.slow
def test_zigzag_four_apexes_mu5_max_k5_answers_with_bounds():
    # issue 12: this ran 15 minutes and 2.8 GB; the cell bound refuses it before allocating
    prob = ncopt.load_scene(ZIGZAG, apexes=4).problem(mu=5)
    s = ncopt.classify(prob, max_k=5)
    assert s.k == 5 and "exceeds max_cells" in s.reason
    assert s.counts_lower and s.count_upper is not None and s.verify()
    d = s.as_dict()
    assert d["contacts"] == list(s.pair_names) and d["counts_exact"] is False


@pytest.mark.slow
def test_benchmark_script_runs():
    import subprocess
    import sys

    from conftest import ROOT

    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_adversary.py"),
                        "--k", "5", "--time-limit", "3", "--no-zigzag"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    last = r.stdout.strip().splitlines()[-1].split()
    assert last[0] == "5" and last[-1] == "True"  # k = 5, the load verified


@pytest.mark.parametrize("scale", [2.0 ** 300, 2.0 ** -300, 2.0 ** -1060])
def test_milp_search_at_the_edges_of_the_float_range(scale):
    # positive scaling of M scales the generators -M e_i: no cone changes, so the loads,
    # counts and margins are those of M = -I (32 solutions at (1, ..., 1)/sqrt(5), margin
    # 1/sqrt(5)); 2^-1060 makes every entry subnormal
    M = -np.eye(5) * scale
    adv = ncopt.adversarial_loads(lcp(M))
    assert adv.multiple.count == 32 and adv.no_solution.count == 0
    assert adv.multiple.margin == pytest.approx(1 / math.sqrt(5), rel=1e-6)
    assert brute_count(M, adv.multiple.q) == 32 and brute_count(M, adv.no_solution.q) == 0
    assert adv.verify()
    # classify beyond max_k: the sampled counts are those of -I too (each generic count is
    # also counted directly from the exact cones, so no backend's float slip goes through)
    s = ncopt.classify(lcp(M), samples=16)
    assert s.counts_lower == (0, 32) and s.count_upper == 32 and s.degree == 0
    assert s.verify()


def test_a_backend_count_that_disagrees_with_the_cones_is_not_trusted(monkeypatch):
    # at q = (1, 1) the double fold of M = -I lies in all 4 cones (the orthant): a method
    # that reports fewer is replaced by the other complete method, or refused
    import dataclasses

    cs = ConeSystem(lcp(-np.eye(2)))
    exact = (Fraction(1), Fraction(1))
    true_solve = ConeSystem.solve_at

    def dropping(bad):
        def solve_at(self, q, exact=None, *, method="enumerate", time_limit=None):
            sols = true_solve(self, q, exact, method=method, time_limit=time_limit)
            if method in bad:
                return dataclasses.replace(sols, solutions=sols.solutions[:1])
            return sols
        return solve_at

    monkeypatch.setattr(ConeSystem, "solve_at", dropping({"enumerate"}))
    sols, masks = cs.solve_generic(np.ones(2), exact)
    assert sols.method == "milp" and len(masks) == 4
    monkeypatch.setattr(ConeSystem, "solve_at", dropping({"enumerate", "milp"}))
    with pytest.raises(ncopt.SolverError, match="exact count"):
        cs.solve_generic(np.ones(2), exact)
