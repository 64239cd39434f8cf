"""The physical criterion's algorithm (private to :mod:`.physical` and :mod:`.verify`):
mode systems, their cones over the physical load space, the cells, the counts and the
face witness, decided exactly.

Applied forces give the loads ``B = V t`` of (2.3), t in R^d (the problem view's load
space).  In one combination of contact modes (:func:`ncopt.solvers.physical.mode_patterns`)
the solution solves a square linear system ``M v = B``; where M is nonsingular
``v = S t`` with ``S = M^-1 V``, and the mode holds on the polyhedral cone
``S_i t >= 0`` (i the sign-constrained variables).  The number of physical solutions is
constant on every open cell of the central arrangement of all those facet
hyperplanes; the cells come from the one arrangement engine
(:func:`ncopt.analysis.hyperplanes.central_cells`) in any dimension d, bounded by its
cell bound and the deadline.  Two modes can still share a solution value only on a
lower-dimensional set: for every pair of modes an exact LP decides whether their cones
meet where their solutions differ (:func:`face_witness`).  A singular system keeps its
variables as unknowns: it holds only where ``l V t = 0`` (l M = 0), a hyperplane of the
arrangement unless ``l V = 0`` for every such l (then it may hold on a full-dimensional
set, ``ModeAnalysis.full_singular``), and :func:`singular_witness` runs the same LPs for
it with itself (a continuum) and with every other mode.

Everything here returns plain data (rational loads and counts); :mod:`.physical` turns
it into the :class:`~ncopt.Certificate` and its :class:`~ncopt.Witness`, and
:mod:`.verify` runs it again to re-check a certificate.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from ...lcp.arithmetic import EXACT
from ...solvers.physical import mode_patterns, physical_solutions
from ..hyperplanes import ArrangementTooLarge, central_cells, integer_direction

__all__ = ["ModeSystem", "ModeAnalysis", "CellCounts", "mode_analysis", "count_cells",
           "face_witness", "singular_witness", "solves", "physical_key", "recount", "margin",
           "fmpq_of", "MAX_CELLS", "SAMPLES"]

#: Cells counted at most (each is one exact mode visit); above it, sampled loads.
MAX_CELLS = 20_000
#: Loads sampled (exact mode visits) in search of a witness when the cells are too many.
SAMPLES = 64


def fmpq_of(v):
    from ...lcp.exact import fmpq_of as convert

    return convert(v)


# -- the modes as square systems ----------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class ModeSystem:
    """One combination of modes: variables, the kept rows, and (when the system is
    nonsingular) ``S = M^-1 V`` with the variables that must be >= 0."""

    alpha: frozenset
    variables: tuple  # ("x", j) | ("y", j) | ("aT", p)
    rows: tuple
    S: list | None  # len(variables) rows of d fmpq, or None when singular
    constrained: tuple  # per variable: must be >= 0
    #: the system's matrix over (rows, variables), kept when it is singular (then the
    #: variables stay unknowns of the witness LPs: :func:`singular_witness`)
    matrix: list | None = None


@dataclass(frozen=True, kw_only=True)
class ModeAnalysis:
    """The load space basis V (P x d), every mode's system and the facet hyperplanes
    (primitive integer normals in t, one per hyperplane)."""

    basis: list
    dimension: int
    systems: tuple
    hyperplanes: tuple
    #: the coordinate of t that must be positive for a load to be physical (the offset:
    #: the bias, or (bias, N*) of friction laws' breakpoints, when it is a basis vector
    #: -- :mod:`ncopt.mechanics.loads`), or None when every t is physical
    offset: int | None = None
    #: a singular mode can hold on a full-dimensional set of loads (V t is always in the
    #: range of its matrix): the cells do not see where it holds
    full_singular: bool = False

    @property
    def singular(self) -> bool:
        return any(s.S is None for s in self.systems)


def _system(alpha, A1, A2, roles, V, d) -> ModeSystem:
    import flint

    P = len(A1)
    normal = {j: p for p, (j, role) in enumerate(roles) if role == "normal"}
    tplus = {p: normal[j] for p, (j, role) in enumerate(roles) if role == "t+"}
    # an open sticking contact: only its kappa pair has x = 0
    open_t = [p for p, n in tplus.items() if p + 1 in alpha and p not in alpha
              and n not in alpha]
    variables, cols, constrained = [], [], []
    for j in range(P):
        if any(j in (p, p + 1) for p in open_t):
            continue
        if j in alpha:
            variables.append(("y", j))
            cols.append([-A2[i][j] for i in range(P)])
        else:
            variables.append(("x", j))
            cols.append([A1[i][j] for i in range(P)])
        constrained.append(True)
    for p in open_t:  # aT = aT+ - aT-, free; the kappa row reads 0 = 0
        variables.append(("aT", p))
        cols.append([A1[i][p] for i in range(P)])
        constrained.append(False)
    rows = [i for i in range(P) if not any(i == p + 1 for p in open_t)]
    n = len(variables)
    M = flint.fmpq_mat(n, n, [cols[c][i] for i in rows for c in range(n)])
    S = matrix = None
    if M.det() != 0:
        Minv = M.inv()
        S = [[sum((Minv[a, r] * V[rows[r]][t] for r in range(n)), flint.fmpq(0))
              for t in range(d)] for a in range(n)]
    else:
        matrix = [[M[i, c] for c in range(n)] for i in range(n)]
    return ModeSystem(alpha=alpha, variables=tuple(variables), rows=tuple(rows), S=S,
                      constrained=tuple(constrained), matrix=matrix)


def _hyperplanes(systems, V, d) -> tuple[tuple, bool]:
    """The facet hyperplanes of the nonsingular modes' cones, and one hyperplane holding
    each singular mode's loads (``r = l V`` for a left null vector l of its matrix: the
    mode holds only where ``r . t = 0``, so no open cell meets it); with whether some
    singular mode holds on a full-dimensional set (no such r)."""
    hs, full = set(), False

    def add(row):
        p = integer_direction(row)
        hs.add(max(p, tuple(-v for v in p)))  # h and -h: one hyperplane

    for s in systems:
        if s.S is None:
            r = _load_condition(s, V, d)
            full |= r is None
            if r is not None:
                add(r)
            continue
        for row, c in zip(s.S, s.constrained, strict=True):
            if c and any(row):
                add(row)
    return tuple(sorted(hs)), full


def _load_condition(s: ModeSystem, V, d):
    """A nonzero row r over t with ``r . t = 0`` wherever the singular mode s can hold,
    ``r = l V`` (l M = 0), or None when V t is in the range of M for every t."""
    import flint

    n = len(s.matrix)
    MT = flint.fmpq_mat(n, n, [s.matrix[j][i] for i in range(n) for j in range(n)])
    X, nullity = MT.numer_denom()[0].nullspace()
    for c in range(nullity):
        r = [sum((X[i, c] * V[s.rows[i]][t] for i in range(n)), flint.fmpq(0))
             for t in range(d)]
        if any(r):
            return r
    return None


#: per problem (they are frozen): the analysis is the expensive part of a re-check
_ANALYSES: dict = {}


def mode_analysis(prob, deadline=None) -> ModeAnalysis:
    """The load space basis and every mode's system (cached per problem; the deadline
    is polled between modes and a cut-short analysis caches nothing)."""
    hit = _ANALYSES.get(prob)
    if hit is not None:
        return hit
    space = prob.load_space()
    V = space.basis
    d = len(V[0]) if V else 0
    nbias = len(space.columns[0]) - 1 if space.columns else None
    offset = space.provenance.index(nbias) if nbias in space.provenance else None
    exact = prob.mapping().exact  # the exact mapping, not its float view
    A1, A2 = exact.A1.entries, exact.A2.entries
    systems = []
    for alpha in mode_patterns(prob):
        if deadline is not None:
            deadline.check()
        systems.append(_system(alpha, A1, A2, prob.pair_roles, V, d))
    hyperplanes, full = _hyperplanes(systems, V, d)
    if offset is not None:
        # the loads with a negative offset coefficient are not physical (breakpoints
        # below 0): its hyperplane keeps every cell on one side of it
        e = tuple(int(i == offset) for i in range(d))
        hyperplanes = tuple(sorted(set(hyperplanes) | {e}))
    out = ModeAnalysis(basis=V, dimension=d, systems=tuple(systems),
                       hyperplanes=hyperplanes, offset=offset, full_singular=full)
    if len(_ANALYSES) >= 32:
        _ANALYSES.pop(next(iter(_ANALYSES)))
    _ANALYSES[prob] = out
    return out


def _key_rows(prob, system: ModeSystem):
    """The physical key (N, F of every contact) as rows over the system's variables."""
    maps = prob.physics(EXACT)
    P = maps.P
    rows = []
    for name in ("reactions", "tangential_reactions"):
        if name not in maps.rows:
            continue
        for L in maps.rows[name][0]:
            rows.append([L[j] if kind == "x" else L[P + j] if kind == "y" else L[j]
                         for kind, j in system.variables])
    return rows


