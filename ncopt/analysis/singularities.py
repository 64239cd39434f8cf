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

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from .._common.frozen import FrozenMapping
from ..errors import ProblemError, SolverError
from ..lcp.exact import to_fraction
from .cones import (
    ArrangementTooLarge,
    ArrangementUnsupported,
    ConeSystem,
    CountBounds,
    angle_order,
    arrangement,
    integer_direction,
    sector_point,
)

__all__ = ["classify", "classify_k2_batch", "Singularity", "Sector", "KINDS", "CASES"]

KINDS = ("regular", "fold", "cusp", "double_fold", "degenerate", "singular", "undecided")
#: The k = 2 cases of section 3 and the singularity each one is (see the module docstring).
CASES = {"a": "fold", "b": "cusp", "c": "fold", "d": "cusp", "e": "fold",
         "f": "double_fold", "g": "fold", "h": "cusp"}
_KIND_OF_COUNTS = {(1,): "regular", (0, 2): "fold", (1, 3): "cusp", (0, 2, 4): "double_fold",
                   (0, 4): "double_fold"}  # a12 = a21 = 0: two perpendicular folds
#: P-ness is decided from all 2^k principal minors, exactly.
MAX_MINORS_K = 16


# -- k <= 2: sectors between the rays -----------------------------------------------------
@dataclass(frozen=True)
class Sector:
    """An open region of the load line (k = 1) or plane (k = 2) with a constant count.

    Attributes
    ----------
    start, end : str
        The bounding rays in the positive (counter-clockwise) direction, e.g. ``"s1"``,
        ``"e2'"``; coincident rays are joined, ``"e1', s1"``.  For k = 1 both are the
        half-line's name, ``"q > 0"`` or ``"q < 0"``.
    start_angle, end_angle : float
        Their polar angles in [0, 2 pi) (``end_angle`` may be smaller: the sector wraps).
    count : int
        Number of solutions of every load inside.
    load : tuple of Fraction
        An exact load inside the sector.
    cones : tuple of tuple of int
        Supports a (0-based) of the complementary cones ``S*(L_j)`` that contain it.
    """

    start: str
    end: str
    start_angle: float
    end_angle: float
    count: int
    load: tuple
    cones: tuple

    def as_dict(self, names=None) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`); ``names``: the contact of every pair."""
        from .._common.strict_json import indexed
        from ..lcp.exact import rounded_vector

        return {"start": self.start, "end": self.end, "start_angle": self.start_angle,
                "end_angle": self.end_angle, "count": int(self.count),
                "load": rounded_vector(self.load), "exact_load": _exact_strings(self.load),
                "cones": [indexed(a, names) for a in self.cones]}

    def summary(self) -> str:
        where = self.start if self.start == self.end else f"{self.start} -> {self.end}"
        return f"{where}: {_solutions_text(self.count)}"


def _solutions_text(count) -> str:
    """``"1 solution"``, ``"3 solutions"``, ``"infinitely many solutions"``."""
    if count == math.inf:
        return "infinitely many solutions"
    return f"{int(count)} solution{'' if count == 1 else 's'}"


def _exact_strings(values) -> list | None:
    from .._common.strict_json import exact_vector

    return None if values is None else exact_vector(to_fraction(v) for v in values)


def _rays(cs: ConeSystem) -> dict[str, tuple[int, ...]]:
    """The paper's e1', e2', s1, s2 (k = 2) as integer vectors (zero ones left out)."""
    pre = "e" if cs.space == "q" else "a"
    out = {}
    for i in range(cs.k):
        if any(cs.gx[i]):
            out[f"{pre}{i + 1}'" if cs.space == "q" else f"A1 e{i + 1}"] = cs.gx[i]
    for i in range(cs.k):
        if any(cs.gy[i]):
            out[f"s{i + 1}"] = cs.gy[i]
    return out


def _sectors(cs: ConeSystem) -> tuple[Sector, ...]:
    """Exact sectors with counts for k = 1 (half-lines) and k = 2 (Fig. 3)."""
    if cs.k == 1:
        out = []
        for name, q in (("q > 0", (1,)), ("q < 0", (-1,))):
            name = name.replace("q", "B") if cs.space == "B" else name
            count, _, masks = cs.generic_count(q)
            angle = 0.0 if q[0] > 0 else math.pi
            out.append(Sector(name, name, angle, angle, count, (Fraction(q[0]),),
                              tuple(cs.members(m) for m in masks)))
        return tuple(out)
    dirs: dict[tuple[int, ...], list[str]] = {}
    for name, v in _rays(cs).items():
        dirs.setdefault(_canonical_direction(v), []).append(name)
    order = sorted(dirs, key=functools.cmp_to_key(angle_order))
    n = len(order)
    out = []
    for t in range(max(n, 1)):
        u, v = (order[t], order[(t + 1) % n]) if n else (None, None)
        point = sector_point(u, v, n)
        count, _, masks = cs.generic_count(point)
        out.append(Sector(", ".join(dirs[u]) if u else "", ", ".join(dirs[v]) if v else "",
                          _polar(u), _polar(v), count, _scaled(integer_direction(point)),
                          tuple(cs.members(m) for m in masks)))
    return tuple(out)


def _canonical_direction(v):
    g = math.gcd(*v)
    return tuple(x // g for x in v)


def _polar(v) -> float:
    if v is None:
        return 0.0
    return math.atan2(v[1], v[0]) % (2 * math.pi)


# -- the k = 2 cases -----------------------------------------------------------------------
def _case_k2(M) -> str | None:
    """The letter of section 3 for a nondegenerate, non-P 2 x 2 matrix (exact entries)."""
    a, b, c, d = M[0][0], M[0][1], M[1][0], M[1][1]
    det = a * d - b * c
    if a > 0 and d > 0:
        if det > 0:
            return None  # (3.1): regular
        return "a" if b < 0 else "b"  # det < 0 => a12 a21 > a11 a22 > 0
    if a < 0 and d < 0:
        if det > 0:
            return "f"
        return "g" if b < 0 else "h"  # det < 0 => a12 a21 > 0 (the print's g is misprinted)
    if det < 0:
        return "e"
    off = b if a < 0 else c  # Remark 1: a22 < 0 < a11 interchanges a12 and a21
    return "c" if off < 0 else "d"


def classify_k2_batch(M: np.ndarray, *, margin: float = 1e-8):
    """Kind and case for many 2 x 2 matrices at once (the sign rules of :func:`_case_k2`).

    Parameters
    ----------
    M : (n, 2, 2) ndarray
        Matrices A* in floating point.
    margin : float
        A sign is trusted only when the quantity exceeds ``margin`` times its scale
        (the largest entry for entries, ``|a11 a22| + |a12 a21|`` for the determinant).

    Returns
    -------
    kind : (n,) str array
    case : (n,) str array ("" for regular)
    doubtful : (n,) bool array
        Points whose signs are within the margin (zero minors, i.e. degenerate
        problems, among them): decide those with :func:`classify`, exactly.
    """
    a, b, c, d = M[:, 0, 0], M[:, 0, 1], M[:, 1, 0], M[:, 1, 1]
    det = a * d - b * c
    scale = np.abs(M).max(axis=(1, 2))
    tol = margin * np.maximum(scale, np.finfo(float).tiny)
    doubtful = (np.abs(a) <= tol) | (np.abs(d) <= tol) \
        | (np.abs(det) <= margin * (np.abs(a * d) + np.abs(b * c)))
    both_pos, both_neg = (a > 0) & (d > 0), (a < 0) & (d < 0)
    mixed = ~both_pos & ~both_neg
    # Remark 1: with a22 < 0 < a11 the roles of a12 and a21 are interchanged
    off = np.where(mixed & (a > 0), c, b)
    case = np.full(a.shape, "", dtype="<U1")
    case[both_pos & (det < 0)] = np.where(b < 0, "a", "b")[both_pos & (det < 0)]
    case[both_neg & (det > 0)] = "f"
    case[both_neg & (det < 0)] = np.where(b < 0, "g", "h")[both_neg & (det < 0)]
    case[mixed & (det < 0)] = "e"
    case[mixed & (det > 0)] = np.where(off < 0, "c", "d")[mixed & (det > 0)]
    uses_off = np.isin(case, ["a", "b", "c", "d", "g", "h"])
    doubtful |= uses_off & (np.abs(off) <= tol)
    kind = np.full(case.shape, "regular", dtype="<U11")
    for letter, what in CASES.items():
        kind[case == letter] = what
    return kind, case, doubtful


# -- the result ----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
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
        is singular and loads are the B of (2.3).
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
        the cell enumeration, which the tests cross-check independently.
        """
        if self.problem is None or self.k == 0:
            return True
        cs = ConeSystem(self.problem)
        for count, load in self.witnesses.items():
            sols, _ = cs.solve_generic(np.array([float(v) for v in load]), load)
            if sols.count != count:
                return False
        if self.continuum_load is not None:
            load = self.continuum_load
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
            [_exact_strings(r) for r in self.matrix],
            "minors": minors,
            "witnesses": {str(int(c)): {"load": rounded_vector(q), "exact_load":
                                        _exact_strings(q)}
                          for c, q in self.witnesses.items()},
            "continuum_load": rounded_vector(self.continuum_load),
            "exact_continuum_load": _exact_strings(self.continuum_load),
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


#: Exact cell enumeration is attempted only below this many cells (an upper bound on the
#: cells, computed before any is made; see :func:`ncopt.analysis.cones.cell_bound`).
MAX_CELLS = 200_000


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
    counts are still exact (the spans of the singular cones are avoided).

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
    if view.cone is not None:  # the circular cone has no LCP form: say so, by name
        view.require_lcp("classify")
    max_k = iv.integer("max_k", max_k, minimum=1)
    time_limit = iv.time_limit(time_limit)
    samples = iv.integer("samples", samples, minimum=0)
    max_cells = iv.integer("max_cells", max_cells, minimum=1)
    progress = iv.flag("progress", progress)
    seed = iv.integer("seed", seed, minimum=0)
    deadline = Deadline(time_limit)
    if view.criterion is Criterion.PHYSICAL:
        # sticking contacts: physical counts over the physical load space
        from .certificates.physical import classify_sticking

        return classify_sticking(view.contact)
    if view.no_pairs:
        return Singularity("regular", None, (1,), 1, 0,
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
        return Singularity("undecided", None, None, None, k,
                           reason=f"the time limit of {deadline.time_limit:g} s was reached "
                                  f"before the {2 ** k - 1} principal minors were decided",
                           space=cs.space, problem=obj, pair_names=view.pair_names)
    reasons = []
    if cs.a1_singular:
        reasons.append("A1 is singular (det A1 = 0), so (3.2) has no LCP form; loads are "
                       "taken in the B-plane of (2.3)")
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
            sectors = _sectors(cs)
    elif k <= 2:
        sectors = _sectors(cs)
        for s in sectors:
            witnesses.setdefault(s.count, s.load)
        counts = tuple(sorted(witnesses))
        if not degenerate:
            degree = _constant_degree(cs, [cs.generic_count(integer_direction(s.load))[1]
                                           for s in sectors])
    else:
        why = None
        if k > max_k:
            why = (f"the exact spectrum for k = {k} needs the arrangement of up to "
                   f"{k * 2 ** (k - 1)} facet hyperplanes; max_k = {max_k} leaves it out")
        else:
            arr, why = _exact_cells(cs, deadline, max_cells, progress)
            if arr is not None:
                for c in arr.cells:
                    witnesses.setdefault(c.count, _scaled(c.point))
                counts = tuple(sorted(witnesses))
                if not degenerate:
                    degree = _constant_degree(cs, [c.index_sum for c in arr.cells])
        if counts is None:
            bounds = _count_bounds(view, cs, degenerate, deadline, samples, seed, progress)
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
        case = _case_k2(cs.M)
        if CASES[case] != kind:  # pragma: no cover - the case table is proven in the tests
            raise SolverError(f"case {case} should be a {CASES[case]} but counts {counts} "
                              f"say {kind}")
    continuum = _continuum_load(cs) if degenerate else None
    rays = _rays(cs) if k == 2 else {}
    return Singularity(kind=kind, case=case, counts=counts, degree=degree, k=k, reason=reason,
                       minors=FrozenMapping(minors),
                       witnesses=FrozenMapping(witnesses), continuum_load=continuum,
                       sectors=sectors, rays=FrozenMapping(rays), space=cs.space,
                       matrix=None if cs.M is None else
                       tuple(tuple(to_fraction(v) for v in row) for row in cs.M),
                       problem=obj, pair_names=view.pair_names, **bounds)


def _exact_cells(cs: ConeSystem, deadline, max_cells: int, progress: bool):
    """(the arrangement, None) or (None, why it was not afforded)."""
    from .._common.deadline import TimeLimitReached

    try:
        return arrangement(cs, deadline=deadline, max_cells=max_cells, progress=progress), None
    except ArrangementTooLarge as exc:
        return None, f"the exact spectrum was not attempted: {exc}"
    except TimeLimitReached:
        return None, (f"the cell enumeration did not finish within time_limit = "
                      f"{deadline.time_limit:g} s")
    except ArrangementUnsupported as exc:  # pragma: no cover - never for the full space
        return None, str(exc)


def _count_bounds(view, cs: ConeSystem, degenerate: bool, deadline, samples: int,
                  seed: int, progress: bool) -> dict:
    """Counts realised by exactly solved generic loads, and a proven upper bound.

    Returns the keyword arguments of :class:`Singularity` (``counts_exact``,
    ``counts_lower``, ``count_upper``) plus ``witnesses``, ``degree`` and ``how`` (a
    sentence for the reason).
    """
    witnesses: dict = {}
    sums: set = set()
    solved = 0
    loads = _sample_loads(cs, samples, seed)
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=samples, desc="classify: sampled loads", unit="load", leave=False)
    try:
        for exact in loads:
            if deadline.expired():
                break
            counted = _generic_count(cs, exact, deadline)
            if bar is not None:
                bar.update()
            if counted is not None:
                witnesses.setdefault(counted[0], exact)
                sums.add(counted[1])
                solved += 1
    finally:
        if bar is not None:
            bar.close()
    degree = None
    if not degenerate and cs.space == "q":
        degree = _constant_degree(cs, sums)
    # the proven bound needs every complementary cone's basis: not after the limit
    upper = None if deadline.expired() else cs.count_upper(degree)

    def exact_now():  # nondegenerate: counts are |d|, |d| + 2, ..., at most upper
        return degree is not None and upper is not None and \
            set(range(abs(degree), upper + 1, 2)) <= set(witnesses)

    if not deadline.expired() and not exact_now():
        for count, exact in _adversarial_witnesses(view, cs, deadline):
            witnesses.setdefault(count, exact)
            solved += 1
    lower = tuple(sorted(witnesses))
    exact_now = exact_now()
    how = (f"counts from {solved} exactly solved generic loads and "
           + ("no upper bound (the time limit came first)" if upper is None else
              f"a bound from the {cs.count_upper()} nonsingular complementary cones"
              + (" and the degree" if degree is not None else ""))
           + ("; together they leave no other count" if exact_now else
              " (counts_lower and count_upper are bounds)"))
    return {"counts_exact": exact_now, "counts_lower": lower, "count_upper": upper,
            "witnesses": witnesses, "degree": degree, "how": how}


def _sample_loads(cs: ConeSystem, samples: int, seed: int):
    """Exact loads: alternately a random direction and a random point inside a random
    nonsingular complementary cone (which reaches the regions where cones overlap)."""
    rng = np.random.default_rng(seed)
    k = cs.k
    for t in range(samples):
        if t % 2 == 0:
            q = rng.standard_normal(k)
        else:
            mask = int(rng.integers(0, 1 << k))
            cols = np.array([[float(v) for v in col] for col in
                             (cs.oy[i] if (mask >> i) & 1 else cs.ox[i] for i in range(k))]).T
            q = cols @ rng.exponential(size=k)
            if not np.all(np.isfinite(q)) or not np.any(q):
                q = rng.standard_normal(k)
        q = q / np.max(np.abs(q))
        yield tuple(Fraction(float(v)) for v in q)


def _generic_count(cs: ConeSystem, exact, deadline) -> tuple[int, int | None] | None:
    """(count, index sum) of an exact load that turns out generic
    (:meth:`ConeSystem.generic_masks`), else None."""
    q = np.array([float(v) for v in exact])
    _, masks = cs.solve_generic(q, exact, time_limit=deadline.remaining())
    if masks is None:
        return None
    return len(masks), sum(cs.index(m) for m in masks) if cs.space == "q" else None


def _adversarial_witnesses(view, cs: ConeSystem, deadline):
    """(count, exact load) of the verified loads of the mixed-integer load search."""
    from .adversary import adversarial_loads

    adv = adversarial_loads(view, search="milp", time_limit=deadline.remaining())
    for a in (adv.multiple, adv.no_solution):
        if a is not None and cs.generic_masks(a.solutions) is not None:
            yield a.count, a.exact


def _scaled(point: tuple[int, ...]) -> tuple[Fraction, ...]:
    """An exact load scaled to max-norm 1 (positive scaling keeps the count)."""
    m = max(abs(v) for v in point)
    return tuple(Fraction(v, m) for v in point)


def _constant_degree(cs: ConeSystem, sums) -> int | None:
    values = {s for s in sums if s is not None}
    if len(values) > 1:  # pragma: no cover - the degree theorem
        raise SolverError(f"index sums {sorted(values)} differ between regions of a "
                          "nondegenerate problem")
    return values.pop() if values else None


def _continuum_load(cs: ConeSystem) -> tuple | None:
    """``B_a 1`` for a singular basis a: every ``lam = 1 + t v`` (v in the kernel) solves."""
    for mask in cs.singular_masks():
        cols = cs.columns(mask)
        q = tuple(sum(c[i] for c in cols) for i in range(cs.k))
        load = _scaled(q) if any(q) else tuple(Fraction(0) for _ in q)
        if cs.solve_at(np.array([float(v) for v in load]), exact=load).count == math.inf:
            return load
    return None
