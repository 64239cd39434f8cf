"""ncopt.thresholds and ``ncopt threshold``: certified brackets of the criterion's changes.

Closed forms are derived in tests/test_exact_mechanism.py (the rod, the slanted
particle); here each bracket must contain the exact threshold (an Arb ball or an exact
rational), be at most 1e-12 wide relatively, and carry the verdicts on both sides.
"""

from __future__ import annotations

import json
import math

import pytest
from conftest import PROBLEMS
from test_exact_mechanism import rod_threshold_mu, slanted_particle

import ncopt

ROD = PROBLEMS / "painleve_rod.py"


def contains(t, value) -> bool:
    """``t.low <= value <= t.high`` for an exact rational or an Arb ball ``value``."""
    from fractions import Fraction

    if isinstance(value, Fraction):
        return Fraction(t.low) <= value <= Fraction(t.high)
    return bool(value > t.low and value < t.high)


def test_polynomial_threshold_is_exact():
    """Slanted particle, a = 2: A* = 5 - 4 mu, P iff mu < 5/4 (a float): the bracket is
    the point 5/4 itself, the root of 4 mu - 5, not P at it; the list is complete."""
    from fractions import Fraction

    res = ncopt.thresholds(slanted_particle(root=False), "mu", (0.5, 3.0), s=2.0)
    assert res.complete
    (t,) = res.points
    assert t.method == "polynomial" and t.low == t.high == 1.25
    assert contains(t, Fraction(5, 4))
    assert (t.below, t.at, t.above) == (True, False, False)
    assert t.polynomial in ((-5, 4), (5, -4))


def test_polynomial_threshold_irrational_root():
    """a = 3 (rational graph): A* = 1 + 9 - 9 mu, threshold mu = 10/9 (not a float): a
    bracket of two floats around it, relative width <= 1e-12, P below."""
    from fractions import Fraction

    res = ncopt.thresholds(slanted_particle(root=False), "mu", (0.5, 3.0), s=3.0)
    (t,) = res.points
    assert contains(t, Fraction(10, 9)) and t.relative_width <= 1e-12
    assert t.low < t.high and (t.below, t.above) == (True, False)
    scene = slanted_particle(root=False)  # the verdicts at the bracket's ends, checked
    assert ncopt.certify(scene.problem(mu=t.low, s=3.0)).is_p is True
    assert ncopt.certify(scene.problem(mu=t.high, s=3.0)).is_p is False


@pytest.fixture(scope="module")
def rod():
    return ncopt.load_scene(ROD)


def test_rod_threshold_in_mu(rod):
    """theta = atan(2): mu* = (k^2 + cos^2) / (sin cos) at the float inputs, 4/3 to
    ~2e-16 (README's 4/3); the graph has sin/cos, so it is bracketed by bisection
    with each end decided on enclosures."""
    theta, k = math.atan(2), 1 / math.sqrt(3)
    res = ncopt.thresholds(rod, "mu", (0.5, 3.0), samples=9, theta=theta)
    (t,) = res.points
    assert contains(t, rod_threshold_mu(theta, k))
    assert t.relative_width <= 1e-12
    assert (t.criterion, t.below, t.above) == ("P-matrix", True, False)
    assert not res.complete


def test_rod_thresholds_in_theta(rod):
    """mu = 1.5: not P between the arctangents of (4.5 -+ sqrt(4.25)) / 2 (the roots of
    tan^2 - 3 mu tan + 4 for k^2 = 1/3); the float k moves them by ~1e-17, far inside
    the 1e-12 brackets."""
    res = ncopt.thresholds(rod, "theta", (0.1, 1.5), samples=17, mu=1.5)
    lo, hi = res.points
    assert lo.low < math.atan((4.5 - math.sqrt(4.25)) / 2) < lo.high
    assert hi.low < math.atan((4.5 + math.sqrt(4.25)) / 2) < hi.high
    assert (lo.below, lo.above, hi.below, hi.above) == (True, False, False, True)
    assert max(lo.relative_width, hi.relative_width) <= 1e-12


def test_bad_options_name_the_argument(rod):
    """They raised ProblemError under the name OptionError (an import alias)."""
    with pytest.raises(ncopt.OptionError, match="parameter 'nu'"):
        ncopt.thresholds(rod, "nu", (0, 1))
    with pytest.raises(ncopt.OptionError, match="interval"):
        ncopt.thresholds(rod, "mu", (2, 1))
    with pytest.raises(ncopt.OptionError, match="samples must be an integer >= 2"):
        ncopt.thresholds(rod, "mu", (1, 2), samples=1)
    with pytest.raises(ncopt.SceneError, match="scene must be an ncopt.Scene or a scene file"):
        ncopt.thresholds(3, "mu", (1, 2))


def test_a_scene_file_is_a_scene(rod):
    """Like ncopt.sweep, thresholds takes the scene's file (it raised AttributeError):
    the same brackets as for the loaded scene.  The rod is paradox-free for mu <
    (1 + 3 cos^2) / (3 sin cos), at tan(theta) = 2 (cos^2 = 1/5, sin cos = 2/5): 4/3."""
    a = ncopt.thresholds(str(ROD), "mu", (0.5, 3), theta=math.atan(2))
    b = ncopt.thresholds(rod, "mu", (0.5, 3), theta=math.atan(2))
    assert [(p.low, p.high) for p in a.points] == [(p.low, p.high) for p in b.points]
    assert a.points and a.points[0].low < 4 / 3 < a.points[0].high


def test_cli_threshold(capsys):
    """``ncopt threshold`` prints the brackets (JSON here)."""
    from ncopt.cli import main

    code = main(["threshold", str(ROD), "--parameter", "mu", "--interval", "0.5:3",
                 "--set", "theta=1.1", "--samples", "9", "--json"])
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    (t,) = doc["thresholds"]
    # theta = 1.1: mu* = (1/3 + cos^2 1.1) / (sin 1.1 cos 1.1)
    star = (1 / 3 + math.cos(1.1) ** 2) / (math.sin(1.1) * math.cos(1.1))
    assert t["low"] <= star * (1 + 1e-15) and t["high"] >= star * (1 - 1e-15)
    assert (t["below"], t["above"]) == (True, False)


@pytest.mark.slow
def test_solo12_threshold_one_mu_for_all_feet():
    """The README's Solo-12 threshold, one mu for the four feet: 1.5538 (measured on a
    grid before); here an exact algebraic number (URDF data are Pinocchio's floats,
    exact from there; mu enters affinely)."""
    pytest.importorskip("pinocchio")
    scene = ncopt.load_scene(PROBLEMS / "solo12.py")
    names = [n for n in scene.parameter_set.names if n.startswith("mu_")]
    res = ncopt.thresholds(scene, names, (0.5, 3.0))
    assert res.complete
    (t,) = res.points
    assert round(t.value, 4) == 1.5538 and t.relative_width <= 1e-12
    assert (t.below, t.above) == (True, False)
    below = scene.problem(**{n: t.low for n in names})
    above = scene.problem(**{n: t.high for n in names})
    assert ncopt.certify(below).is_p is True and ncopt.certify(above).is_p is False
