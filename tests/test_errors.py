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
            if name == "TypeError" and path.name == "lazy.py":
                continue  # assembler(): the TypeError of a constructor called wrongly
            if not any(a in text for a in ALLOWED):
                bad.append(f"{path.relative_to(PACKAGE)}:{line}: {name}({text!r})")
    assert not bad, "\n".join(bad)


# -- every option of the analyses, the studies and the command line: OptionError ----------
KLEIN = PACKAGE.parent / "problems" / "painleve_klein.py"
AT_REST = PACKAGE.parent / "problems" / "rod_at_rest.py"


def _klein():
    return ncopt.load_scene(KLEIN)


def _cli(*argv):
    """A command as ``ncopt`` runs it, but with its exception left to the caller (main
    prints it on one line and returns 2, which hides the class)."""
    from ncopt._common.deadline import Deadline
    from ncopt.cli import COMMANDS, build_parser

    args = build_parser().parse_args([str(a) for a in argv])
    args.deadline = Deadline(None)
    return COMMANDS[args.command][1](args)


def _schur_tree(**kwargs):
    from ncopt.analysis.certificates.exhaustive import SchurTree

    rows = kwargs.pop("rows", [[1]])
    return SchurTree(rows, **kwargs)


def _sweep(**kwargs):
    return ncopt.sweep(kwargs.pop("scene", KLEIN), **{"grid": {"mu1": [0.5]}, **kwargs})


def _analyze(target, **kwargs):
    from ncopt.studies.report import analyze

    return analyze(target, **kwargs)


def _from_contact_space():
    import casadi as ca

    P = ncopt.Parameters({"c": 1.0})
    return ncopt.Scene.from_contact_space(name="s", parameters=P, G=ca.SX(1.0), H=0.0,
                                          c=P["c"], kinds=["unilateral"])


def _with_a_file(tmp_path, name="file"):
    path = tmp_path / name
    path.write_text("")
    return path


