"""Nearly redundant contacts: decided for the exact data, or refused naming the contacts.

The Painleve-Klein rod (problems/painleve_klein.py) at phi = pi/2 - 1e-12 stands almost
vertically between its guides.  Its contact Jacobian (coordinates x, y, angle)

    J = [[0, -1, -l cos phi],
         [0,  1, -l cos phi]]

has full rank (l cos phi = 1e-12, an exact non-zero float), but the Delassus matrix
G = J C^-1 J^T with C = diag(1, 1, k^2) is [[1 + e, -1 + e], [-1 + e, 1 + e]] with
e = (l cos phi / k)^2 = 4e-24: in floats exactly [[1, -1], [-1, 1]], singular.  The
stress campaign of issue 17 found numpy's LinAlgError there (the eliminated block of
the two frictionless bilateral contacts); these tests pin what ncopt says instead.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt

KLEIN = str(PROBLEMS / "painleve_klein.py")
PHI = float.fromhex("0x1.921fb54441b80p+0")  # pi/2 - 1e-12, the campaign's value


def _klein(contacts, **values):
    return ncopt.load_scene(KLEIN, contacts=contacts).problem(phi=PHI, **values)


def _lc(prob) -> float:
    """l cos phi as the scene computed it (the float in J)."""
    return -float(prob.mechanics["J"][0, 2])


@pytest.mark.parametrize("M", [0.0, 1.0])
def test_klein_bilateral_frictionless_near_vertical_is_decided_exactly(M):
    """Both ends in slots, no friction: one solution, for the exact data.

    Newton-Euler (2.4) with qdot = (1, 0, 0) (so Jdot qdot = 0) and both gaps held
    (J qdd = 0): ydd - lc thdd = 0 and -ydd - lc thdd = 0 give ydd = thdd = 0; with
    m = 1 the y equation is 0 = Y - N1 + N2 and the angle's k^2 thdd = M - lc (N1 + N2),
    so N2 - N1 = -Y and N1 + N2 = M / lc: N = ((M/lc + Y)/2, (M/lc - Y)/2) and xdd = X.
    For M = 0 that is (-1/2, 1/2); for M = 1 the reactions are 5e11.
    """
    prob = _klein(("bilateral", "bilateral"), mu1=0.0, mu2=0.0, M=M)
    assert prob.eliminated == (0, 1)
    lc, Y = _lc(prob), -1.0
    sols = ncopt.solve(prob)
    assert sols.count == 1 and sols.complete
    s = sols.solutions[0]
    expected = [(M / lc + Y) / 2, (M / lc - Y) / 2]
    np.testing.assert_allclose(s.reactions, expected, rtol=1e-12)
    np.testing.assert_array_equal(s.accelerations, [0.0, 0.0, 0.0])
    assert sols.residual < 1e-12
    cert = ncopt.certify(prob)
    assert cert.is_p is True and cert.verify()
    sing = ncopt.classify(prob)
    assert sing.kind == "regular" and sing.counts == (1,)
    adv = ncopt.adversarial_loads(prob)
    assert adv.no_solution is None and adv.multiple is None


def test_klein_slot_and_rail_near_vertical_is_a_p_matrix():
    """Upper end slotted (eliminated), lower end on its rail (unilateral), no friction.

    Eliminating N1 leaves the 1 x 1 LCP of the lower contact with M = the Schur
    complement G22 - G12^2 / G11 = ((1+e)^2 - (1-e)^2)/(1+e) = 4e/(1+e) > 0 (e as in the
    module notes): a P-matrix, one solution for every load.  The float G gives M = 0
    (a degenerate problem, a continuum): the float contact space lost it.  Under
    gravity (Y = -1, M = 0) the solution is the one above, N = (-1/2, 1/2), with the
    lower end pressing (N2 > 0).
    """
    prob = _klein(("bilateral", "unilateral"), mu1=0.0, mu2=0.0)
    e = (_lc(prob) / 0.5) ** 2
    lcp = prob.lcp()
    assert lcp.M.shape == (1, 1)
    assert math.isclose(float(lcp.M[0, 0]), 4 * e / (1 + e), rel_tol=1e-12)
    cert = ncopt.certify(prob)
    assert cert.is_p is True and cert.verify()
    assert ncopt.classify(prob).kind == "regular"
    sols = ncopt.solve(prob)
    assert sols.count == 1 and sols.complete and not sols.degenerate
    np.testing.assert_allclose(sols.solutions[0].reactions, [-0.5, 0.5], rtol=1e-12)


def test_klein_slots_with_one_rough_guide_near_vertical_is_a_fold():
    """Both ends slotted, friction mu1 = 0.3 on the upper guide only (slip v1 = -1).

    The lower contact is eliminated.  With H's upper column 0.3 J C^-1 T1^T, T1 =
    (-1, 0, l sin phi) = (-1, 0, 1) and C^-1 T1^T = (-1, 0, 4): H11 = H21 = -1.2 lc.
    Reduced (ratios by G22 = 1 + 4 lc^2, e = 4 lc^2): W = 4e/(1+e) = 16 lc^2 / G22,
    H = H11 - G12 H21 / G22 = -2.4 lc / G22.  The bilateral pair gives (2.3) with
    A1 = -(W + H), A2 = H - W, so A* = (W - H)/(W + H) = (16 lc + 2.4)/(16 lc - 2.4) < 0:
    not a P-matrix, a fold (0 or 2 solutions).
    """
    prob = _klein(("bilateral", "bilateral"), mu1=0.3, mu2=0.0)
    assert prob.eliminated == (1,)
    lc = _lc(prob)
    M = float(prob.lcp().M[0, 0])
    assert math.isclose(M, (16 * lc + 2.4) / (16 * lc - 2.4), rel_tol=1e-12)
    cert = ncopt.certify(prob)
    assert cert.is_p is False and cert.verify()
    sing = ncopt.classify(prob)
    assert sing.kind == "fold" and sing.counts == (0, 2)


def test_klein_rails_near_vertical_without_friction_are_refused_naming_the_contacts():
    """Both ends on rails (unilateral), no friction: the LCP matrix is G itself, exactly
    [[1 + e, -1 + e], [-1 + e, 1 + e]] (det 4e > 0, a P-matrix), but no float matrix is
    within rounding of it and nonsingular: ncopt says it cannot decide, naming both."""
    with pytest.raises(ncopt.SceneError, match=r"contacts 'upper', 'lower' are nearly "
                                               r"redundant.*cannot decide"):
        _klein(("unilateral", "unilateral"), mu1=0.0, mu2=0.0)


@pytest.mark.parametrize("contacts", [("bilateral", "bilateral"), ("unilateral", "unilateral")])
def test_klein_near_vertical_with_friction_is_the_rounded_exact_mapping(contacts):
    """With friction on both guides the mapping's bases have determinants of order
    l cos phi = 1e-12, far above the rounding of the exactly computed mapping: it is
    answered, and every solution satisfies Newton-Euler and the contact laws
    (:meth:`ContactProblem.residual`) and the certificate re-checks exactly."""
    prob = _klein(contacts, mu1=0.3, mu2=0.2)
    sols = ncopt.solve(prob)
    assert sols.complete and sols.count >= 1 and sols.residual < 1e-12
    cert = ncopt.certify(prob)
    assert cert.verify()
    if contacts == ("bilateral", "bilateral"):
        # (2.9): the slotted rod is paradox-free iff mu1 + mu2 < 2 cot(phi) = 2e-12
        assert cert.is_p is False


@pytest.mark.parametrize("command", ["solve", "certify", "classify", "adversary"])
def test_cli_near_vertical_klein_never_prints_a_traceback(capsys, command):
    """Decided: status 0; nearly redundant pairs: status 2 and one line naming them."""
    from ncopt.cli import main

    base = [command, KLEIN, "--set", f"phi={PHI!r}"]
    assert main(base + ["--set", "mu1=0", "--set", "mu2=0"]) == 0
    assert capsys.readouterr().err == ""
    assert main(base + ["--option", "contacts=unilateral,unilateral", "--set", "mu1=0",
                        "--set", "mu2=0"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "'upper', 'lower' are nearly redundant" in lines[0]


def test_sweep_through_the_near_vertical_klein_equals_the_per_point_api():
    """The batched sweep sends the nearly redundant point to the exact per-point path."""
    from ncopt.studies.sweeps import sweep

    scene = ncopt.load_scene(KLEIN, contacts=("bilateral", "unilateral"))
    ds = sweep(scene, grid={"phi": [0.6, PHI]}, fixed={"mu1": 0.0, "mu2": 0.0},
               what="certify")
    for i, phi in enumerate([0.6, PHI]):
        expected = ncopt.certify(scene.problem(phi=phi, mu1=0.0, mu2=0.0)).is_p
        assert ds["is_p"].values[i] == float(expected)
    assert ds["is_p"].values[1] == 1.0


def test_nearly_singular_eliminated_block_is_eliminated_exactly():
    """G given in contact space; contacts 1, 2 bilateral and frictionless, 3 unilateral.

    G_EE = [[1, 1], [1, 1 + 2^-52]] (condition 4e16), G_E3 = (1/2, 1/2), G_33 = 2, H = 0,
    c = (1, 1, -1).  G_EE^-1 (1/2, 1/2) = (1/2, 0) and G_EE^-1 (1, 1) = (1, 0), so the
    reduced LCP is M = 2 - 1/4 = 7/4, q = -1 - 1/2 = -3/2: N3 = 6/7, and
    N_E = -G_EE^-1 (N3 (1/2, 1/2) + (1, 1)) = -(10/7) (1, 0).
    """
    e = 2.0 ** -52
    G = np.array([[1, 1, 0.5], [1, 1 + e, 0.5], [0.5, 0.5, 2]])
    prob = ncopt.ContactProblem.from_matrices(G, np.zeros((3, 3)), [1.0, 1.0, -1.0],
                                              ("bilateral", "bilateral", "unilateral"))
    lcp = prob.lcp()
    assert lcp.M.tolist() == [[1.75]] and lcp.q.tolist() == [-1.5]
    sols = ncopt.solve(prob)
    assert sols.count == 1
    np.testing.assert_allclose(sols.solutions[0].reactions, [-10 / 7, 0.0, 6 / 7],
                               rtol=1e-15, atol=1e-300)


def test_exactly_singular_eliminated_block_is_refused_naming_the_contacts():
    """G = [[0,0,1],[0,1,0],[1,0,0]] is nonsingular, but the block of the frictionless
    bilateral contacts 1, 2 is [[0, 0], [0, 1]]: their own equations do not fix them."""
    G = np.array([[0.0, 0, 1], [0, 1, 0], [1, 0, 0]])
    H = np.zeros((3, 3))
    H[2, 2] = 0.5
    with pytest.raises(ncopt.SceneError, match="'contact1', 'contact2' cannot be eliminated"):
        ncopt.ContactProblem.from_matrices(G, H, [1.0, 1.0, -1.0],
                                           ("bilateral", "bilateral", "unilateral"))


def test_redundancy_is_decided_exactly():
    """G = [[1, 1], [1, 1]] has rank 1 exactly: refused.  G = [[1, 1], [1, 1 + 2^-40]] is
    nonsingular (det 2^-40 > 0, diagonal > 0, symmetric): a P-matrix, not redundant
    (the float SVD test alone called it redundant)."""
    with pytest.raises(ncopt.SceneError, match="'contact1', 'contact2' are redundant.*rank 1"):
        ncopt.ContactProblem.from_matrices([[1.0, 1.0], [1.0, 1.0]], np.zeros((2, 2)),
                                           [-1.0, -1.0], "unilateral")
    prob = ncopt.ContactProblem.from_matrices([[1.0, 1.0], [1.0, 1.0 + 2.0 ** -40]],
                                              np.zeros((2, 2)), [-1.0, -1.0], "unilateral")
    assert ncopt.certify(prob).is_p is True


def test_the_exact_reduction_is_the_generic_one(monkeypatch):
    """The exact path eliminated with its own fmpq_mat Schur complement (exact_schur), a
    second copy of defining_mappings' elimination; now it is defining_mappings itself
    with numbers=EXACT, rounded once.  The problem of
    test_nearly_singular_eliminated_block_is_eliminated_exactly (M = 7/4, q = -3/2)."""
    from ncopt.lcp.arithmetic import EXACT
    from ncopt.mechanics import reduction

    assert not hasattr(reduction, "exact_schur")
    seen = []
    real = reduction.defining_mappings

    def spy(*args, **kwargs):
        seen.append(kwargs.get("numbers"))
        return real(*args, **kwargs)

    monkeypatch.setattr(reduction, "defining_mappings", spy)
    e = 2.0 ** -52
    G = np.array([[1, 1, 0.5], [1, 1 + e, 0.5], [0.5, 0.5, 2]])
    prob = ncopt.ContactProblem.from_matrices(G, np.zeros((3, 3)), [1.0, 1.0, -1.0],
                                              ("bilateral", "bilateral", "unilateral"))
    assert prob.lcp().M.tolist() == [[1.75]] and prob.lcp().q.tolist() == [-1.5]
    assert EXACT in seen
