"""Hostile audit of rounded bodies (issue 17): ``Contact.at(radius=, rotation=)`` and
``FrameContact(radius=)``, checked against Newton-Euler written here, independently of
``tests/test_rounded.py`` (other geometries, several contacts, another Euler convention,
eccentric bodies at non-zero angular velocity, bilateral contacts, exact thresholds,
power-of-two rescalings, bad angles).

Conventions (those of :meth:`ncopt.Contact.at`).  A fixed plane with the outward unit
normal n; a rounded body touches it with a circle (planar) or a sphere of radius r about
its body-fixed centre c, at ``P = c - r n``, and the reaction ``N n + F`` acts at P.  The
gap acceleration is ``n . c''`` (the centre's, never the material point's); the slip is
the tangential part of the material point's velocity ``c' + omega x (-r n)``; in the plane
the tangent is ``t = (n_y, -n_x)`` and the slip ``t . c' + r omega``.  A contact that does
not slip sticks when ``d/dt (c' + omega x (-r n)) = c'' + omega' x (-r n)`` has zero
tangential part (the rolling constraint, n fixed) and ``|F| <= mu N``.

Newton-Euler for a rigid body of mass m, centre of mass G, inertia I_G: ``m a_G = sum f_j
+ m g_vec``, ``I_G omega' = sum (P_j - G) x f_j - omega x I_G omega``, and a body point X
accelerates with ``a_G + omega' x (X - G) + omega x (omega x (X - G))``.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import ncopt

G0 = 9.81


# == planar: a rigid body with round lobes ====================================================
def _rot2(a):
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def _cross2(a, b):
    return float(a[0] * b[1] - a[1] * b[0])


def _kx(v):
    """k x v for a planar vector v."""
    return np.array([-v[1], v[0]])


def _planar_scene(*, m, inertia, ecc, theta0, lobes, v_origin, omega, mus, kinds=None,
                  g=G0):
    """A planar rigid body (body point o at the origin, angle theta0) with round lobes:
    ``lobes = [(name, normal, radius, centre in body axes from o)]``; its centre of mass
    is ``o + R ecc``; the state is ``o' = v_origin``, ``theta' = omega``."""
    kinds = kinds or {}
    names = [lobe[0] for lobe in lobes]
    P = ncopt.Parameters({**{f"mu_{n}": mus[n] for n in names}, "g": g},
                         nonnegative=[f"mu_{n}" for n in names] + ["g"], loads=["g"])
    x, y, th, xd, yd, thd = (ca.SX.sym(s) for s in ("x", "y", "th", "xd", "yd", "thd"))
    q, qd = ca.vertcat(x, y, th), ca.vertcat(xd, yd, thd)
    rot = ca.vertcat(ca.horzcat(ca.cos(th), -ca.sin(th)), ca.horzcat(ca.sin(th), ca.cos(th)))
    o = ca.vertcat(x, y)
    com = o + ca.mtimes(rot, ca.DM(ecc))
    vcom = ca.jtimes(com, q, qd)
    contacts = [ncopt.Contact.at(n, point=o + ca.mtimes(rot, ca.DM(b)), normal=nrm,
                                 radius=r, rotation=th, mu=P[f"mu_{n}"],
                                 kind=kinds.get(n, "unilateral"))
                for n, nrm, r, b in lobes]
    return ncopt.Scene.from_mechanics(
        name="lobes", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * m * ca.dot(vcom, vcom) + 0.5 * inertia * thd**2,
        forces=-ca.gradient(m * P["g"] * com[1], q), contacts=contacts,
        state={"q": [0, 0, theta0], "qdot": [v_origin[0], v_origin[1], omega]})


def _planar_newton_euler(*, m, inertia, ecc, theta0, lobes, v_origin, omega, mus,
                         kinds=None, g=G0, zero_slip=0.0, singular=()):
    """Every solution ``(N, qdd)`` by enumerating the modes (Newton-Euler, module docstring).

    Per contact: ``open`` (N = 0, n.c'' >= 0); a sliding contact (slip s != 0) closed with
    ``F = -mu |N| sign s`` (bilateral: N of either sign); a contact that does not slip
    (unilateral only here) sticks (F free, ``t.c'' + r theta'' = 0``, ``|F| <= mu N``) or
    slips with ``F = -/+ mu N`` against the sign of ``t.c'' + r theta''``.  Each
    choice is a square linear system in (N, F); its solution is kept when the inequalities
    hold.  Accelerations of o: ``a_o = a_G - theta'' k x rho + omega^2 rho``, rho = R ecc.
    A slip of at most ``zero_slip`` is zero (the rounding of a rolling state);
    ``singular``: the mode combinations a test has proven inconsistent (singular systems).
    """
    kinds = kinds or {}
    R = _rot2(theta0)
    rho = R @ np.array(ecc, dtype=float)
    data = []
    for name, nrm, r, b in lobes:
        n = np.array(nrm, dtype=float) / np.linalg.norm(nrm)
        t = np.array([n[1], -n[0]])
        centre = R @ np.array(b, dtype=float)
        slip = t @ (np.array(v_origin) + omega * _kx(centre)) + r * omega
        slip = 0.0 if abs(slip) <= zero_slip else slip
        data.append((name, n, t, r, centre, centre - r * n, slip))

    def respond(forces):
        """(n.c''_j, t.c''_j + r theta'') per contact and (a_o, theta'') for forces at P_j."""
        total = sum(forces, np.zeros(2))
        a_g = total / m + np.array([0.0, -g])
        torque = sum(_cross2(d[5] - rho, f) for d, f in zip(data, forces, strict=True))
        alpha = torque / inertia
        a_o = a_g - alpha * _kx(rho) + omega**2 * rho
        rows = []
        for _, n, t, r, centre, _, _ in data:
            a_c = a_o + alpha * _kx(centre) - omega**2 * centre
            rows.append((n @ a_c, t @ a_c + r * alpha))
        return np.array(rows), np.array([*a_o, alpha])

    k = len(data)
    base, qdd0 = respond([np.zeros(2)] * k)

    def unit(j, f):
        forces = [np.zeros(2)] * k
        forces[j] = f
        rows, qdd = respond(forces)
        return rows - base, qdd - qdd0

    choices = []
    for name, _, _, _, _, _, slip in data:
        mu = mus[name]
        if kinds.get(name) == "bilateral":
            assert slip != 0
            choices.append([("+", -mu * math.copysign(1, slip)),
                            ("-", mu * math.copysign(1, slip))])
        elif slip != 0:
            choices.append([("open", None), ("+", -mu * math.copysign(1, slip))])
        else:
            choices.append([("open", None), ("stick", None), ("slip", mu), ("slip", -mu)])
    out = set()
    for combo in itertools.product(*choices):
        if combo in singular:
            continue
        cols, what, eqs = [], [], []
        for j, (mode, f) in enumerate(combo):
            n, t = data[j][1], data[j][2]
            if mode == "open":
                continue
            if mode == "stick":
                cols += [unit(j, n), unit(j, t)]
                what += [("N", j), ("F", j)]
                eqs += [(j, 0), (j, 1)]
            else:  # N (n + f t): f = -mu sign(s) for N >= 0, +mu sign(s) for N <= 0
                cols.append(unit(j, n + f * t))
                what.append(("N", j))
                eqs.append((j, 0))
        if cols:
            A = np.array([[col[0][j, i] for col in cols] for j, i in eqs])
            z = np.linalg.solve(A, [-base[j, i] for j, i in eqs])
        else:
            z = np.zeros(0)
        rows, qdd = base.copy(), qdd0.copy()
        N, F = np.zeros(k), np.zeros(k)
        for val, (kind, j), col in zip(z, what, cols, strict=True):
            rows += val * col[0]
            qdd += val * col[1]
            (N if kind == "N" else F)[j] = val
        ok = True
        for j, (mode, f) in enumerate(combo):
            mu = mus[data[j][0]]
            if mode == "open":
                ok &= rows[j, 0] >= -1e-12
            elif mode == "-":
                ok &= N[j] <= 1e-12
            else:
                ok &= N[j] >= -1e-12
            if mode == "stick":
                ok &= abs(F[j]) <= mu * N[j] + 1e-12
            elif mode == "slip":
                ok &= N[j] > 1e-12 and rows[j, 1] * f < 0
        if ok:
            out.add((tuple(np.round(N, 7) + 0.0), tuple(np.round(qdd, 7) + 0.0)))
    return sorted(out)


def _solutions(sols):
    return sorted({(tuple(np.round(s.reactions, 7) + 0.0), tuple(np.round(s.accelerations, 7)
                                                                    + 0.0)) for s in sols})


def _floor_and_wall(seed):
    """A random eccentric body with a lobe on the floor and a smaller one on a tilted wall,
    spinning, each lobe's centre moving along its plane (both gaps closed and sustained)."""
    rng = np.random.default_rng(seed)
    ecc = tuple(rng.uniform(-0.2, 0.2, 2))
    inertia = rng.uniform(0.005, 0.1)
    omega = rng.choice([-1, 1]) * rng.uniform(0.5, 30)
    theta0 = rng.uniform(0, 6.28)
    mus = {"floor": rng.uniform(0, 3), "wall": rng.uniform(0, 3)}
    b = rng.uniform(-0.6, 0.6)
    lobes = [("floor", (0.0, 1.0), 0.25, (0.0, 0.0)),
             ("wall", (math.cos(b), math.sin(b)), 0.1, (0.05, 0.1))]
    R = _rot2(theta0)
    A = np.array([lobe[1] for lobe in lobes])
    rhs = [-omega * (np.array(n) @ _kx(R @ np.array(c))) for _, n, _, c in lobes]
    return dict(m=2.0, inertia=inertia, ecc=ecc, theta0=theta0, lobes=lobes,
                v_origin=np.linalg.solve(A, rhs), omega=omega, mus=mus)


