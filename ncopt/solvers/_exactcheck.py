"""Exact checks shared by every backend (enumerate, milp, mpcc, lemke).

A numerical method only *proposes* a complementary pattern; what it reports is decided
here, for the rational numbers the problem denotes (``lcp.exact``):

* :func:`analyse_pattern` -- the solutions with a given pattern ``a`` (z supported in
  a, ``w_a = 0``): none, one point, a continuum; or, when there is no solution, whether
  the homogeneous problem has a *ray* with that pattern.  A nonsingular pattern is
  first decided in floats with a rigorous error bound (:func:`verified_piece`); only
  when that is inconclusive do rationals run;
* :func:`singular_piece` -- the polyhedron of solutions of a singular pattern (an
  exact rational simplex): empty, one point or a continuum;
* :func:`polish` -- from an approximate ``z`` (and ``w``) to verified exact solutions:
  fix the active set, decide the pattern, check every sign;
* :func:`is_isolated` -- whether a degenerate solution (a pair with ``z_i = w_i = 0``)
  is the only solution near itself, so that every pattern through it may be skipped;
* :func:`scaling` (and the older :func:`equilibrate`) and :func:`rounded_data` -- the
  float data the numerical methods see: the exact data rounded to nearest, scaled by
  powers of two over the whole float range.

Positive diagonal scaling ``M -> R M C``, ``q -> R q`` maps the solutions
``z -> C^-1 z``, ``w -> R w`` one to one and keeps every pattern: it changes the
numbers a float method sees, never the answer.

Every exact helper takes ``deadline`` (a :class:`ncopt._common.deadline.Deadline`), checked in
its loops; it raises ``TimeLimitReached`` for the method's top level to catch.

References
----------
Ivanov (2003), (3.2); K. G. Murty, *Linear Complementarity, Linear and Nonlinear
Programming* (1988), ch. 3 (complementary cones); D. Ruiz, "A scaling algorithm to
equilibrate both rows and columns norms in matrices", RAL-TR-2001-034; S. M. Rump,
"Verification methods", Acta Numerica 19 (2010).
"""

from __future__ import annotations

import itertools
import math
import weakref
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..lcp.exact import exact_w
from ._backend import FoundSolution
from .pieces import Piece
from .results import Deferred, LazyField

__all__ = ["Piece", "Scaling", "scaling", "analyse_pattern", "verified_piece",
           "singular_piece", "polish", "is_isolated", "rounded_data", "equilibrate",
           "found_solution", "pattern_sets", "exact_dot_values", "brute_force_exact",
           "exact_lp_point"]

#: Degenerate sets larger than this are not tested for isolation (2^|D| exact checks).
ISOLATION_MAX_DEGENERATE = 10
_TINY = np.finfo(float).tiny  # smallest normal float


# -- the float data methods see ------------------------------------------------------------
def rounded_data(lcp) -> tuple[np.ndarray, np.ndarray, bool]:
    """``(M, q, exact)``: the exact data rounded to nearest (``|error| <= 2^-53
    |entry|`` in the normal range, up to 2^-1075 below it; ``+-inf`` beyond it), and
    whether the rounding changed nothing.

    For a plain LCP this is ``lcp.M, lcp.q`` itself (exact); for one made from a
    defining mapping it is the correctly rounded ``A1^-1 A2``, ``A1^-1 B`` rather than
    the float solve.
    """
    if lcp.exact_in_floats:
        return np.asarray(lcp.M), np.asarray(lcp.q), True
    from ..lcp.exact import fmpq_of, to_float

    em, eq = lcp.exact
    M = np.array([[to_float(v) for v in row] for row in em.entries], dtype=float)
    q = np.array([to_float(v) for v in eq], dtype=float)
    exact = (bool(np.isfinite(M).all() and np.isfinite(q).all())
             and all(fmpq_of(M[i, j]) == v for i, row in enumerate(em.entries)
                     for j, v in enumerate(row))
             and all(fmpq_of(q[i]) == v for i, v in enumerate(eq)))
    return M, q, exact


