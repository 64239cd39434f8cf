"""A small exact-rational simplex method (two phases, Bland's rule).

Used only where ncopt must decide a polyhedral question exactly and the matrices are
small: whether the solutions carried by a singular principal submatrix are empty, a
single point or a continuum.  Arithmetic is python-flint ``fmpq``; Bland's rule
guarantees termination on degenerate problems.  A :class:`ncopt._common.deadline.Deadline`
is checked at every pivot (``TimeLimitReached`` for the caller's top level).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["LPResult", "minimize"]


@dataclass(frozen=True)
class LPResult:
    """``status`` is "optimal", "infeasible" or "unbounded"; ``x`` and ``value`` are
    exact (fmpq) for "optimal"."""

    status: str
    value: object = None
    x: tuple | None = None


def _pivot(T: list[list], basis: list[int], r: int, col: int) -> None:
    prow = T[r]
    inv = 1 / prow[col]
    T[r] = prow = [v * inv for v in prow]
    for i, row in enumerate(T):
        if i != r and row[col] != 0:
            f = row[col]
            T[i] = [a - f * b for a, b in zip(row, prow, strict=True)]
    basis[r] = col


def _simplex(T: list[list], basis: list[int], cost: list, allowed: int, deadline) -> str:
    """Minimise ``cost . x`` on tableau T (last column = rhs) over columns < allowed."""
    while True:
        if deadline is not None:
            deadline.check()
        # reduced costs r_j = c_j - sum_i c_{basis_i} T_ij (Bland: first negative)
        entering = None
        for j in range(allowed):
            if j in basis:
                continue
            rj = cost[j] - sum((cost[b] * T[i][j] for i, b in enumerate(basis)), 0)
            if rj < 0:
                entering = j
                break
        if entering is None:
            return "optimal"
        leave, best = None, None
        for i, row in enumerate(T):
            a = row[entering]
            if a > 0:
                ratio = row[-1] / a
                if best is None or ratio < best or (ratio == best and basis[i] < basis[leave]):
                    leave, best = i, ratio
        if leave is None:
            return "unbounded"
        _pivot(T, basis, leave, entering)


def minimize(c, A_eq, b_eq, *, deadline=None) -> LPResult:
    """Minimise ``c . x`` subject to ``A_eq x = b_eq``, ``x >= 0``, exactly.

    Parameters
    ----------
    c : sequence of n rationals
    A_eq : m x n nested sequence of rationals
    b_eq : sequence of m rationals
        Entries may be int, Fraction or fmpq.
    deadline : Deadline, optional
        Checked at every pivot; raises :class:`ncopt._common.deadline.TimeLimitReached`.

    Examples
    --------
    >>> from ncopt.lcp.exact_lp import minimize
    >>> res = minimize([1, 1], [[1, 2]], [3])      # min x + y  s.t.  x + 2 y = 3
    >>> res.status, str(res.value), [str(v) for v in res.x]
    ('optimal', '3/2', ['0', '3/2'])
    """
    import flint

    from .exact import fmpq_of

    q = flint.fmpq
    n = len(c)
    m = len(b_eq)
    cost = [fmpq_of(v) for v in c]
    T = []
    for i in range(m):
        row = [fmpq_of(v) for v in A_eq[i]]
        rhs = fmpq_of(b_eq[i])
        if rhs < 0:
            row, rhs = [-v for v in row], -rhs
        art = [q(0)] * m
        art[i] = q(1)
        T.append(row + art + [rhs])
    basis = list(range(n, n + m))
    # Phase 1: minimise the sum of the artificial variables.
    phase1 = [q(0)] * n + [q(1)] * m
    _simplex(T, basis, phase1, n + m, deadline)
    if sum((T[i][-1] for i, b in enumerate(basis) if b >= n), q(0)) != 0:
        return LPResult("infeasible")
    # Drive artificials out of the basis; drop rows that are redundant.
    i = 0
    while i < len(T):
        if basis[i] >= n:
            col = next((j for j in range(n) if T[i][j] != 0), None)
            if col is None:
                del T[i]
                del basis[i]
                continue
            _pivot(T, basis, i, col)
        i += 1
    T = [row[:n] + [row[-1]] for row in T]
    status = _simplex(T, basis, cost + [q(0)], n, deadline)
    if status == "unbounded":
        return LPResult("unbounded")
    x = [q(0)] * n
    for i, b in enumerate(basis):
        x[b] = T[i][-1]
    value = sum((cost[j] * x[j] for j in range(n)), q(0))
    return LPResult("optimal", value, tuple(x))
