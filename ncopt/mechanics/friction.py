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

import numpy as np

from ..errors import ProblemError, SceneError

__all__ = ["FrictionLaw", "Breaks", "with_breaks", "checked_laws", "breaks_of"]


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


def _entries(value) -> tuple:
    """A sequence (a tuple, a list, a 1-D array) as a tuple; anything else as one entry."""
    if isinstance(value, tuple | list) or (isinstance(value, np.ndarray) and value.ndim == 1):
        return tuple(value)
    return (value,)


def _is_number(v) -> bool:
    return not hasattr(v, "is_constant")


def _finite(v) -> bool:
    """A finite float (an int or fraction beyond the floats' range is not one: the
    problem's data are floats)."""
    try:
        return math.isfinite(float(v))
    except OverflowError:
        return False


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
        normal, slope = _entries(self.normal), _entries(self.slope)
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
        return cls(normal=_entries(normal), slope=_entries(slope))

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
            if _is_number(v) and not (_finite(v) and v >= 0):
                raise SceneError(f"{owner}: friction law slope[{i}] must be finite "
                                 f"(a float) and >= 0, got {v}")
        if m and _is_number(self.slope[0]) and self.slope[0] == 0:
            raise SceneError(f"{owner}: a friction law with breakpoints needs a positive "
                             "first slope slope[0]")
        for i, v in enumerate(self.normal):
            if _is_number(v) and not (_finite(v) and v > 0):
                raise SceneError(f"{owner}: friction law breakpoint normal[{i}] must be "
                                 f"finite (a float) and > 0, got {v}")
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


# -- the laws in the defining mapping (2.3) ---------------------------------------------
@dataclass(frozen=True)
class Breaks:
    """The breakpoints of load-dependent friction laws (:mod:`ncopt.mechanics.friction`),
    batched like the contact space.

    ``F_j(|N_j|) = mu0_j |N_j| - sum_b drop_b u_b`` with ``u_b = (|N_j| - N_b)_+`` over the
    breakpoints b of contact j.  Each is one pair of (2.3): ``y_b = u_b``,
    ``x_b = u_b - |N_j| + N_b``.

    Attributes
    ----------
    contacts : tuple of int
        The contact of each breakpoint (contact order, then breakpoint order).
    normal, drop, first : (npt, nb) arrays of the number type
        ``N_b``, ``mu_{b-1} - mu_b`` and the contact's first slope ``mu0`` (> 0).
    """

    contacts: tuple
    normal: np.ndarray
    drop: np.ndarray
    first: np.ndarray

    def at(self, pts) -> Breaks:
        return Breaks(self.contacts, self.normal[pts], self.drop[pts], self.first[pts])


def with_breaks(kinds, R, K, Wr, Hr, A1, A2, B, breaks: Breaks, numbers):
    """(2.3) with one more pair per breakpoint of a friction law (:class:`Breaks`).

    Sliding contact j (column t of the reduced H, which carries ``mu0_j sign(v_j)``): its
    friction term ``H_t F(|N|) / mu0`` adds ``-(drop_b / mu0) H_t u_b`` to every
    acceleration row.  Sticking contact j: ``F = lambda - F(|N|)`` adds ``W_F drop_b u_b``
    to the rows and ``-2 drop_b u_b`` to its kappa row.  The breakpoint's own row is
    ``x_b - y_b + |N_j| = N_b`` with ``|N_j| = y_t`` (unilateral) or ``x_t + y_t``
    (bilateral).  A1 stays block triangular with a unit block: invertible iff it was.
    """
    npt, P0 = B.shape
    nR, nb = len(R), len(breaks.contacts)
    P = P0 + nb
    A1n, A2n, Bn = numbers.zeros((npt, P, P)), numbers.zeros((npt, P, P)), numbers.zeros((npt, P))
    A1n[:, :P0, :P0], A2n[:, :P0, :P0], Bn[:, :P0] = A1, A2, B
    one = numbers.eye(1)[0, 0]
    # acceleration rows: the normal rows, then the tangent row (t+) of each sticking contact
    acc = list(range(nR)) + [nR + 2 * u for u in range(len(K))]
    space_row = list(range(nR)) + [nR + u for u in range(len(K))]
    for b, j in enumerate(breaks.contacts):
        col = P0 + b
        t = R.index(j)
        drop = breaks.drop[:, b]
        if j in K:
            u = K.index(j)
            Wf = Wr[:, :, nR + u]
            for a, r in zip(acc, space_row, strict=True):
                A2n[:, a, col] = Wf[:, r] * drop
            A2n[:, nR + 2 * u + 1, col] = -2 * drop
        else:
            rho = drop / breaks.first[:, b]
            for a, r in zip(acc, space_row, strict=True):
                A2n[:, a, col] = -rho * Hr[:, r, t]
        A1n[:, col, col] = one
        A2n[:, col, col] = one
        if kinds[j] == "bilateral":
            A1n[:, col, t] = one
        A2n[:, col, t] = -one
        Bn[:, col] = breaks.normal[:, b]
    return A1n, A2n, Bn


def checked_laws(laws, names, mechanics):
    """Per-contact friction laws, numeric and checked (naming the contact), or None when
    every contact follows Coulomb's law (so H carries the friction, as before)."""
    if laws is None:
        return None
    laws = tuple(laws)
    if len(laws) != len(names):
        raise ProblemError(f"laws must have {len(names)} entries (one per contact), "
                           f"got {len(laws)}")
    out = []
    for name, law in zip(names, laws, strict=True):
        if law is None:
            out.append(None)
            continue
        if not isinstance(law, FrictionLaw) or not law.is_numeric:
            raise SceneError(f"contact {name!r}: laws must hold numeric FrictionLaw values "
                             f"or None, got {law!r}")
        out.append(law.check(f"contact {name!r}"))
    if all(law is None or law.is_constant for law in out):
        return None
    if mechanics is None:
        raise ProblemError("friction laws with breakpoints need a problem with mechanics "
                           "(their loads are the applied forces with the breakpoints fixed)")
    # Coulomb contacts (and one-piece laws) stay None: their friction is all in H
    return tuple(None if law is None or law.is_constant else law for law in out)


def breaks_of(laws, numbers) -> Breaks | None:
    """The :class:`Breaks` of per-contact laws (None entries: Coulomb) in a number type,
    a batch of one; None without a breakpoint."""
    if laws is None:
        return None
    contacts, vals = [], []
    for j, law in enumerate(laws):
        if law is None:
            continue
        for b, Nb in enumerate(law.normal):
            contacts.append(j)
            # the problem's data are floats (H holds float(mu0)): entries as floats
            vals.append(tuple(float(v) for v in (Nb, law.slope[b], law.slope[b + 1],
                                                 law.slope[0])))
    if not contacts:
        return None
    # the drops mu_{b-1} - mu_b in the number type: a float difference rounds (0.4 - 0.1),
    # and the exact data would then carry a last slope the law does not have
    a = numbers.array(np.array(vals, dtype=object).T[:, None, :])
    return Breaks(tuple(contacts), a[0], a[1] - a[2], a[3])
