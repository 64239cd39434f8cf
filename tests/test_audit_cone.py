"""Hostile audit of the circular Coulomb cone at 3D contacts at rest (issue 21).

Independent checks: closed forms derived in each docstring, the float on each side of
every threshold, exact power-of-two rescalings, huge and tiny magnitudes, and a brute
force over mode combinations written here (not the solver's algebra): for one slipping
contact, ``det [L(theta) | c]`` is a trigonometric polynomial of degree 2 in the slip
angle, whose roots are those of a quartic in ``z = exp(i theta)`` (numpy's companion
matrix), refined by Newton.
"""

from __future__ import annotations

import functools
import itertools
import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from cone_bodies import X, Y, Z, body, box_inverse_inertia
from cone_bodies import as_float as _f
from cone_bodies import as_fraction as _q

from ncopt.errors import ProblemError
from ncopt.solvers.circular_cone import solve_cone


# -- a particle on a floor pushed in any direction exactly at |F_t| = mu N ---------------------
# Unit mass, gravity N0 = 16 along -n, tangential force F_t = (a, b) with a^2 + b^2 = c^2
# (a Pythagorean triple, so the threshold is exact in binary), mu = c/16: mu N = c.
# Stays iff |F_t| <= mu N (T = -F_t); else slips along F_t, d = F_t/|F_t|.
def _particle(Ft, mu, N0=16.0):
    return body(1.0, np.eye(3, dtype=object), [(0, 0, 0)], [Z], tangents={0: (X, Y)},
                sticking=(0,), mu=(mu,), F=(Ft[0], Ft[1], -N0))


TRIPLES = [(3, 4, 5), (5, 12, 13), (8, 15, 17), (7, 24, 25), (20, 21, 29)]


@pytest.mark.parametrize("triple", TRIPLES)
def test_particle_at_the_cone_edge_in_every_quadrant_and_one_ulp_each_side(triple):
    """Eight orientations of each triple, exactly at |F_t| = mu N (sticks, on the cone's
    boundary) and with one component one ulp bigger (slips along F_t) or smaller (sticks);
    decided exactly, so the mode follows the exact sign of a^2 + b^2 - c^2."""
    a, b, c = triple
    mu = c / 16.0
    for sa, sb, swap in itertools.product((1, -1), (1, -1), (False, True)):
        base = [float(sa * a), float(sb * b)]
        if swap:
            base.reverse()
        variants = [base]
        for i, side in itertools.product((0, 1), (-1, 1)):
            v = list(base)
            v[i] = math.nextafter(v[i], math.copysign(math.inf, v[i]) * side)
            variants.append(v)
        for Ft in variants:
            for uniqueness in (True, False) if Ft is base else (False,):
                sols = solve_cone(_particle(Ft, mu), uniqueness=uniqueness)
                assert sols.complete and sols.count == 1, sols.summary()
                (s,) = sols.solutions
                excess = Fr(Ft[0]) ** 2 + Fr(Ft[1]) ** 2 - Fr(c) ** 2
                if excess <= 0:
                    assert s.modes == ("stick",)
                    assert _q(s.tangential[0]) == (-Fr(Ft[0]), -Fr(Ft[1]))
                else:
                    assert s.modes == ("slip",)
                    norm = math.hypot(*Ft)
                    d = [_f(v) for v in s.directions[0]]
                    assert d == pytest.approx([Ft[0] / norm, Ft[1] / norm], abs=2e-16)


# -- a hollow sphere at rest on an incline -----------------------------------------------------
# Thin spherical shell, I = 2/3 m r^2, contact p = (0, 0, -r); t1 down the slope, gravity
# (m g sin, 0, -m g cos).  Rolling: m a = m g sin + T, I w = -r T, a = r w, so
# T = -(I/r^2) a and a = m g sin/(m + I/r^2): T = -m g sin I/(I + m r^2) = -(2/5) m g sin.
# Rolls iff (2/5) tan(alpha) <= mu.  Else slips down with T = -mu N: contact point
# a_t = (g sin - mu g cos) - r^2 mu N/I = g sin - (5/2) mu g cos, N = m g cos.
# sin = 3/5, cos = 4/5, m = r = 1, g = 10: threshold 3/10, rolling T = -12/5.
def _shell(mu):
    Iinv = np.diag([Fr(3, 2)] * 3).astype(object)
    return body(1, Iinv, [(0, 0, -1)], [Z], tangents={0: (X, Y)}, sticking=(0,), mu=(mu,),
                F=(6, 0, -8))


