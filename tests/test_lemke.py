"""method="lemke": Lemke's complementary pivoting with lexicographic anti-cycling."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from conftest import SICONOS, assert_solution, solution_set

import ncopt
from ncopt.solvers import lemke_ as lemke_module


def test_p_matrix_solution_is_exact_and_not_claimed_complete():
    sols = ncopt.solve(ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0]), method="lemke")
    assert sols.status is ncopt.Status.SOLVED and sols.count == 1 and not sols.complete
    assert sols[0].exact == (Fraction(4, 3), Fraction(7, 3))
    assert sols.info["verified"] and not sols.info["inaccurate"]


def test_nonnegative_load_gives_zero_without_pivoting():
    sols = ncopt.solve(ncopt.LCP([[1.0, -3.0], [2.0, 1.0]], [1.0, 0.0]), method="lemke")
    assert sols.count == 1 and sols[0].exact == (0, 0) and sols.info["pivots"] == 0


@pytest.mark.parametrize("seed", range(60))
def test_random_lcps_solution_is_one_of_the_exact_ones(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 8))
    if seed % 2:
        M = rng.integers(-2, 3, (k, k)).astype(float)
        q = rng.integers(-2, 3, k).astype(float)
    else:
        A = rng.standard_normal((k, k))
        M = A @ A.T + 0.1 * np.eye(k) + 0.3 * rng.standard_normal((k, k))
        q = rng.standard_normal(k)
    lcp = ncopt.LCP(M, q)
    sols = ncopt.solve(lcp, method="lemke")
    ref = ncopt.solve(lcp)
    assert sols.status in (ncopt.Status.SOLVED, ncopt.Status.CONTINUUM, ncopt.Status.FAILED)
    assert not sols.complete
    if sols.status is ncopt.Status.FAILED:
        assert sols.info["termination"] == "ray" and "secondary ray" in sols.info["message"]
        return
    assert sols.info["verified"]
    assert_solution(lcp, sols[0].z)
    if ref.count != math.inf:
        assert solution_set(sols) <= solution_set(ref)


def test_positive_semidefinite_matrix_always_solved():
    # M = A A^T is copositive-plus; q chosen so that a solution exists (q = -M x + s):
    # Lemke's method then cannot end on a ray.  Integer data keep M exactly PSD (a
    # float A A^T is the rounding of a PSD matrix, exactly indefinite and nearly
    # singular, for which Lemke may rightly fail).
    rng = np.random.default_rng(5)
    for _ in range(20):
        k = 6
        A = rng.integers(-3, 4, (k, 3)).astype(float)
        M = A @ A.T
        x = rng.integers(0, 3, k) * (rng.random(k) < 0.5)
        q = -M @ x + np.where(x > 0, 0.0, rng.integers(1, 4, k))
        sols = ncopt.solve(ncopt.LCP(M, q), method="lemke")
        assert sols.status in (ncopt.Status.SOLVED, ncopt.Status.CONTINUUM), sols
        assert_solution(ncopt.LCP(M, q), sols[0].z)


def test_nearly_psd_float_matrix_fails_honestly_or_solves_exactly():
    # A float A A^T of rank 3 (k = 6) is exactly indefinite: Lemke's float pivots may
    # end on a basis of the nearby singular matrix.  Either the answer is an exact
    # solution of the float data (checked against enumeration), or it is FAILED with a
    # reason -- never a float point that is not a solution.
    rng = np.random.default_rng(5)
    for _ in range(20):
        k = 6
        A = rng.standard_normal((k, 3))
        M = A @ A.T
        x = np.abs(rng.standard_normal(k)) * (rng.random(k) < 0.5)
        q = -M @ x + np.where(x > 0, 0.0, np.abs(rng.standard_normal(k)))
        lcp = ncopt.LCP(M, q)
        sols = ncopt.solve(lcp, method="lemke")
        if sols.status is ncopt.Status.FAILED:
            assert sols.count == 0 and sols.message
        else:
            assert solution_set(sols) <= solution_set(ncopt.solve(lcp))


def test_degenerate_problems_terminate_lexicographically():
    # Ties in every ratio test: q = -1 everywhere, integer matrices with repeated
    # entries.  With the lexicographic rule no basis repeats, so the method stops (a
    # solution or a ray) long before the pivot limit.
    cases = [np.array([[1.0, 2.0, 0.0], [0.0, 1.0, 2.0], [2.0, 0.0, 1.0]]),
             np.ones((4, 4)) + np.eye(4), np.array([[0.0, 1.0], [1.0, 0.0]])]
    rng = np.random.default_rng(9)
    cases += [rng.integers(0, 2, (5, 5)).astype(float) for _ in range(10)]
    for M in cases:
        k = M.shape[0]
        sols = ncopt.solve(ncopt.LCP(M, -np.ones(k)), method="lemke", max_pivots=200)
        assert sols.info["termination"] in ("solution", "ray"), sols.info
        if sols.count:
            assert_solution(ncopt.LCP(M, -np.ones(k)), sols[0].z)


def test_secondary_ray_is_a_failure_with_a_message():
    sols = ncopt.solve(ncopt.LCP([[-1.0]], [-1.0]), method="lemke")  # no solution at all
    assert sols.status is ncopt.Status.FAILED and sols.count == 0 and not sols.complete
    assert "secondary ray" in sols.info["message"]


def test_unverified_basis_is_a_failure_not_a_solution(monkeypatch):
    # Issue 9.3: a final basis that does not verify used to be reported as SOLVED with
    # the float point; now nothing unverified is ever reported.
    from ncopt.solvers._exactcheck import Piece

    kernels = lemke_module._kernels.compiled()

    class Undecided:  # the fast verification inconclusive: the general path
        def __getattr__(self, name):
            return getattr(kernels, name)

        @staticmethod
        def lemke_fast(*args):
            code, _, sign, ok, *rest = kernels.lemke_fast(*args)
            return (code, 0, sign, ok, *rest)

        @staticmethod
        def lemke_fast_work(*args):  # the lean path's variant (k <= 62)
            code, _, ok, fallback, *rest = kernels.lemke_fast_work(*args)
            return (code, 0, ok, False, *rest)

    monkeypatch.setattr(lemke_module._kernels, "compiled", lambda: Undecided())
    monkeypatch.setattr(lemke_module, "_KERNELS", Undecided())
    monkeypatch.setattr(lemke_module, "analyse_pattern",
                        lambda lcp, a, **kw: Piece(kind="empty", pattern=tuple(a)))
    monkeypatch.setattr(lemke_module, "polish", lambda lcp, z, **kw: None)
    sols = ncopt.solve(ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0]), method="lemke")
    assert sols.status is ncopt.Status.FAILED and sols.count == 0
    assert sols.info["inaccurate"] and not sols.info["verified"]
    assert "does not carry a solution" in sols.message


def test_pivot_limit_and_options():
    lcp = ncopt.LCP.from_siconos(SICONOS / "lcp_mmc.dat")
    sols = ncopt.solve(lcp, method="lemke")
    assert sols.count == 1 and sols.info["verified"]
    assert_solution(lcp, sols[0].z)
    short = ncopt.solve(lcp, method="lemke", max_pivots=2)
    assert short.status is ncopt.Status.LIMIT_REACHED and short.count == 0
    with pytest.raises(ncopt.OptionError, match="pivot_tol"):
        ncopt.solve(lcp, method="lemke", pivot_tol=0.5)
    with pytest.raises(ncopt.OptionError, match="max_pivots"):
        ncopt.solve(lcp, method="lemke", max_pivots=0)


def _murty(k: int):
    """Murty's LCP on which Lemke's method (covering vector 1) takes 2^k pivots: M upper
    triangular, 1 on the diagonal and 2 above it, q_i = -(2^(k+1) - 2^(i+1))."""
    M = np.triu(np.full((k, k), 2.0), 1) + np.eye(k)
    q = -(2.0 ** (k + 1) - 2.0 ** np.arange(1, k + 1))
    return ncopt.LCP(M, q)


def test_murty_example_takes_two_to_the_k_pivots():
    sols = ncopt.solve(_murty(6), method="lemke")
    assert sols.info["pivots"] == 2 ** 6 and sols.count == 1 and sols.info["verified"]


def test_time_limit_is_limit_reached_like_every_method():
    # k = 22: 4 million pivots, seconds of work; the clock is read every 64 pivots
    import time

    t0 = time.perf_counter()
    sols = ncopt.solve(_murty(22), method="lemke", time_limit=0.3, max_pivots=10 ** 8)
    assert time.perf_counter() - t0 < 0.3 + 2.0
    assert sols.status is ncopt.Status.LIMIT_REACHED and sols.count == 0
    assert "time_limit" in sols.message


def test_fortran_ordered_data_are_accepted():
    M = np.asfortranarray([[2.0, 1.0], [1.0, 2.0]])
    sols = ncopt.solve(ncopt.LCP(M, [-5.0, -6.0]), method="lemke")
    assert sols[0].exact == (Fraction(4, 3), Fraction(7, 3))


@pytest.mark.parametrize("seed", range(8))
def test_contact_problems_verified_on_the_mapping_without_exact_inverse(seed):
    # A contact problem's LCP has M = A1^-1 A2 exactly (rationals with huge
    # denominators).  Lemke verifies its final pattern on (2.3) itself, in floats with a
    # rigorous bound: the exact A* is not computed, yet the solution (computed exactly on
    # access) and its index agree with exact enumeration.
    from ncopt.studies.bench import multibody_problem

    prob = multibody_problem(3 + seed % 5, seed=seed)
    sols = ncopt.solve(prob, method="lemke")
    if sols.status is ncopt.Status.FAILED:
        assert sols.message
        return
    lcp = sols.lcp
    assert "exact" not in vars(lcp)  # the cached exact data were never built
    ref = ncopt.solve(prob)
    (s,) = sols.solutions
    match = [r for r in ref if r.exact == s.exact]
    assert len(match) == 1 and match[0].index == s.index and match[0].pattern == s.pattern
    np.testing.assert_array_equal(s.z, match[0].z)  # both the correct rounding


_FIELDS = ("z", "w", "index", "exact", "exact_w", "degenerate", "x", "y", "reactions",
           "gap_accelerations", "accelerations", "residual", "pattern", "continuum",
           "out_of_range", "tangential_reactions", "modes")


@pytest.mark.parametrize("seed", range(40))
def test_lean_path_gives_the_general_paths_answer_field_for_field(seed, monkeypatch):
    # solve(lcp, method="lemke") on a plain float LCP runs one compiled call and builds
    # the results directly (issue 20); the general path (BackendResult, FoundSolution,
    # the dressing in solve) must give the same answer, whatever the outcome: verified
    # solution, secondary ray, pivot limit; with and without options.
    import ncopt.solvers as solvers

    rng = np.random.default_rng(1000 + seed)
    k = int(rng.integers(1, 25))
    A = rng.standard_normal((k, k))
    M = A @ A.T / k + 0.1 * np.eye(k) if seed % 3 == 0 else rng.standard_normal((k, k))
    q = rng.standard_normal(k)
    options = [{}, {"max_pivots": 2}, {"equilibrate": False, "pivot_tol": 1e-9},
               {"time_limit": None}, {"max_pivots": None, "equilibrate": True}][seed % 5]
    lcp = ncopt.LCP(M, q)
    ncopt.solve(lcp, method="lemke")  # the backend (and the lean path) loaded
    assert solvers._LEAN["lemke"](lcp, options) is not None  # the lean path answers
    lean = ncopt.solve(lcp, method="lemke", **options)
    monkeypatch.setattr(solvers, "_LEAN", {})
    general = ncopt.solve(ncopt.LCP(M, q), method="lemke", **options)
    assert lean.status is general.status and lean.count == general.count
    assert (lean.complete, lean.degenerate, lean.unique) == (general.complete,
                                                            general.degenerate, general.unique)
    assert lean.problem is lcp and lean.lcp is lcp and lean.method == "lemke"
    assert lean.info.keys() == general.info.keys()
    for key, value in general.info.items():
        if key == "raw_z":
            np.testing.assert_array_equal(lean.info[key][0], value[0])
        else:
            assert lean.info[key] == value, key
    for a, b in zip(lean.solutions, general.solutions, strict=True):
        for name in _FIELDS:
            x, y = getattr(a, name), getattr(b, name)
            if isinstance(y, np.ndarray):
                np.testing.assert_array_equal(x, y)
                assert np.signbit(x).tolist() == np.signbit(y).tolist()
            else:
                assert x == y and type(x) is type(y), name
        assert_solution(lcp, a.z)
    # every field of the list, and its JSON view (exact values, index, pattern), but the
    # clock; the lazy fields read above are compared again on a fresh, untouched result
    import dataclasses
    import pickle

    for f in dataclasses.fields(ncopt.Solutions):
        if f.name not in ("time", "info", "solutions", "problem", "lcp"):
            x, y = getattr(lean, f.name), getattr(general, f.name)
            assert x == y and type(x) is type(y), f.name
    fresh = ncopt.solve(lcp, method="lemke", **options)
    monkeypatch.setattr(solvers, "_LEAN", {"lemke": solvers.lemke_.lemke_lean})
    for got in (fresh, pickle.loads(pickle.dumps(ncopt.solve(lcp, method="lemke",
                                                             **options)))):
        d, e = got.as_dict(), general.as_dict()
        assert d.pop("time") >= 0 and e.pop("time") >= 0
        assert d == e
    assert fresh.summary().split(", ")[:-1] == general.summary().split(", ")[:-1]


def test_float_array_lcp_check_rejects_every_nonfinite_entry_and_keeps_huge_ones():
    # LCP(M, q) of float64 arrays proves finiteness by a finite sum of squares; a NaN or
    # an infinity anywhere (also beside zeros, also in q) must still be rejected with the
    # entry named, and entries whose squares overflow (1e200) are finite data.
    base_M, base_q = np.array([[1.0, 0.0], [0.0, 2.0]]), np.array([0.0, -1.0])
    for bad in (np.nan, np.inf, -np.inf):
        for where in ((0, 1), (1, 1)):
            M = base_M.copy()
            M[where] = bad
            with pytest.raises(ncopt.ProblemError, match=r"M has an? (NaN|infinite) entry"):
                ncopt.LCP(M, base_q)
        q = base_q.copy()
        q[0] = bad
        with pytest.raises(ncopt.ProblemError, match=r"q has an? (NaN|infinite) entry"):
            ncopt.LCP(base_M, q)
    lcp = ncopt.LCP(base_M * 1e200, base_q * 1e200)
    assert lcp.M[1, 1] == 2e200 and not lcp.M.flags.writeable and not lcp.q.flags.writeable
    sols = ncopt.solve(lcp, method="lemke")
    assert sols[0].exact == (0, Fraction(1, 2))
