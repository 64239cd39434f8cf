"""Mechanical scenes (CasADi symbols) and the contact problems they give.

A :class:`Scene` is written once, symbolically: generalized coordinates q and
velocities qdot, the kinetic energy T(q, qdot), applied generalized forces Q, and per
contact a gap g_j(q), its kind, a friction coefficient mu_j and the tangential
coordinate of the contact point (its time derivative is the slip velocity, whose sign
fixes the direction of friction).  Automatic differentiation gives the mass matrix
and the velocity terms of Lagrange's equations (the paper's (1.1), (1.4))

    C qdd + h = Q + J^T N - T^T diag(mu_j sign v_j) |N|,
    C = d^2 T / dqdot^2,  h = (d/dq dT/dqdot) qdot - dT/dq,  J = dg/dq,

and, eliminating qdd, the contact-space form of (1.4) (for the Painleve-Klein rod,
the paper's (2.5))

    gdd = G N + H |N| + c,   G = J C^-1 J^T,   H = -J C^-1 T^T diag(mu_j sign v_j),
    c = J C^-1 (Q - h) + Jdot qdot.

:meth:`Scene.problem` evaluates all of it at given parameter values into a frozen
:class:`ContactProblem`, whose :meth:`~ContactProblem.mapping` is the paper's system
(2.3) with the complementary pairs (1.5), (1.6) and (2.2):

* unilateral contact j: ``x_j = gdd_j``, ``y_j = N_j`` (x, y >= 0, x y = 0);
* bilateral contact j: ``gdd_j = 0``, ``N_j = x_j - y_j``, ``|N_j| = x_j + y_j``;
* a frictionless bilateral contact is a linear equation: it is eliminated (a Schur
  complement), not carried as a pair.

Scene files are Python modules and run as code when loaded (:func:`load_scene`):
they are trusted input, like a test file.  Everything else -- parameter values,
matrices -- is validated and never executed.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.util
import inspect
import types
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _validate as iv
from .errors import ProblemError, SceneError
from .lcp import DefiningMapping, complementarity_residual

__all__ = ["Parameters", "Contact", "Scene", "ContactProblem", "load_scene", "KINDS"]

KINDS = ("bilateral", "unilateral")

#: Relative size below which a gap, gap rate or slip velocity counts as zero.
_ZERO = 1e-9


class Parameters:
    """Named scalar parameters of a scene: CasADi symbols with defaults and domains.

    Parameters
    ----------
    defaults : mapping of str to float
        Every parameter and its default value.
    positive, nonnegative : sequence of str, optional
        Names whose values must be > 0 (lengths, masses, radii of gyration) or >= 0
        (friction coefficients).
    loads : sequence of str, optional
        Names of applied-load parameters (forces, moments): the loads enter the
        problem affinely, so :func:`ncopt.adversarial_loads` may vary them.

    Examples
    --------
    >>> P = Parameters({"l": 1.0, "mu": 0.3}, positive=["l"], nonnegative=["mu"])
    >>> P["l"]
    SX(l)
    """

    def __init__(self, defaults: Mapping[str, float], *, positive: Sequence[str] = (),
                 nonnegative: Sequence[str] = (), loads: Sequence[str] = (),
                 descriptions: Mapping[str, str] | None = None):
        import casadi as ca

        if not isinstance(defaults, Mapping) or not defaults:
            raise SceneError("defaults must be a non-empty mapping of parameter names to values")
        self._defaults: dict[str, float] = {}
        for name, value in defaults.items():
            if not isinstance(name, str) or not name.isidentifier():
                raise SceneError(f"parameter names must be identifiers, got {name!r}")
            self._defaults[name] = iv.finite_scalar(f"default of parameter {name!r}", value,
                                                    error=SceneError)
        for label, names in (("positive", positive), ("nonnegative", nonnegative),
                             ("loads", loads)):
            for n in names:
                if n not in self._defaults:
                    raise SceneError(f"{label} names unknown parameter {n!r}")
        self.positive = frozenset(positive)
        self.nonnegative = frozenset(nonnegative)
        self.loads = tuple(loads)
        self.descriptions = dict(descriptions or {})
        self._symbols = {n: ca.SX.sym(n) for n in self._defaults}
        self.validate(self._defaults)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self._defaults)

    @property
    def defaults(self) -> dict[str, float]:
        return dict(self._defaults)

    def __getitem__(self, name: str):
        try:
            return self._symbols[name]
        except KeyError:
            raise SceneError(f"unknown parameter {name!r}; "
                             f"known: {', '.join(self.names)}") from None

    def __iter__(self):
        return iter(self._symbols[n] for n in self.names)

    def vector(self):
        """All symbols as one CasADi column, in :attr:`names` order."""
        import casadi as ca

        return ca.vertcat(*[self._symbols[n] for n in self.names])

    def validate(self, values: Mapping[str, object]) -> dict[str, float]:
        """Complete ``values`` with defaults and check names, finiteness and domains."""
        out = dict(self._defaults)
        for name, value in values.items():
            if name not in self._defaults:
                raise SceneError(f"unknown parameter {name!r}; this scene's parameters are "
                                 f"{', '.join(self.names)}")
            out[name] = iv.finite_scalar(f"parameter {name!r}", value, error=SceneError)
        for name in self.positive:
            if not out[name] > 0:
                raise SceneError(f"parameter {name!r} must be positive, got {out[name]}")
        for name in self.nonnegative:
            if not out[name] >= 0:
                raise SceneError(f"parameter {name!r} must be non-negative, got {out[name]}")
        return out


@dataclass(frozen=True)
class Contact:
    """One contact of a scene.

    Parameters
    ----------
    name : str
    gap : CasADi expression
        The gap g(q) >= 0 (unilateral) or g(q) = 0 (bilateral), a distance: its
        gradient in Cartesian space has unit length, so N is a force.
    kind : {"unilateral", "bilateral"}
    mu : float or CasADi expression of the parameters
        Coulomb friction coefficient (>= 0).
    tangent : CasADi expression, optional
        The tangential (arc-length) coordinate of the contact point; its rate is the
        slip velocity v, and friction ``-mu |N| sign v`` acts along it.  Required when
        mu can be non-zero.
    """

    name: str
    gap: object
    kind: str = "unilateral"
    mu: object = 0.0
    tangent: object = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise SceneError(f"contact name must be a non-empty string, got {self.name!r}")
        if self.kind not in KINDS:
            raise SceneError(f"contact {self.name!r}: kind must be 'bilateral' or "
                             f"'unilateral', got {self.kind!r}")


def _sx(value, what: str):
    import casadi as ca

    if isinstance(value, ca.SX):
        return value
    if isinstance(value, ca.MX):
        raise SceneError(f"{what} must be a CasADi SX expression or a number, got MX")
    try:
        return ca.SX(value)
    except (NotImplementedError, TypeError, RuntimeError):
        raise SceneError(f"{what} must be a CasADi SX expression or a number, "
                         f"got {type(value).__name__}") from None


def _check_symbols(expr, allowed, what: str) -> None:
    import casadi as ca

    names = {s.name() for s in allowed}
    extra = [s.name() for s in ca.symvar(expr) if s.name() not in names]
    if extra:
        raise SceneError(f"{what} depends on unknown symbols {sorted(set(extra))}")


@dataclass(frozen=True, eq=False)
class Scene:
    """A symbolic mechanical system with contacts; :meth:`problem` evaluates it.

    Build it with :meth:`from_mechanics` (coordinates, kinetic energy, forces,
    contacts) or :meth:`from_contact_space` (G, H, c directly).
    """

    name: str
    parameter_set: Parameters
    contact_names: tuple[str, ...]
    kinds: tuple[str, ...]
    coordinate_names: tuple[str, ...] | None
    _function: object = field(repr=False)
    _contact_space_function: object = field(repr=False)
    _load_function: object = field(default=None, repr=False)
    options: dict = field(default_factory=dict)
    description: str = ""
    #: ``(path, options)`` when loaded by :func:`load_scene`, so that worker processes
    #: can load the same scene again (CasADi symbols do not pickle).
    source: tuple | None = None

    @property
    def parameters(self) -> dict[str, float]:
        """``{name: default}`` for every parameter."""
        return self.parameter_set.defaults

    @property
    def k(self) -> int:
        return len(self.contact_names)

    @property
    def has_mechanics(self) -> bool:
        return self.coordinate_names is not None

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_mechanics(cls, *, name: str, parameters: Parameters, coordinates, velocities,
                       kinetic_energy, forces, contacts: Sequence[Contact], state: Mapping,
                       description: str = "", options: Mapping | None = None) -> Scene:
        """A scene from Lagrangian mechanics.

        Parameters
        ----------
        name : str
        parameters : Parameters
        coordinates, velocities : CasADi SX column of n pure symbols
            q and qdot.
        kinetic_energy : SX scalar
            T(q, qdot; parameters); the mass matrix is its Hessian in qdot.
        forces : SX column of n
            Applied generalized forces Q(q, qdot; parameters), potential forces included.
        contacts : sequence of Contact
        state : mapping with keys ``"q"`` and ``"qdot"``
            The instant: n expressions of the parameters each.  Every gap must be
            closed (g = 0, gdot = 0) there.
        """
        import casadi as ca

        q = _sx(coordinates, "coordinates")
        qd = _sx(velocities, "velocities")
        n = q.numel()
        if qd.numel() != n:
            raise SceneError(f"velocities must have {n} entries like coordinates, got {qd.numel()}")
        for v, what in ((q, "coordinates"), (qd, "velocities")):
            if not all(v[i].is_symbolic() for i in range(n)):
                raise SceneError(f"{what} must be pure CasADi symbols")
        if not contacts:
            raise SceneError("contacts must name at least one contact")
        names = tuple(c.name for c in contacts)
        if len(set(names)) != len(names):
            raise SceneError(f"contact names must be distinct, got {names}")
        p = parameters.vector()
        allowed = [q[i] for i in range(n)] + [qd[i] for i in range(n)] + list(parameters)
        T = _sx(kinetic_energy, "kinetic_energy")
        if T.numel() != 1:
            raise SceneError("kinetic_energy must be a scalar")
        Q = _sx(forces, "forces")
        if Q.numel() != n:
            raise SceneError(f"forces must have {n} entries (one per coordinate), got {Q.numel()}")
        _check_symbols(T, allowed, "kinetic_energy")
        _check_symbols(Q, allowed, "forces")

        gaps, tangents, mus = [], [], []
        for c in contacts:
            g = _sx(c.gap, f"contact {c.name!r}: gap")
            _check_symbols(g, allowed, f"contact {c.name!r}: gap")
            mu = _sx(c.mu, f"contact {c.name!r}: mu")
            _check_symbols(mu, list(parameters), f"contact {c.name!r}: mu")
            if c.tangent is None:
                if not (mu.is_constant() and float(mu) == 0.0):
                    raise SceneError(f"contact {c.name!r}: a tangent is needed when mu can be "
                                     "non-zero (friction acts along it)")
                tan = ca.SX(0)
            else:
                tan = _sx(c.tangent, f"contact {c.name!r}: tangent")
                _check_symbols(tan, allowed, f"contact {c.name!r}: tangent")
            gaps.append(g)
            tangents.append(tan)
            mus.append(mu)
        g = ca.vertcat(*gaps)
        tan = ca.vertcat(*tangents)

        C = ca.hessian(T, qd)[0]
        mom = ca.gradient(T, qd)
        h = ca.mtimes(ca.jacobian(mom, q), qd) - ca.gradient(T, q)
        J = ca.jacobian(g, q)
        Jd_qd = ca.mtimes(ca.jacobian(ca.mtimes(J, qd), q), qd)
        Tt = ca.jacobian(tan, q)
        v = ca.mtimes(Tt, qd)
        gdot = ca.mtimes(J, qd)

        q_at = _state_column(state, "q", n, parameters)
        qd_at = _state_column(state, "qdot", n, parameters)
        outs = [C, h, Q, J, Jd_qd, Tt, v, g, gdot, ca.vertcat(*mus), q_at, qd_at]
        outs = ca.substitute(outs, [q, qd], [q_at, qd_at])
        fn = ca.Function(f"{name}_mechanics", [p], outs)

        # Contact space, symbolically (one CasADi call can then map many parameter points).
        Cs, hs, Qs, Js, Jds, Tts, vs, _, _, mus_s, _, _ = outs
        D = ca.diag(mus_s * ca.sign(vs))
        CinvJt = ca.solve(Cs, Js.T)
        G = ca.mtimes(Js, CinvJt)
        H = -ca.mtimes(ca.mtimes(Js, ca.solve(Cs, Tts.T)), D)
        cvec = ca.mtimes(CinvJt.T, Qs - hs) + Jds
        cs_fn = ca.Function(f"{name}_contact_space", [p], [G, H, cvec])

        coord_names = tuple(q[i].name() for i in range(n))
        return cls(name=name, parameter_set=parameters, contact_names=names,
                   kinds=tuple(c.kind for c in contacts), coordinate_names=coord_names,
                   _function=fn, _contact_space_function=cs_fn,
                   _load_function=_load_function(name, parameters, cvec),
                   options=dict(options or {}), description=description)

    @classmethod
    def from_contact_space(cls, *, name: str, parameters: Parameters, G, H, c,
                           kinds: Sequence[str], contact_names: Sequence[str] | None = None,
                           description: str = "", options: Mapping | None = None) -> Scene:
        """A scene given directly by ``gdd = G N + H |N| + c`` (expressions of the parameters).

        Generalized accelerations are then not defined; solutions report reactions
        and gap accelerations.
        """
        import casadi as ca

        k = len(kinds)
        names = tuple(contact_names) if contact_names is not None else tuple(
            f"contact{j + 1}" for j in range(k))
        if len(names) != k:
            raise SceneError(f"contact_names must have {k} entries like kinds, got {len(names)}")
        for kind in kinds:
            if kind not in KINDS:
                raise SceneError(f"kinds must be 'bilateral' or 'unilateral', got {kind!r}")
        mats = []
        for label, value, shape in (("G", G, (k, k)), ("H", H, (k, k)), ("c", c, (k, 1))):
            m = _sx(value, label)
            if m.shape != shape and not (shape[1] == 1 and m.shape == (1, k)):
                raise SceneError(f"{label} must have shape {shape}, got {m.shape}")
            _check_symbols(m, list(parameters), label)
            mats.append(ca.reshape(m, shape[0], shape[1]))
        fn = ca.Function(f"{name}_contact_space", [parameters.vector()], mats)
        return cls(name=name, parameter_set=parameters, contact_names=names, kinds=tuple(kinds),
                   coordinate_names=None, _function=None, _contact_space_function=fn,
                   _load_function=_load_function(name, parameters, mats[2]),
                   options=dict(options or {}), description=description)

    # -- evaluation -------------------------------------------------------------------
    def parameter_vector(self, values: Mapping[str, float]) -> np.ndarray:
        full = self.parameter_set.validate(values)
        return np.array([full[n] for n in self.parameter_set.names], dtype=float)

    def problem(self, **params) -> ContactProblem:
        """The contact problem at these parameter values (others take their defaults).

        Raises
        ------
        SceneError
            Unknown parameter, non-finite or out-of-domain value, a mass matrix that is
            not symmetric positive definite, an open contact, zero slip with friction,
            redundant contacts.
        """
        full = self.parameter_set.validate(params)
        pv = np.array([full[n] for n in self.parameter_set.names], dtype=float)
        loads = {}
        if self._load_function is not None:
            dc = np.array(self._load_function(pv), dtype=float)
            loads = {n: dc[:, i].copy() for i, n in enumerate(self.parameter_set.loads)}
        if self._function is None:
            G, H, c = (np.array(m, dtype=float) for m in self._contact_space_function(pv))
            return ContactProblem.from_matrices(
                G, H, c.reshape(-1), self.kinds, contact_names=self.contact_names,
                scene=self.name, parameters=full, load_directions=loads)
        out = [np.array(m, dtype=float) for m in self._function(pv)]
        C, h, Q, J, Jd_qd, Tt, v, g, gdot, mu, q_at, qd_at = out
        return ContactProblem.from_mechanics_values(
            scene=self.name, parameters=full, contact_names=self.contact_names,
            kinds=self.kinds, coordinate_names=self.coordinate_names, C=C, h=h.reshape(-1),
            Q=Q.reshape(-1), J=J, Jdot_qdot=Jd_qd.reshape(-1), T=Tt, slip=v.reshape(-1),
            gap=g.reshape(-1), gap_rate=gdot.reshape(-1), mu=mu.reshape(-1),
            q=q_at.reshape(-1), qdot=qd_at.reshape(-1), load_directions=loads)

    def contact_space_function(self):
        """The CasADi Function ``p -> (G, H, c)`` (for batched evaluation with ``.map``)."""
        return self._contact_space_function


def _load_function(name: str, parameters: Parameters, cvec):
    """p -> dc/d(loads): the load parameters must enter c affinely (forces, moments)."""
    import casadi as ca

    if not parameters.loads:
        return None
    loads = ca.vertcat(*[parameters[n] for n in parameters.loads])
    dc = ca.jacobian(cvec, loads)
    if ca.depends_on(dc, loads):
        raise SceneError(f"the load parameters {', '.join(parameters.loads)} must enter the "
                         "contact-space term c affinely (as applied forces do)")
    return ca.Function(f"{name}_load_directions", [parameters.vector()], [dc])


def _state_column(state: Mapping, key: str, n: int, parameters: Parameters):
    import casadi as ca

    if not isinstance(state, Mapping) or key not in state:
        raise SceneError(f"state must be a mapping with keys 'q' and 'qdot'; {key!r} is missing")
    value = state[key]
    items = list(value) if isinstance(value, list | tuple) else None
    col = ca.vertcat(*[_sx(v, f"state[{key!r}]") for v in items]) if items is not None \
        else _sx(value, f"state[{key!r}]")
    if col.numel() != n:
        raise SceneError(f"state[{key!r}] must have {n} entries, got {col.numel()}")
    _check_symbols(col, list(parameters), f"state[{key!r}]")
    return col


@dataclass(frozen=True, eq=False)
class ContactProblem:
    """The fundamental problem at one instant, in contact space: ``gdd = G N + H|N| + c``.

    Made by :meth:`Scene.problem`, :meth:`from_mechanics_values` or
    :meth:`from_matrices`.  Frozen, validated data.

    Attributes
    ----------
    G, H : (k, k) ndarray
    c : (k,) ndarray
    kinds : tuple of {"unilateral", "bilateral"}
    contact_names : tuple of str
    eliminated : tuple of int
        Frictionless bilateral contacts, eliminated from the complementarity problem.
    pair_contacts : tuple of int
        The contacts that carry a complementary pair, in pair order.
    mechanics : dict or None
        ``C, h, Q, J, Jdot_qdot, T, D, q, qdot`` at the instant (None for contact-space
        scenes).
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
        loads = types.MappingProxyType({
            str(n): iv.real_vector(f"load direction {n!r}", d, k)
            for n, d in dict(self.load_directions).items()})
        for attr, val in (("G", G), ("H", H), ("c", c), ("kinds", kinds),
                          ("contact_names", names), ("load_directions", loads),
                          ("parameters", types.MappingProxyType(dict(self.parameters)))):
            object.__setattr__(self, attr, val)
        _check_redundancy(G, names, self.mechanics)

    @property
    def k(self) -> int:
        return len(self.kinds)

    @functools.cached_property
    def eliminated(self) -> tuple[int, ...]:
        return tuple(j for j in range(self.k)
                     if self.kinds[j] == "bilateral" and not self.H[:, j].any())

    @functools.cached_property
    def pair_contacts(self) -> tuple[int, ...]:
        return tuple(j for j in range(self.k) if j not in self.eliminated)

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
                              mu, q, qdot, load_directions=None) -> ContactProblem:
        """Reduce Lagrange's equations at one instant to contact space (see module doc)."""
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
        for label, arr in (("h", h), ("Q", Q), ("J", J), ("T", T), ("slip", slip),
                           ("gap", gap), ("gap rate", gap_rate), ("mu", mu)):
            if not np.all(np.isfinite(arr)):
                raise SceneError(f"{label} is not finite at {dict(parameters)}")
        lscale = max(1.0, float(np.max(np.abs(q))))
        vscale = max(1.0, float(np.max(np.abs(qdot))))
        for j, name in enumerate(contact_names):
            if abs(gap[j]) > _ZERO * lscale:
                raise SceneError(f"contact {name!r} is not closed at the given state "
                                 f"(gap {gap[j]:.3g}); ncopt treats active contacts only")
            if abs(gap_rate[j]) > _ZERO * vscale:
                raise SceneError(f"contact {name!r} is opening or closing at the given state "
                                 f"(gap rate {gap_rate[j]:.3g}); sustained contact needs 0")
            if mu[j] < 0:
                raise SceneError(f"contact {name!r}: friction coefficient mu must be "
                                 f"non-negative, got {mu[j]}")
            if mu[j] > 0 and abs(slip[j]) <= _ZERO * vscale:
                raise SceneError(f"contact {name!r}: slip velocity is zero while mu = {mu[j]}; "
                                 "sliding friction needs a non-zero slip (sticking is outside "
                                 "the model of the paper)")
        D = np.diag(mu * np.sign(slip))
        CinvJt = np.linalg.solve(C, J.T)
        G = J @ CinvJt
        G = 0.5 * (G + G.T)
        H = -(J @ np.linalg.solve(C, T.T)) @ D
        c = CinvJt.T @ (Q - h) + Jdot_qdot
        mech = types.MappingProxyType({
            name: iv.readonly(np.array(value, dtype=float)) for name, value in (
                ("C", C), ("h", h), ("Q", Q), ("J", J), ("Jdot_qdot", Jdot_qdot), ("T", T),
                ("D", D), ("q", q), ("qdot", qdot), ("slip", slip), ("mu", mu))})
        return cls(G=G, H=H, c=c, kinds=tuple(kinds), contact_names=tuple(contact_names),
                   scene=scene, parameters=parameters, coordinate_names=tuple(coordinate_names),
                   mechanics=mech, load_directions=load_directions or {})

    # -- the defining mapping ---------------------------------------------------------
    @functools.cached_property
    def _reduced(self):
        """Contact space after eliminating frictionless bilateral contacts (Schur complement)."""
        E, R = list(self.eliminated), list(self.pair_contacts)
        G, H, c = self.G, self.H, self.c
        if not E:
            return G, H, c, None
        GEE = G[np.ix_(E, E)]
        S = np.linalg.solve(GEE, np.concatenate(
            [G[np.ix_(E, R)], H[np.ix_(E, R)], c[E][:, None]], axis=1))
        nR = len(R)
        Gr = G[np.ix_(R, R)] - G[np.ix_(R, E)] @ S[:, :nR]
        Hr = H[np.ix_(R, R)] - G[np.ix_(R, E)] @ S[:, nR:2 * nR]
        cr = c[R] - G[np.ix_(R, E)] @ S[:, 2 * nR]
        return Gr, Hr, cr, S

    @functools.cached_property
    def _mapping(self) -> DefiningMapping | None:
        R = self.pair_contacts
        if not R:
            return None
        Gr, Hr, cr, _ = self._reduced
        kinds = [self.kinds[j] for j in R]
        bil = np.array([kd == "bilateral" for kd in kinds])
        GH = Gr + Hr
        A1 = np.where(bil[None, :], -GH, np.eye(len(R)))
        A2 = np.where(bil[None, :], Hr - Gr, GH)
        return DefiningMapping(A1, A2, cr, pairs=tuple(kinds))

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
        """The mapping's right-hand side B for a contact-space term ``c`` (linear in c)."""
        c = iv.real_vector("c", c, self.k)
        E, R = list(self.eliminated), list(self.pair_contacts)
        if not E:
            return c[R]
        return c[R] - self.G[np.ix_(R, E)] @ np.linalg.solve(self.G[np.ix_(E, E)], c[E])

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
        lcp = self.lcp()
        A1 = self.mapping().A1
        D = np.column_stack([np.linalg.solve(A1, self.reduced_load(self.load_directions[n]))
                             for n in vary]) if vary else np.zeros((lcp.k, 0))
        return lcp.q, D

    # -- back to physics --------------------------------------------------------------
    def physical(self, x, y) -> dict:
        """Reactions, gap accelerations and generalized accelerations from (x, y) of (2.3)."""
        k = self.k
        N = np.zeros(k)
        gdd = np.zeros(k)
        R, E = self.pair_contacts, self.eliminated
        for t, j in enumerate(R):
            if self.kinds[j] == "unilateral":
                N[j] = y[t]
                gdd[j] = x[t]
            else:
                N[j] = x[t] - y[t]
        if E:
            S = self._reduced[3]
            nR = len(R)
            NR = N[list(R)]
            N[list(E)] = -(S[:, :nR] @ NR + S[:, nR:2 * nR] @ np.abs(NR) + S[:, 2 * nR])
        qdd = None
        if self.mechanics is not None:
            m = self.mechanics
            rhs = m["Q"] - m["h"] + m["J"].T @ N - m["T"].T @ (m["D"] @ np.abs(N))
            qdd = np.linalg.solve(m["C"], rhs)
        return {"reactions": N + 0.0, "gap_accelerations": gdd + 0.0, "accelerations": qdd}

    def residual(self, reactions, gap_accelerations, accelerations=None) -> float:
        """Relative residual of the contact laws and of the equations of motion."""
        N = np.asarray(reactions, dtype=float)
        gdd = np.asarray(gap_accelerations, dtype=float)
        err = float(np.max(np.abs(gdd - (self.G @ N + self.H @ np.abs(N) + self.c))))
        scale = max(float(np.max(np.abs(self.c))),
                    float(np.max(np.abs(np.hstack([self.G, self.H])).sum(axis=1)))
                    * float(np.max(np.abs(N))))
        if self.mechanics is not None and accelerations is not None:
            m = self.mechanics
            qdd = np.asarray(accelerations, dtype=float)
            rhs = m["Q"] - m["h"] + m["J"].T @ N - m["T"].T @ (m["D"] @ np.abs(N))
            err = max(err, float(np.max(np.abs(m["C"] @ qdd - rhs))),
                      float(np.max(np.abs(m["J"] @ qdd + m["Jdot_qdot"] - gdd))))
            scale = max(scale, float(np.max(np.abs(rhs))))
        uni = [j for j in range(self.k) if self.kinds[j] == "unilateral"]
        bil = [j for j in range(self.k) if self.kinds[j] == "bilateral"]
        err = max(err, float(np.max(np.abs(gdd[bil]), initial=0.0)))
        return complementarity_residual(N[uni], gdd[uni], err, scale)

    def labels(self) -> dict:
        """Names for the vectors of a solution (for printing and JSON)."""
        pairs = [self.contact_names[j] for j in self.pair_contacts]
        out = {"reactions": list(self.contact_names),
               "gap_accelerations": list(self.contact_names),
               "x": pairs, "y": pairs, "z": pairs, "w": pairs}
        if self.coordinate_names is not None:
            out["accelerations"] = list(self.coordinate_names)
        return out


