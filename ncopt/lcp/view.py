"""One view of what users hand to ncopt: an LCP, a defining mapping or a contact problem.

Every public function (:func:`ncopt.solve`, :func:`ncopt.certify`, :func:`ncopt.classify`,
:func:`ncopt.adversarial_loads`, sweeps, ``ncopt analyze`` and the CLI) starts with
``view = as_problem(obj)`` and then asks the view, never the object's type or an error
message, what it is dealing with:

* ``view.no_pairs`` -- a contact problem whose every contact is frictionless and
  bilateral: a linear system with one solution, no complementarity at all;
* ``view.a1_singular`` -- A1 of (2.3) is exactly singular, so (3.2) has no LCP form;
  each consumer applies its own, documented policy (solve pivots to another basis,
  certify reports "not uniquely solvable" with a witness, classify works in the
  B-plane of (2.3));
* ``view.lcp`` -- the LCP of (3.2), built and made exact once, cached;
  ``view.matrix_lcp`` -- its matrix alone (``q = 0`` when ``B*`` is beyond the float
  range); ``view.all_bases_singular`` -- no complementary basis has an LCP form;
* ``view.pair_names`` -- the contact name of every complementary pair;
* ``view.criterion`` -- which uniqueness criterion applies (:class:`Criterion`): the
  principal-minor criterion of Proposition 1, or "one solution for every applied force in
  the load space";
* ``view.load_space`` -- the loads B of (2.3) that applied forces produce (None: every B);
* ``view.identify_by_physics`` -- solutions are identified and counted by their physical
  values, not by (x, y) (a sticking contact's pairs are not physics one-to-one).

The view protocol
-----------------
:func:`as_problem` knows the two problems of this layer, :class:`~ncopt.LCP` and
:class:`~ncopt.DefiningMapping`.  Any other object is a problem when it has a method
``problem_view()`` returning a :class:`ProblemView` of itself (``source`` the object);
:class:`ncopt.ContactProblem` implements it, so this layer never imports the mechanics
above it.  The view then carries the criterion, the load space and the physics map
(:meth:`ProblemView.physics`) that the entry points ask for.

The view is frozen; its derived forms are computed on first use and cached, so a
report that solves, certifies, classifies and searches loads builds A* once.

References
----------
Ivanov (2003), (2.3) and (3.2).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from enum import Enum

from ..errors import ProblemError

__all__ = ["Criterion", "ProblemView", "as_problem"]


class Criterion(Enum):
    """Which statement "the problem has exactly one solution for every load" means.

    ``P_MATRIX``: Proposition 1 applies -- every load q of the LCP (3.2) is a load of the
    problem and its solutions are the physical ones one-to-one, so uniqueness for every
    load is "A* is a P-matrix" (all principal minors positive).

    ``PHYSICAL``: for every applied force -- every load B of (2.3) in the problem's
    :attr:`ProblemView.load_space` -- exactly one solution, counted by its physical value
    (reactions and tangential reactions, hence accelerations).  This is the criterion of
    problems whose LCP is never P and whose LCP loads are not all physical: sticking
    contacts (:mod:`ncopt.analysis.certificates.physical`).
    """

    P_MATRIX = "p_matrix"
    PHYSICAL = "physical"


@dataclass(frozen=True, eq=False)
class ProblemView:
    """What a problem is, in the terms every algorithm needs (see the module notes).

    Attributes
    ----------
    source : LCP, DefiningMapping or ContactProblem
        The object the user passed (results keep it as ``problem``).
    kind : {"lcp", "mapping", "contact", "cone"}
    contact : ContactProblem or None
    mapping : DefiningMapping or None
        The paper's (2.3) (for a contact problem, over its complementary pairs);
        None for a plain LCP and for a contact problem without pairs.
    criterion : Criterion
        The uniqueness criterion that applies (``P_MATRIX`` for an LCP or a mapping).
    identify_by_physics : bool
        Two solutions with one physical value are one solution: true when the pairs do
        not describe the physics one-to-one (the free split of an open sticking contact's
        tangential acceleration, static indeterminacy).
    """

    source: object
    kind: str
    contact: object = None
    mapping: object = None
    criterion: Criterion = Criterion.P_MATRIX
    identify_by_physics: bool = False
    #: a problem with 3D contacts at rest (the circular friction cone, kind ``"cone"``):
    #: the object whose ``cone_data()`` gives its contact space; it has no pairs of (2.3)
    #: and :func:`ncopt.solve` sends it to the cone solver
    cone: object = None
    _lcp: object = field(default=None, repr=False)
    #: () -> LoadSpace or None, called once (the load space is exact work: on demand)
    _load_space: object = field(default=None, repr=False)
    #: numbers -> the physics map of (2.3) in that number type (None: no physics)
    _physics: object = field(default=None, repr=False)

    def __post_init__(self):
        if not isinstance(self.criterion, Criterion):
            raise ProblemError(f"criterion must be an ncopt.lcp.view.Criterion, "
                               f"got {self.criterion!r}")

    # -- what it is ---------------------------------------------------------------------
    @property
    def no_pairs(self) -> bool:
        """No contact carries a complementary pair (all frictionless and bilateral)."""
        return self.kind == "contact" and self.mapping is None

    @property
    def k(self) -> int:
        """Number of complementary pairs (0 when :attr:`no_pairs`)."""
        if self._lcp is not None:
            return self._lcp.k
        return 0 if self.mapping is None else self.mapping.k

    @functools.cached_property
    def pair_names(self) -> tuple[str, ...] | None:
        """The name of every pair (None for a plain LCP or mapping): its contact's name,
        ``"<contact>.t+"`` / ``"<contact>.t-"`` for the friction pairs of a sticking
        contact (:attr:`ContactProblem.pair_names`)."""
        if self.contact is None:
            return None
        return self.contact.pair_names

    def names(self, index_set) -> tuple[str, ...] | None:
        """Contact names of 0-based pair indices (None when pairs have no names)."""
        names = self.pair_names
        return None if names is None else tuple(names[i] for i in index_set)

    def label(self, i: int) -> str:
        """A pair as text: its contact name, else ``pair i`` (0-based)."""
        names = self.pair_names
        return names[i] if names is not None else f"pair {i}"

    @functools.cached_property
    def a1_singular(self) -> bool:
        """A1 of (2.3) is exactly singular (decided in rational arithmetic)."""
        if self.mapping is None:
            return False
        return not self.mapping.basis_nonsingular(())

    @functools.cached_property
    def load_space(self):
        """The loads B of (2.3) that applied forces produce, an exact basis
        (:class:`ncopt.mechanics.loads.LoadSpace`: ``basis``, ``dimension``, ``forces``);
        None when every load counts (an LCP, a mapping, a problem given in contact
        space)."""
        return None if self._load_space is None else self._load_space()

    def physics(self, numbers=None):
        """The map from a solution (x, y) of (2.3) to reactions, accelerations and modes
        (:class:`ncopt.mechanics.physics.PhysicsMap`), in the number type ``numbers``
        (:mod:`ncopt.lcp.arithmetic`; default exact rationals); None without physics (an LCP
        or a mapping)."""
        if self._physics is None:
            return None
        if numbers is None:
            from .arithmetic import EXACT

            numbers = EXACT
        return self._physics(numbers)

    # -- derived forms (cached) ---------------------------------------------------------
    @functools.cached_property
    def lcp(self):
        """The LCP of (3.2) (``M = A1^-1 A2`` exactly for a mapping), or None when A1 is
        singular or there are no pairs."""
        if self._lcp is not None:
            return self._lcp
        if self.mapping is None or self.a1_singular:
            return None
        return self.mapping.lcp()

    @functools.cached_property
    def matrix_lcp(self):
        """An LCP with the exact matrix of (3.2), for what depends on the matrix alone
        (the principal-minor criterion, the complementary cones, the count spectrum):
        :attr:`lcp`, or -- when the load ``B* = A1^-1 B`` is beyond the float range, which
        says nothing about ``A* = A1^-1 A2`` -- ``A*`` with ``q = 0``.  None when
        :attr:`lcp` is None."""
        from ..errors import FloatRangeError

        try:
            return self.lcp
        except FloatRangeError as exc:
            if exc.part != "load":
                raise
            return self.mapping.matrix_lcp()

    @functools.cached_property
    def solving_basis(self) -> tuple[int, ...]:
        """A complementary basis (pairs whose x and y swap roles) with a nonsingular
        matrix: ``()`` -- the (3.2) form -- whenever A1 is invertible.  ProblemError when
        :attr:`all_bases_singular`."""
        if self.mapping is None or not self.a1_singular:
            return ()
        return self.mapping.nonsingular_swap()

    @functools.cached_property
    def all_bases_singular(self) -> bool:
        """Every complementary basis of (2.3) is singular (decided exactly): the mapping
        has no LCP form in any basis (no :attr:`solving_lcp`); every complementary cone
        is lower-dimensional, so generic loads have no solution."""
        if self.mapping is None or not self.a1_singular:
            return False
        return self.mapping.first_nonsingular_swap() is None

    @functools.cached_property
    def solving_lcp(self):
        """The LCP a solver works on: :attr:`lcp`, or the pivoted form of a singular A1."""
        if self.no_pairs:
            return None
        if not self.solving_basis:
            return self.lcp
        return self.mapping.pivoted_lcp(self.solving_basis)

    def require_lcp(self, purpose: str):
        """:attr:`lcp`, or a ProblemError saying why ``purpose`` cannot have it."""
        if self.cone is not None:
            raise ProblemError(f"{purpose}: the problem has 3D contacts at rest (the circular "
                               "friction cone), which have no LCP form; solve it with "
                               "ncopt.solve, or its pyramid approximation with "
                               "friction='pyramid'")
        if self.no_pairs:
            raise ProblemError(f"{purpose}: no contact carries a complementary pair (every "
                               "contact is frictionless and bilateral)")
        if self.lcp is None:
            raise ProblemError(f"{purpose}: A1 is singular, so the defining mapping has no "
                               "LCP form (3.2)")
        return self.lcp


def as_problem(obj) -> ProblemView:
    """The one normaliser: an LCP, DefiningMapping, ContactProblem (or a view) as a view.

    Objects other than an LCP or a mapping give their own view through the protocol of
    the module notes: ``obj.problem_view()``.

    Raises
    ------
    ProblemError
        ``obj`` is none of these, or its ``problem_view()`` returns no ProblemView.

    Examples
    --------
    >>> import ncopt
    >>> view = ncopt.as_problem(ncopt.LCP([[2.0]], [-1.0]))
    >>> view.kind, view.k, view.no_pairs
    ('lcp', 1, False)
    """
    from .data import LCP, DefiningMapping

    if isinstance(obj, ProblemView):
        return obj
    if isinstance(obj, LCP):
        return ProblemView(obj, "lcp", _lcp=obj)
    if isinstance(obj, DefiningMapping):
        return ProblemView(obj, "mapping", mapping=obj)
    hook = getattr(type(obj), "problem_view", None)
    if callable(hook):
        view = obj.problem_view()
        if not isinstance(view, ProblemView):
            raise ProblemError(f"obj.problem_view() must return an ncopt.ProblemView, got "
                               f"{type(view).__name__} (from {type(obj).__name__})")
        return view
    raise ProblemError("obj must be an LCP, a DefiningMapping or a ContactProblem (or "
                       "implement problem_view(), see ncopt.lcp.view), "
                       f"got {type(obj).__name__}")