@dataclass(frozen=True, eq=False)
class Scaling:
    """A power-of-two equilibration of an LCP, over the whole float range.

    The scaled problem is ``w' = M' z' + q'`` with ``M'_ij = 2^(r_i + c_j) M_ij``,
    ``q'_i = 2^(r_i + t) q_i``; its solutions are ``z'_j = 2^(t - c_j) z_j``,
    ``w'_i = 2^(r_i + t) w_i`` (same patterns, same signs).  ``M``, ``q`` are the scaled
    floats -- the correct rounding of the exact scaled data -- and ``exact`` says
    whether they are that data exactly (false when the LCP's data are not floats, or an
    entry fell into the subnormal range and lost bits).
    """

    r: np.ndarray
    c: np.ndarray
    t: int
    M: np.ndarray
    q: np.ndarray
    exact: bool

    def z_from(self, zs: np.ndarray) -> np.ndarray:
        """Unscaled z of a scaled z' (exact while the result stays normal)."""
        return np.ldexp(zs, self.c - self.t)

    def w_from(self, ws: np.ndarray) -> np.ndarray:
        return np.ldexp(ws, -self.r - self.t)


_SCALINGS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def scaling(lcp, *, balance: bool = True) -> Scaling:
    """The :class:`Scaling` of ``lcp`` (computed once per LCP).

    The row step first brings every row's largest entry to [1, 2), so data scaled by
    any power of two (subnormals to near the float maximum) give the same scaled floats;
    then (``balance``) Ruiz half-steps balance rows and columns
    (:func:`ncopt.solvers._kernels.equilibrate_exponents`).
    """
    memo = _SCALINGS.setdefault(lcp, {})
    if balance in memo:
        return memo[balance]
    from . import _kernels

    iterations = 8 if balance else 0
    M, q, data_exact = rounded_data(lcp)
    M = np.ascontiguousarray(M, dtype=float)
    q = np.ascontiguousarray(q, dtype=float)
    if np.isfinite(M).all() and np.isfinite(q).all():
        r, c, t, Ms, qs, exact = _kernels.pick(lcp.k).scale_data(M, q, iterations)
        t, exact = int(t), bool(exact) and data_exact
        if not data_exact:
            # the rounded data scaled are not the rounding of the exact scaled data when
            # a rounding lost bits (subnormal, or a nonzero to 0): round it afresh
            Ms, qs = _rounded_scaled(lcp, r, c, t)
    else:  # exact entries beyond the float range: no float view can be exact
        r, c, t = np.zeros(lcp.k, np.int64), np.zeros(lcp.k, np.int64), 0
        Ms, qs, exact = M.copy(), q.copy(), False
    for a in (Ms, qs):
        a.flags.writeable = False
    got = memo[balance] = Scaling(r, c, t, Ms, qs, exact)
    return got


def _rounded_scaled(lcp, r, c, t: int):
    """The exact data times ``2^(r_i + c_j)`` (M), ``2^(r_i + t)`` (q), rounded to nearest."""
    from ..lcp.exact import to_float

    def shifted(v, e: int) -> float:
        return to_float(v * (1 << e) if e >= 0 else v / (1 << -e))

    (em, eq), r, c = lcp.exact, [int(v) for v in r], [int(v) for v in c]
    Ms = np.array([[shifted(v, r[i] + c[j]) for j, v in enumerate(row)]
                   for i, row in enumerate(em.entries)], dtype=float)
    return Ms, np.array([shifted(v, r[i] + t) for i, v in enumerate(eq)], dtype=float)


