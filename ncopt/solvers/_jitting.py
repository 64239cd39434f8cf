"""Plain and compiled copies of a kernels module, and the calls between such modules.

A kernels module (:mod:`._kernels_scale`, :mod:`._kernels_verify`,
:mod:`._kernels_final`, :mod:`._kernels_lemke`, :mod:`._vertex_kernels`) is written in
the subset of Python that numba compiles and is loaded twice: under its own name as
plain Python (small problems, where importing numba and loading machine code -- about a
second a process -- costs more than it saves) and under ``<name>_compiled``
(:func:`twin_of`), where every kernel is compiled (``cache=True``: machine code kept on
disk, compiled once per installation). One source, so one behaviour.

A compiled kernel can call only compiled kernels: a module that calls another one's
kernels takes it through :func:`sibling`, which hands the copy of the same kind.

numba's on-disk cache of a function is invalidated by a change of its own file only, not
of the files of the kernels it calls (and inlines).  :func:`sibling` therefore, before
the caller's kernels are decorated, gives the caller's file a time stamp no older than
the callee's, so that a change to a kernel recompiles every kernel that calls it.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
import time

__all__ = ["COMPILED_SUFFIX", "is_twin", "jit_for", "twin_of", "sibling"]

#: The module name of a compiled copy is the plain name plus this.
COMPILED_SUFFIX = "_compiled"


def is_twin(name: str) -> bool:
    """Whether the module named ``name`` is a compiled copy."""
    return name.endswith(COMPILED_SUFFIX)


def jit_for(name: str, borrowing: bool = False):
    """The decorator of the kernels of module ``name``: numba's ``njit`` (nopython,
    cached on disk, no GIL) in a compiled copy, the identity in a plain one.

    ``borrowing`` True: for kernels that allocate no array (and hand none back), compiled
    without numba's reference counting -- their array arguments are borrowed from the
    caller, which keeps them alive.  numba otherwise counts a reference to each array
    argument on entry and releases it on every exit (an atomic operation each, ~7 ns: a
    call with four arrays cost ~60 ns, as much as the pivot it served at k = 5)."""
    if not is_twin(name):
        return lambda fn: fn
    import numba

    if borrowing and takes_nrt_option():
        return lambda fn: numba.njit(cache=True, nogil=True, _nrt=False)(fn)
    return lambda fn: numba.njit(cache=True, nogil=True)(fn)


def takes_nrt_option() -> bool:
    """Whether this numba knows the (underscored, so unpromised) ``_nrt`` option that
    :func:`jit_for` uses for borrowing kernels: a numba without it would refuse the
    kernels at their first call, so they are then compiled with reference counting."""
    try:
        from numba.core.cpu import CPUTargetOptions
    except ImportError:  # pragma: no cover - depends on the numba version
        return False
    return hasattr(CPUTargetOptions, "_nrt")


def twin_of(name: str, path: str):
    """The module at ``path`` loaded (once) a second time as ``name`` -- the compiled twin
    of a kernels module that compiles itself under that name -- or None without numba."""
    mod = sys.modules.get(name)
    if mod is None:
        spec = importlib.util.spec_from_file_location(name, path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        try:
            spec.loader.exec_module(mod)
        except ImportError:  # pragma: no cover - numba is a dependency
            del sys.modules[name]
            return None
    return mod


def sibling(caller: str, caller_file: str, target: str):
    """The kernels module ``target`` (a full module name) of the same kind as the module
    ``caller`` (defined in ``caller_file``): its compiled copy when the caller is one,
    else the plain module.  Call it before the caller's first kernel is decorated."""
    if not is_twin(caller):
        return importlib.import_module(target)
    path = importlib.util.find_spec(target).origin
    mod = twin_of(target + COMPILED_SUFFIX, path)
    if mod is None:  # pragma: no cover - numba is a dependency
        raise ImportError(f"the compiled copy of {target} could not be loaded")
    # (after loading the callee, whose own callees may have refreshed its stamp)
    try:
        stamp = os.stat(path).st_mtime_ns
        if stamp > os.stat(caller_file).st_mtime_ns:
            # the caller's cached machine code inlines the old callee: a new stamp
            now = max(stamp, time.time_ns())
            os.utime(caller_file, ns=(now, now))
    except OSError:  # a read-only installation: its files do not change
        pass
    return mod
