"""Friction laws: the magnitude of the friction force as a function of the normal load.

Coulomb's law is ``F = mu |N|``.  Remark 2 of the seed paper notes that "correcting" it
does not remove the singularities and can add some: with a coefficient that falls as the
load grows (its Fig. 2, dash-dot line) the graph of the defining mapping of a single
contact folds twice -- no load is left without a solution, but in a band of loads there
are three.  :class:`FrictionLaw` is the family of laws that keeps the problem piecewise
linear, so that every method of ncopt still finds every solution exactly:

    F(N) = mu_0 N - sum_i (mu_{i-1} - mu_i) (N - N_i)_+ ,   N = |N| >= 0,

continuous, ``F(0) = 0``, slope ``mu_0`` on ``[0, N_1]``, ``mu_1`` on ``[N_1, N_2]``, ...,
``mu_m`` beyond ``N_m``.  The effective coefficient ``F(N) / N`` falls with the load when
the slopes fall.  (A coefficient that is itself linear in N, ``mu(N) = a - b N``, makes F
quadratic in N and the problem no longer piecewise linear; approximate it by chords:
breakpoints on the parabola.)  A constant coefficient is the one-piece law
``FrictionLaw.constant(mu)``.

In the defining mapping (2.3) every breakpoint is one more complementary pair
(:mod:`ncopt.mechanics.reduction`): ``u_i = (N - N_i)_+`` is ``u_i >= 0``,
``w_i = u_i - N + N_i >= 0``, ``u_i w_i = 0``, whose load is the constant ``N_i``.

Validation happens where a law is used: a contact checks its law and names itself in
the error (:meth:`FrictionLaw.check`); entries may be CasADi expressions of a scene's
parameters, checked when the scene is evaluated.

References
----------
Ivanov (2003), Remark 2 and Fig. 2; (2.3) for the pairs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Real

from ..errors import SceneError

__all__ = ["FrictionLaw"]


def _entry(value, what: str):
    """A real number (kept as given, for exact evaluation) or a CasADi expression."""
    if isinstance(value, bool):
        raise SceneError(f"friction law: {what} must be a number or an expression, got {value!r}")
    if isinstance(value, Real):
        return value
    try:
        import flint

        if isinstance(value, flint.fmpq | flint.fmpz):
            return value
    except ImportError:  # pragma: no cover - flint is a dependency
        pass
    import casadi as ca

    if isinstance(value, ca.SX | ca.MX | ca.DM):
        if value.numel() != 1:
            raise SceneError(f"friction law: {what} must be a scalar, got shape {value.shape}")
        return value
    raise SceneError(f"friction law: {what} must be a number or a CasADi expression, "
                     f"got {type(value).__name__}")


def _is_number(v) -> bool:
    return not hasattr(v, "is_constant")


@dataclass(frozen=True)
class FrictionLaw:
    """The friction force magnitude ``F(N)``, continuous and piecewise linear, ``F(0) = 0``.

    Build it with :meth:`constant` or :meth:`piecewise_linear`.

    Attributes
    ----------
    normal : tuple
        The breakpoints ``N_1 < ... < N_m`` (loads, > 0); empty for Coulomb's law.
    slope : tuple
        ``mu_0, ..., mu_m`` (>= 0): the slope of F on each piece.

    Examples
    --------
    A coefficient 2 under light loads, 0.5 beyond N = 1:

    >>> law = FrictionLaw.piecewise_linear(normal=(1.0,), slope=(2.0, 0.5))
    >>> law.force(0.5), law.force(3.0), law.coefficient(3.0)
    (1.0, 3.0, 1.0)
    >>> law.piece(0.5), law.piece(3.0), law.pieces
    (0, 1, 2)
    """

    normal: tuple = ()
    slope: tuple = (0.0,)

    def __post_init__(self):
        normal = self.normal if isinstance(self.normal, tuple | list) else (self.normal,)
        slope = self.slope if isinstance(self.slope, tuple | list) else (self.slope,)
        object.__setattr__(self, "normal", tuple(_entry(v, f"normal[{i}]")
                                                 for i, v in enumerate(normal)))
        object.__setattr__(self, "slope", tuple(_entry(v, f"slope[{i}]")
                                                for i, v in enumerate(slope)))

    @classmethod
    def constant(cls, mu) -> FrictionLaw:
        """Coulomb's law ``F = mu N``: the one-piece law."""
        return cls(normal=(), slope=(mu,))

    @classmethod
    def piecewise_linear(cls, *, normal, slope) -> FrictionLaw:
        """``F`` with slope ``slope[0]`` on ``[0, normal[0]]``, ``slope[i]`` on
        ``[normal[i-1], normal[i]]`` and ``slope[-1]`` beyond ``normal[-1]``.

        ``len(slope) == len(normal) + 1``; breakpoints increasing and positive, slopes
        non-negative (checked by the contact that uses the law, see :meth:`check`).
        """
        return cls(normal=tuple(normal) if isinstance(normal, tuple | list) else (normal,),
                   slope=tuple(slope) if isinstance(slope, tuple | list) else (slope,))

    # -- structure ------------------------------------------------------------------------
    @property
    def pieces(self) -> int:
        """Number of linear pieces (1 for Coulomb's law)."""
        return len(self.slope)

    @property
    def is_constant(self) -> bool:
        """True for Coulomb's law (no breakpoint)."""
        return not self.normal

    @property
    def is_numeric(self) -> bool:
        """True when every entry is a number (no scene parameter)."""
        return all(_is_number(v) for v in self.normal + self.slope)

    def drops(self) -> tuple:
        """``mu_{i-1} - mu_i`` at each breakpoint (positive: the slope falls)."""
        return tuple(self.slope[i] - self.slope[i + 1] for i in range(len(self.normal)))

    def check(self, owner: str = "friction law") -> FrictionLaw:
        """Raise SceneError naming ``owner`` (e.g. ``"contact 'floor'"``) unless the law is
        well formed: one more slope than breakpoints, and for the entries that are numbers,
        finite slopes >= 0 and finite breakpoints > 0 that increase strictly.  A law with
        breakpoints needs a positive first slope (the pairs of its breakpoints are written
        relative to the first piece's friction).  Returns the law."""
        m = len(self.normal)
        if len(self.slope) != m + 1:
            raise SceneError(f"{owner}: a friction law with {m} breakpoint(s) needs {m + 1} "
                             f"slopes (one per piece), got {len(self.slope)}")
        for i, v in enumerate(self.slope):
            if _is_number(v) and not (math.isfinite(float(v)) and v >= 0):
                raise SceneError(f"{owner}: friction law slope[{i}] must be finite and >= 0, "
                                 f"got {v}")
        if m and _is_number(self.slope[0]) and self.slope[0] == 0:
            raise SceneError(f"{owner}: a friction law with breakpoints needs a positive "
                             "first slope slope[0]")
        for i, v in enumerate(self.normal):
            if _is_number(v) and not (math.isfinite(float(v)) and v > 0):
                raise SceneError(f"{owner}: friction law breakpoint normal[{i}] must be "
                                 f"finite and > 0, got {v}")
        for i in range(m - 1):
            a, b = self.normal[i], self.normal[i + 1]
            if _is_number(a) and _is_number(b) and not a < b:
                raise SceneError(f"{owner}: friction law breakpoints must increase strictly, "
                                 f"got normal[{i}] = {a} >= normal[{i + 1}] = {b}")
        return self

    def evaluated(self, values) -> FrictionLaw:
        """The law with numbers in place of expressions: ``values`` maps the flat entries
        (breakpoints, then slopes, as :meth:`expressions` lists them) to floats."""
        values = [float(v) for v in values]
        m = len(self.normal)
        return FrictionLaw(normal=tuple(values[:m]), slope=tuple(values[m:]))

    def expressions(self) -> list:
        """The entries, breakpoints then slopes (numbers or CasADi expressions)."""
        return list(self.normal) + list(self.slope)

    # -- evaluation, generic over the number type (float, Fraction, fmpq) ------------------
    def force(self, N):
        """``F(N)`` for a load ``N >= 0`` (the magnitude |N| of the normal reaction)."""
        F = self.slope[0] * N
        for Ni, d in zip(self.normal, self.drops(), strict=True):
            if N > Ni:
                F = F - d * (N - Ni)
        return F

    def coefficient(self, N):
        """The effective coefficient ``F(N) / N`` (``slope[0]`` at N = 0)."""
        return self.slope[0] if N == 0 else self.force(N) / N

    def piece(self, N) -> int:
        """The piece of ``N >= 0``: i with ``N_i < N <= N_{i+1}`` (0 for ``N <= N_1``)."""
        return sum(1 for Ni in self.normal if N > Ni)
