"""Several solutions from the complementarity-constrained program (CasADi + IPOPT).

The LCP is the feasible set of the mathematical program with complementarity
constraints (MPCC)

    min  |z - zbar|^2 + |w - wbar|^2   s.t.  w = M z + q,  z >= 0,  w >= 0,  z_i w_i = 0,

whose constraints violate every constraint qualification at a solution, so it is not
given to IPOPT directly: the Scholtes relaxation replaces ``z_i w_i = 0`` by
``z_i w_i <= eps`` and follows ``eps = eps_start, eps_start * eps_factor, ...`` down
to ``eps_end``, each solve warm-started from the last.  Each *start* draws a random
target ``(zbar, wbar)`` (the first one is the origin), so different starts are pulled
to different solutions.

A relaxed solution is only a proposal.  The *polish* fixes its active set
(``a = {i : z_i > w_i}``, then the most ambiguous pairs flipped), solves
``M_aa z_a = -q_a`` in exact rational arithmetic and checks every sign
(:func:`ncopt.solvers._exactcheck.polish`); only verified solutions are reported, so
every solution is real.  The method never claims ``complete``: a solution no start is
attracted to is never seen.

References
----------
S. Scholtes, "Convergence properties of a regularization scheme for mathematical
programs with complementarity constraints", SIAM J. Optim. 11 (2001); A. Waechter,
L. T. Biegler, "On the implementation of an interior-point filter line-search
algorithm for large-scale nonlinear programming", Math. Program. 106 (2006) (IPOPT);
J. A. E. Andersson et al., "CasADi", Math. Prog. Comp. 11 (2019).
"""

from __future__ import annotations

import numpy as np

from .._common import validate as iv
from .._common.deadline import Deadline, TimeLimitReached
from ..errors import OptionError
from ..lcp.data import LCP
from ._backend import BackendResult, Status
from ._exactcheck import found_solution, polish, scaling

__all__ = ["mpcc_"]

#: IPOPT return statuses that mean "a (locally) optimal point was found".
_CONVERGED = {"Solve_Succeeded", "Solved_To_Acceptable_Level"}


