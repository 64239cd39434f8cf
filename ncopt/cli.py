"""The ``ncopt`` command.

    ncopt solve SCENE [--option name=value ...] [--set name=value ...] [--method M] [--json]

SCENE is a scene module (``problems/painleve_klein.py``) or a Siconos LCP file
(``lcp_*.dat``).  Bad input exits with status 2 and one line naming the problem;
there is no traceback for user errors.

Every subcommand is a function ``_cmd_<name>(args) -> int`` registered in
:data:`COMMANDS` with the function that adds its arguments.
"""

from __future__ import annotations

import argparse
import ast
import json
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path

from ._json import plain

__all__ = ["main"]


# -- shared argument handling -----------------------------------------------------------
def _parse_assignments(items: list[str] | None, what: str, literal: bool) -> dict:
    """``name=value`` pairs.  ``literal``: values are Python literals (never executed;
    ``ast.literal_eval``), a bare word is a string and ``a,b`` a tuple of them."""
    from .errors import SceneError

    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier():
            raise SceneError(f"{what} must look like name=value, got {item!r}")
        if literal:
            out[name] = _literal(value.strip())
        else:
            try:
                out[name] = float(value)
            except ValueError:
                raise SceneError(f"{what} {name}: value must be a number, got {value!r}") from None
    return out


def _literal(text: str):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        if "," in text:
            return tuple(_literal(t.strip()) for t in text.split(","))
        return text


def _add_scene_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene",
                   help="scene module (.py, run as trusted code) or Siconos LCP file (.dat)")
    p.add_argument("--option", "-o", action="append", metavar="NAME=VALUE",
                   help="option of the scene's scene() function, e.g. "
                        "contacts=bilateral,unilateral (repeatable)")
    p.add_argument("--set", "-s", action="append", metavar="NAME=VALUE", dest="set",
                   help="parameter value, e.g. mu1=0.4 (repeatable)")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")


def _load_target(args):
    """The object the command works on: a ContactProblem, or an LCP from a data file."""
    from .errors import ProblemError, SceneError
    from .lcp import LCP
    from .scene import load_scene

    path = Path(args.scene)
    options = _parse_assignments(args.option, "--option", literal=True)
    params = _parse_assignments(args.set, "--set", literal=False)
    if path.suffix == ".dat":
        if options or params:
            raise ProblemError("--option and --set apply to scene modules, not to LCP data files")
        if path.name.startswith("FC2D"):
            from .siconos import read_fc2d

            lcp = read_fc2d(path).lcp()
        else:
            lcp = LCP.from_siconos(path)
        return lcp, {"file": str(path), "k": lcp.k}
    if path.suffix != ".py" and not path.exists():
        raise SceneError(f"scene {str(path)!r} does not exist "
                         "(give a .py scene or a .dat LCP file)")
    scene = load_scene(path, **options)
    prob = scene.problem(**params)
    return prob, {"scene": scene.name, "options": plain(scene.options),
                  "parameters": dict(prob.parameters)}


def _fmt(v: float) -> str:
    return f"{v:.6g}" if v != 0 else "0"


def _header(meta: dict) -> str:
    if "file" in meta:
        return f"LCP {meta['file']} (k = {meta['k']})"
    opts = ", ".join(f"{k}={v}" for k, v in meta["options"].items())
    pars = ", ".join(f"{k}={_fmt(v)}" for k, v in meta["parameters"].items())
    return f"{meta['scene']}({opts}) at {pars}"


# -- ncopt solve -------------------------------------------------------------------------
def _args_solve(p: argparse.ArgumentParser) -> None:
    from .solvers import SOLVERS

    _add_scene_arguments(p)
    p.add_argument("--method", "-m", default="enumerate", choices=sorted(SOLVERS),
                   help="solution method (default: enumerate, exact and complete)")