# -- the uniform disk in a corner: a closed form ---------------------------------------------
@pytest.mark.parametrize("omega", [5.0, 40.0, -5.0, -40.0])
def test_spinning_disk_in_a_corner_is_the_closed_form(omega):
    """A uniform disk (mass m, radius r, I = m r^2 / 2) touching the floor (n1 = (0, 1),
    t1 = (1, 0)) and a wall on its left (n2 = (1, 0), t2 = (0, -1)) at its centre's
    distance r, not translating, spinning at omega: both touching points slip,
    s1 = s2 = r omega.  F_j = -mu_j N_j sign(s_j) along t_j, torques ``(-r n_j) x t_j = r``:

        m x'' = N2 + F1,  m y'' = N1 - F2 - m g,  I theta'' = r (F1 + F2);
        gdd1 = y'', gdd2 = x''  =>  G = I/m,  H = [[0, mu2 s], [-mu1 s, 0]] / m  (s = sign omega),
        c = (-g, 0).

    omega > 0: floor friction pushes the disk into the wall; both closed:
    N1 = m g / (1 + mu1 mu2), N2 = mu1 N1, x'' = y'' = 0, theta'' = -r (mu1 N1 + mu2 N2) / I.
    omega < 0: it pulls it away: the wall opens, N1 = m g, x'' = mu1 g, theta'' = r mu1 g m / I.
    det(G + H) = (1 + mu1 mu2 s^2) / m^2 > 0 with unit diagonal: a P-matrix, one solution.
    The centripetal r omega^2 of the touching points enters nowhere."""
    m, r, g, mu1, mu2 = 2.0, 0.25, G0, 0.6, 0.45
    inertia = 0.5 * m * r**2
    scene = _planar_scene(m=m, inertia=inertia, ecc=(0, 0), theta0=0.3,
                          lobes=[("floor", (0, 1), r, (0, 0)), ("wall", (1, 0), r, (0, 0))],
                          v_origin=(0, 0), omega=omega, mus={"floor": mu1, "wall": mu2})
    prob = scene.problem()
    s = math.copysign(1.0, omega)
    np.testing.assert_allclose(prob.mechanics["slip"], [r * omega] * 2, rtol=1e-15)
    np.testing.assert_allclose(prob.G, np.eye(2) / m, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(prob.H, [[0, mu2 * s / m], [-mu1 * s / m, 0]], rtol=1e-14,
                               atol=1e-15)
    np.testing.assert_allclose(prob.c, [-g, 0], atol=1e-14)
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count == 1
    (sol,) = sols
    if omega > 0:
        N1 = m * g / (1 + mu1 * mu2)
        N, qdd = [N1, mu1 * N1], [0, 0, -r * (mu1 * N1 + mu2 * mu1 * N1) / inertia]
        assert sol.modes == {"floor": "sliding", "wall": "sliding"}
    else:
        N, qdd = [m * g, 0], [mu1 * g, 0, r * mu1 * m * g / inertia]
        assert sol.modes == {"floor": "sliding", "wall": "open"}
    np.testing.assert_allclose(sol.reactions, N, rtol=1e-13)
    np.testing.assert_allclose(sol.accelerations, qdd, rtol=1e-12, atol=1e-12)


# -- eccentric bodies, two contacts: every solution by enumeration -----------------------------
# seeds picked among 40 so that the cases include Painleve inconsistencies (0 solutions) and
# indeterminacies (2 solutions) as well as unique ones
SEEDS = [0, 2, 5, 9, 17, 24]


@pytest.mark.parametrize("seed", SEEDS)
def test_eccentric_body_on_floor_and_wall_is_newton_euler(seed):
    spec = _floor_and_wall(seed)
    sols = ncopt.solve(_planar_scene(**spec).problem())
    assert sols.complete
    assert _solutions(sols) == _planar_newton_euler(**spec)


def test_the_enumeration_covers_painleve_cases():
    """The seeds above are not all the easy case: count the solutions by Newton-Euler."""
    counts = [len(_planar_newton_euler(**_floor_and_wall(seed))) for seed in SEEDS]
    assert set(counts) == {0, 1, 2}


@pytest.mark.parametrize("seed", [10, 11, 12, 13, 14, 15])
@pytest.mark.parametrize("floor", ["unilateral", "bilateral"])
def test_eccentric_body_with_bilateral_lobes_is_newton_euler(seed, floor):
    """The same body with the wall lobe bilateral (a slot: N of either sign, friction
    ``-mu |N| sign s``) and the floor lobe of either kind."""
    spec = {**_floor_and_wall(seed), "kinds": {"floor": floor, "wall": "bilateral"}}
    sols = ncopt.solve(_planar_scene(**spec).problem())
    assert sols.complete
    assert _solutions(sols) == _planar_newton_euler(**spec)


@pytest.mark.parametrize("seed", range(6))
def test_eccentric_lobe_rolling_at_speed_is_newton_euler(seed):
    """One eccentric lobe rolling (o' = -r omega t: no slip) on a random incline at up to
    25 rad/s: the contact sticks or slips (the tangential row's velocity term Tdot qdot
    carries the omega^2 of the centre of mass; none comes from the touching point)."""
    rng = np.random.default_rng(seed + 50)
    a = rng.uniform(-0.5, 0.5)
    n = np.array([-math.sin(a), math.cos(a)])
    omega = rng.choice([-1, 1]) * rng.uniform(1, 25)
    spec = dict(m=2.0, inertia=rng.uniform(0.01, 0.1), ecc=tuple(rng.uniform(-0.15, 0.15, 2)),
                theta0=rng.uniform(0, 6.28), v_origin=-0.25 * omega * np.array([n[1], -n[0]]),
                omega=omega, lobes=[("floor", tuple(n), 0.25, (0.0, 0.0))],
                mus={"floor": rng.uniform(0.05, 2)})
    prob = _planar_scene(**spec).problem()
    assert prob.sticking == (0,)
    sols = ncopt.solve(prob)
    assert sols.complete
    assert _solutions(sols) == _planar_newton_euler(**spec, zero_slip=1e-12)


@pytest.mark.parametrize("ecc", [(0.0, 0.0), (0.0625, -0.125)])
@pytest.mark.parametrize("mus", [(0.5, 0.25), (2.0, 1.5)])
def test_rolling_disk_with_an_exactly_redundant_wall_lobe(ecc, mus):
    """A disk (m = 2, r = 1/4, I = 1/16, theta = 0) rolls on the floor at omega = 4
    (o' = (-1, 0)) with a second lobe (centre b = (1/2, -1/4), radius 1/16) on a wall
    n2 = (-1, 0) whose gap rate n2 . (o' + omega k x b) = 1 - 4/4 = 0.  All data dyadic:
    the mechanics are exact.  Rolling leaves one motion and the wall's row vanishes on it,
    so with the floor sticking the three rows (floor normal, rolling, wall normal) are
    exactly dependent: then x'' + theta''/4 = 0, y'' = 0 and the wall's gap acceleration is
    n2 . (a_o + theta'' k x b - omega^2 b) = -(x'' + theta''/4) + 16 / 2 = 8 > 0 whatever
    the forces: the wall opens.  The (stick, closed) combination is inconsistent, every
    other one is regular and enumerated; the wall slips at t2 . (o' + omega k x b) +
    omega / 16 = 2 + 1/4."""
    spec = dict(m=2.0, inertia=0.0625, ecc=ecc, theta0=0.0, v_origin=(-1.0, 0.0), omega=4.0,
                lobes=[("floor", (0.0, 1.0), 0.25, (0.0, 0.0)),
                       ("wall", (-1.0, 0.0), 0.0625, (0.5, -0.25))],
                mus={"floor": mus[0], "wall": mus[1]})
    prob = _planar_scene(**spec).problem()
    assert prob.exactness == "exact" and prob.sticking == (0,)
    assert list(prob.mechanics["slip"]) == [0.0, 2.25]
    sols = ncopt.solve(prob)
    assert sols.complete
    expected = _planar_newton_euler(**spec, singular={(("stick", None), ("+", -mus[1]))})
    assert _solutions(sols) == expected and len(expected) >= 1
    # the one with the floor sticking has the wall open
    assert all(s.reactions[1] == 0 for s in sols if s.modes["floor"] == "stick")


def _reparametrised_disk(cubed, mu):
    """An eccentric disk on an incline (alpha = 0.3) rolling at 7 rad/s, its angle written
    theta = p (plain) or theta = p^3 (coordinate p, so omega = 3 p^2 p')."""
    P = ncopt.Parameters({"mu": mu, "g": G0}, nonnegative=["mu", "g"], loads=["g"])
    x, y, p, xd, yd, pd = (ca.SX.sym(s) for s in ("x", "y", "p", "xd", "yd", "pd"))
    q, qd = ca.vertcat(x, y, p), ca.vertcat(xd, yd, pd)
    th = p**3 if cubed else p
    rot = ca.vertcat(ca.horzcat(ca.cos(th), -ca.sin(th)), ca.horzcat(ca.sin(th), ca.cos(th)))
    com = ca.vertcat(x, y) + ca.mtimes(rot, ca.DM([0.05, -0.02]))
    vcom, w = ca.jtimes(com, q, qd), ca.jtimes(th, q, qd)
    n = (-math.sin(0.3), math.cos(0.3))
    v = -0.25 * 7.0 * np.array([n[1], -n[0]])
    p0, pd0 = (0.8, 7.0 / (3 * 0.8**2)) if cubed else (0.8**3, 7.0)
    return ncopt.Scene.from_mechanics(
        name="disk", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * 2.0 * ca.dot(vcom, vcom) + 0.5 * 0.04 * w**2,
        forces=-ca.gradient(2.0 * P["g"] * com[1], q),
        contacts=[ncopt.Contact.at("incline", point=(x, y), normal=n, mu=P["mu"], radius=0.25,
                                   rotation=th)],
        state={"q": [0, 0, p0], "qdot": [v[0], v[1], pd0]}).problem(), (p0, pd0)


@pytest.mark.parametrize("mu", [0.05, 0.3])
def test_an_angle_that_is_a_nonlinear_function_of_the_coordinates(mu):
    """The same body and instant (theta = 0.8^3, omega = 7) with theta = p^3: the rolling
    row is ``t^T dc/dq + r 3 p^2`` and its velocity term carries ``6 p p'^2``, so the
    modes, reactions and centre accelerations are those of the plain angle, and
    ``theta'' = 6 p p'^2 + 3 p^2 p''`` is the plain theta''."""
    (plain, _), (cubed, (p0, pd0)) = _reparametrised_disk(False, mu), _reparametrised_disk(True, mu)
    a, b = ncopt.solve(plain), ncopt.solve(cubed)
    assert a.complete and b.complete and a.count == b.count == 1
    assert a[0].modes == b[0].modes == {"incline": "slip" if mu < 0.1 else "stick"}
    assert math.isclose(a[0].reactions[0], b[0].reactions[0], rel_tol=1e-12)
    np.testing.assert_allclose(b[0].accelerations[:2], a[0].accelerations[:2], rtol=1e-11)
    assert math.isclose(6 * p0 * pd0**2 + 3 * p0**2 * b[0].accelerations[2],
                        a[0].accelerations[2], rel_tol=1e-11)


# -- the pushed rolling disk at its exact threshold --------------------------------------------
def _pushed_disk(r, omega=5.0, m=1.0):
    """A uniform disk on the floor, pushed at its centre by P, rolling at omega."""
    P = ncopt.Parameters({"mu": 0.3, "g": 1.0, "P": 3.0}, nonnegative=["mu", "g"],
                         loads=["g", "P"])
    x, y, th, xd, yd, thd = (ca.SX.sym(s) for s in ("x", "y", "th", "xd", "yd", "thd"))
    contact = ncopt.Contact.at("floor", point=(x, y), normal=(0, 1), mu=P["mu"], radius=r,
                               rotation=th)
    return ncopt.Scene.from_mechanics(
        name="pushed", parameters=P, coordinates=ca.vertcat(x, y, th),
        velocities=ca.vertcat(xd, yd, thd),
        kinetic_energy=0.5 * m * (xd**2 + yd**2) + 0.25 * m * r * r * thd**2,
        forces=ca.vertcat(P["P"], -m * P["g"], 0), contacts=[contact],
        state={"q": [0, 0, 0], "qdot": [-r * omega, 0, omega]})


@pytest.mark.parametrize("r", [0.25, 2.0**-500, 2.0**100, 1e-150])
def test_pushed_rolling_disk_is_decided_exactly_at_its_threshold(r):
    """m x'' = P + F, m y'' = N - m g, I theta'' = r F (I the Hessian entry of the kinetic
    energy, ``2 fl(0.25 m r r)``), rolling x'' + r theta'' = 0:
    F = -P / (1 + m r^2 / I), N = m g; it rolls iff |F| <= mu N.  With m = g = 1, P = 3 and
    I = m r^2 / 2 exactly (r a power of two) the threshold is mu = 1 exactly: stick at 1,
    slip one ulp below, stick one ulp above, whatever omega (no centripetal term).  For
    r = 1e-150, fl(r r) > r^2 (checked in rationals), so I > r^2 / 2 in the data and
    |F| > 1: at mu = 1 it slips -- the decision is the exact one for the data, not the
    rounded one.  Slipping: F = -mu N, theta'' = r F / I."""
    scene = _pushed_disk(r)
    inertia = Fraction(2) * Fraction(0.25 * 1.0 * r * r)
    F_stick = -3 / (1 + Fraction(r) ** 2 / inertia)
    for mu in (math.nextafter(1.0, 0), 1.0, math.nextafter(1.0, 2)):
        prob = scene.problem(mu=mu)
        assert prob.exactness == "exact" and prob.sticking == (0,)
        sols = ncopt.solve(prob)
        assert sols.complete and sols.count == 1
        (s,) = sols
        sticks = abs(F_stick) <= Fraction(mu)
        assert s.modes == {"floor": "stick" if sticks else "slip"}
        F = float(F_stick) if sticks else -mu
        assert s.reactions[0] == 1.0
        assert math.isclose(s.tangential_reactions[0], F, rel_tol=1e-15)
        np.testing.assert_allclose(s.accelerations, [3 + F, 0, r * F / float(inertia)],
                                   rtol=1e-14)
    assert (abs(F_stick) <= 1) == (r != 1e-150)


# -- power-of-two rescaling --------------------------------------------------------------------
@pytest.mark.parametrize("seed", [0, 2, 9])
def test_lengths_times_2_10_masses_times_2_minus_20_scale_forces_exactly(seed):
    """Lengths x L = 2^10, masses x M = 2^-20, time unchanged: g x L, inertias x M L^2,
    velocities x L (omega unchanged).  Every equation is homogeneous, so the modes are the
    same, reactions scale by M L = 2^-10 and linear accelerations by L, exactly (powers of
    two commute with rounding)."""
    spec = _floor_and_wall(seed)
    L, M = 2.0**10, 2.0**-20
    big = {**spec, "m": spec["m"] * M, "inertia": spec["inertia"] * M * L * L,
           "ecc": tuple(e * L for e in spec["ecc"]), "v_origin": spec["v_origin"] * L,
           "lobes": [(n, nrm, r * L, tuple(b * L for b in c)) for n, nrm, r, c in spec["lobes"]]}
    a = ncopt.solve(_planar_scene(**spec).problem())
    b = ncopt.solve(_planar_scene(**big, g=G0 * L).problem())
    assert a.complete and b.complete and a.count == b.count
    for sa, sb in zip(sorted(a, key=lambda s: tuple(s.reactions)),
                      sorted(b, key=lambda s: tuple(s.reactions)), strict=True):
        assert sa.modes == sb.modes
        np.testing.assert_array_equal(sb.reactions, sa.reactions * (M * L))
        np.testing.assert_allclose(sb.accelerations, sa.accelerations * [L, L, 1], rtol=1e-13)


# == in space: an eccentric ball in ZXZ Euler angles ===========================================
def _zxz(a, b, c):
    def rz(t):
        return ca.vertcat(ca.horzcat(ca.cos(t), -ca.sin(t), 0), ca.horzcat(ca.sin(t), ca.cos(t), 0),
                          ca.horzcat(0, 0, 1))

    rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(b), -ca.sin(b)),
                    ca.horzcat(0, ca.sin(b), ca.cos(b)))
    return ca.mtimes(rz(a), ca.mtimes(rx, rz(c)))


