"""The linear complementarity problem and the paper's defining mapping.

``LCP(M, q)`` is the standard problem

    find z, w in R^k with  w = M z + q,  z >= 0,  w >= 0,  z . w = 0,

and ``DefiningMapping(A1, A2, B)`` is the paper's system (2.3)

    A1 x - A2 y = B,  x >= 0,  y >= 0,  x . y = 0,

which becomes an LCP with ``w = x``, ``z = y``, ``M = A* = A1^-1 A2`` and
``q = B* = A1^-1 B`` (the paper's (3.2)).  Both are frozen, validated data: the
arrays are read-only copies, checked once, here.

References
----------
A. P. Ivanov, "Singularities in the dynamics of systems with non-ideal constraints",
J. Appl. Math. Mech. (PMM) 67 (2003): equations (2.3), (3.2), Proposition 1.
"""

from __future__ import annotations

import functools
import itertools
import math
import sys
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .._common import validate as iv
from ..errors import ProblemError
from ._bases import GivenExact, PivotedExact, nonsingular, range_error, scaled_solve

__all__ = ["LCP", "DefiningMapping", "ExactMapping", "complementarity_residual",
           "equation_residual"]


class ExactMapping(NamedTuple):
    """The exact data of a :class:`DefiningMapping`: ``A1 x - A2 y = B`` in rationals."""

    A1: object  # ExactMatrix
    A2: object  # ExactMatrix
    B: list     # fmpq


_F64 = np.dtype(np.float64)
_VDOT, _ISFINITE, _NDARRAY = np.vdot, math.isfinite, np.ndarray
#: Up to this k, ``LCP(M, q)`` copies M and q into one immutable (k + 1, k) buffer whose
#: rows are M and q (``lcp.M.base is lcp.q.base``; one finiteness test), whatever the
#: input; above, each is copied apart (bytes objects of megabytes are slow to allocate).
_ONE_BUFFER_K = 64
#: The byte of a float64's 8 bytes that holds its sign and the top 7 bits of its 11-bit
#: exponent (the last one in little-endian order).  Where it is 0x7F or 0xFF the exponent
#: is at least 0x7F0, |x| >= 2^1009: every NaN and infinity, and finite entries near the
#: float maximum.  Where no entry has it, every entry is finite: two byte searches of
#: the copy's bytes (``bytes.__contains__`` of an int is a memchr), a fifth of a sum of
#: squares (``np.vdot``'s call, 0.6 us) at k = 5.
_TOP_BYTE = 7 if sys.byteorder == "little" else 0


def _ratio(a: np.ndarray, b) -> np.ndarray:
    """``|a| / b`` elementwise, 0 where ``b == 0`` (then a is 0 by construction)."""
    a = np.abs(np.asarray(a, dtype=float))
    b = np.broadcast_to(np.asarray(b, dtype=float), a.shape)
    with np.errstate(all="ignore"):
        return np.where(b > 0, a / np.where(b > 0, b, 1.0), 0.0)


def equation_residual(errors, scale) -> float:
    """The worst error of equations relative to the size of their terms.

    For equations ``sum_t term_t = 0`` evaluated at a candidate, ``errors`` are the
    ``|sum_t term_t|`` and ``scale`` the ``sum_t |term_t|``: per equation (an array; the
    componentwise backward error of Oettli and Prager), or one number for a group of
    equations of one kind (one unit), its largest -- for variables computed apart (the
    accelerations of a contact problem), whose rounding noise in a row with vanishing
    exact terms is not an error of that row.  Dimensionless, unchanged when the
    problem's units change, and a few ulps for the correctly rounded exact solution.
    """
    return float(np.max(_ratio(errors, scale), initial=0.0))


