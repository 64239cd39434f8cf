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

Sticking contacts
-----------------
A planar contact with friction whose slip is zero at the instant *sticks*: its
tangential reaction F is an unknown of the friction cone ``|F| <= mu |N|``, and the
contact either keeps sticking (tangential acceleration ``aT = 0``) or starts to slip
with the friction at the edge of the cone, opposing aT.  It carries two more
complementary pairs (Pfeiffer and Glocker's planar formulation, see
:mod:`ncopt.mechanics.reduction`): ``(aT+, lambda)`` and ``(kappa, aT-)`` with
``lambda = mu |N| + F``, ``kappa = 2 mu |N| - lambda``, ``aT = aT+ - aT-``.  Sliding
contacts keep the paper's formulation, so a scene pays only for the contacts that
stick.  The pairs of an open sticking contact (N = 0) do not fix the split of aT into
aT+ and aT-: the LCP has a continuum there while the physics is one point, so
solutions are identified and counted by their physical values (:mod:`ncopt.solvers.physical`).

Made by :meth:`ncopt.Scene.problem`, :meth:`ContactProblem.from_mechanics_values` or
:meth:`ContactProblem.from_matrices`.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from .._common import validate as iv
from .._common.frozen import FrozenMapping
from ..errors import ProblemError, SceneError
from ..lcp.data import DefiningMapping
from ..lcp.exact import to_float
from .reduction import (
    FAITHFUL,
    defining_mappings,
    exact_mapping_group,
    reduce_mechanics,
    scaled_min_eigenvalue,
)
from .residual import check_redundancy

__all__ = ["ContactProblem", "KINDS", "MODES"]

KINDS = ("bilateral", "unilateral")
#: What a contact does in a solution (:attr:`ncopt.Solution.modes`).
MODES = ("open", "stick", "slip", "sliding")

