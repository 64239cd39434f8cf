"""Readers for the Siconos numerics test files (data only; nothing is executed).

The reader is strict: the files have a line structure (Siconos writes them with
``fprintf``, one item per line as below), and a file that deviates from it -- a
missing or extra entry, a block out of place, a count that does not fit -- is refused
with a :class:`~ncopt.ProblemError` naming the file and the line, never read as a
different problem.  Every count is checked against the length of the file before
anything is allocated.

LCP files (``lcp_*.dat``), dense storage::

    n
    0                       storage type: dense
    n                       rows
    n                       columns
    n n                     rows and columns
    M[0,0] M[1,0] ...       the n x n matrix, **one column per line** (column-major)
    ...                     (n lines of n numbers)
    q[0] q[1] ...           q, one line of n numbers
    free text               (comments: the example's origin; not interpreted)

Sparse-block storage (Siconos' ``SparseBlockStructuredMatrix``), after ``n`` and
``1`` (storage type: sparse block)::

    n                       rows
    n                       columns
    nblocks                 number of stored blocks
    nbr                     number of block rows
    nbc                     number of block columns
    r_1 ... r_nbr           cumulative block-row sizes (increasing, r_nbr = n)
    c_1 ... c_nbc           cumulative block-column sizes (increasing, c_nbc = n)
    nbr+1                   length of the block-row pointer
    nblocks                 length of the block-column index
    p_0 ... p_nbr           block-row pointers (p_0 = 0, non-decreasing, p_nbr = nblocks)
    j_0 ... j_(nblocks-1)   block column of every block (increasing within a block row)
    then for every block b = 0, 1, ...: a line ``b``, then its h x w entries
    column-major, one per line
    q[0] q[1] ...           q, one line of n numbers
    free text

Frictional-contact files (``FC2D_*.dat``)::

    2                       dimension
    nc                      number of contacts
    0                       storage type: dense
    2nc, 2nc, "2nc 2nc"     as above
    W                       the Delassus matrix, 2nc lines of 2nc numbers (column-major)
    q                       one line of 2nc numbers
    mu                      one line of nc friction coefficients

the impulse-level problem ``u = W r + q`` with, per contact, normal (u_n, r_n) and
tangential (u_t, r_t) parts.  :meth:`FrictionContact2D.lcp` gives its classical LCP
form.

Numbers are C decimal literals (``-1``, ``2.5e-3``; no ``nan``, ``inf``, ``0x..`` or
``1_000``); integers are plain digits.  Lines end in ``\\n`` or ``\\r\\n``; the data
lines are ASCII (a comment after the data may be in any encoding).  ncopt's LCP is
dense, so a problem above ``max_n`` pairs (default :data:`MAX_N`) is refused before
its matrix is allocated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._common import validate as iv
from ..errors import ProblemError
from ._siconos_format import MAX_N, parse_fc2d, parse_lcp
from .data import LCP

__all__ = ["read_lcp", "read_fc2d", "FrictionContact2D", "MAX_N"]


def read_lcp(path, *, max_n: int = MAX_N) -> LCP:
    """Read a Siconos LCP file (dense or sparse-block storage) as an :class:`~ncopt.LCP`.

    Parameters
    ----------
    path : str or Path
    max_n : int, optional
        Largest number of pairs to read (default :data:`MAX_N`); larger files are
        refused before their matrix is allocated.

    Raises
    ------
    ProblemError
        The file is missing, unreadable or deviates from the format (the message names
        the file and the line).

    Examples
    --------
    >>> from ncopt.lcp.siconos import read_lcp
    >>> lcp = read_lcp("tests/data/siconos/lcp_deudeu.dat")
    >>> lcp.M.tolist(), lcp.q.tolist()
    ([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0])
    """
    M, q, name = parse_lcp(path, iv.integer("max_n", max_n, minimum=1))
    return LCP(M, q, name=name)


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


def read_fc2d(path, *, max_n: int = MAX_N) -> FrictionContact2D:
    """Read a Siconos ``FC2D_*`` frictional-contact file (format in the module notes)."""
    W, q, mu, name = parse_fc2d(path, iv.integer("max_n", max_n, minimum=1))
    return FrictionContact2D(W, q, mu, name=name)
