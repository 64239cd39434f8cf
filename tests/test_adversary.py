"""adversarial_loads(): multiple- and no-solution loads, margins, certificates, families.

Every returned load is re-solved by the independent brute-force enumeration of
conftest (basis by basis, exact), the margins are probed with loads inside the ball,
and the certificates are checked and tampered with.
"""

from __future__ import annotations

import dataclasses
import json
import math
from fractions import Fraction

import numpy as np
import pytest
from conftest import PROBLEMS, SICONOS, assert_solution, exact_solution_set
from test_singularity import CASES, _klein_singular_A1

import ncopt
from ncopt.cli import main

KLEIN = PROBLEMS / "painleve_klein.py"


def lcp(M):
    M = np.asarray(M, dtype=float)
    return ncopt.LCP(M, np.zeros(M.shape[0]))


def independent_count(M, q) -> int | float:
    sols, continuum = exact_solution_set(ncopt.LCP(M, q))
    return math.inf if continuum else len(sols)


def ball_points(q, radius, rng, n, basis=None):
    """Random loads within ``radius`` of q (inside the span of ``basis`` when given)."""
    basis = np.eye(len(q)) if basis is None else basis
    for _ in range(n):
        d = basis @ rng.normal(size=basis.shape[1])
        yield q + radius * rng.uniform(0, 1) * d / np.linalg.norm(d)


def check_against_enumeration(M, adv, rng, basis=None):
    M = np.asarray(M, dtype=float)
    if adv.multiple is not None:
        m = adv.multiple
        assert m.count >= 2 and math.isclose(np.linalg.norm(m.q), 1.0, rel_tol=1e-12)
        assert independent_count(M, m.q) == m.count
        for s in m.solutions:
            assert_solution(ncopt.LCP(M, m.q), s.z)
        for p in ball_points(m.q, 0.99 * m.margin, rng, 40, basis):
            assert ncopt.solve(ncopt.LCP(M, p)).count >= m.count
    if adv.no_solution is not None:
        z = adv.no_solution
        assert z.count == 0 and math.isclose(np.linalg.norm(z.q), 1.0, rel_tol=1e-12)
        assert independent_count(M, z.q) == 0
        assert z.certificate.verify()
        for p in ball_points(z.q, 0.99 * z.margin, rng, 40, basis):
            assert ncopt.solve(ncopt.LCP(M, p)).count == 0
    assert adv.verify()


# -- k = 1 ---------------------------------------------------------------------------------
def test_k1_fold_both_loads():
    adv = ncopt.adversarial_loads(lcp([[-2.0]]))
    assert adv.counts == (0, 2)
    assert adv.multiple.q.tolist() == [1.0] and adv.multiple.count == 2
    assert adv.no_solution.q.tolist() == [-1.0]
    assert math.isclose(adv.multiple.margin, 1.0) and math.isclose(adv.no_solution.margin, 1.0)
    assert adv.verify()


def test_p_matrix_has_no_adversarial_load():
    adv = ncopt.adversarial_loads(lcp([[2.0, 1.0], [1.0, 2.0]]))
    assert adv.multiple is None and adv.no_solution is None and adv.counts == (1,)


# -- k = 2: every case ---------------------------------------------------------------------
@pytest.mark.parametrize("case", sorted(CASES))
def test_case_loads_check_out_under_independent_enumeration(case, rng):
    M, kind, counts, _ = CASES[case]
    adv = ncopt.adversarial_loads(lcp(M))
    assert adv.counts == counts
    assert (adv.multiple is not None) == (max(counts) >= 2)
    assert (adv.no_solution is not None) == (0 in counts)
    if adv.multiple is not None:
        assert adv.multiple.count == max(counts)
    check_against_enumeration(M, adv, rng)


def test_cusp_deepest_load_is_the_bisector_of_the_wedge():
    # case b: the 3-solution wedge is between s1 = -(1, 2) and s2 = -(2, 1); its deepest
    # unit load is the bisector -(1, 1)/sqrt 2, at distance sin(half-angle) from the rays.
    adv = ncopt.adversarial_loads(lcp(CASES["b"][0]))
    np.testing.assert_allclose(adv.multiple.q, -np.ones(2) / math.sqrt(2), atol=1e-6)
    half = 0.5 * math.acos(4 / 5)  # cos(angle between s1 and s2) = 4/5
    assert math.isclose(adv.multiple.margin, math.sin(half), rel_tol=1e-6)


