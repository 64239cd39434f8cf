"""Sweep speed (issue 20): a 1000 x 1000 (mu1, mu2) classification against the closed form.

The reference is a closed-form numpy evaluation of the same criterion, the regions of
the classical Painleve-Klein rod (both ends in slots, sliding to the right), derived
here from the rod's mechanics (mass 1, radius of gyration k, half-length l, angle phi):

    G = J C^-1 J^T,  H = -J C^-1 T^T diag(mu),  A* = (G + H)^-1 (G - H)   ((2.3), (3.2))

with J = [[0, -1, -l cos phi], [0, 1, -l cos phi]] and T = [[1, 0, -l sin phi],
[1, 0, l sin phi]] gives, with t = tan phi and D = 2 + t (mu2 - mu1) (sympy; k and l
cancel),

    a11 = (2 + t (mu1 + mu2)) / D,   a22 = (2 - t (mu1 + mu2)) / D,
    a12 = -2 t mu2 / D,   a21 = 2 t mu1 / D,   det A* = (2 + t (mu1 - mu2)) / D.

The sign rules of section 3 then reduce, for mu1, mu2 >= 0 and c0 = 2 cot phi, to

* regular            where mu1 + mu2 < c0   (a11, a22, det > 0: (3.1));
* fold, case e       where |mu1 - mu2| > c0 (det < 0 with a11 a22 < 0);
* cusp, case d       in between             (a22 < 0 < a11, det > 0, a21 > 0).

On the grid edges mu1 = 0 or mu2 = 0 that slot is frictionless and eliminated; the one
pair left has A* = (2 -+ t mu)/(2 +- t mu) (sympy again): regular for mu < c0, a fold
for mu > c0 -- the same inequalities, without a case letter.  On the lines
mu1 + mu2 = c0 and |mu1 - mu2| = c0 a minor vanishes (degenerate); grid points within
rounding of them are counted and left out of the comparison (the sweep decides them
exactly).

Both run in this process, alternately; both return the kind and case of every point as
string arrays (the sweep in an xarray Dataset, after building the mechanics, the
defining mapping and A* at every point, with exact per-point decisions where a float
decision is within its margin).  The script checks that they agree at every point off
the boundaries and prints the ratio of the best times (issue 20: it was 50-60; goal
<= 10).  For reference it also times the closed-form A* with ncopt's batched sign
rules (``classify_k2_batch``), the criterion's own evaluation.

Run:  python benchmarks/bench_sweep.py [--n 1000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

KINDS = np.array(["regular", "cusp", "fold"])
CASES = np.array(["", "d", "e"])


def closed_form(mu1: np.ndarray, mu2: np.ndarray, phi: float):
    """Kind and case on the grid (mu1 along axis 0), and the points within rounding of
    a boundary line (see the module notes)."""
    c0 = 2.0 / np.tan(phi)
    m1, m2 = mu1[:, None], mu2[None, :]
    s, d = m1 + m2, np.abs(m1 - m2)
    code = np.where(s < c0, 0, np.where(d > c0, 2, 1))
    kind = KINDS[code]
    edge = (m1 == 0) | (m2 == 0)
    case = CASES[np.where(edge, 0, code)]
    near = (np.abs(s - c0) <= 1e-9 * c0) | (np.abs(d - c0) <= 1e-9 * c0)
    return kind, case, near


def sign_rules(mu1: np.ndarray, mu2: np.ndarray, phi: float):
    """The closed-form A* at every point, classified by ``classify_k2_batch``."""
    from ncopt.analysis.singularities import classify_k2_batch

    t = np.tan(phi)
    m1, m2 = np.meshgrid(mu1, mu2, indexing="ij")
    D = 2 + t * (m2 - m1)
    A = np.empty(m1.shape + (2, 2))
    A[..., 0, 0] = (2 + t * (m1 + m2)) / D
    A[..., 0, 1] = -2 * t * m2 / D
    A[..., 1, 0] = 2 * t * m1 / D
    A[..., 1, 1] = (2 - t * (m1 + m2)) / D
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
    phi = scene.parameters["phi"]
    # warm-up: imports (xarray, CasADi's first calls) are not the sweep's cost
    ncopt.sweep(scene, grid={"mu1": mu[:2], "mu2": mu[:2]}, what="classify", progress=False)
    t_sweep, t_closed, t_rules = [], [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        ds = ncopt.sweep(scene, grid={"mu1": mu, "mu2": mu}, what="classify", progress=False)
        t_sweep.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        kind, case, near = closed_form(mu, mu, phi)
        t_closed.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        kind_r, case_r = sign_rules(mu, mu, phi)
        t_rules.append(time.perf_counter() - t0)
    off = ~near
    agree = (ds.kind.values == kind) & (ds.case.values == case)
    inner = (slice(1, None), slice(1, None))  # off the mu = 0 edges (a different structure)
    rules = (kind_r[inner] == kind[inner]) & (case_r[inner] == case[inner])
    ratio = min(t_sweep) / min(t_closed)
    print(f"{args.n} x {args.n} (mu1, mu2) classification of painleve_klein, phi = {phi}")
    print(f"  sweep (scene -> mapping -> A* -> sign rules, exact where doubtful): "
          f"best {min(t_sweep):.3f} s")
    print(f"  closed-form regions (numpy, same kind/case strings):              "
          f"best {min(t_closed):.4f} s")
    print(f"  closed-form A* + classify_k2_batch (reference):                   "
          f"best {min(t_rules):.3f} s")
    print(f"  points within rounding of a boundary: {int(near.sum())} (left out); decided "
          f"exactly by the sweep: {ds.attrs['exact_points']}")
    print(f"  agreement with the closed form elsewhere: {int(agree[off].sum())} of "
          f"{int(off.sum())}; closed-form A* + sign rules off mu = 0: "
          f"{int(rules[near[inner] == 0].sum())} of {int((~near[inner]).sum())}")
    print(f"  ratio sweep / closed form: {ratio:.1f}  (issue 20: was 50-60; goal <= 10)")
    if not agree[off].all():
        raise SystemExit("the sweep and the closed form disagree")


if __name__ == "__main__":
    main()
