"""What the commands share: the parser, --set/--option/--grid/--vary, the time limit,
loading a scene or an LCP file, the outputs (checked before anything is computed:
an existing file needs --overwrite) and the text layout of numbers."""

from __future__ import annotations

import argparse
import ast
import contextlib
from pathlib import Path

from .._common.strict_json import dumps, plain

__all__ = ["Once", "Parser", "assignments", "add_time_limit", "remaining_time",
           "loading", "add_scene_arguments", "scene_from_args", "load_target",
           "contact_labels", "number_text", "vector_text", "header", "print_json",
           "add_overwrite", "refuse_existing", "plot_path", "out_directory", "save",
           "parse_vary", "parse_grid"]


class Once(argparse.Action):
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


class Parser(argparse.ArgumentParser):
    """argparse, with its errors on one line like every other error of the command, and
    each single-valued option at most once."""

    def add_argument(self, *args, **kwargs):
        action = kwargs.get("action")
        if args and args[0].startswith("-") and action in (None, "store", "store_true"):
            kwargs["action"] = Once
            if action == "store_true":
                kwargs["flag"] = True
        return super().add_argument(*args, **kwargs)

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


# -- shared argument handling -----------------------------------------------------------
def assignments(items: list[str] | None, flag: str, literal: bool) -> dict:
    """``name=value`` pairs, each name once.  ``literal``: values are Python literals
    (never executed; ``ast.literal_eval``), a bare word is a string and ``a,b`` a tuple
    of them; otherwise real numbers."""
    from .._common import validate as iv
    from ..errors import OptionError, SceneError

    out: dict = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier():  # malformed flag (a bad value: SceneError)
            raise OptionError(f"{flag} must look like name=value, got {item!r}")
        if name in out:
            raise OptionError(f"{flag} {name} is given twice")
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


def add_time_limit(p: argparse.ArgumentParser, what: str, default=None) -> None:
    p.add_argument("--time-limit", type=float, default=default, metavar="SECONDS",
                   help=what + ("" if default is None else f" (default {default:g})"))


def remaining_time(args) -> float | None:
    """What is left of the command's ``--time-limit``: the limit covers the whole
    command, loading the scene included (:func:`main` starts the clock)."""
    deadline = getattr(args, "deadline", None)
    if deadline is None:
        from .._common import validate as iv

        return iv.time_limit(args.time_limit, "--time-limit")
    return deadline.remaining()


@contextlib.contextmanager
def loading(args):
    """Load under the command's time limit: a scene file's code never polls a deadline,
    so a timer signal interrupts it (main thread, POSIX; elsewhere it runs unbounded)."""
    from .._common.deadline import Deadline, Interrupted, interrupting
    from ..errors import NcoptError

    deadline = getattr(args, "deadline", None) or Deadline(None)
    try:
        with interrupting(deadline):
            yield
    except Interrupted:
        raise NcoptError(f"--time-limit {deadline.time_limit:g} s reached while loading the "
                         f"scene {args.scene!r} (its module or scene() had not returned)") \
            from None


def add_scene_arguments(p: argparse.ArgumentParser, *, parameters: bool = True) -> None:
    p.add_argument("scene",
                   help="scene module (.py, run as trusted code) or Siconos LCP file (.dat)")
    p.add_argument("--option", "-o", action="append", metavar="NAME=VALUE",
                   help="option of the scene's scene() function, e.g. "
                        "contacts=bilateral,unilateral (repeatable; see ncopt describe)")
    if parameters:
        p.add_argument("--set", "-s", action="append", metavar="NAME=VALUE", dest="set",
                       help="parameter value, e.g. mu1=0.4 (repeatable; see ncopt describe)")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")


def scene_from_args(args):
    with loading(args):
        return _scene_of(args)


def _scene_of(args):
    from ..mechanics.scene_files import load_scene

    return load_scene(args.scene, **assignments(args.option, "--option", literal=True))


def load_target(args):
    """The view of what the command works on (a ContactProblem, or an LCP from a data
    file), and the fields that describe it in reports."""
    from ..errors import OptionError, SceneError
    from ..lcp.view import as_problem

    path = Path(args.scene)
    options = assignments(args.option, "--option", literal=True)
    params = assignments(getattr(args, "set", None), "--set", literal=False)
    if path.suffix == ".dat":
        if options or params:
            raise OptionError("--option and --set apply to scene modules, not to LCP data files")
        if path.name.startswith("FC2D"):
            from ..lcp.siconos import read_fc2d

            lcp = read_fc2d(path).lcp()
        else:
            from ..lcp.siconos import read_lcp

            lcp = read_lcp(path)
        return as_problem(lcp), {"file": str(path), "k": lcp.k}
    if path.suffix != ".py" and not path.exists():
        raise SceneError(f"scene {str(path)!r} does not exist "
                         "(give a .py scene or a .dat LCP file)")
    with loading(args):  # the scene's code and its mechanics at the instant
        scene = _scene_of(args)
        view = as_problem(scene.problem(**params))
    return view, {"scene": scene.name, "options": plain(scene.options),
                  "parameters": dict((view.contact or view.cone).parameters)}


def contact_labels(view) -> dict:
    problem = view.contact or view.cone  # a contact problem, or one with 3D contacts at rest
    return {} if problem is None else problem.labels()


def number_text(v) -> str:
    v = float(v)
    return "0" if v == 0 else f"{v:.6g}"


def vector_text(values, names=None) -> str:
    """A float vector on one line, ``name = value`` when named; rounding noise prints as
    0 (the layout of :func:`ncopt.studies.report.vector_text`, shared with the report)."""
    from ..studies.report import vector_text as text

    return text(values, names)


