"""Named scalar parameters of a scene: CasADi symbols with defaults and domains.

Every number a scene depends on -- lengths, masses, friction coefficients, loads -- is a
parameter: a CasADi symbol in the scene's expressions, a default value, and a domain
(positive, non-negative) checked at every point a problem is made.  Load parameters
(forces, moments) enter the problem affinely, so load families and sweeps may vary
them cheaply.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from .._common import validate as iv
from ..errors import SceneError

__all__ = ["Parameters"]


class Parameters:
    """Named scalar parameters of a scene: CasADi symbols with defaults and domains.

    Parameters
    ----------
    defaults : mapping of str to float
        Every parameter and its default value.
    positive, nonnegative : sequence of str, optional
        Names whose values must be > 0 (lengths, masses, radii of gyration) or >= 0
        (friction coefficients).
    loads : sequence of str, optional
        Names of applied-load parameters (forces, moments): the loads enter the
        problem affinely, so :func:`ncopt.adversarial_loads` may vary them.

    Examples
    --------
    >>> P = Parameters({"l": 1.0, "mu": 0.3}, positive=["l"], nonnegative=["mu"])
    >>> P["l"]
    SX(l)
    """

    def __init__(self, defaults: Mapping[str, float], *, positive: Sequence[str] = (),
                 nonnegative: Sequence[str] = (), loads: Sequence[str] = (),
                 descriptions: Mapping[str, str] | None = None):
        import casadi as ca

        if not isinstance(defaults, Mapping) or not defaults:
            raise SceneError("defaults must be a non-empty mapping of parameter names to values")
        self._defaults: dict[str, float] = {}
        for name, value in defaults.items():
            if not isinstance(name, str) or not name.isidentifier():
                raise SceneError(f"parameter names must be identifiers, got {name!r}")
            self._defaults[name] = iv.finite_scalar(f"default of parameter {name!r}", value,
                                                    error=SceneError)
        for label, names in (("positive", positive), ("nonnegative", nonnegative),
                             ("loads", loads)):
            for n in names:
                if n not in self._defaults:
                    raise SceneError(f"{label} names unknown parameter {n!r}")
        self.positive = frozenset(positive)
        self.nonnegative = frozenset(nonnegative)
        self.loads = tuple(loads)
        self.descriptions = dict(descriptions or {})
        self._symbols = {n: ca.SX.sym(n) for n in self._defaults}
        self.validate(self._defaults)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self._defaults)

    @property
    def defaults(self) -> dict[str, float]:
        return dict(self._defaults)

    def __getitem__(self, name: str):
        try:
            return self._symbols[name]
        except KeyError:
            raise SceneError(f"unknown parameter {name!r}; "
                             f"known: {', '.join(self.names)}") from None

    def __iter__(self):
        return iter(self._symbols[n] for n in self.names)

    def vector(self):
        """All symbols as one CasADi column, in :attr:`names` order."""
        import casadi as ca

        return ca.vertcat(*[self._symbols[n] for n in self.names])

    def exact_vector(self, values: Mapping[str, object]) -> list:
        """The parameter vector (:attr:`names` order) as the mechanism's exact inputs:
        floats (their exact binary values) and, for a value that no float equals -- an
        int, a :class:`fractions.Fraction` such as 1/3, a ``numpy.longdouble`` --, its
        exact :class:`~fractions.Fraction`, so that the exact data are those of the
        parameters given, not of their nearest floats."""
        full = self.validate(values)
        out = []
        for n in self.names:
            exact = _exact_value(values[n]) if n in values else None
            out.append(exact if exact is not None and exact != full[n] else full[n])
        return out

    def validate(self, values: Mapping[str, object]) -> dict[str, float]:
        """Complete ``values`` with defaults and check names, finiteness and domains."""
        out = dict(self._defaults)
        for name, value in values.items():
            if name not in self._defaults:
                raise SceneError(f"unknown parameter {name!r}; this scene's parameters are "
                                 f"{', '.join(self.names)}")
            out[name] = iv.finite_scalar(f"parameter {name!r}", value, error=SceneError)
        def given(name):  # the domain is checked on the value given, not its float
            exact = _exact_value(values[name]) if name in values else None
            return out[name] if exact is None else exact

        def shown(name):
            exact = _exact_value(values[name]) if name in values else None
            if exact is not None and exact != out[name]:
                text = str(exact)
                return (text if len(text) <= 40 else f"{values[name]!r}"[:40] + "...") \
                    + f" (the float {out[name]!r})"
            return f"{out[name]}"

        for name in self.positive:
            if not (out[name] > 0 and given(name) > 0):
                raise SceneError(f"parameter {name!r} must be positive, got {shown(name)}")
        for name in self.nonnegative:
            if not given(name) >= 0:
                raise SceneError(f"parameter {name!r} must be non-negative, got {shown(name)}")
        for name in values:
            # below the float range, like beyond it: the float 0 would decide the structure
            # (a friction coefficient 1e-400 made a contact frictionless, not sticking)
            if out[name] == 0 and given(name) != 0:
                raise SceneError(f"parameter {name!r} is below the float range: got "
                                 f"{shown(name)}; give 0 or a number the floats can hold")
        return out


def _exact_value(x):
    """The exact value of a number no float may equal (Fraction, int, numpy integers and
    wider floats) as a Fraction; None for floats and what is not such a number."""
    import numbers
    from fractions import Fraction

    import numpy as np

    if isinstance(x, bool | float | np.float64 | np.float32 | np.float16):
        return None
    if isinstance(x, numbers.Rational):
        return Fraction(x)
    if isinstance(x, np.floating) and np.isfinite(x):
        return Fraction(*x.as_integer_ratio())
    return None
