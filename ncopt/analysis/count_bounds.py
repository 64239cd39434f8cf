"""Bounds on a count spectrum when its cells are out of reach (:func:`ncopt.classify`).

The counts realised by exactly solved generic loads (sampled loads and the verified
loads of :func:`ncopt.adversarial_loads`) are a lower bound; the complementary cones'
indices give a proven upper bound (:meth:`ncopt.analysis.cones.ConeSystem.count_upper`).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from ..errors import SolverError
from .cones import (
    ArrangementTooLarge,
    ArrangementUnsupported,
    ConeSystem,
    arrangement,
)

__all__ = ["exact_cells", "count_bounds", "constant_degree", "continuum_load"]


def exact_cells(cs: ConeSystem, deadline, max_cells: int, progress: bool):
    """(the arrangement, None) or (None, why it was not afforded)."""
    from .._common.deadline import TimeLimitReached

    try:
        return arrangement(cs, deadline=deadline, max_cells=max_cells, progress=progress), None
    except ArrangementTooLarge as exc:
        return None, f"the exact spectrum was not attempted: {exc}"
    except TimeLimitReached:
        return None, (f"the cell enumeration did not finish within time_limit = "
                      f"{deadline.time_limit:g} s")
    except ArrangementUnsupported as exc:  # pragma: no cover - never for the full space
        return None, str(exc)


def count_bounds(view, cs: ConeSystem, degenerate: bool, deadline, samples: int,
                  seed: int, progress: bool) -> dict:
    """Counts realised by exactly solved generic loads, and a proven upper bound.

    Returns the keyword arguments of :class:`Singularity` (``counts_exact``,
    ``counts_lower``, ``count_upper``) plus ``witnesses``, ``degree`` and ``how`` (a
    sentence for the reason).
    """
    witnesses: dict = {}
    sums: set = set()
    solved = 0
    loads = _sample_loads(cs, samples, seed)
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=samples, desc="classify: sampled loads", unit="load", leave=False)
    try:
        for exact in loads:
            if deadline.expired():
                break
            counted = _generic_count(cs, exact, deadline)
            if bar is not None:
                bar.update()
            if counted is not None:
                witnesses.setdefault(counted[0], exact)
                sums.add(counted[1])
                solved += 1
    finally:
        if bar is not None:
            bar.close()
    degree = None
    if not degenerate and cs.space == "q":
        degree = constant_degree(cs, sums)
    # the proven bound needs every complementary cone's basis: not after the limit
    upper = None if deadline.expired() else cs.count_upper(degree)

    def exact_now():
        # every generic count is in 0..upper; nondegenerate: in |d|, |d| + 2, ..., upper
        # (upper = 0: no nonsingular cone, e.g. every basis singular -- counts (0,))
        if upper is None:
            return False
        allowed = range(abs(degree), upper + 1, 2) if degree is not None else \
            range(upper + 1)
        return set(allowed) <= set(witnesses)

    if not deadline.expired() and not exact_now():
        for count, exact in _adversarial_witnesses(view, cs, deadline):
            witnesses.setdefault(count, exact)
            solved += 1
    lower = tuple(sorted(witnesses))
    exact_now = exact_now()
    how = (f"counts from {solved} exactly solved generic loads and "
           + ("no upper bound (the time limit came first)" if upper is None else
              f"a bound from the {cs.count_upper()} nonsingular complementary cones"
              + (" and the degree" if degree is not None else ""))
           + ("; together they leave no other count" if exact_now else
              " (counts_lower and count_upper are bounds)"))
    return {"counts_exact": exact_now, "counts_lower": lower, "count_upper": upper,
            "witnesses": witnesses, "degree": degree, "how": how}


def _sample_loads(cs: ConeSystem, samples: int, seed: int):
    """Exact loads: alternately a random direction and a random point inside a random
    nonsingular complementary cone (which reaches the regions where cones overlap)."""
    rng = np.random.default_rng(seed)
    k = cs.k
    for t in range(samples):
        if t % 2 == 0:
            q = rng.standard_normal(k)
        else:
            mask = int(rng.integers(0, 1 << k))
            cols = np.array([[float(v) for v in col] for col in
                             (cs.oy[i] if (mask >> i) & 1 else cs.ox[i] for i in range(k))]).T
            q = cols @ rng.exponential(size=k)
            if not np.all(np.isfinite(q)) or not np.any(q):
                q = rng.standard_normal(k)
        q = q / np.max(np.abs(q))
        yield tuple(Fraction(float(v)) for v in q)


def _generic_count(cs: ConeSystem, exact, deadline) -> tuple[int, int | None] | None:
    """(count, index sum) of an exact load that turns out generic
    (:meth:`ConeSystem.generic_masks`), else None."""
    q = np.array([float(v) for v in exact])
    _, masks = cs.solve_generic(q, exact, time_limit=deadline.remaining())
    if masks is None:
        return None
    return len(masks), sum(cs.index(m) for m in masks) if cs.space == "q" else None


def _adversarial_witnesses(view, cs: ConeSystem, deadline):
    """(count, exact load) of the verified loads of the mixed-integer load search."""
    from .adversary import adversarial_loads

    adv = adversarial_loads(view, search="milp", time_limit=deadline.remaining())
    for a in (adv.multiple, adv.no_solution):
        if a is not None and cs.generic_masks(a.solutions) is not None:
            yield a.count, a.exact


def constant_degree(cs: ConeSystem, sums) -> int | None:
    values = {s for s in sums if s is not None}
    if len(values) > 1:  # pragma: no cover - the degree theorem
        raise SolverError(f"index sums {sorted(values)} differ between regions of a "
                          "nondegenerate problem")
    return values.pop() if values else None


def continuum_load(cs: ConeSystem) -> tuple | None:
    """``B_a 1`` for a singular basis a: every ``lam = 1 + t v`` (v in the kernel) solves
    (:meth:`ConeSystem.continuum_load`)."""
    return cs.continuum_load()
