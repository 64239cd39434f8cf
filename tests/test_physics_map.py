"""The one physics map (mechanics/physics.py) and the exact reduction behind it.

The map from a solution (x, y) of (2.3) to reactions, accelerations and modes is written
once, generic over the number type (:mod:`ncopt.lcp.arithmetic`).  Checked here:

* floats and exact rationals agree to rounding, on every scene of problems/ and on
  random problems with mechanics;
* the exact map applied to an exact solution gives exact physics: with the mapping
  reduced exactly from the mechanics, Newton's equations ``C qdd = Q - h + J^T N + T^T F``
  and the gap rows ``gdd = J qdd + Jdot qdot`` hold in rationals, so a closed contact's
  gap acceleration and a sticking contact's tangential acceleration are exactly 0 --
  which the float rounding of the mapping (the old construction) cannot give;
* the one decision of the map goes through the number type's ``sign``: a type that
  cannot decide raises instead of guessing.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.errors import UndecidedError
from ncopt.lcp.arithmetic import EXACT, FLOAT

SCENES = [
    ("block_incline.py", {}, {}), ("block_incline.py", {}, {"alpha": 0.7}),
    ("block_incline.py", {}, {"v": 1.0}),
    ("box_pushed.py", {}, {}), ("box_pushed.py", {}, {"P": 6.0}),
    ("box_pushed.py", {}, {"P": 6.0, "h": 0.05}),
    ("rod_at_rest.py", {}, {"mu": 2.0, "theta": 1.1}),
    ("painleve_klein.py", {"contacts": ("bilateral", "unilateral")}, {"mu1": 0.3, "mu2": 0.2}),
    ("painleve_klein.py", {}, {}),
    ("painleve_rod.py", {}, {"mu": 1.5, "theta": 1.1}),
    ("painleve_rod_3d.py", {}, {"mu": 1.5}),
    ("zigzag.py", {}, {}),
]


def _exact_solutions(prob):
    """Every solution of ``prob`` (enumerate) as exact (x, y) with its float (x, y)."""
    sols = ncopt.solve(prob)
    assert sols.complete
    return [(s.x, s.y, list(s.exact_w), list(s.exact)) for s in sols]


def _scale(values):
    return max([1.0] + [float(np.max(np.abs(v))) for v in values.values() if v is not None])


@pytest.mark.parametrize(("path", "options", "params"), SCENES)
def test_float_and_exact_physics_agree_to_rounding(path, options, params):
    prob = ncopt.load_scene(PROBLEMS / path, **options).problem(**params)
    fmap, emap = prob.physics(FLOAT), prob.physics(EXACT)
    assert fmap.numbers is FLOAT and emap.numbers is EXACT
    for x, y, ex, ey in _exact_solutions(prob):
        f, e = fmap.physical(x, y), emap.physical(ex, ey)
        assert f["modes"] == e["modes"]
        scale = _scale(e | {"modes": None})
        for name in ("reactions", "tangential_reactions", "gap_accelerations", "accelerations"):
            if e[name] is None:
                assert f[name] is None
                continue
            np.testing.assert_allclose(f[name], e[name], rtol=0, atol=1e-9 * scale)


def _check_exact_newton(prob, ex, ey):
    """Newton's equations, the gap rows and the tangent rows hold exactly (fmpq)."""
    emap = prob.physics(EXACT)
    v = emap.vector(ex, ey)
    values = emap.evaluate(v)
    m = prob.mechanics_in(EXACT)
    N, Ft, gdd, qdd = (values[n] for n in ("reactions", "tangential_reactions",
                                           "gap_accelerations", "accelerations"))
    assert list(m["C"] @ qdd) == list(m["Q"] - m["h"] + m["J"].T @ N + m["T"].T @ Ft)
    assert list(m["J"] @ qdd + m["Jdot_qdot"]) == list(gdd)
    K = list(prob.sticking)
    if K:
        aT = m["T"][K] @ qdd + m["Tdot_qdot"][K]
        assert list(aT) == list(values["tangential_accelerations"])
    return values


@pytest.mark.parametrize(("path", "options", "params"), SCENES)
def test_exact_physics_satisfy_the_mechanics_exactly(path, options, params):
    # The exact mapping is the exact reduction of the mechanics: its exact solutions are
    # exact solutions of Newton's equations and of the contact rows.
    prob = ncopt.load_scene(PROBLEMS / path, **options).problem(**params)
    for _, _, ex, ey in _exact_solutions(prob):
        values = _check_exact_newton(prob, ex, ey)
        for j, kind in enumerate(prob.kinds):
            if kind == "bilateral":
                assert values["gap_accelerations"][j] == 0


