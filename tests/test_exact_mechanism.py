"""Issue 19: decisions exact for the mechanism the parameters denote, at its thresholds.

A scene's problem is evaluated in floats (the fast path), but its exact data are the
scene's CasADi mechanics evaluated at the parameters' exact binary values
(``exactness == "exact"`` for a rational graph, ``"enclosed"`` -- Arb balls, decisions
confirmed on them -- with sin, cos, sqrt).  Each test derives the threshold in closed
form, evaluates it exactly (or in Arb, rigorously) at the float inputs and checks
ncopt's answer at the threshold and at the floats on each side of it.
"""

from __future__ import annotations

import math

import casadi as ca
import pytest
from conftest import PROBLEMS

import ncopt

ROD = PROBLEMS / "painleve_rod.py"
DISK = PROBLEMS / "disk_floor.py"
BOX = PROBLEMS / "box_pushed.py"


def up(x, n=1):
    for _ in range(n):
        x = math.nextafter(x, math.inf)
    return x


def down(x, n=1):
    for _ in range(n):
        x = math.nextafter(x, -math.inf)
    return x


def rod_threshold_mu(theta: float, k: float, l: float = 1.0):
    """Painleve's rod, leading end sliding (mass m, half-length l, radius of gyration k).

    Newton-Euler with the contact at the lower end, N up and friction +mu N along x
    (the end slides to -x): m x'' = mu N, m y'' = N - m g, m k^2 th'' = -l cos(th) N +
    l sin(th) mu N (moment r_x F_y - r_y F_x about the centre of (mu N, N) at
    r = (-l cos th, -l sin th)).
    The gap y - l sin th has gdd = y'' - l cos(th) th'' + l sin(th) th'^2; with the
    friction opposing the scene's slip (the end leads, problems/painleve_rod.py) this is
    gdd = (N/m) [1 + (l^2/k^2) cos th (cos th - mu sin th)] + (terms without N), and
    the coefficient vanishes at mu* = (k^2 + l^2 cos^2 th) / (l^2 sin th cos th): the
    mapping is P below, not P above.  Returned as an Arb ball (500 bits) for the exact
    float inputs.
    """
    import flint

    with flint.ctx.workprec(500):
        t, kk, ll = flint.arb(theta), flint.arb(k), flint.arb(l)
        return (kk**2 + ll**2 * t.cos()**2) / (ll**2 * t.sin() * t.cos())


def floats_around(ball):
    """The largest float below the ball and the smallest above (the ball is far
    narrower than an ulp)."""
    mid = float(ball.mid())
    lo = mid if ball > mid else down(mid)
    while not ball > lo:
        lo = down(lo)
    hi = up(lo)
    assert ball < hi
    return lo, hi


@pytest.fixture(scope="module")
def rod():
    return ncopt.load_scene(ROD)


def test_rod_mu_threshold_decided_for_the_mechanism(rod):
    """At theta = atan(2) (a float), mu* is just above float(4/3): the float
    0x1.5555555555556p+0 is below it (P: paradox-free) -- the issue's case, where the
    float LCP said 'not P' -- and the next float is above it (not P)."""
    theta, k = math.atan(2), 1.0 / math.sqrt(3.0)
    star = rod_threshold_mu(theta, k)
    lo, hi = floats_around(star)
    assert lo == float.fromhex("0x1.5555555555556p+0")
    for mu, expect in ((down(lo), True), (lo, True), (hi, False), (up(hi), False)):
        prob = rod.problem(theta=theta, mu=mu)
        assert prob.exactness == "enclosed"
        cert = ncopt.certify(prob)
        assert cert.is_p is expect, (mu.hex(), cert.reason)
        assert cert.info["confirmed_on_balls"] is True
        sols = ncopt.solve(prob)
        assert sols.complete and sols.info["confirmed_on_balls"]


