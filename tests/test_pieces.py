"""Infinite solution sets as polyhedra: ``Solutions.pieces`` and ``Solutions.components``
(issue 20, part 4).

The reference here is independent of :mod:`ncopt.solvers.continua`: every one of the
2^k patterns a, its polyhedron ``P_a = {z_a >= 0, z_~a = 0, w = M z + q >= 0, w_a = 0}``
described by brute force -- a vertex for every set of tight inequalities that fixes a
unique feasible point, an extreme ray for every set that leaves a one-dimensional
feasible direction (plain Fractions, Gauss-Jordan) --, containment checked constraint by
constraint, and components by exact LPs on the intersections.
"""

from __future__ import annotations

import itertools
import json
import math
from fractions import Fraction as F

import numpy as np
import pytest
from conftest import PROBLEMS, SICONOS, exact_check, game_lcp, random_integer_lcp

import ncopt
from ncopt._common.deadline import Deadline
from ncopt.lcp.exact import to_fraction
from ncopt.lcp.siconos import read_lcp
from ncopt.solvers.continua import describe

# -- the independent reference ------------------------------------------------------------


def _rref(rows, ncols):
    """Reduced row echelon form of rows of Fractions (augmented: the last column is the
    right-hand side): (rows, pivot columns)."""
    rows = [list(r) for r in rows]
    piv, r = [], 0
    for c in range(ncols):
        p = next((i for i in range(r, len(rows)) if rows[i][c] != 0), None)
        if p is None:
            continue
        rows[r], rows[p] = rows[p], rows[r]
        rows[r] = [v / rows[r][c] for v in rows[r]]
        for i in range(len(rows)):
            if i != r and rows[i][c] != 0:
                f = rows[i][c]
                rows[i] = [a - f * b for a, b in zip(rows[i], rows[r], strict=True)]
        piv.append(c)
        r += 1
    return rows, piv


def _data(lcp):
    em, eq = lcp.exact
    M = [[F(int(v.p), int(v.q)) for v in row] for row in em.entries]
    q = [F(int(v.p), int(v.q)) for v in eq]
    return M, q


def _brute_vr(n, eqs, ineq):
    """Vertices and extreme rays (largest |entry| 1) of ``{u : e . u = e0 for e in eqs,
    g . u >= g0 for g in ineq}`` (rows ``[e..., e0]``), by brute force over tight sets."""
    V, R = set(), set()
    for size in range(n + 1):
        for T in itertools.combinations(range(len(ineq)), size):
            red, piv = _rref(eqs + [ineq[t] for t in T], n)
            if any(r[n] != 0 for r in red[len(piv):]):
                continue
            if len(piv) == n:
                u = [F(0)] * n
                for i, c in enumerate(piv):
                    u[c] = red[i][n]
                if all(sum(r[j] * u[j] for j in range(n)) >= r[n] for r in ineq):
                    V.add(tuple(u))
            elif len(piv) == n - 1:
                free = next(c for c in range(n) if c not in piv)
                d = [F(0)] * n
                d[free] = F(1)
                for i, c in enumerate(piv):
                    d[c] = -red[i][free]
                for sgn in (1, -1):
                    dd = [sgn * v for v in d]
                    if all(sum(r[j] * dd[j] for j in range(n)) >= 0 for r in ineq) and \
                            all(sum(r[j] * dd[j] for j in range(n)) == 0 for r in eqs):
                        top = max(abs(v) for v in dd)
                        R.add(tuple(v / top for v in dd))
    return (V, R) if V else (set(), set())


def _brute_polyhedron(M, q, a):
    """Vertices and extreme rays (normalised: largest entry of (d, M d) is 1) of P_a."""
    k = len(q)
    rest = [i for i in range(k) if i not in a]
    n = len(a)
    if n == 0:
        return ({(F(0),) * k} if all(v >= 0 for v in q) else set()), set()
    eqs = [[M[i][j] for j in a] + [-q[i]] for i in a]
    ineq = [[F(int(t == j)) for j in range(n)] + [F(0)] for t in range(n)]
    ineq += [[M[i][j] for j in a] + [-q[i]] for i in rest]  # row . u >= rhs

    def embed(u):
        z = [F(0)] * k
        for t, i in enumerate(a):
            z[i] = u[t]
        return tuple(z)

    V, R = _brute_vr(n, eqs, ineq)
    rays = set()
    for d in R:
        z = embed(d)
        w = [sum(M[i][j] * z[j] for j in range(k)) for i in range(k)]
        top = max(max(z), max(w))
        rays.add(tuple(v / top for v in z))
    return {embed(u) for u in V}, rays