class _Ball:
    """q = (centre, ZXZ Euler angles); omega_body = vee(R^T R'), omega = R omega_body."""

    def __init__(self):
        self.q, self.qd = ca.SX.sym("q", 6), ca.SX.sym("qd", 6)
        self.R = _zxz(self.q[3], self.q[4], self.q[5])
        W = ca.mtimes(self.R.T, ca.reshape(ca.jtimes(ca.vec(self.R), self.q, self.qd), 3, 3))
        self.wb = ca.vertcat(W[2, 1], W[0, 2], W[1, 0])
        w = ca.mtimes(self.R, self.wb)
        self._E = ca.Function("E", [self.q], [ca.jacobian(w, self.qd)[:, 3:], self.R])

    def at(self, q0):
        E, R = self._E(q0)
        return np.array(E), np.array(R)


BALL = _Ball()
M_B, R_B = 1.3, 0.12


def _ball(e, inertia, n, q0, qd0, mu, kind="unilateral"):
    b = BALL
    P = ncopt.Parameters({"mu": mu, "g": G0}, nonnegative=["mu", "g"], loads=["g"])
    G = b.q[:3] + ca.mtimes(b.R, ca.DM(e))
    vG = ca.jtimes(G, b.q, b.qd)
    T = 0.5 * M_B * ca.dot(vG, vG) + 0.5 * ca.dot(b.wb, ca.mtimes(ca.DM(inertia), b.wb))
    c = ncopt.Contact.at("plane", point=b.q[:3], normal=tuple(n), mu=P["mu"], radius=R_B,
                         rotation=b.R, kind=kind)
    return ncopt.Scene.from_mechanics(
        name="ball", parameters=P, coordinates=b.q, velocities=b.qd, kinetic_energy=T,
        forces=-ca.gradient(M_B * P["g"] * G[2], b.q), contacts=[c],
        state={"q": list(q0), "qdot": list(qd0)})


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _ball_case(seed, sliding):
    rng = np.random.default_rng(seed)
    e = rng.uniform(-0.05, 0.05, 3)
    A = rng.normal(size=(3, 3))
    inertia = A @ A.T * 0.002 + 0.004 * np.eye(3)
    tilt = rng.uniform(0, 0.6)
    n = np.array([math.sin(tilt) * 0.8, math.sin(tilt) * 0.6, math.cos(tilt)])
    q0 = np.array([0, 0, 0, *rng.uniform(0.2, 1.2, 3)])
    w = rng.normal(size=3) * 10  # about the normal and about horizontal axes
    vc = -R_B * np.cross(n, w)  # rolling: v_c + w x (-r n) = 0
    if sliding:
        u = rng.normal(size=3)
        vc = vc + u - n * (n @ u)
    E, R = BALL.at(q0)
    qd0 = np.concatenate([vc, np.linalg.solve(E, w)])
    return dict(e=e, inertia=inertia, n=n, q0=q0, qd0=qd0, w=w, vc=vc, R=R)


