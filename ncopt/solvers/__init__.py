"""Solver backends behind one signature, selected by name (the way qpsolvers does it).

Each backend lives in ``solvers/<name>_.py`` and is registered in :data:`SOLVERS`
below; it is imported only when used.  Every backend has the signature::

    backend(lcp: LCP, *, time_limit: float | None = None, **options) -> BackendResult
"""

from __future__ import annotations

import functools
import importlib
import inspect
import time
from dataclasses import dataclass

import numpy as np

from .._common import validate as iv
from .._common.frozen import FrozenMapping
from ..errors import OptionError, SolverNotFoundError
from ._backend import BackendResult, FoundSolution, Status

__all__ = ["SOLVERS", "MethodInfo", "MethodVariant", "solve", "available_methods",
           "method_info", "Status", "BackendResult", "FoundSolution", "AUTO", "choose_method"]


@dataclass(frozen=True, kw_only=True)
class MethodVariant:
    """A named setting of a method's options that changes what it can promise.

    Attributes
    ----------
    name : str
        Its name (``check_method_contract(method, variant=name)``).
    options : FrozenMapping
        The keyword options of :func:`solve` that select it (e.g. ``engine="highs"``).
    description : str
        One line.
    proves_complete : bool
        ``complete=True`` can be returned with these options, and is then a proof.
    """

    name: str
    options: FrozenMapping
    description: str
    proves_complete: bool


@dataclass(frozen=True, kw_only=True)
class MethodInfo:
    """What a method is and what it can promise (tests, bench and the CLI read these).

    Attributes
    ----------
    name : str
        The ``method=`` value.
    module, function : str
        Where the backend lives (imported on first use).
    description : str
        One line for ``--help`` and reports.
    finds : {"all", "one", "some"}
        Every solution, one solution, or several without a guarantee.
    proves_complete : bool
        ``complete=True`` can be returned (with the default options), and is then a
        proof for the exact data.
    exact : bool
        Every reported solution is verified in exact rational arithmetic.
    variants : tuple of MethodVariant
        Other settings of its options that change what it promises (the MILP's plain
        HiGHS engine, which never proves completeness); the default options are not
        listed.  :func:`ncopt.testing.check_method_contract` runs each.
    """

    name: str
    module: str
    function: str
    description: str
    finds: str
    proves_complete: bool
    exact: bool
    variants: tuple[MethodVariant, ...] = ()

    def variant(self, name: str | None) -> MethodVariant:
        """The :class:`MethodVariant` called ``name`` (None: the default options)."""
        if name is None:
            return MethodVariant(name="default", options=FrozenMapping({}),
                                 description="the default options",
                                 proves_complete=self.proves_complete)
        for v in self.variants:
            if v.name == name:
                return v
        known = ", ".join(repr(v.name) for v in self.variants) or "none"
        raise OptionError(f"variant must be one of the variants of method {self.name!r} "
                          f"({known}) or None, got {name!r}")


#: method name -> MethodInfo (the one registry of backends)
SOLVERS: dict[str, MethodInfo] = {info.name: info for info in (
    MethodInfo(name="enumerate", module="ncopt.solvers.enumerate_", function="enumerate_",
               description="every complementary basis along a principal-pivot tree; exact, "
                           "complete",
               finds="all", proves_complete=True, exact=True),
    MethodInfo(name="milp", module="ncopt.solvers.milp_", function="milp_",
               description="homogenised mixed-integer program, certified branch and bound; "
                           "complete",
               finds="all", proves_complete=True, exact=True,
               variants=(MethodVariant(name="highs",
                                       options=FrozenMapping({"engine": "highs"}),
                                       description="the HiGHS MIP solver with no-good cuts; "
                                                   "never complete",
                                       proves_complete=False),)),
    MethodInfo(name="mpcc", module="ncopt.solvers.mpcc_", function="mpcc_",
               description="complementarity-constrained NLP (CasADi/IPOPT), Scholtes "
                           "homotopy, multistart, exact polish; never complete",
               finds="some", proves_complete=False, exact=True),
    MethodInfo(name="lemke", module="ncopt.solvers.lemke_", function="lemke_",
               description="Lemke's complementary pivoting, lexicographic; one solution, "
                           "exactly verified",
               finds="one", proves_complete=False, exact=True),
)}