@pytest.mark.parametrize("eps", [1e-6, 1e-10])
def test_narrow_wedge_multiple_load_is_found(eps, rng):
    M = np.array([[1.0, 1.0 + eps], [1.0 + eps, 1.0]])
    adv = ncopt.adversarial_loads(lcp(M))
    assert adv.multiple.count == 3 and 0 < adv.multiple.margin < eps
    assert independent_count(M, adv.multiple.q) == 3
    assert adv.no_solution is None and adv.verify()


def test_certificate_names_one_violated_facet_per_cone():
    adv = ncopt.adversarial_loads(lcp(CASES["a"][0]))
    cert = adv.no_solution.certificate
    assert sorted(e.support for e in cert.evidence) == [(), (0,), (0, 1), (1,)]
    assert all(e.kind == "facet" and e.value < 0 for e in cert.evidence)
    assert cert.verify()


def test_tampered_certificate_fails():
    cert = ncopt.adversarial_loads(lcp(CASES["a"][0])).no_solution.certificate
    e0 = cert.evidence[0]
    flipped = dataclasses.replace(e0, y=tuple(-v for v in e0.y))
    assert not dataclasses.replace(cert, evidence=(flipped,) + cert.evidence[1:]).verify()
    assert not dataclasses.replace(cert, evidence=cert.evidence[1:]).verify()
    moved = tuple(-v for v in cert.load)  # a load with two solutions
    assert not dataclasses.replace(cert, load=moved).verify()


# -- degenerate problems -------------------------------------------------------------------
def test_zero_minor_loads_and_certificate(rng):
    M = [[0.0, 1.0], [1.0, 1.0]]
    adv = ncopt.adversarial_loads(lcp(M))
    assert adv.counts == (0, 1, 2)
    check_against_enumeration(M, adv, rng)
    kinds = {e.kind for e in adv.no_solution.certificate.evidence}
    assert "span" in kinds  # the singular cone {1}: q is off its span


def test_singular_A1_loads_are_in_the_B_plane():
    prob = _klein_singular_A1()
    adv = ncopt.adversarial_loads(prob)
    assert adv.space == "B" and adv.counts == (0, 1, 2)
    dm = prob.mapping()
    for a in (adv.multiple, adv.no_solution):
        n = ncopt.solve(ncopt.DefiningMapping(dm.A1, dm.A2, a.q)).count
        assert n == a.count
    assert adv.no_solution.certificate.verify() and adv.verify()


def test_singular_A1_with_a_load_family():
    # (2.5) in contact space with A1 singular; Y and M enter c as in the rod.
    base = _klein_singular_A1()
    dirs = {"Y": np.array([-1.0, 1.0]), "M": np.array([-4.0, -4.0])}
    prob = dataclasses.replace(base, c=np.zeros(2), load_directions=dirs,
                               parameters={"Y": 0.0, "M": 0.0})
    adv = ncopt.adversarial_loads(prob, vary=("Y", "M"))
    assert adv.space == "B" and adv.counts == (0, 1, 2)
    for a in (adv.multiple, adv.no_solution):
        c = a.loads["Y"] * dirs["Y"] + a.loads["M"] * dirs["M"]
        assert ncopt.solve(dataclasses.replace(prob, c=c)).count == a.count
    assert adv.verify()


# -- k >= 3 --------------------------------------------------------------------------------
def test_k3_random_loads_check_out(rng):
    for _ in range(3):
        M = rng.normal(size=(3, 3))
        adv = ncopt.adversarial_loads(lcp(M))
        assert adv.counts == ncopt.classify(lcp(M)).counts
        check_against_enumeration(M, adv, rng)


@pytest.mark.slow
def test_k4_random_loads_check_out(rng):
    M = rng.normal(size=(4, 4))
    adv = ncopt.adversarial_loads(lcp(M))
    check_against_enumeration(M, adv, rng)


# -- restricted load families: Painleve's Y = 0 (section 2) ---------------------------------
def _rod_points(phi):
    alpha = 2.0 / math.tan(phi)
    pts = []
    for mu1 in np.linspace(0.1, 2.5 * alpha, 6):
        for mu2 in np.linspace(0.15, 2.5 * alpha, 6):
            if min(abs(mu1 + mu2 - alpha), abs(abs(mu2 - mu1) - alpha)) > 1e-3:
                pts.append((mu1, mu2))
    return alpha, pts


