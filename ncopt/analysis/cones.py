"""The complementary cones of (3.2) and the arrangement of their facets, exactly.

The solutions of ``w = M z + q`` are the complementary cones that contain the load q
(the paper's (3.2), Murty ch. 3): for a support set a,

    cone(a) = { B_a lam : lam >= 0 },   column i of B_a = e_i (i not in a), -M e_i (i in a),

``det B_a = (-1)^|a| det M_aa``, and a solution's index is ``sign det M_aa``.  The
number of solutions is constant on the open cells of the central hyperplane
arrangement formed by the facet hyperplanes of the nonsingular cones (spans of k - 1
generators of one cone), so the *count spectrum* -- the set of counts that generic
loads produce -- is the set of counts in those cells.

* :class:`ConeSystem`: the 2^k cones with exact, integer-scaled generators; bases,
  facet rows and indices computed on demand (a large k is fine as long as only a few
  cones are asked for).
* :func:`arrangement`: every open cell of the facet arrangement on a load family, with
  an exact interior point and its count; the cells come from the one arrangement
  engine, :func:`ncopt.analysis.hyperplanes.central_cells` (bounded by
  :func:`cell_bound` before anything is allocated, stopped cleanly by a
  :class:`~ncopt._common.deadline.Deadline`).

Used by :mod:`ncopt.analysis.singularities` (classify), :mod:`ncopt.analysis.adversary` and
:mod:`ncopt.studies.plot`.

References
----------
A. P. Ivanov, PMM 67 (2003), (2.3), (3.2).
K. G. Murty, *Linear Complementarity, Linear and Nonlinear Programming* (1988), ch. 3.
R. Stanley, "An introduction to hyperplane arrangements" (2007), Prop. 2.4 (the number
of regions of n hyperplanes in general position bounds that of any arrangement).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from ..errors import NcoptError, ProblemError
from .hyperplanes import (
    ArrangementTooLarge,
    angle_order,
    as_fraction,
    canonical,
    cell_bound,
    central_cells,
    dot,
    integer_direction,
    primitive,
    sector_point,
    sign,
)

__all__ = ["CountBounds", "ConeSystem", "Arrangement", "Cell", "ArrangementUnsupported",
           "ArrangementTooLarge", "MAX_CELLS", "scaled_load",
           "arrangement", "cell_bound", "integer_direction", "canonical", "primitive",
           "dot", "sign", "angle_order", "sector_point"]


#: Exact cell enumeration is attempted only below this many cells (an upper bound on the
#: cells, computed before any is made; see :func:`ncopt.analysis.cones.cell_bound`).
MAX_CELLS = 200_000


@dataclass(frozen=True, eq=False, kw_only=True)
class CountBounds:
    """What is known about a count spectrum: exact, or bounded (results inherit this).

    ``counts_exact`` defaults to "``counts`` is known", ``counts_lower`` to ``counts``
    (or nothing) and ``count_upper`` to the largest count.
    """

    counts_exact: bool | None = field(default=None, repr=False)
    counts_lower: tuple | None = field(default=None, repr=False)
    count_upper: int | None = field(default=None, repr=False)
    pair_names: tuple | None = field(default=None, repr=False)

    def __post_init__(self):
        counts = self.counts
        if self.counts_exact is None:
            object.__setattr__(self, "counts_exact", counts is not None)
        if self.counts_lower is None:
            object.__setattr__(self, "counts_lower",
                               tuple(counts) if counts is not None else ())
        if self.count_upper is None and counts:
            object.__setattr__(self, "count_upper", max(counts))


# -- exact integer vectors -----------------------------------------------------------------
# -- the complementary cones, exactly ------------------------------------------------------
class ConeSystem:
    """The 2^k complementary cones of (3.2) with exact (integer-scaled) generators.

    ``space == "q"``: loads are the LCP's q (for a mapping, ``B* = A1^-1 B``) and the
    generators are ``e_i`` and ``-M e_i``.  ``space == "B"``: A1 is singular, so (3.2)
    does not exist; the cones are taken in the B-plane of (2.3) with generators
    ``A1 e_i`` and ``-A2 e_i`` (the same counts, a linear image when A1 is invertible).
    Generators are scaled by positive integers, which changes neither cones nor signs.
    """

    def __init__(self, problem):
        from ..lcp.view import as_problem

        view = as_problem(problem)
        if view.no_pairs:
            raise ProblemError("obj has no complementary pair (every contact is frictionless "
                               "and bilateral): there are no complementary cones")
        self.view = view
        self.obj = view.source
        self.dm = view.mapping
        self.a1_singular = view.a1_singular
        # None when A1 is singular: no (3.2) form; its matrix alone when B* = A1^-1 B is
        # beyond the float range (the cones do not depend on the load)
        self.lcp = view.matrix_lcp
        import flint

        # exact entries are flint fmpq throughout
        if self.lcp is not None:
            self.space = "q"
            em = self.lcp.exact[0]
            k = em.shape[0]
            self.M = [list(row) for row in em.entries]
            P = [[flint.fmpq(int(i == j)) for j in range(k)] for i in range(k)]
            N = self.M
        else:
            self.space = "B"
            P = self.dm.exact.A1.entries  # exact coefficients, not their float view
            N = self.dm.exact.A2.entries
            self.M = None
            k = len(P)
        self.k = k
        # x-generators (i not in a) and y-generators (i in a), exact and integer-scaled
        self.ox = [[P[i][j] for i in range(k)] for j in range(k)]
        self.oy = [[-N[i][j] for i in range(k)] for j in range(k)]
        self.gx = [integer_direction(c) if any(c) else (0,) * k for c in self.ox]
        self.gy = [integer_direction(c) if any(c) else (0,) * k for c in self.oy]
        self._cache: dict[int, tuple] = {}
        self._minors: dict | None = None

    def members(self, mask: int) -> tuple[int, ...]:
        return tuple(i for i in range(self.k) if (mask >> i) & 1)

    def columns(self, mask: int) -> list[tuple[int, ...]]:
        """Integer-scaled generators of cone(mask) (positive multiples of B_a's columns)."""
        return [self.gy[i] if (mask >> i) & 1 else self.gx[i] for i in range(self.k)]

    def basis(self, mask: int):
        """``(sign det B_a, oriented facet rows or None, left-kernel basis or None, B_a^-1)``.

        Facet row i is the direction of row i of ``B_a^-1`` as a primitive integer vector:
        ``row_i . q`` is positive on the side of the facet where cone(a) lies.
        """
        hit = self._cache.get(mask)
        if hit is not None:
            return hit
        import flint

        k = self.k
        cols = [self.oy[i] if (mask >> i) & 1 else self.ox[i] for i in range(k)]
        B = flint.fmpq_mat(k, k, [cols[j][i] for i in range(k) for j in range(k)])
        det = B.det()
        if det != 0:
            inv = B.inv()
            rows = tuple(integer_direction([inv[i, j] for j in range(k)]) for i in range(k))
            out = (sign(det), rows, None, inv)
        else:
            icols = self.columns(mask)
            Bi = flint.fmpz_mat(k, k, [icols[j][i] for i in range(k) for j in range(k)])
            ker, nullity = Bi.transpose().nullspace()
            kernel = tuple(integer_direction([ker[i, j] for i in range(k)])
                           for j in range(int(nullity)))
            out = (0, None, kernel, None)
        self._cache[mask] = out
        return out

    def index(self, mask: int) -> int | None:
        """``sign det M_aa = (-1)^|a| sign det B_a`` (space q); None in the B-plane."""
        if self.space != "q":
            return None
        return (-1) ** bin(mask).count("1") * self.basis(mask)[0]

    def generic_masks(self, sols) -> list[int] | None:
        """The cones (masks: supports of z) of a complete, finite solution list when the
        load is generic, else None.

        Generic, decided exactly: every solution is nondegenerate (no pair with
        ``z_i = w_i = 0``) and its basis is nonsingular.  Then the load lies in the
        interior of exactly those cones and in no other closed cone (another one would
        carry another, boundary or singular, solution), so nearby loads have the same
        count.  The signs come from this system's exact bases, not from the method.
        """
        if not sols.complete or sols.count == math.inf:
            return None
        masks = []
        for s in sols.solutions:
            if s.degenerate:
                return None
            z = s.exact if s.exact is not None else s.z
            mask = sum(1 << i for i, v in enumerate(z) if v > 0)
            if self.basis(mask)[0] == 0:
                return None
            masks.append(mask)
        return masks

    def solve_generic(self, q, exact, *, time_limit=None, check_k: int = 10):
        """``(solutions, masks)`` of an exact load by a complete method, with the masks of
        :meth:`generic_masks` (None when the load is not generic or the method stopped).

        For k <= ``check_k`` the count of a generic load is also counted directly -- the
        cones whose interior holds it, from their exact bases -- and a method whose list
        disagrees is replaced by the other complete method, or refused (SolverError):
        no count rests on one backend alone.
        """
        from ..errors import SolverError

        methods = ["enumerate", "milp"] if self.k <= 12 else ["milp", "enumerate"]
        sols = self.solve_at(q, exact, method=methods[0], time_limit=time_limit)
        masks = self.generic_masks(sols)
        if masks is None or self.k > check_k:
            return sols, masks
        direct = self.generic_count(integer_direction(exact))[0]
        if direct == len(masks):
            return sols, masks
        other = self.solve_at(q, exact, method=methods[1], time_limit=time_limit)
        masks2 = self.generic_masks(other)
        if masks2 is not None and len(masks2) == direct:
            return other, masks2
        raise SolverError(f"method {methods[0]!r} found {len(masks)} solutions at a generic "
                          f"load that lies in {direct} complementary cones (exact count)")

    def singular_masks(self) -> list[int]:
        return [m for m in range(1 << self.k) if self.basis(m)[0] == 0]

    def continuum_load(self) -> tuple | None:
        """A load with infinitely many solutions, exactly, or None (no singular basis):
        ``B_a 1`` for the first singular basis a, scaled to max-norm 1.

        A proof, not a sample: with ``v != 0`` in the kernel of ``B_a``, every ``lam = 1 +
        t v`` with ``|t| max|v| < 1`` is positive and has ``B_a lam = B_a 1``, and each
        such lam is a different solution (``lam_i`` is ``z_i`` for i in a, ``w_i`` else;
        in the B-plane ``y_i`` and ``x_i``).  So no solve is needed, and none can fail on
        the problem's scale (a pivoted LCP whose load ``Bs^-1 B`` is beyond the float
        range) or on a mapping whose every complementary basis is singular."""
        for mask in self.singular_masks():
            cols = self.columns(mask)  # positive multiples of B_a's columns: lam > 0 still
            q = tuple(sum(c[i] for c in cols) for i in range(self.k))
            return scaled_load(q) if any(q) else tuple(Fraction(0) for _ in q)
        return None

    def load_scale(self) -> Fraction:
        """A power of two to multiply a unit load by before solving it when only its
        count matters (counts are the same at every positive multiple of a load): 1 in
        space q; in the B-plane the size of the largest coefficient of A1, A2, so that a
        load of max-norm 1 against data near 2^-1070 keeps the pivoted load ``Bs^-1 B``
        within the float range."""
        if self.space == "q":
            return Fraction(1)
        big = max(float(np.max(np.abs(self.dm.A1), initial=0.0)),
                  float(np.max(np.abs(self.dm.A2), initial=0.0)))
        return Fraction(2) ** math.frexp(big)[1] if big > 0 else Fraction(1)

    def generic_count(self, q) -> tuple[int, int | None, tuple[int, ...]]:
        """(count, index sum, masks) of the nonsingular cones whose interior holds q.

        Exact for a q on no facet hyperplane and outside the spans of singular cones.
        """
        masks = []
        for mask in range(1 << self.k):
            det, rows, _, _ = self.basis(mask)
            if det and all(dot(r, q) > 0 for r in rows):
                masks.append(mask)
        isum = None if self.space != "q" else sum(self.index(m) for m in masks)
        return len(masks), isum, tuple(masks)

    def distinct_solutions(self, q, masks) -> int:
        """Number of distinct solutions ``(x, y)`` carried by the closed cones ``masks``
        at load q, exactly (cones sharing a face where q lies give the same solution)."""
        import flint

        k = self.k
        qv = flint.fmpq_mat(k, 1, [flint.fmpq(int(v)) for v in q])
        seen = set()
        for mask in masks:
            lam = self.basis(mask)[3] * qv
            seen.add(tuple((lam[i, 0], (mask >> i) & 1) if lam[i, 0] != 0 else (0, 0)
                           for i in range(k)))
        return len(seen)

    def problem_at(self, q, exact=None):
        """The object to hand to :func:`ncopt.solve` for load q (a float vector).

        In space q the LCP keeps the exact matrix of the problem (``A1^-1 A2`` exactly
        for a mapping) and, when given, the exact load ``exact`` (rationals) of which q
        is the rounding, so the enumeration decides the same problem this module does.
        """
        from ..lcp.data import LCP
        from ..lcp.exact import exact_vector

        q = np.asarray(q, dtype=float)
        if self.space == "q":
            return LCP.exactly(self.lcp.M, q, exact_M=self.lcp.exact[0],
                               exact_q=exact_vector(q) if exact is None else exact,
                               name=self.lcp.name)
        if exact is not None and any(Fraction(float(f)) != v for f, v in zip(q, exact,
                                                                          strict=True)):
            return self.dm.with_B(list(exact))  # the load itself, not its rounding
        return self.dm.with_B(q)  # the exact coefficients kept

    def solve_at(self, q, exact=None, *, method: str = "enumerate", time_limit=None):
        """:func:`ncopt.solve` of :meth:`problem_at` by a complete method."""
        from ..solvers import solve

        options = {} if time_limit is None else {"time_limit": time_limit}
        return solve(self.problem_at(q, exact), method=method, **options)

    def is_p(self, check=None) -> bool:
        """Every principal minor of M is positive (space q; stops at the first that is not).
        ``check`` (a deadline's) is called every 256 determinants."""
        import flint

        k = self.k
        if self.space != "q":
            return False
        n = 0
        for size in range(1, k + 1):
            for a in itertools.combinations(range(k), size):
                n += 1
                if check is not None and not n % 256:
                    check()
                if flint.fmpq_mat(size, size, [self.M[i][j] for i in a for j in a]).det() <= 0:
                    return False
        return True

    def count_upper(self, degree: int | None = None) -> int:
        """No generic load has more solutions than this (proven).

        A generic load lies in the interior of ``n+`` cones of index +1 and ``n-`` of
        index -1, at most ``N+`` and ``N-`` of them (the numbers of such cones); with
        the degree d (nondegenerate problems) ``n+ - n- = d``, so the count
        ``n+ + n-`` is at most ``min(2 N- + d, 2 N+ - d)``.
        """
        minors = self.minors()
        if self.space == "q":  # index of cone(a) = sign det M_aa (the empty minor is 1)
            n_plus = 1 + sum(1 for a, v in minors.items() if a and v > 0)
            n_minus = sum(1 for a, v in minors.items() if a and v < 0)
        else:
            n_plus, n_minus = sum(1 for v in minors.values() if v != 0), 0
        upper = n_plus + n_minus
        if degree is not None:
            upper = min(upper, 2 * n_minus + degree, 2 * n_plus - degree)
        return upper

    def minors(self, check=None) -> dict[tuple[int, ...], Fraction]:
        """Principal minors ``det M_aa`` (space q), or ``det B_a`` by support (space B);
        computed once.  ``check`` (a deadline's) is called every 256 determinants."""
        if self._minors is None:
            self._minors = self._all_minors(check)
        return self._minors

    def _all_minors(self, check=None) -> dict[tuple[int, ...], Fraction]:
        import flint

        out = {}
        k = self.k
        for size in range(0 if self.space == "B" else 1, k + 1):
            for a in itertools.combinations(range(k), size):
                if check is not None and not len(out) % 256:
                    check()
                if self.space == "q":
                    sub = flint.fmpq_mat(size, size, [self.M[i][j] for i in a for j in a])
                else:
                    cols = [self.oy[i] if i in a else self.ox[i] for i in range(k)]
                    sub = flint.fmpq_mat(k, k, [cols[j][i] for i in range(k) for j in range(k)])
                out[a] = as_fraction(sub.det())
        return out


@dataclass(frozen=True, kw_only=True)
class Cell:
    point: tuple[int, ...]  # an exact load inside the cell (positive multiples are too)
    cones: tuple[int, ...]  # masks of the nonsingular (closed) cones that contain it
    count: int
    index_sum: int | None


class ArrangementUnsupported(NcoptError):
    """The count spectrum cannot be decided by this method (the reason is the message)."""


@dataclass(frozen=True, kw_only=True)
class Arrangement:
    """Facet hyperplanes of the nonsingular cones, restricted to a load family."""

    normals: list  # hyperplane normals in load space (primitive integer vectors)
    facets: dict  # mask -> [(hyperplane id, orientation)] for nonsingular cones
    zero: set  # hyperplanes that contain the whole family
    cells: list  # of Cell




def arrangement(cs: ConeSystem, W=None, affine: bool = False, *, deadline=None,
                max_cells: int | None = None, progress: bool = False) -> Arrangement:
    """Every open cell of the arrangement on the load family ``{W u}`` and its count.

    ``W`` (k x p integer columns, None for all of R^k) spans the family; ``affine``:
    its first column is the fixed load q0 and only cells with a positive q0-coefficient
    (``u_0 > 0``) belong to the family ``q0 + D t`` (counts are invariant under q -> s q,
    s > 0).  Counts are the numbers of nonsingular closed cones containing the cell's
    point; when some facet contains the whole family (points of the family lie on cone
    boundaries) they are the numbers of distinct solutions those cones carry (cones
    sharing the face that holds the family give equal solutions), exactly.  Singular
    cones are kept away from cell points by one extra hyperplane containing their span;
    a family inside such a span raises :class:`ArrangementUnsupported`.

    Before any cell is made, the number of cells is bounded by :func:`cell_bound`; more
    than ``max_cells`` (None: no limit), or more memory than half of the machine's,
    raises :class:`ArrangementTooLarge` with the estimate.  ``deadline`` (a
    :class:`~ncopt._common.deadline.Deadline`) is polled throughout and raises
    ``TimeLimitReached``; ``progress`` shows a tqdm bar over the lines of the
    arrangement.
    """
    from .._common import validate as iv

    k = cs.k
    iv.affordable(f"the facets of the 2^{k} complementary cones",
                  float(1 << k) * k * (k * 40 + 120), error=ArrangementTooLarge,
                  hint="give a smaller load family or use the bounds of the sampling search")
    hyper: dict[tuple[int, ...], int] = {}
    facets: dict[int, list] = {}
    guards: list[tuple[int, ...]] = []

    def restrict(n):
        if W is None:
            return n
        return tuple(dot(n, [W[i][c] for i in range(k)]) for c in range(len(W[0])))

    for mask in range(1 << k):
        if deadline is not None and mask % 64 == 0:
            deadline.check()
        det, rows, kernel, _ = cs.basis(mask)
        if det:
            lst = []
            for row in rows:
                c, s = canonical(row)
                lst.append((hyper.setdefault(c, len(hyper)), s))
            facets[mask] = lst
        else:
            y = next((v for v in kernel if any(restrict(v))), None)
            if y is None:
                raise ArrangementUnsupported(
                    f"the load family lies in the span of the singular complementary cone "
                    f"with support {list(cs.members(mask))}; its solution counts are not "
                    "constant on cells of the facet arrangement")
            guards.append(canonical(y)[0])
    normals = list(hyper)
    for g in guards:
        if g not in hyper:
            hyper[g] = len(hyper)
            normals.append(g)
    p = k if W is None else len(W[0])
    restricted = [restrict(n) for n in normals]
    zero = {h for h, v in enumerate(restricted) if not any(v)}
    live = [h for h in range(len(normals)) if h not in zero]
    rows = [restricted[h] for h in live]
    if affine:
        rows.append(tuple(int(c == 0) for c in range(p)))
    raw = central_cells(rows, p, deadline=deadline, max_cells=max_cells, progress=progress,
                        what="the cell enumeration of the facet hyperplanes")
    cells_u = list(raw.items())
    boundary = any(h in zero for lst in facets.values() for h, _ in lst)
    keep_u = [(sig, u) for sig, u in cells_u if not (affine and sig[-1] < 0)]
    # which closed cones hold each cell: every facet sign agrees (vectorised over cells;
    # hyperplanes containing the family have sign 0 and agree with every cone)
    S = np.zeros((len(keep_u), len(normals)), dtype=np.int8)
    if live and keep_u:
        S[:, live] = np.array([sig[:len(live)] for sig, _ in keep_u], dtype=np.int8)
    masks_of = list(facets)
    member = np.ones((len(keep_u), len(masks_of)), dtype=bool)
    for t, mask in enumerate(masks_of):
        if deadline is not None and t % 64 == 0:
            deadline.check()
        lst = facets[mask]
        if lst:
            H = np.array([h for h, _ in lst])
            O = np.array([o for _, o in lst], dtype=np.int8)
            member[:, t] = np.all(S[:, H] * O >= 0, axis=1)
    cells = []
    for t, (_sig, u) in enumerate(keep_u):
        if deadline is not None and t % 256 == 0:
            deadline.check()
        q = u if W is None else tuple(sum(W[i][c] * u[c] for c in range(p)) for i in range(k))
        if not any(q):
            continue
        masks = tuple(masks_of[j] for j in np.flatnonzero(member[t]))
        if boundary:  # the family lies on cone boundaries: merge equal solutions
            count = cs.distinct_solutions(q, masks)
            isum = None
        else:
            count = len(masks)
            isum = None if cs.space != "q" else sum(cs.index(m) for m in masks)
        cells.append(Cell(point=primitive(q), cones=masks, count=count, index_sum=isum))
    return Arrangement(normals=normals, facets=facets, zero=zero, cells=cells)


def scaled_load(point: tuple[int, ...]) -> tuple[Fraction, ...]:
    """An exact load scaled to max-norm 1 (positive scaling keeps the count)."""
    m = max(abs(v) for v in point)
    return tuple(Fraction(v, m) for v in point)