#: ``method="auto"`` (the default of :func:`solve`) chooses among the complete methods by
#: structure and size, from crossovers measured by ``benchmarks/bench_games.py``
#: (``--crossover``, the 2-core development machine, one run):
#:
#: * a bipartite LCP (``M_RR = 0``, ``M_CC = 0``: a bimatrix game) -> ``"enumerate"``,
#:   whose vertex walk (:mod:`._bimatrix`) costs about k^3 per vertex of the two
#:   polyhedra, not 2^k (square games m = 4..15: 0.15-0.76 x lrsnash's wall time);
#: * otherwise ``"enumerate"`` (2^k bases) up to :data:`AUTO_ENUMERATE_MAX_K` pairs and
#:   the MILP (a search that grows with the solutions, not 2^k) above: on contact-like
#:   LCPs (median of 3) enumeration is faster up to k = 16 (0.42 s vs 0.49 s) and the
#:   MILP from k = 18 (0.35 s vs 0.86 s; k = 22: 1.3 s vs 8.5 s).
AUTO = "auto"
AUTO_ENUMERATE_MAX_K = 16


def choose_method(lcp) -> tuple[str, str]:
    """``(method, why)``: what ``method="auto"`` runs on ``lcp`` (see :data:`AUTO`)."""
    from ._structure import bipartition

    if bipartition(lcp) is not None:
        return "enumerate", ("bipartite LCP (a bimatrix game): enumeration by the vertices of "
                             "its two polyhedra")
    if lcp.k <= AUTO_ENUMERATE_MAX_K:
        return "enumerate", f"k = {lcp.k} <= {AUTO_ENUMERATE_MAX_K}: every basis"
    return "milp", f"k = {lcp.k} > {AUTO_ENUMERATE_MAX_K}: complete branch and bound"


def available_methods() -> tuple[str, ...]:
    """The registered backends (``method="auto"`` chooses among them)."""
    return tuple(SOLVERS)


def method_info(method: str) -> MethodInfo:
    """The :class:`MethodInfo` of ``method`` (SolverNotFoundError when unknown)."""
    if not isinstance(method, str) or method not in SOLVERS:
        raise SolverNotFoundError(
            f"method must be one of {', '.join(map(repr, SOLVERS))}, got {method!r}")
    return SOLVERS[method]


_BACKENDS: dict = {}

#: Backends with a lean path for a plain float LCP: method -> the name of a function
#: ``(lcp, options) -> Solutions | None`` beside the backend, which does all of
#: :func:`solve` for the cases it covers (and returns None for the others: the general
#: path runs).  ``_LEAN`` holds the loaded functions.
_LEAN_PATHS = {"lemke": "lemke_lean"}
_LEAN: dict = {}


def _backend_of(method: str):
    fn = _BACKENDS.get(method)
    if fn is not None:
        return fn
    info = method_info(method)
    try:
        mod = importlib.import_module(info.module)
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise SolverNotFoundError(f"method {method!r} needs a package that is not "
                                  f"installed: {exc}") from exc
    fn = _BACKENDS[method] = getattr(mod, info.function)
    if method in _LEAN_PATHS:
        _LEAN[method] = getattr(mod, _LEAN_PATHS[method])
    return fn


@functools.cache
def _keyword_options(fn) -> tuple[str, ...]:
    params = inspect.signature(fn).parameters
    return tuple(n for n, p in params.items() if p.kind is inspect.Parameter.KEYWORD_ONLY)