def equilibrate(M: np.ndarray, q: np.ndarray | None = None, *, iterations: int = 8):
    """Power-of-two scaling of ``[M q]`` with exactly representable factors.

    Returns ``(R M C, R q c_t, r, c, c_t)``: r, c vectors of powers of two (floats),
    c_t a power of two, the products exact in floating point.  The exponents are those
    of :func:`scaling` (the whole float range); when a factor or a scaled entry would
    leave the normal range the exponents are halved towards 0 until everything is
    exact (the identity at worst).  Zero rows and columns keep scale 1.
    """
    from . import _kernels

    M = np.ascontiguousarray(M, dtype=float)
    k = M.shape[0]
    q = np.zeros(k) if q is None else np.ascontiguousarray(q, dtype=float)
    er, ec, et = _kernels.pick(k).equilibrate_exponents(M, q, iterations)
    er, ec, et = np.asarray(er, np.int64), np.asarray(ec, np.int64), int(et)
    with np.errstate(all="ignore"):
        for _ in range(12):
            Ms = np.ldexp(M, er[:, None] + ec[None, :])
            qs = np.ldexp(q, er + et)
            ok = (np.all(np.abs(np.concatenate([er, ec, [et]])) <= 1000)
                  and np.array_equal(np.ldexp(Ms, -(er[:, None] + ec[None, :])), M)
                  and np.array_equal(np.ldexp(qs, -(er + et)), q)
                  and not np.any((Ms != 0) & (np.abs(Ms) < _TINY))
                  and not np.any((qs != 0) & (np.abs(qs) < _TINY)))
            if ok:
                break
            er, ec, et = er // 2, ec // 2, et // 2
        else:  # pragma: no cover - the zero exponents always pass
            er, ec, et = er * 0, ec * 0, 0
            Ms, qs = M.copy(), q.copy()
    return Ms, qs, np.ldexp(1.0, er), np.ldexp(1.0, ec), float(np.ldexp(1.0, et))


# -- exact dot products (for certificates) ------------------------------------------------
def _split(a: np.ndarray):
    c = 134217729.0 * a  # 2^27 + 1 (Veltkamp)
    hi = c - (c - a)
    return hi, a - hi


