"""certify() at scale (issue 12.3): block-triangular decomposition, the exact H-matrix
test, time limits and progress inside every strategy, and the float-range edges.

Expected verdicts are derived independently: exact principal minors by brute force
(python-flint determinants of every principal submatrix of every block), reachability
by boolean matrix powers (not scipy's components), exact enumeration of witness loads,
and for the non-diagonally-stable block an exact dual certificate (below).
"""

from __future__ import annotations

import dataclasses
import itertools
from fractions import Fraction

import numpy as np
import pytest
from test_certify import brute_is_p, check_witness, exact_minor, lcp_of, random_matrix

import ncopt
from ncopt import CertificateMethod as Method
from ncopt.analysis.certificates import BlockCertificate
from ncopt.analysis.certificates.decompose import block_triangular, is_block_triangular

# A 3-contact "body" that is P but that no test short of the exhaustive one certifies:
#   minors 1, 1, 1 (diagonal); 1, 21, 1 (pairs 01, 02, 12); det = 1 + 100 + 20 = 121;
#   M + M^T is indefinite; <M> has the 2 x 2 minor 1 - 25 < 0, so it is not an H-matrix;
#   and it is not Lyapunov diagonally stable: X = V V^T (PSD) has diag(M X) < 0, while
#   a D > 0 with D M + M^T D > 0 would give 2 sum_i d_i (M X)_ii = tr((D M + M^T D) X) > 0.
BODY = np.array([[1.0, 5.0, -4.0], [0.0, 1.0, 4.0], [5.0, 0.0, 1.0]])
BODY_DUAL_V = [[4, 5], [2, -6], [-5, 1]]  # found by the dual SDP, rounded to integers
#: The 3-cycle I - 2C: proper principal minors 1, det 1 - 8 = -7 (small minors pass).
CYCLE = np.array([[1.0, -2.0, 0.0], [0.0, 1.0, -2.0], [-2.0, 0.0, 1.0]])


def not_diagonally_stable(B, V) -> bool:
    """Exact check of the dual certificate: X = (D2^-1 V)(D2^-1 V)^T with diag(B X) < 0
    (B = D1 BODY D2 inherits BODY's X scaled by D2^-1 on both sides)."""
    Bq = [[Fraction(float(v)) for v in r] for r in B]
    X = [[sum(Fraction(a) * Fraction(b) for a, b in zip(V[i], V[j], strict=True))
          for j in range(3)] for i in range(3)]
    return all(sum(Bq[i][m] * X[m][i] for m in range(3)) < 0 for i in range(3))


def bodies(rng, n_bodies, *, coupled: bool, bad: int | None = None):
    """n_bodies copies of BODY, each scaled D1 BODY D2 by random positive diagonals
    (P, not H and not diagonally stable are invariant under this), coupled one way
    (body i acts on body j > i only) when ``coupled``, then symmetrically permuted.
    Body ``bad`` is the non-P CYCLE instead.  Returns M, the permutation, the scalings."""
    k = 3 * n_bodies
    M = np.zeros((k, k))
    d2s = []
    for b in range(n_bodies):
        d1, d2 = rng.uniform(0.5, 2.0, 3), rng.uniform(0.5, 2.0, 3)
        base = CYCLE if b == bad else BODY
        M[3 * b:3 * b + 3, 3 * b:3 * b + 3] = d1[:, None] * base * d2[None, :]
        d2s.append(d2)
    if coupled:
        for b in range(n_bodies):
            for c in range(b + 1, n_bodies):
                if rng.random() < 0.3:  # upper blocks only: M stays block triangular
                    M[3 * b:3 * b + 3, 3 * c:3 * c + 3] = rng.standard_normal((3, 3))
    perm = rng.permutation(k)
    return M[np.ix_(perm, perm)], perm, d2s


def body_blocks(perm, n_bodies):
    """The index sets of the bodies in the permuted matrix."""
    where = np.argsort(perm)
    return sorted(tuple(sorted(int(where[3 * b + t]) for t in range(3)))
                  for b in range(n_bodies))


def reach(M) -> np.ndarray:
    """Transitive closure of the pattern (i reaches j), by repeated boolean squaring."""
    k = len(M)
    R = (np.asarray(M) != 0) | np.eye(k, dtype=bool)
    for _ in range(int(np.ceil(np.log2(max(k, 2)))) + 1):
        R = R | ((R.astype(int) @ R.astype(int)) > 0)
    return R


