"""Error against run time (work-precision) for every method, on three families of scenes.

Every problem here comes from mechanics (the scene modules in ``problems/``):

* **ordinary** -- the Painleve-Klein rod in its four contact configurations, Painleve's
  rod with and without the paradox, a zigzag of hinged rods with three feet;
* **stiff** -- mass ratios up to 1e8 along a zigzag of rods (mass-matrix condition
  number ~1e9), radii of gyration down to 1e-6 (the Painleve-Klein rod's mass matrix
  ``diag(1, 1, k^2)`` then has condition number 1e12);
* **extreme** -- friction coefficients within 1e-9 (relative) of a region boundary
  from the closed forms (the bilateral rod's (2.9) ``mu1 + mu2 = 2 cot(phi)``,
  Painleve's ``mu = (1 + 3 cos^2 theta) / (3 sin theta cos theta)``), nearly
  perpendicular rods (``phi = pi/2 - 1e-6, pi/2 - 1e-9``: ``b = l cos(phi) -> 0``), loads
  from 1e-12 to 1e12, and mu up to 100.

The reference is exact enumeration (every solution, exactly).  For each method and
accuracy setting a row records the time and the error:

* ``error`` -- the largest distance from a returned solution to the exact solution set,
  relative to the size of that exact solution (``max(|dz|, |dw|) / max(|z|, |w|)``);
  0 when nothing is returned and nothing exists;
* ``missed``, ``spurious`` -- exact solutions with no returned one within 1e-6, and
  returned solutions with no exact one within 1e-6;
* ``set_error`` -- the Hausdorff distance between the returned and the exact sets,
  counting a missed solution as 1 (so incomplete methods show what they miss);
* ``residual`` -- the worst residual ncopt recomputes from the problem.

``flagged`` says whether the method itself warned (a FAILED or LIMIT_REACHED status,
``degenerate``, or ``info["inaccurate"]``).  The stability requirement checked by the
tests: an unflagged answer has no spurious solution and ``error <= 1e-9``, and an
unflagged *complete* answer misses nothing.

Functions return plain rows (dicts); :func:`write_csv` and :func:`plot_work_precision`
write them.  matplotlib is imported only by the plot function (Agg, no pyplot).

References
----------
Ivanov (2003), (2.5)-(2.9) and the rod of Painleve; E. Hairer, G. Wanner, *Solving
Ordinary Differential Equations II* (work-precision diagrams); qpbenchmark (one run,
ratios, worst-case errors).
"""

from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["BenchScene", "scenes", "settings", "run", "write_csv", "plot_work_precision",
           "summarize", "FAMILIES", "TOLERANCE"]

FAMILIES = ("ordinary", "stiff", "extreme")
#: BenchScene.path of the random multibody systems (:func:`multibody_problem`).
MULTIBODY = "multibody"
#: Distance under which a returned solution counts as the exact one.
MATCH = 1e-6
#: The error an unflagged answer may have (every method polishes exactly).
TOLERANCE = 1e-9
COLUMNS = ("scene", "family", "method", "setting", "time", "error", "missed", "spurious",
           "set_error", "raw_error", "residual", "count", "exact_count", "complete", "degenerate",
           "flagged", "status")


@dataclass(frozen=True)
class BenchScene:
    """One problem of the study: a scene module at given options and parameters."""

    family: str
    label: str
    path: str
    options: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        """``family/label`` -- the scene column of the table names the family."""
        return f"{self.family}/{self.label}"


