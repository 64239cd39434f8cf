"""ncopt describe: a scene's parameters, options and contacts."""

from __future__ import annotations

import argparse
from pathlib import Path

from .._common.strict_json import plain
from ._options import (
    add_scene_arguments,
    assignments,
    number_text,
    print_json,
    scene_from_args,
)

__all__ = ["describe_arguments", "describe_command"]


# -- ncopt describe ----------------------------------------------------------------------
def describe_arguments(p: argparse.ArgumentParser) -> None:
    add_scene_arguments(p, parameters=False)


def _describe(args) -> dict:
    """Parameters (defaults, bounds, descriptions, loads), options and contacts."""
    from ..errors import ProblemError
    from ..mechanics.scene_files import scene_options

    if Path(args.scene).suffix == ".dat":
        raise ProblemError("describe lists a scene module's parameters and options; an LCP "
                           "data file has neither (ncopt solve reads it)")
    import inspect

    given = assignments(args.option, "--option", literal=True)
    scene = scene_from_args(args)
    ps = scene.parameter_set
    empty = inspect.Parameter.empty

    def value(name, default):  # as the scene recorded it, else as given, else the default
        v = scene.options.get(name, given.get(name, default))
        return None if v is empty else plain(v)

    options = [{"name": n, "default": None if d is empty else plain(d),
                "required": d is empty, "value": value(n, d)}
               for n, d in scene_options(args.scene).items()]
    parameters = [{"name": n, "default": ps.defaults[n],
                   "bound": "positive" if n in ps.positive else
                   "non-negative" if n in ps.nonnegative else None,
                   "load": n in ps.loads, "description": ps.descriptions.get(n)}
                  for n in ps.names]
    return {"scene": scene.name, "file": str(args.scene), "description": scene.description,
            "options": options, "parameters": parameters,
            "loads": list(ps.loads),
            "contacts": [{"name": n, "kind": k} for n, k in zip(scene.contact_names,
                                                                 scene.kinds, strict=True)],
            "coordinates": None if scene.coordinate_names is None
            else list(scene.coordinate_names)}


def _option_text(v) -> str:
    """An option value as ``--option`` takes it (``a,b`` for a sequence)."""
    if v is None:
        return "-"
    if isinstance(v, list | tuple):
        return ",".join(_option_text(x) for x in v)
    return str(v)


def describe_command(args) -> int:
    d = _describe(args)
    if args.json:
        return print_json({}, d)
    print(f"{d['scene']}: {d['description']}" if d["description"] else d["scene"])
    print(f"file {d['file']}")
    if d["options"]:
        print("options (--option NAME=VALUE; arguments of scene()):")
        for o in d["options"]:
            default = "required" if o["required"] else f"default {_option_text(o['default'])}"
            print(f"  {o['name']:14s} = {_option_text(o['value']):24s} ({default})")
    else:
        print("options: none")
    print("parameters (--set NAME=VALUE):")
    width = max(len(p["name"]) for p in d["parameters"])
    for p in d["parameters"]:
        notes = [x for x in (p["bound"], "load" if p["load"] else None) if x]
        print(f"  {p['name']:{width}s}  {number_text(p['default']):>10s}  {', '.join(notes):22s}"
              f"{p['description'] or ''}")
    print("contacts: " + ", ".join(f"{c['name']} ({c['kind']})" for c in d["contacts"]))
    if d["loads"]:
        print("loads (varied by ncopt adversary / analyze): " + ", ".join(d["loads"]))
    if d["coordinates"]:
        print("coordinates: " + ", ".join(d["coordinates"]))
    return 0
