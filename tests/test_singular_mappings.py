"""Defining mappings (2.3) ``A1 x - A2 y = B`` that used to be refused although their
analysis is well defined: a load ``B* = A1^-1 B`` beyond the float range, and mappings
whose every complementary basis is singular.

Every expected answer is derived by hand in the test's docstring and, where a count is
claimed, re-counted by the independent exact brute force of
``tests/test_audit_singularities.py`` (which knows no ncopt code).
"""

from __future__ import annotations

import math
from fractions import Fraction as F

import numpy as np
import pytest
from test_audit_singularities import brute_count

import ncopt
from ncopt.errors import FloatRangeError

T = 2.0 ** -600


def _mapping_brute_count(A1, A2, B):
    """Solutions of ``A1 x - A2 y = B`` (x, y >= 0 complementary), exactly, by the
    brute force on the LCP ``x = A1^-1 A2 y + A1^-1 B`` -- for an invertible A1 only."""
    A1 = [[F(v) for v in r] for r in A1]
    det = A1[0][0] * A1[1][1] - A1[0][1] * A1[1][0]
    inv = [[A1[1][1] / det, -A1[0][1] / det], [-A1[1][0] / det, A1[0][0] / det]]
    M = [[sum(inv[i][t] * F(A2[t][j]) for t in range(2)) for j in range(2)] for i in range(2)]
    q = [sum(inv[i][t] * F(B[t]) for t in range(2)) for i in range(2)]
    return brute_count(M, q)


# -- 1. B* = A1^-1 B beyond the float range --------------------------------------------------
A1_BIG = [[T, 0.0], [0.0, 1.0]]
A2_BIG = [[-T, T / 2], [0.3, 2.0]]
B_BIG = [2.0 ** 600, 1.0]


def test_classify_certify_adversary_answer_a_mapping_whose_B_star_overflows():
    """A1 = diag(2^-600, 1), A2 = [[-2^-600, 2^-601], [0.3, 2]], B = (2^600, 1).

    A* = A1^-1 A2 = [[-1, 1/2], [0.3, 2]] (row 0 divided by 2^-600, exactly), so a11 =
    -1 < 0 < a22 = 2 and det A* = -2 - 0.15 = -2.15 < 0: case e, a fold, counts (0, 2),
    degree 0 -- a property of A1 and A2 only.  B* = (2^1200, 1) is beyond the float
    range; classify, certify and adversarial_loads refused the mapping ("rescale the
    problem's units").  They must give the answers of the LCP (A*, 0): the same kind,
    case, counts, exact witnesses and loads, and certify's failing minor [0] = -1 with
    a witness whose two solutions are true ones (verify)."""
    dm = ncopt.DefiningMapping(A1_BIG, A2_BIG, B_BIG)
    ref = ncopt.LCP([[-1.0, 0.5], [0.3, 2.0]], [0.0, 0.0])
    s, r = ncopt.classify(dm), ncopt.classify(ref)
    assert (s.kind, s.case, s.counts, s.degree) == ("fold", "e", (0, 2), 0)
    assert (r.kind, r.case, r.counts) == (s.kind, s.case, s.counts)
    assert dict(s.witnesses) == dict(r.witnesses) and s.verify()
    M = [[F(-1), F(1, 2)], [F(0.3), F(2)]]
    for count, load in s.witnesses.items():
        assert brute_count(M, load) == count
    c = ncopt.certify(dm)
    assert c.is_p is False and c.witness.index_set == (0,) and c.witness.minor == -1
    assert c.verify()
    a, b = ncopt.adversarial_loads(dm), ncopt.adversarial_loads(ref)
    assert a.counts == b.counts == (0, 2)
    assert a.multiple.exact == b.multiple.exact and a.multiple.count == 2
    assert a.no_solution.exact == b.no_solution.exact and a.no_solution.certificate.verify()
    assert brute_count(M, a.multiple.exact) == 2 and brute_count(M, a.no_solution.exact) == 0


def test_solve_of_an_overflowing_B_star_names_what_overflowed_and_why():
    """solve needs the LCP (3.2) in floats, and B*_0 = 2^600 / 2^-600 = 2^1200 is not a
    float: it must refuse, naming B* = A1^-1 B, the entry, its size and the remedy (B
    scaled by a power of two scales every solution by it, exactly) -- and a B scaled by
    2^-200 then has exactly the brute-force count of the exact problem."""
    dm = ncopt.DefiningMapping(A1_BIG, A2_BIG, B_BIG)
    with pytest.raises(FloatRangeError, match=r"B\* = A1\^-1 B .*entry 0 of about 2\^1200") \
            as err:
        ncopt.solve(dm)
    assert err.value.part == "load" and isinstance(err.value, ncopt.ProblemError)
    assert "multiply B by 2^-200" in str(err.value)
    scaled = ncopt.solve(dm.with_B([2.0 ** 400, 2.0 ** -200]))
    assert scaled.complete
    assert scaled.count == _mapping_brute_count(A1_BIG, A2_BIG, B_BIG)


