"""Every solution as a mixed-integer program: the homogenised LCP with binary patterns.

The formulation
---------------
With one more variable t, the LCP ``w = M z + q`` becomes the homogeneous system

    w = M z + t q,   z, w >= 0,  t >= 0,   sum(z) + sum(w) + t = 1,

and a binary b_i per pair selects the pattern: ``z_i <= b_i``, ``w_i <= 1 - b_i``.
The normalisation keeps every variable in [0, 1], so these "big-M" bounds are exact,
not guessed.  A point with t > 0 is the LCP solution ``(z, w) / t``; a point with
t = 0 is a solution of the homogeneous problem ``w = M z`` -- a *ray*.  For a pattern
a (z supported in a, ``w_a = 0``) the points of the program form a polytope P_a:

* P_a empty: no solution with that pattern;
* P_a reaches t > 0 and t = 0: the solutions with that pattern are unbounded -- a
  continuum (``Status.CONTINUUM``);
* P_a only at t = 0: a ray with no solution of the original problem; it is never
  reported as a solution.  ``engine="highs"`` meets every such pattern and counts it in
  ``info["rays"]`` (and lists the first ones in ``info["ray_patterns"]``);
  ``engine="bnb"`` prunes every node whose relaxation has no point with t > 0, so it
  counts only the ray patterns it decides at a leaf.

Whatever the float solver proposes, each pattern it reaches is decided exactly
(:func:`ncopt.solvers._exactcheck.analyse_pattern`: the basic solution in rational
arithmetic, or an exact simplex for a singular ``M_aa``), and solutions, not patterns,
are deduplicated (several patterns carry one degenerate solution).

Two engines
-----------
``engine="bnb"`` (default) solves the program by a branch and bound of its own on the
binaries: branching on b_i is fixing ``z_i = 0`` or ``w_i = 0``.  With b relaxed,
``z_i <= b_i, w_i <= 1 - b_i`` is implied by the normalisation, so a node's relaxation
is the MIP's relaxation with those binaries fixed; it has a point with t > 0 iff its
slice t = 1 is feasible, and that slice is the node LP (HiGHS dual simplex, one
instance warm-started from node to node, objective ``min sum(z) + sum(w)`` -- max t on
the normalised program).  Every leaf that survives is one pattern, decided
exactly, and the tree goes on: one tree replaces the restart-per-solution of no-good
cuts (a leaf is never visited twice, which is what a no-good cut per leaf would
enforce).  What makes it fast:

* branching on the pair with the largest complementarity violation ``z_j w_j`` of the
  LP point, LP-side first;
* a node is pruned only with a *Farkas certificate* for the exact problem, built from
  HiGHS's dual ray: a verified inclusion (an exact ray is proven to exist next to the
  float one, with rigorous bounds from an approximate inverse of the basis), exact
  signs of the critical reduced costs (error-free products and correctly rounded
  sums), a nearby small-denominator ray checked in rational arithmetic, or -- when
  those fail -- a floating-point ray that excludes every solution whose largest
  entry, in the scaled variables, is below a radius R >= 1e10.  An LP verdict that
  none of these confirms is not trusted: the node is branched further, down to
  exactly decided leaves;
* a degenerate solution z that is proven isolated (:func:`is_isolated`) settles every
  node all of whose patterns pass through z: the solution-level no-good cut
  ``sum_{P} (1 - b_i) + sum_{N} b_i >= 1``, applied as a pruning rule;
* an LP point that is already complementary is decided at once (its solution and its
  isolation become known high in the tree);
* power-of-two equilibration of ``[M q]`` (exact, so certificates carry over).

``engine="highs"`` hands the same program to the HiGHS MIP solver and adds no-good cuts
(pattern cuts; solution cuts for isolated degenerate solutions) until it is infeasible.

What ``complete`` means
-----------------------
For ``engine="bnb"``, ``complete=True`` says the tree was exhausted: every pattern was
decided exactly at a leaf, or passes through a solution proven isolated in exact
arithmetic, or lies in a node excluded by a certificate.  ``info["certified_radius"]``
is the smallest radius of those certificates: ``inf`` means every exclusion is exact
and the list is proven complete; a finite value R (always >= 1e10) means a solution
could only have been missed if its largest entry, in the equilibrated variables, is at
least R -- a solution 1e10 times larger than the data, which a double-precision method
could not resolve anyway.  The float solver's tolerances never enter the proof.  For
``engine="highs"`` the final infeasibility is HiGHS's claim within its feasibility
and integrality tolerances (``info["certified"] = False``): a pattern whose polytope
is thinner than the tolerance could be missed.  A stop on ``time_limit`` or
``max_nodes`` gives ``Status.LIMIT_REACHED`` and ``complete=False``; then
``info["missed_t_bound"]`` bounds the t of any missed solution (a missed solution has
``sum(z) + sum(w) >= 1 / t - 1`` in the scaled variables).

References
----------
Ivanov (2003), (2.3), (3.2); J. Hu, J. E. Mitchell, J.-S. Pang, K. P. Bennett,
G. Kunapuli, "On the global solution of linear programs with linear complementarity
constraints", SIAM J. Optim. 19 (2008) (homogenised formulations, rays);
E. Balas, R. Jeroslow, "Canonical cuts on the unit hypercube", SIAM J. Appl. Math.
23 (1972) (no-good cuts); Q. Huangfu, J. A. J. Hall, "Parallelizing the dual revised
simplex method", Math. Prog. Comp. 10 (2018) (HiGHS).
"""

