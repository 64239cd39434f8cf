"""A mode combination decided in acceleration space: exact pruning and known slip lines.

Every solution of a combination has accelerations ``a = W r + H |N| + c``, so ``a - c``
lies in the column space of ``[W | H]``; the mode fixes linear equalities on a (``gdd_j
= 0`` at a closed, sticking or slipping contact, ``a_t = 0`` at a sticking one).  Their
exact solution set (over Q) is an affine set::

    V = { a0 + E z : z in R^nu }  (a relaxation: the link between r and |N| is dropped),

and a slipping contact's tangential acceleration ranges over ``a_t,j(z) = b_j + E_j z``
(its two rows).  Since its slip direction is ``d_j = a_t,j / |a_t,j|`` with ``s_j =
|a_t,j| > 0`` (:mod:`ncopt.solvers._cone_data`), two exact conclusions follow:

* ``[b_j | E_j] = 0``: contact j cannot slip in this combination (every admissible
  acceleration has ``a_t,j = 0``): the combination has no solution.  A box on four
  corners with two corners sticking cannot slip at the others (its planar motion is
  fixed), whatever the reactions.
* ``rank [b_j | E_j] = 1`` for every slipping contact: ``a_t,j`` lies on the line of a
  rational vector e_j, so ``d_j = sigma_j e_j / |e_j|``, sigma_j = +-1.  The combination
  is the disjoint union of the ``2^p`` systems with these fixed directions, each linear and
  solved exactly (:func:`ncopt.solvers._cone_exact.solve_fixed`; its continuum of
  reactions, if any, decided by :mod:`ncopt.solvers._cone_feasible`).  The directions
  are exact in Q, or in one real quadratic field ``Q(sqrt D)`` when a ``|e_j|^2`` is not a
  rational square (two non-squares share the field iff their product is a square); other
  cases are left to the slip-angle solvers.  A box on four corners with one corner
  sticking turns about it: every other corner slips perpendicular to its radius, +-.

A third, cheaper test prunes combinations whose directions are not forced: the
*relaxation* that lets each slipping contact's friction be any force of its cone
(``|T| <= mu N`` instead of ``T = -mu N d``) and its tangential acceleration be free is a
linear system with cone conditions; every solution of the combination is a point of it,
so when :mod:`ncopt.solvers._cone_feasible` proves it empty (an exact conic Farkas
certificate) the combination is empty (:func:`relaxation_empty`).  A box pushed forward
cannot rest on its back edge alone, whatever the friction there.

This decides, with a proof and without any search, the combinations whose slip
directions are forced by the kinematics -- in particular those where static
indeterminacy (W singular: a continuum of reactions) defeats an isolation in the
reactions, since the directions are found from the accelerations alone.

References
----------
Ivanov (2003), (1.4)-(1.6) (the modes); J. J. Moreau (1988), maximal dissipation.
"""

from __future__ import annotations

from ._cone_data import build_system
from ._cone_exact import solve_fixed
from ._cone_field import QQ, NumberField, affine_solve

__all__ = ["slip_lines", "solve_by_lines", "relaxation_empty", "admissible_space"]


def admissible_space(prob, system):
    """``(a0, E)``: the admissible accelerations a0 + E z of the combination (exact), or
    None when none exists (a relaxation of the combination's equations)."""
    from flint import fmpq

    n, k = prob.n, prob.k
    M = [[fmpq(v) for v in prob.W[r]] + [fmpq(v) for v in prob.H[r]] for r in range(n)]
    c = [fmpq(v) for v in prob.c]
    stick_of = {j: u for u, j in enumerate(prob.sticking)}
    zero_rows = []
    for j, mode in enumerate(system.combo):
        if mode == "open":
            continue
        zero_rows.append(j)
        if mode.startswith("stick"):
            zero_rows += list(prob.tangent_rows(stick_of[j]))
    width = n + k
    sol = affine_solve(QQ, [M[r] for r in zero_rows], [-c[r] for r in zero_rows], width)
    if sol is None:
        return None
    y0, basis = sol

    def image(y, const):
        return [const[r] + sum((M[r][i] * y[i] for i in range(width) if y[i] != 0), fmpq(0))
                for r in range(n)]

    a0 = image(y0, c)
    E = [image(z, [fmpq(0)] * n) for z in basis]  # columns
    return a0, E


