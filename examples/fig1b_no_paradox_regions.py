"""
The paper's Fig. 1b: where the Painleve-Klein rod has no paradox, for each contact case
=========================================================================================

For each of the four contact cases of section 2 (both guides bilateral, both
unilateral, and the two mixed cases) the (mu1, mu2) plane is swept with
``ncopt.sweep(..., what="certify")`` (Proposition 1, decided exactly) and drawn, once
for b > k and once for 0 < b < k.  Dashed lines: our closed-form boundaries, derived
from (2.5) (see ``tests/test_certify.py``): with ``alpha = 2b/h`` and
``beta = (k^2 + b^2)/(b h)``, (2.9) ``mu1 + mu2 < alpha``; (2.12) ``mu1 < beta,
mu1 - mu2 < alpha``; (2.13) ``mu2 < beta, mu1 + mu2 < alpha``; (2.14) ``mu1 < beta,
mu1 - mu2 < alpha``.  Run (default: a new temporary directory)::

    .venv/bin/python examples/fig1b_no_paradox_regions.py --out out/figures [--n 300]
"""

import math

import numpy as np
from _common import PROBLEMS, output_path

import ncopt
from ncopt.studies.plot import region_map

CASES = [(("bilateral", "bilateral"), "(2.9)"), (("unilateral", "unilateral"), "(2.12)"),
         (("unilateral", "bilateral"), "(2.13)"), (("bilateral", "unilateral"), "(2.14)")]


def boundaries(case, alpha, beta, top):
    t = np.linspace(0, top, 2)
    lines = {"sum": (t, alpha - t, "mu1 + mu2 = alpha"),
             "diff": (t, t - alpha, "mu1 - mu2 = alpha"),
             "mu1": (np.full(2, beta), t, "mu1 = beta"),
             "mu2": (t, np.full(2, beta), "mu2 = beta")}
    keys = {"(2.9)": ["sum"], "(2.12)": ["mu1", "diff"], "(2.13)": ["mu2", "sum"],
            "(2.14)": ["mu1", "diff"]}[case]
    return [lines[k] for k in keys]


def main():
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from ncopt.studies.plot import region_colour

    args = output_path("fig1b_no_paradox_regions.png", __doc__)
    l, phi = 1.0, 0.5
    h, b = l * math.sin(phi), l * math.cos(phi)
    fig = Figure(figsize=(16, 9), layout="constrained")
    axes = fig.subplots(2, 4)
    for row, k in enumerate((0.5, 1.3)):  # b = 0.878 > k = 0.5, then b < k = 1.3
        alpha, beta = 2 * b / h, (k * k + b * b) / (b * h)
        top = 1.25 * max(alpha, beta)
        mu = np.linspace(0, top, args.n)
        for col, (contacts, eq) in enumerate(CASES):
            scene = ncopt.load_scene(PROBLEMS / "painleve_klein.py", contacts=contacts)
            ds = ncopt.sweep(scene, grid={"mu1": mu, "mu2": mu}, fixed={"l": l, "phi": phi, "k": k},
                             what="certify")
            ax = axes[row, col]
            region_map(ds, "is_p", ax=ax, curves=boundaries(eq, alpha, beta, top), scene=scene,
                       legend=False, subtitle=False,
                       title=f"{contacts[0]}-{contacts[1]} {eq}\n"
                             f"k = {k}: b {'>' if b > k else '<'} k, alpha = {alpha:.3g}, "
                             f"beta = {beta:.3g}")
            ax.set_xlim(0, top)
            ax.set_ylim(0, top)
    handles = [Patch(facecolor=region_colour(n), edgecolor="0.5", label=n)
               for n in ("unique solution (P)", "paradox (not P)")]
    handles += [Line2D([], [], color="k", ls="--", label="closed-form boundaries (2.9), "
                                                         "(2.12)-(2.14), as titled"),
                Line2D([], [], color="k", ls=":", lw=2.5,
                       label="mu = 0 on a bilateral guide: that contact is eliminated "
                             "(frictionless), one pair is left")]
    fig.legend(handles=handles, loc="outside lower center", ncol=4, frameon=False)
    fig.suptitle("Fig. 1b: no-paradox regions of the Painleve-Klein rod (certified exactly), "
                 f"l = {l}, phi = {phi} (b = l cos phi = {b:.3f}, h = l sin phi = {h:.3f}), "
                 "loads X = 0, Y = -1, M = 0")
    fig.savefig(args.out, dpi=90)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
