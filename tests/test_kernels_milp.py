"""The MILP node LP's interval certificate as kernels (ncopt.solvers._kernels_milp).

Three properties: the plain and the compiled copies compute the same floats, bit for
bit (one source, one behaviour); every node the interval certificate proves empty is
empty for the exact data -- the exact solution y* of the same basis system, computed in
rational arithmetic (``NodeLP._exact_basis``), is a Farkas vector whenever the float
enclosure says so, and no node that holds an exact solution (exact enumeration) is ever
proven empty; and a search makes the same decisions with either copy.
"""

import itertools

import flint
import numpy as np
import pytest

import ncopt
from ncopt.lcp.exact import ExactMatrix
from ncopt.solvers import _kernels_milp as kern
from ncopt.solvers._milp_data import prepare
from ncopt.solvers._milp_lp import NodeLP


def _twin():
    twin = kern.pick(10 ** 6)
    if not twin.COMPILED:
        pytest.skip("no compiled copy (NCOPT_KERNELS=python or no numba)")
    return twin


def _rational_lcp(rng, k):
    """An LCP whose data are not floats (thirds, sevenths...): the data-error path."""
    num = rng.integers(-9, 10, (k, k))
    den = rng.integers(1, 8, (k, k))
    Mx = [[flint.fmpq(int(num[i, j]), int(den[i, j])) for j in range(k)] for i in range(k)]
    qx = [flint.fmpq(int(v), 3) for v in rng.integers(-9, 10, k)]
    M = np.array([[int(v.p) / int(v.q) for v in r] for r in Mx])
    q = np.array([int(v.p) / int(v.q) for v in qx])
    return ncopt.LCP.exactly(M, q, exact_M=ExactMatrix(Mx), exact_q=qx)


def _degenerate_lcp(rng, k):
    """An integer LCP with a planted degenerate solution (a pair with z_i = w_i = 0)
    and a second planted one: nodes whose polytope is a single boundary point, where
    a bound that is too small would prove a nonempty node empty."""
    M = rng.integers(-4, 5, (k, k)).astype(float)
    z = rng.integers(0, 3, k).astype(float)
    z[0] = 0.0
    w = np.where(z > 0, 0.0, rng.integers(0, 3, k)).astype(float)
    w[0] = 0.0
    return ncopt.LCP(M, w - M @ z)


def _problems():
    rng = np.random.default_rng(11)
    out = [ncopt.LCP(rng.standard_normal((k, k)), rng.standard_normal(k))
           for k in (4, 5, 6, 7)]
    out += [_rational_lcp(rng, k) for k in (4, 5, 6)]
    out += [_degenerate_lcp(rng, k) for k in (4, 5, 5, 6)]
    return out


def _node_lps(mod, seed, cut=None):
    """``(lp, rng)``: a node LP of each problem running the kernels ``mod``, with the
    cut row ``(|N(0, 1)|, cut)`` from k = 6 on when ``cut`` is given."""
    rng = np.random.default_rng(seed)
    for lcp in _problems():
        lp = NodeLP(prepare(lcp), 1e-9)
        lp._kern = mod
        if cut is not None and lcp.k >= 6:
            lp.add_cut(np.abs(rng.standard_normal(lcp.k)), cut)
        yield lp, rng


def _infeasible_nodes(lp, rng, count):
    """``(b, y, basic)`` of nodes HiGHS calls infeasible, with its normalised ray."""
    k = lp.k
    for _ in range(count):
        b = rng.choice([-1, 0, 1], size=k, p=[0.4, 0.3, 0.3]).astype(np.int8)
        if lp.solve(b)[0] != "infeasible":
            continue
        _, has_ray, y = lp.h.getDualRay()
        y = np.asarray(y, dtype=float)
        basic = lp._basic()
        if not has_ray or basic is None or not y.any() or y.shape != (k + lp.m,):
            continue
        yield b, y / np.abs(y).max(), basic


def _bits(a):
    return np.asarray(a, dtype=float).view(np.int64)


