"""Two or more slipping contacts: branch and bound over the slip angles, Krawczyk.

With the constant columns eliminated exactly (:func:`ncopt.solvers._cone_exact.reduce_system`)
a combination with p free slip directions ``d_j = (cos th_j, sin th_j)`` reads, over
``x = (th, v)``, ``v = (N_1, s_1, ..., N_p, s_p)``::

    F_i(x) = sum_j (a0 + a1 cos th_j + a2 sin th_j) N_j + (b1 cos th_j + b2 sin th_j) s_j - cc_i = 0

for the q' compressed rows i (q' = 3p when the other contacts are determinate).

:func:`solve_slipping` covers the torus ``[-pi, pi]^p`` by boxes Th and, in ball arithmetic
(Arb, enclosures valid for every point of the box), for each box

* solves 2p rows for an enclosure v(Th) of every v that any th in Th admits; the box is
  *excluded* when another row's residual excludes zero, or a condition of the mode (N > 0,
  s > 0, the sign of a gap acceleration, a friction cone of a sticking contact) is
  violated on the whole enclosure;
* applies the Krawczyk operator ``K(X) = x~ - Y F(x~) + (I - Y F'(X)) (X - x~)`` on
  ``X = Th x v(Th)``: ``K(X)`` inside the interior of X proves exactly one root in X
  (hence in the box), K(X) disjoint from X proves none (Krawczyk 1969, Moore 1977);
* otherwise bisects the widest angle.

Every float and ball of the search is computed on the rows of :func:`dimensionless`
(exact powers of two on the unknowns and the rows), so the search is the same at every
power-of-two scale of the masses and of the forces.

A box still undecided at the smallest width (a singular root: a threshold, a tangency, or
a continuum such as static indeterminacy while slipping) stops the proof: the
combination is reported incomplete and its solutions are searched instead
(:func:`search_slipping`: multistart Gauss-Newton, then Krawczyk, or an exact solve at a
rational direction near the root).  Every reported solution is verified; only
``complete`` depends on the cover.

Cost: the number of boxes grows like (1/width)^p; p = 2 takes about a second and
p = 3 tens of seconds (benchmarks/bench_cone.py), so ``max_slipping`` defaults to 2.

References
----------
R. Krawczyk, Computing 4 (1969) 187-201; R. E. Moore, "A test for existence of
solutions to nonlinear systems", SIAM J. Numer. Anal. 14 (1977); A. Neumaier,
*Interval Methods for Systems of Equations* (1990), ch. 5.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from ..lcp.balls import working_precision
from ._cone_data import phys_values
from ._cone_exact import Found, reduce_system, solve_fixed, solve_pivots, with_fixed
from ._cone_feasible import Verdict, analyse
from ._cone_field import BALLS, top_exponent

__all__ = ["solve_slipping", "search_slipping", "MIN_WIDTH"]

#: Boxes narrower than this (radians) are not split further: the proof stops there.
MIN_WIDTH = 1e-7
#: Initial boxes per angle.
START_SPLIT = 8
#: The Krawczyk test is tried on boxes at most this wide (radians); wider ones are split.
KRAWCZYK_WIDTH = 0.2


def dimensionless(prob, system, rows):
    """The reduced rows in dimensionless unknowns, scaled by powers of two (exactly).

    Contact space is homogeneous: every entry of W and H is an inverse mass and c an
    acceleration, so a mass scale ``2^e`` multiplies W, H by ``2^-e`` and the reactions
    N by ``2^e``, and a force scale ``2^f`` multiplies c and every N and s by ``2^f``.
    With ``2^kw`` the largest power of two not above ``max |W, H|`` and ``2^kc`` that of
    ``max |c|`` the unknowns are ``N = 2^(kc - kw) N~`` and ``s = 2^kc s~``, each row is
    divided by 2^kc and then by the power of two of its largest coefficient.  Both
    exponents shift by exactly -e and f, and the exact reduction's rows (an RREF) differ
    only by a power of two per row, so the scaled rows -- and with them every float and
    ball of the branch and bound -- are the same at every power-of-two scale (at unit
    scale, with the rows' mixed sizes, the floats' row selection was not: at mass
    2^-30 the (slip, slip) box of a rod around (pi/2, pi/2) was never decided).

    Returns ``(rows, exponents)``: v = 2^exponents * (N~_1, s~_1, ...).
    """
    from flint import fmpq

    W, H, c = prob.W, prob.H, prob.c
    kw = top_exponent(list(W.flat) + list(H.flat))
    kw = 0 if kw is None else kw
    kc = top_exponent(list(c.flat))
    kc = 0 if kc is None else kc
    p = len(system.free)
    exps = [kc - kw, kc] * p
    col = [kc - kw] * 3 + [kc] * 2  # a0, a1, a2 multiply N; b1, b2 multiply s

    def times(v, k):
        return v * fmpq(2) ** k if k else v

    out = []
    for row in rows:
        r = [times(v, col[i % 5] - kc) for i, v in enumerate(row[:-1])]
        kr = top_exponent(r) or 0
        out.append(tuple(times(v, -kr) for v in r) + (times(row[-1], -kc - kr),))
    return out, exps


class _Eq:
    """The reduced equations F(th, u) = 0 in floats and in balls, in the dimensionless
    unknowns u of :func:`dimensionless` (``v = 2^exps u``, :meth:`physical`)."""

    def __init__(self, prob, system, red):
        self.prob, self.system, self.red = prob, system, red
        self.p = len(system.free)
        rows, self.exps = dimensionless(prob, system, red.rows)
        self.q = len(rows)
        self.coef = np.array([[float(v) for v in row[:-1]] for row in rows]).reshape(
            self.q, self.p, 5) if rows else np.zeros((0, self.p, 5))
        self.cc = np.array([float(row[-1]) for row in rows])
        self.exact = rows

    def physical(self, u):
        """The enclosures v = (N_1, s_1, ...) of the dimensionless balls u (exact
        powers of two)."""
        from flint import arb

        return [x * arb(2) ** k if k else x for x, k in zip(u, self.exps, strict=True)]

    # -- floats ---------------------------------------------------------------------------
    def matrix(self, th):
        c, s = np.cos(th), np.sin(th)
        A = np.empty((self.q, 2 * self.p))
        A[:, 0::2] = self.coef[:, :, 0] + self.coef[:, :, 1] * c + self.coef[:, :, 2] * s
        A[:, 1::2] = self.coef[:, :, 3] * c + self.coef[:, :, 4] * s
        return A

    def F(self, x):
        th, v = x[:self.p], x[self.p:]
        return self.matrix(th) @ v - self.cc

    def J(self, x):
        th, v = x[:self.p], x[self.p:]
        c, s = np.cos(th), np.sin(th)
        Jt = ((-self.coef[:, :, 1] * s + self.coef[:, :, 2] * c) * v[0::2]
              + (-self.coef[:, :, 3] * s + self.coef[:, :, 4] * c) * v[1::2])
        return np.hstack([Jt, self.matrix(th)])

    # -- balls ----------------------------------------------------------------------------
    def ball_rows(self):
        from flint import arb

        return [[arb(v) for v in row] for row in self.exact]

    def ball_matrix(self, rows, th):
        cs = [(t.cos(), t.sin()) for t in th]
        A = []
        for row in rows:
            r = []
            for j, (c, s) in enumerate(cs):
                a0, a1, a2, b1, b2 = row[5 * j:5 * j + 5]
                r += [a0 + a1 * c + a2 * s, b1 * c + b2 * s]
            A.append(r)
        return A, [row[-1] for row in rows]

    def ball_F(self, rows, x):
        A, cc = self.ball_matrix(rows, x[:self.p])
        v = x[self.p:]
        return [sum((a * b for a, b in zip(Ai, v, strict=True)), -ci) for Ai, ci in zip(A, cc,
                                                                                      strict=True)]

    def ball_J(self, rows, X):
        th, v = X[:self.p], X[self.p:]
        cs = [(t.cos(), t.sin()) for t in th]
        out = []
        for row in rows:
            dth, dv = [], []
            for j, (c, s) in enumerate(cs):
                a0, a1, a2, b1, b2 = row[5 * j:5 * j + 5]
                dth.append((a2 * c - a1 * s) * v[2 * j] + (b2 * c - b1 * s) * v[2 * j + 1])
                dv += [a0 + a1 * c + a2 * s, b1 * c + b2 * s]
            out.append(dth + dv)
        return out


def _box_ball(lo, hi):
    from flint import arb

    return arb(lo).union(arb(hi))


def _krawczyk(eq, rows, X, x_mid):
    """'root' (K(X) in the interior of X), 'none' (disjoint) or None; and K(X)."""
    from flint import arb, arb_mat

    n = len(X)
    try:
        Y = np.linalg.inv(eq.J(x_mid))
    except np.linalg.LinAlgError:
        return None, None
    if not np.all(np.isfinite(Y)):
        return None, None
    # x~ must lie in X (the mean-value form holds on segments inside X): a float midpoint
    # of a box refined below the floats' resolution may not, and then K(X) could miss
    # the root -- at a threshold this "proved" a slip rate of 7e-33 where the root's is 0
    xt = [a if Xi.contains(a) else Xi.mid() for a, Xi in zip(map(arb, x_mid), X, strict=True)]
    Fx = arb_mat([[v] for v in eq.ball_F(rows, xt)])
    JX = arb_mat(eq.ball_J(rows, X))
    Ym = arb_mat(Y.tolist())
    M = arb_mat([[int(i == j) for j in range(n)] for i in range(n)]) - Ym * JX
    D = arb_mat([[Xi - ti] for Xi, ti in zip(X, xt, strict=True)])
    K = arb_mat([[v] for v in xt]) - Ym * Fx + M * D
    K = [K[i, 0] for i in range(n)]
    if any(Ki.upper() < Xi.lower() or Ki.lower() > Xi.upper()
           for Ki, Xi in zip(K, X, strict=True)):
        return "none", K
    if all(Ki.lower() > Xi.lower() and Ki.upper() < Xi.upper()
           for Ki, Xi in zip(K, X, strict=True)):
        return "root", K
    return None, K


def _newton(eq, x, lo=None, hi=None, iters=8):
    for _ in range(iters):
        try:
            step = np.linalg.lstsq(eq.J(x), -eq.F(x), rcond=None)[0]
        except np.linalg.LinAlgError:
            return x
        x = x + step
        if not np.all(np.isfinite(x)):
            return None
        if float(np.abs(step).max()) < 1e-15 * (1 + float(np.abs(x).max())):
            break
    return x


def _violated(prob, system, red, th, v, conds_free):
    """Is a condition on the free contacts' N and s violated on the whole enclosure?"""
    for j_idx, (j, *_rest) in enumerate(system.free):
        N, s = v[2 * j_idx], v[2 * j_idx + 1]
        if s.upper() <= 0:
            return True
        sg = system.sigma[j]
        strict = prob.kinds[j] == "unilateral" or sg < 0
        sN = N * sg
        if (strict and sN.upper() <= 0) or sN.upper() < 0:
            return True
    return False


