"""Mode combinations of the circular cone decided in acceleration space (issue 21, part 2).

The box on four corners of ``tests/test_cone_scenes.py`` (half-sides a = 0.5, b = 0.3, c =
0.25, m = g = 1, corners cfl, cfr, cbl, cbr at (+-a, +-b, -c), f = front = +x, l = left
= +y; tangent basis t1 = x, t2 = y on the floor).  Every expected value is derived in the
test's docstring from rigid-body kinematics or Newton-Euler, not from ncopt.
"""

from __future__ import annotations

import pytest

from ncopt._common.deadline import Deadline
from ncopt.solvers._cone_accel import relaxation_empty, slip_lines, solve_by_lines
from ncopt.solvers._cone_data import build_system
from ncopt.solvers._cone_exact import solve_fixed
from ncopt.solvers.cone_route import cone_problem_of

A, B = 0.5, 0.3


@pytest.fixture(scope="module")
def sliding():
    """The box pushed along +x at height hp = 0.1 with P = 0.5 > mu m g = 0.3."""
    import test_cone_scenes as t

    return cone_problem_of(t._box(mu=0.3, P=0.5, hp=0.1).problem())


def _cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def test_one_sticking_corner_forces_the_slip_lines(sliding):
    """cfl sticks, every corner stays on the floor: the box moves in its plane with the
    point S = (a, b) at rest, so a_P = alpha e_z x (P - S) (no centripetal term at rest).
    cfr - S = (0, -2b): a_t along (2 b, 0) = x; cbl - S = (-2a, 0): along (0, -2a) = y;
    cbr - S = (-2a, -2b): along (2 b, -2 a).  Each slip direction is +- its line's."""
    system = build_system(sliding, ("stick", "slip", "slip", "slip"))
    lines = slip_lines(sliding, system)
    expected = [(1.0, 0.0), (0.0, 1.0), (B, -A)]
    for e, want in zip(lines, expected, strict=True):
        assert not isinstance(e, str) and e is not None
        assert e[0] != 0 or e[1] != 0
        assert abs(_cross([float(x) for x in e], want)) < 1e-12 * max(map(abs, map(float, e)))
    # the directions of cbr, (b, -a)/sqrt(a^2 + b^2), are irrational: Q(sqrt D) is used
    found, _ = solve_by_lines(sliding, system, Deadline(None))
    assert all(f.verdict.kind in ("empty", "point", "continuum") for f in found)


def test_two_sticking_corners_leave_the_others_no_slip(sliding):
    """cfl and cfr stick: a planar rigid motion with two points at rest is at rest, so
    a_t = 0 at cbl and cbr, which cannot slip (slip rate s > 0): the combination has no
    solution, proven by exact linear algebra alone."""
    system = build_system(sliding, ("stick", "stick", "slip", "slip"))
    assert slip_lines(sliding, system) == [None, None]
    found, why = solve_by_lines(sliding, system, Deadline(None))
    assert found == [] and "no admissible tangential acceleration" in why


def test_all_stick_of_the_pushed_box_is_proven_empty(sliding):
    """P = 0.5 > mu m g = 0.3: sticking everywhere needs friction sum T_x = -P with
    |T_j| <= mu N_j and sum N_j = m g, but sum_j (mu N_j + T_jx) >= 0 while it equals
    mu m g - P = -0.2 < 0.  A conic Farkas certificate with kappa < 0 (y_j = (1, 1, 0) on
    each cone) proves it exactly; before, the search found only the fragile kappa = 0
    certificate and left the combination undecided."""
    v = solve_fixed(sliding, build_system(sliding, ("stick",) * 4)).verdict
    assert v.kind == "empty"


def test_the_pushed_box_cannot_ride_on_its_back_edge(sliding):
    """Front corners open, back corners closed (slipping): pitch alpha about +y moves a
    body point at x by z'' = z_G'' - x alpha, so the back edge (x = -a) gives z_G'' = -a
    alpha and the open front needs -2 a alpha >= 0: alpha <= 0, hence m z_G'' = sum N - m
    g >= 0.  Euler about G: I alpha = (hp - c) P + a sum N - c sum T_x <= 0, with sum T_x
    <= mu sum N: (hp - c) P + (a - c mu) sum N <= 0, i.e. sum N <= 0.075 / 0.425 < m g: a
    contradiction for any friction in the cones.  So the relaxation is empty; the
    sliding solution (all four slip) is not excluded by it."""
    assert relaxation_empty(sliding, build_system(sliding, ("open", "open", "slip", "slip")))
    assert not relaxation_empty(sliding, build_system(sliding, ("slip",) * 4))