def _cmd_solve(args) -> int:
    from .solvers import solve

    target, meta = _load_target(args)
    sols = solve(target, method=args.method)
    labels = target.labels() if hasattr(target, "labels") else {}
    if args.json:
        out = dict(meta)
        out.update({
            "method": sols.method, "status": sols.status.value,
            "count": None if sols.count == math.inf else sols.count,
            "continuum": sols.count == math.inf, "complete": sols.complete,
            "degenerate": sols.degenerate, "residual": sols.residual, "time": sols.time,
            "solutions": [s.as_dict(labels) for s in sols.solutions],
        })
        print(json.dumps(plain(out), indent=2))
        return 0
    print(_header(meta))
    print(sols.summary())
    for i, s in enumerate(sols.solutions, 1):
        idx = {1: "+1", -1: "-1", 0: "0 (singular basis)", None: "unknown"}[s.index]
        print(f"solution {i}  (index {idx}{', degenerate' if s.degenerate else ''})")
        rows = [("reactions N", "reactions"), ("accelerations", "accelerations"),
                ("gap accelerations", "gap_accelerations")] if s.reactions is not None else \
            [("z", "z"), ("w", "w")]
        for title, key in rows:
            v = getattr(s, key)
            if v is None:
                continue
            names = labels.get(key) or [f"{key}[{j}]" for j in range(len(v))]
            print(f"  {title:18s} " + "  ".join(f"{n} = {_fmt(x)}" for n, x in zip(names, v,
                                                                              strict=True)))
    if sols.count == math.inf:
        print("a continuum of solutions: the ones listed are representatives")
    print(f"worst residual {sols.residual:.2e}")
    return 0


# -- ncopt classify / ncopt adversary ----------------------------------------------------
def _add_plot_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--plot", metavar="PATH",
                   help="write the load-plane picture (the paper's Fig. 2 or 3; k = 1 or 2) "
                        "to PATH (.png, .pdf, .svg)")


def _write_plot(path: str, target, **kw) -> None:
    from .errors import NcoptError
    from .plot import load_plane

    try:
        fig = load_plane(target, **kw)
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise NcoptError(f"--plot needs matplotlib (pip install 'ncopt[plot]'): {exc}") from None
    try:
        fig.savefig(path, dpi=120)
    except (OSError, ValueError) as exc:
        raise NcoptError(f"--plot: cannot write {path!r}: {exc}") from None


def _loadvec(v) -> list[float]:
    return [float(x) for x in v]


def _pair_names(target) -> list[str]:
    if hasattr(target, "pair_contacts"):
        return [target.contact_names[j] for j in target.pair_contacts]
    return [f"pair {i + 1}" for i in range(target.k)]


def _args_classify(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p)
    p.add_argument("--max-k", type=int, default=4, metavar="K",
                   help="largest k (>= 3) for which the count spectrum is computed (default 4)")
    _add_plot_argument(p)


def _cmd_classify(args) -> int:
    from .singularity import classify

    target, meta = _load_target(args)
    sing = classify(target, max_k=args.max_k)
    if args.json:
        out = dict(meta)
        out.update({
            "kind": sing.kind, "case": sing.case,
            "counts": None if sing.counts is None else list(sing.counts),
            "degree": sing.degree, "k": sing.k, "reason": sing.reason, "space": sing.space,
            "matrix": None if sing.matrix is None else
            [[float(v) for v in row] for row in sing.matrix],
            "minors": {",".join(str(i + 1) for i in a): float(v) for a, v in sing.minors.items()},
            "witnesses": {str(c): _loadvec(q) for c, q in sing.witnesses.items()},
            "continuum_load": None if sing.continuum_load is None else
            _loadvec(sing.continuum_load),
            "sectors": [{"start": s.start, "end": s.end, "count": s.count,
                         "load": _loadvec(s.load), "cones": [list(a) for a in s.cones]}
                        for s in sing.sectors],
        })
        print(json.dumps(plain(out), indent=2))
    else:
        print(_header(meta))
        print(sing.summary())
        if sing.k:
            print(f"pairs: {', '.join(_pair_names(target))}")
        if sing.k == 2 and sing.matrix is not None:
            (a11, a12), (a21, a22) = ((float(v) for v in row) for row in sing.matrix)
            print(f"a11* = {_fmt(a11)}, a22* = {_fmt(a22)}, "
                  f"det A* = {_fmt(float(sing.minors[(0, 1)]))}, "
                  f"a12* = {_fmt(a12)}, a21* = {_fmt(a21)}")
        for s in sing.sectors:
            where = s.start if s.start == s.end else f"{s.start} -> {s.end}"
            print(f"  {where:24s} {s.count} solution{'s' if s.count != 1 else ''}")
        if sing.k > 2 or not sing.sectors:
            for c, q in sing.witnesses.items():
                print(f"  {c} solutions, e.g. at q = ({', '.join(_fmt(float(v)) for v in q)})")
        if sing.continuum_load is not None:
            q = ", ".join(_fmt(float(v)) for v in sing.continuum_load)
            print(f"infinitely many solutions at q = ({q})")
    if args.plot:
        _write_plot(args.plot, target)
        if not args.json:
            print(f"wrote {args.plot}")
    return 0