def _in_pattern(M, q, b, z, ray=False):
    k = len(q)
    w = [sum(M[i][j] * z[j] for j in range(k)) + (0 if ray else q[i]) for i in range(k)]
    return (all(z[i] == 0 for i in range(k) if i not in b) and all(v >= 0 for v in z)
            and all(w[i] == 0 for i in b) and all(v >= 0 for v in w))


def brute_pieces(lcp):
    """The maximal pieces ``{(frozenset(vertices), frozenset(rays))}`` over all 2^k
    patterns, by brute force."""
    M, q = _data(lcp)
    k = lcp.k
    polys = {}
    for size in range(k + 1):
        for a in itertools.combinations(range(k), size):
            V, R = _brute_polyhedron(M, q, list(a))
            if V:
                polys[a] = (frozenset(V), frozenset(R))
    distinct = {p: a for a, p in polys.items()}

    def inside(p, b):  # the polyhedron p lies in P_b
        return (all(_in_pattern(M, q, b, v) for v in p[0])
                and all(_in_pattern(M, q, b, r, ray=True) for r in p[1]))

    return {p for p in distinct
            if not any(inside(p, b) and polys[b] != p for b in polys)}


def _as_sets(sols):
    return {(frozenset(tuple(map(F, v)) for v in p.vertices),
             frozenset(tuple(map(F, r)) for r in p.rays)) for p in sols.pieces}


def _rank(rows, n) -> int:
    return len(_rref([list(r) + [F(0)] for r in rows], n)[1]) if rows else 0


def _meet(p, q) -> bool:
    """Do two pieces intersect?  An exact LP on convex combinations of both."""
    from ncopt.lcp.exact_lp import minimize

    k = len(p.vertices[0])
    cols = ([list(v) for v in p.vertices] + [list(r) for r in p.rays]
            + [[-x for x in v] for v in q.vertices] + [[-x for x in r] for r in q.rays])
    A = [[c[i] for c in cols] for i in range(k)]
    nv1, nr1, nv2, nr2 = len(p.vertices), len(p.rays), len(q.vertices), len(q.rays)
    A.append([1] * nv1 + [0] * (nr1 + nv2 + nr2))
    A.append([0] * (nv1 + nr1) + [1] * nv2 + [0] * nr2)
    return minimize([0] * len(cols), A, [0] * k + [1, 1]).status == "optimal"


def brute_components(pieces):
    groups = [{i} for i in range(len(pieces))]
    for i, j in itertools.combinations(range(len(pieces)), 2):
        if _meet(pieces[i], pieces[j]):
            gi = next(g for g in groups if i in g)
            gj = next(g for g in groups if j in g)
            if gi is not gj:
                gi |= gj
                groups.remove(gj)
    return sorted(tuple(sorted(g)) for g in groups)


def check_pieces(sols, lcp=None):
    """The pieces of a complete result are the brute force's, its components those of
    the exact intersections, every vertex an exact solution; returns the result."""
    lcp = sols.lcp if lcp is None else lcp
    assert sols.pieces_complete
    assert _as_sets(sols) == brute_pieces(lcp)
    assert [c.pieces for c in sols.components] == brute_components(sols.pieces)
    for p in sols.pieces:
        v0 = p.vertices[0]
        diffs = [[a - b for a, b in zip(v, v0, strict=True)] for v in p.vertices[1:]]
        assert p.dimension == _rank(diffs + [list(r) for r in p.rays], len(v0))
        assert p.kind == ("point" if p.dimension == 0 else "continuum")
        assert all(exact_check(lcp, v) for v in p.vertices)
        for s, v in zip(p.solutions, p.vertices, strict=True):
            assert tuple(s.exact) == v
    return sols


