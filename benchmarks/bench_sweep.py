"""Sweep speed: a 1000 x 1000 (mu1, mu2) classification against the closed form.

The reference is a closed-form numpy evaluation of the same criterion: the paper's
(2.7) for A* of the classical Painleve-Klein rod (both guides bilateral), evaluated on
the grid with numpy, then the same sign rules (``classify_k2_batch``).  ncopt's sweep
starts from the scene (CasADi mechanics), builds the defining mapping at every point and
decides borderline points exactly.  Both run in this process, alternately, and the
script prints the ratio of the best times (issue #6: at most 50, target 10).

Run:  python benchmarks/bench_sweep.py [--n 1000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np


def closed_form(mu1: np.ndarray, mu2: np.ndarray, l: float, phi: float):
    from ncopt.analysis.singularities import classify_k2_batch

    h, b = l * np.sin(phi), l * np.cos(phi)
    m1, m2 = np.meshgrid(mu1, mu2, indexing="ij")
    kappa = 2 * h / (2 * b + h * (m2 - m1))
    A = np.empty(m1.shape + (2, 2))
    A[..., 0, 0] = 1 + kappa * m1
    A[..., 0, 1] = -kappa * m2
    A[..., 1, 0] = kappa * m1
    A[..., 1, 1] = 1 - kappa * m2
    kind, case, _ = classify_k2_batch(A.reshape(-1, 2, 2))
    return kind.reshape(m1.shape), case.reshape(m1.shape)


def main() -> None:
    import ncopt

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    scene = ncopt.load_scene(Path(__file__).parents[1] / "problems" / "painleve_klein.py")
    mu = np.linspace(0.0, 4.0, args.n)
    l, phi = scene.parameters["l"], scene.parameters["phi"]
    t_sweep, t_closed = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        ds = ncopt.sweep(scene, grid={"mu1": mu, "mu2": mu}, what="classify", progress=False)
        t_sweep.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        kind, case = closed_form(mu, mu, l, phi)
        t_closed.append(time.perf_counter() - t0)
    inner = (slice(1, None), slice(1, None))  # mu = 0 eliminates a contact: not comparable
    agree = float((ds.case.values[inner] == case[inner]).mean())
    print(f"{args.n} x {args.n} (mu1, mu2) classification of painleve_klein, phi = {phi}")
    print(f"  sweep (scene -> mapping -> exact borderline points): best {min(t_sweep):.3f} s")
    print(f"  closed-form numpy (2.7) + the same sign rules:       best {min(t_closed):.3f} s")
    print(f"  ratio {min(t_sweep) / min(t_closed):.1f}  (required <= 50, target <= 10); "
          f"points decided exactly: {ds.attrs['exact_points']}; agreement off mu = 0: {agree:.6f}")


if __name__ == "__main__":
    main()
