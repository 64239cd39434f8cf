"""The defining mapping of many points from its affine dependence on friction and loads.

When every grid parameter enters the mechanics affinely and the mechanics are those of
one base point (:attr:`ContactSpace.single_base`: a sweep over friction coefficients
and applied loads), the defining mapping (2.3) of the points that share one structure
-- no contact eliminated, none sticking -- is an affine function of the grid
parameters p: H = E diag(mu sign v) is linear in mu, c = Jf C^-1 (Q - h) + bias is
affine in the loads Q, and the sliding formulation's A1, A2, B are linear in H and c
(:func:`ncopt.mechanics.reduction.defining_mappings`).  So the one reduction is run at
a reference point p0 and at one step along each parameter,

    X(p) = X(p0) + sum_a (p_a - p0_a) (X(p0 + s_a e_a) - X(p0)) / s_a,   X = A1, A2, B,

and the entries are filled in over arrays of points (numpy's batches of small matrices
cost several times their arithmetic).  The reference is the point of the group's
parameter box nearest 0 (a load range through 0: the load 0; a friction range: its
least value) and the steps reach the far side of the box, so |p_a - p0_a| <= |s_a|
and |p_a - p0_a| <= |p_a| where the box contains 0: the rounding is that of a point's
own reduction (a few ulps of the terms it adds up), far inside the decision margins (a
decision within them is redone exactly either way).  Points of another structure (a
frictionless bilateral contact, eliminated) take the general path.
"""

from __future__ import annotations

import numpy as np

from ...mechanics.reduction import FAITHFUL, defining_mappings, scaled_min_eigenvalue
from ._decide import MARGIN, cancelled_diagonal, lcp_of_entries, lcp_of_mapping
from ._space import ContactSpace

__all__ = ["AffineMapping", "affine_mapping", "general_structure"]


