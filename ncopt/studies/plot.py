"""Pictures: the load plane of the paper's Figs 2 and 3, and region maps like Fig. 1.

Each public function draws one kind of picture and returns the matplotlib Figure;
matplotlib is imported inside the functions (``pip install ncopt[plot]``), and no
global pyplot state is touched (figures are made with ``matplotlib.figure.Figure``,
so they can be saved with ``fig.savefig`` from any backend).

* :func:`load_plane` -- for k = 1 the graph of the defining mapping (Fig. 2); for
  k = 2 the images ``S*(L_j)`` of the quadrants of the z-plane, the rays e1', e2',
  s1, s2 and the number of solutions in every sector of the B*-plane (Fig. 3).
* :func:`region_map` -- a variable of a :func:`ncopt.sweep` dataset over one or two
  parameters (``is_p``, ``kind``, ``case`` or ``count``), as the regions of Fig. 1b-c.

References
----------
Ivanov (2003), section 3, (3.2), Figs 2 and 3.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from ..errors import OptionError, ProblemError

__all__ = ["load_plane", "region_map", "region_labels", "region_colour", "structure_lines"]

#: Images of the quadrants, by support a of z (paper: L1 z > 0, L2 z1 < 0 < z2, ...).
_QUADRANT = {(): "S*(L1)", (0,): "S*(L2)", (0, 1): "S*(L3)", (1,): "S*(L4)"}
_COLOURS = {(): "tab:blue", (0,): "tab:orange", (0, 1): "tab:green", (1,): "tab:purple"}


def load_plane(obj, *, ax=None, vary=None, marks=None, radius: float = 1.0):
    """The load-plane picture of a k = 1 or k = 2 problem (the paper's Fig. 2 or 3).

    Parameters
    ----------
    obj : LCP, DefiningMapping or ContactProblem
        With one or two complementary pairs.
    ax : matplotlib Axes, optional
        Draw into these axes; by default a new Figure is made.
    vary : sequence of str, optional
        k = 2, a ContactProblem: draw the load family ``q0 + D t`` of these load
        parameters when it is a line (e.g. ``("M",)`` at Y = 0, Painleve's (2.11)).
    marks : mapping of str to array_like, optional
        Loads to mark, e.g. ``{"multiple": adv.multiple.q}``.
    radius : float, optional
        Length of the drawn rays.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Loads are the LCP's q (B* of (3.2)); when A1 is singular, the B of (2.3).  Counts
    are exact (:func:`ncopt.classify`); every sector is labelled, narrow wedges too.

    Examples
    --------
    >>> import ncopt
    >>> from ncopt.studies.plot import load_plane
    >>> fig = load_plane(ncopt.LCP([[1.0, 2.0], [2.0, 1.0]], [0.0, 0.0]))   # a cusp, case b
    >>> fig.axes[0].get_title()
    'cusp (case b): solution counts {1, 3}'
    """
    from ..analysis.cones import ConeSystem
    from ..analysis.singularities import classify
    from ..lcp.view import as_problem

    view = as_problem(obj)
    sing = classify(view)
    if sing.k not in (1, 2):
        raise ProblemError(f"load_plane draws problems with k = 1 or 2 complementary pairs "
                           f"(the paper's Figs 2 and 3); obj has k = {sing.k}")
    fig, ax = _figure(ax)
    cs = ConeSystem(view)
    if sing.k == 1:
        _draw_fig2(ax, cs, sing, radius)
    else:
        _draw_fig3(ax, sing, radius)
        if vary is not None:
            _draw_family(ax, view, vary, radius)
    for label, q in (marks or {}).items():
        q = np.asarray(q, dtype=float).reshape(-1)
        xy = (0.0, q[0]) if sing.k == 1 else (q[0], q[1])  # k = 1: a load is on the B axis
        ax.plot(*xy, "k*", ms=10, zorder=6)
        a = _label_side(xy, sing, radius)
        ax.annotate(label, xy, textcoords="offset points", xytext=(24 * math.cos(a),
                                                                   24 * math.sin(a)),
                    ha="center", va="center", fontsize=9, zorder=6,
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
    # below the axes, so that it hides no sector, ray or mark
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=3, fontsize=8,
              frameon=False)
    ax.set_title(_title(sing) + _problem_line(view))
    return fig


def _label_side(xy, sing, R: float) -> float:
    """The direction (an angle) in which to write a mark's label: across the radial
    direction, on the side farther from every ray and ray name."""
    a = math.atan2(xy[1], xy[0])
    if sing.k != 2:
        return a + math.pi / 2
    points = [t * R * _unit(v) for v in sing.rays.values() for t in np.linspace(0.1, 1.07, 12)]

    def clearance(side):
        p = np.asarray(xy) + 0.15 * R * np.array([math.cos(side), math.sin(side)])
        return min((float(np.linalg.norm(p - q)) for q in points), default=math.inf)

    return max((a + math.pi / 2, a - math.pi / 2), key=clearance)


def _problem_line(obj) -> str:
    """For a contact problem, a second title line: its scene and parameter values."""
    from ..lcp.view import as_problem

    prob = as_problem(obj).contact
    if prob is None:
        return ""
    return "\n" + _wrap(f"{prob.scene} at", [f"{n} = {v:.4g}"
                                             for n, v in prob.parameters.items()], 60)


def _wrap(head: str, items: list[str], width: int) -> str:
    """``head item, item, ...`` in lines of at most ``width`` characters, never breaking
    an item."""
    lines = [head]
    for i, item in enumerate(items):
        piece = item + ("," if i < len(items) - 1 else "")
        if len(lines[-1]) + 1 + len(piece) > width and lines[-1] != head:
            lines.append(piece)
        else:
            lines[-1] += " " + piece
    return "\n".join(lines)


def _figure(ax):
    if ax is not None:
        return ax.figure, ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5.5, 5.5), layout="constrained")
    return fig, fig.add_subplot()


def _title(sing) -> str:
    kind = sing.kind.replace("_", " ")
    case = f" (case {sing.case})" if sing.case else ""
    counts = "?" if sing.counts is None else ", ".join(map(str, sing.counts))
    return f"{kind}{case}: solution counts {{{counts}}}"


def _unit(v) -> np.ndarray:
    """A direction given exactly (ints or Fractions, possibly huge) as a unit float vector."""
    m = max(abs(Fraction(x)) for x in v)
    a = np.array([float(Fraction(x) / m) for x in v])
    return a / np.linalg.norm(a)


def _draw_fig3(ax, sing, R: float) -> None:
    """Fig. 3: quadrant images, rays and the count in every sector."""
    from matplotlib.patches import Polygon

    rays = {name: _unit(v) for name, v in sing.rays.items()}
    pre = "e" if sing.space == "q" else "A1 e"
    x_names = [f"{pre}1'" if sing.space == "q" else "A1 e1",
               f"{pre}2'" if sing.space == "q" else "A1 e2"]
    for support, label in _QUADRANT.items():
        gens = [("s" + str(i + 1)) if i in support else x_names[i] for i in range(2)]
        if not all(g in rays for g in gens):
            continue
        u, v = rays[gens[0]], rays[gens[1]]
        if abs(u[0] * v[1] - u[1] * v[0]) < 1e-12:  # a singular cone: a ray or a line
            ax.plot([0, R * u[0]], [0, R * u[1]], color=_COLOURS[support], lw=4, alpha=0.4)
            continue
        # the cone is the short arc from u to v (or v to u); fill it as a polygon
        a0, a1 = math.atan2(u[1], u[0]), math.atan2(v[1], v[0])
        span = (a1 - a0) % (2 * math.pi)
        if span > math.pi:
            a0, span = a1, 2 * math.pi - span
        t = np.linspace(a0, a0 + span, 40)
        pts = np.vstack([[0, 0], np.column_stack([0.9 * R * np.cos(t), 0.9 * R * np.sin(t)])])
        ax.add_patch(Polygon(pts, closed=True, color=_COLOURS[support], alpha=0.18, lw=0,
                             label=label))
    for name, v in rays.items():
        style = dict(color="k", lw=1.3) if name.startswith(("e", "A1")) else \
            dict(color="tab:red", lw=1.8)
        ax.annotate("", xy=(R * v[0], R * v[1]), xytext=(0, 0),
                    arrowprops=dict(arrowstyle="->", **style))
        ax.annotate(name, (1.07 * R * v[0], 1.07 * R * v[1]), ha="center", va="center",
                    color=style["color"], fontsize=11)
    for s in sing.sectors:
        span = (s.end_angle - s.start_angle) % (2 * math.pi) or 2 * math.pi
        a = s.start_angle + span / 2
        ax.text(0.62 * R * math.cos(a), 0.62 * R * math.sin(a), str(s.count), ha="center",
                va="center", fontsize=13, fontweight="bold",
                bbox=dict(boxstyle="circle,pad=0.2", fc="white", ec="0.6"))
    ax.axhline(0, color="0.8", lw=0.8, zorder=0)
    ax.axvline(0, color="0.8", lw=0.8, zorder=0)
    ax.set_xlim(-1.25 * R, 1.25 * R)
    ax.set_ylim(-1.25 * R, 1.25 * R)
    ax.set_aspect("equal")
    b = "B*" if sing.space == "q" else "B"
    ax.set_xlabel(f"{b}_1")
    ax.set_ylabel(f"{b}_2")


def _draw_fig2(ax, cs, sing, R: float) -> None:
    """Fig. 2: the graph z -> A1 z (z > 0), A2 z (z < 0) and the counts on each side."""
    p = float(cs.ox[0][0])
    n = -float(cs.oy[0][0])  # the slope for z < 0 is A2 (M in LCP form)
    scale = max(abs(p), abs(n), 1e-300)
    z = np.array([0.0, R])
    ax.plot(z, p / scale * z, color="k", lw=2, label="z > 0 (x = z, y = 0)")
    ax.plot(-z, -n / scale * z, color="tab:red", lw=2, label="z < 0 (x = 0, y = -z)")
    ax.axhline(0, color="0.7", lw=0.8)
    ax.axvline(0, color="0.7", lw=0.8)
    b = "B*" if sing.space == "q" else "B"
    for s in sing.sectors:
        y = 0.5 * R if s.load[0] > 0 else -0.5 * R
        ax.text(1.05 * R, y, f"{b} {'> 0' if s.load[0] > 0 else '< 0'}: {s.count}",
                ha="left", va="center", fontsize=11,
                bbox=dict(boxstyle="round", fc="white", ec="0.6"))
    ax.set_xlim(-1.1 * R, 1.6 * R)
    ax.set_ylim(-1.1 * R, 1.1 * R)
    ax.set_xlabel("z")
    ax.set_ylabel(f"{b} = S(z)")


def _draw_family(ax, view, vary, R: float) -> None:
    """The load family q0 + D t when it is a line (one varying load parameter)."""
    if view.contact is None:
        raise OptionError("vary names load parameters, which only a ContactProblem has")
    q0, D = view.contact.load_family(vary)
    if D.shape[1] != 1 or not np.any(D):
        return
    d = D[:, 0] / np.linalg.norm(D[:, 0])
    scale = max(float(np.linalg.norm(q0)), 1e-300)
    q0n = q0 / scale if np.any(q0) else q0
    t = np.linspace(-2 * R, 2 * R, 2)
    ax.plot(q0n[0] + t * d[0], q0n[1] + t * d[1], "--", color="tab:brown", lw=1.5,
            label=f"family: vary {', '.join(vary)}")


# -- region maps (Fig. 1) --------------------------------------------------------------
#: One colour per region, whatever the figure: the same label always has the same colour.
_REGION_COLOURS = {
    "regular": "#e6e6e6", "unique solution (P)": "#e6e6e6", "1 solution": "#e6e6e6",
    "paradox (not P)": "#e3907f",
    "fold": "#f5c396", "cusp": "#4c72b0", "double fold": "#8172b3", "singular": "#c44e52",
    "degenerate": "#937860",
    "0 solutions": "#c44e52", "2 solutions": "#dd8452", "3 solutions": "#4c72b0",
    "4 solutions": "#8172b3", "infinitely many": "#937860",
    "invalid": "#8c8c8c", "undecided / invalid": "#8c8c8c", "not computed": "#ffffff",
}
#: The paper's cases a-h of k = 2 (section 3), one colour each.
_CASE_COLOURS = {"a": "#ccb974", "b": "#64b5cd", "c": "#8172b3", "d": "#4c72b0",
                 "e": "#dd8452", "f": "#da8bc3", "g": "#55a868", "h": "#c44e52"}
_SPARE = ["#55a868", "#da8bc3", "#ccb974", "#64b5cd", "#b07aa1", "#9c755f", "#76b7b2"]


def region_colour(label: str) -> str:
    """The colour of a region label, the same in every figure.

    Examples
    --------
    >>> region_colour("cusp (case d)") == region_colour("cusp (case d)")
    True
    """
    import zlib

    if label in _REGION_COLOURS:
        return _REGION_COLOURS[label]
    if "(case " in label:
        return _CASE_COLOURS.get(label.split("(case ", 1)[1][:1], "#8c8c8c")
    kind = label.split(" (", 1)[0]
    if kind in _REGION_COLOURS:
        return _REGION_COLOURS[kind]
    return _SPARE[zlib.crc32(label.encode()) % len(_SPARE)]


def _order(label: str):
    """Regular / unique first, then by name; "undecided" and "not computed" last."""
    first = label in ("regular", "unique solution (P)", "1 solution")
    last = label in ("invalid", "undecided / invalid", "not computed")
    return (not first, last, label)


def region_labels(ds, variable: str | None = None):
    """The region of every point of a sweep, as the region map names it.

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`ncopt.sweep`.
    variable : str, optional
        ``"is_p"``, ``"kind"`` (combined with ``"case"``) or ``"count"``; by default the
        first of ``kind``, ``is_p``, ``count`` the dataset has.

    Returns
    -------
    variable : str
    index : ndarray of int
        Shaped like ``ds[variable]``: the position of each point's label in ``names``.
    names : list of str
        The region labels, regular first (e.g. ``"fold (case e)"``, ``"paradox (not
        P)"``, ``"3 solutions"``).
    """
    if variable is None:
        variable = next((v for v in ("kind", "is_p", "count") if v in ds), None)
        if variable is None:
            raise ProblemError("ds has none of the variables is_p, kind, case, count")
    if variable not in ds:
        raise OptionError(f"variable {variable!r} is not in the dataset "
                          f"(it has {', '.join(map(str, ds.data_vars))})")
    values = ds[variable].values
    flat = values.reshape(-1)
    if variable == "kind":
        cases = ds["case"].values.reshape(-1).astype(str) if "case" in ds else \
            np.full(flat.shape, "")
        text = [("not computed" if k == "not_computed" else k.replace("_", " "))
                + (f" (case {c})" if c else "") for k, c in zip(flat.astype(str).tolist(),
                                                                 cases.tolist(), strict=True)]
    elif variable == "is_p":
        text = ["undecided / invalid" if np.isnan(v) else
                "unique solution (P)" if v == 1 else "paradox (not P)" for v in flat.tolist()]
    else:
        text = ["undecided / invalid" if np.isnan(v) else "infinitely many" if v == math.inf
                else f"{v:g} solution{'' if v == 1 else 's'}" for v in flat.tolist()]
    if "computed" in ds:
        done = ds["computed"].values.reshape(-1)
        text = [t if d else "not computed" for t, d in zip(text, done.tolist(), strict=True)]
    names = sorted(set(text), key=_order)
    where = {n: i for i, n in enumerate(names)}
    index = np.array([where[t] for t in text], dtype=int).reshape(values.shape)
    return variable, index, names


def _fixed_text(ds, width: int = 70) -> str:
    """The sweep's fixed parameter values, wrapped (for a title's second line)."""
    import json

    try:
        fixed = json.loads(ds.attrs.get("fixed", "{}"))
    except ValueError:
        return ""
    if not fixed:
        return ""
    return _wrap("at", [f"{n} = {v:.4g}" for n, v in fixed.items()], width)


def structure_lines(ds, scene) -> list[tuple[str, float, str]]:
    """Grid lines on which the problem has fewer complementary pairs than elsewhere.

    A bilateral contact whose friction coefficient is 0 carries no complementary pair:
    it is eliminated (the paper's frictionless case), so on such a line -- typically
    ``mu = 0`` -- the map shows the singularity of the remaining pairs (for two
    contacts, k = 1: a fold or regular), not of the full problem.  Each value of each
    grid parameter is probed at two points inside the other axis (a third and two
    thirds along it).

    Returns
    -------
    list of (parameter, value, text)
    """
    from ..errors import SceneError

    dims = [d for d in ds.dims if d in ds.coords]
    fixed = {}
    try:
        import json

        fixed = json.loads(ds.attrs.get("fixed", "{}"))
    except ValueError:
        pass

    def pairs(params):
        try:
            prob = scene.problem(**fixed, **params)
        except SceneError:
            return None
        return prob

    out = []
    for d in dims:
        others = [o for o in dims if o != d]
        # two points inside the other axis (its ends may hold other special lines)
        ends = [{o: float(ds[o].values[(len(ds[o]) - 1) * j // 3]) for o in others}
                for j in (1, 2)] if others else [{}]
        ks = {}
        for v in ds[d].values.tolist():
            probs = [pairs({d: v, **e}) for e in ends]
            if any(p is None for p in probs):
                continue
            k = {len(p.pair_contacts) for p in probs}
            if len(k) == 1:
                ks[v] = (k.pop(), probs[0])
        if not ks:
            continue
        full = max(k for k, _ in ks.values())
        for v, (k, prob) in ks.items():
            if k < full:
                gone = ", ".join(prob.contact_names[j] for j in prob.eliminated)
                out.append((d, v, f"{d} = {v:g}: {gone} eliminated (frictionless, "
                                  f"bilateral), k = {k}"))
    return out


def region_map(ds, variable: str | None = None, *, ax=None, title: str | None = None,
               curves=None, scene=None, subtitle: bool = True, legend: bool = True):
    """Regions of a sweep: one colour per value of a variable (the paper's Fig. 1).

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`ncopt.sweep` over one or two parameters.
    variable : str, optional
        ``"is_p"``, ``"kind"``, ``"case"`` or ``"count"``; by default the first of those
        the dataset has (``"case"`` is combined with ``"kind"``).
    ax : matplotlib Axes, optional
    title : str, optional
        The first line of the title (default: the scene and the variable).
    curves : sequence of (x, y, label), optional
        Lines to draw on top, e.g. closed-form boundaries to compare with.
    scene : Scene, optional
        The scene swept: grid lines where a contact is eliminated (a frictionless
        bilateral contact at mu = 0, see :func:`structure_lines`) are then marked and
        explained.
    subtitle : bool, optional
        Add the fixed parameter values as a second title line (default True).
    legend : bool, optional
        Draw the legend below the axes (default True); a figure of several maps may
        draw one legend for all of them instead, with :func:`region_colour`.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Colours are keyed by region (:func:`region_colour`): a fold of case e, say, has
    the same colour in every figure.

    Examples
    --------
    >>> import numpy as np, ncopt
    >>> from ncopt.studies.plot import region_map
    >>> ds = ncopt.sweep("problems/painleve_klein.py", what="classify",
    ...                  grid={"mu1": np.linspace(0, 6, 40), "mu2": np.linspace(0, 6, 40)})
    >>> fig = region_map(ds)
    """
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    variable, index, names = region_labels(ds, variable)
    da = ds[variable]
    if da.ndim not in (1, 2):
        raise ProblemError(f"region_map draws sweeps over 1 or 2 parameters; {variable!r} "
                           f"has dimensions {da.dims}")
    n = len(names)
    colours = [region_colour(name) for name in names]
    cmap = ListedColormap(colours)
    norm = BoundaryNorm(np.arange(-0.5, n + 0.5), n)
    fig, ax = _figure(ax)
    dims = da.dims
    if da.ndim == 2:
        x, y = ds[dims[0]].values, ds[dims[1]].values
        ax.pcolormesh(x, y, index.T, cmap=cmap, norm=norm, shading="nearest")
        ax.set_xlabel(dims[0])
        ax.set_ylabel(dims[1])
    else:
        x = ds[dims[0]].values
        ax.scatter(x, index, c=index, cmap=cmap, norm=norm, s=12)
        ax.set_yticks(range(n), names)
        ax.set_xlabel(dims[0])
    for cx, cy, label in curves or ():
        ax.plot(cx, cy, "k--", lw=1.2, label=label)
    handles = [Patch(facecolor=colours[i], edgecolor="0.5", lw=0.5, label=names[i])
               for i in range(n)]
    if curves:
        handles += ax.get_legend_handles_labels()[0]
    if scene is not None:
        handles += _mark_structure_lines(ax, ds, scene, dims, index, names, colours)
    if legend:  # below the axes: a legend inside would hide regions
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13),
                  ncol=2 if len(handles) > 3 else 1, fontsize=8, frameon=False)
    head = title or _default_title(ds, variable)
    fixed = _fixed_text(ds) if subtitle else ""
    ax.set_title(head + ("\n" + fixed if fixed else ""), fontsize=10 if fixed else None)
    return fig


#: The default title's "what"; is_p is the criterion each point's certificate decided
#: (principal minors, or the physical one where a contact sticks), so it names neither.
_WHAT = {"kind": "singularity (classify)", "is_p": "one solution for every load (certify)",
         "count": "number of solutions (solve)"}


def _default_title(ds, variable: str, width: int = 70) -> str:
    """``scene (options): what``, wrapped at ``width`` characters: a robot's options
    (Solo-12 has seven) ran past both edges of the figure on one line."""
    import json

    try:
        options = json.loads(ds.attrs.get("options", "{}"))
    except ValueError:
        options = {}
    items = [f"{k}={'-'.join(map(str, v)) if isinstance(v, list) else v}"
             for k, v in options.items()]
    what = _WHAT.get(variable, variable)
    scene = ds.attrs.get("scene", "")
    if not items:
        return f"{scene}: {what}"
    items[0] = "(" + items[0]
    items[-1] += "):"
    text = _wrap(scene, items, width)
    last = text.rsplit("\n", 1)[-1]
    return text + ("\n" if len(last) + 1 + len(what) > width else " ") + what


def _mark_structure_lines(ax, ds, scene, dims, index, names, colours) -> list:
    """Mark the grid lines where a contact is eliminated; one legend entry each.

    The line is one cell wide, so its own region (for two contacts, the fold of the one
    pair left) would be hidden under the marker: a band in that region's colour is drawn
    beneath the dotted line, and the legend entry names the region.
    """
    from matplotlib.lines import Line2D

    handles = []
    for d, v, text in structure_lines(ds, scene):
        axis = dims.index(d)
        if axis > 0 and len(dims) < 2:
            continue
        where = int(np.argmin(np.abs(ds[d].values - v)))
        along = np.take(index, where, axis=axis).reshape(-1)
        region = int(np.bincount(along).argmax())
        line = ax.axvline if axis == 0 else ax.axhline
        line(v, color=colours[region], lw=8, zorder=4, clip_on=False)
        line(v, color="k", lw=2, ls=":", zorder=5, clip_on=False)
        handles.append(Line2D([], [], color="k", lw=2, ls=":",
                              label=f"{text}: {names[region]}"))
    return handles
