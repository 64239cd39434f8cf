"""Rigorous contact spaces of scenes against the float path and exact forms.

ncopt.mechanics.rigorous_reduction on the mechanics Functions of scenes:

* every scene of problems/ at many random parameter values: the rigorous W, H, c (from
  the mechanics Function, reduced exactly or in balls) contain the float G, H, c (and
  the sticking rows) of ``Scene.problem`` to within float rounding, with tight balls;
* scenes whose graph is rational at the given inputs come out exact, equal to exact
  forms derived here by hand or by a Gauss-Jordan reduction in Fractions: the box at
  rest (box_pushed), the block on a level incline, a particle on a tilted line with a
  Fraction normal, a contact-space scene, and the URDF box (Pinocchio's floats taken
  exactly, friction and gravity entering exactly).
"""

from __future__ import annotations

import math
from fractions import Fraction

import casadi as ca
import numpy as np
import pytest
import rigid_body as rb
from conftest import PROBLEMS, fraction_solve

import ncopt
from ncopt.mechanics import rigorous as R
from ncopt.mechanics import rigorous_reduction as RL

pytest.importorskip("flint")
DATA = PROBLEMS.parent / "tests" / "data" / "urdf"


def _frac(x) -> Fraction:
    assert R.is_exact(x), f"{x} is a ball, not exact"
    return Fraction(int(x.p), int(x.q))


def _fracs(a) -> list:
    return [[_frac(v) for v in row] for row in np.atleast_2d(a)]


def _random_parameters(scene, rng) -> dict:
    """Defaults scaled by U(0.5, 1.5); a zero default stays 0 or becomes U(-1, 1) (U(0, 1)
    for a non-negative one): domains, closed contacts and slip directions are kept."""
    out = {}
    for name, d in scene.parameters.items():
        if d != 0:
            out[name] = d * rng.uniform(0.5, 1.5)
        elif rng.random() < 0.5:
            lo = 0.0 if name in scene.parameter_set.nonnegative else -1.0
            out[name] = rng.uniform(lo, 1.0)
        else:
            out[name] = 0.0
    return out


def _assert_contains(balls, floats, what):
    """Every float lies in its ball widened by float rounding, and the balls are tight."""
    floats = np.atleast_2d(np.asarray(floats, dtype=float))
    balls = np.atleast_2d(balls)
    m, r = R.midpoints(balls), R.radii(balls)
    scale = max(1.0, float(np.abs(floats).max(initial=0.0)))
    assert (np.abs(floats - m) <= r + 1e-10 * scale).all(), (what, floats, m, r)
    assert (r <= 1e-14 * scale).all(), (what, r)


def _check_against_float(scene, params):
    prob = scene.problem(**params)
    cs = RL.evaluate_contact_space(scene.mechanics_function(), [scene.parameter_vector(params)])
    k = scene.k
    assert cs.sticking == prob.sticking
    _assert_contains(cs.G, prob.G, "G")
    _assert_contains(cs.H[:k], prob.H, "H")
    _assert_contains(cs.c[:k], prob.c, "c")
    if prob.sticking:
        t = prob.tangential
        _assert_contains(cs.W[k:, :k], t["W_TN"], "W_TN")
        _assert_contains(cs.W[k:, k:], t["W_TT"], "W_TT")
        _assert_contains(cs.H[k:], t["H_T"], "H_T")
        _assert_contains(cs.c[k:], t["c_T"], "c_T")
    return cs


SCENES = [("block_incline.py", {}), ("box_pushed.py", {}), ("painleve_klein.py", {}),
          ("painleve_klein.py", {"contacts": ("unilateral", "bilateral"), "slide": -1}),
          ("painleve_rod.py", {}), ("painleve_rod.py", {"leading": False}),
          ("painleve_rod_3d.py", {}), ("rod_at_rest.py", {}), ("zigzag.py", {}),
          ("zigzag.py", {"apexes": 2}), ("solo12.py", {})]


