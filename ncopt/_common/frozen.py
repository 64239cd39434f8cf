"""A read-only mapping for frozen results that, unlike ``types.MappingProxyType``, pickles
(results cross process boundaries in user code: multiprocessing pools, Dask)."""

from __future__ import annotations

from collections.abc import Iterator, Mapping


class FrozenMapping(Mapping):
    """A read-only copy of a mapping: lookups, iteration and ``==`` like a dict, no
    assignment, and pickling by value."""

    __slots__ = ("_data",)

    def __init__(self, data: Mapping | None = None):
        object.__setattr__(self, "_data", dict(data or {}))

    def __getitem__(self, key):
        return self._data[key]

    def __iter__(self) -> Iterator:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __setattr__(self, name, value):
        raise AttributeError("a FrozenMapping is read-only")

    def __repr__(self) -> str:
        return repr(self._data)

    def __reduce__(self):
        return FrozenMapping, (self._data,)

    def copy(self) -> dict:
        """A plain dict with the same items (as ``MappingProxyType.copy``)."""
        return dict(self._data)

    def __or__(self, other):
        return {**self._data, **other} if isinstance(other, Mapping) else NotImplemented
