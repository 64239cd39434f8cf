"""Adversarial applied forces for problems with 3D contacts at rest (the circular cone).

The circular cone has no complementary cones to enumerate and no LCP load space, so the
exact cell search of :func:`ncopt.analysis.adversary.adversarial_loads` does not apply.
What this search does, and what it proves:

* first the positive proof of :func:`ncopt.certify`
  (:mod:`ncopt.analysis.certificates.cone_monotone`: De Saxce's map strongly monotone,
  decided exactly): when it holds every applied force has exactly one solution, so no
  adversarial load exists -- ``counts == (1,)`` exact, both loads None and proven absent;
* otherwise it samples applied generalized forces Q -- every force (random unit directions, seeded)
  or, with ``vary``, the load parameters' family ``Q = Q0 + sum t_i dQ/dt_i`` -- and
  solves each with the circular-cone solver within a share of ``time_limit``;
* a sampled force whose count is **proven** (``complete``) and is not one motion -- no
  solution, several, or a continuum whose accelerations differ -- is a witness: it
  refutes "one solution for every applied force" and is re-checkable
  (:meth:`AdversarialLoad.verify` solves it again; ``search="samples"``);
* nothing is claimed about the forces not sampled: ``counts`` is None (not the exact
  spectrum), ``counts_lower`` the counts seen with proofs, ``margin`` 0 (no ball of
  forces with the same count is proven).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ...errors import OptionError

__all__ = ["adversarial_cone", "physical_count", "sample_forces", "ForceSample"]


def physical_count(sols):
    """The number of motions: a continuum with unique accelerations is one."""
    if sols.count == math.inf:
        return 1 if (sols.unique or {}).get("accelerations") else math.inf
    return sols.count


@dataclass(frozen=True)
class ForceSample:
    """One sampled applied force: Q, its load coordinates (with ``vary``), the
    :class:`ncopt.Solutions`, and the proven number of motions (None if not complete)."""

    Q: np.ndarray
    loads: dict | None
    solutions: object
    count: object


def _vary(prob, vary):
    """``vary`` as a list of load parameters of the problem (None stays None)."""
    if vary is None:
        return None
    vary = [vary] if isinstance(vary, str) else list(vary)
    missing = [v for v in vary if v not in prob.load_forces]
    if missing:
        raise OptionError(f"vary names {missing[0]!r}, which is not a load parameter of "
                           f"this scene; its loads: {', '.join(prob.load_forces) or 'none'}")
    return vary


def sample_forces(view, vary, deadline, samples: int, seed: int, progress: bool = False):
    """``(samples, notes)``: applied forces of a view with ``cone`` (module notes), each
    solved with the circular-cone solver within an equal share of what ``deadline``
    leaves; ``notes`` say what stopped the search or was not proven."""
    from ...solvers import solve

    prob = view.cone
    Q0 = np.asarray(prob.mechanics["Q"], dtype=float)
    n = Q0.shape[0]
    vary = _vary(prob, vary)
    if vary is not None:
        D = np.column_stack([prob.load_forces[v] for v in vary])
    rng = np.random.default_rng(seed)
    scale = max(1.0, float(np.linalg.norm(Q0)))
    out, notes, cut = [], [], 0
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=samples, desc="sampled forces", unit="force")
    try:
        for i in range(samples):
            left = deadline.remaining()
            if left is not None and left <= 0:
                notes.append(f"the time limit stopped the search after {i} of {samples} forces")
                break
            if vary is None:
                d = rng.standard_normal(n)
                Q = scale * d / np.linalg.norm(d)
            else:
                Q = Q0 + D @ (scale * rng.standard_normal(D.shape[1]))
            loads = None if vary is None else dict(zip(vary, (Q - Q0) @ np.linalg.pinv(D).T,
                                                       strict=True))
            sols = solve(prob.with_forces(Q), time_limit=None if left is None
                         else left / (samples - i))
            cut += not sols.complete
            out.append(ForceSample(Q, loads, sols,
                                   physical_count(sols) if sols.complete else None))
            if bar is not None:
                bar.update()
    finally:
        if bar is not None:
            bar.close()
    if cut:
        notes.append(f"{cut} sampled forces were not solved completely (combinations beyond "
                     "max_slipping, or the time limit): their counts are unknown")
    return out, notes


def adversarial_cone(view, vary=None, *, time_limit=None, samples: int = 16, seed: int = 0,
                     load_type, result_type):
    """:func:`ncopt.adversarial_loads` of a view with ``cone`` (module notes); the result
    types are the package's (``load_type``: AdversarialLoad, ``result_type``:
    AdversarialLoads), passed in so that this module does not import the package."""
    from ..._common.deadline import Deadline
    from ..certificates.cone import monotone_proof

    prob = view.cone
    deadline = Deadline(time_limit)
    names = tuple(prob.contact_names)
    _vary(prob, vary)  # the names are checked before anything is claimed
    evidence, why = monotone_proof(view, deadline)
    if evidence is not None:
        return result_type(
            multiple=None, no_solution=None, counts=(1,), family=None, space="Q",
            notes=("every applied force has exactly one solution (" + evidence.statement()
                   + "; ncopt.certify, method cone_monotone): no adversarial load exists",),
            counts_exact=True, counts_lower=(1,),
            absent=("multiple", "no_solution"), pair_names=names)
    found, notes = sample_forces(view, vary, deadline, samples, seed)
    seen, best, empty = set(), None, None
    for f in found:
        if f.count is None:
            continue
        seen.add(f.count)
        if f.count == 1:
            continue
        load = load_type(
            kind="no_solution" if f.count == 0 else "multiple", q=f.Q / np.linalg.norm(f.Q),
            exact=tuple(Fraction(float(v)) for v in f.Q), count=f.count, margin=0.0,
            solutions=f.solutions, loads=f.loads, optimal=False, search="samples")
        if f.count == 0 and empty is None:
            empty = load
        elif f.count != 0 and (best is None or f.count > best.count):
            best = load
    notes.append(f"the positive proof does not apply ({why})")
    notes.append("circular cone: sampled applied forces, counts proven per force; no claim "
                 "for the forces not sampled (margins 0: no ball is proven)")
    return result_type(multiple=best, no_solution=empty, counts=None, family=None, space="Q",
                       notes=tuple(notes), counts_exact=False,
                       counts_lower=tuple(sorted(c for c in seen if c != math.inf)),
                       pair_names=names)
