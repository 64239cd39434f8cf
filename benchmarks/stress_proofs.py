"""Tally the adversarial audit of the MILP's newest proofs (tests/test_stress_proofs.py).

    .venv/bin/python benchmarks/stress_proofs.py --proofs 200

Each case is a hostile LCP of the test module's family (a seed -> an LCP: a far, tiny,
near-degenerate, degenerate, singular, continuum or exact-only core embedded at k = 3..12
with power-of-two scalings up to 2^+-200 and subnormal loads), run through every invariant
of :func:`test_stress_proofs.audit_case` -- the MILP's complete list equals exact
enumeration's, the uniqueness proof (forced to the first nodes) never succeeds with two
or more solutions and refuses every nondegenerate one when called directly, no node that
holds an exact solution is pruned -- with ``cuts="auto"`` and ``cuts="on"``.  It prints
per core: cases, complete lists, lists closed by the uniqueness proof, direct refusals,
pruned nodes checked, and failures (each failure's message is printed; none expected).
"""

from __future__ import annotations

import argparse
import collections
import sys
import time
from pathlib import Path


def proofs(n: int, unique_nodes: tuple[int, ...] = (1, 3)) -> int:
    """Run n cases (seeds 0..n-1); return the number of failures."""
    import pytest

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    import test_stress_proofs as fam

    import ncopt.solvers.milp_ as milp_module

    rows = collections.defaultdict(collections.Counter)
    failures = 0
    t0 = time.perf_counter()
    with pytest.MonkeyPatch.context() as mp:
        log = fam.PruneLog(mp)
        for seed in range(n):
            mp.setattr(milp_module, "UNIQUE_NODES", unique_nodes[seed % len(unique_nodes)])
            lcp = fam.hostile(seed)
            core = lcp.name.split("/")[0]
            tally = rows[core]
            for cuts in ("auto", "on"):
                tally["cases"] += 1
                try:
                    row = fam.audit_case(lcp, cuts=cuts, prune_log=log)
                except AssertionError as exc:
                    failures += 1
                    tally["FAILED"] += 1
                    print(f"FAILED {lcp.name} cuts={cuts}: {exc}")
                    continue
                tally["complete"] += bool(row["complete"])
                tally["by uniqueness"] += row["by"] == milp_module.BY_UNIQUENESS
                tally["refused directly"] += row["refused"]
                tally["pruned nodes checked"] += row["pruned"]
    took = time.perf_counter() - t0
    cols = ("cases", "complete", "by uniqueness", "refused directly", "pruned nodes checked",
            "FAILED")
    print(f"{n} hostile LCPs (k = 3..12), cuts auto and on, UNIQUE_NODES in {unique_nodes}; "
          f"{took:.0f} s")
    print(f"  {'core':<24}" + "".join(f"{c:>22}" for c in cols))
    for core in sorted(rows):
        print(f"  {core:<24}" + "".join(f"{rows[core][c]:>22}" for c in cols))
    return failures


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--proofs", type=int, default=50, metavar="N",
                    help="hostile cases to run (default 50)")
    args = ap.parse_args()
    sys.exit(1 if proofs(args.proofs) else 0)


if __name__ == "__main__":
    main()
