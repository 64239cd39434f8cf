"""Every entry point returns within about a second of its time limit (issue 17).

Each runs on a problem that takes far longer than the limit (chosen so; the figures
are in benchmarks/time_limits.py, which prints the overshoot of every entry point in
one run).  The margin here is generous, for a noisy machine: limit 0.5 s, wall < 2.5 s.
What a cut-short call returns must say so (complete False, optimal False, undecided).
"""

from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt

LIMIT = 0.5
MARGIN = 2.0
KLEIN = str(PROBLEMS / "painleve_klein.py")


def contact_lcp(k: int, seed: int = 0):
    """The stress campaign's contact-like LCP: C = A A^T + n I, random J, T, friction,
    M = J C^-1 J^T - J C^-1 T^T diag(mu s) - I."""
    from ncopt.studies.bench import contact_like_lcp

    return contact_like_lcp(k, seed)


def near_identity(k: int, scale: float, seed: int = 0):
    """I + scale R: a P-matrix for small scale (decided only by a full test)."""
    rng = np.random.default_rng(seed)
    return ncopt.LCP(np.eye(k) + scale * rng.standard_normal((k, k)), np.ones(k))


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


@pytest.fixture(scope="module", autouse=True)
def _warm():
    """First use loads compiled kernels and imports solvers (a one-time cost)."""
    ncopt.solve(contact_lcp(40, 9), method="lemke")
    ncopt.adversarial_loads(ncopt.LCP([[-1.0]], [0.0]))


@pytest.mark.slow
@pytest.mark.parametrize("method", ["enumerate", "milp", "mpcc"])
def test_solve_respects_its_time_limit(method):
    """enumerate: 2^30 bases; milp: the MILP benchmark's k = 100 multibody problem (not
    proven within 60 s); mpcc: k = 100, one local solve after another."""
    from ncopt.studies.bench import multibody_problem

    lcp = {"enumerate": lambda: contact_lcp(30),
           "milp": lambda: multibody_problem(k=100, cond=1e2, mu_max=1.0, seed=0).lcp(),
           "mpcc": lambda: contact_lcp(100)}[method]()
    sols, wall = _timed(lambda: ncopt.solve(lcp, method=method, time_limit=LIMIT))
    assert wall < LIMIT + MARGIN
    if method != "mpcc":
        assert not sols.complete


@pytest.mark.slow
def test_lemke_respects_its_time_limit_on_a_large_problem():
    """k = 2000, M = I + R R^T / 50 (positive definite), q < 0: Lemke pivots about k
    times, each updating a 2000 x 4002 tableau; 64 pivots between two looks at the
    clock took 5 s."""
    rng = np.random.default_rng(0)
    R = rng.standard_normal((2000, 50))
    lcp = ncopt.LCP(np.eye(2000) + R @ R.T / 50, -np.ones(2000))
    sols, wall = _timed(lambda: ncopt.solve(lcp, method="lemke", time_limit=LIMIT))
    assert wall < LIMIT + MARGIN


@pytest.mark.slow
@pytest.mark.parametrize("method, lcp", [
    ("exhaustive", near_identity(30, 0.1)),     # 2^30 minors
    ("diagonal_lmi", near_identity(60, 0.05)),  # Clarabel, about 30 s: killed at the limit
    ("diagonal_lmi", near_identity(100, 0.05)),  # one step alone: not tried
])
def test_certify_respects_its_time_limit(method, lcp):
    cert, wall = _timed(lambda: ncopt.certify(lcp, method=method, time_limit=LIMIT))
    assert wall < LIMIT + MARGIN
    assert cert.is_p is None


@pytest.mark.slow
def test_certificate_recheck_respects_its_time_limit():
    """The exact re-check of an exhaustive P certificate costs about what the test did;
    with a time limit it stops and says None (not False)."""
    cert = ncopt.certify(near_identity(28, 0.1), method="exhaustive")  # 2^28 minors
    assert cert.is_p is True
    out, wall = _timed(lambda: cert.verify(time_limit=0.02))
    assert out is None and wall < 0.02 + MARGIN


@pytest.mark.slow
def test_classify_respects_its_time_limit():
    sing, wall = _timed(lambda: ncopt.classify(contact_lcp(16), max_k=16, time_limit=LIMIT))
    assert wall < LIMIT + MARGIN
    assert sing.kind == "undecided" or not sing.counts_exact


@pytest.mark.slow
def test_adversarial_loads_respects_its_time_limit():
    """The issue's case: k = 30 took 7-9 s at time_limit = 5 (a sampled load's MILP got
    the whole time left, and its deferred exact values were computed after it)."""
    limit = 3.0
    adv, wall = _timed(lambda: ncopt.adversarial_loads(contact_lcp(30), time_limit=limit))
    assert wall < limit + 1.5
    for a in (adv.multiple, adv.no_solution):
        assert a is None or not a.optimal


@pytest.mark.slow
def test_sweep_respects_its_time_limit():
    """One chunk of 800 000 points (about 10 s): abandoned at the limit, not finished."""
    from ncopt.studies.sweeps import sweep

    scene = ncopt.load_scene(KLEIN)
    grid = {"phi": np.linspace(0.2, 1.5, 200), "mu1": np.linspace(0, 3, 200),
            "mu2": np.linspace(0, 3, 20)}
    sweep(scene, grid={"mu1": [0.1]}, what="certify", progress=False)  # imports
    ds, wall = _timed(lambda: sweep(scene, grid=grid, what="certify", time_limit=LIMIT,
                                    chunk_size=800_000, progress=False))
    assert wall < LIMIT + MARGIN
    assert ds.attrs["complete"] == 0 and not ds["computed"].values.any()


@pytest.mark.slow
def test_analyze_respects_its_time_limit():
    """k = 30: classify is left out (its minors are for k <= 16: it raised), the other
    stages share the limit."""
    from ncopt.studies.report import analyze

    report, wall = _timed(lambda: analyze(contact_lcp(30), time_limit=LIMIT))
    assert wall < LIMIT + MARGIN
    assert "skipped" in report["singularity"]


@pytest.mark.slow
@pytest.mark.parametrize("command", ["adversary"])
def test_cli_respects_its_time_limit(tmp_path, command):
    """Through the console script the limit covers the whole command, start-up and
    loading included (and a fresh process's first use of the compiled kernels, about
    a second that no clock interrupts: hence the longer limit).  The issue's CLI case
    (the adversary on k = 30) took 10 s at 5; the other commands share the mechanism,
    and benchmarks/time_limits.py measures each."""
    limit = 2.0
    lcp = contact_lcp(30)
    cols = ["\t".join(repr(float(v)) for v in col) for col in lcp.M.T]
    dat = tmp_path / "lcp_k30.dat"
    dat.write_text("30\n0\n30\n30\n30\t30\n" + "\n".join(cols) + "\n"
                   + "\t".join(repr(float(v)) for v in lcp.q) + "\n")
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "ncopt.cli", command, str(dat),
                        "--time-limit", str(limit)], capture_output=True, text=True,
                       timeout=120)
    wall = time.perf_counter() - t0
    assert r.returncode == 0, r.stderr
    assert wall < limit + MARGIN + 0.5
