"""Results as data: ``Solutions.as_dict()`` / ``Solution.as_dict()`` are strict JSON,
``summary()`` reads as English, and the new fields (exact w, pattern, continuum,
out-of-range) say what they promise."""

from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.solvers.results import Deferred


def _strict(d) -> dict:
    """Round-trip through strict JSON (no NaN/Infinity); fails on anything else."""
    return json.loads(json.dumps(d, allow_nan=False))


def test_fold_as_dict_counts_exact_strings_and_patterns():
    # w = -z + 1: z = 0 (w = 1, pattern {}) and z = 1 (w = 0, pattern {0}).
    d = _strict(ncopt.solve(ncopt.LCP([[-1.0]], [1.0])).as_dict())
    assert d["count"] == 2 and isinstance(d["count"], int) and d["continuum"] is False
    assert d["status"] == "solved" and d["complete"] is True and d["message"] is None
    assert d["contacts"] is None and d["k"] == 1
    sols = sorted(d["solutions"], key=lambda s: s["z"])
    assert [s["exact_z"] for s in sols] == [["0"], ["1"]]
    assert [s["exact_w"] for s in sols] == [["1"], ["0"]]
    assert [s["pattern"] for s in sols] == [{"index_set": [], "contacts": None},
                                           {"index_set": [0], "contacts": None}]
    assert [s["index"] for s in sols] == [1, -1]  # det of the empty set 1, det(-1) < 0
    assert sols[0]["x"] is None and sols[0]["reactions"] is None  # null for none


def test_continuum_count_is_null_with_a_flag():
    d = _strict(ncopt.solve(ncopt.LCP([[0.0]], [0.0])).as_dict())
    assert d["count"] is None and d["continuum"] is True and d["status"] == "continuum"


def test_lemke_failure_carries_its_reason():
    sols = ncopt.solve(ncopt.LCP([[-1.0]], [-1.0]), method="lemke")
    d = _strict(sols.as_dict())
    assert d["status"] == "failed" and d["count"] == 0
    assert "secondary ray" in d["message"] and sols.message == d["message"]
    assert "secondary ray" in sols.summary() and "no solution found" in sols.summary()


def test_limit_reached_has_a_default_message():
    rng = np.random.default_rng(3)
    sols = ncopt.solve(ncopt.LCP(rng.standard_normal((12, 12)), rng.standard_normal(12)),
                       time_limit=0.0)
    assert sols.status is ncopt.Status.LIMIT_REACHED
    assert sols.message and "limit" in sols.message
    assert _strict(sols.as_dict())["message"] == sols.message


def test_contact_problem_dict_names_pairs_beside_indices():
    # The rod at mu = 1.5 > 4/3, theta = 1.1 (tan > 2 region), sliding: two solutions
    # (a fold), one with the floor reaction zero, one with it positive.
    rod = ncopt.load_scene(PROBLEMS / "painleve_rod.py")
    sols = ncopt.solve(rod.problem(mu=1.5, theta=1.1, thetadot=5))
    d = _strict(sols.as_dict())
    assert d["contacts"] == ["floor"] and d["count"] == 2
    patterns = sorted((s["pattern"]["index_set"], s["pattern"]["contacts"])
                      for s in d["solutions"])
    assert patterns == [([], []), ([0], ["floor"])]
    for s in d["solutions"]:
        assert set(s["reactions"]) == {"floor"} and set(s["accelerations"]) == {"x", "y",
                                                                                "angle"}
        # y (= z) of the only pair is the float rounding of its exact value
        assert float(Fraction(s["exact_z"][0])) == s["y"]["floor"] == s["z"]["floor"]


@pytest.mark.parametrize("n, text", [(1, "1 solution ("), (2, "2 solutions (")])
def test_summary_says_solution_or_solutions_never_a_float(n, text):
    lcp = ncopt.LCP([[2.0]], [-1.0]) if n == 1 else ncopt.LCP([[-1.0]], [1.0])
    s = ncopt.solve(lcp).summary()
    assert s.startswith(text) and "1.0 solution" not in s


def test_solution_summary_names_contacts_and_flags():
    sols = ncopt.solve(ncopt.LCP([[1.0, 0.0], [0.0, 1.0]], [0.0, 1.0]))  # z = 0, w = (0, 1)
    (s,) = sols
    text = s.summary()
    assert "z = (0, 0)" in text and "w = (0, 1)" in text and "degenerate" in text
    assert repr(s).startswith("<Solution: ")


