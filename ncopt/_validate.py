"""Input checks in one place (the way scipy's ``_milp_iv`` does it).

Every function takes the argument's *name* so that the message says which argument
is wrong and why.  Arrays that pass are returned as new, read-only float64 arrays,
so frozen data stays frozen.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable

import numpy as np

from .errors import ProblemError

__all__ = [
    "real_matrix",
    "real_vector",
    "square_matrix",
    "finite_scalar",
    "readonly",
]


def readonly(a: np.ndarray) -> np.ndarray:
    """Return ``a`` marked read-only (a view; the caller owns a fresh copy)."""
    a.flags.writeable = False
    return a


def _as_float_array(name: str, value, error: type[Exception]) -> np.ndarray:
    if isinstance(value, str | bytes):
        raise error(f"{name} must be numeric, got a string {value!r}")
    if _has_complex(value):
        raise error(f"{name} must be real, got complex entries")
    try:
        a = np.array(value, dtype=np.float64, copy=True)
    except (TypeError, ValueError) as exc:
        raise error(f"{name} must be an array of real numbers ({exc})") from None
    return a


def _has_complex(value) -> bool:
    if isinstance(value, complex | np.complexfloating):
        return True
    if isinstance(value, list | tuple):
        return any(_has_complex(v) for v in value)
    return isinstance(value, np.ndarray) and np.iscomplexobj(value)


def _check_finite(name: str, a: np.ndarray, error: type[Exception]) -> None:
    bad = ~np.isfinite(a)
    if bad.any():
        where = tuple(int(i) for i in np.argwhere(bad)[0])
        what = "a NaN" if np.isnan(a[where]) else "an infinite"
        raise error(f"{name} has {what} entry at index {where if a.ndim > 1 else where[0]}")


def real_matrix(
    name: str, value, shape: tuple[int | None, int | None] = (None, None), *,
    error: type[Exception] = ProblemError,
) -> np.ndarray:
    """A finite real 2-D array, optionally of a given shape (None: any length)."""
    a = _as_float_array(name, value, error)
    if a.ndim != 2:
        raise error(f"{name} must be a 2-D matrix, got an array with {a.ndim} dimension(s)")
    for axis, want in enumerate(shape):
        if want is not None and a.shape[axis] != want:
            raise error(f"{name} must have shape {_fmt_shape(shape)}, got {a.shape}")
    _check_finite(name, a, error)
    return readonly(a)


def square_matrix(name: str, value, n: int | None = None, *,
                  error: type[Exception] = ProblemError) -> np.ndarray:
    """A finite real square matrix, n x n when n is given; at least 1 x 1."""
    a = real_matrix(name, value, (n, n), error=error)
    if a.shape[0] != a.shape[1]:
        raise error(f"{name} must be square, got shape {a.shape}")
    if a.shape[0] == 0:
        raise error(f"{name} must have at least one row, got shape {a.shape}")
    return a


def real_vector(name: str, value, n: int | None = None, *,
                error: type[Exception] = ProblemError) -> np.ndarray:
    """A finite real 1-D array (a column or row matrix is accepted and flattened)."""
    a = _as_float_array(name, value, error)
    if a.ndim == 2 and 1 in a.shape:
        a = a.reshape(-1)
    if a.ndim != 1:
        raise error(f"{name} must be a vector, got an array of shape {a.shape}")
    if n is not None and a.shape[0] != n:
        raise error(f"{name} must have {n} entries, got {a.shape[0]}")
    _check_finite(name, a, error)
    return readonly(a)


def finite_scalar(name: str, value, *, error: type[Exception] = ProblemError,
                  check: Callable[[float], bool] | None = None, requirement: str = "") -> float:
    """A finite real number; ``check`` (with its ``requirement`` text) adds a condition."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real | np.floating | np.integer):
        if isinstance(value, str):
            try:
                value = float(value)
            except ValueError:
                raise error(f"{name} must be a real number, got {value!r}") from None
        else:
            raise error(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise error(f"{name} must be finite, got {x}")
    if check is not None and not check(x):
        raise error(f"{name} must be {requirement}, got {x}")
    return x


def _fmt_shape(shape: tuple[int | None, int | None]) -> str:
    return "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
