"""The ncopt command: text and JSON output, one-line errors with a non-zero status."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import PROBLEMS, SICONOS

from ncopt.cli import main

KLEIN = str(PROBLEMS / "painleve_klein.py")
ROD = str(PROBLEMS / "painleve_rod.py")


def test_solve_default_scene_lists_the_solution(capsys):
    assert main(["solve", KLEIN]) == 0
    out = capsys.readouterr().out
    assert "1 solution (complete" in out
    assert "reactions N" in out and "upper = " in out and "accelerations" in out


def test_solve_json_is_machine_readable(capsys):
    assert main(["solve", ROD, "--set", "mu=1.5", "--set", "theta=1.1", "--set", "thetadot=5",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["count"] == 2 and data["complete"] is True and data["continuum"] is False
    assert data["parameters"]["mu"] == 1.5
    reactions = sorted(s["reactions"]["floor"] for s in data["solutions"])
    assert reactions[0] == 0.0 and reactions[1] > 0
    assert set(data["solutions"][0]["accelerations"]) == {"x", "y", "angle"}


def test_solve_with_options(capsys):
    assert main(["solve", KLEIN, "--option", "contacts=unilateral,bilateral", "--option",
                 "slide=-1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["options"] == {"contacts": ["unilateral", "bilateral"], "slide": -1}


def test_solve_siconos_file_reports_a_continuum(capsys):
    assert main(["solve", str(SICONOS / "lcp_CPS_1.dat"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["count"] is None and data["continuum"] is True and data["degenerate"] is True


@pytest.mark.parametrize("argv, fragment", [
    (["solve", "problems/none.py"], "does not exist"),
    (["solve", KLEIN, "--set", "mu1"], "--set must look like name=value"),
    (["solve", KLEIN, "--set", "mu1=abc"], "value must be a number"),
    (["solve", KLEIN, "--set", "zeta=1"], "unknown parameter 'zeta'"),
    (["solve", KLEIN, "--set", "k=-1"], "must be positive"),
    (["solve", KLEIN, "--option", "wheels=3"], "unknown option 'wheels'"),
    (["solve", str(SICONOS / "lcp_CPS_1.dat"), "--set", "a=1"], "apply to scene modules"),
])
def test_bad_input_exits_2_with_one_line(capsys, argv, fragment):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1 and "Traceback" not in err


def test_console_script_runs_without_traceback():
    r = subprocess.run([sys.executable, "-m", "ncopt.cli", "solve", KLEIN, "--set", "l=0"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip() == "ncopt solve: error: parameter 'l' must be positive, got 0.0"
