"""The crash isolation of conftest.py (@pytest.mark.isolated): a test whose process dies by a
signal fails with the signal's name, and the tests after it still run and report."""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from fmu_helpers import REPO_ROOT

CRASHING = '''
import ctypes
import pytest

@pytest.mark.isolated
def test_segfaults():
    ctypes.string_at(0)          # reads address 0: SIGSEGV

@pytest.mark.isolated
def test_fails_plainly():
    assert 1 == 2, "an ordinary failure comes back with its message"

@pytest.mark.isolated
def test_skips():
    pytest.skip("a skip comes back as a skip")

@pytest.mark.isolated
def test_passes(tmp_path):
    assert tmp_path.is_dir()

def test_after_the_crash_still_runs():
    assert True
'''


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_crashing_test_fails_alone_and_the_run_goes_on(tmp_path):
    (tmp_path / "test_crash.py").write_text(CRASHING)
    (tmp_path / "conftest.py").write_text(
        (REPO_ROOT / "fmu_test" / "conftest.py").read_text())
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "-o", "addopts=", "-rA", str(tmp_path)],
                          capture_output=True, text=True, timeout=300,
                          # conftest.py takes its helpers from fmu_helpers.py beside it
                          env=dict(os.environ, PYTHONPATH=str(REPO_ROOT / "fmu_test")),
                          cwd=tmp_path)
    out = done.stdout + done.stderr
    assert "2 failed, 2 passed, 1 skipped" in out, out
    assert "signal 11 (SIGSEGV)" in out, out
    assert "an ordinary failure comes back with its message" in out, out
