"""The benchmark scripts still run (tiny sizes; the timings themselves are not tested)."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import ROOT

SCRIPTS = {
    "bench_enumerate.py": (["--k", "8", "--repeats", "1"], "time ratio ncopt / baseline"),
    "bench_certify.py": (["--k", "8", "--k-large", "10", "--repeats", "1"], "k = 10: certify"),
    "bench_sweep.py": (["--n", "40", "--repeats", "1"],
                       "agreement with the closed form elsewhere: 1600 of 1600"),
    "bench_games.py": (["--games", "1", "--m", "4", "--degenerate-m", "2", "3", "4"],
                       "on game LCPs, k = 20"),
    "bench_rigorous.py": (["--repeats", "1"], "geometric mean time ratio rigorous / float"),
    "time_limits.py": (["--limit", "0.3", "--only", "certify k=30"], "ncopt certify k=30"),
    "bench_cone_scenes.py": (["--quick"], "particle pushed sideways (slips)"),
}


@pytest.mark.slow
@pytest.mark.parametrize("script", sorted(SCRIPTS))
def test_benchmark_script_runs(script):
    args, expected = SCRIPTS[script]
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / script), *args],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert expected in r.stdout and "DIFFER" not in r.stdout
