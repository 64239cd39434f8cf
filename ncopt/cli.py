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
import sys
from collections.abc import Callable
from pathlib import Path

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
    return prob, {"scene": scene.name, "options": _jsonable(scene.options),
                  "parameters": dict(prob.parameters)}


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    if hasattr(x, "tolist"):
        return x.tolist()
    return x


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
        print(json.dumps(_jsonable(out), indent=2))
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


#: name -> (add-arguments function, command function, one-line help)
COMMANDS: dict[str, tuple[Callable, Callable, str]] = {
    "solve": (_args_solve, _cmd_solve, "list every solution (accelerations, reactions)"),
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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
