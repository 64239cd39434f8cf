"""Exceptions raised by ncopt.

Errors are for bad input and broken solvers; "no solution" is a result, never an
exception.  Every message names the argument (or file, or parameter) that is wrong
and says why.
"""

from __future__ import annotations

__all__ = ["NcoptError", "OptionError", "ProblemError", "FloatRangeError", "SceneError",
           "SolverNotFoundError", "SolverError", "EvaluationError", "UndecidedError",
           "ContractViolation"]


class NcoptError(Exception):
    """Base class of every error ncopt raises on purpose."""


class OptionError(NcoptError, ValueError):
    """Invalid option of a function or command: an unknown method, variant or engine
    name, a negative or non-numeric ``time_limit``, a ``max_k`` out of range, a
    ``progress`` that is not callable, a tolerance out of range, an unknown keyword.

    The data may be fine; the way it was asked about is not (bad data raise
    :class:`ProblemError`).  A ``ValueError``, like ``ProblemError``.
    """


class ProblemError(NcoptError, ValueError):
    """Invalid numerical data: wrong shape, NaN or infinity, a singular matrix where
    an invertible one is required, an unreadable file of numbers."""


class FloatRangeError(ProblemError):
    """An LCP form of a defining mapping has entries beyond the float range (about
    1.8e308): ``part`` is ``"matrix"`` (``Bs^-1 Ns``, e.g. ``A* = A1^-1 A2``) or
    ``"load"`` (``Bs^-1 B``, e.g. ``B* = A1^-1 B``).  The exact data are fine; an LCP
    needs finite floats.  A ProblemError."""

    def __init__(self, message: str, *, part: str):
        super().__init__(message)
        self.part = part

    def __reduce__(self):
        return _rebuild_range, (str(self), self.part)


def _rebuild_range(message, part):
    return FloatRangeError(message, part=part)


class SceneError(NcoptError, ValueError):
    """Invalid mechanical scene: missing file, unknown parameter, a mass matrix that
    is not symmetric positive definite, a negative mass or friction coefficient,
    zero slip with friction, redundant contacts."""


class SolverNotFoundError(NcoptError, LookupError):
    """The requested method is not known, or its backend is not installed."""


class SolverError(NcoptError, RuntimeError):
    """A backend failed in a way that is not a property of the problem."""


class EvaluationError(NcoptError, ArithmeticError):
    """An expression cannot be evaluated rigorously (:mod:`ncopt.mechanics.rigorous`).

    Either it is undefined at the given exact values (a division by zero, the square
    root of a negative number, the logarithm of a non-positive one, ...) or it uses an
    operation the rigorous evaluator does not interpret.  ``operation`` names the
    operation, ``values`` holds its operands (exact rationals or balls) and
    ``precision`` the working precision in bits (None for exact work).
    """

    def __init__(self, message: str, *, operation: str | None = None, values=(),
                 precision: int | None = None):
        super().__init__(message)
        self.operation = operation
        self.values = tuple(values)
        self.precision = precision

    def __reduce__(self):
        # flint's numbers do not pickle: across processes the operands travel as text
        return (_rebuild, (type(self), str(self), self.operation,
                           tuple(str(v) for v in self.values), self.precision))


def _rebuild(cls, message, operation, values, precision):
    return cls(message, operation=operation, values=values, precision=precision)


class UndecidedError(EvaluationError):
    """A sign that decides a result is not decided by its enclosure.

    A ball that contains zero (or the comparison point, or the edge of a function's
    domain) cannot tell which branch, sign or case holds: the true value may be on
    either side, or exactly on the edge.  Raising the working precision may decide it;
    a mathematically exact zero that the expression graph does not show (such as
    ``sin(x)**2 + cos(x)**2 - 1``) is never decided.  ``precision`` is the highest
    precision tried.
    """


class ContractViolation(NcoptError, AssertionError):
    """A solver method broke its contract (:func:`ncopt.testing.check_method_contract`).

    ``instance`` names the problem it was given, ``property`` the promise it broke (one
    of ``"exact"``, ``"complete"``, ``"proves"``, ``"status"``, ``"distinct"``,
    ``"time_limit"``).  An ``AssertionError``, so test runners report it as a failure.
    """

    def __init__(self, message: str, *, instance: str = "", property: str = ""):  # noqa: A002
        super().__init__(message)
        self.instance = instance
        self.property = property

    def __reduce__(self):
        return (_rebuild_violation, (str(self), self.instance, self.property))


def _rebuild_violation(message, instance, prop):
    return ContractViolation(message, instance=instance, property=prop)
