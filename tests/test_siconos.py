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
from ncopt.siconos import read_fc2d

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


def test_bad_files_are_reported(tmp_path):
    with pytest.raises(ncopt.ProblemError, match="is not a file"):
        ncopt.LCP.from_siconos(tmp_path / "missing.dat")
    bad = tmp_path / "bad.dat"
    bad.write_text("2\n0\n2\n2\n2 2\n1 0\n0 x\n1 1\n")
    with pytest.raises(ncopt.ProblemError, match="expected a number for matrix"):
        ncopt.LCP.from_siconos(bad)
    short = tmp_path / "short.dat"
    short.write_text("2\n0\n2\n2\n2 2\n1 0\n0 1\n1\n")
    with pytest.raises(ncopt.ProblemError, match="file ends before q"):
        ncopt.LCP.from_siconos(short)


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
