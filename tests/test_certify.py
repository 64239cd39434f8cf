"""certify(): the principal-minor criterion (Proposition 1) with exact, checkable
certificates and witnesses (issue #3).

Every expected verdict is computed independently: exact principal minors by brute
force (python-flint determinants of every principal submatrix), exact enumeration of
the witness loads' solutions, and for the Painleve-Klein rod our own closed forms.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
from fractions import Fraction

import numpy as np
import pytest
from conftest import PROBLEMS, SICONOS

import ncopt
from ncopt import CertificateMethod as Method
from ncopt.cli import main

KLEIN = PROBLEMS / "painleve_klein.py"


# -- independent references ---------------------------------------------------------------
def exact_minor(M, a) -> Fraction:
    import flint

    a = list(a)
    E = [[Fraction(float(M[i][j])) for j in a] for i in a]
    m = flint.fmpq_mat(len(a), len(a), [flint.fmpq(v.numerator, v.denominator)
                                        for r in E for v in r])
    d = m.det()
    return Fraction(int(d.p), int(d.q))


def brute_is_p(M) -> bool:
    k = len(M)
    return all(exact_minor(M, a) > 0 for s in range(1, k + 1)
               for a in itertools.combinations(range(k), s))


def lcp_of(M) -> ncopt.LCP:
    M = np.asarray(M, dtype=float)
    return ncopt.LCP(M, np.zeros(M.shape[0]))


def check_witness(cert, M=None):
    """The witness, re-checked here with the test's own arithmetic."""
    w = cert.witness
    assert cert.is_p is False and w is not None
    if M is not None:
        assert w.minor == exact_minor(M, w.index_set) and w.minor <= 0
        if w.minimal:
            assert all(exact_minor(M, b) > 0 for s in range(1, len(w.index_set))
                       for b in itertools.combinations(w.index_set, s))
        x = np.array([float(v) for v in w.vector])
        Mx = [sum(Fraction(float(M[i][j])) * w.vector[j] for j in range(len(x)))
              for i in range(len(x))]
        assert any(w.vector) and all(a * b <= 0 for a, b in zip(w.vector, Mx, strict=True))
    assert len(w.solutions) >= 2
    if cert.k <= 16:  # exact enumeration of every basis confirms the count
        sols = ncopt.solve(cert.witness_problem(), method="enumerate")
        assert sols.complete and sols.count >= 2
        found = {tuple(Fraction(v) for v in s.exact) for s in sols.solutions if s.exact}
        if sols.count != math.inf and found:
            for s in w.solutions:
                assert tuple(s.exact_z) in found
    if w.load is not None and w.load_is_exact:
        norm = float(np.linalg.norm(w.load if w.rhs is None else w.rhs))
        # unit norm (within sqrt 2 when a power-of-two scale keeps it exact in floats);
        # a zero minor can force q = 0 (M = [[0]]: only q = 0 has two solutions)
        assert 0.70 <= norm <= 1.42 or (norm == 0 and w.minor == 0)
    assert cert.verify()


def random_matrix(rng, k, kind):
    if kind == "int":
        return rng.integers(-2, 3, (k, k)).astype(float) + np.eye(k) * rng.integers(0, 4)
    if kind == "float":
        return rng.standard_normal((k, k)) + np.eye(k) * rng.uniform(0, 3)
    if kind == "skew":  # P by a positive definite symmetric part, far from diagonal
        K = rng.standard_normal((k, k))
        return np.eye(k) * rng.uniform(0.5, 2) + (K - K.T)
    A = rng.integers(-3, 4, (k, k)).astype(float)  # sparse-ish, many zero minors
    return A * (rng.random((k, k)) < 0.5) + np.eye(k)


# -- exact decisions on borderline matrices -------------------------------------------------
E29, E30 = 2.0 ** -29, 2.0 ** -30
TINY_POS = [[1 + E30, 1 + E29], [1 - E29, 1 - E30]]  # det = 3 * 2^-60
TINY_NEG = [[1 + E29, 1 + E30], [1 - E30, 1 - E29]]  # det = -3 * 2^-60


def test_tiny_2x2_minors_of_three_times_2_to_minus_60_are_decided_exactly():
    assert float(np.linalg.det(TINY_POS)) == 0.0 == float(np.linalg.det(TINY_NEG))
    assert exact_minor(TINY_POS, (0, 1)) == Fraction(3, 2 ** 60)
    for method in ("auto", "exhaustive"):
        pos = ncopt.certify(lcp_of(TINY_POS), method=method)
        neg = ncopt.certify(lcp_of(TINY_NEG), method=method)
        assert pos.is_p is True and pos.verify()
        assert neg.is_p is False and neg.witness.minor == Fraction(-3, 2 ** 60)
        check_witness(neg, TINY_NEG)


#: Every proper principal minor positive (1, 1, 4; 1, 1, 2) and det = m - 4.
SINGULAR_3X3 = [[1.0, 0.0, 1.0], [1.0, 1.0, 2.0], [3.0, 1.0, 4.0]]


def _tiny_3x3(sign: int):
    """SINGULAR_3X3 with m = 4 +- ulp(4): det = +-2^-50, every other minor positive."""
    N = np.array(SINGULAR_3X3)
    N[2, 2] = 4.0 + sign * math.ulp(4.0)
    return N


def _embed(N, k, rng):
    """Block-triangular embedding (minors containing N's block are multiples of N's),
    randomly permuted so that the tiny pivot appears deep in the tree."""
    n = len(N)
    M = np.eye(k) * 3.0
    M[:n, :n] = N
    M[n:, :n] = rng.standard_normal((k - n, n))
    M[n:, n:] += 0.3 * rng.standard_normal((k - n, k - n))
    perm = rng.permutation(k)
    return M[np.ix_(perm, perm)], perm


