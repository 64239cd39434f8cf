"""Witnesses that a matrix is not P: a load with two exact solutions.

By Fiedler and Ptak, M is not P iff some ``x != 0`` has ``x_i (M x)_i <= 0`` for all i.
From a failing index set a (``det M[a, a] <= 0``, shrunk to a minimal one whose proper
principal submatrices are all P when that is cheap) two distinct solutions ``z1, z2``
of one load q are built: for ``det M[a, a] < 0``, ``q_a = -M[a, a] e`` has the solution
``z_a = e`` of index -1 and exact enumeration finds another; for a zero minor, a null
vector x gives ``z1 = x+``, ``z2 = x-``.  Off ``a`` the load gets a positive slack, so
the other pairs -- in particular the other blocks of a block-triangular matrix -- are
strictly complementary; degenerate pairs (reported as ``degenerate``) appear only where
a zero minor forces them, or for a negative minor on a set too large to shrink and
enumerate (more than 16 pairs), where the Schur-complement vector of the failing pivot
is used instead.  ``x = z1 - z2`` is sign-reversing, since ``(z1 - z2)_i (w1 - w2)_i =
-(z1_i w2_i + z2_i w1_i) <= 0``.

A singular A1 of (2.3): ``B = A1 v+ = A1 v-`` for a null vector v has the solutions
``(x, y) = (v+, 0)`` and ``(v-, 0)``.

The load is scaled to unit norm -- or by the power of two nearest to that, when only
then it is exactly a float vector a user can pass back.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from ...lcp.exact import (
    ExactMatrix,
    binary_exponent,
    fmpq_matrix,
    fraction_rows,
    fractions_to_float,
    matvec,
    null_vector,
    primitive,
    principal_minor,
    to_float,
    to_fraction,
)
from .results import Witness, WitnessSolution

__all__ = ["build_witness", "singular_witness", "is_solution"]

#: Largest minimal set on which a nondegenerate witness is sought by enumeration.
ENUMERATE_K = 16


def is_solution(rows, q, z) -> bool:
    """``z >= 0``, ``w = M z + q >= 0`` and ``z . w = 0``, exactly."""
    w = [m + qi for m, qi in zip(matvec(rows, z), q, strict=True)]
    return (all(v >= 0 for v in z) and all(v >= 0 for v in w)
            and all(a * b == 0 for a, b in zip(z, w, strict=True)))


def _float_exact(v) -> bool:
    """The rational is exactly a (finite) float."""
    f = to_float(v)
    return math.isfinite(f) and Fraction(f) == v


def _extend(rows, a, q_a, sols_a) -> tuple[list[Fraction], list[list[Fraction]]]:
    """Extend a load and solutions on index set ``a`` to all pairs: z = 0 off ``a`` and
    a positive slack in q there, so the pairs off ``a`` are strictly complementary."""
    k = len(rows)
    a = list(a)
    full = []
    for za in sols_a:
        z = [Fraction(0)] * k
        for t, i in enumerate(a):
            z[i] = za[t]
        full.append(z)
    mz = [matvec(rows, z) for z in full]
    slack = max((abs(v) for v in q_a), default=Fraction(1)) or Fraction(1)
    q = [Fraction(0)] * k
    for t, i in enumerate(a):
        q[i] = q_a[t]
    inside = set(a)
    for i in range(k):
        if i not in inside:
            q[i] = max(-m[i] for m in mz) + slack
    return q, full


def _degenerate_pairs(N, q, z) -> int:
    """Number of degenerate pairs of a solution (for choosing the cleanest witness)."""
    w = [m + qi for m, qi in zip(matvec(N, z), q, strict=True)]
    return sum(1 for a, b in zip(z, w, strict=True) if a == 0 and b == 0)


def _equilibrate(N, q):
    """Powers of two ``r``, ``c`` such that ``N' = 2^r N 2^c`` has every row and column
    maximum in [1, 2) or so, and ``q' = 2^r q``.  ``(N', q')`` has the solutions
    ``z' = 2^-c z`` of ``(N, q)``: any magnitudes become a well-scaled float view."""
    n = len(N)
    exps = [[binary_exponent(v) if v != 0 else None for v in row] for row in N]
    r = [-max((e for e in row if e is not None), default=0) for row in exps]
    c = [-max((exps[i][j] + r[i] for i in range(n) if exps[i][j] is not None), default=0)
         for j in range(n)]
    two = Fraction(2)
    Ns = [[N[i][j] * two ** (r[i] + c[j]) for j in range(n)] for i in range(n)]
    return Ns, [q[i] * two ** r[i] for i in range(n)], c