# -- the decomposition itself --------------------------------------------------------------
def test_block_triangular_finds_the_strong_components_in_a_topological_order(rng):
    for _ in range(40):
        k = int(rng.integers(1, 12))
        M = rng.standard_normal((k, k)) * (rng.random((k, k)) < 0.25) + np.eye(k)
        blocks = block_triangular(M.tolist())
        R = reach(M)
        same = R & R.T  # i and j strongly connected
        assert sorted(i for b in blocks for i in b) == list(range(k))
        for b in blocks:
            assert all(same[i, j] for i in b for j in b)
        for b, c in itertools.combinations(blocks, 2):
            assert not any(same[i, j] for i in b for j in c)
            # b before c: nothing in c reaches b, i.e. M[c, b] = 0 (block upper triangular)
            assert not M[np.ix_(list(c), list(b))].any()
        assert is_block_triangular(M.tolist(), blocks)


def test_zero_is_decided_exactly_not_by_its_float_rounding():
    # A* = A1^-1 A2 with A1 = 2^600 I: the off-diagonal entry 2^-1074 / 2^600 underflows
    # to 0.0 in floats but is non-zero, so the pairs are coupled both ways: one block
    A1 = np.eye(2) * 2.0 ** 600
    A2 = np.array([[2.0 ** 600, 2.0 ** -1074], [-(2.0 ** -1074), 2.0 ** 600]])
    dm = ncopt.DefiningMapping(A1, A2, [0.0, 0.0])
    assert dm.lcp().M[0, 1] == 0.0  # the float view lies
    cert = ncopt.certify(dm)
    assert block_triangular(cert.matrix) == [(0, 1)]
    assert cert.is_p is True and cert.blocks is None and cert.verify()


# -- the 42-contact problems of issue 12 -------------------------------------------------------
def test_the_body_block_needs_the_exhaustive_test():
    assert brute_is_p(BODY) and exact_minor(BODY, (0, 1, 2)) == 121
    assert np.linalg.eigvalsh(BODY + BODY.T)[0] < 0
    assert not_diagonally_stable(BODY, BODY_DUAL_V)
    lcp = lcp_of(BODY)
    for method in ("symmetric_pd", "h_matrix", "diagonal_lmi"):
        assert ncopt.certify(lcp, method=method).is_p is None, method
    assert ncopt.certify(lcp).method is Method.EXHAUSTIVE


@pytest.mark.parametrize("coupled", [False, True])
def test_42_contact_reducible_p_matrix_is_certified_block_by_block(rng, coupled):
    M, perm, d2s = bodies(rng, 14, coupled=coupled)
    # honest: every body block is P (exact brute force) and not diagonally stable (exact
    # dual certificate), so neither M + M^T nor any D M + M^T D is positive definite
    want = body_blocks(perm, 14)
    for b in want:
        assert brute_is_p(M[np.ix_(b, b)])
    for b in range(14):
        rows = [int(np.argsort(perm)[3 * b + t]) for t in range(3)]
        V = [[Fraction(v) / Fraction(float(d2s[b][i])) for v in BODY_DUAL_V[i]]
             for i in range(3)]
        assert not_diagonally_stable(M[np.ix_(rows, rows)], V)
    cert = ncopt.certify(lcp_of(M))
    assert cert.k == 42 and cert.is_p is True and cert.method is Method.DECOMPOSED
    assert sorted(b.index_set for b in cert.blocks) == want
    assert all(b.is_p and b.method is Method.EXHAUSTIVE for b in cert.blocks)
    assert cert.info["nodes"] == 14 * 7  # 2^3 - 1 minors per block, nothing else
    assert "lmi_status" not in cert.info  # the expensive LMI was never needed
    assert cert.verify()
    assert "14 diagonal blocks" in cert.reason and cert.witness is None


def test_42_contact_reducible_non_p_matrix_gets_a_verified_witness(rng):
    M, perm, _ = bodies(rng, 14, coupled=True, bad=9)
    bad_block = tuple(sorted(int(np.argsort(perm)[3 * 9 + t]) for t in range(3)))
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is False and cert.method is Method.DECOMPOSED
    w = cert.witness
    # the failing set is the CYCLE body, mapped back to the whole matrix's indices
    assert w.index_set == bad_block and w.minimal and w.minor < 0
    assert w.minor == exact_minor(M, bad_block)
    assert [b.is_p for b in cert.blocks if b.index_set == bad_block] == [False]
    # the load is for the whole 42-pair problem: both solutions solve it exactly
    q = list(w.exact_load)
    for s in w.solutions:
        z = list(s.exact_z)
        wz = [sum(Fraction(float(M[i, j])) * z[j] for j in range(42)) + q[i]
              for i in range(42)]
        assert wz == list(s.exact_w)
        assert all(a >= 0 and b >= 0 and a * b == 0 for a, b in zip(z, wz, strict=True))
        assert all(z[i] == 0 for i in range(42) if i not in bad_block)
    assert not w.degenerate and cert.verify()


