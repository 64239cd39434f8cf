"""Stability: on the stiff and extreme families no method gives a silently wrong answer.

Every method either returns solutions that are exact (within ``bench.TOLERANCE``), with
no spurious one and -- when it claims ``complete`` -- none missed, or it flags the
problem: a FAILED or LIMIT_REACHED status, ``degenerate``, or ``info["inaccurate"]``.
Exact enumeration is the reference.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import solution_set

import ncopt
from ncopt.studies import bench

HARD = [s for s in bench.scenes() if s.family in ("stiff", "extreme")]
METHODS = bench.settings(quick=True)


@pytest.fixture(scope="module")
def rows():
    return bench.run(HARD, METHODS, time_limit=60.0)


def test_hard_families_are_covered(rows):
    assert {r["family"] for r in rows} == {"stiff", "extreme"}
    assert {r["method"] for r in rows} == {"enumerate", "milp", "mpcc", "lemke"}
    assert len(rows) == len(HARD) * len(METHODS)


@pytest.mark.parametrize("method", ["enumerate", "milp", "mpcc", "lemke"])
def test_no_silently_wrong_answer(rows, method):
    for r in (r for r in rows if r["method"] == method):
        if r["flagged"]:
            continue
        where = f"{r['scene']} {r['setting']}: {r}"
        assert r["spurious"] == 0, where
        assert r["error"] <= bench.TOLERANCE, where
        if r["complete"]:
            assert r["missed"] == 0 and r["count"] == r["exact_count"], where


def test_complete_methods_are_complete_on_hard_families(rows):
    # enumerate and milp prove their lists on every stiff and extreme scene.
    for r in rows:
        if r["method"] in ("enumerate", "milp"):
            assert r["complete"] and r["count"] == r["exact_count"], r


def test_incomplete_methods_never_claim_completeness(rows):
    assert not any(r["complete"] for r in rows if r["method"] in ("mpcc", "lemke"))


def test_near_the_region_boundary_both_sides_are_decided_exactly():
    # (2.9): mu1 + mu2 < 2 cot(phi) is the region of uniqueness of the bilateral rod;
    # 1e-9 inside, A* is a P-matrix (one solution); 1e-9 outside it is not.
    scene = ncopt.load_scene("problems/painleve_klein.py", contacts=("bilateral", "bilateral"))
    phi = 0.6
    edge = 2 / np.tan(phi)
    for side in (1 - 1e-9, 1 + 1e-9):
        prob = scene.problem(phi=phi, mu2=0.3, mu1=edge * side - 0.3)
        ref = ncopt.solve(prob)
        for method in ("milp", "mpcc", "lemke"):
            sols = ncopt.solve(prob, method=method)
            assert solution_set(sols) <= solution_set(ref) or bench.flagged(sols)
        assert ncopt.solve(prob, method="milp").count == ref.count


@pytest.mark.parametrize("method", ["milp", "mpcc", "lemke"])
def test_positive_diagonal_scaling_leaves_the_solutions_unchanged(method):
    # LCP(D1 M D2, D1 q) has the solutions D2^-1 z; scales from 1e-8 to 1e8.
    rng = np.random.default_rng(12)
    k = 6
    A = rng.standard_normal((k, k))
    M = A @ A.T + 0.2 * np.eye(k) + 0.5 * rng.standard_normal((k, k))
    q = rng.standard_normal(k)
    d1 = 10.0 ** rng.uniform(-8, 8, k)
    d2 = 10.0 ** rng.uniform(-8, 8, k)
    plain = ncopt.solve(ncopt.LCP(M, q), method=method, **({"seed": 1} if method == "mpcc"
                                                            else {}))
    scaled_lcp = ncopt.LCP(d1[:, None] * M * d2[None, :], d1 * q)
    scaled = ncopt.solve(scaled_lcp, method=method, **({"seed": 1} if method == "mpcc"
                                                        else {}))
    ref = ncopt.solve(scaled_lcp)
    assert solution_set(scaled) <= solution_set(ref)
    if method == "milp":
        assert scaled.count == plain.count
        back = sorted(tuple(d2 * s.z) for s in scaled)
        np.testing.assert_allclose(back, sorted(tuple(s.z) for s in plain), rtol=1e-9)
    for s in scaled:
        assert scaled_lcp.residual(s.z) < 1e-12


def test_huge_and_tiny_loads_scale_the_solutions():
    # Loads from 1e-12 to 1e12: the LCP is homogeneous in q, so the solution set scales.
    scene = ncopt.load_scene("problems/painleve_klein.py", contacts=("bilateral", "bilateral"))
    base = ncopt.solve(scene.problem(Y=-1.0, mu1=0.3, mu2=0.2), method="milp")
    for Y in (-1e-12, -1e12):
        sols = ncopt.solve(scene.problem(Y=Y, mu1=0.3, mu2=0.2), method="milp")
        assert sols.complete and sols.count == base.count
        for a, b in zip(sols, base, strict=True):
            np.testing.assert_allclose(a.reactions, -Y * b.reactions, rtol=1e-12)
        assert math.isfinite(sols.residual) and sols.residual < 1e-12
