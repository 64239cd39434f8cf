"""One rigid body three ways, for the tests: a CasADi scene, its URDF, Newton-Euler by hand.

The body is the box of ``tests/data/urdf/box.urdf``: mass 3, centre of mass ``COM``
off the link origin, inertia ``INERTIA`` about the centre of mass (link axes, with
products of inertia), corners ``CORNERS`` touching planes with the unit normals
``NORMALS``.  :func:`box_scene` writes it with Lagrange's equations in ZYX Euler
angles and :meth:`ncopt.Contact.at`; :func:`pinocchio_state` gives the same instant in
Pinocchio's conventions; :func:`newton_euler` derives G, H and c of
``gdd = G N + H|N| + c`` from Newton-Euler in world axes, independently of both.
"""

from __future__ import annotations

import numpy as np

URDF = "box.urdf"
MASS = 3.0
COM = np.array([0.01, -0.02, 0.015])
INERTIA = np.array([[0.0325, 0.004, -0.003], [0.004, 0.05, 0.002], [-0.003, 0.002, 0.0625]])
CORNERS = {"corner_a": np.array([0.2, 0.15, -0.1]), "corner_b": np.array([0.2, -0.15, -0.1]),
           "corner_c": np.array([-0.2, 0.15, 0.1])}
NORMALS = {"corner_a": (0.0, 0.0, 1.0), "corner_b": (0.6, 0.0, 0.8),
           "corner_c": (-0.48, 0.6, 0.64)}
MU = {"corner_a": 0.4, "corner_b": 0.7, "corner_c": 0.25}
ANGLES = (0.3, -0.25, 0.4)  # yaw, pitch, roll


def rotation(ca, yaw, pitch, roll):
    """R = Rz(yaw) Ry(pitch) Rx(roll), body to world (ZYX Euler angles), in CasADi."""
    cz, sz, cy, sy, cx, sx = (ca.cos(yaw), ca.sin(yaw), ca.cos(pitch), ca.sin(pitch),
                              ca.cos(roll), ca.sin(roll))
    Rz = ca.vertcat(ca.horzcat(cz, -sz, 0), ca.horzcat(sz, cz, 0), ca.horzcat(0, 0, 1))
    Ry = ca.vertcat(ca.horzcat(cy, 0, sy), ca.horzcat(0, 1, 0), ca.horzcat(-sy, 0, cy))
    Rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, cx, -sx), ca.horzcat(0, sx, cx))
    return ca.mtimes(Rz, ca.mtimes(Ry, Rx))


def _kinematics():
    import casadi as ca

    q = ca.SX.sym("q", 6)  # link origin (x, y, z), yaw, pitch, roll
    qd = ca.SX.sym("qd", 6)
    R = rotation(ca, q[3], q[4], q[5])
    Rdot = ca.reshape(ca.jtimes(ca.vec(R), q, qd), 3, 3)
    W = ca.mtimes(R.T, Rdot)  # skew(omega_body)
    omega_body = ca.vertcat(W[2, 1], W[0, 2], W[1, 0])
    return ca, q, qd, R, omega_body


def instant(names, seed=7):
    """q and a qdot with every contact closed and sliding (random, then projected)."""
    ca, q, qd, R, _ = _kinematics()
    q0 = np.array([0.0, 0.0, 0.0, *ANGLES])
    rows = []
    for name in names:
        p = q[:3] + ca.mtimes(R, ca.DM(CORNERS[name]))
        rows.append(ca.mtimes(ca.DM(NORMALS[name]).T, ca.jacobian(p, q)))
    A = np.array(ca.Function("A", [q], [ca.vertcat(*rows)])(q0))
    rng = np.random.default_rng(seed)
    v = rng.normal(size=6)
    _, _, Vt = np.linalg.svd(A)
    null = Vt[len(names):]
    return q0, null.T @ (null @ v)