def test_tiny_3x3_minor_deep_in_the_tree_is_decided_by_balls(rng):
    for sign in (+1, -1):
        N = _tiny_3x3(sign)
        assert all(exact_minor(N, a) > 0 for a in [(0,), (1,), (2,), (0, 1), (0, 2), (1, 2)])
        d = exact_minor(N, (0, 1, 2))
        assert (d > 0) == (sign > 0) and abs(d) < 2.0 ** -48
        M, perm = _embed(N, 9, rng)
        cert = ncopt.certify(lcp_of(M), method="exhaustive")
        assert cert.method is Method.EXHAUSTIVE
        assert cert.is_p is (sign > 0) is brute_is_p(M)
        assert cert.info["doubtful"] > 0  # the float test could not decide: balls did
        if sign < 0:
            block = tuple(sorted(int(np.flatnonzero(perm == i)[0]) for i in range(3)))
            assert cert.witness.index_set == block and cert.witness.minimal
            check_witness(cert, M)
        assert cert.verify()


def test_exactly_zero_minor_deep_in_the_tree_is_decided_in_rationals(rng):
    M, perm = _embed(np.array(SINGULAR_3X3), 9, rng)
    cert = ncopt.certify(lcp_of(M), method="exhaustive")
    assert cert.is_p is False and cert.method is Method.EXHAUSTIVE
    assert cert.info["exact_decided"] > 0  # the balls contained zero: fmpq decided
    block = tuple(sorted(int(np.flatnonzero(perm == i)[0]) for i in range(3)))
    assert cert.witness.index_set == block and cert.witness.minor == 0
    check_witness(cert, M)


@pytest.mark.parametrize("M, index_set, method", [
    ([[1.0, 2.0], [1.0, 2.0]], (0, 1), Method.SMALL_MINORS),
    ([[0.0, 1.0], [1.0, 1.0]], (0,), Method.SMALL_MINORS),
    (SINGULAR_3X3, (0, 1, 2), Method.EXHAUSTIVE),  # found by the tree
])
def test_exactly_zero_minor_means_not_p(M, index_set, method):
    M = np.array(M)
    assert exact_minor(M, index_set) == 0
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is False and cert.method is method
    assert cert.witness.minor == 0 and cert.witness.index_set == index_set
    assert cert.witness.degenerate  # a zero minor forces a pair with z_i = w_i = 0
    check_witness(cert, M)


# -- agreement with brute force ---------------------------------------------------------------
@pytest.mark.parametrize("kind", ["int", "float", "skew", "sparse"])
def test_agrees_with_brute_force_exact_minors_on_random_matrices(rng, kind):
    seen = set()
    for _ in range(60):
        k = int(rng.integers(1, 7))
        M = random_matrix(rng, k, kind)
        truth = brute_is_p(M)
        for method in ("auto", "exhaustive"):
            cert = ncopt.certify(lcp_of(M), method=method)
            assert cert.is_p is truth, (M, cert)
            assert cert.verify()
            seen.add((truth, cert.method))
            if not truth:
                check_witness(cert, M)
    assert any(t for t, _ in seen)
    if kind != "skew":
        assert any(not t for t, _ in seen)


def test_exhaustive_certifies_dense_p_matrices_and_verify_rechecks_exactly(rng):
    for k in (10, 14):
        M = random_matrix(rng, k, "skew")
        cert = ncopt.certify(lcp_of(M), method="exhaustive")
        assert cert.is_p is True and cert.method is Method.EXHAUSTIVE
        assert cert.info["nodes"] == 2 ** k - 1  # every principal minor was decided
        assert cert.verify()
        # an exact P-matrix recheck fails for a tampered matrix
        bad = dataclasses.replace(cert, matrix=((Fraction(-1),) + cert.matrix[0][1:],)
                                  + cert.matrix[1:])
        assert not bad.verify()


def test_early_exit_on_the_first_non_positive_pivot():
    # the 4-cycle I + 2 C: every proper principal minor is 1, det = 1 - 2^4 = -15
    k = 4
    N = np.eye(k) + 2 * np.roll(np.eye(k), 1, axis=1)
    M = np.eye(24) * 2.0
    M[:k, :k] = N
    cert = ncopt.certify(lcp_of(M), method="exhaustive")
    assert cert.is_p is False and cert.witness.index_set == (0, 1, 2, 3)
    assert cert.witness.minor == -15 and cert.witness.minimal
    assert cert.info["nodes"] < 100
    check_witness(cert, M)


def test_non_minimal_failure_is_shrunk_to_a_minimal_set(rng):
    from ncopt.analysis.certificates.exhaustive import minimal_failing_set

    M = np.eye(7) * 2.0
    M[:4, :4] = np.eye(4) + 2 * np.roll(np.eye(4), 1, axis=1)
    rows = [[Fraction(v) for v in r] for r in M]
    assert minimal_failing_set(rows, (0, 1, 2, 3, 5, 6)) == ((0, 1, 2, 3), True)
    # hidden among well-behaved indices, partly past the breadth-first levels
    for idx in ([2, 7, 11, 15], sorted(rng.choice(16, 4, replace=False).tolist())):
        k = 16
        M = np.eye(k) * 2.0 + 0.05 * rng.standard_normal((k, k))
        M[np.ix_(idx, idx)] = np.eye(4) + 2 * np.roll(np.eye(4), 1, axis=1)
        cert = ncopt.certify(lcp_of(M), method="exhaustive")
        assert cert.is_p is False and cert.witness.minimal
        assert exact_minor(M, cert.witness.index_set) < 0
        check_witness(cert, M)


