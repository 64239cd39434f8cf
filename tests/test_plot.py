"""Load-plane pictures (the paper's Figs 2 and 3): what is drawn, not how it looks."""

from __future__ import annotations

import pytest
from conftest import PROBLEMS
from test_singularity import CASES

import ncopt
from ncopt.cli import main

pytest.importorskip("matplotlib")

from ncopt.studies.plot import load_plane  # noqa: E402

KLEIN = PROBLEMS / "painleve_klein.py"


def lcp(M):
    return ncopt.LCP(M, [0.0] * len(M))


def texts(ax) -> list[str]:
    return [t.get_text() for t in ax.texts]


@pytest.mark.parametrize("case", sorted(CASES))
def test_fig3_every_sector_labelled_with_its_count(case):
    M, kind, counts, _ = CASES[case]
    fig = load_plane(lcp(M))
    ax = fig.axes[0]
    sing = ncopt.classify(lcp(M))
    labels = [t for t in texts(ax) if t.isdigit()]
    assert sorted(labels) == sorted(str(s.count) for s in sing.sectors)
    assert {"e1'", "e2'", "s1", "s2"} <= set(texts(ax))  # the rays
    assert f"(case {case})" in ax.get_title() and kind.replace("_", " ") in ax.get_title()
    quadrants = {p.get_label() for p in ax.patches}
    assert quadrants == {"S*(L1)", "S*(L2)", "S*(L3)", "S*(L4)"}  # images of the quadrants


def test_fig3_narrow_wedge_gets_its_label():
    fig = load_plane(lcp([[1.0, 1.0 + 1e-9], [1.0 + 1e-9, 1.0]]))
    assert "3" in texts(fig.axes[0])


def test_fig2_k1_fold_graph_and_counts():
    fig = load_plane(lcp([[-1.0]]))
    ax = fig.axes[0]
    assert "B* > 0: 2" in texts(ax) and "B* < 0: 0" in texts(ax)
    assert len(ax.lines) >= 2 and ax.get_title().startswith("fold")


def test_family_line_and_marks(tmp_path):
    prob = ncopt.load_scene(KLEIN).problem(mu1=3.5, mu2=0.2, Y=0.0)
    adv = ncopt.adversarial_loads(prob, vary=("M",))
    fig = load_plane(prob, vary=("M",), marks={"most": adv.multiple.q})
    ax = fig.axes[0]
    assert any(line.get_label() == "family: vary M" for line in ax.lines)
    assert "most" in texts(ax)
    path = tmp_path / "fig3.png"
    fig.savefig(path)
    assert path.stat().st_size > 1000


def test_degenerate_problem_is_drawn():
    fig = load_plane(lcp([[0.0, 1.0], [1.0, 1.0]]))
    assert fig.axes[0].get_title().startswith("degenerate")


def test_k3_is_refused_with_reason():
    with pytest.raises(ncopt.ProblemError, match="k = 1 or 2"):
        load_plane(lcp([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]))


def test_into_given_axes():
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    assert load_plane(lcp(CASES["d"][0]), ax=ax) is fig


def test_cli_plot_option_writes_the_picture(tmp_path, capsys):
    path = tmp_path / "pk.png"
    assert main(["classify", str(KLEIN), "--set", "mu1=1.8", "--set", "mu2=1.9",
                 "--plot", str(path)]) == 0
    assert path.stat().st_size > 1000 and f"wrote {path}" in capsys.readouterr().out
    path2 = tmp_path / "adv.svg"
    assert main(["adversary", str(KLEIN), "--set", "mu1=3.5", "--set", "mu2=0.2", "--set", "Y=0",
                 "--vary", "M", "--plot", str(path2), "--json"]) == 0
    assert path2.stat().st_size > 1000


# -- region maps -------------------------------------------------------------------------
def _patch_colours(fig) -> dict:
    from matplotlib.colors import to_hex

    return {t.get_text(): to_hex(h.get_facecolor()) for t, h in
            zip(fig.axes[0].get_legend().get_texts(),
                fig.axes[0].get_legend().legend_handles, strict=True)}


def test_region_colours_are_keyed_by_region_not_by_position():
    import numpy as np

    from ncopt.studies.plot import region_map

    scene = ncopt.load_scene(KLEIN)
    # phi = 0.6: 2 cot(phi) = 2.92.  The first map holds regular, cusp d and fold e; the
    # second (far from the origin) only cusp d and fold e, so by position the colours
    # of cusp and fold would shift.
    wide = ncopt.sweep(scene, grid={"mu1": np.linspace(0.05, 6, 12),
                                    "mu2": np.linspace(0.05, 6, 12)}, what="classify")
    far = ncopt.sweep(scene, grid={"mu1": np.linspace(4, 6, 6), "mu2": np.linspace(0.05, 6, 6)},
                      what="classify")
    a, b = _patch_colours(region_map(wide)), _patch_colours(region_map(far))
    assert set(a) == {"regular", "cusp (case d)", "fold (case e)"}
    assert set(b) == {"cusp (case d)", "fold (case e)"}
    assert all(a[n] == b[n] for n in b)
    cert = ncopt.sweep(scene, grid={"mu1": np.linspace(0.05, 6, 6)}, what="certify")
    assert _patch_colours(region_map(cert))["unique solution (P)"] == a["regular"]