def test_info_is_made_json_safe():
    # mpcc's info holds numpy arrays (raw points) and tuples: all become lists.
    sols = ncopt.solve(ncopt.LCP([[-1.0]], [1.0]), method="mpcc", starts=2)
    info = _strict(sols.as_dict())["info"]
    assert isinstance(info["raw_z"], list) and all(isinstance(v, list) for v in info["raw_z"])


def test_out_of_float_range_solution_is_exact_and_marked():
    # z = 1e200 / 1e-200 = 1e400 (exactly the quotient of the two floats) is beyond the
    # float range: reported exactly, the float field inf (null in JSON), no OverflowError.
    sols = ncopt.solve(ncopt.LCP([[1e-200]], [-1e200]))
    assert sols.count == 1 and sols.complete
    (s,) = sols
    assert s.exact == (Fraction(1e200) / Fraction(1e-200),)
    assert s.exact_w == (0,) and s.z[0] == math.inf and s.out_of_range
    assert math.isfinite(sols.residual) and sols.residual == 0.0
    d = _strict(sols.as_dict())["solutions"][0]
    assert d["z"] == [None] and d["out_of_range"] is True
    assert Fraction(d["exact_z"][0]) == Fraction(1e200) / Fraction(1e-200)


def test_underflowing_solution_is_marked():
    # z = 2^-1074 / 2^60 is below the smallest subnormal: the float rounds to 0.
    tiny = 2.0 ** -1074
    sols = ncopt.solve(ncopt.LCP([[2.0 ** 60]], [-tiny]))
    (s,) = sols
    assert s.exact == (Fraction(tiny) / 2 ** 60,) and s.z[0] == 0.0 and s.out_of_range


def test_deferred_values_are_computed_once_on_first_access():
    calls = []

    def compute():
        calls.append(1)
        return (Fraction(1, 3),)

    s = ncopt.Solution(z=np.array([1 / 3]), w=np.array([0.0]), exact=Deferred(compute))
    assert not calls  # nothing computed by construction or repr
    repr(s)
    assert not calls
    assert s.exact == (Fraction(1, 3),) and s.exact == (Fraction(1, 3),)
    assert calls == [1]
    with pytest.raises(AttributeError):
        s.exact = None  # still frozen


def test_deferred_calls_its_function_on_its_arguments_once_then_lets_them_go():
    # Deferred(fn, args) (Lemke's lean path: no closure per solve) computes fn(*args)
    # on first use only, keeps the value, and drops its hold on the arguments.
    import gc
    import pickle
    import weakref

    class Data:
        pass

    calls = []

    def compute(data, scale):
        calls.append(data)
        return (Fraction(scale, 3),)

    data = Data()
    alive = weakref.ref(data)
    d = Deferred(compute, (data, 2))
    del data
    assert alive() is not None and repr(d) == "Deferred(pending)" and not calls
    assert d.get() == (Fraction(2, 3),) and d.get() == (Fraction(2, 3),) and len(calls) == 1
    calls.clear()
    gc.collect()
    assert alive() is None and repr(d) == "Deferred(computed)"
    assert pickle.loads(pickle.dumps(Deferred(compute, (Data(), 1)))).get() == (Fraction(1, 3),)
    assert Deferred(lambda: 5).get() == 5  # no arguments


def test_physics_of_a_float_verified_solution_is_exact_on_first_read():
    # Lemke on a contact problem verifies its pattern in floats: the exact solution and
    # the exact physics are deferred (k = 40 took 0.13 s of exact physics per solve),
    # and on first read they equal the eager exact computation from the exact solution.
    from ncopt.solvers.results import LazyField
    from ncopt.studies.bench import multibody_problem

    prob = multibody_problem(k=12, seed=0)
    sol = ncopt.solve(prob, method="lemke")[0]
    assert LazyField.pending(sol, "physics") is not None  # one deferred record
    assert isinstance(sol.physics, ncopt.Physics)  # computed on this first read
    eager = prob.physical(sol.x, sol.y, exact=(sol.exact_w, sol.exact))
    for key in ("reactions", "accelerations", "gap_accelerations"):
        assert np.array_equal(getattr(sol, key), eager[key]), key
    assert sol.modes == eager["modes"]
    assert prob.residual(sol.reactions, sol.gap_accelerations, sol.accelerations,
                         sol.tangential_reactions) <= 1e-12