# -- witnesses ---------------------------------------------------------------------------------
def test_witness_for_a_negative_minor_is_nondegenerate(rng):
    count = 0
    for _ in range(200):
        k = int(rng.integers(2, 6))
        M = random_matrix(rng, k, "float")
        cert = ncopt.certify(lcp_of(M), method="exhaustive")
        if cert.is_p is not False or cert.witness.minor == 0:
            continue
        w = cert.witness
        assert w.minimal and not w.degenerate and w.load_is_exact
        assert all(not s.degenerate for s in w.solutions)
        assert abs(float(np.linalg.norm(w.load)) - 1) < 1e-12  # unit norm
        sols = ncopt.solve(ncopt.LCP(M, w.load), method="enumerate")  # the float load itself
        assert sols.count >= 2 and not any(s.degenerate for s in sols.solutions)
        count += 1
    assert count > 50


def test_witness_solutions_are_exact_solutions_of_the_float_load():
    M = np.array([[1.0, 2.0], [3.0, 1.0]])
    cert = ncopt.certify(lcp_of(M))
    w = cert.witness
    assert cert.method is Method.SMALL_MINORS and w.index_set == (0, 1)
    assert w.minor == -5 and w.load_is_exact
    q = [Fraction(v) for v in w.load]
    assert list(w.exact_load) == q
    for s in w.solutions:
        wz = [sum(Fraction(M[i, j]) * s.exact_z[j] for j in range(2)) + q[i] for i in range(2)]
        assert wz == list(s.exact_w)
        assert all(a >= 0 and b >= 0 and a * b == 0 for a, b in zip(s.exact_z, wz, strict=True))
    assert ncopt.solve(ncopt.LCP(M, w.load)).count >= 2


def _tamper(cert):
    w = cert.witness
    s0, s1 = w.solutions[0], w.solutions[1]
    bumped = ncopt.WitnessSolution(exact_z=s0.exact_z, exact_w=tuple(v + 1 for v in s0.exact_w))
    yield dataclasses.replace(cert, is_p=True)
    yield dataclasses.replace(cert, is_p=None)
    yield dataclasses.replace(cert, witness=dataclasses.replace(w, minor=w.minor - 1))
    yield dataclasses.replace(cert, witness=dataclasses.replace(w, minor=Fraction(1)))
    first = next(i for i, v in enumerate(w.vector) if v != 0)  # flipping it breaks x_i (Mx)_i <= 0
    yield dataclasses.replace(cert, witness=dataclasses.replace(
        w, vector=tuple(-v if i == first else v for i, v in enumerate(w.vector))))
    yield dataclasses.replace(cert, witness=dataclasses.replace(
        w, vector=tuple(Fraction(0) for _ in w.vector)))
    yield dataclasses.replace(cert, witness=dataclasses.replace(w, solutions=(s0, s0)))
    yield dataclasses.replace(cert, witness=dataclasses.replace(w, solutions=(bumped, s1)))
    yield dataclasses.replace(cert, witness=dataclasses.replace(
        w, exact_load=tuple(v * 2 for v in w.exact_load)))
    yield dataclasses.replace(cert, witness=dataclasses.replace(w, degenerate=not w.degenerate))
    yield dataclasses.replace(cert, witness=dataclasses.replace(w, index_set=(0, 0)))
    yield dataclasses.replace(cert, witness=None)
    yield dataclasses.replace(cert, method=Method.SYMMETRIC_PD)
    yield dataclasses.replace(cert, problem=lcp_of(np.eye(cert.k)))


@pytest.mark.parametrize("M", [
    [[1.0, 2.0], [3.0, 1.0]],
    [[1.0, 2.0], [1.0, 2.0]],
    # the 3-cycle I - 2C on pairs 1..3: proper minors 1, det 1 - 8 = -7
    [[2.0, 0.0, 0.0, 0.0], [0.0, 1.0, -2.0, 0.0], [0.0, 0.0, 1.0, -2.0], [0.0, -2.0, 0.0, 1.0]],
])
def test_verify_rejects_tampered_certificates(M):
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is False and cert.verify()
    for bad in _tamper(cert):
        assert bad.verify() is False
    # a tampered float load that no longer equals the exact one
    w = cert.witness
    moved = dataclasses.replace(cert, witness=dataclasses.replace(w, load=w.load + 1e-3))
    assert moved.verify() is False


def test_verify_rejects_tampered_p_certificates():
    sym = ncopt.certify(lcp_of([[2.0, 1.0], [-1.0, 2.0]]))
    assert sym.method is Method.SYMMETRIC_PD and sym.verify()
    assert not dataclasses.replace(sym, problem=lcp_of([[2.0, 3.0], [-3.0, -2.0]])).verify()
    assert not dataclasses.replace(sym, is_p=False).verify()
    ex = ncopt.certify(lcp_of([[1.0, 2.0], [-1.0, 1.0]]), method="exhaustive")
    assert ex.method is Method.EXHAUSTIVE and ex.verify()
    # the matrix [[1, 3], [1, 1]] is not P: an exhaustive "True" for it must not verify
    forged = ncopt.certify(lcp_of([[1.0, 3.0], [1.0, 1.0]]))
    assert not dataclasses.replace(ex, problem=forged.problem, matrix=forged.matrix).verify()