def multibody_problem(k: int = 8, n: int | None = None, cond: float = 1e2,
                      mu_max: float = 1.0, load: float = 1.0, seed: int = 0):
    """A random multibody system at one instant, as a ContactProblem.

    n generalized coordinates (default k + 4) with an SPD mass matrix
    ``C = U diag(logspace(0, log10 cond)) U^T`` (U orthogonal), k unilateral sliding
    contacts with random unit normals J and tangents T (rows), friction coefficients
    uniform in [0, mu_max], random slip directions, and generalized forces of size
    ``load``.  This is the contact-space form ``M = J C^-1 J^T - J C^-1 T^T diag(mu s)``
    of the benchmark in ``benchmarks/bench_milp.py``.
    """
    from ..mechanics.contact_problem import ContactProblem

    rng = np.random.default_rng(seed)
    n = k + 4 if n is None else n
    U, _ = np.linalg.qr(rng.standard_normal((n, n)))
    C = U @ np.diag(np.logspace(0.0, math.log10(cond), n)) @ U.T
    C = 0.5 * (C + C.T)
    J = rng.standard_normal((k, n))
    J /= np.linalg.norm(J, axis=1, keepdims=True)
    T = rng.standard_normal((k, n))
    T /= np.linalg.norm(T, axis=1, keepdims=True)
    names = tuple(f"c{j}" for j in range(k))
    return ContactProblem.from_mechanics_values(
        scene="multibody", parameters={"k": k, "cond": cond, "mu_max": mu_max, "seed": seed},
        contact_names=names, kinds=("unilateral",) * k,
        coordinate_names=tuple(f"q{i}" for i in range(n)), C=C, h=np.zeros(n),
        Q=load * rng.standard_normal(n), J=J, Jdot_qdot=np.zeros(k), T=T,
        slip=rng.choice([-1.0, 1.0], k), gap=np.zeros(k), gap_rate=np.zeros(k),
        mu=rng.uniform(0.0, mu_max, k), q=np.zeros(n), qdot=np.zeros(n))


def contact_like_lcp(k: int, seed: int = 0):
    """The stress campaign's contact-like LCP (issue 17), the hard case of every time limit.

    ``C = A A^T + n I`` (A standard normal, n = k + 3), J and T standard normal (k x n),
    ``d = mu s`` with mu uniform in [0, 1] and random signs s, and
    ``M = J C^-1 J^T - J C^-1 T^T diag(d) - I``, q standard normal: far from a P-matrix.
    """
    from ..lcp.data import LCP

    rng = np.random.default_rng(seed)
    n = k + 3
    A = rng.standard_normal((n, n))
    C = A @ A.T + n * np.eye(n)
    J, T = rng.standard_normal((k, n)), rng.standard_normal((k, n))
    d = rng.uniform(0.0, 1.0, k) * rng.choice([-1.0, 1.0], k)
    Ci = np.linalg.inv(C)
    return LCP(J @ Ci @ J.T - J @ Ci @ T.T @ np.diag(d) - np.eye(k), rng.standard_normal(k))


def _problems_dir() -> Path:
    return Path(__file__).resolve().parents[2] / "problems"


