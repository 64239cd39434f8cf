"""Robots from URDF files: the mechanics at an instant from Pinocchio.

:meth:`ncopt.Scene.from_urdf` reads a robot model (a URDF file) with Pinocchio
(:func:`robot_instant`) and evaluates, at the given configuration q and velocity v, every
term of Lagrange's equations that the contact problem needs (the paper's (1.1), (1.4));
the scene assembles them like any other:

* the mass matrix ``C(q)`` (composite rigid-body algorithm, ``crba``, symmetrised);
* the velocity-product terms ``h(q, v)`` (Coriolis and centrifugal: the nonlinear
  effects with gravity switched off);
* the applied forces ``Q = g Q_1(q) + sum_i tau_i e_i``: gravity along -z with the
  load parameter ``g`` times the generalized gravity of unit g, and optional joint
  torques ``tau_<joint>`` (load parameters too);
* per contact frame f with the surface's unit normal n: the gap Jacobian is
  ``n^T J_f`` with ``J_f`` the linear part of the frame Jacobian in the
  LOCAL_WORLD_ALIGNED frame (``dp_f/dt = J_f v``), ``Jdot v`` is ``n . a_f`` with
  ``a_f`` the frame's classical acceleration at zero joint acceleration, and friction
  opposes the slip velocity ``v_t`` of the touching material point:
  ``-mu |N| v_t / |v_t|`` (the direction of the instant, as in the paper; see
  :meth:`ncopt.Contact.at`).  A vertex (``radius = 0``) touches at the frame's origin
  and ``v_t = J_f v - n (n . J_f v)``.  A sphere of radius r about the frame's origin
  (a round foot) touches at ``p_f - r n``: the gap is ``n . p_f - r``, so its rows are
  those of the centre (no centripetal term), and the material point there moves with
  ``(J_f + r [n]x J_w) v``, ``J_w`` the angular part of the same Jacobian
  (``omega x (-r n) = r n x omega``).  The plane passes through the touching point at
  the instant.

The robot's numbers become constants of the scene's CasADi functions; the parameters
``mu_<frame>``, ``g`` and ``tau_<joint>`` stay symbolic, and they enter the contact-space
matrices affinely, so sweeps over friction and loads take the fast path.

Pinocchio is an optional dependency (``pip install -e ".[robots]"``): it is imported
only when a URDF is read.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._common import validate as iv
from ..errors import SceneError
from .cone_contacts import tangent_basis_values
from .contact_problem import KINDS
from .geometry import length
from .instant import negligible, vector_terms
from .parameters import Parameters

__all__ = ["FrameContact", "RobotInstant", "robot_instant"]

#: The file that rebuilds a URDF scene from plain options (worker processes load it).
_REBUILD = Path(__file__).with_name("_urdf_scene.py")


@dataclass(frozen=True)
class FrameContact:
    """A robot frame touching a fixed plane, for :meth:`ncopt.Scene.from_urdf`.

    Parameters
    ----------
    frame : str
        Name of a frame of the robot model (a link, or a fixed joint such as a foot).
        With ``radius=0`` its origin is the contact point (a vertex); with ``radius > 0``
        its origin is the centre of a spherical surface of that radius (a round foot),
        which touches at ``origin - radius * normal``.  The plane passes through the
        touching point at the instant.
    normal : 3 floats
        The plane's outward **unit** normal in world coordinates (default: a floor,
        ``(0, 0, 1)``).
    kind : {"unilateral", "bilateral"}
    mu : float or FrictionLaw
        Default of the friction parameter ``mu_<frame>`` (>= 0); or a friction force
        piecewise linear in the normal load (:meth:`ncopt.FrictionLaw.piecewise_linear`,
        numbers): its first slope is ``mu_<frame>``, the others ``mu<i>_<frame>`` and the
        breakpoints ``N<i>_<frame>`` (i = 1..m), all parameters with these defaults.
    radius : float
        0 (default), a vertex; ``r > 0``, a sphere of radius r about the frame's origin
        (see :meth:`ncopt.Contact.at` for when to use which).

    Examples
    --------
    >>> FrameContact("FL_FOOT", mu=0.7, radius=0.016)
    FrameContact(frame='FL_FOOT', normal=(0.0, 0.0, 1.0), kind='unilateral', mu=0.7, radius=0.016)
    """

    frame: str
    normal: tuple = (0.0, 0.0, 1.0)
    kind: str = "unilateral"
    mu: object = 0.5
    radius: float = 0.0

    def __post_init__(self):
        from .geometry import check_unit_normal

        if not isinstance(self.frame, str) or not self.frame:
            raise SceneError(f"FrameContact frame must be a non-empty string, got {self.frame!r}")
        what = f"contact {self.frame!r}"
        n = iv.real_vector(f"{what}: normal", self.normal, 3, error=SceneError)
        check_unit_normal(self.frame, n)
        if self.kind not in KINDS:
            raise SceneError(f"{what}: kind must be 'bilateral' or 'unilateral', "
                             f"got {self.kind!r}")
        from .friction import FrictionLaw

        if isinstance(self.mu, FrictionLaw):
            if not self.mu.is_numeric:
                raise SceneError(f"{what}: a friction law of a FrameContact takes numbers "
                                 "(its entries become parameters of the robot scene)")
            mu = self.mu.check(what)
            if mu.is_constant:
                mu = float(mu.slope[0])
            else:
                mu = FrictionLaw(normal=tuple(float(v) for v in mu.normal),
                                 slope=tuple(float(v) for v in mu.slope))
        else:
            mu = iv.finite_scalar(f"{what}: mu", self.mu, error=SceneError,
                                  check=lambda x: x >= 0, requirement="non-negative")
        radius = iv.finite_scalar(f"{what}: radius", self.radius, error=SceneError,
                                  check=lambda x: x >= 0, requirement="non-negative")
        object.__setattr__(self, "normal", tuple(float(x) for x in n))
        object.__setattr__(self, "mu", mu)
        object.__setattr__(self, "radius", radius)

    @property
    def coefficient(self) -> float:
        """The Coulomb coefficient, or the first slope of the friction law."""
        return self.mu if isinstance(self.mu, float) else float(self.mu.slope[0])


def _pinocchio():
    try:
        import pinocchio
    except ImportError:
        raise SceneError('Scene.from_urdf needs Pinocchio, which is not installed: run '
                         'pip install -e ".[robots]" (the PyPI packages pin and '
                         'example-robot-data)') from None
    return pinocchio


def _identifier(prefix: str, name: str) -> str:
    return prefix + re.sub(r"\W", "_", name)


def _velocity_names(pin, model) -> list[str]:
    """One name per generalized velocity: the joint's name, with a suffix for multi-DOF joints."""
    names = []
    for j in range(1, model.njoints):
        joint, jname = model.joints[j], model.names[j]
        if joint.nv == 1:
            names.append(jname)
        elif joint.shortname() == "JointModelFreeFlyer":
            names += [f"{jname}_{c}" for c in ("vx", "vy", "vz", "wx", "wy", "wz")]
        else:
            names += [f"{jname}_{i}" for i in range(joint.nv)]
    return names


