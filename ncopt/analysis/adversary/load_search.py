"""Adversarial loads for any k: mixed-integer programs over complementary patterns.

The cell enumeration of :mod:`ncopt.analysis.cones` is exact but grows like the number of
cells; for a larger load family (or k) :func:`ncopt.adversarial_loads` searches the
loads with the pieces below, and every load it returns is verified afterwards in
exact arithmetic.  Loads live in a family V (all of R^k, or a linear or homogenised
affine family) with an orthonormal float basis ``Wf`` (q = Wf u) and an exact integer
basis W.

Several solutions: :func:`pattern_milp`
    m copies of the complementarity system share one load,
    ``P w_c - N z_c = Wf u`` (``P = I, N = M`` for the LCP), each with a binary
    pattern b_c (``z_c <= b_c``, ``w_c <= 1 - b_c``), pairwise distinct patterns, and
    the objective ``max r`` with ``z_c >= r`` on the pattern and ``w_c >= r`` off it.
    The normalisation ``0 <= z_c, w_c <= 1`` makes every big-M exact (the bounds are
    the variables' own); by positive homogeneity of the cones, r is the smallest
    barycentric coordinate over the largest, a scale-free depth of the load inside all
    m cones.  A load with r > 0 lies in the interior of m distinct cones, so it has at
    least m solutions; its exact count comes from a complete search.
No solution: :func:`ville_vector`
    y with ``P^T y >= 0`` and ``N^T y <= 0`` (``y >= 0``, ``M^T y <= 0``) is a Farkas
    vector for every complementary cone at once, so the whole open half-space
    ``y . q < 0`` has no solution -- not even a feasible z (Ville's theorem: such a y
    exists iff M is not an S-matrix).  Found by the exact simplex, it is a certificate
    of a few numbers for any k, and the deepest unit load of the half-space, at
    distance 1 from its boundary, is as deep as any no-solution load can be (0
    always has the solution 0).  When M is an S-matrix, candidates are sampled and
    each is proven solution-free by the complete search; :func:`box_lcp` then turns
    "no load of a box around q has a solution" into one more LCP, which the same
    complete search decides -- a certified margin.
Margins: :class:`ExactFamily`
    distances within V computed from exact rationals (barycentric coordinates,
    projected facet normals, the Gram matrix of W) and rounded down.

References
----------
Ivanov (2003), (3.2); K. G. Murty, *Linear Complementarity, Linear and Nonlinear
Programming* (1988), ch. 3 (complementary cones, S-matrices); J. Ville (1938) and
Mangasarian, *Nonlinear Programming* (1969), ch. 2 (theorems of the alternative).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

__all__ = ["ExactFamily", "MilpOutcome", "pattern_milp", "deepest_point", "ville_vector",
           "box_lcp", "sqrt_down", "float_generators"]

#: Relative safety factor for a square root rounded down (float rounding is 2^-53).
_DOWN = 1.0 - 2.0 ** -48


def sqrt_down(x: Fraction) -> float:
    """A float at most ``sqrt(x)`` for an exact rational ``x >= 0`` (0 below the
    float range)."""
    if x <= 0:
        return 0.0
    x = Fraction(x)
    # sqrt(x) = sqrt(x 4^m) 2^-m with x 4^m near 1: float(x) itself would lose all
    # relative accuracy below the normal range (a subnormal rounded up by up to 50%)
    m = (x.denominator.bit_length() - x.numerator.bit_length()) // 2
    y = x * 4 ** m if m >= 0 else x / 4 ** -m
    r = math.sqrt(float(y)) * _DOWN
    try:
        out = math.ldexp(r, -m)
    except OverflowError:  # beyond the float range: the largest float is a lower bound
        return float(np.finfo(float).max)
    # below the normal range ldexp rounds to nearest: one step down makes it a lower bound
    return math.nextafter(out, 0.0) if out < np.finfo(float).tiny else out


def float_generators(cs) -> tuple[np.ndarray, np.ndarray]:
    """``(P, N)`` in floats: cone(a) is spanned by ``P e_i`` (i not in a), ``-N e_i``.

    Each column is scaled by a power of two to a largest entry in [1/2, 1), which
    changes no cone, so the programs below see the same numbers whether the data are
    near 1e-300, 1 or 1e300 (the integer-scaled exact generators are the source).
    """
    def column(values):
        m = max((abs(v) for v in values), default=0)
        if not m:
            return np.zeros(len(values))
        shift = int(m).bit_length()
        return np.array([float(Fraction(int(v), 1 << shift)) for v in values])

    P = np.column_stack([column(col) for col in cs.gx])
    N = -np.column_stack([column(col) for col in cs.gy])
    return P, N


class ExactFamily:
    """The load family V with an exact basis: projections and distances within V.

    Parameters
    ----------
    k : int
    W : list of k lists of p ints, or None
        Exact basis of V (columns); None for all of R^k.
    affine : bool
        V homogenises the affine family ``q0 + D t``: column 0 of W is q0 and only
        loads with a positive q0-coordinate s stand for family members.
    """

    def __init__(self, k: int, W=None, affine: bool = False):
        import flint

        self.k = k
        self.affine = affine
        if W is None:
            self.W = None
            self.p = k
            return
        self.p = len(W[0])
        self.W = flint.fmpq_mat(k, self.p, [flint.fmpq(int(W[i][c])) for i in range(k)
                                            for c in range(self.p)])
        self.Ginv = (self.W.transpose() * self.W).inv()

    def _col(self, v):
        import flint

        from ...lcp.exact import fmpq_of

        return flint.fmpq_mat(self.k, 1, [fmpq_of(x) for x in v])

    def coordinates(self, q):
        """Exact coordinates c of q in W (``q = W c`` for q in V)."""
        return self.Ginv * (self.W.transpose() * self._col(q))

    def norm_sq(self, y) -> Fraction:
        """``|P_V y|^2``, exactly (P_V: orthogonal projection onto V)."""
        from ...lcp.exact import to_fraction

        if self.W is None:
            return sum((to_fraction(v) ** 2 for v in y), Fraction(0))
        t = self.W.transpose() * self._col(y)
        return to_fraction((t.transpose() * self.Ginv * t)[0, 0])

    def project(self, y) -> tuple[Fraction, ...]:
        """``P_V y`` exactly."""
        from ...lcp.exact import to_fraction

        if self.W is None:
            return tuple(to_fraction(v) for v in y)
        pv = self.W * (self.Ginv * (self.W.transpose() * self._col(y)))
        return tuple(to_fraction(pv[i, 0]) for i in range(self.k))

    def distance_to_hyperplane(self, normal, q) -> float:
        """Distance within V from q (in V) to ``{x in V : normal . x = 0}``, rounded
        down; ``inf`` when the hyperplane contains V."""
        from ...lcp.exact import to_fraction

        den = self.norm_sq(normal)
        if den == 0:
            return math.inf
        num = sum((to_fraction(a) * to_fraction(b) for a, b in zip(normal, q, strict=True)),
                  Fraction(0))
        return sqrt_down(num * num / den)

    def s_margin(self, q) -> float:
        """Distance within V from q to the hyperplane s = 0 (``inf`` for a linear family),
        negative when s(q) < 0; rounded down."""
        from ...lcp.exact import to_fraction

        if not self.affine:
            return math.inf
        s = to_fraction(self.coordinates(q)[0, 0])
        d = sqrt_down(s * s / to_fraction(self.Ginv[0, 0]))
        return d if s > 0 else -d

    def facet_margin(self, cs, q, masks) -> float:
        """Radius of the largest ball of V around q inside every cone of ``masks``
        (0 when q is on a facet or outside), from exact barycentric coordinates."""
        import flint

        from ...lcp.exact import fmpq_of

        k = self.k
        qv = flint.fmpq_mat(k, 1, [fmpq_of(v) for v in q])
        best = math.inf
        for mask in masks:
            det, _, _, inv = cs.basis(mask)
            if not det:
                return 0.0
            lam = inv * qv
            for i in range(k):
                if lam[i, 0] <= 0:
                    return 0.0
                best = min(best, self.distance_to_hyperplane(
                    [inv[i, j] for j in range(k)], q))
        return best


@dataclass(frozen=True)
class MilpOutcome:
    """``status``: "optimal", "feasible" (a limit stopped it with a point), "infeasible",
    "limit" (stopped without a point) or "failed"; ``u``, ``depth`` and the copies'
    ``patterns`` (0-based supports) when a point exists."""

    status: str
    u: np.ndarray | None = None
    depth: float | None = None
    patterns: tuple = ()


def pattern_milp(P: np.ndarray, N: np.ndarray, Wf: np.ndarray, m: int, *,
                 s_row: np.ndarray | None = None, time_limit: float | None = None,
                 min_depth: float = 1e-4, improving: int | None = None,
                 fixed: tuple = ()) -> MilpOutcome:
    """The deepest load of V inside m distinct complementary cones (module notes).

    Parameters
    ----------
    P, N : (k, k) ndarray
        Generators (see :func:`float_generators`).
    Wf : (k, p) ndarray
        Orthonormal basis of the family V; the load is ``Wf u``.
    m : int
        Number of copies (distinct patterns), at least 2.
    s_row : (p,) ndarray, optional
        Affine family: ``s_row . u >= depth`` keeps the load on the family's side.
    time_limit : float, optional
        Seconds for HiGHS.
    min_depth : float, optional
        Only loads at least this deep count (a load on a cone's boundary is no use:
        its exact count is not the count nearby); "infeasible" then means no load of
        that depth, within HiGHS's tolerances.
    improving : int, optional
        Stop after this many improving incumbents (the depth is polished afterwards by
        :func:`deepest_point`, so a good incumbent early beats a proof of optimality;
        the LP relaxation of this program is weak).
    fixed : tuple of tuple of int
        Patterns (0-based supports) of the first copies, fixed: the search for one more
        cone next to a load already known to lie in these (a local move; counts change
        by crossing facets, so the regions with more solutions border those with fewer).
    """
    import highspy

    from ..._common.highs import new_highs, status_kind

    k, p = Wf.shape
    nf = len(fixed)
    pairs = [(c, d) for c in range(m) for d in range(c + 1, m) if d >= nf]
    base = p + 1
    nd = base + 3 * k * m

    def z(c, i):
        return base + 3 * k * c + i

    def w(c, i):
        return base + 3 * k * c + k + i

    def b(c, i):
        return base + 3 * k * c + 2 * k + i

    nv = nd + k * len(pairs)
    starts, index, value, lo, hi = [], [], [], [], []
    r_ = p

    def add(entries, low, high):
        starts.append(len(index))
        for col, val in entries:
            index.append(col)
            value.append(float(val))
        lo.append(low)
        hi.append(high)

    for c in range(m):
        for i in range(k):
            e = [(w(c, j), P[i, j]) for j in range(k) if P[i, j]] + \
                [(z(c, j), -N[i, j]) for j in range(k) if N[i, j]] + \
                [(t, -Wf[i, t]) for t in range(p) if Wf[i, t]]
            add(e, 0.0, 0.0)
            add([(z(c, i), 1.0), (b(c, i), -1.0)], -highspy.kHighsInf, 0.0)
            add([(w(c, i), 1.0), (b(c, i), 1.0)], -highspy.kHighsInf, 1.0)
            add([(r_, 1.0), (z(c, i), -1.0), (b(c, i), 1.0)], -highspy.kHighsInf, 1.0)
            add([(r_, 1.0), (w(c, i), -1.0), (b(c, i), -1.0)], -highspy.kHighsInf, 0.0)
    for t, (c, d) in enumerate(pairs):  # d_i <= b_ci XOR b_di, sum_i d_i >= 1
        for i in range(k):
            di = nd + t * k + i
            add([(di, 1.0), (b(c, i), -1.0), (b(d, i), -1.0)], -highspy.kHighsInf, 0.0)
            add([(di, 1.0), (b(c, i), 1.0), (b(d, i), 1.0)], -highspy.kHighsInf, 2.0)
        add([(nd + t * k + i, 1.0) for i in range(k)], 1.0, highspy.kHighsInf)
    for c in range(m - 1 if not nf else 0):  # symmetry: copies ordered by pattern size
        add([(b(c, i), 1.0) for i in range(k)] + [(b(c + 1, i), -1.0) for i in range(k)],
            -highspy.kHighsInf, 0.0)
    if s_row is not None:
        add([(r_, 1.0)] + [(t, -s_row[t]) for t in range(p) if s_row[t]],
            -highspy.kHighsInf, 0.0)
    lb = np.zeros(nv)
    ub = np.ones(nv)
    lb[:p], ub[:p] = -highspy.kHighsInf, highspy.kHighsInf
    lb[r_] = min_depth
    for c, pat in enumerate(fixed):
        for i in range(k):
            lb[b(c, i)] = ub[b(c, i)] = float(i in pat)
    h = new_highs()
    h.addVars(nv, lb, ub)
    h.changeColsCost(1, np.array([r_], dtype=np.int32), np.array([-1.0]))
    ints = np.array([b(c, i) for c in range(m) for i in range(k)], dtype=np.int32)
    h.changeColsIntegrality(len(ints), ints,
                            np.array([highspy.HighsVarType.kInteger] * len(ints)))
    h.addRows(len(lo), np.array(lo), np.array(hi), len(index),
              np.array(starts, dtype=np.int32), np.array(index, dtype=np.int32),
              np.array(value))
    h.setOptionValue("mip_rel_gap", 1e-3)
    if time_limit is not None:
        h.setOptionValue("time_limit", max(float(time_limit), 1e-3))
    if improving is not None:
        h.setOptionValue("mip_max_improving_sols", int(improving))
    h.run()
    kind = status_kind(h.getModelStatus())
    if kind == "infeasible":
        return MilpOutcome("infeasible")
    if h.getInfo().primal_solution_status != 2:  # no feasible point
        return MilpOutcome("limit" if kind == "limit" else "failed")
    x = np.asarray(h.getSolution().col_value, dtype=float)
    pats = tuple(tuple(i for i in range(k) if x[b(c, i)] > 0.5) for c in range(m))
    return MilpOutcome("optimal" if kind == "optimal" else "feasible", x[:p].copy(),
                       float(x[r_]), pats)


def deepest_point(A_ge: np.ndarray, p: int) -> np.ndarray | None:
    """max r s.t. ``A_ge u >= r``, ``|u|_2 <= 1`` (Clarabel); the maximiser u or None.

    With unit rows, r is the radius of the largest ball around u inside the polyhedral
    cone ``A_ge u >= 0``.  (Clarabel directly: the model is tiny, and cvxpy's import
    alone costs seconds.)
    """
    import clarabel
    from scipy.sparse import csc_matrix, vstack

    A_ge = np.asarray(A_ge, dtype=float)
    n = A_ge.shape[0]
    if n == 0:
        return None
    # x = (u, r):  -(A u - r 1) + s1 = 0, s1 >= 0;  (1, u) in the second-order cone
    G = vstack([csc_matrix(np.hstack([-A_ge, np.ones((n, 1))])),
                csc_matrix((1, p + 1)),
                csc_matrix(np.hstack([-np.eye(p), np.zeros((p, 1))]))]).tocsc()
    h = np.concatenate([np.zeros(n), [1.0], np.zeros(p)])
    cost = np.zeros(p + 1)
    cost[-1] = -1.0
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(csc_matrix((p + 1, p + 1)), cost, G, h,
                                    [clarabel.NonnegativeConeT(n),
                                     clarabel.SecondOrderConeT(p + 1)], settings)
    sol = solver.solve()
    if str(sol.status) not in ("Solved", "AlmostSolved"):
        return None
    x = np.asarray(sol.x, dtype=float)
    if not np.all(np.isfinite(x)) or not x[-1] > 0:
        return None
    return x[:p]


def ville_vector(cs, family: ExactFamily, Wcols, *, exact_lp_k: int = 12):
    """An exact y with ``P^T y >= 0``, ``N^T y <= 0`` and ``P_V y != 0``, or None.

    For each direction of V and sign (``y . W e_j = +-1``; ``Wcols`` are the exact
    basis vectors, ``e_j`` for R^k) a float LP (HiGHS) maximises the slack t of
    ``P^T y >= t``, ``N^T y <= -t``; with t > 0 the rounding of y to rationals keeps
    every sign, and the exact check decides.  A y with no slack is sought by the exact
    simplex (small k only, ``exact_lp_k``).
    """
    from scipy.optimize import linprog

    from ...lcp.exact import to_fraction

    k = cs.k
    P, N = float_generators(cs)
    exact_P = [[to_fraction(v) for v in col] for col in cs.ox]  # columns P e_j
    exact_N = [[-to_fraction(v) for v in col] for col in cs.oy]  # columns N e_j
    scale = max(float(np.abs(P).max(initial=0)), float(np.abs(N).max(initial=0)), 1e-300)

    def exact_ok(y):
        return family.norm_sq(y) > 0 and \
            all(sum(a * b for a, b in zip(col, y, strict=True)) >= 0 for col in exact_P) and \
            all(sum(a * b for a, b in zip(col, y, strict=True)) <= 0 for col in exact_N)

    # variables (y, t): maximise t;  -P^T y + t <= 0,  N^T y + t <= 0,  w . y = sigma
    A_ub = np.block([[-P.T / scale, np.ones((k, 1))], [N.T / scale, np.ones((k, 1))]])
    bounds = [(None, None)] * k + [(None, 1.0)]
    cost = np.zeros(k + 1)
    cost[-1] = -1.0
    slackless = []
    for wcol in Wcols:
        big = max(abs(int(v)) for v in wcol) or 1  # exact integers may exceed the floats
        wf = np.array([float(Fraction(int(v), big)) for v in wcol])
        for sigma in (-1.0, 1.0):
            res = linprog(cost, A_ub=A_ub, b_ub=np.zeros(2 * k),
                          A_eq=np.append(wf, 0.0)[None, :], b_eq=[sigma], bounds=bounds,
                          method="highs")
            if res.status != 0 or res.x is None or -res.fun < 0:
                continue
            if -res.fun > 1e-9:
                y = tuple(to_fraction(v) for v in res.x[:k])
                if exact_ok(y):
                    return y
            slackless.append((wcol, sigma))
    if k > exact_lp_k:
        return None
    for wcol, sigma in slackless:
        y = _exact_ville(cs, wcol, int(sigma))
        if y is not None and exact_ok(y):
            return y
    return None


def _exact_ville(cs, wcol, sigma: int):
    """The exact simplex for ``P^T y >= 0``, ``N^T y <= 0``, ``y . w = sigma``."""
    import flint

    from ...lcp.exact import to_fraction
    from ...lcp.exact_lp import minimize

    k = cs.k
    z = flint.fmpq(0)
    # variables y+ (k), y- (k), s (k), t (k):  P^T y - s = 0,  N^T y + t = 0 (y = y+ - y-)
    A = []
    for j in range(k):
        col = cs.ox[j]  # P e_j (exact)
        A.append([col[i] for i in range(k)] + [-col[i] for i in range(k)]
                 + [flint.fmpq(-1) if t == j else z for t in range(k)] + [z] * k)
    for j in range(k):
        col = [-v for v in cs.oy[j]]  # N e_j
        A.append([col[i] for i in range(k)] + [-col[i] for i in range(k)]
                 + [z] * k + [flint.fmpq(1) if t == j else z for t in range(k)])
    row = [flint.fmpq(int(v)) for v in wcol]
    res = minimize([z] * (4 * k), A + [row + [-v for v in row] + [z] * (2 * k)],
                   [z] * (2 * k) + [flint.fmpq(sigma)])
    if res.status != "optimal":
        return None
    return tuple(to_fraction(res.x[i] - res.x[k + i]) for i in range(k))


def box_lcp(cs, D: np.ndarray, q, rho: Fraction):
    """The LCP whose solutions are the solutions at the loads ``q + D t``, |t|_inf <= rho.

    With ``z' = (z, a, mu)`` (a, mu in R^p)::

        w  = M z + D a + (q - rho D 1)     (the load q + D t, t = a - rho 1)
        w1 = mu                            (pair a_j, w1_j)
        w2 = 2 rho 1 - a                   (pair mu_j, w2_j)

    mu_j > 0 would force a_j = 0 and a_j = 2 rho at once, so mu = 0 and a ranges over
    [0, 2 rho]: the LCP has a solution iff some load of the box does.  Exact data
    (``D`` is taken at its exact float value).
    """
    import flint

    from ...lcp.data import LCP
    from ...lcp.exact import ExactMatrix, fmpq_of

    k = cs.k
    p = D.shape[1]
    n = k + 2 * p
    r = fmpq_of(rho)
    E = [[flint.fmpq(0)] * n for _ in range(n)]
    Dq = [[fmpq_of(v) for v in row] for row in D.tolist()]
    for i in range(k):
        for j in range(k):
            E[i][j] = cs.M[i][j]
        for t in range(p):
            E[i][k + t] = Dq[i][t]
    for t in range(p):
        E[k + t][k + p + t] = flint.fmpq(1)
        E[k + p + t][k + t] = flint.fmpq(-1)
    qq = [fmpq_of(v) - r * sum(Dq[i], flint.fmpq(0)) for i, v in enumerate(q)] \
        + [flint.fmpq(0)] * p + [2 * r] * p
    Mf = np.array([[float(v) for v in row] for row in E])
    qf = np.array([float(v) for v in qq])
    return LCP.exactly(Mf, qf, exact_M=ExactMatrix(E), exact_q=qq,
                       name="loads of a box (margin proof)")