def scenes(quick: bool = False, problems_dir=None) -> list[BenchScene]:
    """The scenes of the study (a subset with ``quick``), each a :class:`BenchScene`."""
    d = Path(problems_dir) if problems_dir is not None else _problems_dir()
    klein, rod, zig = (str(d / "painleve_klein.py"), str(d / "painleve_rod.py"),
                       str(d / "zigzag.py"))
    bb = {"contacts": ("bilateral", "bilateral")}
    uu = {"contacts": ("unilateral", "unilateral")}
    phi = 0.6
    cot2 = 2.0 / math.tan(phi)  # (2.9): mu1 + mu2 < 2 cot(phi) for no paradox
    th = math.atan(2.0) + 0.15
    mu_rod = (1 + 3 * math.cos(th) ** 2) / (3 * math.sin(th) * math.cos(th))
    out = [
        BenchScene("ordinary", "klein bilateral mu=(0.3,0.2)", klein, bb),
        BenchScene("ordinary", "klein unilateral mu=(0.5,1.2)", klein, uu,
                   {"mu1": 0.5, "mu2": 1.2}),
        BenchScene("ordinary", "rod mu=1.5 theta=1.1 spinning", rod, {},
                   {"mu": 1.5, "theta": 1.1, "thetadot": 5.0}),
        BenchScene("ordinary", "zigzag 2 apexes mu=0.4", zig, {"apexes": 2}, {"mu": 0.4}),
        BenchScene("stiff", "zigzag mass ratio 1e8", zig, {"apexes": 1},
                   {"mass_ratio": 1e8, "gyration": 1e-3, "mu": 0.5}),
        BenchScene("stiff", "klein gyration 1e-6 cond(C)=1e12", klein, bb,
                   {"k": 1e-6, "mu1": 0.3, "mu2": 0.2}),
        BenchScene("stiff", "zigzag 3 apexes mass ratio 1e8", zig, {"apexes": 3},
                   {"mass_ratio": 1e8, "gyration": 1e-2, "mu": 0.8}),
        BenchScene("extreme", "klein mu1+mu2=2cot(phi)(1-1e-9)", klein, bb,
                   {"phi": phi, "mu2": 0.3, "mu1": cot2 * (1 - 1e-9) - 0.3}),
        BenchScene("extreme", "klein phi=pi/2-1e-9 (b->0)", klein, bb,
                   {"phi": math.pi / 2 - 1e-9, "mu1": 0.3, "mu2": 0.2}),
        BenchScene("extreme", "klein load Y=-1e12", klein, bb, {"Y": -1e12}),
        BenchScene("extreme", "rod mu=100", rod, {}, {"mu": 100.0, "theta": 0.8,
                                                    "thetadot": 3.0}),
    ]
    out += [
        BenchScene("ordinary", "multibody k=8", MULTIBODY, {},
                   {"k": 8, "mu_max": 1.5, "seed": 7}),
        BenchScene("stiff", "multibody k=8 cond(C)=1e12", MULTIBODY, {},
                   {"k": 8, "cond": 1e12, "mu_max": 1.5, "seed": 0}),
    ]
    if not quick:
        out += [
            BenchScene("ordinary", "multibody k=14", MULTIBODY, {},
                       {"k": 14, "mu_max": 2.0, "seed": 3}),
            BenchScene("stiff", "multibody k=12 cond(C)=1e12", MULTIBODY, {},
                       {"k": 12, "cond": 1e12, "mu_max": 1.0, "seed": 5}),
            BenchScene("extreme", "multibody k=10 load 1e12 mu<=100", MULTIBODY, {},
                       {"k": 10, "mu_max": 100.0, "load": 1e12, "seed": 8}),
            BenchScene("ordinary", "klein unilateral-bilateral", klein,
                       {"contacts": ("unilateral", "bilateral")}),
            BenchScene("ordinary", "klein bilateral-unilateral mu=(0.9,0.9)", klein,
                       {"contacts": ("bilateral", "unilateral")}, {"mu1": 0.9, "mu2": 0.9}),
            BenchScene("ordinary", "rod mu=0.5", rod, {}, {"mu": 0.5}),
            BenchScene("stiff", "zigzag mass ratio 1e4", zig, {"apexes": 1},
                       {"mass_ratio": 1e4, "gyration": 1e-2, "mu": 0.5}),
            BenchScene("stiff", "zigzag 2 apexes mass ratio 1e8 mu=1.2", zig, {"apexes": 2},
                       {"mass_ratio": 1e8, "gyration": 1e-3, "mu": 1.2}),
            BenchScene("stiff", "rod gyration 1e-6", rod, {}, {"k": 1e-6, "mu": 0.5}),
            BenchScene("stiff", "klein unilateral gyration 1e-6", klein, uu,
                       {"k": 1e-6, "mu1": 0.3, "mu2": 0.4}),
            BenchScene("extreme", "klein mu1+mu2=2cot(phi)(1+1e-9)", klein, bb,
                       {"phi": phi, "mu2": 0.3, "mu1": cot2 * (1 + 1e-9) - 0.3}),
            BenchScene("extreme", "klein phi=pi/2-1e-6 (b->0)", klein, bb,
                       {"phi": math.pi / 2 - 1e-6, "mu1": 0.3, "mu2": 0.2}),
            BenchScene("extreme", "klein load Y=-1e-12", klein, bb, {"Y": -1e-12}),
            BenchScene("extreme", "rod mu at the paradox boundary (1+1e-9)", rod, {},
                       {"theta": th, "mu": mu_rod * (1 + 1e-9), "thetadot": 0.0}),
            BenchScene("extreme", "rod mu at the paradox boundary (1-1e-9)", rod, {},
                       {"theta": th, "mu": mu_rod * (1 - 1e-9), "thetadot": 0.0}),
            BenchScene("extreme", "zigzag g=1e12 mu=100", zig, {"apexes": 1},
                       {"g": 1e12, "mu": 100.0}),
            BenchScene("extreme", "klein unilateral mu=100", klein, uu,
                       {"mu1": 100.0, "mu2": 100.0}),
        ]
    return out


