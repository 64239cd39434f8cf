"""Values computed on first use, and the constructors of the results' hot paths.

A method that verified a solution in floats (a verified strictly complementary pattern
determines the exact solution) hands its exact values over unevaluated: a
:class:`Deferred`, or one :data:`LAZY_RECORD` tuple for several fields, which the
fields' :class:`LazyField` descriptors compute on first read.  :func:`assembler`
builds the frozen result dataclasses of :mod:`ncopt.solvers.results` without running
their ``__init__`` (Lemke's lean path: a few microseconds per solve in all).
"""

from __future__ import annotations

import dataclasses

__all__ = ["Deferred", "LAZY_RECORD", "LazyField", "PendingField", "resolve_record",
           "resolve_pending", "assembler"]


class Deferred:
    """A value computed on first use, ``fn(*args)``, then kept.

    A method that verified a solution without rational arithmetic (a verified
    strictly complementary pattern determines the exact solution uniquely) hands the
    exact values over as a Deferred: they are computed only if someone asks.
    """

    __slots__ = ("_fn", "_args", "_value")

    def __init__(self, fn, args: tuple = ()):
        # (arguments rather than a closure: a third cheaper on Lemke's lean path)
        self._fn, self._args, self._value = fn, args, None

    def get(self):
        if self._fn is not None:
            self._value = self._fn(*self._args)
            self._fn = self._args = None  # (the inputs are no longer held)
        return self._value

    def __repr__(self) -> str:
        return f"{type(self).__name__}({'computed' if self._fn is None else 'pending'})"

    def __reduce__(self):
        # a pickled result carries the value (computed now), not the closure
        return _computed, (self.get(), type(self))


def _computed(value, cls=None) -> Deferred:
    d = (cls or Deferred)(None)
    d._value = value
    return d


#: The key of a solution's ``__dict__`` that holds one deferred record ``(fn, *args)``:
#: ``fn(*args)`` is a tuple whose entry ``part`` each :class:`LazyField` with that part
#: reads (``exact``, ``exact_w`` and ``index`` of a float-verified solution: one plain
#: tuple per solve, no object).  Computed on first read of any of them, then stored in
#: their slots, the record dropped.
LAZY_RECORD = "_lazy_record"


class LazyField:
    """Data descriptor of a frozen dataclass field whose value may be a :class:`Deferred`
    (resolved, and stored, on first read); ``part``: the entry this field reads of the
    object's :data:`LAZY_RECORD` when its own slot is empty."""

    def __init__(self, name: str, part: int | None = None):
        self.slot = "_lazy_" + name
        self.part = part

    def __get__(self, obj, owner=None):
        if obj is None:
            return None  # the field's default
        d = obj.__dict__
        v = d.get(self.slot)
        if v is None:
            if self.part is not None and LAZY_RECORD in d:
                return resolve_record(obj)[self.part]
            return None
        if isinstance(v, Deferred):
            v = d[self.slot] = v.get()
        return v

    def __set__(self, obj, value):
        obj.__dict__[self.slot] = value

    @staticmethod
    def pending(obj, name: str) -> Deferred | None:
        """The :class:`Deferred` behind field ``name`` of ``obj`` if not yet computed."""
        d = obj.__dict__
        v = d.get("_lazy_" + name)
        if isinstance(v, Deferred):
            return v
        if v is None and LAZY_RECORD in d and getattr(
                type(obj).__dict__.get(name), "part", None) is not None:
            return Deferred(getattr, (obj, name))
        return None


def resolve_record(obj) -> tuple:
    """Compute the :data:`LAZY_RECORD` of ``obj`` (if it still has one) into the slots of
    its parts; the values by part."""
    d = obj.__dict__
    rec = d.get(LAZY_RECORD)
    parts = _record_parts(type(obj))
    if rec is None:
        return tuple(d.get(slot) for slot, _ in sorted(parts, key=lambda sp: sp[1]))
    values = rec[0](*rec[1:])
    for slot, part in parts:
        d[slot] = values[part]
    d.pop(LAZY_RECORD, None)
    return values


class PendingField:
    """Non-data descriptor of a frozen dataclass field that a hot path may leave pending:
    ``(fn, *args)`` under the key ``key`` of the object's ``__dict__`` (Lemke's lean
    path: the ``solutions`` of a :class:`~ncopt.solvers.results.Solutions`, whose
    :class:`~ncopt.solvers.results.Solution` is then built only if someone reads it).
    The first read computes ``fn(*args)``, stores it as the field's value and drops the
    record; from then on the instance's value shadows this descriptor (a plain read).
    Set on the class after the dataclass is made (its ``__init__`` stores the field as
    usual, which also shadows it).
    """

    def __init__(self, name: str, key: str):
        self.name, self.key = name, key

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        d = obj.__dict__
        rec = d.get(self.key)
        if rec is None:
            if self.name in d:  # (computed by another thread meanwhile)
                return d[self.name]
            raise AttributeError(self.name)
        value = d.setdefault(self.name, rec[0](*rec[1:]))
        d.pop(self.key, None)
        return value


def resolve_pending(obj) -> None:
    """Compute every pending field of ``obj`` (:class:`PendingField`), e.g. before it is
    pickled or copied (the values travel, not the function and its arguments)."""
    for name, key in _pending_fields(type(obj)):
        if key in obj.__dict__:
            getattr(obj, name)