#: (id, call(tmp_path), the start of the message (or a function of tmp_path giving it):
#: it names the argument, and where the allowed values are few, lists them)
OPTION_CASES = [
    ("exhaustive_engine", lambda t: _schur_tree(engine="fast"),
     "engine must be one of 'auto', 'numpy', 'compiled', got 'fast'"),
    ("exhaustive_pairs", lambda t: _schur_tree(rows=np.eye(63, dtype=int).tolist()),
     "method='exhaustive' decides at most 62 pairs (2^62 principal minors), got k = 63"),
    ("vary_type", lambda t: ncopt.adversarial_loads(_klein().problem(), vary=[1, 2]),
     "vary must be None, load parameter names or a LoadFamily, got [1, 2]"),
    ("vary_unknown", lambda t: ncopt.adversarial_loads(_klein().problem(), vary=("Z",)),
     "vary names 'Z', which is not a load parameter of this problem (load parameters: X, Y, M)"),
    ("vary_empty", lambda t: ncopt.adversarial_loads(_klein().problem(), vary=()),
     "vary must name at least one load parameter (load parameters: X, Y, M)"),
    ("vary_of_an_lcp", lambda t: ncopt.adversarial_loads(ncopt.LCP(-np.eye(2), [1.0, 1.0]),
                                                         vary=("Y",)),
     "vary names load parameters, which only a ContactProblem has"),
    ("vary_family_size", lambda t: ncopt.adversarial_loads(
        ncopt.LCP(-np.eye(2), [1.0, 1.0]), vary=ncopt.LoadFamily([0.0], [[1.0]])),
     "vary: the family's q0 must have 2 entries for this problem"),
    ("vary_sticking", lambda t: ncopt.adversarial_loads(
        ncopt.load_scene(AT_REST).problem(theta=1.1, mu=2.0), vary=("g",)),
     "vary must be None for a problem with sticking contacts"),
    ("search_cells", lambda t: ncopt.adversarial_loads(ncopt.LCP(-np.eye(4), np.ones(4)),
                                                       search="cells", max_cells=3),
     "search='cells' cannot be used here: "),
    ("report_grid_type", lambda t: _analyze(_klein().problem(), grid=["mu1"]),
     "grid must be None or a mapping of one or two parameter names to values, got list"),
    ("report_grid_scene", lambda t: _analyze(_klein().problem(), grid={"mu1": [1.0]}),
     "grid needs the scene the problem came from (scene=...)"),
    ("report_grid_lcp", lambda t: _analyze(ncopt.LCP([[1.0]], [1.0]), grid={"mu1": [1.0]},
                                           scene=_klein()),
     "grid needs a contact problem from a scene, not an LCP"),
    ("report_grid_size", lambda t: _analyze(_klein().problem(), scene=_klein(),
                                            grid={"mu1": [1.0], "mu2": [1.0], "phi": [1.0]}),
     "grid must name one or two parameters for a region map, got 3 (mu1, mu2, phi)"),
    ("sweep_grid_empty", lambda t: _sweep(grid={}),
     "grid must be a non-empty mapping of parameter names to values"),
    ("sweep_grid_name", lambda t: _sweep(grid={"nu": [1.0]}),
     "grid names unknown parameter 'nu'; this scene's parameters are l, k, phi, mu1, mu2"),
    ("sweep_grid_values", lambda t: _sweep(grid={"mu1": {"a": 1}}),
     "grid['mu1'] must be a number or a 1-D sequence of numbers, got dict"),
    ("sweep_grid_nan", lambda t: _sweep(grid={"mu1": [np.nan]}),
     "grid['mu1'] has a NaN entry at index 0"),
    ("sweep_grid_none", lambda t: _sweep(grid={"mu1": []}),
     "grid['mu1'] must have at least one value"),
    ("sweep_fixed_type", lambda t: _sweep(fixed=[("Y", 1.0)]),
     "fixed must be None or a mapping of parameter names to values, got list"),
    ("sweep_fixed_twice", lambda t: _sweep(fixed={"mu1": 1.0}),
     "fixed names 'mu1', which is also in grid"),
    ("sweep_executor_type", lambda t: _sweep(executor="pool"),
     "executor must be None or a concurrent.futures.Executor, got str"),
    ("sweep_executor_scene", lambda t: _sweep(
        scene=_from_contact_space(), grid={"c": [1.0]}, what="solve",
        executor=__import__("concurrent.futures").futures.ThreadPoolExecutor(1)),
     "executor needs a scene loaded from a file (ncopt.load_scene)"),
    ("sweep_checkpoint_type", lambda t: _sweep(checkpoint=3),
     "checkpoint must be None or a directory path, got int"),
    ("sweep_checkpoint_file", lambda t: _sweep(checkpoint=_with_a_file(t)),
     lambda t: f"checkpoint {str(t / 'file')!r} exists and is not a directory"),
    ("cli_grid_form", lambda t: _cli("sweep", KLEIN, "--grid", "mu1=0:1", "--out", t / "s.nc"),
     "--grid 'mu1=0:1': expected NAME=LO:HI:N (N values from LO to HI) or NAME=V1,V2,..."),
    ("cli_grid_twice", lambda t: _cli("sweep", KLEIN, "--grid", "mu1=0:1:2", "--grid",
                                      "mu1=1,2", "--out", t / "s.nc"),
     "--grid mu1 is given twice"),
    ("cli_grid_n", lambda t: _cli("sweep", KLEIN, "--grid", "mu1=0:1:0", "--out", t / "s.nc"),
     "--grid 'mu1=0:1:0': N must be at least 1"),
    ("cli_grid_value", lambda t: _cli("sweep", KLEIN, "--grid", "mu1=0,x", "--out",
                                      t / "s.nc"),
     "--grid 'mu1=0,x': --grid mu1 must be a real number, got 'x'"),
    ("cli_grid_plot", lambda t: _cli("sweep", KLEIN, "--grid", "mu1=1,2", "--grid", "mu2=1,2",
                                     "--grid", "phi=0.5,0.6", "--out", t / "s.nc", "--plot",
                                     t / "s.png"),
     "--plot draws a region map over 1 or 2 parameters; --grid names 3 (mu1, mu2, phi)"),
    ("cli_analyze_grid", lambda t: _cli("analyze", KLEIN, "--grid", "mu1=1,2", "--grid",
                                        "mu2=1,2", "--grid", "phi=0.5,0.6"),
     "--grid names 3 parameters (mu1, mu2, phi); a region map has 1 or 2"),
    ("cli_analyze_grid_lcp", lambda t: _cli(
        "analyze", PACKAGE.parent / "tests" / "data" / "siconos" / "lcp_CPS_1.dat", "--grid",
        "a=0:1:2"),
     "--grid needs a scene module, not an LCP data file"),
    ("cli_vary_empty", lambda t: _cli("adversary", KLEIN, "--vary", ","),
     "--vary must name load parameters, comma-separated, got ','"),
    ("cli_vary_twice", lambda t: _cli("adversary", KLEIN, "--vary", "Y,Y"),
     "--vary names Y twice"),
    ("cli_set_form", lambda t: _cli("solve", KLEIN, "--set", "mu1"),
     "--set must look like name=value, got 'mu1'"),
    ("cli_set_twice", lambda t: _cli("solve", KLEIN, "--set", "mu1=1", "--set", "mu1=2"),
     "--set mu1 is given twice"),
    ("cli_set_on_lcp", lambda t: _cli(
        "solve", PACKAGE.parent / "tests" / "data" / "siconos" / "lcp_CPS_1.dat", "--set",
        "a=1"),
     "--option and --set apply to scene modules, not to LCP data files"),
    ("cli_interval", lambda t: _cli("threshold", KLEIN, "--parameter", "mu1", "--interval",
                                    "0-1"),
     "--interval must look like LOW:HIGH, got '0-1'"),
    ("cli_out_suffix", lambda t: _cli("sweep", KLEIN, "--grid", "mu1=1,2", "--out",
                                      t / "s.csv"),
     lambda t: f"--out {str(t / 's.csv')!r}: the sweep is written as netCDF"),
    ("cli_out_exists", lambda t: _cli("sweep", KLEIN, "--grid", "mu1=1,2", "--out",
                                      _with_a_file(t, "s.nc")),
     lambda t: f"--out {str(t / 's.nc')!r} exists; pass --overwrite to replace it"),
    ("cli_plot_format", lambda t: _cli("sweep", KLEIN, "--grid", "mu1=1,2", "--out", t / "s.nc",
                                       "--plot", t / "s.nope"),
     lambda t: f"--plot {str(t / 's.nope')!r}: the file name must end in one of "),
    ("cli_out_directory", lambda t: _cli("analyze", KLEIN, "--out", _with_a_file(t)),
     lambda t: f"--out {str(t / 'file')!r} exists and is not a directory"),
]


@pytest.mark.parametrize("call, message", [c[1:] for c in OPTION_CASES],
                         ids=[c[0] for c in OPTION_CASES])
def test_every_option_check_raises_option_error_naming_the_argument(tmp_path, call, message):
    """Each raised ProblemError, SceneError or a bare NcoptError before (the data were
    fine; the way of asking was not)."""
    with pytest.raises(ncopt.OptionError) as exc:
        call(tmp_path)
    message = message(tmp_path) if callable(message) else message
    assert str(exc.value).startswith(message), str(exc.value)
    assert isinstance(exc.value, ValueError) and not isinstance(exc.value, ncopt.ProblemError)
