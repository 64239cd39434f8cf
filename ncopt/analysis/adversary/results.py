"""What :func:`ncopt.adversarial_loads` returns: the loads, their no-solution
certificates and the count bounds (frozen results that re-check themselves)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from ...errors import ProblemError
from ...lcp.view import Criterion
from ..cones import CountBounds

__all__ = ["LoadFamily", "ConeEvidence", "NoSolutionCertificate", "AdversarialLoad",
           "AdversarialLoads", "count_text"]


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


@dataclass(frozen=True, kw_only=True)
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


@dataclass(frozen=True, eq=False, kw_only=True)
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

    Under the physical criterion (sticking contacts, ``criterion`` ``PHYSICAL``) the
    load is a B of (2.3) in the physical load space and the proof is the exact mode
    visit: every combination of contact modes is empty there (``evidence`` empty).
    """

    load: tuple[Fraction, ...]
    evidence: tuple[ConeEvidence, ...]
    space: str
    problem: object = field(repr=False, default=None)
    common_y: tuple[Fraction, ...] | None = None
    criterion: Criterion = Criterion.P_MATRIX

    def verify(self) -> bool:
        """Re-check every cone from the problem's own data, in plain rational arithmetic
        (physical criterion: every combination of contact modes is empty at the load B,
        by the exact mode visit again)."""
        if self.criterion is Criterion.PHYSICAL:
            from ..certificates.physical import physical_count

            return not self.evidence and physical_count(self.problem, self.load) == 0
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
                "space": self.space, "criterion": self.criterion.value,
                "verified": self.verify(),
                "common_y": rounded_vector(self.common_y),
                "exact_common_y": None if self.common_y is None else
                exact_vector(self.common_y),
                "cones": [e.as_dict(names) for e in self.evidence]}

    def summary(self) -> str:
        if self.criterion is Criterion.PHYSICAL:
            return "every combination of contact modes is empty at this load (exact LPs)"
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
    # the matrix alone: B* = A1^-1 B (possibly beyond the float range) plays no part
    lcp = view.matrix_lcp or view.require_lcp("the no-solution certificate")
    em = lcp.exact[0]
    k = em.shape[0]
    N = [[to_fraction(v) for v in row] for row in em.entries]
    P = [[Fraction(int(i == j)) for j in range(k)] for i in range(k)]
    return P, N


@dataclass(frozen=True, eq=False, kw_only=True)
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
        least ``count`` solutions (``multiple``) or none (``no_solution``), rounded
        down; 0 only for a region thinner than the float range (a note says so; the
        exact load is still inside it).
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
            count_text(self.count)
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
        if abs(float(np.linalg.norm(self.q)) - 1.0) > 1e-9 or not self.margin >= 0:
            return False
        if self.margin == 0 and self.kind == "multiple":
            # a region thinner than the float range (margin 0 is the only float below
            # its radius): the load must still be generic, inside every cone it lies in
            from ..cones import ConeSystem

            if ConeSystem(self.solutions.problem).generic_masks(sols) is None:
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


@dataclass(frozen=True, eq=False, kw_only=True)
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
    continuum_load : tuple of Fraction or None
        A load with infinitely many solutions (degenerate problems: on the span of a
        singular complementary cone), exact; such loads form no region, so
        ``multiple`` does not report them, but they do have several solutions.
    singular : bool
        Some complementary cone is singular: loads on its span may have infinitely
        many solutions, so "no load has several solutions" is never claimed.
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
    continuum_load: tuple | None = None
    singular: bool = False

    def verify(self) -> bool:
        return all(x is None or x.verify() for x in (self.multiple, self.no_solution))

    def proven_absent(self, kind: str) -> bool:
        """No load of this kind exists (``"multiple"`` or ``"no_solution"``): decided by the
        exact spectrum, or proven (``absent``, e.g. by a nonzero degree)."""
        if getattr(self, kind) is not None:
            return False
        if kind == "multiple" and (self.singular or self.continuum_load is not None):
            return False  # generic counts say nothing of a singular cone's span
        return bool(self.counts_exact) or kind in self.absent

    def as_dict(self) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`): both loads (null when none exists or
        none was
        found), the counts (null unless exact) with their bounds, family, notes."""
        from ..._common.strict_json import exact_vector
        from ...lcp.exact import rounded_vector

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
            "continuum_load": rounded_vector(self.continuum_load),
            "exact_continuum_load": None if self.continuum_load is None else
            exact_vector(self.continuum_load),
        }

    def summary(self) -> str:
        if self.counts is not None:
            counts = "solution counts {" + ", ".join(map(str, self.counts)) + "}"
        else:
            counts = "solution counts include {" + ", ".join(map(str, self.counts_lower)) \
                + "}" + ("" if self.count_upper is None else
                         f", none above {self.count_upper}") + " (bounds)"
        lines = [counts]
        for kind, title in (("multiple", "most solutions"), ("no_solution", "no solution")):
            a = getattr(self, kind)
            none = "no such load" if self.proven_absent(kind) else "none found"
            if a is None and kind == "multiple" and self.continuum_load is not None:
                q = ", ".join(f"{float(v):.6g}" for v in self.continuum_load)
                none = (f"no region with several solutions, but infinitely many at q = "
                        f"({q}) (the span of a singular complementary cone)")
            lines.append(f"{title}: " + (none if a is None else a.summary()))
        return "\n".join(lines)


def count_text(count) -> str:
    if count == math.inf:
        return "infinitely many solutions"
    return f"{int(count)} solution{'' if count == 1 else 's'}"


def _pair_names(problem):
    from ...lcp.view import as_problem

    return None if problem is None else as_problem(problem).pair_names
