"""Number types: one interface for floats, exact rationals and rigorous balls.

Algorithms that must run in more than one arithmetic -- the reduction of the mechanics
to (2.3) (:mod:`ncopt.mechanics.reduction`), the physics map (:mod:`ncopt.mechanics.physics`)
-- are written once against a :class:`Numbers`.  Their arrays are numpy arrays: float64
for :data:`FLOAT`, object arrays of python-flint numbers otherwise, so ``+``, ``-``,
``*``, slicing and ``np.where`` mean the same in every type.  What numpy cannot do (or
not fast) on object arrays goes through the type: :meth:`Numbers.solve`,
:meth:`Numbers.matmul`, :meth:`Numbers.solve_products` (``L A^-1 B`` without ``A^-1 B``:
the exact contact space of a mechanism, one fraction-free solve of integer rows),
:meth:`Numbers.determinant` and :meth:`Numbers.sign`.

* :data:`FLOAT` -- IEEE doubles, the fast path;
* :data:`EXACT` -- exact rationals (fmpq): a float is its exact binary value;
* :data:`BALL` -- arb balls at 128 bits: enclosures of the exact values of float data, as
  fast as floats (methods verify on them without exact rationals);
* :data:`RIGOROUS` -- the exact-or-ball values of :mod:`ncopt.lcp.balls` (a scene's CasADi
  graph evaluated rigorously), at the caller's working precision.

``sign`` is the one place where such an algorithm decides anything (a reaction that is
zero, a column that vanishes).  For the ball types it raises
:class:`~ncopt.errors.UndecidedError` for a ball that contains 0, and the caller decides
exactly (or reports "cannot decide") instead of guessing.

Examples
--------
>>> import numpy as np
>>> from ncopt.lcp.arithmetic import EXACT, FLOAT
>>> A = [[2.0, 1.0], [1.0, 3.0]]
>>> FLOAT.solve(FLOAT.array(A), FLOAT.array([[1.0], [0.0]])).ravel().tolist()
[0.6, -0.2]
>>> [str(v) for v in EXACT.solve(EXACT.array(A), EXACT.array([[1.0], [0.0]])).ravel()]
['3/5', '-1/5']
>>> EXACT.sign(EXACT.array([0.1])[0] - EXACT.array([1])[0] / 10)  # 0.1 is not 1/10
1
"""

from __future__ import annotations

import contextlib

import numpy as np

from ..errors import UndecidedError

__all__ = ["Numbers", "FLOAT", "EXACT", "BALL", "RIGOROUS", "balls"]


