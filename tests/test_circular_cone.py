"""The circular Coulomb cone at 3D sticking contacts (issue 21), in contact space.

Every expected value is derived here by Newton-Euler (tests/cone_bodies.py builds the
contact space of one rigid body at rest from the same equations); conventions: N the
normal reaction, T the tangential one in the contact's (t1, t2) basis, a_t the tangential
acceleration of the contact point; at rest ``|T| <= mu N``; a slipping contact has
``T = -mu N a_t/|a_t|``.
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from cone_bodies import X, Y, Z, body, box_inverse_inertia
from cone_bodies import as_float as _f
from cone_bodies import as_fraction as _q

import ncopt
from ncopt.errors import ProblemError
from ncopt.solvers.circular_cone import ConeProblem, pyramid_mapping, solve_cone
from ncopt.solvers.results import Status


def _only(sols):
    assert sols.count == 1 and sols.complete, sols.summary()
    return sols.solutions[0]




# -- a particle at rest on an incline, pushed sideways -------------------------------------
# Incline frame: n = z, t1 = up the slope, t2 = horizontal along the slope.  Gravity
# (m g) has the components -m g sin(alpha) along t1 and -m g cos(alpha) along n; the push
# P acts along t2.  Normal: m gdd = N - m g cos = 0, so N = m g cos(alpha).  Tangential:
# m a_t = F_t + T with F_t = (-m g sin(alpha), P).
#   stays (a_t = 0): T = -F_t, allowed iff |F_t| <= mu N;
#   else it slips with T = -mu N d and m s d = F_t - mu N d: d = F_t/|F_t|,
#   s = (|F_t| - mu N)/m -- along the applied tangential force.
# With sin = 3/5, cos = 4/5, m = 1, g = 10: N = 8, F_t = (-6, P).
def _incline(P, mu, m=1, g=10):
    sa, ca = Fr(3, 5), Fr(4, 5)
    F = (-m * g * sa, P, -m * g * ca)
    return body(m, np.eye(3, dtype=object), [(0, 0, 0)], [Z], tangents={0: (X, Y)},
                sticking=(0,), mu=(mu,), F=F)


@pytest.mark.parametrize("P, mu", [(Fr(0), Fr(1)), (Fr(3), Fr(1)), (Fr(5), Fr(1)),
                                   (Fr(8), Fr(5, 4)), (Fr(8), Fr(1, 2)), (2.5, 0.9)])
def test_particle_on_incline_pushed_sideways(P, mu):
    s = _only(solve_cone(_incline(P, mu)))
    Ft = np.array([-6.0, float(P)])
    N = 8.0
    assert _f(s.reactions[0]) == N
    if np.linalg.norm(Ft) <= float(mu) * N:
        assert s.modes == ("stick",)
        assert np.allclose([_f(v) for v in s.tangential[0]], -Ft)
        assert [_f(v) for v in s.tangential_accelerations[0]] == [0.0, 0.0]
    else:
        d = Ft / np.linalg.norm(Ft)
        assert s.modes == ("slip",)
        assert np.allclose([_f(v) for v in s.directions[0]], d, rtol=1e-13)
        assert np.allclose([_f(v) for v in s.tangential_accelerations[0]],
                           (np.linalg.norm(Ft) - float(mu) * N) * d, rtol=1e-12)
        assert np.allclose([_f(v) for v in s.tangential[0]], -float(mu) * N * d, rtol=1e-12)


def test_particle_slip_direction_rational_is_exact():
    """F_t = (-6, 8), |F_t| = 10 > mu N = 4: a_t = 6 (-3/5, 4/5) exactly."""
    s = _only(solve_cone(_incline(Fr(8), Fr(1, 2))))
    assert s.exact and _q(s.directions[0]) == (Fr(-3, 5), Fr(4, 5))
    assert _q(s.tangential_accelerations[0]) == (Fr(-18, 5), Fr(24, 5))


def test_particle_threshold_exact_and_one_ulp_each_side():
    """mu = 5/4, P = 8: |F_t| = 10 = mu N exactly -- it stays, on the cone's boundary.

    One ulp more push slips (s = |F_t| - 10 > 0, tiny); one ulp less stays strictly.
    """
    s = _only(solve_cone(_incline(8.0, 1.25)))
    assert s.modes == ("stick",) and s.exact
    T = s.tangential[0]
    assert _q(T[0] ** 2 + T[1] ** 2) == 100  # on the boundary, decided exactly
    up = _only(solve_cone(_incline(math.nextafter(8.0, 9.0), 1.25)))
    assert up.modes == ("slip",)
    assert 0 < _f(up.tangential_accelerations[0][1]) < 1e-14
    down = _only(solve_cone(_incline(math.nextafter(8.0, 7.0), 1.25)))
    assert down.modes == ("stick",)


def test_bilateral_sticking_contact_pulled():
    """A particle on a bilateral guide pulled off it with 1: gdd = N + 1 = 0, N = -1,
    |N| = 1; the tangential load (1/2, 0) stays iff 1/2 <= mu |N|."""
    prob = ConeProblem(np.eye(3), np.zeros((3, 1)), [1, Fr(1, 2), 0], kinds=("bilateral",),
                       sticking=(0,), mu=(Fr(1, 2),))
    s = _only(solve_cone(prob))
    assert s.modes == ("stick",) and _q(s.reactions) == (-1,)
    assert _q(s.tangential[0]) == (Fr(-1, 2), 0)
    s = _only(solve_cone(ConeProblem(np.eye(3), np.zeros((3, 1)), [1, Fr(1, 2), 0],
                                     kinds=("bilateral",), sticking=(0,), mu=(Fr(1, 4),))))
    assert s.modes == ("slip",) and _q(s.tangential_accelerations[0]) == (Fr(1, 4), 0)


# -- a rod lying on two contacts: a slip direction not along the applied force -------------
# A rigid rod (m = 1) along x with contacts A = (-1, 0, 0) and B = (1, 0, 0) at the height of
# its centre of mass, inertia Iz = 1/3 (Ix = 1 does not enter), gravity 10: N_A = N_B = 5
# (no friction moment about x or y, the contacts are on the axis).  A force (Fx, Fy) acts
# at B: torque L Fy about z.  Horizontal Newton-Euler with a_A = (ax, ay - L w),
# a_B = (ax, ay + L w) (w the yaw acceleration):
#   m a = F + T_A + T_B,   Iz w = L Fy - L T_Ay + L T_By.
# Mode (A sticks, B slips): a_A = 0 gives ax = 0, ay = L w, so a_B = (0, 2 L w): B slips
# along +y whatever Fx -- NOT along the applied force (Fx, Fy).  T_B = (0, -mu N_B);
# T_Ax = -Fx; adding L times the y equation to the moment equation:
#   (m L^2 + Iz) w = 2 L (Fy - mu N_B),   T_Ay = m L w - Fy + mu N_B,
# valid iff w > 0 and |T_A| <= mu N_A.  With Fx = 1, Fy = 4, mu = 1/2: w = 9/4,
# T_A = (-1, 3/4), |T_A|^2 = 25/16 <= 25/4, a_B = (0, 9/2).  Uniqueness: the normal and
# tangential parts decouple (contacts at the centre's height), and with N fixed maximal
# dissipation is the optimality condition of min 1/2 T'W_tt T + c_t'T s.t. |T_j| <= mu N_j
# (strictly convex, W_tt > 0): one solution.
def _rod(Fx, Fy, mu, g=10):
    Iinv = np.diag([1, 3, 3]).astype(object)
    return body(1, Iinv, [(-1, 0, 0), (1, 0, 0)], [Z, Z], tangents={0: (X, Y), 1: (X, Y)},
                sticking=(0, 1), mu=(mu, mu), F=(Fx, Fy, -g), tau=(0, 0, Fy))


def test_rod_two_contacts_slip_direction_not_along_force():
    s = _only(solve_cone(_rod(Fr(1), Fr(4), Fr(1, 2))))
    assert s.exact and s.modes == ("stick", "slip")
    assert _q(s.tangential) == ((-1, Fr(3, 4)), (0, Fr(-5, 2)))
    assert _q(s.tangential_accelerations) == ((0, 0), (0, Fr(9, 2)))
    assert _q(s.directions[1]) == (0, 1)


def _convex_reference(prob, N):
    """T minimising 1/2 T'W_tt T + c_t'T with |T_j| <= mu_j N_j (cvxpy, independent)."""
    import cvxpy as cp

    W, _H, c = prob.floats()
    k = prob.k
    Wtt = W[k:, k:]
    ct = c[k:] + W[k:, :k] @ N
    T = cp.Variable(2 * prob.m)
    cons = [cp.norm(T[2 * u:2 * u + 2]) <= float(prob.mu[u]) * N[j]
            for u, j in enumerate(prob.sticking)]
    cp.Problem(cp.Minimize(0.5 * cp.quad_form(T, cp.psd_wrap(Wtt)) + ct @ T), cons).solve()
    return T.value


@pytest.mark.parametrize("Fx, Fy, mu", [(Fr(1), Fr(4), Fr(1, 10)), (Fr(-2), Fr(3), Fr(1, 5)),
                                        (Fr(3), Fr(1, 2), Fr(1, 4))])
def test_rod_both_slip_matches_convex_program(Fx, Fy, mu):
    """Both ends slipping (p = 2, branch and bound): against the convex program."""
    prob = _rod(Fx, Fy, mu)
    s = _only(solve_cone(prob))
    T = _convex_reference(prob, np.array([5.0, 5.0]))
    got = np.array([_f(v) for pair in s.tangential for v in pair])
    assert np.allclose(got, T, atol=1e-4)  # the interior-point solver's tolerance


def test_rod_at_rest_axial_force_is_indeterminate():
    """No load: both ends stick; T_Ax = -T_Bx (the rod squeezed along itself) is free, the
    rest is unique (N = 5, T_y = 0, accelerations 0)."""
    sols = solve_cone(_rod(Fr(0), Fr(0), Fr(1, 2)))
    assert sols.complete and sols.count == math.inf and not sols.solutions
    (c,) = sols.continua
    assert c.modes == ("stick", "stick") and c.dimension == 1
    assert c.unique["reactions"] == (True, True)
    assert c.unique["tangential"] == ((False, True), (False, True))
    assert all(all(p) for p in c.unique["tangential_accelerations"])


# -- a ball at rest on an incline ----------------------------------------------------------
# Uniform ball, radius r, mass m, I = 2/5 m r^2, contact p = (0, 0, -r) from its centre;
# incline frame with t1 down the slope: gravity (m g sin, 0, -m g cos).  Rolling (the
# contact sticks): m a = m g sin + T, I w = r T... with the contact point at rest,
# a = r w (w about -y), so m a = m g sin + T and (2/5) m r^2 (a/r) = -r T: T = -(2/5) m a,
# a = (5/7) g sin, T = -(2/7) m g sin; N = m g cos.  Stays rolling iff
# (2/7) tan(alpha) <= mu.  Else it slips down: T = -mu N, a_centre = g (sin - mu cos),
# contact point a_t = a_centre - r^2 mu N / I = g sin - (7/2) mu g cos > 0.
def _ball(mu, m=1, r=1, g=10):
    sa, ca = Fr(3, 5), Fr(4, 5)  # tan = 3/4: threshold mu = 3/14
    Iinv = np.diag([Fr(5, 2) / (m * r * r)] * 3).astype(object)
    return body(m, Iinv, [(0, 0, -r)], [Z], tangents={0: (X, Y)}, sticking=(0,), mu=(mu,),
                F=(m * g * sa, 0, -m * g * ca))


@pytest.mark.parametrize("mu", [Fr(3, 14), Fr(1, 5), Fr(1, 4), 3 / 14,
                                math.nextafter(3 / 14, 0), math.nextafter(3 / 14, 1)])
def test_ball_on_incline_rolls_iff_mu_above_threshold(mu):
    s = _only(solve_cone(_ball(mu)))
    assert _q(s.reactions) == (8,)
    if Fr(mu) >= Fr(3, 14):
        assert s.modes == ("stick",) and _q(s.tangential[0]) == (Fr(-12, 7), 0)
    else:
        assert s.modes == ("slip",) and _q(s.directions[0]) == (1, 0)
        assert _q(s.tangential_accelerations[0]) == (6 - Fr(7, 2) * Fr(mu) * 8, 0)


# -- a box on four corners pushed at a height ----------------------------------------------
# Uniform box, m = 1, half-sizes a = b = h = 1/2, corners (+-a, +-b, -h); push P along x at
# the back face (x = -a), at height zP above the floor: torque (0, (zP - h) P, 0); gravity 10.
# * stays: a = 0 with N_total = m g, T_total = (-P, 0); the four corners carry it in a
#   continuum (4 N's for 3 equations, 8 T's for 3): admissible iff P <= mu m g (the T's
#   can be spread proportionally to N) and zP P <= a m g (moment about the front edge: the
#   back N's stay >= 0).  Accelerations unique (zero).
# * tips about the front edge (x = +a), front corners sticking, back ones open:
#   I_edge w = zP P - a m g, I_edge = I_yy + m (a^2 + h^2) = (4/3) m (a^2 + h^2); centre
#   acceleration w x (-a, 0, h) = (w h, 0, w a): T_x = m w h - P, N = m g + m w a in total,
#   the split of T_y between the two front corners free (a continuum of dimension 1).
def _box(P, zP, mu, m=1, g=10):
    a = b = h = Fr(1, 2)
    pts = [(sx * a, sy * b, -h) for sx in (1, -1) for sy in (1, -1)]
    return body(m, box_inverse_inertia(m, a, b, h), pts, [Z] * 4,
                tangents={j: (X, Y) for j in range(4)}, sticking=range(4), mu=[mu] * 4,
                F=(P, 0, -m * g), tau=(0, (zP - h) * P, 0))


@pytest.mark.slow
def test_box_on_four_corners_stays_in_a_continuum():
    """P = 2 <= mu m g = 5, zP P = 1 <= a m g = 5: the all-stick continuum, dimension 6."""
    sols = solve_cone(_box(Fr(2), Fr(1, 2), Fr(1, 2)), max_slipping=1)  # p >= 2: searched
    full = [c for c in sols.continua if c.modes == ("stick",) * 4]
    assert len(full) == 1 and full[0].dimension == 6
    c = full[0]
    assert c.unique["reactions"] == (False,) * 4
    assert all(all(p) for p in c.unique["tangential_accelerations"])
    assert not sols.solutions  # no isolated solution was found
    assert not sols.complete  # three and four slipping corners are searched, not proven
    assert any("more than max_slipping" in r for r in sols.reasons)
    Tsum = sum(_f(t[0]) for t in c.point.tangential)
    assert math.isclose(Tsum, -2.0, rel_tol=1e-12)
    assert math.isclose(sum(_f(v) for v in c.point.reactions), 10.0, rel_tol=1e-12)


@pytest.mark.slow
def test_box_on_four_corners_tips():
    """P = 4, zP = 2, mu = 1: zP P = 8 > a m g = 5; w = (8 - 5)/(4/3 * 1/2) = 9/2,
    T_x = 9/4 - 4 = -7/4, N = 10 + 9/4 = 49/4, |T_x| <= N: tips with the front corners
    sticking (gdd of the back corners 2 a w = 9/2)."""
    sols = solve_cone(_box(Fr(4), Fr(2), Fr(1)), max_slipping=1)
    tips = [c for c in sols.continua if c.modes == ("stick", "stick", "open", "open")]
    assert len(tips) == 1 and tips[0].dimension == 1
    p = tips[0].point
    assert sum(_q(p.reactions)) == Fr(49, 4)
    assert sum(_q(t[0]) for t in p.tangential) == Fr(-7, 4)
    assert _q(p.gap_accelerations[2]) == _q(p.gap_accelerations[3]) == Fr(9, 2)
    assert tips[0].unique["reactions"] == (True,) * 4
    assert tips[0].unique["tangential"][0] == (True, False)


# -- random problems against an independent brute force ------------------------------------
def _brute_force(prob, grid=720):
    """Every solution by sampling each slipping contact's angle densely and refining with
    Newton (floats; independent of the solver's algebra), for one sticking contact.

    For each mode combination and angle theta the linear system L(theta) u = c is solved
    by least squares; a root of its residual is refined with scipy's brentq on the signed
    residual along the one direction of the overdetermination.
    """
    from scipy.optimize import minimize_scalar

    W, H, c = prob.floats()
    found = []
    for mode in ("open", "stick", "slip"):
        if mode == "open":
            N, T = 0.0, np.zeros(2)
            a = c.copy()
            if a[0] >= -1e-12:
                found.append(("open", N, T))
            continue
        if mode == "stick":
            r = np.linalg.solve(W, -c)
            if r[0] > 0 and np.linalg.norm(r[1:]) <= float(prob.mu[0]) * r[0] + 1e-12:
                found.append(("stick", r[0], r[1:]))
            continue
        mu = float(prob.mu[0])

        def resid(th, mu=mu):
            d = np.array([math.cos(th), math.sin(th)])
            L = np.column_stack([-(W[:, 0] - mu * W[:, 1:] @ d), np.r_[0, d]])
            u = np.linalg.lstsq(L, c, rcond=None)[0]
            return float(np.linalg.norm(L @ u - c)), u

        ths = np.linspace(-math.pi, math.pi, grid, endpoint=False)
        vals = [resid(t)[0] for t in ths]
        for i in range(grid):
            if vals[i] <= vals[i - 1] and vals[i] <= vals[(i + 1) % grid]:
                res = minimize_scalar(lambda t: resid(t)[0],
                                      bracket=(ths[i] - 0.01, ths[i], ths[i] + 0.01),
                                      tol=1e-12)
                err, (N, s) = resid(res.x)
                if err < 1e-8 and N > 1e-9 and s > 1e-9:
                    d = np.array([math.cos(res.x), math.sin(res.x)])
                    found.append(("slip", N, -mu * N * d))
    return found


def _random_particle_like(rng):
    A = rng.normal(size=(3, 3))
    W = A @ A.T + 0.1 * np.eye(3)
    c = rng.normal(size=3)
    c[0] = -abs(c[0]) * rng.choice([1, -1], p=[0.8, 0.2])
    return ConeProblem(W, np.zeros((3, 1)), c, kinds=("unilateral",), sticking=(0,),
                       mu=(float(rng.uniform(0.2, 1.5)),))


@pytest.mark.parametrize("seed", range(12))
def test_random_one_contact_against_brute_force(seed):
    """Coupled normal/tangential W (random SPD): every brute-force solution is found and
    every solution found satisfies the equations and the friction law."""
    prob = _random_particle_like(np.random.default_rng(seed))
    sols = solve_cone(prob)
    assert sols.complete
    assert sols.residual < 1e-9
    ours = [(s.modes[0], _f(s.reactions[0]), np.array([_f(v) for v in s.tangential[0]]))
            for s in sols.solutions]
    ref = _brute_force(prob)
    assert len(ref) == len(ours), (ref, ours)
    for mode, N, T in ref:
        assert any(m == mode and abs(N - n) < 1e-6 and np.allclose(T, t, atol=1e-6)
                   for m, n, t in ours), (mode, N, T, ours)


# -- the pyramid ---------------------------------------------------------------------------
def test_pyramid_converges_to_the_circular_cone():
    """The particle pushed along (-6, 7) with mu = 1 slips (|F_t| = sqrt 85 > N = 8).

    Slipping on the pyramid, T lies on the polygon's boundary: mu N cos(pi/d) <= |T| <= mu N
    (the inradius and the circumradius); the slip direction converges as d grows."""
    prob = _incline(Fr(7), Fr(1))
    circ = _only(solve_cone(prob)).floats()
    errors = []
    for edges in (8, 32, 128):
        pyr = pyramid_mapping(prob, edges)
        s = ncopt.solve(pyr.mapping, method="lemke").solutions[0]
        ph = pyr.physics(s.x, s.y)
        assert ph["modes"] == ("slip",)
        errors.append(math.acos(min(1.0, float(ph["directions"][0] @ circ["directions"][0]))))
        ratio = np.linalg.norm(ph["tangential"][0]) / np.linalg.norm(circ["tangential"][0])
        assert math.cos(math.pi / edges) - 1e-9 <= ratio <= 1 + 1e-9
    assert errors[2] <= errors[0] and errors[2] < 0.05


def test_pyramid_sticks_inside_its_polygon():
    """|F_t| = 6 < mu N = 10 cos(pi/8): the pyramid with 8 edges sticks too, T = -F_t.

    The LCP has several solutions (T = (6, 0) is spread over the edges in several ways);
    every one has the same physics."""
    pyr = pyramid_mapping(_incline(Fr(0), Fr(5, 4)), 8)
    sols = ncopt.solve(pyr.mapping, method="enumerate")
    assert sols.complete and sols.count >= 1
    for s in sols.solutions:
        ph = pyr.physics(s.x, s.y)
        assert ph["modes"] == ("stick",) and np.allclose(ph["tangential"][0], [6.0, 0.0])


# -- limits and input checks ---------------------------------------------------------------
def test_time_limit_zero_stops_and_says_so():
    sols = solve_cone(_incline(Fr(3), Fr(1)), time_limit=0)
    assert sols.status is Status.LIMIT_REACHED and not sols.complete
    assert "time limit" in sols.reasons[0]


@pytest.mark.parametrize("kwargs, match", [
    ({"mu": (0,)}, "mu of a sticking contact"),
    ({"sticking": (1,)}, "sticking must hold"),
    ({"kinds": ("sideways",)}, "kinds must be"),
    ({"c": [1, 2]}, "c must have 3"),
])
def test_bad_input_names_the_argument(kwargs, match):
    args = {"W": np.eye(3), "H": np.zeros((3, 1)), "c": [-1, 0, 0], "kinds": ("unilateral",),
            "sticking": (0,), "mu": (1,)}
    args.update(kwargs)
    with pytest.raises(ProblemError, match=match):
        ConeProblem(**args)


def test_friction_of_a_sticking_contact_in_H_is_refused():
    with pytest.raises(ProblemError, match="H must be zero"):
        ConeProblem(np.eye(3), np.ones((3, 1)), [-1, 0, 0], kinds=("unilateral",),
                    sticking=(0,), mu=(1,))


def test_balls_are_refused():
    from flint import arb

    with pytest.raises(ProblemError, match="exact data"):
        ConeProblem(np.eye(3), np.zeros((3, 1)), [arb(-1, 0.1), 0, 0], kinds=("unilateral",),
                    sticking=(0,), mu=(1,))
