"""The fundamental problem at one instant, in contact space, and its defining mapping.

A :class:`ContactProblem` holds ``gdd = G N + H |N| + c`` (the contact-space form of the
paper's (1.4); for the Painleve-Klein rod, (2.5)) with the kinds of the contacts and,
when the scene has mechanics, the generalized quantities at the instant, so that a
solution maps back to reactions and generalized accelerations.  Its
:meth:`~ContactProblem.mapping` is the paper's system (2.3) with the complementary pairs
(1.5), (1.6) and (2.2):

* unilateral contact j: ``x_j = gdd_j``, ``y_j = N_j`` (x, y >= 0, x y = 0);
* bilateral contact j: ``gdd_j = 0``, ``N_j = x_j - y_j``, ``|N_j| = x_j + y_j``;
* a frictionless bilateral contact is a linear equation: it is eliminated (a Schur
  complement), not carried as a pair.

Sticking contacts (planar, zero slip, with friction) carry two more pairs each,
``(aT+, lambda)`` and ``(kappa, aT-)`` (:mod:`ncopt.mechanics.reduction`); an open one
does not fix the split of aT, so its solutions are identified by their physics
(:mod:`ncopt.solvers.physical`).  Friction laws with breakpoints add one pair per
breakpoint (:mod:`ncopt.mechanics.friction`).

Exact data: the float arrays are the fast path; every decision is taken on the exact data
(:attr:`ContactProblem.exactness`): the scene's mechanics evaluated at the parameters'
exact values (:mod:`ncopt.mechanics.rigorous_scene`), reduced again in rationals or balls
by the same code (:meth:`~ContactProblem.space`, :meth:`~ContactProblem.mapping_data`),
and mapped back to physics by :mod:`ncopt.mechanics.physics`.  The checks and the
reduction of one instant are :mod:`ncopt.mechanics.instant`.

Made by :meth:`ncopt.Scene.problem`, :meth:`ContactProblem.from_mechanics_values` or
:meth:`ContactProblem.from_matrices`; a problem is its own :class:`ncopt.ProblemView`
through :meth:`ContactProblem.problem_view` (the protocol of :mod:`ncopt.lcp.view`).
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from .._common import validate as iv
from ..errors import ProblemError, SceneError
from ..lcp.arithmetic import BALL, EXACT, FLOAT, Numbers
from ..lcp.data import DefiningMapping
from .friction import Breaks, breaks_of
from .instant import KINDS, MODES, ZERO_SLIP, checked_fields, instant_fields
from .reduction import (
    FAITHFUL,
    defining_mappings,
    exact_mapping_group,
    reduce_mechanics,
    scaled_min_eigenvalue,
)
from .residual import check_redundancy

__all__ = ["ContactProblem", "KINDS", "MODES", "ZERO_SLIP"]



@dataclass(frozen=True, eq=False)
class ContactProblem:
    """The fundamental problem at one instant, in contact space: ``gdd = G N + H|N| + c``.

    Made by :meth:`Scene.problem`, :meth:`from_mechanics_values` or
    :meth:`from_matrices`.  Frozen, validated data.

    Attributes
    ----------
    G, H : (k, k) ndarray
    c : (k,) ndarray
        The normal rows of contact space (the paper's (1.4), (2.5)).
    kinds : tuple of {"unilateral", "bilateral"}
    contact_names : tuple of str
    sticking : tuple of int
        Contacts with friction and zero slip at the instant (planar): they carry the
        tangential reaction F as an unknown (see the module notes).
    tangential : dict or None
        The tangent rows of the sticking contacts in contact space, for
        ``aT = W_TN N + W_TT F + H_T |N| + c_T`` (and ``gdd`` gains ``W_TN^T F``):
        keys ``"W_TN"`` (s, k), ``"W_TT"`` (s, s), ``"H_T"`` (s, k), ``"c_T"`` (s,),
        ``"mu"`` (s,).  None without sticking contacts.
    eliminated : tuple of int
        Frictionless bilateral contacts, eliminated from the complementarity problem.
    pair_contacts : tuple of int
        The contacts that carry a normal complementary pair, in pair order.
    pair_names : tuple of str
        A name per complementary pair: the contact's name for its normal pair,
        ``"<name>.t+"`` and ``"<name>.t-"`` for the friction pairs of a sticking contact.
    mechanics : dict or None
        ``C, h, Q, J, Jdot_qdot, T, Tdot_qdot, D, q, qdot, slip, mu`` at the instant
        (None for contact-space scenes), the floats the scene evaluated.
    exact_mechanics : ExactMechanics or None
        For a scene's problem: its mechanics Function and the parameter values, whose
        rigorous evaluation gives the exact data (:attr:`exactness`).
    load_directions : dict of str to ndarray
        ``dc / d(load parameter)`` for the scene's load parameters (c is affine in them).
    laws : tuple of FrictionLaw or None
        Per contact, its friction law with float entries (:mod:`ncopt.mechanics.friction`)
        when one has breakpoints; None when every contact follows Coulomb's law (H then
        carries everything).  H and the sticking ``mu`` hold the first slopes ``mu0``;
        each breakpoint is one more pair (role ``"break i"``), and the criterion becomes
        the physical one over the loads with these breakpoints (the load space's offset).
    """

    G: np.ndarray
    H: np.ndarray
    c: np.ndarray
    kinds: tuple[str, ...]
    contact_names: tuple[str, ...]
    scene: str = ""
    parameters: Mapping[str, float] = field(default_factory=dict)
    coordinate_names: tuple[str, ...] | None = None
    mechanics: Mapping[str, np.ndarray] | None = field(default=None, repr=False)
    load_directions: Mapping[str, np.ndarray] = field(default_factory=dict, repr=False)
    sticking: tuple[int, ...] = ()
    tangential: Mapping[str, np.ndarray] | None = field(default=None, repr=False)
    laws: tuple | None = field(default=None, repr=False)
    #: The scene's mechanics at the parameters' exact values
    #: (:class:`~ncopt.mechanics.rigorous_scene.ExactMechanics`), the source of the exact
    #: data; None: the floats of ``mechanics`` are the data.
    exact_mechanics: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        for attr, val in checked_fields(self).items():
            object.__setattr__(self, attr, val)
        names, G = self.contact_names, self.G
        check_redundancy(G, names, self.mechanics)
        # the elimination (exact when floats cannot do it) refuses contacts whose
        # reactions are not determined: at construction, like redundant ones
        self._reduction  # noqa: B018
        for j in () if self.laws is None else self.eliminated:
            if self.laws[j] is not None:
                raise SceneError(f"contact {names[j]!r}: its friction law has breakpoints but "
                                 "no contact row feels its friction (the contact would be "
                                 "eliminated); give it Coulomb's law")

    @property
    def k(self) -> int:
        return len(self.kinds)

    # -- generalized contact space: normal rows, then the sticking contacts' tangent rows
    def space(self, numbers: Numbers = FLOAT) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(W, Hx, cx)``: ``a = W r + Hx |N| + cx`` with ``r = (N, F_K)``, ``a = (gdd, aT_K)``
        (the generalized contact space of :mod:`ncopt.mechanics.reduction`).

        In floats (default) the values the scene evaluated; with ``numbers=EXACT`` the
        exact reduction of the problem's data: of its mechanics at their exact values
        (:meth:`mechanics_in`) when it has mechanics, else of G, H, c.
        """
        if numbers is FLOAT:
            return self._float_space
        return self._derived("space", numbers, self._space_in)

    @functools.cached_property
    def _float_space(self):
        if not self.sticking:
            return self.G, self.H, self.c
        t = self.tangential
        W = np.block([[self.G, t["W_TN"].T], [t["W_TN"], t["W_TT"]]])
        return W, np.vstack([self.H, t["H_T"]]), np.concatenate([self.c, t["c_T"]])

    def _derived(self, what: str, numbers: Numbers, build):
        """``build(numbers)`` computed once per number type (a cache that is not pickled:
        balls do not pickle, and everything here is recomputed from the fields)."""
        cache = self.__dict__.setdefault("_cache", {})
        key = (what, numbers)
        if key not in cache:
            with numbers.context():
                cache[key] = build(numbers)
        return cache[key]

    def __getstate__(self):
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def __setstate__(self, state):
        self.__dict__.update(state)

    def _space_in(self, nb: Numbers):
        if self.mechanics is None:  # given in contact space: G, H, c are the data
            return tuple(nb.array(a) for a in self._float_space)
        m = self.mechanics_in(nb)
        stuck = np.diag(self.mechanics["D"]) == 0
        W, Hx, cx = reduce_mechanics(
            m["C"][None], m["h"][None], m["J"][None], m["Jdot_qdot"][None], m["T"][None],
            m["Tdot_qdot"][None], self.mechanics["slip"][None], stuck[None], m["Q"][None],
            m["mu"][None], tangents=self.sticking, numbers=nb)
        return W[0], Hx[0], cx[0]

    def mapping_data(self, numbers: Numbers):
        """``(A1, A2, B)`` of the defining mapping (2.3) in a number type: the reduction
        of :meth:`space` in that type (the exact data of :meth:`mapping`)."""
        if numbers is FLOAT:
            return self.mapping().data(FLOAT)

        def build(nb):
            if nb is not BALL and not self.exact_from_mechanics:
                g = self._group  # the float mapping's exact values (see exact_from_mechanics)
                return nb.array(g.A1[0]), nb.array(g.A2[0]), nb.array(g.B[0])
            (g,) = self._groups(nb, self.eliminated)
            return g.A1[0], g.A2[0], g.B[0]

        return self._derived("mapping", numbers, build)

    #: Largest number of coordinates (and of contacts) whose mechanics are reduced to
    #: (2.3) in exact rationals: the cost grows like n^4 (the exact C^-1 J^T has
    #: n-fold longer numbers than the data): about 0.1 s at n = 32 and 4-5 s at n = 64
    #: (``benchmarks/bench_exact_mechanism.py --lcp-only``, a loaded machine).
    EXACT_REDUCTION_MAX = 32

    @functools.cached_property
    def exact_from_mechanics(self) -> bool:
        """Whether the exact data of :meth:`mapping` (what the methods' proofs are about)
        are the exact reduction of the mechanics (True), or the exact values of the
        float mapping (False: a problem given in contact space, whose G, H, c are the
        data, or one with more than :attr:`EXACT_REDUCTION_MAX` coordinates or contacts,
        whose proofs are then about the mapping computed in floats).  Nearly redundant
        contacts are always reduced exactly (:mod:`ncopt.mechanics.reduction`)."""
        if self.mechanics is None:
            return False
        if not self._faithful:
            return True
        n = self.mechanics["C"].shape[0]
        return max(n, self.k) <= self.EXACT_REDUCTION_MAX

    def mechanics_in(self, numbers: Numbers = FLOAT) -> dict:
        """The mechanics at the instant in a number type: ``C, h, Q, J, Jdot_qdot, T,
        Tdot_qdot, mu`` and ``d`` (``mu_j sign(v_j)`` of sliding contacts, 0 at sticking
        or frictionless ones).  Exactly, the floats' values, with C made symmetric
        (``(C + C^T) / 2``: a mass matrix is, its floats may miss by a rounding)."""
        m = self.mechanics
        if m is None:
            raise ProblemError("this problem is given in contact space: it has no mechanics")
        if numbers is FLOAT:
            return {**{key: m[key] for key in ("C", "h", "Q", "J", "Jdot_qdot", "T",
                                                "Tdot_qdot", "mu")}, "d": np.diag(m["D"])}
        return self._derived("mechanics", numbers, self._mechanics_in)

    @property
    def exactness(self) -> str:
        """What the exact data (every decision's) are: ``"exact"`` (the scene's mechanics
        at the parameters' exact values, a rational graph), ``"enclosed"`` (Arb balls:
        sin, cos, sqrt; see :mod:`ncopt.mechanics.rigorous_scene`), ``"floats"`` (the
        float mechanics given, or a graph without a rigorous value there:
        ``exact_mechanics.failure``) or ``"given"`` (contact space)."""
        if self.mechanics is None:
            return "given"
        if self.exact_mechanics is None or not self.exact_from_mechanics \
                or self.exact_mechanics.failure is not None:
            return "floats"  # (a large problem's data: its float mapping's exact values)
        return "exact" if self.exact_mechanics.exact else "enclosed"

    def balls(self, prec: int):
        """The number type of Arb balls at ``prec`` bits for this problem: with
        :meth:`space` / :meth:`mapping_data` it gives enclosures of the exact data
        (of the mechanism, for an ``"enclosed"`` problem)."""
        from ..lcp.arithmetic import balls

        return balls(prec)

    def _mechanics_in(self, numbers: Numbers) -> dict:
        m = self.mechanics
        if self.exactness in ("exact", "enclosed"):
            return self.exact_mechanics.mechanics_in(numbers, m)
        out = {key: numbers.array(m[key]) for key in ("h", "Q", "J", "Jdot_qdot", "T",
                                                       "Tdot_qdot", "mu")}
        C = numbers.array(m["C"])
        out["C"] = (C + C.T) / 2
        out["d"] = numbers.array(np.diag(m["D"]))
        return out

    @functools.cached_property
    def _faithful(self) -> bool:
        """The float contact space fixes the problem: given (no mechanics), or a Delassus
        matrix G of the normal rows whose scaled smallest eigenvalue is above
        :data:`FAITHFUL` (else the contacts are nearly redundant and the contact space is
        recomputed exactly from the mechanics; the tangent rows of sticking contacts may
        be dependent: static indeterminacy)."""
        if self.mechanics is None:
            return True
        return bool(scaled_min_eigenvalue(self.G[None])[0] > FAITHFUL)

    @functools.cached_property
    def _space_exact(self):
        """``(W, Hx, cx)`` as exact rationals (fmpq_mat): the floats' values, or for a
        contact space that is not :attr:`_faithful`, the exact reduction of the mechanics."""
        import flint

        if self._faithful and self.exactness == "floats":
            space = tuple(EXACT.array(a) for a in self._float_space)
        else:
            space = self.space(EXACT)  # the exact reduction of the mechanics

        def matrix(a):
            a = a.reshape(a.shape[0], -1)
            return flint.fmpq_mat(a.shape[0], a.shape[1], list(a.ravel()))

        return tuple(matrix(a) for a in space)

    def breaks(self, numbers: Numbers = FLOAT) -> Breaks | None:
        """The breakpoints of the contacts' friction laws in a number type (a batch of
        one, :class:`ncopt.mechanics.friction.Breaks`); None under Coulomb's law."""
        return breaks_of(self.laws, numbers)

    def law_pieces(self, reactions) -> dict:
        """Contact name -> the piece (0-based) of its friction law that ``|N|`` lies on,
        for the contacts whose law has breakpoints (``FrictionLaw.piece``)."""
        return {self.contact_names[j]: law.piece(abs(float(reactions[j])))
                for j, law in enumerate(self.laws or ()) if law is not None}

    @functools.cached_property
    def _reduction(self):
        """``(group, exact)``: the defining mapping's group, and whether the eliminated
        contacts were solved for exactly (an unfaithful space, or an ill-conditioned
        eliminated block: floats would lose their reactions or raise)."""
        mu = self.tangential["mu"] if self.sticking else None
        if self._faithful:
            W, Hx, cx = self._float_space
            (group,) = defining_mappings(self.kinds, W[None], Hx[None], cx[None], self.sticking,
                                         None if mu is None else mu[None], guard=FAITHFUL,
                                         eliminated=self.eliminated, breaks=self.breaks())
            if not group.doubtful[0]:
                return group, False
        if self.sticking and self.exactness != "floats":
            mu = self.mechanics_in(EXACT)["mu"][list(self.sticking)]
        group = exact_mapping_group(self.kinds, *self._space_exact, self.sticking, mu,
                                    self.contact_names, derived=not self._faithful,
                                    breaks=self.breaks(EXACT))
        return group, True


    @functools.cached_property
    def eliminated(self) -> tuple[int, ...]:
        """Frictionless bilateral contacts, eliminated from the complementarity problem:
        bilateral, not sticking, and no contact row feels their friction (a column of H
        that vanishes), decided on the exact data when floats could err."""
        Hx = self._float_space[1]
        E = tuple(j for j in range(self.k) if self.kinds[j] == "bilateral"
                  and j not in self.sticking and not Hx[:, j].any())
        if self.mechanics is None:
            return E  # the floats are the data
        d = np.diag(self.mechanics["D"])
        doubt = [j for j in range(self.k) if self.kinds[j] == "bilateral"
                 and j not in self.sticking and d[j] != 0]
        if not doubt:
            return E  # d_j = 0 exactly: an exact zero column in every number type
        exact_zero = {j for j in doubt if self._column_vanishes(j)}
        return tuple(j for j in range(self.k) if (j in E and j not in doubt)
                     or j in exact_zero)

    def _column_vanishes(self, j: int) -> bool:
        """Column j of the exact Hx is 0: a ball enclosure shows a nonzero entry, else
        exact arithmetic decides."""
        if any(not v.contains(0) for v in self.space(BALL)[1][:, j]):
            return False
        return bool(EXACT.is_zero(self.space(EXACT)[1][:, j]).all())

    def _groups(self, nb: Numbers, eliminated):
        W, Hx, cx = self.space(nb)
        mu = None
        if self.sticking:
            mu = (self.mechanics_in(nb)["mu"][list(self.sticking)]
                  if self.exactness != "floats" else nb.array(self.tangential["mu"]))[None]
        return tuple(defining_mappings(self.kinds, W[None], Hx[None], cx[None], self.sticking,
                                       mu, numbers=nb, eliminated=eliminated,
                                       breaks=self.breaks(nb)))

    @property
    def _group(self):
        return self._reduction[0]

    @functools.cached_property
    def pair_contacts(self) -> tuple[int, ...]:
        return self._group.pair_contacts

    @functools.cached_property
    def pair_roles(self) -> tuple[tuple[int, str], ...]:
        """``(contact, role)`` per pair, role ``"normal"``, ``"t+"``, ``"t-"`` or
        ``"break i"`` (the i-th breakpoint of the contact's friction law)."""
        return self._group.roles

    @functools.cached_property
    def pair_names(self) -> tuple[str, ...]:
        return tuple(self.contact_names[j] if role == "normal"
                     else f"{self.contact_names[j]}.{role}" for j, role in self.pair_roles)

    # -- the view protocol, physics and loads -------------------------------------------
    def problem_view(self):
        """This problem as an :class:`ncopt.ProblemView` (the protocol of
        :mod:`ncopt.lcp.view`): its mapping, the criterion that applies -- physical with
        sticking contacts, whose LCP is never P and whose pairs are not physics one to
        one --, the load space and the physics map."""
        return self._view

    @functools.cached_property
    def _view(self):
        from ..lcp.view import Criterion, ProblemView

        sticking = bool(self.sticking)
        # breakpoints: the loads of their pairs are the constants N_b, not free
        physical = sticking or self.breaks() is not None
        return ProblemView(
            self, "contact", contact=self, mapping=self._mapping,
            criterion=Criterion.PHYSICAL if physical else Criterion.P_MATRIX,
            identify_by_physics=sticking, _load_space=self.load_space, _physics=self.physics)

    def physics(self, numbers: Numbers = EXACT):
        """The map from (x, y) of (2.3) to reactions, accelerations and modes in a number
        type (:class:`ncopt.mechanics.physics.PhysicsMap`; built once per type)."""
        from .physics import physics_map

        return self._derived("physics", numbers, lambda nb: physics_map(self, nb))

    def load_space(self):
        """The loads B of (2.3) that applied forces produce, an exact basis
        (:class:`ncopt.mechanics.loads.LoadSpace`); None for a problem given in contact
        space (every load counts)."""
        return None if self.mechanics is None else self._load_space

    @functools.cached_property
    def _load_space(self):
        from .loads import load_space

        return load_space(self)

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_matrices(cls, G, H, c, kinds, *, contact_names=None, scene: str = "",
                      parameters: Mapping | None = None,
                      load_directions: Mapping | None = None) -> ContactProblem:
        """A problem given in contact space (no generalized coordinates)."""
        kinds = (kinds,) * np.shape(G)[0] if isinstance(kinds, str) else tuple(kinds)
        names = tuple(contact_names) if contact_names is not None else tuple(
            f"contact{j + 1}" for j in range(len(kinds)))
        return cls(G=G, H=H, c=c, kinds=kinds, contact_names=names, scene=scene,
                   parameters=parameters or {}, load_directions=load_directions or {})

    @classmethod
    def from_mechanics_values(cls, *, scene, parameters, contact_names, kinds,
                              coordinate_names, C, h, Q, J, Jdot_qdot, T, slip, gap, gap_rate,
                              mu, q, qdot, load_directions=None, Tdot_qdot=None,
                              load_forces=None, laws=None,
                              exact_mechanics=None) -> ContactProblem:
        """Reduce Lagrange's equations at one instant to contact space.

        Parameters
        ----------
        C, h, Q, J, Jdot_qdot, T, slip, gap, gap_rate, mu, q, qdot
            The mechanics at the instant (see :mod:`ncopt.mechanics.reduction`): row j of T
            is the unit tangent row ``t_j^T dp_j/dq``, ``slip_j`` the signed slip speed
            along it.  A contact with friction and zero slip sticks (planar).
        load_directions : mapping of str to (k,) array, optional
            ``dc/d(load)`` of the normal rows.
        Tdot_qdot : (k,) array, optional
            ``Tdot qdot``, the velocity term of the tangential accelerations; needed
            only for sticking contacts while the system moves (it is 0 when qdot = 0).
        load_forces : mapping of str to (n,) array, optional
            ``dQ/d(load)``; gives the load directions of every row (the tangent rows of
            sticking contacts included), so that load families work with sticking.
        laws : sequence of FrictionLaw or None, optional
            Per contact (None: Coulomb's law with ``mu``), numeric; ``mu`` then holds
            each law's first slope (see :attr:`laws`).
        """
        return cls(**instant_fields(
            scene=scene, parameters=parameters, contact_names=contact_names, kinds=kinds,
            coordinate_names=coordinate_names, C=C, h=h, Q=Q, J=J, Jdot_qdot=Jdot_qdot, T=T,
            slip=slip, gap=gap, gap_rate=gap_rate, mu=mu, q=q, qdot=qdot,
            load_directions=load_directions, Tdot_qdot=Tdot_qdot, load_forces=load_forces,
            laws=laws, exact_mechanics=exact_mechanics))

    def with_forces(self, Q) -> ContactProblem:
        """The same instant with other applied generalized forces Q (n entries).

        Everything else (mass matrix, state, contacts, friction) is kept, exactly: the
        exact mechanics too, with Q exact (floats are their binary values, Fractions stay
        exact), so decisions on the new problem are about the same mechanism; used to
        report a physical load (e.g. a witness of non-uniqueness) as a problem of its own.
        """
        if self.mechanics is None:
            raise ProblemError("with_forces needs a problem with mechanics (generalized "
                               "coordinates); this one is given in contact space")
        m, k, em = self.mechanics, self.k, self.exact_mechanics
        Qf = iv.real_vector("Q", Q, m["C"].shape[0])
        return ContactProblem.from_mechanics_values(
            scene=self.scene, parameters=self.parameters, contact_names=self.contact_names,
            kinds=self.kinds, coordinate_names=self.coordinate_names, C=m["C"], h=m["h"], Q=Qf,
            J=m["J"], Jdot_qdot=m["Jdot_qdot"], T=m["T"], slip=m["slip"], gap=np.zeros(k),
            gap_rate=np.zeros(k), mu=m["mu"], q=m["q"], qdot=m["qdot"],
            Tdot_qdot=m["Tdot_qdot"], laws=self.laws,
            exact_mechanics=None if em is None else em.with_forces(np.ravel(Q)))

    # -- the defining mapping ---------------------------------------------------------
    @functools.cached_property
    def _mapping(self) -> DefiningMapping | None:
        g = self._group
        if not g.roles:
            return None
        pairs = tuple(self.kinds[j] if role == "normal" else f"friction law {role}"
                      if role.startswith("break") else f"friction {role[1]}"
                      for j, role in g.roles)
        # the exact data: this problem's reduction in exact (or ball) arithmetic
        return DefiningMapping.exactly(g.A1[0], g.A2[0], g.B[0], exact=self, pairs=pairs)

    def mapping(self) -> DefiningMapping:
        """The paper's system (2.3), ``A1 x - A2 y = B``, over the complementary pairs.

        Raises ProblemError when no contact carries a pair (all are frictionless and
        bilateral): the problem is then a linear system with one solution.
        """
        if self._mapping is None:
            raise ProblemError("every contact is frictionless and bilateral: there is no "
                               "complementarity problem (the solution is unique)")
        return self._mapping

    def lcp(self):
        """The LCP ``x = A* y + B*`` of the paper's (3.2)."""
        return self.mapping().lcp()

    def reduced_load(self, c) -> np.ndarray:
        """The mapping's right-hand side B for a contact-space term ``c`` (linear in c).

        For a problem with sticking contacts, ``c`` may give the tangent rows too
        (k + s entries); with k entries they are taken as 0.
        """
        from .loads import reduced_load

        return reduced_load(self, c)

    def load_family(self, vary: Sequence[str], *, exact: bool = False) -> tuple:
        """The LCP loads ``q(t) = q0 + D t`` of (3.2) as the load parameters ``vary`` change.

        Returns ``(q0, D)`` with ``q0 = self.lcp().q`` and one column of D per name in
        ``vary`` (``dB*/dt = A1^-1 dB/dt``, solved exactly and rounded); the other
        parameters stay at this problem's values (floats: a load family is searched in
        floats, its answers decided exactly).  ``exact=True`` appends the exact q0 and
        the exact columns of D (lists of fmpq): columns that differ below the float
        resolution may round to parallel floats.
        """
        from .loads import load_family

        return load_family(self, vary, exact=exact)

    # -- back to physics --------------------------------------------------------------
    def physical(self, x, y, *, exact=None) -> dict:
        """Reactions, accelerations and contact modes from a solution (x, y) of (2.3).

        Parameters
        ----------
        x, y : (P,) array_like
            A solution of the defining mapping (floats).
        exact : (x, y) of rational sequences, optional
            The same solution in exact rational arithmetic, a solution of the exact
            mapping (2.3) (:attr:`DefiningMapping.exact`, the exact reduction of the
            mechanics).  The physics are then computed by the exact physics map and
            rounded once, so an acceleration that is exactly zero is 0.0 (a contact at
            rest), and a statically indeterminate solution keeps the reactions of this
            vertex of the mapping.

        Returns
        -------
        dict
            ``reactions`` (N, every contact, eliminated ones included),
            ``tangential_reactions`` (F along each tangent: ``-mu sign(v) |N|`` when
            sliding, the unknown F when sticking, 0 without friction; None without
            mechanics), ``gap_accelerations`` (gdd), ``accelerations`` (qdd, None without
            mechanics) and ``modes`` (contact name -> "open", "stick", "slip" or
            "sliding"); see :mod:`ncopt.mechanics.physics`.
        """
        if exact is not None:
            return self.physics(EXACT).physical(*exact)
        return self.physics(FLOAT).physical(np.asarray(x, dtype=float),
                                            np.asarray(y, dtype=float))

    def residual(self, reactions, gap_accelerations, accelerations=None,
                 tangential_reactions=None) -> float:
        """Relative residual of the contact laws and of the equations of motion:
        dimensionless and scale-free, each equation against the size of its terms,
        accelerations and forces apart (:mod:`ncopt.mechanics.residual`), so masses and
        forces scaled by any factor give the same residual, and the correctly rounded
        exact solution a few ulps.
        """
        K = list(self.sticking)
        if K and tangential_reactions is None:
            raise ProblemError("this problem has sticking contacts: the residual needs the "
                               "tangential reactions")
        from .residual import contact_residual

        return contact_residual(self, reactions, gap_accelerations, accelerations,
                                tangential_reactions)

    def labels(self) -> dict:
        """Names for the vectors of a solution (for printing and JSON)."""
        pairs = list(self.pair_names)
        out = {"reactions": list(self.contact_names),
               "tangential_reactions": list(self.contact_names),
               "gap_accelerations": list(self.contact_names),
               "x": pairs, "y": pairs, "z": pairs, "w": pairs}
        if self.coordinate_names is not None:
            out["accelerations"] = list(self.coordinate_names)
        return out
