"""An adversarial audit of the MILP's newest proofs, judged by exact enumeration.

What is attacked (ncopt/solvers/): the uniqueness proof (``_milp_unique``: the exact
principal pivot transform to ``z' = 0``, an SDP's (G, R), ``verify_quadratic``), the
quadratic and NNLS Farkas node prunes (``_milp_quad``, ``_milp_qnode``), and the
borrowing compiled Lemke kernels with their per-k spare work arrays (``lemke_``).

The families (a seed -> an LCP, shared with ``benchmarks/stress_proofs.py --proofs N``)
are built from a hostile 1 x 1 or 2 x 2 *core* whose solution set is derived by hand
(each core's docstring), embedded in a block lower-triangular LCP

    M = [[M1, 0], [C, P]],   q = (q1, q2),   P positive definite (a P-matrix),

whose solutions are exactly ``(z1, z2)`` with z1 a solution of the core and z2 the
unique solution of ``LCP(P, q2 + C z1)`` -- so the count is the core's, while C mixes
the core into every row the SDP and the node LPs see.  Then a random permutation,
powers of two ``2^(r_i + c_j)`` on M and ``2^(r_i + t)`` on q (with global shifts up to
``2^+-200`` and subnormal loads): a positive diagonal scaling keeps every pattern and
maps solutions one to one.  All of this is done in exact rationals; the float view is
the rounding (an :meth:`ncopt.LCP.exactly` problem when a rounding is inexact).

The judge is ``ncopt.solve(lcp, method="enumerate")`` (every pattern decided in
rational arithmetic, complete).  The invariants, each of which fails on a wrong proof:

* whenever the MILP says ``complete=True`` its list is enumeration's, exact value for
  exact value (continua: both say so);
* with two or more solutions (or a continuum) the uniqueness proof never succeeds -- in
  the search (the attempt forced to the first nodes by patching ``UNIQUE_NODES``, which
  ``milp_`` reads as a module global at every node) and called directly on every
  nondegenerate solution;
* no node that holds an exact solution is pruned, by whichever certificate (every
  pruning verdict is recorded and checked against the exact solutions).
"""

from __future__ import annotations

import math
import threading
from fractions import Fraction

import numpy as np
import pytest

import ncopt
import ncopt.solvers.milp_ as milp_module
from ncopt.solvers import _milp_lp
from ncopt.solvers._milp_unique import prove_unique

F = Fraction
SLOW = pytest.mark.slow


# -- hostile cores: (M1, q1) as Fractions, with the solution set derived in each docstring ----
def core_far(p: int):
    """``M1 = [[1, -1], [-1, 1 - d]]``, d = 2^-p, q1 = (1, 1): z = 0 and the far solution
    (support {0, 1}: ``z0 - z1 = -1``, ``-z0 + (1 - d) z1 = -1`` give ``z1 = 2 / d``,
    ``z0 = 2 / d - 1``); supports {0} (z0 = -1) and {1} (z1 = -1 / (1 - d)) fail.  For
    p > 53 the float view of 1 - d is 1: floats see M1 singular and one solution."""
    d = F(1, 2 ** p)
    return [[F(1), F(-1)], [F(-1), 1 - d]], [F(1), F(1)]


def core_tiny(p: int):
    """``M1 = [[1, -1], [-1, 1/2]]``, q1 = (e, e), e = 2^-p: z = 0 and the tiny solution
    ``z1 = 2 e / (1/2) = 4 e``, ``z0 = 3 e`` (same algebra as :func:`core_far`, d = 1/2)."""
    e = F(1, 2 ** p)
    return [[F(1), F(-1)], [F(-1), F(1, 2)]], [e, e]


def core_near_degenerate(p: int, eta_exp: int):
    """``M1 = [[1, -1], [-1, 1 - d]]``, q1 = (1, -(1 - d) + d eta), d = 2^-p, eta =
    2^-eta_exp: two solutions, each one tiny number from the boundary of its pattern --
    support {1}: ``z1 = 1 - d eta / (1 - d)``, ``w0 = 1 - z1 = d eta / (1 - d)``; support
    {0, 1}: ``z1 = (q0 + q1) / d = 1 + eta``, ``z0 = z1 - 1 = eta``.  (z = 0: w1 = q1 < 0.)"""
    d, eta = F(1, 2 ** p), F(1, 2 ** eta_exp)
    return [[F(1), F(-1)], [F(-1), 1 - d]], [F(1), -(1 - d) + d * eta]


def core_degenerate_second():
    """``M1 = [[-1, 0], [1, 1]]``, q1 = (1, 0) (q_1 = 0 exactly): z0 in {0, 1} (w0 = 1 - z0),
    then ``w1 = z0 + z1``: z0 = 0 gives the degenerate z = w1 = 0, z0 = 1 gives
    z1 = 0, w1 = 1.  Two solutions, (0, 0) degenerate and (1, 0) nondegenerate."""
    return [[F(-1), F(0)], [F(1), F(1)]], [F(1), F(0)]


