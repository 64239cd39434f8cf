"""certify with 3D contacts at rest (issue 21): the strong-monotonicity proof, timed.

Run: ``python benchmarks/bench_cone_certify.py`` (a minute).  For each scene of
``tests/test_cone_scenes.py`` at its force (the particle, the rod on two contacts,
Solo-12 standing with holding torques, and a box on four corners), prints, measured in
one run on this machine: the wall time of ``ncopt.certify`` (the first LMI, Solo-12's
here, includes cvxpy's import, about a second) and of ``Certificate.verify``, the verdict
and why.  Then
the largest mu the proof reaches for Painleve's rod in space at rest (tan theta = 2),
against the paradox threshold 4/3 (:mod:`ncopt.analysis.certificates.cone_monotone`:
the condition is sufficient, not necessary).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_cone_scenes import cases  # noqa: E402

import ncopt  # noqa: E402


def main() -> None:
    scenes = [(n, p) for n, p, _ in cases(False) if "stays" not in n]
    for name, prob in scenes:
        start = time.perf_counter()
        cert = ncopt.certify(prob, time_limit=60)
        took = time.perf_counter() - start
        start = time.perf_counter()
        ok = cert.verify(time_limit=60)
        again = time.perf_counter() - start
        print(f"{name:36s} certify {took:6.2f} s  is_p={cert.is_p!s:5s} verify {again:5.2f} s "
              f"({ok}): {cert.reason[:110]}")
    from ncopt.analysis.certificates.cone_monotone import find_monotone
    from ncopt.solvers.cone_route import cone_problem_of

    scene = ncopt.load_scene("problems/painleve_rod_3d.py")
    lo, hi = 0.0, 4.0 / 3.0
    for _ in range(24):
        mid = (lo + hi) / 2
        prob = scene.problem(speed=0.0, mu=mid, theta=math.atan(2))
        lo, hi = (mid, hi) if find_monotone(cone_problem_of(prob))[0] else (lo, mid)
    print(f"Painleve's rod in space at rest, tan theta = 2: proven up to mu = {lo:.4f} "
          f"(the paradox starts at 4/3 = {4 / 3:.4f})")


if __name__ == "__main__":
    main()
