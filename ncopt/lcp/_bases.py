"""Complementary bases of a defining mapping and its exact data (for :mod:`ncopt.lcp.data`).

A basis swaps the roles of x and y on some pairs of (2.3); its LCP is
``u = Bs^-1 Ns v + Bs^-1 B``.  :class:`PivotedExact` is the exact side of such an LCP:
the exact ``Bs^-1 Ns`` on first use, and the system (2.3) itself, so that methods verify a
pattern on it without that inverse -- in floats with a rigorous bound when the floats are
the data, on ball enclosures (:data:`ncopt.lcp.arithmetic.BALL`) when the exact data are
not floats (a contact problem's exact reduction).
"""

from __future__ import annotations

import numpy as np

from ..errors import FloatRangeError, ProblemError

__all__ = ["GivenExact", "PivotedExact", "exact_pivoted", "nonsingular", "range_error",
           "row_scaled", "scaled_solve"]


def row_scaled(a: np.ndarray, *others: np.ndarray):
    """Rows of ``[a | others]`` scaled by powers of two to a largest entry in [1/2, 1):
    exact for subnormal rows and in the normal range, so singularity and the solutions
    of ``a x = b`` do not change; keeps the float work away from overflow and underflow."""
    full = np.hstack([a] + [o.reshape(a.shape[0], -1) for o in others])
    big = np.max(np.abs(full), axis=1)
    e = np.where(big > 0, -np.frexp(np.where(big > 0, big, 1.0))[1], 0)
    return tuple(np.ldexp(x.reshape(a.shape[0], -1), e[:, None]).reshape(x.shape)
                 for x in (a,) + others)


def scaled_solve(basic: np.ndarray, nonbasic: np.ndarray, B: np.ndarray):
    """``basic^-1 nonbasic`` and ``basic^-1 B`` in floats, with rows and the basic
    columns scaled by powers of two first (``x = D (R basic D)^-1 R b``)."""
    with np.errstate(all="ignore"):
        bs, ns, b = row_scaled(basic, nonbasic, B)
        cmax = np.max(np.abs(bs), axis=0)
        d = np.where(cmax > 0, -np.frexp(np.where(cmax > 0, cmax, 1.0))[1], 0)
        try:
            X = np.linalg.solve(np.ldexp(bs, d[None, :]), np.column_stack([ns, b]))
        except np.linalg.LinAlgError:
            X = np.full((basic.shape[0], basic.shape[1] + 1), np.nan)
        X = np.ldexp(X, d[:, None])
    return X[:, :-1], X[:, -1]


def nonsingular(a: np.ndarray) -> bool:
    """Exact nonsingularity test: float SVD (rows scaled by powers of two) when clearly
    conditioned, else fmpq det."""
    try:
        with np.errstate(all="ignore"):
            cond = np.linalg.cond(row_scaled(a)[0])
    except np.linalg.LinAlgError:
        cond = np.inf
    if np.isfinite(cond) and cond < 1e10:
        return True
    from .exact import ExactMatrix

    n = a.shape[0]
    return ExactMatrix(a).sub(range(n), range(n)).det() != 0


class GivenExact:
    """Exact data given as values (:meth:`DefiningMapping.exactly`)."""

    __slots__ = ("A1", "A2", "B")

    def __init__(self, A1, A2, B):
        from .exact import ExactMatrix, exact_vector

        for label, m in (("exact_A1", A1), ("exact_A2", A2)):
            if not isinstance(m, ExactMatrix):
                raise ProblemError(f"{label} must be an ncopt.lcp.exact.ExactMatrix, "
                                   f"got {type(m).__name__}")
        self.A1, self.A2, self.B = A1, A2, exact_vector(B)

    def mapping_data(self, numbers):
        return (numbers.array(self.A1.entries), numbers.array(self.A2.entries),
                numbers.array(self.B))

    def __reduce__(self):
        return GivenExact, (self.A1, self.A2, self.B)


