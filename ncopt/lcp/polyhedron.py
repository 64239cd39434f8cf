"""Exact vertices and extreme rays of a small pointed polyhedron (double description).

A polyhedron ``P = {u : A u = b, G u >= h}`` is first restricted to its affine hull
of the equations, ``u = u0 + N t`` (N a basis of the null space of A, exact rationals),
then homogenised: ``C = {(t, s) : (G N) t + (G u0 - h) s >= 0, s >= 0}``.  When P is
pointed (``G N`` has full column rank: no line in P) the extreme rays of the cone C are
its vertices (s > 0, divided by s) and its extreme rays (s = 0).  They are found by the
double-description method of Motzkin, Raiffa, Thompson and Thrall: start from the
simplicial cone of d + 1 independent rows, add the other rows one at a time, and join a
ray on the positive side with one on the negative side exactly when they are adjacent
(the combinatorial test: no third ray is tight on every row both are tight on).

Everything is exact: python-flint rationals (fmpq) for the affine hull, the rows
scaled to integers and the rays kept as primitive integer vectors (Python ints) for
the double description, so a vertex is the exact rational it is.  Meant for the
small polyhedra of :mod:`ncopt.solvers.continua` (a handful of dimensions, tens of
rows); a :class:`ncopt._common.deadline.Deadline` is checked at every row.

References
----------
T. S. Motzkin, H. Raiffa, G. L. Thompson, R. M. Thrall, "The double description
method", Contributions to the Theory of Games II (1953); K. Fukuda, A. Prodon, "Double
description method revisited", Combinatorics and Computer Science (1996) -- the
combinatorial adjacency test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ProblemError

__all__ = ["solve_linear", "VRep", "vertices_and_rays", "affine_hull"]


@dataclass(frozen=True)
class VRep:
    """``vertices`` and extreme ``rays`` (tuples of fmpq, sorted) of a nonempty
    pointed polyhedron: it is ``conv(vertices) + cone(rays)``.  Each ray is scaled so
    that its largest entry in absolute value is 1."""

    vertices: tuple
    rays: tuple


def _lcm_row(row) -> list[int]:
    """A rational row times the lcm of its denominators (integers, same signs)."""
    den = 1
    for v in row:
        d = int(v.q)
        den = den * d // math.gcd(den, d)
    return [int(v.p) * (den // int(v.q)) for v in row]


def _primitive(r: list[int]) -> tuple[int, ...]:
    g = 0
    for v in r:
        g = math.gcd(g, v)
    return tuple(v // g for v in r) if g > 1 else tuple(r)


def affine_hull(A, b):
    """``(u0, N)``: one solution of ``A u = b`` and a basis of the null space of A
    (columns, as lists of fmpq), or None when ``A u = b`` has no solution.

    ``A`` is a list of m >= 1 rows of n fmpq, ``b`` m fmpq.
    """
    import flint

    n = len(A[0]) if A else None
    if n is None:
        raise ProblemError("affine_hull needs the number of unknowns: pass at least one row")
    return solve_linear(A, b, n, coerce=flint.fmpq, is_zero=lambda v: v == 0,
                        inverse=lambda v: 1 / v)


def solve_linear(A, b, n: int, *, coerce, is_zero, inverse):
    """Every u with ``A u = b`` over an exact field, by Gauss-Jordan elimination:
    ``(u0, N)`` -- a particular solution and a basis of the null space of A (lists of
    field elements) -- or None when the system is inconsistent.

    The field is given by ``coerce`` (numbers to its elements), ``is_zero`` (an exact
    test: every pivot decision is exact) and ``inverse``; rationals (:func:`affine_hull`)
    or a number field (:mod:`ncopt.solvers._cone_field`).
    """
    rows = [[coerce(v) for v in row] + [coerce(bi)] for row, bi in zip(A, b, strict=True)]
    m = len(rows)
    pivots = []
    r = 0
    for c in range(n):
        if r == m:
            break
        p = next((i for i in range(r, m) if not is_zero(rows[i][c])), None)
        if p is None:
            continue
        rows[r], rows[p] = rows[p], rows[r]
        inv = inverse(rows[r][c])
        rows[r] = [v * inv for v in rows[r]]
        for i in range(m):
            if i != r and not is_zero(rows[i][c]):
                f = rows[i][c]
                rows[i] = [a - f * bb for a, bb in zip(rows[i], rows[r], strict=True)]
        pivots.append(c)
        r += 1
    if any(not is_zero(row[n]) for row in rows[r:]):
        return None
    zero, one = coerce(0), coerce(1)
    u0 = [zero] * n
    for i, c in enumerate(pivots):
        u0[c] = rows[i][n]
    N = []
    for f in (c for c in range(n) if c not in pivots):
        col = [zero] * n
        col[f] = one
        for i, c in enumerate(pivots):
            col[c] = -rows[i][f]
        N.append(col)
    return u0, N


def vertices_and_rays(n: int, A, b, G, h, *, deadline=None) -> VRep | None:
    """The vertices and extreme rays of ``{u in Q^n : A u = b, G u >= h}``, exactly.

    Parameters
    ----------
    n : int
        Number of unknowns.
    A, b : list of rows of rationals, list of rationals
        Equations (possibly none); int, Fraction, fmpq or float (its exact value).
    G, h : list of rows of rationals, list of rationals
        Inequalities ``G u >= h``; together with the equations they must bound no line
        (the polyhedron is pointed -- e.g. ``u >= 0`` among them).
    deadline : Deadline, optional
        Checked at every row added (``TimeLimitReached`` for the caller).

    Returns
    -------
    VRep or None
        The vertices and rays as fmpq; None when the polyhedron is empty.

    Raises
    ------
    ValueError
        The polyhedron contains a line.

    Examples
    --------
    >>> from ncopt.lcp.polyhedron import vertices_and_rays
    >>> v = vertices_and_rays(2, [[1, 1]], [1], [[1, 0], [0, 1]], [0, 0])
    >>> [tuple(map(str, p)) for p in v.vertices], v.rays       # the segment x + y = 1
    ([('0', '1'), ('1', '0')], ())
    """
    import flint

    from .exact import fmpq_of

    q = flint.fmpq

    def rational(v):
        return v if type(v) is q else fmpq_of(v)

    A = [[rational(v) for v in row] for row in A]
    b = [rational(v) for v in b]
    G = [[rational(v) for v in row] for row in G]
    h = [rational(v) for v in h]
    zero = flint.fmpq(0)
    hull = affine_hull(A, b) if A else ([zero] * n, [[flint.fmpq(int(i == j)) for i in range(n)]
                                                    for j in range(n)])
    if hull is None:
        return None
    u0, N = hull
    d = len(N)
    # rows of the cone in (t, s): (G N) t + (G u0 - h) s >= 0, and s >= 0
    cone = []
    for row, hi in zip(G, h, strict=True):
        nz = [i for i in range(n) if row[i] != 0]
        gn = [sum((row[i] * col[i] for i in nz), zero) for col in N]
        g0 = sum((row[i] * u0[i] for i in nz), zero) - hi
        if not any(gn):
            if g0 < 0:
                return None  # a constant row that fails
            continue  # a constant row that holds: no constraint
        cone.append(_integer_row(gn + [g0]))
    cone.append([0] * d + [1])
    rays = _double_description(cone, d + 1, deadline)
    vertices, directions = [], []
    for r in rays:
        t, s = r[:d], r[d]
        if s > 0:
            ts = [flint.fmpq(tj, s) for tj in t]
            vertices.append(tuple(u0[i] + sum((ts[j] * N[j][i] for j in range(d) if t[j]),
                                              zero) for i in range(n)))
        else:
            u = [sum((t[j] * N[j][i] for j in range(d) if t[j]), zero) for i in range(n)]
            top = max(abs(v) for v in u)
            directions.append(tuple(v / top for v in u))
    if not vertices:
        return None
    return VRep(tuple(sorted(vertices)), tuple(sorted(directions)))


def _integer_row(row) -> list[int]:
    return list(_primitive(_lcm_row(row)))


def _independent_rows(rows: list[list[int]], D: int) -> list[int]:
    """Indices of D linearly independent rows (exact elimination), or fewer when the
    rows have rank < D."""
    import flint

    basis: list[tuple[int, list]] = []  # (pivot column, reduced row)
    chosen = []
    for idx, row in enumerate(rows):
        v = [flint.fmpq(x) for x in row]
        for c, br in basis:
            if v[c] != 0:
                f = v[c] / br[c]
                v = [a - f * bb for a, bb in zip(v, br, strict=True)]
        c = next((j for j in range(D) if v[j] != 0), None)
        if c is None:
            continue
        basis.append((c, v))
        chosen.append(idx)
        if len(chosen) == D:
            break
    return chosen


def _double_description(rows: list[list[int]], D: int, deadline) -> list[tuple[int, ...]]:
    """Extreme rays of the pointed cone ``{x in R^D : row . x >= 0 for every row}``."""
    start = _independent_rows(rows, D)
    if len(start) < D:
        raise ProblemError("the polyhedron contains a line (its rows have rank < its "
                           "dimension); vertices_and_rays needs a pointed polyhedron")
    import flint

    B = flint.fmpq_mat(D, D, [v for i in start for v in rows[i]])
    Binv = B.inv()
    rays: list[tuple[int, ...]] = []
    tight: list[int] = []
    full = 0
    for i in start:
        full |= 1 << i
    for j in range(D):
        col = [Binv[i, j] for i in range(D)]
        rays.append(_primitive(_lcm_row(col)))
        tight.append(full & ~(1 << start[j]))
    done = set(start)
    for idx, row in enumerate(rows):
        if idx in done:
            continue
        if deadline is not None:
            deadline.check()
        vals = [sum(a * x for a, x in zip(row, r, strict=True)) for r in rays]
        pos = [i for i, v in enumerate(vals) if v > 0]
        neg = [i for i, v in enumerate(vals) if v < 0]
        bit = 1 << idx
        new_rays, new_tight = [], []
        for i, v in enumerate(vals):
            if v > 0:
                new_rays.append(rays[i])
                new_tight.append(tight[i])
            elif v == 0:
                new_rays.append(rays[i])
                new_tight.append(tight[i] | bit)
        for p in pos:
            for m in neg:
                common = tight[p] & tight[m]
                if common.bit_count() < D - 2:
                    continue
                if any(t & common == common for i, t in enumerate(tight) if i not in (p, m)):
                    continue  # a third ray is tight wherever both are: not adjacent
                vp, vm = vals[p], -vals[m]
                new = [vp * a + vm * c for a, c in zip(rays[m], rays[p], strict=True)]
                new_rays.append(_primitive(new))
                new_tight.append(common | bit)
        rays, tight = new_rays, new_tight
        done.add(idx)
    return rays
