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

Below the breadth-first levels, large trees run the same design compiled
(:mod:`~ncopt.analysis.certificates._schur_kernels`: numba, batches of ``NB`` nodes walked depth
first in the L2 cache, the GIL released) on every core, one batch of roots per task;
what floats do not settle there comes back here and is decided as above.

References
----------
M. Tsatsomeros and L. Li, "A recursive test for P-matrices", BIT 40 (2000) 410-414.
"""

from __future__ import annotations

import os
import sys
import threading
from dataclasses import dataclass, field

import numpy as np

from ..._common import validate as iv
from ..._common.deadline import Deadline, TimeLimitReached
from ...errors import OptionError
from ...lcp.exact import binary_exponent, fmpq_of, to_float

__all__ = ["SchurTree", "Outcome", "members", "minimal_failing_set", "progress_bar",
           "load_compiled"]

_U = 2.0 ** -53  # unit roundoff of float64
#: Inflation of every computed radius, covering the rounding of the bound itself.
_INFLATE = 1.0 + 64 * _U
#: Absolute floor added to radii (covers underflow in the bound's products).
_TINY = 2.0 ** -900
_SUB = 2.0 ** -1074  # the smallest subnormal
#: Ball-arithmetic precisions (bits) tried before exact rationals.
_ARB_PRECISIONS = (128, 512)
#: Largest failing index set shrunk to a minimal one (breadth-first test on it).
MINIMIZE_K = 22
#: Blocks of at least this many pairs show a progress bar by default (about a second).
PROGRESS_K = 28
#: From this many pairs the depth-first part runs compiled (numba: importing it and
#: loading the cached kernel costs about a second per process, the numpy walk 0.3 s at
#: k = 22 and 1 s at k = 24); from ``COMPILED_LOADED_K`` once the kernel is loaded.
COMPILED_K = 23
COMPILED_LOADED_K = 16
#: Roots (nodes of the last breadth-first level) per compiled batch: the batch's
#: buffers, ``NB sum_m m^2`` doubles, stay in the L2 cache.
NB = 256
#: Nodes a compiled walk decides between two looks at the clock and the progress bar
#: (a few milliseconds).
WALK_BUDGET = 1 << 22
_KERNELS = __name__.rpartition(".")[0] + "._schur_kernels"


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
    update; it is then inflated to cover the rounding of its own computation (and
    each numerator gets ``2^-1074``, the most an underflow in it can lose, before the
    division).  A pivot with ``|p| <= rho`` is doubtful: the node is recomputed in ball
    arithmetic (exact rationals if the ball still contains zero), which also resets
    its radius.

    ``engine``: "numpy" (this class's walk), "compiled" (the depth-first part by
    :mod:`~ncopt.analysis.certificates._schur_kernels` on ``threads`` threads, ``batch`` roots per
    task; what it leaves open is decided here) or "auto" (compiled from
    :data:`COMPILED_K` pairs, or :data:`COMPILED_LOADED_K` once loaded).  The first
    compiled run on a machine compiles the kernel (about 10 s, which a time limit
    cannot interrupt); later processes load it from numba's cache in under a second.
    """

    def __init__(self, rows, *, deadline: Deadline | None = None, mode: str = "hybrid",
                 chunk: int = 1 << 13, budget: int = 1 << 22, bar=None,
                 engine: str = "auto", threads: int | None = None, batch: int = NB):
        import flint

        k = len(rows)
        if k > 62:  # the walk's subsets are bit masks of a 64-bit integer
            raise OptionError(f"method='exhaustive' decides at most 62 pairs (2^62 principal "
                              f"minors), got k = {k}; use method='auto' or 'diagonal_lmi'")
        self.k = k
        self.deadline = deadline if deadline is not None else Deadline(None)
        self.mode = mode
        self.chunk = chunk
        self.budget = budget
        self.bar = bar
        iv.choice("engine", engine, ("auto", "numpy", "compiled"))
        if engine == "auto":
            engine = "compiled" if k >= COMPILED_K or (
                k >= COMPILED_LOADED_K and _KERNELS in sys.modules) else "numpy"
        self.engine = engine
        self.threads = threads if threads is not None else _cores()
        self.batch = batch
        self.lock = threading.Lock()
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
    def node_exact(self, mask: int, depth: int):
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
                sign, mids, r, m = self.node_exact(int(sets[i]), depth)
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
            # (D / ap first: an underflow in it costs at most C 2^-1075 <= u mu / 2^1000;
            # the numerators' underflows, 2^-1074 at most, are added before dividing)
            cd = C * (D / ap)
            rho2 = (rho + (C * rho + rho * (D + rho) + _SUB) / den + (cd * rho + _SUB) / den
                    + 3 * _U * (mu + cd)) * _INFLATE + _TINY
            mu2 = (mu + cd) * (1 + 4 * _U)
        sets2 = sets | (np.int64(1) << np.int64(depth))
        for i in exact_child:
            _, mids, r, m = self.node_exact(int(sets2[i]), depth + 1)
            out[:, :, i] = mids
            rho2[i], mu2[i] = r, m
        return out, rho2, mu2, sets2

    # -- the walk -----------------------------------------------------------------------
    def check_time(self):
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
                self.check_time()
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
            if self.engine == "compiled":
                # (the compiled walk finds the pivoted children to recompute itself)
                _CompiledWalk(self, S, rho, mu, sets, depth).run()
                return Outcome("p", [], self.stats)
            # Then depth first, chunk by chunk; the excluding child is a view.
            n = S.shape[2]
            todo = set(exact_child)
            for s in range(0, n, self.chunk):
                part = slice(s, min(n, s + self.chunk))
                ex = [i - s for i in range(part.start, part.stop) if i in todo]
                self.descend(S[:, :, part], rho[part], mu[part], sets[part], depth, ex)
        except _Found as found:
            return Outcome("fail", [found.mask], self.stats, minimal=False)
        except TimeLimitReached:
            return Outcome("time", [], self.stats)
        return Outcome("p", [], self.stats)

    def descend(self, S, rho, mu, sets, depth, exact_child):
        """Visit both children of already-decided nodes."""
        if S.shape[0] == 1:
            return
        self._visit(S[1:, 1:], rho, mu, sets, depth + 1)
        inc, r2, m2, s2 = self._pivoted(S, rho, mu, sets, depth, exact_child)
        self._visit(inc, r2, m2, s2, depth + 1)

    def _visit(self, S, rho, mu, sets, depth):
        self.check_time()
        S, rho, mu, exact_child, _ = self._pivots(S, rho, mu, sets, depth, collect=False)
        self.descend(S, rho, mu, sets, depth, exact_child)


