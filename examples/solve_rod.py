"""Painleve's rod: how many motions are compatible with the contact, over (theta, mu)?

Prints, for the leading end and a rod that is not spinning, the smallest friction
coefficient at which the problem has no solution, for a few angles, and compares it with
the closed form (1 + 3 cos^2 t) / (3 sin t cos t) (least value 4/3 at tan t = 2).
Run:  python examples/solve_rod.py
"""

import math
from pathlib import Path

import numpy as np

import ncopt

scene = ncopt.load_scene(Path(__file__).parents[1] / "problems" / "painleve_rod.py", leading=True)
print(f"{'theta':>7} {'mu_P (closed form)':>19} {'first mu with no solution':>26}")
for theta in (0.6, 0.9, math.atan(2.0), 1.3):
    closed = (1 + 3 * math.cos(theta) ** 2) / (3 * math.sin(theta) * math.cos(theta))
    mus = np.linspace(1.0, 3.0, 2001)
    first = next((mu for mu in mus if ncopt.solve(scene.problem(theta=theta, mu=mu)).count == 0),
                 None)
    print(f"{theta:7.4f} {closed:19.6f} {first if first is not None else float('nan'):26.4f}")
