"""What every solver backend returns, before :func:`ncopt.solve` dresses it up.

All backends share one signature::

    def <name>_(lcp: LCP, *, time_limit: float | None = None, **options) -> BackendResult

and report the solutions they found as ``z`` vectors (``w`` is recomputed from the
stored problem, never copied from the solver), with exact rational values when the
method decided them exactly.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .results import Deferred, LazyField, Status

__all__ = ["Status", "FoundSolution", "BackendResult", "Deferred"]


@dataclass(frozen=True, kw_only=True)
class FoundSolution:
    """One solution as a backend reports it.

    ``z`` is the float solution: the correct rounding of ``exact_z`` when that is
    known (``inf``/0 where an exact entry leaves the float range).  ``exact_z`` the
    exact rational one (tuple of ``fractions.Fraction``) when the method decided it
    exactly -- possibly a :class:`~ncopt.solvers.results.Deferred`, computed on first access,
    when the method verified the solution in floats (then ``z`` is finite, and
    ``pattern`` is strictly complementary: it determines the exact solution);
    ``exact_w`` likewise the exact ``w`` when the backend has it (else it is
    recomputed).  ``index`` the sign of ``det M[a, a]`` on its support ``a`` (+1/-1; 0
    if that submatrix is singular, None if unknown; possibly a Deferred, when the
    method proved the submatrix nonsingular but not the sign of its determinant).
    ``pattern`` is the complementary pattern a (0-based pairs with ``w_a = 0``, z
    supported in a) the solution was decided in, when known; ``piece`` is ``"point"``,
    or ``"continuum"`` when z is one exact vertex of an unbounded or non-trivial
    polyhedron of solutions carried by that pattern.  ``w`` is the float ``w = M z + q``
    when the backend verified it together with z (the correct rounding of the exact w);
    otherwise :func:`ncopt.solve` recomputes it from the stored problem.
    """

    z: np.ndarray
    exact_z: tuple | None = LazyField("exact_z")
    index: int | None = LazyField("index")
    degenerate: bool = False
    pattern: tuple[int, ...] | None = None
    piece: str = "point"
    exact_w: tuple | None = LazyField("exact_w")
    w: np.ndarray | None = None


@dataclass(frozen=True, kw_only=True)
class BackendResult:
    """Raw outcome of one backend run (see :class:`ncopt.Solutions` for the public one)."""

    status: Status
    solutions: tuple[FoundSolution, ...]
    complete: bool
    degenerate: bool
    continuum: bool = False
    info: dict = field(default_factory=dict)
