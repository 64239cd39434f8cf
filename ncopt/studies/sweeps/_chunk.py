"""One chunk of a sweep: batched evaluation, validity, and the exact per-point path for
the points the batch cannot decide."""

from __future__ import annotations

import functools
import json

import numpy as np

from ...errors import NcoptError, SceneError
from ._affine import affine_mapping, general_structure
from ._decide import batched_lcps, decide
from ._space import ContactSpace, Points, unique_rows
from ._spec import Spec

__all__ = ["run_chunk", "empty", "per_point", "valid_points", "resolve_scene", "BLOCK"]

#: Points decided together within a chunk: the batched arrays of a block (a few
#: hundred kilobytes) stay in the processor's cache, several times faster than one
#: pass over the whole chunk; the chunk (the unit of checkpoints) is unchanged.
BLOCK = 1 << 15


@functools.lru_cache(maxsize=8)
def _scene_from_source(path: str, options_json: str):
    from ...mechanics.scene_files import load_scene

    return load_scene(path, **json.loads(options_json))


def resolve_scene(spec: Spec, scene=None):
    if scene is not None:
        return scene
    if spec.source is None:  # pragma: no cover - guarded in sweep()
        raise NcoptError("the scene has no source file to load in a worker")
    return _scene_from_source(spec.source[0], json.dumps(spec.source[1], sort_keys=True))


def empty(what: str, n: int) -> dict[str, np.ndarray]:
    if what == "certify":
        return {"is_p": np.full(n, np.nan)}
    if what == "classify":
        return {"kind": np.full(n, "", dtype="<U11"), "case": np.full(n, "", dtype="<U1")}
    return {"count": np.full(n, np.nan), "complete": np.zeros(n, dtype=bool)}


def per_point(scene, what: str, params: dict, stop_at: float | None = None) -> dict:
    """The per-point API: the reference every batched value must equal.

    A point with 3D contacts at rest (the circular cone) is solved within what is left
    of the sweep's time (``stop_at``, ``time.time()``); ``complete`` says whether its count
    is proven.  Its certificate is that of :mod:`ncopt.analysis.certificates.cone`, and
    its kind that of :func:`ncopt.classify` without sampled forces (``"regular"`` when
    the monotonicity proof holds, else decided by the point's own force only)."""
    import time

    from ...errors import FloatRangeError
    from ...lcp.view import as_problem

    try:
        prob = scene.problem(**params)
    except SceneError:
        return {"is_p": np.nan} if what == "certify" else (
            {"kind": "invalid", "case": ""} if what == "classify"
            else {"count": np.nan, "complete": False})
    cone = as_problem(prob).cone is not None
    limit = None if stop_at is None or not cone else max(1e-3, stop_at - time.time())
    try:
        return _decide_point(prob, what, cone, limit)
    except FloatRangeError:
        # A* or B* = A1^-1 B beyond the float range (no LCP form in floats; classify and
        # certify need A* only): this point is undecided, not the end of the sweep
        return {"is_p": np.nan} if what == "certify" else (
            {"kind": "undecided", "case": ""} if what == "classify"
            else {"count": np.nan, "complete": False})


def _decide_point(prob, what: str, cone: bool, limit) -> dict:
    """:func:`per_point` once the problem is built."""
    if what == "certify":
        from ...analysis.certificates import certify

        if not cone and not prob.pair_contacts:
            return {"is_p": 1.0}
        v = certify(prob, time_limit=limit).is_p
        return {"is_p": np.nan if v is None else float(v)}
    if what == "classify":
        from ...analysis.singularities import classify

        # a cone point: the monotonicity proof, else its own force only (no sampling)
        s = classify(prob, time_limit=limit, samples=0) if cone else classify(prob)
        return {"kind": s.kind, "case": s.case or ""}
    from ...solvers import solve

    sols = solve(prob) if limit is None else solve(prob, time_limit=limit)
    return {"count": float(sols.count), "complete": bool(sols.complete)}


