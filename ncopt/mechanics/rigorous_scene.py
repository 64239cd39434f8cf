"""A scene's mechanics at the exact values of its parameters (issue 19).

A scene's contact problem is computed in floating point from the parameters, so at a
threshold a decision taken on it can be about a slightly different mechanism (``-3 mu``
rounds before any exact arithmetic).  :class:`ExactMechanics` evaluates the scene's
CasADi mechanics Function (:meth:`ncopt.Scene.mechanics_function`) with
:func:`ncopt.mechanics.rigorous.evaluate` at the parameters given, each float taken as its
exact binary value:

* where the expression graph is rational (+ - * /, integer powers, square roots of
  squares, ``cos(0)``), every entry is an exact rational (fmpq): the mechanics *are*
  exact and every decision ncopt takes on them is a proof for the parameters given;
* where it is not (sin, cos, sqrt of a non-square), the entries are Arb balls that
  provably contain the true values, computed to a requested relative accuracy.  The
  exact-rational path of the solvers then runs on the balls' midpoints (a mechanism
  within ``2**-accuracy`` of the true one), and the decisions that make an answer
  confident are confirmed on the balls (:mod:`ncopt.mechanics.rigorous_decisions`), with
  the precision raised as needed; what cannot be confirmed is reported undecided.

For URDF scenes the data are Pinocchio's floats (its mass matrix, Jacobians and
velocity terms are float constants of the Function): exact from there; the friction
coefficients and loads, symbolic parameters, enter exactly.

The values are computed on first use (the float path never pays for them) and cached
per accuracy; the object pickles as the serialized CasADi Function and the inputs.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from ..lcp.balls import exact_of_ball, is_exact, working_precision
from ..lcp.exact import fmpq_of, to_fraction
from .reduction import MECHANICS_OUTPUTS

__all__ = ["ExactMechanics", "EXACT_KEYS", "MIDPOINT_ACCURACY", "inexact_entry",
           "with_exact_signs", "magnitude", "mu_sign_function"]

#: The mechanics entries the reduction uses (the others are the state and the checks).
EXACT_KEYS = ("C", "h", "Q", "J", "Jdot_qdot", "T", "mu", "Tdot_qdot")
#: Relative accuracy (bits) of the balls whose midpoints stand for enclosed entries.
MIDPOINT_ACCURACY = 128


class ExactMechanics:
    """The mechanics Function of a scene and the parameter values it is evaluated at.

    Parameters
    ----------
    function : casadi.Function
        ``p -> (C, h, Q, J, Jdot_qdot, T, slip, gap, gap_rate, mu, q, qdot[, Tdot_qdot])``
        (:data:`ncopt.mechanics.reduction.MECHANICS_OUTPUTS`).
    inputs : sequence of float
        The parameter vector (each float is its exact binary value).
    forces : sequence of Fraction, optional
        Applied generalized forces Q that replace the Function's (exact rationals:
        :meth:`ncopt.ContactProblem.with_forces`); None: the Function's Q.
    """

    def __init__(self, function, inputs, forces=None):
        self._function = function
        self._serial = None
        # floats are their exact binary values; rationals (Fraction) stay exact
        self.inputs = tuple(v if isinstance(v, Fraction) else float(v) for v in np.ravel(inputs))
        self.forces = None if forces is None else tuple(to_fraction(v) for v in forces)
        self._cache: dict = {}

    def __getstate__(self):
        return {"serial": self._serial or self._function.serialize(), "inputs": self.inputs,
                "forces": self.forces}

    def __setstate__(self, state):
        self._function, self._serial = None, state["serial"]
        self.inputs, self._cache = state["inputs"], {}
        self.forces = state.get("forces")

    def with_forces(self, forces) -> ExactMechanics:
        """The same mechanics with the applied forces Q replaced by ``forces`` (floats are
        their exact binary values, Fractions stay exact): the rest of the instant -- mass
        matrix, Jacobians, friction -- keeps its exact values."""
        out = ExactMechanics(self._function, self.inputs, forces)
        out._serial = self._serial
        if "program" in self._cache:  # the graph is the same: compile it once
            out._cache["program"] = self._cache["program"]
        return out

    @property
    def function(self):
        if self._function is None:
            import casadi as ca

            self._function = ca.Function.deserialize(self._serial)
        return self._function

    def _program(self):
        if "program" not in self._cache:
            from .rigorous import program

            self._cache["program"] = program(self.function)
        return self._cache["program"]

    def values(self, accuracy: int = MIDPOINT_ACCURACY) -> dict:
        """The mechanics by name (:data:`EXACT_KEYS`), object arrays of fmpq (exact) and
        arb balls of relative accuracy ``accuracy`` bits (or balls about zero that stay
        there, see :func:`ncopt.mechanics.rigorous.evaluate`).  Raises
        :class:`~ncopt.errors.UndecidedError` when a sign the graph takes is undecided."""
        key = ("values", int(accuracy))
        if key not in self._cache:
            from .rigorous import evaluate

            ev = evaluate(self._program(), [list(self.inputs)], accuracy=int(accuracy),
                          max_prec=max(1024, 4 * int(accuracy)))
            names = MECHANICS_OUTPUTS[:len(ev.values)]
            out = {}
            for name, arr in zip(names, ev.values, strict=True):
                if name in EXACT_KEYS:
                    out[name] = arr.reshape(-1) if arr.shape[1] == 1 and name not in (
                        "C", "J", "T") else arr
            if self.forces is not None:  # (exact rationals: no ball, no accuracy)
                out["Q"] = np.array([fmpq_of(v) for v in self.forces], dtype=object)
            out["_precision"] = ev.precision
            self._cache[key] = out
        return self._cache[key]

    @property
    def failure(self) -> str | None:
        """Why the graph has no rigorous value at these inputs (a NaN constant or an
        undefined operation that reaches an output, e.g. the slip direction of a frame
        at rest), or None.  The problem's data are then its floats."""
        if "failure" not in self._cache:
            from ..errors import EvaluationError, UndecidedError

            try:
                self.values()
                self._cache["failure"] = None
            except (EvaluationError, UndecidedError) as exc:
                self._cache["failure"] = str(exc)
        return self._cache["failure"]

    @property
    def exact(self) -> bool:
        """Every entry the reduction uses is an exact rational (a rational graph)."""
        if "exact" not in self._cache:
            vals = self.values()
            self._cache["exact"] = all(is_exact(v) for k in EXACT_KEYS if k in vals
                                       for v in np.ravel(vals[k]))
        return self._cache["exact"]

    def rationals(self) -> dict:
        """The entries as fmpq: exact values, and for balls their midpoints (see the
        module notes: decisions on these are confirmed on the balls)."""
        if "rationals" not in self._cache:
            vals = self.values()
            self._cache["rationals"] = {k: _midpoints(v) for k, v in vals.items()
                                        if k in EXACT_KEYS}
        return self._cache["rationals"]

    def mechanics_in(self, numbers, floats) -> dict:
        """The mechanics in a number type of :mod:`ncopt.lcp.arithmetic` (not FLOAT), as
        :meth:`ncopt.ContactProblem.mechanics_in` returns them: EXACT gets
        :meth:`rationals`, a ball type :meth:`balls` at its precision, RIGOROUS the
        values; ``floats`` (the problem's float mechanics) give the slips' signs."""
        vals = self.rationals() if numbers.exact else (
            self.balls(numbers.prec) if hasattr(numbers, "prec") else self.values())
        out = {key: numbers.array(vals[key]) if key in vals else numbers.array(floats[key])
               for key in EXACT_KEYS}
        out["C"] = (out["C"] + out["C"].T) / 2
        # mu_j sign(v_j) of the sliding contacts: the exact mu, the float slip's sign
        out["d"] = out["mu"] * numbers.array(np.sign(np.diag(floats["D"])))
        return out

    def balls(self, prec: int) -> dict:
        """The entries as arb balls at working precision ``prec`` (enclosures)."""
        key = ("balls", int(prec))
        if key not in self._cache:
            import flint

            vals = self.values(max(int(prec), 64))
            with working_precision(prec):
                self._cache[key] = {
                    k: np.vectorize(lambda x: x if not is_exact(x) else flint.arb(x),
                                    otypes=[object])(v) if v.size else v.astype(object)
                    for k, v in vals.items() if k in EXACT_KEYS}
        return self._cache[key]


