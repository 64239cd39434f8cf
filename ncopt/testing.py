"""The contract every solver method keeps, checkable by anyone (cvxpy's solver_test_helpers
idea): :func:`check_method_contract`.

A method registered in :data:`ncopt.solvers.SOLVERS` (an outside backend registers a
:class:`~ncopt.MethodInfo` there) promises, on every problem :func:`ncopt.solve` hands it:

* **exact** -- every reported solution carries exact rationals that solve the exact data
  (an LCP ``w = M z + q``; the defining mapping (2.3) ``A1 x - A2 y = B`` of a contact
  problem), checked here in plain :class:`fractions.Fraction` arithmetic;
* **complete** -- ``complete=True`` only from a method (or variant) that proves it
  (``MethodInfo.proves_complete``), and then the list is the true one: equal to an exact
  enumeration of every basis on these small instances (for a continuum, every true
  solution lies on the reported pieces; for sticking contacts, the physical solutions);
* **proves** -- a method that proves completeness does so on these small instances;
* **status** -- the status tells the truth: SOLVED with a solution, NO_SOLUTION without,
  CONTINUUM only for a continuum that exists, a stopped or failed run never complete;
* **distinct** -- each solution once (each physical solution once for sticking contacts);
* **time_limit** -- ``time_limit=`` is honoured (the call returns soon after it).

The instances (:func:`contract_instances`) are LCPs (small integers: zero minors, ties,
continua; dense floats; condition numbers to 1e12; one ulp from singular; magnitudes
1e+-150 mixed; data near the ends of the float range), sliding contact problems and sticking
(planar) contact problems, all seeded.  A broken promise raises :class:`ContractViolation`
naming the instance and the property.

Importable without pytest.  Example::

    >>> from ncopt.testing import check_method_contract, contract_instances
    >>> report = check_method_contract("enumerate", instances=contract_instances(seeds=1))
    >>> report.method, len(report.checked) > 3
    ('enumerate', True)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .errors import ContractViolation

__all__ = ["check_method_contract", "check_result", "contract_instances", "ContractReport",
           "ContractViolation", "solves_lcp", "proves_complete", "random_integer_lcp",
           "random_float_lcp", "ill_conditioned_lcp", "one_ulp_from_singular",
           "mixed_magnitude_lcp", "random_contact_problem", "scaled_lcp"]

#: the properties a method may break (``ContractViolation.property``)
PROPERTIES = ("exact", "complete", "proves", "status", "distinct", "time_limit")


@dataclass(frozen=True, kw_only=True)
class ContractReport:
    """What :func:`check_method_contract` checked: ``method``, ``variant`` (None for the
    default options), the ``checked`` instance names and the wall-clock ``time``."""

    method: str
    variant: str | None
    checked: tuple[str, ...]
    time: float


def _fail(instance: str, prop: str, what: str):
    raise ContractViolation(f"{instance}: {prop}: {what}", instance=instance, property=prop)


# -- instances -------------------------------------------------------------------------------
def random_integer_lcp(seed: int, max_k: int = 5):
    """Small integer entries in [-2, 2]: zero minors, ties, degenerate solutions, continua."""
    from .lcp.data import LCP

    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, max_k + 1))
    return LCP(rng.integers(-2, 3, (k, k)).astype(float), rng.integers(-2, 3, k).astype(float))


def random_float_lcp(seed: int, k_range=(3, 8)):
    """Dense standard-normal M and q (generic: nondegenerate with probability 1)."""
    from .lcp.data import LCP

    rng = np.random.default_rng(1000 + seed)
    k = int(rng.integers(k_range[0], k_range[1] + 1))
    return LCP(rng.standard_normal((k, k)), rng.standard_normal(k))


def ill_conditioned_lcp(seed: int, k: int = 6):
    """M = U diag(1 .. 1e-12) V with random orthogonal U, V: condition number 1e12."""
    from .lcp.data import LCP

    rng = np.random.default_rng(2000 + seed)
    U, _ = np.linalg.qr(rng.standard_normal((k, k)))
    V, _ = np.linalg.qr(rng.standard_normal((k, k)))
    return LCP(U @ np.diag(np.logspace(0, -12, k)) @ V, rng.standard_normal(k) * 1e-6)


def one_ulp_from_singular(seed: int, k: int = 3):
    """An integer LCP with one principal 2x2 minor exactly singular, then one of its
    entries moved by one ulp: the minor is nonzero but within rounding of zero."""
    from .lcp.data import LCP

    rng = np.random.default_rng(3000 + seed)
    M = rng.integers(-4, 5, (k, k)).astype(float)
    i, j = rng.choice(k, 2, replace=False)
    p, t, r, s = (float(rng.integers(1, 4)) * float(rng.choice([-1, 1])) for _ in range(4))
    M[i, i], M[i, j], M[j, i], M[j, j] = p * r, p * s, t * r, t * s  # rank one: det = 0
    direction = np.inf if rng.random() < 0.5 else -np.inf
    r, s = (i, i) if rng.random() < 0.5 else (j, j)
    M[r, s] = np.nextafter(M[r, s], direction)
    return LCP(M, rng.integers(-3, 4, k).astype(float))


def mixed_magnitude_lcp(seed: int, k: int = 4, spread: int = 150):
    """Entries of magnitude 10^-spread .. 10^spread mixed in one problem."""
    from .lcp.data import LCP

    rng = np.random.default_rng(4000 + seed)
    mag = 10.0 ** rng.integers(-spread, spread + 1, (k, k + 1))
    A = rng.standard_normal((k, k + 1)) * mag
    return LCP(A[:, :k], A[:, k])


def scaled_lcp(lcp, row_exp, col_exp, q_exp: int = 0):
    """``R M C``, ``R q 2^q_exp`` with R = diag(2^row_exp), C = diag(2^col_exp): exact when
    the products stay in the float range (the caller chooses exponents so they do)."""
    from .lcp.data import LCP

    M = np.ldexp(np.asarray(lcp.M), np.add.outer(row_exp, col_exp).astype(int))
    q = np.ldexp(np.asarray(lcp.q), (np.asarray(row_exp) + q_exp).astype(int))
    return LCP(M, q)


#: named LCPs of issue 9 (each was once a wrong complete=True or a non-solution) and the
#: classic shapes (a fold, a cusp, a continuum, a solution beyond the float range)
NAMED_LCPS = {
    "fold": ([[-1.0]], [1.0]),
    "cusp": ([[1.0, 2.0], [2.0, 1.0]], [-1.0, -1.0]),
    "zero_continuum": ([[0.0, 0.0], [0.0, 0.0]], [0.0, 0.0]),
    "beyond_float_range": ([[1e-200]], [-1e200]),
    "near_singular_minor": ([[-1.999999999999999, 3.0], [4.0, -5.999999999999999]], [-1.0, 0.0]),
    "solutions_as_large_as_the_data": ([[-3.0, 2.0], [1.0, -1.0]], [1e15, 1.0]),
    "near_float_max": ([[2 * 4.25e307, -3 * 4.25e307], [-4.25e307, -3 * 4.25e307]],
                       [2 * 4.25e307, 3 * 4.25e307]),
    "lemke_overflow": ([[-1e307, -2e307], [0.0, -1e307]], [-1e307, -1e307]),
    "entries_near_1e300": ([[1e300, -2e300], [-3e300, 1e300]], [-1e300, 2e300]),
    "subnormal": ([[5e-324, -1.5e-323], [-1e-323, 5e-324]], [-5e-324, 1e-323]),
}


def random_contact_problem(seed: int, *, sticking: bool = False, max_k: int = 3):
    """A planar multibody system at one instant with small integer data, as a
    ContactProblem: ``C = A A^T + n I`` (A in [-2, 2]), contact rows J and tangent rows T
    in [-2, 2], friction mu in {1/2, 1, 3/2, 2}, generalized forces Q in [-3, 3];
    unilateral contacts (one in four bilateral), sliding with slip +-1 -- or, with
    ``sticking``, at least one contact at rest (zero slip: it sticks or starts to slip).
    Small integers make ties, static indeterminacy and continua; every float is exact."""
    from .errors import NcoptError
    from .lcp.view import as_problem
    from .mechanics.contact_problem import ContactProblem

    rng = np.random.default_rng(5000 + seed + (10_000 if sticking else 0))
    while True:
        k = int(rng.integers(1, max_k + 1))
        n = k + int(rng.integers(1, 3))
        A = rng.integers(-2, 3, (n, n)).astype(float)
        J = rng.integers(-2, 3, (k, n)).astype(float)
        T = rng.integers(-2, 3, (k, n)).astype(float)
        if np.linalg.matrix_rank(J) < k or not np.abs(T).sum(axis=1).all():
            continue
        slip = rng.choice([-1.0, 1.0], k)
        if sticking:
            slip[rng.choice(k, int(rng.integers(1, k + 1)), replace=False)] = 0.0
        kinds = tuple("bilateral" if rng.random() < 0.25 else "unilateral" for _ in range(k))
        try:
            prob = ContactProblem.from_mechanics_values(
                scene="contract", parameters={"seed": seed, "sticking": sticking},
                contact_names=tuple(f"c{j}" for j in range(k)), kinds=kinds,
                coordinate_names=tuple(f"q{i}" for i in range(n)), C=A @ A.T + n * np.eye(n),
                h=np.zeros(n), Q=rng.integers(-3, 4, n).astype(float), J=J,
                Jdot_qdot=np.zeros(k), T=T, slip=slip, gap=np.zeros(k), gap_rate=np.zeros(k),
                mu=rng.choice([0.5, 1.0, 1.5, 2.0], k), q=np.zeros(n), qdot=np.zeros(n))
            view = as_problem(prob)
        except NcoptError:
            continue  # e.g. redundant contacts: draw again
        if not view.no_pairs and view.identify_by_physics == sticking and view.k <= 6:
            return prob


def contract_instances(kinds=("lcp", "sliding", "sticking"), *, seeds: int = 6) -> tuple:
    """``(name, problem)`` pairs the contract runs on: for ``"lcp"`` the named LCPs and
    ``seeds`` of each seeded family (twice as many small-integer ones); for ``"sliding"``
    and ``"sticking"`` ``seeds`` contact problems each (:func:`random_contact_problem`)."""
    from .lcp.data import LCP

    out = []
    if "lcp" in kinds:
        out += [(f"lcp {name}", LCP(M, q)) for name, (M, q) in NAMED_LCPS.items()]
        for fam, n in ((random_integer_lcp, 2 * seeds), (random_float_lcp, seeds),
                       (ill_conditioned_lcp, seeds), (one_ulp_from_singular, seeds),
                       (mixed_magnitude_lcp, seeds)):
            out += [(f"lcp {fam.__name__}({s})", fam(s)) for s in range(n)]
    for kind in ("sliding", "sticking"):
        if kind in kinds:
            out += [(f"{kind} random_contact_problem({s})",
                     random_contact_problem(s, sticking=kind == "sticking"))
                    for s in range(seeds)]
    return tuple(out)


# -- the reference: every basis in exact arithmetic ------------------------------------------
def _fractions(row):
    return [Fraction(int(v.p), int(v.q)) for v in row]


def _lcp_data(lcp):
    em, eq = lcp.exact
    return [_fractions(r) for r in em.entries], _fractions(eq)


def solves_lcp(lcp, z) -> bool:
    """Is the exact rational z a solution of the LCP's exact data?  (Independent of any
    method: plain Fractions, ``w = M z + q``, ``z, w >= 0``, ``z_i w_i = 0``.)"""
    M, q = _lcp_data(lcp)
    return _solves_lcp(M, q, [Fraction(v) for v in z])


def _solves_lcp(M, q, z) -> bool:
    """Exact z >= 0, w = M z + q >= 0, z_i w_i = 0 -- in plain Fractions."""
    if len(z) != len(q) or any(v < 0 for v in z):
        return False
    for i, row in enumerate(M):
        wi = q[i] + sum((a * zj for a, zj in zip(row, z, strict=True) if zj), Fraction(0))
        if wi < 0 or (wi and z[i]):
            return False
    return True


def _solves_mapping(view, x, y) -> bool:
    """Exact x, y >= 0, x_i y_i = 0 and ``A1 x - A2 y = B`` of (2.3)."""
    A1, A2, B = view.mapping.exact
    A1, A2, B = [_fractions(r) for r in A1.entries], [_fractions(r) for r in A2.entries], \
        _fractions(B)
    if len(x) != len(B) or len(y) != len(B) or any(v < 0 for v in (*x, *y)):
        return False
    if any(a and b for a, b in zip(x, y, strict=True)):
        return False
    return all(sum((a * v for a, v in zip(A1[i], x, strict=True)), Fraction(0))
               - sum((a * v for a, v in zip(A2[i], y, strict=True)), Fraction(0)) == B[i]
               for i in range(len(B)))


def _reference(view):
    """``(points, continuum)``: every solution, as (x, y) of the mapping (z, w of an LCP)."""
    from .solvers.enumerate_ import brute_force_exact

    lcp = view.source if view.kind == "lcp" else view.solving_lcp
    zs, continuum = brute_force_exact(lcp)
    M, q = _lcp_data(lcp)
    swap = set(() if view.kind == "lcp" else view.solving_basis)
    points = set()
    for z in zs:
        z = tuple(Fraction(v) for v in z)
        w = tuple(q[i] + sum((a * zj for a, zj in zip(M[i], z, strict=True)), Fraction(0))
                  for i in range(len(q)))
        y = tuple(w[i] if i in swap else z[i] for i in range(len(z)))
        x = tuple(z[i] if i in swap else w[i] for i in range(len(z)))
        points.add((x, y))
    return points, continuum


def _physics_key(prob, x, y) -> tuple:
    phys = prob.physical(np.array([float(v) for v in x]), np.array([float(v) for v in y]),
                         exact=(list(x), list(y)))
    return tuple(phys["reactions"].tolist()) + tuple(
        () if phys["tangential_reactions"] is None else phys["tangential_reactions"].tolist())


# -- the contract --------------------------------------------------------------------------
def check_result(sols, problem, name: str = "problem", *, proves: bool,
                 must_complete: bool = False) -> None:
    """Check one result ``sols = ncopt.solve(problem, ...)`` against the contract (all
    properties but ``time_limit``); ``proves``: the method may claim completeness;
    ``must_complete``: it must, here.  Raises :class:`ContractViolation`."""
    from .lcp.view import as_problem
    from .solvers.results import Status

    view = as_problem(problem)
    ref, continuum = _reference(view)
    found = []
    for s in sols.solutions:
        if s.exact is None or s.exact_w is None:
            _fail(name, "exact", "a solution without exact values")
        if view.kind == "lcp":
            M, q = _lcp_data(view.source)
            z = tuple(Fraction(v) for v in s.exact)
            if not _solves_lcp(M, q, z):
                _fail(name, "exact", f"reported z = {z} is not a solution")
            w = tuple(Fraction(v) for v in s.exact_w)
            found.append((w, z))
        else:
            x, y = tuple(Fraction(v) for v in s.exact_w), tuple(Fraction(v) for v in s.exact)
            if not _solves_mapping(view, x, y):
                _fail(name, "exact", f"reported (x, y) = {(x, y)} is not a solution of (2.3)")
            found.append((x, y))
    st = sols.status
    n = len(sols.solutions)
    if (st is Status.SOLVED and n == 0) or (st is Status.NO_SOLUTION and n):
        _fail(name, "status", f"{st.value} with {n} solution(s)")
    if st is Status.CONTINUUM and not continuum:
        _fail(name, "status", "claims a continuum that does not exist")
    if sols.complete and st in (Status.LIMIT_REACHED, Status.FAILED):
        _fail(name, "status", f"complete=True with status {st.value}")
    if sols.count != (math.inf if st is Status.CONTINUUM else n):
        _fail(name, "status", f"count {sols.count} for {n} solution(s) and status {st.value}")
    physical = view.identify_by_physics
    keys = [_physics_key(view.contact, *p) for p in found] if physical else found
    if len(set(keys)) != len(keys):
        _fail(name, "distinct", "a solution is listed twice")
    if sols.complete and not proves:
        _fail(name, "complete", "claims completeness the method cannot prove")
    if must_complete and not sols.complete:
        _fail(name, "proves", f"no proof of completeness here ({sols.message})")
    if view.kind == "lcp":  # every vertex of a piece is an exact solution
        M, q = _lcp_data(view.source)
        for p in sols.pieces:
            if not all(_solves_lcp(M, q, [Fraction(v) for v in z]) for z in p.vertices):
                _fail(name, "exact", "a vertex of a reported piece is not a solution")
    if sols.pieces_complete and not sols.complete:
        _fail(name, "complete", "every piece, but not every solution?")
    if not sols.complete:
        if not continuum and not physical and not set(found) <= ref:
            _fail(name, "exact", "reported solutions that exact enumeration does not have")
        return
    _check_complete(sols, view, name, ref, continuum, set(found), set(keys))


def _check_complete(sols, view, name, ref, continuum, found, keys) -> None:
    from .solvers.results import Status

    if view.identify_by_physics and sols.status is not Status.CONTINUUM:
        want = {_physics_key(view.contact, *p) for p in ref}
        if not want <= keys or (not continuum and want != keys):
            _fail(name, "complete", f"complete=True with {len(keys)} physical solution(s), "
                                    f"but exact enumeration has {len(want)}")
        return
    if continuum:
        if sols.status is not Status.CONTINUUM:
            _fail(name, "complete", "complete but missed the continuum")
        if not sols.degenerate:
            _fail(name, "status", "a continuum must be flagged degenerate")
        if not (sols.pieces and sols.pieces_complete):
            _fail(name, "complete", "the pieces of the continuum are not described")
        for _x, y in ref | found:
            if not any(p.contains(y) for p in sols.pieces):
                _fail(name, "complete", f"solution {y} lies on no reported piece")
        return
    if found != ref:
        _fail(name, "complete", f"complete=True with {sorted(found)}, but the solutions are "
                                f"{sorted(ref)}")
    if sols.pieces != () or not sols.pieces_complete:
        _fail(name, "complete", "a finite solution set has no pieces")


def _time_limit_instance():
    """A dense contact-like LCP with k = 22 (enumeration would visit 2^22 bases)."""
    from .studies.bench import contact_like_lcp

    return contact_like_lcp(22, seed=6000)


def proves_complete(method: str, options=None) -> bool:
    """May ``method`` with these options claim completeness?  (``MethodInfo.proves_complete``,
    or that of the variant whose options these include; ``"auto"``: yes.)"""
    from .solvers import method_info

    if method == "auto":
        return True
    info = method_info(method)
    options = options or {}
    for v in info.variants:
        if all(k in options and options[k] == val for k, val in v.options.items()):
            return v.proves_complete
    return info.proves_complete


def check_method_contract(method: str, *, variant: str | None = None, instances=None,
                          time_limit: float = 60.0, check_time_limit: bool = True,
                          limit: float = 0.2, slack: float = 3.0) -> ContractReport:
    """Check that ``ncopt.solve(..., method=method)`` keeps the contract (module docstring).

    Parameters
    ----------
    method : str
        A registered method (:func:`ncopt.available_methods`) or ``"auto"``.
    variant : str, optional
        One of ``method_info(method).variants`` (e.g. ``"highs"`` of the MILP): its
        options are passed and its ``proves_complete`` applies.
    instances : iterable of (name, problem), optional
        Default :func:`contract_instances` (LCPs, sliding and sticking contact problems).
    time_limit : float
        The ``time_limit=`` of each solve (generous: these instances are small).
    check_time_limit : bool
        Also check that ``time_limit=limit`` is honoured on a hard LCP: once the method is
        loaded (a first call: imports, compiled kernels), the call returns within
        ``limit + slack`` seconds, its status honest.

    Returns
    -------
    ContractReport

    Raises
    ------
    ContractViolation
        Naming the instance and the property broken (``exc.instance``, ``exc.property``).
    """
    from ._common import validate as iv
    from .errors import OptionError
    from .solvers import method_info, solve

    t0 = time.perf_counter()
    time_limit = iv.time_limit(time_limit)
    limit = iv.time_limit(limit, "limit")
    slack = iv.time_limit(slack, "slack")
    check_time_limit = iv.flag("check_time_limit", check_time_limit)
    if method == "auto":
        if variant is not None:
            raise OptionError(f"variant must be None for method='auto', got {variant!r}")
        options, proves = {}, True  # auto chooses among the complete methods
    else:
        v = method_info(method).variant(variant)
        options, proves = dict(v.options), v.proves_complete
    checked = []
    for name, problem in (contract_instances() if instances is None else instances):
        sols = solve(problem, method=method, time_limit=time_limit, **options)
        if method != "auto" and sols.method != method:
            _fail(name, "status", f"method {sols.method!r} ran, not {method!r}")
        check_result(sols, problem, name, proves=proves, must_complete=proves)
        checked.append(name)
    if check_time_limit:
        name = f"lcp dense k = 22 under time_limit = {limit:g} s"
        lcp = _time_limit_instance()
        solve(lcp, method=method, time_limit=limit, **options)  # loads it (imports, kernels)
        start = time.perf_counter()
        sols = solve(lcp, method=method, time_limit=limit, **options)
        took = time.perf_counter() - start
        if took > limit + slack:
            _fail(name, "time_limit", f"returned after {took:.3g} s")
        if sols.complete and not proves:
            _fail(name, "complete", "claims completeness the method cannot prove")
        if sols.complete and sols.status in (sols.status.LIMIT_REACHED, sols.status.FAILED):
            _fail(name, "status", f"complete=True with status {sols.status.value}")
        checked.append(name)
    return ContractReport(method=method, variant=variant, checked=tuple(checked),
                          time=time.perf_counter() - t0)