# -- the reference itself -----------------------------------------------------------------
def test_double_description_against_brute_force_on_random_polyhedra():
    """Random {u : E u = e, G u >= h} with u >= 0 among the rows (pointed), bounded or not,
    integer rows in [-3, 3] (degenerate vertices are common): the same vertices and rays
    as the brute force of the reference."""
    from ncopt.lcp.polyhedron import vertices_and_rays

    rng = np.random.default_rng(7)
    unbounded = 0
    for _ in range(150):
        n = int(rng.integers(1, 5))
        G = [[F(int(i == j)) for j in range(n)] for i in range(n)]
        h = [F(0)] * n
        for _ in range(int(rng.integers(0, 6))):
            G.append([F(int(v)) for v in rng.integers(-3, 4, n)])
            h.append(F(int(rng.integers(-4, 2))))
        E, e = [], []
        if n > 1 and rng.random() < 0.4:
            E.append([F(int(v)) for v in rng.integers(0, 3, n)])
            e.append(F(int(rng.integers(0, 4))))
        got = vertices_and_rays(n, E, e, G, h)
        V, R = _brute_vr(n, [r + [b] for r, b in zip(E, e, strict=True)],
                         [r + [b] for r, b in zip(G, h, strict=True)])
        if not V:
            assert got is None
            continue
        assert {tuple(map(to_fraction, v)) for v in got.vertices} == V
        assert {tuple(map(to_fraction, r)) for r in got.rays} == R
        unbounded += bool(R)
    assert unbounded > 10  # the family has unbounded polyhedra


# -- hand-derived degenerate games ----------------------------------------------------------
def test_two_by_two_game_with_a_segment_of_equilibria():
    """A = [[1, 1], [0, 0]] (row 1 strictly dominant), B = [[1, 1], [0, 0]] (the column
    player indifferent against row 1): the equilibria are (e1, y) for every y -- one
    segment.  In the LCP (c = 2: A' = B' = [[1, 1], [2, 2]]): x' = (1, 0) (B'^T x' =
    (a, a) = 1 on the support of y), y' = (t, 1 - t) (A' y' = (1, 2): w = (0, 1)).  Its
    vertices (1, 0, 1, 0), (1, 0, 0, 1) are the two pure equilibria; w = (0, 1, 0, 0) on
    the whole segment, so the pattern is {0, 2, 3} and no pair is degenerate."""
    sols = check_pieces(ncopt.solve(game_lcp([[1, 1], [0, 0]], [[1, 1], [0, 0]], cost=2)))
    (p,) = sols.pieces
    assert p.dimension == 1 and p.bounded and p.kind == "continuum"
    assert p.vertices == ((1, 0, 0, 1), (1, 0, 1, 0))
    assert p.vertices_w == ((0, 1, 0, 0),) * 2
    assert p.pattern == (0, 2, 3) and p.degenerate_pairs == ()
    assert [c.pieces for c in sols.components] == [(0,)]
    assert sols.status is ncopt.Status.CONTINUUM and sols.pieces_complete


def test_indifferent_row_player_is_a_path_of_three_segments():
    """The game of test_games (A = [[1, 1], [1, 1]], B = I, c = 2): the equilibria
    {(x, e1): x1 >= 1/2}, {((1/2, 1/2), y)}, {(x, e2): x1 <= 1/2} -- three segments, one
    component; in the LCP x' = (1/3, 1/3) in the middle one, y' any point of the segment
    from e1 to e2, and e.g. (e1, e1) -> (1, 0, 1, 0)."""
    sols = check_pieces(ncopt.solve(game_lcp([[1, 1], [1, 1]], [[1, 0], [0, 1]], cost=2)))
    t = F(1, 3)
    assert {p.vertices for p in sols.pieces} == {
        ((0, 1, 0, 1), (t, t, 0, 1)), ((t, t, 0, 1), (t, t, 1, 0)), ((t, t, 1, 0), (1, 0, 1, 0))}
    assert [p.dimension for p in sols.pieces] == [1, 1, 1]
    assert len(sols.components) == 1 and sols.components[0].pieces == (0, 1, 2)


