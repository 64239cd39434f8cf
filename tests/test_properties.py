"""Invariances of the solution set (hypothesis): scaling, permutation, diagonal scaling."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from conftest import solution_set
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import ncopt


@st.composite
def lcps(draw, max_k: int = 5):
    k = draw(st.integers(1, max_k))
    entries = st.integers(-3, 3).map(float) | st.floats(-4, 4, allow_nan=False, width=16)
    M = draw(arrays(np.float64, (k, k), elements=entries))
    q = draw(arrays(np.float64, (k,), elements=entries))
    return ncopt.LCP(M, q)


powers_of_two = st.integers(-6, 6).map(lambda e: 2.0 ** e)


def _solved(lcp):
    sols = ncopt.solve(lcp)
    return sols, (math.inf if sols.count == math.inf else solution_set(sols))


@settings(max_examples=150, deadline=None)
@given(lcps(), powers_of_two)
def test_scaling_q_scales_the_solutions(lcp, t):
    _, base = _solved(lcp)
    _, scaled = _solved(ncopt.LCP(lcp.M, t * lcp.q))
    if base == math.inf:
        assert scaled == math.inf
    else:
        assert scaled == {tuple(Fraction(t) * v for v in z) for z in base}


@settings(max_examples=150, deadline=None)
@given(lcps(), st.randoms(use_true_random=False))
def test_permuting_contacts_permutes_the_solutions(lcp, random):
    perm = list(range(lcp.k))
    random.shuffle(perm)
    P = np.eye(lcp.k)[perm]
    _, base = _solved(lcp)
    _, permuted = _solved(ncopt.LCP(P @ lcp.M @ P.T, P @ lcp.q))
    if base == math.inf:
        assert permuted == math.inf
    else:
        assert permuted == {tuple(z[i] for i in perm) for z in base}


@settings(max_examples=150, deadline=None)
@given(lcps(), st.lists(powers_of_two, min_size=5, max_size=5),
       st.lists(powers_of_two, min_size=5, max_size=5))
def test_positive_diagonal_scaling_maps_solutions_to_solutions(lcp, d_rows, d_cols):
    # (z, w) solves (M, q)  <=>  (E^-1 z, D w) solves (D M E, D q) for positive diagonal D, E.
    k = lcp.k
    D, E = np.diag(d_rows[:k]), np.diag(d_cols[:k])
    _, base = _solved(lcp)
    _, scaled = _solved(ncopt.LCP(D @ lcp.M @ E, D @ lcp.q))
    if base == math.inf:
        assert scaled == math.inf
    else:
        assert scaled == {tuple(v / Fraction(d_cols[i]) for i, v in enumerate(z)) for z in base}


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 7), st.integers(0, 10**6), st.floats(0.01, 100.0))
def test_generic_scaling_keeps_the_count(k, seed, t):
    # Any positive factor (not only powers of two) keeps the count of a generic problem.
    rng = np.random.default_rng(seed)
    M, q = rng.standard_normal((k, k)), rng.standard_normal(k)
    a = ncopt.solve(ncopt.LCP(M, q))
    b = ncopt.solve(ncopt.LCP(M, t * q))
    assert a.count == b.count
    for sa, sb in zip(a, b, strict=True):
        np.testing.assert_allclose(t * sa.z, sb.z, rtol=1e-9, atol=1e-12 * t)
