"""Problems with sticking contacts over every physical load: the criterion, the count
spectrum and the worst loads, decided exactly.

Why not the principal-minor criterion
-------------------------------------
The LCP of a sticking contact (:mod:`ncopt.mechanics.reduction`) is never a P-matrix: the
pair ``(kappa, aT-)`` has ``kappa = 2 mu |N| - lambda``, which does not depend on aT-,
so its diagonal entry is 0.  Its loads are not all physical either: the row of kappa
carries no load (B = 0 there) whatever forces act, and two sticking contacts of one
body see one tangential load.  So for these problems ncopt certifies the statement a
user means:

    **For every applied force** (every load B of the mapping (2.3) that forces can
    produce -- the physical load space), **the fundamental problem has exactly one
    solution**: one value of the reactions N, F and hence of the accelerations.

Loads and modes
---------------
Applied forces Q give the contact-space loads ``c = Jf C^-1 (Q - h) + bias``: the span of
the columns of ``Jf = [J; T_K]`` and of the bias; mapped to (2.3) (Schur complement of
the eliminated contacts, 0 on the kappa rows) they span the physical load space
``B = V t``, t in R^d (:mod:`ncopt.mechanics.loads`, the problem view's ``load_space``).
In one combination of contact modes (open, stick, slip forwards or backwards; closed or
open; pushed or pulled -- :mod:`ncopt.solvers.physical`) the solution solves a square
linear system; where that system is nonsingular its solution is
``v = S t`` and it exists on the polyhedral cone ``S_i t >= 0`` (sign-constrained i).
On each open cell of the arrangement of all these facet hyperplanes the number of
physical solutions is constant: it is counted exactly at one rational point of every
cell (the cells of any dimension d come from the one arrangement engine,
:func:`ncopt.analysis.hyperplanes.central_cells`, within its cell bound and the time
limit), which gives the count spectrum, a load with no solution and a load with the
most.  Two modes can still share a solution value only on a lower-dimensional set:
for every pair of modes an exact LP decides whether their cones meet where their
solutions differ (the algorithm: :mod:`._physical_modes`).  A mode whose system is
singular (static indeterminacy; a contact exactly at its bound mu = a / |b|) has no
``S``: when it can hold only on a proper subspace of loads, one hyperplane of the
arrangement holds that subspace (no open cell meets it), and exact LPs over its own
unknowns look for a continuum in it or for another mode's different solution beside
it; when it can hold on a full-dimensional set the cells do not see it, and only a
witness decides.  The answer is True
when every cell counts one solution and no pair of modes differs where both hold;
False with a load anyone can re-check (:meth:`ncopt.Certificate.verify` solves it
again by the exact mode visit); None when undecided (the time limit, or more cells than
the bound and no witness among the sampled loads, or a singular mode on a
full-dimensional set of loads).  A witness found by the LPs also carries two exact
solutions of (2.3) with different reactions.  The answer is the one
:class:`~ncopt.Certificate` with ``criterion`` ``Criterion.PHYSICAL``, method
``Method.PHYSICAL_MODES`` and a :class:`~ncopt.Witness` whose physical fields (``rhs``,
``count``, ``forces``, ``solved``) are set.

Examples
--------
The rod released from rest (``problems/rod_at_rest.py``) is uniquely solvable for every
applied force below the sliding rod's Painleve bound (1 + 3 cos^2) / (3 sin cos), about
1.34 at theta = 1.1; above it some pull has three solutions:

>>> import ncopt
>>> rod = ncopt.load_scene("problems/rod_at_rest.py")
>>> ncopt.certify(rod.problem(theta=1.1, mu=1.3)).is_p
True
>>> cert = ncopt.certify(rod.problem(theta=1.1, mu=2.0))
>>> cert.is_p, cert.witness.count, cert.verify()
(False, 3, True)

References
----------
Ivanov (2003), Proposition 1 (the sliding case this replaces); Pfeiffer and Glocker
(1996), ch. 5.
"""

from __future__ import annotations

import time

import numpy as np

from ...lcp.view import Criterion
from ._physical_modes import (
    count_cells,
    face_witness,
    margin,
    mode_analysis,
    recount,
    singular_witness,
)
from .methods import Method
from .results import Certificate, PhysicalSpectrum, Witness

__all__ = ["certify_physical", "physical_spectrum", "load_witness", "physical_count",
           "load_margin", "STATEMENT"]

#: The statement the physical criterion certifies.
STATEMENT = ("for every applied force (every load of the mapping (2.3) in the physical load "
             "space), exactly one solution: one value of the normal and tangential reactions, "
             "hence of the accelerations")


def load_witness(prob, t, B, count, points=None) -> Witness:
    """The :class:`~ncopt.Witness` of a physical load ``B = V t`` with ``count``
    solutions: the applied forces that make it and :func:`ncopt.solve` of them; with
    ``points``, two exact solutions ``(x, y)`` of (2.3) at B with different reactions
    (its ``solutions``, ``z = y`` and ``w = x``)."""
    from ...lcp.exact import to_fraction
    from ...solvers import solve
    from .results import WitnessSolution

    exact = tuple(to_fraction(v) for v in B)
    Q = prob.load_space().forces(t)
    forces = solved = None
    if Q is not None:
        forces = np.array([float(v) for v in Q])
        solved = solve(prob.with_forces(Q))  # the exact forces: the same mechanism
    sols = None if points is None else tuple(
        WitnessSolution(exact_z=tuple(to_fraction(v) for v in y),
                        exact_w=tuple(to_fraction(v) for v in x)) for x, y in points)
    return Witness(rhs=np.array([float(v) for v in exact]), exact_rhs=exact, count=count,
                   forces=forces, solved=solved, coordinates=tuple(t), solutions=sols)