def _check_options(method: str, fn, options: dict, why: str | None = None) -> None:
    allowed = _keyword_options(fn)
    chosen = "" if why is None else f" (chosen by method='auto': {why})"
    for key in options:
        if key not in allowed:
            raise OptionError(f"unknown option {key!r} for method {method!r}{chosen}; "
                               f"it takes: {', '.join(allowed) or 'no options'}")


def solve(obj, method: str = AUTO, **options):
    """Every solution of the fundamental problem (or of an LCP), by the chosen method.

    Parameters
    ----------
    obj : LCP, DefiningMapping or ContactProblem
        An LCP ``w = M z + q``; the paper's system (2.3) ``A1 x - A2 y = B``; or a
        contact problem from a scene (``scene.problem(...)``); or a
        :class:`~ncopt.lcp.view.ProblemView` of one.
    method : str, optional
        A key of :data:`SOLVERS`, or ``"auto"`` (the default): a complete method chosen
        by the problem's structure and size (:func:`choose_method`); the result's
        ``method`` is the one that ran and ``info["auto"]`` says why.  An explicit
        method means that method.
    **options
        Keyword options of the method (e.g. ``time_limit=`` seconds).

    Returns
    -------
    Solutions
        ``count`` (``math.inf`` for a continuum), ``complete``, ``degenerate``,
        ``solutions`` (each with ``z``, ``w`` and, for a ContactProblem,
        ``reactions`` and ``accelerations``), ``residual`` and ``time``.

    Raises
    ------
    ProblemError
        Bad data; :class:`~ncopt.errors.FloatRangeError` (a ProblemError) when the LCP
        form of a mapping, ``A*`` or ``B* = A1^-1 B``, has entries beyond the float range
        (the message names the entry and how to rescale).

    Notes
    -----
    A mapping with a singular A1 is solved in another complementary basis; one whose
    every complementary basis is singular has no LCP form at all and is solved support
    by support with exact LPs (:mod:`ncopt.solvers.singular_bases`; ``method`` "auto"
    or "enumerate").

    Examples
    --------
    >>> import ncopt
    >>> sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]))   # a fold: two solutions
    >>> sols.count, sols.complete
    (2, True)
    >>> [float(s.z[0]) for s in sols]
    [0.0, 1.0]

    References
    ----------
    Ivanov (2003), (2.3), (3.2) and Proposition 1.
    """
    lean = _LEAN.get(method)
    if lean is not None:
        sols = lean(obj, options)
        if sols is not None:
            return sols
    return _solve(obj, method, options)