from __future__ import annotations

import time

import numpy as np

from ..errors import ProblemError
from ..lcp import LCP
from ._backend import BackendResult, Status
from ._exactcheck import (
    analyse_pattern,
    found_solution,
    is_isolated,
    pattern_sets,
    rounded_data,
)
from ._exactcheck import equilibrate as _equilibrate

__all__ = ["milp_"]

_EPS = np.finfo(float).eps
ENGINES = ("bnb", "highs")
#: A node is pruned only if its Farkas certificate excludes every solution whose
#: largest scaled entry is below this (inf when the certificate is exact).
_RADIUS = 1e10


def milp_(lcp: LCP, *, time_limit: float | None = None, engine: str = "bnb",
          feasibility_tol: float = 1e-9, equilibrate: bool = True,
          max_nodes: int = 10_000_000) -> BackendResult:
    """Every solution of ``w = M z + q`` from the homogenised mixed-integer program.

    Parameters
    ----------
    lcp : LCP
    time_limit : float, optional
        Seconds; when reached, ``Status.LIMIT_REACHED`` and ``complete=False``.
    engine : {"bnb", "highs"}, optional
        ``"bnb"``: complementarity branch and bound with HiGHS LP relaxations and
        certified pruning (default; a proof of completeness).  ``"highs"``: the HiGHS
        MIP solver with no-good cuts (completeness within HiGHS's tolerances).
    feasibility_tol : float, optional
        Primal and dual feasibility tolerance of the LP (and MIP) solves, in the
        equilibrated, normalised variables (default 1e-9, between 1e-12 and 1e-3).
        It changes speed and which patterns the solver proposes, not what is
        reported: every reported solution is exact.
    equilibrate : bool, optional
        Scale ``[M q]`` by powers of two first (default True).
    max_nodes : int, optional
        Limit on branch-and-bound nodes (``"bnb"``) or no-good iterations
        (``"highs"``).

    Returns
    -------
    BackendResult
        Exact solutions (``exact_z``); ``info`` has ``engine``, ``nodes``, ``rays``
        (patterns reached only at t = 0), ``spurious_patterns`` (proposed by the float
        solver, rejected exactly), ``certified``, ``completeness`` (what
        ``complete`` rests on) and search statistics.

    Examples
    --------
    >>> import ncopt
    >>> sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]), method="milp")
    >>> sols.count, sols.complete
    (2, True)
    """
    if engine not in ENGINES:
        raise ProblemError(f"engine must be one of {ENGINES}, got {engine!r}")
    if not isinstance(feasibility_tol, int | float) or not 1e-12 <= feasibility_tol <= 1e-3:
        raise ProblemError(f"feasibility_tol must be a number in [1e-12, 1e-3], "
                           f"got {feasibility_tol!r}")
    if isinstance(max_nodes, bool) or not isinstance(max_nodes, int) or max_nodes < 1:
        raise ProblemError(f"max_nodes must be a positive integer, got {max_nodes!r}")
    if time_limit is not None and not (isinstance(time_limit, int | float) and time_limit >= 0):
        raise ProblemError(f"time_limit must be a non-negative number of seconds, "
                           f"got {time_limit!r}")
    deadline = None if time_limit is None else time.perf_counter() + float(time_limit)
    M, q, data_exact = rounded_data(lcp)
    if equilibrate:
        Ms, qs, r, c, ct = _equilibrate(M, q)
    else:
        Ms, qs, r, c, ct = M, q, np.ones(lcp.k), np.ones(lcp.k), 1.0
    A = np.hstack([Ms, qs[:, None]])
    rec = _Recorder(lcp)
    if engine == "bnb":
        exact = None if data_exact else _scaled_exact(lcp, r, c, ct)
        search = _BranchAndBound(A, rec, float(feasibility_tol), deadline, max_nodes, exact,
                                 unscale=c / ct)
    else:
        search = _HighsMip(A, rec, float(feasibility_tol), deadline, max_nodes)
    search.run()
    return rec.result(search, engine)


