"""The load family of :func:`ncopt.adversarial_loads` resolved against the cones:
its exact generators, and the geometry (unit facet normals within the family) that the
searches measure margins with."""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ...errors import OptionError
from ..cones import integer_direction
from .results import LoadFamily

__all__ = ["ResolvedFamily", "resolve_family", "Geometry", "milp_outside", "unit_vector",
           "s_row", "LINEAR_TOL"]


#: ``q0`` counts as inside span(D) below this relative least-squares residual.
LINEAR_TOL = 1e-9


@dataclass
class ResolvedFamily:
    family: LoadFamily
    W: list  # k x p exact rational basis of V, scaled to integer columns (row-major)
    Wf: np.ndarray  # k x p orthonormal float basis of V
    affine: bool  # V = span(q0, D) with a positive q0 coefficient
    Dind: list  # indices of the independent columns of D used
    t0: np.ndarray | None  # linear family: q0 = D t0
    base: dict | None  # load parameter values of the problem
    # the float work sees q0 2^e0 and the columns of D times 2^ed (largest entries in
    # [1, 2)): the same family, whatever the data's magnitude (subnormal or near 1e308)
    q0n: np.ndarray | None = None
    Dn: np.ndarray | None = None
    e0: int = 0
    ed: np.ndarray | None = None


def _pow2_exponent(v: np.ndarray) -> int:
    """e with ``max |v| 2^e`` in [1, 2) (0 for a zero vector): an exact rescaling."""
    m = float(np.max(np.abs(v), initial=0.0))
    return 0 if m == 0 else 1 - int(np.frexp(m)[1])


def resolve_family(cs, vary) -> ResolvedFamily | None:
    from ...lcp.exact import fmpq_of

    if vary is None:
        return None
    base = None
    exact_q0 = exact_D = None  # the exact values of fam.q0, fam.D's columns when known
    if isinstance(vary, LoadFamily):
        fam = vary
    else:
        names = (vary,) if isinstance(vary, str) else tuple(vary)
        if not all(isinstance(n, str) for n in names):
            raise OptionError("vary must be None, load parameter names or a LoadFamily, "
                              f"got {vary!r}")
        obj = cs.view.contact
        if obj is None:
            raise OptionError("vary names load parameters, which only a ContactProblem has; "
                              "for an LCP or DefiningMapping pass a LoadFamily(q0, D)")
        known = ", ".join(obj.load_directions) or "none"
        if not names:
            raise OptionError(f"vary must name at least one load parameter (load parameters: "
                              f"{known})")
        for n in names:
            if n not in obj.load_directions:
                raise OptionError(f"vary names {n!r}, which is not a load parameter of "
                                  f"this problem (load parameters: {known})")
        if cs.space == "q":
            q0, D, exact_q0, exact_D = obj.load_family(names, exact=True)
        else:  # A1 singular: the family in the B-plane of (2.3)
            q0 = cs.view.mapping.B
            D = np.column_stack([obj.reduced_load(obj.load_directions[n]) for n in names])
        fam = LoadFamily(q0, D, names)
        base = {n: float(obj.parameters[n]) for n in names}
    k = cs.k
    if fam.q0.shape[0] != k:
        raise OptionError(f"vary: the family's q0 must have {k} entries for this problem "
                          f"(one per complementary pair), got {fam.q0.shape[0]}")
    if exact_D is None:  # the floats are the data
        exact_q0 = [fmpq_of(v) for v in fam.q0]
        exact_D = [[fmpq_of(v) for v in fam.D[:, j]] for j in range(fam.D.shape[1])]
    # independent columns of D, exactly
    cols: list[int] = []
    for j in range(fam.D.shape[1]):
        if _exact_rank([exact_D[c] for c in cols + [j]]) > len(cols):
            cols.append(j)
    # power-of-two rescalings (exact) of q0 and of each column of D describe the same
    # family; the float decisions below run on them, so that data near 2^-1070 or 2^1000
    # neither lose their digits (lstsq, QR on subnormals) nor overflow
    e0 = _pow2_exponent(fam.q0)
    ed = np.array([_pow2_exponent(fam.D[:, j]) for j in range(fam.D.shape[1])], dtype=int)
    q0n = np.ldexp(fam.q0, e0)
    Dn = np.ldexp(fam.D, ed[None, :]) if fam.D.size else fam.D.copy()
    D = Dn[:, cols]
    t0 = None
    scale = max(float(np.max(np.abs(q0n), initial=0.0)), float(np.max(np.abs(D), initial=0)))
    if cols:
        t0n, *_ = np.linalg.lstsq(D, q0n, rcond=None)
        linear = float(np.max(np.abs(D @ t0n - q0n))) <= LINEAR_TOL * max(scale, 1e-300)
        # q0 2^e0 = D_n t0n = D diag(2^ed) t0n, so q0 = D t0 with t0 = t0n 2^(ed - e0)
        with np.errstate(over="ignore", under="ignore"):
            t0 = np.ldexp(t0n, ed[cols] - e0)
    else:
        linear = not np.any(fam.q0)
    if linear and not cols:
        raise OptionError("vary: the load family is the single load 0, which is not generic")
    basis = D if linear else np.column_stack([q0n, D])
    exact_basis = [exact_D[c] for c in cols] if linear else \
        [exact_q0] + [exact_D[c] for c in cols]
    if not linear and _exact_rank(exact_basis) < basis.shape[1]:  # pragma: no cover
        raise OptionError("vary: q0 lies in the span of the load directions")
    W = [[0] * basis.shape[1] for _ in range(k)]
    for c in range(basis.shape[1]):
        col = integer_direction(exact_basis[c])
        for i in range(k):
            W[i][c] = col[i]
    Wf, _ = np.linalg.qr(basis)
    if not linear:  # keep the q0 direction first and positive (the s > 0 side)
        if Wf[:, 0] @ q0n < 0:
            Wf[:, 0] = -Wf[:, 0]
    return ResolvedFamily(fam, W, Wf, not linear, cols, None if not linear else t0, base,
                          q0n=q0n, Dn=Dn, e0=e0, ed=ed)


