"""Hostile audit of classify / adversarial_loads (issues 4 and 12), against an independent
exact brute force.

The oracle below counts the solutions of ``w = M z + q`` by their exact supports, in
plain Fractions (no ncopt code): for z's support a and w's support b (disjoint), the
solutions with exactly those supports solve ``M[~b, a] z_a = -q[~b]`` with ``z_a > 0``
and ``(M z + q)_b > 0``.  A unique solution of the equations is one solution when it
meets the strict inequalities; a solution set of positive dimension that meets them is
relatively open in its affine hull, hence a continuum (decided by Fourier-Motzkin on
the strict system).  Every solution has exactly one pair (a, b), so the count is exact.

For k = 2 the count spectrum is found without any angular sort: every open sector of
the plane between generator rays (e_i and -M e_i) is bounded by some ray u, so the
points ``u +- eps perp(u)`` with eps = 2^-12000 |u| (far below any angle between two
distinct rays of float data) meet every sector; each is checked to lie on no ray's
line, so its count is a generic count.  Together these counts are the spectrum.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as F

import numpy as np
import pytest

import ncopt


# -- the independent oracle ----------------------------------------------------------------
def _solve_affine(A, b):
    """x0 and a null-space basis of ``A x = b`` (exact Gauss-Jordan), None if inconsistent."""
    m, n = len(A), len(A[0]) if A else 0
    R = [list(map(F, A[i])) + [F(b[i])] for i in range(m)]
    piv, r = [], 0
    for c in range(n):
        p = next((i for i in range(r, m) if R[i][c] != 0), None)
        if p is None:
            continue
        R[r], R[p] = R[p], R[r]
        R[r] = [v / R[r][c] for v in R[r]]
        for i in range(m):
            if i != r and R[i][c] != 0:
                f = R[i][c]
                R[i] = [x - f * y for x, y in zip(R[i], R[r], strict=True)]
        piv.append(c)
        r += 1
        if r == m:
            break
    if any(R[i][n] != 0 for i in range(r, m)):
        return None
    x0 = [F(0)] * n
    for i, c in enumerate(piv):
        x0[c] = R[i][n]
    basis = []
    for f in (c for c in range(n) if c not in piv):
        v = [F(0)] * n
        v[f] = F(1)
        for i, c in enumerate(piv):
            v[c] = -R[i][f]
        basis.append(v)
    return x0, basis


def _strictly_feasible(G, h) -> bool:
    """Is there t with ``G t > h`` (every row strict)?  Fourier-Motzkin, exact."""
    rows = [(list(map(F, g)), F(v)) for g, v in zip(G, h, strict=True)]
    for j in range(len(G[0]) if G else 0):
        pos = [r for r in rows if r[0][j] > 0]
        neg = [r for r in rows if r[0][j] < 0]
        rows = [r for r in rows if r[0][j] == 0] + [
            ([-gn[j] * x + gp[j] * y for x, y in zip(gp, gn, strict=True)],
             -gn[j] * hp + gp[j] * hn) for gp, hp in pos for gn, hn in neg]
    return all(v < 0 for _, v in rows)


def brute_count(M, q):
    """Number of solutions of ``w = M z + q`` (math.inf for a continuum), exactly."""
    k = len(q)
    M = [[F(v) for v in row] for row in M]
    q = [F(v) for v in q]
    count = 0
    for size in range(k + 1):
        for a in itertools.combinations(range(k), size):
            rest = [i for i in range(k) if i not in a]
            for bs in range(len(rest) + 1):
                for b in itertools.combinations(rest, bs):
                    eq = [i for i in range(k) if i not in b]  # w_i = 0 there
                    if a:
                        res = _solve_affine([[M[i][j] for j in a] for i in eq],
                                            [-q[i] for i in eq])
                        if res is None:
                            continue
                        x0, basis = res
                    elif any(q[i] != 0 for i in eq):
                        continue
                    else:
                        x0, basis = [], []
                    G = [[v[t] for v in basis] for t in range(len(a))]
                    h = [-x0[t] for t in range(len(a))]
                    for i in b:
                        G.append([sum(M[i][j] * v[t] for t, j in enumerate(a)) for v in basis])
                        h.append(-sum(M[i][j] * x0[t] for t, j in enumerate(a)) - q[i])
                    if basis:
                        if _strictly_feasible(G, h):
                            return math.inf
                    elif all(v < 0 for v in h):
                        count += 1
    return count


def _cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def _rays(M):
    g = [(F(1), F(0)), (F(0), F(1)), (-F(M[0][0]), -F(M[1][0])), (-F(M[0][1]), -F(M[1][1]))]
    return [v for v in g if v != (0, 0)]


def spectrum_k2(M) -> dict:
    """count -> a generic exact load with that count, for every sector (module docstring)."""
    out = {}
    rays = _rays(M)
    for u in rays:
        m = max(abs(u[0]), abs(u[1]))
        eps = F(1, 2 ** 12000)
        for s in (1, -1):
            p = (u[0] - s * eps * u[1], u[1] + s * eps * u[0])
            assert all(_cross(p, g) != 0 for g in rays) and m
            out.setdefault(brute_count(M, p), p)
    return out


def exact(M):
    return [[F(float(v)) for v in row] for row in np.asarray(M, dtype=float)]


def test_oracle_on_hand_cases():
    """The oracle itself, on counts derived by hand: M = [[1, 2], [2, 1]], q = (-1, -1)
    has z = (1, 0), (0, 1), (1/3, 1/3) (three); M = [[0]] has a continuum at q = 0, one
    solution at q > 0, none at q < 0; M = [[1, -1], [-1, 1]], q = (-1, 1) has w1 = -w2,
    so w = 0 and z1 = z2 + 1: a continuum; M = [[-1]], q = 1: z = 0 and z = 1."""
    assert brute_count([[1, 2], [2, 1]], [-1, -1]) == 3
    assert [brute_count([[0]], [v]) for v in (0, 1, -1)] == [math.inf, 1, 0]
    assert brute_count([[1, -1], [-1, 1]], [-1, 1]) == math.inf
    assert brute_count([[-1]], [1]) == 2


# -- bugs found by the audit ---------------------------------------------------------------
@pytest.mark.parametrize("scale", [2.0 ** -1000, 2.0 ** 1000, 2.0 ** -1070])
def test_no_solution_certificate_of_a_power_of_two_scaled_double_fold(scale):
    """``adversarial_loads(LCP(-s I))`` raised OverflowError for s = 2^-1000: the Farkas
    certificate measured each facet's depth with floats of ``B_a^-1`` (entries 2^1000).

    Derivation: every cone of M = -s I (s > 0) is spanned by positive multiples of e1,
    e2, so all four are the closed first quadrant.  Loads inside it have 4 solutions,
    loads outside none: counts (0, 4).  Scaling M by s > 0 changes no cone, so the
    loads, margins and counts must equal those of s = 1 exactly: the deepest
    no-solution load in the sense of the docstring (one facet of each cone violated
    by r) is (-1, 0) or (0, -1) with r = 1, the 4-solution load is the bisector with
    r = 1/sqrt(2)."""
    base = ncopt.adversarial_loads(ncopt.LCP(-np.eye(2), [0.0, 0.0]))
    adv = ncopt.adversarial_loads(ncopt.LCP(-scale * np.eye(2), [0.0, 0.0]))
    assert adv.counts == base.counts == (0, 4)
    for a, b in ((adv.multiple, base.multiple), (adv.no_solution, base.no_solution)):
        assert a.exact == b.exact and a.margin == b.margin and a.count == b.count
    assert adv.no_solution.margin <= 1.0 and adv.no_solution.certificate.verify()
    assert brute_count(-np.eye(2), adv.no_solution.exact) == 0
    assert brute_count(-np.eye(2), adv.multiple.exact) == 4