def _solve(obj, method, options):
    """:func:`solve` beyond a lean path (apart, so that the lean path's call does not
    create the cells of this one's closures)."""
    from ..lcp.view import as_problem
    from .results import Solution, Solutions

    view = as_problem(obj)
    if view.cone is not None:  # 3D contacts at rest: the circular cone (or its pyramid)
        from .cone_route import solve_cone_view

        return solve_cone_view(view, method, options, solve=solve)
    auto = None
    if method == AUTO:
        fn = None
    else:
        fn = _backend_of(method)
        _check_options(method, fn, options)
    if "time_limit" in options:
        options["time_limit"] = iv.time_limit(options["time_limit"])

    if view.kind == "lcp":  # the common case, without the view's derived forms
        lcp = view.source
        to_solution = None
    elif view.no_pairs:
        return _linear_problem(view.contact, "enumerate" if fn is None else method)
    elif view.all_bases_singular:  # no LCP form in any basis: (2.3) support by support
        from .singular_bases import solve_all_singular

        return solve_all_singular(view, method, options)
    else:
        lcp = view.solving_lcp
        to_solution = _mapping_solution(view, Solution)
    if fn is None:
        method, auto = choose_method(lcp)
        fn = _backend_of(method)
        _check_options(method, fn, options, auto)

    t0 = time.perf_counter()
    raw: BackendResult = fn(lcp, **options)
    elapsed = time.perf_counter() - t0
    found = _distinct(raw.solutions)
    if to_solution is None:
        sols = tuple(_lcp_solution(lcp, f, Solution) for f in found)
    else:
        sols = tuple(to_solution(f) for f in found)
    status, degenerate, info, unique = raw.status, raw.degenerate, dict(raw.info), None
    if auto is not None:
        info["auto"] = auto
    pieces, components, pieces_complete = (), (), bool(raw.complete)
    # A continuum the method found is described; so is the neighbourhood of a degenerate
    # solution of a method without a completeness proof (it may lie on a continuum the
    # method did not see).  A complete method without a continuum proved the set finite.
    if raw.continuum or (not raw.complete and any(f.degenerate for f in found)):
        make = (lambda f: _lcp_solution(lcp, f, Solution)) if to_solution is None else to_solution
        pieces, components, pieces_complete = _pieces(
            lcp, found, raw, make, () if view.kind == "lcp" else view.solving_basis,
            options.get("time_limit"), elapsed, info)
        if not raw.continuum and not any(p.dimension for p in pieces):
            pieces, components = (), ()  # isolated points: a finite set has no pieces
        elif not raw.continuum:
            degenerate = True
            if status is Status.SOLVED:
                status = Status.CONTINUUM
    if view.identify_by_physics:
        # sticking contacts: solutions are identified and counted by their physics
        from .physical import by_physics

        sols, status, degenerate, unique, info = by_physics(view, raw, sols, info)
    complete = raw.complete
    if view.contact is not None and view.contact.exactness == "enclosed" and complete:
        complete = _confirmed_count(view, raw.status, len(found), info,
                                    raw.continuum or any(f.degenerate for f in found))
    return Solutions(problem=view.source, lcp=lcp, method=method, status=status,
                     solutions=sols, complete=complete, degenerate=degenerate,
                     time=elapsed, info=info, unique=unique, pieces=pieces,
                     components=components, pieces_complete=pieces_complete)


def _confirmed_count(view, status, count, info, degenerate=False) -> bool:
    """A scene whose exact data are enclosures (sin, cos, sqrt in its graph, issue 19):
    the methods ran on their midpoints; the count is confirmed on the balls by every
    complementary basis (:func:`ncopt.mechanics.rigorous_decisions.pattern_count`), else
    the result is not complete and ``info["message"]`` says why.  ``count`` is the number
    of solutions of the mapping (2.3) (with sticking contacts: before they are identified
    by their physics, which then maps a proven set).  With sticking contacts a
    degenerate LCP solution (an open contact: its aT+ / aT- split is a continuum, the
    physics one point) cannot be confirmed on balls: the result keeps the midpoints'
    verdict and ``info["confirmation"]`` says so."""
    if view.identify_by_physics and degenerate:
        info["confirmed_on_balls"] = False
        info["confirmation"] = ("sticking contacts with degenerate LCP solutions: decided on "
                                "the midpoints of the enclosures (within 2^-128), not "
                                "confirmed on balls")
        return True
    from ..mechanics.rigorous_decisions import pattern_count

    proven, reason, prec = pattern_count(view.contact)
    info["confirmed_on_balls"] = proven is not None
    info["confirmation"] = reason
    if proven is not None and status in (Status.SOLVED, Status.NO_SOLUTION) \
            and proven == count:
        return True
    info["message"] = (f"undecided for the mechanism: {reason}" if proven is None else
                       f"the count on the midpoints ({count}) differs from the count proven "
                       f"on the enclosures ({proven})")
    return False


