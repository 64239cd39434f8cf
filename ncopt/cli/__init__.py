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

Every subcommand is a function ``<name>_command(args) -> int`` registered in
:data:`COMMANDS` with the function that adds its arguments; one module per group of
commands (:mod:`.describe`, :mod:`.solving`, :mod:`.loads`, :mod:`.studies`), what they
share in :mod:`._options`.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable

from ._options import Parser
from .describe import describe_arguments, describe_command
from .loads import adversary_arguments, adversary_command, classify_arguments, classify_command
from .solving import certify_arguments, certify_command, solve_arguments, solve_command
from .studies import (
    analyze_arguments,
    analyze_command,
    bench_arguments,
    bench_command,
    sweep_arguments,
    sweep_command,
)
from .threshold import threshold_arguments, threshold_command

__all__ = ["main", "build_parser", "COMMANDS"]


#: name -> (add-arguments function, command function, one-line help)
COMMANDS: dict[str, tuple[Callable, Callable, str]] = {
    "describe": (describe_arguments, describe_command,
                 "a scene's parameters (defaults, bounds, loads), options and contacts"),
    "solve": (solve_arguments, solve_command, "list every solution (accelerations, reactions)"),
    "classify": (classify_arguments, classify_command,
                 "the singularity: fold, cusp, double fold (cases a-h), exact solution counts"),
    "adversary": (adversary_arguments, adversary_command,
                  "the loads with the most solutions and with none, deepest in their regions"),
    "certify": (certify_arguments, certify_command,
                "a unique solution for every load, with proof: A* a P-matrix (Proposition 1), "
                "or for sticking contacts one solution for every applied force"),
    "analyze": (analyze_arguments, analyze_command,
                "the whole report: solutions, certificate, singularity, worst loads, region map"),
    "threshold": (threshold_arguments, threshold_command,
                  "every parameter value where the criterion changes, as certified brackets"),
    "sweep": (sweep_arguments, sweep_command,
              "certify, classify or solve over a grid (netCDF out)"),
    "bench": (bench_arguments, bench_command,
              "error against run time for every method on ordinary, stiff, extreme scenes"),
}


def build_parser() -> argparse.ArgumentParser:
    """The parser of the ``ncopt`` command: one subcommand per entry of
    :data:`COMMANDS`, each with its options and help (what ``ncopt COMMAND --help``
    prints; the documentation renders it).

    Returns
    -------
    argparse.ArgumentParser
        Its errors exit with status 2 and one line; single-valued options may be given
        once.
    """
    parser = Parser(
        prog="ncopt",
        description="Every solution of the fundamental problem of dynamics with Coulomb "
                    "friction (Painleve paradoxes), with proofs.")
    from .. import __version__

    parser.add_argument("--version", action="version", version=f"ncopt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (add_args, _, help_) in COMMANDS.items():
        add_args(sub.add_parser(name, help=help_, description=help_))
    return parser


def main(argv: list[str] | None = None) -> int:
    from ..errors import NcoptError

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
            from .._common import validate as iv
            from .._common.deadline import Deadline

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
