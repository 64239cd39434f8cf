"""Which points of an affine set of physical values satisfy a mode's inequalities, exactly.

The solutions of one combination of modes with known slip directions are the points
``q(z) = q0 + sum_i z_i D_i`` (z in R^nu; q0, D_i over an exact field F: the rationals
or a real number field) that satisfy the mode's conditions, each one of

* ``g(z) > 0`` or ``g(z) >= 0`` for a linear g (a normal reaction of a closed contact, a
  gap acceleration of an open one, the slip rate s of a slipping one, ...);
* ``(mu N(z), T(z)) in L3``: the friction cone ``|T| <= mu N`` of a sticking contact,
  as the second-order (Lorentz) cone ``L3 = {(a, b) : a >= |b|}``.

The set is convex.  :func:`analyse` decides, with a proof for the exact data:

* nu = 0: one point; every condition is decided exactly in F.
* a point z* with every condition strict (found by a second-order-cone program --
  Clarabel -- maximising the least slack, then *checked exactly in F* at z* taken as
  exact rationals): the set is open in the affine set, of dimension nu -- a continuum;
  a quantity is unique on it iff its row of D is zero (decided exactly).
* a certificate of emptiness (a theorem of the alternative for conic systems): multipliers
  lambda >= 0 of the linear conditions and y_j in L3 (the cone is self-dual) with
  ``sum lambda_i g_i(z) + sum y_j . (mu N_j, T_j)(z) == kappa`` identically in z, and
  kappa < 0, or kappa = 0 with lambda_i > 0 on a strict condition.  Any feasible z would
  make the left side >= 0 (> 0 with a strict condition): a contradiction.  The
  multipliers come from Clarabel; they are made exact by projecting them onto the exact
  null space of the identity's coefficients (over F) and every sign is checked exactly.
* anything else (the set touches the boundary of a cone everywhere: a threshold with
  static indeterminacy) is *undecided*, with the reason -- never a guess.

References
----------
A. Ben-Tal, A. Nemirovski, *Lectures on Modern Convex Optimization* (2001), §1.4
(conic duality, theorems of the alternative); P. Goulart, Y. Chen, "Clarabel: an
interior-point solver for conic programs with quadratic objectives" (2024).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._cone_field import affine_solve, binary_size

__all__ = ["Condition", "Verdict", "analyse", "holds"]


@dataclass(frozen=True)
class Condition:
    """One condition of a mode on the physical values q.

    ``kind == "lin"``: ``sign * q[index] > 0`` (strict) or ``>= 0``.
    ``kind == "soc"``: ``(scale * q[index], q[tangent[0]], q[tangent[1]]) in L3``.
    """

    kind: str
    index: int
    sign: int = 1
    strict: bool = False
    tangent: tuple[int, int] = ()
    scale: object = None  # mu sigma (an fmpq)
    what: str = ""


@dataclass(frozen=True)
class Verdict:
    """What the solutions of one mode combination with known directions are.

    kind : "empty", "point", "continuum" or "undecided".
    values : the physical values of the point, or of a relative-interior point of the
        continuum (elements of F).
    dimension : 0 for a point, nu for a continuum.
    varies : per physical value, whether it varies over the continuum (exact).
    reason : why undecided, or how emptiness was proven.
    """

    kind: str
    values: list | None = None
    dimension: int = 0
    varies: tuple[bool, ...] = ()
    directions: list = field(default_factory=list)
    reason: str = ""


def _soc_value(F, c: Condition, q):
    a = c.scale * q[c.index]
    return a, a * a - q[c.tangent[0]] * q[c.tangent[0]] - q[c.tangent[1]] * q[c.tangent[1]]


def holds(F, q, conditions, *, strictly: bool = False) -> tuple[bool, str]:
    """Do the values q satisfy every condition (decided exactly in F)?  (ok, failing what)."""
    for c in conditions:
        if c.kind == "lin":
            s = c.sign * F.sign(q[c.index])
            if s < 0 or (s == 0 and (c.strict or strictly)):
                return False, c.what
        else:
            a, gap = _soc_value(F, c, q)
            sa, sg = F.sign(a), F.sign(gap)
            if sa < 0 or sg < 0 or (strictly and (sg == 0 or sa == 0)):
                return False, c.what
    return True, ""


def _combine(F, q0, dirs, z):
    out = list(q0)
    for zi, d in zip(z, dirs, strict=True):
        if zi != 0:
            out = [a + zi * b for a, b in zip(out, d, strict=True)]
    return out


def analyse(F, q0, dirs, conditions) -> Verdict:
    """Decide the set ``{q0 + sum z_i dirs_i : conditions}`` (see the module notes)."""
    if not dirs:
        ok, _ = holds(F, q0, conditions)
        return Verdict("point", list(q0)) if ok else Verdict("empty", reason="exact")
    nu = len(dirs)
    varies = tuple(any(not F.is_zero(d[i]) for d in dirs) for i in range(len(q0)))
    # conditions on values that do not vary are decided exactly once and for all
    fixed = [c for c in conditions if not _moving(c, varies)]
    ok, what = holds(F, q0, fixed)
    if not ok:
        return Verdict("empty", reason=f"exact ({what})")
    moving = [c for c in conditions if _moving(c, varies)]
    if not moving:  # every point of the affine set is a solution
        return Verdict("continuum", list(q0), nu, varies, list(dirs))
    shifts, q0s, dirs_s = _normalised(F, q0, dirs, conditions)
    v = _decide(F, q0s, dirs_s, fixed, moving)
    if v is not None:  # an interior point of the normalised set: undo the scaling
        q = [x * F.coerce(_power_of_two(k)) if k else x for x, k in zip(v, shifts, strict=True)]
        return Verdict("continuum", q, nu, varies, list(dirs))
    if _empty_certificate(F, q0s, dirs_s, _approx(F, q0s), _approx_dirs(F, dirs_s), moving):
        return Verdict("empty", reason="conic Farkas certificate")
    return Verdict("undecided", reason="the reactions of this mode combination form a set "
                   "with no interior point that was not proven empty (every feasible point "
                   "lies on the boundary of a friction cone or of a sign condition: a "
                   "threshold with static indeterminacy)")


def _power_of_two(k: int):
    from flint import fmpq

    return fmpq(2) ** k


def _log2(F, x) -> int | None:
    """About log2 |x| (exactly when rational; else its ball's midpoint), None for 0."""
    r = F.rational(x)
    return binary_size(r if r is not None else F.ball(x))


def _normalised(F, q0, dirs, conditions):
    """The same set with its values and directions scaled by powers of two (exactly).

    The conditions are cones, so a positive factor on each value keeps them when the
    values of one second-order cone (``mu N`` and ``T`` of one contact) share it; and a
    positive factor on a direction only rescales its z.  The values are grouped by the
    cones they share and each group is divided by the power of two of its largest
    entry of q0 (or of the directions where q0 vanishes), each direction then by that
    of its largest entry: the floats of the searches are then of order 1 whatever the
    scale of the forces and of the accelerations -- reactions of 2^-2000 (masses of
    2^-1000 pushed by 2^-1000) underflowed, and of 2^2000 overflowed.

    Returns ``(shifts, q0', dirs')`` with ``q0 = 2^shifts q0'``.
    """
    n = len(q0)
    group = list(range(n))

    def find(i):
        while group[i] != i:
            group[i] = group[group[i]]
            i = group[i]
        return i

    for c in conditions:
        if c.kind == "soc":
            for t in c.tangent:
                group[find(t)] = find(c.index)
    logs0 = [_log2(F, v) for v in q0]
    logsd = [[_log2(F, v) for v in d] for d in dirs]
    top = {}
    for i in range(n):
        g = find(i)
        top.setdefault(g, [None, None])
        for slot, lg in ((0, logs0[i]), (1, max((ld[i] for ld in logsd if ld[i] is not None),
                                                 default=None))):
            if lg is not None and (top[g][slot] is None or lg > top[g][slot]):
                top[g][slot] = lg
    shifts = []
    for i in range(n):
        t0, td = top[find(i)]
        shifts.append(t0 if t0 is not None else td if td is not None else 0)
    q0s = [x * F.coerce(_power_of_two(-k)) if k else x for x, k in zip(q0, shifts, strict=True)]
    dirs_s = []
    for d, ld in zip(dirs, logsd, strict=True):
        k = max((lg - s for lg, s in zip(ld, shifts, strict=True) if lg is not None), default=0)
        dirs_s.append([x * F.coerce(_power_of_two(-s - k)) if s + k else x
                       for x, s in zip(d, shifts, strict=True)])
    return shifts, q0s, dirs_s


def _approx(F, values) -> np.ndarray:
    return np.array([F.approx(v) for v in values])


def _approx_dirs(F, dirs) -> np.ndarray:
    return np.array([[F.approx(v) for v in d] for d in dirs]).T  # (len q, nu)


def _decide(F, q0, dirs, fixed, moving):
    """The values of a point of the set with every moving condition strict, or None."""
    from flint import fmpq

    z = _deepest(_approx(F, q0), _approx_dirs(F, dirs), moving)
    if z is None:
        return None
    q = _combine(F, q0, dirs, [fmpq(*float(v).as_integer_ratio()) for v in z])
    if holds(F, q, moving, strictly=True)[0] and holds(F, q, fixed)[0]:
        return q
    return None


def _moving(c: Condition, varies) -> bool:
    if c.kind == "lin":
        return varies[c.index]
    return varies[c.index] or varies[c.tangent[0]] or varies[c.tangent[1]]


def _rows(qf, Df, c: Condition):
    """(a0, A) with the condition's cone argument ``a0 + A z`` (1 row or 3 rows)."""
    if c.kind == "lin":
        return np.array([c.sign * qf[c.index]]), c.sign * Df[[c.index]]
    s = float(c.scale)
    i, (t1, t2) = c.index, c.tangent
    return (np.array([s * qf[i], qf[t1], qf[t2]]),
            np.vstack([s * Df[i], Df[t1], Df[t2]]))


def _clarabel(cost, A, b, cones):
    import clarabel
    from scipy.sparse import csc_matrix

    settings = clarabel.DefaultSettings()
    settings.verbose = False
    n = A.shape[1]
    solver = clarabel.DefaultSolver(csc_matrix((n, n)), cost, csc_matrix(A), b, cones, settings)
    sol = solver.solve()
    if str(sol.status) not in ("Solved", "AlmostSolved"):
        return None
    x = np.asarray(sol.x, dtype=float)
    return x if np.all(np.isfinite(x)) else None


def _deepest(qf, Df, conds):
    """A z maximising the least (normalised) slack of the conditions, or None (no slack)."""
    import clarabel

    nu = Df.shape[1]
    lin, soc = [], []
    for c in conds:
        a0, A = _rows(qf, Df, c)
        w = max(float(np.abs(A).max()), float(np.abs(a0).max()), 1e-300)
        (lin if c.kind == "lin" else soc).append((a0 / w, A / w))
    bound = 1e6 * (1.0 + float(np.abs(qf).max(initial=0)))
    # x = (z, tau); s = b - A x in the cones; maximise tau
    rows, rhs = [], []
    for a0, A in lin:  # a0 + A z - tau >= 0
        rows.append(np.hstack([-A, np.ones((1, 1))]))
        rhs.append(a0)
    e = np.zeros((1, nu + 1))
    e[0, -1] = 1.0
    rows.append(e)  # tau <= 1
    rhs.append(np.ones(1))
    for sgn in (1.0, -1.0):  # |z_i| <= bound
        rows.append(np.hstack([sgn * np.eye(nu), np.zeros((nu, 1))]))
        rhs.append(np.full(nu, bound))
    nlin = len(lin) + 1 + 2 * nu
    for a0, A in soc:  # (a0 + A z) - tau e1 in L3
        r = np.hstack([-A, np.zeros((3, 1))])
        r[0, -1] = 1.0
        rows.append(r)
        rhs.append(a0)
    cost = np.zeros(nu + 1)
    cost[-1] = -1.0
    cones = [clarabel.NonnegativeConeT(nlin)] + [clarabel.SecondOrderConeT(3)] * len(soc)
    x = _clarabel(cost, np.vstack(rows), np.concatenate(rhs), cones)
    if x is None or not x[-1] > 1e-9:
        return None
    return x[:nu]


def _empty_certificate(F, q0, dirs, qf, Df, conds) -> bool:
    """Is there an exact conic Farkas certificate that no z satisfies the conditions?

    Two searches: first one with kappa < 0 (robust: the exact projection of the
    multipliers keeps a negative kappa negative), then one that may rest on a strict
    condition with kappa = 0 (which the projection can spoil by a rounding of kappa)."""
    return any(_certificate(F, q0, dirs, qf, Df, conds, kappa_only)
               for kappa_only in (True, False))


def _certificate(F, q0, dirs, qf, Df, conds, kappa_only: bool) -> bool:
    import clarabel
    from flint import fmpq

    nu = Df.shape[1]
    blocks = [_rows(qf, Df, c) for c in conds]
    # each condition scaled by its own size (a positive factor keeps its cone): reactions
    # and accelerations may differ by 2^600 in one problem, and a multiplier of a scaled
    # condition is the multiplier of the condition over that factor (undone below)
    weights = [max(float(np.abs(A).max()), float(np.abs(a0).max()), 1e-300)
               for a0, A in blocks]
    blocks = [(a0 / w, A / w) for (a0, A), w in zip(blocks, weights, strict=True)]
    sizes = [len(a0) for a0, _ in blocks]
    nv = sum(sizes)
    # variables m = multipliers (lambda or y_j, blockwise); identity: sum m.A = 0
    Aeq = np.hstack([A.T for _, A in blocks])  # (nu, nv)
    a0all = np.concatenate([a0 for a0, _ in blocks])
    strict = np.zeros(nv)
    pos = 0
    for c, size in zip(conds, sizes, strict=True):
        if c.kind == "lin" and c.strict:
            strict[pos] = 1.0
        pos += size
    norm = max(float(np.abs(Aeq).max(initial=0)), float(np.abs(a0all).max(initial=0)), 1e-300)
    # maximise sum_strict m - kappa, kappa = a0 . m <= 0, normalisation sum of leads <= 1
    lead = np.zeros(nv)
    pos = 0
    for size in sizes:
        lead[pos] = 1.0
        pos += size
    rows = [Aeq / norm, (a0all / norm)[None, :], lead[None, :]]
    rhs = [np.zeros(nu), np.zeros(1), np.ones(1)]
    cones = [clarabel.ZeroConeT(nu), clarabel.NonnegativeConeT(2)]
    lin_idx = [i for i, (c, s) in enumerate(zip(conds, sizes, strict=True)) if c.kind == "lin"]
    starts = np.cumsum([0] + sizes[:-1])
    # cone membership: -m in -K, i.e. s = m in K
    rows.append(-np.eye(nv)[[starts[i] for i in lin_idx]])
    rhs.append(np.zeros(len(lin_idx)))
    cones.append(clarabel.NonnegativeConeT(len(lin_idx)))
    for i, c in enumerate(conds):
        if c.kind == "soc":
            rows.append(-np.eye(nv)[starts[i]:starts[i] + 3])
            rhs.append(np.zeros(3))
            cones.append(clarabel.SecondOrderConeT(3))
    cost = a0all / norm if kappa_only else -(strict - a0all / norm)
    m = _clarabel(cost, np.vstack(rows), np.concatenate(rhs), cones)
    if m is None or not -float(cost @ m) > 1e-9:
        return False
    # phase B: keep half the violation, push every multiplier strictly inside its cone
    # (lambda_i >= t, y_j0 - t >= |y_j'|), so that the exact projection keeps the signs
    best = -float(cost @ m)
    A2 = np.hstack([np.vstack(rows), np.zeros((sum(len(r) for r in rows), 1))])
    A2 = np.vstack([A2, np.append(cost, 0.0)[None, :]])  # -objective <= -best/2
    b2 = np.append(np.concatenate(rhs), -best / 2)
    margin_rows, pos = [], 0
    for size in sizes:
        r = np.zeros((size, nv + 1))
        r[:, pos:pos + size] = -np.eye(size)
        r[0, -1] = 1.0  # s = m - t e0
        margin_rows.append(r)
        pos += size
    cones2 = cones[:2] + [clarabel.NonnegativeConeT(1)]
    A2 = np.vstack([A2[:nu + 2], A2[-1:]] + margin_rows)
    b2 = np.concatenate([b2[:nu + 2], b2[-1:], np.zeros(nv)])
    for c in conds:
        cones2.append(clarabel.NonnegativeConeT(1) if c.kind == "lin"
                      else clarabel.SecondOrderConeT(3))
    cost2 = np.zeros(nv + 1)
    cost2[-1] = -1.0
    m2 = _clarabel(cost2, A2, b2, cones2)
    if m2 is not None and m2[-1] > 0:
        m = m2[:nv]
        support = list(range(nv))
    else:
        tol = 1e-9 * max(float(np.abs(m).max()), 1e-300)
        support = []
        for i, (start, size) in enumerate(zip(starts, sizes, strict=True)):
            if m[start] > tol:
                support.extend(range(start, start + size))
            elif conds[i].kind == "soc" and np.abs(m[start:start + 3]).max() > tol:
                return False  # a y_j outside the cone numerically: no clean certificate
    if not support:
        return False
    m = m / np.repeat(weights, sizes)  # the multipliers of the unscaled conditions
    # the exact identity's coefficients over F, on the support
    exact_cols = []
    for i, c in enumerate(conds):
        for r in range(sizes[i]):
            if starts[i] + r in support:
                exact_cols.append(_exact_row(c, r, q0, dirs))
    nsup = len(exact_cols)
    A_exact = [[exact_cols[j][1][t] for j in range(nsup)] for t in range(nu)]
    sol = affine_solve(F, A_exact, [0] * nu, nsup)
    if sol is None or not sol[1]:
        return False
    basis = sol[1]
    Bf = np.array([[F.approx(v) for v in b] for b in basis]).T
    alpha, *_ = np.linalg.lstsq(Bf, m[support], rcond=None)
    coef = [fmpq(*float(a).as_integer_ratio()) for a in alpha]
    mult = [sum((a * b[j] for a, b in zip(coef, basis, strict=True)), F.coerce(0))
            for j in range(nsup)]
    # exact checks: cones, kappa <= 0, and kappa < 0 or a strict multiplier > 0
    kappa = sum((mu * col[0] for mu, col in zip(mult, exact_cols, strict=True)), F.coerce(0))
    j, any_strict = 0, False
    for i, c in enumerate(conds):
        if starts[i] not in support:
            continue
        if c.kind == "lin":
            s = F.sign(mult[j])
            if s < 0:
                return False
            any_strict |= c.strict and s > 0
            j += 1
        else:
            y0, y1, y2 = mult[j:j + 3]
            if F.sign(y0) < 0 or F.sign(y0 * y0 - y1 * y1 - y2 * y2) < 0:
                return False
            j += 3
    sk = F.sign(kappa)
    return sk < 0 or (sk == 0 and any_strict)


def _exact_row(c: Condition, r: int, q0, dirs):
    """The r-th component of a condition's cone argument: (constant, [coefficients of z])."""
    if c.kind == "lin":
        i, s = c.index, c.sign
        return s * q0[i], [s * d[i] for d in dirs]
    if r == 0:
        return c.scale * q0[c.index], [c.scale * d[c.index] for d in dirs]
    t = c.tangent[r - 1]
    return q0[t], [d[t] for d in dirs]
