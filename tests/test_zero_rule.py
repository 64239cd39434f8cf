"""The zero rule of slips, gap rates and gaps is scale-free
(:func:`ncopt.mechanics.instant.negligible`): ``|s| <= 1e-9 sum_i |terms_i|``, each value
against the terms it is the sum of.

The scalings used here (derived once).  Lagrange's equations of a rigid body are
homogeneous: with lengths multiplied by L, masses by M and the time scale by 1/S (every
rate by S: angular velocities S, velocities L S), take g -> g L S^2.  Then C scales by
M (translations) .. M L^2 (rotations), h and Q by M L S^2 (forces) and M L^2 S^2
(torques), the contact rows by 1 (translations) and L (rotations), slips and gap rates
by L S, and the solutions keep their modes with reactions times M L S^2, linear
accelerations times L S^2 and angular ones times S^2.  Angles and directions (friction
rows over their lengths, normals) do not change.  With L, M, S powers of two every float
operation scales exactly (no overflow or underflow here), and the exact rational answers
scale exactly too, so the answers' floats are the base ones times the factors, exactly.
"""

from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np
import pytest

import ncopt
from ncopt.mechanics.instant import negligible, rate_terms

G0 = 9.81
SCALES = [2.0**-40, 1.0, 2.0**40]


# -- the rule itself ---------------------------------------------------------------------------
def test_a_sum_is_zero_relative_to_the_terms_it_is_made_of():
    # a rolling state: terms 0.1, 0.2, -0.3 whose float sum is 5.6e-17: zero
    rows, qdot = np.array([[1.0, 1.0, 1.0]]), np.array([0.1, 0.2, -0.3])
    s = rows @ qdot
    assert s[0] != 0 and negligible(s, rate_terms(rows, qdot, s)).tolist() == [True]
    # ... and the same state 2^-60 times slower is still rolling
    s60 = rows @ (qdot * 2.0**-60)
    assert s60[0] != 0 and negligible(s60, rate_terms(rows, qdot * 2.0**-60, s60))[0]
    # a slow slip made of terms 1e-12 and 2e-12 slides (the former absolute rule
    # |s| <= 1e-9 max(1, max|qdot|) called every slip below 1e-9 zero)
    rows, qdot = np.array([[1.0, 2.0]]), np.array([1e-12, 1e-12])
    s = rows @ qdot
    assert not negligible(s, rate_terms(rows, qdot, s))[0]
    # the slip 1 of terms 1e10 + 1 and -1e10 is zero (relative 1e-9 of 2e10 is 20 > 1);
    # ignoring the terms it would slide
    qdot = np.array([1e10 + 1, -1e10])
    s = np.array([[1.0, 1.0]]) @ qdot
    assert s[0] == 1 and negligible(s, rate_terms([[1.0, 1.0]], qdot, s))[0]
    # an explicit time term (a belt at 1e-12 under a body at rest) is a term: it slides
    assert not negligible([1e-12], rate_terms(np.zeros((1, 2)), np.zeros(2), [1e-12]))[0]
    # an exact 0 is zero whatever its terms: none (at rest), or NaN (no slip direction)
    assert negligible(0.0, []) and negligible(0.0, [np.nan, 1.0])
    assert not negligible(5e-324, []) and not negligible(1e-300, [np.nan])
    # batched: values (2, 3) with terms (2, 3, 2)
    terms = np.array([[[1, -1], [1, 0], [0, 0]], [[3, -3 + 1e-12], [1e-30, 0], [2, 2]]])
    values = terms.sum(axis=-1)
    assert negligible(values, terms).tolist() == [[True, False, True], [True, False, False]]


# -- a planar body with round lobes on the floor and on a tilted wall ----------------------------
THETA0, WALL = 0.7, 0.3
# (name, normal, radius, centre in body axes), unit scale
LOBES = [("floor", (0.0, 1.0), 0.25, (0.0, 0.0)),
         ("wall", (math.cos(WALL), math.sin(WALL)), 0.1, (0.05, 0.1))]


