"""The count spectrum for k <= 2: the sectors between the generators' rays, exactly.

For k = 1 and k = 2 the complementary cones of (3.2) are spanned by the paper's e1',
e2', s1 = -M e1, s2 = -M e2 (Figs 2 and 3); the open sectors between consecutive ray
directions, sorted by polar angle exactly, each with an exact rational interior point,
are the regions of constant count.  :func:`case_k2` names the case a-h of section 3
(the table, with the corrections of the print, is in :mod:`ncopt.analysis.singularities`)
and :func:`classify_k2_batch` classifies many 2 x 2 matrices at once for sweeps.

References
----------
A. P. Ivanov, PMM 67 (2003), section 3, (3.1)-(3.4), Remark 1, Figs 2 and 3.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..lcp.exact import to_fraction
from .cones import ConeSystem, angle_order, integer_direction, scaled_load, sector_point

__all__ = ["Sector", "sectors_of", "rays_of", "case_k2", "classify_k2_batch",
           "solutions_text", "exact_strings", "CASES"]

#: The k = 2 cases of section 3 and the singularity each one is.
CASES = {"a": "fold", "b": "cusp", "c": "fold", "d": "cusp", "e": "fold",
         "f": "double_fold", "g": "fold", "h": "cusp"}


@dataclass(frozen=True, kw_only=True)
class Sector:
    """An open region of the load line (k = 1) or plane (k = 2) with a constant count.

    Attributes
    ----------
    start, end : str
        The bounding rays in the positive (counter-clockwise) direction, e.g. ``"s1"``,
        ``"e2'"``; coincident rays are joined, ``"e1', s1"``.  For k = 1 both are the
        half-line's name, ``"q > 0"`` or ``"q < 0"``.
    start_angle, end_angle : float
        Their polar angles in [0, 2 pi) (``end_angle`` may be smaller: the sector wraps).
    count : int
        Number of solutions of every load inside.
    load : tuple of Fraction
        An exact load inside the sector.
    cones : tuple of tuple of int
        Supports a (0-based) of the complementary cones ``S*(L_j)`` that contain it.
    """

    start: str
    end: str
    start_angle: float
    end_angle: float
    count: int
    load: tuple
    cones: tuple

    def as_dict(self, names=None) -> dict:
        """Strict JSON (:mod:`ncopt._common.strict_json`); ``names``: the contact of every pair."""
        from .._common.strict_json import indexed
        from ..lcp.exact import rounded_vector

        return {"start": self.start, "end": self.end, "start_angle": self.start_angle,
                "end_angle": self.end_angle, "count": int(self.count),
                "load": rounded_vector(self.load), "exact_load": exact_strings(self.load),
                "cones": [indexed(a, names) for a in self.cones]}

    def summary(self) -> str:
        where = self.start if self.start == self.end else f"{self.start} -> {self.end}"
        return f"{where}: {solutions_text(self.count)}"


def solutions_text(count) -> str:
    """``"1 solution"``, ``"3 solutions"``, ``"infinitely many solutions"``."""
    if count == math.inf:
        return "infinitely many solutions"
    return f"{int(count)} solution{'' if count == 1 else 's'}"


def exact_strings(values) -> list | None:
    from .._common.strict_json import exact_vector

    return None if values is None else exact_vector(to_fraction(v) for v in values)


def rays_of(cs: ConeSystem) -> dict[str, tuple[int, ...]]:
    """The paper's e1', e2', s1, s2 (k = 2) as integer vectors (zero ones left out)."""
    pre = "e" if cs.space == "q" else "a"
    out = {}
    for i in range(cs.k):
        if any(cs.gx[i]):
            out[f"{pre}{i + 1}'" if cs.space == "q" else f"A1 e{i + 1}"] = cs.gx[i]
    for i in range(cs.k):
        if any(cs.gy[i]):
            out[f"s{i + 1}"] = cs.gy[i]
    return out


def sectors_of(cs: ConeSystem) -> tuple[Sector, ...]:
    """Exact sectors with counts for k = 1 (half-lines) and k = 2 (Fig. 3)."""
    if cs.k == 1:
        out = []
        for name, q in (("q > 0", (1,)), ("q < 0", (-1,))):
            name = name.replace("q", "B") if cs.space == "B" else name
            count, _, masks = cs.generic_count(q)
            angle = 0.0 if q[0] > 0 else math.pi
            out.append(Sector(start=name, end=name, start_angle=angle, end_angle=angle,
                              count=count, load=(Fraction(q[0]),),
                              cones=tuple(cs.members(m) for m in masks)))
        return tuple(out)
    dirs: dict[tuple[int, ...], list[str]] = {}
    for name, v in rays_of(cs).items():
        dirs.setdefault(_canonical_direction(v), []).append(name)
    order = sorted(dirs, key=functools.cmp_to_key(angle_order))
    n = len(order)
    out = []
    for t in range(max(n, 1)):
        u, v = (order[t], order[(t + 1) % n]) if n else (None, None)
        point = sector_point(u, v, n)
        count, _, masks = cs.generic_count(point)
        out.append(Sector(start=", ".join(dirs[u]) if u else "",
                          end=", ".join(dirs[v]) if v else "", start_angle=_polar(u),
                          end_angle=_polar(v), count=count,
                          load=scaled_load(integer_direction(point)),
                          cones=tuple(cs.members(m) for m in masks)))
    return tuple(out)


