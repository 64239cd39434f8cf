""":func:`ncopt.solve` for problems with 3D contacts at rest: the circular cone, or a pyramid.

A problem whose view has ``cone`` set (:class:`ncopt.mechanics.cone_contacts.ConeContactProblem`,
from :meth:`ncopt.Scene.problem` when a 3D contact with friction does not slip) is solved
here, in one of two ways:

* ``friction="circular"`` (default): every solution with the isotropic Coulomb cone, by
  :func:`ncopt.solvers.circular_cone.solve_cone` (``method`` must be ``"auto"`` or
  ``"circular_cone"``).  What is proven: every combination of modes with at most
  ``max_slipping`` (default 2) simultaneously slipping contacts is solved completely
  and exactly (p = 0: linear algebra over Q, a continuum of reactions decided exactly;
  p = 1: exact univariate root isolation; p = 2: Krawczyk branch and bound on the torus
  of slip angles; any p whose slip directions the kinematics forces onto lines, or whose
  relaxation with any friction in the cones is empty: exact, in acceleration space,
  :mod:`ncopt.solvers._cone_accel`); other combinations with more slipping contacts are
  searched, their
  solutions verified, and the answer says ``complete=False`` with the reason in
  ``info["reasons"]``.  The time per combination grows quickly with p (p = 2 is
  affordable for a few contacts; ``benchmarks/bench_cone.py``): a body on four contacts
  (open, stick or slip each: 3^4 = 81 combinations) has C(4, p) 2^(4-p) combinations with
  p slipping, 16, 32, 24, 8, 1 for p = 0..4, so ``max_slipping=2`` proves 72 and
  searches 9, ``max_slipping=1`` proves 48 and searches 33 (faster: the p = 2 branch and
  bound dominates the time) -- before the acceleration-space decision, which proves 74
  of the 81 for a box on four corners that slides or stays (71 when it tips).
  First, though, with ``uniqueness=True`` (default): once a verified solution is found
  (the combinations are visited all-stick first, then by number of slipping and of open
  contacts), the exact proof that the problem has exactly one solution for every force
  (:mod:`ncopt.solvers.cone_uniqueness`, the proof of ``ncopt.certify``'s
  ``cone_monotone``) is tried; when it holds that solution is the only one, the other
  combinations are not visited and the answer is complete with
  ``info["complete_by"] = "uniqueness proof (cone_monotone)"`` (``info["uniqueness"]``
  says what was proven, or why the proof did not hold or was not tried).  A robot
  standing at rest finishes after one combination.  ``uniqueness=False`` visits every
  combination (for cross-checks).
  ``motion_boxes=B`` (default 0: off) lets each remaining combination with two or more
  slipping contacts be proven empty by a branch and bound of at most B boxes over the
  directions of its motion (:mod:`ncopt.solvers._cone_motion`): with B = 20000 a box on
  four corners that stays or tips is proven complete, every p up to 4 (one to three
  minutes; ``benchmarks/bench_cone_scenes.py --ablation``).
* ``friction="pyramid", edges=d``: the inscribed pyramid with d edges per contact, an LCP
  solved by ``method`` (any registered method, ``"auto"`` by default) -- the polyhedral
  Coulomb model, exactly, for comparison and speed (the threshold moves by at most a
  factor 1/cos(pi/d); :mod:`ncopt.solvers._cone_pyramid`).  Its count is that of the
  LCP, not of motions (the edge forces of one friction force may split in several ways
  when d is even: a continuum of LCP solutions at one motion; ``unique`` is None).  On
  the scenes of ``benchmarks/bench_cone_scenes.py`` it is slower than the circular cone
  (its LCPs are degenerate and grow by d + 1 pairs per contact).

Each solution is a :class:`ConeSceneSolution`: the :class:`~ncopt.Solution` fields
(``reactions`` N, ``gap_accelerations``, ``accelerations`` qdd, ``modes``: "open",
"stick", "slip" or "sliding") and ``slip_directions`` (contact -> world unit vector of the
tangential acceleration of a slipping contact), ``tangential_accelerations`` and
``friction`` (contact -> world friction vector of a contact at rest).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .._common import validate as iv
from ..errors import OptionError
from .results import Physics, Solution, Solutions, Status

__all__ = ["ConeSceneSolution", "ConePiece", "solve_cone_view", "FRICTION_MODELS",
           "cone_problem_of"]

FRICTION_MODELS = ("circular", "pyramid")
#: the name of the circular-cone method in results (``Solutions.method``)
CIRCULAR = "circular_cone"


@dataclass(frozen=True, eq=False, kw_only=True)
class ConeSceneSolution(Solution):
    """A solution with 3D contacts at rest (the module notes).

    Attributes (beyond :class:`~ncopt.Solution`)
    ----------
    slip_directions : dict
        Contact name -> unit world vector of the tangential acceleration of a contact
        that starts to slip (friction is ``-mu N`` times it).
    tangential_accelerations : dict
        Contact name -> world tangential acceleration of each contact at rest.
    friction : dict
        Contact name -> world friction force of each contact at rest.
    cone : ConeSolution or None
        The circular-cone solver's record (exact fmpq or rigorous arb values).
    """

    slip_directions: dict
    tangential_accelerations: dict
    friction: dict
    cone: object = None

    def as_dict(self, names: dict | None = None) -> dict:
        """:meth:`ncopt.Solution.as_dict` with ``slip_directions``, ``friction`` and
        ``tangential_accelerations`` (contact name -> world vector)."""
        from .._common.strict_json import finite_or_none

        out = super().as_dict(names)
        for key in ("slip_directions", "friction", "tangential_accelerations"):
            out[key] = {str(c): [finite_or_none(x) for x in v]
                        for c, v in getattr(self, key).items()}
        return out


@dataclass(frozen=True, eq=False)
class ConePiece:
    """A continuum of solutions of the circular cone (static indeterminacy, or an arc
    of slip directions), for :attr:`ncopt.Solutions.pieces`.

    Attributes
    ----------
    kind : {"affine", "arc"}
    dimension : int
    modes : dict
    point : ConeSceneSolution
        A proven solution inside it.
    unique : dict
        Quantity -> True when it is constant over the piece (decided exactly).
    """

    kind: str
    dimension: int
    modes: dict
    point: ConeSceneSolution
    unique: dict

    def as_dict(self, labels=None) -> dict:
        return {"kind": self.kind, "dimension": self.dimension, "modes": dict(self.modes),
                "point": self.point.as_dict(labels), "unique": dict(self.unique)}

    def summary(self, labels=None) -> str:
        fixed = [q for q, u in self.unique.items() if u]
        return (f"{self.kind} continuum of dimension {self.dimension}, modes "
                f"{', '.join(f'{c}: {m}' for c, m in self.modes.items())}; unique: "
                f"{', '.join(fixed) or 'nothing'}")


def solve_cone_view(view, method: str, options: dict, *, solve) -> Solutions:
    """:func:`ncopt.solve` of a view with ``cone`` (module notes); ``solve`` is
    :func:`ncopt.solve` itself (for the pyramid's LCP; passed in, not imported, so that
    this module does not import the package)."""
    options = dict(options)
    friction = iv.choice("friction", options.pop("friction", "circular"), FRICTION_MODELS)
    if friction == "pyramid":
        edges = iv.integer("edges", options.pop("edges", 8), minimum=3)
        return _pyramid(view, method, edges, options, solve)
    if method not in ("auto", CIRCULAR):
        raise OptionError(f"method {method!r} solves LCPs: the circular friction cone has "
                          "no LCP form; leave method='auto' (the circular-cone solver) or "
                          "ask for its pyramid approximation with friction='pyramid'")
    unknown = sorted(set(options) - {"time_limit", "max_slipping", "motion_boxes",
                                     "uniqueness"})
    if unknown:
        raise OptionError(f"unknown option {unknown[0]!r} for the circular cone; it takes "
                          "friction, time_limit, max_slipping, motion_boxes, uniqueness (or "
                          "friction='pyramid', edges)")
    return _circular(view, options.get("time_limit"), options.get("max_slipping", 2),
                     options.get("motion_boxes", 0),
                     iv.flag("uniqueness", options.get("uniqueness", True)))


def _circular(view, time_limit, max_slipping, motion_boxes=0, uniqueness=True) -> Solutions:
    from .circular_cone import solve_cone

    prob = view.cone
    t0 = time.perf_counter()
    cp = cone_problem_of(prob)
    built = time.perf_counter() - t0
    res = solve_cone(cp, time_limit=None if time_limit is None
                     else max(0.0, iv.time_limit(time_limit) - built),
                     max_slipping=iv.integer("max_slipping", max_slipping, minimum=1),
                     motion_boxes=iv.integer("motion_boxes", motion_boxes, minimum=0),
                     uniqueness=uniqueness)
    sols = tuple(_from_cone(prob, s) for s in res.solutions)
    pieces = tuple(ConePiece(c.kind, c.dimension, _modes(prob, c.point.modes),
                             _from_cone(prob, c.point, continuum=True), _unique(c.unique))
                   for c in res.continua)
    info = {"friction": "circular", "reasons": list(res.reasons),
            "combinations": res.combinations, "max_slipping": max_slipping,
            "motion_boxes": motion_boxes,
            "build_time": built, "uniqueness": res.uniqueness}
    if res.complete_by:
        info["complete_by"] = res.complete_by
    if res.status is Status.LIMIT_REACHED:
        info["message"] = res.reasons[-1]
    unique = _unique_over(res) if (sols or pieces) else None
    return Solutions(problem=view.source, lcp=None, method=CIRCULAR, status=res.status,
                     solutions=sols + tuple(p.point for p in pieces), complete=res.complete,
                     degenerate=res.degenerate, time=time.perf_counter() - t0, info=info,
                     unique=unique, pieces=pieces, pieces_complete=res.complete)


_QUANTITY = {"reactions": "reactions", "tangential": "friction",
             "gap_accelerations": "gap_accelerations",
             "tangential_accelerations": "tangential_accelerations",
             "accelerations": "accelerations"}


def _unique(u) -> dict:
    out = {}
    for name, value in dict(u).items():
        flat = list(_flatten(value))
        out[_QUANTITY.get(name, name)] = bool(all(flat))
    return out


def _unique_over(res) -> dict:
    """Quantity -> True when proven to have one value over every solution found: each
    continuum keeps it constant (decided exactly) and every solution and continuum point
    has the same exact value (the cone solver's own aggregate is conservative across
    several continua, e.g. a box at rest on four corners or on three of them)."""
    from ..lcp.balls import is_exact

    points = list(res.solutions) + [c.point for c in res.continua]
    out = {}
    for name, mine in _QUANTITY.items():
        def values(p, name=name):
            v = p.outputs.get(name) if name not in _CONE_FIELDS else getattr(p, name)
            return None if v is None else list(_flatten(v))
        ref = values(points[0])
        if ref is None:
            continue
        same = all(is_exact(a) and is_exact(b) and a == b
                   for p in points[1:] for a, b in zip(ref, values(p), strict=True))
        const = all(all(_flatten(c.unique[name])) if name in c.unique else False
                    for c in res.continua)
        out[mine] = bool(same and const and all(is_exact(a) for a in ref))
    return out


_CONE_FIELDS = ("reactions", "tangential", "gap_accelerations", "tangential_accelerations")


def _flatten(x):
    if isinstance(x, tuple | list):
        for e in x:
            yield from _flatten(e)
    else:
        yield x


def _modes(prob, modes) -> dict:
    """Contact name -> "open", "stick", "slip", or "sliding" (a closed contact that
    slides, or is frictionless: :data:`ncopt.mechanics.contact_problem.MODES`)."""
    return {name: "sliding" if m == "closed" else m
            for name, m in zip(prob.contact_names, modes, strict=True)}


def _from_cone(prob, s, continuum: bool = False) -> ConeSceneSolution:
    f = s.floats()
    k = prob.k
    N = np.asarray(f["reactions"], dtype=float).reshape(k)
    T = np.asarray(f["tangential"], dtype=float).reshape(-1, 2)
    at = np.asarray(f["tangential_accelerations"], dtype=float).reshape(-1, 2)
    names = prob.contact_names
    friction, tacc, dirs = {}, {}, {}
    for u, j in enumerate(prob.sticking):
        friction[names[j]] = prob.world_direction(u, T[u])
        tacc[names[j]] = prob.world_direction(u, at[u])
    for j, d in f["directions"].items():
        u = prob.sticking.index(j)
        v = prob.world_direction(u, d)
        dirs[names[j]] = v / np.linalg.norm(v)
    gdd = np.asarray(f["gap_accelerations"], dtype=float).reshape(k)
    qdd = np.asarray(f["accelerations"], dtype=float) if "accelerations" in f else None
    z = np.concatenate([N, T.reshape(-1)])
    w = np.concatenate([gdd, at.reshape(-1)])
    return ConeSceneSolution(
        z=z, w=w, physics=Physics(reactions=N, gap_accelerations=gdd, accelerations=qdd,
                                  modes=_modes(prob, s.modes)),
        residual=_residual(s, prob), continuum=continuum,
        slip_directions=dirs, tangential_accelerations=tacc, friction=friction, cone=s)


def _residual(s, prob) -> float:
    from .circular_cone import residual_of

    return float(residual_of(cone_problem_of(prob), s))


def cone_problem_of(prob):
    """The :class:`~ncopt.solvers.circular_cone.ConeProblem` of a ConeContactProblem (cached)."""
    from .circular_cone import ConeProblem

    cache = prob.__dict__.setdefault("_cached", {})
    if "cone_problem" not in cache:
        d = prob.cone_data()
        cache["cone_problem"] = ConeProblem(d["W"], d["H"], d["c"], d["kinds"], d["sticking"],
                                            d["mu"], names=d["names"], outputs=d["outputs"])
    return cache["cone_problem"]


def _pyramid(view, method, edges, options, solve) -> Solutions:
    from .circular_cone import pyramid_mapping

    prob = view.cone
    t0 = time.perf_counter()
    pyr = pyramid_mapping(cone_problem_of(prob), edges)
    res = solve(pyr.mapping, method=method, **options)
    X, Y, z = (np.array([[float(v) for v in row] for row in a]) if np.ndim(a) == 2
               else np.array([float(v) for v in a]) for a in prob.accelerations_map())
    names = prob.contact_names
    out = []
    for s in res.solutions:
        ph = pyr.physics(s.x, s.y)
        N, T = ph["reactions"], ph["tangential"]
        r = np.concatenate([N, T.reshape(-1)])
        qdd = X @ r + Y @ np.abs(N) + z
        out.append(ConeSceneSolution(
            z=s.z, w=s.w, index=s.index, exact=s.exact, degenerate=s.degenerate, x=s.x,
            y=s.y, physics=Physics(reactions=N, gap_accelerations=ph["gap_accelerations"],
                                   accelerations=qdd, modes=_modes(prob, ph["modes"])),
            residual=s.residual, exact_w=s.exact_w, pattern=s.pattern,
            continuum=s.continuum, out_of_range=s.out_of_range,
            slip_directions={names[j]: _unit(prob.world_direction(prob.sticking.index(j), d))
                             for j, d in ph["directions"].items()},
            tangential_accelerations={names[j]: prob.world_direction(
                u, ph["tangential_accelerations"][u]) for u, j in enumerate(prob.sticking)},
            friction={names[j]: prob.world_direction(u, T[u])
                      for u, j in enumerate(prob.sticking)}))
    info = dict(res.info)
    info.update({"friction": "pyramid", "edges": edges, "pairs": pyr.mapping.k})
    return Solutions(problem=view.source, lcp=res.lcp, method=res.method, status=res.status,
                     solutions=tuple(out), complete=res.complete, degenerate=res.degenerate,
                     time=time.perf_counter() - t0, info=info, unique=None,
                     pieces=res.pieces, components=res.components,
                     pieces_complete=res.pieces_complete)


def _unit(v):
    v = np.asarray(v, dtype=float)
    norm = float(np.linalg.norm(v))
    return v / norm if norm > 0 else v

