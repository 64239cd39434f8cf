"""What differs between the sweep a checkpoint belongs to and the sweep now (issue 17).

A checkpoint of another sweep is refused; the message says why, item by item: the
version, what, the chunking, the scene's content and options, the grid's parameters and
values (the first value that differs, by the shortest repr that tells the two floats
apart) and the fixed values.
"""

from __future__ import annotations

__all__ = ["differences"]


def differences(old: dict, new: dict) -> list[str]:
    """What differs between two sweeps' specifications (``_Spec.document()``: floats as
    hex strings), in words: each as "<what>: <value> in the checkpoint, <value> now"."""
    out = []

    def num(h):  # the shortest repr that round-trips: distinct floats read distinct
        try:
            return repr(float.fromhex(h))
        except (TypeError, ValueError):
            return repr(h)

    def grid_text(vals):
        return (f"{len(vals)} value{'s' if len(vals) != 1 else ''}"
                + (f" from {num(vals[0])} to {num(vals[-1])}" if vals else ""))

    for key, label in (("version", "ncopt version"), ("format", "checkpoint format"),
                       ("scene", "scene"), ("what", "what"), ("chunk_size", "chunk size")):
        if old.get(key) != new.get(key):
            out.append(f"{label}: {old.get(key)!r} in the checkpoint, {new.get(key)!r} now")
    if old.get("fingerprint") != new.get("fingerprint") and old.get("scene") == new.get("scene"):
        out.append("the scene's content (its file, or the mechanics its options give) "
                   "differs from the checkpoint's")
    if old.get("options") != new.get("options"):
        out.append(f"options: {old.get('options')!r} in the checkpoint, "
                   f"{new.get('options')!r} now")
    on, nn = list(old.get("names") or []), list(new.get("names") or [])
    if on != nn:
        out.append(f"grid parameters: {', '.join(on) or 'none'} in the checkpoint, "
                   f"{', '.join(nn) or 'none'} now")
    else:
        for name, ov, nv in zip(nn, old.get("values") or [], new.get("values") or [],
                                strict=False):
            if ov == nv:
                continue
            if len(ov) == len(nv):
                i = next(i for i, (a, b) in enumerate(zip(ov, nv, strict=True)) if a != b)
                out.append(f"grid values of {name!r}: value {i} is {num(ov[i])} in the "
                           f"checkpoint, {num(nv[i])} now")
            else:
                out.append(f"grid values of {name!r}: {grid_text(ov)} in the checkpoint, "
                           f"{grid_text(nv)} now")
    of, nf = dict(map(tuple, old.get("fixed") or [])), dict(map(tuple, new.get("fixed") or []))
    for name in sorted(set(of) | set(nf)):
        if of.get(name) != nf.get(name):
            a = "not fixed" if name not in of else num(of[name])
            b = "not fixed" if name not in nf else num(nf[name])
            out.append(f"fixed value {name!r}: {a} in the checkpoint, {b} now")
    return out
