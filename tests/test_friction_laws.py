"""Load-dependent friction laws (issue 22; the seed's Remark 2, Fig. 2 dash-dot line).

Every answer here is checked against a count done outside the LCP formulation: the rod
(k = 1) root by root on each linear piece of gdd(N), the Painleve-Klein rod (k = 2) by
brute force over every combination of modes and pieces.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import casadi as ca
import numpy as np
import pytest

import ncopt
from ncopt import FrictionLaw

ROD = "problems/painleve_rod.py"
THETA = 0.8


def rod_slope(mu, theta=THETA):
    """gdd / N of the uniform rod (m = l = 1, k^2 = 1/3, leading end) with coefficient mu.

    Derivation (Newton-Euler, thetadot = 0): the end sits at r = (-cos th, -sin th) from
    the centre and slides to -x, so friction F = +mu N acts along +x.  y'' = N - g and
    th'' = (r x f) / k^2 = 3 (-N cos th + F sin th); the end's height y - sin th has
    gdd = y'' - cos th th'' = (1 + 3 cos^2 th - 3 mu sin th cos th) N - g.
    """
    c, s = math.cos(theta), math.sin(theta)
    return 1 + 3 * c * (c - mu * s)


def rod_roots(law: FrictionLaw, Y, theta=THETA):
    """The solutions N of the rod with friction law ``law`` pulled up by Y (no gravity).

    gdd(N) = Y + sum over pieces: on piece i (N in [N_i, N_{i+1}]) gdd is linear with
    slope a_i = rod_slope(mu_i), continuous at the breakpoints.  Solutions: N = 0 when
    gdd(0) = -g >= 0 (the end lifts off or stays), and every N > 0 with gdd(N) = 0 (a root
    of each linear piece inside its interval).  Exact in Fractions of the floats.
    """
    a = [Fraction(rod_slope(float(m), theta)) for m in law.slope]
    bps = [Fraction(0)] + [Fraction(float(n)) for n in law.normal] + [None]
    roots = [Fraction(0)] if Fraction(Y) >= 0 else []
    f0 = Fraction(Y)
    for i in range(len(a)):
        lo, hi = bps[i], bps[i + 1]
        if a[i] != 0:
            N = lo - f0 / a[i]
            if N > lo and (hi is None or N <= hi) and N > 0:
                roots.append(N)
        if hi is not None:
            f0 = f0 + a[i] * (hi - lo)
    return sorted(roots)


def rod_problem(law: FrictionLaw, Y):
    sc = ncopt.load_scene(ROD, law="falling")
    return sc.problem(theta=THETA, mu=law.slope[0], mu1=law.slope[1], N1=law.normal[0],
                      g=0.0, Y=Y)


#: The paradox threshold at theta = 0.8: (1 + 3 cos^2) / (3 sin cos) = 1.638...
THRESHOLD = (1 + 3 * math.cos(THETA) ** 2) / (3 * math.sin(THETA) * math.cos(THETA))
FALLING = FrictionLaw.piecewise_linear(normal=(3.0,), slope=(2.0, 0.5))


def test_threshold_is_between_the_slopes():
    assert FALLING.slope[1] < THRESHOLD < FALLING.slope[0]
    assert rod_slope(2.0) < 0 < rod_slope(0.5)


LOADS = [-9.81, -1.0, 0.0, 0.5, 1.0, 1.6, 3.0, 50.0]
FAST = (-9.81, 0.5, 1.6, 50.0)


@pytest.mark.parametrize("g", [pytest.param(g, marks=() if g in FAST else pytest.mark.slow)
                               for g in LOADS])
def test_rod_falling_law_against_roots_on_each_piece(g):
    """k = 1: enumerate and the MILP find exactly the roots counted by hand; Lemke one."""
    roots = rod_roots(FALLING, g)
    prob = rod_problem(FALLING, g)
    for method in ("enumerate", "milp"):
        sols = ncopt.solve(prob, method=method)
        assert sols.complete and sols.count == len(roots), (method, g)
        got = sorted(float(s.reactions[0]) for s in sols.solutions)
        assert np.allclose(got, [float(r) for r in roots], rtol=1e-12, atol=1e-12)
        for s in sols.solutions:  # tangential reaction -s F(|N|): the rod slides to -x
            assert float(s.tangential_reactions[0]) == pytest.approx(
                FALLING.force(float(s.reactions[0])), rel=1e-12, abs=1e-12)
    # the incomplete methods: every solution they report is one of the roots (the MPCC,
    # a nonlinear program, is the slow one: in the slow runs)
    mpcc = g == 0.5 or g not in FAST
    for method in ("lemke", "auto") + (("mpcc",) if mpcc else ()):
        sols = ncopt.solve(prob, method=method)
        assert sols.count <= len(roots) and (not sols.complete or sols.count == len(roots))
        for s in sols.solutions:
            assert any(abs(float(s.reactions[0]) - float(r)) < 1e-9 for r in roots), method


def test_rod_three_solutions_exactly_in_the_band():
    """The band of three: 0 < -g < -a_0 N_1 (gdd falls from -g on [0, N_1], rises beyond).

    a_0 = rod_slope(2) < 0: with a pull Y > 0, N = 0 is a solution, a root lies on
    [0, N_1] when Y + a_0 N_1 <= 0 and another beyond.  No load is left without one.
    """
    band = -rod_slope(2.0) * 3.0
    for Y in np.linspace(-2.0, 1.5 * band, 21):
        n = ncopt.solve(rod_problem(FALLING, float(Y))).count
        assert n == len(rod_roots(FALLING, float(Y)))
        assert n >= 1
        if 0 < Y < band:
            assert n == 3
        elif abs(Y - band) > 1e-9 and Y != 0:
            assert n == 1


def test_rod_analyses_of_the_falling_law():
    """certify: not one solution for every load; classify: counts (1, 3); adversarial:
    no load without a solution, a load with three."""
    prob = rod_problem(FALLING, -9.81)
    cert = ncopt.certify(prob)
    assert cert.is_p is False and cert.verify() and cert.witness.count == 3
    # which pieces break uniqueness: lift-off and a root on piece 0, one on piece 1
    pieces = sorted(prob.law_pieces(s.reactions)["floor"] for s in cert.witness.solved)
    assert pieces == [0, 0, 1]
    assert "pieces (0-based) of its solutions" in cert.witness.summary()
    assert ncopt.classify(prob).counts == (1, 3)
    adv = ncopt.adversarial_loads(prob)
    assert adv.no_solution is None and adv.multiple.count == 3
    # below the threshold on both pieces: one solution for every load
    gentle = FrictionLaw.piecewise_linear(normal=(3.0,), slope=(1.5, 0.5))
    p2 = rod_problem(gentle, -9.81)
    assert ncopt.certify(p2).is_p is True
    assert ncopt.classify(p2).counts == (1,)


def test_constant_law_reproduces_coulomb_exactly():
    """mu=FrictionLaw.constant(mu) is Coulomb's mu: the same mapping, bit for bit."""
    def rod(mu):
        return ncopt.Contact.at("floor", point=(x - ca.cos(th), y - ca.sin(th)), normal=(0, 1),
                                mu=mu, origin=(0, 0))

    x, y, th = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("th")
    xd, yd, thd = ca.SX.sym("xd"), ca.SX.sym("yd"), ca.SX.sym("thd")
    probs = []
    for mu in (2.0, FrictionLaw.constant(2.0)):
        P = ncopt.Parameters({"g": 9.81}, loads=("g",))
        sc = ncopt.Scene.from_mechanics(
            name="rod", parameters=P, coordinates=ca.vertcat(x, y, th),
            velocities=ca.vertcat(xd, yd, thd),
            kinetic_energy=0.5 * (xd**2 + yd**2) + thd**2 / 6,
            forces=ca.vertcat(0, -P["g"], 0), contacts=[rod(mu)],
            state={"q": [0, math.sin(THETA), THETA], "qdot": [-1, 0, 0]})
        probs.append(sc.problem(g=-1.0))
    a, b = (p.mapping() for p in probs)
    assert np.array_equal(a.A1, b.A1) and np.array_equal(a.A2, b.A2) and np.array_equal(a.B, b.B)
    sa, sb = (ncopt.solve(p) for p in probs)
    assert sa.count == sb.count == 2
    for u, v in zip(sa.solutions, sb.solutions, strict=True):
        assert np.array_equal(u.reactions, v.reactions)
        assert np.array_equal(u.accelerations, v.accelerations)
    # equal slopes: a breakpoint that changes nothing, the same physics
    flat = rod_problem(FrictionLaw.piecewise_linear(normal=(0.2,), slope=(2.0, 2.0)), 1.0)
    sf, sc_ = ncopt.solve(flat), sa
    assert sf.count == sc_.count == 2
    assert np.allclose(sorted(float(s.reactions[0]) for s in sf.solutions),
                       sorted(float(s.reactions[0]) for s in sc_.solutions), rtol=1e-12)