@pytest.mark.slow
def test_the_sliding_box_leaves_only_the_free_direction_combinations_unproven(sliding):
    """Of the 81 combinations, the ones left without a proof are exactly those whose slip
    directions the kinematics does not force onto lines and that the relaxation does not
    exclude: no corner sticks, at least two slip, every closed corner slips (two
    diagonal corners, three corners, or four: 2 + 4 + 1 = 7).  With two adjacent
    corners open the relaxation is empty (the box cannot ride on one edge, see above; on
    the side edges by the same moments about x with the push through the middle plane)."""
    import test_cone_scenes as t

    import ncopt

    sols = ncopt.solve(t._box(mu=0.3, P=0.5, hp=0.1).problem(), time_limit=60, max_slipping=1)
    reasons = sols.info["reasons"]
    assert len(reasons) == 7 and all("more than max_slipping" in r for r in reasons)
    assert not any("stick" in r.split(":")[0] for r in reasons)


def _motion_point(mo, at):
    """The face and face coordinates of the motion whose slipping contacts' tangential
    accelerations are ``at`` (one 2-vector per slipping contact): G w = at, scaled onto
    the cube's boundary."""
    import numpy as np

    G = np.vstack([mo.Gf[i] for i in range(len(mo.Gf))])
    w = np.linalg.lstsq(G, np.concatenate(at), rcond=None)[0]
    assert np.abs(G @ w - np.concatenate(at)).max() < 1e-12
    i = int(np.argmax(np.abs(w)))
    w = w / abs(w[i])
    return (i, int(np.sign(w[i]))), [w[k] for k in range(len(w)) if k != i]


def test_motion_exclusion_keeps_the_sliding_box(sliding):
    """Soundness: the sliding box has the solution with all four corners slipping along
    +x, a = (P - mu m g)/m = 0.2 (Newton: P - mu sum N = m a, sum N = m g; a pure
    translation, see tests/test_cone_scenes.py): its motion direction, a_t = (0.2, 0) at
    every corner, must not be excluded, however small the box around it; a box far from
    it (the opposite motion, friction pushing the box back against P) is excluded."""
    from ncopt.solvers._cone_motion import _excluded, _Motion, _setup

    system = build_system(sliding, ("slip",) * 4)
    mo = _Motion(sliding, system, *_setup(sliding, system))
    assert mo.rho == 3  # the planar motion: 3 numbers
    face, om = _motion_point(mo, [(0.2, 0.0)] * 4)
    for r in (1e-2, 1e-4):
        assert not _excluded(mo, face, tuple((v - r, v + r) for v in om))[0]
    back, om = _motion_point(mo, [(-0.2, 0.0)] * 4)
    assert _excluded(mo, back, tuple((v - 1e-3, v + 1e-3) for v in om))[0]


@pytest.mark.slow
def test_the_staying_box_cannot_slide_on_a_diagonal():
    """P = 0.2 < mu m g: the box on the diagonal cfr, cbl, both slipping, cfl and cbr
    open.  At rest a body point's vertical acceleration is affine in its horizontal
    position, so gdd(cfl) + gdd(cbr) = gdd(cfr) + gdd(cbl) = 0: the open corners stay on
    the floor too and the box moves in its plane (its motion: 3 numbers, the sphere of
    directions 2-dimensional).  That no planar motion fits is not derived here in closed
    form: the proof (every box of motion directions excluded) is cross-checked by the
    multistart search of the slip angles, which finds nothing either."""
    import test_cone_scenes as t

    from ncopt.solvers._cone_boxes import search_slipping
    from ncopt.solvers._cone_motion import motion_excludes

    prob = cone_problem_of(t._box(mu=0.3, P=0.2, hp=0.1).problem())
    system = build_system(prob, ("open", "slip", "slip", "open"))
    assert motion_excludes(prob, system, Deadline(None))
    assert search_slipping(prob, system, Deadline(None)) == []