def _ball_motion(case, f):
    """(c'', omega', slip acceleration c'' + r n x omega') for the force f at P = c - r n."""
    R, w, n = case["R"], case["w"], case["n"]
    Iw = R @ case["inertia"] @ R.T
    rho = R @ case["e"]  # G - c
    a_g = f / M_B + np.array([0, 0, -G0])
    alpha = np.linalg.solve(Iw, np.cross(-R_B * n - rho, f) - np.cross(w, Iw @ w))
    cdd = a_g + np.cross(alpha, -rho) + np.cross(w, np.cross(w, -rho))
    return cdd, alpha, cdd + R_B * np.cross(n, alpha)


def _rolling_force(case):
    """(N, f_t) of the ball that keeps rolling: n . c'' = 0 and the slip acceleration's
    tangential part zero, affine in the force f (columns by differences), solved."""
    n = case["n"]
    B = np.linalg.svd(n.reshape(1, 3))[2][1:]
    rows = []
    for k in range(3):
        f = np.zeros(3)
        f[k] = 1.0
        cdd, _, sa = _ball_motion(case, f)
        rows.append(np.concatenate([[n @ cdd], B @ sa]))
    cdd0, _, sa0 = _ball_motion(case, np.zeros(3))
    base = np.concatenate([[n @ cdd0], B @ sa0])
    f = np.linalg.solve(np.array(rows).T - base[:, None], -base)
    return f @ n, f - (f @ n) * n