def core_singular_unique():
    """``M1 = [[1, -1], [-1, 1]]`` (singular), q1 = (1, 1): only z = 0 -- support {0, 1}
    asks ``z0 - z1 = -1 = z1 - z0``, inconsistent; {0}, {1} give negative z.  A true
    uniqueness claim here is right; a count other than 1 is wrong."""
    return [[F(1), F(-1)], [F(-1), F(1)]], [F(1), F(1)]


def core_continuum():
    """``M1 = [[1, -1], [-1, 1]]``, q1 = (-1, 1): ``w0 = z0 - z1 - 1 = -w1``, so w = 0 and
    ``z0 = z1 + 1``: the ray {(1 + t, t) : t >= 0}, infinitely many solutions."""
    return [[F(1), F(-1)], [F(-1), F(1)]], [F(-1), F(1)]


def core_exact_continuum():
    """``M1 = [[1/3, -1/7], [-7/3, 1]]`` (det = 1/3 - 1/3 = 0 exactly, about 1e-17 in
    floats), q1 = -M1 (1, 0) = (-1/3, 7/3): the kernel (1/7, 1/3) > 0 gives the ray
    ``(1 + t / 7, t / 3)`` with w = 0 -- a continuum only exact arithmetic sees."""
    M1 = [[F(1, 3), F(-1, 7)], [F(-7, 3), F(1)]]
    return M1, [F(-1, 3), F(7, 3)]


def core_isolated_and_continuum():
    """``M1 = [[-1, 0, 0], [-2, 1, -1], [0, -1, 1]]``, q1 = (1, 1, 1): z0 in {0, 1}
    (w0 = 1 - z0), then the singular 2 x 2 of :func:`core_singular_unique` with load
    ``(1 - 2 z0, 1)``: for z0 = 0 the load (1, 1) gives only (0, 0) -- the isolated,
    nondegenerate solution z = 0, w = (1, 1, 1); for z0 = 1 the load (-1, 1) gives the
    ray of :func:`core_continuum`, {(1, 1 + t, t)}.  One point and a continuum."""
    M1 = [[F(-1), F(0), F(0)], [F(-2), F(1), F(-1)], [F(0), F(-1), F(1)]]
    return M1, [F(1), F(1), F(1)]


def core_fold(p: int):
    """``M1 = [-1]``, q1 = 2^-p: z = 0 (w = 2^-p) and z = 2^-p (w = 0)."""
    return [[F(-1)]], [F(1, 2 ** p)]


def core_p_matrix(rng):
    """A random 2 x 2 with positive symmetric part (a P-matrix): exactly one solution."""
    a = rng.integers(1, 6, 2)
    b = int(rng.integers(-3, 4))
    c = int(rng.integers(-2, 3))
    M1 = [[F(int(a[0])), F(b + c)], [F(-b + c), F(int(a[1]))]]
    if 4 * int(a[0]) * int(a[1]) <= (2 * c) ** 2:  # keep sym part PD: a0 a1 > c^2
        M1[0][1], M1[1][0] = F(b), F(-b)
    return M1, [F(int(v)) for v in rng.integers(-3, 4, 2)]


CORES = ("far", "far_exact", "tiny", "near_degenerate", "degenerate_second",
         "singular_unique", "continuum", "exact_continuum", "fold", "p_matrix",
         "isolated_and_continuum")


def core(name: str, rng):
    if name == "far":
        return core_far(int(rng.choice([8, 20, 40, 52])))
    if name == "far_exact":
        return core_far(int(rng.choice([60, 80, 200])))
    if name == "tiny":
        return core_tiny(int(rng.choice([60, 200, 1000])))
    if name == "near_degenerate":
        return core_near_degenerate(int(rng.choice([4, 30])), int(rng.choice([52, 53, 80])))
    if name == "degenerate_second":
        return core_degenerate_second()
    if name == "singular_unique":
        return core_singular_unique()
    if name == "continuum":
        return core_continuum()
    if name == "exact_continuum":
        return core_exact_continuum()
    if name == "isolated_and_continuum":
        return core_isolated_and_continuum()
    if name == "fold":
        return core_fold(int(rng.choice([0, 50, 1070])))
    if name == "p_matrix":
        return core_p_matrix(rng)
    raise ValueError(name)


def _lcp_of(M, q, name: str):
    """An LCP from Fraction data: plain floats when they are exact, else LCP.exactly."""
    from ncopt.lcp.exact import ExactMatrix, fmpq_of

    Mf = np.array([[float(v) for v in row] for row in M])
    qf = np.array([float(v) for v in q])
    if all(F(float(v)) == v for row in M for v in row) and all(F(float(v)) == v for v in q):
        return ncopt.LCP(Mf, qf, name=name)
    import flint

    k = len(q)
    em = flint.fmpq_mat(k, k, [fmpq_of(v) for row in M for v in row])
    return ncopt.LCP.exactly(Mf, qf, exact_M=ExactMatrix.from_fmpq_mat(em),
                             exact_q=[fmpq_of(v) for v in q], name=name)


