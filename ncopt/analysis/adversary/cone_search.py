"""Adversarial applied forces for problems with 3D contacts at rest (the circular cone).

The circular cone has no complementary cones to enumerate and no LCP load space, so the
exact cell search of :func:`ncopt.analysis.adversary.adversarial_loads` does not apply.
What this search does, and what it proves:

* it samples applied generalized forces Q -- every force (random unit directions, seeded)
  or, with ``vary``, the load parameters' family ``Q = Q0 + sum t_i dQ/dt_i`` -- and
  solves each with the circular-cone solver within a share of ``time_limit``;
* a sampled force whose count is **proven** (``complete``) and is not one motion -- no
  solution, several, or a continuum whose accelerations differ -- is a witness: it
  refutes "one solution for every applied force" and is re-checkable
  (:meth:`AdversarialLoad.verify` solves it again; ``search="samples"``);
* nothing is claimed about the forces not sampled: ``counts`` is None (not the exact
  spectrum), ``counts_lower`` the counts seen with proofs, ``margin`` 0 (no ball of
  forces with the same count is proven).
"""

from __future__ import annotations

import math
import time
from fractions import Fraction

import numpy as np

from ...errors import ProblemError

__all__ = ["adversarial_cone", "physical_count"]


def physical_count(sols):
    """The number of motions: a continuum with unique accelerations is one."""
    if sols.count == math.inf:
        return 1 if (sols.unique or {}).get("accelerations") else math.inf
    return sols.count


def adversarial_cone(view, vary=None, *, time_limit=None, samples: int = 16, seed: int = 0,
                     load_type, result_type):
    """:func:`ncopt.adversarial_loads` of a view with ``cone`` (module notes); the result
    types are the package's (``load_type``: AdversarialLoad, ``result_type``:
    AdversarialLoads), passed in so that this module does not import the package."""
    from ...solvers import solve

    prob = view.cone
    m = prob.mechanics
    Q0 = np.asarray(m["Q"], dtype=float)
    n = Q0.shape[0]
    if vary is not None:
        vary = [vary] if isinstance(vary, str) else list(vary)
        missing = [v for v in vary if v not in prob.load_forces]
        if missing:
            raise ProblemError(f"vary names {missing[0]!r}, which is not a load parameter of "
                               f"this scene; its loads: {', '.join(prob.load_forces) or 'none'}")
        D = np.column_stack([prob.load_forces[v] for v in vary])
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    scale = max(1.0, float(np.linalg.norm(Q0)))
    seen, best, empty, notes, cut = set(), None, None, [], 0
    for i in range(samples):
        left = None if time_limit is None else time_limit - (time.perf_counter() - t0)
        if left is not None and left <= 0:
            notes.append(f"the time limit stopped the search after {i} of {samples} forces")
            break
        if vary is None:
            d = rng.standard_normal(n)
            Q = scale * d / np.linalg.norm(d)
        else:
            Q = Q0 + D @ (scale * rng.standard_normal(D.shape[1]))
        loads = None if vary is None else dict(zip(vary, (Q - Q0) @ np.linalg.pinv(D).T,
                                                   strict=True))
        sols = solve(prob.with_forces(Q), time_limit=None if left is None
                     else left / (samples - i))
        if not sols.complete:
            cut += 1
            continue
        count = physical_count(sols)
        seen.add(count)
        if count == 1:
            continue
        load = load_type(
            kind="no_solution" if count == 0 else "multiple", q=Q / np.linalg.norm(Q),
            exact=tuple(Fraction(float(v)) for v in Q), count=count, margin=0.0,
            solutions=sols, loads=loads, optimal=False, search="samples")
        if count == 0 and empty is None:
            empty = load
        elif count != 0 and (best is None or count > best.count):
            best = load
    if cut:
        notes.append(f"{cut} sampled forces were not solved completely (combinations beyond "
                     "max_slipping, or the time limit): their counts are unknown")
    notes.append("circular cone: sampled applied forces, counts proven per force; no claim "
                 "for the forces not sampled (margins 0: no ball is proven)")
    return result_type(multiple=best, no_solution=empty, counts=None, family=None, space="Q",
                       notes=tuple(notes), counts_exact=False,
                       counts_lower=tuple(sorted(c for c in seen if c != math.inf)),
                       pair_names=tuple(prob.contact_names))
