"""The physical criterion for problems with 3D contacts at rest (the circular cone).

"One solution for every applied force in the load space" is not a matrix property here:
the cone is not polyhedral, so neither Proposition 1 nor the arrangement of mode systems
(:mod:`.physical`) applies.  What this strategy decides, and how, in order:

* **proven** (``is_p=True``, ``Method.CONE_MONOTONE``): De Saxce's modified velocity is
  strongly monotone on the product of the contacts' cones -- an exact rational matrix
  S, built from the exact W, H and rational weights, has positive LDL^T pivots
  (:mod:`.cone_monotone`, which derives it).  Then the variational inequality of the
  contact law has exactly one solution for every applied force (every Q, hence every
  load space).  ``info["monotone"]`` holds the weights, the eps of Young's inequality
  and the pivots, re-checked by :meth:`ncopt.Certificate.verify` (:mod:`.cone_verify`).
  When the normal accelerations do not depend on the friction (``W_NT = 0`` exactly)
  the problem splits into a normal problem and a friction problem given N, each proven
  uniquely solvable the same way (``kind="decoupled"``, for every mu).  The condition is
  **sufficient, not necessary**: a problem that fails it may still have one solution
  for every force (a particle on a plane with mu >= 2; a static indeterminacy with
  unique accelerations).
* **refuted** (``is_p=False``): the problem's own applied force has a proven count other
  than one physical solution -- none (complete and empty), or several, or a continuum
  whose accelerations are not unique (a static indeterminacy with unique accelerations is
  one motion and does not refute).  ``info["load"]`` is that force Q and
  ``info["count"]`` the count; ``info["solutions"]`` the :class:`ncopt.Solutions`.
* otherwise **undecided** (``is_p=None``) with the reason (why the monotonicity proof
  does not apply or fails, and what the problem's own force gave).  For the polyhedral
  model, certify the pyramid's LCP instead (``ncopt.certify(pyramid.mapping)``).
"""

from __future__ import annotations

import math
import time

__all__ = ["certify_cone", "monotone_proof"]


def monotone_proof(view, deadline):
    """``(MonotoneEvidence, None)`` or ``(None, reason)`` for a view with ``cone``
    (:func:`.cone_monotone.find_monotone` on its exact contact-space data, remembered
    with the solver's decisions by :func:`ncopt.solvers.cone_uniqueness.uniqueness_proof`:
    the proof does not depend on the force, so a solve that ran first decided it)."""
    from ..._common.deadline import TimeLimitReached
    from ...solvers.cone_route import cone_problem_of
    from ...solvers.cone_uniqueness import uniqueness_proof

    try:
        return uniqueness_proof(cone_problem_of(view.cone), deadline)
    except TimeLimitReached:
        return None, (f"the time limit of {deadline.time_limit:g} s passed before the "
                      "monotonicity proof was decided")


def certify_cone(view, *, time_limit=None):
    """The :class:`~ncopt.Certificate` of a view with ``cone`` (module notes)."""
    from ..._common.deadline import Deadline
    from ...lcp.view import Criterion
    from ...solvers import solve
    from .methods import Method
    from .results import Certificate

    t0 = time.perf_counter()
    deadline = Deadline(time_limit)
    prob = view.cone
    evidence, not_monotone = monotone_proof(view, deadline)
    if evidence is not None:
        return Certificate(
            problem=view.source, is_p=True, method=Method.CONE_MONOTONE, k=0,
            criterion=Criterion.PHYSICAL,
            reason=evidence.statement() + ": exactly one solution for every applied force",
            info={"criterion": "physical", "monotone": evidence.as_dict()},
            time=time.perf_counter() - t0)
    sols = solve(prob, time_limit=deadline.remaining())
    unique_motion = bool(sols.unique and sols.unique.get("accelerations"))
    count = sols.count
    physical = 1 if (count == math.inf and unique_motion) else count
    info = {"criterion": "physical", "load": [float(v) for v in prob.mechanics["Q"]],
            "count": None if count == math.inf else int(count),
            "unique_accelerations": unique_motion, "complete": sols.complete,
            "solutions": sols, "not_monotone": not_monotone}
    if sols.complete and physical != 1:
        what = "no solution" if physical == 0 else (
            "a continuum of motions" if count == math.inf else f"{int(count)} solutions")
        return Certificate(problem=view.source, is_p=False, method=Method.NONE, k=0,
                           criterion=Criterion.PHYSICAL,
                           reason=f"the applied force of this problem has {what} (proven "
                                  "complete by the circular-cone solver): not one solution "
                                  "for every applied force", info=info,
                           time=time.perf_counter() - t0)
    why = ("one solution for every applied force is not decided for the circular cone: "
           f"the sufficient strong-monotonicity condition is not met ({not_monotone}); "
           "this force has " + (f"{physical} motion" if sols.complete else "an unproven count")
           + " (for the polyhedral model certify the pyramid's LCP)")
    if not sols.complete:
        why += "; the problem's own force was not solved completely: " + "; ".join(
            sols.info.get("reasons", [])[:2])
    return Certificate(problem=view.source, is_p=None, method=Method.NONE, k=0, reason=why,
                       criterion=Criterion.PHYSICAL,
                       info=info, time=time.perf_counter() - t0)
