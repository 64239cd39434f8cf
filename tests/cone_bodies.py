"""Contact space of one rigid body at rest, from Newton-Euler, for the circular-cone tests.

A rigid body of mass m, centre of mass at the origin, inverse inertia tensor Iinv (world
axes at the instant), at rest.  A contact at point p (relative to the centre of mass)
with unit normal n and tangents t1, t2 (orthonormal): the acceleration of the material
point along a unit vector e is ``e . (a + alpha x p) = e . a + alpha . (p x e)`` (no
centripetal term at rest), so its Jacobian row is ``[e, p x e]``, and a force f along e
at p is the generalised force ``[e, p x e] f``.  With Jf the rows of every normal and of
the tangents of the sticking contacts, ``C^-1 = diag(I/m, Iinv)`` and the applied
generalised force Q = (F, tau) (about the centre of mass):

    a = W r + H |N| + c,   W = Jf C^-1 Jf^T,   c = Jf C^-1 Q,

and a sliding contact j with slip direction v_j adds friction ``-mu_j |N_j| v_j``:
``H[:, j] = -mu_j Jf C^-1 [v_j, p_j x v_j]``.  Entries are Fractions (exact) when the
inputs are.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from ncopt.solvers.circular_cone import ConeProblem


def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]], dtype=object)


def _row(p, e):
    return np.concatenate([np.asarray(e, dtype=object), _cross(p, e)])


def body(m, Iinv, points, normals, *, tangents=None, sticking=(), mu=None, F=(0, 0, 0),
         tau=(0, 0, 0), sliding=None, kinds=None):
    """The ConeProblem of one rigid body (module notes).

    sliding : dict, optional
        contact -> (mu, unit slip direction v) of contacts that slide.
    """
    k = len(points)
    points = [np.asarray(p, dtype=object) for p in points]
    rows = [_row(p, n) for p, n in zip(points, normals, strict=True)]
    for j in sticking:
        rows += [_row(points[j], t) for t in tangents[j]]
    Jf = np.array(rows, dtype=object)
    Cinv = np.zeros((6, 6), dtype=object)
    for i in range(3):
        Cinv[i, i] = Fraction(1) / Fraction(m) if not isinstance(m, float) else 1.0 / m
    Cinv[3:, 3:] = np.asarray(Iinv, dtype=object)
    JC = Jf @ Cinv
    W = JC @ Jf.T
    Q = np.concatenate([np.asarray(F, dtype=object), np.asarray(tau, dtype=object)])
    c = JC @ Q
    H = np.zeros((len(rows), k), dtype=object)
    for j, (mu_j, v) in (sliding or {}).items():
        H[:, j] = -mu_j * (JC @ _row(points[j], v))
    return ConeProblem(W, H, c, kinds=kinds or ("unilateral",) * k, sticking=tuple(sticking),
                       mu=tuple(mu or ()))


def box_inverse_inertia(m, a, b, h):
    """Iinv of a uniform box of half-sizes a, b, h:
    I = m diag(b^2 + h^2, a^2 + h^2, a^2 + b^2) / 3."""
    m = Fraction(m)
    return np.diag([3 / (m * (b * b + h * h)), 3 / (m * (a * a + h * h)),
                    3 / (m * (a * a + b * b))]).astype(object)


X, Y, Z = ((1, 0, 0), (0, 1, 0), (0, 0, 1))


def as_float(x) -> float:
    """A value of a cone answer (an exact fmpq or an Arb ball: its midpoint) as a float."""
    return float(x.mid()) if hasattr(x, "mid") else float(x)


def as_fraction(x):
    """An exact value (fmpq, or a tuple of them) as Fractions, to compare with closed
    forms; a ball fails (it is not exact)."""
    if isinstance(x, tuple):
        return tuple(as_fraction(v) for v in x)
    assert not hasattr(x, "mid"), f"{x} is a ball, not exact"
    return Fraction(int(x.p), int(x.q))
