"""as_dict() and summary() of classify's and adversarial_loads' results (issue 10.2).

The JSON convention of ncopt/_common/strict_json.py: strict JSON (no NaN/Infinity), null for none,
exact rationals as "p/q" strings in exact_* fields, 0-based indices beside contact
names.  Every exact string is parsed back and compared with the result's own exact
data, so a wrong index base, a lost name or a rounded rational fails.
"""

from __future__ import annotations

import itertools
import json
from fractions import Fraction

import numpy as np
from conftest import PROBLEMS

import ncopt

KLEIN = PROBLEMS / "painleve_klein.py"


def strict(d):
    """Round-trip through strict JSON (raises on NaN/Infinity or non-JSON types)."""
    return json.loads(json.dumps(d, allow_nan=False))


def fr(strings):
    return [Fraction(s) for s in strings]


def test_singularity_as_dict_case_d_klein_has_names_and_exact_values():
    prob = ncopt.load_scene(KLEIN).problem(mu1=1.8, mu2=1.9)
    s = ncopt.classify(prob)
    d = strict(s.as_dict())
    names = [prob.contact_names[j] for j in prob.pair_contacts]
    assert (d["kind"], d["case"], d["counts"], d["degree"]) == ("cusp", "d", [1, 3], 1)
    assert d["counts_exact"] is True and d["counts_lower"] == [1, 3] and d["count_upper"] == 3
    assert d["contacts"] == names
    # minors: 0-based index sets, the names beside them, exact strings equal to s.minors
    got = {tuple(m["index_set"]): Fraction(m["exact_minor"]) for m in d["minors"]}
    assert got == {a: Fraction(v) for a, v in s.minors.items()}
    assert all(m["contacts"] == [names[i] for i in m["index_set"]] for m in d["minors"])
    assert [fr(r) for r in d["exact_matrix"]] == [list(r) for r in s.matrix]
    for c, w in d["witnesses"].items():
        assert tuple(fr(w["exact_load"])) == s.witnesses[int(c)]
    assert len(d["sectors"]) == len(s.sectors)
    for sd, sec in zip(d["sectors"], s.sectors, strict=True):
        assert tuple(fr(sd["exact_load"])) == sec.load and sd["count"] == sec.count
        assert [tuple(c["index_set"]) for c in sd["cones"]] == list(sec.cones)
        assert all(c["contacts"] == [names[i] for i in c["index_set"]] for c in sd["cones"])
    # rays: unit floats in the direction of the exact integer vectors
    for n, v in d["exact_rays"].items():
        ints = np.array([int(x) for x in v], dtype=float)
        np.testing.assert_allclose(d["rays"][n], ints / np.linalg.norm(ints), rtol=1e-14)
    assert d["continuum_load"] is None and d["exact_continuum_load"] is None


def test_singularity_as_dict_beyond_the_float_range_gives_null_beside_the_exact_string():
    # a diagonal P-matrix with entries 1e300: its 2x2 minor is 1e600, not a float
    s = ncopt.classify(ncopt.LCP(np.diag([1e300, 1e300]), [0.0, 0.0]))
    d = strict(s.as_dict())
    m = {tuple(x["index_set"]): x for x in d["minors"]}
    assert m[(0, 1)]["minor"] is None
    assert Fraction(m[(0, 1)]["exact_minor"]) == Fraction(1e300) ** 2
    assert m[(0,)]["minor"] == 1e300 and d["contacts"] is None
    assert m[(0,)]["contacts"] is None


def test_singularity_as_dict_degenerate_continuum_load():
    s = ncopt.classify(ncopt.LCP([[0.0]], [0.0]))
    d = strict(s.as_dict())
    assert d["kind"] == "degenerate" and d["degree"] is None
    assert tuple(fr(d["exact_continuum_load"])) == s.continuum_load
    assert d["continuum_load"] == [float(v) for v in s.continuum_load]


def test_singularity_summary_says_counts():
    s = ncopt.classify(ncopt.LCP([[1.0, 2.0], [2.0, 1.0]], [0.0, 0.0]))
    assert s.summary() == "cusp; case b; solution counts {1, 3}; degree 1"
    assert {sec.summary().split(": ")[1] for sec in s.sectors} == {"1 solution", "3 solutions"}


def test_adversarial_loads_as_dict_double_fold():
    M = np.array([[-1.0, 0.5], [0.5, -1.0]])  # case f: counts (0, 2, 4)
    adv = ncopt.adversarial_loads(ncopt.LCP(M, [0.0, 0.0]))
    d = strict(adv.as_dict())
    assert d["counts"] == [0, 2, 4] and d["counts_exact"] is True and d["count_upper"] == 4
    assert d["contacts"] is None and d["family"] is None
    m, z = d["multiple"], d["no_solution"]
    assert m["count"] == 4 and m["continuum"] is False and len(m["solutions"]) == 4
    assert tuple(fr(m["exact_q"])) == adv.multiple.exact and m["optimal"] is True
    assert m["certificate"] is None and m["margin"] == adv.multiple.margin
    assert z["count"] == 0 and tuple(fr(z["exact_q"])) == adv.no_solution.exact
    cert = z["certificate"]
    assert cert["verified"] is True
    # one cone per 0-based support, each with an exact Farkas vector: y.q < 0
    supports = sorted(tuple(c["index_set"]) for c in cert["cones"])
    assert supports == sorted(a for r in range(3) for a in itertools.combinations(range(2), r))
    q = fr(cert["exact_load"])
    for c in cert["cones"]:
        y = fr(c["exact_y"])
        assert sum(a * b for a, b in zip(y, q, strict=True)) < 0
        assert c["facet"] is None or 0 <= c["facet"] < 2


def test_adversarial_loads_as_dict_with_a_family_names_loads_and_contacts():
    prob = ncopt.load_scene(KLEIN).problem(mu1=3.5, mu2=0.2)
    adv = ncopt.adversarial_loads(prob, vary=("Y", "M"))
    d = strict(adv.as_dict())
    names = [prob.contact_names[j] for j in prob.pair_contacts]
    assert d["contacts"] == names and d["family"]["names"] == ["Y", "M"]
    np.testing.assert_array_equal(d["family"]["D"], adv.family.D)
    assert set(d["multiple"]["loads"]) == {"Y", "M"}
    sol = d["multiple"]["solutions"][0]
    assert set(sol["z"]) == set(names)  # solution vectors labelled by contact
    for c in d["no_solution"]["certificate"]["cones"]:
        assert c["contacts"] == [names[i] for i in c["index_set"]]
        if c["facet"] is not None:
            assert c["facet_contact"] == names[c["facet"]]
    text = adv.summary()
    assert text.startswith("solution counts {0, 2}\nmost solutions: 2 solutions at the unit load")


def test_p_matrix_adversarial_summary_says_no_such_load():
    adv = ncopt.adversarial_loads(ncopt.LCP(np.eye(2) * 3 + 1, [0.0, 0.0]))
    d = strict(adv.as_dict())
    assert d["multiple"] is None and d["no_solution"] is None and d["counts"] == [1]
    assert "most solutions: no such load" in adv.summary()
