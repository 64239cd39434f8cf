"""The two copies of the inner loops (plain Python and numba-compiled) agree bit for bit,
and the choice between them follows the problem's size (Lemke's method: always compiled)."""

import sys

import numpy as np
import pytest

import ncopt
from ncopt.solvers import _kernels


@pytest.fixture(scope="module")
def twin():
    twin = _kernels._twin()
    if twin is None:  # pragma: no cover - numba is a dependency
        pytest.skip("numba is not installed")
    return twin


def _lcp(seed, k):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((k, k))
    M = A @ A.T + 0.1 * rng.standard_normal((k, k)) + np.diag(rng.uniform(0, 2, k))
    return np.ascontiguousarray(M), rng.standard_normal(k) * 10.0 ** rng.integers(-3, 4)


@pytest.mark.parametrize("seed", range(12))
def test_plain_and_compiled_kernels_agree(twin, seed):
    k = 3 + seed % 7
    M, q = _lcp(seed, k)
    for kern in (_kernels, twin):
        assert kern.COMPILED is (kern is twin)
    a = _kernels.scale_data(M, q, 8)
    b = twin.scale_data(M, q, 8)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    r, c, t, Ms, qs, _ = a
    inside = np.zeros(k, dtype=np.bool_)
    inside[::2] = True
    for x, y in zip(_kernels.verify_pattern(Ms, qs, inside, r, c, int(t)),
                    twin.verify_pattern(Ms, qs, inside, r, c, int(t)), strict=True):
        np.testing.assert_array_equal(x, y)
    for x, y in zip(_kernels.lemke_fast(M, q, 1e-12, 1000, 1000, 8, True),
                    twin.lemke_fast(M, q, 1e-12, 1000, 1000, 8, True), strict=True):
        np.testing.assert_array_equal(x, y)  # (NaN residuals compare equal)


def test_overflow_is_inf_in_both_copies(twin):
    # plain math.ldexp raises OverflowError where numba returns inf: ldexp is one behaviour
    for kern in (_kernels, twin):
        assert kern.ldexp(1.5, 1100) == np.inf and kern.ldexp(-1.5, 1100) == -np.inf
        assert kern.ldexp(1.0, -1080) == 0.0 and kern.ldexp(3.0, 2) == 12.0


def test_small_problems_run_plain_python_large_ones_compiled(monkeypatch):
    import sys

    monkeypatch.setattr(_kernels, "_FORCE", "auto")
    monkeypatch.delitem(sys.modules, _kernels._TWIN, raising=False)
    assert _kernels.pick(_kernels.COMPILE_FROM - 1) is _kernels
    big = _kernels.pick(_kernels.COMPILE_FROM)
    assert big.COMPILED
    assert _kernels.pick(1) is big  # once loaded, the compiled copy serves every size
    monkeypatch.setattr(_kernels, "_FORCE", "python")
    assert _kernels.pick(100) is _kernels


