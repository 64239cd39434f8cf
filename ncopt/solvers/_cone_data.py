"""Contact-space data with 3D sticking contacts, and the linear system of one mode combination.

Contact space (:mod:`ncopt.mechanics.reduction`, generalised to 3D sticking contacts)::

    a = W r + H |N| + c,    a = (gdd, a_t),   r = (N, T)

rows/columns: the k normal rows, then two tangent rows per sticking contact (the
components along an orthonormal basis t1, t2 of its tangent plane).  H carries the
friction of sliding contacts (the paper's form) and is zero on sticking contacts' columns.

Modes (a partition of the solutions: each solution is in exactly one combination):

=====================  ==========================================================
unilateral             ``open``: N = 0, gdd >= 0;  ``closed``: gdd = 0, N > 0
bilateral, H col != 0  ``closed+``: N >= 0;  ``closed-``: N < 0 (|N| = sigma N)
bilateral, H col = 0   ``closed``: N free
sticking, unilateral   ``open``: N = 0, T = 0, gdd >= 0, a_t free;
                       ``stick``: gdd = 0, a_t = 0, N > 0, |T| <= mu N;
                       ``slip``: gdd = 0, N > 0, T = -mu N d, a_t = s d, s > 0, |d| = 1
sticking, bilateral    ``stick+``/``stick-``, ``slip+``/``slip-`` with sigma N >= 0 / < 0
                       and |N| = sigma N in the cone
=====================  ==========================================================

(maximal dissipation: a slipping contact's friction opposes its tangential acceleration).
With ``W' = W + H diag(sigma)`` on the normal columns each row i carries one unknown
(r_i or a_i) except at a slipping contact, whose N and s carry three rows::

    a - W' r = c   ->   L(d) u = c,

linear in u, with the N and s columns of a slipping contact affine in its direction d.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import ProblemError
from ..lcp.balls import as_values, is_exact, show
from ._cone_feasible import Condition

__all__ = ["ConeProblem", "contact_modes", "ModeSystem", "build_system", "public_mode",
           "phys_layout", "normalised", "on_mode_boundary", "KINDS"]

KINDS = ("unilateral", "bilateral")


def _exact_array(a, what, ndim):
    arr = as_values(a, what, ndim)
    for idx, v in np.ndenumerate(arr):
        if not is_exact(v):
            raise ProblemError(f"{what} entry {idx} is a ball ({show(v)}): the circular-cone "
                               "solver needs exact data (floats are taken at their exact "
                               "binary value)")
    return arr


def _floats_of(a, what):
    """The nearest doubles of an exact array; an entry beyond the float range (e.g. W =
    1/m at a subnormal mass) is refused by name: the solver's searches run in floats."""
    out = np.empty(a.shape)
    for idx, v in np.ndenumerate(a):
        try:
            out[idx] = float(v)
        except OverflowError:
            out[idx] = math.inf
        if not math.isfinite(out[idx]):
            raise ProblemError(f"{what} entry {idx} is beyond the float range ({show(v)}): "
                               "rescale the problem (masses, lengths or forces by a power "
                               "of two)")
    return out