@pytest.mark.parametrize("phi", [0.6, 1.1])
def test_rod_Y_and_M_vary_paradox_iff_sum_exceeds_2cot(phi):
    scene = ncopt.load_scene(KLEIN)
    alpha, pts = _rod_points(phi)
    for mu1, mu2 in pts:
        prob = scene.problem(phi=phi, mu1=mu1, mu2=mu2)
        adv = ncopt.adversarial_loads(prob, vary=("Y", "M"))
        paradox = adv.multiple is not None or adv.no_solution is not None
        assert paradox == (mu1 + mu2 > alpha), (mu1, mu2)  # (2.9)
        # cusp (region 2): only non-uniqueness; folds (regions 1, 3): both
        assert (adv.no_solution is not None) == (abs(mu2 - mu1) > alpha)
        for a in (adv.multiple, adv.no_solution):
            if a is not None:  # the physical problem at those loads agrees
                phys = scene.problem(phi=phi, mu1=mu1, mu2=mu2, **dict(a.loads))
                assert ncopt.solve(phys).count == a.count
                assert set(a.loads) == {"Y", "M"}


@pytest.mark.parametrize("phi", [0.6, 1.1])
def test_rod_Y_zero_M_varies_paradox_iff_difference_exceeds_2cot(phi):
    # Painleve's restriction: with Y = 0, N1 = N2 and (2.6) reduces to x = Delta y (2.11),
    # so the classical rod is paradox-free iff |mu2 - mu1| < 2 cot(phi) (2.10).
    scene = ncopt.load_scene(KLEIN)
    alpha, pts = _rod_points(phi)
    for mu1, mu2 in pts:
        prob = scene.problem(phi=phi, mu1=mu1, mu2=mu2, Y=0.0)
        adv = ncopt.adversarial_loads(prob, vary=("M",))
        paradox = adv.multiple is not None or adv.no_solution is not None
        assert paradox == (abs(mu2 - mu1) > alpha), (mu1, mu2)
        assert adv.counts == ((0, 2) if paradox else (1,))
        for a in (adv.multiple, adv.no_solution):
            if a is not None:
                np.testing.assert_allclose(a.q, a.q[0] * np.ones(2), rtol=1e-12)  # q1 = q2
                phys = scene.problem(phi=phi, mu1=mu1, mu2=mu2, Y=0.0, M=a.loads["M"])
                assert ncopt.solve(phys).count == a.count


def test_rod_cusp_region_loads_with_three_solutions(rng):
    scene = ncopt.load_scene(KLEIN)
    prob = scene.problem(mu1=1.8, mu2=1.9)  # region 2 for phi = 0.6
    adv = ncopt.adversarial_loads(prob, vary=("Y", "M"))
    assert adv.counts == (1, 3) and adv.multiple.count == 3 and adv.no_solution is None
    check_against_enumeration(prob.lcp().M, adv, rng)


def test_affine_family_when_other_loads_are_fixed(rng):
    # Y = -1 fixed and M varies: q0 is not in span(D), the family is a line off the origin.
    scene = ncopt.load_scene(KLEIN)
    prob = scene.problem(mu1=3.5, mu2=0.2)
    adv = ncopt.adversarial_loads(prob, vary=("M",))
    sampled = {ncopt.solve(scene.problem(mu1=3.5, mu2=0.2, M=m)).count
               for m in np.linspace(-30, 30, 301)}
    assert sampled <= set(adv.counts)
    for a in (adv.multiple, adv.no_solution):
        q0, D = prob.load_family(("M",))
        member = q0 + D @ a.t
        assert member @ a.q > 0 and np.allclose(member / np.linalg.norm(member), a.q)
        phys = scene.problem(mu1=3.5, mu2=0.2, M=a.loads["M"])
        assert ncopt.solve(phys).count == a.count
    assert adv.verify()


def test_explicit_load_family_for_an_lcp(rng):
    M = np.asarray(CASES["b"][0], dtype=float)
    # the line through the cusp's wedge: only loads t (-1, -1) and their opposites
    fam = ncopt.LoadFamily(np.zeros(2), [[1.0], [1.0]])
    adv = ncopt.adversarial_loads(lcp(M), vary=fam)
    assert adv.counts == (1, 3) and adv.multiple.count == 3
    np.testing.assert_allclose(adv.multiple.q, -np.ones(2) / math.sqrt(2))
    # family= was an undocumented alias of vary=: it is gone, and refused
    with pytest.raises(TypeError, match="family"):
        ncopt.adversarial_loads(lcp(M), family=fam)
    # a family that misses the wedge
    off = ncopt.LoadFamily(np.zeros(2), [[1.0], [0.0]])
    assert ncopt.adversarial_loads(lcp(M), vary=off).multiple is None


