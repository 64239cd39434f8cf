"""``ncopt threshold``: where along a parameter the criterion changes (issue 19).

    ncopt threshold SCENE --parameter mu --interval 0.5:3 [--set theta=1.1 ...] [--json]

Prints every certified bracket of :func:`ncopt.thresholds` with the criterion and the
verdict on each side.  (One module of the CLI package.)
"""

from __future__ import annotations

import argparse

__all__ = ["threshold_arguments", "threshold_command", "add_arguments", "run"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--parameter", "-p", required=True, metavar="NAME[,NAME...]",
                   help="the parameter varied (several, comma-separated: varied together)")
    p.add_argument("--interval", "-i", required=True, metavar="LOW:HIGH",
                   help="the interval, e.g. 0.5:3")
    p.add_argument("--samples", type=int, default=65,
                   help="grid points where the dependence is not polynomial (default 65)")
    p.add_argument("--rel-width", type=float, default=1e-12,
                   help="largest relative width of a bracket (default 1e-12)")


def run(args, *, scene, values: dict, time_limit: float | None = None) -> int:
    """Run the command on a loaded ``scene`` with the other parameters ``values``."""
    from ..analysis.thresholds import thresholds
    from ..errors import OptionError

    low, sep, high = args.interval.partition(":")
    try:
        interval = (float(low), float(high))
    except ValueError:
        raise OptionError(f"--interval must look like LOW:HIGH, got {args.interval!r}") \
            from None
    if not sep:
        raise OptionError(f"--interval must look like LOW:HIGH, got {args.interval!r}")
    names = tuple(n.strip() for n in args.parameter.split(",") if n.strip())
    result = thresholds(scene, names if len(names) > 1 else names[0], interval,
                        samples=args.samples, rel_width=args.rel_width,
                        time_limit=time_limit, **values)
    if args.json:
        from .._common.strict_json import dumps

        doc = {"scene": result.scene, "parameter": list(result.parameter),
               "interval": list(result.interval), "complete": result.complete,
               "reason": result.reason, "values": values,
               "thresholds": [{"low": t.low, "high": t.high, "criterion": t.criterion,
                               "below": t.below, "above": t.above, "at": t.at,
                               "method": t.method,
                               "polynomial": None if t.polynomial is None
                               else [str(c) for c in t.polynomial]}
                              for t in result.points]}
        print(dumps(doc))
        return 0
    print(result.summary())
    return 0


def threshold_arguments(p: argparse.ArgumentParser) -> None:
    from ._options import add_scene_arguments, add_time_limit

    add_scene_arguments(p)
    add_arguments(p)
    add_time_limit(p, "seconds for the whole search (the brackets found so far are printed)")


def threshold_command(args) -> int:
    from ._options import assignments, remaining_time, scene_from_args

    scene = scene_from_args(args)
    return run(args, scene=scene, values=assignments(args.set, "--set", literal=False),
               time_limit=remaining_time(args))

