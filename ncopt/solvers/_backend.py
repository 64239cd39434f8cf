"""What every solver backend returns, before :func:`ncopt.solve` dresses it up.

All backends share one signature::

    def <name>_(lcp: LCP, *, time_limit: float | None = None, **options) -> BackendResult

and report the solutions they found as ``z`` vectors (``w`` is recomputed from the
stored problem, never copied from the solver), with exact rational values when the
method decided them exactly.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np

__all__ = ["Status", "FoundSolution", "BackendResult"]


class Status(Enum):
    """What happened when a method ran.

    Backends map their native codes onto these (the way cvxpy's STATUS_MAP does).
    """

    #: At least one solution was found (see ``complete`` for whether all were).
    SOLVED = "solved"
    #: No solution was found; with ``complete`` this is a proof that none exists.
    NO_SOLUTION = "no_solution"
    #: A continuum of solutions exists (``count`` is ``math.inf``).
    CONTINUUM = "continuum"
    #: A time, iteration or size limit stopped the method; the list may be partial.
    LIMIT_REACHED = "limit_reached"
    #: The method failed numerically (e.g. a ray termination or a non-converged solve).
    FAILED = "failed"

    @classmethod
    def of(cls, found: bool, *, stopped: bool = False, failed: bool = False,
           continuum: bool = False) -> Status:
        """The status of a search, in order of precedence: stopped, failed, continuum."""
        if stopped:
            return cls.LIMIT_REACHED
        if failed:
            return cls.FAILED
        if continuum:
            return cls.CONTINUUM
        return cls.SOLVED if found else cls.NO_SOLUTION


@dataclass(frozen=True)
class FoundSolution:
    """One solution as a backend reports it.

    ``z`` is the float solution; ``exact_z`` the exact rational one (tuple of
    ``fractions.Fraction``) when the method decided it exactly; ``index`` the sign of
    ``det M[a, a]`` on its support ``a`` (+1/-1; 0 if that submatrix is singular,
    None if unknown).
    """

    z: np.ndarray
    exact_z: tuple | None = None
    index: int | None = None
    degenerate: bool = False


@dataclass(frozen=True)
class BackendResult:
    """Raw outcome of one backend run (see :class:`ncopt.Solutions` for the public one)."""

    status: Status
    solutions: tuple[FoundSolution, ...]
    complete: bool
    degenerate: bool
    continuum: bool = False
    info: dict = field(default_factory=dict)