def slip_lines(prob, system):
    """Per slipping contact (``system.slipping`` order): ``None`` when its tangential
    acceleration is identically zero on the admissible set (it cannot slip), a rational
    vector ``e_j`` when it lies on the line of e_j, or ``"free"`` otherwise; None as a
    whole when no acceleration is admissible (the combination is empty)."""
    space = admissible_space(prob, system)
    if space is None:
        return None
    a0, E = space
    stick_of = {j: u for u, j in enumerate(prob.sticking)}
    out = []
    for j in system.slipping:
        r1, r2 = prob.tangent_rows(stick_of[j])
        vecs = [(a0[r1], a0[r2])] + [(col[r1], col[r2]) for col in E]
        vecs = [v for v in vecs if v[0] != 0 or v[1] != 0]
        if not vecs:
            out.append(None)
            continue
        e = vecs[0]
        if all(e[0] * v[1] - e[1] * v[0] == 0 for v in vecs[1:]):
            out.append(e)
        else:
            out.append("free")
    return out


def _rational_sqrt(x):
    """The fmpq square root of a non-negative fmpq, or None when it is not a square."""
    from flint import fmpq, fmpz

    p, q = fmpz(x.p), fmpz(x.q)
    sp, rp = p.sqrtrem()
    sq, rq = q.sqrtrem()
    return fmpq(sp, sq) if rp == 0 and rq == 0 else None


def _norms(lines):
    """The field and ``|e_j|`` in it for every line, or None when more than one quadratic
    field would be needed."""
    from flint import fmpq_poly

    squares = [e[0] * e[0] + e[1] * e[1] for e in lines]
    D = next((s for s in squares if _rational_sqrt(s) is None), None)
    if D is None:
        return QQ, [_rational_sqrt(s) for s in squares]
    K = NumberField(fmpq_poly([-D, 0, 1]), 1)  # the positive root of t^2 - D
    theta = K.gen()
    norms = []
    for s in squares:
        r = _rational_sqrt(s)
        if r is not None:
            norms.append(K.coerce(r))
            continue
        w = _rational_sqrt(s * D)  # sqrt(s) = sqrt(s D) / D * sqrt(D)
        if w is None:
            return None
        norms.append(theta * (w / D))
    return K, norms


def solve_by_lines(prob, system, deadline):
    """The combination decided in acceleration space (module notes), or None when its
    slip directions are not forced onto lines (left to the slip-angle solvers).

    Returns ``(found, reason)``: the verdicts of every sign pattern, and a reason when
    the combination was proven empty here (for the record; not a gap)."""
    lines = slip_lines(prob, system)
    if lines is None:
        return [], "no admissible acceleration"
    if any(e is None for e in lines):
        return [], "a slipping contact has no admissible tangential acceleration"
    if any(isinstance(e, str) for e in lines):
        return None
    normed = _norms(lines)
    if normed is None:
        return None
    F, norms = normed
    found = []
    p = len(lines)
    for pattern in range(1 << p):
        deadline.check()
        fixed = {}
        for i, (j, e, nrm) in enumerate(zip(system.slipping, lines, norms, strict=True)):
            sg = -1 if pattern >> i & 1 else 1
            inv = F.coerce(sg) / nrm
            fixed[j] = (inv * e[0], inv * e[1])
        fx = build_system(prob, system.combo, fixed=fixed)
        f = solve_fixed(prob, fx, F)
        if f.verdict.kind != "empty":
            found.append(f)
    return found, ""


def relaxation_empty(prob, system) -> bool:
    """Is the relaxation of the combination (module notes) proven empty (exactly)?"""
    from copy import copy

    from flint import fmpq

    if not system.slipping:
        return False
    combo = tuple(m.replace("slip", "stick") for m in system.combo)
    relaxed = copy(build_system(prob, combo))
    relaxed.columns = list(relaxed.columns)
    relaxed.unknowns = list(relaxed.unknowns)
    stick_of = {j: u for u, j in enumerate(prob.sticking)}
    for j in system.slipping:  # the tangential acceleration is free: an unknown column
        for comp, r in enumerate(prob.tangent_rows(stick_of[j])):
            relaxed.columns.append([fmpq(int(i == r)) for i in range(prob.n)])
            relaxed.unknowns.append(("at", j, comp))
    return solve_fixed(prob, relaxed).verdict.kind == "empty"