def _scaled_exact(lcp: LCP, r, c, ct):
    """() -> the exact data with the float scaling applied (computed on first use)."""
    memo = []

    def get():
        if not memo:
            from ..exact import fmpq_of

            em, eq = lcp.exact
            rq = [fmpq_of(v) for v in r]
            cq = [fmpq_of(v) for v in c]
            Mx = [[em.entries[i][j] * rq[i] * cq[j] for j in range(lcp.k)]
                  for i in range(lcp.k)]
            qx = [eq[i] * rq[i] * fmpq_of(ct) for i in range(lcp.k)]
            memo.append((Mx, qx))
        return memo[0]
    return get


# -- exact decisions and bookkeeping, shared by both engines ------------------------------
class _Recorder:
    """Decides each pattern exactly and keeps solutions (deduplicated), rays, continua."""

    def __init__(self, lcp: LCP):
        self.lcp = lcp
        self.k = lcp.k
        self.cache: dict[tuple, object] = {}
        self.solutions: dict[tuple, object] = {}
        self.isolated: list[tuple[np.ndarray, np.ndarray]] = []
        self.isolated_keys: set[tuple] = set()
        self.continuum = False
        self.singular = False
        self.rays = 0
        self.ray_patterns: list[tuple[int, ...]] = []
        self.spurious = 0
        self.unknown_isolation = 0
        self.raw: list[np.ndarray] = []

    def record(self, support: tuple[int, ...], raw=None):
        piece = self.cache.get(support)
        if piece is not None:
            return piece
        piece = self.cache[support] = analyse_pattern(self.lcp, support)
        if piece.kind in ("point", "continuum"):
            if raw is not None:
                self.raw.append(raw)
            self.singular |= piece.index == 0
            if piece.kind == "continuum":
                self.continuum = True
            if piece.z not in self.solutions:
                self.solutions[piece.z] = piece
                if piece.kind == "point":
                    self._note_isolation(piece)
        elif piece.kind == "ray":
            self.singular = True
            self.rays += 1
            if len(self.ray_patterns) < 20:
                self.ray_patterns.append(support)
        else:
            self.spurious += 1
        return piece

    def _note_isolation(self, piece) -> None:
        P, N, D = pattern_sets(piece.z, piece.w)
        if not D:
            return  # only its own pattern passes through it: nothing more to prune
        iso = is_isolated(self.lcp, piece.z, piece.w)
        if iso is None:
            self.unknown_isolation += 1
        elif iso:
            Pm = np.zeros(self.k, dtype=bool)
            Nm = np.zeros(self.k, dtype=bool)
            Pm[P] = True
            Nm[N] = True
            self.isolated.append((Pm, Nm))
            self.isolated_keys.add(piece.z)
        else:
            self.continuum = True  # a continuum passes through this degenerate point

    def result(self, search, engine: str) -> BackendResult:
        found = [found_solution(p) for p in self.solutions.values()]
        found.sort(key=lambda s: tuple(s.z))
        stopped = search.stopped is not None
        status = Status.of(bool(found), stopped=stopped, failed=bool(search.failed),
                           continuum=bool(self.continuum))
        complete = not stopped and not search.failed
        degenerate = self.continuum or self.singular or any(s.degenerate for s in found)
        info = dict(search.stats)
        if engine == "bnb":
            info["certified_radius"] = search.radius
        info.update({
            "engine": engine,
            "rays": self.rays,
            "ray_patterns": tuple(self.ray_patterns),
            "spurious_patterns": self.spurious,
            "patterns_decided": len(self.cache),
            "certified": engine == "bnb",
            "raw_z": tuple(self.raw),
            "completeness": search.completeness(complete),
        })
        if search.stopped is not None:
            info["stopped"] = search.stopped
            info["missed_t_bound"] = float(search.missed_t)
        if search.failed:
            info["failure"] = search.failed
        if self.unknown_isolation:
            info["isolation_unknown"] = self.unknown_isolation
        return BackendResult(status=status, solutions=tuple(found), complete=complete,
                             degenerate=bool(degenerate), continuum=self.continuum, info=info)