def inexact_entry(function, inputs, floats) -> int | None:
    """The index of the first flat output entry of ``function`` (a CasADi Function of
    the parameter vector) whose exact value at ``inputs`` is not the float ``floats[i]``
    (an Arb ball, or another rational), or None when every entry is its float."""
    from fractions import Fraction as Fr

    from ..errors import EvaluationError, UndecidedError
    from .rigorous import evaluate, program

    try:
        ev = evaluate(program(function), [list(inputs)], accuracy=64)
    except (EvaluationError, UndecidedError):
        return 0
    flat = [x for arr in ev.values for x in np.ravel(arr, order="F")]
    for i, (x, f) in enumerate(zip(flat, np.ravel(floats), strict=True)):
        if not is_exact(x) or Fr(int(x.p), int(x.q)) != Fr(float(f)):
            return i
    return None


def mu_sign_function(name: str, parameters, mu):
    """p -> the friction coefficients (a CasADi Function of the parameter vector) when one
    is an expression whose float may round or underflow across zero, for
    :func:`with_exact_signs`; None when each is a parameter or a constant (exact floats)."""
    import casadi as ca

    mu = ca.SX(mu)
    if all(mu[i].is_symbolic() or mu[i].is_constant() for i in range(mu.numel())):
        return None
    return ca.Function(f"{name}_mu", [parameters.vector()], [mu])


