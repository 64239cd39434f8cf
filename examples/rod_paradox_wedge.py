"""
Painleve's rod on a rough floor: the paradox wedge in the (theta, mu) plane
============================================================================

The leading end of a uniform rod (``k^2 = l^2 / 3``) slides on the floor.  The sweep
certifies Proposition 1 at every (theta, mu): the problem is paradox-free (a unique
solution for every load) exactly below
``mu_P(theta) = (1 + 3 cos^2 theta) / (3 sin theta cos theta)``, whose least value 4/3 is
reached at ``tan(theta) = 2`` (dashed: the closed form; star: its minimum).  The
trailing end never has a paradox.  Run (default: a new temporary directory)::

    .venv/bin/python examples/rod_paradox_wedge.py --out out/figures [--n 300]
"""

import math

import numpy as np
from _common import PROBLEMS, output_path

import ncopt
from ncopt.studies.plot import region_map


def main():
    args = output_path("rod_paradox_wedge.png", __doc__)
    theta = np.linspace(0.02, math.pi / 2 - 0.02, args.n)
    mu = np.linspace(0.0, 4.0, args.n)
    lead = ncopt.sweep(ncopt.load_scene(PROBLEMS / "painleve_rod.py", leading=True),
                       grid={"theta": theta, "mu": mu}, what="certify")
    trail = ncopt.sweep(ncopt.load_scene(PROBLEMS / "painleve_rod.py", leading=False),
                        grid={"theta": theta, "mu": mu}, what="certify")
    t = np.linspace(0.25, 1.5, 200)
    mu_p = (1 + 3 * np.cos(t) ** 2) / (3 * np.sin(t) * np.cos(t))
    fig = region_map(lead, "is_p", curves=[(t, mu_p, "mu_P(theta), closed form")],
                     title="Painleve's rod, leading end: paradox for mu > mu_P(theta)")
    ax = fig.axes[0]
    ax.plot([math.atan(2.0)], [4 / 3], "k*", ms=12)
    ax.annotate("mu = 4/3 at tan(theta) = 2", (math.atan(2.0), 4 / 3),
                textcoords="offset points", xytext=(-60, -25))
    ax.set_ylim(0, 4)
    fig.savefig(args.out, dpi=110)
    first = float(lead.mu.where(lead.is_p == 0).min())
    print(f"wrote {args.out}; smallest paradoxical mu on the grid: {first:.4f} (4/3 = 1.3333); "
          f"trailing end paradox-free everywhere: {bool((trail.is_p == 1).all())}")


if __name__ == "__main__":
    main()
