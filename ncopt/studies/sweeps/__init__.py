"""Parameter studies: certify, classify or solve a scene over a grid of parameters.

``sweep(scene, grid={"mu1": ..., "mu2": ...}, what="classify")`` returns an
:class:`xarray.Dataset` with one dimension per grid parameter.  The work is split into
chunks of grid points (flattened in C order); each chunk is evaluated in one go:

1. the scene's contact-space matrices G, H, c at every point of the chunk, from one
   batched CasADi call (``Function.map``).  Parameters that enter G, H, c affinely
   (friction coefficients enter H linearly, loads enter c linearly) are not even
   mapped: the value and the Jacobian are evaluated once per combination of the other
   parameters and the grid is filled in with numpy;
2. the defining mapping (2.3) and A* = A1^-1 A2, B* = A1^-1 B, batched in numpy;
3. the decision (principal minors, singularity case, solution count) in floating
   point with a relative margin; a point whose decision lies within the margin, whose
   A1 is nearly singular or whose structure differs (a friction coefficient exactly 0
   on a bilateral contact) is recomputed exactly by the per-point API
   (``ncopt.certify``, ``ncopt.classify``, ``ncopt.solve`` on ``scene.problem(...)``).

So every value in the dataset is what the per-point API returns for that point.

Finished chunks can be written to a checkpoint directory, atomically; a killed sweep
resumes without recomputing them and returns an identical dataset.  Chunks can run on
any :class:`concurrent.futures.Executor`, including Dask's
(``dask.distributed.Client(...).get_executor()``): workers load the scene again from its
file (scenes are trusted code; CasADi symbols do not pickle).
"""

from __future__ import annotations

import concurrent.futures
import functools
import hashlib
import io
import itertools
import json
import math
import os
import tempfile
import warnings
import zipfile
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..._common import validate as iv
from ..._common.strict_json import plain
from ...errors import NcoptError, ProblemError, SceneError
from ...mechanics.contact_problem import ZERO_SLIP as _ZERO_SLIP
from ...mechanics.reduction import (
    FAITHFUL,
    defining_mappings,
    hadamard_ratio,
    reduce_mechanics,
    scaled_min_eigenvalue,
)
from .differences import differences

__all__ = ["sweep", "WHAT"]

WHAT = ("certify", "classify", "solve")
#: Decisions closer to zero than this (relative to their Hadamard scale) are redone exactly.
_MARGIN = 1e-8
#: A1 whose Hadamard ratio |det| / prod(column norms) is below this is treated per point
#: (above it the rounding error of A* = A1^-1 A2 stays far below _MARGIN).
_A1_RATIO = 1e-6
_BATCH_SOLVE_MAX_K = 4  # batched enumeration of 2^k bases for what="solve"
_BATCH_MINORS_MAX_K = 8