def _args_adversary(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p)
    p.add_argument("--vary", metavar="NAMES",
                   help="only these load parameters change, comma-separated (e.g. Y,M); the "
                        "others stay at their values (default: every load of the LCP)")
    _add_plot_argument(p)


def _load_dict(a, labels: dict) -> dict:
    return {"q": a.q.tolist(), "count": None if a.count == math.inf else a.count,
            "margin": a.margin, "t": None if a.t is None else a.t.tolist(),
            "loads": None if a.loads is None else dict(a.loads),
            "solutions": [s.as_dict(labels) for s in a.solutions.solutions]}


def _cmd_adversary(args) -> int:
    from .adversary import adversarial_loads

    target, meta = _load_target(args)
    vary = None if not args.vary else tuple(v.strip() for v in args.vary.split(",") if v.strip())
    adv = adversarial_loads(target, vary=vary)
    labels = {key: _pair_names(target) for key in ("z", "w")} \
        if hasattr(target, "pair_contacts") else {}
    if args.json:
        out = dict(meta)
        out.update({
            "vary": None if vary is None else list(vary), "space": adv.space,
            "counts": None if adv.counts is None else list(adv.counts),
            "multiple": None if adv.multiple is None else _load_dict(adv.multiple, labels),
            "no_solution": None,
            "notes": list(adv.notes),
        })
        if adv.no_solution is not None:
            ns = _load_dict(adv.no_solution, labels)
            cert = adv.no_solution.certificate
            ns["certificate"] = {
                "verified": cert.verify(),
                "cones": [{"support": [i + 1 for i in e.support], "kind": e.kind,
                           "facet": None if e.facet is None else e.facet + 1,
                           "value": float(e.value), "y": _loadvec(e.y)}
                          for e in cert.evidence]}
            out["no_solution"] = ns
        print(json.dumps(plain(out), indent=2))
    else:
        print(_header(meta))
        fam = "every load" if vary is None else f"loads varying {', '.join(vary)}"
        counts = "not decided" if adv.counts is None else ", ".join(map(str, adv.counts))
        print(f"solution counts over {fam}: {{{counts}}}")
        for a, title in ((adv.multiple, "most solutions"), (adv.no_solution, "no solution")):
            if a is None:
                print(f"{title}: no such load")
                continue
            q = ", ".join(_fmt(v) for v in a.q)
            print(f"{title}: {a.count} at the unit load q = ({q}), margin {a.margin:.4g}")
            if a.loads:
                print("  load parameters: "
                      + ", ".join(f"{n} = {_fmt(v)}" for n, v in a.loads.items()))
            if a.certificate is not None:
                ok = "verified" if a.certificate.verify() else "FAILED"
                print(f"  certificate of non-existence ({len(a.certificate.evidence)} cones): "
                      f"{ok}")
            for i, s in enumerate(a.solutions.solutions, 1):
                z = ", ".join(_fmt(v) for v in s.z)
                print(f"  solution {i}: z = ({z}), index {s.index}")
        for note in adv.notes:
            print(f"note: {note}")
    if args.plot:
        marks = {name: a.q for name, a in (("most", adv.multiple), ("none", adv.no_solution))
                 if a is not None}
        _write_plot(args.plot, target, vary=vary if vary and len(vary) == 1 else None,
                    marks=marks)
        if not args.json:
            print(f"wrote {args.plot}")
    return 0