@pytest.mark.parametrize("path, options", SCENES, ids=[f"{p}{o or ''}" for p, o in SCENES])
def test_rigorous_contact_space_contains_the_float_one(path, options):
    if path == "solo12.py":
        pytest.importorskip("pinocchio")
    scene = ncopt.load_scene(PROBLEMS / path, **options)
    rng = np.random.default_rng(19)
    _check_against_float(scene, {})
    for _ in range(4 if path == "solo12.py" else 12):
        _check_against_float(scene, _random_parameters(scene, rng))


@pytest.mark.parametrize("path", ["painleve_rod_3d.py", "zigzag.py", "box_pushed.py"])
def test_rigorous_mechanics_contain_casadi_doubles(path):
    """The interpreter on a whole mechanics graph, output by output, against CasADi."""
    scene = ncopt.load_scene(PROBLEMS / path)
    pv = scene.parameter_vector(_random_parameters(scene, np.random.default_rng(3)))
    ev = R.evaluate(scene.mechanics_function(), [pv])
    for i, (name, got) in enumerate(zip(RL.MECHANICS_OUTPUTS, ev.values, strict=False)):
        want = np.array(scene.mechanics_function()(pv)[i], dtype=float)
        m, r = R.midpoints(got), R.radii(got)
        scale = max(1.0, float(np.abs(want).max(initial=0.0)))
        assert (np.abs(want - m) <= r + 1e-12 * scale).all(), name


def test_lagrange_box_in_euler_angles_contains_newton_euler():
    """tests/rigid_body.py's CasADi box (Euler angles, float normals normalised by a square
    root) contains the Newton-Euler G, H, c.  Its instant is numeric, so CasADi folded the
    trigonometry and the square roots into float constants when the scene was built; only
    mu and g are symbols, and the contact space is exact from those floats (like URDF)."""
    names = ("corner_a", "corner_b", "corner_c")
    scene = rb.box_scene(names)
    cs = RL.evaluate_contact_space(scene.mechanics_function(), [scene.parameter_vector({})])
    G, H, c = rb.newton_euler(names, [rb.MU[n] for n in names])
    assert cs.all_exact
    _assert_contains(cs.G, G, "G")
    _assert_contains(cs.H, H, "H")
    _assert_contains(cs.c, c, "c")


# -- exact scenes ---------------------------------------------------------------------------------
def test_box_pushed_at_rest_is_exact_and_equals_the_hand_derivation():
    """problems/box_pushed.py, upright at rest (angle 0: cos = 1, sin = 0 exactly).

    C = diag(m, m, m k^2), k^2 = (a^2 + b^2) / 3.  Corner (u, -b), u = -a (left), +a
    (right): gap rows J = (0, 1, u), tangent rows T = (1, 0, b); both slip 0 with mu > 0:
    both stick, Jf = [J; T] (rows left-normal, right-normal, left-tangent, right-tangent).
    Push at the body point (-a, h - b): Q = (P, -m g, -(h - b) P).  h = 0 and every
    velocity term vanishes at rest, so W = Jf C^-1 Jf^T, H = 0 (D = 0), c = Jf C^-1 Q.
    """
    scene = ncopt.load_scene(PROBLEMS / "box_pushed.py")
    rng = np.random.default_rng(5)
    for params in ({}, _random_parameters(scene, rng), _random_parameters(scene, rng)):
        full = {**scene.parameters, **params}
        cs = RL.evaluate_contact_space(scene.mechanics_function(), [scene.parameter_vector(params)])
        assert cs.all_exact and cs.sticking == (0, 1) and cs.precisions == (64,)
        a, b, m, g, P, h = (Fraction(full[n]) for n in ("a", "b", "m", "g", "P", "h"))
        cinv = [1 / m, 1 / m, 3 / (m * (a * a + b * b))]
        Jf = [[0, 1, -a], [0, 1, a], [1, 0, b], [1, 0, b]]
        Q = [P, -m * g, -(h - b) * P]
        W = [[sum(r[i] * cinv[i] * s[i] for i in range(3)) for s in Jf] for r in Jf]
        c = [sum(r[i] * cinv[i] * Q[i] for i in range(3)) for r in Jf]
        assert _fracs(cs.W) == W
        assert _fracs(cs.c)[0] == c
        assert all(v == 0 for row in _fracs(cs.H) for v in row)


