"""The contact space of many grid points at once, from one batched CasADi call."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...mechanics.instant import negligible, slip_terms
from ...mechanics.reduction import reduce_mechanics, scaled_min_eigenvalue

__all__ = ["ContactSpace", "Points", "unique_rows"]


#: Outputs of Scene.mechanics_function() (ncopt.mechanics.reduction.MECHANICS_OUTPUTS):
#: C, h, Q, J, Jdot_qdot, T, v, g, gdot, mu, q, qdot (and optionally Tdot_qdot).
_MECH = ("C", "h", "Q", "J", "Jdot_qdot", "T", "v", "g", "gdot", "mu", "q", "qdot",
         "Tdot_qdot")
#: The outputs that may vary from point to point: applied forces and friction.
_PER_POINT = ("Q", "mu")


class ContactSpace:
    """Contact space at many parameter points, by the one reduction of ncopt.mechanics.reduction.

    For a scene with mechanics, its CasADi function (C, h, Q, J, ...) is evaluated in one
    batched call (``Function.map``) at each distinct combination of the grid parameters
    that enter non-affinely; friction coefficients and loads enter only Q and mu, and
    affinely: their values and Jacobians are evaluated once per combination and the
    points are filled in with numpy.  Scenes given in contact space (G, H, c) are
    treated the same way with their own function.
    """

    def __init__(self, scene, grid_names: tuple[str, ...]):
        import casadi as ca

        self.scene = scene
        self.k = scene.k
        names = scene.parameter_set.names
        p = ca.SX.sym("p", len(names))
        self.mechanics = scene.has_mechanics
        self.three: list[int] = []
        if self.mechanics:
            outs = list(scene.mechanics_function()(p))
            self.labels = _MECH[:len(outs)]
            # the 3D contacts' tangent-plane rows: their slips' vector terms (zero rule)
            dims, planes = scene.tangent_planes()
            self.three = [j for j, d in enumerate(dims) if d == 3] \
                if planes is not None else []
            if self.three:
                outs.append(planes(p)[0])
                self.labels += ("plane",)
            per_point = [outs[self.labels.index(n)] for n in _PER_POINT]
            fixed = [o for n, o in zip(self.labels, outs, strict=True) if n not in _PER_POINT]
        else:
            outs = list(scene.contact_space_function()(p))
            self.labels = ("G", "H", "c")
            per_point, fixed = outs, []
        self.shapes = [o.shape for o in outs]
        vary = ca.vertcat(*[ca.vec(o) for o in per_point])
        fixed_v = ca.vertcat(*[ca.vec(o) for o in fixed]) if fixed else ca.SX(0, 1)
        grid_idx = [names.index(n) for n in grid_names]
        affine = [i for i in grid_idx if not ca.depends_on(fixed_v, p[i])
                  and not ca.depends_on(ca.jacobian(vary, p[i]), p[i])]
        if affine:
            pa = ca.vertcat(*[p[i] for i in affine])
            if ca.depends_on(ca.jacobian(vary, pa), pa):
                affine = []
        self.affine = affine
        self.other = [i for i in grid_idx if i not in affine]
        pa = ca.vertcat(*[p[i] for i in affine]) if affine else ca.SX(0, 1)
        self.fn = ca.Function("contact_space_batch", [p], outs + [ca.jacobian(vary, pa)])
        self.n_vary = vary.numel()

    @property
    def single_base(self) -> bool:
        """Every grid parameter enters affinely (friction, loads) and the mechanics are
        those of one base point: the mapping is affine in the grid (see ``_affine``)."""
        return self.mechanics and not self.other

    def evaluate(self, P: np.ndarray, *, reduce: bool = True):
        """``P``: (n_params, N) parameter vectors -> a :class:`Points` of the chunk
        (without W, H, c unless ``reduce``: sticking, validity and mu only)."""
        N = P.shape[1]
        base = P.copy() if self.other else P[:, :1].copy()
        base[self.affine] = 0.0
        if self.other:
            uniq, inverse = unique_rows(base[self.other].T)
            first = np.zeros(len(uniq), dtype=int)
            first[inverse[::-1]] = np.arange(N)[::-1]
            at = base[:, first]
        else:
            inverse = np.zeros(N, dtype=int)
            at = base[:, :1]
        m = at.shape[1]
        fn = self.fn.map(m) if m > 1 else self.fn
        res = fn(at)
        # map() concatenates the outputs of the m calls horizontally
        vals = {lab: np.array(res[i], dtype=float).reshape(r, m, c).transpose(1, 0, 2)
                for i, (lab, (r, c)) in enumerate(zip(self.labels, self.shapes, strict=True))}
        na = len(self.affine)
        jac = np.array(res[len(self.labels)], dtype=float).reshape(self.n_vary, m, na)
        varying = [lab for lab in self.labels if lab in _PER_POINT or not self.mechanics]
        flat = np.concatenate([vals[lab].transpose(0, 2, 1).reshape(m, -1) for lab in varying],
                              axis=1)  # column-major vec(), as ca.vec
        if m == 1:  # one base point: the affine part, one output at a time (numpy's
            # matmul of a tall (N, na) by a small block is many times slower)
            if na:
                # without the reduction only mu is read (sticking, structure): the
                # other outputs' columns stay 0
                start = 0 if reduce or not self.mechanics else \
                    flat.shape[1] - vals["mu"].shape[1] * vals["mu"].shape[2]
                cols = np.zeros((flat.shape[1], N))
                for lab in range(start, flat.shape[1]):
                    cols[lab] = flat[0, lab]
                    for a, row in enumerate(self.affine):
                        if jac[lab, 0, a] != 0:
                            cols[lab] += jac[lab, 0, a] * P[row]
                pts = cols.T
            else:
                pts = np.broadcast_to(flat[0], (N, flat.shape[1]))
        else:
            pts = flat[inverse]
            if na:
                pts = pts + np.einsum("lpa,ap->pl", jac[:, inverse, :], P[self.affine])
        per_point, off = {}, 0
        for lab in varying:
            r, c = vals[lab].shape[1:]
            per_point[lab] = pts[:, off:off + r * c].reshape(N, c, r).transpose(0, 2, 1)
            off += r * c
        if not self.mechanics:
            return Points(W=per_point["G"], H=per_point["H"], c=per_point["c"][:, :, 0],
                           sticking=np.zeros(N, dtype=bool), invalid=np.zeros(N, dtype=bool))
        Q, mu = per_point["Q"][:, :, 0], per_point["mu"][:, :, 0]
        qd = vals["qdot"][:, :, 0]
        slip = vals["v"][:, :, 0]
        # the zero rule of Scene.problem, by its function (slip_terms): each slip against
        # its terms T_ji qdot_i and the remainder, a 3D contact's against the lengths of
        # its vector terms |B^T Jv_i qdot_i|; an exact 0 is zero, its row NaN or not (a 3D
        # contact at rest, or a URDF frame, whose slip comes decided)
        with np.errstate(invalid="ignore"):
            stuck = negligible(slip, slip_terms(vals["T"], qd, slip, self.three,
                                                vals.get("plane")))
        # a 3D contact at rest has no slip direction (its friction row is 0/0): it is
        # a circular-cone contact when it has friction, decided per point like sticking
        vals["T"][stuck] = 0.0
        if m == 1:  # contacts at rest are the same at every point
            rest = np.flatnonzero(stuck[0])
            sticking = (mu[:, rest] > 0).any(axis=1) if rest.size else np.zeros(N, dtype=bool)
        else:
            sticking = (stuck[inverse] & (mu > 0)).any(axis=1)
        has_tdqd = "Tdot_qdot" in vals
        Tdqd = vals["Tdot_qdot"][:, :, 0] if has_tdqd else np.zeros_like(slip)
        # a sticking contact while the system moves needs Tdot qdot (scene.problem refuses)
        invalid = sticking & (qd != 0).any(axis=1)[inverse] if not has_tdqd else \
            np.zeros(N, dtype=bool)
        # Bases whose data are not finite or whose mass matrix is not positive definite
        # are invalid (scene.problem refuses them); identity stands in for the float work.
        finite = np.ones(m, dtype=bool)
        for v in vals.values():
            finite &= np.isfinite(v).reshape(m, -1).all(axis=1)
        for v in vals.values():
            v[~finite] = 0.0
        C = vals["C"]
        C[~finite] = np.eye(C.shape[1])
        # positive definite, decided scale-free on D^-1/2 C D^-1/2 (D its diagonal): an
        # inertia ~1e-18 beside a mass of 2 (a body 2^-30 m long) must not drown in the
        # rounding of the largest eigenvalue
        bad = ~finite | ~(scaled_min_eigenvalue(C) > 0)
        C[bad] = np.eye(C.shape[1])
        invalid = invalid | bad[inverse]
        # a friction coefficient given as an expression whose float is 0 may be an exact
        # 0 (frictionless) or an underflow (a * b = 1e-400 > 0, refused): Scene.problem
        # decides its exact sign, so these points are decided per point, as there
        exact = (mu == 0).any(axis=1) if self.scene.exact_friction_signs else \
            np.zeros(N, dtype=bool)
        if not reduce:
            return Points(W=None, H=None, c=None, sticking=sticking, invalid=invalid, mu=mu,
                          exact=exact)
        W, H, c = reduce_mechanics(C, vals["h"][:, :, 0], vals["J"],
                                   vals["Jdot_qdot"][:, :, 0], vals["T"], Tdqd, slip, stuck,
                                   Q, mu, at=inverse)
        return Points(W=W, H=H, c=c, sticking=sticking, invalid=invalid, mu=mu, exact=exact)


@dataclass(frozen=True)
class Points:
    """Contact space of a chunk's points (sliding formulation), and which points have a
    sticking contact or a friction sign the floats do not decide (``exact``; both
    decided per point) or are invalid."""

    W: np.ndarray
    H: np.ndarray
    c: np.ndarray
    sticking: np.ndarray
    invalid: np.ndarray
    mu: np.ndarray | None = None
    exact: np.ndarray | None = None


def unique_rows(A: np.ndarray):
    """``np.unique(A, axis=0, return_inverse=True)`` (flat inverse); one column sorts
    as plain floats, several times faster than rows as structured values."""
    if A.shape[1] == 1:
        u, inverse = np.unique(A[:, 0], return_inverse=True)
        return u[:, None], inverse.reshape(-1)
    u, inverse = np.unique(A, axis=0, return_inverse=True)
    return u, inverse.reshape(-1)