def _load_model(pin, path: Path, floating_base: bool):
    if not path.is_file():
        raise SceneError(f"URDF file {str(path)!r} does not exist")
    try:
        if floating_base:
            return pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
        return pin.buildModelFromUrdf(str(path))
    except (ValueError, RuntimeError) as exc:
        raise SceneError(f"URDF file {str(path)!r} does not parse as a robot model: {exc}") \
            from None


def _configuration(pin, model, q, v, floating_base: bool):
    q = iv.real_vector("q", q, model.nq, error=SceneError).copy()
    v = iv.real_vector("v", v, model.nv, error=SceneError).copy()
    if floating_base:
        quat = q[3:7]
        if abs(length(quat) - 1.0) > 1e-9:
            raise SceneError(f"q[3:7] is the base orientation, a unit quaternion (x, y, z, w) "
                             f"in Pinocchio's convention; got {quat.tolist()} of length "
                             f"{length(quat):.12g}")
        q = pin.normalize(model, q)
    return q, v


def _mass_matrix(pin, model, data, q, coordinate_names) -> np.ndarray:
    M = np.array(pin.crba(model, data, q), dtype=float)
    M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle
    eig, vecs = np.linalg.eigh(M)
    top = max(float(eig[-1]), 0.0)
    if not eig[0] > 1e3 * len(eig) * np.finfo(float).eps * top:
        mode = vecs[:, 0]
        free = [coordinate_names[i] for i in np.flatnonzero(np.abs(mode) > 1e-3)]
        raise SceneError(f"the mass matrix of robot {model.name!r} is singular at q (smallest "
                         f"eigenvalue {eig[0]:.3g}, largest {top:.3g}): the motion of "
                         f"{', '.join(map(repr, free))} moves no mass; give the links on those "
                         "joints a mass and inertia in the URDF")
    return M


