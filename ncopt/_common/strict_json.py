"""Strict JSON from ncopt's results: the one convention every ``as_dict()`` follows.

The convention
--------------
* Strict JSON: no NaN or Infinity.  A float that is not finite becomes ``null``, and
  the result says why in a sibling field (e.g. ``"count": null, "continuum": true``;
  an exact value beyond the float range keeps its exact string beside the ``null``).
* ``null`` for "none", never a sentinel (-1, "", 0).
* Exact rationals as strings ``"p/q"`` (or ``"p"``) in fields named ``exact_*``;
  their float roundings, when useful, in the field without the prefix.
* Indices are 0-based, always next to the contact names:
  ``"index_set": [0, 1], "contacts": ["upper", "lower"]`` (``"contacts": null`` for a
  plain LCP or mapping, whose pairs have no names).
* Enums as their ``.value``; tuples as lists; mappings with string keys.

:func:`plain` converts a structure built from these pieces; :func:`exact` and
:func:`exact_vector` give the rational strings; :func:`indexed` pairs indices with
names.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from fractions import Fraction

__all__ = ["plain", "exact", "exact_vector", "indexed", "finite_or_none", "dumps"]


def plain(x):
    """Mappings, sequences, numpy scalars and arrays, Enums and Fractions as strict JSON.

    Non-finite floats become None (strict JSON has no NaN or Infinity); a Fraction
    becomes its ``"p/q"`` string; an Enum its value.
    """
    if isinstance(x, Mapping):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, list | tuple | set | frozenset):
        return [plain(v) for v in x]
    if isinstance(x, enum.Enum):
        return plain(x.value)
    if isinstance(x, Fraction):
        return exact(x)
    if hasattr(x, "p") and hasattr(x, "q") and type(x).__name__ == "fmpq":
        return exact(x)
    if hasattr(x, "tolist"):  # numpy arrays and scalars
        return plain(x.tolist())
    if isinstance(x, float):
        return finite_or_none(x)
    return x


def finite_or_none(x) -> float | None:
    """A float, or None when it is NaN or infinite (or None already)."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def exact(v) -> str | None:
    """An exact rational (Fraction, fmpq, int) as ``"p/q"`` (``"p"`` for integers)."""
    if v is None:
        return None
    if isinstance(v, int):
        return str(v)
    if isinstance(v, Fraction):
        return str(v)
    p, q = int(v.p), int(v.q)  # fmpq
    return str(Fraction(p, q))


def exact_vector(values) -> list[str] | None:
    return None if values is None else [exact(v) for v in values]


def indexed(index_set, names) -> dict:
    """``{"index_set": [...], "contacts": [...] or None}`` for 0-based pair indices."""
    idx = [int(i) for i in index_set]
    return {"index_set": idx,
            "contacts": None if names is None else [str(names[i]) for i in idx]}


def dumps(obj, **kw) -> str:
    """``json.dumps`` refusing NaN/Infinity (the data must already be :func:`plain`)."""
    import json

    return json.dumps(plain(obj), allow_nan=False, **kw)
