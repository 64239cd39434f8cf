"""An infinite solution set described exactly: its maximal convex pieces and components.

The solution set of ``w = M z + q`` is the union over the complementary patterns a of
the polyhedra

    P_a = {z : z_a >= 0, z_~a = 0, w = M z + q >= 0, w_a = 0}          (pointed: z >= 0)

(:class:`ncopt.solvers.pieces.Piece`).  Three facts make it computable from the
solutions a method found:

* *patterns through a point.*  With ``S(Q)`` the pairs where z is not identically 0 on
  a set Q of solutions and ``Z(Q)`` those where w is, ``Q <= P_b`` iff
  ``S(Q) <= b <= Z(Q)``.  For one solution v that is the interval from
  ``P = {z_i > 0}`` to ``P + D``, ``D = {z_i = w_i = 0}``: the pieces through v are the
  ``2^|D|`` polyhedra ``P_b`` of that interval.  Two polyhedra with the same
  ``(S, Z)`` are equal, so containment is decided exactly and combinatorially, and a
  piece is *maximal* when no pattern of its interval carries a larger one;
* *pieces meet at vertices.*  ``P_a`` and ``P_b`` intersect in the face of each where
  ``z_{a-b} = 0`` and ``w_{b-a} = 0``; a nonempty face of a pointed polyhedron has a
  vertex.  So pieces that intersect share a vertex, and the connected components of
  the union are those of the graph "shares a vertex";
* *closure.*  Starting from the solutions found, visiting every pattern through every
  vertex met reaches every piece of their connected components, exactly.

Each ``P_b`` is described by its exact vertices and extreme rays
(:func:`ncopt.lcp.polyhedron.vertices_and_rays`, double description; a nonsingular
``M_bb`` carries at most one point, found without it).  A method with a completeness
proof reports a point of every nonempty pattern's polyhedron or proves it isolated, so
its pieces are all of them; any other method's pieces are those of the components
through what it found.

References
----------
K. G. Murty, *Linear Complementarity, Linear and Nonlinear Programming* (1988), ch. 3;
D. Avis, G. D. Rosenberg, R. Savani, B. von Stengel, "Enumeration of Nash equilibria
for two-player games", Economic Theory 42 (2010) -- maximal Nash subsets of a
degenerate game are the same construction on a bimatrix game's LCP.
"""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import dataclass, field

from .._common.deadline import TimeLimitReached

__all__ = ["MAX_DEGENERATE", "Description", "LcpPiece", "describe", "pattern_polyhedron"]

#: A vertex with more pairs ``z_i = w_i = 0`` than this is not expanded (2^|D| patterns
#: pass through it); the description then says it is incomplete.
MAX_DEGENERATE = 14


@dataclass(frozen=True, kw_only=True)
class LcpPiece:
    """One pattern's polyhedron in the LCP's own variables (exact fmpq).

    ``S`` (z not identically 0) and ``Z`` (w identically 0) are its support sets;
    ``pattern`` is the pattern it was computed for (``S <= pattern <= Z``)."""

    pattern: tuple[int, ...]
    vertices: tuple
    vertices_w: tuple
    rays: tuple
    rays_w: tuple
    S: frozenset
    Z: frozenset

    @property
    def key(self) -> tuple:
        return (self.S, self.Z)


@dataclass(frozen=True, kw_only=True)
class Description:
    """The maximal pieces (``pieces``, sorted), the components (tuples of positions in
    ``pieces``), whether the closure ran to its end (``complete``; ``message`` says why
    not) and counts (``info``)."""

    pieces: tuple
    components: tuple
    complete: bool
    message: str | None = None
    info: dict = field(default_factory=dict)


def _key(z) -> tuple:
    """A dictionary key of an fmpq vector (hashing fmpq itself is slow)."""
    return tuple(v.p for v in z) + tuple(v.q for v in z)


