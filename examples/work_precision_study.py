"""
Error against run time for every method, on ordinary, stiff and extreme scenes
===============================================================================

A scripted version of ``ncopt bench``: every method (exact enumeration, the MILP with
both engines, the MPCC homotopy, Lemke) over its accuracy settings on scenes built from
mechanics; the reference is exact enumeration.  The figure plots, per family, the worst
distance of a returned solution to the exact solution set against the median run time
(hollow markers: the raw float points before the exact polish).  The table says, per
method, how many solutions were missed or spurious and whether the method flagged it.
``--per-family N`` keeps the first N scenes of each family (the documentation's
build uses 1).  Run (default: a new temporary directory)::

    .venv/bin/python examples/work_precision_study.py --out out/figures [--full]
"""

import argparse

from _common import figure_path, parser

from ncopt.studies import bench


def main():
    ap = parser(__doc__, n=None)
    ap.add_argument("--full", action="store_true", help="every scene and setting (~30 s)")
    ap.add_argument("--per-family", type=int, default=None, metavar="N",
                    help="only the first N scenes of each family (default: all)")
    ap.add_argument("--n", type=int, default=0, help=argparse.SUPPRESS)  # for the test runner
    args = ap.parse_args()
    out = figure_path(args.out, "work_precision.png")
    scene_list = bench.scenes(quick=not args.full)
    if args.per_family is not None:
        seen: dict[str, int] = {}
        kept = []
        for s in scene_list:
            seen[s.family] = seen.get(s.family, 0) + 1
            if seen[s.family] <= args.per_family:
                kept.append(s)
        scene_list = kept
    rows = bench.run(scene_list, quick=not args.full, progress=False)
    bench.plot_work_precision(rows, out)
    print(f"{'family':9s} {'method':9s} {'setting':20s} {'median s':>9s} {'worst err':>9s} "
          f"{'missed':>6s} {'spurious':>8s} {'flagged':>7s}")
    for s in bench.summarize(rows):
        print(f"{s['family']:9s} {s['method']:9s} {s['setting']:20s} {s['time']:9.3g} "
              f"{s['error']:9.2g} {s['missed']:6d} {s['spurious']:8d} "
              f"{s['flagged']:3d}/{s['runs']:<3d}")
    wrong = sum(s["unflagged_wrong"] for s in bench.summarize(rows))
    print(f"unflagged wrong answers: {wrong}")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
