"""The exact reduction of a mechanism through integer rows (``EXACT.solve``,
``EXACT.solve_products``, ``reduce_mechanics(numbers=EXACT)``, ``lcp.exact``).

Every exact result is compared with ``==`` on fmpq to an independent reference computed
here from the definitions with python-flint's own ``fmpq_mat`` (``inv()``, products):

    W = Jf C^-1 Jf^T,  H = -Jf C^-1 T^T diag(mu_j sign v_j),  c = Jf C^-1 (Q - h) + bias

(the contact space of :mod:`ncopt.mechanics.reduction`), and for an all-unilateral
sliding problem the mapping (2.3) is ``x - (W + H) y = c``, so its LCP (3.2) is
``M = W + H``, ``q = c`` (A1 = I).  Data: random floats, rescaled by 2^+-300, with
subnormal entries, and a mass matrix one ulp from singular.
"""

from __future__ import annotations

import numpy as np
import pytest

from ncopt.lcp.arithmetic import BALL, EXACT, FLOAT
from ncopt.mechanics.reduction import reduce_mechanics


@pytest.fixture(autouse=True, params=["integer rows", "default"])
def exact_path(request, monkeypatch):
    """Every test twice: with every exact solve through integer rows (small systems
    included), and with the default dispatch (fmpq_mat below INTEGER_SOLVE_MIN)."""
    if request.param == "integer rows":
        monkeypatch.setattr(EXACT, "INTEGER_SOLVE_MIN", 1)
    return request.param


def fmat(a):
    """A float (or fmpq object) 2-D array as an fmpq_mat, entry by entry."""
    import flint

    a = EXACT.array(a)
    return flint.fmpq_mat(a.shape[0], a.shape[1], list(a.ravel()))


def entries(m) -> list:
    return list(m.entries())


def spd(rng, n, scale=1.0):
    A = rng.standard_normal((n, n))
    C = A @ A.T + n * np.eye(n)
    return 0.5 * (C + C.T) * scale


def reference_space(C, J, T, Q, h, bias, d):
    """W, H, c from the definitions, with fmpq_mat.inv()."""
    import flint

    Ci = fmat(C).inv()
    Jq, Tq = fmat(J), fmat(T)
    W = Jq * Ci * Jq.transpose()
    E = -(Jq * Ci * Tq.transpose())
    k = T.shape[0]
    D = flint.fmpq_mat(k, k, [EXACT.array([d[i]])[0] if i == j else 0
                              for i in range(k) for j in range(k)])
    c = Jq * Ci * (fmat(np.asarray(Q)[:, None]) - fmat(np.asarray(h)[:, None])) \
        + fmat(np.asarray(bias)[:, None])
    return W, E * D, c


def exact_space(C, J, T, Q, h, bias, slip, mu):
    """reduce_mechanics with numbers=EXACT on one point (the mechanics' exact values)."""
    k = J.shape[0]
    ex = EXACT.array
    W, H, c = reduce_mechanics(
        ex(C)[None], ex(h)[None], ex(J)[None], ex(bias)[None], ex(T)[None],
        ex(np.zeros(k))[None], np.asarray(slip, float)[None], np.zeros((1, k), bool),
        ex(Q)[None], ex(mu)[None], numbers=EXACT)
    return W[0], H[0], c[0]


def mechanics(rng, k, n, cscale=1.0, jscale=1.0):
    C = spd(rng, n, cscale)
    J = rng.standard_normal((k, n)) * jscale
    T = rng.standard_normal((k, n)) * jscale
    Q, h, bias = rng.standard_normal(n), rng.standard_normal(n), rng.standard_normal(k)
    slip = rng.choice([-1.0, 1.0], k)
    mu = rng.uniform(0.0, 1.0, k)
    return C, J, T, Q, h, bias, slip, mu


def assert_space_exact(C, J, T, Q, h, bias, slip, mu):
    W, H, c = exact_space(C, J, T, Q, h, bias, slip, mu)
    Wr, Hr, cr = reference_space(C, J, T, Q, h, bias, mu * np.sign(slip))
    assert list(W.ravel()) == entries(Wr)
    assert list(H.ravel()) == entries(Hr)
    assert list(c.ravel()) == entries(cr)


