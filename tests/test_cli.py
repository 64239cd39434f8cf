"""The ncopt command: text and JSON output, one-line errors with exit status 2."""

from __future__ import annotations

import importlib
import inspect
import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import PROBLEMS, SICONOS

import ncopt
from ncopt.cli import COMMANDS, main

KLEIN = str(PROBLEMS / "painleve_klein.py")
ROD = str(PROBLEMS / "painleve_rod.py")


def _strict(text: str):
    """Parse JSON refusing NaN and Infinity (strict JSON has neither)."""
    def refuse(name):
        raise AssertionError(f"non-strict JSON constant {name}")
    return json.loads(text, parse_constant=refuse)


def test_solve_default_scene_lists_the_solution(capsys):
    assert main(["solve", KLEIN]) == 0
    out = capsys.readouterr().out
    assert "\n1 solution (complete" in out
    assert "solution 1: reactions upper = " in out and "accelerations" in out
    # The default rod slides along the guides with no applied force across them and no
    # moment: by symmetry of (2.4) y and the angle do not accelerate.  Their float
    # values are rounding noise, which must print as 0.
    assert "x = -0.248539, y = 0, angle = 0" in out


def test_solve_json_is_machine_readable(capsys):
    assert main(["solve", ROD, "--set", "mu=1.5", "--set", "theta=1.1", "--set", "thetadot=5",
                 "--json"]) == 0
    data = _strict(capsys.readouterr().out)
    assert data["count"] == 2 and data["complete"] is True and data["continuum"] is False
    assert data["parameters"]["mu"] == 1.5 and data["contacts"] == ["floor"]
    reactions = sorted(s["reactions"]["floor"] for s in data["solutions"])
    assert reactions[0] == 0.0 and reactions[1] > 0
    assert set(data["solutions"][0]["accelerations"]) == {"x", "y", "angle"}
    # patterns are 0-based, beside the contact names
    patterns = sorted(tuple(s["pattern"]["index_set"]) for s in data["solutions"])
    assert patterns == [(), (0,)]
    assert {tuple(s["pattern"]["contacts"]) for s in data["solutions"]} == {(), ("floor",)}


def test_solve_with_options(capsys):
    assert main(["solve", KLEIN, "--option", "contacts=unilateral,bilateral", "--option",
                 "slide=-1", "--json"]) == 0
    data = _strict(capsys.readouterr().out)
    assert data["options"] == {"contacts": ["unilateral", "bilateral"], "slide": -1}


def test_solve_siconos_file_reports_a_continuum(capsys):
    assert main(["solve", str(SICONOS / "lcp_CPS_1.dat"), "--json"]) == 0
    data = _strict(capsys.readouterr().out)
    assert data["count"] is None and data["continuum"] is True and data["degenerate"] is True
    assert data["contacts"] is None and data["k"] == 2


def test_lemke_failure_reason_reaches_json(tmp_path, capsys):
    # w = -z - 1 < 0 for every z >= 0: no solution; Lemke ends on a secondary ray.
    f = tmp_path / "lcp_none.dat"
    f.write_text("1\n0\n1\n1\n1 1\n-1\n-1\n")
    assert main(["solve", str(f), "--method", "lemke", "--json"]) == 0
    data = _strict(capsys.readouterr().out)
    assert data["status"] == "failed" and data["count"] == 0
    assert "secondary ray" in data["message"]
    assert main(["solve", str(f), "--method", "lemke"]) == 0
    assert "secondary ray" in capsys.readouterr().out


def test_time_limit_zero_stops_enumeration(capsys):
    assert main(["solve", str(SICONOS / "lcp_trivial.dat"), "--time-limit", "0", "--json"]) == 0
    data = _strict(capsys.readouterr().out)
    assert data["status"] == "limit_reached" and data["complete"] is False


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_takes_time_limit_except_describe(command):
    parser = ncopt.cli.build_parser()
    sub = parser._subparsers._group_actions[0].choices[command]
    flags = {o for a in sub._actions for o in a.option_strings}
    assert ("--time-limit" in flags) == (command != "describe")