@pytest.mark.parametrize("mu", [Fr(3, 10), 0.3, math.nextafter(0.3, 0), math.nextafter(0.3, 1),
                                Fr(1, 5), 2.0])
def test_hollow_sphere_rolls_iff_mu_at_least_two_fifths_tan(mu):
    sols = solve_cone(_shell(mu), uniqueness=False)
    assert sols.complete and sols.count == 1
    (s,) = sols.solutions
    assert _q(s.reactions) == (8,)
    if Fr(mu) >= Fr(3, 10):
        assert s.modes == ("stick",) and _q(s.tangential[0]) == (Fr(-12, 5), 0)
    else:
        assert s.modes == ("slip",) and _q(s.directions[0]) == (1, 0)
        assert _q(s.tangential_accelerations[0]) == (6 - Fr(5, 2) * Fr(mu) * 8, 0)


# -- exact power-of-two rescaling --------------------------------------------------------------
# The rod of tests/test_circular_cone.py at mass 2^e and forces 2^(e + f); the scaling law
# and where the doubles stop are derived in test_rod_rescaled_by_powers_of_two_scales_exactly.
def _rod(scale_m, scale_f, Fx=Fr(1), Fy=Fr(4), mu=Fr(1, 2)):
    Iinv = np.diag([Fr(1), Fr(3), Fr(3)]).astype(object) / scale_m
    return body(scale_m, Iinv, [(-1, 0, 0), (1, 0, 0)], [Z, Z],
                tangents={0: (X, Y), 1: (X, Y)}, sticking=(0, 1), mu=(mu, mu),
                F=(Fx * scale_m * scale_f, Fy * scale_m * scale_f, -10 * scale_m * scale_f),
                tau=(0, 0, Fy * scale_m * scale_f))


_E = (-1021, -600, -100, -30, 0, 600, 1000, 2000)
_F = (-2000, -700, 0, 700, 1019)