def run_chunk(spec: Spec, start: int, stop: int, scene=None,
               stop_at: float | None = None) -> dict[str, np.ndarray] | None:
    """Evaluate grid points [start, stop): batched, with exact per-point fallbacks.

    ``stop_at`` (``time.time()``, comparable across processes): the chunk is abandoned,
    None, once it passes -- between the batched groups and between the points decided
    one by one -- so that a time limit holds within a chunk.
    """
    import time

    def late() -> bool:
        return stop_at is not None and time.time() >= stop_at

    scene = resolve_scene(spec, scene)
    pts = spec.points(start, stop)
    n = stop - start
    names = scene.parameter_set.names
    fixed = dict(spec.fixed)
    defaults = scene.parameter_set.defaults
    P = np.empty((len(names), n))
    for i, name in enumerate(names):
        P[i] = pts[name] if name in pts else fixed.get(name, defaults[name])
    out = empty(spec.what, n)
    cs = ContactSpace(scene, spec.names)
    space = cs.evaluate(P, reduce=not cs.single_base)
    if late():
        return None
    valid = valid_points(scene, spec, P, cs, space, late)
    if valid is None:
        return None
    # Points with a sticking contact carry a larger problem, decided physically: per point;
    # so do scenes with friction laws with breakpoints (more pairs, loads with an offset).
    doubtful = space.sticking | scene.has_friction_laws
    if space.exact is not None:  # friction expressions whose floats are 0: their exact sign
        doubtful = doubtful | space.exact
    batch = np.flatnonzero(~doubtful & valid)
    loads = spec.what == "solve"
    if cs.single_base:  # the mapping is affine in the grid: one group, filled in
        other = general_structure(scene.kinds, space.mu, batch)
        group = np.zeros(n, dtype=bool)
        group[batch] = ~other
        amap = affine_mapping(cs, scene.kinds, P, group) if group.any() else None
        if amap is not None:
            # every point of the batch in blocks (slices when the batch is the whole
            # chunk, the usual case); the points of other structures are overwritten
            # by the general path below
            whole = len(batch) == n
            for lo in range(0, len(batch), BLOCK):
                if late():
                    return None
                pts_g = slice(lo, min(lo + BLOCK, n)) if whole else batch[lo:lo + BLOCK]
                with np.errstate(all="ignore"):  # the other structures' values
                    M, q, singular = amap.lcp(P[:, pts_g], loads=loads)
                    vals, d2 = decide(spec.what, M, q)
                doubtful[pts_g] = singular | d2
                for key, v in vals.items():
                    out[key][pts_g] = v
            batch = batch[other]
        if batch.size:  # the other structures: their contact space, reduced
            space = cs.evaluate(P[:, batch])
            index, batch = batch, np.arange(batch.size)
        else:
            index = batch
    else:
        index = None
    for lo in range(0, len(batch), BLOCK):
        for pts_g, M, q, doubt_g in batched_lcps(scene.kinds, space, batch[lo:lo + BLOCK],
                                                 loads=loads):
            if late():
                return None
            vals, d2 = decide(spec.what, M, q)
            if index is not None:
                pts_g = index[pts_g]
            doubtful[pts_g] = doubt_g | d2
            for key, v in vals.items():
                out[key][pts_g] = v
    redo = np.flatnonzero(doubtful & valid)
    for done, i in enumerate(redo):
        if late():
            return None
        params = {name: float(P[j, i]) for j, name in enumerate(names)}
        # a fair share of what is left, so that the chunk ends within the time limit
        share = None if stop_at is None else \
            time.time() + 0.9 * (stop_at - time.time()) / (len(redo) - done)
        for key, v in per_point(scene, spec.what, params, share).items():
            out[key][i] = v
    invalid = np.flatnonzero(~valid)
    for key, v in empty(spec.what, len(invalid)).items():
        out[key][invalid] = v
    if spec.what == "classify":
        out["kind"][invalid] = "invalid"
    out["_redone"] = np.array([len(redo)])
    return out


def valid_points(scene, spec: Spec, P: np.ndarray, cs: ContactSpace,
                  space: Points, late=None) -> np.ndarray | None:
    """Points where scene.problem() would succeed: domains per value, mechanics checked
    once per combination of the parameters that do not enter affinely (a contact that
    sticks while the system moves without Tdot qdot is refused per point).  None when
    ``late()`` says the time limit passed (checked between combinations)."""
    names = scene.parameter_set.names
    ps = scene.parameter_set
    valid = ~space.invalid
    key_rows = [names.index(n) for n in spec.names] if spec.names else []
    for i, name in enumerate(names):
        row = P[i] if i in key_rows else P[i, :1]  # the others: one value everywhere
        if name in ps.positive:
            valid &= row > 0
        if name in ps.nonnegative:
            valid &= row >= 0
    # Mechanics validity (mass matrix, closed contacts, slip, redundancy) can change
    # with any parameter; check each distinct combination of the non-affine grid values,
    # probing the affine ones (friction, loads) at the first and last point.
    rows = [r for r in key_rows if r not in cs.affine]
    if rows:
        uniq, inverse = unique_rows(P[rows].T)
        order = np.argsort(inverse, kind="stable")  # the members of each combination
        cuts = np.searchsorted(inverse[order], np.arange(len(uniq) + 1))
    else:  # one combination: every point
        uniq, order, cuts = np.zeros((1, 0)), np.arange(P.shape[1]), [0, P.shape[1]]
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

