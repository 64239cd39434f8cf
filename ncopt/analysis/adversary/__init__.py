"""Adversarial loads: the load with the most solutions and a load with none, deepest inside.

Which loads break the dynamics, and how badly?  The loads with c solutions are the
points lying in exactly c complementary cones (the paper's (3.2)); their regions are
unions of cells of the facet arrangement (:mod:`ncopt.analysis.cones`).  Two searches:

Small families (dimension <= ``max_dim``, k <= 8, an affordable cell bound): the
cells are enumerated exactly first, so *whether* a multiple-solution or a no-solution
load exists is decided exactly.  Then the worst case, the unit load deepest inside its
region, is optimised:

* ``multiple``: over the cells with the largest count c and their sets S of cones,
  maximise r such that the ball of radius r around the unit load q lies in every cone
  of S, i.e. ``n . q >= r |n|`` for every oriented facet normal n of those cones -- a
  second-order cone program (cvxpy + Clarabel, ``|q| <= 1``).  Every load in that ball
  has at least c solutions.
* ``no_solution``: maximise r such that, for every complementary cone, *one* chosen
  facet (or, for a singular cone, a hyperplane containing its span) is violated by at
  least r: a mixed-integer LP with one binary per candidate facet (cvxpy + HiGHS;
  ``|q|_inf <= 1``, so ``|n . q| <= sqrt(p)`` and the big-M ``sqrt(p) + 1`` is exact),
  then re-optimised in the Euclidean norm with the chosen facets fixed (an SOCP).
  Every load in that ball has no solution.

The answers are then checked exactly: the load is solved by exact enumeration
(``.solutions``) and, for ``no_solution``, a Farkas certificate is built -- for every
complementary cone a vector y with ``y^T B_a >= 0`` and ``y . q < 0`` -- which
:meth:`NoSolutionCertificate.verify` re-checks from the problem's data in plain
rational arithmetic.  Should an optimiser fail, the exact interior point of a cell of
the right count is used instead, so an existing load is never missed.

Any k (:mod:`ncopt.analysis.adversary.load_search`): exactly solved sampled loads, then
mixed-integer
programs over complementary patterns sharing one load (one more cone next to the
best load's, else any m = count + 1), each load polished by an SOCP inside its cones;
no-solution loads from one Farkas vector for all cones (y >= 0, M^T y <= 0) or from
sampled loads proven solution-free.  Every load is verified by a complete exact
method, its margin is computed from exact data and rounded down, and what is not
known is said: ``counts`` becomes bounds (``counts_lower``, ``count_upper``), a
search cut short by ``time_limit`` reports ``optimal=False``, and a nonzero degree
proves that no load lacks a solution.

Load families
-------------
``vary=("Y", "M")`` (a ContactProblem) restricts the loads to
``q(t) = q0 + D t`` of :meth:`ContactProblem.load_family`: only the named load
parameters change, the others stay at the problem's values.  When ``q0`` lies in the
span of D (loads entering linearly, as applied forces do, with no other fixed term)
the family is a linear subspace V and loads are unit vectors of V; otherwise the
family is homogenised, ``V = span(q0, D)`` with a positive ``q0`` coefficient s, and
a unit q of V stands for the family member ``q / s = q0 + D t`` (counts are invariant
under positive scaling).  Margins are distances within V, in the norm of the LCP's
load space (B* of (3.2)).

Modules: :mod:`.results` (what is returned), :mod:`.families` (the family against the
cones), :mod:`.milp_search` (any k), :mod:`.deepest` (the deepest loads and Farkas
certificates), :mod:`.load_search` (the MILP and SOCP kernels), :mod:`.physical_loads`
(the physical criterion: sticking contacts, over every applied force).

References
----------
Ivanov (2003), section 2 ((2.9)-(2.11): Painleve's Y = 0 restriction), section 3.
"""

from __future__ import annotations

import math

from ...errors import OptionError
from .deepest import deepest_multiple, deepest_outside
from .families import Geometry, resolve_family
from .milp_search import SMALL_K, MilpSearch
from .results import (
    AdversarialLoad,
    AdversarialLoads,
    ConeEvidence,
    LoadFamily,
    NoSolutionCertificate,
)

__all__ = ["adversarial_loads", "AdversarialLoads", "AdversarialLoad", "LoadFamily",
           "NoSolutionCertificate", "ConeEvidence", "SEARCHES"]


#: ``search="auto"`` enumerates cells only up to this k (its optimisers see all 2^k cones).
_CELLS_K = 8
SEARCHES = ("auto", "cells", "milp")


