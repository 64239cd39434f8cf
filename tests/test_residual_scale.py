"""Residuals are relative and scale-free (issue 17): the same for a problem in any units.

A residual compares each equation's error with the size of its terms and each member
of a complementary pair with the scale of its kind (``ContactProblem.residual``,
``LCP.residual``, ``DefiningMapping.residual``).  Scaling masses and forces by 2^e
scales every float of the problem and of its exact solutions by a power of two, exactly,
so the residual must not change at all; and a correct solution at m = 1e150 must have a
residual of a few ulps, as at m = 1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt

BLOCK = str(PROBLEMS / "block_incline.py")
BOX = str(PROBLEMS / "box_pushed.py")
ROD = str(PROBLEMS / "painleve_rod.py")
KLEIN = str(PROBLEMS / "painleve_klein.py")


@pytest.mark.parametrize("alpha", [1.0, math.pi / 2 - 1e-12])
def test_block_on_incline_at_mass_1e150_has_a_tiny_residual(alpha):
    """A block of mass 1e150 at rest (v = 0) with mu = 1e6: at alpha = 1 it sticks
    (tan alpha <= mu); at alpha = pi/2 - 1e-12, tan alpha = 1e12 > mu: it slips.

    Closed forms (tests/test_sticking.py): N = m g cos(alpha); sticking F = m g sin(alpha)
    along the uphill tangent (the friction holds the weight's component along the
    incline), else the block starts to slide down and F = +mu N, uphill.  Either way the
    solution is exact and its residual a few ulps (it was 1.0: Newton's error of 1e135
    on terms of 1e151, divided by their sum, 1e135).
    """
    m, g, mu = 1e150, 9.81, 1e6
    prob = ncopt.load_scene(BLOCK).problem(m=m, alpha=alpha, mu=mu)
    sols = ncopt.solve(prob)
    (s,) = sols.solutions
    assert math.isclose(s.reactions[0], m * g * math.cos(alpha), rel_tol=1e-12)
    sticks = math.tan(alpha) <= mu
    assert s.modes == {"incline": "stick" if sticks else "slip"}
    F = m * g * math.sin(alpha) if sticks else mu * s.reactions[0]
    assert math.isclose(s.tangential_reactions[0], F, rel_tol=1e-12)
    assert sols.residual < 1e-15


def test_box_pushed_at_mass_1e150_has_a_tiny_residual():
    """Box on two sticking corners, m = 1e150 pushed by P = 2e150 (the default scene with
    m and P scaled by 1e150): a continuum of friction splits, each representative exact
    (the residual was 1.0 and 2.0).  The normal reactions are 1e150 times those at m = 1."""
    scene = ncopt.load_scene(BOX)
    big = ncopt.solve(scene.problem(m=1e150, P=2e150))
    unit = ncopt.solve(scene.problem(m=1.0, P=2.0))
    assert big.count == math.inf and big.residual < 1e-15
    for a, b in zip(big.solutions, unit.solutions, strict=True):
        np.testing.assert_allclose(a.reactions, 1e150 * b.reactions, rtol=1e-12)


def _scaled(scene_file, base, keys, e, options=None):
    scene = ncopt.load_scene(scene_file, **(options or {}))
    values = {**base}
    for key in keys:
        values[key] = math.ldexp(values.get(key, scene.parameters[key]), e)
    return ncopt.solve(scene.problem(**values))


@pytest.mark.parametrize("scene_file, base, keys, options", [
    (BLOCK, {"alpha": 1.0, "mu": 1e6}, ("m", "P"), None),           # sticking
    (BLOCK, {"alpha": 1.0, "mu": 0.3, "v": 1.0}, ("m", "P"), None),  # sliding
    (BOX, {}, ("m", "P"), None),                                    # a continuum
    (ROD, {"mu": 1.5, "theta": 1.1, "thetadot": 5.0}, ("m",), None),  # two solutions
    (KLEIN, {"mu1": 0.3, "mu2": 0.2}, ("X", "Y", "M"), {"contacts": ("bilateral",) * 2}),
])
@pytest.mark.parametrize("e", [-500, 300, 500])  # the scenes' own float work squares m
def test_residual_is_invariant_under_power_of_two_rescaling(scene_file, base, keys, options,
                                                            e):
    """Masses and forces times 2^e (for the Klein rod, of unit mass, the loads: the LCP is
    homogeneous in them): every float of the problem and of its solutions is scaled by
    2^e exactly (accelerations by 1, or by 2^e with the loads), so each solution's
    residual is the same float."""
    ref = _scaled(scene_file, base, keys, 0, options)
    out = _scaled(scene_file, base, keys, e, options)
    assert out.count == ref.count and len(out.solutions) == len(ref.solutions) > 0
    for a, b in zip(out.solutions, ref.solutions, strict=True):
        np.testing.assert_array_equal(a.reactions, np.ldexp(b.reactions, e))
        assert a.residual == b.residual
        assert b.residual < 1e-15


def test_lcp_residual_is_scale_free(rng):
    """For any candidate z (not only solutions): scaling q and z by 2^e, or M and q by
    2^e, or one row of (M, q) by 2^e leaves every ratio of the residual unchanged.  The
    old residual divided by max(scale, 1): at q = 2^-500 it was absolute, 2^-500 times
    smaller."""
    for _ in range(20):
        k = int(rng.integers(1, 6))
        M = rng.standard_normal((k, k))
        q = rng.standard_normal(k)
        z = np.maximum(rng.standard_normal(k), 0.0)
        r = ncopt.LCP(M, q).residual(z)
        assert r > 0
        for e in (-500, -40, 40, 500):
            assert ncopt.LCP(M, np.ldexp(q, e)).residual(np.ldexp(z, e)) == r
            assert ncopt.LCP(np.ldexp(M, e), np.ldexp(q, e)).residual(z) == r
        rows = rng.integers(-300, 300, k)
        assert ncopt.LCP(np.ldexp(M, rows[:, None]), np.ldexp(q, rows)).residual(z) == r


def test_mapping_residual_is_scale_free_row_by_row(rng):
    """(2.3) rows may carry different units (accelerations; forces for a sticking
    contact's friction pairs): each row counts relative to its own terms, so scaling a
    row of (A1, A2, B) by 2^e changes nothing."""
    for _ in range(20):
        k = int(rng.integers(1, 6))
        A1, A2 = rng.standard_normal((k, k)), rng.standard_normal((k, k))
        B = rng.standard_normal(k)
        x, y = np.maximum(rng.standard_normal(k), 0), np.maximum(rng.standard_normal(k), 0)
        r = ncopt.DefiningMapping(A1, A2, B).residual(x, y)
        rows = rng.integers(-500, 500, k)
        scaled = ncopt.DefiningMapping(np.ldexp(A1, rows[:, None]), np.ldexp(A2, rows[:, None]),
                                       np.ldexp(B, rows))
        assert scaled.residual(x, y) == r


def test_residual_of_a_wrong_candidate_is_of_order_one():
    """Not a solution: the block at rest with the reaction doubled violates Newton's
    equation by m g cos(alpha) on terms of 3 m g cos(alpha) -- 1/3 of F, in any units."""
    for m in (1.0, 1e150, 1e-150):
        prob = ncopt.load_scene(BLOCK).problem(m=m, alpha=0.0, mu=0.5)
        (s,) = ncopt.solve(prob).solutions
        wrong = prob.residual(2 * s.reactions, s.gap_accelerations, s.accelerations,
                              s.tangential_reactions)
        assert math.isclose(wrong, 1 / 3, rel_tol=1e-12)
