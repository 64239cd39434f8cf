"""3D scenes at rest with the circular Coulomb cone (issue 21): closed forms through scenes.

Every scene here is built with :meth:`ncopt.Contact.at` (or from a URDF) and solved with
``ncopt.solve``; the expected values are derived in each test's docstring from Newton's
(and Euler's) equations, independently of ncopt's reduction.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

import ncopt


def _particle(alpha=0.3, mu=0.5, F=0.2, m=2.0, g=9.81):
    """A particle of mass m at rest on a plane with normal n = (-sin a, 0, cos a) (rising
    along +x), gravity -g e_z, a sideways push F along +y."""
    P = ncopt.Parameters({"m": m, "g": g, "mu": mu, "F": F, "alpha": alpha},
                         loads=("F", "g"), positive=("m",))
    q = ca.SX.sym("q", 3)
    qd = ca.SX.sym("qd", 3)
    n = ca.vertcat(-ca.sin(P["alpha"]), 0, ca.cos(P["alpha"]))
    return ncopt.Scene.from_mechanics(
        name="particle", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * P["m"] * ca.dot(qd, qd),
        forces=ca.vertcat(0, P["F"], -P["m"] * P["g"]),
        contacts=[ncopt.Contact.at("plane", point=q, normal=n, mu=P["mu"])],
        state={"q": [0, 0, 0], "qdot": [0, 0, 0]})


@pytest.mark.parametrize("F", [0.5, 2.0, 4.0, -6.0])
def test_particle_at_rest_on_an_incline_pushed_sideways(F):
    """N = m g cos a; the applied tangential force is f = (-m g sin a) u + F e_y with u =
    (cos a, 0, sin a) up the slope.  It stays (a = 0, T = -f) iff |f| <= mu N; otherwise it
    slips along f: d = f/|f|, T = -mu N d, m a_t = (|f| - mu N) d."""
    m, g, alpha, mu = 2.0, 9.81, 0.3, 0.5
    prob = _particle(alpha, mu, F, m, g).problem()
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count == 1 and sols.status is ncopt.Status.SOLVED
    s = sols[0]
    N = m * g * math.cos(alpha)
    u = np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    f = -m * g * math.sin(alpha) * u + F * np.array([0.0, 1.0, 0.0])
    assert math.isclose(s.reactions[0], N, rel_tol=1e-12)
    if np.linalg.norm(f) <= mu * N:
        assert s.modes == {"plane": "stick"}
        np.testing.assert_allclose(s.accelerations, 0.0, atol=1e-12)
        np.testing.assert_allclose(s.friction["plane"], -f, atol=1e-12)
    else:
        d = f / np.linalg.norm(f)
        assert s.modes == {"plane": "slip"}
        np.testing.assert_allclose(s.slip_directions["plane"], d, atol=1e-12)
        np.testing.assert_allclose(s.accelerations, (np.linalg.norm(f) - mu * N) / m * d,
                                   atol=1e-12)
        np.testing.assert_allclose(s.friction["plane"], -mu * N * d, atol=1e-12)
    assert sols.residual < 1e-12


def test_a_friction_law_at_a_3d_contact_at_rest_is_refused_by_name():
    """The circular cone takes one coefficient: with the law below (slope 2 up to N = 1,
    then 0.5) the particle's N = m g cos a = 18.7 has coefficient (2 + 0.5 (N - 1))/N =
    0.58, so using the first slope (2) would let a push of |f| = 12 > 0.58 N = 10.9 stick.
    ncopt refuses the scene rather than answer for another law."""
    P = ncopt.Parameters({"m": 2.0, "g": 9.81, "F": 12.0, "alpha": 0.0}, loads=("F", "g"),
                         positive=("m",))
    q, qd = ca.SX.sym("q", 3), ca.SX.sym("qd", 3)
    law = ncopt.FrictionLaw.piecewise_linear(normal=(1.0,), slope=(2.0, 0.5))
    scene = ncopt.Scene.from_mechanics(
        name="particle", parameters=P, coordinates=q, velocities=qd,
        kinetic_energy=0.5 * P["m"] * ca.dot(qd, qd),
        forces=ca.vertcat(0, P["F"], -P["m"] * P["g"]),
        contacts=[ncopt.Contact.at("plane", point=q, normal=(0, 0, 1), mu=law)],
        state={"q": [0, 0, 0], "qdot": [0, 0, 0]})
    with pytest.raises(ncopt.SceneError, match=r"contact 'plane': a friction law with "
                                               r"breakpoints .* 3D contacts at rest"):
        scene.problem()


def test_particle_pyramid_agrees_in_the_limit():
    """The inscribed pyramid with d edges has inradius mu N cos(pi/d): far inside the cone
    (F = 2.5: |f| = 6.31 < mu N cos(pi/8) = 8.66) both stay; beyond it (F = 10: |f| =
    11.56 > mu N = 9.37) both slip, and the pyramid's slip direction tends to the circular
    one as d grows (its friction lies on the polygon, within pi/d of -d's direction)."""
    scene = _particle()
    prob = scene.problem(F=10.0)
    exact = ncopt.solve(prob)[0].slip_directions["plane"]
    errors = []
    for d in (4, 8, 32):
        sols = ncopt.solve(prob, friction="pyramid", edges=d, time_limit=60)
        assert sols.complete and sols.count == 1
        errors.append(float(np.linalg.norm(sols[0].slip_directions["plane"] - exact)))
    assert errors[-1] < 2 * math.pi / 32 and errors[1] < 2 * math.pi / 8 and errors[-1] <= errors[0]
    assert ncopt.solve(scene.problem(F=2.5), friction="pyramid", edges=8,
                       method="enumerate")[0].modes == {"plane": "stick"}


def _rigid(q, qd, M, Ib):
    """Kinetic energy of a rigid body (centre q[:3], ZYX Euler angles q[3:], body inertia
    Ib about the centre) and the map body point -> world point."""
    yaw, pitch, roll = q[3], q[4], q[5]
    cz, sz, cy, sy, cx, sx = (ca.cos(yaw), ca.sin(yaw), ca.cos(pitch), ca.sin(pitch),
                              ca.cos(roll), ca.sin(roll))
    Rz = ca.vertcat(ca.horzcat(cz, -sz, 0), ca.horzcat(sz, cz, 0), ca.horzcat(0, 0, 1))
    Ry = ca.vertcat(ca.horzcat(cy, 0, sy), ca.horzcat(0, 1, 0), ca.horzcat(-sy, 0, cy))
    Rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, cx, -sx), ca.horzcat(0, sx, cx))
    R = ca.mtimes(Rz, ca.mtimes(Ry, Rx))
    Rdot = ca.reshape(ca.jtimes(ca.vec(R), q, qd), 3, 3)
    Wb = ca.mtimes(R.T, Rdot)
    wb = ca.vertcat(Wb[2, 1], Wb[0, 2], Wb[1, 0])
    T = 0.5 * M * ca.dot(qd[:3], qd[:3]) + 0.5 * ca.mtimes(wb.T, ca.mtimes(Ib, wb))

    def world(pt):
        return q[:3] + ca.mtimes(R, ca.vertcat(*pt))

    return T, world


