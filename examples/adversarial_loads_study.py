"""How the worst loads of the Painleve-Klein rod change with its angle.

At mu1 = 1.5, mu2 = 0.3 the classical rod (both guides bilateral) is regular while
mu1 + mu2 < 2 cot(phi), a cusp (case d) while only |mu1 - mu2| < 2 cot(phi), and a fold
(case e) beyond.  For each angle ``ncopt.adversarial_loads`` finds, among the loads
(Y, M) (unit norm in the LCP's load plane), the one with the most solutions deepest
inside its region and the one with no solution deepest outside every complementary cone;
the margin is how far the load is from the region's boundary.  Dashed: Painleve's
restriction Y = 0 (only M varies), paradoxical only once |mu1 - mu2| > 2 cot(phi).

Run:  python examples/adversarial_loads_study.py [--n 60] [--out PATH]
"""

import math

import numpy as np
from _common import PROBLEMS, output_path

import ncopt


def main():
    from matplotlib.figure import Figure

    args = output_path("adversarial_loads_study.png", __doc__.splitlines()[0])
    scene = ncopt.load_scene(PROBLEMS / "painleve_klein.py")
    mu1, mu2 = 1.5, 0.3
    phis = np.linspace(0.3, 1.45, min(args.n, 120))
    rows = []
    for phi in phis:
        prob = scene.problem(phi=phi, mu1=mu1, mu2=mu2)
        both = ncopt.adversarial_loads(prob, vary=("Y", "M"))
        only_m = ncopt.adversarial_loads(scene.problem(phi=phi, mu1=mu1, mu2=mu2, Y=0.0),
                                         vary=("M",))
        rows.append((phi, ncopt.classify(prob).kind,
                     both.multiple.margin if both.multiple else np.nan,
                     both.multiple.count if both.multiple else 1,
                     both.no_solution.margin if both.no_solution else np.nan,
                     only_m.multiple is not None or only_m.no_solution is not None))
    phi_, kind, m_multi, n_multi, m_none, painleve = zip(*rows, strict=True)
    fig = Figure(figsize=(8, 4.8), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(phi_, m_multi, "o-", ms=3, label="most solutions: margin (Y, M vary)")
    ax.plot(phi_, m_none, "s-", ms=3, label="no solution: margin (Y, M vary)")
    first = next((p for p, bad in zip(phi_, painleve, strict=True) if bad), None)
    if first is not None:
        ax.axvline(first, color="k", ls="--", lw=1, label="Y = 0, only M: first paradox")
    for boundary, text in ((math.atan(2 / (mu1 + mu2)), "mu1 + mu2 = 2 cot phi"),
                           (math.atan(2 / abs(mu1 - mu2)), "|mu1 - mu2| = 2 cot phi")):
        ax.axvline(boundary, color="grey", ls=":", lw=1)
        ax.annotate(text, (boundary, 0.02), rotation=90, fontsize=8, color="grey",
                    xytext=(3, 0), textcoords="offset points")
    for p, k_, n in zip(phi_[::6], kind[::6], n_multi[::6], strict=True):
        ax.annotate(f"{k_}\n{n} sol.", (p, 1.02), fontsize=7, ha="center",
                    xycoords=("data", "axes fraction"))
    ax.set_xlabel("phi (angle of the rod with the guides)")
    ax.set_ylabel("margin of the worst unit load")
    ax.set_ylim(0, 1.05)
    ax.set_xlim(phis[0], phis[-1])
    ax.legend(fontsize=8, loc="center left")
    ax.set_title(f"Worst loads of the classical rod, mu1 = {mu1}, mu2 = {mu2}", pad=28)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}; Y = 0 first paradoxical on the grid at phi = {first:.3f}, "
          f"closed form atan(2 / |mu1 - mu2|) = {math.atan(2 / abs(mu1 - mu2)):.3f} "
          f"(grid step {phis[1] - phis[0]:.3f})")


if __name__ == "__main__":
    main()