def _support(b: np.ndarray) -> tuple[int, ...]:
    return tuple(int(i) for i in np.flatnonzero(b == 1))


# -- engine "bnb": complementarity branch and bound with certified pruning ----------------
class _NodeLP:
    """The LP relaxation at a node, one HiGHS instance re-solved with new bounds.

    The normalised program's relaxation has a point with t > 0 iff its slice t = 1 is
    feasible, so the node LP is that slice: ``z >= 0`` and ``w = M z + q >= 0``,
    objective ``min sum(z) + sum(w)`` (on the normalised program this is max t: the
    same vertices).  w is not a column: row i is ``(M z)_i`` with bounds
    ``[-q_i, inf)``, so fixing ``w_i = 0`` (b_i = 1) is the row bound ``[-q_i, -q_i]``
    and fixing ``z_j = 0`` (b_j = 0) a column bound -- half the columns of the ``(z, w)``
    form, about twice as fast per warm-started solve.  A node whose relaxation reaches
    only t = 0 (rays of ``w = M z``, no solution) is infeasible here, and pruned.

    Certificates are checked in the ``(z, w)`` form: ``E = [-M, I]``, ``E x = q``.
    """

    def __init__(self, A: np.ndarray, tol: float, exact=None):
        import highspy

        from ._highs import new_highs

        k = A.shape[0]
        self.k = k
        self.exact = exact  # None, or () -> exact scaled (M entries, q) as fmpq
        self._Eint = None
        self.inf = highspy.kHighsInf
        M = A[:, :k]
        E = np.zeros((k, 2 * k))
        E[:, :k] = -M
        E[:, k:] = np.eye(k)
        self.E = E
        self.q = A[:, k].copy()
        self.absE_T = np.abs(E).T.copy()
        h = new_highs()
        h.setOptionValue("presolve", "off")
        h.setOptionValue("primal_feasibility_tolerance", tol)
        h.setOptionValue("dual_feasibility_tolerance", tol)
        h.addVars(k, np.zeros(k), np.full(k, self.inf))
        # sum(z) + sum(w) = sum(z) + 1^T M z + const
        h.changeColsCost(k, np.arange(k, dtype=np.int32), 1.0 + M.sum(axis=0))
        for i in range(k):
            nz = np.flatnonzero(M[i])
            h.addRow(-self.q[i], self.inf, len(nz), nz.astype(np.int32), M[i, nz])
        self.h = h
        self.free_cols = np.ones(2 * k, dtype=bool)  # z columns, then w (rows)
        # rounding of the products in the check, and of the data (|dM| <= u |M|)
        self.gamma = 2.0 * (k + 4) * _EPS * (1.0 if exact is None else 2.0)

    def solve(self, b: np.ndarray):
        """``("optimal", (z, w))``, ``("infeasible", radius)`` or ``("unknown", None)``."""
        from ._highs import status_kind

        k = self.k
        cols = np.ones(2 * k, dtype=bool)
        cols[:k][b == 0] = False
        cols[k:][b == 1] = False
        changed = np.flatnonzero(cols != self.free_cols)
        if changed.size:
            zc = changed[changed < k]
            if zc.size:
                self.h.changeColsBounds(zc.size, zc.astype(np.int32), np.zeros(zc.size),
                                        np.where(cols[zc], self.inf, 0.0))
            rc = changed[changed >= k] - k
            if rc.size:
                self.h.changeRowsBounds(rc.size, rc.astype(np.int32), -self.q[rc],
                                        np.where(cols[k + rc], self.inf, -self.q[rc]))
            self.free_cols = cols
        self.h.run()
        kind = status_kind(self.h.getModelStatus())
        if kind == "failed":
            # Reading a dual ray or basis can leave HiGHS's simplex state unusable for
            # the next warm start (status kUnknown): solve that node from scratch.
            self.h.clearSolver()
            self.h.run()
            kind = status_kind(self.h.getModelStatus())
        if kind == "optimal":
            sol = self.h.getSolution()
            z = np.asarray(sol.col_value, dtype=float)
            w = np.asarray(sol.row_value, dtype=float) + self.q
            return "optimal", np.concatenate([z, w])
        if kind == "infeasible":
            return "infeasible", self._certified()
        return "unknown", None

    def _certified(self) -> float:
        """The radius to which HiGHS's dual ray proves the node empty (0: not at all).

        A Farkas vector y gives, for every feasible ``x >= 0`` (free columns),
        ``y^T q = y^T E x = sum_j c_j x_j`` with ``c = E^T y``.  If ``y^T q < 0`` and
        every ``c_j >= 0`` the node is empty (radius inf).  A dual ray is exact only
        on paper: its basic columns have ``c_j = 0``, which floats give as +-1e-16; so
        with ``c_j^- = max(0, -c_j)`` the vector still proves that no solution has
        ``max_j x_j < R = -y^T q / sum_j c_j^-``.  ``c`` and ``y^T q`` are widened by
        ``gamma |E|^T |y|`` for the rounding of the data and of the products; signs
        too close to call are decided exactly (:func:`exact_dot_signs`).
        """
        try:
            _, has_ray, y = self.h.getDualRay()
        except Exception:  # pragma: no cover - older highspy
            return 0.0
        if not has_ray:
            return 0.0
        y = np.asarray(y, dtype=float)
        if y.shape != (self.k,) or not np.all(np.isfinite(y)) or not y.any():
            return 0.0
        cols = np.flatnonzero(self.free_cols)
        # Entries at rounding level are noise of the simplex method: try without them.
        clean = np.where(np.abs(y) <= 1e-11 * np.abs(y).max(), 0.0, y)
        best = 0.0
        for s in (1.0, -1.0):  # cheap float checks first
            for cand in (clean, y):
                best = max(best, self._float_radius(s * cand, cols))
            if best >= _RADIUS:
                return best
        for s in (1.0, -1.0):
            if self._verified(s * y, cols):
                return np.inf
        for s in (1.0, -1.0):
            best = max(best, self._radius(s * clean, cols))
            if best >= _RADIUS:
                return best
        if self.exact is None:
            for s in (1.0, -1.0):
                if self._rational(s * clean, cols):
                    return np.inf
        return best

    def _rational(self, y: np.ndarray, cols: np.ndarray) -> bool:
        """Round y to nearby small-denominator rationals and check them exactly.

        On integer-like data (games, small-integer models) the exact ray has small
        denominators, and dual-degenerate nodes (free non-basic ``c_j = 0``) have no
        float margin; the rounded ray, checked in exact arithmetic, is then a proof.
        """
        from fractions import Fraction
        from math import lcm

        scale = float(np.abs(y).max())
        nz = np.flatnonzero(y)
        fr = [Fraction(float(v) / scale).limit_denominator(1 << 20) for v in y[nz]]
        if any(abs(float(f) - float(v) / scale) > 1e-9 for f, v in zip(fr, y[nz], strict=True)):
            return False
        den = 1
        for f in fr:
            den = lcm(den, f.denominator)
            if den > 1 << 62:
                return False
        Y = [int(f * den) for f in fr]
        if self._Eint is None:
            # E and q are floats: exact as integers times one power of two
            frac = [Fraction(float(v)) for v in np.concatenate([self.E.ravel(), self.q])]
            d = 1
            for f in frac:
                d = lcm(d, f.denominator)
            ints = [int(f * d) for f in frac]
            n = self.E.size
            self._Eint = (np.array(ints[:n], dtype=object).reshape(self.E.shape),
                          np.array(ints[n:], dtype=object))
        Ei, qi = self._Eint
        Yv = np.array(Y, dtype=object)
        if sum(qi[nz] * Yv) >= 0:
            return False
        c = Yv @ Ei[nz][:, cols]
        return bool(all(v >= 0 for v in c))

    def _float_radius(self, y: np.ndarray, cols: np.ndarray) -> float:
        c = self.E[:, cols].T @ y
        absy = np.abs(y)
        qy = float(self.q @ y) + self.gamma * float(np.abs(self.q) @ absy)
        if qy >= 0.0:
            return 0.0
        neg = np.maximum(self.gamma * (self.absE_T[cols] @ absy) - c, 0.0)
        total = float(neg.sum())
        return np.inf if total == 0.0 else -qy / total

    def _verified(self, y: np.ndarray, cols: np.ndarray) -> bool:
        """Prove that an exact Farkas vector y* exists next to y (a verified inclusion).

        With B the basic columns of HiGHS's final basis, y* solves ``B^T y* = t``
        exactly, t the basic ``c_j`` with the rounding-level ones set to 0.  With X an
        approximate inverse of ``B^T`` and ``g = ||I - X B^T|| < 1`` (bounded with its
        rounding), B is nonsingular and ``||y* - y|| <= ||X|| ||t - B^T y|| / (1 - g)``;
        if that bound leaves every free non-basic ``c_j(y*) >= 0`` and ``q^T y* < 0``,
        y* is an exact certificate (its basic ``c_j`` are t >= 0 by construction).
        """
        import highspy

        from ._exactcheck import exact_dot_values

        k = self.k
        try:
            basis = self.h.getBasis()
        except Exception:  # pragma: no cover
            return False
        kb = highspy.HighsBasisStatus.kBasic
        # a basic row is a basic w (its activity is w - q)
        basic = np.array([st == kb for st in basis.col_status]
                         + [st == kb for st in basis.row_status])
        if basic.sum() != k:
            return False
        free = self.free_cols
        B = self.E[:, basic]
        absy = np.abs(y)
        if self.exact is None:
            cB = exact_dot_values(B, y)
            data = 0.0
        else:
            cB = B.T @ y
            data = 2.0 * self.gamma * float((np.abs(B).T @ absy).max())
        size = np.abs(B).T @ absy
        # the scale of c_j is |B_j|_1 |y|_inf: noise in y shows at that scale
        t = np.where(np.abs(cB) <= 1e-9 * np.abs(B).sum(axis=0) * float(absy.max()), 0.0, cB)
        if np.any(t[free[basic]] < 0.0):
            return False
        X = np.linalg.inv(B.T) if np.all(np.isfinite(B)) else None
        if X is None or not np.all(np.isfinite(X)):
            return False
        G = np.eye(k) - X @ B.T
        g = float(np.abs(G).sum(axis=1).max()
                  + 2.0 * self.gamma * (np.abs(X) @ np.abs(B.T)).sum(axis=1).max())
        if g >= 0.5:
            return False
        rho = float(np.abs(t - cB).max()) + data + self.gamma * float(size.max())
        dy = float(np.abs(X).sum(axis=1).max()) / (1.0 - g) * rho
        nb = np.flatnonzero(free & ~basic)
        if nb.size:
            En = self.E[:, nb]
            c = En.T @ y
            low = (c - self.gamma * (self.absE_T[nb] @ absy) - np.abs(En).sum(axis=0) * dy
                   - (0.0 if self.exact is None else self.gamma * (self.absE_T[nb] @ absy)))
            if np.any(low < 0.0):
                return False
        qy = float(self.q @ y) + self.gamma * float(np.abs(self.q) @ absy) * 2.0
        return qy + float(np.abs(self.q).sum()) * dy < 0.0

    def _radius(self, y: np.ndarray, cols: np.ndarray) -> float:
        from ._exactcheck import exact_dot_values

        E = self.E[:, cols]
        for _refinement in range(3):
            c = E.T @ y
            err = self.gamma * (self.absE_T[cols] @ np.abs(y))
            if float(self.q @ y) >= np.abs(self.q) @ np.abs(y) * 1e-8:
                return 0.0  # y^T q is not negative: not a Farkas vector
            crit = np.flatnonzero(c - err < 0.0)
            if np.any(c[crit] < -1e-6 * np.abs(y).max()):
                return 0.0  # a clearly negative c_j: not a Farkas vector
            if self.exact is None:
                # the float data are exact: exact values where the sign is close
                cc = exact_dot_values(E[:, crit], y) if crit.size else c[crit]
                qy = float(exact_dot_values(self.q[:, None], y)[0])
                neg = np.maximum(-cc, 0.0) * (1.0 + 4.0 * _EPS)
                qy_hi = qy + 4.0 * _EPS * abs(qy)
            else:
                neg = np.maximum(-(c[crit] - err[crit]), 0.0)
                qy_hi = float(self.q @ y) + self.gamma * float(np.abs(self.q) @ np.abs(y))
            if qy_hi >= 0.0:
                return 0.0
            total = float(neg.sum())
            if total == 0.0:
                return np.inf
            radius = -qy_hi / total
            if radius >= _RADIUS or self.exact is not None:
                return radius
            # Refine y towards the exact ray: push the near-zero c_j to zero.
            near = crit if crit.size else np.flatnonzero(np.abs(c) <= err)
            delta, *_ = np.linalg.lstsq(E[:, near].T, -(cc if crit.size else c[near]),
                                        rcond=None)
            if not np.all(np.isfinite(delta)):
                return radius
            y = y + delta
        return radius