def _box(a=0.5, b=0.3, c=0.25, m=1.0, g=1.0, mu=0.3, P=0.2, hp=0.1):
    """A uniform box 2a x 2b x 2c (I = m/3 diag(b^2 + c^2, a^2 + c^2, a^2 + b^2)) at rest on
    its four bottom corners (+-a, +-b, -c) on the floor z = 0, pushed along +x at the body
    point (-a, 0, hp - c) (its back face, at the height hp), gravity -g e_z; coordinates
    (x, y, z) of the centre and ZYX Euler angles (identity at the instant)."""
    par = ncopt.Parameters({"a": a, "b": b, "c": c, "m": m, "g": g, "mu": mu, "P": P,
                            "hp": hp}, loads=("P", "g"), positive=("a", "b", "c", "m"))
    q = ca.SX.sym("q", 6)
    qd = ca.SX.sym("qd", 6)
    A, B, C, M = par["a"], par["b"], par["c"], par["m"]
    Ib = ca.diag(ca.vertcat(B**2 + C**2, A**2 + C**2, A**2 + B**2)) * M / 3
    T, world = _rigid(q, qd, M, Ib)

    push = world((-A, 0, par["hp"] - C))
    Q = ca.mtimes(ca.jacobian(push, q).T, ca.vertcat(par["P"], 0, 0))
    Q = Q + ca.vertcat(0, 0, -M * par["g"], 0, 0, 0)
    corners = [ncopt.Contact.at(f"c{sxn}{syn}", point=world((sxv * A, syv * B, -C)),
                                normal=(0, 0, 1), mu=par["mu"])
               for sxn, sxv in (("f", 1), ("b", -1)) for syn, syv in (("l", 1), ("r", -1))]
    return ncopt.Scene.from_mechanics(
        name="box4", parameters=par, coordinates=q, velocities=qd, kinetic_energy=T,
        forces=Q, contacts=corners, state={"q": [0, 0, c, 0, 0, 0], "qdot": [0] * 6})