def _phys_violated(prob, system, red, th, v):
    """Is a condition of the mode violated for every value in the enclosures?"""
    if red.null:
        return False
    q = _phys(prob, system, red, th, v)
    for c in system.conditions:
        if c.kind == "lin":
            x = q[c.index] * c.sign
            if x.upper() < 0 or (c.strict and x.upper() <= 0):
                return True
        else:
            a = q[c.index] * c.scale
            gap = a * a - q[c.tangent[0]] ** 2 - q[c.tangent[1]] ** 2
            if a.upper() < 0 or gap.upper() < 0:
                return True
    return False


def _phys(prob, system, red, th, v, u0_dirs=False):
    from flint import arb

    zero = arb(0)
    directions = {j: (t.cos(), t.sin()) for (j, *_r), t in zip(system.free, th, strict=True)}
    for j, d in system.fixed.items():
        directions[j] = (arb(d[0]), arb(d[1]))
    b = [arb(ci) for ci in system.c]
    for idx, (j, _u, g0, g1, g2, h1, h2) in enumerate(system.free):
        x, y = directions[j]
        N, s = v[2 * idx], v[2 * idx + 1]
        b = [bi - (a0 + a1 * x + a2 * y) * N - (e1 * x + e2 * y) * s
             for bi, a0, a1, a2, e1, e2 in zip(b, g0, g1, g2, h1, h2, strict=True)]
    u0 = solve_pivots(red, zero, b)
    free_vals = [(v[2 * i], v[2 * i + 1]) for i in range(len(system.free))]
    q0 = phys_values(prob, system, BALLS, u0, free_vals, directions)
    if not u0_dirs:
        return q0
    dirs = [phys_values(prob, system, BALLS, [arb(x) for x in z], [(zero, zero)] * len(free_vals),
                        directions) for z in red.null]
    return q0, dirs, directions