@pytest.mark.parametrize("seed", [0, 1, 3, 5])
def test_eccentric_ball_rolling_and_spinning_sticks_as_newton_euler(seed):
    """Rolling: the unknowns f (3); n . c'' = 0 and the tangential part of the slip
    acceleration zero, linear in f: solved here.  With mu 1 % above |f_t| / N the ball
    keeps rolling with that f; 1 % below it cannot, and every solution ncopt gives is
    checked to satisfy Newton-Euler and Coulomb (open: N = 0, n.c'' >= 0; slip: f_t =
    -mu N d with the slip acceleration lambda d, lambda > 0)."""
    case = _ball_case(seed, sliding=False)
    n = case["n"]
    N, ft = _rolling_force(case)
    assert N > 0
    for factor in (1.01, 0.99):
        mu = factor * np.linalg.norm(ft) / N
        sols = ncopt.solve(_ball(case["e"], case["inertia"], n, case["q0"], case["qd0"], mu)
                           .problem())
        assert sols.complete and sols.count >= 1
        if factor > 1:
            (s,) = [s for s in sols if s.modes["plane"] == "stick"]
            assert math.isclose(s.reactions[0], N, rel_tol=1e-11)
        assert all(s.modes["plane"] != "stick" for s in sols) == (factor < 1)
        for s in sols:
            _check_ball_solution(case, s, mu)


def _check_ball_solution(case, s, mu, bilateral=False):
    n = case["n"]
    N = s.reactions[0]
    mode = s.modes["plane"]
    if mode == "sliding":
        vp = case["vc"] + R_B * np.cross(n, case["w"])
        vt = vp - n * (n @ vp)
        ft = -mu * abs(N) * vt / np.linalg.norm(vt)
    else:
        ft = np.zeros(3) if mode == "open" else np.asarray(s.friction["plane"])
    cdd, _, sa = _ball_motion(case, N * n + ft)
    np.testing.assert_allclose(s.accelerations[:3], cdd, rtol=1e-9, atol=1e-9)
    st = sa - n * (n @ sa)
    if mode == "open":
        assert N == 0 and n @ cdd >= -1e-9
        return
    assert abs(n @ cdd) < 1e-9 and (bilateral or N >= 0)
    if mode == "stick":
        assert np.linalg.norm(st) < 1e-9 and np.linalg.norm(ft) <= mu * abs(N) * (1 + 1e-12)
    elif mode == "slip":
        d = -ft / (mu * abs(N))
        lam = st @ d
        assert lam > 0 and np.allclose(st, lam * d, atol=1e-8)


@pytest.mark.parametrize("factor", [1.2, 0.8])
def test_eccentric_ball_rolling_in_a_bilateral_slot_is_pulled_as_newton_euler(factor):
    """Seed 4 spins fast enough that rolling needs a pull, N < 0 (a unilateral plane would
    let it go): in a bilateral slot with mu 20 % above |f_t| / |N| it sticks with that N;
    20 % below it slips, friction -mu |N| d against its slip acceleration lambda d."""
    case = _ball_case(4, sliding=False)
    N, ft = _rolling_force(case)
    assert N < 0
    mu = factor * np.linalg.norm(ft) / abs(N)
    sols = ncopt.solve(_ball(case["e"], case["inertia"], case["n"], case["q0"], case["qd0"],
                             mu, "bilateral").problem())
    assert sols.complete and sols.count == 1
    (s,) = sols
    assert s.modes == {"plane": "stick" if factor > 1 else "slip"}
    if factor > 1:
        assert math.isclose(s.reactions[0], N, rel_tol=1e-11)
    _check_ball_solution(case, s, mu, bilateral=True)


