"""One instant of a mechanism made into the fields of a :class:`~ncopt.ContactProblem`:
the checks of the given data, and Lagrange's equations at the instant reduced to contact
space (:meth:`ncopt.ContactProblem.from_mechanics_values` is the public door)."""

from __future__ import annotations

import numpy as np

from .._common import validate as iv
from .._common.frozen import FrozenMapping
from ..errors import ProblemError, SceneError
from .friction import checked_laws
from .reduction import reduce_mechanics

__all__ = ["KINDS", "MODES", "ZERO_SLIP", "checked_fields", "gap_terms", "instant_fields",
           "negligible", "rate_terms"]

KINDS = ("bilateral", "unilateral")
#: What a contact does in a solution (:attr:`ncopt.Solution.modes`).
MODES = ("open", "stick", "slip", "sliding")

#: Relative size below which a gap, gap rate or slip velocity counts as zero: relative to
#: the terms it is the sum of (:func:`negligible`).
ZERO_SLIP = 1e-9


def negligible(value, terms):
    """Whether a sum is zero at the instant, relative to the terms it is made of.

    The one zero rule of a slip, a gap rate and a gap (every module that decides one
    calls this): ``value = sum_i terms_i`` (up to rounding) is zero when

        |value| <= ZERO_SLIP * sum_i |terms_i|,

    e.g. the slip ``s_j = sum_i T_ji qdot_i`` of contact j against the sizes
    ``|T_ji qdot_i|`` of its terms.  The rule is scale-free: lengths, masses and the
    time scale multiply value and terms alike, so a body 2^-30 m long slipping at
    1e-10 m/s slides, and a rolling ball whose float slip is 1e-17 from terms of size
    1 rolls.  An exact 0 is zero whatever the terms (also NaN ones: a 3D contact at rest
    has no slip direction), so a body at rest, with all terms 0, is at rest.  A vector
    sum (the slip of a 3D contact) passes the lengths of its vector terms.

    Parameters
    ----------
    value : float or array (...)
    terms : array (..., m)
        The terms of each value (last axis; m = 0 allowed: only an exact 0 is zero).

    Returns
    -------
    bool or bool array (...)
    """
    value = np.asarray(value, dtype=float)
    terms = np.asarray(terms, dtype=float)
    scale = np.sum(np.abs(terms), axis=-1) if terms.size else np.zeros(value.shape)
    with np.errstate(invalid="ignore"):
        out = (value == 0) | (np.abs(value) <= ZERO_SLIP * scale)
    return bool(out) if out.ndim == 0 else out


def gap_terms(J, q):
    """The position terms of the gaps for :func:`negligible`: the coordinates' parts
    ``J_ji q_i`` (k, n); none (k, 0) when q is not the coordinates of the velocities
    (a URDF's quaternion: 7 entries for 6 velocities; its gaps are 0 by construction)."""
    J = np.asarray(J, dtype=float)
    q = np.asarray(q, dtype=float).reshape(-1)
    if J.shape[-1] != q.size:
        return np.zeros(J.shape[:-1] + (0,))
    return J * q