# -- k = 2: Painleve-Klein with a falling law at each end -----------------------------------
def klein_scene(kinds, laws):
    P = ncopt.Parameters({"phi": 0.6, "X": 0.0, "Y": -1.0, "M": 0.0}, loads=("X", "Y", "M"))
    l, k, phi = 1.0, 0.5, P["phi"]
    x, y, th = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("angle")
    xd, yd, thd = ca.SX.sym("xdot"), ca.SX.sym("ydot"), ca.SX.sym("angledot")
    h = l * ca.sin(phi)
    upper = ncopt.Contact.at("upper", point=(x + l * ca.cos(th), y + l * ca.sin(th)),
                             normal=(0, -1), kind=kinds[0], mu=laws[0], origin=(0, h))
    lower = ncopt.Contact.at("lower", point=(x - l * ca.cos(th), y - l * ca.sin(th)),
                             normal=(0, 1), kind=kinds[1], mu=laws[1], origin=(0, -h))
    return ncopt.Scene.from_mechanics(
        name="klein_laws", parameters=P, coordinates=ca.vertcat(x, y, th),
        velocities=ca.vertcat(xd, yd, thd),
        kinetic_energy=0.5 * (xd**2 + yd**2) + 0.5 * k**2 * thd**2,
        forces=ca.vertcat(P["X"], P["Y"], P["M"]), contacts=[upper, lower],
        state={"q": [0, 0, phi], "qdot": [1, 0, 0]})