def _examine(eq, rows, box):
    """'excluded', ('root', X) or None for one box of angles."""
    from flint import arb_mat

    p = eq.p
    th = [_box_ball(lo, hi) for lo, hi in box]
    A, cc = eq.ball_matrix(rows, th)
    if _sign_excluded(eq, A, cc):
        return "excluded"
    mid = np.array([(lo + hi) / 2 for lo, hi in box])
    Af = eq.matrix(mid)
    try:
        from scipy.linalg import qr

        _q, _r, perm = qr(Af.T, pivoting=True)
    except ValueError:
        return None
    sel = sorted(perm[:2 * p])
    try:
        v = arb_mat([A[i] for i in sel]).solve(arb_mat([[cc[i]] for i in sel]))
    except ZeroDivisionError:
        return None
    v = [v[i, 0] for i in range(2 * p)]
    for i in range(eq.q):
        if i in sel:
            continue
        res = sum((a * b for a, b in zip(A[i], v, strict=True)), -cc[i])
        if res > 0 or res < 0:
            return "excluded"
    if _violated(eq.prob, eq.system, eq.red, th, v, None):
        return "excluded"
    if _phys_violated(eq.prob, eq.system, eq.red, th, eq.physical(v)):
        return "excluded"
    if eq.q != 3 * p or not all(x.is_finite() for x in v) or \
            max(hi - lo for lo, hi in box) > KRAWCZYK_WIDTH:
        return None
    from flint import arb

    # epsilon-inflation: a component known exactly (radius 0) has no interior
    X = th + [x + arb(0, 1e-12 * (1 + abs(float(x.mid()))) + float(x.rad()) * 0.01) for x in v]
    xm = np.concatenate([mid, [float(x.mid()) for x in v]])
    xn = _newton(eq, xm.copy())
    if xn is not None and all(X[i].contains(float(xn[i])) for i in range(len(X))):
        xm = xn
    kind, _K = _krawczyk(eq, rows, X, xm)
    if kind == "none":
        return "excluded"
    if kind == "root":
        return ("root", X)
    return None