# -- counting the cells -------------------------------------------------------------------
@dataclass(kw_only=True)
class CellCounts:
    """What :func:`count_cells` found: the counts, and the deepest loads with no solution
    and with the most (``(t, B, count, depth)``), and why it stopped short, if it did."""

    dimension: int
    counts: set = field(default_factory=set)
    enumerated: bool = False  # every cell was counted
    singular: bool = False
    none: tuple | None = None
    most: tuple | None = None
    notes: list = field(default_factory=list)
    stopped: str | None = None  # the reason the count was cut short (the time limit)

    @property
    def exact(self) -> bool:
        return self.enumerated and not self.singular and self.stopped is None


def count_cells(prob, *, deadline=None, progress: bool = False,
                max_cells: int = MAX_CELLS) -> CellCounts:
    """Count the physical solutions at one exact point of every open cell (or, when the
    cells exceed ``max_cells``, at :data:`SAMPLES` random loads).

    The deadline is polled between cells; when it passes, the result keeps what was
    counted and says so in ``stopped`` (never raises).
    """
    from ..._common.deadline import TimeLimitReached

    out = CellCounts(dimension=0)
    try:
        an = mode_analysis(prob, deadline)
    except TimeLimitReached as e:
        out.stopped = f"the time limit of {e.args[0]:g} s was reached while the modes' " \
                      "systems were formed"
        return out
    d = out.dimension = an.dimension
    # a singular mode on a lower-dimensional set of loads lies on a hyperplane of the
    # arrangement (no open cell meets it); one on a full-dimensional set is not seen
    out.singular = an.full_singular
    try:
        cells = central_cells(an.hyperplanes, d, deadline=deadline, max_cells=max_cells,
                              progress=progress,
                              what="the cells of the modes' cones over the physical load space")
        points = list(cells.values())
        if an.offset is not None:  # the physical cells only (module notes of loads)
            points = [t for t in points if t[an.offset] > 0]
        out.enumerated = True
    except ArrangementTooLarge as e:
        rng = np.random.default_rng(13)
        points = [tuple(fmpq_of(float(abs(x) if i == an.offset else x))
                        for i, x in enumerate(rng.standard_normal(d)))
                  for _ in range(SAMPLES)]
        out.notes.append(f"{e}: {SAMPLES} sampled loads only")
    except TimeLimitReached as e:
        out.stopped = (f"the time limit of {e.args[0]:g} s was reached while the cells of "
                       "the physical load space were enumerated")
        return out
    if out.singular and out.enumerated:
        out.notes.append("some modes have singular systems (e.g. static indeterminacy): the "
                         "counts are those of the cells of the other modes' cones")
    A1 = prob.mapping().A1
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(points), desc="physical loads: cells counted", unit="cell",
                   leave=False)
    try:
        for done, t in enumerate(points):
            if deadline is not None and deadline.expired():
                out.stopped = (f"the time limit of {deadline.time_limit:g} s was reached "
                               f"after {done} of {len(points)} cells were counted")
                break
            t = tuple(fmpq_of(v) for v in t)
            scale = max(abs(v) for v in t) if t else 1
            t = tuple(v / scale for v in t)  # the same ray, entries in [-1, 1]
            B = prob.load_space().load(t)
            n = physical_solutions(prob, B, ranges=False).count
            out.counts.add(n)
            # witnesses: the deepest cell (largest margin) of no solution / of the most
            if n == 0 or n >= 2:
                depth = margin(A1, an.basis, an.hyperplanes, t)
                if n == 0 and (out.none is None or depth > out.none[3]):
                    out.none = (t, B, 0, depth)
                if n >= 2 and (out.most is None or (n, depth) > (out.most[2], out.most[3])):
                    out.most = (t, B, n, depth)
            if bar is not None:
                bar.update()
    finally:
        if bar is not None:
            bar.close()
    return out