def test_plain_and_compiled_copies_agree_bit_for_bit():
    # the same inputs through both copies: every float they hand back has the same
    # bits (targets, the inverse, the refined y and the enclosure radius, the verdicts,
    # the node's bound changes)
    twin = _twin()
    rng = np.random.default_rng(3)
    compared = enclosed = proven = 0
    for lcp in _problems():
        lp = NodeLP(prepare(lcp), 1e-9)
        if lcp.k >= 6:
            # cut rows (validity is not the point here: the m > 0 layout is)
            lp.add_cut(rng.standard_normal(lcp.k), 5.0)
        args = lp._interval_args()
        for _b, y, basic in _infeasible_nodes(lp, rng, 60):
            # the basic set from HiGHS's basic variables, by either copy, is the one
            # its basis statuses give
            idx = lp.h.getBasicVariables()[1]
            mask = np.empty_like(basic)
            assert twin.basic_mask(idx, lp.k, mask) == lp.k + lp.m
            assert np.array_equal(mask, basic)
            assert np.array_equal(basic, lp._basic_statuses())
            for s in (1.0, -1.0):
                ys = s * y
                outs = []
                for mod in (kern, twin):
                    n = lp.k + lp.m
                    t, Z, W = np.empty(n), np.zeros(n, np.int64), np.zeros(n, np.int64)
                    cnt = mod.targets(lp.MT, lp.colsum, lp.free, basic, ys, t, Z, W)
                    yr, R = np.zeros(n), np.zeros(n, np.int64)
                    dy, nr = mod.enclosure(lp.MT, lp.absMT, lp.dMT, lp.dM is not None,
                                           lp.colsum, lp.free, basic, ys, lp.gamma,
                                           lp.eta, yr, R)
                    ok = mod.interval_proves(*args, basic, ys, lp.gamma, lp.eta)
                    outs.append((cnt, t[:max(cnt[0] + cnt[1], 0)].copy(), Z, W, dy, nr,
                                 yr, R, ok))
                a, b = outs
                assert a[0] == b[0] and a[5] == b[5] and a[8] == b[8]
                for i in (1, 6):
                    assert np.array_equal(_bits(a[i]), _bits(b[i]))
                for i in (2, 3, 7):
                    assert np.array_equal(a[i], b[i])
                assert _bits([a[4]])[0] == _bits([b[4]])[0]
                compared += 1
                enclosed += a[4] >= 0.0
                proven += bool(a[8])
            assert kern.interval_either(*args, basic, y, lp.gamma, lp.eta) == \
                twin.interval_either(*args, basic, y, lp.gamma, lp.eta)
    assert compared > 300 and enclosed > 100 and proven > 50
    # the inverse of random (and one singular) matrices
    for n in (1, 2, 5, 17, 30):
        A = rng.standard_normal((n, n))
        if n == 5:
            A[3] = A[1]
        X1, X2 = np.empty((n, n)), np.empty((n, n))
        ok1, ok2 = kern.invert(A.copy(), X1), twin.invert(A.copy(), X2)
        assert ok1 == ok2 and ok1 == (n != 5)
        if ok1:
            assert np.array_equal(_bits(X1), _bits(X2))
            assert np.abs(X1 @ A - np.eye(n)).max() < 1e-10
    # the node's bound changes
    k = 9
    for _ in range(50):
        b = rng.choice([-1, 0, 1], size=k).astype(np.int8)
        free = rng.random(2 * k + 2) < 0.5
        q = rng.standard_normal(k + 2)
        res = []
        for mod in (kern, twin):
            f = free.copy()
            bufs = [np.zeros(k, np.int32), np.zeros(k), np.zeros(k, np.int32),
                    np.zeros(k), np.zeros(k)]
            cnt = mod.node_bounds(b, f, q, np.inf, *bufs)
            res.append((cnt, f, bufs))
        assert res[0][0] == res[1][0]
        assert np.array_equal(res[0][1], res[1][1])
        for u, v in zip(res[0][2], res[1][2], strict=True):
            assert np.array_equal(u.view(np.int32 if u.dtype == np.int32 else np.int64),
                                  v.view(np.int32 if v.dtype == np.int32 else np.int64))
        # and what they mean: free iff not fixed, the changed entries listed
        assert np.array_equal(res[0][1][:k], b != 0)
        assert np.array_equal(res[0][1][k:2 * k], b != 1)
        nz, nr = res[0][0]
        assert list(res[0][2][0][:nz]) == [j for j in range(k) if (b[j] != 0) != free[j]]
        assert list(res[0][2][2][:nr]) == [j for j in range(k)
                                           if (b[j] != 1) != free[k + j]]