def complementarity_residual(z, w, z_scale, w_scale) -> float:
    """The worst violation of ``z >= 0, w >= 0, min(z, w) = 0``, each member relative to
    its own scale (``z_scale``, ``w_scale``: numbers or arrays; 0/0 = 0).

    Pair i contributes ``|z_i|/Z`` when ``z_i < 0``, ``|w_i|/W`` when ``w_i < 0``, and
    ``min(|z_i|/Z, |w_i|/W)`` (the natural map in dimensionless form: zero exactly at
    complementary pairs, whatever the units of z and w).
    """
    z = np.asarray(z, dtype=float)
    w = np.asarray(w, dtype=float)
    if z.size == 0:
        return 0.0
    zr, wr = _ratio(z, z_scale), _ratio(w, w_scale)
    worst = np.maximum(np.minimum(zr, wr), np.maximum(np.where(z < 0, zr, 0.0),
                                                      np.where(w < 0, wr, 0.0)))
    return float(np.max(worst))


def _down_scale(values) -> float:
    """A power of two 2^-e <= 1 bringing the largest of ``values`` to at most 1."""
    big = max((float(np.max(np.abs(v), initial=0.0)) for v in values), default=0.0)
    return 1.0 if not big > 1.0 else math.ldexp(1.0, -math.frexp(big)[1])


def _pair_residual(equation, data, variables) -> float:
    """The residual of a linear system with complementary pairs, overflow-proof.

    ``equation(sd, sv)`` returns ``(errors, scale, z, z_scale, w, w_scale)`` for the data
    scaled by the power of two ``sd`` and the variables by ``sv``: the equations' errors
    and the size of their terms (:func:`equation_residual`), and the pairs with their
    scales (:func:`complementarity_residual`).  Every part is a ratio, so powers of two
    leave it unchanged: when the plain float computation overflows (data or solutions
    near the float maximum), data and variables are scaled down first.
    """
    with np.errstate(all="ignore"):
        sd = sv = 1.0
        for _ in range(2):
            err, scale, z, zs, w, ws = equation(sd, sv)
            if all(np.isfinite(v).all() for v in (err, scale, zs, ws)):
                return max(equation_residual(err, scale),
                           complementarity_residual(z, w, zs, ws))
            sd, sv = _down_scale(data), _down_scale(variables)
    return math.inf