BOX = dict(a=0.5, b=0.3, c=0.25, m=1.0, g=1.0)


@pytest.mark.slow
def test_box_on_four_corners_stays_a_continuum_of_reactions_with_unique_accelerations():
    """P <= mu m g and P hp <= m g a: it stays.  Moments about the front edge give the
    back pair N_b = (m g a - P hp) / (2 a) and the front pair m g - N_b; the split between
    left and right corners, and the friction's split, are not determined (12 reactions, 6
    equations): a continuum of reactions with a = 0 unique.  (It also stays on three
    corners, a back one unloaded: the same accelerations.)"""
    prob = _box(mu=0.3, P=0.2, hp=0.1).problem()
    sols = ncopt.solve(prob, time_limit=60, max_slipping=1)
    assert sols.count == math.inf and sols.status is ncopt.Status.CONTINUUM
    assert sols.unique["accelerations"] is True and sols.unique["reactions"] is False
    stays = [p for p in sols.pieces if set(p.modes.values()) == {"stick"}]
    assert len(stays) == 1 and stays[0].kind == "affine" and stays[0].dimension >= 1
    s = stays[0].point
    np.testing.assert_allclose(s.accelerations, 0.0, atol=1e-12)
    Nb = (1.0 * 0.5 - 0.2 * 0.1) / (2 * 0.5)
    assert math.isclose(s.reactions[2] + s.reactions[3], Nb, rel_tol=1e-9)
    assert math.isclose(sum(s.reactions), 1.0, rel_tol=1e-12)


@pytest.mark.slow
def test_box_on_four_corners_tips_about_its_front_edge():
    """P hp > m g a with mu large: the back corners open, the front ones stick and the box
    turns about the front edge, I_edge alpha = P hp - m g a with I_edge = I_yy + m (a^2 +
    c^2) = 4/3 m (a^2 + c^2); pitch acceleration (about +y, the box leans forward: the
    pitch angle's second derivative): a push along +x above the floor turns the box
    about +y (Ry lifts the back, x = -a, by a sin(pitch)), so qdd_pitch = +alpha; the
    centre's acceleration is alpha e_y x (centre - edge point) = alpha e_y x (-a, 0, c)
    = alpha (c, 0, a)."""
    a, c, m, g, P, hp = 0.5, 0.25, 1.0, 1.0, 2.0, 0.4
    prob = _box(mu=2.0, P=P, hp=hp).problem()
    sols = ncopt.solve(prob, time_limit=60, max_slipping=1)
    alpha = (P * hp - m * g * a) / (4 / 3 * m * (a**2 + c**2))
    tips = [p for p in sols.pieces
            if p.modes == {"cfl": "stick", "cfr": "stick", "cbl": "open", "cbr": "open"}]
    assert len(tips) == 1 and tips[0].unique["accelerations"]
    qdd = tips[0].point.accelerations
    np.testing.assert_allclose(qdd[4], alpha, rtol=1e-9)
    np.testing.assert_allclose(qdd[:3], alpha * np.array([c, 0.0, a]), rtol=1e-9, atol=1e-12)


@pytest.mark.slow
def test_box_on_four_corners_slides():
    """P > mu m g with a low push ((hp - c) P + c mu m g <= a m g: moments about the
    centre keep every corner loaded): all four slip along +x, a = (P - mu m g) / m, the
    normal reactions split between left and right undetermined (a continuum) with the
    accelerations unique.  Four contacts slip: beyond max_slipping, so searched and
    verified, and the list is not proven complete."""
    prob = _box(mu=0.3, P=0.5, hp=0.1).problem()
    sols = ncopt.solve(prob, time_limit=60, max_slipping=1)
    slides = [p for p in sols.pieces if set(p.modes.values()) == {"slip"}]
    assert len(slides) == 1 and slides[0].unique["accelerations"]
    s = slides[0].point
    np.testing.assert_allclose(s.accelerations, [0.5 - 0.3, 0, 0, 0, 0, 0], atol=1e-12)
    for d in s.slip_directions.values():
        np.testing.assert_allclose(d, [1.0, 0.0, 0.0], atol=1e-12)
    assert not sols.complete and any("max_slipping" in r for r in sols.info["reasons"])