@pytest.mark.parametrize("e, f", list(itertools.product(_E, _F)) + [(300, -900)])
def test_rod_rescaled_by_powers_of_two_scales_exactly(e, f):
    """A stays, B slips along +y (not along the push (1, 4)): T = ((-1, 3/4), (0, -5/2)),
    a_t(B) = (0, 9/2) at unit scale (derived in tests/test_circular_cone.py), scaled as
    derived here.

    The rod of tests/test_circular_cone.py (contacts at x = -1, 1, inertia diag(1, 1/3, 1/3)):
    mass M = 2^e (inertia 2^e times the unit one) and every applied force 2^(e + f).
    Contact space: W = J C^-1 J^T with C^-1 = 2^-e C1^-1, so W = 2^-e W1; c = J C^-1 Q with
    Q = 2^(e + f) Q1, so c = 2^f c1.  If (r, a) solves a = W1 r + c1 with the modes'
    conditions, then (2^(e + f) r, 2^f a) solves a' = W r' + c:
        W r' + c = 2^-e W1 2^(e + f) r + 2^f c1 = 2^f (W1 r + c1) = 2^f a = a',
    and every condition is a cone, kept by a positive factor: N > 0, |T| <= mu N,
    T = -mu N d and a_t = s d with s > 0 (s scales by 2^f, d does not change), gdd >= 0.
    The map is a bijection (inverse factors), so the count, the modes and completeness are
    the same, reactions scale by 2^(e + f), accelerations by 2^f, slip directions not at all.
    Where the doubles stop: the solver's searches run in floats of the data, so an entry of
    W or c at or beyond 2^1024 is refused by name.  The rod's largest entries are W[0, 0] =
    1/M + 3 (p x n)_y^2 / M = 4/M (contact A: p x z = (0, 1, 0), Iinv_yy = 3/M) and c[5] =
    2^f (F_y + L tau_z / I_z) = 2^f (4 + 12) = 16 2^f (B's y row): e >= -1021 and f <= 1019.
    Below there is no limit: the data are exact, and every decision is made on power-of-two
    normalised copies of them (the box search in dimensionless unknowns, the feasibility
    sets and the residual scaled by their own sizes), so e = 2000 (W of 2^-1998, zero as a
    float) or f = -2000 are decided exactly as e = f = 0.

    Forces by 2^-700 (f = -700) were complete=False before the fix in
    _cone_feasible.analyse: the all-stick set's directions were normalised to 1 while
    its constants were 2^-700, so Clarabel found no Farkas certificate ("no interior
    point ... not proven empty"); directions are now scaled to the size of q0.  Masses
    of 2^-30 and below (e <= -30) were complete=False: the (slip, slip) box search ran
    in N and s, whose sizes differ by 2^-e, and its float row selection never decided
    the box around (pi/2, pi/2); it now runs in dimensionless unknowns.  Reactions of
    2^-2000 or 2^3019 (beyond the doubles) left the all-stick set undecided or raised
    OverflowError, and the residual was nan; both now measure power-of-two scaled copies."""
    sm, sf = Fr(2) ** e, Fr(2) ** f
    sols = solve_cone(_rod(sm, sf))
    assert sols.complete and sols.count == 1, sols.summary()
    (s,) = sols.solutions
    assert s.exact and s.modes == ("stick", "slip")
    assert _q(s.tangential) == tuple(tuple(v * sm * sf for v in t)
                                     for t in ((-1, Fr(3, 4)), (0, Fr(-5, 2))))
    assert _q(s.reactions) == (5 * sm * sf, 5 * sm * sf)
    assert _q(s.tangential_accelerations) == ((0, 0), (0, Fr(9, 2) * sf))
    assert _q(s.directions[1]) == (0, 1)
    assert sols.residual < 1e-15


def test_rod_beyond_the_float_range_is_refused_by_name():
    """The limits derived in the rod's rescaling test: W[0, 0] = 4/M reaches 2^1024 at
    M = 2^-1022, and c[5] = 16 2^f at f = 1020; one power of two inside, both are solved
    (that test's grid)."""
    with pytest.raises(ProblemError, match=r"W entry \(0, 0\) is beyond the float range"):
        _rod(Fr(2) ** -1022, Fr(1))
    with pytest.raises(ProblemError, match=r"c entry \(5,\) is beyond the float range"):
        _rod(Fr(1), Fr(2) ** 1020)


def _same_scaled(got, want, k):
    """got / 2^k is want: exactly for an exact value (fmpq); for a ball the midpoint
    exactly and the radius within a factor of two."""
    from flint import arb, fmpq

    if not hasattr(want, "mid"):
        return not hasattr(got, "mid") and got * fmpq(2) ** -k == want
    if not hasattr(got, "mid"):
        return False
    # midpoints as mantissa * 2^exponent: exact (a product would round to 53 bits)
    (gm, ge), (wm, we) = got.mid().man_exp(), want.mid().man_exp()
    same_mid = gm == wm and (gm == 0 or ge - we == k)
    return same_mid and _f(got.rad() * arb(2) ** -k) <= 2 * _f(want.rad())


@pytest.mark.parametrize("e, f", list(itertools.product((-1021, -30, 0, 1000, 2000),
                                                        (-2000, 0, 1019))))