@dataclass(frozen=True, eq=False, init=False)
class LCP:
    """The linear complementarity problem ``w = M z + q, z, w >= 0, z.w = 0``.

    Parameters
    ----------
    M : (k, k) array_like
        Real matrix; finite entries.
    q : (k,) array_like
        Real vector; finite entries.
    name : str, optional
        A label shown in reports.

    Notes
    -----
    Floats are exact rationals: every sign ncopt decides about this problem is the
    sign for the rational numbers stored here (see :mod:`ncopt.lcp.exact`).  An LCP made
    by :meth:`DefiningMapping.lcp` also carries the exact value of ``A1^-1 A2`` and
    ``A1^-1 B``, so decisions are exact for the mapping, not for its rounded inverse.

    Examples
    --------
    >>> import ncopt
    >>> lcp = ncopt.LCP([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0])
    >>> ncopt.solve(lcp).count
    1
    """

    M: np.ndarray
    q: np.ndarray
    name: str = ""
    _exact: tuple | None = field(default=None, repr=False, compare=False)

    def __init__(self, M, q, name: str = "", _exact=None):
        # the common case first, float64 arrays: no validation layer (the general path
        # says which entry is not finite, or what else is wrong).  Finiteness: see
        # _TOP_BYTE below k = 65; above, a finite sum of squares proves every entry
        # finite (a NaN or an infinity stays one).  What these screens do not pass
        # (entries near 1e300 and up, finite or not) takes the general path, which
        # accepts the finite ones.
        if (type(M) is _NDARRAY and type(q) is _NDARRAY and M.dtype is _F64
                and q.dtype is _F64 and q.ndim == 1 and type(name) is str):
            k = len(q)
            if M.shape != (k, k) or not k:
                pass  # the general path says what is wrong
            elif k <= _ONE_BUFFER_K:
                # a small problem (where Lemke's whole solve costs microseconds): M's
                # and q's bytes copied once, C-ordered, into one immutable buffer whose
                # rows are M and q (read-only views), taken when no entry's top byte
                # says exponent >= 0x7F0 (:data:`_TOP_BYTE`); the rest (NaN, infinity,
                # or finite entries near the float maximum) take the general path
                data = M.tobytes() + q.tobytes()
                top = data[_TOP_BYTE::8]
                if 127 not in top and 255 not in top:
                    W = _NDARRAY((k + 1, k), _F64, data)
                    d = self.__dict__
                    d["M"] = W[:k]
                    d["q"] = W[k]
                    if name or _exact is not None:  # else the class defaults
                        d["name"], d["_exact"] = name, _exact
                    return
            else:
                Mc, qc = M.copy(), q.copy()  # (vdot of the flat view: half its cost)
                flat = Mc.ravel()
                if _ISFINITE(_VDOT(flat, flat)) and _ISFINITE(_VDOT(qc, qc)):
                    Mc.setflags(write=False)
                    qc.setflags(write=False)
                    self.__dict__.update(M=Mc, q=qc, name=name, _exact=_exact)
                    return
        M = iv.square_matrix("M", M)
        q = iv.real_vector("q", q)
        if q.shape[0] != M.shape[0]:
            raise ProblemError(f"q must have {M.shape[0]} entries to match M {M.shape}, "
                               f"got {q.shape[0]}")
        if not isinstance(name, str):
            raise ProblemError(f"name must be a string, got {type(name).__name__}")
        k = M.shape[0]
        if k <= _ONE_BUFFER_K:  # the fast path's layout, whatever the input was
            W = _NDARRAY((k + 1, k), _F64, M.tobytes() + q.tobytes())
            M, q = W[:k], W[k]
        elif not M.flags.c_contiguous:  # compiled kernels read M row by row
            M = iv.readonly(np.ascontiguousarray(M))
        object.__setattr__(self, "M", M)
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "_exact", _exact)

    @property
    def k(self) -> int:
        """Number of complementary pairs."""
        return self.M.shape[0]

    @property
    def exact_in_floats(self) -> bool:
        """The float arrays ``M``, ``q`` are the exact data (no rational data beside
        them): float methods may then decide signs on them with rigorous bounds."""
        return self._exact is None

    def _mapping_source(self):
        """The :class:`PivotedExact` of an LCP made by a defining mapping (methods verify
        a pattern on (2.3) itself, without the exact ``A1^-1 A2``), else None."""
        return self._exact if isinstance(self._exact, PivotedExact) else None

    @functools.cached_property
    def exact(self):
        """``(ExactMatrix M, list q)``: the exact rational data (computed once)."""
        from .exact import ExactMatrix, exact_vector

        if self._exact is not None:
            return self._exact() if callable(self._exact) else self._exact
        return ExactMatrix(self.M), exact_vector(self.q)

    @classmethod
    def exactly(cls, M, q, *, exact_M, exact_q, name: str = "") -> LCP:
        """An LCP whose decisions use exact rational data next to its float view.

        Parameters
        ----------
        M, q : array_like
            The float view (what float methods see), e.g. the rational data rounded.
        exact_M : ExactMatrix
            The exact matrix (:class:`ncopt.lcp.exact.ExactMatrix`, fmpq entries).
        exact_q : sequence of rationals
            The exact load (fmpq, Fraction or int entries).

        Every sign ncopt decides about the result is the sign for ``exact_M``,
        ``exact_q``, not for their rounding (e.g. the exact ``A1^-1 A2`` of a mapping).
        """
        from .exact import ExactMatrix, exact_vector

        if not isinstance(exact_M, ExactMatrix):
            raise ProblemError(f"exact_M must be an ncopt.lcp.exact.ExactMatrix, "
                               f"got {type(exact_M).__name__}")
        new = cls(M, q, name)
        if exact_M.shape != (new.k, new.k):
            raise ProblemError(f"exact_M must have shape {(new.k, new.k)}, got {exact_M.shape}")
        eq = exact_vector(exact_q)
        if len(eq) != new.k:
            raise ProblemError(f"exact_q must have {new.k} entries, got {len(eq)}")
        return cls(new.M, new.q, name, _exact=(exact_M, eq))

    def with_q(self, q) -> LCP:
        """The same matrix with another load vector.

        The exact matrix (e.g. the exact ``A1^-1 A2`` of a mapping) is kept; the new q
        is taken at its exact float value.
        """
        new = LCP(self.M, q, self.name)
        if self._exact is None:
            return new
        from .exact import exact_vector

        return LCP(new.M, new.q, self.name, _exact=(self.exact[0], exact_vector(new.q)))

    def residual(self, z, w=None) -> float:
        """Relative residual of a candidate solution (0 for an exact solution).

        ``w`` defaults to ``M z + q``; when given, ``|w - (M z + q)|`` counts too.  Row
        i's error counts relative to the size of its terms, ``|w_i| + (|M| |z|)_i + |q_i|``,
        w_i's sign and complementarity relative to ``max(|w_i|, (|M| |z|)_i + |q_i|)``, z's
        relative to ``max |z|`` (:func:`equation_residual`,
        :func:`complementarity_residual`).  The correctly rounded exact solution has a
        residual of a few ulps times k, whatever the scale of the rows.
        Dimensionless and scale-free: the same for ``(M, s q)`` at ``s z``, any s > 0.
        """
        z = iv.real_vector("z", z, self.k)
        if w is None:
            with np.errstate(all="ignore"):
                w = self.M @ z + self.q
        else:
            w = iv.real_vector("w", w, self.k)
        return self._residual_of(z, w)

    def _residual_of(self, z: np.ndarray, w: np.ndarray) -> float:
        """:meth:`residual` of finite float64 vectors, unchecked (for methods' results)."""
        # the compiled residual kernel, the one Lemke's fast path runs (both paths must
        # give the same residual to the last bit).  It lives with the solvers' kernels,
        # which import nothing of ncopt: the module itself is imported, not the package
        # (that would be a cycle); a lower home for the kernels is left to their owners.
        from ..solvers._kernels import pick

        r = float(pick(self.k).lcp_residual(self.M, self.q, z, w))
        if math.isfinite(r):
            return r
        if not np.isfinite(w).all():
            return math.inf  # w = M z + q itself overflows: no float residual exists

        def equation(sd, sv):
            Ms, zs = self.M * sd, z * sv
            qs, ws = self.q * (sd * sv), w * (sd * sv)
            terms = np.abs(Ms) @ np.abs(zs) + np.abs(qs)  # what w is made of
            return (np.abs(ws - (Ms @ zs + qs)), terms + np.abs(ws), zs,
                    np.max(np.abs(zs), initial=0.0), ws, np.maximum(terms, np.abs(ws)))

        return _pair_residual(equation, (self.M, self.q), (z,))

    def is_solution(self, z, tol: float = 1e-9) -> bool:
        """True when ``z`` solves the problem within relative tolerance ``tol``."""
        return self.residual(z) <= tol

    @classmethod
    def from_siconos(cls, path) -> LCP:
        """Read a Siconos LCP data file (dense or sparse-block storage).

        The dense format stores M column by column, one column per line; see
        :mod:`ncopt.lcp.siconos` for both formats.  Frictional-contact files (``FC2D_*``)
        are read by :func:`ncopt.lcp.siconos.read_fc2d`.
        """
        from ._siconos_format import MAX_N, parse_lcp

        M, q, name = parse_lcp(path, MAX_N)
        return cls(M, q, name=name)


