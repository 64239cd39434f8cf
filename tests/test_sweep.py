"""Parameter sweeps: batched values equal the per-point API; checkpoints; executors."""

from __future__ import annotations

import concurrent.futures
import importlib
import json
import math
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.studies.sweeps import sweep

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
    with pytest.raises(ncopt.OptionError, match="grid names unknown parameter 'nu'"):
        sweep(scene, grid={"nu": [1.0]})
    with pytest.raises(ncopt.OptionError, match="what must be one of"):
        sweep(scene, grid={"mu1": [1.0]}, what="optimise")
    with pytest.raises(ncopt.OptionError, match="also in grid"):
        sweep(scene, grid={"mu1": [1.0]}, fixed={"mu1": 2.0})
    with pytest.raises(ncopt.OptionError, match=r"grid\['mu1'\] has a NaN"):
        sweep(scene, grid={"mu1": [np.nan]})
    with pytest.raises(ncopt.SceneError, match="must be non-negative"):
        sweep(scene, grid={"mu2": [1.0]}, fixed={"mu1": -1.0})
    with pytest.raises(ncopt.SceneError, match="scene must be an ncopt.Scene or a scene file"):
        sweep(3, grid={"mu1": [1.0]})  # was a ProblemError: bad data, it said


def test_checkpoint_resume_gives_the_identical_dataset(tmp_path, monkeypatch):
    scene = ncopt.load_scene(KLEIN, contacts=("unilateral", "unilateral"))
    grid = {"mu1": np.linspace(0, 3, 20), "mu2": np.linspace(0, 3, 15)}
    full = sweep(scene, grid=grid, what="solve", chunk_size=40)
    ckpt = tmp_path / "ckpt"
    sw = importlib.import_module("ncopt.studies.sweeps._chunk")  # where sweep() finds it
    real = sw.run_chunk
    calls = {"n": 0}

    def dying(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] > 3:
            raise KeyboardInterrupt  # killed after three chunks
        return real(*args, **kwargs)

    monkeypatch.setattr(sw, "run_chunk", dying)
    with pytest.raises(KeyboardInterrupt):
        sweep(scene, grid=grid, what="solve", chunk_size=40, checkpoint=ckpt)
    assert len(list(ckpt.glob("chunk-*.npz"))) == 3
    counted = {"n": 0}

    def counting(*args, **kwargs):
        counted["n"] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(sw, "run_chunk", counting)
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


def test_checkpoint_without_hard_links_is_still_owned_by_one_sweep(tmp_path, monkeypatch):
    """The manifest is created by a hard link of a complete file; on a file system
    without hard links (os.link fails) by O_EXCL: it is written whole, a second sweep
    into the same directory is refused, and the same sweep resumes."""
    import os

    def no_links(src, dst, *args, **kwargs):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "link", no_links)
    scene = ncopt.load_scene(KLEIN)
    ckpt = tmp_path / "c"
    first = sweep(scene, grid={"mu1": [0.1, 0.2]}, what="solve", checkpoint=ckpt)
    assert json.loads((ckpt / "manifest.json").read_text())["chunks"] == 1
    assert not [p for p in ckpt.iterdir() if p.name.startswith(".")]  # no temporary left
    with pytest.raises(ncopt.OptionError, match="belongs to a different sweep"):
        sweep(scene, grid={"mu1": [0.1, 0.3]}, what="solve", checkpoint=ckpt)
    assert sweep(scene, grid={"mu1": [0.1, 0.2]}, what="solve", checkpoint=ckpt).identical(first)