# -- agreement with brute force on random reducible matrices -------------------------------------
def random_block(rng, room):
    """A random diagonal block of at most ``room`` pairs: a scaled BODY (P, needs the
    exhaustive test), a scaled CYCLE (not P, its small minors positive), or a random
    "int", "float" or "skew" matrix of 1..4 pairs (P or not)."""
    kind = str(rng.choice(["body", "cycle", "int", "float", "skew"]))
    if kind in ("body", "cycle") and room >= 3:
        base = BODY if kind == "body" else CYCLE
        return rng.uniform(0.5, 2, 3)[:, None] * base * rng.uniform(0.5, 2, 3)[None, :]
    return random_matrix(rng, int(min(rng.integers(1, 5), room)),
                         kind if kind in ("int", "float", "skew") else "skew")


def random_reducible(rng, k):
    """Random diagonal blocks, coupled one way, symmetrically permuted."""
    M = np.zeros((k, k))
    at = 0
    while at < k:
        B = random_block(rng, k - at)
        n = len(B)
        M[at:at + n, at:at + n] = B
        M[at:at + n, at + n:] = rng.integers(-2, 3, (n, k - at - n)) * (
            rng.random((n, k - at - n)) < 0.4)
        at += n
    perm = rng.permutation(k)
    return M[np.ix_(perm, perm)]


def test_reducible_verdicts_agree_with_brute_force_and_witnesses_enumerate(rng):
    seen = {True: 0, False: 0}
    for _ in range(60):
        k = int(rng.integers(3, 9))
        M = random_reducible(rng, k)
        truth = brute_is_p(M)
        cert = ncopt.certify(lcp_of(M))
        assert cert.is_p is truth, (M, cert)
        assert cert.verify()
        if cert.method is Method.DECOMPOSED:
            seen[truth] += 1
        if not truth:  # re-solved by exact enumeration of the whole witness problem
            check_witness(cert, M)
    assert seen[True] >= 4 and seen[False] >= 4  # both verdicts came from blocks


# -- verify() re-checks the decomposition --------------------------------------------------------
def _decomposed(rng):
    # three bodies in a chain: body 0 acts on 1, body 1 on 2 (M[b_i, b_j] != 0, i < j)
    M = np.kron(np.eye(3), BODY) + np.kron(np.eye(3, k=1), np.ones((3, 3)))
    perm = rng.permutation(9)
    M = M[np.ix_(perm, perm)]
    cert = ncopt.certify(lcp_of(M))
    assert cert.method is Method.DECOMPOSED and cert.verify()
    return M, cert


def test_tampered_decompositions_fail_verify(rng):
    M, cert = _decomposed(rng)
    b = list(cert.blocks)

    def with_blocks(blocks, **kw):
        return dataclasses.replace(cert, blocks=tuple(blocks), **kw)

    # the blocks in another order: some nonzero coupling now lies below the diagonal
    assert not with_blocks(b[::-1]).verify()
    assert not with_blocks(b[:-1]).verify()  # a pair left out
    assert not with_blocks(b + [b[0]]).verify()  # a pair twice
    # one index moved from one block to another (the partition still covers all pairs)
    moved = [dataclasses.replace(b[0], index_set=b[0].index_set[1:]),
             dataclasses.replace(b[1], index_set=tuple(sorted(b[1].index_set
                                                              + b[0].index_set[:1])))] + b[2:]
    assert not with_blocks(moved).verify()
    # a block claimed P by a test that does not hold for it
    assert not with_blocks([dataclasses.replace(b[0], method=Method.SYMMETRIC_PD)]
                           + b[1:]).verify()
    assert not with_blocks([dataclasses.replace(b[0], method=Method.H_MATRIX,
                                                diagonal=(Fraction(1),) * 3)] + b[1:]).verify()
    assert not with_blocks([dataclasses.replace(b[0], is_p=None)] + b[1:]).verify()
    assert not with_blocks([dataclasses.replace(b[0], contacts=("x", "y", "z"))]
                           + b[1:]).verify()
    assert not dataclasses.replace(cert, method=Method.EXHAUSTIVE).verify()
    assert not dataclasses.replace(cert, blocks=None).verify()
    # a forged decomposition of an irreducible non-P matrix into P singletons
    cyc = lcp_of(np.eye(4) + 2 * np.roll(np.eye(4), 1, axis=1))  # 4-cycle, det -15
    bad = ncopt.certify(cyc)
    assert bad.is_p is False
    singletons = tuple(BlockCertificate(index_set=(i,), is_p=True, method=Method.SYMMETRIC_PD)
                       for i in range(4))
    forged = dataclasses.replace(bad, is_p=True, method=Method.DECOMPOSED, witness=None,
                                 blocks=singletons)
    assert not forged.verify()


