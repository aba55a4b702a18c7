"""Fixtures: the built FMUs (built on demand with `make`), each FMU of the project in each FMI
version (`any_fmu`, `fmi_version`), a RigidWheelSoil instance, the reference data; the
`isolated` and `fmi` markers. The helpers the tests share are in fmu_helpers.py (test modules
import them from there, never from this file).

The FMUs come from build/ (``make`` builds them; t4ws.paths.ensure_built runs it when one is
missing). The reference data live in fmu_test/reference/ (each CSV with a .md beside it
saying where it came from); a missing file is a failure, never a skip.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from fmu_helpers import (ALL_FMUS, FMI_VERSIONS, FMU_BUILD_DIR, FMU_DIR_ENV, REFERENCE_DIR,
                         REPO_ROOT, built_fmu)
from t4ws import paths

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


# ---- each FMU in each FMI version: a test that takes `fmi_version` runs on FMI 2.0 and 3.0
# (ids fmi2, fmi3), or only on the versions its @pytest.mark.fmi(...) names; `fmu` is the
# any_fmu FMU in that version, `fmu_dir` it extracted once per session.

def pytest_generate_tests(metafunc):
    if "fmi_version" in metafunc.fixturenames:
        marker = metafunc.definition.get_closest_marker("fmi")
        versions = marker.args if marker else FMI_VERSIONS
        metafunc.parametrize("fmi_version", versions, ids=[f"fmi{v}" for v in versions],
                             scope="session")


@pytest.fixture(scope="session")
def fmu(any_fmu, fmi_version) -> Path:
    """The FMU of any_fmu in the FMI version fmi_version (build/ or build/fmi3/)."""
    return any_fmu if fmi_version == 2 else built_fmu(any_fmu.stem, 3)


@pytest.fixture(scope="session")
def fmu_dir(fmu, fmi_version, tmp_path_factory) -> Path:
    """fmu extracted once per session."""
    from fmpy import extract
    return Path(extract(str(fmu), str(tmp_path_factory.mktemp(f"{fmu.stem}_fmi{fmi_version}"))))


# ---- crash isolation: @pytest.mark.isolated runs the test body in a forked child process,
# so that a crash (segfault, abort) in an FMU call fails that one test with the signal's name
# instead of ending the whole pytest run and hiding every later result.

def pytest_configure(config):
    config.addinivalue_line("markers", "isolated: run the test body in a forked child process "
                                       "(a crash fails only this test)")
    config.addinivalue_line("markers", "fmi(*versions): the FMI versions a test that takes "
                                       "fmi_version runs on (default: 2 and 3)")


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
