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
  LP point (weighted by ``G_jj``, the term of the quadratic below, once it is used),
  LP-side first; the other child starts from its parent's simplex basis;
* a node is pruned only when its emptiness is proven for the *exact* data
  (:mod:`._milp_lp`): a Farkas vector from HiGHS's dual ray and basis, checked by a
  verified inclusion, or by a radius above the Cramer-Hadamard bound on every vertex
  of a node polytope (:mod:`._milp_data`), or in rational arithmetic; when HiGHS gives
  no ray, a Farkas LP of the node's own, decided exactly.  An LP verdict that none of
  these confirms is not trusted: the node is branched further, down to exactly
  decided leaves;
* on long searches (``cuts``) a convex quadratic inequality every solution satisfies,
  proven for the exact data (:mod:`._milp_quad`): each node first minimises it over its
  polytope; a positive minimum gives a proven tangent cut, and the minimiser's KKT
  multipliers with 1 on that cut are a Farkas vector of the node LP, checked like a
  ray (radius above the proven bound on every solution) -- no LP solve; a polytope the
  minimisation finds empty is pruned by the NNLS solution itself, a Farkas vector of
  the node LP checked the same way (:mod:`._milp_qnode`); otherwise the node is
  branched on the minimiser;
* a degenerate solution z that is proven isolated (:func:`is_isolated`) settles every
  node all of whose patterns pass through z: the solution-level no-good cut
  ``sum_{P} (1 - b_i) + sum_{N} b_i >= 1``, applied as a pruning rule;
* on long searches (:data:`UNIQUE_NODES`), once, when exactly one solution
  is known and it is nondegenerate: a proof that it is the only one
  (:mod:`._milp_unique`: the exact principal pivot transform that moves it to
  ``z' = 0``, where a quadratic (Q) with A proven positive definite and ``g = G q'``
  proven positive admits no other solution; (G, R) proposed by an SDP in SCS).  Proven,
  it closes the search (``info["complete_by"] = "uniqueness proof (pivot_quadratic)"``,
  else ``"branch and bound"``; the circular-cone solver names its own proof the same way);
* an LP point that is already complementary is decided at once (its solution and its
  isolation become known high in the tree);
* power-of-two equilibration of ``[M q]`` chosen from the exponents of the exact data,
  so any magnitude (subnormal to near overflow, or beyond for a mapping's exact
  ``A1^-1 A2``) is brought near 1 exactly; a rounding that would lose bits only makes
  the checks use the exact data.

``engine="highs"`` hands the same program to the HiGHS MIP solver and adds no-good cuts
(pattern cuts; solution cuts for isolated degenerate solutions) until it is infeasible.

What ``complete`` means
-----------------------
For ``engine="bnb"``, ``complete=True`` is a proof for the exact rational data: the
tree was exhausted, and every pattern was decided exactly at a leaf, or passes through
a solution proven isolated in exact arithmetic, or lies in a node proven empty
(``info["proofs"]`` counts the nodes each kind of certificate closed) -- or the one
solution found was proven unique for the exact data (``info["complete_by"]``).  The float
solver's tolerances never enter the proof.  ``engine="highs"`` never says
``complete=True``: its final infeasibility is HiGHS's claim within its feasibility and
integrality tolerances (``info["certified"] = False``, the reason in
``info["completeness"]``).  A stop on ``time_limit`` or ``max_nodes`` gives
``Status.LIMIT_REACHED`` and ``complete=False`` (``info["stopped"]``,
``info["message"]``); then ``info["missed_t_bound"]`` bounds the t of any missed
solution (a missed solution has ``sum(z) + sum(w) >= 1 / t - 1`` in the scaled
variables).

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

import numpy as np

from .._common import validate as iv
from .._common.deadline import Deadline, TimeLimitReached
from ..errors import OptionError
from ..lcp.data import LCP
from ._backend import BackendResult, Status
from ._exactcheck import analyse_pattern, found_solution, is_isolated, pattern_sets
from ._milp_data import MilpData, prepare
from ._milp_estimate import branching_pair
from ._milp_lp import CERTIFICATES, NodeLP
from ._milp_qnode import QuadraticTest
from ._milp_unique import prove_unique

__all__ = ["milp_", "ENGINES"]

