"""The ``ncopt`` command.

    ncopt describe SCENE [--option name=value ...] [--json]
    ncopt solve    SCENE [--option ...] [--set name=value ...] [--method M] [--json]
    ncopt certify | classify | adversary | analyze  SCENE [...]
    ncopt sweep    SCENE --grid name=lo:hi:n [...] --out FILE.nc
    ncopt bench    --out DIR [--quick]

SCENE is a scene module (``problems/painleve_klein.py``) or a Siconos LCP file
(``lcp_*.dat``, or a frictional-contact ``FC2D_*.dat`` in its LCP form).

What every command shares:

* ``--json`` prints what the results' ``as_dict()`` give (strict JSON: no NaN, ``null``
  for none, 0-based indices beside contact names, exact values as ``"p/q"`` strings),
  after the problem's own fields (scene, options, parameters, or file); the text is the
  results' ``summary()`` lines, laid out.
* ``--time-limit SECONDS`` bounds the whole command from its start (after the
  interpreter's start-up and ncopt's import), loading the scene included (a timer signal
  interrupts a scene's code that does not return: status 2), and the computation gets
  what is left (for ``bench``: each single solve).  A method stopped by it reports so
  (status ``limit_reached``); it is not an error.
* Bad input, an option given twice, and a scene file that fails (any exception,
  ``sys.exit`` inside it) exit with status 2 and one line naming the problem, never a
  traceback; outputs (``--out``, ``--plot``, ``--checkpoint``) are checked before
  anything is computed.

Every subcommand is a function ``_cmd_<name>(args) -> int`` registered in
:data:`COMMANDS` with the function that adds its arguments.
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path

from ._common.strict_json import dumps, plain

__all__ = ["main"]


class _Once(argparse.Action):
    """A single-valued option that may be given once: a second value would silently win
    (the repeatable options, --set, --option, --grid, take each name once)."""

    def __init__(self, option_strings, dest, flag=False, **kw):
        if flag:
            kw.update(nargs=0, default=False)
        self.flag = flag
        super().__init__(option_strings, dest, **kw)

    def __call__(self, parser, namespace, values, option_string=None):
        seen = namespace.__dict__.setdefault("_given", set())
        if self.dest in seen:
            raise argparse.ArgumentError(self, "given twice (give it once)")
        seen.add(self.dest)
        setattr(namespace, self.dest, True if self.flag else values)


class _Parser(argparse.ArgumentParser):
    """argparse, with its errors on one line like every other error of the command, and
    each single-valued option at most once."""

    def add_argument(self, *args, **kwargs):
        action = kwargs.get("action")
        if args and args[0].startswith("-") and action in (None, "store", "store_true"):
            kwargs["action"] = _Once
            if action == "store_true":
                kwargs["flag"] = True
        return super().add_argument(*args, **kwargs)

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


# -- shared argument handling -----------------------------------------------------------
def _assignments(items: list[str] | None, flag: str, literal: bool) -> dict:
    """``name=value`` pairs, each name once.  ``literal``: values are Python literals
    (never executed; ``ast.literal_eval``), a bare word is a string and ``a,b`` a tuple
    of them; otherwise real numbers."""
    from ._common import validate as iv
    from .errors import SceneError

    out: dict = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier():
            raise SceneError(f"{flag} must look like name=value, got {item!r}")
        if name in out:
            raise SceneError(f"{flag} {name} is given twice")
        out[name] = _literal(value.strip()) if literal else \
            iv.finite_scalar(f"{flag} {name}", value.strip(), error=SceneError)
    return out


def _literal(text: str):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        if "," in text:
            return tuple(_literal(t.strip()) for t in text.split(","))
        return text


def _add_time_limit(p: argparse.ArgumentParser, what: str, default=None) -> None:
    p.add_argument("--time-limit", type=float, default=default, metavar="SECONDS",
                   help=what + ("" if default is None else f" (default {default:g})"))


def _time_limit(args) -> float | None:
    """What is left of the command's ``--time-limit``: the limit covers the whole
    command, loading the scene included (:func:`main` starts the clock)."""
    deadline = getattr(args, "deadline", None)
    if deadline is None:
        from ._common import validate as iv

        return iv.time_limit(args.time_limit, "--time-limit")
    return deadline.remaining()


@contextlib.contextmanager
def _loading(args):
    """Load under the command's time limit: a scene file's code never polls a deadline,
    so a timer signal interrupts it (main thread, POSIX; elsewhere it runs unbounded)."""
    from ._common.deadline import Deadline, Interrupted, interrupting
    from .errors import NcoptError

    deadline = getattr(args, "deadline", None) or Deadline(None)
    try:
        with interrupting(deadline):
            yield
    except Interrupted:
        raise NcoptError(f"--time-limit {deadline.time_limit:g} s reached while loading the "
                         f"scene {args.scene!r} (its module or scene() had not returned)") \
            from None


def _add_scene_arguments(p: argparse.ArgumentParser, *, parameters: bool = True) -> None:
    p.add_argument("scene",
                   help="scene module (.py, run as trusted code) or Siconos LCP file (.dat)")
    p.add_argument("--option", "-o", action="append", metavar="NAME=VALUE",
                   help="option of the scene's scene() function, e.g. "
                        "contacts=bilateral,unilateral (repeatable; see ncopt describe)")
    if parameters:
        p.add_argument("--set", "-s", action="append", metavar="NAME=VALUE", dest="set",
                       help="parameter value, e.g. mu1=0.4 (repeatable; see ncopt describe)")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")


def _load_scene(args):
    with _loading(args):
        return _scene_of(args)


def _scene_of(args):
    from .mechanics.scene_files import load_scene

    return load_scene(args.scene, **_assignments(args.option, "--option", literal=True))


def _load_target(args):
    """The view of what the command works on (a ContactProblem, or an LCP from a data
    file), and the fields that describe it in reports."""
    from .errors import ProblemError, SceneError
    from .lcp.view import as_problem

    path = Path(args.scene)
    options = _assignments(args.option, "--option", literal=True)
    params = _assignments(getattr(args, "set", None), "--set", literal=False)
    if path.suffix == ".dat":
        if options or params:
            raise ProblemError("--option and --set apply to scene modules, not to LCP data files")
        if path.name.startswith("FC2D"):
            from .lcp.siconos import read_fc2d

            lcp = read_fc2d(path).lcp()
        else:
            from .lcp.siconos import read_lcp

            lcp = read_lcp(path)
        return as_problem(lcp), {"file": str(path), "k": lcp.k}
    if path.suffix != ".py" and not path.exists():
        raise SceneError(f"scene {str(path)!r} does not exist "
                         "(give a .py scene or a .dat LCP file)")
    with _loading(args):  # the scene's code and its mechanics at the instant
        scene = _scene_of(args)
        view = as_problem(scene.problem(**params))
    return view, {"scene": scene.name, "options": plain(scene.options),
                  "parameters": dict(view.contact.parameters)}


def _labels(view) -> dict:
    return {} if view.contact is None else view.contact.labels()


def _num(v) -> str:
    v = float(v)
    return "0" if v == 0 else f"{v:.6g}"


#: Entries below this fraction of a vector's largest entry are rounding noise of float
#: mechanics (a few ulps of the computation) and print as 0; --json keeps the floats.
_NOISE = 2.0 ** -46


def _vector(values, names=None) -> str:
    """A float vector on one line, ``name = value`` when named; noise prints as 0."""
    vals = [float(v) for v in values]
    top = max((abs(v) for v in vals if math.isfinite(v)), default=0.0)
    text = ["0" if abs(v) <= _NOISE * top else _num(v) for v in vals]
    if names:
        return ", ".join(f"{n} = {t}" for n, t in zip(names, text, strict=True))
    return "(" + ", ".join(text) + ")"


def _header(meta: dict) -> str:
    if "file" in meta:
        return f"LCP {meta['file']} (k = {meta['k']})"
    opts = ", ".join(f"{k}={v}" for k, v in meta["options"].items())
    pars = ", ".join(f"{k}={_num(v)}" for k, v in meta["parameters"].items())
    return f"{meta['scene']}({opts}) at {pars}"


def _print_json(meta: dict, body: dict) -> int:
    print(dumps({**meta, **body}, indent=2))
    return 0


# -- outputs, checked before anything is computed -----------------------------------------
def _plot_path(value: str | None, flag: str = "--plot") -> Path | None:
    """A figure file to write: its directory must exist and matplotlib must know the
    format (and be installed)."""
    from .errors import NcoptError

    if value is None:
        return None
    path = Path(value)
    if path.is_dir():
        raise NcoptError(f"{flag} {value!r} is a directory; give a file name such as "
                         f"{str(path / 'figure.png')!r}")
    if not path.parent.is_dir():
        raise NcoptError(f"{flag} {value!r}: directory {str(path.parent)!r} does not exist")
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:  # pragma: no cover - depends on the installation
        raise NcoptError(f"{flag} needs matplotlib (pip install 'ncopt[plot]')") from None
    formats = FigureCanvasBase.get_supported_filetypes()
    if path.suffix.lower().lstrip(".") not in formats:
        raise NcoptError(f"{flag} {value!r}: the file name must end in one of "
                         f"{', '.join('.' + f for f in sorted(formats))}")
    return path


def _out_directory(value: str, flag: str = "--out") -> Path:
    from .errors import NcoptError

    path = Path(value)
    if path.exists() and not path.is_dir():
        raise NcoptError(f"{flag} {value!r} exists and is not a directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise NcoptError(f"{flag} {value!r} cannot be created: {exc.strerror}") from None
    return path


def _save(fig, path: Path, flag: str = "--plot") -> None:
    from .errors import NcoptError

    try:
        fig.savefig(path, dpi=120)
    except (OSError, ValueError) as exc:
        raise NcoptError(f"{flag}: cannot write {str(path)!r}: {exc}") from None


# -- ncopt describe ----------------------------------------------------------------------
def _args_describe(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p, parameters=False)


def _describe(args) -> dict:
    """Parameters (defaults, bounds, descriptions, loads), options and contacts."""
    from .errors import ProblemError
    from .mechanics.scene_files import scene_options

    if Path(args.scene).suffix == ".dat":
        raise ProblemError("describe lists a scene module's parameters and options; an LCP "
                           "data file has neither (ncopt solve reads it)")
    import inspect

    given = _assignments(args.option, "--option", literal=True)
    scene = _load_scene(args)
    ps = scene.parameter_set
    empty = inspect.Parameter.empty

    def value(name, default):  # as the scene recorded it, else as given, else the default
        v = scene.options.get(name, given.get(name, default))
        return None if v is empty else plain(v)

    options = [{"name": n, "default": None if d is empty else plain(d),
                "required": d is empty, "value": value(n, d)}
               for n, d in scene_options(args.scene).items()]
    parameters = [{"name": n, "default": ps.defaults[n],
                   "bound": "positive" if n in ps.positive else
                   "non-negative" if n in ps.nonnegative else None,
                   "load": n in ps.loads, "description": ps.descriptions.get(n)}
                  for n in ps.names]
    return {"scene": scene.name, "file": str(args.scene), "description": scene.description,
            "options": options, "parameters": parameters,
            "loads": list(ps.loads),
            "contacts": [{"name": n, "kind": k} for n, k in zip(scene.contact_names,
                                                                 scene.kinds, strict=True)],
            "coordinates": None if scene.coordinate_names is None
            else list(scene.coordinate_names)}


def _option_text(v) -> str:
    """An option value as ``--option`` takes it (``a,b`` for a sequence)."""
    if v is None:
        return "-"
    if isinstance(v, list | tuple):
        return ",".join(_option_text(x) for x in v)
    return str(v)


def _cmd_describe(args) -> int:
    d = _describe(args)
    if args.json:
        return _print_json({}, d)
    print(f"{d['scene']}: {d['description']}" if d["description"] else d["scene"])
    print(f"file {d['file']}")
    if d["options"]:
        print("options (--option NAME=VALUE; arguments of scene()):")
        for o in d["options"]:
            default = "required" if o["required"] else f"default {_option_text(o['default'])}"
            print(f"  {o['name']:14s} = {_option_text(o['value']):24s} ({default})")
    else:
        print("options: none")
    print("parameters (--set NAME=VALUE):")
    width = max(len(p["name"]) for p in d["parameters"])
    for p in d["parameters"]:
        notes = [x for x in (p["bound"], "load" if p["load"] else None) if x]
        print(f"  {p['name']:{width}s}  {_num(p['default']):>10s}  {', '.join(notes):22s}"
              f"{p['description'] or ''}")
    print("contacts: " + ", ".join(f"{c['name']} ({c['kind']})" for c in d["contacts"]))
    if d["loads"]:
        print("loads (varied by ncopt adversary / analyze): " + ", ".join(d["loads"]))
    if d["coordinates"]:
        print("coordinates: " + ", ".join(d["coordinates"]))
    return 0


# -- ncopt solve -------------------------------------------------------------------------
def _args_solve(p: argparse.ArgumentParser) -> None:
    from .solvers import SOLVERS

    _add_scene_arguments(p)
    p.add_argument("--method", "-m", default="auto", choices=["auto", *sorted(SOLVERS)],
                   help="solution method (default: auto, a complete method chosen by the "
                        "problem's structure and size)")
    _add_time_limit(p, "stop the method after this long (the list may then be partial)")


def _cmd_solve(args) -> int:
    from .solvers import solve

    view, meta = _load_target(args)
    sols = solve(view, method=args.method, time_limit=_time_limit(args))
    if args.json:
        return _print_json(meta, sols.as_dict())
    labels = _labels(view)
    print(_header(meta))
    head, *pieces = sols.summary(pieces=True).splitlines()
    print(head)
    if "auto" in sols.info:
        print(f"method {sols.method} chosen by auto: {sols.info['auto']}")
    for line in pieces:
        print(line)
    if sols.pieces and sols.info["pieces"]["closed"]:
        # a continuum: the pieces above say what varies; the solutions lie on them
        print(f"the method's {len(sols.solutions)} solution(s) lie on these pieces "
              "(--json lists each)")
        return 0
    for i, s in enumerate(sols.solutions, 1):
        print(f"solution {i}: {s.summary(labels)}")
        for title, key in (("accelerations", "accelerations"),
                           ("gap accelerations", "gap_accelerations")):
            v = getattr(s, key)
            if v is not None and len(v):
                print(f"  {title:18s} {_vector(v, labels.get(key))}")
    if sols.solutions:
        print(f"worst residual {sols.residual:.2e}")
    return 0


# -- ncopt classify / ncopt adversary ----------------------------------------------------
def _add_plot_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--plot", metavar="PATH",
                   help="write the load-plane picture (the paper's Fig. 2 or 3; k = 1 or 2) "
                        "to PATH (.png, .pdf, .svg)")


def _write_load_plane(path: Path, view, **kw) -> None:
    from .studies.plot import load_plane

    _save(load_plane(view, **kw), path)


def _args_classify(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p)
    p.add_argument("--max-k", type=int, default=4, metavar="K",
                   help="largest k (>= 3) for which the count spectrum is computed (default 4)")
    _add_time_limit(p, "stop counting after this long (counts are then bounds)")
    _add_plot_argument(p)


def _cmd_classify(args) -> int:
    from .analysis.singularities import classify

    plot = _plot_path(args.plot)
    view, meta = _load_target(args)
    sing = classify(view, max_k=args.max_k, time_limit=_time_limit(args),
                    progress=sys.stderr.isatty())
    if args.json:
        _print_json(meta, sing.as_dict())
    else:
        print(_header(meta))
        print(sing.summary())
        if sing.k:
            print("pairs: " + ", ".join(view.label(i) for i in range(sing.k)))
        if sing.k == 2 and sing.matrix is not None:
            (a11, a12), (a21, a22) = sing.matrix
            print(f"a11* = {_num(a11)}, a22* = {_num(a22)}, "
                  f"det A* = {_num(sing.minors[(0, 1)])}, a12* = {_num(a12)}, "
                  f"a21* = {_num(a21)}")
        for s in sing.sectors:
            print(f"  {s.summary()}")
        if sing.k > 2 or not sing.sectors:
            for c, q in sing.witnesses.items():
                print(f"  a load with {c}: q = {_vector(q)}")
        if sing.continuum_load is not None:
            print(f"infinitely many solutions at q = {_vector(sing.continuum_load)}")
    if plot is not None:
        _write_load_plane(plot, view)
        if not args.json:
            print(f"wrote {plot}")
    return 0


def _args_adversary(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p)
    p.add_argument("--vary", metavar="NAMES",
                   help="only these load parameters change, comma-separated (e.g. Y,M); the "
                        "others stay at their values (default: every load of the LCP)")
    _add_time_limit(p, "stop the searches after this long (the best loads found so far)")
    _add_plot_argument(p)


def _vary(text: str | None) -> tuple[str, ...] | None:
    from .errors import ProblemError

    if text is None:
        return None
    names = tuple(v.strip() for v in text.split(",") if v.strip())
    if not names:
        raise ProblemError(f"--vary must name load parameters, comma-separated, got {text!r}")
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ProblemError(f"--vary names {', '.join(dup)} twice")
    return names


def _cmd_adversary(args) -> int:
    from .analysis.adversary import adversarial_loads

    plot = _plot_path(args.plot)
    vary = _vary(args.vary)
    view, meta = _load_target(args)
    adv = adversarial_loads(view, vary=vary, time_limit=_time_limit(args))
    labels = {} if view.pair_names is None else {"z": list(view.pair_names),
                                                 "w": list(view.pair_names)}
    if args.json:
        _print_json({**meta, "vary": None if vary is None else list(vary)}, adv.as_dict())
    else:
        print(_header(meta))
        print("over " + ("every load" if vary is None else f"loads varying {', '.join(vary)}")
              + ": " + adv.summary())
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
    _add_time_limit(p, "stop the exhaustive test after this long (verdict: undecided)")
    p.add_argument("--no-verify", action="store_true",
                   help="skip the independent exact re-check of the certificate")


def _cmd_certify(args) -> int:
    from .analysis.certificates import Witness, certify

    view, meta = _load_target(args)
    cert = certify(view, method=args.method, max_exhaustive_k=args.max_exhaustive_k,
                   time_limit=_time_limit(args))
    # the re-check costs about what the test did: within what is left of the limit
    verified = None if args.no_verify else cert.verify(time_limit=_time_limit(args))
    if args.json:
        _print_json(meta, {**cert.as_dict(), "verified": verified})
        return 0 if verified is not False else 1
    print(_header(meta))
    print(cert.summary())
    if cert.is_p is False:
        print("NOT uniquely solvable: for some loads there are several solutions or none")
    print(f"  {cert.method.value}: {cert.reason}")
    w = cert.witness
    if w is not None:
        print(f"  witness: {w.summary()}")
    if isinstance(w, Witness) and not w.physical:  # a principal-minor witness: its vectors
        names = [view.label(i) for i in range(cert.k)]
        what = "M" if view.kind == "lcp" else "A*"
        if w.index_set:
            print(f"  sign-reversing x   {_vector(w.vector, names)}   "
                  f"(x_i ({what} x)_i <= 0)")
        else:
            print(f"  null vector of A1  {_vector(w.vector, names)}")
        if w.load is not None:
            print(f"  witness load q     {_vector(w.load, names)}")
        if w.rhs is not None:
            print(f"  right-hand side B  {_vector(w.rhs, names)}   (A1 x - A2 y = B)")
        if not w.load_is_exact:
            print("  (the printed floats round the exact rational load, which --json gives)")
    if w is not None:
        for i, s in enumerate(w.solved if w.physical else w.solutions, 1):
            print(f"  solution {i}: {s.summary()}")
    if verified is not None:
        print(f"verified independently in exact arithmetic: {'yes' if verified else 'NO'}")
    elif not args.no_verify:
        print("verified independently in exact arithmetic: not finished within the time "
              "limit (run without --time-limit to re-check)")
    return 0 if verified is not False else 1


# -- ncopt sweep / ncopt analyze ----------------------------------------------------------
#: Memory per value of a grid dimension before the sweep sees it (the numpy array, a
#: tuple of Python floats and the floats themselves).
_BYTES_PER_GRID_VALUE = 64


def _parse_grid(items: list[str] | None) -> dict:
    """``name=lo:hi:n`` (n evenly spaced values) or ``name=v1,v2,...``; each name once;
    sizes checked before anything is allocated."""
    import numpy as np

    from ._common import validate as iv
    from .errors import ProblemError

    grid = {}
    for item in items or []:
        name, sep, spec = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier() or not spec:
            raise ProblemError(f"--grid must look like name=lo:hi:n or name=v1,v2,..., "
                               f"got {item!r}")
        if name in grid:
            raise ProblemError(f"--grid {name} is given twice")
        try:
            if ":" in spec:
                lo, hi, n = spec.split(":")
                lo = iv.finite_scalar(f"--grid {name}: lo", lo.strip())
                hi = iv.finite_scalar(f"--grid {name}: hi", hi.strip())
                n = int(n)
                if n < 1:
                    raise ValueError("n must be at least 1")
                iv.affordable(f"--grid {name} with {n:,} values", n * _BYTES_PER_GRID_VALUE)
                values = np.linspace(lo, hi, n)
            else:
                values = np.array([iv.finite_scalar(f"--grid {name}", v.strip())
                                   for v in spec.split(",")])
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
    p.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    p.add_argument("--checkpoint", metavar="DIR",
                   help="write finished chunks here; rerunning resumes from them")
    p.add_argument("--workers", type=int, default=0, metavar="N",
                   help="run chunks in N worker processes (default: in this process)")
    p.add_argument("--plot", metavar="PATH", help="also draw the region map (1 or 2 parameters)")
    _add_time_limit(p, "start no chunk after this long (the file then marks what was not "
                       "computed; rerun with --checkpoint to go on)")


def _netcdf_path(args) -> Path:
    from .errors import NcoptError

    path = Path(args.out)
    if path.suffix != ".nc":
        raise NcoptError(f"--out {args.out!r}: the sweep is written as netCDF; give a file "
                         "name ending in .nc")
    if path.is_dir():
        raise NcoptError(f"--out {args.out!r} is a directory; give a file name ending in .nc")
    if path.exists() and not args.overwrite:
        raise NcoptError(f"--out {args.out!r} exists; pass --overwrite to replace it")
    if not path.parent.is_dir():
        raise NcoptError(f"--out {args.out!r}: directory {str(path.parent)!r} does not exist")
    return path


def _cmd_sweep(args) -> int:
    import concurrent.futures

    from ._common import validate as iv
    from .errors import NcoptError, ProblemError
    from .studies.sweeps import sweep

    out = _netcdf_path(args)
    grid = _parse_grid(args.grid)
    plot = _plot_path(args.plot)
    if plot is not None and len(grid) > 2:
        raise ProblemError(f"--plot draws a region map over 1 or 2 parameters; --grid names "
                           f"{len(grid)} ({', '.join(grid)})")
    workers = iv.integer("--workers", args.workers, minimum=0, maximum=1024)
    fixed = _assignments(args.set, "--set", literal=False)
    scene = _load_scene(args)
    limit = _time_limit(args)  # what loading left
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
        from .studies.plot import region_map

        _save(region_map(ds), plot)
    summary = _sweep_summary(ds, args.what)
    files = [str(out)] + ([str(plot)] if plot is not None else [])
    if args.json:
        return _print_json({"scene": scene.name, "options": plain(scene.options)},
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
            values["infinitely many" if u == math.inf else _num(u)] = c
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


def _args_analyze(p: argparse.ArgumentParser) -> None:
    _add_scene_arguments(p)
    p.add_argument("--grid", "-g", action="append", metavar="NAME=LO:HI:N",
                   help="also map the regions over one or two parameters (repeatable)")
    p.add_argument("--out", metavar="DIR", help="write report.json and the figures here")
    p.add_argument("--vary", metavar="NAMES",
                   help="load parameters for the worst-load search, comma-separated "
                        "(default: the scene's load parameters)")
    _add_time_limit(p, "seconds for the whole report (each stage gets what is left)")


def _cmd_analyze(args) -> int:
    from .errors import ProblemError
    from .studies.report import analyze, format_report

    grid = _parse_grid(args.grid)
    if len(grid) > 2:
        raise ProblemError(f"--grid names {len(grid)} parameters; a region map has 1 or 2")
    if grid and Path(args.scene).suffix == ".dat":
        raise ProblemError("--grid needs a scene module, not an LCP data file")
    out = None if args.out is None else _out_directory(args.out)
    vary = _vary(args.vary) or "loads"
    view, meta = _load_target(args)
    scene = _load_scene(args) if grid else None
    report = analyze(view, scene=scene, grid=grid, out=out, vary=vary,
                     time_limit=_time_limit(args), progress=None if sys.stderr.isatty()
                     else False)
    if args.json:
        return _print_json(meta, report)
    print(format_report(report, header=_header(meta)))
    return 0


# -- ncopt bench -------------------------------------------------------------------------
def _args_bench(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true",
                   help="a subset of scenes and settings (well under a minute)")
    p.add_argument("--out", metavar="DIR", required=True,
                   help="write results.csv and the work-precision plots (*.png) here")
    _add_time_limit(p, "time limit of every single solve", default=20.0)


def _cmd_bench(args) -> int:
    from .studies import bench

    limit = _time_limit(args)
    out = _out_directory(args.out)
    rows = bench.run(quick=args.quick, time_limit=limit,
                     progress=None if sys.stderr.isatty() else False)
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
    "describe": (_args_describe, _cmd_describe,
                 "a scene's parameters (defaults, bounds, loads), options and contacts"),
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
    parser = _Parser(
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
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a one-line usage error (status 2)
        return exc.code if isinstance(exc.code, int) else 2
    if args.command is None:
        parser.print_help()
        return 2
    try:
        if hasattr(args, "time_limit") and args.command != "bench":
            # the limit covers the whole command (bench: each single solve)
            from ._common import validate as iv
            from ._common.deadline import Deadline

            args.deadline = Deadline(iv.time_limit(args.time_limit, "--time-limit"))
        return COMMANDS[args.command][1](args)
    except NcoptError as exc:
        print(f"ncopt {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ncopt: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `ncopt solve ... | head`: the reader left, not an error
        sys.stderr = open(os.devnull, "w")  # noqa: SIM115 - silence the flush at exit
        return 0


def _one_line(exc: Exception) -> str:
    return " ".join(str(exc).split())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
