"""The seed's Remark 2 and Fig. 2: a friction coefficient that falls with the load.

Painleve's rod (uniform, theta = 0.8, leading end; problems/painleve_rod.py with
law="falling"), pulled up at its centre by a vertical force Y, the load of the figure.
Every solution of the fundamental problem is drawn as z = gdd - N (z >= 0: the end
lifts off with gdd = z; z < 0: it stays on the floor with N = -z) against Y:

* dashed -- Coulomb's law with mu = 2, above the paradox threshold 1.638 at this angle:
  a fold at the origin, two solutions for Y > 0 and none for Y < 0;
* dash-dot -- the friction force F(N) with slope 2 up to N1 = 3 and 0.5 beyond
  (FrictionLaw.piecewise_linear(normal=(3,), slope=(2, 0.5))): two folds, at Y = 0
  and Y = -a0 N1 (a0 < 0 the first piece's slope of gdd(N)); no load without a
  solution, three in between (shaded);
* solid -- Coulomb's law with mu = 0.5, below the threshold: one solution for every load.

The points are ncopt's solutions (enumeration, complete), the lines the closed form.

Run:  python examples/remark2_falling_friction.py [--n 300] [--out PATH]
"""

import math

import numpy as np
from _common import PROBLEMS, output_path

import ncopt

THETA, N1 = 0.8, 3.0


def slope(mu):
    """gdd / N of the rod on a piece with coefficient mu (see the scene's docstring)."""
    return 1 + 3 * math.cos(THETA) * (math.cos(THETA) - mu * math.sin(THETA))


def solutions(scene, loads, **values):
    """z = gdd - N of every solution at every load (load, z) and the counts."""
    points, counts = [], []
    for Y in loads:
        sols = ncopt.solve(scene.problem(theta=THETA, g=0.0, Y=float(Y), **values),
                           method="enumerate")
        assert sols.complete
        counts.append(sols.count)
        for s in sols.solutions:
            points.append((Y, float(s.gap_accelerations[0]) - float(s.reactions[0])))
    return np.array(points), np.array(counts)


def main():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    args = output_path("remark2_falling_friction.png", __doc__.splitlines()[0])
    falling = ncopt.load_scene(PROBLEMS / "painleve_rod.py", law="falling")
    a0, a1 = slope(2.0), slope(0.5)
    fold = -a0 * N1  # the second fold: gdd(N1) = Y + a0 N1 = 0
    loads = np.linspace(-8.0, 8.0, args.n)

    cases = [
        ("Coulomb, mu = 2 (fold)", "--", "tab:red",
         solutions(falling, loads, mu=2.0, mu1=2.0, N1=N1)),
        ("F(N): slope 2 up to N1 = 3, then 0.5 (two folds)", "-.", "tab:blue",
         solutions(falling, loads, mu=2.0, mu1=0.5, N1=N1)),
        ("Coulomb, mu = 0.5 (regular)", "-", "tab:green",
         solutions(falling, loads, mu=0.5, mu1=0.5, N1=N1)),
    ]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 5))
    N = np.linspace(0, 12, 400)
    # closed form: z >= 0 lifts off (Y = z); z = -N < 0 on the floor, Y = -Phi(N)
    lift = np.linspace(0, 8, 50)
    curves = {
        "--": -a0 * N,
        "-.": np.where(N <= N1, -a0 * N, -a0 * N1 - a1 * (N - N1)),
        "-": -a1 * N,
    }
    for (label, style, colour, (pts, counts)) in cases:
        ax.plot(np.concatenate([curves[style][::-1], lift]), np.concatenate([-N[::-1], lift]),
                style, color=colour, label=label, lw=3.0 if style == "--" else 1.6)
        ax.plot(pts[:, 0], pts[:, 1], ".", color=colour, ms=2.5)
        bx.step(loads, counts, style, color=colour, where="mid", label=label)
    for a in (ax, bx):
        a.axvspan(0, fold, color="tab:blue", alpha=0.12, lw=0)
        a.axvline(0, color="k", lw=0.6)
        a.set_xlim(loads[0], loads[-1])
        a.set_xlabel("load Y (vertical pull on the centre)")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_ylim(-12, 8)
    ax.set_ylabel("solution z = gdd - N")
    ax.set_title("Remark 2, Fig. 2: solutions against the load")
    ax.legend(loc="lower left", fontsize=8)
    bx.set_ylabel("number of solutions (enumeration, complete)")
    bx.set_yticks([0, 1, 2, 3])
    bx.set_title(f"three solutions for 0 < Y < -a0 N1 = {fold:.3f}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    _, counts = cases[1][3]
    inside = (loads > 0) & (loads < fold)
    print(f"wrote {args.out}; falling law: {int((counts == 0).sum())} loads without a "
          f"solution, three solutions at {int((counts == 3).sum())} loads, all inside the "
          f"band (0, {fold:.4f}): {bool(np.all(inside[counts == 3]))}; "
          f"every load inside it has three: {bool(np.all(counts[inside] == 3))}")


if __name__ == "__main__":
    main()