ENGINES = ("bnb", "highs")
#: ``cuts=``: when the branch and bound uses the quadratic inequality (:mod:`._milp_quad`)
CUTS = ("auto", "on", "off")
#: ``cuts="auto"`` starts the quadratic after this many nodes: measured on bench_milp, a
#: start at 300 / 1500 gives trees of 321-489 / 679-1507 nodes at k = 28, 1805 / 3001 at 60
AUTO_CUT_NODES = 300
#: the uniqueness proof (an SDP, ~1.4 s at k = 28, ~45 s at k = 100) is tried after this
#: many nodes: the k = 28 benchmark trees end below it (measured: at most 489 nodes, 1 s)
UNIQUE_NODES = 4000
#: ``info["complete_by"]`` of a complete ``engine="bnb"`` search: what it rests on
BY_TREE, BY_UNIQUENESS = "branch and bound", "uniqueness proof (pivot_quadratic)"


def milp_(lcp: LCP, *, time_limit: float | None = None, engine: str = "bnb",
          feasibility_tol: float = 1e-9, equilibrate: bool = True,
          max_nodes: int = 10_000_000, cuts: str = "auto") -> BackendResult:
    """Every solution of ``w = M z + q`` from the homogenised mixed-integer program.

    Parameters
    ----------
    lcp : LCP
    time_limit : float, optional
        Seconds (checked at every node and inside the exact decisions); when reached,
        ``Status.LIMIT_REACHED`` and ``complete=False``.
    engine : {"bnb", "highs"}, optional
        ``"bnb"``: complementarity branch and bound with HiGHS LP relaxations and
        pruning only by certificates for the exact data (default; ``complete=True`` is
        a proof).  ``"highs"``: the HiGHS MIP solver with no-good cuts -- an independent
        search whose final infeasibility is HiGHS's claim within its tolerances, so it
        never says ``complete=True``.
    feasibility_tol : float, optional
        Primal and dual feasibility tolerance of the LP (and MIP) solves, in the
        equilibrated, normalised variables (default 1e-9, between 1e-12 and 1e-3).
        It changes speed and which patterns the solver proposes, not what is
        reported: every reported solution and every pruned node is decided exactly.
    equilibrate : bool, optional
        Scale ``[M q]`` by powers of two first (default True; exact).  False needs
        every entry below 1e15 in magnitude (HiGHS refuses larger ones): OptionError.
    max_nodes : int, optional
        Limit on branch-and-bound nodes (``"bnb"``) or no-good iterations
        (``"highs"``).
    cuts : {"auto", "on", "off"}, optional
        ``engine="bnb"`` only: prune with the convex quadratic inequality every solution
        satisfies (:mod:`._milp_quad`; its positive definiteness and each cut proven for
        the exact data): ``"on"`` from the root, ``"auto"`` (default) once the search
        has taken :data:`AUTO_CUT_NODES` nodes, ``"off"`` never.

    Returns
    -------
    BackendResult
        Exact solutions (``exact_z``); ``info`` has ``engine``, ``nodes``, ``rays``
        (patterns reached only at t = 0), ``spurious_patterns`` (proposed by the float
        solver, rejected exactly), ``certified``, ``completeness`` (what
        ``complete`` rests on), ``proofs`` (how the pruned nodes were proven empty),
        ``complete_by`` when complete (``"branch and bound"`` or ``"uniqueness proof
        (pivot_quadratic)"``; ``uniqueness``: how the attempt ended, when one was made)
        and, when stopped or failed, ``stopped`` and ``message``.

    Examples
    --------
    >>> import ncopt
    >>> sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]), method="milp")
    >>> sols.count, sols.complete
    (2, True)
    """
    engine = iv.choice("engine", engine, ENGINES)
    tol = iv.bounded_number("feasibility_tol", feasibility_tol, 1e-12, 1e-3)
    equilibrate = iv.flag("equilibrate", equilibrate)
    max_nodes = iv.integer("max_nodes", max_nodes, minimum=1)
    cuts = iv.choice("cuts", cuts, CUTS)
    deadline = Deadline(iv.time_limit(time_limit))
    rec = _Recorder(lcp, deadline)
    data = prepare(lcp, equilibrate)
    if not (equilibrate or float(np.abs(np.hstack([data.M, data.q[:, None]])).max()) < 1e15):
        raise OptionError("equilibrate=False: an entry of [M q] is 1e15 or more, which HiGHS "
                          "refuses; use equilibrate=True (exact power-of-two scaling)")
    search = (_BranchAndBound if engine == "bnb" else _HighsMip)(data, rec, tol, deadline,
                                                                 max_nodes)
    search.cuts = cuts
    try:
        search.run()
    except TimeLimitReached:
        search.stop("time_limit")
    return rec.result(search, engine)


