"""What the MILP's float solvers see, and what its certificates must hold for.

Positive diagonal scaling ``M -> R M C``, ``q -> R q c_t`` maps the solutions of
``w = M z + q`` one to one (``z = C z' / c_t``, ``w = R^-1 w' / c_t``) and keeps every
complementary pattern, so the search may work on any such scaling.  Here R, C and c_t
are powers of two chosen from the *exponents of the exact data* (integer arithmetic, a
Ruiz iteration on exponents), so that every exponent from 2^-1074 to 2^1023 -- and
beyond, for the exact ``A1^-1 A2`` of a mapping -- is brought near 1 without a float
ever overflowing.  The float data the LP solver gets is the exact scaled data rounded
to nearest; when that rounding loses nothing (the usual case) ``exact_float`` is True
and a certificate checked on the floats speaks about the exact problem.  Otherwise the
floats are only a proposal and every certificate is checked against the exact scaled
data or with the rounding bound ``|exact - float| <= 2 u |float| + 2^-1074``.

:func:`log2_vertex_bound` is the bound a radius certificate must beat: every vertex of
a node polytope ``{x >= 0 : E_F x = q}`` (``E = [-M, I]``, scaled) is a basic solution
``x_B = B^-1 q_rows`` with B an s x s submatrix; when every entry is an integer
multiple of delta, ``|det B| >= delta^s`` and, by Cramer's rule and Hadamard's
inequality, ``|x_j| <= ||q|| prod(||E_j||) / delta^s`` over s - 1 columns.  A nonempty
polytope in the nonnegative orthant has a vertex, so "no point with ``max x < R``"
proves it empty once R exceeds that bound.

References
----------
D. Ruiz, "A scaling algorithm to equilibrate both rows and columns norms in matrices",
RAL-TR-2001-034 (here on exponents); J. Hadamard (1893), the determinant inequality.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["MilpData", "prepare", "ETA"]

_U = np.finfo(float).eps / 2
#: Absolute rounding error of a result in the subnormal range (and of a flush to zero).
ETA = 2.0 ** -1074


@dataclass(frozen=True, eq=False)
class MilpData:
    """Scaled float data, its exponents and how it relates to the exact data.

    ``M``, ``q``: ``2^(er_i + ec_j) M_ij`` and ``2^(er_i + et) q_i`` rounded to nearest.
    ``exact_float``: that rounding was exact.  ``exact()`` returns the exact scaled data
    ``(rows of fmpq, list of fmpq)`` (computed once, on first use).
    """

    k: int
    M: np.ndarray
    q: np.ndarray
    er: np.ndarray
    ec: np.ndarray
    et: int
    exact_float: bool
    _lcp: object = field(repr=False)
    _memo: dict = field(default_factory=dict, repr=False)

    def exact(self):
        """``(Mx, qx)``: the exact scaled data as rows of fmpq and a list of fmpq."""
        if "exact" not in self._memo:
            em, eq = self._lcp.exact
            k = self.k
            Mx = [[_shift(em.entries[i][j], int(self.er[i] + self.ec[j])) for j in range(k)]
                  for i in range(k)]
            qx = [_shift(eq[i], int(self.er[i]) + self.et) for i in range(k)]
            self._memo["exact"] = (Mx, qx)
        return self._memo["exact"]

    def exact_matrices(self):
        """``(Mt, q)`` as flint fmpq_mat: the exact scaled ``M^T`` (k x k) and q (k x 1)."""
        if "mats" not in self._memo:
            import flint

            Mx, qx = self.exact()
            k = self.k
            Mt = flint.fmpq_mat(k, k, [Mx[i][j] for j in range(k) for i in range(k)])
            self._memo["mats"] = (Mt, flint.fmpq_mat(k, 1, qx))
        return self._memo["mats"]

    def data_error(self, absolute: np.ndarray) -> np.ndarray:
        """A bound on ``|exact - float|`` entrywise, given ``|float|`` (0 when exact)."""
        if self.exact_float:
            return np.zeros_like(absolute)
        return 2.0 * _U * absolute + ETA

    def unscale_z(self, z: np.ndarray) -> np.ndarray:
        """A scaled z (``z' = C^-1 c_t z``) back in the LCP's variables (floats)."""
        with np.errstate(over="ignore", under="ignore"):
            return np.ldexp(np.asarray(z, dtype=float), (self.ec - self.et).astype(np.int64))

    def log2_vertex_bound(self) -> float:
        """log2 of a bound on ``max_j x_j`` over every vertex of every node polytope
        (``inf`` when the data are not exact floats: then no radius is accepted)."""
        if "bound" not in self._memo:
            self._memo["bound"] = _log2_vertex_bound(self) if self.exact_float else math.inf
        return self._memo["bound"]


def _shift(v, e: int):
    """The fmpq ``v * 2^e`` (exact)."""
    import flint

    p, q = int(v.p), int(v.q)
    return flint.fmpq(p << e, q) if e >= 0 else flint.fmpq(p, q << -e)


def _exponents_of_floats(a: np.ndarray) -> np.ndarray:
    """floor(log2 |a|) for nonzero floats (subnormals included); 0 for zeros."""
    m, e = np.frexp(a)
    return np.where(a != 0, e - 1, 0).astype(np.int64)


def _exponent_of_rational(v) -> int:
    p, q = abs(int(v.p)), int(v.q)
    if p == 0:
        return 0
    e = p.bit_length() - q.bit_length()
    # 2^e <= p/q < 2^(e+1) after one correction
    if (p << max(0, -e)) < (q << max(0, e)):
        e -= 1
    return e


def _ruiz_exponents(E: np.ndarray, nz: np.ndarray, iterations: int = 40):
    """Integer row and column shifts bringing every row and column maximum of
    ``2^E`` (on the nonzeros ``nz``) near 1: Ruiz's iteration on exponents."""
    n_rows, n_cols = E.shape
    er = np.zeros(n_rows, dtype=np.int64)
    ec = np.zeros(n_cols, dtype=np.int64)
    low = np.iinfo(np.int64).min // 4
    for _ in range(iterations):
        S = np.where(nz, E + er[:, None] + ec[None, :], low)
        rmax = S.max(axis=1)
        dr = np.where(rmax > low, -np.floor_divide(rmax + 1, 2), 0)
        er = er + dr
        S = np.where(nz, E + er[:, None] + ec[None, :], low)
        cmax = S.max(axis=0)
        dc = np.where(cmax > low, -np.floor_divide(cmax + 1, 2), 0)
        ec = ec + dc
        if not (dr.any() or dc.any()):
            break
    return er, ec


def prepare(lcp, equilibrate: bool = True) -> MilpData:
    """The scaled float data of ``lcp`` for the LP and MIP solvers (see the module)."""
    from ..lcp.exact import fmpq_of

    k = lcp.k
    if lcp.exact_in_floats:  # the floats are the exact data: no rationals needed
        rows = None
        A0 = np.hstack([np.asarray(lcp.M, dtype=float), np.asarray(lcp.q, dtype=float)[:, None]])
        float_exact = True
    else:
        em, eq = lcp.exact
        rows = [list(em.entries[i]) + [eq[i]] for i in range(k)]
        A0 = np.array([[_round_shifted(v, 0) for v in r] for r in rows], dtype=float)
        float_exact = bool(np.all(np.isfinite(A0))) and all(
            fmpq_of(float(A0[i, j])) == v for i, r in enumerate(rows) for j, v in enumerate(r))
    if float_exact:
        E = _exponents_of_floats(A0)
        nz = A0 != 0
    else:
        E = np.array([[_exponent_of_rational(v) for v in r] for r in rows], dtype=np.int64)
        nz = np.array([[v != 0 for v in r] for r in rows], dtype=bool)
    if equilibrate:
        er, ecq = _ruiz_exponents(E, nz)
    else:
        er, ecq = np.zeros(k, dtype=np.int64), np.zeros(k + 1, dtype=np.int64)
    ec, et = ecq[:k], int(ecq[k])
    shift = er[:, None] + ecq[None, :]
    if float_exact:
        with np.errstate(over="ignore", under="ignore"):
            A = np.ldexp(A0, shift)
            back = np.ldexp(A, -shift)
        lossless = bool(np.all(np.isfinite(A)) and np.array_equal(back, A0))
    else:
        A = np.array([[_round_shifted(v, int(shift[i, j])) for j, v in enumerate(r)]
                      for i, r in enumerate(rows)], dtype=float)
        lossless = False
    A = A + 0.0  # no negative zeros
    return MilpData(k=k, M=A[:, :k].copy(), q=A[:, k].copy(), er=er, ec=ec, et=et,
                    exact_float=lossless, _lcp=lcp)


def _round_shifted(v, e: int) -> float:
    """``v * 2^e`` rounded to the nearest float (int / int division rounds correctly;
    beyond the float range: +-inf, which the caller's exponents rule out)."""
    p, q = int(v.p), int(v.q)
    try:
        return (p << e) / q if e >= 0 else p / (q << -e)
    except OverflowError:
        return math.copysign(math.inf, p)


def _lsb_exponents(a: np.ndarray) -> np.ndarray:
    """For nonzero floats, the exponent of the lowest set bit (each is a multiple of
    2 to that power)."""
    m, e = np.frexp(a[a != 0])
    mi = np.abs(np.ldexp(m, 53)).astype(np.int64)  # exact: 53-bit integers
    tz = np.log2((mi & -mi).astype(float)).astype(np.int64)
    return e - 53 + tz


def _log2_vertex_bound(data: MilpData) -> float:
    k = data.k
    vals = np.concatenate([data.M.ravel(), data.q, [1.0]])  # 1: the identity of E
    if not np.any(data.q):
        return 0.0  # q = 0: the only vertex is x = 0
    log_delta = float(_lsb_exponents(vals).min())
    col = np.sqrt(np.sum(data.M ** 2, axis=0))
    cols = np.concatenate([col[col > 0], np.ones(k)])
    logs = np.sort(np.log2(cols) - log_delta)[::-1]
    logs = np.maximum(logs, 0.0)  # each factor ||E_j|| / delta >= 1
    # ||q|| scaled by a power of two first: the squares of a subnormal q underflow to 0
    # (equilibrate=False), and log2(0) raised
    aq = np.abs(data.q)
    e = int(np.frexp(float(aq.max()))[1])
    lq = e + 0.5 * math.log2(float(np.sum(np.ldexp(aq, -e) ** 2))) - log_delta
    # slack for the float evaluation of norms and logarithms
    return lq + float(logs[: k - 1].sum()) + 1e-9 * (k + 1) * (abs(lq) + 1.0) + 1.0
