"""Relative, scale-free residuals of a contact problem's solutions, and redundancy.

A residual compares each group of equations with the size of its terms, one kind (one
unit) at a time, and each member of a complementary pair with the scale of its kind
(:func:`ncopt.lcp.data.equation_residual`, :func:`ncopt.lcp.data.complementarity_residual`):
accelerations with ``A``, the largest sum of term magnitudes of an acceleration
equation (the contact-space rows, the kinematics), forces with ``F``, that of Newton's
equations and the largest reaction.  So masses and forces scaled by any factor give the
same residual, and the correctly rounded exact solution a few ulps.  Per group rather
than per row: the accelerations are computed apart (Newton's equations solved in
floats), and in a row whose exact terms vanish their rounding noise is not an error.

References
----------
W. Oettli, W. Prager, "Compatibility of approximate solution of linear equations with
given error bounds", Numer. Math. 6 (1964) (backward errors relative to the terms).
"""

from __future__ import annotations

import numpy as np

from ..errors import SceneError
from ..lcp.data import complementarity_residual, equation_residual

__all__ = ["contact_residual", "check_redundancy"]


def contact_residual(prob, reactions, gap_accelerations, accelerations=None,
                     tangential_reactions=None) -> float:
    """:meth:`ncopt.ContactProblem.residual` (see the module notes), in floats; where a
    product leaves the float range, in numpy's long double (wider exponents)."""
    with np.errstate(all="ignore"):
        r = _residual(prob, np.float64, reactions, gap_accelerations, accelerations,
                      tangential_reactions)
        if not np.isfinite(r):
            r = _residual(prob, np.longdouble, reactions, gap_accelerations, accelerations,
                          tangential_reactions)
    return float(r)


def _residual(prob, dtype, reactions, gap_accelerations, accelerations,
              tangential_reactions) -> float:
    """The residual computed in ``dtype`` (module notes)."""

    def arr(v):
        return np.asarray(v, dtype=float).astype(dtype)

    def top(v):
        return np.max(v, initial=0.0)

    N, gdd = arr(reactions), arr(gap_accelerations)
    K, k = list(prob.sticking), prob.k
    W, Hx, cx = (arr(v) for v in prob.space())
    FK = arr(tangential_reactions)[K] if K else np.zeros(0, dtype=dtype)
    r = np.concatenate([N, FK])
    # what the friction columns of Hx multiply: |N|, or F(|N|) / mu0 under a friction law
    # with breakpoints (mechanics/friction.py); the friction bound of a sticking contact
    phi = np.abs(N)
    for j, law in enumerate(prob.laws or ()):
        if law is not None:
            phi[j] = law.force(phi[j]) / law.slope[0]
    a = W @ r + Hx @ phi + cx
    A = top(np.abs(W) @ np.abs(r) + np.abs(Hx) @ phi + np.abs(cx))
    A = max(A, top(np.abs(gdd)))
    acc_err = [np.abs(gdd - a[:k])]
    F = top(np.abs(r))
    force_err = []
    if prob.mechanics is not None and accelerations is not None:
        m = {key: arr(v) for key, v in prob.mechanics.items()}
        qdd = arr(accelerations)
        Ft = arr(tangential_reactions) if tangential_reactions is not None \
            else -np.diag(m["D"]) * phi
        force_err.append(np.abs(m["C"] @ qdd - m["Q"] + m["h"] - m["J"].T @ N
                                - m["T"].T @ Ft))
        F = max(F, top(np.abs(m["C"]) @ np.abs(qdd) + np.abs(m["Q"]) + np.abs(m["h"])
                       + np.abs(m["J"].T) @ np.abs(N) + np.abs(m["T"].T) @ np.abs(Ft)))
        acc_err.append(np.abs(m["J"] @ qdd + m["Jdot_qdot"] - gdd))
        A = max(A, top(np.abs(m["J"]) @ np.abs(qdd) + np.abs(m["Jdot_qdot"])))
    bil = np.array([kd == "bilateral" for kd in prob.kinds], dtype=bool)
    acc_err.append(np.abs(gdd[bil]))
    normal = (N[~bil], gdd[~bil])  # (force, acceleration)
    friction = (np.zeros(0), np.zeros(0))  # (acceleration, force)
    if K:
        aT = a[k:]
        bound = arr(prob.tangential["mu"]) * phi[K]
        F = max(F, top(bound + np.abs(FK)))
        friction = (np.concatenate([np.maximum(aT, 0), np.maximum(-aT, 0)]),
                    np.concatenate([bound + FK, bound - FK]))

    def flat(parts):
        return np.concatenate([np.asarray(p, dtype=float).reshape(-1) for p in parts])

    A, F = float(A), float(F)
    return max(equation_residual(flat(acc_err), A),
               equation_residual(flat(force_err + [np.zeros(0)]), F),
               complementarity_residual(flat(normal[:1]), flat(normal[1:]), F, A),
               complementarity_residual(flat(friction[:1]), flat(friction[1:]), A, F))


def check_redundancy(G: np.ndarray, names: tuple[str, ...], mechanics) -> None:
    """Redundant contacts make J (and G) rank-deficient: their reactions are undetermined.

    Decided for the exact data: the float SVD clears a well-conditioned J at once; a rank
    it cannot tell is computed in rational arithmetic (contacts that are merely nearly
    redundant are not refused here; :meth:`ContactProblem._reduction` decides them).
    """
    A = mechanics["J"] if mechanics is not None else G
    s = np.linalg.svd(A, compute_uv=False)
    tol = 1e3 * max(A.shape) * np.finfo(float).eps * (s[0] if s.size else 0.0)
    if int(np.sum(s > tol)) == len(names):
        return
    from ..lcp.exact import fmpq_matrix, null_vector

    rank = fmpq_matrix(A).rank()
    if rank == len(names):
        return
    # y with y^T A = 0: the contacts that combine to nothing (A A^T y = 0 exactly)
    AAt = fmpq_matrix(A) * fmpq_matrix(A).transpose()
    y = null_vector([[AAt[i, j] for j in range(len(names))] for i in range(len(names))])
    involved = [names[j] for j in range(len(names)) if y[j] != 0]
    what = "contact Jacobian J" if mechanics is not None else "matrix G"
    raise SceneError(f"contacts {', '.join(map(repr, involved))} are redundant: the {what} "
                     f"has rank {rank} < {len(names)}, so their reactions are not determined")
