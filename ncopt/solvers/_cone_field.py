"""Exact fields for the circular-cone solver: the rationals and real number fields Q(θ).

A slip direction of one slipping contact is a real root θ of an irreducible polynomial
f over Q (the half-angle tangent of the direction, :mod:`ncopt.solvers._cone_slip`).
Every quantity of that solution is then an element of the real number field
``K = Q[t]/(f)`` embedded at θ: a polynomial of degree < deg f, reduced mod f.  In K,
zero is decided exactly (the reduced polynomial is 0), and a nonzero element's sign is
decided by evaluating it on an enclosure of θ refined until the ball excludes zero --
this always ends, because a nonzero element has a nonzero value at θ (f is irreducible,
so f(θ) = 0 and f ∤ a imply a(θ) != 0).

θ is isolated exactly: FLINT's ``arb_fmpz_poly_complex_roots`` (``fmpz_poly.complex_roots``)
returns disjoint certified enclosures of all roots and proves which ones are real (their
imaginary part is exactly zero); the real roots, sorted, are numbered by index.

:class:`Rationals` and :class:`NumberField` have one interface (``coerce``, ``sign``,
``approx``, ``ball``, ``value``), so the linear algebra and the feasibility analysis
(:func:`affine_solve`, :mod:`ncopt.solvers._cone_feasible`) are written once for
both.

References
----------
F. Johansson, "Arb: efficient arbitrary-precision midpoint-radius interval arithmetic",
IEEE Trans. Computers 66 (2017); H. Cohen, *A Course in Computational Algebraic Number
Theory* (1993), ch. 4 (arithmetic in number fields).
"""

from __future__ import annotations

import functools

from ..errors import UndecidedError

__all__ = ["Rationals", "NumberField", "NFElem", "QQ", "Balls", "BALLS", "real_roots",
           "affine_solve", "binary_size", "top_exponent", "MAX_ROOT_PREC"]

#: The highest precision (bits) used to decide a sign in a number field; never reached
#: in practice (a nonzero element is decided long before), a guard against a bug.
MAX_ROOT_PREC = 1 << 16


@functools.cache
def _flint():
    import flint

    return flint


def _fmpq(x):
    fl = _flint()
    return x if type(x) is fl.fmpq else fl.fmpq(x)


def binary_size(x) -> int | None:
    """``floor(log2 |x|)`` of a nonzero exact value (fmpq, Fraction, int, float) or of
    a ball's midpoint (arb); None for zero.  Used to rescale by exact powers of two."""
    fl = _flint()
    if isinstance(x, fl.arb):
        mid = x.mid()
        if mid == 0:
            return None
        man, exp = mid.man_exp()
        return int(exp) + abs(int(man)).bit_length() - 1
    if x == 0:
        return None
    from ..lcp.exact import binary_exponent

    return binary_exponent(x)


def top_exponent(values) -> int | None:
    """The largest :func:`binary_size` of the values, None when all vanish."""
    return max((k for k in map(binary_size, values) if k is not None), default=None)


class Rationals:
    """The field Q: elements are ``flint.fmpq``."""

    degree = 1

    def coerce(self, x):
        return _fmpq(x)

    def sign(self, x) -> int:
        return (x > 0) - (x < 0)

    def is_zero(self, x) -> bool:
        return x == 0

    def approx(self, x) -> float:
        return int(x.p) / int(x.q)

    def ball(self, x, prec: int = 64):
        fl = _flint()
        with _prec(prec):
            return fl.arb(x)

    def value(self, x):
        """The reported value: the fmpq itself."""
        return x

    def rational(self, x):
        return x

    def __repr__(self):
        return "QQ"


QQ = Rationals()


class _prec:
    def __init__(self, prec):
        self.prec = prec

    def __enter__(self):
        fl = _flint()
        self.old = fl.ctx.prec
        fl.ctx.prec = self.prec

    def __exit__(self, *exc):
        _flint().ctx.prec = self.old


def real_roots(f) -> list:
    """Enclosures (``arb``) of the distinct real roots of a squarefree fmpq_poly, ascending."""
    fl = _flint()
    g = fl.fmpz_poly([int(c) for c in (f * f.denom()).coeffs()]) if f.degree() > 0 else None
    if g is None:
        return []
    roots = [r.real for r, _m in g.complex_roots() if r.imag == 0]
    return sorted(roots, key=lambda b: b.mid())