def test_three_by_three_game_with_a_square_face_and_an_isolated_equilibrium():
    """A = B = [[1, 1, 0], [1, 1, 0], [0, 0, 0]].  x, y supported in {1, 2} (0-based
    {0, 1}): rows 0, 1 earn y0 + y1 = 1 > 0 = row 2, columns likewise: every such pair is
    an equilibrium -- a square.  (e2, e2): everyone earns 0, indifferent: an equilibrium;
    any x2 > 0 needs y0 + y1 = 0, and then y = e2 needs x0 + x1 = 0, so it is isolated.
    LCP (c = 2: A' = B' = [[1, 1, 2], [1, 1, 2], [2, 2, 2]]): the square is
    x0' + x1' = 1 = y0' + y1' (w = (0, 0, 1, 0, 0, 1)), vertices (e_i, 0; e_j, 0); the
    point is x' = y' = (0, 0, 1/2) with w = 0 everywhere (pairs 0, 1, 3, 4 have
    z = w = 0)."""
    A = [[1, 1, 0], [1, 1, 0], [0, 0, 0]]
    sols = check_pieces(ncopt.solve(game_lcp(A, A, cost=2)))
    square, point = sorted(sols.pieces, key=lambda p: -p.dimension)
    assert square.dimension == 2 and square.pattern == (0, 1, 3, 4)
    assert set(square.vertices) == {(1, 0, 0, 1, 0, 0), (1, 0, 0, 0, 1, 0),
                                    (0, 1, 0, 1, 0, 0), (0, 1, 0, 0, 1, 0)}
    assert set(square.vertices_w) == {(0, 0, 1, 0, 0, 1)}
    half = F(1, 2)
    assert point.dimension == 0 and point.kind == "point"
    assert point.vertices == ((0, 0, half, 0, 0, half),) and point.pattern == (2, 5)
    assert point.degenerate_pairs == (0, 1, 3, 4)
    assert len(sols.components) == 2
    assert {c.dimension for c in sols.components} == {0, 2}


def test_three_by_three_game_with_a_triangle_face():
    """A = B = [[1, 1, 1], [0, 0, 0], [0, 0, 0]]: row 0 strictly dominant, the column
    player indifferent against it: the equilibria (e0, y), y in the simplex -- a
    triangle.  LCP (c = 2): x' = (1, 0, 0), y' on y0' + y1' + y2' = 1, w = (0, 1, 1, 0, 0, 0)."""
    A = [[1, 1, 1], [0, 0, 0], [0, 0, 0]]
    sols = check_pieces(ncopt.solve(game_lcp(A, A, cost=2)))
    (p,) = sols.pieces
    assert p.dimension == 2 and p.pattern == (0, 3, 4, 5)
    assert set(p.vertices) == {(1, 0, 0, 1, 0, 0), (1, 0, 0, 0, 1, 0), (1, 0, 0, 0, 0, 1)}
    assert p.contains((1, 0, 0, F(1, 3), F(1, 3), F(1, 3)))
    assert not p.contains((1, 0, 0, F(1, 2), F(1, 3), F(1, 3)))


@pytest.mark.parametrize("seed", range(6))
def test_tie_rich_games_against_the_brute_force_pieces(seed):
    """Payoffs in 1..3 (m, n <= 3): the pieces are the brute force's maximal ones and
    their vertices the game's extreme equilibria (vertex pairs of the two polyhedra, as
    tests/test_games.py derives them)."""
    rng = np.random.default_rng(100 + seed)
    m, n = (int(v) for v in rng.integers(2, 4, 2))
    lcp = game_lcp(rng.integers(1, 4, (m, n)), rng.integers(1, 4, (m, n)))
    sols = ncopt.solve(lcp)
    if sols.count < math.inf:
        assert sols.pieces == () and sols.components == () and sols.pieces_complete
        return
    check_pieces(sols)
    extreme = {tuple(map(F, s.exact)) for s in ncopt.solve(lcp, method="enumerate")}
    assert {v for p in sols.pieces for v in p.vertices} == extreme


