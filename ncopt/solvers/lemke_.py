"""Lemke's complementary pivoting: one solution, the baseline users know.

The augmented system ``w - M z - d z0 = q`` (covering vector d = 1 after
equilibration) starts from the basis of all w with z0 just large enough to make every
w nonnegative, and then pivots complementarily: the variable that enters is the
complement of the one that left, until z0 leaves (a solution) or the entering column
has no positive entry (*secondary ray*: the method stops without a solution; for a
copositive-plus M this even proves that none exists, which this backend does not
claim).

Ties in the ratio test are broken lexicographically: rows are compared as the vectors
``(q~_i, (B^-1)_i) / a_i``, which are never equal for two rows, so no basis repeats and
the method cannot cycle on degenerate problems.  Float ratios closer than ``pivot_tol``
(relative) count as ties.  The pivots run compiled (:mod:`ncopt.solvers._kernels`) on
the data scaled by powers of two (exact, the whole float range).

The float pivoting only proposes the final basis.  What is reported is decided for the
exact data: the basis's pattern is verified in floats with a rigorous error bound (a
verified strictly complementary pattern determines the exact solution, which is then
computed only on first access) and otherwise in rational arithmetic; if neither that
pattern nor a nearby one carries a solution, the result is ``Status.FAILED`` with the
reason in ``info["message"]`` -- a non-solution is never reported.

References
----------
C. E. Lemke, "Bimatrix equilibrium points and mathematical programming", Management
Sci. 11 (1965); R. W. Cottle, J.-S. Pang, R. E. Stone, *The Linear Complementarity
Problem* (1992), sections 4.4 (Lemke's method) and 4.9 (lexicographic degeneracy
resolution).
"""

from __future__ import annotations

import math
import time

import numpy as np

from .._common import validate as iv
from .._common.deadline import Deadline, TimeLimitReached
from ..lcp.data import LCP
from . import _kernels
from ._backend import BackendResult, Deferred, FoundSolution, Status
from ._exactcheck import analyse_pattern, found_solution, polish, scaling, verified_piece
from .results import LAZY_RECORD, PENDING_SOLUTIONS, Solution, Solutions, assembler

__all__ = ["lemke_", "lemke_lean"]

#: Pivots between two looks at the clock, at most; a pivot updates the k x (k + 2)
#: condensed tableau, so large problems look after fewer (:func:`_chunk`).
_CHUNK = 64
#: Tableau entries updated between two looks at the clock (about 0.1 s).
_CHUNK_ENTRIES = 2e7


def _chunk(k: int) -> int:
    return max(1, min(_CHUNK, int(_CHUNK_ENTRIES / (k * (k + 2.0) + 1.0))))

_MESSAGES = {
    _kernels.LEMKE_RAY: ("secondary ray: Lemke's method stopped without a solution (the "
                         "LCP may have none; for a copositive-plus M it has none)"),
    _kernels.LEMKE_MAX_PIVOTS: "max_pivots reached before Lemke's method terminated",
    _kernels.LEMKE_NONFINITE: ("the pivot tableau left the float range (overflow); no "
                               "basis was proposed"),
}
_TERMINATION = {_kernels.LEMKE_SOLUTION: "solution", _kernels.LEMKE_RAY: "ray",
                _kernels.LEMKE_MAX_PIVOTS: "max_pivots",
                _kernels.LEMKE_NONFINITE: "nonfinite"}


