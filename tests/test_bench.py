"""ncopt bench: the work-precision study, its table and plots; the zigzag scene."""

from __future__ import annotations

import csv
import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import PROBLEMS, ROOT

import ncopt
from ncopt.cli import main
from ncopt.studies import bench


def _sols(points, count=None, status=ncopt.Status.SOLVED):
    sols = [ncopt.Solution(z=np.array(z, float), w=np.array(w, float)) for z, w in points]
    return ncopt.Solutions(problem=None, lcp=None, method="x", status=status,
                           solutions=tuple(sols), complete=False, degenerate=False, time=0.0)


def test_compare_counts_missed_spurious_and_distance():
    exact = _sols([([1.0, 0.0], [0.0, 2.0]), ([0.0, 0.0], [1.0, 1.0])])
    found = _sols([([1.0 + 1e-10, 0.0], [0.0, 2.0]), ([5.0, 5.0], [0.0, 0.0])])
    c = bench.compare(found, exact)
    assert c["missed"] == 1 and c["spurious"] == 1
    assert c["error"] == 1.0 and c["set_error"] == 1.0
    same = bench.compare(_sols([([1.0 + 1e-10, 0.0], [0.0, 2.0])]), _sols([([1.0, 0.0],
                                                                            [0.0, 2.0])]))
    assert same["missed"] == same["spurious"] == 0
    assert same["error"] == pytest.approx(1e-10 / 2.0)
    nothing = bench.compare(_sols([]), _sols([]))
    assert nothing == {"error": 0.0, "missed": 0, "spurious": 0, "set_error": 0.0}


def test_every_family_comes_from_mechanics_and_names_itself():
    full = bench.scenes()
    assert {s.family for s in full} == set(bench.FAMILIES)
    for s in full:
        assert s.name.startswith(s.family + "/")
        assert s.path == bench.MULTIBODY or s.path.endswith(".py")
    labels = " ".join(s.label for s in full)
    for needle in ("mass ratio 1e8", "cond(C)=1e12", "2cot(phi)(1-1e-9)", "pi/2-1e-9",
                   "Y=-1e12", "Y=-1e-12", "mu=100", "paradox boundary"):
        assert needle in labels
    assert {s.name for s in bench.scenes(quick=True)} < {s.name for s in full}


def test_run_rows_csv_and_plot(tmp_path):
    scenes = [s for s in bench.scenes(quick=True) if "rod mu=1.5" in s.label
              or "mass ratio 1e8" == s.label.split("zigzag ")[-1]]
    settings = [s for s in bench.settings(quick=True) if s[1] in ("exact", "tol=1e-9",
                                                                  "pivot_tol=1e-12")]
    rows = bench.run(scenes, settings)
    assert len(rows) == len(scenes) * len(settings)
    by = {(r["scene"], r["method"]): r for r in rows}
    rod = by[("ordinary/rod mu=1.5 theta=1.1 spinning", "milp")]
    assert rod["exact_count"] == 2 and rod["count"] == 2 and rod["missed"] == 0
    assert rod["complete"] and rod["error"] <= bench.TOLERANCE
    lemke = by[("ordinary/rod mu=1.5 theta=1.1 spinning", "lemke")]
    assert lemke["missed"] == 1 and lemke["spurious"] == 0 and not lemke["complete"]
    path = bench.write_csv(rows, tmp_path / "results.csv")
    with path.open() as fh:
        table = list(csv.DictReader(fh))
    assert {"scene", "method", "error", "time"} <= set(table[0])
    assert len(table) == len(rows)
    again = bench.read_csv(path)  # a saved study can be drawn again
    assert [(s["method"], s["missed"], s["flagged"]) for s in bench.summarize(again)] == \
        [(s["method"], s["missed"], s["flagged"]) for s in bench.summarize(rows)]
    bench.plot_work_precision(rows, tmp_path / "wp.png")
    assert (tmp_path / "wp.png").stat().st_size > 10_000


