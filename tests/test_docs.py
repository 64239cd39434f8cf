"""The documentation: the site builds without warnings, and the README stays short and
runnable.

The build runs the gallery's examples (small grids: ``NCOPT_DOCS_QUICK=1``), so it is
marked slow; CI runs slow tests.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

import ncopt

DOCS = ROOT / "docs"
README = ROOT / "README.md"


def _shell_lines(text: str) -> list[str]:
    """The command lines of a Markdown text: the lines of its ```sh blocks and the
    inline commands (``.venv/bin/...``, ``python ...``, ``ncopt ...`` with a path) of its
    prose and tables."""
    blocks = re.findall(r"```sh\n(.*?)```", text, flags=re.S)
    lines = [line.strip() for b in blocks for line in b.splitlines()
             if line.strip() and not line.lstrip().startswith("#")]
    inline = re.findall(r"`((?:\.venv/bin/|python3? |ncopt |pip |mkdir )[^`]*)`", text)
    # a span naming a path is a command to run; ``ncopt analyze`` alone names one
    return lines + [c.strip() for c in inline if "/" in c]


def _commands(line: str) -> list[str]:
    """The simple commands of a shell line (split at &&, ;, |)."""
    return [c.strip() for c in re.split(r"&&|;|\|", line) if c.strip()]


def _markdown_pages() -> list[Path]:
    return sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts
                  and "auto_examples" not in p.parts)


@pytest.mark.parametrize("page", [README, *_markdown_pages()], ids=lambda p: p.name)
def test_every_command_uses_the_virtual_environment(page):
    """A bare ``python benchmarks/...`` or ``ncopt ...`` fails outside the venv: every
    command is ``.venv/bin/...`` (or makes the venv: ``python3 -m venv``), or the page
    says to activate it."""
    bare = []
    for line in _shell_lines(page.read_text()):
        for cmd in _commands(line):
            first = cmd.split()[0]
            if first in ("python", "python3", "pip", "ncopt", "pytest", "sphinx-build") and \
                    not cmd.startswith("python3 -m venv"):
                bare.append(cmd)
    assert not bare, f"{page.name}: commands outside the venv: {bare}"


@pytest.mark.parametrize("page", [README, *_markdown_pages()], ids=lambda p: p.name)
def test_documented_commands_write_under_out_or_a_named_place(page):
    """The tour's outputs used to land untracked in the repository's root (report/,
    solo/, rod.nc, fig3.png): every output of a documented command goes under out/
    (ignored by git) or docs/ (the site's own build and the benchmark record)."""
    assert "/out/" in (ROOT / ".gitignore").read_text().split()
    for line in _shell_lines(page.read_text()):
        for _flag, path in re.findall(r"(--out|--plot|--checkpoint)[ =](\S+)", line):
            placeholder = path.strip("[]").isupper()  # --out DIR: the user names it
            assert placeholder or path.startswith(("out/", "docs/")), (page.name, line)


def test_readme_is_short_and_links_into_the_site():
    text = README.read_text()
    assert len(text.encode()) <= 10_000
    for page in ("getting_started", "guide/index", "concepts/glossary", "api/index",
                 "benchmarks"):
        assert f"docs/{page}.md" in text, page
        assert (DOCS / f"{page}.md").exists(), page
    # the job table: job -> command -> what you get
    assert "| job | command | what you get |" in text


def test_readme_test_command_is_what_ci_runs():
    text = README.read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    command = next(line for line in _shell_lines(text) if "pytest" in line
                   and "not slow" not in line)
    assert command == ('python3 -m venv .venv && .venv/bin/pip install -q -e ".[test]" '
                       "&& .venv/bin/python -m pytest -q")
    assert command in ci
    assert '-m "not slow"' in text and "minutes" in text


def test_glossary_defines_every_term_of_the_output():
    """Each term the results print (and the issue's list) has its own entry."""
    text = (DOCS / "concepts" / "glossary.md").read_text()
    entries = set(re.findall(r"^(\S.*)\n: ", text, flags=re.M))
    defined = " ".join(entries)
    for term in ["A\\*", "B\\*", "S\\*", "e1′, e2′ (e′)", "s1, s2 (s)", "L1, L2, L3, L4",
                 "pattern", "index", "degree", "kind", "case", "continuum", "piece",
                 "count", "complete", "degenerate", "modes", "reactions", "residual",
                 "status", "is_p", "witness", "margin", "sectors", "counts", "unique",
                 "component", "out_of_range", "multiple", "no_solution"]:
        assert term in defined, term
    for kind in ("regular", "fold", "cusp", "double_fold", "singular", "degenerate"):
        assert f"`{kind}`" in text, kind
    for status in ncopt.Status:
        assert f"`{status.value}`" in text, status
    for method in ncopt.CertificateMethod:
        assert f"`{method.value}`" in text, method
    from ncopt.studies.report import criterion_title

    for criterion in ncopt.Criterion:  # as the report and ncopt certify print it
        assert f"`{criterion.value}`" in text, criterion
        assert criterion_title(criterion).replace("*", "\\*") in " ".join(text.split())
    for mode in ("sliding", "open", "stick", "slip"):
        assert f"`{mode}`" in text, mode


def test_the_docs_python_snippets_run(monkeypatch):
    """The README's, getting-started, thresholds and Siconos pages' Python runs as
    written, from the repository's root (the snippets use relative paths)."""
    monkeypatch.chdir(ROOT)
    for page in ("../README.md", "getting_started.md", "guide/thresholds.md",
                 "guide/siconos.md"):
        blocks = re.findall(r"```python\n(.*?)```", (DOCS / page).read_text(), flags=re.S)
        assert blocks, page
        exec(compile("\n".join(blocks), page, "exec"), {"__name__": "snippet"})


@pytest.mark.slow
def test_site_builds_without_warnings(tmp_path):
    """``sphinx -W``: every page, the API of every public name, the CLI reference from
    the parser, and the gallery running every example (small grids)."""
    pytest.importorskip("sphinx_gallery")
    pytest.importorskip("pinocchio")  # the Solo-12 example
    out = tmp_path / "html"
    env = {**os.environ, "NCOPT_DOCS_QUICK": "1"}
    r = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                        "html", "-d", str(tmp_path / "doctrees"), str(DOCS), str(out)],
                       cwd=ROOT, capture_output=True, text=True, timeout=1200, env=env)
    assert r.returncode == 0, r.stderr[-4000:]
    # every public name has its entry in the API reference
    import sphinx.util.inventory as inventory

    with open(out / "objects.inv", "rb") as f:
        inv = inventory.InventoryFile.load(f, "", os.path.join)
    documented = set().union(*(set(v) for v in (inv.data if hasattr(inv, "data") else
                                                 inv).values()))
    missing = [n for n in ncopt.__all__ if f"ncopt.{n}" not in documented]
    assert not missing, missing
    # every command of the parser has its section, with its options
    from ncopt.cli import build_parser

    cli = (out / "api" / "cli.html").read_text()
    sub = next(a for a in build_parser()._actions if hasattr(a, "choices") and a.choices)
    for name, parser in sub.choices.items():
        assert f'id="ncopt-{name}"' in cli, name
        for action in parser._actions:
            for flag in action.option_strings:
                assert flag in cli, (name, flag)
    # every example ran and its figure is on its page
    for script in sorted((ROOT / "examples").glob("[!_]*.py")):
        page = (out / "auto_examples" / f"{script.stem}.html").read_text()
        assert f"sphx_glr_{script.stem}_001.png" in page, script.stem
        assert f"examples/{script.stem}.py" in page


