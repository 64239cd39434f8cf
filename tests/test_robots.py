"""Robots from URDF (Pinocchio), checked against mechanics derived independently.

* a single rigid body: the URDF ``tests/data/urdf/box.urdf``, the same body written as a
  CasADi scene with ``Contact.at`` (Lagrange in Euler angles) and Newton-Euler by hand
  (``tests/rigid_body.py``) give the same G, H, c and the same solutions;
* Painleve's rod as a URDF mechanism (prismatic x, z, revolute y): the closed form of
  the normal acceleration and the paradox threshold (1 + 3cos^2)/(3 sin cos), first at
  mu = 4/3, tan(theta) = 2;
* Solo-12 from the installed example-robot-data package through solve, certify,
  classify, adversary, sweep and analyze;
* every kind of bad input is a SceneError naming the culprit.
"""

from __future__ import annotations

import math
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import rigid_body as rb
from conftest import PROBLEMS, ROOT

import ncopt
from ncopt.mechanics import scene_options

pytest.importorskip("pinocchio")

DATA = Path(__file__).parent / "data" / "urdf"
ROD_URDF = DATA / "painleve_rod.urdf"
SOLO = PROBLEMS / "solo12.py"
FEET = ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")
L, MASS = 0.5, 2.0  # the rod of painleve_rod.urdf: uniform, k^2 = l^2 / 3


def _box(names=("corner_a", "corner_b", "corner_c"), **kw):
    q, v = rb.pinocchio_state(names)
    return ncopt.Scene.from_urdf(
        DATA / rb.URDF, contacts=[ncopt.FrameContact(n, normal=rb.NORMALS[n], mu=rb.MU[n])
                                  for n in names], q=q, v=v, **kw)


def _rod(theta, mu, thetadot=0.0, speed=1.0, **kw):
    """The URDF rod at angle theta, its tip (at +l cos theta from the centre) sliding
    away from the centre (+x) at ``speed``: the leading end.  Rotating by +theta about y
    puts the tip at z = z_centre - l sin(theta); the centre's velocity makes the tip's
    vertical velocity zero."""
    q = [0.0, L * math.sin(theta), theta]
    v = [speed + L * math.sin(theta) * thetadot, L * math.cos(theta) * thetadot, thetadot]
    return ncopt.Scene.from_urdf(ROD_URDF, contacts=[ncopt.FrameContact("tip", mu=mu)], q=q,
                                 v=v, floating_base=False, **kw)


# -- a single rigid body, three ways ----------------------------------------------------
@pytest.mark.parametrize("names", [("corner_a",), ("corner_a", "corner_b"),
                                   ("corner_a", "corner_b", "corner_c")])
