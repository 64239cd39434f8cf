"""Hostile audit of planar sticking (issue 13), point contacts and 3D sliding (issue 11).

Every expected value is derived here by Newton-Euler (by hand, confirmed with sympy in a
scratch script) and, where the data are rational, compared *exactly*: ncopt computes the
physics exactly from the float data and rounds once, so each float it reports must equal
``float(Fraction)`` of the closed form.  The geometries are new to the suite: a ladder
against a wall (two sticking contacts on non-parallel surfaces), a disk at rest driven
by a torque (roll or slip onset, both directions), a rod on two supports pushed along its
axis, all written with ``Contact.at``, at their exact thresholds and one float either
side; and a particle sliding on a tilted plane in space in many directions.

Conventions: a planar ``Contact.at`` with normal n has the tangent t = (n_y, -n_x); F is
the tangential reaction along t, N the normal one; at rest |F| <= mu N, and F = -mu N
sign(aT) when the contact point starts to slip with tangential acceleration aT.
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import numpy as np
import pytest

import ncopt

METHODS = ("auto", "enumerate", "milp", "lemke")
COMPLETE = ("auto", "enumerate", "milp")
HALF = Fr(1, 2)


def _body(name, parameters, contacts, forces, q0, k2=None):
    """A planar rigid body (centre x, y, angle phi; phi = 0 at the instant) at rest."""
    import casadi as ca

    x, y, phi = (ca.SX.sym(n) for n in ("x", "y", "phi"))
    xd, yd, phid = (ca.SX.sym(n) for n in ("xd", "yd", "phid"))
    P = parameters
    m = P["m"]
    inertia = m * (P["k2"] if k2 is None else k2)
    T = 0.5 * m * (xd**2 + yd**2) + 0.5 * inertia * phid**2
    R = ca.vertcat(ca.horzcat(ca.cos(phi), -ca.sin(phi)), ca.horzcat(ca.sin(phi), ca.cos(phi)))
    centre = ca.vertcat(x, y)

    def at(offset):  # the world position of the body point at ``offset`` from the centre
        return centre + ca.mtimes(R, ca.vertcat(*offset))

    return ncopt.Scene.from_mechanics(
        name=name, parameters=P, coordinates=ca.vertcat(x, y, phi),
        velocities=ca.vertcat(xd, yd, phid), kinetic_energy=T,
        forces=forces(P), contacts=contacts(P, at), state={"q": q0(P), "qdot": [0, 0, 0]})


# -- a ladder against a wall, both ends at rest ---------------------------------------------
def _ladder():
    """Ends A = centre - R(phi)(p, q) on the floor (n = (0, 1), t = (1, 0)) and
    B = centre + R(phi)(p, q) on a wall to the right (n = (-1, 0), t = (0, 1)): a ladder
    at the angle atan(q / p) with the floor.  Mass m, k^2 = k2, gravity g."""
    import casadi as ca

    P = ncopt.Parameters({"p": 1.0, "q": 1.0, "mu1": 0.5, "mu2": 0.5, "m": 1.0, "k2": 0.5,
                          "g": 1.0}, positive=("m", "k2"), nonnegative=("mu1", "mu2"),
                         loads=("g",))

    def contacts(P, at):
        return [ncopt.Contact.at("floor", point=at((-P["p"], -P["q"])), normal=(0, 1),
                                 mu=P["mu1"]),
                ncopt.Contact.at("wall", point=at((P["p"], P["q"])), normal=(-1, 0),
                                 mu=P["mu2"])]

    return _body("ladder", P, contacts, lambda P: ca.vertcat(0, -P["m"] * P["g"], 0),
                 lambda P: [0, P["q"], 0])


@pytest.fixture(scope="module")
def ladder():
    return _ladder()


def _ladder_slips(p, q, mu1, mu2, m=1, k2=HALF, g=1):
    """Both ends slip (A away from the wall, B down): F_A = mu1 N_A, F_B = mu2 N_B.

    Newton-Euler (forces at A: (F_A, N_A) at -(p, q); at B: (-N_B, F_B) at (p, q)):
        m xdd = F_A - N_B,   m ydd = N_A + F_B - m g,
        m k2 phidd = (-p N_A + q F_A) + (p F_B + q N_B),
        gdd_A = ydd - p phidd = 0,   gdd_B = -xdd + q phidd = 0.
    Solved (sympy): with D = k2 (1 + mu1 mu2) + (p^2 + q^2)(1 - mu1 mu2) + 2 p q (mu2 - mu1)
    and s = p (1 - mu1 mu2) - 2 mu1 q,
        phidd = -g s / D,  xdd = q phidd,  ydd = p phidd,
        N_A = m g (k2 + mu2 p q + q^2) / D,  N_B = m g (mu1 (k2 - q^2) + p q) / D,
        aT_A = xdd + q phidd = 2 q phidd,  aT_B = ydd + p phidd = 2 p phidd,
    consistent (aT < 0) iff s > 0: the ladder slips iff q / p < (1 - mu1 mu2) / (2 mu1),
    the textbook limit tan(theta) = (1 - mu1 mu2) / (2 mu1).  Otherwise it stays, with the
    four reactions bound by three equations: a continuum (static indeterminacy), except
    exactly at the limit, where both ends are at their cone's edge (one point)."""
    p, q, mu1, mu2, m, k2, g = (Fr(v) for v in (p, q, mu1, mu2, m, k2, g))
    D = k2 * (1 + mu1 * mu2) + (p * p + q * q) * (1 - mu1 * mu2) + 2 * p * q * (mu2 - mu1)
    s = p * (1 - mu1 * mu2) - 2 * mu1 * q
    phidd = -g * s / D
    NA = m * g * (k2 + mu2 * p * q + q * q) / D
    NB = m * g * (mu1 * (k2 - q * q) + p * q) / D
    return s, (NA, NB), (mu1 * NA, mu2 * NB), (q * phidd, p * phidd, phidd)


def _floats(values):
    return [float(v) for v in values]


@pytest.mark.parametrize("method", METHODS)
def test_ladder_exactly_at_its_slip_limit_is_one_static_solution(ladder, method):
    """p = 1, mu1 = mu2 = 1/2: the limit is q = (1 - 1/4) / 1 = 3/4, exact.  There the
    static set is one point: F_A = mu1 N_A, F_B = mu2 N_B with N_A + F_B = m g,
    F_A = N_B, so N_A = m g / (1 + mu1 mu2) = 4/5, F_A = N_B = 2/5, F_B = 1/5, and
    the moment about A, 2 q N_B + 2 p F_B = m g p, holds (3/5 + 2/5 = 1).  Not a continuum,
    and the slipping mode gives the same physics (zero acceleration): one solution."""
    sols = ncopt.solve(ladder.problem(p=1, q=Fr(3, 4), mu1=HALF, mu2=HALF), method=method)
    assert sols.count == 1, sols.summary()
    assert sols.complete == (method in COMPLETE)
    (s,) = sols
    assert s.modes == {"floor": "stick", "wall": "stick"}
    assert s.reactions.tolist() == [0.8, 0.4]
    assert s.tangential_reactions.tolist() == [0.4, 0.2]
    assert s.accelerations.tolist() == [0.0, 0.0, 0.0]


