"""The principal-minor criterion (the paper's Proposition 1), with checkable certificates.

Proposition 1: the fundamental problem (2.3) has a unique solution for every load iff
every principal minor of ``A* = A1^-1 A2`` is positive, i.e. A* is a *P-matrix*
(Samelson, Thrall and Wesler; Murty).  :func:`certify` decides that for an
:class:`~ncopt.LCP` (its M), a :class:`~ncopt.DefiningMapping` (A*, computed
exactly from the float A1, A2) or a :class:`~ncopt.ContactProblem` (its mapping's A*),
and returns a :class:`Certificate` that re-checks itself (:meth:`Certificate.verify`).

Exactness.  A float is a rational number, so the input is an exact rational matrix
and every sign is decided for it: floating point is used only where a rigorous error
bound shows the sign; a doubtful sign is decided in ball arithmetic (python-flint
``arb``) and, if the ball contains zero, in exact rationals (``fmpq``).  An exactly
zero minor means "not P".  Sufficient certificates are found in floats and verified
in rationals.

The package is split by strategy:

* :mod:`~ncopt.analysis.certificates.sufficient` -- the exact small-minor check and the sufficient
  certificates ``symmetric_pd``, ``h_matrix``, ``diagonal_lmi``;
* :mod:`~ncopt.analysis.certificates.decompose` -- the block-triangular form (strongly connected
  components of the nonzero pattern): M is P iff each diagonal block is;
* :mod:`~ncopt.analysis.certificates.exhaustive` -- the recursive Schur-complement test;
* :mod:`~ncopt.analysis.certificates.witness` -- loads with two exact solutions when M is not P;
* :mod:`~ncopt.analysis.certificates.physical` -- the physical criterion of sticking
  contacts (``Criterion.PHYSICAL``): the modes' cells over the physical load space;
* :mod:`~ncopt.analysis.certificates.results`, :mod:`~ncopt.analysis.certificates.methods`,
  :mod:`~ncopt.analysis.certificates.verify` -- the one :class:`Certificate` (its
  ``criterion`` says which statement it decides), the one :class:`Method` Enum, and the
  independent exact re-check.

Methods (:class:`Method`)
-------------------------
``small_minors``
    A non-positive diagonal entry or 2 x 2 principal minor (checked first, exactly).
``symmetric_pd``
    ``M + M^T`` positive definite: ``x^T M x > 0`` for ``x != 0``, so M is P.
``h_matrix``
    An H-matrix with positive diagonal: a positive diagonal D makes ``M D``
    strictly row diagonally dominant (scaled diagonal dominance), inherited by every
    principal submatrix, so every principal minor is positive.
``diagonal_lmi``
    A positive diagonal D with ``D M + M^T D`` positive definite (cvxpy + Clarabel,
    verified exactly).
``exhaustive``
    The recursive Schur-complement test (Tsatsomeros and Li, 2000): all ``2^k - 1``
    minors in ``O(2^k)`` flops, stopping at the first non-positive pivot (compiled and
    on every core for large k, see :mod:`~ncopt.analysis.certificates.exhaustive`).
``decomposed``
    M is reducible: in its block-triangular form every principal minor is the
    product of the diagonal blocks' minors, so M is P iff every block is; each
    block is decided by the cheapest test that settles it (``Certificate.blocks``).
``singular_a1``
    The mapping's A1 is exactly singular: A* does not exist and (2.3) is *not*
    uniquely solvable for every load (a piecewise-linear map with a singular piece
    is not a bijection); ``is_p`` is False and the witness is a load B with two
    solutions built from a null vector v of A1: ``(x, y) = (v+, 0)`` and ``(v-, 0)``.
``no_pairs``
    A contact problem without complementary pairs (every contact frictionless and
    bilateral): a linear system, uniquely solvable (``is_p`` True).
``none``
    Nothing decided (``is_p`` None): a block above ``max_exhaustive_k`` without a
    sufficient certificate, or the time limit.
``physical_modes``
    The physical criterion (sticking contacts): every cell of the physical load space
    counted by the exact mode visit, the modes' common faces by exact LPs.

Witnesses (not P) are loads with two exact solutions, for the whole problem (see
:mod:`~ncopt.analysis.certificates.witness`).

References
----------
A. P. Ivanov, "Singularities in the dynamics of systems with non-ideal constraints",
J. Appl. Math. Mech. 67 (2003): (2.3), (3.2), Proposition 1, (2.9), (2.12)-(2.14).
M. Tsatsomeros and L. Li, "A recursive test for P-matrices", BIT 40 (2000) 410-414.
M. Fiedler and V. Ptak, "On matrices with non-positive off-diagonal elements and
positive principal minors", Czech. Math. J. 12 (1962) 382-400.
K. G. Murty, *Linear Complementarity, Linear and Nonlinear Programming* (1988), ch. 3.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field

from ..._common import validate as iv
from ..._common.deadline import Deadline, TimeLimitReached
from ...lcp.view import Criterion, as_problem
from .methods import Method
from .results import BlockCertificate, Certificate, PhysicalSpectrum, Witness, WitnessSolution

__all__ = ["certify", "Certificate", "Witness", "WitnessSolution", "BlockCertificate",
           "PhysicalSpectrum", "Method", "METHOD_OPTIONS"]

#: The values of ``certify(method=...)`` (the command line offers the same).
METHOD_OPTIONS = ("auto", "exhaustive", "symmetric_pd", "h_matrix", "diagonal_lmi")
#: Up to this many pairs in a block, "auto" runs the exhaustive test straight away.
_DIRECT_EXHAUSTIVE_K = 20
#: Seconds of exhaustive search tried before the diagonal LMI for larger blocks.
_QUICK_EXHAUSTIVE = 0.5
_STATS = ("nodes", "doubtful", "ball_decided", "exact_decided")


@dataclass
class _Verdict:
    """The decision on one matrix (the whole one or a diagonal block)."""

    is_p: bool | None
    method: Method
    diagonal: tuple | None = None
    failing: tuple[int, ...] | None = None  # 0-based in the decided matrix
    minimal: bool = False
    why: str = ""  # for is_p None
    info: dict = field(default_factory=dict)


class _Run:
    """One call of :func:`certify`: its options, deadline and statistics."""

    def __init__(self, method: str, max_k: int, deadline: Deadline, progress, what: str):
        self.method = method
        self.max_k = max_k
        self.deadline = deadline
        self.progress = progress
        self.what = what
        self.info: dict = {}

    def add_stats(self, stats: dict) -> None:
        for key in _STATS:
            self.info[key] = self.info.get(key, 0) + stats.get(key, 0)

    def tree(self, rows, deadline: Deadline, *, bar: bool):
        from .exhaustive import SchurTree, progress_bar

        n = len(rows)
        shown = progress_bar(n, self.progress, f"certify: {n}-pair exhaustive test") \
            if bar else None
        return SchurTree(rows, deadline=deadline, bar=shown)

    def h_matrix(self, rows) -> _Verdict | None:
        from .sufficient import h_matrix

        d, how = h_matrix(rows, self.deadline)
        if d is None:
            return None
        self.info["h_matrix_solve"] = how
        return _Verdict(True, Method.H_MATRIX, diagonal=d, info={"h_matrix_solve": how})

    def lmi(self, rows, info: dict) -> _Verdict | None:
        from .sufficient import diagonal_lmi

        d, lmi_info = diagonal_lmi(rows, self.deadline)
        info.update(lmi_info)
        self.info.update(lmi_info)
        return None if d is None else _Verdict(True, Method.DIAGONAL_LMI, diagonal=d,
                                               info=info)

    def decide(self, rows, *, cheap: bool = True) -> _Verdict:
        """The chain of tests on one matrix whose 1 x 1 and 2 x 2 minors (for "auto"
        and "exhaustive") are known positive; ``cheap=False`` skips the
        ``symmetric_pd`` and ``h_matrix`` tests already tried on it.

        Raises TimeLimitReached when the deadline passes.
        """
        from .exhaustive import members, minimal_failing_set
        from .sufficient import symmetric_pd

        n, m, w, dl = len(rows), self.method, self.what, self.deadline
        info: dict = {}
        if m in ("auto", "symmetric_pd") and cheap:
            if symmetric_pd(rows, dl):
                return _Verdict(True, Method.SYMMETRIC_PD)
            if m == "symmetric_pd":
                return _Verdict(None, Method.NONE, why=f"{w} + {w}^T is not positive definite")
        if m in ("auto", "h_matrix") and cheap:
            found = self.h_matrix(rows)
            if found is not None:
                return found
            if m == "h_matrix":
                return _Verdict(None, Method.NONE,
                                why=f"no positive diagonal D making {w} D strictly row "
                                    f"diagonally dominant was found ({w} is not an H-matrix "
                                    "with positive diagonal, or rounding hid it)")
        if m == "diagonal_lmi":
            return self.lmi(rows, info) or _Verdict(
                None, Method.NONE, info=info,
                why=f"no positive diagonal D with D {w} + {w}^T D positive definite was found")
        if m == "auto" and n > min(self.max_k, 62):
            return self.lmi(rows, info) or _Verdict(
                None, Method.NONE, info=info,
                why=f"{n} pairs is above max_exhaustive_k = {self.max_k} and no sufficient "
                    f"certificate ({w} + {w}^T positive definite, an H-matrix, or "
                    f"D {w} + {w}^T D positive definite) was found")
        outcome = None
        if m == "auto" and n > _DIRECT_EXHAUSTIVE_K:
            # A short exhaustive attempt first: it settles small blocks and most
            # non-P ones (early exit) before the LMI's cost; then the LMI; then the rest.
            outcome = self.tree(rows, dl.within(_QUICK_EXHAUSTIVE), bar=False).run()
            if outcome.status == "time" and not dl.expired():
                outcome = None
                found = self.lmi(rows, info)
                if found is not None:
                    return found
        if outcome is None:
            outcome = self.tree(rows, dl, bar=True).run()
        info.update(outcome.stats)
        self.add_stats(outcome.stats)
        if outcome.status == "time":
            raise TimeLimitReached(dl.time_limit)
        if outcome.status == "p":
            return _Verdict(True, Method.EXHAUSTIVE, info=info)
        if outcome.minimal:
            best = min(outcome.failing, key=lambda mask: (bin(mask).count("1"), mask))
            failing, minimal = members(best, n), True
        else:
            failing, minimal = minimal_failing_set(rows, members(outcome.failing[0], n), dl)
        return _Verdict(False, Method.EXHAUSTIVE, failing=failing, minimal=minimal, info=info)


def _sub(rows, idx):
    return [[rows[i][j] for j in idx] for i in idx]


def certify(obj, *, method: str = "auto", max_exhaustive_k: int = 28,
            time_limit: float | None = None, progress: bool | None = None) -> Certificate:
    """Decide whether the problem has exactly one solution for every load, with a
    checkable certificate: the principal-minor criterion (Proposition 1) or, for a
    contact problem with sticking contacts, the physical criterion.

    Parameters
    ----------
    obj : LCP, DefiningMapping or ContactProblem
        For an LCP the matrix M; for a defining mapping (2.3) ``A* = A1^-1 A2``,
        computed exactly from the float A1, A2; for a contact problem its mapping's A*.
        A problem whose view has ``criterion`` ``Criterion.PHYSICAL`` (sticking
        contacts) is decided by the physical strategy
        (:mod:`ncopt.analysis.certificates.physical`: one physical solution for every
        applied force; ``method`` and ``max_exhaustive_k`` do not apply, ``time_limit``
        and ``progress`` do).  A problem with 3D contacts at rest (the circular cone)
        is proven by the strong monotonicity of De Saxce's map (a sufficient condition,
        exact: :mod:`ncopt.analysis.certificates.cone_monotone`), else refuted or left
        undecided at its own force (:mod:`ncopt.analysis.certificates.cone`).
    method : {"auto", "exhaustive", "symmetric_pd", "h_matrix", "diagonal_lmi"}, optional
        ``"auto"`` (default): exact 1 x 1 and 2 x 2 minors; ``M + M^T`` positive
        definite; an H-matrix; then, if M is reducible, each diagonal block of its
        block-triangular form by the same chain, smallest first, stopping at the
        first block that is not P; an irreducible matrix or block gets, for
        ``k <= max_exhaustive_k``, the exhaustive test (for k > 20: half a second of
        it, then the diagonal LMI, then the rest), else the diagonal LMI.  The
        others run only that test, on the whole matrix (the exhaustive one after the
        cheap minors): a sufficient test that fails gives ``is_p=None``.
    max_exhaustive_k : int, optional
        Largest block for which ``"auto"`` runs the exhaustive O(2^k) test (default
        28; from k = 23 it runs compiled on every core: k = 30 takes a few seconds on
        two, each pair more doubles it).  ``method="exhaustive"`` ignores it.
    time_limit : float, optional
        Seconds for the whole decision (every test polls it); when reached ``is_p``
        is None.  A witness already found is still completed, cheaply.
    progress : bool, optional
        Show a progress bar (tqdm) over the minors of exhaustive tests; default: for
        tests of 28 pairs or more (about a second and longer, compiled).

    Returns
    -------
    Certificate
        ``is_p`` (True / False / None), ``method``, ``reason``, ``witness`` (for False:
        index set, exact minor, sign-reversing vector, a load with >= 2 exact
        solutions), ``blocks`` for a decomposition, and :meth:`Certificate.verify`.

    Raises
    ------
    ProblemError
        ``obj`` is not a problem, or an option is invalid.

    Notes
    -----
    A singular A1 gives ``is_p=False`` with method ``singular_a1``: Proposition 1
    presupposes an invertible A1, and without it (2.3) has, for some load, two
    solutions (see the module notes) -- the honest answer to "unique for every
    load?".  Every float decision is backed by a rigorous error bound; what the
    bound cannot decide is decided in ``arb`` balls, then in exact rationals.

    Examples
    --------
    >>> import ncopt
    >>> cert = ncopt.certify(ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [0.0, 0.0]))
    >>> cert.is_p, cert.method.value, cert.verify()
    (True, 'symmetric_pd', True)
    >>> bad = ncopt.certify(ncopt.LCP([[1.0, 2.0], [3.0, 1.0]], [0.0, 0.0]))
    >>> bad.is_p, bad.witness.index_set, bad.witness.minor
    (False, (0, 1), Fraction(-5, 1))
    >>> ncopt.solve(ncopt.LCP([[1.0, 2.0], [3.0, 1.0]], bad.witness.load)).count >= 2
    True
    >>> bad.verify()
    True

    Two independent bodies, each P but with neither a positive definite symmetric
    part nor the H-matrix property: the blocks are decided one by one.

    >>> import numpy as np
    >>> body = [[1.0, 3.0, 0.0], [-3.0, 1.0, 4.0], [2.0, -1.0, 1.0]]
    >>> M = np.kron(np.eye(2), body)
    >>> two = ncopt.certify(ncopt.LCP(M, np.zeros(6)))
    >>> two.is_p, two.method.value, [b.index_set for b in two.blocks]
    (True, 'decomposed', [(0, 1, 2), (3, 4, 5)])
    >>> two.verify()
    True

    References
    ----------
    Ivanov (2003), Proposition 1 and (2.3), (3.2); Tsatsomeros and Li (2000).
    """
    t0 = time.perf_counter()
    method = iv.choice("method", method, METHOD_OPTIONS)
    max_k = iv.integer("max_exhaustive_k", max_exhaustive_k, minimum=0)
    limit = iv.time_limit(time_limit)
    if progress is not None:
        progress = iv.flag("progress", progress)
    view = as_problem(obj)
    deadline = Deadline(limit)
    if view.cone is not None:  # 3D contacts at rest: the circular cone (cone.py)
        from .cone import certify_cone

        return certify_cone(view, time_limit=limit)
    if view.criterion is Criterion.PHYSICAL:
        # sticking contacts: the LCP is never P; the criterion is the physical one
        import dataclasses

        from .physical import certify_physical

        cert = certify_physical(view, deadline=deadline, progress=bool(progress))
        if view.contact.exactness == "enclosed":  # issue 19: say what was decided on
            cert = dataclasses.replace(cert, notes=tuple(cert.notes) + (
                "the mechanism's data are Arb enclosures (sin, cos, sqrt in the scene): "
                "decided on their midpoints (within 2^-128), not confirmed on the balls",))
        return cert

    def done(**kw):
        return Certificate(problem=view.source, k=view.k, pair_names=view.pair_names,
                           time=time.perf_counter() - t0, **kw)

    if view.no_pairs:
        return done(is_p=True, method=Method.NO_PAIRS,
                    reason="every contact is frictionless and bilateral: a linear system "
                           "with a unique solution for every load")
    if view.a1_singular:
        from .witness import singular_witness

        return _confirmed(view, done(
            is_p=False, method=Method.SINGULAR_A1, witness=singular_witness(view),
            reason="A1 is singular: A* = A1^-1 A2 does not exist and (2.3) is not "
                   "uniquely solvable for every load (the witness load has two solutions)"))
    from ...lcp.exact import fraction_rows

    rows = fraction_rows(view.matrix_lcp.exact[0].entries)  # B* plays no part
    run = _Run(method, max_k, deadline, progress, "M" if view.kind == "lcp" else "A*")
    kw = _decide_matrix(run, view, rows)
    return _confirmed(view, done(matrix=tuple(tuple(r) for r in rows), info=run.info, **kw))


def _confirmed(view, cert: Certificate) -> Certificate:
    """For a scene whose exact data are enclosures (``exactness == "enclosed"``: sin,
    cos, sqrt in its graph) the verdict found on their midpoints is confirmed on the
    balls (:func:`ncopt.mechanics.rigorous_decisions.confirm_p`); what they cannot
    decide is reported undecided, naming the minor (issue 19)."""
    import dataclasses

    contact = view.contact if view.kind == "contact" else None
    if contact is None or cert.is_p is None or contact.exactness != "enclosed":
        return cert
    from ...mechanics.rigorous_decisions import confirm_p

    index_set = cert.witness.index_set if cert.witness is not None else None
    conf = confirm_p(contact, cert.is_p, index_set)
    info = {**cert.info, "confirmed_on_balls": conf.decided, "ball_precision": conf.precision}
    if conf.decided and conf.is_p == cert.is_p:
        return dataclasses.replace(cert, info=info)
    return dataclasses.replace(cert, is_p=None, method=Method.NONE, witness=None, blocks=None,
                               info=info, reason=f"undecided for the mechanism: {conf.reason} "
                               f"(on the midpoints of its enclosures: {cert.reason})")


def _decide_matrix(run: _Run, view, rows) -> dict:
    """The certificate's fields for the exact matrix ``rows`` (see :func:`certify`)."""
    from ...lcp.exact import integer_matrix
    from .decompose import block_triangular
    from .sufficient import small_minor_failure, symmetric_pd

    what, method = run.what, run.method
    try:
        run.deadline.check()
        if method in ("auto", "exhaustive"):
            small = small_minor_failure(integer_matrix(rows))
            if small is not None:
                return _failure(run, view, rows, small, Method.SMALL_MINORS, minimal=True)
        if method != "auto":
            return _whole(run, view, rows, run.decide(rows))
        if symmetric_pd(rows, run.deadline):
            return _whole(run, view, rows, _Verdict(True, Method.SYMMETRIC_PD))
        found = run.h_matrix(rows)
        if found is not None:
            return _whole(run, view, rows, found)
        blocks = block_triangular(rows)
        if len(blocks) == 1:
            return _whole(run, view, rows, run.decide(rows, cheap=False))
        return _decomposed(run, view, rows, blocks)
    except TimeLimitReached:
        return {"is_p": None, "method": Method.NONE,
                "reason": f"the time limit of {run.deadline.time_limit:g} s was reached "
                          f"before {what} was decided"}


