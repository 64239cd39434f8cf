"""``--time-limit`` covers the whole command, loading the scene included (issue 17).

A scene file is the user's code and never polls a deadline: ``def scene(): while True:
pass`` ran forever under ``--time-limit 3``.  The command now ends within about a second
of its limit, with status 2 and one line saying the limit was reached while loading; and
what loading took is subtracted from what the computation gets.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest
from conftest import PROBLEMS

from ncopt._common.deadline import Deadline, Interrupted, interrupting
from ncopt.cli import main

KLEIN = str(PROBLEMS / "painleve_klein.py")
LIMIT = 2.0

COMMANDS = {
    "solve": [],
    "certify": [],
    "classify": [],
    "adversary": [],
    "analyze": [],
    "sweep": ["--grid", "mu1=0:1:3", "--out", "{tmp}/out.nc"],
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_a_scene_that_never_returns_is_stopped_by_the_time_limit(tmp_path, capsys, command):
    """In this process (pytest runs tests in the main thread, where the timer works)."""
    scene = tmp_path / "forever.py"
    scene.write_text("def scene():\n    while True:\n        pass\n")
    extra = [a.format(tmp=tmp_path) for a in COMMANDS[command]]
    t0 = time.perf_counter()
    assert main([command, str(scene), *extra, "--time-limit", "0.5"]) == 2
    wall = time.perf_counter() - t0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--time-limit 0.5 s reached while loading the scene" in err
    assert wall < 0.5 + 1.5


@pytest.mark.slow
def test_console_script_stops_a_scene_that_never_returns(tmp_path):
    scene = tmp_path / "forever.py"
    scene.write_text("def scene():\n    while True:\n        pass\n")
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "ncopt.cli", "solve", str(scene),
                        "--time-limit", str(LIMIT)], capture_output=True, text=True,
                       timeout=60)
    wall = time.perf_counter() - t0
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert "--time-limit 2 s reached while loading the scene" in r.stderr
    assert wall < LIMIT + 3.0  # start-up counts against the limit, too


def test_loading_time_is_taken_from_the_computation(tmp_path, capsys, monkeypatch):
    """A scene that sleeps 0.6 s while loading leaves the solver at most 0.4 s of a 1 s
    limit: the method receives what is left, not the whole limit."""
    scene = tmp_path / "slow.py"
    scene.write_text("import runpy\nimport time\n\n"
                     f"_KLEIN = runpy.run_path({KLEIN!r})\n\n"
                     "def scene():\n    time.sleep(0.6)\n    return _KLEIN['scene']()\n")
    seen = {}
    import ncopt.solvers as solvers

    real = solvers.solve

    def spy(obj, method="enumerate", **options):
        seen["time_limit"] = options.get("time_limit")
        return real(obj, method=method, **options)

    monkeypatch.setattr(solvers, "solve", spy)
    assert main(["solve", str(scene), "--time-limit", "1"]) == 0
    assert seen["time_limit"] is not None and 0.0 <= seen["time_limit"] <= 0.4


def test_interrupting_restores_the_previous_handler_and_stops_plain_loops():
    def mine(signum, frame):  # pragma: no cover - never fires
        raise AssertionError("the previous handler must not run")

    previous = signal.signal(signal.SIGALRM, mine)
    try:
        t0 = time.perf_counter()
        with pytest.raises(Interrupted), interrupting(Deadline(0.2)):
            while True:
                pass
        assert time.perf_counter() - t0 < 1.0
        assert signal.getsignal(signal.SIGALRM) is mine
        assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
        with interrupting(Deadline(None)) as bounded:  # no limit: nothing armed
            assert bounded is False
            assert signal.getsignal(signal.SIGALRM) is mine
    finally:
        signal.signal(signal.SIGALRM, previous)


def test_interrupting_outside_the_main_thread_runs_unbounded():
    import threading

    out = {}

    def run():
        with interrupting(Deadline(0.01)) as bounded:
            time.sleep(0.05)
            out["bounded"] = bounded

    t = threading.Thread(target=run)
    t.start()
    t.join()
    assert out == {"bounded": False}
