"""One solution at peer speed: ``ncopt.solve(ncopt.LCP(M, q), method="lemke")`` against
QuantEcon's and Siconos' Lemke, per size k.

Peers
-----
* QuantEcon ``quantecon.optimize.lcp_lemke`` (numba, floats only, no verification):
  ``pip install -r benchmarks/requirements.txt``.
* Siconos ``siconos.numerics.lcp_lexicolemke`` (C, floats only): not on PyPI; Debian
  ships it for the system Python (``apt-get install python3-siconos``).  It runs in a
  subprocess of ``/usr/bin/python3`` (``--siconos-python``) that reads the same
  matrices from a temporary ``.npz`` file and times its own solves; when it cannot be
  imported the column is skipped and the script says why.

Problems: for each k, ``--per-k`` P-matrix LCPs (``M = G G^T / k + S - S^T + I / 10``,
S, G Gaussian, q Gaussian) and as many contact-like ones (the contact-space matrices of
random multibody systems, :func:`ncopt.studies.bench.multibody_problem`, as plain float
LCPs).

What is timed: for ncopt the user's whole call -- building the ``LCP`` (validation
included), ``solve`` with the compiled pivots, the rigorous float verification that
makes the answer exact, and the result objects; for QuantEcon ``lcp_lemke(M, q)``; for
Siconos ``LCP(M, q)``, its solver options and ``lcp_lexicolemke`` (and, separately, the
solve alone).  Every solver is warmed up first; each problem is timed in
``--repeats`` interleaved passes (a busy machine slows all alike), per problem the best
pass, per k the median over the problems.  Every ncopt answer is checked: a solution's
exact rational z and w (computed after the timing) must satisfy ``w = M z + q``,
``z, w >= 0``, ``z.w = 0`` exactly; a failure must be a secondary ray that QuantEcon
meets too.

The first call in a fresh process (numba's import and the loading of the cached machine
code) is measured in a subprocess; ``--cold`` also measures the compilation itself, in a
subprocess with an empty numba cache (once per installation; tens of seconds).

Run:  python benchmarks/bench_lemke.py [--per-k 10] [--repeats 7] [--cold]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from fractions import Fraction

import numpy as np

KS = (5, 10, 20, 30, 40)


def p_matrix(k: int, seed: int):
    """A P-matrix LCP: ``G G^T / k`` positive semidefinite plus a skew part plus ``I/10``
    is positive definite, hence P."""
    rng = np.random.default_rng(1000 + seed)
    G = rng.standard_normal((k, k))
    S = rng.standard_normal((k, k))
    return G @ G.T / k + (S - S.T) / 2 + 0.1 * np.eye(k), rng.standard_normal(k)


def contact_like(k: int, seed: int):
    from ncopt.studies.bench import multibody_problem

    lcp = multibody_problem(k, seed=seed).mapping().lcp()
    return np.array(lcp.M), np.array(lcp.q)


def problems(per_k: int):
    """``{k: [(kind, M, q), ...]}``."""
    return {k: [("P", *p_matrix(k, s)) for s in range(per_k)]
            + [("contact", *contact_like(k, s)) for s in range(per_k)] for k in KS}


_SICONOS = r"""
import json, sys, time
import numpy as np
import siconos.numerics as sn

data = np.load(sys.argv[1])
repeats = int(sys.argv[2])
out = {}
for key in sorted(data.files):
    if not key.startswith("M_"):
        continue
    tag = key[2:]
    M, q = data[key], data["q_" + tag]
    k = M.shape[0]

    def solve():
        lcp = sn.LCP(M, q)
        z, w = np.zeros(k), np.zeros(k)
        options = sn.SolverOptions(sn.SICONOS_LCP_LEMKE)
        return sn.lcp_lexicolemke(lcp, z, w, options), z, w

    solve()
    lcp = sn.LCP(M, q)
    options = sn.SolverOptions(sn.SICONOS_LCP_LEMKE)
    z, w = np.zeros(k), np.zeros(k)
    best = best_solve = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        info, z1, w1 = solve()
        t1 = time.perf_counter()
        sn.lcp_lexicolemke(lcp, z, w, options)
        t2 = time.perf_counter()
        best, best_solve = min(best, t1 - t0), min(best_solve, t2 - t1)
    out[tag] = (best, best_solve, int(info))
print(json.dumps(out))
"""


def siconos_times(data, repeats: int, python: str):
    """``({(k, i): (with construction, solve only, info)}, None)``, or ``(None, why)``."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "lcps.npz")
        arrays = {}
        for k, items in data.items():
            for i, (_, M, q) in enumerate(items):
                arrays[f"M_{k:03d}_{i:03d}"] = M
                arrays[f"q_{k:03d}_{i:03d}"] = q
        np.savez(path, **arrays)
        try:
            run = subprocess.run([python, "-c", _SICONOS, path, str(repeats)],
                                 capture_output=True, text=True, timeout=600)
        except (OSError, subprocess.TimeoutExpired) as exc:
            return None, f"{python} could not run it: {exc}"
    if run.returncode != 0:
        last = (run.stderr.strip().splitlines() or ["no output"])[-1]
        return None, f"{python} failed: {last}"
    raw = json.loads(run.stdout)
    return {(int(t[:3]), int(t[4:])): tuple(v) for t, v in raw.items()}, None


_FIRST = r"""
import time
t0 = time.perf_counter()
import numpy as np, ncopt
t1 = time.perf_counter()
lcp = ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]))
ncopt.solve(lcp, method="lemke")
t2 = time.perf_counter()
ncopt.solve(lcp, method="lemke")
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2)
"""

