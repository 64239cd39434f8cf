"""Rigorous evaluation of CasADi graphs: exact where rational, balls elsewhere.

ncopt.mechanics.rigorous (the interpreter), ncopt.lcp.balls (the numbers, linear algebra).

References are independent of flint: rational operations against Python's Fraction
(and math.fmod / math.remainder / math.floor, which are exact on floats), transcendental
ones against mpmath at 400 bits; a ball "contains" a reference when the distance from
its midpoint is within its radius.  The scenes of problems/ are checked against the
float path (Scene.problem) and, where their graph is rational, against an exact
Gauss-Jordan reduction written here with Fractions.
"""

from __future__ import annotations

import math
from fractions import Fraction

import casadi as ca
import mpmath
import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.errors import EvaluationError, ProblemError, UndecidedError
from ncopt.lcp import balls as RL
from ncopt.lcp.balls import exact_of_ball
from ncopt.mechanics import rigorous as R
from ncopt.mechanics import rigorous_reduction as RR
from ncopt.mechanics.rigorous_ops import operations

flint = pytest.importorskip("flint")
mp = mpmath.mp
mp.prec = 400


def _fn(build, n=1):
    xs = [ca.SX.sym(f"x{i}") for i in range(n)]
    return ca.Function("f", xs, [build(*xs)])


def _one(build, *args, **kw):
    """The single output of a graph of len(args) scalar inputs, at those inputs."""
    return R.evaluate(_fn(build, len(args)), list(args), **kw).values[0][0, 0]


def _frac(x) -> Fraction:
    assert R.is_exact(x), f"{x} is a ball, not exact"
    return Fraction(int(x.p), int(x.q))


def _mp(x):
    """An exact value or a ball's midpoint as an mpf (exact at 400 bits for dyadics)."""
    q = x if R.is_exact(x) else exact_of_ball(x.mid())
    return mp.mpf(int(q.p)) / int(q.q)


def _contains(ball, ref) -> bool:
    rad = _mp(exact_of_ball(ball.rad()))
    return abs(_mp(ball) - ref) <= rad + mp.mpf(2) ** -350 * (1 + abs(ref))


# Hidden zero: CasADi simplifies sin(x)**2 + cos(x)**2 to 1, but not with two inputs that
# are equal; on balls the sum is a ball around 1, so z is a ball around 0.
def _hidden_zero(x, y):
    return ca.sin(x) ** 2 + ca.cos(y) ** 2 - 1