def test_urdf_body_equals_the_point_contact_scene_and_newton_euler(names):
    urdf = _box(names).problem()
    scene = rb.box_scene(names).problem()
    G, H, c = rb.newton_euler(names, [rb.MU[n] for n in names])
    for prob in (urdf, scene):
        np.testing.assert_allclose(prob.G, G, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(prob.H, H, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(prob.c, c, rtol=1e-12, atol=1e-13)


def test_urdf_body_has_the_same_solutions_as_the_scene_for_many_frictions():
    names = ("corner_a", "corner_b", "corner_c")
    urdf, scene = _box(names), rb.box_scene(names)
    rng = np.random.default_rng(3)
    counts = set()
    for _ in range(12):
        params = {f"mu_{n}": float(rng.uniform(0, 6)) for n in names}
        a, b = ncopt.solve(urdf.problem(**params)), ncopt.solve(scene.problem(**params))
        assert a.complete and b.complete and a.count == b.count
        counts.add(a.count)
        ra = sorted(tuple(np.round(s.reactions, 9)) for s in a)
        rb_ = sorted(tuple(np.round(s.reactions, 9)) for s in b)
        np.testing.assert_allclose(ra, rb_, atol=1e-8)
    assert len(counts) >= 2  # the draw reaches more than one solution count


def test_urdf_accelerations_solve_the_robot_equations():
    # C vdot + h = Q + J^T N - T^T diag(mu) |N| with Pinocchio's own C, h (via ABA):
    # the generalized acceleration of a solution is forward dynamics under the contact
    # forces, which we recompute with pinocchio.aba and the contact forces as joint torques.
    import pinocchio as pin

    names = ("corner_a", "corner_b")
    prob = _box(names).problem()
    sol = ncopt.solve(prob)[0]
    m = prob.mechanics
    tau = m["J"].T @ sol.reactions - m["T"].T @ (m["D"] @ np.abs(sol.reactions))
    model = pin.buildModelFromUrdf(str(DATA / rb.URDF), pin.JointModelFreeFlyer())
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    vdot = pin.aba(model, model.createData(), m["q"], m["qdot"], tau)
    np.testing.assert_allclose(sol.accelerations, vdot, atol=1e-10)


# -- Painleve's rod as a URDF mechanism ----------------------------------------------------
def test_urdf_rod_normal_acceleration_is_the_closed_form():
    # gdd = (N/m)(1 + 3 cos t (cos t - mu sin t)) - g + l sin(t) tdot^2 for the leading end
    # (Painleve's rod, derived in tests/test_scenes.py and problems/painleve_rod.py).
    for theta, mu, thetadot in ((0.4, 0.3, 0.0), (1.1, 1.5, 2.0), (math.atan(2.0), 4 / 3, -1.0)):
        p = _rod(theta, mu, thetadot).problem()
        a = (1 + 3 * math.cos(theta) * (math.cos(theta) - mu * math.sin(theta))) / MASS
        assert math.isclose((p.G + p.H)[0, 0], a, rel_tol=1e-12, abs_tol=1e-14)
        assert math.isclose(p.G[0, 0], (1 + 3 * math.cos(theta) ** 2) / MASS, rel_tol=1e-12)
        assert math.isclose(p.c[0], -9.81 + L * math.sin(theta) * thetadot**2, rel_tol=1e-12)


def test_urdf_rod_paradox_threshold_first_at_four_thirds():
    theta = math.atan(2.0)
    mu_p = (1 + 3 * math.cos(theta) ** 2) / (3 * math.sin(theta) * math.cos(theta))
    assert math.isclose(mu_p, 4 / 3, rel_tol=1e-14)
    assert ncopt.certify(_rod(theta, 4 / 3 * (1 - 1e-9)).problem()).is_p is True
    assert ncopt.certify(_rod(theta, 4 / 3 * (1 + 1e-9)).problem()).is_p is False
    # below 4/3 no angle is paradoxical; above, angles near tan = 2 are
    for t in np.linspace(0.05, 1.5, 30):
        assert ncopt.certify(_rod(t, 1.33).problem()).is_p is True
    assert ncopt.certify(_rod(math.atan(2.0), 1.34).problem()).is_p is False


def test_urdf_rod_solutions_are_the_closed_form_reactions():
    theta, mu = 1.0, 0.6
    a = (1 + 3 * math.cos(theta) * (math.cos(theta) - mu * math.sin(theta))) / MASS
    sols = ncopt.solve(_rod(theta, mu).problem())
    assert sols.count == 1 and math.isclose(sols[0].reactions[0], 9.81 / a, rel_tol=1e-12)
    # a spinning, paradoxical rod: c > 0 and a < 0, so N = 0 or N = -c / a
    theta, mu, thetadot = 1.1, 2.0, 6.0
    a = (1 + 3 * math.cos(theta) * (math.cos(theta) - mu * math.sin(theta))) / MASS
    c = -9.81 + L * math.sin(theta) * thetadot**2
    sols = ncopt.solve(_rod(theta, mu, thetadot).problem())
    assert a < 0 < c and sols.count == 2
    np.testing.assert_allclose(sorted(s.reactions[0] for s in sols), [0.0, -c / a], atol=1e-9)


def test_joint_torques_are_load_parameters():
    scene = _rod(1.0, 0.5, torques={"theta": 0.0, "x": 0.0})
    assert set(scene.parameter_set.loads) == {"g", "tau_theta", "tau_x"}
    prob = scene.problem()
    q0, D = prob.load_family(("tau_theta", "tau_x"))
    m = prob.mechanics
    # a unit torque on joint theta (index 2) moves gdd by J C^-1 e_2 (x: index 0)
    for col, idx in ((0, 2), (1, 0)):
        e = np.zeros(3)
        e[idx] = 1.0
        assert math.isclose(D[0, col], (m["J"] @ np.linalg.solve(m["C"], e))[0], rel_tol=1e-12)
    # ... and the problem at tau_theta = 1 is the problem whose c moved by that much
    moved = scene.problem(tau_theta=1.0)
    assert math.isclose(moved.c[0] - prob.c[0], D[0, 0], rel_tol=1e-12)


def test_urdf_contact_space_is_affine_in_friction_and_loads():
    # The sweep's fast path needs G, H, c affine in mu_<frame>, g and the torques: their
    # Jacobian with respect to all parameters is then a constant.  Checked symbolically,
    # and on the problems themselves: at the midpoint, H and c are the means.
    import casadi as ca

    scene = _rod(1.0, 0.5, torques=["theta"])
    fn = scene.contact_space_function()
    p = ca.SX.sym("p", len(scene.parameters))
    out = ca.vertcat(*[ca.vec(m) for m in fn(p)])
    assert not ca.depends_on(ca.jacobian(out, p), p)
    a, b = scene.problem(mu_tip=0.2, g=1.0), scene.problem(mu_tip=0.7, g=5.0)
    mid = scene.problem(mu_tip=0.45, g=3.0)
    np.testing.assert_allclose(mid.H, (a.H + b.H) / 2, rtol=1e-14)
    np.testing.assert_allclose(mid.c, (a.c + b.c) / 2, rtol=1e-14)


def test_urdf_scene_rebuilds_from_its_source():
    scene = _box(("corner_a", "corner_b"))
    path, options = scene.source
    again = ncopt.load_scene(path, **options)
    a, b = scene.problem(mu_corner_a=1.3), again.problem(mu_corner_a=1.3)
    np.testing.assert_array_equal(a.G, b.G)
    np.testing.assert_array_equal(a.H, b.H)
    assert again.source == scene.source


@pytest.mark.slow
def test_urdf_sweep_in_worker_processes_equals_the_serial_sweep():
    scene = _box(("corner_a", "corner_b"))
    grid = {"mu_corner_a": np.linspace(0, 4, 6), "mu_corner_b": np.linspace(0, 4, 5)}
    serial = ncopt.sweep(scene, grid=grid, what="certify")
    with ProcessPoolExecutor(max_workers=1) as ex:
        parallel = ncopt.sweep(scene, grid=grid, what="certify", executor=ex, chunk_size=10)
    np.testing.assert_array_equal(serial["is_p"].values, parallel["is_p"].values)


# -- Solo-12 ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def solo():
    return ncopt.load_scene(SOLO)


def test_solo12_stands_with_its_feet_on_one_floor_and_slides(solo):
    import pinocchio as pin

    prob = solo.problem()
    m = prob.mechanics
    assert set(solo.parameters) == {*(f"mu_{f}" for f in FEET), "g"}
    assert m["C"].shape == (18, 18) and prob.k == 4
    model = pin.buildModelFromUrdf(str(_solo_urdf()), pin.JointModelFreeFlyer())
    data = model.createData()
    pin.framesForwardKinematics(model, data, m["q"])
    heights = [data.oMf[model.getFrameId(f)].translation[2] for f in FEET]
    assert max(heights) - min(heights) < 1e-12
    # every foot slides horizontally, not all in one direction (the base turns as it
    # glides), and the slip is the foot's speed
    pin.forwardKinematics(model, data, m["q"], m["qdot"])
    vel = np.array([pin.getFrameVelocity(model, data, model.getFrameId(f),
                                         pin.LOCAL_WORLD_ALIGNED).linear for f in FEET])
    np.testing.assert_allclose(vel[:, 2], 0.0, atol=1e-15)
    np.testing.assert_allclose(m["slip"], np.linalg.norm(vel, axis=1), rtol=1e-12)
    t = vel / np.linalg.norm(vel, axis=1)[:, None]
    assert np.all(m["slip"] > 0.05) and max(np.linalg.norm(t[i] - t[j]) for i in range(4)
                                            for j in range(i)) > 0.3
    # gravity only, no torques, light legs: the feet press on the floor and slip
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count == 1 and np.all(sols[0].reactions > 0)
    # Newton for the whole robot: the normal forces sum to M (g + a_z) and the friction
    # forces -mu N t_j to M a_xy, with a the centre of mass's acceleration, which
    # Pinocchio computes from the solution's generalized acceleration
    N = sols[0].reactions
    total_mass = sum(model.inertias[i].mass for i in range(model.njoints))
    pin.centerOfMass(model, data, m["q"], m["qdot"], sols[0].accelerations)
    a_com = data.acom[0]
    assert math.isclose(N.sum(), total_mass * (9.81 + a_com[2]), rel_tol=1e-9)
    friction = -(m["mu"] * N) @ t
    np.testing.assert_allclose(friction[:2], total_mass * a_com[:2], rtol=1e-9)


def _solo_module():
    import importlib.util

    spec = importlib.util.spec_from_file_location("solo12_scene", SOLO)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _solo_urdf():
    return _solo_module()._installed("robots/solo12.urdf")


def test_solo12_foot_radius_is_measured_from_the_foot_mesh():
    import pinocchio as pin

    mod = _solo_module()
    assert scene_options(SOLO)["foot_radius"] == mod.FOOT_RADIUS == 0.016
    assert abs(mod.foot_radius_from_mesh() - mod.FOOT_RADIUS) < 1e-8  # float32 vertices
    v = mod.foot_mesh_vertices()
    np.testing.assert_allclose(v.max(axis=0) + v.min(axis=0), 0.0, atol=1e-9)  # centred
    # in the standing pose the mesh's lowest vertex is within 1.1 mm of the sphere's
    # bottom, r straight below the frame, and at most 0.2 mm deeper (the docstring's claim)
    model = pin.buildModelFromUrdf(str(_solo_urdf()), pin.JointModelFreeFlyer())
    data = model.createData()
    pin.framesForwardKinematics(model, data, ncopt.load_scene(SOLO).problem().mechanics["q"])
    for f in FEET:
        w = v @ data.oMf[model.getFrameId(f)].rotation.T
        lowest = w[np.argmin(w[:, 2])]
        assert np.linalg.norm(lowest - [0.0, 0.0, -mod.FOOT_RADIUS]) < 1.1e-3
        assert -mod.FOOT_RADIUS - 2e-4 < lowest[2] < -mod.FOOT_RADIUS


def test_solo12_round_feet_against_an_independent_pinocchio_construction(solo):
    # Built here from Pinocchio directly: a frame added at the bottom of each foot, fixed
    # to it (its material point), gives the friction rows u^T J_bottom; the gap rows
    # and J'v are the centre's (n . p_centre - r is the gap of a sphere); h and the
    # gravity from rnea.  G = J C^-1 J^T, H = -J C^-1 T^T diag(mu), c = J C^-1 (Q - h)
    # + J'v.  The feet turn about the vertical only (omega along n), so the wheel-shaped
    # mesh and the sphere have the same gap acceleration (problems/solo12.py).
    import pinocchio as pin

    r = _solo_module().FOOT_RADIUS
    prob = solo.problem()
    q, v, mu = prob.mechanics["q"], prob.mechanics["qdot"], prob.mechanics["mu"]
    model = pin.buildModelFromUrdf(str(_solo_urdf()), pin.JointModelFreeFlyer())
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    for f in FEET:
        fid = model.getFrameId(f)
        frame = model.frames[fid]
        down = pin.SE3(np.eye(3), data.oMf[fid].rotation.T @ np.array([0.0, 0.0, -r]))
        model.addFrame(pin.Frame(f + "_BOTTOM", frame.parentJoint, fid,
                                 frame.placement * down, pin.FrameType.OP_FRAME))
    data = model.createData()
    centre = [model.getFrameId(f) for f in FEET]
    bottom = [model.getFrameId(f + "_BOTTOM") for f in FEET]
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    heights = [data.oMf[b].translation[2] for b in bottom]
    assert max(heights) - min(heights) < 1e-12
    assert all(math.isclose(data.oMf[c].translation[2] - h, r, rel_tol=1e-12)
               for c, h in zip(centre, heights, strict=True))
    n = np.array([0.0, 0.0, 1.0])

    def jac(f):
        return pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)

    J = np.array([n @ jac(c)[:3] for c in centre])
    T = []
    for b in bottom:
        vb = jac(b)[:3] @ v
        u = (vb - n * (n @ vb)) / np.linalg.norm(vb - n * (n @ vb))
        T.append(u @ jac(b)[:3])
    T = np.array(T)
    omegas = [jac(c)[3:] @ v for c in centre]
    np.testing.assert_allclose(np.array(omegas)[:, :2], 0.0, atol=1e-14)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    jd = np.array([n @ pin.getFrameClassicalAcceleration(
        model, data, c, pin.LOCAL_WORLD_ALIGNED).linear for c in centre])
    C = pin.crba(model, data, q)
    C = np.triu(C) + np.triu(C, 1).T
    model.gravity.linear = np.zeros(3)
    h = pin.rnea(model, data, q, v, np.zeros(model.nv))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    Q = -pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv))
    CiJ = np.linalg.solve(C, J.T)
    np.testing.assert_allclose(prob.G, J @ CiJ, rtol=1e-10)
    np.testing.assert_allclose(prob.H, -J @ np.linalg.solve(C, T.T) * mu, rtol=1e-10,
                               atol=1e-10)
    np.testing.assert_allclose(prob.c, CiJ.T @ (Q - h) + jd, rtol=1e-10)
    # friction acts 16 mm lower than at the centres: H is not that of foot_radius=0
    old = ncopt.load_scene(SOLO, foot_radius=0).problem()
    np.testing.assert_allclose(old.G, prob.G, rtol=1e-14)
    assert np.all(np.abs(np.diag(prob.H) - np.diag(old.H)) > 0.1 * np.abs(np.diag(old.H)))


