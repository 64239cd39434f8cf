"""Painleve's rod on a rough floor: one unilateral contact with Coulomb friction.

A rod of half-length l, mass m and radius of gyration k makes the angle theta with
the floor; its lower end, at (x - l cos theta, y - l sin theta), touches the floor
(gap g = y - l sin theta) and slides.  Gravity g acts downwards; theta turns at
thetadot.  ``leading=True``: the contact end slides away from the centre of mass
(the end leads the motion; the paradox-prone direction), ``False``: towards it.

For the uniform rod (k^2 = l^2 / 3) and the leading end the normal acceleration
coefficient is 1 + 3 cos(theta) (cos(theta) - mu sin(theta)): the paradox needs
mu > (1 + 3 cos^2 theta) / (3 sin theta cos theta), whose least value 4/3 is reached
at tan(theta) = 2.

``law="falling"``: the friction force is piecewise linear in the normal load (the
paper's Remark 2, Fig. 2 dash-dot line), slope ``mu`` up to the load ``N1`` and ``mu1``
beyond (:meth:`ncopt.FrictionLaw.piecewise_linear`); parameters ``mu1`` and ``N1``, and a
vertical force ``Y`` on the centre (a load of either sign: a pull lifts the rod).
"""

import math

import casadi as ca

import ncopt


def scene(leading=True, law="coulomb"):
    if not isinstance(leading, bool):
        raise ncopt.SceneError(f"leading must be True or False, got {leading!r}")
    if law not in ("coulomb", "falling"):
        raise ncopt.SceneError(f"law must be 'coulomb' or 'falling', got {law!r}")
    values = {"l": 1.0, "k": 1.0 / math.sqrt(3.0), "theta": 0.8, "mu": 0.5, "thetadot": 0.0,
              "g": 9.81, "m": 1.0}
    descriptions = {"l": "half-length", "k": "radius of gyration",
                    "theta": "angle with the floor", "mu": "friction coefficient",
                    "thetadot": "angular velocity", "g": "gravity", "m": "mass"}
    positive, nonnegative = ["l", "k", "m"], ["mu", "g"]
    if law == "falling":
        values.update(mu1=0.5, N1=5.0, Y=0.0)
        descriptions.update(mu="friction slope up to the load N1",
                            mu1="friction slope beyond the load N1",
                            N1="normal load where the slope changes",
                            Y="vertical force on the centre")
        positive.append("N1")
        nonnegative.append("mu1")
    P = ncopt.Parameters(values, positive=positive, nonnegative=nonnegative,
                         loads=("g", "Y") if law == "falling" else ("g",),
                         descriptions=descriptions)
    l, k, theta, thetadot, m = P["l"], P["k"], P["theta"], P["thetadot"], P["m"]
    x, y, th = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("angle")
    xd, yd, thd = ca.SX.sym("xdot"), ca.SX.sym("ydot"), ca.SX.sym("angledot")
    q, qd = ca.vertcat(x, y, th), ca.vertcat(xd, yd, thd)
    T = 0.5 * m * (xd**2 + yd**2) + 0.5 * m * k**2 * thd**2
    # The lower end touches the floor y = 0 (outward normal +y).
    mu = P["mu"] if law == "coulomb" else ncopt.FrictionLaw.piecewise_linear(
        normal=(P["N1"],), slope=(P["mu"], P["mu1"]))
    floor = ncopt.Contact.at("floor", point=(x - l * ca.cos(th), y - l * ca.sin(th)),
                             normal=(0, 1), kind="unilateral", mu=mu, origin=(0, 0))
    # The end sits at -l cos(theta) from the centre: sliding to -x moves it away.
    slip = -1.0 if leading else 1.0
    state = {"q": [0, l * ca.sin(theta), theta],
             "qdot": [slip - l * ca.sin(theta) * thetadot, l * ca.cos(theta) * thetadot, thetadot]}
    return ncopt.Scene.from_mechanics(
        name="painleve_rod", parameters=P, coordinates=q, velocities=qd, kinetic_energy=T,
        forces=ca.vertcat(0, (P["Y"] if law == "falling" else 0) - m * P["g"], 0),
        contacts=[floor], state=state,
        options={"leading": leading, "law": law}, description=__doc__.splitlines()[0])