def test_rod_with_both_ends_slipping_rescaled_is_the_same_ball(e, f):
    """Both ends slip (mu = 1/10 < the stick thresholds: p = 2, an irrational root proven by
    Krawczyk, checked against a convex program in tests/test_circular_cone.py) at mass 2^e
    and forces 2^(e + f): the same count, modes and completeness, and the same balls scaled
    as derived in the rod's rescaling test -- their midpoints exactly, since the box search
    and the refinement run in dimensionless unknowns (the same floats and balls at every
    scale) and arb multiplies by powers of two exactly; radii within a factor of two (arb's
    radius rounding after the power of two is applied)."""
    unit = solve_cone(_rod(Fr(1), Fr(1), mu=Fr(1, 10)))
    sols = solve_cone(_rod(Fr(2) ** e, Fr(2) ** f, mu=Fr(1, 10)))
    assert unit.complete and unit.count == 1
    assert sols.complete and sols.count == 1, sols.summary()
    (u,), (s,) = unit.solutions, sols.solutions
    assert s.modes == u.modes == ("slip", "slip") and not s.exact
    pairs = [(s.reactions, u.reactions, e + f),
             (sum(s.tangential, ()), sum(u.tangential, ()), e + f),
             (sum(s.tangential_accelerations, ()), sum(u.tangential_accelerations, ()), f),
             (sum(s.directions.values(), ()), sum(u.directions.values(), ()), 0)]
    for got, want, k in pairs:
        for g, w in zip(got, want, strict=True):
            assert _same_scaled(g, w, k), (g, w, k)
    assert sols.residual == unit.residual < 1e-15


# The tripod of benchmarks/bench_cone.py: three feet at height -1/2 under a box of
# half-sizes (1, 1, 1/2), mu = 1/3, gravity 10; pushed by (2, 1) it stays in a continuum
# of reactions (three feet, six tangential unknowns, three equations), pushed by (8, 1)
# (> mu N = 10/3 in all) it slides on all three feet: p = 3 > max_slipping, so that
# combination is searched and verified, never proven -- complete=False with that reason.
_TRIPOD = [(Fr(1), Fr(0), Fr(-1, 2)), (Fr(-1, 2), Fr(7, 8), Fr(-1, 2)),
           (Fr(-1, 2), Fr(-7, 8), Fr(-1, 2))]


@functools.cache
def _tripod_answer(e, f, push):
    m, sf = Fr(2) ** e, Fr(2) ** f
    F, tau = ((push, 1, -10), (0, Fr(1, 2) if push == 2 else 0, Fr(1, 3)))
    prob = body(m, box_inverse_inertia(1, Fr(1), Fr(1), Fr(1, 2)) / m, _TRIPOD, [Z] * 3,
                tangents={j: (X, Y) for j in range(3)}, sticking=range(3), mu=(Fr(1, 3),) * 3,
                F=tuple(v * m * sf for v in F), tau=tuple(v * m * sf for v in tau))
    return solve_cone(prob)


@pytest.mark.parametrize("e, f", [(-1000, 0), (1000, -1000), (-30, 700)])
def test_tripod_at_extreme_scales_gives_the_unit_answer(e, f):
    """Three contacts at masses 2^e and forces 2^(e + f) (the rod's rescaling test): the same
    continuum (all stick, the same dimension) and the same sliding solution (its balls'
    midpoints scaled exactly), both complete=False with only the reason that three
    contacts slip beyond max_slipping.  Before, at these scales the two-slipping
    combinations were left undecided too and the sliding solution was not found at all
    (count 0 where the unit scale has 1)."""
    for push in (2, 8):
        unit, sols = _tripod_answer(0, 0, push), _tripod_answer(e, f, push)
        assert not sols.complete and sols.count == unit.count
        assert len(sols.reasons) == len(unit.reasons) == 1
        assert "3 contacts slip (more than max_slipping = 2)" in sols.reasons[0]
        assert [(c.modes, c.dimension) for c in sols.continua] == \
            [(c.modes, c.dimension) for c in unit.continua]
        assert [s.modes for s in sols.solutions] == [s.modes for s in unit.solutions]
        for s, u in zip(sols.solutions, unit.solutions, strict=True):
            assert all(_same_scaled(g, w, e + f) for g, w in zip(s.reactions, u.reactions,
                                                                 strict=True))
            assert all(_same_scaled(g, w, f) for g, w in
                       zip(sum(s.tangential_accelerations, ()),
                           sum(u.tangential_accelerations, ()), strict=True))
    assert _tripod_answer(0, 0, 8).count == 1 and _tripod_answer(0, 0, 2).count == math.inf


