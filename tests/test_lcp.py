"""LCP and DefiningMapping: frozen, validated data; the (2.3) -> (3.2) reduction."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import assert_solution

import ncopt


@pytest.mark.parametrize("M, q, message", [
    ([[1.0, np.nan], [0.0, 1.0]], [1.0, 1.0], r"M has a NaN entry at index \(0, 1\)"),
    ([[1.0, 0.0], [0.0, np.inf]], [1.0, 1.0], r"M has an infinite entry"),
    ([[1.0, 0.0], [0.0, 1.0]], [1.0, -np.inf], r"q has an infinite entry at index 1"),
    ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], [1.0, 1.0], r"M must be square"),
    ([1.0, 2.0], [1.0], r"M must be a 2-D matrix"),
    ([[1.0, 0.0], [0.0, 1.0]], [1.0, 1.0, 1.0], r"q must have 2 entries"),
    ([["a", "b"], ["c", "d"]], [1.0, 1.0], r"M must be an array of real numbers"),
    (np.zeros((0, 0)), [], r"M must have at least one row"),
    ([[1 + 1j]], [1.0], r"M must be real"),
])
def test_invalid_lcp_data_names_the_argument(M, q, message):
    with pytest.raises(ncopt.ProblemError, match=message):
        ncopt.LCP(M, q)


def test_lcp_is_frozen_and_copies_its_input():
    M = np.array([[1.0, 2.0], [3.0, 4.0]])
    lcp = ncopt.LCP(M, [1.0, 1.0])
    M[0, 0] = 99.0
    assert lcp.M[0, 0] == 1.0
    with pytest.raises(ValueError):
        lcp.M[0, 0] = 5.0
    with pytest.raises(AttributeError):
        lcp.q = np.zeros(2)


def test_defining_mapping_validation_names_the_argument():
    with pytest.raises(ncopt.ProblemError, match="A2 must have the shape of A1"):
        ncopt.DefiningMapping(np.eye(2), np.eye(3), [0, 0])
    with pytest.raises(ncopt.ProblemError, match="B must have 2 entries"):
        ncopt.DefiningMapping(np.eye(2), np.eye(2), [0, 0, 0])
    with pytest.raises(ncopt.ProblemError, match="A1 has a NaN"):
        ncopt.DefiningMapping([[np.nan]], [[1.0]], [0])


def test_mapping_to_lcp_is_A1_inverse_times_A2():
    rng = np.random.default_rng(1)
    A1, A2, B = rng.standard_normal((3, 3)), rng.standard_normal((3, 3)), rng.standard_normal(3)
    lcp = ncopt.DefiningMapping(A1, A2, B).lcp()
    np.testing.assert_allclose(A1 @ lcp.M, A2, atol=1e-12)
    np.testing.assert_allclose(A1 @ lcp.q, B, atol=1e-12)


def test_mapping_solutions_satisfy_the_mapping():
    rng = np.random.default_rng(2)
    for _ in range(20):
        A1, A2, B = rng.standard_normal((3, 3)), rng.standard_normal((3, 3)), rng.standard_normal(3)
        dm = ncopt.DefiningMapping(A1, A2, B)
        sols = ncopt.solve(dm)
        direct = ncopt.solve(dm.lcp())
        assert sols.count == direct.count
        for s in sols:
            np.testing.assert_allclose(A1 @ s.x - A2 @ s.y, B, atol=1e-10)
            assert min(s.x.min(), s.y.min()) >= 0 and abs(s.x @ s.y) <= 1e-10
            assert s.residual <= 1e-12


def test_singular_A1_is_an_error_for_lcp_but_solved_by_pivoting():
    # A1 singular: no (3.2) form, yet x - y = 1, x + y = t has the solutions of a
    # pivoted basis.  A1 = [[1, 0], [0, 0]], A2 = -I: x1 + y1 = B1, y2 = B2.
    A1 = np.array([[1.0, 0.0], [0.0, 0.0]])
    A2 = -np.eye(2)
    dm = ncopt.DefiningMapping(A1, A2, [1.0, 2.0])
    with pytest.raises(ncopt.ProblemError, match="A1 is singular"):
        dm.lcp()
    sols = ncopt.solve(dm)
    # y2 = 2 (so x2 = 0), and x1 + y1 = 1 with x1 y1 = 0: (1, 0) or (0, 1)
    assert sols.count == 2
    got = sorted((tuple(s.x), tuple(s.y)) for s in sols)
    assert got == [((0.0, 0.0), (1.0, 2.0)), ((1.0, 0.0), (0.0, 2.0))]


def test_every_basis_singular_is_solved_support_by_support():
    """A1 = A2 = 0, B = 1: ``0 = 1`` has no solution (it used to be refused: no basis has
    an LCP form); B = 0 is solved by every complementary (x, y), a continuum.  The
    mapping has no LCP form in any basis, so dm.lcp() names why."""
    dm = ncopt.DefiningMapping(np.zeros((1, 1)), np.zeros((1, 1)), [1.0])
    sols = ncopt.solve(dm)
    assert (sols.count, sols.complete, sols.degenerate) == (0, True, True)
    assert ncopt.solve(dm.with_B([0.0])).count == math.inf
    with pytest.raises(ncopt.ProblemError, match="A1 is singular"):
        dm.lcp()
    with pytest.raises(ncopt.ProblemError, match="every complementary basis"):
        dm.nonsingular_swap()


def test_lcp_residual_and_is_solution():
    lcp = ncopt.LCP([[-1.0]], [1.0])
    assert lcp.is_solution([1.0]) and lcp.is_solution([0.0])
    assert not lcp.is_solution([0.5])  # z = w = 0.5: not complementary
    # min(|z|/max|z|, |w|/max(|w|, |M||z| + |q|)) = min(0.5/0.5, 0.5/1.5) = 1/3
    assert math.isclose(lcp.residual([0.5]), 1 / 3)
    assert_solution(lcp, [1.0])


def test_with_q_keeps_the_exact_matrix_of_a_mapping():
    from fractions import Fraction

    # A* = A1^-1 A2 = 1/3 is not a float: the mapping's LCP carries it exactly.
    dm = ncopt.DefiningMapping([[3.0]], [[1.0]], [1.0])
    lcp = dm.lcp().with_q([-1.0])
    em, eq = lcp.exact
    assert (em.entries[0][0].p, em.entries[0][0].q, eq[0]) == (1, 3, -1)
    assert ncopt.solve(lcp)[0].exact == (Fraction(3),)  # z = 3 exactly, not 3 +- ulp
    plain = ncopt.LCP([[2.0]], [1.0]).with_q([-4.0])
    assert ncopt.solve(plain)[0].exact == (Fraction(2),)


@pytest.mark.parametrize("k", [1, 3, 64, 65, 70])  # one shared buffer up to k = 64, then apart
def test_float_array_lcp_owns_readonly_c_ordered_copies(k):
    # LCP(M, q) of float64 arrays takes a fast path (issue 20); whatever the layout of
    # the input (C, Fortran, a strided view), the LCP must hold read-only C-ordered
    # float64 copies equal to it, which later changes of the user's arrays leave alone.
    import pickle

    rng = np.random.default_rng(k)
    base = rng.standard_normal((2 * k, 2 * k))
    for M in (base[:k, :k].copy(), np.asfortranarray(base[:k, :k]), base[::2, 1::2],
              base[:k, :k].T):
        qbase = rng.standard_normal(2 * k)
        q = qbase[::2]
        Mref, qref = np.array(M), np.array(q)
        lcp = ncopt.LCP(M, q)
        M[...] = 7.0  # (writes through the views into base and qbase)
        q[...] = -7.0
        np.testing.assert_array_equal(lcp.M, Mref)
        np.testing.assert_array_equal(lcp.q, qref)
        for a, shape in ((lcp.M, (k, k)), (lcp.q, (k,))):
            assert a.dtype == np.float64 and a.shape == shape
            assert a.flags.c_contiguous and a.flags.aligned and not a.flags.writeable
            with pytest.raises(ValueError):
                a[0] = 1.0
        assert lcp.name == "" and lcp.exact_in_floats and lcp.k == k
        back = pickle.loads(pickle.dumps(lcp))
        np.testing.assert_array_equal(back.M, Mref)
        np.testing.assert_array_equal(back.q, qref)
        assert back.name == "" and back.exact_in_floats
    named = ncopt.LCP(np.eye(k), np.ones(k), "box")
    assert named.name == "box" and named.exact_in_floats
    with pytest.raises(AttributeError):
        named.name = "other"


@pytest.mark.parametrize("k", [2, 64, 65])
def test_float_array_lcp_refuses_nonfinite_and_keeps_extreme_finite_entries(k):
    # Non-finite entries anywhere in M or q are refused, naming the argument and the
    # entry, on both fast paths; subnormal and 1e300 entries are finite data, kept to
    # the bit (the small fast path screens the top byte of each entry, sign and 7
    # exponent bits: 2^1008 passes it (exponent 0x7EF), 2^1009 (0x7F0) and 1.7e308 do
    # not and take the general path, as NaN and infinity do -- a NaN with its sign bit
    # set too (top byte 0xFF); above k = 64 1e300 squared overflows the sum of squares).
    M, q = np.eye(k), -np.ones(k)
    for bad in (np.nan, -np.nan, np.copysign(np.nan, -1.0), np.inf, -np.inf):
        for where in ((0, k - 1), (k - 1, 0)):
            Mb = M.copy()
            Mb[where] = bad
            with pytest.raises(ncopt.ProblemError,
                               match=rf"M has an? (NaN|infinite) entry at index \({where[0]}, "
                                     rf"{where[1]}\)"):
                ncopt.LCP(Mb, q)
        qb = q.copy()
        qb[k - 1] = bad
        with pytest.raises(ncopt.ProblemError,
                           match=rf"q has an? (NaN|infinite) entry at index {k - 1}"):
            ncopt.LCP(M, qb)
    for scale in (5e-324, 1e-310, 1e300, 2.0 ** 1008, 2.0 ** 1009, -2.0 ** 1009, -1.7e308):
        lcp = ncopt.LCP(M * scale, q * scale)
        np.testing.assert_array_equal(lcp.M, M * scale)
        np.testing.assert_array_equal(lcp.q, q * scale)
        assert not lcp.M.flags.writeable and lcp.M.flags.c_contiguous


def _inputs(k, rng):
    """``(label, M, q)``: one LCP's data in every form ``LCP`` takes -- float64 arrays in
    C, Fortran, strided, transposed and read-only layouts (the fast path), other dtypes,
    lists, a column q, and entries the fast path's sum of squares cannot take (1e200
    overflows it) or must keep to the bit (-0.0, subnormals)."""
    M = rng.integers(-3, 4, (k, k)).astype(float)
    q = rng.integers(-3, 4, k).astype(float)
    M[0, 0], q[-1] = -0.0, -0.0
    ro_M, ro_q = M.copy(), q.copy()
    ro_M.flags.writeable = ro_q.flags.writeable = False
    big = np.zeros((2 * k, 2 * k))
    big[::2, 1::2] = M
    out = [("C", M.copy(), q.copy()), ("Fortran", np.asfortranarray(M), q.copy()),
           ("strided", big[::2, 1::2], np.repeat(q, 2)[::2]), ("transposed", M.T.copy().T, q),
           ("read-only", ro_M, ro_q), ("float32", M.astype(np.float32), q.astype(np.float32)),
           ("int64", M.astype(np.int64), q.astype(np.int64)), ("lists", M.tolist(), q.tolist()),
           ("column q", M, q.reshape(-1, 1)), ("huge", M * 1e200, q * 1e200),
           ("subnormal", M * 5e-324, q * 5e-324)]
    return out


@pytest.mark.parametrize("k", [1, 2, 5, 64, 65])
def test_every_input_form_gives_the_same_lcp_as_plain_float_lists(k):
    # The fast path (float64 arrays) and the general path (anything else, or entries
    # whose squares overflow) must store the same data to the bit (signs of zeros
    # included), in the same layout: up to k = 64 read-only views into ONE immutable
    # C-ordered (k + 1, k) buffer whose rows are M, then q (compiled kernels may read
    # that buffer); and later writes to the caller's arrays must not reach the LCP.
    rng = np.random.default_rng(50 + k)
    for label, M, q in _inputs(k, rng):
        Mf = np.array(M, dtype=float)  # the reference values, through the general path
        qf = np.array(q, dtype=float).reshape(-1)
        ref = ncopt.LCP(Mf.tolist(), qf.tolist())
        lcp = ncopt.LCP(M, q)
        for a, b in ((lcp.M, ref.M), (lcp.q, ref.q), (lcp.M, Mf), (lcp.q, qf)):
            assert a.dtype == np.float64 and a.shape == b.shape, label
            assert a.tobytes() == np.ascontiguousarray(b).tobytes(), label
            assert a.flags.c_contiguous and not a.flags.writeable, label
        if k <= 64:
            for x in (lcp, ref):
                W = x.M.base
                assert x.q.base is W and W.shape == (k + 1, k) and W.flags.c_contiguous
                assert not W.flags.writeable and np.shares_memory(W, x.M), label
                assert W[:k].tobytes() == x.M.tobytes() and W[k].tobytes() == x.q.tobytes()
                with pytest.raises(ValueError):
                    W.flags.writeable = True  # immutable memory (a bytes object)
        if isinstance(M, np.ndarray) and M.flags.writeable:
            M[...] = 9
            assert lcp.M.tobytes() == ref.M.tobytes(), label
        if isinstance(q, np.ndarray) and q.flags.writeable:
            q[...] = 9
            assert lcp.q.tobytes() == ref.q.tobytes(), label


@pytest.mark.parametrize("k", [1, 3, 64, 65])
def test_fast_and_general_paths_refuse_the_same_inputs_with_the_same_message(k):
    # Whatever path an input takes, a bad one is refused with the general path's
    # message (the entry named): non-finite entries in every position kind, shapes that
    # do not match, a 0-d q, an empty problem.
    M, q = np.eye(k), -np.ones(k)
    cases = []
    for bad in (np.nan, np.inf, -np.inf):
        for where in {(0, 0), (0, k - 1), (k - 1, 0), (k - 1, k - 1)}:
            Mb = M.copy()
            Mb[where] = bad
            cases.append((Mb, q))
        for i in {0, k - 1}:
            qb = q.copy()
            qb[i] = bad
            cases.append((M, qb))
    cases += [(M, np.ones(k + 1)), (np.ones((k, k + 1)), q), (M, np.float64(1.0)),
              (np.ones(k), q), (M, np.ones((k, 2)))]
    for Mb, qb in cases:
        with pytest.raises(ncopt.ProblemError) as fast:
            ncopt.LCP(Mb, qb)
        with pytest.raises(ncopt.ProblemError) as general:
            ncopt.LCP(np.asarray(Mb).tolist(), np.asarray(qb).tolist())
        assert str(fast.value) == str(general.value)
        assert "entry" not in str(fast.value) or ("M has" in str(fast.value)) == (Mb is not M)
    with pytest.raises(ncopt.ProblemError, match="M must have at least one row"):
        ncopt.LCP(np.zeros((0, 0)), np.zeros(0))  # (float64 arrays, yet no fast path)
