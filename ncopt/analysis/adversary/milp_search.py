"""The mixed-integer search for adversarial loads (k above the cell enumeration):
sampled loads, pattern MILPs for the most solutions, Ville's alternative and box proofs
for no solution."""

from __future__ import annotations

import dataclasses
from fractions import Fraction

import numpy as np

from ...errors import SolverError
from .deepest import (
    candidate_loads,
    exact_in_family,
    family_coordinates,
    no_solution_certificate,
    normalised,
)
from .families import s_row, unit_vector
from .results import AdversarialLoad, NoSolutionCertificate

__all__ = ["MilpSearch", "SMALL_K", "MILP_SECONDS", "BOX_SECONDS"]


#: Below this many pairs the per-cone Farkas certificate (2^k cones) is built for sampled
#: no-solution loads, and exact enumeration decides counts; above, the complete MILP.
SMALL_K = 12
#: Seconds one pattern MILP may take (its incumbents come early; proofs rarely do).
MILP_SECONDS = 10.0
#: Seconds one box proof of a no-solution margin may take before the box stops growing.
BOX_SECONDS = 5.0


class MilpSearch:
    """The mixed-integer load search of :mod:`ncopt.analysis.adversary.load_search`, verified
    exactly."""

    def __init__(self, cs, fam, deadline, notes, *, samples: int, seed: int):
        from .load_search import ExactFamily, float_generators

        self.cs, self.fam, self.deadline, self.notes = cs, fam, deadline, notes
        self.samples, self.seed = samples, seed
        k = cs.k
        self.Wf = np.eye(k) if fam is None else fam.Wf
        self.p = self.Wf.shape[1]
        self.s_row = s_row(fam)
        self.efam = ExactFamily(k, None if fam is None else fam.W,
                                fam is not None and fam.affine)
        self.P, self.N = float_generators(cs)
        self.generic_counts: set[int] = set()
        self.sampled: list = []  # ((q, exact, sols), generic) of the sampled loads

    # -- verification ----------------------------------------------------------------------
    def solved(self, qf=None, exact=None, deadline=None):
        """(q, exact, solutions) at the family load nearest ``qf`` (or ``exact``), or None
        when the complete search did not finish by ``deadline`` (default: the search's)."""
        exact = exact_in_family(self.cs, self.fam, qf) if exact is None else exact
        if not any(exact):
            return None
        q, exact = normalised(exact)
        deadline = self.deadline if deadline is None else deadline
        sols, _ = self.cs.solve_generic(q, exact, time_limit=deadline.remaining())
        if not sols.complete:
            return None
        return q, exact, sols

    def generic(self, sols) -> bool:
        ok = self.cs.generic_masks(sols) is not None
        if ok:
            self.generic_counts.add(sols.count)
        return ok

    def degree(self) -> int | None:
        """The degree (sum of indices at a generic load, the same for all of them) when no
        principal minor vanishes (decided exactly for k <= 12), else None.

        A nonzero degree means every load has a solution: a load without one has a
        neighbourhood without one (the cones are closed), hence generic loads with none.
        """
        if self.cs.space != "q" or self.cs.k > SMALL_K or self.deadline.expired() or \
                any(v == 0 for v in self.cs.minors().values()):
            return None
        sums = {sum(self.cs.index(m) for m in self.masks(got[2]))
                for got, generic in self.sampled if generic}
        if len(sums) > 1:  # pragma: no cover - the degree theorem
            raise SolverError(f"index sums {sorted(sums)} differ between generic loads of a "
                              "nondegenerate problem")
        return sums.pop() if sums else None

    def masks(self, sols) -> list[int]:
        return self.cs.generic_masks(sols) or []

    def load(self, kind, q, exact, sols, margin, *, optimal, certificate=None,
             margin_proof=None) -> AdversarialLoad:
        t, loads = family_coordinates(self.fam, q)
        return AdversarialLoad(kind=kind, q=q, exact=exact, count=sols.count, margin=margin,
                               solutions=sols, t=t, loads=loads, certificate=certificate,
                               optimal=optimal, search="milp",
                               margin_proof=margin_proof)

    # -- sampled loads ---------------------------------------------------------------------
    def sample(self) -> None:
        """Solve ``samples`` loads of the family exactly (at most a third of the time
        left): alternately random directions and projections of random points inside
        random complementary cones, which reach the regions where cones overlap."""
        rng = np.random.default_rng(self.seed)
        share = None if self.deadline.remaining() is None else self.deadline.remaining() / 3
        stop = self.deadline.within(share)
        for t in range(self.samples):
            if stop.expired():
                break
            if t % 2 == 0:
                u = rng.standard_normal(self.p)
            else:
                mask = int(rng.integers(0, 1 << self.cs.k))
                B = np.where([(mask >> i) & 1 for i in range(self.cs.k)], -self.N, self.P)
                u = self.Wf.T @ (B @ rng.exponential(size=self.cs.k))
            if self.s_row is not None and self.s_row @ u < 0:
                u = -u
            if not np.all(np.isfinite(u)) or not np.any(u):
                continue
            got = self.solved(self.Wf @ (u / np.linalg.norm(u)), deadline=stop)
            if got is not None:
                self.sampled.append((got, self.generic(got[2])))

    # -- several solutions -----------------------------------------------------------------
    def facet_rows(self, masks, with_s: bool = True) -> np.ndarray:
        rows = []
        for mask in masks:
            det, facet, _, _ = self.cs.basis(mask)
            if not det:
                continue
            for n in facet:
                r = self.Wf.T @ unit_vector(n)
                if np.linalg.norm(r) > 0:
                    rows.append(r / np.linalg.norm(r))
        if with_s and self.s_row is not None:
            rows.append(self.s_row)
        return np.vstack(rows) if rows else np.zeros((0, self.p))

    def multiple_at(self, u=None, got=None) -> AdversarialLoad | None:
        """The verified multiple-solution load at ``Wf u`` (or an already solved one)."""
        got = self.solved(self.Wf @ u) if got is None else got
        if got is None:
            return None
        q, exact, sols = got
        if sols.count < 2 or not self.generic(sols):
            return None
        margin = min(self.efam.facet_margin(self.cs, exact, self.masks(sols)),
                     self.efam.s_margin(exact))
        if not margin > 0:
            return None
        return self.load("multiple", q, exact, sols, margin, optimal=False)

    def deepened(self, a: AdversarialLoad) -> AdversarialLoad:
        """The deepest load inside every cone of a's solutions (an SOCP), if better."""
        from .load_search import deepest_point

        u = deepest_point(self.facet_rows(self.masks(a.solutions)), self.p)
        b = None if u is None or self.deadline.expired() else self.multiple_at(u)
        return b if b is not None and (b.count, b.margin) > (a.count, a.margin) else a

    def multiple(self, max_copies: int) -> AdversarialLoad | None:
        """The sampled loads with most solutions, deepened; then MILP moves: one more cone
        next to the best load's cones (``fixed``), else any m = count + 1 patterns."""
        best = None
        seen = sorted((got for got, generic in self.sampled
                       if generic and got[2].count >= 2), key=lambda g: -g[2].count)
        for got in seen[:3]:
            a = self.multiple_at(got=got)
            if a is not None:
                a = self.deepened(a)
                if best is None or (a.count, a.margin) > (best.count, best.margin):
                    best = a
        upper = self.cs.count_upper() if self.cs.k <= SMALL_K else None
        finished = upper is not None and best is not None and best.count >= upper
        local = best is not None
        while not finished and not self.deadline.expired():
            if local:
                fixed = tuple(tuple(i for i in range(self.cs.k) if (mask >> i) & 1)
                              for mask in self.masks(best.solutions))
                out = self.pattern_search(len(fixed) + 1, fixed)
            else:
                m = 2 if best is None else best.count + 1
                if m > max_copies:
                    self.notes.append(f"multiple: max_copies = {max_copies} reached; loads "
                                      "with more solutions were not searched for")
                    break
                out = self.pattern_search(m, ())
            a = None if out.u is None else self.multiple_at(out.u)
            if a is None:
                if local:  # no verified cone next to best's: search all patterns
                    local = False
                    continue
                finished = out.status == "infeasible"
                if out.u is not None:
                    self.notes.append(f"multiple: the MILP's load in {m} cones did not "
                                      "verify as generic; the search stopped there")
                break
            a = self.deepened(a)
            if best is not None and (a.count, a.margin) <= (best.count, best.margin):
                local = False  # the local move did not help
                continue
            best = a
            finished = upper is not None and best.count >= upper
            local = True
        if best is None:
            return None
        return dataclasses.replace(best, optimal=finished)

    def pattern_search(self, m: int, fixed: tuple):
        from .load_search import pattern_milp

        left = self.deadline.remaining()
        return pattern_milp(self.P, self.N, self.Wf, m, s_row=self.s_row, improving=1,
                            fixed=fixed, time_limit=MILP_SECONDS if left is None else
                            min(MILP_SECONDS, left / 2))

    # -- no solution -----------------------------------------------------------------------
    def no_solution(self) -> AdversarialLoad | None:
        from .load_search import ville_vector

        cs = self.cs
        if self.deadline.expired():
            return None
        cols = [tuple(int(i == j) for i in range(cs.k)) for j in range(cs.k)] \
            if self.fam is None else [tuple(row[c] for row in self.fam.W)
                                      for c in range(self.p)]
        y = ville_vector(cs, self.efam, cols)
        if y is not None:
            a = self.halfspace_load(y)
            if a is not None:
                return a
        if self.deadline.expired():
            return None
        return self.sampled_no_solution()

    def halfspace_load(self, y) -> AdversarialLoad | None:
        """The deepest unit load of ``{y . q < 0}`` within the family, certified."""
        from .load_search import deepest_point

        d = self.Wf.T @ np.array([float(v) for v in self.efam.project(y)])
        d = -d / np.linalg.norm(d)
        u = d
        if self.s_row is not None:
            u = deepest_point(np.vstack([d, self.s_row]), self.p)
            if u is None:
                return None
        got = self.solved(self.Wf @ u)
        if got is None:
            return None
        q, exact, sols = got
        cert = NoSolutionCertificate(load=tuple(exact), evidence=(), space=self.cs.space,
                                     problem=self.cs.obj, common_y=tuple(y))
        if sols.count != 0 or not cert.verify():
            return None
        self.generic_counts.add(0)
        margin = min(self.efam.distance_to_hyperplane(y, exact), self.efam.s_margin(exact))
        if not margin > 0:
            return None
        return self.load("no_solution", q, exact, sols, margin, optimal=self.s_row is None,
                         certificate=cert)

    def sampled_no_solution(self) -> AdversarialLoad | None:
        """The best of a few sampled no-solution loads (deepened when k is small)."""
        best = None
        tried = 0
        for got, _ in self.sampled:
            if self.deadline.expired() or tried == 3:
                break
            if got[2].count != 0:
                continue
            tried += 1
            a = self.certified_outside(*got)
            if a is not None and self.cs.k <= SMALL_K:
                a = self.deepened_outside(a)
            if a is not None and (best is None or a.margin > best.margin):
                best = a
        if best is not None:
            self.notes.append("no_solution: sampled loads proven solution-free, the best one"
                              + (" deepened" if self.cs.k <= SMALL_K else "")
                              + "; not proven the deepest")
        return best

    def deepened_outside(self, a: AdversarialLoad) -> AdversarialLoad:
        """Alternate: per cone, its most violated facet at the load; then the deepest load
        violating all of those (an SOCP).  Each step's value is at least the last's."""
        from .load_search import deepest_point

        groups = candidate_loads(self.cs, self.Wf,
                             lambda mask: self.facet_rows([mask], with_s=False))
        if not all(len(g) for g in groups):
            return a
        best, u = a, self.Wf.T @ a.q
        for _ in range(6):
            if self.deadline.expired():
                break
            A = -np.vstack([g[int(np.argmin(g @ u))] for g in groups])
            if self.s_row is not None:
                A = np.vstack([A, self.s_row])
            u = deepest_point(A, self.p)
            got = None if u is None else self.solved(self.Wf @ u)
            if got is None or got[2].count != 0:
                break
            b = self.farkas_outside(*got)
            if b is None or not b.margin > best.margin * (1 + 1e-9):
                break
            best = b
        return best

    def farkas_outside(self, q, exact, sols) -> AdversarialLoad | None:
        """A no-solution load with a Farkas vector per cone; margin: the distance to the
        nearest of their hyperplanes (exact, rounded down)."""
        cert = no_solution_certificate(self.cs, exact)
        if cert is None or not cert.verify():
            return None
        margin = min([self.efam.distance_to_hyperplane(e.y, exact) for e in cert.evidence]
                     + [self.efam.s_margin(exact)])
        if not margin > 0:
            return None
        return self.load("no_solution", q, exact, sols, margin, optimal=False,
                         certificate=cert)

    def certified_outside(self, q, exact, sols) -> AdversarialLoad | None:
        """A no-solution load with a margin proven by Farkas vectors (small k) or by the
        complete search over a box of loads around it."""
        from ...solvers import solve
        from .load_search import box_lcp

        if self.cs.k <= SMALL_K:
            return self.farkas_outside(q, exact, sols)
        s_margin = self.efam.s_margin(exact)
        if self.cs.space != "q":
            return None
        sigma = float(np.linalg.svd(self.Wf, compute_uv=False).min()) * (1.0 - 1e-9)
        # grow the box while each proof is quick: the last proven radius is the margin
        proven, proof_of = None, None
        rho = Fraction(1, 64)
        while not self.deadline.expired() and rho <= 1:
            left = self.deadline.remaining()
            box = box_lcp(self.cs, self.Wf, exact, rho)
            proof = solve(box, method="milp", time_limit=BOX_SECONDS if left is None
                          else min(BOX_SECONDS, left / 2))
            if not proof.complete or proof.count != 0:
                if proven is None and proof.complete:
                    rho /= 8  # a solution within 1/64: start smaller
                    if rho < Fraction(1, 1 << 30):
                        break
                    continue
                break
            proven, proof_of = rho, proof
            rho *= 2
        if proven is None:
            return None
        margin = min(float(proven) * sigma, s_margin)
        if not margin > 0:
            return None
        return self.load("no_solution", q, exact, sols, margin, optimal=False,
                         margin_proof=proof_of)