def _pieces(lcp, found, raw, make, swap, time_limit, elapsed, info):
    """``(pieces, components, pieces_complete)`` of a continuum the method found
    (:mod:`.continua`, from the exact solutions; within what is left of ``time_limit``);
    ``info["pieces"]`` gets its counts, time and, when cut short, why.

    The pieces are all of them only when the method proves its list complete: such a
    method reports a point of every nonempty pattern's polyhedron (or proves the point
    isolated), and the description reaches every piece of the components through them.
    """
    from .._common.deadline import Deadline
    from .continua import describe, solution_pieces

    t0 = time.perf_counter()
    deadline = Deadline(None if time_limit is None else max(0.0, time_limit - elapsed))
    points, floats_only = [], 0
    for f in found:
        if f.exact_z is None:  # no exact value to start from (no method reports such today)
            floats_only += 1
            continue
        ez = tuple(f.exact_z)
        points.append((ez, tuple(f.exact_w) if f.exact_w is not None else _exact_w(lcp, ez)))
    desc = describe(lcp, points, deadline=deadline)
    pieces, components = solution_pieces(desc, lcp, make, swap)
    complete = bool(raw.complete and desc.complete and not floats_only)
    message = desc.message
    if message is None and not raw.complete:
        message = ("the method does not prove its list complete: these are the pieces of the "
                   "components through the solutions it found")
    info["pieces"] = {**desc.info, "complete": complete, "closed": desc.complete,
                      "message": message,
                      "time": time.perf_counter() - t0}
    return pieces, components, complete


def _distinct(found) -> list[FoundSolution]:
    """Each solution point once, whatever the backend: keyed by the exact z, or -- when
    it is still deferred, i.e. the solution was verified strictly complementary, so its
    pattern determines it -- by the pattern.  A vertex of a continuum wins over an equal
    point."""
    from .results import LazyField

    out: dict = {}
    for f in found:
        if LazyField.pending(f, "exact_z") is not None:
            key = ("pattern", tuple(f.pattern))
        elif f.exact_z is not None:
            key = tuple(f.exact_z)
        else:
            key = ("float", tuple(np.asarray(f.z, dtype=float).tolist()))
        if key not in out or (f.piece == "continuum" and out[key].piece != "continuum"):
            out[key] = f
    return list(out.values())


def _linear_problem(prob, method):
    """Every contact frictionless and bilateral: a linear system, one solution."""
    from .results import Physics, Solution, Solutions

    t0 = time.perf_counter()
    empty = np.zeros(0)
    phys = prob.physical(empty, empty, exact=((), ()))
    res = prob.residual(phys["reactions"], phys["gap_accelerations"], phys["accelerations"],
                        phys["tangential_reactions"])
    sol = Solution(z=empty, w=empty, index=1, x=empty, y=empty, residual=res,
                   physics=Physics(**phys))
    return Solutions(problem=prob, lcp=None, method=method, status=Status.SOLVED,
                     solutions=(sol,), complete=True, degenerate=False,
                     time=time.perf_counter() - t0, info={"pairs": 0})


def _exact_w(lcp, exact_z) -> tuple:
    """The exact ``w = M z + q`` (Fractions) of an exact z."""
    from ..lcp.exact import exact_w, to_fraction

    em, eq = lcp.exact
    return tuple(map(to_fraction, exact_w(em, eq, exact_z)))


def _point(lcp, f: FoundSolution) -> tuple:
    """``(z, w, exact_z, exact_w, out_of_range, residual)`` of ``f`` in LCP variables
    (exact values a tuple, a Deferred or None), w recomputed from the stored problem.

    Exact z known: z and w are the correct roundings of the exact values (``inf``/0
    beyond the float range, marked); exact z deferred (verified in floats, finite):
    the backend's verified w (else ``w = M z + q`` in floats with ``w = 0`` on the
    pattern, where it vanishes exactly), and the exact values stay deferred; no exact
    z: floats only.
    """
    from ..lcp.exact import fractions_to_float, out_of_float_range
    from .results import Deferred, LazyField

    pending = LazyField.pending(f, "exact_z")
    if pending is not None:
        z = np.asarray(f.z, dtype=float)
        if f.w is not None:
            w = np.asarray(f.w, dtype=float)
        else:
            with np.errstate(all="ignore"):
                w = lcp.M @ z + lcp.q
            if f.pattern is not None:
                w[list(f.pattern)] = 0.0
            w += 0.0
        ew = LazyField.pending(f, "exact_w") or Deferred(lambda: _exact_w(lcp, f.exact_z))
        return z, w, pending, ew, False, lcp._residual_of(z, w)
    if f.exact_z is None:
        z = np.asarray(f.z, dtype=float) + 0.0
        w = lcp.M @ z + lcp.q
        return z, w, None, None, False, lcp.residual(z, w)
    ez = tuple(f.exact_z)
    ew = tuple(f.exact_w) if f.exact_w is not None else _exact_w(lcp, ez)
    z, w = fractions_to_float(ez) + 0.0, fractions_to_float(ew) + 0.0
    out = out_of_float_range(ez) or out_of_float_range(ew)
    # beyond the float range the floats cannot be checked; the exact values are exact
    residual = 0.0 if out else lcp.residual(z, w)
    return z, w, ez, ew, out, residual


