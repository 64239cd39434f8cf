"""ncopt classify and ncopt adversary: the singularity over the load plane, and the
worst loads (with the load-plane picture of the paper's Figs 2-3)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ._options import (
    add_overwrite,
    add_scene_arguments,
    add_time_limit,
    header,
    load_target,
    number_text,
    parse_vary,
    plot_path,
    print_json,
    remaining_time,
    save,
    vector_text,
)

__all__ = ["classify_arguments", "classify_command", "adversary_arguments",
           "adversary_command"]


# -- ncopt classify / ncopt adversary ----------------------------------------------------
def _add_plot_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--plot", metavar="PATH",
                   help="write the load-plane picture (the paper's Fig. 2 or 3; k = 1 or 2) "
                        "to PATH (.png, .pdf, .svg)")
    add_overwrite(p)


def _write_load_plane(path: Path, view, **kw) -> None:
    from ..studies.plot import load_plane

    save(load_plane(view, **kw), path)


def classify_arguments(p: argparse.ArgumentParser) -> None:
    add_scene_arguments(p)
    p.add_argument("--max-k", type=int, default=4, metavar="K",
                   help="largest k (>= 3) for which the count spectrum is computed (default 4)")
    add_time_limit(p, "stop counting after this long (counts are then bounds)")
    _add_plot_argument(p)


def classify_command(args) -> int:
    from ..analysis.singularities import classify

    plot = plot_path(args.plot, overwrite=args.overwrite)
    view, meta = load_target(args)
    sing = classify(view, max_k=args.max_k, time_limit=remaining_time(args),
                    progress=sys.stderr.isatty())
    if args.json:
        print_json(meta, sing.as_dict())
    else:
        print(header(meta))
        print(sing.summary())
        if sing.k:
            print("pairs: " + ", ".join(view.label(i) for i in range(sing.k)))
        if sing.k == 2 and sing.matrix is not None:
            (a11, a12), (a21, a22) = sing.matrix
            print(f"a11* = {number_text(a11)}, a22* = {number_text(a22)}, "
                  f"det A* = {number_text(sing.minors[(0, 1)])}, a12* = {number_text(a12)}, "
                  f"a21* = {number_text(a21)}")
        for s in sing.sectors:
            print(f"  {s.summary()}")
        if sing.k > 2 or not sing.sectors:
            for c, q in sing.witnesses.items():
                print(f"  a load with {c}: q = {vector_text(q)}")
        if sing.continuum_load is not None:
            print(f"infinitely many solutions at q = {vector_text(sing.continuum_load)}")
    if plot is not None:
        _write_load_plane(plot, view)
        if not args.json:
            print(f"wrote {plot}")
    return 0


def adversary_arguments(p: argparse.ArgumentParser) -> None:
    add_scene_arguments(p)
    p.add_argument("--vary", metavar="NAMES",
                   help="only these load parameters change, comma-separated (e.g. Y,M); the "
                        "others stay at their values (default: every load of the LCP)")
    add_time_limit(p, "stop the searches after this long (the best loads found so far)")
    _add_plot_argument(p)


def adversary_command(args) -> int:
    from ..analysis.adversary import adversarial_loads
    from ..studies.report import load_lines

    plot = plot_path(args.plot, overwrite=args.overwrite)
    vary = parse_vary(args.vary)
    view, meta = load_target(args)
    adv = adversarial_loads(view, vary=vary, time_limit=remaining_time(args))
    labels = {} if view.pair_names is None else {"z": list(view.pair_names),
                                                 "w": list(view.pair_names)}
    if args.json:
        print_json({**meta, "vary": None if vary is None else list(vary)}, adv.as_dict())
    else:
        print(header(meta))
        print("over " + ("every load" if vary is None else f"loads varying {', '.join(vary)}")
              + ": " + adv.summary())
        for line in load_lines(adv.as_dict()):
            print(f"  {line}")
        for a in (adv.multiple, adv.no_solution):
            if a is None:
                continue
            if a.certificate is not None:
                ok = "verified" if a.certificate.verify() else "FAILED"
                print(f"  {a.certificate.summary()}: {ok} in exact arithmetic")
            for i, s in enumerate(a.solutions.solutions, 1):
                print(f"  {a.kind} load, solution {i}: {s.summary(labels)}")
        for note in adv.notes:
            print(f"note: {note}")
    if plot is not None:
        marks = {name: a.q for name, a in (("most", adv.multiple), ("none", adv.no_solution))
                 if a is not None}
        _write_load_plane(plot, view, vary=vary if vary and len(vary) == 1 else None,
                          marks=marks)
        if not args.json:
            print(f"wrote {plot}")
    return 0