def test_results_with_deferred_values_pickle_with_the_values():
    # Results cross process boundaries in user code (multiprocessing pools, Dask):
    # deferred exact values are computed and pickled by value, and the problem's
    # read-only mappings (parameters, mechanics) pickle too.
    import pickle

    from ncopt.studies.bench import multibody_problem

    prob = multibody_problem(k=12, seed=1)
    for obj in (prob.lcp(), prob):
        sols = ncopt.solve(obj, method="lemke")
        back = pickle.loads(pickle.dumps(sols))
        assert back.count == sols.count and back.status is sols.status
        assert back[0].exact == sols[0].exact and back[0].exact_w == sols[0].exact_w
        assert np.array_equal(back[0].z, sols[0].z)
    assert np.array_equal(back[0].accelerations, sols[0].accelerations)
    assert back[0].modes == sols[0].modes
    assert back.problem.parameters == prob.parameters
    with pytest.raises(TypeError):
        back.problem.parameters["seed"] = 2  # still read-only


def test_every_result_of_a_scene_pickles():
    import pickle

    scene = ncopt.load_scene(PROBLEMS / "painleve_klein.py")
    prob = scene.problem(mu1=2.0, mu2=2.0)
    sols = ncopt.solve(prob)
    cert = ncopt.certify(prob)
    sing = ncopt.classify(prob)
    worst = ncopt.adversarial_loads(prob)
    for obj in (sols, cert, sing, worst):
        back = pickle.loads(pickle.dumps(obj))
        assert back.as_dict() == obj.as_dict(), type(obj).__name__
    back = pickle.loads(pickle.dumps(prob))
    assert back.parameters == prob.parameters and np.array_equal(back.lcp().M, prob.lcp().M)
    again = ncopt.solve(back)
    assert again.count == sols.count
    assert sorted(x.exact for x in again) == sorted(x.exact for x in sols)


def test_mapping_with_singular_a1_reports_exact_values_in_its_own_pairs():
    # A1 singular: solved in a pivoted basis, yet exact x, y are the mapping's.
    # x1 + y1 = 1 (x1 y1 = 0) and y2 = 2: (x, y) = ((1, 0), (0, 2)) or ((0, 0), (1, 2)).
    dm = ncopt.DefiningMapping([[1.0, 0.0], [0.0, 0.0]], -np.eye(2), [1.0, 2.0])
    sols = ncopt.solve(dm)
    got = sorted((s.exact, s.exact_w) for s in sols)
    assert got == [((0, 2), (1, 0)), ((1, 2), (0, 0))]
    for s in sols:
        assert s.pattern == tuple(i for i in range(2) if s.exact[i] != 0)


def test_solution_nests_its_physics_and_reads_it_through_properties():
    # A contact problem's solution carries one frozen Physics record; s.reactions etc.
    # read it (the public names of before), and a plain LCP's solution has none.
    import dataclasses

    prob = ncopt.load_scene(PROBLEMS / "rod_at_rest.py").problem(mu=0.3)
    (s,) = ncopt.solve(prob)
    assert isinstance(s.physics, ncopt.Physics)
    for key in ("reactions", "tangential_reactions", "gap_accelerations", "accelerations"):
        assert getattr(s, key) is getattr(s.physics, key), key
    assert s.modes == s.physics.modes == {"floor": "slip"}
    assert "physics" in {f.name for f in dataclasses.fields(ncopt.Solution)}
    assert "reactions" not in {f.name for f in dataclasses.fields(ncopt.Solution)}
    with pytest.raises(AttributeError):
        s.reactions = None  # a read-only property
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.physics.reactions = None
    (t,) = ncopt.solve(ncopt.LCP([[2.0]], [-1.0]))
    assert t.physics is None and t.reactions is None and t.modes is None


@pytest.mark.parametrize("cls", ["Solution", "Solutions", "Physics", "Piece", "Component",
                                 "MethodInfo"])
def test_results_are_keyword_only(cls):
    # built positionally, a result would silently swap fields when one is added
    import dataclasses

    typ = getattr(ncopt, cls)
    params = dataclasses.fields(typ)
    assert all(f.kw_only for f in params), cls
    with pytest.raises(TypeError):
        typ(*[None] * len(params))


