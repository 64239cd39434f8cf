"""Hostile audit of the load-dependent friction laws (issue 22; the seed's Remark 2).

The scene used throughout is a rational graph, so that every answer can be decided by
hand in exact rationals: a particle with the coupled mass matrix M = [[a, 1], [1, b]]
(T = (a xd^2 + 2 xd yd + b yd^2) / 2), a floor y = 0 (gap y, tangent x), sliding to -x,
applied forces (X, Y).  With the friction force F(N) acting along +x (opposing the slip),
M qdd = (X + F, Y + N), M^-1 = [[b, -1], [-1, a]] / det, det = a b - 1, so

    gdd = ydd = (a N - F(N) + a Y - X) / det .

The Painleve threshold is mu = a exactly: on a piece of slope mu_i the normal
acceleration has slope (a - mu_i) / det, falling above a, flat at a.  Each float below
is its exact binary value (a = 0.1 means the double nearest 1/10), and the hand counts
are done in Fractions of those values.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as Fr

import casadi as ca
import pytest

import ncopt
from ncopt import FrictionLaw

A, B = 0.1, 20.0


def coupled_scene(law, a=A, b=B, kind="unilateral", mass=1.0):
    P = ncopt.Parameters({"X": 0.0, "Y": 0.0}, loads=("X", "Y"))
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    xd, yd = ca.SX.sym("xd"), ca.SX.sym("yd")
    T = 0.5 * mass * (a * xd**2 + 2 * xd * yd + b * yd**2)
    floor = ncopt.Contact("floor", gap=y, tangent=x, kind=kind, mu=law)
    return ncopt.Scene.from_mechanics(
        name="coupled", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=T, forces=ca.vertcat(P["X"], P["Y"]),
        contacts=[floor], state={"q": [0, 0], "qdot": [-1.0, 0]})


def hand_roots(law, X, Y, a=A):
    """The solutions N >= 0 of gdd(N) = 0 (or N = 0 with gdd(0) >= 0), exactly.

    det > 0 does not change signs, so gdd ~ g(N) = a N - F(N) + a Y - X, continuous,
    linear on each piece [N_i, N_{i+1}] with slope a - mu_i.  Returns the sorted roots,
    or ``math.inf`` when a piece of slope 0 lies on g = 0 (a continuum)."""
    import math

    a = Fr(a)
    mus = [Fr(m) for m in law.slope]
    bps = [Fr(0)] + [Fr(n) for n in law.normal] + [None]
    g0 = a * Fr(Y) - Fr(X)
    roots = {Fr(0)} if g0 >= 0 else set()
    g = g0  # g at the piece's left end
    for i, mu in enumerate(mus):
        lo, hi = bps[i], bps[i + 1]
        slope = a - mu
        if slope == 0:
            if g == 0:
                return math.inf
        else:
            N = lo - g / slope
            if N >= lo and (hi is None or N <= hi) and N > 0:
                roots.add(N)
        if hi is not None:
            g = g + slope * (hi - lo)
    return sorted(roots)


def test_hand_model_is_the_scene():
    """The scene's contact space is the derivation's: G = a/det, H = -mu0/det (friction
    +mu0 N along x enters ydd as -mu0 N / det), c = (a Y - X)/det."""
    prob = coupled_scene(FrictionLaw.constant(0.4)).problem(X=0.5, Y=2.0)
    det = A * B - 1
    assert prob.exactness == "exact"
    assert float(prob.G[0, 0]) == pytest.approx(A / det, rel=1e-15)
    assert float(prob.H[0, 0]) == pytest.approx(-0.4 / det, rel=1e-15)
    assert float(prob.c[0]) == pytest.approx((A * 2.0 - 0.5) / det, rel=1e-15)


def test_slope_at_the_threshold_after_a_rounded_drop_is_a_continuum():
    """Bug (fixed in mechanics/friction.py breaks_of): the drop mu0 - mu1 was computed in
    floats before the exact data were formed, so the exact problem's last slope was not
    the law's.

    Law slope (0.4, 0.1), N1 = 1, a = 0.1 (all exact binary values; 0.4 = 4 a exactly).
    At X = 0, Y = 3: g(N) = a N - F(N) + 3a.  Piece 0: g = -3a N + 3a, root N = 1 = N1.
    Piece 1 (N >= 1): F = 4a + a (N - 1) = 3a + a N, g = 0 for every N >= 1.  Also g(0)
    = 3a > 0: N = 0.  So a continuum N in [1, inf) plus N = 0.  With the float drop
    fl(0.4 - 0.1) = 0.30000000000000004 > 3a, the exact data had a last slope below a:
    two isolated solutions, "complete".
    """
    import math

    law = FrictionLaw.piecewise_linear(normal=(1.0,), slope=(0.4, 0.1))
    assert Fr(0.4) - Fr(0.1) != Fr(0.4 - 0.1)  # the float drop rounds
    assert hand_roots(law, 0.0, 3.0) == math.inf
    prob = coupled_scene(law).problem(Y=3.0)
    for method in ("enumerate", "milp"):
        sols = ncopt.solve(prob, method=method)
        assert sols.complete and sols.count == math.inf, method
    # the exact data carry the law's slopes: the break column is drop / det = 3a / det
    det = 20 * Fr(A) - 1
    A2 = prob.mapping().exact.A2.entries
    assert Fr(int(A2[0][1].p), int(A2[0][1].q)) == 3 * Fr(A) / det


def test_load_bands_cuts_do_not_move_with_the_problems_load():
    """Bug (fixed in analysis/load_bands.py): the load direction dB/dY was the float
    J C^-1 dQ/dY = fl(a / det); B0 + (Y - Y0) dB was then not the exact problem at Y, and
    the cuts moved with the Y0 the problem was built at.

    Law slope (0.4, 0.05), N1 = 1, X = 0: g(N) = a N - F(N) + a Y; piece 0 has slope -3a,
    piece 1 slope a - 0.05 > 0.  For Y < 0: one root beyond N1 (g(N1) = a Y - 3a < 0).
    For Y > 0: N = 0, a root on piece 0 while Y - 3 <= 0, and one beyond: three on
    (0, 3), two at Y = 3 (double root N = N1) and at Y = 0 (N = 0 twice: the root on
    piece 0 is N = Y / 3 = 0), one above 3.  Exactly, whatever Y0: folds 0 and 3 --
    also for a Y0 no float equals (Fraction(1, 3): the exact mechanism is built at 1/3,
    so the cuts are measured from 1/3, not from its float; they were off by ~1e-17).
    """
    law = FrictionLaw.piecewise_linear(normal=(1.0,), slope=(0.4, 0.05))
    sc = coupled_scene(law)
    for Y0 in (0.0, 1.0, 3.0, -2.5, Fr(1, 3), Fr(-7, 3)):
        lb = ncopt.load_bands(sc.problem(Y=Y0), "Y")
        assert lb.folds == (0, 3) and lb.counts == (1, 3, 1) and lb.at_cuts == (2, 2), Y0
        for Y in (-1.0, 0.0, 1.5, 3.0, 4.0):
            assert lb.count(Y) == len(hand_roots(law, 0.0, Y)), (Y0, Y)


@pytest.mark.parametrize("normal, slope, what", [
    ((10**400,), (1.0, 0.5), r"normal\[0\] must be finite"),
    ((Fr(10**400, 3),), (1.0, 0.5), r"normal\[0\] must be finite"),
    ((1.0,), (1.0, -(10**400)), r"slope\[1\] must be finite"),
    ((float("nan"),), (1.0, 0.5), r"normal\[0\] must be finite"),
    ((1.0,), (float("nan"), 0.5), r"slope\[0\] must be finite"),
    ((1.0, 1.0), (1.0, 0.5, 0.2), "increase strictly"),
    ((3.0, 2.0, 1.0), (1.0, 0.5, 0.2, 0.1), "increase strictly"),
    ((-0.0,), (1.0, 0.5), r"normal\[0\] must be finite"),
])
def test_bad_laws_raise_scene_errors_naming_contact_and_entry(normal, slope, what):
    """Bug (fixed in mechanics/friction.py check): an int or fraction beyond the floats'
    range made float() raise OverflowError, a traceback instead of an ncopt error."""
    law = FrictionLaw.piecewise_linear(normal=normal, slope=slope)
    with pytest.raises(ncopt.SceneError, match=r"contact 'toe'.*" + what):
        ncopt.Contact("toe", gap=ca.SX.sym("y"), tangent=ca.SX.sym("x"), mu=law)


def test_a_law_from_numpy_arrays_is_the_law_from_tuples():
    """Bug (fixed in mechanics/friction.py): a 1-D array of breakpoints was taken as one
    entry ("normal[0] must be a number ..., got ndarray")."""
    import numpy as np

    law = FrictionLaw.piecewise_linear(normal=np.array([1.0, 2.0]),
                                       slope=np.array([1.0, 0.5, 0.25]))
    assert law == FrictionLaw.piecewise_linear(normal=(1.0, 2.0), slope=(1.0, 0.5, 0.25))
    with pytest.raises(ncopt.SceneError, match=r"normal\[0\] must be a number"):
        FrictionLaw.piecewise_linear(normal=np.array([[1.0, 2.0]]), slope=(1.0, 0.5, 0.2))


def block_scene(law, v=0.0):
    """A unit block on an incline, in the incline's frame: x uphill, y along the normal;
    gravity (g = 5) is the load (X, Y) = (-3, -4) for tan(alpha) = 3/4, exactly."""
    P = ncopt.Parameters({"X": -3.0, "Y": -4.0}, loads=("X", "Y"))
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    xd, yd = ca.SX.sym("xd"), ca.SX.sym("yd")
    c = ncopt.Contact("incline", gap=y, tangent=x, mu=law)
    return ncopt.Scene.from_mechanics(
        name="block", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * (xd**2 + yd**2),
        forces=ca.vertcat(P["X"], P["Y"]), contacts=[c], state={"q": [0, 0], "qdot": [v, 0]})


DOWN = math.nextafter(-3.0, -math.inf)  # pulls a little harder downhill
UP = math.nextafter(-3.0, 0.0)


@pytest.mark.parametrize("X, Y", [(-3.0, -4.0), (DOWN, -4.0), (UP, -4.0), (3.0, -4.0),
                                  (-3.0, math.nextafter(-4.0, -math.inf)),
                                  (-3.0, math.nextafter(-4.0, 0.0))])
def test_block_sticks_or_slips_at_the_break_and_the_cone_edge(X, Y):
    """F(N) = 0.75 N up to N1 = 4, 3 + 0.25 (N - 4) beyond; N = -Y; at rest the block
    sticks iff |X| <= F(N) (friction -X), else slips with a = X + F(N) sign(-X).  At
    (X, Y) = (-3, -4), N sits on the breakpoint and the friction on the cone's edge:
    stick, a = 0.  One float more downhill (DOWN) or less normal load (N = 4 - 4.4e-16,
    F = 0.75 N): slip, a < 0 by the exact margin; the other side: stick.  Sliding
    downhill (v = -1) the block always slips: a = X + F(N)."""
    law = FrictionLaw.piecewise_linear(normal=(4.0,), slope=(0.75, 0.25))
    N = -Fr(Y)
    F = Fr(0.75) * N if N <= 4 else 3 + Fr(0.25) * (N - 4)
    for v in (0.0, -1.0):
        sols = ncopt.solve(block_scene(law, v).problem(X=X, Y=Y), method="enumerate")
        assert sols.complete and sols.count == 1
        (s,) = sols.solutions
        assert Fr(float(s.reactions[0])) == N
        if v == 0 and abs(Fr(X)) <= F:
            assert s.modes["incline"] == "stick"
            assert Fr(float(s.tangential_reactions[0])) == -Fr(X)
            assert float(s.accelerations[0]) == 0.0
        else:
            sign = 1 if X < 0 or v < 0 else -1  # friction opposes the (impending) slip
            assert float(s.accelerations[0]) == pytest.approx(float(Fr(X) + sign * F),
                                                              rel=1e-12, abs=1e-300)
            assert float(s.tangential_reactions[0]) == pytest.approx(float(sign * F),
                                                                     rel=1e-15)


LAWS = [
    FrictionLaw.piecewise_linear(normal=(0.5, 1.5), slope=(0.5, 0.025, 0.4)),
    FrictionLaw.piecewise_linear(normal=(0.25, 1.0, 2.0), slope=(0.375, 0.0625, 0.5, 0.0)),
    FrictionLaw.piecewise_linear(normal=(1.0,), slope=(0.0625, 0.5)),
]


@pytest.mark.parametrize("law", LAWS)
def test_load_bands_against_a_hand_count_at_and_beside_every_cut(law):
    """a = 1/8 (dyadic: every value exact); along Y with X = 1/16.  hand_roots counts the
    roots of the piecewise-linear g(N) exactly; load_bands must agree in every band, at
    every cut and one float on each side of it, and on a sweep of 41 loads; every count
    change lies at a cut."""
    a = 0.125
    sc = coupled_scene(law, a=a)
    lb = ncopt.load_bands(sc.problem(X=0.0625, Y=0.7), "Y")

    def hand(Y):
        r = hand_roots(law, 0.0625, Y, a=a)
        return r if r == math.inf else len(r)

    for c in lb.cuts:
        c = float(c)
        for Y in (math.nextafter(c, -math.inf), c, math.nextafter(c, math.inf)):
            assert lb.count(Y) == hand(Y), (c, Y)
    sweep = [-30 + 1.5 * i for i in range(41)]
    assert [lb.count(Y) for Y in sweep] == [hand(Y) for Y in sweep]
    for lo, hi in zip(sweep, sweep[1:], strict=False):
        if hand(lo) != hand(hi):
            assert any(lo <= c <= hi for c in lb.folds)
    # the solver agrees at the float of every cut (a cut need not be a float: 0.025)
    for c in lb.cuts:
        Y = float(c)
        assert ncopt.solve(sc.problem(X=0.0625, Y=Y)).count == lb.count(Y) == hand(Y)


def test_a_rising_jump_of_the_coefficient_as_a_steep_piece():
    """A coefficient jumping from mu1 = 1/16 to mu2 = 1/4 at N0 = 1 makes F jump from
    N0/16 to N0/4: not a FrictionLaw (F is continuous).  Its steep-piece approximation
    F = N/16 on [0, 1], slope S on [1, 1 + d], F = N/4 beyond, d = 2^-20, with
    S = (mu2 (1 + d) - mu1) / d = 3 * 2^16 + 1/4 (exact), is one.  With a = 1/8 and
    c = a Y - X: g = c + N/16 on [0, 1], falls steeply on the ramp to c - (1 + d)/8, then
    g = c - N/8.  Hence: c < -1/16: no solution; c = -1/16: N = 1 only; -1/16 < c < 0:
    N = -16 c and a root on the ramp; 0 <= c < (1 + d)/8: N = 0 and the ramp root;
    beyond: N = 0 and N = 8 c.  The ramp root is the set-valued law's N = N0 with an
    intermediate coefficient F/N in [mu1, mu2].  ncopt's solutions are the hand count's
    (exact), with slopes ~2e5 against 1/8 in the same mapping.
    """
    d = 2.0**-20
    S = (0.25 * (1 + d) - 0.0625) / d
    assert Fr(S) == (Fr(1, 4) * (1 + Fr(d)) - Fr(1, 16)) / Fr(d)
    law = FrictionLaw.piecewise_linear(normal=(1.0, 1.0 + d), slope=(0.0625, S, 0.25))
    sc = coupled_scene(law, a=0.125)
    for X in (0.125, 0.0625, 0.03125, math.nextafter(0.0625, 0), math.nextafter(0.0625, 1),
              -0.5, 0.0, 0.0625 - 0.1875 * d):
        want = hand_roots(law, X, 0.0, a=0.125)
        sols = ncopt.solve(sc.problem(X=X, Y=0.0), method="enumerate")
        assert sols.complete and sols.count == len(want), X
        got = sorted(Fr(float(s.reactions[0])) for s in sols.solutions)
        assert all(abs(g - w) <= abs(w) * Fr(1, 2**50) for g, w in zip(got, want, strict=True))
        for N in want:
            if 1 <= N <= 1 + d:  # on the ramp: an intermediate coefficient
                assert Fr(1, 16) <= law.force(N) / N <= Fr(1, 4)
    counts = {X: len(hand_roots(law, X, 0.0, a=0.125)) for X in (0.125, 0.0625, 0.03125, -0.5)}
    assert counts == {0.125: 0, 0.0625: 1, 0.03125: 2, -0.5: 2}  # as derived above


def test_witnesses_of_a_law_are_physical_loads():
    """Bug (fixed in analysis/certificates/_physical_modes.py): the cells of the physical
    criterion were taken over the whole span of the load space, also where the offset
    (bias, N*) has a negative coefficient -- loads whose breakpoints are negative, that
    no applied force makes.  Law slope (1/16, 1/2), N1 = 1, a = 1/8: g = c + N/16 on
    [0, 1], then falls with slope -3/8, so every c < -1/16 (e.g. X = 1/8, Y = 0) has no
    solution and every -1/16 < c has two.  certify's witness was the load
    B = (-1, -1) (breakpoint row -1: not physical, forces None) and adversarial_loads
    said "a no_solution load exists but no applied force at this state makes it"."""
    law = FrictionLaw.piecewise_linear(normal=(1.0,), slope=(0.0625, 0.5))
    prob = coupled_scene(law, a=0.125).problem(X=0.125, Y=0.0)
    assert hand_roots(law, 0.125, 0.0, a=0.125) == []
    assert ncopt.solve(prob).count == 0
    cert = ncopt.certify(prob)
    assert cert.is_p is False and cert.verify()
    w = cert.witness
    assert w.count == 0 and w.exact_rhs[1] > 0 and w.forces is not None
    X, Y = (Fr(float(v)) for v in w.forces)
    assert hand_roots(law, float(X), float(Y), a=0.125) == []  # the forces' own count
    assert w.summary().endswith("))")  # the forces, and no empty list of pieces
    adv = ncopt.adversarial_loads(prob)
    assert adv.no_solution is not None and adv.no_solution.count == 0
    assert adv.multiple.count == 2 and ncopt.classify(prob).counts == (0, 2)


# -- k = 2: two contacts on one body, exact brute force over modes and pieces ----------------
#: M = L D L^T with L unit lower triangular (integers) and D powers of two: M^-1 is dyadic
M2 = ((0.5, 0.5, -1.0), (0.5, 2.5, 1.0), (-1.0, 1.0, 5.0))


def two_contact_scene(laws):
    """q = (x, y, z), T = qd^T M2 qd / 2, contacts y = 0 and z = 0 sliding to -x."""
    P = ncopt.Parameters({"X": 0.0, "Y": 0.0, "Z": 0.0}, loads=("X", "Y", "Z"))
    q, qd = ca.SX.sym("q", 3), ca.SX.sym("qd", 3)
    T = 0.5 * ca.mtimes(qd.T, ca.mtimes(ca.DM(M2), qd))
    contacts = [ncopt.Contact(name, gap=q[i], tangent=q[0], mu=law)
                for name, i, law in (("one", 1, laws[0]), ("two", 2, laws[1]))]
    return ncopt.Scene.from_mechanics(
        name="two", parameters=P, coordinates=q, velocities=qd, kinetic_energy=T,
        forces=ca.vertcat(P["X"], P["Y"], P["Z"]), contacts=contacts,
        state={"q": [0, 0, 0], "qdot": [-1.0, 0, 0]})


def _pieces(law):
    """(lo, hi, mu_i, f_i) per piece: F = mu_i N + f_i on [lo, hi]."""
    out, f = [], Fr(0)
    mus = [Fr(m) for m in law.slope]
    bps = [Fr(0)] + [Fr(n) for n in law.normal] + [None]
    for i, mu in enumerate(mus):
        out.append((bps[i], bps[i + 1], mu, f))
        if i < len(law.normal):
            f += (mus[i] - mus[i + 1]) * bps[i + 1]
    return out


def brute_two(laws, Q):
    """Every solution N of the two-contact scene at forces Q, in Fractions.

    With Minv = M2^-1 (exact), c = (Minv Q)[1:], W = Minv[1:, 1:], h = Minv[1:, 0]: the
    gap accelerations are W N + h (F1 + F2) + c (both frictions act along +x).  Per
    contact: open (N = 0, gdd >= 0) or closed (gdd = 0, N >= 0), and for a closed one the
    piece (F = mu_i N + f_i, N on the piece); each choice is a 2 x 2 linear system.
    A singular choice whose solutions meet the constraints in more than a point is a
    continuum (returns None: these loads avoid it, asserted)."""
    import flint

    Mq = flint.fmpq_mat(3, 3, [flint.fmpq(Fr(v).numerator, Fr(v).denominator)
                               for row in M2 for v in row]).inv()
    Mi = [[Fr(int(Mq[i, j].p), int(Mq[i, j].q)) for j in range(3)] for i in range(3)]
    W = [[Mi[1][1], Mi[1][2]], [Mi[2][1], Mi[2][2]]]
    h = [Mi[1][0], Mi[2][0]]
    c = [sum(Mi[r][j] * Fr(Q[j]) for j in range(3)) for r in (1, 2)]
    P = [_pieces(law) for law in laws]
    found = set()
    for modes in itertools.product(("open", "closed"), repeat=2):
        for pc in itertools.product(*[range(len(p)) for p in P]):
            if any(modes[j] == "open" and pc[j] for j in range(2)):
                continue
            A = [[W[r][j] + h[r] * P[j][pc[j]][2] for j in range(2)] for r in range(2)]
            rhs = [-(h[r] * sum(P[j][pc[j]][3] for j in range(2)) + c[r]) for r in range(2)]
            closed = [j for j in range(2) if modes[j] == "closed"]
            N = [Fr(0), Fr(0)]
            if len(closed) == 1:
                j = closed[0]
                assert A[j][j] != 0  # no continuum in these cases
                N[j] = rhs[j] / A[j][j]
            elif len(closed) == 2:
                det = A[0][0] * A[1][1] - A[0][1] * A[1][0]
                assert det != 0
                N = [(rhs[0] * A[1][1] - A[0][1] * rhs[1]) / det,
                     (A[0][0] * rhs[1] - A[1][0] * rhs[0]) / det]
            ok = all(N[j] >= P[j][pc[j]][0] and (P[j][pc[j]][1] is None
                                                 or N[j] <= P[j][pc[j]][1]) for j in range(2))
            g = [sum(A[r][j] * N[j] for j in range(2)) - rhs[r] for r in range(2)]
            ok &= all(g[j] >= 0 for j in range(2) if modes[j] == "open")
            if ok:
                found.add(tuple(N))
    return sorted(found)


TWO_LAWS = [
    (FrictionLaw.piecewise_linear(normal=(0.25,), slope=(2.0, 4.0)),
     FrictionLaw.piecewise_linear(normal=(1.0, 2.0), slope=(2.0, 0.25, 0.25))),
    (FrictionLaw.piecewise_linear(normal=(1.0,), slope=(3.0, 0.375)),
     FrictionLaw.piecewise_linear(normal=(0.25, 0.75), slope=(2.0, 0.375, 0.25))),
    (FrictionLaw.constant(0.5),
     FrictionLaw.piecewise_linear(normal=(0.5,), slope=(0.25, 0.0))),
]


@pytest.mark.parametrize("laws", TWO_LAWS)
def test_two_contacts_at_and_beside_the_breakpoints_against_brute_force(laws):
    """Loads designed so that both contacts are closed with N exactly at a breakpoint
    (or 0, or beyond): with c = -(W N + h (F1(N1) + F2(N2))), Q = M2 J^T c is dyadic,
    so the floats are exactly these loads; then one float more and less in Y and in Z.
    enumerate and the MILP must return exactly brute force's solutions, complete."""
    sc = two_contact_scene(laws)
    import flint

    Mq = flint.fmpq_mat(3, 3, [flint.fmpq(Fr(v).numerator, Fr(v).denominator)
                               for row in M2 for v in row]).inv()
    Mi = [[Fr(int(Mq[i, j].p), int(Mq[i, j].q)) for j in range(3)] for i in range(3)]
    W = [[Mi[1][1], Mi[1][2]], [Mi[2][1], Mi[2][2]]]
    h = [Mi[1][0], Mi[2][0]]

    def force(law, N):
        return next(mu * N + f for lo, hi, mu, f in _pieces(law)
                    if lo <= N and (hi is None or N <= hi))

    targets = [(Fr(laws[0].normal[0]) if laws[0].normal else Fr(1), Fr(n))
               for n in (0.0,) + tuple(laws[1].normal) + (3.0,)]
    seen = set()
    for N in targets:
        cvec = [-(W[r][0] * N[0] + W[r][1] * N[1] + h[r] * (force(laws[0], N[0])
                                                           + force(laws[1], N[1])))
                for r in range(2)]
        Q = [sum(Fr(M2[i][1 + r]) * cvec[r] for r in range(2)) for i in range(3)]
        Qf = [float(v) for v in Q]
        assert [Fr(v) for v in Qf] == Q
        variants = [Qf]
        for i in (1, 2):
            for to in (-math.inf, math.inf):
                v = list(Qf)
                v[i] = math.nextafter(v[i], to)
                variants.append(v)
        for Qv in variants:
            want = brute_two(laws, Qv)
            if Qv is Qf:
                assert N in want  # the designed solution
            seen.add(len(want))
            prob = sc.problem(X=Qv[0], Y=Qv[1], Z=Qv[2])
            for method in ("enumerate", "milp"):
                sols = ncopt.solve(prob, method=method)
                assert sols.complete and sols.count == len(want), (method, Qv)
                got = sorted(tuple(Fr(float(x)) for x in s.reactions) for s in sols.solutions)
                for g, w in zip(got, want, strict=True):
                    assert all(abs(a - b) <= abs(b) * Fr(1, 2**48) + Fr(1, 2**1000)
                               for a, b in zip(g, w, strict=True)), (method, Qv)
    assert len(seen) > 1