def test_rod_theta_threshold_decided_for_the_mechanism(rod):
    """At mu = 1.5 the coefficient 1 + 3 cos th (cos th - mu sin th) (k^2 = 1/3, l = 1)
    vanishes where 3 mu sin th cos th = 1 + 3 cos^2 th, i.e. (dividing by cos^2 th,
    sec^2 = 1 + tan^2) tan^2 th - 3 mu tan th + 4 = 0: tan th = (4.5 -+ sqrt(4.25)) / 2
    = 1.2192 or 3.2808 -- the rod is not P between their arctangents.  (k is the float
    1/sqrt(3), so the exact roots move by ~1e-17: they are found by Newton in Arb and
    the floats around them decided by the sign of the coefficient on a ball.)"""
    import flint

    mu, k = 1.5, 1.0 / math.sqrt(3.0)
    for tan_root, inside in (((4.5 - math.sqrt(4.25)) / 2, "above"),
                             ((4.5 + math.sqrt(4.25)) / 2, "below")):
        # the root of f(th) = k^2 + cos^2 th - mu sin th cos th near atan(tan_root)
        th = math.atan(tan_root)
        with flint.ctx.workprec(300):
            kk = flint.arb(k)
            r = flint.arb(th)
            for _ in range(8):  # Newton on f, in balls (the midpoint converges)
                f = kk**2 + r.cos()**2 - mu * r.sin() * r.cos()
                df = -2 * r.cos() * r.sin() - mu * (r.cos()**2 - r.sin()**2)
                r = flint.arb((r - f / df).mid())
        lo = float(r.mid())
        lo = down(lo, 2)
        hi = up(lo, 4)
        for t in (lo, hi):
            with flint.ctx.workprec(300):
                tb = flint.arb(t)
                f = flint.arb(k)**2 + tb.cos()**2 - mu * tb.sin() * tb.cos()
            expect = f > 0  # the coefficient's sign decides P, proven on the ball
            assert f > 0 or f < 0
            cert = ncopt.certify(rod.problem(theta=t, mu=mu))
            assert cert.is_p is bool(expect), (t.hex(), inside)


@pytest.fixture(scope="module")
def disk():
    return ncopt.load_scene(DISK)


def test_disk_sticks_iff_mu_at_least_a_third(disk):
    """gt = gn = 1 (tan alpha = 1): the disk rolls iff mu >= 1/3 (derived in
    problems/disk_floor.py).  float(1/3) < 1/3: it slips, with aT = gt - 3 mu gn > 0;
    the float LCP had -3 mu rounded to -1.0 and said 'stick'.  Above: it sticks."""
    from fractions import Fraction

    third = 1 / 3
    assert Fraction(third) < Fraction(1, 3) < Fraction(up(third))
    for mu, mode in ((down(third), "slip"), (third, "slip"), (up(third), "stick"),
                     (up(third, 2), "stick")):
        prob = disk.problem(mu=mu)
        assert prob.exactness == "exact"
        sols = ncopt.solve(prob)
        assert sols.complete and sols.count == 1
        (s,) = sols.solutions
        assert s.modes == {"floor": mode}, mu.hex()
        if mode == "slip":  # F = -mu N exactly, N = m gn = 1
            assert s.tangential_reactions[0] == -mu
            assert s.reactions[0] == 1.0
        else:  # F = -m gt / 3
            assert s.tangential_reactions[0] == -1 / 3


@pytest.fixture(scope="module")
def box():
    return ncopt.load_scene(BOX)


BOX_DATA = dict(a=0.5, b=1.0, m=2.0, g=10.0)


def test_box_at_its_slide_edge_has_one_solution(box):
    """mu = 0.25, h = 1: it stays at rest iff P <= mu m g = 5 (and h P <= a m g = 10).
    At P = 5 both corners are at the edge of their cones: F_l = -mu N_l, F_r = -mu N_r
    with N_l = (m g - h P / a) / 2 = 5, N_r = 15 (moments about the centre) -- one
    solution, F = (-1.25, -3.75).  Below: the continuum of F_l + F_r = -P (static
    indeterminacy); above: both corners slip."""
    s = ncopt.solve(box.problem(mu=0.25, h=1.0, P=5.0, **BOX_DATA))
    assert s.status is ncopt.Status.SOLVED and s.complete and s.count == 1
    (sol,) = s.solutions
    assert sol.modes == {"left": "stick", "right": "stick"}
    assert sol.reactions.tolist() == [5.0, 15.0]
    assert sol.tangential_reactions.tolist() == [-1.25, -3.75]
    below = ncopt.solve(box.problem(mu=0.25, h=1.0, P=down(5.0), **BOX_DATA))
    assert below.status is ncopt.Status.CONTINUUM and below.complete
    above = ncopt.solve(box.problem(mu=0.25, h=1.0, P=up(5.0), **BOX_DATA))
    assert above.count == 1 and above.solutions[0].modes == {"left": "slip", "right": "slip"}