# -- the number type: solve and solve_products -----------------------------------------
@pytest.mark.parametrize("n,p", [(1, 1), (2, 3), (7, 4), (20, 9)])
def test_exact_solve_and_products_equal_fmpq_mat(n, p):
    """A^-1 B and L A^-1 B against fmpq_mat.solve / inv() and fmpq_mat products."""
    rng = np.random.default_rng(n)
    A, B = rng.standard_normal((n, n)), rng.standard_normal((n, p))
    L1, L2 = rng.standard_normal((3, n)), rng.standard_normal((1, n))
    X = EXACT.solve(EXACT.array(A), EXACT.array(B))
    assert list(X.ravel()) == entries(fmat(A).solve(fmat(B)))
    P1, P2 = EXACT.solve_products(EXACT.array(A), EXACT.array(B),
                                  [EXACT.array(L1), EXACT.array(L2)])
    Ai = fmat(A).inv()
    assert list(P1.ravel()) == entries(fmat(L1) * Ai * fmat(B))
    assert list(P2.ravel()) == entries(fmat(L2) * Ai * fmat(B))


def test_exact_solve_is_batched_and_broadcasts():
    """A (2, n, n) with one B (n, p) and lefts (1, q, n): each item as its own solve."""
    rng = np.random.default_rng(3)
    A = rng.standard_normal((2, 4, 4))
    B = rng.standard_normal((4, 2))
    L = rng.standard_normal((1, 3, 4))
    X = EXACT.solve(EXACT.array(A), EXACT.array(B))
    (P,) = EXACT.solve_products(EXACT.array(A), EXACT.array(B), [EXACT.array(L)])
    assert X.shape == (2, 4, 2) and P.shape == (2, 3, 2)
    for i in range(2):
        assert list(X[i].ravel()) == entries(fmat(A[i]).solve(fmat(B)))
        assert list(P[i].ravel()) == entries(fmat(L[0]) * fmat(A[i]).inv() * fmat(B))


@pytest.mark.parametrize("symmetric", [True, False])
def test_products_of_b_transpose_are_symmetric_only_for_symmetric_a(symmetric):
    """B^T A^-1 B is computed on one triangle when A is exactly symmetric; for an A that
    is not (one entry off by an ulp) the full product must come out, unsymmetric."""
    rng = np.random.default_rng(5)
    A = spd(rng, 6)
    if not symmetric:
        A[0, 1] = np.nextafter(A[0, 1], np.inf)
    B = rng.standard_normal((6, 4))
    (P,) = EXACT.solve_products(EXACT.array(A), EXACT.array(B), [EXACT.array(B.T)])
    ref = fmat(B.T) * fmat(A).inv() * fmat(B)
    assert list(P.ravel()) == entries(ref)
    assert (ref == ref.transpose()) == symmetric


def test_exact_solve_of_a_singular_matrix_raises():
    """An exactly singular A (rank 2 of 3) raises ZeroDivisionError, like fmpq_mat."""
    A = EXACT.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]])
    with pytest.raises(ZeroDivisionError):
        EXACT.solve(A, EXACT.array(np.eye(3)))
    with pytest.raises(ZeroDivisionError):
        EXACT.solve_products(A, EXACT.array(np.eye(3)), [EXACT.array(np.eye(3))])


def test_exact_solve_of_incompatible_shapes_names_them():
    import ncopt

    A = EXACT.array(np.eye(3))
    with pytest.raises(ncopt.ProblemError, match=r"A \(3, 3\), B \(2, 1\)"):
        EXACT.solve(A, EXACT.array(np.ones((2, 1))))
    with pytest.raises(ncopt.ProblemError, match=r"L \[\(1, 2\)\]"):
        EXACT.solve_products(A, EXACT.array(np.ones((3, 1))), [EXACT.array(np.ones((1, 2)))])