def _rot2(a):
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def _base_velocity(omega):
    """The body origin's velocity (unit scale) that keeps both lobe centres on their
    planes, ``n_j . (v_o + omega k x R b_j) = 0``."""
    R = _rot2(THETA0)
    A = np.array([lobe[1] for lobe in LOBES])
    rhs = [-omega * (np.array(n) @ np.array([-(R @ b)[1], (R @ b)[0]]))
           for _, n, _, b in LOBES]
    return np.linalg.solve(A, rhs)


def _lobes(L, M, S, omega=11.0, mus=(0.9, 0.6)):
    """The body (mass 2, inertia 0.03, centre of mass (0.07, -0.05) in body axes, angle
    0.7, spinning at omega) scaled by lengths L, masses M and rates S (module notes):
    both lobes slide."""
    names = [lobe[0] for lobe in LOBES]
    P = ncopt.Parameters({**{f"mu_{n}": m for n, m in zip(names, mus, strict=True)},
                          "g": G0 * L * S * S},
                         nonnegative=[f"mu_{n}" for n in names] + ["g"], loads=["g"])
    x, y, th, xd, yd, thd = (ca.SX.sym(s) for s in ("x", "y", "th", "xd", "yd", "thd"))
    q, qd = ca.vertcat(x, y, th), ca.vertcat(xd, yd, thd)
    rot = ca.vertcat(ca.horzcat(ca.cos(th), -ca.sin(th)), ca.horzcat(ca.sin(th), ca.cos(th)))
    o = ca.vertcat(x, y)
    com = o + ca.mtimes(rot, ca.DM([0.07 * L, -0.05 * L]))
    vcom = ca.jtimes(com, q, qd)
    contacts = [ncopt.Contact.at(n, point=o + ca.mtimes(rot, ca.DM([b[0] * L, b[1] * L])),
                                 normal=nrm, radius=r * L, rotation=th, mu=P[f"mu_{n}"])
                for n, nrm, r, b in LOBES]
    v = _base_velocity(omega) * (L * S)
    return ncopt.Scene.from_mechanics(
        name="lobes", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * (2 * M) * ca.dot(vcom, vcom) + 0.5 * (0.03 * M * L * L) * thd**2,
        forces=-ca.gradient(2 * M * P["g"] * com[1], q), contacts=contacts,
        state={"q": [0, 0, THETA0], "qdot": [v[0], v[1], omega * S]})


def _by_reactions(sols):
    return sorted(sols, key=lambda s: tuple(s.reactions))


@functools.cache
def _base_lobes():
    return ncopt.solve(_lobes(1.0, 1.0, 1.0).problem())


@pytest.mark.parametrize("L", SCALES)
@pytest.mark.parametrize("S", SCALES)
def test_a_body_on_floor_and_wall_keeps_its_modes_at_every_scale(L, S):
    """Both lobes slide at every length scale L and rate scale S (slips of size L S,
    from 1e-24 to 1e24 m/s), and the answers are the base ones scaled exactly (module
    notes): reactions times M L S^2, accelerations times (L S^2, L S^2, S^2)."""
    M = 2.0**-10
    prob = _lobes(L, M, S).problem()
    slips = prob.mechanics["slip"]
    assert prob.sticking == () and np.all(np.abs(slips) > 0.02 * L * S)
    base, sols = _base_lobes(), ncopt.solve(prob)
    assert base.complete and sols.complete and sols.count == base.count >= 1
    for a, b in zip(_by_reactions(base), _by_reactions(sols), strict=True):
        assert a.modes == b.modes
        np.testing.assert_array_equal(b.reactions, a.reactions * (M * L * S * S))
        np.testing.assert_allclose(b.accelerations, a.accelerations * [L * S * S, L * S * S, S * S],
                                   rtol=1e-13)


# -- a uniform disk rolling down an incline -------------------------------------------------------
ALPHA = 0.3


