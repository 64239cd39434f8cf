"""How far past its time limit does every entry point return?  (issue 17)

Each public function and command that takes a time limit runs once on a problem hard
enough to hit it; the script prints, per entry point, the limit, the wall time and the
overshoot (wall - limit), measured in this one run.  The CLI rows run ``ncopt`` as a
subprocess: their wall time includes the interpreter start-up and the imports, printed
first (``ncopt --version``) so that the overshoot of the command itself can be read off.

Problems: contact-like LCPs (``C = A A^T + n I``, ``M = J C^-1 J^T - J C^-1 T^T diag(mu s)
- I``, the campaign's family) of k = 30 (enumerate, mpcc, certify, adversarial_loads,
analyze), k = 14 (classify, whose limit is k <= 16), k = 100 (mpcc); a positive
definite k = 2000 LCP with q < 0 (lemke: about k pivots); the MILP
benchmark's multibody problem at k = 100 (milp); P-matrices I + 0.1 R (k = 30,
exhaustive certificate; k = 26 for the CLI, whose exact re-check must fit too) and
I + 0.05 R (k = 60 and 150, diagonal LMI); the Painleve-Klein rod on a 400 x 200 x 20
grid (phi, mu1, mu2; sweep); ``bench.run(quick=True)`` (its limit bounds each single
solve: the overshoot reported is the largest single solve's).

Run:  python benchmarks/time_limits.py [--limit 3] [--seed 0] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
KLEIN = str(ROOT / "problems" / "painleve_klein.py")


def contact_lcp(k: int, seed: int):
    """The campaign's contact-like LCP (:func:`ncopt.studies.bench.contact_like_lcp`)."""
    from ncopt.studies.bench import contact_like_lcp

    return contact_like_lcp(k, seed)


def write_dat(lcp, path: Path) -> str:
    """A Siconos dense LCP file: n, storage 0, rows, columns, "rows cols", then M one
    column per line and q (floats written exactly, by repr)."""
    k = lcp.k
    cols = ["\t".join(repr(float(v)) for v in col) for col in lcp.M.T]
    path.write_text(f"{k}\n0\n{k}\n{k}\n{k}\t{k}\n" + "\n".join(cols) + "\n"
                    + "\t".join(repr(float(v)) for v in lcp.q) + "\n")
    return str(path)


def api_cases(limit: float, seed: int) -> dict:
    import ncopt
    from ncopt.studies import bench
    from ncopt.studies.report import analyze
    from ncopt.studies.sweeps import sweep

    rng = np.random.default_rng(seed)

    def near_identity(k, scale):  # a P-matrix near I: only a full test decides it
        return ncopt.LCP(np.eye(k) + scale * rng.standard_normal((k, k)), np.ones(k))

    def pd2000():  # positive definite, q < 0: Lemke pivots about k times, each O(k^2)
        R = rng.standard_normal((2000, 2000))
        return ncopt.LCP(R @ R.T / 2000 + np.eye(2000), -np.ones(2000))

    def k30():
        return contact_lcp(30, seed)

    def k14():
        return contact_lcp(14, seed)

    def klein():
        return ncopt.load_scene(KLEIN)

    def bench_run(_):
        rows = bench.run(quick=True, time_limit=limit, progress=False)
        return max(r["time"] for r in rows)  # the limit bounds each single solve

    grid = {"phi": np.linspace(0.2, 1.5, 400), "mu1": np.linspace(0, 3, 200),
            "mu2": np.linspace(0, 3, 20)}
    # name -> (build the problem, untimed; the timed call on it)
    return {
        "solve enumerate k=30": (k30, lambda p: ncopt.solve(p, method="enumerate",
                                                            time_limit=limit)),
        "solve auto k=30": (k30, lambda p: ncopt.solve(p, time_limit=limit)),
        "solve milp k=100": (lambda: bench.multibody_problem(
            k=100, cond=1e2, mu_max=1.0, seed=seed).lcp(),
            lambda p: ncopt.solve(p, method="milp", time_limit=limit)),
        "solve lemke k=2000 (PD)": (pd2000, lambda p: ncopt.solve(p, method="lemke",
                                                                   time_limit=limit)),
        "solve mpcc k=100": (lambda: contact_lcp(100, seed),
                             lambda p: ncopt.solve(p, method="mpcc", time_limit=limit)),
        "certify k=30 (not P)": (k30, lambda p: ncopt.certify(p, time_limit=limit)),
        "certify exhaustive k=30 (P)": (lambda: near_identity(30, 0.1), lambda p: ncopt.certify(
            p, method="exhaustive", time_limit=limit)),
        "certify diagonal_lmi k=60": (lambda: near_identity(60, 0.05), lambda p: ncopt.certify(
            p, method="diagonal_lmi", time_limit=limit)),
        "certify diagonal_lmi k=150": (lambda: near_identity(150, 0.05),
                                       lambda p: ncopt.certify(p, method="diagonal_lmi",
                                                               time_limit=limit)),
        "classify k=14": (k14, lambda p: ncopt.classify(p, max_k=14, time_limit=limit)),
        "adversarial_loads k=30": (k30, lambda p: ncopt.adversarial_loads(p,
                                                                         time_limit=limit)),
        "sweep klein 400x200x20 certify": (klein, lambda p: sweep(
            p, grid=grid, what="certify", time_limit=limit, progress=False)),
        "analyze k=14": (k14, lambda p: analyze(p, time_limit=limit, progress=False)),
        "analyze k=30": (k30, lambda p: analyze(p, time_limit=limit, progress=False)),
        "bench.run quick (per solve)": (lambda: None, bench_run),
    }


