"""One contract for every registered method (cvxpy's solver_test_helpers idea).

Every method listed in ``ncopt.solvers.SOLVERS`` is run on the shared seeded families of
``conftest.py`` and on the stress families (the whole float range, power-of-two row and
column scalings, one ulp from singular, mixed magnitudes) and checked against the exact
brute force by :func:`conftest.check_method_contract`: every reported solution is an
exact solution; ``complete=True`` means the list is the true one; otherwise a subset.
A method's capability record (``MethodInfo``) says what it may claim.

The invariance tests add: on data scaled by powers of two (exactly), a complete
answer has the same count as on the unscaled data.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    check_method_contract,
    ill_conditioned_lcp,
    mixed_magnitude_lcp,
    one_ulp_from_singular,
    random_float_lcp,
    random_integer_lcp,
    scaled_lcp,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ncopt

METHODS = tuple(ncopt.available_methods())
#: (method, options) run by the contract: every registered method, the MILP's second
#: engine (plain HiGHS MIP, which never claims completeness) and ``method="auto"`` (the
#: default of solve: it chooses a complete method)
VARIANTS = tuple((m, {}) for m in METHODS) + (("milp", {"engine": "highs"}), ("auto", {}))
#: the NLP method is slow per problem (IPOPT multistart): fewer cases
FEW = {"mpcc"}


def _must_complete(method, options):
    if method == "auto":
        return True
    return ncopt.method_info(method).proves_complete and options.get("engine") != "highs"


def _name(method, options):
    return method + "".join(f"-{v}" for v in options.values())


#: auto runs a registered method (enumerate at these sizes): a third of the seeds
THIRD = {"auto"}


def _cases(family, n):
    def seeds(m):
        return max(2, n // 6) if m in FEW else max(2, n // 3) if m in THIRD else n
    return [pytest.param(m, o, s, id=f"{_name(m, o)}-{s}") for m, o in VARIANTS
            for s in range(seeds(m))]


def _variants():
    return [pytest.param(m, o, id=_name(m, o)) for m, o in VARIANTS]


def _check(lcp, method, options):
    return check_method_contract(lcp, method, must_complete=_must_complete(method, options),
                                 time_limit=60, **options)


#: family -> (generator, number of seeds).  Small integers make zero minors, ties,
#: degenerate solutions and continua; condition numbers up to 1e12 send doubtful float
#: decisions to exact arithmetic; one ulp from a singular minor; magnitudes 1e+-150 mixed.
FAMILIES = {
    "integer": (random_integer_lcp, 60),
    "float": (random_float_lcp, 20),
    "ill_conditioned": (ill_conditioned_lcp, 10),
    "one_ulp_from_singular": (one_ulp_from_singular, 12),
    "mixed_magnitudes": (mixed_magnitude_lcp, 8),
}


@pytest.mark.parametrize("method,options,family,seed", [
    pytest.param(*p.values[:2], family, p.values[2], id=f"{family}-{p.id}")
    for family, (_, n) in FAMILIES.items() for p in _cases(family, n)])
def test_contract_on_the_seeded_families(method, options, family, seed):
    _check(FAMILIES[family][0](seed), method, options)


# -- the whole float range: exact power-of-two scalings keep the answer -------------------
_SCALE = settings(max_examples=15, deadline=None, derandomize=True,
                  suppress_health_check=[HealthCheck.too_slow])


def _integer_base(seed):
    # entries in [-2, 2]: times 2^e they stay exact for e in [-1074, 1022]
    return random_integer_lcp(seed, max_k=4)


@pytest.mark.parametrize("method,options", _variants())
@_SCALE
@given(seed=st.integers(0, 200), e=st.integers(-1074, 1022))
def test_uniform_power_of_two_scaling_keeps_the_answer(method, options, seed, e):
    base = _integer_base(seed)
    k = base.k
    lcp = scaled_lcp(base, np.full(k, e), np.zeros(k))
    assert np.array_equal(np.ldexp(base.M, e), lcp.M)  # the scaling is exact
    ref = ncopt.solve(base, method="enumerate")
    sols = _check(lcp, method, options)
    if sols.complete:
        assert sols.count == ref.count


@pytest.mark.parametrize("method,options", _variants())
@_SCALE
@given(seed=st.integers(0, 200), data=st.data())
def test_row_and_column_power_of_two_scalings_keep_the_answer(method, options, seed, data):
    base = _integer_base(seed)
    k = base.k
    shift = data.draw(st.sampled_from([-1070, -600, 0, 600, 1015]), label="shift")
    lo, hi = max(-1074 - shift, -500) // 2, min(1020 - shift, 500) // 2
    rows = np.array(data.draw(st.lists(st.integers(lo, hi), min_size=k, max_size=k)))
    cols = np.array(data.draw(st.lists(st.integers(lo, hi), min_size=k, max_size=k)))
    lcp = scaled_lcp(base, rows + shift, cols, q_exp=0)
    ok = np.array_equal(np.ldexp(base.M, np.add.outer(rows + shift, cols)), lcp.M)
    assert ok  # exponents chosen so that every product is exact
    ref = ncopt.solve(base, method="enumerate")
    sols = _check(lcp, method, options)
    if sols.complete:
        assert sols.count == ref.count


# -- the reproducers of issue 9 (each was a wrong complete=True or a non-solution) ---------
REPRODUCERS = {
    "near_singular_minor": ([[-1.999999999999999, 3.0], [4.0, -5.999999999999999]], [-1.0, 0.0]),
    "solutions_as_large_as_the_data": ([[-3.0, 2.0], [1.0, -1.0]], [1e15, 1.0]),
    "near_float_max": ([[2 * 4.25e307, -3 * 4.25e307], [-4.25e307, -3 * 4.25e307]],
                       [2 * 4.25e307, 3 * 4.25e307]),
    "lemke_overflow": ([[-1e307, -2e307], [0.0, -1e307]], [-1e307, -1e307]),
    "entries_near_1e300": ([[1e300, -2e300], [-3e300, 1e300]], [-1e300, 2e300]),
    "subnormal": ([[5e-324, -1.5e-323], [-1e-323, 5e-324]], [-5e-324, 1e-323]),
}


@pytest.mark.parametrize("method,options", _variants())
@pytest.mark.parametrize("name", sorted(REPRODUCERS))
def test_issue_9_reproducers(method, options, name):
    M, q = REPRODUCERS[name]
    _check(ncopt.LCP(M, q), method, options)