@pytest.mark.parametrize("foot_radius, threshold", [(None, 1.5538), (0.0, 1.8296)])
def test_solo12_readme_threshold_for_one_mu(foot_radius, threshold):
    # The guide's figures (examples/solo12_friction_regions.py, 4 decimals) on both sides,
    # round feet and the contacts at the centres (the figure before issue 17).  P needs
    # every 1 x 1 minor G_jj + mu H1_jj > 0, so it is at most min_j G_jj / -H1_jj; the
    # feet are nearly decoupled, so it is within half a percent of that bound.
    scene = ncopt.load_scene(SOLO, **({} if foot_radius is None else
                                      {"foot_radius": foot_radius}))
    for mu, paradox_free in ((threshold - 1e-4, True), (threshold + 1e-4, False)):
        cert = ncopt.certify(scene.problem(**{f"mu_{f}": mu for f in FEET}))
        assert cert.is_p is paradox_free
    p1 = scene.problem(**{f"mu_{f}": 1.0 for f in FEET})
    bound = min(p1.G[j, j] / -p1.H[j, j] for j in range(4) if p1.H[j, j] < 0)
    assert 0.995 * bound <= threshold <= bound + 5e-5  # the figure has 4 decimals


def test_solo12_certificate_on_both_sides(solo):
    low = solo.problem(**{f"mu_{f}": 0.5 for f in FEET})
    high = solo.problem(**{f"mu_{f}": 3.0 for f in FEET})
    cert = ncopt.certify(low)
    assert cert.is_p is True and cert.verify()
    bad = ncopt.certify(high)
    assert bad.is_p is False and bad.verify() and bad.witness is not None
    assert ncopt.classify(low).kind == "regular" and ncopt.classify(low).counts == (1,)


