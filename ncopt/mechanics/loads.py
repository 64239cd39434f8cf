"""The physical load space: the loads B of (2.3) that applied forces produce.

Applied generalized forces Q enter the generalized contact space
(:mod:`ncopt.mechanics.reduction`) only through

    c = Jf C^-1 (Q - h) + bias,   Jf = [J; T_K],   bias = (Jdot qdot, Tdot_K qdot),

so as Q ranges over R^n, c ranges over the span of the columns of Jf shifted by the
bias (``u = C^-1 (Q - h)`` is any vector).  Mapped to (2.3) -- the rows that stay, minus
the Schur complement of the eliminated contacts, 0 on the ``kappa`` rows of sticking
contacts -- these give the physical load space ``B = V t``, t in R^d, with the bias as a
basis vector of positive coefficient when it is not in the span of the others.

Friction laws with breakpoints (:mod:`ncopt.mechanics.friction`) put their breakpoints
N_b into the loads of their pairs, whatever the forces: the loads are the affine family
``B = V_J t + B0`` with ``B0 = (bias, N*)``.  Since the mapping is positively
homogeneous, the solutions at ``s (V_J t + B0)``, s > 0, are s times those at
``V_J t + B0``: the family is the open half-space of ``span(V_J, B0)`` where the
coefficient of ``B0`` is positive, and ``B0`` is always a basis vector (its breakpoint
rows are not 0, those of V_J are), taken as the bias is.

The problem's criterion for sticking contacts ("one solution for every applied force",
:class:`ncopt.lcp.view.Criterion`) ranges over exactly these loads.  Computed exactly,
from the exact reduction (:meth:`ncopt.ContactProblem.space` with ``EXACT``).

References
----------
Ivanov (2003), (1.4), (2.3); Pfeiffer and Glocker (1996), ch. 5.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._common import validate as iv
from ..errors import ProblemError
from ..lcp.arithmetic import EXACT

__all__ = ["LoadSpace", "load_space", "reduced_load", "load_family"]


@dataclass(frozen=True, eq=False)
class LoadSpace:
    """An exact basis of the loads B of (2.3) that applied forces produce.

    Attributes
    ----------
    basis : list of list of fmpq
        P rows (the mapping's rows) by d columns: ``B = basis t``.
    provenance : tuple of int
        Per basis vector, the column of ``[Jf, bias]`` it is (the last: the bias).
    columns : list of list of fmpq
        The exact columns of ``[Jf, bias]`` in contact space (k + s rows).
    problem : ContactProblem
    """

    basis: list
    provenance: tuple
    columns: list = field(repr=False)
    problem: object = field(repr=False)

    @property
    def dimension(self) -> int:
        return len(self.basis[0]) if self.basis else 0

    def load(self, t) -> list:
        """``B = V t`` exactly (t: rationals of any kind)."""
        import flint

        from ..lcp.exact import fmpq_of

        t = [fmpq_of(v) for v in t]
        return [sum((row[i] * t[i] for i in range(len(t))), flint.fmpq(0)) for row in self.basis]

    def forces(self, t):
        """Applied generalized forces Q (Fractions) that produce the load ``V t`` -- scaled
        by a positive factor when the bias is a basis vector --, exactly; None when no
        force does (a negative bias coefficient)."""
        import flint

        from ..lcp.exact import fmpq_of, to_fraction

        cols, provenance = self.columns, self.provenance
        m = self.problem.mechanics_in(EXACT)
        n = m["C"].shape[0]
        nb = len(cols[0]) - 1  # the last column of [Jf, bias] is the bias
        t = [fmpq_of(v) for v in t]
        if nb in provenance:
            tb = t[provenance.index(nb)]
            if tb <= 0:
                return None
            t = [v / tb for v in t]
        u = [flint.fmpq(0)] * n
        for b, j in enumerate(provenance):
            if j != nb:
                u[j] += t[b]
        if nb not in provenance and any(row[nb] != 0 for row in cols):
            # the bias lies in the span of the chosen columns: bias = sum beta_b col_b
            rows = len(cols)
            A = [[cols[i][j] for j in provenance] for i in range(rows)]
            pick = []
            for i in range(rows):
                trial = pick + [i]
                if flint.fmpq_mat(len(trial), len(provenance),
                                  [A[r][c] for r in trial for c in range(len(provenance))]
                                  ).rank() == len(trial):
                    pick = trial
            sq = flint.fmpq_mat(len(pick), len(provenance),
                                [A[r][c] for r in pick for c in range(len(provenance))])
            beta = sq.solve(flint.fmpq_mat(len(pick), 1, [cols[r][nb] for r in pick]))
            for b, j in enumerate(provenance):
                u[j] -= beta[b, 0]
        # Q = C u + h
        C, h = m["C"], m["h"]
        return tuple(to_fraction(h[i] + sum((C[i, j] * u[j] for j in range(n)), flint.fmpq(0)))
                     for i in range(n))


def load_space(prob) -> LoadSpace:
    """The :class:`LoadSpace` of a contact problem with mechanics (module notes)."""
    import flint

    m = prob.mechanics_in(EXACT)
    k, K = prob.k, list(prob.sticking)
    rows = k + len(K)
    Jf = np.concatenate([m["J"], m["T"][K]]) if K else m["J"]
    bias = np.concatenate([m["Jdot_qdot"], m["Tdot_qdot"][K]])
    cols = np.concatenate([Jf, bias[:, None]], axis=1).tolist()
    basis, provenance = [], []  # independent columns of [Jf, bias]
    for j in range(len(cols[0])):
        cand = basis + [[cols[i][j] for i in range(rows)]]
        if flint.fmpq_mat(rows, len(cand), [c[i] for i in range(rows) for c in cand]).rank() \
                == len(cand):
            basis = cand
            provenance.append(j)
        if len(basis) == rows:
            break
    nbias = len(cols[0]) - 1
    breaks = prob.breaks(EXACT)
    if breaks is not None and nbias not in provenance:
        # the breakpoints make the offset independent (module notes)
        basis.append([cols[i][nbias] for i in range(rows)])
        provenance.append(nbias)
    # c -> B: keep the rows that stay, Schur complement of the eliminated ones
    E = list(prob.eliminated)
    keep = [j for j in range(k) if j not in E] + list(range(k, rows))
    W = prob.space(EXACT)[0]
    nR = len(keep) - len(K)
    P = len(prob.pair_roles)
    V = EXACT.zeros((P, len(basis)))
    if basis:
        Bc = EXACT.array(basis).T  # rows x d
        red = Bc[keep]
        if E:
            red = red - EXACT.matmul(W[np.ix_(keep, E)], EXACT.solve(W[np.ix_(E, E)], Bc[E]))
        V[:nR] = red[:nR]
        V[nR:nR + 2 * len(K):2] = red[nR:]  # aT rows (t+); the kappa rows carry no load
    if breaks is not None:  # the offset's breakpoint rows: N_b
        V[nR + 2 * len(K):, provenance.index(nbias)] = breaks.normal[0]
    return LoadSpace(basis=V.tolist(), provenance=tuple(provenance), columns=cols,
                     problem=prob)


# -- loads in floats: the right-hand side B of a contact-space term, load families ----------
def reduced_load(prob, c) -> np.ndarray:
    """:meth:`ncopt.ContactProblem.reduced_load`: B of (2.3) for a contact-space term c."""
    s = len(prob.sticking)
    c = iv.real_vector("c", c)
    if c.shape[0] not in (prob.k, prob.k + s):
        raise ProblemError(f"c must have {prob.k} entries" + (f" or {prob.k + s}" if s else "")
                           + f", got {c.shape[0]}")
    if c.shape[0] == prob.k and s:
        c = np.concatenate([c, np.zeros(s)])
    k, E = prob.k, list(prob.eliminated)
    keep = [j for j in range(k) if j not in E] + list(range(k, k + s))
    W = prob.space()[0]
    red = c[keep]
    if E:
        red = red - W[np.ix_(keep, E)] @ np.linalg.solve(W[np.ix_(E, E)], c[E])
    nR = len(keep) - s
    B = np.zeros(len(prob.pair_roles))
    B[:nR] = red[:nR]
    B[nR:nR + 2 * s:2] = red[nR:]  # aT rows (t+); the t- rows (and breakpoints) carry none
    return B


def load_family(prob, vary, *, exact: bool = False) -> tuple:
    """:meth:`ncopt.ContactProblem.load_family`: ``(q0, D)`` of the loads of (3.2).

    ``exact=True`` returns ``(q0, D, exact_q0, exact_D)`` with the exact values as well
    (fmpq lists; ``exact_D`` by column): two directions that differ below the float
    resolution (mu = 1e150 at phi = 1e-12) round to parallel float columns, but the
    family of the exact columns is the plane."""
    vary = (vary,) if isinstance(vary, str) else tuple(vary)
    for name in vary:
        if name not in prob.load_directions:
            known = ", ".join(prob.load_directions) or "none"
            raise ProblemError(f"vary names {name!r}, which is not a load parameter of "
                               f"this problem (load parameters: {known})")
    if prob.sticking and vary and "loads" not in prob.tangential:
        raise ProblemError("this problem has sticking contacts, and its scene gives the "
                           "load directions of the normal rows only (pass load_forces "
                           "to from_mechanics_values): the tangent rows are unknown")
    import flint

    from ..lcp.exact import fmpq_of, fractions_to_float

    lcp = prob.lcp()
    # A1^-1 d exactly, then rounded: the float A1 can be singular to working precision
    # where the exact one is not (mu = 1e150 at phi = 1e-12: LinAlgError), and the
    # family must be the one of the exact M = A1^-1 A2 that the analysis decides
    A1 = prob.mapping().exact.A1
    kk = A1.shape[0]
    A1 = flint.fmpq_mat(kk, kk, [v for row in A1.entries for v in row])
    cols, exact_cols = [], []
    for n in vary:
        d = prob.load_directions[n]
        if prob.sticking:
            d = np.concatenate([d, prob.tangential["loads"][n]])
        x = A1.solve(flint.fmpq_mat(kk, 1, [fmpq_of(v) for v in reduced_load(prob, d)]))
        exact_cols.append([x[i, 0] for i in range(kk)])
        cols.append(fractions_to_float(exact_cols[-1]))
    D = np.column_stack(cols) if vary else np.zeros((lcp.k, 0))
    if exact:
        return lcp.q, D, list(lcp.exact[1]), exact_cols
    return lcp.q, D
