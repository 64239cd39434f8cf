"""
Solo-12 gliding on a rough floor: where its contact problem is paradox-free
============================================================================

The quadruped of ``problems/solo12.py`` stands in its "standing" pose with its four
feet on the floor; the base glides (vx, vy) and turns (yaw rate), so every foot
slides.  Whether the contact problem has a unique solution for every load
(Proposition 1: the LCP matrix is a P-matrix) depends on the pose, on each foot's
slip direction and on the friction coefficients -- not on the speeds, the torques or
gravity, which only move the load.  This script

1. certifies Proposition 1 on a grid over (mu_FL_FOOT, mu_FR_FOOT), the other feet at
   their default friction, and draws the region map (``solo12_regions.png``);
2. finds, by bisection on the certificate, the largest friction coefficient shared
   by all four feet below which the problem is paradox-free, for straight glides in
   ``--directions`` directions (no turning) and for turning on the spot.

The feet are round (radius 16 mm, the contact at the bottom of each foot);
``--foot-radius 0`` puts the contacts at the feet's centres, the model before issue 17.
Needs ``.venv/bin/pip install -e ".[robots,plot]"``.  Run::

    .venv/bin/python examples/solo12_friction_regions.py --out out/figures \\
        [--n 81] [--directions 24] [--foot-radius R]
"""

import math

import numpy as np
from _common import PROBLEMS, figure_path, parser

import ncopt
from ncopt.studies.plot import region_map

FEET = ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")
SOLO = PROBLEMS / "solo12.py"


HI = 20.0  # the largest friction coefficient tried


def shared_threshold(scene, hi=HI, steps=30):
    """Largest mu (to about hi / 2^steps) with a P-matrix when every foot has friction mu;
    inf when even mu = hi is paradox-free."""
    def paradox_free(mu):
        return ncopt.certify(scene.problem(**{f"mu_{f}": mu for f in FEET})).is_p is True

    if paradox_free(hi):
        return math.inf
    lo = 0.0
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if paradox_free(mid) else (lo, mid)
    return lo


def main():
    ap = parser(__doc__, n=81)
    ap.add_argument("--directions", type=int, default=24, help="straight-glide directions")
    ap.add_argument("--foot-radius", type=float, default=None,
                    help="radius of the round feet in metres (default: the scene's, 0.016)")
    args = ap.parse_args()
    out = figure_path(args.out, "solo12_regions.png")
    feet = {} if args.foot_radius is None else {"foot_radius": args.foot_radius}

    scene = ncopt.load_scene(SOLO, **feet)
    mu = np.linspace(0.0, 4.0, args.n)
    ds = ncopt.sweep(scene, grid={"mu_FL_FOOT": mu, "mu_FR_FOOT": mu}, what="certify")
    glide = scene.options
    r = glide["foot_radius"]
    feet_text = f"round feet (radius {1000 * r:g} mm)" if r > 0 else \
        "contacts at the feet's centres"
    fig = region_map(ds, "is_p", title=(
        f"Solo-12, base gliding at ({glide['vx']}, {glide['vy']}) m/s, turning at "
        f"{glide['yaw_rate']} rad/s\n{feet_text}"))
    fig.savefig(out, dpi=110)
    isp = ds["is_p"].values == 1
    print(f"wrote {out}")
    print(f"paradox-free on {100 * isp.mean():.1f}% of the (mu_FL_FOOT, mu_FR_FOOT) grid "
          f"[0, 4]^2 ({args.n} x {args.n})")
    # The region is a rectangle when the feet are nearly decoupled: report its corner.
    fl_ok = mu[isp[:, 0]].max() if isp[:, 0].any() else math.nan
    fr_ok = mu[isp[0, :]].max() if isp[0, :].any() else math.nan
    rectangle = bool(np.array_equal(isp, np.outer(mu <= fl_ok, mu <= fr_ok)))
    print(f"largest paradox-free grid values: mu_FL_FOOT {fl_ok:.4f}, mu_FR_FOOT {fr_ok:.4f}; "
          f"the region is that rectangle: {rectangle}")
    print(f"shared friction threshold for this glide: {shared_threshold(scene):.4f}")

    worst = (math.inf, None)
    for a in np.linspace(0.0, 2 * math.pi, args.directions, endpoint=False):
        s = ncopt.load_scene(SOLO, vx=round(math.cos(a), 12), vy=round(math.sin(a), 12),
                             yaw_rate=0.0, **feet)
        t = shared_threshold(s)
        print(f"  straight glide at {math.degrees(a):6.1f} deg: paradox-free for "
              + (f"mu < {t:.4f}" if t < math.inf else f"every mu up to {HI:g}"))
        if t < worst[0]:
            worst = (t, a)
    print(f"every straight glide paradox-free for mu < {worst[0]:.4f} "
          f"(worst direction on the grid: {math.degrees(worst[1]):.1f} deg)")
    spin = shared_threshold(ncopt.load_scene(SOLO, vx=0.0, vy=0.0, yaw_rate=1.0, **feet))
    print(f"turning on the spot: paradox-free for mu < {spin:.4f}")


if __name__ == "__main__":
    main()