class _BranchAndBound:
    def __init__(self, A, rec: _Recorder, tol: float, deadline, max_nodes: int, exact=None,
                 unscale=1.0):
        self.A = A
        self.exact = exact
        self.unscale = unscale  # scaled z -> z
        self.k = A.shape[0]
        self.rec = rec
        self.tol = tol
        self.deadline = deadline
        self.max_nodes = max_nodes
        self.stopped = None
        self.failed = None
        self.missed_t = 0.0
        self.radius = np.inf
        self.stats = {"nodes": 0, "leaves": 0, "pruned_certified": 0, "pruned_isolated": 0,
                      "uncertified_infeasible": 0, "undecided_lps": 0}

    def completeness(self, complete: bool) -> str:
        if complete:
            radius = ("any size" if self.radius == np.inf else
                      f"every largest scaled entry below {self.radius:.3g}")
            return ("exhaustive branch and bound: every pattern decided exactly at a leaf, "
                    "or passing through a solution proven isolated, or excluded by a "
                    f"checked Farkas certificate (for solutions of {radius})")
        return (f"stopped ({self.stopped}); a missed solution has t <= "
                f"{self.missed_t:.3g} in the normalised, scaled variables")

    def _consistent_isolated(self, b: np.ndarray, free: np.ndarray):
        """(prune?, preferred branching mask) from the isolated degenerate solutions."""
        prefer = None
        for Pm, Nm in self.rec.isolated:
            if (b[Pm] != 0).all() and (b[Nm] != 1).all():
                cand = free & (Pm | Nm)
                if not cand.any():
                    return True, None
                if prefer is None:
                    prefer = cand
        return False, prefer

    def run(self) -> None:
        k = self.k
        lp = _NodeLP(self.A, self.tol, self.exact)
        stats = self.stats
        stack: list[tuple[np.ndarray, float]] = [(np.full(k, -1, dtype=np.int8), 1.0)]
        comp_tol = 10.0 * self.tol
        while stack:
            if stats["nodes"] >= self.max_nodes:
                self.stopped = "max_nodes"
            elif self.deadline is not None and time.perf_counter() > self.deadline:
                self.stopped = "time_limit"
            if self.stopped:
                self.missed_t = max(t for _, t in stack)
                return
            b, _bound = stack.pop()
            free = b < 0
            prune, prefer = self._consistent_isolated(b, free)
            if prune:
                stats["pruned_isolated"] += 1
                continue
            stats["nodes"] += 1
            status, x = lp.solve(b)
            if status == "infeasible" and x >= _RADIUS:
                stats["pruned_certified"] += 1
                self.radius = min(self.radius, x)
                continue
            if status != "optimal":
                # An LP verdict we cannot check is not trusted: branch on (or decide).
                stats["uncertified_infeasible" if status == "infeasible" else
                      "undecided_lps"] += 1
                if not free.any():
                    stats["leaves"] += 1
                    self.rec.record(_support(b))
                    continue
                j = int(np.flatnonzero(free)[0])
                for v in (0, 1):
                    c = b.copy()
                    c[j] = v
                    stack.append((c, 1.0))
                continue
            z, w = x[:k], x[k:2 * k]
            t = 1.0 / (1.0 + float(z.sum() + w.sum()))  # the normalised program's t
            if not free.any():
                stats["leaves"] += 1
                self.rec.record(_support(b), raw=self.unscale * z)
                continue
            fz, fw = z[free], w[free]
            if float(np.max(np.minimum(fz, fw))) <= comp_tol * (1.0 + float(x.max())):
                guess = b.copy()
                guess[free] = np.where(fz > fw, 1, 0)
                before = len(self.rec.isolated)
                self.rec.record(_support(guess), raw=self.unscale * z)
                if len(self.rec.isolated) != before:
                    prune, prefer = self._consistent_isolated(b, free)
                    if prune:
                        stats["pruned_isolated"] += 1
                        continue
            allowed = free if prefer is None else prefer
            idx = np.flatnonzero(allowed)
            score = z[idx] * w[idx]
            if score.max() > 0:
                j = int(idx[np.argmax(score)])
            else:
                j = int(idx[np.argmax(z[idx] + w[idx])])
            first = 1 if z[j] >= w[j] else 0
            for v in (1 - first, first):  # the LP point's side is explored first
                c = b.copy()
                c[j] = v
                stack.append((c, t))


