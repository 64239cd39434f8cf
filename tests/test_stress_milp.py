"""method="milp" under stress: every scale, near-singular minors, time limits.

Invariants, checked against the exact brute force (every basis in rational arithmetic):
never ``complete=True`` with a wrong list, never a non-solution reported as a solution,
and ``engine="highs"`` never ``complete=True`` at all.  The families are plain functions
of a seed (hypothesis draws the seeds and exponents), so ``benchmarks/bench_milp.py
--stress`` tallies the same cases.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import exact_check, mixed_magnitude_lcp, one_ulp_from_singular, scaled_lcp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ncopt
from ncopt.solvers.enumerate_ import brute_force_exact

SICONOS = Path(__file__).resolve().parent / "data" / "siconos"


# -- families (seed -> LCP; shared with benchmarks/bench_milp.py --stress) -----------------
def _base(rng, k: int, integer: bool):
    if integer:
        return rng.integers(-3, 4, (k, k)).astype(float), rng.integers(-3, 4, k).astype(float)
    return np.round(rng.standard_normal((k, k)), 3), np.round(rng.standard_normal(k), 3)


def power_of_two_scaled(seed: int, e: int):
    """A small LCP with every entry times 2^e (e in [-1074, 1019]: subnormals to near
    overflow; below 2^-1022 the low bits are rounded away, a different LCP that the
    reference is computed for too)."""
    rng = np.random.default_rng(seed)
    M, q = _base(rng, int(rng.integers(1, 5)), integer=bool(seed % 2))
    return ncopt.LCP(np.ldexp(M, e), np.ldexp(q, e))


def row_column_scaled(seed: int, spread: int):
    """R M C, R q c with powers of two whose exponents differ by up to ``spread`` (kept
    inside the float range, so the scaling is exact)."""
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 5))
    M, q = _base(rng, k, integer=bool(seed % 2))
    a = rng.integers(-spread, spread + 1, k)
    b = rng.integers(-spread, spread + 1, k)
    c = int(rng.integers(-spread, spread + 1))
    a = a - max(0, int(a.max() + max(b.max(), c)) - 1019)  # no entry beyond 2^1022
    return scaled_lcp(ncopt.LCP(M, q), a, b, c)


def near_singular(seed: int, ulps: int):
    """A 2 x 2 principal minor ``a d - b c`` a few ulps from zero, inside k <= 4."""
    rng = np.random.default_rng(seed)
    k = int(rng.integers(2, 5))
    M, q = _base(rng, k, integer=True)
    a, b, c = (float(v) for v in rng.choice([-4, -2, -1, 1, 2, 3, 4], 3))
    d = b * c / a
    for _ in range(abs(ulps)):
        d = math.nextafter(d, math.copysign(math.inf, ulps))
    M[:2, :2] = [[a, b], [c, d]]
    return ncopt.LCP(M, q)


def mixed_150(seed: int):
    """Entries of size 1e-150 .. 1e150 mixed in one matrix (conftest's family, k <= 4)."""
    return mixed_magnitude_lcp(seed, k=1 + seed % 4)


def check_invariants(lcp, engine: str = "bnb", time_limit: float = 30.0) -> str:
    """The invariants; returns "exact" (complete and right) or "incomplete" (honest)."""
    sols = ncopt.solve(lcp, method="milp", engine=engine, time_limit=time_limit)
    ref, continuum = brute_force_exact(lcp)
    for s in sols.solutions:
        assert s.exact is not None and exact_check(lcp, s.exact), (lcp, s.exact)
    got = {tuple(s.exact) for s in sols.solutions}
    if engine == "highs":
        assert not sols.complete
    if not sols.complete:
        return "incomplete"
    if continuum:
        assert sols.count == math.inf and sols.status is ncopt.Status.CONTINUUM, (lcp, sols)
    else:
        assert got == ref, (lcp, got, ref, sols.info)
        assert sols.status is (ncopt.Status.SOLVED if ref else ncopt.Status.NO_SOLUTION)
    return "exact"


_SETTINGS = settings(max_examples=20, deadline=None, derandomize=True,
                     suppress_health_check=[HealthCheck.too_slow])
ENGINES = pytest.mark.parametrize("engine", ["bnb", "highs"])


@ENGINES
@_SETTINGS
@given(seed=st.integers(0, 10 ** 6), e=st.integers(-1074, 1019))
def test_power_of_two_scalings(engine, seed, e):
    check_invariants(power_of_two_scaled(seed, e), engine)


@ENGINES
@_SETTINGS
@given(seed=st.integers(0, 10 ** 6), spread=st.integers(0, 1000))
def test_row_and_column_scalings(engine, seed, spread):
    check_invariants(row_column_scaled(seed, spread), engine)


@ENGINES
@_SETTINGS
@given(seed=st.integers(0, 10 ** 6), ulps=st.integers(-4, 4))
def test_one_ulp_from_singular_minors(engine, seed, ulps):
    check_invariants(near_singular(seed, ulps), engine)


@ENGINES
@_SETTINGS
@given(seed=st.integers(0, 10 ** 6))
def test_mixed_1e150_magnitudes(engine, seed):
    check_invariants(mixed_150(seed), engine)


@ENGINES
@_SETTINGS
@given(seed=st.integers(0, 10 ** 6), k=st.integers(2, 4))
def test_one_ulp_from_a_singular_rank_one_minor(engine, seed, k):
    check_invariants(one_ulp_from_singular(seed, k), engine)


@pytest.mark.parametrize("e", [-1074, -1060, -1022, -600, 0, 600, 1000, 1019])
def test_one_problem_at_every_scale_gives_one_answer(e):
    # The solution z is invariant when M and q are both scaled by 2^e (w scales), as
    # long as no bit is rounded away: 2x2 integers with 2 exact solutions at scale 1.
    M, q = np.array([[2.0, -3.0], [-1.0, -3.0]]), np.array([2.0, 3.0])
    lcp = ncopt.LCP(np.ldexp(M, e), np.ldexp(q, e))
    sols = ncopt.solve(lcp, method="milp")
    base = ncopt.solve(ncopt.LCP(M, q), method="milp")
    assert sols.complete and base.complete and sols.count == base.count == 2
    assert {s.exact for s in sols} == {s.exact for s in base}


# -- the reproducers of issue 9 -------------------------------------------------------------
def test_near_singular_2x2_has_its_one_solution():
    # Was NO_SOLUTION, "complete": a float Farkas ray excluded solutions below radius
    # 5e13, and the one solution (z2 = 1/det-scale) is bigger than that.
    lcp = ncopt.LCP([[-1.999999999999999, 3.0], [4.0, -5.999999999999999]], [-1.0, 0.0])
    ref, _ = brute_force_exact(lcp)
    sols = ncopt.solve(lcp, method="milp")
    assert len(ref) == 1 and sols.complete and sols.count == 1
    assert {tuple(s.exact) for s in sols} == ref


def test_load_of_1e15_keeps_all_four_solutions():
    # Was 3 of 4, "complete": the missed solutions are as large as the data.
    lcp = ncopt.LCP([[-3.0, 2.0], [1.0, -1.0]], [1e15, 1.0])
    ref, _ = brute_force_exact(lcp)
    sols = ncopt.solve(lcp, method="milp")
    assert len(ref) == 4 and sols.complete and sols.count == 4
    assert {tuple(s.exact) for s in sols} == ref
    assert check_invariants(lcp, "highs") == "incomplete"


@pytest.mark.parametrize("s", [1e300, 4.25e307, 2.0 ** -1070])
def test_entries_near_the_float_range_are_solved_exactly(s):
    # Entries near 1e300 raised "operands could not be broadcast"; 2x2 with 2 solutions.
    lcp = ncopt.LCP([[2 * s, -3 * s], [-s, -3 * s]], [2 * s, 3 * s])
    assert check_invariants(lcp) == "exact"
    assert ncopt.solve(lcp, method="milp").count == 2


def test_an_empty_fixed_row_is_pruned_with_a_proof():
    # M = 0: fixing w_i = 0 leaves the row 0 = 1, which HiGHS rejects without a dual
    # ray; the Farkas LP proves it, so the tree is linear in k instead of 2^k.
    k = 16
    sols = ncopt.solve(ncopt.LCP(np.zeros((k, k)), np.ones(k)), method="milp")
    assert sols.count == 1 and sols.complete
    assert sols.info["uncertified_infeasible"] == 0 and sols.info["nodes"] <= 4 * k


def test_highs_engine_never_claims_completeness():
    sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]), method="milp", engine="highs")
    assert sols.count == 2 and not sols.complete and sols.info["certified"] is False
    assert "not proven" in sols.info["completeness"]


