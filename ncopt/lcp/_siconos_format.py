"""The Siconos data-file format, read strictly (the format: :mod:`ncopt.lcp.siconos`).

Parsers return plain arrays, so that :class:`ncopt.LCP` (``LCP.from_siconos``) and
:mod:`ncopt.lcp.siconos` (which builds the problem objects) both use them without
importing each other.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .._common import validate as iv
from ..errors import ProblemError

__all__ = ["MAX_N", "parse_lcp", "parse_fc2d"]

#: Largest number of pairs read by default: M is stored dense (8 n^2 bytes, twice over
#: while it is validated), and ncopt's methods are meant for tens to hundreds of pairs.
MAX_N = 4096

_NUMBER = re.compile(rb"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_INTEGER = re.compile(rb"[+-]?\d+")


class _Lines:
    """A data file as numbered lines, each split into tokens when it is read."""

    def __init__(self, path: Path):
        self.path = path
        try:
            data = path.read_bytes()
        except OSError as exc:
            raise ProblemError(f"file {str(path)!r} cannot be read: {exc.strerror}") from None
        self.size = len(data)
        self.lines = data.split(b"\n")
        if self.lines and self.lines[-1] == b"":
            self.lines.pop()  # the newline that ends the last line
        self.pos = 0  # index of the next line; its number is pos + 1

    def error(self, message: str, line: int | None = None) -> ProblemError:
        at = self.pos if line is None else line
        return ProblemError(f"{self.path}, line {at}: {message}")

    def _next(self, what: str) -> list[bytes]:
        if self.pos >= len(self.lines):
            raise ProblemError(f"{self.path}: the file ends (after line {len(self.lines)}) "
                               f"before {what}")
        raw = self.lines[self.pos].rstrip(b"\r")
        self.pos += 1
        try:
            raw.decode("ascii")
        except UnicodeDecodeError as exc:
            raise self.error(f"expected {what}, found a non-ASCII byte "
                             f"0x{raw[exc.start]:02x} at column {exc.start + 1}") from None
        return raw.split()

    def numbers(self, count: int, what: str) -> np.ndarray:
        """The next line: exactly ``count`` finite numbers."""
        tokens = self._next(what)
        if len(tokens) != count:
            raise self.error(f"expected {what}: {count} number{'s' if count != 1 else ''}, "
                             f"found {len(tokens)} item{'s' if len(tokens) != 1 else ''}")
        for i, tok in enumerate(tokens):
            if not _NUMBER.fullmatch(tok):
                raise self.error(f"{what}: item {i + 1} is not a number: {_show(tok)}")
        values = np.array([float(t) for t in tokens], dtype=float)
        if not np.isfinite(values).all():
            i = int(np.flatnonzero(~np.isfinite(values))[0])
            raise self.error(f"{what}: item {i + 1} overflows a float: {_show(tokens[i])}")
        return values

    def integers(self, count: int, what: str, minimum: int = 0) -> list[int]:
        """The next line: exactly ``count`` integers, each >= ``minimum``."""
        tokens = self._next(what)
        if len(tokens) != count:
            raise self.error(f"expected {what}: {count} integer{'s' if count != 1 else ''}, "
                             f"found {len(tokens)} item{'s' if len(tokens) != 1 else ''}")
        out = []
        for i, tok in enumerate(tokens):
            if not _INTEGER.fullmatch(tok):
                raise self.error(f"{what}: item {i + 1} is not an integer: {_show(tok)}")
            v = int(tok)
            if v < minimum:
                raise self.error(f"{what} must be at least {minimum}, got {v}")
            out.append(v)
        return out

    def integer(self, what: str, minimum: int = 0) -> int:
        return self.integers(1, what, minimum)[0]

    def need(self, items: int, what: str) -> None:
        """Refuse counts that this file is too short to hold: every item takes at least
        two bytes (a character and a separator)."""
        if 2 * items > self.size:
            raise self.error(f"{what} would need {items} numbers, more than a file of "
                             f"{self.size} bytes can hold")

    def no_more_data(self, after: str) -> None:
        """The free text after the data must not start with numbers (a sign that the
        data is longer than its header says)."""
        for i in range(self.pos, len(self.lines)):
            tokens = self.lines[i].split()
            if not tokens:
                continue
            if all(_NUMBER.fullmatch(t) for t in tokens):
                raise self.error(f"numbers after {after}: the file holds more data than its "
                                 "header declares", line=i + 1)
            return


def _show(tok: bytes) -> str:
    text = tok.decode("ascii", "replace")
    return repr(text if len(text) <= 30 else text[:27] + "...")


def _path(path) -> Path:
    p = Path(path)
    if not p.is_file():
        raise ProblemError(f"path {str(path)!r} is not a file")
    return p


def _size(t: _Lines, n: int, max_n: int, what: str) -> None:
    """Refuse, before allocating, a dense n x n matrix that is too large."""
    if n > max_n:
        raise t.error(f"{what} has n = {n} pairs, more than max_n = {max_n} (ncopt stores M "
                      f"dense: {8 * n * n / 2**20:.3g} MiB); pass max_n= to read it anyway")
    iv.affordable(f"reading {t.path.name} (a dense {n} x {n} matrix, twice)", 16.0 * n * n)


def _matrix_header(t: _Lines, n: int, *, dense: bool = True) -> None:
    """Rows, columns and (dense storage) the line "rows cols": all must equal n."""
    sizes = [t.integer("the number of rows", 1), t.integer("the number of columns", 1)]
    if dense:
        sizes += t.integers(2, "the numbers of rows and columns", 1)
    if any(s != n for s in sizes):
        raise t.error(f"matrix size {' x '.join(map(str, sizes[:2]))} does not match n = {n}"
                      + (f" (the line \"rows cols\" says {sizes[2]} {sizes[3]})"
                         if dense else ""))


def _dense(t: _Lines, n: int, name: str = "M") -> np.ndarray:
    _matrix_header(t, n)
    t.need(n * n + n, f"a dense {n} x {n} matrix and its q")
    M = np.empty((n, n))
    for j in range(n):  # one column per printed line
        M[:, j] = t.numbers(n, f"column {j} of {name}")
    return M


def _sparse_block(t: _Lines, n: int) -> np.ndarray:
    _matrix_header(t, n, dense=False)
    nblocks = t.integer("the number of blocks")
    at = t.pos
    nbr = t.integer("the number of block rows", 1)
    nbc = t.integer("the number of block columns", 1)
    if nbr > n or nbc > n:
        raise t.error(f"{nbr} block rows and {nbc} block columns do not fit n = {n}")
    if nblocks > nbr * nbc:
        raise t.error(f"{nblocks} blocks do not fit {nbr} x {nbc} block positions", line=at)
    t.need(nblocks + n, f"{nblocks} blocks and a q of {n} entries")
    row_ends = _cumulative(t, nbr, n, "block-row")
    col_ends = _cumulative(t, nbc, n, "block-column")
    filled1 = t.integer("the length of the block-row pointer")
    if filled1 != nbr + 1:
        raise t.error(f"the block-row pointer must have {nbr + 1} entries (block rows + 1), "
                      f"the file says {filled1}")
    filled2 = t.integer("the length of the block-column index")
    if filled2 != nblocks:
        raise t.error(f"the block-column index must have {nblocks} entries (one per block), "
                      f"the file says {filled2}")
    row_ptr = t.integers(filled1, "the block-row pointers")
    at = t.pos
    if row_ptr[0] != 0 or row_ptr[-1] != nblocks or any(
            b < a for a, b in zip(row_ptr, row_ptr[1:], strict=False)):
        raise t.error(f"the block-row pointers must start at 0, never decrease and end at "
                      f"{nblocks}, got {row_ptr}", line=at)
    col_idx = t.integers(filled2, "the block-column indices") if nblocks else \
        t.integers(0, "the (empty) block-column indices")
    at = t.pos
    for br in range(nbr):
        cols = col_idx[row_ptr[br]:row_ptr[br + 1]]
        if any(c >= nbc for c in cols):
            raise t.error(f"block row {br} names block column {max(cols)}, but there are "
                          f"{nbc} block columns (0 to {nbc - 1})", line=at)
        if any(b <= a for a, b in zip(cols, cols[1:], strict=False)):
            raise t.error(f"the block columns of block row {br} must increase (each block "
                          f"stored once), got {cols}", line=at)
    r0 = [0, *row_ends[:-1]]
    c0 = [0, *col_ends[:-1]]
    entries = sum((row_ends[br] - r0[br]) * (col_ends[col_idx[b]] - c0[col_idx[b]])
                  for br in range(nbr) for b in range(row_ptr[br], row_ptr[br + 1]))
    t.need(entries + n, f"the {entries} entries of the blocks and q")
    M = np.zeros((n, n))
    for br in range(nbr):
        for b in range(row_ptr[br], row_ptr[br + 1]):
            number = t.integer(f"the number of block {b}")
            if number != b:
                raise t.error(f"expected block number {b}, found {number}")
            bc = col_idx[b]
            h, w = row_ends[br] - r0[br], col_ends[bc] - c0[bc]
            block = np.empty(h * w)
            for e in range(h * w):
                block[e] = t.numbers(1, f"entry {e} of block {b} ({h} x {w}, column-major)")[0]
            M[r0[br]:row_ends[br], c0[bc]:col_ends[bc]] = block.reshape(w, h).T
    return M


def _cumulative(t: _Lines, count: int, n: int, what: str) -> list[int]:
    ends = t.integers(count, f"the cumulative {what} sizes", 1)
    if ends[-1] != n or any(b <= a for a, b in zip(ends, ends[1:], strict=False)):
        raise t.error(f"the cumulative {what} sizes must increase to n = {n}, got {ends}")
    return ends


def parse_lcp(path, max_n: int = MAX_N):
    """``(M, q, name)`` of a Siconos LCP file (see :func:`ncopt.lcp.siconos.read_lcp`)."""
    max_n = iv.integer("max_n", max_n, minimum=1)
    p = _path(path)
    if p.name.startswith("FC2D"):
        raise ProblemError(f"{p.name} is a 2-D frictional-contact problem, not an LCP: read it "
                           "with ncopt.lcp.siconos.read_fc2d (its .lcp() gives the LCP form)")
    t = _Lines(p)
    n = t.integer("n, the number of pairs", 1)
    t.need(n, f"n = {n} pairs (q alone has n entries)")
    _size(t, n, max_n, p.name)
    storage = t.integer("the storage type (0 dense, 1 sparse block)")
    if storage == 0:
        M = _dense(t, n)
    elif storage == 1:
        M = _sparse_block(t, n)
    else:
        raise t.error(f"the storage type must be 0 (dense) or 1 (sparse block), got {storage}")
    q = t.numbers(n, "q")
    t.no_more_data("q")
    return M, q, p.stem


def parse_fc2d(path, max_n: int = MAX_N):
    """``(W, q, mu, name)`` of a Siconos FC2D file (see :func:`ncopt.lcp.siconos.read_fc2d`)."""
    max_n = iv.integer("max_n", max_n, minimum=1)
    p = _path(path)
    t = _Lines(p)
    dim = t.integer("the dimension", 1)
    if dim != 2:
        raise t.error(f"the dimension must be 2 for a 2-D problem, got {dim}")
    nc = t.integer("the number of contacts", 1)
    t.need(3 * nc, f"{nc} contacts (q and mu alone have 3 entries per contact)")
    _size(t, 4 * nc, max_n, p.name)  # the LCP form has 4 pairs per contact
    storage = t.integer("the storage type")
    if storage != 0:
        raise t.error(f"only dense storage (0) is supported for FC2D files, got {storage}")
    W = _dense(t, 2 * nc, "W")
    q = t.numbers(2 * nc, "q")
    mu = t.numbers(nc, "mu, one friction coefficient per contact")
    if (mu < 0).any():
        raise t.error(f"friction coefficients must be non-negative, got {mu.tolist()}")
    t.no_more_data("mu")
    return W, q, mu, p.stem
