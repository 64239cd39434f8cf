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

from ..errors import OptionError, ProblemError

__all__ = [
    "time_limit",
    "integer",
    "choice",
    "flag",
    "bounded_number",
    "affordable",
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
            text = value
            try:
                value = float(text)
            except ValueError:
                raise error(f"{name} must be a real number, got {text!r}") from None
            if value == 0 and _nonzero_decimal(text):
                # float('1e-400') is 0.0: the number typed is not the one that would be used
                raise error(f"{name} is below the float range (its float is 0), got {text!r}")
        else:
            raise error(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    try:
        x = float(value)
    except OverflowError:  # an int or Fraction beyond the float range
        raise error(f"{name} must be finite (within the float range), got a number of "
                    f"about 10^{len(str(abs(int(value)))) - 1}") from None
    if not math.isfinite(x):
        raise error(f"{name} must be finite, got {x}")
    if check is not None and not check(x):
        raise error(f"{name} must be {requirement}, got {x}")
    return x


def _nonzero_decimal(text: str) -> bool:
    """Whether ``text`` is a decimal (or ``p/q``) literal of a nonzero number."""
    from fractions import Fraction

    try:
        return Fraction(text.strip().replace("_", "")) != 0
    except (ValueError, ZeroDivisionError):
        return False


def _fmt_shape(shape: tuple[int | None, int | None]) -> str:
    return "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"


# -- options shared by every method and command ----------------------------------------
# One validator per kind of option, so that ``time_limit`` (say) means the same thing
# and fails with the same message everywhere: in solve, certify, classify,
# adversarial_loads, sweep, bench and on the command line.  They raise OptionError (a
# bad way of asking) by default; the checks of data above raise ProblemError.

def _is_number(value) -> bool:
    return (not isinstance(value, bool)
            and isinstance(value, numbers.Real | np.floating | np.integer))


def time_limit(value, name: str = "time_limit", *, error: type[Exception] = OptionError):
    """None (no limit) or a finite number of seconds >= 0, as a float.

    ``True``, strings, NaN, infinities and negative values are refused: a limit that
    cannot be met or silently means "none" is a mistake worth reporting.  Zero stops
    at the first check (a partial result with ``Status.LIMIT_REACHED``).
    """
    if value is None:
        return None
    if not _is_number(value):
        raise error(f"{name} must be a number of seconds or None, "
                    f"got {type(value).__name__} {value!r}")
    x = float(value)
    if not math.isfinite(x) or x < 0:
        raise error(f"{name} must be a finite number of seconds >= 0, got {value!r}")
    return x


def integer(name: str, value, *, minimum: int | None = None, maximum: int | None = None,
            error: type[Exception] = OptionError) -> int:
    """An int (numpy integers too; bools and floats are refused) within the bounds."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral | np.integer):
        raise error(f"{name} must be an integer, got {type(value).__name__} {value!r}")
    v = int(value)
    if minimum is not None and v < minimum:
        raise error(f"{name} must be at least {minimum}, got {v}")
    if maximum is not None and v > maximum:
        raise error(f"{name} must be at most {maximum}, got {v}")
    return v


def choice(name: str, value, options, *, error: type[Exception] = OptionError):
    """One of ``options`` (compared with ==; strings only match strings)."""
    if not isinstance(value, str | type(None) | bool | int) or value not in tuple(options):
        raise error(f"{name} must be one of {', '.join(map(repr, options))}, got {value!r}")
    return value


def flag(name: str, value, *, error: type[Exception] = OptionError) -> bool:
    """A bool (numpy bools too); 0/1 and strings are refused."""
    if not isinstance(value, bool | np.bool_):
        raise error(f"{name} must be True or False, got {type(value).__name__} {value!r}")
    return bool(value)


def bounded_number(name: str, value, low: float, high: float, *,
                   error: type[Exception] = OptionError) -> float:
    """A finite number in ``[low, high]`` (tolerances and the like)."""
    if not _is_number(value) or not math.isfinite(float(value)) \
            or not low <= float(value) <= high:
        raise error(f"{name} must be a number in [{low:g}, {high:g}], got {value!r}")
    return float(value)


def physical_memory() -> int:
    """Bytes of physical memory (a conservative 4 GiB when the system will not say)."""
    import os

    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return 4 << 30


def affordable(what: str, nbytes: float, *, hint: str = "",
               error: type[Exception] = ProblemError) -> None:
    """Refuse, before allocating, work whose memory estimate exceeds half of RAM."""
    limit = physical_memory() // 2
    if not nbytes <= limit:
        more = f"; {hint}" if hint else ""
        raise error(f"{what} would need about {_fmt_bytes(nbytes)}, more than half of this "
                    f"machine's memory ({_fmt_bytes(limit)}){more}")


def _fmt_bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}"
        n /= 1024
    return f"{n:.3g} PiB"  # pragma: no cover
