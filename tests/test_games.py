"""Bimatrix games: every Nash equilibrium is a solution of a bipartite LCP (issue 20).

``M = [[0, A'], [B'^T, 0]]``, ``q = -1`` with the players' costs ``A' = c - A``,
``B' = c - B`` (:func:`conftest.game_lcp`): ``z = (x', y')`` solves the LCP iff
``(x'/sum x', y'/sum y')`` is an equilibrium.  Enumeration recognises the zero diagonal
blocks and decides every pattern from the vertices of the two polyhedra
``X = {x >= 0 : B'^T x >= 1}``, ``Y = {y >= 0 : A' y >= 1}`` (:mod:`ncopt.solvers._bimatrix`);
these tests hold it to hand-derived games, to the exact brute force over all 2^k
patterns, to an independent brute force over all bases of X and Y, and to the generic
principal-pivot tree (``bipartite=False``).
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as F

import numpy as np
import pytest
from conftest import check_method_contract, exact_check, game_lcp, scaled_lcp

import ncopt
from ncopt.solvers._structure import bipartition


def exact_set(sols):
    return {tuple(F(v) for v in s.exact) for s in sols}


def test_matching_pennies_has_one_mixed_equilibrium():
    """A = [[1, -1], [-1, 1]], B = -A; c = 2: A' = [[1, 3], [3, 1]], B' = [[3, 1], [1, 3]].
    No pure equilibrium; on the full supports A' y' = 1 gives y' = (1/4, 1/4) and
    B'^T x' = 1 gives x' = (1/4, 1/4): the equilibrium (1/2, 1/2), (1/2, 1/2)."""
    A = np.array([[1, -1], [-1, 1]])
    sols = ncopt.solve(game_lcp(A, -A, cost=2))
    assert sols.method == "enumerate" and sols.complete and sols.count == 1
    assert exact_set(sols) == {(F(1, 4),) * 4}
    assert sols.info["structure"] == "bipartite"


def test_battle_of_the_sexes_has_two_pure_and_one_mixed_equilibrium():
    """A = [[2, 0], [0, 1]], B = [[1, 0], [0, 2]]; c = 3: A' = [[1, 3], [3, 2]],
    B' = [[2, 3], [3, 1]].  (e1, e1): y' = e1 (A'_11 = 1), x' = e1 / 2 (B'_11 = 2), other
    rows 3 and 3/2 >= 1.  (e2, e2): y' = e2 / 2 (A'_22 = 2), x' = e2 (B'_22 = 1), others 3/2
    and 3.  Mixed: y1 + 3 y2 = 3 y1 + 2 y2 = 1 gives y' = (1/7, 2/7); 2 x1 + 3 x2 =
    3 x1 + x2 = 1 gives x' = (2/7, 1/7): x = (2/3, 1/3), y = (1/3, 2/3).  Indices:
    det [[0, A'_11], [B'_11, 0]] = -2, det [[0, A'_22], [B'_22, 0]] = -2 and, on all four
    pairs, det M = det A' det B' = (-7)(-7) = 49."""
    sols = ncopt.solve(game_lcp([[2, 0], [0, 1]], [[1, 0], [0, 2]], cost=3))
    assert sols.complete and sols.count == 3
    assert sols.degenerate  # M_ii = 0: singular principal submatrices (no degree fact)
    assert exact_set(sols) == {(F(1, 2), 0, 1, 0), (0, 1, 0, F(1, 2)),
                               (F(2, 7), F(1, 7), F(1, 7), F(2, 7))}
    assert sorted(s.index for s in sols) == [-1, -1, 1]


