"""The physical criterion (sticking contacts) through the one Certificate: its type and
fields, load spaces of any dimension through the one arrangement engine, and the time
limit.

Two rods at rest, each with one end on the floor (``problems/rod_at_rest.py`` twice,
far apart), make a load space of dimension 4: each rod's contact-space loads span
``Jf C^-1 Q`` over its own applied forces Q (``Jf`` is 2 x 3 of rank 2 per rod).  The
bodies do not interact (block-diagonal mass matrix, each contact on one body), so a
solution of the pair is a pair of solutions, and the loads of the two rods vary
independently: the physical count at a load (B1, B2) is ``n1(B1) n2(B2)`` and the count
spectrum of the pair is ``{a b : a, b in S1}``, S1 the spectrum of one rod.  For one rod
at theta = 1.1 the spectrum is (1, 3) above the Painleve bound (1/3 + cos^2) / (sin cos)
~ 1.34 (mu = 2; tests/test_sticking.py derives the bound) and (1,) below it.
"""

from __future__ import annotations

import math
import time

import casadi as ca
import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.solvers.physical import physical_solutions


@pytest.fixture(scope="module")
def rod():
    return ncopt.load_scene(PROBLEMS / "rod_at_rest.py")


def _two_rods():
    P = ncopt.Parameters({"l": 1.0, "k": 1.0 / math.sqrt(3.0), "theta": 1.1, "mu": 2.0,
                          "g": 9.81, "m": 1.0},
                         positive=("l", "k", "m"), nonnegative=("mu", "g"), loads=("g",))
    l, k, theta, m = P["l"], P["k"], P["theta"], P["m"]
    names = ("x1", "y1", "a1", "x2", "y2", "a2")
    q = [ca.SX.sym(n) for n in names]
    qd = [ca.SX.sym(n + "dot") for n in names]
    T = sum(0.5 * m * (qd[3 * i] ** 2 + qd[3 * i + 1] ** 2) + 0.5 * m * k ** 2 * qd[3 * i + 2] ** 2
            for i in range(2))
    contacts = [ncopt.Contact(f"floor{i + 1}", gap=q[3 * i + 1] - l * ca.sin(q[3 * i + 2]),
                              kind="unilateral", mu=P["mu"],
                              tangent=q[3 * i] - l * ca.cos(q[3 * i + 2])) for i in range(2)]
    return ncopt.Scene.from_mechanics(
        name="two_rods", parameters=P, coordinates=ca.vertcat(*q), velocities=ca.vertcat(*qd),
        kinetic_energy=T, forces=ca.vertcat(0, -m * P["g"], 0, 0, -m * P["g"], 0),
        contacts=contacts,
        state={"q": [0, l * ca.sin(theta), theta, 3, l * ca.sin(theta), theta], "qdot": [0] * 6})


@pytest.fixture(scope="module")
def two_rods():
    return _two_rods()


def test_the_physical_certificate_is_the_one_certificate(rod):
    cert = ncopt.certify(rod.problem(theta=1.1, mu=2.0))
    assert type(cert) is ncopt.Certificate
    assert cert.criterion is ncopt.Criterion.PHYSICAL
    assert cert.method is ncopt.CertificateMethod.PHYSICAL_MODES
    assert isinstance(cert.spectrum, ncopt.PhysicalSpectrum) and cert.spectrum.counts == (1, 3)
    w = cert.witness
    assert type(w) is ncopt.Witness and w.physical
    # the principal-minor fields do not apply: None
    assert (w.index_set, w.minor, w.vector, w.load, w.solutions) == (None,) * 5
    assert cert.is_p is False and w.count == 3 and w.solved.count == 3 and cert.verify()
    d = cert.as_dict()
    assert d["criterion"] == "physical" and d["counts"] == [1, 3] and d["witness"]["count"] == 3
    # the P-matrix criterion keeps its name on the same type
    lcp = ncopt.certify(ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [0.0, 0.0]))
    assert type(lcp) is ncopt.Certificate and lcp.criterion is ncopt.Criterion.P_MATRIX
    assert lcp.spectrum is None and lcp.as_dict()["criterion"] == "p_matrix"


def test_a_tampered_physical_witness_fails_to_verify(rod):
    import dataclasses

    cert = ncopt.certify(rod.problem(theta=1.1, mu=2.0))
    wrong = dataclasses.replace(cert.witness, count=2)
    assert not dataclasses.replace(cert, witness=wrong).verify()
    assert not dataclasses.replace(cert, is_p=True, witness=None).verify()


@pytest.mark.slow
def test_a_four_dimensional_load_space_is_enumerated_and_agrees_with_brute_force(rod,
                                                                               two_rods):
    prob = two_rods.problem(mu=2.0)
    assert ncopt.as_problem(prob).load_space.dimension == 4
    one = ncopt.certify(rod.problem(theta=1.1, mu=2.0)).spectrum.counts
    assert one == (1, 3)
    cert = ncopt.certify(prob)
    spec = cert.spectrum
    # enumerated, not refused or sampled: every cell counted
    assert spec.dimension == 4 and spec.exact and spec.counts is not None
    assert spec.counts == tuple(sorted({a * b for a in one for b in one}))  # (1, 3, 9)
    assert cert.is_p is False and cert.witness.count == 9 and cert.verify()
    # brute force over loads: exact mode visits at random (generic: off every facet
    # hyperplane with probability 1) loads B = V t of the space, t the exact values of
    # random floats
    from ncopt.lcp.exact import fmpq_of

    space = prob.load_space()
    rng = np.random.default_rng(5)
    seen = set()
    for _ in range(60):
        t = [fmpq_of(v) for v in rng.standard_normal(4)]
        seen.add(physical_solutions(prob, space.load(t), ranges=False).count)
    assert seen <= set(spec.counts) and 1 in seen


def test_time_limit_cuts_a_physical_certify_short_and_undecided(two_rods):
    # theta = 1.05: a problem no other test has analysed (the mode systems are cached)
    prob = two_rods.problem(mu=1.0, theta=1.05)
    t0 = time.perf_counter()
    cert = ncopt.certify(prob, time_limit=0.05)
    elapsed = time.perf_counter() - t0
    assert cert.is_p is None and cert.witness is None
    assert "time limit of 0.05 s" in cert.reason
    assert elapsed < 0.05 + 1.0
    assert cert.verify() is True  # an undecided certificate claims nothing
    sing = ncopt.classify(prob, time_limit=0.05)
    assert sing.kind == "undecided" and sing.counts is None
    adv = ncopt.adversarial_loads(prob, time_limit=0.05)
    assert adv.counts is None and not adv.counts_exact


def test_vary_is_refused_for_the_physical_criterion(rod):
    with pytest.raises(ncopt.OptionError, match="vary must be None"):
        ncopt.adversarial_loads(rod.problem(), vary=("g",))
