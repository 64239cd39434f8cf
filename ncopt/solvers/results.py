"""Results of :func:`ncopt.solve`: every solution, mapped back to what was solved.

A :class:`Solutions` keeps a reference to the problem it solved; its ``residual``
and every solution's ``w``, reactions and accelerations are recomputed from that
problem, not copied from the method (qpsolvers' ``Solution.primal_residual`` idea).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from .lazy import (
    LAZY_RECORD,
    Deferred,
    LazyField,
    PendingField,
    assembler,
    resolve_pending,
    resolve_record,
)

__all__ = ["Solution", "Solutions", "Physics", "Status", "Deferred", "LAZY_RECORD",
           "PENDING_SOLUTIONS", "resolve_record", "assembler"]


class Status(Enum):
    """What happened when a method ran.

    Backends map their native codes onto these (the way cvxpy's STATUS_MAP does).
    """

    #: At least one solution was found (see ``complete`` for whether all were).
    SOLVED = "solved"
    #: No solution was found; with ``complete`` this is a proof that none exists.
    NO_SOLUTION = "no_solution"
    #: A continuum of solutions exists (``count`` is ``math.inf``).
    CONTINUUM = "continuum"
    #: A time, iteration or size limit stopped the method; the list may be partial.
    LIMIT_REACHED = "limit_reached"
    #: The method failed numerically (e.g. a ray termination or a non-converged solve).
    FAILED = "failed"

    @classmethod
    def of(cls, found: bool, *, stopped: bool = False, failed: bool = False,
           continuum: bool = False) -> Status:
        """The status of a search, in order of precedence: stopped, failed, continuum."""
        if stopped:
            return cls.LIMIT_REACHED
        if failed:
            return cls.FAILED
        if continuum:
            return cls.CONTINUUM
        return cls.SOLVED if found else cls.NO_SOLUTION


_VECTORS = ("z", "w", "x", "y", "reactions", "tangential_reactions", "gap_accelerations",
            "accelerations")


def _fmt_vector(v, labels=None) -> str:
    def num(t):
        t = float(t)
        return "0" if t == 0 else f"{t:.6g}"
    if labels:
        return ", ".join(f"{n} = {num(t)}" for n, t in zip(labels, v, strict=True))
    return "(" + ", ".join(num(t) for t in v) + ")"


@dataclass(frozen=True, eq=False, kw_only=True)
class Physics:
    """The physics of one solution of a contact problem: what (x, y) of (2.3) means.

    Computed by the problem's one physics map (:mod:`ncopt.mechanics.physics`), exactly
    from the exact solution and rounded once, so an acceleration that is exactly zero is
    0.0 (a contact at rest).

    Attributes
    ----------
    reactions : ndarray
        Normal reactions N_j for every contact, in the scene's contact order (signed for
        bilateral contacts; eliminated frictionless contacts included).
    tangential_reactions : ndarray or None
        Tangential (friction) reactions along each contact's tangent: the unknown F of a
        sticking contact, ``-mu sign(v) |N|`` of a sliding one, 0 without friction
        (None for scenes given in contact space).
    gap_accelerations : ndarray
        Second derivatives of the gaps, ``gdd = G N + H |N| + c``.
    accelerations : ndarray or None
        Generalized accelerations ``qdd`` (Newton: ``C qdd = Q - h + J^T N + T^T F``;
        None for scenes given in contact space).
    modes : dict
        Contact name -> ``"open"`` (N = 0), ``"stick"`` (zero slip, stays at rest),
        ``"slip"`` (zero slip, starts to slip), ``"sliding"`` (already sliding, or
        frictionless and closed).
    """

    reactions: np.ndarray | None = None
    tangential_reactions: np.ndarray | None = None
    gap_accelerations: np.ndarray | None = None
    accelerations: np.ndarray | None = None
    modes: dict | None = None


def _physics_property(name: str, doc: str) -> property:
    def get(self):
        p = self.physics
        return None if p is None else getattr(p, name)
    get.__name__ = name
    return property(get, doc=doc)


@dataclass(frozen=True, eq=False, kw_only=True)
class Solution:
    """One solution of the fundamental problem.

    Attributes
    ----------
    z, w : ndarray
        The LCP variables (``w = M z + q``); for a defining mapping or a contact problem
        ``z = y`` and ``w = x`` of (2.3).  The float rounding of the exact values; an
        entry beyond the float range is ``inf`` (or 0 when it underflows) and
        ``out_of_range`` is set.
    index : int or None
        ``sign det M_aa`` on the support a of z (the solution's index); 0 when that
        submatrix is singular, None when the method does not know (decided for the
        exact data on first access when the method verified the solution without it).
    exact : tuple of Fraction or None
        The exact rational z when the method decided it exactly (computed on first
        access when the method verified the solution without rationals).
    degenerate : bool
        Some pair has ``z_i = w_i = 0`` (the load lies on a cone boundary).
    x, y : ndarray or None
        The complementary variables of (2.3) (None for a plain LCP).
    physics : Physics or None
        Reactions, tangential reactions, gap accelerations, accelerations and modes of
        a solution of a ContactProblem (None for a plain LCP or mapping); computed
        exactly from the exact solution and rounded once -- on first access when the
        exact solution is itself deferred.  ``reactions``, ``tangential_reactions``,
        ``gap_accelerations``, ``accelerations`` and ``modes`` read it (None without
        it).
    residual : float
        Relative residual recomputed from the problem (0 for an exact solution; for
        an out-of-range solution it is computed on the exact values; with deferred
        physics, on the physics computed in floats from x and y).
    exact_w : tuple of Fraction or None
        The exact ``w = M z + q`` (``x`` of (2.3)), alongside ``exact``.
    pattern : tuple of int or None
        The complementary pattern the solution was decided in (0-based pairs): z is
        supported in it and w vanishes on it.  None when the method does not know.
    continuum : bool
        The solution is one exact vertex of a continuum of solutions carried by
        ``pattern`` (see ``Solutions.status``).
    out_of_range : bool
        Some entry of the exact z or w is too large (or too small, but nonzero) for a
        float: the float fields show ``inf`` (or 0) there; ``exact`` and ``exact_w``
        are the answer.
    """

    z: np.ndarray
    w: np.ndarray
    # (the LAZY_RECORD of a float-verified solution computes (exact, exact_w, index))
    index: int | None = LazyField("index", part=2)
    exact: tuple | None = LazyField("exact", part=0)
    degenerate: bool = False
    x: np.ndarray | None = None
    y: np.ndarray | None = None
    # the physics of a float-verified solution is computed exactly on first read
    physics: Physics | None = LazyField("physics")
    residual: float = 0.0
    exact_w: tuple | None = LazyField("exact_w", part=1)
    pattern: tuple[int, ...] | None = None
    continuum: bool = False
    out_of_range: bool = False

    reactions = _physics_property("reactions", "``physics.reactions`` (None without physics).")
    tangential_reactions = _physics_property(
        "tangential_reactions", "``physics.tangential_reactions`` (None without physics).")
    gap_accelerations = _physics_property(
        "gap_accelerations", "``physics.gap_accelerations`` (None without physics).")
    accelerations = _physics_property(
        "accelerations", "``physics.accelerations`` (None without physics).")
    modes = _physics_property("modes", "``physics.modes`` (None without physics).")

    def as_dict(self, names: dict | None = None) -> dict:
        """Strict-JSON view (see :mod:`ncopt._common.strict_json`).

        ``names`` maps a vector's name (``"z"``, ``"reactions"``, ...) to the names of
        its entries (``ContactProblem.labels()``); a vector with names becomes a
        ``{name: value}`` mapping, one without a list.  Exact values are ``"p/q"``
        strings in ``exact_z`` and ``exact_w``; float entries beyond the float range are
        ``null`` (then ``out_of_range`` is true).  The pattern is 0-based, beside the
        pair names.
        """
        from .._common.strict_json import exact_vector, finite_or_none, indexed

        names = names or {}
        out: dict = {}
        for key in _VECTORS:
            v = getattr(self, key)
            if v is None:
                out[key] = None
                continue
            vals = [finite_or_none(t) for t in v]
            labels = names.get(key)
            out[key] = dict(zip(map(str, labels), vals, strict=True)) if labels else vals
        out["exact_z"] = exact_vector(self.exact)
        out["exact_w"] = exact_vector(self.exact_w)
        out["modes"] = None if self.modes is None else dict(self.modes)
        out["index"] = self.index
        out["pattern"] = None if self.pattern is None else indexed(self.pattern,
                                                                   names.get("z"))
        out["degenerate"] = bool(self.degenerate)
        out["continuum"] = bool(self.continuum)
        out["out_of_range"] = bool(self.out_of_range)
        out["residual"] = finite_or_none(self.residual)
        return out

    def summary(self, names: dict | None = None) -> str:
        """One line: the solution (reactions for a contact problem, else z and w) and
        its index, pattern and flags."""
        names = names or {}
        if self.reactions is not None:
            what = f"reactions {_fmt_vector(self.reactions, names.get('reactions'))}"
        else:
            what = (f"z = {_fmt_vector(self.z, names.get('z'))}; "
                    f"w = {_fmt_vector(self.w, names.get('w'))}")
        idx = {1: "+1", -1: "-1", 0: "0 (singular basis)", None: "unknown"}[self.index]
        parts = [what, f"index {idx}"]
        if self.modes is not None:
            parts.insert(1, "modes " + ", ".join(f"{c}: {m}" for c, m in self.modes.items()))
        if self.pattern is not None:
            pn = names.get("z")
            parts.append("pattern {" + ", ".join(str(pn[i]) if pn else str(i)
                                                  for i in self.pattern) + "}")
        flags = [f for f, on in (("degenerate", self.degenerate),
                                 ("vertex of a continuum", self.continuum),
                                 ("beyond the float range: see exact", self.out_of_range)) if on]
        return "; ".join(parts + flags)

    def __repr__(self) -> str:
        return f"<Solution: {self.summary()}>"

    def __getstate__(self):
        # a pickled (or copied) solution carries its deferred record's values, not the
        # function and the problem that compute them
        resolve_record(self)
        return self.__dict__


_DEFAULT_MESSAGES = {
    Status.LIMIT_REACHED: "a time, iteration or size limit stopped the method; the list "
                          "may be partial",
    Status.FAILED: "the method failed without a verified solution",
}


def _jsonable(x):
    """:func:`ncopt._common.strict_json.plain`, with anything JSON cannot hold written as its
    repr."""
    from .._common.strict_json import plain

    x = plain(x)
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_jsonable(v) for v in x]
    if x is None or isinstance(x, bool | int | float | str):
        return x
    return repr(x)


@dataclass(frozen=True, eq=False, kw_only=True)
class Solutions:
    """Every solution a method found, and what it can promise about the list.

    Attributes
    ----------
    problem : LCP, DefiningMapping or ContactProblem
        What was solved (the object passed to :func:`ncopt.solve`).
    lcp : LCP
        The LCP the method worked on.
    method : str
        The method that ran (for ``method="auto"``, the one it chose; ``info["auto"]``
        says why).
    status : Status
    solutions : tuple of Solution
        Distinct solutions (each point once), sorted by z.  For a continuum, the points
        the method found on it (vertices of ``pieces``); ``pieces`` describes it whole.
    complete : bool
        True only when the method proves no solution was missed.
    degenerate : bool
        A singular principal submatrix was met, or a solution has a pair with
        ``z_i = w_i = 0``: the count-parity and degree facts need not hold.  Which
        singular bases are "met" depends on the method: enumeration visits every
        basis, the MILP only those its search reaches, so the flag can differ between
        methods while counts and solutions agree.  For 3D contacts at rest (the
        circular cone, no LCP): a solution on the boundary between two modes of a
        contact (N = gdd = 0, or sticking exactly on its cone), a root the mode visit
        could not separate (a singular or tangential solution), or a continuum -- where
        a perturbation may change the modes or the count.
    time : float
        Wall-clock seconds spent by the method.
    info : dict
        Method-specific statistics (nodes visited, exact checks, ...); ``"message"``
        says why when a method failed or stopped.
    unique : dict or None
        For a contact problem with sticking contacts: physical quantity
        (``"reactions"``, ``"tangential_reactions"``, ``"gap_accelerations"``,
        ``"accelerations"``) -> True when it has one value over every solution found,
        False when several, None when undecided -- e.g. a statically indeterminate
        body has a continuum of reactions and unique accelerations.  None otherwise.
    pieces : tuple of Piece
        For an infinite solution set: its maximal convex pieces (no piece inside
        another), each with exact ``vertices`` and ``rays``, ``pattern``, ``dimension``
        and one :class:`Solution` per vertex (:mod:`ncopt.solvers.continua`); an
        isolated solution of such a set is a 0-dimensional piece, so the pieces cover
        every solution found.  In the variables of ``Solution.z`` and ``Solution.w``
        (the LCP's pairs, also for a contact problem, whose physical solutions may be
        fewer: see ``unique``).  ``()`` when the set is finite (then ``solutions`` is
        all of it) or no continuum was found.
    components : tuple of Component
        The connected components of the union of ``pieces`` (pieces that share a point
        share a vertex, decided exactly).
    pieces_complete : bool
        True when ``pieces`` is proven to be every maximal piece of the solution set
        (``()`` proven for a finite one): the method proves its list ``complete`` and
        the description ran to its end (``info["pieces"]`` has its counts and, when
        cut short, why).  A method without that proof gives the pieces of the
        components through the solutions it found.
    """

    problem: object
    lcp: object
    method: str
    status: Status
    solutions: tuple[Solution, ...]
    complete: bool
    degenerate: bool
    time: float
    info: dict = field(default_factory=dict)
    unique: dict | None = None
    pieces: tuple = ()
    components: tuple = ()
    pieces_complete: bool = False

    @property
    def count(self) -> int | float:
        """Number of distinct solutions, ``math.inf`` for a continuum."""
        return math.inf if self.status is Status.CONTINUUM else len(self.solutions)

    @property
    def residual(self) -> float:
        """Worst relative residual over all solutions, recomputed from ``problem``."""
        return max((s.residual for s in self.solutions), default=0.0)

    @property
    def message(self) -> str | None:
        """Why the method failed or stopped (``info["message"]``), None when it ran
        to its end."""
        msg = self.info.get("message")
        if isinstance(msg, str) and msg:
            return msg
        return _DEFAULT_MESSAGES.get(self.status)

    def _labels(self) -> dict:
        from ..lcp.view import as_problem

        contact = as_problem(self.problem).contact
        return {} if contact is None else contact.labels()

    def __len__(self) -> int:
        return len(self.solutions)

    def __iter__(self):
        return iter(self.solutions)

    def __getitem__(self, i) -> Solution:
        return self.solutions[i]

    def as_dict(self) -> dict:
        """Strict-JSON view (see :mod:`ncopt._common.strict_json`): status, count (``null`` with
        ``"continuum": true`` for a continuum), completeness, the message of a failed
        or stopped method, every solution (:meth:`Solution.as_dict`, vectors by contact
        name for a contact problem) and ``info`` made JSON-safe.

        Examples
        --------
        >>> import ncopt
        >>> d = ncopt.solve(ncopt.LCP([[-1.0]], [1.0])).as_dict()
        >>> d["count"], d["complete"], [s["exact_z"] for s in d["solutions"]]
        (2, True, [['0'], ['1']])
        """
        from .._common.strict_json import finite_or_none
        from ..lcp.view import as_problem

        labels = self._labels()
        continuum = self.count == math.inf
        return {
            "method": self.method,
            "auto": self.info.get("auto"),
            "status": self.status.value,
            "count": None if continuum else int(self.count),
            "continuum": continuum,
            "complete": bool(self.complete),
            "degenerate": bool(self.degenerate),
            "residual": finite_or_none(self.residual),
            "time": finite_or_none(self.time),
            "k": as_problem(self.problem).k,
            "contacts": None if not labels.get("z") else [str(n) for n in labels["z"]],
            "message": self.message,
            "solutions": [s.as_dict(labels) for s in self.solutions],
            "unique": None if self.unique is None else dict(self.unique),
            "pieces": [p.as_dict(labels) for p in self.pieces],
            "components": [c.as_dict() for c in self.components],
            "pieces_complete": bool(self.pieces_complete),
            "info": _jsonable(self.info),
        }

    def summary(self, *, pieces: bool = False) -> str:
        """One line: how many solutions (for a continuum, how many pieces of which
        dimensions in how many components), whether that is proven, and why a method
        stopped or failed; with ``pieces=True`` also every piece (its vertices, rays and
        what varies over it) and every component, a few lines each, and for a contact
        problem which physical quantities are unique over every solution (``unique``).

        Examples
        --------
        >>> import ncopt
        >>> ncopt.solve(ncopt.LCP([[2.0]], [-1.0])).summary()[:29]
        '1 solution (complete; method '
        """
        head = self._head()
        if not (pieces and self.pieces):
            return head
        labels = self._labels()
        lines = [head]
        lines += [f"piece {i}: {p.summary(labels)}" for i, p in enumerate(self.pieces, 1)]
        lines += [f"component {i}: {c.summary()}" for i, c in enumerate(self.components, 1)]
        if self.unique:
            words = {True: "unique", False: "vary", None: "undecided"}
            lines.append("over every solution: " + ", ".join(
                f"{q.replace('_', ' ')} {words[u]}" for q, u in self.unique.items()))
        return "\n".join(lines)

    def _pieces_text(self) -> str:
        """``3 pieces (2 of dimension 1, 1 of dimension 0) in 2 components, all of
        them``."""
        from collections import Counter

        n, c = len(self.pieces), len(self.components)
        dims = sorted(Counter(p.dimension for p in self.pieces).items(), reverse=True)
        if len(dims) == 1:
            dims_text = f"dimension {dims[0][0]}"
        else:
            dims_text = ", ".join(f"{m} of dimension {d}" for d, m in dims)
        whole = "all of them" if self.pieces_complete else "NOT proven to be all"
        return (f"{n} piece{'s' if n != 1 else ''} ({dims_text}) "
                f"in {c} component{'s' if c != 1 else ''}, {whole}")

    def _head(self) -> str:
        n = len(self.solutions)
        chosen = " (auto)" if "auto" in self.info else ""
        tail = f"method {self.method}{chosen}, {self.time:.3g} s"
        proven = "complete" if self.complete else "NOT proven complete"
        if self.status is Status.CONTINUUM:
            if self.pieces:
                what = self._pieces_text()
            else:
                why = (self.info.get("pieces") or {}).get("message") or "not described"
                what = f"{n} solution{'s' if n != 1 else ''} found on it; pieces: {why}"
            return f"infinitely many solutions (a continuum: {what}; {proven}; {tail})"
        noun = f"{n} solution{'s' if n != 1 else ''}"
        if self.status in (Status.FAILED, Status.LIMIT_REACHED):
            found = f"{noun} found" if n else "no solution found"
            return f"{found} ({self.status.value}: {self.message}; {tail})"
        flags = [proven]
        if self.degenerate:
            flags.append("degenerate")
        if self.pieces:  # a physical point whose LCP variables form a continuum
            flags.append(f"its LCP variables form a continuum: {self._pieces_text()}")
        return f"{noun} ({', '.join(flags)}; {tail})"

    def __repr__(self) -> str:
        return f"<Solutions: {self.summary()}>"

    def __getstate__(self):
        # a pickled (or copied) result carries its solutions, not a pending record
        resolve_pending(self)
        return self.__dict__


#: The key of a :class:`Solutions`' ``__dict__`` that holds its pending ``solutions``,
#: ``(fn, *args)``: Lemke's lean path builds the :class:`Solution` only when it is read.
PENDING_SOLUTIONS = "_pending_solutions"
Solutions.solutions = PendingField("solutions", PENDING_SOLUTIONS)