def face_witness(prob, deadline=None) -> tuple | None:
    """``(t, B, count, points)`` of a load where two modes with nonsingular systems hold
    with different solutions and the count is not 1, or None (exact LPs; ``points`` as
    in :func:`singular_witness`).  Raises TimeLimitReached."""
    an = mode_analysis(prob, deadline)
    systems = [s for s in an.systems if s.S is not None]
    return _pair_witness(prob, an, itertools.combinations(systems, 2), deadline)


def singular_witness(prob, deadline=None) -> tuple | None:
    """``(t, B, count, points)`` of a load where a mode whose system is singular holds
    with two different physical values, and the count is not 1; or None (exact LPs).

    A singular system ``M u = V t`` (static indeterminacy, a contact exactly at the
    bound mu = a / |b|) has no ``S``: its variables u stay unknowns.  For the mode with
    itself (two copies u1, u2 of its variables) and with every other mode (u = S t for
    a nonsingular one), an exact LP looks for loads where both hold, ``M u1 = M u2 = V t``
    and the sign-constrained variables >= 0, with ``r . (K u1 - K u2) = 1`` for a row r of
    the physical key K (N and F of every contact), either sign.  With itself that is a
    continuum (the segment u1 u2 lies in the mode's polyhedron); with another mode two
    physical solutions.  Every t found is a physical load (the offset coordinate > 0).
    ``points`` are the two exact solutions ``(x, y)`` of (2.3) at B with different
    reactions (None if they fail the exact check): evidence anyone can check.  Raises
    TimeLimitReached.
    """
    an = mode_analysis(prob, deadline)
    singular = [s for s in an.systems if s.S is None]
    pairs = [(s, s) for s in singular] + [
        (a, b) for a, b in itertools.combinations(an.systems, 2)
        if a.S is None or b.S is None]
    return _pair_witness(prob, an, pairs, deadline)