# -- every operation against a reference ----------------------------------------------------
RATIONAL = {  # name: (builder, [argument tuples], exact reference on Fractions or floats)
    "add": (lambda a, b: a + b, [(0.1, 0.2), (1e300, -3.5)], lambda a, b: a + b),
    "sub": (lambda a, b: a - b, [(0.1, 0.3), (5e-324, 1.0)], lambda a, b: a - b),
    "mul": (lambda a, b: a * b, [(0.1, 3.0), (1e300, 1e300)], lambda a, b: a * b),
    "div": (lambda a, b: a / b, [(1.0, 3.0), (0.1, -7.0)], lambda a, b: a / b),
    "neg": (lambda a: -a, [(0.1,)], lambda a: -a),
    "sq": (lambda a: a ** 2, [(0.1,), (1e200,)], lambda a: a * a),
    "twice": (lambda a: 2 * a, [(0.1,), (1.7e308,)], lambda a: 2 * a),
    "inv": (lambda a: 1 / a, [(3.0,), (-0.1,)], lambda a: 1 / a),
    "pow": (lambda a, b: a ** b, [(0.1, 3.0), (3.0, -2.0), (-2.0, 5.0), (7.0, 0.0)],
            lambda a, b: a ** int(b)),
    "constpow": (lambda a: a ** 2.5, [(0.25,), (4.0,)], lambda a: {Fraction(1, 4): Fraction(1, 32),
                                                                   4: 32}[a]),
    "sqrt": (ca.sqrt, [(2.25,), (0.0,), (2.0 ** -1074 * 4,)],
             lambda a: {Fraction(9, 4): Fraction(3, 2), 0: 0,
                        Fraction(1, 2 ** 1072): Fraction(1, 2 ** 536)}[a]),
    "hypot": (ca.hypot, [(3.0, 4.0), (0.6, 0.8)],
              lambda a, b: {(3, 4): 5}.get((a, b), "ball")),
    "fabs": (ca.fabs, [(-0.1,), (2.5,), (0.0,)], abs),
    "sign": (ca.sign, [(-0.1,), (2.5,), (0.0,)], lambda a: (a > 0) - (a < 0)),
    "copysign": (ca.copysign, [(0.1, -2.0), (-0.1, 3.0), (-0.1, 0.0)],
                 lambda a, b: math.copysign(float(a), float(b))),
    "fmin": (ca.fmin, [(0.1, 0.2), (-1.0, -3.0)], min),
    "fmax": (ca.fmax, [(0.1, 0.2), (-1.0, -3.0)], max),
    "floor": (ca.floor, [(2.5,), (-2.5,), (3.0,)], lambda a: math.floor(a)),
    "ceil": (ca.ceil, [(2.5,), (-2.5,), (3.0,)], lambda a: math.ceil(a)),
    "fmod": (ca.fmod, [(7.5, 2.0), (-7.5, 2.0), (1e300, 0.1)],
             lambda a, b: math.fmod(float(a), float(b))),
    "remainder": (ca.remainder, [(7.5, 2.0), (5.0, 2.0), (1e300, 0.1)],
                  lambda a, b: math.remainder(float(a), float(b))),
    "lt": (lambda a, b: a < b, [(0.1, 0.2), (0.2, 0.1), (0.1, 0.1)], lambda a, b: int(a < b)),
    "le": (lambda a, b: a <= b, [(0.1, 0.2), (0.2, 0.1), (0.1, 0.1)], lambda a, b: int(a <= b)),
    "eq": (lambda a, b: a == b, [(0.1, 0.2), (0.1, 0.1)], lambda a, b: int(a == b)),
    "ne": (lambda a, b: a != b, [(0.1, 0.2), (0.1, 0.1)], lambda a, b: int(a != b)),
    "not": (ca.logic_not, [(0.0,), (0.5,)], lambda a: int(a == 0)),
    "and": (ca.logic_and, [(0.0, 1.0), (2.0, 1.0)], lambda a, b: int(a != 0 and b != 0)),
    "or": (ca.logic_or, [(0.0, 0.0), (0.0, 1.0)], lambda a, b: int(a != 0 or b != 0)),
    "if_else_zero": (lambda c, a: ca.if_else(c, a, 0), [(1.0, 0.1), (0.0, 0.1)],
                     lambda c, a: a if c != 0 else 0),
}

TRANSCENDENTAL = {  # name: (builder, arguments, mpmath reference)
    "exp": (ca.exp, (0.7,), mp.exp), "expm1": (ca.expm1, (1e-10,), mp.expm1),
    "log": (ca.log, (2.5,), mp.log), "log1p": (ca.log1p, (1e-12,), mp.log1p),
    "sin": (ca.sin, (1e300,), mp.sin), "cos": (ca.cos, (0.3,), mp.cos),
    "tan": (ca.tan, (1.2,), mp.tan), "asin": (ca.asin, (0.3,), mp.asin),
    "acos": (ca.acos, (-0.7,), mp.acos), "atan": (ca.atan, (3.0,), mp.atan),
    "atan2": (ca.atan2, (-0.5, -2.0), mp.atan2), "sinh": (ca.sinh, (0.9,), mp.sinh),
    "cosh": (ca.cosh, (0.9,), mp.cosh), "tanh": (ca.tanh, (0.9,), mp.tanh),
    "asinh": (ca.asinh, (2.0,), mp.asinh), "acosh": (ca.acosh, (1.5,), mp.acosh),
    "atanh": (ca.atanh, (0.25,), mp.atanh), "erf": (ca.erf, (0.5,), mp.erf),
    "erfinv": (ca.erfinv, (0.5,), mp.erfinv), "sqrt": (ca.sqrt, (2.0,), mp.sqrt),
    "hypot": (ca.hypot, (1.0, 2.0), mp.hypot), "pow": (lambda a, b: a ** b, (2.0, 0.3), mp.power),
    "constpow": (lambda a: a ** 2.5, (1.7,), lambda a: a ** mp.mpf(2.5)),
}


def test_every_supported_operation_is_tested_here():
    names = {name for name, _ in operations().values()}
    assert names == set(RATIONAL) | set(TRANSCENDENTAL)


