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
* ``view.pair_names`` -- the contact name of every complementary pair.

The view is frozen; its derived forms are computed on first use and cached, so a
report that solves, certifies, classifies and searches loads builds A* once.

References
----------
Ivanov (2003), (2.3) and (3.2).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

from ..errors import ProblemError

__all__ = ["ProblemView", "as_problem"]


@dataclass(frozen=True, eq=False)
class ProblemView:
    """What a problem is, in the terms every algorithm needs (see the module notes).

    Attributes
    ----------
    source : LCP, DefiningMapping or ContactProblem
        The object the user passed (results keep it as ``problem``).
    kind : {"lcp", "mapping", "contact"}
    contact : ContactProblem or None
    mapping : DefiningMapping or None
        The paper's (2.3) (for a contact problem, over its complementary pairs);
        None for a plain LCP and for a contact problem without pairs.
    """

    source: object
    kind: str
    contact: object = None
    mapping: object = None
    _lcp: object = field(default=None, repr=False)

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
        from .data import nonsingular

        return not nonsingular(self.mapping.A1)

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
    def solving_basis(self) -> tuple[int, ...]:
        """A complementary basis (pairs whose x and y swap roles) with a nonsingular
        matrix: ``()`` -- the (3.2) form -- whenever A1 is invertible."""
        if self.mapping is None or not self.a1_singular:
            return ()
        return self.mapping.nonsingular_swap()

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
        if self.no_pairs:
            raise ProblemError(f"{purpose}: no contact carries a complementary pair (every "
                               "contact is frictionless and bilateral)")
        if self.lcp is None:
            raise ProblemError(f"{purpose}: A1 is singular, so the defining mapping has no "
                               "LCP form (3.2)")
        return self.lcp


def as_problem(obj) -> ProblemView:
    """The one normaliser: an LCP, DefiningMapping, ContactProblem (or a view) as a view.

    Raises
    ------
    ProblemError
        ``obj`` is none of these.

    Examples
    --------
    >>> import ncopt
    >>> view = ncopt.as_problem(ncopt.LCP([[2.0]], [-1.0]))
    >>> view.kind, view.k, view.no_pairs
    ('lcp', 1, False)
    """
    from ..mechanics.contact_problem import ContactProblem
    from .data import LCP, DefiningMapping

    if isinstance(obj, ProblemView):
        return obj
    if isinstance(obj, LCP):
        return ProblemView(obj, "lcp", _lcp=obj)
    if isinstance(obj, DefiningMapping):
        return ProblemView(obj, "mapping", mapping=obj)
    if isinstance(obj, ContactProblem):
        mapping = obj.mapping() if obj.pair_contacts else None
        return ProblemView(obj, "contact", contact=obj, mapping=mapping)
    raise ProblemError("obj must be an LCP, a DefiningMapping or a ContactProblem, "
                       f"got {type(obj).__name__}")