def test_undecided_blocks_are_reported_and_verified(rng):
    # two P bodies and one irreducible 12-pair block above max_exhaustive_k = 10 that
    # no sufficient test certifies (not P: the 4-cycle inside), so nothing is claimed
    big = np.eye(12) * 2.0 + 0.02 * rng.standard_normal((12, 12))
    big[:4, :4] = np.eye(4) + 2 * np.roll(np.eye(4), 1, axis=1)
    M = np.zeros((18, 18))
    M[:3, :3], M[3:6, 3:6], M[6:, 6:] = BODY, BODY, big
    M[:6, 6:] = 0.5
    cert = ncopt.certify(lcp_of(M), max_exhaustive_k=10)
    assert cert.is_p is None and cert.method is Method.NONE and cert.verify()
    verdicts = sorted((len(b.index_set), b.is_p) for b in cert.blocks)
    assert verdicts == [(3, True), (3, True), (12, None)]
    assert "max_exhaustive_k = 10" in cert.reason
    claimed = [b for b in cert.blocks if b.is_p]
    # an undecided certificate's block claims are claims too: a false one fails
    forged = [dataclasses.replace(b, is_p=True, method=Method.EXHAUSTIVE)
              if b.is_p is None else b for b in cert.blocks]
    assert not dataclasses.replace(cert, blocks=tuple(forged)).verify()
    assert len(claimed) == 2


def test_contact_problem_blocks_carry_contact_names():
    M = np.zeros((6, 6))
    M[:3, :3], M[3:, 3:] = BODY, CYCLE
    M[:3, 3:] = 1.0  # the first body pushes the second, not back
    names = ("a1", "a2", "a3", "b1", "b2", "b3")
    prob = ncopt.ContactProblem.from_matrices((M + M.T) / 2, (M - M.T) / 2, np.zeros(6),
                                              "unilateral", contact_names=names)
    assert np.array_equal(prob.lcp().M, M)  # A* = G + H for unilateral contacts
    cert = ncopt.certify(prob)
    assert cert.is_p is False and cert.method is Method.DECOMPOSED
    assert cert.witness.contacts == ("b1", "b2", "b3")
    assert {b.contacts for b in cert.blocks} == {("a1", "a2", "a3"), ("b1", "b2", "b3")}
    d = cert.as_dict()
    assert {tuple(b["contacts"]) for b in d["blocks"]} == {("a1", "a2", "a3"),
                                                            ("b1", "b2", "b3")}
    assert all(b["index_set"] == [names.index(c) for c in b["contacts"]] for b in d["blocks"])
    assert cert.verify()
    check_witness(cert)


# -- the H-matrix test ---------------------------------------------------------------------------
def h_matrix_example(rng, k):
    """D1 (I + N) D2 with |N| row sums <= 0.9: I + N strictly diagonally dominant, so an
    H-matrix (d = D2^-1 e works); the wide scalings make M + M^T indefinite."""
    N = rng.standard_normal((k, k))
    np.fill_diagonal(N, 0.0)
    N *= 0.9 / np.abs(N).sum(axis=1, keepdims=True)
    D1 = np.geomspace(1.0, 1e4, k)[rng.permutation(k)]
    D2 = np.geomspace(1.0, 1e4, k)[rng.permutation(k)]
    return D1[:, None] * (np.eye(k) + N) * D2[None, :]


def test_h_matrix_certificate_where_the_symmetric_part_is_indefinite(rng):
    M = h_matrix_example(rng, 40)
    assert np.linalg.eigvalsh(M + M.T)[0] < 0
    cert = ncopt.certify(lcp_of(M))  # k = 40 > max_exhaustive_k: only a certificate helps
    assert cert.is_p is True and cert.method is Method.H_MATRIX and cert.blocks is None
    assert "lmi_status" not in cert.info and cert.info["h_matrix_solve"] == "float"
    d = cert.diagonal
    # re-checked here: M D strictly row diagonally dominant with positive diagonal
    Mq = [[Fraction(float(v)) for v in r] for r in M]
    for i in range(40):
        assert Mq[i][i] * d[i] > sum(abs(Mq[i][j]) * d[j] for j in range(40) if j != i)
    assert cert.verify()
    assert not dataclasses.replace(cert, diagonal=(Fraction(1),) * 40).verify()
    assert not dataclasses.replace(cert, diagonal=(-d[0],) + d[1:]).verify()
    assert ncopt.certify(lcp_of(M), method="h_matrix").method is Method.H_MATRIX


