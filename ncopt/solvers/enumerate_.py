"""Exact enumeration of every solution: the complementary cones that contain q.

For a support set a of z, the basic solution is ``z_a = -M_aa^-1 q_a``, ``z = 0``
elsewhere, and it solves the LCP iff ``z_a >= 0`` and ``w = M z + q >= 0``.  Its
index is ``sign det M_aa``.  All ``2^k`` index sets are visited along the tree in
which a set's parent is the set without its largest element; a child is one
*principal pivot* away from its parent, so each node costs O(k r) (r columns still to
pivot on) instead of the O(|a|^3) of solving its basis from scratch.  The tree is
walked level by level, children with the same last index batched into one numpy
array, and split when a level would exceed a memory budget.

Numerical honesty
-----------------
The tree runs on the data scaled by powers of two (exactly, over the whole float
range: subnormal data and data near the float maximum give the same scaled floats as
data of size 1).  Every float decision carries an error estimate that grows with the
tableau's element growth (a principal pivot tableau contains ``M_aa^-1``, so growth
also bounds the condition number).  A sign within that estimate, a pivot too small to
divide by, or any overflow or NaN is decided again in exact rational arithmetic
(python-flint); a principal submatrix that is exactly singular is analysed as a
polyhedron with an exact rational simplex (:func:`ncopt.solvers._exactcheck.
singular_piece`), which tells a single point from a continuum.  Every solution found
in floats is then verified -- with a rigorous float error bound
(:func:`ncopt.solvers._exactcheck.verified_piece`), else in rationals -- so every
reported solution is exact for the rational numbers the float input denotes.

References
----------
Ivanov (2003), section 1 (the 2^k matrices of the defining mapping) and
Proposition 1; K. G. Murty, *Linear Complementarity, Linear and Nonlinear
Programming* (1988), ch. 3 (complementary cones, principal pivoting).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._common import validate as iv
from .._common.deadline import Deadline, TimeLimitReached
from ..errors import ProblemError
from ..lcp.data import LCP
from ._backend import BackendResult, FoundSolution, Status
from ._bimatrix import Fallback, solve_bipartite
from ._exactcheck import (
    brute_force_exact,
    exact_lp_point,
    found_solution,
    scaling,
    singular_piece,
    verified_piece,
)
from ._structure import EqualColumns, bipartition, duplicate_columns

__all__ = ["enumerate_", "brute_force_exact", "MAX_K"]

#: Above this many pairs enumeration (2^k bases) refuses unless asked (``max_k=``) or
#: bounded (``time_limit=``).
MAX_K = 30
#: Index sets are int64 bit masks (and 2^63 bases are out of reach anyway).
_MASK_BITS = 62

_EPS = np.finfo(float).eps
#: A float decision must clear its error estimate by this factor to be trusted.
_SAFETY = 1e4
#: Above this condition number a basis solved from scratch is redone exactly.
_COND_EXACT = 1e12


@dataclass
class _Batch:
    """Nodes sharing the same largest index ``last`` (-1 for the root).

    ``F[l, :, b]`` is column ``last + 1 + l`` of node b's principal pivot tableau (the
    columns still to pivot on) and ``Q[:, b]`` its transformed load ``q~`` -- the
    basic solution: ``z_a = q~_a``, ``w_i = q~_i`` off ``a``.  The node index is the
    last, contiguous axis, so every operation is vectorised across nodes.
    """

    last: int
    F: np.ndarray  # (r, k, B)
    Q: np.ndarray  # (k, B)
    mag: np.ndarray  # (B,) largest |entry| of the tableau
    growth: np.ndarray  # (B,) element growth along the pivot path (>= 1)
    sign: np.ndarray  # (B,) sign of det M_aa
    sets: np.ndarray  # (B,) bit masks of the index sets

    def __len__(self) -> int:
        return self.Q.shape[1]

    def take(self, rows) -> _Batch:
        return _Batch(self.last, self.F[:, :, rows], self.Q[:, rows], self.mag[rows],
                      self.growth[rows],
                      self.sign[rows], self.sets[rows])


def _members(mask: int, k: int) -> list[int]:
    return [i for i in range(k) if (mask >> i) & 1]


class _Enumerator(EqualColumns):
    def __init__(self, lcp: LCP, budget: int, deadline: Deadline, progress):
        self.lcp = lcp
        self.sc = scaling(lcp)
        self.M = np.asarray(self.sc.M)  # scaled floats (see the module notes)
        self.q = np.asarray(self.sc.q)
        self.k = lcp.k
        self.budget = budget
        self.deadline = deadline
        self.progress = progress
        self.mag0 = max(float(np.max(np.abs(self.M))), float(np.max(np.abs(self.q))), 1e-300)
        self.float_solutions: list[tuple[int, int]] = []  # (mask, index)
        self.exact_solutions: dict[tuple, tuple[int, int, list]] = {}  # z -> (mask, index, w)
        self.continua: list[FoundSolution] = []
        self.singular: list[int] = []
        self.singular_seen: set[int] = set()
        #: pairs (i, j, bits) of equal columns of M: every set holding both is singular
        self.duplicates = duplicate_columns(lcp)
        #: with exactly one such pair (i, j), the tree never builds a set holding both:
        #: each is decided from the set without j, which the tree evaluates anyway
        self.merge = self.duplicates[0][:2] if len(self.duplicates) == 1 else None
        self.continuum = False
        self.stopped = False
        self.stats = {"nodes": 0, "exact_checks": 0, "direct_bases": 0, "singular_bases": 0,
                      "float_corrections": 0, "verified_in_floats": 0,
                      "singular_by_duplicates": 0}

    # -- error model -----------------------------------------------------------------
    def _tolerance(self, mag: np.ndarray, growth: np.ndarray) -> np.ndarray:
        return _SAFETY * _EPS * self.k * mag * growth

    # -- the walk --------------------------------------------------------------------
    def run(self) -> None:
        if not (np.isfinite(self.M).all() and np.isfinite(self.q).all()):
            # exact data beyond the float range (from a mapping): no float tree at all
            self._exact_walk()
            return
        root = _Batch(-1, self.M.T[:, :, None].copy(), self.q[:, None].copy(),
                      np.array([self.mag0]),
                      np.ones(1), np.ones(1, np.int8), np.zeros(1, np.int64))
        with np.errstate(all="ignore"):  # overflow and NaN are decided exactly
            self._descend([root])

    def _exact_walk(self) -> None:
        import itertools

        for size in range(self.k + 1):
            for a in itertools.combinations(range(self.k), size):
                self._tick(1)
                self._decide_exactly(sum(1 << i for i in a))

    def _tick(self, n: int) -> None:
        self.stats["nodes"] += n
        if self.progress is not None:
            self.progress.update(n)
        self.deadline.check()

    def _descend(self, frontier: list[_Batch]) -> None:
        for batch in frontier:
            self._evaluate(batch)
        for part in self._split(frontier):
            self.deadline.check()
            children = self._expand(part)
            if children:
                self._descend(children)

    def _split(self, frontier: list[_Batch]):
        """Parts of the frontier whose children fit in the memory budget."""
        k = self.k
        part, size = [], 0
        for batch in frontier:
            r = k - 1 - batch.last
            per_node = k * (r * (r + 1) // 2 + r)  # floats in all children of one node
            if per_node == 0:
                continue
            start = 0
            n = len(batch)
            while start < n:
                room = max(1, (self.budget - size) // per_node)
                stop = min(n, start + room)
                part.append(batch.take(slice(start, stop)) if (start, stop) != (0, n) else batch)
                size += (stop - start) * per_node
                start = stop
                if size >= self.budget:
                    yield part
                    part, size = [], 0
        if part:
            yield part

    def _evaluate(self, batch: _Batch) -> None:
        """Decide, for every node, whether its basic solution is feasible.

        Clearly positive: a float solution (verified at the end); clearly negative: none;
        anything else -- within the error estimate, or not finite -- exactly.
        """
        self._tick(len(batch))
        low = batch.Q.min(axis=0)
        tol = self._tolerance(batch.mag, batch.growth)
        feasible = low > tol
        infeasible = low < -tol
        for b in np.flatnonzero(feasible):
            self.float_solutions.append((int(batch.sets[b]), int(batch.sign[b])))
        for b in np.flatnonzero(~(feasible | infeasible)):
            self._decide_exactly(int(batch.sets[b]))
        if self.merge is not None:
            self._decide_merged(batch, tol)

    def _expand(self, part: list[_Batch]) -> list[_Batch]:
        """One principal pivot per (node, next index): the next level, grouped by index.

        Pivoting the tableau T on its entry (p, p):
        ``T' = T - (T[:, p] + e_p) T[p, :] / T[p, p]``, so row p becomes
        ``-T[p, :] / T[p, p]``, and q~ is updated by the same formula.  Children with
        the same new last index are written straight into one preallocated array.
        """
        k = self.k
        plans = []  # (batch, c, p, rows-or-None)
        counts: dict[int, int] = {}
        direct: list[int] = []
        for batch in part:
            r = batch.F.shape[0]
            if r == 0:
                continue
            tol = self._tolerance(batch.mag, batch.growth)
            cs = np.arange(r)
            pivots = batch.F[cs, batch.last + 1 + cs, :]  # (r, B)
            ok = np.abs(pivots) > tol[None, :]
            for c in range(r):
                p = batch.last + 1 + c
                good = ok[c]
                if self.merge is not None and p == self.merge[1]:
                    # a set with both equal columns: decided from its set without j
                    good = good & ((batch.sets >> self.merge[0]) & 1 == 0)
                    skip = (batch.sets >> self.merge[0]) & 1 == 1
                    if skip.any():
                        good_or_skip = good | skip
                        if not good_or_skip.all():
                            direct.extend(int(m) | (1 << p) for m in batch.sets[~good_or_skip])
                        n_good = int(good.sum())
                        if n_good:
                            plans.append((batch, c, p, None if n_good == len(batch) else good))
                            counts[p] = counts.get(p, 0) + n_good
                        continue
                n_good = int(good.sum())
                if n_good < len(batch):
                    direct.extend(int(m) | (1 << p) for m in batch.sets[~good])
                if n_good:
                    plans.append((batch, c, p, None if n_good == len(batch) else good))
                    counts[p] = counts.get(p, 0) + n_good
        out = {p: _Batch(p, np.empty((k - 1 - p, k, n)), np.empty((k, n)), np.empty(n),
                         np.empty(n), np.empty(n, np.int8), np.empty(n, np.int64))
               for p, n in counts.items()}
        filled = dict.fromkeys(counts, 0)
        for batch, c, p, rows in plans:
            src = batch if rows is None else batch.take(rows)
            F = src.F
            n = len(src)
            dst = out[p]
            at = slice(filled[p], filled[p] + n)
            filled[p] += n
            piv = F[c, p]
            col = F[c].copy()
            col[p] += 1.0
            row = F[c + 1:, p] / piv
            rowq = src.Q[p] / piv
            block = dst.F[:, :, at]
            np.multiply(row[:, None, :], col[None, :, :], out=block)
            np.subtract(F[c + 1:], block, out=block)
            qnew = dst.Q[:, at]
            np.multiply(rowq[None, :], col, out=qnew)
            np.subtract(src.Q, qnew, out=qnew)
            # Element growth along the path: the size of this update (|col| |row|) and
            # of the new load.  Every entry is the pivot row or column of some later
            # step, where it is measured, so the whole tableau need not be scanned.
            a = np.maximum(col.max(axis=0), -col.min(axis=0))
            b = np.abs(rowq)
            if row.shape[0]:
                b = np.maximum(b, np.maximum(row.max(axis=0), -row.min(axis=0)))
            mag = np.maximum(src.mag, a * b)
            dst.mag[at] = mag
            dst.growth[at] = np.maximum(src.growth, mag / self.mag0)
            dst.sign[at] = src.sign * np.sign(piv).astype(np.int8)
            dst.sets[at] = src.sets | np.int64(1 << p)
        result = [out[p] for p in sorted(out)]
        if direct:
            result.extend(self._direct(direct))
        return result

    # -- bases solved from scratch ----------------------------------------------------
    def _direct(self, masks: list[int]) -> list[_Batch]:
        """Tableaux of nodes that cannot be reached by a trustworthy pivot."""
        k, M, q = self.k, self.M, self.q
        out: list[_Batch] = []
        for mask in masks:
            self.deadline.check()
            self.stats["direct_bases"] += 1
            a = _members(mask, k)
            last = a[-1]
            F = list(range(last + 1, k))
            if self._duplicate_pair(mask) is not None:
                # two equal columns: singular, and so is every set below it
                self._tick(1)
                self._singular(mask)
                out.extend(self._direct(self._children(mask, F)) if F else [])
                continue
            rhs_cols = np.concatenate([M[:, F], q[:, None]], axis=1)
            Maa = M[np.ix_(a, a)]
            cond = np.linalg.cond(Maa) if np.all(np.isfinite(Maa)) else np.inf
            T = None
            if np.isfinite(cond) and cond < _COND_EXACT:
                X = np.linalg.solve(Maa, rhs_cols[a])
                T = rhs_cols - M[:, a] @ X
                T[a] = -X
                sign = int(np.sign(np.linalg.det(Maa)))
                growth = max(1.0, cond)
            if T is None or not np.isfinite(T).all():
                exact = self._exact_tableau(a, F)
                if exact is None:
                    self._tick(1)  # decided here, never evaluated as a batch
                    self._singular(mask)
                    out.extend(self._direct(self._children(mask, F)) if F else [])
                    continue
                T, sign = exact
                growth = 1.0
            mag = float(np.max(np.abs(T)))
            out.append(_Batch(last, T[:, :-1].T[:, :, None].copy(), T[:, -1:].copy(),
                              np.array([mag]), np.array([growth]),
                              np.array([sign], np.int8), np.array([mask], np.int64)))
        return out

    def _exact_tableau(self, a: list[int], F: list[int]):
        """Pivot tableau columns F and q~ for support a, exact and then rounded in the
        scaled variables (see :class:`_exactcheck.Scaling`), or None if M_aa is singular.

        A scaled variable is ``2^s v`` with ``s = t - c_j`` for ``z_j``, ``r_i + t`` for
        ``w_i``; a tableau entry (basic b, nonbasic n) scales by ``2^(s_b - s_n)``.
        """
        import flint

        from ..lcp.exact import to_float

        em, eq = self.lcp.exact
        Maa = em.sub(a, a)
        det = Maa.det()
        if det == 0:
            return None
        k = self.k
        rhs_full = flint.fmpq_mat(k, len(F) + 1,
                                  [v for i in range(k) for v in
                                   ([em.entries[i][j] for j in F] + [eq[i]])])
        X = Maa.solve(flint.fmpq_mat(len(a), len(F) + 1,
                                     [rhs_full[i, j] for i in a for j in range(len(F) + 1)]))
        Mka = em.sub(range(k), a)
        T = rhs_full - Mka * X
        for t, i in enumerate(a):
            for j in range(len(F) + 1):
                T[i, j] = -X[t, j]
        sc = self.sc
        inside = set(a)
        s_basic = [int(sc.t - sc.c[i]) if i in inside else int(sc.r[i] + sc.t) for i in range(k)]
        s_cols = [int(sc.t - sc.c[j]) for j in F] + [0]

        def scaled(v, e):
            return to_float(v * flint.fmpq(2) ** e) if e >= 0 else to_float(
                v / flint.fmpq(2) ** (-e))

        Tf = np.array([[scaled(T[i, j], s_basic[i] - s_cols[j]) for j in range(len(F) + 1)]
                       for i in range(k)])
        return Tf, (1 if det > 0 else -1)

    # -- exact decisions -------------------------------------------------------------
    def _decide_exactly(self, mask: int) -> None:
        from ..lcp.exact import complementary_solution

        self.deadline.check()
        self.stats["exact_checks"] += 1
        em, eq = self.lcp.exact
        a = _members(mask, self.k)
        res = complementary_solution(em, eq, a)
        if res is None:
            self._singular(mask)
            return
        z, w = res
        if all(v >= 0 for v in z) and all(v >= 0 for v in w):
            self._record_exact(mask, z, w, sign=1 if em.minor(a) > 0 else -1)

    def _record_exact(self, mask: int, z: list, w: list, sign: int) -> None:
        key = tuple(z)
        if key not in self.exact_solutions:
            self.exact_solutions[key] = (mask, sign, w)

    def _singular(self, mask: int) -> None:
        """M_aa is exactly singular: the solutions with that pattern form a polyhedron."""
        if mask in self.singular_seen:
            return
        self.singular_seen.add(mask)
        self.singular.append(mask)
        self.stats["singular_bases"] += 1
        a = _members(mask, self.k)
        pair = self._duplicate_pair(mask)
        if pair is not None:
            # Columns i and j of M are equal, so z_i, z_j enter only as z_i + z_j: the
            # solutions with pattern a are those of a - {j} with w_j = 0 (z_i split).
            # A nonsingular a - {j} carries at most one point; with w_j clearly nonzero
            # or an entry clearly negative (the tree's error model), a carries nothing.
            if self._merged_is_empty([i for i in a if i != pair[1]], pair[1], _COND_EXACT):
                self.stats["singular_by_duplicates"] += 1
                return
        piece = singular_piece(self.lcp, a, deadline=self.deadline)
        if piece == "continuum":
            # one exact vertex of the polyhedron, for physical post-processing
            self.continuum = True
            em, eq = self.lcp.exact
            z = exact_lp_point(em, eq, a, homogeneous=False, deadline=self.deadline)
            self.continua.append(_continuum_vertex(self.lcp, z, a))
        elif piece is not None:
            z, w = piece
            self._record_exact(mask, z, w, sign=0)

    # -- the answer ------------------------------------------------------------------
    def result(self) -> BackendResult:
        from ..lcp.exact import complementary_solution

        found: list[FoundSolution] = []
        degenerate = bool(self.singular) or self.stats["singular_by_duplicates"] > 0
        # Float-decided solutions are strictly complementary, hence distinct from each
        # other and from the exact ones; each is verified (in floats with a rigorous
        # bound, else exactly), and the exact verdict wins should the float one have
        # been wrong.
        for mask, sign in self.float_solutions:
            a = _members(mask, self.k)
            piece = verified_piece(self.lcp, a)
            if piece is not None and piece.kind == "point":
                self.stats["verified_in_floats"] += 1
                found.append(found_solution(piece))
                continue
            em, eq = self.lcp.exact
            res = complementary_solution(em, eq, a)
            if res is None or not (all(v >= 0 for v in res[0]) and all(v >= 0 for v in res[1])):
                self.stats["float_corrections"] += 1  # pragma: no cover - error model failed
                continue
            found.append(_found(res[0], res[1], sign, degenerate=False, pattern=a))
        for z, (mask, sign, w) in self.exact_solutions.items():
            deg = any(zi == 0 and wi == 0 for zi, wi in zip(z, w, strict=True))
            degenerate |= deg
            found.append(_found(list(z), w, sign, degenerate=deg, pattern=_members(mask, self.k)))
        # a continuum's vertex represents the point solutions equal to it, and one
        # vertex reached from several singular patterns is listed once (every such
        # pattern stays in info["continuum_patterns"])
        continua: dict[tuple, FoundSolution] = {}
        for f in self.continua:
            continua.setdefault(tuple(f.exact_z), f)
        found = [f for f in found if tuple(f.exact_z) not in continua]
        found.sort(key=lambda s: tuple(s.z))
        found.extend(sorted(continua.values(), key=lambda s: tuple(s.z)))
        status = Status.of(bool(found), stopped=self.stopped, continuum=self.continuum)
        info = dict(self.stats)
        info["singular_sets"] = tuple(tuple(_members(m, self.k)) for m in self.singular)
        info["continuum_patterns"] = tuple(f.pattern for f in self.continua)
        if self.stopped:
            info["message"] = (f"time_limit reached after {self.stats['nodes']} of "
                               f"2^{self.k} bases; the list may be partial")
        return BackendResult(status=status, solutions=tuple(found), complete=not self.stopped,
                             degenerate=degenerate or self.continuum, continuum=self.continuum,
                             info=info)


def _continuum_vertex(lcp, z: list, a: list[int]) -> FoundSolution:
    from ..lcp.exact import exact_w
    from ._exactcheck import Piece

    em, eq = lcp.exact
    return found_solution(Piece("continuum", tuple(z), tuple(exact_w(em, eq, z, a)), 0,
                                tuple(a)))


def _found(z_exact: list, w_exact: list, sign: int, degenerate: bool,
           pattern) -> FoundSolution:
    from ..lcp.exact import fractions_to_float, to_fraction

    fz = tuple(to_fraction(v) for v in z_exact)
    return FoundSolution(z=fractions_to_float(fz), exact_z=fz, index=sign,
                         degenerate=degenerate, pattern=tuple(pattern),
                         exact_w=tuple(to_fraction(v) for v in w_exact))


def enumerate_(lcp: LCP, *, time_limit: float | None = None,
               memory_budget: int = 1 << 22, max_k: int = MAX_K,
               progress: bool | None = None, bipartite: bool = True) -> BackendResult:
    """Every solution of ``w = M z + q``, with a proof that none was missed.

    Parameters
    ----------
    lcp : LCP
        The problem.
    time_limit : float, optional
        Seconds, checked in every loop, recursion and exact fallback; when reached the
        result has status ``LIMIT_REACHED`` and ``complete=False``.
    memory_budget : int, optional
        Largest number of floats held for one tree level before it is split (a positive
        integer; default 4 Mi floats, 32 MiB).
    max_k : int, optional
        Enumeration visits 2^k bases: above ``max_k`` pairs (default 30) it refuses
        unless a ``time_limit`` bounds it.  Raise it to enumerate larger problems anyway
        (at most 62).
    progress : bool, optional
        A progress bar (tqdm, on stderr) over the 2^k bases; None (default): shown when
        the enumeration will take more than about a second and stderr is a terminal.
    bipartite : bool, optional
        On a bipartite LCP (``M_RR = 0``, ``M_CC = 0``, e.g. a bimatrix game: most
        principal submatrices singular) decide every pattern from the vertices of its
        two polyhedra (:mod:`._bimatrix`; default True; ``info["structure"]`` says so)
        instead of basis by basis.  Any size up to 62 pairs, since the cost follows the
        vertices, not 2^k.

    Returns
    -------
    BackendResult
        ``complete=True`` unless stopped by the time limit; ``continuum=True`` when
        some singular principal submatrix carries infinitely many solutions (each such
        piece reported by one exact vertex, ``piece="continuum"``; :func:`ncopt.solve`
        then describes the whole set, ``Solutions.pieces``).

    Raises
    ------
    ProblemError
        ``k > max_k`` without a time limit, or a bad option.

    Notes
    -----
    Cost O(2^k k r) floating-point work (r the columns left to pivot on), plus exact
    work for borderline and singular bases only; on a bipartite LCP, about k^3 per
    vertex of its two polyhedra.  The extreme solutions of a bipartite LCP are all
    listed (an extreme solution on a continuum with ``piece="continuum"``); elsewhere
    one exact vertex stands for each singular pattern carrying a continuum.
    """
    budget = iv.integer("memory_budget", memory_budget, minimum=1)
    max_k = iv.integer("max_k", max_k, minimum=1, maximum=_MASK_BITS)
    if progress is not None:
        progress = iv.flag("progress", progress)
    k = lcp.k
    deadline = Deadline(time_limit)
    split = bipartition(lcp) if iv.flag("bipartite", bipartite) else None
    fallback = None
    if split is not None:
        try:
            return solve_bipartite(lcp, split, deadline)
        except Fallback as exc:  # no start vertex, or an exact check caught the float walk
            fallback = str(exc)
    if k > _MASK_BITS:
        raise ProblemError(f"enumeration needs k <= {_MASK_BITS} pairs, got k = {k}; use "
                           "method='milp' for larger problems")
    if k > max_k and time_limit is None:
        raise ProblemError(f"enumeration of k = {k} pairs visits 2^{k} bases (more than "
                           f"max_k = {max_k} pairs); use method='milp' (a complete search "
                           "that scales), pass time_limit= for a partial enumeration, or "
                           f"max_k={k} to enumerate anyway")
    bar = _progress_bar(k, progress)
    e = _Enumerator(lcp, budget=budget, deadline=deadline, progress=bar)
    try:
        e.run()
    except TimeLimitReached:
        e.stopped = True
    finally:
        if bar is not None:
            bar.close()
    res = e.result()
    if fallback is not None:
        res.info["bipartite_fallback"] = fallback
    return res


#: Seconds per basis, roughly (k = 20 takes about a second on one core).
_SECONDS_PER_NODE = 1e-6


def _progress_bar(k: int, progress: bool | None):
    """A tqdm bar over the 2^k bases, or None (see :func:`enumerate_`'s ``progress``)."""
    if progress is False or (progress is None and (2 ** k) * _SECONDS_PER_NODE < 1.0):
        return None
    from tqdm.auto import tqdm

    return tqdm(total=2 ** k, desc=f"enumerate k={k}", unit="basis", unit_scale=True,
                leave=False, disable=None if progress is None else False)