def brute_force(prob, laws):
    """Every solution of gdd = G N + Hhat F(|N|) sign + c by modes and pieces.

    Hhat_j = H[:, j] / mu0_j (H carries the first slope).  Per contact choose: unilateral
    open (N = 0) or closed (gdd = 0, N >= 0); bilateral N >= 0 or N <= 0 (gdd = 0); and the
    piece i of |N| (N_i <= |N| <= N_{i+1}), on which F = mu_i |N| + f_i with
    f_i = sum_{b <= i} (mu_{b-1} - mu_b) N_b.  Each choice is a linear system.
    """
    G, H, c = prob.G, prob.H, prob.c
    k = len(laws)
    Hhat = H / np.array([law.slope[0] for law in laws])[None, :]
    found = []
    opts = []
    for j, law in enumerate(laws):
        modes = ("open", "closed") if prob.kinds[j] == "unilateral" else ("plus", "minus")
        opts.append([(m, i) for m in modes for i in range(law.pieces)])
    for combo in itertools.product(*opts):
        Amat, rhs = np.zeros((k, k)), -c.copy()
        for j, (mode, i) in enumerate(combo):
            law = laws[j]
            f = sum((law.slope[b] - law.slope[b + 1]) * law.normal[b] for b in range(i))
            sgn = -1.0 if mode == "minus" else 1.0
            # |N_j| = sgn N_j; friction term Hhat_j (mu_i |N_j| + f)
            Amat[:, j] = G[:, j] + Hhat[:, j] * law.slope[i] * sgn
            rhs = rhs - Hhat[:, j] * f
        rows = [r for r in range(k) if combo[r][0] != "open"]
        open_ = [j for j in range(k) if combo[j][0] == "open"]
        N = np.zeros(k)
        cols = [j for j in range(k) if j not in open_]
        if cols:
            if any(combo[j][1] != 0 for j in open_):
                continue
            sub = Amat[np.ix_(rows, cols)]
            if abs(np.linalg.det(sub)) < 1e-12:
                continue
            N[cols] = np.linalg.solve(sub, rhs[rows] - Amat[np.ix_(rows, open_)] @ N[open_])
        elif any(i != 0 for _, i in combo):
            continue
        gdd = Amat @ N - rhs
        ok = True
        for j, (mode, i) in enumerate(combo):
            law = laws[j]
            a = abs(N[j])
            lo = 0.0 if i == 0 else law.normal[i - 1]
            hi = math.inf if i == law.pieces - 1 else law.normal[i]
            ok &= lo - 1e-9 <= a <= hi + 1e-9
            ok &= {"open": gdd[j] >= -1e-9, "closed": N[j] >= -1e-9 and abs(gdd[j]) < 1e-9,
                   "plus": N[j] >= -1e-9, "minus": N[j] <= 1e-9}[mode]
        if ok and not any(np.allclose(N, M, atol=1e-8) for M in found):
            found.append(N)
    return found