@pytest.mark.parametrize("copy", ["plain", "compiled"])
def test_every_interval_proof_is_an_exact_farkas_vector(copy):
    # Whenever the float enclosure says the exact solution y* of the basis system is a
    # Farkas vector, y* computed in rational arithmetic from the same targets and basis
    # (NodeLP._exact_basis, every sign decided exactly on the exact data) is one.
    mod = kern if copy == "plain" else _twin()
    proven = 0
    for lp, rng in _node_lps(mod, 8):
        args = lp._interval_args()
        for _b, y, basic in _infeasible_nodes(lp, rng, 40):
            for s in (1.0, -1.0):
                if mod.interval_proves(*args, basic, s * y, lp.gamma, lp.eta):
                    assert lp._exact_basis(s * y, basic)
                    proven += 1
            sign = mod.interval_either(*args, basic, y, lp.gamma, lp.eta)
            if sign:
                assert lp._exact_basis(sign * y, basic)
    assert proven > 50


def _exact_star(lp, y, basic):
    """The exact y* of the basis system (the targets of y, the exact extended data):
    ``y*_W = t_W``, ``-M[R, Z]^T y*_R = t_Z + M[W, Z]^T t_W``."""
    from ncopt.lcp.exact import fmpq_of

    t, Z, W = lp._targets(y, basic)
    Mx, _ = lp._exact_rows()
    n = lp.k + lp.m
    ys = [flint.fmpq(0)] * n
    for i, v in zip(W.tolist(), t[Z.size:].tolist(), strict=True):
        ys[i] = fmpq_of(v)
    rest = [i for i in range(n) if i not in set(W.tolist())]
    zb = Z.tolist()
    if zb:
        A = flint.fmpq_mat(len(zb), len(rest), [-Mx[i][j] for j in zb for i in rest])
        rhs = flint.fmpq_mat(len(zb), 1, [
            fmpq_of(tz) + sum((Mx[i][j] * ys[i] for i in W.tolist()), flint.fmpq(0))
            for j, tz in zip(zb, t[:Z.size].tolist(), strict=True)])
        sol = A.solve(rhs)
        for r, i in enumerate(rest):
            ys[i] = sol[r, 0]
    return ys


@pytest.mark.parametrize("copy", ["plain", "compiled"])
def test_enclosure_and_bounds_hold_for_the_exact_solution(copy):
    # Each claim checked in rational arithmetic against the exact y* of the basis (on
    # the exact data: rational problems take the data-error path): |y* - y| <= dy on
    # the rows R and y* = y off them; low_j <= c_j(y*) = -(M_exact^T y*)_j on every z
    # column; the returned bound >= q_exact^T y*.
    from ncopt.lcp.exact import fmpq_of

    mod = kern if copy == "plain" else _twin()
    checked = 0
    for lp, rng in _node_lps(mod, 4, cut=50.0):
        Mx, qx = lp._exact_rows()
        n = lp.k + lp.m
        for _b, y0, basic in _infeasible_nodes(lp, rng, 30):
            for s in (1.0, -1.0):
                y, R = np.empty(n), np.empty(n, np.int64)
                dy, nr = mod.enclosure(lp.MT, lp.absMT, lp.dMT, lp.dM is not None,
                                       lp.colsum, lp.free, basic, s * y0, lp.gamma,
                                       lp.eta, y, R)
                if dy < 0.0:
                    continue
                ys = _exact_star(lp, s * y0, basic)
                rows = set(R[:nr].tolist())
                for i in range(n):
                    gap = abs(ys[i] - fmpq_of(float(y[i])))
                    assert gap <= fmpq_of(dy) if i in rows else gap == 0
                reach = np.where(np.isin(np.arange(n), R[:nr]), dy, 0.0)
                low = np.empty(lp.k)
                qup = mod.farkas_bounds(lp.MT, lp.absMT, lp.dMT, lp.dM is not None, lp.q,
                                        lp.dq, y, reach, lp.gamma, lp.eta, low)
                for j in range(lp.k):
                    cj = -sum((Mx[i][j] * ys[i] for i in range(n)), flint.fmpq(0))
                    assert fmpq_of(float(low[j])) <= cj
                assert fmpq_of(float(qup)) >= sum((qx[i] * ys[i] for i in range(n)),
                                                  flint.fmpq(0))
                checked += 1
    assert checked > 200


