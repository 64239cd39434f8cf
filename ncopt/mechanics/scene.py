"""Mechanical scenes (CasADi symbols) and the contact problems they give.

A :class:`Scene` is written once, symbolically: generalized coordinates q and
velocities qdot, the kinetic energy T(q, qdot), applied generalized forces Q, and per
contact its kind, a friction coefficient mu_j and its geometry -- preferably the body
point p_j(q) that touches and the unit normal n_j of the fixed plane it touches
(:meth:`Contact.at`: gap ``g_j = n_j . (p_j - origin_j)``, slip velocity the tangential
part of dp_j/dt; for a rounded body, the centre of its circle or sphere, its radius and
orientation, see :mod:`ncopt.mechanics.geometry`), or a gap g_j(q) and a tangential
coordinate written by hand.  Friction
opposes the slip of the instant: along the tangent with the slip's sign in the plane,
``-mu_j |N_j| v_t / |v_t|`` in space, so T's row j is the unit friction direction
``t_j^T dp_j/dq``.  Automatic differentiation gives the mass matrix and the velocity
terms of Lagrange's equations (the paper's (1.1), (1.4))

    C qdd + h = Q + J^T N - T^T diag(mu_j sign v_j) |N|,
    C = d^2 T / dqdot^2,  h = (d/dq dT/dqdot) qdot - dT/dq,  J = dg/dq,

and, eliminating qdd, the contact-space form of (1.4) (for the Painleve-Klein rod,
the paper's (2.5))

    gdd = G N + H |N| + c,   G = J C^-1 J^T,   H = -J C^-1 T^T diag(mu_j sign v_j),
    c = J C^-1 (Q - h) + Jdot qdot.

:meth:`Scene.from_urdf` computes the same terms for a robot model with Pinocchio (see
:mod:`ncopt.mechanics.urdf`).  :meth:`Scene.problem` evaluates all of it at given parameter
values into a frozen :class:`~ncopt.mechanics.contact_problem.ContactProblem` (see
:mod:`ncopt.mechanics.contact_problem` for the defining mapping (2.3) it gives).

Scene files are Python modules and run as code when loaded (:func:`load_scene`):
they are trusted input, like a test file.  Everything else -- parameter values,
matrices -- is validated and never executed.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import inspect
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._common import validate as iv
from ..errors import NcoptError, SceneError
from .contact_problem import KINDS, ContactProblem
from .geometry import ContactGeometry, check_unit_normal, point_contact_terms, rounded_body
from .symbolic import as_column, as_sx, check_symbols, constant_values

__all__ = ["Parameters", "Contact", "Scene", "ContactProblem", "load_scene", "scene_options",
           "KINDS"]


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


@dataclass(frozen=True, eq=False)
class Contact:
    """One contact of a scene: a body point on a fixed surface, or a gap and a tangent.

    Prefer :meth:`Contact.at` (the body point, the surface's unit normal): ncopt then
    derives the gap and the slip velocity itself, so both are true distances and
    speeds.  The direct form ``Contact(name, gap=, tangent=)`` is kept for mechanisms
    whose gap is easier to write by hand.

    **The direct form trusts you to normalise: the gap must be a distance (its
    gradient in Cartesian space of unit length) and the tangent an arc length along
    the surface.  Nothing checks it, and a wrong scale is a wrong answer, silently:
    writing ``gap=2*y`` halves the friction, ``tangent=2*x`` doubles it, and
    ``tangent=x+y`` puts friction partly along the normal.**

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
    point, normal, origin, radius, rotation
        Set by :meth:`Contact.at` (the point form); None (radius 0) in the direct form.
    """

    name: str
    gap: object = None
    kind: str = "unilateral"
    mu: object = 0.0
    tangent: object = None
    point: object = None
    normal: object = None
    origin: object = None
    radius: object = 0.0
    rotation: object = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise SceneError(f"contact name must be a non-empty string, got {self.name!r}")
        if self.kind not in KINDS:
            raise SceneError(f"contact {self.name!r}: kind must be 'bilateral' or "
                             f"'unilateral', got {self.kind!r}")
        if self.point is None:
            if self.gap is None:
                raise SceneError(f"contact {self.name!r}: give a gap (Contact(name, gap=...)) "
                                 "or a point and a normal (Contact.at(name, point=, normal=))")
            if self.normal is not None or self.origin is not None \
                    or self.rotation is not None or not _is_zero(self.radius):
                raise SceneError(f"contact {self.name!r}: normal, origin, radius and rotation "
                                 "belong to the point form Contact.at(name, point=, normal=)")
            return
        if self.gap is not None or self.tangent is not None:
            raise SceneError(f"contact {self.name!r}: give either a point and a normal or a "
                             "gap and a tangent, not both (the point form derives them)")
        point = as_column(self.point, f"contact {self.name!r}: point")
        if point.numel() not in (2, 3):
            raise SceneError(f"contact {self.name!r}: point must have 2 (planar) or 3 entries, "
                             f"got {point.numel()}")
        normal = as_column(self.normal, f"contact {self.name!r}: normal")
        if normal.numel() != point.numel():
            raise SceneError(f"contact {self.name!r}: normal must have {point.numel()} entries "
                             f"like the point, got {normal.numel()}")
        if normal.is_constant():
            check_unit_normal(self.name, constant_values(normal))
        origin = None
        if self.origin is not None:
            origin = as_column(self.origin, f"contact {self.name!r}: origin")
            if origin.numel() != point.numel():
                raise SceneError(f"contact {self.name!r}: origin must have {point.numel()} "
                                 f"entries like the point, got {origin.numel()}")
        radius, rotation = rounded_body(self.name, point.numel(), self.radius, self.rotation)
        object.__setattr__(self, "point", point)
        object.__setattr__(self, "normal", normal)
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "radius", radius)
        object.__setattr__(self, "rotation", rotation)

    @classmethod
    def at(cls, name: str, *, point, normal, kind: str = "unilateral", mu=0.0,
           origin=None, radius=0.0, rotation=None) -> Contact:
        """A body touching a fixed plane -- at a corner, or with a rounded surface.

        ncopt derives the gap, the slip velocity and where the reactions act.

        Parameters
        ----------
        name : str
        point : sequence or CasADi column of 2 or 3 expressions
            A body-fixed point, its world position as an expression of the coordinates
            and parameters (x, y in a planar scene; x, y, z in space): with
            ``radius=0`` the vertex that touches; with ``radius > 0`` the centre of the
            body's rounded surface (a disk's or a ball's centre, a wheel's axle).
        normal : sequence or CasADi column, like ``point``
            The surface's outward **unit** normal n: numbers, or expressions of the
            parameters (a plane whose tilt is a parameter).  Checked: a zero or
            non-unit normal, or one of the wrong length, is a SceneError.
        kind : {"unilateral", "bilateral"}
        mu : float or CasADi expression of the parameters
            Coulomb friction coefficient (>= 0).
        origin : sequence or CasADi column, optional
            A point of the surface (an expression of the parameters).  Default: the
            touching point at the instant, so the contact is closed by construction.
            With an origin, a body that is not on its surface at the instant is a
            SceneError.
        radius : float >= 0 or CasADi expression of the parameters
            0 (default): ``point`` is a vertex.  ``r > 0``: near the contact the body's
            surface is a circle (planar) or a sphere (in space) of radius r about
            ``point``.  An expression is checked (finite, >= 0) at every parameter point.
        rotation : CasADi expression, required when the body is rounded
            The body's orientation: planar, its angle theta(q) (counter-clockwise, an
            expression of the coordinates); in space, its 3 x 3 rotation matrix R(q),
            body to world (a nested sequence or an SX matrix).  A matrix that is not a
            rotation at the instant, or not one to first order in q, is a SceneError.
            With ``radius=0`` it is validated and not used, so a scene may keep it when
            its radius option is 0.

        When to use which
        -----------------
        * **A corner** (``radius=0``): a vertex, an edge seen end-on, a knife edge, the
          point of a rod.  The gap acceleration includes the centripetal acceleration
          of that material point: a body turning about its corner lifts off.
        * **A rounded body** (``radius``, ``rotation``): wheels, disks, balls, round feet.
          **Do not give the material point of a rounded body as a vertex**: its
          centripetal acceleration ``r omega^2`` would enter the gap, and a rolling disk
          would get ``N = m (g cos a - r omega^2)`` instead of ``m g cos a`` (and "open"
          at ``r omega^2 > g cos a``).
        * **The direct form** ``Contact(name, gap=, tangent=)``: a gap easier written by
          hand (a curved guide, a mechanism's constraint); you then normalise.

        Notes
        -----
        Vertex: the gap is ``g = n . (p(q) - origin)``, a distance because n is a unit
        vector, ``J = n^T dp/dq``, and ``gdd = J qdd + Jdot qdot``.  Rounded body (centre
        c = ``point``): ``g = n . (c - origin) - r``, so ``gdd = n . c''``; the body
        touches at ``c - r n``, its material point there has the velocity
        ``v = c' + omega x (-r n)`` (planar: ``c' + r omega t``), and the reactions act
        there (see :mod:`ncopt.mechanics.geometry`).  Friction opposes the slip velocity
        ``v_t`` of the touching material point, the tangential part of ``dp/dt`` (resp.
        v) at the instant (the paper's framework: the direction is that of the
        instant, so the problem stays the system (2.3)):

        * planar (2 entries): friction acts along ``t = (n_y, -n_x)`` (n turned
          clockwise by 90 degrees; for a floor, ``n = (0, 1)``, ``t = (1, 0)``) with the
          sign of the slip ``t . v``; a planar contact with friction and zero slip
          (a rolling disk) sticks;
        * in space (3 entries): friction is ``-mu |N| v_t / |v_t|``, with
          ``v_t = v - n (n . v)``.  A 3D contact that does not slip at the
          instant would need the circular friction cone of a sticking contact, which is
          out of scope: :meth:`Scene.problem` refuses it with a SceneError.

        Examples
        --------
        A particle on a rough floor, sliding along x:

        >>> import casadi as ca
        >>> x, y = ca.SX.sym("x"), ca.SX.sym("y")
        >>> c = Contact.at("floor", point=(x, y), normal=(0, 1), mu=0.5)
        >>> c.point.numel(), c.kind
        (2, 'unilateral')

        A disk of radius 0.1 (centre (x, y), angle th) rolling on the floor:

        >>> th = ca.SX.sym("th")
        >>> d = Contact.at("floor", point=(x, y), normal=(0, 1), mu=0.5, radius=0.1,
        ...                rotation=th)
        >>> d.radius
        0.1
        """
        return cls(name=name, kind=kind, mu=mu, point=point, normal=normal, origin=origin,
                   radius=radius, rotation=rotation)

    @property
    def dimension(self) -> int | None:
        """2 or 3 for the point form (planar, spatial); None for the direct form."""
        return None if self.point is None else int(self.point.numel())


@dataclass(frozen=True, eq=False)
class Scene:
    """A symbolic mechanical system with contacts; :meth:`problem` evaluates it.

    Build it with :meth:`from_mechanics` (coordinates, kinetic energy, forces,
    contacts), :meth:`from_urdf` (a robot model, through Pinocchio) or
    :meth:`from_contact_space` (G, H, c directly).
    """

    name: str
    parameter_set: Parameters
    contact_names: tuple[str, ...]
    kinds: tuple[str, ...]
    coordinate_names: tuple[str, ...] | None
    _function: object = field(repr=False)
    _contact_space_function: object = field(repr=False)
    _load_function: object = field(default=None, repr=False)
    _geometry: object = field(default=None, repr=False)
    #: p -> dQ/d(loads) (n x loads): the applied generalized forces of each load
    #: parameter, so that load families also reach the tangent rows of sticking contacts.
    _load_force_function: object = field(default=None, repr=False)
    options: dict = field(default_factory=dict)
    description: str = ""
    #: ``(path, options)`` when loaded by :func:`load_scene` (or made by
    #: :meth:`from_urdf`), so that worker processes can load the same scene again with
    #: ``load_scene(path, **options)`` (CasADi symbols do not pickle).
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

        q = as_sx(coordinates, "coordinates")
        qd = as_sx(velocities, "velocities")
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
        allowed = [q[i] for i in range(n)] + [qd[i] for i in range(n)] + list(parameters)
        T = as_sx(kinetic_energy, "kinetic_energy")
        if T.numel() != 1:
            raise SceneError("kinetic_energy must be a scalar")
        Q = as_sx(forces, "forces")
        if Q.numel() != n:
            raise SceneError(f"forces must have {n} entries (one per coordinate), got {Q.numel()}")
        check_symbols(T, allowed, "kinetic_energy")
        check_symbols(Q, allowed, "forces")

        q_at = _state_column(state, "q", n, parameters)
        qd_at = _state_column(state, "qdot", n, parameters)
        instant = (ca.vertcat(q, qd), ca.vertcat(q_at, qd_at))

        gaps, t_rows, slips, mus, geometry_checks = [], [], [], [], []
        for c in contacts:
            mu = as_sx(c.mu, f"contact {c.name!r}: mu")
            check_symbols(mu, list(parameters), f"contact {c.name!r}: mu")
            if c.point is None:
                g = as_sx(c.gap, f"contact {c.name!r}: gap")
                check_symbols(g, allowed, f"contact {c.name!r}: gap")
                if c.tangent is None:
                    if not (mu.is_constant() and float(mu) == 0.0):
                        raise SceneError(f"contact {c.name!r}: a tangent is needed when mu can "
                                         "be non-zero (friction acts along it)")
                    tan = ca.SX(0)
                else:
                    tan = as_sx(c.tangent, f"contact {c.name!r}: tangent")
                    check_symbols(tan, allowed, f"contact {c.name!r}: tangent")
                t_row = ca.jacobian(tan, q)
                slip = ca.mtimes(t_row, qd)
                geometry_checks.append([])
            else:
                g, t_row, slip, checks = point_contact_terms(c, q, qd, instant, allowed,
                                                             parameters)
                geometry_checks.append(checks)
            gaps.append(g)
            t_rows.append(t_row)
            slips.append(slip)
            mus.append(mu)
        g = ca.vertcat(*gaps)

        C = ca.hessian(T, qd)[0]
        mom = ca.gradient(T, qd)
        h = ca.mtimes(ca.jacobian(mom, q), qd) - ca.gradient(T, q)
        J = ca.jacobian(g, q)
        Jd_qd = ca.mtimes(ca.jacobian(ca.mtimes(J, qd), q), qd)
        gdot = ca.mtimes(J, qd)
        Tt = ca.vertcat(*t_rows)
        # Tdot qdot: the velocity term of the tangential accelerations, needed by sticking
        # contacts (planar only, where t is a fixed direction) while the system moves.
        Td_qd = ca.mtimes(ca.jacobian(ca.mtimes(Tt, qd), q), qd)
        outs = [C, h, Q, J, Jd_qd, Tt, ca.vertcat(*slips), g, gdot,
                ca.vertcat(*mus), q_at, qd_at, Td_qd]
        outs = ca.substitute(outs, [q, qd], [q_at, qd_at])
        geometry = ContactGeometry.of(name, contacts, geometry_checks, parameters)
        return cls._assemble(name=name, parameters=parameters, outs=outs, contact_names=names,
                             kinds=tuple(c.kind for c in contacts),
                             coordinate_names=tuple(q[i].name() for i in range(n)),
                             geometry=geometry, options=options, description=description)

    @classmethod
    def _assemble(cls, *, name, parameters, outs, contact_names, kinds, coordinate_names,
                  geometry, options, description, source=None) -> Scene:
        """The scene from the mechanics at the instant, ``outs`` (expressions of the parameters).

        ``outs`` is the output contract of ``_function``: ``[C, h, Q, J, Jdot_qdot, T,
        slip, gap, gap_rate, mu, q, qdot]`` (T: one unit friction-direction row
        ``t_j^T dp_j/dq`` per contact, slip: the signed slip speed along it), optionally
        followed by ``Tdot_qdot`` (the velocity term of the tangential accelerations).
        """
        import casadi as ca

        p = parameters.vector()
        fn = ca.Function(f"{name}_mechanics", [p], outs)
        # Contact space, symbolically (one CasADi call can then map many parameter points).
        Cs, hs, Qs, Js, Jds, Tts, vs, _, _, mus_s, _, _ = outs[:12]
        D = ca.diag(mus_s * ca.sign(vs))
        CinvJt = ca.solve(Cs, Js.T)
        G = ca.mtimes(Js, CinvJt)
        H = -ca.mtimes(ca.mtimes(Js, ca.solve(Cs, Tts.T)), D)
        cvec = ca.mtimes(CinvJt.T, Qs - hs) + Jds
        cs_fn = ca.Function(f"{name}_contact_space", [p], [G, H, cvec])
        return cls(name=name, parameter_set=parameters, contact_names=tuple(contact_names),
                   kinds=tuple(kinds), coordinate_names=tuple(coordinate_names),
                   _function=fn, _contact_space_function=cs_fn,
                   _load_function=_load_function(name, parameters, cvec),
                   _geometry=geometry, options=dict(options or {}), description=description,
                   source=source, _load_force_function=_load_function(name, parameters, Qs))

    @classmethod
    def from_urdf(cls, path, *, contacts, q, v, floating_base: bool = True, torques=None,
                  gravity: float = 9.81, name: str | None = None, description: str = "",
                  options: Mapping | None = None) -> Scene:
        """A robot from its URDF file, at one instant, through Pinocchio.

        Needs the optional dependency Pinocchio: ``pip install -e ".[robots]"``.

        Parameters
        ----------
        path : str or Path
            The URDF file (meshes are not read: only the kinematics and inertias).
        contacts : list of ncopt.FrameContact
            The frames that touch, each with its plane's outward unit normal, its kind
            and the default of its friction parameter ``mu_<frame>``; with a radius, a
            sphere about the frame's origin (a round foot).  The plane passes through
            the touching point at the instant.
        q, v : sequences of floats
            The instant, in Pinocchio's conventions: ``q`` has ``model.nq`` entries and
            ``v`` has ``model.nv``.  With a floating base, ``q`` starts with the base
            position (x, y, z) and orientation as a unit quaternion (x, y, z, w), and
            ``v`` with the base's linear and angular velocity **in the base frame**
            (Pinocchio's LOCAL convention); the joints follow in the model's order.
        floating_base : bool
            Put a free-flyer joint under the URDF's root link (a legged robot, a free
            body); False fixes the root link to the world (an arm, a mechanism).
        torques : mapping of joint name to float, or sequence of joint names, optional
            Joints driven by a torque (or force) parameter ``tau_<joint>``, with its
            default (0 for a sequence); one-degree-of-freedom joints only.
        gravity : float
            Default of the load parameter ``g`` (gravity along -z).
        name, description : str, optional
            Default: the robot's name, and a line naming the file and the contacts.

        Returns
        -------
        Scene
            Parameters ``mu_<frame>`` (one per contact), ``g`` and ``tau_<joint>``; the
            loads are ``g`` and the torques.  The accelerations of a solution are those of
            ``v`` (``coordinate_names``: the joint names; ``<root>_vx`` ... ``<root>_wz``
            for the free flyer).

        Raises
        ------
        SceneError
            Pinocchio not installed; a file that does not exist or does not parse; a
            frame or joint the robot lacks; a q or v of the wrong length or a
            non-unit quaternion; a singular mass matrix; a frame separating from or
            moving into its plane; a frame that does not slip (sticking in 3D is out of
            scope) while its friction is non-zero.

        Notes
        -----
        See :mod:`ncopt.mechanics.urdf` for what is computed (crba, frame Jacobians, classical
        frame accelerations, generalized gravity) and how it enters ``gdd = G N + H|N|
        + c``.  Scenes made here rebuild themselves in worker processes (``source``).
        """
        from .urdf import scene_from_urdf

        return scene_from_urdf(path, contacts=contacts, q=q, v=v, floating_base=floating_base,
                               torques=torques, gravity=gravity, name=name,
                               description=description, options=options)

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
            m = as_sx(value, label)
            if m.shape != shape and not (shape[1] == 1 and m.shape == (1, k)):
                raise SceneError(f"{label} must have shape {shape}, got {m.shape}")
            check_symbols(m, list(parameters), label)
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
            redundant contacts; for point contacts also a normal that is not a unit
            vector at these parameters, a negative radius or a rotation that is not one
            (rounded bodies), a point off its surface (explicit origin) and a
            3D contact that does not slip while it has friction (sticking in 3D is out
            of scope).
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
        if self._geometry is not None:
            out = self._geometry.check(self.contact_names, pv, out, full)
        C, h, Q, J, Jd_qd, Tt, v, g, gdot, mu, q_at, qd_at = out[:12]
        Td_qd = out[12].reshape(-1) if len(out) > 12 else None
        forces = None
        if self._load_force_function is not None:
            dQ = np.array(self._load_force_function(pv), dtype=float)
            forces = {n: dQ[:, i].copy() for i, n in enumerate(self.parameter_set.loads)}
        return ContactProblem.from_mechanics_values(
            scene=self.name, parameters=full, contact_names=self.contact_names,
            kinds=self.kinds, coordinate_names=self.coordinate_names, C=C, h=h.reshape(-1),
            Q=Q.reshape(-1), J=J, Jdot_qdot=Jd_qd.reshape(-1), T=Tt, slip=v.reshape(-1),
            gap=g.reshape(-1), gap_rate=gdot.reshape(-1), mu=mu.reshape(-1),
            q=q_at.reshape(-1), qdot=qd_at.reshape(-1), load_directions=loads,
            Tdot_qdot=Td_qd, load_forces=forces)

    def contact_space_function(self):
        """The CasADi Function ``p -> (G, H, c)`` (for batched evaluation with ``.map``)."""
        return self._contact_space_function


def _is_zero(radius) -> bool:
    return isinstance(radius, int | float) and not isinstance(radius, bool) and radius == 0


def _load_function(name: str, parameters: Parameters, cvec):
    """p -> d(cvec)/d(loads): the load parameters must enter affinely (forces, moments).

    Used for the contact-space term c and for the applied generalized forces Q."""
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
    col = ca.vertcat(*[as_sx(v, f"state[{key!r}]") for v in items]) if items is not None \
        else as_sx(value, f"state[{key!r}]")
    if col.numel() != n:
        raise SceneError(f"state[{key!r}] must have {n} entries, got {col.numel()}")
    check_symbols(col, list(parameters), f"state[{key!r}]")
    return col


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
    p, fn = _scene_function(path)
    sig = inspect.signature(fn)
    try:
        sig.bind(**options)
    except TypeError:
        known = [n for n in sig.parameters]
        bad = [o for o in options if o not in sig.parameters]
        raise SceneError(f"unknown option {', '.join(map(repr, bad)) or ''} for scene "
                         f"{p.name}; it takes: {', '.join(known) or 'no options'}") from None
    scene = _run_scene_code(path, "scene()", fn, **options)
    if not isinstance(scene, Scene):
        raise SceneError(f"scene() in {str(path)!r} must return an ncopt.Scene, "
                         f"got {type(scene).__name__}")
    return dataclasses.replace(scene, source=(str(p.resolve()), dict(options)))


def scene_options(path) -> dict[str, object]:
    """The options a scene file's ``scene()`` takes, with their defaults.

    ``{name: default}``, the default ``inspect.Parameter.empty`` for an option
    without one.  The file is run as code, as by :func:`load_scene`.

    Examples
    --------
    >>> scene_options("problems/painleve_klein.py")
    {'contacts': ('bilateral', 'bilateral'), 'slide': 1}
    """
    _, fn = _scene_function(path)
    return {n: prm.default for n, prm in inspect.signature(fn).parameters.items()
            if prm.kind not in (prm.VAR_POSITIONAL, prm.VAR_KEYWORD)}


def _run_scene_code(path, what: str, fn, *args, **kwargs):
    """Run a scene file's code (its module, or its ``scene()``): ncopt's own errors pass,
    any other exception becomes a SceneError naming the file and the exception, and a
    scene never ends ncopt (SystemExit while loading is an error of the scene)."""
    try:
        return fn(*args, **kwargs)
    except NcoptError:
        raise
    except SystemExit as exc:
        raise SceneError(f"scene file {str(path)!r}: {what} called sys.exit({exc.code!r}) "
                         "while loading; a scene must return, not end the program") from None
    except Exception as exc:  # noqa: BLE001 - trusted code, any failure is the scene's
        raise SceneError(f"scene file {str(path)!r} failed to load: {what} raised "
                         f"{type(exc).__name__}: {_brief(exc)}") from exc


def _brief(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text if len(text) <= 300 else text[:297] + "..."


def _scene_function(path):
    """Run the scene module at ``path``; its path and its ``scene`` function."""
    p = Path(path)
    if p.is_dir():
        raise SceneError(f"scene file {str(path)!r} is a directory, not a scene file "
                         "(give a .py scene module)")
    if not p.is_file():
        raise SceneError(f"scene file {str(path)!r} does not exist")
    if p.suffix != ".py":
        raise SceneError(f"scene file {str(path)!r} must be a Python module (.py)")
    mod_name = f"ncopt_scene_{p.stem}_{abs(hash(p.resolve()))}"
    spec = importlib.util.spec_from_file_location(mod_name, p)
    module = importlib.util.module_from_spec(spec)
    _run_scene_code(path, "the module", spec.loader.exec_module, module)
    fn = getattr(module, "scene", None)
    if not callable(fn):
        raise SceneError(f"scene file {str(path)!r} defines no function scene(**options)")
    return p, fn
