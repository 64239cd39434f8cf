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
