"""Adding an FMU is what docs/development.md ("Adding an FMU") says: one command,
``scripts/new_fmu.py <Name>``, and the next build has everything.

In a copy of the repository (its git files, as they are in the working tree) a throwaway fourth
FMU is made from the template scripts/fmu_template/, configured and built (only its own
targets, linux64, -j2), and then: its FMI 2.0 and 3.0 FMUs hold their binaries and sources,
the registry lists it (so the Makefile's robustness loops and every per-FMU test take it),
both stress drivers run on it, docs/variables.md has its table, and the per-FMU checks of
test_conformance.py (both FMI versions), test_fmi_layer.py and test_hardening.py pass on it,
run in the copy (about a minute on 2 cores).
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fmu_helpers import REPO_ROOT, copy_repository, run_command

NAME = "FourthFmu"    # unique as a -k expression: no test name contains it

#: The per-FMU test files run on the new FMU in the copy, all but the one check that needs the
#: other FMUs built too (a state of another FMU refused).
PER_FMU_TESTS = ["test_conformance.py", "test_fmi_layer.py", "test_hardening.py"]


@pytest.fixture(scope="module")
def fourth(tmp_path_factory):
    """The copy with the new FMU added and built: (repo, build dir, env for its Python)."""
    repo = tmp_path_factory.mktemp("add_fmu") / "repo"
    copy_repository(repo)
    run_command([sys.executable, repo / "scripts" / "new_fmu.py", NAME], repo)
    build = repo / "build"
    cmake = shutil.which("cmake", path=str(Path(sys.executable).parent)) or "cmake"
    run_command([cmake, "-S", repo, "-B", build, f"-DPython3_EXECUTABLE={sys.executable}",
         "-DT4WS_WIN64=OFF"], repo)
    run_command([cmake, "--build", build, "-j", "2", "--target", f"{NAME}_fmu", f"{NAME}_fmi3_fmu",
         f"fmu_stress_{NAME}", f"fmu3_stress_{NAME}"], repo)
    # The copy's own Python package and tests; `make` there would make a venv: a clear failure
    # instead (nothing in the copy may need more than what was built above).
    shim = repo.parent / "no-make"
    shim.mkdir()
    (shim / "make").write_text("#!/bin/sh\necho 'no make in the test_add_fmu copy' >&2\nexit 1\n")
    (shim / "make").chmod(0o755)
    env = dict(os.environ, PYTHONPATH=str(repo / "src"),
               PATH=f"{shim}{os.pathsep}{os.environ.get('PATH', '')}")
    env.pop("T4WS_FMU_DIR", None)
    return repo, build, env


def test_new_fmu_writes_the_model_and_one_add_fmu_call(fourth):
    repo, _, _ = fourth
    model = repo / "sources" / "models" / NAME
    assert sorted(p.name for p in model.iterdir()) == sorted(
        [f"{NAME}_model.c", "modelDescription.xml", "test_inputs.toml"])
    cmake = (repo / "CMakeLists.txt").read_text(encoding="utf-8")
    assert len(re.findall(rf"^add_fmu\({NAME}$", cmake, re.M)) == 1
    diff = set(cmake.splitlines()) - set((REPO_ROOT / "CMakeLists.txt").read_text().splitlines())
    assert diff == {f"add_fmu({NAME}", f"  XML sources/models/{NAME}/modelDescription.xml",
                    f"  MODEL_SOURCE sources/models/{NAME}/{NAME}_model.c)"}, diff
    # its variable table is generated and current (test_readme.py's check)
    assert f"<!-- BEGIN VARS {NAME} -->" in (repo / "docs" / "variables.md").read_text()
    run_command([sys.executable, repo / "scripts" / "gen_readme_tables.py", "--check"], repo)


def test_the_registry_lists_it_for_the_makefile_and_the_tests(fourth):
    repo, build, env = fourth
    entries = json.loads((build / "fmus.json").read_text())["fmus"]
    assert [e["name"] for e in entries] == ["RigidWheelSoil", "Tractor4WS", "Implement", "Driver",
                                            NAME]
    e = entries[-1]
    assert Path(e["xml"]) == repo / "sources" / "models" / NAME / "modelDescription.xml"
    assert Path(e["model_dir"]) == repo / "sources" / "models" / NAME
    assert e["fmi_versions"] == ["2.0", "3.0"]
    # what the Makefile's fuzz, sanitize-test and valgrind loops run over
    names = run_command([sys.executable, "-m", "t4ws.devtools.registry", "names", build], repo, env)
    assert names.split() == [x["name"] for x in entries]


def test_both_fmus_carry_their_binary_and_sources(fourth):
    _, build, _ = fourth
    with zipfile.ZipFile(build / f"{NAME}.fmu") as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", f"binaries/linux64/{NAME}.so",
                f"sources/{NAME}_model.c", "sources/fmi2_layer.c",
                "documentation/LICENSE.txt"} <= names, names
        assert f'modelIdentifier="{NAME}"' in z.read("modelDescription.xml").decode()
    with zipfile.ZipFile(build / "fmi3" / f"{NAME}.fmu") as z:
        assert f"binaries/x86_64-linux/{NAME}.so" in z.namelist()
        assert 'fmiVersion="3.0"' in z.read("modelDescription.xml").decode()


@pytest.mark.parametrize("driver, lib", [(f"fmu_stress_{NAME}", f"lib/{NAME}.so"),
                                         (f"fmi3/fmu3_stress_{NAME}", f"fmi3/lib/{NAME}.so")])
def test_its_stress_drivers_fuzz_it_and_run_it_on_threads(fourth, driver, lib):
    _, build, _ = fourth
    out = run_command([build / driver, "fuzz", build / lib, 300, 1], build)
    assert re.search(r"300 cases, \d+ checked calls .* 0 failures", out), out
    out = run_command([build / driver, "threads", build / lib, 2, 50], build)
    assert re.search(r"0 differ", out), out


def test_the_per_fmu_tests_pass_on_it(fourth):
    repo, _, env = fourth
    out = run_command([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rs",
               *[f"fmu_test/{t}" for t in PER_FMU_TESTS],
               "-k", f"{NAME} and not another_fmu"], repo, env)
    summary = out.strip().splitlines()[-1]
    passed = int(re.search(r"(\d+) passed", summary).group(1))
    assert "failed" not in summary and "error" not in summary, out[-4000:]
    assert passed >= 50, f"only {passed} per-FMU checks ran on {NAME}: {summary}"


def test_a_table_the_new_fmu_lacks_is_named_not_a_key_error(fourth):
    """Without [driven] and [refused_combination] the two checks that need them fail saying
    which file lacks which table; without [typical_start] the drive values are used."""
    repo, _, env = fourth
    inputs = repo / "sources" / "models" / NAME / "test_inputs.toml"
    full = inputs.read_text(encoding="utf-8")
    inputs.write_text("[drive]\nu = 3.0\n", encoding="utf-8")
    try:
        done = subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
             "fmu_test/test_fmi_layer.py", "fmu_test/test_conformance.py",
             "-k", f"{NAME} and (null_logger or never_smuggles or source_fmu_compiles)"],
            cwd=repo, env=env, capture_output=True, text=True, timeout=600)
    finally:
        inputs.write_text(full, encoding="utf-8")
    out = done.stdout
    # null_logger needs [driven]; never_smuggles (FMI 2.0 and 3.0) [refused_combination];
    # source_fmu_compiles (FMI 2.0 and 3.0) falls back to the drive values
    assert "3 failed, 2 passed" in out.strip().splitlines()[-1], out[-4000:]
    assert "KeyError" not in out, out[-4000:]
    for table in ("driven", "refused_combination"):
        assert f"{NAME}: no [{table}] in {inputs}" in out, out[-4000:]
