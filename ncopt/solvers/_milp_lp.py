"""The branch and bound's node LP, and the certificates that let it prune a node.

A node fixes ``z_j = 0`` (b_j = 0) or ``w_i = 0`` (b_i = 1) for some pairs.  In the
``(z, w)`` form ``E x = q`` with ``E = [-M, I]`` (scaled data, :mod:`._milp_data`), its
relaxation is ``{x >= 0 : E_F x = q}`` over the *free* columns F (those not fixed at 0).
HiGHS (dual simplex, warm-started from node to node) decides it in floats; an
infeasible verdict prunes the node only with a **Farkas certificate for the exact data**:
a y with ``q^T y < 0`` and ``E_j^T y >= 0`` for every free column j (then any feasible x
would give ``0 > q^T y = sum_j (E_j^T y) x_j >= 0``).  From HiGHS's dual ray y and final
basis B, in order of cost:

1. ``"interval"`` -- a verified inclusion: with X an approximate inverse of ``B^T`` and
   ``g = ||I - X B_exact^T||_inf < 1`` (bounded with every rounding and the data's own
   rounding error), B is nonsingular and the exact ``y*`` with ``B_exact^T y* = t`` (t
   the basic ``E_j^T y`` with rounding-level values set to 0) satisfies
   ``||y* - y|| <= ||X|| ||t - B_exact^T y|| / (1 - g)``; if that bound leaves every free
   ``E_j^T y* >= 0`` and ``q^T y* < 0``, y* is an exact certificate.  The arithmetic,
   with the argument that its rounding bounds hold, is :mod:`._kernels_milp` (loops,
   compiled by numba; the same source runs as plain Python).
2. ``"radius"`` -- y excludes every point with ``max x < R = -q^T y / sum_j c_j^-``; a
   nonempty node polytope has a vertex, and every vertex is below the Cramer-Hadamard
   bound :meth:`MilpData.log2_vertex_bound`; R above that bound is a proof.
3. ``"exact"`` -- the same y* computed in rational arithmetic from the basis (a
   ``|Z_B| x |Z_B|`` exact solve, Z_B the basic z columns), every sign checked exactly.
4. ``"rational"`` -- y rounded to small-denominator rationals and checked exactly (games
   and small-integer models, whose rays have small denominators).

A verdict none of these confirms is not trusted: the caller branches further.  The
float solver's tolerances never enter a proof.

Cut rows
--------
The LP may carry m more rows ``c_r^T z <= beta_r``, each a pair of floats proven valid
for every solution of the exact data (:mod:`._milp_quad`).  They are written like the
LCP rows, ``(-c_r)^T z + s_r = beta_r`` with a slack ``s_r >= 0`` that is never fixed,
so the system is ``E x = q`` with ``E = [-M_ext, I]``, ``M_ext = [M; -C]``,
``q_ext = [q; beta]`` (exact floats in the cut rows), and every certificate above works
on it unchanged: a Farkas vector's cut entries are the multipliers of valid
inequalities, ``>= 0`` like those of a free w column.  Any solution in the node would
satisfy every row, so an empty extended polytope still proves the node empty.  The
radius certificate uses the vertex bound of the LCP rows alone, so it is accepted only
for a y that puts nothing on the cuts.

References
----------
S. M. Rump, "Verification methods: rigorous results using floating-point arithmetic",
Acta Numerica 19 (2010), section 10 (verified inclusions of linear systems);
N. J. Higham, *Accuracy and Stability of Numerical Algorithms* (2002), section 3.1
(the gamma_n bounds on dot products); Q. Huangfu, J. A. J. Hall, "Parallelizing the
dual revised simplex method", Math. Prog. Comp. 10 (2018) (HiGHS).
"""

from __future__ import annotations

import math

import numpy as np

from .._common.deadline import Deadline, TimeLimitReached
from . import _kernels_milp
from ._milp_data import ETA, MilpData

__all__ = ["NodeLP", "CERTIFICATES"]