def _swap_pattern(pattern, swap):
    """A pattern of the pivoted LCP in the mapping's pairs (y-support: symmetric
    difference with the swapped pairs)."""
    if pattern is None:
        return None
    return tuple(sorted(set(pattern) ^ set(swap)))


def _lcp_solution(lcp, f: FoundSolution, Solution):
    from .results import LazyField

    z, w, ez, ew, out, residual = _point(lcp, f)
    index = LazyField.pending(f, "index") or f.index  # a deferred index stays deferred
    return Solution(z=z, w=w, index=index, exact=ez, degenerate=f.degenerate,
                    residual=residual, exact_w=ew, pattern=f.pattern,
                    continuum=f.piece == "continuum", out_of_range=out)


def _mapping_solution(view, Solution):
    from .results import Deferred, Physics

    dm, problem, swap, lcp = view.mapping, view.contact, view.solving_basis, view.solving_lcp
    s = np.zeros(dm.k, dtype=bool)
    s[list(swap)] = True

    def unswap_exact(ez, ew):
        if ez is None or not swap:
            return ez, ew
        if isinstance(ez, Deferred):
            both = Deferred(lambda: unswap_exact(ez.get(), ew.get()))
            return Deferred(lambda: both.get()[0]), Deferred(lambda: both.get()[1])
        return (tuple(ew[i] if s[i] else ez[i] for i in range(dm.k)),
                tuple(ez[i] if s[i] else ew[i] for i in range(dm.k)))

    def make(f: FoundSolution):
        z, w, ez, ew, out, lcp_residual = _point(lcp, f)
        x, y = dm.unswap(swap, z, w)
        ey, ex = unswap_exact(ez, ew)
        residual = lcp_residual if out else dm.residual(x, y)
        physics = None
        if problem is not None:
            # physics exactly, from the exact solution (so an exact zero is 0.0); when
            # the exact solution is itself deferred (a float-verified pattern) so is
            # the exact physics, and the residual is that of the float physics
            if ey is None:
                floats = problem.physical(x, y)
                physics = Physics(**floats)
            elif isinstance(ex, Deferred) or isinstance(ey, Deferred):
                floats = problem.physical(x, y)
                physics = Deferred(lambda: Physics(**problem.physical(x, y, exact=tuple(
                    v.get() if isinstance(v, Deferred) else v for v in (ex, ey)))))
            else:
                floats = problem.physical(x, y, exact=(ex, ey))
                physics = Physics(**floats)
            if not out:
                residual = max(residual, problem.residual(floats["reactions"],
                                                          floats["gap_accelerations"],
                                                          floats["accelerations"],
                                                          floats["tangential_reactions"]))
        return Solution(z=y, w=x, index=f.index, exact=ey, degenerate=f.degenerate, x=x, y=y,
                        residual=residual, exact_w=ex, pattern=_swap_pattern(f.pattern, swap),
                        continuum=f.piece == "continuum", out_of_range=out, physics=physics)
    return make
