"""All Nash equilibria of random bimatrix games: ncopt against lrsnash, one to one.

A game with payoffs A (rows), B (columns), integers 1..100, is the LCP
``M = [[0, A'], [B'^T, 0]]``, ``q = -1`` with costs ``A' = 101 - A``, ``B' = 101 - B``;
its solutions ``z = (x', y')`` are the equilibria ``(x'/sum x', y'/sum y')``.  lrsnash
(Debian package ``lrslib``: exact vertex enumeration in C with GMP; a peer, not a
dependency -- skipped when not installed) lists the *extreme* equilibria, the pairs of
vertices of the best-response polytopes; ncopt's ``solve(LCP(M, q))`` with the default
``method="auto"`` lists the extreme solutions too (with ``count = inf`` when some lie on
a continuum, as payoff ties make them).  For each game the two lists are compared
exactly (rationals), one to one.  (lrsnash prints a degenerate game's equilibria in
groups: every player-1 strategy of a group with every player-2 strategy of it.)

Degenerate games (payoffs 1..3, ties everywhere; always run): the solution set is a
union of convex pieces, ``Solutions.pieces``; the vertices of the pieces, normalised,
must be exactly lrsnash's extreme equilibria.  Printed per m: games that agree, games
with a continuum, pieces and components, and the time of the description
(``info["pieces"]["time"]``) beside the method's and lrsnash's.

Times: lrsnash is run as a subprocess, so its wall time includes its process start
(about 1-2 ms); its own reported CPU time (user + system, the ``*0.059u 0.004s`` line) is
printed beside it.  ncopt's time is the wall time of ``solve`` in this process, after one
warm-up solve that loads the compiled kernels (numba, once per process: about a second;
printed).  Per m the medians over ``--games`` seeded games and the ratio of the medians.

``--crossover`` also times enumeration against the MILP on contact-like LCPs (the
family of ``bench_milp.py``) at k = 8..22: the crossover ``method="auto"`` uses
(``ncopt.solvers.AUTO_ENUMERATE_MAX_K``).  And always: ``method="enumerate"`` on game
LCPs at k = 16 and 20 (m = 8, 10).

Run:  python benchmarks/bench_games.py [--games 5] [--large] [--crossover] [--seed 0]
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from fractions import Fraction
from pathlib import Path

import numpy as np

import ncopt


def game(m: int, seed: int):
    rng = np.random.default_rng(seed)
    return rng.integers(1, 101, (m, m)), rng.integers(1, 101, (m, m))


def game_lcp(A, B):
    m, n = A.shape
    M = np.block([[np.zeros((m, m)), 101 - A], [(101 - B).T, np.zeros((n, n))]])
    return ncopt.LCP(M.astype(float), -np.ones(m + n))


def equilibria_of(sols, m: int) -> set:
    """Exact normalised equilibria (x, y) of ncopt's solutions."""
    out = set()
    for s in sols:
        z = [Fraction(v) for v in s.exact]
        sx, sy = sum(z[:m]), sum(z[m:])
        out.add((tuple(v / sx for v in z[:m]), tuple(v / sy for v in z[m:])))
    return out


def is_equilibrium(A, B, x, y) -> bool:
    """Exactly: every row x plays is a best reply to y, every column y plays to x."""
    m, n = A.shape
    ay = [sum(int(A[i, j]) * y[j] for j in range(n)) for i in range(m)]
    xb = [sum(int(B[i, j]) * x[i] for i in range(m)) for j in range(n)]
    return (all(ay[i] == max(ay) for i in range(m) if x[i] > 0)
            and all(xb[j] == max(xb) for j in range(n) if y[j] > 0))