def settings(quick: bool = False) -> list[tuple[str, str, dict]]:
    """``(method, setting label, options)`` -- each method over its accuracy settings."""
    out = [
        ("enumerate", "exact", {}),
        ("milp", "tol=1e-6", {"feasibility_tol": 1e-6}),
        ("milp", "tol=1e-9", {"feasibility_tol": 1e-9}),
        ("mpcc", "starts=2 eps=1e-4", {"starts": 2, "eps_end": 1e-4}),
        ("mpcc", "starts=8 eps=1e-10", {"starts": 8, "eps_end": 1e-10}),
        ("lemke", "pivot_tol=1e-6", {"pivot_tol": 1e-6}),
        ("lemke", "pivot_tol=1e-12", {"pivot_tol": 1e-12}),
    ]
    if not quick:
        out += [
            ("milp", "tol=1e-11", {"feasibility_tol": 1e-11}),
            ("milp", "highs tol=1e-9", {"engine": "highs", "feasibility_tol": 1e-9}),
            ("mpcc", "starts=16 eps=1e-14", {"starts": 16, "eps_end": 1e-14}),
            ("lemke", "pivot_tol=1e-9", {"pivot_tol": 1e-9}),
        ]
    return out


def _pairs(sols) -> list[tuple[np.ndarray, np.ndarray]]:
    return [(np.asarray(s.z, dtype=float), np.asarray(s.w, dtype=float)) for s in sols.solutions]


def _distance(a, b) -> float:
    (za, wa), (zb, wb) = a, b
    num = max(float(np.max(np.abs(za - zb), initial=0.0)),
              float(np.max(np.abs(wa - wb), initial=0.0)))
    den = max(float(np.max(np.abs(zb), initial=0.0)), float(np.max(np.abs(wb), initial=0.0)))
    if num == 0.0:
        return 0.0
    return num / den if den > 0 else math.inf


def compare(found, exact) -> dict:
    """Error measures of ``found`` (a Solutions) against ``exact`` (the reference)."""
    F, E = _pairs(found), _pairs(exact)
    continuum = exact.count == math.inf
    to_exact = [min((_distance(f, e) for e in E), default=math.inf) for f in F]
    to_found = [min((_distance(e, f) for f in F), default=math.inf) for e in E]
    error = max(to_exact, default=0.0)
    spurious = sum(d > MATCH for d in to_exact)
    missed = 0 if continuum else sum(d > MATCH for d in to_found)
    set_error = min(1.0, max(max(to_exact, default=0.0),
                             0.0 if continuum else max(to_found, default=0.0)))
    if continuum and found.count != math.inf:
        missed, set_error = 1, 1.0  # infinitely many solutions, reported as finitely many
    return {"error": min(error, 1.0) if math.isfinite(error) else 1.0, "missed": int(missed),
            "spurious": int(spurious), "set_error": float(set_error)}


def _lcp_points(lcp) -> list:
    """The exact solutions ``(z, w)`` of an LCP, in its own coordinates."""
    from ..solvers.enumerate_ import enumerate_

    res = enumerate_(lcp)
    return [(np.asarray(f.z, dtype=float), lcp.M @ np.asarray(f.z, dtype=float) + lcp.q)
            for f in res.solutions]


def _raw_error(sols, ref) -> float:
    """Worst distance of the method's float points *before* exact polishing (its
    ``info["raw_z"]``, in the LCP's coordinates) to the exact solutions; nan if none."""
    raw = sols.info.get("raw_z") or ()
    if not raw or sols.lcp is None:
        return math.nan
    lcp = sols.lcp
    d = [min((_distance((z, lcp.M @ z + lcp.q), e) for e in ref), default=1.0) for z in raw]
    return float(min(max(d), 1.0))


def flagged(sols) -> bool:
    """Did the method itself warn that this answer may be off?"""
    from ..solvers import Status

    return bool(sols.status in (Status.FAILED, Status.LIMIT_REACHED) or sols.degenerate
                or sols.info.get("inaccurate", False))


