"""Problems with sticking contacts over every physical load: the criterion, the count
spectrum and the worst loads, decided exactly.

Why not the principal-minor criterion
-------------------------------------
The LCP of a sticking contact (:mod:`ncopt.mechanics.reduction`) is never a P-matrix: the
pair ``(kappa, aT-)`` has ``kappa = 2 mu |N| - lambda``, which does not depend on aT-,
so its diagonal entry is 0.  Its loads are not all physical either: the row of kappa
carries no load (B = 0 there) whatever forces act, and two sticking contacts of one
body see one tangential load.  So for these problems ncopt certifies the statement a
user means:

    **For every applied force** (every load B of the mapping (2.3) that forces can
    produce -- the physical load space), **the fundamental problem has exactly one
    solution**: one value of the reactions N, F and hence of the accelerations.

Loads and modes
---------------
Applied forces Q give the contact-space loads ``c = Jf C^-1 (Q - h) + bias``: the span of
the columns of ``Jf = [J; T_K]`` and of the bias; mapped to (2.3) (Schur complement of
the eliminated contacts, 0 on the kappa rows) they span the physical load space
``B = V t``, t in R^d (:mod:`ncopt.mechanics.loads`, the problem view's ``load_space``).
In one combination of contact modes (open, stick, slip forwards or backwards; closed or
open; pushed or pulled -- :mod:`ncopt.solvers.physical`) the solution solves a square
linear system; where that system is nonsingular its solution is
``v = S t`` and it exists on the polyhedral cone ``S_i t >= 0`` (sign-constrained i).
On each open cell of the arrangement of all these facet hyperplanes the number of
physical solutions is constant: it is counted exactly at one rational point of every
cell (d <= 3: cells are found around the arrangement's vertices), which gives the count
spectrum, a load with no solution and a load with the most.  Two modes can still share
a solution value only on a lower-dimensional set: for every pair of modes an exact LP
decides whether their cones meet where their solutions differ.  The answer is True
when every cell counts one solution and no pair of modes differs where both hold;
False with a load anyone can re-check (:meth:`PhysicalCertificate.verify` solves it
again by the exact mode visit); None when undecided (d > 3 and no witness found).

Examples
--------
The rod released from rest (``problems/rod_at_rest.py``) is uniquely solvable for every
applied force below the sliding rod's Painleve bound (1 + 3 cos^2) / (3 sin cos), about
1.34 at theta = 1.1; above it some pull has three solutions:

>>> import ncopt
>>> rod = ncopt.load_scene("problems/rod_at_rest.py")
>>> ncopt.certify(rod.problem(theta=1.1, mu=1.3)).is_p
True
>>> cert = ncopt.certify(rod.problem(theta=1.1, mu=2.0))
>>> cert.is_p, cert.witness.count, cert.verify()
(False, 3, True)

References
----------
Ivanov (2003), Proposition 1 (the sliding case this replaces); Pfeiffer and Glocker
(1996), ch. 5.
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass, field
from enum import Enum
from fractions import Fraction

import numpy as np

from ...lcp.arithmetic import EXACT
from ...solvers.physical import mode_patterns, physical_solutions

__all__ = ["PhysicalCertificate", "PhysicalSpectrum", "physical_certificate",
           "physical_spectrum"]

#: Largest load-space dimension whose cells are enumerated exactly.
MAX_DIM = 3
#: Loads sampled (exact mode visits) in search of a witness when d > MAX_DIM.
_SAMPLES = 64


# -- the modes as square systems ----------------------------------------------------------
@dataclass(frozen=True)
class _ModeSystem:
    """One combination of modes: variables, their columns, the kept rows, and (when the
    system is nonsingular) ``S = M^-1 V`` with the rows that must be >= 0."""

    alpha: frozenset
    variables: tuple  # ("x", j) | ("y", j) | ("aT", p)
    rows: tuple
    S: list | None  # len(variables) rows of d fmpq, or None when singular
    constrained: tuple  # per variable: must be >= 0


def _systems(prob, V) -> list[_ModeSystem]:
    import flint

    exact = prob.mapping().exact  # the exact mapping, not its float view
    A1, A2 = exact.A1.entries, exact.A2.entries
    P = len(A1)
    d = len(V[0]) if V else 0
    roles = prob.pair_roles
    normal = {j: p for p, (j, role) in enumerate(roles) if role == "normal"}
    tplus = {p: normal[j] for p, (j, role) in enumerate(roles) if role == "t+"}
    out = []
    for alpha in mode_patterns(prob):
        # an open sticking contact: only its kappa pair has x = 0
        open_t = [p for p, n in tplus.items() if p + 1 in alpha and p not in alpha
                  and n not in alpha]
        variables, cols, constrained = [], [], []
        for j in range(P):
            if any(j in (p, p + 1) for p in open_t):
                continue
            if j in alpha:
                variables.append(("y", j))
                cols.append([-A2[i][j] for i in range(P)])
            else:
                variables.append(("x", j))
                cols.append([A1[i][j] for i in range(P)])
            constrained.append(True)
        for p in open_t:  # aT = aT+ - aT-, free; the kappa row reads 0 = 0
            variables.append(("aT", p))
            cols.append([A1[i][p] for i in range(P)])
            constrained.append(False)
        rows = [i for i in range(P) if not any(i == p + 1 for p in open_t)]
        n = len(variables)
        M = flint.fmpq_mat(n, n, [cols[c][i] for i in rows for c in range(n)])
        S = None
        if M.det() != 0:
            Minv = M.inv()
            S = [[sum((Minv[a, r] * V[rows[r]][t] for r in range(n)), flint.fmpq(0))
                  for t in range(d)] for a in range(n)]
        out.append(_ModeSystem(alpha, tuple(variables), tuple(rows), S, tuple(constrained)))
    return out


def _key_rows(prob, system: _ModeSystem):
    """The physical key (N, F of every contact) as rows over the system's variables."""
    maps = prob.physics(EXACT)
    P = maps.P
    rows = []
    for name in ("reactions", "tangential_reactions"):
        if name not in maps.rows:
            continue
        for L in maps.rows[name][0]:
            rows.append([L[j] if kind == "x" else L[P + j] if kind == "y" else L[j]
                         for kind, j in system.variables])
    return rows