def _frame_id(model, frame: str) -> int:
    if not model.existFrame(frame):
        names = [f.name for f in model.frames]
        close = difflib.get_close_matches(frame, names, n=3)
        hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
        raise SceneError(f"contact {frame!r}: robot {model.name!r} has no frame named "
                         f"{frame!r}{hint}")
    return int(model.getFrameId(frame))


def _torque_defaults(model, torques) -> dict[str, float]:
    if torques is None:
        return {}
    if isinstance(torques, Mapping):
        items = dict(torques)
    elif isinstance(torques, Sequence) and not isinstance(torques, str):
        items = dict.fromkeys(torques, 0.0)
    else:
        raise SceneError("torques must be a mapping of joint names to default torques, or a "
                         f"sequence of joint names; got {type(torques).__name__}")
    out = {}
    for joint, value in items.items():
        if not isinstance(joint, str) or not model.existJointName(joint):
            known = [model.names[j] for j in range(1, model.njoints)]
            raise SceneError(f"torques names joint {joint!r}, which robot {model.name!r} does "
                             f"not have; its joints: {', '.join(known)}")
        if model.joints[model.getJointId(joint)].nv != 1:
            raise SceneError(f"torques: joint {joint!r} has "
                             f"{model.joints[model.getJointId(joint)].nv} degrees of freedom; "
                             "only one-degree-of-freedom joints take a torque parameter")
        out[joint] = iv.finite_scalar(f"torque on joint {joint!r}", value, error=SceneError)
    return out


def _contact_rows(pin, model, data, q, v, contacts):
    """Per contact: gap Jacobian row, Jdot v, friction-direction row, slip and gap rate."""
    ids = [_frame_id(model, c.frame) for c in contacts]
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    Js = [np.array(pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)) for f in ids]
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    acc = [np.array(pin.getFrameClassicalAcceleration(
        model, data, f, pin.LOCAL_WORLD_ALIGNED).linear) for f in ids]
    # angular drift (qdd = 0) of each frame: the rolling term r n x alpha of a round foot
    ang = [np.array(pin.getFrameAcceleration(
        model, data, f, pin.LOCAL_WORLD_ALIGNED).angular) for f in ids]
    rows = []
    for c, J6, a, alpha in zip(contacts, Js, acc, ang, strict=True):
        n = np.array(c.normal) / length(c.normal)
        J = J6[:3]
        rate = float(n @ (J @ v))
        # the touching material point: omega x (-r n) = r n x omega (rows of J6[3:])
        Jm = J + c.radius * np.cross(n, J6[3:], axis=0) if c.radius > 0 else J
        vp = Jm @ v
        B = tangent_basis_values(n)
        # the zero rule (negligible), each value against its terms: the normal rate's
        # (n^T J)_i v_i; the slip speed's vector terms B^T Jm_i v_i (their lengths)
        if not negligible(rate, (n @ J) * v):
            how = "separating from" if rate > 0 else "moving into"
            raise SceneError(f"contact {c.frame!r}: the frame is {how} its surface at the given "
                             f"state (normal velocity n . dp/dt = {rate:.6g}); ncopt treats "
                             "sustained contacts only, so the normal velocity must be 0")
        vt = vp - n * float(n @ vp)
        slip = length(vt)  # (a slip of 1e-200 m/s slides: no underflowing squares)
        if negligible(slip, vector_terms(B.T @ Jm, v)):
            # at rest: no direction (Scene.problem decides per mu: the circular cone)
            t_row = np.full(model.nv, np.nan)
            slip = 0.0
        else:
            t_row = (vt / slip) @ Jm
        # the tangent plane (mechanics/cone_contacts.py): rows B^T Jm and their drift,
        # d/dt of the touching point's velocity a + r n x alpha with n fixed
        drift = a + c.radius * np.cross(n, alpha) if c.radius > 0 else a
        rows.append((n @ J, float(n @ a), t_row, slip, rate, B.T @ Jm, B.T @ drift, B))
    return rows