# -- exact decisions and bookkeeping, shared by both engines ------------------------------
class _Recorder:
    """Decides each pattern exactly and keeps solutions (deduplicated), rays, continua."""

    def __init__(self, lcp: LCP, deadline: Deadline):
        self.lcp = lcp
        self.k = lcp.k
        self.deadline = deadline
        self.cache: dict[tuple, object] = {}
        self.solutions: dict[tuple, tuple] = {}  # exact z -> (piece, pattern)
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
        self.deadline.check()
        piece = self.cache[support] = analyse_pattern(self.lcp, support,
                                                      deadline=self.deadline)
        if piece.kind in ("point", "continuum"):
            if raw is not None:
                self.raw.append(raw)
            self.singular |= piece.index == 0
            if piece.kind == "continuum":
                self.continuum = True
            # A piece verified in floats is strictly complementary: its pattern is the
            # only one carrying it, so the pattern is its key (exact values stay deferred);
            # any other is keyed by its exact z (one degenerate point, several patterns).
            key = ("pattern", support) if piece.floats is not None else piece.z
            if key not in self.solutions:
                self.solutions[key] = (piece, support)
                if piece.kind == "point" and piece.floats is None:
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
        self.deadline.check()
        iso = is_isolated(self.lcp, piece.z, piece.w, deadline=self.deadline)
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
        found = [found_solution(p, pattern=tuple(a)) for p, a in self.solutions.values()]
        found.sort(key=lambda s: tuple(np.asarray(s.z, dtype=float)))
        stopped = search.stopped is not None
        status = Status.of(bool(found), stopped=stopped, failed=bool(search.failed),
                           continuum=bool(self.continuum))
        complete = search.proven and not stopped and not search.failed
        degenerate = self.continuum or self.singular or any(s.degenerate for s in found)
        info = search.report()
        info.update({
            "engine": engine,
            "rays": self.rays,
            "ray_patterns": tuple(self.ray_patterns),
            "spurious_patterns": self.spurious,
            "patterns_decided": len(self.cache),
            "certified": complete,
            "raw_z": tuple(self.raw),
            "completeness": search.completeness(complete),
        })
        if not complete:  # what a complete list rests on: nothing to name
            info.pop("complete_by", None)
        if stopped:
            info["stopped"] = search.stopped
            info["missed_t_bound"] = float(search.missed_t)
            info["message"] = f"stopped by {search.stopped}: the list may be partial"
        if search.failed:
            info["failure"] = info["message"] = search.failed
        if self.unknown_isolation:
            info["isolation_unknown"] = self.unknown_isolation
        return BackendResult(status=status, solutions=tuple(found), complete=complete,
                             degenerate=bool(degenerate), continuum=self.continuum, info=info)


def _support(b: np.ndarray) -> tuple[int, ...]:
    return tuple(int(i) for i in np.flatnonzero(b == 1))


class _Search:
    """What both engines report: why they stopped, and what ``complete`` rests on."""

    proven = False

    def __init__(self, data: MilpData, rec: _Recorder, tol: float, deadline: Deadline,
                 max_nodes: int):
        self.data = data
        self.k = data.k
        self.rec = rec
        self.tol = tol
        self.deadline = deadline
        self.max_nodes = max_nodes
        self.stopped: str | None = None
        self.failed: str | None = None
        self.missed_t = 1.0

    def stop(self, why: str) -> None:
        self.stopped = why

    def report(self) -> dict:
        return dict(self.stats)