def _disk(L, M, S, mu=2.0, v=1.3):
    """A uniform disk (mass 1, radius 0.25, I = m r^2 / 2) on the plane of normal
    (-sin a, cos a), rolling: its centre moves along the plane at v, omega = -v / r
    (slip ``t . c' + r omega = 0`` with t = (cos a, sin a)), scaled by L, M, S."""
    r, m = 0.25 * L, M
    P = ncopt.Parameters({"mu": mu, "g": G0 * L * S * S}, nonnegative=["mu", "g"],
                         loads=["g"])
    x, y, th, xd, yd, thd = (ca.SX.sym(s) for s in ("x", "y", "th", "xd", "yd", "thd"))
    q, qd = ca.vertcat(x, y, th), ca.vertcat(xd, yd, thd)
    contact = ncopt.Contact.at("plane", point=(x, y), normal=(-math.sin(ALPHA), math.cos(ALPHA)),
                               radius=r, rotation=th, mu=P["mu"])
    speed = v * L * S
    return ncopt.Scene.from_mechanics(
        name="disk", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * m * (xd**2 + yd**2) + 0.25 * m * r * r * thd**2,
        forces=ca.vertcat(0, -m * P["g"], 0), contacts=[contact],
        state={"q": [0, 0, 0], "qdot": [speed * math.cos(ALPHA), speed * math.sin(ALPHA),
                                        -v * S / 0.25]})


@pytest.mark.parametrize("L", SCALES)
@pytest.mark.parametrize("S", SCALES)
def test_a_rolling_disk_rolls_at_every_scale(L, S):
    """The float slip is not 0 (rounding, ~1e-16 of its terms L S) but rolling is zero
    slip at every scale: the contact sticks, with Newton-Euler's closed form.  Rolling
    down the incline: m a = m g sin a - F, I alpha = F r, a = r alpha, so F = m g sin a / 3
    (along t, uphill), N = m g cos a (the centre stays on the plane); it sticks while
    F <= mu N, tan a <= 3 mu (mu = 2 here).  With g -> g L S^2 and m = M: N and F times
    M L S^2."""
    M = 2.0**-20
    prob = _disk(L, M, S).problem()
    slip = prob.mechanics["slip"][0]
    assert slip != 0 and abs(slip) < 1e-15 * L * S  # a rounding, not a slip
    assert prob.sticking == (0,)
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count == 1 and sols[0].modes == {"plane": "stick"}
    g = G0 * L * S * S
    assert math.isclose(sols[0].reactions[0], M * g * math.cos(ALPHA), rel_tol=1e-12)
    assert math.isclose(sols[0].tangential_reactions[0], M * g * math.sin(ALPHA) / 3,
                        rel_tol=1e-12)


# -- a uniform ball on an incline in space ---------------------------------------------------------
def _zxz(a, b, c):
    def rz(t):
        return ca.vertcat(ca.horzcat(ca.cos(t), -ca.sin(t), 0),
                          ca.horzcat(ca.sin(t), ca.cos(t), 0), ca.horzcat(0, 0, 1))

    rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(b), -ca.sin(b)),
                    ca.horzcat(0, ca.sin(b), ca.cos(b)))
    return ca.mtimes(rz(a), ca.mtimes(rx, rz(c)))


TILT = 0.35
NORMAL = np.array([math.sin(TILT) * 0.6, math.sin(TILT) * 0.8, math.cos(TILT)])
ANGLES = np.array([0.4, 0.9, -0.6])
OMEGA = np.array([3.0, -7.0, 5.0])  # about every axis, the normal's included
SLIDE = np.array([0.8, -0.6, 0.0])  # an extra velocity (its tangential part slides)


@functools.cache
def _ball_symbols():
    q, qd = ca.SX.sym("q", 6), ca.SX.sym("qd", 6)
    R = _zxz(q[3], q[4], q[5])
    W = ca.mtimes(ca.reshape(ca.jtimes(ca.vec(R), q, qd), 3, 3), R.T)  # [omega]x, world
    w = ca.vertcat(W[2, 1], W[0, 2], W[1, 0])
    E = np.array(ca.Function("E", [q], [ca.jacobian(w, qd)[:, 3:]])(
        np.concatenate([np.zeros(3), ANGLES])))
    return q, qd, R, w, E