def test_an_overflowing_A_star_is_refused_by_name():
    """A1 = (2^-1070), A2 = (2^100): A* = 2^1170 has no float, so no LCP form exists
    for any method: the error names A* = A1^-1 A2, entry (0, 0), 2^1170, and how to
    rescale (A2 by 2^-170 or less keeps every minor's sign)."""
    dm = ncopt.DefiningMapping([[2.0 ** -1070]], [[2.0 ** 100]], [1.0])
    for f in (ncopt.classify, ncopt.certify, ncopt.solve):
        with pytest.raises(FloatRangeError,
                           match=r"A\* = A1\^-1 A2 .*entry \(0, 0\) of about 2\^1170.*"
                                 r"multiply A2 by 2\^-170") as err:
            f(dm)
        assert err.value.part == "matrix"


# -- 2. every complementary basis singular ---------------------------------------------------
def _check_all(dm, *, kind_counts, continuum, solve_counts):
    """classify, certify, adversarial_loads and solve of one mapping against the hand
    derivation: ``kind_counts`` the generic counts, ``continuum`` the continuum load,
    ``solve_counts`` {B: count}."""
    s = ncopt.classify(dm)
    assert (s.kind, s.counts, s.degree, s.space) == ("degenerate", kind_counts, None, "B")
    assert s.continuum_load == continuum and s.verify()
    c = ncopt.certify(dm)
    assert c.is_p is False and c.method.value == "singular_a1" and c.verify()
    adv = ncopt.adversarial_loads(dm)
    assert adv.counts == kind_counts and adv.verify()
    assert adv.continuum_load == continuum
    for B, count in solve_counts.items():
        sols = ncopt.solve(dm.with_B(list(B)))
        assert sols.complete and sols.count == count, (B, sols.count)
        for sol in sols:
            assert dm.with_B(list(B)).residual(sol.x, sol.y) == 0
    return s, adv


def test_k1_A1_zero():
    """k = 1, A1 = 0, A2 = 1: ``-y = B`` (A1 singular, the basis -A2 = -1 is not).
    B < 0: y = -B, x = 0, one solution; B > 0: none; B = 0: y = 0 and any x >= 0, a
    continuum.  Generic counts (0, 1); the singular cone is {0} (generator A1 e1 = 0),
    so the continuum load is 0; the deepest unit no-solution load is B = 1, at distance
    1 from the cone (-inf, 0]."""
    dm = ncopt.DefiningMapping([[0.0]], [[1.0]], [1.0])
    _, adv = _check_all(dm, kind_counts=(0, 1), continuum=(0,),
                        solve_counts={(-1.0,): 1, (1.0,): 0, (0.0,): math.inf})
    assert adv.no_solution.exact == (1,) and adv.no_solution.margin <= 1
    assert adv.no_solution.margin > 1 - 1e-12 and adv.multiple is None


@pytest.mark.parametrize("k", [1, 2])
def test_A1_and_A2_zero(k):
    """A1 = A2 = 0 (k = 1 and k = 2 blocks): ``0 = B``.  B != 0 has no solution; B = 0
    is solved by every complementary (x, y): a continuum.  Every cone is {0}: generic
    counts (0,), continuum load 0; every unit load has none, at distance 1 from {0};
    no load has a finite number >= 2 of solutions.  Every basis is singular, so no
    LCP form exists: solve used to refuse, classify and adversarial_loads too."""
    dm = ncopt.DefiningMapping(np.zeros((k, k)), np.zeros((k, k)), np.ones(k))
    s, adv = _check_all(dm, kind_counts=(0,), continuum=(0,) * k,
                        solve_counts={(1.0,) * k: 0, (0.0,) * k: math.inf})
    assert "every complementary basis is singular" in s.reason
    assert adv.multiple is None and 1 - 1e-12 < adv.no_solution.margin <= 1


