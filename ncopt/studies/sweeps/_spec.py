"""The specification of a sweep: its grid, what it computes, its chunking, and the
identity (key) that a checkpoint must match."""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..._common import validate as iv
from ..._common.strict_json import plain
from ...errors import OptionError, SceneError

__all__ = ["WHAT", "Spec", "resolve", "grid_values", "canonical", "fingerprint",
           "CHECKPOINT_FORMAT", "BYTES_PER_POINT"]

WHAT = ("certify", "classify", "solve")
#: The layout of a checkpoint directory (manifest and chunk files).
CHECKPOINT_FORMAT = 2


@dataclass(frozen=True)
class Spec:
    """Everything that determines a sweep's dataset (and so its checkpoint key).

    ``fingerprint`` identifies the scene's content: the bytes of its source file and
    the CasADi function of its contact space (what the options produced).
    """

    scene_name: str
    source: tuple | None
    names: tuple[str, ...]
    values: tuple[tuple[float, ...], ...]
    fixed: tuple[tuple[str, float], ...]
    what: str
    chunk_size: int
    fingerprint: str = ""

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.values)

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    @property
    def chunks(self) -> int:
        return -(-self.size // self.chunk_size)

    def bounds(self, i: int) -> tuple[int, int]:
        """Flat grid indices [start, stop) of chunk i."""
        return i * self.chunk_size, min(self.size, (i + 1) * self.chunk_size)

    def document(self) -> dict:
        """Every resolved value the dataset depends on, as canonical JSON data (floats by
        their exact hex form)."""
        from ... import __version__

        return {"format": CHECKPOINT_FORMAT, "version": __version__,
                "scene": self.scene_name, "fingerprint": self.fingerprint,
                "options": None if self.source is None else canonical(self.source[1]),
                "names": list(self.names),
                "values": [[float(v).hex() for v in vs] for vs in self.values],
                "fixed": [[n, float(v).hex()] for n, v in self.fixed], "what": self.what,
                "chunk_size": self.chunk_size}

    def key(self) -> str:
        """Identity of the sweep: what must match for a checkpoint to be reused."""
        return hashlib.sha256(json.dumps(self.document(), sort_keys=True).encode()).hexdigest()

    def describe(self) -> str:
        return (f"scene {self.scene_name}, what={self.what}, grid "
                + ", ".join(f"{n}[{len(v)}]" for n, v in zip(self.names, self.values, strict=True)))

    def points(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """Parameter values at flat grid indices [start, stop), C order."""
        idx = np.unravel_index(np.arange(start, stop), self.shape)
        return {n: np.asarray(v, dtype=float)[i]
                for n, v, i in zip(self.names, self.values, idx, strict=True)}


def canonical(x):
    if isinstance(x, Mapping):
        return {str(k): canonical(v) for k, v in sorted(x.items())}
    if isinstance(x, list | tuple):
        return [canonical(v) for v in x]
    if isinstance(x, float):
        return float(x).hex()
    return plain(x)


def fingerprint(scene) -> str:
    """sha256 of the scene's source file (when it has one) and of its CasADi function
    (the mechanics, or the contact space of a contact-space scene): a checkpoint made
    before the scene file was edited is not reused."""
    h = hashlib.sha256()
    if scene.source is not None:
        path = Path(scene.source[0])
        try:
            h.update(path.read_bytes())
        except OSError as exc:
            raise SceneError(f"scene file {str(path)!r} cannot be read: {exc.strerror}") from None
    h.update(b"\0")
    fn = scene.mechanics_function() or scene.contact_space_function()
    h.update(fn.serialize().encode())
    return h.hexdigest()



def resolve(scene, grid, fixed, what, chunk_size) -> tuple[Spec, object]:
    """Validate the arguments of :func:`sweep` (every one named in its message) and
    resolve them into the sweep's specification."""
    from ...mechanics.scene import Scene
    from ...mechanics.scene_files import load_scene

    if isinstance(scene, str | os.PathLike):
        scene = load_scene(scene)
    if not isinstance(scene, Scene):
        raise SceneError("scene must be an ncopt.Scene or a scene file, "
                         f"got {type(scene).__name__}")
    what = iv.choice("what", what, WHAT)
    if not isinstance(grid, Mapping) or not grid:
        raise OptionError("grid must be a non-empty mapping of parameter names to values, "
                          f"got {grid!r}")
    known = scene.parameter_set.names
    names, values = [], []
    for name, vals in grid.items():
        if name not in known:
            raise OptionError(f"grid names unknown parameter {name!r}; this scene's parameters "
                              f"are {', '.join(known)}")
        names.append(name)
        values.append(grid_values(name, vals))
    if fixed is not None and not isinstance(fixed, Mapping):
        raise OptionError(f"fixed must be None or a mapping of parameter names to values, "
                          f"got {type(fixed).__name__}")
    fixed = dict(fixed or {})
    for name in fixed:
        if name in grid:
            raise OptionError(f"fixed names {name!r}, which is also in grid: a parameter is "
                              "either swept or fixed")
    full_fixed = scene.parameter_set.validate(fixed)
    fixed_items = tuple((n, full_fixed[n]) for n in known if n not in grid)
    if chunk_size is None:
        chunk_size = 250_000 if what != "solve" else 20_000
    chunk_size = iv.integer("chunk_size", chunk_size, minimum=1)
    size = math.prod(len(v) for v in values)
    iv.affordable(f"a sweep of {size:,} points", size * BYTES_PER_POINT[what],
                  hint="use a coarser grid, or split it into several sweeps")
    spec = Spec(scene.name, scene.source, tuple(names), tuple(values), fixed_items, what,
                 chunk_size, fingerprint(scene))
    return spec, scene


#: Memory per grid point of the finished dataset (its arrays about three times over:
#: the chunks, their concatenation, the Dataset), by ``what``.
BYTES_PER_POINT = {"certify": 3 * 8, "classify": 3 * (4 * 12 + 4), "solve": 3 * 9}


def grid_values(name: str, vals) -> tuple[float, ...]:
    """One grid dimension: a number or a 1-D sequence of finite numbers."""
    label = f"grid[{name!r}]"
    if isinstance(vals, Mapping | set | frozenset):
        raise OptionError(f"{label} must be a number or a 1-D sequence of numbers, "
                          f"got {type(vals).__name__}")
    if isinstance(vals, int | float | np.integer | np.floating) and not isinstance(vals, bool):
        vals = [vals]
    arr = iv.real_vector(label, vals, error=OptionError)
    if arr.size == 0:
        raise OptionError(f"{label} must have at least one value")
    return tuple(float(v) for v in arr)