def run(scene_list=None, setting_list=None, *, quick: bool = False, time_limit: float = 20.0,
        progress=False) -> list[dict]:
    """Solve every scene with every method and setting; one row per run.

    Parameters
    ----------
    scene_list, setting_list : optional
        Defaults :func:`scenes` and :func:`settings` (``quick`` subsets).
    time_limit : float, optional
        Passed to every method (seconds per solve).
    progress : bool or callable, optional
        True: a progress bar over the runs (tqdm, on stderr); a callable is called with
        each finished row.
    """
    from tqdm.auto import tqdm

    from .._common import validate as iv
    from ..mechanics.scene_files import load_scene
    from ..solvers import solve

    time_limit = iv.time_limit(time_limit)
    scene_list = scenes(quick) if scene_list is None else scene_list
    setting_list = settings(quick) if setting_list is None else setting_list
    report = progress if callable(progress) else None
    bar = tqdm(total=len(scene_list) * len(setting_list), unit="run", desc="bench",
               disable=report is not None or not iv.flag("progress", progress))
    loaded: dict = {}
    rows = []
    with bar:
        for sc in scene_list:
            bar.set_postfix_str(sc.name, refresh=False)
            if sc.path == MULTIBODY:
                prob = multibody_problem(**sc.params)
            else:
                key = (sc.path, tuple(sorted(sc.options.items())))
                if key not in loaded:
                    loaded[key] = load_scene(sc.path, **sc.options)
                prob = loaded[key].problem(**sc.params)
            exact = solve(prob, method="enumerate")
            ref = _lcp_points(exact.lcp)
            for method, label, opts in setting_list:
                t0 = time.perf_counter()
                sols = exact if method == "enumerate" else solve(prob, method=method,
                                                                 time_limit=time_limit, **opts)
                wall = exact.time if method == "enumerate" else time.perf_counter() - t0
                row = {"scene": sc.name, "family": sc.family, "method": method,
                       "setting": label, "time": wall, "residual": float(sols.residual),
                       "count": sols.count, "exact_count": exact.count,
                       "complete": sols.complete, "degenerate": sols.degenerate,
                       "flagged": flagged(sols), "status": sols.status.value}
                row.update(compare(sols, exact))
                row["raw_error"] = _raw_error(sols, ref)
                rows.append(row)
                bar.update(1)
                if report is not None:
                    report(row)
    return rows


