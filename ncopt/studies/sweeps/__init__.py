"""Parameter studies: certify, classify or solve a scene over a grid of parameters.

``sweep(scene, grid={"mu1": ..., "mu2": ...}, what="classify")`` returns an
:class:`xarray.Dataset` with one dimension per grid parameter.  The work is split into
chunks of grid points (flattened in C order); each chunk is evaluated in one go:

1. the scene's contact-space matrices G, H, c at every point of the chunk, from one
   batched CasADi call (``Function.map``; :mod:`._space`).  Parameters that enter
   affinely (friction coefficients enter H linearly, loads enter c linearly) are not
   even mapped: the value and the Jacobian are evaluated once per combination of the
   other parameters and the grid is filled in with numpy;
2. the defining mapping (2.3) and A* = A1^-1 A2, B* = A1^-1 B, batched in numpy
   (:mod:`._decide`).  When every grid parameter enters affinely (a sweep over friction
   and loads), the mapping of the points that share one structure is affine in the
   grid: it is reduced at a reference point and one step per parameter and filled in
   entry by entry (:mod:`._affine`); points of another structure (a frictionless
   bilateral contact, eliminated) are reduced as in the general case;
3. the decision (principal minors, singularity case, solution count) in floating
   point with a relative margin (:mod:`._decide`); a point whose decision lies within
   the margin, whose A1 is nearly singular, whose contacts are nearly redundant or that
   has a sticking contact is recomputed exactly by the per-point API (``ncopt.certify``,
   ``ncopt.classify``, ``ncopt.solve`` on ``scene.problem(...)``; :mod:`._chunk`), and
   counted (``attrs["exact_points"]``).

So every value in the dataset is what the per-point API returns for that point.

Finished chunks can be written to a checkpoint directory, atomically; a killed sweep
resumes without recomputing them and returns an identical dataset (:mod:`._checkpoint`;
the sweep's identity: :mod:`._spec`).  Chunks can run on
any :class:`concurrent.futures.Executor`, including Dask's
(``dask.distributed.Client(...).get_executor()``): workers load the scene again from its
file (scenes are trusted code; CasADi symbols do not pickle).
"""

from __future__ import annotations

import concurrent.futures
import json
from collections.abc import Mapping

import numpy as np

from ..._common import validate as iv
from ..._common.strict_json import plain
from ...errors import OptionError
from . import _chunk
from ._checkpoint import Checkpoint
from ._spec import WHAT, Spec, resolve

__all__ = ["sweep", "WHAT"]