@pytest.mark.parametrize("name", sorted(RATIONAL))
def test_rational_operation_is_exact(name):
    """Exact floats in, the exact rational (or float-exact fmod/remainder/floor) out."""
    build, cases, ref = RATIONAL[name]
    for args in cases:
        got = _one(build, *args)
        want = ref(*(Fraction(a) for a in args))
        if want == "ball":
            assert not R.is_exact(got)
            continue
        assert _frac(got) == Fraction(want), (name, args, got, want)


@pytest.mark.parametrize("name", sorted(TRANSCENDENTAL))
def test_transcendental_operation_encloses_mpmath_at_400_bits(name):
    build, args, ref = TRANSCENDENTAL[name]
    ev = R.evaluate(_fn(build, len(args)), list(args))
    got = ev.values[0][0, 0]
    assert not R.is_exact(got) and ev.precisions == (64,)
    assert _contains(got, ref(*(mp.mpf(a) for a in args)))
    assert got.rel_accuracy_bits() >= 53  # tight, not a vacuous enclosure


def test_mixed_exact_and_ball_operands_give_a_ball_that_encloses():
    # 0.1 * sin(0.5) + 1/3 with a Fraction input: ball; reference in mpmath
    got = _one(lambda a, b, c: a * ca.sin(b) + c, 0.1, 0.5, Fraction(1, 3))
    assert not R.is_exact(got)
    assert _contains(got, mp.mpf(0.1) * mp.sin(mp.mpf(0.5)) + mp.mpf(1) / 3)


def test_ball_inputs_are_enclosures_of_parameters():
    x = flint.arb(2).sqrt()  # an enclosure of sqrt(2)
    got = _one(lambda a: a * a - 2, x)
    assert got.contains(0) and not R.is_exact(got)


# -- exactness is kept ----------------------------------------------------------------------
def test_exact_values_of_transcendental_functions_come_back_exact():
    """cos(0) = exp(0) = 1, sin(0) = log(1) = atan2(0, 1) = acos(1) = 0, sqrt(4) = 2: the
    ball Arb returns has radius 0, so the value is the fmpq of its midpoint."""
    cases = [(ca.cos, 0.0, 1), (ca.exp, 0.0, 1), (ca.sin, 0.0, 0), (ca.log, 1.0, 0),
             (ca.acos, 1.0, 0), (ca.sqrt, 4.0, 2), (lambda a: ca.atan2(a, 1), 0.0, 0)]
    for build, x, want in cases:
        assert _frac(_one(build, x)) == want


def test_unit_normal_normalised_by_its_norm_stays_exact():
    """n / |n| for n = (0, 1), and for (3/5, 4/5) given as Fractions: |n| = sqrt(1) = 1."""
    n = ca.SX.sym("n", 2)
    f = ca.Function("unit", [n], [n / ca.norm_2(n)])
    for value in ([0.0, 1.0], [Fraction(3, 5), Fraction(4, 5)]):
        out = R.evaluate(f, [value]).values[0]
        assert [_frac(v) for v in out.flat] == [Fraction(v) for v in value]
    # the float normal (0.6, 0.8) is not a unit vector exactly: its norm is a ball
    assert not R.all_exact(R.evaluate(f, [[0.6, 0.8]]).values)


def test_rational_graph_of_floats_is_exact_where_casadi_rounds():
    """(x + y) - z at x = z = 1e16, y = 1: exactly 1; CasADi's doubles give 0."""
    f = _fn(lambda x, y, z: (x + y) - z, 3)
    assert float(f(1e16, 1.0, 1e16)) == 0.0
    assert _frac(R.evaluate(f, [1e16, 1.0, 1e16]).values[0][0, 0]) == 1


# -- float range edges, one ulp ---------------------------------------------------------------
def test_subnormal_and_huge_inputs_are_exact():
    """x / 2 at the least subnormal is 2**-1075 (CasADi: 0); 1e300 * 1e300 is the exact
    product of the two binary values (CasADi: inf); sin(1e300) encloses mpmath's."""
    tiny = 5e-324
    assert _frac(_one(lambda a: a / 2, tiny)) == Fraction(1, 2 ** 1075)
    assert _frac(_one(lambda a, b: a * b, 1e300, 1e300)) == Fraction(1e300) ** 2
    assert _contains(_one(ca.sin, 1e300), mp.sin(mp.mpf(1e300)))
    assert _frac(_one(lambda a: a * a, tiny)) == Fraction(1, 2 ** 2148)