def with_exact_signs(function, inputs, floats, names) -> np.ndarray:
    """The friction coefficients ``floats`` (one per contact, the float values of
    ``function``, a CasADi Function of the parameter vector), checked against the signs
    of their exact values at ``inputs``: a coefficient decides whether a contact at rest
    sticks (mu > 0) or is frictionless, so that sign is the exact one, never that of a
    float that underflowed (``a * b`` with a = b = 1e-200 is exactly 1e-400 > 0, its
    float 0) or whose rounding crossed zero.

    An exact 0 gives 0.0 (the float of an exact zero may be a rounding residue), an
    exact positive value whose float is not positive its nearest float; a sign the
    evaluation does not decide (a ball about zero) keeps the float.

    Raises
    ------
    SceneError
        A coefficient that is exactly positive but below the float range (the contact
        has friction, but no float represents it: the float fast path and the exact data
        would be different mechanisms), or exactly negative while its float is not
        (naming the contact and the exact value).
    """
    from ..errors import EvaluationError, SceneError, UndecidedError
    from ..lcp.balls import decide_sign, midpoints
    from .rigorous import evaluate, program

    floats = np.array(floats, dtype=float).reshape(-1)
    try:
        (values,) = evaluate(program(function), [list(inputs)], accuracy=64).values
    except (EvaluationError, UndecidedError):
        return floats  # no rigorous value: the floats are the data (exactness "floats")
    out = floats.copy()
    for j, x in enumerate(np.ravel(values)):
        try:
            sign = decide_sign(x)
        except UndecidedError:
            continue
        nearest = float(midpoints([x])[0])
        if sign == 0:
            out[j] = 0.0
        elif sign < 0 and not floats[j] < 0:
            raise SceneError(f"contact {names[j]!r}: friction coefficient mu must be "
                             f"non-negative; it is exactly {magnitude(x)} < 0 (its float "
                             f"{float(floats[j])!r} lost the sign)")
        elif sign > 0 and nearest == 0:
            raise SceneError(f"contact {names[j]!r}: friction coefficient mu is exactly "
                             f"{magnitude(x)} > 0, below the float range (the smallest "
                             "positive float is ~4.9e-324; its float is "
                             f"{float(floats[j])!r}): ncopt cannot represent this "
                             "friction; give a coefficient a float represents (0 for a "
                             "frictionless contact)")
        elif sign > 0 and not floats[j] > 0:
            out[j] = nearest
    return out


def magnitude(x) -> str:
    """An exact rational or a ball in 6 significant digits, whatever its exponent
    (``1e-400`` is not a float: ``float()`` would print 0)."""
    import decimal

    if not is_exact(x):
        return x.str(6, radius=False)
    with decimal.localcontext() as ctx:
        ctx.prec = 6
        return format(decimal.Decimal(int(x.p)) / decimal.Decimal(int(x.q)), ".6g")


def _midpoints(a: np.ndarray) -> np.ndarray:
    out = np.empty(a.shape, dtype=object)
    for idx, x in np.ndenumerate(a):
        out[idx] = x if is_exact(x) else exact_of_ball(x.mid())
    return out