@pytest.mark.slow
def test_sweep_killed_with_sigkill_resumes_identically(tmp_path):
    # A real kill -9 in the middle of a sweep, then a resume in a new process.
    ckpt = tmp_path / "ckpt"
    script = f"""
import numpy as np, ncopt, sys
from ncopt import sweep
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
            pytest.raises(ncopt.OptionError, match="scene loaded from a file"):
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


@pytest.mark.parametrize("what", ["certify", "classify"])
def test_exact_boundary_points_are_decided_exactly(what):
    """mu1 + mu2 = 2 cot(phi) = 1 (tan phi = 2) passes through three grid points, where
    a22* = (2 - tan(phi) (mu1 + mu2)) / D is 0 up to the rounding of phi: the float
    sign of a22* there is noise, so those three points (and only they) are decided by
    the exact per-point path, and counted."""
    scene = ncopt.load_scene(KLEIN)
    phi = float(np.arctan(2.0))  # 2 cot(phi) = 1
    ds = sweep(scene, grid={"mu1": [0.25, 0.5, 0.75], "mu2": [0.25, 0.5, 0.75]},
               fixed={"phi": phi}, what=what)
    for i, m1 in enumerate([0.25, 0.5, 0.75]):
        for j, m2 in enumerate([0.25, 0.5, 0.75]):
            prob = scene.problem(mu1=m1, mu2=m2, phi=phi)
            if what == "certify":
                assert ds.is_p.values[i, j] == float(ncopt.certify(prob).is_p)
            else:
                s = ncopt.classify(prob)
                assert (ds.kind.values[i, j], ds.case.values[i, j]) == (s.kind, s.case or "")
    assert ds.attrs["exact_points"] == 3


# -- checkpoints you can trust ------------------------------------------------------------
UU = {"contacts": ("unilateral", "unilateral")}
GRID_A = {"mu1": np.linspace(0.0, 0.6, 4), "mu2": np.linspace(0.0, 0.6, 4)}
GRID_B = {"mu1": np.linspace(2.4, 3.0, 4), "mu2": np.linspace(2.4, 3.0, 4)}


def _ckpt_sweep(grid, ckpt, **kw):
    return sweep(ncopt.load_scene(KLEIN, **UU), grid=grid, what="certify", chunk_size=4,
                 checkpoint=ckpt, progress=False, **kw)


def _count_chunks(monkeypatch):
    sw = importlib.import_module("ncopt.studies.sweeps._chunk")
    real, calls = sw.run_chunk, {"n": 0}

    def counting(*args, **kwargs):
        calls["n"] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(sw, "run_chunk", counting)
    return calls


@pytest.fixture(scope="module")
def fresh_b():
    ds = _ckpt_sweep(GRID_B, None)
    # the two sweeps' chunks differ, so a foreign chunk that were used would show
    assert not np.array_equal(ds["is_p"].values, _ckpt_sweep(GRID_A, None)["is_p"].values)
    return ds


def test_chunk_copied_from_another_sweep_is_recomputed(tmp_path, monkeypatch, fresh_b):
    _ckpt_sweep(GRID_A, tmp_path / "a")
    _ckpt_sweep(GRID_B, tmp_path / "b")
    for i in range(4):  # every chunk of b replaced by a's
        (tmp_path / "b" / f"chunk-{i:06d}.npz").write_bytes(
            (tmp_path / "a" / f"chunk-{i:06d}.npz").read_bytes())
    calls = _count_chunks(monkeypatch)
    with pytest.warns(RuntimeWarning, match="is not used: it belongs to "
                                            "another sweep; recomputing it"):
        ds = _ckpt_sweep(GRID_B, tmp_path / "b")
    assert calls["n"] == 4 and ds.identical(fresh_b)
    calls["n"] = 0
    assert _ckpt_sweep(GRID_B, tmp_path / "b").identical(fresh_b) and calls["n"] == 0


def test_chunk_moved_to_another_position_is_recomputed(tmp_path, fresh_b):
    _ckpt_sweep(GRID_B, tmp_path)
    (tmp_path / "chunk-000003.npz").write_bytes((tmp_path / "chunk-000000.npz").read_bytes())
    with pytest.warns(RuntimeWarning, match="another position in this sweep"):
        assert _ckpt_sweep(GRID_B, tmp_path).identical(fresh_b)


def test_edited_chunk_is_recomputed(tmp_path, fresh_b):
    _ckpt_sweep(GRID_B, tmp_path)
    f = tmp_path / "chunk-000001.npz"
    with np.load(f) as data:
        arrays = {k: data[k] for k in data.files}
    arrays["is_p"] = 1 - arrays["is_p"]  # same key and hash field, other content
    np.savez(f, **arrays)
    with pytest.warns(RuntimeWarning, match="content does not match its hash"):
        assert _ckpt_sweep(GRID_B, tmp_path).identical(fresh_b)


@pytest.mark.parametrize("damage", ["truncate", "flip", "empty", "garbage"])
def test_damaged_chunk_is_recomputed_never_raises(tmp_path, fresh_b, damage):
    _ckpt_sweep(GRID_B, tmp_path)
    rng = np.random.default_rng(7)
    for i in range(4):
        f = tmp_path / f"chunk-{i:06d}.npz"
        data = bytearray(f.read_bytes())
        if damage == "truncate":  # a different cut in every chunk
            data = data[:int(len(data) * (0.2 + 0.2 * i))]
        elif damage == "flip":
            for pos in rng.integers(0, len(data), 3):
                data[pos] ^= 0xFF
        elif damage == "empty":
            data = bytearray()
        else:
            data = bytearray(rng.integers(0, 256, 500, dtype=np.uint8).tobytes())
        f.write_bytes(bytes(data))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert _ckpt_sweep(GRID_B, tmp_path).identical(fresh_b)
    # a flipped byte may land where it does no harm (a zip timestamp); the rest are seen
    assert all("is not used" in str(w.message) for w in caught)  # nothing else, no leak
    assert damage == "flip" or len(caught) == 4


def test_deleted_manifest_then_another_sweep_does_not_reuse_chunks(tmp_path, monkeypatch,
                                                                     fresh_b):
    _ckpt_sweep(GRID_A, tmp_path)
    (tmp_path / "manifest.json").unlink()
    calls = _count_chunks(monkeypatch)
    with pytest.warns(RuntimeWarning, match="belongs to another sweep"):
        assert _ckpt_sweep(GRID_B, tmp_path).identical(fresh_b)
    assert calls["n"] == 4
    assert json.loads((tmp_path / "manifest.json").read_text())["description"].endswith(
        "mu1[4], mu2[4]")


def test_two_sweeps_racing_on_one_empty_directory_cannot_both_own_it(tmp_path):
    import threading

    spec_module = importlib.import_module("ncopt.studies.sweeps._spec")
    checkpoints = importlib.import_module("ncopt.studies.sweeps._checkpoint")
    scene = ncopt.load_scene(KLEIN)
    specs = [spec_module.resolve(scene, {"mu1": [0.1 * (j + 1)]}, None, "solve", None)[0]
             for j in range(8)]
    for attempt in range(5):
        d = tmp_path / f"race{attempt}"
        barrier = threading.Barrier(len(specs))
        owners, refused = [], []

        def claim(spec, d=d, barrier=barrier, owners=owners, refused=refused):
            barrier.wait()
            try:
                checkpoints.Checkpoint(d, spec)
                owners.append(spec)
            except ncopt.NcoptError as exc:
                refused.append(str(exc))

        threads = [threading.Thread(target=claim, args=(s,)) for s in specs]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert len(owners) == 1 and len(refused) == len(specs) - 1
        assert all("belongs to a different sweep" in r for r in refused)
        assert json.loads((d / "manifest.json").read_text())["key"] == owners[0].key()


@pytest.mark.slow
def test_two_processes_racing_on_one_directory(tmp_path):
    # Two different sweeps started at once on one empty directory: one owns it, the
    # other is refused; the owner's dataset is the fresh one.
    ckpt = tmp_path / "shared"
    script = f"""