class _Data:
    """The exact data (rows of M, q as fmpq) and the w of every point met (cached)."""

    def __init__(self, lcp):
        import flint

        em, eq = lcp.exact
        self.em = em
        self.k = lcp.k
        self.M = em.entries
        self.q = list(eq)
        self.zero = flint.fmpq(0)
        self.one = flint.fmpq(1)
        self._w: dict[tuple, tuple] = {}

    def w_of(self, z) -> tuple:
        key = _key(z)
        w = self._w.get(key)
        if w is None:
            nz = [j for j in range(self.k) if z[j] != 0]
            w = self._w[key] = tuple(self.q[i] + sum((self.M[i][j] * z[j] for j in nz), self.zero)
                                   for i in range(self.k))
        return w

    def dir_of(self, d) -> tuple:
        nz = [j for j in range(self.k) if d[j] != 0]
        return tuple(sum((self.M[i][j] * d[j] for j in nz), self.zero) for i in range(self.k))

    def only_point(self, a: list[int], z, w, *, deadline=None) -> bool:
        """Is the solution ``(z, w)`` the only point of ``P_a`` (a in its interval)?
        Then no direction d leaves it: ``d_~a = 0``, ``(M d)_a = 0``, ``d_i >= 0`` where
        ``z_i = 0`` and ``(M d)_i >= 0`` where ``w_i = 0`` -- a cone on the degenerate
        pairs alone, far fewer rows than ``P_a`` itself."""
        from ..lcp.polyhedron import vertices_and_rays

        inside = set(a)
        n = len(a)
        A = [[self.M[i][j] for j in a] for i in a]
        G = [[self.one if t == s else self.zero for t in range(n)]
             for s, i in enumerate(a) if z[i] == 0]
        G += [[self.M[i][j] for j in a] for i in range(self.k)
              if i not in inside and w[i] == 0]
        try:
            cone = vertices_and_rays(n, A, [self.zero] * n, G, [self.zero] * len(G),
                                     deadline=deadline)
        except ValueError:  # a line of directions: not a point
            return False
        return not cone.rays


def pattern_polyhedron(data: _Data, pattern, *, point=None, deadline=None) -> LcpPiece | None:
    """The exact vertices and rays of ``P_pattern`` (None when empty).  ``point``, a
    solution known to lie in it, settles a nonsingular ``M_aa`` (then ``P_a`` is that
    point alone) without the double description."""
    from ..lcp.polyhedron import vertices_and_rays

    k = data.k
    a = sorted(int(i) for i in pattern)
    inside = set(a)
    rest = [i for i in range(k) if i not in inside]
    zero = data.zero
    if point is not None and (not a or data.em.minor(a) != 0
                              or data.only_point(a, *point, deadline=deadline)):
        z, w = point
        vr_vertices, vr_rays = [tuple(z[i] for i in a)], []
    elif not a:
        if any(v < 0 for v in data.q):
            return None
        vr_vertices, vr_rays = [()], []
    else:
        A = [[data.M[i][j] for j in a] for i in a]
        b = [-data.q[i] for i in a]
        G = [[data.one if i == j else zero for j in range(len(a))] for i in range(len(a))]
        G += [[data.M[i][j] for j in a] for i in rest]
        h = [zero] * len(a) + [-data.q[i] for i in rest]
        vr = vertices_and_rays(len(a), A, b, G, h, deadline=deadline)
        if vr is None:
            return None
        vr_vertices, vr_rays = vr.vertices, vr.rays

    def embed(u):
        z = [zero] * k
        for t, i in enumerate(a):
            z[i] = u[t]
        return tuple(z)

    vertices = [embed(u) for u in vr_vertices]
    vertices_w = [data.w_of(z) for z in vertices]
    rays, rays_w = [], []
    for u in vr_rays:
        d = embed(u)
        dw = data.dir_of(d)
        top = max(max(d), max(dw))  # both >= 0 on a ray of the solution set
        rays.append(tuple(v / top for v in d))
        rays_w.append(tuple(v / top for v in dw))
    S = frozenset(i for i in range(k) if any(p[i] != 0 for p in vertices + rays))
    Z = frozenset(i for i in range(k) if all(p[i] == 0 for p in vertices_w + rays_w))
    order = sorted(range(len(vertices)), key=lambda t: vertices[t])
    rorder = sorted(range(len(rays)), key=lambda t: rays[t])
    return LcpPiece(pattern=tuple(a), vertices=tuple(vertices[t] for t in order),
                    vertices_w=tuple(vertices_w[t] for t in order),
                    rays=tuple(rays[t] for t in rorder),
                    rays_w=tuple(rays_w[t] for t in rorder), S=S, Z=Z)