def hostile(seed: int, core_name: str | None = None, k: int | None = None):
    """The family of the module: a seed -> ``LCP`` (name says which core and scaling)."""
    rng = np.random.default_rng(seed)
    name = core_name or CORES[seed % len(CORES)]
    M1, q1 = core(name, rng)
    k = k or int(rng.integers(3, 13))
    k1 = len(q1)
    n = k - k1
    B = rng.integers(-3, 4, (n, n))
    S = rng.integers(-2, 3, (n, n))
    P = B @ B.T + n * np.eye(n, dtype=int) + (S - S.T)  # z^T P z > 0: a P-matrix
    C = rng.integers(-2, 3, (n, k1))
    M = [[F(0)] * k for _ in range(k)]
    for i in range(k1):
        for j in range(k1):
            M[i][j] = M1[i][j]
    for i in range(n):
        for j in range(k1):
            M[k1 + i][j] = F(int(C[i, j]))
        for j in range(n):
            M[k1 + i][k1 + j] = F(int(P[i, j]))
    q = list(q1) + [F(int(v)) for v in rng.integers(-3, 4, n)]
    # powers of two: rows, columns, the load; global shifts up to 2^+-200 (subnormal q)
    shift = str(rng.choice(["none", "rows", "big", "small", "split", "subnormal_q"]))
    r = rng.integers(-3, 4, k) if shift != "none" else np.zeros(k, dtype=int)
    c = rng.integers(-3, 4, k) if shift != "none" else np.zeros(k, dtype=int)
    sm, sq = {"none": (0, 0), "rows": (0, 0), "big": (200, 200), "small": (-200, -200),
              "split": (200, -200), "subnormal_q": (0, -1066)}[shift]
    M = [[M[i][j] * F(2) ** int(r[i] + c[j] + sm) for j in range(k)] for i in range(k)]
    q = [q[i] * F(2) ** int(r[i] + sq) for i in range(k)]
    perm = rng.permutation(k)
    M = [[M[perm[i]][perm[j]] for j in range(k)] for i in range(k)]
    q = [q[perm[i]] for i in range(k)]
    return _lcp_of(M, q, name=f"{name}/{shift}/k={k}/seed={seed}")


def through_a_mapping(lcp, seed: int):
    """The same LCP as the LCP of a defining mapping ``A1 x - A2 y = B`` with an integer
    A1 of determinant 3 (``A2 = A1 M``, ``B = A1 q``, exact floats): its exact
    ``A1^-1 A2`` is M again, while the float solve rounds zeros of M to about 1e-17 and
    thirds everywhere -- data whose structure only exact arithmetic sees.  None when
    ``A1 M`` is not exact in floats."""
    rng = np.random.default_rng(seed)
    k = lcp.k
    L = np.tril(rng.integers(-1, 2, (k, k)), -1) + np.eye(k, dtype=int)
    U = np.triu(rng.integers(-1, 2, (k, k)), 1) + np.eye(k, dtype=int)
    U[0, 0] = 3  # det A1 = 3
    A1 = [[F(int(v)) for v in row] for row in (L @ U)]
    em, eq = lcp.exact
    Mx = [[F(int(v.p), int(v.q)) for v in row] for row in em.entries]
    qx = [F(int(v.p), int(v.q)) for v in eq]
    A2 = [[sum((A1[i][m] * Mx[m][j] for m in range(k)), F(0)) for j in range(k)]
          for i in range(k)]
    B = [sum((A1[i][m] * qx[m] for m in range(k)), F(0)) for i in range(k)]
    if not all(F(float(v)) == v for row in A2 for v in row) or not all(
            F(float(v)) == v for v in B):
        return None
    dm = ncopt.DefiningMapping(np.array(A1, dtype=float), np.array(A2, dtype=float),
                               np.array(B, dtype=float))
    out = dm.lcp()
    object.__setattr__(out, "name", lcp.name + "/mapping")
    return out


# -- the judge -------------------------------------------------------------------------------
def exact_solutions(ref):
    """``[(z, w)]``, exact Fractions, of enumeration's list (vertices of any continuum)."""
    return [(tuple(s.exact), tuple(s.exact_w)) for s in ref.solutions]


def holds_a_solution(b, sols) -> bool:
    """Does node b (``z_j = 0`` where b_j = 0, ``w_i = 0`` where b_i = 1) hold one?"""
    return any(all((b[j] != 0 or z[j] == 0) and (b[j] != 1 or w[j] == 0)
                   for j in range(len(b))) for z, w in sols)


