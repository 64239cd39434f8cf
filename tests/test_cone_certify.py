"""The positive certificate for 3D contacts at rest (issue 21): strong monotonicity of De
Saxce's map, and classify / adversarial_loads built on it.

The proof (:mod:`ncopt.analysis.certificates.cone_monotone`): with x = (N, T) per contact
and ``F_u = (a_n + mu |a_t|, a_t)``, ``(F(x) - F(y)) . dx >= dx^T S dx`` where

    S = sym(Lambda W) - sum_u (lambda_u mu_u / 2) (eps_u e_N e_N^T + W_T^T W_T / eps_u),

and S positive definite gives one solution for every force.  Closed forms below are
derived by hand in each docstring; the solver (``solve_cone``, exact data) is the
independent check.
"""

from __future__ import annotations

import math
import sys
from fractions import Fraction as Fr
from pathlib import Path

import numpy as np
import pytest

import ncopt
from ncopt.analysis.certificates.cone_monotone import (
    MonotoneEvidence,
    check_monotone,
    find_monotone,
    ldl_pivots,
    monotone_matrix,
)
from ncopt.solvers.circular_cone import ConeProblem, solve_cone

sys.path.insert(0, str(Path(__file__).parent))
from test_cone_scenes import _particle  # noqa: E402


def _fr(v) -> Fr:
    return Fr(int(v)) if isinstance(v, int | np.integer) else Fr(v)


def _one(W, mu, c=(-1, 0, 0)):
    W = np.array([[_fr(v) for v in row] for row in W], dtype=object)
    return ConeProblem(W, np.zeros((3, 1), dtype=object), [_fr(v) for v in c],
                       kinds=("unilateral",), sticking=(0,), mu=(Fr(mu),))


def _coupled(w, mu, c=(-1, 0, 0)):
    return _one([[1, w, 0], [w, 1, 0], [0, 0, 1]], mu, c)


@pytest.mark.parametrize("mu, holds", [(Fr(1, 2), True), (Fr(19, 10), True), (Fr(2), False),
                                       (Fr(5, 2), False)])
def test_particle_on_a_plane_passes_iff_mu_below_two(mu, holds):
    """A unit-mass particle on a plane: W = I, no coupling.  S(eps) = diag(1 - mu eps / 2,
    1 - mu / (2 eps), 1 - mu / (2 eps)) (one contact: its weight cancels), positive
    definite iff mu eps < 2 and mu < 2 eps, which some eps > 0 satisfies iff mu < 2 (eps =
    1 is best).  For mu >= 2 no proof exists at all: with T_x, T_y parallel the bound
    dN^2 + |dT|^2 - mu |dN| |dT| is attained and is negative at |dN| = |dT| -- the
    certificate is sufficient, not necessary (the particle has one solution for every
    force whatever mu: the decoupled proof, tested below, covers it)."""
    ev, why = find_monotone(_one(np.eye(3, dtype=int), mu), decoupled=False)
    assert (ev is not None) is holds
    if holds:
        assert check_monotone(_one(np.eye(3, dtype=int), mu), ev)
    else:
        assert "no weights" in why
    # the hand-computed proof at eps = 1: pivots 1 - mu/2, three times
    if mu < 2:
        p = 1 - mu / 2
        S = monotone_matrix(_one(np.eye(3, dtype=int), mu), (1,), (1,))
        assert [Fr(int(v.p), int(v.q)) for v in ldl_pivots(S)] == [p, p, p]
        assert check_monotone(_one(np.eye(3, dtype=int), mu), MonotoneEvidence((1,), (1,),
                                                                              (p, p, p), 0.0))


@pytest.mark.parametrize("mu", [Fr(1, 2), Fr(5, 2), Fr(10)])
def test_decoupled_particle_is_proven_for_every_mu(mu):
    """W = I: a_n = N + c_n does not depend on T (W_NT = 0), so N is the unique solution of
    0 <= N  _|_  N + c_n >= 0 (N = max(0, -c_n)), and given N the friction T is the unique
    solution of the VI over the disk |T| <= mu N with a_t = T + c_t (the projection of
    -c_t on the disk): one solution for every c and every mu.  The decoupled proof has
    the pivots of sym(W_NN) = (1) and sym(W_TT) = I: (1, 1, 1); the solver agrees at
    random forces.  A coupled W (W_NT != 0) never takes this route."""
    cp = _one(np.eye(3, dtype=int), mu)
    ev, _ = find_monotone(cp)
    assert ev.kind == "decoupled" and list(ev.pivots) == [1, 1, 1] and check_monotone(cp, ev)
    assert not check_monotone(cp, MonotoneEvidence((), (), (1, 1, 2), 0.0, "decoupled"))
    rng = np.random.default_rng(int(mu * 10))
    for _ in range(5):
        c = [Fr(int(v), 4) for v in rng.integers(-20, 21, size=3)]
        sols = solve_cone(_one(np.eye(3, dtype=int), mu, c))
        assert sols.complete and sols.count == 1
        (s,) = sols.solutions
        assert Fr(str(s.reactions[0])) == max(Fr(0), -c[0])
    ev, _ = find_monotone(_coupled(Fr(1, 100), mu))
    assert ev is None or ev.kind == "monotone"