@pytest.mark.slow
def test_motion_boxes_exclude_the_diagonal_slide_at_any_scale():
    """The staying box of tests/test_cone_complete.py (P = 0.2 < mu m g, the diagonal cfr, cbl
    slipping, cfl, cbr open): no planar motion fits, proven there by the branch and bound
    over the motion directions. At mass 2^-600 and forces 2^0 (W by 2^600, c by 2^600,
    derived in the rod's rescaling test) the combination is as empty; the proof failed at
    every scale but the unit one (its float LPs' margins mixed reactions and accelerations),
    and is now run on the normalised problem (W, H and c over their largest powers of two),
    the same at every scale."""
    import test_cone_scenes as t

    from ncopt._common.deadline import Deadline
    from ncopt.lcp.exact import to_fraction
    from ncopt.solvers._cone_data import ConeProblem, build_system
    from ncopt.solvers._cone_motion import motion_excludes
    from ncopt.solvers.cone_route import cone_problem_of

    prob = cone_problem_of(t._box(mu=0.3, P=0.2, hp=0.1).problem())

    def scaled(a, k):
        return np.array([to_fraction(v) * Fr(2) ** k for v in a.flat],
                        dtype=object).reshape(a.shape)

    big = ConeProblem(scaled(prob.W, 600), scaled(prob.H, 600), scaled(prob.c, 600),
                      kinds=prob.kinds, sticking=prob.sticking, mu=prob.mu)
    assert motion_excludes(big, build_system(big, ("open", "slip", "slip", "open")),
                           Deadline(None))


@pytest.mark.parametrize("e", [-1021, -30, 0, 1060, 2000])
def test_uniqueness_proof_of_an_off_centre_contact_holds_at_every_mass(e):
    """One contact at p = (1, 0, -1) from the centre of a body of mass M = 2^e (inverse
    inertia 3/M), mu = 1/4, gravity 10 M and a push (2 M, M): the contact's normal and
    tangential accelerations are coupled by the rotation (p x n = (0, -1, 0) and p x t1 =
    (0, -1, 0) share a component), so the decoupled proof does not apply and the LMI's
    weights prove De Saxce's map strongly monotone.  W = W1/M exactly (the rod's rescaling test),
    so the proof -- a statement about W and mu only, with the weights' eps scaling by
    1/M -- holds at every M.  At M = 2^-1021 the float W + W^T overflowed ("singular in
    floats") and at M = 2^2000 analyse raised OverflowError; W is now divided by the
    power of two of its largest entry before the LMI.  The slip's reaction scales by M."""
    m = Fr(2) ** e

    def particle(m):
        return body(m, np.diag([Fr(3)] * 3).astype(object) / m, [(1, 0, -1)], [Z],
                    tangents={0: (X, Y)}, sticking=(0,), mu=(Fr(1, 4),),
                    F=(2 * m, m, -10 * m))

    unit, sols = solve_cone(particle(Fr(1))), solve_cone(particle(m))
    assert unit.complete_by and "strongly monotone" in unit.uniqueness
    assert sols.complete and sols.count == 1
    assert (sols.complete_by, sols.uniqueness) == (unit.complete_by, unit.uniqueness)
    (s,), (u,) = sols.solutions, unit.solutions
    assert s.modes == u.modes == ("slip",)
    assert all(_same_scaled(g, w, e) for g, w in zip(s.reactions, u.reactions, strict=True))