@dataclass(frozen=True, eq=False)
class DefiningMapping:
    """The paper's system (2.3): ``A1 x - A2 y = B`` with x, y >= 0 complementary.

    Parameters
    ----------
    A1, A2 : (k, k) array_like
        Coefficients of the complementary variables x and y.
    B : (k,) array_like
        Right-hand side (the paper's ``Q + Theta`` reduced to contact space).
    pairs : tuple of str, optional
        What each pair means, e.g. ``"unilateral"`` (x = gap acceleration,
        y = normal reaction) or ``"bilateral"`` (N = x - y, |N| = x + y).

    Notes
    -----
    With ``A* = A1^-1 A2`` and ``B* = A1^-1 B`` the system is the LCP
    ``x = A* y + B*`` (the paper's (3.2)); Proposition 1: a unique solution for
    every B iff A* is a P-matrix.

    Floats are exact rationals, as for :class:`LCP`.  A mapping made by
    :meth:`exactly` (a contact problem's, reduced exactly from its mechanics) carries
    exact data beside its float view: every decision is then taken on :attr:`exact`.
    """

    A1: np.ndarray
    A2: np.ndarray
    B: np.ndarray
    pairs: tuple[str, ...] | None = None
    #: None (the floats are the data), the exact triple, or a callable returning it
    _exact: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        A1 = iv.square_matrix("A1", self.A1)
        k = A1.shape[0]
        A2 = iv.square_matrix("A2", self.A2)
        if A2.shape != A1.shape:
            raise ProblemError(f"A2 must have the shape of A1 {A1.shape}, got {A2.shape}")
        B = iv.real_vector("B", self.B)
        if B.shape[0] != k:
            raise ProblemError(f"B must have {k} entries to match A1 {A1.shape}, got {B.shape[0]}")
        if self.pairs is not None:
            pairs = tuple(self.pairs)
            if len(pairs) != k or not all(isinstance(p, str) for p in pairs):
                raise ProblemError(f"pairs must be {k} strings, got {self.pairs!r}")
            object.__setattr__(self, "pairs", pairs)
        object.__setattr__(self, "A1", A1)
        object.__setattr__(self, "A2", A2)
        object.__setattr__(self, "B", B)

    @property
    def k(self) -> int:
        return self.A1.shape[0]

    @classmethod
    def exactly(cls, A1, A2, B, *, exact, pairs=None) -> DefiningMapping:
        """A mapping whose decisions use exact rational data next to its float view.

        Parameters
        ----------
        A1, A2, B : array_like
            The float view (what float methods see).
        exact : tuple or object
            ``(exact_A1, exact_A2, exact_B)`` -- two :class:`ncopt.lcp.exact.ExactMatrix`
            and a sequence of rationals -- or an object with a method
            ``mapping_data(numbers)`` that returns ``(A1, A2, B)`` as arrays of a number
            type of :mod:`ncopt.lcp.arithmetic` (exact rationals, rigorous balls), asked on
            first use: a :class:`~ncopt.ContactProblem` is one (the exact reduction of its
            mechanics, costly for large problems, and its cheap ball enclosure).
        pairs : tuple of str, optional

        Every sign ncopt decides about the result (and about its LCP forms) is the sign
        for the exact data, not for their float view.
        """
        new = cls(A1, A2, B, pairs)
        if isinstance(exact, tuple):
            if len(exact) != 3:
                raise ProblemError("exact must be a triple (exact_A1, exact_A2, exact_B), "
                                   f"got {len(exact)} items")
            exact = GivenExact(*exact)
        elif not callable(getattr(exact, "mapping_data", None)):
            raise ProblemError("exact must be a triple (exact_A1, exact_A2, exact_B) or an "
                               f"object with mapping_data(numbers), got {type(exact).__name__}")
        return cls(new.A1, new.A2, new.B, new.pairs, _exact=exact)

    def data(self, numbers) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(A1, A2, B)`` as arrays of a number type (:mod:`ncopt.lcp.arithmetic`):
        the float view for floats, else the exact data (or their enclosure)."""
        from .arithmetic import FLOAT

        if numbers is FLOAT:
            return self.A1, self.A2, self.B
        if self._exact is None:
            return tuple(numbers.array(a) for a in (self.A1, self.A2, self.B))
        A1, A2, B = self._exact.mapping_data(numbers)
        if A1.shape != (self.k, self.k) or A2.shape != (self.k, self.k) \
                or B.shape != (self.k,):
            raise ProblemError(f"the exact data must have the shapes {(self.k, self.k)} and "
                               f"({self.k},), got {A1.shape}, {A2.shape}, {B.shape}")
        return A1, A2, B

    @functools.cached_property
    def exact(self) -> ExactMapping:
        """The exact data ``(A1, A2, B)``: two :class:`ncopt.lcp.exact.ExactMatrix` and a
        list of fmpq (the floats' exact values unless made by :meth:`exactly`)."""
        from .arithmetic import EXACT
        from .exact import ExactMatrix

        A1, A2, B = self.data(EXACT)
        return ExactMapping(ExactMatrix(A1), ExactMatrix(A2), list(B))

    @property
    def exact_in_floats(self) -> bool:
        """The float arrays are the exact data (no exact data beside them)."""
        return self._exact is None

    def with_B(self, B) -> DefiningMapping:
        """The same coefficients with another right-hand side ``B`` (floats or rationals).

        Exact coefficients are kept; B is taken at its exact value (rationals are
        rounded for the float view).
        """
        from .exact import exact_vector, fractions_to_float

        eB = exact_vector(B)
        Bf = fractions_to_float(eB)
        if self._exact is None and all(isinstance(v, float | int) for v in np.ravel(B)):
            return DefiningMapping(self.A1, self.A2, Bf, self.pairs)
        e = self.exact
        return DefiningMapping.exactly(self.A1, self.A2, Bf, exact=(e.A1, e.A2, eB),
                                       pairs=self.pairs)

    def basis_nonsingular(self, swapped=()) -> bool:
        """The complementary basis with the pairs ``swapped`` exchanged (columns of A1,
        of -A2 for swapped pairs) is nonsingular, decided for the exact data (by a ball
        enclosure of its determinant, exactly when that cannot tell)."""
        s = np.zeros(self.k, dtype=bool)
        s[list(swapped)] = True
        if self._exact is None:
            return nonsingular(np.where(s, -self.A2, self.A1))
        from ..errors import UndecidedError
        from .arithmetic import BALL, EXACT

        for numbers in (BALL, EXACT):
            A1, A2, _ = self.data(numbers)
            with numbers.context():
                det = numbers.determinant(np.where(s[None, :], -A2, A1))
            try:
                return numbers.sign(det) != 0
            except UndecidedError:
                continue
        raise AssertionError("exact arithmetic decides every sign")  # pragma: no cover

    def residual(self, x, y) -> float:
        """Relative residual of a candidate ``(x, y)`` (0 for an exact solution).

        Each row of ``A1 x - A2 y = B`` relative to the size of its own terms,
        ``(|A1| |x| + |A2| |y|)_i + |B_i|`` (rows may have different units: accelerations,
        and forces for the friction pairs of a sticking contact); signs and
        complementarity of x relative to ``max |x|`` and of y to ``max |y|``.
        """
        x = iv.real_vector("x", x, self.k)
        y = iv.real_vector("y", y, self.k)

        def equation(sd, sv):
            xs, ys = x * sv, y * sv
            A1, A2, B = self.A1 * sd, self.A2 * sd, self.B * (sd * sv)
            err = np.abs(A1 @ xs - A2 @ ys - B)
            size = np.abs(A1) @ np.abs(xs) + np.abs(A2) @ np.abs(ys) + np.abs(B)
            return (err, size, ys, np.max(np.abs(ys), initial=0.0),
                    xs, np.max(np.abs(xs), initial=0.0))

        return _pair_residual(equation, (self.A1, self.A2, self.B), (x, y))

    def lcp(self) -> LCP:
        """The LCP ``x = A* y + B*`` with ``A* = A1^-1 A2``, ``B* = A1^-1 B`` (paper (3.2)).

        Raises
        ------
        ProblemError
            If A1 is singular (decided exactly).  :func:`ncopt.solve` still solves such
            a mapping, by pivoting to another complementary basis.
        """
        return self.pivoted_lcp(())

    def pivoted_lcp(self, swapped) -> LCP:
        """The LCP in the basis where the pairs in ``swapped`` exchange roles.

        For a swap set S, the basic variables are ``u_j = x_j`` (j not in S) and
        ``u_j = y_j`` (j in S), the nonbasic ones ``v`` the others, and
        ``u = Bs^-1 Ns v + Bs^-1 B`` with ``Bs`` the columns of A1 (j not in S) and of
        -A2 (j in S), ``Ns`` those of A2 and -A1.  ``swapped=()`` gives (3.2).
        """
        s = np.zeros(self.k, dtype=bool)
        s[list(swapped)] = True
        basic = np.where(s, -self.A2, self.A1)
        nonbasic = np.where(s, -self.A1, self.A2)
        what = "A1" if not s.any() else f"the basis with pairs {sorted(swapped)} swapped"
        if not self.basis_nonsingular(swapped):
            raise ProblemError(f"{what} is singular, so the defining mapping has no LCP form "
                               "in that basis")
        exact = PivotedExact(self, tuple(int(i) for i in np.flatnonzero(s)))
        M, q = scaled_solve(basic, nonbasic, self.B)
        if not (np.isfinite(M).all() and np.isfinite(q).all()):
            # the float solve failed at this scale: round the exact A*, B* instead
            from .exact import fractions_to_float

            em, eq = exact()
            M = np.array([fractions_to_float(row) for row in em.entries])
            q = fractions_to_float(eq)
            if not (np.isfinite(M).all() and np.isfinite(q).all()):
                raise range_error(M, q, em, eq, "(3.2)" if not s.any() else
                                  f"in the basis with pairs {sorted(swapped)} swapped",
                                  swapped)
        return LCP(M, q, _exact=exact)

    def matrix_lcp(self, swapped=()) -> LCP:
        """:meth:`pivoted_lcp` with the load ``B = 0``: its exact matrix alone, for what
        depends on the matrix only (:func:`ncopt.certify`, :func:`ncopt.classify`,
        :func:`ncopt.adversarial_loads`) when ``Bs^-1 B`` is beyond the float range
        (:class:`~ncopt.errors.FloatRangeError` with ``part == "load"``)."""
        return self.with_B(np.zeros(self.k)).pivoted_lcp(swapped)

    def nonsingular_swap(self) -> tuple[int, ...]:
        """:meth:`first_nonsingular_swap`; ProblemError when every complementary basis is
        singular (:func:`ncopt.solve` then solves (2.3) support by support)."""
        swap = self.first_nonsingular_swap()
        if swap is None:
            raise ProblemError("every complementary basis of the defining mapping (A1, A2) "
                               "is singular (each choice of columns, A1 e_i or -A2 e_i, is "
                               "linearly dependent): it has no LCP form in any basis")
        return swap

    def first_nonsingular_swap(self) -> tuple[int, ...] | None:
        """A swap set whose complementary basis is nonsingular (decided exactly; () first,
        then the smallest sets), or None when every complementary basis is singular."""
        k = self.k
        for size in range(k + 1):
            for swap in itertools.combinations(range(k), size):
                if self.basis_nonsingular(swap):
                    return swap
        return None

    def unswap(self, swapped, z: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Map a solution (z = v, w = u) of :meth:`pivoted_lcp` back to ``(x, y)``."""
        s = np.zeros(self.k, dtype=bool)
        s[list(swapped)] = True
        return np.where(s, z, w), np.where(s, w, z)
