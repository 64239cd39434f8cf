"""Free slip directions parametrised by the motion: combinations proven empty on a sphere.

When the slip directions of a combination are not forced onto lines
(:mod:`ncopt.solvers._cone_accel`), they still come from one acceleration: on the
admissible set ``a = a0 + E z`` the slipping contacts' tangential accelerations are
``a_t,S = b_S + E_S z``.  When ``b_S`` is in the range of ``E_S`` (no drift that no
admissible acceleration cancels: a body at rest), ``a_t,S = G w`` with G a basis of
range(E_S) (2p x rho, exact), so every slip direction is ``d_j(w) = G_j w / |G_j w|`` and
``a_t,j = zeta G_j w`` with a scale zeta > 0.  Both are invariant under w -> t w, t > 0,
so w ranges over the boundary of the cube ``[-1, 1]^rho``: rho - 1 dimensions (2 for a
box on four corners, whose planar motion is three numbers) instead of p slip angles.
For a fixed w the combination is a *linear* system in u = (the constant columns'
unknowns, N of each slipping contact, zeta)::

    L(w) u = c,   N columns g0 + x_j g1 + y_j g2 (d_j = (x_j, y_j)),
                  zeta column  sum_j (G_j w)_1 h1 + (G_j w)_2 h2,

with the mode's signs (N > 0, zeta > 0, gdd >= 0 at open contacts; a sticking contact's
tangential reaction is left free: a relaxation).  Every solution of the combination is a
solution of L(w) u = c for its own w, so a cover of the faces by boxes each proven to
hold no solution proves the combination empty.  A box is excluded, in ball arithmetic
(Arb) valid for every w in it, when

* an enclosure of u from nu of the rows (interval Gauss) violates a sign, or leaves a
  residual of another row that excludes zero; or
* a Farkas certificate holds on the whole box: an exact rational y in the left null space
  of the free unknowns' columns with ``y . col_i(w) sign_i >= 0`` for every
  sign-constrained unknown and ``y . c < 0`` (then ``y . L u = y . c`` has a left side >= 0
  and a right side < 0).  Where a contact's tangential acceleration may vanish in the box
  (``G_j w`` contains 0: the body may pivot about it) its direction is any unit vector,
  and its column's least value over the circle, ``y.g0 - |(y.g1, y.g2)|``, is used.

The y come from a linear program at the box's centre (HiGHS) maximising the margin and
are made exact before the check.  A box neither excluded at ``MIN_WIDTH`` (a solution, a
threshold or a tangency) ends the attempt: the combination is left to the slip-angle
solvers.

References
----------
J. Farkas (1902); R. E. Moore, R. B. Kearfott, M. J. Cloud, *Introduction to Interval
Analysis* (2009), ch. 7 (interval Gauss elimination); Q. Huangfu, J. A. J. Hall (2018),
HiGHS.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ._cone_accel import admissible_space
from ._cone_data import build_system, normalised
from ._cone_field import QQ, affine_solve

__all__ = ["motion_excludes", "MIN_WIDTH", "MAX_BOXES"]

#: Boxes narrower than this are not split further: the proof stops there.
MIN_WIDTH = 1e-4
#: The most boxes one combination may take.
MAX_BOXES = 20000
#: Initial boxes per coordinate of a face (odd: the face's centre is interior).
START_SPLIT = 5


def _q(x):
    from flint import fmpq

    return fmpq(*float(x).as_integer_ratio())


class _Motion:
    """The combination's linear system with the directions as functions of w."""

    def __init__(self, prob, system, G, rho):
        from flint import arb

        self.prob, self.system, self.rho = prob, system, rho
        self.G = G  # per free slip: 2 rows of rho fmpq
        self.n = prob.n
        self.cols0 = system.columns
        self.n0 = len(self.cols0)
        self.p = len(system.free)
        self.nu = self.n0 + self.p + 1  # u0, N per slip, the scale zeta
        self.c = list(system.c)
        self.signs = self._signs()
        self.Gf = [np.array([[float(v) for v in row] for row in g]) for g in G]
        self.L0f = np.array([[float(v) for v in col] for col in self.cols0]).T.reshape(
            self.n, self.n0)
        self.fr = [tuple(np.array([float(v) for v in vec]) for vec in f[2:]) for f in
                   system.free]
        self.cf = np.array([float(v) for v in self.c])
        self.Gb = [[[arb(v) for v in row] for row in g] for g in G]
        self.frb = [tuple([arb(v) for v in vec] for vec in f[2:]) for f in system.free]
        self.L0b = [[arb(v) for v in col] for col in self.cols0]
        self.cb = [arb(v) for v in self.c]

    def _signs(self):
        """Per unknown: +1 / -1 (its sign times it is >= 0) or 0 (free)."""
        combo, out = self.system.combo, []
        for kind, j, _comp in self.system.unknowns:
            mode = combo[j]
            if kind == "gdd":
                out.append(1)
            elif kind == "N" and self.prob.kinds[j] == "unilateral":
                out.append(1)
            elif kind == "N" and mode.endswith(("+", "-")):
                out.append(-1 if mode.endswith("-") else 1)
            else:  # a_t of an open contact, T of a sticking one (its cone relaxed), N free
                out.append(0)
        for j, *_r in self.system.free:
            out.append(-1 if self.system.combo[j].endswith("-") else 1)
        return out + [1]  # zeta > 0

    # -- w and directions ----------------------------------------------------------------
    @staticmethod
    def embed(face, omega, one):
        i, sg = face
        w = list(omega[:i]) + [one * sg] + list(omega[i:])
        return w

    def dirs_float(self, face, om):
        w = np.array(self.embed(face, list(om), 1.0))
        out = []
        for g in self.Gf:
            v = g @ w
            nr = float(np.hypot(*v))
            out.append((v / nr if nr > 0 else np.zeros(2), v, nr))
        return out

    def dirs_ball(self, face, om):
        from flint import arb

        w = self.embed(face, om, arb(1))
        out = []
        for g in self.Gb:
            v = [sum((a * b for a, b in zip(row, w, strict=True)), arb(0)) for row in g]
            n2 = v[0] * v[0] + v[1] * v[1]
            if not n2 > 0:  # the contact's a_t may vanish in the box: d is any unit vector
                unit = arb(0, 1)
                out.append(((unit, unit), v, None))
                continue
            nr = n2.sqrt()
            out.append(((v[0] / nr, v[1] / nr), v, nr))
        return out

    # -- the linear system ----------------------------------------------------------------
    def L_float(self, face, om):
        d = self.dirs_float(face, om)
        A = np.zeros((self.n, self.nu))
        A[:, :self.n0] = self.L0f
        for idx, (g0, g1, g2, h1, h2) in enumerate(self.fr):
            x, y = d[idx][0]
            _d, v, _nr = d[idx]
            A[:, self.n0 + idx] = g0 + x * g1 + y * g2
            A[:, -1] += v[0] * h1 + v[1] * h2  # a_t,j = zeta G_j w
        return A

    def L_ball(self, dirs):
        from flint import arb

        cols = [list(col) for col in self.L0b]
        zeta = [arb(0)] * self.n
        for idx, (g0, g1, g2, h1, h2) in enumerate(self.frb):
            (x, y), v, _nr = dirs[idx]
            cols.append([a + x * b + y * e for a, b, e in zip(g0, g1, g2, strict=True)])
            zeta = [z + v[0] * a + v[1] * b for z, a, b in zip(zeta, h1, h2, strict=True)]
        return cols + [zeta]  # columns