# -- Siconos continua, random integer LCPs, the box at rest ---------------------------------
@pytest.mark.parametrize("name", ["lcp_CPS_1", "lcp_CPS_5", "lcp_inf_sol_perturbed"])
def test_siconos_continua_against_the_brute_force(name):
    """lcp_CPS_1: M = [[1, 1], [1, 1]], q = (-1, -1): the segment z1 + z2 = 1 (both w = 0).
    lcp_CPS_5: M = [[1, -1], [-1, 1]], q = (1, -1): w = (1 + z1 - z2, -1 - z1 + z2), so
    z2 = z1 + 1 -- the half-line from (0, 1) along (1, 1)."""
    lcp = read_lcp(SICONOS / f"{name}.dat")
    sols = check_pieces(ncopt.solve(lcp))
    if name == "lcp_CPS_1":
        assert [(p.vertices, p.rays) for p in sols.pieces] == [(((0, 1), (1, 0)), ())]
    if name == "lcp_CPS_5":
        assert [(p.vertices, p.rays) for p in sols.pieces] == [(((0, 1),), ((1, 1),))]
        assert not sols.components[0].bounded


@pytest.mark.parametrize("name", ["lcp_CPS_2", "lcp_CPS_3", "lcp_CPS_4", "lcp_deudeu"])
def test_finite_siconos_sets_have_no_pieces(name):
    sols = ncopt.solve(read_lcp(SICONOS / f"{name}.dat"))
    assert sols.count < math.inf and sols.pieces == () and sols.pieces_complete
    assert brute_pieces(sols.lcp) == {(frozenset({tuple(map(F, s.exact))}), frozenset())
                                      for s in sols}


def test_random_integer_lcps_against_the_brute_force_pieces():
    """Entries in [-2, 2], k <= 4: continua, rays and isolated degenerate points."""
    seen = 0
    for seed in range(120):
        lcp = random_integer_lcp(seed, max_k=4)
        sols = ncopt.solve(lcp)
        if sols.count < math.inf:
            continue
        seen += 1
        check_pieces(sols)
    assert seen >= 8


BOX = PROBLEMS / "box_pushed.py"


def test_box_at_rest_is_one_segment_of_friction_splits():
    """problems/box_pushed.py at P = 2 (h = 0.5, mu = 0.5, m = 1, a = b = 0.5): both corners
    stick with N_L = (m g - h P / a) / 2 and N_R = (m g + h P / a) / 2 fixed and only
    F_L + F_R = -P determined, |F_i| <= mu N_i: the segment from F_L = -mu N_L
    (F_R = -P + mu N_L) to F_R = -mu N_R (F_L = -P + mu N_R).  In LCP variables (y = N_L,
    N_R, lambda_L, 0, lambda_R, 0 with lambda = F + mu N) it is one bounded segment of
    pattern {left, right, left.t+, right.t+}; accelerations 0 at both vertices (unique),
    reactions fixed, tangential reactions varying -- as ``Solutions.unique`` says."""
    prob = ncopt.load_scene(BOX).problem(P=2.0)
    sols = ncopt.solve(prob)
    assert not ncopt.as_problem(prob).solving_basis  # pieces in y, x of (2.3) = z, w
    check_pieces(sols)
    (p,) = sols.pieces
    names = prob.pair_names
    assert p.dimension == 1 and p.bounded
    assert [names[i] for i in p.pattern] == ["left", "right", "left.t+", "right.t+"]
    g, P, h, a, mu = F(9.81), F(2), F(1, 2), F(1, 2), F(1, 2)
    NL, NR = (g - h * P / a) / 2, (g + h * P / a) / 2
    want = {(-mu * NL, -P + mu * NL), (-P + mu * NR, -mu * NR)}
    got = {tuple(s.tangential_reactions) for s in p.solutions}
    assert len(got) == 2
    for ft in got:
        assert any(all(math.isclose(x, float(y), rel_tol=1e-12) for x, y in zip(ft, w, strict=True))
                   for w in want)
    for s in p.solutions:
        np.testing.assert_allclose(s.reactions, [float(NL), float(NR)], rtol=1e-12)
        assert s.accelerations.tolist() == [0.0, 0.0, 0.0]
        assert s.modes == {"left": "stick", "right": "stick"}
    assert sols.unique["accelerations"] and sols.unique["reactions"]
    assert sols.unique["tangential_reactions"] is False
    text = sols.summary(pieces=True)
    assert "tangential_reactions[left] in [-1.9525, 0.9525]" in text
    assert "accelerations[x] = 0" in text.split("fixed:")[1]