def mpcc_(lcp: LCP, *, time_limit: float | None = None, starts: int = 8,
          eps_end: float = 1e-10, eps_start: float = 1.0, eps_factor: float = 0.1,
          seed: int = 0, max_iter: int = 300, equilibrate: bool = True) -> BackendResult:
    """Solutions of ``w = M z + q`` from a Scholtes-relaxed MPCC, several starts.

    Parameters
    ----------
    lcp : LCP
    time_limit : float, optional
        Seconds; checked between IPOPT solves and in the exact polish (the solutions
        verified by then are reported).
    starts : int, optional
        Number of starts (default 8); more starts find more solutions.  A number whose
        bookkeeping alone would not fit in memory is refused before anything runs.
    eps_end, eps_start, eps_factor : float, optional
        The relaxation ``z_i w_i <= eps`` goes from ``eps_start`` to ``eps_end``
        (default 1e-10) by the factor ``eps_factor`` (default 0.1).
    seed : int, optional
        Seed of the random targets (results are reproducible).
    max_iter : int, optional
        IPOPT iteration limit per relaxed solve.
    equilibrate : bool, optional
        Power-of-two scaling of ``[M q]`` first (default True).

    Returns
    -------
    BackendResult
        Verified exact solutions, ``complete=False``.  ``Status.SOLVED`` when any
        verified; ``Status.LIMIT_REACHED`` (with the solutions verified so far) when the
        time limit cut the starts short; ``Status.NO_SOLUTION`` (not a proof) when IPOPT
        converged nowhere or found nothing; ``Status.FAILED`` with
        ``info["inaccurate"] = True`` when
        IPOPT converged to points none of which verified.  ``info``: ``starts``,
        ``ipopt`` (return statuses), ``unverified``, ``inaccurate``, ``raw_z`` (the
        converged points before polishing, for error studies).

    Examples
    --------
    >>> import ncopt
    >>> sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]), method="mpcc", starts=4)
    >>> sorted(float(s.z[0]) for s in sols), sols.complete
    ([0.0, 1.0], False)
    """
    eps_end = iv.bounded_number("eps_end", eps_end, 1e-16, 1.0)
    eps_start = iv.bounded_number("eps_start", eps_start, 1e-16, 1e6)
    eps_factor = iv.bounded_number("eps_factor", eps_factor, 1e-6, 0.9)
    if eps_end > eps_start:
        raise OptionError(f"eps_end ({eps_end}) must not exceed eps_start ({eps_start})")
    starts = iv.integer("starts", starts, minimum=1)
    max_iter = iv.integer("max_iter", max_iter, minimum=1)
    seed = iv.integer("seed", seed)
    equilibrate = iv.flag("equilibrate", equilibrate)
    k = lcp.k
    # per start: a target, a converged point and IPOPT's status are kept
    iv.affordable(f"mpcc with starts={starts}", float(starts) * (40.0 * k + 200.0),
                  hint="use fewer starts (each one is an IPOPT homotopy)", error=OptionError)
    deadline = Deadline(time_limit)
    sc = scaling(lcp, balance=equilibrate)
    Ms, qs = np.asarray(sc.M), np.asarray(sc.q)
    if not (np.isfinite(Ms).all() and np.isfinite(qs).all()):
        info = {"starts": 0, "converged": 0, "ipopt": (), "unverified": 0, "inaccurate": False,
                "message": "entries of the exact data lie beyond the float range; IPOPT "
                           "cannot start (use method='enumerate')"}
        return BackendResult(status=Status.of(False, failed=True), solutions=(), complete=False,
                             degenerate=False, info=info)
    solver = _relaxed_solver(Ms, qs, max_iter)
    rng = np.random.default_rng(seed)
    eps_path = []
    eps = float(eps_start)
    while eps > eps_end * (1 + 1e-12):
        eps_path.append(eps)
        eps *= eps_factor
    eps_path.append(float(eps_end))
    scale = max(1.0, float(np.abs(qs).max()))
    cache: dict = {}
    pieces: dict[tuple, object] = {}
    statuses: list[str] = []
    unverified = 0
    converged = 0
    raw: list[np.ndarray] = []
    stopped = False
    try:
        for s in range(starts):
            deadline.check()
            zbar, wbar = _target(s, rng, Ms, qs, scale)
            x = np.concatenate([zbar, wbar])
            status = "not run"
            for eps in eps_path:
                deadline.check()
                res = solver(x0=x, p=np.concatenate([[eps], zbar, wbar]), lbx=0.0,
                             lbg=np.concatenate([np.zeros(k), np.full(k, -np.inf)]),
                             ubg=np.zeros(2 * k))
                status = solver.stats()["return_status"]
                x = np.asarray(res["x"], dtype=float).ravel()
                if status not in _CONVERGED:
                    break
            statuses.append(status)
            if status not in _CONVERGED:
                continue
            converged += 1
            with np.errstate(all="ignore"):
                z = sc.z_from(np.maximum(x[:k], 0.0))  # back to the unscaled variables
            raw.append(z)
            piece = polish(lcp, z, cache=cache, deadline=deadline)  # w from the problem
            if piece is None:
                unverified += 1
                continue
            # a verified (strictly complementary) piece is the only one with its pattern
            key = (("pattern", piece.pattern) if piece.floats is not None
                   else ("z", piece.z))
            pieces.setdefault(key, piece)
    except TimeLimitReached:
        stopped = True
    found = sorted((found_solution(p) for p in pieces.values()), key=lambda f: tuple(f.z))
    continuum = any(p.kind == "continuum" for p in pieces.values())
    info = {"starts": len(statuses), "converged": converged, "ipopt": tuple(statuses),
            "unverified": unverified, "inaccurate": bool(unverified and not found),
            "eps_path": tuple(eps_path), "raw_z": tuple(raw)}
    if stopped:
        info["message"] = (f"time_limit reached after {len(statuses)} of {starts} starts; "
                           "the solutions found so far are reported")
    # as in every method: a time limit that cut the starts short is LIMIT_REACHED, with
    # the solutions verified so far
    status = Status.of(bool(found), stopped=stopped, failed=bool(unverified and not found),
                       continuum=continuum)
    if status is Status.FAILED:
        info["message"] = ("IPOPT converged, but no converged point verified as a solution "
                           "in exact arithmetic")
    degenerate = continuum or any(f.degenerate or f.index == 0 for f in found)
    return BackendResult(status=status, solutions=tuple(found), complete=False,
                         degenerate=bool(degenerate), continuum=continuum, info=info)


def _target(s: int, rng, M: np.ndarray, q: np.ndarray, scale: float):
    """The start's target point: the origin first, then random complementary-looking
    points (each pair has z or w drawn in [0, 2], the other 0)."""
    k = len(q)
    if s == 0:
        return np.zeros(k), np.maximum(q, 0.0)
    pick = rng.random(k) < 0.5
    mag = 2.0 * rng.random(k) * scale
    return np.where(pick, mag, 0.0), np.where(pick, 0.0, mag)


def _relaxed_solver(M: np.ndarray, q: np.ndarray, max_iter: int):
    """IPOPT on the Scholtes relaxation, built once: parameters ``(eps, zbar, wbar)``."""
    import casadi as ca

    k = len(q)
    z = ca.SX.sym("z", k)
    w = ca.SX.sym("w", k)
    p = ca.SX.sym("p", 1 + 2 * k)
    eps, zbar, wbar = p[0], p[1:1 + k], p[1 + k:]
    Mc = ca.DM(M)
    g = ca.vertcat(w - ca.mtimes(Mc, z) - ca.DM(q), z * w - eps)
    f = (ca.sumsqr(z - zbar) + ca.sumsqr(w - wbar)) / max(k, 1)
    opts = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes",
            "ipopt.max_iter": int(max_iter), "ipopt.tol": 1e-12,
            "ipopt.acceptable_tol": 1e-9, "ipopt.mu_strategy": "adaptive",
            # IPOPT relaxes every bound by 1e-8 by default: z w <= eps would become
            # z w <= eps + 1e-8, capping the accuracy of small relaxations.
            "ipopt.bound_relax_factor": 1e-14}
    return ca.nlpsol("ncopt_mpcc", "ipopt", {"x": ca.vertcat(z, w), "p": p, "f": f, "g": g},
                     opts)
