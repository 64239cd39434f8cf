"""A scene holds its mechanics; one numeric reduction makes the problem (issue 18).

The symbolic contact space (``ca.solve``) is no longer built with every scene:
:meth:`Scene.contact_space_function` builds it on demand, and it must agree with the
numeric reduction of :meth:`Scene.problem`.  Load parameters are read from the applied
forces Q alone, so a load that enters anything else of the mechanics is refused.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
import ncopt.mechanics as mech
from ncopt.mechanics.reduction import MECHANICS_OUTPUTS


def test_public_names_from_ncopt_and_ncopt_mechanics():
    for name in ("Scene", "Contact", "Parameters", "ContactProblem", "FrameContact",
                 "load_scene"):
        assert getattr(ncopt, name) is getattr(mech, name)
    assert mech.scene_options(PROBLEMS / "painleve_klein.py")["slide"] == 1


@pytest.mark.parametrize("seed", range(4))
def test_contact_space_on_demand_equals_the_numeric_reduction(seed):
    scene = ncopt.load_scene(PROBLEMS / "painleve_klein.py",
                             contacts=("unilateral", "bilateral"))
    rng = np.random.default_rng(seed)
    params = {"mu1": rng.uniform(0, 2), "mu2": rng.uniform(0, 2), "phi": rng.uniform(0.2, 1.2),
              "X": rng.normal(), "Y": rng.normal(), "M": rng.normal()}
    prob = scene.problem(**params)
    G, H, c = (np.array(m, dtype=float) for m in
               scene.contact_space_function()(scene.parameter_vector(params)))
    np.testing.assert_allclose(G, prob.G, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(H, prob.H, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(c.ravel(), prob.c, rtol=1e-13, atol=1e-13)
    assert scene.contact_space_function() is scene.contact_space_function()  # built once


def test_mechanics_function_follows_its_contract():
    scene = ncopt.load_scene(PROBLEMS / "block_incline.py")
    outs = scene.mechanics_function()(scene.parameter_vector({"alpha": 0.3}))
    assert len(outs) == len(MECHANICS_OUTPUTS)
    m = dict(zip(MECHANICS_OUTPUTS, (np.array(o, dtype=float) for o in outs), strict=True))
    # the point mass on the incline: C = m I, J = (-sin, cos), T = (cos, sin)
    np.testing.assert_allclose(m["C"], np.eye(2))
    np.testing.assert_allclose(m["J"], [[-np.sin(0.3), np.cos(0.3)]], atol=1e-15)
    np.testing.assert_allclose(m["T"], [[np.cos(0.3), np.sin(0.3)]], atol=1e-15)
    assert ncopt.Scene.from_contact_space(
        name="s", parameters=ncopt.Parameters({"a": 1.0}), G=ca.SX(1.0), H=0.0, c=-1.0,
        kinds=("unilateral",)).mechanics_function() is None


def test_load_directions_of_a_mechanics_scene_are_those_of_the_forces():
    # c = J C^-1 (Q - h) + Jdot qdot is affine in the loads (the push P enters Q
    # linearly): dc/dP is the difference of the c of two problems one unit of P apart.
    scene = ncopt.load_scene(PROBLEMS / "box_pushed.py")
    a, b = scene.problem(P=1.0), scene.problem(P=2.0)
    np.testing.assert_allclose(b.c - a.c, a.load_directions["P"], rtol=1e-12, atol=1e-14)


def test_a_load_that_enters_the_mass_matrix_is_refused():
    P = ncopt.Parameters({"m": 1.0, "F": 1.0}, positive=["m"], loads=["m", "F"])
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    with pytest.raises(ncopt.SceneError, match="only the applied forces Q.*C depends"):
        ncopt.Scene.from_mechanics(
            name="bad", parameters=P, coordinates=ca.vertcat(x, y),
            velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * P["m"] * (xd**2 + yd**2),
            forces=ca.vertcat(P["F"], -9.81 * P["m"]),
            contacts=[ncopt.Contact.at("floor", point=(x, y), normal=(0, 1))],
            state={"q": [0, 0], "qdot": [1, 0]})
