"""The problem view: its protocol, the criterion, the load space and the identification
flag (lcp/view.py), and the layering it makes possible (lcp never imports mechanics).

Load spaces derived here.  The block on an incline at alpha (a point mass m, coordinates
(x, y)): J = (-sin a, cos a), T = (cos a, sin a), no velocity terms; one sticking contact
gives the pairs (normal, t+, t-) and B = (c_N, c_T, 0) with (c_N, c_T) = Jf C^-1 (Q - h):
as Q ranges over R^2, (c_N, c_T) ranges over R^2 (Jf is a rotation), so the load space
has dimension 2 and its third (kappa) row vanishes.
"""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt import Criterion

ROOT = Path(ncopt.__file__).parent


@dataclasses.dataclass(frozen=True)
class Wrapped:
    """An outside object that is a problem through the protocol: problem_view()."""

    inner: object

    def problem_view(self):
        return dataclasses.replace(ncopt.as_problem(self.inner), source=self)


def _block(**params):
    return ncopt.load_scene(PROBLEMS / "block_incline.py").problem(**params)


def test_criterion_load_space_and_identification_of_each_kind():
    lcp = ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-1.0, 1.0])
    dm = ncopt.DefiningMapping(np.eye(2), [[2.0, 1.0], [1.0, 2.0]], [-1.0, 1.0])
    sliding = _block(v=1.0)
    sticking = _block()
    space = ncopt.ContactProblem.from_matrices([[2.0]], [[0.5]], [-1.0], "unilateral")
    for obj in (lcp, dm, space):
        v = ncopt.as_problem(obj)
        assert v.criterion is Criterion.P_MATRIX
        assert v.identify_by_physics is False and v.load_space is None
    v = ncopt.as_problem(sliding)
    assert v.criterion is Criterion.P_MATRIX and not v.identify_by_physics
    assert v.load_space.dimension == 1  # one pair (normal): every B is a load
    v = ncopt.as_problem(sticking)
    assert v.criterion is Criterion.PHYSICAL and v.identify_by_physics
    V = v.load_space.basis
    assert len(V) == 3 and v.load_space.dimension == 2
    assert all(x == 0 for x in V[2])  # the kappa row carries no load
    # the forces of a load produce it: B(Q) of the problem with those forces is V t
    t = (3, -2)
    Q = v.load_space.forces(t)
    again = sticking.with_forces([float(q) for q in Q]).mapping().B
    np.testing.assert_allclose(again, [float(b) for b in v.load_space.load(t)], rtol=1e-12)
    assert ncopt.as_problem(sticking) is ncopt.as_problem(sticking)  # cached per problem


def test_a_view_needs_a_criterion():
    with pytest.raises(ncopt.ProblemError, match="criterion"):
        ncopt.ProblemView(None, "lcp", criterion="physical")


def test_the_protocol_must_return_a_view():
    class Bad:
        def problem_view(self):
            return 3

    with pytest.raises(ncopt.ProblemError, match="problem_view"):
        ncopt.as_problem(Bad())
    with pytest.raises(ncopt.ProblemError, match="problem_view"):
        ncopt.solve(object())


@pytest.mark.parametrize("sticking", [False, True])
def test_an_object_with_the_protocol_works_with_every_entry_point(sticking):
    prob = ncopt.load_scene(PROBLEMS / "rod_at_rest.py").problem(theta=1.1, mu=2.0) \
        if sticking else ncopt.load_scene(PROBLEMS / "painleve_rod.py").problem(mu=1.5,
                                                                                theta=1.1)
    w = Wrapped(prob)
    sols, ref = ncopt.solve(w), ncopt.solve(prob)
    assert sols.problem is w and sols.count == ref.count
    assert [s.reactions.tolist() for s in sols] == [s.reactions.tolist() for s in ref]
    assert sols.as_dict()["contacts"] == ref.as_dict()["contacts"]
    cert, cref = ncopt.certify(w), ncopt.certify(prob)
    assert cert.is_p == cref.is_p is False
    sing, sref = ncopt.classify(w), ncopt.classify(prob)
    assert sing.kind == sref.kind and sing.counts == sref.counts
    adv, aref = ncopt.adversarial_loads(w), ncopt.adversarial_loads(prob)
    assert (adv.multiple is None) == (aref.multiple is None)
    if adv.multiple is not None:
        assert adv.multiple.count == aref.multiple.count


def test_views_of_a_sticking_problem_bring_their_own_physics():
    prob = _block()
    v = ncopt.as_problem(prob)
    assert v.physics() is prob.physics()  # exact by default, built once
    assert ncopt.as_problem(ncopt.LCP([[1.0]], [1.0])).physics() is None


def _imports(path: Path) -> set[str]:
    """Absolute names of the ncopt modules a file imports (inside functions too)."""
    pkg = list(path.relative_to(ROOT.parent).with_suffix("").parts[:-1])
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = pkg[:len(pkg) - node.level + 1] if node.level else []
            name = ".".join(base + ([node.module] if node.module else []))
            out.add(name)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return {n for n in out if n.startswith("ncopt")}


@pytest.mark.parametrize(("layer", "above"), [
    ("lcp", ("ncopt.mechanics", "ncopt.solvers", "ncopt.analysis", "ncopt.studies",
             "ncopt.cli", "ncopt.testing")),
    ("mechanics", ("ncopt.solvers", "ncopt.analysis", "ncopt.studies", "ncopt.cli",
                   "ncopt.testing")),
])
def test_lower_layers_never_import_upper_ones(layer, above):
    bad = {str(p.relative_to(ROOT)): sorted(n for n in _imports(p) if n.startswith(above)
                                            and n not in KNOWN.get(str(p.relative_to(ROOT)), ()))
           for p in (ROOT / layer).glob("*.py")}
    assert {k: v for k, v in bad.items() if v} == {}


#: The one exception left: LCP's residual runs the compiled kernel Lemke's fast path runs
#: (so both paths agree to the last bit); the kernels import nothing of ncopt.
KNOWN = {"lcp/data.py": ("ncopt.solvers._kernels",)}