def lemke_(lcp: LCP, *, time_limit: float | None = None, pivot_tol: float = 1e-12,
           max_pivots: int | None = None, equilibrate: bool = True) -> BackendResult:
    """One solution of ``w = M z + q`` by Lemke's method with lexicographic pivoting.

    Parameters
    ----------
    lcp : LCP
    time_limit : float, optional
        Seconds; checked every 64 pivots and inside the exact verification.
    pivot_tol : float, optional
        Smallest pivot accepted, relative to the largest entry of the entering column,
        and the relative tolerance under which ratios tie (default 1e-12, between 1e-15
        and 1e-3).
    max_pivots : int, optional
        Default ``50 k + 1000``.
    equilibrate : bool, optional
        Power-of-two row and column balancing first (default True).  Data are always
        brought to the float range by the row step, so extreme scales never overflow.

    Returns
    -------
    BackendResult
        ``Status.SOLVED`` (or ``CONTINUUM``) with one exactly verified solution
        (``complete=False``); ``Status.FAILED`` on a secondary ray, on overflow, or when
        the final basis does not verify (``info["message"]`` says which);
        ``Status.LIMIT_REACHED`` when ``max_pivots`` or ``time_limit`` stops it.
        ``info``: ``pivots``, ``termination``, ``verified``, ``inaccurate`` (a basis
        was proposed but did not verify) and ``raw_z`` (the float point proposed).

    Examples
    --------
    >>> import ncopt
    >>> sols = ncopt.solve(ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0]), method="lemke")
    >>> [float(v) for v in sols[0].z], sols.complete
    ([1.3333333333333333, 2.3333333333333335], False)
    >>> sols[0].exact                               # exact, computed on first access
    (Fraction(4, 3), Fraction(7, 3))
    """
    if not (type(pivot_tol) is float and 1e-15 <= pivot_tol <= 1e-3):  # fast path: a float
        pivot_tol = iv.bounded_number("pivot_tol", pivot_tol, 1e-15, 1e-3)
    k = lcp.k
    max_pivots = 50 * k + 1000 if max_pivots is None else iv.integer("max_pivots", max_pivots,
                                                                     minimum=1)
    if equilibrate is not True:
        equilibrate = iv.flag("equilibrate", equilibrate)
    deadline = Deadline(time_limit)
    info: dict = {"pivots": 0, "termination": None, "verified": False, "inaccurate": False}
    try:
        return _lemke(lcp, pivot_tol, max_pivots, equilibrate, deadline, info)
    except TimeLimitReached:
        info["termination"] = "time_limit"
        info["message"] = "time_limit reached before a solution was verified"
        return BackendResult(status=Status.of(False, stopped=True), solutions=(), complete=False,
                             degenerate=False, info=info)


def lemke_lean(lcp, options: dict) -> Solutions | None:
    """All of ``ncopt.solve(lcp, method="lemke", **options)`` for a plain float LCP, in
    one compiled call and a few result objects; None for what it does not cover (another
    problem type, a time limit, an option to check, a verification that needs exact
    arithmetic), which then takes the general path.

    The answer is the general path's, field for field: the same kernel, the same
    verified floats, exact values deferred the same way, and the residual
    :meth:`ncopt.LCP.residual` computed by the kernel on ``lcp.M``, ``lcp.q``.
    """
    if type(lcp) is not LCP or lcp._exact is not None:  # (not exact_in_floats)
        return None
    q = lcp.q
    k = len(q)
    tol, max_pivots, balance = 1e-12, 50 * k + 1000, 8
    if options:
        for key, value in options.items():
            if key == "pivot_tol" and type(value) is float and 1e-15 <= value <= 1e-3:
                tol = value
            elif key == "max_pivots" and (type(value) is int and value >= 1):
                max_pivots = value
            elif key == "equilibrate" and (value is True or value is False):
                balance = 8 if value else 0
            elif not (value is None and key in ("time_limit", "max_pivots")):
                return None  # an option to check, or a time limit: the general path
    entry, owner = _ENTRY
    t0 = _CLOCK()
    if owner is _KERNELS and owner is not None and k <= _MASK_K:
        # :func:`_fast` inline, its entry point known: an LCP's arrays up to k = 64 are
        # the rows of one C-contiguous float64 buffer (LCP.__init__), what it reads
        values = _EMPTY(2 * k)
        work = _SPARE_WORK.pop(k, None)
        if work is None:
            work = _EMPTY(_WORK[k])
        code, vcode, ok, fallback, pivots, residual, mask = entry(
            lcp.M, q, tol, max_pivots, max_pivots, balance, values, work)
        if fallback:  # the tableau's inverse did not serve: the LU path
            vcode, _, ok, residual = owner.lemke_fallback(lcp.M, q, work, values)
        _SPARE_WORK[k] = work
        pattern = _PATTERNS.get(mask)
        if pattern is None:
            pattern = _pattern_of_mask(mask)
    else:
        code, vcode, ok, pivots, residual, values, pattern = _fast(
            _KERNELS or _compiled(), lcp.M, q, tol, max_pivots, max_pivots, balance)
    if code == _SOLUTION_CODE:
        if not (vcode == 1 and ok):
            return None  # not verified in floats: decided exactly on the general path
        z = values[:k]
        info = _SOLVED_INFO.copy()  # (half the cost of a dict display of 5 keys)
        info["pivots"] = pivots
        info["raw_z"] = (z,)
        # the Solution itself is built on first read of ``solutions`` (a plain tuple
        # record: a third of the result's cost when nobody reads it)
        return _SOLVED_PENDING(lcp, lcp, "lemke", _SOLVED, False, False, _CLOCK() - t0,
                               info, (_one_solution, lcp, z, values, pattern, residual))
    if code == _kernels.LEMKE_RAY or code == _kernels.LEMKE_MAX_PIVOTS:
        info = {"pivots": int(pivots), "termination": _TERMINATION[code], "verified": False,
                "inaccurate": False, "message": _MESSAGES[code]}
        status = Status.FAILED if code == _kernels.LEMKE_RAY else Status.LIMIT_REACHED
        return _SOLUTIONS(lcp, lcp, "lemke", status, (), False, False, _CLOCK() - t0, info)
    return None