def _solo_holding_torques(scene):
    """Torques that hold Solo-12 at rest with the four feet sticking: reactions r = (N,
    T) balancing the base's Newton-Euler rows (r0 = equal vertical loads, corrected by the
    least-norm solution of A r = -Q_base, A = the base rows of Jf^T), and the joint torques
    tau = -(Q_g + Jf^T r)_joints.  Then C qdd = Q + Jf^T r = 0 at these reactions: the feet
    stick with reactions r and qdd = 0 (W = Jf C^-1 Jf^T is nonsingular: r is the only
    reaction of the all-stick mode)."""
    m = scene.problem().mechanics
    Jf = np.vstack([m["J"], m["plane"]])
    Qg = m["Q"]
    r0 = np.zeros(12)
    r0[:4] = -Qg[2] / 4
    A = Jf.T[:6]
    r = r0 + np.linalg.pinv(A) @ (-Qg[:6] - A @ r0)
    full = Qg + Jf.T @ r
    prob = scene.problem()
    taus = {}
    for name, dQ in prob.load_forces.items():
        if name.startswith("tau_"):
            taus[name] = -full[int(np.argmax(np.abs(dQ)))]
    return r, taus


def solo_at_rest():
    """Solo-12 standing still with joint torques as loads (skips without Pinocchio or its
    model)."""
    pytest.importorskip("pinocchio")
    import importlib.util
    from pathlib import Path

    path = Path(__file__).parent.parent / "problems" / "solo12.py"
    spec = importlib.util.spec_from_file_location("solo12_at_rest", path)
    solo = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(solo)
    try:
        return solo.scene(vx=0.0, vy=0.0, yaw_rate=0.0, torques=True)
    except ncopt.SceneError as exc:
        pytest.skip(str(exc))


@pytest.mark.slow
def test_solo12_at_rest_all_feet_stick_under_gravity_and_holding_torques():
    scene = solo_at_rest()
    r, taus = _solo_holding_torques(scene)
    prob = scene.problem(**taus)
    assert prob.sticking == (0, 1, 2, 3)
    # (the time limits are caps, generous: this tests answers, not speed -- the limp
    # solve took 16 s against a 10 s limit on a machine loaded 4x)
    sols = ncopt.solve(prob, time_limit=60)
    stays = [s for s in sols if set(s.modes.values()) == {"stick"}]
    assert len(stays) == 1
    s = stays[0]
    np.testing.assert_allclose(s.reactions, r[:4], rtol=1e-9)
    np.testing.assert_allclose(s.accelerations, 0.0, atol=1e-9)
    # the all-stick combination is visited first, and the uniqueness proof (W does not
    # depend on the torques: the proof certify gives below) makes it the only solution:
    # complete after one combination of the 81
    assert sols.complete and sols.count == 1 and sols.status is ncopt.Status.SOLVED
    assert sols.info["complete_by"] == "uniqueness proof (cone_monotone)"
    assert sols.info["combinations"] == 1
    # without the torques the legs fold: the feet do not all stick (one solution, the
    # same proof: it holds for every applied force)
    limp = ncopt.solve(scene.problem(), time_limit=60, max_slipping=1)
    assert limp.complete and limp.count == 1
    assert all(set(x.modes.values()) != {"stick"} for x in limp)
    # certify: one solution for every applied force, proven (strong monotonicity)
    cert = ncopt.certify(prob, time_limit=60)
    assert cert.is_p is True and cert.method.value == "cone_monotone"
    # a sweep over a foot's friction: one solution per point,
    # each proven complete by the uniqueness proof
    ds = ncopt.sweep(scene, grid={"mu_FL_FOOT": [0.4, 0.8]}, fixed=taus, what="solve",
                     time_limit=120)
    assert ds.attrs["chunks_done"] == ds.attrs["chunks"]
    assert ds["count"].values.tolist() == [1.0, 1.0]
    assert ds["complete"].values.all()


