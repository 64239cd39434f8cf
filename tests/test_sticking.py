"""Sticking contacts (issue 13) against closed forms we derive here, at and around the
thresholds, with every method.

Each derivation is written next to its test.  Conventions: F is the tangential reaction
along the contact's unit tangent, N the normal one, aT the tangential acceleration of
the contact point; Coulomb at rest: |F| <= mu N, and F = -mu N sign(aT) when aT != 0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.solvers.physical import physical_solutions

BLOCK = PROBLEMS / "block_incline.py"
ROD = PROBLEMS / "rod_at_rest.py"
BOX = PROBLEMS / "box_pushed.py"
COMPLETE = ("enumerate", "milp")
ONE = ("lemke",)  # mpcc is slow (an NLP per start): checked on fewer points below


@pytest.fixture(scope="module")
def block():
    return ncopt.load_scene(BLOCK)


@pytest.fixture(scope="module")
def rod():
    return ncopt.load_scene(ROD)


@pytest.fixture(scope="module")
def box():
    return ncopt.load_scene(BOX)


def _only(sols):
    """The one solution of a result that must have exactly one."""
    assert sols.count == 1, sols.summary()
    return sols[0]


# -- a block on a rough incline -------------------------------------------------------------
# The point mass m on the line at angle alpha: normal n = (-sin, cos), tangent t = (cos, sin).
# Normal: m a.n = N - m g cos(alpha) = 0, so N = m g cos(alpha) (the contact stays closed).
# Tangent: m a.t = P - m g sin(alpha) + F.
#   stick (a.t = 0): F = m g sin(alpha) - P, allowed iff |F| <= mu N;
#   otherwise slip opposite to the net force: F = mu N sign(m g sin - P), and
#   a.t = (P - m g sin(alpha) + F) / m; without a push, a.t = -g (sin - mu cos): it slides
#   down iff tan(alpha) > mu.
def _block_closed_form(alpha, mu, m=1.0, g=9.81, P=0.0):
    N = m * g * math.cos(alpha)
    F = m * g * math.sin(alpha) - P
    if abs(F) <= mu * N:
        return "stick", N, F, 0.0
    F = mu * N * math.copysign(1.0, F)
    return "slip", N, F, (P - m * g * math.sin(alpha) + F) / m


@pytest.mark.parametrize("method", COMPLETE + ONE)
@pytest.mark.parametrize("mu", [0.2, 0.5, 1.3])
@pytest.mark.parametrize("rel", [-0.1, -1e-6, 1e-6, 0.1])
def test_block_sticks_iff_tan_alpha_at_most_mu(block, method, mu, rel):
    alpha = math.atan(mu) * (1 + rel)
    prob = block.problem(alpha=alpha, mu=mu)
    assert prob.sticking == (0,)
    sols = ncopt.solve(prob, method=method)
    s = _only(sols)
    assert sols.complete == (method in COMPLETE)
    mode, N, F, at = _block_closed_form(alpha, mu)
    assert mode == ("stick" if rel < 0 else "slip")
    assert s.modes == {"incline": mode}
    assert math.isclose(s.reactions[0], N, rel_tol=1e-12)
    assert math.isclose(s.tangential_reactions[0], F, rel_tol=1e-12)
    t = np.array([math.cos(alpha), math.sin(alpha)])
    if mode == "stick":
        assert s.accelerations.tolist() == [0.0, 0.0]  # exactly at rest
    else:
        np.testing.assert_allclose(s.accelerations, at * t, rtol=1e-12, atol=1e-15)
        assert math.isclose(at, -9.81 * (math.sin(alpha) - mu * math.cos(alpha)), rel_tol=1e-9)
    assert s.residual <= 1e-14


@pytest.mark.parametrize("method", COMPLETE + ONE)
def test_block_at_the_threshold_has_one_solution_at_rest(block, method):
    # tan(alpha) = mu (to rounding): stick with |F| = mu N, or slip with a = 0; one solution.
    mu = 0.5
    s = _only(ncopt.solve(block.problem(alpha=math.atan(mu), mu=mu), method=method))
    assert np.abs(s.accelerations).max() <= 1e-14
    assert math.isclose(abs(s.tangential_reactions[0]), mu * s.reactions[0], rel_tol=1e-12)


@pytest.mark.parametrize("P", [0.0, 1.0, 2.9, 3.0, 7.0, 7.5, -3.0])
def test_block_pushed_up_the_incline(block, P):
    alpha, mu = 0.3, 0.5  # m g sin = 2.899, mu m g cos = 4.686: stick for -1.79 <= P <= 7.59
    for method in COMPLETE + ONE:
        s = _only(ncopt.solve(block.problem(alpha=alpha, mu=mu, P=P), method=method))
        mode, N, F, at = _block_closed_form(alpha, mu, P=P)
        assert s.modes == {"incline": mode}
        assert math.isclose(s.tangential_reactions[0], F, rel_tol=1e-12)
        t = np.array([math.cos(alpha), math.sin(alpha)])
        np.testing.assert_allclose(s.accelerations, at * t, atol=1e-13)


@pytest.mark.parametrize("v", [1.0, -1.0])
def test_block_already_sliding_keeps_the_papers_formulation(block, v):
    # v != 0: sliding friction F = -mu N sign(v); one pair (no sticking unknowns).
    alpha, mu = 0.3, 0.5
    prob = block.problem(alpha=alpha, mu=mu, v=v)
    assert prob.sticking == () and prob.mapping().k == 1
    s = _only(ncopt.solve(prob))
    N = 9.81 * math.cos(alpha)
    assert s.modes == {"incline": "sliding"}
    assert math.isclose(s.tangential_reactions[0], -mu * N * v, rel_tol=1e-12)
    at = -9.81 * math.sin(alpha) - mu * N * v
    np.testing.assert_allclose(s.accelerations, at * np.array([math.cos(alpha), math.sin(alpha)]),
                               rtol=1e-12)


@pytest.mark.slow
def test_block_with_mpcc(block):
    for rel in (-0.1, 0.1):
        alpha = math.atan(0.5) * (1 + rel)
        s = _only(ncopt.solve(block.problem(alpha=alpha, mu=0.5), method="mpcc"))
        assert s.modes == {"incline": _block_closed_form(alpha, 0.5)[0]}


# -- a rod released from rest with one end on the floor -------------------------------------
# Centre (x, y), angle theta, end A = (x - l c, y - l s) (c = cos, s = sin); at rest (qdot = 0):
#   m xdd = F,  m ydd = N - m g,  m k^2 thdd = -l c N + l s F   (moment about the centre),
#   gdd = ydd - l c thdd,  aT = xdd + l s thdd.
# Stick (gdd = aT = 0): eliminating xdd, ydd, thdd gives
#   N (k^2 + l^2 c^2) - F l^2 s c = m g k^2,  F (k^2 + l^2 s^2) - N l^2 s c = 0,
# so F = N l^2 s c / (k^2 + l^2 s^2) and, with (k^2 + l^2 c^2)(k^2 + l^2 s^2) - l^4 s^2 c^2 =
# k^2 (k^2 + l^2):  N = m g (k^2 + l^2 s^2) / (k^2 + l^2),  F = m g l^2 s c / (k^2 + l^2),
# thdd = -g l c / (k^2 + l^2) (the rod turns about its fixed end).  Allowed iff F <= mu N:
#   mu >= mu* = l^2 s c / (k^2 + l^2 s^2)   (uniform rod: 3 s c / (1 + 3 s^2)).
# Slip: without friction aT < 0 (the end slides outwards), so F = +mu N and gdd = 0 gives
#   N = m g k^2 / (k^2 + l^2 c^2 - mu l^2 s c),  aT = N (mu (k^2 + l^2 s^2) - l^2 s c) / (m k^2),
# consistent (aT < 0) iff mu < mu*; there k^2 + l^2 c^2 - mu l^2 s c > 0 since mu* is below
# the sliding rod's paradox bound (k^2 + l^2 c^2) / (l^2 s c).  Slipping forwards (F = -mu N)
# would need aT > 0, impossible.  So exactly one solution for every theta and mu.
def _rod_closed_form(theta, mu, l=1.0, k2=1.0 / 3.0, m=1.0, g=9.81):
    s, c = math.sin(theta), math.cos(theta)
    mu_star = l * l * s * c / (k2 + l * l * s * s)
    if mu >= mu_star:
        N = m * g * (k2 + l * l * s * s) / (k2 + l * l)
        F = m * g * l * l * s * c / (k2 + l * l)
        mode = "stick"
    else:
        N = m * g * k2 / (k2 + l * l * c * c - mu * l * l * s * c)
        F = mu * N
        mode = "slip"
    thdd = (-l * c * N + l * s * F) / (m * k2)
    return mode, mu_star, N, F, np.array([F / m, N / m - g, thdd])


def test_rod_threshold_is_three_sin_cos_over_one_plus_three_sin2():
    for theta in np.linspace(0.05, 1.5, 9):
        s, c = math.sin(theta), math.cos(theta)
        assert math.isclose(_rod_closed_form(theta, 0.0)[1], 3 * s * c / (1 + 3 * s * s),
                            rel_tol=1e-14)


@pytest.mark.parametrize("theta", [0.2, 0.6, 0.8, 1.1, 1.45])
@pytest.mark.parametrize("rel", [-0.3, -1e-7, 1e-7, 0.3, 3.0])
def test_rod_sticks_iff_mu_at_least_mu_star(rod, theta, rel):
    mu_star = _rod_closed_form(theta, 0.0)[1]
    mu = mu_star * (1 + rel)
    prob = rod.problem(theta=theta, mu=mu)
    for method in COMPLETE + ONE:
        sols = ncopt.solve(prob, method=method)
        s = _only(sols)
        mode, _, N, F, qdd = _rod_closed_form(theta, mu)
        assert mode == ("stick" if rel > 0 else "slip")
        assert s.modes == {"floor": mode}, (method, theta, mu)
        assert math.isclose(s.reactions[0], N, rel_tol=1e-11)
        assert math.isclose(s.tangential_reactions[0], F, rel_tol=1e-11)
        np.testing.assert_allclose(s.accelerations, qdd, rtol=1e-11, atol=1e-13)
        l = 1.0
        aT = s.accelerations[0] + l * math.sin(theta) * s.accelerations[2]
        if mode == "stick":
            assert aT == 0.0 or abs(aT) <= 1e-15  # the end stays put
        else:
            assert aT < 0  # it slips outwards
        assert s.gap_accelerations[0] == 0.0  # the end stays on the floor, exactly


def test_rod_beyond_the_sliding_paradox_bound_still_sticks(rod):
    # mu > 4/3 makes the *sliding* rod paradoxical near tan(theta) = 2; at rest it sticks.
    theta = math.atan(2.0)
    s = _only(ncopt.solve(rod.problem(theta=theta, mu=2.0)))
    assert s.modes == {"floor": "stick"}
    np.testing.assert_allclose(s.accelerations, _rod_closed_form(theta, 2.0)[4], rtol=1e-12)


def test_rod_non_uniform_mass_distribution(rod):
    # the closed form with k^2 != l^2 / 3 (a rod with heavy ends: k = 0.8 l)
    for theta, mu in ((0.5, 0.1), (0.5, 0.9), (1.2, 0.3)):
        s = _only(ncopt.solve(rod.problem(theta=theta, mu=mu, k=0.8, l=1.0, m=2.0)))
        mode, _, N, F, qdd = _rod_closed_form(theta, mu, k2=0.64, m=2.0)
        assert s.modes == {"floor": mode}
        np.testing.assert_allclose([s.reactions[0], s.tangential_reactions[0]], [N, F], rtol=1e-12)
        np.testing.assert_allclose(s.accelerations, qdd, rtol=1e-12)


# -- a box pushed at rest ---------------------------------------------------------------------
# Half-width a, half-height b, k^2 = (a^2 + b^2) / 3; corners (-+a, -b) from the centre; push P
# at (-a, h - b).  Moments about the centre: a corner force (F, N) gives -+a N + b F, the push
# (b - h) P.
# Stick (no motion):  F_L + F_R = -P,  N_L + N_R = m g,  a (N_R - N_L) = h P: the normal
#   reactions are fixed, N_L,R = (m g -+ h P / a) / 2, the friction split is not: any
#   |F_i| <= mu N_i with the right sum.  Possible iff N_L >= 0 (h P <= a m g) and P <= mu m g.
# Slide (both corners slip forwards, F_i = -mu N_i, no rotation):  xdd = P / m - mu g,
#   a (N_R - N_L) = b mu m g + (h - b) P; needs P > mu m g and N_L >= 0.
# Tip about the right corner (N_L = 0, the right corner sticking): moment about it
#   I_R thdd = a m g - h P with I_R = m (k^2 + a^2 + b^2); the centre then accelerates by
#   thdd z x (G - R) = thdd (-b, -a); F_R = m xdd - P, N_R = m ydd + m g.
def _box(P, h, mu, a=0.5, b=0.5, m=1.0, g=9.81):
    if h * P <= a * m * g and P <= mu * m * g:
        return "stick", ((m * g - h * P / a) / 2, (m * g + h * P / a) / 2), None, np.zeros(3)
    if h * P > a * m * g:
        IR = m * ((a * a + b * b) / 3 + a * a + b * b)
        thdd = (a * m * g - h * P) / IR
        qdd = np.array([-b * thdd, -a * thdd, thdd])
        FR, NR = m * qdd[0] - P, m * qdd[1] + m * g
        assert abs(FR) <= mu * NR, "this case assumes the right corner sticks"
        return "tip", (0.0, NR), (0.0, FR), qdd
    dN = (b * mu * m * g + (h - b) * P) / a
    NL, NR = (m * g - dN) / 2, (m * g + dN) / 2
    assert NL >= 0, "this case assumes no tipping"
    return "slide", (NL, NR), (-mu * NL, -mu * NR), np.array([P / m - mu * g, 0.0, 0.0])


@pytest.mark.parametrize("method", COMPLETE + ONE)
@pytest.mark.parametrize("P, h, mu", [(2.0, 0.5, 0.5), (4.0, 0.2, 0.5), (0.0, 0.5, 0.5),
                                      (4.9, 0.5, 0.5)])
def test_box_at_rest_is_statically_indeterminate(box, method, P, h, mu):
    sols = ncopt.solve(box.problem(P=P, h=h, mu=mu), method=method)
    kind, (NL, NR), _, _ = _box(P, h, mu)
    assert kind == "stick"
    assert sols.status is ncopt.Status.CONTINUUM and sols.count == math.inf
    assert sols.complete == (method in COMPLETE)
    # the split of friction is a continuum; normal reactions and accelerations are unique
    assert sols.unique == {"reactions": True, "tangential_reactions": False,
                           "gap_accelerations": True, "accelerations": True}
    for s in sols:
        assert s.modes == {"left": "stick", "right": "stick"}
        np.testing.assert_allclose(s.reactions, [NL, NR], rtol=1e-12)
        assert math.isclose(s.tangential_reactions.sum(), -P, abs_tol=1e-12)
        assert np.all(np.abs(s.tangential_reactions) <= mu * s.reactions * (1 + 1e-12))
        assert s.accelerations.tolist() == [0.0, 0.0, 0.0]


@pytest.mark.parametrize("method", COMPLETE + ONE)
@pytest.mark.parametrize("P, h, mu, kind", [
    (6.0, 0.5, 0.5, "slide"), (3.0, 0.1, 0.2, "slide"), (5.0, 0.9, 0.5, "slide"),
    (6.0, 0.9, 2.0, "tip"), (8.0, 0.8, 1.5, "tip")])
def test_box_slides_or_tips_about_its_right_corner(box, method, P, h, mu, kind):
    assert _box(P, h, mu)[0] == kind
    _, N, F, qdd = _box(P, h, mu)
    s = _only(ncopt.solve(box.problem(P=P, h=h, mu=mu), method=method))
    modes = {"slide": {"left": "slip", "right": "slip"}, "tip": {"left": "open", "right": "stick"}}
    assert s.modes == modes[kind]
    np.testing.assert_allclose(s.reactions, N, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s.tangential_reactions, F, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s.accelerations, qdd, rtol=1e-12, atol=1e-14)
    if kind == "tip":
        assert s.gap_accelerations[0] > 0  # the left corner lifts


@pytest.mark.parametrize("rel", [-1e-6, 1e-6])
def test_box_around_the_slide_threshold(box, rel):
    # P = mu m g (1 + rel): just below a continuum at rest, just above a slide with xdd ~ rel
    mu = 0.5
    P = mu * 9.81 * (1 + rel)
    for method in COMPLETE + ONE:
        sols = ncopt.solve(box.problem(P=P, h=0.5, mu=mu), method=method)
        if rel < 0:
            assert sols.status is ncopt.Status.CONTINUUM
        else:
            s = _only(sols)
            assert s.modes == {"left": "slip", "right": "slip"}
            assert math.isclose(s.accelerations[0], P - mu * 9.81, rel_tol=1e-8)


@pytest.mark.parametrize("rel", [-1e-6, 1e-6])
def test_box_around_the_tipping_threshold(box, rel):
    # h P = a m g (1 + rel), mu large: below the box stays (continuum), above it tips.
    h, mu = 0.8, 2.0
    P = 0.5 * 9.81 / h * (1 + rel)
    for method in COMPLETE + ONE:
        sols = ncopt.solve(box.problem(P=P, h=h, mu=mu), method=method)
        if rel < 0:
            assert sols.status is ncopt.Status.CONTINUUM
            assert all(s.modes == {"left": "stick", "right": "stick"} for s in sols)
        else:
            s = _only(sols)
            assert s.modes == {"left": "open", "right": "stick"}
            assert s.accelerations[2] < 0 and math.isclose(
                s.accelerations[2], _box(P, h, mu)[3][2], rel_tol=1e-9)


@pytest.mark.slow
def test_box_with_mpcc(box):
    for P, h, mu, kind in ((2.0, 0.5, 0.5, "stick"), (6.0, 0.5, 0.5, "slide"),
                           (6.0, 0.9, 2.0, "tip")):
        sols = ncopt.solve(box.problem(P=P, h=h, mu=mu), method="mpcc")
        assert _box(P, h, mu)[0] == kind
        if kind == "stick":
            assert sols.status is ncopt.Status.CONTINUUM
        else:
            np.testing.assert_allclose(_only(sols).accelerations, _box(P, h, mu)[3], rtol=1e-9)


# -- the reference and the methods agree -------------------------------------------------------
@pytest.mark.parametrize("scene_file, params", [
    (BLOCK, dict(alpha=0.7, mu=0.4)), (BLOCK, dict(alpha=0.2, mu=0.4, P=-6.0)),
    (ROD, dict(theta=0.3, mu=0.2)), (ROD, dict(theta=1.3, mu=0.9)),
    (BOX, dict(P=2.0)), (BOX, dict(P=6.0)), (BOX, dict(P=6.0, h=0.9, mu=2.0))])
def test_every_method_agrees_with_the_exact_mode_visit(scene_file, params):
    prob = ncopt.load_scene(scene_file).problem(**params)
    ref = physical_solutions(prob)
    for method in COMPLETE + ONE:
        sols = ncopt.solve(prob, method=method)
        assert (sols.status is ncopt.Status.CONTINUUM) == ref.continuum
        if not ref.continuum:
            assert sols.count == ref.count == 1


def _particle(mu=0.5):
    """A unit point mass at rest on the floor y = 0 with applied force (Fx, Fy)."""
    import casadi as ca

    P = ncopt.Parameters({"mu": mu, "Fx": 0.0, "Fy": -1.0}, nonnegative=["mu"],
                         loads=["Fx", "Fy"])
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    return ncopt.Scene.from_mechanics(
        name="particle", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * (xd**2 + yd**2),
        forces=ca.vertcat(P["Fx"], P["Fy"]),
        contacts=[ncopt.Contact("floor", gap=y, kind="unilateral", mu=P["mu"], tangent=x)],
        state={"q": [0, 0], "qdot": [0, 0]})


@pytest.mark.parametrize("method", COMPLETE + ONE)
@pytest.mark.parametrize("Fx", [-1.0, 0.0, 2.0])
def test_open_contact_is_one_solution_not_a_continuum(method, Fx):
    # Pulled off the floor (Fy = 1 > 0): N = 0, F = 0, qdd = (Fx, 1).  The LCP leaves the
    # split aT = aT+ - aT- free there (a continuum of LCP solutions); physically one.
    sols = ncopt.solve(_particle().problem(Fx=Fx, Fy=1.0), method=method)
    assert sols.status is ncopt.Status.SOLVED
    s = _only(sols)
    assert s.modes == {"floor": "open"}
    assert s.reactions.tolist() == [0.0] and s.tangential_reactions.tolist() == [0.0]
    assert s.accelerations.tolist() == [Fx, 1.0]
    assert not sols.degenerate


def test_particle_stick_slip_both_ways():
    # Fy = -1 (N = 1), mu = 0.5: |Fx| <= 0.5 sticks with F = -Fx, beyond it slips with
    # F = -0.5 sign(Fx) and xdd = Fx - 0.5 sign(Fx).
    scene = _particle()
    for Fx in (-2.0, -0.5, 0.25, 0.5, 2.0):
        s = _only(ncopt.solve(scene.problem(Fx=Fx, Fy=-1.0)))
        if abs(Fx) <= 0.5:
            assert s.modes == {"floor": "stick"} and s.accelerations.tolist() == [0.0, 0.0]
            assert s.tangential_reactions.tolist() == [-Fx]
        else:
            assert s.modes == {"floor": "slip"}
            assert s.tangential_reactions.tolist() == [-0.5 * math.copysign(1, Fx)]
            assert s.accelerations.tolist() == [Fx - 0.5 * math.copysign(1, Fx), 0.0]


# -- certify, classify and adversarial loads over every physical load ---------------------------
# One sticking contact with Delassus matrix W = [[a, b], [b, c]] (positive definite) and any load
# (cN, cT).  Closed: aN = a N + b F + cN = 0, so with phi = F / N in [-mu, mu],
# N(phi) = -cN / (a + b phi) and aT(phi) = -cN (b + c phi) / (a + b phi) + cT, whose derivative
# in phi is -cN (ac - b^2) / (a + b phi)^2.  If a - mu |b| > 0: for cN > 0 no closed mode has
# N >= 0 (a N + b F >= (a - mu|b|) N >= 0 = -cN < 0 is impossible), only "open"; for cN < 0,
# aT(phi) is strictly increasing, and the friction law (phi = -mu with aT >= 0, phi = mu with
# aT <= 0, else aT = 0) picks exactly one phi.  So one solution for every load.  If
# a - mu |b| < 0, a load with cN > 0 has the open solution and a closed one with N > 0 for the
# phi = -mu sign(b) whose denominator is negative, with cT chosen to make aT's sign fit: two or
# more.  Criterion: unique for every load iff mu < a / |b|.
# Block (point mass, n and t orthonormal): W = I / m, b = 0: always unique.
# Rod at rest: a = (1 + l^2 c^2 / k^2) / m, b = -(l^2 s c / k^2) / m, so unique for every load iff
# mu < (k^2 + l^2 cos^2) / (l^2 sin cos) -- the sliding rod's Painleve bound (4/3 at its least).
@pytest.mark.parametrize("alpha, mu", [(0.3, 0.5), (1.2, 0.1), (0.1, 3.0)])
def test_block_is_uniquely_solvable_for_every_load(block, alpha, mu):
    prob = block.problem(alpha=alpha, mu=mu)
    cert = ncopt.certify(prob)
    assert cert.is_p is True and cert.witness is None and cert.verify()
    sing = ncopt.classify(prob)
    assert (sing.kind, sing.counts) == ("regular", (1,))
    adv = ncopt.adversarial_loads(prob)
    assert adv.multiple is None and adv.no_solution is None and adv.counts == (1,)


@pytest.mark.parametrize("theta", [0.5, math.atan(2.0), 1.3])
@pytest.mark.parametrize("rel", [-1e-6, 1e-6])
def test_rod_at_rest_unique_for_every_load_iff_below_the_painleve_bound(rod, theta, rel):
    s, c = math.sin(theta), math.cos(theta)
    bound = (1 / 3 + c * c) / (s * c)
    prob = rod.problem(theta=theta, mu=bound * (1 + rel))
    cert = ncopt.certify(prob)
    assert cert.is_p is (rel < 0)
    assert cert.verify()
    sing = ncopt.classify(prob)
    if rel < 0:
        assert (sing.kind, sing.counts) == ("regular", (1,))
        return
    w = cert.witness
    assert w.count != 1 and w.count >= 2  # an open and a closed solution at least
    # the witness is a force at this state: solving that problem gives the same count
    assert w.solved.count == w.count and w.solved.complete
    assert np.all(np.isfinite(w.forces))
    assert sing.kind == "singular" and 1 in sing.counts and max(sing.counts) >= 2
    adv = ncopt.adversarial_loads(prob)
    assert adv.multiple is not None and adv.multiple.count == max(sing.counts)
    assert adv.multiple.margin > 0 and adv.verify()


def test_box_at_rest_is_not_unique_a_continuum_of_reactions(box):
    prob = box.problem()
    cert = ncopt.certify(prob)
    assert cert.is_p is False and cert.witness.count == math.inf and cert.verify()
    assert cert.witness.solved.unique["accelerations"] is True
    assert ncopt.classify(prob).kind == "degenerate"
    adv = ncopt.adversarial_loads(prob)
    assert adv.multiple is not None and adv.multiple.count == math.inf and adv.verify()
    import json

    for result in (cert, ncopt.classify(prob), adv):
        json.dumps(result.as_dict(), allow_nan=False)


def test_sticking_sweeps_equal_the_per_point_api(rod):
    from ncopt.studies.sweeps import sweep

    grid = {"theta": np.linspace(0.3, 1.4, 4), "mu": np.linspace(0.1, 2.0, 4)}
    for what in ("solve", "certify", "classify"):
        ds = sweep(rod, grid=grid, what=what, progress=False)
        for i, th in enumerate(grid["theta"]):
            for j, mu in enumerate(grid["mu"]):
                prob = rod.problem(theta=th, mu=mu)
                if what == "solve":
                    assert ds["count"].values[i, j] == ncopt.solve(prob).count
                elif what == "certify":
                    assert ds["is_p"].values[i, j] == float(ncopt.certify(prob).is_p)
                else:
                    assert ds["kind"].values[i, j] == ncopt.classify(prob).kind


def test_sticking_pairs_are_named_per_pair(rod):
    prob = rod.problem()
    assert prob.pair_names == ("floor", "floor.t+", "floor.t-")
    assert ncopt.as_problem(prob).pair_names == prob.pair_names
    assert prob.mapping().k == 3 and prob.pair_roles[1] == (0, "t+")


@pytest.mark.slow
def test_stick_slip_example_writes_its_figure(tmp_path):
    import subprocess
    import sys

    from conftest import ROOT

    r = subprocess.run([sys.executable, str(ROOT / "examples" / "stick_slip_regions.py"),
                        "--out", str(tmp_path), "--n", "16"], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "stick_slip_regions.png"
    assert out.stat().st_size > 10_000 and f"wrote {out}" in r.stdout
    assert "closed form off one grid step: True" in r.stdout
    assert "Painleve bound on the coarse grid: True" in r.stdout


# -- at the edges: scalings, one ulp around a threshold, moving sticking contacts -------------
@pytest.mark.parametrize("e", [-900, -300, 300, 900])
def test_block_mode_is_invariant_under_power_of_two_mass(block, e):
    # N = m g cos(alpha) and F scale with m; the mode and the accelerations do not.
    m = 2.0 ** e
    for alpha, mode in ((0.3, "stick"), (0.7, "slip")):
        s = _only(ncopt.solve(block.problem(alpha=alpha, mu=0.5, m=m)))
        ref = _block_closed_form(alpha, 0.5, m=m)
        assert s.modes == {"incline": mode} == {"incline": ref[0]}
        assert math.isclose(s.reactions[0], ref[1], rel_tol=1e-12)
        np.testing.assert_allclose(s.accelerations, ref[3] * np.array(
            [math.cos(alpha), math.sin(alpha)]), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("e", [-200, 200])
def test_rod_threshold_is_invariant_under_power_of_two_length(rod, e):
    l = 2.0 ** e
    theta = 0.9
    mu_star = _rod_closed_form(theta, 0.0)[1]
    for rel, mode in ((-1e-6, "slip"), (1e-6, "stick")):
        s = _only(ncopt.solve(rod.problem(theta=theta, mu=mu_star * (1 + rel), l=l,
                                          k=l / math.sqrt(3.0))))
        assert s.modes == {"floor": mode}


def test_methods_agree_one_ulp_around_the_rod_threshold(rod):
    # The float data decide the mode exactly; every method must give the same answer as the
    # exact mode visit at the floats next to mu*.
    theta = 0.7
    mu0 = _rod_closed_form(theta, 0.0)[1]
    for mu in (np.nextafter(mu0, 0), mu0, np.nextafter(mu0, 2)):
        prob = rod.problem(theta=theta, mu=float(mu))
        ref = physical_solutions(prob)
        assert ref.count == 1
        modes = {ncopt.solve(prob, method=m)[0].modes["floor"] for m in COMPLETE + ONE}
        assert len(modes) == 1


def _pivoting_rod(omega, mu=5.0, theta=0.8, l=1.0, m=1.0, g=9.81, Tdot=True):
    """The rod turning at omega about its end, which is at rest on the floor (sticking).

    Coordinates (x, y, theta) of the centre; end A = (x - l c, y - l s) at rest needs
    qdot = (-l s omega, l c omega, omega).  Velocity terms: Jdot qdot = l s omega^2 (gap
    y - l s), Tdot qdot = l c omega^2 (tangent x - l c)."""
    s, c = math.sin(theta), math.cos(theta)
    k2 = l * l / 3
    qdot = np.array([-l * s * omega, l * c * omega, omega])
    return ncopt.ContactProblem.from_mechanics_values(
        scene="pivoting rod", parameters={}, contact_names=("floor",), kinds=("unilateral",),
        coordinate_names=("x", "y", "angle"), C=np.diag([m, m, m * k2]), h=np.zeros(3),
        Q=np.array([0.0, -m * g, 0.0]), J=np.array([[0.0, 1.0, -l * c]]),
        Jdot_qdot=np.array([l * s * omega**2]), T=np.array([[1.0, 0.0, l * s]]),
        slip=np.array([0.0]), gap=np.zeros(1), gap_rate=np.zeros(1), mu=np.array([mu]),
        q=np.array([0.0, l * s, theta]), qdot=qdot,
        Tdot_qdot=np.array([l * c * omega**2]) if Tdot else None)


def test_a_sticking_contact_while_moving_needs_tdot_qdot():
    with pytest.raises(ncopt.SceneError, match="sticks .* while the system moves"):
        _pivoting_rod(2.0, Tdot=False)
    assert _pivoting_rod(0.0, Tdot=False).sticking == (0,)  # at rest: Tdot qdot = 0


@pytest.mark.parametrize("omega", [0.0, 1.0, 2.0])
def test_pivoting_rod_sticks_with_the_centripetal_term(omega):
    # Sticking end A fixed: the rod turns about A, thdd = -g l c / (k^2 + l^2) (moment about A),
    # and the centre accelerates by thdd z x (G - A) - omega^2 (G - A), G - A = (l c, l s):
    # F = m a_x, N = m a_y + m g.  (mu = 5 keeps it sticking; N > 0 up to omega ~ 2.6.)
    theta, l, g = 0.8, 1.0, 9.81
    s_, c = math.sin(theta), math.cos(theta)
    thdd = -g * l * c / (l * l / 3 + l * l)
    a = thdd * np.array([-l * s_, l * c]) - omega**2 * np.array([l * c, l * s_])
    sol = _only(ncopt.solve(_pivoting_rod(omega)))
    assert sol.modes == {"floor": "stick"}
    np.testing.assert_allclose(sol.accelerations, [a[0], a[1], thdd], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose([sol.tangential_reactions[0], sol.reactions[0]],
                               [a[0], a[1] + g], rtol=1e-12, atol=1e-14)


def test_load_family_of_a_sticking_problem_with_load_forces():
    # Q = (P, -m g, 0) with the load parameter P: dQ/dP = (1, 0, 0).  D = dq/dP by differences.
    def prob(P):
        return ncopt.ContactProblem.from_mechanics_values(
            scene="pushed rod", parameters={"P": P}, contact_names=("floor",),
            kinds=("unilateral",), coordinate_names=("x", "y", "angle"),
            C=np.diag([1.0, 1.0, 1 / 3]), h=np.zeros(3), Q=np.array([P, -9.81, 0.0]),
            J=np.array([[0.0, 1.0, -math.cos(0.8)]]), Jdot_qdot=np.zeros(1),
            T=np.array([[1.0, 0.0, math.sin(0.8)]]), slip=np.zeros(1), gap=np.zeros(1),
            gap_rate=np.zeros(1), mu=np.array([0.5]), q=np.zeros(3), qdot=np.zeros(3),
            load_forces={"P": [1.0, 0.0, 0.0]})

    q0, D = prob(0.5).load_family(("P",))
    np.testing.assert_allclose(D[:, 0], prob(1.5).lcp().q - q0, atol=1e-12)
    assert D[2, 0] == 0.0  # the kappa row carries no load


def test_sticking_while_moving_is_solved_by_scenes_and_sweeps_alike(tmp_path):
    # The rod pivoting on its end (end at rest, qdot != 0): the scene provides Tdot qdot (the
    # centripetal term of the end's tangential acceleration), so scene.problem solves it and
    # the sweep gives, point by point, what the per-point API gives.
    path = tmp_path / "pivot.py"
    path.write_text('''
import casadi as ca, math, ncopt
def scene():
    P = ncopt.Parameters({"theta": 0.8, "mu": 5.0, "w": 0.0}, nonnegative=("mu",))
    x, y, th = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("th")
    xd, yd, thd = ca.SX.sym("xd"), ca.SX.sym("yd"), ca.SX.sym("thd")
    floor = ncopt.Contact("floor", gap=y - ca.sin(th), mu=P["mu"], tangent=x - ca.cos(th))
    t, w = P["theta"], P["w"]
    return ncopt.Scene.from_mechanics(
        name="pivot", parameters=P, coordinates=ca.vertcat(x, y, th),
        velocities=ca.vertcat(xd, yd, thd),
        kinetic_energy=0.5 * (xd**2 + yd**2) + thd**2 / 6, forces=ca.vertcat(0, -9.81, 0),
        contacts=[floor], state={"q": [0, ca.sin(t), t],
                                 "qdot": [-ca.sin(t) * w, ca.cos(t) * w, w]})
''')
    scene = ncopt.load_scene(path)
    prob = scene.problem(w=1.0)
    assert prob.sticking == (0,)
    assert prob.mechanics["Tdot_qdot"][0] != 0.0  # the centripetal term is there
    from ncopt.studies.sweeps import sweep

    grid = {"w": [0.0, 1.0], "mu": [0.0, 5.0]}
    ds = sweep(scene, grid=grid, what="solve", progress=False)
    for i, w in enumerate(grid["w"]):
        for j, mu in enumerate(grid["mu"]):
            assert ds["count"].values[i, j] == ncopt.solve(scene.problem(w=w, mu=mu)).count
