"""Exact rationals and rigorous balls: the numbers of ncopt's rigorous evaluation.

A value is either **exact**, a ``flint.fmpq`` (every float is one: its exact binary
value), or a **ball**, a ``flint.arb`` (midpoint and radius) that provably contains the
true real value.  A ball of radius 0 is exact and is always turned back into an fmpq,
so :func:`is_exact` is a type test.  Here: conversions, decisions of signs on both kinds
(an undecided sign raises :class:`~ncopt.errors.UndecidedError`), float views (nearest
floats and radii that enclose), linear algebra generic over the two kinds, and
:func:`refine`, which reruns a ball computation at rising precision until it is
accurate.

Linear algebra: a product of exact entries is exact; a solve with an exact matrix is
exact (``fmpq_mat.solve``, or the exact inverse times the ball columns, so exact columns
stay exact); a solve with a ball matrix is Arb's certified ``arb_mat.solve``, and a
ball matrix that cannot be proven nonsingular at the working precision raises
UndecidedError.  :mod:`ncopt.mechanics.rigorous` evaluates CasADi graphs into these
numbers.

References
----------
F. Johansson, "Arb: efficient arbitrary-precision midpoint-radius interval arithmetic",
IEEE Trans. Computers 66 (2017).
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Callable
from fractions import Fraction

import numpy as np

from ..errors import EvaluationError, ProblemError, UndecidedError

__all__ = ["show", "working_precision", "exact_of_ball", "exact_value", "is_exact",
           "all_exact", "decide_sign", "midpoints", "radii", "as_values", "normalize",
           "matmul", "solve", "refine", "START_PREC", "MAX_PREC", "ACCURACY"]

#: The first working precision (bits) and the default highest one.
START_PREC = 64
MAX_PREC = 1024
#: Default relative accuracy (bits) asked of every non-exact entry: that of a double.
ACCURACY = 53


def show(x, digits: int = 8) -> str:
    """A short text for an exact value or a ball (error messages)."""
    if hasattr(x, "rad"):
        return x.str(digits, radius=True)
    from .exact import to_float

    text = str(x)
    return text if len(text) <= 40 else f"{text[:18]}...{text[-18:]} (~{to_float(x):.8g})"


@contextlib.contextmanager
def working_precision(prec: int):
    """Set python-flint's working precision (bits) for ``arb`` inside the block."""
    import flint

    old = flint.ctx.prec
    flint.ctx.prec = int(prec)
    try:
        yield
    finally:
        flint.ctx.prec = old


@functools.cache
def _types():
    from flint import arb, fmpq

    return fmpq, arb


def exact_of_ball(x):
    """The fmpq value of a ball of radius 0 (its midpoint, a dyadic rational)."""
    fmpq = _types()[0]
    m, e = x.man_exp()
    m, e = int(m), int(e)
    return fmpq(m << e) if e >= 0 else fmpq(m, 1 << -e)


def exact_value(x, what: str = "value"):
    """An input as an exact fmpq (or as a ball when it is an ``arb`` of nonzero radius).

    Floats (numpy floats too) are their exact binary value; ints, Fractions and fmpq
    are exact; an arb of radius 0 is its exact midpoint.  NaN, infinities and anything
    else raise ProblemError naming ``what``.
    """
    fmpq, arb = _types()
    if type(x) is fmpq:
        return x
    if isinstance(x, bool | np.bool_):
        raise ProblemError(f"{what} must be a number, got the boolean {x!r}")
    if isinstance(x, int | np.integer):
        return fmpq(int(x))
    if isinstance(x, Fraction):
        return fmpq(x.numerator, x.denominator)
    if isinstance(x, float | np.floating):
        if not math.isfinite(x):
            raise ProblemError(f"{what} must be finite, got {x!r}")
        return fmpq(*float(x).as_integer_ratio())
    if type(x) is arb:
        if not x.is_finite():
            raise ProblemError(f"{what} must be a finite ball, got {show(x)}")
        return exact_of_ball(x) if x.is_exact() else x
    raise ProblemError(f"{what} must be a real number (float, int, Fraction, fmpq or arb), "
                       f"got {type(x).__name__}")


def is_exact(x) -> bool:
    """Is this value (as returned here) exact, an fmpq rather than a ball?"""
    return not hasattr(x, "rad")


def decide_sign(x, what: str = "value") -> int:
    """-1, 0 or 1: the sign of an exact value or of a ball that excludes zero.

    Raises UndecidedError for a ball that contains zero (its sign is not decided).
    """
    if is_exact(x):
        return (x > 0) - (x < 0)
    if x > 0:
        return 1
    if x < 0:
        return -1
    import flint

    raise UndecidedError(f"the sign of {what} = {show(x)} is not decided at {flint.ctx.prec} "
                         "bits (the ball contains zero)", operation="sign", values=(x,),
                         precision=flint.ctx.prec)


