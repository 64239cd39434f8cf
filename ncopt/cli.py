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
        print(json.dumps(_jsonable(out), indent=2))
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


#: name -> (add-arguments function, command function, one-line help)
COMMANDS: dict[str, tuple[Callable, Callable, str]] = {
    "solve": (_args_solve, _cmd_solve, "list every solution (accelerations, reactions)"),
    "certify": (_args_certify, _cmd_certify,
                "Proposition 1 with proof: is A* a P-matrix (unique solution for every load)?"),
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