@pytest.mark.parametrize("method", METHODS)
def test_ladder_one_float_below_its_limit_slips(ladder, method):
    """q = 3/4 - 2^-53 (the float below): s = 3/4 - q = 2^-53 > 0, both ends slip with
    the closed form of :func:`_ladder_slips`, every float the rounding of the exact value."""
    q = math.nextafter(0.75, 0)
    sols = ncopt.solve(ladder.problem(p=1, q=q, mu1=HALF, mu2=HALF), method=method)
    assert sols.count == 1, sols.summary()
    (s,) = sols
    sig, N, F, qdd = _ladder_slips(1, q, HALF, HALF)
    assert sig == Fr(1, 2**53)
    assert s.modes == {"floor": "slip", "wall": "slip"}
    assert s.reactions.tolist() == _floats(N)
    assert s.tangential_reactions.tolist() == _floats(F)
    assert s.accelerations.tolist() == _floats(qdd)
    assert all(a < 0 for a in s.accelerations)


@pytest.mark.parametrize("method", METHODS)
def test_ladder_one_float_above_its_limit_stays_indeterminate(ladder, method):
    """q = 3/4 + 2^-52: s < 0, the ladder stays; the three equations of statics leave one
    reaction free (F_A = N_B, N_A + F_B = m g, 2 q N_B + 2 p F_B = m g p), and just above
    the limit a small interval of it satisfies both cones: a continuum, accelerations 0."""
    sols = ncopt.solve(ladder.problem(p=1, q=math.nextafter(0.75, 1), mu1=HALF, mu2=HALF),
                       method=method)
    assert sols.status is ncopt.Status.CONTINUUM and sols.count == math.inf
    assert sols.complete == (method in COMPLETE)
    assert sols.unique["accelerations"] is True
    assert sols.unique["tangential_reactions"] is False
    for s in sols:
        assert s.accelerations.tolist() == [0.0, 0.0, 0.0]
        assert s.modes == {"floor": "stick", "wall": "stick"}
        N, F = s.reactions, s.tangential_reactions
        assert math.isclose(F[0], N[1], rel_tol=1e-15)  # F_A = N_B
        assert math.isclose(N[0] + F[1], 1.0, rel_tol=1e-15)  # N_A + F_B = m g
        assert abs(F[0]) <= 0.5 * N[0] * (1 + 1e-15) and abs(F[1]) <= 0.5 * N[1] * (1 + 1e-15)


@pytest.mark.parametrize("p, q, mu1, mu2", [
    (1, HALF, HALF, HALF), (2, Fr(3, 4), Fr(1, 4), Fr(3, 4)), (1, Fr(1, 8), Fr(1, 10), 0),
    (Fr(3, 2), 1, Fr(1, 4), Fr(3, 8))])
def test_ladder_slips_as_newton_euler_says(ladder, p, q, mu1, mu2):
    """Inside the slip region (s > 0), several geometries and frictions (mu2 = 0: a smooth
    wall, the wall contact frictionless and so not a sticking contact)."""
    sig, N, F, qdd = _ladder_slips(p, q, mu1, mu2)
    assert sig > 0
    (s,) = ncopt.solve(ladder.problem(p=p, q=q, mu1=mu1, mu2=mu2))
    assert s.reactions.tolist() == _floats(N)
    assert s.tangential_reactions.tolist() == _floats(F)
    assert s.accelerations.tolist() == _floats(qdd)
    assert s.modes["floor"] == "slip"
    assert s.modes["wall"] == ("slip" if mu2 else "sliding")  # documented: frictionless


@pytest.mark.parametrize("e", [-500, -3, 5, 500])
def test_ladder_scales_exactly_with_powers_of_two(ladder, e):
    """Lengths p, q times 2^e and k2 times 2^(2e): reactions unchanged, the centre's
    accelerations unchanged, phidd times 2^-e.  Mass times 2^e: reactions times 2^e.
    Gravity times 2^e: reactions and accelerations times 2^e.  Each exactly (floats)."""
    q = math.nextafter(0.75, 0)
    base = ncopt.solve(ladder.problem(p=1, q=q))[0]
    L = 2.0**e
    s = ncopt.solve(ladder.problem(p=L, q=q * L, k2=0.5 * L * L))[0]
    assert s.reactions.tolist() == base.reactions.tolist()
    assert s.accelerations.tolist() == [base.accelerations[0], base.accelerations[1],
                                        base.accelerations[2] / L]
    s = ncopt.solve(ladder.problem(p=1, q=q, m=L))[0]
    assert s.reactions.tolist() == (base.reactions * L).tolist()
    assert s.accelerations.tolist() == base.accelerations.tolist()
    s = ncopt.solve(ladder.problem(p=1, q=q, g=L))[0]
    assert s.tangential_reactions.tolist() == (base.tangential_reactions * L).tolist()
    assert s.accelerations.tolist() == (base.accelerations * L).tolist()
    assert s.modes == base.modes == {"floor": "slip", "wall": "slip"}


# -- a disk at rest driven by a torque: roll or slip onset ----------------------------------
def _disk():
    """Disk of radius r, mass m, I = m r^2 / 2 at rest on the floor; torque tau (counter-
    clockwise), push Px at the centre, gravity g; its lowest material point as a vertex."""
    import casadi as ca

    P = ncopt.Parameters({"r": 1.0, "m": 1.0, "mu": 0.5, "g": 1.0, "tau": 0.0, "Px": 0.0},
                         positive=("r", "m"), nonnegative=("mu",), loads=("g", "tau", "Px"))

    def contacts(P, at):
        return [ncopt.Contact.at("floor", point=at((0, -P["r"])), normal=(0, 1), mu=P["mu"])]

    return _body("disk", P, contacts,
                 lambda P: ca.vertcat(P["Px"], -P["m"] * P["g"], P["tau"]),
                 lambda P: [0, P["r"], 0], k2=0.5 * P["r"] ** 2)


@pytest.fixture(scope="module")
def disk():
    return _disk()