def _pair_witness(prob, an: ModeAnalysis, pairs, deadline) -> tuple | None:
    """The first load found where the two modes of a pair hold with different physical
    values and the count is not 1 (see :func:`singular_witness`)."""
    from ...lcp.exact_lp import minimize

    keys: dict = {}  # the physical key rows of each system, computed once
    for a, b in pairs:
        if deadline is not None:
            deadline.check()
        for s in (a, b):
            if id(s) not in keys:
                keys[id(s)] = _key_rows(prob, s)
        lp = _PairLP(an, a, b, keys)
        for row in lp.diff:
            if not any(row):
                continue
            for sign in (1, -1):
                z = _lp_point(minimize, lp.ineq, [sign * v for v in row], lp.n, an.offset,
                              eq=lp.eq)
                if z is None:
                    continue
                t = tuple(z[:an.dimension])
                B = prob.load_space().load(t)
                n = physical_solutions(prob, B).count
                if n != 1:
                    return t, B, n, lp.points(prob, z, B)
    return None


class _PairLP:
    """The witness LP of two modes over z = (t, the unknowns of each singular side):
    ``ineq z >= 0`` (sign-constrained variables), ``eq z = 0`` (``M u = V t`` of a
    singular side) and ``diff``, the rows of ``K_a u_a - K_b u_b`` over z."""

    def __init__(self, an: ModeAnalysis, a: ModeSystem, b: ModeSystem, keys: dict):
        import flint

        zero = flint.fmpq(0)
        d = an.dimension
        self.sides = []
        n = d
        for s in (a, b):
            self.sides.append((s, n if s.S is None else None))
            n += len(s.variables) if s.S is None else 0
        self.n = n

        def var_rows(s, at):  # each variable of s as a row over z
            if at is None:
                return [list(r) + [zero] * (n - d) for r in s.S]
            return [[flint.fmpq(int(c == at + i)) for c in range(n)]
                    for i in range(len(s.variables))]

        self.ineq, self.eq, K = [], [], []
        for s, at in self.sides:
            rows = var_rows(s, at)
            self.ineq += [r for r, c in zip(rows, s.constrained, strict=True) if c]
            if at is not None:
                for i, Mi in enumerate(s.matrix):
                    Vi = an.basis[s.rows[i]]
                    self.eq.append([-Vi[c] if c < d else Mi[c - at] if at <= c < at + len(Mi)
                                    else zero for c in range(n)])
            K.append([[_dot(k, [r[c] for r in rows]) for c in range(n)]
                      for k in keys[id(s)]])
        self.diff = [[x - y for x, y in zip(ra, rb, strict=True)]
                     for ra, rb in zip(*K, strict=True)]
        self._rows = var_rows

    def points(self, prob, z, B) -> tuple | None:
        """The two sides' exact solutions (x, y) of (2.3) at z, or None if one fails the
        exact check (then the witness rests on the recount alone)."""
        import flint

        P = len(prob.pair_roles)
        out = []
        for s, at in self.sides:
            x, y = [flint.fmpq(0)] * P, [flint.fmpq(0)] * P
            for (kind, j), r in zip(s.variables, self._rows(s, at), strict=True):
                v = _dot(r, z)
                if kind == "x":
                    x[j] = v
                elif kind == "y":
                    y[j] = v
                else:  # aT = aT+ - aT- of an open contact: x_p = aT+, y_(p+1) = aT-
                    x[j], y[j + 1] = max(v, flint.fmpq(0)), max(-v, flint.fmpq(0))
            out.append((tuple(x), tuple(y)))
        ok = all(solves(prob, B, x, y) for x, y in out)
        return tuple(out) if ok and physical_key(prob, *out[0]) != physical_key(
            prob, *out[1]) else None