@pytest.mark.parametrize("k", [-1000, -1, 1, 1000])
def test_power_of_two_rescaling_is_exact(k):
    """g(x, y, z) = x * y / z + x is homogeneous of degree 1: g(2^k u) = 2^k g(u), exactly,
    even where 2^k u times 2^k u leaves the float range."""
    f = _fn(lambda x, y, z: x * y / z + x, 3)
    u = (0.3, 1.7, -0.9)
    s = Fraction(2) ** k
    scaled = [float(Fraction(a) * s) for a in u]
    assert [Fraction(a) for a in scaled] == [Fraction(a) * s for a in u]
    base = _frac(R.evaluate(f, list(u)).values[0][0, 0])
    assert _frac(R.evaluate(f, scaled).values[0][0, 0]) == s * base


def test_huge_integer_power_is_a_ball_or_an_error_never_a_hang():
    """3**(2**40) would have 1.7e12 bits exactly: it is a ball; 2**1e300 is beyond Arb's
    exponents: an EvaluationError, never an infinite ball passed on."""
    got = _one(lambda a, b: a ** b, 3.0, 2.0 ** 40)
    assert not R.is_exact(got) and got.rel_accuracy_bits() >= 53
    assert _contains(got.log(), mp.mpf(2) ** 40 * mp.log(3))
    with pytest.raises(EvaluationError, match="exponent range"):
        _one(lambda a, b: a ** b, 2.0, 1e300)


def test_inputs_one_ulp_apart_give_distinct_exact_results():
    """x**2 - 2 at x1 = fl(sqrt 2) = 1.41421356237309514547... (above sqrt 2) and at the float
    before it, x0 = 1.41421356237309492343... (below): both exact, each Fraction(x)**2 - 2,
    of opposite signs, x0^2 < 2 < x1^2."""
    x1 = math.sqrt(2.0)
    x0 = math.nextafter(x1, 0.0)
    f = _fn(lambda a: a * a - 2)
    v0, v1 = (_frac(R.evaluate(f, [x]).values[0][0, 0]) for x in (x0, x1))
    assert v0 == Fraction(x0) ** 2 - 2 and v1 == Fraction(x1) ** 2 - 2
    assert v0 < 0 < v1


# -- decisions, undecided signs, precision ------------------------------------------------------
def test_hidden_zero_ball_shrinks_with_precision_and_stays_around_zero():
    f = _fn(_hidden_zero, 2)
    assert not ca.Function.is_a(f, "MXFunction") and f.n_instructions() > 3
    radii = []
    for p in (64, 128, 256, 512):
        (out,) = R.interpret(f, [0.7, 0.7], prec=p)
        z = out[0, 0]
        assert z.contains(0) and not R.is_exact(z)
        radii.append(exact_of_ball(z.rad()))
    for a, b in zip(radii, radii[1:], strict=False):
        assert b < a * flint.fmpq(1, 2 ** 50)  # each doubling buys about p more bits


UNDECIDED = {  # operations that must decide a sign at a hidden zero z (or 1 + z, 0.5 + z)
    "sign": lambda z: ca.sign(z), "lt": lambda z: z < 0, "le": lambda z: z <= 0,
    "eq": lambda z: z == 0, "ne": lambda z: z != 0, "not": lambda z: ca.logic_not(z),
    "and": lambda z: ca.logic_and(z, 1), "or": lambda z: ca.logic_or(z, 0),
    "if_else_zero": lambda z: ca.if_else(z, 2, 0), "floor": lambda z: ca.floor(z),
    "ceil": lambda z: ca.ceil(z), "fmod": lambda z: ca.fmod(1 + z, 1),
    "remainder": lambda z: ca.remainder(0.5 + z, 1), "copysign": lambda z: ca.copysign(1, z),
    "div": lambda z: 3 / (2 * z), "inv": lambda z: 1 / z, "sqrt": lambda z: ca.sqrt(z),
    "log": lambda z: ca.log(z), "atan2": lambda z: ca.atan2(z, -1),
    "pow": lambda z: z ** 0.3, "acos": lambda z: ca.acos(1 + z),
}


