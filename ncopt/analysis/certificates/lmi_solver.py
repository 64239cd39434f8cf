"""The diagonal LMI ``max t : D A + A^T D >= t I, d >= 0, sum d = k`` for Clarabel.

Clarabel checks its time limit between interior-point steps, and its setup and every
step factor a dense matrix of order k(k+1)/2 (the PSD cone): at k = 150 a single step
takes tens of seconds.  With a time limit the solve therefore runs in a child process
that is killed at the deadline (:func:`solve_diagonal_lmi`).  This file is that child's
program too: run by its path it imports only numpy, scipy and clarabel, never ncopt
(whose import costs a second), reads the matrix on stdin and writes the answer back.

Clarabel's standard form is ``min x^T P x / 2 + c^T x  s.t.  A x + s = b, s in K``.
With ``x = (d_1 .. d_k, t)``: ``c = -e_t``; the zero cone ``sum d = k``; the nonnegative
cone ``s = d``; the PSD cone ``s = svec(sum_i d_i (E_i A + A^T E_i) - t I)``, where svec
stacks the upper triangle column by column with the off-diagonal entries times sqrt 2
and ``E_i A + A^T E_i`` has row and column i equal to A's row i (its (i, i) entry 2 A_ii).

References
----------
Clarabel: P. Goulart, Y. Chen, "Clarabel: An interior-point solver for conic programs
with quadratic objectives" (2024).
"""

from __future__ import annotations

import io
import subprocess
import sys

import numpy as np

__all__ = ["diagonal_lmi_data", "solve_diagonal_lmi"]

_SQRT2 = float(np.sqrt(2.0))
#: A slow machine's dense factorisation speed (flop/s), and the step time (s) below
#: which Clarabel runs in this process: its own time limit then overshoots by a step.
_SLOW_FLOPS = 1e9
_SHORT_STEP = 0.1


def diagonal_lmi_data(A: np.ndarray):
    """``(P, c, Acon, b, cone_sizes)`` of the LMI in Clarabel's form (module notes);
    the matrices as scipy CSC, the cones (zero, nonnegative, PSD triangle of order k)."""
    import scipy.sparse as sp

    k = A.shape[0]
    nv = k + 1
    m_psd = k * (k + 1) // 2
    rows, cols, vals = [], [], []
    rows += [0] * k
    cols += list(range(k))
    vals += [1.0] * k
    for i in range(k):  # s = d: A x + s = 0 with A = -I
        rows.append(1 + i)
        cols.append(i)
        vals.append(-1.0)
    base = 1 + k
    pos = 0
    for c in range(k):  # upper triangle, column by column
        for r in range(c + 1):
            row = base + pos
            pos += 1
            scale = 1.0 if r == c else _SQRT2
            # entry (r, c) of sum_i d_i (E_i A + A^T E_i): d_r A_rc + d_c A_cr
            if r == c:
                rows.append(row)
                cols.append(r)
                vals.append(-2.0 * A[r, r])
                rows.append(row)
                cols.append(k)
                vals.append(1.0)  # - t I, moved to the left: +t
            else:
                rows += [row, row]
                cols += [r, c]
                vals += [-scale * A[r, c], -scale * A[c, r]]
    Acon = sp.csc_matrix((vals, (rows, cols)), shape=(1 + k + m_psd, nv))
    b = np.zeros(1 + k + m_psd)
    b[0] = float(k)
    P = sp.csc_matrix((nv, nv))
    cvec = np.zeros(nv)
    cvec[k] = -1.0
    return P, cvec, Acon, b, (1, k, k)


def _solve_here(A: np.ndarray, time_limit: float | None):
    """``(status, t, d)`` from Clarabel in this process (status "solved", "almost solved",
    ... as Clarabel names them, lower case)."""
    import clarabel

    P, c, Acon, b, (nz, nn, kp) = diagonal_lmi_data(A)
    cones = [clarabel.ZeroConeT(nz), clarabel.NonnegativeConeT(nn), clarabel.PSDTriangleConeT(kp)]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    if time_limit is not None:
        settings.time_limit = float(time_limit)
    sol = clarabel.DefaultSolver(P, c, Acon, b, cones, settings).solve()
    status = str(sol.status).split(".")[-1].lower()
    x = np.asarray(sol.x, dtype=float)
    return status, float(x[-1]), x[:-1].copy()


def solve_diagonal_lmi(A: np.ndarray, deadline=None):
    """``(status, t, d)`` for the LMI of A (already scaled), bounded by ``deadline``.

    Without a limit, here; with one, here too when a step is short even on a slow
    machine (:data:`_SLOW_FLOPS`; Clarabel's own limit then holds within that step),
    else in a child process (``python`` running this file) killed at the deadline --
    then TimeLimitReached.
    """
    from ..._common.deadline import TimeLimitReached

    if deadline is None or not deadline:
        return _solve_here(A, None)
    left = deadline.remaining()
    if left <= 0:
        raise TimeLimitReached(deadline.time_limit)
    n = A.shape[0] * (A.shape[0] + 1) / 2
    if n ** 3 / 3 / _SLOW_FLOPS < _SHORT_STEP:
        return _solve_here(A, left)
    buf = io.BytesIO()
    np.save(buf, np.asarray(A, dtype=float), allow_pickle=False)
    np.save(buf, np.array([left]), allow_pickle=False)
    try:
        proc = subprocess.Popen([sys.executable, "-I", __file__], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    except OSError:  # no interpreter to start (embedded Python): here, Clarabel's limit
        return _solve_here(A, left)
    try:
        out, err = proc.communicate(buf.getvalue(), timeout=max(left, 1e-3))
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise TimeLimitReached(deadline.time_limit) from None
    if proc.returncode != 0:
        last = err.decode(errors="replace").strip().splitlines()[-1:] or ["no message"]
        from ...errors import SolverError  # (here, not at the top: this file is also the child)

        raise SolverError(f"the Clarabel child process failed: {last[0]}")
    res = io.BytesIO(out)
    status = bytes(np.load(res)).decode()
    tx = np.load(res)
    return status, float(tx[0]), tx[1:].copy()


def _child() -> None:  # pragma: no cover - runs in the child process
    data = io.BytesIO(sys.stdin.buffer.read())
    A = np.load(data)
    left = float(np.load(data)[0])
    status, t, d = _solve_here(A, left)
    out = io.BytesIO()
    np.save(out, np.frombuffer(status.encode(), dtype=np.uint8))
    np.save(out, np.concatenate([[t], d]))
    sys.stdout.buffer.write(out.getvalue())


if __name__ == "__main__":  # pragma: no cover - the child process
    _child()