def solves(prob, B, x, y) -> bool:
    """``(x, y)`` is an exact solution of the mapping (2.3) at the load B:
    ``A1 x - A2 y = B``, ``x, y >= 0``, ``x . y = 0``."""
    exact = prob.mapping().exact
    A1, A2 = exact.A1.entries, exact.A2.entries
    P = len(A1)
    if len(x) != P or len(y) != P or len(B) != P:
        return False
    x, y = [fmpq_of(v) for v in x], [fmpq_of(v) for v in y]
    if any(v < 0 for v in list(x) + list(y)) or any(a * b != 0 for a, b in zip(x, y,
                                                                                strict=True)):
        return False
    return all(_dot(A1[i], x) - _dot(A2[i], y) == fmpq_of(B[i]) for i in range(P))


def physical_key(prob, x, y) -> tuple:
    """The exact reactions N and F of every contact at a point (x, y) of (2.3)."""
    maps = prob.physics(EXACT)
    values = maps.affine(maps.numbers.array([fmpq_of(v) for v in list(x) + list(y)]))
    return tuple(v for name in ("reactions", "tangential_reactions") if name in values
                 for v in values[name])


def recount(prob, exact_load) -> int | float:
    """The number of physical solutions at an exact load B (the exact mode visit)."""
    return physical_solutions(prob, [fmpq_of(v) for v in exact_load]).count


def _dot(row, col):
    import flint

    return sum((x * y for x, y in zip(row, col, strict=True)), flint.fmpq(0))


def _lp_point(minimize, ineq, obj, d, offset=None, eq=()):  # d: the length of z
    """A z with ``ineq z >= 0``, ``eq z = 0`` and ``obj . z = 1``, or None (exact LP over
    z = z+ - z-; z is t, or t followed by the unknowns of singular modes).

    With ``offset``, a z whose coordinate ``offset`` is positive (a physical load): the
    LP maximises it, capped at 1, and None when its optimum is 0."""
    import flint

    q = flint.fmpq
    m = len(ineq)
    cap = offset is not None
    nv = 2 * d + m + cap  # z+, z-, slacks (and the cap's slack)
    A = []
    b = []
    for i, row in enumerate(ineq):
        A.append(list(row) + [-v for v in row] + [q(-1) if j == i else q(0) for j in range(m)]
                 + [q(0)] * cap)
        b.append(q(0))
    for row, rhs in [(obj, q(1))] + [(row, q(0)) for row in eq]:
        A.append(list(row) + [-v for v in row] + [q(0)] * (m + cap))
        b.append(rhs)
    cost = [q(0)] * nv
    if cap:
        e = [q(int(i == offset)) for i in range(d)]
        A.append(e + [-v for v in e] + [q(0)] * m + [q(1)])
        b.append(q(1))
        cost[offset], cost[d + offset] = q(-1), q(1)
    res = minimize(cost, A, b)
    if res.status != "optimal":
        return None
    x = res.x
    t = tuple(x[i] - x[d + i] for i in range(d))
    return None if cap and t[offset] <= 0 else t


def scaled_floats(values) -> np.ndarray:
    """Exact numbers (nested lists) as floats after dividing by the largest magnitude:
    the directions here are scale-free, and exact data of a scene's mechanics can have
    integers beyond the float range."""
    from ...lcp.exact import to_float

    nested = bool(values) and isinstance(values[0], list)
    flat = [v for row in values for v in row] if nested else list(values)
    big = max((abs(v) for v in flat), default=1) or 1
    return np.array([[to_float(v / big) for v in row] for row in values] if nested
                    else [to_float(v / big) for v in values], dtype=float)


def margin(A1, V, hyperplanes, t) -> float:
    """Radius of the ball around the unit load q = T t / |T t| (T = A1^-1 V, within the
    physical load space) that stays in t's cell: its distance to the nearest facet
    hyperplane.  Positive for a cell's interior point."""
    if not t:
        return 1.0
    T = np.linalg.solve(A1, scaled_floats([list(row) for row in V]))
    tv = scaled_floats(list(t))
    q = T @ tv
    q = q / np.linalg.norm(q)
    G = T @ np.linalg.inv(T.T @ T)  # h -> g in range(T) with T^T g = h
    out = 1.0
    for h in hyperplanes:
        g = G @ scaled_floats(list(h))
        out = min(out, abs(float(g @ q)) / float(np.linalg.norm(g)))
    return out
