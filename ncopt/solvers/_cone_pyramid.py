"""The polyhedral (pyramid) approximation of the friction cone: an LCP for every method.

The circular cone ``|T| <= mu N`` is replaced by the inscribed pyramid with ``edges``
generators ``e_l = (cos 2 pi l/d, sin 2 pi l/d)`` (Stewart and Trinkle 1996, Anitescu
and Potra 1997): ``T = sum_l beta_l e_l`` with ``beta >= 0``, ``sum beta <= mu |N|``, and
maximal dissipation over the polygon is the complementarity

    beta_l >= 0  _|_  lambda + e_l . a_t >= 0,        lambda >= 0  _|_  mu |N| - sum beta >= 0,

so lambda is the largest ``-e_l . a_t`` (0 when the contact sticks).  With the normal pairs
of every contact (unilateral: ``(gdd, N)``; bilateral: ``N = x - y``, ``|N| = x + y``,
``gdd = 0``) this is the paper's system (2.3), ``A1 x - A2 y = B``
(:class:`ncopt.DefiningMapping`), solvable by every method.  The pyramid answer converges
to the circular one as d grows: the polygon's inradius is ``mu N cos(pi/d)``, so a stick /
slip threshold moves by at most a factor ``1/cos(pi/d)`` (relative error ~ pi^2 / (2 d^2)),
a slipping friction force has ``mu N cos(pi/d) <= |T| <= mu N`` and a direction within
the polygon's vertex spacing; the slip direction's error is that amplified by
``mu N / |a_t|`` (benchmarks/bench_cone.py measures both).

References
----------
D. E. Stewart, J. C. Trinkle, "An implicit time-stepping scheme for rigid body dynamics
with inelastic collisions and Coulomb friction", IJNME 39 (1996); M. Anitescu, F. A.
Potra, Nonlinear Dynamics 14 (1997).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._common import validate as iv
from ..errors import ProblemError

__all__ = ["Pyramid", "pyramid_mapping"]


@dataclass(frozen=True, eq=False)
class Pyramid:
    """The pyramid approximation of a :class:`~ncopt.solvers.circular_cone.ConeProblem`.

    Attributes
    ----------
    mapping : DefiningMapping
        ``A1 x - A2 y = B``; pairs are named ``"<contact>"`` (normal),
        ``"<contact>.e<l>"`` (edges) and ``"<contact>.lambda"``.
    edges : int
    """

    problem: object
    edges: int
    mapping: object
    _index: dict

    def lcp(self):
        """The LCP of the mapping (``x = A* y + B*``)."""
        return self.mapping.lcp()

    def physics(self, x, y) -> dict:
        """Reactions, accelerations and modes of a solution ``(x, y)`` (floats).

        Returns a dict with ``reactions`` (k), ``tangential`` (m, 2),
        ``gap_accelerations`` (k), ``tangential_accelerations`` (m, 2), ``modes`` (per
        contact: "open", "closed", "stick", "slip") and ``directions`` (contact -> unit
        a_t of slipping contacts).
        """
        prob, idx = self.problem, self._index
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        N = np.array([y[idx["N"][j]] if prob.kinds[j] == "unilateral"
                      else x[idx["N"][j]] - y[idx["N"][j]] for j in range(prob.k)])
        T = np.zeros((prob.m, 2))
        for u in range(prob.m):
            for col, e in zip(idx["beta"][u], self._edges(), strict=True):
                T[u] += y[col] * e
        W, H, c = prob.floats()
        a = W @ np.concatenate([N, T.reshape(-1)]) + H @ np.abs(N) + c
        gdd = np.where([kd == "unilateral" for kd in prob.kinds], a[:prob.k], 0.0)
        at = a[prob.k:].reshape(prob.m, 2)
        scale = max(1.0, float(np.abs(a).max(initial=0)))
        modes, directions = [], {}
        for j in range(prob.k):
            if j in prob.sticking:
                u = prob.sticking.index(j)
                if abs(N[j]) <= 1e-12 * scale:
                    modes.append("open")
                elif np.linalg.norm(at[u]) <= 1e-9 * scale:
                    modes.append("stick")
                else:
                    modes.append("slip")
                    directions[j] = at[u] / np.linalg.norm(at[u])
            else:
                modes.append("open" if prob.kinds[j] == "unilateral" and N[j] <= 1e-12 * scale
                             else "closed")
        return {"reactions": N, "tangential": T, "gap_accelerations": gdd,
                "tangential_accelerations": at, "modes": tuple(modes),
                "directions": directions}

    def _edges(self):
        return _generators(self.edges)


def _generators(d: int) -> list:
    """The d unit edges; exact zeros where the angle is a multiple of pi/2 (degeneracy)."""
    out = []
    for i in range(d):
        e = np.array([math.cos(2 * math.pi * i / d), math.sin(2 * math.pi * i / d)])
        e[np.abs(e) < 1e-15] = 0.0
        out.append(e)
    return out


def pyramid_mapping(prob, edges: int) -> Pyramid:
    """The pyramid approximation with ``edges`` generators per sticking contact (module notes).

    Parameters
    ----------
    prob : ConeProblem
    edges : int
        d >= 3.

    Returns
    -------
    Pyramid
    """
    from ..lcp.data import DefiningMapping
    from ._cone_data import ConeProblem

    if not isinstance(prob, ConeProblem):
        raise ProblemError(f"prob must be a ConeProblem, got {type(prob).__name__}")
    d = iv.integer("edges", edges, minimum=3)
    W, H, c = prob.floats()
    k, m = prob.k, prob.m
    E = _generators(d)
    names, index = [], {"N": {}, "beta": [], "lambda": []}
    for j in range(k):
        index["N"][j] = len(names)
        names.append(prob.names[j])
    for u, j in enumerate(prob.sticking):
        index["beta"].append([])
        for i in range(d):
            index["beta"][u].append(len(names))
            names.append(f"{prob.names[j]}.e{i}")
        index["lambda"].append(len(names))
        names.append(f"{prob.names[j]}.lambda")
    P = len(names)
    # r = (N, T) and |N| as linear maps of z = (x, y) (2P entries)
    R = np.zeros((k + 2 * m, 2 * P))
    absN = np.zeros((k, 2 * P))
    for j in range(k):
        p = index["N"][j]
        if prob.kinds[j] == "unilateral":
            R[j, P + p] = 1.0
            absN[j, P + p] = 1.0
        else:
            R[j, p], R[j, P + p] = 1.0, -1.0
            absN[j, p], absN[j, P + p] = 1.0, 1.0
    for u in range(m):
        for col, e in zip(index["beta"][u], E, strict=True):
            R[k + 2 * u:k + 2 * u + 2, P + col] = e
    acc = W @ R + H @ absN  # a = acc z + c
    rows, rhs = np.zeros((P, 2 * P)), np.zeros(P)
    for j in range(k):
        p = index["N"][j]
        if prob.kinds[j] == "unilateral":  # x = gdd
            rows[p] = -acc[j]
            rows[p, p] += 1.0
        else:  # 0 = gdd
            rows[p] = -acc[j]
        rhs[p] = c[j]
    for u, j in enumerate(prob.sticking):
        t = slice(k + 2 * u, k + 2 * u + 2)
        lam = index["lambda"][u]
        for col, e in zip(index["beta"][u], E, strict=True):  # x = lambda + e . a_t
            rows[col] = -(e @ acc[t])
            rows[col, col] += 1.0
            rows[col, P + lam] -= 1.0
            rhs[col] = e @ c[t]
        mu = float(prob.mu[u])  # x = mu |N| - sum beta
        rows[lam] = -mu * absN[j]
        rows[lam, lam] += 1.0
        for col in index["beta"][u]:
            rows[lam, P + col] += 1.0
    A1, A2 = rows[:, :P], -rows[:, P:]
    mapping = DefiningMapping(A1, A2, rhs, pairs=tuple(names))
    return Pyramid(prob, d, mapping, index)