@pytest.mark.slow
def test_solo12_through_classify_and_adversary(solo):
    high = solo.problem(**{f"mu_{f}": 3.0 for f in FEET})
    sing = ncopt.classify(high)
    assert sing.kind == "singular" and 0 in sing.counts and 1 not in sing.counts
    adv = ncopt.adversarial_loads(high, vary=("g",))
    assert adv.no_solution is not None and adv.no_solution.certificate.verify()


def test_solo12_sweep_equals_the_per_point_certificate(solo):
    mu = np.array([0.0, 1.0, 1.8, 1.9, 2.5, 3.5])
    ds = ncopt.sweep(solo, grid={"mu_FL_FOOT": mu, "mu_FR_FOOT": mu}, what="certify")
    for i, a in enumerate(mu):
        for j, b in enumerate(mu):
            ref = ncopt.certify(solo.problem(mu_FL_FOOT=a, mu_FR_FOOT=b)).is_p
            assert ds["is_p"].values[i, j] == float(ref), (a, b)
    assert 0.0 in ds["is_p"].values and 1.0 in ds["is_p"].values


@pytest.mark.slow
def test_solo12_analyze_runs_from_the_command_line(tmp_path):
    r = subprocess.run([sys.executable, "-m", "ncopt.cli", "analyze", str(SOLO), "--set",
                        "mu_FR_FOOT=3", "--grid", "mu_FL_FOOT=0:4:5", "--grid",
                        "mu_FR_FOOT=0:4:5", "--out", str(tmp_path)],
                       capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "report.json").is_file() and (tmp_path / "regions.png").is_file()


