"""One report for a scene: its solutions, the certificate, the singularity, the worst loads.

:func:`analyze` runs, in order, what a user asks of a contact problem and leaves out
what the problem does not need:

1. every solution for the problem's own load (:func:`ncopt.solve`, exact enumeration);
2. the uniqueness criterion that applies, with its certificate (:func:`ncopt.certify`,
   verified): the principal-minor criterion of Proposition 1, or for sticking contacts
   and the circular cone the physical criterion (:class:`ncopt.Criterion`);
3. the singularity (:func:`ncopt.classify`: kind, case a-h, exact counts, degree);
4. unless the criterion holds, the worst loads (:func:`ncopt.adversarial_loads`) over
   the scene's load parameters -- the loads a user can actually apply;
5. with a grid, a region map (:func:`ncopt.sweep`: ``classify`` for k <= 2, else
   ``certify``), written as netCDF and PNG;
6. for k = 1 or 2, the load-plane picture of the paper's Figs 2-3 with the worst loads
   marked (no such picture for k >= 3).

The problem view (:func:`ncopt.as_problem`) is built once and handed to every stage,
so the LCP form and the exact A* are computed once.  Every section of the report is
the ``as_dict()`` of the stage's result (strict JSON, 0-based indices beside contact
names); :func:`format_report` renders it with their ``summary()`` lines.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .._common import validate as iv
from .._common.strict_json import dumps
from ..errors import OptionError, ProblemError

__all__ = ["analyze", "format_report", "sweep_summary", "load_lines", "vector_text",
           "CRITERION_TITLES", "criterion_title"]

#: How a report names each criterion (:class:`ncopt.Criterion`, by value).
CRITERION_TITLES = {
    "p_matrix": "principal-minor criterion (Proposition 1: A* is a P-matrix)",
    "physical": "physical criterion (one solution for every applied force in the load space)",
}


def criterion_title(criterion) -> str:
    """The report's name of a criterion (a :class:`ncopt.Criterion` or its value); a
    report saved before certificates carried a criterion means the principal-minor one."""
    value = getattr(criterion, "value", criterion) or "p_matrix"
    return CRITERION_TITLES.get(value, str(value))


def _load_parameters(view) -> tuple[str, ...] | None:
    """The scene's load parameters that move the LCP's load at all (None: every load)."""
    prob = view.contact
    if prob is None or not prob.load_directions:
        return None
    names = [name for name, d in prob.load_directions.items()
             if np.any(prob.reduced_load(d) != 0)]
    return tuple(names) or None


def analyze(target, *, scene=None, grid=None, out=None, vary="loads", fixed=None,
            time_limit=None, progress: bool = False) -> dict:
    """Analyse a contact problem (or an LCP) and return the report.

    Parameters
    ----------
    target : ContactProblem, DefiningMapping, LCP or ProblemView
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
    time_limit : float, optional
        Seconds for the whole report; each stage is given what is left (a stage cut
        short says so in its section: status ``limit_reached``, undecided verdicts,
        count bounds).
    progress : bool, optional
        Show a progress bar over the stages (tqdm, on stderr).

    Returns
    -------
    dict
        Sections ``problem``, ``solve`` (:meth:`Solutions.as_dict`), ``certificate``
        (:meth:`Certificate.as_dict` and ``verified``), ``singularity``
        (:meth:`Singularity.as_dict`), ``adversarial`` (:meth:`AdversarialLoads.as_dict`
        and ``vary``, or ``skipped`` with the reason), ``sweep`` and ``figures``.
    """
    from tqdm.auto import tqdm

    from .._common.deadline import Deadline
    from ..analysis.adversary import adversarial_loads
    from ..analysis.certificates import certify
    from ..analysis.singularities import MAX_MINORS_K, classify
    from ..lcp.view import as_problem
    from ..solvers import solve

    t0 = time.perf_counter()
    view = as_problem(target)
    deadline = Deadline(iv.time_limit(time_limit))
    progress = iv.flag("progress", progress)
    if grid is not None and not isinstance(grid, Mapping):
        raise OptionError("grid must be None or a mapping of one or two parameter names to "
                          f"values, got {type(grid).__name__}")
    grid = dict(grid or {})
    if grid and scene is None:
        raise OptionError("grid needs the scene the problem came from (scene=...)")
    if grid and view.contact is None:
        raise OptionError("grid needs a contact problem from a scene, not an LCP")
    if len(grid) > 2:
        raise OptionError(f"grid must name one or two parameters for a region map, "
                          f"got {len(grid)} ({', '.join(map(str, grid))})")
    outdir = None if out is None else Path(out)
    if outdir is not None:
        outdir.mkdir(parents=True, exist_ok=True)
    stages = ["solve", "certify", "classify", "worst loads"] + (["sweep"] if grid else []) \
        + (["figures"] if outdir is not None else [])
    bar = tqdm(total=len(stages), disable=not progress, desc="analyze", unit="stage")

    def stage(name):
        bar.set_postfix_str(name)

    def done():
        bar.update(1)

    report: dict = {"problem": _problem_section(view), "figures": []}
    try:
        stage("solve")
        sols = solve(view, time_limit=deadline.remaining())
        labels = {} if view.contact is None else view.contact.labels()
        report["solve"] = {**sols.as_dict(), "summary": sols.summary()}
        if sols.pieces:  # a continuum: its pieces say what varies and what is unique
            report["solve"]["pieces_summary"] = sols.summary(pieces=True).splitlines()[1:]
        for d, sol in zip(report["solve"]["solutions"], sols.solutions, strict=True):
            d["summary"] = sol.summary(labels)
        done()

        stage("certify")
        cert = certify(view, time_limit=deadline.remaining())
        report["certificate"] = {**cert.as_dict(),
                                 "verified": cert.verify(time_limit=deadline.remaining())}
        done()

        stage("classify")
        sing = None
        if view.no_pairs:
            report["singularity"] = {"skipped": "no contact carries a complementary pair"}
        elif view.k > MAX_MINORS_K:
            report["singularity"] = {"skipped": f"k = {view.k} pairs: classify decides from "
                                                f"all 2^k principal minors, k <= "
                                                f"{MAX_MINORS_K}"}
        else:
            try:
                sing = classify(view, time_limit=deadline.remaining())
                report["singularity"] = {**sing.as_dict(), "summary": sing.summary()}
            except ProblemError as exc:  # e.g. the circular cone, which has no LCP form
                report["singularity"] = {"skipped": str(exc)}
        done()

        stage("worst loads")
        adv = None
        if cert.is_p is True:
            every = "applied force" if cert.criterion.value == "physical" else "load"
            report["adversarial"] = {"skipped": f"the criterion holds: every {every} has "
                                                "exactly one solution"}
        else:
            physical = cert.criterion.value == "physical"
            # the physical criterion's loads are every applied force: no family of them
            family = (None if physical else _load_parameters(view)) if vary == "loads" \
                else vary
            try:
                adv = adversarial_loads(view, vary=family, time_limit=deadline.remaining())
                report["adversarial"] = {"vary": None if family is None else list(family),
                                         "applied_forces": physical and family is None,
                                         **adv.as_dict(), "summary": adv.summary()}
            except (ProblemError, OptionError) as exc:  # e.g. a family it cannot take
                report["adversarial"] = {"skipped": str(exc)}
        done()

        draw = outdir is not None and _can_draw(report)
        if grid:
            stage("sweep")
            report["sweep"] = _sweep_section(view, scene, grid, fixed, outdir, report, draw,
                                             deadline)
            done()
        if outdir is not None:
            stage("figures")
            if draw and sing is not None and sing.k in (1, 2):
                from .plot import load_plane

                marks = {} if adv is None else {
                    name: a.q for name, a in (("most solutions", adv.multiple),
                                              ("no solution", adv.no_solution))
                    if a is not None and a.q.shape[0] == sing.k}
                path = outdir / "load_plane.png"
                load_plane(view, marks=marks).savefig(path, dpi=110)
                report["figures"].append(str(path))
            done()
    finally:
        bar.close()
    report["time"] = time.perf_counter() - t0
    if outdir is not None:
        path = outdir / "report.json"
        report["report"] = str(path)
        path.write_text(dumps(report, indent=2))
    return report


def _can_draw(report: dict) -> bool:
    try:
        import matplotlib  # noqa: F401
    except ImportError:  # pragma: no cover - depends on the installation
        report["notes"] = ["figures left out: matplotlib is not installed "
                           "(pip install 'ncopt[plot]')"]
        return False
    return True


def _problem_section(view) -> dict:
    prob = view.contact
    if prob is not None:
        return {"scene": prob.scene, "parameters": dict(prob.parameters),
                "contacts": list(prob.contact_names), "kinds": list(prob.kinds),
                "pairs": list(view.pair_names),
                "eliminated": [prob.contact_names[j] for j in prob.eliminated], "k": view.k}
    return {"k": view.k, "name": getattr(view.source, "name", ""), "contacts": None}


def _sweep_section(view, scene, grid, fixed, outdir, report, draw: bool, deadline) -> dict:
    from .sweeps import sweep

    what = "classify" if view.k <= 2 else "certify"
    base = dict(view.contact.parameters) if fixed is None else dict(fixed)
    for name in grid:
        base.pop(name, None)
    ds = sweep(scene, grid=grid, fixed=base, what=what, progress=False,
               time_limit=deadline.remaining())
    section = {"what": what, **sweep_summary(ds)}
    notes = _fewer_pairs(ds, view.k)
    if notes:
        section["fewer_pairs"] = notes
    if outdir is not None:
        nc = outdir / "sweep.nc"
        ds.to_netcdf(nc)
        section["file"] = str(nc)
    if draw:
        from .plot import region_map

        png = outdir / "regions.png"
        region_map(ds, scene=scene).savefig(png, dpi=110)
        report["figures"].append(str(png))
    return section


def _fewer_pairs(ds, k: int) -> dict[str, str]:
    """Why a k = 2 region map has a "fold" beside "fold (case e)": where a bilateral
    contact is frictionless (a grid edge mu = 0) it is eliminated, the point has one
    complementary pair, and the only singularity of one pair (the paper's k = 1:
    A1 A2 < 0) is a fold without a case letter.  Label -> the explanation, naming the
    grid values where it happens when zero values of the parameters cover it."""
    if k != 2 or "kind" not in ds or "case" not in ds:
        return {}
    kind, case = ds["kind"].values.astype(str), ds["case"].values.astype(str)
    mask = (kind == "fold") & (case == "")
    if not mask.any():
        return {}
    dims = ds["kind"].dims
    covered = np.zeros(mask.shape, dtype=bool)
    names = []
    for axis, name in enumerate(dims):
        zero = ds[name].values == 0
        line = np.broadcast_to(np.expand_dims(zero, [a for a in range(len(dims)) if a != axis]),
                               mask.shape)
        if (mask & line).any():
            names.append(name)
            covered |= line
    where = " or ".join(f"{n} = 0" for n in names) if names and not (mask & ~covered).any() \
        else "these points"
    return {"fold": f"one pair, not {k}: at {where} a bilateral contact is frictionless and "
                    "is eliminated, and a single pair's singularity is a fold (the paper's "
                    "k = 1), which has no case letter"}


def sweep_summary(ds) -> dict:
    """How many points of a sweep lie in each region (the labels of the region map),
    the grid, and whether every chunk was computed.

    Examples
    --------
    >>> import ncopt
    >>> ds = ncopt.sweep("problems/painleve_klein.py", grid={"mu1": [0.1, 3.0]},
    ...                  fixed={"mu2": 3.0})
    >>> sweep_summary(ds)["regions"]
    {'paradox (not P)': 2}
    """
    from .plot import region_labels

    variable, labels, names = region_labels(ds)
    counts = np.bincount(labels.reshape(-1), minlength=len(names))
    return {"variable": variable,
            "regions": {n: int(c) for n, c in zip(names, counts, strict=True)},
            "grid": {n: [float(ds[n].min()), float(ds[n].max()), int(ds[n].size)]
                     for n in ds[variable].dims},
            "exact_points": int(ds.attrs["exact_points"]),
            "complete": bool(ds.attrs.get("complete", 1)),
            "fixed": json.loads(ds.attrs.get("fixed", "{}"))}


def _num(v) -> str:
    return "-" if v is None else (f"{v:.6g}" if v != 0 else "0")


#: Entries below this fraction of a vector's largest entry are rounding noise of float
#: mechanics (a few ulps of the computation) and print as 0; JSON keeps the floats.
NOISE = 2.0 ** -46


def vector_text(values, names=None) -> str:
    """A float vector on one line, ``name = value`` when named; noise prints as 0."""
    vals = [float(v) for v in values]
    top = max((abs(v) for v in vals if math.isfinite(v)), default=0.0)
    text = ["0" if abs(v) <= NOISE * top else ("0" if v == 0 else f"{v:.6g}") for v in vals]
    if names:
        return ", ".join(f"{n} = {t}" for n, t in zip(names, text, strict=True))
    return "(" + ", ".join(text) + ")"


#: What the worst loads' ``q`` is, by the search's load space (AdversarialLoads.space).
SPACE_LINES = {
    "q": "q: the LCP's load (B* = A1^-1 B of (3.2)) scaled to unit length; a positive "
         "multiple of a load has the same solutions",
    "B": "q: a load B of (2.3) (A1 is singular, so there is no LCP load B*) scaled to unit "
         "length; a positive multiple of a load has the same solutions",
    "Q": "q: the applied generalised forces Q (the circular friction cone has no LCP "
         "load); each was solved on its own",
}


def load_lines(adv: dict) -> list[str]:
    """How the worst loads' ``q``, ``t`` and load parameter values relate, with the
    numbers of each load (from :meth:`AdversarialLoads.as_dict`).

    ``q`` is a load of the LCP (B* = A1^-1 B of (3.2)) scaled to unit length (solution
    counts do not change under positive scaling); for a singular A1 a load B of (2.3),
    for the circular cone the applied forces (:data:`SPACE_LINES`).  With a load
    family, the LCP load of the problem whose load parameters change by ``t`` from
    their values is
    ``q0 + D t`` (:meth:`ContactProblem.load_family`), and ``q = s (q0 + D t)`` with
    ``s > 0``: the parameter values printed in brackets are that problem's.
    """
    fam = adv.get("family")
    space = adv.get("space", "q")
    lines = [SPACE_LINES.get(space, SPACE_LINES["q"])]
    if fam is None:
        return lines
    names = fam["names"] or [f"t{i + 1}" for i in range(len(fam["D"][0]) if fam["D"] else 0)]
    lines.append("each q = s (q0 + D t), s > 0: q0 + D t is the LCP load when the load "
                 f"parameters {', '.join(names)} change by t from this problem's values "
                 "(the values in brackets); q0 = " + vector_text(fam["q0"]))
    q0, D = np.array(fam["q0"], dtype=float), np.array(fam["D"], dtype=float)
    for key, title in (("multiple", "most solutions"), ("no_solution", "no solution")):
        a = adv.get(key)
        if a is None or a.get("t") is None:
            continue
        member = q0 + D.reshape(len(q0), -1) @ np.array(a["t"], dtype=float)
        scale = float(np.dot(member, a["q"]) / np.dot(member, member)) if member.any() \
            else math.nan
        change = ", ".join(f"d{n} = {float(v):+.6g}" for n, v in zip(names, a["t"], strict=True))
        lines.append(f"{title}: t = ({change}), s = {scale:.6g}")
    return lines


def _solve_lines(s: dict) -> list[str]:
    """The solutions for the problem's own load: each with its accelerations, or, for a
    continuum, its pieces: what varies over them and what is the same for all (the
    solutions the method reported are only vertices of the pieces)."""
    lines = [f"solutions for this load: {s['summary']}"]
    if s.get("pieces_summary"):
        lines += [f"  {line}" for line in s["pieces_summary"]]
        n = len(s["solutions"])
        lines.append(f"  (the method's {n} solution{'s' if n != 1 else ''} are vertices of "
                     "these pieces; --json lists each)")
        return lines
    for i, sol in enumerate(s["solutions"], 1):
        lines.append(f"  {i}. {sol['summary']}")
        for title, key in (("accelerations", "accelerations"),
                           ("gap accelerations", "gap_accelerations")):
            v = sol.get(key)
            if v:  # named by coordinate and contact, or (circular cone) a plain list
                text = vector_text(v.values(), list(v)) if isinstance(v, dict) \
                    else vector_text(v)
                lines.append(f"     {title:18s} {text}")
    return lines


def format_report(report: dict, header: str = "") -> str:
    """The report as text: the summary line of every section's result, laid out."""
    lines = [header] if header else []
    lines += _solve_lines(report["solve"])
    c = report["certificate"]
    lines.append(f"{criterion_title(c.get('criterion'))}: {c['summary']}")
    verdict = {True: "yes", False: "NO", None: "not finished within the time limit"}
    lines.append(f"  method {c['method']}: {c['reason']}; verified exactly: "
                 f"{verdict[c['verified']]}")
    g = report["singularity"]
    lines.append(f"singularity: not classified ({g['skipped']})" if "skipped" in g
                 else f"singularity: {g['summary']}")
    a = report["adversarial"]
    if "skipped" in a:
        lines.append(f"worst loads: not searched ({a['skipped']})")
    else:
        forces = a.get("space") == "Q" or a.get("applied_forces")
        fam = ("every applied force" if forces else "every load") \
            if a["vary"] is None else "loads " + ", ".join(a["vary"])
        head, *rest = a["summary"].splitlines()
        lines.append(f"worst loads over {fam}: {head}")
        lines += [f"  {line}" for line in rest]
        lines += [f"  {line}" for line in load_lines(a)]
        cert = (a["no_solution"] or {}).get("certificate")
        if cert is not None:
            lines.append("  certificate of non-existence "
                         + ("verified" if cert["verified"] else "FAILED") + " in exact arithmetic")
        lines += [f"  note: {n}" for n in a["notes"]]
    if "sweep" in report:
        sw = report["sweep"]
        grid = ", ".join(f"{n} in [{lo:g}, {hi:g}] ({n_} points)"
                         for n, (lo, hi, n_) in sw["grid"].items())
        lines.append(f"region map ({sw['what']}) over {grid}:")
        total = sum(sw["regions"].values()) or 1
        notes = sw.get("fewer_pairs", {})
        lines += [f"  {name}: {100 * n / total:.1f}% of the grid"
                  + (f" ({notes[name]})" if name in notes else "")
                  for name, n in sw["regions"].items()]
        if not sw["complete"]:
            lines.append("  (time limit reached: part of the grid was not computed)")
        if "file" in sw:
            lines.append(f"sweep data: {sw['file']}")
    lines += [f"figure: {f}" for f in report["figures"]]
    lines += [f"note: {note}" for note in report.get("notes", ())]
    if "report" in report:
        lines.append(f"report: {report['report']}")
    lines.append(f"time {report['time']:.3g} s")
    return "\n".join(lines)