def load_compiled() -> tuple[float, bool]:
    """Import the compiled walk and load it (numba; compiled on the first use on a
    machine, then read from numba's on-disk cache).  Returns the seconds it took and
    whether it had to be compiled; a no-op once loaded."""
    import time

    t0 = time.perf_counter()
    from ._schur_kernels import walk

    if walk.signatures:
        return 0.0, False
    SchurTree([[2, 1, 0], [0, 2, 1], [1, 0, 2]], engine="compiled", chunk=1).run()
    return time.perf_counter() - t0, bool(walk.stats.cache_misses)


def _cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


class _CompiledWalk:
    """The depth-first part of a :class:`SchurTree` walk, compiled, on ``tree.threads``
    threads: each takes a batch of the roots ``S[:, :, i]`` (depth ``depth``, pivots
    decided) and walks it with :func:`~ncopt.analysis.certificates._schur_kernels.walk`, deciding
    here, under the tree's lock, what the floats leave open.  Raises _Found at a
    failing pivot and TimeLimitReached when the deadline passes."""

    def __init__(self, tree: SchurTree, S, rho, mu, sets, depth: int):
        self.tree = tree
        self.k, self.depth = tree.k, depth
        m, _, n = S.shape
        self.roots = S.reshape(m * m, n)
        self.rho, self.mu, self.sets = rho, mu, sets
        nb = max(1, min(tree.batch, -(-n // (4 * tree.threads))))
        self.parts = [slice(s, min(n, s + nb)) for s in range(0, n, nb)]
        self.next = 0
        self.nodes = [0] * len(self.parts)  # decided by the compiled walk, per batch
        self._reported = 0
        self.stop = threading.Event()

    def run(self) -> None:
        tree = self.tree
        threads = min(tree.threads, len(self.parts))
        if threads == 1:
            self._worker(inline=True)
            return
        from concurrent.futures import FIRST_EXCEPTION, ThreadPoolExecutor, wait

        with ThreadPoolExecutor(threads) as pool:
            futures = [pool.submit(self._worker) for _ in range(threads)]
            try:
                while True:
                    done, pending = wait(futures, timeout=0.05, return_when=FIRST_EXCEPTION)
                    self._report()
                    if any(f.exception() is not None for f in done) or not pending:
                        break
                    tree.check_time()
            finally:
                self.stop.set()
                wait(futures)
                self._report()
        errors = [f.exception() for f in futures if f.exception() is not None]
        for e in errors:  # a failing set is a verdict: it wins over a time limit
            if isinstance(e, _Found):
                raise e
        if errors:
            raise errors[0]

    def _report(self) -> None:
        """Add the compiled walks' node counts to the statistics and the bar."""
        total = sum(self.nodes)
        with self.tree.lock:
            new = total - self._reported
            self._reported = total
            self.tree.stats["nodes"] += new
            if self.tree.bar is not None and new:
                self.tree.bar.update(new)

    def _take(self, slot: list) -> slice | None:
        with self.tree.lock:
            if self.next >= len(self.parts) or self.stop.is_set():
                return None
            slot[0] = self.next
            self.next += 1
            return self.parts[slot[0]]

    def _worker(self, inline: bool = False) -> None:
        from ._schur_kernels import BUDGET, DEPTH, DONE, NODES, walk

        k, d0 = self.k, self.depth
        w = None
        slot = [0]
        while (part := self._take(slot)) is not None:
            nb = part.stop - part.start
            if w is None or w.flags.size != nb:  # (only the last batch is shorter)
                w = _Batch.empty(k, d0, nb)
            off = w.off
            w.buf[off[d0]:off[d0 + 1]] = self.roots[:, part].reshape(-1)
            w.rho[d0], w.mu[d0], w.mask[d0] = self.rho[part], self.mu[part], self.sets[part]
            w.Lv[d0], w.phase[d0] = d0, 1
            w.st[:] = 0
            w.st[DEPTH] = d0
            while True:
                code = walk(k, nb, d0, w.buf, off, w.rho, w.mu, w.mask, w.Lv, w.phase,
                              w.st, w.flags, WALK_BUDGET, *w.scratch)
                self.nodes[slot[0]] = int(w.st[NODES])
                if code == DONE:
                    break
                if code == BUDGET:
                    if inline:
                        self._report()
                        self.tree.check_time()
                    elif self.stop.is_set():
                        return
                    continue
                with self.tree.lock:
                    self._settle(code, w)
        if inline:
            self._report()

    def _exact_nodes(self, w: _Batch, d: int, cols, S, *, doubtful: bool = False) -> None:
        """Recompute the nodes ``cols`` of depth ``d`` exactly into ``S`` (their Schur
        complements, radius and scale), counting them as ``doubtful`` pivots if so; a
        non-positive pivot is a failing set."""
        tree, bit = self.tree, 1 << d
        for i in cols:
            tree.check_time()  # (an exact node can take long at large k)
            tree.stats["doubtful"] += doubtful
            sign, mids, r, mm = tree.node_exact(int(w.mask[d, i]), d)
            if sign <= 0:
                raise _Found(int(w.mask[d, i]) | bit)
            S[:, :, i], w.rho[d, i], w.mu[d, i] = mids, r, mm

    def _settle(self, code: int, w: _Batch) -> None:
        """Decide, as the numpy walk does, the columns the compiled walk left open."""
        from ._schur_kernels import COUNT, DEPTH, DOUBT, EXACT_CHILD, FAIL, RESULT_MASK, SMALL

        tree, k = self.tree, self.k
        d = int(w.st[DEPTH])
        cols = [int(i) for i in w.flags[:w.st[COUNT]]]
        if code == FAIL:
            raise _Found(int(w.st[RESULT_MASK]))
        m = k - d
        if code == DOUBT:
            self._exact_nodes(w, d, cols, self._own(w, d), doubtful=True)
            w.phase[d] = 1
        elif code == EXACT_CHILD:
            self._exact_nodes(w, d, cols, w.buf[w.off[d]:w.off[d + 1]].reshape(m, m, -1))
        elif code == SMALL:  # small nodes: the subtrees below them by the numpy walk
            L = int(w.Lv[d])
            S = self._view(w, d)[:, :, cols]
            r = w.rho[L, cols]
            ex = [int(i) for i in np.flatnonzero(~(S[0, 0] > r))]
            tree.descend(S, r, w.mu[L, cols], w.mask[L, cols], d, ex)
        else:  # pragma: no cover - the kernel returns no other code
            raise AssertionError(code)

    def _view(self, w: _Batch, d: int):
        L = int(w.Lv[d])
        ld = self.k - L
        return w.buf[w.off[L]:w.off[L + 1]].reshape(ld, ld, -1)[d - L:, d - L:]

    def _own(self, w: _Batch, d: int):
        """The batch at depth d in its own buffer (a view is copied there: the
        buffer of depth d is used by no batch on the path)."""
        L = int(w.Lv[d])
        m = self.k - d
        S = w.buf[w.off[d]:w.off[d + 1]].reshape(m, m, -1)
        if L != d:
            S[...] = self._view(w, d)
            w.rho[d], w.mu[d], w.mask[d] = w.rho[L], w.mu[L], w.mask[L]
            w.Lv[d] = d
        return S


@dataclass
class _Batch:
    """One worker's arrays for :func:`~ncopt.analysis.certificates._schur_kernels.walk`."""

    buf: np.ndarray
    off: np.ndarray
    rho: np.ndarray
    mu: np.ndarray
    mask: np.ndarray
    Lv: np.ndarray
    phase: np.ndarray
    st: np.ndarray
    flags: np.ndarray
    scratch: tuple

    @classmethod
    def empty(cls, k: int, depth: int, nb: int) -> _Batch:
        from ._schur_kernels import buffer_offsets

        off = buffer_offsets(k, depth, nb)
        return cls(buf=np.empty(off[-1]), off=off, rho=np.zeros((k + 1, nb)),
                   mu=np.zeros((k + 1, nb)), mask=np.zeros((k + 1, nb), np.int64),
                   Lv=np.zeros(k + 1, np.int64), phase=np.zeros(k + 1, np.int64),
                   st=np.zeros(4, np.int64), flags=np.zeros(nb, np.int64),
                   scratch=(*(np.empty(nb) for _ in range(4)), np.empty(k * nb)))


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