def _ball(L, M, S, sliding, mu=0.8):
    """A uniform ball (mass 1, radius 0.12, I = 2 m r^2 / 5) on the fixed plane of unit
    normal NORMAL through its touching point, in ZXZ angles, turning at OMEGA; rolling
    (v_c = r omega x n, its material point at rest) or sliding as well (v_c plus the
    tangential part of SLIDE); scaled by L, M, S."""
    q, qd, R, w, E = _ball_symbols()
    r, m = 0.12 * L, M
    P = ncopt.Parameters({"mu": mu, "g": G0 * L * S * S}, nonnegative=["mu", "g"],
                         loads=["g"])
    vc = 0.12 * np.cross(OMEGA, NORMAL)
    if sliding:
        vc = vc + SLIDE - NORMAL * (NORMAL @ SLIDE)
    qd0 = np.concatenate([vc * (L * S), np.linalg.solve(E, OMEGA) * S])
    contact = ncopt.Contact.at("plane", point=q[:3], normal=tuple(NORMAL), radius=r,
                               rotation=R, mu=P["mu"])
    return ncopt.Scene.from_mechanics(
        name="ball", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * m * ca.dot(qd[:3], qd[:3]) + 0.2 * m * r * r * ca.dot(w, w),
        forces=ca.vertcat(0, 0, -m * P["g"], 0, 0, 0), contacts=[contact],
        state={"q": [0, 0, 0, *ANGLES], "qdot": list(qd0)})


@pytest.mark.parametrize("sliding", [False, True], ids=["rolling", "sliding"])
@pytest.mark.parametrize(("L", "S"), [(SCALES[0], SCALES[0]), (SCALES[0], 1.0), (1.0, 1.0),
                                      (SCALES[2], SCALES[0]), (SCALES[2], SCALES[2])])
def test_a_ball_in_space_keeps_its_mode_at_every_scale(L, S, sliding):
    """In space the slip speed |v_t| is weighed against the lengths of its vector terms
    (the tangent-plane rows B^T Jv times qdot, column by column).  A uniform ball on a
    plane: n . c'' = 0 gives N = m g cos(tilt) whatever the friction (the reaction's
    moment turns the ball, a rounded body has no centripetal term).  Rolling, it sticks
    (the circular cone): c'' + (r^2 / I) F = -g_t gives F = -(2/7) m g_t,
    |F| = (2/7) m g sin(tilt) <= mu N; sliding, F = -mu N u.  The spin does not enter
    (isotropic inertia).  Scaled by L, M, S: N times M L S^2."""
    M = 2.0**-8
    scene = _ball(L, M, S, sliding)
    prob = scene.problem()
    slip = prob.mechanics["slip"][0]
    if sliding:
        assert isinstance(prob, ncopt.ContactProblem) and slip > 0.5 * L * S
    else:
        assert ncopt.as_problem(prob).cone is not None and slip == 0  # decided: at rest
        raw = float(scene.mechanics_function()(scene.parameter_vector({}))[6])
        assert 0 < raw < 1e-14 * L * S  # the float slip speed: a rounding
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count == 1
    assert sols[0].modes == {"plane": "sliding" if sliding else "stick"}
    g = G0 * L * S * S
    assert math.isclose(sols[0].reactions[0], M * g * math.cos(TILT), rel_tol=1e-12)


# -- a robot (URDF): velocities scaled ---------------------------------------------------------
FOOT_A, FOOT_B = np.array([0.12, -0.04, -0.09]), np.array([-0.1, 0.08, 0.05])
N_A, N_B = np.array([0.0, 0.0, 1.0]), np.array([-0.48, 0.6, 0.64])


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _feet(S):
    """tests/data/urdf/round_feet.urdf at the identity orientation: foot_a (radius 0.05)
    rolling on the floor (its material point at rest: ``v_o + omega x a + r n x omega =
    0``), foot_b's centre moving along the plane n_b (``n_b . (v_o + omega x b) = 0``),
    so foot_b slides; a velocity of the 2-dimensional null space of these 4 rows, times
    S, with g -> g S^2 (lengths and masses unchanged)."""
    from pathlib import Path

    rows = np.zeros((4, 6))
    rows[:3, :3], rows[:3, 3:] = np.eye(3), -_skew(FOOT_A) + 0.05 * _skew(N_A)
    rows[3, :3], rows[3, 3:] = N_B, -N_B @ _skew(FOOT_B)
    v = np.linalg.svd(rows)[2][4:].T @ np.array([1.5, -2.0]) * 4
    urdf = Path(__file__).parent / "data" / "urdf" / "round_feet.urdf"
    return ncopt.Scene.from_urdf(
        urdf, contacts=[ncopt.FrameContact("foot_a", normal=tuple(N_A), radius=0.05, mu=1.5),
                        ncopt.FrameContact("foot_b", normal=tuple(N_B), radius=0.03, mu=0.4)],
        q=[0, 0, 0, 0, 0, 0, 1], v=v * S, gravity=G0 * S * S)