def test_exact_solve_one_ulp_from_singular():
    """C = [[1, 1], [1, 1 + 2^-52]] (det 2^-52): C^-1 = 2^52 [[1 + 2^-52, -1], [-1, 1]],
    derived by hand from the 2 x 2 adjugate; the float solve cannot see it."""
    import flint

    e = 2.0 ** -52
    A = EXACT.array([[1.0, 1.0], [1.0, 1.0 + e]])
    X = EXACT.solve(A, EXACT.array(np.eye(2)))
    two52 = flint.fmpq(2) ** 52
    assert list(X.ravel()) == [two52 + 1, -two52, -two52, two52]


# -- the reduction -----------------------------------------------------------------------
@pytest.mark.parametrize("k", [1, 3, 8, 28])
def test_exact_contact_space_equals_the_definitions(k):
    assert_space_exact(*mechanics(np.random.default_rng(k), k, k + 4))


@pytest.mark.parametrize("cscale,jscale", [(2.0 ** 300, 2.0 ** -300),
                                           (2.0 ** -300, 2.0 ** 300),
                                           (2.0 ** -1000, 1.0)])
def test_exact_contact_space_at_power_of_two_scales(cscale, jscale):
    """Powers of two far apart in C and in the Jacobians (2^-1000 C: entries of a few
    hundred bits per row; the floats' products would underflow or overflow)."""
    assert_space_exact(*mechanics(np.random.default_rng(11), 5, 7, cscale, jscale))


def test_exact_contact_space_with_subnormal_entries():
    """Subnormal entries in C (off the diagonal: still SPD), in J and T, and a whole
    subnormal row of J: the integer rows carry 2^1074 exactly."""
    rng = np.random.default_rng(13)
    C, J, T, Q, h, bias, slip, mu = mechanics(rng, 4, 6)
    tiny = 5e-324
    C[0, 1] = C[1, 0] = 3 * tiny
    J[1, 2], T[0, 3] = -7 * tiny, 2.0 ** -1060
    J[2] = tiny * np.arange(1, 7)
    assert_space_exact(C, J, T, Q, h, bias, slip, mu)


def test_exact_contact_space_one_ulp_from_a_singular_mass_matrix():
    """C = [[1, 1], [1, 1 + 2^-52]] padded with an identity block: det C = 2^-52."""
    rng = np.random.default_rng(17)
    C = np.eye(4)
    C[:2, :2] = [[1.0, 1.0], [1.0, 1.0 + 2.0 ** -52]]
    _, J, T, Q, h, bias, slip, mu = mechanics(rng, 3, 4)
    assert_space_exact(C, J, T, Q, h, bias, slip, mu)


def test_exact_contact_space_with_a_sticking_contact():
    """A sticking contact's tangent row joins Jf (r = k + 1), and its H column is 0."""
    rng = np.random.default_rng(19)
    C, J, T, Q, h, bias, slip, mu = mechanics(rng, 3, 6)
    slip[1] = 0.0
    ex = EXACT.array
    stuck = np.array([[False, True, False]])
    W, H, c = reduce_mechanics(ex(C)[None], ex(h)[None], ex(J)[None], ex(bias)[None],
                               ex(T)[None], ex(np.zeros(3))[None], slip[None], stuck,
                               ex(Q)[None], ex(mu)[None], tangents=[1], numbers=EXACT)
    Jf = np.vstack([J, T[1:2]])
    Wr, Hr, cr = reference_space(C, Jf, T, Q, h, np.concatenate([bias, [0.0]]),
                                 mu * np.sign(slip) * ~stuck[0])
    assert list(W[0].ravel()) == entries(Wr)
    assert list(H[0].ravel()) == entries(Hr)
    assert list(c[0].ravel()) == entries(cr)