def test_coupled_contact_hand_computed_pivots_and_tampering():
    """W = [[1, w, 0], [w, 1, 0], [0, 0, 1]], w = 1/2, mu = 1/2, eps = 1: W_T = [[w, 1, 0],
    [0, 0, 1]], W_T^T W_T = [[w^2, w, 0], [w, 1, 0], [0, 0, 1]], so S = W - mu/2 (e0 e0^T +
    W_T^T W_T) = [[11/16, 3/8, 0], [3/8, 3/4, 0], [0, 0, 3/4]] with pivots 11/16,
    3/4 - (3/8)^2 / (11/16) = 6/11 and 3/4.  A tampered proof fails its re-check."""
    cp = _coupled(Fr(1, 2), Fr(1, 2))
    S = monotone_matrix(cp, (1,), (1,))
    assert [[Fr(int(v.p), int(v.q)) for v in row] for row in S] == [
        [Fr(11, 16), Fr(3, 8), 0], [Fr(3, 8), Fr(3, 4), 0], [0, 0, Fr(3, 4)]]
    good = MonotoneEvidence((1,), (1,), (Fr(11, 16), Fr(6, 11), Fr(3, 4)), 0.0)
    assert check_monotone(cp, good)
    assert not check_monotone(cp, MonotoneEvidence((1,), (1,), (Fr(11, 16), Fr(6, 11),
                                                                  Fr(1, 2)), 0.0))
    assert not check_monotone(cp, MonotoneEvidence((1,), (0,), good.pivots, 0.0))
    assert not check_monotone(cp, MonotoneEvidence((1, 1), (1,), good.pivots, 0.0))
    # mu = 3: S at eps = 1 has S_11 = 1 - 3/2 < 0 (and the LMI finds no weights)
    assert find_monotone(_coupled(Fr(1, 2), 3))[0] is None


def test_painleve_coupling_has_three_solutions_and_is_never_certified():
    """w = 1/2, mu = 3 (w mu > 1), c = (1, 10, 0): a_n = N + T1/2 + 1, a_t = (N/2 + T1 + 10,
    T2).  Open: N = 0, a_n = 1 >= 0.  Slip along d = (1, 0): T = (-3 N, 0), a_n = N - 3N/2
    + 1 = 0 gives N = 2, a_t1 = 1 - 6 + 10 = 5 > 0 along d.  Stick: T1 = -N/2 - 10, a_n =
    3N/4 - 4 = 0 gives N = 16/3, T1 = -38/3, |T1| <= mu N = 16.  Three solutions at one
    force: "one solution for every force" is false, so a correct sufficient condition
    must fail here (it would pass if the friction terms of S were left out: sym W is
    positive definite)."""
    cp = _coupled(Fr(1, 2), 3, c=(1, 10, 0))
    sols = solve_cone(cp)
    assert sols.complete and sols.count == 3
    assert sorted(s.modes[0] for s in sols.solutions) == ["open", "slip", "stick"]
    assert sorted(Fr(str(s.reactions[0])) for s in sols.solutions) == [0, 2, Fr(16, 3)]
    assert find_monotone(cp)[0] is None
    pivots = ldl_pivots([list(row) for row in cp.W])
    assert len(pivots) == 3 and pivots[-1] > 0  # W alone would pass


