"""``degenerate`` of the circular-cone answer: a perturbation may change the modes or the
count (a solution on the boundary between two modes, a singular or tangential root the
boxes cannot separate, a continuum) -- and only then.  Counts never change.

Expected values are derived in each docstring (Newton-Euler, tests/cone_bodies.py for
the contact space); the boundary is decided on the exact values.
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from cone_bodies import X, Y, Z, body
from test_analyze import _particle_on_a_floor

import ncopt
from ncopt.solvers._cone_data import on_mode_boundary
from ncopt.solvers.circular_cone import solve_cone


def _rod(Fx, Fy, mu=Fr(1, 2)):
    """The rod of tests/test_audit_cone.py at unit scale: contacts A, B at x = -1, +1,
    m = 1, inverse inertia diag(1, 3, 3), force (Fx, Fy, -10) at the centre and a moment
    Fy about z."""
    Iinv = np.diag([Fr(1), Fr(3), Fr(3)]).astype(object)
    return body(1, Iinv, [(-1, 0, 0), (1, 0, 0)], [Z, Z], tangents={0: (X, Y), 1: (X, Y)},
                sticking=(0, 1), mu=(mu, mu), F=(Fx, Fy, -10), tau=(0, 0, Fy))


def test_rod_with_a_contact_exactly_on_its_cone_is_degenerate():
    """Push (3/2, 13/2), mu = 1/2 (derived in tests/test_audit_cone.py): N = (5, 5), A
    sticks with T_A = (-3/2, 2), |T_A| = 5/2 = mu N_A -- exactly on its cone, on the
    boundary between sticking and slipping -- and B slips along +y.  The (slip, slip)
    boxes meet the same state as a root with A's slip rate 0 and cannot separate it:
    undecided, so the answer is incomplete and degenerate (it said degenerate=False);
    the count stays 1."""
    sols = solve_cone(_rod(Fr(3, 2), Fr(13, 2)))
    assert sols.count == 1 and not sols.complete and sols.degenerate, sols.summary()
    assert any("singular or tangential" in r for r in sols.reasons)
    (s,) = sols.solutions
    assert s.modes == ("stick", "slip") and on_mode_boundary(sols.problem, s)


def test_rod_with_a_contact_inside_its_cone_is_not_degenerate():
    """Push (1, 4) (tests/test_audit_cone.py): A sticks with T_A = (-1, 3/4), |T_A| =
    5/4 < mu N_A = 5/2; B slips with N_B = 5 > 0.  No contact is on a boundary and the
    list is proven complete: degenerate is False."""
    sols = solve_cone(_rod(Fr(1), Fr(4)))
    assert sols.count == 1 and sols.complete and not sols.degenerate, sols.summary()
    (s,) = sols.solutions
    assert s.modes == ("stick", "slip") and not on_mode_boundary(sols.problem, s)


def _particle(Ft, mu=Fr(5, 16), N0=16):
    return body(1, np.eye(3, dtype=object), [(0, 0, 0)], [Z], tangents={0: (X, Y)},
                sticking=(0,), mu=(mu,), F=(Ft[0], Ft[1], -N0))


@pytest.mark.parametrize("uniqueness", [True, False])
@pytest.mark.parametrize("scale, edge", [(Fr(1), True), (1 - Fr(1, 2**40), False),
                                         (1 + Fr(1, 2**40), False)])
def test_particle_is_degenerate_exactly_on_its_cone(scale, edge, uniqueness):
    """Unit mass, N = 16, mu = 5/16 (mu N = 5), push s (3, 4): |F_t| = 5 s.  s = 1: it
    sticks with T = -F_t on the cone's edge (degenerate: a push one bit larger slips);
    s < 1 sticks inside it, s > 1 slips with N = 16 > 0: not degenerate.  One solution
    each time, with or without the uniqueness proof (which stops the visit early)."""
    sols = solve_cone(_particle((3 * scale, 4 * scale)), uniqueness=uniqueness)
    assert sols.count == 1 and sols.complete, sols.summary()
    assert sols.degenerate is edge
    (s,) = sols.solutions
    assert s.modes == (("slip",) if scale > 1 else ("stick",))


@pytest.mark.parametrize("F, edge", [((0, 0, 0), True), ((1, 0, 0), True),
                                     ((0, 0, 1), False), ((Fr(1, 3), 0, -1), False)])
def test_particle_with_no_normal_load_is_degenerate(F, edge):
    """No normal force (F_z = 0): N = 0 and gdd = F_z = 0, open and closed at once
    (degenerate; a push down would close it), whatever the tangential push; pulled up
    (F_z = 1) it is open with gdd = 1 > 0; pressed (F_z = -1, N = 1) with |F_t| = 1/3 >
    mu N = 5/16 it slips: neither is on a boundary."""
    prob = body(1, np.eye(3, dtype=object), [(0, 0, 0)], [Z], tangents={0: (X, Y)},
                sticking=(0,), mu=(Fr(5, 16),), F=F)
    sols = solve_cone(prob, uniqueness=False)
    assert sols.count == 1 and sols.complete and sols.degenerate is edge, sols.summary()


def test_a_continuum_of_reactions_is_degenerate():
    """Two contacts at the same point of a particle (normals z, mu = 1/2): only N1 + N2 =
    16 and T1 + T2 = -F_t are fixed, a continuum of reactions (a singular system), with
    F_t = (1, 0) well inside the cones (|F_t| = 1 < mu 16 = 8): degenerate."""
    prob = body(1, np.eye(3, dtype=object), [(0, 0, 0), (0, 0, 0)], [Z, Z],
                tangents={0: (X, Y), 1: (X, Y)}, sticking=(0, 1), mu=(Fr(1, 2), Fr(1, 2)),
                F=(1, 0, -16))
    sols = solve_cone(prob, uniqueness=False)
    assert sols.count == math.inf and sols.continua and sols.degenerate, sols.summary()


@pytest.mark.parametrize("F, edge", [(0.5, True), (0.25, False), (0.75, False)])
def test_solve_reports_the_cone_edge_as_degenerate(F, edge):
    """Through ``ncopt.solve`` of a scene: a particle of mass 1 on a floor, gravity 1,
    mu = 1/2, pushed by F along x: N = 1, it stays iff F <= mu N = 1/2, exactly on the
    cone at F = 1/2 (``Solutions.degenerate`` True), inside below, slipping above."""
    sols = ncopt.solve(_particle_on_a_floor(F=F, mu=0.5, m=1.0, g=1.0).problem())
    assert sols.count == 1 and sols.complete and sols.degenerate is edge, sols.summary()
    assert sols[0].modes == {"floor": "slip" if F > 0.5 else "stick"}