def _signs(eq):
    """Known signs of v = (N_1, s_1, ...): (+1 or -1, strict) per entry, or None."""
    out = []
    for j, *_r in eq.system.free:
        sg = eq.system.sigma[j]
        strict = eq.prob.kinds[j] == "unilateral" or sg < 0
        out += [(sg, strict), (1, True)]
    return out


def _sign_excluded(eq, A, cc) -> bool:
    """A row whose every term has one sign, opposite to (or not matching) its right side.

    Term ``A_ic v_c`` with the sign of v_c known from the mode (N > 0, s > 0) and a
    coefficient ball that excludes zero has a definite sign; if all terms of row i are
    >= 0 with one > 0 while cc_i <= 0 (or all >= 0 while cc_i < 0), no v satisfies it --
    e.g. the two ends of a rigid rod cannot slip apart along it.
    """
    signs = _signs(eq)
    for Ai, ci in zip(A, cc, strict=True):
        for want in (1, -1):
            ok, strict = True, False
            for a, (sg, st) in zip(Ai, signs, strict=True):
                if a.is_exact() and a == 0:
                    continue
                if (a * want * sg) > 0:
                    strict |= st
                else:
                    ok = False
                    break
            if ok and ((strict and not ci * want > 0) or ci * want < 0):
                return True
    return False