@pytest.mark.parametrize("e, f", [(0, 0), (-1000, 0), (1000, -1000), (-600, 1000)])
def test_rod_at_the_cone_edge_says_incomplete_at_every_scale_never_two(e, f):
    """The rod pushed by (3/2, 13/2) at B with mu = 1/2 (unit scale; formulas of
    tests/test_circular_cone.py, m = L = 1, I_z = 1/3, N = 5): A sticks, B slips along +y
    with w = 2 L (F_y - mu N_B)/(m L^2 + I_z) = (3/2)(13/2 - 5/2) = 6, a_B = (0, 2 L w) =
    (0, 12), T_A = (-F_x, m L w - F_y + mu N_B) = (-3/2, 2): |T_A| = 5/2 = mu N_A, A is
    exactly on its cone.  The solution is unique (with N fixed the tangential problem is a
    strictly convex program), but the (slip, slip) equations hold the same state as a root
    with A's slip rate 0 -- a regular root of equations that do not see the sign of s --
    so no box around it is excluded or proven: the answer must be count 1 with
    complete=False and that reason, at every scale.  It was count 2: Krawczyk on a float
    x~ outside a box refined below the floats' resolution "proved" a (slip, slip) solution
    with slip rate 7e-33."""
    sm, sf = Fr(2) ** e, Fr(2) ** f
    sols = solve_cone(_rod(sm, sf, Fx=Fr(3, 2), Fy=Fr(13, 2)))
    assert sols.count == 1 and not sols.complete, sols.summary()
    assert any("mode ('slip', 'slip')" in r and "singular or tangential" in r
               for r in sols.reasons)
    (s,) = sols.solutions
    assert s.exact and s.modes == ("stick", "slip")
    assert _q(s.tangential) == ((Fr(-3, 2) * sm * sf, 2 * sm * sf), (0, Fr(-5, 2) * sm * sf))
    assert _q(s.tangential_accelerations) == ((0, 0), (0, 12 * sf))


# -- residuals are scale-free, huge and tiny forces -------------------------------------------
@pytest.mark.parametrize("m", [1e150, 2.0 ** 1000, 1e-150])
def test_residual_of_a_slipping_particle_is_scale_free(m):
    """A particle of mass m, gravity 10, a push 5 m along x, mu = 1/4: N = 10 m and
    |F_t| = 5 m > mu N = 2.5 m, so it slips along x with m a_t = 5 m - 2.5 m, a_t = 2.5.
    The residual compares force errors with the forces and acceleration errors with the
    accelerations, so it is a few ulps at every m (it was inf at m = 2^1000: the cone's
    error in newtons over a scale in m/s^2, and a norm that overflowed)."""
    prob = body(m, np.eye(3, dtype=object) / m, [(0, 0, 0)], [Z], tangents={0: (X, Y)},
                sticking=(0,), mu=(0.25,), F=(5 * m, 0, -10 * m))
    sols = solve_cone(prob)
    (s,) = sols.solutions
    assert s.modes == ("slip",)
    assert _f(s.tangential_accelerations[0][0]) == pytest.approx(2.5, rel=1e-15)
    assert sols.residual < 1e-15


def test_residual_of_a_scene_at_mass_1e150_is_a_few_ulps():
    """The scene particle of tests/test_cone_scenes.py (incline 0.3, mu = 1/2) at
    m = 1e150 pushed by 4e150 sideways slips (|f| = m sqrt((g sin a)^2 + 16) > mu m g
    cos a); its solution is exact to rounding, so the residual is a few ulps (it was
    7.8e133: the cone's error in newtons divided by an acceleration scale)."""
    from test_cone_scenes import _particle as scene_particle

    import ncopt

    sols = ncopt.solve(scene_particle(0.3, 0.5, 4e150, 1e150).problem())
    assert sols.complete and sols[0].modes == {"plane": "slip"}
    assert sols.residual < 1e-15


def test_entry_beyond_the_float_range_is_refused_by_name():
    """A subnormal mass m = 2^-1040 makes W = 1/m = 2^1040, beyond the doubles: the
    solver's searches run in floats, so the problem is refused with a ProblemError naming
    W (it was flint's OverflowError from inside ConeProblem)."""
    m = Fr(2) ** -1040  # exact, as a scene's exact reduction gives it
    with pytest.raises(ProblemError, match=r"W entry \(0, 0\) is beyond the float range"):
        body(m, np.eye(3, dtype=object) / m, [(0, 0, 0)], [Z], tangents={0: (X, Y)},
             sticking=(0,), mu=(0.25,), F=(5 * m, 0, -10 * m))


# -- brute force over modes, one sticking contact on a random rigid body ----------------------
def _columns(W, combo, mu, d, k=1):
    """Columns of L(d) u = c (unknowns: gdd, a_t when open; N, T when stuck; N, s when
    slipping): a - W r = c with r = (N, T), T = -mu N d, a_t = s d."""
    n = W.shape[0]
    e = np.eye(n)
    (mode,) = combo
    if mode == "open":
        return np.column_stack([e[:, 0], e[:, 1], e[:, 2]])
    if mode == "stick":
        return np.column_stack([-W[:, 0], -W[:, 1], -W[:, 2]])
    return np.column_stack([-W[:, 0] + mu * W[:, 1:3] @ d, e[:, 1:3] @ d])