def test_h_matrix_after_a_huge_diagonal_similarity_and_near_the_boundary():
    # T^-1 (I + N) T with T spanning 2^0..2^300: off-diagonal entries up to 2^300 and
    # down to 2^-300, still an H-matrix (d = T^-1 e); balancing makes the float solve work
    k = 6
    N = 0.15 * (np.ones((k, k)) - np.eye(k)) * np.where(np.add.outer(range(k), range(k)) % 2,
                                                          1.0, -1.0)
    t = 2.0 ** (60.0 * np.arange(k))
    M = (np.eye(k) + N) * t[None, :] / t[:, None]
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is True and cert.method is Method.H_MATRIX and cert.verify()
    # <M> = [[1, -4], [-b, 1]] with 4 b = 1 - 2^-52: an M-matrix by det 2^-52 only; d is
    # about 2^53, the float solve's residual about 1 and the exact check fails on it;
    # the exact solve d = <M>^-1 e holds
    b = (1 - 2.0 ** -52) / 4
    M = np.array([[1.0, 4.0], [b, 1.0]])
    assert exact_minor(M, (0, 1)) == Fraction(1, 2 ** 52)
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is True and cert.method is Method.H_MATRIX and cert.verify()
    assert cert.info["h_matrix_solve"] == "exact"
    # one ulp further, det M < 0: not P, and the H test must not claim otherwise
    M2 = np.array([[1.0, 4.0], [np.nextafter(0.25, 1.0), 1.0]])
    assert ncopt.certify(lcp_of(M2), method="h_matrix").is_p is None
    assert ncopt.certify(lcp_of(M2)).is_p is False


# -- the float range -------------------------------------------------------------------------------
SCALES = [2.0 ** -1060, 2.0 ** -600, 1.0, 2.0 ** 500, 2.0 ** 1000]


@pytest.mark.parametrize("M", [
    BODY,  # exhaustive
    CYCLE,  # not P, exhaustive with a witness
    [[1.0, 2.0], [3.0, 1.0]],  # not P by small minors
    [[1.0, 5.0], [-5.0, 1.0]],  # symmetric_pd
    [[1.0, 2.0], [0.0, 1.0]],  # h_matrix
    np.kron(np.eye(2), BODY) + np.kron([[0.0, 1.0], [0.0, 0.0]], np.ones((3, 3))),  # blocks
])
def test_power_of_two_scalings_into_subnormal_and_near_overflow_give_the_same_verdict(M):
    M = np.asarray(M, dtype=float)
    base = ncopt.certify(lcp_of(M))
    for c in SCALES:
        S = M * c
        assert np.array_equal(S / c, M)  # the scaling is exact (small integers)
        cert = ncopt.certify(lcp_of(S))
        assert (cert.is_p, cert.method) == (base.is_p, base.method), c
        assert cert.verify(), c
        if cert.is_p is False:
            w = cert.witness
            assert w.index_set == base.witness.index_set
            assert w.minor == base.witness.minor * Fraction(c) ** len(w.index_set)
            # the load is still of unit norm (or a power of two near it) at any scale
            assert 0.70 <= float(np.linalg.norm(w.load)) <= 1.42
            d = ncopt._common.strict_json.plain(cert.as_dict())
            import json

            json.dumps(d, allow_nan=False)  # solutions ~1/c may be beyond floats: null
            if c < 2.0 ** -1000:
                assert any(v is None for s in d["witness"]["solutions"] for v in s["z"])


@pytest.mark.parametrize("base", [BODY, CYCLE, np.array([[1.0, 2.0, 0.0], [0.0, 1.0, 0.0],
                                                          [0.0, 0.0, 3.0]])])
def test_entries_from_subnormal_to_near_overflow_in_one_row_give_the_same_verdict(base):
    # M' = 2^e1 M 2^e2 (exact, entries from 5 * 2^-1050 to 5 * 2^1000): every principal
    # minor is M's times a positive power of two, so the signs are M's; relative to its
    # diagonal, row 0 holds 2^1100 -- beyond the float range even after row scaling
    e1, e2 = np.array([-100, -1050, -500]), np.array([0, 1100, 500])
    E = e1[:, None] + e2[None, :]
    M = np.ldexp(base, E)
    for i, j in itertools.product(range(3), repeat=2):
        assert Fraction(float(M[i, j])) == Fraction(base[i, j]) * Fraction(2) ** int(E[i, j])
    want = ncopt.certify(lcp_of(base))
    cert = ncopt.certify(lcp_of(M))
    assert cert.is_p is want.is_p is brute_is_p(base) and cert.verify()
    if cert.is_p is False:
        a = cert.witness.index_set
        assert a == want.witness.index_set
        assert cert.witness.minor == want.witness.minor * Fraction(2) ** int(
            sum(e1[list(a)]) + sum(e2[list(a)]))
        # re-solved by the exact reference enumeration (method="enumerate" overflows on
        # this tableau: a bug of solvers/enumerate_.py, reported, not certify's)
        from ncopt.solvers.enumerate_ import brute_force_exact

        found, continuum = brute_force_exact(cert.witness_problem())
        assert not continuum and len(found) >= 2
        assert {tuple(s.exact_z) for s in cert.witness.solutions} <= found