def physical_spectrum(prob, *, deadline=None, progress: bool = False) -> PhysicalSpectrum:
    """The physical count spectrum of a problem with sticking contacts (module notes).

    Cut short by ``deadline`` (or by the cell bound), ``counts`` is None and ``notes``
    say why; the witnesses found until then are kept.
    """
    raw = count_cells(prob, deadline=deadline, progress=progress)
    return _spectrum(prob, raw)


def _spectrum(prob, raw) -> PhysicalSpectrum:
    notes = list(raw.notes) + ([raw.stopped] if raw.stopped else [])
    complete = raw.enumerated and raw.stopped is None
    return PhysicalSpectrum(
        counts=tuple(sorted(raw.counts)) if complete else None, exact=raw.exact,
        dimension=raw.dimension,
        no_solution=None if raw.none is None else load_witness(prob, *raw.none[:3]),
        most=None if raw.most is None else load_witness(prob, *raw.most[:3]),
        notes=tuple(notes))


def certify_physical(view, *, deadline=None, progress: bool = False) -> Certificate:
    """:func:`ncopt.certify` for the physical criterion (``view.criterion`` is
    ``Criterion.PHYSICAL``): the cells' counts, then the modes' common faces.

    A run cut short by ``deadline`` is undecided (``is_p`` None, the reason says so)
    unless a load with 0 or several solutions was already found: that is a proof.
    """
    from ..._common.deadline import TimeLimitReached

    t0 = time.perf_counter()
    prob = view.contact
    spec = physical_spectrum(prob, deadline=deadline, progress=progress)
    notes = list(spec.notes)

    def done(is_p, witness, head):
        return Certificate(problem=view.source, is_p=is_p, method=Method.PHYSICAL_MODES,
                           reason="; ".join([head] + notes), k=view.k,
                           criterion=Criterion.PHYSICAL, witness=witness,
                           pair_names=view.pair_names, spectrum=spec, notes=tuple(notes),
                           info={"dimension": spec.dimension},
                           time=time.perf_counter() - t0)

    witness = spec.no_solution or spec.most
    if witness is not None:
        return done(False, witness, f"the witness applied force has {_many(witness.count)}")
    # Every cell counted (all of them with one solution): two modes may still differ on
    # a common face, and a mode with a singular system (not seen by the cells) may hold a
    # continuum or another solution on its loads; exact LPs look for both.
    singular = not spec.exact and spec.counts is not None
    if not spec.exact and not singular:
        if not notes:
            notes.append("every examined load has one solution, but not every region of "
                         "loads was examined")
        return done(None, None, "undecided whether every applied force gives exactly one "
                                "physical solution")
    try:
        found = face_witness(prob, deadline) or singular_witness(prob, deadline)
    except TimeLimitReached as e:
        notes.append(f"the time limit of {e.args[0]:g} s was reached while the modes' "
                     "common faces were examined")
        return done(None, None, "undecided whether every applied force gives exactly one "
                                "physical solution")
    if found is not None:
        w = load_witness(prob, *found)
        _note_resolve(w, notes)
        return done(False, w, f"the witness applied force has {_many(w.count)}")
    if singular:  # the cells may not see the singular modes' regions: not a proof
        notes += ["no load where a singular mode holds with two physical values (a "
                  "continuum) or beside another mode's different solution",
                  "every examined load has one solution, but not every region of loads "
                  "was examined"]
        return done(None, None, "undecided whether every applied force gives exactly one "
                                "physical solution")
    return done(True, None, "every applied force gives exactly one physical solution")


def _note_resolve(w: Witness, notes: list) -> None:
    """Say so when the witness forces' re-solve disagrees with the exact count: a load
    on a common face lies on a lower-dimensional set of loads, where rounding can change
    the count: ``with_forces`` keeps the exact mechanics and forces, so this happens only
    for a problem whose data are floats (``exactness == "floats"``)."""
    if w.solved is not None and w.solved.count != w.count:
        notes.append(f"ncopt.solve(problem.with_forces(witness.forces)) finds "
                     f"{_many(w.solved.count)}: it solves the rounded (float) data, and the "
                     "witness load lies where rounding changes the count; the exact count "
                     "is the witness's, re-checked by verify and its exact solutions")


def _many(count) -> str:
    import math

    return ("no solution" if count == 0 else "a continuum of solutions" if count == math.inf
            else "one solution" if count == 1 else f"{int(count)} solutions")


def physical_count(prob, exact_load) -> int | float:
    """The number of physical solutions at an exact load B of (2.3), by the exact mode
    visit (``math.inf`` for a continuum)."""
    return recount(prob, exact_load)


def load_margin(prob, t) -> float:
    """Radius of the ball around the unit LCP load of ``B = V t`` (within the physical
    load space) that stays in the cell of t: its distance to the nearest facet
    hyperplane of the modes' cones (positive inside a cell)."""
    an = mode_analysis(prob)
    return margin(prob.mapping().A1, an.basis, an.hyperplanes, t)

