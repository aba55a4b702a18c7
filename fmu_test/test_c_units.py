"""The C unit tests: every fmu_test/c/test_*.c is built by `make` into build/<name> and must
exit with status 0.

argv[1] is a table of fmu_test/reference/: test_<x> gets <x>_reference.csv if
there is one (test_tractor: tractor_reference.csv), every other test wheel_reference.csv.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from fmu_helpers import REPO_ROOT, REFERENCE_DIR
from t4ws import paths

C_TESTS = sorted(p.stem for p in (REPO_ROOT / "fmu_test" / "c").glob("test_*.c"))


def reference_for(name: str) -> Path:
    own = REFERENCE_DIR / f"{name[len('test_'):]}_reference.csv"
    return own if own.is_file() else REFERENCE_DIR / "wheel_reference.csv"


@pytest.fixture(scope="session")
def built_c_tests(rigid_wheel_fmu) -> Path:
    """The build dir, after `make` (which ensure_built ran for the FMU) built the C tests."""
    return paths.BUILD_DIR


@pytest.mark.parametrize("name", C_TESTS)
def test_c_unit_test_exits_with_status_0(built_c_tests, name):
    exe = built_c_tests / name
    assert exe.is_file(), f"{exe} was not built: is {name}.c in CMake's glob?"
    reference = reference_for(name)
    assert reference.is_file(), f"{reference} missing"
    args = [str(exe), str(reference)]
    done = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, (f"{name} exited with {done.returncode}\n"
                                  f"stdout:\n{done.stdout[-4000:]}\nstderr:\n{done.stderr[-4000:]}")
