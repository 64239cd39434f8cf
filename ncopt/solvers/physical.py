"""Sticking contacts: solutions identified and counted by their physics, decided exactly.

The pairs of a sticking contact (:mod:`ncopt.mechanics.reduction`) describe its physics
exactly, but not one-to-one: when the contact opens (N = 0) the split of the tangential
acceleration ``aT = aT+ - aT-`` is free, so the LCP has a continuum of solutions with
one physical meaning.  And two sticking contacts of one body (a box on its two
corners) share a load the LCP cannot split: a genuine continuum of reactions, with
unique accelerations (static indeterminacy).  So a problem with sticking contacts is
answered in physical terms:

* the *physical value* of a solution is its reactions N and tangential reactions F
  (they fix every acceleration); two LCP solutions with the same value are one
  solution;
* every contact is in one *mode* -- open, stick, slip forwards or backwards for a
  sticking contact; closed or open (unilateral), pushed or pulled (bilateral) for a
  sliding one -- and the solutions of one combination of modes form a polyhedron of
  the defining mapping (2.3): ``A1 x - A2 y = B``, ``x, y >= 0``, with x zero on the
  pairs the modes keep at zero and y zero on the others.  Its physical projection is
  empty, a point or a continuum, decided with exact rational LPs (:mod:`ncopt.lcp.exact_lp`)
  by minimising and maximising every physical quantity;
* the union over the modes is the whole solution set (every LCP solution lies in one
  of them, up to the free split of aT at an open contact).

:func:`by_physics` turns a method's LCP solutions into physical ones (used by
:func:`ncopt.solve`); :func:`physical_solutions` is the exact, complete reference
that visits every combination of modes (4 per sticking contact, 2 per other pair).

Examples
--------
A block at rest on an incline of 0.3 rad with mu = 0.5 (tan 0.3 = 0.31 <= mu) sticks;
at 0.7 rad (tan 0.7 = 0.84) it starts to slide down:

>>> import ncopt
>>> block = ncopt.load_scene("problems/block_incline.py")
>>> (s,) = ncopt.solve(block.problem(alpha=0.3, mu=0.5))
>>> s.modes, s.accelerations.tolist()
({'incline': 'stick'}, [0.0, 0.0])
>>> (s,) = ncopt.solve(block.problem(alpha=0.7, mu=0.5))
>>> s.modes, round(float(s.tangential_reactions[0]), 4)     # mu N = 0.5 m g cos 0.7, uphill
({'incline': 'slip'}, 3.7516)

References
----------
F. Pfeiffer, C. Glocker, *Multibody Dynamics with Unilateral Contacts* (1996), ch. 5;
P. Painleve, *Lecons sur le frottement* (1895) for indeterminacy at rest.
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass, field

import numpy as np

from ..mechanics.physics import QUANTITIES
from .results import Status

__all__ = ["QUANTITIES", "PhysicalSet", "physical_solutions", "by_physics", "modes_of",
           "mode_patterns"]


# -- the exact physics of a point (x, y) -----------------------------------------------
def _maps(prob):
    """The exact physics map (:mod:`ncopt.mechanics.physics`) of a contact problem."""
    from ..lcp.arithmetic import EXACT

    return prob.physics(EXACT)


def _evaluate(maps, xy) -> dict:
    """Every physical quantity's affine part at an exact point (x then y, fmpq), as
    tuples (the |N| of a sign-sensitive eliminated contact is left out: it is a
    function of that contact's N, which is compared; see :func:`_unique`)."""
    values = maps.affine(maps.numbers.array(list(xy)))
    return {name: tuple(values[name]) for name in QUANTITIES if name in values}


def _key(values: dict) -> tuple:
    return values["reactions"] + values.get("tangential_reactions", ())


# -- modes and their polyhedra -----------------------------------------------------------
def _contact_patterns(prob):
    """Per contact: the (pair indices, list of x-zero sets) of its modes."""
    roles = prob.pair_roles
    out = []
    for j in range(prob.k):
        pairs = [p for p, (jj, role) in enumerate(roles)
                 if jj == j and not role.startswith("break")]
        if not pairs:
            continue  # eliminated
        # a friction law's breakpoints b_1 < ... < b_m: the load is on piece i when the
        # first i are passed (u_b > 0, so x_b = 0): m + 1 choices
        brk = [p for p, (jj, role) in enumerate(roles) if jj == j and role.startswith("break")]
        pieces = [set(brk[:i]) for i in range(len(brk) + 1)]
        if j not in prob.sticking:
            (n,) = pairs
            modes = [m | b for m in (set(), {n}) for b in pieces]
            out.append((pairs + brk, [frozenset(m) for m in modes]))
            continue
        n, tp, tm = pairs
        if prob.kinds[j] == "unilateral":
            modes = [{tm}, {n, tp}, {n}, {n, tp, tm}]  # open, stick, slip+, slip-
        else:  # N = x_n - y_n of either sign; stick, slip+, slip-
            modes = [base | m for base in ({n}, set()) for m in ({tp}, set(), {tp, tm})]
        out.append((pairs + brk, [frozenset(m | b) for m in modes for b in pieces]))
    return out


def mode_patterns(prob):
    """Every combination of modes as a global x-zero set of the pairs."""
    per_contact = _contact_patterns(prob)
    for combo in itertools.product(*[m for _, m in per_contact]):
        yield frozenset().union(*combo)


def _compatible_patterns(prob, xy):
    """The mode combinations whose polyhedron contains the exact point ``xy``."""
    P = len(prob.pair_roles)
    x, y = xy[:P], xy[P:]
    choices = []
    for pairs, modes in _contact_patterns(prob):
        ok = [m for m in modes if all((x[p] == 0) if p in m else (y[p] == 0) for p in pairs)]
        choices.append(ok)
    for combo in itertools.product(*choices):
        yield frozenset().union(*combo)


@dataclass(frozen=True)
class _Piece:
    """The solutions of one pattern: a vertex and, per quantity, exact (min, max) rows."""

    pattern: frozenset
    vertex: tuple
    ranges: dict
    point: bool


class _Polyhedra:
    """The exact mapping of a problem and its pattern polyhedra (cached)."""

    def __init__(self, prob, B=None, *, full=True):
        import flint

        from ..lcp.exact import exact_vector

        self.prob = prob
        dm = prob.mapping()
        self.P = dm.k
        exact = dm.exact  # the exact reduction of the mechanics, not its float view
        self.A1 = exact.A1.entries
        self.A2 = exact.A2.entries
        self.B = list(exact.B) if B is None else exact_vector(B)
        self.maps = _maps(prob)
        self.q = flint.fmpq
        self.full = full  # ranges of every quantity on a continuum (else only "continuum")
        self.cache = {}

    def columns(self, alpha):
        """Variables of the pattern: x_j (j not in alpha) and y_j (j in alpha), as
        indices into (x, y) and their columns in ``A1 x - A2 y``."""
        P = self.P
        idx, cols = [], []
        for j in range(P):
            if j in alpha:
                idx.append(P + j)
                cols.append([-self.A2[i][j] for i in range(P)])
            else:
                idx.append(j)
                cols.append([self.A1[i][j] for i in range(P)])
        return idx, cols

    def piece(self, alpha, deadline=None) -> _Piece | None:
        """The pattern's polyhedron: None (empty) or a :class:`_Piece`."""
        if alpha in self.cache:
            return self.cache[alpha]
        import flint

        P = self.P
        idx, cols = self.columns(alpha)
        Bm = flint.fmpq_mat(P, P, [cols[c][i] for i in range(P) for c in range(P)])
        result = None
        if Bm.det() != 0:
            v = Bm.solve(flint.fmpq_mat(P, 1, self.B))
            vals = [v[i, 0] for i in range(P)]
            if all(t >= 0 for t in vals):
                xy = self._point(idx, vals)
                values = _evaluate(self.maps, xy)
                result = _Piece(alpha, xy, {n: tuple((t, t) for t in vs)
                                            for n, vs in values.items()}, True)
        else:
            result = self._lp_piece(alpha, idx, cols)
        self.cache[alpha] = result
        return result

    def _point(self, idx, vals):
        xy = [self.q(0)] * (2 * self.P)
        for i, v in zip(idx, vals, strict=True):
            xy[i] = v
        return tuple(xy)

    def _lp_piece(self, alpha, idx, cols):
        """Exact LPs over a singular pattern: the reactions first (they fix every other
        quantity); the other ranges only for a continuum and when asked for."""
        from ..lcp.exact_lp import minimize

        P = self.P
        A_eq = [[cols[c][i] for c in range(P)] for i in range(P)]
        zero = [self.q(0)] * P
        first = minimize(zero, A_eq, self.B)
        if first.status == "infeasible":
            return None
        vertex = self._point(idx, list(first.x))
        at_vertex = _evaluate(self.maps, vertex)

        def rng(row, c0):
            obj = [row[i] for i in idx]
            if not any(obj):
                return c0, c0
            lo = minimize(obj, A_eq, self.B)
            hi = minimize([-v for v in obj], A_eq, self.B)
            return (None if lo.status == "unbounded" else lo.value + c0,
                    None if hi.status == "unbounded" else -hi.value + c0)

        ranges = {}
        point = True
        key = [n for n in ("reactions", "tangential_reactions") if n in self.maps.rows]
        names = [n for n in QUANTITIES if n in self.maps.rows]
        for name in key:
            rs = []
            for row, c0 in zip(*self.maps.rows[name], strict=True):
                lo_v, hi_v = rng(row, c0)
                rs.append((lo_v, hi_v))
                point &= lo_v is not None and lo_v == hi_v
                if not point and not self.full:
                    return _Piece(alpha, vertex, {}, False)
            ranges[name] = tuple(rs)
        for name in names:
            L, l0 = self.maps.rows[name]
            if name in key:
                continue
            ranges[name] = (tuple((v, v) for v in at_vertex[name]) if point else
                            tuple(rng(row, c0) for row, c0 in zip(L, l0, strict=True)))
        return _Piece(alpha, vertex, ranges, point)


# -- the complete physical solution set (the reference) -----------------------------------
@dataclass(frozen=True)
class PhysicalSet:
    """Every physical solution of a contact problem with sticking contacts.

    Attributes
    ----------
    points : tuple of tuple
        Exact (x, y) of one representative per distinct physical value.
    continuum : bool
        Some combination of modes carries a continuum of physical values.
    unique : dict
        Quantity name -> True when it has one value over every solution, False when
        it has several, None when undecided; {} when there is no solution.
    """

    points: tuple
    continuum: bool
    unique: dict = field(default_factory=dict)

    @property
    def count(self):
        return np.inf if self.continuum else len(self.points)


def physical_solutions(prob, B=None, *, ranges: bool = True) -> PhysicalSet:
    """The exact physical solution set, visiting every combination of contact modes.

    ``B`` replaces the mapping's right-hand side (a load of the same problem);
    ``ranges=False`` only counts (``unique`` is then not computed for a continuum).
    """
    poly = _Polyhedra(prob, B, full=ranges)
    pieces = [pc for alpha in mode_patterns(prob) if (pc := poly.piece(alpha)) is not None]
    return _collect(poly, pieces)


def _collect(poly: _Polyhedra, pieces) -> PhysicalSet:
    seen = {}
    for pc in pieces:
        key = _key(_evaluate(poly.maps, pc.vertex))
        seen.setdefault(key, pc.vertex)
    continuum = any(not pc.point for pc in pieces)
    return PhysicalSet(tuple(seen.values()), continuum, _unique(poly, pieces))


def _unique(poly: _Polyhedra, pieces) -> dict:
    """Per quantity: one value over all pieces (True), several (False), undecided (None)."""
    if not pieces or not poly.full:
        return {}
    out = {}
    for name in (n for n in QUANTITIES if n in poly.maps.rows):
        lo_hi = [pc.ranges[name] for pc in pieces]
        unique = True
        for i in range(len(lo_hi[0])):
            lows = [r[i][0] for r in lo_hi]
            highs = [r[i][1] for r in lo_hi]
            if any(v is None for v in lows + highs) or min(lows) != max(highs):
                unique = False
        out[name] = unique
    if poly.maps.sign_sensitive and not out["reactions"]:
        # friction of an eliminated contact follows |N|, not linear in (x, y)
        out["tangential_reactions"] = out["accelerations"] = None
    return out


# -- a method's LCP solutions, seen physically -------------------------------------------
def by_physics(view, raw, solutions, info: dict):
    """Identify and count a method's solutions of a sticking problem by their physics.

    Parameters
    ----------
    view : ProblemView
    raw : BackendResult
    solutions : sequence of Solution
        The method's solutions, dressed (one per FoundSolution of ``raw``); their exact
        values in (2.3) are ``exact_w`` (x) and ``exact`` (y) when known.
    info : dict
        The method's info (extended with ``lcp_continuum`` and ``physical``).

    Returns
    -------
    (solutions, status, degenerate, unique, info)
    """
    prob = view.contact
    poly = _Polyhedra(prob)
    keyed = {}
    pieces = []
    for sol in solutions:
        xy = None if sol.exact is None else (sol.exact_w, sol.exact)
        if xy is None:  # no exact value: identify in floats (cannot decide continua)
            key = ("float",) + tuple(np.round(np.concatenate(
                [sol.reactions, sol.tangential_reactions]), 12))
            keyed.setdefault(key, sol)
            continue
        flat = tuple(_fq(v) for v in list(xy[0]) + list(xy[1]))
        values = _evaluate(poly.maps, flat)
        patterns = set(_compatible_patterns(prob, flat))
        if sol.pattern is not None:  # the method's pattern, in the mapping's pairs
            patterns.add(frozenset(sol.pattern))
        own = [pc for alpha in patterns if (pc := poly.piece(alpha)) is not None]
        pieces += own
        # The flags speak of the physics: a continuum only in the auxiliary split of an
        # open contact's tangential acceleration is one physical point.
        point = all(pc.point for pc in own)
        sol = dataclasses.replace(sol, continuum=not point,
                                  degenerate=not point or _physically_degenerate(prob, sol))
        keyed.setdefault(_key(values), sol)
    lcp_continuum = bool(raw.continuum or raw.status is Status.CONTINUUM)
    fallback = False
    reported_pieces = any(f.piece == "continuum" for f in raw.solutions)
    if lcp_continuum and raw.complete and not reported_pieces:
        # A continuum the method did not describe: find its pieces by visiting the modes.
        fallback = True
        extra = [pc for alpha in mode_patterns(prob) if (pc := poly.piece(alpha)) is not None]
        pieces += extra
        for pc in extra:
            key = _key(_evaluate(poly.maps, pc.vertex))
            if key not in keyed:
                keyed[key] = _solution_from(view, pc.vertex)
    continuum = any(not pc.point for pc in pieces)
    unique = _unique(poly, pieces) if pieces else {}
    sols = tuple(sorted(keyed.values(), key=lambda s: tuple(s.reactions) + tuple(
        s.tangential_reactions)))
    if raw.status in (Status.LIMIT_REACHED, Status.FAILED):
        status = raw.status
    else:
        status = Status.of(bool(sols), continuum=continuum)
    degenerate = continuum or any(_physically_degenerate(prob, s) for s in sols)
    info = dict(info)
    info["lcp_continuum"] = lcp_continuum
    info["physical"] = "modes visited exactly" if fallback else "closure of the found solutions"
    return sols, status, degenerate, unique, info


def _fq(v):
    from ..lcp.exact import fmpq_of

    return fmpq_of(v)


def _solution_from(view, xy):
    """A Solution for an exact point (x, y) of (2.3) found by the mode visit."""
    from .results import Solution

    prob = view.contact
    P = len(prob.pair_roles)
    xe, ye = list(xy[:P]), list(xy[P:])
    x = np.array([float(v) for v in xe]) + 0.0
    y = np.array([float(v) for v in ye]) + 0.0
    swap = view.solving_basis
    s = np.zeros(P, dtype=bool)
    s[list(swap)] = True
    z, w = np.where(s, x, y), np.where(s, y, x)
    extra = prob.physical(x, y, exact=(xe, ye))
    residual = max(prob.mapping().residual(x, y),
                   prob.residual(extra["reactions"], extra["gap_accelerations"],
                                 extra["accelerations"], extra["tangential_reactions"]))
    from ..lcp.exact import to_fraction

    return Solution(z=z, w=w, index=None, exact=tuple(to_fraction(v) for v in ye),
                    exact_w=tuple(to_fraction(v) for v in xe), degenerate=False, x=x, y=y,
                    residual=residual, **extra)


def _physically_degenerate(prob, sol) -> bool:
    """A contact on the boundary between two modes (N = gdd = 0; sticking at the edge of
    the cone with zero tangential acceleration)."""
    for j, name in enumerate(prob.contact_names):
        if prob.kinds[j] == "unilateral" and sol.reactions[j] == 0 \
                and sol.gap_accelerations[j] == 0:
            return True
        if j in prob.sticking and sol.modes[name] == "stick" and \
                abs(sol.tangential_reactions[j]) == prob.mechanics["mu"][j] * abs(sol.reactions[j]):
            return True
    return False


def modes_of(prob) -> tuple:
    """The modes a contact can be in: ("open", "stick", "slip") or ("open", "sliding")."""
    return tuple(("open", "stick", "slip") if j in prob.sticking else ("open", "sliding")
                 for j in range(prob.k))