@pytest.mark.parametrize("kinds", [("bilateral", "bilateral"), ("unilateral", "unilateral"),
                                   ("unilateral", "bilateral")])
def test_painleve_klein_against_brute_force_over_pieces(kinds):
    """k = 2: enumerate and MILP return every solution brute force over the pieces finds."""
    laws = (FrictionLaw.piecewise_linear(normal=(0.4, 1.5), slope=(6.0, 2.0, 0.2)),
            FrictionLaw.piecewise_linear(normal=(0.8,), slope=(0.5, 0.2)))
    sc = klein_scene(kinds, laws)
    rng = np.random.default_rng(22)
    counts = set()
    for _ in range(12):
        X, Y, M = rng.normal(scale=2.0, size=3)
        prob = sc.problem(X=X, Y=Y, M=M)
        ref = brute_force(prob, laws)
        for method in ("enumerate", "milp"):
            sols = ncopt.solve(prob, method=method)
            assert sols.complete and sols.count == len(ref), (method, X, Y, M)
            for s in sols.solutions:
                assert any(np.allclose(s.reactions, N, atol=1e-7) for N in ref)
        counts.add(len(ref))
    assert len(counts) > 1  # the loads reach more than one count


@pytest.mark.parametrize("normal, slope, what", [
    ((2.0, 1.0), (1.0, 0.5, 0.2), "increase"),
    ((-1.0,), (1.0, 0.5), "> 0"),
    ((1.0,), (1.0, -0.5), ">= 0"),
    ((1.0, 2.0), (1.0, 0.5), "3 slopes"),
    ((1.0,), (0.0, 0.5), "positive first slope"),
])
def test_bad_laws_are_scene_errors_naming_the_contact(normal, slope, what):
    law = FrictionLaw.piecewise_linear(normal=normal, slope=slope)
    with pytest.raises(ncopt.SceneError, match=r"contact 'heel'.*" + what.replace("+", r"\+")):
        ncopt.Contact.at("heel", point=(0, 0), normal=(0, 1), mu=law)


def test_bad_law_from_scene_parameters_names_the_contact():
    """Breakpoints that are parameters are checked at every parameter point."""
    P = ncopt.Parameters({"N1": 1.0, "N2": 2.0, "g": 9.81}, loads=("g",))
    law = FrictionLaw.piecewise_linear(normal=(P["N1"], P["N2"]), slope=(2.0, 1.0, 0.5))
    x, y, th = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("th")
    xd, yd, thd = ca.SX.sym("xd"), ca.SX.sym("yd"), ca.SX.sym("thd")
    sc = ncopt.Scene.from_mechanics(
        name="rod", parameters=P, coordinates=ca.vertcat(x, y, th),
        velocities=ca.vertcat(xd, yd, thd), kinetic_energy=0.5 * (xd**2 + yd**2) + thd**2 / 6,
        forces=ca.vertcat(0, -P["g"], 0),
        contacts=[ncopt.Contact.at("toe", point=(x - ca.cos(th), y - ca.sin(th)),
                                   normal=(0, 1), mu=law, origin=(0, 0))],
        state={"q": [0, math.sin(THETA), THETA], "qdot": [-1, 0, 0]})
    assert sc.problem().pair_names == ("toe", "toe.break 1", "toe.break 2")
    with pytest.raises(ncopt.SceneError, match=r"contact 'toe'.*increase"):
        sc.problem(N1=3.0)


