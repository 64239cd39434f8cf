"""method="mpcc": CasADi + IPOPT on the Scholtes-relaxed MPCC, several starts, exact polish."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import solution_set

import ncopt
from ncopt.solvers import mpcc_ as mpcc_module


def test_fold_k1_both_solutions_found_never_complete():
    sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]), method="mpcc", starts=4)
    assert sorted(float(s.z[0]) for s in sols) == [0.0, 1.0]
    assert not sols.complete and sols.status is ncopt.Status.SOLVED


def test_many_solutions_several_found_all_real():
    # M = -I, q = 1: all 2^4 supports are solutions; random starts find several.
    lcp = ncopt.LCP(-np.eye(4), np.ones(4))
    sols = ncopt.solve(lcp, method="mpcc", starts=24, seed=1)
    assert 4 <= sols.count <= 16 and not sols.complete
    assert solution_set(sols) <= solution_set(ncopt.solve(lcp))


# Every reported solution exact, a subset of the true ones: tests/test_contract.py.


def test_no_solution_is_not_a_proof():
    sols = ncopt.solve(ncopt.LCP([[-1.0]], [-1.0]), method="mpcc", starts=3)
    assert sols.count == 0 and not sols.complete
    assert sols.status in (ncopt.Status.NO_SOLUTION, ncopt.Status.FAILED)


def test_unverified_points_are_dropped_and_flagged(monkeypatch):
    monkeypatch.setattr(mpcc_module, "polish", lambda lcp, z, **kw: None)
    sols = ncopt.solve(ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0]), method="mpcc",
                       starts=2)
    assert sols.count == 0 and sols.status is ncopt.Status.FAILED
    assert sols.info["inaccurate"] and sols.info["unverified"] == 2


def test_smaller_relaxation_end_gives_closer_raw_points():
    # w = z: the only solution is the degenerate z = w = 0, and a start pulled away from
    # it stops on z w = eps, i.e. z = sqrt(eps): the float points approach the solution
    # as eps_end -> 0, while the polished solution is exact at every setting.
    lcp = ncopt.LCP([[1.0]], [0.0])
    errs = []
    for eps in (1e-2, 1e-6, 1e-10):
        sols = ncopt.solve(lcp, method="mpcc", starts=3, eps_end=eps, seed=2)
        assert sols.count == 1 and sols[0].exact == (0,)
        errs.append(max(float(abs(z[0])) for z in sols.info["raw_z"]))
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-4


def test_seeded_starts_are_reproducible():
    rng = np.random.default_rng(4)
    lcp = ncopt.LCP(rng.standard_normal((5, 5)), rng.standard_normal(5))
    a = ncopt.solve(lcp, method="mpcc", seed=3, starts=5)
    b = ncopt.solve(lcp, method="mpcc", seed=3, starts=5)
    assert solution_set(a) == solution_set(b) and a.info["ipopt"] == b.info["ipopt"]


def test_options_are_checked():
    lcp = ncopt.LCP([[1.0]], [1.0])
    with pytest.raises(ncopt.OptionError, match="starts"):
        ncopt.solve(lcp, method="mpcc", starts=0)
    with pytest.raises(ncopt.OptionError, match="eps_end"):
        ncopt.solve(lcp, method="mpcc", eps_end=10.0)
    with pytest.raises(ncopt.OptionError, match="must not exceed"):
        ncopt.solve(lcp, method="mpcc", eps_end=1e-2, eps_start=1e-3)


def test_time_limit_is_limit_reached_like_every_method():
    sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]), method="mpcc", time_limit=0.0)
    assert sols.status is ncopt.Status.LIMIT_REACHED and not sols.complete
    assert "time_limit" in sols.message and sols.info["starts"] == 0
