"""Every solution of (2.3) when every complementary basis is singular, exactly.

Such a mapping ``A1 x - A2 y = B`` has no LCP form in any basis (each choice of
columns, ``A1 e_i`` or ``-A2 e_i``, is linearly dependent), so no LCP method applies.
Its solutions are still the union, over the 2^k supports a, of the polyhedra

    P_a = { lam >= 0 : B_a lam = B },   column i of B_a = A1 e_i (i not in a), -A2 e_i (i in a),

with ``x_i = lam_i`` off a and ``y_i = lam_i`` on it (the complementary cones of
:mod:`ncopt.analysis.cones` in the B-plane).  Each ``P_a`` is empty, one point or
infinite (convex); exact rational LPs (:func:`ncopt.lcp.exact_lp.minimize`) decide
which: it is one point iff every ``lam_i`` has equal minimum and maximum over it.
Points shared by several supports (a pair with ``x_i = y_i = 0``) are one solution.
So the count is exact: ``math.inf`` as soon as one ``P_a`` is infinite, else the
number of distinct points.  Cost: 2^k feasibility LPs and up to ``2 k`` more per
nonempty support.

References
----------
A. P. Ivanov, PMM 67 (2003), (2.3); K. G. Murty (1988), ch. 3 (complementary cones).
"""

from __future__ import annotations

import time
from fractions import Fraction

from ..errors import OptionError, ProblemError

__all__ = ["solve_all_singular", "MAX_K"]

#: Above this k the 2^k supports are not enumerated (the result would take too long).
MAX_K = 16


def _polyhedron(cols, B, deadline):
    """``(point or None, infinite)`` of ``{lam >= 0 : sum_i lam_i cols[i] = B}``."""
    from ..lcp.exact_lp import minimize

    k = len(cols)
    A = [[cols[j][i] for j in range(k)] for i in range(len(B))]
    zero = [0] * k
    first = minimize(zero, A, B, deadline=deadline)
    if first.status == "infeasible":
        return None, False
    point = first.x
    for i in range(k):
        for s in (1, -1):
            c = list(zero)
            c[i] = s
            res = minimize(c, A, B, deadline=deadline)
            if res.status == "unbounded" or res.x[i] != point[i]:
                return point, True
    return point, False


def solve_all_singular(view, method: str, options: dict):
    """:func:`ncopt.solve` of a mapping whose every complementary basis is singular
    (``view.all_bases_singular``): the exact enumeration of the module notes.

    Parameters
    ----------
    view : ProblemView
    method : str
        ``"auto"`` or ``"enumerate"`` (the only complete method without an LCP form);
        any other raises OptionError.
    options : dict
        ``time_limit`` (seconds, validated) only.

    Returns
    -------
    Solutions
        ``complete`` True (a proof) unless the time limit stopped it, ``degenerate``
        True, status ``CONTINUUM`` (count ``math.inf``), ``SOLVED`` or
        ``NO_SOLUTION``; ``lcp`` None (there is none).  A continuum's solutions are
        one point of each infinite ``P_a``; its pieces are not described.
    """
    from .._common.deadline import Deadline, TimeLimitReached
    from ..lcp.exact import fractions_to_float, out_of_float_range, to_fraction
    from .results import Physics, Solution, Solutions, Status

    k = view.k
    if method not in ("auto", "enumerate"):
        raise OptionError(f"method {method!r} needs an LCP form, but every complementary "
                          "basis of the defining mapping (A1, A2) is singular; use "
                          "method='enumerate' (or 'auto'), which solves (2.3) support by "
                          "support")
    extra = set(options) - {"time_limit"}
    if extra:
        raise OptionError(f"unknown option {sorted(extra)[0]!r} for method 'enumerate' on a "
                          "mapping whose every complementary basis is singular; it takes: "
                          "time_limit")
    if k > MAX_K:
        raise ProblemError(f"obj has k = {k} pairs and every complementary basis is "
                           f"singular: solving it enumerates the 2^k supports, supported "
                           f"for k <= {MAX_K}")
    t0 = time.perf_counter()
    deadline = Deadline(options.get("time_limit"))
    dm, problem = view.mapping, view.contact
    ex = dm.exact
    A1 = [[to_fraction(v) for v in row] for row in ex.A1.entries]
    A2 = [[to_fraction(v) for v in row] for row in ex.A2.entries]
    B = [to_fraction(v) for v in ex.B]
    points: dict = {}
    continuum, stopped = False, False
    try:
        for mask in range(1 << k):
            on = [(mask >> i) & 1 for i in range(k)]
            cols = [[-A2[r][i] for r in range(k)] if on[i] else [A1[r][i] for r in range(k)]
                    for i in range(k)]
            point, infinite = _polyhedron(cols, B, deadline)
            if point is None:
                continue
            lam = [to_fraction(v) for v in point]
            x = tuple(lam[i] if not on[i] else Fraction(0) for i in range(k))
            y = tuple(lam[i] if on[i] else Fraction(0) for i in range(k))
            points[(y, x)] = points.get((y, x), False) or infinite
            continuum = continuum or infinite
    except TimeLimitReached:
        stopped = True
    sols = []
    for (ey, ex_), on_continuum in sorted(points.items()):
        x, y = fractions_to_float(ex_) + 0.0, fractions_to_float(ey) + 0.0
        out = out_of_float_range(ex_) or out_of_float_range(ey)
        residual = 0.0 if out else dm.residual(x, y)
        physics = None
        if problem is not None:
            floats = problem.physical(x, y, exact=(ex_, ey))
            physics = Physics(**floats)
            if not out:
                residual = max(residual, problem.residual(
                    floats["reactions"], floats["gap_accelerations"],
                    floats["accelerations"], floats["tangential_reactions"]))
        sols.append(Solution(z=y, w=x, index=None, exact=ey, exact_w=ex_, x=x, y=y,
                             degenerate=any(a == 0 and b == 0 for a, b in zip(ex_, ey,
                                                                              strict=True)),
                             residual=residual, pattern=tuple(i for i in range(k) if ey[i]),
                             continuum=on_continuum, out_of_range=out, physics=physics))
    status = Status.of(bool(sols), stopped=stopped, continuum=continuum)
    why = ("every complementary basis of (2.3) is singular: solved support by support "
           f"(2^{k} exact LPs and their bounds)")
    info = {"supports": 1 << k, "note": why}
    if stopped:
        info["message"] = f"{why}; stopped by time_limit = {deadline.time_limit:g} s"
    if continuum:
        info["pieces"] = {"message": "not described (no LCP form to describe them in); "
                                     "each listed solution lies on a continuum or is "
                                     "isolated, see Solution.continuum"}
    return Solutions(problem=view.source, lcp=None, method="enumerate", status=status,
                     solutions=tuple(sols), complete=not stopped, degenerate=True,
                     time=time.perf_counter() - t0, info=info,
                     pieces_complete=not continuum and not stopped)