# -- ncopt certify -----------------------------------------------------------------------
def _args_certify(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p)
    p.add_argument("--method", "-m", default="auto",
                   choices=["auto", "exhaustive", "symmetric_pd", "diagonal_lmi"],
                   help="how to decide (default auto: small minors, M + M^T, then the "
                        "exhaustive test or the diagonal LMI)")
    p.add_argument("--max-exhaustive-k", type=int, default=28, metavar="K",
                   help="largest k for the exhaustive O(2^k) test under --method auto "
                        "(default 28)")
    p.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                   help="stop the exhaustive test after this long (verdict: undecided)")
    p.add_argument("--no-verify", action="store_true",
                   help="skip the independent exact re-check of the certificate")


def _exact_text(v) -> str:
    s = str(v)
    return f"{float(v):.6g}" + (f" (exact {s})" if len(s) <= 40 and s != f"{float(v):g}" else "")


def _cmd_certify(args) -> int:
    from .certify import certify

    target, meta = _load_target(args)
    cert = certify(target, method=args.method, max_exhaustive_k=args.max_exhaustive_k,
                   time_limit=args.time_limit)
    verified = None if args.no_verify else cert.verify()
    if args.json:
        out = dict(meta)
        out.update(cert.as_dict())
        out["verified"] = verified
        print(json.dumps(plain(out), indent=2))
        return 0
    print(_header(meta))
    what = "M" if "file" in meta else "A*"
    names = list(cert.pair_names) if cert.pair_names else [f"pair {i + 1}" for i in
                                                          range(cert.k)]
    if cert.is_p is True:
        print(f"{what} is a P-matrix: a unique solution for every load (Proposition 1)")
    elif cert.is_p is False:
        print("NOT uniquely solvable: for some loads there are several solutions or none")
    else:
        print("undecided")
    print(f"  method {cert.method.value}: {cert.reason}")
    w = cert.witness
    if w is not None:
        def vec(v, labels):
            return "  ".join(f"{n} = {_fmt(float(x))}" for n, x in zip(labels, v, strict=True))

        if w.index_set:
            where = ", ".join(names[i] for i in w.index_set)
            minimal = "  (minimal: every smaller principal minor is positive)" if w.minimal else ""
            print(f"  failing minor      det {what}[{where}] = {_exact_text(w.minor)}{minimal}")
            print(f"  sign-reversing x   {vec(w.vector, names)}   (x_i ({what} x)_i <= 0)")
        else:
            print(f"  null vector of A1  {vec(w.vector, names)}")
        if w.load is not None:
            print(f"  witness load q     {vec(w.load, names)}")
        if w.rhs is not None:
            print(f"  right-hand side B  {vec(w.rhs, names)}   (A1 x - A2 y = B)")
        for i, s in enumerate(w.solutions, 1):
            print(f"  solution {i}         z: {vec(s.z, names)};  w: {vec(s.w, names)}")
        notes = []
        if w.degenerate:
            notes.append("degenerate: the load lies on a cone boundary (a zero minor forces it)")
        if not w.load_is_exact:
            notes.append("the printed floats round the exact rational load, which --json gives")
        for n in notes:
            print(f"  ({n})")
    if verified is not None:
        print(f"verified independently in exact arithmetic: {'yes' if verified else 'NO'}")
    print(f"time {cert.time:.3g} s")
    return 0 if verified is not False else 1


