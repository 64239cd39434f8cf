"""Thresholds: where along a parameter the applicable criterion changes (issue 19).

:func:`thresholds` returns every point of an interval of one parameter (or of several
varied together) where the criterion of the scene's problem changes -- Proposition 1's
P-matrix criterion (a unique solution for every load) for sliding contacts, the
physical criterion (one solution for every applied force) with sticking contacts or
friction laws with breakpoints --
each as a certified bracket ``(low, high)`` with the verdicts on both sides, decided for
the exact mechanism at those parameter values (:attr:`ncopt.ContactProblem.exactness`).

Two ways:

* **polynomial** -- the parameter is a friction coefficient of sliding contacts (it
  enters only ``mu`` of the mechanics, affinely, which CasADi checks), and the graph is
  rational at the other values.  Then ``D = diag(mu_j sign v_j)`` and ``H = -J C^-1 T^T D``
  are affine in it, so are A1 and A2 of (2.3), and every complementary basis
  determinant ``p_S = det Bs(S)`` is a polynomial of degree <= k.  Each is
  interpolated exactly from its values at k + 1 parameter values (exact rationals) and
  checked at one more; its real roots are isolated by python-flint
  (``fmpz_poly.complex_roots``, Arb balls around each root) and refined to the asked
  relative width.  Proposition 1: A* is P iff ``(-1)^|S| p_S / p_0 > 0`` for every S
  (see :mod:`ncopt.mechanics.rigorous_decisions`), so the criterion can change only at
  these roots and is decided exactly on each open interval between them (at a rational
  point) and at the roots themselves (a zero minor: not P).  The thresholds are exact
  real algebraic numbers (the polynomial and an isolating ball); ``complete`` is True:
  every change in the interval is listed.
* **bisection** -- otherwise (theta of a rod, sticking contacts, friction laws with
  breakpoints): the verdict of :func:`ncopt.certify` (exact, or confirmed on
  enclosures) on a grid of floats, then bisection over floats of every cell whose ends
  differ, until the bracket's relative width is at most ``rel_width``; both ends'
  verdicts are proven.  Two changes closer
  than the grid's spacing can be missed: ``complete`` is False and ``reason`` says so.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import OptionError, SceneError

__all__ = ["Threshold", "Thresholds", "thresholds"]

#: The largest number of pairs for the polynomial way (2^k basis determinants).
MAX_POLY_K = 10


@dataclass(frozen=True, kw_only=True)
class Threshold:
    """One point where the criterion changes.

    Attributes
    ----------
    low, high : float
        A certified bracket: the change lies in ``[low, high]``.
    criterion : str
        ``"P-matrix"`` or ``"physical"``.
    below, above : bool or None
        The criterion's verdict just below and just above (True: a unique solution
        for every load / applied force).
    at : bool or None
        The verdict at the point itself when it is known exactly (polynomial way).
    polynomial : tuple of int or None
        The integer coefficients (constant first) of a polynomial whose root it is
        (polynomial way): the threshold is an exact real algebraic number.
    method : str
        ``"polynomial"`` or ``"bisection"``.
    """

    low: float
    high: float
    criterion: str
    below: bool | None
    above: bool | None
    at: bool | None = None
    polynomial: tuple[int, ...] | None = field(default=None, repr=False)
    method: str = "bisection"

    @property
    def value(self) -> float:
        return 0.5 * (self.low + self.high)

    @property
    def relative_width(self) -> float:
        return (self.high - self.low) / max(abs(self.low), abs(self.high), 1e-300)


@dataclass(frozen=True, kw_only=True)
class Thresholds:
    """The result of :func:`thresholds`.

    Attributes
    ----------
    scene : str
    parameter : tuple of str
        The parameters varied (together, to the same value).
    interval : (float, float)
    points : tuple of Threshold
    complete : bool
        Every change in the interval is listed (proven by the polynomial way).
    reason : str
    values : dict
        The other parameters' values.
    """

    scene: str
    parameter: tuple[str, ...]
    interval: tuple[float, float]
    points: tuple[Threshold, ...]
    complete: bool
    reason: str
    values: dict = field(default_factory=dict)

    def __iter__(self):
        return iter(self.points)

    def __len__(self) -> int:
        return len(self.points)

    def summary(self) -> str:
        name = ", ".join(self.parameter)
        lines = [f"{self.scene}: {len(self.points)} threshold(s) of {name} in "
                 f"[{self.interval[0]:g}, {self.interval[1]:g}] ({self.reason})"]
        word = {True: "unique", False: "not unique", None: "undecided"}
        for t in self.points:
            lines.append(f"  {name} in [{t.low!r}, {t.high!r}] ({t.criterion}, {t.method}): "
                         f"{word[t.below]} below, {word[t.above]} above")
        return "\n".join(lines)


def _verdict(scene, names, value, values):
    """(criterion, is_p) of the scene's problem at ``value`` (certify: exact, or confirmed
    on enclosures; None when undecided)."""
    from ..lcp.view import Criterion
    from .certificates import certify

    prob = scene.problem(**{**values, **{n: value for n in names}})
    cert = certify(prob)
    # the certificate's own criterion: physical with sticking contacts and with friction
    # laws that have breakpoints (their pairs' loads are constants)
    criterion = "physical" if cert.criterion is Criterion.PHYSICAL else "P-matrix"
    return criterion, cert.is_p


def _physical(prob) -> bool:
    """The problem's criterion is the physical one (sticking contacts, or friction laws
    with breakpoints: the LCP's loads are then not all physical, and its P-matrix
    property is not the answer -- a friction law's breakpoint pairs taken in any order
    are other laws)."""
    from ..lcp.view import Criterion

    return prob.problem_view().criterion is Criterion.PHYSICAL


def _scene(scene):
    """A Scene, or the one a scene file defines (as :func:`ncopt.sweep` takes them)."""
    import os

    from ..mechanics.scene import Scene
    from ..mechanics.scene_files import load_scene

    if isinstance(scene, str | os.PathLike):
        scene = load_scene(scene)
    if not isinstance(scene, Scene):
        raise SceneError(f"scene must be an ncopt.Scene or a scene file, "
                         f"got {type(scene).__name__}")
    return scene


def thresholds(scene, parameter, interval, *, samples: int = 65, rel_width: float = 1e-12,
               time_limit: float | None = None, **values) -> Thresholds:
    """Every point of ``interval`` where the criterion of ``scene``'s problem changes.

    Parameters
    ----------
    scene : Scene, str or os.PathLike
        The scene, or its file (:func:`ncopt.load_scene`).
    parameter : str or sequence of str
        The parameter varied; several names are varied together (one value for all,
        e.g. the friction coefficients of every foot).
    interval : (float, float)
        ``low < high``.
    samples : int
        Grid points of the bisection way (default 65).
    rel_width : float
        The largest relative width of a bracket (default 1e-12).
    time_limit : float, optional
        Seconds for the search; when reached, the brackets found so far are returned
        with ``complete=False`` and the reason.
    **values
        The other parameters (defaults otherwise).

    Returns
    -------
    Thresholds
        ``points`` in increasing order, each a certified bracket with the verdicts on
        both sides; ``complete`` True when the polynomial way proves the list complete.

    Examples
    --------
    >>> import ncopt, math
    >>> rod = ncopt.load_scene("problems/painleve_rod.py")              # doctest: +SKIP
    >>> t = ncopt.thresholds(rod, "mu", (0.5, 3), theta=math.atan(2))   # doctest: +SKIP
    >>> t.points[0].low < 4 / 3 < t.points[0].high                      # doctest: +SKIP
    True
    """
    scene = _scene(scene)
    names = (parameter,) if isinstance(parameter, str) else tuple(parameter)
    if not names or not all(isinstance(n, str) for n in names):
        raise OptionError(f"parameter must be a parameter name or a sequence of them, "
                          f"got {parameter!r}")
    known = scene.parameter_set.names
    for n in names:
        if n not in known:
            raise OptionError(f"parameter {n!r} is not a parameter of scene {scene.name!r} "
                              f"(parameters: {', '.join(known)})")
    try:
        lo, hi = (float(v) for v in interval)
    except (TypeError, ValueError, OverflowError):
        raise OptionError(f"interval must be two finite numbers (low, high), "
                          f"got {interval!r}"[:200]) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise OptionError(f"interval must have finite low < high, got {interval!r}")
    import numbers

    if isinstance(samples, bool) or not (isinstance(samples, numbers.Integral)
                                         and samples >= 2):
        raise OptionError(f"samples must be an integer >= 2, got {samples!r}")
    samples = int(samples)  # numpy integers too
    if not (isinstance(rel_width, float | int) and 0 < rel_width < 1):
        raise OptionError(f"rel_width must be in (0, 1), got {rel_width!r}")
    from .._common import validate as iv
    from .._common.deadline import Deadline, TimeLimitReached

    deadline = Deadline(iv.time_limit(time_limit))
    values = dict(values)
    try:
        points = _polynomial(scene, names, lo, hi, values, float(rel_width), deadline)
    except TimeLimitReached:
        return Thresholds(scene=scene.name, parameter=names, interval=(lo, hi), points=(),
                          complete=False, values=values,
                          reason=f"the time limit of {time_limit:g} s was reached")
    if points is not None:
        return Thresholds(scene=scene.name, parameter=names, interval=(lo, hi),
                          points=tuple(points), complete=True, values=values,
                          reason="polynomial dependence: every basis determinant's real "
                                 "roots, isolated exactly")
    points: list = []
    reason = (f"bisection from a grid of {samples} points: changes closer than its spacing "
              "may be missed")
    try:
        _bisection(scene, names, lo, hi, values, samples, float(rel_width), deadline, points)
    except TimeLimitReached:
        reason = (f"the time limit of {time_limit:g} s was reached: the brackets found "
                  f"before it ({reason})")
    points = _merged_at_undecided(points)
    return Thresholds(scene=scene.name, parameter=names, interval=(lo, hi), points=tuple(points),
                      complete=False, values=values, reason=reason)


# -- the bisection way -----------------------------------------------------------------
def _bisection(scene, names, lo, hi, values, samples, rel_width, deadline, out):
    """Append the brackets to ``out`` (so that a time limit keeps those found)."""
    grid = np.linspace(lo, hi, samples)
    verdicts = []
    for v in grid:
        deadline.check()
        verdicts.append(_verdict(scene, names, float(v), values))
    cells = [(float(grid[i]), verdicts[i], float(grid[i + 1]), verdicts[i + 1])
             for i in range(samples - 1)]
    while cells:
        a, va, b, vb = cells.pop(0)
        if va[1] == vb[1]:
            # the same verdict (a criterion's name may change: the disk at mu = 0 is
            # frictionless, P-matrix, and physical above; unique on both sides)
            continue
        # a bracket with an undecided end is half of one (see _merged_at_undecided)
        width = rel_width / 2 if None in (va[1], vb[1]) else rel_width
        while b - a > width * max(abs(a), abs(b)) and math.nextafter(a, b) < b:
            deadline.check()
            m = 0.5 * (a + b)
            vm = _verdict(scene, names, m, values)
            if vm[1] is None:  # at (or within rounding of) the change: both halves
                cells[:0] = [(a, va, m, vm), (m, vm, b, vb)]
                break
            if vm[1] == va[1]:
                a, va = m, vm
            else:
                b, vb = m, vm
        else:
            out.append(Threshold(low=a, high=b, criterion=va[0] if va[0] == vb[0] else
                                 f"{va[0]} -> {vb[0]}", below=va[1], above=vb[1]))


def _merged_at_undecided(points):
    """One threshold where the bisection stopped at an undecided point from both sides.

    A grid point (or midpoint) where certify cannot decide -- an enclosed graph exactly
    at its threshold, e.g. A* = 3 - 2 mu with a = sqrt(2) at mu = 1.5 -- ends two
    brackets, ``[x, m]`` (P below, undecided above) and ``[m, y]`` (undecided below, not
    P above): one change, not two (with nothing decided between them when the
    undecided points are several).  They become one bracket ``[x, y]`` with the proven
    verdicts on its sides and ``at`` None."""
    out: list = []
    for t in points:
        last = out[-1] if out else None
        if last is not None and last.above is None and t.below is None:
            out[-1] = Threshold(low=last.low, high=t.high, below=last.below, above=t.above,
                                at=None, criterion=last.criterion if last.criterion ==
                                t.criterion else f"{last.criterion} -> {t.criterion}")
            continue
        out.append(t)
    return out


# -- the polynomial way ----------------------------------------------------------------
def _affine_in(scene, names) -> bool:
    """The parameters enter the mechanics only through mu, affinely (friction)."""
    import casadi as ca

    from ..mechanics.reduction import MECHANICS_OUTPUTS

    fn = scene.mechanics_function()
    if fn is None:
        return False
    p = scene.parameter_set.vector()
    outs = fn(p) if isinstance(fn(p), list | tuple) else [fn(p)]
    sym = ca.vertcat(*[scene.parameter_set[n] for n in names])
    for label, out in zip(MECHANICS_OUTPUTS, outs, strict=False):
        if label in ("gap", "gap_rate", "q", "qdot"):
            if ca.depends_on(out, sym):
                return False
        elif label == "mu":
            if ca.depends_on(ca.jacobian(out, sym), sym):
                return False
        elif ca.depends_on(out, sym):
            return False
    return True


def _polynomial(scene, names, lo, hi, values, rel_width, deadline):
    """The thresholds by exact root isolation, or None when the way does not apply."""
    import flint

    from ..lcp.arithmetic import EXACT

    if not _affine_in(scene, names):
        return None
    probe = scene.problem(**{**values, **{n: lo for n in names}})
    if _physical(probe) or probe.exactness != "exact":
        return None
    try:
        k = probe.mapping().k
    except Exception:  # no pairs: nothing changes
        return []
    if k > MAX_POLY_K:
        return None
    # k + 2 distinct parameter values (floats, exact): k + 1 to interpolate, 1 to check
    nodes = [float(v) for v in np.linspace(lo, hi, k + 2)]
    subsets = [S for r in range(k + 1) for S in itertools.combinations(range(k), r)]
    dets = {S: [] for S in subsets}
    for v in nodes:
        deadline.check()
        prob = scene.problem(**{**values, **{n: v for n in names}})
        if _physical(prob) or prob.exactness != "exact" or prob.mapping().k != k:
            return None
        A1, A2, _ = prob.mapping().data(EXACT)
        for S in subsets:
            swap = np.zeros(k, dtype=bool)
            swap[list(S)] = True
            dets[S].append(EXACT.determinant(np.where(swap[None, :], -A2, A1)))
    xs = [flint.fmpq(*v.as_integer_ratio()) for v in nodes]
    polys = {}
    for S in subsets:
        poly = flint.fmpq_poly.interpolate(xs[:-1], dets[S][:-1]) if hasattr(
            flint.fmpq_poly, "interpolate") else _interpolate(xs[:-1], dets[S][:-1])
        if poly(xs[-1]) != dets[S][-1]:
            return None  # not a polynomial of degree <= k after all
        polys[S] = poly

    def is_p(x) -> bool:
        s0 = polys[()](x)
        if s0 == 0:
            return False
        return all((-1) ** len(S) * polys[S](x) * s0 > 0 for S in subsets if S)

    flo, fhi = flint.fmpq(*lo.as_integer_ratio()), flint.fmpq(*hi.as_integer_ratio())
    roots = []  # (low fmpq, high fmpq, integer polynomial): every real root, on the line
    for poly in polys.values():
        if poly == 0:
            continue
        for a, b in _real_roots(poly, flo, fhi, rel_width):
            roots.append((a, b, poly))
    roots.sort(key=lambda r: r[0])
    merged = []
    for a, b, poly in roots:  # the same root of several determinants: keep one bracket
        if merged and a <= merged[-1][1]:
            # overlapping brackets: their hull holds both roots (the intersection of two
            # brackets of distinct roots could hold neither)
            pa, pb, pp = merged[-1]
            merged[-1] = (min(pa, a), max(pb, b), pp)
            continue
        merged.append((a, b, poly))
    # the verdict between consecutive roots (and beyond the first and the last, so that
    # a threshold at an end of the interval has its true outer side)
    edges = ([merged[0][0] - 1] if merged else [flo]) + [x for a, b, _ in merged
                                                         for x in (a, b)] \
        + ([merged[-1][1] + 1] if merged else [fhi])
    sides = [is_p((edges[2 * i] + edges[2 * i + 1]) / 2) for i in range(len(merged) + 1)]
    out = []
    for i, (a, b, poly) in enumerate(merged):
        if b < flo or a > fhi:
            continue
        below, above = sides[i], sides[i + 1]
        if below is False and above is False:
            continue  # a root where no minor changes sign enough to change the verdict
        # at a root some basis determinant is 0: not P (True on both sides: an isolated
        # point where the criterion fails, e.g. det = (1 - mu)^2)
        num = poly.numer()
        out.append(Threshold(low=_down(a), high=_up(b), criterion="P-matrix", below=below,
                             above=above, at=False,
                             polynomial=tuple(int(c) for c in num.coeffs()),
                             method="polynomial"))
    return out


def _interpolate(xs, ys):
    """Lagrange interpolation in exact rationals (an fmpq_poly)."""
    import flint

    out = flint.fmpq_poly(0)
    for i, xi in enumerate(xs):
        term = flint.fmpq_poly([ys[i]])
        for j, xj in enumerate(xs):
            if j != i:
                term = term * flint.fmpq_poly([-xj, 1]) / (xi - xj)
        out += term
    return out


def _real_roots(poly, lo, hi, rel_width):
    """Brackets ``(a, b)`` (fmpq) of every real root of ``poly``, disjoint for distinct
    roots of one factor; those meeting ``[lo, hi]`` of relative width <= rel_width, with a
    proven sign change or an exact root."""

    num = poly.numer()
    sq = num.factor()[1]
    out = []
    for factor, _ in sq:
        if factor.degree() < 1:
            continue
        for r in factor.complex_roots():
            z = r[0] if isinstance(r, tuple) else r
            if not z.imag.is_zero():  # real roots come with an exactly zero imaginary part
                continue
            re = z.real
            a = _fmpq_of(re.lower())
            b = _fmpq_of(re.upper())
            if not (b < lo or a > hi):  # refined where it is reported
                a, b = _refine(factor, a, b, rel_width)
            out.append((a, b))
    return out


def _refine(factor, a, b, rel_width):
    """Bisect [a, b] (containing one simple root of the irreducible ``factor``) in
    exact rationals until its relative width is <= rel_width."""
    import flint

    width = flint.fmpq(*float(rel_width).as_integer_ratio()) / 4
    fa = factor(a)
    if fa == 0:
        return a, a
    fb = factor(b)
    if fb == 0:
        return b, b
    while (b - a) > width * max(abs(a), abs(b)):
        m = (a + b) / 2
        fm = factor(m)
        if fm == 0:
            return m, m
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    return a, b


def _fmpq_of(x):
    import flint

    from ..lcp.balls import exact_of_ball

    return exact_of_ball(flint.arb(x).mid()) if not isinstance(x, flint.fmpq) else x


def _down(q) -> float:
    from ..lcp.exact import to_float

    f = to_float(q)
    while _gt(f, q):
        f = math.nextafter(f, -math.inf)
    return f


def _up(q) -> float:
    from ..lcp.exact import to_float

    f = to_float(q)
    while _gt(q, f):
        f = math.nextafter(f, math.inf)
    return f


def _gt(a, b) -> bool:
    import flint

    def q(v):
        return flint.fmpq(*v.as_integer_ratio()) if isinstance(v, float) else v

    return q(a) > q(b)