def test_indifferent_row_player_gives_a_continuum_with_its_four_extreme_equilibria():
    """A = [[1, 1], [1, 1]] (the row player is indifferent), B = I (columns match rows).
    The equilibria are {(x, e1): x1 >= 1/2}, {(x, e2): x1 <= 1/2} and {((1/2, 1/2), y)}:
    a continuum whose extreme points are (e1, e1), ((1/2, 1/2), e1), ((1/2, 1/2), e2),
    (e2, e2).  With c = 2, A' = [[1, 1], [1, 1]] and B' = [[1, 2], [2, 1]]: y' = e_j
    (A' e_j = 1), x' = e1 or e2 (min of B'^T e_i is 1), x' = (1/3, 1/3) (B'^T x' = 1).
    Every one is on the continuum."""
    sols = ncopt.solve(game_lcp([[1, 1], [1, 1]], [[1, 0], [0, 1]], cost=2))
    assert sols.status is ncopt.Status.CONTINUUM and sols.count == math.inf and sols.complete
    third = F(1, 3)
    assert exact_set(sols) == {(1, 0, 1, 0), (third, third, 1, 0), (third, third, 0, 1),
                               (0, 1, 0, 1)}
    assert all(s.continuum for s in sols)
    for s in sols:  # each pattern named carries a continuum through the solution
        got = ncopt.solvers._exactcheck.analyse_pattern(sols.lcp, s.pattern)
        assert got.kind == "continuum"


def _tie_rich_game(seed, m=3, n=3, top=3):
    rng = np.random.default_rng(seed)
    return game_lcp(rng.integers(1, top + 1, (m, n)), rng.integers(1, top + 1, (m, n)))


@pytest.mark.parametrize("seed", range(24))
def test_tie_rich_games_against_the_exact_brute_force(seed):
    """Payoffs in 1..3: ties everywhere (degenerate vertices, continua); the contract
    compares with all 2^k patterns decided one by one in rationals."""
    rng = np.random.default_rng(seed)
    m, n = (int(v) for v in rng.integers(1, 4, 2))
    lcp = _tie_rich_game(seed, m, n)
    sols = check_method_contract(lcp, "enumerate", must_complete=True)
    assert sols.info["structure"] == "bipartite"


def _vertices(P, h):
    """Every vertex of {u >= 0 : P u + h >= 0} with its tight set, by brute force over
    all choices of d tight constraints (python-flint rationals)."""
    import flint

    nc, d = P.shape
    G = [[int(i == j) for j in range(d)] for i in range(d)] + [[int(v) for v in r] for r in P]
    g = [0] * d + [int(v) for v in h]
    out = {}
    for N in itertools.combinations(range(d + nc), d):
        mat = flint.fmpq_mat(d, d, [G[i][j] for i in N for j in range(d)])
        if mat.det() == 0:
            continue
        sol = mat.solve(flint.fmpq_mat(d, 1, [-g[i] for i in N]))
        u = [F(int(sol[j, 0].p), int(sol[j, 0].q)) for j in range(d)]
        slack = [sum(G[i][j] * u[j] for j in range(d)) + g[i] for i in range(d + nc)]
        if min(slack) >= 0:
            out[tuple(u)] = frozenset(i for i, v in enumerate(slack) if v == 0)
    return out


@pytest.mark.parametrize("seed", range(12))
def test_extreme_solutions_are_the_complementary_vertex_pairs(seed):
    """The list is every pair of vertices x of X, y of Y whose tight sets cover all k
    pairs (the extreme equilibria lrsnash lists), found here by brute force over all
    bases of X and Y -- also when the game is degenerate and the solutions a continuum."""
    rng = np.random.default_rng(100 + seed)
    m, n = (int(v) for v in rng.integers(2, 4, 2))
    A, B = rng.integers(1, 4, (m, n)), rng.integers(1, 4, (m, n))
    lcp = game_lcp(A, B)
    M = np.asarray(lcp.M)
    X = _vertices(M[m:, :m], -np.ones(n))  # labels: 0..m-1 rows of x, m.. columns
    Y = _vertices(M[:m, m:], -np.ones(m))  # labels: 0..n-1 columns of y, n.. rows
    want = set()
    for x, lx in X.items():
        for y, ly in Y.items():
            # pair i (a row) is covered by x_i = 0 or its row's w = 0, pair m + j likewise
            covered = ({i for i in range(m) if i in lx or n + i in ly}
                       | {m + j for j in range(n) if m + j in lx or j in ly})
            if len(covered) == m + n:
                want.add(x + y)
    sols = ncopt.solve(lcp, method="enumerate")
    assert sols.complete and exact_set(sols) == want
    assert len(sols) == len(want)  # each once


