"""Singularities of the defining mapping: fold, cusp, double fold (the paper's section 3).

The solutions of ``w = M z + q`` are the complementary cones that contain the load q
(the paper's (3.2); :mod:`ncopt.analysis.cones`): for a support set a, cone(a) is spanned by
``e_i`` (i not in a) and ``-M e_i`` (i in a), and a solution's index is
``sign det M_aa``.  For k = 2 the generators are the paper's e1', e2', s1 = -M e1,
s2 = -M e2 and cone(a) is the image ``S*(L_j)`` of a quadrant of the z-plane (Fig. 3).
The number of solutions is constant on the open cells of the arrangement of the cones'
facet hyperplanes, so the *count spectrum* -- the counts that generic loads produce --
is the set of counts in those cells.  :func:`classify` computes it exactly, in
rational arithmetic, when it can afford to:

* k = 1 and k = 2: the sectors between consecutive generator directions, sorted by
  angle exactly, each with an exact rational interior point.  Narrow wedges (nearly
  parallel rays) are found like any other sector.
* 3 <= k <= max_k: every open cell of the arrangement with an exact interior point
  (:func:`ncopt.analysis.cones.arrangement`; k = 4 takes seconds), when its cell bound is
  within ``max_cells`` and memory, and within ``time_limit``.
* otherwise: proven bounds, marked as such -- counts realised by exactly solved
  generic loads (``counts_lower``) and an upper bound from the cones' indices
  (``count_upper``) -- never a guess.

Cases a-h for k = 2 (section 3), established from the cone geometry and confirmed by
exact counting (tests/test_singularity.py), with ``a11 = a11*`` etc. the entries of
``A* = M`` and ``D = det A*``::

    case  a11  a22   D    off-diagonal             singularity  counts        degree
    a      +    +    -    a12 < 0 (so a21 < 0)     fold         (0, 2)         0
    b      +    +    -    a12 > 0 (so a21 > 0)     cusp         (1, 3)         1
    c      -    +    +    a12 < 0 (so a21 > 0)     fold         (0, 2)         0
    d      -    +    +    a12 > 0 (so a21 < 0)     cusp         (1, 3)         1
    e      -    +    -    any                      fold         (0, 2)         0
    f      -    -    +    any                      double fold  (0, 2, 4) [1]  0
    g      -    -    -    a12 < 0 (so a21 < 0)     fold         (0, 2)         0
    h      -    -    -    a12 > 0 (so a21 > 0)     cusp         (1, 3)        -1

Where the solutions are (sectors named by their bounding rays, counter-clockwise):
a: 2 in the angle from s2 to s1 that contains L1', 0 between s1 and s2; b: 3 between
s2 and s1; c: 2 from s1 to e2' (through L1'), 0 from e2' to s1; d: 3 between s1 and
e2'; e: 2 from s2 to e2', 0 from e2' to s2; f: 4, 2 and 0; g: 2 in L1', 0 elsewhere;
h: 3 in L1', 1 elsewhere.

[1] (0, 4) when a12 = a21 = 0: then s1 = e1', s2 = e2' and the two fold lines are
perpendicular (a product of two k = 1 folds), so the two-solution sectors vanish.

Remark 1: for ``a22 < 0 < a11`` cases c-e hold with a12 and a21 interchanged
(c: a21 < 0, d: a21 > 0, e: D < 0).  Misprints of the print corrected here: case g
is printed with ``a12* > 0`` like case h, but with a11, a22 < 0 and D < 0 one has
``a12 a21 > a11 a22 > 0``, so "consequently a21* < 0" and "s1, s2 in L1'" both need
``a12* < 0``.  In case e the two-solution region is the angle from s2 to e2' (in the
positive direction; it can exceed pi), not "outside the angle formed by s1 and e2'",
and none inside the angle from e2' to s2.  Case f's "subcases a21 > 0, a21 < 0" are
the four sign patterns of (a12, a21), all double folds.

References
----------
A. P. Ivanov, "Singularities in the dynamics of systems with non-ideal constraints",
PMM 67 (2003), section 3, (3.1)-(3.4), Remark 1, Figs 2 and 3.
K. G. Murty, *Linear Complementarity, Linear and Nonlinear Programming* (1988), ch. 3.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from .._common.frozen import FrozenMapping
from ..errors import ProblemError, SolverError
from ..lcp.exact import to_fraction
from .cones import MAX_CELLS, ConeSystem, CountBounds, integer_direction, scaled_load
from .count_bounds import constant_degree, continuum_load, count_bounds, exact_cells
from .sectors import CASES, Sector, case_k2, classify_k2_batch, exact_strings, rays_of, sectors_of

__all__ = ["classify", "classify_k2_batch", "Singularity", "Sector", "KINDS", "CASES",
           "MAX_CELLS"]

KINDS = ("regular", "fold", "cusp", "double_fold", "degenerate", "singular", "undecided")
_KIND_OF_COUNTS = {(1,): "regular", (0, 2): "fold", (1, 3): "cusp", (0, 2, 4): "double_fold",
                   (0, 4): "double_fold"}  # a12 = a21 = 0: two perpendicular folds
#: P-ness is decided from all 2^k principal minors, exactly.
MAX_MINORS_K = 16


# -- the result ------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False, kw_only=True)
class Singularity(CountBounds):
    """What :func:`classify` found: the kind of singularity and its exact count spectrum.

    Attributes
    ----------
    kind : str
        ``"regular"`` (A* is a P-matrix: one solution for every load, Proposition 1),
        ``"fold"``, ``"cusp"``, ``"double_fold"`` (k <= 2), ``"singular"`` (k >= 3, not
        P), ``"degenerate"`` (a zero principal minor or a singular A1; see ``reason``)
        or ``"undecided"`` (the time limit passed before the minors were decided).
    case : str or None
        The letter a-h of section 3 for a nondegenerate non-P k = 2 problem.
    counts : tuple of int or None
        Every number of solutions that generic loads produce, exactly (regions of any
        width included); None when it was not computed (``reason`` says why).
    degree : int or None
        Sum of the solutions' indices ``sign det M_aa``, the same for every generic load
        when no principal minor vanishes; None for degenerate problems.
    k : int
        Number of complementary pairs.
    reason : str or None
        Why the problem is degenerate, or why ``counts`` is None.
    minors : mapping of tuple to Fraction
        Exact principal minors ``det A*_aa`` by 0-based index set (in the B-plane of a
        singular A1: the determinants of the complementary bases).
    witnesses : mapping of int to tuple of Fraction
        For every count, an exact load with that many solutions.
    continuum_load : tuple of Fraction or None
        For degenerate problems, a load with infinitely many solutions (``B_a 1`` for a
        singular basis a: the coefficients ``1 + t v``, v in its kernel, all solve).
    sectors : tuple of Sector
        k <= 2: the regions of Figs 2 and 3 with their counts.
    rays : mapping of str to tuple of int
        k = 2: e1', e2', s1, s2 (directions; zero ones left out).
    space : str
        ``"q"``: loads are the LCP's q, which is B* of (3.2) for a mapping; ``"B"``: A1
        is singular and loads are the B of (2.3); ``"Q"``: 3D contacts at rest (the
        circular cone), loads are the applied generalized forces Q.
    matrix : tuple of tuple of Fraction or None
        The exact ``A* = A1^-1 A2`` (the LCP's M); None when A1 is singular.
    counts_exact : bool
        ``counts`` is the exact spectrum.  False when it could not be afforded (then
        ``counts`` is None and the bounds below say what is known).
    counts_lower : tuple of int
        Counts known to occur: each realised by a generic load that was solved exactly
        (``witnesses``).  Equal to ``counts`` when those are exact.
    count_upper : int or None
        No generic load has more solutions than this (proven: from the number of
        nonsingular complementary cones and, for a nondegenerate problem, their index
        signs and the degree); None when not known.
    pair_names : tuple of str or None
        The contact of every pair (None for an LCP or a mapping).
    """

    kind: str
    case: str | None
    counts: tuple[int, ...] | None
    degree: int | None
    k: int
    reason: str | None = None
    minors: Mapping = field(default_factory=dict, repr=False)
    witnesses: Mapping = field(default_factory=dict, repr=False)
    continuum_load: tuple | None = None
    sectors: tuple = field(default=(), repr=False)
    rays: Mapping = field(default_factory=dict, repr=False)
    space: str = "q"
    matrix: tuple | None = field(default=None, repr=False)
    problem: object = field(default=None, repr=False)

    def verify(self) -> bool:
        """Re-count every witness (and the continuum load) by exact enumeration.

        This checks that each reported count occurs; completeness of ``counts`` rests on
        the cell enumeration, which the tests cross-check independently.  For 3D
        contacts at rest (``space == "Q"``) every witness force is solved again by the
        circular-cone solver: complete, with that number of motions.
        """
        if self.space == "Q" and self.problem is not None:  # 3D contacts at rest
            return _cone_witnesses_hold(self)
        if self.problem is None or self.k == 0:
            return True
        cs = ConeSystem(self.problem)
        scale = cs.load_scale()  # counts do not change with a positive factor
        for count, load in self.witnesses.items():
            load = tuple(v * scale for v in load)
            sols, _ = cs.solve_generic(np.array([float(v) for v in load]), load)
            if sols.count != count:
                return False
        if self.continuum_load is not None:
            load = tuple(v * scale for v in self.continuum_load)
            if cs.solve_at(np.array([float(v) for v in load]), exact=load).count != math.inf:
                return False
        return True

    def as_dict(self) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`): exact values as ``"p/q"`` strings in
        ``exact_*`` fields beside their roundings, 0-based index sets beside contact
        names, ``null`` for none.  ``counts`` is null unless exact; ``counts_lower`` and
        ``count_upper`` are the bounds."""
        from .._common.strict_json import indexed
        from ..lcp.exact import rounded_or_none, rounded_vector

        names = self.pair_names
        matrix = None if self.matrix is None else [rounded_vector(r) for r in self.matrix]
        minors = [{**indexed(a, names), "minor": rounded_or_none(v), "exact_minor": str(v)}
                  for a, v in self.minors.items()]  # Fractions: str is "p/q" or "p"
        return {
            "kind": self.kind, "case": self.case, "k": int(self.k), "space": self.space,
            "contacts": None if names is None else list(names),
            "counts": None if self.counts is None else [int(c) for c in self.counts],
            "counts_exact": bool(self.counts_exact),
            "counts_lower": [int(c) for c in self.counts_lower],
            "count_upper": None if self.count_upper is None else int(self.count_upper),
            "degree": self.degree, "reason": self.reason,
            "matrix": matrix,
            "exact_matrix": None if self.matrix is None else
            [exact_strings(r) for r in self.matrix],
            "minors": minors,
            "witnesses": {str(int(c)): {"load": rounded_vector(q), "exact_load":
                                        exact_strings(q)}
                          for c, q in self.witnesses.items()},
            "continuum_load": rounded_vector(self.continuum_load),
            "exact_continuum_load": exact_strings(self.continuum_load),
            "sectors": [s.as_dict(names) for s in self.sectors],
            "rays": {n: _unit_direction(v) for n, v in self.rays.items()},
            "exact_rays": {n: [str(int(x)) for x in v] for n, v in self.rays.items()},
        }

    def summary(self) -> str:
        """One line: kind, case, counts (or their bounds), degree, reason."""
        parts = [self.kind]
        if self.case:
            parts.append(f"case {self.case}")
        if self.counts is not None:
            parts.append(f"solution counts {{{', '.join(str(c) for c in self.counts)}}}")
        else:
            known = ", ".join(str(c) for c in self.counts_lower)
            text = f"solution counts include {{{known}}}" if known else \
                "solution counts not computed"
            if self.count_upper is not None:
                text += f", none above {self.count_upper}"
            parts.append(text + (" (bounds)" if known or self.count_upper is not None
                                 else ""))
        if self.degree is not None:
            parts.append(f"degree {self.degree}")
        text = "; ".join(parts)
        return text + (f" ({self.reason})" if self.reason else "")


def _unit_direction(v) -> list[float]:
    """An exact integer direction (entries possibly huge) as a unit float vector."""
    m = max(abs(int(x)) for x in v)
    f = [float(Fraction(int(x), m)) for x in v]
    n = math.sqrt(sum(x * x for x in f))
    return [x / n for x in f]


def _label(view, a: tuple[int, ...]) -> str:
    """An index set as text: 0-based, with the contact names when the pairs have them."""
    names = view.names(a)
    return f"[{', '.join(map(str, a))}]" + ("" if names is None else
                                             f" ({', '.join(names)})")


def classify(obj, *, max_k: int = 4, time_limit: float | None = None, samples: int = 64,
             max_cells: int = MAX_CELLS, progress: bool = False, seed: int = 0) -> Singularity:
    """The singularity of the defining mapping: its kind, case and count spectrum.

    Parameters
    ----------
    obj : LCP, DefiningMapping or ContactProblem
    max_k : int, optional
        Largest k for which the exact count spectrum is attempted for k >= 3 by the
        cell enumeration (the arrangement has up to k 2^(k-1) hyperplanes; k = 4 takes
        seconds).  Above it, or when the enumeration is not affordable, ``counts`` is
        None and the spectrum is bounded instead (see Notes).
    time_limit : float, optional
        Seconds for the whole computation (None: no limit).  A cell enumeration that
        does not finish in time gives way to the bounds, which use what time is left.
    samples : int, optional
        Loads solved exactly for the lower bounds (default 64).
    max_cells : int, optional
        The cell enumeration is attempted only when its cell bound is at most this
        (default :data:`MAX_CELLS`); memory is checked as well, before allocating.
    progress : bool, optional
        Show tqdm progress bars (cell enumeration, sampled loads).
    seed : int, optional
        Seed of the sampled loads (results are reproducible).

    Returns
    -------
    Singularity

    Notes
    -----
    k = 1: with ``A* = A2 / A1`` the mapping z -> A1 z (z > 0), A2 z (z < 0) of Fig. 2 is
    a fold, counts (0, 2), iff ``A1 A2 < 0``.  k = 2: cases a-h of section 3 (corrected
    conditions in the module docstring), counts from the exact sectors between e1',
    e2', s1, s2.  k >= 3: "regular" iff every principal minor is positive
    (Proposition 1), else "singular" with counts from the arrangement of complementary
    cones.  A zero principal minor or a singular A1 gives "degenerate" with the reason
    and, in ``continuum_load``, a load with infinitely many solutions; the generic
    counts are still exact (the spans of the singular cones are avoided).  When every
    complementary basis is singular every cone is lower-dimensional: counts ``(0,)``.
    Only A1 and A2 matter: a load ``B* = A1^-1 B`` beyond the float range is no obstacle.

    3D contacts at rest (the circular cone, no complementary cones): ``"regular"`` with
    counts ``(1,)`` exact when the strong-monotonicity proof of :func:`ncopt.certify`
    holds (sufficient, not necessary); otherwise the problem's own force and ``samples``
    random applied forces are solved within ``time_limit``, and ``kind`` is
    ``"singular"`` / ``"degenerate"`` only for a proven count other than one motion,
    else ``"undecided"``, with the counts seen in ``counts_lower`` (``space == "Q"``).

    When the arrangement is out of reach, ``counts_exact`` is False and:

    * ``counts_lower`` holds the counts of generic loads solved exactly (the witnesses):
      sampled loads -- random ones and random points inside random complementary
      cones -- and the verified loads of :func:`ncopt.adversarial_loads`;
    * ``count_upper`` is proven: a generic load lies in at most ``N+ + N-``
      nonsingular cones (N+- of index +-1), and for a nondegenerate problem with
      degree d its count ``n+ + n-`` has ``n+ - n- = d``, so it is at most
      ``min(2 N- + d, 2 N+ - d)``, at least ``|d|``, and of the parity of d.
      When the sampled counts fill that whole range the spectrum is exact after all
      (``counts_exact`` True).

    Examples
    --------
    >>> import ncopt
    >>> s = ncopt.classify(ncopt.LCP([[1.0, 2.0], [2.0, 1.0]], [0.0, 0.0]))
    >>> s.kind, s.case, s.counts, s.degree
    ('cusp', 'b', (1, 3), 1)

    References
    ----------
    Ivanov (2003), section 3, (3.1)-(3.4), Remark 1, Figs 2-3; Proposition 1.
    """
    from .._common import validate as iv
    from .._common.deadline import Deadline, TimeLimitReached
    from ..lcp.view import Criterion, as_problem

    view = as_problem(obj)
    max_k = iv.integer("max_k", max_k, minimum=1)
    time_limit = iv.time_limit(time_limit)
    samples = iv.integer("samples", samples, minimum=0)
    max_cells = iv.integer("max_cells", max_cells, minimum=1)
    progress = iv.flag("progress", progress)
    seed = iv.integer("seed", seed, minimum=0)
    deadline = Deadline(time_limit)
    if view.cone is not None:  # 3D contacts at rest: no cones of (3.2); see _classify_cone
        return _classify_cone(obj, view, deadline, samples, seed, progress)
    if view.criterion is Criterion.PHYSICAL:
        # sticking contacts: physical counts over the physical load space
        return _classify_physical(view, deadline, progress)
    if view.no_pairs:
        return Singularity(kind="regular", case=None, counts=(1,), degree=1, k=0,
                           reason="no contact carries a complementary pair: a linear "
                                  "system with one solution", problem=obj, pair_names=())
    cs = ConeSystem(view)
    k = cs.k
    if k > MAX_MINORS_K:
        raise ProblemError(f"obj has k = {k} complementary pairs; classify decides P-ness "
                           f"from all 2^k principal minors and supports k <= {MAX_MINORS_K}")
    try:
        minors = cs.minors(deadline.check)
    except TimeLimitReached:
        return Singularity(kind="undecided", case=None, counts=None, degree=None, k=k,
                           reason=f"the time limit of {deadline.time_limit:g} s was reached "
                                  f"before the {2 ** k - 1} principal minors were decided",
                           space=cs.space, problem=obj, pair_names=view.pair_names)
    reasons = []
    if cs.a1_singular:
        reasons.append("A1 is singular (det A1 = 0), so (3.2) has no LCP form; loads are "
                       "taken in the B-plane of (2.3)")
    if view.all_bases_singular:
        reasons.append("every complementary basis is singular (no LCP form in any basis): "
                       "every complementary cone is lower-dimensional, so generic loads "
                       "have no solution")
    zero = [a for a, v in minors.items() if v == 0 and a]  # a = (): det A1, said above
    if zero:
        what = "principal minor" if cs.space == "q" else "complementary basis determinant"
        reasons.append(", ".join(f"{what} {_label(view, a)} = 0" for a in zero[:4])
                       + (" (and more)" if len(zero) > 4 else ""))
    degenerate = bool(reasons)
    is_p = not degenerate and cs.space == "q" and all(v > 0 for v in minors.values())

    sectors: tuple = ()
    witnesses: dict = {}
    counts = None
    degree = None
    bounds = {}
    if is_p:
        counts, degree = (1,), 1
        witnesses = {1: tuple(Fraction(1) for _ in range(k))}
        if k <= 2:
            sectors = sectors_of(cs)
    elif k <= 2:
        sectors = sectors_of(cs)
        for s in sectors:
            witnesses.setdefault(s.count, s.load)
        counts = tuple(sorted(witnesses))
        if not degenerate:
            degree = constant_degree(cs, [cs.generic_count(integer_direction(s.load))[1]
                                           for s in sectors])
    else:
        why = None
        if k > max_k:
            why = (f"the exact spectrum for k = {k} needs the arrangement of up to "
                   f"{k * 2 ** (k - 1)} facet hyperplanes; max_k = {max_k} leaves it out")
        else:
            arr, why = exact_cells(cs, deadline, max_cells, progress)
            if arr is not None:
                for c in arr.cells:
                    witnesses.setdefault(c.count, scaled_load(c.point))
                counts = tuple(sorted(witnesses))
                if not degenerate:
                    degree = constant_degree(cs, [c.index_sum for c in arr.cells])
        if counts is None:
            bounds = count_bounds(view, cs, degenerate, deadline, samples, seed, progress)
            witnesses, degree = bounds.pop("witnesses"), bounds.pop("degree")
            if bounds["counts_exact"]:
                counts = bounds["counts_lower"]
            reasons.append(why + "; " + bounds.pop("how"))
    reason = "; ".join(reasons) if reasons else None
    witnesses = {c: witnesses[c] for c in sorted(witnesses)}

    if degenerate:
        kind = "degenerate"
    elif is_p:
        kind = "regular"
    elif k <= 2:
        kind = _KIND_OF_COUNTS.get(counts)
        if kind is None:  # pragma: no cover - would contradict section 3
            raise SolverError(f"k = {k} counts {counts} match no singularity of section 3")
    else:
        kind = "singular"
    case = None
    if k == 2 and not degenerate and not is_p:
        case = case_k2(cs.M)
        if CASES[case] != kind:  # pragma: no cover - the case table is proven in the tests
            raise SolverError(f"case {case} should be a {CASES[case]} but counts {counts} "
                              f"say {kind}")
    continuum = continuum_load(cs) if degenerate else None
    rays = rays_of(cs) if k == 2 else {}
    return Singularity(kind=kind, case=case, counts=counts, degree=degree, k=k, reason=reason,
                       minors=FrozenMapping(minors),
                       witnesses=FrozenMapping(witnesses), continuum_load=continuum,
                       sectors=sectors, rays=FrozenMapping(rays), space=cs.space,
                       matrix=None if cs.M is None else
                       tuple(tuple(to_fraction(v) for v in row) for row in cs.M),
                       problem=obj, pair_names=view.pair_names, **bounds)


def _classify_physical(view, deadline, progress: bool) -> Singularity:
    """:func:`classify` under the physical criterion (sticking contacts): the physical
    count spectrum over the physical load space, as a :class:`Singularity`.

    ``kind`` is ``"regular"`` (one solution for every physical load), ``"degenerate"``
    (a continuum of reactions for some loads, e.g. static indeterminacy),
    ``"singular"`` (some load has 0 or several solutions) or ``"undecided"`` (the time
    limit, or more cells than the bound and no witness among the sampled loads);
    ``case`` is None (the letters a-h are the sliding problem's).
    """
    from .certificates.physical import certify_physical

    cert = certify_physical(view, deadline=deadline, progress=progress)
    spec = cert.spectrum
    counts = spec.counts
    continuum = counts is not None and math.inf in counts or (
        cert.witness is not None and cert.witness.count == math.inf)
    kind = ("regular" if cert.is_p else "degenerate" if continuum else
            "singular" if cert.is_p is False else "undecided")
    witnesses = {}
    for w in (spec.no_solution, spec.most, cert.witness):
        if w is not None and w.count != math.inf:
            witnesses[int(w.count)] = w.exact_rhs
    finite = None if counts is None else tuple(int(c) for c in counts if c != math.inf)
    what = "sticking contacts" if view.contact.sticking else (
        "friction laws with breakpoints (the folds along one load: ncopt.load_bands)")
    reason = (f"{what}: counts of physical solutions over the physical load space "
              f"(dimension {spec.dimension}; loads B of (2.3)); "
              + ("a continuum of reactions for some loads (counts lists the finite ones); "
                 if continuum else "") + " ".join(cert.notes))
    return Singularity(kind=kind, case=None, counts=finite, degree=None, k=view.k,
                       reason=reason.strip(), witnesses=FrozenMapping(witnesses),
                       continuum_load=cert.witness.exact_rhs if continuum and cert.witness
                       else None, space="B", counts_exact=spec.exact and not continuum,
                       pair_names=view.pair_names)



def _cone_witnesses_hold(sing) -> bool:
    """:meth:`Singularity.verify` for 3D contacts at rest: each witness force Q has, proven
    complete, its number of motions; the continuum force a continuum of motions."""
    from ..lcp.view import as_problem
    from ..solvers import solve
    from .adversary.cone_search import physical_count

    prob = as_problem(sing.problem).cone
    pairs = [(c, q) for c, q in sing.witnesses.items()]
    if sing.continuum_load is not None:
        pairs.append((math.inf, sing.continuum_load))
    for count, load in pairs:
        sols = solve(prob.with_forces([float(v) for v in load]))
        if not sols.complete or physical_count(sols) != count:
            return False
    return True


def _classify_cone(obj, view, deadline, samples: int, seed: int, progress: bool) -> Singularity:
    """:func:`classify` for 3D contacts at rest (the circular cone): no complementary cones,
    so no exact spectrum, but an honest answer.

    * The positive proof of :func:`ncopt.certify` (De Saxce's map strongly monotone,
      :mod:`ncopt.analysis.certificates.cone_monotone`, exact) gives ``"regular"`` with
      counts ``(1,)`` exact: one solution for every applied force.
    * Otherwise the problem's own force and ``samples`` random applied forces are solved
      (within ``time_limit``), each count proven where the solve is complete:
      ``"singular"`` when a force has a proven 0 or several motions, ``"degenerate"`` when
      one has a proven continuum of motions (accelerations not unique), else
      ``"undecided"``; ``counts`` None (not the spectrum), ``counts_lower`` the counts
      seen, ``witnesses`` one force Q per count.
    """
    from ..solvers import solve
    from .adversary.cone_search import physical_count, sample_forces
    from .certificates.cone import monotone_proof

    prob = view.cone
    names = tuple(prob.contact_names)
    Q0 = tuple(Fraction(float(v)) for v in prob.mechanics["Q"])
    evidence, why = monotone_proof(view, deadline)
    if evidence is not None:
        return Singularity(
            kind="regular", case=None, counts=(1,), degree=None, k=view.k,
            reason="3D contacts at rest: one solution for every applied force Q, proven ("
                   + evidence.statement() + "; ncopt.certify, method cone_monotone)",
            witnesses=FrozenMapping({1: Q0}), space="Q", counts_exact=True, problem=obj,
            pair_names=names)
    own = solve(prob, time_limit=deadline.remaining())
    found, notes = sample_forces(view, None, deadline, samples, seed, progress)
    forces = [(Q0, own)] + [(tuple(Fraction(float(v)) for v in f.Q), f.solutions)
                            for f in found]
    witnesses, continuum, solved = {}, None, 0
    for Q, sols in forces:
        if not sols.complete:
            continue
        solved += 1
        count = physical_count(sols)
        if count == math.inf:
            continuum = continuum or Q
        else:
            witnesses.setdefault(int(count), Q)
    seen = tuple(sorted(witnesses))
    kind = ("singular" if any(c != 1 for c in seen) else
            "degenerate" if continuum is not None else "undecided")
    what = ", ".join(map(str, seen)) + (", a continuum of motions" if continuum else "")
    reason = ("3D contacts at rest (the circular cone): the sufficient strong-monotonicity "
              f"condition is not met ({why}); {solved} of {len(forces)} applied forces (the "
              f"problem's own, then {len(found)} sampled) solved completely, counts seen "
              f"{{{what}}}, each proven for its force; nothing is claimed for the forces not "
              "sampled" + "".join(f"; {n}" for n in notes))
    return Singularity(kind=kind, case=None, counts=None, degree=None, k=view.k,
                       reason=reason, witnesses=FrozenMapping(witnesses),
                       continuum_load=continuum, space="Q", counts_exact=False,
                       counts_lower=seen, problem=obj, pair_names=names)