def _disk_closed_form(tau, Px=0, r=1, m=1, mu=HALF, g=1):
    """Newton-Euler, the force (F, N) at (0, -r) from the centre (moment r F):
        m xdd = Px + F,  m ydd = N - m g,  (m r^2 / 2) phidd = tau + r F,
    the contact point's tangential acceleration aT = xdd + r phidd (at rest).
    Rolling (aT = 0): (Px + F) + 2 (tau + r F) / r = 0, F = -(Px + 2 tau / r) / 3, N = m g,
    allowed iff |Px + 2 tau / r| <= 3 mu m g.  Otherwise it starts to slip with
    F = -mu m g sign(Px + 2 tau / r), aT = (Px + 2 tau / r + 3 F) / m: the sign of the drive."""
    tau, Px, r, m, mu, g = (Fr(v) for v in (tau, Px, r, m, mu, g))
    drive = Px + 2 * tau / r
    if abs(drive) <= 3 * mu * m * g:
        F, mode = -drive / 3, "stick"
    else:
        F, mode = -mu * m * g * (1 if drive > 0 else -1), "slip"
    return mode, m * g, F, ((Px + F) / m, Fr(0), 2 * (tau + r * F) / (m * r * r))


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("tau", [Fr(3, 4), -Fr(3, 4), math.nextafter(0.75, 0),
                                 math.nextafter(0.75, 1), -math.nextafter(0.75, 1),
                                 -math.nextafter(0.75, 0), Fr(1, 10), 5.0, -5.0])
@pytest.mark.parametrize("Px", [0, Fr(1, 3)])
def test_disk_rolls_or_starts_to_slip_under_a_torque(disk, method, tau, Px):
    """r = m = g = 1, mu = 1/2, Px = 0: the limit is |tau| = 3/2 r mu m g = 3/4 exactly,
    rolling at it and below, slipping one float above, in the torque's direction."""
    mode, N, F, qdd = _disk_closed_form(tau, Px)
    sols = ncopt.solve(disk.problem(tau=tau, Px=Px), method=method)
    assert sols.count == 1, sols.summary()
    (s,) = sols
    assert s.modes == {"floor": mode}
    assert s.reactions.tolist() == [float(N)]
    assert s.tangential_reactions.tolist() == [float(F)]
    assert s.accelerations.tolist() == _floats(qdd)
    if Px == 0 and abs(tau) in (Fr(3, 4), math.nextafter(0.75, 0)):
        assert mode == "stick"
    elif Px == 0 and abs(tau) == math.nextafter(0.75, 1):
        assert mode == "slip"


# -- a rod on two supports pushed along its axis -------------------------------------------
def _rod2():
    """A horizontal rod (centre x, y; phi = 0) on two floor supports at -a and +b along it
    (n = (0, 1)), pushed by Fx along its axis at the centre; gravity g."""
    import casadi as ca

    P = ncopt.Parameters({"a": 1.0, "b": 1.0, "mu1": 0.5, "mu2": 0.5, "m": 1.0, "k2": 0.5,
                          "g": 1.0, "Fx": 0.0}, positive=("m", "k2"),
                         nonnegative=("mu1", "mu2"), loads=("g", "Fx"))

    def contacts(P, at):
        return [ncopt.Contact.at("left", point=at((-P["a"], 0)), normal=(0, 1), mu=P["mu1"]),
                ncopt.Contact.at("right", point=at((P["b"], 0)), normal=(0, 1), mu=P["mu2"])]

    return _body("rod2", P, contacts, lambda P: ca.vertcat(P["Fx"], -P["m"] * P["g"], 0),
                 lambda P: [0, 0, 0])


@pytest.mark.parametrize("Fx, kind", [(HALF, "point"), (math.nextafter(0.5, 0), "continuum"),
                                      (math.nextafter(0.5, 1), "slip"), (-2, "slip"),
                                      (Fr(1, 5), "continuum")])
def test_rod_on_two_supports_pushed_along_its_axis(Fx, kind):
    """Supports at -a, +b: N_L = m g b / (a + b), N_R = m g a / (a + b) (moments; the push
    along the axis has no moment).  It stays iff |Fx| <= mu1 N_L + mu2 N_R (the split of
    friction between the supports free: a continuum, a single point exactly at the limit,
    both at their cone's edge), else both slip: F_i = -mu_i N_i sign(Fx),
    xdd = (Fx + F_L + F_R) / m.  Here a = b = 1, mu1 = mu2 = 1/2, m g = 1: N = (1/2, 1/2),
    the limit |Fx| = 1/2 (F = (-1/4, -1/4) there), exact."""
    rod = _rod2()
    for method in METHODS:
        sols = ncopt.solve(rod.problem(Fx=Fx), method=method)
        if kind == "continuum":
            assert sols.status is ncopt.Status.CONTINUUM, (method, sols.summary())
            assert sols.unique["accelerations"] and not sols.unique["tangential_reactions"]
            continue
        assert sols.count == 1, (method, sols.summary())
        (s,) = sols
        assert s.reactions.tolist() == [0.5, 0.5]
        if kind == "point":
            assert s.modes == {"left": "stick", "right": "stick"}
            assert s.tangential_reactions.tolist() == [-0.25, -0.25]
            assert s.accelerations.tolist() == [0.0, 0.0, 0.0]
        else:
            sign = 1 if Fx > 0 else -1
            assert s.modes == {"left": "slip", "right": "slip"}
            assert s.tangential_reactions.tolist() == [-0.25 * sign, -0.25 * sign]
            assert s.accelerations.tolist() == [float(Fr(Fx) - sign * HALF), 0.0, 0.0]


def test_rod_on_unequal_supports_stays_up_to_its_exact_limit():
    """a = 1, b = 3, mu1 = 1/4, mu2 = 3/4, m g = 1: N_L = 3/4, N_R = 1/4, the limit
    mu1 N_L + mu2 N_R = 3/16 + 3/16 = 3/8 (exact); at it one static point
    (F = (-3/16, -3/16)), one float above both slip with xdd = Fx - 3/8."""
    rod = _rod2()
    kw = dict(a=1, b=3, mu1=Fr(1, 4), mu2=Fr(3, 4))
    (s,) = ncopt.solve(rod.problem(Fx=Fr(3, 8), **kw))
    assert s.reactions.tolist() == [0.75, 0.25]
    assert s.tangential_reactions.tolist() == [-0.1875, -0.1875]
    assert s.accelerations.tolist() == [0.0, 0.0, 0.0]
    Fx = math.nextafter(0.375, 1)
    (s,) = ncopt.solve(rod.problem(Fx=Fx, **kw))
    assert s.modes == {"left": "slip", "right": "slip"}
    assert s.accelerations.tolist() == [float(Fr(Fx) - Fr(3, 8)), 0.0, 0.0]
    assert ncopt.solve(rod.problem(Fx=math.nextafter(0.375, 0), **kw)).count == math.inf