@pytest.mark.slow
def test_solo12_example_writes_its_region_map(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "solo12_friction_regions.py"),
                        "--out", str(tmp_path), "--n", "9", "--directions", "2"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "solo12_regions.png").stat().st_size > 10_000
    # Straight forward glide: P needs every 1 x 1 minor G_jj + mu H1_jj > 0 (H1: H at
    # mu = 1), so the threshold is at most min_j G_jj / -H1_jj; the feet are nearly
    # decoupled (|G_ij| << G_jj), so it is within a percent of that bound.
    line = r.stdout.split("straight glide at    0.0 deg: paradox-free for mu < ")[1]
    found = float(line.split()[0])
    p1 = ncopt.load_scene(SOLO, vx=1.0, vy=0.0, yaw_rate=0.0).problem(
        **{f"mu_{f}": 1.0 for f in FEET})
    d = np.diag(p1.H)
    bound = min(p1.G[j, j] / -d[j] for j in range(4) if d[j] < 0)
    assert 0.99 * bound <= found <= bound
    assert "the region is that rectangle: True" in r.stdout


# -- bad input -----------------------------------------------------------------------------
def test_unknown_frame_is_named_with_suggestions():
    with pytest.raises(ncopt.SceneError, match=r"contact 'corner_d': robot 'box' has no frame "
                                               r"named 'corner_d'; did you mean .*'corner_a'"):
        _box_with([ncopt.FrameContact("corner_d")])