def test_block_on_a_level_incline_is_exact_and_tilted_one_is_not():
    """problems/block_incline.py at alpha = 0 (a floor): G = 1/m, c = -g + 0 (the push is
    horizontal), sliding H = -(n . t) mu sign(v) / m = 0; at alpha = 0.3 sin, cos are balls."""
    scene = ncopt.load_scene(PROBLEMS / "block_incline.py")
    params = {"alpha": 0.0, "m": 0.7, "g": 9.81, "v": 0.5, "mu": 0.3, "P": 2.0}
    cs = RL.evaluate_contact_space(scene.mechanics_function(), [scene.parameter_vector(params)])
    assert cs.all_exact and cs.sticking == ()
    assert _frac(cs.G[0, 0]) == 1 / Fraction(0.7)
    assert _frac(cs.c[0]) == -Fraction(9.81) and _frac(cs.H[0, 0]) == 0
    tilted = RL.evaluate_contact_space(scene.mechanics_function(),
                                       [scene.parameter_vector({"alpha": 0.3, "v": 0.5})])
    assert not tilted.all_exact


def test_particle_with_a_fraction_normal_is_exact():
    """A particle (mass m) on the line through the origin with unit normal n = (3/5, 4/5),
    given as Fractions, sliding along it at speed v with applied force (Fx, Fy) and friction
    mu: Contact.at normalises n by sqrt(n.n) = 1 exactly, so G = n.n / m = 1/m,
    H = -mu sign(v) (n.t) / m = 0, c = n.F / m, exactly."""
    P = ncopt.Parameters({"nx": 0.6, "ny": 0.8, "m": 2.0, "mu": 0.3, "v": 1.0,
                          "Fx": 1.0, "Fy": -9.81}, positive=["m"])
    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    nx, ny = P["nx"], P["ny"]
    contact = ncopt.Contact.at("line", point=(x, y), normal=(nx, ny), mu=P["mu"],
                               origin=(0, 0))
    scene = ncopt.Scene.from_mechanics(
        name="particle", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * P["m"] * (xd ** 2 + yd ** 2),
        forces=ca.vertcat(P["Fx"], P["Fy"]), contacts=[contact],
        state={"q": [0, 0], "qdot": [P["v"] * ny, -P["v"] * nx]})
    values = [Fraction(3, 5), Fraction(4, 5), Fraction(3, 2), Fraction(1, 3), Fraction(2),
              Fraction(1), Fraction(-981, 100)]
    cs = RL.evaluate_contact_space(scene.mechanics_function(), [values])
    assert cs.all_exact
    assert _frac(cs.G[0, 0]) == Fraction(2, 3) and _frac(cs.H[0, 0]) == 0
    assert _frac(cs.c[0]) == (Fraction(3, 5) * 1 + Fraction(4, 5) * Fraction(-981, 100)) \
        / Fraction(3, 2)


def test_contact_space_function_of_urdf_is_a_rounded_problem_so_the_mechanics_are_reduced():
    """Why evaluate_contact_space reduces the mechanics: for the URDF box (constant C)
    CasADi solved C X = J^T in doubles when the scene was built, so the contact-space
    Function holds rounded constants; it evaluates to all fmpq, but not to the exact G of
    Pinocchio's floats (they differ by ~1e-15)."""
    pytest.importorskip("pinocchio")
    scene = _urdf_box()
    pv = scene.parameter_vector({})
    via_function = R.evaluate(scene.contact_space_function(), [pv])
    reduced = RL.evaluate_contact_space(scene.mechanics_function(), [pv])
    assert via_function.all_exact and reduced.all_exact
    diff = [abs(_frac(a) - _frac(b)) for a, b in zip(via_function["o0"].flat, reduced.G.flat,
                                                      strict=True)]
    assert 0 < max(diff) < Fraction(1, 10 ** 12)