# -- bounded work -----------------------------------------------------------------------------
@pytest.mark.slow
def test_time_limit_holds_on_tobenna():
    lcp = ncopt.LCP.from_siconos(SICONOS / "lcp_tobenna.dat")
    t0 = time.perf_counter()
    sols = ncopt.solve(lcp, method="milp", time_limit=3.0)
    assert time.perf_counter() - t0 < 3.0 + 2.0  # the brief's "within a second or two"
    assert not sols.complete and sols.status is ncopt.Status.LIMIT_REACHED
    assert sols.info["stopped"] == "time_limit" and "message" in sols.info


@pytest.mark.parametrize("bad", [-1, float("nan"), True, "x", float("inf")])
def test_bad_time_limits_are_refused(bad):
    with pytest.raises(ncopt.OptionError, match="time_limit"):
        ncopt.solve(ncopt.LCP([[1.0]], [1.0]), method="milp", time_limit=bad)


@pytest.mark.parametrize("option, value", [("equilibrate", 1), ("max_nodes", 2.5),
                                           ("max_nodes", True), ("feasibility_tol", "1e-9")])
def test_bad_options_are_refused(option, value):
    with pytest.raises(ncopt.OptionError, match=option):
        ncopt.solve(ncopt.LCP([[1.0]], [1.0]), method="milp", **{option: value})
