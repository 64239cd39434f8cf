"""Contacts from geometry: a vertex or a rounded body on a fixed plane (:meth:`Contact.at`).

A fixed plane with the outward unit normal n through a point ``origin``, and a body
that touches it:

* **a vertex** (``radius = 0``): the body point p(q) that touches.  Gap
  ``g = n . (p - origin)``, slip velocity the tangential part of ``dp/dt``; its normal
  acceleration ``n . p''`` contains the centripetal acceleration of that material
  point, which is right for a corner (it leaves the plane when the body turns about it).
* **a rounded body** (``radius = r > 0``): near the contact the body's surface is a
  circle (planar) or a sphere (in space) of radius r about the body-fixed point c(q),
  and the body's orientation is ``rotation`` (planar: its angle theta(q); in space:
  R(q), body to world).  The gap is the distance of the surface from the plane,
  ``g = n . (c - origin) - r``, so ``gdd = n . c''``: no centripetal term, the disk
  rolls at every speed.  The body touches at ``c - r n``; the slip velocity is that of
  the material point there, ``v = c' + omega x (-r n)``, and the reactions act there.

In the plane ``omega x (-r n) = r omega t`` with ``t = (n_y, -n_x)`` and
``omega = dtheta/dt``, so the slip is ``t . c' + r omega`` and the friction row is
``t^T dc/dq + r dtheta/dq``.  In space ``omega = vee(R' R^T)`` (world axes), linear in
qdot, and ``v = c' + r n x omega``.  The normal row ``n^T dc/dq`` is also the row of the
material point's velocity along n (``n . (omega x n) = 0``), so the reactions' virtual
work is that of forces at the touching point, as the paper's (1.1) needs.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from .._common import validate as iv
from ..errors import SceneError
from .symbolic import as_column, as_sx, check_symbols, constant_values

__all__ = ["check_unit_normal", "check_rotation", "rounded_body", "point_contact_terms",
           "ContactGeometry", "length", "length_sx"]

#: How far from 1 the length of a unit normal may be (rounding of cos/sin, decimals).
UNIT_TOL = 1e-9
#: How far from orthonormal (R^T R - I, and the symmetric part of dR/dq R^T) a rotation
#: matrix may be: the rounding of products of cos and sin.
ROTATION_TOL = 1e-9


def length(v) -> float:
    """The Euclidean length of a vector, without the underflow or overflow of its squares
    (``math.hypot``: ``np.linalg.norm((0, 1e-200))`` is 0, ``(0, 1e200)``'s is inf)."""
    return math.hypot(*np.asarray(v, dtype=float).reshape(-1).tolist())


def length_sx(v):
    """:func:`length` of a CasADi column (``hypot``, nested: no underflowing squares, so a
    slip of 1e-200 m/s has the speed 1e-200, not 0)."""
    import casadi as ca

    out = v[0]
    for i in range(1, v.numel()):
        out = ca.hypot(out, v[i])
    return out


def check_unit_normal(contact: str, n: np.ndarray, where: str = "") -> None:
    """A surface normal must be a unit vector: its scale would scale the friction."""
    n = np.asarray(n, dtype=float)
    if not np.all(np.isfinite(n)):
        raise SceneError(f"contact {contact!r}: the normal is not finite{where}: {n.tolist()}")
    size = length(n)  # (0, 1e-200) has the length 1e-200: it is not zero
    if size == 0.0:
        raise SceneError(f"contact {contact!r}: the normal is zero{where}; give the surface's "
                         "outward unit normal")
    if abs(size - 1.0) > UNIT_TOL:
        raise SceneError(f"contact {contact!r}: the normal {n.tolist()} has length "
                         f"{size:.12g}{where}, not 1; give the surface's outward unit normal "
                         "(a longer normal would scale the gap, and with it the friction)")


def check_rotation(contact: str, R: np.ndarray, dR: np.ndarray | None = None,
                   where: str = "") -> None:
    """R must be a rotation (``R^T R = I``, ``det R = 1``); with ``dR`` (9 x n, the columns
    ``vec(dR/dq_i)``), every ``dR/dq_i R^T`` must be skew, so that ``R' R^T`` is an angular
    velocity for every qdot."""
    R = np.asarray(R, dtype=float).reshape(3, 3)
    if not np.all(np.isfinite(R)):
        raise SceneError(f"contact {contact!r}: the rotation is not finite{where}")
    err = float(np.abs(R.T @ R - np.eye(3)).max())
    if err > ROTATION_TOL or np.linalg.det(R) < 0:
        raise SceneError(f"contact {contact!r}: the rotation is not a rotation matrix{where} "
                         f"(|R^T R - I| = {err:.3g}, det R = {np.linalg.det(R):.6g}); give the "
                         "body's orientation, body to world, a 3 x 3 orthonormal matrix "
                         "with det 1")
    if dR is None:
        return
    dR = np.asarray(dR, dtype=float).reshape(9, -1)
    for i in range(dR.shape[1]):
        S = dR[:, i].reshape(3, 3, order="F") @ R.T
        sym = float(np.abs(S + S.T).max())
        if not np.isfinite(sym) or sym > ROTATION_TOL * max(1.0, float(np.abs(S).max())):
            raise SceneError(f"contact {contact!r}: the rotation R(q) is not a rotation near "
                             f"the instant{where}: dR/dq_{i} R^T is not skew (its symmetric "
                             f"part is {sym:.3g}); R must stay orthonormal as q varies")


def rounded_body(contact: str, dimension: int, radius, rotation):
    """Validated ``(radius, rotation)`` of a point contact (see :meth:`Contact.at`).

    ``radius``: a float >= 0, or an SX scalar (an expression of the parameters, checked
    at every parameter point).  ``rotation``: None, or an SX scalar (the angle, planar)
    or a 3 x 3 SX matrix (in space); required when the body is rounded.
    """
    import casadi as ca

    what = f"contact {contact!r}"
    if isinstance(radius, ca.SX | ca.MX):
        r = as_sx(radius, f"{what}: radius")
        if r.numel() != 1:
            raise SceneError(f"{what}: radius must be a scalar, got shape {r.shape}")
        if r.is_constant():
            radius = float(constant_values(r)[0])
        else:
            radius = r
    if not isinstance(radius, ca.SX):
        if not isinstance(radius, numbers.Real | np.floating | np.integer) \
                or isinstance(radius, bool):
            raise SceneError(f"{what}: radius must be a finite number >= 0 or an expression "
                             f"of the parameters, got {type(radius).__name__} {radius!r}")
        radius = iv.finite_scalar(f"{what}: radius", radius, error=SceneError,
                                  check=lambda x: x >= 0, requirement="non-negative")
    if rotation is not None:
        rotation = _rotation(contact, dimension, rotation)
    rounded = isinstance(radius, ca.SX) or radius > 0
    if rounded and rotation is None:
        shape = "its angle theta(q)" if dimension == 2 else \
            "its 3 x 3 rotation matrix R(q), body to world"
        raise SceneError(f"{what}: a rounded body (radius > 0) needs its orientation: give "
                         f"rotation={shape}, so that the slip is that of the material point "
                         "that touches")
    return radius, rotation


def _rotation(contact: str, dimension: int, rotation):
    import casadi as ca

    what = f"contact {contact!r}"
    if dimension == 2:
        th = as_sx(rotation, f"{what}: rotation")
        if th.numel() != 1:
            raise SceneError(f"{what}: rotation of a planar body is its angle (a scalar "
                             f"expression of the coordinates), got shape {th.shape}")
        if th.is_constant() and not np.all(np.isfinite(constant_values(th))):
            # a NaN angle has the derivative 0: the body would silently not turn
            raise SceneError(f"{what}: the rotation (the body's angle) is not finite: "
                             f"{float(constant_values(th)[0])!r}")
        return th
    if isinstance(rotation, list | tuple):
        rows = [as_column(row, f"{what}: rotation") for row in rotation]
        if len(rows) != 3 or any(r.numel() != 3 for r in rows):
            raise SceneError(f"{what}: rotation must be a 3 x 3 matrix (body to world)")
        R = ca.horzcat(*rows).T
    else:
        if isinstance(rotation, np.ndarray) and not np.isrealobj(rotation):
            # np.asarray(..., float) would drop the imaginary part with a mere warning
            raise SceneError(f"{what}: rotation must be a real 3 x 3 matrix, got dtype "
                             f"{rotation.dtype}")
        R = as_sx(np.asarray(rotation, dtype=float) if isinstance(rotation, np.ndarray)
                  else rotation, f"{what}: rotation")
    if R.shape != (3, 3):
        raise SceneError(f"{what}: rotation must be a 3 x 3 matrix (body to world), got shape "
                         f"{R.shape}")
    if R.is_constant():
        check_rotation(contact, constant_values(R).reshape(3, 3, order="F"))
    return R


def is_rounded(radius) -> bool:
    import casadi as ca

    return isinstance(radius, ca.SX) or radius > 0


def point_contact_terms(c, q, qd, instant, allowed, parameters):
    """Gap, friction-direction row, slip and the quantities to check of a point contact.

    Returns ``(gap, t_row, slip, checks, plane)``; ``checks`` is a list of ``(what, expr)``,
    expressions of the parameters at the instant, for :class:`ContactGeometry`:
    ``"normal"`` (a normal that depends on the parameters), ``"radius"`` (a radius that
    does), ``"angle"`` (theta and ``d theta/dq``, a rounded body in the plane: finite) and
    ``"rotation"`` (R and ``d vec(R)/dq``, a rounded body in space), and for the zero
    rule (:func:`ncopt.mechanics.instant.negligible`) ``"gap terms"`` (with an origin:
    ``n_k p_k``, ``n_k origin_k`` and r, the terms of the gap) and ``"slip rows"`` (in
    space: ``B^T Jv``, whose columns times qdot are the slip's vector terms).
    ``plane`` (3D only, else None) is ``(B^T Jv, B)``: the rows of the touching material
    point's velocity along the tangent basis ``B = [t1 t2]`` of n
    (:func:`ncopt.mechanics.cone_contacts.tangent_basis`), for a contact at rest.
    """
    import casadi as ca

    what = f"contact {c.name!r}"
    p = c.point
    check_symbols(p, allowed, f"{what}: point")
    n_raw = c.normal
    check_symbols(n_raw, list(parameters), f"{what}: normal (the surface is a fixed plane, "
                  "so its normal may depend on the parameters only)")
    checks = [] if n_raw.is_constant() else [("normal", n_raw)]
    n = n_raw / length_sx(n_raw)  # removes the rounding of a unit normal's length
    r = c.radius
    rounded = is_rounded(r)
    if isinstance(r, ca.SX):
        check_symbols(r, list(parameters), f"{what}: radius (a length, so it may depend on "
                      "the parameters only)")
        checks.append(("radius", r))
    if c.rotation is not None:
        q_params = [q[i] for i in range(q.numel())] + list(parameters)
        check_symbols(c.rotation, q_params, f"{what}: rotation (the body's orientation, an "
                      "expression of the coordinates and parameters)")
    if c.origin is None:
        # the plane through the touching point at the instant: closed by construction
        gap = ca.dot(n, p - ca.substitute(p, *instant))
    else:
        check_symbols(c.origin, list(parameters), f"{what}: origin (a fixed point of the "
                      "surface, so it may depend on the parameters only)")
        gap = ca.dot(n, p - c.origin) - (r if rounded else 0)
        # the terms the gap is the sum of, for the zero rule (ContactGeometry.check)
        checks.append(("gap terms", ca.substitute(ca.vertcat(
            ca.times(n, p), ca.times(n, c.origin), r if rounded else 0), *instant)))
    Jp = ca.jacobian(p, q)
    vp = ca.mtimes(Jp, qd)
    planar = p.numel() == 2
    t = ca.vertcat(n[1], -n[0]) if planar else None
    if rounded:
        if planar:
            dth = ca.jacobian(c.rotation, q)
            omega = ca.mtimes(dth, qd)
            vp = vp + r * omega * t  # omega x (-r n) = r omega t
            checks.append(("angle", ca.substitute(ca.vertcat(c.rotation, dth.T), *instant)))
        else:
            R = c.rotation
            Rd = ca.reshape(ca.jtimes(ca.vec(R), q, qd), 3, 3)
            W = ca.mtimes(Rd, R.T)  # [omega]x, world axes; its skew part (rounding)
            omega = 0.5 * ca.vertcat(W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1])
            vp = vp + r * ca.cross(n, omega)  # omega x (-r n)
            checks.append(("rotation", ca.substitute(
                ca.vertcat(ca.vec(R), ca.vec(ca.jacobian(ca.vec(R), q))), *instant)))
        Jv = ca.jacobian(vp, qd)
    else:
        Jv = Jp
    if planar:
        t_row = ca.mtimes(t.T, Jv)
        slip = ca.mtimes(t_row, qd)
        plane = None
    else:
        vt = vp - n * ca.dot(n, vp)
        slip = length_sx(vt)
        # 0/0 (NaN) when the point does not slip: no direction, never a silent zero
        t_row = ca.mtimes(vt.T, Jv) / slip
        # the tangent plane's rows (t1, t2 of n): the circular cone of a contact at rest
        from .cone_contacts import tangent_basis

        basis = tangent_basis(n)
        plane = (ca.mtimes(basis.T, Jv), basis)
        # the slip's vector terms (columns of B^T Jv times qdot), for the zero rule
        checks.append(("slip rows", ca.substitute(plane[0], *instant)))
    return gap, t_row, slip, checks, plane


