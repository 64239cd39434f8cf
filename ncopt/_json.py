"""Plain JSON-ready data from ncopt's results (one converter for CLI, reports, sweeps)."""

from __future__ import annotations

import math
from collections.abc import Mapping


def plain(x):
    """Mappings, sequences, numpy scalars and arrays as JSON-ready Python objects.

    Non-finite floats become the strings "inf", "-inf", "nan" (JSON has no such numbers).
    """
    if isinstance(x, Mapping):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [plain(v) for v in x]
    if hasattr(x, "tolist"):  # numpy arrays and scalars
        return plain(x.tolist())
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return x
