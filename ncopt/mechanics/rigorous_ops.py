"""The operations of :mod:`ncopt.mechanics.rigorous` on exact rationals and balls.

One function per CasADi operation (``casadi.OP_*``), generic over the two kinds of
numbers of :mod:`ncopt.lcp.balls`: exact operands give an exact result where the
operation is rational (or the result happens to be rational, like ``sqrt(9/4)``), balls
give balls that contain the true value, and a sign that decides the result is decided
exactly or on the ball, or raises :class:`~ncopt.errors.UndecidedError`.  The rules are
in :mod:`ncopt.mechanics.rigorous`.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

from ..errors import EvaluationError, UndecidedError
from ..lcp.balls import exact_of_ball, show

__all__ = ["operations", "EXACT_BITS"]

# -- the instruction set ----------------------------------------------------------------
#: An exact integer power a**n is formed only up to this many bits (|n| * height of a);
#: beyond, it is a ball (pow(2.0, 1e300) is a legal float graph).
EXACT_BITS = 1 << 20


def _undefined(op: str, operands, why: str) -> EvaluationError:
    return EvaluationError(f"{op}({', '.join(show(v) for v in operands)}) is undefined: {why}",
                           operation=op, values=operands)


@functools.cache
def operations() -> dict[int, tuple[str, Callable]]:
    """op code -> (name, function of the operand values); built once, flint bound here."""
    import casadi as ca
    import flint
    from flint import arb, fmpq

    ZERO, ONE = fmpq(0), fmpq(1)

    def ball(x):
        return x if type(x) is arb else arb(x)

    def norm(x):
        return exact_of_ball(x) if type(x) is arb and x.is_exact() else x

    def sign(x, op, operands, what=None):
        if type(x) is fmpq:
            return (x > 0) - (x < 0)
        if x > 0:
            return 1
        if x < 0:
            return -1
        raise UndecidedError(
            f"{op}({', '.join(show(v) for v in operands)}): "
            f"{what or 'the sign of ' + show(x)} is not decided at {flint.ctx.prec} bits",
            operation=op, values=operands, precision=flint.ctx.prec)

    def finite(r, op, operands):
        if r.is_finite():
            return norm(r)
        if all(type(v) is fmpq for v in operands):
            raise _undefined(op, operands, "outside the function's domain (or beyond the "
                             "exponent range of Arb)")
        raise UndecidedError(f"{op}({', '.join(show(v) for v in operands)}) is not finite at "
                             f"{flint.ctx.prec} bits (the ball reaches a pole or the edge of "
                             "the domain)", operation=op, values=operands,
                             precision=flint.ctx.prec)

    def domain(op, x, lo, lo_closed, hi=None, hi_closed=False):
        """Decide lo <= x <= hi (strict where open); raise when outside or undecided."""
        for bound, closed, s in ((lo, lo_closed, 1), (hi, hi_closed, -1)):
            if bound is None:
                continue
            side = s * sign(x - bound, op, (x,), f"whether {show(x)} is in the domain "
                            f"(edge {bound})")
            if side < 0 or (side == 0 and not closed):
                raise _undefined(op, (x,), f"outside the domain (edge {bound})")

    def div(a, b, op="div"):
        if sign(b, op, (a, b)) == 0:
            raise _undefined(op, (a, b), "division by zero")
        return norm(a / b)

    def exact_sqrt(x):
        if x == 0:
            return ZERO
        p, q = x.p, x.q
        if p.is_square() and q.is_square():
            return fmpq(p.isqrt(), q.isqrt())
        return None

    def sqrt(x):
        domain("sqrt", x, ZERO, True)
        if type(x) is fmpq:
            r = exact_sqrt(x)
            if r is not None:
                return r
        return finite(ball(x).sqrt(), "sqrt", (x,))

    def unary(name, method, lo=None, lo_closed=False, hi=None, hi_closed=False):
        def f(x):
            if lo is not None or hi is not None:
                domain(name, x, lo, lo_closed, hi, hi_closed)
            return finite(getattr(ball(x), method)(), name, (x,))
        return f

    def integer(x):
        return type(x) is fmpq and x.q == 1

    def power(a, b):
        op = "pow"
        if integer(b):
            n = int(b.p)
            if n == 0:
                return ONE  # C: pow(x, 0) = 1
            if n < 0 and sign(a, op, (a, b)) == 0:
                raise _undefined(op, (a, b), "zero to a negative power")
            if type(a) is fmpq and (abs(a) == ONE or abs(n) * a.height_bits() <= EXACT_BITS):
                return a ** n
            return finite(ball(a) ** n, op, (a, b))  # the exact power would be too long
        if a == ONE:
            return ONE
        s = sign(a, op, (a, b))
        if s < 0:
            if type(b) is fmpq:
                raise _undefined(op, (a, b), "a negative number to a non-integer power")
            raise UndecidedError(f"pow({show(a)}, {show(b)}): whether the exponent is an "
                                 "integer is not decided (the base is negative)",
                                 operation=op, values=(a, b), precision=flint.ctx.prec)
        if s == 0:
            if sign(b, op, (a, b)) <= 0:
                raise _undefined(op, (a, b), "zero to a non-positive power")
            return ZERO
        if type(a) is fmpq and type(b) is fmpq:
            e = int(b.q).bit_length() - 1
            if 1 << e == int(b.q) and e <= 64:  # b = m / 2**e: try e exact square roots
                r = a
                for _ in range(e):
                    r = exact_sqrt(r)
                    if r is None:
                        break
                else:
                    return r ** int(b.p)
        return finite(ball(a) ** ball(b), op, (a, b))

    def atan2(y, x):
        op = "atan2"
        try:
            sy = sign(y, op, (y, x))
        except UndecidedError:
            sy = None
        if sy is None or sy == 0:
            sx = sign(x, op, (y, x), "the side of the branch cut (the sign of x)")
            if sy == 0 and sx == 0:
                raise _undefined(op, (y, x), "atan2(0, 0)")
            if sy is None and sx <= 0:
                sign(y, op, (y, x), "the side of the branch cut (the sign of y)")
        return finite(arb.atan2(ball(y), ball(x)), op, (y, x))

    def hypot(a, b):
        return sqrt(norm(a * a if type(a) is fmpq else a ** 2)
                    + norm(b * b if type(b) is fmpq else b ** 2))

    def truth(x, op, operands):
        return sign(x, op, operands, f"whether {show(x)} is nonzero") != 0

    def logic(name, both):
        def f(a, b):
            values = []
            for v in (a, b):
                try:
                    values.append(truth(v, name, (a, b)))
                except UndecidedError:
                    values.append(None)
            ta, tb = values
            # either operand alone may decide (false for and, true for or)
            if (not both) in (ta, tb):
                return ONE if not both else ZERO
            if None in (ta, tb):
                truth(a if ta is None else b, name, (a, b))  # raises the undecided one
            return ONE if both else ZERO
        return f

    def compare(name, test):
        def f(a, b):
            return ONE if test(sign(a - b, name, (a, b))) else ZERO
        return f

    def choose(name, smaller):
        def f(a, b):
            try:
                s = sign(a - b, name, (a, b))
            except UndecidedError:  # continuous: the ball of min / max encloses it
                return norm(ball(a).min(ball(b)) if smaller else ball(a).max(ball(b)))
            return a if (s <= 0) == smaller else b
        return f

    def fabs(x):
        if type(x) is fmpq:
            return abs(x)
        return x if x > 0 else -x if x < 0 else abs(x)  # abs of a ball around 0 encloses

    def rounding(name, method):
        def f(x):
            if type(x) is fmpq:
                return fmpq(getattr(x, method)())
            r = getattr(x, method)()
            if not r.is_exact():
                raise UndecidedError(f"{name}({show(x)}): the ball contains an integer at "
                                     f"{flint.ctx.prec} bits", operation=name, values=(x,),
                                     precision=flint.ctx.prec)
            return norm(r)
        return f

    def modulo(name):
        def f(a, b):
            q = div(a, b, name)
            if type(q) is fmpq:
                n = q.trunc() if name == "fmod" else q.round()  # round: half to even
            elif name == "fmod":
                t = q.floor() if q > 0 else q.ceil() if q < 0 else arb(0) if abs(q) < 1 else q
                if not t.is_exact():
                    raise UndecidedError(f"fmod({show(a)}, {show(b)}): the integer part of "
                                         f"{show(q)} is not decided", operation=name,
                                         values=(a, b), precision=flint.ctx.prec)
                n = t
            else:
                t = q + fmpq(1, 2)
                if t.contains_integer():
                    raise UndecidedError(f"remainder({show(a)}, {show(b)}): the nearest "
                                         f"integer to {show(q)} is not decided", operation=name,
                                         values=(a, b), precision=flint.ctx.prec)
                n = t.floor()
            n = norm(n) if type(n) is arb else fmpq(n)
            return norm(a - n * b)
        return f

    def copysign(a, b):
        if type(a) is fmpq and a == 0:
            return ZERO
        m = fabs(a)
        return m if sign(b, "copysign", (a, b)) >= 0 else -m

    def if_else_zero(c, x):
        return x if truth(c, "if_else_zero", (c, x)) else ZERO

    ops = {
        ca.OP_ADD: ("add", lambda a, b: norm(a + b)),
        ca.OP_SUB: ("sub", lambda a, b: norm(a - b)),
        ca.OP_MUL: ("mul", lambda a, b: norm(a * b)),
        ca.OP_DIV: ("div", div),
        ca.OP_NEG: ("neg", lambda a: -a),
        ca.OP_TWICE: ("twice", lambda a: 2 * a),
        ca.OP_SQ: ("sq", lambda a: a * a if type(a) is fmpq else norm(a ** 2)),
        ca.OP_INV: ("inv", lambda a: div(ONE, a, "inv")),
        ca.OP_POW: ("pow", power),
        ca.OP_CONSTPOW: ("constpow", power),
        ca.OP_SQRT: ("sqrt", sqrt),
        ca.OP_HYPOT: ("hypot", hypot),
        ca.OP_EXP: ("exp", unary("exp", "exp")),
        ca.OP_EXPM1: ("expm1", unary("expm1", "expm1")),
        ca.OP_LOG: ("log", unary("log", "log", ZERO)),
        ca.OP_LOG1P: ("log1p", unary("log1p", "log1p", -ONE)),
        ca.OP_SIN: ("sin", unary("sin", "sin")),
        ca.OP_COS: ("cos", unary("cos", "cos")),
        ca.OP_TAN: ("tan", unary("tan", "tan")),
        ca.OP_ASIN: ("asin", unary("asin", "asin", -ONE, True, ONE, True)),
        ca.OP_ACOS: ("acos", unary("acos", "acos", -ONE, True, ONE, True)),
        ca.OP_ATAN: ("atan", unary("atan", "atan")),
        ca.OP_ATAN2: ("atan2", atan2),
        ca.OP_SINH: ("sinh", unary("sinh", "sinh")),
        ca.OP_COSH: ("cosh", unary("cosh", "cosh")),
        ca.OP_TANH: ("tanh", unary("tanh", "tanh")),
        ca.OP_ASINH: ("asinh", unary("asinh", "asinh")),
        ca.OP_ACOSH: ("acosh", unary("acosh", "acosh", ONE, True)),
        ca.OP_ATANH: ("atanh", unary("atanh", "atanh", -ONE, False, ONE, False)),
        ca.OP_ERF: ("erf", unary("erf", "erf")),
        ca.OP_ERFINV: ("erfinv", unary("erfinv", "erfinv", -ONE, False, ONE, False)),
        ca.OP_FABS: ("fabs", fabs),
        ca.OP_SIGN: ("sign", lambda a: fmpq(sign(a, "sign", (a,)))),
        ca.OP_COPYSIGN: ("copysign", copysign),
        ca.OP_FMIN: ("fmin", choose("fmin", True)),
        ca.OP_FMAX: ("fmax", choose("fmax", False)),
        ca.OP_FLOOR: ("floor", rounding("floor", "floor")),
        ca.OP_CEIL: ("ceil", rounding("ceil", "ceil")),
        ca.OP_FMOD: ("fmod", modulo("fmod")),
        ca.OP_REMAINDER: ("remainder", modulo("remainder")),
        ca.OP_LT: ("lt", compare("lt", lambda s: s < 0)),
        ca.OP_LE: ("le", compare("le", lambda s: s <= 0)),
        ca.OP_EQ: ("eq", compare("eq", lambda s: s == 0)),
        ca.OP_NE: ("ne", compare("ne", lambda s: s != 0)),
        ca.OP_NOT: ("not", lambda a: ZERO if truth(a, "not", (a,)) else ONE),
        ca.OP_AND: ("and", logic("and", True)),
        ca.OP_OR: ("or", logic("or", False)),
        ca.OP_IF_ELSE_ZERO: ("if_else_zero", if_else_zero),
    }
    return ops