def adversarial_loads(obj, vary=None, *, max_dim: int = 4,
                      time_limit: float | None = None, search: str = "auto",
                      max_cells: int | None = None, max_copies: int = 8, samples: int = 32,
                      seed: int = 0) -> AdversarialLoads:
    """The load with the most solutions and a load with none, each deepest in its region.

    Parameters
    ----------
    obj : LCP, DefiningMapping or ContactProblem
    vary : sequence of str or LoadFamily, optional
        Restrict the loads to a family: names of load parameters of a ContactProblem
        (``("Y", "M")``; the others stay at the problem's values, see
        :meth:`ContactProblem.load_family`), or an explicit ``LoadFamily(q0, D)``.
        Default: every load q of the LCP.  A problem under the physical criterion
        (sticking contacts) ranges over every applied force: ``vary`` is refused.
        With 3D contacts at rest (the circular cone) ``vary`` names load parameters;
        when the strong-monotonicity proof of :func:`ncopt.certify` holds no
        adversarial load exists (proven), else forces are sampled, each count proven
        (:mod:`ncopt.analysis.adversary.cone_search`).
    max_dim : int, optional
        Largest dimension of the load family (k for all loads) for which
        ``search="auto"`` enumerates the cell arrangement (exact); larger families use
        the mixed-integer search.
    time_limit : float, optional
        Seconds for the whole search (None: no limit).  When it runs out, the best
        verified loads found so far are returned with ``optimal=False``.
    search : {"auto", "cells", "milp"}, optional
        ``"cells"``: the exact cell enumeration (small families; raises OptionError
        when it is not affordable); ``"milp"``: the mixed-integer search over
        complementary patterns (any k); ``"auto"``: cells when the family has
        dimension <= max_dim, k <= 8 and the cell bound is affordable, else milp.
    max_cells : int, optional
        Cell budget of the enumeration (default :data:`ncopt.analysis.cones.MAX_CELLS`).
    max_copies : int, optional
        Most complementary patterns the MILP asks one load to lie in (default 8); a
        load with more solutions is still found and counted exactly, but not deepened.
    samples : int, optional
        Candidate loads tried for ``no_solution`` when no single Farkas vector exists
        (an S-matrix); each is proven solution-free by the complete search.
    seed : int, optional
        Seed of those candidates.

    Returns
    -------
    AdversarialLoads
        ``multiple`` and ``no_solution`` (None when no such load exists, e.g. for a
        P-matrix, or, after the MILP search, when none was found -- ``counts_exact``
        says which), the count spectrum ``counts`` over the family (exact from the
        cells; otherwise None with ``counts_lower``, ``count_upper``), ``notes``.

    Notes
    -----
    Cells: existence is decided exactly from the cell enumeration of
    :mod:`ncopt.analysis.cones`; the deepest load is found with an SOCP (``multiple``) or a
    MILP followed by an SOCP (``no_solution``), see the module docstring.  MILP
    search (:mod:`ncopt.analysis.adversary.load_search`): ``multiple`` from a mixed-integer program
    over
    m copies of the complementarity system sharing one load (m = 2, then more while
    loads with more solutions exist), polished by an SOCP inside the cones found;
    ``no_solution`` from one exact Farkas vector for every cone when M is not an
    S-matrix (margin 1, the largest possible), else from sampled loads proven
    solution-free.  Every returned load is solved by a complete exact method and its
    margin is computed from exact data and rounded down (for sampled no-solution
    loads of k > 12: proven by one more complete search over a box of loads).

    Examples
    --------
    >>> import ncopt
    >>> adv = ncopt.adversarial_loads(ncopt.LCP([[-1.0]], [0.0]))   # a fold
    >>> adv.multiple.count, adv.multiple.q.tolist(), adv.no_solution.q.tolist()
    (2, [1.0], [-1.0])

    References
    ----------
    Ivanov (2003), section 3 and Figs 2-3; section 2, (2.9)-(2.11).
    """
    from ..._common import validate as iv
    from ..._common.deadline import Deadline, TimeLimitReached
    from ...lcp.view import Criterion, as_problem
    from ..cones import (
        MAX_CELLS,
        ArrangementTooLarge,
        ArrangementUnsupported,
        ConeSystem,
        arrangement,
    )

    view = as_problem(obj)
    if view.cone is not None:  # the circular cone: sampled forces (cone_search.py)
        from .cone_search import adversarial_cone

        return adversarial_cone(view, vary, time_limit=iv.time_limit(time_limit),
                                samples=iv.integer("samples", samples, minimum=1),
                                seed=iv.integer("seed", seed, minimum=0),
                                load_type=AdversarialLoad, result_type=AdversarialLoads)
    max_dim = iv.integer("max_dim", max_dim, minimum=1)
    time_limit = iv.time_limit(time_limit)
    search = iv.choice("search", search, SEARCHES)
    max_cells = MAX_CELLS if max_cells is None else iv.integer("max_cells", max_cells,
                                                               minimum=1)
    max_copies = iv.integer("max_copies", max_copies, minimum=2)
    samples = iv.integer("samples", samples, minimum=0)
    seed = iv.integer("seed", seed, minimum=0)
    deadline = Deadline(time_limit)
    if view.criterion is Criterion.PHYSICAL:
        # sticking contacts: witness loads of the physical count spectrum
        from .physical_loads import physical_adversarial_loads

        return physical_adversarial_loads(view, vary, deadline)
    if view.no_pairs:
        return AdversarialLoads(multiple=None, no_solution=None, counts=(1,), notes=(
            "no contact carries a complementary pair: one solution for every load",),
            pair_names=())
    cs = ConeSystem(view)
    fam = resolve_family(cs, vary)
    names = view.pair_names
    notes: list[str] = []
    dim = cs.k if fam is None else len(fam.W[0])
    fam_out = None if fam is None else fam.family
    try:
        p_matrix = cs.space == "q" and cs.k <= 16 and cs.is_p(deadline.check)
    except TimeLimitReached:
        p_matrix = False  # not decided: the searches below stop at once
    if p_matrix:
        return AdversarialLoads(multiple=None, no_solution=None, counts=(1,), family=fam_out,
                                space=cs.space,
                                notes=("A* is a P-matrix: one solution for every load",),
                                pair_names=names)
    if search == "auto":
        search = "cells" if dim <= max_dim and cs.k <= _CELLS_K else "milp"
        fallback = True
    else:
        fallback = False
    if search == "cells":
        try:
            arr = arrangement(cs, None if fam is None else fam.W,
                              affine=fam is not None and fam.affine, deadline=deadline,
                              max_cells=max_cells)
        except ArrangementUnsupported as exc:
            return AdversarialLoads(multiple=None, no_solution=None, counts=None,
                                    family=fam_out, space=cs.space, notes=(str(exc),),
                                    pair_names=names)
        except (ArrangementTooLarge, TimeLimitReached) as exc:
            why = str(exc) if isinstance(exc, ArrangementTooLarge) else \
                f"the cell enumeration did not finish within time_limit = {time_limit:g} s"
            if not fallback:
                raise OptionError(f"search='cells' cannot be used here: {why}; use "
                                  "search='auto' or 'milp'") from None
            notes.append(f"{why}; the mixed-integer search was used instead")
        else:
            return _from_cells(cs, arr, fam, notes, names)
    search_ = MilpSearch(cs, fam, deadline, notes, samples=samples, seed=seed)
    search_.sample()
    multiple = search_.multiple(max_copies)
    degree = search_.degree()
    no_solution = None
    if degree:
        notes.append(f"no_solution: the degree is {degree} (no principal minor vanishes), so "
                     "every load has a solution")
    else:
        no_solution = search_.no_solution()
    lower = tuple(sorted({a.count for a in (multiple, no_solution)
                          if a is not None and a.count != math.inf} | search_.generic_counts))
    upper = cs.count_upper(degree) if cs.k <= SMALL_K and not deadline.expired() else None
    # all loads, nondegenerate: counts lie in |d|, |d| + 2, ..., upper; found all => exact
    exact = fam is None and degree is not None and upper is not None and \
        set(range(abs(degree), upper + 1, 2)) <= set(lower)
    if deadline.expired():
        notes.append(f"time_limit = {time_limit:g} s reached: the best verified loads found "
                     "so far are reported")
    return AdversarialLoads(multiple=multiple, no_solution=no_solution,
                            counts=lower if exact else None, family=fam_out, space=cs.space,
                            notes=tuple(notes), absent=("no_solution",) if degree else (),
                            counts_exact=exact, counts_lower=lower, count_upper=upper,
                            pair_names=names)


