"""One contact of a scene: a body point (a vertex or a rounded body) on a fixed plane, or a
gap and a tangent written by hand.

:meth:`Contact.at` is the preferred form: ncopt derives the gap, the slip velocity and
where the reactions act from the body point and the plane's unit normal (see
:mod:`ncopt.mechanics.geometry`); ``Contact(name, gap=, tangent=)`` trusts the scene to
normalise.  :class:`ncopt.Scene` turns a list of contacts into the mechanics at the
instant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SceneError
from .contact_problem import KINDS
from .friction import FrictionLaw
from .geometry import check_unit_normal, rounded_body
from .symbolic import as_column, constant_values

__all__ = ["Contact"]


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
    mu : float, CasADi expression of the parameters, or FrictionLaw
        Coulomb friction coefficient (>= 0), or a load-dependent friction law
        (:meth:`ncopt.FrictionLaw.piecewise_linear`, entries numbers or expressions).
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
        if isinstance(self.mu, FrictionLaw):
            self.mu.check(f"contact {self.name!r}")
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
            # a NaN or infinite coordinate along a zero entry of the normal would vanish in
            # the gap n.(p - origin) (CasADi folds 0 * nan to 0): refuse it here
            if origin.is_constant() and not np.all(np.isfinite(constant_values(origin))):
                raise SceneError(f"contact {self.name!r}: the origin is not finite: "
                                 f"{constant_values(origin).tolist()}; give a point of the "
                                 "surface")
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
        mu : float, CasADi expression of the parameters, or FrictionLaw
            Coulomb friction coefficient (>= 0), or a friction force piecewise linear in
            the normal load (:class:`ncopt.FrictionLaw`).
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
            rotation at the instant, or not one to first order in q, is a SceneError; so
            is an angle that is not finite, or whose derivative in q is not, at the
            instant (a constant NaN angle would be a body that never turns).
            With ``radius=0`` it is validated and not used, so a scene may keep it when
            its radius option is 0.  **The convention cannot be checked**: a clockwise
            angle, or R transposed (world to body), is a valid orientation of a mirrored
            body, and gives the slip ``c' - r omega t`` instead of ``c' + r omega t``.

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
          ``v_t = v - n (n . v)``.  A 3D contact with friction that does not slip at
          the instant (a ball rolling) is a circular-cone contact: :meth:`Scene.problem`
          gives a :class:`~ncopt.mechanics.cone_contacts.ConeContactProblem`, whose
          rolling condition is ``d/dt v = c'' + omega' x (-r n)`` tangential (n fixed).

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
    def law(self) -> FrictionLaw | None:
        """The friction law when ``mu`` is one with breakpoints, else None (Coulomb)."""
        return self.mu if isinstance(self.mu, FrictionLaw) and not self.mu.is_constant else None

    @property
    def coefficient(self):
        """The Coulomb coefficient, or the first slope of the friction law."""
        return self.mu.slope[0] if isinstance(self.mu, FrictionLaw) else self.mu

    @property
    def dimension(self) -> int | None:
        """2 or 3 for the point form (planar, spatial); None for the direct form."""
        return None if self.point is None else int(self.point.numel())


def _is_zero(radius) -> bool:
    return isinstance(radius, int | float) and not isinstance(radius, bool) and radius == 0
