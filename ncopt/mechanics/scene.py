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

all of them at the instant, as one CasADi function of the parameters
(:meth:`Scene.mechanics_function`).  :meth:`Scene.from_urdf` computes the same terms for a
robot model with Pinocchio (:mod:`ncopt.mechanics.urdf`).  :meth:`Scene.problem`
evaluates them at given parameter values and reduces them numerically -- eliminating
qdd, the contact-space form of (1.4) (for the Painleve-Klein rod, the paper's (2.5))

    gdd = G N + H |N| + c,   G = J C^-1 J^T,   H = -J C^-1 T^T diag(mu_j sign v_j),
    c = J C^-1 (Q - h) + Jdot qdot

(:mod:`ncopt.mechanics.reduction`, the one reduction, which sweeps batch) -- into a frozen
:class:`~ncopt.mechanics.contact_problem.ContactProblem` (see
:mod:`ncopt.mechanics.contact_problem` for the defining mapping (2.3) it gives).

Parameters are :mod:`ncopt.mechanics.parameters`, contacts :mod:`ncopt.mechanics.contacts`,
scene files :mod:`ncopt.mechanics.scene_files`.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import SceneError
from .cone_contacts import cone_problem, sticking_3d
from .contact_problem import KINDS, ContactProblem
from .contacts import Contact
from .geometry import ContactGeometry, point_contact_terms
from .parameters import Parameters
from .reduction import MECHANICS_OUTPUTS
from .rigorous_scene import ExactMechanics, mu_sign_function, with_exact_signs
from .symbolic import as_sx, check_symbols

__all__ = ["Scene", "MECHANICS_OUTPUTS"]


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
    #: p -> the mechanics at the instant (:meth:`mechanics_function`); None in contact space
    _function: object = field(repr=False)
    #: p -> (G, H, c), for a scene given in contact space (its data)
    _contact_space_function: object = field(default=None, repr=False)
    #: p -> dc/d(loads), for a scene given in contact space
    _load_function: object = field(default=None, repr=False)
    _geometry: object = field(default=None, repr=False)
    #: p -> dQ/d(loads) (n x loads): the applied generalized forces of each load
    #: parameter, so that load families also reach the tangent rows of sticking contacts.
    _load_force_function: object = field(default=None, repr=False)
    #: p -> (rows B^T Jv (2 k x n), their drift d(B^T Jv qdot)/dq qdot (2 k), the bases
    #: B (3 x 2 k)): the tangent planes of the 3D contacts (zero for the others), for
    #: contacts at rest with the circular cone (:mod:`ncopt.mechanics.cone_contacts`)
    _plane_function: object = field(default=None, repr=False)
    options: dict = field(default_factory=dict)
    description: str = ""
    #: ``(path, options)`` when loaded by :func:`load_scene` (or made by
    #: :meth:`from_urdf`), so that worker processes can load the same scene again with
    #: ``load_scene(path, **options)`` (CasADi symbols do not pickle).
    source: tuple | None = None
    #: ``(laws, p -> entries)``: the contacts' friction laws with breakpoints (None for
    #: Coulomb's) and a function evaluating their entries; None without such a law.
    _laws: object = field(default=None, repr=False)
    #: p -> mu (one per contact) when a coefficient is an expression of the parameters
    #: (not a parameter or a constant, whose floats are exact): its sign is decided on
    #: its exact value (:func:`~ncopt.mechanics.rigorous_scene.with_exact_signs`)
    _mu_function: object = field(default=None, repr=False)

    @property
    def parameters(self) -> dict[str, float]:
        """``{name: default}`` for every parameter."""
        return self.parameter_set.defaults

    @property
    def k(self) -> int:
        return len(self.contact_names)

    @property
    def has_friction_laws(self) -> bool:
        """True when a contact's friction law has breakpoints (:class:`ncopt.FrictionLaw`)."""
        return self._laws is not None

    @property
    def exact_friction_signs(self) -> bool:
        """True when a friction coefficient is an expression: problem() takes its exact sign."""
        return self._mu_function is not None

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

        gaps, t_rows, slips, mus, geometry_checks, planes = [], [], [], [], [], []
        for c in contacts:
            mu = as_sx(c.coefficient, f"contact {c.name!r}: mu")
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
                g, t_row, slip, checks, plane = point_contact_terms(c, q, qd, instant,
                                                                    allowed, parameters)
                geometry_checks.append(checks)
                planes.append((len(gaps), plane))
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
        plane = _planes(planes, len(contacts), q, qd, q_at, qd_at)
        return cls._assemble(name=name, parameters=parameters, outs=outs, contact_names=names,
                             kinds=tuple(c.kind for c in contacts),
                             coordinate_names=tuple(q[i].name() for i in range(n)),
                             geometry=geometry, options=options, description=description,
                             plane=plane, laws=tuple(c.law for c in contacts))

    @classmethod
    def _assemble(cls, *, name, parameters, outs, contact_names, kinds, coordinate_names,
                  geometry, options, description, source=None, plane=None,
                  laws=None) -> Scene:
        """The scene from the mechanics at the instant, ``outs`` (expressions of the parameters,
        the contract of :meth:`mechanics_function`).

        Nothing is reduced here: :meth:`problem` and sweeps evaluate the mechanics and
        reduce them numerically (:mod:`ncopt.mechanics.reduction`).
        """
        import casadi as ca

        fn = ca.Function(f"{name}_mechanics", [parameters.vector()], outs)
        return cls(name=name, parameter_set=parameters, contact_names=tuple(contact_names),
                   kinds=tuple(kinds), coordinate_names=tuple(coordinate_names),
                   _function=fn, _geometry=geometry, options=dict(options or {}),
                   description=description, source=source,
                   _load_force_function=_load_forces(name, parameters, outs),
                   _plane_function=None if plane is None else ca.Function(
                       f"{name}_planes", [parameters.vector()], list(plane)),
                   _laws=_law_function(name, parameters, contact_names, laws),
                   _mu_function=mu_sign_function(name, parameters, outs[9]))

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
            moving into its plane.  A frame at rest with friction is a circular-cone
            contact (:mod:`ncopt.mechanics.cone_contacts`).

        Notes
        -----
        See :mod:`ncopt.mechanics.urdf` for what is computed (crba, frame Jacobians, classical
        frame accelerations, generalized gravity) and how it enters ``gdd = G N + H|N|
        + c``.  Scenes made here rebuild themselves in worker processes (``source``).
        """
        from .urdf import robot_instant

        robot = robot_instant(path, contacts=contacts, q=q, v=v, floating_base=floating_base,
                              torques=torques, gravity=gravity, name=name,
                              description=description, options=options)
        return cls._assemble(name=robot.name, parameters=robot.parameters, outs=robot.outs,
                             contact_names=robot.contact_names, kinds=robot.kinds,
                             coordinate_names=robot.coordinate_names, geometry=robot.geometry,
                             options=robot.options, description=robot.description,
                             source=robot.source, plane=robot.plane, laws=robot.laws)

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

    def problem(self, **params):
        """The contact problem at these parameter values (others take their defaults).

        A :class:`ContactProblem`; when a 3D contact with friction does not slip at the
        instant, a :class:`~ncopt.mechanics.cone_contacts.ConeContactProblem` (the
        circular friction cone; :func:`ncopt.solve` and the analyses take either).

        The float mechanics are the fast path (what float methods see); the problem's
        exact data -- on which every decision is taken -- are the scene's mechanics
        Function evaluated rigorously at the parameters given, each float its exact
        binary value (:mod:`ncopt.mechanics.rigorous_scene`, :attr:`ContactProblem.exactness`):
        exact rationals for a rational graph, Arb enclosures otherwise.

        Raises
        ------
        SceneError
            Unknown parameter, non-finite or out-of-domain value, a mass matrix that is
            not symmetric positive definite, an open contact, zero slip with friction,
            redundant contacts; for point contacts also a normal that is not a unit
            vector at these parameters, a negative radius or a rotation that is not one
            (rounded bodies), a point off its surface (explicit origin), and a planar
            contact that sticks in a scene whose 3D contacts at rest use the cone.  At
            the edges of the float range, naming the cause: a friction coefficient
            beyond it or exactly negative (its sign is the exact one), a slip, gap rate
            or gap whose terms underflow, masses or loads whose contact space leaves it
            (cone too; an overflow of the float reduction alone is recomputed exactly).
        """
        full = self.parameter_set.validate(params)
        pv = np.array([full[n] for n in self.parameter_set.names], dtype=float)
        if self._function is None:
            loads = {}
            if self._load_function is not None:
                dc = np.array(self._load_function(pv), dtype=float)
                loads = {n: dc[:, i].copy() for i, n in enumerate(self.parameter_set.loads)}
            G, H, c = (np.array(m, dtype=float) for m in self._contact_space_function(pv))
            return ContactProblem.from_matrices(
                G, H, c.reshape(-1), self.kinds, contact_names=self.contact_names,
                scene=self.name, parameters=full, load_directions=loads)
        out = [np.array(m, dtype=float) for m in self._function(pv)]
        exact = ExactMechanics(self._function, self.parameter_set.exact_vector(params))
        if self._mu_function is not None:  # whether a contact has friction: exactly
            out[9] = with_exact_signs(self._mu_function, exact.inputs, out[9],
                                      self.contact_names).reshape(out[9].shape)
        cone = self._plane_function is not None
        if self._geometry is not None:
            out = self._geometry.check(self.contact_names, pv, out, full, cone=cone)
        C, h, Q, J, Jd_qd, Tt, v, g, gdot, mu, q_at, qd_at = out[:12]
        Td_qd = out[12].reshape(-1) if len(out) > 12 else None
        dims = self._geometry.dimensions if self._geometry is not None else (None,) * self.k
        forces = None
        if self._load_force_function is not None:
            dQ = np.array(self._load_force_function(pv), dtype=float)
            forces = {n: dQ[:, i].copy() for i, n in enumerate(self.parameter_set.loads)}
        at_rest = sticking_3d(dims, v.reshape(-1), mu.reshape(-1)) \
            if cone else ()
        if at_rest and self._laws is not None:
            # the cone solver takes one coefficient per contact: a law's first slope
            # would be used silently, and the answer could be wrong beyond its breakpoint
            with_law = ", ".join(repr(n) for n, law in zip(self.contact_names,
                                                           self._laws[0], strict=True)
                                 if law is not None)
            rest = ", ".join(repr(self.contact_names[j]) for j in at_rest)
            raise SceneError(f"contact {with_law}: a friction law with breakpoints "
                             "(ncopt.FrictionLaw) is not modelled in a scene with 3D "
                             f"contacts at rest ({rest}): the circular cone takes one "
                             "Coulomb coefficient per contact; give mu as a number or an "
                             "expression of the parameters")
        if at_rest:  # the circular friction cone (mechanics/cone_contacts.py)
            P, Pd, B = (np.array(m, dtype=float) for m in self._plane_function(pv))
            return cone_problem(
                scene=self.name, parameters=full, contact_names=self.contact_names,
                kinds=self.kinds, coordinate_names=self.coordinate_names, C=C,
                h=h.reshape(-1), Q=Q.reshape(-1), J=J, Jdot_qdot=Jd_qd.reshape(-1), T=Tt,
                slip=v.reshape(-1), gap=g.reshape(-1), gap_rate=gdot.reshape(-1),
                mu=mu.reshape(-1), q=q_at.reshape(-1), qdot=qd_at.reshape(-1), plane=P,
                plane_dot_qdot=Pd.reshape(-1), basis=B, sticking=at_rest, dimensions=dims,
                load_forces=forces)
        return ContactProblem.from_mechanics_values(
            scene=self.name, parameters=full, contact_names=self.contact_names,
            kinds=self.kinds, coordinate_names=self.coordinate_names, C=C, h=h.reshape(-1),
            Q=Q.reshape(-1), J=J, Jdot_qdot=Jd_qd.reshape(-1), T=Tt, slip=v.reshape(-1),
            gap=g.reshape(-1), gap_rate=gdot.reshape(-1), mu=mu.reshape(-1),
            q=q_at.reshape(-1), qdot=qd_at.reshape(-1), Tdot_qdot=Td_qd, load_forces=forces,
            laws=self.laws_at(pv, exact.inputs), exact_mechanics=exact)

    def laws_at(self, pv, exact_inputs=None):
        """The contacts' friction laws with numbers at the parameter vector ``pv`` (None
        per Coulomb contact), checked and naming the contact; None without such a law.
        With ``exact_inputs`` (the mechanism's exact parameter vector) every entry must
        be its float exactly (:func:`~ncopt.mechanics.rigorous_scene.inexact_entry`):
        a law holds floats, and a rounded slope is a different mechanism."""
        if self._laws is None:
            return None
        laws, fn = self._laws
        flat = np.array(fn(pv), dtype=float).reshape(-1)
        if exact_inputs is not None:
            from .rigorous_scene import inexact_entry

            bad = inexact_entry(fn, exact_inputs, flat)
            if bad is not None:
                at = 0
                for name, law in zip(self.contact_names, laws, strict=True):
                    n = len(law.expressions()) if law is not None else 0
                    if at <= bad < at + n:
                        m = len(law.normal)
                        entry = f"normal[{bad - at}]" if bad - at < m else \
                            f"slope[{bad - at - m}]"
                        raise SceneError(
                            f"contact {name!r}: friction law {entry} is {float(flat[bad])!r} in "
                            "floats but not that float for the exact parameters (an "
                            "expression that rounds, or a parameter no float equals): a "
                            "law holds floats, so ncopt would decide a different "
                            "mechanism; give the entry as a float-valued parameter")
                    at += n
        out, at = [], 0
        for name, law in zip(self.contact_names, laws, strict=True):
            if law is None:
                out.append(None)
                continue
            n = len(law.expressions())
            out.append(law.evaluated(flat[at:at + n]).check(f"contact {name!r}"))
            at += n
        return tuple(out)

    def tangent_planes(self) -> tuple:
        """``(dimensions, function)``: per contact 2, 3 (point forms) or None (a gap), and
        the CasADi Function ``p -> (B^T Jv (2 k x n), its drift, B)`` of the 3D contacts'
        tangent planes (:mod:`ncopt.mechanics.cone_contacts`), None without one: the
        rows of a 3D slip's vector terms (:func:`ncopt.mechanics.instant.slip_terms`)."""
        dims = self._geometry.dimensions if self._geometry is not None else (None,) * self.k
        return dims, self._plane_function

    def mechanics_function(self):
        """The CasADi Function ``p -> (C, h, Q, J, Jdot_qdot, T, slip, gap, gap_rate, mu, q,
        qdot[, Tdot_qdot])`` of the mechanics at the instant (:data:`MECHANICS_OUTPUTS`;
        T: one unit friction-direction row per contact, slip: the signed slip speed along
        it), or None for a scene given in contact space.  :meth:`problem` and sweeps
        evaluate it and reduce numerically (:mod:`ncopt.mechanics.reduction`)."""
        return self._function

    def contact_space_function(self):
        """The CasADi Function ``p -> (G, H, c)`` (for batched evaluation with ``.map``).

        A scene given in contact space returns its own; for a scene with mechanics it is
        built on first use, symbolically (``G = J C^-1 J^T``, ``H = -J C^-1 T^T D``,
        ``c = J C^-1 (Q - h) + Jdot qdot``, with ``ca.solve``) -- a view for users who want
        CasADi's batching; ncopt's own problems and sweeps reduce numerically.  A contact
        whose friction law has breakpoints enters H with its first slope: the view of the
        first piece (the breakpoint pairs are :meth:`problem`'s).
        """
        if self._contact_space_function is not None:
            return self._contact_space_function
        return self._symbolic_contact_space

    @functools.cached_property
    def _symbolic_contact_space(self):
        import casadi as ca

        p = self.parameter_set.vector()
        C, h, Q, J, Jd, T, v, _, _, mu = self._function(p)[:10]
        CinvJt = ca.solve(C, J.T)
        G = ca.mtimes(J, CinvJt)
        H = -ca.mtimes(ca.mtimes(J, ca.solve(C, T.T)), ca.diag(mu * ca.sign(v)))
        c = ca.mtimes(CinvJt.T, Q - h) + Jd
        return ca.Function(f"{self.name}_contact_space", [p], [G, H, c])


def _load_forces(name: str, parameters: Parameters, outs):
    """p -> dQ/d(loads) (n x loads): the load parameters must enter the applied forces Q
    affinely and nothing else of the mechanics (then c is affine in them too)."""
    import casadi as ca

    if not parameters.loads:
        return None
    loads = ca.vertcat(*[parameters[n] for n in parameters.loads])
    for label, out in zip(MECHANICS_OUTPUTS, outs, strict=False):
        if label != "Q" and ca.depends_on(out, loads):
            raise SceneError(f"the load parameters {', '.join(parameters.loads)} must enter "
                             f"only the applied forces Q (as forces do), but {label} depends "
                             "on them")
    return _load_function(name, parameters, outs[2], what="the applied forces Q")


def _load_function(name: str, parameters: Parameters, cvec, what="the contact-space term c"):
    """p -> d(cvec)/d(loads): the load parameters must enter affinely (forces, moments).

    Used for the contact-space term c and for the applied generalized forces Q."""
    import casadi as ca

    if not parameters.loads:
        return None
    loads = ca.vertcat(*[parameters[n] for n in parameters.loads])
    dc = ca.jacobian(cvec, loads)
    if ca.depends_on(dc, loads):
        raise SceneError(f"the load parameters {', '.join(parameters.loads)} must enter "
                         f"{what} affinely (as applied forces do)")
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


def _planes(planes, k, q, qd, q_at, qd_at):
    """The outputs of :attr:`Scene._plane_function` from the point contacts' tangent planes
    (``(index, (B^T Jv, B) or None)``), at the instant; None without a 3D contact."""
    import casadi as ca

    planes = [(j, p) for j, p in planes if p is not None]
    if not planes:
        return None
    n = q.numel()
    rows, bases = [ca.SX.zeros(2, n)] * k, [ca.SX.zeros(3, 2)] * k
    for j, (row, basis) in planes:
        rows[j], bases[j] = row, basis
    P = ca.vertcat(*rows)
    drift = ca.mtimes(ca.jacobian(ca.mtimes(P, qd), q), qd)
    outs = [P, drift, ca.horzcat(*bases)]
    return ca.substitute(outs, [q, qd], [q_at, qd_at])


def _law_function(name: str, parameters: Parameters, contact_names, laws):
    """``(laws, p -> entries)`` for the contacts' friction laws with breakpoints (their
    entries may be expressions of the parameters); None when there is none."""
    if not laws or all(law is None for law in laws):
        return None
    import casadi as ca

    entries = []
    for cname, law in zip(contact_names, laws, strict=True):
        if law is None:
            continue
        for i, e in enumerate(law.expressions()):
            sx = as_sx(e, f"contact {cname!r}: friction law entry {i}")
            check_symbols(sx, list(parameters), f"contact {cname!r}: friction law")
            entries.append(sx)
    fn = ca.Function(f"{name}_laws", [parameters.vector()], [ca.vertcat(*entries)])
    return tuple(laws), fn
