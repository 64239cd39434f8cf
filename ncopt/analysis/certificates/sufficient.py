"""Cheap exact tests: a necessary one (small minors) and sufficient certificates for P.

Each sufficient test finds its certificate in floating point and then *verifies* it in
exact rational arithmetic, so a float mistake can only make it fail, never lie:

``symmetric_pd``
    ``M + M^T`` positive definite (exact leading principal minors, fraction-free):
    then ``x^T M x > 0`` for ``x != 0``, no x reverses the sign of M x, and M is P.
``h_matrix``
    M has a positive diagonal and is an H-matrix: its comparison matrix ``<M>``
    (``|m_ii|`` on the diagonal, ``-|m_ij|`` off it) is a nonsingular M-matrix,
    equivalently some ``d > 0`` makes ``M D`` strictly row diagonally dominant,
    ``m_ii d_i > sum_{j != i} |m_ij| d_j`` (scaled diagonal dominance).  Every
    principal submatrix inherits the same d, and a strictly diagonally dominant
    matrix with positive diagonal has positive determinant (Gershgorin: its real
    eigenvalues are positive), so every principal minor of ``M D``, hence of M, is
    positive.  d solves ``<A> d = e`` for a power-of-two balanced copy A of M (the
    M-matrix's inverse is non-negative, so ``d > 0`` exactly when it is an
    M-matrix); the rounded d is checked exactly, and re-solved exactly when
    rounding made the check fail.
``diagonal_lmi``
    A positive diagonal D with ``D M + M^T D`` positive definite (M is then
    Lyapunov diagonally stable, hence P), found by cvxpy with Clarabel and verified
    by exact leading minors.  The most general of the three and the most expensive.

References
----------
A. Berman and R. J. Plemmons, *Nonnegative Matrices in the Mathematical Sciences*
(1994), ch. 6 (M-matrices, condition (M35): ``A d > 0`` for some ``d > 0``).
M. Fiedler and V. Ptak (1962), for P-matrices and sign reversal.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from ...lcp.exact import (
    binary_exponent,
    fmpq_matrix,
    integer_matrix,
    leading_minors_positive,
    to_float,
    to_fraction,
)

__all__ = ["small_minor_failure", "symmetric_pd", "symmetric_pd_holds", "h_matrix",
           "h_matrix_holds", "diagonal_lmi", "diagonal_lmi_holds", "row_scaled_floats"]

#: Largest k for which an H-matrix candidate spoilt by rounding is re-solved exactly.
_EXACT_H_K = 120
#: A fast machine's dense factorisation speed (flop/s): the LMI is not started when even
#: at this speed one interior-point step would not fit the time left.
_LMI_FLOPS = 2e10


def small_minor_failure(Mi: np.ndarray) -> tuple[int, ...] | None:
    """A non-positive diagonal entry or 2 x 2 principal minor, exactly (integer matrix)."""
    k = Mi.shape[0]
    for i in range(k):
        if not Mi[i, i] > 0:
            return (i,)
    if k < 2:
        return None
    d = np.diag(Mi)
    det2 = np.outer(d, d) - Mi * Mi.T
    for i in range(k):
        for j in range(i + 1, k):
            if not det2[i, j] > 0:
                return (i, j)
    return None


def row_scaled_floats(rows) -> tuple[np.ndarray, list[int]]:
    """Row i times ``2^-e_i`` (``e_i`` the binary exponent of ``m_ii``, 0 for a zero
    diagonal), rounded to floats, and the exponents.

    The scaling is exact and positive, so it keeps every sign that matters here, and
    it removes any common magnitude: the float view of ``2^1000 M`` or of a
    subnormal M is that of M.  Entries far larger than their row's diagonal can still
    be infinite.
    """
    k = len(rows)
    exps = [binary_exponent(rows[i][i]) if rows[i][i] != 0 else 0 for i in range(k)]
    A = np.array([[to_float(v * Fraction(2) ** -e) for v in row]
                  for row, e in zip(rows, exps, strict=True)]).reshape(k, k)
    return A, exps


# -- M + M^T ------------------------------------------------------------------------------
def symmetric_pd_holds(rows, check=None) -> bool:
    """``M + M^T`` positive definite, exactly (fraction-free leading minors)."""
    k = len(rows)
    return leading_minors_positive(integer_matrix(
        [[rows[i][j] + rows[j][i] for j in range(k)] for i in range(k)]), check)


def symmetric_pd(rows, deadline) -> bool:
    """``M + M^T`` positive definite, decided exactly (float screening first)."""
    k = len(rows)
    top = max((binary_exponent(v) for row in rows for v in row if v != 0), default=0)
    scale = Fraction(2) ** -top  # the float screen sees entries below 2, whatever M's scale
    sym = np.array([[to_float((rows[i][j] + rows[j][i]) * scale) for j in range(k)]
                    for i in range(k)]).reshape(k, k)
    try:
        lam = float(np.linalg.eigvalsh(sym)[0])
    except np.linalg.LinAlgError:  # pragma: no cover - eigvalsh on finite symmetric input
        lam = 0.0
    if lam < -1e-8 * max(1.0, float(np.abs(sym).max())):
        return False
    return symmetric_pd_holds(rows, deadline.check)


# -- H-matrices ---------------------------------------------------------------------------
def h_matrix_holds(rows, d) -> bool:
    """``d > 0``, ``m_ii > 0`` and ``m_ii d_i > sum_{j != i} |m_ij| d_j``, exactly."""
    k = len(rows)
    if d is None or len(d) != k or not all(isinstance(v, Fraction) and v > 0 for v in d):
        return False
    for i in range(k):
        off = sum((abs(rows[i][j]) * d[j] for j in range(k) if j != i and rows[i][j] != 0),
                  Fraction(0))
        if not (rows[i][i] > 0 and rows[i][i] * d[i] > off):
            return False
    return True


def h_matrix(rows, deadline) -> tuple[tuple[Fraction, ...] | None, str | None]:
    """A positive d with ``M D`` strictly row diagonally dominant, verified exactly,
    and how it was found (``"float"`` or ``"exact"``); ``(None, None)`` when M is not
    an H-matrix with positive diagonal (or rounding hid it)."""
    import warnings

    import scipy.linalg

    k = len(rows)
    if not all(rows[i][i] > 0 for i in range(k)):
        return None, None
    A, _ = row_scaled_floats(rows)  # <S M> = S <M>: same d
    A = np.abs(A)
    if not np.isfinite(A).all():
        return None, None
    # Balance by a power-of-two similarity T (exact): <T^-1 A T> d' = e gives d = T d'.
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)  # its unused permutation output
        B, (t, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    if not (np.isfinite(t).all() and (t > 0).all() and np.isfinite(B).all()):
        B, t = A, np.ones(k)
    C = -B
    np.fill_diagonal(C, np.diag(B))
    deadline.check()
    try:
        with np.errstate(all="ignore"):
            dp = np.linalg.solve(C, np.ones(k))
    except np.linalg.LinAlgError:
        return None, None
    if not (np.isfinite(dp).all() and (dp > 0).all()):
        return None, None
    d = tuple(Fraction(float(a)) * Fraction(float(b)) for a, b in zip(dp, t, strict=True))
    if h_matrix_holds(rows, d):
        return d, "float"
    if k > _EXACT_H_K:
        return None, None
    deadline.check()
    # Rounding spoilt a candidate: decide exactly, d = <M>^-1 e (d > 0 iff H-matrix).
    cmp_ = [[abs(v) if i == j else -abs(v) for j, v in enumerate(row)]
            for i, row in enumerate(rows)]
    try:
        x = fmpq_matrix(cmp_).solve(fmpq_matrix([[1]] * k))
    except ZeroDivisionError:
        return None, None
    d = tuple(to_fraction(x[i, 0]) for i in range(k))
    return (d, "exact") if h_matrix_holds(rows, d) else (None, None)


# -- the diagonal LMI ---------------------------------------------------------------------
def diagonal_lmi_holds(rows, d, check=None) -> bool:
    """``d > 0`` and ``D M + M^T D`` positive definite, exactly."""
    k = len(rows)
    if d is None or len(d) != k or not all(isinstance(v, Fraction) and v > 0 for v in d):
        return False
    return leading_minors_positive(integer_matrix(
        [[d[i] * rows[i][j] + rows[j][i] * d[j] for j in range(k)] for i in range(k)]),
        check)


def diagonal_lmi(rows, deadline) -> tuple[tuple[Fraction, ...] | None, dict]:
    """A positive diagonal D with ``D M + M^T D`` positive definite, verified exactly.

    Rows are first scaled by powers of two S (diagonal in [1, 2); ``D = D' S`` for the
    scaled problem's ``D'``, since ``D' (S M) + (S M)^T D' = D M + M^T D``), then
    ``max t  s.t.  D' A + A^T D' >= t I, d' >= 0, sum d' = k`` is solved with Clarabel
    (:mod:`.lmi_solver`; within the time left, in a child process killed at the
    deadline), d' rounded to rationals (10, 13, then 17 significant digits) and the
    exact leading principal minors of ``D M + M^T D`` checked.
    """
    from .lmi_solver import solve_diagonal_lmi

    k = len(rows)
    info = {"lmi_status": None, "lmi_margin": None}
    if not all(rows[i][i] > 0 for i in range(k)):
        info["lmi_status"] = "a non-positive diagonal entry: no D exists"
        return None, info
    A, exps = row_scaled_floats(rows)
    if not np.isfinite(A).all():
        info["lmi_status"] = "entries beyond the float range relative to the diagonal"
        return None, info
    A = A / (float(np.abs(A).max()) or 1.0)
    deadline.check()
    # Clarabel checks its limit between interior-point steps, and its setup and each
    # step factor a dense matrix of order k(k+1)/2 (a minute at k = 150): not started
    # when one factorization cannot fit the time left even on a fast machine; with a
    # limit, solved in a child process killed at the deadline (lmi_solver)
    left = deadline.remaining()
    n = k * (k + 1) / 2
    if left is not None and n ** 3 / 3 / _LMI_FLOPS > left:
        info["lmi_status"] = (f"not tried: one interior-point step factors a dense matrix "
                              f"of order {int(n)}, about {n ** 3 / 3 / _LMI_FLOPS:.2g} s "
                              f"even at {_LMI_FLOPS:.0e} flop/s, more than the "
                              f"{left:.2g} s left")
        return None, info
    try:
        status, t_value, dv = solve_diagonal_lmi(A, deadline)
    except RuntimeError as exc:
        info["lmi_status"] = f"solver error: {exc}"
        return None, info
    info["lmi_status"] = status
    deadline.check()
    if status not in ("solved", "almostsolved") or not np.isfinite(t_value):
        return None, info
    info["lmi_margin"] = float(t_value)
    dv = np.asarray(dv, dtype=float)
    if not float(t_value) > 1e-9 or not (dv > 0).all():
        return None, info
    for digits in (10, 13, 17):
        cand = tuple(_round_significant(float(v), digits) * Fraction(2) ** -e
                     for v, e in zip(dv, exps, strict=True))
        if diagonal_lmi_holds(rows, cand, deadline.check):
            info["lmi_digits"] = digits
            return cand, info
    return None, info


def _round_significant(v: float, digits: int) -> Fraction:
    """A positive float rounded to ``digits`` significant decimal digits (exact
    binary value for digits >= 17)."""
    if digits >= 17:
        return Fraction(v)
    e = digits - 1 - math.floor(math.log10(v))
    r = Fraction(round(Fraction(v) * Fraction(10) ** e)) / Fraction(10) ** e
    return r if r > 0 else Fraction(v)
