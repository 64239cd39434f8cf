"""Scenes whose data lie at the edges of the float range: either the exact answer, or a
refusal that names the input and the range (never a message about an intermediate
array, and never a decision taken on an underflowed or overflowed float).

Every expected value is derived in the test's docstring (Newton-Euler or statics); where
the data are rational ncopt computes the physics exactly and rounds once, so each float
it reports must equal ``float(Fraction)`` of the closed form.
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import casadi as ca
import pytest

import ncopt


def _particle_3d(vx, vy):
    """A unit point mass on the floor z = 0 (n = (0, 0, 1)), weight 1, mu = 1/2, moving
    with the velocity (vx, vy, 0) given as parameters."""
    x, y, z, xd, yd, zd = (ca.SX.sym(n) for n in ("x", "y", "z", "xd", "yd", "zd"))
    P = ncopt.Parameters({"mu": 0.5, "vx": vx, "vy": vy})
    c = ncopt.Contact.at("floor", point=ca.vertcat(x, y, z), normal=(0, 0, 1), mu=P["mu"])
    return ncopt.Scene.from_mechanics(
        name="particle3d", parameters=P, coordinates=ca.vertcat(x, y, z),
        velocities=ca.vertcat(xd, yd, zd), kinetic_energy=0.5 * (xd**2 + yd**2 + zd**2),
        forces=ca.vertcat(0, 0, -1), contacts=[c],
        state={"q": [0, 0, 0], "qdot": [P["vx"], P["vy"], 0]})


# -- item 3: lengths of normals and slips without underflowing squares ------------------------
@pytest.mark.parametrize("v", [1.0, 1e-200, 2.0**-1070, 1e300])
def test_a_slow_3d_slip_slides_along_its_direction(v):
    """Velocity (3v, 4v, 0): the slip direction is (3/5, 4/5) whatever v > 0 (the speed
    is 5v; |(3e-200, 4e-200)| computed as sqrt(sum of squares) underflows to 0, which
    made the particle "at rest" in the friction cone).  Newton-Euler: N = 1 (weight 1,
    zdd = 0), F = -mu N (3/5, 4/5) = (-3/10, -2/5), so qdd = (-3/10, -2/5, 0), the mode
    "sliding" and the tangential reaction -mu N = -1/2."""
    p = _particle_3d(3 * v, 4 * v).problem()
    assert isinstance(p, ncopt.ContactProblem)
    (s,) = ncopt.solve(p)
    assert s.modes == {"floor": "sliding"}
    assert s.reactions.tolist() == [1.0]
    assert s.tangential_reactions.tolist() == [-0.5]
    assert s.accelerations.tolist() == [float(Fr(-3, 10)), float(Fr(-2, 5)), 0.0]


@pytest.mark.parametrize("normal, shown", [((0, 1e-200), r"1e-200"),
                                           ((0, 5e-324), r"4\.94[0-9]*e-324"),
                                           ((0, 1e200), r"1e\+200")])
def test_a_tiny_or_huge_normal_is_refused_with_its_length(normal, shown):
    """A normal must be a unit vector (its length is checked: a user's (0, 2) is refused
    as "length 2, not 1", tests/test_geometry.py); (0, 1e-200) has the length 1e-200,
    not 0 (the squares underflowed: "the normal is zero" named the wrong cause), and
    (0, 1e200) has 1e200, not inf."""
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    with pytest.raises(ncopt.SceneError, match=rf"has length {shown}, not 1"):
        ncopt.Contact.at("floor", point=(x, y), normal=normal, mu=0.5)


def test_a_urdf_frame_slipping_at_1e_200_slides_like_at_1():
    """The URDF Painleve rod (tests/test_robots.py) at theta = 1 with the tip sliding at
    speed s along +x and thetadot = 0: no velocity enters Lagrange's equations but the
    slip's direction (no centripetal terms), so the contact problem at s = 1e-200 is the
    one at s = 1 -- the frame slides (|v_t| computed without squares: 1e-200, not 0)."""
    pytest.importorskip("pinocchio")
    from pathlib import Path

    urdf = Path(__file__).parent / "data" / "urdf" / "painleve_rod.urdf"
    problems = []
    for speed in (1.0, 1e-200):
        scene = ncopt.Scene.from_urdf(urdf, contacts=[ncopt.FrameContact("tip", mu=0.5)],
                                      q=[0.0, 0.5 * math.sin(1.0), 1.0], v=[speed, 0.0, 0.0],
                                      floating_base=False)
        problems.append(scene.problem())
    a, b = problems
    assert isinstance(b, ncopt.ContactProblem) and not b.sticking
    for m in ("G", "H", "c"):
        assert getattr(a, m).tolist() == getattr(b, m).tolist()
    (sa,), (sb,) = ncopt.solve(a), ncopt.solve(b)
    assert sb.modes == sa.modes == {"tip": "sliding"}
    assert sb.reactions.tolist() == sa.reactions.tolist()
    assert sb.accelerations.tolist() == sa.accelerations.tolist()


# -- item 4: the sign of a friction coefficient is its exact sign ------------------------------
def _pushed_point(mu_of, values):
    """A unit point mass at rest on the floor (n = (0, 1), t = (1, 0)), weight 1, pushed
    by Fx along the floor; its friction coefficient mu_of(P), an expression."""
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    P = ncopt.Parameters({**values, "Fx": 1.0}, loads=("Fx",))
    c = ncopt.Contact.at("c", point=ca.vertcat(x, y), normal=(0, 1), mu=mu_of(P))
    return ncopt.Scene.from_mechanics(
        name="pushed", parameters=P, coordinates=ca.vertcat(x, y), velocities=ca.vertcat(xd, yd),
        kinetic_energy=0.5 * (xd**2 + yd**2), forces=ca.vertcat(P["Fx"], -1), contacts=[c],
        state={"q": [0, 0], "qdot": [0, 0]})


def _associativity(P):
    return (P["a"] * P["b"]) * P["c"] - P["a"] * (P["b"] * P["c"])


@pytest.mark.parametrize("mu_of", [_associativity, lambda P: -_associativity(P)],
                         ids=["float+", "float-"])
def test_an_exactly_zero_coefficient_is_frictionless_whatever_its_float(mu_of):
    """mu = (ab)c - a(bc) is exactly 0 (associativity) with a, b, c = 0.1, 0.2, 0.3, its
    float +-8.7e-19 (the two roundings differ): the contact is frictionless.  Pushed by
    Fx = 1: N = 1 (weight), F = 0, xdd = Fx = 1, the mode of a frictionless contact
    "sliding" (it was a "slip" with F = -8.7e-19, or refused as a negative mu)."""
    (s,) = ncopt.solve(_pushed_point(mu_of, {"a": 0.1, "b": 0.2, "c": 0.3}).problem())
    assert s.modes == {"c": "sliding"}
    assert s.reactions.tolist() == [1.0] and s.tangential_reactions.tolist() == [0.0]
    assert s.accelerations.tolist() == [1.0, 0.0]


def test_a_positive_coefficient_whose_float_rounds_to_zero_has_friction():
    """mu = e^2 - f with e = 1 + 2^-30, f = 1 + 2^-29: exactly 2^-60 > 0 (e^2 = 1 + 2^-29 +
    2^-60), its float 0 (e^2 rounds to f).  At rest with friction the contact sticks or
    slips: Fx = 1 > mu N = 2^-60, so it slips forwards, F = -mu N = -2^-60 and
    xdd = 1 - 2^-60, whose float is 1.0 (1 - 2^-53 is the float below 1)."""
    scene = _pushed_point(lambda P: P["e"] * P["e"] - P["f"], {"e": 1 + 2.0**-30,
                                                              "f": 1 + 2.0**-29})
    p = scene.problem()
    assert p.sticking == (0,)
    (s,) = ncopt.solve(p)
    assert s.modes == {"c": "slip"}
    assert s.reactions.tolist() == [1.0] and s.tangential_reactions.tolist() == [-(2.0**-60)]
    assert s.accelerations.tolist() == [1.0, 0.0]


@pytest.mark.parametrize("sign, message", [
    (1, r"mu is exactly 1\.00000e-400 > 0, below the float range"),
    (-1, r"mu must be non-negative; it is exactly -1\.00000e-400")])
def test_a_coefficient_beyond_the_float_range_is_refused_by_name(sign, message):
    """mu = +-a b with a = b = 1e-200: exactly +-1e-400 (each float its exact binary value:
    1e-200 is not 10^-200, so the product shows 1.00000e-400 to six digits), its float
    +-0: with friction no float represents, or negative -- refused, naming the contact."""
    scene = _pushed_point(lambda P: sign * P["a"] * P["b"], {"a": 1e-200, "b": 1e-200})
    with pytest.raises(ncopt.SceneError, match=rf"contact 'c': friction coefficient {message}"):
        scene.problem()


# -- items 1 and 2: overflow in the reduction, masses at the edges of the range -------------
def _disk():
    """Disk of radius r = 1, mass m, I = m r^2 / 2, at rest on the floor (n = (0, 1),
    t = (1, 0)), its lowest material point the contact; torque tau (counter-clockwise),
    gravity m g (g = 1), mu = 1/2; coordinates (x, y, phi)."""
    x, y, phi, xd, yd, phid = (ca.SX.sym(n) for n in ("x", "y", "phi", "xd", "yd", "phid"))
    P = ncopt.Parameters({"m": 1.0, "tau": 0.0, "mu": 0.5}, positive=("m",), loads=("tau",))
    m = P["m"]
    point = ca.vertcat(x + ca.sin(phi), y - ca.cos(phi))  # R(phi) (0, -1) from the centre
    c = ncopt.Contact.at("floor", point=point, normal=(0, 1), mu=P["mu"])
    return ncopt.Scene.from_mechanics(
        name="disk", parameters=P, coordinates=ca.vertcat(x, y, phi),
        velocities=ca.vertcat(xd, yd, phid),
        kinetic_energy=0.5 * m * (xd**2 + yd**2) + 0.25 * m * phid**2,
        forces=ca.vertcat(0, -m, P["tau"]), contacts=[c],
        state={"q": [0, 1, 0], "qdot": [0, 0, 0]})


def _disk_closed_form(m, tau, mu=Fr(1, 2)):
    """Newton-Euler with the force (F, N) at (0, -1) from the centre (moment F):
        m xdd = F,  m ydd = N - m,  (m / 2) phidd = tau + F,  aT = xdd + phidd.
    Rolling (aT = 0): F + 2 (tau + F) = 0, F = -2 tau / 3, N = m, allowed iff
    |2 tau| <= 3 mu m; else it slips, F = -mu m sign(tau).  The accelerations are
    (F / m, 0, 2 (tau + F) / m): unchanged when m and tau scale together."""
    m, tau = Fr(m), Fr(tau)
    if abs(2 * tau) <= 3 * mu * m:
        mode, F = "stick", -2 * tau / 3
    else:
        mode, F = "slip", -mu * m * (1 if tau > 0 else -1)
    return mode, m, F, (F / m, Fr(0), 2 * (tau + F) / m)


@pytest.fixture(scope="module")
def disk():
    return _disk()


@pytest.mark.parametrize("e", [0, -1000, 1000, -1022])
@pytest.mark.parametrize("t", [Fr(1, 2), Fr(3, 4), 1, -1])
def test_masses_and_forces_scaled_by_a_power_of_two_scale_the_reactions_exactly(disk, e, t):
    """Mass 2^e and torque t 2^e (the forces scale with the masses): the same mode and
    count, reactions times 2^e exactly, the same accelerations (the closed form of
    :func:`_disk_closed_form`; the limit |2 tau| = 3 mu m is t = 3/4, rolling there).
    2^-1000 and 2^1000: every float of C, G = J C^-1 J^T (~2^-e) and the reactions is
    a normal float, so every rounding scales exactly; 2^-1022 (C's m / 2 and F subnormal)
    is answered exactly too (the exact data are the mechanism's, and every float is the
    rounding of its exact value)."""
    scale = Fr(2) ** e
    mode, N, F, qdd = _disk_closed_form(scale, t * scale)
    sols = ncopt.solve(disk.problem(m=float(scale), tau=float(t * scale)))
    assert sols.count == 1, sols.summary()
    (s,) = sols
    assert s.modes == {"floor": mode}
    assert s.reactions.tolist() == [float(N)]
    assert s.tangential_reactions.tolist() == [float(F)]
    assert s.accelerations.tolist() == [float(v) for v in qdd]


def test_a_mass_below_the_float_range_is_refused_naming_the_masses(disk):
    """m = 2^-1060 (subnormal): C = diag(m, m, m / 2) and the normal row J = (0, 1, 0)
    (phi = 0) give G = J C^-1 J^T = 1/m = 2^1060 ~ 1.23537e319, beyond the largest float,
    while the reactions (N = m) are floats: no float contact problem holds this instant.
    m = 5e-324: m / 2 rounds to 0, a float C that is not positive definite (the exact one
    is).  Both refused naming the masses, the range and m, with the rescaling that keeps
    the answer (formerly "G has a NaN entry" and "C not positive definite")."""
    with pytest.raises(ncopt.SceneError, match=r"contact 'floor': the coefficient G of its "
                       r"normal row is exactly 1\.23537e\+319, beyond the float range .*from "
                       r"the masses .*at m = 8\.095e-320.*multiply the masses and the forces "
                       r"by one power of two"):
        disk.problem(m=2.0**-1060)
    with pytest.raises(ncopt.SceneError, match=r"mass matrix C is not positive definite in "
                       r"floats: it has the entry 5e-324 at \(x\), below the normal float "
                       r"range .* at m = 5e-324.*multiply the masses and the forces"):
        disk.problem(m=5e-324)


def test_a_mass_beyond_the_float_range_is_refused_naming_the_masses(disk):
    """m = 2^1023, the largest power of two: G = J C^-1 J^T = 1/m = 2^-1023 (J = (0, 1, 0)
    at phi = 0) is subnormal -- a Delassus matrix whose floats have lost their precision
    (the float methods saw a singular matrix and raised LinAlgError while rolling).
    Refused naming G, the range and m."""
    with pytest.raises(ncopt.SceneError, match=r"contact 'floor': the coefficient G of its "
                       r"normal row is 1\.1125[0-9]*e-308, below the normal float range .*"
                       r"at m = 8\.98846567431158e\+307.*multiply the masses and the forces"):
        disk.problem(m=2.0**1023, tau=2.0**1022)


def test_a_torque_whose_free_acceleration_overflows_is_refused_naming_it(disk):
    """m = 1, tau = 1e308: the free tangential acceleration c_T = xdd0 + phidd0 with
    xdd0 = 0, phidd0 = tau / (m / 2) = 2e308 -- beyond the largest float (~1.8e308): the
    instant has no float contact problem (formerly "an infinite c_T entry").  Refused,
    naming the contact, c_T, its exact value 2.00000e+308 and the load tau."""
    with pytest.raises(ncopt.SceneError, match=r"contact 'floor': the free acceleration c_T "
                       r"of its tangent row is exactly 2\.00000e\+308, beyond the float "
                       r"range .* from the load tau = 1e\+308.*divide the loads"):
        disk.problem(tau=1e308)


def test_an_overflowing_intermediate_is_computed_exactly():
    """A point of mass 1/2 on the floor (C = diag(1/2, 1/2), J = (0, 1), T = (1, 0)),
    sliding (slip 1, mu = 1/2), its applied force equal to its velocity terms,
    Q = h = (0, F): c = J C^-1 (Q - h) = 0 exactly, G = 2, H = 0, so N = 0, gdd = 0 and
    qdd = C^-1 (Q - h + J^T N) = 0 -- the answer of F = 1 for F = 1e308 too, where the
    floats 2 Q_y and 2 h_y overflowed (formerly "c has a NaN entry")."""
    import numpy as np

    def problem(F):
        return ncopt.ContactProblem.from_mechanics_values(
            scene="balanced", parameters={}, contact_names=("floor",), kinds=("unilateral",),
            coordinate_names=("x", "y"), C=np.diag([0.5, 0.5]), h=[0.0, F], Q=[0.0, F],
            J=[[0.0, 1.0]], Jdot_qdot=[0.0], T=[[1.0, 0.0]], slip=[1.0], gap=[0.0],
            gap_rate=[0.0], mu=[0.5], q=[0.0, 0.0], qdot=[1.0, 0.0])

    big, one = problem(1e308), problem(1.0)
    assert big.G.tolist() == [[2.0]] and big.c.tolist() == [0.0]
    (a,), (b,) = ncopt.solve(one), ncopt.solve(big)
    assert b.modes == a.modes
    assert b.reactions.tolist() == a.reactions.tolist() == [0.0]
    assert b.accelerations.tolist() == a.accelerations.tolist() == [0.0, 0.0]


# -- a slip whose terms underflow is not an exact zero ------------------------------------------
@pytest.mark.parametrize("dim", [2, 3])
def test_a_slip_whose_terms_underflow_is_refused_not_called_zero(dim):
    """The floor point p = (l x, y) (planar) or (l x, l y, z) (in space) of unit masses,
    qdot = (v, 0[, 0]), weight 1, mu = 1/2: the slip is l v, its one term.  With
    l = v = 1e-200 it is exactly 1e-400 -- a slip of the size of its terms, which the
    scale-free rule says slides -- but its float product is 0, which the rule takes for
    an exact 0 (at rest: "stick").  Refused, naming the contact and the underflow.  With
    l = 1 the same v slides: F = -mu N = -1/2, xdd = -1/2 (the point's tangential
    acceleration l xdd has the slip's sign opposed); with v = 0 it sticks, F = 0."""
    names = ("x", "y", "z")[:dim]
    q = [ca.SX.sym(n) for n in names]
    qd = [ca.SX.sym(n + "d") for n in names]
    P = ncopt.Parameters({"l": 1e-200, "v": 1e-200, "mu": 0.5})
    point = [P["l"] * qi for qi in q[:-1]] + [q[-1]]
    normal = (0,) * (dim - 1) + (1,)
    c = ncopt.Contact.at("c", point=ca.vertcat(*point), normal=normal, mu=P["mu"])
    scene = ncopt.Scene.from_mechanics(
        name="lever", parameters=P, coordinates=ca.vertcat(*q), velocities=ca.vertcat(*qd),
        kinetic_energy=0.5 * sum(v**2 for v in qd), forces=ca.vertcat(*([0] * (dim - 1)), -1),
        contacts=[c], state={"q": [0] * dim, "qdot": [P["v"]] + [0] * (dim - 1)})
    with pytest.raises(ncopt.SceneError, match=r"contact 'c': its slip is 0 in floats, but "
                       r"the products of its terms .* underflow"):
        scene.problem()
    (s,) = ncopt.solve(scene.problem(l=1.0))
    assert s.reactions.tolist() == [1.0] and s.tangential_reactions.tolist() == [-0.5]
    assert s.accelerations.tolist() == [-0.5] + [0.0] * (dim - 1)
    (s,) = ncopt.solve(scene.problem(v=0.0))
    assert s.modes == {"c": "stick"} and s.reactions.tolist() == [1.0]
    assert s.accelerations.tolist() == [0.0] * dim


def _resting_ball(vertical):
    """A particle of mass m (default 1) at rest on the floor in space, mu = 1/2 (a
    circular-cone contact), weight m, whose vertical motion carries the mass
    ``vertical m``: T = m (xd^2 + yd^2) / 2 + vertical m zd^2 / 2."""
    x, y, z, xd, yd, zd = (ca.SX.sym(n) for n in ("x", "y", "z", "xd", "yd", "zd"))
    P = ncopt.Parameters({"m": 1.0, "mu": 0.5}, positive=("m",))
    c = ncopt.Contact.at("floor", point=ca.vertcat(x, y, z), normal=(0, 0, 1), mu=P["mu"])
    return ncopt.Scene.from_mechanics(
        name="ball", parameters=P, coordinates=ca.vertcat(x, y, z),
        velocities=ca.vertcat(xd, yd, zd),
        kinetic_energy=0.5 * P["m"] * (xd**2 + yd**2) + 0.5 * float(vertical) * P["m"] * zd**2,
        forces=ca.vertcat(0, 0, -P["m"]), contacts=[c],
        state={"q": [0, 0, 0], "qdot": [0, 0, 0]})


def test_a_ball_at_rest_whose_mass_underflows_is_refused_naming_the_masses():
    """A particle at rest on the floor in space (mu > 0: a circular-cone contact) whose
    vertical carriage weighs half: T = m (xd^2 + yd^2) / 2 + m zd^2 / 4, so
    C = diag(m, m, m / 2).  With m = 5e-324, m / 2 rounds to 0 (half the smallest
    subnormal, a tie, to even): a float C that is not positive definite, an exact one
    that is.  Refused naming C's underflow and m, as the planar path does."""
    scene = _resting_ball(vertical=Fr(1, 2))
    assert ncopt.as_problem(scene.problem()).cone is not None
    with pytest.raises(ncopt.SceneError, match=r"mass matrix C is not positive definite in "
                       r"floats: it has the entry 5e-324 at \(x\), below the normal float "
                       r"range .* at m = 5e-324"):
        scene.problem(m=5e-324)


def test_a_load_direction_beyond_the_float_range_is_refused_naming_the_load():
    """A point of mass m = 1e-10 at rest on the floor (mu = 1/2: a sticking contact),
    pushed along it by 1e300 f (f a load parameter, 0 here): the free tangential
    acceleration per unit f is 1e300 / m = 1e310, beyond the float range, while every
    coefficient (G = W_TT = 1/m = 1e10) and c (f = 0) is a float.  Refused naming the
    load f (formerly "tangential load direction 'f' has an infinite entry")."""
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    P = ncopt.Parameters({"m": 1e-10, "f": 0.0, "mu": 0.5}, loads=("f",))
    c = ncopt.Contact.at("floor", point=ca.vertcat(x, y), normal=(0, 1), mu=P["mu"])
    scene = ncopt.Scene.from_mechanics(
        name="lever", parameters=P, coordinates=ca.vertcat(x, y), velocities=ca.vertcat(xd, yd),
        kinetic_energy=0.5 * P["m"] * (xd**2 + yd**2), forces=ca.vertcat(1e300 * P["f"], -P["m"]),
        contacts=[c], state={"q": [0, 0], "qdot": [0, 0]})
    assert scene.problem(m=1.0).sticking == (0,)
    with pytest.raises(ncopt.SceneError, match=r"the load direction of 'f' .* is beyond the "
                       r"float range, from the masses"):
        scene.problem()


def test_a_ball_at_rest_whose_coefficient_overflows_is_refused_naming_the_masses():
    """A particle of mass m at rest on the floor in space, mu = 1/2 (a circular-cone
    contact): C = diag(m, m, m), the normal row J = (0, 0, 1) and the tangent plane rows
    (1, 0, 0), (0, 1, 0) give W = Jf C^-1 Jf^T = I / m.  At m = 2^-1060 (subnormal, C
    positive definite: its Cholesky factor is 2^-530) G = 1/m = 2^1060 ~ 1.23537e319,
    beyond the largest float, while the reaction N = m is a float.  Refused when the
    scene makes the problem, naming the contact, G, its exact size, the masses and the
    rescaling -- the planar path's message (formerly the cone solver's "W entry (0, 0)
    is beyond the float range", at solve, naming no input).  m = 2^-1000 (G = 2^1000, a
    float) is answered: N = m, sticking, by statics."""
    scene = _resting_ball(vertical=1)
    with pytest.raises(ncopt.SceneError, match=r"contact 'floor': the coefficient G of its "
                       r"normal row is exactly 1\.23537e\+319, beyond the float range .*from "
                       r"the masses .*at m = 8\.095e-320.*multiply the masses and the forces "
                       r"by one power of two"):
        scene.problem(m=2.0**-1060)
    (s,) = ncopt.solve(scene.problem(m=2.0**-1000))
    assert s.modes == {"floor": "stick"} and s.reactions.tolist() == [2.0**-1000]


# -- gap rates and gaps whose terms underflow are not exact zeros -------------------------------
@pytest.mark.parametrize("dim", [2, 3])
def test_a_gap_rate_whose_terms_underflow_is_refused_not_called_zero(dim):
    """A unit point mass whose floor point is p = (x, l y) (planar) or (x, y, l z) (in
    space) -- a body l long in the normal direction -- at q = 0, moving along the normal
    at qdot = (0[, 0], v), weight 1, mu = 1/2.  The normal row is J = (0[, 0], l), so the
    gap is l y = 0 (exactly, q = 0) and the gap rate is l v, its one term.  With
    l = v = 1e-200 it is exactly 1e-400 > 0: a gap rate of the size of its term, which
    the scale-free zero rule weighs as nonzero (the point separates: not a sustained
    contact).  But 1e-400 is below half the smallest positive float (4.94e-324 / 2), so
    its float product is 0 -- the same float as the exact 0 of v = 0, which the rule
    calls zero: the floats cannot tell separating from sustained.  Refused naming the
    contact, the gap rate and the underflow (it was taken as sustained: planar sticking,
    or a circular-cone contact at rest).  With l = 1 the same v is a gap rate of 1e-200
    against its term 1e-200: separating, refused as such; with v = 0 (l = 1) the point
    rests, G = J C^-1 J^T = 1, c = -1 (the weight): N = 1, sticking with F = 0."""
    names = ("x", "y", "z")[:dim]
    q = [ca.SX.sym(n) for n in names]
    qd = [ca.SX.sym(n + "d") for n in names]
    P = ncopt.Parameters({"l": 1e-200, "v": 1e-200, "mu": 0.5})
    point = q[:-1] + [P["l"] * q[-1]]
    normal = (0,) * (dim - 1) + (1,)
    c = ncopt.Contact.at("c", point=ca.vertcat(*point), normal=normal, mu=P["mu"])
    scene = ncopt.Scene.from_mechanics(
        name="riser", parameters=P, coordinates=ca.vertcat(*q), velocities=ca.vertcat(*qd),
        kinetic_energy=0.5 * sum(u**2 for u in qd), forces=ca.vertcat(*([0] * (dim - 1)), -1),
        contacts=[c], state={"q": [0] * dim, "qdot": [0] * (dim - 1) + [P["v"]]})
    with pytest.raises(ncopt.SceneError, match=r"contact 'c': its gap rate is 0 in floats, "
                       r"but the products of its terms \(the normal row J times qdot\) "
                       r"underflow.*cannot tell whether it separates"):
        scene.problem()
    with pytest.raises(ncopt.SceneError, match=r"contact 'c' is opening or closing"):
        scene.problem(l=1.0)
    (s,) = ncopt.solve(scene.problem(l=1.0, v=0.0))
    assert s.modes == {"c": "stick"} and s.reactions.tolist() == [1.0]
    assert s.accelerations.tolist() == [0.0] * dim


def test_a_gap_whose_terms_underflow_is_refused_not_called_zero():
    """A contact given by its gap g = l y (no point: the gap is the data) of a unit point
    mass at q = (0, y0), at rest, frictionless, weight 1: J = (0, l) and the gap's one
    term is J_y y0 = l y0.  With l = y0 = 1e-200 the gap is exactly 1e-400 > 0 -- open,
    by the scale-free rule (a gap of the size of its term) -- but its float is 0, the
    float of a closed contact (y0 = 0): refused naming the gap and the underflow.  With
    l = 1, y0 = 1e-200 the gap 1e-200 against its term 1e-200 is open, refused as such;
    with y0 = 0 it is closed: G = l^2 = 1, c = -1, N = 1."""
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    P = ncopt.Parameters({"l": 1e-200, "y0": 1e-200})
    c = ncopt.Contact("c", gap=P["l"] * y)
    scene = ncopt.Scene.from_mechanics(
        name="gap", parameters=P, coordinates=ca.vertcat(x, y), velocities=ca.vertcat(xd, yd),
        kinetic_energy=0.5 * (xd**2 + yd**2), forces=ca.vertcat(0, -1), contacts=[c],
        state={"q": [0, P["y0"]], "qdot": [0, 0]})
    with pytest.raises(ncopt.SceneError, match=r"contact 'c': its gap is 0 in floats, but "
                       r"the products of its terms \(the normal row J times q\) underflow"):
        scene.problem()
    with pytest.raises(ncopt.SceneError, match=r"contact 'c' is not closed"):
        scene.problem(l=1.0)
    (s,) = ncopt.solve(scene.problem(l=1.0, y0=0.0))
    assert s.reactions.tolist() == [1.0] and s.accelerations.tolist() == [0.0, 0.0]


def test_a_urdf_frame_whose_gap_rate_underflows_is_refused():
    """The URDF Painleve rod (tests/test_robots.py) at theta = 1, its tip on the floor
    (tip height y - sin(theta) / 2 = 0 at y = sin(1) / 2), turning at thetadot = w: the
    normal row is n^T J = (0, 1, -cos(1) / 2) ~ (0, 1, -0.270151), so the tip's normal
    velocity is -w cos(1) / 2.  At w = 1e-300 that is -2.70151e-301: moving into the
    floor, refused as such.  At w = 5e-324 (the smallest positive float) it is exactly
    -1.3348e-324, below half the smallest float in size, so its float is -0: the float of
    a tip at rest (w = 0, a circular-cone contact).  Refused naming the frame, the gap
    rate and the underflow when the scene makes the problem (it was taken as in sustained
    contact)."""
    pytest.importorskip("pinocchio")
    from pathlib import Path

    urdf = Path(__file__).parent / "data" / "urdf" / "painleve_rod.urdf"

    def problem(w):
        scene = ncopt.Scene.from_urdf(urdf, contacts=[ncopt.FrameContact("tip", mu=0.5)],
                                      q=[0.0, 0.5 * math.sin(1.0), 1.0], v=[0.0, 0.0, w],
                                      floating_base=False)
        return scene.problem()

    with pytest.raises(ncopt.SceneError, match=r"contact 'tip': its gap rate is 0 in floats, "
                       r"but the products of its terms .* underflow .*row \[0\.0, 1\.0, "
                       r"-0\.27015"):
        problem(5e-324)
    with pytest.raises(ncopt.SceneError, match=r"moving into its surface .* -2\.70151e-301"):
        problem(1e-300)
    assert ncopt.as_problem(problem(0.0)).cone is not None