def test_a_robot_keeps_its_modes_at_every_speed():
    """round_feet.urdf with foot_a rolling and foot_b sliding, all velocities times S
    and g times S^2 (time scale 1/S): the same contacts at rest (foot_a in the circular
    cone) and the same solutions, reactions times S^2 (module notes with L = M = 1).
    At S = 2^-40 foot_b slides at ~1e-12 m/s: the former absolute rule made it a contact
    at rest."""
    pytest.importorskip("pinocchio")
    base = _feet(1.0).problem()
    assert ncopt.as_problem(base).cone is not None and base.sticking == (0,)
    assert base.mechanics["slip"][1] > 0.1
    ref = ncopt.solve(base)
    assert ref.complete and ref.count >= 1
    for S in (2.0**-40, 2.0**40):
        prob = _feet(S).problem()
        assert prob.sticking == (0,) and prob.mechanics["slip"][1] > 0.1 * S
        sols = ncopt.solve(prob)
        assert sols.complete and sols.count == ref.count
        for a, b in zip(_by_reactions(ref), _by_reactions(sols), strict=True):
            assert a.modes == b.modes
            np.testing.assert_allclose(b.reactions, a.reactions * S * S, rtol=1e-12)


# -- a sweep decides as the scalar path ---------------------------------------------------------
def test_a_sweep_at_a_small_scale_agrees_with_the_scalar_path():
    """The sweep's batch (studies/sweeps/_space.py) decides zero slip by the same rule as
    Scene.problem: at lengths 2^-40 the lobes slide (slips ~1e-12 .. 1e-11) and take the
    batched path, never the per-point one (under the former absolute rule they were
    contacts at rest); the rolling disk at that scale sticks at every point; every
    point's answer is the scalar path's.  (Masses 2^20: inertia 2^-60 beside the mass
    2^21, which the sweep's positive-definiteness check must take as it is.)"""
    from ncopt.studies.sweeps._space import ContactSpace

    L = 2.0**-40
    grid = {"mu_floor": [0.2, 0.7, 1.4, 2.5], "mu_wall": [0.3, 1.2, 2.6]}
    lobes = _lobes(L, 2.0**20, 1.0)
    names = lobes.parameter_set.names
    points = [(a, b) for a in grid["mu_floor"] for b in grid["mu_wall"]]
    P = np.array([[dict(zip(("mu_floor", "mu_wall"), pt, strict=True)).get(
        n, lobes.parameters[n]) for pt in points] for n in names], dtype=float)
    space = ContactSpace(lobes, tuple(grid)).evaluate(P, reduce=False)
    assert not space.sticking.any()
    solved = ncopt.sweep(lobes, grid=grid, what="solve")
    certified = ncopt.sweep(lobes, grid=grid, what="certify")
    for i, a in enumerate(grid["mu_floor"]):
        for j, b in enumerate(grid["mu_wall"]):
            prob = lobes.problem(mu_floor=a, mu_wall=b)
            assert prob.sticking == ()
            sols = ncopt.solve(prob)
            assert solved["count"].values[i, j] == sols.count
            assert certified["is_p"].values[i, j] == float(ncopt.certify(prob).is_p)
    disk = _disk(L, 1.0, 1.0)
    mus = [0.05, 0.2, 1.0]
    space = ContactSpace(disk, ("mu",)).evaluate(
        np.array([[m if n == "mu" else disk.parameters[n] for m in mus]
                  for n in disk.parameter_set.names], dtype=float), reduce=False)
    assert space.sticking.all()
    solved = ncopt.sweep(disk, grid={"mu": mus}, what="solve")
    for i, mu in enumerate(mus):
        assert solved["count"].values[i] == ncopt.solve(disk.problem(mu=mu)).count


@pytest.mark.parametrize("sliding", [False, True], ids=["rolling", "sliding"])
@pytest.mark.parametrize(("L", "S"), [(SCALES[0], SCALES[0]), (1.0, 1.0), (SCALES[2], SCALES[0]),
                                      (SCALES[2], SCALES[2])])