def test_box_at_its_tip_edge_has_one_solution(box):
    """mu = 1, h = 1: it tips iff h P > a m g = 10 (slides only above mu m g = 20).  At
    P = 10: N_l = (m g - h P / a) / 2 = 0, so F_l = 0 (the cone), F_r = -P = -10, N_r =
    20: one solution, exactly inside the cone -- not 1e-14 outside it.  Above: the left
    corner opens (the box tips about the right one)."""
    s = ncopt.solve(box.problem(mu=1.0, h=1.0, P=10.0, **BOX_DATA))
    assert s.status is ncopt.Status.SOLVED and s.complete and s.count == 1
    (sol,) = s.solutions
    assert sol.reactions.tolist() == [0.0, 20.0]
    assert sol.tangential_reactions.tolist() == [0.0, -10.0]
    above = ncopt.solve(box.problem(mu=1.0, h=1.0, P=up(10.0), **BOX_DATA))
    assert above.count == 1 and above.solutions[0].modes == {"left": "open", "right": "stick"}
    below = ncopt.solve(box.problem(mu=1.0, h=1.0, P=down(10.0), **BOX_DATA))
    assert below.status is ncopt.Status.CONTINUUM


def slanted_particle(root: bool):
    """A particle of mass 1 at (x, y) touching the line y + a x = 0 (gap g = y + a x,
    J = (a, 1)), sliding along x with friction along T = (a, 0) (the tangent
    coordinate a x; slip a > 0).  Contact space (the paper's (1.4)):
    G = J C^-1 J^T = 1 + a^2, H = -J C^-1 T^T mu sign(v) = -a^2 mu, so the 1 x 1
    block is A* = 1 + a^2 - a^2 mu: P iff mu < (1 + a^2) / a^2.  With a = 2 (rational)
    it is exactly singular at mu = 5/4 (a float); with a = sqrt(2) (an Arb ball,
    a^2 = 2 only in the limit) at mu = 3/2 -- a singular block the balls cannot prove
    singular."""
    P = ncopt.Parameters({"mu": 1.0, "s": 2.0}, nonnegative=("mu",))
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    a = ca.sqrt(P["s"]) if root else P["s"]
    contact = ncopt.Contact("line", gap=y + a * x, kind="unilateral", mu=P["mu"],
                            tangent=a * x)
    return ncopt.Scene.from_mechanics(
        name="slanted", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * (xd**2 + yd**2),
        forces=ca.vertcat(0, -1), contacts=[contact],
        state={"q": [0, 0], "qdot": [1, -a]})


def test_exactly_singular_block_rational_graph():
    """a = 2: A* = 5 - 4 mu is exactly 0 at mu = 1.25: not P (a zero minor), decided
    exactly; one ulp either side decided by its sign."""
    scene = slanted_particle(root=False)
    for mu, expect in ((down(1.25), True), (1.25, False), (up(1.25), False)):
        prob = scene.problem(mu=mu, s=2.0)
        assert prob.exactness == "exact"
        assert ncopt.certify(prob).is_p is expect


def test_singular_block_of_an_enclosed_graph_is_undecided():
    """a = sqrt(2): A* = 3 - 2 mu is 0 at mu = 1.5 for the mechanism, but its enclosure
    contains 0 at every precision: certify says undecided, naming the minor; the
    neighbours (A* = +-2 ulp) are decided.  The nearly singular block is decided on
    the balls, not guessed."""
    scene = slanted_particle(root=True)
    prob = scene.problem(mu=1.5, s=2.0)
    assert prob.exactness == "enclosed"
    cert = ncopt.certify(prob)
    assert cert.is_p is None
    assert "line" in cert.reason and "not decided" in cert.reason
    sols = ncopt.solve(prob)
    assert not sols.complete and "not decided" in sols.message
    for mu, expect in ((down(1.5), True), (up(1.5), False)):
        cert = ncopt.certify(scene.problem(mu=mu, s=2.0))
        assert cert.is_p is expect and cert.info["confirmed_on_balls"]