def general_structure(kinds, mu: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Which of ``points`` may have another structure than the affine group: a
    bilateral contact whose friction coefficient is 0 there (it is eliminated)."""
    bil = [j for j, kd in enumerate(kinds) if kd == "bilateral"]
    other = np.zeros(len(points), dtype=bool)
    for j in bil:
        other |= mu[points, j] == 0
    return other


class AffineMapping:
    """``A1, A2, B`` of (2.3) as affine functions of the grid parameters (module notes).

    Attributes
    ----------
    rows : list of int
        The affine parameters (rows of the parameter array).
    p0 : (na,) ndarray
        The reference values; ``X0`` and ``slopes`` (one per row) for X = A1, A2, B.
    """

    def __init__(self, rows, p0, values):
        self.rows = list(rows)
        self.p0 = p0
        # values[X]: (na + 1, ...) at p0 and the steps; slopes per unit of each parameter
        self.X0 = {key: v[0] for key, v in values.items()}
        self.slopes = {key: v[1:] for key, v in values.items()}
        self.pairs = self.X0["A1"].shape[0]

    def _entries(self, key: str, dp: list[np.ndarray]):
        """Every entry of X over the points: nested lists of arrays (components)."""
        X0, S = self.X0[key], self.slopes[key]

        def entry(idx):
            out = None
            for a, d in enumerate(dp):
                slope = S[(a,) + idx]
                if slope != 0:
                    out = slope * d + X0[idx] if out is None else out + slope * d
            return np.full(dp[0].shape, X0[idx]) if out is None else out

        if X0.ndim == 1:
            return [entry((i,)) for i in range(X0.shape[0])]
        return [[entry((i, j)) for j in range(X0.shape[1])] for i in range(X0.shape[0])]

    def lcp(self, P: np.ndarray, *, loads: bool):
        """``(M, q, singular)`` (:func:`lcp_of_mapping`) at the points ``P`` (columns);
        ``singular`` also marks the points where a diagonal entry of M cancels
        (:func:`cancelled_diagonal`: the affine combination of A2's entries is far
        smaller than its terms)."""
        dp = [P[r] - p for r, p in zip(self.rows, self.p0, strict=True)]
        A1, A2 = self._entries("A1", dp), self._entries("A2", dp)
        B = self._entries("B", dp) if loads else None
        if self.pairs == 2:
            M, q, singular = lcp_of_entries(A1, A2, B)
        else:
            stack = [np.stack([np.stack(row, axis=-1) for row in X], axis=-2)
                     for X in (A1, A2)]
            M, q, singular = lcp_of_mapping(stack[0], stack[1],
                                            None if B is None else np.stack(B, axis=-1))
        T = self._moduli("A2", dp)
        if self.pairs <= 2:  # closed forms of |A1^-1| |T| on the diagonal (the common sweeps)
            with np.errstate(all="ignore"):
                if self.pairs == 1:
                    terms = [T[0][0] / np.abs(A1[0][0])]
                else:
                    (a, b), (c, d) = A1
                    det = np.abs(a * d - b * c)
                    terms = [(np.abs(d) * T[0][0] + np.abs(b) * T[1][0]) / det,
                             (np.abs(c) * T[0][1] + np.abs(a) * T[1][1]) / det]
                cancelled = np.zeros(len(terms[0]), dtype=bool)
                for i, t in enumerate(terms):
                    mii = M[i][i] if isinstance(M, list) else M[:, i, i]
                    cancelled |= ~(np.abs(mii) > MARGIN * t)
            return M, q, singular | cancelled
        A1s, terms = (np.stack([np.stack(row, axis=-1) for row in X], axis=-2)
                      for X in (A1, T))
        return M, q, singular | cancelled_diagonal(A1s, terms, M, singular)

    def _moduli(self, key: str, dp: list[np.ndarray]):
        """Bounds on the moduli of the terms of X's entries, ``|T0| + sum |slope_T| |dp|``
        from the mapping of |W|, |H|, |c| (nested lists)."""
        X0, S = np.abs(self.X0[key + "_terms"]), np.abs(self.slopes[key + "_terms"])
        ad = [np.abs(d) for d in dp]

        def entry(idx):
            out = np.full(ad[0].shape, X0[idx])
            for a, d in enumerate(ad):
                if S[(a,) + idx] != 0:
                    out = out + S[(a,) + idx] * d
            return out

        return [[entry((i, j)) for j in range(X0.shape[1])] for i in range(X0.shape[0])]


def affine_mapping(cs: ContactSpace, kinds, P: np.ndarray,
                   members: np.ndarray) -> AffineMapping | None:
    """The affine mapping of the points ``members`` (a boolean mask over the columns of
    P, not empty), or None when the reference and step points do not share one
    structure (sticking, an eliminated contact, invalid or nearly redundant contacts):
    those points take the general path."""
    rows = list(cs.affine)
    lo = np.array([P[r].min(where=members, initial=np.inf) for r in rows])
    hi = np.array([P[r].max(where=members, initial=-np.inf) for r in rows])
    # the reference nearest 0 in the box (loads: 0 itself, so a load near 0 carries no
    # rounding of the box's far corner), the step to the far side of the box
    p0 = np.clip(0.0, lo, hi)
    step = np.where(hi > p0, hi - p0, np.where(lo < p0, lo - p0, 1.0))
    first = int(np.argmax(members))
    ref = np.repeat(P[:, first:first + 1], len(rows) + 1, axis=1)
    ref[rows, :] = p0[:, None]
    for a, r in enumerate(rows):
        ref[r, a + 1] += step[a]
    space = cs.evaluate(ref)
    if space.sticking.any() or space.invalid.any():
        return None
    if (scaled_min_eigenvalue(space.W) <= FAITHFUL).any():
        return None
    groups = list(defining_mappings(kinds, space.W, space.H, space.c))
    if len(groups) != 1 or groups[0].eliminated or not groups[0].roles:
        return None
    g = groups[0]
    # the terms' moduli: the mapping of |W|, |H|, |c| (a cancellation in W + H, e.g.
    # 1 + cos(th) (cos(th) - mu sin(th)) near a threshold, is seen against them)
    terms = list(defining_mappings(kinds, np.abs(space.W), np.abs(space.H), np.abs(space.c)))
    if len(terms) != 1 or terms[0].A2.shape != g.A2.shape:
        return None
    values = {}
    for key, X in (("A1", g.A1), ("A2", g.A2), ("B", g.B), ("A2_terms", terms[0].A2)):
        X = np.asarray(X, dtype=float)
        slopes = (X[1:] - X[:1]) / step.reshape((-1,) + (1,) * (X.ndim - 1))
        values[key] = np.concatenate([X[:1], slopes])
    return AffineMapping(rows, p0, values)
