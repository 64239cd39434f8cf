"""The convex pieces of a solution set, and their connected components.

For a complementary pattern a (z supported in a, ``w_a = 0``) the solutions form the
polyhedron

    P_a = {z : z_a >= 0, z_~a = 0, w = M z + q >= 0, w_a = 0},

bounded or not; the solution set is the union of the P_a.  A :class:`Piece` is what
one pattern carries.  Every method decides patterns with it (``kind`` and one exact
point ``z, w``); :attr:`ncopt.Solutions.pieces` holds the *maximal* ones, described
whole: exact ``vertices`` and extreme ``rays``, its dimension and the pairs where both
z and w vanish on all of it (:mod:`ncopt.solvers.continua` computes them).  A
:class:`Component` is a connected component of their union.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ProblemError
from .results import LazyField

__all__ = ["Piece", "Component"]

_SHAPES = {0: "a point", 1: "a segment", 2: "a polygon"}


def _num(v) -> str:
    from ..lcp.exact import to_float

    t = to_float(v)  # correctly rounded; +-inf beyond the float range
    return "0" if t == 0 else f"{t:.6g}"


@dataclass(frozen=True, eq=False, kw_only=True)
class Piece:
    """The solutions of one complementary pattern, decided exactly.

    Attributes
    ----------
    kind : {"point", "continuum", "ray", "empty"}
        A single solution; infinitely many; no solution, but the homogeneous problem
        ``w = M z`` has a nonzero solution with this pattern (the homogenised program
        reaches it only at t = 0); nothing.
    z, w : tuple of fmpq or Fraction
        One exact point of the piece (for a continuum, one vertex), computed on first
        access when the pattern was verified in floats (then ``floats`` holds their
        correctly rounded values).
    index : int
        ``sign det M_aa`` on the pattern (0 when singular).
    pattern : tuple of int
        The pattern a (0-based pairs).  For a piece of ``Solutions.pieces`` the
        smallest one carrying it: z vanishes off it on the whole piece.
    floats : tuple or None
        ``(z, w)`` as floats, for a piece verified in floats.
    vertices : tuple of tuple of Fraction, or None
        A piece of ``Solutions.pieces``: the exact z of every vertex (in the variables
        of ``Solution.z``: ``y`` of (2.3) for a mapping or contact problem); None for a
        piece only decided.
    vertices_w : tuple of tuple of Fraction, or None
        The exact w of every vertex (``x`` of (2.3)).
    rays : tuple of tuple of Fraction, or None
        Extreme rays (z-directions, largest entry of ``(z, w)`` 1): the piece is
        ``conv(vertices) + cone(rays)``.  Every ray is >= 0 in z and w.
    rays_w : tuple of tuple of Fraction, or None
        The w-direction of every ray.
    dimension : int or None
        Affine dimension (0 for an isolated point).
    degenerate_pairs : tuple of int
        Pairs with ``z_i = w_i = 0`` on the whole piece: every pattern from ``pattern``
        to ``pattern + degenerate_pairs`` carries exactly this piece.
    solutions : tuple of Solution
        One :class:`ncopt.Solution` per vertex (reactions, accelerations and modes for
        a contact problem), in the order of ``vertices``.
    """

    kind: str
    z: tuple | None = LazyField("z")
    w: tuple | None = LazyField("w")
    index: int = 0
    pattern: tuple[int, ...] | None = None
    floats: tuple | None = None
    vertices: tuple | None = None
    vertices_w: tuple | None = None
    rays: tuple | None = None
    rays_w: tuple | None = None
    dimension: int | None = None
    degenerate_pairs: tuple[int, ...] = ()
    solutions: tuple = ()

    @property
    def bounded(self) -> bool:
        """No ray: the piece is a polytope."""
        return not self.rays

    @property
    def vertices_float(self) -> np.ndarray:
        """The vertices' z as floats, one row per vertex."""
        return _floats(self.vertices)

    @property
    def rays_float(self) -> np.ndarray:
        """The rays' z-directions as floats, one row per ray."""
        return _floats(self.rays)

    def contains(self, z) -> bool:
        """Does some point of this piece have the exact z?  Exact: z is a convex
        combination of the vertices' z plus a nonnegative combination of the rays' (an
        exact LP).  For an LCP z fixes w; for a mapping whose solver swapped pairs (a
        singular A1) w may still vary."""
        from fractions import Fraction

        from ..lcp.exact_lp import minimize

        if self.vertices is None:
            raise ProblemError("contains() needs a described piece (Solutions.pieces)")
        k = len(z)
        nv, nr = len(self.vertices), len(self.rays or ())
        cols = list(self.vertices) + list(self.rays or ())
        A = [[Fraction(c[i]) for c in cols] for i in range(k)]
        A.append([Fraction(1)] * nv + [Fraction(0)] * nr)
        b = [Fraction(v) for v in z] + [Fraction(1)]
        return minimize([0] * (nv + nr), A, b).status == "optimal"

    def as_dict(self, names: dict | None = None) -> dict:
        """Strict JSON: dimension, pattern and degenerate pairs (0-based beside the pair
        names), exact vertices and rays (``"p/q"`` strings in ``exact_*``, floats
        beside), and one :meth:`Solution.as_dict` per vertex."""
        from .._common.strict_json import exact_vector, finite_or_none, indexed
        from ..lcp.exact import to_float

        names = names or {}
        pn = names.get("z")

        def floats(vs):  # correctly rounded; null beyond the float range
            return None if vs is None else [[finite_or_none(to_float(v)) for v in p]
                                            for p in vs]

        def exacts(vs):
            return None if vs is None else [exact_vector(p) for p in vs]

        return {
            "kind": self.kind,
            "dimension": self.dimension,
            "bounded": None if self.rays is None else self.bounded,
            "pattern": None if self.pattern is None else indexed(self.pattern, pn),
            "degenerate_pairs": indexed(self.degenerate_pairs, pn),
            "index": self.index,
            "vertices": floats(self.vertices),
            "exact_vertices": exacts(self.vertices),
            "exact_vertices_w": exacts(self.vertices_w),
            "rays": floats(self.rays),
            "exact_rays": exacts(self.rays),
            "exact_rays_w": exacts(self.rays_w),
            "solutions": [s.as_dict(names) for s in self.solutions],
        }

    def summary(self, names: dict | None = None) -> str:
        """A few lines: the shape, the pattern, every vertex and ray, and what varies
        over the piece (ranges over the vertices, unbounded along a ray) and what is
        fixed."""
        names = names or {}
        pn = names.get("z")

        def pairs(ix):
            return "{" + ", ".join(str(pn[i]) if pn else str(i) for i in ix) + "}"

        if self.vertices is None:  # a pattern decided, not described
            return f"{self.kind}; pattern {pairs(self.pattern or ())}"
        dim = self.dimension
        shape = _SHAPES.get(dim, f"a {dim}-dimensional polytope")
        if self.rays:
            shape = {0: "a point", 1: "a half-line"}.get(dim, f"an unbounded {dim}-dimensional "
                                                              "polyhedron")
        head = [f"dimension {dim} ({shape})", f"pattern {pairs(self.pattern)}"]
        if self.degenerate_pairs:
            head.append(f"z = w = 0 on {pairs(self.degenerate_pairs)}")
        nv, nr = len(self.vertices), len(self.rays or ())
        head.append(f"{nv} vert{'ex' if nv == 1 else 'ices'}, {nr} ray{'' if nr == 1 else 's'}")
        lines = ["; ".join(head)]
        table = _table(self, names)
        for i in range(nv):
            if dim:  # the entries that vary, at this vertex
                text = "; ".join(", ".join(f"{n} = {_num(col[i])}" for n, col, up in ent
                                           if up is not None)
                                 for _, ent in table if not _fixed_only(ent))
            else:
                text = self.solutions[i].summary(names) if self.solutions else _point(self, i)
            lines.append(f"  vertex {i + 1}: {text}")
        for i, (r, rw) in enumerate(zip(self.rays or (), self.rays_w or (), strict=True)):
            lines.append(f"  ray {i + 1}: z + t ({', '.join(_num(x) for x in r)}), "
                         f"w + t ({', '.join(_num(x) for x in rw)}), t >= 0")
        if dim:
            lines.extend("  " + t for t in _varies(self, table))
        return "\n".join(lines)