def _refine(eq, X, prec: int, iters: int = 6):
    """Contract a Krawczyk box around its unique root (working precision ``prec``)."""
    with working_precision(prec):
        rows = eq.ball_rows()
        for _ in range(iters):
            xm = np.array([float(x.mid()) for x in X])
            kind, K = _krawczyk(eq, rows, X, xm)
            if K is None:
                break
            X = [Ki.intersection(Xi) if Ki.overlaps(Xi) else Xi for Ki, Xi in zip(K, X,
                                                                                   strict=True)]
    return X


def _verdict_at(eq, X):
    """The verdict of the root in the Krawczyk box X (raising precision when undecided)."""
    from ..errors import UndecidedError

    prob, system, red, p = eq.prob, eq.system, eq.red, eq.p
    last = None
    for prec in (64, 128, 256, 512):
        Xr = _refine(eq, X, prec)
        with working_precision(prec):
            try:
                q0, dirs, directions = _phys(prob, system, red, Xr[:p], eq.physical(Xr[p:]),
                                             u0_dirs=True)
                return Found(BALLS, directions, analyse(BALLS, q0, dirs, system.conditions))
            except UndecidedError as exc:
                last = exc
    return Found(BALLS, {}, Verdict("undecided", reason=f"a sign at a slip state is not "
                                    f"decided at 512 bits ({last})"))


def _distinct(eq, roots):
    """Merge Krawczyk boxes that hold the same root (shared faces, the 2 pi period)."""
    out = []
    p = eq.p
    for X in roots:
        Xt = _refine(eq, X, 64)
        same = False
        for Y, _Yt in out:
            for shift in _shifts(p):
                Z = [x + s for x, s in zip(Xt[:p], shift, strict=True)] + Xt[p:]
                if all(Yi.contains(Zi) for Yi, Zi in zip(Y, Z, strict=True)):
                    same = True
                    break
            if same:
                break
        if not same:
            out.append((X, Xt))
    return [X for X, _ in out]


def _shifts(p):
    import itertools

    from flint import arb

    two_pi = 2 * arb.pi()
    return [tuple(k * two_pi for k in ks) for ks in itertools.product((0, -1, 1), repeat=p)]


def solve_slipping(prob, system, deadline):
    """Every solution of a combination with p >= 2 free slip directions (module notes).

    Returns ``(found, undecided reasons, incomplete reason)``: a box left at the smallest
    width is an undecided reason (a singular or tangential solution), with the
    solutions a search verified.
    """
    red = reduce_system(prob, system)
    if not red.consistent:
        return [], [], ""
    eq = _Eq(prob, system, red)
    p = eq.p
    rows = eq.ball_rows()
    edges = np.linspace(-math.pi, math.pi, START_SPLIT + 1)
    import itertools

    stack = [tuple((float(edges[i]), float(edges[i + 1])) for i in idx)
             for idx in itertools.product(range(START_SPLIT), repeat=p)]
    roots, boxes = [], 0
    while stack:
        deadline.check()
        box = stack.pop()
        boxes += 1
        res = _examine(eq, rows, box)
        if res == "excluded":
            continue
        if isinstance(res, tuple):
            roots.append(res[1])
            continue
        widths = [hi - lo for lo, hi in box]
        w = int(np.argmax(widths))
        if widths[w] < MIN_WIDTH:
            centre = [round((lo + hi) / 2, 9) for lo, hi in box]
            # a singular or tangential solution: undecided, hence degenerate (the
            # count may change under a perturbation), not merely incomplete
            found = search_slipping(prob, system, deadline)
            return found, [f"mode {system.combo}: a box of slip angles around {centre} "
                           f"rad is neither excluded nor proven to hold one solution "
                           f"after {boxes} boxes (a singular or tangential solution)"], ""
        lo, hi = box[w]
        half = (lo + hi) / 2
        stack.append(box[:w] + ((lo, half),) + box[w + 1:])
        stack.append(box[:w] + ((half, hi),) + box[w + 1:])
    found = [_verdict_at(eq, X) for X in _distinct(eq, roots)]
    return found, [], ""


