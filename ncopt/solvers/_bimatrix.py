"""Every solution of a bipartite LCP (a bimatrix game) from the vertices of two polyhedra.

Structure
---------
An LCP is *bipartite* when its pairs split into R and C with ``M_RR = 0`` and
``M_CC = 0`` (exactly; found by 2-colouring the graph of the nonzero entries).  The
Nash equilibria of a bimatrix game are the solutions of such an LCP (``M = [[0, A'],
[B'^T, 0]]``, ``q = -1``, A', B' the players' costs).  Its principal submatrices are
singular unless the support is balanced, so the principal-pivot tree meets mostly
singular bases; but complementarity decouples.  With ``x = z_R``, ``y = z_C``:

    X = {x >= 0 : M_CR x + q_C >= 0},      Y = {y >= 0 : M_RC y + q_R >= 0},

and (x, y) solves the LCP iff x in X, y in Y and every pair i is *covered*: ``z_i = 0``
or ``w_i = 0``.  Call pair i a *label* of x when its constraint in X is tight (``x_i =
0`` for i in R, ``w_i = 0`` for i in C) and likewise for y; a solution is a pair whose
label sets L(x), L(y) cover all k pairs.  Hence (Avis, Rosenberg, Savani, von Stengel,
2010):

* the *extreme* solutions -- the vertices of the solution set's convex pieces -- are the
  pairs of vertices (x, y) of X and Y with ``L(x) | L(y) = all``;
* an extreme solution is isolated iff the face of X with the labels ``~L(y)`` is {x} and
  the face of Y with the labels ``~L(x)`` is {y} (every nearby solution lies in their
  product); every convex piece of the solution set has an extreme solution as a vertex,
  so the set is finite iff every extreme solution is isolated, and then it *is* the
  list of extreme solutions.

The vertices of X and Y are enumerated by a walk over the lexicographically feasible
bases (:func:`ncopt.solvers._vertex_kernels.traverse`; the graph of a pointed
polyhedron is connected, so the walk from one vertex reaches all of them); bases a float
cannot decide are decided in rational arithmetic (python-flint) here, so degenerate
vertices (ties in the payoffs) are exact.  The pairs are joined by their label masks.
Each solution is verified like every other method's: a nondegenerate one by the
rigorous float solve of its pattern (:func:`ncopt.solvers._exactcheck.verified_piece`,
else exactly), a degenerate one exactly, with exact ranks (and the exact simplex of
:func:`ncopt.solvers._exactcheck.analyse_pattern` where a rank cannot tell) for the
isolation test.  Should an exact check ever contradict the float walk, the walk is
abandoned (:class:`Fallback`) and the caller enumerates every basis instead.

References
----------
D. Avis, G. D. Rosenberg, R. Savani, B. von Stengel, "Enumeration of Nash equilibria for
two-player games", Economic Theory 42 (2010) 9-37; G. B. Dantzig, A. Orden, P. Wolfe
(1955), the lexicographic rule; K. G. Murty (1988), ch. 3.
"""

from __future__ import annotations

import numpy as np

from .._common.deadline import TimeLimitReached
from ._backend import BackendResult, FoundSolution, Status
from ._exactcheck import analyse_pattern, found_solution, scaling, verified_piece
from ._structure import MAX_LABELS, bipartition

__all__ = ["bipartition", "solve_bipartite", "Fallback", "MAX_LABELS"]

#: bases per call of the compiled walk between deadline checks
_BUDGET = 20_000


class Fallback(Exception):  # noqa: N818 - a signal, not an error
    """An exact check contradicted the float walk (or no start was found): enumerate
    every basis instead."""