def _brute_one_contact(W, c, mu):
    """Every solution (mode, N, T) of one sticking contact, independently: open and stick
    are linear solves; slip solves det [L(theta) | c] = 0, a trigonometric polynomial of
    degree <= 2 (its 5 Fourier coefficients from 8 samples), as a quartic in e^{i theta}."""
    out = []
    x = c
    if x[0] >= 0:
        out.append(("open", 0.0, np.zeros(2)))
    r = np.linalg.solve(W, -c)
    if r[0] > 0 and math.hypot(r[1], r[2]) <= mu * r[0]:
        out.append(("stick", r[0], r[1:]))

    def det(th):
        d = np.array([math.cos(th), math.sin(th)])
        return np.linalg.det(np.column_stack([_columns(W, ("slip",), mu, d), c]))

    samples = np.array([det(2 * math.pi * i / 8) for i in range(8)])
    co = np.fft.fft(samples) / 8
    assert np.abs(co[3:6]).max() < 1e-9 * np.abs(co).max()  # degree 2, as derived
    for z in np.roots([co[2], co[1], co[0], co[7], co[6]]):
        if abs(abs(z) - 1) > 1e-6:
            continue
        th = math.atan2(z.imag, z.real)
        for _ in range(20):
            h = 1e-7
            slope = (det(th + h) - det(th - h)) / (2 * h)
            if slope == 0:
                break
            th -= det(th) / slope
        d = np.array([math.cos(th), math.sin(th)])
        L = _columns(W, ("slip",), mu, d)
        (N, s), *_ = np.linalg.lstsq(L, c, rcond=None)
        if np.linalg.norm(L @ [N, s] - c) < 1e-8 and N > 1e-9 and s > 1e-9:
            if not any(m == "slip" and abs(n - N) < 1e-7 for m, n, _t in out):
                out.append(("slip", N, -mu * N * d))
    return out


def _random_body(seed):
    """One contact (normal z, tangents x, y) at a random point of a random rigid body with
    a random applied wrench; data rational (limit_denominator), mu in (0.2, 3)."""
    rng = np.random.default_rng(seed)

    def q(v, den=8):
        return Fr(float(v)).limit_denominator(den)

    A = rng.normal(size=(3, 3))
    Iinv = np.linalg.inv(A @ A.T + 0.05 * np.eye(3))
    Iinv = np.array([[q(v, 16) for v in row] for row in Iinv], dtype=object)
    Iinv = (Iinv + Iinv.T) / 2
    p = tuple(q(v) for v in rng.normal(size=3) * [2, 2, 1])
    F = tuple(q(v) for v in rng.normal(size=3) * 3)
    tau = tuple(q(v) for v in rng.normal(size=3) * 3)
    mu = q(rng.uniform(0.2, 3))
    return body(1, Iinv, [p], [Z], tangents={0: (X, Y)}, sticking=(0,), mu=(mu,), F=F,
                tau=tau)


# seeds 77, 105, 138 have three solutions (found by the brute force), the others one
@pytest.mark.parametrize("seed", [0, 1, 2, 3, 77, 105, 138, 170, 184])
def test_one_contact_on_a_random_body_against_the_quartic_brute_force(seed):
    prob = _random_body(seed)
    W, _H, c = prob.floats()
    ref = _brute_one_contact(W, c, float(prob.mu[0]))
    assert len(ref) == (3 if seed in (77, 105, 138, 170, 184) else 1)
    for uniqueness in (True, False):
        sols = solve_cone(prob, uniqueness=uniqueness)
        assert sols.complete and not sols.continua and len(sols.solutions) == len(ref)
        for mode, N, T in ref:
            assert any(s.modes == (mode,) and abs(_f(s.reactions[0]) - N) < 1e-7
                       and np.allclose([_f(v) for v in s.tangential[0]], T, atol=1e-7)
                       for s in sols.solutions), (mode, N, T, sols.summary())