# -- the specification ------------------------------------------------------------------
@dataclass(frozen=True)
class _Spec:
    """Everything that determines a sweep's dataset (and so its checkpoint key).

    ``fingerprint`` identifies the scene's content: the bytes of its source file and
    the CasADi function of its contact space (what the options produced).
    """

    scene_name: str
    source: tuple | None
    names: tuple[str, ...]
    values: tuple[tuple[float, ...], ...]
    fixed: tuple[tuple[str, float], ...]
    what: str
    chunk_size: int
    fingerprint: str = ""

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.values)

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    @property
    def chunks(self) -> int:
        return -(-self.size // self.chunk_size)

    def bounds(self, i: int) -> tuple[int, int]:
        """Flat grid indices [start, stop) of chunk i."""
        return i * self.chunk_size, min(self.size, (i + 1) * self.chunk_size)

    def document(self) -> dict:
        """Every resolved value the dataset depends on, as canonical JSON data (floats by
        their exact hex form)."""
        from ... import __version__

        return {"format": _CHECKPOINT_FORMAT, "version": __version__,
                "scene": self.scene_name, "fingerprint": self.fingerprint,
                "options": None if self.source is None else _canonical(self.source[1]),
                "names": list(self.names),
                "values": [[float(v).hex() for v in vs] for vs in self.values],
                "fixed": [[n, float(v).hex()] for n, v in self.fixed], "what": self.what,
                "chunk_size": self.chunk_size}

    def key(self) -> str:
        """Identity of the sweep: what must match for a checkpoint to be reused."""
        return hashlib.sha256(json.dumps(self.document(), sort_keys=True).encode()).hexdigest()

    def describe(self) -> str:
        return (f"scene {self.scene_name}, what={self.what}, grid "
                + ", ".join(f"{n}[{len(v)}]" for n, v in zip(self.names, self.values, strict=True)))

    def points(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """Parameter values at flat grid indices [start, stop), C order."""
        idx = np.unravel_index(np.arange(start, stop), self.shape)
        return {n: np.asarray(v, dtype=float)[i]
                for n, v, i in zip(self.names, self.values, idx, strict=True)}


def _canonical(x):
    if isinstance(x, Mapping):
        return {str(k): _canonical(v) for k, v in sorted(x.items())}
    if isinstance(x, list | tuple):
        return [_canonical(v) for v in x]
    if isinstance(x, float):
        return float(x).hex()
    return plain(x)


def _fingerprint(scene) -> str:
    """sha256 of the scene's source file (when it has one) and of its CasADi function
    (the mechanics, or the contact space of a contact-space scene): a checkpoint made
    before the scene file was edited is not reused."""
    h = hashlib.sha256()
    if scene.source is not None:
        path = Path(scene.source[0])
        try:
            h.update(path.read_bytes())
        except OSError as exc:
            raise SceneError(f"scene file {str(path)!r} cannot be read: {exc.strerror}") from None
    h.update(b"\0")
    fn = scene.mechanics_function() or scene.contact_space_function()
    h.update(fn.serialize().encode())
    return h.hexdigest()


# -- batched contact space -------------------------------------------------------------
#: Outputs of Scene.mechanics_function() (ncopt.mechanics.reduction.MECHANICS_OUTPUTS):
#: C, h, Q, J, Jdot_qdot, T, v, g, gdot, mu, q, qdot (and optionally Tdot_qdot).
_MECH = ("C", "h", "Q", "J", "Jdot_qdot", "T", "v", "g", "gdot", "mu", "q", "qdot",
         "Tdot_qdot")
#: The outputs that may vary from point to point: applied forces and friction.
_PER_POINT = ("Q", "mu")


class _ContactSpace:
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
        if self.mechanics:
            outs = list(scene.mechanics_function()(p))
            self.labels = _MECH[:len(outs)]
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

    def evaluate(self, P: np.ndarray):
        """``P``: (n_params, N) parameter vectors -> a :class:`_Points` of the chunk."""
        N = P.shape[1]
        base = P.copy()
        base[self.affine] = 0.0
        if self.other:
            uniq, inverse = _unique_rows(base[self.other].T)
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
        pts = flat[inverse]
        if na:
            pts = pts + np.einsum("lpa,ap->pl", jac[:, inverse, :], P[self.affine])
        per_point, off = {}, 0
        for lab in varying:
            r, c = vals[lab].shape[1:]
            per_point[lab] = pts[:, off:off + r * c].reshape(N, c, r).transpose(0, 2, 1)
            off += r * c
        if not self.mechanics:
            return _Points(W=per_point["G"], H=per_point["H"], c=per_point["c"][:, :, 0],
                           sticking=np.zeros(N, dtype=bool), invalid=np.zeros(N, dtype=bool))
        Q, mu = per_point["Q"][:, :, 0], per_point["mu"][:, :, 0]
        qd = vals["qdot"][:, :, 0]
        slip = vals["v"][:, :, 0]
        vscale = np.maximum(1.0, np.abs(qd).max(axis=1, initial=0.0))
        stuck = np.abs(slip) <= _ZERO_SLIP * vscale[:, None]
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
        bad = ~finite | ~(np.linalg.eigvalsh(0.5 * (C + np.swapaxes(C, 1, 2)))[:, 0] > 0)
        C[bad] = np.eye(C.shape[1])
        invalid = invalid | bad[inverse]
        W, H, c = reduce_mechanics(C, vals["h"][:, :, 0], vals["J"],
                                   vals["Jdot_qdot"][:, :, 0], vals["T"], Tdqd, slip, stuck,
                                   Q, mu, at=inverse)
        return _Points(W=W, H=H, c=c, sticking=sticking, invalid=invalid)


@dataclass(frozen=True)
class _Points:
    """Contact space of a chunk's points (sliding formulation), and which points have a
    sticking contact (decided per point) or are invalid."""

    W: np.ndarray
    H: np.ndarray
    c: np.ndarray
    sticking: np.ndarray
    invalid: np.ndarray


def _unique_rows(A: np.ndarray):
    """``np.unique(A, axis=0, return_inverse=True)`` (flat inverse); one column sorts
    as plain floats, several times faster than rows as structured values."""
    if A.shape[1] == 1:
        u, inverse = np.unique(A[:, 0], return_inverse=True)
        return u[:, None], inverse.reshape(-1)
    u, inverse = np.unique(A, axis=0, return_inverse=True)
    return u, inverse.reshape(-1)


# -- batched mapping and decisions -----------------------------------------------------
def _batched_lcps(kinds, space: _Points, points: np.ndarray):
    """(2.3) -> (3.2) at ``points`` of a chunk, grouped by which contacts are eliminated.

    Yields ``(points, M, q, doubtful)`` per group; M has shape (n, k', k') with k' the
    number of complementary pairs (possibly 0).
    """
    every = len(points) == space.c.shape[0]
    W, H, c = (space.W, space.H, space.c) if every else \
        (space.W[points], space.H[points], space.c[points])
    # nearly redundant contacts: the float Delassus matrix has lost its smallest
    # eigenvalue, the per-point path recomputes it exactly (or refuses the point)
    unresolved = scaled_min_eigenvalue(W) <= FAITHFUL
    for g in defining_mappings(kinds, W, H, c, guard=_A1_RATIO):
        pts, doubtful = points[g.points], g.doubtful | unresolved[g.points]
        kr = len(g.roles)
        if kr == 0:
            yield pts, np.zeros((len(pts), 0, 0)), np.zeros((len(pts), 0)), doubtful
            continue
        doubtful |= hadamard_ratio(g.A1) <= _A1_RATIO
        A1s = np.where(doubtful[:, None, None], np.eye(kr), g.A1)
        A1inv = _inverse(A1s)
        M = A1inv @ g.A2
        q = np.einsum("nij,nj->ni", A1inv, g.B)
        yield pts, M, q, doubtful


def _inverse(A: np.ndarray) -> np.ndarray:
    """Batched inverse; closed forms for 1 x 1 and 2 x 2 (the common sweeps) are faster."""
    k = A.shape[1]
    if k == 1:
        return 1.0 / A
    if k == 2:
        det = A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0]
        inv = np.empty_like(A)
        inv[:, 0, 0], inv[:, 1, 1] = A[:, 1, 1] / det, A[:, 0, 0] / det
        inv[:, 0, 1], inv[:, 1, 0] = -A[:, 0, 1] / det, -A[:, 1, 0] / det
        return inv
    return np.linalg.inv(A)


def _subsets(k: int):
    return [a for s in range(1, k + 1) for a in itertools.combinations(range(k), s)]


def _minor_signs(M: np.ndarray):
    """Signs of every principal minor, batched; 0 where within the margin (doubtful)."""
    out = {}
    for a in _subsets(M.shape[1]):
        sub = M[:, list(a)][:, :, list(a)]
        det = np.linalg.det(sub)
        scale = np.linalg.norm(sub, axis=2).prod(axis=1)
        sign = np.sign(det).astype(np.int8)
        sign[np.abs(det) <= _MARGIN * np.maximum(scale, 1e-300)] = 0
        out[a] = sign
    return out


def _decide(what: str, M: np.ndarray, q: np.ndarray):
    """Batched decision for one structure group; k' = 0 (no pairs) is always regular."""
    n, k = q.shape
    if k == 0:
        return ({"is_p": np.ones(n)} if what == "certify" else
                {"kind": np.full(n, "regular"), "case": np.full(n, "")} if what == "classify"
                else {"count": np.ones(n), "complete": np.ones(n, dtype=bool)}), \
            np.zeros(n, dtype=bool)
    if what == "certify":
        if k > _BATCH_MINORS_MAX_K:
            return {"is_p": np.zeros(n)}, np.ones(n, dtype=bool)
        return _decide_certify(M)
    if what == "classify":
        return _decide_classify(M)
    return _decide_solve(M, q)


def _decide_certify(M):
    signs = _minor_signs(M)
    stack = np.stack(list(signs.values()))
    doubtful = (stack == 0).any(axis=0) & ~(stack < 0).any(axis=0)
    is_p = np.where((stack > 0).all(axis=0), 1.0, 0.0)
    return {"is_p": is_p}, doubtful


def _decide_classify(M):
    k = M.shape[1]
    n = M.shape[0]
    kind = np.full(n, "", dtype="<U11")
    case = np.full(n, "", dtype="<U1")
    if k == 1:
        a = M[:, 0, 0]
        kind[:] = np.where(a > 0, "regular", "fold")  # the paper's k = 1: A1 A2 < 0 folds
        return {"kind": kind, "case": case}, np.abs(a) <= _MARGIN
    if k == 2:
        from ...analysis.singularities import classify_k2_batch

        kind, case, doubtful = classify_k2_batch(M, margin=_MARGIN)
        return {"kind": kind, "case": case}, doubtful
    return {"kind": kind, "case": case}, np.ones(n, dtype=bool)


def _decide_solve(M, q):
    """Count the feasible complementary bases of small LCPs, batched."""
    n, k = q.shape
    count = np.zeros(n)
    doubtful = np.zeros(n, dtype=bool)
    if k > _BATCH_SOLVE_MAX_K:
        return {"count": count, "complete": np.ones(n, bool)}, np.ones(n, dtype=bool)
    scale = 1.0 + np.abs(q).max(axis=1)
    low = q.min(axis=1)  # the empty support: z = 0, w = q
    count += low > _MARGIN * scale
    doubtful |= np.abs(low) <= _MARGIN * scale
    for a in _subsets(k):
        a = list(a)
        Maa = M[:, a][:, :, a]
        ratio = hadamard_ratio(np.swapaxes(Maa, 1, 2))
        bad = ratio <= _A1_RATIO
        doubtful |= bad
        Msafe = np.where(bad[:, None, None], np.eye(len(a)), Maa)
        za = np.linalg.solve(Msafe, -q[:, a][:, :, None])[:, :, 0]
        z = np.zeros_like(q)
        z[:, a] = za
        w = np.einsum("nij,nj->ni", M, z) + q
        w[:, a] = 0.0
        zs = 1.0 + np.abs(z).max(axis=1) * np.abs(M).max(axis=(1, 2)) + np.abs(q).max(axis=1)
        lo = np.minimum(za.min(axis=1), np.delete(w, a, axis=1).min(axis=1, initial=np.inf))
        count += (lo > _MARGIN * zs) & ~bad
        doubtful |= (np.abs(lo) <= _MARGIN * zs) & ~bad
    return {"count": count, "complete": np.ones(n, dtype=bool)}, doubtful


# -- one chunk -----------------------------------------------------------------------
@functools.lru_cache(maxsize=8)
def _scene_from_source(path: str, options_json: str):
    from ...mechanics.scene_files import load_scene

    return load_scene(path, **json.loads(options_json))


def _resolve_scene(spec: _Spec, scene=None):
    if scene is not None:
        return scene
    if spec.source is None:  # pragma: no cover - guarded in sweep()
        raise NcoptError("the scene has no source file to load in a worker")
    return _scene_from_source(spec.source[0], json.dumps(spec.source[1], sort_keys=True))


def _empty(what: str, n: int) -> dict[str, np.ndarray]:
    if what == "certify":
        return {"is_p": np.full(n, np.nan)}
    if what == "classify":
        return {"kind": np.full(n, "", dtype="<U11"), "case": np.full(n, "", dtype="<U1")}
    return {"count": np.full(n, np.nan), "complete": np.zeros(n, dtype=bool)}


def _per_point(scene, what: str, params: dict) -> dict:
    """The per-point API: the reference every batched value must equal."""
    try:
        prob = scene.problem(**params)
    except SceneError:
        return {"is_p": np.nan} if what == "certify" else (
            {"kind": "invalid", "case": ""} if what == "classify"
            else {"count": np.nan, "complete": False})
    if what == "certify":
        from ...analysis.certificates import certify

        if not prob.pair_contacts:
            return {"is_p": 1.0}
        v = certify(prob).is_p
        return {"is_p": np.nan if v is None else float(v)}
    if what == "classify":
        from ...analysis.singularities import classify

        s = classify(prob)
        return {"kind": s.kind, "case": s.case or ""}
    from ...solvers import solve

    sols = solve(prob)
    return {"count": float(sols.count), "complete": bool(sols.complete)}


def _run_chunk(spec: _Spec, start: int, stop: int, scene=None,
               stop_at: float | None = None) -> dict[str, np.ndarray] | None:
    """Evaluate grid points [start, stop): batched, with exact per-point fallbacks.

    ``stop_at`` (``time.time()``, comparable across processes): the chunk is abandoned,
    None, once it passes -- between the batched groups and between the points decided
    one by one -- so that a time limit holds within a chunk.
    """
    import time

    def late() -> bool:
        return stop_at is not None and time.time() >= stop_at

    scene = _resolve_scene(spec, scene)
    pts = spec.points(start, stop)
    n = stop - start
    names = scene.parameter_set.names
    fixed = dict(spec.fixed)
    defaults = scene.parameter_set.defaults
    P = np.empty((len(names), n))
    for i, name in enumerate(names):
        P[i] = pts[name] if name in pts else fixed.get(name, defaults[name])
    out = _empty(spec.what, n)
    cs = _ContactSpace(scene, spec.names)
    space = cs.evaluate(P)
    if late():
        return None
    valid = _valid_points(scene, spec, P, cs, space, late)
    if valid is None:
        return None
    # Points with a sticking contact carry a larger problem, decided physically: per point;
    # so do scenes with friction laws with breakpoints (more pairs, loads with an offset).
    doubtful = space.sticking | scene.has_friction_laws
    batch = np.flatnonzero(~doubtful & valid)
    for pts_g, M, q, doubt_g in _batched_lcps(scene.kinds, space, batch):
        if late():
            return None
        vals, d2 = _decide(spec.what, M, q)
        doubtful[pts_g] = doubt_g | d2
        for key, v in vals.items():
            out[key][pts_g] = v
    redo = np.flatnonzero(doubtful & valid)
    for i in redo:
        if late():
            return None
        params = {name: float(P[j, i]) for j, name in enumerate(names)}
        for key, v in _per_point(scene, spec.what, params).items():
            out[key][i] = v
    invalid = np.flatnonzero(~valid)
    for key, v in _empty(spec.what, len(invalid)).items():
        out[key][invalid] = v
    if spec.what == "classify":
        out["kind"][invalid] = "invalid"
    out["_redone"] = np.array([len(redo)])
    return out


def _valid_points(scene, spec: _Spec, P: np.ndarray, cs: _ContactSpace,
                  space: _Points, late=None) -> np.ndarray | None:
    """Points where scene.problem() would succeed: domains per value, mechanics checked
    once per combination of the parameters that do not enter affinely (a contact that
    sticks while the system moves without Tdot qdot is refused per point).  None when
    ``late()`` says the time limit passed (checked between combinations)."""
    names = scene.parameter_set.names
    ps = scene.parameter_set
    valid = ~space.invalid
    for i, name in enumerate(names):
        if name in ps.positive:
            valid &= P[i] > 0
        if name in ps.nonnegative:
            valid &= P[i] >= 0
    key_rows = [names.index(n) for n in spec.names] if spec.names else []
    # Mechanics validity (mass matrix, closed contacts, slip, redundancy) can change
    # with any parameter; check each distinct combination of the non-affine grid values,
    # probing the affine ones (friction, loads) at the first and last point.
    rows = [r for r in key_rows if r not in cs.affine]
    if rows:
        uniq, inverse = _unique_rows(P[rows].T)
    else:
        uniq, inverse = np.zeros((1, 0)), np.zeros(P.shape[1], dtype=int)
    order = np.argsort(inverse, kind="stable")  # the members of each combination
    cuts = np.searchsorted(inverse[order], np.arange(len(uniq) + 1))
    for u in range(len(uniq)):
        if late is not None and late():
            return None
        members = order[cuts[u]:cuts[u + 1]]
        members = members[valid[members]]
        if members.size == 0:
            continue
        probe = [members[0], members[-1]]
        for i in probe:
            try:
                scene.problem(**{name: float(P[j, i]) for j, name in enumerate(names)})
            except SceneError:
                valid[members] = False
                break
    return valid


# -- checkpoints -----------------------------------------------------------------------
_CHECKPOINT_FORMAT = 2


class _Checkpoint:
    """A directory of finished chunks: ``manifest.json`` and ``chunk-NNNNNN.npz``.

    The manifest names the sweep that owns the directory (its key); it is created
    exclusively (a hard link of a fully written file: two sweeps racing on one empty
    directory cannot both own it).  Every chunk is written atomically and carries the
    sweep's key, its own index and bounds, and a sha256 of its arrays; a chunk that is
    unreadable, truncated, edited, or from another sweep or position is recomputed
    (with a warning naming the file), never used.
    """

    def __init__(self, path, spec: _Spec):
        if not isinstance(path, str | os.PathLike):
            raise ProblemError(f"checkpoint must be a directory path, got {type(path).__name__}")
        self.dir = Path(path)
        self.spec = spec
        self.key = spec.key()
        if self.dir.exists() and not self.dir.is_dir():
            raise NcoptError(f"checkpoint {str(self.dir)!r} exists and is not a directory")
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise NcoptError(f"checkpoint {str(self.dir)!r} cannot be created: "
                             f"{exc.strerror}") from None
        manifest = self.dir / "manifest.json"
        doc = {"key": self.key, "description": spec.describe(), "chunks": spec.chunks,
               "spec": spec.document()}
        try:
            _exclusive_write(manifest, json.dumps(doc, indent=1).encode())
        except FileExistsError:
            self._check_owner(manifest)
        except OSError as exc:
            raise NcoptError(f"checkpoint manifest {str(manifest)!r} cannot be written: "
                             f"{exc.strerror}") from None

    def _check_owner(self, manifest: Path) -> None:
        try:
            found = json.loads(manifest.read_text())
            if not isinstance(found, dict):
                raise ValueError("not a JSON object")
        except (OSError, ValueError) as exc:
            raise NcoptError(f"checkpoint manifest {str(manifest)!r} is unreadable ({exc}); "
                             "remove the directory or use another checkpoint path") from None
        if found.get("key") != self.key:
            old = found.get("spec")
            diffs = differences(old, self.spec.document()) if isinstance(old, dict) else []
            what = "; ".join(diffs) if diffs else (
                f"{found.get('description', 'unknown')} there, {self.spec.describe()} now")
            raise NcoptError(f"checkpoint {str(self.dir)!r} belongs to a different sweep "
                             f"({what}): use another checkpoint path")

    def _file(self, i: int) -> Path:
        return self.dir / f"chunk-{i:06d}.npz"

    def load(self, i: int) -> dict | None:
        """Chunk i if it is present and verified, else None (it must be computed)."""
        f = self._file(i)
        if not f.exists():
            return None
        try:  # from memory: np.load leaves the file open when the zip is damaged
            with np.load(io.BytesIO(f.read_bytes()), allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files}
            meta = json.loads(str(arrays.pop("_meta")[()]))
        except (OSError, ValueError, EOFError, KeyError, IndexError, TypeError,
                zipfile.BadZipFile, zlib.error) as exc:
            return self._reject(f, f"unreadable ({type(exc).__name__}: {exc})")
        start, stop = self.spec.bounds(i)
        if not isinstance(meta, dict) or meta.get("key") != self.key:
            return self._reject(f, "it belongs to another sweep")
        if [meta.get("chunk"), meta.get("start"), meta.get("stop")] != [i, start, stop]:
            return self._reject(f, "it belongs to another position in this sweep")
        if meta.get("sha256") != _content_hash(arrays):
            return self._reject(f, "its content does not match its hash (edited or damaged)")
        want = set(_empty(self.spec.what, 0)) | {"_redone"}
        if set(arrays) != want or any(a.shape != ((1,) if k == "_redone" else (stop - start,))
                                      for k, a in arrays.items()):
            return self._reject(f, "its arrays do not have this sweep's names and sizes")
        return arrays

    def _reject(self, f: Path, why: str) -> None:
        warnings.warn(f"checkpoint chunk {str(f)!r} is not used: {why}; recomputing it",
                      RuntimeWarning, stacklevel=3)
        return None

    def save(self, i: int, result: dict) -> None:
        start, stop = self.spec.bounds(i)
        arrays = {k: np.asarray(v) for k, v in result.items()}
        meta = {"key": self.key, "chunk": i, "start": start, "stop": stop,
                "sha256": _content_hash(arrays)}
        buf = io.BytesIO()
        np.savez(buf, _meta=np.array(json.dumps(meta)), **arrays)
        _atomic_write(self._file(i), buf.getvalue())


def _content_hash(arrays: Mapping[str, np.ndarray]) -> str:
    """sha256 over every array's name, dtype, shape and bytes, in name order."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(json.dumps([name, a.dtype.str, list(a.shape)]).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _write_temporary(path: Path, data: bytes) -> str:
    """``data`` in a new temporary file next to ``path``, flushed to disk; its name."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}-")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return tmp