def _random_mechanics(seed):
    """A random planar system (n = 3..5) with 2 unilateral contacts, one sticking."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 6))
    A = rng.standard_normal((n, n))
    C = A @ A.T + n * np.eye(n)
    k = 2
    J = rng.standard_normal((k, n))
    T = rng.standard_normal((k, n))
    slip = np.array([0.0, 1.0])  # contact 0 sticks, contact 1 slides
    return ncopt.ContactProblem.from_mechanics_values(
        scene="random", parameters={}, contact_names=("a", "b"),
        kinds=("unilateral", "unilateral"), coordinate_names=tuple(f"q{i}" for i in range(n)),
        C=C, h=rng.standard_normal(n), Q=rng.standard_normal(n) * 3, J=J,
        Jdot_qdot=rng.standard_normal(k), T=T, slip=slip, gap=np.zeros(k),
        gap_rate=np.zeros(k), mu=np.array([0.8, 0.4]), q=np.zeros(n), qdot=np.zeros(n))


@pytest.mark.parametrize("seed", range(12))
def test_random_problems_exact_and_float_physics(seed):
    prob = _random_mechanics(seed)
    for x, y, ex, ey in _exact_solutions(prob):
        _check_exact_newton(prob, ex, ey)
        f, e = prob.physical(x, y), prob.physical(x, y, exact=(ex, ey))
        assert f["modes"] == e["modes"]
        np.testing.assert_allclose(f["accelerations"], e["accelerations"], rtol=1e-9,
                                   atol=1e-9 * _scale(e | {"modes": None}))


def test_resting_contacts_have_exactly_zero_accelerations():
    # A block at rest on an incline (tan 0.3 < 0.5 sticks) and the statically
    # indeterminate box: qdd = 0 exactly in rationals, hence 0.0 in the answer.
    block = ncopt.load_scene(PROBLEMS / "block_incline.py").problem(alpha=0.3, mu=0.5)
    box = ncopt.load_scene(PROBLEMS / "box_pushed.py").problem(P=1.0)
    for prob in (block, box):
        sols = ncopt.solve(prob)
        for s in sols:
            assert set(s.modes.values()) == {"stick"}
            e = prob.physics(EXACT).evaluate(prob.physics(EXACT).vector(s.exact_w, s.exact))
            assert all(v == 0 for v in e["accelerations"])
            assert s.accelerations.tolist() == [0.0] * len(s.accelerations)


def test_the_physics_map_of_the_float_rounded_mapping_is_not_exact():
    # Why the mapping is reduced exactly: the exact solution of the float mapping (the
    # construction before) fed to exact Newton gives a tiny nonzero acceleration at rest.
    block = ncopt.load_scene(PROBLEMS / "block_incline.py").problem(alpha=0.3, mu=0.5)
    dm = block.mapping()
    rounded = ncopt.DefiningMapping(dm.A1, dm.A2, dm.B)
    (s,) = ncopt.solve(rounded)
    (t,) = ncopt.solve(dm)
    assert tuple(s.exact) != tuple(t.exact)  # the float view's exact values differ
    emap = block.physics(EXACT)
    rounded_qdd = emap.evaluate(emap.vector(s.exact_w, s.exact))["accelerations"]
    assert any(v != 0 for v in rounded_qdd)
    exact_qdd = emap.evaluate(emap.vector(t.exact_w, t.exact))["accelerations"]
    assert all(v == 0 for v in exact_qdd)


class _Cautious(type(EXACT)):
    """Exact rationals that refuse to decide a sign below 1e-300 (a stand-in for balls:
    a ball around 0 cannot tell the sign)."""

    name = "cautious"

    def sign(self, v):
        if abs(v) < EXACT.array([1e-300])[0]:
            raise UndecidedError("the value may be zero")
        return super().sign(v)


def test_mode_decisions_go_through_the_number_types_sign():
    block = ncopt.load_scene(PROBLEMS / "block_incline.py").problem(alpha=0.3, mu=0.5)
    (s,) = ncopt.solve(block)
    cautious = _Cautious()
    pm = block.physics(cautious)
    assert pm.numbers is cautious
    with pytest.raises(UndecidedError):  # stick: aT = 0 exactly, which this type cannot say
        pm.physical(s.exact_w, s.exact)
    # sliding, open: every sign is clear of zero and the type decides like EXACT
    sliding = ncopt.load_scene(PROBLEMS / "block_incline.py").problem(alpha=0.3, v=1.0)
    (t,) = ncopt.solve(sliding)
    assert sliding.physics(cautious).physical(t.exact_w, t.exact)["modes"] == t.modes


def test_exact_mapping_rounds_to_its_float_view():
    for path, options, params in SCENES:
        prob = ncopt.load_scene(PROBLEMS / path, **options).problem(**params)
        dm = prob.mapping()
        assert not dm.exact_in_floats
        ex = dm.exact
        for fl, e in ((dm.A1, ex.A1.entries), (dm.A2, ex.A2.entries)):
            rounded = np.array([[EXACT.to_float(v) for v in row] for row in e])
            scale = max(1.0, float(np.abs(rounded).max()))
            np.testing.assert_allclose(fl, rounded, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(dm.B, [EXACT.to_float(v) for v in ex.B], rtol=1e-12,
                                   atol=1e-12 * max(1.0, float(np.abs(dm.B).max())))


def test_eliminated_frictionless_contact_reactions_exactly():
    # Painleve-Klein with a frictionless bilateral guide (mu1 = 0): it is eliminated, its
    # reaction comes from the Schur complement, exactly consistent with Newton.
    prob = ncopt.load_scene(PROBLEMS / "painleve_klein.py",
                            contacts=("bilateral", "unilateral")).problem(mu1=0.0, mu2=0.3)
    assert prob.eliminated == (0,)
    for _, _, ex, ey in _exact_solutions(prob):
        values = _check_exact_newton(prob, ex, ey)
        assert values["gap_accelerations"][0] == 0
    assert math.isfinite(ncopt.solve(prob)[0].reactions[0])
