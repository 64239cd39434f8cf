"""A three-legged body sliding on a rough floor: a principal block that is singular at
mu = 2 / H exactly -- a point floats cannot represent.

A rigid body of mass m with principal moments of inertia Ixx, Iyy, Izz about its
centre of mass stands on three point legs at the body offsets (a_i, b_i, -H) from the
centre: front (1, 0), rear left (-1, 1), rear right (-1, -1); the floor is z = 0.  It
translates along +x at unit speed without turning, so every leg slides along +x and
friction -mu N_i acts along -x at each foot.  Loads: gravity g (along -z) and a
pitching moment Ty about y.

Newton-Euler at the instant (small rotations phi, theta, psi about x, y, z; the angular
velocity is 0, so there are no velocity terms): a foot at r_i = (a_i, b_i, -H) has the
normal acceleration z'' + phi'' b_i - theta'' a_i and the generalized directions
J_i = (0, 0, 1, b_i, -a_i, 0) (normal) and T_i = (1, 0, 0, 0, -H, -b_i) (slip), so with
M = diag(m, m, m, Ixx, Iyy, Izz)

    gdd = A N + c,   A = J M^-1 (J - mu T)^T
        = 1 1^T / m + b b^T / Ixx + a a^T / Iyy - (mu H / Iyy) a 1^T,
    c = -g 1 - (Ty / Iyy) a.

A = U (D - (mu H / Iyy) e3 e1^T) U^T with U = [1, b, a] and D = diag(1/m, 1/Ixx,
1/Iyy): det A = det(U)^2 / (m Ixx Iyy) > 0 for every mu, but the front foot's own
block A_11 = 1/m + a_1^2 / Iyy - mu H a_1 / Iyy (b_1 = 0) is 2 - mu H for m = Iyy = 1:
singular at mu* = 2 / H (= 20/3 for H = 3/10; for the float H = 0.3 the exact mu*
is 2 / 0.299999999999999988898 -- neither is a float), and the LCP's solution count
changes there.
"""

import casadi as ca

import ncopt

LEGS = (("front", 1.0, 0.0), ("rear_left", -1.0, 1.0), ("rear_right", -1.0, -1.0))


def scene():
    P = ncopt.Parameters(
        {"m": 1.0, "Ixx": 1.0, "Iyy": 1.0, "Izz": 1.0, "H": 0.3, "mu": 0.5, "g": 9.81,
         "Ty": 0.0},
        positive=("m", "Ixx", "Iyy", "Izz", "H"), nonnegative=("mu", "g"), loads=("g", "Ty"),
        descriptions={"m": "mass", "Ixx": "moment of inertia about x",
                      "Iyy": "moment of inertia about y", "Izz": "moment of inertia about z",
                      "H": "height of the centre of mass above the feet",
                      "mu": "friction coefficient (every foot)", "g": "gravity",
                      "Ty": "pitching moment about y"})
    m, H = P["m"], P["H"]
    names = ("x", "y", "z", "phi", "theta", "psi")
    q = ca.vertcat(*[ca.SX.sym(n) for n in names])
    qd = ca.vertcat(*[ca.SX.sym(n + "dot") for n in names])
    phi, th, psi = q[3], q[4], q[5]
    Rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(phi), -ca.sin(phi)),
                    ca.horzcat(0, ca.sin(phi), ca.cos(phi)))
    Ry = ca.vertcat(ca.horzcat(ca.cos(th), 0, ca.sin(th)), ca.horzcat(0, 1, 0),
                    ca.horzcat(-ca.sin(th), 0, ca.cos(th)))
    Rz = ca.vertcat(ca.horzcat(ca.cos(psi), -ca.sin(psi), 0),
                    ca.horzcat(ca.sin(psi), ca.cos(psi), 0), ca.horzcat(0, 0, 1))
    R = ca.mtimes(Rz, ca.mtimes(Ry, Rx))
    # body angular velocity of the Z-Y-X angles
    w = ca.vertcat(qd[3] - ca.sin(th) * qd[5],
                   ca.cos(phi) * qd[4] + ca.cos(th) * ca.sin(phi) * qd[5],
                   -ca.sin(phi) * qd[4] + ca.cos(th) * ca.cos(phi) * qd[5])
    T = 0.5 * m * ca.dot(qd[:3], qd[:3]) + 0.5 * (P["Ixx"] * w[0]**2 + P["Iyy"] * w[1]**2
                                                  + P["Izz"] * w[2]**2)
    contacts = [ncopt.Contact.at(name, point=q[:3] + ca.mtimes(R, ca.vertcat(a, b, -H)),
                                 normal=(0, 0, 1), origin=(0, 0, 0), kind="unilateral",
                                 mu=P["mu"]) for name, a, b in LEGS]
    forces = ca.vertcat(0, 0, -m * P["g"], 0, P["Ty"], 0)
    return ncopt.Scene.from_mechanics(
        name="tripod_slide", parameters=P, coordinates=q, velocities=qd, kinetic_energy=T,
        forces=forces, contacts=contacts,
        state={"q": [0, 0, H, 0, 0, 0], "qdot": [1, 0, 0, 0, 0, 0]},
        description=__doc__.splitlines()[0])