@pytest.mark.parametrize("seed", [0, 2, 4, 7])
@pytest.mark.parametrize("kind", ["unilateral", "bilateral"])
def test_eccentric_ball_sliding_and_spinning_is_newton_euler(seed, kind):
    """Sliding (the material point at c - r n slips): f = N n - mu |N| u, u the unit slip
    of v_c + omega x (-r n); gdd = n . c'' is affine in N: ncopt's c and G + H (N >= 0)
    equal Newton-Euler's at N = 0 and its slope, and each solution's accelerations too."""
    case = _ball_case(seed, sliding=True)
    n = case["n"]
    mu = 0.2 + 0.3 * seed
    vp = case["vc"] + R_B * np.cross(n, case["w"])
    u = (vp - n * (n @ vp)) / np.linalg.norm(vp - n * (n @ vp))
    c0 = n @ _ball_motion(case, np.zeros(3))[0]
    slope = n @ _ball_motion(case, n - mu * u)[0] - c0
    prob = _ball(case["e"], case["inertia"], n, case["q0"], case["qd0"], mu, kind).problem()
    assert math.isclose(prob.mechanics["slip"][0], np.linalg.norm(vp - n * (n @ vp)),
                        rel_tol=1e-12)
    assert math.isclose(prob.c[0], c0, rel_tol=1e-11, abs_tol=1e-11)
    assert math.isclose(prob.G[0, 0] + prob.H[0, 0], slope, rel_tol=1e-11)
    sols = ncopt.solve(prob)
    assert sols.complete
    for s in sols:
        if s.reactions[0] >= 0:
            _check_ball_solution(case, s, mu)
        else:  # bilateral, pulled: f = N n + mu |N| u ... = N (n + mu u)
            cdd, _, _ = _ball_motion(case, s.reactions[0] * (n + mu * u))
            np.testing.assert_allclose(s.accelerations[:3], cdd, rtol=1e-9, atol=1e-9)


# -- the circular cone at its boundary, decided exactly ---------------------------------------
_QZ, _QDZ = ca.SX.sym("q", 6), ca.SX.sym("qd", 6)


def _zyx(q):
    def rz(a):
        return ca.vertcat(ca.horzcat(ca.cos(a), -ca.sin(a), 0), ca.horzcat(ca.sin(a), ca.cos(a), 0),
                          ca.horzcat(0, 0, 1))

    ry = ca.vertcat(ca.horzcat(ca.cos(q[4]), 0, ca.sin(q[4])), ca.horzcat(0, 1, 0),
                    ca.horzcat(-ca.sin(q[4]), 0, ca.cos(q[4])))
    rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(q[5]), -ca.sin(q[5])),
                    ca.horzcat(0, ca.sin(q[5]), ca.cos(q[5])))
    return ca.mtimes(rz(q[3]), ca.mtimes(ry, rx))


def _pushed_ball(k, mu, w):
    """A ball (m = 1, r = 1/2, I = k m r^2 about its centre, ZYX angles at 0) on the floor,
    pushed by the force (3, 0, -4) at its centre, rolling with the angular velocity w."""
    q, qd = _QZ, _QDZ
    R = _zyx(q)
    W = ca.mtimes(R.T, ca.reshape(ca.jtimes(ca.vec(R), q, qd), 3, 3))
    wb = ca.vertcat(W[2, 1], W[0, 2], W[1, 0])
    E = np.array(ca.Function("E", [q], [ca.jacobian(ca.mtimes(R, wb), qd)[:, 3:]])(np.zeros(6)))
    P = ncopt.Parameters({"mu": mu, "s": 1.0}, nonnegative=["mu"], loads=["s"])
    vc = -0.5 * np.cross([0.0, 0.0, 1.0], w)
    return ncopt.Scene.from_mechanics(
        name="ball", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * ca.dot(qd[:3], qd[:3]) + 0.5 * k * 0.25 * ca.dot(wb, wb),
        forces=ca.vertcat(3 * P["s"], 0, -4 * P["s"], 0, 0, 0),
        contacts=[ncopt.Contact.at("floor", point=q[:3], normal=(0, 0, 1), mu=P["mu"],
                                   radius=0.5, rotation=R)],
        state={"q": [0] * 6, "qdot": list(np.concatenate([vc, np.linalg.solve(E, w)]))}).problem()


@pytest.mark.parametrize("k", [1.0, 0.375])
@pytest.mark.parametrize("w", [(0.0, 0.0, 0.0), (1.0, 2.0, 4.0)])
def test_pushed_ball_at_the_cone_boundary_is_decided_exactly(k, w):
    """Rolling (c'' + r n x omega' = 0 tangential, n = z): with I = k m r^2 isotropic
    (omega x I omega = 0), m x'' = 3 + F, I omega_y' = r F (lever -r z) and x'' = r
    omega_y' give F = -3 k / (1 + k), N = 4, so it rolls iff mu >= 3 k / (4 (1 + k)):
    3/8 for k = 1 (a float: on the cone's boundary it sticks), 9/44 for k = 3/8 (not a
    float: the floats on each side), whatever omega; the data are dyadic, so exact."""
    threshold = Fraction(3) * Fraction(k) / (4 * (1 + Fraction(k)))
    m0 = float(threshold)
    for mu in (math.nextafter(m0, 0), m0, math.nextafter(m0, 1)):
        sols = ncopt.solve(_pushed_ball(k, mu, np.array(w)))
        assert sols.complete and sols.count == 1
        (s,) = sols
        assert s.modes == {"floor": "stick" if Fraction(mu) >= threshold else "slip"}
        assert s.reactions[0] == 4.0


# == URDF: a round foot rolling and spinning ==================================================
URDF = Path(__file__).parent / "data" / "urdf" / "round_feet.urdf"
FOOT_MASS, FOOT_COM = 2.0, np.array([0.01, 0.015, -0.02])
FOOT_INERTIA = np.array([[0.012, 0.001, -0.0008], [0.001, 0.009, 0.0005],
                         [-0.0008, 0.0005, 0.011]])
FOOT_A, FOOT_R = np.array([0.12, -0.04, -0.09]), 0.05


