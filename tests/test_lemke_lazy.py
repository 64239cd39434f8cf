"""method="lemke": the fields computed on first access (exact z, exact w, index) equal
their eager values, and the self-check still rejects a tampered result (issue 20)."""

from __future__ import annotations

import pickle
from fractions import Fraction

import numpy as np
import pytest
from conftest import fraction_solve

import ncopt
from ncopt.solvers.results import LAZY_RECORD, LazyField, Solution
from ncopt.testing import ContractViolation, check_result


def _pattern_solution(M, q, a):
    """The exact solution of pattern ``a`` the old, eager way, by hand: Gauss-Jordan on
    ``M_aa z_a = -q_a`` in Fractions, ``w = M z + q``, and ``det M_aa`` from the same
    elimination (product of the pivots times the sign of the row exchanges)."""
    k = len(q)
    Mf = [[Fraction(float(v)) for v in row] for row in M]
    qf = [Fraction(float(v)) for v in q]
    X, det = fraction_solve([[Mf[i][j] for j in a] for i in a], [[-qf[i]] for i in a])
    z = [Fraction(0)] * k
    for s, i in enumerate(a):
        z[i] = X[s][0]
    w = [sum(Mf[i][j] * z[j] for j in range(k)) + qf[i] for i in range(k)]
    return tuple(z), tuple(w), (1 if det > 0 else -1)


def _batch():
    """P-matrix, general and contact-like LCPs, k = 1 to 12, and the special cases:
    degenerate (no strictly complementary solution), unsolvable (secondary ray), k = 1,
    subnormal and 1e300 entries."""
    out = [("k1", np.array([[2.0]]), np.array([-1.0])),
           ("k1 ray", np.array([[-1.0]]), np.array([-1.0])),
           ("degenerate", np.eye(2), np.array([0.0, -1.0])),
           ("trivial", np.array([[1.0, -3.0], [2.0, 1.0]]), np.array([1.0, 0.0])),
           ("huge", np.array([[2e300, 1e300], [1e300, 3e300]]), np.array([-1e300, -2e300])),
           ("subnormal", np.array([[3e-320, 1e-321], [2e-321, 5e-320]]),
            np.array([-1e-320, -4e-321])),
           ("mixed", np.array([[1e300, 1e-300], [1e-300, 1e-310]]), np.array([-1.0, -1e-310]))]
    for seed in range(24):
        rng = np.random.default_rng(7000 + seed)
        k = 1 + seed % 12
        A = rng.standard_normal((k, k))
        if seed % 3 == 0:
            M = A @ A.T / k + 0.1 * np.eye(k)
        elif seed % 3 == 1:
            M = A
        else:
            M = rng.integers(-2, 3, (k, k)).astype(float)  # ties, singular minors
        out.append((f"random {seed}", M, rng.standard_normal(k)))
    return out


@pytest.mark.parametrize("name, M, q", _batch(), ids=[b[0] for b in _batch()])
def test_lazy_fields_equal_their_eager_values(name, M, q):
    lcp = ncopt.LCP(M, q)
    ncopt.solve(lcp, method="lemke")  # the lean path loaded
    sols = ncopt.solve(lcp, method="lemke")
    if sols.status is not ncopt.Status.SOLVED:
        # a secondary ray (no solution claimed), or a degenerate one decided exactly
        assert sols.status in (ncopt.Status.FAILED, ncopt.Status.CONTINUUM) or not sols.count
        return
    (s,) = sols.solutions
    pending = LAZY_RECORD in s.__dict__ or any(
        isinstance(s.__dict__.get(f"_lazy_{n}"), ncopt.solvers.results.Deferred)
        for n in ("exact", "exact_w", "index"))
    # the eager reference, built before any lazy field is read
    ez, ew, index = _pattern_solution(M, q, list(s.pattern))
    eager = Solution(z=np.array([float(v) for v in ez]), w=np.array([float(v) for v in ew]),
                     index=index, exact=ez, exact_w=ew, residual=s.residual,
                     pattern=s.pattern, degenerate=s.degenerate)
    # repr, summary, as_dict of the untouched lazy solution (they read the lazy fields)
    assert repr(s) == repr(eager) and s.summary() == eager.summary()
    assert s.as_dict() == eager.as_dict()
    assert s.exact == ez and s.exact_w == ew and s.index == index
    assert type(s.index) is int and all(type(v) is Fraction for v in s.exact + s.exact_w)
    np.testing.assert_array_equal(s.z, eager.z)  # the correct rounding of the exact z
    np.testing.assert_array_equal(s.w, eager.w)
    if pending:  # a pickled lazy solution carries the values
        t = pickle.loads(pickle.dumps(ncopt.solve(lcp, method="lemke")[0]))
        assert (t.exact, t.exact_w, t.index) == (ez, ew, index)