def test_contact_space_scene_is_exact():
    """Scene.from_contact_space with G = [[a, b], [b, a]], H = [[-mu a, 0], [0, -mu a]],
    c = (Y / a, Y b): every entry rational in the parameters, so exact at floats."""
    P = ncopt.Parameters({"a": 1.5, "b": 0.1, "mu": 0.3, "Y": -1.0}, loads=["Y"])
    a, b, mu, Y = P["a"], P["b"], P["mu"], P["Y"]
    scene = ncopt.Scene.from_contact_space(
        name="cs", parameters=P, G=ca.vertcat(ca.horzcat(a, b), ca.horzcat(b, a)),
        H=ca.vertcat(ca.horzcat(-mu * a, 0), ca.horzcat(0, -mu * a)),
        c=ca.vertcat(Y / a, Y * b), kinds=("unilateral", "unilateral"))
    pv = scene.parameter_vector({"a": 1.7, "b": 0.3, "mu": 0.45})
    G, H, c = R.evaluate(scene.contact_space_function(), [pv]).values
    A, B, M, Yv = (Fraction(v) for v in pv)
    assert _fracs(G) == [[A, B], [B, A]]
    assert _fracs(H) == [[-M * A, 0], [0, -M * A]]
    assert [_frac(v) for v in c.flat] == [Yv / A, Yv * B]


def _urdf_box(names=("corner_a", "corner_b", "corner_c")):
    q, v = rb.pinocchio_state(names)
    return ncopt.Scene.from_urdf(
        DATA / rb.URDF, contacts=[ncopt.FrameContact(n, normal=rb.NORMALS[n], mu=rb.MU[n])
                                  for n in names], q=q, v=v)


def test_urdf_box_is_exact_from_pinocchios_floats():
    """tests/data/urdf/box.urdf, three sliding corners.  The scene's Function holds
    Pinocchio's C, h, J, Jdot v, T, slip as float constants and Q = g Q1: taken exactly,
    the reduction is exact.  Reference: the constants read at g = 1 (exact, a product by
    1), Q = g Q1 and D = mu sign(slip) in Fractions, and Gauss-Jordan in Fractions."""
    pytest.importorskip("pinocchio")
    names = ("corner_a", "corner_b", "corner_c")
    scene = _urdf_box(names)
    params = {"mu_corner_a": 0.45, "mu_corner_b": 0.1, "mu_corner_c": 0.9, "g": 9.7}
    cs = _check_against_float(scene, params)
    assert cs.all_exact and cs.precisions == (64,)
    unit = [np.array(m, dtype=float) for m in scene.mechanics_function()(
        scene.parameter_vector({**params, "g": 1.0}))]
    C, h, Q1, J, Jd, T, slip = (unit[i] for i in range(7))
    F = np.vectorize(Fraction, otypes=[object])
    g = Fraction(9.7)
    mu = [Fraction(params[f"mu_{n}"]) for n in names]
    d = [m * (1 if s > 0 else -1) for m, s in zip(mu, slip.reshape(-1), strict=True)]
    rhs = np.hstack([F(J).T, F(T).T, (g * F(Q1) - F(h))]).tolist()
    X = np.array(fraction_solve(F(C).tolist(), rhs)[0], dtype=object)
    Jq = F(J)
    W = Jq @ X[:, :3]
    H = -(Jq @ X[:, 3:6]) * np.array(d, dtype=object)[None, :]
    c = (Jq @ X[:, 6:7])[:, 0] + F(Jd).reshape(-1)
    assert _fracs(cs.W) == W.tolist() and _fracs(cs.H) == H.tolist()
    assert [_frac(x) for x in cs.c] == c.tolist()
    assert math.isclose(float(W[0, 0]), scene.problem(**params).G[0, 0], rel_tol=1e-12)