# -- sufficient certificates, and honesty when nothing is found --------------------------------
def test_symmetric_pd_certificate_is_exact():
    M = np.array([[1.0, 5.0], [-5.0, 1.0]])  # skew part large, symmetric part I
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is True and cert.method is Method.SYMMETRIC_PD and cert.verify()
    # symmetric part PSD but singular: not enough; <M> = [[1, -3], [-1, 1]] has
    # det -2, so not an H-matrix either, and the exhaustive test decides (det M = 4)
    M = np.array([[1.0, 3.0], [-1.0, 1.0]])  # M + M^T = [[2, 2], [2, 2]]
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is True and cert.method is Method.EXHAUSTIVE
    assert ncopt.certify(lcp_of(M), method="symmetric_pd").is_p is None
    assert ncopt.certify(lcp_of(M), method="h_matrix").is_p is None
    # the same symmetric part, triangular: <M> = [[1, -2], [0, 1]] is an M-matrix, so
    # the cheap H-matrix test certifies it (d = (3, 1) works: 1 * 3 > 2 * 1)
    M = np.array([[1.0, 2.0], [0.0, 1.0]])
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is True and cert.method is Method.H_MATRIX and cert.verify()
    assert ncopt.certify(lcp_of(M), method="exhaustive").method is Method.EXHAUSTIVE


def _diagonally_stable(k, rng):
    """M = E (I + K): D = E^-1 gives D M + M^T D = 2 I, while M + M^T is indefinite."""
    K = rng.standard_normal((k, k))
    E = np.diag(np.geomspace(1.0, 300.0, k))
    return E @ (np.eye(k) + (K - K.T))


def test_diagonal_lmi_certificate_scales_beyond_the_exhaustive_test(rng):
    k = 40
    M = _diagonally_stable(k, rng)
    assert np.linalg.eigvalsh(M + M.T)[0] < 0
    cert = ncopt.certify(lcp_of(M), max_exhaustive_k=10)
    assert cert.is_p is True and cert.method is Method.DIAGONAL_LMI
    assert all(d > 0 for d in cert.diagonal) and cert.verify()
    # tampering with D breaks it
    bad = dataclasses.replace(cert, diagonal=(Fraction(1),) * k)
    assert not bad.verify()
    small = ncopt.certify(lcp_of([[1.0, 10.0], [0.0, 1.0]]), method="diagonal_lmi")
    assert small.is_p is True and small.verify()


def test_too_large_without_a_certificate_is_undecided(rng):
    # the 4-cycle (every proper principal minor 1, det -15) hidden in a dense k = 40
    # matrix: irreducible, not P, so no sufficient certificate can exist
    M = np.eye(40) * 2.0 + 0.02 * rng.standard_normal((40, 40))
    M[:4, :4] = np.eye(4) + 2 * np.roll(np.eye(4), 1, axis=1)
    cert = ncopt.certify(lcp_of(M), max_exhaustive_k=10)
    assert cert.is_p is None and cert.method is Method.NONE and cert.blocks is None
    assert "max_exhaustive_k = 10" in cert.reason and cert.verify()
    forced = ncopt.certify(lcp_of(M), method="exhaustive")
    assert forced.is_p is False and forced.witness.index_set == (0, 1, 2, 3)
    check_witness(forced, M)


def test_reducible_matrix_above_max_exhaustive_k_is_decided_block_by_block():
    # the same 4-cycle inside a k = 40 diagonal matrix (this used to be undecided):
    # blocks {0..3} and 36 singletons, so the 4-pair block gets the exhaustive test
    M = np.eye(40) * 2.0
    M[:4, :4] = np.eye(4) + 2 * np.roll(np.eye(4), 1, axis=1)
    cert = ncopt.certify(lcp_of(M), max_exhaustive_k=10)
    assert cert.is_p is False and cert.method is Method.DECOMPOSED
    assert cert.witness.index_set == (0, 1, 2, 3) and cert.witness.minimal
    assert [b.index_set for b in cert.blocks if b.is_p is False] == [(0, 1, 2, 3)]
    check_witness(cert, M)


def test_auto_above_k_20_tries_the_exhaustive_test_then_the_lmi(rng):
    M = _diagonally_stable(26, rng)  # P, M + M^T indefinite
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is True and cert.method in (Method.EXHAUSTIVE,
                                                 Method.DIAGONAL_LMI)
    if cert.method is Method.DIAGONAL_LMI:
        assert cert.verify()
    # not P: the short exhaustive attempt exits early, the LMI is never solved
    M = np.eye(24) * 2.0 + 0.05 * rng.standard_normal((24, 24))
    idx = [3, 9, 17, 22]
    M[np.ix_(idx, idx)] = np.eye(4) + 2 * np.roll(np.eye(4), 1, axis=1)
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is False and "lmi_status" not in cert.info
    assert exact_minor(M, cert.witness.index_set) < 0 and cert.witness.minimal
    assert cert.verify()


def test_time_limit_gives_an_undecided_verdict(rng):
    # 2^40 - 1 minors: no machine finishes them in 0.01 s (24 pairs once did, on CI)
    M = random_matrix(rng, 40, "skew")
    cert = ncopt.certify(lcp_of(M), method="exhaustive", time_limit=0.01)
    assert cert.is_p is None and "time limit" in cert.reason and cert.verify()
    # zero (the shared convention): stop at the first check, whatever the matrix
    zero = ncopt.certify(lcp_of(np.eye(2)), time_limit=0)
    assert zero.is_p is None and "time limit of 0 s" in zero.reason and zero.verify()