def _holds_solution(b, sols) -> bool:
    return any(all((bj != 0 or z == 0) and (bj != 1 or w == 0)
                   for bj, z, w in zip(b, zs, ws, strict=True)) for zs, ws in sols)


@pytest.mark.parametrize("copy", ["plain", "compiled"])
def test_no_node_holding_an_exact_solution_is_proven_empty(copy):
    # Every node of every small problem (3^k of them) against the exact solution list of
    # enumeration: a node that holds an exact solution is never pruned by a
    # certificate, whatever ray HiGHS gives (and rays from other nodes are refused
    # there too); nodes without one are proven empty often (the test is not vacuous).
    mod = kern if copy == "plain" else _twin()
    rng = np.random.default_rng(2)
    held = proven = 0
    for lcp in _problems()[:-1]:
        res = ncopt.solve(lcp, method="enumerate")
        assert res.complete and not any(s.continuum for s in res.solutions)
        sols = [(s.exact, s.exact_w) for s in res.solutions]
        lp = NodeLP(prepare(lcp), 1e-9)
        lp._kern = mod
        rays = [y for _b, y, _basic in _infeasible_nodes(lp, rng, 30)]
        for b in itertools.product((-1, 0, 1), repeat=lcp.k):
            b = np.array(b, dtype=np.int8)
            status, proof = lp.solve(b)
            if not _holds_solution(b, sols):
                proven += status == "infeasible" and proof == "interval"
                continue
            held += 1
            assert not (status == "infeasible" and proof is not None)
            basic = lp._basic()
            if basic is None:
                continue
            for y in rays[:6]:
                assert not lp._interval(y, basic) and not lp._interval(-y, basic)
    assert held > 100 and proven > 100


def test_search_decides_the_same_with_either_copy(monkeypatch):
    # One source: the complete search (k = 14, 175 nodes, 87 proven by the interval
    # certificate) takes the same path, node for node, with the plain copy.
    from ncopt.studies.bench import multibody_problem

    twin = _twin()
    lcp = multibody_problem(k=14, cond=1e2, mu_max=1.0, seed=1).lcp()
    infos = []
    for mod in (kern, twin):
        monkeypatch.setattr(kern, "pick", lambda k, mod=mod: mod)
        res = ncopt.solve(lcp, method="milp")
        assert res.complete
        infos.append({key: res.info[key] for key in ("nodes", "proofs",
                                                     "uncertified_infeasible")})
    assert infos[0] == infos[1]
    assert infos[0]["uncertified_infeasible"] == 0 and infos[0]["proofs"]["interval"] > 50


@pytest.mark.slow
def test_every_infeasible_node_at_k28_is_proven():
    # The benchmark's k = 28 instances (bench_milp --large): every node HiGHS calls
    # infeasible is proven empty, by the interval certificate but for a few radius
    # proofs, and the one solution is found by a complete search.
    from ncopt.studies.bench import multibody_problem

    for seed in range(3):
        lcp = multibody_problem(k=28, cond=1e2, mu_max=1.0, seed=seed).lcp()
        res = ncopt.solve(lcp, method="milp")
        info = res.info
        assert res.complete and len(res.solutions) == 1
        assert info["uncertified_infeasible"] == 0
        proofs = info["proofs"]
        assert proofs["exact"] == proofs["rational"] == 0
        assert proofs["interval"] >= 0.99 * info["pruned_certified"]
