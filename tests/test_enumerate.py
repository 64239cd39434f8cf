"""Exact enumeration: cross-checked against an independent exact brute force."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from conftest import (
    assert_solution,
    exact_solution_set,
    solution_set,
)

import ncopt
from ncopt.solvers.enumerate_ import enumerate_


def _agrees_with_brute_force(lcp):
    sols = ncopt.solve(lcp)
    ref, continuum = exact_solution_set(lcp)
    assert sols.complete
    if continuum:
        assert sols.count == math.inf and sols.degenerate
        assert solution_set(sols) <= ref | solution_set(sols)  # representatives are solutions
    else:
        assert sols.count == len(ref)
        assert solution_set(sols) == ref
    for s in sols.solutions:
        assert_solution(lcp, s.z)
    return sols


def test_fold_k1_two_solutions_or_none():
    # w = -z + 1: z = 0 (w = 1) and z = 1 (w = 0); with q = -1 none (the paper's Fig. 2).
    assert ncopt.solve(ncopt.LCP([[-1.0]], [1.0])).count == 2
    none = ncopt.solve(ncopt.LCP([[-1.0]], [-1.0]))
    assert none.count == 0 and none.complete and none.status is ncopt.Status.NO_SOLUTION


def test_p_matrix_unique_solution_is_the_linear_one():
    M = np.array([[2.0, 1.0], [1.0, 2.0]])
    q = np.array([-5.0, -6.0])
    sols = ncopt.solve(ncopt.LCP(M, q))
    assert sols.count == 1
    np.testing.assert_allclose(sols[0].z, np.linalg.solve(M, -q))
    assert sols[0].exact == (Fraction(4, 3), Fraction(7, 3))


def test_zero_matrix_zero_load_is_a_continuum():
    sols = ncopt.solve(ncopt.LCP([[0.0]], [0.0]))
    assert sols.count == math.inf and sols.degenerate and sols.status is ncopt.Status.CONTINUUM


def test_singular_basis_with_a_single_point_is_not_a_continuum():
    # M = [[0, 1], [-1, 1]], q = 0: the basis {0} is singular (M_00 = 0) but its
    # polyhedron {u >= 0 : 0 = 0, w_1 = -u >= 0} is the single point u = 0, which is
    # also the solution of every other basis: one degenerate solution, not infinitely many.
    lcp = ncopt.LCP([[0.0, 1.0], [-1.0, 1.0]], [0.0, 0.0])
    sols = _agrees_with_brute_force(lcp)
    assert sols.count == 1 and sols.degenerate
    assert sols.info["singular_sets"] == ((0,),)


def test_singular_basis_with_an_empty_polyhedron():
    sols = ncopt.solve(ncopt.LCP([[0.0]], [1.0]))  # 0 z + 1 = 0 is impossible: only z = 0
    assert sols.count == 1 and sols.degenerate and sols[0].z[0] == 0.0


def test_borderline_load_is_decided_exactly_and_counted_once():
    # q on the boundary of two cones: z = 0, w = (0, 1) is one degenerate solution that
    # both bases {} and {0} represent.
    lcp = ncopt.LCP([[1.0, 0.0], [0.0, 1.0]], [0.0, 1.0])
    sols = ncopt.solve(lcp)
    assert sols.count == 1 and sols.degenerate and sols[0].degenerate


def test_nearly_singular_basis_decided_exactly():
    # det of the 2x2 block is 2^-52 (exactly representable, not zero): the basis is
    # nonsingular and its solution must be found, not lost to rounding.
    e = 2.0 ** -52
    M = np.array([[1.0, 1.0], [1.0, 1.0 + e]])
    q = np.array([-1.0, -1.0 - e])  # z = (0, 1) solves it exactly
    sols = _agrees_with_brute_force(ncopt.LCP(M, q))
    assert (Fraction(0), Fraction(1)) in solution_set(sols)


# The seeded integer, float and ill-conditioned families are checked against the exact
# brute force for every method, this one included, by tests/test_contract.py.


def test_many_solutions_all_found():
    # M = -I: every subset of {0..k-1} is a solution support when q = 1 (2^k solutions).
    k = 7
    sols = ncopt.solve(ncopt.LCP(-np.eye(k), np.ones(k)))
    assert sols.count == 2 ** k
    assert {s.index for s in sols} == {1, -1}
    # the degree (sum of indices) of -I is 0 for k >= 1
    assert sum(s.index for s in sols) == 0


def test_memory_budget_splitting_gives_the_same_answer():
    rng = np.random.default_rng(7)
    k = 10
    M = rng.standard_normal((k, k))
    q = -np.abs(rng.standard_normal(k))
    a = enumerate_(ncopt.LCP(M, q))
    b = enumerate_(ncopt.LCP(M, q), memory_budget=500)
    assert [tuple(s.exact_z) for s in a.solutions] == [tuple(s.exact_z) for s in b.solutions]
    assert a.info["nodes"] == b.info["nodes"] == 2 ** k


def test_time_limit_reports_an_incomplete_list():
    rng = np.random.default_rng(3)
    k = 18
    sols = ncopt.solve(ncopt.LCP(rng.standard_normal((k, k)), rng.standard_normal(k)),
                       time_limit=0.0)
    assert not sols.complete and sols.status is ncopt.Status.LIMIT_REACHED


def test_unknown_method_and_option_are_named():
    lcp = ncopt.LCP([[1.0]], [1.0])
    with pytest.raises(ncopt.SolverNotFoundError, match="method must be one of"):
        ncopt.solve(lcp, method="simplex")
    with pytest.raises(ncopt.OptionError, match="unknown option 'tolerance'"):
        ncopt.solve(lcp, tolerance=1e-3)
    with pytest.raises(ncopt.ProblemError, match="obj must be"):
        ncopt.solve([[1.0]])


def test_residual_is_recomputed_from_the_problem():
    lcp = ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0])
    sols = ncopt.solve(lcp)
    assert sols.residual == lcp.residual(sols[0].z) <= 1e-15
    assert lcp.residual([0.0, 0.0]) == 1.0  # w = q = (-5, -6): violation 6 on scale 6


def test_continuum_pieces_carry_an_exact_vertex_and_their_pattern():
    # M = [[1, -1], [-1, 1]], q = (-1, 1): w = (z1 - z2 - 1, -z1 + z2 + 1), so every
    # z = (1 + s, s), s >= 0, solves it (w = 0): one continuum on the pattern {0, 1}
    # (M_aa singular), whose only vertex is z = (1, 0).
    sols = ncopt.solve(ncopt.LCP([[1.0, -1.0], [-1.0, 1.0]], [-1.0, 1.0]))
    assert sols.status is ncopt.Status.CONTINUUM and sols.count == math.inf
    pieces = [s for s in sols if s.continuum]
    assert len(pieces) == 1
    (v,) = pieces
    assert v.pattern == (0, 1) and v.exact == (1, 0) and v.exact_w == (0, 0)
    assert v.index == 0 and v.degenerate
    for s in sols:
        assert_solution(sols.lcp, s.z)


def test_every_point_solution_carries_its_pattern():
    # M = -I, q = 1: the solution with support a has z_a = 1, w_a = 0: pattern a.
    sols = ncopt.solve(ncopt.LCP(-np.eye(3), np.ones(3)))
    assert sols.count == 8
    for s in sols:
        assert s.pattern == tuple(i for i in range(3) if s.exact[i] == 1)


def test_progress_bar_on_request(capsys):
    rng = np.random.default_rng(2)
    lcp = ncopt.LCP(rng.standard_normal((8, 8)), rng.standard_normal(8))
    ncopt.solve(lcp, progress=True)
    assert "enumerate k=8" in capsys.readouterr().err
    ncopt.solve(lcp)  # small: no bar by default
    assert "enumerate" not in capsys.readouterr().err


# -- repeated columns (issue 20): every set holding both is singular ----------------------
def _repeated_columns_lcp(seed, copies=2):
    rng = np.random.default_rng(9000 + seed)
    k = int(rng.integers(3, 7))
    M = rng.integers(-2, 3, (k, k)).astype(float)
    cols = rng.choice(k, copies, replace=False)
    for c in cols[1:]:
        M[:, c] = M[:, cols[0]]
    return ncopt.LCP(M, rng.integers(-2, 3, k).astype(float))


@pytest.mark.parametrize("copies", [2, 3])
@pytest.mark.parametrize("seed", range(15))
def test_repeated_columns_against_the_exact_brute_force(seed, copies):
    """Columns i, j of M equal: z_i, z_j enter only as z_i + z_j, so a set holding both
    carries the solutions of the set without j that have w_j = 0 -- decided from that
    set's tableau, not by an exact simplex per set.  The brute force decides all 2^k."""
    from conftest import check_method_contract

    lcp = _repeated_columns_lcp(seed, copies)
    sols = check_method_contract(lcp, "enumerate", must_complete=True)
    assert sols.degenerate  # singular principal submatrices are there
    assert sols.info["singular_by_duplicates"] > 0 or sols.info["singular_bases"] > 0


def test_a_repeated_column_decides_its_singular_sets_from_the_tree():
    """k = 12, one repeated column: 2^10 sets hold both columns; every one is settled by
    the float tableau of its set without j (clearly infeasible, or w_j clearly
    nonzero), none by the exact simplex."""
    rng = np.random.default_rng(5)
    M = rng.standard_normal((12, 12))
    M[:, 7] = M[:, 2]
    sols = ncopt.solve(ncopt.LCP(M, rng.standard_normal(12)), method="enumerate")
    assert sols.complete and sols.info["singular_by_duplicates"] == 2 ** 10
    assert sols.info["singular_bases"] == 0 and sols.info["nodes"] == 2 ** 12
