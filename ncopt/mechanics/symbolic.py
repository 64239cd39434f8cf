"""CasADi SX helpers shared by the scene modules: conversion and symbol checks.

Every function names the argument it checks, so that a scene's error says which
expression is wrong.
"""

from __future__ import annotations

import numpy as np

from ..errors import SceneError

__all__ = ["as_sx", "as_column", "check_symbols", "constant_values"]


def as_sx(value, what: str):
    """``value`` as a CasADi SX expression (numbers become constants; MX is refused)."""
    import casadi as ca

    if isinstance(value, ca.SX):
        return value
    if isinstance(value, ca.MX):
        raise SceneError(f"{what} must be a CasADi SX expression or a number, got MX")
    try:
        return ca.SX(value)
    except (NotImplementedError, TypeError, RuntimeError):
        raise SceneError(f"{what} must be a CasADi SX expression or a number, "
                         f"got {type(value).__name__}") from None


def as_column(value, what: str):
    """A CasADi SX column from a sequence of numbers/expressions or an SX vector."""
    import casadi as ca

    if isinstance(value, list | tuple):
        if not value:
            raise SceneError(f"{what} must not be empty")
        col = ca.vertcat(*[as_sx(v, what) for v in value])
    else:
        col = as_sx(value, what)
    if col.numel() and 1 not in col.shape:
        raise SceneError(f"{what} must be a vector, got shape {col.shape}")
    return ca.reshape(col, col.numel(), 1)


def constant_values(expr) -> np.ndarray:
    """The entries of a constant SX expression, flattened (column-major)."""
    import casadi as ca

    return np.array(ca.evalf(expr), dtype=float).reshape(-1, order="F")


def check_symbols(expr, allowed, what: str) -> None:
    """Refuse an expression that depends on symbols outside ``allowed``."""
    import casadi as ca

    names = {s.name() for s in allowed}
    extra = [s.name() for s in ca.symvar(expr) if s.name() not in names]
    if extra:
        raise SceneError(f"{what} depends on unknown symbols {sorted(set(extra))}")
