"""Hostile audit of issue 19 (exact for the parameters given; thresholds as brackets).

Every expected value is a closed form derived in the docstring and evaluated exactly
(Fractions) or rigorously (python-flint Arb balls at 300 bits) at the exact binary
values of the float inputs; ncopt must agree on each side of every threshold.
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import pytest
from conftest import PROBLEMS

import ncopt

ROD = PROBLEMS / "painleve_rod.py"
DISK = PROBLEMS / "disk_floor.py"
TRIPOD = PROBLEMS / "tripod_slide.py"
BLOCK = PROBLEMS / "block_incline.py"


def up(x):
    return math.nextafter(x, math.inf)


def down(x):
    return math.nextafter(x, -math.inf)


def floats_around(star):
    """The largest float below the exact value ``star`` (a Fraction, or an Arb ball far
    narrower than an ulp) and the smallest float above it."""
    if isinstance(star, Fr):
        lo = float(star)
        while Fr(lo) >= star:
            lo = down(lo)
        hi = up(lo)
        while Fr(hi) <= star:
            hi = up(hi)
        return lo, hi
    lo = float(star.mid())
    while not star > lo:
        lo = down(lo)
    hi = up(lo)
    assert star < hi
    return lo, hi


def inside(t, star) -> bool:
    if isinstance(star, Fr):
        return Fr(t.low) <= star <= Fr(t.high)
    return bool(star > t.low and star < t.high)


@pytest.fixture(scope="module")
def rod():
    return ncopt.load_scene(ROD)


@pytest.fixture(scope="module")
def disk():
    return ncopt.load_scene(DISK)


@pytest.fixture(scope="module")
def tripod():
    return ncopt.load_scene(TRIPOD)


# -- parameters given exactly --------------------------------------------------------
def test_a_fraction_parameter_is_exact_not_its_nearest_float(disk):
    """problems/disk_floor.py (Newton-Euler in its docstring): at rest the disk rolls iff
    mu >= gt / (3 gn); gt = gn = 1 puts the threshold at 1/3.  mu = Fraction(1, 3) - 1e-30
    must slip and 1/3 + 1e-30 roll -- both round to float(1/3), which is below 1/3 (it
    slips), so the problem used to be built for float(1/3): the second answer, "slip",
    was wrong for the parameter given.  At mu = 1/3 exactly the rolling solution has
    F = -m gt / 3 = -mu N on the cone's edge (slipping with zero slip acceleration is
    the same motion): one solution."""
    eps = Fr(1, 10**30)
    below = ncopt.solve(disk.problem(mu=Fr(1, 3) - eps, gt=1, gn=1))
    above = ncopt.solve(disk.problem(mu=Fr(1, 3) + eps, gt=1, gn=1))
    assert below.complete and below.solutions[0].modes == {"floor": "slip"}
    assert above.complete and above.solutions[0].modes == {"floor": "stick"}
    at = ncopt.solve(disk.problem(mu=Fr(1, 3), gt=1, gn=1))
    assert at.complete and at.count == 1
    assert at.solutions[0].tangential_reactions[0] == pytest.approx(-1 / 3, rel=1e-15)
    # a Fraction that is a float is that float; an int is exact
    assert disk.problem(mu=Fr(1, 4), gt=3, gn=1).exactness == "exact"
    assert ncopt.solve(disk.problem(mu=Fr(1, 4), gt=3, gn=1)).count == 1


@pytest.mark.parametrize("value", [10**400, -(10**400), Fr(10**400, 3)],
                         ids=["1e400", "-1e400", "1e400/3"])
def test_a_number_beyond_the_float_range_is_a_named_error(rod, value):
    """float(10**400) raises OverflowError: it came out of Parameters.validate as a bare
    traceback; it must be a SceneError naming the parameter (and an OptionError naming
    the interval for thresholds)."""
    with pytest.raises(ncopt.SceneError, match="parameter 'mu' must be finite"):
        rod.problem(mu=value)
    with pytest.raises(ncopt.OptionError, match="interval must be two finite numbers"):
        ncopt.thresholds(rod, "mu", (1, value))


# -- the slip at the instant ---------------------------------------------------------
@pytest.mark.parametrize("thetadot", [1e10, 1e16, 1e17])
def test_a_fast_turning_rod_still_slides(rod, thetadot):
    """problems/painleve_rod.py: qdot = (-1 - l sin(th) thd, l cos(th) thd, thd), so the
    end's slip x' + l sin(th) th' is exactly -1 (the leading end slides) at every
    thetadot.  The float check |v| <= 1e-9 max|qdot| called it zero from thetadot ~ 1e9
    (and at 1e17 the float slip is 0.0 by cancellation), so the rod was made to stick.
    Sliding, with gdd = a N + c, a = 1 + (l^2/k^2) cos th (cos th - mu sin th) < 0 at
    th = 1.1, mu = 2 (above the threshold 1.3335), and c = l sin(th) thd^2 - g > 0:
    two solutions, N = 0 (lift-off) and N = -c / a."""
    import flint

    prob = rod.problem(thetadot=thetadot, theta=1.1, mu=2.0)
    assert prob.sticking == ()
    sols = ncopt.solve(prob)
    with flint.ctx.workprec(300):
        th, k = flint.arb(1.1), flint.arb(1 / math.sqrt(3))
        a = 1 + th.cos() * (th.cos() - 2 * th.sin()) / k**2
        c = th.sin() * flint.arb(thetadot) ** 2 - flint.arb(9.81)
        n_star = float((-c / a).mid())
    assert sols.complete and sols.count == 2
    assert sorted(s.reactions[0] for s in sols.solutions) == [0.0, pytest.approx(n_star, rel=1e-12)]
    assert ncopt.certify(prob).is_p is False


# -- thresholds by bisection -----------------------------------------------------------
def slanted_root():
    """tests/test_exact_mechanism.py's slanted particle with a = sqrt(2): A* = 1 + a^2 -
    a^2 mu = 3 - 2 mu, zero at mu = 1.5 (a float), where the balls contain 0 at every
    precision (certify: undecided) -- the threshold is exactly 1.5."""
    from test_exact_mechanism import slanted_particle

    return slanted_particle(root=True)


@pytest.mark.parametrize("interval, samples", [((1.0, 2.0), 9), ((1.2, 1.8), 2),
                                               ((1.2, 1.7), 6)])
def test_an_undecided_threshold_point_is_one_threshold(interval, samples):
    """mu = 1.5 is a grid point (first case), the first midpoint (second) or a grid point
    computed by linspace (third): the bisection stopped there from both sides and listed
    two thresholds (P -> undecided, undecided -> not P) for the one change at 1.5, or (a
    midpoint) one wide bracket with an undecided side.  Now one bracket around 1.5,
    relative width <= 1e-12, P below, not P above, undecided at it."""
    res = ncopt.thresholds(slanted_root(), "mu", interval, samples=samples, s=2.0)
    (t,) = res.points
    assert t.low < 1.5 < t.high and t.relative_width <= 1e-12
    assert (t.below, t.at, t.above) == (True, None, False)
    assert not res.complete


def test_the_criterion_renamed_with_the_same_verdict_is_no_threshold(disk):
    """The disk at rest: at mu = 0 the contact is frictionless (the P-matrix criterion,
    G = 1/m > 0: unique); for mu > 0 it sticks (the physical criterion) and in contact
    space (N, F) is decoupled, y'' = N / m, aT = x'' + r phi'' = F/m + r^2 F / (m r^2 / 2)
    = 3 F / m, a positive definite diag(1/m, 3/m): one solution for every applied force.
    Unique on both sides of 0, so nothing changes in [0, 2]; it reported [0, 5e-324]
    "P-matrix -> physical, unique below, unique above"."""
    res = ncopt.thresholds(disk, "mu", (0.0, 2.0), samples=5)
    assert res.points == ()
    assert ncopt.certify(disk.problem(mu=0.0)).is_p is True
    assert ncopt.certify(disk.problem(mu=0.5)).is_p is True