def dimension(vertices, rays) -> int:
    """Affine dimension of ``conv(vertices) + cone(rays)`` (exact rank)."""
    import flint

    from ..lcp.exact import fmpq_of

    if not vertices:
        return -1
    v0 = [fmpq_of(x) for x in vertices[0]]
    rows = [[fmpq_of(a) - b for a, b in zip(v, v0, strict=True)] for v in vertices[1:]]
    rows += [[fmpq_of(x) for x in r] for r in rays]
    if not rows:
        return 0
    m = flint.fmpq_mat(len(rows), len(v0), [x for r in rows for x in r])
    return int(m.rank())


def describe(lcp, points, *, deadline=None, max_degenerate: int = MAX_DEGENERATE) -> Description:
    """The maximal pieces of the connected components of the solution set that contain
    ``points`` (exact ``(z, w)`` pairs, Fractions or fmpq), and those components.

    Visits every pattern through every vertex met (see the module notes), deciding each
    polyhedron exactly; stops cleanly at the ``deadline`` or at a vertex with more than
    ``max_degenerate`` pairs ``z_i = w_i = 0`` (``complete=False`` with the reason).
    """
    from ..lcp.exact import fmpq_of

    data = _Data(lcp)
    polys: dict[tuple, LcpPiece | None] = {}
    seen: set[tuple] = set()
    queue = deque()
    for z, w in points:
        queue.append((tuple(map(fmpq_of, z)), tuple(map(fmpq_of, w))))
    message = None
    stats = {"vertices_visited": 0, "patterns": 0, "nontrivial_patterns": 0,
             "skipped_vertices": 0}
    try:
        while queue:
            z, w = queue.popleft()
            if _key(z) in seen:
                continue
            if deadline is not None:
                deadline.check()
            seen.add(_key(z))
            stats["vertices_visited"] += 1
            P = [i for i in range(data.k) if z[i] > 0]
            D = [i for i in range(data.k) if z[i] == 0 and w[i] == 0]
            if len(D) > max_degenerate:
                stats["skipped_vertices"] += 1
                message = (f"a vertex has {len(D)} pairs with z = w = 0 (more than "
                           f"{max_degenerate}): the 2^{len(D)} patterns through it were not "
                           "visited")
                continue
            for size in range(len(D) + 1):
                for T in itertools.combinations(D, size):
                    b = tuple(sorted(P + list(T)))
                    if b in polys:
                        continue
                    if deadline is not None:
                        deadline.check()
                    stats["patterns"] += 1
                    poly = polys[b] = pattern_polyhedron(data, b, point=(z, w),
                                                         deadline=deadline)
                    stats["nontrivial_patterns"] += len(poly.vertices) > 1 or bool(poly.rays)
                    for v, vw in zip(poly.vertices, poly.vertices_w, strict=True):
                        if _key(v) not in seen:
                            queue.append((v, vw))
    except TimeLimitReached:
        message = "time_limit reached while describing the pieces; the list may be partial"
    pieces = _maximal(polys)
    components = _components(pieces)
    stats["pieces"] = len(pieces)
    stats["components"] = len(components)
    return Description(pieces=tuple(pieces), components=tuple(components),
                       complete=message is None, message=message, info=stats)


def _maximal(polys: dict) -> list[LcpPiece]:
    """One piece per (S, Z) class that no pattern of its interval enlarges."""
    classes: dict[tuple, LcpPiece] = {}
    for b in sorted(polys, key=lambda b: (len(b), b)):
        p = polys[b]
        if p is not None:
            classes.setdefault(p.key, p)
    def mask(ix):
        return sum(1 << int(i) for i in ix)

    carried = [(mask(b), q.key) for b, q in polys.items() if q is not None]
    out = []
    for key, p in classes.items():
        S, Z = mask(key[0]), mask(key[1])
        # a pattern b with S <= b <= Z carries a polyhedron containing p; another class
        # there is a larger one
        if not any(k != key and not (S & ~b) and not (b & ~Z) for b, k in carried):
            out.append(p)
    out.sort(key=lambda p: (p.vertices[0], sorted(p.S)))
    return out


