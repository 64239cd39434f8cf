"""What :func:`ncopt.certify` returns: the verdict and everything that re-checks it.

Results are frozen data; :meth:`Certificate.verify` re-derives every claim from the
stored problem (see :mod:`ncopt.analysis.certificates.verify`), and every result has ``as_dict()``
(strict JSON, :mod:`ncopt._common.strict_json`) and a one-line ``summary()``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from ..._common.strict_json import exact, exact_vector, finite_or_none, indexed, plain
from ...errors import ProblemError
from ...lcp.exact import fractions_to_float, rounded_or_none, rounded_vector
from ...lcp.view import Criterion, as_problem
from .methods import Method

__all__ = ["Method", "WitnessSolution", "Witness", "BlockCertificate", "Certificate",
           "PhysicalSpectrum"]


# -- text and JSON pieces ---------------------------------------------------------------
def number_text(v) -> str:
    """A rational for one line of text: its float rounding (``.6g``), or beyond the
    float range (above or below) its decimal order of magnitude."""
    f = rounded_or_none(v)
    if f is not None and (f != 0 or v == 0):
        return f"{f:.6g}"
    f = Fraction(v)
    e = len(str(abs(f.numerator))) - len(str(f.denominator))
    return f"{'-' if f < 0 else ''}~1e{e}"


def where_text(index_set, contacts) -> str:
    """A set of pairs as text: contact names when there are some, else 0-based indices."""
    if contacts is not None:
        return f"contacts {', '.join(contacts)}"
    return f"pairs {list(index_set)}"


def _indexed(index_set, contacts) -> dict:
    names = None if contacts is None else dict(zip(index_set, contacts, strict=True))
    return indexed(index_set, names)


# -- witnesses ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False, kw_only=True)
class WitnessSolution:
    """One exact solution of the witness load, in LCP form ``w = M z + q``.

    For a defining mapping or a contact problem ``z = y`` and ``w = x`` of (2.3).
    """

    exact_z: tuple[Fraction, ...]
    exact_w: tuple[Fraction, ...]

    @property
    def z(self) -> np.ndarray:
        """Nearest floats of ``exact_z`` (+-inf beyond the float range)."""
        return fractions_to_float(self.exact_z)

    @property
    def w(self) -> np.ndarray:
        """Nearest floats of ``exact_w`` (+-inf beyond the float range)."""
        return fractions_to_float(self.exact_w)

    @property
    def degenerate(self) -> bool:
        """Some pair has ``z_i = w_i = 0`` (the load is on a cone boundary)."""
        return any(a == 0 and b == 0 for a, b in zip(self.exact_z, self.exact_w, strict=True))

    def as_dict(self) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`): float roundings and exact ``"p/q"``
        strings.

        A value beyond the float range is ``null`` beside its exact string.
        """
        return {"z": rounded_vector(self.exact_z), "w": rounded_vector(self.exact_w),
                "exact_z": exact_vector(self.exact_z), "exact_w": exact_vector(self.exact_w),
                "degenerate": self.degenerate}

    def summary(self) -> str:
        """One line: ``z = (...); w = (...)``, flagged when degenerate."""
        text = (f"z = ({', '.join(map(number_text, self.exact_z))}); "
                f"w = ({', '.join(map(number_text, self.exact_w))})")
        return text + (" (degenerate)" if self.degenerate else "")