def _exact_rank(columns: list) -> int:
    """Rank of the matrix with these exact (fmpq) columns."""
    import flint

    if not columns:
        return 0
    n = len(columns[0])
    return int(flint.fmpq_mat(n, len(columns), [c[i] for i in range(n)
                                                 for c in columns]).rank())


# -- float geometry of the arrangement -------------------------------------------------------
def unit_vector(n) -> np.ndarray:
    m = max(abs(v) for v in n)
    v = np.array([float(Fraction(x, m)) for x in n])
    return v / np.linalg.norm(v)


class Geometry:
    """Facet normals as float rows in family coordinates u (q = Wf u), distance-normalised."""

    def __init__(self, cs, arr, fam: ResolvedFamily | None):
        self.k = cs.k
        self.Wf = np.eye(cs.k) if fam is None else fam.Wf
        self.p = self.Wf.shape[1]
        self.rows = {}
        for h, n in enumerate(arr.normals):
            if h in arr.zero:
                continue
            r = self.Wf.T @ unit_vector(n)
            nr = np.linalg.norm(r)
            if nr > 0:
                self.rows[h] = r / nr
        self.s_row = s_row(fam)  # s > 0 for a homogenised affine family

    def facet_rows(self, arr, mask) -> list[np.ndarray]:
        return [o * self.rows[h] for h, o in arr.facets[mask] if h in self.rows]


def milp_outside(groups: list[np.ndarray], extra: np.ndarray | None, p: int):
    """max r: for every group one row c with c u <= -r; extra rows g u >= r; |u|_inf <= 1.

    Returns (u, chosen rows per group) or None.  The rows have unit norm, so
    ``|c u| <= |u|_2 <= sqrt(p)`` and ``sqrt(p) + 1`` is a valid big-M.
    """
    import cvxpy as cp

    from ..._common.highs import new_highs

    C = np.vstack(groups)
    big = math.sqrt(p) + 1.0
    u, r = cp.Variable(p), cp.Variable()
    b = cp.Variable(C.shape[0], boolean=True)
    cons = [C @ u + r <= big * (1 - b), r >= 0, r <= 1, u <= 1, u >= -1]
    start = 0
    for g in groups:
        cons.append(cp.sum(b[start:start + len(g)]) >= 1)
        start += len(g)
    if extra is not None:
        cons.append(extra @ u >= r)
    prob = cp.Problem(cp.Maximize(r), cons)
    new_highs()  # the first HiGHS of the process prints a banner to fd 1: muted there
    try:
        prob.solve(solver=cp.HIGHS)
    except cp.SolverError:
        return None
    if prob.status not in ("optimal", "optimal_inaccurate") or u.value is None or \
            r.value is None or r.value <= 0:
        return None
    uv = np.asarray(u.value, dtype=float)
    chosen = [g[int(np.argmin(g @ uv))] for g in groups]
    return uv, chosen


# -- the search ----------------------------------------------------------------------------
#: Below this many pairs the per-cone Farkas certificate (2^k cones) is built for sampled

def s_row(fam) -> np.ndarray | None:
    """For a homogenised affine family: the unit row of u -> s, the q0-coordinate of
    ``q = Wf u`` (family members are the loads with s > 0)."""
    if fam is None or not fam.affine:
        return None
    # the rescaled data (a positive factor on the q0 coordinate keeps the direction)
    B = np.column_stack([fam.q0n, fam.Dn[:, fam.Dind]])
    e = np.linalg.pinv(B)[0] @ fam.Wf
    return e / np.linalg.norm(e)
