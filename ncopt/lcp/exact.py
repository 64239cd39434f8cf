"""Exact rational arithmetic for the decisions a float could get wrong.

A float is a rational number, so a float matrix *is* an exact rational matrix; this
module turns it into one (python-flint ``fmpq_mat``) and decides signs, ranks and
solutions of principal subsystems exactly.  It is used only where floating point
cannot be trusted: near-singular bases, components of a basic solution within
rounding distance of zero, and certificate checks.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

__all__ = [
    "fmpq_of",
    "ExactMatrix",
    "to_fraction",
    "to_float",
    "fractions_to_float",
    "out_of_float_range",
    "exact_vector",
    "exact_w",
    "complementary_solution",
]


def fmpq_of(x):
    """The exact rational value of a float, int, Fraction or fmpq."""
    import flint

    if isinstance(x, float):  # the common case (numpy float64 too): already in lowest terms
        return flint.fmpq(*x.as_integer_ratio())
    if isinstance(x, flint.fmpq):
        return x
    if isinstance(x, Fraction):
        return flint.fmpq(x.numerator, x.denominator)
    if isinstance(x, int | np.integer):
        return flint.fmpq(int(x))
    return flint.fmpq(*float(x).as_integer_ratio())


def to_fraction(x) -> Fraction:
    """fmpq (or anything :func:`fmpq_of` accepts) as a :class:`fractions.Fraction`."""
    if isinstance(x, Fraction):
        return x
    if isinstance(x, float):
        return Fraction(*x.as_integer_ratio())
    v = fmpq_of(x)
    return Fraction(int(v.p), int(v.q))


def to_float(x) -> float:
    """The float nearest to an exact rational (fmpq, Fraction or int), never raising.

    Python's int / int true division rounds correctly (subnormals included); a value
    beyond the float range becomes ``+-inf`` instead of an OverflowError, a nonzero
    value below the smallest subnormal becomes 0.
    """
    if isinstance(x, float):
        return x
    if isinstance(x, Fraction):
        p, q = x.numerator, x.denominator
    elif isinstance(x, int | np.integer):
        p, q = int(x), 1
    else:  # fmpq
        p, q = int(x.p), int(x.q)
    try:
        return p / q
    except OverflowError:
        return math.inf if p > 0 else -math.inf


def fractions_to_float(values) -> np.ndarray:
    """Round exact rationals to the nearest floats (``+-inf`` beyond the float range)."""
    return np.array([to_float(v) for v in values], dtype=np.float64)


def out_of_float_range(values) -> bool:
    """Does some exact value round to an infinity, or (nonzero) to zero?"""
    for v in values:
        f = to_float(v)
        if math.isinf(f) or (f == 0 and v != 0):
            return True
    return False


class ExactMatrix:
    """The exact rational value of a real matrix, with exact principal-subsystem work.

    Parameters
    ----------
    a : array_like of float, or nested lists of rationals
        Read entry by entry with :func:`fmpq_of`; no rounding happens.
    """

    __slots__ = ("entries", "shape")

    def __init__(self, a):
        import flint

        fmpq = flint.fmpq
        rows = a.tolist() if isinstance(a, np.ndarray) else [list(r) for r in a]
        self.entries = [[v if type(v) is fmpq else fmpq_of(v) for v in row] for row in rows]
        self.shape = (len(self.entries), len(self.entries[0]) if self.entries else 0)

    @classmethod
    def from_fmpq_mat(cls, m) -> ExactMatrix:
        """Wrap a flint fmpq_mat without copying through floats."""
        self = cls.__new__(cls)
        self.entries = [[m[i, j] for j in range(m.ncols())] for i in range(m.nrows())]
        self.shape = (m.nrows(), m.ncols())
        return self

    def sub(self, rows, cols):
        """The submatrix ``a[rows][:, cols]`` as an fmpq_mat."""
        import flint

        rows, cols = list(rows), list(cols)
        e = self.entries
        return flint.fmpq_mat(len(rows), len(cols), [e[i][j] for i in rows for j in cols])

    def column(self, j: int, rows=None):
        import flint

        rows = range(self.shape[0]) if rows is None else list(rows)
        return flint.fmpq_mat(len(rows), 1, [self.entries[i][j] for i in rows])

    def minor(self, index_set) -> object:
        """Exact principal minor det a[index_set, index_set] (1 for the empty set)."""
        import flint

        idx = list(index_set)
        if not idx:
            return flint.fmpq(1)
        return self.sub(idx, idx).det()


def exact_vector(v):
    """A 1-D array of floats (or rationals) as a list of fmpq."""
    return [fmpq_of(x) for x in (v.tolist() if isinstance(v, np.ndarray) else v)]


def complementary_solution(m: ExactMatrix, q: list, support) -> tuple[list, list] | None:
    """Exact basic solution of ``w = M z + q`` with z supported on ``support``.

    Returns ``(z, w)`` as lists of fmpq when ``M[support, support]`` is nonsingular
    (signs are *not* checked), or None when that principal submatrix is singular.
    """
    import flint

    k = m.shape[0]
    a = sorted(support)
    z = [flint.fmpq(0)] * k
    if a:
        maa = m.sub(a, a)
        if maa.det() == 0:
            return None
        rhs = flint.fmpq_mat(len(a), 1, [-q[i] for i in a])
        za = maa.solve(rhs)
        for t, i in enumerate(a):
            z[i] = za[t, 0]
    return z, exact_w(m, q, z, a)


def exact_w(m: ExactMatrix, q: list, z, support=None) -> list:
    """The exact ``w = M z + q`` (fmpq list) of exact z (any rationals), summing over
    ``support`` (default: the nonzero entries of z)."""
    zq = [fmpq_of(v) for v in z]
    cols = [j for j, v in enumerate(zq) if v != 0] if support is None else list(support)
    e = m.entries
    w = []
    for i in range(len(q)):
        s = fmpq_of(q[i])
        for j in cols:
            s += e[i][j] * zq[j]
        w.append(s)
    return w


# ---------------------------------------------------------------------------------------
# Rational helpers on nested lists (appended for ncopt.certify, shared by any module;
# kept as one block so that edits above it merge trivially)
# ---------------------------------------------------------------------------------------
def fraction_rows(a) -> list[list[Fraction]]:
    """A float matrix (or nested lists of rationals) as rows of exact Fractions."""
    rows = a.tolist() if isinstance(a, np.ndarray) else a
    return [[v if isinstance(v, Fraction) else to_fraction(v) for v in row] for row in rows]


def fmpq_matrix(rows):
    """Rows of rationals (Fraction, int, float, fmpq) as a flint ``fmpq_mat``."""
    import flint

    rows = [list(r) for r in rows]
    n = len(rows)
    m = len(rows[0]) if n else 0
    return flint.fmpq_mat(n, m, [fmpq_of(v) for r in rows for v in r])


def binary_exponent(v) -> int:
    """``floor(log2 |v|)`` of a non-zero rational, exactly (at any magnitude)."""
    f = v if isinstance(v, Fraction) else to_fraction(v)
    p, q = abs(f.numerator), f.denominator
    e = p.bit_length() - q.bit_length()
    # 2^e <= p/q < 2^(e+2) here; one comparison settles it
    return e if (p >= q << e if e >= 0 else p << -e >= q) else e - 1


def integer_matrix(rows) -> np.ndarray:
    """A positive multiple of a rational matrix with integer entries (object array);
    positive scaling keeps the sign of every minor."""
    fr = fraction_rows(rows)
    lcm = 1
    for row in fr:
        for v in row:
            lcm = lcm * v.denominator // math.gcd(lcm, v.denominator)
    out = np.empty((len(fr), len(fr[0]) if fr else 0), dtype=object)
    for i, row in enumerate(fr):
        for j, v in enumerate(row):
            out[i, j] = v.numerator * (lcm // v.denominator)
    return out


def leading_minors_positive(A: np.ndarray, check=None) -> bool:
    """All leading principal minors of an integer (object) matrix positive, exactly.

    Fraction-free Bareiss elimination: its pivots *are* the leading minors, so no
    pivoting is needed and every division is exact.  ``check`` (e.g. a
    :class:`~ncopt._common.deadline.Deadline`'s ``check``) is called once per step.
    """
    A = A.copy()
    n = A.shape[0]
    prev = 1
    for j in range(n):
        if check is not None:
            check()
        p = A[j, j]
        if not p > 0:
            return False
        if j + 1 < n:
            A[j + 1:, j + 1:] = (p * A[j + 1:, j + 1:]
                                 - np.outer(A[j + 1:, j], A[j, j + 1:])) // prev
        prev = p
    return True


def principal_minor(rows, index_set) -> Fraction:
    """Exact ``det rows[a, a]`` of rows of rationals (1 for the empty set)."""
    a = list(index_set)
    if not a:
        return Fraction(1)
    return to_fraction(fmpq_matrix([[rows[i][j] for j in a] for i in a]).det())


def matvec(rows, x) -> list[Fraction]:
    """Exact ``rows @ x`` (skipping the zeros of x)."""
    nz = [j for j, v in enumerate(x) if v != 0]
    return [sum((rows[i][j] * x[j] for j in nz), Fraction(0)) for i in range(len(rows))]


def primitive(x) -> list[Fraction]:
    """A non-zero rational vector scaled to coprime integers, first non-zero entry > 0."""
    den = 1
    for v in x:
        den = den * v.denominator // math.gcd(den, v.denominator)
    ints = [int(v * den) for v in x]
    g = 0
    for v in ints:
        g = math.gcd(g, v)
    g = g or 1
    first = next((v for v in ints if v != 0), 1)
    s = 1 if first > 0 else -1
    return [Fraction(s * v // g) for v in ints]


def null_vector(rows) -> list[Fraction]:
    """A non-zero exact null vector of a singular square rational matrix (primitive)."""
    n = len(rows)
    r, rank = fmpq_matrix(rows).rref()
    if rank == n:
        raise ArithmeticError("matrix is not singular")
    pivots = []
    row = 0
    for col in range(n):
        if row < rank and r[row, col] != 0:
            pivots.append(col)
            row += 1
    free = next(c for c in range(n) if c not in pivots)
    x = [Fraction(0)] * n
    x[free] = Fraction(1)
    for t, col in enumerate(pivots):
        x[col] = -to_fraction(r[t, free])
    return primitive(x)


# -- appended by helper C2 (cones, classify, adversary) ------------------------------------
def rounded_or_none(v) -> float | None:
    """The nearest float of an exact rational, or None beyond the float range.

    For strict JSON (:mod:`ncopt._common.strict_json`): the exact value goes in an ``exact_*`` field
    beside it, so nothing is lost when the float is ``null``.
    """
    try:
        x = float(v if isinstance(v, Fraction) else to_fraction(v))
    except OverflowError:
        return None
    return x if np.isfinite(x) else None


def rounded_vector(values) -> list | None:
    """:func:`rounded_or_none` entry by entry (None for None)."""
    return None if values is None else [rounded_or_none(v) for v in values]