def test_certify_classify_and_adversarial_loads_on_a_3d_scene_at_rest():
    """certify: the particle is proven to have one solution for every applied force
    (tests/test_cone_certify.py derives the proof); Painleve's rod in space at rest with
    mu = 1.3 (below its paradox, beyond the proof) has one motion at its own force, so
    nothing is refuted and nothing claimed (undecided, with the reason).  classify and
    adversarial_loads follow: regular / no adversarial load when proven, else sampled
    forces, each count proven."""
    prob = _particle().problem(F=10.0)
    cert = ncopt.certify(prob)
    assert cert.is_p is True and cert.verify()
    assert ncopt.classify(prob).kind == "regular"
    rough = ncopt.load_scene("problems/painleve_rod_3d.py").problem(speed=0.0, mu=1.3,
                                                                    theta=math.atan(2))
    cert = ncopt.certify(rough)
    assert cert.is_p is None and "not decided for the circular cone" in cert.reason
    assert cert.info["count"] == 1 and cert.info["complete"]
    assert ncopt.classify(rough, samples=2).kind == "undecided"
    adv = ncopt.adversarial_loads(rough, samples=4)  # sampled forces: one motion each
    assert adv.multiple is None and adv.no_solution is None and adv.counts_lower == (1,)
    assert not adv.counts_exact
    with pytest.raises(ncopt.OptionError, match="not a load parameter"):
        ncopt.adversarial_loads(prob, vary=["mu"])
    # the polyhedral model is an LCP and every analysis runs on it; its pair
    # (mu |N| - sum beta, lambda) has x independent of lambda: M_ll = 0, never a P-matrix
    from ncopt.solvers.circular_cone import pyramid_mapping
    from ncopt.solvers.cone_route import cone_problem_of

    pyr = pyramid_mapping(cone_problem_of(prob), 4)
    cert = ncopt.certify(pyr.mapping)
    assert cert.is_p is False and cert.verify()


@pytest.mark.slow
def test_sweep_over_a_3d_scene_at_rest_counts_every_point():
    """A sweep of the particle over the sideways push: every point is a circular-cone
    problem, solved per point (one solution, proven complete: it stays for |f| <= mu N,
    else slips), certified for every force (mu = 1/2 < 2: strong monotonicity) and
    "regular" for classify."""
    xr = pytest.importorskip("xarray")
    scene = _particle()
    grid = {"F": [2.5, 10.0, -10.0]}
    ds = ncopt.sweep(scene, grid=grid, what="solve", time_limit=120)
    assert isinstance(ds, xr.Dataset)
    assert ds["count"].values.tolist() == [1.0, 1.0, 1.0]
    assert ds["complete"].values.tolist() == [True, True, True]
    cert = ncopt.sweep(scene, grid=grid, what="certify", time_limit=120)
    assert (cert["is_p"].values == 1).all()
    kinds = ncopt.sweep(scene, grid=grid, what="classify", time_limit=120)
    assert kinds["kind"].values.tolist() == ["regular"] * 3


