"""The contact-space reduction on rigorous values: exact rationals or enclosing balls.

The values are those of :mod:`ncopt.lcp.balls` (exact ``fmpq``, or ``arb`` balls that
contain the true value), its generic products and solves (a ball matrix not proven
nonsingular raises :class:`~ncopt.errors.UndecidedError`).  The reduction
(:mod:`ncopt.mechanics.reduction`, the paper's (1.4), (2.5)) is that of
:func:`ncopt.mechanics.reduction.reduce_mechanics` on these values: with the
sticking contacts K (zero slip and mu > 0; *exactly* zero here, where the float path
allows a tolerance) and ``Jf = [J; T_K]``,

    W = Jf C^-1 Jf^T,   H = -Jf C^-1 T^T D,   c = Jf C^-1 (Q - h) + (Jdot qdot, Tdot_K qdot),

``D = diag(mu_j sign v_j)`` (0 for a sticking contact).  Every sign it takes (of a slip,
of a friction coefficient) is decided exactly or on its ball, or raises
UndecidedError.  :func:`evaluate_contact_space` evaluates a scene's mechanics Function
(:func:`ncopt.mechanics.rigorous.interpret`) and reduces it at rising precision.

It reduces the mechanics rather than evaluating the scene's contact-space Function:
that graph holds CasADi's symbolic ``solve`` (expanded with square roots, so never
exact for a symbolic C) and ``sign`` (undecided at zero slip), and where C is constant
(URDF scenes) CasADi already solved it in doubles when the scene was built, so its
constants are rounded and an exact evaluation of it is the exact value of a slightly
different problem.

For URDF scenes the data are Pinocchio's floats: exact from there (all fmpq).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ProblemError
from ..lcp.arithmetic import RIGOROUS
from ..lcp.balls import (
    ACCURACY,
    MAX_PREC,
    START_PREC,
    all_exact,
    as_values,
    decide_sign,
    is_exact,
    normalize,
    refine,
    working_precision,
)
from .reduction import MECHANICS_OUTPUTS, reduce_mechanics
from .rigorous import Evaluation, interpret, program

__all__ = ["ContactSpace", "reduce_contact_space", "evaluate_contact_space",
           "MECHANICS_OUTPUTS"]


@dataclass(frozen=True, eq=False)
class ContactSpace:
    """``a = W r + H |N| + c`` in exact values or enclosing balls (see the module notes).

    Attributes
    ----------
    W : (r, r) object ndarray
        Generalized Delassus matrix, r = k + len(sticking): the k normal rows (its
        block ``W[:k, :k]`` is the problem's G), then the sticking contacts' tangent rows.
    H : (r, k) object ndarray
    c : (r,) object ndarray
    D : (k,) object ndarray
        ``mu_j sign v_j`` (0 for a sticking contact).
    sticking : tuple of int
        Contacts with exactly zero slip and mu > 0.
    precision : int or None
        The working precision (bits) of the pass that gave these values.
    precisions : tuple of int
        Every precision tried (:func:`evaluate_contact_space`).
    mechanics : Evaluation or None
        The scene's mechanics at that pass (:data:`MECHANICS_OUTPUTS`; their accuracy is
        not enforced).
    """

    W: np.ndarray
    H: np.ndarray
    c: np.ndarray
    D: np.ndarray
    sticking: tuple[int, ...]
    precision: int | None = None
    precisions: tuple[int, ...] = ()
    mechanics: Evaluation | None = None

    @property
    def k(self) -> int:
        return self.H.shape[1]

    @property
    def G(self) -> np.ndarray:
        """The normal block ``W[:k, :k]``."""
        return self.W[:self.k, :self.k]

    @property
    def all_exact(self) -> bool:
        return all_exact([self.W, self.H, self.c])


def reduce_contact_space(C, h, Q, J, Jdot_qdot, T, slip, mu, Tdot_qdot=None) -> ContactSpace:
    """Contact space from the mechanics at one instant, exactly or in balls.

    Parameters
    ----------
    C : (n, n)
        Mass matrix.
    h, Q : (n,)
        Velocity terms and applied forces.
    J, T : (k, n)
        Gap Jacobian and unit friction-direction rows.
    Jdot_qdot, slip, mu : (k,)
    Tdot_qdot : (k,), optional
        Needed when a contact sticks (only its sticking rows are read).

    Entries are exact values, balls, or floats (taken exactly).  Balls are computed at
    the current working precision (:func:`ncopt.lcp.balls.working_precision`).

    Raises
    ------
    UndecidedError
        The sign of a slip, or whether a sticking contact's mu is zero, is not decided;
        C (a ball matrix) is not proven nonsingular.
    EvaluationError
        An exact C is singular.
    ProblemError
        Shapes that do not match, a negative mu, a sticking contact without Tdot_qdot.
    """
    C = as_values(C, "C", 2)
    n = C.shape[0]
    if C.shape != (n, n):
        raise ProblemError(f"C must be square, got shape {C.shape}")
    J = as_values(J, "J", 2)
    k = J.shape[0]
    T = as_values(T, "T", 2)
    for label, m in (("J", J), ("T", T)):
        if m.shape != (k, n):
            raise ProblemError(f"{label} must have shape {(k, n)}, got {m.shape}")
    vec = {}
    for label, v, size in (("h", h, n), ("Q", Q, n), ("Jdot_qdot", Jdot_qdot, k),
                           ("slip", slip, k), ("mu", mu, k)):
        vec[label] = as_values(v, label, 1)
        if vec[label].shape != (size,):
            raise ProblemError(f"{label} must have {size} entries, got {vec[label].shape}")
    from flint import fmpq

    D = np.empty(k, dtype=object)
    signs = np.zeros(k)  # of the slips, decided
    sticking = []
    for j in range(k):
        muj = vec["mu"][j]
        if is_exact(muj) and muj < 0:
            raise ProblemError(f"mu of contact {j} must be non-negative, got {muj}")
        s = signs[j] = decide_sign(vec["slip"][j], f"the slip of contact {j}")
        if s == 0 and decide_sign(muj, f"the friction coefficient of sticking contact {j}"):
            sticking.append(j)
        D[j] = fmpq(0) if s == 0 else vec["mu"][j] * s
    K = sticking
    Td = np.full(k, fmpq(0), dtype=object)  # read only on the sticking rows
    if K:
        if Tdot_qdot is None:
            raise ProblemError(f"contacts {K} stick (zero slip, mu > 0): their tangent rows "
                               "need Tdot_qdot")
        Td = as_values(Tdot_qdot, "Tdot_qdot", 1)
        if Td.shape != (k,):
            raise ProblemError(f"Tdot_qdot must have {k} entries, got {Td.shape}")
    # the one reduction (ncopt.mechanics.reduction) on these values, with the slips'
    # signs and the sticking contacts decided above
    W, H, c = reduce_mechanics(
        C[None], vec["h"][None], J[None], vec["Jdot_qdot"][None], T[None], Td[None],
        signs[None], (signs == 0)[None], vec["Q"][None], vec["mu"][None], tangents=K,
        numbers=RIGOROUS)
    return ContactSpace(W=normalize(W[0]), H=normalize(H[0]), c=normalize(c[0]),
                        D=normalize(D), sticking=tuple(K))


def evaluate_contact_space(function, inputs, *, accuracy: int = ACCURACY,
                           prec: int = START_PREC, max_prec: int = MAX_PREC,
                           stable_zeros: bool = True) -> ContactSpace:
    """A scene's contact space from its mechanics Function, exact or to ``accuracy``.

    Parameters
    ----------
    function : casadi.Function
        A mechanics Function with the outputs :data:`MECHANICS_OUTPUTS` (a scene made by
        ``Scene.from_mechanics`` or ``Scene.from_urdf``; Tdot_qdot may be absent).
    inputs
        Its inputs (for a scene: the parameter vector, floats taken exactly).
    accuracy, prec, max_prec, stable_zeros
        As for :func:`ncopt.mechanics.rigorous.evaluate`, asked of W, H and c: the mechanics and
        the reduction are computed again at each precision until the reduction's
        non-exact entries have ``accuracy`` bits.

    Raises
    ------
    UndecidedError
        A sign the reduction needs (a slip, a mu) or C's nonsingularity is not decided
        even at ``max_prec``.
    EvaluationError, ProblemError
        As for :func:`ncopt.mechanics.rigorous.interpret` and :func:`reduce_contact_space`.
    """
    prog = program(function)
    names = [o[0] for o in prog.outputs]
    if len(names) not in (12, 13):
        raise ProblemError(f"function {prog.name!r} must have the 12 or 13 outputs "
                           f"{', '.join(MECHANICS_OUTPUTS)}, got {len(names)}")

    def compute(p):
        mech = interpret(prog, inputs, prec=p)
        C, h, Q, J, Jd, T, slip, _, _, mu = mech[:10]
        with working_precision(p):
            cs = reduce_contact_space(C, h, Q, J, Jd, T, slip, mu,
                                      mech[12] if len(mech) > 12 else None)
        return (cs.W, cs.H, cs.c), (cs, mech)

    _, (cs, mech), tried = refine(compute, accuracy=accuracy, prec=prec, max_prec=max_prec,
                                  stable_zeros=stable_zeros)
    mechanics = Evaluation(names=MECHANICS_OUTPUTS[:len(mech)], values=mech,
                           precision=tried[-1], precisions=tried, accuracy=accuracy)
    return ContactSpace(W=cs.W, H=cs.H, c=cs.c, D=cs.D, sticking=cs.sticking,
                        precision=tried[-1], precisions=tried, mechanics=mechanics)