# -- engine "bnb": complementarity branch and bound with certified pruning ----------------
class _BranchAndBound(_Search):
    proven = True

    def __init__(self, *args):
        super().__init__(*args)
        self.stack: list[tuple[np.ndarray, float, object]] = []
        self.stats = {"nodes": 0, "leaves": 0, "pruned_certified": 0, "pruned_isolated": 0,
                      "uncertified_infeasible": 0, "undecided_lps": 0, "pruned_quadratic": 0,
                      "quadratic_tests": 0, "cuts_added": 0, "pruned_by_multipliers": 0,
                      "pruned_by_nnls_farkas": 0,
                      "quadratic": "not used", "complete_by": BY_TREE}
        self.lp: NodeLP | None = None
        self.current_t = 0.0
        self.qt: QuadraticTest | None = None
        self.unique_tried = False

    def _prove_unique(self) -> bool:
        """Once, on a long search that has found exactly one solution, nondegenerate:
        try to prove it the only one (:mod:`._milp_unique`; a proof for the exact data),
        within 70% of the time left.  True closes the search."""
        self.unique_tried = True
        sols = list(self.rec.solutions.values())
        if len(sols) != 1 or self.rec.continuum or sols[0][0].kind != "point":
            return False
        piece, support = sols[0]
        left = self.deadline.remaining()
        got = prove_unique(self.rec.lcp, support,
                           self.deadline.within(None if left is None else 0.7 * left))
        self.stats["uniqueness"] = got["reason"]
        if got["proven"]:
            self.stack.clear()
            self.stats["complete_by"] = BY_UNIQUENESS
        return bool(got["proven"])

    def stop(self, why: str) -> None:
        self.stopped = why
        # the node being processed when the limit struck counts as unexplored too
        self.missed_t = max([t for _, t, _ in self.stack] + [self.current_t])

    def completeness(self, complete: bool) -> str:
        if complete and self.stats.get("complete_by") == BY_UNIQUENESS:
            return ("uniqueness proven for the exact data: the principal pivot transform "
                    "at the solution found and a convex quadratic, proven positive "
                    "definite with a positive linear term, that every solution satisfies")
        if complete:
            return ("exhaustive branch and bound: every pattern decided exactly at a leaf, "
                    "or passing through a solution proven isolated, or in a node proven "
                    "empty for the exact data (a Farkas certificate checked by a verified "
                    "inclusion, a radius above the Cramer-Hadamard bound on every vertex "
                    "or above the proven bound on every solution, or in rational "
                    "arithmetic)")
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

    def _push_children(self, b: np.ndarray, j: int, first: int, t: float,
                       basis=None) -> None:
        """Push both children; ``first`` is explored first, from the current basis, and
        the other starts from ``basis`` (the parent's), not from wherever the first
        child's subtree left the solver -- about half the dual simplex pivots."""
        for v in (1 - first, first):
            c = b.copy()
            c[j] = v
            self.stack.append((c, t, basis if v != first else None))

    def _seed_with_lemke(self) -> None:
        """Lemke's solution first (:mod:`.lemke_`): a list cut short by the time limit
        still holds it, and a degenerate one proven isolated prunes from the root.  Its
        pattern is decided exactly like any other; Lemke's verdicts prove nothing."""
        from .lemke_ import lemke_

        left = self.deadline.remaining()
        res = lemke_(self.rec.lcp, time_limit=None if left is None else 0.25 * left)
        self.stats["lemke"] = res.status.value
        for f in res.solutions:
            if f.exact_z is not None:
                self.rec.record(tuple(i for i, v in enumerate(f.exact_z) if v > 0))

    def run(self) -> None:
        k = self.k
        self._seed_with_lemke()
        self.lp = lp = NodeLP(self.data, self.tol, self.deadline)
        stats = self.stats
        unscale = self.data.unscale_z
        self.stack = [(np.full(k, -1, dtype=np.int8), 1.0, None)]
        comp_tol = 10.0 * self.tol
        while self.stack:
            if stats["nodes"] >= self.max_nodes:
                return self.stop("max_nodes")
            if self.deadline.expired():
                return self.stop("time_limit")
            b, t_parent, basis = self.stack[-1]
            self.current_t = t_parent
            free = b < 0
            prune, prefer = self._consistent_isolated(b, free)
            if prune:
                self.stack.pop()
                stats["pruned_isolated"] += 1
                continue
            stats["nodes"] += 1
            if (not self.unique_tried and self.cuts != "off"
                    and stats["nodes"] >= UNIQUE_NODES and self._prove_unique()):
                return
            if (self.qt is None and self.cuts != "off"
                    and (self.cuts == "on" or stats["nodes"] >= AUTO_CUT_NODES)):
                self.qt = QuadraticTest(self.data, lp, self.deadline, stats)
                self.qt.start()
            if basis is not None:
                lp.warm_start(basis)
            quad = None if self.qt is None else self.qt.quad
            got = self.qt.node(b) if (quad is not None and free.any()) else None
            # may raise TimeLimitReached: the node stays stacked
            status, x = got if got is not None else lp.solve(b)
            self.stack.pop()
            if status == "infeasible" and x is not None:
                stats["pruned_certified"] += 1
                continue
            if status not in ("optimal", "point"):
                # An LP verdict that no certificate confirms is not trusted: branch on
                # (or decide) -- slower, never wrong.
                stats["uncertified_infeasible" if status == "infeasible" else
                      "undecided_lps"] += 1
                if not free.any():
                    stats["leaves"] += 1
                    self.rec.record(_support(b))
                    continue
                self._push_children(b, int(np.flatnonzero(free)[0]), 1, t_parent)
                continue
            z, w = x[:k], x[k:2 * k]
            t = 1.0 / (1.0 + float(z.sum() + w.sum()))  # the normalised program's t
            if not free.any():
                stats["leaves"] += 1
                self.rec.record(_support(b), raw=unscale(z))
                continue
            fz, fw = np.maximum(z[free], 0.0), np.maximum(w[free], 0.0)
            if float(np.max(np.minimum(fz, fw))) <= comp_tol * (1.0 + float(x.max())):
                guess = b.copy()
                guess[free] = np.where(fz > fw, 1, 0)
                before = len(self.rec.isolated)
                self.rec.record(_support(guess), raw=unscale(z))
                if len(self.rec.isolated) != before:
                    prune, prefer = self._consistent_isolated(b, free)
                    if prune:
                        stats["pruned_isolated"] += 1
                        continue
            allowed = free if prefer is None else prefer
            idx = np.flatnonzero(allowed)
            j = branching_pair(idx, z, w, None if quad is None else self.qt.gdiag)
            # after a minimiser of (Q) the solver's basis is some other node's
            self._push_children(b, j, 1 if z[j] >= w[j] else 0, t,
                                lp.basis() if status == "optimal" else None)

    def report(self) -> dict:
        out = dict(self.stats)
        out["proofs"] = dict.fromkeys(CERTIFICATES, 0) if self.lp is None else dict(
            self.lp.proofs)
        return out


