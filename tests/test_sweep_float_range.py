"""Sweeps at the edges of the float range agree with the single-point path
(:meth:`ncopt.Scene.problem` then :func:`ncopt.solve`): a point the floats of the batch
cannot decide is decided, or refused, as there -- never by an underflowed float."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

import ncopt


def _resting_point():
    """A unit point mass at rest on the floor y = 0 (n = (0, 1)), weight 1, no push,
    mu = a * b (an expression of two parameters)."""
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    P = ncopt.Parameters({"a": 1e-200, "b": 1e-200})
    c = ncopt.Contact.at("c", point=ca.vertcat(x, y), normal=(0, 1), mu=P["a"] * P["b"])
    return ncopt.Scene.from_mechanics(
        name="tiny", parameters=P, coordinates=ca.vertcat(x, y), velocities=ca.vertcat(xd, yd),
        kinetic_energy=0.5 * (xd**2 + yd**2), forces=ca.vertcat(0, -1), contacts=[c],
        state={"q": [0, 0], "qdot": [0, 0]})


def test_a_sweep_across_an_underflowing_friction_expression_agrees_with_each_point():
    """b = 1e-200 and a over (1e-100, 1e-120, 1e-124, 1e-200, 0): mu = a b is exactly
    1e-300 (a normal float), 1e-320 (subnormal, > 0), 1e-324 and 1e-400 (exactly > 0,
    but below half the smallest positive float 4.94e-324, so their floats are 0) and
    exactly 0.  At rest with no push the contact holds, N = 1 (statics: N = m g) and
    F = 0, inside any cone |F| <= mu N: one solution whether it sticks (mu > 0) or is
    frictionless (mu = 0), so count 1 at a = 1e-100, 1e-120 and 0.  At 1e-124 and 1e-200
    the contact has friction that no float represents: Scene.problem refuses the data
    (its exact sign, ncopt.mechanics.rigorous_scene.with_exact_signs), so the point has
    no count (NaN, not complete) -- the batch took the float 0 for frictionless and said
    1, complete."""
    scene = _resting_point()
    a = np.array([1e-100, 1e-120, 1e-124, 1e-200, 0.0])
    ds = ncopt.sweep(scene, {"a": a}, what="solve")
    count, complete = ds["count"].values, ds["complete"].values
    expected = [1.0, 1.0, math.nan, math.nan, 1.0]
    np.testing.assert_array_equal(count, expected)
    assert complete.tolist() == [True, True, False, False, True]
    for value, n in zip(a, expected, strict=True):  # the single-point path says the same
        try:
            sols = ncopt.solve(scene.problem(a=float(value)))
        except ncopt.SceneError as err:
            assert math.isnan(n) and "below the float range" in str(err)
        else:
            assert sols.count == n and sols.complete
    kinds = ncopt.sweep(scene, {"a": a}, what="classify")["kind"].values
    assert [k == "invalid" for k in kinds] == [False, False, True, True, False]
