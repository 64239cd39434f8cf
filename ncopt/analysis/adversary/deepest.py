"""The deepest adversarial loads of a cell enumeration or a search: the load of a cell
farthest from its facets, made exact in the family, and the Farkas certificate of a
no-solution load."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from ..._common.frozen import FrozenMapping
from ...errors import SolverError
from ..cones import dot, integer_direction
from .families import Geometry, ResolvedFamily, milp_outside, unit_vector
from .results import AdversarialLoad, ConeEvidence, NoSolutionCertificate

__all__ = ["deepest_multiple", "deepest_outside", "no_solution_certificate",
           "candidate_loads", "exact_in_family", "normalised", "family_coordinates"]


def _deepest(A, p):
    from .load_search import deepest_point

    return deepest_point(A, p)




def exact_in_family(cs, fam: ResolvedFamily | None, qf: np.ndarray) -> tuple[Fraction, ...]:
    """An exact rational load of the family (V) next to the float unit load qf."""
    from ...lcp.exact import to_fraction

    if fam is None:
        return tuple(to_fraction(v) for v in qf)
    # each integer column over its largest entry, exactly: the integers of exact
    # directions can exceed the float range
    scale = [max(abs(row[c]) for row in fam.W) or 1 for c in range(len(fam.W[0]))]
    Wi = np.array([[float(Fraction(v, m)) for v, m in zip(row, scale, strict=True)]
                   for row in fam.W])
    v, *_ = np.linalg.lstsq(Wi, qf, rcond=None)
    v = [to_fraction(x) / m for x, m in zip(v, scale, strict=True)]
    return tuple(sum((fam.W[i][c] * v[c] for c in range(len(v))), Fraction(0))
                 for i in range(cs.k))


def normalised(exact: tuple[Fraction, ...]) -> tuple[np.ndarray, tuple[Fraction, ...]]:
    """(unit float load, exact load) -- the exact load rescaled to norm 1 up to rounding."""
    from ...lcp.exact import to_fraction

    m = max(abs(v) for v in exact)
    f = np.array([float(v / m) for v in exact])
    s = to_fraction(1.0 / float(np.linalg.norm(f))) / m
    ex = tuple(v * s for v in exact)
    return np.array([float(v) for v in ex]), ex


def family_coordinates(fam: ResolvedFamily | None, q: np.ndarray):
    if fam is None:
        return None, None
    F = fam.family
    D = fam.Dn[:, fam.Dind]  # column j of D times 2^ed[j], q0 times 2^e0 (exact)
    ed = fam.ed[fam.Dind]
    with np.errstate(over="ignore", under="ignore"):
        if fam.affine:  # q = a q0 2^e0 + D 2^ed b, a positive multiple of q0 + D t
            coef, *_ = np.linalg.lstsq(np.column_stack([fam.q0n, D]), q, rcond=None)
            tind = np.ldexp(coef[1:] / coef[0], ed - fam.e0)
        else:
            coef, *_ = np.linalg.lstsq(D, q, rcond=None)
            tind = np.ldexp(coef, ed) - fam.t0
    t = np.zeros(F.D.shape[1])
    t[fam.Dind] = tind
    loads = None
    if fam.base is not None and F.names:
        loads = FrozenMapping({n: fam.base[n] + float(t[i])
                                        for i, n in enumerate(F.names)})
    return t, loads


def deepest_multiple(cs, arr, geo: Geometry, fam, cells, notes) -> AdversarialLoad | None:
    groups = {}
    for c in cells:
        groups.setdefault(c.cones, c)
    best = None
    for cones, cell in groups.items():
        rows = [r for m in cones for r in geo.facet_rows(arr, m)]
        if geo.s_row is not None:
            rows.append(geo.s_row)
        A = np.vstack(rows) if rows else np.zeros((0, geo.p))
        u = _deepest(A, geo.p) if rows else geo.Wf.T @ unit_vector(cell.point)
        if u is None:
            continue
        r = float(np.min(A @ u)) / max(np.linalg.norm(u), 1e-300) if rows else 1.0
        if best is None or r > best[0]:
            best = (r, u, cell)
    top = cells[0].count
    if best is not None:
        qf = geo.Wf @ best[1]
        load = _finish_multiple(cs, arr, geo, fam, qf / np.linalg.norm(qf), top)
        if load is not None:
            return load
    notes.append("multiple: the margin optimisation failed; an exact cell point is reported")
    for cell in cells:
        load = _finish_multiple(cs, arr, geo, fam, None, top,
                                exact=tuple(map(Fraction, cell.point)), thin_ok=True)
        if load is not None:
            if load.margin == 0:
                notes.append(_THIN.format(what="multiple", count=top))
            return load
    raise SolverError(  # pragma: no cover - a cell point is strictly inside its cones
        f"no exact load with {top} solutions could be confirmed, although the cell "
        "enumeration found one")


#: A region narrower than the float range (e.g. a wedge between rays of entries 5e-324 and
#: 1e308): its exact cell point is the load, and 0 is the only float that is no larger
#: than its true margin.
_THIN = ("{what}: the region with {count} solutions is thinner than the float range; its "
         "exact load is reported with margin 0 (the true radius is below 2^-1074)")


def _finish_multiple(cs, arr, geo, fam, qf, top, exact=None,
                     thin_ok: bool = False) -> AdversarialLoad | None:
    exact = exact_in_family(cs, fam, qf) if exact is None else exact
    q, exact = normalised(exact)
    sols = cs.solve_at(q, exact=exact)
    if sols.count != top or not sols.complete:
        return None
    margin = _inside_margin(cs, fam, exact, _closed_cones(cs, exact))
    if margin is None or (margin == 0 and not thin_ok):
        return None
    t, loads = family_coordinates(fam, q)
    return AdversarialLoad(kind="multiple", q=q, exact=exact, count=sols.count, margin=margin,
                           solutions=sols, t=t, loads=loads)


def _exact_family(cs, fam):
    from .load_search import ExactFamily

    return ExactFamily(cs.k, None if fam is None else fam.W, fam is not None and fam.affine)


def _inside_margin(cs, fam, exact, masks) -> float | None:
    """Radius (within the family, rounded down) of the ball around the exact load that
    lies in every cone of ``masks``: the least distance to their facet hyperplanes, from
    exact barycentric coordinates (hyperplanes containing the whole family are no
    boundary there); None when the load is on a facet, 0.0 when the radius is below the
    float range.  A float margin of unit float rows
    could exceed the true distance by an ulp, and "every load of the ball" would then
    be false at its rim."""
    import flint

    from ...lcp.exact import fmpq_of

    efam = _exact_family(cs, fam)
    qv = flint.fmpq_mat(cs.k, 1, [fmpq_of(v) for v in exact])
    best = efam.s_margin(exact)
    for mask in masks:
        _, _, _, inv = cs.basis(mask)
        lam = inv * qv
        for i in range(cs.k):
            row = [inv[i, j] for j in range(cs.k)]
            if efam.norm_sq(row) == 0:
                continue  # the family lies in this facet's hyperplane
            if lam[i, 0] <= 0:
                return None
            best = min(best, efam.distance_to_hyperplane(row, exact))
    return 1.0 if best == math.inf else best


def _outside_margin(cs, fam, exact) -> float | None:
    """Radius (within the family, rounded down) of the ball around the exact load that
    every complementary cone misses: per cone the farthest hyperplane that separates it
    from the load (a facet with a negative barycentric coordinate, or a hyperplane
    containing a singular cone's span), the least over the cones; None when some cone is
    not separated, 0.0 when the radius is below the float range."""
    import flint

    from ...lcp.exact import fmpq_of

    efam = _exact_family(cs, fam)
    k = cs.k
    qv = flint.fmpq_mat(k, 1, [fmpq_of(v) for v in exact])
    best = efam.s_margin(exact)
    for mask in range(1 << k):
        det, _, kernel, inv = cs.basis(mask)
        if det:
            lam = inv * qv
            seps = [[inv[i, j] for j in range(k)] for i in range(k) if lam[i, 0] < 0]
        else:
            seps = [y for y in kernel if dot(y, integer_direction(exact)) != 0]
        if not seps:
            return None
        best = min(best, max(efam.distance_to_hyperplane(y, exact) for y in seps))
    return best


def _closed_cones(cs, exact) -> list[int]:
    """Masks of the nonsingular complementary cones that contain the exact load."""
    import flint

    from ...lcp.exact import fmpq_of

    qv = flint.fmpq_mat(cs.k, 1, [fmpq_of(v) for v in exact])
    out = []
    for mask in range(1 << cs.k):
        det, _, _, inv = cs.basis(mask)
        if det:
            lam = inv * qv
            if all(lam[i, 0] >= 0 for i in range(cs.k)):
                out.append(mask)
    return out


def candidate_loads(cs, Wf: np.ndarray, facet_rows) -> list[np.ndarray]:
    """Per complementary cone, the unit rows c (in u) with ``c . u <= -r`` proving q outside
    (``facet_rows(mask)``: the oriented unit facet rows of a nonsingular cone)."""
    groups = []
    for mask in range(1 << cs.k):
        det, _, kernel, _ = cs.basis(mask)
        if det:
            rows = list(facet_rows(mask))
        else:
            rows = []
            for y in kernel:
                r = Wf.T @ unit_vector(y)
                if np.linalg.norm(r) > 1e-12:
                    r = r / np.linalg.norm(r)
                    rows.extend([r, -r])
        groups.append(np.vstack(rows) if rows else np.zeros((0, Wf.shape[1])))
    return groups


def deepest_outside(cs, arr, geo: Geometry, fam, cells, notes) -> AdversarialLoad | None:
    groups = candidate_loads(cs, geo.Wf, lambda mask: geo.facet_rows(arr, mask))
    extra = None if geo.s_row is None else geo.s_row[None, :]
    found = milp_outside(groups, extra, geo.p) if all(len(g) for g in groups) else None
    if found is not None:
        u0, chosen = found
        A = -np.vstack(chosen)
        if extra is not None:
            A = np.vstack([A, extra])
        u = _deepest(A, geo.p)
        for cand in (u, u0):
            if cand is None:
                continue
            qf = geo.Wf @ cand
            load = _finish_outside(cs, geo, fam, groups, qf / np.linalg.norm(qf))
            if load is not None:
                return load
    notes.append("no_solution: the margin optimisation failed; an exact cell point is reported")
    for cell in cells:
        load = _finish_outside(cs, geo, fam, groups, None, exact=tuple(map(Fraction, cell.point)),
                               thin_ok=True)
        if load is not None:
            if load.margin == 0:
                notes.append(_THIN.format(what="no_solution", count=0))
            return load
    raise SolverError(  # pragma: no cover - a zero cell always has a certificate
        "no exact load without solutions could be certified, although the cell enumeration "
        "found one")


def _finish_outside(cs, geo, fam, groups, qf, exact=None,
                    thin_ok: bool = False) -> AdversarialLoad | None:
    exact = exact_in_family(cs, fam, qf) if exact is None else exact
    q, exact = normalised(exact)
    sols = cs.solve_at(q, exact=exact)
    if sols.count != 0 or not sols.complete:
        return None
    cert = no_solution_certificate(cs, exact)
    if cert is None or not cert.verify():
        return None
    margin = _outside_margin(cs, fam, exact)
    if margin is None or (margin == 0 and not thin_ok):  # on a boundary: try another point
        return None
    t, loads = family_coordinates(fam, q)
    return AdversarialLoad(kind="no_solution", q=q, exact=exact, count=0, margin=margin,
                           solutions=sols, t=t, loads=loads, certificate=cert)


def no_solution_certificate(cs, exact) -> NoSolutionCertificate | None:
    """For every cone a Farkas vector: a negative barycentric coordinate's row of B_a^-1,
    a normal of a singular cone's span, or the solution of an exact LP."""
    import flint

    from ...lcp.exact import fmpq_of, to_fraction

    k = cs.k
    qv = flint.fmpq_mat(k, 1, [fmpq_of(v) for v in exact])
    q = [Fraction(v) for v in exact]
    evidence = []
    for mask in range(1 << k):
        support = cs.members(mask)
        det, _, kernel, inv = cs.basis(mask)
        if det:
            lam = inv * qv
            best = None
            for i in range(k):
                if lam[i, 0] < 0:
                    row = [to_fraction(inv[i, j]) for j in range(k)]
                    value = to_fraction(lam[i, 0])
                    # the squared distance to facet i, exactly: floats of these entries
                    # overflow for data near 2^-1000 (B_a^-1 ~ 2^1000)
                    depth = value * value / sum(v * v for v in row)
                    if best is None or depth > best[0]:
                        best = (depth, i, row, value)
            if best is None:
                return None
            evidence.append(ConeEvidence(support=support, kind="facet", y=tuple(best[2]),
                                         value=best[3], facet=best[1]))
            continue
        ev = None
        for y in kernel:
            val = sum(Fraction(a) * b for a, b in zip(y, q, strict=True))
            if val != 0:
                yy = tuple(Fraction(a if val < 0 else -a) for a in y)
                ev = ConeEvidence(support=support, kind="span", y=yy, value=-abs(val))
                break
        if ev is None:
            ev = _farkas(cs, mask, q)
            if ev is None:
                return None
        evidence.append(ev)
    return NoSolutionCertificate(load=tuple(exact), evidence=tuple(evidence), space=cs.space,
                                 problem=cs.obj)


def _farkas(cs, mask, q) -> ConeEvidence | None:
    """y with ``y^T B_a >= 0`` and ``y . q = -1`` by the exact simplex (None: q in the cone)."""
    import flint

    from ...lcp.exact import to_fraction
    from ...lcp.exact_lp import minimize

    k = cs.k
    cols = cs.columns(mask)
    z = flint.fmpq(0)
    # variables y+ (k), y- (k), s (k):  B^T (y+ - y-) - s = 0,  q.(y+ - y-) = -1
    A = []
    for j in range(k):
        row = [flint.fmpq(cols[j][i]) for i in range(k)] + \
              [flint.fmpq(-cols[j][i]) for i in range(k)] + \
              [flint.fmpq(-1) if t == j else z for t in range(k)]
        A.append(row)
    qq = [flint.fmpq(v.numerator, v.denominator) for v in q]
    A.append(qq + [-v for v in qq] + [z] * k)
    b = [z] * k + [flint.fmpq(-1)]
    res = minimize([z] * (3 * k), A, b)
    if res.status != "optimal":
        return None
    y = tuple(to_fraction(res.x[i] - res.x[k + i]) for i in range(k))
    return ConeEvidence(support=cs.members(mask), kind="farkas", y=y, value=Fraction(-1))
