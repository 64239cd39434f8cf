"""Hostile audit of classify / adversarial_loads (issues 4 and 12), against an independent
exact brute force.

The oracle below counts the solutions of ``w = M z + q`` by their exact supports, in
plain Fractions (no ncopt code): for z's support a and w's support b (disjoint), the
solutions with exactly those supports solve ``M[~b, a] z_a = -q[~b]`` with ``z_a > 0``
and ``(M z + q)_b > 0``.  A unique solution of the equations is one solution when it
meets the strict inequalities; a solution set of positive dimension that meets them is
relatively open in its affine hull, hence a continuum (decided by Fourier-Motzkin on
the strict system).  Every solution has exactly one pair (a, b), so the count is exact.

For k = 2 the count spectrum is found without any angular sort: every open sector of
the plane between generator rays (e_i and -M e_i) is bounded by some ray u, so the
points ``u +- eps perp(u)`` with eps = 2^-12000 |u| (far below any angle between two
distinct rays of float data) meet every sector; each is checked to lie on no ray's
line, so its count is a generic count.  Together these counts are the spectrum.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as F

import numpy as np
import pytest

import ncopt


# -- the independent oracle ----------------------------------------------------------------
def _solve_affine(A, b):
    """x0 and a null-space basis of ``A x = b`` (exact Gauss-Jordan), None if inconsistent."""
    m, n = len(A), len(A[0]) if A else 0
    R = [list(map(F, A[i])) + [F(b[i])] for i in range(m)]
    piv, r = [], 0
    for c in range(n):
        p = next((i for i in range(r, m) if R[i][c] != 0), None)
        if p is None:
            continue
        R[r], R[p] = R[p], R[r]
        R[r] = [v / R[r][c] for v in R[r]]
        for i in range(m):
            if i != r and R[i][c] != 0:
                f = R[i][c]
                R[i] = [x - f * y for x, y in zip(R[i], R[r], strict=True)]
        piv.append(c)
        r += 1
        if r == m:
            break
    if any(R[i][n] != 0 for i in range(r, m)):
        return None
    x0 = [F(0)] * n
    for i, c in enumerate(piv):
        x0[c] = R[i][n]
    basis = []
    for f in (c for c in range(n) if c not in piv):
        v = [F(0)] * n
        v[f] = F(1)
        for i, c in enumerate(piv):
            v[c] = -R[i][f]
        basis.append(v)
    return x0, basis


def _strictly_feasible(G, h) -> bool:
    """Is there t with ``G t > h`` (every row strict)?  Fourier-Motzkin, exact."""
    rows = [(list(map(F, g)), F(v)) for g, v in zip(G, h, strict=True)]
    for j in range(len(G[0]) if G else 0):
        pos = [r for r in rows if r[0][j] > 0]
        neg = [r for r in rows if r[0][j] < 0]
        rows = [r for r in rows if r[0][j] == 0] + [
            ([-gn[j] * x + gp[j] * y for x, y in zip(gp, gn, strict=True)],
             -gn[j] * hp + gp[j] * hn) for gp, hp in pos for gn, hn in neg]
    return all(v < 0 for _, v in rows)


def brute_count(M, q):
    """Number of solutions of ``w = M z + q`` (math.inf for a continuum), exactly."""
    k = len(q)
    M = [[F(v) for v in row] for row in M]
    q = [F(v) for v in q]
    count = 0
    for size in range(k + 1):
        for a in itertools.combinations(range(k), size):
            rest = [i for i in range(k) if i not in a]
            for bs in range(len(rest) + 1):
                for b in itertools.combinations(rest, bs):
                    eq = [i for i in range(k) if i not in b]  # w_i = 0 there
                    if a:
                        res = _solve_affine([[M[i][j] for j in a] for i in eq],
                                            [-q[i] for i in eq])
                        if res is None:
                            continue
                        x0, basis = res
                    elif any(q[i] != 0 for i in eq):
                        continue
                    else:
                        x0, basis = [], []
                    G = [[v[t] for v in basis] for t in range(len(a))]
                    h = [-x0[t] for t in range(len(a))]
                    for i in b:
                        G.append([sum(M[i][j] * v[t] for t, j in enumerate(a)) for v in basis])
                        h.append(-sum(M[i][j] * x0[t] for t, j in enumerate(a)) - q[i])
                    if basis:
                        if _strictly_feasible(G, h):
                            return math.inf
                    elif all(v < 0 for v in h):
                        count += 1
    return count


def _cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def _rays(M):
    g = [(F(1), F(0)), (F(0), F(1)), (-F(M[0][0]), -F(M[1][0])), (-F(M[0][1]), -F(M[1][1]))]
    return [v for v in g if v != (0, 0)]


def spectrum_k2(M) -> dict:
    """count -> a generic exact load with that count, for every sector (module docstring)."""
    out = {}
    rays = _rays(M)
    for u in rays:
        m = max(abs(u[0]), abs(u[1]))
        eps = F(1, 2 ** 12000)
        for s in (1, -1):
            p = (u[0] - s * eps * u[1], u[1] + s * eps * u[0])
            assert all(_cross(p, g) != 0 for g in rays) and m
            out.setdefault(brute_count(M, p), p)
    return out


def exact(M):
    return [[F(float(v)) for v in row] for row in np.asarray(M, dtype=float)]


def test_oracle_on_hand_cases():
    """The oracle itself, on counts derived by hand: M = [[1, 2], [2, 1]], q = (-1, -1)
    has z = (1, 0), (0, 1), (1/3, 1/3) (three); M = [[0]] has a continuum at q = 0, one
    solution at q > 0, none at q < 0; M = [[1, -1], [-1, 1]], q = (-1, 1) has w1 = -w2,
    so w = 0 and z1 = z2 + 1: a continuum; M = [[-1]], q = 1: z = 0 and z = 1."""
    assert brute_count([[1, 2], [2, 1]], [-1, -1]) == 3
    assert [brute_count([[0]], [v]) for v in (0, 1, -1)] == [math.inf, 1, 0]
    assert brute_count([[1, -1], [-1, 1]], [-1, 1]) == math.inf
    assert brute_count([[-1]], [1]) == 2


# -- bugs found by the audit ---------------------------------------------------------------
@pytest.mark.parametrize("scale", [2.0 ** -1000, 2.0 ** 1000, 2.0 ** -1070])
def test_no_solution_certificate_of_a_power_of_two_scaled_double_fold(scale):
    """``adversarial_loads(LCP(-s I))`` raised OverflowError for s = 2^-1000: the Farkas
    certificate measured each facet's depth with floats of ``B_a^-1`` (entries 2^1000).

    Derivation: every cone of M = -s I (s > 0) is spanned by positive multiples of e1,
    e2, so all four are the closed first quadrant.  Loads inside it have 4 solutions,
    loads outside none: counts (0, 4).  Scaling M by s > 0 changes no cone, so the
    loads, margins and counts must equal those of s = 1 exactly: the deepest
    no-solution load in the sense of the docstring (one facet of each cone violated
    by r) is (-1, 0) or (0, -1) with r = 1, the 4-solution load is the bisector with
    r = 1/sqrt(2)."""
    base = ncopt.adversarial_loads(ncopt.LCP(-np.eye(2), [0.0, 0.0]))
    adv = ncopt.adversarial_loads(ncopt.LCP(-scale * np.eye(2), [0.0, 0.0]))
    assert adv.counts == base.counts == (0, 4)
    for a, b in ((adv.multiple, base.multiple), (adv.no_solution, base.no_solution)):
        assert a.exact == b.exact and a.margin == b.margin and a.count == b.count
    assert adv.no_solution.margin <= 1.0 and adv.no_solution.certificate.verify()
    assert brute_count(-np.eye(2), adv.no_solution.exact) == 0
    assert brute_count(-np.eye(2), adv.multiple.exact) == 4


def _cones_k2(M):
    """(generators, det) of the four complementary cones: e_i off the support, -M e_i on."""
    M = [[F(v) for v in row] for row in M]
    out = []
    for mask in range(4):
        g = [(-M[0][i], -M[1][i]) if (mask >> i) & 1 else (F(int(i == 0)), F(int(i == 1)))
             for i in range(2)]
        out.append((g, _cross(g[0], g[1])))
    return out


def _coefficients(g, det, q):
    """lam with q = lam0 g0 + lam1 g1 (Cramer)."""
    return (_cross(q, g[1]) / det, _cross(g[0], q) / det)


def _far(g, q, r) -> bool:
    """The distance from q to the line through g is at least r (exact, squared)."""
    return _cross(g, q) ** 2 >= r * r * (g[0] ** 2 + g[1] ** 2)


def ball_inside_its_cones(M, q, r) -> bool:
    """Every load within r of q lies in each closed cone that holds q: q is at distance
    >= r from both facet lines of each such cone."""
    for g, det in _cones_k2(M):
        if det and min(_coefficients(g, det, q)) >= 0:
            if not (_far(g[0], q, r) and _far(g[1], q, r)):
                return False
    return True


def ball_outside_every_cone(M, q, r) -> bool:
    """Every cone is separated from the ball: a facet line with a negative coefficient
    (the cone on its other side) at distance >= r, or, for a singular cone (a ray or a
    line), its line at distance >= r."""
    for g, det in _cones_k2(M):
        if det:
            lam = _coefficients(g, det, q)
            if not any(lam[i] < 0 and _far(g[1 - i], q, r) for i in range(2)):
                return False
        else:
            u = next((v for v in g if v != (0, 0)), None)
            if u is not None and not _far(u, q, r):
                return False
    return True


@pytest.mark.parametrize("M", [
    [[-1.0, -1.0], [-1.0, -1.0]], [[-1.0, 3.0], [1.0, 3.0]], [[1.0, 3.0], [1.0, 0.0]],
    [[-1.0, -1.0], [-1.0, 1.0]], [[0.0, -1.0], [0.0, -1.0]], [[3.0, 0.0], [1.0, -1.0]],
])
def test_cell_margins_are_rounded_down(M):
    """The margin is "the radius of the ball around q on which every load has at least
    count solutions (none)"; the cell path measured it with float unit rows, rounded to
    nearest, and for these matrices it exceeded the exact distance by 1-2 ulps (the
    multiple load of [[-1, 3], [1, 3]], the no-solution load of [[-1, -1], [-1, -1]],
    ...), so the claim was false at the ball's rim.

    Checked exactly at the exact load: the squared distance from q to the line of each
    relevant facet is at least margin^2 (the distance from q to the line through g is
    |g x q| / |g|), and the count at q is the brute-force count."""
    adv = ncopt.adversarial_loads(ncopt.LCP(np.array(M), [0.0, 0.0]))
    Mx = exact(M)
    assert adv.multiple is not None or adv.no_solution is not None
    if adv.multiple is not None:
        a = adv.multiple
        assert brute_count(Mx, a.exact) == a.count >= 2
        assert a.margin > 0 and ball_inside_its_cones(Mx, a.exact, F(a.margin))
    if adv.no_solution is not None:
        a = adv.no_solution
        assert brute_count(Mx, a.exact) == 0
        assert a.margin > 0 and ball_outside_every_cone(Mx, a.exact, F(a.margin))


@pytest.mark.parametrize("x", [F(3, 2 ** 1075), F(5, 2 ** 1100), F(7, 2 ** 1040),
                               F(2 ** 2048 - 1), F(1, 3)])
def test_sqrt_down_is_a_lower_bound_below_the_normal_range(x):
    """``sqrt_down(x)`` (every exact margin goes through it) took ``float(x)``, which is
    rounded to nearest and, for a subnormal x, has little relative accuracy left: x =
    3 2^-1075 = 1.5 2^-1074 rounds to 2^-1073 (ties to even), so the "rounded down"
    root was 3.14e-162 > sqrt(x) = 2.72e-162.  A lower bound must satisfy
    ``r^2 <= x`` exactly; it should also be tight (within 2^-40 relative) while sqrt(x)
    is a normal float."""
    from ncopt.analysis.adversary.load_search import sqrt_down

    r = sqrt_down(x)
    assert F(r) ** 2 <= x
    assert F(r) ** 2 >= x * (1 - F(1, 2 ** 40))


def test_cusp_wedge_of_angle_2_to_minus_552_gets_its_three_solution_load():
    """M = [[1, 1], [c, c (1 - 2^-52)]], c = 2^-500: a11, a22 > 0, a12 > 0 and det =
    c (1 - 2^-52) - c = -2^-552 < 0, case b, a cusp (1, 3).  s1 = -(1, c) and s2 =
    -(1, c (1 - 2^-52)) are parallel to within an angle of about 2^-552, and the three
    solutions live in that wedge, so the deepest 3-solution unit load has a margin near
    sin(2^-553) ~ 3.4e-167, whose square is subnormal.  The load must be found (the
    cell enumeration proves it exists), have 3 solutions by brute force and a margin
    that is a true radius."""
    c = 2.0 ** -500
    M = [[1.0, 1.0], [c, c * (1 - 2.0 ** -52)]]
    s = ncopt.classify(ncopt.LCP(np.array(M), [0.0, 0.0]))
    assert (s.kind, s.case, s.counts) == ("cusp", "b", (1, 3))
    adv = ncopt.adversarial_loads(ncopt.LCP(np.array(M), [0.0, 0.0]))
    a = adv.multiple
    assert a.count == 3 == brute_count(exact(M), a.exact)
    assert 0 < a.margin < 2.0 ** -552
    assert ball_inside_its_cones(exact(M), a.exact, F(a.margin))
    assert adv.no_solution is None  # degree 1: every load has a solution


def _cross3(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def family_spectrum_k3(M, q0, D) -> set:
    """Counts along the line ``q0 + D t`` (k = 3, one direction), independently: the
    count changes only where the line crosses a plane spanned by two generators (e_i,
    -M e_i; a superset of the facet planes and of the singular cones' spans), at the
    exact roots t = -n.q0 / n.D; it is constant between them, so the brute-force counts
    at the midpoints and beyond the extreme roots are the family's spectrum."""
    k = 3
    M = [[F(v) for v in row] for row in M]
    gens = [tuple(F(int(i == j)) for i in range(k)) for j in range(k)] + \
        [tuple(-M[i][j] for i in range(k)) for j in range(k)]
    normals = {n for a, b in itertools.combinations(gens, 2) if any(n := _cross3(a, b))}
    q0, D = [F(v) for v in q0], [F(v) for v in D]
    # a plane holding the whole line is crossed nowhere (the family lies on those cones'
    # boundaries, and the brute force counts distinct solutions there)
    normals = {n for n in normals if any(sum(map(lambda x, y: x * y, n, v)) for v in (q0, D))}
    roots = sorted({-sum(map(lambda x, y: x * y, n, q0)) / sum(map(lambda x, y: x * y, n, D))
                    for n in normals if sum(map(lambda x, y: x * y, n, D)) != 0})
    ts = [roots[0] - 1, roots[-1] + 1] + [(a + b) / 2 for a, b in
                                          zip(roots, roots[1:], strict=False)] \
        if roots else [F(0)]
    out = set()
    for t in ts:
        q = [a + t * b for a, b in zip(q0, D, strict=True)]
        assert all(sum(map(lambda x, y: x * y, n, q)) != 0 for n in normals)
        out.add(brute_count(M, q))
    return out


@pytest.mark.parametrize("scale", [1.0, 2.0 ** -1070, 2.0 ** 1000, 2.0 ** -600])
def test_affine_family_at_any_power_of_two_scale(scale):
    """A family ``q0 + D t`` with q0 and D scaled by one power of two is the same set of
    loads up to a positive factor, so its counts and unit loads must not change.  At
    2^-1070 (subnormal data) the float least squares judged q0 = (1, 1, 2) to lie in
    span(D) = span((2, 2, -2)), dropped q0 from the family and reported counts (0, 1)
    instead of (0, 2, 4); at 2^1000 cvxpy was handed NaN rows and raised ValueError.

    The spectrum is derived independently (:func:`family_spectrum_k3`): M =
    [[-2, 2, 0], [-1, 2, 0], [-1, -2, -2]] along (1 + 2t, 1 + 2t, 2 - 2t)."""
    from ncopt.analysis.adversary import LoadFamily

    M = [[-2.0, 2.0, 0.0], [-1.0, 2.0, 0.0], [-1.0, -2.0, -2.0]]
    q0, D = [1.0, 1.0, 2.0], [2.0, 2.0, -2.0]
    truth = family_spectrum_k3(M, q0, D)
    assert truth == {0, 2, 4}
    lcp = ncopt.LCP(np.array(M), np.zeros(3))
    fam = LoadFamily(np.array(q0) * scale, np.array(D).reshape(3, 1) * scale)
    with np.errstate(all="raise"):  # no float of the family may overflow or vanish
        adv = ncopt.adversarial_loads(lcp, vary=fam)
    assert set(adv.counts) == truth
    base = ncopt.adversarial_loads(lcp, vary=LoadFamily(q0, np.array(D).reshape(3, 1)))
    for a, b in ((adv.multiple, base.multiple), (adv.no_solution, base.no_solution)):
        assert a.exact == b.exact and a.margin == b.margin
    assert adv.multiple.count == 4 == brute_count(exact(M), adv.multiple.exact)
    assert brute_count(exact(M), adv.no_solution.exact) == 0
    # the family coordinate: q is a positive multiple of q0 + D t (of the user's data)
    t = adv.multiple.t[0]
    member = np.array(q0) + np.array(D) * t
    assert np.allclose(member / np.linalg.norm(member), adv.multiple.q, atol=1e-9)


@pytest.mark.parametrize("scale", [2.0 ** 700, 2.0 ** -700, 2.0 ** -1060])
def test_batch_classification_of_scaled_matrices(scale):
    """``classify_k2_batch`` (the sweeps' fast path) computed ``a d - b c`` in floats of
    the raw entries: for M = 2^700 [[1, 2], [1, 1]] both products overflow, inf - inf
    = nan, and the point came out "regular" and *not* doubtful, although a11, a22 > 0,
    a12 > 0 and det = -1 < 0 is case b, a cusp; near 2^-1060 the products vanish.  A
    positive factor changes no sign, so every point must get the kind, case and doubt
    flag of the unscaled matrix (doubtful points the sweep decides exactly; flagging
    all of them, as the underflow did, would only be slow); the unscaled answers are
    those of the exact classify."""
    from ncopt.analysis.sectors import classify_k2_batch

    vals = (-2.0, -1.0, 0.0, 1.0, 3.0)
    Ms = np.array([np.reshape(e, (2, 2)) for e in itertools.product(vals, repeat=4)])
    kind1, case1, doubt1 = classify_k2_batch(Ms)
    with np.errstate(over="raise", invalid="raise"):  # no inf - inf any more
        kind, case, doubt = classify_k2_batch(Ms * scale)
    assert not (doubt & ~doubt1).any() and not (doubt1 & ~doubt).any()
    ok = ~doubt
    assert (kind[ok] == kind1[ok]).all() and (case[ok] == case1[ok]).all()
    for t in np.flatnonzero(ok)[::7]:
        s = ncopt.classify(ncopt.LCP(Ms[t], [0.0, 0.0]))
        assert (s.kind, s.case or "") == (kind1[t], case1[t])
    assert (kind[0], case[0]) == (kind1[0], case1[0])
    big = classify_k2_batch(np.array([[[1.0, 2.0], [1.0, 1.0]]]) * scale)
    assert (big[0][0], big[1][0], bool(big[2][0])) == ("cusp", "b", False)


# -- permanent independent checks ----------------------------------------------------------
def _k2_grid(values):
    return [[[F(e[0]), F(e[1])], [F(e[2]), F(e[3])]]
            for e in itertools.product([F(float(v)) for v in values], repeat=4)]


def _is_degenerate(M) -> bool:
    return M[0][0] == 0 or M[1][1] == 0 or M[0][0] * M[1][1] == M[0][1] * M[1][0]


def _check_classification_k2(M):
    """classify against the brute force: the spectrum, the kind (regular iff every
    principal minor is positive, degenerate iff one vanishes, else by the counts:
    fold {0, 2}, cusp {1, 3}, double fold {0, 2, 4} or {0, 4}), each witness, each
    sector's load and, for degenerate problems, the continuum load."""
    s = ncopt.classify(ncopt.LCP(np.array([[float(v) for v in r] for r in M]), [0.0, 0.0]))
    spec = spectrum_k2(M)
    assert s.counts == tuple(sorted(spec)), (M, s.counts, sorted(spec))
    det = M[0][0] * M[1][1] - M[0][1] * M[1][0]
    if _is_degenerate(M):
        assert s.kind == "degenerate" and s.degree is None
        assert brute_count(M, s.continuum_load) == math.inf
    elif M[0][0] > 0 and M[1][1] > 0 and det > 0:
        assert (s.kind, s.counts, s.degree) == ("regular", (1,), 1)
    else:
        kind = {(0, 2): "fold", (1, 3): "cusp", (0, 2, 4): "double_fold",
                (0, 4): "double_fold"}[s.counts]
        assert s.kind == kind
    for count, load in s.witnesses.items():
        assert brute_count(M, load) == count
    for sec in s.sectors:
        assert brute_count(M, sec.load) == sec.count


@pytest.mark.parametrize("part", range(4))
def test_k2_every_sign_pattern_against_the_brute_force(part):
    """All 4^4 matrices with entries in {-1, 0, 1, 3} (a quarter per test): every sign
    pattern of a11, a12, a21, a22, zeros included (zero rows and columns, exactly
    singular blocks)."""
    for M in _k2_grid((-1.0, 0.0, 1.0, 3.0))[part::4]:
        _check_classification_k2(M)


def test_k2_extreme_and_one_ulp_entries_against_the_brute_force():
    """Entries near the ends of the float range (angles between rays far below any
    float resolution) and entries one ulp apart (determinants of 2^-52)."""
    for M in _k2_grid((-1e300, -5e-324, 0.0, 1.0))[::7] + \
            _k2_grid((1.0, 1.0000000000000002, -1.0, -0.9999999999999999))[::5]:
        _check_classification_k2(M)


def _thin_is_said(adv, a, M):
    """Margin 0 only for a region thinner than the float range: said in the notes, and
    the exact load is generic (on no ray's line)."""
    if a.margin == 0:
        assert any("thinner than the float range" in n for n in adv.notes)
        assert all(_cross(a.exact, g) != 0 for g in _rays(M))


def _check_adversary_k2(M):
    """adversarial_loads against the brute force: a several-solution load exists iff
    the spectrum reaches 2 and has the largest count; a no-solution load exists iff 0
    is in the spectrum; each load's count is the brute force's at its exact value and
    its margin is a true radius (exact ball checks)."""
    adv = ncopt.adversarial_loads(ncopt.LCP(np.array([[float(v) for v in r] for r in M]),
                                            [0.0, 0.0]))
    spec = spectrum_k2(M)
    top = max(c for c in spec if c != math.inf)
    assert (adv.multiple is not None) == (top >= 2)
    if adv.multiple is not None:
        a = adv.multiple
        assert a.count == top == brute_count(M, a.exact)
        assert a.margin >= 0 and ball_inside_its_cones(M, a.exact, F(a.margin))
        _thin_is_said(adv, a, M)
    assert (adv.no_solution is not None) == (0 in spec)
    if adv.no_solution is not None:
        a = adv.no_solution
        assert brute_count(M, a.exact) == 0 and a.certificate.verify()
        assert a.margin >= 0 and ball_outside_every_cone(M, a.exact, F(a.margin))
        _thin_is_said(adv, a, M)
    assert adv.verify()
    assert adv.counts == tuple(sorted(spec))


def test_k2_adversarial_loads_against_the_brute_force():
    """Every 13th matrix of the {-1, 0, 1, 3} grid (folds, cusps, double folds,
    degenerate ones); the scratch run of this audit checked all 256 and 800 more with
    entries in {-2, -1, -1/3, 0, 1/2, 1, 3}."""
    for M in _k2_grid((-1.0, 0.0, 1.0, 3.0))[1::13]:
        _check_adversary_k2(M)


def spectrum_k3(M) -> set:
    """The count spectrum of a k = 3 integer M, independently of ncopt's arrangement.

    Planes: every span of two generators (e_i, -M e_i), a superset of the facet planes
    and of the singular cones' spans.  Each open cell of their arrangement has an
    extreme ray on a line r where two planes meet; around r the cells are the sectors
    of the planes through r, seen in the plane spanned by a = r x e_j, b = r x a.  Each
    such sector is bounded by the trace t = (n.b) a - (n.a) b of one plane n through
    r, so the points r + e (+-t +- e' s), s = (n.a) a + (n.b) b, e = 2^-200, e' =
    2^-400 (far below every gap of small integer data), meet every cell; each is
    checked to lie on no plane, so its brute-force count is a generic count."""
    k = 3
    gens = [tuple(int(i == j) for i in range(k)) for j in range(k)] + \
        [tuple(-M[i][j] for i in range(k)) for j in range(k)]

    def prim(v):
        g = math.gcd(*v)
        v = tuple(x // g for x in v)
        return v if next(x for x in v if x) > 0 else tuple(-x for x in v)

    def dot3(u, v):
        return sum(x * y for x, y in zip(u, v, strict=True))

    planes = list({prim(n) for a, b in itertools.combinations(gens, 2)
                   if any(n := _cross3(a, b))})
    if len(planes) < 2:
        points = [(1, 0, 0)] if not planes else [planes[0], tuple(-x for x in planes[0])]
    else:
        lines = {prim(r) for n1, n2 in itertools.combinations(planes, 2)
                 if any(r := _cross3(n1, n2))}
        e1, e2 = F(1, 2 ** 200), F(1, 2 ** 400)
        points = []
        for r0 in lines:
            for r in (r0, tuple(-x for x in r0)):
                j = min(range(3), key=lambda i: abs(r[i]))
                a = _cross3(r, tuple(int(i == j) for i in range(3)))
                b = _cross3(r, a)
                for n in planes:
                    if dot3(n, r):
                        continue
                    t = tuple(dot3(n, b) * x - dot3(n, a) * y for x, y in zip(a, b, strict=True))
                    s = tuple(dot3(n, a) * x + dot3(n, b) * y for x, y in zip(a, b, strict=True))
                    for st, ss in itertools.product((1, -1), repeat=2):
                        points.append(tuple(x + e1 * (st * y + ss * e2 * z)
                                            for x, y, z in zip(r, t, s, strict=True)))
    out = set()
    for p in points:
        assert all(dot3(n, p) != 0 for n in planes)
        out.add(brute_count(M, p))
    return out


@pytest.mark.parametrize("seed", range(6))
def test_k3_spectrum_against_an_independent_cell_walk(seed):
    """Random integer 3 x 3 matrices (entries -2..2, the odd ones with a zero row):
    classify's exact spectrum equals :func:`spectrum_k3`, and its witnesses and
    continuum load hold under the brute force."""
    rng = np.random.default_rng(100 + seed)
    M = rng.integers(-2, 3, size=(3, 3))
    if seed % 2:
        M[rng.integers(3)] = 0
    Ml = [[int(v) for v in row] for row in M]
    s = ncopt.classify(ncopt.LCP(M.astype(float), np.zeros(3)))
    assert s.counts_exact and set(s.counts) == spectrum_k3(Ml)
    for count, load in s.witnesses.items():
        assert brute_count(Ml, load) == count
    if s.kind == "degenerate":
        assert brute_count(Ml, s.continuum_load) == math.inf


@pytest.mark.parametrize("blocks, truth", [
    (("b", "b", "fold"), {0, 2, 6, 18}),
    (("h", "h", "regular"), {1, 3, 9}),
    (("f", "f", "regular"), {0, 4, 8, 16}),
])
def test_k5_count_bounds_contain_the_product_spectrum(blocks, truth):
    """A block-diagonal LCP solves block by block, so its spectrum is the set of
    products of the blocks' spectra (b: cusp {1, 3}; h: cusp {1, 3}, degree -1; f:
    double fold {0, 2, 4}; fold [[-1]]: {0, 2}; regular [[2]]: {1}).  With max_k = 4,
    k = 5 gets bounds: the counts it names must be true counts, its upper bound at
    least the largest one, and an exact claim must be the truth; permuted and scaled by
    powers of two (D P M P^T D, D positive diagonal), which keeps the spectrum."""
    from scipy.linalg import block_diag

    parts = {"b": [[1.0, 2.0], [2.0, 1.0]], "h": [[-1.0, 2.0], [2.0, -1.0]],
             "f": [[-1.0, -0.5], [-0.5, -1.0]], "fold": [[-1.0]], "regular": [[2.0]]}
    M = block_diag(*[np.array(parts[b]) for b in blocks])
    rng = np.random.default_rng(len(truth))
    P = np.eye(5)[rng.permutation(5)]
    D = np.diag(2.0 ** rng.integers(-3, 4, 5))
    s = ncopt.classify(ncopt.LCP(D @ P @ M @ P.T, np.zeros(5)), max_k=4, time_limit=30)
    assert set(s.counts_lower) <= truth and s.count_upper >= max(truth)
    if s.counts_exact:
        assert set(s.counts) == truth


@pytest.mark.parametrize("M", [
    [[-5e-324, 1e308], [-1e308, 5e-324]],
    [[5e-324, -1e308], [1e308, -5e-324]],
    [[0.0, 5e-324], [1e308, 1e308]],
])
def test_a_region_thinner_than_the_float_range_still_gets_its_load(M):
    """adversarial_loads raised SolverError ("no exact load with 3 solutions could be
    confirmed, although the cell enumeration found one") here.

    M = [[-5e-324, 1e308], [-1e308, 5e-324]]: a11 < 0 < a22, det = 1e616 - 2.5e-647 > 0
    and a12 > 0, case d, a cusp (1, 3) whose three solutions live between s1 = (5e-324,
    1e308) and e2' = (0, 1): a wedge of angle ~5e-632, far below the float range.  The
    second is its transpose's mirror (case d again, Remark 1), the third a degenerate
    one (a11 = 0) with a 2-solution wedge as thin.  The exact cell point is a true
    several-solution load; no positive float is at most its radius, so the margin is 0
    and the notes say why; every other check of :func:`_check_adversary_k2` holds."""
    _check_adversary_k2(exact(M))


def test_singular_A1_classification_does_not_depend_on_the_data_scale():
    """A1 = [[1, 0], [1, 0]] (singular), A2 = [[1, 1], [-1, -2]]: loads live in the
    B-plane, and scaling A1 and A2 by powers of two (here 2^-1070, 2^-1060) only scales
    the generators A1 e_i, -A2 e_i, so the cones, the kind and the counts cannot change
    (the unscaled problem is classified fine)."""
    A1 = np.array([[1.0, 0.0], [1.0, 0.0]])
    A2 = np.array([[1.0, 1.0], [-1.0, -2.0]])
    base = ncopt.classify(ncopt.DefiningMapping(A1, A2, [1.0, 0.0]))
    s = ncopt.classify(ncopt.DefiningMapping(A1 * 2.0 ** -1070, A2 * 2.0 ** -1060,
                                             [2.0 ** -1070, 0.0]))
    assert (s.kind, s.counts, s.space) == (base.kind, base.counts, base.space)


@pytest.mark.parametrize("blocks, truth", [
    (("f", "h"), {0, 2, 4, 6, 12}),
    (("b", "fold", "fold"), {0, 4, 12}),
    (("f", "f", "fold"), {0, 8, 16, 32}),
])
def test_exact_spectra_of_block_diagonal_problems(blocks, truth):
    """k = 4 (the default cell enumeration) and k = 5 (max_k = 5): the exact spectrum
    of a permuted, power-of-two scaled block-diagonal M is the set of products of the
    blocks' spectra (see :func:`test_k5_count_bounds_contain_the_product_spectrum`);
    f: {0, 2, 4}, h: {1, 3}, b: {1, 3}, fold: {0, 2}."""
    from scipy.linalg import block_diag

    parts = {"b": [[1.0, 2.0], [2.0, 1.0]], "h": [[-1.0, 2.0], [2.0, -1.0]],
             "f": [[-1.0, -0.5], [-0.5, -1.0]], "fold": [[-1.0]]}
    M = block_diag(*[np.array(parts[b]) for b in blocks])
    k = len(M)
    rng = np.random.default_rng(k)
    P = np.eye(k)[rng.permutation(k)]
    D = np.diag(2.0 ** rng.integers(-3, 4, k))
    s = ncopt.classify(ncopt.LCP(D @ P @ M @ P.T, np.zeros(k)), max_k=5, time_limit=60)
    assert s.counts_exact and set(s.counts) == truth
    assert s.verify()


def test_a_degenerate_problem_never_claims_that_no_load_has_several_solutions():
    """M = [[1, 1], [1, 1]] (Siconos' lcp_CPS_1): the cones are the first quadrant,
    cone(e2, (-1, -1)) and cone((-1, -1), e1), which tile the plane, so every generic
    load has exactly one solution: counts (1,).  But at q = (-1, -1), w1 = w2 = z1 + z2
    - 1, so every z >= 0 with z1 + z2 = 1 solves: infinitely many.  adversarial_loads
    said "most solutions: no such load" and listed "multiple" as proven absent (its
    docstring: None "when no load of the family has two or more"), which is false
    there; it must keep the generic answer but report the continuum load."""
    M = [[1.0, 1.0], [1.0, 1.0]]
    adv = ncopt.adversarial_loads(ncopt.LCP(np.array(M), [0.0, 0.0]))
    assert adv.counts == (1,) and adv.multiple is None and adv.no_solution is None
    assert not adv.proven_absent("multiple") and adv.proven_absent("no_solution")
    assert brute_count(exact(M), adv.continuum_load) == math.inf
    assert brute_count(exact(M), (-1, -1)) == math.inf
    assert "infinitely many" in adv.summary().splitlines()[1]
    d = adv.as_dict()
    assert d["absent"] == ["no_solution"] and d["exact_continuum_load"] is not None
    # a nondegenerate P-matrix still proves the absence of both
    p = ncopt.adversarial_loads(ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), [0.0, 0.0]))
    assert p.proven_absent("multiple") and p.proven_absent("no_solution")