@pytest.mark.parametrize("kwargs, message", [
    ({"method": "guess"}, "method must be one of"),
    ({"max_exhaustive_k": -1}, "max_exhaustive_k must be at least 0"),
    ({"max_exhaustive_k": 2.5}, "max_exhaustive_k must be an integer"),
    ({"time_limit": -1}, "time_limit must be a finite number of seconds >= 0"),
    ({"time_limit": float("nan")}, "time_limit must be a finite number of seconds >= 0"),
    ({"time_limit": True}, "time_limit must be a number of seconds or None"),
    ({"progress": 1}, "progress must be True or False"),
])
def test_bad_options_are_named(kwargs, message):
    with pytest.raises(ncopt.OptionError, match=message):
        ncopt.certify(lcp_of(np.eye(2)), **kwargs)
    with pytest.raises(ncopt.ProblemError, match="obj must be an LCP"):
        ncopt.certify(np.eye(2))


def test_certificate_is_invariant_under_permutation_and_positive_scaling(rng):
    for _ in range(30):
        k = int(rng.integers(2, 6))
        M = random_matrix(rng, k, "float")
        perm = rng.permutation(k)
        D = np.diag(2.0 ** rng.integers(-3, 4, k))  # exact positive scalings
        base = ncopt.certify(lcp_of(M)).is_p
        assert ncopt.certify(lcp_of(M[np.ix_(perm, perm)])).is_p is base
        assert ncopt.certify(lcp_of(D @ M @ D.T)).is_p is base


# -- defining mappings and contact problems ------------------------------------------------------
def test_mapping_is_decided_for_the_exact_A_star():
    # A* = A2 / 3 exactly; its determinant is exactly zero, although the float
    # A1^-1 A2 need not be singular
    A1 = 3.0 * np.eye(2)
    A2 = np.array([[1.0, 2.0], [1.0, 2.0]])
    dm = ncopt.DefiningMapping(A1, A2, [1.0, 1.0])
    cert = ncopt.certify(dm)
    assert cert.is_p is False and cert.witness.minor == 0
    assert cert.matrix == ((Fraction(1, 3), Fraction(2, 3)), (Fraction(1, 3), Fraction(2, 3)))
    w = cert.witness
    assert w.rhs is not None and len(w.exact_rhs) == 2
    for s in w.solutions:  # A1 x - A2 y = B with x = w, y = z
        lhs = [sum(Fraction(A1[i, j]) * s.exact_w[j] - Fraction(A2[i, j]) * s.exact_z[j]
                   for j in range(2)) for i in range(2)]
        assert lhs == list(w.exact_rhs)
    check_witness(cert)
    # a P mapping, decided on A* (not on A2 alone)
    good = ncopt.certify(ncopt.DefiningMapping([[1.0, 1.0], [0.0, 1.0]], [[2.0, 1.0],
                                                                          [0.0, 1.0]], [0, 0]))
    assert good.is_p is True and good.verify()


def test_singular_A1_is_not_uniquely_solvable():
    A1 = np.array([[1.0, 1.0], [1.0, 1.0]])
    dm = ncopt.DefiningMapping(A1, np.eye(2), [0.0, 0.0])
    cert = ncopt.certify(dm)
    assert cert.is_p is False and cert.method is Method.SINGULAR_A1
    assert "A1 is singular" in cert.reason and cert.matrix is None
    w = cert.witness
    assert w.index_set == () and w.minor == 0 and w.load is None and w.load_is_exact
    assert cert.verify()
    sols = ncopt.solve(cert.witness_problem())
    assert sols.count >= 2
    assert not dataclasses.replace(cert, witness=dataclasses.replace(
        w, exact_rhs=tuple(v + 1 for v in w.exact_rhs))).verify()


def _klein(contacts, **p):
    return ncopt.load_scene(KLEIN, contacts=contacts).problem(**p)


def test_contact_problem_witness_names_the_contacts():
    # both bilateral, mu1 + mu2 > 2 b / h: a22* = (2b - h(mu1 + mu2)) / (2b + h(mu2 - mu1)) < 0
    p = dict(phi=0.6, mu1=1.0, mu2=2.5)
    h, b = math.sin(0.6), math.cos(0.6)
    cert = ncopt.certify(_klein(("bilateral", "bilateral"), **p))
    assert cert.is_p is False and cert.pair_names == ("upper", "lower")
    assert cert.witness.contacts == ("lower",) and cert.witness.index_set == (1,)
    a22 = (2 * b - h * (p["mu1"] + p["mu2"])) / (2 * b + h * (p["mu2"] - p["mu1"]))
    assert math.isclose(float(cert.witness.minor), a22, rel_tol=1e-12)
    assert "contacts lower" in cert.reason and "lower" in cert.summary()
    check_witness(cert)
    # the witness load in the scene's terms: B of (2.3) with two solutions
    assert cert.witness.load_is_exact
    dm = _klein(("bilateral", "bilateral"), **p).mapping()
    assert ncopt.solve(ncopt.DefiningMapping(dm.A1, dm.A2, cert.witness.rhs)).count >= 2


def test_contact_problem_without_pairs_and_with_an_eliminated_contact():
    trivial = ncopt.certify(_klein(("bilateral", "bilateral"), mu1=0.0, mu2=0.0))
    assert trivial.is_p is True and trivial.method is Method.NO_PAIRS and trivial.verify()
    one = ncopt.certify(_klein(("bilateral", "unilateral"), mu1=0.0, mu2=0.4))
    assert one.pair_names == ("lower",) and one.k == 1 and one.verify()