# -- a particle sliding on a tilted plane in space -----------------------------------------
def _particle_3d():
    """A point mass on the plane through the origin with normal n = (0, -sin a, cos a),
    sliding with speed u along cos(b) t1 + sin(b) t2, t1 = (1, 0, 0), t2 = (0, cos a, sin a);
    gravity (0, 0, -g)."""
    import casadi as ca

    P = ncopt.Parameters({"alpha": 0.3, "mu": 0.5, "m": 1.0, "g": 9.81, "u": 1.0, "beta": 0.0},
                         positive=("m",), nonnegative=("mu",), loads=("g",))
    x, y, z = (ca.SX.sym(n) for n in "xyz")
    xd, yd, zd = (ca.SX.sym(n + "d") for n in "xyz")
    al, be, u = P["alpha"], P["beta"], P["u"]
    n = ca.vertcat(0, -ca.sin(al), ca.cos(al))
    v = u * (ca.cos(be) * ca.vertcat(1, 0, 0) + ca.sin(be) * ca.vertcat(0, ca.cos(al),
                                                                        ca.sin(al)))
    c = ncopt.Contact.at("plane", point=ca.vertcat(x, y, z), normal=n, origin=(0, 0, 0),
                         mu=P["mu"])
    return ncopt.Scene.from_mechanics(
        name="particle_3d", parameters=P, coordinates=ca.vertcat(x, y, z),
        velocities=ca.vertcat(xd, yd, zd), kinetic_energy=0.5 * P["m"] * (xd**2 + yd**2 + zd**2),
        forces=ca.vertcat(0, 0, -P["m"] * P["g"]), contacts=[c],
        state={"q": [0, 0, 0], "qdot": [v[0], v[1], v[2]]})


@pytest.mark.parametrize("alpha", [0.0, 0.3, -0.7, 1.2, math.pi / 2 - 1e-12, 1e-12])
def test_particle_sliding_on_a_tilted_plane_in_every_direction(alpha):
    """m a = -m g e_z + N n - mu N v/|v| with a.n = 0 (the contact stays closed):
    N = m g cos(alpha) (n_z = cos alpha, and v, t are orthogonal to n), and
    a = -g e_z + g cos(alpha) n - mu g cos(alpha) (cos b t1 + sin b t2), independent of
    the speed u.  Evaluated with 40 digits (mpmath); ncopt's floats within 1 ulp of g."""
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.dps = 40
    scene = _particle_3d()
    for beta in (0.0, math.pi / 2, 2.0, math.pi, -1.0):
        for mu, u in ((0.5, 1.0), (2.0, 1e-3), (0.0, 7.0)):
            sols = ncopt.solve(scene.problem(alpha=alpha, beta=beta, mu=mu, u=u))
            assert sols.count == 1 and sols.complete
            (s,) = sols
            A, B, g = mpmath.mpf(alpha), mpmath.mpf(beta), mpmath.mpf(9.81)
            N = g * mpmath.cos(A)
            a = [-mu * N * mpmath.cos(B),
                 -N * mpmath.sin(A) - mu * N * mpmath.sin(B) * mpmath.cos(A),
                 -g + N * mpmath.cos(A) - mu * N * mpmath.sin(B) * mpmath.sin(A)]
            assert s.modes == {"plane": "sliding"}
            assert abs(s.reactions[0] - float(N)) <= 2e-16 * 9.81
            assert max(abs(s.accelerations[i] - float(a[i])) for i in range(3)) <= 2e-16 * 9.81


# -- bad input -------------------------------------------------------------------------------
@pytest.mark.parametrize("origin", [(float("nan"), 0.0), (float("inf"), 0.0), (0.0, -math.inf)])
def test_a_non_finite_origin_is_refused_naming_it(origin):
    """The floor y = 0 with the origin (nan, 0): n = (0, 1) makes the gap
    n.(p - origin) = y, the NaN multiplied by the zero entry of n and folded away by
    CasADi, so the scene used to build and solve as if the origin were fine."""
    import casadi as ca

    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    with pytest.raises(ncopt.SceneError, match="'floor': the origin is not finite"):
        ncopt.Contact.at("floor", point=(x, y), normal=(0, 1), mu=0.5, origin=origin)


# -- a sticking end and a sliding end, with velocity terms: exact mode enumeration ---------
def _pivot():
    """A horizontal rod (centre x, y; phi = 0) whose left end A rests on the floor and turns
    about it at omega = w (A at rest: the centre moves with (0, w p)), while its right end B
    slides up or down a wall (n = (-1, 0), t = (0, 1)) with the slip 2 w p.  Push P towards
    the wall at the centre, moment M, gravity g."""
    import casadi as ca

    P = ncopt.Parameters({"p": 1.0, "muA": 0.5, "muB": 0.5, "m": 1.0, "k2": 0.5, "g": 1.0,
                          "P": 1.0, "M": 0.0, "w": 1.0}, positive=("m", "k2"),
                         nonnegative=("muA", "muB"), loads=("g", "P", "M"))
    x, y, phi = (ca.SX.sym(n) for n in ("x", "y", "phi"))
    xd, yd, phid = (ca.SX.sym(n) for n in ("xd", "yd", "phid"))
    R = ca.vertcat(ca.horzcat(ca.cos(phi), -ca.sin(phi)), ca.horzcat(ca.sin(phi), ca.cos(phi)))
    off = ca.mtimes(R, ca.vertcat(P["p"], 0))
    centre = ca.vertcat(x, y)
    m = P["m"]
    return ncopt.Scene.from_mechanics(
        name="pivot", parameters=P, coordinates=ca.vertcat(x, y, phi),
        velocities=ca.vertcat(xd, yd, phid),
        kinetic_energy=0.5 * m * (xd**2 + yd**2) + 0.5 * m * P["k2"] * phid**2,
        forces=ca.vertcat(P["P"], -m * P["g"], P["M"]),
        contacts=[ncopt.Contact.at("floor", point=centre - off, normal=(0, 1), mu=P["muA"]),
                  ncopt.Contact.at("wall", point=centre + off, normal=(-1, 0), mu=P["muB"])],
        state={"q": [0, 0, 0], "qdot": [0, P["w"] * P["p"], P["w"]]})


