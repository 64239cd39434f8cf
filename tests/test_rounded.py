"""Rounded bodies (issue 17): ``Contact.at(radius=, rotation=)`` and ``FrameContact(radius=)``
against Newton-Euler derivations written here, in the plane and in space, at several
angular velocities.

Conventions.  A plane with the outward unit normal n; a rounded body touches it with a
circle (planar) or a sphere (in space) of radius r about its body-fixed centre c, at
``P = c - r n``.  The reactions act at P: ``N n + F`` (F tangential).  Its material point
there moves with ``v_P = c' + omega x (-r n)``; the slip is the tangential part of v_P.
The gap is ``n . c - r`` (minus the plane's offset), so its second derivative is
``n . c''``: the acceleration of the centre, never that of the material point P (whose
centripetal part ``r omega^2`` along n would make a fast disk "open").

Newton-Euler for a rigid body of mass m, centre of mass G, inertia I_G (world axes),
applied gravity ``m g_vec``:  ``m a_G = sum F_j + m g_vec``,
``I_G alpha = sum (P_j - G) x F_j - omega x I_G omega``, and the centre's acceleration
``c'' = a_G + alpha x (c - G) + omega x (omega x (c - G))``.
"""

from __future__ import annotations

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import rigid_body as rb

import ncopt

G0 = 9.81
COMPLETE = ("enumerate", "milp")
ONE = ("lemke",)


def _only(sols):
    assert sols.count == 1, sols.summary()
    return sols[0]


# == planar: a disk on an incline ===========================================================
# The incline at angle a: n = (-sin a, cos a), t = (n_y, -n_x) = (cos a, sin a) (uphill).
# The disk: centre c = (x, y), angle th (counter-clockwise), radius r, mass m, inertia
# I about its centre of mass G = c + R(th) e (e = 0: uniform).  The slip of the touching
# material point is s = t . c' + r omega (omega x (-r n) = r omega t since
# k x n = (-n_y, n_x) = -t); the state has omega and s given, c' = (s - r omega) t.
#
# Uniform disk (e = 0, I = m r^2 / 2), by hand:
#   along n:  m n.c'' = N - m g cos a, and n.c'' = 0  =>  N = m g cos a, for every omega;
#   along t:  m t.c'' = F - m g sin a;   about c:  I th'' = (-r n) x (F t) = r F
#   (2D cross: (-r n) x t = -r (n_x t_y - n_y t_x) = -r (-1) = r).
#   Rolling (s' = t.c'' + r th'' = 0): F/m - g sin a + r^2 F / I = 0
#       =>  F = m g sin a / (1 + m r^2 / I) = m g sin a / 3,
#           t.c'' = -(2/3) g sin a,  th'' = (2/3) g sin a / r,
#       allowed iff |F| <= mu N, i.e. mu >= tan(a) / 3.
#   Otherwise it slips down (s' < 0) with F = +mu N:
#       t.c'' = -g (sin a - mu cos a),  th'' = r F / I = 2 mu g cos a / r,
#       and s' = g (3 mu cos a - sin a) < 0 exactly when mu < tan(a) / 3 (consistent).
#   Sliding (s != 0): F = -mu N sign(s):  t.c'' = -g sin a - mu g cos a sign(s),
#       th'' = -2 mu g cos a sign(s) / r.  In contact space: J = n^T [I2 0] (the centre),
#       T = [t^T, r], C = diag(m, m, I), so G = 1/m, H = -mu sign(s) n.t / m = 0 and
#       c = -g cos a: no paradox, and N = m g cos a.
M_DISK, R_DISK = 2.0, 0.25
ECC = (0.06, -0.03)  # the eccentric disk's centre of mass, in body axes from the centre
I_ECC = 0.04


def _disk(form="rounded", ecc=(0.0, 0.0), inertia=None, theta0=0.0):
    """The disk as a CasADi scene (Lagrange), with parameters alpha, mu, omega, slip, g."""
    m, r = M_DISK, R_DISK
    inertia = 0.5 * m * r**2 if inertia is None else inertia
    P = ncopt.Parameters({"alpha": 0.4, "mu": 0.5, "omega": 0.0, "slip": 0.0, "g": G0},
                         nonnegative=["mu", "g"], loads=["g"])
    a = P["alpha"]
    x, y, th, xd, yd, thd = (ca.SX.sym(s) for s in ("x", "y", "th", "xd", "yd", "thd"))
    n = ca.vertcat(-ca.sin(a), ca.cos(a))
    t = ca.vertcat(ca.cos(a), ca.sin(a))
    c = ca.vertcat(x, y)
    rot = ca.vertcat(ca.horzcat(ca.cos(th), -ca.sin(th)), ca.horzcat(ca.sin(th), ca.cos(th)))
    com = c + ca.mtimes(rot, ca.DM(ecc))
    vcom = ca.jtimes(com, ca.vertcat(x, y, th), ca.vertcat(xd, yd, thd))
    if form == "rounded":
        contact = ncopt.Contact.at("incline", point=c, normal=n, mu=P["mu"], radius=r,
                                   rotation=th)
    else:  # the material point that touches at the instant, given as a vertex
        body = ca.mtimes(ca.substitute(rot, th, theta0).T, -r * n)
        contact = ncopt.Contact.at("incline", point=c + ca.mtimes(rot, body), normal=n,
                                   mu=P["mu"])
    speed = P["slip"] - r * P["omega"]
    return ncopt.Scene.from_mechanics(
        name="disk", parameters=P, coordinates=ca.vertcat(x, y, th),
        velocities=ca.vertcat(xd, yd, thd),
        kinetic_energy=0.5 * m * ca.dot(vcom, vcom) + 0.5 * inertia * thd**2,
        forces=-ca.gradient(m * P["g"] * com[1], ca.vertcat(x, y, th)), contacts=[contact],
        state={"q": [0, 0, theta0], "qdot": [speed * t[0], speed * t[1], P["omega"]]})