def lrsnash(A, B, folder: Path):
    """``(equilibria, wall seconds, reported cpu seconds)`` of lrsnash on the game."""
    m, n = A.shape
    path = folder / f"game_{m}.txt"
    rows = [f"{m} {n}", ""] + [" ".join(map(str, r)) for r in A] + [""] + [
        " ".join(map(str, r)) for r in B]
    path.write_text("\n".join(rows) + "\n")
    t0 = time.perf_counter()
    out = subprocess.run(["lrsnash", str(path)], capture_output=True, text=True,
                         check=True).stdout
    wall = time.perf_counter() - t0
    cpu = re.search(r"\*([\d.]+)u\s+([\d.]+)s", out)
    cpu = float(cpu.group(1)) + float(cpu.group(2)) if cpu else float("nan")
    # Output groups (separated by blank lines): one or more "2 y... payoff" lines, then
    # one or more "1 x... payoff" lines; in a degenerate game a group lists several of
    # either, and every x of the group pairs with every y of it.
    found, ys, xs = set(), [], []

    def flush():
        found.update((x, y) for x in xs for y in ys)
        xs.clear()
        ys.clear()

    for line in out.splitlines():
        parts = line.split()
        if not parts:
            flush()
            continue
        if parts[0] not in ("1", "2"):
            continue
        vals = [Fraction(v) for v in parts[1:]]
        if parts[0] == "2":  # player 2's strategy (then player 1's payoff)
            if xs:
                flush()
            ys.append(tuple(vals[:n]))
        else:  # player 1's strategy
            xs.append(tuple(vals[:m]))
    flush()
    return found, wall, cpu


def run_games(ms, games: int, seed: int, have_lrs: bool) -> None:
    print(f"{'m':>3s} {'lrsnash s':>10s} {'(own cpu)':>10s} {'ncopt s':>9s} {'ratio':>7s} "
          f"{'(vs cpu)':>8s} {'agree':>6s} {'continua':>8s}  equilibria")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for m in ms:
            t_lrs, t_cpu, t_nc, agree, cont, counts = [], [], [], 0, 0, []
            for g in range(games):
                A, B = game(m, seed + 1000 * m + g)
                lcp = game_lcp(A, B)
                t0 = time.perf_counter()
                sols = ncopt.solve(lcp)
                t_nc.append(time.perf_counter() - t0)
                assert sols.complete, sols.summary()
                ours = equilibria_of(sols, m)
                assert len(ours) == len(sols)  # each point once
                cont += sols.count == float("inf")
                counts.append(len(ours))
                if have_lrs:
                    theirs, wall, cpu = lrsnash(A, B, folder)
                    t_lrs.append(wall)
                    t_cpu.append(cpu)
                    extra = ours - theirs
                    if theirs == ours:
                        agree += 1
                    else:
                        print(f"   m = {m}, game {g}: the lists DIFFER: {len(ours)} vs "
                              f"{len(theirs)} (missing {len(theirs - ours)}, extra "
                              f"{len(extra)})")
            nc = statistics.median(t_nc)
            if have_lrs:
                lw, lc = statistics.median(t_lrs), statistics.median(t_cpu)
                print(f"{m:3d} {lw:10.4f} {lc:10.4f} {nc:9.4f} {nc / lw:7.2f} "
                      f"{nc / max(lc, 1e-3):8.2f} {agree:>3d}/{games:<2d} {cont:8d}  {counts}")
            else:
                print(f"{m:3d} {'-':>10s} {'-':>10s} {nc:9.4f} {'-':>7s} {'-':>8s} {'-':>6s} "
                      f"{cont:8d}  {counts}")


def normalised(z, m: int) -> tuple:
    z = [Fraction(v) for v in z]
    sx, sy = sum(z[:m]), sum(z[m:])
    return tuple(v / sx for v in z[:m]), tuple(v / sy for v in z[m:])


