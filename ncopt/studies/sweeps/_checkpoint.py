"""Checkpoints of a sweep: a directory of finished chunks, written atomically and
verified on reading."""

from __future__ import annotations

import hashlib
import io
import json
import os
import tempfile
import warnings
import zipfile
import zlib
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ...errors import NcoptError, OptionError
from ._chunk import empty
from ._spec import Spec
from .differences import differences

__all__ = ["Checkpoint"]


class Checkpoint:
    """A directory of finished chunks: ``manifest.json`` and ``chunk-NNNNNN.npz``.

    The manifest names the sweep that owns the directory (its key); it is created
    exclusively (a hard link of a fully written file: two sweeps racing on one empty
    directory cannot both own it).  Every chunk is written atomically and carries the
    sweep's key, its own index and bounds, and a sha256 of its arrays; a chunk that is
    unreadable, truncated, edited, or from another sweep or position is recomputed
    (with a warning naming the file), never used.
    """

    def __init__(self, path, spec: Spec):
        if not isinstance(path, str | os.PathLike):
            raise OptionError("checkpoint must be None or a directory path, "
                              f"got {type(path).__name__}")
        self.dir = Path(path)
        self.spec = spec
        self.key = spec.key()
        if self.dir.exists() and not self.dir.is_dir():
            raise OptionError(f"checkpoint {str(self.dir)!r} exists and is not a directory")
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise NcoptError(f"checkpoint {str(self.dir)!r} cannot be created: "
                             f"{exc.strerror}") from None
        manifest = self.dir / "manifest.json"
        doc = {"key": self.key, "description": spec.describe(), "chunks": spec.chunks,
               "spec": spec.document()}
        try:
            _exclusive_write(manifest, json.dumps(doc, indent=1).encode())
        except FileExistsError:
            self._check_owner(manifest)
        except OSError as exc:
            raise NcoptError(f"checkpoint manifest {str(manifest)!r} cannot be written: "
                             f"{exc.strerror}") from None

    def _check_owner(self, manifest: Path) -> None:
        try:
            found = json.loads(manifest.read_text())
            if not isinstance(found, dict):
                raise ValueError("not a JSON object")
        except (OSError, ValueError) as exc:
            raise NcoptError(f"checkpoint manifest {str(manifest)!r} is unreadable ({exc}); "
                             "remove the directory or use another checkpoint path") from None
        if found.get("key") != self.key:
            old = found.get("spec")
            diffs = differences(old, self.spec.document()) if isinstance(old, dict) else []
            what = "; ".join(diffs) if diffs else (
                f"{found.get('description', 'unknown')} there, {self.spec.describe()} now")
            raise OptionError(f"checkpoint {str(self.dir)!r} belongs to a different sweep "
                              f"({what}): use another checkpoint path")

    def _file(self, i: int) -> Path:
        return self.dir / f"chunk-{i:06d}.npz"

    def load(self, i: int) -> dict | None:
        """Chunk i if it is present and verified, else None (it must be computed)."""
        f = self._file(i)
        if not f.exists():
            return None
        try:  # from memory: np.load leaves the file open when the zip is damaged
            with np.load(io.BytesIO(f.read_bytes()), allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files}
            meta = json.loads(str(arrays.pop("_meta")[()]))
        except (OSError, ValueError, EOFError, KeyError, IndexError, TypeError,
                zipfile.BadZipFile, zlib.error) as exc:
            return self._reject(f, f"unreadable ({type(exc).__name__}: {exc})")
        start, stop = self.spec.bounds(i)
        if not isinstance(meta, dict) or meta.get("key") != self.key:
            return self._reject(f, "it belongs to another sweep")
        if [meta.get("chunk"), meta.get("start"), meta.get("stop")] != [i, start, stop]:
            return self._reject(f, "it belongs to another position in this sweep")
        if meta.get("sha256") != _content_hash(arrays):
            return self._reject(f, "its content does not match its hash (edited or damaged)")
        want = set(empty(self.spec.what, 0)) | {"_redone"}
        if set(arrays) != want or any(a.shape != ((1,) if k == "_redone" else (stop - start,))
                                      for k, a in arrays.items()):
            return self._reject(f, "its arrays do not have this sweep's names and sizes")
        return arrays

    def _reject(self, f: Path, why: str) -> None:
        warnings.warn(f"checkpoint chunk {str(f)!r} is not used: {why}; recomputing it",
                      RuntimeWarning, stacklevel=3)
        return None

    def save(self, i: int, result: dict) -> None:
        start, stop = self.spec.bounds(i)
        arrays = {k: np.asarray(v) for k, v in result.items()}
        meta = {"key": self.key, "chunk": i, "start": start, "stop": stop,
                "sha256": _content_hash(arrays)}
        buf = io.BytesIO()
        np.savez(buf, _meta=np.array(json.dumps(meta)), **arrays)
        _atomic_write(self._file(i), buf.getvalue())


def _content_hash(arrays: Mapping[str, np.ndarray]) -> str:
    """sha256 over every array's name, dtype, shape and bytes, in name order."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(json.dumps([name, a.dtype.str, list(a.shape)]).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _write_and_close(fd: int, data: bytes) -> None:
    """``data`` into the open file ``fd``, flushed to disk, and the file closed."""
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())


def _write_temporary(path: Path, data: bytes) -> str:
    """``data`` in a new temporary file next to ``path``, flushed to disk; its name."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}-")
    try:
        _write_and_close(fd, data)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return tmp


def _atomic_write(path: Path, data: bytes) -> None:
    """Replace ``path`` by ``data`` atomically: readers see the old or the new file."""
    tmp = _write_temporary(path, data)
    try:
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _sync_directory(path.parent)


def _exclusive_write(path: Path, data: bytes) -> None:
    """Create ``path`` with ``data``, atomically and only if it does not exist
    (FileExistsError otherwise): a hard link of a complete file, so that no reader
    ever sees it half written and two writers cannot both succeed."""
    tmp = _write_temporary(path, data)
    try:
        os.link(tmp, path)
    except FileExistsError:
        raise
    except OSError:  # no hard links on this file system: O_EXCL, then write
        _write_and_close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644), data)
    finally:
        Path(tmp).unlink(missing_ok=True)
    _sync_directory(path.parent)


def _sync_directory(path: Path) -> None:
    """Make a rename or link in ``path`` durable (POSIX; a no-op where unsupported)."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # pragma: no cover - e.g. Windows
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)