def test_every_command_with_time_limit_validates_it_the_same_way(capsys, tmp_path):
    args = {"solve": [KLEIN], "certify": [KLEIN], "classify": [KLEIN], "adversary": [KLEIN],
            "analyze": [KLEIN], "sweep": [KLEIN, "--grid", "mu1=0:1:2", "--out",
                                          str(tmp_path / "s.nc")],
            "bench": ["--out", str(tmp_path / "b")],
            "threshold": [KLEIN, "--parameter", "mu1", "--interval", "0:1"]}
    assert set(args) == set(COMMANDS) - {"describe"}
    for command, rest in args.items():
        for bad, why in (("-1", "must be a finite number of seconds >= 0, got -1.0"),
                         ("nan", "must be a finite number of seconds >= 0, got nan"),
                         ("inf", "must be a finite number of seconds >= 0, got inf")):
            assert main([command, *rest, "--time-limit", bad]) == 2
            err = capsys.readouterr().err
            assert err == f"ncopt {command}: error: --time-limit {why}\n", err
        assert main([command, *rest, "--time-limit", "x"]) == 2
        err = capsys.readouterr().err
        assert "argument --time-limit: invalid float value: 'x'" in err and err.count("\n") == 1
    assert not (tmp_path / "s.nc").exists() and not (tmp_path / "b").exists()


@pytest.mark.parametrize("argv, fragment", [
    (["solve", "problems/none.py"], "does not exist"),
    (["solve", KLEIN, "--set", "mu1"], "--set must look like name=value"),
    (["solve", KLEIN, "--set", "mu1=abc"], "--set mu1 must be a real number, got 'abc'"),
    (["solve", KLEIN, "--set", "mu1=inf"], "--set mu1 must be finite"),
    (["solve", KLEIN, "--set", "mu1=1e-400"], "--set mu1 is below the float range"),
    (["sweep", KLEIN, "--grid", "mu1=-1e-999:1:3", "--out", "x.nc"],
     "--grid mu1: LO is below the float range (its float is 0), got '-1e-999'"),
    (["solve", KLEIN, "--set", "zeta=1"], "unknown parameter 'zeta'"),
    (["solve", KLEIN, "--set", "k=-1"], "must be positive"),
    (["solve", KLEIN, "--set", "mu1=1", "--set", "mu1=2"], "--set mu1 is given twice"),
    (["solve", KLEIN, "--option", "wheels=3"], "unknown option 'wheels'"),
    (["solve", KLEIN, "-o", "slide=1", "-o", "slide=-1"], "--option slide is given twice"),
    (["solve", str(SICONOS / "lcp_CPS_1.dat"), "--set", "a=1"], "apply to scene modules"),
    (["solve", KLEIN, "--method", "simplex"], "argument --method/-m: invalid choice"),
    (["classify", KLEIN, "--max-k", "abc"], "argument --max-k: invalid int value: 'abc'"),
    (["classify", KLEIN, "--plot", "/nonexistent-dir/x.png"], "directory '/nonexistent-dir' "
                                                             "does not exist"),
    (["classify", KLEIN, "--plot", "x.xyz"], "the file name must end in one of"),
    (["adversary", KLEIN, "--vary", "Y,Y"], "--vary names Y twice"),
    (["adversary", KLEIN, "--vary", ","], "--vary must name load parameters"),
    (["describe", str(SICONOS / "lcp_CPS_1.dat")], "an LCP data file has neither"),
    (["sweep", KLEIN, "--grid", "mu1=0:1:3", "--grid", "mu1=0:1:4", "--out", "x.nc"],
     "--grid mu1 is given twice"),
    (["sweep", KLEIN, "--grid", "mu1=0:1:3", "--workers", "-3", "--out", "x.nc"],
     "--workers must be at least 0, got -3"),
    (["sweep", KLEIN, "--grid", "mu1=0:1:3", "--out", "x.txt"], "give a file name ending in .nc"),
    (["sweep", KLEIN, "--grid", "mu1=0:1:1000000000", "--out", "x.nc"],
     "--grid mu1 with 1,000,000,000 values would need about"),
    (["sweep", KLEIN, "--grid", "mu1=0:1:40000", "--grid", "mu2=0:1:25000", "--out", "x.nc"],
     "a sweep of 1,000,000,000 points would need about"),
    (["sweep", KLEIN, "--grid", "mu1=0:x:3", "--out", "x.nc"],
     "--grid mu1: HI must be a real number, got 'x'"),
    (["sweep", KLEIN, "--grid", "mu1=0:1", "--out", "x.nc"],
     "--grid 'mu1=0:1': expected NAME=LO:HI:N"),
    (["sweep", KLEIN, "--grid", "nu=0:1:3", "--out", "x.nc"], "unknown parameter 'nu'"),
    (["analyze", str(SICONOS / "lcp_CPS_1.dat"), "--grid", "a=0:1:2"], "needs a scene module"),
    (["analyze", KLEIN, "--grid", "mu1=0:1:2", "--grid", "mu2=0:1:2", "--grid", "phi=0.5:1:2"],
     "a region map has 1 or 2"),
    (["bench"], "the following arguments are required: --out"),
    ([], None),
])
def test_bad_input_exits_2_with_one_line(capsys, argv, fragment):
    assert main(argv) == 2
    captured = capsys.readouterr()
    if fragment is None:  # no command: the help, on stdout
        assert "COMMAND" in captured.out
        return
    err = captured.err
    assert fragment in err and err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith(f"ncopt {argv[0]}: error: ")


