"""Rigorous evaluation of a CasADi expression graph: exact rationals, or balls that enclose.

A scene's mapping is a CasADi SX :class:`casadi.Function` of its parameters; evaluated
in doubles, every operation rounds, so a decision taken on the result (a sign, a
threshold) may be about a slightly different mechanism.  This module interprets the
Function's *instruction list* (``f.n_instructions()``, ``f.instruction_id(k)``,
``f.instruction_input(k)``, ``f.instruction_output(k)``, ``f.instruction_constant(k)``)
on two kinds of numbers, so that every value it returns is either the exact value of
the graph at the given inputs or a ball that provably contains it.

The numbers
-----------
* **Exact** (``flint.fmpq``): every input float is its exact binary value
  (``x.as_integer_ratio()``; ``0.1`` is 3602879701896397 / 2**55), as are ints,
  :class:`fractions.Fraction` and fmpq, and so is every float constant of the graph.
  Rational operations on exact operands stay exact: + - * /, neg, sq, twice, inv, integer
  powers, fabs, sign, copysign, fmin, fmax, floor, ceil, fmod, remainder, comparisons,
  logic and ``if_else_zero``.  A square root (or a power with exponent m / 2**e) of a
  perfect square (power) stays exact, so a unit normal ``(0, 1) / |(0, 1)|`` is exact.
* **Balls** (``flint.arb``, midpoint and radius): a transcendental operation (sin, cos,
  tan, asin, acos, atan, atan2, exp, expm1, log, log1p, sqrt of a non-square, pow with a
  non-integer exponent, sinh, cosh, tanh, asinh, acosh, atanh, erf, erfinv, hypot) gives
  a ball computed by Arb at the working precision, which contains the true value (Arb's
  guarantee: every operation on balls contains the image of every point of its
  operands).  Mixed exact / ball operands give a ball.  A ball of radius 0 is an exact
  dyadic value and becomes an fmpq again (``cos(0) = 1``, ``sqrt(4) = 2`` exactly).
  Inputs may also be balls (an enclosure of a parameter).

Decisions
---------
Operations whose *value* depends discontinuously on a sign -- sign, copysign,
comparisons, logic, ``if_else_zero``, floor, ceil, fmod, remainder, atan2 near its cut,
division and inversion, the edge of a function's domain -- decide that sign exactly on
exact operands and on the ball otherwise; a ball that contains zero (or the
comparison point, or the domain's edge) raises :class:`ncopt.errors.UndecidedError`
(the operation, its operands, the precision).  Continuous operations never decide:
``fabs``, ``fmin``, ``fmax`` of a ball containing the switch point give the enclosing
ball.  An operation undefined at exact values (a division by an exact zero, the square
root of a negative number, ``atan2(0, 0)``, a NaN or infinite constant) raises
:class:`ncopt.errors.EvaluationError`, never an inf or a NaN.  Like CasADi's own
virtual machine, the interpreter evaluates both branches of an ``if_else``: a failure
in the branch that is not taken is discarded, one that reaches an output is raised.
Exact rationals have no signed zero: ``copysign(x, -0.0)`` is ``|x|``.

How precision is raised
-----------------------
:func:`evaluate` runs :func:`interpret` at 64 bits, then 128, 256, ... up to
``max_prec``, until every non-exact output entry has the requested relative accuracy
(radius <= 2**-accuracy * |midpoint|).  An undecided sign (an UndecidedError) is retried
at the next precision and raised at ``max_prec``.  An output ball that contains zero
never has a relative accuracy: it is what a mathematically zero entry that the graph
does not show as zero (``x - x`` on balls, ``sin(t)**2 + cos(t)**2 - 1``) looks like, and
unless ``stable_zeros=False`` the precision stops rising once every entry that lacks
the accuracy has contained zero at three successive precisions while shrinking: those
entries are reported as ``unresolved`` (their sign undecided), not guessed.

For URDF scenes the data are Pinocchio's floats: exact from there.  Pinocchio computes
the mass matrix, Jacobians and velocity terms in doubles and :mod:`ncopt.mechanics.urdf` makes
them float constants of the scene's Function; this module takes each constant as its
exact binary value, so the friction coefficients and loads (the symbolic parameters)
enter exactly and the contact space of a URDF scene is exact (all fmpq).

Modules: the numbers, their decisions, float views, generic linear algebra and
:func:`~ncopt.lcp.balls.refine` are in :mod:`ncopt.lcp.balls`; the operations in
:mod:`ncopt.mechanics.rigorous_ops`; the contact-space reduction on these values in
:mod:`ncopt.mechanics.rigorous_reduction`.

References
----------
F. Johansson, "Arb: efficient arbitrary-precision midpoint-radius interval arithmetic",
IEEE Trans. Computers 66 (2017); CasADi's SX virtual machine (``casadi.OP_*``).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import EvaluationError, ProblemError, UndecidedError
from ..lcp.balls import (
    ACCURACY,
    MAX_PREC,
    START_PREC,
    all_exact,
    decide_sign,
    exact_value,
    is_exact,
    midpoints,
    radii,
    refine,
    working_precision,
)
from .rigorous_ops import operations

__all__ = ["Program", "program", "interpret", "Evaluation", "evaluate",
           # the numbers' helpers, from ncopt.lcp.balls, for one import
           "all_exact", "is_exact", "decide_sign", "midpoints", "radii", "refine"]


# -- the interpreter --------------------------------------------------------------------
_COMPUTE, _INPUT, _OUTPUT, _CONST = range(4)


@dataclass(frozen=True, eq=False)
class Program:
    """A CasADi SX Function's instruction list, compiled once for :func:`interpret`.

    Attributes
    ----------
    name : str
    work : int
        Size of the work vector (``f.sz_w()``).
    inputs, outputs : tuple of (name, shape, positions)
        Per input / output: its name, its (rows, cols) and the (row, col) of each
        structural nonzero, in CasADi's nonzero order (column-major).
    code : tuple
        ``(kind, slot, a, b, payload)`` per instruction.  OP_INPUT encodes
        ``instruction_input = [input index, nonzero]`` and OP_OUTPUT
        ``instruction_output = [output index, nonzero]``; every other operation writes
        work slot ``instruction_output[0]`` from the slots ``instruction_input``.
    """

    name: str
    work: int
    inputs: tuple
    outputs: tuple
    code: tuple

    @classmethod
    def of(cls, function) -> Program:
        """Compile ``function`` (an SX Function; an MX one is expanded first)."""
        import casadi as ca

        if not isinstance(function, ca.Function):
            raise ProblemError(f"function must be a casadi.Function, got "
                               f"{type(function).__name__}")
        if not function.is_a("SXFunction"):
            try:
                function = function.expand()
            except RuntimeError as exc:
                raise EvaluationError(f"function {function.name()!r} is not an SX Function "
                                      f"and does not expand to one: {exc}") from None
        ops = operations()
        names = {getattr(ca, n): n for n in dir(ca) if n.startswith("OP_")}
        from flint import fmpq

        code = []
        for k in range(function.n_instructions()):
            op = function.instruction_id(k)
            arg = tuple(function.instruction_input(k))
            res = tuple(function.instruction_output(k))
            if op == ca.OP_INPUT:
                code.append((_INPUT, res[0], arg[0], arg[1], None))
            elif op == ca.OP_OUTPUT:
                code.append((_OUTPUT, arg[0], res[0], res[1], None))
            elif op == ca.OP_CONST:
                c = float(function.instruction_constant(k))
                value = fmpq(*c.as_integer_ratio()) if math.isfinite(c) else EvaluationError(
                    f"the constant {c!r} of {function.name()!r} is not a real number",
                    operation="const", values=(c,))
                code.append((_CONST, res[0], -1, -1, value))
            elif op in ops:
                name, fn = ops[op]
                code.append((_COMPUTE, res[0], arg[0], arg[1] if len(arg) > 1 else -1,
                             (name, fn)))
            else:
                supported = ", ".join(sorted(n for n, _ in ops.values()))
                raise EvaluationError(
                    f"instruction {k} of {function.name()!r} is {names.get(op, op)}, which "
                    f"ncopt.mechanics.rigorous does not interpret (supported: {supported})",
                    operation=names.get(op, str(op)))

        def layout(sp, name):
            rows, cols = sp.get_triplet()
            return (name, (sp.size1(), sp.size2()), tuple(zip(rows, cols, strict=True)))

        return cls(name=function.name(), work=int(function.sz_w()),
                   inputs=tuple(layout(function.sparsity_in(i), function.name_in(i))
                                for i in range(function.n_in())),
                   outputs=tuple(layout(function.sparsity_out(i), function.name_out(i))
                                 for i in range(function.n_out())),
                   code=tuple(code))


@functools.lru_cache(maxsize=64)
def program(function) -> Program:
    """:meth:`Program.of`, cached for the last 64 Functions (by identity)."""
    return Program.of(function)


def _read_inputs(prog: Program, inputs) -> list[list]:
    n = len(prog.inputs)
    if n == 1 and not (isinstance(inputs, list | tuple) and len(inputs) == 1):
        inputs = [inputs]  # the one input, given directly
    if not isinstance(inputs, Sequence | np.ndarray) or len(inputs) != n:
        raise ProblemError(f"inputs must give the {n} inputs of {prog.name!r} "
                           f"({', '.join(p[0] for p in prog.inputs)}), got "
                           f"{len(inputs) if hasattr(inputs, '__len__') else inputs!r}")
    out = []
    for (name, (r, c), positions), value in zip(prog.inputs, inputs, strict=True):
        if hasattr(value, "full"):  # a CasADi DM
            value = value.full()
        a = np.array(value, dtype=object)
        if a.ndim <= 1 and a.size == r * c:
            a = a.reshape((r, c), order="F")  # CasADi's column-major order
        if a.shape != (r, c):
            raise ProblemError(f"input {name!r} of {prog.name!r} must have shape {(r, c)} "
                               f"(or {r * c} entries), got shape {a.shape}")
        out.append([exact_value(a[i, j], f"input {name!r} entry ({i}, {j})")
                    for i, j in positions])
    return out


def interpret(function, inputs, *, prec: int = START_PREC) -> tuple[np.ndarray, ...]:
    """Evaluate a CasADi SX Function once, exactly or in balls at ``prec`` bits.

    Parameters
    ----------
    function : casadi.Function or Program
    inputs : sequence
        One value per input of the Function (a lone input may be given directly):
        a scalar, a flat sequence in column-major order or an array of the input's
        shape; entries are floats (their exact binary value), ints, Fractions, fmpq or
        arb balls.
    prec : int
        Working precision of the balls, in bits.

    Returns
    -------
    tuple of (rows, cols) object ndarrays
        One per output, dense (structural zeros are exact zeros), of fmpq (exact) and
        arb (enclosures) entries; read-only.

    Raises
    ------
    UndecidedError
        A sign that an output depends on is not decided at ``prec``.
    EvaluationError
        An output is undefined at these values (see the module notes), or the Function
        uses an operation this interpreter does not know.
    ProblemError
        Inputs of the wrong number or shape, or not finite real numbers.
    """
    from flint import fmpq

    prog = function if isinstance(function, Program) else program(function)
    values = _read_inputs(prog, inputs)
    outs = [np.full(shape, fmpq(0), dtype=object) for _, shape, _ in prog.outputs]
    w = [None] * prog.work
    failed: dict[int, tuple[int, EvaluationError]] = {}
    with working_precision(prec):
        for k, (kind, slot, a, b, payload) in enumerate(prog.code):
            if kind == _COMPUTE:
                name, fn = payload
                if failed and (a in failed or b in failed):
                    bad = failed.get(a) or failed[b]
                    if name == "if_else_zero" and a not in failed:
                        try:  # a branch that is not taken may fail
                            if fn(w[a], fmpq(1)) == 0:  # the condition alone
                                w[slot] = fmpq(0)
                                failed.pop(slot, None)
                                continue
                        except EvaluationError as exc:
                            bad = (k, exc)
                    failed[slot] = bad
                    continue
                try:
                    w[slot] = fn(w[a]) if b < 0 else fn(w[a], w[b])
                except EvaluationError as exc:
                    failed[slot] = (k, exc)
                    continue
            elif kind == _INPUT:
                w[slot] = values[a][b]
            elif kind == _CONST:
                if isinstance(payload, EvaluationError):
                    failed[slot] = (k, payload)
                    continue
                w[slot] = payload
            else:  # output a, nonzero b from work slot `slot`
                name, _, positions = prog.outputs[a]
                if slot in failed:
                    _raise_at_output(prog, name, positions[b], *failed[slot], prec)
                outs[a][positions[b]] = w[slot]
                continue
            if failed:
                failed.pop(slot, None)
    for o in outs:
        o.flags.writeable = False
    return tuple(outs)


def _raise_at_output(prog, output, where, k, exc, prec):
    cls = type(exc)
    precision = exc.precision if exc.precision is not None else (
        prec if isinstance(exc, UndecidedError) else None)
    raise cls(f"{prog.name!r} output {output!r} entry {tuple(int(i) for i in where)}: {exc} "
              f"(instruction {k})", operation=exc.operation, values=exc.values,
              precision=precision) from exc


@dataclass(frozen=True, eq=False)
class Evaluation:
    """Every output of a Function (or of a reduction), exact or enclosed.

    Attributes
    ----------
    names : tuple of str
    values : tuple of (rows, cols) object ndarrays, read-only
        fmpq (exact) and arb (enclosing balls) entries.
    precision : int
        Working precision (bits) of the pass that gave ``values``.
    precisions : tuple of int
        Every precision tried.
    accuracy : int
        The relative accuracy (bits) that was asked.
    """

    names: tuple[str, ...]
    values: tuple[np.ndarray, ...]
    precision: int
    precisions: tuple[int, ...]
    accuracy: int

    def __getitem__(self, key) -> np.ndarray:
        """An output by name or index."""
        if isinstance(key, str):
            if key not in self.names:
                raise KeyError(f"no output named {key!r}; outputs: {', '.join(self.names)}")
            key = self.names.index(key)
        return self.values[key]

    @property
    def exact(self) -> tuple[np.ndarray, ...]:
        """Per output, a bool array: True where the entry is exact."""
        return tuple(np.vectorize(is_exact, otypes=[bool])(v) if v.size else
                     np.zeros(v.shape, bool) for v in self.values)

    @property
    def all_exact(self) -> bool:
        return all_exact(self.values)

    @property
    def unresolved(self) -> tuple[np.ndarray, ...]:
        """Per output, True where a ball lacks the accuracy (e.g. a ball around zero)."""
        def bad(x):
            return not is_exact(x) and x.rel_accuracy_bits() < self.accuracy
        return tuple(np.vectorize(bad, otypes=[bool])(v) if v.size else
                     np.zeros(v.shape, bool) for v in self.values)

    def midpoints(self) -> tuple[np.ndarray, ...]:
        """Per output, the nearest floats (:func:`midpoints`)."""
        return tuple(midpoints(v) for v in self.values)

    def radii(self) -> tuple[np.ndarray, ...]:
        """Per output, float radii about :meth:`midpoints` that enclose (:func:`radii`)."""
        return tuple(radii(v) for v in self.values)


def evaluate(function, inputs, *, accuracy: int = ACCURACY, prec: int = START_PREC,
             max_prec: int = MAX_PREC, stable_zeros: bool = True) -> Evaluation:
    """Every output of a CasADi SX Function, exact where possible, else to ``accuracy``.

    Runs :func:`interpret` at rising precision (:func:`refine`): 64, 128, 256, ...
    bits up to ``max_prec``, until every non-exact output entry has ``accuracy`` bits
    of relative accuracy (or is a stable ball around zero, see :func:`refine`).

    Parameters
    ----------
    function : casadi.Function (SX, or MX that expands) or Program
    inputs
        As for :func:`interpret`: one value per input (floats are exact binary values).
    accuracy : int
        Relative accuracy in bits of every non-exact entry (default 53, a double's).
    prec, max_prec : int
        First and highest working precision, in bits.
    stable_zeros : bool
        See :func:`refine`.

    Returns
    -------
    Evaluation
        Outputs by name (``ev["C"]``), which entries are exact, which are unresolved,
        float midpoints and radii.

    Raises
    ------
    UndecidedError
        A sign an output depends on is not decided even at ``max_prec``.
    EvaluationError, ProblemError
        See :func:`interpret`.

    Examples
    --------
    >>> import casadi as ca
    >>> x = ca.SX.sym("x")
    >>> f = ca.Function("f", [x], [x * 0.1, ca.cos(x - 0.5), ca.sqrt(x * x)])
    >>> ev = evaluate(f, [0.5])
    >>> ev.values[0][0, 0], ev.values[1][0, 0], ev.values[2][0, 0], ev.all_exact
    (3602879701896397/72057594037927936, 1, 1/2, True)
    """
    prog = function if isinstance(function, Program) else program(function)
    _read_inputs(prog, inputs)  # bad inputs fail once, before any precision is tried

    def compute(p):
        return interpret(prog, inputs, prec=p), None

    values, _, tried = refine(compute, accuracy=accuracy, prec=prec, max_prec=max_prec,
                              stable_zeros=stable_zeros)
    return Evaluation(names=tuple(o[0] for o in prog.outputs), values=values,
                      precision=tried[-1], precisions=tried, accuracy=accuracy)
