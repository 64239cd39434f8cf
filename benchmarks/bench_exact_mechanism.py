"""Cost of deciding for the exact mechanism (issue 19) against the float data's path.

A scene's problem carries its float mechanics (the fast path) and, since issue 19, the
scene's CasADi mechanics evaluated at the parameters' exact values (exact rationals, or
Arb enclosures with sin/cos/sqrt), on which every decision is taken.  This script times,
in one run, alternately:

* a single solve and a certify of a fresh problem (the exact data computed on first use)
  for Painleve's rod (sin/cos: enclosed, decisions confirmed on balls), the disk (exact,
  sticking) and Solo-12 (URDF: exact from Pinocchio's floats), with the exact source
  (``scene.problem(...)``) and without it (the same problem with ``exact_mechanics=None``:
  the floats' exact values are the data, the path before issue 19);
* a 1000 x 1000 certify sweep of the rod over (mu, theta): batched floats, the cells
  within the margin of a boundary redone per point (now rigorously); the per-point cost
  of those cells with and without the exact source gives the ratio.

and first, the cost of the exact data of a mechanism-derived LCP, ``lcp.exact`` (the exact
reduction of the mechanics, ``reduce_mechanics`` with ``numbers=EXACT``, and the LCP (3.2)
of its mapping), per instance of the MILP benchmark's multibody problem
(:func:`ncopt.studies.bench.multibody_problem`, cond 1e2, mu_max 1) at each k: the median
over fresh instances, flint's import taken before the first.  Beyond 32 coordinates the
exact data are the float mapping's values (``ContactProblem.EXACT_REDUCTION_MAX``).

Run:  python benchmarks/bench_exact_mechanism.py [--n 1000] [--repeats 3]
          [--lcp-k 8 16 28 40] [--lcp-only]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).parents[1]


def best(fn, repeats):
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return min(out)


def lcp_exact_times(ks, instances: int) -> None:
    """Per-instance seconds of ``lcp.exact`` of fresh multibody LCPs (median)."""
    from ncopt.studies.bench import multibody_problem

    _ = multibody_problem(k=2, seed=0).lcp().exact  # flint's import, once
    print(f"lcp.exact of a multibody problem (cond 1e2, mu_max 1), median of {instances} "
          "fresh instances")
    print(f"{'k':>4s} {'n':>4s} {'exactness':9s} {'seconds':>9s}")
    for k in ks:
        ts = []
        for seed in range(instances):
            prob = multibody_problem(k=k, cond=1e2, mu_max=1.0, seed=seed)
            lcp = prob.lcp()
            t0 = time.perf_counter()
            lcp.exact  # noqa: B018 (computed on first access)
            ts.append(time.perf_counter() - t0)
        source = "mechanics" if prob.exact_from_mechanics else "floats"
        print(f"{k:4d} {prob.mechanics['C'].shape[0]:4d} {source:9s} "
              f"{float(np.median(ts)):9.4f}")


def main() -> None:
    import ncopt

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--lcp-k", type=int, nargs="*", default=[8, 16, 28, 40])
    ap.add_argument("--lcp-instances", type=int, default=5)
    ap.add_argument("--lcp-only", action="store_true",
                    help="only the lcp.exact figures")
    args = ap.parse_args()
    lcp_exact_times(args.lcp_k, args.lcp_instances)
    if args.lcp_only:
        return
    print()
    cases = [("painleve_rod", {"theta": math.atan(2), "mu": 1.2}),
             ("disk_floor", {"mu": 0.3}),
             ("solo12", {})]
    print("single problem (fresh each time): seconds, best of", args.repeats)
    print(f"{'scene':14s} {'exactness':9s} {'solve float':>11s} {'solve exact':>11s} "
          f"{'ratio':>6s} {'certify float':>13s} {'certify exact':>13s} {'ratio':>6s}")
    for name, params in cases:
        try:
            scene = ncopt.load_scene(ROOT / "problems" / f"{name}.py")
        except ncopt.SceneError as exc:  # Solo-12 needs Pinocchio
            print(f"{name:14s} skipped: {exc}")
            continue
        exactness = scene.problem(**params).exactness

        def fresh(exact: bool, scene=scene, params=params):
            prob = scene.problem(**params)
            return prob if exact else dataclasses.replace(prob, exact_mechanics=None)

        ts = {(what, exact): best(lambda w=what, e=exact: (
            ncopt.solve if w == "solve" else ncopt.certify)(fresh(e)), args.repeats)
              for what in ("solve", "certify") for exact in (False, True)}
        print(f"{name:14s} {exactness:9s} {ts['solve', False]:11.4f} {ts['solve', True]:11.4f} "
              f"{ts['solve', True] / ts['solve', False]:6.2f} {ts['certify', False]:13.4f} "
              f"{ts['certify', True]:13.4f} {ts['certify', True] / ts['certify', False]:6.2f}")

    rod = ncopt.load_scene(ROOT / "problems" / "painleve_rod.py")
    mu = np.linspace(0.5, 3.0, args.n)
    theta = np.linspace(0.2, 1.4, args.n)
    t0 = time.perf_counter()
    ds = ncopt.sweep(rod, grid={"mu": mu, "theta": theta}, what="certify", progress=False)
    t_sweep = time.perf_counter() - t0
    undecided = int(np.isnan(ds.is_p.values).sum())
    # the per-point cost of a borderline cell, with and without the exact source
    pts = [(float(m), float(t)) for m, t in zip(mu[::97], theta[::89], strict=False)]

    def per_point(exact: bool):
        for m, t in pts:
            prob = rod.problem(mu=m, theta=t)
            ncopt.certify(prob if exact else dataclasses.replace(prob, exact_mechanics=None))

    tf = best(lambda: per_point(False), args.repeats) / len(pts)
    te = best(lambda: per_point(True), args.repeats) / len(pts)
    redone = ds.attrs.get("exact_points", None)
    print(f"\n{args.n} x {args.n} certify sweep of painleve_rod over (mu, theta): "
          f"{t_sweep:.2f} s, {undecided} cells undecided (NaN), redone per point: {redone}")
    print(f"  per-point certify of a borderline cell: float data {tf * 1e3:.2f} ms, exact "
          f"mechanism {te * 1e3:.2f} ms (ratio {te / tf:.2f})")
    if isinstance(redone, int | np.integer):
        base = t_sweep - redone * te
        print(f"  the sweep with float per-point data would take ~{base + redone * tf:.2f} s: "
              f"ratio {t_sweep / (base + redone * tf):.3f}")


if __name__ == "__main__":
    main()