# -- ncopt sweep / ncopt analyze ----------------------------------------------------------
def _parse_grid(items: list[str] | None) -> dict:
    """``name=lo:hi:n`` (n evenly spaced values) or ``name=v1,v2,...``."""
    import numpy as np

    from .errors import ProblemError

    grid = {}
    for item in items or []:
        name, sep, spec = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier() or not spec:
            raise ProblemError(f"--grid must look like name=lo:hi:n or name=v1,v2,..., "
                               f"got {item!r}")
        try:
            if ":" in spec:
                lo, hi, n = spec.split(":")
                values = np.linspace(float(lo), float(hi), int(n))
                if int(n) < 1:
                    raise ValueError("n must be at least 1")
            else:
                values = np.array([float(v) for v in spec.split(",")])
        except ValueError as exc:
            raise ProblemError(f"--grid {name}: cannot read {spec!r} ({exc})") from None
        grid[name] = values
    return grid


def _args_sweep(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p)
    p.add_argument("--grid", "-g", action="append", required=True, metavar="NAME=LO:HI:N",
                   help="a parameter to vary: N values from LO to HI, or NAME=V1,V2,... "
                        "(repeatable; one dimension each)")
    p.add_argument("--what", "-w", default="classify", choices=["certify", "classify", "solve"],
                   help="what to compute at every point (default classify)")
    p.add_argument("--out", required=True, metavar="FILE.nc", help="netCDF file to write")
    p.add_argument("--checkpoint", metavar="DIR",
                   help="write finished chunks here; rerunning resumes from them")
    p.add_argument("--workers", type=int, default=0, metavar="N",
                   help="run chunks in N worker processes (default: in this process)")
    p.add_argument("--plot", metavar="PATH", help="also draw the region map (1 or 2 parameters)")


def _cmd_sweep(args) -> int:
    import concurrent.futures

    from .scene import load_scene
    from .sweep import sweep

    if args.json:
        from .errors import ProblemError

        raise ProblemError("--json does not apply to sweep, which writes netCDF (--out)")
    scene = load_scene(args.scene, **_parse_assignments(args.option, "--option", literal=True))
    fixed = _parse_assignments(args.set, "--set", literal=False)
    grid = _parse_grid(args.grid)
    pool = concurrent.futures.ProcessPoolExecutor(args.workers) if args.workers > 0 else None
    try:
        ds = sweep(scene, grid=grid, fixed=fixed, what=args.what, executor=pool,
                   checkpoint=args.checkpoint)
    finally:
        if pool is not None:
            pool.shutdown()
    try:
        ds.to_netcdf(args.out)
    except (OSError, ValueError) as exc:
        from .errors import NcoptError

        raise NcoptError(f"--out: cannot write {args.out!r}: {exc}") from None
    var = {"certify": "is_p", "classify": "kind", "solve": "count"}[args.what]
    values, counts = _value_counts(ds[var].values)
    print(f"{scene.name}: {args.what} over " + " x ".join(f"{n}[{len(v)}]" for n, v in
                                                          grid.items())
          + f"; {ds.attrs['exact_points']} points decided by the exact per-point path")
    for v, c in zip(values, counts, strict=True):
        print(f"  {var} = {v}: {c} points")
    print(f"wrote {args.out}")
    if args.plot:
        from .plot import region_map

        region_map(ds).savefig(args.plot, dpi=110)
        print(f"wrote {args.plot}")
    return 0


def _value_counts(values):
    import numpy as np

    flat = values.reshape(-1)
    uniq, counts = np.unique(flat.astype(str) if flat.dtype.kind in "fU" else flat,
                             return_counts=True)
    return uniq.tolist(), counts.tolist()


def _args_analyze(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p)
    p.add_argument("--grid", "-g", action="append", metavar="NAME=LO:HI:N",
                   help="also map the regions over one or two parameters (repeatable)")
    p.add_argument("--out", metavar="DIR", help="write report.json and the figures here")
    p.add_argument("--vary", metavar="NAMES",
                   help="load parameters for the worst-load search, comma-separated "
                        "(default: the scene's load parameters)")


