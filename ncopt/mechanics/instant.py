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

__all__ = ["KINDS", "MODES", "ZERO_SLIP", "check_lost_gap", "checked_fields",
           "check_mass_range", "exact_space", "gap_terms", "instant_fields", "lost_terms",
           "negligible", "range_error",
           "rate_terms", "refuse_lost", "slip_terms", "vector_terms"]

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


def vector_terms(rows, qdot):
    """The lengths ``|B^T Jv_i qdot_i|`` of the vector terms of 3D slips, for
    :func:`negligible`: ``rows`` (..., k, 2, n) or (..., 2, n) are the tangent-plane rows
    ``B^T Jv`` of each contact, ``qdot`` (..., n); returns (..., k, n) or (..., n).  Each
    length is a ``hypot`` (no underflowing squares)."""
    rows = np.asarray(rows, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    q = qdot.reshape(qdot.shape[:-1] + (1,) * (rows.ndim - qdot.ndim - 1) + qdot.shape[-1:])
    products = rows * q[..., None, :]
    return np.hypot(products[..., 0, :], products[..., 1, :])


def slip_terms(T, qdot, slip, three=(), planes=None):
    """The terms of each contact's slip for :func:`negligible` -- the one zero rule of
    slips, which Scene.problem and the sweeps apply alike: the friction row's parts
    ``T_ji qdot_i`` and the remainder (:func:`rate_terms`), and for the 3D contacts
    ``three`` the lengths of the slip's vector terms (:func:`vector_terms` of their
    tangent-plane rows ``planes``, (..., 2 k, n); a remainder of 0), which weigh a slip
    that is a rounding across every term's direction as zero.  Returns (..., k, n + 1)."""
    terms = rate_terms(T, qdot, slip)
    three = list(three)
    if three and planes is not None:
        planes = np.asarray(planes, dtype=float)
        rows = planes.reshape(planes.shape[:-2] + (-1, 2) + planes.shape[-1:])
        terms[..., three, :-1] = vector_terms(rows, qdot)[..., three, :]
        terms[..., three, -1] = 0.0
    return terms


def lost_terms(rows, x) -> bool:
    """Whether one contact's terms underflowed: some product ``rows_ri x_i`` of two
    nonzero floats is 0 (``rows`` (r, n): its friction row or a 3D contact's two
    tangent-plane rows with ``x = qdot`` for a slip, its normal row J_j with qdot for a
    gap rate or with q for a gap).  Its float sum 0 is then not the exact 0 that
    :func:`negligible` calls zero whatever the terms: a body 1e-200 long turning at
    1e-200 rad/s slips (or separates) at 1e-400, and by the scale-free rule it slides
    (or opens)."""
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    x = np.asarray(x, dtype=float).reshape(1, -1)
    if rows.shape[-1] != x.shape[-1]:
        return False  # q not the coordinates of the velocities (a URDF's quaternion)
    with np.errstate(invalid="ignore"):
        return bool(((rows != 0) & (x != 0) & (rows * x == 0)).any())


#: What each quantity's terms are and what the floats cannot decide, for :func:`refuse_lost`.
_LOST = {"slip": ("the friction row times qdot", "qdot", "it slides or sticks"),
         "gap rate": ("the normal row J times qdot", "qdot",
                      "it separates, penetrates or stays in contact"),
         "gap": ("the normal row J times q", "q", "it is closed or open")}


def refuse_lost(name: str, rows, x, quantity: str = "slip") -> None:
    """The SceneError of a contact whose slip, gap rate or gap (``quantity``) is 0 in
    floats while its terms underflowed (:func:`lost_terms`)."""
    terms, xname, undecided = _LOST[quantity]
    raise SceneError(f"contact {name!r}: its {quantity} is 0 in floats, but the products of "
                     f"its terms ({terms}) underflow below the float range (row "
                     f"{np.asarray(rows).tolist()}, {xname} {np.asarray(x).tolist()}): "
                     f"ncopt cannot tell whether {undecided}; multiply the lengths "
                     "or the velocities by one power of two into the float range")


def check_lost_gap(name: str, row, gap, gap_rate, q, qdot) -> None:
    """Refuse (:func:`refuse_lost`) a contact whose gap rate or gap is 0 in floats while
    the products of its terms -- its normal row J_j times qdot, or times q -- underflowed
    (:func:`lost_terms`): the exact value may be of their size, which the zero rule
    weighs as nonzero (separating or penetrating, open), not the exact 0 it calls
    sustained or closed."""
    if gap_rate == 0 and lost_terms(row, qdot):
        refuse_lost(name, row, qdot, "gap rate")
    if gap == 0 and lost_terms(row, q):
        refuse_lost(name, row, q, "gap")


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
        check_mass_range(C, coordinate_names, parameters)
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
        check_lost_gap(name, J[j], gap[j], gap_rate[j], q, qdot)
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
    for j in sticking:
        if slip[j] == 0 and lost_terms(T[j], qdot):
            refuse_lost(contact_names[j], T[j], qdot)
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
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is handled below
        W, Hx, cx = reduce_mechanics(C[None], h[None], J[None], Jdqd[None], T[None],
                                     Tdqd[None], slip[None], stuck[None], Q[None], mu[None],
                                     tangents=sticking)
    W, Hx, cx = W[0], Hx[0], cx[0]
    k = len(contact_names)
    if not (np.isfinite(W).all() and np.isfinite(Hx).all() and np.isfinite(cx).all()):
        # an intermediate overflowed (or the data are beyond the float range): reduce the
        # floats' exact values and round once (:func:`exact_space`)
        W, Hx, cx = exact_space(
            dict(C=C, h=h, J=J, Jdot_qdot=Jdqd, T=T, Tdot_qdot=Tdqd, slip=slip, Q=Q, mu=mu),
            stuck, sticking, contact_names, parameters, load_forces)
    check_delassus_range(W, contact_names, sticking, parameters)
    D = np.diag(np.where(stuck, 0.0, mu * np.sign(slip)))
    loads = dict(load_directions or {})
    tangential = None
    if load_forces:
        Jf = np.vstack([J, T[list(sticking)]])
        with np.errstate(over="ignore", invalid="ignore"):
            dcf = {name: Jf @ np.linalg.solve(C, np.asarray(dQ, dtype=float))
                   for name, dQ in dict(load_forces).items()}
        for name, d in dcf.items():
            if not np.isfinite(d).all():
                raise SceneError(f"the load direction of {name!r} (its free accelerations per "
                                 "unit load, Jf C^-1 dQ/d(load)) is beyond the float range, "
                                 f"from the masses (at {_extreme(parameters)}); "
                                 f"{_MASS_ADVICE}")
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


#: The smallest normal float: a mass matrix with a nonzero entry below it has lost
#: precision (subnormal) or its inverse -- the contact-space matrix -- overflows.
TINY = float(np.finfo(float).tiny)


def _extreme(parameters) -> str:
    """The parameters whose squares leave the float range (``|p| < 2^-511`` or
    ``> 2^511``), ``"name = value"``, for a message naming the culprit; or all of them."""
    items = {n: v for n, v in dict(parameters).items() if isinstance(v, int | float)}
    far = {n: v for n, v in items.items() if v != 0 and not 2.0**-511 < abs(v) < 2.0**511}
    return ", ".join(f"{n} = {v!r}" for n, v in (far or items).items())


def check_mass_range(C, coordinate_names, parameters) -> None:
    """Refuse a mass matrix that is not positive definite in floats because its entries
    underflowed (a mass 5e-324 times 1/2 is 0): a nonzero entry below the normal float
    range.  The problem is the same with masses and forces multiplied by a power of two
    (the reactions scale by it exactly, the accelerations do not change), which the
    message proposes.  (Subnormal entries of a positive definite C are its floats'
    business: the exact data are the mechanism's; a G beyond the float range is refused
    by :func:`exact_space`.)"""
    small = (C != 0) & (np.abs(C) < TINY)
    if not small.any():
        return
    i, j = (int(x) for x in np.argwhere(small)[0])
    names = tuple(coordinate_names)
    where = names[i] if i == j else f"{names[i]}, {names[j]}"
    raise SceneError(
        f"mass matrix C is not positive definite in floats: it has the entry "
        f"{float(C[i, j])!r} at ({where}), below the normal float range ({TINY:.4g}), at "
        f"{_extreme(parameters)}: the masses are beyond what floats resolve; "
        f"{_MASS_ADVICE}")


def check_delassus_range(W, contact_names, sticking, parameters) -> None:
    """Refuse a Delassus matrix ``W = Jf C^-1 Jf^T`` with a diagonal entry (``J_j C^-1
    J_j^T > 0``) below the normal float range: masses so large that the contact problem's
    floats have lost their precision (the float methods would see a singular matrix)."""
    d = np.abs(np.diag(W))
    small = np.flatnonzero((d != 0) & (d < TINY))
    if not small.size:
        return
    row, k = int(small[0]), len(contact_names)
    contact = contact_names[row if row < k else sticking[row - k]]
    term = "G" if row < k else "W_TT"
    raise SceneError(
        f"contact {contact!r}: the coefficient {term} of its "
        f"{'normal' if row < k else 'tangent'} row is {float(W[row, row])!r}, below the "
        f"normal float range ({TINY:.4g}), from the masses (at {_extreme(parameters)}): a "
        f"contact problem holds floats, so ncopt cannot represent this instant; "
        f"{_MASS_ADVICE}")


_MASS_ADVICE = ("multiply the masses and the forces by one power of two 2^k into the float "
                "range (the reactions scale by 2^k exactly, the accelerations do not "
                "change)")
_LOAD_ADVICE = ("divide the loads (forces, torques, gravity) by a power of two 2^k (the "
                "reactions and accelerations scale by 2^-k exactly)")


def exact_space(m, stuck, sticking, contact_names, parameters, load_forces=None):
    """``(W, Hx, cx)`` of :func:`reduce_mechanics` computed exactly from the floats of the
    mechanics ``m`` and rounded once: the float reduction overflowed.

    Raises
    ------
    SceneError
        An entry whose exact value is beyond the float range: the term (a normal row's
        ``G``, ``H`` or ``c``, a sticking contact's tangent row), its exact size, the load
        parameter that contributes most to it (the largest exact part ``Jf C^-1 dQ/dl l``)
        and how to rescale.
    """
    from ..lcp.arithmetic import EXACT
    from ..lcp.exact import to_float
    from .rigorous_scene import magnitude

    ex = {key: EXACT.array(value) for key, value in m.items() if key not in ("slip",)}
    ex["C"] = (ex["C"] + ex["C"].T) / 2
    W, Hx, cx = (a[0] for a in reduce_mechanics(
        ex["C"][None], ex["h"][None], ex["J"][None], ex["Jdot_qdot"][None], ex["T"][None],
        ex["Tdot_qdot"][None], m["slip"][None], stuck[None], ex["Q"][None], ex["mu"][None],
        tangents=sticking, numbers=EXACT))
    rounded = [np.vectorize(to_float, otypes=[float])(a) for a in (W, Hx, cx)]
    k = len(contact_names)
    for label, exact, floats in zip(("W", "H", "c"), (W, Hx, cx), rounded, strict=True):
        bad = np.argwhere(~np.isfinite(floats))
        if not bad.size:
            continue
        idx = tuple(int(x) for x in bad[0])
        row = idx[0]
        contact = contact_names[row if row < k else sticking[row - k]]
        col = idx[-1]
        if row < k:
            term = {"W": "G" if col < k else "W_TN", "H": "H", "c": "c"}[label]
        else:
            term = {"W": "W_TN" if col < k else "W_TT", "H": "H_T", "c": "c_T"}[label]
        cause = _largest_load(m, ex, sticking, row, parameters, load_forces) \
            if label == "c" else None
        raise range_error(contact, term, row < k, magnitude(exact[idx]), m["C"], parameters,
                          cause)
    return tuple(rounded)


def range_error(contact, term, normal, size, C, parameters, load=None) -> SceneError:
    """The SceneError of a contact-space entry whose exact value ``size`` (shown) is
    beyond the float range -- the one message of the planar and circular-cone paths: the
    contact, the term (``G``, ``W_TN``, ``W_TT``: from the masses; ``H``: sliding
    friction, from the masses; ``c``, ``c_T``: a free acceleration, from ``load``, the
    largest load, or the applied forces), its normal or tangent row, and the
    power-of-two rescaling that keeps the answer."""
    if term in ("c", "c_T"):
        what, advice, cause = "the free acceleration", _LOAD_ADVICE, load
    else:
        what, advice = "the coefficient", _MASS_ADVICE
        cause = (f"the masses (C's smallest diagonal entry {float(np.diag(C).min())!r}, "
                 f"at {_extreme(parameters)})")
    return SceneError(
        f"contact {contact!r}: {what} {term} of its {'normal' if normal else 'tangent'} "
        f"row is exactly {size}, beyond the float range (~1.8e308), from {cause}: a "
        f"contact problem holds floats, so ncopt cannot represent this instant; {advice}")


def _largest_load(m, ex, sticking, row, parameters, load_forces) -> str:
    """The load parameter whose exact part ``(Jf C^-1 dQ/dl)_row l`` of a free
    acceleration is the largest, ``"the load name = value"``; else the applied forces."""
    from ..lcp.arithmetic import EXACT

    values = dict(parameters)
    Jf = np.concatenate([m["J"], m["T"][list(sticking)]]) if sticking else m["J"]
    best, size = None, None
    for name, dQ in dict(load_forces or {}).items():
        value = values.get(name)
        if not isinstance(value, int | float) or value == 0:
            continue
        part = EXACT.matmul(EXACT.array(Jf[row][None]), EXACT.solve(
            ex["C"], EXACT.array(np.asarray(dQ, dtype=float))[:, None]))[0, 0] * \
            EXACT.array(value)
        if size is None or abs(part) > size:
            best, size = f"the load {name} = {value!r}", abs(part)
    if best is not None:
        return best
    return f"the applied forces Q = {m['Q'].tolist()} (at {_extreme(parameters)})"
