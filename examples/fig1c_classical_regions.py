"""
The paper's Fig. 1c: the three paradox regions of the classical Painleve-Klein rod
====================================================================================

Both guides bilateral.  ``ncopt.sweep(..., what="classify")`` names the singularity at
every point of the (mu1, mu2) plane: regular inside ``mu1 + mu2 < 2 cot(phi)`` (2.9);
folds (case e) in the wedges ``|mu2 - mu1| > 2 cot(phi)``; a cusp (case d) in the strip
between.  Run (default: a new temporary directory)::

    .venv/bin/python examples/fig1c_classical_regions.py --out out/figures [--n 300]
"""

import math

import numpy as np
from _common import PROBLEMS, output_path

import ncopt
from ncopt.studies.plot import region_map


def main():
    args = output_path("fig1c_classical_regions.png", __doc__)
    phi = 0.6
    alpha = 2 / math.tan(phi)
    mu = np.linspace(0.0, 2.2 * alpha, args.n)[1:]  # mu = 0 would eliminate a frictionless slot
    ds = ncopt.sweep(PROBLEMS / "painleve_klein.py", grid={"mu1": mu, "mu2": mu},
                     fixed={"phi": phi}, what="classify")
    t = np.linspace(0, mu[-1], 2)
    curves = [(t, alpha - t, "mu1 + mu2 = 2 cot phi"), (t, t + alpha, "mu2 - mu1 = 2 cot phi"),
              (t, t - alpha, "mu1 - mu2 = 2 cot phi")]
    fig = region_map(ds, curves=curves,
                     title=f"Fig. 1c: classical rod, phi = {phi} (2 cot phi = {alpha:.3f})")
    ax = fig.axes[0]
    ax.set_xlim(0, mu[-1])
    ax.set_ylim(0, mu[-1])
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
