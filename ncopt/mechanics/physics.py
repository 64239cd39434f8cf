"""The one map from a solution (x, y) of (2.3) back to physics, in any number type.

A solution of the defining mapping fixes everything physical, linearly: with the pairs
of :mod:`ncopt.mechanics.reduction`,

* normal reactions: ``N_j = y_j`` (unilateral), ``N_j = x_j - y_j`` (bilateral), and
  for an eliminated frictionless contact E the Schur complement
  ``N_E = -W_EE^-1 (W_E,rest r_rest + H_E |N_rest| + c_E)``;
* ``|N_j|``: ``y_j`` (unilateral), ``x_j + y_j`` (bilateral: one of them is 0);
* a sticking contact's friction ``F_j = lambda_j - mu_j |N_j|`` and tangential
  acceleration ``aT_j = aT+_j - aT-_j``;
* gap accelerations: ``gdd_j = x_j`` (unilateral), 0 (bilateral);
* the tangential reactions along every tangent: F_j (sticking), ``-mu_j sign(v_j) |N_j|``
  (sliding), 0 without friction;
* a load-dependent friction law (:mod:`ncopt.mechanics.friction`) replaces ``mu_j |N_j|``
  by ``F_j(|N_j|) = mu0_j |N_j| - sum_b drop_b u_b`` with ``u_b = y_b`` of the pair of
  breakpoint b: still affine in (x, y), so a sliding contact's friction is
  ``-sign(v_j) F_j(|N_j|)`` and a sticking one's ``F_j = lambda_j - F_j(|N_j|)``;
* the generalized accelerations from Newton's equations (the paper's (1.1)):
  ``C qdd = Q - h + J^T N + T^T F``.

:class:`PhysicsMap` holds these as affine maps of ``v = (x, y)`` -- rows ``L`` and
constants ``l0`` per quantity -- built once per problem and number type by
:func:`physics_map`, so the same code serves floats (the fast path), exact rationals (the
answer: a contact at rest has accelerations exactly 0) and, later, balls.  The one
non-linear term is ``|N_E|`` of an eliminated contact whose friction moves the system but
is felt by no contact row (:attr:`PhysicsMap.sign_sensitive`): its sign is decided at the
point, through the number type's ``sign``, like the modes (open: N = 0; stick: aT = 0).

References
----------
Ivanov (2003), (1.1)-(1.6), (2.2)-(2.5); Pfeiffer and Glocker (1996), ch. 5.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..lcp.arithmetic import Numbers

__all__ = ["PhysicsMap", "physics_map", "QUANTITIES"]

#: The physical quantities of a solution (those with mechanics only when the problem has
#: generalized coordinates), as :meth:`ncopt.ContactProblem.physical` returns them.
QUANTITIES = ("reactions", "gap_accelerations", "tangential_reactions", "accelerations")


@dataclass(frozen=True, eq=False)
class PhysicsMap:
    """Affine maps from ``v = (x, y)`` of (2.3) (2P entries, x first) to the physics.

    Attributes
    ----------
    numbers : Numbers
        The number type of every array (:mod:`ncopt.lcp.arithmetic`).
    P : int
        Number of complementary pairs.
    rows : dict
        Quantity name -> ``(L, l0)``, L of shape (m, 2P), l0 of shape (m,): the affine
        part of the quantity.  Names: :data:`QUANTITIES` (``tangential_reactions`` and
        ``accelerations`` only with mechanics), and ``friction`` (F of the sticking
        contacts) and ``tangential_accelerations`` (aT of the sticking contacts).
    sign_sensitive : tuple of int
        Eliminated contacts whose friction enters through ``|N_j|`` (module notes).
    abs_rows : dict
        Quantity name -> (m, len(sign_sensitive)) coefficients of those ``|N_j|``.
    kinds, contact_names, sticking
        The problem's contacts (for :meth:`modes`).
    """

    numbers: Numbers
    P: int
    rows: dict
    sign_sensitive: tuple[int, ...]
    abs_rows: dict
    kinds: tuple[str, ...]
    contact_names: tuple[str, ...]
    sticking: tuple[int, ...]

    def vector(self, x, y) -> np.ndarray:
        """``v = (x, y)`` in this map's number type."""
        return self.numbers.array(np.concatenate([np.asarray(x, dtype=object).reshape(-1),
                                                  np.asarray(y, dtype=object).reshape(-1)]))

    def affine(self, v) -> dict:
        """Every quantity's affine part at ``v`` (without the ``|N|`` of
        :attr:`sign_sensitive` contacts): name -> array."""
        nb = self.numbers
        with nb.context():
            return {name: nb.matmul(L, v[:, None])[:, 0] + l0
                    for name, (L, l0) in self.rows.items()}

    def evaluate(self, v) -> dict:
        """Every quantity at ``v`` (the sign of a sign-sensitive reaction decided by
        :meth:`Numbers.sign`): name -> array."""
        out = self.affine(v)
        if self.sign_sensitive:
            N = out["reactions"]
            absN = self.numbers.array([self.numbers.sign(N[j]) * N[j]
                                       for j in self.sign_sensitive])
            with self.numbers.context():
                for name, G in self.abs_rows.items():
                    out[name] = out[name] + self.numbers.matmul(G, absN[:, None])[:, 0]
        return out

    def modes(self, values: dict) -> dict:
        """Contact name -> ``"open"`` (unilateral, N = 0), ``"stick"`` / ``"slip"``
        (sticking contact, aT = 0 or not) or ``"sliding"``."""
        sign = self.numbers.sign
        N, aT = values["reactions"], values["tangential_accelerations"]
        out = {}
        for j, name in enumerate(self.contact_names):
            if self.kinds[j] == "unilateral" and sign(N[j]) == 0:
                out[name] = "open"
            elif j in self.sticking:
                out[name] = "stick" if sign(aT[self.sticking.index(j)]) == 0 else "slip"
            else:
                out[name] = "sliding"
        return out

    def physical(self, x, y) -> dict:
        """The physics of the solution (x, y), rounded once to floats: ``reactions``,
        ``tangential_reactions`` (None without mechanics), ``gap_accelerations``,
        ``accelerations`` (None without mechanics) and ``modes``."""
        values = self.evaluate(self.vector(x, y))
        out = {name: (self.numbers.floats(values[name]) if name in values else None)
               for name in QUANTITIES}
        out["modes"] = self.modes(values)
        return out