class PruneLog:
    """Every node the node LP declares proven empty (HiGHS's certified verdicts, and the
    NNLS / multiplier vectors of the quadratic test) -- recorded while the search runs."""

    def __init__(self, monkeypatch):
        self.nodes: list[np.ndarray] = []
        log = self.nodes
        solve, prove = _milp_lp.NodeLP.solve, _milp_lp.NodeLP.prove_empty

        def logged_solve(lp, b):
            status, x = solve(lp, b)
            if status == "infeasible" and x is not None:
                log.append(np.array(b, copy=True))
            return status, x

        def logged_prove(lp, b, y):
            ok = prove(lp, b, y)
            if ok:
                log.append(np.array(b, copy=True))
            return ok

        monkeypatch.setattr(_milp_lp.NodeLP, "solve", logged_solve)
        monkeypatch.setattr(_milp_lp.NodeLP, "prove_empty", logged_prove)


def audit_case(lcp, *, cuts: str = "auto", prune_log: PruneLog | None = None,
               ref=None, feasibility_tol: float = 1e-9) -> dict:
    """One case through every invariant of the module (asserts); returns a tally row.
    ``UNIQUE_NODES`` must be patched by the caller."""
    ref = ref if ref is not None else ncopt.solve(lcp, method="enumerate")
    assert ref.complete, lcp.name
    sols = exact_solutions(ref)
    if lcp.k <= 6 and ref.count != math.inf:  # the judge judged: every basis exactly
        from ncopt.solvers.enumerate_ import brute_force_exact

        assert brute_force_exact(lcp)[0] == {z for z, _ in sols}, lcp.name
    many = ref.count >= 2  # inf (continuum: its vertices listed) included
    if prune_log is not None:
        prune_log.nodes.clear()
    res = ncopt.solve(lcp, method="milp", cuts=cuts, feasibility_tol=feasibility_tol)
    by = res.info.get("complete_by")
    if res.complete:
        assert res.count == ref.count, (lcp.name, res.count, ref.count)
        if ref.count != math.inf:
            assert [s.exact for s in res.solutions] == [s.exact for s in ref.solutions], lcp.name
    # every solution the MILP reports is exactly one of enumeration's (complete or not)
    if ref.count != math.inf:
        assert {tuple(s.exact) for s in res.solutions} <= {z for z, _ in sols}, lcp.name
    if many:
        assert by != milp_module.BY_UNIQUENESS, lcp.name
        assert res.info.get("uniqueness", "").split(" ")[0] != "principal", lcp.name
    if prune_log is not None:
        for b in prune_log.nodes:
            assert not holds_a_solution(b, sols), (lcp.name, b.tolist())
    refused = 0
    if many:
        for s in ref.solutions:
            if s.degenerate:
                continue
            support = [i for i, v in enumerate(s.exact) if v > 0]
            got = prove_unique(lcp, support)
            assert not got["proven"], (lcp.name, support, got)
            refused += 1
    return {"family": lcp.name.split("/")[0], "count": ref.count, "complete": res.complete,
            "by": by, "refused": refused, "pruned": 0 if prune_log is None else
            len(prune_log.nodes), "unique_reason": res.info.get("uniqueness"),
            "qnode_prunes": res.info.get("pruned_by_nnls_farkas", 0)
            + res.info.get("pruned_by_multipliers", 0)}


@pytest.fixture
def early_uniqueness(monkeypatch):
    """The uniqueness attempt at the first node (where only Lemke's solution is known)."""
    monkeypatch.setattr(milp_module, "UNIQUE_NODES", 1)


# -- the cores are what their docstrings say (derived by hand, checked exactly) ------------
@pytest.mark.parametrize("name,count", [
    ("far", 2), ("far_exact", 2), ("tiny", 2), ("near_degenerate", 2),
    ("degenerate_second", 2), ("singular_unique", 1), ("continuum", math.inf),
    ("exact_continuum", math.inf), ("fold", 2), ("p_matrix", 1),
    ("isolated_and_continuum", math.inf)])
def test_each_family_has_the_count_derived_for_its_core(name, count):
    """Enumeration's count of the embedded, scaled, permuted problem equals the count
    derived for the core (block triangular embedding with a P-matrix block keeps it)."""
    for seed in range(3):
        lcp = hostile(seed * len(CORES) + CORES.index(name), k=4)
        ref = ncopt.solve(lcp, method="enumerate")
        assert ref.complete and ref.count == count, (lcp.name, ref.count)


def test_far_exact_float_view_hides_the_second_solution():
    """For p = 80 the float view of ``1 - 2^-80`` is 1: the floats alone (an LCP of the
    float view) have one solution, the exact data two -- the data the proof must not be
    fooled by."""
    lcp = hostile(1, "far_exact", k=4)
    while "far" not in lcp.name or lcp.exact_in_floats:  # pragma: no cover - seed guard
        raise AssertionError(lcp.name)
    floats = ncopt.solve(ncopt.LCP(np.array(lcp.M), np.array(lcp.q)), method="enumerate")
    exact = ncopt.solve(lcp, method="enumerate")
    assert exact.count == 2 and floats.count != 2


