"""The one-call Lemke kernel ``lemke_fast`` and its verification of the final basis read
in place from the tableau (:mod:`ncopt.solvers._kernels_final`).

Each verified answer is checked against the exact rational solution of its pattern
(``conftest.fraction_solve`` on the float data read as Fractions): a verified pattern
must carry an exact solution that is strictly positive with ``w = M z + q`` strictly
positive off it, and ``floats_ok`` values must be its correct roundings (Python's
``float(Fraction)`` rounds correctly).  The in-place verification must also return the
same floats as the general one it replaces (``verify_final_pattern`` started from the
same tableau, which gathers K, E and the inverse), bit for bit, in both copies.
"""

from fractions import Fraction

import numpy as np
import pytest
from conftest import fraction_solve

from ncopt.solvers import _kernels, _kernels_final, _kernels_scale

SOLUTION = _kernels.LEMKE_SOLUTION


@pytest.fixture(scope="module")
def twin():
    return _kernels._twin() or pytest.skip("numba is not installed")


def _problems():
    """P-matrix, contact-like and degenerate LCPs, and extreme scalings of them."""
    rng = np.random.default_rng(2020)
    out = []
    for k in (1, 2, 3, 4, 5, 7, 9, 12):
        G = rng.standard_normal((k, k))
        S = rng.standard_normal((k, k))
        out.append((G @ G.T / k + (S - S.T) / 2 + 0.1 * np.eye(k), rng.standard_normal(k)))
        # small integers: ties in the ratio tests, zero entries of q and of M
        out.append((rng.integers(-2, 3, (k, k)).astype(float) + 3 * np.eye(k),
                    rng.integers(-2, 3, k).astype(float)))
        # contact-like: a PSD Delassus part and a friction-like skew coupling
        J = rng.standard_normal((k, max(1, k // 2)))
        C = rng.standard_normal((k, k)) * 0.3
        out.append((J @ J.T + np.tril(C) - np.tril(C).T + 1e-3 * np.eye(k),
                    rng.standard_normal(k)))
    for k in (3, 5, 8):
        # degenerate: w = 0 off a chosen support (q = -M z rounded: the exact w there
        # is an ulp-sized number of either sign, which only the bounds can sign)
        G = rng.standard_normal((k, k))
        M = G @ G.T / k + 0.5 * np.eye(k)
        z = np.where(np.arange(k) < (k + 1) // 2, rng.uniform(0.5, 2.0, k), 0.0)
        out.append((M, -(M @ z)))
        Mi = rng.integers(-2, 3, (k, k)).astype(float) + 4 * np.eye(k)
        out.append((Mi, -(Mi @ np.round(4 * z))))  # integers: w exactly 0 off a
    extra = []
    for M, q in out:
        k = len(q)
        extra.append((M * 2.0 ** 300, q * 2.0 ** -300))      # far apart, exactly scaled
        extra.append((M * 1e300, q))                          # near overflow
        D = np.diag(2.0 ** rng.integers(-450, 450, k))       # rows and columns 2^+-450
        extra.append((D @ M @ D, D @ q))
        qs = q.copy()
        qs[0] = 5e-320                                        # a subnormal load
        extra.append((M, qs))
    return out + extra


PROBLEMS = _problems()


def _exact_check(M, q, res):
    """The claims of one ``lemke_fast`` answer, decided in rational arithmetic."""
    code, vcode, sign, ok, pivots, residual, values, support = res
    k = len(q)
    if code != SOLUTION or vcode == 0:
        return
    a = list(support)
    rest = [i for i in range(k) if i not in a]
    F = [[Fraction(float(x)) for x in row] for row in M]
    Fq = [Fraction(float(x)) for x in q]
    if a:
        X, det = fraction_solve([[F[i][j] for j in a] for i in a], [[-Fq[i]] for i in a])
        assert det != 0
        u = [row[0] for row in X]
    else:
        u = []
    w = [sum((F[i][j] * uj for j, uj in zip(a, u, strict=True)), Fq[i]) for i in rest]
    if vcode == 1:
        assert all(x > 0 for x in u) and all(x > 0 for x in w)
        if ok:
            z_ref = np.zeros(k)
            w_ref = np.zeros(k)
            z_ref[a] = [float(x) for x in u]
            w_ref[rest] = [float(x) for x in w]
            np.testing.assert_array_equal(values[:k], z_ref)
            np.testing.assert_array_equal(values[k:], w_ref)
            assert np.isfinite(residual) and residual < 1e-14
    else:
        assert vcode == -1 and (any(x < 0 for x in u) or any(x < 0 for x in w))


def _general(kern, M, q):
    """The pivots by the chunked kernels and the general verification
    (``verify_final_pattern`` from the final tableau: K, E, R0 gathered)."""
    r, c, t, Ms, qs, exact = kern.scale_data(M, q, 8)
    if not (qs < 0).any() or not exact:
        return None
    T = kern.lemke_tableau(Ms, qs)
    S = kern.lemke_state(len(q))
    kern.lemke_start(T, S, 1e-12)
    if kern.lemke_run(T, S, 1e-12, 1000, 1000) != SOLUTION:
        return None
    _, inside = kern.lemke_solution(T, S)
    return kern.verify_final_pattern(Ms, qs, inside, r, c, int(t), T, S, False)


@pytest.mark.parametrize("index", range(0, len(PROBLEMS)))
def test_lemke_fast_is_exact_and_equals_the_general_verification(twin, index):
    M, q = PROBLEMS[index]
    M = np.ascontiguousarray(M)
    plain = _kernels.lemke_fast(M, q, 1e-12, 1000, 1000, 8, True)
    compiled = twin.lemke_fast(M, q, 1e-12, 1000, 1000, 8, True)
    for x, y in zip(plain, compiled, strict=True):
        np.testing.assert_array_equal(x, y)
    _exact_check(M, q, compiled)
    ref = _general(twin, M, q)
    code, vcode, _, ok, _, _, values, _ = compiled
    if ref is not None:
        k = len(q)
        assert (vcode, ok) == (ref[0], ref[4])
        if vcode == 1:
            np.testing.assert_array_equal(values[:k], ref[1])
            np.testing.assert_array_equal(values[k:], ref[2])


def test_the_problems_exercise_every_outcome(twin):
    """The set above reaches verified, inconclusive and unverified answers alike (else
    the tests above would prove less than they claim)."""
    seen = set()
    for M, q in PROBLEMS:
        code, vcode, _, ok, *_ = twin.lemke_fast(np.ascontiguousarray(M), q, 1e-12, 1000,
                                                 1000, 8, True)
        seen.add((code == SOLUTION, vcode, bool(ok)))
    assert (True, 1, True) in seen and (True, 0, False) in seen and (False, 0, False) in seen


def _near_singular(eps_ulps):
    """``M_aa`` of the final pattern one (or more) ulps from singular: K = [[1, 1],
    [1, 1 + d]] with d = eps_ulps 2^-52 has det d; q = -(1, 1 + d/2) gives u = K^-1 b =
    (1/2, 1/2) (check: u1 + u2 = 1, u1 + (1 + d) u2 = 1 + d/2), both positive."""
    d = eps_ulps * 2.0 ** -52
    return np.array([[1.0, 1.0], [1.0, 1.0 + d]]), np.array([-1.0, -(1.0 + d / 2)])


@pytest.mark.parametrize("ulps", [1, 2, 64, 2 ** 20])
def test_near_singular_bases_are_never_wrongly_verified(twin, ulps):
    M, q = _near_singular(ulps)
    for kern in (_kernels, twin):
        res = kern.lemke_fast(M, q, 1e-12, 1000, 1000, 8, True)
        _exact_check(M, q, res)
        if res[1] == 1 and res[3]:
            np.testing.assert_array_equal(res[6][:2], [0.5, 0.5])


def test_well_conditioned_bases_need_no_fallback(monkeypatch):
    """The tableau's inverse serves (no LU) for the well-conditioned P-matrix bases: the
    in-place path is the one that runs."""
    flags = []
    real = _kernels_final.verify_basis

    def spy(*args):
        out = real(*args)
        flags.append(out[2])
        return out
    monkeypatch.setattr(_kernels_final, "verify_basis", spy)
    for M, q in PROBLEMS[:24:3]:
        _kernels.lemke_fast(np.ascontiguousarray(M), q, 1e-12, 1000, 1000, 8, True)
    assert len(flags) >= 6 and not any(flags)


def test_an_unusable_tableau_inverse_falls_back_to_the_lu_path(monkeypatch):
    """Forced ``fallback`` (as when the tableau's inverse gives beta >= 1): the plain
    kernel then answers by the LU path, with exact answers still."""
    calls = []
    real = _kernels_final.verify_basis

    def refuse(*args):
        calls.append(real(*args))
        return 0, False, True
    monkeypatch.setattr(_kernels_final, "verify_basis", refuse)
    for M, q in PROBLEMS[:12]:
        res = _kernels.lemke_fast(np.ascontiguousarray(M), q, 1e-12, 1000, 1000, 8, True)
        _exact_check(M, q, res)
        if res[0] == SOLUTION and len(q) > 1:
            assert res[1] == 1  # these bases are well conditioned: the LU path proves them
    assert calls


def _final_basis(M, q):
    """Lemke's final basis of ``(M, q)`` in the work space of ``lemke_fast`` (see
    ``_kernels_lemke.lemke_fast``), filled by its steps: ``(TM, W, IW, E, S, ao, wo, a)``
    with ``a`` the support (the rows of z_a listed in ``IW[wo:]``, a in ``IW[ao:]``)."""
    M = np.ascontiguousarray(M)
    k = len(q)
    IW = np.empty(7 * k + 3, np.int64)
    E = np.empty((k + 3, k + 1), np.int64)
    TM = np.empty((3 * k + 18, k))
    W = np.empty((5, k + 2))
    assert _kernels_scale.scale_into(M, q, 8, E, W, TM, k + 2, True)
    TM[:k] = -TM[k + 2:2 * k + 2]
    TM[k] = -1.0
    TM[k + 1] = W[0, :k]
    S = _kernels.lemke_state(k)
    _kernels.lemke_start(TM, S, 1e-12)
    assert _kernels.lemke_run(TM, S, 1e-12, 1000, 1000) == SOLUTION
    IW[:3 * k + 3] = S
    ao, wo = 4 * k + 3, 5 * k + 3
    IW[wo:wo + k] = -1
    for i in range(k):
        if k <= S[2 + i] < 2 * k:
            IW[wo + S[2 + i] - k] = i
    a = np.flatnonzero(IW[wo:wo + k] >= 0)
    IW[ao:ao + len(a)] = a
    return TM, W, IW, E, S, ao, wo, a


def test_a_zero_inverse_gives_fallback_and_a_wrong_start_no_wrong_answer():
    """``verify_basis`` on a tableau whose inverse block is zeroed: ``beta = 1``, so it
    must refuse (fallback); with only the tableau's solution row perturbed by 1e-3 the
    Newton step and the bounds still decide, and the answer equals the exact one."""
    M, q = PROBLEMS[12]  # k = 5, P-matrix
    k = len(q)
    TM, W, IW, E, S, ao, wo, a = _final_basis(M, q)
    n = len(a)

    def run(T):
        values = np.zeros(2 * k)
        out = _kernels_final.verify_basis(T, W, IW, ao, wo, E, n, values)
        return out, values
    (code, ok, fallback), values = run(TM.copy())
    assert (code, fallback) == (1, False)
    _exact_check(M, q, (SOLUTION, code, 0, ok, 0, 0.0, values, a))
    bad = TM.copy()
    for x in a:
        bad[S[2 + k + x], :] = 0.0  # the w_a columns: R = 0
    assert run(bad)[0] == (0, False, True)
    off = TM.copy()
    off[k + 1] *= 1.001
    (code2, ok2, fallback2), values2 = run(off)
    assert not fallback2 and code2 in (0, 1)
    if code2 == 1 and ok2 and ok:
        np.testing.assert_array_equal(values2, values)


def test_the_rows_off_the_support_are_signed_with_the_enclosure_of_u(twin):
    """The sign of ``w_r = (E u* + e)_r`` off the support is proven on the enclosure
    ``u* in s + t + [-err, err]``, not on its centre: the ``|E| err`` term of both
    verifications (in place and ``verify_core``).

    The LCP: ``M = [[4, 1, 0], [1, 4, 0], [1, 1, 4]]``, ``q = (-6, -9, -3 + 2^-20)``;
    on the support ``a = {0, 1}`` the exact ``u* = (1, 2)`` and ``w_2 = 1 + 2 - 3 +
    2^-20 > 0``, Lemke's final basis.  Then (on the scaled data) ``q'_2`` is lowered so
    that the exact ``w'_2 = -2^-40 < 0``: the pattern is no solution any more.  The
    tableau's inverse is spoiled by 1e-3 (``beta ~ 1e-3 < 1``, still usable) and its
    solution row by 1e-6, so the Newton step leaves ``s + t`` about 1e-9 from u*: at
    the centre ``w'_2`` evaluates to about ``+-7.5e-10``, of either sign.  A proof on
    the centre alone would claim the positive ones (code 1, a wrong solution; both
    kernels did, with the term removed); the bounds must leave them undecided."""
    from fractions import Fraction as Fr

    M = np.array([[4.0, 1.0, 0.0], [1.0, 4.0, 0.0], [1.0, 1.0, 4.0]])
    q = np.array([-6.0, -9.0, -3.0 + 2.0 ** -20])
    k = 3
    TM, W, IW, E, S, ao, wo, a = _final_basis(M, q)
    assert a.tolist() == [0, 1]
    n = len(a)
    # the exact w'_2 of the scaled data, and the load q'_2 that makes it -2^-40
    Ms = [[Fr(float(TM[k + 2 + j, i])) for j in range(k)] for i in range(k)]
    qs = [Fr(float(x)) for x in W[0, :k]]
    X, det = fraction_solve([[Ms[i][j] for j in a] for i in a], [[-qs[i]] for i in a])
    assert det != 0 and all(row[0] > 0 for row in X)
    centre = sum((Ms[2][j] * row[0] for j, row in zip(a, X, strict=True)), Fr(0))
    low_q = float(-centre) - 2.0 ** -40
    assert Fr(low_q) + centre == -Fr(2) ** -40  # the exact w'_2 of the lowered load
    Mt = np.ascontiguousarray(TM[k + 2:2 * k + 2].T)
    inside = np.zeros(k, bool)
    inside[a] = True
    positive_centres = 0
    for su in (1.0, -1.0):
        for sr in (1.0, -1.0):
            T = TM.copy()
            Wl = W.copy()
            Wl[0, 2] = low_q
            for x in a:
                T[S[2 + k + x], :] *= 1.0 + sr * 1e-3  # the columns of R
                T[k + 1, IW[wo + x]] *= 1.0 + su * 1e-6  # u~, the rows of z_a
            values = np.zeros(2 * k)
            code, _, fallback = _kernels_final.verify_basis(T, Wl, IW, ao, wo, E, n, values)
            # the centre's value of w'_2: Dot2's out (a work row of verify_basis)
            at_centre = T[3 * k + 2 + _kernels_final._OUT, 2]
            positive_centres += at_centre > 2.0 ** -40
            assert not fallback and code != 1
            for kern in (_kernels, twin):
                general = kern.verify_final_pattern(
                    Mt, Wl[0, :k].copy(), inside, E[k, :k].copy(), E[k + 1, :k].copy(),
                    int(E[k + 1, k]), T[:k + 2].copy(), S, False)
                assert general[0] != 1
    assert positive_centres == 2  # the case exercises the term (else it proves nothing)


def test_rounding_decision_from_the_bits_equals_gap_below(twin):
    """The bit-level ``rounds_to_itself`` of the in-place verification decides as the
    frexp-based one of ``_kernels_verify`` (``err < gap_below(x) / 2``) at the edges:
    zeros, subnormals, the least normal, powers of two (whose gap below is half the one
    above), the largest float, non-finite values; for err at and around half a gap."""
    import sys

    from ncopt.solvers import _kernels_verify

    ver = sys.modules["ncopt.solvers._kernels_verify_compiled"]
    fin = sys.modules["ncopt.solvers._kernels_final_compiled"]
    rng = np.random.default_rng(7)
    xs = [0.0, -0.0, 5e-324, 1e-310, 2.0 ** -1022, 2.0 ** -1021, 0.5, 1.0, 1.5, 3.0,
          2.0 ** 1023, 1.7976931348623157e308, -2.0 ** -1000, np.inf, -np.inf, np.nan]
    xs += list(rng.standard_normal(50) * 10.0 ** rng.integers(-300, 300, 50))
    xs += list(2.0 ** rng.integers(-1074, 1023, 50).astype(float))
    for x in xs:
        g = _kernels_verify.gap_below(x) if np.isfinite(x) else 1.0
        for err in (0.0, 0.25 * g, 0.5 * g, np.nextafter(0.5 * g, 0), g, np.inf, np.nan):
            want = _kernels_verify.rounds_to_itself(x, err)
            assert want == ver.rounds_to_itself(x, err), (x, err)
            assert _kernels_final._rounds_to_itself(x, err) == want, (x, err)
            assert fin._rounds_to_itself(x, err) == want, (x, err)


def _mask_of(support) -> int:
    return sum(1 << int(j) for j in support)


def _work_call(kern, M, q):
    """``lemke_fast_work`` on fresh arrays filled with NaN (stale contents must not leak
    through), finished by ``lemke_fallback`` when it answers ``fallback``:
    ``(code, vcode, ok, pivots, residual, values, mask, fallback)``."""
    k = len(q)
    values = np.full(2 * k, np.nan)
    work = np.full(kern.work_size(k), np.nan)
    code, vcode, ok, fallback, pivots, residual, mask = kern.lemke_fast_work(
        M, q, 1e-12, 1000, 1000, 8, values, work)
    if fallback:
        vcode, _, ok, residual = kern.lemke_fallback(M, q, work, values)
    else:
        # the work variant leaves the residual to its caller (the lean path computes
        # it on first read of the solution): lcp_residual of the values it wrote
        assert np.isnan(residual)
        if vcode == 1:
            residual = kern.lcp_residual(M, q, values[:k].copy(), values[k:].copy())
    return code, vcode, ok, pivots, residual, values, mask, fallback


def test_the_work_variant_returns_lemke_fast_with_its_support_as_bits(twin):
    """``lemke_fast_work`` (+ ``lemke_fallback``) is ``lemke_fast`` (verify True) on the
    caller's arrays, with the support array replaced by the integer whose bit j is set
    iff j is in it, and no sign: in both copies, on every problem, bit for bit; it
    hands back scalars only."""
    for M, q in PROBLEMS:
        M = np.ascontiguousarray(M)
        for kern in (_kernels, twin):
            full = kern.lemke_fast(M, q, 1e-12, 1000, 1000, 8, True)
            code, vcode, ok, pivots, residual, values, mask, _ = _work_call(kern, M, q)
            for x, y in zip(full[:2] + full[3:6], (code, vcode, ok, pivots, residual),
                            strict=True):
                np.testing.assert_array_equal(x, y)
            np.testing.assert_array_equal(values, full[6])
            assert type(mask) is int and mask == _mask_of(full[7])
            assert kern is not twin or type(pivots) is int  # a scalar, not an array


def test_the_work_variant_hands_a_refused_inverse_to_the_lu_path(monkeypatch):
    """Forced ``fallback`` (the tableau's inverse refused, as when beta >= 1):
    ``lemke_fast_work`` decides nothing and says so, ``lemke_fallback`` then answers by
    the LU path exactly as ``lemke_fast`` does (which runs it itself), and the lean
    path's ``_fast`` takes that answer: exact answers still."""
    from ncopt.solvers import lemke_

    monkeypatch.setattr(_kernels_final, "verify_basis", lambda *args: (0, False, True))
    seen = 0
    for M, q in PROBLEMS[:24]:
        M = np.ascontiguousarray(M)
        full = _kernels.lemke_fast(M, q, 1e-12, 1000, 1000, 8, True)
        code, vcode, ok, pivots, residual, values, mask, fallback = _work_call(
            _kernels, M, q)
        if full[0] != SOLUTION or full[1] == 0 and not full[3] and not fallback:
            continue
        assert fallback and (vcode, ok) == (full[1], full[3])
        np.testing.assert_array_equal(values, full[6])
        np.testing.assert_array_equal(residual, full[5])
        res = lemke_._fast(_kernels, M, q, 1e-12, 1000, 1000, 8)
        assert res[:3] == (code, vcode, ok) and res[6] == tuple(full[7].tolist())
        _exact_check(M, q, full)
        seen += vcode == 1
    assert seen >= 6


def test_the_work_variant_refuses_arrays_of_the_wrong_size(twin):
    """The compiled ``lemke_fast_work`` counts no references and writes where it is
    told: arrays too small (or k above 62) must be refused, not written past."""
    M, q = PROBLEMS[12]
    M = np.ascontiguousarray(M)
    k = len(q)
    for kern in (_kernels, twin):
        size = kern.work_size(k)
        for values, work in ((np.empty(2 * k - 1), np.empty(size)),
                             (np.empty(2 * k), np.empty(size - 1))):
            with pytest.raises(AssertionError, match="work_size"):
                kern.lemke_fast_work(M, q, 1e-12, 1000, 1000, 8, values, work)
    big = np.eye(63)
    with pytest.raises(AssertionError, match="k <= 62"):
        twin.lemke_fast_work(big, -np.ones(63), 1e-12, 1000, 1000, 8, np.empty(126),
                             np.empty(twin.work_size(63)))


@pytest.mark.parametrize("k", [61, 62, 63])
def test_lean_lemke_pattern_on_both_sides_of_the_mask_limit(k):
    """The lean path takes the support as a bit mask up to k = 62 (its top bit 61) and
    as an array above: the same pattern either way -- with the top index in the
    support, so that a mask bit lost at the limit would show -- and the pattern of the
    general path, whose exact solution it is."""
    import ncopt
    from ncopt.solvers import lemke_

    rng = np.random.default_rng(k)
    G = rng.standard_normal((k, k))
    M = G @ G.T / k + np.eye(k)  # positive definite: one solution, Lemke finds it
    z = np.where(rng.random(k) < 0.5, rng.uniform(1.0, 2.0, k), 0.0)
    z[-1] = 1.5
    w = np.where(z > 0, 0.0, rng.uniform(1.0, 2.0, k))
    lcp = ncopt.LCP(M, w - M @ z)  # strictly complementary, support where z > 0
    lean = lemke_.lemke_lean(lcp, {})
    assert lean is not None and lean.status is ncopt.Status.SOLVED
    expected = tuple(int(j) for j in np.flatnonzero(z > 0))
    assert lean[0].pattern == expected and k - 1 in lean[0].pattern
    general = lemke_.lemke_(lcp)
    assert general.solutions[0].pattern == expected
    assert lean[0].exact == general.solutions[0].exact_z


def test_remembered_patterns_are_bounded():
    """The lean path remembers at most ``_MASKS_KEPT`` patterns, and a pattern it
    did not keep is still built right."""
    from ncopt.solvers import lemke_

    saved = dict(lemke_._PATTERNS)
    try:
        lemke_._PATTERNS.clear()
        for mask in range(lemke_._MASKS_KEPT + 10):
            pattern = lemke_._pattern_of_mask(mask)
            assert pattern == tuple(j for j in range(mask.bit_length()) if mask >> j & 1)
        assert len(lemke_._PATTERNS) == lemke_._MASKS_KEPT
        assert lemke_._pattern_of_mask((1 << 61) | 5) == (0, 2, 61)
    finally:
        lemke_._PATTERNS.clear()
        lemke_._PATTERNS.update(saved)


def test_the_second_solve_in_a_process_loads_no_kernel():
    """The first ``solve(..., method="lemke")`` of a process takes the general path and
    the next ones the lean path: both call the same kernel, so the second call loads
    nothing more from numba's cache (it once cost 26 ms, three thousand solves)."""
    import subprocess
    import sys

    code = r"""
import numpy as np, ncopt
from ncopt.solvers import _kernels
lcp = ncopt.LCP(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]))
ncopt.solve(lcp, method="lemke")
kern = _kernels.compiled()
count = lambda n: len(getattr(getattr(kern, n), "overloads", ()))
loaded = {n: count(n) for n in _kernels.KERNELS}
ncopt.solve(lcp, method="lemke")
print(sum(loaded.values()), [n for n in loaded if count(n) != loaded[n]])
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split(maxsplit=1)
    if int(out[0]) == 0:
        pytest.skip("numba is not installed: nothing is compiled")
    assert out[1].strip() == "[]"


def test_the_lean_call_through_the_entry_point_equals_the_dispatcher(twin, monkeypatch):
    """``_fast`` calls ``lemke_fast_work``'s compiled entry point directly (no type
    dispatch) once it knows it: the same answers, bit for bit, as through numba's
    dispatcher; and arrays the entry point must not read (a strided q, a Fortran-ordered
    M) go through the dispatcher, with the answer of their contiguous copies."""
    import types

    from ncopt.solvers import lemke_

    via_dispatcher = types.SimpleNamespace(lemke_fast_work=twin.lemke_fast_work,
                                           lemke_fallback=twin.lemke_fallback)
    M0, q0 = np.ascontiguousarray(PROBLEMS[0][0]), PROBLEMS[0][1]
    lemke_._fast(twin, M0, q0, 1e-12, 1000, 1000, 8)
    lemke_._fast(twin, M0, q0, 1e-12, 1000, 1000, 8)
    assert lemke_._ENTRY[1] is twin and lemke_._ENTRY[0] is not None
    for M, q in PROBLEMS:
        M = np.ascontiguousarray(M)
        direct = lemke_._fast(twin, M, q, 1e-12, 1000, 1000, 8)
        other = lemke_._fast(via_dispatcher, M, q, 1e-12, 1000, 1000, 8)
        for x, y in zip(direct, other, strict=True):
            np.testing.assert_array_equal(x, y)
        lemke_._fast(twin, M, q, 1e-12, 1000, 1000, 8)  # twin's entry point known again
        assert lemke_._ENTRY[1] is twin or len(q) > 62
        strided = np.repeat(q, 2)[::2]
        fortran = np.asfortranarray(M)
        calls = []

        def dispatcher(kernels, calls=calls):
            calls.append(1)
            return kernels.lemke_fast_work
        monkeypatch.setattr(lemke_, "_learn_entry", dispatcher)
        for Mx, qx in ((M, strided), (fortran, q)):
            res = lemke_._fast(twin, Mx, qx, 1e-12, 1000, 1000, 8)
            for x, y in zip(res, direct, strict=True):
                np.testing.assert_array_equal(x, y)
        # (a 1 x 1 M and a 1-entry q are contiguous in either order or stride)
        expected = sum(not (Mx.flags.c_contiguous and qx.flags.c_contiguous)
                       for Mx, qx in ((M, strided), (fortran, q)))
        assert len(calls) == expected or len(q) > 62
        assert expected == 2 or len(q) == 1
        monkeypatch.undo()


def test_scaling_into_the_transposed_tableau_equals_the_scaled_data(twin):
    """``scale_into(..., transposed=True)`` (the one-call path: rows that scale by plain
    multiplications four at a time, the others by ldexp) writes exactly the transpose
    of ``scale_data``'s scaled matrix, and the same q' and exactness -- on every
    problem, the 2^+-450 and 1e300 scalings and subnormal loads among them (rows of both
    kinds side by side), in both copies."""
    kinds = set()
    for M, q in PROBLEMS:
        M = np.ascontiguousarray(M)
        k = len(q)
        for kern in (_kernels, twin):
            r, c, t, Ms, qs, exact = kern.scale_data(M, q, 8)
            scale = _kernels_scale if kern is _kernels else twin_scale()
            E = np.empty((k + 3, k + 1), np.int64)
            F = np.full((2, k + 1), np.nan)
            T = np.full((k + 3, k), np.nan)
            assert scale.scale_into(M, q, 8, E, F, T, 2, True) == exact
            np.testing.assert_array_equal(T[2:k + 2], Ms.T)
            np.testing.assert_array_equal(F[0, :k], qs)
            kinds.add(bool(E[k + 2, :k].all()))
    assert kinds == {True, False}  # some problems have rows that leave the normal range


def twin_scale():
    import sys

    return sys.modules["ncopt.solvers._kernels_scale_compiled"]


def test_a_numba_without_the_entry_point_attributes_keeps_the_dispatcher(twin, monkeypatch):
    """``_learn_entry`` reads numba's ``overloads`` / ``entry_point`` defensively: a
    dispatcher without them (another numba) is used as it is, and the answer is the
    same as through the entry point."""
    import types

    from ncopt.solvers import lemke_

    class Bare:  # a dispatcher with no overloads attribute
        def __init__(self, fn):
            self.fn = fn

        def __call__(self, *args):
            return self.fn(*args)

    bare = types.SimpleNamespace(lemke_fast_work=Bare(twin.lemke_fast_work),
                                 lemke_fallback=twin.lemke_fallback)
    monkeypatch.setattr(lemke_, "_ENTRY", (None, None))
    M, q = np.ascontiguousarray(PROBLEMS[0][0]), PROBLEMS[0][1]
    got = lemke_._fast(bare, M, q, 1e-12, 1000, 1000, 8)
    assert lemke_._ENTRY == (None, None)
    for x, y in zip(got, lemke_._fast(twin, M, q, 1e-12, 1000, 1000, 8), strict=True):
        np.testing.assert_array_equal(x, y)


def test_borrowing_kernels_fall_back_to_counted_ones_without_numbas_option(monkeypatch):
    """``jit_for(..., borrowing=True)`` compiles without reference counting only when
    this numba knows the ``_nrt`` option (an underscored, unpromised one); without it
    the kernel is compiled the ordinary way and still runs."""
    numba = pytest.importorskip("numba")
    from ncopt.solvers import _jitting

    def add_one(x):
        return x + 1

    borrowed = _jitting.jit_for("probe" + _jitting.COMPILED_SUFFIX, borrowing=True)(add_one)
    assert borrowed.targetoptions.get("_nrt") is False and borrowed(1) == 2
    monkeypatch.setattr(_jitting, "takes_nrt_option", lambda: False)
    counted = _jitting.jit_for("probe" + _jitting.COMPILED_SUFFIX, borrowing=True)(add_one)
    assert isinstance(counted, numba.core.registry.CPUDispatcher)
    assert "_nrt" not in counted.targetoptions and counted(1) == 2


def test_the_work_space_is_reused_only_when_free(twin):
    """``_fast`` keeps each k's work space for the next solve of that k: a reused one
    full of stale NaNs gives the same answer bit for bit as a fresh one; while one is
    out (a nested solve) another is made; and solves of one k in two threads at once
    give each problem's own answer."""
    import threading

    from ncopt.solvers import lemke_

    cases = [(np.ascontiguousarray(M), q) for M, q in PROBLEMS if len(q) <= 62]
    fresh = [lemke_._fast(twin, M, q, 1e-12, 1000, 1000, 8) for M, q in cases]
    for (M, q), want in zip(cases, fresh, strict=True):
        spare = lemke_._SPARE_WORK[len(q)]
        spare.fill(np.nan)
        got = lemke_._fast(twin, M, q, 1e-12, 1000, 1000, 8)
        assert lemke_._SPARE_WORK[len(q)] is spare  # the same space, back for the next
        for x, y in zip(got, want, strict=True):
            np.testing.assert_array_equal(x, y)
    M, q = cases[0]
    held = lemke_._SPARE_WORK.pop(len(q))  # as a solve in progress holds it
    lemke_._fast(twin, M, q, 1e-12, 1000, 1000, 8)
    assert lemke_._SPARE_WORK[len(q)] is not held
    # two problems of one k large enough (60) that the threads' kernels overlap (they
    # run without the GIL): a shared work space would mix their tableaux
    rng = np.random.default_rng(7)
    big = []
    for _ in range(2):
        G, S = rng.standard_normal((2, 60, 60))
        big.append((np.ascontiguousarray(G @ G.T / 60 + (S - S.T) / 2 + 0.1 * np.eye(60)),
                    rng.standard_normal(60)))
    want = [lemke_._fast(twin, M, q, 1e-12, 5000, 5000, 8) for M, q in big]
    wrong = []

    def solve_many(order):
        for _ in range(100):
            for i in order:
                got = lemke_._fast(twin, *big[i], 1e-12, 5000, 5000, 8)
                try:
                    for x, y in zip(got, want[i], strict=True):
                        np.testing.assert_array_equal(x, y)  # (NaNs equal)
                except AssertionError:
                    wrong.append(i)
    threads = [threading.Thread(target=solve_many, args=(o,))
               for o in ((0, 1), (1, 0))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert wrong == []