# constants of the hot path, looked up once
_CLOCK, _ISFINITE = time.perf_counter, math.isfinite
_SOLUTION_CODE, _SOLVED = _kernels.LEMKE_SOLUTION, Status.SOLVED
#: the info of a verified solution, the general path's keys in its order
_SOLVED_INFO = {"pivots": 0, "termination": "solution", "verified": True, "inaccurate": False,
                "raw_z": None}
_SOLUTIONS = assembler(Solutions, "problem", "lcp", "method", "status", "solutions",
                       "complete", "degenerate", "time", "info")
_SOLVED_PENDING = assembler(Solutions, "problem", "lcp", "method", "status", "complete",
                            "degenerate", "time", "info", PENDING_SOLUTIONS)
_SOLUTION = assembler(Solution, "z", "w", LAZY_RECORD, "pattern", "residual")


def _one_solution(lcp, z, values, pattern, residual) -> tuple:
    """The ``solutions`` of a lean result: its one verified solution, whose exact,
    exact_w and index are one record (a plain tuple) computed on first access of any
    of them.  ``residual`` NaN (the compiled entry point leaves it, or it overflowed):
    :meth:`ncopt.LCP.residual` of the verified values, by the same compiled kernel."""
    w = values[len(z):]
    if not _ISFINITE(residual):
        residual = lcp._residual_of(z, w)
    return (_SOLUTION(z, w, (_exact_record, lcp, pattern), pattern, residual),)


#: Up to this k the lean path takes the support as a bit mask (an int64 holds 62 bits
#: safely) and remembers the pattern tuple of each mask it met, up to _MASKS_KEPT.
_MASK_K, _MASKS_KEPT = 62, 1 << 14
_PATTERNS: dict = {}
#: the work space of the kernel (floats) for each k up to _MASK_K
_WORK = tuple(_kernels.work_size(k) for k in range(_MASK_K + 1))
#: k -> a work space (``_WORK[k]`` floats) free for the next solve of that k
_SPARE_WORK: dict = {}


def _fast(kernels, M, q, tol, max_pivots, chunk, balance) -> tuple:
    """The one-call kernel (scaling, pivots, the verified solve of the final basis) as
    ``(code, vcode, floats_ok, pivots, residual, values, pattern)``: up to k = 62 its
    variant on arrays made here (values and work space) that hands back scalars only,
    the support as a bit mask (what a kernel allocates, or takes as numba counted
    arrays, costs more than making the arrays here), called through its compiled entry
    point once known.  ``M``, ``q``: an LCP's arrays (float64, k x k and k)."""
    k = len(q)
    if k <= _MASK_K:
        values = _EMPTY(2 * k)
        # the work space of the last solve of this k, taken out while in use (so that a
        # nested or concurrent solve makes its own): a dict's pop and store cost half an
        # allocation.  The kernels write it before they read it.
        work = _SPARE_WORK.pop(k, None)
        if work is None:
            work = _EMPTY(_WORK[k])
        # the compiled entry point itself where it is known and the arrays are what it
        # reads (C-contiguous; float64 and the dimensions numba checks or an LCP has)
        if kernels is _ENTRY[1] and M.flags.c_contiguous and q.flags.c_contiguous:
            code, vcode, ok, fallback, pivots, residual, mask = _ENTRY[0](
                M, q, tol, max_pivots, chunk, balance, values, work)
        else:
            code, vcode, ok, fallback, pivots, residual, mask = _learn_entry(kernels)(
                M, q, tol, max_pivots, chunk, balance, values, work)
            if _ENTRY[1] is not kernels:  # numba has the kernel now: learn its entry
                _learn_entry(kernels)  # point in this first call (tens of us, once)
        if fallback:  # the tableau's inverse did not serve: the LU path
            vcode, _, ok, residual = kernels.lemke_fallback(M, q, work, values)
        _SPARE_WORK[k] = work
        pattern = _PATTERNS.get(mask)
        return (code, vcode, ok, pivots, residual, values,
                pattern if pattern is not None else _pattern_of_mask(mask))
    code, vcode, _, ok, pivots, residual, values, support = kernels.lemke_fast(
        M, q, tol, max_pivots, chunk, balance, True)
    return code, vcode, ok, pivots, residual, values, tuple(support.tolist())


