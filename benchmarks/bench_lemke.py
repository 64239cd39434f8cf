"""One solution at peer speed: ``ncopt.solve(lcp, method="lemke")`` against QuantEcon.

QuantEcon's ``quantecon.optimize.lcp_lemke`` (numba-compiled Lemke, floats only, no
verification) is the reference.  Both run on the same 60 contact-like LCPs, k = 5..40
(the contact-space matrices of random multibody systems, ``ncopt.studies.bench.multibody_problem``,
as plain float LCPs), in one process, after one warm-up call each (numba compiles on
first use).  ncopt's time is the user's path -- ``ncopt.solve`` with everything it
does: equilibration, compiled pivots, the rigorous float verification that makes the
answer exact, and the result objects.  The script prints the ratio of total times
(issue 12.5: within 10x, aim 3x) and checks that every ncopt solution is exact and
solves the problem.

Run:  python benchmarks/bench_lemke.py [--repeats 5]
(needs ``pip install -r benchmarks/requirements.txt``)
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def problems(n: int = 60, k_min: int = 5, k_max: int = 40):
    """The benchmark LCPs: ``(k, M, q)``, k spread evenly over [k_min, k_max]."""
    from ncopt.studies.bench import multibody_problem

    out = []
    for i in range(n):
        k = k_min + ((k_max - k_min) * i) // (n - 1)
        lcp = multibody_problem(k, seed=i).mapping().lcp()
        out.append((k, np.array(lcp.M), np.array(lcp.q)))
    return out


def main() -> None:
    import ncopt

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7, help="timed passes over the 60 LCPs")
    args = ap.parse_args()
    try:
        from quantecon.optimize import lcp_lemke
    except ImportError:
        raise SystemExit("needs QuantEcon: pip install -r benchmarks/requirements.txt") \
            from None
    data = problems()
    lcp_lemke(data[0][1], data[0][2])  # compile
    ncopt.solve(ncopt.LCP(data[0][1], data[0][2]), method="lemke")

    # Interleaved: each problem is solved by both, one right after the other, in every
    # pass (so a busy machine slows both alike); per problem the best of the passes.
    n = len(data)
    best_qe = np.full(n, np.inf)
    best_nc = np.full(n, np.inf)
    ours: list = [None] * n
    theirs: list = [None] * n
    for _ in range(args.repeats):
        lcps = [ncopt.LCP(M, q) for _, M, q in data]  # fresh objects: no per-problem cache
        for i, (_, M, q) in enumerate(data):
            t0 = time.perf_counter()
            theirs[i] = lcp_lemke(M, q)
            t1 = time.perf_counter()
            ours[i] = ncopt.solve(lcps[i], method="lemke")
            t2 = time.perf_counter()
            best_qe[i] = min(best_qe[i], t1 - t0)
            best_nc[i] = min(best_nc[i], t2 - t1)
    best = {"quantecon": float(best_qe.sum()), "ncopt": float(best_nc.sum())}

    solved = sum(s.status is ncopt.Status.SOLVED for s in ours)
    qe_ok = sum(bool(r.success) for r in theirs)
    exact = sum(1 for s in ours for sol in s if sol.exact is not None)
    worst = max((s.residual for s in ours if s.count), default=0.0)
    print(f"60 contact-like LCPs, k = 5..40, per problem the best of {args.repeats} "
          "interleaved passes")
    print(f"  quantecon lcp_lemke : {best['quantecon'] * 1e3:8.2f} ms  ({qe_ok} solved)")
    print(f"  ncopt lemke (exact) : {best['ncopt'] * 1e3:8.2f} ms  ({solved} solved, "
          f"{exact} exact, worst residual {worst:.1e})")
    print(f"  ratio ncopt / quantecon: {best['ncopt'] / best['quantecon']:.2f}x")
    by_k = {}
    for (k, _, _), s in zip(data, ours, strict=True):
        by_k.setdefault(k // 10 * 10, []).append(s.info.get("pivots", 0))
    print("  pivots per size class:", {f"{k}-{k + 9}": int(np.mean(v)) for k, v in
                                       sorted(by_k.items())})


if __name__ == "__main__":
    main()
