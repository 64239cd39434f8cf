"""The circular-cone solver stops at its first verified solution when uniqueness is proven.

The proof (:mod:`ncopt.solvers.cone_uniqueness`, derived there and tested in
tests/test_cone_certify.py): De Saxce's map strongly monotone on the contacts' cones, or the
decoupled case W_NT = 0 -- then the contact problem has exactly one solution for every
applied force, so one verified solution is all of them.  Each test compares the shortcut
with the full visit of every mode combination (``uniqueness=False``), or shows that the
shortcut is not taken where the proof does not hold.
"""

from __future__ import annotations

import math
import sys
from fractions import Fraction as Fr
from pathlib import Path

import numpy as np
import pytest

import ncopt
from ncopt.solvers.circular_cone import UNIQUENESS, ConeProblem, likely_first, solve_cone

sys.path.insert(0, str(Path(__file__).parent))
from test_cone_scenes import _box, _particle, _solo_holding_torques, solo_at_rest  # noqa: E402


def _same_answers(a, b):
    """Two ncopt.Solutions with the same solutions in the same order: modes, and the exact
    records equal where both are exact (else the floats to 1e-12)."""
    assert a.count == b.count and len(a.solutions) == len(b.solutions)
    for s, t in zip(a.solutions, b.solutions, strict=True):
        assert s.modes == t.modes
        for name in ("reactions", "tangential", "gap_accelerations",
                     "tangential_accelerations"):
            x, y = getattr(s.cone, name), getattr(t.cone, name)
            if s.cone.exact and t.cone.exact:
                assert x == y
            else:
                np.testing.assert_allclose(np.array(s.cone.floats()[name], dtype=float),
                                           np.array(t.cone.floats()[name], dtype=float),
                                           atol=1e-12)
        np.testing.assert_allclose(s.accelerations, t.accelerations, atol=1e-12)


def _one_by_both(prob, proven: str):
    """Solve with the shortcut and with the full visit: one solution, both complete, the
    same answer, the shortcut's completeness by the proof (``proven`` in its statement)."""
    fast = ncopt.solve(prob)
    full = ncopt.solve(prob, uniqueness=False)
    assert fast.complete and full.complete and fast.count == full.count == 1
    _same_answers(fast, full)
    assert fast.info["complete_by"] == UNIQUENESS and proven in fast.info["uniqueness"]
    assert "complete_by" not in full.info and "not tried" in full.info["uniqueness"]
    return fast, full


def _rod3d(mu):
    scene = ncopt.load_scene("problems/painleve_rod_3d.py")
    return scene.problem(speed=0.0, mu=mu, theta=math.atan(2))


@pytest.mark.parametrize("F", [0.5, 2.0, 4.0, -6.0])
def test_particle_on_an_incline_the_shortcut_equals_the_full_visit(F):
    """The particle at rest on an incline (tests/test_cone_scenes.py derives its one
    motion: it stays iff |f| <= mu N, else slips along f).  Its W is diagonal in the
    contact's axes (W_NT = 0): the decoupled proof holds for every mu, so the first
    verified solution ends the visit; the full visit of the three modes finds the same one
    and nothing else."""
    fast, full = _one_by_both(_particle(F=F).problem(), "W_NT = 0")
    assert full.info["combinations"] == 3
    assert fast.info["combinations"] == (1 if fast[0].modes["plane"] == "stick" else 3)


