"""Shared test helpers: one checker for "is this a solution", seeded random problems."""

from __future__ import annotations

import itertools
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
SICONOS = ROOT / "tests" / "data" / "siconos"  # copied unchanged from ../shared (Apache-2.0)


def assert_solution(lcp, z, tol: float = 1e-9) -> None:
    """The one shared check that z solves ``w = M z + q``, ``z, w >= 0``, ``z.w = 0``."""
    z = np.asarray(z, dtype=float)
    w = lcp.M @ z + lcp.q
    scale = max(1.0, np.abs(lcp.q).max(), np.abs(lcp.M).sum(axis=1).max() * np.abs(z).max())
    assert (z >= -tol * scale).all(), f"z has a negative entry: {z}"
    assert (w >= -tol * scale).all(), f"w = Mz + q has a negative entry: {w}"
    assert np.abs(np.minimum(z, w)).max() <= tol * scale, f"z and w are not complementary: {z}, {w}"


def exact_solution_set(lcp):
    """Reference: every basis in exact arithmetic, one by one (independent of the tree)."""
    from ncopt.solvers.enumerate_ import brute_force_exact

    return brute_force_exact(lcp)


def solution_set(sols) -> set[tuple]:
    """Exact solutions of a result as a set of tuples of Fraction."""
    return {tuple(Fraction(v) for v in s.exact) for s in sols.solutions}


def principal_minors(M: np.ndarray) -> dict[tuple, float]:
    k = M.shape[0]
    return {a: float(np.linalg.det(M[np.ix_(a, a)]))
            for s in range(1, k + 1) for a in itertools.combinations(range(k), s)}


@pytest.fixture
def rng():
    return np.random.default_rng(20031)


# -- seeded random problem families, shared by every method's cross-checks ----------------
def random_integer_lcp(seed: int, max_k: int = 5):
    """Small integer entries in [-2, 2]: zero minors, ties, degenerate solutions, continua."""
    import ncopt

    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, max_k + 1))
    return ncopt.LCP(rng.integers(-2, 3, (k, k)).astype(float),
                     rng.integers(-2, 3, k).astype(float))


def random_float_lcp(seed: int, k_range=(3, 8)):
    """Dense standard-normal M and q (generic: nondegenerate with probability 1)."""
    import ncopt

    rng = np.random.default_rng(1000 + seed)
    k = int(rng.integers(k_range[0], k_range[1] + 1))
    return ncopt.LCP(rng.standard_normal((k, k)), rng.standard_normal(k))


def ill_conditioned_lcp(seed: int, k: int = 6):
    """M = U diag(1 .. 1e-12) V with random orthogonal U, V: condition number 1e12."""
    import ncopt

    rng = np.random.default_rng(2000 + seed)
    U, _ = np.linalg.qr(rng.standard_normal((k, k)))
    V, _ = np.linalg.qr(rng.standard_normal((k, k)))
    return ncopt.LCP(U @ np.diag(np.logspace(0, -12, k)) @ V, rng.standard_normal(k) * 1e-6)


def game_lcp(A, B, cost: int | None = None):
    """The LCP of the bimatrix game with payoffs A (rows) and B (columns): costs
    ``A' = c - A``, ``B' = c - B`` (c = ``cost``, default ``max + 1``: positive costs),
    ``M = [[0, A'], [B'^T, 0]]``, ``q = -1``.  Its solutions ``z = (x', y')`` are the
    Nash equilibria ``(x'/sum x', y'/sum y')``."""
    import ncopt

    A, B = np.asarray(A), np.asarray(B)
    m, n = A.shape
    c = int(max(A.max(), B.max())) + 1 if cost is None else cost
    M = np.block([[np.zeros((m, m)), c - A], [(c - B).T, np.zeros((n, n))]]).astype(float)
    return ncopt.LCP(M, -np.ones(m + n))


# -- the one contract every registered method keeps ---------------------------------------
def exact_check(lcp, z) -> bool:
    """Is the exact rational z a solution of the LCP's exact data?  (Independent of any
    method: plain Fractions, ``w = M z + q``, ``z, w >= 0``, ``z_i w_i = 0``.)"""
    em, eq = lcp.exact
    zf = [Fraction(v) for v in z]
    if any(v < 0 for v in zf):
        return False
    for i in range(lcp.k):
        wi = Fraction(int(eq[i].p), int(eq[i].q)) + sum(
            (Fraction(int(em.entries[i][j].p), int(em.entries[i][j].q)) * zf[j]
             for j in range(lcp.k) if zf[j] != 0), Fraction(0))
        if wi < 0 or (wi != 0 and zf[i] != 0):
            return False
    return True


