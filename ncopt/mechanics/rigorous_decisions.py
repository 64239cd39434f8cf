"""Decisions confirmed on Arb enclosures of a mechanism (issue 19, ``"enclosed"`` data).

When a scene's expression graph is not rational (sin, cos, sqrt), the exact data of its
problem are enclosures (:mod:`ncopt.mechanics.rigorous_scene`); ncopt's exact methods
run on their midpoints, a mechanism within ``2**-128`` of the true one.  The signs that
make an answer confident are confirmed here on the balls themselves, at 128, 256, 512
and 1024 bits, so that a verdict is a proof for the parameters given or is reported
undecided, naming the minor.

Principal minors.  With ``A* = A1^-1 A2`` (the paper's (3.2)) and I a set of pairs, the
matrix ``A1^-1 [A1 with the columns I replaced by those of A2]`` is the identity
outside I and A*'s columns on I, so

    det A*[I, I] = det A1(I <- A2) / det A1 = (-1)^|I| det Bs(I) / det A1,

``Bs(I)`` the complementary basis with the pairs I swapped (columns of -A2 on I, of A1
elsewhere: :meth:`ncopt.DefiningMapping.pivoted_lcp`).  Proposition 1 (P-matrix) needs
every such sign positive: ``2^k - 1`` ball determinants, done for ``k <=``
:data:`MAX_CONFIRM_K`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ..errors import UndecidedError

__all__ = ["Confirmation", "confirm_p", "minor_signs", "pattern_count", "PRECISIONS",
           "MAX_CONFIRM_K"]

#: The precisions (bits) at which a sign is tried, in order.
PRECISIONS = (128, 256, 512, 1024)
#: Largest number of pairs whose 2^k - 1 principal minors are confirmed on balls.
MAX_CONFIRM_K = 12


@dataclass(frozen=True, kw_only=True)
class Confirmation:
    """A verdict confirmed (or not) on the enclosures.

    Attributes
    ----------
    decided : bool
        The signs needed were all decided on the balls.
    is_p : bool or None
        The verdict proven for the mechanism (None: undecided).
    index_set : tuple of int or None
        A non-positive minor's pairs (``is_p`` False), or the undecided one.
    reason : str
    precision : int
        The highest precision used (bits).
    """

    decided: bool
    is_p: bool | None
    index_set: tuple[int, ...] | None
    reason: str
    precision: int


def minor_signs(problem, index_sets, prec: int) -> dict:
    """``{I: sign of det A*[I, I]}`` on the balls at ``prec`` bits (UndecidedError if a
    ball contains zero; the empty set's entry is the sign of det A1)."""
    nb = problem.balls(prec)
    A1, A2, _ = problem.mapping().data(nb)
    k = A1.shape[0]
    with nb.context():
        s1 = nb.sign(nb.determinant(A1))
        out = {(): s1}
        if s1 == 0:
            return out
        for I in index_sets:
            swap = np.zeros(k, dtype=bool)
            swap[list(I)] = True
            det = nb.determinant(np.where(swap[None, :], -A2, A1))
            out[tuple(I)] = (-1) ** len(I) * nb.sign(det) * s1
    return out


def confirm_p(problem, is_p: bool | None, index_set=None) -> Confirmation:
    """Confirm a P-matrix verdict of ``problem``'s mapping on Arb enclosures.

    Parameters
    ----------
    problem : ContactProblem
        With ``exactness == "enclosed"`` (any problem works: balls of exact data).
    is_p : bool or None
        The verdict found on the midpoints.
    index_set : tuple of int, optional
        For ``is_p`` False: the pairs of the non-positive minor found (empty: A1 singular).

    Returns
    -------
    Confirmation
        ``decided`` False when some sign needed stays undecided at 1024 bits (a minor
        that vanishes at the midpoint and so, almost surely, for the mechanism: balls
        cannot prove a zero), or k is above :data:`MAX_CONFIRM_K`.
    """
    k = problem.mapping().k
    names = problem.pair_names
    if is_p is None:
        return Confirmation(decided=False, is_p=None, index_set=None, precision=0,
                            reason="nothing to confirm")
    if is_p or index_set is None:
        if k > MAX_CONFIRM_K:
            return Confirmation(decided=False, is_p=None, index_set=None, precision=0,
                                reason=f"{2 ** k - 1} principal minors are too many to confirm "
                                       f"on balls (k = {k} > {MAX_CONFIRM_K})")
        sets = [I for r in range(1, k + 1) for I in itertools.combinations(range(k), r)]
    else:
        sets = [tuple(index_set or ())]
    undecided = None
    for prec in PRECISIONS:
        try:
            signs = minor_signs(problem, [I for I in sets if I], prec)
        except UndecidedError as exc:
            undecided = exc
            continue
        if signs[()] == 0:
            return Confirmation(decided=True, is_p=False, index_set=(), precision=prec,
                                reason="A1 is exactly singular")
        bad = [I for I in sets if I and signs[I] <= 0]
        if bad:
            return Confirmation(decided=True, is_p=False, index_set=bad[0], precision=prec,
                                reason=f"the principal minor on {_names(names, bad[0])} is "
                                       f"negative for the mechanism (balls at {prec} bits)")
        if not is_p:
            break  # a zero minor (or a singular A1) at the midpoint: balls cannot prove it
        return Confirmation(decided=True, is_p=True, index_set=None, precision=prec,
                            reason=f"every principal minor is positive for the mechanism "
                                   f"(balls at {prec} bits)")
    which = sets[0] if len(sets) == 1 else None
    if undecided is None and not is_p and which is None:
        which = None  # every minor decided positive: the midpoint's verdict is not confirmed
    what = ("det A1" if which == () else
            f"the principal minor on {_names(names, which)}" if which else
            "a principal minor")
    detail = f" ({undecided})" if undecided is not None else ""
    return Confirmation(decided=False, is_p=None, index_set=which, precision=PRECISIONS[-1],
                        reason=f"{what} is not decided on enclosures of the mechanism at "
                               f"{PRECISIONS[-1]} bits: its value is 0 at the midpoint or "
                               f"within the balls' radius of it{detail}")


def pattern_count(problem) -> tuple[int | None, str, int]:
    """The number of solutions of ``problem``'s mapping (2.3), proven on the enclosures
    when every complementary basis is nondegenerate.

    Each swap set S gives the basis ``Bs(S)`` (columns of A1, of -A2 on S) and its
    basic solution ``u = Bs(S)^-1 B`` (x off S and y on S, the others 0): a solution
    iff ``u >= 0``.  On balls a basis is proven nonsingular and each ``u_i`` proven
    positive, negative or exactly 0; then the solutions are exactly the bases with
    ``u >= 0``, one point per positive support (the support's columns belong to a
    nonsingular basis, so the point is the one representation of B on them; a
    degenerate point reached from several bases counts once).  A component that stays a
    ball about 0 at 1024 bits (a load within rounding of a boundary) or a basis not
    proven nonsingular leaves the count undecided -- except a basis that is exactly
    singular at the midpoints: an identity of the graph (``sin t cos t - cos t sin t``)
    that balls cannot prove; it is taken as singular and the reason says so.

    Returns
    -------
    count, reason, precision
        ``count`` None when undecided (``reason`` names the pattern and the pair).
    """
    from ..lcp.arithmetic import EXACT

    mapping = problem.mapping()
    k = mapping.k
    names = problem.pair_names
    if k > MAX_CONFIRM_K:
        return None, f"2^{k} complementary bases are too many to confirm on balls", 0
    E1, E2, _ = mapping.data(EXACT)  # the midpoints' exact data: cancellations show as 0
    last = ""
    for prec in PRECISIONS:
        nb = problem.balls(prec)
        A1, A2, B = mapping.data(nb)
        points, why, cancelled = set(), None, 0
        with nb.context():
            for r in range(k + 1):
                for S in itertools.combinations(range(k), r):
                    swap = np.zeros(k, dtype=bool)
                    swap[list(S)] = True
                    basis = np.where(swap[None, :], -A2, A1)
                    try:
                        u = nb.solve(basis, B.reshape(-1, 1)).ravel()
                    except (ZeroDivisionError, ValueError, UndecidedError):
                        if EXACT.determinant(np.where(swap[None, :], -E2, E1)) == 0:
                            cancelled += 1  # singular at the midpoints: an exact identity
                            continue
                        why = f"the basis with pairs {_names(names, S) or 'none'} swapped"
                        break
                    try:
                        signs = [nb.sign(v) for v in u]
                    except UndecidedError:
                        if any(v < 0 for v in u):
                            continue
                        why = (f"a component of the basic solution with pairs "
                               f"{_names(names, S) or 'none'} swapped (0 or within rounding)")
                        break
                    if any(sg < 0 for sg in signs):
                        continue
                    # a solution is known by its positive support: the support's columns
                    # are a subset of a basis proven nonsingular, so B has one
                    # representation on them (a degenerate point, reached from several
                    # bases, counts once); a zero component is an exact zero here
                    points.add(frozenset((i, bool(swap[i])) for i in range(k)
                                         if signs[i] > 0))
                if why is not None:
                    break
        if why is None:
            note = (f"; {cancelled} bases singular at the midpoints (an identity of the graph "
                    "such as sin^2 + cos^2 = 1, which balls cannot prove) are taken as "
                    "singular" if cancelled else "")
            return (len(points), f"every complementary basis decided on balls at {prec} bits"
                    f"{note}", prec)
        last = why
    return None, (f"{last} is not decided on enclosures of the mechanism at "
                  f"{PRECISIONS[-1]} bits"), PRECISIONS[-1]


def _names(names, index_set) -> str:
    return ", ".join(names[i] for i in index_set) if names else str(index_set)