def test_k2_all_bases_singular_with_a_unique_solution_at_zero():
    """A1 = [[1, 1], [1, 1]], A2 = -A1: ``x1 + x2 + y1 + y2 = B1 = B2``.  Every
    generator is (1, 1), so every 2 x 2 complementary matrix is singular though A1, A2
    are not zero.  B = 0: all terms are >= 0, so x = y = 0 is the only solution (count
    1, a finite count with no LCP form); B = (1, 1): x1 + x2 = 1 (y = 0) is a continuum;
    B = (1, 0) or (-1, -1): none.  Generic counts (0,) (every cone lies on the ray of
    (1, 1)); continuum load B_a 1 = 2 (1, 1), scaled (1, 1).  No unit load outside the
    ray is nearer than 1 to it."""
    A = [[1.0, 1.0], [1.0, 1.0]]
    dm = ncopt.DefiningMapping(A, -np.array(A), [1.0, 1.0])
    _, adv = _check_all(dm, kind_counts=(0,), continuum=(1, 1),
                        solve_counts={(0.0, 0.0): 1, (1.0, 1.0): math.inf, (1.0, 0.0): 0,
                                      (-1.0, -1.0): 0})
    assert 1 - 1e-12 < adv.no_solution.margin <= 1
    only = ncopt.solve(dm.with_B([0.0, 0.0]))
    assert only.solutions[0].exact == (0, 0) and only.solutions[0].exact_w == (0, 0)


def test_k2_equal_rank_one_blocks():
    """A1 = A2 = [[1, 1], [1, 1]]: ``x1 + x2 - y1 - y2 = B1 = B2``.  Generators (1, 1)
    and (-1, -1): every complementary matrix singular, cones on the line of (1, 1).
    B = (1, 1): x = (t, 1 - t), y = 0, a continuum; B = 0: x1 = y2 = t, a continuum;
    B = (1, 0): none.  Generic counts (0,); the continuum load of the basis with no
    swap is (1, 1)."""
    A = [[1.0, 1.0], [1.0, 1.0]]
    _check_all(ncopt.DefiningMapping(A, A, [1.0, 1.0]), kind_counts=(0,), continuum=(1, 1),
               solve_counts={(1.0, 1.0): math.inf, (0.0, 0.0): math.inf, (1.0, 0.0): 0})


@pytest.mark.parametrize("max_k", [4, 2])
def test_k3_all_bases_singular_by_cells_and_by_bounds(max_k):
    """A1 = ones(3, 3), A2 = -A1: ``x1 + x2 + x3 + y1 + y2 + y3 = B1 = B2 = B3``, every
    generator (1, 1, 1), every basis singular.  No cone is full-dimensional, so a
    generic load has no solution: counts (0,) -- from the cells (max_k = 4), and from
    the bounds (max_k = 2), where the proven upper bound is 0 (no nonsingular cone) and
    a sampled load has 0, which leaves no other count (the bounds used to stop at
    "counts not computed").  Continuum load (1, 1, 1): x = (t, 1 - t, 0) at B = 3 (1,
    1, 1) scaled."""
    A = np.ones((3, 3))
    dm = ncopt.DefiningMapping(A, -A, np.ones(3))
    s = ncopt.classify(dm, max_k=max_k)
    assert (s.kind, s.counts, s.counts_exact, s.count_upper) == ("degenerate", (0,), True, 0)
    assert s.continuum_load == (1, 1, 1) and s.verify()
    assert ncopt.solve(dm.with_B([1.0, 1.0, 1.0])).count == math.inf
    assert ncopt.solve(dm.with_B([1.0, 1.0, 0.0])).count == 0


def test_all_singular_solve_refuses_methods_that_need_an_lcp():
    """Only the support-by-support enumeration applies; an explicit LCP method is an
    OptionError naming the method and why (no LCP form in any basis)."""
    dm = ncopt.DefiningMapping(np.zeros((1, 1)), np.zeros((1, 1)), [1.0])
    with pytest.raises(ncopt.OptionError, match=r"method 'lemke' needs an LCP form.*every "
                                                "complementary basis"):
        ncopt.solve(dm, method="lemke")
    assert ncopt.solve(dm, method="enumerate").count == 0


# -- the sweeps ------------------------------------------------------------------------------
def _tiny_bilateral_scene():
    """One bilateral contact given in contact space, ``0 = g N + h |N| + c`` with N = x -
    y, |N| = x + y: ``(g + h) x + (h - g) y = -c`` (up to the scene's positive units)."""
    P = ncopt.Parameters({"c": 1.0, "g": 1.0, "h": 0.0})
    return ncopt.Scene.from_contact_space(name="tiny", parameters=P, G=P["g"], H=P["h"],
                                          c=P["c"], kinds=["bilateral"])