def all_exact(values) -> bool:
    """Are all entries of a value, an array or a sequence of arrays exact?"""
    if isinstance(values, np.ndarray):
        return all(is_exact(v) for v in values.flat)
    if isinstance(values, list | tuple):
        return all(all_exact(v) for v in values)
    return is_exact(values)


def _float_interval(x) -> tuple[float, float]:
    """(m, r): the nearest float m and a float r with the value in [m - r, m + r]."""
    from flint import fmpq

    from .exact import to_float

    if is_exact(x):
        m = to_float(x)
        if not math.isfinite(m):
            return m, math.inf
        rad = abs(x - fmpq(*m.as_integer_ratio()))
    else:
        mid = exact_of_ball(x.mid())
        m = to_float(mid)
        if not math.isfinite(m):
            return m, math.inf
        rad = exact_of_ball(x.rad()) + abs(mid - fmpq(*m.as_integer_ratio()))
    r = to_float(rad)
    if math.isfinite(r) and fmpq(*r.as_integer_ratio()) < rad:
        r = math.nextafter(r, math.inf)  # round the radius up, never down
    return m, r


def midpoints(values) -> np.ndarray:
    """The nearest floats of the entries of an array (exact values or balls' midpoints)."""
    a = np.asarray(values, dtype=object)
    return np.array([_float_interval(v)[0] for v in a.flat], dtype=float).reshape(a.shape)


def radii(values) -> np.ndarray:
    """Float radii r with every entry in ``[m - r, m + r]``, m = :func:`midpoints`.

    The radius covers the ball's radius and the rounding of its midpoint to a float,
    rounded up: 0 for an exact value that is a float, a half-ulp at most for any other
    exact value.
    """
    a = np.asarray(values, dtype=object)
    return np.array([_float_interval(v)[1] for v in a.flat], dtype=float).reshape(a.shape)


# -- linear algebra -------------------------------------------------------------------------
def as_values(a, what: str = "array", ndim: int | None = None) -> np.ndarray:
    """An array of exact values and balls (floats taken exactly), as an object ndarray."""
    arr = np.array(a, dtype=object)
    if ndim is not None:
        if ndim == 1 and arr.ndim == 2 and 1 in arr.shape:
            arr = arr.reshape(-1)
        if arr.ndim != ndim:
            raise ProblemError(f"{what} must be {ndim}-dimensional, got shape {arr.shape}")
    out = np.empty(arr.shape, dtype=object)
    for idx, v in np.ndenumerate(arr):
        out[idx] = exact_value(v, f"{what} entry {idx}")
    return out


def normalize(a: np.ndarray) -> np.ndarray:
    """Exact balls back to fmpq, ints (numpy's empty sums) to fmpq."""
    from flint import fmpq

    out = np.empty(a.shape, dtype=object)
    for idx, v in np.ndenumerate(a):
        if is_exact(v):
            out[idx] = v if type(v) is fmpq else fmpq(v)
        else:
            out[idx] = exact_of_ball(v) if v.is_exact() else v
    return out


def matmul(A, B) -> np.ndarray:
    """``A @ B`` for 2-D arrays of exact values and balls (exact where all terms are)."""
    A, B = np.asarray(A, dtype=object), np.asarray(B, dtype=object)
    if A.ndim != 2 or B.ndim != 2 or A.shape[1] != B.shape[0]:
        raise ProblemError(f"matmul needs an (m, n) and an (n, p) array, got {A.shape} and "
                           f"{B.shape}")
    from flint import fmpq, fmpq_mat

    (m, n), p = A.shape, B.shape[1]
    if n == 0 or m == 0 or p == 0:
        return np.full((m, p), fmpq(0), dtype=object)
    if all_exact(A) and all_exact(B):  # flint's product (common denominators): fast
        X = fmpq_mat(m, n, [fmpq(v) for v in A.flat]) * fmpq_mat(n, p, [fmpq(v) for v in B.flat])
        return np.array(X.entries(), dtype=object).reshape(m, p)
    return normalize(A @ B)