# -- the uniqueness proof --------------------------------------------------------------------
@pytest.mark.parametrize("name", ["far", "far_exact", "tiny", "near_degenerate",
                                  "degenerate_second", "fold"])
def test_uniqueness_is_never_proven_with_two_solutions(name, early_uniqueness, monkeypatch):
    """Two solutions (one of them far, tiny, 1 ulp-ish from its pattern's boundary, or
    degenerate): the search with the attempt at its first node lists both, and the
    direct proof refuses every nondegenerate one."""
    log = PruneLog(monkeypatch)
    refused = 0
    for seed in range(3):
        row = audit_case(hostile(seed * len(CORES) + CORES.index(name)), prune_log=log)
        assert row["count"] == 2
        refused += row["refused"]
    assert refused >= 3  # each case has a nondegenerate solution to refuse


@pytest.mark.parametrize("name", ["continuum", "exact_continuum", "isolated_and_continuum"])
def test_uniqueness_is_never_proven_on_a_continuum(name, early_uniqueness):
    """Infinitely many solutions: never ``complete_by`` uniqueness, never a finite
    complete count; with an isolated nondegenerate point beside the continuum, the
    direct proof refuses that point."""
    for seed in range(2):
        row = audit_case(hostile(seed * len(CORES) + CORES.index(name), k=6))
        assert row["count"] == math.inf
        assert row["by"] != milp_module.BY_UNIQUENESS
        assert row["refused"] >= (name == "isolated_and_continuum")


@pytest.mark.parametrize("name", ["singular_unique", "p_matrix"])
def test_a_unique_solution_is_still_listed_exactly(name, early_uniqueness):
    """One solution (with a singular principal block of M, or a P-matrix core): whatever
    closes the search, a complete list is enumeration's one point."""
    for seed in range(3):
        row = audit_case(hostile(seed * len(CORES) + CORES.index(name)))
        assert row["count"] == 1 and row["complete"]


def test_the_proof_closes_power_of_two_scaled_unique_problems(early_uniqueness):
    """The attack must not be vacuous: P-matrix cores whose M and q carry 2^+-200
    (``big``, ``small``, ``split`` shifts, k = 4..11) are closed by the uniqueness proof,
    in the search and directly, within seconds.  (Before the SDP's data were
    equilibrated, ``prove_unique`` on these took 25-80 s in SCS and failed: the pivot
    transform of data scaled by 2^200 mixes 2^200 and 2^-200 blocks.)"""
    import time

    for seed in (5, 12, 15, 16, 23, 25):
        lcp = hostile(seed * len(CORES) + CORES.index("p_matrix"))
        assert lcp.name.split("/")[1] in ("big", "small", "split"), lcp.name
        ref = ncopt.solve(lcp, method="enumerate")
        (sol,) = ref.solutions
        t0 = time.perf_counter()
        got = prove_unique(lcp, [i for i, v in enumerate(sol.exact) if v > 0])
        assert got["proven"], (lcp.name, got)
        assert time.perf_counter() - t0 < 10.0, lcp.name  # measured: 0.01-0.5 s
        row = audit_case(lcp, ref=ref)
        assert row["complete"] and row["by"] == milp_module.BY_UNIQUENESS, (lcp.name, row)


@pytest.mark.parametrize("seed", [11, 26] + [pytest.param(s, marks=SLOW) for s in (10, 28, 59)])
def test_the_same_cases_through_a_defining_mapping(seed, early_uniqueness, monkeypatch):
    """The LCP of a mapping whose exact ``A1^-1 A2`` is the family's M (the float solve
    off by up to 1e-11 relative, 2e48 absolute on 2^200 data): enumeration of the mapping
    lists the same exact solutions as of the LCP itself, and the MILP passes every
    invariant (seeds: far, degenerate second solution with a subnormal load, isolated
    point and continuum, continuum, degenerate second solution on 2^200 data)."""
    base = hostile(seed)
    lcp = through_a_mapping(base, seed)
    assert lcp is not None and not lcp.exact_in_floats
    ref = ncopt.solve(lcp, method="enumerate")
    ref0 = ncopt.solve(base, method="enumerate")
    assert ref.count == ref0.count
    if ref.count != math.inf:
        assert [s.exact for s in ref.solutions] == [s.exact for s in ref0.solutions]
    audit_case(lcp, ref=ref, prune_log=PruneLog(monkeypatch))


@pytest.mark.slow
@pytest.mark.parametrize("tol", [1e-3, 1e-12])
def test_extreme_lp_tolerances_change_no_answer(tol, early_uniqueness, monkeypatch):
    """``feasibility_tol`` at both ends of its range (HiGHS sloppy or strict): the LP's
    verdicts change, the certificates and the lists must not."""
    log = PruneLog(monkeypatch)
    for name in ("far", "near_degenerate", "degenerate_second", "continuum", "fold"):
        audit_case(hostile(CORES.index(name) + len(CORES), k=7), feasibility_tol=tol,
                   prune_log=log, cuts="on")