_EMPTY = np.empty
#: the compiled entry point of ``lemke_fast_work`` for an LCP's arrays, and its kernels
_ENTRY: tuple = (None, None)


def _learn_entry(kernels):
    """``kernels.lemke_fast_work``, remembering its compiled entry point for the types
    of an LCP's arrays once numba has it (the dispatcher works out the types of the
    eight arguments on every call, read-only arrays the slow way: ~0.3 us at k = 5)."""
    global _ENTRY
    run = kernels.lemke_fast_work
    overloads = getattr(run, "overloads", None)
    if overloads and _ENTRY[1] is not kernels:
        from numba import types

        def array(ndim, readonly):
            return types.Array(types.float64, ndim, "C", readonly=readonly)
        sig = (array(2, True), array(1, True), types.float64, types.int64, types.int64,
               types.int64, array(1, False), array(1, False))
        # (numba's own attributes, read defensively: a numba without them keeps the
        # dispatcher)
        entry = getattr(overloads.get(sig), "entry_point", None)
        if entry is not None:
            _ENTRY = (entry, kernels)
    return run


def _pattern_of_mask(mask) -> tuple:
    """The ascending tuple of the bits set in ``mask`` (remembered: the same pattern
    comes back across solves of one family, and a dict lookup is a tenth of building it)."""
    pattern = _PATTERNS.get(mask)
    if pattern is None:
        pattern = tuple(j for j in range(mask.bit_length()) if mask >> j & 1)
        if len(_PATTERNS) < _MASKS_KEPT:
            _PATTERNS[mask] = pattern
    return pattern


def _compiled():
    """The compiled kernels, looked up once (the lean path's hot loop)."""
    global _KERNELS
    if _KERNELS is None:
        _KERNELS = _kernels.compiled()
    return _KERNELS


_KERNELS = None


def _exact_record(lcp, pattern) -> tuple:
    """``(exact z, exact w, index)`` of a pattern verified in floats."""
    return (*_exact_point(lcp, pattern), _index(lcp, pattern))


def _index(lcp, pattern) -> int:
    """``sign det M_aa`` on a pattern whose submatrix the verification proved
    nonsingular: a rigorous float bound (:func:`basis_sign`), exact when it cannot tell."""
    a = list(pattern)
    sign = int(_kernels.pick(lcp.k).basis_sign(np.ascontiguousarray(lcp.M[np.ix_(a, a)])))
    if sign == 0:
        sign = 1 if lcp.exact[0].minor(a) > 0 else -1
    return sign


def _exact_point(lcp, pattern) -> tuple:
    """The exact ``(z, w)`` (Fractions) of the complementary pattern ``pattern``."""
    from ..lcp.exact import complementary_solution, to_fraction

    em, eq = lcp.exact
    ez, ew = complementary_solution(em, eq, list(pattern))
    return tuple(map(to_fraction, ez)), tuple(map(to_fraction, ew))


def _lemke(lcp, tol, max_pivots, equilibrate, deadline, info) -> BackendResult:
    chunk = max_pivots if deadline.at is None else _chunk(lcp.k)
    kern = _kernels.compiled()
    if not lcp.exact_in_floats:
        if lcp._mapping_source() is not None:
            # an LCP of a defining mapping: pivot on its float view, verify the final
            # pattern on (2.3) itself (no exact A1^-1 A2 unless that is inconclusive)
            code, _, _, _, pivots, _, values, support = kern.lemke_fast(
                lcp.M, lcp.q, tol, max_pivots, chunk, 8 if equilibrate else 0, False)
            if code == _kernels.LEMKE_SOLUTION:
                piece = verified_piece(lcp, support.tolist())
                if piece is not None and piece.kind == "point":
                    info.update(pivots=int(pivots), termination="solution", verified=True,
                                raw_z=(piece.floats[0] if piece.floats else values[:lcp.k],))
                    return BackendResult(status=Status.of(True), solutions=(found_solution(piece),),
                                         complete=False, degenerate=False, info=info)
        return _lemke_general(lcp, tol, max_pivots, equilibrate, deadline, info)
    # one compiled call: scaling, pivots, the verified solve of the final pattern (the
    # lean path's kernel, so that a process loads one)
    k = lcp.k
    code, vcode, ok, pivots, _, values, pattern = _fast(
        kern, lcp.M, lcp.q, tol, max_pivots, chunk, 8 if equilibrate else 0)
    if code == _kernels.LEMKE_SOLUTION and vcode == 1 and ok:
        info.update(pivots=int(pivots), termination="solution", verified=True,
                    raw_z=(values[:k],))
        return BackendResult(status=Status.of(True),
                             solutions=(_verified_solution(lcp, values[:k], values[k:],
                                                           pattern),),
                             complete=False, degenerate=False, info=info)
    # anything else (a time-limited run past one chunk, a ray, an undecided or failed
    # verification) takes the general path, which decides exactly
    return _lemke_general(lcp, tol, max_pivots, equilibrate, deadline, info)