def test_a_verified_solution_defers_one_record():
    # The lean path stores one plain tuple (fn, *args) for exact, exact_w and index; the
    # first read of any of them computes all three into their slots and drops the
    # record.  det [[2, 1], [1, 2]] = 3 > 0; z = (4/3, 7/3) solves 2 z1 + z2 = 5,
    # z1 + 2 z2 = 6 (w = 0 on the pattern {0, 1}).
    lcp = ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]))
    ncopt.solve(lcp, method="lemke")
    for first in ("index", "exact", "exact_w"):
        s = ncopt.solve(lcp, method="lemke")[0]
        record = s.__dict__[LAZY_RECORD]
        assert type(record) is tuple and record[1:] == (lcp, (0, 1))
        assert not {"_lazy_exact", "_lazy_exact_w", "_lazy_index"} & s.__dict__.keys()
        pending = LazyField.pending(s, first)
        assert pending is not None and LazyField.pending(s, "physics") is None
        getattr(s, first)
        assert LAZY_RECORD not in s.__dict__ and LazyField.pending(s, first) is None
        assert (s.__dict__["_lazy_exact"], s.__dict__["_lazy_exact_w"],
                s.__dict__["_lazy_index"]) == ((Fraction(4, 3), Fraction(7, 3)), (0, 0), 1)
        assert s.index == 1 and type(s.index) is int
        assert s.exact == (Fraction(4, 3), Fraction(7, 3)) and s.exact_w == (0, 0)
        assert pending.get() == getattr(s, first)
        with pytest.raises(AttributeError):
            s.exact = None  # still frozen
    # pickling and copying carry the values, not the function and the problem
    import copy

    for clone in (lambda x: pickle.loads(pickle.dumps(x)), copy.copy, copy.deepcopy):
        s = ncopt.solve(lcp, method="lemke")[0]
        t = clone(s)
        assert LAZY_RECORD not in t.__dict__ and LAZY_RECORD not in s.__dict__
        assert (t.exact, t.exact_w, t.index) == ((Fraction(4, 3), Fraction(7, 3)), (0, 0), 1)


def test_the_self_check_rejects_a_tampered_lazy_result():
    # The result's deferred exact values are what the contract check reads: a record
    # replaced by one of another point (z off by 1/3) must be caught.
    lcp = ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]))
    ncopt.solve(lcp, method="lemke")
    good = ncopt.solve(lcp, method="lemke")
    check_result(good, lcp, proves=False)
    bad = ncopt.solve(lcp, method="lemke")
    s = bad[0]
    assert LAZY_RECORD in s.__dict__
    s.__dict__[LAZY_RECORD] = (lambda: ((Fraction(5, 3), Fraction(7, 3)), (0, 0), 1),)
    with pytest.raises(ContractViolation, match="not a solution"):
        check_result(bad, lcp, proves=False)