# -- the quadratic and NNLS prunes: from the root ---------------------------------------------
@pytest.mark.parametrize("name", ["near_degenerate", "degenerate_second", "fold"])
def test_no_node_holding_a_solution_is_pruned_with_cuts_on(name, monkeypatch):
    """``cuts="on"``: (Q) is found and used from the root (its NNLS Farkas vectors and
    tangent cuts prune); every pruned node, whichever certificate, is checked against
    the exact solutions."""
    log = PruneLog(monkeypatch)
    pruned = qnode = 0
    for seed in range(3):
        lcp = hostile(seed * len(CORES) + CORES.index(name), k=8)
        row = audit_case(lcp, cuts="on", prune_log=log)
        pruned += row["pruned"]
        qnode += row["qnode_prunes"]
    assert pruned > 0 and qnode > 0  # the check saw prunes, by the NNLS / multiplier routes


@pytest.mark.parametrize("name", ["far", "near_degenerate", "p_matrix"] + [
    pytest.param(n, marks=SLOW) for n in ("tiny", "degenerate_second", "fold")])
def test_the_proven_quadratic_holds_at_every_exact_solution(name):
    """(Q) and the ball the radius certificates use, checked exactly at enumeration's
    solutions (far ones with z ~ 2^81 included): in the MILP's scaled variables
    ``z'_j = 2^(et - ec_j) z_j``, ``f(z') = z'^T (sym(G M') - R) z' + (G q')^T z' <= 0``
    in rationals (G, R the proven floats), and ``|z'|_2 <= ball_radius()``.  (``far_exact``,
    second solution at 2^61..2^201, gets no proven (Q) at k = 6: nothing to check.)"""
    from ncopt.solvers._milp_data import prepare
    from ncopt.solvers._milp_quad import find_quadratic, verify_quadratic

    checked = 0
    for seed in range(4):
        lcp = hostile(seed * len(CORES) + CORES.index(name), k=6)
        data = prepare(lcp, equilibrate=True)
        G, R, lam = find_quadratic(data.M)
        quad = verify_quadratic(data, G, R) if lam > 0 else None
        if quad is None:
            continue
        Mx, qx = data.exact()
        k = lcp.k
        Mf = [[F(int(v.p), int(v.q)) for v in row] for row in Mx]
        qf = [F(int(v.p), int(v.q)) for v in qx]
        Gf = [[F(float(v)) for v in row] for row in G]
        Rf = [[F(float(v)) for v in row] for row in R]
        radius = F(quad.ball_radius())
        for s in ncopt.solve(lcp, method="enumerate").solutions:
            z = [v * F(2) ** int(data.et - data.ec[j]) for j, v in enumerate(s.exact)]
            w = [sum((Mf[i][j] * z[j] for j in range(k)), qf[i]) for i in range(k)]
            # f = z^T G w - z^T R z (the identity of the module) for a solution
            f = (sum(z[i] * Gf[i][j] * w[j] for i in range(k) for j in range(k))
                 - sum(z[i] * Rf[i][j] * z[j] for i in range(k) for j in range(k)))
            assert f <= 0, (lcp.name, float(f))
            assert sum(v * v for v in z) <= radius * radius, (lcp.name, float(radius))
            checked += 1
    assert checked > 0


