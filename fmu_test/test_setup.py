"""The Makefile's venv step: it checks the Python version and says how to pick another
interpreter, and a venv whose creation fails leaves nothing behind (run on fake interpreters,
so nothing is installed)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from fmu_helpers import REPO_ROOT


def _make_venv(tmp_path, python: Path):
    venv = tmp_path / "venv"
    done = subprocess.run(["make", "-C", str(REPO_ROOT), f"PYTHON={python}", f"VENV={venv}",
                           str(venv / ".stamp-requirements")],
                          capture_output=True, text=True, timeout=120)
    return venv, done, done.stdout + done.stderr


def _script(path: Path, text: str) -> Path:
    path.write_text("#!/bin/sh\n" + text)
    path.chmod(0o755)
    return path


def test_an_old_python_is_refused_with_the_fix(tmp_path):
    old = _script(tmp_path / "python3.10", """case "$2" in
  *version_info*) exit 1;;
  *python_version*) echo 3.10.12; exit 0;;
esac
exit 1
""")
    venv, done, out = _make_venv(tmp_path, old)
    assert done.returncode != 0
    assert "needs Python >= 3.11" in out and "is 3.10.12" in out
    assert "make PYTHON=" in out
    assert not venv.exists()


def test_a_failed_venv_creation_leaves_nothing_behind(tmp_path):
    # passes the version check, then makes half a venv and fails (as pip does on a bad wheel)
    fake = _script(tmp_path / "python3", f"""case "$1" in
  -c) exec {sys.executable} "$@";;
  -m) mkdir -p "$3/bin" && echo half > "$3/bin/junk"; exit 1;;
esac
exit 1
""")
    venv, done, out = _make_venv(tmp_path, fake)
    assert done.returncode != 0
    assert "nothing is left behind" in out
    assert not venv.exists(), list(venv.rglob("*"))


def test_a_half_made_venv_of_an_earlier_run_is_removed_first(tmp_path):
    fake = _script(tmp_path / "python3", f"""case "$1" in
  -c) exec {sys.executable} "$@";;
esac
exit 1
""")
    venv = tmp_path / "venv"
    (venv / "bin").mkdir(parents=True)
    (venv / "bin" / "python").write_text("")      # not executable: no usable venv
    _, done, out = _make_venv(tmp_path, fake)
    assert done.returncode != 0
    assert "removing the half-made" in out
    assert not venv.exists()
