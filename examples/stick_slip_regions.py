"""
Rod released from rest: where its end sticks, where it slips
=============================================================

The uniform rod of ``problems/rod_at_rest.py`` (``k^2 = l^2 / 3``) stands at the angle
theta with one end on the floor, at rest, under gravity.  Its contact sticks (zero
slip), so ncopt decides between "stick" (the end stays put, the rod turns about it) and
"slip" (the end starts to slide outwards) -- issue 13.  This script

1. solves the problem on a (theta, mu) grid and colours each point by the contact's
   mode; the boundary is the closed form ``mu*(theta) = 3 sin cos / (1 + 3 sin^2)``
   (dashed), derived in ``tests/test_sticking.py``;
2. certifies, on a coarser grid, whether the problem has one solution for *every*
   applied force (not only gravity): that holds exactly below the sliding rod's
   Painleve bound ``(1 + 3 cos^2) / (3 sin cos)`` (dotted; crosses: not uniquely
   solvable for some force), so at rest the rod under gravity always has one
   solution, but a suitable pull gives it several;

and writes ``stick_slip_regions.png`` where ``--out`` says (default: a new temporary
directory).  Run::

    .venv/bin/python examples/stick_slip_regions.py --out out/figures [--n 60]
"""

import math

import numpy as np
from _common import PROBLEMS, output_path

import ncopt


def main():
    from matplotlib.figure import Figure

    args = output_path("stick_slip_regions.png", __doc__, n=60)

    scene = ncopt.load_scene(PROBLEMS / "rod_at_rest.py")
    theta = np.linspace(0.05, math.pi / 2 - 0.05, args.n)
    mu = np.linspace(0.0, 2.0, args.n)
    stick = np.zeros((args.n, args.n))
    for i, th in enumerate(theta):
        for j, m in enumerate(mu):
            (sol,) = ncopt.solve(scene.problem(theta=th, mu=m)).solutions
            stick[i, j] = sol.modes["floor"] == "stick"
    s, c = np.sin(theta), np.cos(theta)
    mu_star = 3 * s * c / (1 + 3 * s * s)
    bound = (1 + 3 * c * c) / (3 * s * c)
    # agreement with the closed form, up to the grid step
    step = mu[1] - mu[0]
    expected = mu[None, :] >= mu_star[:, None]
    far = np.abs(mu[None, :] - mu_star[:, None]) > step
    agree = bool((stick.astype(bool) == expected)[far].all())

    coarse = max(4, args.n // 4)
    cert = ncopt.sweep(scene, grid={"theta": np.linspace(theta[0], theta[-1], coarse),
                                    "mu": np.linspace(0.05, 2.0, coarse)},
                       what="certify", progress=False)
    ct, cm = np.meshgrid(cert.theta.values, cert.mu.values, indexing="ij")
    cb = (1 + 3 * np.cos(ct) ** 2) / (3 * np.sin(ct) * np.cos(ct))
    sure = np.abs(cm - cb) > 1e-9 * cb
    cert_agree = bool(((cert.is_p.values == 1) == (cm < cb))[sure].all())

    fig = Figure(figsize=(7, 5.6), layout="constrained")
    ax = fig.add_subplot()
    ax.pcolormesh(theta, mu, stick.T, shading="nearest", cmap="Pastel1_r", vmin=0, vmax=1)
    ax.plot(theta, mu_star, "k--", label="mu* = 3 sin cos / (1 + 3 sin^2): stick above")
    inside = bound <= mu[-1]
    ax.plot(theta[inside], bound[inside], "k:", label="Painleve bound (1 + 3 cos^2) / (3 sin cos)")
    bad = cert.is_p.values == 0
    ax.plot(ct[bad], cm[bad], "x", color="firebrick", ms=5,
            label="not uniquely solvable for some applied force")
    ax.text(1.1, 0.15, "slip", fontsize=13)
    ax.text(0.2, 1.0, "stick", fontsize=13)
    ax.set_xlabel("theta (angle with the floor)")
    ax.set_ylabel("mu")
    ax.set_ylim(0, mu[-1])
    ax.set_title("Rod released from rest: the end sticks or slips (uniform rod, gravity)")
    # below the axes: inside, the legend covered the crosses near mu = 2
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=1, fontsize=8,
              frameon=False)
    out = args.out
    fig.savefig(out, dpi=110)
    print(f"wrote {out}; stick/slip boundary = closed form off one grid step: {agree}; "
          f"certificate = Painleve bound on the coarse grid: {cert_agree}")


if __name__ == "__main__":
    main()