def test_exact_data_pickle_and_float_path_unchanged(rod):
    """The exact source pickles (worker processes) and the float view is what the
    scene evaluated."""
    import pickle

    prob = rod.problem(theta=math.atan(2), mu=1.2)
    again = pickle.loads(pickle.dumps(prob))
    assert again.exactness == "enclosed"
    assert (again.mapping().A1 == prob.mapping().A1).all()
    assert ncopt.certify(again).is_p is True


TRIPOD = PROBLEMS / "tripod_slide.py"


def tripod_closed_form(mu, H, Ty, g=9.81):
    """The tripod's LCP from its Newton-Euler derivation (problems/tripod_slide.py), in
    exact rationals at the floats' values: A = 1 1^T + b b^T + a a^T - mu H a 1^T and
    c = -g 1 - Ty a (m = Ixx = Iyy = 1), and every solution of ``w = A N + c``,
    ``0 <= N  perp  w >= 0`` by the 8 patterns (a nonsingular principal block each)."""
    import itertools
    from fractions import Fraction as Fr

    a, b = [1, -1, -1], [0, 1, -1]
    mu, H, Ty, g = Fr(mu), Fr(H), Fr(Ty), Fr(g)
    A = [[1 + b[i] * b[j] + a[i] * a[j] - mu * H * a[i] for j in range(3)] for i in range(3)]
    c = [-g - Ty * a[i] for i in range(3)]
    import flint

    out = []
    for r in range(4):
        for S in itertools.combinations(range(3), r):
            N = [Fr(0)] * 3
            if S:
                As = flint.fmpq_mat([[flint.fmpq(A[i][j].numerator, A[i][j].denominator)
                                      for j in S] for i in S])
                if As.det() == 0:
                    raise AssertionError("a singular principal block: not a float point")
                rhs = flint.fmpq_mat([[flint.fmpq(-c[i].numerator, c[i].denominator)]
                                      for i in S])
                sol = As.solve(rhs)
                for u, i in enumerate(S):
                    N[i] = Fr(int(sol[u, 0].p), int(sol[u, 0].q))
            w = [sum(A[i][j] * N[j] for j in range(3)) + c[i] for i in range(3)]
            if all(v >= 0 for v in N) and all(w[i] >= 0 for i in range(3) if i not in S):
                out.append(N)
    return A, out


@pytest.mark.parametrize("H", [1.3, 0.3])
def test_tripod_nearly_singular_block_exact_answers(H):
    """mu* = 2 / H (not a float): the front foot's block A_11 = 2 - mu H is about
    +-1e-16 at the floats around mu*; the exact answer -- one solution with
    N_front = 9.81 / A_11 (about 1e16..1e17) below, none above -- comes from the exact
    mechanism; ncopt's count and N_front match the closed form."""
    from fractions import Fraction as Fr

    scene = ncopt.load_scene(TRIPOD)
    star = Fr(2) / Fr(H)
    lo = float(star)
    while Fr(lo) >= star:
        lo = down(lo)
    for mu in (down(lo), lo, up(lo), up(lo, 2)):
        for Ty in (0.0, 5.0):
            A, expected = tripod_closed_form(mu, H, Ty)
            prob = scene.problem(mu=mu, H=H, Ty=Ty)
            assert prob.exactness == "exact"
            sols = ncopt.solve(prob)
            assert sols.complete and sols.count == len(expected), (mu.hex(), Ty)
            for s, N in zip(sols.solutions, expected, strict=True):
                assert s.reactions[0] == pytest.approx(float(N[0]), rel=1e-12)
    res = ncopt.thresholds(scene, "mu", (0.5, 10.0), H=H)
    assert res.complete and any(Fr(t.low) <= star <= Fr(t.high) for t in res.points)


def test_sweep_cells_at_the_threshold_are_decided_for_the_mechanism(rod):
    """A certify sweep over floats around the rod's mu* (theta = atan(2)): the batched
    float decision is within its margin there, so those cells are decided per point --
    now for the exact mechanism: P up to 0x1.5555555555556p+0, not P above."""
    theta = math.atan(2)
    lo, hi = floats_around(rod_threshold_mu(theta, 1 / math.sqrt(3)))
    grid = [down(lo, 3), down(lo), lo, hi, up(hi), up(hi, 3)]
    ds = ncopt.sweep(rod, grid={"mu": grid}, fixed={"theta": theta}, what="certify",
                     progress=False)
    assert ds.is_p.values.tolist() == [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    assert ds.attrs["exact_points"] >= 2
