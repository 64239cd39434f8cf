"""Certification speed: the recursive Schur-complement test against all minors by LAPACK.

The baseline computes every one of the 2^k - 1 principal minors with batched
``numpy.linalg.det`` (index sets of one size stacked, chunked) -- the obvious
vectorised test, O(2^k k^3).  ncopt's exhaustive certificate (Tsatsomeros-Li
recursion, one rank-1 update per node, O(2^k), every sign decided rigorously) runs
on the same P-matrices in the same process; the script prints the time ratio at
k = 20 (issue #3: at most 1/5, target 1/50) and the wall time at k = 30 with its ratio
to the goal of issue 20, 5 s on a 2-core machine (the compiled walk on every core; the
one-off cost of loading it -- importing numba, reading the cached kernel, or compiling
it on a machine's first use -- is printed apart).  The machine's load average is
printed too: on a shared machine the wall times grow with it.

The P-matrices are ``M = D + K + E``: a positive diagonal D, a dense skew-symmetric K
with entries as large as D's and a small dense E, so the symmetric part is positive
definite (hence M is P) while M is far from diagonal.  ``method="exhaustive"`` makes
certify run the exhaustive test rather than the cheaper sufficient certificates.

A second part times certificates at scale (issue 12.3): 14 three-contact bodies, each a
P-matrix that neither ``M + M^T``, nor the H-matrix test, nor any ``D M + M^T D``
certifies (it is not diagonally stable), coupled one way and randomly permuted: a
reducible 42-contact P-matrix that only the block-triangular decomposition decides
(before it: "undecided" above k = 28); and the same with one body replaced by a non-P
three-cycle, which must come with a verified witness.

Run:  python benchmarks/bench_certify.py [--k 20] [--k-large 30] [--repeats 3]
      [--repeats-large 3] [--bodies 14]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def p_matrix(k: int, rng: np.random.Generator) -> np.ndarray:
    K = rng.standard_normal((k, k))
    K = K - K.T
    E = rng.standard_normal((k, k))
    return np.diag(rng.uniform(1.0, 3.0, k)) + 0.5 * K + 0.05 * E


#: Seconds the exhaustive test may take at k = 30 on a 2-core machine (issue 20).
GOAL_K30 = 5.0
#: A 3-contact body: P (minors 1, 1, 1; 1, 21, 1; 121), M + M^T indefinite, not an
#: H-matrix, not diagonally stable (see tests/test_certify_scale.py for the proofs).
BODY = np.array([[1.0, 5.0, -4.0], [0.0, 1.0, 4.0], [5.0, 0.0, 1.0]])
#: The 3-cycle I - 2C: every proper principal minor 1, det -7.
CYCLE = np.array([[1.0, -2.0, 0.0], [0.0, 1.0, -2.0], [-2.0, 0.0, 1.0]])


def bodies(n: int, rng: np.random.Generator, bad: int | None = None) -> np.ndarray:
    """n scaled copies of BODY (CYCLE at ``bad``), one-way coupled, permuted."""
    k = 3 * n
    M = np.zeros((k, k))
    for b in range(n):
        base = CYCLE if b == bad else BODY
        M[3 * b:3 * b + 3, 3 * b:3 * b + 3] = (rng.uniform(0.5, 2, 3)[:, None] * base
                                               * rng.uniform(0.5, 2, 3)[None, :])
        for c in range(b + 1, n):
            if rng.random() < 0.3:
                M[3 * b:3 * b + 3, 3 * c:3 * c + 3] = rng.standard_normal((3, 3))
    perm = rng.permutation(k)
    return M[np.ix_(perm, perm)]


def at_scale(n: int, rng: np.random.Generator) -> None:
    import ncopt

    k = 3 * n
    ncopt.certify(ncopt.LCP(bodies(2, rng), np.zeros(6)))  # imports (scipy.sparse, ...)
    for label, bad in (("P", None), ("not P", n // 2)):
        M = bodies(n, rng, bad)
        lcp = ncopt.LCP(M, np.zeros(k))
        t0 = time.perf_counter()
        cert = ncopt.certify(lcp)
        t_cert = time.perf_counter() - t0
        t0 = time.perf_counter()
        ok = cert.verify()
        t_verify = time.perf_counter() - t0
        blocks = sorted(len(b.index_set) for b in cert.blocks or ())
        extra = (f", witness on pairs {list(cert.witness.index_set)} with "
                 f"{len(cert.witness.solutions)} exact solutions") if cert.witness else ""
        print(f"k = {k} reducible ({label}): certify {t_cert:.3f} s, verify {t_verify:.3f} s; "
              f"is_p = {cert.is_p}, method {cert.method.value}, {len(blocks)} blocks of "
              f"{set(blocks)} pairs, verified {ok}{extra}")


def baseline_all_minors(M: np.ndarray, chunk: int = 1 << 16) -> bool:
    """Every principal minor with batched LAPACK determinants; True iff all > 0."""
    k = M.shape[0]
    masks = np.arange(1, 1 << k, dtype=np.int64)
    bits = ((masks[:, None] >> np.arange(k)) & 1).astype(bool)
    size = bits.sum(axis=1)
    positive = True
    for s in range(1, k + 1):
        idx_all = np.nonzero(bits[size == s])[1].reshape(-1, s)
        for start in range(0, len(idx_all), chunk):
            idx = idx_all[start:start + chunk]
            det = np.linalg.det(M[idx[:, :, None], idx[:, None, :]])
            positive &= bool((det > 0).all())
    return positive


def main() -> None:
    import ncopt

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k", type=int, default=20)
    ap.add_argument("--k-large", type=int, default=30)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--repeats-large", type=int, default=3,
                    help="instances at --k-large (default 3)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--bodies", type=int, default=14,
                    help="three-contact bodies of the reducible problems (default 14: k = 42)")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    ncopt.certify(ncopt.LCP(p_matrix(4, rng), np.zeros(4)), method="exhaustive")  # imports

    print(f"P-matrices M = D + K + E, k = {args.k}: {args.repeats} instances, "
          f"2^{args.k} - 1 = {2 ** args.k - 1} principal minors each")
    print(f"{'instance':>8} {'baseline s':>11} {'certify s':>10} {'ratio':>8}  verdicts")
    ratios = []
    for r in range(args.repeats):
        M = p_matrix(args.k, rng)
        lcp = ncopt.LCP(M, np.zeros(args.k))
        t0 = time.perf_counter()
        base = baseline_all_minors(M)
        t_base = time.perf_counter() - t0
        t0 = time.perf_counter()
        cert = ncopt.certify(lcp, method="exhaustive")
        t_cert = time.perf_counter() - t0
        assert cert.method is ncopt.CertificateMethod.EXHAUSTIVE, cert.method
        ratios.append(t_cert / t_base)
        print(f"{r:>8} {t_base:>11.3f} {t_cert:>10.4f} {ratios[-1]:>8.4f}  "
              f"baseline {base}, certify {cert.is_p} ({cert.info['nodes']} nodes, "
              f"{cert.info['doubtful']} doubtful)")
    gm = float(np.exp(np.mean(np.log(ratios))))
    print(f"k = {args.k}: time ratio certify / all-minors baseline (geometric mean) "
          f"{gm:.4f} = 1/{1 / gm:.0f}  (required <= 1/5, target <= 1/50)")

    from ncopt.analysis.certificates.exhaustive import load_compiled

    t_load, compiled = load_compiled()
    print(f"compiled exhaustive walk: {'compiled' if compiled else 'loaded'} in "
          f"{t_load:.2f} s (once per process{'; compiled once per machine' * compiled}), "
          f"{len(os.sched_getaffinity(0))} cores")
    times = []
    for r in range(args.repeats_large):
        M = p_matrix(args.k_large, rng)
        t0 = time.perf_counter()
        cert = ncopt.certify(ncopt.LCP(M, np.zeros(args.k_large)), method="exhaustive")
        times.append(time.perf_counter() - t0)
        print(f"k = {args.k_large}: certify (exhaustive) {times[-1]:.2f} s for "
              f"{cert.info['nodes']} nodes, is_p = {cert.is_p} (instance {r})")
    med = float(np.median(times))
    print(f"k = {args.k_large}: certify (exhaustive) median {med:.2f} s = {med / GOAL_K30:.2f} "
          f"x the goal of {GOAL_K30:g} s (2-core machine; load average "
          f"{os.getloadavg()[0]:.1f})")

    at_scale(args.bodies, rng)


if __name__ == "__main__":
    main()