def test_sweep_over_the_law_parameters_matches_per_point_and_the_threshold():
    """Regular exactly when both slopes are below the threshold 1.638 (each piece of gdd(N)
    rises); independent of N1 (scaling the loads by t scales the breakpoints by 1/t)."""
    rod = ncopt.load_scene(ROD, law="falling")
    mu = np.array([1.0, 1.5, 2.0])
    mu1 = np.array([0.5, 1.2, 2.5])
    ds = ncopt.sweep(rod, grid={"mu": mu, "mu1": mu1, "N1": np.array([0.5, 4.0])},
                     fixed={"theta": THETA}, what="certify")
    for i, a in enumerate(mu):
        for j, b in enumerate(mu1):
            want = float(a < THRESHOLD and b < THRESHOLD)
            assert (ds["is_p"].values[i, j] == want).all(), (a, b)


def test_load_bands_rod_two_folds_where_the_pieces_say():
    """Along Y: one solution below 0, three on (0, -a0 N1), one above; folds at 0 and
    -a0 N1 (the end of the first piece reaches gdd = 0: Y + a0 N1 = 0); at each fold two
    (a double root).  Coulomb's mu = 2: (0, 2), one fold at 0; mu = 0.5: regular."""
    lb = ncopt.load_bands(rod_problem(FALLING, 0.0), "Y")
    assert lb.counts == (1, 3, 1) and lb.at_cuts == (2, 2)
    assert lb.folds[0] == 0 and float(lb.folds[1]) == pytest.approx(-rod_slope(2.0) * 3.0,
                                                                     rel=1e-12)
    assert lb.bands(3) == ((lb.folds[0], lb.folds[1]),)
    for Y in (-1.0, 0.3, 1.2, 1.7, 4.0):  # the hand count agrees in every band
        assert lb.count(Y) == len(rod_roots(FALLING, Y))
    fold = ncopt.load_bands(rod_problem(FrictionLaw.piecewise_linear(
        normal=(3.0,), slope=(2.0, 2.0)), 0.0), "Y")
    assert fold.counts == (0, 2) and fold.folds == (0,)
    regular = ncopt.load_bands(rod_problem(FrictionLaw.piecewise_linear(
        normal=(3.0,), slope=(0.5, 0.2)), 0.0), "Y")
    assert regular.counts == (1,) and regular.folds == ()


def test_load_bands_painleve_klein_against_brute_force():
    """k = 2 along Y: the count of each band is brute force's at a point inside it."""
    laws = (FrictionLaw.piecewise_linear(normal=(0.4, 1.5), slope=(6.0, 2.0, 0.2)),
            FrictionLaw.piecewise_linear(normal=(0.8,), slope=(0.5, 0.2)))
    sc = klein_scene(("unilateral", "bilateral"), laws)
    prob = sc.problem(X=0.3, Y=0.0, M=1.0)
    lb = ncopt.load_bands(prob, "Y")
    edges = [float(c) for c in lb.cuts]
    probes = [edges[0] - 1.0] + [(a + b) / 2 for a, b in zip(edges, edges[1:], strict=False)] \
        + [edges[-1] + 1.0]
    for Y, n in zip(probes, lb.counts, strict=True):
        assert len(brute_force(sc.problem(X=0.3, Y=Y, M=1.0), laws)) == n, Y
    assert max(lb.counts) >= 3


def test_residual_measures_the_friction_law():
    """The physical residual uses F(|N|): a solution beyond the breakpoint is exact to
    rounding, and the same physics with Coulomb's mu0 |N| in its place is not."""
    prob = rod_problem(FALLING, 1.0)
    sols = ncopt.solve(prob)
    far = [s for s in sols.solutions if float(s.reactions[0]) > 3.0]
    assert len(far) == 1
    for s in sols.solutions:
        assert prob.residual(s.reactions, s.gap_accelerations, s.accelerations,
                             s.tangential_reactions) < 1e-13
    s = far[0]
    wrong = np.array([2.0 * float(s.reactions[0])])  # mu0 N, not F(N)
    assert prob.residual(s.reactions, s.gap_accelerations, s.accelerations, wrong) > 1e-2