def test_mapping_with_singular_a1_has_its_pieces_in_its_own_pairs():
    """A1 = [[1, 0], [0, 0]], A2 = [[-1, 0], [-1, -1]], B = (1, 1): x1 + y1 = 1,
    y1 + y2 = 1, and x2 enters no equation.  y1 = 1 (x1 = 0, y2 = 0): x2 >= 0 is free --
    the half-line (y, x) = ((1, 0), (0, t)); y1 = 0 (x1 = 1, y2 = 1, so x2 = 0): an
    isolated point.  A1 is singular, so the solver pivots pair 1 (x2 <-> y2); the pieces
    are reported in y (z) and x (w) of (2.3) all the same."""
    dm = ncopt.DefiningMapping([[1.0, 0.0], [0.0, 0.0]], [[-1.0, 0.0], [-1.0, -1.0]],
                               [1.0, 1.0])
    assert ncopt.as_problem(dm).solving_basis == (1,)
    for method in ("enumerate", "milp"):
        sols = ncopt.solve(dm, method=method)
        assert sols.pieces_complete and len(sols.components) == 2
        point, line = sols.pieces
        assert (point.dimension, point.vertices, point.vertices_w) == (0, ((0, 1),), ((1, 0),))
        assert (line.dimension, line.vertices, line.vertices_w) == (1, ((1, 0),), ((0, 0),))
        assert line.rays == ((0, 0),) and line.rays_w == ((0, 1),)
        assert line.pattern == (0,) and point.pattern == (1,)
        assert [s.x.tolist() for s in line.solutions] == [[0.0, 0.0]]


# -- every method ---------------------------------------------------------------------------
METHODS = [("milp", {}), ("milp", {"engine": "highs"}), ("mpcc", {}), ("lemke", {}),
           ("auto", {})]


@pytest.mark.parametrize("method, options", METHODS)
def test_every_method_gives_pieces_of_the_enumeration(method, options):
    """Each method's pieces are pieces of the enumeration's (the components through what it
    found, described exactly); only a method that proves its list complete says they are
    all of them, and then they are."""
    problems = [game_lcp([[1, 1], [1, 1]], [[1, 0], [0, 1]], cost=2),
                read_lcp(SICONOS / "lcp_CPS_1.dat"), read_lcp(SICONOS / "lcp_CPS_5.dat"),
                ncopt.load_scene(BOX).problem(P=2.0)]
    for prob in problems:
        ref = ncopt.solve(prob, method="enumerate")
        sols = ncopt.solve(prob, method=method, **options)
        if not sols.solutions:
            continue  # lemke's ray termination on the game
        assert _as_sets(sols) <= _as_sets(ref)
        if sols.pieces_complete:
            assert ncopt.method_info(sols.method).proves_complete and sols.complete
            assert _as_sets(sols) == _as_sets(ref)
        elif not sols.complete:
            assert "does not prove" in sols.info["pieces"]["message"]


def test_a_degenerate_point_found_by_lemke_reveals_its_continuum():
    """lcp_CPS_1: Lemke stops at z = (0, 1) (w = (0, 0): pair 0 degenerate) whose own
    pattern carries only that point; the patterns through it carry the segment."""
    sols = ncopt.solve(read_lcp(SICONOS / "lcp_CPS_1.dat"), method="lemke")
    assert sols.status is ncopt.Status.CONTINUUM and not sols.complete
    assert [p.vertices for p in sols.pieces] == [((0, 1), (1, 0))]
    assert not sols.pieces_complete


