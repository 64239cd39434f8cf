""":func:`ncopt.adversarial_loads` under the physical criterion (sticking contacts): the
witness loads of the physical count spectrum, over every applied force.

The physical strategy (:func:`ncopt.analysis.certificates.physical.certify_physical`)
counts the physical solutions on every cell of the physical load space; its deepest
load with the most solutions and its deepest load with none are the adversarial loads,
each with the applied forces that make it and :func:`ncopt.solve` of them.
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import OptionError
from ...lcp.view import Criterion
from ..certificates.physical import STATEMENT, certify_physical, load_margin
from .results import AdversarialLoad, AdversarialLoads, NoSolutionCertificate

__all__ = ["physical_adversarial_loads"]


def physical_adversarial_loads(view, vary, deadline) -> AdversarialLoads:
    """The adversarial loads of a problem under the physical criterion (module notes).

    ``vary`` must be None: the loads range over every applied force (the physical load
    space).  A run cut short by ``deadline`` reports the loads found so far, and no
    exact counts.
    """
    if vary is not None:
        raise OptionError("vary must be None for a problem with sticking contacts: its "
                          "adversarial loads range over every applied force (the physical "
                          "load space); a load family is not supported for them yet")
    prob = view.contact
    cert = certify_physical(view, deadline=deadline)
    spec = cert.spectrum
    notes = list(cert.notes) + [STATEMENT]

    def load(w, kind):
        if w is None:
            return None
        if w.solved is None:
            notes.append(f"a {kind} load exists but no applied force at this state makes it")
            return None
        from ...lcp.exact import to_fraction

        _, eq = w.solved.lcp.exact
        exact = tuple(to_fraction(v) for v in eq)
        qf = np.array([float(v) for v in exact])
        norm = float(np.linalg.norm(qf))
        proof = None
        if kind == "no_solution":
            proof = NoSolutionCertificate(load=w.exact_rhs, evidence=(), space="B",
                                          problem=prob, criterion=Criterion.PHYSICAL)
        return AdversarialLoad(kind=kind, q=qf / norm, exact=exact, count=w.count,
                               margin=load_margin(prob, w.coordinates), solutions=w.solved,
                               certificate=proof, search="cells")

    continuum = spec.counts is not None and math.inf in spec.counts
    counts = None if spec.counts is None else tuple(int(c) for c in spec.counts
                                                    if c != math.inf)
    if continuum:
        notes.append("some loads have a continuum of reactions (static indeterminacy): "
                     "'multiple' is such a load")
    most = spec.most if spec.most is not None else (
        cert.witness if cert.witness is not None and cert.witness.count != 0 else None)
    return AdversarialLoads(multiple=load(most, "multiple"),
                            no_solution=load(spec.no_solution, "no_solution"), counts=counts,
                            space="q", notes=tuple(notes),
                            counts_exact=spec.exact and counts is not None and not continuum,
                            pair_names=view.pair_names)