def _box_with(contacts, q=None, v=None, path=DATA / rb.URDF, **kw):
    q0, v0 = rb.pinocchio_state(("corner_a",))
    return ncopt.Scene.from_urdf(path, contacts=contacts, q=q0 if q is None else q,
                                 v=v0 if v is None else v, **kw)


@pytest.mark.parametrize("normal, message", [((0, 0, 0), "the normal is zero"),
                                             ((0, 0, 2), "has length 2, not 1"),
                                             ((0, 1), "must have 3 entries")])
def test_bad_frame_normals(normal, message):
    with pytest.raises(ncopt.SceneError, match=rf"contact 'corner_a'.*{message}"):
        ncopt.FrameContact("corner_a", normal=normal)


def test_bad_frame_contact_fields():
    with pytest.raises(ncopt.SceneError, match="mu must be non-negative"):
        ncopt.FrameContact("foot", mu=-1)
    with pytest.raises(ncopt.SceneError, match="kind must be"):
        ncopt.FrameContact("foot", kind="sticky")
    with pytest.raises(ncopt.SceneError, match="non-empty list of ncopt.FrameContact"):
        _box_with([])
    with pytest.raises(ncopt.SceneError, match="frames must be distinct"):
        _box_with([ncopt.FrameContact("corner_a"), ncopt.FrameContact("corner_a")])