class Numbers:
    """A number type for algorithms written once (see the module notes).

    Attributes
    ----------
    name : str
    exact : bool
        Every value is exact (no rounding): signs are decided for the exact data.
    """

    name = ""
    exact = False
    dtype: object = object

    def array(self, values) -> np.ndarray:
        """``values`` (numbers, nested sequences or arrays of floats, ints, Fractions or
        this type's numbers) as an array of this type."""
        raise NotImplementedError

    def zeros(self, shape) -> np.ndarray:
        return self.array(np.zeros(shape))

    def eye(self, n: int) -> np.ndarray:
        return self.array(np.eye(n))

    def solve(self, A, B) -> np.ndarray:
        """``A^-1 B`` for square A (batched over leading axes, like ``np.linalg.solve``
        with a matrix right-hand side); ZeroDivisionError (or numpy's LinAlgError) when
        A is singular -- for balls, when it cannot be proven nonsingular."""
        return self._batched(A, B, "solve")

    def matmul(self, A, B) -> np.ndarray:
        """``A @ B`` (batched over leading axes), with the type's own matrix product."""
        return self._batched(A, B, "mul")

    def solve_products(self, A, B, lefts) -> list[np.ndarray]:
        """``[L A^-1 B for L in lefts]`` for square A, batched over leading axes (each L
        (..., q, n)); the solution ``A^-1 B`` itself is not returned, so a type may skip
        forming it (rationals: one common denominator for every product).  Errors as
        :meth:`solve`."""
        X = self.solve(A, B)
        return [self.matmul(L, X) for L in lefts]

    def determinant(self, A):
        """``det A`` of one square matrix (for balls, an enclosure)."""
        A = np.asarray(A, dtype=object)
        with self.context():
            if A.shape[0] == 0:
                return self.array([1])[0]
            return self._matrix()(A.tolist()).det()

    def context(self):
        """A context manager for arithmetic done with Python operators on this type's
        numbers (balls: their working precision); a no-op for floats and rationals."""
        return contextlib.nullcontext()

    # -- object arrays through flint matrices (rationals, balls) --------------------------
    _matrix = None  # flint.fmpq_mat or flint.arb_mat
    _solve_options: dict = {}

    def _batched(self, A, B, op):
        A = np.asarray(A, dtype=object)
        B = np.asarray(B, dtype=object)
        n, m = A.shape[-2], B.shape[-1]
        lead = np.broadcast_shapes(A.shape[:-2], B.shape[:-2])
        out = np.empty(lead + (n, m), dtype=object)
        A, B = np.broadcast_to(A, lead + A.shape[-2:]), np.broadcast_to(B, lead + B.shape[-2:])
        mat = self._matrix()
        with self.context():
            for idx in np.ndindex(*lead):
                a, b = A[idx], B[idx]
                x = mat(a.tolist()) if a.size else mat(a.shape[0], a.shape[1])
                y = mat(b.tolist()) if b.size else mat(b.shape[0], b.shape[1])
                r = x.solve(y, **self._solve_options) if op == "solve" else x * y
                out[idx] = np.array(r.entries(), dtype=object).reshape(n, m) if n * m \
                    else np.empty((n, m), dtype=object)
        return out

    def sign(self, v) -> int:
        """-1, 0 or 1; :class:`~ncopt.errors.UndecidedError` when this type cannot tell."""
        raise NotImplementedError

    def is_zero(self, a) -> np.ndarray:
        """Elementwise ``sign(a) == 0`` (a boolean array; an undecided sign raises)."""
        a = np.asarray(a)
        return np.array([self.sign(v) == 0 for v in a.ravel()], dtype=bool).reshape(a.shape)

    def to_float(self, v) -> float:
        """The float nearest to ``v`` (``+-inf`` beyond the float range)."""
        raise NotImplementedError

    def floats(self, a) -> np.ndarray:
        """An array of this type rounded to float64 (0 stays +0.0)."""
        a = np.asarray(a)
        out = np.array([self.to_float(v) for v in a.ravel()], dtype=float).reshape(a.shape)
        return out + 0.0

    def __repr__(self) -> str:
        return f"<numbers {self.name}>"


class _Floats(Numbers):
    """IEEE double precision through numpy: the fast path (signs of the rounded values)."""

    name = "float"
    exact = False
    dtype = float

    def array(self, values) -> np.ndarray:
        a = np.asarray(values)
        if a.dtype == object:
            return np.array([float(_to_float(v)) for v in a.ravel()], dtype=float).reshape(
                a.shape)
        return np.asarray(a, dtype=float)

    def solve(self, A, B) -> np.ndarray:
        return np.linalg.solve(A, B)

    def matmul(self, A, B) -> np.ndarray:
        return np.asarray(A) @ np.asarray(B)

    def solve_products(self, A, B, lefts) -> list[np.ndarray]:
        X = np.linalg.solve(A, B)
        out = []
        for L in lefts:
            L = np.asarray(L)
            if L.shape[-2] <= 8 * L.shape[-1]:
                out.append(L @ X)
                continue
            # a tall L (the loads of a sweep) as a short sum over its columns: numpy's
            # matmul of a tall (N, n) by an (n, r) block is several times slower, small n
            P = np.zeros(np.broadcast_shapes(L.shape[:-2], X.shape[:-2])
                         + (L.shape[-2], X.shape[-1]))
            for i in range(L.shape[-1]):
                P += L[..., :, i, None] * X[..., None, i, :]
            out.append(P)
        return out

    def determinant(self, A):
        return float(np.linalg.det(A))

    def sign(self, v) -> int:
        return int(np.sign(v))

    def is_zero(self, a) -> np.ndarray:
        return np.asarray(a) == 0

    def to_float(self, v) -> float:
        return float(v)

    def floats(self, a) -> np.ndarray:
        return np.asarray(a, dtype=float) + 0.0