def _components(pieces: list[LcpPiece]) -> list[tuple[int, ...]]:
    """Connected components of "shares a vertex" (union-find)."""
    parent = list(range(len(pieces)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    owner: dict[tuple, int] = {}
    for i, p in enumerate(pieces):
        for v in p.vertices:
            j = owner.setdefault(_key(v), i)
            ri, rj = find(i), find(j)
            if ri != rj:
                parent[max(ri, rj)] = min(ri, rj)
    groups: dict[int, list[int]] = {}
    for i in range(len(pieces)):
        groups.setdefault(find(i), []).append(i)
    return sorted(tuple(g) for g in groups.values())


# -- in the variables of Solution ---------------------------------------------------------
def solution_pieces(desc: Description, lcp, make, swap=()) -> tuple[tuple, tuple]:
    """``(pieces, components)`` of ``desc`` as public :class:`Piece` and
    :class:`Component` records in the variables of :class:`ncopt.Solution`: ``make``
    dresses a :class:`FoundSolution` (a vertex) as a Solution (the physics of a contact
    problem); ``swap`` are the pairs whose z and w the solving LCP exchanged (a
    mapping with a singular A1), so the pattern is recomputed from the dressed
    vertices and rays."""
    from ..lcp.exact import fractions_to_float, to_fraction
    from ._backend import FoundSolution
    from .pieces import Component, Piece

    em, _ = lcp.exact
    swapped = set(swap)

    def sign(ix):
        if not ix:
            return 1
        m = em.minor(list(ix))
        return 0 if m == 0 else (1 if m > 0 else -1)

    pieces = []
    for p in desc.pieces:
        dim = dimension(p.vertices, p.rays)
        kind = "point" if dim == 0 else "continuum"
        sols = []
        for z, w in zip(p.vertices, p.vertices_w, strict=True):
            z, w = tuple(map(to_fraction, z)), tuple(map(to_fraction, w))
            support = tuple(i for i, v in enumerate(z) if v > 0)
            deg = any(a == 0 and b == 0 for a, b in zip(z, w, strict=True))
            sols.append(make(FoundSolution(z=fractions_to_float(z), exact_z=z,
                                           index=sign(support), degenerate=deg,
                                           pattern=tuple(sorted(p.S)), piece=kind,
                                           exact_w=w)))
        vz = tuple(tuple(s.exact) for s in sols)
        vw = tuple(tuple(s.exact_w) for s in sols)
        rays = [(tuple(map(to_fraction, r)), tuple(map(to_fraction, r_w)))
                for r, r_w in zip(p.rays, p.rays_w, strict=True)]
        rz = tuple(tuple(r_w[i] if i in swapped else r[i] for i in range(len(r)))
                   for r, r_w in rays)
        rw = tuple(tuple(r[i] if i in swapped else r_w[i] for i in range(len(r)))
                   for r, r_w in rays)
        k = len(vz[0])
        S = tuple(i for i in range(k) if any(v[i] != 0 for v in vz + rz))
        Z = tuple(i for i in range(k) if all(v[i] == 0 for v in vw + rw))
        pieces.append(Piece(kind=kind, z=vz[0], w=vw[0], index=sign(sorted(p.S)), pattern=S,
                            floats=None, vertices=vz,
                            vertices_w=vw, rays=rz, rays_w=rw, dimension=dim,
                            degenerate_pairs=tuple(i for i in Z if i not in S),
                            solutions=tuple(sols)))
    components = tuple(Component(pieces=tuple(c),
                                 dimension=max(pieces[i].dimension for i in c),
                                 bounded=all(pieces[i].bounded for i in c))
                       for c in desc.components)
    return tuple(pieces), components