def physics_map(prob, numbers: Numbers) -> PhysicsMap:
    """The :class:`PhysicsMap` of a :class:`~ncopt.ContactProblem` in ``numbers``.

    Reads the problem's public structure (kinds, pair roles, eliminated and sticking
    contacts), its generalized contact space :meth:`~ncopt.ContactProblem.space` and its
    mechanics :meth:`~ncopt.ContactProblem.mechanics_in`, both in ``numbers``.
    """
    with numbers.context():
        return _physics_map(prob, numbers)


def _physics_map(prob, nb: Numbers) -> PhysicsMap:
    mm = nb.matmul
    roles = prob.pair_roles
    P, k, K = len(roles), prob.k, list(prob.sticking)
    zero_rows = nb.zeros((k, 2 * P))
    N, A = zero_rows.copy(), zero_rows.copy()   # N and |N| (non-eliminated contacts)
    gdd = zero_rows.copy()
    lam = nb.zeros((len(K), 2 * P))
    aT = nb.zeros((len(K), 2 * P))
    one = nb.eye(1)[0, 0]
    for p, (j, role) in enumerate(roles):
        if role == "normal":
            if prob.kinds[j] == "unilateral":
                N[j, P + p] = A[j, P + p] = one
                gdd[j, p] = one
            else:
                N[j, p], N[j, P + p] = one, -one
                A[j, p] = A[j, P + p] = one
        elif role == "t+":
            u = K.index(j)
            lam[u, P + p] = one
            aT[u, p], aT[u, P + p + 1] = one, -one
    W, Hx, cx = prob.space(nb)
    # the sticking contacts' mu in this number type: the exact mechanics' (as the space's
    # reduction uses them), never the float of a rational mu
    mu = nb.zeros(0) if not K else nb.array(prob.tangential["mu"]) \
        if prob.mechanics is None else prob.mechanics_in(nb)["mu"][K]
    F = lam - mu[:, None] * A[K] if K else lam
    # Phi: F_j(|N_j|) / mu0_j, what the friction columns of Hx multiply (|N| for Coulomb)
    Phi = A.copy()
    breaks = prob.breaks(nb)
    if breaks is not None:
        bp = [p for p, (_, role) in enumerate(roles) if role.startswith("break")]
        for b, j in enumerate(breaks.contacts):
            if j in K:
                F[K.index(j), P + bp[b]] += breaks.drop[0, b]
            else:
                Phi[j, P + bp[b]] -= breaks.drop[0, b] / breaks.first[0, b]
    N0 = nb.zeros(k)
    E = list(prob.eliminated)
    if E:
        rest = [j for j in range(k) if j not in E]
        cols = rest + list(range(k, k + len(K)))
        r_rest = np.concatenate([N[rest], F]) if K else N[rest]
        # N_E = -W_EE^-1 (W_E,rest r_rest + H_E |N_rest| + c_E), affine in v
        t = mm(W[np.ix_(E, cols)], r_rest) + mm(Hx[np.ix_(E, rest)], Phi[rest])
        sol = nb.solve(W[np.ix_(E, E)], np.concatenate([t, cx[E][:, None]], axis=1))
        N[E], N0[E] = -sol[:, :-1], -sol[:, -1]
    rows = {"reactions": (N, N0), "gap_accelerations": (gdd, nb.zeros(k)),
            "friction": (F, nb.zeros(len(K))), "tangential_accelerations": (aT, nb.zeros(len(K)))}
    sign_sensitive, abs_rows = (), {}
    if prob.mechanics is not None:
        m = prob.mechanics_in(nb)
        d = m["d"]  # mu_j sign(v_j) of sliding contacts, 0 at sticking ones
        # along every tangent: F (sticking), -d |N| (sliding); an eliminated contact's
        # |N| is not affine (sign_sensitive) and enters through abs_rows
        Ft = -d[:, None] * Phi
        Ft[K] = F
        sign_sensitive = tuple(j for j in E if nb.sign(d[j]) != 0)
        rows["tangential_reactions"] = (Ft, nb.zeros(k))
        # C qdd = Q - h + J^T N + T^T Ft
        JT, TT = m["J"].T, m["T"].T
        rhs = np.concatenate([mm(JT, N) + mm(TT, Ft),
                              (m["Q"] - m["h"])[:, None] + mm(JT, N0[:, None])], axis=1)
        S = list(sign_sensitive)
        if S:
            rhs = np.concatenate([rhs, TT[:, S] * -d[S][None, :]], axis=1)
        sol = nb.solve(m["C"], rhs)
        rows["accelerations"] = (sol[:, :2 * P], sol[:, 2 * P])
        if S:
            G = nb.zeros((k, len(S)))
            for i, j in enumerate(S):
                G[j, i] = -d[j]
            abs_rows = {"tangential_reactions": G, "accelerations": sol[:, 2 * P + 1:]}
    return PhysicsMap(numbers=nb, P=P, rows=rows, sign_sensitive=sign_sensitive,
                      abs_rows=abs_rows, kinds=prob.kinds, contact_names=prob.contact_names,
                      sticking=prob.sticking)