@pytest.mark.parametrize("seed", range(20))
def test_bipartite_lcps_that_are_not_games(seed):
    """Zero diagonal blocks, any signs: the origin or a coordinate ray starts the walk
    when there is one, else the tree enumerates every basis; both are exact."""
    rng = np.random.default_rng(500 + seed)
    m, n = (int(v) for v in rng.integers(1, 4, 2))
    M = np.zeros((m + n, m + n))
    M[:m, m:] = rng.integers(-2, 3, (m, n))
    M[m:, :m] = rng.integers(-2, 3, (n, m))
    perm = rng.permutation(m + n)  # the split is found, not assumed contiguous
    lcp = ncopt.LCP(M[np.ix_(perm, perm)], rng.integers(-2, 3, m + n).astype(float))
    check_method_contract(lcp, "enumerate", must_complete=True)


@pytest.mark.parametrize("e", [-1074 + 40, -600, 0, 600, 1000])
def test_games_scaled_by_powers_of_two_keep_their_equilibria(e):
    """Costs times 2^e (exact for these small integers over the whole float range, down
    to subnormals): the same patterns, the solutions z scaled by 2^-e."""
    base = _tie_rich_game(7, 3, 3)
    k = base.k
    lcp = scaled_lcp(base, np.full(k, e), np.zeros(k), q_exp=-e)  # q stays -1
    ref = ncopt.solve(base)
    sols = check_method_contract(lcp, "enumerate", must_complete=True)
    assert sols.count == ref.count
    assert exact_set(sols) == {tuple(v * F(2) ** -e for v in z) for z in exact_set(ref)}


def test_the_tree_agrees_with_the_vertex_walk_and_lists_each_point_once():
    """``bipartite=False`` runs the principal-pivot tree over all 2^k patterns.  On
    tie-rich games it used to list one continuum's vertex once per singular pattern
    carrying it; now each point once, and every point it lists is among the walk's
    extreme solutions."""
    repeats = 0
    for seed in range(30):
        lcp = _tie_rich_game(seed)
        tree = ncopt.solve(lcp, method="enumerate", bipartite=False)
        walk = ncopt.solve(lcp, method="enumerate")
        assert "structure" not in tree.info and walk.info["structure"] == "bipartite"
        pts = [tuple(s.exact) for s in tree]
        assert len(set(pts)) == len(pts)
        repeats += len(tree.info["continuum_patterns"]) - sum(s.continuum for s in tree)
        assert tree.count == walk.count and tree.complete and walk.complete
        assert exact_set(tree) <= exact_set(walk)
    assert repeats > 0  # the family does have vertices shared by several patterns


@pytest.mark.parametrize("method", ["milp", "mpcc", "lemke", "auto"])
def test_every_method_lists_each_point_once_on_a_degenerate_game(method):
    for seed in (1, 3, 8):
        sols = ncopt.solve(_tie_rich_game(seed), method=method)
        pts = [tuple(F(v) for v in s.exact) for s in sols]
        assert len(set(pts)) == len(pts)
        assert all(exact_check(sols.lcp, z) for z in pts)


def test_a_k20_game_is_decided_by_its_vertices():
    """m = n = 10 (k = 20, 2^20 patterns, 4/5 of them structurally singular): the walk
    visits the bases of X and Y only (thousands), and rational arithmetic only at the
    degenerate ones."""
    rng = np.random.default_rng(20)
    lcp = game_lcp(rng.integers(1, 101, (10, 10)), rng.integers(1, 101, (10, 10)))
    sols = ncopt.solve(lcp, method="enumerate")
    info = sols.info
    assert sols.complete and info["structure"] == "bipartite"
    assert info["bases"] < 20_000 and info["exact_bases"] < 200
    for s in sols:
        x, y = np.asarray(s.z[:10]), np.asarray(s.z[10:])
        assert exact_check(lcp, s.exact) and x.sum() > 0 and y.sum() > 0


def test_bipartition_finds_the_split_or_says_there_is_none():
    M = np.array([[0, 0, 1.0], [0, 0, 2.0], [3.0, 4.0, 0]])
    R, C = bipartition(ncopt.LCP(M, -np.ones(3)))
    assert {tuple(R), tuple(C)} == {(0, 1), (2,)}
    M[0, 0] = 1.0  # a nonzero diagonal: no split
    assert bipartition(ncopt.LCP(M, -np.ones(3))) is None
    odd = np.array([[0, 1.0, 1.0], [1.0, 0, 1.0], [1.0, 1.0, 0]])  # a triangle
    assert bipartition(ncopt.LCP(odd, -np.ones(3))) is None