def run_degenerate(ms, games: int, seed: int, have_lrs: bool) -> None:
    """Tie-rich games: the vertices of the pieces are lrsnash's extreme equilibria."""
    print(f"\ndegenerate games (payoffs 1..3), {games} per m: vertices of Solutions.pieces "
          "against lrsnash's extreme equilibria")
    print(f"{'m':>3s} {'agree':>6s} {'continua':>8s} {'pieces':>7s} {'compon.':>7s} "
          f"{'dims':>14s} {'lrsnash s':>10s} {'method s':>9s} {'pieces s':>9s}")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for m in ms:
            agree, cont, npieces, ncomp, dims = 0, 0, 0, 0, set()
            t_lrs, t_method, t_pieces = [], [], []
            for g in range(games):
                rng = np.random.default_rng(seed + 5000 + 100 * m + g)
                A, B = rng.integers(1, 4, (m, m)), rng.integers(1, 4, (m, m))
                lcp = game_lcp(A, B)
                t0 = time.perf_counter()
                sols = ncopt.solve(lcp)
                wall = time.perf_counter() - t0
                assert sols.complete and sols.pieces_complete, sols.summary()
                pts = ([v for p in sols.pieces for v in p.vertices] if sols.pieces
                       else [s.exact for s in sols])
                ours = {normalised(z, m) for z in pts}
                assert all(is_equilibrium(A, B, *e) for e in ours)
                described = sols.info.get("pieces", {}).get("time", 0.0)
                t_method.append(wall - described)
                t_pieces.append(described)
                cont += sols.count == float("inf")
                npieces += len(sols.pieces)
                ncomp += len(sols.components)
                dims |= {p.dimension for p in sols.pieces}
                if have_lrs:
                    theirs, lw, _ = lrsnash(A, B, folder)
                    t_lrs.append(lw)
                    if theirs == ours:
                        agree += 1
                    else:
                        print(f"   m = {m}, game {g}: DIFFER: {len(ours)} vertices vs "
                              f"{len(theirs)} (missing {len(theirs - ours)}, extra "
                              f"{len(ours - theirs)})")
            lrs = f"{statistics.median(t_lrs):10.4f}" if have_lrs else f"{'-':>10s}"
            ok = f"{agree:>3d}/{games:<2d}" if have_lrs else f"{'-':>6s}"
            print(f"{m:3d} {ok} {cont:8d} {npieces:7d} {ncomp:7d} "
                  f"{str(sorted(dims)):>14s} {lrs} {statistics.median(t_method):9.4f} "
                  f"{statistics.median(t_pieces):9.4f}")


def run_enumerate(games: int, seed: int) -> None:
    for m in (8, 10):
        times = []
        for g in range(games):
            lcp = game_lcp(*game(m, seed + 7000 + 100 * m + g))
            t0 = time.perf_counter()
            sols = ncopt.solve(lcp, method="enumerate")
            times.append(time.perf_counter() - t0)
            assert sols.complete
        print(f"method='enumerate' on game LCPs, k = {2 * m}: median {statistics.median(times):.3f}"
              f" s, worst {max(times):.3f} s ({games} games)")


def run_crossover(seed: int) -> None:
    """Enumeration vs the MILP on contact-like LCPs (not bipartite)."""
    from ncopt.studies.bench import multibody_problem

    print(f"{'k':>3s} {'enumerate s':>12s} {'milp s':>8s}  (median of 3 contact-like LCPs)")
    for k in range(8, 23, 2):
        te, tm = [], []
        for i in range(3):
            lcp = multibody_problem(k, seed=seed + 31 * k + i, mu_max=1.0).lcp()
            for meth, out in (("enumerate", te), ("milp", tm)):
                t0 = time.perf_counter()
                sols = ncopt.solve(lcp, method=meth)
                out.append(time.perf_counter() - t0)
                assert sols.complete
        print(f"{k:3d} {statistics.median(te):12.3f} {statistics.median(tm):8.3f}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--games", type=int, default=5, help="games per size (default 5)")
    p.add_argument("--m", type=int, nargs="*", default=list(range(4, 16)),
                   help="sizes m of the square games (default 4..15)")
    p.add_argument("--large", action="store_true", help="also m = 16, 17, 18")
    p.add_argument("--degenerate-m", type=int, nargs="*", default=[2, 3, 4, 5, 6],
                   help="sizes m of the tie-rich games whose pieces are checked (default 2..6)")
    p.add_argument("--crossover", action="store_true",
                   help="enumerate vs milp on contact-like LCPs (the auto crossover)")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    have_lrs = shutil.which("lrsnash") is not None
    if not have_lrs:
        print("lrsnash not installed (apt-get install lrslib): ncopt times only")
    t0 = time.perf_counter()
    rng = np.random.default_rng(12345)  # a tie-rich game: every kernel and exact path
    ncopt.solve(game_lcp(rng.integers(1, 4, (9, 9)), rng.integers(1, 4, (9, 9))))
    ncopt.solve(game_lcp(*game(9, 12345)))
    print(f"warm-up (loads the compiled kernels once per process): "
          f"{time.perf_counter() - t0:.2f} s")
    ms = list(args.m) + ([16, 17, 18] if args.large else [])
    run_games(ms, args.games, args.seed, have_lrs)
    run_degenerate(args.degenerate_m, args.games, args.seed, have_lrs)
    run_enumerate(args.games, args.seed)
    if args.crossover:
        run_crossover(args.seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())
