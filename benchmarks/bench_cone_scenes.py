"""3D scenes at rest (issue 21): the circular cone against the pyramid, through scenes.

Run: ``python benchmarks/bench_cone_scenes.py [--quick] [--ablation] [--solo]`` (several minutes:
the pyramid's LCPs of the box and the robot run to their time limits; ``--quick`` runs the
first scene only; ``--ablation`` only times the box scenes with and without the
acceleration-space decision of :mod:`ncopt.solvers._cone_accel`, as a ratio, with the
number of combinations left unproven by each, and with ``motion_boxes=20000``, the
branch and bound over motion directions of :mod:`ncopt.solvers._cone_motion`; ``--solo``
only times Solo-12 standing with and without the uniqueness shortcut, ``uniqueness=False``
visiting every combination within the row's 20 s limit).  For each scene of
``tests/test_cone_scenes.py`` at one force, prints, measured in one run on this machine:

* the circular cone: wall time of ``ncopt.solve`` (with its ``max_slipping`` and
  ``time_limit``), the count, and whether it is proven complete;
* the pyramid with d = 4, 8, 16 edges (``friction="pyramid"``, ``method="auto"``): wall
  time as a ratio to the circular one, its count, and its difference from the circular
  answer: the largest difference of the generalized accelerations of the solutions that
  have the same modes (relative to the larger of 1 and the circular ones' size: absolute
  for a body at rest), and the angle (degrees)
  between the slip directions.

The pyramid's error shrinks like 1/d^2 in the threshold (inradius mu N cos(pi/d)) and like
1/d in a slip direction that falls between two edges.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import ncopt  # noqa: E402


def cases(quick: bool):
    import test_cone_scenes as t

    yield "particle pushed sideways (slips)", t._particle().problem(F=10.0), {}
    if quick:
        return
    yield "particle pushed sideways (stays)", t._particle().problem(F=2.5), {}
    yield "rod on two contacts (pivots)", _rod(), {}
    for what, kw in (("slides", dict(mu=0.3, P=0.5, hp=0.1)),
                     ("stays", dict(mu=0.3, P=0.2, hp=0.1)),
                     ("tips", dict(mu=2.0, P=2.0, hp=0.4))):
        yield f"box on four corners ({what})", t._box(**kw).problem(), \
            {"max_slipping": 1, "time_limit": 60}
    try:
        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "problems"))
        import solo12

        scene = solo12.scene(vx=0.0, vy=0.0, yaw_rate=0.0, torques=True)
    except (ImportError, ncopt.SceneError) as exc:
        print(f"(Solo-12 left out: {exc})")
        return
    _, taus = t._solo_holding_torques(scene)
    yield "Solo-12 at rest, holding torques", scene.problem(**taus), {"time_limit": 20}


def _rod():
    import test_cone_scenes as t

    src = Path(t.__file__).read_text()
    start = src.index("    par = ncopt.Parameters({\"m\": 1.0, \"g\": 2.0")
    body = src[start:src.index("    sols = ncopt.solve(scene.problem()", start)]
    env = {"ncopt": ncopt, "ca": t.ca, "_rigid": t._rigid}
    exec("\n".join(line[4:] for line in body.splitlines()), env)  # the test's scene
    return env["scene"].problem()


def compare(circ, pyr) -> tuple[float, float]:
    """(relative acceleration difference, slip-direction angle in degrees) over the
    solutions of both with the same modes (nan when none match)."""
    acc, ang = [], []
    for s in circ:
        for p in pyr:
            if p.modes != s.modes:
                continue
            scale = max(1.0, float(np.abs(s.accelerations).max()))
            acc.append(float(np.abs(p.accelerations - s.accelerations).max()) / scale)
            for c, d in s.slip_directions.items():
                if c in p.slip_directions:
                    cos = float(np.clip(d @ p.slip_directions[c], -1.0, 1.0))
                    ang.append(math.degrees(math.acos(cos)))
    return (min(acc) if acc else math.nan, max(ang) if ang else 0.0 if acc else math.nan)


def ablation():
    """The box scenes with and without the acceleration-space decision, in one run."""
    import test_cone_scenes as t

    import ncopt.solvers.circular_cone as cc

    on = (cc.solve_by_lines, cc.relaxation_empty)
    off = (lambda *a: None, lambda *a: False)
    for what, kw in (("slides", dict(mu=0.3, P=0.5, hp=0.1)),
                     ("stays", dict(mu=0.3, P=0.2, hp=0.1)),
                     ("tips", dict(mu=2.0, P=2.0, hp=0.4))):
        prob = t._box(**kw).problem()
        out = {}
        for label, fns in (("with", on), ("without", off)):
            cc.solve_by_lines, cc.relaxation_empty = fns
            t0 = time.perf_counter()
            sols = ncopt.solve(prob, time_limit=120, max_slipping=1)
            out[label] = (time.perf_counter() - t0, len(sols.info["reasons"]))
        cc.solve_by_lines, cc.relaxation_empty = on
        (tw, rw), (to, ro) = out["with"], out["without"]
        print(f"box ({what}): with {tw:.2f} s, {rw} unproven; without {to:.2f} s, {ro} "
              f"unproven; time ratio without/with {to / tw:.2f}x", flush=True)
        t0 = time.perf_counter()
        sols = ncopt.solve(prob, time_limit=600, max_slipping=1, motion_boxes=20000)
        tm = time.perf_counter() - t0
        print(f"box ({what}) with motion_boxes=20000: {tm:.2f} s "
              f"({tm / tw:.1f}x the default), complete={sols.complete}, "
              f"{len(sols.info['reasons'])} unproven", flush=True)


def solo():
    """Solo-12 standing: the solver with the uniqueness proof (stops at the first verified
    solution) and without it (every combination, within the 20 s limit), in one run."""
    *_, (name, prob, opts) = cases(False)
    out = {}
    for label, unique in (("with", True), ("without", False)):
        t0 = time.perf_counter()
        sols = ncopt.solve(prob, uniqueness=unique, **opts)
        out[label] = time.perf_counter() - t0
        print(f"{name}, uniqueness={unique}: {out[label]:.2f} s, n={sols.count}, "
              f"complete={sols.complete} ({sols.info.get('complete_by', 'visit')}), "
              f"{sols.info['combinations']} of 81 combinations visited", flush=True)
    print(f"time ratio without/with {out['without'] / out['with']:.1f}x (without: cut by the "
          "limit unless complete)")


def main(argv):
    if "--ablation" in argv:
        ablation()
        return
    if "--solo" in argv:
        solo()
        return
    quick = "--quick" in argv
    print(f"{'scene':36s} {'circular':>22s} | pyramid d: time ratio, count, "
          "acc. diff, slip angle")
    for name, prob, opts in cases(quick):
        t0 = time.perf_counter()
        circ = ncopt.solve(prob, **opts)
        tc = time.perf_counter() - t0
        proven = ("complete" + (" (uniqueness proof)" if "complete_by" in circ.info else "")
                  if circ.complete else "partial")
        if not circ.complete:
            proven += f" ({len(circ.info['reasons'])}/{circ.info['combinations']} unproven)"
        line = f"{name:36s} {tc:7.2f} s n={circ.count!s:>3} {proven:>8s} |"
        for d in (4, 8, 16):
            t0 = time.perf_counter()
            pyr = ncopt.solve(prob, friction="pyramid", edges=d,
                              time_limit=opts.get("time_limit", 60))
            tp = time.perf_counter() - t0
            acc, ang = compare(circ, pyr)
            proven = "" if pyr.complete else " partial"
            line += f" {d}: {tp / tc:5.2f}x n={pyr.count!s}{proven} {acc:.1e} {ang:.2f}deg;"
        print(line, flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