# -- cut short, and what results say ---------------------------------------------------------
def test_description_honours_the_deadline_and_the_degeneracy_cap():
    lcp = game_lcp([[1, 1], [1, 1]], [[1, 0], [0, 1]], cost=2)
    pts = [(s.exact, s.exact_w) for s in ncopt.solve(lcp)]
    full = describe(lcp, pts)
    assert full.complete and full.message is None and len(full.pieces) == 3
    cut = describe(lcp, pts, deadline=Deadline(0.0))
    assert not cut.complete and "time_limit" in cut.message
    capped = describe(lcp, pts, max_degenerate=0)
    assert not capped.complete and "z = w = 0" in capped.message


def test_solve_gives_the_description_what_is_left_of_the_time_limit(monkeypatch):
    """The description runs within ``time_limit`` minus the method's time; cut short, the
    result says so and does not claim all the pieces."""
    import ncopt.solvers.continua as continua

    seen = []
    real = continua.describe

    def spy(lcp, points, *, deadline=None, **kw):
        seen.append(deadline.remaining())
        return real(lcp, points, deadline=Deadline(0.0), **kw)  # as if the time ran out

    monkeypatch.setattr(continua, "describe", spy)
    sols = ncopt.solve(read_lcp(SICONOS / "lcp_CPS_1.dat"), method="enumerate", time_limit=5.0)
    assert seen and 0 < seen[0] <= 5.0 - sols.time
    assert sols.complete and not sols.pieces_complete and sols.pieces == ()
    assert "time_limit" in sols.info["pieces"]["message"]
    assert "pieces: time_limit reached" in sols.summary()


def test_pieces_in_strict_json_and_text():
    sols = ncopt.solve(read_lcp(SICONOS / "lcp_CPS_5.dat"))
    d = json.loads(json.dumps(sols.as_dict(), allow_nan=False))
    (p,) = d["pieces"]
    assert p["dimension"] == 1 and p["bounded"] is False and p["kind"] == "continuum"
    assert p["exact_vertices"] == [["0", "1"]] and p["exact_rays"] == [["1", "1"]]
    assert p["pattern"] == {"index_set": [0, 1], "contacts": None}
    assert p["degenerate_pairs"] == {"index_set": [], "contacts": None}
    assert d["components"] == [{"pieces": [0], "dimension": 1, "bounded": False}]
    assert d["pieces_complete"] is True and d["count"] is None and d["continuum"] is True
    assert sols.summary().startswith("infinitely many solutions (a continuum: 1 piece "
                                     "(dimension 1) in 1 component, all of them;")
    text = sols.summary(pieces=True)
    assert "ray 1: z + t (1, 1), w + t (0, 0), t >= 0" in text and "z[1] >= 1" in text
    box = ncopt.solve(ncopt.load_scene(BOX).problem(P=2.0)).as_dict()
    (bp,) = box["pieces"]
    assert bp["pattern"]["contacts"] == ["left", "right", "left.t+", "right.t+"]
    assert [F(v) for v in bp["exact_vertices"][0]] == list(
        ncopt.solve(ncopt.load_scene(BOX).problem(P=2.0)).pieces[0].vertices[0])
    assert set(bp["solutions"][0]["reactions"]) == {"left", "right"}
    finite = ncopt.solve(ncopt.LCP([[2.0]], [-1.0])).as_dict()
    assert finite["pieces"] == [] and finite["components"] == []


def test_cli_prints_what_varies_and_json_has_the_pieces(capsys):
    from ncopt.cli import main

    assert main(["solve", str(BOX), "--set", "P=2.0"]) == 0
    out = capsys.readouterr().out
    assert "piece 1: dimension 1 (a segment); pattern {left, right, left.t+, right.t+}" in out
    assert "varies: " in out and "tangential_reactions[right] in [-2.9525, -0.0475]" in out
    assert "solution 1:" not in out  # no identical representatives
    assert "component 1: piece 1 (dimension 1, bounded)" in out
    assert "tangential reactions vary, accelerations unique" in out
    assert main(["solve", str(BOX), "--set", "P=2.0", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["pieces"]) == 1 and d["pieces"][0]["dimension"] == 1
