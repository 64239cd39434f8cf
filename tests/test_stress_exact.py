"""Stress: exact enumeration, Lemke and the MPCC are exact on the whole float range.

The solution set of ``w = M z + q`` is invariant under positive scaling: ``2^e (M, q)``
has the same solutions z (w scales by 2^e), and ``(D1 M D2, D1 q)`` has the solutions
``D2^-1 z``.  With power-of-two factors the scaled data are exactly representable, so
each method must give the *same exact answer* on every scaling -- subnormals (down to
2^-1074) and values near the float maximum included -- checked here against the exact
brute force and against the answer at scale 1.  Lemke and the MPCC equilibrate by
powers of two with a first row step that is exactly covariant under uniform scaling,
so they see identical floats at every scale: their (deterministic) answers must be
*identical*, not merely correct.

Then the near-singular family (a singular 2x2 minor moved by one ulp), mixed magnitudes
1e+-150, and every reproducer of issue 9 for these methods, by name.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction

import numpy as np
import pytest
from conftest import (
    check_method_contract,
    exact_solution_set,
    mixed_magnitude_lcp,
    one_ulp_from_singular,
    random_integer_lcp,
    scaled_lcp,
    solution_set,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ncopt

MINE = ("enumerate", "lemke", "mpcc")
#: the hypothesis families run IPOPT many times: slow for mpcc
MINE_SLOW_MPCC = ["enumerate", "lemke", pytest.param("mpcc", marks=pytest.mark.slow)]
OPTIONS = {"enumerate": {}, "lemke": {}, "mpcc": {"starts": 3, "seed": 1}}
_FEW = settings(max_examples=25, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])


def _answer(sols):
    """What must not change: status, completeness, the exact solution set."""
    return (sols.status, sols.complete,
            math.inf if sols.count == math.inf else frozenset(solution_set(sols)))


# -- the whole float range ---------------------------------------------------------------
@pytest.mark.parametrize("method", MINE_SLOW_MPCC)
@_FEW
@given(seed=st.integers(0, 400), e=st.integers(-1074, 1021))
def test_uniform_power_of_two_scaling_gives_the_identical_answer(method, seed, e):
    # integer entries in [-2, 2] times 2^e are exact for e in [-1074, 1021]
    base = random_integer_lcp(seed, max_k=4)
    lcp = scaled_lcp(base, np.full(base.k, e), np.zeros(base.k, int))
    assert np.array_equal(np.ldexp(base.M, e), lcp.M) and np.array_equal(np.ldexp(base.q, e),
                                                                         lcp.q)
    sols = check_method_contract(lcp, method, **OPTIONS[method])
    # same z at every scale (w scales by 2^e): the identical exact answer
    assert _answer(sols) == _answer(ncopt.solve(base, method=method, **OPTIONS[method]))


@pytest.mark.parametrize("method", MINE_SLOW_MPCC)
@_FEW
@given(seed=st.integers(0, 400), data=st.data())
def test_row_and_column_power_of_two_scalings_map_the_solutions(method, seed, data):
    base = random_integer_lcp(seed, max_k=4)
    k = base.k
    shift = data.draw(st.sampled_from([-1070, -700, -300, 0, 300, 700, 1015]), label="shift")
    lo, hi = max(-1072 - shift, -400) // 2, min(1019 - shift, 400) // 2
    rows = np.array(data.draw(st.lists(st.integers(lo, hi), min_size=k, max_size=k)))
    cols = np.array(data.draw(st.lists(st.integers(lo, hi), min_size=k, max_size=k)))
    lcp = scaled_lcp(base, rows + shift, cols)
    assert np.array_equal(np.ldexp(base.M, np.add.outer(rows + shift, cols)), lcp.M)
    sols = check_method_contract(lcp, method, **OPTIONS[method])
    # (D1 M D2, D1 q) has the solutions D2^-1 z
    ref, continuum = exact_solution_set(base)
    mapped = {tuple(v / Fraction(2) ** int(c) for v, c in zip(z, cols, strict=True))
              for z in ref}
    if method == "enumerate":
        assert sols.complete
        assert (sols.count == math.inf) if continuum else (solution_set(sols) == mapped)
    elif not continuum:
        assert solution_set(sols) <= mapped


def test_whole_matrix_scalings_at_the_extremes_of_the_range():
    # the smallest subnormal, the smallest normal, 1 and the largest power of two with
    # room for the entries: the same two solutions of the fold w = -z + 1 every time
    for e in (-1074, -1022, -600, 0, 600, 1022):
        lcp = ncopt.LCP([[-np.ldexp(1.0, e)]], [np.ldexp(1.0, e)])
        for method in MINE:
            sols = ncopt.solve(lcp, method=method, **OPTIONS[method])
            assert solution_set(sols) <= {(0,), (1,)}, (e, method)
        assert solution_set(ncopt.solve(lcp)) == {(0,), (1,)}


# -- near-singular and mixed magnitudes --------------------------------------------------
@pytest.mark.parametrize("method", MINE)
@pytest.mark.parametrize("seed", range(16))
def test_one_ulp_from_singular_minors(method, seed):
    check_method_contract(one_ulp_from_singular(seed), method, **OPTIONS[method])


@pytest.mark.parametrize("method", MINE)
@pytest.mark.parametrize("seed", range(10))
def test_mixed_magnitudes_1e150(method, seed):
    check_method_contract(mixed_magnitude_lcp(seed), method, **OPTIONS[method])


@pytest.mark.parametrize("seed", range(12))
def test_nextafter_minor_decided_exactly_by_enumeration(seed):
    # det [[1, 1], [1, 1 + d]] = d for d one ulp of 1 (2^-52) or a subnormal-size step:
    # the basis is nonsingular, its solution z = (0, 1) must be found
    rng = np.random.default_rng(seed)
    d = np.nextafter(1.0, 2.0) - 1.0 if seed % 2 else 2.0 ** -60
    t = float(rng.integers(1, 5))
    M = np.array([[1.0, 1.0], [1.0, 1.0 + d]]) * t
    q = -M[:, 1]
    sols = check_method_contract(ncopt.LCP(M, q), "enumerate")
    assert (0, 1) in solution_set(sols)


# -- the reproducers of issue 9, by name -------------------------------------------------
S = 4.25e307


@pytest.mark.parametrize("method", MINE)
def test_near_float_max_has_the_two_solutions_of_scale_one(method):
    # s = 4.25e307: LCP([[2s, -3s], [-s, -3s]], [2s, 3s]) is (up to the rounding of 3s)
    # s times the scale-1 problem, which has exactly two solutions: z = 0 (pattern {})
    # and one on the pattern {0, 1}.  Enumeration used to find one.
    big = ncopt.LCP([[2 * S, -3 * S], [-S, -3 * S]], [2 * S, 3 * S])
    one = ncopt.LCP([[2.0, -3.0], [-1.0, -3.0]], [2.0, 3.0])
    assert {s.pattern for s in ncopt.solve(one)} == {(), (0, 1)}
    sols = check_method_contract(big, method, **OPTIONS[method])
    if method == "enumerate":
        assert sols.count == 2 and {s.pattern for s in sols} == {(), (0, 1)}


@pytest.mark.parametrize("method", MINE)
def test_subnormal_data_neither_wrong_nor_linalg_error(method):
    lcp = ncopt.LCP([[5e-324, -1.5e-323], [-1e-323, 5e-324]], [-5e-324, 1e-323])
    one = ncopt.LCP([[1.0, -3.0], [-2.0, 1.0]], [-1.0, 2.0])  # the same, times 2^1074
    sols = check_method_contract(lcp, method, **OPTIONS[method])
    assert solution_set(sols) <= exact_solution_set(one)[0]
    if method == "enumerate":
        assert solution_set(sols) == exact_solution_set(one)[0]


@pytest.mark.parametrize("method", MINE)
def test_solution_beyond_the_float_range_is_exact_not_an_overflow(method):
    # z = 1e200 / 1e-200 = 1e400 exactly: reported exactly, float z = inf, marked
    sols = ncopt.solve(ncopt.LCP([[1e-200]], [-1e200]), method=method, **OPTIONS[method])
    (s,) = sols.solutions
    assert s.exact == (Fraction(1e200) / Fraction(1e-200),)
    assert s.out_of_range and s.z[0] == math.inf and math.isfinite(sols.residual)


def test_lemke_overflow_reproducer_is_not_a_solution():
    # w_1 = -1e307 (z_1 + 2 z_2 + 1) < 0 for every z >= 0: no solution exists.  Lemke used
    # to report w = (-2e307, -1e307) as SOLVED.
    lcp = ncopt.LCP([[-1e307, -2e307], [0.0, -1e307]], [-1e307, -1e307])
    sols = ncopt.solve(lcp, method="lemke")
    assert sols.count == 0 and sols.status is ncopt.Status.FAILED and sols.message
    assert exact_solution_set(lcp) == (set(), False)


def test_no_runtime_warning_leaks_from_extreme_data(recwarn):
    for M, q in (([[2 * S, -3 * S], [-S, -3 * S]], [2 * S, 3 * S]),
                 ([[1e-200]], [-1e200]), ([[5e-324, -1.5e-323], [-1e-323, 5e-324]],
                                          [-5e-324, 1e-323])):
        for method in MINE:
            ncopt.solve(ncopt.LCP(M, q), method=method, **OPTIONS[method])
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_extreme_defining_mappings_are_solved_or_refused_clearly():
    # (2.3) at the extremes: subnormal and huge coefficients give the scale-1 solutions;
    # an A* beyond the float range is a ProblemError, never an overflow or a NaN error.
    A1, A2, B = np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([[1.0, 2.0], [3.0, 4.0]]), \
        np.array([1.0, -2.0])
    ref = {s.exact for s in ncopt.solve(ncopt.DefiningMapping(A1, A2, B))}
    for t in (5e-324, 1e-310, 1e300):
        got = {s.exact for s in ncopt.solve(ncopt.DefiningMapping(t * A1, t * A2, t * B))}
        assert got == ref, t
    with pytest.raises(ncopt.ProblemError, match="beyond the float range"):
        ncopt.solve(ncopt.DefiningMapping(1e-300 * A1, 1e300 * A2, B))


# -- bounded work ------------------------------------------------------------------------
def test_time_limit_holds_through_singular_bases():
    # M = 0: every one of the 2^16 bases is singular (an exact polyhedron each); the
    # enumeration used to return after 86 s with time_limit=2.
    t0 = time.perf_counter()
    sols = ncopt.solve(ncopt.LCP(np.zeros((16, 16)), np.ones(16)), time_limit=0.5)
    assert time.perf_counter() - t0 < 0.5 + 2.0
    assert sols.status is ncopt.Status.LIMIT_REACHED and not sols.complete
    assert "time_limit" in sols.message


@pytest.mark.parametrize("method", MINE)
def test_time_limit_holds_on_tobenna(method):
    from conftest import SICONOS

    lcp = ncopt.LCP.from_siconos(SICONOS / "lcp_tobenna.dat")  # k = 40, singular blocks
    t0 = time.perf_counter()
    sols = ncopt.solve(lcp, method=method, time_limit=1.0)
    assert time.perf_counter() - t0 < 1.0 + 2.0
    assert not sols.complete
    for s in sols:
        assert s.exact is not None


def test_large_enumeration_refuses_without_a_bound():
    lcp = ncopt.LCP(np.eye(31), -np.ones(31))
    with pytest.raises(ncopt.OptionError, match=r"method='milp'.*time_limit"):
        ncopt.solve(lcp, method="enumerate")
    # a time limit bounds it, and max_k lets it run: both are accepted
    assert ncopt.solve(lcp, method="enumerate",
                       time_limit=0.0).status is ncopt.Status.LIMIT_REACHED
    with pytest.raises(ncopt.OptionError, match="max_k must be at most 62"):
        ncopt.solve(lcp, method="enumerate", max_k=100)
    # the default (method="auto") runs the MILP at this size
    assert ncopt.solve(lcp).method == "milp"


@pytest.mark.parametrize("bad", ["a", 0, -1, 2.5, True])
def test_memory_budget_is_validated(bad):
    with pytest.raises(ncopt.OptionError, match="memory_budget"):
        ncopt.solve(ncopt.LCP(np.eye(2), np.ones(2)), memory_budget=bad)


def test_huge_mpcc_starts_refused_before_allocating():
    with pytest.raises(ncopt.OptionError, match="starts=1000000000"):
        ncopt.solve(ncopt.LCP(np.eye(2), np.ones(2)), method="mpcc", starts=10 ** 9)


@pytest.mark.parametrize("method, options, name", [
    ("lemke", {"pivot_tol": "x"}, "pivot_tol"), ("lemke", {"max_pivots": 1.5}, "max_pivots"),
    ("lemke", {"equilibrate": 1}, "equilibrate"), ("mpcc", {"seed": "s"}, "seed"),
    ("mpcc", {"max_iter": 0}, "max_iter"), ("enumerate", {"progress": "yes"}, "progress"),
    ("enumerate", {"time_limit": -1}, "time_limit"),
])
def test_bad_options_name_themselves(method, options, name):
    with pytest.raises(ncopt.OptionError, match=name):
        ncopt.solve(ncopt.LCP(np.eye(2), np.ones(2)), method=method, **options)