# -- time limits and progress ----------------------------------------------------------------------
def test_time_limit_inside_a_decomposition_keeps_what_was_decided(rng):
    # one BODY, then an irreducible 27-pair block: a chain of 9 BODY copies closed by a
    # small back-coupling.  It contains BODY as a principal submatrix, so it is not
    # diagonally stable (no LMI certificate can exist) and only the 2^27-node
    # exhaustive test could decide it: the limit must stop it, keeping the first block
    chain = np.kron(np.eye(9), BODY) + np.kron(np.eye(9, k=1), np.ones((3, 3)))
    chain[-1, 0] = 1e-3
    assert block_triangular(chain.tolist()) == [tuple(range(27))]
    M = np.zeros((30, 30))
    M[:3, :3], M[3:, 3:] = BODY, chain
    M[:3, 3:] = 1.0
    cert = ncopt.certify(lcp_of(M), time_limit=1.0)
    assert cert.is_p is None and cert.method is Method.NONE
    assert "time limit of 1 s" in cert.reason
    assert [(len(b.index_set), b.is_p) for b in cert.blocks] == [(3, True), (27, None)]
    assert cert.verify()


def test_progress_bar_for_exhaustive_tests(capsys):
    M = np.eye(10) * 2.0 + 0.1 * np.roll(np.eye(10), 1, axis=1) - 0.1 * np.eye(10)[::-1]
    ncopt.certify(lcp_of(M), method="exhaustive", progress=True)
    err = capsys.readouterr().err
    assert "10-pair exhaustive test" in err
    ncopt.certify(lcp_of(M), method="exhaustive")  # default: only for long tests
    ncopt.certify(lcp_of(M), method="exhaustive", progress=False)
    assert "exhaustive test" not in capsys.readouterr().err


# -- the compiled walk (issue 20) -------------------------------------------------------------
def _planted(rng, k, N, at):
    """N on the indices ``at`` of a block-triangular k x k matrix (every principal minor
    is a product of one of N and positive ones of the rest), so a tiny minor of N sits
    where the walk meets it: early indices give large nodes, late ones small."""
    n = len(N)
    rest = [i for i in range(k) if i not in at]
    M = np.zeros((k, k))
    M[np.ix_(at, at)] = N
    M[np.ix_(rest, rest)] = np.eye(k - n) * 3.0 + 0.3 * rng.standard_normal((k - n, k - n))
    M[np.ix_(rest, at)] = rng.standard_normal((k - n, n))  # one way: rest -> N
    return M


def _near_singular(rng, n):
    """A random n x n float block whose proper principal minors are positive and whose
    determinant is within a rounding of zero: its last diagonal entry is the float
    nearest to the exact root of the (affine) determinant, so the determinant is
    ``(x - x*) det N[:-1, :-1]``, of either sign, far below the rounding errors of any
    float evaluation -- a float sign without a rigorous bound would often be wrong."""
    while True:
        N = np.eye(n) * 2.0 + 0.7 * rng.standard_normal((n, n))
        Q = [[Fraction(float(v)) for v in r] for r in N]
        Q[-1][-1] = Fraction(0)
        m, r = exact_minor(N, range(n - 1)), _det(Q)
        x = float(-r / m) if m else 0.0
        N[-1, -1] = x
        if x > 0 and exact_minor(N, range(n)) != 0 and all(
                exact_minor(N, b) > 0 for s in range(1, n)
                for b in itertools.combinations(range(n), s)):
            return N


def _det(Q):
    import flint

    d = flint.fmpq_mat(len(Q), len(Q), [flint.fmpq(v.numerator, v.denominator)
                                        for row in Q for v in row]).det()
    return Fraction(int(d.p), int(d.q))