def _farkas(mo, Lmid, relaxed=()):
    """A float left vector y with the largest margin t: ``y . col_i sign_i >= t``, ``y .
    L_free = 0``, ``y . c <= -t``, ``|y| <= 1`` (``relaxed``: free slips whose direction is
    any unit vector, each by a polygon circumscribing the circle); None when t <= 0."""
    from scipy.optimize import linprog

    n = mo.n
    cons = [i for i, s in enumerate(mo.signs) if s]
    free = [i for i, s in enumerate(mo.signs) if not s]
    S = np.array([mo.signs[i] * Lmid[:, i] for i in cons])  # (ncons, n)
    extra = []
    for idx in relaxed:  # any direction: a polygon circumscribing the unit circle
        g0, g1, g2, _h1, _h2 = mo.fr[idx]
        sg = mo.signs[mo.n0 + idx]
        r = 1 / math.cos(math.pi / 16)
        extra += [sg * (g0 + r * math.cos(a) * g1 + r * math.sin(a) * g2)
                  for a in np.linspace(0, 2 * math.pi, 16, endpoint=False)]
    if extra:
        S = np.vstack([S] + [e[None, :] for e in extra])
    A_eq = np.hstack([Lmid[:, free].T, np.zeros((len(free), 1))]) if free else None
    b_eq = np.zeros(len(free)) if free else None
    cost = np.zeros(n + 1)
    cost[-1] = -1.0
    A_ub = np.vstack([np.hstack([-S, np.ones((len(S), 1))]), np.append(mo.cf, 1.0)[None, :]])
    res = linprog(cost, A_ub=A_ub, b_ub=np.zeros(len(S) + 1), A_eq=A_eq, b_eq=b_eq,
                  bounds=[(-1.0, 1.0)] * n + [(None, 1.0)], method="highs")
    if res.status != 0 or res.x[-1] <= 1e-12:
        return None
    return res.x[:n]