def _pivot_solutions(p, muA, muB, m, k2, g, P, M, w):
    """Every solution by exact enumeration of the modes (Fractions), from Newton-Euler.

    Unknowns xdd, ydd, phidd, N_A, F_A, N_B, F_B.  Forces (F_A, N_A) at A = centre - (p, 0),
    (-N_B, F_B) at B = centre + (p, 0):
        m xdd = P + F_A - N_B,   m ydd = -m g + N_A + F_B,   m k2 phidd = M - p N_A + p F_B.
    Point accelerations of a body turning at w: a = a_c + phidd z x r - w^2 r, so
        A (r = (-p, 0)): gdd_A = ydd - p phidd,  aT_A = xdd + w^2 p;
        B (r = (p, 0)):  gdd_B = -(xdd - w^2 p) = -xdd + w^2 p.
    A (zero slip): open (N = F = 0, gdd >= 0), stick (gdd = aT = 0, |F| <= muA N),
    slip+ (F = -muA N, aT >= 0), slip- (F = muA N, aT <= 0); B slides with the slip
    v_B = 2 w p: open, or closed with F_B = -muB N_B sign(w).  Each combination is a square
    linear system (7 equations), nonsingular except A sticking with B closed, which is
    inconsistent (A fixed, B can only move along the circle about A, whose centripetal
    acceleration w^2 2p points away from the wall); solutions with the same reactions are one."""
    from conftest import fraction_solve

    p, muA, muB, m, k2, g, P, M, w = (Fr(v) for v in (p, muA, muB, m, k2, g, P, M, w))
    sw = 1 if w > 0 else -1
    # rows over (xdd, ydd, phidd, NA, FA, NB, FB) | rhs
    motion = [([m, 0, 0, 0, -1, 1, 0], P), ([0, m, 0, -1, 0, 0, -1], -m * g),
              ([0, 0, m * k2, p, 0, 0, -p], M)]
    gA, aA, gB = [0, 1, -p, 0, 0, 0, 0], [1, 0, 0, 0, 0, 0, 0], [-1, 0, 0, 0, 0, 0, 0]
    gA0, aA0, gB0 = Fr(0), w * w * p, w * w * p  # the velocity terms

    def dot(row, z):
        return sum(a * b for a, b in zip(row, z, strict=True))

    out = set()
    for mA in ("open", "stick", "slip+", "slip-"):
        for mB in ("open", "closed"):
            if (mA, mB) == ("stick", "closed"):
                continue  # aT_A = 0 and gdd_B = 0 ask xdd = -w^2 p = w^2 p: none (w != 0)
            rows = list(motion)
            if mA == "open":
                rows += [([0, 0, 0, 1, 0, 0, 0], 0), ([0, 0, 0, 0, 1, 0, 0], 0)]
            else:
                rows.append((gA, -gA0))
                rows.append((aA, -aA0) if mA == "stick" else
                            ([0, 0, 0, muA if mA == "slip+" else -muA, 1, 0, 0], 0))
            if mB == "open":
                rows += [([0, 0, 0, 0, 0, 1, 0], 0), ([0, 0, 0, 0, 0, 0, 1], 0)]
            else:
                rows += [(gB, -gB0), ([0, 0, 0, 0, 0, muB * sw, 1], 0)]
            A = [[Fr(v) for v in r] for r, _ in rows]
            try:
                X, _ = fraction_solve(A, [[Fr(b)] for _, b in rows])
            except StopIteration:  # singular (a degenerate draw): none among those below
                raise ZeroDivisionError(f"singular combination {(mA, mB)}") from None
            z = [x[0] for x in X]
            NA, FA, NB = z[3], z[4], z[5]
            ok = [NA >= 0, NB >= 0]
            if mA == "open":
                ok.append(dot(gA, z) + gA0 >= 0)
            elif mA == "stick":
                ok.append(abs(FA) <= muA * NA)
            else:
                ok.append((dot(aA, z) + aA0) * (1 if mA == "slip+" else -1) >= 0)
            if mB == "open":
                ok.append(dot(gB, z) + gB0 >= 0)
            if all(ok):
                out.add(tuple(z))
    return out


def test_pivoting_rod_against_a_wall_matches_exact_mode_enumeration():
    """Seeded rational draws of the pivoting rod (a sticking end with its centripetal term,
    a sliding end) and two draws found by the same enumeration to have 3 and 2 solutions:
    ncopt's solution set (count, reactions, accelerations; proven complete) equals the
    exact enumeration of :func:`_pivot_solutions`.  Draws with a singular combination
    (degenerate data) are left out."""
    import random

    scene = _pivot()
    rnd = random.Random(11)
    draws = [dict(p=HALF, muA=Fr(3, 2), muB=Fr(9, 2), m=1, k2=Fr(1, 16), g=1, P=Fr(5, 2),
                  M=Fr(5, 2), w=1),
             dict(p=1, muA=2, muB=4, m=1, k2=Fr(1, 8), g=1, P=3, M=Fr(5, 2), w=Fr(3, 2))]
    draws += [dict(p=Fr(rnd.choice((1, 2, 3)), 2), muA=Fr(rnd.randint(0, 8), 4),
                   muB=Fr(rnd.randint(4, 40), 4), m=1, k2=Fr(rnd.choice((1, 2, 3)), 16), g=1,
                   P=Fr(rnd.randint(-8, 8), 2), M=Fr(rnd.randint(-6, 6), 2),
                   w=Fr(rnd.choice((-2, -1, 1, 2, 3)), 2)) for _ in range(30)]
    counts = set()
    for pars in draws:
        try:
            ref = _pivot_solutions(**pars)
        except ZeroDivisionError:
            continue
        counts.add(len(ref))
        sols = ncopt.solve(scene.problem(**pars), method="enumerate")
        assert sols.complete and sols.count == len(ref), (pars, sols.summary())
        got = sorted((tuple(s.accelerations) + (s.reactions[0], s.tangential_reactions[0],
                                                s.reactions[1], s.tangential_reactions[1]))
                     for s in sols)
        want = sorted(tuple(float(v) for v in z) for z in ref)
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-14)
    assert counts == {1, 2, 3}


# -- more of the ladder: the continuum's ends, and the certificate's threshold -------------
def test_ladder_standing_continuum_ends_are_the_cones_edges(ladder):
    """q = 2 (p = 1, mu = 1/2, m g = 1): statics F_A = N_B = t, N_A + F_B = 1,
    2 q N_B + 2 p F_B = p give F_B = (1 - 4t)/2, N_A = (1 + 4t)/2; the floor's cone
    |t| <= N_A / 2 always holds, the wall's |1 - 4t| <= t holds for t in [1/5, 1/3].  The
    ends: (N_A, N_B, F_A, F_B) = (9/10, 1/5, 1/5, 1/10) and (7/6, 1/3, 1/3, -1/6); the
    normal reactions vary too (not unique), the accelerations are 0."""
    sols = ncopt.solve(ladder.problem(q=2), method="enumerate")
    assert sols.count == math.inf and sols.complete
    assert sols.unique == {"reactions": False, "gap_accelerations": True,
                           "tangential_reactions": False, "accelerations": True}
    ends = sorted((tuple(s.reactions), tuple(s.tangential_reactions)) for s in sols)
    assert ends == [((0.9, 0.2), (0.2, 0.1)),
                    ((float(Fr(7, 6)), float(Fr(1, 3))), (float(Fr(1, 3)), float(Fr(-1, 6))))]