def _pending_fields(cls) -> tuple:
    """``((name, key), ...)`` of the :class:`PendingField` attributes of ``cls``."""
    return tuple((v.name, v.key) for c in reversed(cls.__mro__) for v in vars(c).values()
                 if isinstance(v, PendingField))


_PARTS: dict = {}


def _record_parts(cls) -> tuple:
    """``((slot, part), ...)`` of the record parts of ``cls``'s lazy fields."""
    parts = _PARTS.get(cls)
    if parts is None:
        parts = _PARTS[cls] = tuple(
            (v.slot, v.part) for c in reversed(cls.__mro__) for v in vars(c).values()
            if isinstance(v, LazyField) and v.part is not None)
    return parts


_SPECS: dict = {}


def assembler(cls, *names, one: tuple | None = None):
    """A constructor of the frozen dataclass ``cls`` (a result type of
    :mod:`ncopt.solvers.results`) that takes the fields ``names`` positionally, gives the
    others their defaults and does not run ``__init__``.  ``names`` may include
    :data:`LAZY_RECORD` for a class with record parts (a ``(fn, *args)`` tuple its lazy
    fields with a ``part`` read).
    ``one=(field, inner_cls, *inner_names)``: field ``field`` is a 1-tuple of an
    ``inner_cls`` assembled from the arguments after those of ``names`` (a
    :class:`Solutions` of one :class:`Solution`, in one call).  The key of a
    :class:`PendingField` may stand for its field (its ``(fn, *args)`` record).

    For hot paths (``solve(lcp, method="lemke")``: a few microseconds in all) whose
    values are already what ``__init__`` would store; these classes have no
    ``__post_init__``.  Lazy fields (:class:`LazyField`) are stored in their slot, as
    ``__init__`` does; a default the class holds (an empty lazy slot reads None) is not.

    Examples
    --------
    >>> import numpy as np
    >>> from ncopt import Solution
    >>> make = assembler(Solution, "z", "w", "index")
    >>> make(np.zeros(1), np.ones(1), 1).exact is None
    True
    """
    scope = {"new": object.__new__}
    given = list(names)
    if one is not None:
        field_name, inner, *inner_names = one
        given.append(field_name)
    body = _stores(cls, given, "obj",
                   [f"v{i}" for i in range(len(names))] + ["(sub,)"] * (one is not None), scope)
    args = [f"v{i}" for i in range(len(names))]
    if one is not None:
        args += [f"u{i}" for i in range(len(inner_names))]
        body = _stores(inner, inner_names, "sub", args[len(names):], scope) + body
    # the constructor's source, generated once (as dataclasses generates __init__): one
    # store per field, a third of the cost of a loop over the names
    exec(f"def build({', '.join(args)}):\n    " + "\n    ".join(body)
         + "\n    return obj", scope)  # noqa: S102 - field names
    return scope["build"]


def _stores(cls, names, var, values, scope) -> list[str]:
    """The source lines that make ``var``, a ``cls`` with fields ``names`` set to the
    expressions ``values`` and the others to their defaults (:func:`assembler`)."""
    stored, lazy, factories, fields, optional = _spec(cls)
    unknown = [n for n in names if n not in fields]
    missing = sorted(fields - set(names) - optional)
    if unknown or missing:
        raise TypeError(f"{cls.__name__}: unknown fields {unknown}, missing {missing}")
    made = [(n, f) for n, f in factories if n not in names]
    scope.update({f"{var}_cls": cls, f"{var}_defaults": stored,
                  **{f"{var}_made{i}": f for i, (_, f) in enumerate(made)}})
    body = [f"{var} = new({var}_cls)", f"d = {var}.__dict__"]
    if set(stored) - {lazy.get(n, n) for n in names}:
        body.append(f"d.update({var}_defaults)")
    body += [f"d[{lazy.get(n, n)!r}] = {v}" for n, v in zip(names, values, strict=True)]
    body += [f"d[{n!r}] = {var}_made{i}()" for i, (n, _) in enumerate(made)]
    return body


def _spec(cls):
    if cls in _SPECS:
        return _SPECS[cls]
    fields = dataclasses.fields(cls)
    stored, lazy = {}, {}  # (a lazy field's default is None, what its empty slot reads)
    for f in fields:
        held = cls.__dict__.get(f.name, dataclasses.MISSING)  # the class attribute
        if isinstance(held, LazyField):
            lazy[f.name] = held.slot
        elif f.default is not dataclasses.MISSING and held is not f.default:
            stored[f.name] = f.default
    factories = tuple((f.name, f.default_factory) for f in fields
                      if f.default_factory is not dataclasses.MISSING)
    optional = {f.name for f in fields if f.default is not dataclasses.MISSING}
    record = {LAZY_RECORD} if _record_parts(cls) else set()  # (a pseudo-field)
    pending = _pending_fields(cls)  # (a pending record in place of its field)
    record |= {key for _, key in pending}
    _SPECS[cls] = (stored, lazy, factories, frozenset(f.name for f in fields) | record,
                   optional | {n for n, _ in factories} | record | {n for n, _ in pending})
    return _SPECS[cls]