# -- one polyhedron ---------------------------------------------------------------------------
class _Polyhedron:
    """``{u >= 0 : A u + h >= 0}`` with labels 0..d-1 (coordinates, the pairs ``coords``)
    and d..d+nc-1 (rows, the pairs ``rows``); floats scaled, exact data unscaled (the
    labels, signs and lexicographic decisions do not depend on a positive scaling)."""

    def __init__(self, lcp, sc, coords, rows):
        self.lcp = lcp
        self.coords, self.rows = coords, rows
        self.d, self.nc = len(coords), len(rows)
        self.A = np.ascontiguousarray(sc.M[np.ix_(rows, coords)])
        self.h = np.ascontiguousarray(sc.q[rows])
        #: local label -> LCP pair
        self.pairs = np.concatenate([coords, rows]).astype(np.int64)
        self._exact = None

    # exact data, on first need (the floats are the exact data: see bipartition)
    def exact(self):
        if self._exact is None:
            import flint

            M, q = np.asarray(self.lcp.M), np.asarray(self.lcp.q)
            A = flint.fmpq_mat(self.nc, self.d, [_fmpq(v) for v in
                                                 M[np.ix_(self.rows, self.coords)].ravel()])
            h = flint.fmpq_mat(self.nc, 1, [_fmpq(v) for v in q[self.rows]])
            self._exact = (A, h)
        return self._exact

    def start(self) -> int:
        """A lexicographically feasible basis (mask): the origin when ``h >= 0``, else the
        end of a coordinate ray ``t e_i`` (``A e_i >= 0``), decided in Fractions (exact
        for float data).  Raises :class:`Fallback` when neither exists."""
        from fractions import Fraction

        d, nc = self.d, self.nc
        coords_mask = (1 << d) - 1
        h = [Fraction(float(v)) for v in self.h]
        if all(v >= 0 for v in h):
            return coords_mask
        for i in range(d):
            col = [Fraction(float(v)) for v in self.A[:, i]]
            if any(c < 0 or (c == 0 and hv < 0) for c, hv in zip(col, h, strict=True)):
                continue
            # coming down the ray, the first row to turn tight (ties: the last such
            # row; the perturbation eps^j of an earlier tied row keeps it positive)
            best, arg = None, None
            for j in range(nc):
                if col[j] > 0:
                    t = -h[j] / col[j]
                    if best is None or t >= best:
                        best, arg = t, j
            if best is not None and best > 0:
                return (coords_mask & ~(1 << i)) | (1 << (d + arg))
        raise Fallback("no start vertex")

    def exact_dictionary(self, mask: int):
        """``(beta, D, rowlab, collab, u)`` of basis ``mask`` in rationals (fmpq): the
        basic slacks, their dictionary ``s_B = beta + D s_N`` (an fmpq_mat, rows in
        ``rowlab`` order), the labels of rows and columns, and the vertex u; None when
        ``mask`` is no basis (its constraints are dependent)."""
        import flint

        d, nc = self.d, self.nc
        A, h = self.exact()
        collab = [lab for lab in range(d + nc) if (mask >> lab) & 1]
        rowlab = [lab for lab in range(d + nc) if not (mask >> lab) & 1]
        S = [lab for lab in rowlab if lab < d]
        C = [lab - d for lab in collab if lab >= d]
        if len(S) != len(C) or len(collab) != d:
            return None
        # U = [directions | vertex] of the coordinates (column j: label collab[j]):
        # unit columns for the tight coordinates, A_CS^-1 (e_r, -A_C,lab, -h_C) on S
        U = flint.fmpq_mat(d, d + 1)
        for j, lab in enumerate(collab):
            if lab < d:
                U[lab, j] = 1
        if S:
            B = flint.fmpq_mat(len(C), len(S), [A[r, c] for r in C for c in S])
            if B.det() == 0:
                return None
            rhs = flint.fmpq_mat(len(C), d + 1)
            for j, lab in enumerate(collab):
                if lab >= d:
                    rhs[C.index(lab - d), j] = 1
                else:
                    for a, r in enumerate(C):
                        rhs[a, j] = -A[r, lab]
            for a, r in enumerate(C):
                rhs[a, d] = -h[r, 0]
            X = B.solve(rhs)
            for a, c in enumerate(S):
                for j in range(d + 1):
                    U[c, j] = X[a, j]
        T = A * U
        for r in range(nc):
            T[r, d] += h[r, 0]
        # the basic rows: coordinates from U, constraint rows from T
        order = [(U, lab) if lab < d else (T, lab - d) for lab in rowlab]
        D = flint.fmpq_mat(nc, d + 1, [src[i, j] for src, i in order for j in range(d + 1)])
        beta = [D[r, d] for r in range(nc)]
        u = [U[c, d] for c in range(d)]
        return beta, D, rowlab, collab, u

    def position(self, lab: int) -> int:
        """Place of a label in the lexicographic order (rows first, then coordinates)."""
        return lab - self.d if lab >= self.d else self.nc + lab

    def lex_row(self, r, beta, D, rowlab, collab) -> list:
        """``(beta_r, coefficients of eps^1, eps^2, ...)`` of basic row r's perturbed
        slack ``beta_r + eps^pi(r) - sum_l D_rl eps^pi(l)``."""
        coef = [0] * (self.d + self.nc)
        coef[self.position(rowlab[r])] = 1
        for j, lab in enumerate(collab):
            coef[self.position(lab)] = -D[r, j]
        return [beta[r], *coef]


def _fmpq(v):
    import flint

    return flint.fmpq(*float(v).as_integer_ratio())