_EPS = np.finfo(float).eps
#: How a pruned node was proven empty (the keys of the search statistics).
CERTIFICATES = ("interval", "radius", "exact", "rational")


class NodeLP:
    """The LP relaxation at a node: one HiGHS instance re-solved with new bounds.

    The normalised program's relaxation has a point with t > 0 iff its slice t = 1 is
    feasible, so the node LP is that slice: ``z >= 0``, ``w = M z + q >= 0``, objective
    ``min sum(z) + sum(w)`` (max t on the normalised program).  w is not a column: row
    i is ``(M z)_i`` with bounds ``[-q_i, inf)``, so fixing ``w_i = 0`` is the row bound
    ``[-q_i, -q_i]`` and fixing ``z_j = 0`` a column bound.
    """

    def __init__(self, data: MilpData, tol: float, deadline: Deadline | None = None):
        import highspy

        from .._common.highs import new_highs

        k = data.k
        self.k = k
        self.data = data
        self.deadline = deadline if deadline is not None else Deadline.none()
        self.inf = highspy.kHighsInf
        self._kbasic = highspy.HighsBasisStatus.kBasic
        self._ok = highspy.HighsStatus.kOk
        M, q = data.M, data.q
        self.E = np.hstack([-M, np.eye(k)])
        self.absE = np.abs(self.E)
        self.dE = np.hstack([data.data_error(np.abs(M)), np.zeros((k, k))])
        self.m = 0  # cut rows after the k LCP rows
        self._set_rows(M, q.copy(), None if data.exact_float else self.dE[:, :k],
                       data.data_error(np.abs(q)))
        self._exact_cuts = None
        self.log2_bound = data.log2_vertex_bound()
        h = new_highs()
        h.setOptionValue("presolve", "off")
        h.setOptionValue("primal_feasibility_tolerance", tol)
        h.setOptionValue("dual_feasibility_tolerance", tol)
        # the data are equilibrated by powers of two already; the dual simplex is the
        # method that warm-starts after a bound change
        h.setOptionValue("simplex_scale_strategy", 0)
        h.setOptionValue("simplex_strategy", 1)
        # Devex pricing: on these short warm-started re-solves it takes fewer pivots than
        # steepest edge and no weight recomputation (measured: 1.2 -> 0.86 ms a node, k = 60)
        h.setOptionValue("simplex_dual_edge_weight_strategy", 1)
        h.addVars(k, np.zeros(k), np.full(k, self.inf))
        h.changeColsCost(k, np.arange(k, dtype=np.int32), 1.0 + M.sum(axis=0))
        for i in range(k):
            nz = np.flatnonzero(M[i])
            h.addRow(-q[i], self.inf, len(nz), nz.astype(np.int32), M[i, nz])
        self.h = h
        self.free = np.ones(2 * k, dtype=bool)  # z columns, then w (rows), then cut slacks
        self.proofs = dict.fromkeys(CERTIFICATES, 0)
        self._kern = _kernels_milp.pick(k)
        # work arrays of _set_node's bound changes (columns, lower, upper; rows, ...)
        self._bounds = (np.empty(k, dtype=np.int32), np.zeros(k), np.empty(k),
                        np.empty(k, dtype=np.int32), np.empty(k), np.empty(k))

    def _set_rows(self, M, q, dM, dq) -> None:
        """The (extended) row data the certificates read: ``M_ext``, ``q_ext``, errors."""
        self.M = M
        self.absM = np.abs(M)
        self.colsum = self.absM.sum(axis=0)
        self.dM = dM
        # row-major transposes for the interval kernel (a column of M_ext is one row)
        self.MT = np.ascontiguousarray(M.T)
        self.absMT = np.ascontiguousarray(self.absM.T)
        self.dMT = np.empty((0, 0)) if dM is None else np.ascontiguousarray(dM.T)
        self.q = q
        self.dq = dq
        # gamma_n = n u / (1 - n u) <= n eps for the n-term dot products over the rows,
        # doubled for the rounding of the bounds themselves; eta: underflow in them.
        n = M.shape[0]
        self.gamma = 2.0 * (n + 4) * _EPS
        self.eta = 4.0 * (n + 2) * ETA

    # -- cut rows ---------------------------------------------------------------------
    def add_cut(self, c: np.ndarray, beta: float) -> None:
        """Add the row ``c^T z <= beta`` (floats; valid for every solution -- the caller's
        proof, :meth:`._milp_quad.Quadratic.cut`)."""
        k = self.k
        row = -np.asarray(c, dtype=float) + 0.0
        nz = np.flatnonzero(row)
        self.h.addRow(-float(beta), self.inf, len(nz), nz.astype(np.int32), row[nz])
        dM = None if self.dM is None else np.vstack([self.dM, np.zeros((1, k))])
        self._set_rows(np.vstack([self.M, row[None, :]]), np.append(self.q, float(beta)),
                       dM, np.append(self.dq, 0.0))
        self.m += 1
        self.free = np.append(self.free, True)
        self._exact_cuts = None

    def delete_cuts(self, which: np.ndarray) -> None:
        """Remove the cut rows ``which`` (0-based among the cuts)."""
        which = np.unique(np.asarray(which, dtype=np.int64))
        if not which.size:
            return
        k = self.k
        rows = (which + k).astype(np.int32)
        self.h.deleteRows(len(rows), rows)
        keep = np.ones(k + self.m, dtype=bool)
        keep[rows] = False
        self._set_rows(self.M[keep], self.q[keep],
                       None if self.dM is None else self.dM[keep], self.dq[keep])
        self.free = np.concatenate([self.free[:k], self.free[k:][keep]])
        self.m -= len(rows)
        self._exact_cuts = None

    def cut_duals(self) -> np.ndarray:
        """The row duals of the cuts at the last optimal solve (activity measure)."""
        return np.asarray(self.h.getSolution().row_dual, dtype=float)[self.k:]

    # -- solving ----------------------------------------------------------------------
    def basis(self):
        """The current simplex basis (to warm-start a sibling node from its parent's),
        with its number of rows (``basis.row_status`` is a new list at each read)."""
        return self.k + self.m, self.h.getBasis()

    def warm_start(self, basis) -> None:
        """Start the next solve from ``basis`` (a parent's: a few dual pivots away).  Rows
        added since are given basic slacks (still a basis); after a deletion of rows a
        stored basis no longer fits and is skipped."""
        n_rows = self.k + self.m
        have, basis = basis
        if have != n_rows:
            rows = list(basis.row_status)  # (its true length: it may have been extended)
            if len(rows) > n_rows:
                return
            basis.row_status = rows + [self._kbasic] * (n_rows - len(rows))
        self.h.setBasis(basis)

    def solve(self, b: np.ndarray):
        """``("optimal", x)``, ``("infeasible", proof)`` with proof one of
        :data:`CERTIFICATES` or None (not proven), or ``("unknown", None)``."""
        from .._common.highs import set_time_limit, status_kind

        k = self.k
        self._set_node(b)
        left = self.deadline.remaining()
        if left is not None:
            if left <= 0.0:
                raise TimeLimitReached(self.deadline.time_limit)
            set_time_limit(self.h, left)
        self.h.run()
        kind = status_kind(self.h.getModelStatus())
        if kind == "failed":
            # Reading a dual ray or basis can leave HiGHS's simplex state unusable for
            # the next warm start (status kUnknown): solve that node from scratch.
            self.h.clearSolver()
            self.h.run()
            kind = status_kind(self.h.getModelStatus())
        if kind == "limit" and self.deadline.expired():
            raise TimeLimitReached(self.deadline.time_limit)
        if kind == "optimal":
            sol = self.h.getSolution()
            z = np.asarray(sol.col_value, dtype=float)
            w = np.asarray(sol.row_value, dtype=float)[:k] + self.q[:k]
            return "optimal", np.concatenate([z, w])
        if kind == "infeasible":
            proof = self._certify()
            if proof is not None:
                self.proofs[proof] += 1
            return "infeasible", proof
        return "unknown", None

    def _set_node(self, b: np.ndarray) -> None:
        """The node's fixings as column and row bounds (and :attr:`free`)."""
        zc, zlo, zup, rc, rlo, rup = self._bounds
        nz, nr = self._kern.node_bounds(np.ascontiguousarray(b), self.free, self.q,
                                        self.inf, zc, zup, rc, rlo, rup)
        if nz:
            self.h.changeColsBounds(nz, zc[:nz], zlo[:nz], zup[:nz])
        if nr:
            self.h.changeRowsBounds(nr, rc[:nr], rlo[:nr], rup[:nr])

    def prove_empty(self, b: np.ndarray, y: np.ndarray) -> bool:
        """Does the candidate Farkas vector y (over the LCP rows and the cut rows, e.g.
        from :meth:`._milp_quad.Quadratic.node_minimum`'s multipliers) prove node b
        empty, without an LP solve?  Checked like HiGHS's rays: exact signs within the
        rounding bounds, or a radius beyond every solution (:meth:`_radius_proves`)."""
        self._set_node(b)
        y = np.asarray(y, dtype=float)
        if y.shape != (self.k + self.m,) or not np.all(np.isfinite(y)) or not y.any():
            return False
        if self._radius_proves(y / float(np.abs(y).max())):
            self.proofs["radius"] += 1
            return True
        return False

    # -- certificates -----------------------------------------------------------------
    def _certify(self) -> str | None:
        """How HiGHS's infeasible verdict is proven for the exact data (None: it is not)."""
        try:
            _, has_ray, y = self.h.getDualRay()
        except Exception:  # pragma: no cover - older highspy
            has_ray = False
        y = np.asarray(y, dtype=float) if has_ray else None
        if (y is None or y.shape != (self.k + self.m,) or not np.all(np.isfinite(y))
                or not y.any()):
            # HiGHS saw the infeasibility without a ray (e.g. an empty fixed row)
            return self._farkas_lp()
        y = y / float(np.abs(y).max())  # exact scaling by a float is harmless: any y > 0
        basic = self._basic()
        if basic is not None and self._kern.interval_either(
                *self._interval_args(), basic, y, self.gamma, self.eta):
            return "interval"  # (both signs, the one with q^T y < 0 first)
        signs = [s for s in (1.0, -1.0) if float(self.q @ (s * y)) < 0.0] or [1.0, -1.0]
        clean = np.where(np.abs(y) <= 1e-11, 0.0, y)
        for s in signs:
            for cand in (clean, y):
                if self._radius_proves(s * cand):
                    return "radius"
        if basic is not None:
            for s in signs:
                self.deadline.check()
                if self._exact_basis(s * y, basic):
                    return "exact"
        for s in signs:
            self.deadline.check()
            if self._rational(s * clean):
                return "rational"
        return self._farkas_lp()

    def _farkas_lp(self) -> str | None:
        """A Farkas vector from its own LP, decided exactly from that LP's basis.

        ``min q^T y`` over ``-1 <= y <= 1`` (``y_i >= 0`` for a free w column) with
        ``(M^T y)_j <= 0`` for every free z column: a negative optimum is a certificate.
        Its vertex solves the active constraints; they are solved exactly and every
        sign checked (:meth:`is_farkas`).
        """
        import flint
        import highspy

        from .._common.highs import new_highs, set_time_limit, status_kind
        from ..lcp.exact import fmpq_of

        k, M = self.k, self.M
        n = k + self.m  # y over the LCP rows and the cut rows
        self.deadline.check()
        h = new_highs()
        h.setOptionValue("presolve", "off")
        lower = np.where(self.free[k:], 0.0, -1.0)
        h.addVars(n, lower, np.ones(n))
        h.changeColsCost(n, np.arange(n, dtype=np.int32), self.q)
        rows = np.flatnonzero(self.free[:k])
        for j in rows:
            nz = np.flatnonzero(M[:, j])
            h.addRow(-self.inf, 0.0, len(nz), nz.astype(np.int32), M[nz, j])
        left = self.deadline.remaining()
        if left is not None:
            set_time_limit(h, max(left, 1e-3))
        h.run()
        if status_kind(h.getModelStatus()) != "optimal":
            return None
        if not h.getInfo().objective_function_value < 0.0:
            return None
        y = np.asarray(h.getSolution().col_value, dtype=float)
        kb = highspy.HighsBasisStatus.kBasic
        basis = h.getBasis()
        basic_cols = [i for i, st in enumerate(basis.col_status) if st == kb]
        active_rows = [int(rows[r]) for r, st in enumerate(basis.row_status) if st != kb]
        if len(basic_cols) != len(active_rows):
            return None
        Mx, _ = self._exact_rows()
        yv = [fmpq_of(float(v)) for v in y]  # non-basic y at a bound: -1, 0 or 1
        basic = set(basic_cols)
        for i in range(n):
            if i not in basic:
                yv[i] = fmpq_of(float(np.round(y[i])))
        if basic_cols:
            # the active rows (M^T y)_j = 0, solved for the basic y_i
            A = flint.fmpq_mat(len(active_rows), len(basic_cols),
                               [Mx[i][j] for j in active_rows for i in basic_cols])
            rhs = flint.fmpq_mat(len(active_rows), 1, [
                -sum((Mx[i][j] * yv[i] for i in range(n) if i not in basic), flint.fmpq(0))
                for j in active_rows])
            try:
                sol = A.solve(rhs)
            except ZeroDivisionError:
                return None
            for r, i in enumerate(basic_cols):
                yv[i] = sol[r, 0]
        return "exact" if self.is_farkas(yv) else None

    def _basic(self) -> np.ndarray | None:
        """The basic columns (z, then the w and cut slacks) as a mask, from HiGHS's basic
        variables (one array; the basis statuses are a list of enum objects).  Any
        square choice serves the certificates: they prove what they claim for it."""
        k, n = self.k, self.k + self.m
        try:
            status, idx = self.h.getBasicVariables()
        except Exception:  # pragma: no cover - older highspy
            status, idx = None, None
        if status != self._ok or idx is None or len(idx) != n:
            return self._basic_statuses()
        basic = np.empty(k + n, dtype=bool)
        return basic if self._kern.basic_mask(idx, k, basic) == n else None

    def _basic_statuses(self) -> np.ndarray | None:
        try:
            basis = self.h.getBasis()
        except Exception:  # pragma: no cover
            return None
        kb = self._kbasic
        basic = np.array([st == kb for st in basis.col_status]
                         + [st == kb for st in basis.row_status])
        return basic if basic.sum() == self.k + self.m else None

    def _targets(self, y: np.ndarray, basic: np.ndarray):
        """``(t, Z, W)``: the basic ``E_j^T y`` (z columns Z first, then the w columns
        W) with rounding-level values set to 0, or None when a free basic target would
        be negative (:func:`._kernels_milp.targets`)."""
        n = self.k + self.m
        t, Z, W = np.empty(n), np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
        nz, nw = self._kern.targets(self.MT, self.colsum, self.free, basic,
                                    np.ascontiguousarray(y, dtype=float), t, Z, W)
        if nz < 0:
            return None
        return t[:nz + nw], Z[:nz], W[:nw]

    def _interval_args(self):
        return (self.MT, self.absMT, self.dMT, self.dM is not None, self.q, self.dq,
                self.colsum, self.free)

    def _interval(self, y: np.ndarray, basic: np.ndarray) -> bool:
        """Prove an exact Farkas vector exists next to y (see the module, step 1):
        :func:`._kernels_milp.interval_proves`, where the enclosure and its rounding
        bounds are."""
        return bool(self._kern.interval_proves(
            *self._interval_args(), basic, np.ascontiguousarray(y, dtype=float),
            self.gamma, self.eta))

    def set_solution_bound(self, radius: float) -> None:
        """Every solution has ``|z|_2 <= radius`` (scaled; proven by the caller,
        :meth:`._milp_quad.Quadratic.ball_radius`): radius certificates may then beat the
        bound on every component of a solution's x (z, w and the cut slacks) instead of
        the Cramer-Hadamard vertex bound."""
        self.z_radius = float(radius)

    def _log2_solution_bound(self) -> float:
        """log2 of a bound on every component of ``x = (z, w, s)`` at a solution
        (``|z_j| <= r``, ``|w_i| <= |q_i| + |M_i| r``, ``|s_r| <= |beta_r| + |c_r| r``,
        with the data errors), or inf without a proven radius."""
        r = getattr(self, "z_radius", None)
        if r is None:
            return math.inf
        rows = np.sqrt((self.M ** 2).sum(axis=1)) * (1.0 + 2.0 * (self.k + 2) * _EPS)
        b = np.abs(self.q) + self.dq + rows * r
        if self.dM is not None:
            b = b + np.sqrt((self.dM ** 2).sum(axis=1)) * r
        top = max(r, float(b.max()) if b.size else 0.0) * (1.0 + 4.0 * (self.k + 4) * _EPS)
        return math.log2(top) if top > 0.0 else -math.inf

    def _radius_proves(self, y: np.ndarray) -> bool:
        """Does y prove the node holds no solution by a radius (see the module, step 2)?
        Against the vertex bound when y puts nothing on the cut rows, else (or also)
        against the proven bound on a solution's components."""
        lr = self._log2_radius(y)
        if lr > self._log2_solution_bound():
            return True
        return not y[self.k:].any() and lr > self.log2_bound

    def _log2_radius(self, y: np.ndarray) -> float:
        """log2 of the radius R to which y proves the node empty (no point with
        ``max x < R``); -inf when it proves nothing.  Logarithms: R may exceed the
        float range, and an overflow must not read as "any radius".

        x = (z, w, s) over the extended rows: ``c_j = -(M_ext^T y)_j`` on a z column,
        ``c_i = y_i`` (exact) on a w or cut-slack column."""
        k = self.k
        n = y.shape[0]
        if n == k:
            cols = np.flatnonzero(self.free[:2 * k])
            absy = np.abs(y)
            c = self.E[:, cols].T @ y
            err = (self.gamma * (self.absE[:, cols].T @ absy) + self.dE[:, cols].T @ absy
                   + self.eta)
            q, dq = self.q[:k], self.dq[:k]
        else:
            zc = np.flatnonzero(self.free[:k])
            wc = np.flatnonzero(self.free[k:])
            absy = np.abs(y)
            cz = -(self.M[:, zc].T @ y)
            ez = self.gamma * (self.absM[:, zc].T @ absy) + self.eta
            if self.dM is not None:
                ez = ez + self.dM[:, zc].T @ absy
            c = np.concatenate([cz, y[wc]])
            err = np.concatenate([ez, np.zeros(wc.size)])
            q, dq = self.q, self.dq
        qy = (float(q @ y) + self.gamma * float(np.abs(q) @ absy)
              + float(dq @ absy) + self.eta)
        if not qy < 0.0:
            return -math.inf
        total = float(np.maximum(err - c, 0.0).sum())
        if total == 0.0:
            return math.inf  # every free c_j >= its error bound: exact signs
        # the sum's own rounding: total * (1 + 2k eps) bounds the exact sum
        return math.log2(-qy) - math.log2(total * (1.0 + 2.0 * (self.k + 2) * _EPS)) - 1e-9

    def _exact_basis(self, y: np.ndarray, basic: np.ndarray) -> bool:
        """The exact y* of the basis (see the module, step 3), checked exactly."""
        import flint

        from ..lcp.exact import fmpq_of

        k = self.k
        tc = self._targets(y, basic)
        if tc is None:
            return False
        t, Z, W = tc
        tz = dict(zip(Z.tolist(), t[:Z.size].tolist(), strict=True))
        tw = dict(zip(W.tolist(), t[Z.size:].tolist(), strict=True))
        Mx, _ = self._exact_rows()
        n = k + self.m
        yv = [flint.fmpq(0)] * n
        for i, v in tw.items():
            yv[i] = fmpq_of(v)  # a basic w_i column is e_i: y_i = t_i
        rest = [i for i in range(n) if i not in tw]
        zb = sorted(tz)
        if len(rest) != len(zb):
            return False
        if zb:
            # basic z_j columns are -M_j: -sum_{i in rest} M_ij y_i = t_j + sum_{i in W} M_ij y_i
            A = flint.fmpq_mat(len(zb), len(rest), [-Mx[i][j] for j in zb for i in rest])
            rhs = flint.fmpq_mat(len(zb), 1, [
                fmpq_of(tz[j]) + sum((Mx[i][j] * yv[i] for i in tw), flint.fmpq(0))
                for j in zb])
            try:
                sol = A.solve(rhs)
            except ZeroDivisionError:
                return False  # a singular basis
            for r, i in enumerate(rest):
                yv[i] = sol[r, 0]
        return self.is_farkas(yv)

    def _rational(self, y: np.ndarray) -> bool:
        """y rounded to nearby small-denominator rationals, checked exactly."""
        from fractions import Fraction

        import flint

        nz = np.flatnonzero(y)
        if not nz.size:
            return False
        fr = [Fraction(float(v)).limit_denominator(1 << 20) for v in y[nz]]
        if any(abs(float(f) - float(v)) > 1e-9 for f, v in zip(fr, y[nz], strict=True)):
            return False
        yv = [flint.fmpq(0)] * (self.k + self.m)
        for i, f in zip(nz.tolist(), fr, strict=True):
            yv[i] = flint.fmpq(f.numerator, f.denominator)
        return self.is_farkas(yv)

    def is_farkas(self, yv: list) -> bool:
        """Is the exact vector yv a Farkas certificate for the current node (exact data)?

        ``q^T y < 0``, ``y_i >= 0`` for every free w column (``E_{w_i} = e_i``) and
        ``-(M^T y)_j >= 0`` for every free z column.
        """
        import flint

        k, m = self.k, self.m
        if len(yv) != k + m:
            return False
        Mt, qm = self.data.exact_matrices()
        yc = flint.fmpq_mat(k, 1, yv[:k])
        qy = (qm.transpose() * yc)[0, 0]
        my = Mt * yc
        if m:
            Ct, qc = self._exact_cut_matrices()  # M_ext^T on the cut rows, and beta
            yc2 = flint.fmpq_mat(m, 1, yv[k:])
            qy += (qc.transpose() * yc2)[0, 0]
            my += Ct * yc2
        if not qy < 0:
            return False
        free = self.free
        if any(free[k + i] and yv[i] < 0 for i in range(k + m)):
            return False
        return all(not free[j] or my[j, 0] <= 0 for j in range(k))

    def _exact_cut_matrices(self):
        """The cut rows exactly (they are floats): ``(M_ext^T` cut block, beta)`` as
        flint matrices (k x m and m x 1)."""
        import flint

        from ..lcp.exact import fmpq_of

        if self._exact_cuts is None or self._exact_cuts[0] != self.m:
            k, m = self.k, self.m
            C = self.M[k:]
            Ct = flint.fmpq_mat(k, m, [fmpq_of(float(C[r, j])) for j in range(k)
                                       for r in range(m)])
            qc = flint.fmpq_mat(m, 1, [fmpq_of(float(v)) for v in self.q[k:]])
            self._exact_cuts = (m, Ct, qc)
        return self._exact_cuts[1], self._exact_cuts[2]

    def _exact_rows(self):
        """``(rows, rhs)``: the exact extended data ``M_ext`` (lists of fmpq), ``q_ext``."""
        from ..lcp.exact import fmpq_of

        Mx, qx = self.data.exact()
        if not self.m:
            return Mx, qx
        C = self.M[self.k:]
        rows = list(Mx) + [[fmpq_of(float(v)) for v in r] for r in C]
        return rows, list(qx) + [fmpq_of(float(v)) for v in self.q[self.k:]]