def test_a_sweep_decides_a_ball_in_space_as_the_scalar_path(L, S, sliding):
    """In space the sweep weighs the slip speed against its friction row's terms
    ``|u . Jv_i qdot_i|`` (all it has), Scene.problem against the lengths of the vector
    terms ``|B^T Jv_i qdot_i|``; for the ball (its float slip speed a rounding when it
    rolls) the two decide alike at every scale: rolling goes to the per-point path (a
    circular-cone contact), sliding to the batch."""
    from ncopt.studies.sweeps._space import ContactSpace

    scene = _ball(L, 2.0**-8, S, sliding)
    P = np.array([[scene.parameters[n]] for n in scene.parameter_set.names])
    space = ContactSpace(scene, ("mu",)).evaluate(P, reduce=False)
    assert space.sticking.tolist() == [not sliding]
    assert (ncopt.as_problem(scene.problem()).cone is not None) == (not sliding)


def _cancelling_slider():
    """Unit masses x, y, z, w (T = |qdot|^2 / 2), weight 1 along -z; the floor point
    p = (x + w, y, z), n = (0, 0, 1), mu = 1/2; qdot = (1, eps, 0, -1) at the instant."""
    x, y, z, w, xd, yd, zd, wd = (ca.SX.sym(n) for n in ("x", "y", "z", "w", "xd", "yd",
                                                           "zd", "wd"))
    P = ncopt.Parameters({"mu": 0.5, "eps": 1e-12}, nonnegative=("mu",))
    c = ncopt.Contact.at("floor", point=ca.vertcat(x + w, y, z), normal=(0, 0, 1), mu=P["mu"])
    return ncopt.Scene.from_mechanics(
        name="slider", parameters=P, coordinates=ca.vertcat(x, y, z, w),
        velocities=ca.vertcat(xd, yd, zd, wd),
        kinetic_energy=0.5 * (xd**2 + yd**2 + zd**2 + wd**2), forces=ca.vertcat(0, 0, -1, 0),
        contacts=[c], state={"q": [0, 0, 0, 0], "qdot": [1, P["eps"], 0, -1]})


@pytest.mark.parametrize("eps, at_rest", [(1e-12, True), (1e-6, False)])
def test_a_sweep_weighs_a_3d_slip_against_its_vector_terms(eps, at_rest):
    """The sweep decides a 3D slip by the function Scene.problem uses
    (:func:`ncopt.mechanics.instant.slip_terms`): the lengths of the vector terms.
    The floor point's velocity is v = (xd + wd, yd, 0) = (0, eps, 0), its vector terms
    Jv_i qdot_i = (1, 0), (0, eps), (-1, 0) of lengths 1, eps, 1: a slip eps <= 1e-9
    (2 + eps) is a rounding across the terms' directions, zero, so at eps = 1e-12 the
    contact is at rest -- a circular-cone contact (mu > 0): N = 1, F = 0, qdd = 0,
    "stick".  The friction row's terms u . Jv_i qdot_i (u = (0, 1, 0)) are 0, eps, 0,
    against which the former sweep rule weighed eps and slid (batched as sliding, where
    the per-point answer is a cone contact).  At eps = 1e-6 > 2e-9 both slide: F = -mu N
    along +y, N = 1, ydd = -1/2."""
    from ncopt.studies.sweeps._space import ContactSpace

    scene = _cancelling_slider()
    P = np.array([[eps if n == "eps" else scene.parameters[n]]
                  for n in scene.parameter_set.names])
    space = ContactSpace(scene, ("eps",)).evaluate(P, reduce=False)
    prob = scene.problem(eps=eps)
    assert space.sticking.tolist() == [at_rest]
    assert (ncopt.as_problem(prob).cone is not None) is at_rest
    (s,) = ncopt.solve(prob)
    assert s.modes == {"floor": "stick" if at_rest else "sliding"}
    assert s.reactions.tolist() == [1.0]
    assert s.accelerations.tolist() == [0.0, 0.0 if at_rest else -0.5, 0.0, 0.0]
    assert ncopt.sweep(scene, grid={"eps": [eps]}, what="solve")["count"].values.tolist() \
        == [1.0]