#: Relative size below which a gap, gap rate or slip velocity counts as zero.
ZERO_SLIP = 1e-9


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
        (None for contact-space scenes).
    load_directions : dict of str to ndarray
        ``dc / d(load parameter)`` for the scene's load parameters (c is affine in them).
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

    def __post_init__(self):
        G = iv.square_matrix("G", self.G)
        k = G.shape[0]
        H = iv.real_matrix("H", self.H, (k, k))
        c = iv.real_vector("c", self.c, k)
        kinds = tuple(self.kinds)
        if len(kinds) != k or any(kd not in KINDS for kd in kinds):
            raise ProblemError(f"kinds must be {k} of 'bilateral'/'unilateral', got {self.kinds!r}")
        names = tuple(self.contact_names)
        if len(names) != k:
            raise ProblemError(f"contact_names must have {k} entries, got {len(names)}")
        sticking = tuple(int(j) for j in self.sticking)
        if sorted(set(sticking)) != list(sticking) or any(not 0 <= j < k for j in sticking):
            raise ProblemError(f"sticking must be increasing contact indices in [0, {k}), "
                               f"got {self.sticking!r}")
        tangential = None
        if sticking:
            s = len(sticking)
            t = dict(self.tangential or {})
            shapes = {"W_TN": (s, k), "W_TT": (s, s), "H_T": (s, k)}
            tangential = {key: iv.real_matrix(f"tangential[{key!r}]", t.get(key), shape)
                          for key, shape in shapes.items()}
            for key in ("c_T", "mu"):
                tangential[key] = iv.real_vector(f"tangential[{key!r}]", t.get(key), s)
            if "loads" in t:
                tangential["loads"] = FrozenMapping({
                    str(n): iv.real_vector(f"tangential load direction {n!r}", d, s)
                    for n, d in dict(t["loads"]).items()})
            tangential = FrozenMapping(tangential)
        loads = FrozenMapping({
            str(n): iv.real_vector(f"load direction {n!r}", d, k)
            for n, d in dict(self.load_directions).items()})
        for attr, val in (("G", G), ("H", H), ("c", c), ("kinds", kinds),
                          ("contact_names", names), ("load_directions", loads),
                          ("sticking", sticking), ("tangential", tangential),
                          ("parameters", FrozenMapping(dict(self.parameters)))):
            object.__setattr__(self, attr, val)
        check_redundancy(G, names, self.mechanics)
        # the elimination (exact when floats cannot do it) refuses contacts whose
        # reactions are not determined: at construction, like redundant ones
        self._reduction  # noqa: B018

    @property
    def k(self) -> int:
        return len(self.kinds)

    # -- generalized contact space: normal rows, then the sticking contacts' tangent rows
    @functools.cached_property
    def _space(self):
        """``(W, Hx, cx)``: ``a = W r + Hx |N| + cx`` with ``r = (N, F_K)``, ``a = (gdd, aT_K)``."""
        if not self.sticking:
            return self.G, self.H, self.c
        t = self.tangential
        W = np.block([[self.G, t["W_TN"].T], [t["W_TN"], t["W_TT"]]])
        return W, np.vstack([self.H, t["H_T"]]), np.concatenate([self.c, t["c_T"]])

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
        from ..lcp.exact import fmpq_matrix

        if not self._faithful:
            from .rigorous_reduction import reduce_contact_space

            m = self.mechanics
            # the float path's sticking and sliding (slip within ZERO_SLIP is zero), so
            # that the exact space has the same structure: slip 0 where D is 0
            slip = np.where(np.diag(m["D"]) == 0, 0.0, m["slip"])
            cs = reduce_contact_space(m["C"], m["h"], m["Q"], m["J"], m["Jdot_qdot"], m["T"],
                                      slip, m["mu"], m["Tdot_qdot"])
            return fmpq_matrix(cs.W), fmpq_matrix(cs.H), fmpq_matrix(cs.c[:, None])

        W, Hx, cx = self._space
        return fmpq_matrix(W), fmpq_matrix(Hx), fmpq_matrix(cx[:, None])

    @functools.cached_property
    def _reduction(self):
        """``(group, exact)``: the defining mapping's group, and whether the eliminated
        contacts were solved for exactly (an unfaithful space, or an ill-conditioned
        eliminated block: floats would lose their reactions or raise)."""
        mu = self.tangential["mu"] if self.sticking else None
        if self._faithful:
            W, Hx, cx = self._space
            (group,) = defining_mappings(self.kinds, W[None], Hx[None], cx[None], self.sticking,
                                         None if mu is None else mu[None], guard=FAITHFUL)
            if not group.doubtful[0]:
                return group, False
        group = exact_mapping_group(self.kinds, *self._space_exact, self.sticking, mu,
                                    self.contact_names, derived=not self._faithful)
        return group, True

    @property
    def _group(self):
        return self._reduction[0]

    @functools.cached_property
    def eliminated(self) -> tuple[int, ...]:
        return self._group.eliminated

    @functools.cached_property
    def pair_contacts(self) -> tuple[int, ...]:
        return self._group.pair_contacts

    @functools.cached_property
    def pair_roles(self) -> tuple[tuple[int, str], ...]:
        """``(contact, role)`` per pair, role ``"normal"``, ``"t+"`` or ``"t-"``."""
        return self._group.roles

    @functools.cached_property
    def pair_names(self) -> tuple[str, ...]:
        return tuple(self.contact_names[j] if role == "normal"
                     else f"{self.contact_names[j]}.{role}" for j, role in self.pair_roles)

    @functools.cached_property
    def _physical_maps(self):
        """Exact affine maps from (x, y) of (2.3) to the physical quantities."""
        from ..solvers.physical import build_maps

        return build_maps(self)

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
                              load_forces=None) -> ContactProblem:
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
        """
        n = len(coordinate_names)
        C = iv.square_matrix("mass matrix C", C, n, error=SceneError)
        if not np.allclose(C, C.T, rtol=1e-12, atol=1e-14 * max(1.0, np.abs(C).max())):
            raise SceneError("mass matrix C is not symmetric")
        try:
            np.linalg.cholesky(C)
        except np.linalg.LinAlgError:
            eig = np.linalg.eigvalsh(C)
            raise SceneError(f"mass matrix C is not positive definite at {dict(parameters)} "
                             f"(smallest eigenvalue {eig[0]:.3g}): check the masses and "
                             "radii of gyration") from None
        arrays = dict(h=h, Q=Q, J=J, T=T, slip=slip, gap=gap, gap_rate=gap_rate, mu=mu,
                      q=q, qdot=qdot, Jdot_qdot=Jdot_qdot)
        if Tdot_qdot is not None:
            arrays["Tdot_qdot"] = Tdot_qdot
        for label, arr in arrays.items():
            arr = np.asarray(arr, dtype=float)
            if not np.all(np.isfinite(arr)):
                raise SceneError(f"{label} is not finite at {dict(parameters)}")
            arrays[label] = arr
        h, Q, J, T, slip = (arrays[x] for x in ("h", "Q", "J", "T", "slip"))
        gap, gap_rate, mu, q, qdot = (arrays[x] for x in ("gap", "gap_rate", "mu", "q", "qdot"))
        lscale = max(1.0, float(np.max(np.abs(q))))
        vscale = max(1.0, float(np.max(np.abs(qdot))))
        stuck = np.abs(slip) <= ZERO_SLIP * vscale
        for j, name in enumerate(contact_names):
            if abs(gap[j]) > ZERO_SLIP * lscale:
                raise SceneError(f"contact {name!r} is not closed at the given state "
                                 f"(gap {gap[j]:.3g}); ncopt treats active contacts only")
            if abs(gap_rate[j]) > ZERO_SLIP * vscale:
                raise SceneError(f"contact {name!r} is opening or closing at the given state "
                                 f"(gap rate {gap_rate[j]:.3g}); sustained contact needs 0")
            if mu[j] < 0:
                raise SceneError(f"contact {name!r}: friction coefficient mu must be "
                                 f"non-negative, got {mu[j]}")
        sticking = tuple(j for j in range(len(contact_names)) if stuck[j] and mu[j] > 0)
        if Tdot_qdot is None:
            if sticking and np.any(qdot != 0):
                names = ", ".join(repr(contact_names[j]) for j in sticking)
                raise SceneError(f"contact {names} sticks (zero slip) while the system moves "
                                 "(qdot != 0): its tangential acceleration needs the term "
                                 "Tdot qdot, which this scene does not provide (pass "
                                 "Tdot_qdot)")
            Tdqd = np.zeros(len(contact_names))  # quadratic in qdot
        else:
            Tdqd = arrays["Tdot_qdot"]
        Jdqd = arrays["Jdot_qdot"]
        W, Hx, cx = reduce_mechanics(C[None], h[None], J[None], Jdqd[None], T[None],
                                     Tdqd[None], slip[None], stuck[None], Q[None], mu[None],
                                     tangents=sticking)
        W, Hx, cx = W[0], Hx[0], cx[0]
        k = len(contact_names)
        D = np.diag(np.where(stuck, 0.0, mu * np.sign(slip)))
        loads = dict(load_directions or {})
        tangential = None
        if load_forces:
            Jf = np.vstack([J, T[list(sticking)]])
            dcf = {name: Jf @ np.linalg.solve(C, np.asarray(dQ, dtype=float))
                   for name, dQ in dict(load_forces).items()}
            loads = {name: d[:k] for name, d in dcf.items()}
        if sticking:
            tangential = {"W_TN": W[k:, :k], "W_TT": W[k:, k:], "H_T": Hx[k:], "c_T": cx[k:],
                          "mu": mu[list(sticking)]}
            if load_forces:
                tangential["loads"] = {name: d[k:] for name, d in dcf.items()}
        mech = FrozenMapping({
            name: iv.readonly(np.array(value, dtype=float)) for name, value in (
                ("C", C), ("h", h), ("Q", Q), ("J", J), ("Jdot_qdot", Jdqd), ("T", T),
                ("Tdot_qdot", Tdqd), ("D", D), ("q", q), ("qdot", qdot), ("slip", slip),
                ("mu", mu))})
        return cls(G=W[:k, :k], H=Hx[:k], c=cx[:k], kinds=tuple(kinds),
                   contact_names=tuple(contact_names), scene=scene, parameters=parameters,
                   coordinate_names=tuple(coordinate_names), mechanics=mech,
                   load_directions=loads, sticking=sticking, tangential=tangential)

    def with_forces(self, Q) -> ContactProblem:
        """The same instant with other applied generalized forces Q (n entries).

        Everything else (mass matrix, state, contacts, friction) is kept; used to report
        a physical load (e.g. a witness of non-uniqueness) as a problem of its own.
        """
        if self.mechanics is None:
            raise ProblemError("with_forces needs a problem with mechanics (generalized "
                               "coordinates); this one is given in contact space")
        m = self.mechanics
        Q = iv.real_vector("Q", Q, m["C"].shape[0])
        k = self.k
        return ContactProblem.from_mechanics_values(
            scene=self.scene, parameters=self.parameters, contact_names=self.contact_names,
            kinds=self.kinds, coordinate_names=self.coordinate_names, C=m["C"], h=m["h"], Q=Q,
            J=m["J"], Jdot_qdot=m["Jdot_qdot"], T=m["T"], slip=m["slip"], gap=np.zeros(k),
            gap_rate=np.zeros(k), mu=m["mu"], q=m["q"], qdot=m["qdot"],
            Tdot_qdot=m["Tdot_qdot"])

    # -- the defining mapping ---------------------------------------------------------
    @functools.cached_property
    def _mapping(self) -> DefiningMapping | None:
        g = self._group
        if not g.roles:
            return None
        pairs = tuple(self.kinds[j] if role == "normal" else f"friction {role[1]}"
                      for j, role in g.roles)
        return DefiningMapping(g.A1[0], g.A2[0], g.B[0], pairs=pairs)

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

    def _reduced_rows(self, cx: np.ndarray) -> np.ndarray:
        """The mapping's B for a generalized contact-space term ``cx`` (linear in cx)."""
        k, E = self.k, list(self.eliminated)
        s = len(self.sticking)
        keep = [j for j in range(k) if j not in E] + list(range(k, k + s))
        W = self._space[0]
        red = cx[keep]
        if E and self._reduction[1]:  # exactly: -W_keep,E W_EE^-1 cx_E, rounded once
            import flint

            We = self._space_exact[0]
            cE = flint.fmpq_mat(len(E), 1, [_fmpq(v) for v in cx[E]])
            t = flint.fmpq_mat(len(E), len(E), [We[i, j] for i in E for j in E]).solve(cE)
            red = np.array([to_float(_fmpq(cx[a]) - sum(
                (We[a, E[b]] * t[b, 0] for b in range(len(E))), flint.fmpq(0))) for a in keep])
        elif E:
            red = red - W[np.ix_(keep, E)] @ np.linalg.solve(W[np.ix_(E, E)], cx[E])
        nR = len(keep) - s
        B = np.zeros(len(self.pair_roles))
        B[:nR] = red[:nR]
        B[nR::2] = red[nR:]  # aT rows (t+); the t- rows carry no load
        return B

    def reduced_load(self, c) -> np.ndarray:
        """The mapping's right-hand side B for a contact-space term ``c`` (linear in c).

        For a problem with sticking contacts, ``c`` may give the tangent rows too
        (k + s entries); with k entries they are taken as 0.
        """
        s = len(self.sticking)
        c = iv.real_vector("c", c)
        if c.shape[0] not in (self.k, self.k + s):
            raise ProblemError(f"c must have {self.k} entries" + (f" or {self.k + s}" if s else "")
                               + f", got {c.shape[0]}")
        if c.shape[0] == self.k and s:
            c = np.concatenate([c, np.zeros(s)])
        return self._reduced_rows(c)

    def load_family(self, vary: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
        """The LCP loads ``q(t) = q0 + D t`` of (3.2) as the load parameters ``vary`` change.

        Returns ``(q0, D)`` with ``q0 = self.lcp().q`` and one column of D per name in
        ``vary`` (``dB*/dt = A1^-1 dB/dt``); the other parameters stay at this problem's
        values.
        """
        vary = (vary,) if isinstance(vary, str) else tuple(vary)
        for name in vary:
            if name not in self.load_directions:
                known = ", ".join(self.load_directions) or "none"
                raise ProblemError(f"vary names {name!r}, which is not a load parameter of "
                                   f"this problem (load parameters: {known})")
        if self.sticking and vary and "loads" not in self.tangential:
            raise ProblemError("this problem has sticking contacts, and its scene gives the "
                               "load directions of the normal rows only (pass load_forces "
                               "to from_mechanics_values): the tangent rows are unknown")
        lcp = self.lcp()
        A1 = self.mapping().A1
        cols = []
        for n in vary:
            d = self.load_directions[n]
            if self.sticking:
                d = np.concatenate([d, self.tangential["loads"][n]])
            cols.append(_solve(A1, self.reduced_load(d)))
        D = np.column_stack(cols) if vary else np.zeros((lcp.k, 0))
        return lcp.q, D

    # -- back to physics --------------------------------------------------------------
    def physical(self, x, y, *, exact=None) -> dict:
        """Reactions, accelerations and contact modes from a solution (x, y) of (2.3).

        Parameters
        ----------
        x, y : (P,) array_like
            A solution of the defining mapping (floats).
        exact : (x, y) of rational sequences, optional
            The same solution in exact rational arithmetic.  The physical values are
            then computed exactly from the problem's float data (exact rationals) and
            rounded once, so an acceleration that is exactly zero is 0.0: with
            mechanics, the contact modes of the solution fix a square linear system in
            (qdd, N, F) -- Newton's equations, the kinematic constraints of closed and
            sticking contacts, the friction law of slipping ones -- solved exactly;
            degenerate or statically indeterminate solutions keep the mapping's exact
            reactions and get qdd from Newton's equations, exactly.

        Returns
        -------
        dict
            ``reactions`` (N, every contact, eliminated ones included),
            ``tangential_reactions`` (F along each tangent: ``-mu sign(v) |N|`` when
            sliding, the unknown F when sticking, 0 without friction),
            ``gap_accelerations`` (gdd), ``accelerations`` (qdd, None without
            mechanics) and ``modes`` (contact name -> "open", "stick", "slip" or
            "sliding").
        """
        if exact is not None:
            return self._physical_exact(*exact)
        N, F, absN = self._forces(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        gdd = np.zeros(self.k)
        aT = np.zeros(len(self.sticking))
        for p, (j, role) in enumerate(self.pair_roles):
            if role == "normal" and self.kinds[j] == "unilateral":
                gdd[j] = x[p]
            elif role == "t+":
                aT[self.sticking.index(j)] = x[p] - y[p + 1]
        Ft = self._tangential_reactions(F, absN)
        qdd = None
        if self.mechanics is not None:
            qdd = np.linalg.solve(self.mechanics["C"], self._newton_rhs(N, Ft))
        return {"reactions": N + 0.0, "tangential_reactions": None if Ft is None else Ft + 0.0,
                "gap_accelerations": gdd + 0.0, "accelerations": qdd,
                "modes": self._modes(N, gdd, aT, F, absN)}

    def _forces(self, x, y):
        """N (every contact), F (sticking contacts) and |N| from (x, y); generic in the
        number type (floats or exact rationals)."""
        k = self.k
        zero = x[0] * 0 if len(x) else 0.0
        N = [zero] * k
        absN = [zero] * k
        lam = {}
        for p, (j, role) in enumerate(self.pair_roles):
            if role == "normal":
                if self.kinds[j] == "unilateral":
                    N[j], absN[j] = y[p], y[p]
                else:
                    N[j], absN[j] = x[p] - y[p], x[p] + y[p]
            elif role == "t+":
                lam[j] = y[p]
        mu = self.tangential["mu"] if self.sticking else ()
        F = [lam[j] - _same_type(mu[u], zero) * absN[j] for u, j in enumerate(self.sticking)]
        if self.eliminated:
            N, absN = self._eliminated_reactions(N, absN, F, zero)
        if isinstance(zero, float):
            return np.array(N, dtype=float), np.array(F, dtype=float), np.array(absN)
        return N, F, absN

    def _eliminated_reactions(self, N, absN, F, zero):
        """N_E = -W_EE^-1 (W_E,rest r_rest + H_E |N| + c_E): the eliminated contacts
        (in floats when the elimination was, else exactly and, for floats, rounded)."""
        E = list(self.eliminated)
        k, s = self.k, len(self.sticking)
        rest = [j for j in range(k) if j not in E]
        r_rest = [N[j] for j in rest] + list(F)
        abs_rest = [absN[j] for j in rest]
        if isinstance(zero, float) and not self._reduction[1]:
            W, Hx, cx = self._space
            cols = rest + list(range(k, k + s))
            rhs = (W[np.ix_(E, cols)] @ np.array(r_rest, dtype=float)
                   + Hx[np.ix_(E, rest)] @ np.array(abs_rest, dtype=float) + cx[E])
            NE = -np.linalg.solve(W[np.ix_(E, E)], rhs)
        else:
            NE = self._eliminated_exactly([_fmpq(v) for v in r_rest + abs_rest])
            if isinstance(zero, float):
                NE = [float(to_float(v)) for v in NE]
        N, absN = list(N), list(absN)
        for i, j in enumerate(E):
            N[j] = NE[i]
            absN[j] = abs(NE[i])
        return N, absN

    def _eliminated_exactly(self, values):
        """``-W_EE^-1 (W_E,cols r + H_E,rest |N_rest| + c_E)`` in exact arithmetic
        from :attr:`_space_exact`, ``values = r + |N_rest|`` (fmpq)."""
        import flint

        E = list(self.eliminated)
        k, s = self.k, len(self.sticking)
        rest = [j for j in range(k) if j not in E]
        cols = rest + list(range(k, k + s))
        W, Hx, cx = self._space_exact
        coeff = [[W[i, j] for j in cols] + [Hx[i, j] for j in rest] for i in E]
        rhs = flint.fmpq_mat(len(E), 1, [
            sum((a * v for a, v in zip(row, values, strict=True)), flint.fmpq(0))
            + cx[i, 0] for row, i in zip(coeff, E, strict=True)])
        WEE = flint.fmpq_mat(len(E), len(E), [W[i, j] for i in E for j in E])
        sol = WEE.solve(rhs)
        return [-sol[i, 0] for i in range(len(E))]

    def _tangential_reactions(self, F, absN):
        """F along every tangent: the unknown F of sticking contacts, -mu sign(v)|N| else
        (None for a problem given in contact space, whose tangents are not known)."""
        if self.mechanics is None:
            return None
        d = np.diag(self.mechanics["D"])
        Ft = -d * np.asarray([float(v) for v in absN])
        for u, j in enumerate(self.sticking):
            Ft[j] = float(F[u])
        return Ft

    def _newton_rhs(self, N, Ft):
        m = self.mechanics
        return m["Q"] - m["h"] + m["J"].T @ N + m["T"].T @ Ft

    def _modes(self, N, gdd, aT, F, absN) -> dict:
        """Contact name -> mode; works for floats and exact rationals alike."""
        modes = {}
        for j, name in enumerate(self.contact_names):
            if self.kinds[j] == "unilateral" and N[j] == 0:
                modes[name] = "open"
            elif j in self.sticking:
                modes[name] = "stick" if aT[self.sticking.index(j)] == 0 else "slip"
            else:
                modes[name] = "sliding"
        return modes

    def _physical_exact(self, xe, ye) -> dict:
        import flint

        x = [_fmpq(v) for v in xe]
        y = [_fmpq(v) for v in ye]
        N, F, absN = self._forces(x, y)
        zero = flint.fmpq(0)
        gdd = [zero] * self.k
        aT = [zero] * len(self.sticking)
        for p, (j, role) in enumerate(self.pair_roles):
            if role == "normal" and self.kinds[j] == "unilateral":
                gdd[j] = x[p]
            elif role == "t+":
                aT[self.sticking.index(j)] = x[p] - y[p + 1]
        modes = self._modes(N, gdd, aT, F, absN)
        qdd = None
        if self.mechanics is not None:
            solved = self._pattern_solution(N, F, gdd, aT, absN, modes)
            if solved is not None:
                qdd, N, F, gdd = solved
                absN = [abs(v) for v in N]
            else:  # degenerate or indeterminate: the mapping's reactions, Newton exactly
                qdd = self._newton_exact(N, F, absN)
        Ft = self._tangential_exact(F, absN)
        return {"reactions": _rounded(N),
                "tangential_reactions": None if Ft is None else _rounded(Ft),
                "gap_accelerations": _rounded(gdd),
                "accelerations": None if qdd is None else _rounded(qdd), "modes": modes}

    def _tangential_exact(self, F, absN):
        if self.mechanics is None:
            return None
        d = np.diag(self.mechanics["D"])
        Ft = [-_fmpq(d[j]) * absN[j] for j in range(self.k)]
        for u, j in enumerate(self.sticking):
            Ft[j] = F[u]
        return Ft

    @functools.cached_property
    def _exact_mechanics(self):
        from ..lcp.exact import ExactMatrix, exact_vector

        m = self.mechanics
        return {"C": ExactMatrix(m["C"]), "J": ExactMatrix(m["J"]), "T": ExactMatrix(m["T"]),
                **{key: exact_vector(m[key]) for key in ("Q", "h", "Jdot_qdot", "Tdot_qdot")},
                "d": exact_vector(np.diag(m["D"])), "mu": exact_vector(m["mu"])}

    def _newton_exact(self, N, F, absN):
        """qdd = C^-1 (Q - h + J^T N + T^T F_all), exactly."""
        import flint

        e = self._exact_mechanics
        n = e["C"].shape[0]
        Ft = self._tangential_exact(F, absN)
        rhs = [e["Q"][i] - e["h"][i]
               + sum((e["J"].entries[j][i] * N[j] + e["T"].entries[j][i] * Ft[j]
                      for j in range(self.k)), flint.fmpq(0)) for i in range(n)]
        sol = e["C"].sub(range(n), range(n)).solve(flint.fmpq_mat(n, 1, rhs))
        return [sol[i, 0] for i in range(n)]

    def _pattern_solution(self, N, F, gdd, aT, absN, modes):
        """The exact solution of the mechanics in the solution's contact modes.

        Unknowns (qdd, N, F_K); rows: Newton's equations, then per contact ``N_j = 0``
        (open) or ``J_j qdd + Jdot_j qdot = 0`` (closed), then per sticking contact
        ``T_j qdd + Tdot_j qdot = 0`` (stick), ``F_j = -+ mu_j |N_j|`` (slip) or
        ``F_j = 0`` (open); a contact sticking at the edge of the cone keeps sticking.
        Static indeterminacy (a singular system) keeps the mapping's value of the
        reactions the equations do not fix (:func:`_indeterminate`).  None when a contact
        is degenerate (N = gdd = 0, or a bilateral contact with friction and N = 0).
        """
        import flint

        e = self._exact_mechanics
        k, s = self.k, len(self.sticking)
        n = e["C"].shape[0]
        size = n + k + s
        zero, one = flint.fmpq(0), flint.fmpq(1)
        sigma = []
        for j in range(k):
            if self.kinds[j] == "unilateral":
                if N[j] == 0 and gdd[j] == 0:
                    return None
                sigma.append(one)
            else:
                if N[j] == 0 and (e["d"][j] != 0 or j in self.sticking):
                    return None
                sigma.append(one if N[j] >= 0 else -one)
        A = [[zero] * size for _ in range(size)]
        b = [zero] * size
        Ce, Je, Te = e["C"].entries, e["J"].entries, e["T"].entries
        for i in range(n):
            for t in range(n):
                A[i][t] = Ce[i][t]
            for j in range(k):
                # C qdd - J^T N + T^T d |N| - T_K^T F = Q - h
                A[i][n + j] = -Je[j][i] + (Te[j][i] * e["d"][j] * sigma[j]
                                           if j not in self.sticking else zero)
            for u, j in enumerate(self.sticking):
                A[i][n + k + u] = -Te[j][i]
            b[i] = e["Q"][i] - e["h"][i]
        for j in range(k):
            r = n + j
            if modes[self.contact_names[j]] == "open":
                A[r][n + j] = one
            else:
                for t in range(n):
                    A[r][t] = Je[j][t]
                b[r] = -e["Jdot_qdot"][j]
        for u, j in enumerate(self.sticking):
            r = n + k + u
            mode = modes[self.contact_names[j]]
            if mode == "stick":
                for t in range(n):
                    A[r][t] = Te[j][t]
                b[r] = -e["Tdot_qdot"][j]
            elif mode == "slip":
                # F = -mu |N| sign(aT)
                A[r][n + k + u] = one
                A[r][n + j] = e["mu"][j] * sigma[j] * (one if aT[u] > 0 else -one)
            else:
                A[r][n + k + u] = one
        M = flint.fmpq_mat(size, size, [v for row in A for v in row])
        if M.det() != 0:
            sol = M.solve(flint.fmpq_mat(size, 1, b))
            u_ = [sol[i, 0] for i in range(size)]
        else:
            u_ = _indeterminate(A, b, n, list(N) + list(F))
            if u_ is None:
                return None
        qdd, Nx, Fx = u_[:n], u_[n:n + k], u_[n + k:]
        gddx = [zero if modes[self.contact_names[j]] != "open" or self.kinds[j] == "bilateral"
                else sum((Je[j][t] * qdd[t] for t in range(n)), e["Jdot_qdot"][j])
                for j in range(k)]
        return qdd, Nx, Fx, gddx

    def residual(self, reactions, gap_accelerations, accelerations=None,
                 tangential_reactions=None) -> float:
        """Relative residual of the contact laws and of the equations of motion.

        Dimensionless and scale-free: every quantity counts relative to the size of the
        terms of its kind, accelerations to ``A``, forces to ``F``
        (:func:`ncopt.lcp.equation_residual`, :func:`ncopt.lcp.complementarity_residual`):

        * ``A`` -- the largest sum of term magnitudes of an acceleration equation: the
          contact-space rows ``a = W r + H |N| + c`` and, with mechanics, the kinematics
          ``J qdd + Jdot qdot = gdd``; their errors, ``gdd_j = 0`` at a bilateral
          contact, a gap acceleration of a complementary pair and the tangential
          accelerations of sticking contacts are measured against it;
        * ``F`` -- the largest sum of term magnitudes of Newton's equations
          ``C qdd = Q - h + J^T N + T^T F`` (with mechanics) and the largest reaction:
          Newton's errors, normal reactions of the pairs and the friction law of each
          sticking contact (the pairs ``(aT+, mu |N| + F)``, ``(aT-, mu |N| - F)``: the
          cone ``|F| <= mu |N|`` and friction opposing aT) are measured against it.

        So masses and forces scaled by any factor (a change of units) give the same
        residual, and the correctly rounded exact solution a few ulps.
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


def _indeterminate(A, b, n, known):
    """A solution of the singular system ``A u = b`` of :meth:`_pattern_solution`.

    Static indeterminacy: some reactions are not fixed by the equations.  The
    accelerations (the first n unknowns) and a maximal set of independent reactions
    are solved for; the other reactions keep their values ``known`` (the mapping's exact
    ones).  Rows are kept Newton's first, so that the dropped rows are duplicated
    kinematic constraints.  None when that square system is still singular.
    """
    import flint

    size = len(A)

    def rank(rows, cols):
        if not rows or not cols:
            return 0
        return flint.fmpq_mat(len(rows), len(cols), [A[i][j] for i in rows for j in cols]).rank()

    cols = list(range(n))
    for j in range(n, size):
        if rank(list(range(size)), cols + [j]) > len(cols):
            cols.append(j)
    rows = []
    for i in range(size):
        if rank(rows + [i], cols) > len(rows):
            rows.append(i)
        if len(rows) == len(cols):
            break
    fixed = [j for j in range(size) if j not in cols]
    Msub = flint.fmpq_mat(len(rows), len(cols), [A[i][j] for i in rows for j in cols])
    if len(rows) != len(cols) or Msub.det() == 0:
        return None
    rhs = [b[i] - sum((A[i][j] * known[j - n] for j in fixed), flint.fmpq(0)) for i in rows]
    sol = Msub.solve(flint.fmpq_mat(len(rows), 1, rhs))
    u = [flint.fmpq(0)] * size
    for t, j in enumerate(cols):
        u[j] = sol[t, 0]
    for j in fixed:
        u[j] = known[j - n]
    return u


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``A^-1 b`` for an A known to be exactly nonsingular: LAPACK, or when rounding
    makes its LU break down, exactly (rounded once)."""
    try:
        return np.linalg.solve(A, b)
    except np.linalg.LinAlgError:
        from ..lcp.exact import fmpq_matrix

        x = fmpq_matrix(A).solve(fmpq_matrix(np.asarray(b, dtype=float)[:, None]))
        return np.array([to_float(x[i, 0]) for i in range(x.nrows())])


def _fmpq(v):
    from ..lcp.exact import fmpq_of

    return fmpq_of(v)


def _same_type(value, like):
    """``value`` (a float) in the number type of ``like`` (float or fmpq)."""
    return float(value) if isinstance(like, float) else _fmpq(value)


def _rounded(values) -> np.ndarray:
    """Exact rationals rounded once to floats (0 stays 0.0, never -0.0; beyond the float
    range: +-inf)."""
    out = []
    for v in values:
        f = Fraction(int(v.p), int(v.q))
        try:
            out.append(float(f))
        except OverflowError:
            out.append(np.inf if f > 0 else -np.inf)
    return np.array(out, dtype=float) + 0.0