class PivotedExact:
    """The exact data of :meth:`DefiningMapping.pivoted_lcp`, computed on first use.

    It remembers the mapping and the basis, so float methods can verify a pattern on
    the system (2.3) itself -- float data, exact -- without the exact ``A1^-1 A2``.
    """

    __slots__ = ("mapping", "swapped", "basis_sign")

    def __init__(self, mapping, swapped: tuple[int, ...]):
        self.mapping = mapping
        self.swapped = swapped
        self.basis_sign = None  # sign det Bs, once a method has proven it

    def __call__(self):
        return exact_pivoted(self.mapping, self.swapped)

    def exact_system(self):
        """:meth:`system` in its exact values: the floats when they are the data, else
        the exact data (object arrays of fmpq)."""
        if self.float_system:
            return self.system()
        from .arithmetic import EXACT

        return self.system(EXACT)

    def verify_on_balls(self, inside: np.ndarray):
        """A pattern of this basis decided on ball enclosures of the exact (2.3).

        The pattern's unknowns ``x = K^-1 B`` (``K`` the columns of Bs off the pattern
        ``inside``, of -Ns on it) proven strictly positive gives code 1, an entry proven
        negative -1 (K is proven nonsingular: no ray either), else 0 -- also when the
        index ``(-1)^|a| sign det K sign det Bs`` is not proven.  Returns ``(code, z, w,
        sign, floats_ok)`` like :func:`ncopt.solvers._kernels.verify_mapping`, with the
        floats of z and w, their correct rounding when ``floats_ok`` (both ends of every
        ball round to the same float).
        """
        from ..errors import UndecidedError
        from .arithmetic import BALL

        Bs, Ns, B = self.system(BALL)
        with BALL.context():  # arithmetic on balls rounds at the working precision
            K = np.where(inside[None, :], -Ns, Bs)
            try:
                x = BALL.solve(K, B[:, None])[:, 0]
            except ZeroDivisionError:  # not proven nonsingular
                return 0, None, None, 0, False
            if not all(v > 0 for v in x):
                return (-1 if any(v < 0 for v in x) else 0), None, None, 0, False
            try:
                sign = (-1) ** int(inside.sum()) * BALL.sign(BALL.determinant(K)) \
                    * BALL.sign(BALL.determinant(Bs))
            except UndecidedError:  # verified, but the index is unknown: decide exactly
                return 0, None, None, 0, False
            lo = np.array([float(v.lower()) for v in x])
            hi = np.array([float(v.upper()) for v in x])
        floats_ok = bool(np.array_equal(lo, hi) and np.isfinite(lo).all())
        return (1, np.where(inside, lo, 0.0) + 0.0, np.where(inside, 0.0, lo) + 0.0, sign,
                floats_ok)

    @property
    def float_system(self) -> bool:
        """The float :meth:`system` is the exact system (the mapping's floats are its data);
        else verify on ``system(BALL)`` or ``system(EXACT)``."""
        return self.mapping.exact_in_floats

    def system(self, numbers=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Bs, Ns, B)``: ``Bs u - Ns v = B`` in the pivoted basis -- floats (default;
        the exact system when :attr:`float_system`), or the mapping's data in a number
        type of :mod:`ncopt.lcp.arithmetic`."""
        dm = self.mapping
        s = np.zeros(dm.k, dtype=bool)
        s[list(self.swapped)] = True
        if numbers is None:
            return (np.ascontiguousarray(np.where(s, -dm.A2, dm.A1)),
                    np.ascontiguousarray(np.where(s, -dm.A1, dm.A2)),
                    np.ascontiguousarray(dm.B))
        A1, A2, B = dm.data(numbers)
        with numbers.context():  # a ball's negation rounds at the working precision
            return np.where(s[None, :], -A2, A1), np.where(s[None, :], -A1, A2), B


def exact_pivoted(dm, swapped: tuple[int, ...]):
    """Exact ``(Bs^-1 Ns, Bs^-1 B)`` for :meth:`DefiningMapping.pivoted_lcp`.

    One exact solve ``Bs^-1 [Ns | B]`` (:meth:`ncopt.lcp.arithmetic.Numbers.solve`, a
    fraction-free elimination), none when Bs is the identity (every pair unilateral and
    not swapped: then the LCP is the mapping itself).  ZeroDivisionError when Bs is
    singular.
    """
    from .arithmetic import EXACT
    from .exact import ExactMatrix

    k = dm.k
    ex = dm.exact
    e1 = np.array(ex.A1.entries, dtype=object).reshape(k, k)
    e2 = np.array(ex.A2.entries, dtype=object).reshape(k, k)
    sw = list(swapped)
    basic, nonbasic = e1.copy(), e2.copy()
    basic[:, sw], nonbasic[:, sw] = -e2[:, sw], -e1[:, sw]
    B = np.array(ex.B, dtype=object).reshape(k)
    if not np.array_equal(basic, np.eye(k, dtype=int)):
        X = EXACT.solve(basic, np.column_stack([nonbasic, B]))
        nonbasic, B = X[:, :k], X[:, k]
    return ExactMatrix(nonbasic), list(B)


def range_error(M, q, em, eq, form: str, swapped) -> FloatRangeError:
    """The :class:`FloatRangeError` naming the first entry of the LCP form ``(M, q)``
    (roundings of the exact ``em``, ``eq``, one of them not finite) that is beyond the
    float range, and why it cannot be answered in floats."""
    from .exact import binary_exponent

    pivoted = bool(len(swapped))
    bad = np.argwhere(~np.isfinite(M))
    if len(bad):
        i, j = (int(v) for v in bad[0])
        name = "Bs^-1 Ns" if pivoted else "A* = A1^-1 A2"
        e = binary_exponent(em.entries[i][j])
        return FloatRangeError(
            f"{name} (the matrix of the LCP form {form}) has entry ({i}, {j}) of about "
            f"2^{e}, beyond the float range (about 2^1024): an LCP needs float data; "
            + ("rescale the columns of A1 and A2 by powers of two (every sign is kept)"
               if pivoted else f"multiply A2 by 2^-{e - 1000} or less (y scales by the "
               "inverse power of two, x is unchanged, every principal minor keeps its "
               "sign)"), part="matrix")
    i = int(np.flatnonzero(~np.isfinite(q))[0])
    e = binary_exponent(eq[i])
    name = "Bs^-1 B" if pivoted else "B* = A1^-1 B"
    return FloatRangeError(
        f"{name} (the load of the LCP form {form}) has entry {i} of about 2^{e}, beyond "
        "the float range (about 2^1024), so solve cannot pose the LCP (it needs float "
        f"data, and solutions may reach that size); multiply B by 2^-{e - 1000} or less "
        "(every solution scales by the same power of two, exactly).  certify, classify "
        "and adversarial_loads do not depend on B and answer as it is", part="load")
