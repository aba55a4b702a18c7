"""FMU states freed through another instance while their own instance runs on another thread
(docs/conformance.md): the list of an instance's states is guarded, so ThreadSanitizer finds
no race. fmu_test/c/race_free_state.c is built with -fsanitize=thread together with the FMI
2.0 layer, the core and RigidWheelSoil's model (the core is the same for every FMU and both
FMI versions) and run."""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest
from fmpy import read_model_description

from fmu_helpers import REPO_ROOT, built_fmu
from t4ws import paths

SRC = REPO_ROOT / "sources"


def fmi2_include() -> Path:
    for line in (paths.BUILD_DIR / "CMakeCache.txt").read_text().splitlines():
        if line.startswith("FMI2_INCLUDE_DIR:PATH="):
            return Path(line.split("=", 1)[1])
    raise AssertionError("FMI2_INCLUDE_DIR not in the CMake cache")


def test_states_freed_through_another_instance_on_another_thread_do_not_race(tmp_path):
    cc = shutil.which("gcc") or shutil.which("cc")
    if not cc:
        pytest.skip("no C compiler")
    fmu = built_fmu("RigidWheelSoil")   # also builds the generated variable table
    guid = read_model_description(str(fmu)).guid
    gen = paths.BUILD_DIR / "generated" / "RigidWheelSoil"
    exe = tmp_path / "race_free_state"
    sources = [REPO_ROOT / "fmu_test" / "c" / "race_free_state.c", SRC / "fmu" / "fmu_core.c",
               SRC / "fmi2" / "fmi2_layer.c",
               SRC / "models" / "RigidWheelSoil" / "RigidWheelSoil_model.c",
               *sorted((SRC / "physics").glob("*.c"))]
    build = subprocess.run(
        [cc, "-std=c99", "-O1", "-g", "-fsanitize=thread", "-D_POSIX_C_SOURCE=200809L",
         "-I", str(fmi2_include()), "-I", str(SRC / "fmu"), "-I", str(SRC / "physics"),
         "-I", str(SRC / "models" / "common"), "-I", str(SRC / "models" / "RigidWheelSoil"),
         "-I", str(gen), *map(str, sources), "-o", str(exe), "-lm", "-lpthread"],
        capture_output=True, text=True)
    if build.returncode != 0 and "sanitize" in build.stderr and "unrecognized" in build.stderr:
        pytest.skip("no ThreadSanitizer")
    assert build.returncode == 0, build.stderr[-3000:]
    env = dict(os.environ, TSAN_OPTIONS="halt_on_error=1 exitcode=66")
    run = subprocess.run([str(exe), guid], capture_output=True, text=True, timeout=300, env=env)
    assert "ThreadSanitizer" not in run.stderr, run.stderr[-4000:]
    assert run.returncode == 0, run.stderr[-2000:]
    assert "freed through B" in run.stdout