def _second_solution(N, q_a, e, deadline):
    """Another exact solution of the small LCP ``(N, q_a)`` than ``e``, by exact
    enumeration (None if there is none, a continuum, no time, or the enumeration
    cannot handle the magnitudes)."""
    from ...lcp.data import LCP
    from ...solvers.enumerate_ import enumerate_

    n = len(N)
    Ns, qs, c = _equilibrate(N, q_a)
    lcp = LCP.exactly(np.array([[to_float(v) for v in r] for r in Ns]).reshape(n, n),
                      np.array([to_float(v) for v in qs]),
                      exact_M=ExactMatrix(Ns), exact_q=qs)
    remaining = None if deadline is None else deadline.remaining()
    if remaining is not None and remaining <= 0:
        return None
    try:
        res = enumerate_(lcp, time_limit=remaining)  # what it found is exact, complete or not
    except (ArithmeticError, ValueError):  # e.g. an overflow: the Schur vector still works
        return None
    if res.continuum:
        return None
    sols = [[v * Fraction(2) ** cj for v, cj in zip(z.exact_z, c, strict=True)]
            for z in res.solutions]
    others = [z for z in sols if z != e]
    # exact order: entries may lie beyond the float range (A* = A1^-1 A2 huge)
    others.sort(key=lambda z: (_degenerate_pairs(N, q_a, z), tuple(z)))
    return others[0] if others else None


def _two_solutions_on(rows, a, minor: Fraction, deadline):
    """A load on the index set ``a`` and >= 2 exact solutions supported in ``a``.

    Negative minor: ``q_a = -M_aa e`` has the solution e (index -1); exact enumeration
    of the small LCP finds the others (for a minimal set there always is one: the
    test suite checks this on many matrices).  Zero minor, or no second solution: a
    sign-reversing vector x (a null vector, or the Schur-complement vector
    ``(-M_gg^-1 M_gp, 1)`` with g = a minus its last index) gives ``z1 = x+``,
    ``z2 = x-``.
    """
    n = len(a)
    N = [[rows[i][j] for j in a] for i in a]
    if minor < 0 and n <= ENUMERATE_K:
        e = [Fraction(1)] * n
        q_a = [-v for v in matvec(N, e)]
        other = _second_solution(N, q_a, e, deadline)
        if other is not None:
            return q_a, [e, other]
    if minor == 0:
        x = null_vector(N)
    else:
        g, p = list(range(n - 1)), n - 1
        x = [Fraction(0)] * n
        x[p] = Fraction(1)
        if g:
            sol = fmpq_matrix([[N[i][j] for j in g] for i in g]).solve(
                fmpq_matrix([[N[i][p]] for i in g]))
            for i in g:
                x[i] = -to_fraction(sol[i, 0])
        x = primitive(x)
    xp = [max(v, Fraction(0)) for v in x]
    xm = [max(-v, Fraction(0)) for v in x]
    mxp, mxm = matvec(N, xp), matvec(N, xm)
    # x_i > 0: w1_i = 0, w2_i = -(N x)_i >= 0; x_i < 0: w2_i = 0, w1_i = (N x)_i >= 0;
    # x_i = 0: a slack keeps both w_i > 0.
    q_a = [-(mxp[i] if x[i] > 0 else mxm[i]) for i in range(n)]
    slack = max((abs(v) for v in q_a), default=Fraction(1)) or Fraction(1)
    q_a = [q_a[i] if x[i] != 0 else -min(mxp[i], mxm[i]) + slack for i in range(n)]
    return q_a, [xp, xm]


def _resolve(rows, q, sols):
    """The solutions' supports re-solved for another load q (None if any fails)."""
    out = []
    for z in sols:
        a = [i for i, v in enumerate(z) if v > 0]
        znew = [Fraction(0)] * len(z)
        if a:
            if principal_minor(rows, a) == 0:
                return None
            x = fmpq_matrix([[rows[i][j] for j in a] for i in a]).solve(
                fmpq_matrix([[-q[i]] for i in a]))
            for t, i in enumerate(a):
                znew[i] = to_fraction(x[t, 0])
        if not is_solution(rows, q, znew) or any(znew[i] <= 0 for i in a):
            return None
        out.append(znew)
    if len({tuple(z) for z in out}) < len(out):
        return None
    return out


