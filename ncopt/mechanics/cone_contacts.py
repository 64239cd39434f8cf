"""3D contacts at rest with isotropic Coulomb friction: the circular cone, from a scene.

A 3D point contact (:meth:`ncopt.Contact.at` with a 3-entry point, a rounded body
included, or an :class:`ncopt.FrameContact`) whose touching material point does not
slip at the instant and has friction sticks or starts to slip: its tangential reaction
``T`` (two components along an orthonormal basis ``t1, t2`` of its tangent plane, see
:func:`tangent_basis`) is an unknown of the circular cone ``|T| <= mu N``

* stick: ``a_t = 0`` (the tangential acceleration of the touching point), ``|T| <= mu N``;
* slip: ``T = -mu N a_t / |a_t|`` (maximal dissipation, the direction unknown);
* open: ``N = 0``, ``T = 0``, as for every unilateral contact.

Contacts that slide keep the paper's form (friction ``-mu |N| v_t/|v_t|``), planar
scenes keep their LCP pairs.  A scene with a 3D contact at rest gives a
:class:`ConeContactProblem` (from :meth:`ncopt.Scene.problem`), reduced to contact space
with two tangent rows per such contact (the same reduction as every problem,
:func:`ncopt.mechanics.reduction.reduce_mechanics`, computed exactly for the floats'
values)::

    a = W r + H |N| + c,   a = (gdd, a_t),   r = (N, T),
    W = Jf C^-1 Jf^T,  H = -Jf C^-1 T_s^T diag(mu_j sign v_j),  c = Jf C^-1 (Q - h) + bias,

``Jf = [J; B_1^T Jv_1; ...]`` (normal rows, then the tangent-plane rows of the contacts at
rest), and the generalized accelerations ``qdd = C^-1 (Jf^T r - T_s^T D |N| + Q - h)``.
:func:`ncopt.solve` sends it to the circular-cone solver
(:func:`ncopt.solvers.circular_cone.solve_cone`), or with ``friction="pyramid"`` to the
LCP of a pyramid with ``edges`` generators for every existing method; see
:mod:`ncopt.solvers.cone_route` for what is proven.

The tangential acceleration of the touching point is the time derivative of the
expression of its velocity with the normal held fixed, ``d/dt (B^T Jv qdot) = B^T Jv qdd
+ d(B^T Jv qdot)/dq qdot``: for a rolling ball this is ``c'' + alpha x (-r n)``, the
condition that it keeps rolling (not the material point's ``omega x (omega x ...)``).

References
----------
Ivanov (2003), (1.4)-(1.6); Pfeiffer and Glocker (1996); J. R. Frisvad, "Building an
orthonormal basis from a 3D unit vector without normalization", J. Graphics Tools 16
(2012), with the sign fix of T. Duff et al., JCGT 6 (2017) (:func:`tangent_basis`).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .._common.frozen import FrozenMapping
from ..errors import ProblemError, SceneError
from ..lcp.arithmetic import EXACT, Numbers

__all__ = ["tangent_basis", "tangent_basis_values", "ConeContactProblem", "cone_problem",
           "sticking_3d"]


def tangent_basis(n):
    """``B = [t1 t2]`` (3 x 2, CasADi): an orthonormal basis of the plane normal to the
    unit vector n, with ``(t1, t2, n)`` right-handed, smooth except where ``n_z`` changes
    sign (Duff et al.'s branchless form).  For ``n = (0, 0, 1)``: ``t1 = x``, ``t2 = y``;
    for ``n = (-sin a, 0, cos a)`` (a slope rising along x): ``t1 = (cos a, 0, sin a)``
    (up the slope), ``t2 = y``."""
    import casadi as ca

    s = ca.if_else(n[2] >= 0, 1, -1)
    a = -1 / (s + n[2])
    b = n[0] * n[1] * a
    t1 = ca.vertcat(1 + s * n[0] ** 2 * a, s * b, -s * n[0])
    t2 = ca.vertcat(b, s + n[1] ** 2 * a, -n[1])
    return ca.horzcat(t1, t2)


def tangent_basis_values(n) -> np.ndarray:
    """:func:`tangent_basis` in floats (3 x 2) of a unit 3-vector."""
    n = np.asarray(n, dtype=float)
    s = 1.0 if n[2] >= 0 else -1.0
    a = -1.0 / (s + n[2])
    b = n[0] * n[1] * a
    return np.array([[1 + s * n[0] ** 2 * a, b], [s * b, s + n[1] ** 2 * a],
                     [-s * n[0], -n[1]]])


@dataclass(frozen=True, eq=False)
class ConeContactProblem:
    """The fundamental problem at an instant with 3D contacts at rest (module notes).

    Made by :meth:`ncopt.Scene.problem` (through :func:`cone_problem`); frozen data.

    Attributes
    ----------
    kinds, contact_names : tuple of str
    sticking : tuple of int
        The 3D contacts at rest with friction (the circular cone), increasing.
    mechanics : mapping
        Floats at the instant: ``C, h, Q, J, Jdot_qdot, T, slip, mu, q, qdot`` (as for
        :class:`ncopt.ContactProblem`; rows of T at sticking contacts are 0) and
        ``plane`` (2 s x n: the tangent-plane rows ``B_u^T Jv``), ``plane_dot_qdot``
        (2 s), ``basis`` (s x 3 x 2, world axes).
    load_forces : mapping
        ``dQ / d(load parameter)`` (n entries each).
    """

    kinds: tuple
    contact_names: tuple
    sticking: tuple
    mechanics: Mapping = field(repr=False)
    scene: str = ""
    parameters: Mapping = field(default_factory=dict)
    coordinate_names: tuple | None = None
    load_forces: Mapping = field(default_factory=dict, repr=False)

    @property
    def k(self) -> int:
        return len(self.kinds)

    @property
    def mu(self) -> np.ndarray:
        """Friction coefficients of the sticking contacts."""
        return self.mechanics["mu"][list(self.sticking)]

    @property
    def pair_names(self) -> tuple:
        """The contact names (the cone has no complementary pairs)."""
        return tuple(self.contact_names)

    @property
    def basis(self) -> np.ndarray:
        """``(s, 3, 2)``: each sticking contact's ``[t1 t2]`` in world axes."""
        return self.mechanics["basis"]

    def _cache(self, key, build):
        cache = self.__dict__.setdefault("_cached", {})
        if key not in cache:
            cache[key] = build()
        return cache[key]

    def space(self, numbers: Numbers = EXACT):
        """``(W, H, c)`` of ``a = W r + H |N| + c`` (module notes), exactly by default:
        the reduction of the floats' exact values (C made symmetric)."""
        return self._cache(("space", numbers.name), lambda: self._reduce(numbers)[:3])

    def accelerations_map(self, numbers: Numbers = EXACT):
        """``(X, Y, z)`` with ``qdd = X r + Y |N| + z`` (module notes)."""
        return self._cache(("qdd", numbers.name), lambda: self._reduce(numbers)[3])

    def _reduce(self, nb: Numbers):
        from .reduction import reduce_mechanics

        key = ("reduced", nb.name)
        cache = self.__dict__.setdefault("_cached", {})
        if key in cache:
            return cache[key]
        m = self.mechanics
        k, s = self.k, len(self.sticking)
        C = nb.array(m["C"])
        C = (C + C.T) / 2
        h, Q, J, T = (nb.array(m[x]) for x in ("h", "Q", "J", "T"))
        plane = nb.array(m["plane"]) if s else nb.zeros((0, J.shape[1]))
        # the reduction carries "tangent rows" by index: the k friction rows of the
        # sliding contacts, then the 2 s rows of the tangent planes as the carried ones
        Tx = np.concatenate([T, plane]) if s else T
        Tdx = np.concatenate([nb.zeros(k), nb.array(m["plane_dot_qdot"])]) if s \
            else nb.zeros(k)
        stuck = np.abs(m["slip"]) == 0
        mu = nb.array(m["mu"])
        W, H, c = reduce_mechanics(C[None], h[None], J[None], nb.array(m["Jdot_qdot"])[None],
                                   Tx[None], Tdx[None], m["slip"][None], stuck[None], Q[None],
                                   mu[None], tangents=range(k, k + 2 * s), numbers=nb)
        Jf = np.concatenate([J, plane]) if s else J
        d = mu * nb.array(np.where(stuck, 0.0, np.sign(m["slip"])))
        sol = nb.solve(C, np.concatenate([Jf.T, T.T * d[None, :], (Q - h)[:, None]], axis=1))
        r = Jf.shape[0]
        X, Y, z = sol[:, :r], -sol[:, r:r + k], sol[:, r + k]
        cache[key] = (W[0], H[0], c[0], (X, Y, z))
        return cache[key]

    def cone_data(self) -> dict:
        """What the circular-cone solver needs, exact: ``W, H, c, kinds, sticking, mu,
        names, outputs`` (outputs: ``{"accelerations": (X, Y, z)}`` when the problem has
        coordinates)."""
        W, H, c = self.space(EXACT)
        return {"W": W, "H": H, "c": c, "kinds": self.kinds, "sticking": self.sticking,
                "mu": tuple(EXACT.array(self.mu)), "names": self.contact_names,
                "outputs": {"accelerations": self.accelerations_map(EXACT)}}

    def world_direction(self, u: int, d) -> np.ndarray:
        """The world vector ``t1 d_1 + t2 d_2`` of sticking contact number u (floats)."""
        return self.basis[u] @ np.asarray(d, dtype=float)

    def with_forces(self, Q) -> ConeContactProblem:
        """The same instant with other applied generalized forces Q (n entries)."""
        from .._common import validate as iv

        Q = iv.real_vector("Q", Q, self.mechanics["C"].shape[0])
        mech = dict(self.mechanics)
        mech["Q"] = iv.readonly(np.array(Q, dtype=float))
        return ConeContactProblem(kinds=self.kinds, contact_names=self.contact_names,
                                  sticking=self.sticking, mechanics=FrozenMapping(mech),
                                  scene=self.scene, parameters=self.parameters,
                                  coordinate_names=self.coordinate_names,
                                  load_forces=self.load_forces)

    def labels(self) -> dict:
        """Names for the vectors of a solution (printing and JSON)."""
        names = list(self.contact_names)
        out = {"reactions": names, "gap_accelerations": names}
        if self.coordinate_names is not None:
            out["accelerations"] = list(self.coordinate_names)
        return out

    @functools.cached_property
    def _view(self):
        from ..lcp.view import Criterion, ProblemView

        return ProblemView(self, "cone", cone=self, criterion=Criterion.PHYSICAL,
                           identify_by_physics=True)

    def problem_view(self):
        """This problem as a :class:`ncopt.ProblemView` (kind ``"cone"``: no pairs of
        (2.3); :func:`ncopt.solve` routes it by ``view.cone``)."""
        return self._view

    def __getstate__(self):
        import dataclasses

        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def __setstate__(self, state):
        self.__dict__.update(state)


def cone_problem(*, scene, parameters, contact_names, kinds, coordinate_names, C, h, Q, J,
                 Jdot_qdot, T, slip, gap, gap_rate, mu, q, qdot, plane, plane_dot_qdot,
                 basis, sticking, dimensions, load_forces=None) -> ConeContactProblem:
    """A :class:`ConeContactProblem` from the mechanics at the instant (floats).

    ``plane`` (2 k x n), ``plane_dot_qdot`` (2 k) and ``basis`` (3 x 2 k) hold the tangent
    planes of every contact (zero for those without one); ``sticking`` the 3D contacts
    at rest with friction; ``dimensions`` per contact (2, 3 or None).
    """
    from .._common import validate as iv
    from .instant import check_lost_gap, check_mass_range, gap_terms, negligible, rate_terms

    n = len(coordinate_names)
    C = iv.square_matrix("mass matrix C", C, n, error=SceneError)
    try:
        np.linalg.cholesky(C)
    except np.linalg.LinAlgError:
        check_mass_range(C, coordinate_names, parameters)  # underflowed masses, by name
        raise SceneError(f"mass matrix C is not positive definite at {dict(parameters)}") \
            from None
    arrays = {"h": h, "Q": Q, "J": J, "Jdot_qdot": Jdot_qdot, "slip": slip, "mu": mu,
              "q": q, "qdot": qdot, "gap": gap, "gap_rate": gap_rate}
    for label, arr in arrays.items():
        arr = np.asarray(arr, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise SceneError(f"{label} is not finite at {dict(parameters)}")
        arrays[label] = arr
    slip = arrays["slip"].copy()
    T = np.array(T, dtype=float)
    # the zero rule, each value against its terms (as instant_fields): the rows of J and T
    # times qdot, the gap's J_ji q_i; a 3D contact's slip comes decided (0 at rest, its
    # row 0: ContactGeometry.check), so only the planar ones are decided here
    closed = negligible(arrays["gap"], gap_terms(arrays["J"], arrays["q"]))
    sustained = negligible(arrays["gap_rate"],
                           rate_terms(arrays["J"], arrays["qdot"], arrays["gap_rate"]))
    with np.errstate(invalid="ignore"):
        resting = negligible(slip, rate_terms(T, arrays["qdot"], slip))
    resting = np.where(np.equal(dimensions, 3), slip == 0, resting)
    for j, name in enumerate(contact_names):
        check_lost_gap(name, arrays["J"][j], arrays["gap"][j], arrays["gap_rate"][j],
                       arrays["q"], arrays["qdot"])
        if not closed[j]:
            raise SceneError(f"contact {name!r} is not closed at the given state (gap "
                             f"{arrays['gap'][j]:.3g}); ncopt treats active contacts only")
        if not sustained[j]:
            raise SceneError(f"contact {name!r} is opening or closing at the given state (gap "
                             f"rate {arrays['gap_rate'][j]:.3g}); sustained contact needs 0")
        if arrays["mu"][j] < 0:
            raise SceneError(f"contact {name!r}: friction coefficient mu must be "
                             f"non-negative, got {arrays['mu'][j]}")
        if resting[j]:
            slip[j] = 0.0
            T[j] = 0.0
            if arrays["mu"][j] > 0 and dimensions[j] != 3:
                raise SceneError(
                    f"contact {name!r} is planar (or given by its gap) and sticks, in a scene "
                    "whose 3D contacts at rest use the circular cone: planar sticking "
                    "contacts and circular cones are not modelled in one scene")
    if not np.all(np.isfinite(T)):
        raise SceneError(f"a friction row is not finite at {dict(parameters)}")
    S = list(sticking)
    plane = np.asarray(plane, dtype=float).reshape(-1, n)
    rows = [r for j in S for r in (2 * j, 2 * j + 1)]
    basis = np.asarray(basis, dtype=float).reshape(3, -1)
    mech = {"C": C, "h": arrays["h"], "Q": arrays["Q"], "J": arrays["J"],
            "Jdot_qdot": arrays["Jdot_qdot"], "T": T, "slip": slip, "mu": arrays["mu"],
            "q": arrays["q"], "qdot": arrays["qdot"], "plane": plane[rows],
            "plane_dot_qdot": np.asarray(plane_dot_qdot, dtype=float).reshape(-1)[rows],
            "basis": np.array([basis[:, 2 * j:2 * j + 2] for j in S]).reshape(len(S), 3, 2)}
    for key in ("plane", "plane_dot_qdot"):
        if not np.all(np.isfinite(mech[key])):
            raise SceneError(f"the tangent planes of the contacts at rest are not finite at "
                             f"{dict(parameters)}")
    mech = FrozenMapping({key: iv.readonly(np.array(v, dtype=float)) for key, v in mech.items()})
    forces = FrozenMapping({str(name): iv.readonly(np.asarray(v, dtype=float).reshape(-1))
                            for name, v in dict(load_forces or {}).items()})
    if not S:
        raise ProblemError("cone_problem needs at least one sticking 3D contact")
    prob = ConeContactProblem(kinds=tuple(kinds), contact_names=tuple(contact_names),
                              sticking=tuple(S), mechanics=mech, scene=scene,
                              parameters=FrozenMapping(dict(parameters)),
                              coordinate_names=tuple(coordinate_names), load_forces=forces)
    check_space_range(prob)
    return prob


def check_space_range(prob: ConeContactProblem) -> None:
    """Refuse, naming the contact, the term and the masses or loads (the planar path's
    message, :func:`ncopt.mechanics.instant.range_error`), an instant whose exact
    contact-space entry ``W``, ``H`` or ``c`` is beyond the float range (e.g. G = 1/m at
    a subnormal mass m): the circular-cone solver searches in floats.  The float
    reduction decides when the exact one is needed (an overflow there may be an
    intermediate's only; the exact space is cached for the solver)."""
    from ..lcp.arithmetic import FLOAT
    from ..lcp.exact import to_float
    from .instant import range_error
    from .rigorous_scene import magnitude

    with np.errstate(all="ignore"):
        floats = prob.space(FLOAT)
    if all(np.isfinite(a).all() for a in floats):
        return
    k = prob.k
    for label, exact in zip(("W", "H", "c"), prob.space(EXACT), strict=True):
        for idx, v in np.ndenumerate(exact):
            if math.isfinite(to_float(v)):
                continue
            row, col = idx[0], idx[-1]
            normal = row < k
            contact = prob.contact_names[row if normal else prob.sticking[(row - k) // 2]]
            term = {"W": ("G" if col < k else "W_TN") if normal
                    else ("W_TN" if col < k else "W_TT"),
                    "H": "H" if normal else "H_T", "c": "c" if normal else "c_T"}[label]
            raise range_error(contact, term, normal, magnitude(v), prob.mechanics["C"],
                              prob.parameters, f"the applied forces Q = "
                              f"{prob.mechanics['Q'].tolist()}")


def sticking_3d(dimensions, slip, mu) -> tuple:
    """The 3D contacts at rest with friction: their slip, decided by the zero rule
    (:meth:`ncopt.mechanics.geometry.ContactGeometry.check`, the URDF rows), is 0."""
    return tuple(j for j, d in enumerate(dimensions) if d == 3 and slip[j] == 0 and mu[j] > 0)
