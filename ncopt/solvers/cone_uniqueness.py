"""One solution for every applied force with 3D contacts at rest: a strong-monotonicity proof.

The decision lives in the solvers layer so that :func:`ncopt.solvers.circular_cone.solve_cone`
can stop at its first verified solution when the proof holds (that solution is then the
only one); :mod:`ncopt.analysis.certificates.cone_monotone` (``ncopt.certify``, method
``cone_monotone``) re-exports it.

The problem as a variational inequality
---------------------------------------
Contact space (:mod:`ncopt.mechanics.cone_contacts`): ``a = W r + H |N| + c``, r = (N of
every contact, T of each 3D contact at rest), a = (gdd, a_t).  Group the unknowns by
contact, ``x_j = N_j`` for a contact without a cone, ``x_u = (N_u, T_u)`` for a 3D contact
at rest, and let ``K = prod K_j`` with ``K_j = R_+`` (unilateral), ``R`` (bilateral) or
the Coulomb cone ``K_mu = {(N, T): |T| <= mu N}``.  Its dual cone is
``K_mu* = {(v_N, v_T): v_N >= mu |v_T|}``.  De Saxce's modified velocity

    F_j(x) = a_n,j,      F_u(x) = (a_n,u + mu_u |a_t,u|, a_t,u),      a = W x + H |N| + c,

makes the contact law a cone complementarity ``K ∋ x ⊥ F(x) ∈ K*``, i.e. the
variational inequality VI(K, F): at a cone contact, x_u = 0 gives ``a_n >= 0`` (open,
a_t free); x_u inside the cone gives ``F_u = 0``: ``a_t = 0``, ``a_n = 0`` (stick);
x_u = (N, -mu N d) on the boundary gives ``F_u = lambda (mu, d)``, lambda >= 0:
``a_n = 0``, ``a_t = lambda d`` (slip with maximal dissipation, or stick at the
boundary).  A unilateral contact gives ``0 <= N ⊥ a_n >= 0``, a bilateral one
``a_n = 0``.  So x solves VI(K, F) iff (x, a) is a solution of the contact problem (De
Saxce and Feng 1991).  Multiplying each block F_j by a constant ``lambda_j > 0`` keeps
the complementarity, so VI(K, Lambda F) has the same solutions.

Strong monotonicity
-------------------
If ``(G(x) - G(y)) . (x - y) >= m |x - y|^2`` on K with m > 0 (G = Lambda F, continuous),
VI(K, G) has exactly one solution for every c (Facchinei and Pang 2003, Thm 2.3.3), i.e.
exactly one solution for every applied force Q (Q enters c only; W and H do not depend
on it), in every load space.  Bound the terms, with dx = x - y:

* on K a unilateral contact has ``|N| = N``: its H column is linear, ``W_eff = W + H P``
  (P puts unilateral sliding contacts' columns in place);
* ``mu_u dN_u (|a_t,u(x)| - |a_t,u(y)|) >= -mu_u |dN_u| |W_Tu dx|`` (triangle inequality;
  ``W_Tu`` the two tangent rows of u in W_eff);
* Young, with rational ``eps_u > 0``: ``|dN_u| |W_Tu dx| <= (eps_u dN_u^2 + |W_Tu dx|^2 /
  eps_u) / 2``.

Hence ``(G(x) - G(y)) . dx >= dx^T S dx`` with

    S = sym(Lambda W_eff) - sum_u (lambda_u mu_u / 2) (eps_u e_Nu e_Nu^T + W_Tu^T W_Tu / eps_u),

and ``S`` positive definite is the proof.  It is decided exactly: S is built over Q from
the exact W, H (fmpq) and rational lambda, eps, and its LDL^T pivots are all positive.
The weights are found as the float optimum of an LMI, linear in ``(lambda, rho)`` with
``rho_u = lambda_u eps_u`` by a Schur complement::

    [ sym(Lambda W_eff) - sum_u mu_u rho_u / 2 e_Nu e_Nu^T    lambda_u W_Tu^T ...     ]
    [ lambda_u W_Tu ...                                       diag(2 rho_u / mu_u) I_2 ]  >> t I,

maximising t (``sum lambda = k``), then rounded to rationals; only the exact check
decides.

Decoupled normals (tried first)
-------------------------------
When the normal accelerations do not depend on the tangential reactions -- the rows of
the normals in W_eff are exactly 0 on the tangential columns (``W_NT = 0``, e.g. a
particle on a level floor) -- the problem splits: the normal conditions (open: N = 0,
a_n >= 0; stick, slip: a_n = 0) are a complementarity problem in N alone, with the
affine map ``W_eff,NN N + c_n``, which has one solution for every c_n when
``sym(W_eff,NN)`` is positive definite (strongly monotone, Facchinei and Pang Thm
2.3.3); given N, the friction law at the 3D contacts at rest is VI(D(N), a_t) over the
disks ``|T_u| <= mu_u N_u`` (stick inside: a_t = 0; slip on the circle: -a_t in the
normal cone, i.e. a_t = s d with T = -mu N d, s >= 0; N = 0: T = 0), with a_t =
``W_TT T + W_TN N + c_t``, one solution when ``sym(W_TT)`` is positive definite.  So
both symmetric blocks positive definite (exact pivots) is a proof too, for every mu.

What it does not decide
-----------------------
The condition is sufficient, not necessary.  It needs W_eff nonsingular (a static
indeterminacy, e.g. a box on four corners or a rod lying on its axis, never passes), and
it bounds the friction terms by their worst case: a particle of mass m on a plane (W =
I/m) gives ``dx^T W dx - mu |dN| |dT| / m``, positive definite iff mu < 2 -- and for
mu >= 2 the De Saxce map of the particle is not monotone at all (take T_x, T_y parallel),
although the particle has one solution for every force (the decoupled proof covers it
when W_NT is exactly 0, as the exact reduction gives for a particle in its contact's
axes; a coupling at rounding level would leave it to the monotone bound).  Bilateral
contacts at rest (the cone |T| <= mu |N| is not convex) and bilateral sliding contacts
with friction (|N| not linear on K) are left to the other strategies.

References
----------
G. De Saxce, Z.-Q. Feng, "New inequality and functional for contact with friction: the
implicit standard material approach", Mech. Struct. Mach. 19 (1991); F. Facchinei, J.-S.
Pang, *Finite-Dimensional Variational Inequalities and Complementarity Problems* (2003),
Thm 2.3.3; Ivanov (2003), Proposition 1 (the P-matrix analogue for sliding contacts).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..errors import ProblemError

__all__ = ["MonotoneEvidence", "monotone_matrix", "ldl_pivots", "find_monotone",
           "check_monotone", "effective_matrix", "decoupled_pivots", "uniqueness_proof"]

#: significant digits kept when the LMI's float weights are rounded to rationals
DIGITS = 10


@dataclass(frozen=True)
class MonotoneEvidence:
    """A strong-monotonicity proof (module notes), re-checkable by :func:`check_monotone`.

    Attributes
    ----------
    weights : tuple of Fraction
        ``lambda_j > 0`` per contact.
    eps : tuple of Fraction
        ``eps_u > 0`` per 3D contact at rest (Young's inequality).
    pivots : tuple of Fraction
        The exact LDL^T pivots of S, all positive.
    margin : float
        The LMI's t for W scaled to max entry 1: how far from failing (floats, informative;
        0 for the decoupled proof).
    kind : {"monotone", "decoupled"}
        ``"decoupled"``: W_NT = 0 and the pivots are those of ``sym(W_eff,NN)`` then of
        ``sym(W_TT)`` (module notes); weights and eps are empty.
    """

    weights: tuple
    eps: tuple
    pivots: tuple
    margin: float
    kind: str = "monotone"

    def statement(self) -> str:
        """What was proven, one clause."""
        if self.kind == "decoupled":
            return ("the normal accelerations do not depend on the friction (W_NT = 0) and "
                    "both symmetric blocks are positive definite (exact pivots; a sufficient "
                    "condition)")
        return ("De Saxce's map is strongly monotone on the contacts' Coulomb cones (S "
                "positive definite, exact pivots; a sufficient condition)")

    def as_dict(self) -> dict:
        return {"weights": list(self.weights), "eps": list(self.eps),
                "pivots": list(self.pivots), "margin": self.margin, "kind": self.kind}


def _fmpq(v):
    import flint

    if isinstance(v, flint.fmpq):
        return v
    v = Fraction(v)
    return flint.fmpq(v.numerator, v.denominator)


def _fraction(v) -> Fraction:
    return Fraction(int(v.p), int(v.q))


def effective_matrix(cp):
    """``(W_eff, None)`` of a :class:`~ncopt.solvers.circular_cone.ConeProblem` -- W with
    the unilateral sliding contacts' H columns added (|N| = N on K) -- as a list of rows
    of fmpq; or ``(None, reason)`` when this proof does not apply."""
    k = len(cp.kinds)
    bad = [cp.names[j] for j in cp.sticking if cp.kinds[j] != "unilateral"]
    if bad:
        return None, (f"contact {bad[0]!r} is bilateral and at rest: its cone |T| <= mu |N| "
                      "is not convex, outside the monotonicity proof")
    W = [[_fmpq(v) for v in row] for row in cp.W]
    for j in range(k):
        col = [_fmpq(v) for v in cp.H[:, j]]
        if all(v == 0 for v in col):
            continue
        if cp.kinds[j] != "unilateral":
            return None, (f"contact {cp.names[j]!r} is bilateral and slides with friction: "
                          "|N| is not linear on its half-line, outside the monotonicity proof")
        for i, v in enumerate(col):
            W[i][j] += v
    return W, None


def _rows_of(cp):
    """Contact of every row of contact space (normals, then two tangent rows per cone)."""
    return list(range(len(cp.kinds))) + [j for j in cp.sticking for _ in (0, 1)]


def monotone_matrix(cp, weights, eps, W=None):
    """The exact S of the module notes (list of rows of fmpq) for rational weights
    (per contact) and eps (per 3D contact at rest)."""
    if W is None:
        W, why = effective_matrix(cp)
        if W is None:
            raise ProblemError(f"cp: {why}")
    k, n = len(cp.kinds), len(W)
    lam = [_fmpq(v) for v in weights]
    ep = [_fmpq(v) for v in eps]
    mu = [_fmpq(v) for v in cp.mu]
    rows = _rows_of(cp)
    half = _fmpq(Fraction(1, 2))
    S = [[half * (lam[rows[i]] * W[i][j] + lam[rows[j]] * W[j][i]) for j in range(n)]
         for i in range(n)]
    for u, c in enumerate(cp.sticking):
        f = half * lam[c] * mu[u]
        S[c][c] -= f * ep[u]
        t1, t2 = W[k + 2 * u], W[k + 2 * u + 1]
        g = f / ep[u]
        for i in range(n):
            if t1[i] == 0 and t2[i] == 0:
                continue
            for j in range(n):
                S[i][j] -= g * (t1[i] * t1[j] + t2[i] * t2[j])
    return S


def ldl_pivots(S, check=None):
    """The exact pivots of ``S = L D L^T`` (symmetric, over Q) while they are positive:
    all n of them iff S is positive definite (Sylvester), else the list up to and
    including the first pivot <= 0."""
    A = [list(row) for row in S]
    n = len(A)
    pivots = []
    for i in range(n):
        if check is not None:
            check()
        d = A[i][i]
        pivots.append(d)
        if d <= 0:
            return pivots
        for r in range(i + 1, n):
            f = A[r][i] / d
            if f == 0:
                continue
            for c in range(i + 1, r + 1):  # the lower triangle is enough (symmetric)
                A[r][c] -= f * A[c][i]
    return pivots


def decoupled_pivots(cp, W, check=None):
    """The exact pivots of ``sym(W_NN)`` then ``sym(W_TT)`` when ``W_NT = 0`` exactly
    (module notes, decoupled normals), else None."""
    k, n = len(cp.kinds), len(W)
    if any(W[i][j] != 0 for i in range(k) for j in range(k, n)):
        return None
    half = _fmpq(Fraction(1, 2))
    blocks = [range(k), range(k, n)]
    pivots = []
    for b in blocks:
        pivots += ldl_pivots([[half * (W[i][j] + W[j][i]) for j in b] for i in b], check)
    return pivots


def _lmi(Wf, cp, time_limit):
    """The float LMI of the module notes: ``(t, lambda, rho)``, or None if it failed."""
    import cvxpy as cvx

    k, n, s = len(cp.kinds), Wf.shape[0], len(cp.sticking)
    mu = np.array([float(v) for v in cp.mu])
    P = np.zeros((n, k))
    for i, j in enumerate(_rows_of(cp)):
        P[i, j] = 1.0
    lam, rho, t = cvx.Variable(k), cvx.Variable(s), cvx.Variable()
    X = cvx.diag(P @ lam) @ Wf
    A = (X + X.T) / 2
    for u, c in enumerate(cp.sticking):
        E = np.zeros((n, n))
        E[c, c] = 1.0
        A = A - (mu[u] / 2) * rho[u] * E
    B = cvx.hstack([lam[c] * Wf[k + 2 * u:k + 2 * u + 2].T for u, c in enumerate(cp.sticking)])
    D = cvx.diag(cvx.hstack([2 * rho[u] / mu[u] for u in range(s) for _ in (0, 1)]))
    M = cvx.bmat([[A, B], [B.T, D]])
    cons = [(M + M.T) / 2 >> t * np.eye(n + 2 * s), lam >= 0, rho >= 0, cvx.sum(lam) == k,
            t <= 1]
    opts = {} if time_limit is None else {"time_limit": max(float(time_limit), 1e-3)}
    try:
        cvx.Problem(cvx.Maximize(t), cons).solve(solver="CLARABEL", **opts)
    except (cvx.error.SolverError, ValueError, ArithmeticError):
        return None
    if t.value is None or lam.value is None or rho.value is None:
        return None
    return float(t.value), np.asarray(lam.value, dtype=float), np.asarray(rho.value, dtype=float)


def _rational(x: float) -> Fraction:
    return Fraction(f"{x:.{DIGITS}g}")  # the decimal, exactly: short numerators


def find_monotone(cp, deadline=None, *, decoupled: bool = True):
    """``(MonotoneEvidence, None)`` when the decoupled proof holds (tried first unless
    ``decoupled`` is False) or S is proven positive definite for weights found by the
    LMI (module notes), else ``(None, reason)``.  ``deadline`` (a
    :class:`~ncopt._common.deadline.Deadline`) bounds the LMI and the exact check
    (TimeLimitReached)."""
    W, why = effective_matrix(cp)
    if W is None:
        return None, why
    pivots = decoupled_pivots(cp, W, None if deadline is None else deadline.check) \
        if decoupled else None
    if pivots is not None and all(p > 0 for p in pivots) and len(pivots) == len(W):
        return MonotoneEvidence(weights=(), eps=(), pivots=tuple(_fraction(p) for p in pivots),
                                margin=0.0, kind="decoupled"), None
    from ..lcp.exact import to_float
    from ._cone_field import top_exponent

    top = top_exponent([v for row in W for v in row])
    if top is None:
        return None, "W is zero: no contact is resisted by inertia"
    # W over the power of two of its largest entry (exact): its floats neither overflow
    # (W + W^T at a mass of 2^-1021) nor underflow (W of 2^-2000 at a mass of 2^2000)
    unit = _fmpq(2) ** -top
    Wf = np.array([[to_float(v * unit) for v in row] for row in W])
    scale = float(np.max(np.abs(Wf)))
    if np.linalg.matrix_rank(Wf + Wf.T) < Wf.shape[0]:
        return None, ("the symmetric part of W is singular in floats (e.g. a static "
                      "indeterminacy): never strongly monotone")
    if deadline is not None:
        deadline.check()
    found = _lmi(Wf / scale, cp, None if deadline is None else deadline.remaining())
    if deadline is not None:
        deadline.check()
    if found is None:
        return None, "the weights' LMI (Clarabel) did not solve"
    t, lam, rho = found
    if not t > 0:
        return None, (f"no weights make S positive definite (the LMI's optimum is t = {t:.3g} "
                      "<= 0 for W scaled to entries <= 1): the friction terms may outweigh W")
    lam = np.maximum(lam, 1e-9 * np.max(lam))
    rho = np.maximum(rho, 1e-12)
    weights = tuple(_rational(v) for v in lam)
    eps = tuple(_rational(scale * rho[u] / lam[c]) * Fraction(2) ** top
                for u, c in enumerate(cp.sticking))
    S = monotone_matrix(cp, weights, eps, W)
    pivots = ldl_pivots(S, None if deadline is None else deadline.check)
    if len(pivots) < len(S) or pivots[-1] <= 0:
        return None, (f"the LMI's weights (t = {t:.3g}) rounded to rationals do not make S "
                      "positive definite exactly (a pivot <= 0): too close to failing")
    return MonotoneEvidence(weights=weights, eps=eps,
                            pivots=tuple(_fraction(p) for p in pivots), margin=t), None


def check_monotone(cp, evidence: MonotoneEvidence, check=None) -> bool:
    """Re-check a proof from the problem's exact data: positive weights and eps of the
    right lengths, and S's exact LDL^T pivots all positive and equal to those stored."""
    W, _ = effective_matrix(cp)
    if W is None:
        return False
    if evidence.kind == "decoupled":
        pivots = decoupled_pivots(cp, W, check)
        return (pivots is not None and len(pivots) == len(W) and all(p > 0 for p in pivots)
                and [_fraction(p) for p in pivots] == [Fraction(p) for p in evidence.pivots])
    if evidence.kind != "monotone":
        return False
    w, e = tuple(evidence.weights), tuple(evidence.eps)
    if len(w) != len(cp.kinds) or len(e) != len(cp.sticking):
        return False
    if not all(Fraction(v) > 0 for v in w + e):
        return False
    pivots = ldl_pivots(monotone_matrix(cp, w, e, W), check)
    return (len(pivots) == len(W) and all(p > 0 for p in pivots)
            and [_fraction(p) for p in pivots] == [Fraction(p) for p in evidence.pivots])


#: decided proofs by the exact data they depend on (W, H, kinds, sticking, mu; not c)
_PROOFS: OrderedDict = OrderedDict()
_PROOFS_KEPT = 256


def _key(cp) -> tuple:
    def exact(a):
        return tuple((int(f.p), int(f.q)) for f in map(_fmpq, np.ravel(a)))

    return (cp.kinds, cp.sticking, np.shape(cp.W), exact(cp.W), exact(cp.H), exact(cp.mu))


def uniqueness_proof(cp, deadline=None):
    """:func:`find_monotone` remembered by the data it depends on: the proof holds for
    every applied force, i.e. every c, so problems that differ only in c (the same system
    at other forces: a sweep, sampled loads) decide it once.  Only decided answers are
    kept (TimeLimitReached passes through)."""
    key = _key(cp)
    if key in _PROOFS:
        _PROOFS.move_to_end(key)
        return _PROOFS[key]
    out = find_monotone(cp, deadline)
    _PROOFS[key] = out
    while len(_PROOFS) > _PROOFS_KEPT:
        _PROOFS.popitem(last=False)
    return out