def _painleve_random(rng):
    """A random single contact whose coupling W_nT = (w, 0) lies along t1, so that the
    slip direction d = sign(w) e1 is rational.  Painleve (W_nn < mu |w|): at c_n = 1 the
    contact opens (a_n = 1 >= 0) and slips along d with N = 1 / (mu |w| - W_nn) > 0 when
    c_t = N (mu W_TT d - W_Tn) + d (then a_t = W_Tn N - mu N W_TT d + c_t = d): two
    solutions at least.  Returns (W, mu, c or None)."""
    a = Fr(int(rng.integers(2, 9)), 4)
    w = Fr(int(rng.integers(-8, 9)), 4)
    b, f = Fr(int(rng.integers(2, 9)), 4), Fr(int(rng.integers(2, 9)), 4)
    e = Fr(int(rng.integers(-4, 5)), 8)
    W = [[a, w, 0], [w, b, e], [0, e, f]]
    mu = Fr(int(rng.integers(1, 31)), 10)
    if np.linalg.eigvalsh(np.array(W, dtype=float)).min() <= 0.05:
        return None
    if w == 0 or a >= mu * abs(w):
        return W, mu, None
    d = [1 if w > 0 else -1, 0]
    N = 1 / (mu * abs(w) - a)
    WTT = [[b, e], [e, f]]
    ct = [N * (mu * (WTT[i][0] * d[0]) - W[1 + i][0]) + d[i] for i in range(2)]
    return W, mu, (1, ct[0], ct[1])


def test_random_single_contacts_certificate_agrees_with_the_solver():
    """Random single contacts (exact data): wherever the certificate holds, the solver
    finds exactly one solution, complete, at every sampled force; wherever a force with
    two or more solutions is constructed (the Painleve condition of
    :func:`_painleve_random`, proven by the solver), the certificate does not hold."""
    rng = np.random.default_rng(7)
    seen = {"certified": 0, "refuted": 0}
    for _ in range(60):
        made = _painleve_random(rng)
        if made is None:
            continue
        W, mu, bad = made
        ev, _ = find_monotone(_one(W, mu))
        if bad is not None:
            sols = solve_cone(_one(W, mu, bad))
            assert sols.complete and sols.count >= 2
            assert ev is None
            seen["refuted"] += 1
        if ev is not None:
            assert check_monotone(_one(W, mu), ev)
            for _ in range(4):
                c = [Fr(int(v), 4) for v in rng.integers(-20, 21, size=3)]
                sols = solve_cone(_one(W, mu, c))
                assert sols.complete and sols.count == 1 and not sols.continua
            seen["certified"] += 1
    assert seen["certified"] >= 10 and seen["refuted"] >= 5


def test_particle_scene_certified_for_every_force():
    """The particle on an incline: in the contact's own axes (n, t1, t2) its W is I/m
    exactly (the reduction leaves W_NT = 0 exactly here), so the decoupled proof holds for
    every mu, mu = 3 included (beyond the monotone bound's mu < 2).  Painleve's rod at
    rest with mu = 1/2 (W_NT != 0) is proven by the weighted monotone bound instead.  Both
    proofs re-check, tampered ones do not; the solver at random forces finds one
    solution, complete."""
    import dataclasses

    prob = _particle(mu=3.0).problem(F=10.0)
    cert = ncopt.certify(prob)
    assert cert.is_p is True and cert.method.value == "cone_monotone"
    assert cert.info["monotone"]["kind"] == "decoupled" and cert.verify()
    rod = ncopt.certify(_rod3d(0.5))
    assert rod.is_p is True and rod.info["monotone"]["kind"] == "monotone"
    assert "sufficient" in rod.reason and rod.verify() and rod.as_dict()["info"]["monotone"]["eps"]
    for c in (cert, rod):
        info = dict(c.info)
        info["monotone"] = dict(info["monotone"], pivots=[Fr(1)] * 3)
        assert dataclasses.replace(c, info=info).verify() is False
        assert dataclasses.replace(c, is_p=None).verify() is False  # method says proven
    rng = np.random.default_rng(3)
    for _ in range(6):
        sols = ncopt.solve(prob.with_forces(30 * rng.standard_normal(3)))
        assert sols.complete and sols.count == 1


def test_classify_and_adversarial_loads_of_a_certified_scene():
    """Certified: classify says regular with counts {1} exact; adversarial_loads proves
    that no load with 0 or several solutions exists."""
    prob = _particle().problem(F=10.0)
    s = ncopt.classify(prob)
    assert s.kind == "regular" and s.counts == (1,) and s.counts_exact and s.space == "Q"
    assert s.verify()
    adv = ncopt.adversarial_loads(prob)
    assert adv.counts == (1,) and adv.counts_exact
    assert adv.proven_absent("multiple") and adv.proven_absent("no_solution")
    with pytest.raises(ncopt.OptionError, match="not a load parameter"):
        ncopt.adversarial_loads(prob, vary=["mu"])


def _rod3d(mu):
    scene = ncopt.load_scene("problems/painleve_rod_3d.py")
    return scene.problem(speed=0.0, mu=mu, theta=math.atan(2))