class _Rationals(Numbers):
    """Exact rationals (python-flint ``fmpq``): a float is its exact binary value."""

    name = "exact"
    exact = True
    dtype = object

    def array(self, values) -> np.ndarray:
        import flint

        from .exact import fmpq_of

        fmpq = flint.fmpq
        a = np.asarray(values)
        if a.dtype.kind == "f":  # a float's exact value (the common case: mechanics)
            zero = fmpq(0)
            flat = [fmpq(*x.as_integer_ratio()) if x else zero for x in a.ravel().tolist()]
        else:
            a = np.asarray(values, dtype=object)
            flat = [v if type(v) is fmpq else fmpq_of(v) for v in a.ravel()]
        return np.fromiter(flat, dtype=object, count=len(flat)).reshape(a.shape)

    @staticmethod
    def _matrix():
        import flint

        return flint.fmpq_mat

    def solve(self, A, B) -> np.ndarray:
        """``A^-1 B`` exactly: one fraction-free elimination of the integer rows of
        ``[A | B]`` (see :meth:`solve_products`), ZeroDivisionError when A is singular."""
        return self._integer_batched(A, B, None)

    def solve_products(self, A, B, lefts) -> list[np.ndarray]:
        """``[L A^-1 B for L in lefts]`` exactly, without the rationals of ``A^-1 B``.

        Each row of ``[A | B]`` and of every L is scaled by the lcm of its denominators to
        integers (a power of two for floats: exact at any magnitude, subnormals
        included); FLINT's reduced row echelon form of the integer ``[A | B]`` is
        ``[d I | d A^-1 B]`` with one denominator d (A nonsingular: every pivot on the
        diagonal), and each product is an integer matrix product divided by d and the
        row's scale -- one rational (one gcd) per entry of the products only.
        """
        return self._integer_batched(A, B, list(lefts))

    #: Smallest order of A solved through integer rows: below, fmpq_mat's own solve and
    #: products are faster (less Python around FLINT).
    INTEGER_SOLVE_MIN = 10

    def _integer_batched(self, A, B, lefts):
        from ..errors import ProblemError

        A = np.asarray(A, dtype=object)
        B = np.asarray(B, dtype=object)
        n = A.shape[-1] if A.ndim else -1
        if A.ndim < 2 or B.ndim < 2 or A.shape[-2] != n or B.shape[-2] != n \
                or any(np.ndim(L) < 2 or np.shape(L)[-1] != n for L in lefts or ()):
            raise ProblemError(f"A must be square, and B and each left factor L compatible with "
                               f"it (A B, L A): got A {A.shape}, B {B.shape}, L "
                               f"{[np.shape(L) for L in lefts or ()]}")
        if n < self.INTEGER_SOLVE_MIN:
            X = self._batched(A, B, "solve")
            return X if lefts is None else [self._batched(L, X, "mul") for L in lefts]
        Ls = [np.asarray(L, dtype=object) for L in (lefts or ())]
        lead = np.broadcast_shapes(A.shape[:-2], B.shape[:-2], *(L.shape[:-2] for L in Ls))
        p = B.shape[-1]
        shapes = [(L.shape[-2], p) for L in Ls] if lefts is not None else [(n, p)]
        outs = [np.empty(lead + s, dtype=object) for s in shapes]
        A, B = (np.broadcast_to(a, lead + a.shape[-2:]) for a in (A, B))
        Ls = [np.broadcast_to(L, lead + L.shape[-2:]) for L in Ls]
        for idx in np.ndindex(*lead):
            got = _integer_solve(A[idx], B[idx], [L[idx] for L in Ls] if lefts is not None
                                 else None)
            for out, g in zip(outs, got, strict=True):
                out[idx] = g
        return outs if lefts is not None else outs[0]

    def sign(self, v) -> int:
        return (v > 0) - (v < 0)

    def is_zero(self, a) -> np.ndarray:
        return np.asarray(np.asarray(a, dtype=object) == 0, dtype=bool)

    def to_float(self, v) -> float:
        return _to_float(v)


