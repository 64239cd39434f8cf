"""The physical criterion for problems with 3D contacts at rest (the circular cone).

"One solution for every applied force in the load space" is not a matrix property here:
the cone is not polyhedral, so neither Proposition 1 nor the arrangement of mode systems
(:mod:`.physical`) applies.  What this strategy decides, and how:

* **refuted** (``is_p=False``): the problem's own applied force has a proven count other
  than one physical solution -- none (complete and empty), or several, or a continuum
  whose accelerations are not unique (a static indeterminacy with unique accelerations is
  one motion and does not refute).  ``info["load"]`` is that force Q and
  ``info["count"]`` the count; ``info["solutions"]`` the :class:`ncopt.Solutions`.
* otherwise **undecided** (``is_p=None``) with the reason: a positive claim for every
  force needs a proof this strategy does not have.  For the polyhedral model, certify the
  pyramid's LCP instead (``ncopt.certify(pyramid.mapping)``, exact, Proposition 1 over
  every LCP load, which contains the physical loads: a P-matrix is a sufficient proof
  for the pyramid model).
"""

from __future__ import annotations

import math
import time

__all__ = ["certify_cone"]


def certify_cone(view, *, time_limit=None):
    """The :class:`~ncopt.Certificate` of a view with ``cone`` (module notes)."""
    from ...lcp.view import Criterion
    from ...solvers import solve
    from .methods import Method
    from .results import Certificate

    t0 = time.perf_counter()
    prob = view.cone
    sols = solve(prob, time_limit=time_limit)
    unique_motion = bool(sols.unique and sols.unique.get("accelerations"))
    count = sols.count
    physical = 1 if (count == math.inf and unique_motion) else count
    info = {"criterion": "physical", "load": [float(v) for v in prob.mechanics["Q"]],
            "count": None if count == math.inf else int(count),
            "unique_accelerations": unique_motion, "complete": sols.complete,
            "solutions": sols}
    if sols.complete and physical != 1:
        what = "no solution" if physical == 0 else (
            "a continuum of motions" if count == math.inf else f"{int(count)} solutions")
        return Certificate(problem=view.source, is_p=False, method=Method.NONE, k=0,
                           criterion=Criterion.PHYSICAL,
                           reason=f"the applied force of this problem has {what} (proven "
                                  "complete by the circular-cone solver): not one solution "
                                  "for every applied force", info=info,
                           time=time.perf_counter() - t0)
    why = ("one solution for every applied force is not decided for the circular cone "
           "(no proof strategy; certify the pyramid's LCP for the polyhedral model)")
    if not sols.complete:
        why += "; the problem's own force was not solved completely: " + "; ".join(
            sols.info.get("reasons", [])[:2])
    return Certificate(problem=view.source, is_p=None, method=Method.NONE, k=0, reason=why,
                       criterion=Criterion.PHYSICAL,
                       info=info, time=time.perf_counter() - t0)