def _canonical_direction(v):
    g = math.gcd(*v)
    return tuple(x // g for x in v)


def _polar(v) -> float:
    if v is None:
        return 0.0
    from fractions import Fraction

    big = max(abs(v[0]), abs(v[1])) or 1  # exact directions may exceed the float range
    return math.atan2(float(Fraction(v[1], big)), float(Fraction(v[0], big))) % (2 * math.pi)


# -- the k = 2 cases -----------------------------------------------------------------------
def case_k2(M) -> str | None:
    """The letter of section 3 for a nondegenerate, non-P 2 x 2 matrix (exact entries)."""
    a, b, c, d = M[0][0], M[0][1], M[1][0], M[1][1]
    det = a * d - b * c
    if a > 0 and d > 0:
        if det > 0:
            return None  # (3.1): regular
        return "a" if b < 0 else "b"  # det < 0 => a12 a21 > a11 a22 > 0
    if a < 0 and d < 0:
        if det > 0:
            return "f"
        return "g" if b < 0 else "h"  # det < 0 => a12 a21 > 0 (the print's g is misprinted)
    if det < 0:
        return "e"
    off = b if a < 0 else c  # Remark 1: a22 < 0 < a11 interchanges a12 and a21
    return "c" if off < 0 else "d"


#: The letters of section 3 by integer code (0: regular), and whether the letter is
#: decided by an off-diagonal entry's sign (so that entry must not be doubtful).
_LETTERS = np.array(["", "a", "b", "c", "d", "e", "f", "g", "h"], dtype="<U1")
_USES_OFF = np.array([False, True, True, True, True, False, False, True, True])


def classify_k2_batch(M, *, margin: float = 1e-8):
    """Kind and case for many 2 x 2 matrices at once (the sign rules of :func:`case_k2`).

    With ``a = a11``, ``d = a22``: a, d > 0 and det < 0 give a (a12 < 0) or b; a, d < 0
    give f (det > 0), g (a12 < 0) or h; mixed signs give e (det < 0), else c or d by the
    sign of the off-diagonal entry of Remark 1 (a21 when a > 0, a12 when a < 0).

    Parameters
    ----------
    M : (n, 2, 2) ndarray, or ``[[a11, a12], [a21, a22]]`` of (n,) arrays
        Matrices A* in floating point (a sweep hands over the entries, which it has).
    margin : float
        A sign is trusted only when the quantity exceeds ``margin`` times its scale
        (the largest entry for entries, ``|a11 a22| + |a12 a21|`` for the determinant).

    Returns
    -------
    kind : (n,) str array
    case : (n,) str array ("" for regular)
    doubtful : (n,) bool array
        Points whose signs are within the margin (zero minors, i.e. degenerate
        problems, among them): decide those with :func:`classify`, exactly.
    """
    if isinstance(M, list):
        (a, b), (c, d) = M
    else:
        a, b, c, d = M[:, 0, 0], M[:, 0, 1], M[:, 1, 0], M[:, 1, 1]
    abs_a, abs_d = np.abs(a), np.abs(d)
    scale = np.maximum(np.maximum(abs_a, np.abs(b)), np.maximum(np.abs(c), abs_d))
    if np.any((scale > 2.0 ** 500) | (scale < 2.0 ** -500)):
        # a positive power of two changes no sign: without it a d - b c overflows
        # (inf - inf = nan: "regular", not doubtful) or underflows near the float range
        e = np.frexp(scale)[1]
        a, b, c, d = (np.ldexp(x, -e) for x in (a, b, c, d))
        abs_a, abs_d = np.abs(a), np.abs(d)
        scale = np.ldexp(scale, -e)
    ad, bc = a * d, b * c
    det = ad - bc
    tol = margin * np.maximum(scale, np.finfo(float).tiny)
    doubtful = (abs_a <= tol) | (abs_d <= tol) | (np.abs(det) <= margin * (np.abs(ad) + np.abs(bc)))
    pos_a = a > 0
    both_pos, both_neg = pos_a & (d > 0), (a < 0) & (d < 0)
    mixed = ~(both_pos | both_neg)
    off = np.where(mixed & pos_a, c, b)  # Remark 1: a22 < 0 < a11 swaps a12 and a21
    # the letter's code as int8 arithmetic on the signs (branch-free: masked writes on
    # data of mixed signs cost ten times an arithmetic pass, and sweeps call this on
    # millions of points)
    i8 = np.int8
    nd, pd = (det < 0).view(i8), (det > 0).view(i8)
    nb, no = (b < 0).view(i8), (off < 0).view(i8)
    code = both_pos.view(i8) * (nd * (2 - nb)) \
        + both_neg.view(i8) * (pd * 6 + nd * (8 - nb)) \
        + mixed.view(i8) * (nd * 5 + pd * (4 - no))
    doubtful |= _USES_OFF[code] & (np.abs(off) <= tol)
    kinds = np.array(["regular"] + [CASES[x] for x in _LETTERS[1:]], dtype="<U11")
    return kinds[code], _LETTERS[code], doubtful
