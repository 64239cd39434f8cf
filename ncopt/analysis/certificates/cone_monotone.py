"""One solution for every applied force with 3D contacts at rest: the strong-monotonicity proof.

The maths (De Saxce's variational inequality, the exact matrix S and its LDL^T pivots, the
weights' LMI, the decoupled case ``W_NT = 0``) and the one implementation are in
:mod:`ncopt.solvers.cone_uniqueness`: the circular-cone solver uses the same proof to stop
at its first verified solution, and the solvers layer may not import this one.  This
module is the name ``ncopt.certify`` (method ``cone_monotone``) and its re-check use.
"""

from __future__ import annotations

from ...solvers.cone_uniqueness import (
    DIGITS,
    MonotoneEvidence,
    check_monotone,
    decoupled_pivots,
    effective_matrix,
    find_monotone,
    ldl_pivots,
    monotone_matrix,
)

__all__ = ["MonotoneEvidence", "monotone_matrix", "ldl_pivots", "find_monotone",
           "check_monotone", "effective_matrix", "decoupled_pivots", "DIGITS"]
