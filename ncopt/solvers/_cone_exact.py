"""Exact solution of a mode combination with at most one unknown slip direction.

No slipping contact (or every direction fixed and rational): ``L u = c`` is linear over
Q, solved exactly (:func:`solve_fixed`), and its solution set -- a point or an affine
set -- is decided by :func:`ncopt.solvers._cone_feasible.analyse`.

One slipping contact with unknown direction d = (x, y), x^2 + y^2 = 1 (:func:`solve_one`):

1. Eliminate the constant columns L0 exactly: with ``E [L0 | I] = rref``, the rows Y of
   E below rank(L0) span the left null space of L0, and ``L u = c`` is solvable in the
   other unknowns iff ``Y (c - col_N(d) N - col_s(d) s) = 0`` -- at most 5 independent
   rows (``Y g0, Y g1, Y g2, Y h1, Y h2`` span them) in the two unknowns (N, s), after
   rows that carry no d and no unknown are checked (``Y c = 0`` there, else no solution
   for any direction).
2. Parametrise the circle by the half-angle tangent: ``x = (1 - t^2)/(1 + t^2)``,
   ``y = 2t/(1 + t^2)``; multiplied by ``1 + t^2`` the rows are polynomial, of degree
   <= 2 in t.  The parametrisation misses d = (-1, 0) (t = infinity): that direction is
   solved separately, as a fixed rational direction.
3. With rho the generic rank (over Q(t)) of the 2 columns and rho' that of the augmented
   matrix: if rho' > rho, a direction can only be consistent where every
   (rho + 1)-minor of the augmented matrix vanishes: the real roots of their gcd g (g != 0).
   Each irreducible factor f of g and each of its real roots theta (isolated exactly) is
   a candidate; the system is then solved *exactly* in the number field Q(theta)
   (:mod:`ncopt.solvers._cone_field`), so zero tests are exact and signs are decided.
4. If rho' = rho = 2 the system is consistent for every direction: N(t), s(t) and every
   quantity are rational functions of t.  Their signs change only at real roots of the
   numerators and denominators of the conditions: those roots are candidates (step 3),
   and one rational sample per open interval between them decides the whole interval
   exactly -- an interval where every condition holds is an *arc* of solutions (a
   continuum of slip directions).  rho' = rho < 2 leaves N or s free for every direction:
   reported undecided (degenerate).

Every step is exact; nothing is sampled except the one rational point per interval, whose
verdict holds on the interval because no condition changes sign there.

References
----------
S. Basu, R. Pollack, M.-F. Roy, *Algorithms in Real Algebraic Geometry* (2006), ch. 10
(real root isolation, sign determination on intervals); F. Pfeiffer, C. Glocker,
*Multibody Dynamics with Unilateral Contacts* (1996) for the modes.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from ._cone_data import phys_values
from ._cone_feasible import Verdict, analyse, holds
from ._cone_field import QQ, NumberField, affine_solve, real_roots

__all__ = ["Found", "Reduced", "reduce_system", "solve_pivots", "solve_fixed", "solve_one",
           "with_fixed"]


@dataclass(frozen=True)
class Found:
    """One verdict of a mode combination: the field of its numbers, the slip directions
    (contact -> (x, y) in F) and what :func:`analyse` said; ``arc`` is set for a
    continuum of directions: ``(t_low, t_high)`` balls or None for an infinite end."""

    field: object
    directions: dict
    verdict: Verdict
    arc: tuple | None = None


def _transpose(columns, n):
    return [[col[r] for col in columns] for r in range(n)]


def solve_fixed(prob, system, F=QQ, directions=None) -> Found:
    """Every solution of a system whose slip directions are all known (in F)."""
    directions = dict(directions or {})
    for j, d in system.fixed.items():
        directions.setdefault(j, (F.coerce(d[0]), F.coerce(d[1])))
    n0 = len(system.columns)
    sol = affine_solve(F, _transpose(system.columns, prob.n), system.c, n0)
    if sol is None:
        return Found(F, directions, Verdict("empty", reason="inconsistent"))
    x0, basis = sol
    q0 = phys_values(prob, system, F, x0, [], directions)
    dirs = [phys_values(prob, system, F, z, [], directions) for z in basis]
    return Found(F, directions, analyse(F, q0, dirs, system.conditions))


# -- one free direction -----------------------------------------------------------------------
@dataclass
class Reduced:
    """The elimination of L0 (step 1): E's top rows and pivots, Z0, the compressed rows.

    ``rows[i] = (a0, a1, a2, b1, b2) per free slipping contact, then cc``: row i reads
    ``sum_j (a0 + a1 x_j + a2 y_j) N_j + (b1 x_j + b2 y_j) s_j = cc``.
    """

    top: list  # rows of E above rank(L0) (solve for the pivot unknowns)
    pivots: list
    null: list  # basis of the null space of L0 (rational vectors)
    rows: list
    consistent: bool


def reduce_system(prob, system) -> Reduced:
    """Eliminate the constant columns exactly (step 1 of the module notes), any p."""
    from flint import fmpq, fmpq_mat

    n, n0 = prob.n, len(system.columns)
    M = fmpq_mat(n, n0 + n, [v for r in range(n) for v in
                             [col[r] for col in system.columns] + [fmpq(int(r == i))
                                                                   for i in range(n)]])
    R, _rank = M.rref()
    R = R.tolist()
    pivots = []
    for i in range(n):
        col = next((c for c in range(n0) if R[i][c] != 0), None)
        if col is None:
            break
        pivots.append(col)
    rank0 = len(pivots)
    top = [R[i][n0:] for i in range(rank0)]
    Y = [R[i][n0:] for i in range(rank0, n)]
    null = []
    for free in (c for c in range(n0) if c not in pivots):
        v = [fmpq(0)] * n0
        v[free] = fmpq(1)
        for i, col in enumerate(pivots):
            v[col] = -R[i][free]
        null.append(v)

    def dot(y, v):
        return sum((a * b for a, b in zip(y, v, strict=True) if a != 0), fmpq(0))

    vectors = [vec for (_j, _u, *five) in system.free for vec in five] + [system.c]
    width = len(vectors) - 1
    vecs = [[dot(y, v) for v in vectors] for y in Y]
    # compress: rows whose coefficients vanish after elimination must have cc = 0
    q = len(vecs)
    if q == 0:
        return Reduced(top, pivots, null, [], True)
    S = fmpq_mat(q, width + 1 + q, [v for i, row in enumerate(vecs) for v in
                                    row + [fmpq(int(i == t)) for t in range(q)]])
    T, _ = S.rref()
    rows, consistent = [], True
    for row in T.tolist():
        if any(v != 0 for v in row[:width]):
            rows.append(tuple(row[:width + 1]))
        elif row[width] != 0:
            consistent = False
    return Reduced(top, pivots, null, rows, consistent)


def solve_pivots(red, zero, b):
    """The pivot unknowns of ``L0 u = b`` (b with ``Y b = 0``), the others zero."""
    u = [zero] * (len(red.pivots) + len(red.null))
    for i, col in enumerate(red.pivots):
        u[col] = sum((e * bi for e, bi in zip(red.top[i], b, strict=True) if e != 0), zero)
    return u


def _polys(rows):
    """The rows as polynomials in t, times (1 + t^2): (P_N, P_s, P_c) per row."""
    from flint import fmpq_poly

    one_t2, one_mt2, two_t = fmpq_poly([1, 0, 1]), fmpq_poly([1, 0, -1]), fmpq_poly([0, 2])
    out = []
    for a0, a1, a2, b1, b2, cc in rows:
        out.append((a0 * one_t2 + a1 * one_mt2 + a2 * two_t, b1 * one_mt2 + b2 * two_t,
                    cc * one_t2))
    return out


def _det(mat):
    if len(mat) == 1:
        return mat[0][0]
    if len(mat) == 2:
        return mat[0][0] * mat[1][1] - mat[0][1] * mat[1][0]
    return sum(((-1) ** c * mat[0][c] * _det([row[:c] + row[c + 1:] for row in mat[1:]])
                for c in range(len(mat))), 0 * mat[0][0])


def _minors(mat, size, cols):
    out = []
    for rs in itertools.combinations(range(len(mat)), size):
        for cs in itertools.combinations(cols, size):
            d = _det([[mat[r][c] for c in cs] for r in rs])
            if not d.is_zero():
                out.append((rs, cs, d))
    return out


def _rank(mat, cols) -> int:
    for size in range(min(len(mat), len(cols)), 0, -1):
        if _minors(mat, size, cols):
            return size
    return 0


def _gcd(polys):
    g = polys[0]
    for p in polys[1:]:
        g = g.gcd(p)
    return g


def _fields_of(poly):
    """(field, t) for every real root of poly (exact: Q for rational roots)."""
    from flint import fmpq

    out = []
    _c, factors = poly.factor()
    for f, _mult in factors:
        if f.degree() == 1:
            a, b = f.coeffs()  # a + b t
            out.append((QQ, -fmpq(a) / fmpq(b)))
        else:
            for idx in range(len(real_roots(f))):
                K = NumberField(f, idx)
                out.append((K, K.gen()))
    return out


def _circle(F, t):
    one = F.coerce(1)
    den = one + t * t
    return (one - t * t) / den, (t + t) / den


def _at(prob, system, red, F, t) -> Found:
    """The exact solutions at one direction parameter t (in F)."""
    x, y = _circle(F, t)
    (j, _u, g0, g1, g2, h1, h2), = system.free
    A = [[a0 + a1 * x + a2 * y, b1 * x + b2 * y] for a0, a1, a2, b1, b2, _cc in red.rows]
    b = [row[5] for row in red.rows]
    sol = affine_solve(F, A, b, 2)
    directions = {j: (x, y)}
    for jj, d in system.fixed.items():
        directions[jj] = (F.coerce(d[0]), F.coerce(d[1]))
    if sol is None:
        return Found(F, directions, Verdict("empty", reason="inconsistent"))
    (N, s), vbasis = sol
    colN = [a + x * b1_ + y * c2 for a, b1_, c2 in zip(g0, g1, g2, strict=True)]
    cols = [x * a + y * b_ for a, b_ in zip(h1, h2, strict=True)]
    zero = F.coerce(0)

    def u0_of(N, s, rhs):
        return solve_pivots(red, zero, [ci - cn * N - cs * s
                                        for ci, cn, cs in zip(rhs, colN, cols, strict=True)])

    u0 = u0_of(N, s, system.c)
    q0 = phys_values(prob, system, F, u0, [(N, s)], directions)
    dirs = [phys_values(prob, system, F, z, [(zero, zero)], directions) for z in red.null]
    for dN, ds in vbasis:
        dirs.append(phys_values(prob, system, F, u0_of(dN, ds, [0] * prob.n), [(dN, ds)],
                                directions))
    return Found(F, directions, analyse(F, q0, dirs, system.conditions))


def solve_one(prob, system, deadline) -> tuple[list[Found], list[str]]:
    """Every solution of a combination with one free slip direction (module notes).

    Returns the verdicts and the reasons of anything undecided (empty when complete).
    """
    from flint import fmpq

    (j, _u, *_), = system.free
    # t = infinity: the direction (-1, 0), fixed and rational
    inf_sys = with_fixed(system, j, (fmpq(-1), fmpq(0)))
    found = [solve_fixed(prob, inf_sys)]
    red = reduce_system(prob, system)
    if not red.consistent:
        return found, []
    P = _polys(red.rows)
    aug = [list(p) for p in P]
    rho = _rank(aug, (0, 1))
    rho_a = _rank(aug, (0, 1, 2))
    if rho_a > rho:
        g = _gcd([d for _r, _c, d in _minors(aug, rho + 1, (0, 1, 2))])
        for F, t in _fields_of(g):
            deadline.check()
            found.append(_at(prob, system, red, F, t))
        return found, []
    if rho < 2:
        return found, [f"mode {system.combo}: for every slip direction of "
                       f"{prob.names[j]} the equations leave its N or slip rate free"]
    if red.null:
        return found, [f"mode {system.combo}: every slip direction of {prob.names[j]} is "
                       "consistent and the other reactions are indeterminate (a continuum "
                       "of both): not decided"]
    return _arcs(prob, system, red, P, deadline, found)


def with_fixed(system, j, d):
    """The same combination with contact j's slip direction fixed to the rational d."""
    from copy import copy

    s = copy(system)
    s.fixed = {**system.fixed, j: d}
    (jj, _u, g0, g1, g2, h1, h2), = [f for f in system.free if f[0] == j]
    x, y = d
    s.columns = list(system.columns) + [
        [a + x * b + y * c for a, b, c in zip(g0, g1, g2, strict=True)],
        [x * a + y * b for a, b in zip(h1, h2, strict=True)]]
    s.unknowns = list(system.unknowns) + [("N", jj, 0), ("s", jj, 0)]
    s.free = [f for f in system.free if f[0] != jj]
    return s