def test_painleve_rod_at_rest_refuted_at_a_derived_force_and_classified_singular():
    """Painleve's rod in space at rest, tan theta = 2, l = m = 1, k^2 = 1/3, mu = 10.
    Contact space at the foot (n = z, t1 = x, t2 = y): from the rod's Newton-Euler
    equations W = [[1 + 3 cos^2, -3 sin cos, 0], [-3 sin cos, 1 + 3 sin^2, 0], [0, 0, 4]]
    = [[8/5, -6/5, 0], [-6/5, 17/5, 0], [0, 0, 4]], and a force Q = (X, 0, Z, 0, 0) on the
    centre gives c = (Z, X, 0).  With Q = (-10, 0, 1, 0, 0): open (a_n = 1 >= 0); stick
    (W r = -c: N = (12 - 3.4)/4 = 2.15 > 0, T1 = (16 - 1.2)/4 = 3.7 <= 10 N); slip along
    -x (T = (10 N, 0): a_n = (8/5 - 12) N + 1 = 0, N = 1/10.4; a_t1 = (-6/5 + 34) N - 10 <
    0, along -x): three motions.  So certify refutes (and re-checks), classify says
    "singular" with a witness of 3; with mu = 1/2 the proof holds (below the paradox
    threshold 4/3; the certificate's own limit for this rod is about mu = 1.08)."""
    prob = _rod3d(10.0).with_forces([-10.0, 0.0, 1.0, 0.0, 0.0])
    np.testing.assert_allclose(np.array(ncopt.solvers.cone_route.cone_problem_of(prob).W,
                                        dtype=float),
                               [[1.6, -1.2, 0], [-1.2, 3.4, 0], [0, 0, 4]], atol=1e-12)
    cert = ncopt.certify(prob, time_limit=60)
    assert cert.is_p is False and "3 solutions" in cert.reason and cert.verify()
    s = ncopt.classify(prob, samples=2, time_limit=60)
    assert s.kind == "singular" and 3 in s.counts_lower and not s.counts_exact
    assert s.counts is None and "nothing is claimed" in s.reason and s.verify()
    adv = ncopt.adversarial_loads(prob, samples=2)
    assert not adv.counts_exact and not adv.proven_absent("multiple")
    calm = _rod3d(0.5)
    assert ncopt.certify(calm).is_p is True
    rng = np.random.default_rng(5)
    for _ in range(6):  # proven for every force: the solver agrees, force by force
        sols = ncopt.solve(calm.with_forces(20 * rng.standard_normal(5)))
        assert sols.complete and sols.count == 1
    assert ncopt.certify(_rod3d(1.3)).is_p is None  # not certified, not refuted


def test_classify_of_an_uncertified_scene_respects_its_time_limit():
    """The rod at mu = 1.3 (below the paradox, above the certificate's limit): its own
    force has one motion; classify samples forces and says "undecided" (never regular
    without a proof); with a time limit that the rod's 10^4 sampled forces cannot meet,
    it stops and says so."""
    s = ncopt.classify(_rod3d(1.3), samples=3)
    assert s.kind == "undecided" and s.counts_lower == (1,) and "not met" in s.reason
    s = ncopt.classify(_rod3d(1.3), samples=10_000, time_limit=1.0)
    assert s.kind in ("undecided", "singular") and "time limit stopped" in s.reason


@pytest.mark.slow
def test_solo12_at_rest_certified_and_consistent_with_the_solver():
    """Solo-12 standing (four feet at rest, mu = 1/2): the certificate holds -- one
    solution for every applied force (joint torques, gravity).  At random forces the solver
    must never find two, and the one it verifies (if found within the limit) is proven the
    only one by the same proof (complete by the uniqueness proof, tests/test_cone_unique.py)."""
    from test_cone_scenes import _solo_holding_torques, solo_at_rest

    scene = solo_at_rest()
    _, taus = _solo_holding_torques(scene)
    prob = scene.problem(**taus)
    cert = ncopt.certify(prob, time_limit=30)
    assert cert.is_p is True and cert.verify(time_limit=30)
    rng = np.random.default_rng(0)
    Q0 = prob.mechanics["Q"]
    for _ in range(3):
        sols = ncopt.solve(prob.with_forces(Q0 + rng.standard_normal(Q0.shape[0])),
                           time_limit=5, max_slipping=1)
        assert sols.count <= 1
        assert sols.complete == (sols.count == 1)  # found: the only one (the proof above)