@pytest.mark.parametrize("q", [HALF, 2])
def test_ladder_with_a_smooth_floor_is_unique_below_its_derived_bound(ladder, q):
    """Smooth floor (mu1 = 0: a unilateral contact without friction), the wall sticking.
    Delassus rows over (N_A, N_B, F_B) with C^-1 = diag(1, 1, 2) (m = 1, k2 = 1/2):
    J_A = (0, 1, -p), J_B = (-1, 0, q), T_B = (0, 1, p), so W_BB = 1 + 2q^2,
    W_BT = 2pq, W_AA = 1 + 2p^2, W_AB = -2pq, W_AT = 1 - 2p^2.  For one sticking contact
    with Delassus [[a, b], [b, .]] a load with two solutions or more exists iff
    mu > a / |b| (tests/test_sticking.py).  The three rows are independent, so the
    floor's load can be chosen freely: far positive keeps the floor open in every
    solution (the wall alone: a = W_BB, b = W_BT), far negative keeps it closed with
    N_A > 0 (the wall after eliminating N_A: a' = W_BB - W_AB^2 / W_AA,
    b' = W_BT - W_AB W_AT / W_AA = 4pq / (1 + 2p^2)).  So uniqueness for every applied
    force needs mu2 <= min(a/|b|, a'/|b'|); p = 1: q = 1/2 -> 3/2, q = 1 -> 5/4,
    q = 2 -> 11/8, q = 3 -> 7/4.  One 2^-20 above it certify must refute (a witness
    force with several solutions, solved again by verify); one below, ncopt proves it
    unique (its physical-modes proof, re-checked by verify: not derived here)."""
    p, q = Fr(1), Fr(q)
    a, b = 1 + 2 * q * q, 2 * p * q
    a2, b2 = a - (2 * p * q) ** 2 / (1 + 2 * p * p), 4 * p * q / (1 + 2 * p * p)
    bound = min(a / b, a2 / b2)
    above = ncopt.certify(ladder.problem(p=p, q=q, mu1=0, mu2=bound + Fr(1, 2**20)))
    assert above.is_p is False and above.witness.count >= 2 and above.verify()
    below = ncopt.certify(ladder.problem(p=p, q=q, mu1=0, mu2=bound - Fr(1, 2**20)))
    assert below.is_p is True and below.verify()


def _rod_end():
    """A rod whose end A = centre - R(phi)(p, q) rests on the floor; force (Fx, Fy) at
    the centre and moment M (the loads)."""
    import casadi as ca

    P = ncopt.Parameters({"p": 0.5, "q": 1.0, "mu": 0.5, "m": 1.0, "k2": 0.25, "Fx": 0.0,
                          "Fy": -1.0, "M": 0.0}, positive=("m", "k2"), nonnegative=("mu",),
                         loads=("Fx", "Fy", "M"))

    def contacts(P, at):
        return [ncopt.Contact.at("floor", point=at((-P["p"], -P["q"])), normal=(0, 1),
                                 mu=P["mu"])]

    return _body("rod_end", P, contacts, lambda P: ca.vertcat(P["Fx"], P["Fy"], P["M"]),
                 lambda P: [0, P["q"], 0])


def test_rod_end_exactly_at_the_bound_has_a_load_with_a_continuum():
    """p = 1/2, q = 1, k2 = 1/4, m = 1: J = (0, 1, -1/2), T = (1, 0, 1), C^-1 =
    diag(1, 1, 4): a = 2, b = -2, W_TT = 5, the bound a / |b| = 1.  At mu = 1 and the
    force Q = (-5, 1, 1/2): c_N = 1 + 4 (-1/2)(1/2) = 0, c_T = -5 + 4 (1/2) = -3.  Closed
    with F = N (phi = mu at the edge): a_N = 2N - 2F = 0 for every N, and
    a_T = -2N + 5N - 3 = 3N - 3 <= 0 for N <= 1 (slipping backwards, F = +mu N, or
    sticking at N = 1): every N in [0, 1] is a solution, a continuum."""
    rod = _rod_end()
    sols = ncopt.solve(rod.problem(mu=1, Fx=-5, Fy=1, M=HALF), method="enumerate")
    assert sols.count == math.inf and sols.complete
    ends = sorted(tuple(s.reactions) + tuple(s.tangential_reactions) for s in sols)
    assert ends == [(0.0, 0.0), (1.0, 1.0)]


def test_certify_refutes_exactly_at_the_one_contact_bound():
    """The rod end of the test above at mu = 1 = a / |b|: not every force has exactly one
    solution (Q = (-5, 1, 1/2) has a continuum), so certify should say False."""
    assert ncopt.certify(_rod_end().problem(mu=1)).is_p is False


# -- a bilateral contact at rest (a bead on a rail) ------------------------------------------
@pytest.mark.parametrize("Fy", [1, -1, Fr(1, 3)])
@pytest.mark.parametrize("Fx", [HALF, -HALF, Fr(1, 4), -3, math.nextafter(0.5, 1),
                                math.nextafter(0.5, 0)])
def test_bead_on_a_rail_sticks_with_either_sign_of_the_normal_reaction(Fx, Fy):
    """A unit point mass on the rail y = 0 (bilateral, n = (0, 1)), force (Fx, Fy), mu = 1/2:
    N = -Fy of either sign; it sticks iff |Fx| <= mu |N| (F = -Fx), else slips with
    F = -mu |N| sign(Fx) and xdd = Fx + F.  Fy = 1 (pulled up) would open a unilateral
    contact; the rail holds it with N = -1."""
    import casadi as ca

    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    P = ncopt.Parameters({"mu": 0.5, "Fx": 0.0, "Fy": 1.0}, nonnegative=("mu",),
                         loads=("Fx", "Fy"))
    rail = ncopt.Contact.at("rail", point=ca.vertcat(x, y), normal=(0, 1), mu=P["mu"],
                            kind="bilateral")
    scene = ncopt.Scene.from_mechanics(
        name="bead", parameters=P, coordinates=ca.vertcat(x, y), velocities=ca.vertcat(xd, yd),
        kinetic_energy=0.5 * (xd**2 + yd**2), forces=ca.vertcat(P["Fx"], P["Fy"]),
        contacts=[rail], state={"q": [0, 0], "qdot": [0, 0]})
    N = -Fr(Fy)
    if abs(Fr(Fx)) <= abs(N) / 2:
        mode, F = "stick", -Fr(Fx)
    else:
        mode, F = "slip", -abs(N) / 2 * (1 if Fx > 0 else -1)
    for method in METHODS:
        (s,) = ncopt.solve(scene.problem(Fx=Fx, Fy=Fy), method=method)
        assert s.modes == {"rail": mode}
        assert s.reactions.tolist() == [float(N)]
        assert s.tangential_reactions.tolist() == [float(F)]
        assert s.accelerations.tolist() == [float(Fr(Fx) + F), 0.0]