def _arcs(prob, system, red, P, deadline, found):
    """Step 4: every direction is consistent; decide the conditions on intervals of t."""
    from flint import fmpq, fmpq_poly

    (j, _u, g0, g1, g2, h1, h2), = system.free
    (r1, r2), _cs, m = _minors([list(p) for p in P], 2, (0, 1))[0]
    nN = P[r1][2] * P[r2][1] - P[r2][2] * P[r1][1]
    ns = P[r1][0] * P[r2][2] - P[r2][0] * P[r1][2]
    one_t2 = fmpq_poly([1, 0, 1])
    D = m * one_t2
    dx, dy = fmpq_poly([1, 0, -1]), fmpq_poly([0, 2])
    gp = [a * one_t2 + b * dx + c * dy for a, b, c in zip(g0, g1, g2, strict=True)]
    hp = [a * dx + b * dy for a, b in zip(h1, h2, strict=True)]
    b = [ci * D - gi * nN - hi * ns for ci, gi, hi in zip(system.c, gp, hp, strict=True)]
    u0 = solve_pivots(red, fmpq_poly([]), b)
    # numerators of the physical values over D: phys_values is linear, so evaluate it on
    # polynomial "numbers" with the direction numerators (dx, dy) and N, s numerators
    Fp = _PolyRing()
    dirs = {jj: (Fp.coerce(d[0]), Fp.coerce(d[1])) for jj, d in system.fixed.items()}
    num = phys_values(prob, system, Fp, u0, [(nN * one_t2, ns * one_t2)],
                      {**dirs, j: (dx, dy)})
    # T = -mu N d and a_t = s d were formed as (nN (1+t^2)) * dx: divide the (1 + t^2)
    lay_T, lay_at = prob.k, 2 * prob.k + 2 * prob.m
    u = prob.sticking.index(j)
    for off in (lay_T + 2 * u, lay_T + 2 * u + 1, lay_at + 2 * u, lay_at + 2 * u + 1):
        num[off] = num[off] // one_t2
    crit = [D]
    for c in system.conditions:
        if c.kind == "lin":
            crit.append(num[c.index])
        else:
            a = num[c.index] * c.scale
            crit.append(a * a - num[c.tangent[0]] ** 2 - num[c.tangent[1]] ** 2)
    crit = [p for p in crit if not p.is_zero() and p.degree() > 0]
    factors = {}
    for p in crit:
        for f, _m in p.factor()[1]:
            factors[str(f)] = f
    points = []  # (ball, field, t)
    for f in factors.values():
        for F, t in _fields_of(f):
            deadline.check()
            found.append(_at(prob, system, red, F, t))
            points.append((F.ball(t, 64) if F is not QQ else None, F, t))
    samples = _samples(points)
    for lo, t_s, hi in samples:
        deadline.check()
        Dv = D(t_s)
        q = [fmpq(v(t_s)) / Dv for v in num]
        ok, _ = holds(QQ, q, system.conditions)
        if ok:
            varies = tuple(not (v * Dv - v(t_s) * D).is_zero() for v in num)
            x, y = _circle(QQ, t_s)
            found.append(Found(QQ, {j: (x, y)}, Verdict("continuum", q, 1, varies),
                               arc=(lo, hi)))
    return found, []


