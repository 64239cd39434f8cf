"""Errors: OptionError for a bad way of asking, ProblemError for bad data, and every
exception ncopt raises on purpose an NcoptError."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import ncopt
from ncopt import errors

PACKAGE = Path(ncopt.__file__).parent


def test_option_error_is_a_value_error_and_not_a_problem_error():
    assert issubclass(ncopt.OptionError, ncopt.NcoptError)
    assert issubclass(ncopt.OptionError, ValueError)
    assert not issubclass(ncopt.OptionError, ncopt.ProblemError)
    assert not issubclass(ncopt.ProblemError, ncopt.OptionError)


@pytest.mark.parametrize("call", [
    lambda: ncopt.solve(ncopt.LCP([[1.0]], [1.0]), time_limit=-1),
    lambda: ncopt.solve(ncopt.LCP([[1.0]], [1.0]), method="milp", engine="cplex"),
    lambda: ncopt.solve(ncopt.LCP([[1.0]], [1.0]), tolerance=1e-3),
    lambda: ncopt.solve(ncopt.LCP(np.eye(31), -np.ones(31)), method="enumerate"),
    lambda: ncopt.certify(ncopt.LCP([[1.0]], [1.0]), progress="yes"),
    lambda: ncopt.classify(ncopt.LCP([[1.0]], [1.0]), max_k=0),
    lambda: ncopt.load_bands(ncopt.load_scene(PACKAGE.parent / "problems" / "painleve_rod.py")
                             .problem(), "nope"),
], ids=["time_limit", "engine", "unknown", "max_k", "progress", "classify_max_k",
        "load_bands_parameter"])
def test_bad_options_raise_option_error(call):
    with pytest.raises(ncopt.OptionError):
        call()


def test_bad_data_raise_problem_error_not_option_error():
    with pytest.raises(ncopt.ProblemError) as exc:
        ncopt.LCP([[np.nan]], [1.0])
    assert not isinstance(exc.value, ncopt.OptionError)


def test_every_exception_class_of_ncopt_is_an_ncopt_error():
    from ncopt._common.deadline import TimeLimitReached

    for name in errors.__all__:
        assert issubclass(getattr(errors, name), ncopt.NcoptError), name
    assert issubclass(TimeLimitReached, ncopt.NcoptError)
    assert issubclass(errors.ContractViolation, AssertionError)


#: deliberate raises of builtin exceptions that never leave ncopt (caught a few lines
#: further) or follow a Python protocol (NotImplementedError of an abstract method, the
#: TypeError of a constructor called wrongly, KeyError of a lookup, a number type's
#: ZeroDivisionError, an internal invariant's AssertionError/ArithmeticError), by message
ALLOWED = {
    "N must be at least 1", "N must be a whole number",  # cli --grid: caught, re-raised
    "not a JSON object",  # sweeps checkpoint: caught and re-raised as an NcoptError
    "division by zero in a number field",
    "matrix is not singular", "failing set does not fail on re-examination",
    "exact arithmetic decides every sign",
}
BUILTINS = {"ValueError", "TypeError", "RuntimeError", "LookupError", "IndexError",
            "OSError", "Exception"}


def _raised(tree):
    for node in ast.walk(tree):
        if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call) \
                and isinstance(node.exc.func, ast.Name) and node.exc.func.id in BUILTINS:
            arg = node.exc.args[0] if node.exc.args else None
            text = arg.value if isinstance(arg, ast.Constant) else ast.unparse(arg or node.exc)
            yield node.exc.func.id, node.lineno, text


def test_ncopt_raises_its_own_errors_on_purpose():
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for name, line, text in _raised(ast.parse(path.read_text())):
            if name == "TypeError" and path.name == "results.py":
                continue  # assembler(): the TypeError of a constructor called wrongly
            if not any(a in text for a in ALLOWED):
                bad.append(f"{path.relative_to(PACKAGE)}:{line}: {name}({text!r})")
    assert not bad, "\n".join(bad)
