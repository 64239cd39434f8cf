"""The cost of rigour: evaluating each problems/ scene exactly / in balls vs in doubles.

For every scene of problems/ at its defaults, in one process and one run:

* mechanics: the scene's mechanics Function in CasADi doubles (``f(p)``) against
  :func:`ncopt.mechanics.rigorous.evaluate` (exact rationals and Arb balls, precision raised
  until every ball has 53 bits of relative accuracy or is a stable zero);
* reduction: the float contact space -- CasADi's symbolic ``G, H, c`` Function and the
  user's path ``Scene.problem()`` -- against
  :func:`ncopt.mechanics.rigorous_reduction.evaluate_contact_space` (mechanics, then the exact or
  ball reduction, at rising precision until W, H, c are accurate).

It prints the median time per call of each, the ratios rigorous / float, whether the
rigorous contact space is exact, the precisions it took, and the one-off cost of
compiling a Function's instruction list.  Every rigorous result is checked to contain
the float G of ``Scene.problem`` ("DIFFER" otherwise).

Run:  python benchmarks/bench_rigorous.py [--repeats 20]
(solo12 needs ``pip install -e ".[robots]"``; it is skipped without Pinocchio)
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

PROBLEMS = Path(__file__).resolve().parents[1] / "problems"
SCENES = [("block_incline.py", {}), ("box_pushed.py", {}), ("painleve_klein.py", {}),
          ("painleve_rod.py", {}), ("painleve_rod_3d.py", {}), ("rod_at_rest.py", {}),
          ("zigzag.py", {}), ("zigzag.py", {"apexes": 4}), ("solo12.py", {})]


def per_call(fn, repeats: int) -> float:
    """Median seconds per call over ``repeats`` timings of enough calls to take ~2 ms."""
    fn()
    t = time.perf_counter()
    fn()
    number = max(1, int(2e-3 / max(time.perf_counter() - t, 1e-7)))
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t) / number)
    return statistics.median(times)


def main() -> None:
    import ncopt
    from ncopt.mechanics import rigorous, rigorous_reduction

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    rigorous.evaluate(ncopt.load_scene(PROBLEMS / "box_pushed.py")._function, [[1] * 7])

    head = (f"{'scene':<22} {'n':>3} {'k':>2} {'instr':>5} {'compile':>8} | "
            f"{'mech f64':>9} {'rigorous':>9} {'ratio':>7} | {'G,H,c f64':>9} "
            f"{'problem()':>9} {'rigorous':>9} {'ratio':>7} {'/problem':>8} | exact  bits")
    print(head)
    print("-" * len(head))
    ratios_mech, ratios_red = [], []
    for path, options in SCENES:
        label = path[:-3] + "".join(f",{k}={v}" for k, v in options.items())
        try:
            scene = ncopt.load_scene(PROBLEMS / path, **options)
        except ncopt.SceneError as exc:
            print(f"{label:<22} skipped: {exc}")
            continue
        f = scene._function  # the mechanics Function (the contract of Scene._assemble)
        pv = scene.parameter_vector({})
        t = time.perf_counter()
        rigorous.Program.of(f)
        compile_time = time.perf_counter() - t
        cs_fn = scene.contact_space_function()

        t_mech = per_call(lambda f=f, pv=pv: f(pv), args.repeats)
        t_mech_r = per_call(lambda f=f, pv=pv: rigorous.evaluate(f, [pv]), args.repeats)
        t_cs = per_call(lambda g=cs_fn, pv=pv: g(pv), args.repeats)
        t_prob = per_call(lambda s=scene: s.problem(), args.repeats)
        t_red_r = per_call(lambda f=f, pv=pv: rigorous_reduction.evaluate_contact_space(f, [pv]),
                           args.repeats)

        cs = rigorous_reduction.evaluate_contact_space(f, [pv])
        G = scene.problem().G
        m, r = rigorous.midpoints(cs.G), rigorous.radii(cs.G)
        ok = bool((np.abs(G - m) <= r + 1e-10 * max(1.0, np.abs(G).max())).all())
        ratios_mech.append(t_mech_r / t_mech)
        ratios_red.append(t_red_r / t_cs)
        n = len(scene.coordinate_names)
        print(f"{label:<22} {n:>3} {scene.k:>2} {f.n_instructions():>5} "
              f"{compile_time * 1e3:>6.2f}ms | {t_mech * 1e6:>7.1f}us {t_mech_r * 1e6:>7.0f}us "
              f"{t_mech_r / t_mech:>6.0f}x | {t_cs * 1e6:>7.1f}us {t_prob * 1e6:>7.0f}us "
              f"{t_red_r * 1e6:>7.0f}us {t_red_r / t_cs:>6.0f}x {t_red_r / t_prob:>7.1f}x | "
              f"{'yes' if cs.all_exact else 'no ':<5} {','.join(map(str, cs.precisions))}"
              f"{'' if ok else '  DIFFER'}")
    if ratios_mech:
        gm = float(np.exp(np.mean(np.log(ratios_mech))))
        gr = float(np.exp(np.mean(np.log(ratios_red))))
        print(f"\ngeometric mean time ratio rigorous / float: mechanics {gm:.0f}x, "
              f"contact space {gr:.0f}x (against CasADi's symbolic G, H, c)")


if __name__ == "__main__":
    main()