def _cmd_analyze(args) -> int:
    from .analyze import analyze, format_report
    from .scene import load_scene

    target, meta = _load_target(args)
    scene = None
    grid = _parse_grid(args.grid)
    if grid:
        if "file" in meta:
            from .errors import ProblemError

            raise ProblemError("--grid needs a scene module, not an LCP data file")
        scene = load_scene(args.scene, **_parse_assignments(args.option, "--option",
                                                            literal=True))
    vary = "loads" if not args.vary else tuple(v.strip() for v in args.vary.split(","))
    report = analyze(target, scene=scene, grid=grid, out=args.out, vary=vary)
    if args.json:
        print(json.dumps(plain({**meta, **report}), indent=2))
    else:
        print(format_report(report, header=_header(meta)))
    return 0


# -- ncopt bench -------------------------------------------------------------------------
def _args_bench(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true",
                   help="a subset of scenes and settings (well under a minute)")
    p.add_argument("--out", metavar="DIR", required=True,
                   help="write results.csv and the work-precision plots (*.png) here")
    p.add_argument("--time-limit", type=float, default=20.0, metavar="SECONDS",
                   help="time limit of every single solve (default 20)")


def _cmd_bench(args) -> int:
    from . import bench
    from .errors import ProblemError

    if not args.time_limit > 0:
        raise ProblemError(f"--time-limit must be positive, got {args.time_limit}")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ProblemError(f"--out {str(out)!r} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    rows = bench.run(quick=args.quick, time_limit=args.time_limit)
    bench.write_csv(rows, out / "results.csv")
    bench.plot_work_precision(rows, out / "work_precision.png")
    bench.plot_work_precision(rows, out / "work_precision_sets.png", measure="set_error")
    print(f"{'family':9s} {'method':9s} {'setting':20s} {'median s':>9s} {'worst err':>9s} "
          f"{'missed':>6s} {'spur.':>5s} {'flagged':>7s} {'unflagged wrong':>15s}")
    for s in bench.summarize(rows):
        print(f"{s['family']:9s} {s['method']:9s} {s['setting']:20s} {s['time']:9.3g} "
              f"{s['error']:9.2g} {s['missed']:6d} {s['spurious']:5d} "
              f"{s['flagged']:3d}/{s['runs']:<3d} {s['unflagged_wrong']:15d}")
    print(f"wrote {out / 'results.csv'}, {out / 'work_precision.png'}, "
          f"{out / 'work_precision_sets.png'}")
    return 0


#: name -> (add-arguments function, command function, one-line help)
COMMANDS: dict[str, tuple[Callable, Callable, str]] = {
    "solve": (_args_solve, _cmd_solve, "list every solution (accelerations, reactions)"),
    "classify": (_args_classify, _cmd_classify,
                 "the singularity: fold, cusp, double fold (cases a-h), exact solution counts"),
    "adversary": (_args_adversary, _cmd_adversary,
                  "the loads with the most solutions and with none, deepest in their regions"),
    "certify": (_args_certify, _cmd_certify,
                "Proposition 1 with proof: is A* a P-matrix (unique solution for every load)?"),
    "analyze": (_args_analyze, _cmd_analyze,
                "the whole report: solutions, certificate, singularity, worst loads, region map"),
    "sweep": (_args_sweep, _cmd_sweep, "certify, classify or solve over a grid (netCDF out)"),
    "bench": (_args_bench, _cmd_bench,
              "error against run time for every method on ordinary, stiff, extreme scenes"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ncopt",
        description="Every solution of the fundamental problem of dynamics with Coulomb "
                    "friction (Painleve paradoxes), with proofs.")
    from . import __version__

    parser.add_argument("--version", action="version", version=f"ncopt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (add_args, _, help_) in COMMANDS.items():
        add_args(sub.add_parser(name, help=help_, description=help_))
    return parser


def main(argv: list[str] | None = None) -> int:
    from .errors import NcoptError

    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return COMMANDS[args.command][1](args)
    except NcoptError as exc:
        print(f"ncopt {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ncopt: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `ncopt solve ... | head`: the reader left, not an error
        sys.stderr = open(os.devnull, "w")  # noqa: SIM115 - silence the flush at exit
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
