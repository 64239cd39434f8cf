"""Independent re-checks of a :class:`~ncopt.certify.Certificate` (see its ``verify``).

Everything is recomputed from the certificate's ``problem`` in exact arithmetic: the
matrix (``A* = A1^-1 A2`` by an exact rational solve, not the cached LCP form), the
decomposition, every block's sufficient certificate, and the witness.  The exhaustive
claim is re-decided by a fraction-free integer tree (Sylvester's identity), a
different algorithm from the float/ball tree that made it.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from ...lcp.exact import (
    fmpq_matrix,
    fraction_rows,
    integer_matrix,
    matvec,
    principal_minor,
    to_fraction,
)
from ...lcp.view import Criterion, as_problem
from .decompose import is_block_triangular
from .methods import Method
from .sufficient import diagonal_lmi_holds, h_matrix_holds, symmetric_pd_holds

__all__ = ["verify_certificate", "independent_matrix", "all_principal_minors_positive"]


def independent_matrix(view) -> list[list[Fraction]]:
    """The problem's exact matrix, recomputed without the LCP form's cached A*."""
    if view.mapping is not None:
        a1 = fmpq_matrix(view.mapping.exact.A1.entries)
        m = a1.solve(fmpq_matrix(view.mapping.exact.A2.entries))
        return fraction_rows([[m[i, j] for j in range(view.k)] for i in range(view.k)])
    return fraction_rows(view.lcp.exact[0].entries)


def all_principal_minors_positive(A: np.ndarray, budget: int = 1 << 19, check=None) -> bool:
    """Every principal minor of an integer matrix positive, exactly.

    The Schur-complement tree in fraction-free form (Sylvester's identity): a node
    with pivoted set g holds ``B_ij = det A[g + i, g + j]`` and ``den = det A[g, g]``;
    pivoting on its first index i0 gives ``(B_00 B_ij - B_i0 B_0j) / den``, an exact
    division.  Python integers in numpy object arrays, node index last.
    """
    stack = [(A[:, :, None].copy(), np.array([1], dtype=object))]
    while stack:
        if check is not None:
            check()
        B, den = stack.pop()
        m, _, n = B.shape
        p = B[0, 0]
        if not all(v > 0 for v in p):
            return False
        if m == 1:
            continue
        inc = (B[1:, 1:] * p - B[1:, 0][:, None, :] * B[0, 1:][None, :, :]) // den
        nxt = np.concatenate([B[1:, 1:], inc], axis=2)
        dens = np.concatenate([den, p])
        step = max(1, budget // ((m - 1) ** 2))
        for s in range(0, 2 * n, step):
            stack.append((nxt[:, :, s:s + step], dens[s:s + step]))
    return True


def _p_claim_holds(method: Method, rows, diagonal, exact_limit: int, deadline) -> bool:
    """A claim "rows is a P-matrix by ``method``", re-checked exactly (TimeLimitReached
    when ``deadline`` passes first)."""
    from ..._common.deadline import TimeLimitReached

    k = len(rows)
    check = deadline.check
    if method is Method.SYMMETRIC_PD:
        return diagonal is None and symmetric_pd_holds(rows, check)
    if method is Method.H_MATRIX:
        return h_matrix_holds(rows, diagonal)
    if method is Method.DIAGONAL_LMI:
        return diagonal_lmi_holds(rows, diagonal, check)
    if method is Method.EXHAUSTIVE:
        if diagonal is not None:
            return False
        if k <= exact_limit:
            return all_principal_minors_positive(integer_matrix(rows), check=check)
        from .exhaustive import SchurTree

        rev = [row[::-1] for row in rows[::-1]]
        status = SchurTree(rev, deadline=deadline).run().status
        if status == "time":
            raise TimeLimitReached(deadline.time_limit)
        return status == "p"
    return False


def _sub(rows, idx):
    return [[rows[i][j] for j in idx] for i in idx]


def _blocks_hold(cert, view, M, exact_limit: int, deadline) -> bool:
    """The decomposition is block triangular, exactly, and every block claim holds."""
    blocks = cert.blocks
    if not blocks or not is_block_triangular(M, [b.index_set for b in blocks]):
        return False
    for b in blocks:
        if list(b.index_set) != sorted(b.index_set):
            return False
        if b.contacts != view.names(b.index_set):
            return False
        if b.is_p is True:
            if not _p_claim_holds(b.method, _sub(M, b.index_set), b.diagonal, exact_limit,
                                  deadline):
                return False
        elif b.is_p is None:
            if b.method is not Method.NONE or b.diagonal is not None:
                return False
        elif b.method is not Method.EXHAUSTIVE:
            return False
    verdicts = [b.is_p for b in blocks]
    if cert.is_p is True:
        return all(v is True for v in verdicts)
    if cert.is_p is None:
        return False not in verdicts and None in verdicts
    # not P: the witness lies in a block claimed not P (and the witness itself is
    # checked separately)
    failing = [b for b in blocks if b.is_p is False]
    return len(failing) == 1 and set(cert.witness.index_set) <= set(failing[0].index_set)


def verify_certificate(cert, exact_limit: int, deadline=None) -> bool:
    """:meth:`Certificate.verify`; TimeLimitReached when ``deadline`` passes first."""
    from ..._common.deadline import Deadline

    deadline = Deadline(None) if deadline is None else deadline
    view = as_problem(cert.problem)
    if cert.k != view.k or cert.criterion is not view.criterion:
        return False
    if view.cone is not None:  # 3D contacts at rest: the cone's own re-check
        from .cone_verify import verify_cone

        return verify_cone(cert, view, deadline)
    if cert.criterion is Criterion.PHYSICAL:
        return _physical_holds(cert, view, deadline)
    if view.no_pairs:
        return cert.is_p is True and cert.method is Method.NO_PAIRS and cert.blocks is None
    if view.a1_singular:
        return (cert.is_p is False and cert.method is Method.SINGULAR_A1
                and cert.matrix is None and _singular_witness_holds(cert, view))
    M = independent_matrix(view)
    if cert.matrix is None or [list(r) for r in cert.matrix] != M:
        return False
    if cert.pair_names != view.pair_names:
        return False
    if cert.blocks is not None:
        if cert.method not in (Method.DECOMPOSED, Method.NONE) or cert.diagonal is not None:
            return False
        if not _blocks_hold(cert, view, M, exact_limit, deadline):
            return False
    elif cert.method is Method.DECOMPOSED:
        return False
    if cert.is_p is None:
        return cert.method is Method.NONE and cert.witness is None
    if cert.is_p is False:
        return (cert.method in (Method.EXHAUSTIVE, Method.SMALL_MINORS, Method.DECOMPOSED)
                and (cert.method is Method.DECOMPOSED) == (cert.blocks is not None)
                and cert.diagonal is None and _witness_holds(cert, view, M))
    if cert.witness is not None:
        return False
    if cert.method is Method.DECOMPOSED:
        return True  # every block re-checked above
    if cert.method in (Method.SYMMETRIC_PD, Method.H_MATRIX, Method.DIAGONAL_LMI,
                       Method.EXHAUSTIVE):
        return _p_claim_holds(cert.method, M, cert.diagonal, exact_limit, deadline)
    return False


def _solution_pairs_hold(w, k, M, q) -> bool:
    zs = set()
    for s in w.solutions:
        z, ww = list(s.exact_z), list(s.exact_w)
        if len(z) != k or [a + b for a, b in zip(matvec(M, z), q, strict=True)] != ww:
            return False
        if not (all(v >= 0 for v in z) and all(v >= 0 for v in ww)
                and all(a * b == 0 for a, b in zip(z, ww, strict=True))):
            return False
        zs.add(tuple(z))
    return len(zs) >= 2


def _witness_holds(cert, view, M) -> bool:
    """Exact re-check of a not-P witness (see :meth:`Certificate.verify`)."""
    w = cert.witness
    k = cert.k
    if w is None or not w.index_set or len(set(w.index_set)) != len(w.index_set):
        return False
    if not all(isinstance(i, int) and 0 <= i < k for i in w.index_set):
        return False
    minor = principal_minor(M, sorted(w.index_set))
    if w.minor != minor or not minor <= 0:
        return False
    x = list(w.vector)
    if len(x) != k or not any(x):
        return False
    if not all(a * b <= 0 for a, b in zip(x, matvec(M, x), strict=True)):
        return False
    q = list(w.exact_load)
    if len(q) != k or len(w.solutions) < 2 or not _solution_pairs_hold(w, k, M, q):
        return False
    if w.degenerate != any(s.degenerate for s in w.solutions):
        return False
    if w.contacts != view.names(w.index_set):
        return False
    if view.mapping is None:
        if w.rhs is not None or w.exact_rhs is not None:
            return False
        return not (w.load_is_exact and [Fraction(float(v)) for v in w.load] != q)
    exact = view.mapping.exact
    A1, A2 = fraction_rows(exact.A1.entries), fraction_rows(exact.A2.entries)
    B = list(w.exact_rhs)
    for s in w.solutions:  # A1 x - A2 y = B with x = w, y = z
        lhs = [a - b for a, b in zip(matvec(A1, list(s.exact_w)), matvec(A2, list(s.exact_z)),
                                     strict=True)]
        if lhs != B:
            return False
    return not (w.load_is_exact and [Fraction(float(v)) for v in w.rhs] != B)


def _singular_witness_holds(cert, view) -> bool:
    w = cert.witness
    exact = view.mapping.exact
    A1, A2 = fraction_rows(exact.A1.entries), fraction_rows(exact.A2.entries)
    k = view.k
    if w is None or principal_minor(A1, range(k)) != 0 or w.minor != 0:
        return False
    v = list(w.vector)
    if len(v) != k or not any(v) or any(matvec(A1, v)):
        return False
    B = list(w.exact_rhs)
    xs = set()
    for s in w.solutions:
        x, y = list(s.exact_w), list(s.exact_z)
        if len(x) != k or len(y) != k:
            return False
        if [a - b for a, b in zip(matvec(A1, x), matvec(A2, y), strict=True)] != B:
            return False
        if not (all(t >= 0 for t in x) and all(t >= 0 for t in y)
                and all(a * b == 0 for a, b in zip(x, y, strict=True))):
            return False
        xs.add((tuple(x), tuple(y)))
    if len(xs) < 2 or w.degenerate != any(s.degenerate for s in w.solutions):
        return False
    return not (w.load_is_exact and [Fraction(float(t)) for t in w.rhs] != B)


def _physical_holds(cert, view, deadline) -> bool:
    """The physical criterion re-checked: a witness load is in the physical load space
    and its count is recounted by the exact mode visit (its exact solutions, if any,
    solve (2.3) with different reactions); a True verdict is decided again (every cell
    counts one solution, no two modes differ on a common face, and no singular mode
    holds a continuum or another mode's different solution)."""
    from ..._common.deadline import TimeLimitReached
    from ._physical_modes import count_cells, face_witness, recount, singular_witness

    if cert.method is not Method.PHYSICAL_MODES or cert.pair_names != view.pair_names:
        return False
    prob = view.contact
    w = cert.witness
    if cert.is_p is False:
        if w is None or not w.physical or w.exact_rhs is None:
            return False
        if w.coordinates is not None and (
                [to_fraction(v) for v in prob.load_space().load(w.coordinates)]
                != list(w.exact_rhs)):
            return False
        if w.solutions is not None and not _physical_points_hold(prob, w):
            return False
        return recount(prob, w.exact_rhs) == w.count and w.count != 1
    if cert.is_p is None:
        return w is None
    if w is not None:
        return False
    raw = count_cells(prob, deadline=deadline)
    if raw.stopped is not None:
        raise TimeLimitReached(deadline.time_limit)
    return (raw.exact and raw.counts == {1} and face_witness(prob, deadline) is None
            and singular_witness(prob, deadline) is None)


def _physical_points_hold(prob, w) -> bool:
    """A physical witness's exact solutions: each solves (2.3) at its load B (``A1 x -
    A2 y = B``, x, y >= 0, x . y = 0; ``w = x``, ``z = y``) and two have different
    reactions -- at least two physical solutions, whatever the mode visit says."""
    from ._physical_modes import physical_key, solves

    if len(w.solutions) < 2:
        return False
    keys = set()
    for s in w.solutions:
        if not solves(prob, w.exact_rhs, s.exact_w, s.exact_z):
            return False
        keys.add(physical_key(prob, s.exact_w, s.exact_z))
    return len(keys) >= 2 and w.count >= 2
