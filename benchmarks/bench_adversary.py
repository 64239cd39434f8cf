"""Worst loads beyond the cell enumeration: ncopt's search against random sampling.

Problems: contact-like LCPs from random mechanics (:func:`ncopt.studies.bench.multibody_problem`,
``mu_max`` 3 so that the matrices are far from P), k = 5, 10, 20 by default, and the
zigzag scene (``problems/zigzag.py``, 4 apexes, mu = 5: the issue-12 case that used to
run 15 minutes without an answer).

Baseline ("sampling"): random unit loads, each solved by a complete exact method
(enumeration for k <= 12, else the MILP), for the same wall-clock budget; it reports the
largest count seen.  ncopt: ``adversarial_loads(prob, time_limit=T)`` -- sampled loads
(random directions and points inside random complementary cones), then pattern MILPs,
each load polished and verified exactly.  Both run in this process on the same
problems; the script prints the largest verified count each finds, the margin of
ncopt's load, the times, and ``classify``'s answer for the zigzag at max_k = 5.

Run:  python benchmarks/bench_adversary.py [--k 5 10 20] [--time-limit 20] [--seed 0]
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def sampling(lcp, budget: float, seed: int) -> tuple[int, int]:
    """(largest count seen, loads solved) by random unit loads within ``budget`` seconds."""
    import ncopt

    rng = np.random.default_rng(seed)
    method = "enumerate" if lcp.k <= 12 else "milp"
    best, n = 0, 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < budget:
        q = rng.standard_normal(lcp.k)
        sols = ncopt.solve(lcp.with_q(q / np.linalg.norm(q)), method=method)
        n += 1
        if sols.complete and sols.count != float("inf"):
            best = max(best, sols.count)
    return best, n


def main(argv=None) -> int:
    import ncopt
    from ncopt.studies.bench import multibody_problem

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--k", type=int, nargs="+", default=[5, 10, 20])
    p.add_argument("--time-limit", type=float, default=20.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--zigzag", action=argparse.BooleanOptionalAction, default=True)
    args = p.parse_args(argv)

    ncopt.adversarial_loads(ncopt.LCP([[-1.0]], [0.0]))  # warm up the imports
    print(f"{'k':>3} {'sampling':>9} {'ncopt':>6} {'margin':>10} {'time s':>7}  verified")
    for k in args.k:
        prob = multibody_problem(k, mu_max=3.0, seed=args.seed + k)
        lcp = prob.lcp()
        t0 = time.perf_counter()
        adv = ncopt.adversarial_loads(prob, time_limit=args.time_limit, seed=args.seed)
        elapsed = time.perf_counter() - t0
        base, _ = sampling(lcp, elapsed, args.seed)
        m = adv.multiple
        count = 0 if m is None else m.count
        margin = float("nan") if m is None else m.margin
        print(f"{k:3d} {base:9d} {count:6d} {margin:10.3g} {elapsed:7.1f}  {adv.verify()}")
    if args.zigzag:
        prob = ncopt.load_scene("problems/zigzag.py", apexes=4).problem(mu=5.0)
        t0 = time.perf_counter()
        s = ncopt.classify(prob, max_k=5)
        print(f"zigzag apexes=4 mu=5 classify --max-k 5: {time.perf_counter() - t0:.1f} s: "
              f"{s.summary()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