def test_rod_family_whose_float_directions_are_parallel():
    """Painleve-Klein rod at phi = 1e-12, mu1 = mu2 = 1e150, loads Y and M free.

    By section 2 (tests/test_adversary.py: a bad load exists with Y, M free iff mu1 +
    mu2 > 2 cot phi), 2e150 > 2e12 gives one, and classify over all loads says cusp
    (1, 3).  The float A1 is singular to working precision here, so load_family raised
    numpy's LinAlgError; solved exactly, its two columns A1^-1 dB/dY, A1^-1 dB/dM still
    round to parallel floats ((5e137, 5e137) and (0.5, 0.5)), and the family was taken
    as that one line: counts (1,) "exact", "no such load" -- false.  The exact columns
    are independent, so the family is the whole load plane and its spectrum is (1, 3);
    the 3-solution load checks out under the brute force on the exact M."""
    from conftest import PROBLEMS

    scene = ncopt.load_scene(PROBLEMS / "painleve_klein.py")
    prob = scene.problem(phi=1e-12, mu1=1e150, mu2=1e150)
    q0, D = prob.load_family(("Y", "M"))
    assert abs(D[0, 0] * D[1, 1] - D[0, 1] * D[1, 0]) == 0  # parallel in floats
    adv = ncopt.adversarial_loads(prob, vary=("Y", "M"))
    assert adv.counts == (1, 3) == ncopt.classify(prob).counts
    M = [[F(int(v.p), int(v.q)) for v in row] for row in prob.lcp().exact[0].entries]
    assert brute_count(M, adv.multiple.exact) == 3 == adv.multiple.count