# -- a URDF mechanism at rest: the circular cone against the planar closed form --------------
@pytest.mark.parametrize("theta", [0.3, 0.8, 1.2])
@pytest.mark.parametrize("rel", [-0.01, 0.01])
def test_urdf_rod_at_rest_sticks_or_slips_as_the_planar_rod(theta, rel):
    """tests/data/urdf/painleve_rod.urdf (l = 1/2, m = 2, uniform) at rest with its tip on
    the floor: a 3D contact at rest, so the circular cone.  The rod moves in its vertical
    plane, so the planar closed form of tests/test_sticking.py holds: it sticks iff
    mu >= 3 s c / (1 + 3 s^2), with N = m g (k^2 + l^2 s^2) / (k^2 + l^2) and the friction
    F = m g l^2 s c / (k^2 + l^2) towards the centre; else it slips with
    N = m g k^2 / (k^2 + l^2 c^2 - mu l^2 s c), F = mu N.  Sticking, the friction across
    the plane (along y) does no work and is free in the disk: a continuum of reactions
    with unique accelerations; slipping, it is zero (maximal dissipation)."""
    pytest.importorskip("pinocchio")
    from pathlib import Path

    L, M, g = 0.5, 2.0, 9.81
    s, c = math.sin(theta), math.cos(theta)
    mu = 3 * s * c / (1 + 3 * s * s) * (1 + rel)
    scene = ncopt.Scene.from_urdf(
        Path(__file__).parent / "data" / "urdf" / "painleve_rod.urdf",
        contacts=[ncopt.FrameContact("tip", mu=mu)], q=[0.0, L * s, theta], v=[0, 0, 0],
        floating_base=False)
    sols = ncopt.solve(scene.problem())
    assert sols.complete
    k2 = L * L / 3
    if rel > 0:
        N, F = M * g * (k2 + L * L * s * s) / (k2 + L * L), M * g * L * L * s * c / (k2 + L * L)
        assert sols.count == math.inf and sols.unique["accelerations"]
        assert not sols.unique["friction"]
    else:
        N = M * g * k2 / (k2 + L * L * c * c - mu * L * L * s * c)
        F = mu * N
        assert sols.count == 1
    for sol in sols:
        assert sol.modes == {"tip": "stick" if rel > 0 else "slip"}
        assert math.isclose(sol.reactions[0], N, rel_tol=1e-12)
        assert math.isclose(sol.friction["tip"][0], -F, rel_tol=1e-12)
        if rel < 0:
            assert sol.friction["tip"][1] == 0.0


@pytest.mark.parametrize("name", ["mu", "tau", "Px"])
def test_a_parameter_below_the_float_range_is_refused_naming_it(disk, name):
    """mu = 10^-400 (a Fraction) is a friction coefficient > 0: the disk's contact at rest
    sticks (|F| <= 10^-400 N; driven by tau = 1 it slips with F = -10^-400).  Its float is
    0, and ncopt decided the contact's structure on the float: frictionless, mode
    "sliding", no friction at all.  Like a number beyond the float range, a nonzero
    number below it is refused, naming the parameter (the domain checks come first:
    Fraction(-1, 10**400) for mu is "must be non-negative")."""
    with pytest.raises(ncopt.SceneError, match=f"parameter '{name}' is below the float range"):
        disk.problem(**{name: Fr(1, 10**400)}, tau=1) if name != "tau" else \
            disk.problem(tau=Fr(1, 10**400))
    assert disk.problem(mu=0, tau=1).sticking == ()  # an exact 0 is no friction
    assert disk.problem(mu=5e-324, tau=1).sticking == (0,)  # the least float sticks


# -- a rounded disk on an incline: sliding, rolling while moving, slip onset ---------------
def test_rounded_disk_on_an_incline_slides_rolls_or_starts_to_slip():
    """A disk (radius r = 1, m = 1, I = 1/2) as a rounded body (``radius``, ``rotation``)
    on the plane through the origin with normal n = (-sin a, cos a), t = (cos a, sin a),
    its centre moving with v t and turning at w; torque tau, gravity g = 1.  Slip of the
    touching point: v + r w.  Newton-Euler: N = m g cos a (no centripetal term for a
    rounded body), m a_t = -m g sin a + F, I phidd = tau + r F.  Sliding (v + r w != 0):
    F = -mu N sign(v + r w).  Rolling (zero slip, also while moving: v = -r w): a_t +
    r phidd = 0 gives F = (g sin a - 2 tau) / 3, allowed iff |F| <= mu N; else it starts
    to slip with F = -mu N sign(-g sin a + 2 tau).  The centre accelerates by a_t t.
    Expected values with 40 digits (mpmath); ncopt within 1e-15 absolute."""
    mpmath = pytest.importorskip("mpmath")
    import casadi as ca

    mpmath.mp.dps = 40
    x, y, ph, xd, yd, phd = (ca.SX.sym(n) for n in ("x", "y", "ph", "xd", "yd", "phd"))
    P = ncopt.Parameters({"mu": 0.5, "tau": 0.0, "w": 0.0, "v": 1.0, "al": 0.0},
                         nonnegative=("mu",), loads=("tau",))
    n = ca.vertcat(-ca.sin(P["al"]), ca.cos(P["al"]))
    t = ca.vertcat(ca.cos(P["al"]), ca.sin(P["al"]))
    disk = ncopt.Contact.at("plane", point=ca.vertcat(x, y), normal=n, origin=(0, 0),
                            mu=P["mu"], radius=1.0, rotation=ph)
    scene = ncopt.Scene.from_mechanics(
        name="rolling", parameters=P, coordinates=ca.vertcat(x, y, ph),
        velocities=ca.vertcat(xd, yd, phd),
        kinetic_energy=0.5 * (xd**2 + yd**2) + 0.25 * phd**2,
        forces=ca.vertcat(0, -1, P["tau"]), contacts=[disk],
        state={"q": [n[0], n[1], 0], "qdot": [P["v"] * t[0], P["v"] * t[1], P["w"]]})
    modes = set()
    for al in (0.0, 0.4):
        for v, w in ((1.0, 0.0), (-1.0, -2.0), (-2.0, 2.0), (0.0, 0.0)):
            for tau in (0.0, 2.0):
                for mu in (0.3, 2.0):
                    (s,) = ncopt.solve(scene.problem(al=al, v=v, w=w, tau=tau, mu=mu))
                    A = mpmath.mpf(al)
                    N = mpmath.cos(A)
                    if v + w != 0:
                        F, mode = -mu * N * (1 if v + w > 0 else -1), "sliding"
                    else:
                        F, mode = (mpmath.sin(A) - 2 * tau) / 3, "stick"
                        if abs(F) > mu * N:
                            drive = -mpmath.sin(A) + 2 * tau
                            F, mode = -mu * N * (1 if drive > 0 else -1), "slip"
                    at = -mpmath.sin(A) + F
                    want = [at * mpmath.cos(A), at * mpmath.sin(A), 2 * (tau + F)]
                    assert s.modes == {"plane": mode}, (al, v, w, tau, mu)
                    assert abs(s.reactions[0] - float(N)) <= 1e-15
                    err = max(abs(float(e) - u)
                              for e, u in zip(want, s.accelerations, strict=True))
                    assert err <= 1e-15
                    modes.add(mode)
    assert modes == {"sliding", "stick", "slip"}