@pytest.mark.parametrize("cls", ["Solution", "Solutions"])
def test_assembled_results_equal_constructed_ones_field_for_field(cls):
    # assembler() (the Lemke lean path's constructor) stores only the fields it is
    # given and leaves defaults the class holds to the class (issue 20): every field
    # must still read what __init__ stores, the result stays frozen, and pickling or
    # dataclasses.replace keep every field.
    import dataclasses
    import pickle

    from ncopt.solvers.results import assembler

    typ = getattr(ncopt, cls)
    given = {"z": np.array([1.0]), "w": np.array([0.0])} if cls == "Solution" else {
        "problem": "p", "lcp": "l", "method": "lemke", "status": ncopt.Status.SOLVED,
        "solutions": (), "complete": False, "degenerate": True, "time": 0.5}
    for extra in ({}, {"residual": 0.25, "pattern": (0,), "exact": (Fraction(1),)}
                  if cls == "Solution" else {"info": {"pivots": 1}}):
        names = {**given, **extra}
        built = assembler(typ, *names)(*names.values())
        for copy in (built, pickle.loads(pickle.dumps(built)),
                     dataclasses.replace(built, **{next(iter(given)): next(iter(given.values()))})):
            reference = typ(**names)
            for f in dataclasses.fields(typ):
                a, b = getattr(copy, f.name), getattr(reference, f.name)
                if isinstance(b, np.ndarray):
                    np.testing.assert_array_equal(a, b)
                else:
                    assert a == b and type(a) is type(b), f.name
            with pytest.raises(dataclasses.FrozenInstanceError):
                copy.degenerate = True
    make = assembler(typ, *given)
    if cls == "Solutions":  # a default factory is called per result
        assert make(*given.values()).info == {}
        assert make(*given.values()).info is not make(*given.values()).info
    with pytest.raises(TypeError, match="missing"):
        assembler(typ, *list(given)[1:])


def test_one_call_assembler_builds_a_list_of_one_lazy_solution_like_the_constructors():
    # assembler(Solutions, ..., one=("solutions", Solution, ...)) (the Lemke lean path)
    # builds the list and its one solution in one call, the solution's exact values
    # from a LAZY_RECORD (fn, *args) computed on first read: field for field what the
    # constructors store with the values given eagerly.
    import dataclasses
    import pickle

    from ncopt.solvers.results import LAZY_RECORD, LazyField, assembler

    calls = []

    def record(a, b):
        calls.append((a, b))
        return (Fraction(a, 3), Fraction(b)), (Fraction(0), Fraction(1)), -1

    make = assembler(ncopt.Solutions, "problem", "lcp", "method", "status", "complete",
                     "degenerate", "time", "info",
                     one=("solutions", ncopt.Solution, "z", "w", LAZY_RECORD, "pattern",
                          "residual"))
    z, w = np.array([1 / 3, 2.0]), np.array([0.0, 1.0])
    lcp = ncopt.LCP(np.eye(2), np.ones(2))  # (as_dict reads the problem's k)
    outer = (lcp, lcp, "lemke", ncopt.Status.SOLVED, False, True, 0.5, {"pivots": 3})
    built = make(*outer, z, w, (record, 1, 2), (0, 1), 0.25)
    sol = ncopt.Solution(z=z, w=w, exact=(Fraction(1, 3), Fraction(2)),
                         exact_w=(Fraction(0), Fraction(1)), index=-1, pattern=(0, 1),
                         residual=0.25)
    reference = ncopt.Solutions(problem=lcp, lcp=lcp, method="lemke",
                                status=ncopt.Status.SOLVED, solutions=(sol,), complete=False,
                                degenerate=True, time=0.5, info={"pivots": 3})
    assert not calls and LazyField.pending(built[0], "exact") is not None
    for a, b in ((built, reference), (built[0], sol)):
        for f in dataclasses.fields(type(b)):
            x, y = getattr(a, f.name), getattr(b, f.name)
            if isinstance(y, np.ndarray):
                np.testing.assert_array_equal(x, y)
            elif f.name != "solutions":
                assert x == y and type(x) is type(y), f.name
    assert built.problem is lcp and built.lcp is lcp
    assert calls == [(1, 2)]  # one computation for exact, exact_w and index
    assert built.as_dict() == reference.as_dict() and repr(built) == repr(reference)
    back = pickle.loads(pickle.dumps(make(*outer, z, w, (record, 1, 2), (0, 1), 0.25)))
    assert back.as_dict() == reference.as_dict() and LAZY_RECORD not in back[0].__dict__
    with pytest.raises(dataclasses.FrozenInstanceError):
        built[0].exact = None
    with pytest.raises(TypeError, match="missing"):
        assembler(ncopt.Solutions, "problem", "lcp", "method", "status", "complete",
                  "degenerate", "time", one=("solutions", ncopt.Solution, "z"))  # no w