def block_scene(law, kind="unilateral"):
    """The block of problems/block_incline.py (mass 1, tan(alpha) = 1/2) with ``law``."""
    P = ncopt.Parameters({"g": 9.81, "P": 0.0, "v": 0.0}, loads=("g", "P"))
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    xd, yd = ca.SX.sym("xdot"), ca.SX.sym("ydot")
    c, s = 2 / math.sqrt(5), 1 / math.sqrt(5)
    incline = ncopt.Contact("incline", gap=-s * x + c * y, kind=kind, mu=law,
                            tangent=c * x + s * y)
    return ncopt.Scene.from_mechanics(
        name="block_law", parameters=P, coordinates=ca.vertcat(x, y),
        velocities=ca.vertcat(xd, yd), kinetic_energy=0.5 * (xd**2 + yd**2),
        forces=ca.vertcat(P["P"] * c, P["P"] * s - P["g"]), contacts=[incline],
        state={"q": [0, 0], "qdot": [P["v"] * c, P["v"] * s]})


@pytest.mark.parametrize("kind", ["unilateral", "bilateral"])
@pytest.mark.parametrize("g", [2.0, 8.0, 11.0, 12.0, 20.0])
def test_sticking_block_with_a_falling_law(kind, g):
    """A sticking contact with F(N) = 0.8 N up to N1 = 5, 0.2 beyond (tan alpha = 1/2).

    N = g cos(alpha) = 2 g / sqrt(5); the block sticks iff g sin(alpha) = N / 2 <= F(N):
    below N1 always (0.8 > 0.5); beyond, 4 + 0.2 (N - 5) >= N / 2 iff N <= 10.  Sticking:
    friction N / 2 uphill, no acceleration; slipping: friction F(N) uphill, acceleration
    (N / 2 - F(N)) down the incline.
    """
    law = FrictionLaw.piecewise_linear(normal=(5.0,), slope=(0.8, 0.2))
    prob = block_scene(law, kind).problem(g=g)
    assert prob.sticking == (0,) and "incline.break 1" in prob.pair_names
    N = 2 * g / math.sqrt(5)
    sols = ncopt.solve(prob, method="enumerate")
    assert sols.complete and sols.count == 1
    (s,) = sols.solutions
    assert float(s.reactions[0]) == pytest.approx(N, rel=1e-12)
    F = law.force(N)
    if N / 2 <= F:
        assert s.modes["incline"] == "stick"
        assert float(s.tangential_reactions[0]) == pytest.approx(N / 2, rel=1e-12)
        assert np.allclose(s.accelerations, 0, atol=1e-12)
    else:
        assert s.modes["incline"] == "slip"
        assert float(s.tangential_reactions[0]) == pytest.approx(F, rel=1e-12)
        a = N / 2 - F  # down the incline, along -t
        assert np.allclose(s.accelerations, [-a * 2 / math.sqrt(5), -a / math.sqrt(5)],
                           rtol=1e-10, atol=1e-12)
    assert prob.residual(s.reactions, s.gap_accelerations, s.accelerations,
                         s.tangential_reactions) < 1e-12


