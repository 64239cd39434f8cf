""":meth:`ncopt.Certificate.verify` for problems with 3D contacts at rest (the circular cone).

A module of its own so that the re-check (:mod:`.verify`) does not import the
certificates' maker (:mod:`.cone`, which builds :class:`~ncopt.Certificate`).
"""

from __future__ import annotations

import math

__all__ = ["verify_cone"]


def verify_cone(cert, view, deadline) -> bool:
    """:meth:`ncopt.Certificate.verify` for a view with ``cone``: a True verdict's
    monotonicity proof is re-checked exactly from the problem's data; a False verdict's
    force is solved again (complete, the same count, not one motion); None claims
    nothing (its method is ``NONE``)."""
    from ...solvers import solve
    from ...solvers.cone_route import cone_problem_of
    from .cone_monotone import MonotoneEvidence, check_monotone
    from .methods import Method

    if cert.witness is not None:
        return False
    if cert.is_p is True:
        if cert.method is not Method.CONE_MONOTONE:
            return False
        ev = MonotoneEvidence(**cert.info["monotone"])
        return check_monotone(cone_problem_of(view.cone), ev, deadline.check)
    if cert.method is not Method.NONE:
        return False
    if cert.is_p is None:
        return True
    sols = solve(view.cone.with_forces(cert.info["load"]), time_limit=deadline.remaining())
    unique = bool(sols.unique and sols.unique.get("accelerations"))
    count = None if sols.count == math.inf else int(sols.count)
    return (sols.complete and count == cert.info["count"]
            and (count != 1 if count is not None else not unique))
