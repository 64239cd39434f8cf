"""Witnesses that lie in singular blocks: certify refutes exactly at a threshold.

Physical criterion (sticking contacts): in a mode whose linear system is singular the
solutions are not ``v = S t``; exactly at the one-contact bound mu = a / |b| such a mode
carries a continuum, and certify must find it (a load with a continuum), exactly.
Principal-minor criterion (LCP, defining mapping): a witness whose only failing minors
are zero (a zero row, a zero diagonal entry, a singular block with every proper minor
positive) must be found too, checked here against exact enumeration at loads derived
by hand, and certify must never say False for a P-matrix.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from test_audit_sticking import _ladder, _pivot, _pivot_solutions, _rod_end

import ncopt

HALF = Fr(1, 2)


def _delassus(p, q, k2, m):
    """The rod end of tests/test_audit_sticking.py: A = centre - R(phi)(p, q) on the floor
    (n = (0, 1), t = (1, 0)), mass m, k^2 = k2, at phi = 0.  dA/dphi = -R'(0)(p, q) =
    (q, -p), so J = (0, 1, -p), T = (1, 0, q) and C^-1 = diag(1, 1, 1 / k2) / m:
        a = W_NN = (1 + p^2 / k2) / m,  b = W_NT = -p q / (k2 m),
        c = W_TT = (1 + q^2 / k2) / m,
    the bound mu* = a / |b| = (k2 + p^2) / (p q)."""
    a = (1 + p * p / k2) / m
    b = -p * q / (k2 * m)
    c = (1 + q * q / k2) / m
    return a, b, c, a / abs(b)


# dyadic data (every value a float exactly), and one geometry whose data are not floats
GEOMETRIES = [(HALF, 1, Fr(1, 4), 1), (HALF, Fr(3, 4), HALF, 1), (1, HALF, 1, 2),
              (Fr(1, 3), Fr(2, 3), Fr(1, 5), 3)]


@pytest.mark.parametrize("p, q, k2, m", GEOMETRIES)
def test_rod_end_is_refuted_exactly_at_the_bound_by_a_continuum(p, q, k2, m):
    """At mu = mu* (:func:`_delassus`), with aN = a N + b F + c_N and aT = b N + c F + c_T:
    closed and slipping backwards (F = +mu N) gives aN = (a - |b| mu) N + c_N = c_N for
    every N, and aT = (b + c mu) N + c_T with b + c mu = (a c - b^2) / |b| > 0.  So the
    only continuum is c_N = 0, c_T < 0: every N in [0, N*], N* = -c_T / (b + c mu), with
    F = mu N (slipping backwards below N*, sticking at the cone's edge at N*).  The other
    modes are nonsingular 2 x 2 or 1 x 1 systems (stick: W positive definite; slip
    forwards: a + |b| mu > 0; open: N = F = 0), so no load has two isolated solutions
    (tests/test_sticking.py: two or more iff mu > a / |b|).  The witness must be that:
    B = (c_N, c_T, 0) of (2.3) (A1 = I) with c_N = 0 and c_T < 0, count inf, and two
    exact solutions of (2.3) at B with different N, each with F = mu N."""
    p, q, k2, m = (Fr(v) for v in (p, q, k2, m))
    a, b, c, bound = _delassus(p, q, k2, m)
    prob = _rod_end().problem(p=p, q=q, k2=k2, m=m, mu=bound)
    cert = ncopt.certify(prob)
    assert cert.is_p is False, cert.reason
    w = cert.witness
    assert w.count == math.inf and cert.verify()
    cN, cT, kappa = w.exact_rhs
    assert cN == 0 and cT < 0 and kappa == 0
    # the exact evidence: (x, y) of (2.3) with y = (N, lambda = mu N + F, aT-)
    exact = prob.mapping().exact
    A1, A2 = ([[Fr(str(v)) for v in row] for row in X.entries] for X in (exact.A1, exact.A2))
    Ns = set()
    for s in w.solutions:
        x, y = list(s.exact_w), list(s.exact_z)
        assert all(v >= 0 for v in x + y) and all(u * v == 0 for u, v in zip(x, y, strict=True))
        assert [sum(A1[i][j] * x[j] - A2[i][j] * y[j] for j in range(3))
                for i in range(3)] == list(w.exact_rhs)
        N, F = y[0], y[1] - bound * y[0]
        assert F == bound * N and 0 <= N <= -cT / (b + c * bound)
        Ns.add(N)
    assert len(Ns) == 2
    # the forces solved again, on the exact mechanism (with_forces keeps the exact data,
    # also for the geometry whose data are not floats): the continuum N in [0, N*]
    sols = w.solved
    assert sols.count == math.inf and sols.complete
    top = -cT / (b + c * bound)
    ends = sorted(tuple(s.reactions) + tuple(s.tangential_reactions) for s in sols)
    assert ends == [(0.0, 0.0), (float(top), float(bound * top))]


@pytest.mark.parametrize("p, q, k2, m", GEOMETRIES[:3])
def test_rod_end_just_below_the_bound_stays_proven_and_above_is_refuted(p, q, k2, m):
    """Below mu*: one solution for every force (True, re-checked by verify); above it a
    load with two or more (the cells' witness, tests/test_sticking.py)."""
    *_, bound = _delassus(*(Fr(v) for v in (p, q, k2, m)))
    rod = _rod_end()
    below = ncopt.certify(rod.problem(p=p, q=q, k2=k2, m=m, mu=bound - Fr(1, 2**20)))
    assert below.is_p is True and below.verify()
    above = ncopt.certify(rod.problem(p=p, q=q, k2=k2, m=m, mu=bound + Fr(1, 2**20)))
    assert above.is_p is False and above.witness.count >= 2 and above.verify()


@pytest.mark.parametrize("q", [HALF, 1, 2, 3])
def test_ladder_with_a_smooth_floor_is_refuted_exactly_at_its_derived_bound(q):
    """tests/test_audit_sticking.py derives, for the ladder on a smooth floor (mu1 = 0)
    with the wall sticking, the bound min(a / |b|, a' / |b'|) on mu2 (p = 1: q = 1/2 ->
    3/2, 1 -> 5/4, 2 -> 11/8, 3 -> 7/4), each the one-contact bound of the wall alone
    (floor open) or after eliminating N_A (floor closed).  Exactly at it, as for the rod
    end above, the wall's closed slipping mode is singular and carries a continuum: a
    load whose c_N (of the relevant effective contact) is 0.  certify must refute with
    that continuum, re-checked by verify (it said None)."""
    p, q = Fr(1), Fr(q)
    a, b = 1 + 2 * q * q, 2 * p * q
    a2, b2 = a - (2 * p * q) ** 2 / (1 + 2 * p * p), 4 * p * q / (1 + 2 * p * p)
    cert = ncopt.certify(_ladder().problem(p=p, q=q, mu1=0, mu2=min(a / b, a2 / b2)))
    assert cert.is_p is False and cert.witness.count == math.inf and cert.verify()
    assert len(cert.witness.solutions) == 2


@pytest.mark.parametrize("pars", [{}, dict(muA=Fr(1, 4), muB=Fr(3, 4), w=-1),
                                  dict(muA=1, muB=1, w=2)])
def test_pivoting_rod_with_a_singular_mode_off_the_physical_loads_is_proven(pars):
    """The pivoting rod of tests/test_audit_sticking.py (A sticking and turning about it at
    w, B sliding on the wall): its combination A sticking, B closed is singular, and
    consistent only if xdd = -w^2 p = w^2 p, i.e. where the velocity terms' coefficient
    t_offset of the load is 0 -- never at a physical load (t_offset > 0).  So the cells of
    the other modes decide: certify proves one solution for every applied force (it said
    None) and verify re-decides it.  Cross-check: the exact Newton-Euler enumeration
    (:func:`_pivot_solutions`) has one solution at 150 seeded random loads (g, P, M)."""
    import random

    from ncopt.analysis.certificates._physical_modes import mode_analysis

    prob = _pivot().problem(**pars)
    an = mode_analysis(prob)
    assert an.singular and not an.full_singular
    e = tuple(int(i == an.offset) for i in range(an.dimension))
    assert e in an.hyperplanes
    cert = ncopt.certify(prob)
    assert cert.is_p is True and cert.verify(), cert.reason
    base = dict(p=1, muA=HALF, muB=HALF, m=1, k2=HALF, w=1) | pars
    rnd = random.Random(7)
    for _ in range(150):
        g, P, M = (Fr(rnd.randint(-20, 20), rnd.randint(1, 5)) for _ in range(3))
        assert len(_pivot_solutions(g=g, P=P, M=M, **base)) == 1


def test_pivoting_rod_with_three_solutions_stays_refuted():
    """A draw of tests/test_audit_sticking.py whose exact enumeration has 3 solutions."""
    cert = ncopt.certify(_pivot().problem(p=HALF, muA=Fr(3, 2), muB=Fr(9, 2), k2=Fr(1, 16)))
    assert cert.is_p is False and cert.witness.count == 3 and cert.verify()
    assert len(_pivot_solutions(p=HALF, muA=Fr(3, 2), muB=Fr(9, 2), m=1, k2=Fr(1, 16), g=1,
                                P=Fr(5, 2), M=Fr(5, 2), w=1)) == 3


def test_the_singular_mode_itself_carries_the_continuum():
    """The search in the singular mode alone (``singular_witness``): at mu* = 1 (p = 1/2,
    q = 1, k2 = 1/4) the mode closed and slipping backwards, all of (N, lambda, aT-)
    unknown, has the matrix -A2 = [[-4, 2, 0], [7, -5, -1], [-2, 1, 0]] (rows 1 and 3
    proportional: singular), null vector (1, 2, -3).  Both exact points it returns lie
    in that mode (x = 0), so the segment between them -- here their midpoint, a third N
    -- solves (2.3) too: a continuum, derived from convexity, not from the solver."""
    from ncopt.analysis.certificates._physical_modes import physical_key, singular_witness, solves

    prob = _rod_end().problem(mu=1)
    t, B, count, points = singular_witness(prob)
    assert count == math.inf and points is not None
    (x1, y1), (x2, y2) = points
    assert not any(x1) and not any(x2)
    mid = tuple([(u + v) / 2 for u, v in zip(a, b, strict=True)] for a, b in ((x1, x2), (y1, y2)))
    assert solves(prob, B, *mid)
    keys = {physical_key(prob, x1, y1), physical_key(prob, x2, y2), physical_key(prob, *mid)}
    assert len(keys) == 3


def test_a_tampered_singular_witness_fails_to_verify():
    import dataclasses

    cert = ncopt.certify(_rod_end().problem(mu=1))
    w = cert.witness
    assert cert.is_p is False and cert.verify()
    twice = dataclasses.replace(w, solutions=(w.solutions[0], w.solutions[0]))
    assert not dataclasses.replace(cert, witness=twice).verify()
    s = w.solutions[1]
    moved = dataclasses.replace(s, exact_z=tuple(v + 1 for v in s.exact_z))
    assert not dataclasses.replace(
        cert, witness=dataclasses.replace(w, solutions=(w.solutions[0], moved))).verify()
    finite = dataclasses.replace(w, count=2)  # the recount says a continuum
    assert not dataclasses.replace(cert, witness=finite).verify()
    d = cert.as_dict()["witness"]
    assert d["continuum"] is True and len(d["exact_solutions"]) == 2


# -- the principal-minor criterion: witnesses in singular principal blocks --------------------
def _minors(M):
    """Every principal minor of an integer matrix, exactly (flint)."""
    import flint

    k = len(M)
    out = {}
    for r in range(1, k + 1):
        for a in itertools.combinations(range(k), r):
            d = flint.fmpq_mat([[int(M[i][j]) for j in a] for i in a]).det()
            out[a] = Fr(int(d.p), int(d.q))
    return out


def _count(M, q):
    sols = ncopt.solve(ncopt.LCP(np.array(M, dtype=float), np.array(q, dtype=float)),
                       method="enumerate")
    assert sols.complete
    return sols.count


def test_zero_row_witness_has_the_derived_load():
    """M = [[0, 0], [1, 2]]: w_0 = q_0 whatever z, so a load with two solutions needs
    q_0 = 0 (q_0 > 0 forces z_0 = 0 and then w_1 = 2 z_1 + q_1 has one solution; q_0 < 0
    none); with q_0 = 0 and q_1 >= 0 every z = (s, 0) solves: a continuum.  Enumeration
    agrees at the derived loads and at the witness's."""
    M = [[0, 0], [1, 2]]
    cert = ncopt.certify(ncopt.LCP(np.array(M, float), np.zeros(2)))
    assert cert.is_p is False and cert.verify()
    w = cert.witness
    assert w.index_set == (0,) and w.minor == 0 and w.exact_load[0] == 0
    assert _count(M, w.load) == math.inf
    assert _count(M, [0, 1]) == math.inf and _count(M, [1, -1]) == 1 and _count(M, [-1, 1]) == 0


@pytest.mark.parametrize("perm", [(0, 1, 2, 3, 4), (4, 2, 0, 3, 1), (3, 4, 1, 0, 2)])
def test_singular_block_with_positive_proper_minors_inside_a_p_matrix(perm):
    """A = [[1, -1, 0], [0, 1, -1], [-1, 0, 1]]: diagonal 1, 2 x 2 minors 1, det A = 0
    (null vector (1, 1, 1)); M = [[A, 0], [C, P]] with C >= 0 and P = [[2, 1], [-1, 2]]
    (a P-matrix) is block triangular, so its minors are products of the blocks': all
    positive except those containing all of A, which are 0 -- the only witness is that
    singular block.  With q = (0, 0, 0, 1, 1): z = s (1, 1, 1, 0, 0) gives w_A = 0 and
    w_P = s C (1, 1, 1) + 1 > 0, a continuum; with q > 0 only z = 0.  The same M in the
    mapping (2.3) with A1 = diag(2, 1, 1/2, 1, 4), A2 = A1 M (A* = M)."""
    A = [[1, -1, 0], [0, 1, -1], [-1, 0, 1]]
    C = [[1, 0, 2], [0, 1, 1]]
    P = [[2, 1], [-1, 2]]
    M0 = [A[i] + [0, 0] for i in range(3)] + [C[i] + P[i] for i in range(2)]
    M = [[M0[perm[i]][perm[j]] for j in range(5)] for i in range(5)]
    minors = _minors(M)
    bad = {a for a, v in minors.items() if v <= 0}
    assert bad and all(minors[a] == 0 for a in bad)
    assert all({perm.index(i) for i in range(3)} <= set(a) for a in bad)
    q0 = [0, 0, 0, 1, 1]
    q = [q0[perm[i]] for i in range(5)]
    assert _count(M, q) == math.inf and _count(M, [1] * 5) == 1
    cert = ncopt.certify(ncopt.LCP(np.array(M, float), np.zeros(5)))
    assert cert.is_p is False and cert.verify()
    assert set(cert.witness.index_set) == {perm.index(i) for i in range(3)}
    assert cert.witness.minor == 0 and _count(M, cert.witness.load) >= 2
    A1 = np.diag([2.0, 1.0, 0.5, 1.0, 4.0])
    dm = ncopt.DefiningMapping(A1, A1 @ np.array(M, float), np.zeros(5))
    dcert = ncopt.certify(dm)
    assert dcert.is_p is False and dcert.verify() and dcert.witness.minor == 0
    again = ncopt.solve(ncopt.DefiningMapping(A1, A1 @ np.array(M, float), dcert.witness.rhs),
                        method="enumerate")
    assert again.complete and again.count >= 2


def test_random_matrices_with_singular_blocks_agree_with_the_exact_minors():
    """Random integer matrices (k = 2..4, entries in {-1, 0, 1, 2}, many with zero
    minors) and block-triangular ones with a zero row or a rank-1 2 x 2 block: certify
    says True exactly when every principal minor is positive, and a False comes with a
    witness load that exact enumeration finds two or more solutions for."""
    rng = np.random.default_rng(2026)
    cases = []
    for _ in range(60):
        k = int(rng.integers(2, 5))
        cases.append(rng.integers(-1, 3, size=(k, k)).tolist())
    for _ in range(30):  # a P block (diagonally dominant) beside a singular one
        P = (np.diag([3, 3]) + rng.integers(-1, 2, size=(2, 2))).tolist()
        u, v = rng.integers(1, 3, size=2), rng.integers(-2, 3, size=2)
        S = np.outer(u, v).tolist() if rng.random() < 0.5 else [[0, 0], [1, 2]]
        C = rng.integers(0, 2, size=(2, 2)).tolist()
        cases.append([P[0] + [0, 0], P[1] + [0, 0], C[0] + S[0], C[1] + S[1]])
    zero_only = 0
    for M in cases:
        minors = _minors(M)
        is_p = all(v > 0 for v in minors.values())
        zero_only += not is_p and min(minors.values()) == 0
        cert = ncopt.certify(ncopt.LCP(np.array(M, float), np.zeros(len(M))))
        assert cert.is_p is is_p, (M, cert.reason)
        assert cert.verify()
        if not is_p:
            assert minors[tuple(sorted(cert.witness.index_set))] == cert.witness.minor <= 0
            assert _count(M, cert.witness.load) >= 2, M
    assert zero_only >= 20  # the singular-block cases are really exercised