def rate_terms(rows, qdot, value):
    """The terms of ``value_j = sum_i rows_ji qdot_i + e_j`` for :func:`negligible`:
    ``rows_ji qdot_i`` and the explicit remainder ``e_j = value_j - rows_j . qdot`` (a
    time term, e.g. a moving surface; rounding otherwise), ``(k, n + 1)``."""
    rows = np.asarray(rows, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    value = np.asarray(value, dtype=float)
    products = rows * qdot[..., None, :]
    rest = value - products.sum(axis=-1)
    return np.concatenate([products, rest[..., None]], axis=-1)


def checked_fields(problem) -> dict:
    """The fields of a ContactProblem being constructed, checked and frozen (name ->
    value); each error names the field."""
    G = iv.square_matrix("G", problem.G)
    k = G.shape[0]
    H = iv.real_matrix("H", problem.H, (k, k))
    c = iv.real_vector("c", problem.c, k)
    kinds = tuple(problem.kinds)
    if len(kinds) != k or any(kd not in KINDS for kd in kinds):
        raise ProblemError(f"kinds must be {k} of 'bilateral'/'unilateral', got {problem.kinds!r}")
    names = tuple(problem.contact_names)
    if len(names) != k:
        raise ProblemError(f"contact_names must have {k} entries, got {len(names)}")
    sticking = tuple(int(j) for j in problem.sticking)
    if sorted(set(sticking)) != list(sticking) or any(not 0 <= j < k for j in sticking):
        raise ProblemError(f"sticking must be increasing contact indices in [0, {k}), "
                           f"got {problem.sticking!r}")
    tangential = None
    if sticking:
        s = len(sticking)
        t = dict(problem.tangential or {})
        shapes = {"W_TN": (s, k), "W_TT": (s, s), "H_T": (s, k)}
        tangential = {key: iv.real_matrix(f"tangential[{key!r}]", t.get(key), shape)
                      for key, shape in shapes.items()}
        for key in ("c_T", "mu"):
            tangential[key] = iv.real_vector(f"tangential[{key!r}]", t.get(key), s)
        if "loads" in t:
            tangential["loads"] = FrozenMapping({
                str(n): iv.real_vector(f"tangential load direction {n!r}", d, s)
                for n, d in dict(t["loads"]).items()})
        tangential = FrozenMapping(tangential)
    loads = FrozenMapping({
        str(n): iv.real_vector(f"load direction {n!r}", d, k)
        for n, d in dict(problem.load_directions).items()})
    return {"G": G, "H": H, "c": c, "kinds": kinds, "contact_names": names,
            "load_directions": loads, "sticking": sticking, "tangential": tangential,
            "parameters": FrozenMapping(dict(problem.parameters)),
            "laws": checked_laws(problem.laws, names, problem.mechanics)}


def instant_fields(*, scene, parameters, contact_names, kinds, coordinate_names, C, h, Q, J,
                   Jdot_qdot, T, slip, gap, gap_rate, mu, q, qdot, load_directions=None,
                   Tdot_qdot=None, load_forces=None, laws=None, exact_mechanics=None) -> dict:
    """The ContactProblem fields of the mechanics at one instant (the parameters of
    :meth:`ncopt.ContactProblem.from_mechanics_values`): the data checked (a symmetric
    positive definite C, finite arrays, closed contacts, a friction law's first slope),
    the sticking contacts found (zero slip, with friction), and the reduction to contact
    space (:func:`ncopt.mechanics.reduction.reduce_mechanics`).

    Zero is decided by :func:`negligible`, each value against its terms: the slip
    ``slip_j`` against ``T_ji qdot_i`` and the remainder ``slip_j - T_j . qdot`` (an
    explicit time term, e.g. a moving belt under a body at rest), the gap rate likewise
    with the rows of J, and the gap ``gap_j`` against the coordinates' parts ``J_ji q_i``
    (the position terms this function sees; the geometry of point contacts,
    :class:`~ncopt.mechanics.geometry.ContactGeometry`, decides their gaps first)."""
    n = len(coordinate_names)
    C = iv.square_matrix("mass matrix C", C, n, error=SceneError)
    if not np.allclose(C, C.T, rtol=1e-12, atol=1e-14 * max(1.0, np.abs(C).max())):
        raise SceneError("mass matrix C is not symmetric")
    try:
        np.linalg.cholesky(C)
    except np.linalg.LinAlgError:
        eig = np.linalg.eigvalsh(C)
        raise SceneError(f"mass matrix C is not positive definite at {dict(parameters)} "
                         f"(smallest eigenvalue {eig[0]:.3g}): check the masses and "
                         "radii of gyration") from None
    arrays = dict(h=h, Q=Q, J=J, T=T, slip=slip, gap=gap, gap_rate=gap_rate, mu=mu,
                  q=q, qdot=qdot, Jdot_qdot=Jdot_qdot)
    if Tdot_qdot is not None:
        arrays["Tdot_qdot"] = Tdot_qdot
    for label, arr in arrays.items():
        arr = np.asarray(arr, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise SceneError(f"{label} is not finite at {dict(parameters)}")
        arrays[label] = arr
    h, Q, J, T, slip = (arrays[x] for x in ("h", "Q", "J", "T", "slip"))
    gap, gap_rate, mu, q, qdot = (arrays[x] for x in ("gap", "gap_rate", "mu", "q", "qdot"))
    # the zero rule (negligible): each value against its terms -- the slip's and the gap
    # rate's rows times qdot (and an explicit time term), the gap's J_ji q_i
    stuck = negligible(slip, rate_terms(T, qdot, slip))
    closed = negligible(gap, gap_terms(J, q))
    sustained = negligible(gap_rate, rate_terms(J, qdot, gap_rate))
    for j, name in enumerate(contact_names):
        if not closed[j]:
            raise SceneError(f"contact {name!r} is not closed at the given state "
                             f"(gap {gap[j]:.3g}); ncopt treats active contacts only")
        if not sustained[j]:
            raise SceneError(f"contact {name!r} is opening or closing at the given state "
                             f"(gap rate {gap_rate[j]:.3g}); sustained contact needs 0")
        if mu[j] < 0:
            raise SceneError(f"contact {name!r}: friction coefficient mu must be "
                             f"non-negative, got {mu[j]}")
    laws = checked_laws(laws, contact_names, True)
    for j, law in enumerate(laws or ()):
        if law is not None and float(law.slope[0]) != mu[j]:
            raise SceneError(f"contact {contact_names[j]!r}: mu must be the first slope "
                             f"of its friction law, {law.slope[0]}, got {mu[j]}")
    sticking = tuple(j for j in range(len(contact_names)) if stuck[j] and mu[j] > 0)
    if Tdot_qdot is None:
        if sticking and np.any(qdot != 0):
            names = ", ".join(repr(contact_names[j]) for j in sticking)
            raise SceneError(f"contact {names} sticks (zero slip) while the system moves "
                             "(qdot != 0): its tangential acceleration needs the term "
                             "Tdot qdot, which this scene does not provide (pass "
                             "Tdot_qdot)")
        Tdqd = np.zeros(len(contact_names))  # quadratic in qdot
    else:
        Tdqd = arrays["Tdot_qdot"]
    Jdqd = arrays["Jdot_qdot"]
    W, Hx, cx = reduce_mechanics(C[None], h[None], J[None], Jdqd[None], T[None],
                                 Tdqd[None], slip[None], stuck[None], Q[None], mu[None],
                                 tangents=sticking)
    W, Hx, cx = W[0], Hx[0], cx[0]
    k = len(contact_names)
    D = np.diag(np.where(stuck, 0.0, mu * np.sign(slip)))
    loads = dict(load_directions or {})
    tangential = None
    if load_forces:
        Jf = np.vstack([J, T[list(sticking)]])
        dcf = {name: Jf @ np.linalg.solve(C, np.asarray(dQ, dtype=float))
               for name, dQ in dict(load_forces).items()}
        loads = {name: d[:k] for name, d in dcf.items()}
    if sticking:
        tangential = {"W_TN": W[k:, :k], "W_TT": W[k:, k:], "H_T": Hx[k:], "c_T": cx[k:],
                      "mu": mu[list(sticking)]}
        if load_forces:
            tangential["loads"] = {name: d[k:] for name, d in dcf.items()}
    mech = FrozenMapping({
        name: iv.readonly(np.array(value, dtype=float)) for name, value in (
            ("C", C), ("h", h), ("Q", Q), ("J", J), ("Jdot_qdot", Jdqd), ("T", T),
            ("Tdot_qdot", Tdqd), ("D", D), ("q", q), ("qdot", qdot), ("slip", slip),
            ("mu", mu))})
    return dict(G=W[:k, :k], H=Hx[:k], c=cx[:k], kinds=tuple(kinds),
                contact_names=tuple(contact_names), scene=scene, parameters=parameters,
                coordinate_names=tuple(coordinate_names), mechanics=mech,
                load_directions=loads, sticking=sticking, tangential=tangential, laws=laws,
                exact_mechanics=exact_mechanics)
