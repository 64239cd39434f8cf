"""Lagrange's equations at an instant -> contact space -> the defining mapping (2.3).

One implementation, vectorised over a batch of points: :class:`ncopt.ContactProblem`
calls it with a batch of one, parameter sweeps with thousands of points.

Contact space
-------------
With generalized coordinates q (n), mass matrix C, velocity terms h, applied forces Q,
contact Jacobian J = dg/dq (k x n), unit tangent rows T (row j is ``t_j^T dp_j/dq``),
slip speeds v_j and friction coefficients mu_j, Lagrange's equations (the paper's (1.1),
(1.4)) read

    C qdd + h = Q + J^T N + T^T F,

with F_j = -mu_j sign(v_j) |N_j| at a sliding contact (v_j != 0) and F_j an unknown of
the friction cone |F_j| <= mu_j |N_j| at a sticking contact (v_j = 0, mu_j > 0; planar).
Stacking the normal rows and the tangent rows of the sticking contacts K,
``Jf = [J; T_K]``, eliminating qdd gives the generalized contact-space form

    a = W r + H |N| + c,   a = (gdd, aT_K),   r = (N, F_K),
    W = Jf C^-1 Jf^T,   H = -Jf C^-1 T^T diag(mu_j sign v_j),
    c = Jf C^-1 (Q - h) + (Jdot qdot, Tdot_K qdot).

Its normal block is the paper's ``gdd = G N + H |N| + c`` (for the Painleve-Klein rod,
(2.5)); W is the Delassus matrix.

The defining mapping
--------------------
Complementary pairs (x, y), x, y >= 0, x.y = 0 (the paper's (1.5), (1.6), (2.2)):

* unilateral contact: x = gdd, y = N;
* bilateral contact: gdd = 0, N = x - y, |N| = x + y;
* sticking contact, two more pairs (Pfeiffer and Glocker's planar formulation):
  ``(x, y) = (aT+, lambda)`` with ``lambda = mu |N| + F``, ``aT+ = aT + aT-``, and
  ``(x, y) = (kappa, aT-)`` with ``kappa = 2 mu |N| - lambda`` -- stick (aT = 0,
  |F| <= mu |N|), slip forwards (aT > 0, F = -mu |N|) or backwards (aT < 0, F = mu |N|);
* a frictionless bilateral contact is a linear equation: eliminated (a Schur
  complement), not carried.

Writing every row as ``A1 x - A2 y = B`` gives (2.3).  Sliding contacts keep the
paper's formulation exactly; a problem pays two pairs per sticking contact only.

Number types
------------
The same code runs in floats (numpy, batched: sweeps evaluate thousands of points at
once) and exactly (``numbers=EXACT``, :mod:`ncopt.lcp.arithmetic`: a batch of one, the
mechanics taken at their exact values), so the exact mapping of a
:class:`~ncopt.ContactProblem` is the same construction as its float view, without
rounding.  The only decision -- which bilateral contacts feel no friction and are
eliminated -- goes through the number type's zero test.

Nearly redundant contacts
-------------------------
Contacts whose Jacobian rows are nearly dependent (the Painleve-Klein rod at
phi = pi/2 - 1e-12) have a Delassus matrix whose float value has lost its smallest
eigenvalue: ``[[1 + e, -1 + e], [-1 + e, 1 + e]]`` with e = 4e-24 is ``[[1, -1], [-1, 1]]``
in floats.  A scaled smallest eigenvalue at most :data:`FAITHFUL` sends the problem to
:func:`exact_mapping_group`: the contact space reduced exactly from the mechanics, the
frictionless bilateral contacts eliminated exactly and (2.3) assembled exactly
(:func:`defining_mappings` with ``numbers=EXACT``), rounded once, and refused (naming
the contacts) when the rounding changes a sign the methods decide.

References
----------
Ivanov (2003), (1.1)-(1.6), (2.2)-(2.5); F. Pfeiffer, C. Glocker, *Multibody Dynamics
with Unilateral Contacts* (Wiley, 1996), ch. 5 (the planar friction pairs).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..lcp.arithmetic import EXACT, FLOAT, Numbers
from .friction import Breaks, with_breaks

__all__ = ["reduce_mechanics", "defining_mappings", "MappingGroup", "hadamard_ratio",
           "pair_layout", "MECHANICS_OUTPUTS", "scaled_min_eigenvalue",
           "frictionless_bilateral", "exact_mapping_group", "mapping_group", "FAITHFUL", "RESOLVED"]

#: The mechanics at an instant, in the order a scene's CasADi function returns them
#: (:meth:`ncopt.Scene.mechanics_function`; ``Tdot_qdot`` may be absent): what this
#: reduction reads.
MECHANICS_OUTPUTS = ("C", "h", "Q", "J", "Jdot_qdot", "T", "slip", "gap", "gap_rate", "mu",
                     "q", "qdot", "Tdot_qdot")

#: A Delassus matrix W = Jf C^-1 Jf^T computed in floats fixes its smallest eigenvalue
#: only while the scaled one, ``lambda_min(D^-1/2 W D^-1/2)`` (D = diag W), is well above
#: the rounding of the product (a few ulps): at or below this, the contacts are nearly
#: redundant and the contact space is recomputed in exact arithmetic from the mechanics.
FAITHFUL = 1e-8
#: An exactly computed mapping rounded once to floats (half an ulp per entry) keeps the
#: sign of every determinant whose Hadamard ratio is above this; below, the exact and the
#: rounded determinant are compared (:func:`exact_mapping_group`).
RESOLVED = 1e-12


def hadamard_ratio(A: np.ndarray) -> np.ndarray:
    """|det A| / prod of column norms, batched (1 for orthogonal columns, 0 for singular)."""
    norms = np.sqrt((A * A).sum(axis=1)).prod(axis=-1)
    if A.shape[1] == 2:
        det = np.abs(A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0])
    else:
        det = np.abs(np.linalg.det(A))
    return np.divide(det, norms, out=np.zeros_like(det), where=norms > 0)


def scaled_min_eigenvalue(W: np.ndarray) -> np.ndarray:
    """``lambda_min(D^-1/2 W D^-1/2)`` with ``D = diag(W)``, batched over (N, r, r).

    Invariant under a positive diagonal scaling of the contacts (units, masses): 1 for
    uncoupled contacts, 0 for redundant ones (a zero diagonal, or data that are not
    finite, count as 0); 1 for r = 0.
    """
    W = np.asarray(W, dtype=float)
    N, r = W.shape[0], W.shape[-1]
    if r == 0:
        return np.ones(N)
    if r <= 2:  # closed forms: 1, and 1 - |rho| for [[1, rho], [rho, 1]] (sweeps: fast)
        with np.errstate(all="ignore"):
            d = np.diagonal(W, axis1=1, axis2=2)
            ok = np.isfinite(W).all(axis=(1, 2)) & (d > 0).all(axis=1)
            if r == 1:
                return np.where(ok, 1.0, 0.0)
            rho = 0.5 * (W[:, 0, 1] + W[:, 1, 0]) / np.sqrt(d[:, 0] * d[:, 1])
            return np.where(ok & np.isfinite(rho), 1.0 - np.abs(rho), 0.0)
    d = np.sqrt(np.abs(np.diagonal(W, axis1=1, axis2=2)))
    ok = np.isfinite(W).all(axis=(1, 2)) & (d > 0).all(axis=1)
    dd = np.where(ok[:, None], d, 1.0)
    with np.errstate(all="ignore"):
        S = W / dd[:, :, None] / dd[:, None, :]
    S = np.where((ok & np.isfinite(S).all(axis=(1, 2)))[:, None, None], S, 0.0)
    out = np.linalg.eigvalsh(0.5 * (S + np.swapaxes(S, 1, 2)))[:, 0]
    return np.where(ok, out, 0.0)


def reduce_mechanics(C, h, J, Jdqd, T, Tdqd, slip, stuck, Q, mu, *, tangents=(), at=None,
                     numbers: Numbers = FLOAT):
    """Contact space (W, H, c) at N points from the mechanics at m base points.

    Parameters
    ----------
    C : (m, n, n)
    h : (m, n)
    J : (m, k, n)
    T : (m, k', n)
        Friction rows: the first k are the contacts'; rows beyond (k' > k) serve only as
        carried ``tangents``.
    Jdqd, Tdqd, slip : (m, k)
        ``Jdot qdot``, ``Tdot qdot`` (tangential velocity terms; only the rows in
        ``tangents`` are read) and slip speeds.
    stuck : (m, k) bool
        Zero slip: no sliding friction (a sticking contact when mu > 0).
    Q : (N, n)
        Applied forces at every point.
    mu : (N, k)
        Friction coefficients at every point.
    tangents : sequence of int
        Contacts whose tangent rows are carried (the sticking ones); the rows of
        W, H, c are the k normal rows, then these.
    at : (N,) int, optional
        The base point of each point (default: point i uses base i).  The expensive
        part (``C^-1 Jf^T``) is computed once per base point.
    numbers : Numbers, optional
        The number type of C, h, J, Jdqd, T, Tdqd, Q and mu (default floats); slip and
        stuck are floats and booleans in every type (the sign of a slip is a state).

    Returns
    -------
    W : (N, r, r), H : (N, r, k), c : (N, r)
        With r = k + len(tangents) (see the module notes).
    """
    C = numbers.array(C)
    m, k = C.shape[0], J.shape[1]
    tangents = list(tangents)
    Jf = np.concatenate([J, T[:, tangents]], axis=1) if tangents else J
    JfT = np.swapaxes(Jf, 1, 2)
    # C is symmetric, so every product is one of Jf C^-1 = (C^-1 Jf^T)^T: W = Jf C^-1 Jf^T,
    # E = -Jf C^-1 T^T = -(T C^-1 Jf^T)^T, Jf C^-1 h and Jf C^-1 Q -- one solve, r columns.
    # T may carry rows beyond the k friction rows (only carried as tangents: the
    # tangent planes of 3D contacts at rest, mechanics/cone_contacts.py)
    lefts = [Jf, T[:, :k], h[:, None, :]]
    if m == 1:  # one base point (a single problem, or a sweep over loads and friction)
        W, TX, hX, QX = numbers.solve_products(C, JfT, lefts + [Q[None]])
    else:
        CinvJf = numbers.solve(C, JfT)
        W, TX, hX = (numbers.matmul(L, CinvJf) for L in lefts)
    Wt = np.swapaxes(W, 1, 2)
    if not (numbers.exact and np.array_equal(W, Wt)):  # (exactly symmetric: kept as is)
        W = (W + Wt) / 2
    E = -np.swapaxes(TX, 1, 2)
    bias = np.concatenate([Jdqd, Tdqd[:, tangents]], axis=1) if tangents else Jdqd
    base = bias - hX[:, 0]
    if at is None:
        at = np.arange(m)
    if m == 1:
        d = mu * numbers.array(np.where(stuck[0], 0.0, np.sign(slip[0])))
        H = E[0][None] * d[:, None, :]
        return np.broadcast_to(W, (len(at),) + W.shape[1:]), H, QX[0] + base[0]
    d = mu * numbers.array(np.where(stuck[at], 0.0, np.sign(slip[at])))
    H = E[at] * d[:, None, :]
    # c = Jf C^-1 (Q - h) + bias; Jf C^-1 = (C^-1 Jf^T)^T since C is symmetric
    c = _matvec(numbers, np.swapaxes(CinvJf[at], 1, 2), Q) + base[at]
    return W[at], H, c


def _matvec(numbers: Numbers, A, x):
    """``A x`` batched (floats: the einsum the batched sweeps were tuned with)."""
    if numbers is FLOAT:
        return np.einsum("mrn,mn->mr", A, x)
    return numbers.matmul(A, x[:, :, None])[:, :, 0]


def pair_layout(kinds, eliminated, sticking, breaks=()):
    """The complementary pairs of a problem: ``(pair_contacts, roles)``.

    ``roles[p]`` is ``(contact, "normal" | "t+" | "t-" | "break i")``: the normal pair of
    every contact that is not eliminated (in contact order), then two friction pairs per
    sticking contact, then one pair per breakpoint of a load-dependent friction law
    (``breaks``: the contact of each breakpoint, in order; i counts from 1 per contact).
    """
    R = [j for j in range(len(kinds)) if j not in set(eliminated)]
    roles = [(j, "normal") for j in R]
    for j in sticking:
        roles += [(j, "t+"), (j, "t-")]
    seen: dict = {}
    for j in breaks:
        seen[j] = seen.get(j, 0) + 1
        roles.append((j, f"break {seen[j]}"))
    return tuple(R), tuple(roles)


@dataclass(frozen=True)
class MappingGroup:
    """Points of a batch that share one structure, and their mappings (2.3).

    ``A1, A2`` have shape (n, P, P) and ``B`` (n, P), P = number of pairs;
    ``doubtful`` marks points whose eliminated block was too ill-conditioned to trust
    (only when a guard was asked for; those points carry identity in its place).
    """

    points: np.ndarray
    eliminated: tuple[int, ...]
    pair_contacts: tuple[int, ...]
    roles: tuple[tuple[int, str], ...]
    A1: np.ndarray
    A2: np.ndarray
    B: np.ndarray
    doubtful: np.ndarray


def defining_mappings(kinds, W, H, c, sticking=(), mu_sticking=None, *, guard=None,
                      numbers: Numbers = FLOAT, eliminated=None, breaks: Breaks | None = None):
    """The defining mapping (2.3) at every point, grouped by which contacts are eliminated.

    Parameters
    ----------
    kinds : sequence of {"unilateral", "bilateral"}
        The k contacts.
    W : (N, r, r), H : (N, r, k), c : (N, r)
        Generalized contact space (:func:`reduce_mechanics`): k normal rows, then one
        tangent row per sticking contact.
    sticking : sequence of int
        The sticking contacts (r = k + len(sticking)).
    mu_sticking : (N, s), optional
        Their friction coefficients.
    guard : float, optional
        Eliminated blocks whose Hadamard ratio is at most this are marked doubtful
        and replaced by the identity (for batched float work); None solves them as
        they are.
    numbers : Numbers, optional
        The number type of W, H, c and mu_sticking (default floats).
    eliminated : sequence of int, optional
        The contacts to eliminate at every point, decided by the caller (a problem's
        float view follows the structure its exact data decide); default: decided per
        point, as below.
    breaks : Breaks, optional
        Breakpoints of load-dependent friction laws: one more pair each (never of an
        eliminated contact).

    Yields
    ------
    MappingGroup
        One per set of eliminated contacts: a bilateral contact whose friction
        column of H vanishes (frictionless, or friction that no row feels) and that
        is not sticking is eliminated by a Schur complement.
    """
    k = len(kinds)
    K = list(sticking)
    s = len(K)
    if eliminated is not None:
        forced = np.zeros(k, dtype=bool)
        forced[list(eliminated)] = True
        eliminated = np.broadcast_to(forced, H.shape[::2]).copy()
    else:
        eliminated = frictionless_bilateral(kinds, H, K, numbers)
    code = eliminated.astype(np.int64) @ (np.int64(1) << np.arange(k, dtype=np.int64))
    if mu_sticking is None:
        mu_sticking = numbers.zeros((W.shape[0], s))
    codes = np.unique(code)
    for pattern_code in codes:
        pts = np.flatnonzero(code == pattern_code) if len(codes) > 1 else np.arange(len(code))
        E = [int(j) for j in np.flatnonzero(eliminated[pts[0]])]
        whole = len(pts) == len(code)
        Wg, Hg, cg = (W, H, c) if whole else (W[pts], H[pts], c[pts])
        doubtful = np.zeros(len(pts), dtype=bool)
        R = [j for j in range(k) if j not in E]
        rows = R + list(range(k, k + s))  # unknowns and rows that stay: N_R, F_K
        if E:
            GEE = Wg[:, E][:, :, E]
            if guard is not None:
                doubtful |= hadamard_ratio(GEE) <= guard
                GEE = np.where(doubtful[:, None, None], np.eye(len(E)), GEE)
            GRE = Wg[:, rows][:, :, E]
            rhs = np.concatenate([Wg[:, E][:, :, rows], Hg[:, E][:, :, R],
                                  cg[:, E][:, :, None]], axis=2)
            S = numbers.solve(GEE, rhs)
            nr, nR = len(rows), len(R)
            Wr = Wg[:, rows][:, :, rows] - numbers.matmul(GRE, S[:, :, :nr])
            Hr = Hg[:, rows][:, :, R] - numbers.matmul(GRE, S[:, :, nr:nr + nR])
            cr = cg[:, rows] - numbers.matmul(GRE, S[:, :, nr + nR:])[:, :, 0]
        else:
            Wr, Hr, cr = Wg, Hg, cg  # nothing eliminated: rows are all of them, in order
        yield mapping_group(kinds, E, K, Wr, Hr, cr, mu_sticking[pts], pts, doubtful,
                            numbers, None if breaks is None else breaks.at(pts))


def frictionless_bilateral(kinds, H, sticking, numbers: Numbers = FLOAT) -> np.ndarray:
    """(N, k) booleans: the contacts :func:`defining_mappings` eliminates at each point,
    bilateral, not sticking, and with a column of H that vanishes (no row feels their
    friction), decided by the number type's zero test."""
    k = len(kinds)
    bil = np.array([kd == "bilateral" for kd in kinds], dtype=bool).reshape(k)
    eliminated = np.broadcast_to(bil & ~np.isin(np.arange(k), list(sticking)),
                                 H.shape[::2]).copy()
    for i in range(H.shape[1]):  # a column of H that vanishes (faster than any(axis=1))
        eliminated &= numbers.is_zero(H[:, i, :])
    return eliminated