@dataclass(frozen=True, eq=False, kw_only=True)
class Witness:
    """Evidence that a problem is not uniquely solvable for every load, checkable by
    anyone in exact arithmetic.

    One type for both criteria (:class:`ncopt.Criterion`, the certificate's
    ``criterion``); the fields of the other criterion are None.

    Attributes
    ----------
    index_set : tuple of int or None
        (P-matrix criterion.)  Pairs (0-based, in pair order) whose principal minor is
        non-positive.  For a singular A1 (``Method.SINGULAR_A1``) it is empty and
        ``minor`` is det A1 = 0.
    minor : Fraction or None
        The exact value of ``det M[index_set, index_set]`` (<= 0).
    minimal : bool or None
        Every proper principal submatrix of ``M[index_set, index_set]`` is P.
    vector : tuple of Fraction or None
        A sign-reversing vector x != 0, ``x_i (M x)_i <= 0`` for all i (Fiedler-Ptak):
        the difference of the two solutions.  For a singular A1: a null vector of A1.
    load : ndarray or None
        The LCP load q of ``w = M z + q`` (for a mapping, ``B* = A1^-1 B`` of (3.2)),
        scaled to unit Euclidean norm (for a mapping B has unit norm) -- or by the
        power of two nearest to that when only then the floats stay exact; zero when a
        zero minor leaves no other choice (M = [[0]]).  None for a singular A1 and for
        the physical criterion (its load is ``rhs``).
    exact_load : tuple of Fraction or None
        The load the solutions solve exactly.
    rhs, exact_rhs : ndarray / tuple of Fraction, or None
        For a defining mapping or contact problem: the right-hand side B of (2.3),
        ``A1 x - A2 y = B`` (the contact-space load), for which the solutions hold.
        For the physical criterion: the physical load B with ``count`` solutions.
    load_is_exact : bool or None
        The float vector a user would pass back -- ``load`` for an LCP, ``rhs`` for a
        mapping -- equals the exact one, so e.g.
        ``ncopt.solve(ncopt.LCP(M, w.load))`` has at least two solutions.  When False
        the nearest floats may not keep both solutions; use
        :meth:`Certificate.witness_problem`.
    solutions : tuple of WitnessSolution or None
        (P-matrix criterion.)  At least two distinct exact solutions of that load.
        (Physical criterion, a load found where two modes hold -- a mode's common face
        with another, or a singular mode's continuum.)  Two exact solutions of (2.3)
        at ``exact_rhs`` (``z = y``, ``w = x``) with different reactions, which
        :meth:`Certificate.verify` re-checks; None for a load of a counted cell.
    degenerate : bool or None
        Some solution has a pair with ``z_i = w_i = 0`` (forced by a zero minor).
    contacts : tuple of str or None
        For a ContactProblem: the names of the contacts in ``index_set``.
    count : int or float or None
        (Physical criterion.)  The number of physical solutions at ``exact_rhs``: 0,
        >= 2, or ``math.inf`` for a continuum of reactions.
    forces : ndarray or None
        (Physical criterion.)  Applied generalized forces Q that produce this load (up
        to a positive factor), at the problem's state; None when no force does.
    solved : Solutions or None
        (Physical criterion.)  :func:`ncopt.solve` of the problem with ``forces``.
    coordinates : tuple of Fraction or None
        (Physical criterion.)  The load's coordinates t in the basis V of the physical
        load space, ``B = V t``.
    """

    index_set: tuple[int, ...] | None = None
    minor: Fraction | None = None
    minimal: bool | None = None
    vector: tuple[Fraction, ...] | None = None
    load: np.ndarray | None = None
    exact_load: tuple[Fraction, ...] | None = None
    solutions: tuple[WitnessSolution, ...] | None = None
    load_is_exact: bool | None = None
    degenerate: bool | None = None
    contacts: tuple[str, ...] | None = None
    rhs: np.ndarray | None = None
    exact_rhs: tuple[Fraction, ...] | None = None
    count: int | float | None = None
    forces: np.ndarray | None = None
    solved: object = field(default=None, repr=False)
    coordinates: tuple | None = field(default=None, repr=False)

    @property
    def physical(self) -> bool:
        """A witness of the physical criterion (a load with ``count`` solutions)."""
        return self.count is not None

    def as_dict(self) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`): the 0-based ``index_set`` beside its
        ``contacts`` (null for a plain LCP or mapping), float roundings beside exact
        ``"p/q"`` strings in the ``exact_*`` fields, ``null`` for what does not apply."""
        physical = self.physical
        out = {
            **_indexed(() if self.index_set is None else self.index_set, self.contacts),
            "minor": None if self.minor is None else rounded_or_none(self.minor),
            "exact_minor": None if self.minor is None else exact(self.minor),
            "minimal": self.minimal,
            "vector": rounded_vector(self.vector), "exact_vector": exact_vector(self.vector),
            "load": rounded_vector(self.load), "exact_load": exact_vector(self.exact_load),
            "rhs": rounded_vector(self.rhs), "exact_rhs": exact_vector(self.exact_rhs),
            "load_is_exact": self.load_is_exact, "degenerate": self.degenerate,
            "solutions": (None if self.solved is None else self.solved.as_dict()["solutions"])
            if physical else [s.as_dict() for s in self.solutions],
        }
        if physical:  # the physical criterion's fields
            out.update({"summary": self.summary(),
                        # two exact solutions of (2.3) with different reactions, or null
                        "exact_solutions": None if self.solutions is None else
                        [s.as_dict() for s in self.solutions],
                        "count": None if self.count == math.inf else int(self.count),
                        "continuum": self.count == math.inf,
                        "forces": None if self.forces is None else plain(self.forces)})
        return out

    def summary(self) -> str:
        """One line: the failing minor (or the singular A1) and the witness load; for the
        physical criterion the load's count and the forces that make it."""
        if self.physical:
            what = "a continuum of" if self.count == math.inf else str(int(self.count))
            text = f"a physical load with {what} solution{'s' if self.count != 1 else ''}"
            if self.forces is not None:
                text += (" (applied forces Q = ("
                         + ", ".join(f"{v:.6g}" for v in self.forces) + "))")
            prob = None if self.solved is None else self.solved.problem
            if getattr(prob, "laws", None) and self.solved.solutions:
                # which pieces of the friction laws the solutions use: where uniqueness breaks
                pieces = [prob.law_pieces(s.reactions) for s in self.solved.solutions]
                text += "; friction-law pieces (0-based) of its solutions: " + ", ".join(
                    "{" + ", ".join(f"{n}: {i}" for n, i in p.items()) + "}" for p in pieces)
            return text
        n = len(self.solutions)
        if not self.index_set:
            head, load = "A1 is singular (det A1 = 0)", "the right-hand side B"
        else:
            head = (f"the principal minor on {where_text(self.index_set, self.contacts)} is "
                    f"{number_text(self.minor)} <= 0" + (" (minimal)" if self.minimal else ""))
            load = "a load"
        tail = "; degenerate" if self.degenerate else ""
        return f"{head}; {load} with {n} exact solution{'s' if n != 1 else ''}{tail}"


@dataclass(frozen=True, eq=False, kw_only=True)
class PhysicalSpectrum:
    """The physical solution counts over every physical load (criterion ``PHYSICAL``).

    Attributes
    ----------
    counts : tuple or None
        Counts on the open cells of the physical load space (``math.inf`` for a
        continuum of reactions); None when the cells were not all counted (the cell
        bound or the time limit; ``notes`` say which).
    exact : bool
        The counts are every count of a generic load (every cell was counted and no
        mode with a singular system makes a region the cells may not see).
    dimension : int
        d, the dimension of the physical load space.
    no_solution, most : Witness or None
        A load with no solution; a load with the largest count (>= 2 or a continuum).
    notes : tuple of str
        What limited the enumeration, if anything.
    """

    counts: tuple | None
    exact: bool
    dimension: int
    no_solution: Witness | None = None
    most: Witness | None = None
    notes: tuple = ()

    def as_dict(self) -> dict:
        """Strict JSON: the counts (``null`` for a continuum, listed in ``continuum``)."""
        counts = self.counts
        return {"counts": None if counts is None else
                [None if c == math.inf else int(c) for c in counts],
                "continuum": bool(counts and math.inf in counts),
                "counts_exact": self.exact, "dimension": self.dimension,
                "notes": list(self.notes)}


# -- blocks of a decomposition -----------------------------------------------------------
@dataclass(frozen=True, eq=False, kw_only=True)
class BlockCertificate:
    """One diagonal block of the block-triangular form and how it was decided.

    Attributes
    ----------
    index_set : tuple of int
        The pairs of the block (0-based, ascending).  Blocks are listed in an order in
        which the matrix is block upper triangular: ``M[b_j, b_i] = 0`` for j > i.
    is_p : bool or None
        The block's verdict (None: not decided, e.g. not reached before a failure).
    method : Method
        ``symmetric_pd``, ``h_matrix``, ``diagonal_lmi`` or ``exhaustive`` (``none``
        when undecided).
    diagonal : tuple of Fraction or None
        The positive diagonal of an ``h_matrix`` or ``diagonal_lmi`` block, in the
        order of ``index_set``.
    contacts : tuple of str or None
        For a ContactProblem: the block's contact names.
    info : dict
        The block's statistics (nodes of the exhaustive test, LMI status, ...).
    """

    index_set: tuple[int, ...]
    is_p: bool | None
    method: Method
    diagonal: tuple[Fraction, ...] | None = None
    contacts: tuple[str, ...] | None = None
    info: dict = field(default_factory=dict, repr=False)

    def as_dict(self) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`), like :meth:`Certificate.as_dict`."""
        return {**_indexed(self.index_set, self.contacts), "is_p": self.is_p,
                "method": self.method.value, "diagonal": rounded_vector(self.diagonal),
                "exact_diagonal": exact_vector(self.diagonal), "info": plain(self.info)}

    def summary(self) -> str:
        verdict = {True: "P", False: "NOT P", None: "undecided"}[self.is_p]
        return (f"block {where_text(self.index_set, self.contacts)}: {verdict} "
                f"(method {self.method.value})")


# -- the certificate ---------------------------------------------------------------------
@dataclass(frozen=True, eq=False, kw_only=True)
class Certificate:
    """The verdict of :func:`certify` and everything needed to re-check it.

    Attributes
    ----------
    problem : LCP, DefiningMapping or ContactProblem
        What was certified.
    criterion : Criterion
        The statement decided (the problem view's, :class:`ncopt.Criterion`).
        ``P_MATRIX``: Proposition 1, a unique solution for every load of the LCP.
        ``PHYSICAL`` (sticking contacts): exactly one physical solution (one value of
        the reactions, hence of the accelerations) for every applied force, i.e. every
        load of the physical load space.
    is_p : bool or None
        True: the criterion holds -- for ``P_MATRIX`` every principal minor of the
        matrix is positive, for ``PHYSICAL`` every physical load has exactly one
        physical solution.  False: it fails (see ``witness``).  None: not decided
        (``reason`` says why: e.g. the time limit or the cell bound).
    method : Method
    reason : str
        One sentence saying what was shown, or why nothing was.
    k : int
        Number of complementary pairs.
    matrix : tuple of tuple of Fraction, or None
        The exact matrix decided (M, or A* = A1^-1 A2); None for a singular A1 and
        for a problem without pairs.
    witness : Witness or None
        For ``is_p`` False.
    diagonal : tuple of Fraction or None
        The positive diagonal D of a ``diagonal_lmi`` certificate (``D M + M^T D``
        positive definite) or of an ``h_matrix`` one (``M D`` strictly row
        diagonally dominant).
    pair_names : tuple of str or None
        For a ContactProblem, the contact of each pair.
    blocks : tuple of BlockCertificate or None
        For ``method`` ``decomposed`` (and an undecided verdict reached through the
        decomposition): the diagonal blocks of the block-triangular form, in order,
        each with its own method.  None when the matrix was decided whole.
    info : dict
        Statistics (nodes visited, doubtful pivots decided in balls or exactly, ...).
    time : float
        Seconds spent by :func:`certify`.
    spectrum : PhysicalSpectrum or None
        For ``PHYSICAL``: the counts over the cells of the physical load space.
    notes : tuple of str
        For ``PHYSICAL``: what limited the decision, if anything.
    """

    problem: object
    is_p: bool | None
    method: Method
    reason: str
    k: int
    criterion: Criterion = Criterion.P_MATRIX
    matrix: tuple[tuple[Fraction, ...], ...] | None = field(default=None, repr=False)
    witness: Witness | None = None
    diagonal: tuple[Fraction, ...] | None = None
    pair_names: tuple[str, ...] | None = None
    blocks: tuple[BlockCertificate, ...] | None = field(default=None, repr=False)
    info: dict = field(default_factory=dict, repr=False)
    time: float = 0.0
    spectrum: PhysicalSpectrum | None = None
    notes: tuple = ()

    @property
    def M(self) -> np.ndarray | None:
        """The certified matrix rounded to floats (None when there is none)."""
        if self.matrix is None:
            return None
        return np.array([fractions_to_float(row) for row in self.matrix]).reshape(self.k, self.k)

    def verify(self, *, exact_limit: int = 18, time_limit: float | None = None) -> bool | None:
        """Re-check the certificate from ``problem``, independently of how it was made.

        The exact matrix is recomputed from the stored problem (A* by an exact
        rational solve), then, by verdict:

        * False: the witness minor is ``det M[a, a]`` exactly and <= 0, the vector is
          non-zero and sign-reversing, every solution satisfies ``w = M z + q``,
          ``z, w >= 0``, ``z . w = 0`` exactly (and ``A1 x - A2 y = B`` for a mapping),
          there are at least two distinct ones, and the flags (``load_is_exact``,
          ``degenerate``, contact names) are true.  For a singular A1: ``det A1 = 0``.
        * True by ``symmetric_pd`` / ``diagonal_lmi``: the exact leading principal
          minors of ``M + M^T`` / ``D M + M^T D`` are positive (and D > 0).
        * True by ``h_matrix``: ``d > 0``, ``m_ii > 0`` and
          ``m_ii d_i > sum_{j != i} |m_ij| d_j`` exactly.
        * True by ``exhaustive``: for ``k <= exact_limit`` every principal minor is
          re-decided in exact integer arithmetic (a fraction-free Schur-complement
          tree, independent of the float code); above it the rigorous ball-arithmetic
          test is re-run with the pairs in reverse order (exact where balls cannot
          decide) -- exact arithmetic for all 2^k minors would take too long.
        * ``decomposed`` (any verdict with ``blocks``): the blocks partition the pairs
          and ``M[b_j, b_i] = 0`` exactly for every later block j, so every principal
          minor is the product of the blocks' minors; then every block claimed P is
          re-checked as above on its submatrix, and a witness lies in a block
          claimed not P.
        * None claims nothing beyond its blocks: True when the stored matrix is the
          problem's.
        * The physical criterion (``criterion`` ``PHYSICAL``): for False, the witness
          load is ``V t`` of the physical load space and the exact mode visit counts
          its solutions again (``count``, not 1); for True, every cell of the physical
          load space is counted again and the modes' common faces re-examined.

        Parameters
        ----------
        exact_limit : int, optional
            Largest k re-decided in exact integer arithmetic (exhaustive claims).
        time_limit : float, optional
            Seconds for the re-check (the exhaustive claims cost about what the test
            did); when it passes first, None.

        Returns
        -------
        bool or None
            False when anything fails to check (never raises on a tampered
            certificate); None only when ``time_limit`` stopped the re-check.
        """
        from ..._common import validate as iv
        from ..._common.deadline import Deadline, TimeLimitReached
        from .verify import verify_certificate

        deadline = Deadline(iv.time_limit(time_limit))
        try:
            return verify_certificate(self, exact_limit, deadline)
        except TimeLimitReached:
            return None
        except (ArithmeticError, ValueError, TypeError, IndexError, AttributeError,
                KeyError, ProblemError):
            return False

    def witness_problem(self):
        """The problem with the witness load: ``ncopt.solve`` on it finds >= 2 solutions.

        An LCP with ``M`` and the load, or for a mapping ``DefiningMapping(A1, A2,
        rhs)`` when ``load_is_exact``; otherwise the LCP form carrying the exact matrix
        and load (so that exact decisions use them).  None when there is no witness.
        """
        from ...lcp.data import LCP
        from ...lcp.exact import ExactMatrix

        w = self.witness
        if w is None:
            return None
        if w.physical:  # the physical criterion: the problem with the witness's forces
            if w.solved is not None:  # made with the exact forces (w.forces are floats)
                return w.solved.problem
            return None if w.forces is None else self.problem.with_forces(w.forces)
        view = as_problem(self.problem)
        if view.mapping is not None and w.load_is_exact:
            return view.mapping.with_B(w.rhs)  # the exact coefficients kept
        if view.a1_singular:
            raise ProblemError("A1 is singular: the witness has no LCP form and its rhs is "
                               "not exactly a float vector; use witness.exact_rhs")
        if view.kind == "lcp" and w.load_is_exact:
            return view.lcp.with_q(w.load)  # keeps the LCP's exact matrix, if any
        scale = _power_of_two_scale(self.matrix)  # a finite float view of any exact M
        em = ExactMatrix([[v * scale for v in row] for row in self.matrix])
        eq = [v * scale for v in w.exact_load]
        return LCP.exactly(np.array([fractions_to_float(r) for r in em.entries]),
                           fractions_to_float(eq), exact_M=em, exact_q=eq)

    def summary(self) -> str:
        """One line: the verdict, in the problem's terms."""
        from ...lcp.data import LCP

        if self.criterion is Criterion.PHYSICAL:
            verdict = {True: "one solution for every physical load",
                       False: "NOT uniquely solvable for every physical load",
                       None: "undecided"}[self.is_p]
            tail = "" if self.witness is None else f"; {self.witness.summary()}"
            counts = None if self.spectrum is None else self.spectrum.counts
            if self.method is Method.CONE_MONOTONE:  # proven for every force, no cells
                counts = (1,)
            prob = as_problem(self.problem).contact
            what = "sticking contacts" if prob is None or prob.sticking \
                else "friction laws with breakpoints"
            return f"{what}: {verdict} (counts {counts}){tail}"

        what = "M" if isinstance(self.problem, LCP) else "A*"
        if self.is_p is True:
            return (f"{what} is a P-matrix: a unique solution for every load "
                    f"(method {self.method.value}, k = {self.k}, {self.time:.3g} s)")
        if self.is_p is None:
            return f"undecided (method {self.method.value}): {self.reason}"
        w = self.witness
        if self.method is Method.SINGULAR_A1:
            return f"not uniquely solvable: {self.reason}"
        return (f"{what} is NOT a P-matrix: the principal minor on "
                f"{where_text(w.index_set, w.contacts)} is {number_text(w.minor)} <= 0 "
                f"(method {self.method.value}, {self.time:.3g} s)")

    def as_dict(self) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`): the verdict, the method by value, the
        exact
        matrix (``exact_matrix``, ``"p/q"`` strings) beside its float rounding, the
        witness (:meth:`Witness.as_dict`), the positive diagonal (``exact_diagonal``)
        and the blocks of a decomposition (:meth:`BlockCertificate.as_dict`), ``null``
        for what does not apply; ``info`` made JSON-safe."""
        return {
            "is_p": self.is_p, "method": self.method.value, "reason": self.reason,
            "summary": self.summary(),
            "k": self.k, "pair_names": None if self.pair_names is None else list(
                self.pair_names),
            "matrix": None if self.matrix is None else [rounded_vector(r) for r in self.matrix],
            "exact_matrix": None if self.matrix is None else [exact_vector(r)
                                                              for r in self.matrix],
            "witness": None if self.witness is None else self.witness.as_dict(),
            "diagonal": rounded_vector(self.diagonal),
            "exact_diagonal": exact_vector(self.diagonal),
            "blocks": None if self.blocks is None else [b.as_dict() for b in self.blocks],
            "info": plain(self.info), "time": finite_or_none(self.time),
            "criterion": self.criterion.value,
            **(self.spectrum.as_dict() if self.spectrum is not None else {}),
            "notes": list(self.notes),
        }

    def __repr__(self) -> str:
        return f"<Certificate: {self.summary()}>"


def _power_of_two_scale(rows) -> Fraction:
    """1, or when some |entry| of rational rows is beyond the float range, the power of
    two bringing the largest into [1, 2) (the LCP's solutions z do not change)."""
    from ...lcp.exact import binary_exponent

    top = max((binary_exponent(v) for row in rows for v in row if v != 0), default=0)
    return Fraction(1) if top < 1000 else Fraction(2) ** -top