class _LexRows:
    """The rows of :meth:`_Polyhedron.lex_row`, built on first use."""

    def __init__(self, poly, dictionary):
        self.poly, self.dic = poly, dictionary
        self.rows: dict[int, list] = {}

    def __getitem__(self, r):
        row = self.rows.get(r)
        if row is None:
            beta, D, rowlab, collab, _ = self.dic
            row = self.rows[r] = self.poly.lex_row(r, beta, D, rowlab, collab)
        return row


def _lex_min_ratio(rows, beta, column):
    """The row r with ``column[r] < 0`` whose ``rows[r] / -column[r]`` is
    lexicographically least (compared component by component, only among the rows still
    tied; the first component is ``beta``), or None (a ray)."""
    cand = [r for r, v in enumerate(column) if v < 0]
    t = 0
    while len(cand) > 1:
        vals = [(beta[r] if t == 0 else rows[r][t]) / -column[r] for r in cand]
        low = min(vals)
        cand = [r for r, v in zip(cand, vals, strict=True) if v == low]
        t += 1
    return cand[0] if cand else None


def _lex_positive(vec) -> bool:
    for v in vec:
        if v != 0:
            return v > 0
    return False


# -- the walk ------------------------------------------------------------------------------------
class _Walk:
    """The vertices of one polyhedron: nondegenerate ones as label masks, degenerate
    ones (several lexicographic bases, more than d labels) with their exact point."""

    def __init__(self, poly: _Polyhedron, kern, deadline, stats: dict, side: str):
        self.poly, self.kern, self.deadline, self.stats, self.side = (poly, kern, deadline,
                                                                      stats, side)
        self.cap = 1 << 10
        self.table = np.full(self.cap, -1, np.int64)
        self.stack = np.empty(self.cap, np.int64)
        self.vert = np.empty(self.cap, np.int64)
        self.amb = np.empty(self.cap, np.int64)
        self.count = self.top = self.nvert = 0
        self.exact_vertices: dict[int, list] = {}  # local label mask -> exact u
        self.exact_bases = 0
        self.start_accepted = False
        self.start = -1

    def _grow(self) -> None:
        cap = 2 * self.cap
        table = np.full(cap, -1, np.int64)
        self.kern.rehash(self.table, table)
        self.table = table
        for name in ("stack", "vert", "amb"):
            old = getattr(self, name)
            new = np.empty(cap, np.int64)
            new[:len(old)] = old
            setattr(self, name, new)
        self.cap = cap

    def _push(self, mask: int) -> None:
        if 2 * (self.count + 1) >= self.cap:
            self._grow()
        if self.kern.insert(self.table, np.int64(mask)):
            self.count += 1
            self.stack[self.top] = mask
            self.top += 1

    def run(self) -> None:
        p = self.poly
        start = self.start = p.start()
        self._push(start)
        while True:
            self.deadline.check()
            code, self.count, self.top, self.nvert, namb, done = self.kern.traverse(
                p.A, p.h, p.d, p.nc, self.table, self.count, self.stack, self.top,
                self.vert, self.nvert, self.amb, 0, _BUDGET)
            self.stats["bases"] += int(done)
            for mask in self.amb[:namb].tolist():
                self._decide(int(mask))
            if code == self.kern.FULL:
                self._grow()
            elif code == self.kern.DONE and self.top == 0:
                break
        if not (self.start_accepted or np.any(self.vert[:self.nvert] == start)):
            raise Fallback(f"the start basis of {self.side} is not lexicographically feasible")

    def _decide(self, mask: int) -> None:
        """A basis the floats left undecided, in rationals: refused when it is no
        lexicographically feasible basis (a candidate of an undecided ratio test);
        else its vertex, and its neighbours by the lexicographic ratio test."""
        self.deadline.check()
        self.exact_bases += 1
        p = self.poly
        got = p.exact_dictionary(mask)
        if got is None:
            self.stats["refused_bases"] += 1
            return
        beta, D, rowlab, collab, u = got
        rows = _LexRows(p, got)
        if not all(b > 0 or (b == 0 and _lex_positive(rows[r])) for r, b in enumerate(beta)):
            self.stats["refused_bases"] += 1
            return
        self.start_accepted |= mask == self.start
        labels = mask
        for r, b in enumerate(beta):
            if b == 0:
                labels |= 1 << rowlab[r]
        if labels == mask:
            self.vert_exact(mask)
        else:
            self.exact_vertices.setdefault(labels, u)
        for j, lab in enumerate(collab):
            arg = _lex_min_ratio(rows, beta, [D[r, j] for r in range(len(beta))])
            if arg is not None:
                self._push((mask & ~(1 << lab)) | (1 << rowlab[arg]))

    def vert_exact(self, mask: int) -> None:
        if self.nvert >= len(self.vert):
            self._grow()
        self.vert[self.nvert] = mask
        self.nvert += 1

    def label_masks(self) -> tuple[np.ndarray, list[int]]:
        """LCP-pair label masks: of the nondegenerate vertices (array) and of the
        degenerate ones (list, in the order of ``exact_vertices``)."""
        pairs = self.poly.pairs
        nd = _relabel(self.vert[:self.nvert], pairs)
        deg = _relabel(np.array(list(self.exact_vertices), np.int64), pairs).tolist()
        return nd, deg

    def exact_point(self, lcp_mask: int, local: dict) -> list:
        """The exact vertex (LCP order of this side's coordinates) with label mask
        ``lcp_mask`` (``local`` maps LCP masks of degenerate vertices to local ones)."""
        m = local.get(lcp_mask)
        if m is not None:
            return self.exact_vertices[m]
        back = 0
        for lab, pair in enumerate(self.poly.pairs.tolist()):
            if (lcp_mask >> pair) & 1:
                back |= 1 << lab
        return self.poly.exact_dictionary(back)[4]