# -- the Painleve-Klein rod (section 2): our derivations ------------------------------------------
# From (2.5), qdd_i = (-1)^(i+1)(N1 - N2 - Y) + (b^2/k^2)(N1 + N2) - (bh/k^2)(s mu1|N1| - s mu2|N2|)
# - (b/k^2) M (s = +1 sliding right, -1 left), with the pairs of (1.6) and (2.2), solving
# for x in terms of y (sympy, checked below against the scene's A*), P = k^2 + b^2:
#   both bilateral      a11 = (2b + s h(mu1+mu2)) / D, a22 = (2b - s h(mu1+mu2)) / D,
#                       det = (2b + s h(mu1-mu2)) / D,  D = 2b + s h(mu2-mu1)      (2.8)
#   both unilateral     a11 = (P - s mu1 bh)/k^2, a22 = (P + s mu2 bh)/k^2,
#                       det = 2b(2b + s h(mu2-mu1))/k^2
#   upper unilateral    a11 = 2b(2b + s h(mu2-mu1))/D3, a22 = (P - s mu2 bh)/D3,
#   lower bilateral     det = 2b(2b - s h(mu1+mu2))/D3,  D3 = P + s mu2 bh
#   upper bilateral     a11 = (P + s mu1 bh)/D4, a22 = 2b(2b + s h(mu2-mu1))/D4,
#   lower unilateral    det = 2b(2b + s h(mu1+mu2))/D4,  D4 = P - s mu1 bh
# Sliding left is b -> -b (phi -> pi - phi).  All three positive iff (the margins below):
#   (2.9)   mu1 + mu2 < 2|b|/h                        (for either sliding direction)
#   (2.12)  s mu1 bh < P,  -s mu2 bh < P,  s(mu1 - mu2) bh < 2b^2
#   (2.13)  mu2 |b| h < P, s(mu1 - mu2) bh < 2b^2,  s(mu1 + mu2) bh < 2b^2
#   (2.14)  mu1 |b| h < P, s(mu1 - mu2) bh < 2b^2, -s(mu1 + mu2) bh < 2b^2
# The print's (2.13) lost a "+" and its commas ("mu2|b|h < k^2 b^2 (mu1 - mu2)bh ...").
CASES = {"2.9": ("bilateral", "bilateral"), "2.12": ("unilateral", "unilateral"),
         "2.13": ("unilateral", "bilateral"), "2.14": ("bilateral", "unilateral")}


def margins(case, b, h, k, mu1, mu2, s=1):
    P, B = k * k + b * b, s * b
    return {"2.9": [2 * abs(b) - h * (mu1 + mu2)],
            "2.12": [P - mu1 * B * h, P + mu2 * B * h, 2 * b * b - (mu1 - mu2) * B * h],
            "2.13": [P - mu2 * abs(b) * h, 2 * b * b - (mu1 - mu2) * B * h,
                     2 * b * b - (mu1 + mu2) * B * h],
            "2.14": [P - mu1 * abs(b) * h, 2 * b * b - (mu1 - mu2) * B * h,
                     2 * b * b + (mu1 + mu2) * B * h]}[case]


def derived_minors(case, b, h, k, mu1, mu2, s=1):
    P = k * k + b * b
    if case == "2.9":
        D = 2 * b + s * h * (mu2 - mu1)
        return ((2 * b + s * h * (mu1 + mu2)) / D, (2 * b - s * h * (mu1 + mu2)) / D,
                (2 * b + s * h * (mu1 - mu2)) / D)
    if case == "2.12":
        return ((P - s * mu1 * b * h) / k**2, (P + s * mu2 * b * h) / k**2,
                2 * b * (2 * b + s * h * (mu2 - mu1)) / k**2)
    if case == "2.13":
        D3 = P + s * mu2 * b * h
        return (2 * b * (2 * b + s * h * (mu2 - mu1)) / D3, (P - s * mu2 * b * h) / D3,
                2 * b * (2 * b - s * h * (mu1 + mu2)) / D3)
    D4 = P - s * mu1 * b * h
    return ((P + s * mu1 * b * h) / D4, 2 * b * (2 * b + s * h * (mu2 - mu1)) / D4,
            2 * b * (2 * b + s * h * (mu1 + mu2)) / D4)


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("slide", [1, -1])
def test_painleve_klein_minors_are_our_derivation(case, slide):
    scene = ncopt.load_scene(KLEIN, contacts=CASES[case], slide=slide)
    for l, k, phi, mu1, mu2 in [(1.0, 0.5, 0.6, 0.3, 0.2), (2.0, 1.3, 1.1, 1.1, 0.05),
                                (0.7, 0.2, 2.4, 0.4, 2.5), (1.0, 1.5, 0.3, 2.0, 0.7)]:
        h, b = l * math.sin(phi), l * math.cos(phi)
        want = derived_minors(case, b, h, k, mu1, mu2, slide)
        M = scene.problem(l=l, k=k, phi=phi, mu1=mu1, mu2=mu2).lcp().M
        got = (M[0, 0], M[1, 1], np.linalg.det(M))
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)


GRID_PHI = [0.25, 0.7, 1.2, 1.9, 2.6]  # b > 0 and b < 0
GRID_MU = np.linspace(0.0, 3.0, 7)


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("slide", [1, -1])
def test_painleve_klein_regions_match_the_criteria(case, slide):
    scene = ncopt.load_scene(KLEIN, contacts=CASES[case], slide=slide)
    checked = {True: 0, False: 0}
    for l, k in ((1.0, 0.5), (1.0, 1.4)):
        for phi in GRID_PHI:
            h, b = l * math.sin(phi), l * math.cos(phi)
            for mu1, mu2 in itertools.product(GRID_MU, GRID_MU):
                m = margins(case, b, h, k, mu1, mu2, slide)
                if min(abs(v) for v in m) < 1e-9:
                    continue  # on a boundary: see the exact-boundary test
                want = all(v > 0 for v in m)
                cert = ncopt.certify(scene.problem(l=l, k=k, phi=phi, mu1=mu1, mu2=mu2))
                assert cert.is_p is want, (case, slide, l, k, phi, mu1, mu2, m, cert)
                checked[want] += 1
    assert checked[True] > 20 and checked[False] > 20