def _verified_solution(lcp, z, w, pattern) -> FoundSolution:
    """A solution verified in floats: strictly complementary, so its pattern determines
    it; the exact values and the index are computed on first access."""
    point = Deferred(lambda: _exact_point(lcp, pattern))
    return FoundSolution(z=z, exact_z=Deferred(lambda: point.get()[0]),
                         index=Deferred(lambda: _index(lcp, pattern)),
                         pattern=pattern, exact_w=Deferred(lambda: point.get()[1]), w=w)


def _lemke_general(lcp, tol, max_pivots, equilibrate, deadline, info) -> BackendResult:
    """Lemke on the rounded exact data (an LCP of a defining mapping), pattern decided
    exactly."""
    with np.errstate(all="ignore"):  # overflow is decided, never a warning
        return _lemke_rounded(lcp, tol, max_pivots, equilibrate, deadline, info)


def _lemke_rounded(lcp, tol, max_pivots, equilibrate, deadline, info) -> BackendResult:
    k = lcp.k
    deadline.check()  # the fast path may have used the time up (large k: seconds)
    sc = scaling(lcp, balance=equilibrate)
    deadline.check()
    Ms, qs = sc.M, sc.q
    if not (np.isfinite(Ms).all() and np.isfinite(qs).all()):
        info["termination"] = "nonfinite"
        info["message"] = ("entries of the exact data lie beyond the float range; Lemke's "
                           "float pivots cannot start (use method='enumerate')")
        return BackendResult(status=Status.of(False, failed=True), solutions=(), complete=False,
                             degenerate=False, info=info)
    kern = _kernels.compiled()
    T = kern.lemke_tableau(Ms, qs)
    S = kern.lemke_state(k)
    if np.all(qs >= 0):
        code = _kernels.LEMKE_SOLUTION
    else:
        kern.lemke_start(T, S, tol)
        code = _kernels.LEMKE_CONTINUE
    return _finish(lcp, sc, code, T, S, tol, max_pivots, deadline, info)


def _finish(lcp, sc, code, T, S, tol, max_pivots, deadline, info) -> BackendResult:
    """Resume the pivots under the deadline, then decide the final basis."""
    kern = _kernels.compiled()
    while code == _kernels.LEMKE_CONTINUE:
        deadline.check()
        code = int(kern.lemke_run(T, S, tol, max_pivots, _chunk(lcp.k)))
    info["pivots"] = int(S[1])
    info["termination"] = _TERMINATION[code]
    if code != _kernels.LEMKE_SOLUTION:
        info["message"] = _MESSAGES[code]
        status = Status.of(False, stopped=code == _kernels.LEMKE_MAX_PIVOTS, failed=True)
        return BackendResult(status=status, solutions=(), complete=False, degenerate=False,
                             info=info)
    zs, inside = kern.lemke_solution(T, S)
    support = tuple(np.flatnonzero(inside).tolist())
    with np.errstate(all="ignore"):
        z = sc.z_from(zs)  # back to the unscaled variables
    return _report(lcp, support, z, deadline, info)


def _report(lcp, support, z, deadline, info) -> BackendResult:
    """The final basis's pattern decided for the exact data (then nearby patterns)."""
    info["raw_z"] = (z,)
    piece = analyse_pattern(lcp, support, deadline=deadline)
    if piece.kind not in ("point", "continuum"):
        piece = polish(lcp, z, deadline=deadline)
    if piece is None:
        info["inaccurate"] = True
        info["message"] = ("Lemke's final basis does not carry a solution of the exact "
                           "problem, nor does any nearby pattern (the float pivots went "
                           "astray); no solution is reported")
        return BackendResult(status=Status.of(False, failed=True), solutions=(), complete=False,
                             degenerate=False, info=info)
    info["verified"] = True
    f = found_solution(piece)
    continuum = piece.kind == "continuum"
    return BackendResult(status=Status.of(True, continuum=continuum), solutions=(f,),
                         complete=False,
                         degenerate=f.degenerate or piece.index == 0, continuum=continuum,
                         info=info)