def test_separating_and_penetrating_frames_are_refused():
    q, v = rb.pinocchio_state(("corner_a",))
    up = v.copy()
    up[:3] += np.array(_world_to_base(q, [0, 0, 0.2]))
    with pytest.raises(ncopt.SceneError, match=r"contact 'corner_a': the frame is separating "
                                               r"from its surface .*n \. dp/dt = 0\.2"):
        _box_with([ncopt.FrameContact("corner_a")], q=q, v=up)
    down = v.copy()
    down[:3] -= np.array(_world_to_base(q, [0, 0, 0.2]))
    with pytest.raises(ncopt.SceneError, match="moving into its surface"):
        _box_with([ncopt.FrameContact("corner_a")], q=q, v=down)


def _world_to_base(q, vec):
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(q[3:7]).as_matrix().T @ np.asarray(vec, dtype=float)


def test_feet_that_do_not_slide_use_the_circular_cone():
    q, _ = rb.pinocchio_state(("corner_a",))
    scene = _box_with([ncopt.FrameContact("corner_a", mu=0.5)], q=q, v=np.zeros(6))
    prob = scene.problem()
    assert ncopt.as_problem(prob).cone is prob and prob.sticking == (0,)
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count >= 1 and sols.residual < 1e-9
    # frictionless at rest: no direction needed, the paper's form
    scene = _box_with([ncopt.FrameContact("corner_a", mu=0.0)], q=q, v=np.zeros(6))
    assert ncopt.solve(scene.problem()).count == 1
    assert ncopt.as_problem(scene.problem(mu_corner_a=0.3)).cone is not None


def test_singular_mass_matrix_is_named():
    with pytest.raises(ncopt.SceneError, match=r"mass matrix of robot 'massless' is singular.*"
                                               r"'hinge' moves no mass"):
        ncopt.Scene.from_urdf(DATA / "massless.urdf", contacts=[ncopt.FrameContact("tip")],
                              q=[0.3], v=[1.0], floating_base=False)


def test_urdf_files_that_do_not_parse_or_exist():
    with pytest.raises(ncopt.SceneError, match=r"broken\.urdf' does not parse"):
        _box_with([ncopt.FrameContact("base")], path=DATA / "broken.urdf")
    with pytest.raises(ncopt.SceneError, match=r"nothing\.urdf' does not exist"):
        _box_with([ncopt.FrameContact("base")], path=DATA / "nothing.urdf")


def test_bad_configurations():
    q, v = rb.pinocchio_state(("corner_a",))
    with pytest.raises(ncopt.SceneError, match="q must have 7 entries"):
        _box_with([ncopt.FrameContact("corner_a")], q=q[:6])
    with pytest.raises(ncopt.SceneError, match="v must have 6 entries"):
        _box_with([ncopt.FrameContact("corner_a")], v=np.zeros(7))
    bad = q.copy()
    bad[3:7] *= 2
    with pytest.raises(ncopt.SceneError, match=r"unit quaternion \(x, y, z, w\)"):
        _box_with([ncopt.FrameContact("corner_a")], q=bad)
    with pytest.raises(ncopt.SceneError, match="floating_base must be True or False"):
        _box_with([ncopt.FrameContact("corner_a")], floating_base="yes")
    with pytest.raises(ncopt.SceneError, match="torques names joint 'elbow'"):
        _rod(1.0, 0.5, torques=["elbow"])
    with pytest.raises(ncopt.SceneError, match="only one-degree-of-freedom joints"):
        _box_with([ncopt.FrameContact("corner_a")], torques=["root_joint"])


def test_missing_pinocchio_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "pinocchio", None)  # import pinocchio -> ImportError
    with pytest.raises(ncopt.SceneError, match=r'pip install -e "\.\[robots\]"'):
        _rod(1.0, 0.5)