# -- engine "highs": the HiGHS MIP solver with no-good cuts -------------------------------
class _HighsMip(_Search):
    def __init__(self, *args):
        super().__init__(*args)
        self.stats = {"mip_solves": 0, "cuts": 0, "mip_nodes": 0}

    def completeness(self, complete: bool) -> str:
        if self.stopped:
            return (f"stopped ({self.stopped}); a missed solution has t <= "
                    f"{self.missed_t:.3g} in the normalised, scaled variables")
        if self.failed:
            return f"the MIP solver failed: {self.failed}"
        return ("not proven: HiGHS found the MIP with every no-good cut infeasible within "
                "its feasibility and integrality tolerances, which is not a certificate "
                "(a pattern thinner than the tolerance could be missed); "
                "engine='bnb' proves the list complete")

    def run(self) -> None:
        import highspy

        from .._common.highs import new_highs, set_time_limit, status_kind

        k = self.k
        A = np.hstack([self.data.M, self.data.q[:, None]])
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
            if self.stats["mip_solves"] >= self.max_nodes:
                return self.stop("max_nodes")
            left = self.deadline.remaining()
            if left is not None:
                if left <= 0:
                    return self.stop("time_limit")
                set_time_limit(h, left)
            h.run()
            self.stats["mip_solves"] += 1
            self.stats["mip_nodes"] += int(h.getInfo().mip_node_count)
            kind = status_kind(h.getModelStatus())
            if kind == "infeasible":
                return
            if kind == "limit":
                return self.stop("time_limit")
            if kind != "optimal":
                self.failed = f"HiGHS MIP status {h.getModelStatus().name}"
                return
            x = np.asarray(h.getSolution().col_value, dtype=float)
            self.missed_t = float(x[2 * k])
            b = (x[2 * k + 1:] > 0.5).astype(np.int8)
            piece = self.rec.record(_support(b))
            ones, zeros = np.flatnonzero(b == 1), np.flatnonzero(b == 0)
            if (piece.kind == "point" and piece.floats is None
                    and piece.z in self.rec.isolated_keys):
                # every pattern through an isolated solution carries only it
                P, N, _ = pattern_sets(piece.z, piece.w)
                ones, zeros = np.array(P, dtype=int), np.array(N, dtype=int)
            # sum_{ones} (1 - b) + sum_{zeros} b >= 1
            cols = np.concatenate([ones, zeros]) + 2 * k + 1
            vals = np.concatenate([-np.ones(len(ones)), np.ones(len(zeros))])
            h.addRow(1.0 - len(ones), inf, len(cols), cols.astype(np.int32), vals)
            self.stats["cuts"] += 1