def check_method_contract(lcp, method: str, *, must_complete: bool = False, **options):
    """The contract of ``ncopt.solve(lcp, method=...)`` against the exact brute force.

    * every reported solution carries an exact z that solves the exact problem;
    * ``complete=True`` implies the solution set (and the continuum flag) equals the
      brute force's, and NO_SOLUTION + complete means there is none;
    * otherwise the reported solutions are a subset of the true ones (and a continuum is
      never claimed where there is none).
    ``must_complete``: the method (with these options) proves completeness, so it must
    say ``complete=True`` here (the problems are small; no limit is hit).
    Returns the result.
    """
    import math

    import ncopt

    sols = ncopt.solve(lcp, method=method, **options)
    info = ncopt.method_info(sols.method)  # for method="auto": the method it chose
    ref, continuum = exact_solution_set(lcp)
    found = set()
    for s in sols.solutions:
        assert s.exact is not None, f"{method}: a solution without an exact value"
        assert exact_check(lcp, s.exact), f"{method}: reported z = {s.exact} is not a solution"
        found.add(tuple(Fraction(v) for v in s.exact))
    if sols.status is ncopt.Status.CONTINUUM:
        assert continuum, f"{method}: claims a continuum that does not exist"
    if must_complete:
        assert sols.complete, f"{method}: no proof of completeness ({sols.message})"
    if sols.complete:
        assert info.proves_complete, f"{method} claims completeness it cannot prove"
        if continuum:
            assert sols.count == math.inf, f"{method}: complete but missed the continuum"
            assert sols.degenerate, f"{method}: a continuum must be flagged degenerate"
            # representatives of a continuum need not be vertices the brute force lists,
            # but every solution lies on the pieces, which are then all of them
            assert sols.pieces and sols.pieces_complete, f"{method}: pieces not described"
            for z in ref | found:
                assert any(p.contains(z) for p in sols.pieces), f"{method}: {z} on no piece"
        else:
            assert found == ref, (f"{method}: complete=True with {sorted(found)} but the "
                                  f"solutions are {sorted(ref)}")
            assert sols.count == len(ref)
            assert sols.pieces == () and sols.pieces_complete
    elif not continuum:
        assert found <= ref, f"{method}: reported solutions that brute force does not have"
    if sols.pieces_complete:
        assert sols.complete, f"{method}: all the pieces, but not every solution?"
    for p in sols.pieces:  # every vertex an exact solution, whatever the method
        assert all(exact_check(lcp, v) for v in p.vertices), f"{method}: a vertex is wrong"
    return sols


# -- stress families: the float range, power-of-two scalings, near-singular minors --------
def scaled_lcp(lcp, row_exp, col_exp, q_exp: int = 0):
    """``R M C``, ``R q 2^q_exp`` with R = diag(2^row_exp), C = diag(2^col_exp): exact when
    the products stay in the float range (the caller chooses exponents so they do)."""
    import ncopt

    M = np.ldexp(np.asarray(lcp.M), np.add.outer(row_exp, col_exp).astype(int))
    q = np.ldexp(np.asarray(lcp.q), (np.asarray(row_exp) + q_exp).astype(int))
    return ncopt.LCP(M, q)


def one_ulp_from_singular(seed: int, k: int = 3):
    """An integer LCP with one principal 2x2 minor exactly singular, then one of its
    entries moved by one ulp: the minor is nonzero but within rounding of zero."""
    import ncopt

    rng = np.random.default_rng(3000 + seed)
    M = rng.integers(-4, 5, (k, k)).astype(float)
    i, j = rng.choice(k, 2, replace=False)
    p, t, r, s = (float(rng.integers(1, 4)) * float(rng.choice([-1, 1])) for _ in range(4))
    M[i, i], M[i, j], M[j, i], M[j, j] = p * r, p * s, t * r, t * s  # rank one: det = 0
    direction = np.inf if rng.random() < 0.5 else -np.inf
    r, s = (i, i) if rng.random() < 0.5 else (j, j)
    M[r, s] = np.nextafter(M[r, s], direction)
    return ncopt.LCP(M, rng.integers(-3, 4, k).astype(float))


def mixed_magnitude_lcp(seed: int, k: int = 4, spread: int = 150):
    """Entries of magnitude 10^-spread .. 10^spread mixed in one problem."""
    import ncopt

    rng = np.random.default_rng(4000 + seed)
    mag = 10.0 ** rng.integers(-spread, spread + 1, (k, k + 1))
    A = rng.standard_normal((k, k + 1)) * mag
    return ncopt.LCP(A[:, :k], A[:, k])


@pytest.fixture(scope="session", autouse=True)
def compiled_lemke_kernels():
    """Lemke's compiled kernels loaded (on a fresh checkout: compiled, about a minute on
    a busy machine) before any test runs under a time limit -- Lemke's method runs them
    at every size, and the MILP seeds its search with Lemke's solution under a share of
    its own time limit."""
    import ncopt

    ncopt.solve(ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0])),
                method="lemke")