def _exact_y(mo, y):
    """The float y made exact and projected onto the left null space of the free
    columns' constant part (exactly), or None."""
    free = [i for i, s in enumerate(mo.signs) if not s]
    ye = [_q(v) for v in y]
    if not free:
        return ye
    # free unknowns are constant columns (free slip unknowns are sign-constrained)
    cols = [mo.cols0[i] for i in free]
    basis = mo.__dict__.get("_leftnull")
    if basis is None:
        sol = affine_solve(QQ, [list(col) for col in cols], [0] * len(cols), mo.n)
        basis = sol[1] if sol is not None else []
        mo._leftnull = basis
    if not basis:
        return None
    Bf = np.array([[float(v) for v in b] for b in basis]).T
    alpha = np.linalg.lstsq(Bf, y, rcond=None)[0]
    ye = [sum((_q(a) * b[r] for a, b in zip(alpha, basis, strict=True)), _q(0.0))
          for r in range(mo.n)]
    return ye


def _dot_cols(mo, ye, dirs, w):
    """``y . col_i(d)`` for every unknown over the directions' enclosures: exact dot
    products with the constant vectors first, so each direction ball enters once."""
    from flint import arb

    def dot(vec):
        return sum((a * b for a, b in zip(ye, vec, strict=True) if a != 0), _q(0.0))

    out = [arb(dot(col)) for col in mo.cols0]
    coef = [_q(0.0)] * mo.rho  # y . zeta column = sum_k coef_k w_k, exactly
    for idx, ((_j, _u, g0, g1, g2, h1, h2), ((x, y), _v, _n)) in enumerate(
            zip(mo.system.free, dirs, strict=True)):
        if _n is None:  # any unit direction: sign * value at its least over the circle
            a0, a1_, a2_ = dot(g0), dot(g1), dot(g2)
            sg = mo.signs[mo.n0 + idx]
            out.append(arb(a0) - sg * (arb(a1_ * a1_ + a2_ * a2_)).sqrt())
        else:
            out.append(arb(dot(g0)) + x * arb(dot(g1)) + y * arb(dot(g2)))
        a1, a2 = dot(h1), dot(h2)
        coef = [c + a1 * mo.G[idx][0][k] + a2 * mo.G[idx][1][k] for k, c in enumerate(coef)]
    out.append(sum((arb(c) * wk for c, wk in zip(coef, w, strict=True)), arb(0)))
    return out


def _free_zero(mo, ye) -> bool:
    """y . col == 0 exactly for every free unknown's (constant) column."""
    return all(sum((a * b for a, b in zip(ye, mo.cols0[i], strict=True) if a != 0), _q(0.0))
               == 0 for i, s in enumerate(mo.signs) if not s)


def _excluded_by_solve(mo, dirs, Lmid) -> bool:
    """An enclosure of u from nu rows (interval Gauss): another row that excludes zero or
    a sign violated on the whole enclosure excludes the box."""
    from flint import arb, arb_mat
    from scipy.linalg import qr

    try:
        _q_, _r_, perm = qr(Lmid.T, pivoting=True)
    except ValueError:
        return False
    sel = sorted(perm[:mo.nu])
    cols = mo.L_ball(dirs)
    try:
        u = arb_mat([[cols[k][r] for k in range(mo.nu)] for r in sel]).solve(
            arb_mat([[mo.cb[r]] for r in sel]))
    except ZeroDivisionError:
        return False
    u = [u[i, 0] for i in range(mo.nu)]
    if not all(v.is_finite() for v in u):
        return False
    if any(s and (u[i] * s) < 0 for i, s in enumerate(mo.signs)):
        return True
    for r in range(mo.n):
        if r in sel:
            continue
        res = sum((cols[k][r] * u[k] for k in range(mo.nu)), arb(0)) - mo.cb[r]
        if res > 0 or res < 0:
            return True
    return False


