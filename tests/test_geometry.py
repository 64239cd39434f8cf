"""Contacts from geometry (Contact.at), planar and in space, and 3D sliding friction.

Expected values are derived here (each test says how), never read off the code.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import casadi as ca
import numpy as np
import pytest
import rigid_body as rb
from conftest import PROBLEMS, ROOT

import ncopt

ROD3 = PROBLEMS / "painleve_rod_3d.py"
ROD = PROBLEMS / "painleve_rod.py"


def _particle(contact, *, state_q=(0.0, 0.0), state_qd=(1.0, 0.0), extra=None):
    """A unit point mass in the plane with gravity g and the given contact."""
    P = ncopt.Parameters({"mu": 0.5, "g": 9.81, "alpha": 0.3, **(extra or {})},
                         nonnegative=["mu"], loads=["g"])
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xdot", "ydot"))
    c = contact(P, x, y)
    return ncopt.Scene.from_mechanics(
        name="particle", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * (xd**2 + yd**2),
        forces=ca.vertcat(0, -P["g"]), contacts=[c],
        state={"q": list(state_q), "qdot": list(state_qd)})


# -- the planar point form ---------------------------------------------------------------
def test_point_form_equals_the_direct_form_for_the_klein_rod():
    # The same two guides written with gap/tangent by hand (the form problems/ used before)
    # and with Contact.at: identical G, H, c for every contact kind and sliding direction.
    def klein(form, kinds, slide):
        P = ncopt.Parameters({"l": 1.0, "k": 0.5, "phi": 0.6, "mu1": 0.9, "mu2": 0.4,
                              "X": 0.3, "Y": -1.2, "M": 0.5}, loads=("X", "Y", "M"))
        l, k, phi = P["l"], P["k"], P["phi"]
        x, y, th, xd, yd, thd = (ca.SX.sym(n) for n in ("x", "y", "a", "xd", "yd", "ad"))
        h = l * ca.sin(phi)
        if form == "direct":
            cs = [ncopt.Contact("upper", gap=h - y - l * ca.sin(th), kind=kinds[0],
                                mu=P["mu1"], tangent=x + l * ca.cos(th)),
                  ncopt.Contact("lower", gap=h + y - l * ca.sin(th), kind=kinds[1],
                                mu=P["mu2"], tangent=x - l * ca.cos(th))]
        else:
            cs = [ncopt.Contact.at("upper", point=(x + l * ca.cos(th), y + l * ca.sin(th)),
                                   normal=(0, -1), kind=kinds[0], mu=P["mu1"]),
                  ncopt.Contact.at("lower", point=(x - l * ca.cos(th), y - l * ca.sin(th)),
                                   normal=(0, 1), kind=kinds[1], mu=P["mu2"])]
        return ncopt.Scene.from_mechanics(
            name="klein", parameters=P, coordinates=ca.vertcat(x, y, th),
            velocities=ca.vertcat(xd, yd, thd),
            kinetic_energy=0.5 * (xd**2 + yd**2) + 0.5 * k**2 * thd**2,
            forces=ca.vertcat(P["X"], P["Y"], P["M"]), contacts=cs,
            state={"q": [0, 0, phi], "qdot": [slide, 0, 0]}).problem()

    for kinds in (("bilateral", "unilateral"), ("unilateral", "unilateral")):
        for slide in (1, -1):
            a, b = klein("direct", kinds, slide), klein("point", kinds, slide)
            np.testing.assert_allclose(b.G, a.G, rtol=1e-14)
            np.testing.assert_allclose(b.H, a.H, rtol=1e-14)
            np.testing.assert_allclose(b.c, a.c, rtol=1e-14)


def test_direct_form_scaling_hazard_is_real_and_the_point_form_avoids_it():
    # The docstring's warning, checked: with gap = 2y the "reaction" is N/2 of a force
    # twice as effective, so friction (which scales |N|) is halved relative to the normal
    # force; tangent = 2x doubles it.  The point form has no scale to get wrong.
    def direct(gap_scale, tan_scale):
        return _particle(lambda P, x, y: ncopt.Contact(
            "floor", gap=gap_scale * y, mu=P["mu"], tangent=tan_scale * x)).problem()

    def ratio(prob):  # friction-induced tangential acceleration per unit normal acceleration
        sol = ncopt.solve(prob)[0]
        N = sol.reactions[0]
        return -(prob.mechanics["T"].T @ prob.mechanics["D"] @ [abs(N)])[0] / (
            prob.mechanics["J"].T @ [N])[1]

    point = _particle(lambda P, x, y: ncopt.Contact.at("floor", point=(x, y), normal=(0, 1),
                                                       mu=P["mu"])).problem()
    assert math.isclose(ratio(point), -0.5, rel_tol=1e-12)  # friction = mu * normal force
    assert math.isclose(ratio(direct(1, 1)), -0.5, rel_tol=1e-12)
    assert math.isclose(ratio(direct(2, 1)), -0.25, rel_tol=1e-12)  # halved
    assert math.isclose(ratio(direct(1, 2)), -1.0, rel_tol=1e-12)  # doubled


@pytest.mark.parametrize("up", [True, False])
def test_particle_on_an_inclined_plane_matches_the_textbook(up):
    # Incline at angle alpha: unit normal n = (-sin a, cos a), along-slope direction
    # u = (cos a, sin a).  Sliding along +-u with friction mu: N = g cos a and the
    # acceleration along u is -g sin a -+ mu g cos a (friction opposes the slip).
    alpha, mu, g = 0.3, 0.5, 9.81
    speed = 1.0 if up else -1.0
    u = np.array([math.cos(alpha), math.sin(alpha)])
    scene = _particle(lambda P, x, y: ncopt.Contact.at(
        "slope", point=(x, y), normal=(-ca.sin(P["alpha"]), ca.cos(P["alpha"])), mu=P["mu"],
        origin=(0, 0)), state_qd=tuple(speed * u))
    sols = ncopt.solve(scene.problem())
    assert sols.count == 1 and sols.complete
    s = sols[0]
    assert math.isclose(s.reactions[0], g * math.cos(alpha), rel_tol=1e-12)
    along = -g * math.sin(alpha) - math.copysign(mu * g * math.cos(alpha), speed)
    np.testing.assert_allclose(s.accelerations, along * u, atol=1e-12)


def test_symbolic_normal_is_checked_at_every_parameter_point():
    # n = (sin a, cos a) * (1 + extra): unit only where extra = 0.
    scene = _particle(lambda P, x, y: ncopt.Contact.at(
        "floor", point=(x, y), normal=((1 + P["extra"]) * ca.sin(P["alpha"]),
                                       (1 + P["extra"]) * ca.cos(P["alpha"])),
        mu=P["mu"]), extra={"extra": 0.0}, state_qd=(math.cos(0.3), -math.sin(0.3)))
    assert ncopt.solve(scene.problem()).count == 1
    with pytest.raises(ncopt.SceneError, match=r"contact 'floor': the normal .* has length 1\.1"):
        scene.problem(extra=0.1)
    with pytest.raises(ncopt.SceneError, match="at the default parameters"):
        _particle(lambda P, x, y: ncopt.Contact.at("floor", point=(x, y),
                                                   normal=(0, 2 + P["alpha"]), mu=P["mu"]))


@pytest.mark.parametrize("normal, message", [
    ((0, 0), "the normal is zero"),
    ((0, 2), r"has length 2, not 1"),
    ((0.6, 0.8, 0.0), "normal must have 2 entries like the point"),
    ((float("nan"), 1.0), "not finite"),
])
def test_bad_normals_are_scene_errors_naming_the_contact(normal, message):
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    with pytest.raises(ncopt.SceneError, match=rf"contact 'foot'.*{message}"):
        ncopt.Contact.at("foot", point=(x, y), normal=normal)


def test_other_bad_point_contacts():
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    with pytest.raises(ncopt.SceneError, match="point must have 2 .planar. or 3 entries"):
        ncopt.Contact.at("foot", point=(x,), normal=(1,))
    with pytest.raises(ncopt.SceneError, match="origin must have 2 entries"):
        ncopt.Contact.at("foot", point=(x, y), normal=(0, 1), origin=(0, 0, 0))
    with pytest.raises(ncopt.SceneError, match="not both"):
        ncopt.Contact("foot", gap=y, tangent=x, point=(x, y), normal=(0, 1))
    with pytest.raises(ncopt.SceneError, match="give a gap"):
        ncopt.Contact("foot")
    # a normal or an origin that moves with the body is not a fixed plane
    with pytest.raises(ncopt.SceneError, match="normal .the surface is a fixed plane"):
        _particle(lambda P, x, y: ncopt.Contact.at("foot", point=(x, y),
                                                   normal=(ca.sin(x), ca.cos(x))))
    with pytest.raises(ncopt.SceneError, match="origin .a fixed point of the surface"):
        _particle(lambda P, x, y: ncopt.Contact.at("foot", point=(x, y), normal=(0, 1),
                                                   origin=(x, 0)))


def test_a_point_off_its_surface_is_refused():
    scene = _particle(lambda P, x, y: ncopt.Contact.at("foot", point=(x, y), normal=(0, 1),
                                                       origin=(0, 0)), state_q=(0.0, 0.25))
    with pytest.raises(ncopt.SceneError, match=r"contact 'foot': the contact point is not on its "
                                               r"surface .*n.\(p - origin\) = 0\.25"):
        scene.problem()


def test_a_separating_point_contact_is_refused():
    scene = _particle(lambda P, x, y: ncopt.Contact.at("foot", point=(x, y), normal=(0, 1)),
                      state_qd=(1.0, 0.5))
    with pytest.raises(ncopt.SceneError, match="contact 'foot' is opening or closing"):
        scene.problem()


# -- Painleve's rod in space --------------------------------------------------------------
def _mu_star(theta, beta):
    """Our threshold (derived in problems/painleve_rod_3d.py): the uniform rod's leading
    threshold (1 + 3 cos^2)/(3 sin cos) divided by cos(beta); none for cos(beta) <= 0."""
    cb = math.cos(beta)
    if cb <= 0:
        return math.inf
    return (1 + 3 * math.cos(theta) ** 2) / (3 * math.sin(theta) * math.cos(theta) * cb)


def test_3d_rod_in_its_plane_is_the_planar_rod():
    s3, s2 = ncopt.load_scene(ROD3), ncopt.load_scene(ROD)
    for theta, mu, thetadot in ((0.8, 0.5, 0.0), (1.1, 1.5, 5.0), (0.3, 2.0, -1.0)):
        a = s3.problem(theta=theta, mu=mu, thetadot=thetadot)
        b = s2.problem(theta=theta, mu=mu, thetadot=thetadot)
        for m in ("G", "H", "c"):
            np.testing.assert_allclose(getattr(a, m), getattr(b, m), rtol=1e-13, atol=1e-13)
    # and the trailing end (beta = pi) is the planar trailing end
    a = s3.problem(beta=math.pi, mu=2.0)
    b = ncopt.load_scene(ROD, leading=False).problem(mu=2.0)
    np.testing.assert_allclose(a.H, b.H, rtol=1e-13)


def test_3d_rod_normal_coefficient_matches_the_derivation():
    # a = (1/m)[1 + (l^2/k^2) cos t (cos t - mu sin t cos beta)] (problems/painleve_rod_3d.py);
    # the rates enter c only, so a must not depend on them.
    scene = ncopt.load_scene(ROD3)
    for theta, beta, mu, l, k, m in ((0.8, 0.4, 1.2, 1.0, 0.6, 2.0), (1.2, 1.4, 0.3, 0.5, 0.1, 1.0),
                                     (0.4, 2.6, 3.0, 2.0, 1.5, 0.5)):
        p = scene.problem(theta=theta, beta=beta, mu=mu, l=l, k=k, m=m, thetadot=0.7,
                          psidot=-0.4, speed=2.5)
        a = (1 + (l / k) ** 2 * math.cos(theta) * (
            math.cos(theta) - mu * math.sin(theta) * math.cos(beta))) / m
        assert math.isclose((p.G + p.H)[0, 0], a, rel_tol=1e-12)
        # friction is along the slip: slip speed and direction are those of the instant
        assert math.isclose(p.mechanics["slip"][0], 2.5, rel_tol=1e-12)


def test_3d_rod_centripetal_term_without_turning_out_of_plane():
    # psidot = 0: the end's normal acceleration without contact force is
    # -g + l sin(theta) thetadot^2 (the planar rod's), whatever the slip direction.
    scene = ncopt.load_scene(ROD3)
    for beta in (0.0, 0.9, 2.0):
        p = scene.problem(beta=beta, theta=0.7, thetadot=3.0)
        assert math.isclose(p.c[0], -9.81 + math.sin(0.7) * 9.0, rel_tol=1e-12)


@pytest.mark.parametrize("theta, beta", [(math.atan(2.0), 0.0), (math.atan(2.0), 0.8),
                                         (0.6, 1.2), (1.3, 0.3)])
def test_3d_rod_paradox_threshold_on_both_sides(theta, beta):
    scene = ncopt.load_scene(ROD3)
    mu_star = _mu_star(theta, beta)
    below = scene.problem(theta=theta, beta=beta, mu=mu_star * (1 - 1e-7))
    above = scene.problem(theta=theta, beta=beta, mu=mu_star * (1 + 1e-7))
    assert ncopt.certify(below).is_p is True and ncopt.certify(above).is_p is False
    assert ncopt.classify(below).kind == "regular" and ncopt.classify(above).kind == "fold"
    # gravity only: one solution below, none above (gdd = a N - g with a < 0)
    assert ncopt.solve(below).count == 1 and ncopt.solve(above).count == 0


def test_3d_rod_least_threshold_is_four_thirds_over_cos_beta():
    scene = ncopt.load_scene(ROD3)
    beta = 0.7
    least = 4 / (3 * math.cos(beta))
    assert math.isclose(_mu_star(math.atan(2.0), beta), least, rel_tol=1e-14)
    for theta in np.linspace(0.05, 1.52, 60):
        p = scene.problem(theta=theta, beta=beta, mu=least * (1 - 1e-6))
        assert ncopt.certify(p).is_p is True


def test_3d_rod_sliding_across_its_plane_is_paradox_free():
    scene = ncopt.load_scene(ROD3)
    for beta in (math.pi / 2, 2.0, math.pi):
        for mu in (1.0, 10.0, 100.0):
            assert ncopt.certify(scene.problem(beta=beta, mu=mu, theta=1.0)).is_p is True


def test_3d_contact_that_does_not_slip_uses_the_circular_cone():
    scene = ncopt.load_scene(ROD3)
    prob = scene.problem(speed=0.0)
    assert ncopt.as_problem(prob).cone is prob and prob.sticking == (0,)
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count >= 1 and sols.residual < 1e-12
    # without friction there is no direction to choose: a frictionless contact is fine
    sols = ncopt.solve(scene.problem(speed=0.0, mu=0.0))
    assert sols.count == 1 and math.isclose(sols[0].reactions[0], 9.81 / (1 + 3 * math.cos(
        0.8) ** 2), rel_tol=1e-12)  # N = g / a with a = 1 + 3 cos^2 (mu = 0), m = 1


# -- a 3D scene with several contacts, through everything downstream ---------------------
def test_box_with_point_contacts_matches_newton_euler():
    for names in (("corner_a",), ("corner_a", "corner_b"), ("corner_a", "corner_b", "corner_c")):
        prob = rb.box_scene(names).problem()
        G, H, c = rb.newton_euler(names, [rb.MU[n] for n in names])
        np.testing.assert_allclose(prob.G, G, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(prob.H, H, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(prob.c, c, rtol=1e-12, atol=1e-13)


def test_3d_scene_runs_through_every_method_and_analysis():
    names = ("corner_a", "corner_b")
    scene = rb.box_scene(names)
    # With friction large enough on corner_b its own minor (G + H)_bb turns negative:
    # find the threshold from the matrices and check both sides with every tool.
    p0 = scene.problem(mu_corner_b=1.0)
    per_mu = -(p0.H[1, 1])  # H is linear in mu_b
    mu_b = p0.G[1, 1] / per_mu
    good, bad = scene.problem(mu_corner_b=0.9 * mu_b), scene.problem(mu_corner_b=1.1 * mu_b)
    ref_good = ncopt.solve(good)
    assert ref_good.complete and ref_good.count == 1
    for method in ("milp", "lemke"):
        other = ncopt.solve(good, method=method)
        np.testing.assert_allclose(other[0].reactions, ref_good[0].reactions, atol=1e-9)
    assert ncopt.certify(good).is_p is True and ncopt.certify(bad).is_p is False
    assert ncopt.certify(bad).verify()
    assert ncopt.classify(good).kind == "regular"
    assert ncopt.classify(bad).kind in ("fold", "cusp", "double_fold")
    adv = ncopt.adversarial_loads(bad)
    assert adv.multiple is not None or adv.no_solution is not None
    assert ncopt.adversarial_loads(good).multiple is None
    ds = ncopt.sweep(scene, grid={"mu_corner_b": [0.9 * mu_b, 1.1 * mu_b]}, what="certify")
    assert ds["is_p"].values.tolist() == [1.0, 0.0]
    from ncopt.studies.report import analyze

    report = analyze(bad, scene=scene)
    assert report["certificate"]["is_p"] is False and report["certificate"]["verified"]


@pytest.mark.slow
def test_3d_rod_through_the_command_line(tmp_path):
    out = subprocess.run([sys.executable, "-m", "ncopt.cli", "solve", str(ROD3), "--set",
                          "mu=3", "--set", "theta=1.1", "--set", "beta=0.3", "--set",
                          "thetadot=5", "--json"], capture_output=True, text=True, cwd=ROOT,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    # a = 1 + 3 cos(1.1)(cos(1.1) - 3 sin(1.1) cos(0.3)) < 0 and c = -g + sin(1.1) 25 > 0:
    # a fold with two solutions, N = 0 and N = -c / a
    a = 1 + 3 * math.cos(1.1) * (math.cos(1.1) - 3 * math.sin(1.1) * math.cos(0.3))
    c = -9.81 + math.sin(1.1) * 25
    assert a < 0 < c and doc["count"] == 2
    reactions = sorted(s["reactions"]["floor"] for s in doc["solutions"])
    np.testing.assert_allclose(reactions, [0.0, -c / a], atol=1e-9)
    r = subprocess.run([sys.executable, "-m", "ncopt.cli", "analyze", str(ROD3), "--grid",
                        "mu=0:6:7", "--grid", "beta=0:3:4", "--out", str(tmp_path)],
                       capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "report.json").is_file()


# -- the edges of the float range ---------------------------------------------------------
@pytest.mark.parametrize("scale, mass", [(2.0**-20, 2.0**-60), (2.0**40, 2.0**60)])
def test_3d_rod_is_invariant_under_power_of_two_rescaling(scale, mass):
    # Lengths (l, k) and the slip speed times s, the mass times M: a = (1/m)[...] depends
    # on l/k only, so G and H scale by exactly 1/M (powers of two: no rounding) and the
    # certificate does not change.  (Slip speeds below 1e-9 count as zero, like the planar
    # rule, so s stays above that: see test_slip_speed_at_the_zero_threshold.)
    scene = ncopt.load_scene(ROD3)
    base = dict(theta=0.9, beta=0.6, mu=1.7, l=1.0, k=0.5, m=3.0, speed=1.0, thetadot=0.0)
    a = scene.problem(**base)
    b = scene.problem(**{**base, "l": scale, "k": 0.5 * scale, "speed": scale,
                         "m": 3.0 * mass})
    np.testing.assert_allclose(b.G * mass, a.G, rtol=1e-15)
    np.testing.assert_allclose(b.H * mass, a.H, rtol=1e-15)
    assert ncopt.certify(a).is_p is ncopt.certify(b).is_p is False


def test_slip_speed_at_the_zero_threshold():
    """The slip direction is a direction: a tiny but decidable slip (2^-20) gives the same
    friction row as a unit one.  Zero is relative to the terms the slip is made of
    (:func:`ncopt.mechanics.instant.negligible`: ``|v| <= 1e-9 sum_i |B^T Jv_i qdot_i|``).
    At thetadot = 0 the end's velocity is the centre's alone, ``speed * s``, so its terms
    are of the size of the slip itself: 1e-12 is a slip (same row), not zero (under the
    former absolute rule ``1e-9 max(1, max |qdot|)`` it was).  With thetadot = 1 the end's
    velocity is the centre's ``speed s + l e'`` minus ``l e'``, terms of size
    ``l |e'| = 1``, and 1e-12 <= 1e-9 is zero: a contact at rest (the circular cone).
    The smallest subnormal speed 5e-324 follows the same rule: the slip speed is a length
    computed without squares (``hypot``: 5e-324, not the 0 its squared length underflows
    to), so at thetadot = 0 it slides with the unit speed's solution (no velocity enters
    Lagrange's equations but the slip's direction, which the exact data keep: the float
    row is rounded to the subnormal grid), and at thetadot = 1 it is at rest."""
    scene = ncopt.load_scene(ROD3)
    unit, tiny = scene.problem(beta=0.4), scene.problem(beta=0.4, speed=2.0**-20)
    np.testing.assert_allclose(tiny.mechanics["T"], unit.mechanics["T"], rtol=1e-12)
    np.testing.assert_allclose(tiny.H, unit.H, rtol=1e-12)
    alone = scene.problem(beta=0.4, speed=1e-12)
    assert ncopt.as_problem(alone).cone is None
    np.testing.assert_allclose(alone.mechanics["T"], unit.mechanics["T"], rtol=1e-12)
    assert ncopt.as_problem(scene.problem(beta=0.4, speed=1e-12, thetadot=1.0)).cone \
        is not None
    slowest = scene.problem(beta=0.4, speed=5e-324)  # the smallest subnormal
    assert ncopt.as_problem(slowest).cone is None
    (a,), (b,) = ncopt.solve(unit), ncopt.solve(slowest)
    assert b.modes == a.modes == {"floor": "sliding"}
    assert b.reactions.tolist() == a.reactions.tolist()
    assert b.accelerations.tolist() == a.accelerations.tolist()
    assert ncopt.as_problem(scene.problem(beta=0.4, speed=5e-324, thetadot=1.0)).cone \
        is not None


def test_unit_normal_tolerance():
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    # the rounding of cos/sin and of typed decimals is accepted (and normalised away) ...
    ncopt.Contact.at("foot", point=(x, y), normal=(math.sin(0.3), math.cos(0.3)))
    ncopt.Contact.at("foot", point=(x, y), normal=(0.0, 1.0 + 1e-12))
    # ... a normal off by more than 1e-9 is not a unit normal
    with pytest.raises(ncopt.SceneError, match="not 1"):
        ncopt.Contact.at("foot", point=(x, y), normal=(0.0, 1.0 + 1e-8))
    # the normalised normal: a scene written with (0, 1 + 1e-12) equals the exact one
    a = _particle(lambda P, x, y: ncopt.Contact.at("f", point=(x, y), normal=(0, 1 + 1e-12),
                                                   mu=P["mu"])).problem()
    b = _particle(lambda P, x, y: ncopt.Contact.at("f", point=(x, y), normal=(0, 1),
                                                   mu=P["mu"])).problem()
    np.testing.assert_allclose(a.G, b.G, rtol=1e-15)
    np.testing.assert_allclose(a.H, b.H, rtol=1e-15)