def test_outputs_are_checked_before_anything_is_computed(tmp_path, capsys, monkeypatch):
    sw = importlib.import_module("ncopt.studies.sweeps._chunk")

    def never(*args, **kwargs):
        raise AssertionError("computed before the outputs were checked")

    monkeypatch.setattr(sw, "run_chunk", never)
    existing = tmp_path / "old.nc"
    existing.write_text("keep me")
    a_file = tmp_path / "file"
    a_file.write_text("x")
    grid3 = ["--grid", "mu1=0:1:2", "--grid", "mu2=0:1:2", "--grid", "phi=0.5:1:2"]
    cases = [
        (grid3 + ["--out", str(tmp_path / "a.nc"), "--plot", str(tmp_path / "a.png")],
         "--plot draws a region map over 1 or 2 parameters; --grid names 3"),
        (["--grid", "mu1=0:1:2", "--out", str(existing)], "exists; pass --overwrite"),
        (["--grid", "mu1=0:1:2", "--out", str(tmp_path / "missing" / "a.nc")],
         "does not exist"),
        (["--grid", "mu1=0:1:2", "--out", str(tmp_path / "a.nc"), "--plot",
          str(tmp_path / "missing" / "a.png")], "does not exist"),
        (["--grid", "mu1=0:1:2", "--out", str(tmp_path / "a.nc"), "--checkpoint", str(a_file)],
         "exists and is not a directory"),
    ]
    for rest, fragment in cases:
        assert main(["sweep", KLEIN, *rest]) == 2
        err = capsys.readouterr().err
        assert fragment in err and err.count("\n") == 1, err
    assert existing.read_text() == "keep me"
    assert main(["analyze", KLEIN, "--out", str(a_file)]) == 2
    assert "exists and is not a directory" in capsys.readouterr().err
    assert main(["bench", "--quick", "--out", str(a_file)]) == 2
    assert "exists and is not a directory" in capsys.readouterr().err