class _Balls(Numbers):
    """Rigorous enclosures (python-flint ``arb``: midpoint and radius) at a working
    precision: arithmetic as fast as floats in C, every result a ball that contains the
    exact value.  A float is an exact ball (radius 0).  ``sign`` raises
    :class:`~ncopt.errors.UndecidedError` for a ball that contains 0 but is not exactly 0."""

    exact = False
    dtype = object
    #: preconditioned solves (Rump's method): enclosures near the data's own radii
    _solve_options = {"algorithm": "precond"}

    def __init__(self, prec: int = 128):
        self.prec = int(prec)
        self.name = f"ball{self.prec}"

    def array(self, values) -> np.ndarray:
        import flint

        from .exact import fmpq_of

        a = np.asarray(values, dtype=object)
        out = np.empty(a.shape, dtype=object)
        flat, src = out.reshape(-1), a.reshape(-1)
        with self.context():
            for i, v in enumerate(src):
                flat[i] = v if isinstance(v, flint.arb) else (
                    flint.arb(float(v)) if isinstance(v, float | np.floating)
                    else flint.arb(fmpq_of(v)))
        return out

    @staticmethod
    def _matrix():
        import flint

        return flint.arb_mat

    def context(self):
        import flint

        return flint.ctx.workprec(self.prec)

    def sign(self, v) -> int:
        if v.is_zero():
            return 0
        if v > 0:
            return 1
        if v < 0:
            return -1
        raise UndecidedError(f"the sign of {v} is undecided at {self.prec} bits",
                             operation="sign", values=(v,), precision=self.prec)

    def is_zero(self, a) -> np.ndarray:
        a = np.asarray(a)
        return np.array([self.sign(v) == 0 for v in a.ravel()], dtype=bool).reshape(a.shape)

    def to_float(self, v) -> float:
        """The float nearest to the ball's midpoint (not a proven rounding of the exact
        value)."""
        return float(v.mid())

    def __eq__(self, other) -> bool:
        return isinstance(other, _Balls) and other.prec == self.prec

    def __hash__(self) -> int:
        return hash(("ball", self.prec))


class _Rigorous(Numbers):
    """The values of the rigorous evaluation (:mod:`ncopt.lcp.balls`): exact fmpq where a
    value is exact, an arb ball elsewhere, in one array.  The working precision is the
    caller's (:func:`ncopt.lcp.balls.working_precision`, :func:`~ncopt.lcp.balls.refine`);
    ``sign`` is :func:`ncopt.lcp.balls.decide_sign`."""

    name = "rigorous"
    exact = False
    dtype = object

    def array(self, values) -> np.ndarray:
        from .balls import as_values

        return as_values(values)

    def _each(self, A, B, fn):
        A, B = np.asarray(A, dtype=object), np.asarray(B, dtype=object)
        lead = np.broadcast_shapes(A.shape[:-2], B.shape[:-2])
        out = np.empty(lead + (A.shape[-2], B.shape[-1]), dtype=object)
        for idx in np.ndindex(*lead):
            out[idx] = fn(A[idx] if A.ndim > 2 else A, B[idx] if B.ndim > 2 else B)
        return out

    def solve(self, A, B) -> np.ndarray:
        from .balls import solve

        return self._each(A, B, solve)

    def matmul(self, A, B) -> np.ndarray:
        from .balls import matmul

        return self._each(A, B, matmul)

    def determinant(self, A):
        import flint

        from .balls import all_exact

        A = np.asarray(A, dtype=object)
        if all_exact(A):
            return flint.fmpq_mat(A.tolist()).det() if A.size else flint.fmpq(1)
        return flint.arb_mat(A.tolist()).det() if A.size else flint.arb(1)

    def sign(self, v) -> int:
        from .balls import decide_sign

        return decide_sign(v)

    def to_float(self, v) -> float:
        from .balls import midpoints

        return float(midpoints(np.array([v], dtype=object))[0])