@dataclass(frozen=True)
class ContactGeometry:
    """What the point form of the contacts needs checked at each parameter point."""

    dimensions: tuple[int | None, ...]
    origin_given: tuple[bool, ...]
    #: p -> the quantities of ``items``, at the instant
    checks: object = None
    #: ``(what, contact index)`` per output of ``checks`` (see :func:`point_contact_terms`)
    items: tuple[tuple[str, int], ...] = ()

    @classmethod
    def of(cls, name, contacts, checks, parameters) -> ContactGeometry | None:
        """The geometry of ``contacts`` (``checks``: per contact, from
        :func:`point_contact_terms`); its quantities are checked at the defaults now."""
        import casadi as ca

        if all(c.point is None for c in contacts):
            return None
        items = tuple((w, j) for j, cj in enumerate(checks) for w, _ in cj)
        exprs = [e for cj in checks for _, e in cj]
        fn = ca.Function(f"{name}_geometry", [parameters.vector()], exprs) if exprs else None
        geometry = cls(dimensions=tuple(c.dimension for c in contacts),
                       origin_given=tuple(c.origin is not None for c in contacts),
                       checks=fn, items=items)
        defaults = parameters.defaults
        geometry.check_values(tuple(c.name for c in contacts),
                              np.array([defaults[k] for k in parameters.names], dtype=float),
                              " at the default parameters")
        return geometry

    def check_values(self, names, pv, where: str) -> dict:
        """Normals of unit length, radii >= 0 and rotations orthonormal at ``pv``; returns
        the terms at ``pv`` (``{(what, j): values}`` for ``"gap terms"`` and ``"slip
        rows"``, see :func:`point_contact_terms`)."""
        if self.checks is None:
            return {}
        terms = {}
        for (what, j), value in zip(self.items, self.checks.call([pv]), strict=True):
            value = np.array(value, dtype=float).reshape(-1, order="F")
            if what in ("gap terms", "slip rows"):
                terms[what, j] = value
            elif what == "normal":
                check_unit_normal(names[j], value, where)
            elif what == "radius":
                if not (np.isfinite(value[0]) and value[0] >= 0):
                    raise SceneError(f"contact {names[j]!r}: the radius must be a finite "
                                     f"number >= 0{where}, got {value[0]:g}")
            elif what == "angle":
                if not np.all(np.isfinite(value)):
                    raise SceneError(f"contact {names[j]!r}: the rotation (the body's angle) "
                                     f"or its derivative in q is not finite{where}: "
                                     f"{value.tolist()}")
            else:
                check_rotation(names[j], value[:9].reshape(3, 3, order="F"),
                               value[9:].reshape(-1, 9).T, where)
        return terms

    def check(self, names, pv, out, parameters, *, cone: bool = False) -> list:
        """Refuse what the point form cannot model here; return ``out`` ready for reduction.

        The gaps and the 3D slips of point contacts are decided here, by the zero rule
        :func:`ncopt.mechanics.instant.negligible`, and set to exactly 0 when zero: a gap
        ``n . (p - origin) - r`` against its terms ``n_k p_k``, ``n_k origin_k``, ``r``
        and the coordinates' parts ``J_ji q_i`` (a plane through the touching point is
        closed by construction); the slip speed ``|v_t|`` of a 3D contact against the
        lengths ``|B^T Jv_i qdot_i|`` of its vector terms (the tangent-plane rows
        ``B^T Jv`` times qdot, column by column).  A frame of a URDF comes with its slip
        decided (:mod:`ncopt.mechanics.urdf`: exactly 0 at rest).  Planar slips are
        decided with the others (:func:`ncopt.mechanics.instant.instant_fields`).

        ``cone``: the scene has the tangent planes of its 3D contacts, so a 3D contact at
        rest with friction is a circular-cone contact (:mod:`ncopt.mechanics.cone_contacts`),
        not refused; its friction row is then zero like a frictionless one's."""
        from .instant import gap_terms, lost_terms, negligible, refuse_lost, vector_terms

        _, _, _, J, _, Tt, v, g, _, mu, q_at, qd_at = out[:12]
        terms = self.check_values(names, pv, f" at {dict(parameters)}")
        coordinates = gap_terms(J, q_at)
        qd_at = qd_at.reshape(-1)
        Tt, g = Tt.copy(), g.copy()
        for j, name in enumerate(names):
            if self.dimensions[j] is None:
                continue  # a contact given by its gap: decided with the others
            if self.origin_given[j] and not negligible(g[j, 0], np.concatenate(
                    [terms[("gap terms", j)], coordinates[j]])):
                raise SceneError(f"contact {name!r}: the contact point is not on its surface at "
                                 f"the given state: n.(p - origin) = {g[j, 0]:.6g} (minus the "
                                 "radius for a rounded body; the origin must be a point of the "
                                 "surface; leave it out to put the surface through the point)")
            g[j, 0] = 0.0
            if self.dimensions[j] != 3:
                continue
            rows = terms.get(("slip rows", j))
            lengths = () if rows is None else vector_terms(rows.reshape(2, -1, order="F"),
                                                           qd_at)
            if negligible(v[j, 0], lengths):
                if mu[j, 0] != 0 and v[j, 0] == 0 and rows is not None and lost_terms(
                        rows.reshape(2, -1, order="F"), qd_at):
                    refuse_lost(name, rows.reshape(2, -1, order="F"), qd_at)
                if mu[j, 0] != 0 and not cone:
                    raise SceneError(
                        f"contact {name!r} does not slip at the given state (slip speed "
                        f"{v[j, 0]:.3g}) while mu = {mu[j, 0]:g}: sticking in 3D needs the "
                        "circular friction cone, which ncopt does not model (sticking "
                        "contacts are planar only); give the contact a sliding velocity")
                Tt[j] = 0.0  # frictionless or in the cone: no sliding direction
                v[j, 0] = 0.0
        out[7] = g
        out[5] = Tt
        if len(out) > 12:
            # Tdot qdot serves sticking contacts only, which are planar; for a 3D contact the
            # slip direction of the instant is not a fixed row (and is NaN at zero slip).
            Td = out[12].copy()
            Td[[j for j, d in enumerate(self.dimensions) if d == 3]] = 0.0
            out[12] = Td
        return out