def test_sweep_json_and_overwrite(tmp_path, capsys):
    out = tmp_path / "s.nc"
    argv = ["sweep", ROD, "--grid", "mu=0,1,2,3", "--set", "theta=1.1", "--what", "solve",
            "--out", str(out), "--json"]
    assert main(argv) == 0
    data = _strict(capsys.readouterr().out)
    # Painleve's rod at theta = 1.1, thetadot = 0: paradoxical (no solution for gravity
    # alone, a fold) only for mu > mu_P = (1 + 3 cos^2) / (3 sin cos) ~ 1.40.
    th = 1.1
    mu_p = (1 + 3 * np.cos(th) ** 2) / (3 * np.sin(th) * np.cos(th))
    paradox = sum(mu > mu_p for mu in (0, 1, 2, 3))
    assert data["variable"] == "count" and data["files"] == [str(out)]
    assert data["values"] == {"0": paradox, "1": 4 - paradox}
    assert data["complete"] is True and data["grid"] == {"mu": [0.0, 3.0, 4]}
    assert main(argv) == 2
    assert "pass --overwrite" in capsys.readouterr().err
    assert main([*argv, "--overwrite"]) == 0


def test_describe_lists_parameters_options_contacts_and_loads(capsys):
    assert main(["describe", KLEIN, "--option", "contacts=unilateral,bilateral", "--json"]) == 0
    d = _strict(capsys.readouterr().out)
    scene = ncopt.load_scene(KLEIN, contacts=("unilateral", "bilateral"))
    ps = scene.parameter_set
    assert [p["name"] for p in d["parameters"]] == list(ps.names)
    for p in d["parameters"]:
        assert p["default"] == ps.defaults[p["name"]]
        assert p["load"] == (p["name"] in ps.loads)
        assert p["bound"] == ("positive" if p["name"] in ps.positive else "non-negative"
                              if p["name"] in ps.nonnegative else None)
        assert p["description"] == ps.descriptions[p["name"]]
    # the options are scene()'s keywords, with its defaults and the values in effect
    mod = importlib.util.spec_from_file_location("klein_for_test", KLEIN)
    module = importlib.util.module_from_spec(mod)
    mod.loader.exec_module(module)
    sig = inspect.signature(module.scene)
    assert [o["name"] for o in d["options"]] == list(sig.parameters)
    assert {o["name"]: o["default"] for o in d["options"]} == {
        "contacts": ["bilateral", "bilateral"], "slide": 1}
    assert {o["name"]: o["value"] for o in d["options"]} == {
        "contacts": ["unilateral", "bilateral"], "slide": 1}
    assert d["contacts"] == [{"name": "upper", "kind": "unilateral"},
                             {"name": "lower", "kind": "bilateral"}]
    assert d["loads"] == ["X", "Y", "M"] and d["coordinates"] == ["x", "y", "angle"]
    assert main(["describe", ROD]) == 0
    text = capsys.readouterr().out
    assert "leading" in text and "default True" in text and "floor (unilateral)" in text
    assert "friction coefficient" in text and "non-negative" in text
    assert "loads (varied by ncopt adversary / analyze): g" in text


def test_certify_and_adversary_json_use_0_based_indices_beside_names(capsys):
    # README: with mu1 = 1, mu2 = 2.5 the minor a22* < 0 fails, on the contact "lower"
    # (pair 1, 0-based).
    assert main(["certify", KLEIN, "--set", "mu1=1.0", "--set", "mu2=2.5", "--json"]) == 0
    cert = _strict(capsys.readouterr().out)
    assert cert["is_p"] is False and cert["verified"] is True
    assert cert["witness"]["index_set"] == [1] and cert["witness"]["contacts"] == ["lower"]
    assert main(["adversary", KLEIN, "--set", "mu1=3.5", "--set", "mu2=0.2", "--vary", "Y,M",
                 "--json"]) == 0
    adv = _strict(capsys.readouterr().out)
    assert adv["vary"] == ["Y", "M"] and adv["contacts"] == ["upper", "lower"]
    cones = adv["no_solution"]["certificate"]["cones"]
    supports = sorted(tuple(c["index_set"]) for c in cones)
    assert supports == [(), (0,), (0, 1), (1,)]  # all four cones of k = 2, 0-based
    for c in cones:
        assert c["contacts"] == [["upper", "lower"][i] for i in c["index_set"]]
        assert c["facet"] is None or c["facet_contact"] == ["upper", "lower"][c["facet"]]
    assert adv["no_solution"]["certificate"]["verified"] is True
    assert adv["multiple"]["count"] == 2 and adv["no_solution"]["count"] == 0