def _check_redundancy(G: np.ndarray, names: tuple[str, ...], mechanics) -> None:
    """Redundant contacts make J (and G) rank-deficient: their reactions are undetermined."""
    A = mechanics["J"] if mechanics is not None else G
    u, s, _ = np.linalg.svd(A)
    tol = 1e3 * max(A.shape) * np.finfo(float).eps * (s[0] if s.size else 0.0)
    rank = int(np.sum(s > tol))
    if rank < len(names):
        dependent = u[:, -1]  # y with y^T A = 0: the contacts that combine to nothing
        involved = [names[j] for j in range(len(names)) if abs(dependent[j]) > 1e-8]
        what = "contact Jacobian J" if mechanics is not None else "matrix G"
        raise SceneError(f"contacts {', '.join(map(repr, involved))} are redundant: the {what} "
                         f"has rank {rank} < {len(names)}, so their reactions are not determined")


# -- loading scene files --------------------------------------------------------------
def load_scene(path, **options) -> Scene:
    """Load a scene module and call its ``scene(**options)``.

    Parameters
    ----------
    path : str or Path
        A Python file defining ``scene(**options) -> ncopt.Scene``.  **It is run as
        code**: load only files you trust, as you would a test file.
    **options
        Passed to ``scene``; unknown names raise SceneError.

    Examples
    --------
    >>> import ncopt
    >>> s = ncopt.load_scene("problems/painleve_klein.py", contacts=("bilateral", "unilateral"))
    >>> sorted(s.parameters)[:3]
    ['M', 'X', 'Y']
    """
    p = Path(path)
    if not p.is_file():
        raise SceneError(f"scene file {str(path)!r} does not exist")
    if p.suffix != ".py":
        raise SceneError(f"scene file {str(path)!r} must be a Python module (.py)")
    mod_name = f"ncopt_scene_{p.stem}_{abs(hash(p.resolve()))}"
    spec = importlib.util.spec_from_file_location(mod_name, p)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except SceneError:
        raise
    except Exception as exc:
        raise SceneError(f"scene file {str(path)!r} failed to load: "
                         f"{type(exc).__name__}: {exc}") from exc
    fn = getattr(module, "scene", None)
    if not callable(fn):
        raise SceneError(f"scene file {str(path)!r} defines no function scene(**options)")
    sig = inspect.signature(fn)
    try:
        sig.bind(**options)
    except TypeError:
        known = [n for n in sig.parameters]
        bad = [o for o in options if o not in sig.parameters]
        raise SceneError(f"unknown option {', '.join(map(repr, bad)) or ''} for scene "
                         f"{p.name}; it takes: {', '.join(known) or 'no options'}") from None
    scene = fn(**options)
    if not isinstance(scene, Scene):
        raise SceneError(f"scene() in {str(path)!r} must return an ncopt.Scene, "
                         f"got {type(scene).__name__}")
    return dataclasses.replace(scene, source=(str(p.resolve()), dict(options)))