_REASONS = {
    Method.SYMMETRIC_PD: "{w} + {w}^T is positive definite (exact leading minors), so "
                         "x^T {w} x > 0 for x != 0",
    Method.H_MATRIX: "{w} is an H-matrix with positive diagonal: a positive diagonal D "
                     "makes {w} D strictly row diagonally dominant (verified exactly), so "
                     "every principal minor is positive",
    Method.DIAGONAL_LMI: "a positive diagonal D makes D {w} + {w}^T D positive definite "
                         "(verified exactly)",
    Method.EXHAUSTIVE: "all {n} principal minors are positive (recursive Schur "
                       "complements, signs decided rigorously)",
}


def _whole(run: _Run, view, rows, v: _Verdict) -> dict:
    """Certificate fields for a verdict on the whole matrix."""
    if v.is_p is False:
        return _failure(run, view, rows, v.failing, v.method, minimal=v.minimal)
    if v.is_p is None:
        return {"is_p": None, "method": Method.NONE, "reason": v.why}
    return {"is_p": True, "method": v.method, "diagonal": v.diagonal,
            "reason": _REASONS[v.method].format(w=run.what, n=2 ** len(rows) - 1)}


def _failure(run: _Run, view, rows, index_set, how: Method, *, minimal: bool,
             blocks=None, where: str = "") -> dict:
    from .results import number_text, where_text
    from .witness import build_witness

    w = build_witness(view, rows, index_set, minimal, run.deadline)
    sign = "zero" if w.minor == 0 else "negative"
    return {"is_p": False, "method": how, "witness": w, "blocks": blocks,
            "reason": f"the principal minor on {where_text(w.index_set, w.contacts)} is "
                      f"{sign} ({number_text(w.minor)}){where}"}