def exact_dot_values(E: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``E^T y`` for float E (k, m) and y (k,), each entry correctly rounded.

    Each product is split error-free into two floats (Dekker's TwoProduct) and each
    column's 2k terms summed with :func:`math.fsum`, which rounds the exact sum
    correctly -- so the sign, in particular, is the sign of the exact value.  Entries
    beyond 2^500 in size, or products that could underflow, fall back to rationals
    (a sum beyond the float range rounds to ``+-inf``).
    """
    from ..lcp.exact import to_float

    E = np.asarray(E, dtype=float)
    y = np.asarray(y, dtype=float)
    with np.errstate(all="ignore"):
        p = E * y[:, None]
    small = np.abs(p[p != 0]).min(initial=1.0)
    if E.size and (np.abs(E).max() > 2.0 ** 500 or np.abs(y).max() > 2.0 ** 500
                   or small < 2.0 ** -900):
        out = []
        for j in range(E.shape[1]):
            total = sum((Fraction(float(a)) * Fraction(float(b)) for a, b in zip(E[:, j], y,
                                                                              strict=True)),
                        Fraction(0))
            out.append(to_float(total))
        return np.array(out, dtype=float)
    ah, al = _split(E)
    bh, bl = _split(y[:, None])
    err = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    terms = np.concatenate([p, err], axis=0)
    return np.array([math.fsum(terms[:, j].tolist()) for j in range(E.shape[1])], dtype=float)


# -- one pattern ------------------------------------------------------------------------------
def _exact_point(lcp, a: list[int]):
    """Exact ``(z, w)`` of the nonsingular pattern a (fmpq tuples)."""
    from ..lcp.exact import complementary_solution

    em, eq = lcp.exact
    z, w = complementary_solution(em, eq, a)
    return tuple(z), tuple(w)


def _exact_point_mapping(source, a: list[int]):
    """Exact ``(z, w)`` of the pattern a of the LCP of a defining mapping, from
    ``Bs u - Ns v = B`` in the pattern's unknowns: one exact k x k solve, without the
    exact ``Bs^-1 Ns`` (fmpq tuples)."""
    import flint

    from ..lcp.exact import fmpq_of

    Bs, Ns, B = source.exact_system()
    k = B.shape[0]
    inside = np.zeros(k, dtype=bool)
    inside[a] = True
    K = np.where(inside[None, :], -Ns, Bs)
    x = flint.fmpq_mat(k, k, [fmpq_of(v) for v in K.ravel().tolist()]).solve(
        flint.fmpq_mat(k, 1, [fmpq_of(v) for v in B.tolist()]))
    zero = flint.fmpq(0)
    z = tuple(x[i, 0] if inside[i] else zero for i in range(k))
    w = tuple(zero if inside[i] else x[i, 0] for i in range(k))
    return z, w


def verified_piece(lcp, support) -> Piece | None:
    """The pattern ``a = support`` decided in floats, or None when floats cannot tell.

    On the scaled data (:func:`scaling`; only when they are the exact data) the system
    ``M_aa z_a = -q_a`` -- for the LCP of a defining mapping, the system (2.3) in the
    pattern's unknowns, so the exact ``A1^-1 A2`` is never needed -- is solved with a
    rigorous error bound
    (:func:`ncopt.solvers._kernels.verify_system`): proven ``z_a > 0`` and
    ``w = M z + q > 0`` off a gives a ``"point"`` piece -- strictly complementary, so
    the pattern determines it and its exact values are computed only when asked for;
    a proven negative entry gives ``"empty"`` (``M_aa`` is proven nonsingular, so
    there is no ray either).  A mapping whose exact data are not its floats (a contact
    problem's exact reduction) is verified the same way on ball enclosures of its exact
    (2.3) (:meth:`ncopt.lcp._bases.PivotedExact.verify_on_balls`).  Degenerate,
    singular, ill-conditioned or out-of-range patterns return None.
    """
    from . import _kernels

    kern = _kernels.pick(lcp.k)
    a = sorted(int(i) for i in support)
    inside = np.zeros(lcp.k, dtype=np.bool_)
    inside[a] = True
    source = lcp._mapping_source()
    if source is not None and not source.float_system:
        # a mapping whose exact data differ from its floats (a contact problem's exact
        # reduction): verified on ball enclosures of (2.3), no exact data needed
        code, z, w, sign, floats_ok = source.verify_on_balls(inside)
    elif source is not None:
        # an LCP of a defining mapping: verified on (2.3) itself, no exact A* needed
        Bs, Ns, B = source.system()
        if source.basis_sign is None:
            source.basis_sign = int(kern.basis_sign(Bs))
        code, z, w, sign_k, floats_ok = kern.verify_mapping(Bs, Ns, B, inside)
        sign = (-1) ** len(a) * int(sign_k) * source.basis_sign
        if code == 1 and sign == 0:
            code = 0  # verified, but the index is unknown: decide exactly
    else:
        sc = scaling(lcp)
        if not sc.exact:
            return None
        code, z, w, sign, floats_ok = kern.verify_pattern(sc.M, sc.q, inside, sc.r, sc.c,
                                                              sc.t)
    pattern = tuple(a)
    if code == -1:
        return Piece(kind="empty", pattern=pattern)
    if code != 1:
        return None
    def exact_point():
        return _exact_point(lcp, a) if source is None else _exact_point_mapping(source, a)

    if not floats_ok:
        # the unscaled values left the normal range (or a rounding is undecided): the
        # pattern is verified, the values are computed exactly
        ez, ew = exact_point()
        return Piece(kind="point", z=ez, w=ew, index=int(sign), pattern=pattern)
    point = Deferred(exact_point)
    return Piece(kind="point", z=Deferred(lambda: point.get()[0]),
                 w=Deferred(lambda: point.get()[1]), index=int(sign), pattern=pattern,
                 floats=(z, w))


def exact_lp_point(em, eq, a: list[int], homogeneous: bool, deadline=None):
    """A vertex of ``{u >= 0 : M_aa u + q_a = 0, M_ra u + q_r >= 0}`` (q dropped and
    ``sum u = 1`` added when ``homogeneous``), or None when that set is empty."""
    import flint

    from ..lcp.exact_lp import minimize

    k = len(eq)
    A, b = _pattern_system(em, eq, a)
    n, ns = len(a), k - len(a)
    zero, one = flint.fmpq(0), flint.fmpq(1)
    if homogeneous:
        b = [zero] * (n + ns)
        A.append([one] * n + [zero] * ns)
        b.append(one)
    res = minimize([zero] * (n + ns), A, b, deadline=deadline)
    if res.status != "optimal":
        return None
    z = [zero] * k
    for t, i in enumerate(a):
        z[i] = res.x[t]
    return z


def _pattern_system(em, eq, a: list[int]):
    """``(A, b)`` of the variables (u, s) >= 0 with ``M_aa u = -q_a``,
    ``M_ra u - s = -q_r``: the polyhedron of solutions with pattern a."""
    import flint

    k = len(eq)
    inside = set(a)
    rest = [i for i in range(k) if i not in inside]
    ns = len(rest)
    zero, minus = flint.fmpq(0), flint.fmpq(-1)
    A = [[em.entries[i][j] for j in a] + [zero] * ns for i in a]
    A += [[em.entries[i][j] for j in a] + [minus if t == r else zero for t in range(ns)]
          for r, i in enumerate(rest)]
    b = [-eq[i] for i in a] + [-eq[i] for i in rest]
    return A, b


def singular_piece(lcp, a, *, deadline=None):
    """The solutions whose z is supported in ``a`` and whose w vanishes on ``a``.

    That set, ``P_a = {u >= 0 : M_aa u + q_a = 0, M_{~a,a} u + q_{~a} >= 0}``, is a
    polyhedron; for singular ``M_aa`` it may be empty, one point, or infinite.  An
    inconsistent ``M_aa u = -q_a`` (exact ranks) is empty at once; otherwise an exact
    rational simplex (:mod:`ncopt.lcp.exact_lp`) minimises and maximises every
    coordinate.  Returns None (empty), ``(z, w)`` (one point, as fmpq lists) or
    ``"continuum"``.
    """
    import flint

    from ..lcp.exact_lp import minimize

    em, eq = lcp.exact
    a = [int(i) for i in a]
    n = len(a)
    if n:
        maa = em.sub(a, a)
        aug = flint.fmpq_mat(n, n + 1, [v for i in a for v in
                                        ([em.entries[i][j] for j in a] + [eq[i]])])
        if aug.rank() > maa.rank():
            return None  # M_aa u = -q_a has no solution at all
    A, b = _pattern_system(em, eq, a)
    nv = lcp.k  # u (n) and slacks (k - n)
    zero = flint.fmpq(0)
    first = minimize([zero] * nv, A, b, deadline=deadline)
    if first.status == "infeasible":
        return None
    point = []
    for t in range(n):
        c = [zero] * nv
        c[t] = flint.fmpq(1)
        lo = minimize(c, A, b, deadline=deadline)
        c[t] = flint.fmpq(-1)
        hi = minimize(c, A, b, deadline=deadline)
        if hi.status == "unbounded" or lo.value != -hi.value:
            return "continuum"
        point.append(lo.value)
    z = [zero] * lcp.k
    for t, i in enumerate(a):
        z[i] = point[t]
    return z, exact_w(em, eq, z, a)


def analyse_pattern(lcp, support, *, deadline=None) -> Piece:
    """Exactly what the pattern ``a = support`` carries (see :class:`Piece`).

    First in floats with a rigorous bound (:func:`verified_piece`).  Otherwise, exactly:
    nonsingular ``M_aa`` -- the basic solution ``z_a = -M_aa^-1 q_a`` if every sign is
    right, else nothing (and no ray: ``M_aa d_a = 0`` forces ``d = 0``); singular --
    :func:`singular_piece` tells empty, point or continuum, and an exact feasibility LP
    with ``sum d = 1`` looks for a ray.
    """
    from ..lcp.exact import complementary_solution

    a = sorted(int(i) for i in support)
    fast = verified_piece(lcp, a)
    if fast is not None:
        return fast
    if deadline is not None:
        deadline.check()
    em, eq = lcp.exact
    res = complementary_solution(em, eq, a)
    pattern = tuple(a)
    if res is not None:
        z, w = res
        if all(v >= 0 for v in z) and all(v >= 0 for v in w):
            return Piece(kind="point", z=tuple(z), w=tuple(w),
                         index=1 if em.minor(a) > 0 else -1, pattern=pattern)
        return Piece(kind="empty", pattern=pattern)
    piece = singular_piece(lcp, a, deadline=deadline)
    if piece is None:
        if exact_lp_point(em, eq, a, homogeneous=True, deadline=deadline) is not None:
            return Piece(kind="ray", pattern=pattern)
        return Piece(kind="empty", pattern=pattern)
    if piece == "continuum":
        z = exact_lp_point(em, eq, a, homogeneous=False, deadline=deadline)
        return Piece(kind="continuum", z=tuple(z), w=tuple(exact_w(em, eq, z, a)), index=0,
                     pattern=pattern)
    z, w = piece
    return Piece(kind="point", z=tuple(z), w=tuple(w), index=0, pattern=pattern)


def pattern_sets(z, w) -> tuple[list[int], list[int], list[int]]:
    """``(P, N, D)``: the pairs with z > 0, with w > 0, and with both zero (exact)."""
    P = [i for i, v in enumerate(z) if v > 0]
    N = [i for i, v in enumerate(w) if v > 0 and z[i] == 0]
    D = [i for i in range(len(z)) if z[i] == 0 and w[i] == 0]
    return P, N, D


def is_isolated(lcp, z, w, *, deadline=None) -> bool | None:
    """Is the exact solution ``(z, w)`` the only solution of every pattern through it?

    The patterns through z are ``P <= a <= P u D`` (P: z > 0, D: z = w = 0).  Near z the
    solutions are ``z + d`` with ``d_N = 0``, ``(M d)_P = 0`` and, on D, ``d_D >= 0``,
    ``(M d)_D >= 0`` complementary; with ``M_PP`` nonsingular ``d_P`` is eliminated and
    ``(M d)_D = S d_D``, S the Schur complement.  So z is isolated iff the homogeneous
    LCP ``(S, 0)`` has only the trivial solution, decided exactly pattern by pattern.
    Returns None (unknown) when ``M_PP`` is singular or ``|D|`` exceeds
    :data:`ISOLATION_MAX_DEGENERATE`.
    """
    import flint

    from ..lcp.exact import ExactMatrix

    em, _ = lcp.exact
    P, _, D = pattern_sets(z, w)
    if not D:
        return True  # a point piece of its only pattern (the caller checked the kind)
    if len(D) > ISOLATION_MAX_DEGENERATE:
        return None
    if P:
        mpp = em.sub(P, P)
        if mpp.det() == 0:
            return None
        S = em.sub(D, D) - em.sub(D, P) * mpp.solve(em.sub(P, D))
    else:
        S = em.sub(D, D)
    d = len(D)
    s_exact = ExactMatrix.from_fmpq_mat(S)
    zeros = [flint.fmpq(0)] * d
    for size in range(1, d + 1):
        for sub in itertools.combinations(range(d), size):
            if deadline is not None:
                deadline.check()
            if s_exact.minor(sub) != 0:
                continue  # S_sub d = 0 forces d = 0
            if exact_lp_point(s_exact, zeros, list(sub), homogeneous=True,
                               deadline=deadline) is not None:
                return False
    return True


def found_solution(piece: Piece, degenerate: bool | None = None,
                   pattern: tuple[int, ...] | None = None) -> FoundSolution:
    """A :class:`FoundSolution` of a point or continuum piece (exact values deferred
    when the piece was verified in floats); ``pattern`` overrides the piece's (given
    here, since ``dataclasses.replace`` would compute the deferred values)."""
    from ..lcp.exact import fractions_to_float, to_fraction

    pattern = piece.pattern if pattern is None else pattern
    if piece.floats is not None and LazyField.pending(piece, "z") is not None:
        zf, wf = piece.floats
        return FoundSolution(
            z=zf, exact_z=Deferred(lambda: tuple(to_fraction(v) for v in piece.z)),
            index=piece.index, degenerate=False, pattern=pattern, piece=piece.kind,
            exact_w=Deferred(lambda: tuple(to_fraction(v) for v in piece.w)), w=wf)
    fz = tuple(to_fraction(v) for v in piece.z)
    fw = tuple(to_fraction(v) for v in piece.w)
    if degenerate is None:
        degenerate = any(zi == 0 and wi == 0 for zi, wi in zip(fz, fw, strict=True))
    return FoundSolution(z=fractions_to_float(fz), exact_z=fz, index=piece.index,
                         degenerate=bool(degenerate or piece.kind == "continuum"),
                         pattern=pattern, piece=piece.kind, exact_w=fw)


def candidate_supports(z: np.ndarray, w: np.ndarray, limit: int = 4) -> list[tuple[int, ...]]:
    """Active-set guesses from an approximate solution, most plausible first.

    ``a = {i : z_i > w_i}`` first; then the same guess with the most ambiguous pairs
    (``z_i`` and ``w_i`` closest, relative to their size) flipped one at a time.
    """
    z = np.asarray(z, dtype=float)
    w = np.asarray(w, dtype=float)
    base = z > w
    out = [tuple(int(i) for i in np.flatnonzero(base))]
    with np.errstate(all="ignore"):
        scale = np.maximum(np.maximum(np.abs(z), np.abs(w)), 1e-300)
        ambiguity = np.nan_to_num(np.abs(z - w) / scale, nan=0.0)
    for i in np.argsort(ambiguity, kind="stable")[: max(0, limit - 1)]:
        flip = base.copy()
        flip[i] = not flip[i]
        out.append(tuple(int(j) for j in np.flatnonzero(flip)))
    return list(dict.fromkeys(out))


def polish(lcp, z: np.ndarray, w: np.ndarray | None = None, *, guesses: int = 4,
           cache: dict | None = None, deadline=None) -> Piece | None:
    """Verified exact solution near an approximate ``z``: fix the active set, decide the
    pattern (:func:`analyse_pattern`: floats with a rigorous bound first), a few
    active-set guesses in turn.

    Returns the first :class:`Piece` of kind point or continuum, or None when no guess
    verifies -- then the approximate point is *not* reported as a solution.  The
    guesses compare z and w in the equilibrated variables (:func:`scaling`), so they do
    not depend on the units of the data.
    """
    sc = scaling(lcp)
    with np.errstate(all="ignore"):
        zs = np.ldexp(np.asarray(z, dtype=float), sc.t - sc.c)
        ws = sc.M @ zs + sc.q if w is None else np.ldexp(np.asarray(w, dtype=float),
                                                          sc.r + sc.t)
    z, w = zs, ws
    cache = {} if cache is None else cache
    for a in candidate_supports(z, w, guesses):
        piece = cache.get(a)
        if piece is None:
            piece = cache[a] = analyse_pattern(lcp, a, deadline=deadline)
        if piece.kind in ("point", "continuum"):
            return piece
    return None


def brute_force_exact(lcp) -> tuple[set[tuple], bool]:
    """Reference enumeration in exact arithmetic, basis by basis (for tests; O(2^k k^3)).

    Returns the set of distinct solutions z (tuples of Fraction) and whether a
    continuum exists.
    """
    import itertools

    from ..lcp.exact import complementary_solution, to_fraction

    em, eq = lcp.exact
    sols: set[tuple] = set()
    continuum = False
    for size in range(lcp.k + 1):
        for a in itertools.combinations(range(lcp.k), size):
            res = complementary_solution(em, eq, list(a))
            if res is None:
                piece = singular_piece(lcp, list(a))
                if piece == "continuum":
                    continuum = True
                elif piece is not None:
                    sols.add(tuple(to_fraction(v) for v in piece[0]))
                continue
            z, w = res
            if all(v >= 0 for v in z) and all(v >= 0 for v in w):
                sols.add(tuple(to_fraction(v) for v in z))
    return sols, continuum
