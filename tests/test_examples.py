"""The example scripts run and write their figures; region maps label what they show."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import PROBLEMS, ROOT

import ncopt
from ncopt.studies.plot import region_map

EXAMPLES = ["fig1b_no_paradox_regions", "fig1c_classical_regions", "rod_paradox_wedge",
            "adversarial_loads_study", "work_precision_study", "remark2_falling_friction"]


@pytest.mark.slow
@pytest.mark.parametrize("name", EXAMPLES)
def test_example_writes_its_figure(tmp_path, name):
    out = tmp_path / f"{name}.png"
    r = subprocess.run([sys.executable, str(ROOT / "examples" / f"{name}.py"), "--n", "24",
                        "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10_000 and f"wrote {out}" in r.stdout
    if name == "work_precision_study":
        assert "unflagged wrong answers: 0" in r.stdout
    if name == "remark2_falling_friction":  # no paradox of non-existence; three in the band
        assert "0 loads without a solution" in r.stdout
        assert "all inside the band" in r.stdout and ": True; every load" in r.stdout
        assert "every load inside it has three: True" in r.stdout


@pytest.mark.slow
def test_example_writes_into_a_new_temporary_directory_by_default(tmp_path):
    tracked = {p: p.stat().st_mtime_ns for p in (ROOT / "docs").rglob("*.png")}
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "fig1c_classical_regions.py"),
                        "--n", "16"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    written = Path(r.stdout.split("wrote ", 1)[1].split()[0])
    assert written.exists() and ROOT not in written.parents
    assert written.parent.name.startswith("ncopt-example-")
    assert tracked == {p: p.stat().st_mtime_ns for p in (ROOT / "docs").rglob("*.png")}
    d = tmp_path / "figs"  # a directory: the script's own file name inside it
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "fig1c_classical_regions.py"),
                        "--n", "16", "--out", str(d)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0 and (d / "fig1c_classical_regions.png").exists()


@pytest.mark.slow
def test_rod_example_finds_the_minimum_near_four_thirds(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "rod_paradox_wedge.py"),
                        "--n", "120", "--out", str(tmp_path / "r.png")],
                       capture_output=True, text=True, timeout=300)
    first = float(r.stdout.split("smallest paradoxical mu on the grid: ")[1].split()[0])
    assert 4 / 3 <= first <= 4 / 3 + 4 / 119  # within one grid step above 4/3
    assert "trailing end paradox-free everywhere: True" in r.stdout


def test_region_map_has_one_legend_entry_per_region():
    mu = np.linspace(0.05, 6, 30)
    ds = ncopt.sweep(PROBLEMS / "painleve_klein.py", grid={"mu1": mu, "mu2": mu},
                     what="classify")
    fig = region_map(ds)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["regular", "cusp (case d)", "fold (case e)"]
    cert = ncopt.sweep(PROBLEMS / "painleve_klein.py", grid={"mu1": mu}, what="certify")
    fig = region_map(cert)  # one parameter: a strip
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["unique solution (P)", "paradox (not P)"]
    with pytest.raises(ncopt.ProblemError, match="variable 'count' is not in the dataset"):
        region_map(ds, "count")


def test_readme_scene_snippet_is_a_working_scene(tmp_path):
    text = (ROOT / "README.md").read_text()
    block = text.split("## Writing a scene", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    path = tmp_path / "particle.py"
    path.write_text(block)
    sols = ncopt.solve(ncopt.load_scene(path).problem(mu=0.5, F=-2.0))
    # N = 2 balances F; friction -mu N decelerates the sliding mass
    assert sols.count == 1
    np.testing.assert_allclose(sols[0].reactions, [2.0])
    np.testing.assert_allclose(sols[0].accelerations, [-1.0, 0.0])
