"""Every solution with the circular Coulomb cone at 3D sticking contacts, in contact space.

A 3D contact at rest with friction either stays open, sticks (zero tangential
acceleration, ``|T| <= mu N``) or starts to slip with maximal dissipation
(``T = -mu N a_t/|a_t|``, the direction unknown).  :func:`solve_cone` visits every
combination of modes (:mod:`ncopt.solvers._cone_data`) and returns every solution, each
exact (fmpq) where the data and the roots are rational and otherwise a rigorous ball,
with ``complete`` a proof that none was missed.

What is proven, by the number p of contacts that slip in a combination:

* p = 0 (open, stick, closed): the system is linear over Q and solved exactly; a
  singular one (static indeterminacy, e.g. a box on four corners) gives an affine set
  of reactions, decided by :mod:`ncopt.solvers._cone_feasible` (a proven continuum with
  the quantities that are unique, a proven empty set, or undecided at a threshold).
* p = 1: exact real algebraic geometry in one variable (:mod:`ncopt.solvers._cone_exact`):
  the consistent slip directions are the real roots of a univariate polynomial over Q
  (degree <= 4), isolated exactly, and every quantity is computed in the number field
  of its root, so every sign is decided exactly.  When every direction is consistent,
  intervals of directions are decided exactly (arcs of solutions).
* 2 <= p <= ``max_slipping`` (default 2): a branch and bound over the torus of slip
  angles with ball arithmetic (:mod:`ncopt.solvers._cone_boxes`): every box is either
  excluded (an inconsistent equation, a violated sign) or proven by the Krawczyk
  operator to hold exactly one solution.  A box that is neither at the smallest width
  (a singular or tangential solution: a threshold, or a continuum at a slip state)
  makes the answer incomplete, with the reason.
* any p >= 1, first: the combination is decided in acceleration space
  (:mod:`ncopt.solvers._cone_accel`): when the admissible accelerations force each slip
  direction onto a line (+- a known vector), the combination is a union of linear systems
  solved exactly; a contact that cannot slip there, or a relaxation (any friction in the
  cones) proven empty, excludes it.  Exact for any p, and unaffected by a continuum of
  reactions (static indeterminacy), since the directions come from the accelerations.
* any p >= 2, with ``motion_boxes``: a combination is proven empty by a branch and bound
  over the directions of its motion (:mod:`ncopt.solvers._cone_motion`: a sphere of
  dimension rho - 1, rho the rank of the slipping contacts' tangential accelerations,
  each box excluded by an exact Farkas certificate or an interval solve).
* p > ``max_slipping`` otherwise: solutions are searched (multistart Newton), verified (Krawczyk,
  or exactly at a rational direction) and returned with ``complete=False``.

First of all, the combinations are visited all-stick (and closed) first, then by number of
slipping and of open contacts, and at the first verified solution (exact, or a Krawczyk
ball holding exactly one) the exact proof that the problem has exactly one solution for
every force is tried (:mod:`ncopt.solvers.cone_uniqueness`, De Saxce's map strongly
monotone): when it holds that solution is the only one, the visit stops and the list is
complete (``complete_by``; ``uniqueness=False`` turns it off).  A robot standing at rest
is decided by one linear solve.

Reasons for ``complete=False`` are listed in ``reasons``.  ``degenerate`` says that a
perturbation of the data may change the count or the modes: a set could not be decided
(a threshold with indeterminacy, a box of slip angles neither excluded nor proven -- a
singular or tangential solution), a continuum was found (a singular system), or a
solution lies on the boundary between two modes of a contact (N = gdd = 0; sticking
exactly on the cone, |T| = mu |N|: :func:`~ncopt.solvers._cone_data.on_mode_boundary`).

Examples
--------
A particle of unit mass on a horizontal floor (n = z, t1 = x, t2 = y), mu = 1/2,
gravity 1 and a tangential push (3/10, 4/10), |F_t| = 1/2 <= mu N: it stays.

>>> from fractions import Fraction as Fr
>>> import numpy as np
>>> from ncopt.solvers.circular_cone import ConeProblem, solve_cone
>>> prob = ConeProblem(np.eye(3), np.zeros((3, 1)), [-1, Fr(3, 10), Fr(4, 10)],
...                    kinds=("unilateral",), sticking=(0,), mu=(Fr(1, 2),))
>>> sols = solve_cone(prob)
>>> sols.count, sols.complete, sols.solutions[0].modes
(1, True, ('stick',))
>>> sols.solutions[0].tangential
((-3/10, -2/5),)

References
----------
Ivanov (2003), (1.4)-(1.6); F. Pfeiffer, C. Glocker, *Multibody Dynamics with
Unilateral Contacts* (1996); J. J. Moreau (1988), maximal dissipation; R. Krawczyk,
"Newton-Algorithmen zur Bestimmung von Nullstellen mit Fehlerschranken", Computing 4
(1969).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .._common import validate as iv
from .._common.deadline import Deadline, TimeLimitReached
from .._common.frozen import FrozenMapping
from ..errors import ProblemError, UndecidedError
from ._cone_accel import relaxation_empty, solve_by_lines
from ._cone_data import (
    ConeProblem,
    build_system,
    combinations,
    on_mode_boundary,
    phys_layout,
    public_mode,
)
from ._cone_exact import solve_fixed, solve_one
from ._cone_field import top_exponent
from ._cone_motion import motion_excludes
from .cone_uniqueness import uniqueness_proof
from .results import Status

__all__ = ["ConeProblem", "ConeSolution", "ConeContinuum", "ConeSolutions", "solve_cone",
           "pyramid_mapping", "solve_combination", "likely_first",
           "QUANTITIES", "UNIQUENESS"]

#: ``ConeSolutions.complete_by`` when the list is complete by the uniqueness proof
UNIQUENESS = "uniqueness proof (cone_monotone)"

#: The physical quantities of a solution.
QUANTITIES = ("reactions", "tangential", "gap_accelerations", "tangential_accelerations")


@dataclass(frozen=True, eq=False, kw_only=True)
class ConeSolution:
    """One solution: reactions and accelerations in contact space, and the modes.

    Values are ``flint.fmpq`` (exact) or ``flint.arb`` (a rigorous enclosure).

    Attributes
    ----------
    modes : tuple of str
        Per contact: "open", "closed", "stick" or "slip".
    reactions : tuple
        N per contact.
    tangential : tuple of pairs
        T per sticking contact (components along its t1, t2).
    gap_accelerations : tuple
        gdd per contact.
    tangential_accelerations : tuple of pairs
        a_t per sticking contact.
    directions : mapping
        Slipping contact index -> its slip direction d (a unit pair; a_t = s d, T = -mu N d).
    outputs : mapping
        The problem's further quantities (``ConeProblem.outputs``).
    exact : bool
        Every value is an fmpq.
    """

    modes: tuple
    reactions: tuple
    tangential: tuple
    gap_accelerations: tuple
    tangential_accelerations: tuple
    directions: FrozenMapping
    outputs: FrozenMapping
    exact: bool

    def floats(self) -> dict:
        """Every quantity as floats (nearest doubles of the exact values or midpoints)."""
        from ..lcp.balls import midpoints

        out = {name: midpoints(np.array(getattr(self, name), dtype=object))
               for name in QUANTITIES}
        out["directions"] = {j: midpoints(np.array(d, dtype=object))
                             for j, d in self.directions.items()}
        for name, v in self.outputs.items():
            out[name] = midpoints(np.array(v, dtype=object))
        return out


@dataclass(frozen=True, eq=False, kw_only=True)
class ConeContinuum:
    """A continuum of solutions in one combination of modes.

    Attributes
    ----------
    modes : tuple of str
    point : ConeSolution
        A proven solution inside it (relative interior for ``kind == "affine"``).
    kind : {"affine", "arc"}
        "affine": the reactions fill an open subset of an affine set of ``dimension``
        (static indeterminacy: a convex set cut by the friction cones); "arc": the slip
        direction of one contact ranges over an arc (half-angle tangent in ``arc``).
    dimension : int
    unique : mapping
        Quantity name -> tuple of bools (per entry; pairs for tangential quantities): the
        entry has the same value on the whole continuum (decided exactly).
    arc : tuple or None
        ``(t_low, t_high)``: ends of the interval of t = tan(angle / 2) (None: infinite).
    """

    modes: tuple
    point: ConeSolution
    kind: str
    dimension: int
    unique: FrozenMapping
    arc: tuple | None = None


@dataclass(frozen=True, eq=False, kw_only=True)
class ConeSolutions:
    """Every solution found, and what is proven about the list.

    Attributes
    ----------
    problem : ConeProblem
    solutions : tuple of ConeSolution
        The isolated solutions.
    continua : tuple of ConeContinuum
    complete : bool
        True only when it is proven that no solution is missed.
    degenerate : bool
        A set of solutions could not be decided (see ``reasons``), a continuum was
        found, or a solution lies on the boundary between two modes of a contact (N =
        gdd = 0, or sticking exactly on the cone's edge): the count or the modes may
        change under a perturbation of the data (module notes).
    reasons : tuple of str
        Why the list is not complete or not decided.
    status : Status
    time : float
        Seconds.
    combinations : int
        Mode combinations visited.
    complete_by : str
        ``UNIQUENESS`` ("uniqueness proof (cone_monotone)") when ``complete`` holds
        because the problem is proven to have exactly one solution
        (:mod:`ncopt.solvers.cone_uniqueness`) and one verified solution was found (the
        other combinations were not visited); "" otherwise (complete by the visit of
        every combination, or not complete).
    uniqueness : str
        What the uniqueness proof gave: the statement proven, why it does not hold or
        does not apply, or why it was not tried.
    """

    problem: ConeProblem
    solutions: tuple
    continua: tuple
    complete: bool
    degenerate: bool
    reasons: tuple
    status: Status
    time: float
    combinations: int = 0
    complete_by: str = ""
    uniqueness: str = ""
    _unique: dict = field(default=None, repr=False)

    @property
    def count(self):
        """The number of solutions: ``math.inf`` when a continuum exists."""
        return math.inf if self.continua else len(self.solutions)

    def __len__(self):
        return len(self.solutions)

    def __iter__(self):
        return iter(self.solutions)

    def __getitem__(self, i):
        return self.solutions[i]

    @property
    def unique(self) -> FrozenMapping:
        """Quantity name -> True when it has one value over every solution (proven)."""
        return FrozenMapping(self._unique or {})

    @property
    def residual(self) -> float:
        """Worst residual (floats) of ``a = W r + H |N| + c`` and of the modes over every
        solution and continuum point, relative to the data's scale."""
        pts = list(self.solutions) + [c.point for c in self.continua]
        return max((residual_of(self.problem, s) for s in pts), default=0.0)

    def summary(self) -> str:
        head = (f"{self.count} solution(s), {len(self.continua)} continua, "
                f"complete={self.complete}, degenerate={self.degenerate}, "
                f"{self.combinations} mode combinations in {self.time:.3g} s")
        lines = [head] + ([f"  complete by the {self.complete_by}: {self.uniqueness}"]
                          if self.complete_by else [])
        for s in self.solutions:
            lines.append(f"  {s.modes}: N = {[round(float(v), 6) for v in s.reactions]}")
        for c in self.continua:
            lines.append(f"  continuum {c.kind} dim {c.dimension} {c.modes}")
        lines += [f"  reason: {r}" for r in self.reasons]
        return "\n".join(lines)


def residual_of(prob: ConeProblem, s: ConeSolution) -> float:
    """The float residual of one solution: equations, complementarity, cones, slip law.

    Scale-free: equation and acceleration errors are relative to the largest term of an
    equation (``|W||r|``, ``|H||N|``, ``|c|``, ``|a|``), force errors (the cone, the slip
    law) to the largest reaction, so scaling masses or forces by a power of two leaves
    it unchanged (norms by ``math.hypot``: no overflow at 1e300).  The exact values are
    first divided by powers of two (forces by that of the largest reaction,
    accelerations and W r by that of the largest acceleration term), so reactions of
    2^2000 or 2^-2000 (beyond the doubles) are measured as well as reactions of 1."""
    from flint import arb, fmpq

    from ..lcp.balls import midpoints

    def exact(values):
        return np.array(values, dtype=object).reshape(-1)

    Ne, Te = exact(s.reactions), exact(s.tangential)
    ge, ae = exact(s.gap_accelerations), exact(s.tangential_accelerations)
    kf = top_exponent(list(Ne) + list(Te)) or 0
    ka = max((k for k in (top_exponent(list(prob.c) + list(ge) + list(ae)),
                          _plus(top_exponent(list(prob.W.flat) + list(prob.H.flat)), kf))
              if k is not None), default=0)

    def scaled(values, k):
        two = fmpq(2) ** -k
        return midpoints(np.array([(v if isinstance(v, arb) else fmpq(v)) * two
                                   for v in np.asarray(values, dtype=object).flat],
                                  dtype=object)).reshape(np.shape(values))

    W, H, c = scaled(prob.W, ka - kf), scaled(prob.H, ka - kf), scaled(prob.c, ka)
    N, T, gdd, at = scaled(Ne, kf), scaled(Te, kf), scaled(ge, ka), scaled(ae, ka)
    r = np.concatenate([N, T])
    a = np.concatenate([gdd, at])
    fscale = float(np.abs(r).max(initial=0)) or 1.0
    rn, Nn = r / fscale, np.abs(N) / fscale
    terms = np.abs(W) @ np.abs(rn) * fscale + np.abs(H) @ Nn * fscale
    ascale = max(float(terms.max(initial=0)), float(np.abs(c).max(initial=0)),
                 float(np.abs(a).max(initial=0))) or 1.0
    err = float(np.abs((W @ rn) * (fscale / ascale) + (H @ Nn) * (fscale / ascale)
                       + c / ascale - a / ascale).max(initial=0))
    for j, _mode in enumerate(s.modes):
        if prob.kinds[j] == "unilateral":
            err = max(err, -min(N[j], 0) / fscale, -min(gdd[j], 0) / ascale,
                      abs((N[j] / fscale) * (gdd[j] / ascale)))
        else:
            err = max(err, abs(gdd[j]) / ascale)
    for u, j in enumerate(prob.sticking):
        mu = float(prob.mu[u])
        Tj, aj = T[2 * u:2 * u + 2] / fscale, at[2 * u:2 * u + 2] / ascale
        err = max(err, math.hypot(*Tj) - mu * abs(N[j]) / fscale)
        if s.modes[j] == "slip":
            d = aj / max(math.hypot(*aj), 1e-300)
            err = max(err, float(np.abs(Tj + mu * (abs(N[j]) / fscale) * d).max()))
        elif s.modes[j] == "stick":
            err = max(err, float(np.abs(aj).max()))
    return err


def _plus(k, d):
    return None if k is None else k + d


def solve_cone(prob: ConeProblem, *, time_limit: float | None = None,
               max_slipping: int = 2, motion_boxes: int = 0,
               uniqueness: bool = True) -> ConeSolutions:
    """Every solution of a contact problem with 3D sticking contacts (module notes).

    Parameters
    ----------
    prob : ConeProblem
    time_limit : float, optional
        Seconds; when reached the result has ``Status.LIMIT_REACHED`` and
        ``complete=False``.
    max_slipping : int
        The largest number of simultaneously slipping contacts whose combinations are
        solved with a completeness proof (>= 1; above 2 the branch and bound grows
        exponentially).  Beyond it, verified solutions are searched, not proven complete.
    motion_boxes : int
        0 (default): off.  Otherwise each combination with two or more free slip
        directions is first tried by the branch and bound over the directions of its
        motion (:mod:`ncopt.solvers._cone_motion`) with at most this many boxes: proven
        empty, or left to the other solvers.
    uniqueness : bool
        True (default): when the first verified solution is found, try the proof that the
        problem has exactly one solution (:func:`ncopt.solvers.cone_uniqueness.uniqueness_proof`,
        exact); when it holds, stop there with ``complete=True`` and ``complete_by`` set.
        The proof is decided for the exact data (a ConeProblem holds no balls); a
        continuum (W singular) or a problem with several solutions never passes it.
        False: visit every combination (for cross-checks).

    Returns
    -------
    ConeSolutions
    """
    if not isinstance(prob, ConeProblem):
        raise ProblemError(f"prob must be a ConeProblem, got {type(prob).__name__}")
    limit = iv.time_limit(time_limit)
    max_slipping = iv.integer("max_slipping", max_slipping, minimum=1)
    motion_boxes = iv.integer("motion_boxes", motion_boxes, minimum=0)
    uniqueness = iv.flag("uniqueness", uniqueness)
    start = time.perf_counter()
    deadline = Deadline(limit)
    # per combination (its index in the enumeration order): solutions, continua, reasons
    found_at, reasons_at = {}, {}
    degenerate, visited, stopped, tried = False, 0, False, not uniqueness
    complete_by, proof = "", ("not tried (uniqueness=False)" if not uniqueness else
                              "not tried: no verified solution was found")
    try:
        for index, combo in likely_first(prob):
            deadline.check()
            visited += 1
            system = build_system(prob, combo)
            found, why, incomplete = solve_combination(prob, system, deadline, max_slipping,
                                                       motion_boxes)
            sols, conts = [], []
            for f in found:
                undecided = _collect(prob, system, f, sols, conts)
                if undecided:
                    why = [*why, undecided]
            found_at[index] = (sols, conts)
            if why:
                degenerate |= not incomplete
            reasons_at[index] = [*why, incomplete] if incomplete else list(why)
            if not tried and sols:
                tried = True
                proof = "the time limit was reached while it was decided"
                evidence, proof = uniqueness_proof(prob, deadline)
                if evidence is not None and len(sols) == 1 and not conts and not any(
                        s or c for i, (s, c) in found_at.items() if i != index):
                    # exactly one solution exists (the proof) and this one is verified
                    proof = evidence.statement()
                    complete_by = UNIQUENESS
                    found_at, reasons_at, degenerate = {index: (sols, [])}, {}, False
                    break
    except TimeLimitReached:
        stopped = True
    if not tried and any(c for _s, c in found_at.values()):
        proof = ("not tried: a continuum of solutions was found (the reactions are not "
                 "unique), and no isolated solution")
    order = sorted(found_at)
    sols = [s for i in order for s in found_at[i][0]]
    conts = [c for i in order for c in found_at[i][1]]
    reasons = [r for i in sorted(reasons_at) for r in reasons_at[i]]
    if stopped:
        reasons.append(f"the time limit ({limit} s) was reached after {visited} mode "
                       "combinations")
    complete = not reasons
    # degenerate: also a continuum (a singular system) or a solution on the boundary
    # between two modes of a contact (the count may change under a perturbation)
    degenerate = degenerate or bool(conts) or any(on_mode_boundary(prob, s) for s in sols)
    status = Status.of(bool(sols or conts), stopped=stopped, continuum=bool(conts))
    return ConeSolutions(problem=prob, solutions=tuple(sols), continua=tuple(conts),
                         complete=complete, degenerate=degenerate, reasons=tuple(reasons),
                         status=status, time=time.perf_counter() - start, combinations=visited,
                         complete_by=complete_by if complete else "", uniqueness=proof,
                         _unique=_aggregate_unique(prob, sols, conts))


def likely_first(prob: ConeProblem):
    """``(index, combination)`` pairs of :func:`combinations` (index: its place there,
    which orders the answer), visited by number of slipping contacts, then of open
    contacts: all stick (or closed) first -- the mode of a system at rest, found by one
    exact linear solve -- so that with the uniqueness proof a system at rest finishes
    after one combination."""
    combos = list(enumerate(combinations(prob)))
    return sorted(combos, key=lambda ic: (sum(m.startswith("slip") for m in ic[1]),
                                          sum(m == "open" for m in ic[1])))


def solve_combination(prob, system, deadline, max_slipping: int = 2, motion_boxes: int = 0):
    """One mode combination (``build_system``): (verdicts, reasons undecided, reason
    incomplete).  The unit :func:`solve_cone` loops over; benchmarks time it."""
    p = len(system.free)
    try:
        if p == 0:
            return [solve_fixed(prob, system)], [], ""
        lined = solve_by_lines(prob, system, deadline)
        if lined is not None:  # directions forced by the kinematics, decided exactly
            return lined[0], [], ""
        if relaxation_empty(prob, system):  # not even with any friction in the cones
            return [], [], ""
        if p >= 2 and motion_boxes and motion_excludes(prob, system, deadline, motion_boxes):
            return [], [], ""
        if p == 1:
            found, why = solve_one(prob, system, deadline)
            return found, why, ""
        from ._cone_boxes import search_slipping, solve_slipping

        if p <= max_slipping:
            return solve_slipping(prob, system, deadline)
        found = search_slipping(prob, system, deadline)
        return found, [], (f"mode {system.combo}: {p} contacts slip (more than max_slipping = "
                           f"{max_slipping}): solutions were searched and verified, not "
                           "proven complete")
    except UndecidedError as exc:
        return [], [f"mode {system.combo}: {exc}"], ""


def _collect(prob, system, f, sols, conts) -> str:
    """Add a verdict's solution or continuum; the reason when it is undecided."""
    v = f.verdict
    if v.kind == "empty":
        return ""
    if v.kind == "undecided":
        return f"mode {system.combo}: {v.reason}"
    sol = _solution(prob, system, f.field, v.values, f.directions)
    if v.kind == "point":
        sols.append(sol)
        return ""
    unique = _unique_of(prob, system, v.varies)
    for name, (X, Y, _z) in (prob.outputs or {}).items():
        unique[name] = tuple(
            f.arc is None and not any(_output_varies(prob, system, f.field, X, Y, i, d)
                                      for d in v.directions) for i in range(X.shape[0]))
    conts.append(ConeContinuum(modes=sol.modes, point=sol,
                               kind="arc" if f.arc is not None else "affine",
                               dimension=v.dimension, unique=FrozenMapping(unique), arc=f.arc))
    return ""


def _output_value(prob, system, F, X, Y, i, q, constant=0):
    """Row i of ``X r + Y |N| + z`` at the physical values q (|N| = sigma N in a mode)."""
    k, m = prob.k, prob.m
    lay = phys_layout(prob, system.slipping)
    r = q[lay["N"]:lay["N"] + k] + q[lay["T"]:lay["T"] + 2 * m]
    acc = F.coerce(constant)
    for col, x in enumerate(r):
        if X[i, col] != 0:
            acc = acc + X[i, col] * x
    for j in range(k):
        if Y[i, j] != 0:
            acc = acc + Y[i, j] * system.sigma[j] * q[lay["N"] + j]
    return acc


def _output_varies(prob, system, F, X, Y, i, direction) -> bool:
    return not F.is_zero(_output_value(prob, system, F, X, Y, i, direction))


def _solution(prob, system, F, q, directions) -> ConeSolution:
    lay = phys_layout(prob, system.slipping)
    k, m = prob.k, prob.m
    vals = [F.value(x) for x in q]
    N = tuple(vals[lay["N"]:lay["N"] + k])
    T = tuple(tuple(vals[lay["T"] + 2 * u:lay["T"] + 2 * u + 2]) for u in range(m))
    gdd = tuple(vals[lay["gdd"]:lay["gdd"] + k])
    at = tuple(tuple(vals[lay["at"] + 2 * u:lay["at"] + 2 * u + 2]) for u in range(m))
    dirs = {j: (F.value(d[0]), F.value(d[1])) for j, d in directions.items()}
    outputs = {name: tuple(F.value(_output_value(prob, system, F, X, Y, i, q, z[i]))
                           for i in range(len(z)))
               for name, (X, Y, z) in (prob.outputs or {}).items()}
    from ..lcp.balls import all_exact

    exact = all_exact(list(vals)) and all(all_exact(list(d)) for d in dirs.values())
    return ConeSolution(modes=tuple(public_mode(mode) for mode in system.combo), reactions=N,
                        tangential=T, gap_accelerations=gdd, tangential_accelerations=at,
                        directions=FrozenMapping(dirs), outputs=FrozenMapping(outputs),
                        exact=exact)


def _unique_of(prob, system, varies) -> FrozenMapping:
    lay = phys_layout(prob, system.slipping)
    k, m = prob.k, prob.m
    fixed = [not v for v in varies]
    return dict({
        "reactions": tuple(fixed[lay["N"]:lay["N"] + k]),
        "tangential": tuple(tuple(fixed[lay["T"] + 2 * u:lay["T"] + 2 * u + 2])
                            for u in range(m)),
        "gap_accelerations": tuple(fixed[lay["gdd"]:lay["gdd"] + k]),
        "tangential_accelerations": tuple(tuple(fixed[lay["at"] + 2 * u:lay["at"] + 2 * u + 2])
                                          for u in range(m))})


def _same(a, b) -> bool:
    from ..lcp.balls import is_exact

    return is_exact(a) and is_exact(b) and a == b


def _flat(x):
    if isinstance(x, tuple):
        return [v for e in x for v in _flat(e)]
    return [x]


def _aggregate_unique(prob, sols, conts) -> dict:
    """Quantity -> proven to have one value over the whole solution set."""
    if not sols and not conts:
        return {}
    names = list(QUANTITIES) + list(prob.outputs or {})
    out = {}
    for name in names:
        if len(conts) > 1 or (conts and sols):
            out[name] = False  # distinct pieces differ in their modes; be conservative
            continue
        if conts:
            c = conts[0]
            out[name] = all(_flat(c.unique[name])) if name in c.unique else False
            continue
        ref = _flat(getattr(sols[0], name, None) if name in QUANTITIES else sols[0].outputs[name])
        out[name] = all(all(_same(a, b) for a, b in zip(
            ref, _flat(getattr(s, name) if name in QUANTITIES else s.outputs[name]),
            strict=True)) for s in sols[1:])
    return out


def pyramid_mapping(prob: ConeProblem, edges: int):
    """The pyramid approximation with ``edges`` generators (see
    :mod:`ncopt.solvers._cone_pyramid`): a :class:`Pyramid` whose ``mapping`` every
    method of :func:`ncopt.solve` accepts and whose ``physics(x, y)`` maps a solution
    back to reactions, accelerations, modes and slip directions."""
    from ._cone_pyramid import pyramid_mapping as build

    return build(prob, edges)
