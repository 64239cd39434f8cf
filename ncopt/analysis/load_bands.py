"""Solution counts along one load parameter, exactly: the folds and the bands between them.

For a contact problem and one of its load parameters s (a force, a moment, gravity), the
right-hand side of (2.3) moves on a line ``B(s) = B + (s - s0) dB``.  Every solution lies
in one complementary basis (columns of A1 for the basic x's, of -A2 for the basic y's);
where that basis matrix M is nonsingular its solution ``v(s) = M^-1 B(s)`` is affine in s
and exists while ``v(s) >= 0``, so the count can change only where a component of some
``v(s)`` vanishes.  These finitely many values, computed exactly, cut the line into open
bands of constant count; each band is counted exactly (:func:`ncopt.solvers.physical.
physical_solutions`, one rational point per band), and the values where the count changes
are the folds.  With friction laws whose force falls with the load
(:class:`ncopt.FrictionLaw`) this is the seed's Fig. 2 (Remark 2), dash-dot line: two
folds, three solutions between them; for Coulomb's law above the Painleve threshold, one
fold at the origin.

Complete and exact for the problem's exact mapping; the load direction dB/ds is the
exact mechanics' (a scene's problem), or for a problem whose data are floats the float
direction at its exact binary value; 2^P bases, so for small P (``max_pairs``).

References
----------
Ivanov (2003), Fig. 2, Remark 2, Proposition 1.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from ..errors import OptionError, ProblemError

__all__ = ["LoadBands", "load_bands"]


@dataclass(frozen=True, kw_only=True)
class LoadBands:
    """Solution counts of a contact problem along one load parameter.

    Attributes
    ----------
    parameter : str
        The load parameter s.
    cuts : tuple of Fraction
        The values of s, increasing, where the count changes or differs at the value
        itself; the count is constant on each open interval between them.
    counts : tuple of int or float
        ``len(cuts) + 1`` counts: below the first cut, between cuts, above the last
        (``math.inf`` for a continuum).
    at_cuts : tuple of int or float
        The count at each cut itself.
    folds : tuple of Fraction
        The cuts where the count changes.
    """

    parameter: str
    cuts: tuple
    counts: tuple
    at_cuts: tuple
    problem: object = field(default=None, repr=False)

    @property
    def folds(self) -> tuple:
        return tuple(c for i, c in enumerate(self.cuts)
                     if self.counts[i] != self.counts[i + 1])

    def bands(self, count) -> tuple:
        """The open intervals ``(lo, hi)`` of s with ``count`` solutions (None: unbounded),
        adjacent bands merged."""
        edges = [None] + list(self.cuts) + [None]
        out = []
        for i, c in enumerate(self.counts):
            if c != count:
                continue
            lo, hi = edges[i], edges[i + 1]
            if out and out[-1][1] == lo and self.at_cuts[i - 1] == count:
                lo = out.pop()[0]
            out.append((lo, hi))
        return tuple(out)

    def count(self, s) -> int:
        """The count at s (exact comparison with the cuts)."""
        s = Fraction(s)
        for i, c in enumerate(self.cuts):
            if s < c:
                return self.counts[i]
            if s == c:
                return self.at_cuts[i]
        return self.counts[-1]

    def summary(self) -> str:
        parts = []
        edges = ["-inf"] + [f"{float(c):.6g}" for c in self.cuts] + ["+inf"]
        for i, c in enumerate(self.counts):
            parts.append(f"({edges[i]}, {edges[i + 1]}): {c}")
        return (f"solutions along {self.parameter}: " + "; ".join(parts)
                + f"; folds at {', '.join(f'{float(f):.6g}' for f in self.folds) or 'none'}")


def load_bands(prob, parameter: str, *, max_pairs: int = 12) -> LoadBands:
    """The exact solution counts of ``prob`` as its load parameter ``parameter`` varies.

    Parameters
    ----------
    prob : ContactProblem
        With the load parameter in ``prob.load_directions`` (a scene's ``loads``).
    parameter : str
    max_pairs : int
        Refuse problems with more pairs (2^P bases are visited).

    Examples
    --------
    The rod with a friction force of slope 2 up to N = 3 and 0.5 beyond, pulled by Y:

    >>> import ncopt
    >>> rod = ncopt.load_scene("problems/painleve_rod.py", law="falling")
    >>> lb = load_bands(rod.problem(theta=0.8, mu=2.0, mu1=0.5, N1=3.0, g=0.0), "Y")
    >>> lb.counts, [round(float(f), 4) for f in lb.folds]
    ((1, 3, 1), [0.0, 1.6276])
    """
    from ..lcp.exact import fmpq_of
    from ..solvers.physical import physical_solutions

    if parameter not in prob.load_directions:
        known = ", ".join(prob.load_directions) or "none"
        raise OptionError(f"parameter {parameter!r} is not a load parameter of this problem "
                          f"(load parameters: {known})")
    P = len(prob.pair_roles)
    if P > max_pairs:
        raise OptionError(f"the problem has {P} pairs; load_bands visits 2^P bases "
                          f"(max_pairs={max_pairs})")
    import flint

    exact = prob.mapping().exact
    A1, A2 = exact.A1.entries, exact.A2.entries
    B0 = [fmpq_of(v) for v in exact.B]
    d = prob.load_directions[parameter]
    if prob.sticking:
        if "loads" not in prob.tangential:
            raise ProblemError("the tangent rows' load directions are unknown for this problem")
        d = np.concatenate([d, prob.tangential["loads"][parameter]])
    exact = _exact_direction(prob, parameter)
    if exact is None:  # the floats are the data: their direction, at its exact binary value
        s0 = fmpq_of(float(prob.parameters[parameter]))
        dB = [fmpq_of(v) for v in prob.reduced_load(d)]
    else:  # B0 is the exact mechanism's at the value given (a Fraction stays exact)
        s0, dB = exact
    cuts = set()
    for basis in itertools.product((False, True), repeat=P):
        M = flint.fmpq_mat(P, P, [(-A2[i][j] if basis[j] else A1[i][j])
                                  for i in range(P) for j in range(P)])
        if M.det() == 0:
            continue
        v0 = M.solve(flint.fmpq_mat(P, 1, B0))
        v1 = M.solve(flint.fmpq_mat(P, 1, dB))
        for i in range(P):
            if v1[i, 0] != 0:
                cuts.add(s0 - v0[i, 0] / v1[i, 0])
    cuts = sorted(cuts)

    def count_at(s):
        B = [b + (s - s0) * e for b, e in zip(B0, dB, strict=True)]
        return physical_solutions(prob, B, ranges=False).count

    probes = ([cuts[0] - 1] if cuts else [flint.fmpq(0)]) + \
        [(a + b) / 2 for a, b in zip(cuts, cuts[1:], strict=False)] + \
        ([cuts[-1] + 1] if cuts else [])
    counts = [_plain(count_at(s)) for s in probes]
    at_cuts = [_plain(count_at(c)) for c in cuts]
    # keep the cuts where something happens (a basis solution meeting a facet need not
    # change the count)
    keep = [i for i in range(len(cuts))
            if not counts[i] == counts[i + 1] == at_cuts[i]]
    counts = tuple([counts[0]] + [counts[i + 1] for i in keep])
    cuts, at_cuts = [cuts[i] for i in keep], tuple(at_cuts[i] for i in keep)
    return LoadBands(parameter=parameter, cuts=tuple(Fraction(int(c.p), int(c.q)) for c in cuts),
                     counts=counts, at_cuts=at_cuts, problem=prob)


def _exact_direction(prob, parameter):
    """``(s0, dB/ds)`` of the problem's exact data -- the parameter's exact value (the
    float's binary value, or the Fraction given) and the direction --, or None when its
    data are its floats.

    The float direction ``J C^-1 dQ/ds`` is rounded: ``B0 + (s - s0) dB`` would then not
    be the exact problem at s, and the cuts would move with s0 (a fold at 0 reported
    at 1/9007199254740993).  The loads enter Q affinely, so ``dQ/ds = (Q(s1) - Q(s0)) /
    (s1 - s0)`` from the exact mechanics at a second value s1; then ``dc = [J; T_K] C^-1
    dQ/ds`` and B as :func:`ncopt.mechanics.loads.reduced_load` forms it, exactly."""
    from ..lcp.arithmetic import EXACT
    from ..lcp.exact import fmpq_of
    from ..mechanics.rigorous_scene import ExactMechanics

    em = getattr(prob, "exact_mechanics", None)
    if em is None or prob.mechanics is None or prob.exactness not in ("exact", "enclosed"):
        return None
    names = list(prob.parameters)
    inputs = list(em.inputs)
    # (an exact input is a float or a Fraction; the problem's parameter is its float)
    if len(names) != len(inputs) or any(float(prob.parameters[n]) != float(v)
                                        for n, v in zip(names, inputs, strict=True)):
        return None  # the parameter vector's order is not the parameters' (not a scene's)
    i = names.index(parameter)
    s0 = inputs[i]
    f0 = float(s0)
    s1 = f0 + 1.0 if f0 + 1.0 != f0 else 2.0 * f0  # any other value: Q is affine in s
    inputs[i] = s1
    floats = prob.mechanics
    m0 = prob.mechanics_in(EXACT)
    m1 = ExactMechanics(em.function, inputs).mechanics_in(EXACT, floats)
    ds = fmpq_of(s1) - fmpq_of(s0)
    dQ = (m1["Q"] - m0["Q"]) / ds
    K = list(prob.sticking)
    Jf = np.concatenate([m0["J"], m0["T"][K]]) if K else m0["J"]
    dc = EXACT.matmul(Jf, EXACT.solve(m0["C"], dQ[:, None]))[:, 0]
    k, E = prob.k, list(prob.eliminated)
    keep = [j for j in range(k) if j not in E] + list(range(k, k + len(K)))
    red = dc[keep]
    if E:
        W = prob.space(EXACT)[0]
        red = red - EXACT.matmul(W[np.ix_(keep, E)],
                                 EXACT.solve(W[np.ix_(E, E)], dc[E][:, None]))[:, 0]
    nR = len(keep) - len(K)
    B = EXACT.zeros(len(prob.pair_roles))
    B[:nR] = red[:nR]
    B[nR:nR + 2 * len(K):2] = red[nR:]  # aT rows (t+); t- and breakpoint rows carry none
    return fmpq_of(s0), [fmpq_of(v) for v in B]


def _plain(c):
    return c if c == np.inf else int(c)