@dataclass(frozen=True, eq=False)
class ConeProblem:
    """Contact-space data of a system with 3D sticking contacts (see the module notes).

    Parameters
    ----------
    W : (n, n) array_like
        Generalised Delassus matrix, n = k + 2 m.
    H : (n, k) array_like
        Sliding friction (zero on the columns of sticking contacts).
    c : (n,) array_like
    kinds : sequence of {"unilateral", "bilateral"}
        One per contact (k).
    sticking : sequence of int
        The contacts (indices < k) that stick, in the order of their tangent rows:
        sticking contact u has rows ``k + 2u`` and ``k + 2u + 1``.
    mu : sequence of numbers
        Friction coefficient (> 0) of each sticking contact.
    names : sequence of str, optional
    outputs : mapping, optional
        ``name -> (X, Y, z)``: further quantities ``X r + Y |N| + z`` to report (e.g. the
        generalised accelerations ``C^-1 (Jf^T r + T_s^T D |N| + Q - h)``), shapes
        (o, n), (o, k), (o,).

    Every number is exact: floats are their binary values, ints, Fractions and fmpq are
    exact; a ball (arb of nonzero radius) is refused.
    """

    W: object
    H: object
    c: object
    kinds: tuple
    sticking: tuple = ()
    mu: tuple = ()
    names: tuple | None = None
    outputs: Mapping | None = None
    _floats: tuple = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        kinds = tuple(self.kinds)
        k = len(kinds)
        if k == 0:
            raise ProblemError("kinds must name at least one contact")
        bad = [x for x in kinds if x not in KINDS]
        if bad:
            raise ProblemError(f"kinds must be 'unilateral' or 'bilateral', got {bad[0]!r}")
        sticking = tuple(self.sticking)
        for j in sticking:
            if isinstance(j, bool) or not isinstance(j, int | np.integer) or not 0 <= j < k:
                raise ProblemError(f"sticking must hold contact indices in 0..{k - 1}, got {j!r}")
        if len(set(sticking)) != len(sticking):
            raise ProblemError(f"sticking lists a contact twice: {sticking}")
        sticking = tuple(int(j) for j in sticking)
        m = len(sticking)
        n = k + 2 * m
        W = _exact_array(self.W, "W", 2)
        H = _exact_array(self.H, "H", 2)
        c = _exact_array(self.c, "c", 1)
        if W.shape != (n, n):
            raise ProblemError(f"W must be ({n}, {n}) for {k} contacts of which {m} stick, got "
                               f"{W.shape}")
        if H.shape != (n, k):
            raise ProblemError(f"H must be ({n}, {k}), got {H.shape}")
        if c.shape != (n,):
            raise ProblemError(f"c must have {n} entries, got {c.shape}")
        mu = _exact_array(list(self.mu), "mu", 1) if len(self.mu) else np.empty(0, object)
        if mu.shape != (m,):
            raise ProblemError(f"mu must have one entry per sticking contact ({m}), got "
                               f"{mu.shape[0]}")
        if any(v <= 0 for v in mu):
            raise ProblemError(f"mu of a sticking contact must be > 0, got {[show(v) for v in mu]}")
        for j in sticking:
            if any(v != 0 for v in H[:, j]):
                raise ProblemError(f"H must be zero on the column of sticking contact {j} (its "
                                   "friction is an unknown of the cone, not sliding friction)")
        names = tuple(f"c{j}" for j in range(k)) if self.names is None else tuple(self.names)
        if len(names) != k or not all(isinstance(s, str) for s in names):
            raise ProblemError(f"names must be {k} strings, got {self.names!r}")
        outputs = {}
        for name, value in (self.outputs or {}).items():
            try:
                X, Y, z = value
            except (TypeError, ValueError):
                raise ProblemError(f"outputs[{name!r}] must be a triple (X, Y, z)") from None
            X = _exact_array(X, f"outputs[{name!r}] X", 2)
            Y = _exact_array(Y, f"outputs[{name!r}] Y", 2)
            z = _exact_array(z, f"outputs[{name!r}] z", 1)
            o = z.shape[0]
            if X.shape != (o, n) or Y.shape != (o, k):
                raise ProblemError(f"outputs[{name!r}] must have shapes ({o}, {n}), ({o}, {k}), "
                                   f"({o},); got {X.shape}, {Y.shape}")
            outputs[str(name)] = (X, Y, z)
        for name, v in (("kinds", kinds), ("sticking", sticking), ("mu", tuple(mu)),
                        ("names", names), ("W", W), ("H", H), ("c", c), ("outputs", outputs)):
            object.__setattr__(self, name, v)
        for arr in (W, H, c):
            arr.setflags(write=False)
        floats = tuple(_floats_of(a, name) for a, name in ((W, "W"), (H, "H"), (c, "c")))
        object.__setattr__(self, "_floats", floats)

    @property
    def k(self) -> int:
        return len(self.kinds)

    @property
    def m(self) -> int:
        return len(self.sticking)

    @property
    def n(self) -> int:
        return self.k + 2 * self.m

    def floats(self):
        """(W, H, c) as float arrays (the nearest doubles)."""
        return self._floats

    def tangent_rows(self, u: int) -> tuple[int, int]:
        return self.k + 2 * u, self.k + 2 * u + 1


def contact_modes(prob: ConeProblem) -> list[tuple[str, ...]]:
    """The modes each contact can be in (module notes), in enumeration order."""
    out = []
    stick = set(prob.sticking)
    for j, kind in enumerate(prob.kinds):
        if j in stick:
            out.append(("open", "stick", "slip") if kind == "unilateral"
                       else ("stick+", "stick-", "slip+", "slip-"))
        elif kind == "unilateral":
            out.append(("open", "closed"))
        elif any(v != 0 for v in prob.H[:, j]) or any(
                any(v != 0 for v in Y[:, j]) for _X, Y, _z in prob.outputs.values()):
            # |N| enters H or an output: the sign of N is a mode
            out.append(("closed+", "closed-"))
        else:
            out.append(("closed",))
    return out


def public_mode(mode: str) -> str:
    """The reported mode: "open", "closed", "stick" or "slip"."""
    return mode.rstrip("+-")


def _sigma(mode: str) -> int:
    return -1 if mode.endswith("-") else 1


