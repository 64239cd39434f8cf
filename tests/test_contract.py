"""One contract for every registered method and variant (:mod:`ncopt.testing`).

Every method in ``ncopt.solvers.SOLVERS``, every variant its ``MethodInfo`` declares and
``method="auto"`` run :func:`ncopt.testing.check_method_contract` on LCPs, sliding and
sticking contact problems: every reported solution exact (checked in Fractions),
``complete=True`` only when proven and then the list of the exact enumeration, honest
statuses, each solution once, ``time_limit`` honoured.

The scaling tests add: on data scaled by powers of two (exactly), a complete answer has
the same count as on the unscaled data.  The fake backends at the end break one promise
each and show that the contract catches it.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ncopt
from ncopt.solvers import SOLVERS, MethodInfo
from ncopt.testing import (
    ContractViolation,
    check_method_contract,
    check_result,
    contract_instances,
    proves_complete,
    random_integer_lcp,
    scaled_lcp,
)

#: (method, variant): every registered method with its default options and each variant
#: it declares, and ``method="auto"`` (the default of solve: it chooses a complete method)
VARIANTS = tuple((m, None) for m in ncopt.available_methods()) + tuple(
    (m, v.name) for m in ncopt.available_methods() for v in ncopt.method_info(m).variants) \
    + (("auto", None),)
#: seeds per family: the NLP method is slow per problem (IPOPT multistart), auto runs a
#: registered method (enumerate at these sizes); the plain HiGHS MIP meets every pattern
#: of a continuum with no-good cuts (the sticking seeds 4 and 5, k = 6 pairs: 8 s each)
SEEDS = {"mpcc": 2, "auto": 3, "milp-highs": 4}
KINDS = ("lcp", "sliding", "sticking")


def _id(method, variant):
    return method if variant is None else f"{method}-{variant}"


def test_the_registry_declares_the_milp_engines_as_variants():
    info = ncopt.method_info("milp")
    (highs,) = info.variants
    assert dict(highs.options) == {"engine": "highs"} and not highs.proves_complete
    assert info.variant(None).proves_complete and info.variant("highs") is highs
    with pytest.raises(ncopt.OptionError, match="variant must be one of"):
        info.variant("cplex")
    with pytest.raises(ncopt.OptionError, match="variant must be one of"):
        check_method_contract("milp", variant="cplex")
    with pytest.raises(ncopt.OptionError, match="time_limit"):
        check_method_contract("milp", time_limit=-1)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("method,variant", [pytest.param(m, v, id=_id(m, v))
                                            for m, v in VARIANTS])
def test_contract(method, variant, kind):
    seeds = SEEDS.get(_id(method, variant), 15 if kind == "lcp" else 6)
    report = check_method_contract(method, variant=variant,
                                   instances=contract_instances((kind,), seeds=seeds),
                                   check_time_limit=kind == "lcp")
    assert len(report.checked) >= seeds


# -- the whole float range: exact power-of-two scalings keep the answer -------------------
_SCALE = settings(max_examples=15, deadline=None, derandomize=True,
                  suppress_health_check=[HealthCheck.too_slow])


def _integer_base(seed):
    # entries in [-2, 2]: times 2^e they stay exact for e in [-1074, 1022]
    return random_integer_lcp(seed, max_k=4)


def _check_scaled(lcp, base, method, variant):
    opts = {} if method == "auto" else dict(ncopt.method_info(method).variant(variant).options)
    sols = ncopt.solve(lcp, method=method, time_limit=60, **opts)
    proves = proves_complete(method, opts)
    check_result(sols, lcp, "scaled", proves=proves, must_complete=proves)
    if sols.complete:
        assert sols.count == ncopt.solve(base, method="enumerate").count


@pytest.mark.parametrize("method,variant", [pytest.param(m, v, id=_id(m, v))
                                            for m, v in VARIANTS])
@_SCALE
@given(seed=st.integers(0, 200), e=st.integers(-1074, 1022))
def test_uniform_power_of_two_scaling_keeps_the_answer(method, variant, seed, e):
    base = _integer_base(seed)
    lcp = scaled_lcp(base, np.full(base.k, e), np.zeros(base.k))
    assert np.array_equal(np.ldexp(base.M, e), lcp.M)  # the scaling is exact
    _check_scaled(lcp, base, method, variant)


@pytest.mark.parametrize("method,variant", [pytest.param(m, v, id=_id(m, v))
                                            for m, v in VARIANTS])
@_SCALE
@given(seed=st.integers(0, 200), data=st.data())
def test_row_and_column_power_of_two_scalings_keep_the_answer(method, variant, seed, data):
    base = _integer_base(seed)
    k = base.k
    shift = data.draw(st.sampled_from([-1070, -600, 0, 600, 1015]), label="shift")
    lo, hi = max(-1074 - shift, -500) // 2, min(1020 - shift, 500) // 2
    rows = np.array(data.draw(st.lists(st.integers(lo, hi), min_size=k, max_size=k)))
    cols = np.array(data.draw(st.lists(st.integers(lo, hi), min_size=k, max_size=k)))
    lcp = scaled_lcp(base, rows + shift, cols, q_exp=0)
    # exponents chosen so that every product is exact
    assert np.array_equal(np.ldexp(base.M, np.add.outer(rows + shift, cols)), lcp.M)
    _check_scaled(lcp, base, method, variant)


# -- fake backends that break one promise each: the contract catches every one ------------
def _enumerated(lcp, time_limit=None):
    from ncopt.solvers.enumerate_ import enumerate_

    return enumerate_(lcp, time_limit=time_limit)


def _replace(raw, **changes):
    import dataclasses

    return dataclasses.replace(raw, **changes)


def fake_wrong_solution(lcp, *, time_limit=None):
    """One entry of the first solution moved by 1/3: not a solution (here)."""
    from fractions import Fraction

    from ncopt.solvers import FoundSolution

    raw = _enumerated(lcp, time_limit)
    if not raw.solutions:
        return raw
    f = raw.solutions[0]
    z = tuple(f.exact_z)
    bad = (Fraction(z[0]) + Fraction(1, 3),) + z[1:]
    moved = FoundSolution(z=np.array([float(v) for v in bad]), exact_z=bad, index=f.index)
    return _replace(raw, solutions=(moved,) + tuple(raw.solutions[1:]))


def fake_drops_a_solution(lcp, *, time_limit=None):
    """complete=True, but the last of several solutions is left out."""
    raw = _enumerated(lcp, time_limit)
    if len(raw.solutions) < 2 or raw.continuum:
        return raw
    return _replace(raw, solutions=tuple(raw.solutions[:-1]))


def fake_honest(lcp, *, time_limit=None):
    """Exactly enumeration: registered as a method that cannot prove completeness, or as
    one that proves it but says it did not."""
    return _enumerated(lcp, time_limit)


def fake_never_complete(lcp, *, time_limit=None):
    return _replace(_enumerated(lcp, time_limit), complete=False)


def fake_false_continuum(lcp, *, time_limit=None):
    """Claims a continuum everywhere."""
    return _replace(_enumerated(lcp, time_limit), status=ncopt.Status.CONTINUUM)


def fake_twice(lcp, *, time_limit=None):
    """The first solution twice: once exact, once deferred (verified in floats, keyed by
    its pattern), which ncopt.solve cannot tell apart."""
    from fractions import Fraction

    from ncopt.solvers import FoundSolution
    from ncopt.solvers.results import Deferred

    raw = _enumerated(lcp, time_limit)
    if not raw.solutions:
        return raw
    f = raw.solutions[0]
    ez = tuple(Fraction(v) for v in f.exact_z)
    pattern = tuple(i for i, v in enumerate(ez) if v != 0)
    again = FoundSolution(z=np.array([float(v) for v in ez]),
                          exact_z=Deferred(lambda: ez), index=f.index, pattern=pattern)
    return _replace(raw, solutions=tuple(raw.solutions) + (again,))


_CALLS = []


def fake_overslept(lcp, *, time_limit=None):
    """Ignores a short time limit (from its second such call: the first loads a method)."""
    if time_limit is not None and time_limit < 1:
        _CALLS.append(time_limit)
        if len(_CALLS) > 1:
            time.sleep(time_limit + SLACK + 0.5)
    return _enumerated(lcp, time_limit)


FAKES = {  # name -> (function, proves_complete, the property it breaks)
    "exact": (fake_wrong_solution, True, "exact"),
    "drops": (fake_drops_a_solution, True, "complete"),
    "claims": (fake_honest, False, "complete"),
    "proves": (fake_never_complete, True, "proves"),
    "status": (fake_false_continuum, True, "status"),
    "distinct": (fake_twice, True, "distinct"),
    "time_limit": (fake_overslept, True, "time_limit"),
}


#: seconds past a time limit that a loaded machine may take to return
SLACK = 2.0


def _register(monkeypatch, name, fn, proves):
    method = f"fake-{name}"
    monkeypatch.setitem(SOLVERS, method, MethodInfo(
        name=method, module=__name__, function=fn.__name__, description=fn.__doc__ or "",
        finds="all", proves_complete=proves, exact=True))
    return method


def test_an_honest_fake_keeps_the_contract(monkeypatch):
    # the reference for the fakes: enumeration registered under another name passes
    method = _register(monkeypatch, "honest", fake_honest, True)
    report = check_method_contract(method, instances=contract_instances(("lcp",), seeds=1),
                                   slack=SLACK)
    assert report.method == method and report.checked[-1].startswith("lcp dense k = 22")


@pytest.mark.parametrize("fake", sorted(FAKES))
def test_the_contract_catches_each_broken_promise(monkeypatch, fake):
    fn, proves, prop = FAKES[fake]
    method = _register(monkeypatch, fake, fn, proves)
    with pytest.raises(ContractViolation) as exc:
        check_method_contract(method, instances=contract_instances(("lcp",), seeds=1),
                              slack=SLACK)
    assert exc.value.property == prop, str(exc.value)
    assert exc.value.instance and str(exc.value).startswith(exc.value.instance)
    assert isinstance(exc.value, AssertionError) and isinstance(exc.value, ncopt.NcoptError)


@pytest.mark.parametrize("kind", ["sliding", "sticking"])
def test_the_contract_checks_contact_problems_exactly(monkeypatch, kind):
    # a wrong (x, y) of (2.3) is caught on contact problems too, sticking ones included
    method = _register(monkeypatch, "exact", fake_wrong_solution, True)
    with pytest.raises(ContractViolation, match=f"^{kind} ") as exc:
        check_method_contract(method, instances=contract_instances((kind,), seeds=6),
                              check_time_limit=False)
    assert exc.value.property == "exact"


def test_the_contract_needs_no_test_framework():
    # an outside backend's own checks import it: no pytest, no hypothesis, no CasADi
    import subprocess
    import sys

    code = ("import sys, ncopt.testing; bad = [m for m in ('pytest', 'hypothesis', 'casadi') "
            "if m in sys.modules]; assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)