def search_slipping(prob, system, deadline, starts_total: int = 48):
    """Verified solutions of a combination with p >= 2 free directions (not complete).

    Multistart Gauss-Newton on the angles (v by least squares for each th), then each
    converged point is verified: by Krawczyk on a small box (a regular root), or exactly
    at the rational directions t = tan(th/2) nearest (limit_denominator) when the system
    there has a solution (a singular root at a rational direction, e.g. a slipping box
    on four corners with its reactions indeterminate).
    """
    import itertools

    red = reduce_system(prob, system)
    if not red.consistent:
        return []
    eq = _Eq(prob, system, red)
    p = eq.p
    g = max(2, round(starts_total ** (1.0 / p)))
    grid = np.linspace(-math.pi, math.pi, g, endpoint=False) + math.pi / g
    seen, found = [], []
    scale = max(1.0, float(np.abs(eq.coef).max(initial=0)), float(np.abs(eq.cc).max(initial=0)))
    rows = eq.ball_rows()
    for th0 in itertools.product(grid, repeat=p):
        deadline.check()
        th = _project(eq, np.array(th0))
        if th is None:
            continue
        A = eq.matrix(th)
        v = np.linalg.lstsq(A, eq.cc, rcond=None)[0]
        if float(np.abs(A @ v - eq.cc).max(initial=0)) > 1e-9 * scale:
            continue
        key = np.concatenate([np.cos(th), np.sin(th)])
        if any(float(np.abs(key - k).max()) < 1e-7 for k in seen):
            continue
        seen.append(key)
        f = _verify(eq, rows, th, v)
        if f is not None and f.verdict.kind in ("point", "continuum"):
            found.append(f)
    return found


def _project(eq, th, iters: int = 30):
    """Gauss-Newton on the angles: minimise |A(th) v(th) - cc| with v by least squares."""
    for _ in range(iters):
        A = eq.matrix(th)
        v = np.linalg.lstsq(A, eq.cc, rcond=None)[0]
        r = A @ v - eq.cc
        Jt = eq.J(np.concatenate([th, v]))
        Jfull = Jt  # over (th, v): the least-squares step on both, keep th
        step = np.linalg.lstsq(Jfull, -r, rcond=None)[0]
        th = th + step[:eq.p]
        if not np.all(np.isfinite(th)):
            return None
        if float(np.abs(step).max()) < 1e-14:
            break
    return np.mod(th + math.pi, 2 * math.pi) - math.pi


def _verify(eq, rows, th, v):
    from flint import arb

    p = eq.p
    if eq.q == 3 * p:
        x = _newton(eq, np.concatenate([th, v]), iters=20)
        if x is not None:
            for rad in (1e-10, 1e-8, 1e-6):
                X = [arb(float(xi), rad * (1 + abs(float(xi)))) for xi in x]
                kind, _K = _krawczyk(eq, rows, X, x)
                if kind == "root":
                    return _verdict_at(eq, X)
    # a singular root: try the nearest rational directions exactly
    system = eq.system
    fixed = system
    for (j, *_r), t in zip(system.free, th, strict=True):
        if abs(abs(t) - math.pi) < 1e-9:
            d = (Fraction(-1), Fraction(0))
        else:
            tt = Fraction(math.tan(t / 2)).limit_denominator(10 ** 6)
            if abs(float(tt) - math.tan(t / 2)) > 1e-9 * (1 + abs(float(tt))):
                return None
            d = ((1 - tt * tt) / (1 + tt * tt), 2 * tt / (1 + tt * tt))
        from flint import fmpq

        fixed = with_fixed(fixed, j, (fmpq(d[0].numerator, d[0].denominator),
                                      fmpq(d[1].numerator, d[1].denominator)))
    f = solve_fixed(eq.prob, fixed)
    return f if f.verdict.kind != "empty" else None
