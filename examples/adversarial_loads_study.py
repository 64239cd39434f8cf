"""
How the worst loads of the Painleve-Klein rod change with its angle
====================================================================

At mu1 = 1.5, mu2 = 0.3 the classical rod (both guides bilateral) is regular while
``mu1 + mu2 < 2 cot(phi)``, a cusp (case d) while only ``|mu1 - mu2| < 2 cot(phi)``, and
a fold (case e) beyond.  For each angle ``ncopt.adversarial_loads`` finds, among the
loads (Y, M) (unit norm in the LCP's load plane), the one with the most solutions
deepest inside its region and the one with no solution deepest outside every
complementary cone; the margin is how far the load is from the region's boundary.
Dashed: Painleve's restriction Y = 0 (only M varies), paradoxical only once
``|mu1 - mu2| > 2 cot(phi)``.  Run (default: a new temporary directory)::

    .venv/bin/python examples/adversarial_loads_study.py --out out/figures [--n 120]
"""

import math

import numpy as np
from _common import PROBLEMS, output_path

import ncopt


def main():
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from ncopt.studies.plot import region_colour

    args = output_path("adversarial_loads_study.png", __doc__)
    scene = ncopt.load_scene(PROBLEMS / "painleve_klein.py")
    mu1, mu2 = 1.5, 0.3
    phis = np.linspace(0.3, 1.45, min(args.n, 120))
    rows = []
    for phi in phis:
        prob = scene.problem(phi=phi, mu1=mu1, mu2=mu2)
        both = ncopt.adversarial_loads(prob, vary=("Y", "M"))
        only_m = ncopt.adversarial_loads(scene.problem(phi=phi, mu1=mu1, mu2=mu2, Y=0.0),
                                         vary=("M",))
        sing = ncopt.classify(prob)
        rows.append((phi, sing.kind + (f" (case {sing.case})" if sing.case else ""),
                     sing.counts, both.multiple.margin if both.multiple else np.nan,
                     both.no_solution.margin if both.no_solution else np.nan,
                     only_m.multiple is not None or only_m.no_solution is not None))
    phi_, region, counts, m_multi, m_none, painleve = zip(*rows, strict=True)
    fig = Figure(figsize=(8, 5.2), layout="constrained")
    ax = fig.add_subplot()
    # the singularity along phi as background bands, in the region maps' colours
    step = phis[1] - phis[0]
    start = 0
    for i in range(1, len(phi_) + 1):
        if i == len(phi_) or region[i] != region[start]:
            lo, hi = phi_[start] - step / 2, phi_[i - 1] + step / 2
            ax.axvspan(lo, hi, color=region_colour(region[start]), alpha=0.3, lw=0)
            text = region[start].replace("_", " ") + "\nsolution counts {" + ", ".join(
                map(str, counts[start])) + "}"
            ax.annotate(text, ((max(lo, phis[0]) + min(hi, phis[-1])) / 2, 1.01), ha="center",
                        va="bottom", fontsize=8, xycoords=("data", "axes fraction"))
            start = i
    ax.plot(phi_, m_multi, "o-", color="k", ms=3, label="most solutions (Y, M vary)")
    ax.plot(phi_, m_none, "s-", color="tab:red", ms=3, label="no solution (Y, M vary)")
    first = next((p for p, bad in zip(phi_, painleve, strict=True) if bad), None)
    handles = ax.get_legend_handles_labels()[0]
    for boundary, text, ls in ((math.atan(2 / (mu1 + mu2)), "mu1 + mu2 = 2 cot phi  (2.9)", ":"),
                               (math.atan(2 / abs(mu1 - mu2)), "|mu1 - mu2| = 2 cot phi  (2.10)",
                                "-.")):
        ax.axvline(boundary, color="0.35", ls=ls, lw=1)
        handles.append(Line2D([], [], color="0.35", ls=ls, lw=1,
                              label=f"{text}: phi = {boundary:.3f}"))
    if first is not None:
        ax.axvline(first, color="tab:blue", ls="--", lw=1.2)
        handles.append(Line2D([], [], color="tab:blue", ls="--", lw=1.2,
                              label=f"Y = 0, only M varies: first paradox on the grid, "
                                    f"phi = {first:.3f}"))
    handles.append(Patch(color="0.8", alpha=0.5, label="background: the singularity "
                                                          "(ncopt.classify)"))
    ax.set_xlabel("phi (angle of the rod with the guides)")
    ax.set_ylabel("margin of the worst unit load")
    ax.set_ylim(0, 1.05)
    ax.set_xlim(phis[0], phis[-1])
    fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=8,
               frameon=False)
    fixed = ", ".join(f"{n} = {v:g}" for n, v in scene.parameters.items()
                      if n not in ("phi", "mu1", "mu2"))
    ax.set_title(f"Worst loads of the classical rod, mu1 = {mu1}, mu2 = {mu2}\n"
                 f"at {fixed}", fontsize=10, pad=34)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}; Y = 0 first paradoxical on the grid at phi = {first:.3f}, "
          f"closed form atan(2 / |mu1 - mu2|) = {math.atan(2 / abs(mu1 - mu2)):.3f} "
          f"(grid step {phis[1] - phis[0]:.3f})")


if __name__ == "__main__":
    main()