def box_scene(names=("corner_a", "corner_b", "corner_c"), seed=7):
    """The box as a CasADi scene from Lagrange's equations, with ``Contact.at`` contacts."""
    import ncopt

    ca, q, qd, R, omega_body = _kinematics()
    P = ncopt.Parameters({**{f"mu_{n}": MU[n] for n in names}, "g": 9.81},
                         nonnegative=[f"mu_{n}" for n in names] + ["g"], loads=["g"])
    com = q[:3] + ca.mtimes(R, ca.DM(COM))
    vcom = ca.jtimes(com, q, qd)
    T = 0.5 * MASS * ca.dot(vcom, vcom) + 0.5 * ca.dot(omega_body,
                                                        ca.mtimes(ca.DM(INERTIA), omega_body))
    forces = -ca.gradient(MASS * P["g"] * com[2], q)
    contacts = [ncopt.Contact.at(n, point=q[:3] + ca.mtimes(R, ca.DM(CORNERS[n])),
                                 normal=NORMALS[n], mu=P[f"mu_{n}"]) for n in names]
    q0, qd0 = instant(names, seed)
    return ncopt.Scene.from_mechanics(
        name="box", parameters=P, coordinates=q, velocities=qd, kinetic_energy=T,
        forces=forces, contacts=contacts, state={"q": list(q0), "qdot": list(qd0)})


def pinocchio_state(names=("corner_a", "corner_b", "corner_c"), seed=7):
    """The same instant in Pinocchio's free-flyer convention (quaternion x, y, z, w; v local)."""
    from scipy.spatial.transform import Rotation

    ca, q, qd, R, omega_body = _kinematics()
    q0, qd0 = instant(names, seed)
    Rn = np.array(ca.Function("R", [q], [R])(q0))
    wb = np.array(ca.Function("w", [q, qd], [omega_body])(q0, qd0)).reshape(-1)
    quat = Rotation.from_matrix(Rn).as_quat()  # scalar last, as Pinocchio's q
    return np.concatenate([q0[:3], quat]), np.concatenate([Rn.T @ qd0[:3], wb])


def newton_euler(names, mu, g=9.81, seed=7):
    """G, H, c from Newton-Euler in world axes (no Lagrange, no Pinocchio).

    With r_i the corner relative to the centre of mass, I_w = R I R^T, omega in world
    axes and F_j = N_j n_j - mu_j |N_j| t_j (t_j the unit slip direction):
    m a_G = sum F_j - m g e_z,  I_w alpha = sum r_j x F_j - omega x I_w omega,
    a_i = a_G + alpha x r_i + omega x (omega x r_i),  gdd_i = n_i . a_i.
    """
    ca, q, qd, R, omega_body = _kinematics()
    q0, qd0 = instant(names, seed)
    Rn = np.array(ca.Function("R", [q], [R])(q0))
    w = Rn @ np.array(ca.Function("w", [q, qd], [omega_body])(q0, qd0)).reshape(-1)
    Iw = Rn @ INERTIA @ Rn.T
    G_pos = q0[:3] + Rn @ COM
    vG = qd0[:3] + np.cross(w, Rn @ COM)
    r = [q0[:3] + Rn @ CORNERS[n] - G_pos for n in names]
    nrm = [np.array(NORMALS[n]) for n in names]
    t = []
    for ri, ni in zip(r, nrm, strict=True):
        vp = vG + np.cross(w, ri)
        vt = vp - ni * (ni @ vp)
        t.append(vt / np.linalg.norm(vt))

    def point_acc(force, ri, rj):  # acceleration of corner i per unit force at corner j
        alpha = np.linalg.solve(Iw, np.cross(rj, force))
        return force / MASS + np.cross(alpha, ri)

    k = len(names)
    G = np.array([[nrm[i] @ point_acc(nrm[j], r[i], r[j]) for j in range(k)] for i in range(k)])
    H = np.array([[-mu[j] * (nrm[i] @ point_acc(t[j], r[i], r[j])) for j in range(k)]
                  for i in range(k)])
    alpha0 = np.linalg.solve(Iw, -np.cross(w, Iw @ w))
    c = np.array([nrm[i] @ (np.array([0, 0, -g]) + np.cross(alpha0, r[i])
                            + np.cross(w, np.cross(w, r[i]))) for i in range(k)])
    return G, H, c