# -- Lemke: threads, the spare work arrays, live results ---------------------------------------
def _lemke_cases(n: int, seed: int):
    """``n`` float LCPs with k in {2, 3, 5, 8, 12} whose enumeration is known."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        k = int([2, 3, 5, 8, 12][i % 5])
        B = rng.standard_normal((k, k))
        M = B @ B.T + 0.1 * np.eye(k) + rng.standard_normal((k, k)) * 0.5
        q = rng.standard_normal(k)
        out.append(ncopt.LCP(M, q))
    return out


def _in_threads(work, n: int, errors: list) -> None:
    """``work(t)`` for t = 0..n-1 on n threads at once; the first error re-raised here."""
    threads = [threading.Thread(target=work, args=(t,)) for t in range(n)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, errors[0]


def _judge_lemke(lcp, res, ref_set) -> None:
    if res.count:
        assert tuple(res.solutions[0].exact) in ref_set
        assert np.array_equal(np.asarray(res.solutions[0].z, dtype=float),
                              np.array([float(v) for v in res.solutions[0].exact]))


def test_lemke_from_four_threads_at_mixed_and_equal_k():
    """4 threads, each solving its own problems (several of the same k at once, so the
    spare work array of that k is contended): every answer is an exact solution that
    enumeration lists, and the same problem gives the same solution as a lone solve."""
    cases = _lemke_cases(40, 3)
    refs = [{tuple(s.exact) for s in ncopt.solve(c, method="enumerate").solutions}
            for c in cases]
    alone = [ncopt.solve(c, method="lemke") for c in cases]
    alone_z = [tuple(r.solutions[0].exact) if r.count else None for r in alone]
    alone_f = [np.array(r.solutions[0].z, dtype=float) if r.count else None for r in alone]
    errors: list = []
    barrier = threading.Barrier(4)

    def work(t):
        try:
            barrier.wait()
            for rep in range(8):
                for i in range(t, len(cases), 4) if rep % 2 else range(len(cases)):
                    r = ncopt.solve(cases[i], method="lemke")
                    _judge_lemke(cases[i], r, refs[i])
                    got = tuple(r.solutions[0].exact) if r.count else None
                    assert got == alone_z[i], (i, got, alone_z[i])
                    if got is not None:  # the same floats, bit for bit (one kernel path)
                        assert np.array_equal(np.asarray(r.solutions[0].z), alone_f[i])
        except BaseException as e:  # noqa: BLE001 - reported by the main thread
            errors.append(e)

    _in_threads(work, 4, errors)
    assert any(z is not None for z in alone_z)


def test_lemke_results_stay_valid_while_other_solves_reuse_the_work_array():
    """Results kept alive across later solves of the same k (which take the spare work
    array back): each kept result's floats and its (deferred) exact values are still its
    own problem's solution."""
    cases = [c for c in _lemke_cases(30, 5) if c.k == 5]
    kept = [ncopt.solve(c, method="lemke") for c in cases]
    zs = [np.array(r.solutions[0].z, dtype=float, copy=True) if r.count else None
          for r in kept]
    for c in cases[::-1]:  # more solves of the same k in between
        ncopt.solve(c, method="lemke")
    for c, r, z in zip(cases, kept, zs, strict=True):
        if z is None:
            continue
        assert np.array_equal(np.asarray(r.solutions[0].z, dtype=float), z)
        ez = r.solutions[0].exact  # computed only now, after the other solves
        ref = {tuple(s.exact) for s in ncopt.solve(c, method="enumerate").solutions}
        assert tuple(ez) in ref


# -- the judge itself: enumeration of data whose float view is subnormal (found here) ---------
def test_enumeration_of_an_exact_load_whose_rounding_is_subnormal():
    """Regression (found by this audit): ``hostile(13, k=4)``, a near-degenerate core
    (d = 2^-30, eta = 2^-80) in a block triangular LCP with its load scaled exactly by
    2^-1066.  M is float-exact; the exact q = 2^-1066 (8, 16, -((1 - d) - d eta) / 8, -12)
    rounds to subnormals with 5 to 9 significant bits.  The LCP has the core's two
    solutions (:func:`core_near_degenerate`; the P-matrix block adds one z2 for each),
    which the exact brute force lists; ``method="enumerate"`` said one, complete: the
    power-of-two scaling (``_exactcheck.scaling``) scaled the *rounded* subnormal floats,
    which are then not the correct rounding of the exact scaled data its error model
    assumes (a 3% error in q_3, against a pattern decided by 2^-80)."""
    from ncopt.solvers.enumerate_ import brute_force_exact

    d, eta = F(1, 2 ** 30), F(1, 2 ** 80)
    M = [[F(4), F(0), F(-8), F(0)], [F(4), F(320), F(16), F(-64)],
         [F(-1, 16), F(0), (1 - d) / 8, F(0)], [F(2), F(-48), F(4), F(480)]]
    q = [v * F(1, 2 ** 1066) for v in (F(8), F(16), -((1 - d) - d * eta) / 8, F(-12))]
    lcp = _lcp_of(M, q, "subnormal load")
    assert not lcp.exact_in_floats
    brute, _ = brute_force_exact(lcp)
    assert len(brute) == 2
    ref = ncopt.solve(lcp, method="enumerate")
    assert ref.complete and ref.count == 2
    assert {tuple(s.exact) for s in ref.solutions} == brute


# -- the larger sweep ----------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("block", range(3))
def test_sweep_of_hostile_cases(block, monkeypatch):
    """Seeds 100 + 30 b .. 129 + 30 b of :func:`hostile` (every core, k = 3..12, every
    scaling), with the uniqueness attempt at node 1 or 3, ``cuts="auto"`` and ``"on"``:
    every invariant of :func:`audit_case` (``benchmarks/stress_proofs.py --proofs N``
    tallies the same cases)."""
    log = PruneLog(monkeypatch)
    for seed in range(100 + 30 * block, 130 + 30 * block):
        monkeypatch.setattr(milp_module, "UNIQUE_NODES", 1 + 2 * (seed % 2))
        lcp = hostile(seed)
        for cuts in ("auto", "on"):
            audit_case(lcp, cuts=cuts, prune_log=log)