def _feet_scene(feet, mus, q0, qd0):
    """round_feet.urdf's body in ZXZ angles with ``feet = {frame: (centre in body axes,
    radius, normal)}`` and friction parameters ``mu_<frame>`` (defaults ``mus``)."""
    P = ncopt.Parameters({**{f"mu_{k}": v for k, v in mus.items()}, "g": G0},
                         nonnegative=[f"mu_{k}" for k in mus] + ["g"], loads=["g"])
    bq = BALL
    G = bq.q[:3] + ca.mtimes(bq.R, ca.DM(FOOT_COM))
    vG = ca.jtimes(G, bq.q, bq.qd)
    return ncopt.Scene.from_mechanics(
        name="feet", parameters=P, coordinates=bq.q, velocities=bq.qd,
        kinetic_energy=0.5 * FOOT_MASS * ca.dot(vG, vG)
        + 0.5 * ca.dot(bq.wb, ca.mtimes(ca.DM(FOOT_INERTIA), bq.wb)),
        forces=-ca.gradient(FOOT_MASS * P["g"] * G[2], bq.q),
        contacts=[ncopt.Contact.at(k, point=bq.q[:3] + ca.mtimes(bq.R, ca.DM(c)),
                                   normal=tuple(n), mu=P[f"mu_{k}"], radius=r, rotation=bq.R)
                  for k, (c, r, n) in feet.items()],
        state={"q": list(q0), "qdot": list(qd0)})


@pytest.mark.parametrize("seed", [5, 8, 9])  # N > 0 at these (others lift off)
def test_urdf_round_foot_rolling_at_speed_equals_contact_at(seed):
    """round_feet.urdf's body (mass 2, centre of mass and inertia of its URDF) on foot_a
    only, rolling (v_c = r omega x n) while spinning about every axis: the circular-cone
    problem from Pinocchio (drift ``a_f + r n x alpha_f``) and from Contact.at in ZXZ
    Euler angles give the same solutions, stick with mu 20 % above Newton-Euler's
    |f_t| / N and slip 20 % below (Newton-Euler as in the ball test, with the foot's
    centre off the link origin)."""
    pytest.importorskip("pinocchio")
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed + 100)
    tilt = rng.uniform(0, 0.4)
    n = np.array([0.6 * math.sin(tilt), 0.8 * math.sin(tilt), math.cos(tilt)])
    q0 = np.array([0, 0, 0, *rng.uniform(0.2, 1.0, 3)])
    w = rng.normal(size=3) * 8
    E, R = BALL.at(q0)
    vc = FOOT_R * np.cross(w, n)
    vo = vc - np.cross(w, R @ FOOT_A)
    qd0 = np.concatenate([vo, np.linalg.solve(E, w)])
    # Newton-Euler, rolling: unknowns (a_G, alpha, f)
    Iw, d = R @ FOOT_INERTIA @ R.T, R @ (FOOT_A - FOOT_COM)  # d = centre - G
    A, b = np.zeros((9, 9)), np.zeros(9)
    A[0:3, 0:3], A[0:3, 6:9], b[0:3] = FOOT_MASS * np.eye(3), -np.eye(3), [0, 0, -FOOT_MASS * G0]
    A[3:6, 3:6], A[3:6, 6:9], b[3:6] = Iw, -_skew(d - FOOT_R * n), -np.cross(w, Iw @ w)
    cdd = np.zeros((3, 9))
    cdd[:, 0:3], cdd[:, 3:6] = np.eye(3), -_skew(d)
    c0 = np.cross(w, np.cross(w, d))
    slip_acc = cdd.copy()
    slip_acc[:, 3:6] += FOOT_R * _skew(n)
    B = np.linalg.svd(n.reshape(1, 3))[2][1:]
    A[6], b[6] = n @ cdd, -n @ c0
    A[7:9], b[7:9] = B @ slip_acc, -B @ c0
    f = np.linalg.solve(A, b)[6:9]
    N = f @ n
    assert N > 0
    ratio = np.linalg.norm(f - N * n) / N
    scene = _feet_scene({"foot_a": (FOOT_A, FOOT_R, n)}, {"foot_a": 0.5}, q0, qd0)
    urdf = ncopt.Scene.from_urdf(
        URDF, contacts=[ncopt.FrameContact("foot_a", normal=tuple(n), radius=FOOT_R)],
        q=np.concatenate([np.zeros(3), Rotation.from_matrix(R).as_quat()]),
        v=np.concatenate([R.T @ vo, R.T @ w]))
    for factor, mode in ((1.2, "stick"), (0.8, "slip")):
        mu = factor * ratio
        a, u = ncopt.solve(scene.problem(mu_foot_a=mu)), ncopt.solve(urdf.problem(mu_foot_a=mu))
        assert a.complete and u.complete and a.count == u.count == 1
        assert a[0].modes == u[0].modes == {"foot_a": mode}
        assert math.isclose(a[0].reactions[0], u[0].reactions[0], rel_tol=1e-10)
        if mode == "stick":
            assert math.isclose(a[0].reactions[0], N, rel_tol=1e-10)


# == bad angles =================================================================================
def _spinning_disk(rotation):
    P = ncopt.Parameters({"mu": 0.3, "g": G0}, nonnegative=["mu", "g"], loads=["g"])
    x, y, th, xd, yd, thd = (ca.SX.sym(s) for s in ("x", "y", "th", "xd", "yd", "thd"))
    contact = ncopt.Contact.at("floor", point=(x, y), normal=(0, 1), mu=P["mu"], radius=0.25,
                               rotation=rotation(th))
    return ncopt.Scene.from_mechanics(
        name="d", parameters=P, coordinates=ca.vertcat(x, y, th),
        velocities=ca.vertcat(xd, yd, thd),
        kinetic_energy=xd**2 + yd**2 + 0.0625 * thd**2, forces=ca.vertcat(0, -2 * P["g"], 0),
        contacts=[contact], state={"q": [0, 0, 0], "qdot": [0, 0, 5.0]}).problem()


@pytest.mark.parametrize("angle", [float("nan"), float("inf"), ca.SX(float("nan"))])
def test_a_non_finite_planar_angle_is_refused_naming_the_contact(angle):
    """A constant angle has the derivative 0: a NaN angle was taken as a body that does not
    turn, so this disk, spinning at 5 rad/s in place (its touching point slips at
    r omega = 1.25), was reported rolling (slip 0)."""
    with pytest.raises(ncopt.SceneError, match=r"contact 'floor': the rotation .* not finite"):
        _spinning_disk(lambda th: angle)


def test_a_planar_angle_outside_its_domain_at_the_instant_is_refused_naming_the_contact():
    """sqrt(th - 1) at th = 0: the angle and its derivative are NaN at the instant; the
    error names the contact and its rotation (it said only "T is not finite")."""
    with pytest.raises(ncopt.SceneError, match=r"contact 'floor': the rotation .* not finite"):
        _spinning_disk(lambda th: ca.sqrt(th - 1))
    # the angle of the other sign is a mirror body: the slip r omega changes sign
    assert _spinning_disk(lambda th: th).mechanics["slip"][0] == 1.25
    assert _spinning_disk(lambda th: -th).mechanics["slip"][0] == -1.25