def _floats(vs) -> np.ndarray:
    from ..lcp.exact import fractions_to_float

    if vs is None:
        return np.zeros((0, 0))
    return np.array([fractions_to_float(p) for p in vs], dtype=float).reshape(len(vs), -1)


def _point(piece: Piece, i: int) -> str:
    return ("z = (" + ", ".join(_num(v) for v in piece.vertices[i]) + "); w = ("
            + ", ".join(_num(v) for v in piece.vertices_w[i]) + ")")


#: quantities shown, in this order; the physics only for a contact problem
_SHOWN = ("z", "w", "reactions", "tangential_reactions", "accelerations", "gap_accelerations")


def _table(piece: Piece, names: dict) -> list:
    """Per quantity ``(title, [(entry name, values at the vertices, up)])`` for the
    entries that vary over the piece -- different at two vertices, or increased by a
    ray (``up``) -- and ``(title, [(entry name, value, None)])`` for the fixed ones.
    Exact in z and w; the physics compared as its correctly rounded floats."""
    cols = {"z": (piece.vertices, piece.rays or ()),
            "w": (piece.vertices_w, piece.rays_w or ())}
    for key in _SHOWN[2:]:
        if piece.solutions and getattr(piece.solutions[0], key) is not None:
            cols[key] = ([tuple(getattr(s, key)) for s in piece.solutions], None)
    out = []
    for key in _SHOWN:
        if key not in cols or not len(cols[key][0][0]):
            continue
        pts, rays = cols[key]
        lab = names.get(key)
        varying, fixed = [], []
        for j in range(len(pts[0])):
            col = [p[j] for p in pts]
            up = rays is not None and any(r[j] > 0 for r in rays)
            name = f"{key}[{lab[j] if lab else j}]"
            if up or min(col) != max(col):
                varying.append((name, col, up))
            else:
                fixed.append((name, col[0], None))
        out.append((key.replace("_", " "), varying + fixed))
    return out


