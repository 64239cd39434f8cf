"""A scene file that misbehaves ends ncopt with one line and status 2 (issue 17).

A scene module is trusted code (it runs when loaded), but its failures are the user's
to read: the file and the exception on one line, never a traceback, and a scene never
ends ncopt itself (``sys.exit`` inside it is an error of the scene).
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import PROBLEMS

import ncopt
from ncopt.cli import main

KLEIN = str(PROBLEMS / "painleve_klein.py")

#: Scene files that fail while loading, and what the one line must say.
BAD_SCENES = {
    "raises.py": ("def scene():\n    raise ValueError('no such rod')\n",
                  "ValueError: no such rod"),
    "recurses.py": ("def scene():\n    return scene()\n", "RecursionError"),
    "exits.py": ("import sys\n\ndef scene():\n    sys.exit(7)\n", "sys.exit(7)"),
    "exits_on_import.py": ("import sys\nsys.exit(7)\n", "sys.exit(7)"),
    "fails_on_import.py": ("1 / 0\n", "ZeroDivisionError"),
}


def _write(tmp_path, name):
    path = tmp_path / name
    path.write_text(BAD_SCENES[name][0])
    return str(path)


@pytest.mark.parametrize("name", sorted(BAD_SCENES))
def test_load_scene_names_the_file_and_the_exception(tmp_path, name):
    path = _write(tmp_path, name)
    with pytest.raises(ncopt.SceneError) as info:
        ncopt.load_scene(path)
    text = str(info.value)
    assert name in text and BAD_SCENES[name][1] in text


@pytest.mark.parametrize("name", sorted(BAD_SCENES))
@pytest.mark.parametrize("command", ["describe", "solve", "certify"])
def test_cli_bad_scene_is_one_line_with_status_2(tmp_path, capsys, name, command):
    path = _write(tmp_path, name)
    assert main([command, path]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and name in err and BAD_SCENES[name][1] in err
    assert err.startswith(f"ncopt {command}: error: ")


@pytest.mark.slow
def test_console_script_bad_scenes_print_no_traceback(tmp_path):
    """Through the console script (a real process): sys.exit(7) in the scene must not
    become ncopt's exit status, a RecursionError no traceback."""
    for name in ("exits.py", "recurses.py"):
        path = _write(tmp_path, name)
        r = subprocess.run([sys.executable, "-m", "ncopt.cli", "solve", path],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 2, (name, r.returncode, r.stderr)
        assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
        assert BAD_SCENES[name][1] in r.stderr


def test_a_directory_as_the_scene_says_so(tmp_path, capsys):
    with pytest.raises(ncopt.SceneError, match="is a directory, not a scene file"):
        ncopt.load_scene(tmp_path)
    for command in ("describe", "solve"):
        assert main([command, str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert "is a directory, not a scene file" in err and "does not exist" not in err
    with pytest.raises(ncopt.SceneError, match="does not exist"):
        ncopt.load_scene(tmp_path / "nope.py")


@pytest.mark.parametrize("argv", [
    ["solve", KLEIN, "--time-limit", "1", "--time-limit", "2"],
    ["solve", KLEIN, "--method", "lemke", "-m", "milp"],
    ["solve", KLEIN, "--json", "--json"],
    ["classify", KLEIN, "--max-k", "3", "--max-k", "4"],
    ["sweep", KLEIN, "--grid", "mu1=0:1:3", "--out", "a.nc", "--out", "b.nc"],
])
def test_an_option_given_twice_is_refused(capsys, argv):
    """Each single-valued option once (the repeatable ones, --set, --option, --grid,
    take each name once): the second value would silently win."""
    flag = argv[-2]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "given twice" in err
    long = {"-m": "--method"}.get(flag, flag)
    assert long in err