def _compiled_cases(rng):
    """(matrix, its P-ness by brute-force exact minors of the matrix itself)."""
    from test_certify import SINGULAR_3X3, TINY_NEG, TINY_POS, _tiny_3x3

    mats = [random_matrix(rng, int(rng.integers(6, 10)), kind)
            for kind in ("int", "float", "skew", "sparse") for _ in range(4)]
    tiny = [TINY_POS, TINY_NEG, _tiny_3x3(+1), _tiny_3x3(-1), SINGULAR_3X3]
    tiny += [_near_singular(rng, n) for n in (2, 3, 3, 4, 4, 5, 5, 6)]
    for N in tiny:
        n = len(N)
        mats.append(_planted(rng, 9, np.array(N), list(range(n))))  # met by large nodes
        mats.append(_planted(rng, 9, np.array(N), list(range(9 - n, 9))))  # by small ones
    # D1 M D2 spanning subnormal to near overflow, and uniform power-of-two scalings
    for base in (random_matrix(rng, 8, "skew"), random_matrix(rng, 8, "int")):
        e1, e2 = rng.integers(-530, 500, 8), rng.integers(-530, 500, 8)
        mats.append(np.ldexp(base, np.clip(e1[:, None] + e2[None, :], -1070, 1000)))
        mats += [base * 2.0 ** -1060, base * 2.0 ** 1000]
    return [(M, brute_is_p(M)) for M in mats]


def test_compiled_walk_agrees_with_the_numpy_walk_and_exact_minors(rng, monkeypatch):
    """Every compiled walk -- breadth-first part cut short (chunk 1, 2, 4) so that the
    compiled code meets every kind of node, odd batch sizes, one and two threads -- gives
    the brute-force verdict, decides all 2^k - 1 minors of a P-matrix, and names a set
    whose exact minor is not positive otherwise; the numpy walk agrees.  The cases reach
    every way the compiled walk hands a column back (a certain failure, a doubtful
    pivot, a child floats cannot bound, a small subtree that is not clean).  The tiny
    and near-singular minors (one rounding from zero) are where a float sign without a
    rigorous bound goes wrong."""
    from ncopt.analysis.certificates import _schur_kernels as K
    from ncopt.analysis.certificates import exhaustive

    seen = set()
    settle = exhaustive._CompiledWalk._settle

    def spy(self, code, w):
        seen.add(code)
        return settle(self, code, w)

    monkeypatch.setattr(exhaustive._CompiledWalk, "_settle", spy)
    cases = _compiled_cases(rng)
    assert {truth for _, truth in cases} == {True, False}
    for M, truth in cases:
        k = len(M)
        rows = [[Fraction(float(v)) for v in r] for r in M]
        walks = [exhaustive.SchurTree(rows, engine="numpy")] + [
            exhaustive.SchurTree(rows, engine="compiled", chunk=chunk, batch=batch,
                                 threads=threads)
            for chunk, batch, threads in ((1, 1, 1), (2, 3, 2), (4, 256, 1))]
        for tree in walks:
            out = tree.run()
            assert out.status == ("p" if truth else "fail"), (tree.engine, M)
            if truth:
                assert out.stats["nodes"] == 2 ** k - 1
            else:
                for mask in out.failing:
                    assert exact_minor(M, exhaustive.members(mask, k)) <= 0
                if out.minimal:  # (breadth first: the smallest failing set found)
                    a = exhaustive.members(min(out.failing, key=lambda m: bin(m).count("1")), k)
                    assert all(exact_minor(M, b) > 0 for s in range(1, len(a))
                               for b in itertools.combinations(a, s))
    assert seen >= {K.FAIL, K.DOUBT, K.EXACT_CHILD, K.SMALL}


def test_compiled_walk_failing_set_is_shrunk_to_a_minimal_witness(rng):
    # the 4-cycle I + 2C (proper minors 1, det -15) on indices the breadth-first levels
    # (depth <= 13) do not reach: the compiled walk finds a failing set, certify shrinks
    # it to a minimal one and builds the witness from it
    k, idx = 24, [3, 9, 17, 23]
    M = np.eye(k) * 2.0 + 0.05 * rng.standard_normal((k, k))
    M[np.ix_(idx, idx)] = np.eye(4) + 2 * np.roll(np.eye(4), 1, axis=1)
    cert = ncopt.certify(lcp_of(M), method="exhaustive")
    assert cert.is_p is False and cert.method is Method.EXHAUSTIVE
    assert cert.witness.minimal and exact_minor(M, cert.witness.index_set) < 0
    check_witness(cert, M)


