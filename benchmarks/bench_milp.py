"""Complete search at k = 28 to 100: ncopt's MILP against the plain cvxpy formulation.

Problems: contact-like LCPs from random mechanics (:func:`ncopt.studies.bench.multibody_problem`):
a system with n = k + 4 generalized coordinates, an SPD mass matrix C (condition number
100), k unilateral sliding contacts with random unit normals J and tangents T, friction
coefficients uniform in [0, mu_max] and random slip directions, so that

    M = J C^-1 J^T - J C^-1 T^T diag(mu_j s_j),   q = J C^-1 Q

(the contact-space matrix with its friction part; the paper's (1.4) for k contacts).

Baseline ("plain"): the homogenised program written in cvxpy and solved by HiGHS,

    max t  s.t.  w = M z + t q,  sum(z) + sum(w) + t = 1,  z <= b,  w <= 1 - b,
                 z, w, t >= 0,  b binary,

re-solved with one more no-good cut ``sum_{b_i=1} (1 - b_i) + sum_{b_i=0} b_i >= 1`` per
pattern found, until infeasible.  ncopt: ``ncopt.solve(lcp, method="milp")`` -- the same
program, solved by its own branch and bound (complementarity branching, LP relaxations
warm-started in one HiGHS instance, pruning only with checked Farkas certificates,
exact decision of every leaf).  Both run in this process, on the same problems; the
script prints both times, the ratio (issue #5: at most 1/2 at k = 28), the k = 40
times (target: within 10 s) and, for each size in ``--large`` (default 60 and 100), the
time to a proven-complete list or the limit ``--limit`` (issue #12: k = 60 within 60 s),
with the nodes explored.  Every prune is a proof for the exact data (issue #9): the
``proofs`` column says how many nodes each kind of certificate closed, and ``complete by``
whether the tree was exhausted or the one solution found was proven unique
(``ncopt/solvers/_milp_unique.py``, tried after 4000 nodes).  One-off costs (imports,
compiled code, the first use of scipy.optimize and SCS) are paid by an untimed warm-up
and printed apart.

``--stress N`` instead tallies N cases of each stress family of
``tests/test_stress_milp.py`` (both engines): decided exactly (complete and right) or
honestly incomplete; any broken invariant stops the script with the failing case.

``--estimate DIVES`` adds, for each ``--large`` problem, Knuth's estimate of the size of
the search tree without the quadratic (``ncopt/solvers/_milp_estimate.py``: the mean of
DIVES random root-to-leaf dives, unbiased) and the time its LP solves alone would take:
how far a tree search is from a proof when the uniqueness proof does not close it.

Run:  python benchmarks/bench_milp.py [--k 28] [--k40 40] [--large 60 100] [--limit 60]
                                      [--instances 3] [--seed 0] [--stress N]
                                      [--estimate DIVES]
      (issue 20's k = 100 goal in one run with the k = 28 ratio:
       python benchmarks/bench_milp.py --k40 0 --large 100 --limit 120)
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def plain_cvxpy(M: np.ndarray, q: np.ndarray, time_limit: float = 600.0):
    """The baseline: homogenised MILP in cvxpy + HiGHS, restarted with no-good cuts.

    Returns ``(number of patterns with t > 1e-9, number of MILP solves, finished)``.
    """
    import cvxpy as cp

    k = len(q)
    z = cp.Variable(k, nonneg=True)
    w = cp.Variable(k, nonneg=True)
    t = cp.Variable(nonneg=True)
    b = cp.Variable(k, boolean=True)
    cons = [w == M @ z + t * q, cp.sum(z) + cp.sum(w) + t == 1, z <= b, w <= 1 - b]
    found, solves = 0, 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < time_limit:
        prob = cp.Problem(cp.Maximize(t), cons)
        prob.solve(solver=cp.HIGHS)
        solves += 1
        if prob.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            return found, solves, True
        pattern = np.round(b.value).astype(bool)
        if float(t.value) > 1e-9:
            found += 1
        ones = np.flatnonzero(pattern)
        zeros = np.flatnonzero(~pattern)
        cut = 0
        if ones.size:
            cut = cut + cp.sum(1 - b[ones])
        if zeros.size:
            cut = cut + cp.sum(b[zeros])
        cons.append(cut >= 1)
    return found, solves, False


def warm_scs() -> None:
    """SCS through cvxpy once, on ``max t`` with ``[[1, t], [t, 1]] >> 0`` (t = 1): the
    imports and set-up the uniqueness proof's first SDP would otherwise pay."""
    import warnings

    import cvxpy as cp

    X = cp.Variable((2, 2), symmetric=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cp.Problem(cp.Maximize(X[0, 1]), [X >> 0, cp.diag(X) == 1]).solve(solver=cp.SCS)


def contact_lcp(k: int, seed: int, mu_max: float):
    import ncopt.studies.bench

    return ncopt.studies.bench.multibody_problem(k=k, cond=1e2, mu_max=mu_max, seed=seed).lcp()


def main() -> None:
    import ncopt

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k", type=int, default=28)
    ap.add_argument("--k40", type=int, default=40, help="0: skip")
    ap.add_argument("--instances", type=int, default=3)
    ap.add_argument("--mu-max", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--large", type=int, nargs="*", default=[60, 100])
    ap.add_argument("--limit", type=float, default=60.0)
    ap.add_argument("--stress", type=int, default=0)
    ap.add_argument("--estimate", type=int, default=0, metavar="DIVES",
                    help="also estimate each --large tree's size from DIVES random dives")
    args = ap.parse_args()
    if args.stress:
        return stress(args.stress)

    print(f"contact-like LCPs from random mechanics, mu in [0, {args.mu_max}]")
    # one-off costs are paid once per process, untimed below and reported apart, so the
    # ratio compares the two searches, not which one happens to run first: the imports
    # of cvxpy, HiGHS and flint, loading numba's cached machine code (Lemke), and every
    # import a timed search would pay on its first use -- scipy.optimize (the NNLS of
    # the quadratic node test, 0.3 s; cuts="on" reaches it on a small problem) and SCS
    # through cvxpy (the uniqueness proof's SDP; a 2 x 2 one here)
    small = contact_lcp(8, 10 ** 6, args.mu_max)
    t0 = time.perf_counter()
    plain_cvxpy(small.M, small.q)
    t_warm_plain = time.perf_counter() - t0
    t0 = time.perf_counter()
    ncopt.solve(small, method="milp")
    ncopt.solve(small, method="milp", cuts="on")
    warm_scs()
    t_warm_ours = time.perf_counter() - t0
    print(f"one-off start-up, a k = 8 problem first (untimed below; ncopt: imports of "
          f"scipy.optimize and SCS included): plain {t_warm_plain:.2f} s, "
          f"ncopt {t_warm_ours:.2f} s")
    print(f"k = {args.k}: ncopt milp vs plain cvxpy/HiGHS homogenised MILP with no-good cuts")
    print(f"{'seed':>4} {'solutions':>9} {'plain s':>9} {'(solves)':>8} {'ncopt s':>8} "
          f"{'nodes':>7} {'ratio':>7}")
    ratios = []
    for i in range(args.instances):
        seed = args.seed + i
        lcp = contact_lcp(args.k, seed, args.mu_max)
        t0 = time.perf_counter()
        n_plain, solves, finished = plain_cvxpy(lcp.M, lcp.q)
        t_plain = time.perf_counter() - t0
        t0 = time.perf_counter()
        res = ncopt.solve(lcp, method="milp")
        t_ours = time.perf_counter() - t0
        ratios.append(t_ours / t_plain)
        note = "" if finished and res.complete and n_plain == res.count else \
            f"  (plain finished={finished}, found {n_plain}; ncopt complete={res.complete})"
        print(f"{seed:>4} {res.count:>9} {t_plain:>9.2f} {solves:>8} {t_ours:>8.2f} "
              f"{res.info['nodes']:>7} {ratios[-1]:>7.3f}{note}")
    gm = float(np.exp(np.mean(np.log(ratios))))
    print(f"time ratio ncopt / plain at k = {args.k} (geometric mean): {gm:.3f}  "
          f"(issue 5: <= 0.5; issue 20: <= 0.15)")
    if args.k40:
        print(f"k = {args.k40}: ncopt milp, time to a proven-complete list (target <= 10 s)")
    times = []
    for i in range(args.instances if args.k40 else 0):
        seed = args.seed + i
        lcp = contact_lcp(args.k40, seed, args.mu_max)
        t0 = time.perf_counter()
        res = ncopt.solve(lcp, method="milp")
        times.append(time.perf_counter() - t0)
        print(f"  seed {seed}: {res.count} solution(s), complete={res.complete}, "
              f"{res.info['nodes']} nodes, {times[-1]:.2f} s")
    if times:
        print(f"k = {args.k40}: median {float(np.median(times)):.2f} s, max {max(times):.2f} s")
    for k in args.large:
        print(f"k = {k}: ncopt milp, time to a proven-complete list (limit {args.limit:g} s; "
              f"targets: k = 60 in 60 s, issue 12; k = 100 in 120 s, issue 20)")
        for i in range(args.instances):
            seed = args.seed + i
            lcp = contact_lcp(k, seed, args.mu_max)
            t0 = time.perf_counter()
            res = ncopt.solve(lcp, method="milp", time_limit=args.limit)
            took = time.perf_counter() - t0
            done = (f"proven complete by {res.info['complete_by']}" if res.complete
                    else f"NOT complete ({res.status.value})")
            print(f"  seed {seed}: {res.count} solution(s), {done}, {res.info['nodes']} nodes, "
                  f"proofs {res.info['proofs']}, {took:.2f} s")
            if args.estimate:
                tree_estimate(lcp, args.estimate)


def tree_estimate(lcp, dives: int) -> None:
    """Print Knuth's estimate of the cuts="off" tree (``_milp_estimate``) and the time
    its LP solves would take at the dives' own rate of LP solves."""
    from ncopt.solvers._milp_estimate import estimate_tree

    t0 = time.perf_counter()
    e = estimate_tree(lcp, dives)
    rate = e["lp_solves"] / (time.perf_counter() - t0)
    print(f"    tree estimate (cuts='off', {e['dives']} dives): {e['mean']:.3g} +- "
          f"{e['stderr']:.2g} nodes (median dive {e['median']:.3g}, depth "
          f"{e['depth_min']}-{e['depth_max']}); at {rate:.0f} LP solves/s: "
          f"{e['mean'] / rate:.3g} s")


def stress(n: int) -> None:
    """Tally the stress families of tests/test_stress_milp.py (both engines)."""
    import collections
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    import test_stress_milp as fam

    rng = np.random.default_rng(12345)
    families = {
        "power_of_two_scaled": lambda i: fam.power_of_two_scaled(i, int(rng.integers(-1074, 1020))),
        "row_column_scaled": lambda i: fam.row_column_scaled(i, int(rng.integers(0, 1001))),
        "near_singular": lambda i: fam.near_singular(i, int(rng.integers(-4, 5))),
        "one_ulp_from_singular": lambda i: fam.one_ulp_from_singular(i, 2 + i % 3),
        "mixed_150": fam.mixed_150,
    }
    tally = collections.Counter()
    for name, make in families.items():
        for i in range(n):
            lcp = make(i)
            for engine in ("bnb", "highs"):
                try:
                    tally[name, engine, fam.check_invariants(lcp, engine)] += 1
                except OverflowError:  # an exact z or w beyond the float range (issue 9.1)
                    tally[name, engine, "OverflowError reporting the result"] += 1
    print(f"stress families, {n} cases each: outcome per engine")
    for (name, engine, outcome), count in sorted(tally.items()):
        print(f"  {name:<22} {engine:<6} {outcome:<36} {count}")


if __name__ == "__main__":
    main()
