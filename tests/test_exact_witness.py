"""Decisions on derived problems are about the user's exact mechanism.

``ContactProblem.with_forces`` keeps the exact mechanics (with the given forces exact),
so that a certify witness's re-solve at a threshold whose data are not floats sees the
exact count; the exact physics use the exact friction coefficient; the second solution
of a witness is ordered by exact values (no float overflow).
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import pytest
from test_audit_sticking import _rod_end
from test_certify_singular import _delassus

import ncopt

# the rod end of tests/test_certify_singular.py whose data are not floats
P, Q_, K2, M = Fr(1, 3), Fr(2, 3), Fr(1, 5), 3


def _rod_at_bound():
    """p = 1/3, q = 2/3, k2 = 1/5, m = 3: a = (1 + p^2/k2)/m = (1 + 5/9)/3 = 14/27,
    b = -p q/(k2 m) = -(2/9)/(3/5) = -10/27, c = (1 + q^2/k2)/m = (1 + 20/9)/3 = 29/27,
    and the bound mu* = a/|b| = 7/5 (not a float)."""
    a, b, c, bound = _delassus(P, Q_, K2, M)
    assert (a, b, c, bound) == (Fr(14, 27), Fr(-10, 27), Fr(29, 27), Fr(7, 5))
    return _rod_end().problem(p=P, q=Q_, k2=K2, m=M, mu=bound)


def test_with_forces_keeps_the_exact_mechanics_and_exact_fraction_forces():
    """At mu = 7/5 with Q = (Fx, Fy, M) = (-5, 5/9, 1/3): c_N = J C^-1 Q = (Fy - p M/k2)/m
    = (5/9 - 5/9)/3 = 0 and c_T = T C^-1 Q = (Fx + q M/k2)/m = (-5 + 10/9)/3 = -35/27 < 0,
    so (tests/test_certify_singular.py) every N in [0, N*] with F = mu N is a solution,
    N* = -c_T/(b + c mu) = (35/27)/(-10/27 + (29/27)(7/5)) = (35/27)/(17/15) = 175/153.
    Before the fix the new problem carried the float mechanics (mu = 1.4 rounded, C^-1
    with 1/5, 1/3 rounded): a finite count.  The floats of the forces (5/9 and 1/3
    rounded) are another mechanism, c_N = 1 ulp-ish != 0: one solution, exactly."""
    prob = _rod_at_bound()
    exact = prob.with_forces([-5, Fr(5, 9), Fr(1, 3)])
    assert exact.exactness == "exact"
    sols = ncopt.solve(exact, method="enumerate")
    assert sols.count == math.inf and sols.complete
    top = Fr(175, 153)
    ends = sorted(tuple(s.reactions) + tuple(s.tangential_reactions) for s in sols)
    assert ends == [(0.0, 0.0), (float(top), float(Fr(7, 5) * top))]
    rounded = ncopt.solve(prob.with_forces([-5.0, 5 / 9, 1 / 3]), method="enumerate")
    assert rounded.count != math.inf


def test_certify_witness_resolve_agrees_with_the_exact_continuum():
    """certify at mu* = 7/5 refutes by a continuum (tests/test_certify_singular.py); the
    witness's re-solve :attr:`Witness.solved` is on the exact mechanism too, so it finds
    the continuum (count inf), not the one solution of the rounded data."""
    cert = ncopt.certify(_rod_at_bound())
    w = cert.witness
    assert cert.is_p is False and w.count == math.inf
    assert w.solved.count == math.inf and w.solved.complete
    again = ncopt.solve(cert.witness_problem(), method="enumerate")
    assert again.count == math.inf


def _block():
    """A unit point mass on the floor y = 0 (unilateral, n = (0, 1), t = (1, 0)), force
    (Fx, Fy), friction mu, velocity (v, 0)."""
    import casadi as ca

    x, y, xd, yd = (ca.SX.sym(n) for n in ("x", "y", "xd", "yd"))
    P = ncopt.Parameters({"mu": 0.5, "Fx": 0.0, "Fy": -1.0, "v": 0.0}, nonnegative=("mu",),
                         loads=("Fx", "Fy"))
    floor = ncopt.Contact.at("floor", point=ca.vertcat(x, y), normal=(0, 1), mu=P["mu"])
    return ncopt.Scene.from_mechanics(
        name="block", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * (xd**2 + yd**2),
        forces=ca.vertcat(P["Fx"], P["Fy"]), contacts=[floor],
        state={"q": [0, 0], "qdot": [P["v"], 0]})


@pytest.mark.parametrize("v", [0, 1])
def test_exact_friction_of_a_block_at_mu_one_third_is_the_rational(v):
    """Newton-Euler for the unit block, Fx = 1, Fy = -1, mu = 1/3: ydd = Fy + N = 0 gives
    N = 1; at rest (v = 0, a sticking contact) |Fx| = 1 > mu N = 1/3, so it slips
    forwards, like the sliding block (v = 1): F = -mu N = -1/3 and xdd = Fx + F = 2/3.
    The exact physics must give exactly -1/3 and 2/3 (the sliding contact already did:
    its mu enters through d = mu sign(v), exact); with the float mu of the sticking
    contact (before the fix) F was -float(1/3) = -6004799503160661/2^54 and xdd = 1 -
    float(1/3), whose float is not float(2/3)."""
    from ncopt.lcp.arithmetic import EXACT

    prob = _block().problem(mu=Fr(1, 3), Fx=1, Fy=-1, v=v)
    assert prob.sticking == ((0,) if v == 0 else ())
    (s,) = ncopt.solve(prob)
    assert s.modes == {"floor": "slip" if v == 0 else "sliding"}
    pm = prob.physics(EXACT)
    e = pm.evaluate(pm.vector(s.exact_w, s.exact))
    assert [Fr(str(r)) for r in e["reactions"]] == [1]
    assert [Fr(str(f)) for f in e["tangential_reactions"]] == [Fr(-1, 3)]
    assert [Fr(str(a)) for a in e["accelerations"]] == [Fr(2, 3), 0]
    assert s.accelerations.tolist() == [float(Fr(2, 3)), 0.0]
    assert s.tangential_reactions.tolist() == [float(Fr(-1, 3))]


def test_second_solution_is_ordered_exactly_beyond_the_float_range():
    """The LCP w = N z + q, N = [[a, 1], [1, 1]], a = 2^-2000, q = -N e (e = (1, 1)),
    has e and two other solutions: support {1}: z1 = (a + 1)/a = 2^2000 + 1 (beyond
    the float range), w2 = z1 - 2 > 0; support {2}: z2 = 2, w1 = 2 - (a + 1) = 1 - a > 0
    (z = 0 is not one: q1 = -(a + 1) < 0).  Neither has a degenerate pair, so the exact
    lexicographic order picks (0, 2); before the fix the sort key's float(2^2000 + 1)
    raised OverflowError."""
    from ncopt.analysis.certificates import witness

    a = Fr(1, 2**2000)
    N = [[a, Fr(1)], [Fr(1), Fr(1)]]
    e = [Fr(1), Fr(1)]
    q = [-(a + 1), Fr(-2)]
    assert witness.is_solution(N, q, [(a + 1) / a, Fr(0)])  # the huge one exists
    assert witness._second_solution(N, q, e, None) == [0, 2]


def test_certify_witness_problem_is_the_exact_mechanism():
    """``Certificate.witness_problem()`` is the problem of the witness's exact forces (the
    one :attr:`Witness.solved` solved), not of their floats: at mu* = 7/5 the witness
    forces are rationals that floats do not hold, so a problem made from
    ``witness.forces`` (floats) is another mechanism.  Its solve finds the continuum."""
    cert = ncopt.certify(_rod_at_bound())
    w = cert.witness
    exact_forces = w.solved.problem.exact_mechanics.forces
    assert any(Fr(float(v)) != v for v in exact_forces)  # not all floats: the point of it
    prob = cert.witness_problem()
    assert prob.exact_mechanics.forces == exact_forces
    sols = ncopt.solve(prob, method="enumerate")
    assert sols.count == math.inf and sols.complete