import sys, numpy as np, ncopt
try:
    ds = ncopt.sweep({str(KLEIN)!r}, grid={{"mu1": np.linspace(0, float(sys.argv[1]), 30)}},
                     what="solve", chunk_size=3, checkpoint={str(ckpt)!r}, progress=False)
except ncopt.NcoptError as exc:
    print("refused:", exc); sys.exit(3)
print("owner", int(ds["count"].sum()))
"""
    procs = [subprocess.Popen([sys.executable, "-c", script, top], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for top in ("1.0", "2.0")]
    outs = [p.communicate(timeout=120) for p in procs]
    codes = sorted(p.returncode for p in procs)
    assert codes == [0, 3], outs
    assert sum("belongs to a different sweep" in o for o, _ in outs) == 1


def test_unreadable_manifest_and_file_path_are_refused(tmp_path):
    (tmp_path / "manifest.json").write_text('{"key": ')
    with pytest.raises(ncopt.NcoptError, match="manifest.json' is unreadable"):
        _ckpt_sweep(GRID_A, tmp_path)
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ncopt.NcoptError, match="exists and is not a directory"):
        _ckpt_sweep(GRID_A, f)


def test_checkpoint_key_covers_the_scene_file_and_every_resolved_value(tmp_path):
    src = tmp_path / "klein.py"
    src.write_text(KLEIN.read_text())
    ckpt = tmp_path / "c"
    sweep(src, grid={"mu1": [0.1, 0.2]}, what="solve", checkpoint=ckpt)
    with open(src, "a") as fh:  # the mechanics are unchanged, the source is not
        fh.write("\n# edited\n")
    with pytest.raises(ncopt.NcoptError, match="belongs to a different sweep"):
        sweep(src, grid={"mu1": [0.1, 0.2]}, what="solve", checkpoint=ckpt)
    src.write_text(KLEIN.read_text())
    sweep(src, grid={"mu1": [0.1, 0.2]}, what="solve", checkpoint=ckpt)  # the same again
    for change in ({"chunk_size": 1}, {"fixed": {"Y": -2.0}}, {"what": "certify"},
                   {"grid": {"mu1": [0.1, 0.2 + 1e-16 * 2]}}):
        kw = {"grid": {"mu1": [0.1, 0.2]}, "what": "solve", **change}
        with pytest.raises(ncopt.NcoptError, match="belongs to a different sweep"):
            sweep(src, checkpoint=ckpt, **kw)


def test_time_limit_stops_between_chunks_and_a_rerun_completes(tmp_path, fresh_b):
    part = _ckpt_sweep(GRID_B, tmp_path, time_limit=0)
    assert part.attrs["complete"] == 0 and not part["computed"].values.any()
    assert np.isnan(part["is_p"].values).all()
    full = _ckpt_sweep(GRID_B, tmp_path)
    assert full.identical(fresh_b) and full.attrs["complete"] == 1 and "computed" not in full
    cls = sweep(ncopt.load_scene(KLEIN), grid=GRID_B, what="classify", time_limit=0)
    assert (cls["kind"].values == "not_computed").all()


@pytest.mark.parametrize("kw, fragment", [
    ({"time_limit": "x"}, "time_limit must be a number of seconds"),
    ({"time_limit": -1}, "time_limit must be a finite number of seconds >= 0"),
    ({"time_limit": True}, "time_limit must be a number"),
    ({"time_limit": float("nan")}, "time_limit must be a finite number"),
    ({"grid": {"mu1": "abc"}}, r"grid\['mu1'\] must be numeric, got a string"),
    ({"grid": {"mu1": [[1.0, 2.0], [3.0, 4.0]]}}, r"grid\['mu1'\] must be a vector"),
    ({"grid": {"mu1": {"a": 1}}}, r"grid\['mu1'\] must be a number or a 1-D sequence"),
    ({"grid": {"mu1": []}}, r"grid\['mu1'\] must have at least one value"),
    ({"grid": {"mu1": np.zeros(40_000), "mu2": np.zeros(25_000)}},
     "a sweep of 1,000,000,000 points would need about .* more than half of this machine"),
    ({"chunk_size": 2.5}, "chunk_size must be an integer"),
    ({"chunk_size": 0}, "chunk_size must be at least 1"),
    ({"what": 3}, "what must be one of"),
    ({"progress": "yes"}, "progress must be True or False"),
    ({"fixed": [("Y", 1.0)]}, "fixed must be None or a mapping"),
    ({"fixed": {"Y": "abc"}}, "parameter 'Y' must be a real number"),
    ({"executor": "pool"}, "executor must be None or a concurrent.futures.Executor"),
    ({"checkpoint": 3}, "checkpoint must be None or a directory path"),
])
def test_bad_options_are_named_errors(kw, fragment):
    kw = {"grid": {"mu1": [0.1]}, **kw}
    with pytest.raises(ncopt.NcoptError, match=fragment):
        sweep(ncopt.load_scene(KLEIN), **kw)


def test_time_limit_with_an_executor_keeps_what_finished():
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        part = sweep(KLEIN, grid=GRID_B, what="certify", chunk_size=4, executor=pool,
                     time_limit=0, progress=False)
    done = part["computed"].values if "computed" in part else np.ones((4, 4), bool)
    assert part.attrs["complete"] == int(done.all())
    assert part.attrs["chunks_done"] == int(done.sum()) // 4
    ref = sweep(KLEIN, grid=GRID_B, what="certify", chunk_size=4, progress=False)
    np.testing.assert_array_equal(part["is_p"].values[done], ref["is_p"].values[done])
    assert np.isnan(part["is_p"].values[~done]).all()


def test_a_refused_checkpoint_says_what_differs(tmp_path):
    """Issue 17: the message named both sweeps alike ("scene painleve_klein, what=solve,
    grid mu1[2]" twice) when only a fixed value differed; it says what differs."""
    scene = ncopt.load_scene(KLEIN)
    ckpt = tmp_path / "c"
    base = {"grid": {"mu1": [0.1, 0.2]}, "fixed": {"mu2": 0.3}, "what": "solve"}
    sweep(scene, checkpoint=ckpt, **base)
    cases = [
        ({"fixed": {"mu2": 0.4}}, "fixed value 'mu2': 0.3 in the checkpoint, 0.4 now"),
        ({"grid": {"mu1": [0.1, math.nextafter(0.2, 1.0)]}},
         "grid values of 'mu1': value 1 is 0.2 in the checkpoint, 0.20000000000000004 now"),
        ({"grid": {"mu1": [0.1, 0.2, 0.3]}},
         "grid values of 'mu1': 2 values from 0.1 to 0.2 in the checkpoint, 3 values from "
         "0.1 to 0.3 now"),
        ({"what": "certify", "chunk_size": 20_000},
         "what: 'solve' in the checkpoint, 'certify' now"),
        ({"chunk_size": 1}, "chunk size: 20000 in the checkpoint, 1 now"),
        ({"grid": {"phi": [0.5, 0.6]}, "fixed": {"mu2": 0.3}},
         "grid parameters: mu1 in the checkpoint, phi now"),
    ]
    for change, message in cases:
        with pytest.raises(ncopt.NcoptError) as info:
            sweep(scene, checkpoint=ckpt, **{**base, **change})
        text = str(info.value)
        assert "belongs to a different sweep" in text and message in text, text
    with pytest.raises(ncopt.NcoptError, match=r"options: \{\} in the checkpoint, "
                                               r"\{'slide': -1\} now"):
        sweep(ncopt.load_scene(KLEIN, slide=-1), checkpoint=ckpt, **base)
    from ncopt import __version__
    manifest = ckpt / "manifest.json"
    doc = json.loads(manifest.read_text())
    doc["spec"]["version"], doc["key"] = "0.0.1", "another"
    manifest.write_text(json.dumps(doc))
    with pytest.raises(ncopt.NcoptError,
                       match=f"ncopt version: '0.0.1' in the checkpoint, '{__version__}' now"):
        sweep(scene, checkpoint=ckpt, **base)


# -- the batched float paths (issue 20) ---------------------------------------------------
def test_classify_k2_batch_equals_the_scalar_rules_of_section_3():
    """The batched sign rules (one implementation, used by the sweep on the entries it
    has) give, point by point, the letter of the scalar ``case_k2`` (the rules of
    section 3 written as branches) and its kind; the doubtful points are those with a
    sign within the margin -- a11, a22, det against ``|a11 a22| + |a12 a21|``, or the
    off-diagonal entry the letter reads (a12, or a21 when a22 < 0 < a11, Remark 1).
    Checked for every sign pattern, zero and tiny entries and exactly singular
    matrices, in both input forms ((n, 2, 2) array and nested entries)."""
    from ncopt.analysis.sectors import case_k2
    from ncopt.analysis.singularities import CASES, classify_k2_batch

    rng = np.random.default_rng(7)
    M = rng.choice([-2.0, -1.0, -1e-12, 0.0, 1e-12, 0.5, 1.0, 3.0], size=(4000, 2, 2))
    M[:500] = rng.normal(size=(500, 2, 2))
    M[500:600, 1] = M[500:600, 0] * 2.0  # det exactly 0
    # entries far apart: an off-diagonal entry within the margin of the largest one
    # decides a letter only beside a huge one, diagonal entries outside it (a12 = 5e4,
    # a21 = 1e13, a11 = a22 = 1e7: det < 0, the letter a or b read from a doubtful a12)
    M[600:2600] = rng.choice([-1e13, -1e7, -5e4, -1.0, 1.0, 5e4, 1e7, 1e13], size=(2000, 2, 2))
    margin = 1e-8
    kind, case, doubtful = classify_k2_batch(M, margin=margin)
    nested = [[M[:, i, j].copy() for j in range(2)] for i in range(2)]
    for got, want in zip(classify_k2_batch(nested, margin=margin), (kind, case, doubtful),
                         strict=True):
        np.testing.assert_array_equal(got, want)
    assert set(np.unique(case)) == set("abcdefgh") | {""}
    off_only = 0  # points doubtful only through the off-diagonal entry a letter reads
    for m, kd, cs, dbt in zip(M, kind, case, doubtful, strict=True):
        (a, b), (c, d) = m
        det = a * d - b * c
        tol = margin * max(abs(m).max(), np.finfo(float).tiny)
        letter = case_k2(m) if det != 0 and a != 0 and d != 0 else None
        off = c if (a > 0) != (d > 0) and a > 0 else b
        reads_off = letter in ("a", "b", "c", "d", "g", "h")
        want_doubtful = (abs(a) <= tol or abs(d) <= tol
                         or abs(det) <= margin * (abs(a * d) + abs(b * c))
                         or (reads_off and abs(off) <= tol))
        assert dbt == want_doubtful, m
        off_only += dbt and reads_off and abs(off) <= tol and not (
            abs(a) <= tol or abs(d) <= tol or abs(det) <= margin * (abs(a * d) + abs(b * c)))
        if not dbt:
            assert cs == (letter or ""), m
            assert kd == (CASES[letter] if letter else "regular"), m
    assert off_only > 0


def test_affine_mapping_equals_each_points_own_mapping():
    """A sweep over friction and loads fills (2.3) in from its affine dependence
    (``_affine``); at every point it must equal the point's own mapping
    (``scene.problem(...).mapping()``) to rounding, and the solve sweep built on it
    must count what ``ncopt.solve`` counts (loads enter B only)."""
    from ncopt.studies.sweeps._affine import affine_mapping
    from ncopt.studies.sweeps._space import ContactSpace

    scene = ncopt.load_scene(KLEIN, contacts=("unilateral", "bilateral"))
    grid = {"mu1": np.linspace(0.1, 3, 4), "mu2": np.linspace(0.2, 2, 3),
            "Y": np.linspace(-1, 1, 3), "M": [-0.5, 0.3]}
    names = scene.parameter_set.names
    cs = ContactSpace(scene, tuple(grid))
    assert cs.single_base
    pts = list(np.ndindex(*(len(v) for v in grid.values())))
    P = np.array([[scene.parameter_set.defaults[n] if n not in grid else
                   grid[n][idx[list(grid).index(n)]] for n in names] for idx in pts]).T
    amap = affine_mapping(cs, scene.kinds, P, np.ones(len(pts), dtype=bool))
    assert amap is not None
    M, q, singular = amap.lcp(P, loads=True)  # two pairs: M by its entries
    assert not singular.any()
    for i in range(len(pts)):
        lcp = scene.problem(**{n: float(P[j, i]) for j, n in enumerate(names)}).lcp()
        Mi = [[M[0][0][i], M[0][1][i]], [M[1][0][i], M[1][1][i]]]
        np.testing.assert_allclose(Mi, lcp.M, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(q[i], lcp.q, rtol=1e-12, atol=1e-12)
    ds = sweep(scene, grid=grid, what="solve")
    np.testing.assert_array_equal(ds["count"].values, _per_point_counts(scene, ds))
    assert len(np.unique(ds["count"].values)) > 1


def test_affine_mapping_keeps_small_loads_of_a_wide_load_range_accurate():
    """Loads from -1e9 to 1e9: the filled-in q at Y = 1e-3 must be that point's own q to
    rounding of its own size, not to the 1e-7 (= 1e-16 * 1e9) that interpolating from
    the box's corner would leave (the reference is the load 0, inside the box)."""
    from ncopt.studies.sweeps._affine import affine_mapping
    from ncopt.studies.sweeps._space import ContactSpace

    scene = ncopt.load_scene(KLEIN)
    names = scene.parameter_set.names
    cs = ContactSpace(scene, ("mu1", "Y"))
    cols = [(0.3, -1e9), (0.3, 1e-3), (2.0, 1e9), (2.0, 1e-3)]
    P = np.array([[{"mu1": m, "Y": y}.get(n, scene.parameter_set.defaults[n]) for n in names]
                  for m, y in cols]).T
    amap = affine_mapping(cs, scene.kinds, P, np.ones(len(cols), dtype=bool))
    _, q, _ = amap.lcp(P, loads=True)
    for i, (m, y) in enumerate(cols):
        own = scene.problem(mu1=m, Y=y).lcp().q
        np.testing.assert_allclose(q[i], own, rtol=1e-9, atol=1e-12 * np.abs(own).max())