def test_lengths_times_2_minus_30_keep_the_modes():
    """The same homogeneity as above with L = 2^-30, M = 2^40: the touching points slip at
    r L omega ~ 1e-10 .. 1e-8 m/s while omega is unchanged.  The former zero-slip
    threshold ``1e-9 max(1, max |qdot|)`` took both sliding contacts for rolling ones (a
    different problem answered with complete=True); the rule relative to the terms that
    make up each slip (``|slip_j| <= 1e-9 sum_i |T_ji qdot_i|``,
    :func:`ncopt.mechanics.instant.negligible`) is scale-free: both still slide."""
    spec = _floor_and_wall(0)
    L, M = 2.0**-30, 2.0**40
    small = {**spec, "m": spec["m"] * M, "inertia": spec["inertia"] * M * L * L,
             "ecc": tuple(e * L for e in spec["ecc"]), "v_origin": spec["v_origin"] * L,
             "lobes": [(n, nrm, r * L, tuple(b * L for b in c))
                       for n, nrm, r, c in spec["lobes"]]}
    a = _planar_scene(**spec).problem()
    b = _planar_scene(**small, g=G0 * L).problem()
    assert a.sticking == b.sticking == ()


FOOT_B, FOOT_B_R = np.array([-0.1, 0.08, 0.05]), 0.03


@pytest.mark.parametrize("seed", [3, 4])
def test_one_round_foot_rolling_one_sliding_at_speed_is_newton_euler(seed):
    """round_feet.urdf's body with foot_a rolling on the floor (its material point at rest:
    the circular cone) and foot_b sliding on a tilted plane n_b (gap rate 0): a velocity
    in the 2-dimensional null space of those 4 rows, spinning.  Every solution, from
    Contact.at (ZXZ angles) and from the URDF, satisfies Newton-Euler: with f_a = N_a n_a
    + F_a and f_b = N_b (n_b - mu_b u_b) (u_b the unit slip of foot_b's material point),
    the accelerations of the origin agree, each closed gap has n . c'' = 0, a sticking
    foot_a has zero tangential slip acceleration and |F_a| <= mu_a N_a, a slipping one
    F_a = -mu_a N_a d with its slip acceleration lambda d, lambda > 0."""
    pytest.importorskip("pinocchio")
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    na, nb = np.array([0.0, 0.0, 1.0]), np.array([-0.48, 0.6, 0.64])
    q0 = np.array([0, 0, 0, *rng.uniform(0.2, 1.0, 3)])
    E, R = BALL.at(q0)
    rows = np.zeros((4, 6))
    rows[0:3, 0:3], rows[0:3, 3:6] = np.eye(3), -_skew(R @ FOOT_A - FOOT_R * na)
    rows[3, 0:3], rows[3, 3:6] = nb, -nb @ _skew(R @ FOOT_B)
    x = np.linalg.svd(rows)[2][4:].T @ rng.normal(size=2) * 6
    vo, w = x[:3], x[3:]
    mus = {"foot_a": rng.uniform(0.2, 1.5), "foot_b": rng.uniform(0, 1.5)}
    feet = {"foot_a": (FOOT_A, FOOT_R, na), "foot_b": (FOOT_B, FOOT_B_R, nb)}
    scene = _feet_scene(feet, mus, q0, np.concatenate([vo, np.linalg.solve(E, w)]))
    urdf = ncopt.Scene.from_urdf(
        URDF, contacts=[ncopt.FrameContact(k, normal=tuple(n), radius=r, mu=mus[k])
                        for k, (_, r, n) in feet.items()],
        q=np.concatenate([np.zeros(3), Rotation.from_matrix(R).as_quat()]),
        v=np.concatenate([R.T @ vo, R.T @ w]))
    Iw, rho = R @ FOOT_INERTIA @ R.T, R @ FOOT_COM
    vb = vo + np.cross(w, R @ FOOT_B - FOOT_B_R * nb)
    ub = (vb - nb * (nb @ vb)) / np.linalg.norm(vb - nb * (nb @ vb))
    by_urdf = ncopt.solve(urdf.problem())
    sols = ncopt.solve(scene.problem())
    assert sols.complete and by_urdf.complete and sols.count == by_urdf.count >= 1
    for s, u in zip(sorted(sols, key=lambda s: tuple(s.reactions)),
                    sorted(by_urdf, key=lambda s: tuple(s.reactions)), strict=True):
        assert s.modes == u.modes  # (URDF accelerations are Pinocchio's local ones)
        np.testing.assert_allclose(u.reactions, s.reactions, rtol=1e-9, atol=1e-9)
    for s in sols:
        Na, Nb = s.reactions
        Fa = np.zeros(3) if s.modes["foot_a"] == "open" else np.asarray(s.friction["foot_a"])
        fa, fb = Na * na + Fa, Nb * (nb - mus["foot_b"] * ub)
        a_g = (fa + fb) / FOOT_MASS + np.array([0, 0, -G0])
        alpha = np.linalg.solve(Iw, np.cross(R @ FOOT_A - FOOT_R * na - rho, fa)
                                + np.cross(R @ FOOT_B - FOOT_B_R * nb - rho, fb)
                                - np.cross(w, Iw @ w))

        def acc(X, a_g=a_g, alpha=alpha):
            return a_g + np.cross(alpha, X - rho) + np.cross(w, np.cross(w, X - rho))

        np.testing.assert_allclose(s.accelerations[:3], acc(np.zeros(3)), atol=1e-8)
        ca_, cb = acc(R @ FOOT_A), acc(R @ FOOT_B)
        for mode, n, cdd, N in ((s.modes["foot_a"], na, ca_, Na),
                                (s.modes["foot_b"], nb, cb, Nb)):
            assert (n @ cdd >= -1e-9 and N == 0) if mode == "open" else abs(n @ cdd) < 1e-8
        slip = ca_ + FOOT_R * np.cross(na, alpha)
        st = slip - na * (na @ slip)
        if s.modes["foot_a"] == "stick":
            assert np.linalg.norm(st) < 1e-8
            assert np.linalg.norm(Fa) <= mus["foot_a"] * Na * (1 + 1e-12)
        elif s.modes["foot_a"] == "slip":
            d = -Fa / (mus["foot_a"] * Na)
            assert st @ d > 0 and np.allclose(st, (st @ d) * d, atol=1e-8)


def test_a_complex_rotation_matrix_is_refused_naming_the_contact():
    """np.asarray(R, dtype=float) dropped the imaginary part of ``I + 1e-3 j`` with a
    ComplexWarning and took the identity."""
    x, y, z = (ca.SX.sym(s) for s in "xyz")
    with pytest.raises(ncopt.SceneError, match=r"contact 'b': rotation must be a real"):
        ncopt.Contact.at("b", point=(x, y, z), normal=(0, 0, 1), radius=0.1,
                         rotation=np.eye(3) + 1e-3j)