def _decomposed(run: _Run, view, rows, blocks) -> dict:
    """Decide the diagonal blocks of the block-triangular form, smallest first."""
    verdicts: dict[int, _Verdict] = {}
    timed_out = False
    try:
        for i in sorted(range(len(blocks)), key=lambda i: (len(blocks[i]), i)):
            verdicts[i] = v = run.decide(_sub(rows, blocks[i]))
            if v.is_p is False:
                break
    except TimeLimitReached:
        timed_out = True
    certs = tuple(
        BlockCertificate(index_set=b, is_p=verdicts[i].is_p, method=verdicts[i].method,
                         diagonal=verdicts[i].diagonal, contacts=view.names(b),
                         info=verdicts[i].info)
        if i in verdicts else BlockCertificate(index_set=b, is_p=None, method=Method.NONE,
                                               contacts=view.names(b))
        for i, b in enumerate(blocks))
    run.info["blocks"] = len(blocks)
    run.info["largest_block"] = max(len(b) for b in blocks)
    sizes = f"{len(blocks)} diagonal blocks (the largest of {run.info['largest_block']} pairs)"
    failed = [i for i, v in verdicts.items() if v.is_p is False]
    if failed:
        i = failed[0]
        v = verdicts[i]
        return _failure(run, view, rows, tuple(blocks[i][t] for t in v.failing),
                        Method.DECOMPOSED, minimal=v.minimal, blocks=certs,
                        where=f", in a diagonal block of {len(blocks[i])} pairs of the "
                              f"block-triangular form with {sizes}")
    w = run.what
    if not timed_out and all(v.is_p for v in verdicts.values()):
        used = Counter(v.method.value for v in verdicts.values())
        how = ", ".join(f"{n} by {m}" for m, n in sorted(used.items()))
        return {"is_p": True, "method": Method.DECOMPOSED, "blocks": certs,
                "reason": f"{w} is block triangular (after a permutation) with {sizes}; "
                          f"every principal minor is a product of the blocks' minors and "
                          f"every block is a P-matrix ({how})"}
    open_ = [i for i in range(len(blocks)) if i not in verdicts or verdicts[i].is_p is None]
    if timed_out:
        why = f"the time limit of {run.deadline.time_limit:g} s was reached"
    else:
        first = verdicts[open_[0]]
        why = f"a block of {len(blocks[open_[0]])} pairs is undecided: {first.why}"
    return {"is_p": None, "method": Method.NONE, "blocks": certs,
            "reason": f"{w} is block triangular with {sizes}; {len(open_)} of them not "
                      f"decided ({why})"}
