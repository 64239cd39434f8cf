"""Sphinx configuration of ncopt's documentation site.

Build (from the repository's root, in the project's virtual environment)::

    .venv/bin/python -m sphinx -W --keep-going -b html docs docs/_build/html

``NCOPT_DOCS_QUICK=1`` runs the gallery's examples on small grids (the test does).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import ncopt  # noqa: E402

project = "ncopt"
author = "the ncopt developers"
copyright = "2026, the ncopt developers"
version = release = ncopt.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.intersphinx",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "ncopt_cli_doc",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "bench", "figures", "**/GALLERY_HEADER.rst"]
templates_path = []
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

html_theme = "pydata_sphinx_theme"
html_title = "ncopt"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}
html_static_path = []
# pages without sub-pages: no empty "Section Navigation" column
html_sidebars = {"index": [], "getting_started": [], "benchmarks": []}

autodoc_default_options = {"members": True}
autodoc_typehints = "none"
autosummary_generate = False
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
intersphinx_mapping = {}

_QUICK = bool(os.environ.get("NCOPT_DOCS_QUICK"))
os.environ["NCOPT_DOCS_GALLERY_OUT"] = str(HERE / "_build" / "gallery-out")
os.environ["NCOPT_DOCS_QUICK_ARGS"] = "1" if _QUICK else ""

sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/[^_][^/]*\.py$",
    "ignore_pattern": r"(^|/)_[^/]*\.py$",
    "reset_argv": "ncopt_docs_gallery.reset_argv",
    "image_scrapers": ("ncopt_docs_gallery.scraper",),
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "write_computation_times": False,
    "plot_gallery": "True",
    # every build runs every example again: a figure must come from today's code, not
    # from a cache keyed by the script's text alone
    "run_stale_examples": True,
}


# -- the API reference: every name of ``ncopt.__all__``, generated at each build ---------
_SECTIONS = {"lcp": "Problems: LCPs and the defining mapping",
             "mechanics": "Scenes and contact problems",
             "solvers": "Solving: methods and results",
             "analysis": "Analyses: certificates, singularities, adversarial loads",
             "studies": "Parameter studies",
             "errors": "Errors"}


def _write_api_reference(path: Path) -> None:
    """``api/reference.rst``: one autodoc entry per public name, grouped by layer, so a
    name added to ``ncopt.__all__`` is documented without editing the site."""
    import inspect

    groups: dict[str, list[str]] = {key: [] for key in _SECTIONS}
    for name in ncopt.__all__:
        obj = getattr(ncopt, name)
        layer = getattr(obj, "__module__", "ncopt").split(".")[1:2] or ["errors"]
        groups.setdefault(layer[0], []).append(name)
    lines = ["Reference: ``import ncopt``", "=" * 27, "",
             "Every name that ``import ncopt`` exports (``ncopt.__all__``), by layer of "
             "the data flow (scene, problem, method, result, analysis, study).", ""]
    for key, names in groups.items():
        if not names:
            continue
        title = _SECTIONS.get(key, key)
        lines += [title, "-" * len(title), ""]
        for name in names:
            obj = getattr(ncopt, name)
            if inspect.isclass(obj):
                lines += [f".. autoclass:: ncopt.{name}", "   :members:", ""]
            elif callable(obj):
                lines += [f".. autofunction:: ncopt.{name}", ""]
            else:
                lines += [f".. autodata:: ncopt.{name}", ""]
    text = "\n".join(lines)
    if not path.exists() or path.read_text() != text:  # unchanged: no rebuild
        path.write_text(text)


_write_api_reference(HERE / "api" / "reference.rst")


# -- docstrings: |x| is an absolute value in ncopt's docstrings, never a substitution ----
_ABS = __import__("re").compile(r"(?<![`\\\w|])\|([^|`\n]{1,40}?)\|(?![`\w|])")


def _absolute_values(app, what, name, obj, options, lines):
    """Escape ``|N|``, ``|det A|`` (absolute values in plain text) so that reST does not
    read them as substitution references; ``|x|`` inside literals is left alone."""
    for i, line in enumerate(lines):
        stripped = line.lstrip()
        if "|" not in line or stripped.startswith(("| ", "+-", "+=")) or stripped == "|":
            continue  # a line block or a table row: reST's own bars
        parts = line.split("``")
        parts[::2] = [_ABS.sub(lambda m: "\\|" + m.group(1) + "\\|", p) for p in parts[::2]]
        lines[i] = "``".join(parts)


def setup(app):
    app.connect("autodoc-process-docstring", _absolute_values)