# -- cells of a central arrangement in d <= 3 dimensions --------------------------------------
def _primitive(h):
    """A hyperplane normal scaled to a primitive integer vector (sign kept), or None."""
    if not any(h):
        return None
    fr = [Fraction(int(v.p), int(v.q)) for v in h]
    den = math.lcm(*[f.denominator for f in fr])
    ints = [int(f * den) for f in fr]
    g = math.gcd(*ints)
    return tuple(i // g for i in ints)


def _hyperplanes(systems) -> list[tuple]:
    hs = set()
    for s in systems:
        if s.S is None:
            continue
        for row, c in zip(s.S, s.constrained, strict=True):
            if c:
                p = _primitive(row)
                if p is not None:
                    hs.add(max(p, tuple(-v for v in p)))  # h and -h: one hyperplane
    return sorted(hs)


def _dot(a, b):
    import flint

    return sum((x * y for x, y in zip(a, b, strict=True)), flint.fmpq(0))


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _sectors_2d(dirs, u, w):
    """Representatives of the open sectors between directions in the plane of (u, w)
    (dirs: vectors in that plane, each line given once; both signs are used)."""
    pts = []
    for dv in dirs:
        # scale to max-abs 1 (exactly) so that sums of neighbours bisect their sector
        # instead of hugging the longer of two very different integer vectors
        size = max(abs(x) for x in dv)
        dv = tuple(x / size for x in dv)
        a, b = _dot(dv, u), _dot(dv, w)
        for s in (1, -1):
            pts.append((s * a, s * b, tuple(s * x for x in dv)))

    def half(p):
        return 0 if (p[1] > 0 or (p[1] == 0 and p[0] > 0)) else 1

    pts.sort(key=functools.cmp_to_key(
        lambda p, q: (half(p) - half(q)) or
        (-1 if p[0] * q[1] - p[1] * q[0] > 0 else 1 if p[0] * q[1] - p[1] * q[0] < 0 else 0)))
    reps = []
    for i, p in enumerate(pts):
        q = pts[(i + 1) % len(pts)]
        cr = p[0] * q[1] - p[1] * q[0]
        if cr > 0:
            reps.append(tuple(x + y for x, y in zip(p[2], q[2], strict=True)))
        elif cr == 0 and len(pts) == 2:  # one line: the two half-planes
            perp = tuple(-p[1] * x + p[0] * y for x, y in zip(u, w, strict=True))
            reps.append(perp)
    return reps


def _cells(hyperplanes, d) -> list[tuple]:
    """One rational interior point of every open cell of the central arrangement."""
    import flint

    q = flint.fmpq
    H = [tuple(q(v) for v in h) for h in hyperplanes]
    e = [tuple(q(int(i == j)) for j in range(d)) for i in range(d)]
    if d == 0:
        return [()]
    if not H:
        return [e[0]]
    if d == 1:
        return [(q(1),), (q(-1),)]
    if d == 2:
        return _sectors_2d([(-h[1], h[0]) for h in H], e[0], e[1])
    # d == 3: around every vertex (a line where two planes meet)
    lines = set()
    for a, b in itertools.combinations(H, 2):
        v = _cross(a, b)
        if any(v):
            lines.add(_primitive_frac(v))
    if not lines:  # one plane
        return [H[0], tuple(-x for x in H[0])]
    reps = {}
    for line in lines:
        for s in (1, -1):
            v = tuple(s * x for x in line)
            through = [h for h in H if _dot(h, v) == 0]
            u = next(_cross(v, x) for x in e if any(_cross(v, x)))
            w = _cross(v, u)
            for dirn in _sectors_2d([_cross(v, h) for h in through], u, w):
                eps = q(1)
                for h in H:
                    hv, hw = _dot(h, v), _dot(h, dirn)
                    if hv != 0 and hw != 0:
                        eps = min(eps, abs(hv) / (2 * abs(hw)))
                pt = tuple(a + eps * b for a, b in zip(v, dirn, strict=True))
                sig = tuple((_dot(h, pt) > 0) - (_dot(h, pt) < 0) for h in H)
                reps.setdefault(sig, pt)
    return list(reps.values())


def _primitive_frac(v):
    """The direction v (fmpq) as a primitive integer vector (fmpq entries)."""
    import flint

    den = math.lcm(*[int(x.q) for x in v])
    ints = [int((x * den).p) for x in v]
    g = math.gcd(*ints)
    return tuple(flint.fmpq(i // g) for i in ints)


# -- results --------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class PhysicalWitness:
    """A physical load with 0 or >= 2 physical solutions (count ``math.inf``: a continuum).

    Attributes
    ----------
    load, exact_load : ndarray, tuple of Fraction
        B of (2.3), the mapping's right-hand side, that has ``count`` solutions.
    count : int or float
    forces : ndarray or None
        Applied generalized forces Q that produce this load (up to a positive factor),
        at the problem's state; None when no force does (the load is in the span only).
    solutions : Solutions or None
        :func:`ncopt.solve` of the problem with these forces.
    """

    load: np.ndarray
    exact_load: tuple
    count: int | float
    forces: np.ndarray | None = None
    solutions: object = field(default=None, repr=False)
    problem: object = field(repr=False, default=None)
    t: tuple = field(default=(), repr=False)  # coordinates in the load space basis

    # The fields of a principal-minor witness (ncopt.Witness) that do not apply here, so
    # that reports can treat both alike: no index set, minor or sign-reversing vector.
    index_set = ()
    minor = None
    minimal = False
    vector = None
    degenerate = False
    load_is_exact = False
    contacts = None

    @property
    def rhs(self) -> np.ndarray:
        """B of (2.3) (the name of a mapping witness's right-hand side)."""
        return self.load

    @property
    def q(self) -> np.ndarray | None:
        """The LCP load ``q = A1^-1 B`` of the witness problem (None without forces)."""
        return None if self.solutions is None else self.solutions.lcp.q

    def verify(self) -> bool:
        """Solve the load again by the exact mode visit: the count must match."""
        got = physical_solutions(self.problem, [_fq(v) for v in self.exact_load]).count
        return got == self.count

    def summary(self) -> str:
        what = "a continuum of" if self.count == math.inf else str(int(self.count))
        text = f"a physical load with {what} solution{'s' if self.count != 1 else ''}"
        if self.forces is not None:
            text += " (applied forces Q = (" + ", ".join(f"{v:.6g}" for v in self.forces) + "))"
        if self.solutions is not None and getattr(self.problem, "laws", None):
            # which pieces of the friction laws the solutions use: where uniqueness breaks
            pieces = [self.problem.law_pieces(s.reactions) for s in self.solutions.solutions]
            text += "; friction-law pieces (0-based) of its solutions: " + ", ".join(
                "{" + ", ".join(f"{n}: {i}" for n, i in p.items()) + "}" for p in pieces)
        return text

    def as_dict(self) -> dict:
        from ..._common.strict_json import exact_vector, plain

        return {"summary": self.summary(), "load": plain(self.load),
                "exact_load": exact_vector(self.exact_load),
                "count": None if self.count == math.inf else int(self.count),
                "continuum": self.count == math.inf,
                "forces": None if self.forces is None else plain(self.forces),
                "solutions": None if self.solutions is None else
                self.solutions.as_dict()["solutions"]}


@dataclass(frozen=True, eq=False)
class PhysicalSpectrum:
    """The physical solution counts over every physical load.

    Attributes
    ----------
    counts : tuple or None
        Counts on the open cells of the load space (``math.inf`` for a continuum of
        reactions); None when not enumerated (``dimension > 3``).
    exact : bool
        The counts are every count of a generic load (no mode with a singular system
        makes a region the cells may not see).
    dimension : int
        d, the dimension of the physical load space.
    no_solution, most : PhysicalWitness or None
        A load with no solution; a load with the largest count (>= 2 or a continuum).
    """

    counts: tuple | None
    exact: bool
    dimension: int
    no_solution: PhysicalWitness | None
    most: PhysicalWitness | None
    notes: tuple = ()


@dataclass(frozen=True, eq=False)
class PhysicalCertificate:
    """Whether a problem with sticking contacts has one physical solution for every load.

    Attributes
    ----------
    is_p : bool or None
        True: for every physical load exactly one solution (reactions and
        accelerations); False: ``witness`` has 0, >= 2 or a continuum of them; None:
        undecided (see ``notes``).  (The name is the certificate's: the LCP of a
        sticking contact is never a P-matrix, see :mod:`ncopt.analysis.certificates.physical`.)
    witness : PhysicalWitness or None
    spectrum : PhysicalSpectrum
    criterion : str
        The statement certified.
    """

    is_p: bool | None
    witness: PhysicalWitness | None
    spectrum: PhysicalSpectrum
    criterion: str
    notes: tuple = ()
    problem: object = field(repr=False, default=None)
    time: float = 0.0

    @property
    def k(self) -> int:
        return len(self.problem.pair_roles)

    @property
    def pair_names(self) -> tuple:
        return self.problem.pair_names

    @property
    def method(self):
        return PhysicalMethod.PHYSICAL_MODES

    @property
    def reason(self) -> str:
        """What was shown, in one sentence (the criterion is :attr:`criterion`)."""
        if self.is_p is True:
            head = "every applied force gives exactly one physical solution"
        elif self.is_p is False:
            c = None if self.witness is None else self.witness.count
            many = ("no solution" if c == 0 else "a continuum of solutions" if c == math.inf
                    else f"{int(c)} solutions") if c is not None else "not exactly one solution"
            head = f"the witness applied force has {many}"
        else:
            head = "undecided whether every applied force gives exactly one physical solution"
        return "; ".join([head] + list(self.notes))

    def verify(self, *, time_limit: float | None = None) -> bool:
        """Re-check: the witness's count by an exact mode visit; for True, every cell
        point again.  ``time_limit`` is taken for the interface of
        :meth:`Certificate.verify`; these re-checks (load spaces of dimension <= 3) are
        short and run to their end, as :func:`physical_certificate` does."""
        if self.is_p is False:
            return self.witness is not None and self.witness.verify()
        if self.is_p is True:
            again = physical_certificate(self.problem)
            return again.is_p is True
        return True

    def summary(self) -> str:
        verdict = {True: "one solution for every physical load",
                   False: "NOT uniquely solvable for every physical load",
                   None: "undecided"}[self.is_p]
        tail = ""
        if self.witness is not None:
            c = self.witness.count
            tail = f"; a load with {'a continuum of' if c == math.inf else int(c)} solution" \
                   f"{'s' if c != 1 else ''}"
        what = "sticking contacts" if self.problem is None or self.problem.sticking \
            else "friction laws with breakpoints"
        return f"{what}: {verdict} (counts {self.spectrum.counts}){tail}"

    def as_dict(self) -> dict:
        from ..._common.strict_json import plain

        return {"is_p": self.is_p, "method": self.method.value, "reason": self.reason,
                "summary": self.summary(), "k": self.k, "pair_names": list(self.pair_names),
                "time": self.time, "criterion": self.criterion,
                "counts": plain(None if self.spectrum.counts is None else
                                [None if c == math.inf else c for c in self.spectrum.counts]),
                "continuum": bool(self.spectrum.counts and math.inf in self.spectrum.counts),
                "counts_exact": self.spectrum.exact, "dimension": self.spectrum.dimension,
                "witness": None if self.witness is None else self.witness.as_dict(),
                "notes": list(self.notes)}


CRITERION = ("for every applied force (every load of the mapping (2.3) in the physical load "
             "space), exactly one solution: one value of the normal and tangential reactions, "
             "hence of the accelerations")


def _fq(v):
    from ...lcp.exact import fmpq_of

    return fmpq_of(v)


def _witness(prob, t, B, count) -> PhysicalWitness:
    from ...lcp.exact import to_fraction
    from ...solvers import solve

    exact = tuple(to_fraction(v) for v in B)
    Q = prob.load_space().forces(t)
    forces = sols = None
    if Q is not None:
        forces = np.array([float(v) for v in Q])
        sols = solve(prob.with_forces(forces))
    return PhysicalWitness(np.array([float(v) for v in exact]), exact, count, forces, sols,
                           prob, tuple(t))


@functools.lru_cache(maxsize=32)
def _analysis(prob):
    """The load space basis and every mode's system (cached per problem)."""
    V = prob.load_space().basis
    return V, _systems(prob, V)


def physical_spectrum(prob) -> PhysicalSpectrum:
    """The physical count spectrum of a problem with sticking contacts (module notes)."""
    V, systems = _analysis(prob)
    d = len(V[0]) if V else 0
    singular = [s for s in systems if s.S is None]
    notes = []
    if d > MAX_DIM:
        rng = np.random.default_rng(13)
        cells = [tuple(_fq(float(x)) for x in rng.standard_normal(d)) for _ in range(_SAMPLES)]
        notes.append(f"the physical load space has dimension {d} > {MAX_DIM}: {_SAMPLES} "
                     "sampled loads only")
    else:
        cells = _cells(_hyperplanes(systems), d)
    counts, none, most = set(), None, None
    hyper = _hyperplanes(systems) if d <= MAX_DIM else []
    A1 = prob.mapping().A1
    for t in cells:
        scale = max(abs(_fq(v)) for v in t) if t else 1
        t = tuple(_fq(v) / scale for v in t)  # the same ray, entries in [-1, 1]
        B = prob.load_space().load(t)
        n = physical_solutions(prob, B, ranges=False).count
        counts.add(n)
        # witnesses: the deepest cell (largest margin) of no solution / of the most
        if n == 0 or n >= 2:
            depth = _margin(A1, V, hyper, t)
            if n == 0 and (none is None or depth > none[3]):
                none = (t, B, 0, depth)
            if n >= 2 and (most is None or (n, depth) > (most[2], most[3])):
                most = (t, B, n, depth)
    none = None if none is None else _witness(prob, *none[:3])
    most = None if most is None else _witness(prob, *most[:3])
    exact = d <= MAX_DIM and not singular
    if singular and d <= MAX_DIM:
        notes.append("some modes have singular systems (e.g. static indeterminacy): the "
                     "counts are those of the cells of the other modes' cones")
    return PhysicalSpectrum(tuple(sorted(counts)) if d <= MAX_DIM else None, exact, d, none,
                            most, tuple(notes))


def physical_certificate(prob) -> PhysicalCertificate:
    """Decide the criterion for a problem with sticking contacts (see the module notes)."""
    import dataclasses
    import time

    t0 = time.perf_counter()
    cert = _certificate(prob)
    return dataclasses.replace(cert, time=time.perf_counter() - t0)


def _certificate(prob) -> PhysicalCertificate:
    spec = physical_spectrum(prob)
    notes = list(spec.notes)
    if spec.no_solution is not None:
        return PhysicalCertificate(False, spec.no_solution, spec, CRITERION, tuple(notes), prob)
    if spec.most is not None:
        return PhysicalCertificate(False, spec.most, spec, CRITERION, tuple(notes), prob)
    if not spec.exact:
        notes.append("undecided: every examined load has one solution, but not every "
                     "region of loads was examined")
        return PhysicalCertificate(None, None, spec, CRITERION, tuple(notes), prob)
    # Every open cell: one solution.  Two modes may still differ on a common face.
    witness = _face_witness(prob)
    if witness is not None:
        return PhysicalCertificate(False, witness, spec, CRITERION, tuple(notes), prob)
    return PhysicalCertificate(True, None, spec, CRITERION, tuple(notes), prob)


def _face_witness(prob) -> PhysicalWitness | None:
    """A load where two modes hold with different solutions, if any (exact LPs)."""
    from ...lcp.exact_lp import minimize

    V, systems = _analysis(prob)
    d = len(V[0]) if V else 0
    systems = [s for s in systems if s.S is not None]
    keys = {id(s): _key_rows(prob, s) for s in systems}
    for a, b in itertools.combinations(systems, 2):
        Ka = [[_dot_f(r, [s[t] for s in a.S]) for t in range(d)] for r in keys[id(a)]]
        Kb = [[_dot_f(r, [s[t] for s in b.S]) for t in range(d)] for r in keys[id(b)]]
        diff = [[x - y for x, y in zip(ra, rb, strict=True)] for ra, rb in zip(Ka, Kb,
                                                                               strict=True)]
        if not any(any(row) for row in diff):
            continue
        ineq = [row for s in (a, b) for row, c in zip(s.S, s.constrained, strict=True) if c]
        for row in diff:
            if not any(row):
                continue
            for sign in (1, -1):
                t = _lp_point(minimize, ineq, [sign * v for v in row], d)
                if t is not None:
                    B = prob.load_space().load(t)
                    n = physical_solutions(prob, B).count
                    if n != 1:
                        return _witness(prob, t, B, n)
    return None


def _dot_f(row, col):
    import flint

    return sum((x * y for x, y in zip(row, col, strict=True)), flint.fmpq(0))


def _lp_point(minimize, ineq, obj, d):
    """A t with ``ineq t >= 0`` and ``obj . t = 1``, or None (exact LP over t = t+ - t-)."""
    import flint

    q = flint.fmpq
    m = len(ineq)
    nv = 2 * d + m  # t+, t-, slacks
    A = []
    b = []
    for i, row in enumerate(ineq):
        A.append(list(row) + [-v for v in row] + [q(-1) if j == i else q(0) for j in range(m)])
        b.append(q(0))
    A.append(list(obj) + [-v for v in obj] + [q(0)] * m)
    b.append(q(1))
    res = minimize([q(0)] * nv, A, b)
    if res.status != "optimal":
        return None
    x = res.x
    return tuple(x[i] - x[d + i] for i in range(d))


# -- the answers of certify, classify and adversarial_loads --------------------------------
class PhysicalMethod(Enum):
    """How a problem with sticking contacts was certified."""

    PHYSICAL_MODES = "physical_modes"


def certify_sticking(prob) -> PhysicalCertificate:
    """:func:`ncopt.certify` for a problem with sticking contacts (module notes)."""
    return physical_certificate(prob)


def classify_sticking(prob):
    """:func:`ncopt.classify` for a problem with sticking contacts: the physical count
    spectrum over the physical load space, as a :class:`ncopt.Singularity`.

    ``kind`` is ``"regular"`` (one solution for every physical load), ``"degenerate"``
    (a continuum of reactions for some loads, e.g. static indeterminacy),
    ``"singular"`` (some load has 0 or several solutions) or ``"undecided"`` (the load
    space has dimension > 3 and no witness was found); ``case`` is None (the letters
    a-h are the sliding problem's).
    """
    from ..singularities import Singularity

    cert = physical_certificate(prob)
    spec = cert.spectrum
    counts = spec.counts
    continuum = counts is not None and math.inf in counts or (
        cert.witness is not None and cert.witness.count == math.inf)
    kind = ("regular" if cert.is_p else "degenerate" if continuum else
            "singular" if cert.is_p is False else "undecided")
    witnesses = {}
    for w in (spec.no_solution, spec.most, cert.witness):
        if w is not None and w.count != math.inf:
            witnesses[int(w.count)] = w.exact_load
    finite = None if counts is None else tuple(int(c) for c in counts if c != math.inf)
    what = "sticking contacts" if prob.sticking else (
        "friction laws with breakpoints (the folds along one load: ncopt.load_bands)")
    reason = (f"{what}: counts of physical solutions over the physical load space "
              f"(dimension {spec.dimension}; loads B of (2.3)); "
              + ("a continuum of reactions for some loads (counts lists the finite ones); "
                 if continuum else "") + " ".join(cert.notes))
    return Singularity(kind, None, finite, None, len(prob.pair_roles), reason=reason.strip(),
                       witnesses=witnesses,
                       continuum_load=cert.witness.exact_load if continuum and cert.witness
                       else None, space="B", counts_exact=spec.exact and not continuum,
                       pair_names=prob.pair_names)


@dataclass(frozen=True, eq=False)
class PhysicalNoSolution:
    """Proof that a physical load has no solution: every combination of contact modes is
    empty there (exact LPs); :meth:`verify` visits them again."""

    problem: object = field(repr=False)
    exact_load: tuple = ()

    def verify(self) -> bool:
        return physical_solutions(self.problem, [_fq(v) for v in self.exact_load]).count == 0

    def as_dict(self, names=None) -> dict:
        from ..._common.strict_json import exact_vector

        return {"kind": "physical_modes", "exact_load": exact_vector(self.exact_load),
                "verified": self.verify()}

    def summary(self) -> str:
        return "every combination of contact modes is empty at this load (exact LPs)"


def adversarial_sticking(prob, vary=None):
    """:func:`ncopt.adversarial_loads` for a problem with sticking contacts: the witness
    loads of the physical count spectrum, over every applied force."""
    from ...errors import ProblemError
    from ..adversary import AdversarialLoad, AdversarialLoads

    if vary is not None:
        raise ProblemError("adversarial loads of a problem with sticking contacts range over "
                           "every applied force (the physical load space); a load family "
                           "(vary=) is not supported for them yet")
    cert = physical_certificate(prob)
    spec = cert.spectrum
    notes = list(cert.notes) + [CRITERION]
    V, systems = _analysis(prob)
    hyper = _hyperplanes(systems)

    def load(w, kind):
        if w is None:
            return None
        if w.solutions is None:
            notes.append(f"a {kind} load exists but no applied force at this state makes it")
            return None
        lcp = w.solutions.lcp
        from ...lcp.exact import to_fraction

        em, eq = lcp.exact
        exact = tuple(to_fraction(v) for v in eq)
        qf = np.array([float(v) for v in exact])
        norm = float(np.linalg.norm(qf))
        margin = _margin(prob.mapping().A1, V, hyper, w.t)
        cert_ = PhysicalNoSolution(prob, w.exact_load) if kind == "no_solution" else None
        return AdversarialLoad(kind, qf / norm, exact, w.count, margin, w.solutions,
                               certificate=cert_, search="cells")

    counts = None if spec.counts is None else tuple(int(c) for c in spec.counts
                                                    if c != math.inf)
    if spec.counts is not None and math.inf in spec.counts:
        notes.append("some loads have a continuum of reactions (static indeterminacy): "
                     "'multiple' is such a load")
    most = spec.most if spec.most is not None else (
        cert.witness if cert.witness is not None and cert.witness.count != 0 else None)
    return AdversarialLoads(load(most, "multiple"), load(spec.no_solution, "no_solution"),
                            counts, None, "q", tuple(notes),
                            counts_exact=spec.exact and counts is not None and
                            math.inf not in spec.counts,
                            count_upper=None if spec.counts is None or math.inf in spec.counts
                            else None, pair_names=prob.pair_names)


def _margin(A1, V, hyperplanes, t) -> float:
    """Radius of the ball around the unit load q = T t / |T t| (T = A1^-1 V, within the
    physical load space) that stays in t's cell: its distance to the nearest facet
    hyperplane.  Positive for a cell's interior point."""
    if not t:
        return 1.0
    T = np.linalg.solve(A1, np.array([[float(v) for v in row] for row in V]))
    tv = np.array([float(v) for v in t])
    q = T @ tv
    q = q / np.linalg.norm(q)
    G = T @ np.linalg.inv(T.T @ T)  # h -> g in range(T) with T^T g = h
    out = 1.0
    for h in hyperplanes:
        g = G @ np.array([float(v) for v in h])
        out = min(out, abs(float(g @ q)) / float(np.linalg.norm(g)))
    return out
