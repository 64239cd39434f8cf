"""classify(): k = 1 folds, the k = 2 cases a-h of section 3, count spectra for k >= 3.

Every expected count below is checked against the geometry of the complementary cones
(derived in ncopt/analysis/singularities.py) and against exact enumeration at the witnesses; the
narrow-wedge tests have regions far too thin for random loads to hit.
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.analysis.cones import ConeSystem, arrangement
from ncopt.cli import main

KLEIN = PROBLEMS / "painleve_klein.py"


def lcp(M):
    M = np.asarray(M, dtype=float)
    return ncopt.LCP(M, np.zeros(M.shape[0]))


def sampled_counts(M, rng, n=300):
    k = len(M)
    return {ncopt.solve(ncopt.LCP(M, rng.normal(size=k))).count for _ in range(n)}


# -- k = 1 ---------------------------------------------------------------------------------
@pytest.mark.parametrize("a1, a2, kind, counts", [
    (1.0, 2.0, "regular", (1,)), (-1.0, -0.5, "regular", (1,)),
    (1.0, -2.0, "fold", (0, 2)), (-3.0, 0.5, "fold", (0, 2)),
])
def test_k1_fold_iff_A1_A2_negative(a1, a2, kind, counts):
    s = ncopt.classify(ncopt.DefiningMapping([[a1]], [[a2]], [1.0]))
    assert (s.kind, s.case, s.counts) == (kind, None, counts)
    assert s.degree == (1 if kind == "regular" else 0)
    assert s.verify()
    # a fold has two solutions on one side of the origin and none on the other
    for sec in s.sectors:
        B = float(sec.load[0]) * a1  # the load B* = B / A1, so B = a1 B*
        assert ncopt.solve(ncopt.DefiningMapping([[a1]], [[a2]], [B])).count == sec.count


def test_k1_lcp_fold_sectors():
    s = ncopt.classify(lcp([[-1.0]]))
    assert s.kind == "fold" and s.counts == (0, 2)
    assert {sec.start: sec.count for sec in s.sectors} == {"q > 0": 2, "q < 0": 0}


def test_k1_zero_coefficient_is_degenerate_with_a_continuum():
    s = ncopt.classify(lcp([[0.0]]))
    # index sets in reasons are 0-based, like every index
    assert s.kind == "degenerate" and "principal minor [0] = 0" in s.reason
    assert s.counts == (0, 1) and s.degree is None
    assert s.continuum_load is not None
    q = np.array([float(v) for v in s.continuum_load])
    assert ncopt.solve(ncopt.LCP([[0.0]], q)).count == math.inf
    assert s.verify()


def test_k1_singular_A1_is_degenerate():
    s = ncopt.classify(ncopt.DefiningMapping([[0.0]], [[1.0]], [1.0]))
    assert s.kind == "degenerate" and "A1 is singular" in s.reason and s.space == "B"
    assert s.counts == (0, 1)
    assert s.verify()


# -- k = 2: the eight cases ----------------------------------------------------------------
# (matrix, case, kind, counts, degree); signs: a11, a22, det, a12 (a21)
CASES = {
    "a": ([[1, -2], [-2, 1]], "fold", (0, 2), 0),  # +, +, -, a12 < 0
    "b": ([[1, 2], [2, 1]], "cusp", (1, 3), 1),  # +, +, -, a12 > 0
    "c": ([[-1, -1], [2, 1]], "fold", (0, 2), 0),  # -, +, +, a12 < 0 (a21 > 0)
    "d": ([[-1, 1], [-2, 1]], "cusp", (1, 3), 1),  # -, +, +, a12 > 0 (a21 < 0)
    "e": ([[-1, 1], [1, 1]], "fold", (0, 2), 0),  # -, +, -
    "f": ([[-1, 0.5], [0.5, -1]], "double_fold", (0, 2, 4), 0),  # -, -, +
    "g": ([[-1, -2], [-2, -1]], "fold", (0, 2), 0),  # -, -, -, a12 < 0 (the print: > 0)
    "h": ([[-1, 2], [2, -1]], "cusp", (1, 3), -1),  # -, -, -, a12 > 0
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_case_classified_with_exact_counts(case, rng):
    M, kind, counts, degree = CASES[case]
    s = ncopt.classify(lcp(M))
    assert (s.kind, s.case, s.counts, s.degree) == (kind, case, counts, degree)
    assert s.verify()  # every count is witnessed by exact enumeration
    assert sampled_counts(np.asarray(M, float), rng) <= set(counts)
    assert all(c % 2 == degree % 2 for c in counts)  # the parity of the degree


def test_case_a_fold_two_inside_the_obtuse_angle_of_s1_s2():
    s = ncopt.classify(lcp(CASES["a"][0]))
    by = {(sec.start, sec.end): sec.count for sec in s.sectors}
    assert by == {("e1'", "e2'"): 2, ("e2'", "s1"): 2, ("s1", "s2"): 0, ("s2", "e1'"): 2}


def test_case_b_cusp_three_between_s1_and_s2():
    s = ncopt.classify(lcp(CASES["b"][0]))
    assert {(sec.start, sec.end): sec.count for sec in s.sectors}[("s2", "s1")] == 3


def test_case_d_cusp_three_between_s1_and_e2():
    s = ncopt.classify(lcp(CASES["d"][0]))
    assert {(sec.start, sec.end): sec.count for sec in s.sectors}[("s1", "e2'")] == 3


def test_case_e_two_solutions_from_s2_to_e2_none_from_e2_to_s2():
    # The print's "outside the angle formed by s1 and e2'" is s2: the zero region is the
    # angle from e2' to s2 in the positive direction.
    for M in (CASES["e"][0], [[-1, 0.5], [-1, 1]]):  # subcases a21 > 0 and a21 < 0
        s = ncopt.classify(lcp(M))
        assert s.case == "e"
        zero = [sec for sec in s.sectors if sec.count == 0]
        assert [(sec.start, sec.end) for sec in zero] == [("e2'", "s2")]


def test_case_f_double_fold_all_four_off_diagonal_sign_patterns():
    for b, c in itertools.product((0.5, -0.5), repeat=2):
        s = ncopt.classify(lcp([[-1, b], [c, -1]]))
        assert (s.case, s.kind, s.counts) == ("f", "double_fold", (0, 2, 4))


def test_case_f_with_zero_off_diagonal_is_two_perpendicular_folds():
    # s1 = e1', s2 = e2': a product of two k = 1 folds, no two-solution region.
    s = ncopt.classify(lcp([[-1.0, 0.0], [0.0, -2.0]]))
    assert (s.case, s.kind, s.counts, s.degree) == ("f", "double_fold", (0, 4), 0)
    assert s.verify()


def test_case_g_needs_a12_negative_the_print_is_wrong():
    # With a11, a22 < 0 and det < 0, a12 a21 > a11 a22 > 0: a12 > 0 forces a21 > 0 (case
    # h), so the printed "a12* > 0 (consequently a21* < 0)" of case g cannot hold.  The
    # geometry "s1, s2 in L1', two solutions in the first quadrant" is a12 < 0.
    s = ncopt.classify(lcp(CASES["g"][0]))
    assert s.case == "g" and s.counts == (0, 2)
    two = {(sec.start, sec.end) for sec in s.sectors if sec.count == 2}
    assert two == {("e1'", "s2"), ("s2", "s1"), ("s1", "e2'")}  # the first quadrant
    for v in (s.rays["s1"], s.rays["s2"]):
        assert v[0] > 0 and v[1] > 0
    h = ncopt.classify(lcp(CASES["h"][0]))
    assert h.case == "h" and h.counts == (1, 3)
    assert {(sec.start, sec.end) for sec in h.sectors if sec.count == 3} == {("e1'", "e2'")}


@pytest.mark.parametrize("case", ["c", "d", "e"])
def test_remark_1_renumbering_gives_the_same_case(case):
    # a22 < 0 < a11: the same case with a12 and a21 interchanged (renumber q1, q2).
    M = np.asarray(CASES[case][0], dtype=float)
    P = np.array([[0.0, 1.0], [1.0, 0.0]])
    s = ncopt.classify(lcp(P @ M @ P))
    assert s.matrix[0][0] > 0 > s.matrix[1][1]
    assert (s.case, s.kind, s.counts) == (case, CASES[case][1], CASES[case][2])


def test_case_table_covers_every_sign_pattern(rng):
    for _ in range(400):
        M = rng.integers(-4, 5, size=(2, 2)).astype(float)
        s = ncopt.classify(lcp(M))
        det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
        if M[0, 0] == 0 or M[1, 1] == 0 or det == 0:
            assert s.kind == "degenerate"
        elif M[0, 0] > 0 and M[1, 1] > 0 and det > 0:
            assert s.kind == "regular" and s.counts == (1,)
        else:
            assert ncopt.analysis.singularities.CASES[s.case] == s.kind
            double = (0, 4) if M[0, 1] == M[1, 0] == 0 else (0, 2, 4)
            assert s.counts == {"fold": (0, 2), "cusp": (1, 3), "double_fold": double}[s.kind]


# -- narrow wedges -------------------------------------------------------------------------
@pytest.mark.parametrize("eps", [1e-6, 1e-12, 2.0 ** -45])
def test_narrow_wedge_cusp_case_b(eps, rng):
    # s1 = -(1, 1 + eps), s2 = -(1 + eps, 1): the 3-solution wedge has angle ~ eps/2.
    M = np.array([[1.0, 1.0 + eps], [1.0 + eps, 1.0]])
    s = ncopt.classify(lcp(M))
    assert (s.case, s.counts) == ("b", (1, 3))
    assert s.verify()
    assert sampled_counts(M, rng, 200) == {1}  # random loads never see the wedge


@pytest.mark.parametrize("eps", [1e-9, 2.0 ** -40])
def test_narrow_wedge_double_fold_case_f(eps):
    # s1 = (1, 1 - eps), s2 = (1 - eps, 1): the 4-solution wedge between them is thin.
    M = np.array([[-1.0, -(1.0 - eps)], [-(1.0 - eps), -1.0]])
    s = ncopt.classify(lcp(M))
    assert (s.case, s.counts) == ("f", (0, 2, 4))
    assert s.verify()


def test_narrow_wedge_cusp_case_d_s1_almost_along_e2():
    M = np.array([[-1e-10, 1.0], [-1.0, 1.0]])
    s = ncopt.classify(lcp(M))
    assert (s.case, s.counts) == ("d", (1, 3)) and s.verify()


# -- degenerate k = 2 ----------------------------------------------------------------------
def test_zero_minor_is_degenerate_with_reason_and_continuum():
    M = [[0.0, 1.0], [1.0, 1.0]]
    s = ncopt.classify(lcp(M))
    assert s.kind == "degenerate" and s.case is None and s.degree is None
    assert "principal minor [0] = 0" in s.reason
    q = np.array([float(v) for v in s.continuum_load])
    assert ncopt.solve(ncopt.LCP(M, q)).count == math.inf
    assert s.verify()


def test_singular_matrix_is_degenerate():
    s = ncopt.classify(lcp([[-1.0, -1.0], [1.0, 1.0]]))
    assert s.kind == "degenerate" and "principal minor [0, 1] = 0" in s.reason
    assert s.counts == (0, 2)


def _klein_singular_A1():
    # (2.5) with b = h = 1, k^2 = 1/4, mu1 = 2.5, mu2 = 0.5: 2b + h (mu2 - mu1) = 0 exactly.
    b = h = 1.0
    k2, mu1, mu2 = 0.25, 2.5, 0.5
    G = [[1 + b * b / k2, -1 + b * b / k2], [-1 + b * b / k2, 1 + b * b / k2]]
    H = [[-mu1 * b * h / k2, mu2 * b * h / k2], [-mu1 * b * h / k2, mu2 * b * h / k2]]
    return ncopt.ContactProblem.from_matrices(G, H, [1.0, -2.0], "bilateral")


def test_painleve_klein_singular_A1_is_degenerate():
    prob = _klein_singular_A1()
    s = ncopt.classify(prob)
    assert s.kind == "degenerate" and s.space == "B" and "A1 is singular" in s.reason
    assert s.matrix is None and s.counts == (0, 1, 2)
    dm = prob.mapping()
    B = np.array([float(v) for v in s.continuum_load])
    assert ncopt.solve(ncopt.DefiningMapping(dm.A1, dm.A2, B)).count == math.inf
    assert s.verify()


# -- Painleve-Klein, classical (both bilateral): section 3's example ----------------------
@pytest.mark.parametrize("phi", [0.6, 1.1])
def test_painleve_klein_three_regions_in_the_mu_plane(phi):
    scene = ncopt.load_scene(KLEIN)
    alpha = 2.0 / math.tan(phi)  # 2 cot(phi)
    seen = set()
    for mu1, mu2 in itertools.product(np.linspace(0.05, 3 * alpha + 1, 13), repeat=2):
        s_, d_ = mu1 + mu2 - alpha, abs(mu2 - mu1) - alpha
        if min(abs(s_), abs(d_)) < 1e-6:
            continue
        sing = ncopt.classify(scene.problem(phi=phi, mu1=mu1, mu2=mu2))
        a11, a22, det = (float(sing.minors[a]) for a in ((0,), (1,), (0, 1)))
        assert (a11 * a22 < 0) == (mu1 + mu2 > alpha)  # section 3: (2.9) reversed
        assert (det < 0) == (abs(mu2 - mu1) > alpha)  # (2.10) in absolute value
        if mu1 + mu2 < alpha:
            region = "P"
            assert (sing.kind, sing.counts) == ("regular", (1,))
        elif abs(mu2 - mu1) > alpha:  # regions 1 and 3: folds, case e
            region = "fold"
            assert (sing.kind, sing.case, sing.counts) == ("fold", "e", (0, 2))
            assert (a11 < 0 < a22) == (mu1 > mu2)  # mu2 > mu1: Remark 1's renumbering
        else:  # region 2: the cusp, case d (Remark 1: a22 < 0 < a11, a21 = kappa mu1 > 0)
            region = "cusp"
            assert (sing.kind, sing.case, sing.counts) == ("cusp", "d", (1, 3))
            assert a22 < 0 < a11 and sing.matrix[1][0] > 0
        seen.add((region, mu1 > mu2))
    assert {r for r, _ in seen} == {"P", "fold", "cusp"}
    assert ("fold", True) in seen and ("fold", False) in seen  # both outer regions


# -- k >= 3 --------------------------------------------------------------------------------
def _blocks(*Ms):
    k = sum(len(m) for m in Ms)
    out = np.zeros((k, k))
    i = 0
    for m in Ms:
        m = np.asarray(m, dtype=float)
        out[i:i + len(m), i:i + len(m)] = m
        i += len(m)
    return out


@pytest.mark.parametrize("blocks, counts", [
    ((CASES["b"][0], [[-1.0]]), (0, 2, 6)),  # cusp x fold
    ((CASES["b"][0], [[2.0]]), (1, 3)),
    (([[-1.0]], [[-1.0]], [[-1.0]]), (0, 8)),
    ((CASES["b"][0], CASES["b"][0]), (1, 3, 9)),
    ((CASES["b"][0], CASES["f"][0]), (0, 2, 4, 6, 12)),
    ((CASES["f"][0], CASES["f"][0]), (0, 4, 8, 16)),
])
def test_block_diagonal_counts_are_products(blocks, counts):
    # Decoupled blocks: the solution sets multiply.  A very degenerate arrangement
    # (many hyperplanes through each line), so it exercises the recursion.
    s = ncopt.classify(lcp(_blocks(*blocks)))
    assert (s.kind, s.counts) == ("singular", counts)
    assert s.verify()


def test_k3_random_spectra_contain_every_sampled_count(rng):
    found_rare = False
    for _ in range(12):
        M = rng.normal(size=(3, 3))
        s = ncopt.classify(lcp(M))
        seen = sampled_counts(M, rng, 150)
        assert seen <= set(s.counts) and s.verify()
        assert all(c % 2 == s.degree % 2 for c in s.counts)
        found_rare |= bool(set(s.counts) - seen)
    assert found_rare  # exact enumeration finds regions that sampling misses


def test_k3_degenerate_matrices(rng):
    for M in (np.diag([0.0, -1.0, 1.0]), [[0, 1, 0], [1, 0, 1], [0, 1, -1]],
              [[-1, 1, 0], [-1, 1, 0], [0, 0, -1]]):
        M = np.asarray(M, dtype=float)
        s = ncopt.classify(lcp(M))
        assert s.kind == "degenerate" and s.reason
        assert sampled_counts(M, rng, 150) <= set(s.counts) and s.verify()
        assert ncopt.solve(ncopt.LCP(M, [float(v) for v in s.continuum_load])).count == math.inf


def test_k4_random_spectrum(rng):
    M = rng.normal(size=(4, 4))
    s = ncopt.classify(lcp(M))
    assert s.kind in ("singular", "regular")
    assert sampled_counts(M, rng, 200) <= set(s.counts) and s.verify()


def test_invariance_under_permutation_and_positive_scaling(rng):
    for _ in range(5):
        M = rng.normal(size=(3, 3))
        P = np.eye(3)[rng.permutation(3)]
        D1, D2 = np.diag(rng.uniform(0.5, 2, 3)), np.diag(rng.uniform(0.5, 2, 3))
        base = ncopt.classify(lcp(M))
        assert ncopt.classify(lcp(P @ M @ P.T)).counts == base.counts
        assert ncopt.classify(lcp(D1 @ M @ D2)).counts == base.counts


def test_general_arrangement_agrees_with_sectors_for_k2(rng):
    # Two independent exact methods: sectors between rays vs cells of the arrangement.
    for _ in range(200):
        M = rng.integers(-3, 4, size=(2, 2)).astype(float)
        cs = ConeSystem(lcp(M))
        cells = {c.count for c in arrangement(cs).cells}
        assert tuple(sorted(cells)) == ncopt.classify(lcp(M)).counts


def test_beyond_max_k_counts_are_none_with_reason():
    M = -np.eye(5)
    s = ncopt.classify(lcp(M))
    assert s.kind == "singular" and s.counts is None and "max_k" in s.reason
    assert ncopt.classify(lcp(M), max_k=5).counts == (0, 32)


def test_p_matrix_is_regular_for_any_k():
    M = 4 * np.eye(6) + np.ones((6, 6))
    s = ncopt.classify(lcp(M))
    assert (s.kind, s.counts, s.degree) == ("regular", (1,), 1)


@pytest.mark.parametrize("bad, fragment", [
    (dict(max_k=0), "max_k must be at least 1"),
    (dict(max_k=2.5), "max_k must be an integer"),
])
def test_bad_options_name_the_argument(bad, fragment):
    with pytest.raises(ncopt.OptionError, match=fragment):
        ncopt.classify(lcp([[1.0]]), **bad)


def test_bad_object_and_too_many_pairs():
    with pytest.raises(ncopt.ProblemError, match="obj must be"):
        ncopt.classify([[1.0]])
    with pytest.raises(ncopt.ProblemError, match="supports k <= 16"):
        ncopt.classify(lcp(np.eye(17)))


def test_frictionless_problem_is_regular():
    prob = ncopt.load_scene(KLEIN).problem(mu1=0.0, mu2=0.0)
    s = ncopt.classify(prob)
    assert s.kind == "regular" and s.k == 0


# -- command line --------------------------------------------------------------------------
def test_cli_classify_text(capsys):
    assert main(["classify", str(KLEIN), "--set", "mu1=1.8", "--set", "mu2=1.9"]) == 0
    out = capsys.readouterr().out
    assert "cusp; case d; solution counts {1, 3}; degree 1" in out
    assert "a11* = " in out and "3 solutions" in out


def test_cli_classify_json(capsys):
    assert main(["classify", str(KLEIN), "--set", "mu1=3.5", "--set", "mu2=0.2",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["kind"], data["case"], data["counts"], data["degree"]) == ("fold", "e", [0, 2], 0)
    assert set(data["witnesses"]) == {"0", "2"} and len(data["sectors"]) == 4


def test_cli_classify_degenerate_json(capsys):
    from conftest import SICONOS

    assert main(["classify", str(SICONOS / "lcp_CPS_1.dat"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["kind"] == "degenerate" and data["reason"] and data["continuum_load"]
