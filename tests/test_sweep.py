"""Parameter sweeps: batched values equal the per-point API; checkpoints; executors."""

from __future__ import annotations

import concurrent.futures
import importlib
import json
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.sweep import sweep

KLEIN = PROBLEMS / "painleve_klein.py"
ROD = PROBLEMS / "painleve_rod.py"


def _per_point_counts(scene, ds, fixed=None):
    names = list(ds["count"].dims)
    out = np.empty(ds["count"].shape)
    for idx in np.ndindex(*out.shape):
        params = {n: float(ds[n].values[i]) for n, i in zip(names, idx, strict=True)}
        try:
            out[idx] = ncopt.solve(scene.problem(**params, **(fixed or {}))).count
        except ncopt.SceneError:
            out[idx] = np.nan
    return out


def test_solve_sweep_equals_per_point_solve():
    scene = ncopt.load_scene(KLEIN, contacts=("unilateral", "bilateral"))
    fixed = {"Y": 0.7, "M": -0.4, "phi": 0.9}
    ds = sweep(scene, grid={"mu1": np.linspace(0, 3, 13), "mu2": np.linspace(0, 3, 11)},
               fixed=fixed, what="solve")
    assert ds["count"].dims == ("mu1", "mu2") and ds["count"].shape == (13, 11)
    np.testing.assert_array_equal(ds["count"].values, _per_point_counts(scene, ds, fixed))
    assert len(np.unique(ds["count"].values)) > 1  # the grid crosses a paradox region


def test_rod_sweep_over_angle_and_friction():
    scene = ncopt.load_scene(ROD, leading=True)
    ds = sweep(scene, grid={"theta": np.linspace(0.1, 1.5, 9), "mu": np.linspace(0.5, 3, 7)},
               what="solve")
    np.testing.assert_array_equal(ds["count"].values, _per_point_counts(scene, ds))
    assert (ds["count"] == 0).any() and (ds["count"] == 1).any()


def test_invalid_points_are_marked_not_fatal():
    scene = ncopt.load_scene(KLEIN)
    ds = sweep(scene, grid={"phi": [0.5, np.pi / 2, 1.0]}, what="solve")
    assert np.isnan(ds["count"].values[1])  # phi = pi/2: redundant contacts
    assert np.isfinite(ds["count"].values[[0, 2]]).all()


def test_bad_arguments_are_named():
    scene = ncopt.load_scene(KLEIN)
    with pytest.raises(ncopt.SceneError, match="grid names unknown parameter 'nu'"):
        sweep(scene, grid={"nu": [1.0]})
    with pytest.raises(ncopt.ProblemError, match="what must be one of"):
        sweep(scene, grid={"mu1": [1.0]}, what="optimise")
    with pytest.raises(ncopt.ProblemError, match="also in grid"):
        sweep(scene, grid={"mu1": [1.0]}, fixed={"mu1": 2.0})
    with pytest.raises(ncopt.ProblemError, match=r"grid\['mu1'\] has a NaN"):
        sweep(scene, grid={"mu1": [np.nan]})
    with pytest.raises(ncopt.SceneError, match="must be non-negative"):
        sweep(scene, grid={"mu2": [1.0]}, fixed={"mu1": -1.0})


