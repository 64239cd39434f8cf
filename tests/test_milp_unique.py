"""The uniqueness proof of the MILP (ncopt/solvers/_milp_unique.py) against exact enumeration."""

from __future__ import annotations

import numpy as np
import pytest

import ncopt
import ncopt.solvers.milp_ as milp_module
from ncopt.solvers._milp_data import prepare
from ncopt.solvers._milp_unique import pivot_transform, polish_certificate, prove_unique


def _pd_problem(k: int, seed: int) -> ncopt.LCP:
    """``M = B B^T + k I/4 + S`` (S skew): z^T M z > 0 for z != 0, so M is a P-matrix and
    every q has exactly one solution (Cottle-Pang-Stone 3.3.7)."""
    rng = np.random.default_rng(seed)
    B = rng.standard_normal((k, k))
    S = rng.standard_normal((k, k))
    M = B @ B.T + 0.25 * k * np.eye(k) + (S - S.T)
    return ncopt.LCP(M, rng.standard_normal(k))


def _support(sol) -> list[int]:
    return [i for i, v in enumerate(sol.z) if v > 0]


def test_pivot_transform_swaps_the_solution_to_zero():
    """q' = (z*_a, w*_b) exactly (the transform's load is the solution itself), and the
    transform of the transform on the same support is the original data."""
    lcp = _pd_problem(5, 3)
    sol = ncopt.solve(lcp, method="enumerate").solutions[0]
    a = _support(sol)
    pt = pivot_transform(lcp, a)
    _, qp = pt.exact
    want = [sol.exact[i] if i in a else sol.exact_w[i] for i in range(5)]
    assert [ncopt.lcp.exact.to_fraction(v) for v in qp] == [ncopt.lcp.exact.to_fraction(v)
                                                             for v in want]
    back = pivot_transform(pt, a)
    em0, q0 = lcp.exact
    em1, q1 = back.exact
    assert [list(r) for r in em1.entries] == [list(r) for r in em0.entries]
    assert list(q1) == list(q0)


@pytest.mark.parametrize("seed", range(4))
def test_unique_solution_of_a_positive_definite_problem_is_proven(seed):
    """For M with positive definite symmetric part the transform M' has one too
    (``z'^T M' z' = z^T M z`` for the homogeneous pairs), so G = I, R = 0 is a
    certificate and the SDP must find one; enumeration confirms the single solution."""
    lcp = _pd_problem(6, seed)
    ref = ncopt.solve(lcp, method="enumerate")
    assert ref.count == 1 and ref.complete
    got = prove_unique(lcp, _support(ref.solutions[0]))
    assert got["proven"], got


def test_two_or_more_solutions_are_never_claimed_unique():
    """Random small problems, kept when enumeration finds >= 2 solutions: no solution's
    uniqueness may be proven (a second solution violates the proven strict inequality)."""
    rng = np.random.default_rng(7)
    tried = 0
    for _ in range(200):
        k = int(rng.integers(2, 5))
        lcp = ncopt.LCP(rng.standard_normal((k, k)), rng.standard_normal(k))
        ref = ncopt.solve(lcp, method="enumerate")
        if not ref.complete or ref.count < 2:
            continue
        for sol in ref.solutions:
            if not sol.degenerate:
                tried += 1
                assert not prove_unique(lcp, _support(sol))["proven"]
        if tried >= 12:
            break
    assert tried >= 12


def test_degenerate_solution_is_not_tried():
    """M = I, q = (0, 1): the only solution z = 0, w = (0, 1) is degenerate (z_0 = w_0 = 0):
    q' has a zero and no claim is made."""
    lcp = ncopt.LCP(np.eye(2), [0.0, 1.0])
    got = prove_unique(lcp, [])
    assert not got["proven"] and "degenerate" in got["reason"]


def test_tampered_certificates_fail():
    """M = [[2, 1], [-1, 2]] (positive definite part 2I), q = (1, 1): solution z = 0, and
    G = I, R = 0 proves it (A = 2I, g = q > 0).  G = -I (A = -2I), a positive off-diagonal
    G, or a G whose g = G q has a negative entry must not prove anything."""
    lcp = ncopt.LCP([[2.0, 1.0], [-1.0, 2.0]], [1.0, 1.0])
    R = np.zeros((2, 2))
    # polish=False: the check of the pair given, not of a repaired one
    assert prove_unique(lcp, [], G=np.eye(2), R=R, polish=False)["proven"]
    assert not prove_unique(lcp, [], G=-np.eye(2), R=R, polish=False)["proven"]
    assert not prove_unique(lcp, [], G=np.array([[1.0, 0.1], [0.0, 1.0]]), R=R,
                            polish=False)["proven"]
    # A = [[1, 0], [0, 0.04]] - ... stays PD but g = G q = (1 - 0.9*1, ...) checks sign:
    Gneg = np.array([[1.0, -1.5], [0.0, 1.0]])
    data = prepare(pivot_transform(lcp, []), equilibrate=False)
    assert (Gneg @ data.q)[0] < 0
    assert not prove_unique(lcp, [], G=Gneg, R=R, polish=False)["proven"]