def test_family_on_cone_boundaries_counts_distinct_solutions():
    # Two perpendicular folds, loads (t, 0): all four closed cones contain (1, 0), but
    # q2 = 0 forces z2 = w2 = 0, so the cones {} and {2} (and {1}, {1,2}) carry the same
    # solutions: 2 for t > 0, not 4.
    M = np.array([[-1.0, 0.0], [0.0, -1.0]])
    fam = ncopt.LoadFamily(np.zeros(2), [[1.0], [0.0]])
    adv = ncopt.adversarial_loads(lcp(M), vary=fam)
    assert adv.counts == (0, 2) and adv.multiple.count == 2
    assert independent_count(M, np.array([1.0, 0.0])) == 2
    assert independent_count(M, adv.multiple.q) == 2 and adv.verify()


def test_family_inside_a_singular_cone_span_is_reported_not_guessed():
    # M11 = M21 = 0: the singular cone {1} spans the q2 axis, and on the family (0, t)
    # every z1 >= 0 solves -- counts would not be constant on cells, so none are given.
    M = np.array([[0.0, 0.0], [0.0, 1.0]])
    adv = ncopt.adversarial_loads(lcp(M), vary=ncopt.LoadFamily(np.zeros(2), [[0.0], [1.0]]))
    assert adv.counts is None and adv.multiple is None and adv.no_solution is None
    assert "singular complementary cone" in adv.notes[0]
    assert ncopt.solve(ncopt.LCP(M, [0.0, 1.0])).count == math.inf


def test_large_families_use_the_milp_search_and_small_ones_the_cells():
    # issue 12.1: a 5-dimensional family used to raise ProblemError (max_dim); now the
    # mixed-integer search answers (tests/test_load_search.py checks it in depth)
    assert ncopt.adversarial_loads(lcp(4 * np.eye(6) + 1)).counts == (1,)
    adv = ncopt.adversarial_loads(lcp(-np.eye(5)))
    assert adv.multiple.search == "milp" and adv.multiple.count == 32 and adv.verify()
    fam = ncopt.LoadFamily(np.zeros(5), np.ones((5, 1)))  # a line through the 32-fold cone
    adv = ncopt.adversarial_loads(lcp(-np.eye(5)), vary=fam)
    assert adv.counts == (0, 32) and adv.multiple.count == 32 and adv.verify()
    assert adv.multiple.search == "cells" and adv.counts_exact


@pytest.mark.parametrize("kwargs, fragment", [
    (dict(vary=("Y",)), "only a ContactProblem has"),
    (dict(vary=ncopt.LoadFamily([0.0], [[1.0]])), "q0 must have 2 entries"),
    (dict(vary=ncopt.LoadFamily([0.0, 0.0], [[0.0], [0.0]])), "single load 0"),
])
def test_bad_families_name_the_argument(kwargs, fragment):
    with pytest.raises(ncopt.OptionError, match=fragment):
        ncopt.adversarial_loads(lcp(CASES["a"][0]), **kwargs)


def test_unknown_load_parameter_is_named():
    prob = ncopt.load_scene(KLEIN).problem()
    with pytest.raises(ncopt.OptionError, match="'Z'"):
        ncopt.adversarial_loads(prob, vary=("Z",))


def test_exact_load_is_what_was_solved():
    adv = ncopt.adversarial_loads(lcp(CASES["f"][0]))
    for a in (adv.multiple, adv.no_solution):
        assert all(isinstance(v, Fraction) for v in a.exact)
        np.testing.assert_allclose([float(v) for v in a.exact], a.q, rtol=1e-15)


# -- command line --------------------------------------------------------------------------
def test_cli_adversary_json_with_vary(capsys):
    assert main(["adversary", str(KLEIN), "--set", "mu1=3.5", "--set", "mu2=0.2",
                 "--vary", "Y,M", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["counts"] == [0, 2] and data["vary"] == ["Y", "M"]
    assert data["multiple"]["count"] == 2 and len(data["multiple"]["solutions"]) == 2
    assert set(data["multiple"]["loads"]) == {"Y", "M"}
    assert data["no_solution"]["certificate"]["verified"] is True
    assert len(data["no_solution"]["certificate"]["cones"]) == 4


def test_cli_adversary_text_y_zero(capsys):
    assert main(["adversary", str(KLEIN), "--set", "mu1=1.8", "--set", "mu2=1.9",
                 "--set", "Y=0", "--vary", "M"]) == 0
    out = capsys.readouterr().out
    assert "over loads varying M: solution counts {1}" in out
    assert "most solutions: no such load" in out and "no solution: no such load" in out


def test_cli_adversary_vary_on_data_file_is_an_error(capsys):
    assert main(["adversary", str(SICONOS / "lcp_trivial.dat"), "--vary", "Y"]) == 2
    assert "only a ContactProblem has" in capsys.readouterr().err