@pytest.mark.parametrize("k", [-600, -40, 40, 600])
def test_power_of_two_rescalings_scale_the_solutions_exactly(k):
    """(2.3) is positively homogeneous: forces and breakpoints times t = 2^k give the
    solutions N times t; the mass matrix times s = 2^k leaves N as it is (M qdd = Q + R:
    qdd / s, the same N).  Powers of two are exact, so the floats must be equal, not
    close.  Law slope (1/2, 1/40, 2/5), N = (1/2, 3/2), a = 1/8, X = 1/16, Y = 1: two
    solutions (hand_roots)."""
    law = FrictionLaw.piecewise_linear(normal=(0.5, 1.5), slope=(0.5, 0.025, 0.4))
    assert len(hand_roots(law, 0.0625, 1.0, a=0.125)) == 2

    def reactions(sc, X, Y, method):
        sols = ncopt.solve(sc.problem(X=X, Y=Y), method=method)
        assert sols.complete
        return sorted(float(s.reactions[0]) for s in sols.solutions)

    t = 2.0**k
    scaled = FrictionLaw.piecewise_linear(normal=(0.5 * t, 1.5 * t), slope=law.slope)
    for method in ("enumerate", "milp"):
        base = reactions(coupled_scene(law, a=0.125), 0.0625, 1.0, method)
        assert len(base) == 2
        assert reactions(coupled_scene(scaled, a=0.125), 0.0625 * t, t, method) == \
            [n * t for n in base]
        assert reactions(coupled_scene(law, a=0.125, mass=t), 0.0625, 1.0, method) == base