@pytest.mark.slow
def test_readme_commands_run_as_written(tmp_path, monkeypatch, capsys):
    """Every ncopt command of the README (its job table and its blocks) exits 0, run in
    a directory that looks like a fresh clone (problems/ and tests/data/ beside it); in
    this process, through ``ncopt.cli.main``, to spare a start-up per command."""
    from ncopt.cli import main

    (tmp_path / "problems").symlink_to(ROOT / "problems")
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "data").symlink_to(ROOT / "tests" / "data")
    monkeypatch.chdir(tmp_path)
    ran = []
    for line in _shell_lines(README.read_text()):
        for cmd in _commands(line):
            if re.search(r"\b[A-Z]{3,}\b", cmd):
                continue  # a placeholder (SCENE, NAME=LO:HI:N)
            args = cmd.split()
            if args[0] == "mkdir":
                (tmp_path / args[-1]).mkdir(parents=True, exist_ok=True)
            elif args[0] == ".venv/bin/ncopt" and len(args) > 1:
                status = main(args[1:])
                assert status == 0, (cmd, capsys.readouterr().err[-2000:])
                ran.append(args[1])
    assert {"analyze", "solve", "certify", "classify", "adversary", "sweep", "bench",
            "describe"} <= set(ran)
    assert (tmp_path / "out" / "report" / "report.json").exists()