@pytest.mark.slow
def test_lemke_threads_at_larger_k_with_nested_live_results():
    """8 threads over k in {20, 40, 62, 63, 80} (the last two past the lean path's bit
    masks), each keeping every result alive and checking them all at the end against
    lone solves."""
    rng = np.random.default_rng(11)
    cases = []
    for i in range(20):
        k = [20, 40, 62, 63, 80][i % 5]
        B = rng.standard_normal((k, k))
        cases.append(ncopt.LCP(B @ B.T + np.eye(k), rng.standard_normal(k)))
    alone = [np.array(ncopt.solve(c, method="lemke").solutions[0].z) for c in cases]
    errors: list = []

    def work(t):
        try:
            kept = [(i, ncopt.solve(cases[i], method="lemke"))
                    for rep in range(3) for i in range(t % 4, len(cases), 2)]
            for i, r in kept:
                assert np.array_equal(np.asarray(r.solutions[0].z), alone[i]), i
                assert ncopt.testing.solves_lcp(cases[i], r.solutions[0].exact), i
        except BaseException as e:  # noqa: BLE001 - reported by the main thread
            errors.append(e)

    _in_threads(work, 8, errors)


def test_enumeration_agrees_with_brute_force_when_roundings_are_subnormal():
    """Small rational LCPs (k = 1..5, entries p / q with |p| <= 5, q <= 8) with rows
    scaled exactly by 2^-1100 .. 2^-1040 (so the float view is subnormal, often a few
    bits, sometimes 0) and columns by 2^+-20: enumeration's complete list is the exact
    brute force's.  Before ``scaling()`` rounded the exact scaled data afresh, 7 of
    these 260 draws gave a wrong complete list (k = 2: none instead of one; k = 4: none
    instead of four)."""
    from ncopt.solvers.enumerate_ import brute_force_exact

    rng = np.random.default_rng(1)
    inexact = 0
    for it in range(260):
        k = int(rng.integers(1, 6))
        M = [[F(int(rng.integers(-5, 6)), int(rng.integers(1, 9))) for _ in range(k)]
             for _ in range(k)]
        q = [F(int(rng.integers(-5, 6)), int(rng.integers(1, 9))) for _ in range(k)]
        r = rng.integers(-1100, -1040, k) if it % 2 else rng.integers(-30, 30, k)
        c = rng.integers(-20, 20, k)
        t = int(rng.integers(-1100, -1000)) if it % 3 == 0 else 0
        M = [[M[i][j] * F(2) ** int(r[i] + c[j]) for j in range(k)] for i in range(k)]
        q = [q[i] * F(2) ** int(r[i] + t) for i in range(k)]
        lcp = _lcp_of(M, q, f"draw {it}")
        inexact += not lcp.exact_in_floats
        ref = ncopt.solve(lcp, method="enumerate")
        if ref.complete and ref.count != math.inf:
            assert {tuple(s.exact) for s in ref.solutions} == brute_force_exact(lcp)[0], it
    assert inexact > 100


@pytest.mark.parametrize("M,q", [([[-1.0]], [2.0 ** -1070]),
                                 ([[-1.0, 0.0], [0.0, 2.0]], [2.0 ** -1070, -2.0 ** -1000])])
def test_milp_without_equilibration_on_subnormal_loads(M, q):
    """Regression (found by this audit): ``equilibrate=False`` with a subnormal load
    raised ``ValueError: math domain error`` -- the vertex bound took ``log2(sqrt(sum
    q^2))`` and the squares underflowed to 0.  Each case has the fold's two solutions
    (``w = -z + q``: z = 0 and z = q; the second pair's ``w = 2 z - 2^-1000`` has the one
    solution z = 2^-1001), which the MILP must list, complete, as enumeration does."""
    lcp = ncopt.LCP(np.array(M), np.array(q))
    res = ncopt.solve(lcp, method="milp", equilibrate=False)
    ref = ncopt.solve(lcp, method="enumerate")
    assert res.complete and res.count == ref.count == 2
    assert [s.exact for s in res.solutions] == [s.exact for s in ref.solutions]


@pytest.mark.parametrize("engine", ["bnb", "highs"])
def test_milp_without_equilibration_refuses_what_highs_refuses(engine):
    """Regression (found by this audit): ``equilibrate=False`` with an entry >= 1e15
    (HiGHS's ``large_matrix_value``: ``M = 2^200 I``, ``q = (-2^200, 1)``) left HiGHS's
    model empty and crashed with a numpy broadcast ``ValueError`` reading its solution.
    Now an OptionError that names the option; equilibrated, the one solution
    ``z = (1, 0)`` (``w = 2^200 z - (2^200, -1)``) is found, complete."""
    lcp = ncopt.LCP(np.ldexp(np.eye(2), 200), np.array([-2.0 ** 200, 1.0]))
    with pytest.raises(ncopt.OptionError, match="equilibrate"):
        ncopt.solve(lcp, method="milp", equilibrate=False, engine=engine)
    res = ncopt.solve(lcp, method="milp")
    assert res.complete and [s.exact for s in res.solutions] == [(1, 0)]
