"""Exceptions raised by ncopt.

Errors are for bad input and broken solvers; "no solution" is a result, never an
exception.  Every message names the argument (or file, or parameter) that is wrong
and says why.
"""

from __future__ import annotations

__all__ = ["NcoptError", "ProblemError", "SceneError", "SolverNotFoundError", "SolverError"]


class NcoptError(Exception):
    """Base class of every error ncopt raises on purpose."""


class ProblemError(NcoptError, ValueError):
    """Invalid numerical data: wrong shape, NaN or infinity, a singular matrix where
    an invertible one is required, an unreadable file of numbers."""


class SceneError(NcoptError, ValueError):
    """Invalid mechanical scene: missing file, unknown parameter, a mass matrix that
    is not symmetric positive definite, a negative mass or friction coefficient,
    zero slip with friction, redundant contacts."""


class SolverNotFoundError(NcoptError, LookupError):
    """The requested method is not known, or its backend is not installed."""


class SolverError(NcoptError, RuntimeError):
    """A backend failed in a way that is not a property of the problem."""