def test_sweep_points_whose_B_star_overflows_are_undecided_not_an_error():
    """g = 2^-600, h = -2^-601, c = +-2^600: A1 and A2 are g + h = 2^-601 and g - h = 3
    2^-601 up to one common factor, so A* = 3 > 0 (a P-matrix: regular, one solution
    for every load), while B* = -c / (g + h) is about 2^1201, beyond the float range.
    classify and certify sweeps answer from A*; the solve sweep cannot pose the LCP at
    these points and used to stop with the error: each point's count is now undecided
    (NaN, not complete), as the per-point solve refuses by name."""
    from ncopt.studies.sweeps import sweep

    scene = _tiny_bilateral_scene()
    fixed = {"g": T, "h": -T / 2}
    grid = {"c": [2.0 ** 600, -2.0 ** 600]}
    prob = scene.problem(c=2.0 ** 600, **fixed)
    assert ncopt.classify(prob).kind == "regular" and ncopt.certify(prob).is_p is True
    with pytest.raises(FloatRangeError, match=r"B\* = A1\^-1 B"):
        ncopt.solve(prob)
    kinds = sweep(scene, grid=grid, fixed=fixed, what="classify")["kind"].values
    assert list(kinds) == ["regular", "regular"]
    assert list(sweep(scene, grid=grid, fixed=fixed, what="certify")["is_p"].values) == [1, 1]
    with np.errstate(all="ignore"):  # the batched float q overflows: that flags the points
        got = sweep(scene, grid=grid, fixed=fixed, what="solve")
    assert np.isnan(got["count"].values).all() and not got["complete"].values.any()


def test_verify_of_a_singular_A1_classification_at_2_to_minus_1070():
    """The classification of test_singular_A1_classification_does_not_depend_on_the_data_scale
    (A1 = 2^-1070 [[1, 0], [1, 0]], A2 = 2^-1060 [[1, 1], [-1, -2]]) re-counts its
    witnesses and continuum load, loads B of max-norm 1: solved as they are, their pivoted
    LCP load Bs^-1 B is about 2^1068 and verify raised.  Counts do not change with a
    positive factor, so verify solves them at 2^e B, e the size of the data."""
    A1 = np.array([[1.0, 0.0], [1.0, 0.0]]) * 2.0 ** -1070
    A2 = np.array([[1.0, 1.0], [-1.0, -2.0]]) * 2.0 ** -1060
    s = ncopt.classify(ncopt.DefiningMapping(A1, A2, [2.0 ** -1070, 0.0]))
    assert s.kind == "degenerate" and s.counts == (0, 1) and s.verify()


def test_cone_system_solves_an_exact_B_plane_load_not_its_rounding():
    """In the B-plane (A1 singular) a load of 1/3 was solved at its float rounding; the
    problem solved must carry B = (1/3, 0) exactly (A1 = [[1, 0], [1, 0]], A2 = [[1, 1],
    [-1, -2]])."""
    from ncopt.analysis.cones import ConeSystem

    dm = ncopt.DefiningMapping([[1.0, 0.0], [1.0, 0.0]], [[1.0, 1.0], [-1.0, -2.0]], [1.0, 0])
    sols = ConeSystem(dm).solve_at(np.array([1 / 3, 0.0]), exact=(F(1, 3), F(0)))
    assert [F(int(v.p), int(v.q)) for v in sols.problem.exact.B] == [F(1, 3), 0]


def test_sweep_solve_never_counts_a_point_whose_float_load_overflowed():
    """Two bilateral contacts in contact space, G = 1.5 t U, H = -0.5 t U, U = [[1, 1],
    [0, 1]], c = (c, c): A1 and A2 are G + H = t U and G - H = 2 t U up to one common
    factor, so A* = 2 I, a P-matrix: exactly one solution for every load (Proposition 1).
    At t = 1e-20, c = 1e300, B* = A1^-1 B is (1/t) [[1, -1], [0, 1]] B: entry 0 is
    exactly 0 but inf - inf = NaN in floats, entry 1 about 1e320.  The batched float
    count read the NaN as "no feasible basis" and reported 0 solutions, complete -- a
    false proof.  Such a point goes to the exact per-point solve, which refuses by name:
    NaN, not complete.  c = 1 keeps its batched count 1."""
    import casadi as ca

    from ncopt.studies.sweeps import sweep

    P = ncopt.Parameters({"c": 1.0, "t": 1.0})
    t, c = P["t"], P["c"]
    U = ca.vertcat(ca.horzcat(t, t), ca.horzcat(0, t))
    scene = ncopt.Scene.from_contact_space(name="two", parameters=P, G=1.5 * U, H=-0.5 * U,
                                           c=ca.vertcat(c, c), kinds=["bilateral"] * 2)
    assert ncopt.classify(scene.problem(t=1e-20, c=1e300)).kind == "regular"
    with np.errstate(all="ignore"):
        got = sweep(scene, grid={"c": [1.0, 1e300]}, fixed={"t": 1e-20}, what="solve")
    assert got["count"].values[0] == 1 and got["complete"].values[0]
    assert np.isnan(got["count"].values[1]) and not got["complete"].values[1]