def _scales(v) -> list[Fraction]:
    """Positive scale factors giving ``v`` unit Euclidean norm: the nearest float
    (norm 1 to rounding), then the nearest power of two (norm within a factor
    sqrt 2, but exact in binary: a float vector stays a float vector).  The norm is
    taken of ``v`` brought to [1, 2) by a power of two, so any magnitude works."""
    nz = [t for t in v if t != 0]
    if not nz:
        return [Fraction(1)]
    top = max(binary_exponent(t) for t in nz)
    p = Fraction(2) ** -top
    norm = math.sqrt(sum(to_float(t * p) ** 2 for t in nz))  # in [1, sqrt(k) 2)
    return [Fraction(1.0 / norm) * p, Fraction(2) ** -(top + round(math.log2(norm)))]


def _round_lcp(rows, q, sols):
    """Unit-norm load; the nearest floats when both solutions survive the rounding."""
    first = None
    for s in _scales(q):
        qs = [v * s for v in q]
        ss = [[v * s for v in z] for z in sols]
        first = first or (qs, ss)
        if all(_float_exact(v) for v in qs):
            return qs, ss, True
        qf = [Fraction(to_float(v)) for v in qs]
        again = _resolve(rows, qf, ss)
        if again is not None:
            return qf, again, True
    return first[0], first[1], False


def _round_mapping(rows, A1, q, sols):
    """Like :func:`_round_lcp`, rounding the mapping's right-hand side B = A1 q."""
    B0 = matvec(A1, q)
    first = None
    for s in _scales(B0):
        qs = [v * s for v in q]
        B = [v * s for v in B0]
        ss = [[v * s for v in z] for z in sols]
        first = first or (qs, ss, B)
        if all(_float_exact(v) for v in B):
            return qs, ss, B, True
        Bf = [Fraction(to_float(v)) for v in B]
        x = fmpq_matrix(A1).solve(fmpq_matrix([[v] for v in Bf]))
        qf = [to_fraction(x[i, 0]) for i in range(len(Bf))]
        again = _resolve(rows, qf, ss)
        if again is not None:
            return qf, again, Bf, True
    return first[0], first[1], first[2], False


def build_witness(view, rows, index_set, minimal: bool, deadline=None) -> Witness:
    """The witness for a failing index set of the whole problem (0-based pairs).

    ``rows`` is the exact matrix of the whole problem; the other pairs get a positive
    slack.  ``deadline`` only shortens the optional search for a nondegenerate second
    solution (a witness is always returned).
    """
    a = sorted(index_set)
    minor = principal_minor(rows, a)
    q_a, sols_a = _two_solutions_on(rows, a, minor, deadline)
    q, sols = _extend(rows, a, q_a, sols_a)
    if view.mapping is not None:
        A1 = fraction_rows(view.mapping.exact.A1.entries)
        q, sols, rhs, exact_in_float = _round_mapping(rows, A1, q, sols)
    else:
        q, sols, exact_in_float = _round_lcp(rows, q, sols)
        rhs = None
    wsols = tuple(WitnessSolution(exact_z=tuple(z),
                                  exact_w=tuple(m + qi for m, qi in
                                                zip(matvec(rows, z), q, strict=True)))
                  for z in sols)
    vector = tuple(u - v for u, v in zip(sols[0], sols[1], strict=True))
    return Witness(
        index_set=tuple(a), minor=minor, minimal=minimal, vector=vector,
        load=fractions_to_float(q), exact_load=tuple(q), solutions=wsols,
        load_is_exact=exact_in_float, degenerate=any(s.degenerate for s in wsols),
        contacts=view.names(a),
        rhs=None if rhs is None else fractions_to_float(rhs),
        exact_rhs=None if rhs is None else tuple(rhs))


def singular_witness(view) -> Witness:
    """A1 singular: B = A1 v+ = A1 v- has the solutions (x, y) = (v+, 0) and (v-, 0)."""
    A1 = fraction_rows(view.mapping.exact.A1.entries)
    v = null_vector(A1)
    xp = [max(t, Fraction(0)) for t in v]
    xm = [max(-t, Fraction(0)) for t in v]
    B = matvec(A1, xp)
    scales = _scales(B)
    s = next((c for c in scales if all(_float_exact(t * c) for t in B)), scales[0])
    B = [t * s for t in B]
    xp = [t * s for t in xp]
    xm = [t * s for t in xm]
    zero = tuple(Fraction(0) for _ in v)
    sols = (WitnessSolution(exact_z=zero, exact_w=tuple(xp)),
            WitnessSolution(exact_z=zero, exact_w=tuple(xm)))
    return Witness(
        index_set=(), minor=Fraction(0), minimal=True, vector=tuple(v), load=None,
        exact_load=None, solutions=sols, load_is_exact=all(_float_exact(t) for t in B),
        degenerate=any(s.degenerate for s in sols), contacts=view.names(()),
        rhs=fractions_to_float(B), exact_rhs=tuple(B))