@pytest.mark.parametrize("op", sorted(UNDECIDED))
def test_undecided_sign_is_reported_at_every_precision(op):
    f = _fn(lambda x, y: UNDECIDED[op](_hidden_zero(x, y)), 2)
    with pytest.raises(UndecidedError) as info:
        R.evaluate(f, [0.7, 0.7], max_prec=256)
    assert info.value.precision == 256 and "64 to 256" in str(info.value)
    assert info.value.operation in (op, "constpow")


def test_undecided_error_pickles_with_its_operands_as_text():
    """Worker processes send errors back: flint's numbers do not pickle, their text does."""
    import pickle

    with pytest.raises(UndecidedError) as info:
        R.evaluate(_fn(lambda x, y: ca.sign(_hidden_zero(x, y)), 2), [0.7, 0.7], max_prec=128)
    back = pickle.loads(pickle.dumps(info.value))
    assert type(back) is UndecidedError and str(back) == str(info.value)
    assert back.operation == "sign" and back.precision == 128
    assert back.values == tuple(str(v) for v in info.value.values)


def test_continuous_operations_enclose_instead_of_deciding():
    """|z|, min(z, 0), max(z, 0) at a hidden zero z: balls containing 0, no error."""
    for build in (ca.fabs, lambda z: ca.fmin(z, 0), lambda z: ca.fmax(z, 0)):
        got = _one(lambda x, y, b=build: b(_hidden_zero(x, y)), 0.7, 0.7)
        assert not R.is_exact(got) and got.contains(0)


def test_precision_is_raised_until_the_sign_is_decided():
    """sqrt(2) sqrt(3) - sqrt(6) + 2**-200 > 0: its balls exclude 0 only from 256 bits on."""
    f = _fn(lambda a, b, c, e: ca.sign(ca.sqrt(a) * ca.sqrt(b) - ca.sqrt(c) + e), 4)
    ev = R.evaluate(f, [2.0, 3.0, 6.0, 2.0 ** -200])
    assert _frac(ev.values[0][0, 0]) == 1 and ev.precisions == (64, 128, 256)


def test_stable_zero_stops_the_precision_or_goes_to_the_maximum():
    f = _fn(_hidden_zero, 2)
    ev = R.evaluate(f, [0.7, 0.7])
    assert ev.precisions == (64, 128, 256) and ev.unresolved[0][0, 0]
    ev = R.evaluate(f, [0.7, 0.7], stable_zeros=False, max_prec=512)
    assert ev.precisions == (64, 128, 256, 512) and ev.unresolved[0][0, 0]


def test_relative_accuracy_asked_is_reached():
    ev = R.evaluate(_fn(ca.exp), [1.0], accuracy=200)
    assert ev.values[0][0, 0].rel_accuracy_bits() >= 200 and ev.precision == 256


def test_division_by_exact_zero_is_an_error_not_undecided_and_never_inf():
    for build, args in [(lambda a: 1 / a, (0.0,)), (lambda a, b: a / b, (1.0, 0.0)),
                        (lambda a: a ** -1.0, (0.0,)), (ca.sqrt, (-1.0,)), (ca.log, (0.0,)),
                        (ca.log, (-1.0,)), (ca.log1p, (-1.0,)), (ca.asin, (1.5,)),
                        (ca.acos, (-2.0,)), (ca.acosh, (0.5,)), (ca.atanh, (1.0,)),
                        (ca.erfinv, (1.0,)), (ca.atan2, (0.0, 0.0)),
                        (lambda a, b: a ** b, (-8.0, 1 / 3)), (ca.fmod, (1.0, 0.0)),
                        (ca.remainder, (1.0, 0.0))]:
        with pytest.raises(EvaluationError) as info:
            R.evaluate(_fn(build, len(args)), list(args))
        assert not isinstance(info.value, UndecidedError), (build, args)
        assert "undefined" in str(info.value)


def test_failure_in_a_branch_not_taken_is_discarded():
    """CasADi evaluates both branches of if_else; so does the interpreter, and the branch
    not taken may be undefined (1/x at x = 0, sqrt(x) at x = -1), as in doubles."""
    f = _fn(lambda x: ca.if_else(x > 0, 1 / x, 0) + ca.if_else(x >= 0, 0, ca.sqrt(-x)))
    assert float(f(0.0)) == 0.0
    assert _frac(R.evaluate(f, [0.0]).values[0][0, 0]) == 0
    assert _frac(R.evaluate(f, [-4.0]).values[0][0, 0]) == 2
    assert _frac(R.evaluate(f, [0.5]).values[0][0, 0]) == 2