def phys_layout(prob: ConeProblem, slipping) -> dict:
    """Offsets in the physical vector q = (N (k), T (2m), gdd (k), a_t (2m), s (p))."""
    k, m = prob.k, prob.m
    return {"N": 0, "T": k, "gdd": k + 2 * m, "at": 2 * k + 2 * m, "s": 2 * k + 4 * m,
            "size": 2 * k + 4 * m + len(slipping)}


@dataclass
class ModeSystem:
    """``L(d) u = c`` of one mode combination (module notes).

    ``columns`` are the constant columns (L0), ``free`` the slipping contacts whose
    direction is unknown, each with its N column ``g0 + x g1 + y g2`` and its s column
    ``x h1 + y h2``; a slipping contact with a ``fixed`` rational direction has constant
    columns.  ``unknowns[i]`` is what unknown i is: ``(kind, contact, component)``.
    """

    combo: tuple
    columns: list
    unknowns: list
    free: list  # (contact, u, g0, g1, g2, h1, h2)
    fixed: dict
    slipping: list  # every slipping contact, in the order of the s entries of q
    conditions: list
    c: list
    sigma: dict


def _wcol(prob, Wp, i):
    return [-Wp[r][i] for r in range(prob.n)]


def build_system(prob: ConeProblem, combo, fixed=None) -> ModeSystem:
    """The linear system and the conditions of one mode combination.

    ``fixed`` maps slipping contacts to a rational direction (x, y) with x^2 + y^2 = 1.
    """
    from flint import fmpq

    fixed = dict(fixed or {})
    k, n = prob.k, prob.n
    zero = fmpq(0)
    sigma = {j: _sigma(mode) for j, mode in enumerate(combo)}
    Wp = [[fmpq(v) for v in row] for row in prob.W]
    for j in range(k):  # W' = W + H diag(sigma) on the normal columns
        if any(v != 0 for v in prob.H[:, j]):
            for r in range(n):
                Wp[r][j] += sigma[j] * prob.H[r, j]

    def unit(r):
        e = [zero] * n
        e[r] = fmpq(1)
        return e

    lay = phys_layout(prob, [])
    stick_of = {j: u for u, j in enumerate(prob.sticking)}
    slipping = [j for j, mode in enumerate(combo) if mode.startswith("slip")]
    columns, unknowns, free, conditions = [], [], [], []
    name = prob.names
    for j, mode in enumerate(combo):
        pm = public_mode(mode)
        u = stick_of.get(j)
        rows = prob.tangent_rows(u) if u is not None else ()
        iN, igdd = lay["N"] + j, lay["gdd"] + j
        if pm == "open":
            columns.append(unit(j))
            unknowns.append(("gdd", j, 0))
            conditions.append(Condition("lin", igdd, 1, False, what=f"gdd of {name[j]} >= 0"))
            if u is not None:
                for comp, r in enumerate(rows):
                    columns.append(unit(r))
                    unknowns.append(("at", j, comp))
            continue
        s = sigma[j]
        if prob.kinds[j] == "unilateral":
            conditions.append(Condition("lin", iN, 1, True, what=f"N of {name[j]} > 0"))
        elif mode.endswith("+"):
            conditions.append(Condition("lin", iN, 1, False, what=f"N of {name[j]} >= 0"))
        elif mode.endswith("-"):
            conditions.append(Condition("lin", iN, -1, True, what=f"N of {name[j]} < 0"))
        if pm in ("closed", "stick"):
            columns.append(_wcol(prob, Wp, j))
            unknowns.append(("N", j, 0))
        if pm == "stick":
            mu = fmpq(prob.mu[u])
            for comp, r in enumerate(rows):
                columns.append(_wcol(prob, Wp, r))
                unknowns.append(("T", j, comp))
            iT = lay["T"] + 2 * u
            conditions.append(Condition("soc", iN, tangent=(iT, iT + 1), scale=mu * s,
                                        what=f"|T| <= mu |N| at {name[j]}"))
        if pm == "slip":
            mu = fmpq(prob.mu[u])
            g0 = _wcol(prob, Wp, j)
            g1 = [mu * s * Wp[r][rows[0]] for r in range(n)]
            g2 = [mu * s * Wp[r][rows[1]] for r in range(n)]
            h1, h2 = unit(rows[0]), unit(rows[1])
            isl = lay["s"] + slipping.index(j)
            conditions.append(Condition("lin", isl, 1, True, what=f"slip rate of {name[j]} > 0"))
            if j in fixed:
                x, y = fixed[j]
                columns.append([a + x * b + y * cc for a, b, cc in zip(g0, g1, g2, strict=True)])
                unknowns.append(("N", j, 0))
                columns.append([x * a + y * b for a, b in zip(h1, h2, strict=True)])
                unknowns.append(("s", j, 0))
            else:
                free.append((j, u, g0, g1, g2, h1, h2))
    c = [fmpq(v) for v in prob.c]
    return ModeSystem(tuple(combo), columns, unknowns, free, fixed, slipping, conditions, c,
                      sigma)


