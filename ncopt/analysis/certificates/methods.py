"""How a verdict of :func:`ncopt.certify` was reached: the one :class:`Method` Enum.

A module of its own so that the results (:mod:`.results`) and their re-check
(:mod:`.verify`) both use it without importing each other.
"""

from __future__ import annotations

from enum import Enum

__all__ = ["Method"]


class Method(Enum):
    """How a verdict was reached (the value is what reports and JSON show).

    The principal-minor criterion (``Criterion.P_MATRIX``) is decided by every value
    but the last; ``PHYSICAL_MODES`` decides the physical criterion
    (``Criterion.PHYSICAL``, sticking contacts) by the modes' cells over the physical
    load space (:mod:`ncopt.analysis.certificates.physical`); ``CONE_MONOTONE`` decides
    it for 3D contacts at rest by the strong monotonicity of De Saxce's map
    (:mod:`ncopt.analysis.certificates.cone_monotone`).
    """

    EXHAUSTIVE = "exhaustive"
    SMALL_MINORS = "small_minors"
    SYMMETRIC_PD = "symmetric_pd"
    H_MATRIX = "h_matrix"
    DIAGONAL_LMI = "diagonal_lmi"
    DECOMPOSED = "decomposed"
    SINGULAR_A1 = "singular_a1"
    NO_PAIRS = "no_pairs"
    NONE = "none"
    PHYSICAL_MODES = "physical_modes"
    CONE_MONOTONE = "cone_monotone"