def test_ball_contact_space_encloses_the_exact_one():
    """The ball reduction (same code, BALL) contains the exact values entry by entry."""
    C, J, T, Q, h, bias, slip, mu = mechanics(np.random.default_rng(23), 4, 6)
    Wr, Hr, cr = reference_space(C, J, T, Q, h, bias, mu * np.sign(slip))
    b = BALL.array
    with BALL.context():
        W, H, c = reduce_mechanics(b(C)[None], b(h)[None], b(J)[None], b(bias)[None],
                                   b(T)[None], b(np.zeros(4))[None], slip[None],
                                   np.zeros((1, 4), bool), b(Q)[None], b(mu)[None],
                                   numbers=BALL)
        for got, ref in ((W, Wr), (H, Hr), (c, cr)):  # (fmpq to arb at 128 bits)
            assert all(g.contains(r) and g.rad() < 1e-30 * (1 + abs(g.mid()))
                       for g, r in zip(got[0].ravel(), entries(ref), strict=True))


def test_float_contact_space_of_many_loads_is_the_per_load_one():
    """A sweep over loads (N = 200 > 8 n: the tall product as a sum over coordinates)
    agrees with each load on its own and with the exact values (relative 1e-12)."""
    C, J, T, Q, h, bias, slip, mu = mechanics(np.random.default_rng(29), 3, 5)
    N = 200
    Qs = np.random.default_rng(1).standard_normal((N, 5))
    args = (C[None], h[None], J[None], bias[None], T[None], np.zeros((1, 3)), slip[None],
            np.zeros((1, 3), bool))
    W, H, c = reduce_mechanics(*args, Qs, np.tile(mu, (N, 1)), at=np.zeros(N, int),
                               numbers=FLOAT)
    for i in (0, 77, N - 1):
        W1, H1, c1 = reduce_mechanics(*args, Qs[i:i + 1], mu[None], numbers=FLOAT)
        Wr, Hr, cr = reference_space(C, J, T, Qs[i], h, bias, mu * np.sign(slip))
        for got, one, ref in ((W[i], W1[0], Wr), (H[i], H1[0], Hr), (c[i], c1[0], cr)):
            exact = np.array([float(v) for v in entries(ref)]).reshape(got.shape)
            np.testing.assert_allclose(got, exact, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(one, exact, rtol=1e-12, atol=1e-12)


# -- through the problem: lcp.exact ----------------------------------------------------------
@pytest.mark.parametrize("k", [4, 28])
def test_lcp_exact_of_a_multibody_problem_equals_the_definitions(k):
    """All contacts unilateral and sliding: A1 = I, so lcp.exact is M = W + H, q = c."""
    from ncopt.studies.bench import multibody_problem

    prob = multibody_problem(k=k, cond=1e2, mu_max=1.0, seed=k)
    assert prob.exactness == "floats" and prob.exact_from_mechanics
    m = prob.mechanics
    C = EXACT.array(m["C"])
    C = (C + C.T) / 2  # (the problem's exact mass matrix: its floats made symmetric)
    Wr, Hr, cr = reference_space(C, m["J"], m["T"], m["Q"], m["h"], m["Jdot_qdot"],
                                 m["mu"] * np.sign(m["slip"]))
    M, q = prob.lcp().exact
    assert [v for row in M.entries for v in row] == entries(Wr + Hr)
    assert list(q) == entries(cr)


def test_pivoted_exact_of_a_swapped_basis_equals_the_inverse():
    """exact_pivoted with a basis that is not the identity: Bs^-1 Ns, Bs^-1 B by inv()."""
    import flint

    from ncopt.lcp.data import DefiningMapping

    rng = np.random.default_rng(31)
    A1, A2, B = rng.standard_normal((4, 4)), rng.standard_normal((4, 4)), rng.standard_normal(4)
    dm = DefiningMapping(A1, A2, B)
    s = np.array([False, True, False, True])
    M, q = dm.pivoted_lcp((1, 3)).exact
    Bi = fmat(np.where(s, -A2, A1)).inv()
    assert [v for row in M.entries for v in row] == entries(Bi * fmat(np.where(s, -A1, A2)))
    assert list(q) == entries(Bi * flint.fmpq_mat(4, 1, list(EXACT.array(B))))
