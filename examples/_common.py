"""Shared by the example scripts: where the scenes are and where figures go.

Every example takes ``--out``: a figure file (``--out out/fig.png``) or a directory
(``--out out/figures``: the script's own file name inside it).  By default the figure
goes into a new temporary directory, so that running an example never writes into the
repository unless asked to (``out/`` is ignored by git).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
_FIGURE_SUFFIXES = {".png", ".pdf", ".svg"}


def title(doc: str) -> str:
    """The first non-empty line of a docstring (the example's title); sphinx-gallery
    runs the scripts without their docstring, hence the empty default."""
    return next((line.strip() for line in (doc or "").splitlines() if line.strip()), "")


def parser(doc: str, *, n: int | None = 300) -> argparse.ArgumentParser:
    """``--out PATH`` and (when ``n`` is given) ``--n`` for the grid size."""
    ap = argparse.ArgumentParser(description=title(doc))
    ap.add_argument("--out", type=Path, default=None,
                    help="the figure file, or a directory for it (default: a new "
                         "temporary directory)")
    if n is not None:
        ap.add_argument("--n", type=int, default=n, help=f"grid points per axis (default {n})")
    return ap


def figure_path(out: Path | None, default_name: str) -> Path:
    """Where the figure goes: ``out`` if it names a figure file, else
    ``out/default_name`` (``out`` created), else a new temporary directory."""
    if out is None:
        out = Path(tempfile.mkdtemp(prefix="ncopt-example-"))
    if out.suffix.lower() in _FIGURE_SUFFIXES:
        out.parent.mkdir(parents=True, exist_ok=True)
        return out
    out.mkdir(parents=True, exist_ok=True)
    return out / default_name


def output_path(default_name: str, doc: str, *, n: int = 300):
    """Parse ``--out`` and ``--n``; ``args.out`` is then the figure's path."""
    args = parser(doc, n=n).parse_args()
    args.out = figure_path(args.out, default_name)
    return args