@pytest.fixture(scope="module")
def disk():
    return _disk()


@pytest.fixture(scope="module", params=[0.7, 2.3])
def eccentric(request):
    """The eccentric disk at two instants: theta0 = 2.3 puts its centre of mass nearly
    straight above the centre (along n), so that spinning fast lifts it off."""
    return _disk(ecc=ECC, inertia=I_ECC, theta0=request.param), request.param


def _uniform_closed_form(alpha, mu, slip, g=G0, m=M_DISK, r=R_DISK):
    """(mode, N, F, t.c'', th'') of the uniform disk, derived above."""
    N = m * g * math.cos(alpha)
    if slip != 0:
        sg = math.copysign(1.0, slip)
        return ("sliding", N, -mu * N * sg, -g * math.sin(alpha) - mu * g * math.cos(alpha) * sg,
                -2 * mu * g * math.cos(alpha) * sg / r)
    F = m * g * math.sin(alpha) / 3
    if F <= mu * N:
        return "stick", N, F, -2 / 3 * g * math.sin(alpha), 2 / 3 * g * math.sin(alpha) / r
    return ("slip", N, mu * N, -g * (math.sin(alpha) - mu * math.cos(alpha)),
            2 * mu * g * math.cos(alpha) / r)


def _check_uniform(s, alpha, mu, slip, omega_ok=True):
    mode, N, F, at, thdd = _uniform_closed_form(alpha, mu, slip)
    t = np.array([math.cos(alpha), math.sin(alpha)])
    assert s.modes == {"incline": mode}
    assert math.isclose(s.reactions[0], N, rel_tol=1e-12)
    if mode != "sliding":
        assert math.isclose(s.tangential_reactions[0], F, rel_tol=1e-12)
    np.testing.assert_allclose(s.accelerations[:2], at * t, rtol=1e-12, atol=1e-12)
    assert math.isclose(s.accelerations[2], thdd, rel_tol=1e-12)


@pytest.mark.parametrize("method", COMPLETE + ONE)
@pytest.mark.parametrize("omega", [0.0, 4.0, -30.0, 200.0])
@pytest.mark.parametrize("rel", [-0.1, -1e-6, 1e-6, 0.1])
def test_rolling_disk_sticks_iff_mu_at_least_tan_alpha_over_three(disk, method, omega, rel):
    # Rolling (slip 0) at angular speed omega: r omega^2 = 0 ... 10^4 g cos a, and the
    # disk never opens: N = m g cos a for every omega; it rolls iff mu >= tan(a) / 3.
    alpha = 0.4
    mu = math.tan(alpha) / 3 * (1 + rel)
    prob = disk.problem(alpha=alpha, mu=mu, omega=omega)
    assert prob.sticking == (0,)
    sols = ncopt.solve(prob, method=method)
    assert sols.complete == (method in COMPLETE)
    s = _only(sols)
    assert s.modes["incline"] == ("stick" if rel > 0 else "slip")
    _check_uniform(s, alpha, mu, 0.0)


@pytest.mark.parametrize("omega", [0.0, 3.0, -12.0, 150.0])
@pytest.mark.parametrize("slip", [0.7, -0.7])
def test_sliding_disk_is_newton_euler_at_every_angular_velocity(disk, omega, slip):
    alpha, mu = 0.4, 0.35
    prob = disk.problem(alpha=alpha, mu=mu, omega=omega, slip=slip)
    assert prob.sticking == ()
    assert math.isclose(prob.mechanics["slip"][0], slip, rel_tol=1e-12)
    # the contact-space form derived above: G = 1/m, H = 0, c = -g cos a
    np.testing.assert_allclose(prob.G, [[1 / M_DISK]], rtol=1e-14)
    np.testing.assert_allclose(prob.H, [[0.0]], atol=1e-14)
    np.testing.assert_allclose(prob.c, [-G0 * math.cos(alpha)], rtol=1e-14)
    # the friction row is that of the material point: T = [t^T, r]
    t = [math.cos(alpha), math.sin(alpha)]
    np.testing.assert_allclose(prob.mechanics["T"], [[*t, R_DISK]], rtol=1e-14)
    sols = ncopt.solve(prob)
    assert sols.complete
    _check_uniform(_only(sols), alpha, mu, slip)


@pytest.mark.parametrize("omega", [0.0, 5.0, 20.0])
def test_the_material_point_as_a_vertex_is_a_corner_not_a_disk(omega):
    # The report, which is right for a corner: the material point that touches,
    # given as a vertex, has the centripetal acceleration r omega^2 along n, so
    # c = -g cos a + r omega^2 and, rolling, N = m (g cos a - r omega^2); it opens for
    # r omega^2 > g cos a.  The rounded body gives m g cos a at every omega.
    alpha = 0.4
    corner = _disk(form="vertex").problem(alpha=alpha, omega=omega)
    rounded = _disk().problem(alpha=alpha, omega=omega)
    gc = G0 * math.cos(alpha)
    assert math.isclose(corner.c[0], -gc + R_DISK * omega**2, rel_tol=1e-12, abs_tol=1e-12)
    assert math.isclose(rounded.c[0], -gc, rel_tol=1e-14)
    np.testing.assert_allclose(corner.G, rounded.G, rtol=1e-14)  # the same point, at rest
    (s,) = ncopt.solve(corner)
    if R_DISK * omega**2 > gc:
        assert s.modes == {"incline": "open"} and s.reactions[0] == 0
    else:
        assert math.isclose(s.reactions[0], M_DISK * (gc - R_DISK * omega**2), rel_tol=1e-12)
    (s,) = ncopt.solve(rounded)
    assert math.isclose(s.reactions[0], M_DISK * gc, rel_tol=1e-12)


