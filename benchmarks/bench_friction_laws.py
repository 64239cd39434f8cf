"""Friction laws with breakpoints against Coulomb's law: solve and certify times.

Painleve's rod (k = 1) and the Painleve-Klein rod (k = 2, unilateral ends) with Coulomb's
mu and with laws of 1, 2 and 4 breakpoints per contact; the same loads.  Prints, per
method, the median time and its ratio to Coulomb's, measured in this run.

Run:  python benchmarks/bench_friction_laws.py [--repeat 5]
"""

import argparse
import statistics
import time
from pathlib import Path

import ncopt

ROOT = Path(__file__).resolve().parents[1]


def law(m, mu0=2.0, mu_end=0.5):
    slopes = tuple(mu0 + (mu_end - mu0) * i / m for i in range(m + 1))
    return ncopt.FrictionLaw.piecewise_linear(normal=tuple(1.0 + i for i in range(m)),
                                              slope=slopes)


def timed(fn, repeat):
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return statistics.median(out)


def rod_problems(m):
    import math

    import casadi as ca

    x, y, th = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("th")
    xd, yd, thd = ca.SX.sym("xd"), ca.SX.sym("yd"), ca.SX.sym("thd")
    P = ncopt.Parameters({"Y": 1.0}, loads=("Y",))
    mu = 2.0 if m == 0 else law(m)
    sc = ncopt.Scene.from_mechanics(
        name="rod", parameters=P, coordinates=ca.vertcat(x, y, th),
        velocities=ca.vertcat(xd, yd, thd), kinetic_energy=0.5 * (xd**2 + yd**2) + thd**2 / 6,
        forces=ca.vertcat(0, P["Y"], 0),
        contacts=[ncopt.Contact.at("floor", point=(x - ca.cos(th), y - ca.sin(th)),
                                   normal=(0, 1), mu=mu, origin=(0, 0))],
        state={"q": [0, math.sin(0.8), 0.8], "qdot": [-1, 0, 0]})
    return sc.problem(Y=1.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"{'problem':28s} {'what':10s} {'median s':>10s} {'x Coulomb':>10s}")
    print("(certify includes building the problem: its exact analysis is cached on it)")
    base = {}
    for m in (0, 1, 2, 4):
        prob = rod_problems(m)
        for what, fn in (("enumerate", lambda p=prob: ncopt.solve(p, method="enumerate")),
                         ("milp", lambda p=prob: ncopt.solve(p, method="milp")),
                         ("certify", lambda m=m: ncopt.certify(rod_problems(m)))):
            t = timed(fn, args.repeat)
            base.setdefault(what, t)  # m = 0, Coulomb's law, comes first
            label = "rod, Coulomb" if m == 0 else f"rod, {m} breakpoint(s)"
            print(f"{label:28s} {what:10s} {t:10.4f} {t / base[what]:10.2f}")


if __name__ == "__main__":
    main()