def test_painleve_klein_paper_figure_1b_statements():
    # b > 0: (2.12) and (2.14) are the same trapezium; for b < k, (2.13) is the triangle (2.9)
    uu = ncopt.load_scene(KLEIN, contacts=CASES["2.12"])
    bu = ncopt.load_scene(KLEIN, contacts=CASES["2.14"])
    ub = ncopt.load_scene(KLEIN, contacts=CASES["2.13"])
    bb = ncopt.load_scene(KLEIN, contacts=CASES["2.9"])
    for phi, k in ((0.5, 0.3), (0.9, 0.4), (0.7, 1.2)):
        h, b = math.sin(phi), math.cos(phi)
        for mu1, mu2 in itertools.product(np.linspace(0.05, 3.0, 9), repeat=2):
            if min(abs(v) for c in CASES for v in margins(c, b, h, k, mu1, mu2)) < 1e-9:
                continue
            p = dict(phi=phi, k=k, mu1=mu1, mu2=mu2)
            assert ncopt.certify(uu.problem(**p)).is_p is ncopt.certify(bu.problem(**p)).is_p
            if b < k:
                assert (ncopt.certify(ub.problem(**p)).is_p
                        is ncopt.certify(bb.problem(**p)).is_p)


def test_painleve_klein_exact_boundary_is_not_p():
    # b = h = 1, k = 2 (dyadic): both unilateral, mu1 - mu2 = 2b/h exactly -> det A* = 0
    b = h = 1.0
    k2, mu1, mu2 = 4.0, 2.5, 0.5
    G = np.array([[1 + b * b / k2, -1 + b * b / k2], [-1 + b * b / k2, 1 + b * b / k2]])
    H = b * h / k2 * np.array([[-mu1, mu2], [-mu1, mu2]])
    prob = ncopt.ContactProblem.from_matrices(G, H, [0.0, 0.0], "unilateral",
                                              contact_names=("upper", "lower"))
    cert = ncopt.certify(prob)
    assert cert.is_p is False and cert.witness.minor == 0
    assert cert.witness.contacts == ("upper", "lower")
    assert derived_minors("2.12", b, h, 2.0, mu1, mu2)[2] == 0.0
    check_witness(cert)
    # and just inside: mu1 a little smaller -> P
    H2 = b * h / k2 * np.array([[-(mu1 - 2 ** -40), mu2], [-(mu1 - 2 ** -40), mu2]])
    inside = ncopt.ContactProblem.from_matrices(G, H2, [0.0, 0.0], "unilateral")
    assert ncopt.certify(inside).is_p is True


# -- the command line ------------------------------------------------------------------------
def test_cli_certify_text(capsys):
    assert main(["certify", str(KLEIN), "--set", "mu1=1.0", "--set", "mu2=2.5"]) == 0
    out = capsys.readouterr().out
    assert "NOT uniquely solvable" in out and "the principal minor on contacts lower" in out
    assert "verified independently in exact arithmetic: yes" in out
    assert "solution 2" in out
    assert main(["certify", str(KLEIN)]) == 0
    assert "is a P-matrix" in capsys.readouterr().out


