"""The exhaustive test: recursive Schur complements (Tsatsomeros and Li), vectorised.

A is P iff ``a11 > 0`` and both ``A[1:, 1:]`` and ``A[1:, 1:] - A[1:, 0] A[0, 1:] / a11``
are P.  Along the binary tree of index sets every node checks one pivot, the ratio
``det A[b, b] / det A[g, g]`` of the principal minors of its set ``b`` and of
``g = b`` without its largest index, so all ``2^k - 1`` minors are decided with
``sum_d 2^d (k - d)^2 = O(2^k)`` flops, stopping at the first non-positive pivot.
Nodes are processed in numpy batches with the node index on the last (contiguous)
axis: breadth first while a level is small, then depth first over chunks, the
"exclude" child being a view (no copy) -- memory stays bounded at any k.  Each node
carries a rigorous radius bounding the error of all its entries (midpoint-radius
interval arithmetic with rounding-error terms); a doubtful pivot is decided in
python-flint ``arb`` balls and, if a ball contains zero, in exact rationals.

References
----------
M. Tsatsomeros and L. Li, "A recursive test for P-matrices", BIT 40 (2000) 410-414.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..._common.deadline import Deadline, TimeLimitReached
from ...errors import ProblemError
from ...lcp.exact import binary_exponent, fmpq_of, to_float

__all__ = ["SchurTree", "Outcome", "members", "minimal_failing_set", "progress_bar"]

_U = 2.0 ** -53  # unit roundoff of float64
#: Inflation of every computed radius, covering the rounding of the bound itself.
_INFLATE = 1.0 + 64 * _U
#: Absolute floor added to radii (covers underflow in the bound's products).
_TINY = 2.0 ** -900
#: Ball-arithmetic precisions (bits) tried before exact rationals.
_ARB_PRECISIONS = (128, 512)
#: Largest failing index set shrunk to a minimal one (breadth-first test on it).
MINIMIZE_K = 22
#: Blocks of at least this many pairs show a progress bar by default (about a second).
PROGRESS_K = 24


class _Found(Exception):
    def __init__(self, mask: int):
        self.mask = mask


@dataclass
class Outcome:
    status: str  # "p", "fail", "time"
    failing: list[int] = field(default_factory=list)  # bit masks
    stats: dict = field(default_factory=dict)
    minimal: bool = False


def progress_bar(n: int, show: bool | None, what: str):
    """A tqdm bar over the ``2^n - 1`` nodes of an exhaustive test (None when hidden:
    ``show`` None means "when the test takes about a second or more")."""
    if not (show if show is not None else n >= PROGRESS_K):
        return None
    from tqdm.auto import tqdm

    return tqdm(total=2 ** n - 1, desc=what, unit="minor", unit_scale=True, leave=False)


class SchurTree:
    """The Tsatsomeros-Li tree over an exact rational matrix.

    A node at depth d is an index set g of {0..d-1} (the pivoted indices) and holds
    the float midpoint ``S`` of the Schur complement of ``A[g, g]`` in
    ``A[g + R, g + R]``, ``R = {d..k-1}``, with a radius ``rho`` bounding the error of
    every entry and ``mu`` bounding every ``|S_ij|``.  Its pivot ``S_00`` is
    ``det A[g + d] / det A[g]``.  Arrays are ``(m, m, N)``: node index last.

    Radius of the pivoted child ``S' = S[1:, 1:] - c d^T / p`` (c, d the pivot
    column and row, ``C = max|c|``, ``D = max|d|``): with ``|p| > rho``,

        rho' = rho + (C rho + rho (D + rho)) / (|p| - rho) + (C D / |p|) rho / (|p| - rho)
               + 3 u (mu + C D / |p|),

    the first terms bounding the propagated error, the last the rounding of the
    update; it is then inflated to cover the rounding of its own computation.  A
    pivot with ``|p| <= rho`` is doubtful: the node is recomputed in ball arithmetic
    (exact rationals if the ball still contains zero), which also resets its radius.
    """

    def __init__(self, rows, *, deadline: Deadline | None = None, mode: str = "hybrid",
                 chunk: int = 1 << 13, budget: int = 1 << 22, bar=None):
        import flint

        k = len(rows)
        if k > 62:
            raise ProblemError("the exhaustive test supports at most 62 pairs")
        self.k = k
        self.deadline = deadline if deadline is not None else Deadline(None)
        self.mode = mode
        self.chunk = chunk
        self.budget = budget
        self.bar = bar
        rows = [[fmpq_of(v) for v in row] for row in rows]
        # Scale row i by a power of two (exact) so that its diagonal lies in [1, 2):
        # the pivots are then O(1) and the node-wide radius meaningful, at any scale.
        for i in range(k):
            a = rows[i][i]
            if a > 0:
                e = binary_exponent(a)
                f = flint.fmpq(1, 2 ** e) if e >= 0 else flint.fmpq(2 ** -e)
                rows[i] = [v * f for v in rows[i]]
        self.rows = rows
        self.S0 = np.array([[to_float(v) for v in r] for r in rows]).reshape(k, k)
        if np.isfinite(self.S0).all():
            err = max((abs(fmpq_of(float(self.S0[i, j])) - rows[i][j])
                       for i in range(k) for j in range(k)), default=0)
            self.rho0 = to_float(err) * (1 + 4 * _U) + (_TINY if err != 0 else 0.0)
        else:  # entries far beyond their diagonal: every pivot is decided in balls
            self.rho0 = np.inf
        self.stats = {"nodes": 0, "doubtful": 0, "ball_decided": 0, "exact_decided": 0}

    # -- exact recomputation of one node ------------------------------------------------
    def _node_exact(self, mask: int, depth: int):
        """Float midpoint, radius and |.| bound of node (mask, depth), and the exact
        sign of its pivot, from ball arithmetic or, failing that, exact rationals."""
        import flint

        k = self.k
        g = [i for i in range(depth) if (mask >> i) & 1]
        R = list(range(depth, k))
        rows = self.rows
        D = _sub(rows, R, R)
        if g:
            A, B, C = _sub(rows, g, g), _sub(rows, g, R), _sub(rows, R, g)
            old = flint.ctx.prec
            try:
                for prec in _ARB_PRECISIONS:
                    flint.ctx.prec = prec
                    try:
                        T = flint.arb_mat(D) - flint.arb_mat(C) * flint.arb_mat(A).solve(
                            flint.arb_mat(B))
                    except ZeroDivisionError:
                        continue
                    p = T[0, 0]
                    if p > 0 or p < 0:
                        self.stats["ball_decided"] += 1
                        mids = np.array([[float(T[i, j].mid()) for j in range(len(R))]
                                         for i in range(len(R))]).reshape(len(R), len(R))
                        rad = max(float(T[i, j].rad()) for i in range(len(R))
                                  for j in range(len(R)))
                        mu = float(np.abs(mids).max())
                        rho = (rad + _U * mu) * _INFLATE + _TINY
                        return (1 if p > 0 else -1), mids, rho, mu
            finally:
                flint.ctx.prec = old
            T = D - C * A.solve(B)
        else:
            T = D
        self.stats["exact_decided"] += 1
        n = len(R)
        mids = np.array([[to_float(T[i, j]) for j in range(n)]
                         for i in range(n)]).reshape(n, n)
        mu = float(np.abs(mids).max())
        rho = _U * mu * _INFLATE + (_TINY if mu else 0.0)
        p = T[0, 0]
        return (1 if p > 0 else (-1 if p < 0 else 0)), mids, rho, mu

    # -- one level ----------------------------------------------------------------------
    def _pivots(self, S, rho, mu, sets, depth, collect: bool):
        """Decide every node's pivot.  Returns the (possibly refreshed) node data, the
        nodes whose pivoted child must be recomputed exactly, and -- with ``collect`` --
        every failing mask of the level (else the first failure raises _Found)."""
        self.stats["nodes"] += S.shape[2]
        if self.bar is not None:
            self.bar.update(S.shape[2])
        p = S[0, 0]
        pos = p > rho
        if pos.all():
            return S, rho, mu, [], []
        neg = p < -rho
        zero = (p == 0) & (rho == 0)
        bit = np.int64(1) << np.int64(depth)
        failing = [int(m) for m in (sets[neg | zero] | bit)]
        doubt = np.flatnonzero(~(pos | neg | zero))
        exact_child = []
        if failing and not collect:
            raise _Found(failing[0])
        if doubt.size:
            S, rho, mu = S.copy(), rho.copy(), mu.copy()  # never write into a parent's view
            for i in doubt:
                self.stats["doubtful"] += 1
                sign, mids, r, m = self._node_exact(int(sets[i]), depth)
                S[:, :, i] = mids
                rho[i], mu[i] = r, m
                if sign <= 0:
                    if not collect:
                        raise _Found(int(sets[i] | bit))
                    failing.append(int(sets[i] | bit))
                elif not mids[0, 0] > r:
                    exact_child.append(int(i))
        return S, rho, mu, exact_child, failing

    def _pivoted(self, S, rho, mu, sets, depth, exact_child):
        """The children that include index ``depth``: one rank-1 update per node."""
        p = S[0, 0]
        c = S[1:, 0]
        d = S[0, 1:]
        with np.errstate(all="ignore"):
            out = c[:, None, :] * (d / p)[None, :, :]
            np.subtract(S[1:, 1:], out, out=out)
            ap = np.abs(p)
            C = np.abs(c).max(axis=0)
            D = np.abs(d).max(axis=0)
            den = ap - rho
            cd = C * D / ap
            rho2 = (rho + (C * rho + rho * (D + rho)) / den + cd * rho / den
                    + 3 * _U * (mu + cd)) * _INFLATE + _TINY
            mu2 = (mu + cd) * (1 + 4 * _U)
        sets2 = sets | (np.int64(1) << np.int64(depth))
        for i in exact_child:
            _, mids, r, m = self._node_exact(int(sets2[i]), depth + 1)
            out[:, :, i] = mids
            rho2[i], mu2[i] = r, m
        return out, rho2, mu2, sets2

    # -- the walk -----------------------------------------------------------------------
    def _check_time(self):
        self.deadline.check()

    def run(self) -> Outcome:
        try:
            return self._run()
        finally:
            if self.bar is not None:
                self.bar.close()

    def _run(self) -> Outcome:
        S = self.S0[:, :, None].copy()
        rho = np.array([self.rho0])
        mu = np.array([float(np.abs(self.S0).max())])
        sets = np.zeros(1, np.int64)
        depth = 0
        try:
            # Breadth first while levels are small: failures found here are minimal.
            while True:
                self._check_time()
                S, rho, mu, exact_child, failing = self._pivots(S, rho, mu, sets, depth,
                                                                collect=True)
                if failing:
                    return Outcome("fail", failing, self.stats, minimal=True)
                m, _, n = S.shape
                if m == 1:
                    return Outcome("p", [], self.stats)
                grow = self.mode == "bfs" or (
                    n < self.chunk and 2 * n * (m - 1) ** 2 <= self.budget)
                if not grow:
                    break
                inc, r2, m2, s2 = self._pivoted(S, rho, mu, sets, depth, exact_child)
                S = np.concatenate([S[1:, 1:], inc], axis=2)
                rho = np.concatenate([rho, r2])
                mu = np.concatenate([mu, m2])
                sets = np.concatenate([sets, s2])
                depth += 1
            # Then depth first, chunk by chunk; the excluding child is a view.
            n = S.shape[2]
            todo = set(exact_child)
            for s in range(0, n, self.chunk):
                part = slice(s, min(n, s + self.chunk))
                ex = [i - s for i in range(part.start, part.stop) if i in todo]
                self._descend(S[:, :, part], rho[part], mu[part], sets[part], depth, ex)
        except _Found as found:
            return Outcome("fail", [found.mask], self.stats, minimal=False)
        except TimeLimitReached:
            return Outcome("time", [], self.stats)
        return Outcome("p", [], self.stats)

    def _descend(self, S, rho, mu, sets, depth, exact_child):
        """Visit both children of already-decided nodes."""
        if S.shape[0] == 1:
            return
        self._visit(S[1:, 1:], rho, mu, sets, depth + 1)
        inc, r2, m2, s2 = self._pivoted(S, rho, mu, sets, depth, exact_child)
        self._visit(inc, r2, m2, s2, depth + 1)

    def _visit(self, S, rho, mu, sets, depth):
        self._check_time()
        S, rho, mu, exact_child, _ = self._pivots(S, rho, mu, sets, depth, collect=False)
        self._descend(S, rho, mu, sets, depth, exact_child)


def _sub(rows, I, J):
    import flint

    return flint.fmpq_mat(len(I), len(J), [rows[i][j] for i in I for j in J])


def members(mask: int, k: int) -> tuple[int, ...]:
    """The 0-based indices of a bit mask."""
    return tuple(i for i in range(k) if (mask >> i) & 1)


def minimal_failing_set(rows, index_set, deadline: Deadline | None = None
                        ) -> tuple[tuple[int, ...], bool]:
    """Shrink a failing index set to one whose proper principal submatrices are all P.

    The breadth-first tree on ``rows[a, a]`` meets sets in order of their largest
    index; at the first level with a failure, a failing set of least cardinality has
    every proper subset either at an earlier level or smaller at this one -- all
    positive.  Skipped (returns the set unchanged, False) above ``MINIMIZE_K`` or
    when the deadline passes first.
    """
    a = list(index_set)
    if len(a) > MINIMIZE_K:
        return tuple(a), False
    out = SchurTree([[rows[i][j] for j in a] for i in a], deadline=deadline,
                    mode="bfs").run()
    if out.status == "time":
        return tuple(a), False
    if out.status != "fail":  # pragma: no cover - the set was shown to fail
        raise ArithmeticError("failing set does not fail on re-examination")
    best = min(out.failing, key=lambda m: (bin(m).count("1"), m))
    return tuple(a[i] for i in members(best, len(a))), True