def test_nan_constant_reaching_an_output_is_an_error():
    x = ca.SX.sym("x")
    with pytest.raises(EvaluationError, match="not a real number"):
        R.evaluate(ca.Function("f", [x], [x + float("nan")]), [1.0])


def test_unsupported_operation_is_named():
    x = ca.SX.sym("x")
    g = ca.Function("g", [x], [x ** 2], {"never_inline": True})
    f = ca.Function("f", [x], [g(x) + 1])
    with pytest.raises(EvaluationError, match="OP_CALL"):
        R.evaluate(f, [1.0])


def test_mx_function_is_expanded():
    X = ca.MX.sym("X", 2)
    f = ca.Function("f", [X], [X[0] * X[1] + 0.5])
    assert _frac(R.evaluate(f, [[0.25, 4.0]]).values[0][0, 0]) == Fraction(3, 2)


def test_bad_inputs_are_problem_errors_naming_the_input():
    f = _fn(lambda a, b: a + b, 2)
    for inputs, match in [([1.0], "2 inputs"), ([1.0, float("nan")], "finite"),
                          ([1.0, "x"], "real number"), ([1.0, [1.0, 2.0]], "shape")]:
        with pytest.raises(ProblemError, match=match):
            R.evaluate(f, inputs)


def test_matrix_inputs_and_sparse_outputs_are_placed_densely():
    """A 2 x 2 input as a nested list, flat in column-major order or a DM; a diagonal
    (sparse) output comes back dense with exact zeros."""
    A = ca.SX.sym("A", 2, 2)
    f = ca.Function("f", [A], [ca.diag(ca.diag(A)) * 3, A.T])
    assert f.sparsity_out(0).nnz() == 2
    for value in ([[1.0, 2.0], [3.0, 4.0]], [1.0, 3.0, 2.0, 4.0],
                  ca.DM([[1.0, 2.0], [3.0, 4.0]])):
        diag3, At = R.evaluate(f, [value]).values
        assert [[_frac(v) for v in row] for row in diag3] == [[3, 0], [0, 12]]
        assert [[_frac(v) for v in row] for row in At] == [[1, 3], [2, 4]]


def test_midpoints_and_radii_enclose_in_floats():
    """[m - r, m + r] (as exact reals) contains 1/3 and sqrt(2); r = 0 for a float value."""
    third = flint.fmpq(1, 3)
    m, r = R.midpoints([third])[0], R.radii([third])[0]
    assert Fraction(m) - Fraction(r) <= Fraction(1, 3) <= Fraction(m) + Fraction(r)
    assert 0 < r <= 2 ** -54
    s = _one(ca.sqrt, 2.0)
    m, r = R.midpoints([s])[0], R.radii([s])[0]
    assert mp.mpf(m) - mp.mpf(r) <= mp.sqrt(2) <= mp.mpf(m) + mp.mpf(r)
    assert R.radii([flint.fmpq(1, 4)])[0] == 0.0


# -- linear algebra -----------------------------------------------------------------------------
def test_exact_solve_and_matmul_satisfy_the_system_exactly():
    A = RL.as_values([[4.0, 1.0, 0.5], [1.0, 3.0, 0.1], [0.5, 0.1, 2.0]])
    B = RL.as_values([[1.0, 0.3], [0.0, -2.0], [0.7, 0.1]])
    X = RL.solve(A, B)
    assert R.all_exact(X)
    AX = [[sum(_frac(A[i, t]) * _frac(X[t, j]) for t in range(3)) for j in range(2)]
          for i in range(3)]
    assert AX == [[_frac(B[i, j]) for j in range(2)] for i in range(3)]
    assert R.all_exact(RL.matmul(A, X)) and (RL.matmul(A, X) == B).all()