def test_cli_certify_json(capsys):
    assert main(["certify", str(KLEIN), "--option", "contacts=unilateral,unilateral",
                 "--set", "mu1=2.9", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["is_p"] is False and data["verified"] is True
    assert data["witness"]["contacts"] == ["upper"]
    assert len(data["witness"]["solutions"]) >= 2
    assert Fraction(data["witness"]["exact_minor"]) < 0
    assert data["pair_names"] == ["upper", "lower"]


def test_cli_certify_siconos_file(capsys):
    assert main(["certify", str(SICONOS / "lcp_exp_murty.dat"), "--json",
                 "--method", "exhaustive"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["is_p"] is True and data["method"] == "exhaustive" and data["verified"]
    assert main(["certify", str(SICONOS / "lcp_CPS_1.dat")]) == 0
    out = capsys.readouterr().out
    assert "NOT uniquely solvable" in out and "degenerate" in out


@pytest.mark.parametrize("argv, fragment", [
    (["certify", "problems/none.py"], "does not exist"),
    (["certify", str(KLEIN), "--set", "mu1=abc"], "--set mu1 must be a real number"),
    (["certify", str(KLEIN), "--max-exhaustive-k", "-3"], "max_exhaustive_k must be"),
    (["certify", str(KLEIN), "--time-limit", "-1"], "--time-limit must be a finite number"),
    (["certify", str(SICONOS / "lcp_CPS_1.dat"), "--set", "a=1"], "apply to scene modules"),
])
def test_cli_certify_bad_input_exits_2_with_one_line(capsys, argv, fragment):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1 and "Traceback" not in err


# -- larger k ---------------------------------------------------------------------------------
@pytest.mark.slow
def test_exhaustive_at_k_22_and_ball_recheck(rng):
    M = random_matrix(rng, 22, "skew")
    cert = ncopt.certify(lcp_of(M), method="exhaustive")
    assert cert.is_p is True and cert.info["nodes"] == 2 ** 22 - 1
    assert cert.verify()  # k > exact_limit: the reversed-order rigorous re-run
    # The exact integer tree at k = 18, the largest k verify() uses it for by default
    # (the same code, batch splitting included, takes minutes at k = 22 in Python
    # integers): it accepts a true certificate and rejects one forged for a matrix
    # whose only non-positive minor is a 3 x 3 one of -2^-50 deep in the tree.
    M18 = random_matrix(rng, 18, "skew")
    c18 = ncopt.certify(lcp_of(M18), method="exhaustive")
    assert c18.is_p is True and c18.verify()
    N, perm = _embed(_tiny_3x3(-1), 18, rng)
    block = [int(np.flatnonzero(perm == i)[0]) for i in range(3)]
    assert exact_minor(N, sorted(block)) < 0  # the planted minor, exactly
    forged = dataclasses.replace(c18, problem=lcp_of(N), matrix=tuple(
        tuple(Fraction(float(v)) for v in row) for row in N))
    assert not forged.verify()
    assert ncopt.certify(lcp_of(N), method="exhaustive").is_p is False


# -- results as data (strict JSON, issue 10.2) ---------------------------------------------
def _strict(d):
    """Round-trip through strict JSON (no NaN/Infinity accepted)."""
    return json.loads(json.dumps(d, allow_nan=False))


def test_witness_as_dict_is_strict_json_with_exact_strings_and_0_based_indices():
    M = np.array([[2.0, 0.0, 0.0], [0.0, 1.0, 2.0], [0.0, 3.0, 1.0]])
    cert = ncopt.certify(lcp_of(M))
    w = cert.witness
    d = _strict(cert.as_dict())
    assert d["is_p"] is False and d["method"] == cert.method.value
    assert d["k"] == 3 and d["pair_names"] is None
    wd = d["witness"]
    # the failing set is {1, 2} (det [[1, 2], [3, 1]] = -5): 0-based, beside null names
    assert wd["index_set"] == [1, 2] and wd["contacts"] is None
    assert Fraction(wd["exact_minor"]) == w.minor == -5 and wd["minor"] == -5.0
    assert [Fraction(v) for v in wd["exact_vector"]] == list(w.vector)
    assert [Fraction(v) for v in wd["exact_load"]] == list(w.exact_load)
    assert wd["load"] == [float(v) for v in w.load]
    assert wd["rhs"] is None and wd["exact_rhs"] is None  # a plain LCP has no B of (2.3)
    assert len(wd["solutions"]) == len(w.solutions) >= 2
    for sd, s in zip(wd["solutions"], w.solutions, strict=True):
        assert [Fraction(v) for v in sd["exact_z"]] == list(s.exact_z)
        assert [Fraction(v) for v in sd["exact_w"]] == list(s.exact_w)
        assert sd["z"] == [float(v) for v in s.exact_z] and sd["degenerate"] is s.degenerate
        assert sd == _strict(s.as_dict())
    assert [[Fraction(v) for v in r] for r in d["exact_matrix"]] == [list(r) for r in
                                                                      cert.matrix]
    assert d["diagonal"] is None and d["exact_diagonal"] is None
    # the one-line texts name the same failing set
    assert "pairs [1, 2]" in w.summary() and "-5" in w.summary()
    assert "pairs [1, 2]" in cert.summary() and d["summary"] == cert.summary()
    assert w.solutions[0].summary().startswith("z = (")


def test_contact_problem_as_dict_puts_contact_names_beside_indices():
    cert = ncopt.certify(_klein(("bilateral", "bilateral"), phi=0.6, mu1=1.0, mu2=2.5))
    d = _strict(cert.as_dict())
    assert d["pair_names"] == ["upper", "lower"]
    assert d["witness"]["index_set"] == [1] and d["witness"]["contacts"] == ["lower"]
    B = [Fraction(v) for v in d["witness"]["exact_rhs"]]
    assert B == list(cert.witness.exact_rhs) and len(d["witness"]["rhs"]) == 2
    assert "contacts lower" in cert.witness.summary()


def test_singular_A1_and_undecided_and_diagonal_as_dict():
    sing = ncopt.certify(ncopt.DefiningMapping([[1.0, 1.0], [1.0, 1.0]], np.eye(2), [0, 0]))
    d = _strict(sing.as_dict())
    assert d["method"] == "singular_a1" and d["matrix"] is None and d["exact_matrix"] is None
    assert d["witness"]["index_set"] == [] and d["witness"]["load"] is None
    assert d["witness"]["exact_load"] is None and len(d["witness"]["exact_rhs"]) == 2
    assert "A1 is singular" in sing.witness.summary()
    und = ncopt.certify(lcp_of(random_matrix(np.random.default_rng(5), 40, "skew")),
                        method="exhaustive", time_limit=0.01)
    d = _strict(und.as_dict())
    assert d["is_p"] is None and d["witness"] is None and d["method"] == "none"
    M = np.array([[1.0, 10.0], [0.0, 1.0]])
    lmi = ncopt.certify(lcp_of(M), method="diagonal_lmi")
    d = _strict(lmi.as_dict())
    assert [Fraction(v) for v in d["exact_diagonal"]] == list(lmi.diagonal)
    assert d["diagonal"] == [float(v) for v in lmi.diagonal]


def test_values_beyond_the_float_range_are_null_beside_their_exact_strings():
    big, tiny = Fraction(2) ** 1100, Fraction(1, 2 ** 1100)
    s = ncopt.WitnessSolution(exact_z=(big, Fraction(0)), exact_w=(Fraction(0), -tiny + tiny))
    d = _strict(s.as_dict())
    assert d["z"] == [None, 0.0] and Fraction(d["exact_z"][0]) == big
    assert "~1e331" in s.summary()  # the order of magnitude, not "inf"
    d = _strict(ncopt.WitnessSolution(exact_z=(tiny,), exact_w=(Fraction(0),)).as_dict())
    assert d["z"] == [0.0] and Fraction(d["exact_z"][0]) == tiny
