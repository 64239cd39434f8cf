"""Circular friction cone (issue 21): time per number of sticking / slipping contacts, and
the pyramid's difference from the circular answer as its number of edges grows.

Run: ``python benchmarks/bench_cone.py`` (about a minute).  Prints, measured in one run:

1. for k sticking contacts of one rigid body (k = 1, 2 on a rod, 3 on a tripod, 4 on a
   box) the time of :func:`solve_cone`, the time spent on combinations with p = 0, 1, 2
   and >= 3 slipping contacts, and whether the answer is proven complete;
2. for a particle on a floor pushed with a tangential force at 10 degrees from an edge of
   the pyramid: the stick/slip threshold mu* of the pyramid with d edges against the
   circular one (mu* = |F_t|/N) and the angle between their slip directions, d = 4 ... 64.
"""

from __future__ import annotations

import collections
import math
import sys
import time
from fractions import Fraction as Fr
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from cone_bodies import X, Y, Z, body, box_inverse_inertia  # noqa: E402

import ncopt  # noqa: E402
from ncopt._common.deadline import Deadline  # noqa: E402
from ncopt.solvers._cone_data import build_system, combinations  # noqa: E402
from ncopt.solvers.circular_cone import (  # noqa: E402
    ConeProblem,
    pyramid_mapping,
    solve_combination,
    solve_cone,
)


def scenes():
    rod = body(1, np.diag([1, 3, 3]).astype(object), [(-1, 0, 0), (1, 0, 0)], [Z, Z],
               tangents={0: (X, Y), 1: (X, Y)}, sticking=(0, 1), mu=(Fr(1, 10),) * 2,
               F=(1, 4, -10), tau=(0, 0, 4))
    particle = body(1, np.eye(3, dtype=object), [(0, 0, 0)], [Z], tangents={0: (X, Y)},
                    sticking=(0,), mu=(Fr(1, 2),), F=(3, 4, -10))
    tri = [(Fr(1), Fr(0), Fr(-1, 2)), (Fr(-1, 2), Fr(7, 8), Fr(-1, 2)),
           (Fr(-1, 2), Fr(-7, 8), Fr(-1, 2))]
    tripod = body(1, box_inverse_inertia(1, Fr(1), Fr(1), Fr(1, 2)), tri, [Z] * 3,
                  tangents={j: (X, Y) for j in range(3)}, sticking=range(3),
                  mu=(Fr(1, 3),) * 3, F=(2, 1, -10), tau=(0, Fr(1, 2), Fr(1, 3)))
    a = Fr(1, 2)
    pts = [(sx * a, sy * a, -a) for sx in (1, -1) for sy in (1, -1)]
    box = body(1, box_inverse_inertia(1, a, a, a), pts, [Z] * 4,
               tangents={j: (X, Y) for j in range(4)}, sticking=range(4), mu=(Fr(1, 2),) * 4,
               F=(2, 0, -10), tau=(0, 0, 0))
    return {"particle (k=1)": particle, "rod (k=2)": rod, "tripod (k=3)": tripod,
            "box (k=4)": box}


def timing():
    print("1. time by number of slipping contacts p (max_slipping = 2)")
    print(f"{'scene':16s} {'total s':>8s} {'p=0':>7s} {'p=1':>7s} {'p=2':>7s} {'p>=3':>7s}  "
          "complete  solutions")
    for name, prob in scenes().items():
        per = collections.defaultdict(float)
        for combo in combinations(prob):
            t = time.perf_counter()
            solve_combination(prob, build_system(prob, combo), Deadline(None), 2)
            per[min(sum(m == "slip" for m in combo), 3)] += time.perf_counter() - t
        t = time.perf_counter()
        sols = solve_cone(prob)
        total = time.perf_counter() - t
        print(f"{name:16s} {total:8.2f} {per[0]:7.2f} {per[1]:7.2f} {per[2]:7.2f} {per[3]:7.2f}  "
              f"{sols.complete!s:8s}  {sols.count} ({len(sols.continua)} continua)")


def _slip_solution(pyr):
    """A solution of the pyramid's LCP by Lemke (the slipping side: the stick side of the
    pyramid LCP is degenerate -- T spread over the edges in many ways -- where Lemke's
    exact check fails)."""
    sols = ncopt.solve(pyr.mapping, method="lemke")
    return sols.solutions[0] if sols.solutions else None


def pyramid():
    print("\n2. pyramid with d edges against the circular cone (particle, N = 1, |F_t| = 1 "
          "at 10 degrees from an edge)")
    print("   mu*: the stick/slip threshold (circle: |F_t|/N = 1; pyramid: 1 / its polygon's "
          "radius in the force's direction,\n   confirmed by Lemke finding slip just below it); "
          "angle: between the slip directions at mu = 1/2")
    phi = math.radians(10.0)
    Ft = np.array([math.cos(phi), math.sin(phi)])
    print(f"{'d':>4s} {'mu* pyramid':>12s} {'rel. diff':>10s} {'slips below':>12s} "
          f"{'angle (deg)':>12s} {'bound pi/d (deg)':>17s}")
    for d in (4, 8, 16, 32, 64):
        sector = 2 * math.pi / d
        off = (phi % sector) - sector / 2
        mu_pyr = math.cos(off) / math.cos(math.pi / d)
        prob = ConeProblem(np.eye(3), np.zeros((3, 1)), [-1.0, *Ft], kinds=("unilateral",),
                           sticking=(0,), mu=(mu_pyr * (1 - 1e-6),))
        pyr = pyramid_mapping(prob, d)
        s = _slip_solution(pyr)
        slips = s is not None and pyr.physics(s.x, s.y)["modes"] == ("slip",)
        prob = ConeProblem(np.eye(3), np.zeros((3, 1)), [-1.0, *Ft], kinds=("unilateral",),
                           sticking=(0,), mu=(0.5,))
        circ = solve_cone(prob).solutions[0].floats()["directions"][0]
        pyr = pyramid_mapping(prob, d)
        s = _slip_solution(pyr)
        dp = pyr.physics(s.x, s.y)["directions"][0]
        ang = math.degrees(math.acos(min(1.0, float(dp @ circ))))
        print(f"{d:4d} {mu_pyr:12.6f} {mu_pyr - 1.0:10.2e} {slips!s:>12s} {ang:12.4f} "
              f"{180 / d:17.4f}")


if __name__ == "__main__":
    timing()
    pyramid()