def test_checkpoint_resume_gives_the_identical_dataset(tmp_path, monkeypatch):
    scene = ncopt.load_scene(KLEIN, contacts=("unilateral", "unilateral"))
    grid = {"mu1": np.linspace(0, 3, 20), "mu2": np.linspace(0, 3, 15)}
    full = sweep(scene, grid=grid, what="solve", chunk_size=40)
    ckpt = tmp_path / "ckpt"
    sw = importlib.import_module("ncopt.sweep")  # the module (ncopt.sweep is the function)
    real = sw._run_chunk
    calls = {"n": 0}

    def dying(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] > 3:
            raise KeyboardInterrupt  # killed after three chunks
        return real(*args, **kwargs)

    monkeypatch.setattr(sw, "_run_chunk", dying)
    with pytest.raises(KeyboardInterrupt):
        sweep(scene, grid=grid, what="solve", chunk_size=40, checkpoint=ckpt)
    assert len(list(ckpt.glob("chunk-*.npz"))) == 3
    counted = {"n": 0}

    def counting(*args, **kwargs):
        counted["n"] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(sw, "_run_chunk", counting)
    resumed = sweep(scene, grid=grid, what="solve", chunk_size=40, checkpoint=ckpt)
    assert counted["n"] == -(-300 // 40) - 3  # only the missing chunks were computed
    assert resumed.identical(full)


def test_checkpoint_of_another_sweep_is_refused(tmp_path):
    scene = ncopt.load_scene(KLEIN)
    ckpt = tmp_path / "c"
    sweep(scene, grid={"mu1": [0.1, 0.2]}, what="solve", checkpoint=ckpt)
    with pytest.raises(ncopt.NcoptError, match="belongs to a different sweep"):
        sweep(scene, grid={"mu1": [0.1, 0.3]}, what="solve", checkpoint=ckpt)
    with pytest.raises(ncopt.NcoptError, match="belongs to a different sweep"):
        sweep(ncopt.load_scene(KLEIN, slide=-1), grid={"mu1": [0.1, 0.2]}, what="solve",
              checkpoint=ckpt)


@pytest.mark.slow
def test_sweep_killed_with_sigkill_resumes_identically(tmp_path):
    # A real kill -9 in the middle of a sweep, then a resume in a new process.
    ckpt = tmp_path / "ckpt"
    script = f"""
import numpy as np, ncopt, sys
from ncopt.sweep import sweep
ds = sweep(ncopt.load_scene({str(KLEIN)!r}, contacts=("unilateral", "unilateral")),
           grid={{"mu1": np.linspace(0, 3, 60), "mu2": np.linspace(0, 3, 50)}},
           what="solve", chunk_size=25, checkpoint={str(ckpt)!r}, progress=False)
ds.to_netcdf(sys.argv[1])
"""
    proc = subprocess.Popen([sys.executable, "-c", script, str(tmp_path / "killed.nc")])
    deadline = time.time() + 60
    while len(list(ckpt.glob("chunk-*.npz"))) < 5 and time.time() < deadline:
        time.sleep(0.05)
    proc.kill()
    proc.wait()
    done = len(list(ckpt.glob("chunk-*.npz")))
    assert 5 <= done < 120
    subprocess.run([sys.executable, "-c", script, str(tmp_path / "resumed.nc")], check=True)
    subprocess.run([sys.executable, "-c", script.replace(str(ckpt), str(tmp_path / "fresh")),
                    str(tmp_path / "fresh.nc")], check=True)
    import xarray as xr

    with xr.open_dataset(tmp_path / "resumed.nc") as a, xr.open_dataset(tmp_path / "fresh.nc") as b:
        assert a.identical(b)


def test_process_pool_executor_gives_the_same_dataset():
    scene = ncopt.load_scene(KLEIN, contacts=("bilateral", "unilateral"))
    grid = {"mu1": np.linspace(0, 2, 12), "mu2": np.linspace(0, 2, 10)}
    serial = sweep(scene, grid=grid, what="solve", chunk_size=30)
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        parallel = sweep(scene, grid=grid, what="solve", chunk_size=30, executor=pool)
    assert parallel.identical(serial)


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_dataset():
    distributed = pytest.importorskip("dask.distributed")
    scene = ncopt.load_scene(KLEIN, contacts=("unilateral", "unilateral"))
    grid = {"mu1": np.linspace(0, 2, 12), "mu2": np.linspace(0, 2, 10)}
    serial = sweep(scene, grid=grid, what="solve", chunk_size=30)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        on_dask = sweep(scene, grid=grid, what="solve", chunk_size=30,
                        executor=client.get_executor())
    assert on_dask.identical(serial)


def test_executor_needs_a_scene_from_a_file():
    import casadi as ca

    P = ncopt.Parameters({"c": 1.0})
    scene = ncopt.Scene.from_contact_space(name="s", parameters=P, G=ca.SX(1.0), H=0.0,
                                           c=P["c"], kinds=["unilateral"])
    with concurrent.futures.ThreadPoolExecutor(1) as pool, \
            pytest.raises(ncopt.ProblemError, match="scene loaded from a file"):
        sweep(scene, grid={"c": [1.0]}, what="solve", executor=pool)
    ds = sweep(scene, grid={"c": [-1.0, 1.0]}, what="solve")  # in-process works
    assert ds["count"].values.tolist() == [1.0, 1.0]
    assert json.loads(ds.attrs["fixed"]) == {}


@pytest.mark.parametrize("contacts", [("bilateral", "bilateral"), ("unilateral", "unilateral"),
                                      ("unilateral", "bilateral"), ("bilateral", "unilateral")])
def test_certify_and_classify_sweeps_equal_the_per_point_api(contacts):
    scene = ncopt.load_scene(KLEIN, contacts=contacts)
    # The grid contains mu = 0 (an eliminated contact for bilateral guides), exact
    # boundaries of (2.9) and (2.12)-(2.14) are crossed between grid points.
    grid = {"mu1": np.linspace(0, 4, 17), "mu2": np.linspace(0, 4, 13)}
    fixed = {"phi": 0.7, "k": 0.6}
    cert = sweep(scene, grid=grid, fixed=fixed, what="certify")
    cls = sweep(scene, grid=grid, fixed=fixed, what="classify")
    for i, m1 in enumerate(grid["mu1"]):
        for j, m2 in enumerate(grid["mu2"]):
            prob = scene.problem(mu1=m1, mu2=m2, **fixed)
            assert cert.is_p.values[i, j] == float(ncopt.certify(prob).is_p)
            s = ncopt.classify(prob)
            assert (cls.kind.values[i, j], cls.case.values[i, j]) == (s.kind, s.case or "")
    assert (cert.is_p == 1).any() and (cert.is_p == 0).any()


def test_classical_rod_classification_regions():
    # Section 3's example: outside mu1 + mu2 < 2 cot(phi) the wedges |mu2 - mu1| >
    # 2 cot(phi) are folds (case e) and the strip between them a cusp (case d).
    phi = 0.6
    alpha = 2 / np.tan(phi)
    mu = np.linspace(0.05, 6, 60)
    ds = sweep(ncopt.load_scene(KLEIN), grid={"mu1": mu, "mu2": mu}, fixed={"phi": phi},
               what="classify")
    m1, m2 = np.meshgrid(mu, mu, indexing="ij")
    far = (np.abs(m1 + m2 - alpha) > 1e-6) & (np.abs(np.abs(m1 - m2) - alpha) > 1e-6)
    expected = np.where(m1 + m2 < alpha, "",
                        np.where(np.abs(m2 - m1) > alpha, "e", "d"))
    assert (ds.case.values[far] == expected[far]).all()
    assert {"", "d", "e"} == set(np.unique(ds.case.values))


def test_exact_boundary_points_are_decided_exactly():
    # mu1 + mu2 = 2 cot(phi) exactly on the grid (in floating point): not P there.
    scene = ncopt.load_scene(KLEIN)
    phi = float(np.arctan(2.0))  # 2 cot(phi) = 1
    ds = sweep(scene, grid={"mu1": [0.25, 0.5, 0.75], "mu2": [0.25, 0.5, 0.75]},
               fixed={"phi": phi}, what="certify")
    for i, m1 in enumerate([0.25, 0.5, 0.75]):
        for j, m2 in enumerate([0.25, 0.5, 0.75]):
            expected = ncopt.certify(scene.problem(mu1=m1, mu2=m2, phi=phi)).is_p
            assert ds.is_p.values[i, j] == float(expected)