def _atomic_write(path: Path, data: bytes) -> None:
    """Replace ``path`` by ``data`` atomically: readers see the old or the new file."""
    tmp = _write_temporary(path, data)
    try:
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _sync_directory(path.parent)


def _exclusive_write(path: Path, data: bytes) -> None:
    """Create ``path`` with ``data``, atomically and only if it does not exist
    (FileExistsError otherwise): a hard link of a complete file, so that no reader
    ever sees it half written and two writers cannot both succeed."""
    tmp = _write_temporary(path, data)
    try:
        os.link(tmp, path)
    except FileExistsError:
        raise
    except OSError:  # no hard links on this file system: O_EXCL, then write
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
    finally:
        Path(tmp).unlink(missing_ok=True)
    _sync_directory(path.parent)


def _sync_directory(path: Path) -> None:
    """Make a rename or link in ``path`` durable (POSIX; a no-op where unsupported)."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # pragma: no cover - e.g. Windows
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


# -- the public function ---------------------------------------------------------------
def sweep(scene, grid: Mapping, fixed: Mapping | None = None, what: str = "certify", *,
          executor: concurrent.futures.Executor | None = None, checkpoint=None,
          chunk_size: int | None = None, progress: bool | None = None,
          time_limit: float | None = None):
    """Evaluate a scene over a grid of parameter values.

    Parameters
    ----------
    scene : Scene or str or Path
        A scene (from :func:`ncopt.load_scene`) or the path of a scene file.
    grid : mapping of str to 1-D array_like
        The parameters to vary and their values; one dataset dimension each.
    fixed : mapping of str to float, optional
        Values of other parameters (the rest take their defaults).
    what : {"certify", "classify", "solve"}
        ``"certify"``: variable ``is_p`` (1.0, 0.0, or NaN where undecidable or the
        scene is invalid); ``"classify"``: ``kind`` and ``case`` (the paper's letter,
        "" if none); ``"solve"``: ``count`` (inf for a continuum) and ``complete``.
    executor : concurrent.futures.Executor, optional
        Runs the chunks (e.g. a ProcessPoolExecutor, or Dask's
        ``Client(...).get_executor()``).  The scene must then come from a file.
    checkpoint : str or Path, optional
        Directory where finished chunks are written atomically; an interrupted sweep
        resumes from it.  The directory belongs to one sweep (its key covers the scene
        file's content, the options, every resolved parameter value, the grid, ``what``,
        the chunking and ncopt's version): a checkpoint of a different sweep is refused,
        and a chunk that does not verify (another sweep's, edited, truncated,
        unreadable) is recomputed with a warning, never used.
    chunk_size : int, optional
        Grid points per chunk (default: 250 000 for certify/classify, 20 000 for solve).
    progress : bool, optional
        Show a tqdm progress bar (default: for sweeps of more than one chunk).
    time_limit : float, optional
        Seconds for the whole sweep: no chunk is started after it, and a chunk still
        running then is abandoned (in workers too: they compare wall-clock time, so
        their clocks should agree).  The dataset then has ``attrs["complete"] == 0`` and a boolean
        variable ``computed``; points not computed hold NaN (``is_p``, ``count``) or
        ``"not_computed"`` (``kind``).  With a checkpoint, run again to go on.

    Returns
    -------
    xarray.Dataset
        Dimensions and coordinates: the grid parameters.  Attributes record the scene,
        its options, the fixed values, how many points needed the exact per-point path,
        and whether every chunk was computed (``complete``, 1 or 0).

    Raises
    ------
    ProblemError, SceneError
        A bad argument (named in the message), or a grid too large for memory (refused
        before anything is allocated).

    Examples
    --------
    >>> import numpy as np, ncopt
    >>> ds = ncopt.sweep("problems/painleve_klein.py",
    ...                  grid={"mu1": np.linspace(0, 4, 5), "mu2": np.linspace(0, 4, 5)})
    >>> ds.is_p.dims
    ('mu1', 'mu2')
    """
    from ..._common.deadline import Deadline

    deadline = Deadline(iv.time_limit(time_limit))  # the whole call, imports included
    import xarray as xr

    # xarray imports its duck-array modules (dask: seconds) on the first Dataset: now,
    # not after the time limit, when the chunks are assembled
    xr.Dataset({"_": ("_", np.zeros(1))})
    spec, scene = _resolve(scene, grid, fixed, what, chunk_size)
    if executor is not None and not isinstance(executor, concurrent.futures.Executor):
        raise ProblemError("executor must be a concurrent.futures.Executor, "
                           f"got {type(executor).__name__}")
    if executor is not None and scene.source is None:
        raise ProblemError("executor needs a scene loaded from a file (ncopt.load_scene), so "
                           "that workers can load it again")
    show = iv.flag("progress", progress) if progress is not None else spec.chunks > 1
    ckpt = _Checkpoint(checkpoint, spec) if checkpoint is not None else None

    results: dict[int, dict] = {}
    todo = []
    for i in range(spec.chunks):
        done = ckpt.load(i) if ckpt else None
        if done is not None:
            results[i] = done
        else:
            todo.append(i)
    from tqdm.auto import tqdm

    bar = tqdm(total=spec.chunks, initial=spec.chunks - len(todo), disable=not show,
               desc=f"sweep {scene.name} ({what})", unit="chunk")

    def finish(i, res):
        if res is None:  # abandoned at the time limit
            return
        results[i] = res
        if ckpt:
            ckpt.save(i, res)
        bar.update(1)

    import time

    left = deadline.remaining()
    stop_at = None if left is None else time.time() + left  # for workers too
    try:
        if executor is None:
            for i in todo:
                if deadline.expired():
                    break
                finish(i, _run_chunk(spec, *spec.bounds(i), scene=scene, stop_at=stop_at))
        else:
            futures = {executor.submit(_run_chunk, spec, *spec.bounds(i), stop_at=stop_at): i
                       for i in todo}
            try:
                for fut in concurrent.futures.as_completed(futures,
                                                           timeout=deadline.remaining()):
                    finish(futures[fut], fut.result())
            except concurrent.futures.TimeoutError:
                for fut in futures:
                    fut.cancel()
    finally:
        bar.close()
    return _dataset(spec, scene, results, xr)


def _resolve(scene, grid, fixed, what, chunk_size) -> tuple[_Spec, object]:
    """Validate the arguments of :func:`sweep` (every one named in its message) and
    resolve them into the sweep's specification."""
    from ...mechanics.scene import Scene
    from ...mechanics.scene_files import load_scene

    if isinstance(scene, str | os.PathLike):
        scene = load_scene(scene)
    if not isinstance(scene, Scene):
        raise ProblemError("scene must be an ncopt.Scene or a scene file, "
                           f"got {type(scene).__name__}")
    what = iv.choice("what", what, WHAT)
    if not isinstance(grid, Mapping) or not grid:
        raise ProblemError("grid must be a non-empty mapping of parameter names to values")
    known = scene.parameter_set.names
    names, values = [], []
    for name, vals in grid.items():
        if name not in known:
            raise SceneError(f"grid names unknown parameter {name!r}; this scene's parameters "
                             f"are {', '.join(known)}")
        names.append(name)
        values.append(_grid_values(name, vals))
    if fixed is not None and not isinstance(fixed, Mapping):
        raise ProblemError(f"fixed must be a mapping of parameter names to values, "
                           f"got {type(fixed).__name__}")
    fixed = dict(fixed or {})
    for name in fixed:
        if name in grid:
            raise ProblemError(f"fixed names {name!r}, which is also in grid")
    full_fixed = scene.parameter_set.validate(fixed)
    fixed_items = tuple((n, full_fixed[n]) for n in known if n not in grid)
    if chunk_size is None:
        chunk_size = 250_000 if what != "solve" else 20_000
    chunk_size = iv.integer("chunk_size", chunk_size, minimum=1)
    size = math.prod(len(v) for v in values)
    iv.affordable(f"a sweep of {size:,} points", size * _BYTES_PER_POINT[what],
                  hint="use a coarser grid, or split it into several sweeps")
    spec = _Spec(scene.name, scene.source, tuple(names), tuple(values), fixed_items, what,
                 chunk_size, _fingerprint(scene))
    return spec, scene


#: Memory per grid point of the finished dataset (its arrays about three times over:
#: the chunks, their concatenation, the Dataset), by ``what``.
_BYTES_PER_POINT = {"certify": 3 * 8, "classify": 3 * (4 * 12 + 4), "solve": 3 * 9}


def _grid_values(name: str, vals) -> tuple[float, ...]:
    """One grid dimension: a number or a 1-D sequence of finite numbers."""
    label = f"grid[{name!r}]"
    if isinstance(vals, Mapping | set | frozenset):
        raise ProblemError(f"{label} must be a number or a 1-D sequence of numbers, "
                           f"got {type(vals).__name__}")
    if isinstance(vals, int | float | np.integer | np.floating) and not isinstance(vals, bool):
        vals = [vals]
    arr = iv.real_vector(label, vals)
    if arr.size == 0:
        raise ProblemError(f"{label} must have at least one value")
    return tuple(float(v) for v in arr)


def _dataset(spec: _Spec, scene, results: dict, xr):
    """The dataset from the finished chunks; chunks not computed (a time limit) are
    filled with "not computed" values and marked in ``computed``."""
    missing = [i for i in range(spec.chunks) if i not in results]
    parts = []
    for i in range(spec.chunks):
        if i in results:
            parts.append(results[i])
            continue
        start, stop = spec.bounds(i)
        filler = _empty(spec.what, stop - start)
        if "kind" in filler:
            filler["kind"] = np.full(stop - start, "not_computed")
        parts.append({**filler, "_redone": np.array([0])})
    keys = [key for key in parts[0] if not key.startswith("_")]
    merged = {key: np.concatenate([part[key] for part in parts]) for key in keys}
    if missing:
        computed = np.ones(spec.size, dtype=bool)
        for i in missing:
            computed[slice(*spec.bounds(i))] = False
        merged["computed"] = computed
    redone = int(sum(int(part["_redone"][0]) for part in parts))
    coords = {n: np.asarray(v) for n, v in zip(spec.names, spec.values, strict=True)}
    data = {key: (spec.names, arr.reshape(spec.shape)) for key, arr in merged.items()}
    attrs = {"scene": scene.name, "what": spec.what,
             "options": json.dumps(plain(scene.options)),
             "fixed": json.dumps(dict(spec.fixed)),
             "exact_points": redone, "complete": int(not missing),
             "chunks_done": spec.chunks - len(missing), "chunks": spec.chunks}
    return xr.Dataset(data, coords=coords, attrs=attrs)