def _from_cells(cs, arr, fam, notes, names) -> AdversarialLoads:
    """The exact path: the deepest loads of the cells with the largest count and none."""
    counts = tuple(sorted({c.count for c in arr.cells}))
    geo = Geometry(cs, arr, fam)
    finite = [c for c in arr.cells if c.count != math.inf]
    top = max((c.count for c in finite), default=0)
    multiple = None
    if top >= 2:
        multiple = deepest_multiple(cs, arr, geo, fam, [c for c in finite if c.count == top], notes)
    no_solution = None
    if any(c.count == 0 for c in arr.cells):
        empty = [c for c in arr.cells if c.count == 0]
        no_solution = deepest_outside(cs, arr, geo, fam, empty, notes)
    singular = any(not cs.basis(m)[0] for m in range(1 << cs.k))  # cached by the cells
    continuum = cs.continuum_load() if singular and fam is None else None
    if continuum is not None and (multiple is None or multiple.count != math.inf):
        notes.append("degenerate: loads on the span of a singular complementary cone, "
                     "e.g. continuum_load, have infinitely many solutions (no region; "
                     "counts are those of generic loads)")
    return AdversarialLoads(multiple=multiple, no_solution=no_solution, counts=counts,
                            family=None if fam is None else fam.family, space=cs.space,
                            notes=tuple(notes), pair_names=names, continuum_load=continuum,
                            singular=singular)