def mapping_group(kinds, E, K, Wr, Hr, cr, muK, pts, doubtful,
                  numbers: Numbers = FLOAT, breaks: Breaks | None = None) -> MappingGroup:
    """The :class:`MappingGroup` of points whose contacts E are eliminated, from their
    reduced contact space ``(Wr, Hr, cr)`` (rows and unknowns: the contacts not in E,
    then the tangent rows of the sticking contacts K)."""
    k = len(kinds)
    R = [j for j in range(k) if j not in E]
    pair_contacts, roles = pair_layout(kinds, E, K, () if breaks is None else breaks.contacts)
    if not roles:
        z = numbers.zeros((len(pts), 0, 0))
        return MappingGroup(pts, tuple(E), (), (), z, z, numbers.zeros((len(pts), 0)),
                            doubtful)
    A1, A2, B = _assemble(kinds, R, K, Wr, Hr, cr, muK, numbers)
    if breaks is not None and breaks.contacts:
        A1, A2, B = with_breaks(kinds, R, K, Wr, Hr, A1, A2, B, breaks, numbers)
    return MappingGroup(pts, tuple(E), pair_contacts, roles, A1, A2, B, doubtful)


def _assemble(kinds, R, K, Wr, Hr, cr, muK, numbers):
    """Rows ``A1 x - A2 y = B`` of (2.3) from the reduced contact space (module notes).

    With N = x - y, |N| = x + y for a bilateral pair and N = |N| = y for a unilateral
    one, the acceleration rows ``W N + H |N| + c`` have the coefficients ``W + H`` on x
    (bilateral) and ``W + H`` (unilateral) or ``H - W`` (bilateral) on y.  Generic in the
    number type: float arrays, or object arrays of fmpq (integer constants only).
    """
    nR, s = len(R), len(K)
    bil = np.array([kinds[j] == "bilateral" for j in R], dtype=bool)
    zero, one = numbers.zeros(()), numbers.eye(1)[0, 0]
    if s == 0:
        # sliding contacts only: the paper's formulation as printed
        GH = Wr + Hr
        if not bil.any():  # (exact entries are costly: no bilateral columns, none made)
            return np.broadcast_to(numbers.eye(nR), GH.shape).copy(), GH, np.array(cr)
        A1 = np.where(bil[None, None, :], -GH, numbers.eye(nR))
        A2 = np.where(bil[None, None, :], Hr - Wr, GH)
        return A1, A2, np.array(cr)
    P = nR + 2 * s
    npt = Wr.shape[0]
    tK = [R.index(j) for j in K]
    Wn, Wf = Wr[:, :, :nR], Wr[:, :, nR:]
    # F = lambda - mu |N|: its |N| part joins H
    Habs = np.array(Hr)
    Habs[:, :, tK] -= Wf * muK[:, None, :]
    GH = Wn + Habs
    acc_x = np.where(bil[None, None, :], GH, zero)          # on the normal x's
    acc_y = np.where(bil[None, None, :], Habs - Wn, GH)    # on the normal y's
    A1 = numbers.zeros((npt, P, P))
    A2 = numbers.zeros((npt, P, P))
    B = numbers.zeros((npt, P))
    t = np.arange(nR)
    A1[:, :nR, :nR] = -acc_x[:, :nR]
    A1[:, t, t] += numbers.array(np.where(bil, 0.0, 1.0))
    A2[:, :nR, :nR] = acc_y[:, :nR]
    A2[:, :nR, nR::2] = Wf[:, :nR]                         # lambda columns
    B[:, :nR] = cr[:, :nR]
    for u, tn in enumerate(tK):
        p = nR + 2 * u
        # aT+ - aT- = aT = (acceleration row of the tangent)
        A1[:, p, :nR] = -acc_x[:, nR + u]
        A1[:, p, p] = one
        A2[:, p, :nR] = acc_y[:, nR + u]
        A2[:, p, nR::2] = Wf[:, nR + u]
        A2[:, p, p + 1] = one
        B[:, p] = cr[:, nR + u]
        # kappa + lambda - 2 mu |N| = 0, |N| = y (unilateral) or x + y (bilateral)
        two_mu = 2 * muK[:, u]
        A1[:, p + 1, p + 1] = one
        if bil[tn]:
            A1[:, p + 1, tn] = -two_mu
        A2[:, p + 1, tn] = two_mu
        A2[:, p + 1, p] = -one
    return A1, A2, B