def test_classify_text_counts_read_as_words(capsys):
    assert main(["classify", KLEIN, "--set", "mu1=1.8", "--set", "mu2=1.9"]) == 0
    out = capsys.readouterr().out
    assert "cusp; case d; solution counts {1, 3}" in out
    assert ": 1 solution\n" in out and ": 3 solutions\n" in out and "1 solutions" not in out
    assert "pairs: upper, lower" in out
    assert main(["classify", str(SICONOS / "lcp_CPS_2.dat")]) == 0
    out = capsys.readouterr().out
    assert "pairs: pair 0, pair 1, pair 2" in out


@pytest.mark.slow
def test_console_script_runs_without_traceback():
    r = subprocess.run([sys.executable, "-m", "ncopt.cli", "solve", KLEIN, "--set", "l=0"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip() == "ncopt solve: error: parameter 'l' must be positive, got 0.0"
    r = subprocess.run([sys.executable, "-m", "ncopt.cli", "solve", KLEIN, "--time-limit",
                        "soon"], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr


@pytest.mark.parametrize("command", ["solve", "certify", "classify", "adversary", "analyze"])
def test_a_generous_time_limit_changes_nothing(command, capsys):
    argv = [command, KLEIN, "--set", "mu1=3.5", "--set", "mu2=0.2", "--json"]
    assert main(argv) == 0
    free = _strict(capsys.readouterr().out)
    assert main([*argv, "--time-limit", "600"]) == 0
    limited = _strict(capsys.readouterr().out)

    def drop_times(d):
        if isinstance(d, dict):
            return {k: drop_times(v) for k, v in d.items()
                    if k not in ("time", "info", "summary", "report")}
        if isinstance(d, list):
            return [drop_times(v) for v in d]
        return d

    assert drop_times(limited) == drop_times(free)


def test_certify_text_of_a_sticking_problem_lays_out_its_own_witness(capsys):
    # a box pushed against two feet that stick: its witness is a physical load with a
    # continuum of reactions, not a principal minor (no sign-reversing vector to print)
    assert main(["certify", str(PROBLEMS / "box_pushed.py")]) == 0
    out = capsys.readouterr().out
    assert "witness: a physical load with a continuum of solutions" in out
    assert "solution 1: reactions" in out and "sign-reversing" not in out


SCENES = ["painleve_klein.py", "painleve_rod.py", "painleve_rod_3d.py", "zigzag.py",
          "box_pushed.py", "rod_at_rest.py", "block_incline.py"]


@pytest.mark.slow
@pytest.mark.parametrize("scene", SCENES + ["lcp_CPS_2.dat"])
def test_every_command_runs_on_every_shipped_scene(scene, capsys):
    path = str(SICONOS / scene) if scene.endswith(".dat") else str(PROBLEMS / scene)
    commands = ["solve", "certify", "classify", "adversary", "analyze"]
    for command in commands + ([] if scene.endswith(".dat") else ["describe"]):
        for fmt in ([], ["--json"]):
            code = main([command, path, *fmt])
            captured = capsys.readouterr()
            assert code == 0 and not captured.err, (command, captured.err)
            if fmt:
                _strict(captured.out)


@pytest.mark.parametrize("spec, fragment", [
    ("mu1=0:6", "'0:6' has 2 ':'-separated fields, not 3"),
    ("mu1=0:6:1:2", "has 4 ':'-separated fields, not 3"),
    ("mu1=0:6:x", "N must be a whole number, got 'x'"),
    ("mu1=", "expected NAME=LO:HI:N"),
])
def test_a_grid_without_its_count_names_the_option_and_the_form(capsys, tmp_path, spec,
                                                                fragment):
    """Issue 23: ``--grid mu1=0:6`` said "not enough values to unpack"."""
    for command in (["sweep", KLEIN, "--out", str(tmp_path / "s.nc")], ["analyze", KLEIN]):
        assert main([*command, "--grid", spec]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "unpack" not in err, err
        assert f"--grid {spec!r}" in err and fragment in err
        assert "NAME=LO:HI:N (N values from LO to HI) or NAME=V1,V2,..." in err


def test_every_command_that_writes_refuses_an_existing_file_without_overwrite(tmp_path, capsys,
                                                                             monkeypatch):
    """Issue 23: one rule -- analyze --out used to overwrite silently, sweep --out refused.
    Every output is checked before anything is computed, and --overwrite replaces it."""
    import ncopt.studies.bench as bench_module

    def never(*args, **kwargs):
        raise AssertionError("computed although an output exists")

    monkeypatch.setattr(bench_module, "run", never)
    png = tmp_path / "old.png"
    nc = tmp_path / "old.nc"
    report = tmp_path / "report"
    report.mkdir()
    (report / "report.json").write_text("keep me")
    bench = tmp_path / "bench"
    bench.mkdir()
    (bench / "results.csv").write_text("keep me")
    for f in (png, nc):
        f.write_text("keep me")
    cases = [
        (["classify", KLEIN, "--plot", str(png)], f"--plot {str(png)!r} exists"),
        (["adversary", KLEIN, "--plot", str(png)], f"--plot {str(png)!r} exists"),
        (["sweep", KLEIN, "--grid", "mu1=0:1:2", "--out", str(nc)], f"--out {str(nc)!r} exists"),
        (["sweep", KLEIN, "--grid", "mu1=0:1:2", "--out", str(tmp_path / "new.nc"),
          "--plot", str(png)], f"--plot {str(png)!r} exists"),
        (["analyze", KLEIN, "--out", str(report)],
         f"--out {str(report)!r} already holds report.json"),
        (["bench", "--quick", "--out", str(bench)],
         f"--out {str(bench)!r} already holds results.csv"),
    ]
    for argv, fragment in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert fragment in err and "pass --overwrite" in err and err.count("\n") == 1, err
    for f in (png, nc, report / "report.json", bench / "results.csv"):
        assert f.read_text() == "keep me"
    assert main(["analyze", KLEIN, "--out", str(report), "--overwrite"]) == 0
    assert json.loads((report / "report.json").read_text())["solve"]["count"] == 1
    assert main(["classify", KLEIN, "--plot", str(png), "--overwrite"]) == 0
    assert png.read_bytes().startswith(b"\x89PNG")
    capsys.readouterr()


def test_adversary_text_says_how_q_t_and_the_loads_relate(capsys):
    """Issue 23: the output mixed q, t and the load parameters without saying how they
    relate.  The printed t and s must rebuild the printed unit load q as
    s (q0 + D t), and t must be the change of the load parameter from its value.

    Painleve-Klein at mu1 = 4, mu2 = 0.5 is a fold (case e): a load with two solutions
    and one with none, along Y alone (Y enters B linearly, so q0 + D t is the LCP load of
    the problem with Y = -1 + t, which the test re-solves)."""
    argv = ["adversary", KLEIN, "--set", "mu1=4", "--set", "mu2=0.5", "--vary", "Y"]
    assert main([*argv, "--json"]) == 0
    data = _strict(capsys.readouterr().out)
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "q: the LCP's load (B* = A1^-1 B of (3.2)) scaled to unit length" in out
    assert "each q = s (q0 + D t), s > 0" in out
    q0, D = np.array(data["family"]["q0"]), np.array(data["family"]["D"])
    for key, title in (("multiple", "most solutions"), ("no_solution", "no solution")):
        a = data[key]
        line = next(x for x in out.splitlines() if x.strip().startswith(f"{title}: t = ("))
        t = float(line.split("dY = ")[1].split(")")[0])
        s = float(line.split("s = ")[1])
        assert np.allclose(s * (q0 + D @ [t]), a["q"], rtol=1e-5)
        assert a["loads"]["Y"] == pytest.approx(-1.0 + t, rel=1e-5)
        again = ncopt.solve(ncopt.load_scene(KLEIN).problem(mu1=4, mu2=0.5, Y=-1.0 + t))
        assert again.count == a["count"]