def test_region_map_explains_the_eliminated_contact_on_the_mu_0_axes():
    import numpy as np

    from ncopt.studies.plot import region_map, structure_lines

    mu = np.linspace(0, 6, 13)
    ds = ncopt.sweep(ncopt.load_scene(KLEIN), grid={"mu1": mu, "mu2": mu}, what="classify")
    # bilateral guides: at mu1 = 0 the upper contact is frictionless and bilateral, so it
    # is eliminated and one pair (the lower contact) is left; the same for mu2 = 0
    assert [(d, v) for d, v, _ in structure_lines(ds, ncopt.load_scene(KLEIN))] == [
        ("mu1", 0.0), ("mu2", 0.0)]
    fig = region_map(ds, scene=ncopt.load_scene(KLEIN))
    texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "mu1 = 0: upper eliminated (frictionless, bilateral), k = 1: fold" in texts
    assert "fold" in texts  # the one-pair fold of those lines, next to its explanation
    # the fold lives only on those one-cell lines, under the dotted marker: a band in the
    # fold's own colour must be drawn there, or the "fold" swatch names nothing visible
    from matplotlib.colors import to_hex

    from ncopt.studies.plot import region_colour

    ax = fig.axes[0]
    bands = [ln for ln in ax.lines if ln.get_linestyle() == "-"
             and to_hex(ln.get_color()) == region_colour("fold")]
    assert len(bands) == 2 and all(ln.get_linewidth() > 4 for ln in bands)
    assert {tuple(ln.get_xdata()) for ln in bands} >= {(0.0, 0.0)}  # mu1 = 0, vertical
    assert {tuple(ln.get_ydata()) for ln in bands} >= {(0.0, 0.0)}  # mu2 = 0, horizontal
    # unilateral contacts are never eliminated: nothing to explain
    uu = ncopt.load_scene(KLEIN, contacts=("unilateral", "unilateral"))
    ds_uu = ncopt.sweep(uu, grid={"mu1": mu, "mu2": mu}, what="certify")
    assert structure_lines(ds_uu, uu) == []


def test_region_map_title_names_the_fixed_parameters():
    import numpy as np

    from ncopt.studies.plot import region_map

    ds = ncopt.sweep(ncopt.load_scene(KLEIN), grid={"mu1": np.linspace(0.1, 4, 5)},
                     fixed={"phi": 0.7, "Y": -2.0}, what="certify")
    title = region_map(ds).axes[0].get_title()
    assert "phi = 0.7" in title and "Y = -2" in title and "l = 1" in title
    assert "mu1 =" not in title  # the swept parameter is an axis, not a fixed value
    assert "phi" not in region_map(ds, subtitle=False).axes[0].get_title()


def test_count_regions_read_as_words():
    import numpy as np

    from ncopt.studies.plot import region_labels

    ds = ncopt.sweep(ncopt.load_scene(PROBLEMS / "painleve_rod.py"),
                     grid={"mu": np.linspace(0, 3, 7)}, fixed={"theta": 1.1}, what="solve")
    _, _, names = region_labels(ds)
    assert names == ["1 solution", "0 solutions"]


def test_load_plane_title_names_the_problem_and_its_parameters():
    prob = ncopt.load_scene(KLEIN).problem(mu1=1.8, mu2=1.9)
    title = load_plane(prob).axes[0].get_title()
    assert title.startswith("cusp (case d): solution counts {1, 3}\npainleve_klein at ")
    assert "mu1 = 1.8" in title and "mu2 = 1.9" in title and "phi = 0.6" in title


def test_marks_labels_and_legend_hide_nothing():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    prob = ncopt.load_scene(KLEIN).problem(mu1=3.5, mu2=0.2, Y=0.0)
    adv = ncopt.adversarial_loads(prob, vary=("M",))
    # both worst loads lie on the rays s1, s2 here: their labels must not sit on the names
    fig = load_plane(prob, vary=("M",), marks={"most": adv.multiple.q,
                                               "none": adv.no_solution.q})
    FigureCanvasAgg(fig).draw()
    ax = fig.axes[0]
    renderer = fig.canvas.get_renderer()
    box = {t.get_text(): t.get_window_extent(renderer) for t in ax.texts}
    for mark in ("most", "none"):
        for ray in ("s1", "s2", "e1'", "e2'"):
            assert not box[mark].overlaps(box[ray]), (mark, ray)
    legend = ax.get_legend().get_window_extent(renderer)
    assert not legend.overlaps(ax.get_window_extent(renderer))


def test_region_map_title_with_many_options_stays_inside_the_figure():
    """Solo-12's seven options made one title line wider than the figure (clipped on
    both sides); the default title is wrapped, and every line is drawn inside."""
    import json

    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from ncopt.studies.plot import region_map

    ds = ncopt.sweep(ncopt.load_scene(KLEIN), grid={"mu1": np.linspace(0.1, 4, 4),
                                                     "mu2": np.linspace(0.1, 4, 4)},
                     what="certify")
    options = {"vx": 0.3, "vy": 0.1, "yaw_rate": 0.5, "mu": 0.5, "torques": False,
               "foot_radius": 0.016, "contacts": ["bilateral", "unilateral"]}
    ds.attrs["options"] = json.dumps(options)
    fig = region_map(ds)
    FigureCanvasAgg(fig).draw()
    ax = fig.axes[0]
    title = ax.title.get_text()
    assert "foot_radius=0.016" in title and "one solution for every load (certify)" in title
    assert max(len(line) for line in title.splitlines()) <= 70
    box = ax.title.get_window_extent(fig.canvas.get_renderer())
    page = fig.bbox
    assert page.x0 <= box.x0 and box.x1 <= page.x1 and box.y1 <= page.y1
