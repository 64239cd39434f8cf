"""The branch and bound's quadratic node test: (Q) found, proven and applied at a node.

The inequality (Q) ``f(z) = z^T A z + g^T z <= 0`` of :mod:`._milp_quad` holds for every
solution.  At a node of the branch and bound (:mod:`.milp_`) the least-distance
problem ``min f`` over the node polytope (:meth:`Quadratic.node_minimum`, NNLS) decides
what to do, and each outcome is either a proof for the exact data or only a proposal:

* a positive minimum: the tangent cut at the minimiser z* is proven valid
  (:meth:`Quadratic.cut`), and the minimiser's KKT multipliers with 1 on that cut are a
  Farkas vector of the node LP with the cut, checked like a ray (a radius above the
  proven bound on every solution, :meth:`._milp_lp.NodeLP.prove_empty`); failing that,
  the LP with the cut is solved and its verdict certified as usual;
* a polytope that looks empty (the NNLS residual vanishes): the NNLS solution is a
  Farkas vector of the node LP itself.  With the node's rows written ``K u >= h`` in
  the least-distance variables ``z_S = c + L^-T u``, a ``lam >= 0`` with ``K^T lam = 0``
  and ``h^T lam = 1`` gives, in z (``y`` the multipliers of the rows ``w = M z + q``,
  ``nu`` those of ``z_S >= 0``): ``L^-1 (nu + M_S^T y) = 0``, so ``(M^T y)_S = -nu <= 0``,
  and ``h^T lam = -c^T (nu + M_S^T y) - q^T y = -q^T y = 1`` -- exactly the node LP's
  certificate (``q^T y < 0``, ``E_j^T y >= 0`` on every free column).  It is checked
  like any ray (exact signs within the rounding bounds, or a radius beyond the vertex
  bound or the proven bound on every solution); unchecked, the LP is solved;
* a minimum <= 0: the minimiser is the point to branch on (both children exclude it)
  and no LP is solved.

References
----------
C. L. Lawson, R. J. Hanson, *Solving Least Squares Problems* (1974), ch. 23 (LDP by
NNLS, and its infeasibility certificate); J. Farkas, "Theorie der einfachen
Ungleichungen", J. reine angew. Math. 124 (1902).
"""

from __future__ import annotations

import math
import time

import numpy as np

from .._common.deadline import Deadline
from ._milp_data import MilpData
from ._milp_quad import Quadratic, find_quadratic, verify_quadratic

__all__ = ["QuadraticTest"]


class QuadraticTest:
    """(Q), found and proven once, and the node test with it."""

    def __init__(self, data: MilpData, lp, deadline: Deadline, stats: dict):
        self.data = data
        self.lp = lp
        self.deadline = deadline
        self.stats = stats
        self.quad: Quadratic | None = None
        self.gdiag: np.ndarray | None = None
        self.max_pool = max(8, data.k)

    def start(self) -> None:
        """Find and prove (Q) (:mod:`._milp_quad`); on failure the search goes on
        without."""
        t0 = time.perf_counter()
        self.stats["quadratic_started_at"] = self.stats.get("nodes", 0)
        left = self.deadline.remaining()
        budget = self.deadline.within(None if left is None else 0.3 * left)
        G, R, lam = find_quadratic(self.data.M, budget)
        quad = verify_quadratic(self.data, G, R) if lam > 0.0 else None
        self.stats["quadratic_seconds"] = round(time.perf_counter() - t0, 3)
        if quad is None:
            self.stats["quadratic"] = "not found" if not lam > 0.0 else "not proven"
            return
        self.quad = quad
        self.gdiag = np.diag(quad.G).copy()
        self.lp.set_solution_bound(quad.ball_radius())
        self.stats["quadratic"] = "proven"
        self.stats["quadratic_mu"] = quad.mu

    def node(self, b: np.ndarray):
        """The node decided with (Q) first (see the module).  Returns ``(status, x)``
        like :meth:`NodeLP.solve`, with ``("point", x)`` for the minimiser; None when
        the float solve failed (the caller solves the LP)."""
        lp, stats, data = self.lp, self.stats, self.data
        stats["quadratic_tests"] += 1
        got = self.quad.node_minimum(data.M, data.q, b, multipliers=True)
        if got is None:
            return None
        val, zq, lam = got
        if zq is not None and not val > 0.0:
            return "point", np.concatenate([zq, data.M @ zq + data.q])
        if zq is None:
            if lam is not None:
                y = np.zeros(lp.k + lp.m)
                y[:lp.k] = lam
                if lp.prove_empty(b, y):
                    stats["pruned_by_nnls_farkas"] += 1
                    return "infeasible", "radius"
            return lp.solve(b)
        c, beta = self.quad.cut(zq)
        # an exact power-of-two scaling keeps the row valid and near 1 (conditioning)
        e = -int(np.frexp(float(np.abs(c).max()))[1]) if np.any(c) else 0
        c, beta = np.ldexp(c, e), float(np.ldexp(beta, e))
        if lp.m >= self.max_pool:
            lp.delete_cuts(np.arange(lp.m - self.max_pool // 2))
        lp.add_cut(c, beta)
        stats["cuts_added"] += 1
        if lam is not None:
            # the minimiser's KKT multipliers with 1 on the new cut are a Farkas vector
            # of the node LP: checked, it prunes without the LP
            y = np.zeros(lp.k + lp.m)
            y[:lp.k] = lam
            y[-1] = math.ldexp(1.0, -e)  # the row was scaled by 2^e
            if lp.prove_empty(b, y):
                stats["pruned_quadratic"] += 1
                stats["pruned_by_multipliers"] += 1
                return "infeasible", "radius"
        status, x = lp.solve(b)
        if status == "infeasible" and x is not None:
            stats["pruned_quadratic"] += 1
        return status, x