def phys_values(prob: ConeProblem, system: ModeSystem, F, u_const, free_values, directions):
    """The physical vector q of one point, in the field F.

    u_const: values of the constant columns' unknowns; free_values: (N, s) of each free
    slipping contact (in system.free order); directions: contact -> (x, y) for every
    slipping contact (fixed and free), elements of F.
    """
    lay = phys_layout(prob, system.slipping)
    zero = F.coerce(0)
    q = [zero] * lay["size"]
    stick_of = {j: u for u, j in enumerate(prob.sticking)}
    Nslip, sslip = {}, {}
    for (kind, j, comp), v in zip(system.unknowns, u_const, strict=True):
        if kind == "N":
            q[lay["N"] + j] = v
            if j in system.fixed:
                Nslip[j] = v
        elif kind == "gdd":
            q[lay["gdd"] + j] = v
        elif kind == "T":
            q[lay["T"] + 2 * stick_of[j] + comp] = v
        elif kind == "at":
            q[lay["at"] + 2 * stick_of[j] + comp] = v
        elif kind == "s":
            sslip[j] = v
    for (j, *_), (N, s) in zip(system.free, free_values, strict=True):
        q[lay["N"] + j] = N
        Nslip[j], sslip[j] = N, s
    for j in system.slipping:
        u = stick_of[j]
        x, y = directions[j]
        f = -F.coerce(prob.mu[u]) * system.sigma[j] * Nslip[j]
        q[lay["T"] + 2 * u], q[lay["T"] + 2 * u + 1] = f * x, f * y
        q[lay["at"] + 2 * u], q[lay["at"] + 2 * u + 1] = sslip[j] * x, sslip[j] * y
        q[lay["s"] + system.slipping.index(j)] = sslip[j]
    return q


def normalised(prob: ConeProblem) -> ConeProblem:
    """The problem with W, H over the power of two of their largest entry and c over
    that of its largest (exact, outputs dropped).

    A solution (N, T, a) of ``prob`` is one (2^(kw - kc) N, 2^(kw - kc) T, 2^-kc a) of
    the normalised problem and back (``a = W r + H |N| + c`` is homogeneous and every
    mode condition is a cone), so a combination is empty for both or neither; every
    power-of-two scale of the masses and forces has the same normalised problem."""
    from flint import fmpq

    from ._cone_field import top_exponent

    kw = top_exponent(list(prob.W.flat) + list(prob.H.flat)) or 0
    kc = top_exponent(list(prob.c)) or 0

    def times(a, k):
        return np.array([fmpq(v) * fmpq(2) ** k if k else v for v in a.flat],
                        dtype=object).reshape(a.shape)

    return ConeProblem(times(prob.W, -kw), times(prob.H, -kw), times(prob.c, -kc),
                       kinds=prob.kinds, sticking=prob.sticking, mu=prob.mu, names=prob.names)


def combinations(prob: ConeProblem):
    """Every mode combination, by number of slipping contacts (cheapest first)."""
    combos = list(itertools.product(*contact_modes(prob)))
    return sorted(combos, key=lambda cb: sum(m.startswith("slip") for m in cb))


def on_mode_boundary(prob: ConeProblem, sol) -> bool:
    """A solution on the boundary between two modes of a contact, where a perturbation
    of the data may change the modes and the count (degenerate, like a pair with
    ``z_i = w_i = 0`` of an LCP): a unilateral contact with N = 0 and gdd = 0 (open
    and closed); a contact sticking exactly on its cone, ``|T| = mu |N|`` with a_t = 0
    (stick and slip); a bilateral contact whose friction follows the sign of N, at
    N = 0.  Decided exactly; a ball that cannot exclude the boundary counts as on it
    (numerically undecidable)."""
    def zero(v):  # exactly zero, or a ball that contains 0
        return not (v > 0 or v < 0)

    sticking = {j: u for u, j in enumerate(prob.sticking)}
    for j, kind in enumerate(prob.kinds):
        N = sol.reactions[j]
        if kind == "unilateral" and zero(N) and zero(sol.gap_accelerations[j]):
            return True
        if kind == "bilateral" and zero(N) and (j in sticking or any(
                v != 0 for v in prob.H[:, j])):
            return True
        if j in sticking and sol.modes[j] == "stick":
            t1, t2 = sol.tangential[sticking[j]]
            mu = prob.mu[sticking[j]]
            if zero(t1 * t1 + t2 * t2 - mu * mu * N * N):
                return True
    return False
