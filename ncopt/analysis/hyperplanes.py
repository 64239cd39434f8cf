"""The open cells of a central hyperplane arrangement, exactly: the one arrangement engine.

A central arrangement is a finite set of hyperplanes ``{x in R^m : n . x = 0}`` with
integer normals n.  Its open cells -- the connected components of the complement --
are the regions where every ``n . x`` keeps one sign; each is named by its sign vector.
Every analysis whose answer is constant on such cells goes through
:func:`central_cells`: the count spectrum of the complementary cones
(:func:`ncopt.analysis.cones.arrangement`, the facets of (3.2)) and the physical count
spectrum of sticking contacts (:mod:`ncopt.analysis.certificates.physical`, the facets
of the mode cones over the physical load space).

The enumeration is a recursion over the lines of the arrangement: every cell of a
pointed central arrangement (normals spanning R^m) has an extreme ray on a line where
m - 1 independent hyperplanes meet, and the cells around that ray are the cells of an
(m-1)-dimensional arrangement, found the same way (cached: local arrangements repeat).
Normals that do not span are reduced first to coordinates on which they do (the cells
are then products with the common null space).  Its cost grows like the number of
cells, at most ``2 sum_{i<m} C(n-1, i)`` for n hyperplanes in dimension m:
:func:`cell_bound` estimates it before anything is allocated, ``max_cells`` and the
machine's memory bound it, and a :class:`~ncopt._common.deadline.Deadline` stops it
cleanly (``TimeLimitReached``).

References
----------
R. Stanley, "An introduction to hyperplane arrangements" (2007), Prop. 2.4 (the number
of regions of n hyperplanes in general position bounds that of any arrangement).
"""

from __future__ import annotations

import contextvars
import functools
import itertools
import math
from fractions import Fraction

from ..errors import ProblemError

__all__ = ["central_cells", "cell_bound", "ArrangementTooLarge", "integer_direction",
           "canonical", "primitive", "dot", "sign", "angle_order", "sector_point",
           "half_plane", "as_fraction"]