# -- engine "highs": the HiGHS MIP solver with no-good cuts -------------------------------
class _HighsMip:
    def __init__(self, A, rec: _Recorder, tol: float, deadline, max_iterations: int):
        self.A = A
        self.k = A.shape[0]
        self.rec = rec
        self.tol = tol
        self.deadline = deadline
        self.max_iterations = max_iterations
        self.stopped = None
        self.failed = None
        self.missed_t = 1.0
        self.stats = {"mip_solves": 0, "cuts": 0, "mip_nodes": 0}

    def completeness(self, complete: bool) -> str:
        if complete:
            return ("HiGHS proved the MIP with every no-good cut infeasible, within its "
                    "feasibility and integrality tolerances (not a certificate)")
        if self.stopped:
            return (f"stopped ({self.stopped}); a missed solution has t <= "
                    f"{self.missed_t:.3g} in the normalised, scaled variables")
        return f"the MIP solver failed: {self.failed}"

    def run(self) -> None:
        import highspy

        from ._highs import new_highs, status_kind

        k, A = self.k, self.A
        inf = highspy.kHighsInf
        h = new_highs()
        h.setOptionValue("mip_feasibility_tolerance", self.tol)
        h.setOptionValue("primal_feasibility_tolerance", self.tol)
        h.setOptionValue("mip_rel_gap", 0.0)
        n = 3 * k + 1
        h.addVars(n, np.zeros(n), np.ones(n))
        cost = np.zeros(n)
        cost[2 * k] = -1.0
        h.changeColsCost(n, np.arange(n, dtype=np.int32), cost)
        bins = np.arange(2 * k + 1, n, dtype=np.int32)
        h.changeColsIntegrality(k, bins, np.array([highspy.HighsVarType.kInteger] * k))
        for i in range(k):
            idx = np.concatenate([np.arange(k), [k + i, 2 * k]]).astype(np.int32)
            val = np.concatenate([-A[i, :k], [1.0, -A[i, k]]])
            keep = val != 0
            h.addRow(0.0, 0.0, int(keep.sum()), idx[keep], val[keep])
        h.addRow(1.0, 1.0, 2 * k + 1, np.arange(2 * k + 1, dtype=np.int32), np.ones(2 * k + 1))
        for i in range(k):
            h.addRow(-inf, 0.0, 2, np.array([i, 2 * k + 1 + i], dtype=np.int32),
                     np.array([1.0, -1.0]))
            h.addRow(-inf, 1.0, 2, np.array([k + i, 2 * k + 1 + i], dtype=np.int32),
                     np.array([1.0, 1.0]))
        while True:
            if self.stats["mip_solves"] >= self.max_iterations:
                self.stopped = "max_nodes"
                return
            if self.deadline is not None:
                left = self.deadline - time.perf_counter()
                if left <= 0:
                    self.stopped = "time_limit"
                    return
                h.setOptionValue("time_limit", float(left))
            h.run()
            self.stats["mip_solves"] += 1
            self.stats["mip_nodes"] += int(h.getInfo().mip_node_count)
            kind = status_kind(h.getModelStatus())
            if kind == "infeasible":
                return
            if kind == "limit":
                self.stopped = "time_limit"
                return
            if kind != "optimal":
                self.failed = f"HiGHS MIP status {h.getModelStatus().name}"
                return
            x = np.asarray(h.getSolution().col_value, dtype=float)
            self.missed_t = float(x[2 * k])
            b = (x[2 * k + 1:] > 0.5).astype(np.int8)
            piece = self.rec.record(_support(b))
            ones, zeros = np.flatnonzero(b == 1), np.flatnonzero(b == 0)
            if piece.kind == "point" and piece.z in self.rec.isolated_keys:
                # every pattern through an isolated solution carries only it
                P, N, _ = pattern_sets(piece.z, piece.w)
                ones, zeros = np.array(P, dtype=int), np.array(N, dtype=int)
            # sum_{ones} (1 - b) + sum_{zeros} b >= 1
            cols = np.concatenate([ones, zeros]) + 2 * k + 1
            vals = np.concatenate([-np.ones(len(ones)), np.ones(len(zeros))])
            h.addRow(1.0 - len(ones), inf, len(cols), cols.astype(np.int32), vals)
            self.stats["cuts"] += 1