class NumberField:
    """The real number field ``Q[t]/(f)`` at the ``index``-th real root θ of f (ascending).

    Parameters
    ----------
    f : flint.fmpq_poly
        Irreducible over Q, of degree >= 2, with at least ``index + 1`` real roots.
    index : int
    """

    def __init__(self, f, index: int):
        self.f = f
        self.index = index
        self.degree = f.degree()
        self._roots: dict[int, object] = {}
        self._int = _flint().fmpz_poly([int(c) for c in (f * f.denom()).coeffs()])

    def __repr__(self):
        return f"Q[t]/({self.f}) at real root {self.index} ~ {float(self.root(64).mid()):.12g}"

    def root(self, prec: int):
        """An enclosure of θ at ``prec`` bits (cached)."""
        if prec not in self._roots:
            with _prec(prec):
                roots = sorted((r.real for r, _m in self._int.complex_roots() if r.imag == 0),
                               key=lambda b: b.mid())
            self._roots[prec] = roots[self.index]
        return self._roots[prec]

    def elem(self, poly) -> NFElem:
        return NFElem(self, poly % self.f)

    def gen(self) -> NFElem:
        return self.elem(_flint().fmpq_poly([0, 1]))

    def coerce(self, x) -> NFElem:
        if isinstance(x, NFElem):
            return x
        return NFElem(self, _flint().fmpq_poly([_fmpq(x)]))

    def is_zero(self, x) -> bool:
        return x.p.is_zero()

    def ball(self, x, prec: int = 64):
        fl = _flint()
        theta = self.root(prec)
        with _prec(prec):
            acc = fl.arb(0)
            for c in reversed(x.p.coeffs()):
                acc = acc * theta + fl.arb(c)
            return acc

    def sign(self, x) -> int:
        if x.p.is_zero():
            return 0
        if x.p.degree() == 0:
            c = x.p.coeffs()[0]
            return (c > 0) - (c < 0)
        prec = 64
        while prec <= MAX_ROOT_PREC:
            b = self.ball(x, prec)
            if b > 0:
                return 1
            if b < 0:
                return -1
            prec *= 2
        raise UndecidedError(f"the sign of a nonzero element of {self!r} was not decided at "
                             f"{MAX_ROOT_PREC} bits", operation="sign", precision=MAX_ROOT_PREC)

    def approx(self, x) -> float:
        return float(self.ball(x, 64).mid())

    def rational(self, x):
        """The fmpq value of an element that is rational (a constant polynomial), else None."""
        if x.p.degree() <= 0:
            return _fmpq(x.p.coeffs()[0]) if not x.p.is_zero() else _fmpq(0)
        return None

    def value(self, x, accuracy: int = 53):
        """The reported value: an fmpq when rational, else a ball accurate to ``accuracy``
        bits (relative), or of radius below 2**-accuracy around zero."""
        q = self.rational(x)
        if q is not None:
            return q
        prec = 64
        while True:
            b = self.ball(x, prec)
            if b.rel_accuracy_bits() >= accuracy or prec >= MAX_ROOT_PREC:
                return b
            prec *= 2


class NFElem:
    """An element of a :class:`NumberField`: a reduced fmpq_poly."""

    __slots__ = ("K", "p")

    def __init__(self, K: NumberField, p):
        self.K = K
        self.p = p

    def _other(self, o):
        if isinstance(o, NFElem):
            return o.p
        return _flint().fmpq_poly([_fmpq(o)])

    def __add__(self, o):
        return NFElem(self.K, self.p + self._other(o))

    __radd__ = __add__

    def __sub__(self, o):
        return NFElem(self.K, self.p - self._other(o))

    def __rsub__(self, o):
        return NFElem(self.K, self._other(o) - self.p)

    def __neg__(self):
        return NFElem(self.K, -self.p)

    def __mul__(self, o):
        if isinstance(o, NFElem):
            return NFElem(self.K, (self.p * o.p) % self.K.f)
        return NFElem(self.K, self.p * _fmpq(o))

    __rmul__ = __mul__

    def inverse(self) -> NFElem:
        if self.p.is_zero():
            raise ZeroDivisionError("division by zero in a number field")
        g, s, _t = self.p.xgcd(self.K.f)
        return NFElem(self.K, (s / g.coeffs()[0]) % self.K.f)

    def __truediv__(self, o):
        if isinstance(o, NFElem):
            return self * o.inverse()
        return NFElem(self.K, self.p / _fmpq(o))

    def __rtruediv__(self, o):
        return self.inverse() * o

    def __eq__(self, o):
        return self.p == self._other(o)

    def __hash__(self):
        return hash(str(self.p))

    def __repr__(self):
        return f"NFElem({self.p})"


def affine_solve(F, A, b, n: int):
    """Every x with ``A x = b`` over the exact field F: ``(x0, basis)`` or None.

    Parameters
    ----------
    F : Rationals or NumberField
    A : list of rows (lists of n elements of F or rationals)
    b : list of elements
    n : int
        The number of unknowns.

    Returns
    -------
    (x0, basis) : a particular solution and a basis of the null space of A (lists of F
        elements), or None when the system is inconsistent.  Decisions (zero pivots) are
        exact.
    """
    from ..lcp.polyhedron import solve_linear

    return solve_linear(A, b, n, coerce=F.coerce, is_zero=F.is_zero,
                        inverse=lambda v: v.inverse() if isinstance(v, NFElem) else 1 / v)


class Balls:
    """Real balls (``flint.arb``) with the field interface: signs that the enclosure does
    not decide raise :class:`~ncopt.errors.UndecidedError` (never a guess)."""

    degree = None

    def coerce(self, x):
        fl = _flint()
        return x if type(x) is fl.arb else fl.arb(x)

    def sign(self, x) -> int:
        from ..lcp.balls import decide_sign

        if x.is_exact() and x == 0:
            return 0
        return decide_sign(x, "a quantity at a slip state known as balls")

    def is_zero(self, x) -> bool:
        if x.is_exact():
            return x == 0
        if x > 0 or x < 0:
            return False
        raise UndecidedError("whether a quantity known as a ball is zero is not decided",
                             operation="zero", values=(x,), precision=_flint().ctx.prec)

    def approx(self, x) -> float:
        return float(x.mid())

    def ball(self, x, prec: int = 64):
        return x

    def rational(self, x):
        return None

    def value(self, x):
        from ..lcp.balls import exact_of_ball

        return exact_of_ball(x) if x.is_exact() else x

    def __repr__(self):
        return "balls"


BALLS = Balls()