def header(meta: dict) -> str:
    if "file" in meta:
        return f"LCP {meta['file']} (k = {meta['k']})"
    opts = ", ".join(f"{k}={v}" for k, v in meta["options"].items())
    pars = ", ".join(f"{k}={number_text(v)}" for k, v in meta["parameters"].items())
    return f"{meta['scene']}({opts}) at {pars}"


def print_json(meta: dict, body: dict) -> int:
    print(dumps({**meta, **body}, indent=2))
    return 0


# -- outputs, checked before anything is computed -----------------------------------------
def add_overwrite(p: argparse.ArgumentParser) -> None:
    p.add_argument("--overwrite", action="store_true",
                   help="replace output files that exist (without it they are refused)")


def refuse_existing(flag: str, value: str, paths, overwrite: bool) -> None:
    """The one rule of every command that writes: an output file that exists is refused
    unless --overwrite is given (checked before anything is computed)."""
    from ..errors import OptionError

    there = [p for p in paths if p.exists()]
    if not there or overwrite:
        return
    if len(paths) == 1 and str(paths[0]) == str(Path(value)):
        raise OptionError(f"{flag} {value!r} exists; pass --overwrite to replace it")
    raise OptionError(f"{flag} {value!r} already holds {', '.join(p.name for p in there)}; "
                      f"pass --overwrite to replace {'it' if len(there) == 1 else 'them'}")


def plot_path(value: str | None, flag: str = "--plot", *,
               overwrite: bool = False) -> Path | None:
    """A figure file to write: its directory must exist, matplotlib must know the
    format (and be installed), and an existing file needs ``--overwrite``."""
    from ..errors import NcoptError, OptionError

    if value is None:
        return None
    path = Path(value)
    if path.is_dir():
        raise OptionError(f"{flag} {value!r} is a directory; give a file name such as "
                          f"{str(path / 'figure.png')!r}")
    refuse_existing(flag, value, [path], overwrite)
    if not path.parent.is_dir():
        raise OptionError(f"{flag} {value!r}: directory {str(path.parent)!r} does not exist")
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:  # pragma: no cover - depends on the installation
        raise NcoptError(f"{flag} needs matplotlib (pip install 'ncopt[plot]')") from None
    formats = FigureCanvasBase.get_supported_filetypes()
    if path.suffix.lower().lstrip(".") not in formats:
        raise OptionError(f"{flag} {value!r}: the file name must end in one of "
                          f"{', '.join('.' + f for f in sorted(formats))}")
    return path


def out_directory(value: str, flag: str = "--out", *, files=(),
                   overwrite: bool = False) -> Path:
    """A directory to write ``files`` into (created if needed); those of them that exist
    need ``--overwrite``."""
    from ..errors import NcoptError, OptionError

    path = Path(value)
    if path.exists() and not path.is_dir():
        raise OptionError(f"{flag} {value!r} exists and is not a directory")
    refuse_existing(flag, value, [path / f for f in files], overwrite)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise NcoptError(f"{flag} {value!r} cannot be created: {exc.strerror}") from None
    return path


def save(fig, path: Path, flag: str = "--plot") -> None:
    from ..errors import NcoptError

    try:
        fig.savefig(path, dpi=120)
    except (OSError, ValueError) as exc:
        raise NcoptError(f"{flag}: cannot write {str(path)!r}: {exc}") from None


def parse_vary(text: str | None) -> tuple[str, ...] | None:
    from ..errors import OptionError

    if text is None:
        return None
    names = tuple(v.strip() for v in text.split(",") if v.strip())
    if not names:
        raise OptionError(f"--vary must name load parameters, comma-separated, got {text!r}")
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise OptionError(f"--vary names {', '.join(dup)} twice")
    return names


# -- ncopt sweep / ncopt analyze ----------------------------------------------------------
#: Memory per value of a grid dimension before the sweep sees it (the numpy array, a
#: tuple of Python floats and the floats themselves).
_BYTES_PER_GRID_VALUE = 64


def parse_grid(items: list[str] | None) -> dict:
    """``name=lo:hi:n`` (n evenly spaced values) or ``name=v1,v2,...``; each name once;
    sizes checked before anything is allocated."""
    import numpy as np

    from .._common import validate as iv
    from ..errors import OptionError

    form = "NAME=LO:HI:N (N values from LO to HI) or NAME=V1,V2,..."
    grid = {}
    for item in items or []:
        name, sep, spec = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier() or not spec.strip():
            raise OptionError(f"--grid {item!r}: expected {form}")
        if name in grid:
            raise OptionError(f"--grid {name} is given twice")
        if ":" in spec and len(spec.split(":")) != 3:
            raise OptionError(f"--grid {item!r}: expected {form}; {spec!r} has "
                              f"{len(spec.split(':'))} ':'-separated fields, not 3")
        try:
            if ":" in spec:
                lo, hi, n = spec.split(":")
                lo = iv.finite_scalar(f"--grid {name}: LO", lo.strip(), error=OptionError)
                hi = iv.finite_scalar(f"--grid {name}: HI", hi.strip(), error=OptionError)
                try:
                    n = int(n)
                except ValueError:
                    raise ValueError(f"N must be a whole number, got {n.strip()!r}") from None
                if n < 1:
                    raise ValueError("N must be at least 1")
                iv.affordable(f"--grid {name} with {n:,} values", n * _BYTES_PER_GRID_VALUE)
                values = np.linspace(lo, hi, n)
            else:
                values = np.array([iv.finite_scalar(f"--grid {name}", v.strip(),
                                                    error=OptionError)
                                   for v in spec.split(",")])
        except ValueError as exc:
            raise OptionError(f"--grid {item!r}: {exc} (expected {form})") from None
        grid[name] = values
    return grid