# -- two stacked blocks, both contacts at rest (two bodies, six complementary pairs) -------
def _stack():
    """Bottom block (x1, y1; mass m1) on the floor, top block (x2, y2; m2) on it, both at
    rest; push P on the bottom, Q on the top (along x), gravity g.  The interface is the
    direct form gap y2 - y1, tangent x2 - x1 (unit: a distance and an arc length)."""
    import casadi as ca

    x1, y1, x2, y2 = (ca.SX.sym(n) for n in ("x1", "y1", "x2", "y2"))
    v = [ca.SX.sym(n + "d") for n in ("x1", "y1", "x2", "y2")]
    P = ncopt.Parameters({"mu1": 0.5, "mu2": 0.25, "m1": 1.0, "m2": 1.0, "g": 1.0, "P": 0.0,
                          "Q": 0.0}, positive=("m1", "m2"), nonnegative=("mu1", "mu2"),
                         loads=("g", "P", "Q"))
    return ncopt.Scene.from_mechanics(
        name="stack", parameters=P, coordinates=ca.vertcat(x1, y1, x2, y2),
        velocities=ca.vertcat(*v),
        kinetic_energy=0.5 * P["m1"] * (v[0]**2 + v[1]**2) + 0.5 * P["m2"] * (v[2]**2 + v[3]**2),
        forces=ca.vertcat(P["P"], -P["m1"] * P["g"], P["Q"], -P["m2"] * P["g"]),
        contacts=[ncopt.Contact("floor", gap=y1, mu=P["mu1"], tangent=x1),
                  ncopt.Contact("inter", gap=y2 - y1, mu=P["mu2"], tangent=x2 - x1)],
        state={"q": [0, 0, 0, 0], "qdot": [0, 0, 0, 0]})


def _stack_closed_form(P, Q, mu1=HALF, mu2=Fr(1, 4), m1=1, m2=1, g=1):
    """N1 = (m1 + m2) g, N2 = m2 g; F1 the floor's friction on the bottom, F2 the
    interface's on the top (-F2 on the bottom): m1 a1 = P + F1 - F2, m2 a2 = Q + F2.
    In order: all at rest (F1 = -(P + Q), F2 = -Q within the cones); moving together
    (a = (P + Q - mu1 N1 s) / (m1 + m2), s = sign of a, F2 = m2 a - Q within its cone); the
    bottom at rest, the top slipping (F2 = -mu2 N2 s2, a2 = (Q + F2) / m2 of sign s2, F1 =
    F2 - P within its cone); both slipping (F1 = -mu1 N1 s1, F2 = -mu2 N2 s2 with
    sign a1 = s1, sign(a2 - a1) = s2).  With mu1 = 1/2, mu2 = 1/4, unit masses, g = 1
    and Q = 0 the bottom moves for P > 1 and the top slips on it for (P - 1) / 2 > 1/4,
    P > 3/2; with P = 0 the top slips for Q > 1/4 while the bottom stays (1/4 < 1)."""
    mu1, mu2, m1, m2, g, P, Q = map(Fr, (mu1, mu2, m1, m2, g, P, Q))
    N1, N2 = (m1 + m2) * g, m2 * g
    if abs(P + Q) <= mu1 * N1 and abs(Q) <= mu2 * N2:
        return ("stick", "stick"), (0, 0), (-(P + Q), -Q)
    for s in (1, -1):
        a = (P + Q - mu1 * N1 * s) / (m1 + m2)
        if a * s > 0 and abs(m2 * a - Q) <= mu2 * N2:
            return ("slip", "stick"), (a, a), (-mu1 * N1 * s, m2 * a - Q)
    for s2 in (1, -1):
        F2 = -mu2 * N2 * s2
        if (Q + F2) * s2 > 0 and abs(F2 - P) <= mu1 * N1:
            return ("stick", "slip"), (0, (Q + F2) / m2), (F2 - P, F2)
    for s1 in (1, -1):
        for s2 in (1, -1):
            F1, F2 = -mu1 * N1 * s1, -mu2 * N2 * s2
            a1, a2 = (P + F1 - F2) / m1, (Q + F2) / m2
            if a1 * s1 > 0 and (a2 - a1) * s2 > 0:
                return ("slip", "slip"), (a1, a2), (F1, F2)
    raise AssertionError("no mode combination holds")


@pytest.mark.parametrize("P, Q", [
    (1, 0), (math.nextafter(1.0, 2), 0), (math.nextafter(1.0, 0), 0), (Fr(3, 2), 0),
    (math.nextafter(1.5, 2), 0), (math.nextafter(1.5, 0), 0), (-5, 0), (0, Fr(1, 4)),
    (0, math.nextafter(0.25, 1)), (0, -3), (-1, 1), (HALF, Fr(3, 4))])
def test_two_stacked_blocks_at_rest_stick_move_together_or_slip(P, Q):
    """Each threshold exactly and one float either side (closed form above)."""
    modes, (a1, a2), (F1, F2) = _stack_closed_form(P, Q)
    scene = _stack()
    for method in METHODS:
        sols = ncopt.solve(scene.problem(P=P, Q=Q), method=method)
        assert sols.count == 1, (method, sols.summary())
        (s,) = sols
        assert s.modes == {"floor": modes[0], "inter": modes[1]}
        assert s.accelerations.tolist() == [float(a1), 0.0, float(a2), 0.0]
        assert s.tangential_reactions.tolist() == [float(F1), float(F2)]
        assert s.reactions.tolist() == [2.0, 1.0]


def test_an_underflowing_friction_expression_still_sticks():
    """mu = a * b with a = b = 1e-200 is exactly 1e-400 > 0 (each float is its exact value):
    the point at rest on the floor with no push sticks (F = 0 inside |F| <= 1e-400 N), so
    its mode is "stick"; ncopt says "sliding" (frictionless), or should refuse the data."""
    import casadi as ca

    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    P = ncopt.Parameters({"a": 1e-200, "b": 1e-200})
    c = ncopt.Contact.at("c", point=ca.vertcat(x, y), normal=(0, 1), mu=P["a"] * P["b"])
    scene = ncopt.Scene.from_mechanics(
        name="tiny", parameters=P, coordinates=ca.vertcat(x, y), velocities=ca.vertcat(xd, yd),
        kinetic_energy=0.5 * (xd**2 + yd**2), forces=ca.vertcat(0, -1), contacts=[c],
        state={"q": [0, 0], "qdot": [0, 0]})
    try:
        (s,) = ncopt.solve(scene.problem())
    except ncopt.SceneError:
        return  # refusing the data is right too
    assert s.modes == {"c": "stick"}
