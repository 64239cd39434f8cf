"""Scene files: Python modules that define ``scene(**options) -> ncopt.Scene``.

Scene files run as code when loaded (:func:`load_scene`): they are trusted input, like a
test file.  Everything else -- parameter values, matrices -- is validated and never
executed.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import inspect
from pathlib import Path

from ..errors import NcoptError, SceneError
from .scene import Scene

__all__ = ["load_scene", "scene_options"]


def load_scene(path, **options) -> Scene:
    """Load a scene module and call its ``scene(**options)``.

    Parameters
    ----------
    path : str or Path
        A Python file defining ``scene(**options) -> ncopt.Scene``.  **It is run as
        code**: load only files you trust, as you would a test file.
    **options
        Passed to ``scene``; unknown names raise SceneError.

    Examples
    --------
    >>> import ncopt
    >>> s = ncopt.load_scene("problems/painleve_klein.py", contacts=("bilateral", "unilateral"))
    >>> sorted(s.parameters)[:3]
    ['M', 'X', 'Y']
    """
    p, fn = _scene_function(path)
    sig = inspect.signature(fn)
    try:
        sig.bind(**options)
    except TypeError:
        known = [n for n in sig.parameters]
        bad = [o for o in options if o not in sig.parameters]
        raise SceneError(f"unknown option {', '.join(map(repr, bad)) or ''} for scene "
                         f"{p.name}; it takes: {', '.join(known) or 'no options'}") from None
    scene = _run_scene_code(path, "scene()", fn, **options)
    if not isinstance(scene, Scene):
        raise SceneError(f"scene() in {str(path)!r} must return an ncopt.Scene, "
                         f"got {type(scene).__name__}")
    return dataclasses.replace(scene, source=(str(p.resolve()), dict(options)))


def scene_options(path) -> dict[str, object]:
    """The options a scene file's ``scene()`` takes, with their defaults.

    ``{name: default}``, the default ``inspect.Parameter.empty`` for an option
    without one.  The file is run as code, as by :func:`load_scene`.

    Examples
    --------
    >>> scene_options("problems/painleve_klein.py")
    {'contacts': ('bilateral', 'bilateral'), 'slide': 1}
    """
    _, fn = _scene_function(path)
    return {n: prm.default for n, prm in inspect.signature(fn).parameters.items()
            if prm.kind not in (prm.VAR_POSITIONAL, prm.VAR_KEYWORD)}


def _run_scene_code(path, what: str, fn, *args, **kwargs):
    """Run a scene file's code (its module, or its ``scene()``): ncopt's own errors pass,
    any other exception becomes a SceneError naming the file and the exception, and a
    scene never ends ncopt (SystemExit while loading is an error of the scene)."""
    try:
        return fn(*args, **kwargs)
    except NcoptError:
        raise
    except SystemExit as exc:
        raise SceneError(f"scene file {str(path)!r}: {what} called sys.exit({exc.code!r}) "
                         "while loading; a scene must return, not end the program") from None
    except Exception as exc:  # noqa: BLE001 - trusted code, any failure is the scene's
        raise SceneError(f"scene file {str(path)!r} failed to load: {what} raised "
                         f"{type(exc).__name__}: {_brief(exc)}") from exc


def _brief(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text if len(text) <= 300 else text[:297] + "..."


def _scene_function(path):
    """Run the scene module at ``path``; its path and its ``scene`` function."""
    p = Path(path)
    if p.is_dir():
        raise SceneError(f"scene file {str(path)!r} is a directory, not a scene file "
                         "(give a .py scene module)")
    if not p.is_file():
        raise SceneError(f"scene file {str(path)!r} does not exist")
    if p.suffix != ".py":
        raise SceneError(f"scene file {str(path)!r} must be a Python module (.py)")
    mod_name = f"ncopt_scene_{p.stem}_{abs(hash(p.resolve()))}"
    spec = importlib.util.spec_from_file_location(mod_name, p)
    module = importlib.util.module_from_spec(spec)
    _run_scene_code(path, "the module", spec.loader.exec_module, module)
    fn = getattr(module, "scene", None)
    if not callable(fn):
        raise SceneError(f"scene file {str(path)!r} defines no function scene(**options)")
    return p, fn
