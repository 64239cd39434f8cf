"""A disk at rest on a rough floor under tilted gravity: it rolls (sticks) or slips.

A uniform disk of radius r and mass m (moment of inertia m r^2 / 2 about its centre)
touches the floor y = 0 at its lowest point; gravity has the components gt along +x
and -gn along y (a floor inclined by alpha = atan(gt / gn) in the frame of the
floor).  The disk is at rest, so its contact sticks (zero slip).

Newton-Euler (x, y the centre, phi the angle counter-clockwise, F the friction along
+x and N the normal reaction at the contact point (0, -r) from the centre):

    m x'' = m gt + F,   m y'' = -m gn + N,   (m r^2 / 2) phi'' = r F,

and the contact point's tangential acceleration is aT = x'' + r phi''.  Sticking
(aT = 0): gt + F/m + 2 F/m = 0, F = -m gt / 3, N = m gn, which the cone |F| <= mu N
allows iff mu >= gt / (3 gn) = tan(alpha) / 3.  Otherwise it slips forward (aT > 0)
with F = -mu N: aT = gt - 3 mu gn.  With gt = gn = 1 the threshold is mu = 1/3 -- not
a float: float(1/3) is below it (the disk slips), the next float above it (it rolls).
"""

import casadi as ca

import ncopt


def scene():
    P = ncopt.Parameters(
        {"r": 1.0, "m": 1.0, "mu": 0.5, "gt": 1.0, "gn": 1.0},
        positive=("r", "m"), nonnegative=("mu", "gn"), loads=("gt", "gn"),
        descriptions={"r": "radius", "m": "mass", "mu": "friction coefficient",
                      "gt": "gravity along the floor (+x)",
                      "gn": "gravity into the floor (-y)"})
    r, m = P["r"], P["m"]
    x, y, phi = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("phi")
    xd, yd, phid = ca.SX.sym("xdot"), ca.SX.sym("ydot"), ca.SX.sym("phidot")
    T = 0.5 * m * (xd**2 + yd**2) + 0.25 * m * r**2 * phid**2
    # the contact point (0, -r) from the centre moves with x' + r phi' along the floor
    floor = ncopt.Contact("floor", gap=y - r, kind="unilateral", mu=P["mu"],
                          tangent=x + r * phi)
    return ncopt.Scene.from_mechanics(
        name="disk_floor", parameters=P, coordinates=ca.vertcat(x, y, phi),
        velocities=ca.vertcat(xd, yd, phid), kinetic_energy=T,
        forces=ca.vertcat(m * P["gt"], -m * P["gn"], 0), contacts=[floor],
        state={"q": [0, r, 0], "qdot": [0, 0, 0]}, description=__doc__.splitlines()[0])