def test_ball_solve_encloses_the_solution():
    """A = [[sqrt 2, 1], [1, sqrt 3]], b = (1, 0): x = (sqrt 3, -1) / (sqrt 6 - 1)."""
    s2, s3 = _one(ca.sqrt, 2.0), _one(ca.sqrt, 3.0)
    with RL.working_precision(64):
        X = RL.solve(np.array([[s2, 1], [1, s3]], dtype=object), RL.as_values([[1], [0]]))
    d = mp.sqrt(6) - 1
    assert _contains(X[0, 0], mp.sqrt(3) / d) and _contains(X[1, 0], -1 / d)


def test_exact_matrix_with_ball_columns_keeps_exact_columns_exact():
    A = RL.as_values([[2.0, 0.0], [0.0, 4.0]])
    B = np.array([[flint.fmpq(1), _one(ca.sqrt, 2.0)], [flint.fmpq(3), flint.fmpq(1)]],
                 dtype=object)
    X = RL.solve(A, B)
    assert _frac(X[0, 0]) == Fraction(1, 2) and _frac(X[1, 0]) == Fraction(3, 4)
    assert not R.is_exact(X[0, 1]) and _frac(X[1, 1]) == Fraction(1, 4)


def test_singular_matrices_exact_error_ball_undecided():
    with pytest.raises(EvaluationError, match="singular") as info:
        RL.solve(RL.as_values([[1.0, 2.0], [2.0, 4.0]]), RL.as_values([[1.0], [1.0]]))
    assert not isinstance(info.value, UndecidedError)
    z = _one(_hidden_zero, 0.7, 0.7)
    with pytest.raises(UndecidedError, match="not proven nonsingular"):
        RL.solve(np.array([[z, 0], [0, 1]], dtype=object), RL.as_values([[1.0], [1.0]]))


# -- the Painleve rod at its threshold ----------------------------------------------------------
def test_painleve_rod_threshold_decided_above_the_float_four_thirds():
    """problems/painleve_rod.py at theta = fl(atan 2), mu = 0x1.5555555555556p+0 = fl(4/3).

    For the leading end (m = l = 1) the normal coefficient is
    G + H = 1 + cos(theta) (cos(theta) - mu sin(theta)) / k^2
          = (sin(theta) cos(theta) / k^2) (mu* - mu),  mu* = (k^2 + cos^2) / (sin cos),
    and sin cos > 0, so sign(G + H) = sign(mu* - mu).  At tan(theta) = 2 and k^2 = 1/3
    exactly, mu* = 4/3 (its minimum); at the float theta and the float k = fl(1/sqrt 3),
    mu* - mu = 7.6e-17 > 0 (mpmath at 400 bits): no paradox, a fact 1 ulp of mu away that
    doubles cannot see (their G + H is rounding noise).  The rigorous contact space must
    decide G + H > 0, as must the closed form evaluated rigorously.
    """
    scene = ncopt.load_scene(PROBLEMS / "painleve_rod.py")
    theta, mu = math.atan(2.0), float.fromhex("0x1.5555555555556p+0")
    params = {"theta": theta, "mu": mu}
    k = scene.parameters["k"]
    th = mp.mpf(theta)
    gap = (mp.mpf(k) ** 2 + mp.cos(th) ** 2) / (mp.sin(th) * mp.cos(th)) - mp.mpf(mu)
    assert mp.mpf("7.5e-17") < gap < mp.mpf("7.7e-17")

    cs = RR.evaluate_contact_space(scene.mechanics_function(), [scene.parameter_vector(params)],
                                   accuracy=100)
    with RL.working_precision(cs.precision):
        coefficient = cs.G[0, 0] + cs.H[0, 0]
    assert R.decide_sign(coefficient) == 1
    scale = mp.sin(th) * mp.cos(th) / mp.mpf(k) ** 2
    assert _contains(coefficient, scale * gap)

    kk, t, m = ca.SX.sym("k"), ca.SX.sym("theta"), ca.SX.sym("mu")
    closed = ca.Function("gap", [kk, t, m],
                         [(kk ** 2 + ca.cos(t) ** 2) / (ca.sin(t) * ca.cos(t)) - m])
    value = R.evaluate(closed, [k, theta, mu], accuracy=60).values[0][0, 0]
    assert R.decide_sign(value) == 1 and _contains(value, gap)
    float_coefficient = scene.problem(**params).G[0, 0] + scene.problem(**params).H[0, 0]
    assert abs(float_coefficient) < 1e-15  # rounding noise: doubles cannot decide it