def sweep(scene, grid: Mapping, fixed: Mapping | None = None, what: str = "certify", *,
          executor: concurrent.futures.Executor | None = None, checkpoint=None,
          chunk_size: int | None = None, progress: bool | None = None,
          time_limit: float | None = None):
    """Evaluate a scene over a grid of parameter values.

    Parameters
    ----------
    scene : Scene or str or Path
        A scene (from :func:`ncopt.load_scene`) or the path of a scene file.
    grid : mapping of str to 1-D array_like
        The parameters to vary and their values; one dataset dimension each.
    fixed : mapping of str to float, optional
        Values of other parameters (the rest take their defaults).
    what : {"certify", "classify", "solve"}
        ``"certify"``: variable ``is_p`` (1.0, 0.0, or NaN where undecidable or the
        scene is invalid); ``"classify"``: ``kind`` and ``case`` (the paper's letter,
        "" if none); ``"solve"``: ``count`` (inf for a continuum) and ``complete``.
    executor : concurrent.futures.Executor, optional
        Runs the chunks (e.g. a ProcessPoolExecutor, or Dask's
        ``Client(...).get_executor()``).  The scene must then come from a file.
    checkpoint : str or Path, optional
        Directory where finished chunks are written atomically; an interrupted sweep
        resumes from it.  The directory belongs to one sweep (its key covers the scene
        file's content, the options, every resolved parameter value, the grid, ``what``,
        the chunking and ncopt's version): a checkpoint of a different sweep is refused,
        and a chunk that does not verify (another sweep's, edited, truncated,
        unreadable) is recomputed with a warning, never used.
    chunk_size : int, optional
        Grid points per chunk (default: 250 000 for certify/classify, 20 000 for solve).
    progress : bool, optional
        Show a tqdm progress bar (default: for sweeps of more than one chunk).
    time_limit : float, optional
        Seconds for the whole sweep: no chunk is started after it, and a chunk still
        running then is abandoned (in workers too: they compare wall-clock time, so
        their clocks should agree).  The dataset then has ``attrs["complete"] == 0`` and a boolean
        variable ``computed``; points not computed hold NaN (``is_p``, ``count``) or
        ``"not_computed"`` (``kind``).  With a checkpoint, run again to go on.

    Returns
    -------
    xarray.Dataset
        Dimensions and coordinates: the grid parameters.  Attributes record the scene,
        its options, the fixed values, how many points needed the exact per-point path,
        and whether every chunk was computed (``complete``, 1 or 0).

    Raises
    ------
    OptionError
        A bad argument (``grid``, ``fixed``, ``what``, ``chunk_size``, ``executor``,
        ``checkpoint``, ...: named in the message), or a grid too large for memory
        (refused before anything is allocated).
    SceneError
        A parameter the scene does not have, or a value it refuses.

    Examples
    --------
    >>> import numpy as np, ncopt
    >>> ds = ncopt.sweep("problems/painleve_klein.py",
    ...                  grid={"mu1": np.linspace(0, 4, 5), "mu2": np.linspace(0, 4, 5)})
    >>> ds.is_p.dims
    ('mu1', 'mu2')
    """
    from ..._common.deadline import Deadline

    deadline = Deadline(iv.time_limit(time_limit))  # the whole call, imports included
    import xarray as xr

    # xarray imports its duck-array modules (dask: seconds) on the first Dataset: now,
    # not after the time limit, when the chunks are assembled
    xr.Dataset({"_": ("_", np.zeros(1))})
    spec, scene = resolve(scene, grid, fixed, what, chunk_size)
    if executor is not None and not isinstance(executor, concurrent.futures.Executor):
        raise OptionError("executor must be None or a concurrent.futures.Executor, "
                          f"got {type(executor).__name__}")
    if executor is not None and scene.source is None:
        raise OptionError("executor needs a scene loaded from a file (ncopt.load_scene), so "
                          "that workers can load it again")
    show = iv.flag("progress", progress) if progress is not None else spec.chunks > 1
    ckpt = Checkpoint(checkpoint, spec) if checkpoint is not None else None

    results: dict[int, dict] = {}
    todo = []
    for i in range(spec.chunks):
        done = ckpt.load(i) if ckpt else None
        if done is not None:
            results[i] = done
        else:
            todo.append(i)
    from tqdm.auto import tqdm

    bar = tqdm(total=spec.chunks, initial=spec.chunks - len(todo), disable=not show,
               desc=f"sweep {scene.name} ({what})", unit="chunk")

    def finish(i, res):
        if res is None:  # abandoned at the time limit
            return
        results[i] = res
        if ckpt:
            ckpt.save(i, res)
        bar.update(1)

    import time

    left = deadline.remaining()
    stop_at = None if left is None else time.time() + left  # for workers too
    try:
        if executor is None:
            for i in todo:
                if deadline.expired():
                    break
                finish(i, _chunk.run_chunk(spec, *spec.bounds(i), scene=scene, stop_at=stop_at))
        else:
            futures = {executor.submit(_chunk.run_chunk, spec, *spec.bounds(i), stop_at=stop_at): i
                       for i in todo}
            try:
                for fut in concurrent.futures.as_completed(futures,
                                                           timeout=deadline.remaining()):
                    finish(futures[fut], fut.result())
            except concurrent.futures.TimeoutError:
                for fut in futures:
                    fut.cancel()
    finally:
        bar.close()
    return _dataset(spec, scene, results, xr)



def _dataset(spec: Spec, scene, results: dict, xr):
    """The dataset from the finished chunks; chunks not computed (a time limit) are
    filled with "not computed" values and marked in ``computed``."""
    missing = [i for i in range(spec.chunks) if i not in results]
    parts = []
    for i in range(spec.chunks):
        if i in results:
            parts.append(results[i])
            continue
        start, stop = spec.bounds(i)
        filler = _chunk.empty(spec.what, stop - start)
        if "kind" in filler:
            filler["kind"] = np.full(stop - start, "not_computed")
        parts.append({**filler, "_redone": np.array([0])})
    keys = [key for key in parts[0] if not key.startswith("_")]
    merged = {key: np.concatenate([part[key] for part in parts]) for key in keys}
    if missing:
        computed = np.ones(spec.size, dtype=bool)
        for i in missing:
            computed[slice(*spec.bounds(i))] = False
        merged["computed"] = computed
    redone = int(sum(int(part["_redone"][0]) for part in parts))
    coords = {n: np.asarray(v) for n, v in zip(spec.names, spec.values, strict=True)}
    data = {key: (spec.names, arr.reshape(spec.shape)) for key, arr in merged.items()}
    attrs = {"scene": scene.name, "what": spec.what,
             "options": json.dumps(plain(scene.options)),
             "fixed": json.dumps(dict(spec.fixed)),
             "exact_points": redone, "complete": int(not missing),
             "chunks_done": spec.chunks - len(missing), "chunks": spec.chunks}
    return xr.Dataset(data, coords=coords, attrs=attrs)
