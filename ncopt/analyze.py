"""One report for a scene: its solutions, the certificate, the singularity, the worst loads.

:func:`analyze` runs, in order, what a user asks of a contact problem and leaves out
what the problem does not need:

1. every solution for the problem's own load (:func:`ncopt.solve`, exact enumeration);
2. the principal-minor criterion with its certificate (:func:`ncopt.certify`, verified);
3. the singularity (:func:`ncopt.classify`: kind, case a-h, exact counts, degree);
4. unless the criterion holds, the worst loads (:func:`ncopt.adversarial_loads`) over
   the scene's load parameters -- the loads a user can actually apply;
5. with a grid, a region map (:func:`ncopt.sweep`: ``classify`` for k <= 2, else
   ``certify``), written as netCDF and PNG;
6. for k = 1 or 2, the load-plane picture of the paper's Figs 2-3 with the worst loads
   marked (no such picture for k >= 3).

The report is plain data (a dict, JSON-ready); :func:`format_report` renders it as
text.  Figures and ``report.json`` go to ``out`` when given.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np

from ._json import plain
from .errors import NcoptError, ProblemError

__all__ = ["analyze", "format_report"]


def _floats(v):
    return None if v is None else [float(x) for x in v]


def _solutions_section(sols, labels) -> dict:
    return {"count": None if sols.count == math.inf else sols.count,
            "continuum": sols.count == math.inf, "complete": sols.complete,
            "degenerate": sols.degenerate, "residual": sols.residual, "time": sols.time,
            "solutions": [s.as_dict(labels) for s in sols.solutions]}


def _load_parameters(target) -> tuple[str, ...] | None:
    """The scene's load parameters that move the LCP's load at all (None: every load)."""
    dirs = getattr(target, "load_directions", None)
    if not dirs:
        return None
    names = []
    for name, d in dirs.items():
        if np.any(target.reduced_load(d) != 0):
            names.append(name)
    return tuple(names) or None


def analyze(target, *, scene=None, grid=None, out=None, vary="loads",
            fixed=None) -> dict:
    """Analyse a contact problem (or an LCP) and return the report.

    Parameters
    ----------
    target : ContactProblem, DefiningMapping or LCP
    scene : Scene, optional
        The scene ``target`` came from; needed for ``grid``.
    grid : mapping of str to 1-D array_like, optional
        Parameters to sweep for a region map (one or two).
    out : str or Path, optional
        Directory for ``report.json``, figures and the sweep's netCDF file.
    vary : "loads", None or sequence of str
        Load family for the worst-load search: the scene's load parameters (default),
        every load of the LCP (None), or the named parameters.
    fixed : mapping, optional
        Parameter values for the sweep (default: the problem's own).

    Returns
    -------
    dict
        Sections ``problem``, ``solve``, ``certificate``, ``singularity``,
        ``adversarial`` (or the reason it was left out), ``sweep`` and ``figures``.
    """
    from .certify import certify
    from .singularity import classify
    from .solvers import solve

    t0 = time.perf_counter()
    outdir = Path(out) if out is not None else None
    if outdir is not None:
        outdir.mkdir(parents=True, exist_ok=True)
    labels = target.labels() if hasattr(target, "labels") else {}
    report: dict = {"problem": _problem_section(target), "figures": []}

    sols = solve(target)
    report["solve"] = _solutions_section(sols, labels)

    cert = certify(target)
    report["certificate"] = {"is_p": cert.is_p, "method": cert.method.value,
                             "reason": cert.reason, "verified": cert.verify(),
                             "pairs": list(cert.pair_names or ())}
    if cert.witness is not None:
        w = cert.witness
        report["certificate"]["witness"] = {
            "index_set": list(w.index_set), "minor": float(w.minor),
            "contacts": list(w.contacts or ()), "load": _floats(w.load),
            "solutions": len(w.solutions)}

    try:
        sing = classify(target)
        report["singularity"] = {"kind": sing.kind, "case": sing.case,
                                 "counts": None if sing.counts is None else list(sing.counts),
                                 "degree": sing.degree, "reason": sing.reason}
    except ProblemError as exc:
        sing = None
        report["singularity"] = {"skipped": str(exc)}

    adv = None
    if cert.is_p is True:
        report["adversarial"] = {"skipped": "the criterion holds: every load has exactly one "
                                            "solution"}
    else:
        family = _load_parameters(target) if vary == "loads" else vary
        try:
            from .adversary import adversarial_loads

            adv = adversarial_loads(target, vary=family)
            report["adversarial"] = {
                "vary": None if family is None else list(family),
                "counts": None if adv.counts is None else list(adv.counts),
                "multiple": _adv_section(adv.multiple, labels),
                "no_solution": _adv_section(adv.no_solution, labels),
                "notes": list(adv.notes)}
        except (ProblemError, NcoptError) as exc:
            report["adversarial"] = {"skipped": str(exc)}

    draw = outdir is not None and _can_draw(report)
    if grid:
        report["sweep"] = _sweep_section(target, scene, grid, fixed, outdir, report, draw)
    if sing is not None and sing.k in (1, 2) and draw:
        from .plot import load_plane

        marks = {}
        if adv is not None:
            marks = {name: a.q for name, a in (("most solutions", adv.multiple),
                                               ("no solution", adv.no_solution))
                     if a is not None and a.q.shape[0] == sing.k}
        fig = load_plane(target, marks=marks)
        path = outdir / "load_plane.png"
        fig.savefig(path, dpi=110)
        report["figures"].append(str(path))
    report["time"] = time.perf_counter() - t0
    if outdir is not None:
        path = outdir / "report.json"
        path.write_text(json.dumps(plain(report), indent=2))
        report["report"] = str(path)
    return report


def _can_draw(report: dict) -> bool:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        report["notes"] = ["figures left out: matplotlib is not installed "
                           "(pip install 'ncopt[plot]')"]
        return False
    return True


def _problem_section(target) -> dict:
    if hasattr(target, "pair_contacts"):
        return {"scene": target.scene, "parameters": dict(target.parameters),
                "contacts": list(target.contact_names), "kinds": list(target.kinds),
                "pairs": [target.contact_names[j] for j in target.pair_contacts],
                "eliminated": [target.contact_names[j] for j in target.eliminated]}
    return {"k": target.k, "name": getattr(target, "name", "")}


def _adv_section(a, labels) -> dict | None:
    if a is None:
        return None
    section = {"q": _floats(a.q), "count": None if a.count == math.inf else a.count,
               "margin": a.margin, "loads": None if a.loads is None else dict(a.loads),
               "solutions": [s.as_dict(labels) for s in a.solutions.solutions]}
    if a.certificate is not None:
        section["certificate_verified"] = a.certificate.verify()
    return section


def _sweep_section(target, scene, grid, fixed, outdir, report, draw: bool) -> dict:
    from .sweep import sweep

    if scene is None:
        raise ProblemError("grid needs the scene the problem came from (scene=...)")
    if len(grid) > 2:
        raise ProblemError(f"grid must name one or two parameters for a region map, "
                           f"got {len(grid)}")
    k = len(target.pair_contacts) if hasattr(target, "pair_contacts") else target.k
    what = "classify" if k <= 2 else "certify"
    base = dict(target.parameters) if fixed is None else dict(fixed)
    for name in grid:
        base.pop(name, None)
    ds = sweep(scene, grid=grid, fixed=base, what=what, progress=False)
    section = {"what": what, "grid": {n: [float(np.min(v)), float(np.max(v)), len(v)]
                                      for n, v in grid.items()},
               "exact_points": int(ds.attrs["exact_points"])}
    var = "kind" if what == "classify" else "is_p"
    values, counts = np.unique(ds[var].values, return_counts=True)
    if what == "classify":
        labelled = np.char.add(ds["kind"].values.astype(str),
                               np.char.add(" ", ds["case"].values.astype(str)))
        values, counts = np.unique(np.char.strip(labelled), return_counts=True)
    section["regions"] = {str(v): int(c) for v, c in zip(values, counts, strict=True)}
    if outdir is not None:
        nc = outdir / "sweep.nc"
        ds.to_netcdf(nc)
        section["file"] = str(nc)
    if draw:
        from .plot import region_map

        fig = region_map(ds, var)
        png = outdir / "regions.png"
        fig.savefig(png, dpi=110)
        report["figures"].append(str(png))
    return section


def _fmt(v) -> str:
    return "-" if v is None else (f"{v:.6g}" if v != 0 else "0")


def format_report(report: dict, header: str = "") -> str:
    """The report as text, section by section."""
    lines = [header] if header else []
    s = report["solve"]
    count = "infinitely many" if s["continuum"] else str(s["count"])
    lines.append(f"solutions for this load: {count} "
                 f"({'complete' if s['complete'] else 'NOT proven complete'}"
                 f"{', degenerate' if s['degenerate'] else ''})")
    for i, sol in enumerate(s["solutions"], 1):
        parts = []
        for key, title in (("reactions", "N"), ("accelerations", "qdd")):
            if key in sol:
                v = sol[key]
                parts.append(f"{title}: " + ", ".join(f"{n} = {_fmt(x)}" for n, x in v.items())
                             if isinstance(v, dict) else f"{title}: {v}")
        if not parts:
            parts.append(f"z = {sol['z']}")
        lines.append(f"  {i}. " + "; ".join(parts))
    c = report["certificate"]
    verdict = {True: "holds: a unique solution for every load",
               False: "fails: some loads have several solutions or none",
               None: "undecided"}[c["is_p"]]
    lines.append(f"principal-minor criterion (Proposition 1) {verdict}")
    lines.append(f"  {c['method']}: {c['reason']}; verified exactly: "
                 f"{'yes' if c['verified'] else 'NO'}")
    if "witness" in c and c["witness"]["contacts"]:
        lines.append(f"  failing minor on contacts {', '.join(c['witness']['contacts'])}: "
                     f"{c['witness']['minor']:.6g}")
    g = report["singularity"]
    if "skipped" in g:
        lines.append(f"singularity: not classified ({g['skipped']})")
    else:
        counts = "-" if g["counts"] is None else ", ".join(map(str, g["counts"]))
        case = f", case {g['case']}" if g["case"] else ""
        lines.append(f"singularity: {g['kind'].replace('_', ' ')}{case}; generic loads give "
                     f"{{{counts}}} solutions; degree {_fmt(g['degree'])}"
                     + (f" ({g['reason']})" if g.get("reason") else ""))
    a = report["adversarial"]
    if "skipped" in a:
        lines.append(f"worst loads: not searched ({a['skipped']})")
    else:
        fam = "every load" if a["vary"] is None else "loads " + ", ".join(a["vary"])
        lines.append(f"worst loads over {fam}:")
        for key, title in (("multiple", "most solutions"), ("no_solution", "no solution")):
            x = a[key]
            if x is None:
                lines.append(f"  {title}: none exists")
                continue
            where = (", ".join(f"{n} = {_fmt(v)}" for n, v in x["loads"].items())
                     if x["loads"] else "q = (" + ", ".join(_fmt(v) for v in x["q"]) + ")")
            extra = ""
            if "certificate_verified" in x:
                extra = (", certificate of non-existence verified" if x["certificate_verified"]
                         else ", certificate FAILED")
            lines.append(f"  {title}: {x['count']} solutions at {where} "
                         f"(margin {x['margin']:.4g}{extra})")
    if "sweep" in report:
        sw = report["sweep"]
        grid = ", ".join(f"{n} in [{lo:g}, {hi:g}] ({n_} points)"
                         for n, (lo, hi, n_) in sw["grid"].items())
        lines.append(f"region map ({sw['what']}) over {grid}:")
        total = sum(sw["regions"].values())
        for name, n in sw["regions"].items():
            lines.append(f"  {name or 'regular'}: {100 * n / total:.1f}% of the grid")
        if "file" in sw:
            lines.append(f"sweep data: {sw['file']}")
    for f in report["figures"]:
        lines.append(f"figure: {f}")
    for note in report.get("notes", ()):
        lines.append(f"note: {note}")
    if "report" in report:
        lines.append(f"report: {report['report']}")
    lines.append(f"time {report['time']:.3g} s")
    return "\n".join(lines)