def exact_mapping_group(kinds, W, H, c, sticking, mu_sticking, names, *,
                        derived: bool, breaks: Breaks | None = None) -> MappingGroup:
    """The defining mapping (2.3) of one point from an exact contact space (fmpq_mat).

    :func:`defining_mappings` with ``numbers=EXACT`` (a batch of one) eliminates the
    frictionless bilateral contacts exactly and assembles the mapping exactly; it is
    then rounded once to floats: each entry is the float nearest to its exact value.

    Parameters
    ----------
    derived : bool
        W is derived from mechanics (an exact ``Jf C^-1 Jf^T``), not given: then the
        rounded mapping must decide what the exact one decides -- every complementary
        basis matrix (columns of A1 or -A2), and each with a column replaced by B, with
        the sign of its exact determinant (:func:`_unresolved_basis`); otherwise no float
        mapping represents the problem.

    Raises
    ------
    SceneError
        The eliminated block is exactly singular (the reactions of those contacts are
        not determined), or (``derived``) rounding changes such a determinant's sign
        (contacts nearly redundant beyond what floats resolve); the message names the
        contacts.
    """
    from ..errors import SceneError
    from ..lcp.exact import fmpq_of, to_float

    def objects(m):  # an fmpq_mat as a batch of one
        out = np.empty((1, m.nrows(), m.ncols()), dtype=object)
        for i in range(m.nrows()):
            for j in range(m.ncols()):
                out[0, i, j] = m[i, j]
        return out

    Wq, Hq, cq = objects(W), objects(H), objects(c)[:, :, 0]
    K = list(sticking)
    muK = np.empty((1, len(K)), dtype=object)
    for u in range(len(K)):
        muK[0, u] = fmpq_of(0.0 if mu_sticking is None else mu_sticking[u])
    try:
        (group,) = defining_mappings(kinds, Wq, Hq, cq, K, muK, numbers=EXACT, breaks=breaks)
    except ZeroDivisionError:  # fmpq_mat.solve: the eliminated block is singular
        gone = ", ".join(repr(names[j]) for j in
                         np.flatnonzero(frictionless_bilateral(kinds, Hq, K, EXACT)[0]))
        raise SceneError(f"frictionless bilateral contacts {gone} cannot be eliminated: their "
                         "block of the contact-space matrix is exactly singular, so their "
                         "reactions are not determined (redundant contacts)") from None
    rounded = np.vectorize(to_float, otypes=[float])
    A1q, A2q, Bq = group.A1, group.A2, group.B
    A1, A2, B = (rounded(a) if a.size else np.zeros(a.shape) for a in (A1q, A2q, Bq))
    if derived and group.roles:
        bad = _unresolved_basis(A1q[0], A2q[0], Bq[0], A1[0], A2[0], B[0])
        if bad is not None:
            involved = sorted({group.roles[p][0] for p in bad})
            raise SceneError(
                f"contacts {', '.join(repr(names[j]) for j in involved)} are nearly "
                "redundant: the contact Jacobian has full rank, but in the defining mapping "
                "(2.3), computed exactly and rounded to floats, a determinant the methods "
                "decide (of a complementary basis, or with the load B in a column) changes "
                "sign or vanishes: floats cannot tell their reactions apart, so ncopt "
                "cannot decide this problem")
    return MappingGroup(group.points, group.eliminated, group.pair_contacts, group.roles,
                        A1, A2, B, group.doubtful)


