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


def fraction_solve(A, B):
    """``(X, det A)`` with ``A X = B`` by Gauss-Jordan in Fractions (A nonsingular, B a
    list of rows): a reference independent of flint and of ncopt's eliminations."""
    n = len(A)
    T = [list(A[i]) + list(B[i]) for i in range(n)]
    det = Fraction(1)
    for col in range(n):
        piv = next(r for r in range(col, n) if T[r][col] != 0)
        if piv != col:
            T[col], T[piv] = T[piv], T[col]
            det = -det
        p = T[col][col]
        det *= p
        T[col] = [v / p for v in T[col]]
        for r in range(n):
            if r != col and T[r][col] != 0:
                f = T[r][col]
                T[r] = [u - f * v for u, v in zip(T[r], T[col], strict=True)]
    return [row[n:] for row in T], det


def principal_minors(M: np.ndarray) -> dict[tuple, float]:
    k = M.shape[0]
    return {a: float(np.linalg.det(M[np.ix_(a, a)]))
            for s in range(1, k + 1) for a in itertools.combinations(range(k), s)}


@pytest.fixture
def rng():
    return np.random.default_rng(20031)


# -- seeded random problem families, shared by every method's cross-checks ----------------
# (the contract's own families, :mod:`ncopt.testing`: small integers, dense floats,
# condition 1e12, one ulp from singular, mixed magnitudes, power-of-two scalings)
from ncopt.testing import (  # noqa: E402
    ill_conditioned_lcp,
    mixed_magnitude_lcp,
    one_ulp_from_singular,
    random_float_lcp,
    random_integer_lcp,
    scaled_lcp,
)

__all__ = ["ill_conditioned_lcp", "mixed_magnitude_lcp", "one_ulp_from_singular",
           "random_float_lcp", "random_integer_lcp", "scaled_lcp"]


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


# -- the one contract every registered method keeps (ncopt.testing) ----------------------
def exact_check(lcp, z) -> bool:
    """Is the exact rational z a solution of the LCP's exact data?"""
    from ncopt.testing import solves_lcp

    return solves_lcp(lcp, z)


def check_method_contract(lcp, method: str, *, must_complete: bool = False, **options):
    """``ncopt.solve(lcp, method=method, **options)`` checked by the package's contract
    (:func:`ncopt.testing.check_result`: exact solutions, completeness only when proven
    and then the true list, honest statuses, each solution once); ``must_complete``: the
    method must prove completeness here.  Returns the result."""
    import ncopt
    from ncopt.testing import check_result, proves_complete

    sols = ncopt.solve(lcp, method=method, **options)
    check_result(sols, lcp, f"{method} on {lcp!r}"[:200],
                 proves=proves_complete(sols.method if method == "auto" else method, options),
                 must_complete=must_complete)
    return sols


@pytest.fixture(scope="session", autouse=True)
def compiled_lemke_kernels():
    """Lemke's compiled kernels loaded (on a fresh checkout: compiled, about a minute on
    a busy machine) before any test runs under a time limit -- Lemke's method runs them
    at every size, and the MILP seeds its search with Lemke's solution under a share of
    its own time limit."""
    import ncopt

    ncopt.solve(ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0])),
                method="lemke")