def test_frame_contact_with_a_law_urdf_rod():
    """The URDF rod (mass 2, l = 0.5, tests/test_robots.py) spinning at thetadot = 6 with
    F(N) of slope 2 up to N1 = 20 and 0.5 beyond: gdd = a_i N + c on piece i with
    a_i = (1 + 3 cos t (cos t - mu_i sin t)) / 2 and c = -g + l sin t tdot^2 > 0, a_0 < 0
    < a_1.  Solutions: N = 0, N = -c / a_0 (<= N1) and N1 - (c + a_0 N1) / a_1."""
    pytest.importorskip("pinocchio")
    from pathlib import Path

    urdf = Path(__file__).parent / "data" / "urdf" / "painleve_rod.urdf"
    theta, tdot, L = 1.1, 6.0, 0.5
    q = [0.0, L * math.sin(theta), theta]
    v = [1.0 + L * math.sin(theta) * tdot, L * math.cos(theta) * tdot, tdot]
    law = FrictionLaw.piecewise_linear(normal=(20.0,), slope=(2.0, 0.5))
    sc = ncopt.Scene.from_urdf(urdf, contacts=[ncopt.FrameContact("tip", mu=law)], q=q, v=v,
                               floating_base=False)
    assert {"mu_tip", "mu1_tip", "N1_tip"} <= set(sc.parameters)
    prob = sc.problem()
    a0, a1 = ((1 + 3 * math.cos(theta) * (math.cos(theta) - m * math.sin(theta))) / 2
              for m in (2.0, 0.5))
    c = -9.81 + L * math.sin(theta) * tdot**2
    want = [0.0, -c / a0, 20.0 - (c + a0 * 20.0) / a1]
    assert a0 < 0 < a1 and -c / a0 < 20.0
    sols = ncopt.solve(prob, method="enumerate")
    assert sols.complete
    np.testing.assert_allclose(sorted(float(s.reactions[0]) for s in sols), want, atol=1e-9)
    # the scene rebuilds from its plain source (worker processes), law included
    again = ncopt.load_scene(sc.source[0], **sc.source[1]).problem()
    assert np.array_equal(again.mapping().A2, prob.mapping().A2)
    # the breakpoint is a parameter: beyond the root on piece 0 there is no band of three
    assert ncopt.solve(sc.problem(N1_tip=10.0)).count == 1


def test_nearly_redundant_contacts_with_laws_take_the_exact_reduction():
    """Painleve-Klein at phi = pi/2 - 1e-6: the Delassus matrix's scaled smallest eigenvalue
    (~cos^2 phi = 1e-12) is below FAITHFUL, so the mapping with its breakpoint pairs is
    assembled exactly (mechanics/reduction.py exact_mapping_group) -- and still agrees
    with brute force over the pieces."""
    laws = (FrictionLaw.piecewise_linear(normal=(0.4, 1.5), slope=(6.0, 2.0, 0.2)),
            FrictionLaw.piecewise_linear(normal=(0.8,), slope=(0.5, 0.2)))
    sc = klein_scene(("bilateral", "unilateral"), laws)
    prob = sc.problem(phi=math.pi / 2 - 1e-6, X=0.3, Y=-1.0, M=0.2)
    assert prob._reduction[1]  # noqa: SLF001 - the exact path is what this test is about
    ref = brute_force(prob, laws)
    sols = ncopt.solve(prob, method="enumerate")
    assert sols.complete and sols.count == len(ref) == 3
    for s in sols.solutions:  # brute force solves in floats at condition ~1e12: 1e-4
        assert any(np.allclose(s.reactions, N, rtol=1e-4, atol=1e-6) for N in ref)
        assert prob.residual(s.reactions, s.gap_accelerations, s.accelerations,
                             s.tangential_reactions) < 1e-14


def test_scaling_loads_and_breakpoints_together_scales_the_solutions():
    """(2.3) is positively homogeneous: the solutions at (t Y, t N1) are t times those at
    (Y, N1) -- why one solution for every force does not depend on the breakpoints' scale."""
    for Y in (-2.0, 0.7, 1.2):
        base = sorted(float(s.reactions[0]) for s in ncopt.solve(rod_problem(FALLING, Y)))
        for t in (0.25, 8.0):
            law = FrictionLaw.piecewise_linear(normal=(3.0 * t,), slope=FALLING.slope)
            got = sorted(float(s.reactions[0]) for s in ncopt.solve(rod_problem(law, t * Y)))
            np.testing.assert_allclose(got, [t * n for n in base], rtol=1e-12, atol=1e-12)


def test_guide_friction_law_snippet_says_what_it_prints():
    """The first Python block of the friction-law guide, run; its comments are the
    answers."""
    from pathlib import Path

    text = (Path(__file__).parents[1] / "docs" / "guide" / "friction_laws.md").read_text()
    block = text.split("# Friction that depends on the load", 1)[1]
    block = block.split("```python", 1)[1].split("```", 1)[0]
    env: dict = {}
    exec(compile(block, "README", "exec"), env)  # noqa: S102 - our own README
    prob = env["prob"]
    assert ncopt.solve(prob).count == 3 and ncopt.certify(prob).is_p is False
    assert ncopt.classify(prob).counts == (1, 3)
    summary = ncopt.load_bands(prob, "Y").summary()
    assert summary in block