def write_csv(rows, path) -> Path:
    """Write the rows as CSV (the columns of :data:`COLUMNS`)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in COLUMNS})
    return path


_FLOATS = ("time", "error", "set_error", "raw_error", "residual", "count", "exact_count")
_INTS = ("missed", "spurious")
_BOOLS = ("complete", "degenerate", "flagged")


def read_csv(path) -> list[dict]:
    """The rows of a study written by :func:`write_csv` (e.g. to draw it again).

    Raises
    ------
    ProblemError
        The file is missing, or a column of :data:`COLUMNS` is absent or unreadable.
    """
    from ..errors import ProblemError

    path = Path(path)
    try:
        with path.open(newline="") as fh:
            table = list(csv.DictReader(fh))
    except OSError as exc:
        raise ProblemError(f"{str(path)!r} cannot be read: {exc.strerror}") from None
    rows = []
    for line, r in enumerate(table, 2):
        missing = [c for c in COLUMNS if r.get(c) is None]
        if missing:
            raise ProblemError(f"{path}, line {line}: no column {', '.join(missing)}")
        try:
            row = dict(r)
            row.update({k: float(r[k]) for k in _FLOATS})
            row.update({k: int(r[k]) for k in _INTS})
        except ValueError as exc:
            raise ProblemError(f"{path}, line {line}: {exc}") from None
        row.update({k: r[k] == "True" for k in _BOOLS})
        rows.append(row)
    return rows


def summarize(rows) -> list[dict]:
    """Per family, method and setting: median time, worst error, totals of missed and
    spurious solutions, and how many answers were flagged."""
    groups: dict = {}
    for r in rows:
        groups.setdefault((r["family"], r["method"], r["setting"]), []).append(r)
    out = []
    for (family, method, setting), rs in groups.items():
        out.append({"family": family, "method": method, "setting": setting,
                    "time": float(np.median([r["time"] for r in rs])),
                    "error": max(r["error"] for r in rs),
                    "set_error": max(r["set_error"] for r in rs),
                    "raw_error": max((r["raw_error"] for r in rs
                                      if not math.isnan(r.get("raw_error", math.nan))),
                                     default=math.nan),
                    "missed": sum(r["missed"] for r in rs),
                    "spurious": sum(r["spurious"] for r in rs),
                    "flagged": sum(bool(r["flagged"]) for r in rs), "runs": len(rs),
                    "unflagged_wrong": sum(1 for r in rs if not r["flagged"] and (
                        r["spurious"] or r["error"] > TOLERANCE
                        or (r["complete"] and r["missed"])))})
    return out


_MARKERS = {"enumerate": "s", "milp": "o", "mpcc": "^", "lemke": "D"}
_COLOURS = {"enumerate": "tab:blue", "milp": "tab:green", "mpcc": "tab:orange",
            "lemke": "tab:red"}


def plot_work_precision(rows, path, *, measure: str = "error", floor: float = 1e-17):
    """Work-precision diagram: ``measure`` (worst over a family) against median time,
    log-log, one panel per family, one line per method through its settings (dashed,
    hollow: the float points before exact polishing).

    A zero error cannot be drawn on a log axis: zeros are drawn in a shaded band at
    ``floor``, the methods side by side inside it, and the band's tick reads "0
    (exact)".  Missed and spurious solutions (``-m/+s``) are listed, per setting, in
    a small legend placed where it hides no point.

    Returns the matplotlib Figure (also saved to ``path``).
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    summary = summarize(rows)
    fams = [f for f in FAMILIES if any(s["family"] == f for s in summary)]
    fig = Figure(figsize=(4.4 * max(len(fams), 1), 4.4), layout="constrained")
    axes = fig.subplots(1, max(len(fams), 1), squeeze=False)[0]
    methods = [m for m in _MARKERS if any(s["method"] == m for s in summary)]

    def drawn(value: float, rank: int) -> float:
        # zero (exact) errors inside the band, one height per method so none hides another
        return value if value > floor else floor * 10 ** (0.2 * (rank - 1.5))

    for ax, fam in zip(axes, fams, strict=False):
        ax.axhspan(floor * 10 ** -0.5, floor * 10 ** 0.5, color="0.92", zorder=0, lw=0)
        misses, top = [], floor
        for rank, method in enumerate(methods):
            pts = sorted((s for s in summary if s["family"] == fam and s["method"] == method),
                         key=lambda s: s["time"])
            if not pts:
                continue
            style = dict(marker=_MARKERS[method], color=_COLOURS[method])
            top = max([top] + [s[measure] for s in pts]
                      + [s["raw_error"] for s in pts if not math.isnan(s["raw_error"])])
            ax.plot([s["time"] for s in pts], [drawn(s[measure], rank) for s in pts],
                    linewidth=1, **style)
            raw = [s for s in pts if measure == "error" and not math.isnan(s["raw_error"])]
            if raw:
                ax.plot([s["time"] for s in raw], [drawn(s["raw_error"], rank) for s in raw],
                        linestyle="--", linewidth=0.8, fillstyle="none", **style)
            misses += [Line2D([], [], ls="", ms=5, label=f"{s['setting']}: "
                              f"-{s['missed']}/+{s['spurious']}", **style)
                       for s in pts if s["missed"] or s["spurious"]]
        if misses:
            ax.legend(handles=misses, loc="best", fontsize=6, title_fontsize=6,
                      title="missed / spurious solutions", framealpha=0.9)
        ax.set_xscale("log")
        ax.set_yscale("log")
        _zero_axis(ax, floor, top)
        ax.set_xlabel("median time per problem [s]")
        ax.set_title(fam)
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylabel({"error": "worst distance to exact solutions",
                        "set_error": "worst set distance (missed = 1)"}.get(measure, measure))
    handles = [Line2D([], [], marker=_MARKERS[m], color=_COLOURS[m], label=m) for m in methods]
    if measure == "error":
        handles.append(Line2D([], [], marker="o", color="0.4", ls="--", fillstyle="none",
                              label="before the exact polish"))
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize=8,
               frameon=False)
    fig.savefig(path, dpi=110)
    return fig


def _zero_axis(ax, floor: float, top: float) -> None:
    """Decade ticks from 10 floor up to the data, and the floor labelled "0 (exact)"."""
    from matplotlib.ticker import FixedLocator, NullLocator

    lo = round(math.log10(floor)) + 2
    hi = max(lo, math.ceil(math.log10(top)) if top > floor else lo)
    step = max(1, math.ceil((hi - lo + 1) / 6))
    decades = list(range(hi, lo - 1, -step))[::-1]
    ax.yaxis.set_major_locator(FixedLocator([floor] + [10.0 ** e for e in decades]))
    ax.yaxis.set_minor_locator(NullLocator())
    ax.set_yticklabels(["0 (exact)"] + [f"$10^{{{e}}}$" for e in decades])
    ax.set_ylim(floor * 10 ** -0.7, 10.0 ** (hi + 0.3))