_FIRST_QE = r"""
import time
import numpy as np
t0 = time.perf_counter()
from quantecon.optimize import lcp_lemke
t1 = time.perf_counter()
lcp_lemke(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]))
t2 = time.perf_counter()
print(t1 - t0, t2 - t1, 0.0)
"""


def first_call(code: str, cache: str | None = None):
    """``(import, first call, second call)`` seconds in a fresh process (with numba's
    cache in ``cache`` when given)."""
    env = dict(os.environ)
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = cache
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env)
    return tuple(float(x) for x in run.stdout.split())


def exact_solution(M, q, sol) -> bool:
    """The exact z, w of ``sol`` satisfy the LCP exactly (Fractions of the float data)."""
    z, w = sol.exact, sol.exact_w
    k = len(q)
    Mf = [[Fraction(float(v)) for v in row] for row in M]
    for i in range(k):
        if z[i] < 0 or w[i] < 0 or z[i] * w[i] != 0:
            return False
        if w[i] != sum(Mf[i][j] * z[j] for j in range(k) if z[j]) + Fraction(float(q[i])):
            return False
    return True


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--per-k", type=int, default=10,
                    help="P-matrix and contact-like LCPs per k (each)")
    ap.add_argument("--repeats", type=int, default=7, help="timed interleaved passes")
    ap.add_argument("--cold", action="store_true",
                    help="also time the compilation (fresh process, empty numba cache)")
    ap.add_argument("--siconos-python", default="/usr/bin/python3",
                    help="a Python with siconos.numerics (Debian: python3-siconos)")
    args = ap.parse_args()
    try:
        from quantecon.optimize import lcp_lemke
    except ImportError:
        raise SystemExit("needs QuantEcon: pip install -r benchmarks/requirements.txt") \
            from None
    import ncopt

    data = problems(args.per_k)
    for items in data.values():  # warm-up (numba: compile or load the cache)
        for _, M, q in items[:1]:
            lcp_lemke(M, q)
            ncopt.solve(ncopt.LCP(M, q), method="lemke")

    ours, theirs, t_nc, t_qe = {}, {}, {}, {}
    for k, items in data.items():
        for i, (_, M, q) in enumerate(items):
            best_nc = best_qe = np.inf
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                res = lcp_lemke(M, q)
                t1 = time.perf_counter()
                sols = ncopt.solve(ncopt.LCP(M, q), method="lemke")
                t2 = time.perf_counter()
                best_qe, best_nc = min(best_qe, t1 - t0), min(best_nc, t2 - t1)
            ours[k, i], theirs[k, i], t_nc[k, i], t_qe[k, i] = sols, res, best_nc, best_qe
    sic, why = siconos_times(data, args.repeats, args.siconos_python)

    # every ncopt answer checked exactly (after the timing)
    bad = []
    for (k, i), sols in ours.items():
        _, M, q = data[k][i]
        if sols.status is ncopt.Status.SOLVED:
            if not exact_solution(M, q, sols[0]):
                bad.append((k, i, "not an exact solution"))
        elif not (sols.info.get("termination") == "ray" and not theirs[k, i].success):
            bad.append((k, i, sols.status.value))

    n = 2 * args.per_k
    print(f"Lemke, one solution: per k the median over {n} LCPs ({args.per_k} P-matrix, "
          f"{args.per_k} contact-like) of the best of {args.repeats} interleaved passes; "
          "microseconds per solve")
    head = f"{'k':>4} {'quantecon':>10} {'ncopt':>8} {'ncopt/qe':>9}"
    if sic is not None:
        head += f" {'siconos':>8} {'(solve)':>8} {'ncopt/sic':>10}"
    print(head + f" {'solved ncopt/qe':>16} {'pivots':>7}")
    for k, items in data.items():
        keys = [(k, i) for i in range(len(items))]
        qe = np.median([t_qe[x] for x in keys]) * 1e6
        nc = np.median([t_nc[x] for x in keys]) * 1e6
        row = f"{k:4d} {qe:10.1f} {nc:8.1f} {nc / qe:8.2f}x"
        if sic is not None:
            s_all = np.median([sic[x][0] for x in keys]) * 1e6
            s_solve = np.median([sic[x][1] for x in keys]) * 1e6
            row += f" {s_all:8.1f} {s_solve:8.1f} {nc / s_all:9.2f}x"
        solved = sum(ours[x].status is ncopt.Status.SOLVED for x in keys)
        qe_ok = sum(bool(theirs[x].success) for x in keys)
        piv = int(np.median([ours[x].info.get("pivots", 0) for x in keys]))
        print(row + f" {solved:>9d}/{qe_ok:<6d} {piv:7d}")
    if sic is None:
        print(f"  siconos: skipped ({why})")
    else:
        print("  siconos: LCP(M, q) + SolverOptions + lcp_lexicolemke; (solve): "
              "lcp_lexicolemke alone")
    print(f"  ncopt answers checked exactly: {len(ours) - len(bad)} of {len(ours)} "
          "(a solution exact, or a secondary ray QuantEcon meets too)")
    for b in bad:
        print("    FAILED CHECK:", b)

    imp, first, second = first_call(_FIRST)
    print(f"first call in a fresh process (numba cache warm): import ncopt {imp:.2f} s, "
          f"first solve {first:.2f} s, second {second * 1e6:.0f} us")
    imp, first, _ = first_call(_FIRST_QE)
    print(f"  quantecon, likewise: import {imp:.2f} s, first lcp_lemke {first:.2f} s")
    if args.cold:
        with tempfile.TemporaryDirectory() as cache:
            imp, first, second = first_call(_FIRST, cache)
        print(f"first call with an empty numba cache (compiles; once per installation): "
              f"{first:.1f} s")
    if bad:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