def _relabel(masks: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    out = np.zeros(len(masks), np.int64)
    for lab, pair in enumerate(pairs.tolist()):
        out |= ((masks >> lab) & 1) << pair
    return out


# -- solutions from pairs of vertices --------------------------------------------------------------
def _pairs(xnd, xdeg, ynd, ydeg, full: int):
    """Complementary pairs of label masks (``Lx | Ly = full``)."""
    out = [(int(v), full ^ int(v)) for v in np.intersect1d(xnd, full ^ ynd)]
    ys = np.concatenate([ynd, np.array(ydeg, np.int64)])
    for lx in xdeg:
        out += [(lx, int(ly)) for ly in ys[(ys | lx) == full]]
    for ly in ydeg:
        out += [(int(lx), ly) for lx in xnd[(xnd | ly) == full]]
    return out


def _pattern_of(T: int, R, C) -> list[int]:
    """The LCP pattern whose polyhedron is ``F_T(X) x G_~T(Y)``: R outside T, C inside."""
    return sorted([int(i) for i in R if not (T >> int(i)) & 1]
                  + [int(j) for j in C if (T >> int(j)) & 1])


def _face_is_point(em, forced: int, labels: int, coords, rows) -> bool | None:
    """Is the face ``{u in P : the constraints of forced are tight}`` of the polyhedron
    P (coordinates ``coords``, rows ``M[rows, coords]``) only its vertex v with tight
    set ``labels``?

    Its directions at v are the d with ``d_i = 0`` on the forced coordinates,
    ``M_j d = 0`` on the forced rows and ``>= 0`` on the other tight constraints of v.
    Decided exactly: no direction when the equations have full rank; with a
    one-dimensional kernel (kappa), a direction exists iff kappa or -kappa keeps every
    other tight constraint nonnegative.  None: a larger kernel (the caller decides by
    an exact LP)."""
    import flint

    free = [int(c) for c in coords if not (forced >> int(c)) & 1]
    tight = [int(r) for r in rows if (forced >> int(r)) & 1]
    if not free:
        return True
    if tight:
        num, _ = em.sub(tight, free).numer_denom()
        basis, nullity = num.nullspace()
    else:
        basis, nullity = flint.fmpz_mat(len(free), len(free), [int(i == j) for i in range(
            len(free)) for j in range(len(free))]), len(free)
    if nullity == 0:
        return True
    if nullity > 1:
        return None
    kappa = [basis[t, 0] for t in range(len(free))]
    signs = set()
    for t, c in enumerate(free):
        if (labels >> c) & 1:
            signs.add((kappa[t] > 0) - (kappa[t] < 0))
    for r in rows:
        r = int(r)
        if (labels >> r) & 1 and not (forced >> r) & 1:
            g = sum((em.entries[r][c] * kappa[t] for t, c in enumerate(free) if kappa[t] != 0),
                    flint.fmpq(0))
            signs.add((g > 0) - (g < 0))
    return 1 in signs and -1 in signs


def _solution(lcp, lx: int, ly: int, R, C, walks, locals_, stats, deadline) -> FoundSolution:
    from ..lcp.exact import exact_w, to_fraction
    from ._exactcheck import Piece

    k = lcp.k
    full = (1 << k) - 1
    in_r = set(R.tolist())
    support = [i for i in range(k) if not ((lx if i in in_r else ly) >> i) & 1]
    if lx ^ ly == full:  # nondegenerate pair: a strictly complementary basic solution
        piece = verified_piece(lcp, support)
        if piece is not None and piece.kind == "point":
            stats["verified_in_floats"] += 1
            return found_solution(piece)
    stats["exact_solutions"] += 1
    em, eq = lcp.exact
    import flint

    z = [flint.fmpq(0)] * k
    for walk, mask, coords in ((walks[0], lx, R), (walks[1], ly, C)):
        u = walk.exact_point(mask, locals_[walk.side])
        for t, i in enumerate(coords.tolist()):
            z[i] = u[t]
    w = exact_w(em, eq, z)
    if any(v < 0 for v in z) or any(v < 0 for v in w) or any(
            a != 0 and b != 0 for a, b in zip(z, w, strict=True)):
        raise Fallback("a joined pair of vertices is not an exact solution")
    index = em.minor(support)
    index = 0 if index == 0 else (1 if index > 0 else -1)
    kind, pattern = "point", support
    # isolated iff F_{~Ly}(X) = {x} and G_{~Lx}(Y) = {y}
    checks = ((full ^ ly, lx, R, C, full ^ ly), (full ^ lx, ly, C, R, lx))
    for forced, labels, coords, rows, T in checks:
        deadline.check()
        point = _face_is_point(em, forced, labels, coords, rows)
        if point:
            continue
        if point is False:
            kind, pattern = "continuum", _pattern_of(T, R, C)
            break
        stats["isolation_lps"] += 1
        a = _pattern_of(T, R, C)
        got = analyse_pattern(lcp, a, deadline=deadline)
        if got.kind == "continuum":
            kind, pattern = "continuum", a
            break
    fz = tuple(to_fraction(v) for v in z)
    fw = tuple(to_fraction(v) for v in w)
    return found_solution(Piece(kind=kind, z=fz, w=fw, index=index, pattern=tuple(pattern)))


def solve_bipartite(lcp, split, deadline) -> BackendResult:
    """Every solution of the bipartite LCP ``lcp`` (pairs ``split = (R, C)``): the
    vertex walks of X and Y, their complementary pairs, each verified; a continuum when
    some extreme solution is not isolated (then every extreme solution is listed, those
    on a continuum with ``piece="continuum"`` and the pattern of one).  Raises
    :class:`Fallback` when the structure cannot be used."""
    from . import _vertex_kernels

    R, C = split
    sc = scaling(lcp)
    if not sc.exact:
        raise Fallback("the scaled floats are not the exact data")
    k = lcp.k
    kern = _vertex_kernels.pick(k)
    stats = {"structure": "bipartite", "pairs": (len(R), len(C)), "bases": 0,
             "exact_bases": 0, "vertices": (0, 0), "degenerate_vertices": (0, 0),
             "verified_in_floats": 0, "exact_solutions": 0, "isolation_lps": 0,
             "refused_bases": 0}
    walks = (_Walk(_Polyhedron(lcp, sc, R, C), kern, deadline, stats, "X"),
             _Walk(_Polyhedron(lcp, sc, C, R), kern, deadline, stats, "Y"))
    stopped = False
    try:
        for walk in walks:
            walk.run()
    except TimeLimitReached:
        stopped = True
    labels = [walk.label_masks() for walk in walks]
    locals_ = {}
    for walk, (_, deg) in zip(walks, labels, strict=True):
        locals_[walk.side] = dict(zip(deg, walk.exact_vertices, strict=True))
    stats["vertices"] = tuple(walk.nvert + len(walk.exact_vertices) for walk in walks)
    stats["degenerate_vertices"] = tuple(len(walk.exact_vertices) for walk in walks)
    stats["exact_bases"] = sum(walk.exact_bases for walk in walks)
    full = (1 << k) - 1
    found: list[FoundSolution] = []
    try:
        for lx, ly in _pairs(*labels[0], *labels[1], full):
            found.append(_solution(lcp, lx, ly, R, C, walks, locals_, stats, deadline))
    except TimeLimitReached:
        stopped = True
    found.sort(key=lambda s: tuple(np.asarray(s.z, dtype=float)))
    continuum = any(f.piece == "continuum" for f in found)
    # every 1 x 1 principal minor is 0: singular bases are there, whatever was met
    degenerate = True
    if stopped:
        stats["message"] = ("time_limit reached during the vertex walk; the list may be "
                            "partial")
    return BackendResult(status=Status.of(bool(found), stopped=stopped, continuum=continuum),
                         solutions=tuple(found), complete=not stopped, degenerate=degenerate,
                         continuum=continuum, info=stats)