def solve(A, B) -> np.ndarray:
    """``X`` with ``A X = B``: exact for exact A and B, else an enclosure.

    Parameters
    ----------
    A : (n, n) array of exact values and balls
    B : (n, m) array

    Raises
    ------
    EvaluationError
        An exact A is singular.
    UndecidedError
        A ball matrix A is not proven nonsingular at the working precision.
    """
    from flint import arb_mat, fmpq, fmpq_mat

    A, B = np.asarray(A, dtype=object), np.asarray(B, dtype=object)
    n = A.shape[0]
    if A.ndim != 2 or A.shape != (n, n) or B.ndim != 2 or B.shape[0] != n:
        raise ProblemError(f"solve needs an (n, n) and an (n, m) array, got {A.shape} and "
                           f"{B.shape}")
    if n == 0 or B.shape[1] == 0:
        return np.full((n, B.shape[1]), fmpq(0), dtype=object)
    if all_exact(A):
        Aq = fmpq_mat(n, n, [fmpq(v) for v in A.flat])
        try:
            if all_exact(B):
                # Dixon's p-adic lifting: 1.5-2x faster than fraction-free LU from n ~ 10
                X = Aq.solve(fmpq_mat(n, B.shape[1], [fmpq(v) for v in B.flat]),
                             algorithm="dixon" if n >= 8 else None)
                return np.array(X.tolist(), dtype=object).reshape(n, B.shape[1])
            inv = np.array(Aq.inv().tolist(), dtype=object).reshape(n, n)
        except ZeroDivisionError:
            raise EvaluationError(f"the exact {n} x {n} matrix is singular", operation="solve",
                                  values=tuple(A.flat)) from None
        return matmul(inv, B)  # the exact inverse keeps the exact columns of B exact
    import flint

    try:
        X = arb_mat(A.tolist()).solve(arb_mat(B.tolist()))
    except ZeroDivisionError:
        raise UndecidedError(f"the {n} x {n} ball matrix is not proven nonsingular at "
                             f"{flint.ctx.prec} bits", operation="solve", values=tuple(A.flat),
                             precision=flint.ctx.prec) from None
    return normalize(np.array(X.tolist(), dtype=object).reshape(n, B.shape[1]))


# -- raising the precision ----------------------------------------------------------------
def _radius(x):
    return x.rad()  # a ball too (an upper bound's exact value, huge exponents allowed)


def refine(compute: Callable, *, accuracy: int = ACCURACY, prec: int = START_PREC,
           max_prec: int = MAX_PREC, stable_zeros: bool = True):
    """Run ``compute(p)`` at p = prec, 2 prec, 4 prec, ... <= max_prec until it is accurate.

    Parameters
    ----------
    compute : callable
        ``compute(p) -> (arrays, payload)``: a tuple of object arrays of exact values
        and balls computed at working precision p, and anything else to hand back.
        It may raise UndecidedError (retried at the next precision).
    accuracy : int
        Relative accuracy, in bits, that every non-exact entry must reach: radius
        <= 2**-accuracy * |midpoint| (``arb.rel_accuracy_bits() >= accuracy``).
    prec, max_prec : int
        First and highest working precision, in bits.
    stable_zeros : bool
        Stop early when every entry that lacks the accuracy is a ball that has contained
        zero at three successive precisions, shrinking each time by at least
        2**(gain / 2) for a gain of ``gain`` bits: almost surely a zero that the
        graph does not show (or a value below its radius).  False: go on to max_prec.

    Returns
    -------
    arrays, payload, precisions
        Those of the last pass, and every precision tried.

    Raises
    ------
    UndecidedError
        ``compute`` still raises it at ``max_prec``.
    """
    if not (isinstance(prec, int) and isinstance(max_prec, int) and 2 <= prec <= max_prec):
        raise ProblemError(f"prec and max_prec must be integers with 2 <= prec <= max_prec, "
                           f"got {prec!r} and {max_prec!r}")
    if not isinstance(accuracy, int) or accuracy < 1:
        raise ProblemError(f"accuracy must be a positive number of bits, got {accuracy!r}")
    p, tried = prec, []
    runs: dict = {}
    last: dict = {}
    while True:
        tried.append(p)
        try:
            arrays, payload = compute(p)
        except UndecidedError as exc:
            if p >= max_prec:
                raise UndecidedError(f"{exc} -- and at every precision from {prec} to "
                                     f"{max_prec} bits", operation=exc.operation,
                                     values=exc.values, precision=p) from exc
            p = min(2 * p, max_prec)
            continue
        missing = {(i, idx): x for i, arr in enumerate(arrays) for idx, x in np.ndenumerate(arr)
                   if not is_exact(x) and x.rel_accuracy_bits() < accuracy}
        if not missing or p >= max_prec:
            return arrays, payload, tuple(tried)
        if stable_zeros:
            now = {}
            for key, x in missing.items():
                if not x.contains(0):
                    now[key] = -1
                elif key in last and bool(_radius(x) * 2 ** ((p - tried[-2]) // 2)
                                          <= last[key]):
                    now[key] = runs.get(key, 0) + 1
                else:
                    now[key] = 0
            if all(v >= 2 for v in now.values()):
                return arrays, payload, tuple(tried)
            runs, last = now, {key: _radius(x) for key, x in missing.items()}
        p = min(2 * p, max_prec)
