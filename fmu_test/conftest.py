"""Fixtures: the built FMUs (built on demand with `make`), a RigidWheelSoil instance, the
reference data. The helpers the tests share are in fmu_helpers.py.

The FMUs come from build/ (``make`` builds them; t4ws.paths.ensure_built runs it when one is
missing). The reference data live in fmu_test/reference/ (each CSV with a .md beside it
saying where it came from); a missing file is a failure, never a skip.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from t4ws import paths
from t4ws.devtools import registry

REPO_ROOT = paths.REPO_ROOT


def script_module(name: str):
    """A build or tool script of scripts/ (not part of the t4ws package) as a module, loaded
    from its file and registered under its name, so that the scripts it imports by name
    (gen_fmi3 imports gen_vars) are found once loaded too."""
    import importlib.util
    import sys
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, REPO_ROOT / "scripts" / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]
REFERENCE_DIR = REPO_ROOT / "fmu_test" / "reference"

# fmpy.build runs `cmake`: make the venv's pinned one findable even without a system cmake.
_venv_bin = REPO_ROOT / ".venv" / "bin"
if _venv_bin.is_dir():
    os.environ["PATH"] = f"{_venv_bin}{os.pathsep}{os.environ.get('PATH', '')}"


@pytest.fixture(scope="session")
def build_dir() -> Path:
    return paths.BUILD_DIR


@pytest.fixture(scope="session")
def rigid_wheel_fmu() -> Path:
    """build/RigidWheelSoil.fmu, built if missing."""
    return paths.ensure_built("RigidWheelSoil")


@pytest.fixture(scope="session")
def implement_fmu() -> Path:
    """build/Implement.fmu, built if missing."""
    return paths.ensure_built("Implement")


@pytest.fixture(scope="session")
def tractor_fmu() -> Path:
    """build/Tractor4WS.fmu, built if missing."""
    return paths.ensure_built("Tractor4WS")


@pytest.fixture(scope="session")
def rigid_wheel_dir(rigid_wheel_fmu, tmp_path_factory) -> Path:
    """build/RigidWheelSoil.fmu extracted once per session."""
    from fmpy import extract
    return Path(extract(str(rigid_wheel_fmu), str(tmp_path_factory.mktemp("rigid_wheel"))))


@pytest.fixture
def wheel(rigid_wheel_fmu, rigid_wheel_dir):
    """A fresh RigidWheelSoil instance (fmu_slave.Slave), freed after the test."""
    from fmu_slave import Slave
    s = Slave(rigid_wheel_fmu, unzipdir=str(rigid_wheel_dir), instance_name="wheel")
    yield s
    s.free()


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    assert REFERENCE_DIR.is_dir(), f"reference data missing: {REFERENCE_DIR}"
    return REFERENCE_DIR


@pytest.fixture(scope="session")
def wheel_reference_csv(reference_dir) -> Path:
    path = reference_dir / "wheel_reference.csv"
    assert path.is_file(), f"{path} missing"
    return path


#: Where any_fmu takes the FMUs from instead of build/ (`make sanitize-test` points it at
#: build/sanitize, the ASan+UBSan build, and preloads the sanitizer runtimes into Python).
FMU_DIR_ENV = "T4WS_FMU_DIR"
FMU_BUILD_DIR = (Path(os.environ[FMU_DIR_ENV]).resolve() if os.environ.get(FMU_DIR_ENV)
                 else paths.BUILD_DIR)

#: The build directory whose registry (fmus.json, written by add_fmu() in CMakeLists.txt; read
#: by t4ws.devtools.registry) lists the FMUs: T4WS_FMU_DIR's if it has one, else build/.
REGISTRY_DIR = (FMU_BUILD_DIR if (FMU_BUILD_DIR / registry.REGISTRY).is_file()
                else paths.BUILD_DIR)

#: Every FMU of the project: the checks that hold for any FMU run on each of them.
ALL_FMUS = registry.names(REGISTRY_DIR)


class FmuInputs:
    """The values the tests drive one FMU with: test_inputs.toml in the FMU's model directory
    (sources/models/<FMU>/, the registry's model_dir). Inputs it does not name keep their
    start values. A table the FMU has no entry for: `drive` is {} (the start values),
    `typical_start` is `drive`, `operating_points` is [drive]; a check that needs `driven` or
    `refused_combination` fails naming the file and the table to add (`<table> = false` says
    the FMU has none: that check is skipped)."""

    def __init__(self, name: str):
        self.name = name
        self.path = registry.test_inputs_path(name, REGISTRY_DIR)
        self.table = registry.test_inputs(name, REGISTRY_DIR)

    @property
    def drive(self) -> dict:
        return dict(self.table.get("drive", {}))

    @property
    def typical_start(self) -> dict:
        return dict(self.table.get("typical_start", self.drive))

    @property
    def operating_points(self) -> list[dict]:
        return [dict(p) for p in self.table.get("operating_points", [self.drive])]

    def required(self, key: str, what: str):
        if key not in self.table:
            pytest.fail(f"{self.name}: no [{key}] in {self.path} ({what}); add it, or "
                        f"`{key} = false` if the FMU has none", pytrace=False)
        if self.table[key] is False:
            pytest.skip(f"{self.name} has no {key} ({self.path})")
        return self.table[key]

    @property
    def driven(self) -> tuple[str, float, str]:
        """(input, value, output): the output is positive after a step with input = value."""
        d = self.required("driven", "an input, a value, an output then positive")
        return d["input"], d["value"], d["output"]

    @property
    def refused_combination(self) -> tuple[dict, list[str]]:
        """(values, words): values each in range that validation refuses together, and words
        of the refusal's message."""
        d = self.required("refused_combination", "values in range that validation refuses "
                                                 "together, and words of its message")
        return dict(d["values"]), list(d["words"])


_FMU_INPUTS: dict[str, FmuInputs] = {}


def fmu_inputs(name: str) -> FmuInputs:
    """The test inputs of the FMU `name` (cached)."""
    if name not in _FMU_INPUTS:
        _FMU_INPUTS[name] = FmuInputs(name)
    return _FMU_INPUTS[name]


@pytest.fixture(scope="session", params=ALL_FMUS)
def any_fmu(request) -> Path:
    """build/<FMU>.fmu for each FMU of the project in turn, built if missing."""
    if os.environ.get(FMU_DIR_ENV):
        path = FMU_BUILD_DIR / f"{request.param}.fmu"
        assert path.is_file(), f"{path} missing ({FMU_DIR_ENV} is set)"
        return path
    return paths.ensure_built(request.param)


@pytest.fixture(scope="session")
def any_fmu_dir(any_fmu, tmp_path_factory) -> Path:
    """any_fmu extracted once per session."""
    from fmpy import extract
    return Path(extract(str(any_fmu), str(tmp_path_factory.mktemp(any_fmu.stem))))


# ---- crash isolation: @pytest.mark.isolated runs the test body in a forked child process,
# so that a crash (segfault, abort) in an FMU call fails that one test with the signal's name
# instead of ending the whole pytest run and hiding every later result.

def pytest_configure(config):
    config.addinivalue_line("markers", "isolated: run the test body in a forked child process "
                                       "(a crash fails only this test)")


@pytest.hookimpl(tryfirst=True)
def pytest_pyfunc_call(pyfuncitem):
    if pyfuncitem.get_closest_marker("isolated") is None or not hasattr(os, "fork"):
        return None
    import pickle
    import signal
    import traceback
    args = {name: pyfuncitem.funcargs[name] for name in pyfuncitem._fixtureinfo.argnames}
    rfd, wfd = os.pipe()
    pid = os.fork()
    if pid == 0:   # the child: run the body, report how it ended, never return into pytest
        os.close(rfd)
        try:
            pyfuncitem.obj(**args)
            result = ("passed", "")
        except pytest.skip.Exception as e:
            result = ("skipped", str(e))
        except BaseException:
            result = ("failed", traceback.format_exc())
        with os.fdopen(wfd, "wb") as w:
            pickle.dump(result, w)
        os._exit(0)
    os.close(wfd)
    with os.fdopen(rfd, "rb") as r:
        data = r.read()
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        pytest.fail(f"the test's process crashed with signal {sig} ({signal.Signals(sig).name})",
                    pytrace=False)
    if not data:
        pytest.fail(f"the test's process ended without a result (exit status {status})",
                    pytrace=False)
    outcome, text = pickle.loads(data)
    if outcome == "skipped":
        pytest.skip(text)
    if outcome == "failed":
        pytest.fail("in the isolated process:\n" + text, pytrace=False)
    return True