def _integer_rows(a: np.ndarray):
    """The rows of a 2-D array of rationals times their lcm denominators: (list of
    integer rows, list of the scales)."""
    import flint

    from .exact import fmpq_of

    fmpq, one = flint.fmpq, flint.fmpz(1)
    rows, scales = [], []
    for row in a.tolist():
        row = [v if type(v) is fmpq else fmpq_of(v) for v in row]
        qs = {v.q for v in row}
        d = one
        for q in qs:
            if q != 1 and d % q:
                d = d * q // d.gcd(q)
        if d == 1:
            rows.append([v.p for v in row])
        else:
            rows.append([v.p * (d // v.q) for v in row])
        scales.append(d)
    return rows, scales


def _integer_solve(a: np.ndarray, b: np.ndarray, lefts):
    """``A^-1 B`` (lefts None) or ``[L A^-1 B for L in lefts]`` of one system, exactly
    (:meth:`_Rationals.solve_products`)."""
    import flint

    n, p = a.shape[0], b.shape[1]
    shapes = [(L.shape[0], p) for L in lefts] if lefts is not None else [(n, p)]
    if n == 0:
        return [EXACT.zeros(s) for s in shapes]
    rows, _ = _integer_rows(np.concatenate([a, b], axis=1))
    R, den, _rank = flint.fmpz_mat(rows).rref()
    if any(R[i, i] != den for i in range(n)):  # a pivot off the diagonal: A is singular
        raise ZeroDivisionError("singular matrix in solve()")
    fmpq = flint.fmpq
    if p == 0 or all(s[0] == 0 for s in shapes):
        return [EXACT.zeros(s) for s in shapes]
    ents = R.entries()
    X = [ents[i * (n + p) + n:(i + 1) * (n + p)] for i in range(n)]
    if lefts is None:
        return [np.fromiter((fmpq(v, den) for row in X for v in row), dtype=object,
                            count=n * p).reshape(n, p)]
    Lrows, scales = _integer_rows(np.concatenate(lefts, axis=0))
    P = (flint.fmpz_mat(Lrows) * flint.fmpz_mat(X)).entries()
    dens = [s * den for s in scales]
    symmetric_a = None
    out, start = [], 0
    for L, (q, _) in zip(lefts, shapes, strict=True):
        rows = range(start, start + q)
        if q == p and q > 1 and symmetric_a is None:
            symmetric_a = bool(np.array_equal(a, a.T))
        if q == p and q > 1 and symmetric_a and np.array_equal(L, b.T):
            # B^T A^-1 B with A symmetric is symmetric: one rational per pair of entries
            o = np.empty((q, p), dtype=object)
            for i, t in enumerate(rows):
                o[i, i:] = [fmpq(P[t * p + j], dens[t]) for j in range(i, p)]
                o[i + 1:, i] = o[i, i + 1:]
        else:
            o = np.fromiter((fmpq(P[t * p + j], dens[t]) for t in rows for j in range(p)),
                            dtype=object, count=q * p).reshape(q, p)
        out.append(o)
        start += q
    return out


def _to_float(v) -> float:
    from .exact import to_float

    return to_float(v)


#: IEEE doubles (numpy float64).
FLOAT: Numbers = _Floats()
#: Exact rationals (python-flint fmpq in numpy object arrays).
EXACT: Numbers = _Rationals()
#: Rigorous balls at 128 bits (python-flint arb in numpy object arrays).
BALL: Numbers = _Balls(128)
#: Exact values and balls mixed (:mod:`ncopt.lcp.balls`, the rigorous evaluation).
RIGOROUS: Numbers = _Rigorous()


def balls(prec: int) -> Numbers:
    """Arb balls at ``prec`` bits (:data:`BALL` is ``balls(128)``): for decisions that
    raise the precision until a sign is decided."""
    return BALL if int(prec) == BALL.prec else _Balls(int(prec))