def test_thresholds_of_a_law_follow_the_physical_criterion():
    """Bug (fixed in analysis/thresholds.py): for a scene with a friction law the
    polynomial way took the P-matrix property of the LCP with the breakpoint pairs --
    whose loads include breakpoints in any order, i.e. other laws -- and reported a
    threshold mu0 = 0.05, complete, with "not unique" above it.

    Law slopes (mu0, 0, 0.05), breakpoints (1, 2), a = 0.1: g has slopes a - mu0, a,
    a - 0.05, all positive iff mu0 < a, so one solution for every applied force exactly
    when mu0 < 0.1 (the double); certify says so at 0.07 and 0.09.  (Taken in the order
    N2 < N1, the breakpoints give a middle slope mu0 - (0 - 0.05) = mu0 + 0.05, > a for
    mu0 > 0.05: the LCP is not P there.)  The threshold is the bracket around a."""
    P = ncopt.Parameters({"X": 0.0, "Y": 3.0, "mu0": 0.07}, loads=("X", "Y"))
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    xd, yd = ca.SX.sym("xd"), ca.SX.sym("yd")
    law = FrictionLaw.piecewise_linear(normal=(1.0, 2.0), slope=(P["mu0"], 0.0, 0.05))
    sc = ncopt.Scene.from_mechanics(
        name="coupled", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd),
        kinetic_energy=0.5 * (A * xd**2 + 2 * xd * yd + B * yd**2),
        forces=ca.vertcat(P["X"], P["Y"]),
        contacts=[ncopt.Contact("floor", gap=y, tangent=x, mu=law)],
        state={"q": [0, 0], "qdot": [-1.0, 0]})
    for mu0, unique in ((0.03, True), (0.07, True), (0.09, True), (0.11, False)):
        assert ncopt.certify(sc.problem(mu0=mu0)).is_p is unique, mu0
    th = ncopt.thresholds(sc, "mu0", (0.01, 0.3))
    (t,) = th.points
    assert t.criterion == "physical" and t.below is True and t.above is False
    assert t.low <= A <= t.high and t.high - t.low <= 1e-11
