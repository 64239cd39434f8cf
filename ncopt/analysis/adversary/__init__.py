"""Adversarial loads: the load with the most solutions and a load with none, deepest inside.

Which loads break the dynamics, and how badly?  The loads with c solutions are the
points lying in exactly c complementary cones (the paper's (3.2)); their regions are
unions of cells of the facet arrangement (:mod:`ncopt.analysis.cones`).  Two searches:

Small families (dimension <= ``max_dim``, k <= 8, an affordable cell bound): the
cells are enumerated exactly first, so *whether* a multiple-solution or a no-solution
load exists is decided exactly.  Then the worst case, the unit load deepest inside its
region, is optimised:

* ``multiple``: over the cells with the largest count c and their sets S of cones,
  maximise r such that the ball of radius r around the unit load q lies in every cone
  of S, i.e. ``n . q >= r |n|`` for every oriented facet normal n of those cones -- a
  second-order cone program (cvxpy + Clarabel, ``|q| <= 1``).  Every load in that ball
  has at least c solutions.
* ``no_solution``: maximise r such that, for every complementary cone, *one* chosen
  facet (or, for a singular cone, a hyperplane containing its span) is violated by at
  least r: a mixed-integer LP with one binary per candidate facet (cvxpy + HiGHS;
  ``|q|_inf <= 1``, so ``|n . q| <= sqrt(p)`` and the big-M ``sqrt(p) + 1`` is exact),
  then re-optimised in the Euclidean norm with the chosen facets fixed (an SOCP).
  Every load in that ball has no solution.

The answers are then checked exactly: the load is solved by exact enumeration
(``.solutions``) and, for ``no_solution``, a Farkas certificate is built -- for every
complementary cone a vector y with ``y^T B_a >= 0`` and ``y . q < 0`` -- which
:meth:`NoSolutionCertificate.verify` re-checks from the problem's data in plain
rational arithmetic.  Should an optimiser fail, the exact interior point of a cell of
the right count is used instead, so an existing load is never missed.

Any k (:mod:`ncopt.analysis.adversary.load_search`): exactly solved sampled loads, then
mixed-integer
programs over complementary patterns sharing one load (one more cone next to the
best load's, else any m = count + 1), each load polished by an SOCP inside its cones;
no-solution loads from one Farkas vector for all cones (y >= 0, M^T y <= 0) or from
sampled loads proven solution-free.  Every load is verified by a complete exact
method, its margin is computed from exact data and rounded down, and what is not
known is said: ``counts`` becomes bounds (``counts_lower``, ``count_upper``), a
search cut short by ``time_limit`` reports ``optimal=False``, and a nonzero degree
proves that no load lacks a solution.

Load families
-------------
``vary=("Y", "M")`` (a ContactProblem) restricts the loads to
``q(t) = q0 + D t`` of :meth:`ContactProblem.load_family`: only the named load
parameters change, the others stay at the problem's values.  When ``q0`` lies in the
span of D (loads entering linearly, as applied forces do, with no other fixed term)
the family is a linear subspace V and loads are unit vectors of V; otherwise the
family is homogenised, ``V = span(q0, D)`` with a positive ``q0`` coefficient s, and
a unit q of V stands for the family member ``q / s = q0 + D t`` (counts are invariant
under positive scaling).  Margins are distances within V, in the norm of the LCP's
load space (B* of (3.2)).

References
----------
Ivanov (2003), section 2 ((2.9)-(2.11): Painleve's Y = 0 restriction), section 3.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from ..._common.frozen import FrozenMapping
from ...errors import ProblemError, SolverError
from ..cones import CountBounds, integer_direction

__all__ = ["adversarial_loads", "AdversarialLoads", "AdversarialLoad", "LoadFamily",
           "NoSolutionCertificate", "ConeEvidence"]

#: ``q0`` counts as inside span(D) below this relative least-squares residual.
_LINEAR_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class LoadFamily:
    """The affine load family ``q(t) = q0 + D t`` (in the LCP's load space).

    Parameters
    ----------
    q0 : (k,) array_like
    D : (k, p) array_like
    names : tuple of str, optional
        What each column of D is (load parameters of a scene).
    """

    q0: np.ndarray
    D: np.ndarray
    names: tuple[str, ...] = ()

    def __post_init__(self):
        from ..._common import validate as iv

        q0 = iv.real_vector("family q0", self.q0)
        D = np.asarray(self.D, dtype=float)
        if D.ndim == 1:
            D = D.reshape(-1, 1)
        D = iv.real_matrix("family D", D, (q0.shape[0], None))
        names = tuple(self.names)
        if names and len(names) != D.shape[1]:
            raise ProblemError(f"family names must be {D.shape[1]} strings (one per column of "
                               f"D), got {names!r}")
        object.__setattr__(self, "q0", q0)
        object.__setattr__(self, "D", D)
        object.__setattr__(self, "names", names)

    def as_dict(self) -> dict:
        """Strict JSON: ``q0``, ``D`` (rows), ``names`` (null when the columns are unnamed)."""
        return {"q0": self.q0.tolist(), "D": self.D.tolist(),
                "names": list(self.names) if self.names else None}

    def summary(self) -> str:
        what = ", ".join(self.names) if self.names else f"{self.D.shape[1]} direction(s)"
        return f"loads q0 + D t varying {what} (k = {self.q0.shape[0]})"


@dataclass(frozen=True)
class ConeEvidence:
    """Why the load lies outside one complementary cone: ``y^T B_a >= 0``, ``y . q < 0``.

    ``kind`` is ``"facet"`` (y is row ``facet`` of ``B_a^-1``: the load's coefficient
    ``value`` on that generator is negative), ``"span"`` (B_a is singular and y is
    orthogonal to its span) or ``"farkas"`` (singular, y from an exact LP).
    """

    support: tuple[int, ...]
    kind: str
    y: tuple[Fraction, ...]
    value: Fraction
    facet: int | None = None

    def as_dict(self, names=None) -> dict:
        """Strict JSON: the support as a 0-based ``index_set`` beside its ``contacts``;
        ``facet`` 0-based (null unless ``kind == "facet"``); exact ``y`` and ``y . q``."""
        from ..._common.strict_json import exact_vector, indexed
        from ...lcp.exact import rounded_or_none, rounded_vector

        return {**indexed(self.support, names), "kind": self.kind,
                "facet": None if self.facet is None else int(self.facet),
                "facet_contact": None if self.facet is None or names is None
                else str(names[self.facet]),
                "value": rounded_or_none(self.value), "exact_value": str(Fraction(self.value)),
                "y": rounded_vector(self.y), "exact_y": exact_vector(self.y)}

    def summary(self) -> str:
        where = {"facet": f"coefficient {self.facet} of the load is negative",
                 "span": "the load is off the span of this singular cone",
                 "farkas": "an exact LP separates the load"}[self.kind]
        return f"cone {list(self.support)}: {where}"


@dataclass(frozen=True, eq=False)
class NoSolutionCertificate:
    """A checkable proof that the load ``load`` has no solution.

    By Farkas' lemma a y with ``y^T B_a >= 0`` and ``y . q < 0`` shows that
    ``q = B_a lam`` has no ``lam >= 0``, and the solutions are exactly such
    representations (3.2).  Either one :class:`ConeEvidence` per complementary cone
    (all 2^k supports, ``evidence``), or one vector for all of them (``common_y``):
    ``y >= 0`` with ``M^T y <= 0`` (in the B-plane: ``y^T A1 >= 0``, ``y^T A2 <= 0``)
    is nonnegative on every generator of every cone, so every load with ``y . q < 0``
    -- an open half-space -- has no solution, not even a feasible ``z`` (Ville's
    alternative to the strict feasibility of an S-matrix).  That form stays small for
    any k.
    """

    load: tuple[Fraction, ...]
    evidence: tuple[ConeEvidence, ...]
    space: str
    problem: object = field(repr=False, default=None)
    common_y: tuple[Fraction, ...] | None = None

    def verify(self) -> bool:
        """Re-check every cone from the problem's own data, in plain rational arithmetic."""
        P, N = _plain_generators(self.problem, self.space)
        k = len(P)
        if len(self.load) != k:
            return False
        q = [Fraction(v) for v in self.load]
        if self.common_y is not None:
            y = [Fraction(v) for v in self.common_y]
            return len(y) == k and _excludes(y, q, P, N, range(k), range(k))
        supports = {e.support for e in self.evidence}
        if len(supports) != len(self.evidence) or len(supports) != 1 << k:
            return False
        for e in self.evidence:
            if len(e.y) != k or any(not 0 <= i < k for i in e.support):
                return False
            y = [Fraction(v) for v in e.y]
            if not _excludes(y, q, P, N, [j for j in range(k) if j not in e.support],
                             e.support):
                return False
        return True

    def as_dict(self, names=None) -> dict:
        """Strict JSON: the exact load, whether :meth:`verify` passes, one entry per cone
        (or ``exact_common_y``, one vector for every cone, with ``cones`` empty)."""
        from ..._common.strict_json import exact_vector
        from ...lcp.exact import rounded_vector

        return {"load": rounded_vector(self.load), "exact_load": exact_vector(self.load),
                "space": self.space, "verified": self.verify(),
                "common_y": rounded_vector(self.common_y),
                "exact_common_y": None if self.common_y is None else
                exact_vector(self.common_y),
                "cones": [e.as_dict(names) for e in self.evidence]}

    def summary(self) -> str:
        if self.common_y is not None:
            return ("no solution: one Farkas vector y >= 0 with y^T M <= 0 and y . q < 0 "
                    "excludes every complementary cone")
        return (f"no solution: a Farkas vector for each of the {len(self.evidence)} "
                "complementary cones")


def _excludes(y, q, P, N, x_columns, y_columns) -> bool:
    """``y . P e_j >= 0`` (j in x_columns), ``-y . N e_j >= 0`` (j in y_columns), ``y.q < 0``."""
    k = len(y)
    for j in x_columns:
        if sum(y[i] * P[i][j] for i in range(k)) < 0:
            return False
    for j in y_columns:
        if sum(y[i] * N[i][j] for i in range(k)) > 0:
            return False
    return sum(a * b for a, b in zip(y, q, strict=True)) < 0


def _plain_generators(problem, space):
    """``(P, N)`` as Fractions: cone(a) has columns P e_i (i not in a), -N e_i (i in a)."""
    from ...lcp.exact import to_fraction
    from ...lcp.view import as_problem

    view = as_problem(problem)
    if space == "B":
        exact = view.mapping.exact  # the exact coefficients, not their float view
        P = [[to_fraction(v) for v in row] for row in exact.A1.entries]
        N = [[to_fraction(v) for v in row] for row in exact.A2.entries]
        return P, N
    em = view.require_lcp("the no-solution certificate").exact[0]
    k = em.shape[0]
    N = [[to_fraction(v) for v in row] for row in em.entries]
    P = [[Fraction(int(i == j)) for j in range(k)] for i in range(k)]
    return P, N


@dataclass(frozen=True, eq=False)
class AdversarialLoad:
    """One adversarial load.

    Attributes
    ----------
    kind : {"multiple", "no_solution"}
    q : ndarray
        The load, unit Euclidean norm, in the LCP's load space (B* of (3.2); B when A1
        is singular).  Its float value is the rounding of ``exact``.
    exact : tuple of Fraction
        The exact load that was solved and certified (in the family when one is given).
    count : int or float
        Its number of solutions, by exact enumeration (``math.inf`` for a continuum).
    margin : float
        Radius of the ball around q (within the load family) on which every load has at
        least ``count`` solutions (``multiple``) or none (``no_solution``).
    solutions : Solutions
        :func:`ncopt.solve` of the load (exact enumeration).
    t : ndarray or None
        Family coordinates: q is a positive multiple of ``q0 + D t``.
    loads : dict or None
        The load parameter values of that family member (a ContactProblem with ``vary``).
    certificate : NoSolutionCertificate or None
        For ``no_solution``: the proof of non-existence.
    optimal : bool
        The search for this load ran to its end (the deepest load of the largest
        count, as far as the optimiser can tell); False when it was cut short (e.g. by
        ``time_limit``) and this is the best verified load found so far.
    search : {"cells", "milp", "samples"}
        How it was found: the exact cell enumeration of a small family, the
        mixed-integer search over complementary patterns, or (the circular cone,
        :mod:`.cone_search`) a sampled applied force, margin 0.
    margin_proof : Solutions or None
        For a no-solution load without a certificate that covers the ball (large k):
        the complete search proving that no load of a box around q -- which contains
        the ball of radius ``margin`` -- has a solution
        (:func:`ncopt.analysis.adversary.load_search.box_lcp`).
    """

    kind: str
    q: np.ndarray
    exact: tuple
    count: int | float
    margin: float
    solutions: object = field(repr=False)
    t: np.ndarray | None = None
    loads: Mapping | None = None
    certificate: NoSolutionCertificate | None = field(default=None, repr=False)
    optimal: bool = True
    search: str = "cells"
    margin_proof: object = field(default=None, repr=False)

    def as_dict(self, names=None) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`).  ``count`` is null (and ``continuum``
        true)
        for infinitely many solutions; ``exact_q`` is the load that was solved."""
        from ..._common.strict_json import exact_vector, finite_or_none

        if names is None:
            names = _pair_names(self.solutions.problem)
        labels = {} if names is None else {"z": list(names), "w": list(names)}
        return {
            "kind": self.kind, "q": [float(v) for v in self.q],
            "exact_q": exact_vector(self.exact),
            "count": None if self.count == math.inf else int(self.count),
            "continuum": self.count == math.inf,
            "margin": finite_or_none(self.margin), "optimal": bool(self.optimal),
            "search": self.search,
            "t": None if self.t is None else [float(v) for v in self.t],
            "loads": None if self.loads is None else {str(n): float(v)
                                                      for n, v in self.loads.items()},
            "solutions": [s.as_dict(labels) for s in self.solutions.solutions],
            "certificate": None if self.certificate is None else
            self.certificate.as_dict(names),
            "margin_proof": None if self.margin_proof is None else
            {"method": self.margin_proof.method, "complete": bool(self.margin_proof.complete),
             "count": None if self.margin_proof.count == math.inf
             else int(self.margin_proof.count), "k": int(self.margin_proof.lcp.k)},
        }

    def summary(self) -> str:
        q = ", ".join(f"{v:.6g}" for v in self.q)
        what = "no solution" if self.kind == "no_solution" else \
            _count_text(self.count)
        text = f"{what} at the unit load q = ({q}), margin {self.margin:.4g}"
        if self.loads:
            text += " (" + ", ".join(f"{n} = {v:.6g}" for n, v in self.loads.items()) + ")"
        if not self.optimal:
            text += "; search cut short, not proven deepest"
        return text

    def verify(self) -> bool:
        """Re-solve the exact load by enumeration and re-check the certificate."""
        from ...solvers import solve

        if self.search == "samples":  # a sampled force of the circular cone: no margin
            from .cone_search import physical_count

            sols = solve(self.solutions.problem)
            return bool(sols.complete and physical_count(sols) == self.count != 1)
        sols = solve(self.solutions.problem, method=self.solutions.method)
        if sols.count != self.count or not sols.complete:
            return False
        if abs(float(np.linalg.norm(self.q)) - 1.0) > 1e-9 or not self.margin > 0:
            return False
        if self.kind == "no_solution":
            if self.count != 0:
                return False
            if self.certificate is not None:
                return self.certificate.verify()
            if self.margin_proof is None:
                return False
            proof = solve(self.margin_proof.problem, method="milp")
            return proof.complete and proof.count == 0
        return self.count >= 2


@dataclass(frozen=True, eq=False)
class AdversarialLoads(CountBounds):
    """What :func:`adversarial_loads` found.

    Attributes
    ----------
    multiple : AdversarialLoad or None
        The load with the most solutions, deepest inside its region; None when no load
        of the family has two or more (e.g. a P-matrix, Proposition 1).
    no_solution : AdversarialLoad or None
        A unit load with no solution, deepest; None when every load has one.
    counts : tuple of int or None
        The exact count spectrum over the family's generic loads.
    family : LoadFamily or None
    space : str
        ``"q"`` (the LCP's load, B* of (3.2)) or ``"B"`` (A1 singular).
    notes : tuple of str
        What was approximated or could not be decided.
    absent : tuple of str
        Kinds of load (``"multiple"``, ``"no_solution"``) proven not to exist although
        the spectrum is not exact (see :meth:`proven_absent`).
    counts_exact : bool
        ``counts`` is the exact spectrum; False when only bounds are known.
    counts_lower : tuple of int
        Counts realised by loads that were solved exactly (all of ``counts`` when
        exact).
    count_upper : int or None
        A proven upper bound on the number of solutions of a generic load.
    pair_names : tuple of str or None
        The contact of every pair (None for an LCP or a mapping).
    """

    multiple: AdversarialLoad | None
    no_solution: AdversarialLoad | None
    counts: tuple | None
    family: LoadFamily | None = None
    space: str = "q"
    notes: tuple[str, ...] = ()
    absent: tuple[str, ...] = ()

    def verify(self) -> bool:
        return all(x is None or x.verify() for x in (self.multiple, self.no_solution))

    def proven_absent(self, kind: str) -> bool:
        """No load of this kind exists (``"multiple"`` or ``"no_solution"``): decided by the
        exact spectrum, or proven (``absent``, e.g. by a nonzero degree)."""
        if getattr(self, kind) is not None:
            return False
        return bool(self.counts_exact) or kind in self.absent

    def as_dict(self) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`): both loads (null when none exists or
        none was
        found), the counts (null unless exact) with their bounds, family, notes."""
        names = self.pair_names
        return {
            "contacts": None if names is None else list(names), "space": self.space,
            "counts": None if self.counts is None else [int(c) for c in self.counts],
            "counts_exact": bool(self.counts_exact),
            "counts_lower": [int(c) for c in self.counts_lower],
            "count_upper": None if self.count_upper is None else int(self.count_upper),
            "family": None if self.family is None else self.family.as_dict(),
            "multiple": None if self.multiple is None else self.multiple.as_dict(names),
            "no_solution": None if self.no_solution is None else
            self.no_solution.as_dict(names),
            "notes": list(self.notes),
            "absent": [kind for kind in ("multiple", "no_solution") if self.proven_absent(kind)],
        }

    def summary(self) -> str:
        if self.counts is not None:
            counts = "solution counts {" + ", ".join(map(str, self.counts)) + "}"
        else:
            counts = "solution counts include {" + ", ".join(map(str, self.counts_lower)) \
                + "}" + ("" if self.count_upper is None else
                         f", none above {self.count_upper}") + " (bounds)"
        lines = [counts]
        for a, title in ((self.multiple, "most solutions"), (self.no_solution, "no solution")):
            kind = "multiple" if a is self.multiple else "no_solution"
            none = "no such load" if self.proven_absent(kind) else "none found"
            lines.append(f"{title}: " + (none if a is None else a.summary()))
        return "\n".join(lines)


def _count_text(count) -> str:
    if count == math.inf:
        return "infinitely many solutions"
    return f"{int(count)} solution{'' if count == 1 else 's'}"


def _pair_names(problem):
    from ...lcp.view import as_problem

    return None if problem is None else as_problem(problem).pair_names


# -- the family ----------------------------------------------------------------------------
@dataclass
class _Family:
    family: LoadFamily
    W: list  # k x p exact rational basis of V, scaled to integer columns (row-major)
    Wf: np.ndarray  # k x p orthonormal float basis of V
    affine: bool  # V = span(q0, D) with a positive q0 coefficient
    Dind: list  # indices of the independent columns of D used
    t0: np.ndarray | None  # linear family: q0 = D t0
    base: dict | None  # load parameter values of the problem


def _resolve_family(cs, vary) -> _Family | None:
    from ...lcp.exact import fmpq_of

    if vary is None:
        return None
    base = None
    if isinstance(vary, LoadFamily):
        fam = vary
    else:
        names = (vary,) if isinstance(vary, str) else tuple(vary)
        if not all(isinstance(n, str) for n in names):
            raise ProblemError(f"vary must be load parameter names or a LoadFamily, got {vary!r}")
        obj = cs.view.contact
        if obj is None:
            raise ProblemError("vary names load parameters, which only a ContactProblem has; "
                               "for an LCP or DefiningMapping pass a LoadFamily(q0, D)")
        if not names:
            raise ProblemError("vary must name at least one load parameter")
        if cs.space == "q":
            q0, D = obj.load_family(names)
        else:  # A1 singular: the family in the B-plane of (2.3)
            for n in names:
                if n not in obj.load_directions:
                    known = ", ".join(obj.load_directions) or "none"
                    raise ProblemError(f"vary names {n!r}, which is not a load parameter of "
                                       f"this problem (load parameters: {known})")
            q0 = cs.view.mapping.B
            D = np.column_stack([obj.reduced_load(obj.load_directions[n]) for n in names])
        fam = LoadFamily(q0, D, names)
        base = {n: float(obj.parameters[n]) for n in names}
    k = cs.k
    if fam.q0.shape[0] != k:
        raise ProblemError(f"family q0 must have {k} entries for this problem, "
                           f"got {fam.q0.shape[0]}")
    # independent columns of D, exactly
    cols: list[int] = []
    for j in range(fam.D.shape[1]):
        if _exact_rank(fam.D[:, cols + [j]]) > len(cols):
            cols.append(j)
    D = fam.D[:, cols]
    t0 = None
    scale = max(float(np.max(np.abs(fam.q0), initial=0.0)), float(np.max(np.abs(D), initial=0)))
    if cols:
        t0, *_ = np.linalg.lstsq(D, fam.q0, rcond=None)
        linear = float(np.max(np.abs(D @ t0 - fam.q0))) <= _LINEAR_TOL * max(scale, 1e-300)
    else:
        linear = not np.any(fam.q0)
    if linear and not cols:
        raise ProblemError("vary: the load family is the single load 0, which is not generic")
    basis = D if linear else np.column_stack([fam.q0, D])
    if not linear and _exact_rank(basis) < basis.shape[1]:  # pragma: no cover - by linear test
        raise ProblemError("vary: q0 lies in the span of the load directions")
    W = [[0] * basis.shape[1] for _ in range(k)]
    for c in range(basis.shape[1]):
        col = integer_direction([fmpq_of(v) for v in basis[:, c]])
        for i in range(k):
            W[i][c] = col[i]
    Wf, _ = np.linalg.qr(basis)
    if not linear:  # keep the q0 direction first and positive (the s > 0 side)
        if Wf[:, 0] @ fam.q0 < 0:
            Wf[:, 0] = -Wf[:, 0]
    return _Family(fam, W, Wf, not linear, cols, None if not linear else t0, base)


def _exact_rank(A: np.ndarray) -> int:
    import flint

    from ...lcp.exact import fmpq_of

    if A.size == 0:
        return 0
    return int(flint.fmpq_mat(A.shape[0], A.shape[1],
                              [fmpq_of(v) for v in A.reshape(-1)]).rank())


# -- float geometry of the arrangement -------------------------------------------------------
def _unit(n) -> np.ndarray:
    m = max(abs(v) for v in n)
    v = np.array([float(Fraction(x, m)) for x in n])
    return v / np.linalg.norm(v)


class _Geometry:
    """Facet normals as float rows in family coordinates u (q = Wf u), distance-normalised."""

    def __init__(self, cs, arr, fam: _Family | None):
        self.k = cs.k
        self.Wf = np.eye(cs.k) if fam is None else fam.Wf
        self.p = self.Wf.shape[1]
        self.rows = {}
        for h, n in enumerate(arr.normals):
            if h in arr.zero:
                continue
            r = self.Wf.T @ _unit(n)
            nr = np.linalg.norm(r)
            if nr > 0:
                self.rows[h] = r / nr
        self.s_row = _s_row(fam)  # s > 0 for a homogenised affine family

    def facet_rows(self, arr, mask) -> list[np.ndarray]:
        return [o * self.rows[h] for h, o in arr.facets[mask] if h in self.rows]


def _milp_outside(groups: list[np.ndarray], extra: np.ndarray | None, p: int):
    """max r: for every group one row c with c u <= -r; extra rows g u >= r; |u|_inf <= 1.

    Returns (u, chosen rows per group) or None.  The rows have unit norm, so
    ``|c u| <= |u|_2 <= sqrt(p)`` and ``sqrt(p) + 1`` is a valid big-M.
    """
    import cvxpy as cp

    from ..._common.highs import new_highs

    C = np.vstack(groups)
    big = math.sqrt(p) + 1.0
    u, r = cp.Variable(p), cp.Variable()
    b = cp.Variable(C.shape[0], boolean=True)
    cons = [C @ u + r <= big * (1 - b), r >= 0, r <= 1, u <= 1, u >= -1]
    start = 0
    for g in groups:
        cons.append(cp.sum(b[start:start + len(g)]) >= 1)
        start += len(g)
    if extra is not None:
        cons.append(extra @ u >= r)
    prob = cp.Problem(cp.Maximize(r), cons)
    new_highs()  # the first HiGHS of the process prints a banner to fd 1: muted there
    try:
        prob.solve(solver=cp.HIGHS)
    except cp.SolverError:
        return None
    if prob.status not in ("optimal", "optimal_inaccurate") or u.value is None or \
            r.value is None or r.value <= 0:
        return None
    uv = np.asarray(u.value, dtype=float)
    chosen = [g[int(np.argmin(g @ uv))] for g in groups]
    return uv, chosen


# -- the search ----------------------------------------------------------------------------
#: Below this many pairs the per-cone Farkas certificate (2^k cones) is built for sampled
#: no-solution loads, and exact enumeration decides counts; above, the complete MILP.
_SMALL_K = 12
#: Seconds one pattern MILP may take (its incumbents come early; proofs rarely do).
_MILP_SECONDS = 10.0
#: Seconds one box proof of a no-solution margin may take before the box stops growing.
_BOX_SECONDS = 5.0
#: ``search="auto"`` enumerates cells only up to this k (its optimisers see all 2^k cones).
_CELLS_K = 8
SEARCHES = ("auto", "cells", "milp")


def adversarial_loads(obj, vary=None, *, family=None, max_dim: int = 4,
                      time_limit: float | None = None, search: str = "auto",
                      max_cells: int | None = None, max_copies: int = 8, samples: int = 32,
                      seed: int = 0) -> AdversarialLoads:
    """The load with the most solutions and a load with none, each deepest in its region.

    Parameters
    ----------
    obj : LCP, DefiningMapping or ContactProblem
    vary : sequence of str or LoadFamily, optional
        Restrict the loads to a family: names of load parameters of a ContactProblem
        (``("Y", "M")``; the others stay at the problem's values, see
        :meth:`ContactProblem.load_family`), or an explicit ``LoadFamily(q0, D)``.
        Default: every load q of the LCP.
    family : same as vary
        Alias of ``vary`` (the name in DESIGN.md); give one of them.
    max_dim : int, optional
        Largest dimension of the load family (k for all loads) for which
        ``search="auto"`` enumerates the cell arrangement (exact); larger families use
        the mixed-integer search.
    time_limit : float, optional
        Seconds for the whole search (None: no limit).  When it runs out, the best
        verified loads found so far are returned with ``optimal=False``.
    search : {"auto", "cells", "milp"}, optional
        ``"cells"``: the exact cell enumeration (small families; raises ProblemError
        when it is not affordable); ``"milp"``: the mixed-integer search over
        complementary patterns (any k); ``"auto"``: cells when the family has
        dimension <= max_dim, k <= 8 and the cell bound is affordable, else milp.
    max_cells : int, optional
        Cell budget of the enumeration (default :data:`ncopt.analysis.singularities.MAX_CELLS`).
    max_copies : int, optional
        Most complementary patterns the MILP asks one load to lie in (default 8); a
        load with more solutions is still found and counted exactly, but not deepened.
    samples : int, optional
        Candidate loads tried for ``no_solution`` when no single Farkas vector exists
        (an S-matrix); each is proven solution-free by the complete search.
    seed : int, optional
        Seed of those candidates.

    Returns
    -------
    AdversarialLoads
        ``multiple`` and ``no_solution`` (None when no such load exists, e.g. for a
        P-matrix, or, after the MILP search, when none was found -- ``counts_exact``
        says which), the count spectrum ``counts`` over the family (exact from the
        cells; otherwise None with ``counts_lower``, ``count_upper``), ``notes``.

    Notes
    -----
    Cells: existence is decided exactly from the cell enumeration of
    :mod:`ncopt.analysis.cones`; the deepest load is found with an SOCP (``multiple``) or a
    MILP followed by an SOCP (``no_solution``), see the module docstring.  MILP
    search (:mod:`ncopt.analysis.adversary.load_search`): ``multiple`` from a mixed-integer program
    over
    m copies of the complementarity system sharing one load (m = 2, then more while
    loads with more solutions exist), polished by an SOCP inside the cones found;
    ``no_solution`` from one exact Farkas vector for every cone when M is not an
    S-matrix (margin 1, the largest possible), else from sampled loads proven
    solution-free.  Every returned load is solved by a complete exact method and its
    margin is computed from exact data and rounded down (for sampled no-solution
    loads of k > 12: proven by one more complete search over a box of loads).

    Examples
    --------
    >>> import ncopt
    >>> adv = ncopt.adversarial_loads(ncopt.LCP([[-1.0]], [0.0]))   # a fold
    >>> adv.multiple.count, adv.multiple.q.tolist(), adv.no_solution.q.tolist()
    (2, [1.0], [-1.0])

    References
    ----------
    Ivanov (2003), section 3 and Figs 2-3; section 2, (2.9)-(2.11).
    """
    from ..._common import validate as iv
    from ..._common.deadline import Deadline, TimeLimitReached
    from ...lcp.view import Criterion, as_problem
    from ..cones import ArrangementTooLarge, ArrangementUnsupported, ConeSystem, arrangement
    from ..singularities import MAX_CELLS

    view = as_problem(obj)
    if view.cone is not None:  # the circular cone: sampled forces (cone_search.py)
        from .cone_search import adversarial_cone

        return adversarial_cone(view, family if vary is None else vary,
                                time_limit=iv.time_limit(time_limit),
                                samples=iv.integer("samples", samples, minimum=1),
                                seed=iv.integer("seed", seed, minimum=0),
                                load_type=AdversarialLoad, result_type=AdversarialLoads)
    if vary is not None and family is not None:
        raise ProblemError("give the load family as vary or as family, not both")
    max_dim = iv.integer("max_dim", max_dim, minimum=1)
    time_limit = iv.time_limit(time_limit)
    search = iv.choice("search", search, SEARCHES)
    max_cells = MAX_CELLS if max_cells is None else iv.integer("max_cells", max_cells,
                                                               minimum=1)
    max_copies = iv.integer("max_copies", max_copies, minimum=2)
    samples = iv.integer("samples", samples, minimum=0)
    seed = iv.integer("seed", seed, minimum=0)
    deadline = Deadline(time_limit)
    vary = family if vary is None else vary
    if view.criterion is Criterion.PHYSICAL:
        # sticking contacts: witness loads of the physical count spectrum
        from ..certificates.physical import adversarial_sticking

        return adversarial_sticking(view.contact, vary)
    if view.no_pairs:
        return AdversarialLoads(None, None, (1,), notes=(
            "no contact carries a complementary pair: one solution for every load",),
            pair_names=())
    cs = ConeSystem(view)
    fam = _resolve_family(cs, vary)
    names = view.pair_names
    notes: list[str] = []
    dim = cs.k if fam is None else len(fam.W[0])
    fam_out = None if fam is None else fam.family
    try:
        p_matrix = cs.space == "q" and cs.k <= 16 and cs.is_p(deadline.check)
    except TimeLimitReached:
        p_matrix = False  # not decided: the searches below stop at once
    if p_matrix:
        return AdversarialLoads(None, None, (1,), fam_out, cs.space,
                                ("A* is a P-matrix: one solution for every load",),
                                pair_names=names)
    if search == "auto":
        search = "cells" if dim <= max_dim and cs.k <= _CELLS_K else "milp"
        fallback = True
    else:
        fallback = False
    if search == "cells":
        try:
            arr = arrangement(cs, None if fam is None else fam.W,
                              affine=fam is not None and fam.affine, deadline=deadline,
                              max_cells=max_cells)
        except ArrangementUnsupported as exc:
            return AdversarialLoads(None, None, None, fam_out, cs.space, (str(exc),),
                                    pair_names=names)
        except (ArrangementTooLarge, TimeLimitReached) as exc:
            why = str(exc) if isinstance(exc, ArrangementTooLarge) else \
                f"the cell enumeration did not finish within time_limit = {time_limit:g} s"
            if not fallback:
                raise ProblemError(f"search='cells': {why}") from None
            notes.append(f"{why}; the mixed-integer search was used instead")
        else:
            return _from_cells(cs, arr, fam, notes, names)
    search_ = _MilpSearch(cs, fam, deadline, notes, samples=samples, seed=seed)
    search_.sample()
    multiple = search_.multiple(max_copies)
    degree = search_.degree()
    no_solution = None
    if degree:
        notes.append(f"no_solution: the degree is {degree} (no principal minor vanishes), so "
                     "every load has a solution")
    else:
        no_solution = search_.no_solution()
    lower = tuple(sorted({a.count for a in (multiple, no_solution)
                          if a is not None and a.count != math.inf} | search_.generic_counts))
    upper = cs.count_upper(degree) if cs.k <= _SMALL_K and not deadline.expired() else None
    # all loads, nondegenerate: counts lie in |d|, |d| + 2, ..., upper; found all => exact
    exact = fam is None and degree is not None and upper is not None and \
        set(range(abs(degree), upper + 1, 2)) <= set(lower)
    if deadline.expired():
        notes.append(f"time_limit = {time_limit:g} s reached: the best verified loads found "
                     "so far are reported")
    return AdversarialLoads(multiple, no_solution, lower if exact else None, fam_out,
                            cs.space, tuple(notes), ("no_solution",) if degree else (),
                            counts_exact=exact, counts_lower=lower, count_upper=upper,
                            pair_names=names)


def _from_cells(cs, arr, fam, notes, names) -> AdversarialLoads:
    """The exact path: the deepest loads of the cells with the largest count and none."""
    counts = tuple(sorted({c.count for c in arr.cells}))
    geo = _Geometry(cs, arr, fam)
    finite = [c for c in arr.cells if c.count != math.inf]
    top = max((c.count for c in finite), default=0)
    multiple = None
    if top >= 2:
        multiple = _multiple(cs, arr, geo, fam, [c for c in finite if c.count == top], notes)
    no_solution = None
    if any(c.count == 0 for c in arr.cells):
        no_solution = _outside(cs, arr, geo, fam, [c for c in arr.cells if c.count == 0], notes)
    return AdversarialLoads(multiple, no_solution, counts,
                            None if fam is None else fam.family, cs.space, tuple(notes),
                            pair_names=names)


class _MilpSearch:
    """The mixed-integer load search of :mod:`ncopt.analysis.adversary.load_search`, verified
    exactly."""

    def __init__(self, cs, fam, deadline, notes, *, samples: int, seed: int):
        from .load_search import ExactFamily, float_generators

        self.cs, self.fam, self.deadline, self.notes = cs, fam, deadline, notes
        self.samples, self.seed = samples, seed
        k = cs.k
        self.Wf = np.eye(k) if fam is None else fam.Wf
        self.p = self.Wf.shape[1]
        self.s_row = _s_row(fam)
        self.efam = ExactFamily(k, None if fam is None else fam.W,
                                fam is not None and fam.affine)
        self.P, self.N = float_generators(cs)
        self.generic_counts: set[int] = set()
        self.sampled: list = []  # ((q, exact, sols), generic) of the sampled loads

    # -- verification ----------------------------------------------------------------------
    def solved(self, qf=None, exact=None, deadline=None):
        """(q, exact, solutions) at the family load nearest ``qf`` (or ``exact``), or None
        when the complete search did not finish by ``deadline`` (default: the search's)."""
        exact = _exact_in_family(self.cs, self.fam, qf) if exact is None else exact
        if not any(exact):
            return None
        q, exact = _normalised(exact)
        deadline = self.deadline if deadline is None else deadline
        sols, _ = self.cs.solve_generic(q, exact, time_limit=deadline.remaining())
        if not sols.complete:
            return None
        return q, exact, sols

    def generic(self, sols) -> bool:
        ok = self.cs.generic_masks(sols) is not None
        if ok:
            self.generic_counts.add(sols.count)
        return ok

    def degree(self) -> int | None:
        """The degree (sum of indices at a generic load, the same for all of them) when no
        principal minor vanishes (decided exactly for k <= 12), else None.

        A nonzero degree means every load has a solution: a load without one has a
        neighbourhood without one (the cones are closed), hence generic loads with none.
        """
        if self.cs.space != "q" or self.cs.k > _SMALL_K or self.deadline.expired() or \
                any(v == 0 for v in self.cs.minors().values()):
            return None
        sums = {sum(self.cs.index(m) for m in self.masks(got[2]))
                for got, generic in self.sampled if generic}
        if len(sums) > 1:  # pragma: no cover - the degree theorem
            raise SolverError(f"index sums {sorted(sums)} differ between generic loads of a "
                              "nondegenerate problem")
        return sums.pop() if sums else None

    def masks(self, sols) -> list[int]:
        return self.cs.generic_masks(sols) or []

    def load(self, kind, q, exact, sols, margin, *, optimal, certificate=None,
             margin_proof=None) -> AdversarialLoad:
        t, loads = _family_coordinates(self.fam, q)
        return AdversarialLoad(kind, q, exact, sols.count, margin, sols, t, loads,
                               certificate, optimal=optimal, search="milp",
                               margin_proof=margin_proof)

    # -- sampled loads ---------------------------------------------------------------------
    def sample(self) -> None:
        """Solve ``samples`` loads of the family exactly (at most a third of the time
        left): alternately random directions and projections of random points inside
        random complementary cones, which reach the regions where cones overlap."""
        rng = np.random.default_rng(self.seed)
        share = None if self.deadline.remaining() is None else self.deadline.remaining() / 3
        stop = self.deadline.within(share)
        for t in range(self.samples):
            if stop.expired():
                break
            if t % 2 == 0:
                u = rng.standard_normal(self.p)
            else:
                mask = int(rng.integers(0, 1 << self.cs.k))
                B = np.where([(mask >> i) & 1 for i in range(self.cs.k)], -self.N, self.P)
                u = self.Wf.T @ (B @ rng.exponential(size=self.cs.k))
            if self.s_row is not None and self.s_row @ u < 0:
                u = -u
            if not np.all(np.isfinite(u)) or not np.any(u):
                continue
            got = self.solved(self.Wf @ (u / np.linalg.norm(u)), deadline=stop)
            if got is not None:
                self.sampled.append((got, self.generic(got[2])))

    # -- several solutions -----------------------------------------------------------------
    def facet_rows(self, masks, with_s: bool = True) -> np.ndarray:
        rows = []
        for mask in masks:
            det, facet, _, _ = self.cs.basis(mask)
            if not det:
                continue
            for n in facet:
                r = self.Wf.T @ _unit(n)
                if np.linalg.norm(r) > 0:
                    rows.append(r / np.linalg.norm(r))
        if with_s and self.s_row is not None:
            rows.append(self.s_row)
        return np.vstack(rows) if rows else np.zeros((0, self.p))

    def multiple_at(self, u=None, got=None) -> AdversarialLoad | None:
        """The verified multiple-solution load at ``Wf u`` (or an already solved one)."""
        got = self.solved(self.Wf @ u) if got is None else got
        if got is None:
            return None
        q, exact, sols = got
        if sols.count < 2 or not self.generic(sols):
            return None
        margin = min(self.efam.facet_margin(self.cs, exact, self.masks(sols)),
                     self.efam.s_margin(exact))
        if not margin > 0:
            return None
        return self.load("multiple", q, exact, sols, margin, optimal=False)

    def deepened(self, a: AdversarialLoad) -> AdversarialLoad:
        """The deepest load inside every cone of a's solutions (an SOCP), if better."""
        from .load_search import deepest_point

        u = deepest_point(self.facet_rows(self.masks(a.solutions)), self.p)
        b = None if u is None or self.deadline.expired() else self.multiple_at(u)
        return b if b is not None and (b.count, b.margin) > (a.count, a.margin) else a

    def multiple(self, max_copies: int) -> AdversarialLoad | None:
        """The sampled loads with most solutions, deepened; then MILP moves: one more cone
        next to the best load's cones (``fixed``), else any m = count + 1 patterns."""
        best = None
        seen = sorted((got for got, generic in self.sampled
                       if generic and got[2].count >= 2), key=lambda g: -g[2].count)
        for got in seen[:3]:
            a = self.multiple_at(got=got)
            if a is not None:
                a = self.deepened(a)
                if best is None or (a.count, a.margin) > (best.count, best.margin):
                    best = a
        upper = self.cs.count_upper() if self.cs.k <= _SMALL_K else None
        finished = upper is not None and best is not None and best.count >= upper
        local = best is not None
        while not finished and not self.deadline.expired():
            if local:
                fixed = tuple(tuple(i for i in range(self.cs.k) if (mask >> i) & 1)
                              for mask in self.masks(best.solutions))
                out = self.pattern_search(len(fixed) + 1, fixed)
            else:
                m = 2 if best is None else best.count + 1
                if m > max_copies:
                    self.notes.append(f"multiple: max_copies = {max_copies} reached; loads "
                                      "with more solutions were not searched for")
                    break
                out = self.pattern_search(m, ())
            a = None if out.u is None else self.multiple_at(out.u)
            if a is None:
                if local:  # no verified cone next to best's: search all patterns
                    local = False
                    continue
                finished = out.status == "infeasible"
                if out.u is not None:
                    self.notes.append(f"multiple: the MILP's load in {m} cones did not "
                                      "verify as generic; the search stopped there")
                break
            a = self.deepened(a)
            if best is not None and (a.count, a.margin) <= (best.count, best.margin):
                local = False  # the local move did not help
                continue
            best = a
            finished = upper is not None and best.count >= upper
            local = True
        if best is None:
            return None
        return dataclasses.replace(best, optimal=finished)

    def pattern_search(self, m: int, fixed: tuple):
        from .load_search import pattern_milp

        left = self.deadline.remaining()
        return pattern_milp(self.P, self.N, self.Wf, m, s_row=self.s_row, improving=1,
                            fixed=fixed, time_limit=_MILP_SECONDS if left is None else
                            min(_MILP_SECONDS, left / 2))

    # -- no solution -----------------------------------------------------------------------
    def no_solution(self) -> AdversarialLoad | None:
        from .load_search import ville_vector

        cs = self.cs
        if self.deadline.expired():
            return None
        cols = [tuple(int(i == j) for i in range(cs.k)) for j in range(cs.k)] \
            if self.fam is None else [tuple(row[c] for row in self.fam.W)
                                      for c in range(self.p)]
        y = ville_vector(cs, self.efam, cols)
        if y is not None:
            a = self.halfspace_load(y)
            if a is not None:
                return a
        if self.deadline.expired():
            return None
        return self.sampled_no_solution()

    def halfspace_load(self, y) -> AdversarialLoad | None:
        """The deepest unit load of ``{y . q < 0}`` within the family, certified."""
        from .load_search import deepest_point

        d = self.Wf.T @ np.array([float(v) for v in self.efam.project(y)])
        d = -d / np.linalg.norm(d)
        u = d
        if self.s_row is not None:
            u = deepest_point(np.vstack([d, self.s_row]), self.p)
            if u is None:
                return None
        got = self.solved(self.Wf @ u)
        if got is None:
            return None
        q, exact, sols = got
        cert = NoSolutionCertificate(tuple(exact), (), self.cs.space, self.cs.obj,
                                     common_y=tuple(y))
        if sols.count != 0 or not cert.verify():
            return None
        self.generic_counts.add(0)
        margin = min(self.efam.distance_to_hyperplane(y, exact), self.efam.s_margin(exact))
        if not margin > 0:
            return None
        return self.load("no_solution", q, exact, sols, margin, optimal=self.s_row is None,
                         certificate=cert)

    def sampled_no_solution(self) -> AdversarialLoad | None:
        """The best of a few sampled no-solution loads (deepened when k is small)."""
        best = None
        tried = 0
        for got, _ in self.sampled:
            if self.deadline.expired() or tried == 3:
                break
            if got[2].count != 0:
                continue
            tried += 1
            a = self.certified_outside(*got)
            if a is not None and self.cs.k <= _SMALL_K:
                a = self.deepened_outside(a)
            if a is not None and (best is None or a.margin > best.margin):
                best = a
        if best is not None:
            self.notes.append("no_solution: sampled loads proven solution-free, the best one"
                              + (" deepened" if self.cs.k <= _SMALL_K else "")
                              + "; not proven the deepest")
        return best

    def deepened_outside(self, a: AdversarialLoad) -> AdversarialLoad:
        """Alternate: per cone, its most violated facet at the load; then the deepest load
        violating all of those (an SOCP).  Each step's value is at least the last's."""
        from .load_search import deepest_point

        groups = _candidates(self.cs, self.Wf,
                             lambda mask: self.facet_rows([mask], with_s=False))
        if not all(len(g) for g in groups):
            return a
        best, u = a, self.Wf.T @ a.q
        for _ in range(6):
            if self.deadline.expired():
                break
            A = -np.vstack([g[int(np.argmin(g @ u))] for g in groups])
            if self.s_row is not None:
                A = np.vstack([A, self.s_row])
            u = deepest_point(A, self.p)
            got = None if u is None else self.solved(self.Wf @ u)
            if got is None or got[2].count != 0:
                break
            b = self.farkas_outside(*got)
            if b is None or not b.margin > best.margin * (1 + 1e-9):
                break
            best = b
        return best

    def farkas_outside(self, q, exact, sols) -> AdversarialLoad | None:
        """A no-solution load with a Farkas vector per cone; margin: the distance to the
        nearest of their hyperplanes (exact, rounded down)."""
        cert = _certificate(self.cs, exact)
        if cert is None or not cert.verify():
            return None
        margin = min([self.efam.distance_to_hyperplane(e.y, exact) for e in cert.evidence]
                     + [self.efam.s_margin(exact)])
        if not margin > 0:
            return None
        return self.load("no_solution", q, exact, sols, margin, optimal=False,
                         certificate=cert)

    def certified_outside(self, q, exact, sols) -> AdversarialLoad | None:
        """A no-solution load with a margin proven by Farkas vectors (small k) or by the
        complete search over a box of loads around it."""
        from ...solvers import solve
        from .load_search import box_lcp

        if self.cs.k <= _SMALL_K:
            return self.farkas_outside(q, exact, sols)
        s_margin = self.efam.s_margin(exact)
        if self.cs.space != "q":
            return None
        sigma = float(np.linalg.svd(self.Wf, compute_uv=False).min()) * (1.0 - 1e-9)
        # grow the box while each proof is quick: the last proven radius is the margin
        proven, proof_of = None, None
        rho = Fraction(1, 64)
        while not self.deadline.expired() and rho <= 1:
            left = self.deadline.remaining()
            box = box_lcp(self.cs, self.Wf, exact, rho)
            proof = solve(box, method="milp", time_limit=_BOX_SECONDS if left is None
                          else min(_BOX_SECONDS, left / 2))
            if not proof.complete or proof.count != 0:
                if proven is None and proof.complete:
                    rho /= 8  # a solution within 1/64: start smaller
                    if rho < Fraction(1, 1 << 30):
                        break
                    continue
                break
            proven, proof_of = rho, proof
            rho *= 2
        if proven is None:
            return None
        margin = min(float(proven) * sigma, s_margin)
        if not margin > 0:
            return None
        return self.load("no_solution", q, exact, sols, margin, optimal=False,
                         margin_proof=proof_of)


def _deepest(A, p):
    from .load_search import deepest_point

    return deepest_point(A, p)


def _s_row(fam) -> np.ndarray | None:
    """For a homogenised affine family: the unit row of u -> s, the q0-coordinate of
    ``q = Wf u`` (family members are the loads with s > 0)."""
    if fam is None or not fam.affine:
        return None
    B = np.column_stack([fam.family.q0, fam.family.D[:, fam.Dind]])
    e = np.linalg.pinv(B)[0] @ fam.Wf
    return e / np.linalg.norm(e)


def _exact_in_family(cs, fam: _Family | None, qf: np.ndarray) -> tuple[Fraction, ...]:
    """An exact rational load of the family (V) next to the float unit load qf."""
    from ...lcp.exact import to_fraction

    if fam is None:
        return tuple(to_fraction(v) for v in qf)
    Wi = np.array([[float(v) for v in row] for row in fam.W])
    scale = np.max(np.abs(Wi), axis=0)
    v, *_ = np.linalg.lstsq(Wi / scale, qf, rcond=None)
    v = [to_fraction(x) / to_fraction(s) for x, s in zip(v, scale, strict=True)]
    return tuple(sum((fam.W[i][c] * v[c] for c in range(len(v))), Fraction(0))
                 for i in range(cs.k))


def _normalised(exact: tuple[Fraction, ...]) -> tuple[np.ndarray, tuple[Fraction, ...]]:
    """(unit float load, exact load) -- the exact load rescaled to norm 1 up to rounding."""
    from ...lcp.exact import to_fraction

    m = max(abs(v) for v in exact)
    f = np.array([float(v / m) for v in exact])
    s = to_fraction(1.0 / float(np.linalg.norm(f))) / m
    ex = tuple(v * s for v in exact)
    return np.array([float(v) for v in ex]), ex


def _family_coordinates(fam: _Family | None, q: np.ndarray):
    if fam is None:
        return None, None
    F = fam.family
    D = F.D[:, fam.Dind]
    if fam.affine:
        coef, *_ = np.linalg.lstsq(np.column_stack([F.q0, D]), q, rcond=None)
        tind = coef[1:] / coef[0]
    else:
        coef, *_ = np.linalg.lstsq(D, q, rcond=None)
        tind = coef - fam.t0
    t = np.zeros(F.D.shape[1])
    t[fam.Dind] = tind
    loads = None
    if fam.base is not None and F.names:
        loads = FrozenMapping({n: fam.base[n] + float(t[i])
                                        for i, n in enumerate(F.names)})
    return t, loads


def _multiple(cs, arr, geo: _Geometry, fam, cells, notes) -> AdversarialLoad | None:
    groups = {}
    for c in cells:
        groups.setdefault(c.cones, c)
    best = None
    for cones, cell in groups.items():
        rows = [r for m in cones for r in geo.facet_rows(arr, m)]
        if geo.s_row is not None:
            rows.append(geo.s_row)
        A = np.vstack(rows) if rows else np.zeros((0, geo.p))
        u = _deepest(A, geo.p) if rows else geo.Wf.T @ _unit(cell.point)
        if u is None:
            continue
        r = float(np.min(A @ u)) / max(np.linalg.norm(u), 1e-300) if rows else 1.0
        if best is None or r > best[0]:
            best = (r, u, cell)
    top = cells[0].count
    if best is not None:
        qf = geo.Wf @ best[1]
        load = _finish_multiple(cs, arr, geo, fam, qf / np.linalg.norm(qf), top)
        if load is not None:
            return load
    notes.append("multiple: the margin optimisation failed; an exact cell point is reported")
    for cell in cells:
        load = _finish_multiple(cs, arr, geo, fam, None, top,
                                exact=tuple(map(Fraction, cell.point)))
        if load is not None:
            return load
    raise SolverError(  # pragma: no cover - a cell point is strictly inside its cones
        f"no exact load with {top} solutions could be confirmed, although the cell "
        "enumeration found one")


def _finish_multiple(cs, arr, geo, fam, qf, top, exact=None) -> AdversarialLoad | None:
    exact = _exact_in_family(cs, fam, qf) if exact is None else exact
    q, exact = _normalised(exact)
    sols = cs.solve_at(q, exact=exact)
    if sols.count != top or not sols.complete:
        return None
    masks = _closed_cones(cs, exact)
    u = geo.Wf.T @ q
    rows = [r for m in masks for r in geo.facet_rows(arr, m)]
    if geo.s_row is not None:
        rows.append(geo.s_row)
    margin = float(np.min(np.vstack(rows) @ u)) if rows else 1.0
    if not margin > 0:
        return None
    t, loads = _family_coordinates(fam, q)
    return AdversarialLoad("multiple", q, exact, sols.count, margin, sols, t, loads)


def _closed_cones(cs, exact) -> list[int]:
    """Masks of the nonsingular complementary cones that contain the exact load."""
    import flint

    from ...lcp.exact import fmpq_of

    qv = flint.fmpq_mat(cs.k, 1, [fmpq_of(v) for v in exact])
    out = []
    for mask in range(1 << cs.k):
        det, _, _, inv = cs.basis(mask)
        if det:
            lam = inv * qv
            if all(lam[i, 0] >= 0 for i in range(cs.k)):
                out.append(mask)
    return out


def _candidates(cs, Wf: np.ndarray, facet_rows) -> list[np.ndarray]:
    """Per complementary cone, the unit rows c (in u) with ``c . u <= -r`` proving q outside
    (``facet_rows(mask)``: the oriented unit facet rows of a nonsingular cone)."""
    groups = []
    for mask in range(1 << cs.k):
        det, _, kernel, _ = cs.basis(mask)
        if det:
            rows = list(facet_rows(mask))
        else:
            rows = []
            for y in kernel:
                r = Wf.T @ _unit(y)
                if np.linalg.norm(r) > 1e-12:
                    r = r / np.linalg.norm(r)
                    rows.extend([r, -r])
        groups.append(np.vstack(rows) if rows else np.zeros((0, Wf.shape[1])))
    return groups


def _outside(cs, arr, geo: _Geometry, fam, cells, notes) -> AdversarialLoad | None:
    groups = _candidates(cs, geo.Wf, lambda mask: geo.facet_rows(arr, mask))
    extra = None if geo.s_row is None else geo.s_row[None, :]
    found = _milp_outside(groups, extra, geo.p) if all(len(g) for g in groups) else None
    if found is not None:
        u0, chosen = found
        A = -np.vstack(chosen)
        if extra is not None:
            A = np.vstack([A, extra])
        u = _deepest(A, geo.p)
        for cand in (u, u0):
            if cand is None:
                continue
            qf = geo.Wf @ cand
            load = _finish_outside(cs, geo, fam, groups, qf / np.linalg.norm(qf))
            if load is not None:
                return load
    notes.append("no_solution: the margin optimisation failed; an exact cell point is reported")
    for cell in cells:
        load = _finish_outside(cs, geo, fam, groups, None, exact=tuple(map(Fraction, cell.point)))
        if load is not None:
            return load
    raise SolverError(  # pragma: no cover - a zero cell always has a certificate
        "no exact load without solutions could be certified, although the cell enumeration "
        "found one")


def _finish_outside(cs, geo, fam, groups, qf, exact=None) -> AdversarialLoad | None:
    exact = _exact_in_family(cs, fam, qf) if exact is None else exact
    q, exact = _normalised(exact)
    sols = cs.solve_at(q, exact=exact)
    if sols.count != 0 or not sols.complete:
        return None
    cert = _certificate(cs, exact)
    if cert is None or not cert.verify():
        return None
    u = geo.Wf.T @ q
    margin = min((float(-np.min(g @ u)) if len(g) else -math.inf) for g in groups)
    if geo.s_row is not None:
        margin = min(margin, float(geo.s_row @ u))
    if not margin > 0:  # on a boundary within rounding: let the caller try another point
        return None
    t, loads = _family_coordinates(fam, q)
    return AdversarialLoad("no_solution", q, exact, 0, margin, sols, t, loads, cert)


def _certificate(cs, exact) -> NoSolutionCertificate | None:
    """For every cone a Farkas vector: a negative barycentric coordinate's row of B_a^-1,
    a normal of a singular cone's span, or the solution of an exact LP."""
    import flint

    from ...lcp.exact import fmpq_of, to_fraction

    k = cs.k
    qv = flint.fmpq_mat(k, 1, [fmpq_of(v) for v in exact])
    q = [Fraction(v) for v in exact]
    evidence = []
    for mask in range(1 << k):
        support = cs.members(mask)
        det, _, kernel, inv = cs.basis(mask)
        if det:
            lam = inv * qv
            best = None
            for i in range(k):
                if lam[i, 0] < 0:
                    row = [to_fraction(inv[i, j]) for j in range(k)]
                    depth = float(lam[i, 0]) / math.sqrt(sum(float(v) ** 2 for v in row))
                    if best is None or depth < best[0]:
                        best = (depth, i, row, to_fraction(lam[i, 0]))
            if best is None:
                return None
            evidence.append(ConeEvidence(support, "facet", tuple(best[2]), best[3], best[1]))
            continue
        ev = None
        for y in kernel:
            val = sum(Fraction(a) * b for a, b in zip(y, q, strict=True))
            if val != 0:
                yy = tuple(Fraction(a if val < 0 else -a) for a in y)
                ev = ConeEvidence(support, "span", yy, -abs(val))
                break
        if ev is None:
            ev = _farkas(cs, mask, q)
            if ev is None:
                return None
        evidence.append(ev)
    return NoSolutionCertificate(tuple(exact), tuple(evidence), cs.space, cs.obj)


def _farkas(cs, mask, q) -> ConeEvidence | None:
    """y with ``y^T B_a >= 0`` and ``y . q = -1`` by the exact simplex (None: q in the cone)."""
    import flint

    from ...lcp.exact import to_fraction
    from ...lcp.exact_lp import minimize

    k = cs.k
    cols = cs.columns(mask)
    z = flint.fmpq(0)
    # variables y+ (k), y- (k), s (k):  B^T (y+ - y-) - s = 0,  q.(y+ - y-) = -1
    A = []
    for j in range(k):
        row = [flint.fmpq(cols[j][i]) for i in range(k)] + \
              [flint.fmpq(-cols[j][i]) for i in range(k)] + \
              [flint.fmpq(-1) if t == j else z for t in range(k)]
        A.append(row)
    qq = [flint.fmpq(v.numerator, v.denominator) for v in q]
    A.append(qq + [-v for v in qq] + [z] * k)
    b = [z] * k + [flint.fmpq(-1)]
    res = minimize([z] * (3 * k), A, b)
    if res.status != "optimal":
        return None
    y = tuple(to_fraction(res.x[i] - res.x[k + i]) for i in range(k))
    return ConeEvidence(cs.members(mask), "farkas", y, Fraction(-1))

