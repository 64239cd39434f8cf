"""The gallery's glue: the arguments each example runs with, and its figures.

The examples write their figures with ``Figure.savefig`` to ``--out`` (they touch no
pyplot state), so sphinx-gallery's matplotlib scraper would find nothing: the scraper
here picks up the PNG files each example wrote into its own output directory, so
every figure on the site is produced by its script, with the arguments shown next to
it.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

#: Arguments of the documentation's build: grids small enough for a build of a minute
#: or two; ``NCOPT_DOCS_QUICK=1`` (the test) makes them smaller still.
ARGS = {
    "adversarial_loads_study": (["--n", "40"], ["--n", "8"]),
    "fig1b_no_paradox_regions": (["--n", "80"], ["--n", "12"]),
    "fig1c_classical_regions": (["--n", "150"], ["--n", "16"]),
    "remark2_falling_friction": (["--n", "120"], ["--n", "24"]),
    "rod_paradox_wedge": (["--n", "120"], ["--n", "16"]),
    "solo12_friction_regions": (["--n", "41", "--directions", "4"],
                                ["--n", "5", "--directions", "2"]),
    "stick_slip_regions": (["--n", "40"], ["--n", "8"]),
    "work_precision_study": (["--per-family", "1"], ["--per-family", "1"]),
}
_SEEN: set[Path] = set()


def _out(stem: str) -> Path:
    return Path(os.environ["NCOPT_DOCS_GALLERY_OUT"]) / stem


def arguments(stem: str) -> list[str]:
    """The arguments (without ``--out``) the site's build runs an example with."""
    full, quick = ARGS.get(stem, ([], []))
    return quick if os.environ.get("NCOPT_DOCS_QUICK_ARGS") else full


def reset_argv(gallery_conf, script_vars) -> list[str]:
    stem = Path(script_vars["src_file"]).stem
    out = _out(stem)
    if out.exists():
        shutil.rmtree(out)
    return [*arguments(stem), "--out", str(out)]


def scraper(block, block_vars, gallery_conf, **kwargs) -> str:
    from sphinx_gallery.scrapers import figure_rst

    out = _out(Path(block_vars["src_file"]).stem)
    new = sorted(p for p in out.glob("*.png") if p not in _SEEN) if out.exists() else []
    images = []
    for png, target in zip(new, block_vars["image_path_iterator"], strict=False):
        shutil.copyfile(png, target)
        _SEEN.add(png)
        images.append(target)
    if not images:
        return ""
    stem = Path(block_vars["src_file"]).stem
    command = " ".join([".venv/bin/python", f"examples/{stem}.py", *arguments(stem),
                        "--out", "out/figures"])
    return (f"Drawn when this site was built by ``{command}``.\n\n"
            + figure_rst(images, gallery_conf["src_dir"]))
