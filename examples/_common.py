"""Shared by the example scripts: where the scenes are and where figures go."""

from __future__ import annotations

import argparse
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
FIGURES = ROOT / "docs" / "figures"


def output_path(default_name: str, description: str) -> Path:
    """``--out PATH`` (default docs/figures/<name>) and ``--n`` for the grid size."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--out", type=Path, default=FIGURES / default_name)
    ap.add_argument("--n", type=int, default=300, help="grid points per axis")
    args = ap.parse_args()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    return args