def _certifies(mo, ye, dirs, w) -> bool:
    """Does the exact y prove, for every w of the box, that no u fits (module notes)?"""
    if not _free_zero(mo, ye):
        return False
    if not sum((a * b for a, b in zip(ye, mo.c, strict=True)), _q(0.0)) < 0:
        return False
    vals = _dot_cols(mo, ye, dirs, w)
    return all(not s or vals[i] * s >= 0 for i, s in enumerate(mo.signs))


def _excluded(mo, face, box, hint=None):
    """``(excluded, y)``: is the box of omega proven to hold no solution?  ``hint``: the
    certificate of the box it was split from, tried first (no linear program)."""
    from flint import arb

    om = [arb(lo).union(arb(hi)) for lo, hi in box]
    dirs = mo.dirs_ball(face, om)
    w = mo.embed(face, om, arb(1))
    if hint is not None and _certifies(mo, hint, dirs, w):
        return True, hint
    mid = [(lo + hi) / 2 for lo, hi in box]
    Lmid = mo.L_float(face, mid)
    if _excluded_by_solve(mo, dirs, Lmid):
        return True, hint
    relaxed = [idx for idx, (_d, _v, nr) in enumerate(dirs) if nr is None]
    y = _farkas(mo, Lmid, relaxed=relaxed)
    ye = None if y is None else _exact_y(mo, y)
    if ye is None:
        return False, hint
    return _certifies(mo, ye, dirs, w), ye


def motion_excludes(prob, system, deadline, max_boxes: int = MAX_BOXES) -> bool:
    """Is the combination proven empty by the branch and bound over the directions of its
    motion (module notes)?  False when the parametrisation does not apply (a drift, rho <
    2), or a box is neither excluded at ``MIN_WIDTH`` nor within ``max_boxes`` boxes."""
    # decided on the normalised problem (same emptiness): the margins of its float LPs
    # are then comparable at every power-of-two scale of the masses and the forces
    prob = normalised(prob)
    system = build_system(prob, system.combo, system.fixed)
    setup = _setup(prob, system)
    if setup is None:
        return False
    mo = _Motion(prob, system, *setup)
    faces = [(i, sg) for i in range(mo.rho) for sg in (1, -1)]
    edges = np.linspace(-1.0, 1.0, START_SPLIT + 1)
    stack = [(face, tuple((float(edges[a]), float(edges[a + 1])) for a in idx), None)
             for face in faces for idx in itertools.product(range(START_SPLIT),
                                                            repeat=mo.rho - 1)]
    boxes = 0
    while stack:
        deadline.check()
        face, box, hint = stack.pop()
        boxes += 1
        if boxes > max_boxes:
            return False
        done, hint = _excluded(mo, face, box, hint)
        if done:
            continue
        w = int(np.argmax([hi - lo for lo, hi in box]))
        lo, hi = box[w]
        if hi - lo < MIN_WIDTH:
            return False
        half = (lo + hi) / 2
        stack.append((face, box[:w] + ((lo, half),) + box[w + 1:], hint))
        stack.append((face, box[:w] + ((half, hi),) + box[w + 1:], hint))
    return True


def _setup(prob, system):
    """``(G, rho)`` of the module notes, or None when the parametrisation does not apply."""
    from flint import fmpq

    if len(system.free) < 2 or system.fixed:
        return None
    space = admissible_space(prob, system)
    if space is None:
        return None
    a0, E = space
    stick_of = {j: u for u, j in enumerate(prob.sticking)}
    rows = [r for j, *_x in system.free for r in prob.tangent_rows(stick_of[j])]
    b = [a0[r] for r in rows]
    ES = [[col[r] for col in E] for r in rows]  # (2p, nu)
    if not E:
        return None
    if any(v != 0 for v in b) and affine_solve(QQ, ES, [-v for v in b], len(E)) is None:
        return None  # a drift that no admissible acceleration cancels
    # independent columns of E_S, exactly (greedy rank test)
    chosen = []
    for k in range(len(E)):
        trial = chosen + [k]
        sub = [[row[c] for c in trial] for row in ES]
        sol = affine_solve(QQ, sub, [fmpq(0)] * len(rows), len(trial))
        if sol is not None and not sol[1]:
            chosen = trial
    rho = len(chosen)
    if rho < 2:
        return None
    G = [[[ES[2 * i + a][c] for c in chosen] for a in (0, 1)] for i in range(len(system.free))]
    return G, rho