def cli_cases(limit: float, seed: int, tmp: Path) -> dict:
    import ncopt

    dat = write_dat(contact_lcp(30, seed), tmp / "lcp_k30.dat")
    rng = np.random.default_rng(seed)
    # a P-matrix the exhaustive test decides in about half the limit: then the
    # re-check (about as long) must fit in what is left
    p26 = write_dat(ncopt.LCP(np.eye(26) + 0.1 * rng.standard_normal((26, 26)), np.ones(26)),
                    tmp / "p26.dat")
    t = ["--time-limit", f"{limit:g}"]
    return {
        "ncopt solve k=30 (auto)": ["solve", dat, *t],
        "ncopt solve -m enumerate k=30": ["solve", dat, "--method", "enumerate", *t],
        "ncopt solve --method milp k=30": ["solve", dat, "--method", "milp", *t],
        "ncopt certify k=30": ["certify", dat, *t],
        "ncopt certify -m exhaustive k=26 (P)": ["certify", p26, "--method", "exhaustive",
                                                 *t],
        "ncopt classify k=14": ["classify", write_dat(contact_lcp(14, seed), tmp / "k14.dat"),
                                "--max-k", "14", *t],
        "ncopt adversary k=30": ["adversary", dat, *t],
        "ncopt analyze k=14": ["analyze", str(tmp / "k14.dat"), *t],
        "ncopt analyze k=30": ["analyze", dat, *t],
        "ncopt sweep klein 400x200x20": ["sweep", KLEIN, "--grid", "phi=0.2:1.5:400",
                                         "--grid", "mu1=0:3:200", "--grid", "mu2=0:3:20",
                                         "--what", "certify", "--out", str(tmp / "s.nc"),
                                         *t],
    }


def _run_cli(argv: list[str]) -> tuple[float, int]:
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "ncopt.cli", *argv], capture_output=True,
                       text=True)
    return time.perf_counter() - t0, r.returncode


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--limit", type=float, default=3.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--only", nargs="*", default=None, help="substrings of the rows to run")
    args = p.parse_args(argv)
    import ncopt

    # warm up the imports and the compiled kernels, so that first use is not measured
    ncopt.solve(contact_lcp(40, 99), method="lemke")
    ncopt.adversarial_loads(ncopt.LCP([[-1.0]], [0.0]))
    wanted = (lambda name: True) if not args.only else \
        (lambda name: any(s in name for s in args.only))
    print(f"{'entry point':34s} {'limit s':>7s} {'wall s':>7s} {'over s':>7s}")
    for name, (build, fn) in api_cases(args.limit, args.seed).items():
        if not wanted(name):
            continue
        problem = build()
        t0 = time.perf_counter()
        out = fn(problem)
        wall = out if name.startswith("bench") else time.perf_counter() - t0
        print(f"{name:34s} {args.limit:7.2f} {wall:7.2f} {wall - args.limit:7.2f}", flush=True)
    start, _ = _run_cli(["--version"])
    print(f"{'ncopt --version (start-up)':34s} {'':7s} {start:7.2f}", flush=True)
    with tempfile.TemporaryDirectory() as d:
        for name, cmd in cli_cases(args.limit, args.seed, Path(d)).items():
            if not wanted(name):
                continue
            wall, rc = _run_cli(cmd)
            print(f"{name:34s} {args.limit:7.2f} {wall:7.2f} {wall - args.limit:7.2f}"
                  f"   (status {rc}; {wall - start - args.limit:+.2f} s beyond start-up)",
                  flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