def _fixed_only(entries) -> bool:
    return all(up is None for _, _, up in entries)


def _varies(piece: Piece, table) -> list[str]:
    """``varies: ...`` (ranges over the vertices, ``>=`` along a ray) and ``fixed: ...``."""
    varies, fixed = [], []
    for _, entries in table:
        for name, col, up in entries:
            if up is None:
                fixed.append(f"{name} = {_num(col)}")
            elif up:
                varies.append(f"{name} >= {_num(min(col))}")
            else:
                varies.append(f"{name} in [{_num(min(col))}, {_num(max(col))}]")
    out = []
    if varies:
        note = (" (the physics over the vertices; the rays move z and w)"
                if piece.rays and piece.solutions and piece.solutions[0].reactions is not None
                else "")
        out.append("varies: " + ", ".join(varies) + note)
    if fixed:
        out.append("fixed: " + ", ".join(fixed))
    return out


@dataclass(frozen=True, kw_only=True)
class Component:
    """A connected component of the union of the pieces.

    Two pieces meet exactly when they share a vertex: the intersection of ``P_a`` and
    ``P_b`` is the face of each where ``z_{a-b} = 0`` and ``w_{b-a} = 0``, and a
    nonempty face of a pointed polyhedron has a vertex.

    Attributes
    ----------
    pieces : tuple of int
        Positions in ``Solutions.pieces`` (0-based).
    dimension : int
        The largest dimension of its pieces.
    bounded : bool
        No piece has a ray.
    """

    pieces: tuple[int, ...]
    dimension: int
    bounded: bool

    def as_dict(self) -> dict:
        return {"pieces": list(self.pieces), "dimension": self.dimension,
                "bounded": self.bounded}

    def summary(self) -> str:
        which = ", ".join(str(i + 1) for i in self.pieces)
        kind = "bounded" if self.bounded else "unbounded"
        return (f"piece{'s' if len(self.pieces) != 1 else ''} {which} (dimension "
                f"{self.dimension}, {kind})")
