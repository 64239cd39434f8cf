"""The Siconos LCP collection: readers, and the solution counts established here.

Counts were established by exact enumeration and agree with an independent exact
brute force (every basis in rational arithmetic) for every file with k <= 12.  The
comments say why each count is what it is where the file's own notes tell.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import SICONOS, assert_solution, exact_solution_set

import ncopt
from ncopt.lcp.siconos import read_fc2d, read_lcp

# file -> (k, count, degenerate)
COUNTS = {
    "lcp_CPS_1.dat": (2, math.inf, True),   # "set of solution is z_1 + z_2 = 1"
    "lcp_CPS_2.dat": (3, 1, True),
    "lcp_CPS_3.dat": (4, 3, True),          # bimatrix game: three equilibria
    "lcp_CPS_4.dat": (4, 1, True),
    "lcp_CPS_4bis.dat": (4, 1, True),
    "lcp_CPS_5.dat": (2, math.inf, True),   # w2 = -w1 forces w = 0: z2 = z1 + 1
    "lcp_Pang_isolated_sol.dat": (3, 1, True),
    "lcp_Pang_isolated_sol_perturbed.dat": (3, 0, True),
    "lcp_deudeu.dat": (2, 1, False),
    "lcp_deudeu_block.dat": (2, 1, False),
    "lcp_enum_fails.dat": (9, 1, True),
    "lcp_exp_murty.dat": (6, 1, False),
    "lcp_exp_murty2.dat": (6, 1, False),
    "lcp_inf_sol_perturbed.dat": (3, math.inf, True),  # z1 = 1, z3 = z2 + 1e-4
    "lcp_ortiz.dat": (4, 1, False),
    "lcp_ortiz_block.dat": (4, 1, False),
    "lcp_trivial.dat": (9, 1, False),
    "lcp_trivial_block.dat": (9, 1, False),
}
FC2D = {"FC2D_SliderCrankLagrangian00000.dat": (8, 1, True),
        "FC2D_SliderCrankLagrangian00001.dat": (8, 1, True)}


@pytest.mark.parametrize("name", sorted(COUNTS))
def test_siconos_lcp_counts(name):
    k, count, degenerate = COUNTS[name]
    lcp = ncopt.LCP.from_siconos(SICONOS / name)
    assert lcp.k == k
    sols = ncopt.solve(lcp)
    assert sols.complete
    assert (sols.count, sols.degenerate) == (count, degenerate)
    for s in sols:
        assert_solution(lcp, s.z)
    ref, continuum = exact_solution_set(lcp)
    assert continuum == (count == math.inf)
    if not continuum:
        assert len(ref) == count


@pytest.mark.parametrize("name", sorted(FC2D))
def test_siconos_fc2d_lcp_form_counts(name):
    k, count, degenerate = FC2D[name]
    fc = read_fc2d(SICONOS / name)
    assert fc.contacts == 2 and fc.mu.tolist() == [0.01, 0.01]
    lcp = fc.lcp()
    sols = ncopt.solve(lcp)
    assert (lcp.k, sols.count, sols.degenerate) == (k, count, degenerate)
    # The LCP solution is a Coulomb solution of u = W r + q.
    z = sols[0].z
    r = np.array([[z[4 * c], z[4 * c + 1] - z[4 * c + 2]] for c in range(2)]).reshape(-1)
    u = fc.W @ r + fc.q
    for c in range(2):
        rn, rt, un = r[2 * c], r[2 * c + 1], u[2 * c]
        assert rn >= 0 and un >= -1e-12 and abs(rn * un) <= 1e-9
        assert abs(rt) <= fc.mu[c] * rn + 1e-12


def test_dense_file_is_read_column_by_column():
    # lcp_ortiz.dat prints M column by column; row 0 of M is (3, 1, 0, -1).
    lcp = ncopt.LCP.from_siconos(SICONOS / "lcp_ortiz.dat")
    np.testing.assert_array_equal(lcp.M[0], [3.0, 1.0, 0.0, -1.0])
    np.testing.assert_array_equal(lcp.q, [-2.0, 1.0, -1.0, 1.0])


@pytest.mark.parametrize("stem", ["lcp_ortiz", "lcp_deudeu", "lcp_trivial"])
def test_block_storage_equals_dense_storage(stem):
    dense = ncopt.LCP.from_siconos(SICONOS / f"{stem}.dat")
    block = ncopt.LCP.from_siconos(SICONOS / f"{stem}_block.dat")
    np.testing.assert_array_equal(dense.M, block.M)
    np.testing.assert_array_equal(dense.q, block.q)


def test_fc2d_file_is_not_an_lcp():
    with pytest.raises(ncopt.ProblemError, match="read_fc2d"):
        ncopt.LCP.from_siconos(SICONOS / "FC2D_SliderCrankLagrangian00000.dat")


def _fscanf_read(path):
    """An independent reader with Siconos' own (fscanf, whitespace-blind) semantics:
    what the strict reader must agree with on every well-formed file."""
    tok = path.read_text().split()
    pos = 0

    def take(count=1):
        nonlocal pos
        out = tok[pos:pos + count]
        pos += count
        return out

    n, storage = int(take()[0]), int(take()[0])
    if storage == 0:
        take(4)  # rows, cols, "rows cols"
        M = np.array(take(n * n), dtype=float).reshape(n, n).T  # column-major
    else:
        take(2)
        nblocks, nbr, nbc = (int(v) for v in take(3))
        rows = [0, *map(int, take(nbr))]
        cols = [0, *map(int, take(nbc))]
        take(2)
        ptr = [int(v) for v in take(nbr + 1)]
        idx = [int(v) for v in take(nblocks)]
        M = np.zeros((n, n))
        for br in range(nbr):
            for b in range(ptr[br], ptr[br + 1]):
                take()  # the block's number
                h, w = rows[br + 1] - rows[br], cols[idx[b] + 1] - cols[idx[b]]
                block = np.array(take(h * w), dtype=float).reshape(w, h).T
                M[rows[br]:rows[br + 1], cols[idx[b]]:cols[idx[b] + 1]] = block
    return M, np.array(take(n), dtype=float)


@pytest.mark.parametrize("name", sorted(p.name for p in SICONOS.glob("lcp_*.dat")))
def test_every_collection_file_reads_as_siconos_reads_it(name):
    lcp = ncopt.LCP.from_siconos(SICONOS / name)
    M, q = _fscanf_read(SICONOS / name)
    np.testing.assert_array_equal(lcp.M, M)
    np.testing.assert_array_equal(lcp.q, q)


@pytest.mark.parametrize("name", sorted(FC2D))
def test_fc2d_files_read_as_siconos_reads_them(name):
    tok = (SICONOS / name).read_text().split()
    nc = int(tok[1])
    m = 2 * nc
    at = 7  # after dim, nc, storage, rows, cols and "rows cols"
    W = np.array(tok[at:at + m * m], dtype=float).reshape(m, m).T  # column-major
    q = np.array(tok[at + m * m:at + m * m + m], dtype=float)
    mu = np.array(tok[at + m * m + m:at + m * m + m + nc], dtype=float)
    fc = read_fc2d(SICONOS / name)
    np.testing.assert_array_equal(fc.W, W)
    np.testing.assert_array_equal(fc.q, q)
    np.testing.assert_array_equal(fc.mu, mu)


def test_crlf_line_ends_read_the_same(tmp_path):
    f = tmp_path / "crlf.dat"
    f.write_bytes((SICONOS / "lcp_ortiz_block.dat").read_bytes().replace(b"\n", b"\r\n"))
    a, b = ncopt.LCP.from_siconos(f), ncopt.LCP.from_siconos(SICONOS / "lcp_ortiz_block.dat")
    np.testing.assert_array_equal(a.M, b.M)
    np.testing.assert_array_equal(a.q, b.q)


def test_missing_file_is_reported(tmp_path):
    with pytest.raises(ncopt.ProblemError, match="is not a file"):
        ncopt.LCP.from_siconos(tmp_path / "missing.dat")


DENSE = "2\n0\n2\n2\n2 2\n1 0\n0 1\n-1 -1\n"
BLOCK = (SICONOS / "lcp_ortiz_block.dat").read_text()


def _lines(text, line, new):
    """``text`` with its 1-based line ``line`` replaced by ``new`` (None: removed)."""
    rows = text.split("\n")
    rows[line - 1:line] = [] if new is None else [new]
    return "\n".join(rows)


@pytest.mark.parametrize("text, fragment", [
    # a missing matrix entry: token readers shift everything and read another LCP
    (_lines(DENSE, 7, "1"), r"line 7: expected column 1 of M: 2 numbers, found 1 item$"),
    (_lines(DENSE, 6, "1 0 5"), "line 6: expected column 0 of M: 2 numbers, found 3 items"),
    (_lines(DENSE, 8, "-1"), "line 8: expected q: 2 numbers, found 1"),
    (DENSE.replace("0 1\n", "0 x\n"), "line 7: column 1 of M: item 2 is not a number: 'x'"),
    (DENSE.replace("0 1\n", "0 nan\n"), "line 7: .* item 2 is not a number: 'nan'"),
    (DENSE.replace("0 1\n", "0 inf\n"), "is not a number: 'inf'"),
    (DENSE.replace("0 1\n", "0 1_0\n"), "is not a number: '1_0'"),
    (DENSE.replace("0 1\n", "0 1e999\n"), "line 7: column 1 of M: item 2 overflows a float"),
    (DENSE.replace("2\n0\n", "2.0\n0\n", 1), "line 1: n, the number of pairs: item 1 is not "
                                                "an integer: '2.0'"),
    (_lines(DENSE, 1, "0"), "line 1: n, the number of pairs must be at least 1, got 0"),
    (_lines(DENSE, 2, "2"), "line 2: the storage type must be 0 .* got 2"),
    (_lines(DENSE, 5, "2 3"), "line 5: matrix size 2 x 2 does not match n = 2"),
    (_lines(DENSE, 5, "2"), "line 5: expected the numbers of rows and columns: 2 integers"),
    (DENSE + "3 4\n", "line 9: numbers after q: the file holds more data"),
    (DENSE[:-7], r"ends \(after line 7\) before q"),
    (_lines(DENSE, 1, "1000000000"), "line 1: n = 1000000000 pairs .* more than a file of "
                                     r"\d+ bytes can hold"),
    # sparse-block storage (lcp_ortiz_block.dat: 4 x 4 in 2 x 2 blocks)
    (_lines(BLOCK, 12, "0\t4\t2\t"), "line 12: the block-row pointers must start at 0, never "
                                     "decrease and end at 4"),
    (_lines(BLOCK, 13, "0\t0\t0\t1\t"), "line 13: the block columns of block row 0 must "
                                         "increase .* got \\[0, 0\\]"),
    (_lines(BLOCK, 13, "0\t2\t0\t1\t"), "line 13: block row 0 names block column 2"),
    (_lines(BLOCK, 19, "7"), "line 19: expected block number 1, found 7"),
    # a missing block entry: the next block's number is read as the entry, and then
    # the line after it is no block number
    (_lines(BLOCK, 16, None), "line 19: the number of block 1: item 1 is not an integer"),
    (_lines(BLOCK, 8, "2\t3\t"), "line 8: the cumulative block-row sizes must increase to "
                                 "n = 4"),
    (_lines(BLOCK, 8, "3\t2\t"), "line 8: the cumulative block-row sizes must increase"),
    (_lines(BLOCK, 10, "2"), "line 10: the block-row pointer must have 3 entries"),
    (_lines(BLOCK, 5, "9"), "line 5: 9 blocks do not fit 2 x 2 block positions"),
])
def test_malformed_file_is_refused_with_its_line(tmp_path, text, fragment):
    f = tmp_path / "bad.dat"
    f.write_text(text)
    with pytest.raises(ncopt.ProblemError, match=fragment) as exc:
        ncopt.LCP.from_siconos(f)
    assert str(exc.value).startswith(f"{f}, line ") or "the file ends" in str(exc.value)


def test_non_ascii_data_is_refused_but_comments_may_be_anything(tmp_path):
    f = tmp_path / "bytes.dat"
    f.write_bytes(DENSE.replace("0 1\n", "0 \xff1\n").encode("latin-1"))
    with pytest.raises(ncopt.ProblemError, match="line 7: expected column 1 of M, found a "
                                                 "non-ASCII byte 0xff at column 3"):
        ncopt.LCP.from_siconos(f)
    f.write_bytes(DENSE.encode() + b"\nCommentaire \xe9crit en Latin-1\n")
    assert ncopt.LCP.from_siconos(f).q.tolist() == [-1.0, -1.0]


def test_huge_sparse_header_is_refused_before_allocating(tmp_path):
    # n = 20,000 in a 40 KB file: one 1 x 1 block, then q.  M would be 3.2 GB dense.
    n = 20_000
    text = (f"{n}\n1\n{n}\n{n}\n1\n1\n1\n{n}\n{n}\n2\n1\n0 1\n0\n0\n1.0\n"
            + " ".join(["-1"] * n) + "\n")
    f = tmp_path / "huge.dat"
    f.write_text(text)
    with pytest.raises(ncopt.ProblemError, match="line 1: .* n = 20000 pairs, more than "
                                                 "max_n = 4096"):
        ncopt.LCP.from_siconos(f)
    with pytest.raises(ncopt.OptionError, match="max_n must be at least 1"):
        read_lcp(f, max_n=0)


def test_small_sparse_file_with_large_declared_blocks_is_refused(tmp_path):
    # one block row of 8 rows, one 8 x 8 block: 64 entries and q, in a 60-byte file
    f = tmp_path / "short.dat"
    f.write_text("8\n1\n8\n8\n1\n1\n1\n8\n8\n2\n1\n0 1\n0\n0\n1\n1\n" + "-1 " * 8 + "\n")
    with pytest.raises(ncopt.ProblemError, match="the 64 entries of the blocks and q would "
                                                 "need 72 numbers"):
        ncopt.LCP.from_siconos(f)


@pytest.mark.parametrize("edit, fragment", [
    (lambda t: _lines(t, 1, "3"), "line 1: the dimension must be 2"),
    (lambda t: _lines(t, 12, "0.01 -0.5"), "line 12: friction coefficients must be "
                                           "non-negative"),
    (lambda t: _lines(t, 12, "0.01"), "line 12: expected mu, one friction coefficient per "
                                      "contact: 2 numbers, found 1"),
    (lambda t: _lines(t, 3, "1"), "line 3: only dense storage"),
])
def test_malformed_fc2d_file_is_refused(tmp_path, edit, fragment):
    f = tmp_path / "FC2D_bad.dat"
    f.write_text(edit((SICONOS / "FC2D_SliderCrankLagrangian00000.dat").read_text()))
    with pytest.raises(ncopt.ProblemError, match=fragment):
        read_fc2d(f)


@pytest.mark.slow
def test_siconos_mmc_k26_count():
    # 2^26 bases: about 20 s with the principal-pivot tree.
    lcp = ncopt.LCP.from_siconos(SICONOS / "lcp_mmc.dat")
    sols = ncopt.solve(lcp)
    assert (lcp.k, sols.count, sols.degenerate, sols.complete) == (26, 1, False, True)
    assert_solution(lcp, sols[0].z)


def test_siconos_tobenna_is_read():
    lcp = ncopt.LCP.from_siconos(SICONOS / "lcp_tobenna.dat")
    assert lcp.k == 40 and np.isfinite(lcp.M).all()