# -- the eccentric disk: Newton-Euler solved numerically ---------------------------------
def _cross2(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _eccentric_newton_euler(alpha, mu, omega, slip, g=G0, theta0=0.7):
    """Every solution (mode, N, F, qdd) of the eccentric disk by Newton-Euler.

    rho = G - c = R(th) e, d = P - G = -r n - rho; k x v = (-v_y, v_x);
    m a_G = N n + F t + m g_vec,  I alpha = d x (N n + F t),
    c'' = a_G - alpha k x rho + omega^2 rho;  contact: n.c'' = 0 (N >= 0), or open
    (N = F = 0, n.c'' >= 0).  Rolling (slip 0): t.c'' + r alpha = 0 with |F| <= mu N
    ("stick"), or F = -mu N sign(s') with s' = t.c'' + r alpha ("slip"); sliding:
    F = -mu N sign(slip).
    """
    m, r, inertia = M_DISK, R_DISK, I_ECC
    n = np.array([-math.sin(alpha), math.cos(alpha)])
    t = np.array([math.cos(alpha), math.sin(alpha)])
    rot = np.array([[math.cos(theta0), -math.sin(theta0)], [math.sin(theta0), math.cos(theta0)]])
    rho = rot @ np.array(ECC)
    d = -r * n - rho
    krho = np.array([-rho[1], rho[0]])
    gvec = np.array([0.0, -g])

    def centre(aG, al):
        return aG - al * krho + omega**2 * rho

    out = []
    # open: no force
    cdd = centre(gvec, 0.0)
    if n @ cdd >= 0:
        out.append(("open", 0.0, 0.0, np.array([*cdd, 0.0])))
    # N and F unknown with two kinematic rows (stick), or F = f N with one row
    rows = {"stick": None} if slip == 0 else {}
    if slip == 0:
        rows.update({"slip+": mu, "slip-": -mu})  # F = +mu N (slipping down), -mu N (up)
    else:
        rows["sliding"] = -mu * math.copysign(1.0, slip)
    for mode, f in rows.items():
        if f is None:  # z = (aGx, aGy, alpha, N, F)
            A = np.zeros((5, 5))
            b = np.zeros(5)
            A[0:2, 0:2] = m * np.eye(2)
            A[0:2, 3], A[0:2, 4] = -n, -t
            b[0:2] = m * gvec
            A[2, 2], A[2, 3], A[2, 4] = inertia, -_cross2(d, n), -_cross2(d, t)
            A[3, 0:2], A[3, 2], b[3] = n, -n @ krho, -omega**2 * (n @ rho)
            A[4, 0:2], A[4, 2], b[4] = t, -t @ krho + r, -omega**2 * (t @ rho)
            z = np.linalg.solve(A, b)
            N, F = z[3], z[4]
            ok = N >= 0 and abs(F) <= mu * N
        else:  # z = (aGx, aGy, alpha, N), F = f N
            u = n + f * t
            A = np.zeros((4, 4))
            b = np.zeros(4)
            A[0:2, 0:2] = m * np.eye(2)
            A[0:2, 3] = -u
            b[0:2] = m * gvec
            A[2, 2], A[2, 3] = inertia, -_cross2(d, u)
            A[3, 0:2], A[3, 2], b[3] = n, -n @ krho, -omega**2 * (n @ rho)
            z = np.linalg.solve(A, b)
            N, F = z[3], f * z[3]
            cdd = centre(z[:2], z[2])
            sdot = t @ cdd + r * z[2]
            ok = N >= 0 and (slip != 0 or (N > 0 and math.copysign(1.0, sdot) == -math.copysign(
                1.0, f) and sdot != 0))
        if ok:
            cdd = centre(z[:2], z[2])
            out.append((mode.rstrip("+-"), N, F, np.array([*cdd, z[2]])))
    return out


@pytest.mark.parametrize("omega", [0.0, 2.0, -6.0, 9.0, 20.0])
@pytest.mark.parametrize("mu", [0.05, 0.2, 0.9])
@pytest.mark.parametrize("slip", [0.0, 0.5, -0.5])
def test_eccentric_disk_rolling_and_sliding_is_newton_euler(eccentric, omega, mu, slip):
    # Its centre of mass turns about the centre, so here N depends on omega (as it
    # truly does: at theta0 = 2.3 and omega = 20 the wheel hops, N = 0); every solution,
    # its mode, reactions and accelerations match.
    scene, theta0 = eccentric
    alpha = 0.3
    expected = _eccentric_newton_euler(alpha, mu, omega, slip, theta0=theta0)
    if theta0 == 2.3 and omega == 20.0:
        assert [e[0] for e in expected] == ["open"]
    sols = ncopt.solve(scene.problem(alpha=alpha, mu=mu, omega=omega, slip=slip))
    assert sols.complete and sols.count == len(expected) >= 1
    got = sorted(sols, key=lambda s: s.reactions[0])
    for s, (mode, N, F, qdd) in zip(got, sorted(expected, key=lambda e: e[1]), strict=True):
        assert s.modes == {"incline": mode if slip == 0 or mode == "open" else "sliding"}
        assert math.isclose(s.reactions[0], N, rel_tol=1e-10, abs_tol=1e-12)
        if slip == 0 and mode != "open":
            assert math.isclose(s.tangential_reactions[0], F, rel_tol=1e-10, abs_tol=1e-12)
        np.testing.assert_allclose(s.accelerations, qdd, rtol=1e-10, atol=1e-10)
    # the rolling state's normal force does change with omega
    if slip == 0 and omega == 9.0:
        rest = _eccentric_newton_euler(alpha, mu, 0.0, 0.0, theta0=theta0)
        assert abs(expected[-1][1] - rest[-1][1]) > 0.1


# == in space: a ball, and a body with two round feet ========================================
def _rotation(yaw, pitch, roll):
    return rb.rotation(ca, yaw, pitch, roll)


class Body:
    """A rigid body in ZYX Euler angles: q = (link origin, yaw, pitch, roll)."""

    def __init__(self):
        self.q = ca.SX.sym("q", 6)
        self.qd = ca.SX.sym("qd", 6)
        self.R = _rotation(self.q[3], self.q[4], self.q[5])
        Rdot = ca.reshape(ca.jtimes(ca.vec(self.R), self.q, self.qd), 3, 3)
        W = ca.mtimes(self.R.T, Rdot)
        self.omega_body = ca.vertcat(W[2, 1], W[0, 2], W[1, 0])
        self.omega = ca.mtimes(self.R, self.omega_body)
        qdd = ca.SX.sym("qdd", 6)
        alpha = ca.mtimes(ca.jacobian(self.omega, self.qd), qdd) + ca.jtimes(
            self.omega, self.q, self.qd)
        self._num = ca.Function("body", [self.q, self.qd, qdd],
                                [self.R, self.omega, self.omega_body, alpha])

    def at(self, q0, qd0, qdd=None):
        """R, omega (world), omega (body) and alpha (world) at the instant."""
        qdd = np.zeros(6) if qdd is None else qdd
        R, w, wb, al = (np.array(x, dtype=float) for x in self._num(q0, qd0, qdd))
        return R, w.reshape(-1), wb.reshape(-1), al.reshape(-1)

    def euler_rates(self, q0, omega):
        E = np.array(ca.Function("E", [self.q], [ca.jacobian(self.omega, self.qd)[:, 3:]])(q0))
        return np.linalg.solve(E, omega)


BODY = Body()
ANGLES = (0.3, -0.25, 0.4)


def _rigid_scene(feet, *, mass, com, inertia, q0, qd0, mu):
    """The body as a CasADi scene: feet = {name: (centre in body axes, radius, normal)}."""
    b = BODY
    P = ncopt.Parameters({**{f"mu_{n}": mu[n] for n in feet}, "g": G0},
                         nonnegative=[f"mu_{n}" for n in feet] + ["g"], loads=["g"])
    cg = b.q[:3] + ca.mtimes(b.R, ca.DM(com))
    vg = ca.jtimes(cg, b.q, b.qd)
    T = 0.5 * mass * ca.dot(vg, vg) + 0.5 * ca.dot(b.omega_body,
                                                    ca.mtimes(ca.DM(inertia), b.omega_body))
    contacts = [ncopt.Contact.at(n, point=b.q[:3] + ca.mtimes(b.R, ca.DM(c)), normal=nrm,
                                 mu=P[f"mu_{n}"], radius=r, rotation=b.R)
                for n, (c, r, nrm) in feet.items()]
    return ncopt.Scene.from_mechanics(
        name="rigid", parameters=P, coordinates=b.q, velocities=b.qd, kinetic_energy=T,
        forces=-ca.gradient(mass * P["g"] * cg[2], b.q), contacts=contacts,
        state={"q": list(q0), "qdot": list(qd0)})


def _newton_euler(feet, *, mass, com, inertia, q0, qd0, mu, g=G0):
    """G, H, c of gdd = G N + H|N| + c, by Newton-Euler (module docstring), and the map
    from N to (a_G, alpha) for checking solutions.

    rho_j = c_j - G, r_j = P_j - G = rho_j - r n_j, u_j the unit slip of the material
    point (v_G + omega x r_j, tangential part), F_j = N_j (n_j - mu_j u_j):
    gdd_i = n_i . (a_G + alpha x rho_i + omega x (omega x rho_i)).
    """
    R, w, _, _ = BODY.at(q0, qd0)
    Iw = R @ np.asarray(inertia) @ R.T
    xg = q0[:3] + R @ com
    vg = qd0[:3] + np.cross(w, R @ com)
    names = list(feet)
    nrm = [np.array(feet[n][2], dtype=float) for n in names]
    rho = [q0[:3] + R @ np.array(feet[n][0]) - xg for n in names]
    lever = [rh - feet[n][1] * nj for rh, n, nj in zip(rho, names, nrm, strict=True)]
    u = []
    for lj, nj in zip(lever, nrm, strict=True):
        vp = vg + np.cross(w, lj)
        vt = vp - nj * (nj @ vp)
        u.append(vt / np.linalg.norm(vt))
    gvec = np.array([0.0, 0.0, -g])

    def motion(N):
        F = [N[j] * (nrm[j] - mu[names[j]] * u[j]) for j in range(len(names))]
        aG = gvec + sum(F) / mass
        alpha = np.linalg.solve(Iw, sum(np.cross(lever[j], F[j]) for j in range(len(names)))
                                - np.cross(w, Iw @ w))
        return aG, alpha

    def gdd(N):
        aG, alpha = motion(N)
        return np.array([nrm[i] @ (aG + np.cross(alpha, rho[i])
                                   + np.cross(w, np.cross(w, rho[i]))) for i in range(len(names))])

    k = len(names)
    c = gdd(np.zeros(k))
    cols = []
    for j in range(k):
        e = np.zeros(k)
        e[j] = 1.0
        cols.append(gdd(e) - c)
    GH = np.array(cols).T  # N >= 0 in these checks: gdd = (G + H) N + c
    frictionless = {n: 0.0 for n in names}
    if any(mu.values()):
        G, _, _, _ = _newton_euler(feet, mass=mass, com=com, inertia=inertia, q0=q0, qd0=qd0,
                                   mu=frictionless, g=g)
    else:
        G = GH
    return G, GH - G, c, motion


# -- a uniform ball, spinning and sliding -------------------------------------------------
M_BALL, R_BALL = 1.5, 0.11
TILT = 0.35  # the plane's normal n = (sin b, 0, cos b)


def _ball(v_centre, omega, mu=0.4):
    n = np.array([math.sin(TILT), 0.0, math.cos(TILT)])
    q0 = np.array([0.0, 0.0, 0.0, *ANGLES])
    qd0 = np.concatenate([v_centre, BODY.euler_rates(q0, omega)])
    feet = {"plane": ((0.0, 0.0, 0.0), R_BALL, tuple(n))}
    spec = dict(mass=M_BALL, com=np.zeros(3), inertia=0.4 * M_BALL * R_BALL**2 * np.eye(3),
                q0=q0, qd0=qd0, mu={"plane": mu})
    return _rigid_scene(feet, **spec), n, spec, feet


@pytest.mark.parametrize("spin", [0.0, 1.0, 40.0, -300.0])
@pytest.mark.parametrize("roll", [0.0, 25.0, -80.0])
def test_ball_spinning_and_sliding_on_a_tilted_plane(spin, roll):
    # Uniform ball (I = 2/5 m r^2 about its centre, omega x I omega = 0) on the plane with
    # normal n, gravity -g e_z, sliding with the centre velocity v_c (n . v_c = 0) and the
    # spin omega = spin n + roll e (e tangential, across v_c): the touching point slips
    # with v = v_c + r n x omega (tangential), u = v / |v|, F = -mu N u at P = c - r n.
    #   n:  m n.c'' = N - m g cos b = 0          =>  N = m g cos b for every omega;
    #   t:  m c''_t = -mu N u + m g_t,  g_t = g_vec - n (n . g_vec);
    #   I omega' = (-r n) x (-mu N u) = mu N r (n x u)  =>  omega' = 5 mu N / (2 m r) n x u.
    # In contact space G = 1/m, H = 0 (the lever -r n is parallel to n: no moment from N,
    # and u is tangential), c = -g cos b.  A vertex at P would add r |omega_t|^2 to c.
    mu = 0.4
    n = np.array([math.sin(TILT), 0.0, math.cos(TILT)])
    e1 = np.array([math.cos(TILT), 0.0, -math.sin(TILT)])
    e2 = np.cross(n, e1)
    v_c = 0.8 * e1 + 0.3 * e2
    omega = spin * n + roll * e2
    scene, n, spec, _ = _ball(v_c, omega, mu)
    prob = scene.problem()
    v = v_c + R_BALL * np.cross(n, omega)
    assert math.isclose(prob.mechanics["slip"][0], np.linalg.norm(v), rel_tol=1e-12)
    np.testing.assert_allclose(prob.G, [[1 / M_BALL]], rtol=1e-12)
    np.testing.assert_allclose(prob.H, [[0.0]], atol=1e-12)
    np.testing.assert_allclose(prob.c, [-G0 * math.cos(TILT)], rtol=1e-12, atol=1e-12)
    s = _only(ncopt.solve(prob))
    N = M_BALL * G0 * math.cos(TILT)
    assert s.modes == {"plane": "sliding"}
    assert math.isclose(s.reactions[0], N, rel_tol=1e-12)
    u = v / np.linalg.norm(v)
    gvec = np.array([0.0, 0.0, -G0])
    np.testing.assert_allclose(s.accelerations[:3], gvec - n * (n @ gvec) - mu * N * u / M_BALL,
                               rtol=1e-11, atol=1e-11)
    _, _, _, alpha = BODY.at(spec["q0"], spec["qd0"], s.accelerations)
    np.testing.assert_allclose(alpha, 5 * mu * N / (2 * M_BALL * R_BALL) * np.cross(n, u),
                               rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("mu_factor", [1.3, 0.7])
def test_ball_rolling_on_a_tilted_plane_keeps_rolling_iff_mu_is_above_two_sevenths_tan(mu_factor):
    # The touching point does not slip (v_c = -r n x omega): the circular cone.  The rolling
    # condition is d/dt (v_c + r n x omega) = c'' + r n x omega' = 0 (n fixed); with Newton
    # m c'' = N n + T + m g_vec and Euler I omega' = (-r n) x T (I = 2/5 m r^2, omega x I
    # omega = 0), whatever omega:
    #   stick: c''_t = 5/7 g_t, T = -2/7 m g_t, N = m g cos b: |T| <= mu N iff
    #          mu >= 2/7 tan b (g_t = g_vec - n (n . g_vec), |g_t| = g sin b);
    #   slip along d: T = -mu N d, a_t = g_t - mu g cos b d - 5/2 mu g cos b d
    #          = g_t - 7/2 mu g cos b d, so d = g_t/|g_t| and s = g sin b - 7/2 mu g cos b
    #          > 0 iff mu < 2/7 tan b; then c''_t = g_t - mu g cos b d.
    n = np.array([math.sin(TILT), 0.0, math.cos(TILT)])
    omega = np.array([0.0, 7.0, 0.0]) + 3.0 * n  # rolling and spinning
    v_c = -R_BALL * np.cross(n, omega)
    mu = mu_factor * 2 / 7 * math.tan(TILT)
    scene, *_ = _ball(v_c, omega, mu)
    prob = scene.problem()
    assert ncopt.as_problem(prob).cone is prob
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count == 1
    s = sols[0]
    gvec = np.array([0.0, 0.0, -G0])
    g_t = gvec - n * (n @ gvec)
    N = M_BALL * G0 * math.cos(TILT)
    assert math.isclose(s.reactions[0], N, rel_tol=1e-9)
    if mu_factor > 1:
        assert s.modes == {"plane": "stick"} and s.slip_directions == {}
        np.testing.assert_allclose(s.accelerations[:3], 5 / 7 * g_t, atol=1e-9)
        np.testing.assert_allclose(s.friction["plane"], -2 / 7 * M_BALL * g_t, atol=1e-9)
    else:
        d = g_t / np.linalg.norm(g_t)
        assert s.modes == {"plane": "slip"}
        np.testing.assert_allclose(s.slip_directions["plane"], d, atol=1e-9)
        np.testing.assert_allclose(s.accelerations[:3], g_t - mu * G0 * math.cos(TILT) * d,
                                   atol=1e-9)
        np.testing.assert_allclose(s.tangential_accelerations["plane"],
                                   (G0 * math.sin(TILT) - 3.5 * mu * G0 * math.cos(TILT)) * d,
                                   atol=1e-9)
    assert _only(ncopt.solve(scene.problem(mu_plane=0.0))).modes == {"plane": "sliding"}


# -- a body with two round feet: Contact.at, URDF and Newton-Euler ---------------------------
URDF = Path(__file__).parent / "data" / "urdf" / "round_feet.urdf"
MASS = 2.0
COM = np.array([0.01, 0.015, -0.02])
INERTIA = np.array([[0.012, 0.001, -0.0008], [0.001, 0.009, 0.0005], [-0.0008, 0.0005, 0.011]])
FEET = {"foot_a": ((0.12, -0.04, -0.09), 0.05, (0.0, 0.0, 1.0)),
        "foot_b": ((-0.1, 0.08, 0.05), 0.03, (-0.48, 0.6, 0.64))}
MU = {"foot_a": 0.6, "foot_b": 0.3}


def _instant(names, scale, seed=11):
    """q and a random qdot (times ``scale``) with every foot's centre moving along its
    plane (n . c' = 0), so that each contact is closed and sustained."""
    b = BODY
    q0 = np.array([0.0, 0.0, 0.0, *ANGLES])
    rows = [ca.mtimes(ca.DM(FEET[n][2]).T, ca.jacobian(b.q[:3] + ca.mtimes(
        b.R, ca.DM(FEET[n][0])), b.q)) for n in names]
    A = np.array(ca.Function("A", [b.q], [ca.vertcat(*rows)])(q0))
    v = np.random.default_rng(seed).normal(size=6)
    null = np.linalg.svd(A)[2][len(names):]
    return q0, scale * (null.T @ (null @ v))


def _three_ways(names, scale):
    feet = {n: FEET[n] for n in names}
    q0, qd0 = _instant(names, scale)
    spec = dict(mass=MASS, com=COM, inertia=INERTIA, q0=q0, qd0=qd0,
                mu={n: MU[n] for n in names})
    scene = _rigid_scene(feet, **spec)
    R, _, wb, _ = BODY.at(q0, qd0)
    from scipy.spatial.transform import Rotation

    qp = np.concatenate([q0[:3], Rotation.from_matrix(R).as_quat()])  # scalar last
    vp = np.concatenate([R.T @ qd0[:3], wb])  # Pinocchio's free flyer: local velocities
    urdf = ncopt.Scene.from_urdf(URDF, contacts=[
        ncopt.FrameContact(n, normal=FEET[n][2], mu=MU[n], radius=FEET[n][1]) for n in names],
        q=qp, v=vp)
    return scene, urdf, _newton_euler(feet, **spec)


@pytest.mark.parametrize("names", [("foot_a",), ("foot_a", "foot_b")])
@pytest.mark.parametrize("scale", [1.0, 25.0])
def test_round_feet_urdf_equals_contact_at_and_newton_euler(names, scale):
    pytest.importorskip("pinocchio")
    scene, urdf, (G, H, c, _) = _three_ways(names, scale)
    for prob in (scene.problem(), urdf.problem()):
        np.testing.assert_allclose(prob.G, G, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(prob.H, H, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(prob.c, c, rtol=1e-11, atol=1e-11)
    # the slip is the material point's (v_c + r n x omega), not the centre's
    np.testing.assert_allclose(urdf.problem().mechanics["slip"],
                               scene.problem().mechanics["slip"], rtol=1e-12)
    q0, qd0 = _instant(names, scale)
    R, w, _, _ = BODY.at(q0, qd0)
    for j, name in enumerate(names):
        centre, r, n = (np.array(x, dtype=float) for x in FEET[name])
        vc = qd0[:3] + np.cross(w, R @ centre)
        vp = vc + r * np.cross(n, w)
        assert math.isclose(scene.problem().mechanics["slip"][j],
                            np.linalg.norm(vp - n * (n @ vp)), rel_tol=1e-12)
        assert abs(np.linalg.norm(vc - n * (n @ vc)) - np.linalg.norm(vp - n * (n @ vp))) > 1e-3


def test_round_feet_solutions_agree_for_many_frictions():
    pytest.importorskip("pinocchio")
    names = ("foot_a", "foot_b")
    scene, urdf, _ = _three_ways(names, 6.0)
    counts = set()
    for mu_a in (0.0, 0.4, 1.5, 4.0):
        for mu_b in (0.0, 0.8, 3.0):
            kw = {"mu_foot_a": mu_a, "mu_foot_b": mu_b}
            a, b = ncopt.solve(scene.problem(**kw)), ncopt.solve(urdf.problem(**kw))
            assert a.complete and b.complete and a.count == b.count
            counts.add(a.count)
            for sa, sb in zip(sorted(a, key=lambda s: tuple(s.reactions)),
                              sorted(b, key=lambda s: tuple(s.reactions)), strict=True):
                np.testing.assert_allclose(sa.reactions, sb.reactions, rtol=1e-9, atol=1e-9)
                assert sa.modes == sb.modes
    assert len(counts) > 1  # the frictions cross a singularity


def test_round_feet_accelerations_are_newton_euler():
    names = ("foot_a", "foot_b")
    scene, _, (_, _, _, motion) = _three_ways(names, 25.0)
    _, qd0 = _instant(names, 25.0)
    q0 = np.array([0.0, 0.0, 0.0, *ANGLES])
    for s in ncopt.solve(scene.problem()):
        aG, alpha = motion(s.reactions)
        R, w, _, al = BODY.at(q0, qd0, s.accelerations)
        np.testing.assert_allclose(al, alpha, rtol=1e-9, atol=1e-9)
        rg = R @ COM
        a_origin = aG - np.cross(alpha, rg) - np.cross(w, np.cross(w, rg))
        np.testing.assert_allclose(s.accelerations[:3], a_origin, rtol=1e-9, atol=1e-9)


# == validation ================================================================================
def test_radius_zero_with_a_rotation_is_the_vertex():
    # With radius 0 the rotation is validated and not used: the same G, H, c and friction
    # row [1, 0, 0] as without it (a rounded body would have [1, 0, r]).
    x, y, th, xd, yd, thd = (ca.SX.sym(s) for s in ("x", "y", "th", "xd", "yd", "thd"))

    def scene(**rounded):
        return ncopt.Scene.from_mechanics(
            name="p", parameters=ncopt.Parameters({"g": G0}, loads=["g"]),
            coordinates=ca.vertcat(x, y, th), velocities=ca.vertcat(xd, yd, thd),
            kinetic_energy=0.5 * (xd**2 + yd**2 + 0.1 * thd**2), forces=[0, -G0, 0],
            contacts=[ncopt.Contact.at("f", point=(x, y), normal=(0, 1), mu=0.3, **rounded)],
            state={"q": [0, 0, 0], "qdot": [1, 0, 3]}).problem()

    a, b, c = scene(), scene(radius=0, rotation=th), scene(radius=0.2, rotation=th)
    for name in ("G", "H", "c"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(b.mechanics["T"], [[1.0, 0.0, 0.0]])
    np.testing.assert_allclose(c.mechanics["T"], [[1.0, 0.0, 0.2]], rtol=1e-15)
    assert math.isclose(c.mechanics["slip"][0], 1 + 0.2 * 3, rel_tol=1e-15)


@pytest.mark.parametrize("radius, message", [
    (-0.1, "radius must be non-negative"),
    (float("nan"), "radius must be finite"),
    ("0.1x", "radius must be a finite number"),
    (True, "radius must be a finite number"),
    ((0.1, 0.2), "radius must be a finite number"),
])
def test_bad_radii_are_scene_errors_naming_the_contact(radius, message):
    x, y, th = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("th")
    with pytest.raises(ncopt.SceneError, match=rf"contact 'wheel'.*{message}"):
        ncopt.Contact.at("wheel", point=(x, y), normal=(0, 1), radius=radius, rotation=th)


def test_bad_rotations_are_scene_errors_naming_the_contact():
    x, y, z, th = (ca.SX.sym(s) for s in ("x", "y", "z", "th"))
    with pytest.raises(ncopt.SceneError, match="contact 'wheel'.*needs its orientation.*angle"):
        ncopt.Contact.at("wheel", point=(x, y), normal=(0, 1), radius=0.1)
    with pytest.raises(ncopt.SceneError, match="contact 'ball'.*needs its orientation.*3 x 3"):
        ncopt.Contact.at("ball", point=(x, y, z), normal=(0, 0, 1), radius=0.1)
    with pytest.raises(ncopt.SceneError, match="contact 'wheel'.*angle"):
        ncopt.Contact.at("wheel", point=(x, y), normal=(0, 1), radius=0.1,
                         rotation=ca.SX.eye(2))
    with pytest.raises(ncopt.SceneError, match="contact 'ball'.*3 x 3"):
        ncopt.Contact.at("ball", point=(x, y, z), normal=(0, 0, 1), radius=0.1, rotation=th)
    with pytest.raises(ncopt.SceneError, match="contact 'ball'.*not a rotation matrix"):
        ncopt.Contact.at("ball", point=(x, y, z), normal=(0, 0, 1), radius=0.1,
                         rotation=2 * np.eye(3))
    with pytest.raises(ncopt.SceneError, match="contact 'ball'.*not a rotation matrix"):
        ncopt.Contact.at("ball", point=(x, y, z), normal=(0, 0, 1), radius=0.1,
                         rotation=np.diag([1.0, 1.0, -1.0]))  # a reflection
    with pytest.raises(ncopt.SceneError, match="belong to the point form"):
        ncopt.Contact("wheel", gap=y, tangent=x, radius=0.1)
    with pytest.raises(ncopt.SceneError, match="belong to the point form"):
        ncopt.Contact("wheel", gap=y, tangent=x, rotation=th)


def _ball_scene(rotation, radius=0.1, extra=None, qdot=(1.0, 0.0, 0.0, 0.2, 0.0, 0.5)):
    b = BODY
    P = ncopt.Parameters({"g": G0, "r": 0.1, **(extra or {})}, loads=["g"])
    R = rotation(b, P)
    return ncopt.Scene.from_mechanics(
        name="ball", parameters=P, coordinates=b.q, velocities=b.qd,
        kinetic_energy=0.5 * ca.dot(b.qd, b.qd), forces=ca.vertcat(0, 0, -P["g"], 0, 0, 0),
        contacts=[ncopt.Contact.at("ball", point=b.q[:3], normal=(0, 0, 1), mu=0.3,
                                   radius=radius(P) if callable(radius) else radius,
                                   rotation=R)],
        state={"q": [0, 0, 0, *ANGLES], "qdot": list(qdot)})


def test_rotations_that_are_not_rotations_near_the_instant_are_refused():
    # orthonormal at the instant only: R(q) = Rz(yaw) scaled by 1 + (yaw - yaw0)
    def scaled(b, P):
        return _rotation(b.q[3], b.q[4], b.q[5]) * (1 + b.q[3] - ANGLES[0])

    with pytest.raises(ncopt.SceneError, match=r"contact 'ball'.*not a rotation near the "
                                               r"instant at the default parameters"):
        _ball_scene(scaled)
    # a rotation that depends on a parameter is checked at every parameter point
    scene = _ball_scene(lambda b, P: _rotation(b.q[3], b.q[4], b.q[5]) * P["s"],
                        extra={"s": 1.0})
    assert scene.problem().k == 1
    with pytest.raises(ncopt.SceneError, match=r"not a rotation matrix at \{"):
        scene.problem(s=1.1)
    with pytest.raises(ncopt.SceneError, match="rotation .the body's orientation"):
        _ball_scene(lambda b, P: _rotation(b.qd[3], b.q[4], b.q[5]))


def test_a_rotation_as_nested_rows_is_the_matrix():
    def rows(b, P):
        R = _rotation(b.q[3], b.q[4], b.q[5])
        return [[R[i, j] for j in range(3)] for i in range(3)]

    a = _ball_scene(rows).problem()
    b = _ball_scene(lambda b, P: _rotation(b.q[3], b.q[4], b.q[5])).problem()
    np.testing.assert_array_equal(a.mechanics["T"], b.mechanics["T"])
    assert a.mechanics["slip"][0] != 1.0  # the spin enters the slip


def test_symbolic_radius_is_checked_at_every_parameter_point():
    def rot(b, P):
        return _rotation(b.q[3], b.q[4], b.q[5])

    scene = _ball_scene(rot, radius=lambda P: P["r"])
    a = scene.problem(r=0.1)
    b = _ball_scene(rot, radius=0.1).problem()
    np.testing.assert_allclose(a.mechanics["T"], b.mechanics["T"], rtol=1e-14)
    assert not np.allclose(scene.problem(r=0.3).mechanics["T"], a.mechanics["T"])
    with pytest.raises(ncopt.SceneError, match=r"contact 'ball': the radius must be a finite "
                                               r"number >= 0 at \{"):
        scene.problem(r=-0.1)
    with pytest.raises(ncopt.SceneError, match="radius .a length, so it may depend on the "
                                               "parameters only"):
        _ball_scene(rot, radius=lambda P: 0.1 + 0 * BODY.q[0] + BODY.q[2])


def test_rounded_body_with_an_origin_off_its_plane_is_refused():
    x, y, th, xd, yd, thd = (ca.SX.sym(s) for s in ("x", "y", "th", "xd", "yd", "thd"))

    def wheel(height):
        return ncopt.Scene.from_mechanics(
            name="w", parameters=ncopt.Parameters({"g": G0}, loads=["g"]),
            coordinates=ca.vertcat(x, y, th), velocities=ca.vertcat(xd, yd, thd),
            kinetic_energy=0.5 * (xd**2 + yd**2 + thd**2), forces=[0, -9.81, 0],
            contacts=[ncopt.Contact.at("wheel", point=(x, y), normal=(0, 1), mu=0.3,
                                       radius=0.2, rotation=th, origin=(0, 0))],
            state={"q": [0, height, 0], "qdot": [1, 0, 0]})

    assert wheel(0.2).problem().k == 1  # the centre at height r: on the floor
    with pytest.raises(ncopt.SceneError, match="not on its surface"):
        wheel(0.0).problem()  # the centre on the floor: the disk is half in it


def test_frame_contact_radius_is_validated_and_rebuilt():
    pytest.importorskip("pinocchio")
    with pytest.raises(ncopt.SceneError, match="contact 'foot_a': radius must be non-negative"):
        ncopt.FrameContact("foot_a", radius=-0.01)
    with pytest.raises(ncopt.SceneError, match="contact 'foot_a': radius must be finite"):
        ncopt.FrameContact("foot_a", radius=float("inf"))
    _, urdf, _ = _three_ways(("foot_a", "foot_b"), 1.0)
    again = ncopt.load_scene(*urdf.source[:1], **urdf.source[1])
    np.testing.assert_allclose(again.problem().H, urdf.problem().H, rtol=1e-15)
    assert [c["radius"] for c in urdf.source[1]["contacts"]] == [0.05, 0.03]