@dataclass(frozen=True, eq=False)
class RobotInstant:
    """A robot's mechanics at one instant, as :meth:`ncopt.Scene.from_urdf` assembles it.

    ``outs`` follows the output contract of :meth:`ncopt.Scene.mechanics_function`
    (``C, h, Q, J, Jdot_qdot, T, slip, gap, gap_rate, mu, q, qdot``): CasADi expressions of
    the parameters (constants but for ``Q``, affine in ``g`` and the torques, and ``mu``).
    """

    name: str
    parameters: object  # Parameters
    outs: list
    contact_names: tuple
    kinds: tuple
    coordinate_names: tuple
    geometry: object
    options: dict
    description: str
    source: tuple
    #: the tangent planes (:attr:`ncopt.Scene._plane_function`'s outputs, constants)
    plane: list | None = None
    laws: tuple = ()  # per contact: its FrictionLaw in the parameters, or None (Coulomb)


def robot_instant(path, *, contacts: Sequence[FrameContact], q, v,
                  floating_base: bool = True, torques=None, gravity: float = 9.81,
                  name: str | None = None, description: str = "",
                  options: Mapping | None = None) -> RobotInstant:
    """The mechanics of a robot at one instant (see :meth:`ncopt.Scene.from_urdf`)."""
    import casadi as ca

    from .geometry import ContactGeometry

    floating_base = iv.flag("floating_base", floating_base, error=SceneError)
    contacts = list(contacts) if isinstance(contacts, Sequence) else contacts
    if not isinstance(contacts, list) or not contacts \
            or not all(isinstance(c, FrameContact) for c in contacts):
        raise SceneError("contacts must be a non-empty list of ncopt.FrameContact")
    frames = [c.frame for c in contacts]
    if len(set(frames)) != len(frames):
        raise SceneError(f"contact frames must be distinct, got {frames}")
    gravity = iv.finite_scalar("gravity", gravity, error=SceneError,
                               check=lambda x: x >= 0, requirement="non-negative")
    pin = _pinocchio()
    path = Path(path)
    model = _load_model(pin, path, floating_base)
    data = model.createData()
    q, v = _configuration(pin, model, q, v, floating_base)
    coord_names = _velocity_names(pin, model)
    M = _mass_matrix(pin, model, data, q, coord_names)
    tau = _torque_defaults(model, torques)
    model.gravity.linear = np.zeros(3)
    h = np.array(pin.nonLinearEffects(model, data, q, v), dtype=float)
    model.gravity.linear = np.array([0.0, 0.0, -1.0])
    Q1 = -np.array(pin.computeGeneralizedGravity(model, data, q), dtype=float)
    rows = _contact_rows(pin, model, data, q, v, contacts)

    mu_names = [_identifier("mu_", f) for f in frames]
    tau_names = {j: _identifier("tau_", j) for j in tau}
    taken = mu_names + ["g"] + list(tau_names.values())
    if len(set(taken)) != len(taken):
        raise SceneError(f"the parameter names {taken} collide once frame and joint names are "
                         "made identifiers; rename the frames or joints")
    defaults = {m: c.coefficient for m, c in zip(mu_names, contacts, strict=True)}
    law_names = _law_parameters(contacts)  # per contact: (slope names, breakpoint names)
    for c, (slopes, normals) in zip(contacts, law_names, strict=True):
        if slopes:
            defaults.update(zip(slopes, c.mu.slope[1:], strict=True))
            defaults.update(zip(normals, c.mu.normal, strict=True))
    extra = [n for sl, nl in law_names for n in sl + nl]
    if len(set(taken + extra)) != len(taken) + len(extra):
        raise SceneError(f"the friction-law parameter names {extra} collide with {taken}")
    defaults["g"] = gravity
    defaults.update({tau_names[j]: t for j, t in tau.items()})
    descriptions = {m: f"friction coefficient at frame {f!r}" for m, f in zip(mu_names, frames,
                                                                            strict=True)}
    descriptions["g"] = "gravity (along -z)"
    descriptions.update({p: f"torque on joint {j!r}" for j, p in tau_names.items()})
    for c, (slopes, normals) in zip(contacts, law_names, strict=True):
        descriptions.update({n: f"friction slope {i + 1} at frame {c.frame!r}"
                             for i, n in enumerate(slopes)})
        descriptions.update({n: f"friction-law breakpoint {i + 1} (normal load) at frame "
                             f"{c.frame!r}" for i, n in enumerate(normals)})
    P = Parameters(defaults, nonnegative=mu_names + ["g"] + [n for sl, _ in law_names for n in sl],
                   positive=[n for _, nl in law_names for n in nl],
                   loads=["g", *tau_names.values()], descriptions=descriptions)

    Q = ca.DM(Q1) * P["g"]
    for joint, pname in tau_names.items():
        e = np.zeros(model.nv)
        e[model.joints[model.getJointId(joint)].idx_v] = 1.0
        Q = Q + ca.DM(e) * P[pname]
    J, jd, Tt, slip, rate = (np.array([r[i] for r in rows]) for i in range(5))
    plane = [ca.SX(ca.DM(np.vstack([r[5] for r in rows]))),
             ca.SX(ca.DM(np.concatenate([r[6] for r in rows]))),
             ca.SX(ca.DM(np.hstack([r[7] for r in rows])))]
    k = len(contacts)
    outs = [ca.SX(ca.DM(M)), ca.SX(ca.DM(h)), ca.SX(Q), ca.SX(ca.DM(J)), ca.SX(ca.DM(jd)),
            ca.SX(ca.DM(Tt)), ca.SX(ca.DM(slip)), ca.SX(ca.DM(np.zeros(k))),
            ca.SX(ca.DM(rate)), ca.vertcat(*[P[m] for m in mu_names]), ca.SX(ca.DM(q)),
            ca.SX(ca.DM(v))]
    plain = {"urdf": str(path.resolve()),
             "contacts": [{"frame": c.frame, "normal": list(c.normal), "kind": c.kind,
                           "mu": c.mu if isinstance(c.mu, float) else
                           {"normal": list(c.mu.normal), "slope": list(c.mu.slope)},
                           "radius": c.radius} for c in contacts],
             "q": [float(x) for x in q], "v": [float(x) for x in v],
             "floating_base": floating_base, "torques": {j: t for j, t in tau.items()},
             "gravity": gravity, "name": name, "description": description}
    geometry = ContactGeometry(dimensions=(3,) * k, origin_given=(False,) * k)
    scene_name = name or model.name
    if not description:
        description = (f"robot {model.name!r} from {path.name} ({model.nv} degrees of freedom), "
                       f"contacts at {', '.join(frames)}")
    from .friction import FrictionLaw

    laws = tuple(None if not sl else FrictionLaw(
        normal=tuple(P[n] for n in nl), slope=(P[m],) + tuple(P[n] for n in sl))
        for m, (sl, nl) in zip(mu_names, law_names, strict=True))
    return RobotInstant(name=scene_name, parameters=P, outs=outs, laws=laws,
                        contact_names=tuple(frames), kinds=tuple(c.kind for c in contacts),
                        coordinate_names=tuple(coord_names), geometry=geometry,
                        options=dict(plain if options is None else options),
                        description=description, source=(str(_REBUILD), plain), plane=plane)


def _law_parameters(contacts) -> list:
    """Per contact, the parameter names of its friction law's further slopes and its
    breakpoints (empty for Coulomb's law)."""
    out = []
    for c in contacts:
        if isinstance(c.mu, float):
            out.append(([], []))
            continue
        m = len(c.mu.normal)
        out.append(([_identifier(f"mu{i}_", c.frame) for i in range(1, m + 1)],
                    [_identifier(f"N{i}_", c.frame) for i in range(1, m + 1)]))
    return out