def _samples(points):
    """A rational point in each open interval between the sorted real points, with the
    interval's ends (balls, None for -inf/+inf)."""
    from flint import fmpq

    from ..lcp.balls import exact_of_ball

    prec = 64
    while True:
        balls = sorted(((F.ball(t, prec) if F is not QQ else None, F, t) for _b, F, t in points),
                       key=lambda e: float(e[0].mid()) if e[0] is not None else float(e[2]))
        lows, highs = [], []
        for b, _F, t in balls:
            if b is None:
                lows.append(t)
                highs.append(t)
            else:
                lows.append(exact_of_ball(b.lower()))
                highs.append(exact_of_ball(b.upper()))
        if all(highs[i] < lows[i + 1] for i in range(len(balls) - 1)):
            break
        prec *= 2
    if not balls:
        return [(None, fmpq(0), None)]
    ends = [e[0] if e[0] is not None else e[2] for e in balls]
    out = [(None, lows[0] - 1, ends[0])]
    for i in range(len(balls) - 1):
        out.append((ends[i], (highs[i] + lows[i + 1]) / 2, ends[i + 1]))
    out.append((ends[-1], highs[-1] + 1, None))
    return out


class _PolyRing:
    """Polynomials in t with the field interface phys_values needs (coerce only)."""

    def coerce(self, x):
        from flint import fmpq_poly

        return x if isinstance(x, fmpq_poly) else fmpq_poly([x])