@pytest.mark.slow
def test_a_small_enumeration_does_not_import_numba_but_lemke_runs_compiled():
    # enumeration of a small problem starts fast (plain Python); Lemke's method has no
    # plain-Python size band: it runs compiled at every k (issue 20)
    import subprocess
    import sys

    code = ("import sys, ncopt; ncopt.solve(ncopt.LCP([[-1.0, 2.0], [3.0, 1.0]], [1.0, -1.0]));"
            "print('numba' in sys.modules);"
            "ncopt.solve(ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0]), method='lemke');"
            "print('ncopt.solvers._kernels_compiled' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={**__import__("os").environ, "NCOPT_KERNELS": "auto"})
    assert out.stdout.split() == ["False", "True"]
    assert ncopt.solve(ncopt.LCP([[-1.0]], [1.0])).count == 2


def _reference_scaling(M, q, iterations):
    """The documented power-of-two scaling written plainly with frexp/ldexp (no exponent
    table, no row fast path): rows to [1, 2), then Ruiz half-steps on the columns (the
    load column with its own exponent t) and rows, until nothing changes."""
    import math

    k = M.shape[0]
    A = np.column_stack([M, q])
    ex = np.array([[math.frexp(v)[1] if v != 0 else None for v in row] for row in A],
                  dtype=object)
    r = [1 - max((e for e in row if e is not None), default=1) for row in ex]
    cc = [0] * (k + 1)
    for _ in range(iterations):
        changed = False
        for j in range(k + 1):
            es = [ex[i, j] + r[i] + cc[j] for i in range(k) if ex[i, j] is not None]
            step = -(max(es) // 2) if es else 0
            changed |= step != 0
            cc[j] += step
        for i in range(k):
            es = [ex[i, j] + r[i] + cc[j] for j in range(k + 1) if ex[i, j] is not None]
            step = -(max(es) // 2) if es else 0
            changed |= step != 0
            r[i] += step
        if not changed:
            break
    scaled = np.array([[math.ldexp(A[i, j], r[i] + cc[j]) if abs(r[i] + cc[j]) < 2000
                        else 0.0 for j in range(k + 1)] for i in range(k)])
    return np.array(r), np.array(cc[:k]), cc[k], scaled


@pytest.mark.parametrize("seed", range(8))
def test_scaling_matches_a_plain_reference_over_the_float_range(twin, seed):
    # entries from subnormal to 1e300 (exact powers of two apart), zero rows and columns
    rng = np.random.default_rng(seed)
    k = 2 + seed
    M = rng.standard_normal((k, k)) * np.ldexp(1.0, rng.integers(-1070, 1000, (k, k)))
    M[rng.random((k, k)) < 0.2] = 0.0
    q = rng.standard_normal(k) * np.ldexp(1.0, rng.integers(-1070, 1000, k))
    if seed % 3 == 0:
        M[0] = 0.0
    if seed % 4 == 1:  # ordinary data: the row fast path
        M, q = rng.standard_normal((k, k)), rng.standard_normal(k)
    r, c, t, scaled = _reference_scaling(M, q, 8)
    for kern in (_kernels, twin):
        er, ec, et = kern.equilibrate_exponents(M, q, 8)
        np.testing.assert_array_equal(er, r)
        np.testing.assert_array_equal(ec, c)
        assert et == t
        rr, cs, ts, Ms, qs, exact = kern.scale_data(M, q, 8)
        np.testing.assert_array_equal(Ms, scaled[:, :k])
        np.testing.assert_array_equal(qs, scaled[:, k])
        # exact iff every entry survives the round trip
        back = np.ldexp(np.column_stack([Ms, qs]), -(r[:, None] + np.append(c, t)[None, :]))
        assert exact == bool(np.array_equal(back, np.column_stack([M, q])))


@pytest.mark.parametrize("seed", range(6))
def test_condensed_tableau_is_the_inverse_basis_times_the_nonbasic_columns(twin, seed):
    # After any number of pivots the condensed tableau (stored transposed: T[c] is
    # column c) must hold B^-1 A_N and B^-1 q, with B the columns of [I | -M | -1] of
    # the basic variables (from the state), A_N those of the nonbasic ones in the order
    # the state gives: checked against numpy.linalg.solve, independently of the pivoting
    # code.
    rng = np.random.default_rng(100 + seed)
    k = 4 + seed
    M, q = _lcp(seed, k)
    q = -np.abs(q) - 0.1
    A = np.hstack([np.eye(k), -M, -np.ones((k, 1))])
    for kern in (_kernels, twin):
        T = kern.lemke_tableau(M, q)
        S = kern.lemke_state(k)
        kern.lemke_start(T, S, 1e-12)
        for _ in range(rng.integers(0, k)):
            if kern.lemke_run(T, S, 1e-12, 10 ** 6, 1) != _kernels.LEMKE_CONTINUE:
                break
        basis = S[2:2 + k]
        where = S[2 + k:]
        B = A[:, basis]
        np.testing.assert_allclose(T[k + 1], np.linalg.solve(B, q), rtol=1e-9, atol=1e-9)
        for var in range(2 * k + 1):
            if where[var] >= 0:
                np.testing.assert_allclose(T[where[var]], np.linalg.solve(B, A[:, var]),
                                           rtol=1e-9, atol=1e-9)
            else:
                assert basis[-1 - where[var]] == var


@pytest.mark.parametrize("seed", range(10))
def test_verification_from_the_tableau_agrees_with_the_lu_one(twin, seed):
    # The final tableau's inverse is only a starting point: with it, with a useless one
    # (zeros: the LU takes over) or without, the verified answer is the same.
    k = 3 + seed % 6
    M, q = _lcp(seed, k)
    r, c, t, Ms, qs, _ = twin.scale_data(M, q, 8)
    T = twin.lemke_tableau(Ms, qs)
    S = twin.lemke_state(k)
    twin.lemke_start(T, S, 1e-12)
    if twin.lemke_run(T, S, 1e-12, 10 ** 4, 10 ** 4) != _kernels.LEMKE_SOLUTION:
        pytest.skip("secondary ray")
    _, inside = twin.lemke_solution(T, S)
    plain = twin.verify_pattern(Ms, qs, inside, r, c, t)
    assert plain[0] == 1  # these LCPs are well conditioned
    for tab in (T, np.zeros_like(T)):
        got = twin.verify_final_pattern(Ms, qs, inside, r, c, t, tab, S)
        assert got[0] == 1 and got[3] == plain[3] and got[4] == plain[4]
        np.testing.assert_array_equal(got[1], plain[1])  # both the correct rounding
        np.testing.assert_array_equal(got[2], plain[2])


@pytest.mark.parametrize("seed", range(4))
def test_only_the_true_pattern_verifies_even_started_from_the_final_tableau(twin, seed):
    # A P-matrix LCP (M = A A^T + I/10 + a skew part: x^T M x > 0) has exactly one
    # solution; nondegenerate here (generic data), so exactly one of the 2^k patterns
    # carries a strictly complementary solution.  The verification must accept that
    # one and no other -- also when handed Lemke's final tableau and state, whose
    # inverse belongs to the true basis, not to the perturbed pattern it is asked about.
    import itertools

    from conftest import exact_solution_set

    rng = np.random.default_rng(300 + seed)
    k = 6
    A = rng.standard_normal((k, k))
    S_ = rng.standard_normal((k, k))
    M = A @ A.T + 0.1 * np.eye(k) + (S_ - S_.T) / 2
    q = rng.standard_normal(k)
    zs, continuum = exact_solution_set(ncopt.LCP(M, q))
    ((z,),) = (zs,)
    assert not continuum
    truth = tuple(bool(v > 0) for v in z)
    r, c, t, Ms, qs, _ = twin.scale_data(M, q, 8)
    T = twin.lemke_tableau(Ms, qs)
    S = twin.lemke_state(k)
    twin.lemke_start(T, S, 1e-12)
    assert twin.lemke_run(T, S, 1e-12, 10 ** 4, 10 ** 4) == _kernels.LEMKE_SOLUTION
    accepted = []
    for bits in itertools.product((False, True), repeat=k):
        inside = np.array(bits)
        for got in (twin.verify_pattern(Ms, qs, inside, r, c, t),
                    twin.verify_final_pattern(Ms, qs, inside, r, c, t, T, S)):
            if got[0] == 1:
                accepted.append(bits)
                assert list(got[1]) == [float(x) for x in z]  # the correct rounding
    assert accepted == [truth, truth]


def test_a_degenerate_solution_is_decided_exactly_not_by_the_float_proof():
    # M = I, q = (0, -1): the only solution is z = (0, 1), w = (0, 0) -- z_0 = w_0 = 0,
    # degenerate.  No float bound proves w_0 > 0 (it is 0), so the quick proof cannot
    # decide: the lean path hands over (None) and the exact path reports the solution,
    # degenerate, with its exact values.
    from ncopt.solvers.lemke_ import lemke_lean

    lcp = ncopt.LCP(np.eye(2), np.array([0.0, -1.0]))
    kern = _kernels.compiled()
    code, vcode, *_ = kern.lemke_fast(lcp.M, lcp.q, 1e-12, 100, 100, 8, True)
    assert code == _kernels.LEMKE_SOLUTION and vcode != 1
    assert lemke_lean(lcp, {}) is None
    sols = ncopt.solve(lcp, method="lemke")
    assert sols.status is ncopt.Status.SOLVED and sols.degenerate
    assert sols[0].exact == (0, 1) and sols[0].exact_w == (0, 0)


def test_a_callee_changed_after_its_caller_recompiles_the_caller(tmp_path, monkeypatch):
    # numba's cache looks at the caller's own file only; sibling() gives the caller's
    # file a stamp no older than the callee's, so the cached machine code that inlined
    # the old callee is not reused.
    import os
    import sys

    from ncopt.solvers._jitting import sibling

    callee = tmp_path / "ncopt_tmp_callee.py"
    caller = tmp_path / "ncopt_tmp_caller.py"
    caller.write_text("X = 1\n")
    callee.write_text("Y = 2\n")
    os.utime(caller, ns=(10 ** 18, 10 ** 18))
    os.utime(callee, ns=(15 * 10 ** 17, 15 * 10 ** 17))
    monkeypatch.syspath_prepend(str(tmp_path))
    mod = sibling("ncopt_tmp_caller_compiled", str(caller), "ncopt_tmp_callee")
    assert mod.Y == 2 and mod.__name__ == "ncopt_tmp_callee_compiled"
    assert os.stat(caller).st_mtime_ns >= os.stat(callee).st_mtime_ns
    assert sibling("ncopt_tmp_caller", str(caller), "ncopt_tmp_callee").__name__ == \
        "ncopt_tmp_callee"  # a plain caller gets the plain module
    for name in ("ncopt_tmp_callee_compiled", "ncopt_tmp_callee"):
        sys.modules.pop(name, None)


def test_gap_below_is_the_smaller_gap_to_a_neighbouring_float(twin):
    # the correct-rounding test needs min(x - prev(x), next(x) - x) for finite x; the
    # kernels take it from frexp instead of np.nextafter: the two must agree everywhere,
    # powers of two (whose lower gap is half the upper), subnormals, zero, the largest
    # float (whose upper neighbour is inf) and negative numbers included
    rng = np.random.default_rng(7)
    xs = [0.0, -0.0, 1.0, 0.5, 2.0 ** -1022, 2.0 ** -1074, 3 * 2.0 ** -1074, 2.0 ** 1023,
          np.finfo(float).max, np.nextafter(2.0 ** -1022, 0.0), 1.5, 2.0 ** 60, 2.0 ** -900]
    xs += list(rng.standard_normal(50) * np.ldexp(1.0, rng.integers(-1074, 1023, 50)))
    ver = sys.modules["ncopt.solvers._kernels_verify_compiled"]
    from ncopt.solvers import _kernels_verify

    for x in xs + [-x for x in xs]:
        with np.errstate(over="ignore"):  # next(max) is inf
            want = min(x - np.nextafter(x, -np.inf), np.nextafter(x, np.inf) - x)
        assert _kernels_verify.gap_below(x) == want == ver.gap_below(x), x
