"""ncopt analyze (the main job) and ncopt sweep on the command line."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from conftest import PROBLEMS, SICONOS

import ncopt
from ncopt.cli import main
from ncopt.studies.report import analyze, format_report

KLEIN = str(PROBLEMS / "painleve_klein.py")
ROD = str(PROBLEMS / "painleve_rod.py")
AT_REST = str(PROBLEMS / "rod_at_rest.py")


def test_analyze_regular_problem_leaves_out_the_worst_load_search(tmp_path):
    prob = ncopt.load_scene(KLEIN).problem()
    rep = analyze(prob, out=tmp_path)
    assert rep["certificate"]["is_p"] is True and rep["certificate"]["verified"]
    assert rep["singularity"]["kind"] == "regular"
    assert "skipped" in rep["adversarial"]
    assert rep["solve"]["count"] == 1 and rep["solve"]["complete"]
    assert (tmp_path / "report.json").exists() and (tmp_path / "load_plane.png").exists()
    saved = json.loads((tmp_path / "report.json").read_text())
    assert saved["solve"]["solutions"][0]["reactions"].keys() == {"upper", "lower"}


def test_analyze_cusp_finds_a_three_solution_load_that_checks_out():
    scene = ncopt.load_scene(KLEIN)
    prob = scene.problem(mu1=1.8, mu2=1.9)
    rep = analyze(prob)
    assert rep["singularity"]["kind"] == "cusp" and rep["singularity"]["case"] == "d"
    multi = rep["adversarial"]["multiple"]
    assert multi["count"] == 3 and set(rep["adversarial"]["vary"]) == {"Y", "M"}
    # independent check: solve the scene at the reported load parameters
    again = ncopt.solve(scene.problem(mu1=1.8, mu2=1.9, **multi["loads"]))
    assert again.count == 3
    assert rep["adversarial"]["no_solution"] is None  # a cusp has no empty region


def test_analyze_one_contact_has_no_k2_picture_but_a_fold_picture(tmp_path):
    prob = ncopt.load_scene(ROD).problem(mu=1.5, theta=1.1)
    rep = analyze(prob, out=tmp_path)
    assert rep["singularity"]["kind"] == "fold"
    # the rod's only load parameter is g: the no-solution load is gravity itself
    assert rep["adversarial"]["no_solution"]["certificate"]["verified"] is True
    assert rep["figures"] == [str(tmp_path / "load_plane.png")]


def test_analyze_with_a_grid_writes_the_region_map(tmp_path):
    scene = ncopt.load_scene(KLEIN)
    grid = {"mu1": np.linspace(0.05, 6, 25), "mu2": np.linspace(0.05, 6, 25)}
    rep = analyze(scene.problem(), scene=scene, grid=grid, out=tmp_path)
    regions = rep["sweep"]["regions"]
    assert set(regions) == {"regular", "cusp (case d)", "fold (case e)"}
    with xr.open_dataset(tmp_path / "sweep.nc") as ds:
        assert ds.kind.shape == (25, 25)
    assert str(tmp_path / "regions.png") in rep["figures"]


def test_cli_analyze_text_and_json(capsys, tmp_path):
    assert main(["analyze", KLEIN, "--set", "mu1=3.5", "--set", "mu2=0.2", "--grid",
                 "mu1=0.1:6:9", "--grid", "mu2=0.1:6:9", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "singularity: fold; case e" in out and "no solution:" in out
    assert "certificate of non-existence verified" in out and "region map (classify)" in out
    assert main(["analyze", str(SICONOS / "lcp_CPS_3.dat"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["solve"]["count"] == 3 and data["certificate"]["is_p"] is False


def test_cli_sweep_writes_netcdf(capsys, tmp_path):
    out = tmp_path / "s.nc"
    assert main(["sweep", ROD, "--grid", "theta=0.2:1.4:7", "--grid", "mu=0,1,2,3",
                 "--what", "certify", "--out", str(out), "--plot", str(tmp_path / "s.png")]) == 0
    with xr.open_dataset(out) as ds:
        assert ds.is_p.dims == ("theta", "mu") and ds.is_p.shape == (7, 4)
        assert set(np.unique(ds.is_p.values)) == {0.0, 1.0}
    assert (tmp_path / "s.png").exists()
    # Painleve's rod (leading end, k^2 = l^2/3) is paradox-free exactly for
    # mu < mu_P(theta) = (1 + 3 cos^2) / (3 sin cos), the closed form of the README
    theta, mu = np.meshgrid(np.linspace(0.2, 1.4, 7), [0, 1, 2, 3], indexing="ij")
    paradox = int((mu > (1 + 3 * np.cos(theta) ** 2) / (3 * np.sin(theta) * np.cos(theta)))
                  .sum())
    out = capsys.readouterr().out
    assert f"is_p = 0: {paradox} points" in out and f"is_p = 1: {28 - paradox} points" in out


@pytest.mark.parametrize("argv, fragment", [
    (["sweep", KLEIN, "--grid", "mu1=0:1", "--out", "x.nc"],
     "--grid 'mu1=0:1': expected NAME=LO:HI:N"),
    (["sweep", KLEIN, "--grid", "nu=0:1:3", "--out", "x.nc"], "unknown parameter 'nu'"),
    (["analyze", str(SICONOS / "lcp_CPS_1.dat"), "--grid", "a=0:1:2"], "needs a scene module"),
])
def test_cli_sweep_and_analyze_errors(capsys, argv, fragment):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err and "Traceback" not in err


def test_analyze_under_a_time_limit_says_what_was_cut_short():
    prob = ncopt.load_scene(KLEIN).problem(mu1=1.8, mu2=1.9)
    rep = analyze(prob, time_limit=0)
    assert rep["solve"]["status"] == "limit_reached" and rep["solve"]["complete"] is False
    assert rep["solve"]["message"]
    # the certificate's verdict, if any, is still re-checked exactly
    assert rep["certificate"]["verified"] is True
    json.dumps(rep, allow_nan=False)  # strict JSON throughout
    with pytest.raises(ncopt.OptionError, match="time_limit must be"):
        analyze(prob, time_limit=-1)
    with pytest.raises(ncopt.OptionError, match="progress must be True or False"):
        analyze(prob, progress="yes")


def test_analyze_text_is_the_results_summaries(capsys):
    prob = ncopt.load_scene(KLEIN).problem(mu1=1.8, mu2=1.9)
    rep = analyze(prob)
    text = format_report(rep)
    assert ncopt.solve(prob).summary().split(";")[0] in text
    assert f"singularity: {ncopt.classify(prob).summary()}" in text
    assert f"principal-minor criterion (Proposition 1: A* is a P-matrix): " \
           f"{ncopt.certify(prob).summary()}".split("(method")[0] in text
    assert f"  method {ncopt.certify(prob).method.value}: " in text
    assert "1 solutions" not in text


def test_analyze_hands_one_problem_view_to_every_stage(monkeypatch):
    import importlib

    seen = []
    for module, name in (("ncopt.solvers", "solve"), ("ncopt.analysis.certificates", "certify"),
                         ("ncopt.analysis.singularities", "classify"),
                         ("ncopt.analysis.adversary", "adversarial_loads")):
        mod = importlib.import_module(module)
        real = getattr(mod, name)

        def spy(obj, *args, _real=real, _name=name, **kwargs):
            seen.append((_name, obj))
            return _real(obj, *args, **kwargs)

        monkeypatch.setattr(mod, name, spy)
    prob = ncopt.load_scene(KLEIN).problem(mu1=3.5, mu2=0.2)  # not P: every stage runs
    analyze(prob)
    stages = [n for n, _ in seen]
    assert stages[:4] == ["solve", "certify", "classify", "adversarial_loads"]
    views = {id(obj) for _, obj in seen[:4]}
    assert len(views) == 1 and isinstance(seen[0][1], ncopt.ProblemView)
    assert seen[0][1].source is prob


def test_analyze_prints_the_accelerations_of_each_solution(capsys):
    """Issue 23: the README promises accelerations; the report printed reactions only.

    Painleve-Klein, both ends in slots and sliding to the right (xdot = 1, angle fixed):
    the gaps stay closed (ydd = angledd = 0) and Newton's law along the guides gives
    xdd = X + F1 + F2 with F_j = -mu_j |N_j| (mass 1, X = 0).  The printed xdd must be
    that combination of the printed reactions."""
    mu1, mu2 = 0.5, 3.0
    assert main(["analyze", KLEIN, "--set", f"mu1={mu1}", "--set", f"mu2={mu2}"]) == 0
    out = capsys.readouterr().out.splitlines()
    i = next(i for i, x in enumerate(out) if x.strip().startswith("1. reactions"))
    react = out[i].split("reactions ")[1].split(";")[0]
    n1 = float(react.split("upper = ")[1].split(",")[0])
    n2 = float(react.split("lower = ")[1])
    acc = out[i + 1].split()
    assert acc[0] == "accelerations" and acc[1:4] == ["x", "=", acc[3]]
    assert float(acc[3].rstrip(",")) == pytest.approx(-(mu1 * abs(n1) + mu2 * abs(n2)),
                                                      rel=1e-5)
    assert out[i + 1].endswith("y = 0, angle = 0")
    assert out[i + 2].split() == ["gap", "accelerations", "upper", "=", "0,", "lower", "=", "0"]


def test_analyze_of_a_continuum_says_what_varies_and_what_is_unique():
    """Issue 23: a continuum printed two identical "representatives" (vertices with the
    same normal reactions).  The box at rest, pushed by P = 2 < mu m g on two sticking
    corners, is statically indeterminate: the normal reactions are fixed by the moments
    (their sum m g = 9.81), the friction forces only in their sum (-P); the box stays,
    so every acceleration is 0 and unique."""
    prob = ncopt.load_scene(str(PROBLEMS / "box_pushed.py")).problem()
    text = format_report(analyze(prob))
    assert "tangential reactions vary" in text and "accelerations unique" in text
    assert "varies: " in text and "tangential_reactions[left] in [" in text
    assert "fixed: " in text and "accelerations[x] = 0" in text
    assert "1. reactions" not in text  # no vertex printed as if it were the answer
    assert "are vertices of these pieces" in text


def test_region_map_says_why_a_fold_has_no_case(capsys):
    """Issue 23: "fold: 0.8%" (the mu = 0 edges) stood beside "fold (case e)" without a
    word.  At mu1 = 0 the upper slot is frictionless: that bilateral contact is
    eliminated, one pair is left and its singularity is a fold of the paper's k = 1.
    A grid without mu = 0 values has no such region and no note."""
    argv = ["analyze", KLEIN, "--grid", "mu1=0:6:7", "--grid", "mu2=0:6:7"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.strip().startswith("fold:"))
    assert "one pair, not 2: at mu1 = 0 or mu2 = 0 a bilateral contact is frictionless" in line
    assert "fold (case e):" in out
    assert main(["analyze", KLEIN, "--grid", "mu1=1:6:6", "--grid", "mu2=1:6:6"]) == 0
    out = capsys.readouterr().out
    assert "one pair" not in out and "fold:" not in out and "fold (case e):" in out


def test_the_report_names_the_physical_criterion_of_a_sticking_contact(capsys):
    """The report called every certificate "principal-minor criterion (Proposition 1)".

    The rod released at rest on the floor (``problems/rod_at_rest.py``, one sticking
    contact) is decided by the physical criterion, one solution for every applied
    force: its LCP is never P.  At theta = 1.1 the count spectrum over the applied
    forces is (1, 3) above the Painleve bound mu_P = (1/3 + cos^2) / (sin cos) = 1.334
    (tests/test_sticking.py derives it; tests/test_certify_physical.py checks it), so
    mu = 2 fails the criterion and mu = 1 satisfies it."""
    scene = ncopt.load_scene(AT_REST)
    theta = 1.1
    bound = (1 / 3 + np.cos(theta) ** 2) / (np.sin(theta) * np.cos(theta))
    assert 1.0 < bound < 2.0
    rep = analyze(scene.problem(theta=theta, mu=2.0))
    assert rep["certificate"]["criterion"] == "physical"
    text = format_report(rep)
    cert = ncopt.certify(scene.problem(theta=theta, mu=2.0))
    assert ("physical criterion (one solution for every applied force in the load space): "
            f"{cert.summary()}") in text
    assert "  method physical_modes: " in text and "principal-minor" not in text
    # the worst loads range over every applied force (before: "not searched", the
    # scene's load parameter g refused as a family): the 3 solutions of the spectrum
    adv = rep["adversarial"]
    assert adv["vary"] is None and adv["counts"] == [1, 3] and adv["multiple"]["count"] == 3
    assert "worst loads over every applied force: solution counts {1, 3}" in text
    holds = format_report(analyze(scene.problem(theta=theta, mu=1.0)))
    assert "not searched (the criterion holds: every applied force has exactly one " \
           "solution)" in holds
    # ncopt certify prints the same criterion
    assert main(["certify", AT_REST, "--set", "theta=1.1", "--set", "mu=2"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].startswith("physical criterion (one solution for every applied force")
    assert "NOT uniquely solvable: for some applied forces there are several solutions or " \
           "none" in out
    assert any(line.startswith("  method physical_modes: ") for line in out)
    assert main(["certify", KLEIN]) == 0
    assert capsys.readouterr().out.splitlines()[1].startswith(
        "principal-minor criterion (Proposition 1: A* is a P-matrix): A* is a P-matrix")


def _particle_on_a_floor(F=1.0, mu=0.5, m=1.0, g=9.81):
    """A particle of mass m at rest on the horizontal floor z = 0 (one 3D contact, the
    circular friction cone), gravity -g e_z, pushed along +x by F."""
    import casadi as ca

    P = ncopt.Parameters({"m": m, "g": g, "mu": mu, "F": F}, loads=("F", "g"),
                         positive=("m",))
    q, qd = ca.SX.sym("q", 3), ca.SX.sym("qd", 3)
    return ncopt.Scene.from_mechanics(
        name="particle", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * P["m"] * ca.dot(qd, qd),
        forces=ca.vertcat(P["F"], 0, -P["m"] * P["g"]),
        contacts=[ncopt.Contact.at("floor", point=q, normal=ca.vertcat(0, 0, 1), mu=P["mu"])],
        state={"q": [0, 0, 0], "qdot": [0, 0, 0]})


def test_the_report_of_a_circular_cone_problem():
    """The report of a 3D contact at rest stopped at classify (the circular cone has no
    LCP form), printed accelerations as if named, and called the applied forces of the
    worst-load search "the LCP's load".  The particle pushed by F = 1 < mu m g = 4.905
    sticks: N = m g = 9.81, every acceleration 0."""
    rep = analyze(_particle_on_a_floor().problem())
    assert rep["solve"]["count"] == 1
    assert rep["solve"]["solutions"][0]["reactions"] == pytest.approx([9.81], rel=1e-12)
    assert "circular friction cone" in rep["singularity"]["skipped"]
    text = format_report(rep)
    assert "accelerations      (0, 0, 0)" in text
    assert "physical criterion (one solution for every applied force" in text
    assert "singularity: not classified (classify: the problem has 3D contacts" in text
    assert "worst loads over every applied force:" in text
    assert "q: the applied generalised forces Q" in text and "LCP's load (B*" not in text
