"""ncopt sweep, ncopt analyze and ncopt bench: studies over grids and scenes."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from .._common.strict_json import plain
from ._options import (
    add_overwrite,
    add_scene_arguments,
    add_time_limit,
    assignments,
    header,
    load_target,
    number_text,
    out_directory,
    parse_grid,
    parse_vary,
    plot_path,
    print_json,
    refuse_existing,
    remaining_time,
    save,
    scene_from_args,
)

__all__ = ["sweep_arguments", "sweep_command", "analyze_arguments", "analyze_command",
           "bench_arguments", "bench_command", "BENCH_FILES"]


def sweep_arguments(p: argparse.ArgumentParser) -> None:
    add_scene_arguments(p)
    p.add_argument("--grid", "-g", action="append", required=True, metavar="NAME=LO:HI:N",
                   help="a parameter to vary: N values from LO to HI, or NAME=V1,V2,... "
                        "(repeatable; one dimension each)")
    p.add_argument("--what", "-w", default="classify", choices=["certify", "classify", "solve"],
                   help="what to compute at every point (default classify)")
    p.add_argument("--out", required=True, metavar="FILE.nc", help="netCDF file to write")
    add_overwrite(p)
    p.add_argument("--checkpoint", metavar="DIR",
                   help="write finished chunks here; rerunning resumes from them")
    p.add_argument("--workers", type=int, default=0, metavar="N",
                   help="run chunks in N worker processes (default: in this process)")
    p.add_argument("--plot", metavar="PATH", help="also draw the region map (1 or 2 parameters)")
    add_time_limit(p, "start no chunk after this long (the file then marks what was not "
                       "computed; rerun with --checkpoint to go on)")


def _netcdf_path(args) -> Path:
    from ..errors import OptionError

    path = Path(args.out)
    if path.suffix != ".nc":
        raise OptionError(f"--out {args.out!r}: the sweep is written as netCDF; give a file "
                          "name ending in .nc")
    if path.is_dir():
        raise OptionError(f"--out {args.out!r} is a directory; give a file name ending in .nc")
    refuse_existing("--out", args.out, [path], args.overwrite)
    if not path.parent.is_dir():
        raise OptionError(f"--out {args.out!r}: directory {str(path.parent)!r} does not exist")
    return path


def sweep_command(args) -> int:
    import concurrent.futures

    from .._common import validate as iv
    from ..errors import NcoptError, OptionError
    from ..studies.sweeps import sweep

    out = _netcdf_path(args)
    grid = parse_grid(args.grid)
    plot = plot_path(args.plot, overwrite=args.overwrite)
    if plot is not None and len(grid) > 2:
        raise OptionError(f"--plot draws a region map over 1 or 2 parameters; --grid names "
                          f"{len(grid)} ({', '.join(grid)})")
    workers = iv.integer("--workers", args.workers, minimum=0, maximum=1024)
    fixed = assignments(args.set, "--set", literal=False)
    scene = scene_from_args(args)
    limit = remaining_time(args)  # what loading left
    pool = concurrent.futures.ProcessPoolExecutor(workers) if workers > 0 else None
    try:
        ds = sweep(scene, grid=grid, fixed=fixed, what=args.what, executor=pool,
                   checkpoint=args.checkpoint, time_limit=limit,
                   progress=None if sys.stderr.isatty() else False)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    try:
        ds.to_netcdf(out)
    except (OSError, ValueError) as exc:
        raise NcoptError(f"--out: cannot write {args.out!r}: {exc}") from None
    if plot is not None:
        from ..studies.plot import region_map

        save(region_map(ds), plot)
    summary = _sweep_summary(ds, args.what)
    files = [str(out)] + ([str(plot)] if plot is not None else [])
    if args.json:
        return print_json({"scene": scene.name, "options": plain(scene.options)},
                           {**summary, "files": files})
    print(f"{scene.name}: {args.what} over "
          + " x ".join(f"{n}[{len(v)}]" for n, v in grid.items())
          + f"; {summary['exact_points']} points decided by the exact per-point path")
    for v, c in summary["values"].items():
        print(f"  {summary['variable']} = {v}: {c} point{'s' if c != 1 else ''}")
    if not summary["complete"]:
        print(f"time limit reached: {summary['chunks_done']} of {summary['chunks']} chunks "
              "computed (the rest is marked in the variable 'computed'); rerun with "
              "--checkpoint DIR to go on")
    for f in files:
        print(f"wrote {f}")
    return 0


def _sweep_summary(ds, what: str) -> dict:
    """How many points took each value (``1`` not ``1.0``; NaN as "undecided")."""
    import numpy as np

    var = {"certify": "is_p", "classify": "kind", "solve": "count"}[what]
    flat = ds[var].values.reshape(-1)
    if "computed" in ds:
        flat = flat[ds["computed"].values.reshape(-1)]
    values: dict[str, int] = {}
    if flat.dtype.kind == "f":
        nan = np.isnan(flat)
        uniq, counts = np.unique(flat[~nan], return_counts=True)
        for u, c in zip(uniq.tolist(), counts.tolist(), strict=True):
            values["infinitely many" if u == math.inf else number_text(u)] = c
        if nan.any():
            values["undecided or invalid"] = int(nan.sum())
    else:
        uniq, counts = np.unique(flat, return_counts=True)
        values = {str(u): int(c) for u, c in zip(uniq.tolist(), counts.tolist(), strict=True)}
    return {"variable": var, "values": values, "exact_points": int(ds.attrs["exact_points"]),
            "complete": bool(ds.attrs["complete"]), "chunks_done": int(ds.attrs["chunks_done"]),
            "chunks": int(ds.attrs["chunks"]),
            "grid": {n: [float(ds[n].min()), float(ds[n].max()), int(ds[n].size)]
                     for n in ds[var].dims}}


def analyze_arguments(p: argparse.ArgumentParser) -> None:
    add_scene_arguments(p)
    p.add_argument("--grid", "-g", action="append", metavar="NAME=LO:HI:N",
                   help="also map the regions over one or two parameters (repeatable)")
    p.add_argument("--out", metavar="DIR", help="write report.json and the figures here")
    add_overwrite(p)
    p.add_argument("--vary", metavar="NAMES",
                   help="load parameters for the worst-load search, comma-separated "
                        "(default: the scene's load parameters)")
    add_time_limit(p, "seconds for the whole report (each stage gets what is left)")


def analyze_command(args) -> int:
    from ..errors import OptionError
    from ..studies.report import analyze, format_report

    grid = parse_grid(args.grid)
    if len(grid) > 2:
        raise OptionError(f"--grid names {len(grid)} parameters ({', '.join(grid)}); a region "
                          "map has 1 or 2")
    if grid and Path(args.scene).suffix == ".dat":
        raise OptionError("--grid needs a scene module, not an LCP data file")
    files = ["report.json", "load_plane.png"] + (["sweep.nc", "regions.png"] if grid else [])
    out = None if args.out is None else out_directory(args.out, files=files,
                                                       overwrite=args.overwrite)
    vary = parse_vary(args.vary) or "loads"
    view, meta = load_target(args)
    scene = scene_from_args(args) if grid else None
    report = analyze(view, scene=scene, grid=grid, out=out, vary=vary,
                     time_limit=remaining_time(args), progress=None if sys.stderr.isatty()
                     else False)
    if args.json:
        return print_json(meta, report)
    print(format_report(report, header=header(meta)))
    return 0


# -- ncopt bench -------------------------------------------------------------------------
def bench_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true",
                   help="a subset of scenes and settings (well under a minute)")
    p.add_argument("--out", metavar="DIR", required=True,
                   help="write results.csv and the work-precision plots (*.png) here")
    add_time_limit(p, "time limit of every single solve", default=20.0)
    add_overwrite(p)


#: What ncopt bench writes into --out.
BENCH_FILES = ("results.csv", "work_precision.png", "work_precision_sets.png")


def bench_command(args) -> int:
    from ..studies import bench

    limit = remaining_time(args)
    out = out_directory(args.out, files=BENCH_FILES, overwrite=args.overwrite)
    rows = bench.run(quick=args.quick, time_limit=limit,
                     progress=None if sys.stderr.isatty() else False)
    csv, plot, sets = (out / f for f in BENCH_FILES)
    bench.write_csv(rows, csv)
    bench.plot_work_precision(rows, plot)
    bench.plot_work_precision(rows, sets, measure="set_error")
    print(f"{'family':9s} {'method':9s} {'setting':20s} {'median s':>9s} {'worst err':>9s} "
          f"{'missed':>6s} {'spur.':>5s} {'flagged':>7s} {'unflagged wrong':>15s}")
    for s in bench.summarize(rows):
        print(f"{s['family']:9s} {s['method']:9s} {s['setting']:20s} {s['time']:9.3g} "
              f"{s['error']:9.2g} {s['missed']:6d} {s['spurious']:5d} "
              f"{s['flagged']:3d}/{s['runs']:<3d} {s['unflagged_wrong']:15d}")
    print(f"wrote {csv}, {plot}, {sets}")
    return 0
