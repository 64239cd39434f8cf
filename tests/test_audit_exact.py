"""Hostile audit of issue 19 (exact for the parameters given; thresholds as brackets).

Every expected value is a closed form derived in the docstring and evaluated exactly
(Fractions) or rigorously (python-flint Arb balls at 300 bits) at the exact binary
values of the float inputs; ncopt must agree on each side of every threshold.
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import pytest
from conftest import PROBLEMS

import ncopt

ROD = PROBLEMS / "painleve_rod.py"
DISK = PROBLEMS / "disk_floor.py"
TRIPOD = PROBLEMS / "tripod_slide.py"
BLOCK = PROBLEMS / "block_incline.py"


def up(x):
    return math.nextafter(x, math.inf)


def down(x):
    return math.nextafter(x, -math.inf)


def floats_around(star):
    """The largest float below the exact value ``star`` (a Fraction, or an Arb ball far
    narrower than an ulp) and the smallest float above it."""
    if isinstance(star, Fr):
        lo = float(star)
        while Fr(lo) >= star:
            lo = down(lo)
        hi = up(lo)
        while Fr(hi) <= star:
            hi = up(hi)
        return lo, hi
    lo = float(star.mid())
    while not star > lo:
        lo = down(lo)
    hi = up(lo)
    assert star < hi
    return lo, hi


def inside(t, star) -> bool:
    if isinstance(star, Fr):
        return Fr(t.low) <= star <= Fr(t.high)
    return bool(star > t.low and star < t.high)


@pytest.fixture(scope="module")
def rod():
    return ncopt.load_scene(ROD)


@pytest.fixture(scope="module")
def disk():
    return ncopt.load_scene(DISK)


@pytest.fixture(scope="module")
def tripod():
    return ncopt.load_scene(TRIPOD)


# -- parameters given exactly --------------------------------------------------------
def test_a_fraction_parameter_is_exact_not_its_nearest_float(disk):
    """problems/disk_floor.py (Newton-Euler in its docstring): at rest the disk rolls iff
    mu >= gt / (3 gn); gt = gn = 1 puts the threshold at 1/3.  mu = Fraction(1, 3) - 1e-30
    must slip and 1/3 + 1e-30 roll -- both round to float(1/3), which is below 1/3 (it
    slips), so the problem used to be built for float(1/3): the second answer, "slip",
    was wrong for the parameter given.  At mu = 1/3 exactly the rolling solution has
    F = -m gt / 3 = -mu N on the cone's edge (slipping with zero slip acceleration is
    the same motion): one solution."""
    eps = Fr(1, 10**30)
    below = ncopt.solve(disk.problem(mu=Fr(1, 3) - eps, gt=1, gn=1))
    above = ncopt.solve(disk.problem(mu=Fr(1, 3) + eps, gt=1, gn=1))
    assert below.complete and below.solutions[0].modes == {"floor": "slip"}
    assert above.complete and above.solutions[0].modes == {"floor": "stick"}
    at = ncopt.solve(disk.problem(mu=Fr(1, 3), gt=1, gn=1))
    assert at.complete and at.count == 1
    assert at.solutions[0].tangential_reactions[0] == pytest.approx(-1 / 3, rel=1e-15)
    # a Fraction that is a float is that float; an int is exact
    assert disk.problem(mu=Fr(1, 4), gt=3, gn=1).exactness == "exact"
    assert ncopt.solve(disk.problem(mu=Fr(1, 4), gt=3, gn=1)).count == 1


@pytest.mark.parametrize("value", [10**400, -(10**400), Fr(10**400, 3)],
                         ids=["1e400", "-1e400", "1e400/3"])
def test_a_number_beyond_the_float_range_is_a_named_error(rod, value):
    """float(10**400) raises OverflowError: it came out of Parameters.validate as a bare
    traceback; it must be a SceneError naming the parameter (and an OptionError naming
    the interval for thresholds)."""
    with pytest.raises(ncopt.SceneError, match="parameter 'mu' must be finite"):
        rod.problem(mu=value)
    with pytest.raises(ncopt.OptionError, match="interval must be two finite numbers"):
        ncopt.thresholds(rod, "mu", (1, value))


# -- the slip at the instant ---------------------------------------------------------
#: why a fast-turning rod's sliding end is taken as at rest (a design decision)
FAST_ROD_RULE = (
    "design rule (ncopt.mechanics.instant.negligible): a slip is zero when |slip_j| <= "
    "1e-9 sum_i |T_ji qdot_i| (in space the lengths of its vector terms B^T Jv_i qdot_i), "
    "relative to the terms it is made of; the end's slip -1 is made of terms ~l thetadot "
    "= 1e10..1e17, and 1e-9 of ~2e10 is 20 > 1, so it is zero and the rod sticks; deciding "
    "it on the exact slip would make rolling bodies (float slips ~1e-17 of unit terms) "
    "slide")


@pytest.mark.xfail(strict=True, reason=FAST_ROD_RULE)
@pytest.mark.parametrize("thetadot", [1e10, 1e16, 1e17])
def test_a_fast_turning_rod_still_slides(rod, thetadot):
    """problems/painleve_rod.py: qdot = (-1 - l sin(th) thd, l cos(th) thd, thd), so the
    end's slip x' + l sin(th) th' is exactly -1 (the leading end slides) at every
    thetadot.  The zero rule |v| <= 1e-9 (|x'| + |l sin(th) th'|) calls it zero from
    thetadot ~ 1e9 (and at 1e17 the float slip is 0.0 by cancellation), so the rod is
    made to stick (FAST_ROD_RULE).
    Sliding, with gdd = a N + c, a = 1 + (l^2/k^2) cos th (cos th - mu sin th) < 0 at
    th = 1.1, mu = 2 (above the threshold 1.3335), and c = l sin(th) thd^2 - g > 0:
    two solutions, N = 0 (lift-off) and N = -c / a."""
    import flint

    prob = rod.problem(thetadot=thetadot, theta=1.1, mu=2.0)
    assert prob.sticking == ()
    sols = ncopt.solve(prob)
    with flint.ctx.workprec(300):
        th, k = flint.arb(1.1), flint.arb(1 / math.sqrt(3))
        a = 1 + th.cos() * (th.cos() - 2 * th.sin()) / k**2
        c = th.sin() * flint.arb(thetadot) ** 2 - flint.arb(9.81)
        n_star = float((-c / a).mid())
    assert sols.complete and sols.count == 2
    assert sorted(s.reactions[0] for s in sols.solutions) == [0.0, pytest.approx(n_star, rel=1e-12)]
    assert ncopt.certify(prob).is_p is False


# -- thresholds by bisection -----------------------------------------------------------
def slanted_root():
    """tests/test_exact_mechanism.py's slanted particle with a = sqrt(2): A* = 1 + a^2 -
    a^2 mu = 3 - 2 mu, zero at mu = 1.5 (a float), where the balls contain 0 at every
    precision (certify: undecided) -- the threshold is exactly 1.5."""
    from test_exact_mechanism import slanted_particle

    return slanted_particle(root=True)


@pytest.mark.parametrize("interval, samples", [((1.0, 2.0), 9), ((1.2, 1.8), 2),
                                               ((1.2, 1.7), 6)])
def test_an_undecided_threshold_point_is_one_threshold(interval, samples):
    """mu = 1.5 is a grid point (first case), the first midpoint (second) or a grid point
    computed by linspace (third): the bisection stopped there from both sides and listed
    two thresholds (P -> undecided, undecided -> not P) for the one change at 1.5, or (a
    midpoint) one wide bracket with an undecided side.  Now one bracket around 1.5,
    relative width <= 1e-12, P below, not P above, undecided at it."""
    res = ncopt.thresholds(slanted_root(), "mu", interval, samples=samples, s=2.0)
    (t,) = res.points
    assert t.low < 1.5 < t.high and t.relative_width <= 1e-12
    assert (t.below, t.at, t.above) == (True, None, False)
    assert not res.complete


def test_the_criterion_renamed_with_the_same_verdict_is_no_threshold(disk):
    """The disk at rest: at mu = 0 the contact is frictionless (the P-matrix criterion,
    G = 1/m > 0: unique); for mu > 0 it sticks (the physical criterion) and in contact
    space (N, F) is decoupled, y'' = N / m, aT = x'' + r phi'' = F/m + r^2 F / (m r^2 / 2)
    = 3 F / m, a positive definite diag(1/m, 3/m): one solution for every applied force.
    Unique on both sides of 0, so nothing changes in [0, 2]; it reported [0, 5e-324]
    "P-matrix -> physical, unique below, unique above"."""
    res = ncopt.thresholds(disk, "mu", (0.0, 2.0), samples=5)
    assert res.points == ()
    assert ncopt.certify(disk.problem(mu=0.0)).is_p is True
    assert ncopt.certify(disk.problem(mu=0.5)).is_p is True


# -- thresholds by exact root isolation --------------------------------------------------
def touching(eps=0.0):
    """A rational scene with two contacts whose basis determinant touches zero.

    Four coordinates, M = I, gaps q1 and q1 + q2 (J = [[1,0,0,0], [1,1,0,0]], G = J J^T =
    [[1,1],[1,2]]), tangents q2/2 + q3 and r1 q1 + 5/2 q2 + q4 with r1 = -2 + 2 eps, both
    slipping forwards at qdot = (0,0,1,1).  Contact space (the paper's (1.4)):
    A = G - mu J T^T = [[1, 1 - r1 mu], [1 - mu/2, 2 - mu (r1 + 5/2)]], so with eps = 0
    det A = (2 - mu/2) - (1 + 2 mu)(1 - mu/2) = (1 - mu)^2: A is P for mu < 4 except at
    mu = 1 exactly (a zero determinant), and A22 = 2 - mu/2 vanishes at 4.  With
    eta = eps > 0: det = 1 - 2 mu + (1 - eta) mu^2, roots 1 / (1 +- sqrt(eta)): not P
    strictly between them, A22 = 2 - mu (1/2 + 2 eta) vanishes at 4 / (1 + 4 eta)."""
    import casadi as ca

    P = ncopt.Parameters({"mu": 0.5, "eps": float(eps)}, nonnegative=("mu",))
    q = [ca.SX.sym(f"q{i}") for i in range(4)]
    qd = [ca.SX.sym(f"qd{i}") for i in range(4)]
    r1 = -2 + 2 * P["eps"]
    one = ncopt.Contact("one", gap=q[0], kind="unilateral", mu=P["mu"],
                        tangent=0.5 * q[1] + q[2])
    two = ncopt.Contact("two", gap=q[0] + q[1], kind="unilateral", mu=P["mu"],
                        tangent=r1 * q[0] + 2.5 * q[1] + q[3])
    return ncopt.Scene.from_mechanics(
        name="touching", parameters=P, coordinates=ca.vertcat(*q), velocities=ca.vertcat(*qd),
        kinetic_energy=0.5 * sum(v**2 for v in qd), forces=ca.vertcat(-1, -1, 0, 0),
        contacts=[one, two], state={"q": [0, 0, 0, 0], "qdot": [0, 0, 1, 1]})


def test_an_isolated_point_where_the_criterion_fails_is_listed():
    """eps = 0: P on (0.1, 1), not P at 1 (det = 0), P on (1, 4), not P from 4.  The list
    (complete=True) left mu = 1 out -- P on both sides -- although certify proves it not
    P there; now it is a threshold with at=False, P on both sides."""
    scene = touching()
    assert scene.problem(mu=1.0).exactness == "exact"
    assert [ncopt.certify(scene.problem(mu=m)).is_p for m in (down(1.0), 1.0, up(1.0))] \
        == [True, False, True]
    res = ncopt.thresholds(scene, "mu", (0.1, 5.0))
    assert res.complete
    assert [(t.low, t.high, t.below, t.at, t.above) for t in res.points] == [
        (1.0, 1.0, True, False, True), (4.0, 4.0, True, False, False)]


def test_two_thresholds_1e_10_apart_and_the_verdicts_between():
    """eps = 2.5e-21 (its exact binary value eta): the roots 1 / (1 -+ sqrt(eta)) are
    1e-10 apart, P below, not P between, P above; then not P beyond 4 / (1 + 4 eta).
    Every bracket holds its closed form (Arb, 300 bits), and certify at the floats
    beside each bracket and between the close pair agrees."""
    import flint

    eps = 2.5e-21
    scene = touching(eps)
    res = ncopt.thresholds(scene, "mu", (0.1, 5.0), eps=eps)
    with flint.ctx.workprec(300):
        eta = flint.arb(eps)
        stars = [1 / (1 + eta.sqrt()), 1 / (1 - eta.sqrt()), 4 / (1 + 4 * eta)]
    assert res.complete and len(res.points) == 3
    for t, star in zip(res.points, stars, strict=True):
        assert inside(t, star) and t.relative_width <= 1e-12
    assert [(t.below, t.above) for t in res.points] == [(True, False), (False, True),
                                                        (True, False)]
    first, second, _ = res.points
    assert second.low - first.high < 2e-10

    def is_p(m):
        return ncopt.certify(scene.problem(mu=m, eps=eps)).is_p

    assert [is_p(down(first.low)), is_p(1.0), is_p(up(second.high))] == [True, False, True]


@pytest.mark.parametrize("interval", [(3.0, 4.0), (4.0, 5.0), (3.5, 4.0)])
def test_a_threshold_at_an_end_of_the_interval(tripod, interval):
    """problems/tripod_slide.py with m = Iyy = 1: the principal minors are 2 - mu H,
    3 + mu H, 6 - mu H, 8 + 4 mu H and 16 (derived in its docstring and by sympy), so
    A is P iff mu < 2 / H: at H = 1/2 exactly mu = 4, a float, and an end of each
    interval.  (4, 5) listed nothing -- its 'below' was taken at the root itself; now
    each lists [4, 4], P below, not P at and above."""
    res = ncopt.thresholds(tripod, "mu", interval, H=0.5)
    assert res.complete
    assert [(t.low, t.high, t.below, t.at, t.above) for t in res.points] == [
        (4.0, 4.0, True, False, False)]


def slanted_with_a_law():
    """The slanted particle (a = 2, rational) with a friction law of two slopes: mu up to
    the normal load N1 = 1, mu1 = 1/2 beyond (Remark 2)."""
    import casadi as ca

    P = ncopt.Parameters({"mu": 1.0, "mu1": 0.5, "N1": 1.0}, nonnegative=("mu", "mu1"),
                         positive=("N1",))
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    law = ncopt.FrictionLaw.piecewise_linear(normal=(P["N1"],), slope=(P["mu"], P["mu1"]))
    contact = ncopt.Contact("line", gap=y + 2 * x, kind="unilateral", mu=law, tangent=2 * x)
    return ncopt.Scene.from_mechanics(
        name="slanted_law", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * (xd**2 + yd**2),
        forces=ca.vertcat(0, -1), contacts=[contact], state={"q": [0, 0], "qdot": [1, -2]})


def test_a_friction_law_threshold_is_the_physical_criterions():
    """J = (2, 1), T = (2, 0), M = I: the normal acceleration is 5 N - 4 F(N) + c with
    F(N) = mu N up to N1 and mu N1 + mu1 (N - N1) beyond, slopes 5 - 4 mu and
    5 - 4 mu1 = 3.  For mu < 5/4 it increases strictly in N: one solution for every
    applied force; above, it falls then rises: three solutions for small c > 0.  The
    criterion is the physical one (the breakpoint's load is a constant, not free), as
    certify says; thresholds took the P-matrix roots of (2.3) and labelled them
    "P-matrix".  Now the bracket holds 5/4, with the physical criterion on both sides."""
    scene = slanted_with_a_law()
    assert scene.problem().exactness == "exact"
    res = ncopt.thresholds(scene, "mu", (0.5, 3.0), samples=9)
    (t,) = res.points
    assert inside(t, Fr(5, 4)) and t.relative_width <= 1e-12
    assert (t.criterion, t.below, t.above) == ("physical", True, False)
    for m, expect in ((down(1.25), True), (up(1.25), False)):
        cert = ncopt.certify(scene.problem(mu=m))
        assert cert.is_p is expect and cert.criterion is ncopt.Criterion.PHYSICAL


# -- closed-form thresholds of the problem files ---------------------------------------
def arb(x):
    import flint

    return flint.arb(x)


@pytest.fixture(autouse=False)
def prec300():
    import flint

    with flint.ctx.workprec(300):
        yield


@pytest.mark.slow
def test_rod_thresholds_in_theta_k_and_l(rod, prec300):
    """problems/painleve_rod.py (leading end): A* = (1/m) [1 + (l^2/k^2) c (c - mu s)]
    with c, s = cos, sin theta (derivation in tests/test_exact_mechanism.py), so A* = 0
    at k* = l sqrt(c (mu s - c)) (P above it), at l* = k / sqrt(c (mu s - c)) (P below)
    and, as k^2 (1 + t^2) + l^2 - mu l^2 t = 0 in t = tan theta, at two angles (P outside
    them).  Each bracket holds its Arb value at the float inputs; m, g and thetadot
    change nothing (m scales A*, g and thetadot enter c only)."""
    th, mu = arb(1.1), arb(2.0)
    root = (th.cos() * (mu * th.sin() - th.cos())).sqrt()
    (t,) = ncopt.thresholds(rod, "k", (0.01, 3.0), samples=9, mu=2.0, theta=1.1)
    assert inside(t, root) and (t.below, t.above) == (False, True)
    (t,) = ncopt.thresholds(rod, "l", (0.01, 30.0), samples=9, mu=2.0, theta=1.1, k=0.5)
    assert inside(t, arb(0.5) / root) and (t.below, t.above) == (True, False)
    k, l, mu = arb(0.3), arb(2.0), arb(2.0)
    a, b, c = k**2, -mu * l**2, k**2 + l**2
    d = (b**2 - 4 * a * c).sqrt()
    lo, hi = ncopt.thresholds(rod, "theta", (0.05, 1.568), samples=17, mu=2.0, k=0.3, l=2.0)
    assert inside(lo, ((-b - d) / (2 * a)).atan()) and inside(hi, ((-b + d) / (2 * a)).atan())
    assert (lo.below, lo.above, hi.below, hi.above) == (True, False, False, True)
    for name, interval in (("m", (0.1, 10.0)), ("g", (0.1, 100.0)), ("thetadot", (-5.0, 5.0))):
        assert ncopt.thresholds(rod, name, interval, samples=5, mu=2.0, theta=1.1).points == ()


@pytest.mark.slow
@pytest.mark.parametrize("phi, mu2", [(0.6, 0.2), (0.3, 1.0)])
def test_painleve_klein_thresholds(phi, mu2, prec300):
    """problems/painleve_klein.py, sliding right, mass 1: J = [[0, -1, -l c], [0, 1, -l c]],
    T = [[1, 0, -l s], [1, 0, l s]], M = diag(1, 1, k^2) (c, s of phi).  With the
    friction -mu_j |N_j| at each end, the orthant matrices A_sigma = J M^-1 (J^T - T^T
    diag(mu sigma)) have det = (2 l^2 c / k^2)(2 c - s (sigma1 mu1 - sigma2 mu2)) (sympy).
    Both ends bilateral: one solution for every load iff all four have one sign (the
    piecewise-linear map is then a homeomorphism), i.e. mu1 + mu2 < 2 cot(phi).  Both
    unilateral (sigma = +): A* is P iff A11 = 1 - (l^2/k^2)(mu1 s c - c^2) > 0 and
    mu1 - mu2 < 2 cot(phi): mu1* = min((k^2 + l^2 c^2) / (l^2 s c), mu2 + 2 cot(phi))."""
    c, s, k, mu = arb(phi).cos(), arb(phi).sin(), arb(0.5), arb(mu2)
    klein = {kind: ncopt.load_scene(PROBLEMS / "painleve_klein.py", contacts=kind)
             for kind in ("bilateral", "unilateral")}
    expect = {"bilateral": 2 * c / s - mu,
              "unilateral": min((k**2 + c**2) / (s * c), mu + 2 * c / s, key=float)}
    for kind, star in expect.items():
        (t,) = ncopt.thresholds(klein[kind], "mu1", (0.01, 8.0), samples=9, phi=phi, mu2=mu2)
        assert inside(t, star) and (t.below, t.above) == (True, False), kind
    (t,) = ncopt.thresholds(klein["bilateral"], ["mu1", "mu2"], (0.01, 8.0), samples=9, phi=phi)
    assert inside(t, c / s) and (t.below, t.above) == (True, False)


@pytest.mark.slow
@pytest.mark.parametrize("alpha, gyration", [(0.9, 0.5), (1.3, 0.2)])
def test_zigzag_a_frame_threshold(alpha, gyration, prec300):
    """problems/zigzag.py, apexes = 1: two rods of mass 1, half-length 1, radius of
    gyration gamma, feet P0 and P2 on the floor, sliding forwards without turning.
    From the Lagrangian (sympy, M at theta1 = alpha, theta2 = -alpha; J, T the
    gradients of the feet's y and x): det A = 4 (1 + gamma^2 - mu^2 sin^2 alpha) cos^2
    alpha / ((gamma^2 + sin^2 alpha)(1 + gamma^2 - sin^2 alpha)); the rear foot's A11
    grows with mu; the front foot's A22 vanishes at mu22 = (2 g^4 + 5 g^2 c2 + 7 g^2 -
    2 c2^2 + c2 + 3) / ((4 g^2 + 2) s2) (g = gamma, c2, s2 = cos, sin 2 alpha).  A is P
    iff mu < min(mu22, sqrt(1 + gamma^2) / sin alpha).  (ncopt's solution counts at the
    floats around it and beyond matched an mpmath enumeration of this LCP, 20/20.)"""
    a, g = arb(alpha), arb(gyration)
    s2, c2 = (2 * a).sin(), (2 * a).cos()
    m22 = (2 * g**4 + 5 * g**2 * c2 + 7 * g**2 - 2 * c2**2 + c2 + 3) / ((4 * g**2 + 2) * s2)
    md = (1 + g**2).sqrt() / a.sin()
    star = min(m22, md, key=float)
    scene = ncopt.load_scene(PROBLEMS / "zigzag.py", apexes=1)
    (t,) = ncopt.thresholds(scene, "mu", (0.05, 3 * float(star.mid())), samples=9,
                            alpha=alpha, gyration=gyration)
    assert inside(t, star) and (t.below, t.above) == (True, False)
    lo, hi = floats_around(star)
    counts = [ncopt.solve(scene.problem(mu=m, alpha=alpha, gyration=gyration)).count
              for m in (lo, hi)]
    assert counts == [1, 0]


@pytest.mark.parametrize("alpha, push", [(0.3, 0.0), (1.2, 0.0), (0.3, -3.0),
                                         (math.pi / 2 - 1e-12, 0.0), (1e-12, 0.0)])
def test_block_on_the_incline_at_its_friction_threshold(alpha, push, prec300):
    """problems/block_incline.py: at rest the block sticks iff |P - m g sin alpha| <=
    mu m g cos alpha, so mu* = |P - m g sin alpha| / (m g cos alpha) (tan alpha without a
    push): irrational for a float alpha (an enclosed graph).  At the float below mu* it
    slips, at the float above it sticks -- decided for the exact mechanism, also 1e-12
    from pi/2 and from 0."""
    block = ncopt.load_scene(BLOCK)
    a, m, g = arb(alpha), arb(1.0), arb(9.81)
    star = abs(arb(push) - m * g * a.sin()) / (m * g * a.cos())
    lo, hi = floats_around(star)
    for mu, mode in ((lo, "slip"), (hi, "stick")):
        sols = ncopt.solve(block.problem(alpha=alpha, P=push, mu=mu))
        assert sols.complete and sols.count == 1
        assert sols.solutions[0].modes == {"incline": mode}


def test_a_long_double_parameter_is_exact_and_domains_hold_for_the_value_given(disk):
    """The disk's threshold is 1/3 (gt = gn = 1): numpy.longdouble(1)/3 -+ 2^-60 (64-bit
    mantissas on x86) lie on either side of it but both round to float(1/3) < 1/3, so
    the second one slipped; now it rolls.  Fraction(-1, 10**400) rounds to -0.0, which
    passed the check mu >= 0: a negative friction coefficient for the mechanism; and a
    positive mass whose float is 0 is refused saying so."""
    import numpy as np

    if np.finfo(np.longdouble).nmant <= 52:
        pytest.skip("numpy.longdouble is a double on this platform")
    third, tiny = np.longdouble(1) / 3, np.longdouble(2) ** -60
    for mu, mode in ((third - tiny, "slip"), (third + tiny, "stick")):
        assert ncopt.solve(disk.problem(mu=mu, gt=1, gn=1)).solutions[0].modes == {"floor": mode}
    with pytest.raises(ncopt.SceneError, match=r"'mu' must be non-negative.*the float -0\.0"):
        disk.problem(mu=Fr(-1, 10**400))
    with pytest.raises(ncopt.SceneError, match=r"'m' must be positive.*the float 0\.0"):
        disk.problem(m=Fr(1, 10**400))


def test_a_friction_law_entry_that_rounds_is_refused_not_decided():
    """The particle on the line y + 3 x = 0 (J = (3, 1), T = (3, 0), M = I): slopes
    10 - 9 F'(N) of the normal acceleration, so with the second slope x / 7 (an
    expression) the law is unique for every force iff x / 7 < 10 / 9 (the first slope
    0.5 gives 5.5 > 0), i.e. x < 70 / 9.  At x = float(70/9) = 7.777777777777778 (below
    70/9 exactly) x / 7 < 10/9: unique; but x / 7 rounds up to 1.1111111111111112 >
    10/9, and certify said "not unique" for an "exact" problem.  A law holds floats, so
    the problem is refused naming the contact and the entry."""
    import casadi as ca

    P = ncopt.Parameters({"mu": 0.5, "x": 1.5, "N1": 1.0}, nonnegative=("mu", "x"),
                         positive=("N1",))
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    law = ncopt.FrictionLaw.piecewise_linear(normal=(P["N1"],), slope=(P["mu"], P["x"] / 7))
    contact = ncopt.Contact("line", gap=y + 3 * x, kind="unilateral", mu=law, tangent=3 * x)
    scene = ncopt.Scene.from_mechanics(
        name="rounded_law", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * (xd**2 + yd**2),
        forces=ca.vertcat(0, -1), contacts=[contact], state={"q": [0, 0], "qdot": [1, -3]})
    xv = float(Fr(70, 9))
    assert Fr(xv) / 7 < Fr(10, 9) < Fr(xv / 7)
    with pytest.raises(ncopt.SceneError, match=r"contact 'line': friction law slope\[1\]"):
        scene.problem(x=xv)
    assert ncopt.certify(scene.problem(x=7.0)).is_p is True  # x / 7 = 1: a float, unique


def test_numpy_numbers_as_options_and_values(tripod):
    """samples=np.int64(5) was refused as "not an integer"; a float32 H is its exact
    binary value: mu* = 2 / H for m = Iyy = 1 (the tripod's minors, above), bracketed
    around 2 / Fraction(float32(0.3)), not 2 / 0.3."""
    import numpy as np

    H = np.float32(0.3)
    (t,) = ncopt.thresholds(tripod, "mu", (np.float32(5), np.float64(8)), samples=np.int64(5),
                            H=H)
    assert inside(t, 2 / Fr(float(H))) and not inside(t, 2 / Fr(0.3))
    with pytest.raises(ncopt.OptionError, match="samples must be an integer"):
        ncopt.thresholds(tripod, "mu", (5, 8), samples=True)


@pytest.mark.xfail(strict=True, reason=FAST_ROD_RULE)
@pytest.mark.parametrize("thetadot", [1e10, 1e17])
def test_a_fast_turning_rod_in_space_still_slides(thetadot, prec300):
    """problems/painleve_rod_3d.py at beta = 0 is the planar rod (its docstring): the end
    slides at `speed` = 1 whatever thetadot, so a = 1 + (l^2/k^2)(cos^2 - mu sin cos) and
    c = l sin(theta) thetadot^2 - g as in the plane.  The zero rule, |v| <= 1e-9 times
    the lengths of the slip's vector terms (~1.4 thetadot), makes the end a contact at
    rest (a ConeContactProblem, another mechanism; FAST_ROD_RULE); sliding, with mu = 2
    (a < 0) and c > 0, it would have N = 0 and N = -c / a."""
    scene = ncopt.load_scene(PROBLEMS / "painleve_rod_3d.py")
    prob = scene.problem(thetadot=thetadot, mu=2.0)
    assert isinstance(prob, ncopt.ContactProblem) and prob.sticking == ()
    th, k = arb(0.8), arb(1 / math.sqrt(3))
    a = 1 + (th.cos() ** 2 - 2 * th.sin() * th.cos()) / k**2
    n_star = float((-(th.sin() * arb(thetadot) ** 2 - arb(9.81)) / a).mid())
    sols = ncopt.solve(prob)
    assert sols.complete and sorted(s.reactions[0] for s in sols.solutions) == [
        0.0, pytest.approx(n_star, rel=1e-12)]