#: Largest number of pairs whose 2^P complementary bases are checked one by one.
_BASES_CHECKED = 10


def _unresolved_basis(A1q, A2q, Bq, A1, A2, B):
    """Pairs of a complementary basis whose decisions the rounding does not keep.

    Basis S (pairs whose y is basic): columns of A1 outside S and of -A2 in S.  Every
    sign the methods decide is that of such a determinant (principal minors of A*, the
    index of a cone) or of one with a column replaced by B (Cramer: the signs of the
    basic variables, z and w, at this load).  The rounded entries differ from the exact
    ones by half an ulp each, so a matrix whose Hadamard ratio is well above the rounding
    (:data:`RESOLVED`) keeps its sign; the others are compared exactly.  Beyond
    :data:`_BASES_CHECKED` pairs, the pairs in the smallest singular direction of the
    scaled A1 or A2 stand for them.  None: resolved.
    """
    from ..lcp.exact import fmpq_matrix

    P = A1.shape[0]
    if P > _BASES_CHECKED:
        for A in (A1, A2):
            _, sv, vt = np.linalg.svd(_row_col_scaled(A))
            if sv[-1] <= RESOLVED * sv[0]:
                v = np.abs(vt[-1])
                return [i for i in range(P) if v[i] > 1e-3 * v.max()]
        return None
    masks = np.array([[(b >> j) & 1 for j in range(P)] for b in range(1 << P)], dtype=bool)
    bases = np.where(masks[:, None, :], -A2[None], A1[None])
    exact = np.where(masks[:, None, :], -A2q[None], A1q[None])
    # each basis, then each with column i replaced by B
    mats = [bases] + [bases.copy() for _ in range(P)]
    mats_q = [exact] + [exact.copy() for _ in range(P)]
    for i in range(P):
        mats[1 + i][:, :, i] = B
        mats_q[1 + i][:, :, i] = Bq
    mats, mats_q = np.concatenate(mats), np.concatenate(mats_q)
    ratios = hadamard_ratio(np.swapaxes(mats, 1, 2))
    for t in np.flatnonzero(ratios <= RESOLVED):
        d_exact = fmpq_matrix(mats_q[t].tolist()).det()
        d_float = fmpq_matrix(mats[t]).det()
        if (d_exact > 0) != (d_float > 0) or (d_exact == 0) != (d_float == 0):
            v = np.abs(np.linalg.svd(_row_col_scaled(bases[t % len(bases)]))[2][-1])
            return [i for i in range(P) if v[i] > 1e-3 * v.max()]
    return None


def _row_col_scaled(A: np.ndarray) -> np.ndarray:
    """A with rows, then columns, scaled to unit largest entry (zero ones kept)."""
    r = np.max(np.abs(A), axis=1)
    A = A / np.where(r > 0, r, 1.0)[:, None]
    c = np.max(np.abs(A), axis=0)
    return A / np.where(c > 0, c, 1.0)[None, :]