def test_painleve_rod_with_mu_one_half_the_shortcut_equals_the_full_visit():
    """Painleve's rod in space at rest, mu = 1/2 (below the threshold 4/3): certify proves
    one solution for every force (strong monotonicity, tests/test_cone_certify.py), so at
    random forces the solver stops at the first verified solution, which is the one the
    full visit finds.  With Q = (0, 0, -1, 0, 0) (pressed down; c = (Z, X, 0) = (-1, 0, 0),
    W's (N, T1) block [[8/5, -6/5], [-6/5, 17/5]], det 4) the stick system W r = -c gives
    N = (17/5) / 4 = 17/20, T1 = (6/5) / 4 = 3/10, |T1| <= N / 2: it sticks, found by the
    first combination visited."""
    calm = _rod3d(0.5)
    rng = np.random.default_rng(5)
    used = 0
    forces = [np.array([0.0, 0.0, -1.0, 0.0, 0.0])] + [20 * rng.standard_normal(5)
                                                        for _ in range(5)]
    for Q in forces:
        fast, full = _one_by_both(calm.with_forces(Q), "strongly monotone")
        assert fast.info["combinations"] <= full.info["combinations"] == 3
        used += fast.info["combinations"] < full.info["combinations"]
        if Q[2] == -1.0:
            assert fast.info["combinations"] == 1 and fast[0].modes == {"floor": "stick"}
            np.testing.assert_allclose(fast[0].reactions, [17 / 20], rtol=1e-12)
    assert used


def test_three_solutions_without_the_proof_are_all_found():
    """The coupled contact of tests/test_cone_certify.py (w = 1/2, mu = 3, c = (1, 10, 0))
    has three solutions, N = 0 (open), 2 (slip), 16/3 (stick), derived there; the proof
    fails (it must: the problem is not uniquely solvable), so the first solution found
    (stick, visited first) does not end the visit."""
    w = Fr(1, 2)
    cp = ConeProblem([[1, w, 0], [w, 1, 0], [0, 0, 1]], np.zeros((3, 1)), [1, 10, 0],
                     kinds=("unilateral",), sticking=(0,), mu=(3,))
    assert likely_first(cp)[0][1] == ("stick",)
    sols = solve_cone(cp)
    assert sols.complete and sols.count == 3 and sols.complete_by == ""
    assert sols.uniqueness.startswith("no weights make S positive definite")
    assert sorted(Fr(str(s.reactions[0])) for s in sols.solutions) == [0, 2, Fr(16, 3)]
    # the answer's order is the enumeration's (open, stick, slip), not the visit's
    assert [s.modes[0] for s in sols.solutions] == ["open", "stick", "slip"]
    full = solve_cone(cp, uniqueness=False)
    assert [s.reactions for s in full.solutions] == [s.reactions for s in sols.solutions]


def test_painleve_rod_with_mu_ten_three_motions_as_before():
    """The rod at rest with mu = 10 and Q = (-10, 0, 1, 0, 0): three motions (open, stick,
    slip along -x; derived in tests/test_cone_certify.py).  Not uniquely solvable, so the
    proof cannot hold and the answer is the full visit's."""
    prob = _rod3d(10.0).with_forces([-10.0, 0.0, 1.0, 0.0, 0.0])
    sols = ncopt.solve(prob)
    full = ncopt.solve(prob, uniqueness=False)
    assert sols.complete and sols.count == 3 and "complete_by" not in sols.info
    assert sols.info["combinations"] == full.info["combinations"] == 3
    assert sols.info["uniqueness"].startswith("no weights make S positive definite")
    _same_answers(sols, full)
    assert {s.modes["floor"] for s in sols} == {"open", "stick", "slip"}


def test_the_option_is_validated():
    prob = _particle().problem()
    with pytest.raises(ncopt.OptionError, match="uniqueness"):
        ncopt.solve(prob, uniqueness="no")
    cp = ConeProblem(np.eye(3), np.zeros((3, 1)), [-1, 0, 0], kinds=("unilateral",),
                     sticking=(0,), mu=(1,))
    with pytest.raises(ncopt.OptionError, match="uniqueness"):
        solve_cone(cp, uniqueness=1)