# -- exact integer vectors -----------------------------------------------------------------
def integer_direction(values) -> tuple[int, ...]:
    """A rational vector as the primitive integer vector with the same direction."""
    fr = [v if isinstance(v, Fraction) else as_fraction(v) for v in values]
    den = math.lcm(*(f.denominator for f in fr)) if fr else 1
    num = [int(f * den) for f in fr]
    g = math.gcd(*num)
    return tuple(n // g for n in num) if g > 1 else tuple(num)


def as_fraction(v) -> Fraction:
    if isinstance(v, Fraction):
        return v
    if isinstance(v, int):
        return Fraction(v)
    if hasattr(v, "p") and hasattr(v, "q"):  # flint fmpq
        return Fraction(int(v.p), int(v.q))
    if type(v).__name__ == "fmpz":
        return Fraction(int(v))
    if hasattr(v, "numerator"):
        return Fraction(v)
    return Fraction(float(v))


def canonical(v: tuple[int, ...]) -> tuple[tuple[int, ...], int]:
    """(primitive vector with first non-zero entry positive, the sign that was removed)."""
    g = math.gcd(*v)
    if g > 1:
        v = tuple(x // g for x in v)
    first = next(x for x in v if x)
    return (v, 1) if first > 0 else (tuple(-x for x in v), -1)


def dot(a, b) -> int:
    return sum(x * y for x, y in zip(a, b, strict=True))


def sign(x) -> int:
    return (x > 0) - (x < 0)



# -- open cells ------------------------------------------------------------------------------
def _kernel_vector(rows: tuple[tuple[int, ...], ...], m: int) -> tuple[int, ...]:
    """The generalised cross product of m - 1 integer vectors in Z^m (0 if dependent)."""
    import flint

    if m == 2:
        (a,) = rows
        return (a[1], -a[0])
    out = []
    for j in range(m):
        sub = flint.fmpz_mat(m - 1, m - 1, [r[c] for r in rows for c in range(m) if c != j])
        out.append((-1) ** j * int(sub.det()))
    return tuple(out)


#: The deadline of the enumeration running in this context (the recursion below is
#: cached on its arguments, so the deadline cannot be one of them).
_DEADLINE: contextvars.ContextVar = contextvars.ContextVar("ncopt_cells_deadline",
                                                           default=None)


def _check_deadline() -> None:
    d = _DEADLINE.get()
    if d is not None:
        d.check()


def _cells(normals: list[tuple[int, ...]], m: int, bar=None) -> dict:
    """Every open cell of the arrangement ``{x in R^m : n . x = 0}``, n in ``normals``.

    The normals are non-zero integer vectors that span R^m.  Returns the sign vector of
    each cell (one entry per normal, +-1) and an integer point inside it.  ``bar``
    (a tqdm bar; top level only) advances once per line of the arrangement.
    """
    reps: dict[tuple[int, ...], int] = {}
    which = []
    for n in normals:
        c, s = canonical(n)
        which.append((reps.setdefault(c, len(reps)), s))
    R = tuple(reps)
    cells = _cells_of(R, m) if bar is None else _cells_uncached(R, m, bar)
    return {tuple(s * sig[i] for i, s in which): pt for sig, pt in cells.items()}


def _lines(R: tuple[tuple[int, ...], ...], m: int) -> set:
    """The lines where m - 1 independent hyperplanes of R meet (canonical directions)."""
    lines = set()
    for t, combo in enumerate(itertools.combinations(R, m - 1)):
        if t % 512 == 0:
            _check_deadline()
        r = _kernel_vector(combo, m)
        if any(r):
            lines.add(canonical(r)[0])
    return lines


def half_plane(v) -> int:
    """0 for polar angles in [0, pi), 1 for [pi, 2 pi) (v a non-zero integer 2-vector)."""
    return 0 if v[1] > 0 or (v[1] == 0 and v[0] > 0) else 1


def angle_order(a, b) -> int:
    """Exact comparison of polar angles in [0, 2 pi): half plane, then cross product."""
    return (half_plane(a) - half_plane(b)) or -sign(a[0] * b[1] - a[1] * b[0])


def sector_point(u, v, n: int) -> tuple[int, int]:
    """An integer point strictly inside the open sector from ray u to ray v
    (counter-clockwise), n being the number of rays around the origin."""
    if n == 0:
        return (1, 0)
    if n == 1:  # the plane minus one ray
        return (-u[0], -u[1])
    cross = u[0] * v[1] - u[1] * v[0]
    # balance the two directions (max-norm 1) so the point sits mid-sector
    mu, mv = max(map(abs, u)), max(map(abs, v))
    u, v = tuple(x * mv for x in u), tuple(x * mu for x in v)
    if cross > 0:  # angle < pi
        return (u[0] + v[0], u[1] + v[1])
    if cross < 0:  # angle > pi
        return (-(u[0] + v[0]), -(u[1] + v[1]))
    return (-u[1], u[0])  # opposite rays: a half-plane


def _cells_2d(R: tuple[tuple[int, int], ...]) -> dict:
    """The sectors of distinct lines through 0 in the plane, by one exact angular sort.

    Going round, each ray crossed flips the sign of exactly its own line, so the sign
    vectors cost O(n) after the first (the general recursion would cost O(n^2)).
    """
    rays = {}
    for t, (a, b) in enumerate(R):
        d = primitive((b, -a))
        rays[d] = t
        rays[(-d[0], -d[1])] = t
    order = sorted(rays, key=functools.cmp_to_key(angle_order))
    n = len(order)
    first = primitive(sector_point(order[0], order[1 % n], n))
    sig = [sign(dot(r, first)) for r in R]
    out = {tuple(sig): first}
    for t in range(1, n):
        sig[rays[order[t]]] *= -1
        out[tuple(sig)] = primitive(sector_point(order[t], order[(t + 1) % n], n))
    return out


def _cells_uncached(R: tuple[tuple[int, ...], ...], m: int, bar=None) -> dict:
    """:func:`_cells` for distinct canonical normals R.

    Every cell C is a pointed cone, so it has an extreme ray r on a line where m - 1
    independent hyperplanes meet.  Near r, the hyperplanes Z through r cut space like
    an arrangement in the complement ``U = {x_j = 0}`` of the line (r_j != 0); a point
    ``r + eps d`` with d in a cell of that arrangement and eps small enough that no
    other hyperplane changes sign lies in C.  So the cells are found ray by ray.
    """
    import flint

    if m == 1:
        return {(1,): (1,), (-1,): (-1,)}
    if len(R) == m:  # independent: the cells are the orthants of the dual basis
        inv = flint.fmpq_mat(m, m, [v for r in R for v in r]).inv()
        out = {}
        for s in itertools.product((1, -1), repeat=m):
            x = [sum((inv[i, j] * s[j] for j in range(m)), flint.fmpq(0)) for i in range(m)]
            out[s] = integer_direction(x)
        return out
    if m == 2:
        return _cells_2d(R)
    lines = _lines(R, m)
    if bar is not None:
        bar.reset(total=len(lines))
    out: dict = {}
    for r in lines:
        _check_deadline()
        dots = [dot(n, r) for n in R]
        Z = [i for i, d in enumerate(dots) if d == 0]
        j = next(i for i, v in enumerate(r) if v)
        local = _cells([R[i][:j] + R[i][j + 1:] for i in Z], m - 1)
        for sigma in (1, -1):
            base = [sigma * sign(d) for d in dots]
            for lsig, d in local.items():
                sig = list(base)
                for t, i in enumerate(Z):
                    sig[i] = lsig[t]
                key = tuple(sig)
                if key in out:
                    continue
                de = d[:j] + (0,) + d[j:]
                # eps = en / ed: half the smallest |n.r| / |n.d| over the hyperplanes that
                # d would push across (integers only: this loop is the hot spot)
                en, ed = 1, 1
                found = False
                for i, dd in enumerate(dots):
                    if dd:
                        a, b = sigma * dd, dot(R[i], de)
                        if a * b < 0:
                            a, b = abs(a), abs(b)
                            if not found or a * ed < en * b:
                                en, ed, found = a, b, True
                if found:
                    ed *= 2
                out[key] = primitive(tuple(ed * sigma * x + en * y
                                           for x, y in zip(r, de, strict=True)))
        if bar is not None:
            bar.update()
    return out


#: local arrangements around lines repeat: cache them (an exception caches nothing)
_cells_of = functools.lru_cache(maxsize=2048)(_cells_uncached)


def cell_bound(n: int, p: int) -> int:
    """At most this many open cells has a central arrangement of n hyperplanes in R^p.

    ``2 sum_{i<p} C(n-1, i)``, attained in general position (Stanley, Prop. 2.4, for
    the central arrangement: its cells are twice the regions of the affine one cut by
    a generic hyperplane).
    """
    if n == 0:
        return 1
    return 2 * sum(math.comb(n - 1, i) for i in range(p))


def primitive(v: tuple[int, ...]) -> tuple[int, ...]:
    g = math.gcd(*v)
    return tuple(x // g for x in v) if g > 1 else v


def _rank(rows: list[tuple[int, ...]], m: int) -> int:
    import flint

    if not rows:
        return 0
    return int(flint.fmpz_mat(len(rows), m, [v for r in rows for v in r]).rank())


def _independent_columns(rows: list[tuple[int, ...]], m: int) -> list[int]:
    """Columns J of the normal matrix with rank(rows[:, J]) = rank(rows) (greedy)."""
    J: list[int] = []
    rank = 0
    for c in range(m):
        trial = J + [c]
        r = _rank([tuple(row[t] for t in trial) for row in rows], len(trial))
        if r > rank:
            J, rank = trial, r
    return J



class ArrangementTooLarge(ProblemError):
    """The cell enumeration would exceed its cell budget or the machine's memory."""


#: Bytes a cell costs while it is enumerated (sign tuple, point, dict slots, Cell), per
#: hyperplane and per coordinate, plus a constant (measured with tracemalloc, rounded up).
_CELL_BYTES = (16, 48, 400)


def central_cells(normals, dim: int, *, deadline=None, max_cells: int | None = None,
                  progress: bool = False,
                  what: str = "the cell enumeration") -> dict[tuple[int, ...], tuple[int, ...]]:
    """Every open cell of the central arrangement ``{x in R^dim : n . x = 0}``.

    Parameters
    ----------
    normals : sequence of integer vectors of length ``dim``
        The hyperplanes' normals; zero vectors and repeats (also ``n`` and ``-n``) are
        allowed, and they need not span R^dim.
    dim : int
        The dimension m of the space (0: the one cell is the point ``()``).
    deadline : Deadline, optional
        Polled throughout (also inside the cached recursion); raises
        ``TimeLimitReached``.
    max_cells : int, optional
        Refuse (:class:`ArrangementTooLarge`) when :func:`cell_bound` exceeds it; the
        memory estimate is always checked against half of the machine's.
    progress : bool
        A tqdm bar over the lines of the arrangement.
    what : str
        The enumeration's name in the refusal message.

    Returns
    -------
    dict
        Sign vector (one entry per normal: +-1, 0 for a zero normal) -> a primitive
        integer point of R^dim strictly inside that cell.

    Notes
    -----
    With J a set of coordinates on which the normals have their full rank r (chosen
    greedily), the map ``x_J -> N[:, J] x_J`` has the image of N, so every sign
    vector of the arrangement is met by points supported on J, where the normals span:
    the recursion runs in dimension r.
    """
    from .._common import validate as iv

    rows = [tuple(int(v) for v in n) for n in normals]
    if dim == 0:
        return {tuple(0 for _ in rows): ()}
    J = _independent_columns(rows, dim)
    n_distinct = len({canonical(r)[0] for r in rows if any(r)})
    bound = cell_bound(n_distinct, len(J))
    what = (f"{what} ({n_distinct} distinct hyperplanes in dimension {len(J)}: up to "
            f"{bound:,} cells)")
    if max_cells is not None and bound > max_cells:
        raise ArrangementTooLarge(f"{what} exceeds max_cells = {max_cells:,}")
    a, b, c = _CELL_BYTES
    iv.affordable(what, float(bound) * (a * len(rows) + b * dim + c), error=ArrangementTooLarge)
    if not J:  # nothing cuts the space: one cell
        return {tuple(0 for _ in rows): tuple(int(i == 0) for i in range(dim))}
    sub = [tuple(r[j] for j in J) for r in rows]
    keep = [t for t, r in enumerate(sub) if any(r)]
    raw = _enumerate_cells([sub[t] for t in keep], len(J), deadline, progress)
    out = {}
    for sig, pt in raw.items():
        full = [0] * len(rows)
        for t, s in zip(keep, sig, strict=True):
            full[t] = s
        x = [0] * dim
        for j, v in zip(J, pt, strict=True):
            x[j] = v
        out[tuple(full)] = tuple(x)
    return out


def _enumerate_cells(normals, m: int, deadline, progress: bool) -> dict:
    """:func:`_cells` under ``deadline`` (for the cached recursion too), with a bar."""
    token = _DEADLINE.set(deadline)
    bar = None
    try:
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=0, desc="cells: lines of the arrangement", unit="line",
                       leave=False)
        return _cells(normals, m, bar)
    finally:
        _DEADLINE.reset(token)
        if bar is not None:
            bar.close()