# M = [[1, 2], [-2, 1/100]], q = (1, 1): sym(M) = diag(1, 1/100) is positive definite, so
# z = 0 is the only solution and G = I, R = 0 is a certificate (A = diag(1, 1/100),
# g = q).  The proposal G0 = diag(1, 1/1000) misses the cone: G0 M = [[1, 2],
# [-1/500, 1/100000]], sym(G0 M) = [[1, 999/1000], [999/1000, 1/100000]], whose
# determinant 1/100000 - 0.998001 < 0 -- one negative eigenvalue, while g = (1, 1/1000) > 0.
_NEAR = ncopt.LCP([[1.0, 2.0], [-2.0, 0.01]], [1.0, 1.0])
_G_MISS = np.diag([1.0, 0.001])


def test_polish_repairs_a_certificate_that_misses_the_cone():
    """The unpolished proposal fails at the positive definiteness of A (the
    determinant above); the polish from it yields a pair that passes the full check
    (verify_quadratic and g > 0) -- and that pair, checked again on its own without a
    polish, proves it too, so the proof rests on the pair, not on the polish."""
    R = np.zeros((2, 2))
    plain = prove_unique(_NEAR, [], G=_G_MISS, R=R, polish=False)
    assert not plain["proven"] and plain["reason"] == "A not proven positive definite"
    got = prove_unique(_NEAR, [], G=_G_MISS, R=R)
    assert got["proven"] and got["polished"], got
    assert got["unpolished"] == "A not proven positive definite"
    data = prepare(pivot_transform(_NEAR, []), equilibrate=False)
    Gp, Rp = polish_certificate(data.M, data.q, _G_MISS, R)
    off = ~np.eye(2, dtype=bool)
    assert np.all(Gp[off] <= 0.0) and np.all(Rp >= 0.0) and np.all(Gp @ data.q > 0.0)
    A = 0.5 * (Gp @ data.M + data.M.T @ Gp.T) - Rp
    assert np.linalg.eigvalsh(A)[0] > 0.0
    assert prove_unique(_NEAR, [], G=Gp, R=Rp, polish=False)["proven"]


def test_a_broken_polish_is_refused(monkeypatch):
    """Whatever the polish returns is checked like any proposal: a polish that hands back
    G = -I (A = -sym(M), negative definite), a positive off-diagonal, or a G with
    g = G q < 0 (row 0: 1 - 2 * 1 = -1) proves nothing."""
    import ncopt.solvers._milp_unique as unique

    R = np.zeros((2, 2))
    for bad in (-np.eye(2), np.array([[1.0, 0.5], [0.0, 1.0]]),
                np.array([[1.0, -2.0], [0.0, 1.0]])):
        monkeypatch.setattr(unique, "polish_certificate", lambda *a, b=bad, **kw: (b, R))
        got = prove_unique(_NEAR, [], G=_G_MISS, R=R)
        assert not got["proven"] and got["polished"], got


def test_polish_keeps_the_linear_term_positive():
    """find_quadratic with q keeps G q >= 1e-9 q (then scaled by 1/||G||_F <= 1) at
    every iterate: started from a G whose first row gives G q < 0 (1 - 3 = -2), the
    result has G q > 0 and a nonpositive off-diagonal."""
    from ncopt.solvers._milp_quad import find_quadratic

    M = np.array([[1.0, 2.0], [-2.0, 0.01]])
    q = np.array([1.0, 1.0])
    G0 = np.array([[1.0, -3.0], [0.0, 1.0]])
    G, R, lam = find_quadratic(M, max_iter=50, start=(G0, np.zeros((2, 2))), mu=0.01, q=q)
    assert np.all(G @ q > 0.0) and G[0, 1] <= 0.0 and G[1, 0] <= 0.0
    assert np.all(R >= 0.0) and np.array_equal(R, R.T)


def test_milp_closes_by_uniqueness_and_agrees_with_enumeration(monkeypatch):
    """With the attempt moved to the first node, a P-matrix problem is closed by the
    uniqueness proof (same list as enumeration, complete), and a problem with two
    solutions is closed by the tree as before."""
    monkeypatch.setattr(milp_module, "UNIQUE_NODES", 1)
    lcp = _pd_problem(7, 11)
    res = ncopt.solve(lcp, method="milp")
    ref = ncopt.solve(lcp, method="enumerate")
    assert res.complete and res.info["complete_by"] == milp_module.BY_UNIQUENESS
    assert [s.exact for s in res.solutions] == [s.exact for s in ref.solutions]
    two = ncopt.LCP([[-1.0, 0.0], [0.0, 1.0]], [1.0, 1.0])
    res2 = ncopt.solve(two, method="milp")
    assert res2.complete and res2.info["complete_by"] == milp_module.BY_TREE and res2.count == 2


def test_a_stopped_search_names_nothing_its_list_rests_on():
    """``info["complete_by"]`` names what a complete list rests on; a search stopped by
    ``max_nodes`` has no complete list, so no such key (it said "branch and bound")."""
    from ncopt.studies.bench import multibody_problem

    lcp = multibody_problem(20, seed=0).mapping().lcp()
    res = ncopt.solve(lcp, method="milp", max_nodes=2)
    assert not res.complete and res.status is ncopt.Status.LIMIT_REACHED
    assert "complete_by" not in res.info
    full = ncopt.solve(lcp, method="milp")
    assert full.complete and full.info["complete_by"] == milp_module.BY_TREE