def test_the_deferred_index_falls_back_to_the_exact_minor(monkeypatch):
    # When the float bound cannot tell the sign of det M_aa (basis_sign returns 0), the
    # index comes from the exact principal minor; checked against the hand elimination.
    from ncopt.solvers import lemke_ as lemke_module

    for seed in range(6):
        rng = np.random.default_rng(300 + seed)
        k = 3 + seed
        M, q = rng.standard_normal((k, k)), rng.standard_normal(k)
        lcp = ncopt.LCP(M, q)
        ncopt.solve(lcp, method="lemke")
        sols = ncopt.solve(lcp, method="lemke")
        if sols.status is not ncopt.Status.SOLVED:
            continue
        (s,) = sols.solutions
        assert type(s.__dict__[LAZY_RECORD]) is tuple

        class Undecided:
            @staticmethod
            def basis_sign(_):
                return 0

        with monkeypatch.context() as m:
            m.setattr(lemke_module._kernels, "pick", lambda k: Undecided())
            assert s.index == _pattern_solution(M, q, list(s.pattern))[2]


def test_the_lean_result_builds_its_solution_on_first_read():
    # The lean path leaves ``solutions`` pending (one plain tuple record); the first read
    # builds the one Solution -- the point (4/3, 7/3) of det [[2, 1], [1, 2]] = 3 > 0,
    # w = 0 on the pattern {0, 1} -- and later reads are the stored tuple.  The result
    # stays frozen; pickles and copies carry the solutions, not the record; the
    # proposed float point in info is the solution's z (one array).
    import copy
    import dataclasses

    from ncopt.solvers.results import PENDING_SOLUTIONS

    lcp = ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]))
    ncopt.solve(lcp, method="lemke")
    sols = ncopt.solve(lcp, method="lemke")
    d = sols.__dict__
    assert PENDING_SOLUTIONS in d and "solutions" not in d
    assert sols.status is ncopt.Status.SOLVED and sols.info["pivots"] >= 1
    first = sols.solutions
    assert PENDING_SOLUTIONS not in d and d["solutions"] is first and sols.solutions is first
    assert len(first) == 1 and type(first[0]) is Solution
    s = first[0]
    assert s.exact == (Fraction(4, 3), Fraction(7, 3)) and s.exact_w == (0, 0)
    assert s.pattern == (0, 1) and s.index == 1 and sols.info["raw_z"][0] is s.z
    np.testing.assert_array_equal(s.w, [0.0, 0.0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        sols.solutions = ()
    for clone in (lambda x: pickle.loads(pickle.dumps(x)), copy.copy, copy.deepcopy):
        pending = ncopt.solve(lcp, method="lemke")
        t = clone(pending)
        assert PENDING_SOLUTIONS not in t.__dict__ and PENDING_SOLUTIONS not in pending.__dict__
        assert t.count == 1 and t[0].exact == (Fraction(4, 3), Fraction(7, 3))
    # every reader of the field sees it: count, len, iteration, indexing, residual, dict
    for read in (lambda r: r.count, len, lambda r: list(r), lambda r: r[0],
                 lambda r: r.residual, lambda r: r.as_dict()["solutions"]):
        r = ncopt.solve(lcp, method="lemke")
        read(r)
        assert PENDING_SOLUTIONS not in r.__dict__ and len(r.__dict__["solutions"]) == 1
    check_result(ncopt.solve(lcp, method="lemke"), lcp, proves=False)


def test_a_tampered_pending_solution_is_caught_by_the_self_check():
    # the pending record is what the self-check reads: one whose solution is another
    # point (z off by 1/3, exact record included) must be caught
    from ncopt.solvers.results import PENDING_SOLUTIONS

    lcp = ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]))
    ncopt.solve(lcp, method="lemke")
    bad = ncopt.solve(lcp, method="lemke")
    fn, *args = bad.__dict__[PENDING_SOLUTIONS]

    def other(*a):
        (s,) = fn(*a)
        s.__dict__[LAZY_RECORD] = (lambda: ((Fraction(5, 3), Fraction(7, 3)), (0, 0), 1),)
        return (s,)
    bad.__dict__[PENDING_SOLUTIONS] = (other, *args)
    with pytest.raises(ContractViolation, match="not a solution"):
        check_result(bad, lcp, proves=False)