@pytest.mark.slow
def test_cli_bench_quick_writes_table_and_plots(tmp_path, capsys):
    assert main(["bench", "--quick", "--out", str(tmp_path / "b")]) == 0
    out = capsys.readouterr().out
    assert "unflagged wrong" in out and "work_precision.png" in out
    with (tmp_path / "b" / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert {r["method"] for r in rows} == {"enumerate", "milp", "mpcc", "lemke"}
    assert {r["scene"].split("/")[0] for r in rows} == set(bench.FAMILIES)
    assert sorted(p.name for p in (tmp_path / "b").glob("*.png")) == [
        "work_precision.png", "work_precision_sets.png"]


@pytest.mark.slow
def test_cli_bench_needs_out(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "ncopt.cli", "bench", "--quick"],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 2 and "--out" in proc.stderr and proc.stderr.count("\n") == 1
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["bench", "--quick", "--out", str(f)]) == 2


def _rows(errors):
    """Summary rows of one family: (method, setting, error, missed, spurious)."""
    return [{"scene": "ordinary/x", "family": "ordinary", "method": m, "setting": st,
             "time": 0.01 * (i + 1), "error": e, "set_error": e, "raw_error": math.nan,
             "missed": mi, "spurious": sp, "flagged": False, "complete": True}
            for i, (m, st, e, mi, sp) in enumerate(errors)]


def test_work_precision_plot_shows_zero_as_exact_and_lists_misses_in_a_legend(tmp_path):
    rows = _rows([("enumerate", "exact", 0.0, 0, 0), ("milp", "a", 0.0, 0, 0),
                  ("lemke", "p1", 0.0, 2, 0), ("lemke", "p2", 0.0, 2, 0),
                  ("mpcc", "s", 1e-6, 1, 1)])
    fig = bench.plot_work_precision(rows, tmp_path / "wp.png")
    (ax,) = fig.axes
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels[0] == "0 (exact)"
    # every method with zero error is drawn at its own height inside the band
    heights = {line.get_color(): line.get_ydata()[0] for line in ax.lines}
    zero = [h for c, h in heights.items() if c != "tab:orange"]
    assert len(set(zero)) == len(zero) and max(zero) < 1e-16
    assert not ax.texts  # no free-floating annotations to collide
    leg = ax.get_legend()
    assert leg.get_title().get_text() == "missed / spurious solutions"
    assert [t.get_text() for t in leg.get_texts()] == ["s: -1/+1", "p1: -2/+0", "p2: -2/+0"]


@pytest.mark.parametrize("apexes", [1, 2, 3])
def test_zigzag_scene_is_consistent_mechanics(apexes):
    scene = ncopt.load_scene(PROBLEMS / "zigzag.py", apexes=apexes)
    assert scene.k == apexes + 1
    prob = scene.problem(mu=0.4)
    sols = ncopt.solve(prob)
    assert sols.complete
    for s in sols:
        assert s.residual < 1e-12  # Newton-Euler and the contact laws, recomputed
        assert (s.reactions >= 0).all()
    # The mass matrix stiffens with the mass ratio.
    c1 = np.linalg.cond(scene.problem(mass_ratio=1.0).mechanics["C"])
    c8 = np.linalg.cond(scene.problem(mass_ratio=1e8, gyration=1e-3).mechanics["C"])
    assert c8 > 1e6 * c1


def test_zigzag_frictionless_a_frame_is_symmetric():
    # Two equal rods, no friction, no push: both feet carry the same reaction.
    prob = ncopt.load_scene(PROBLEMS / "zigzag.py").problem(mu=0.0)
    (s,) = ncopt.solve(prob).solutions
    assert s.reactions[0] == pytest.approx(s.reactions[1], rel=1e-12)
    assert 0 < s.reactions[0] < 9.81  # the apex falls: less than the weight is carried


@pytest.mark.slow
def test_bench_milp_script_runs_at_small_sizes():
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_milp.py"), "--k",
                           "10", "--k40", "12", "--large", "14", "--limit", "60",
                           "--instances", "1"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "time ratio ncopt / plain at k = 10" in proc.stdout
    assert "k = 12: median" in proc.stdout and "plain finished=False" not in proc.stdout
    assert "k = 14: ncopt milp" in proc.stdout and "proven complete" in proc.stdout


def test_bench_milp_stress_tally_runs():
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_milp.py"),
                           "--stress", "2"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "near_singular" in proc.stdout and "bnb    exact" in proc.stdout