def test_rod_on_two_contacts_pivots_with_a_slip_direction_not_along_the_push():
    """A rod of mass m and half-length L (yaw inertia m L^2/3) lies on the floor on its
    ends (-L, 0, 0) and (L, 0, 0) (its axis on the floor: no moment of horizontal forces
    about horizontal axes, so N1 = N2 = m g / 2 = N), pushed at the end +L by the
    horizontal force F = (Fx, Fy).  Solution with end 1 sticking (a pivot) and end 2
    slipping: end 2 accelerates as alpha e_z x (2 L e_x) = 2 L alpha e_y, so d2 = e_y (not
    along F) and T2 = -mu N e_y; moments about end 1: 2 L (Fy - mu N) = 4/3 m L^2 alpha;
    Newton: m L alpha e_y = F + T1 + T2, so T1 = (-Fx, (Fy - mu N) / 2), consistent iff
    alpha > 0 (Fy > mu N) and |T1| <= mu N.  With m = 1, g = 2 (N = 1), mu = 1/2, L = 1,
    F = (0.3, 0.9): alpha = 0.6, |T1| = 0.36 <= 0.5."""
    par = ncopt.Parameters({"m": 1.0, "g": 2.0, "mu": 0.5, "L": 1.0, "Fx": 0.3, "Fy": 0.9},
                           loads=("Fx", "Fy", "g"), positive=("m", "L"))
    q, qd = ca.SX.sym("q", 6), ca.SX.sym("qd", 6)
    M, L = par["m"], par["L"]
    Ib = ca.diag(ca.vertcat(0.01 * M * L**2, M * L**2 / 3, M * L**2 / 3))
    T, world = _rigid(q, qd, M, Ib)
    tip = world((L, 0, 0))
    Q = ca.mtimes(ca.jacobian(tip, q).T, ca.vertcat(par["Fx"], par["Fy"], 0))
    Q = Q + ca.vertcat(0, 0, -M * par["g"], 0, 0, 0)
    ends = [ncopt.Contact.at(name, point=world((x, 0, 0)), normal=(0, 0, 1), mu=par["mu"])
            for name, x in (("end1", -L), ("end2", L))]
    scene = ncopt.Scene.from_mechanics(
        name="rod2", parameters=par, coordinates=q, velocities=qd, kinetic_energy=T,
        forces=Q, contacts=ends, state={"q": [0] * 6, "qdot": [0] * 6})
    sols = ncopt.solve(scene.problem(), time_limit=120)
    assert sols.complete  # two contacts: every combination is proven (p <= 2)
    pivots = [s for s in sols if s.modes == {"end1": "stick", "end2": "slip"}]
    assert len(pivots) == 1
    s = pivots[0]
    np.testing.assert_allclose(s.reactions, [1.0, 1.0], rtol=1e-12)
    np.testing.assert_allclose(s.slip_directions["end2"], [0.0, 1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(s.friction["end2"], [0.0, -0.5, 0.0], atol=1e-12)
    np.testing.assert_allclose(s.friction["end1"], [-0.3, 0.2, 0.0], atol=1e-12)
    np.testing.assert_allclose(s.accelerations[:4], [0.0, 0.6, 0.0, 0.6], atol=1e-12)


@pytest.mark.slow
def test_adversarial_forces_of_painleves_rod_at_rest_refute_uniqueness():
    """Painleve's rod in space at rest (tan theta = 2, mu = 10, far above the planar
    threshold 4/3): sampled applied forces, each solved with a proof; one has three
    motions (the end lifts off, sticks, or starts to slip), which refutes "one solution
    for every force"; the witness re-checks itself, and certify at that force says
    False.  For mu = 1/2 (below the threshold) no adversarial force exists, proven (the
    strong-monotonicity certificate, tests/test_cone_certify.py); for mu = 1.3 (below the
    threshold, beyond that proof) every sampled force has one motion and nothing is
    claimed beyond the samples."""
    scene = ncopt.load_scene("problems/painleve_rod_3d.py")
    calm = ncopt.adversarial_loads(scene.problem(speed=0.0, mu=0.5, theta=math.atan(2)),
                                   samples=10, time_limit=60)
    assert calm.multiple is None and calm.no_solution is None
    assert calm.counts == (1,) and calm.counts_exact and calm.proven_absent("multiple")
    near = ncopt.adversarial_loads(scene.problem(speed=0.0, mu=1.3, theta=math.atan(2)),
                                   samples=10, time_limit=60)
    assert near.multiple is None and near.no_solution is None
    assert near.counts_lower == (1,) and not near.counts_exact
    assert not near.proven_absent("multiple")
    prob = scene.problem(speed=0.0, mu=10.0, theta=math.atan(2))
    adv = ncopt.adversarial_loads(prob, samples=150, seed=0, time_limit=120)
    w = adv.multiple
    assert w is not None and w.count == 3 and w.verify()
    assert {s.modes["floor"] for s in w.solutions} == {"open", "stick", "slip"}
    assert all(s.residual < 1e-9 for s in w.solutions)
    assert math.isclose(float(np.linalg.norm(w.q)), 1.0)
    cert = ncopt.certify(w.solutions.problem)
    assert cert.is_p is False and "3 solutions" in cert.reason


def test_cli_solves_a_3d_scene_at_rest(capsys):
    """``ncopt solve`` on Painleve's rod in space at rest (speed = 0): the circular cone,
    one solution with low friction, its slip direction printed and in the JSON (a unit
    vector in the floor)."""
    import json

    from ncopt.cli import main

    assert main(["solve", "problems/painleve_rod_3d.py", "-s", "speed=0", "-s", "mu=0.1",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "circular_cone" and out["complete"] and out["count"] == 1
    (s,) = out["solutions"]
    assert s["modes"] == {"floor": "slip"}
    d = np.array(s["slip_directions"]["floor"])
    assert math.isclose(float(np.linalg.norm(d)), 1.0) and abs(d[2]) < 1e-12
    assert main(["solve", "problems/painleve_rod_3d.py", "-s", "speed=0", "-s",
                 "mu=0.1"]) == 0
    assert "slip direction     floor = " in capsys.readouterr().out
