"""Readers for the Siconos numerics test files (data only; nothing is executed).

LCP files (``lcp_*.dat``)
    line 1: n; line 2: storage (0 dense, 1 sparse block); then, for dense storage,
    rows, cols and "rows cols", the n x n matrix **one column per line**
    (column-major), the n entries of q, then free text.  Sparse-block storage
    (Siconos' ``SparseBlockStructuredMatrix``): rows, cols, the number of blocks,
    the numbers of block rows and block columns, the cumulative block sizes of rows
    and of columns, the two index-array lengths, the block-row pointers, the block
    column indices, then each block (its number, then its entries column-major),
    then q.

Frictional-contact files (``FC2D_*.dat``)
    dimension (2), number of contacts, then a dense matrix as above (the Delassus
    matrix W), q, and one friction coefficient per contact: the impulse-level
    problem ``u = W r + q`` with, per contact, normal (u_n, r_n) and tangential
    (u_t, r_t) parts.  :meth:`FrictionContact2D.lcp` gives its classical LCP form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import _validate as iv
from .errors import ProblemError
from .lcp import LCP

__all__ = ["read_lcp", "read_fc2d", "FrictionContact2D"]


class _Tokens:
    def __init__(self, path: Path):
        self.path = path
        try:
            text = path.read_text()
        except OSError as exc:
            raise ProblemError(f"path {str(path)!r} cannot be read: {exc.strerror}") from None
        self.tokens = text.split()
        self.pos = 0

    def number(self, what: str) -> float:
        if self.pos >= len(self.tokens):
            raise ProblemError(f"{self.path.name}: file ends before {what}")
        tok = self.tokens[self.pos]
        self.pos += 1
        try:
            v = float(tok)
        except ValueError:
            raise ProblemError(f"{self.path.name}: expected a number for {what}, "
                               f"got {tok!r}") from None
        if not math.isfinite(v):
            raise ProblemError(f"{self.path.name}: {what} is not finite ({tok!r})")
        return v

    def integer(self, what: str, minimum: int = 0) -> int:
        v = self.number(what)
        if v != int(v) or v < minimum:
            raise ProblemError(f"{self.path.name}: {what} must be an integer >= {minimum}, got {v}")
        return int(v)

    def numbers(self, n: int, what: str) -> np.ndarray:
        return np.array([self.number(f"{what} (entry {i + 1} of {n})") for i in range(n)])


def _path(path) -> Path:
    p = Path(path)
    if not p.is_file():
        raise ProblemError(f"path {str(path)!r} is not a file")
    return p


def _dense(t: _Tokens, n: int) -> np.ndarray:
    rows, cols = t.integer("rows", 1), t.integer("cols", 1)
    rows2, cols2 = t.integer("rows"), t.integer("cols")
    if (rows, cols, rows2, cols2) != (n, n, n, n):
        raise ProblemError(f"{t.path.name}: matrix size {rows} x {cols} does not match n = {n}")
    return t.numbers(n * n, "matrix").reshape(n, n).T  # one column per printed line


def _sparse_block(t: _Tokens, n: int) -> np.ndarray:
    rows, cols = t.integer("rows", 1), t.integer("cols", 1)
    if (rows, cols) != (n, n):
        raise ProblemError(f"{t.path.name}: matrix size {rows} x {cols} does not match n = {n}")
    nblocks = t.integer("number of blocks")
    nbr, nbc = t.integer("block rows", 1), t.integer("block columns", 1)
    row_ends = [t.integer("block row size") for _ in range(nbr)]
    col_ends = [t.integer("block column size") for _ in range(nbc)]
    if row_ends[-1] != n or col_ends[-1] != n or row_ends != sorted(row_ends) \
            or col_ends != sorted(col_ends):
        raise ProblemError(f"{t.path.name}: cumulative block sizes must increase to n = {n}")
    filled1, filled2 = t.integer("index1 length"), t.integer("index2 length")
    if filled1 != nbr + 1 or filled2 != nblocks:
        raise ProblemError(f"{t.path.name}: block index lengths {filled1}, {filled2} do not fit "
                           f"{nbr} block rows and {nblocks} blocks")
    row_ptr = [t.integer("block row pointer") for _ in range(filled1)]
    col_idx = [t.integer("block column index") for _ in range(filled2)]
    M = np.zeros((n, n))
    r0 = [0] + row_ends[:-1]
    c0 = [0] + col_ends[:-1]
    for br in range(nbr):
        for b in range(row_ptr[br], row_ptr[br + 1]):
            number = t.integer("block number")
            if number != b:
                raise ProblemError(f"{t.path.name}: expected block {b}, found {number}")
            bc = col_idx[b]
            if not 0 <= bc < nbc:
                raise ProblemError(f"{t.path.name}: block column {bc} is out of range")
            h, w = row_ends[br] - r0[br], col_ends[bc] - c0[bc]
            block = t.numbers(h * w, f"block {b}").reshape(w, h).T  # column-major
            M[r0[br]:row_ends[br], c0[bc]:col_ends[bc]] = block
    return M


def read_lcp(path) -> LCP:
    """Read a Siconos LCP file (dense or sparse-block) as an :class:`~ncopt.LCP`."""
    p = _path(path)
    if p.name.startswith("FC2D"):
        raise ProblemError(f"{p.name} is a 2-D frictional-contact problem, not an LCP: read it "
                           "with ncopt.siconos.read_fc2d (its .lcp() gives the LCP form)")
    t = _Tokens(p)
    n = t.integer("n", 1)
    storage = t.integer("storage type")
    if storage == 0:
        M = _dense(t, n)
    elif storage == 1:
        M = _sparse_block(t, n)
    else:
        raise ProblemError(f"{p.name}: storage type must be 0 (dense) or 1 (sparse block), "
                           f"got {storage}")
    q = t.numbers(n, "q")
    return LCP(M, q, name=p.stem)


@dataclass(frozen=True, eq=False)
class FrictionContact2D:
    """The impulse-level 2-D frictional contact problem of a Siconos ``FC2D_*`` file.

    ``u = W r + q`` with ``u = (u_n1, u_t1, u_n2, u_t2, ...)``; per contact
    0 <= u_n _|_ r_n >= 0, |r_t| <= mu r_n and r_t opposes u_t when sliding.
    """

    W: np.ndarray
    q: np.ndarray
    mu: np.ndarray
    name: str = ""

    def __post_init__(self):
        W = iv.square_matrix("W", self.W)
        nc = W.shape[0] // 2
        if W.shape[0] != 2 * nc:
            raise ProblemError(f"W must be 2 x (number of contacts) square, got {W.shape}")
        object.__setattr__(self, "W", W)
        object.__setattr__(self, "q", iv.real_vector("q", self.q, 2 * nc))
        mu = iv.real_vector("mu", self.mu, nc)
        if (mu < 0).any():
            raise ProblemError(f"mu must be non-negative, got {mu}")
        object.__setattr__(self, "mu", mu)

    @property
    def contacts(self) -> int:
        return self.W.shape[0] // 2

    def lcp(self) -> LCP:
        """The classical LCP form with 4 pairs per contact.

        Unknowns ``z = (r_n, r_t+, r_t-, lam)`` per contact, with r_t = r_t+ - r_t-:

            w1 = u_n               _|_ r_n
            w2 = lam + u_t         _|_ r_t+
            w3 = lam - u_t         _|_ r_t-
            w4 = mu r_n - r_t+ - r_t-  _|_ lam

        so lam = |u_t| when sliding.  When a contact has r_n = 0 and u_t = 0 exactly,
        lam is not determined (a continuum in lam alone).
        """
        nc = self.contacts
        W, q, mu = self.W, self.q, self.mu
        size = 4 * nc
        M = np.zeros((size, size))
        qq = np.zeros(size)
        # columns of the impulses in terms of z: r_n = z[4c], r_t = z[4c+1] - z[4c+2]
        R = np.zeros((2 * nc, size))
        for c in range(nc):
            R[2 * c, 4 * c] = 1.0
            R[2 * c + 1, 4 * c + 1] = 1.0
            R[2 * c + 1, 4 * c + 2] = -1.0
        U = W @ R  # u = U z + q
        for c in range(nc):
            n_, t_ = 2 * c, 2 * c + 1
            M[4 * c] = U[n_]
            qq[4 * c] = q[n_]
            M[4 * c + 1] = U[t_]
            M[4 * c + 1, 4 * c + 3] += 1.0
            qq[4 * c + 1] = q[t_]
            M[4 * c + 2] = -U[t_]
            M[4 * c + 2, 4 * c + 3] += 1.0
            qq[4 * c + 2] = -q[t_]
            M[4 * c + 3, 4 * c] = mu[c]
            M[4 * c + 3, 4 * c + 1] = -1.0
            M[4 * c + 3, 4 * c + 2] = -1.0
        return LCP(M, qq, name=f"{self.name} (LCP form)")


def read_fc2d(path) -> FrictionContact2D:
    """Read a Siconos ``FC2D_*`` frictional-contact file."""
    p = _path(path)
    t = _Tokens(p)
    dim = t.integer("dimension", 1)
    if dim != 2:
        raise ProblemError(f"{p.name}: dimension must be 2 for a 2-D problem, got {dim}")
    nc = t.integer("number of contacts", 1)
    storage = t.integer("storage type")
    if storage != 0:
        raise ProblemError(f"{p.name}: only dense storage (0) is supported here, got {storage}")
    W = _dense(t, 2 * nc)
    q = t.numbers(2 * nc, "q")
    mu = t.numbers(nc, "mu")
    return FrictionContact2D(W, q, mu, name=p.stem)