def test_compiled_walk_stops_at_the_time_limit_and_reports_progress(rng):
    from ncopt.analysis.certificates.exhaustive import SchurTree, progress_bar

    # 2^34 - 1 minors take most of a minute: a 1 s limit stops the walk long before the
    # end, and leaves the walk time to start on a loaded machine (with 0.2 s the limit
    # once passed before the walk began, and no node was counted)
    M = random_matrix(rng, 34, "skew")
    cert = ncopt.certify(lcp_of(M), method="exhaustive", time_limit=1.0)
    assert cert.is_p is None and "time limit of 1 s" in cert.reason
    assert 0 < cert.info["nodes"] < 2 ** 34 - 1 and cert.verify()
    # the bar counts every minor once, from both threads
    k = 18
    bar = progress_bar(k, True, "test")
    out = SchurTree(random_matrix(rng, k, "skew").tolist(), engine="compiled", chunk=4,
                    threads=2, bar=bar).run()
    assert out.status == "p" and out.stats["nodes"] == bar.n == 2 ** k - 1


def _box_corner(S, r, worst: bool, rng):
    """Exact values within r of the float node S: a random corner of the box, or the
    one that makes the pivoted child's ``c d / p`` largest (p - r, |c| + r, |d| + r)."""
    F = [[Fraction(float(v)) for v in row] for row in S]
    R = Fraction(float(r))
    m = len(S)
    if not worst:
        return [[F[a][b] + R * int(rng.choice([-1, 1])) for b in range(m)] for a in range(m)]
    sg = lambda v: 1 if v >= 0 else -1  # noqa: E731
    out = [row[:] for row in F]
    out[0][0] = F[0][0] - R
    for t in range(1, m):
        out[t][0] = F[t][0] + sg(S[t, 0]) * R
        out[0][t] = F[0][t] + sg(S[0, t]) * R
        for b in range(1, m):
            out[t][b] = F[t][b] - sg(S[t, 0] * S[0, b]) * R
    return out


def test_compiled_bounds_contain_every_exact_value_they_claim(rng):
    """The compiled walk's arithmetic against exact rationals: for float nodes S with
    exact values anywhere in the box ``|S^ - S| <= r`` (random and worst corners), the
    pivoted child ``S' = fl(S[1:, 1:] - fl(c fl(d q)))``, ``q = fl(1/p)``, is within the
    radius ``child_bounds`` gives of the exact child ``S^[1:, 1:] - c^ d^ / p^`` and within
    its bound ``mu'``; and a 2 x 2 node that ``leaves2`` calls positive has both exact
    leaves positive -- also at the corner that lowers ``p s - c d`` most."""
    from ncopt.analysis.certificates import _schur_kernels as K

    for _ in range(200):
        m = int(rng.integers(2, 6))
        S = rng.standard_normal((m, m)) * 2.0 ** float(rng.integers(-20, 20))
        mu = float(np.abs(S).max())
        r = float(rng.choice([0.0, mu * 2.0 ** -float(rng.integers(8, 60))]))
        S[0, 0] = abs(S[0, 0]) + 2 * r + mu * 2.0 ** -float(rng.integers(0, 30))
        mu = float(np.abs(S).max())
        p, c, d = S[0, 0], S[1:, 0], S[0, 1:]
        q = 1.0 / p
        r2, mu2, fine = K.child_bounds(p, q, float(np.abs(c).max()), float(np.abs(d).max()),
                                       r, mu)
        child = S[1:, 1:] - c[:, None] * (d[None, :] * q)  # numpy: the same IEEE operations
        assert fine and np.abs(child).max() <= mu2
        for worst in (True, False, False):
            E = _box_corner(S, r, worst, rng)
            for a in range(1, m):
                for b in range(1, m):
                    exact = E[a][b] - E[a][0] * E[0][b] / E[0][0]
                    assert abs(exact - Fraction(float(child[a - 1, b - 1]))) <= Fraction(r2)
    for _ in range(400):
        p, d, c = 1.0 + rng.random(), rng.standard_normal(), rng.standard_normal()
        r = float(2.0 ** -float(rng.integers(10, 55)))
        s = c * d / p + float(rng.choice([-1, 1])) * 2.0 ** -float(rng.integers(5, 55))
        if not K.leaves2(p, d, c, s, r):
            continue
        F = [Fraction(v) for v in (p, d, c, s)]
        R = Fraction(r)
        # the worst corner: p s smallest (s > r, so p - r and s - r), c d largest (the
        # magnitudes of c and d grown when c d > 0, shrunk otherwise)
        g = R if c * d > 0 else -R
        worst = (F[0] - R, F[1] + g * (1 if d >= 0 else -1), F[2] + g * (1 if c >= 0 else -1),
                 F[3] - R)
        for P_, D_, C_, S_ in [worst] + [tuple(v + R * int(rng.choice([-1, 1])) for v in F)
                                         for _ in range(3)]:
            assert S_ > 0 and P_ * S_ - C_ * D_ > 0, (p, d, c, s, r)