@pytest.mark.slow
def test_box_on_four_corners_is_a_continuum_never_cut_short():
    """The box at rest on four corners (tests/test_cone_scenes.py: a continuum of
    reactions, accelerations 0): W is singular (12 reactions, 6 coordinates), the proof
    never passes (not even tried: only continua are found), and the answer is the full
    visit's: the same pieces."""
    prob = _box(mu=0.3, P=0.2, hp=0.1).problem()
    sols = ncopt.solve(prob, time_limit=60, max_slipping=1)
    full = ncopt.solve(prob, time_limit=60, max_slipping=1, uniqueness=False)
    assert "complete_by" not in sols.info and "continuum" in sols.info["uniqueness"]
    assert sols.count == full.count == math.inf
    assert sols.complete == full.complete
    assert sols.info["combinations"] == full.info["combinations"]
    assert [p.modes for p in sols.pieces] == [p.modes for p in full.pieces]
    assert sols.unique == full.unique and sols.unique["accelerations"] is True


@pytest.mark.slow
def test_solo12_standing_with_holding_torques_is_complete_after_one_combination():
    """Solo-12 standing, holding torques (tests/test_cone_scenes.py derives them from the
    base's Newton-Euler rows: the feet stick with reactions r and qdd = 0).  The all-stick
    combination is visited first; W is the same for every torque and the monotonicity
    proof holds, so that solution is the only one: complete, one combination of 81,
    within the time limit that cut the full visit short before."""
    scene = solo_at_rest()
    r, taus = _solo_holding_torques(scene)
    prob = scene.problem(**taus)
    sols = ncopt.solve(prob, time_limit=10)
    assert sols.complete and sols.count == 1 and sols.status is ncopt.Status.SOLVED
    assert sols.info["complete_by"] == UNIQUENESS and sols.info["combinations"] == 1
    s = sols[0]
    assert set(s.modes.values()) == {"stick"}
    np.testing.assert_allclose(s.reactions, r[:4], rtol=1e-9)
    np.testing.assert_allclose(s.accelerations, 0.0, atol=1e-9)
    assert sols.time < 10


def test_the_proof_is_remembered_by_the_data_it_depends_on():
    """The proof holds for every c (every applied force), so the rod at two forces shares
    one decision, while the rod with another mu (1/2: proven; 10: no weights, derived in
    tests/test_cone_certify.py) does not; an answer cut by the time limit is not kept."""
    import time

    from ncopt._common.deadline import Deadline, TimeLimitReached
    from ncopt.solvers.cone_route import cone_problem_of
    from ncopt.solvers.cone_uniqueness import uniqueness_proof

    def cp(mu, Q):
        return cone_problem_of(_rod3d(mu).with_forces(Q))

    a, b = cp(0.5, [0.0, 0.0, -1.0, 0.0, 0.0]), cp(0.5, [3.0, 1.0, -2.0, 0.0, 1.0])
    assert list(a.c) != list(b.c)
    first = uniqueness_proof(a)
    assert first[0] is not None and uniqueness_proof(b) is first
    rough = cp(10.0, [0.0, 0.0, -1.0, 0.0, 0.0])
    assert uniqueness_proof(rough)[0] is None
    fresh = cp(0.75, [0.0, 0.0, -1.0, 0.0, 0.0])
    late = Deadline(1e-9)
    time.sleep(0.01)
    with pytest.raises(TimeLimitReached):
        uniqueness_proof(fresh, late)
    assert uniqueness_proof(fresh)[0] is not None  # mu = 3/4 < 1.08: proven, decided now


def test_certify_after_solve_decides_the_proof_once(monkeypatch):
    """certify and the solver ask the same remembered proof: after a solve of the rod with
    mu = 0.6 (proven: below 1.08), certify of the same problem finds the decision made, so
    the search for the weights (an LMI) runs once, not twice."""
    import ncopt.solvers.cone_uniqueness as uniqueness

    calls = []
    search = uniqueness.find_monotone

    def counted(*args, **kwargs):
        calls.append(1)
        return search(*args, **kwargs)

    monkeypatch.setattr(uniqueness, "find_monotone", counted)
    prob = _rod3d(0.6)
    assert ncopt.solve(prob).info["complete_by"] == UNIQUENESS
    cert = ncopt.certify(prob)
    assert cert.is_p is True and cert.verify()
    assert len(calls) == 1
