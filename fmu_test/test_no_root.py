"""A user without root or sudo: `make run` needs no system package, `make test` runs what it
can and says in one line what it skipped (docs/development.md, README "Without root").

scripts/install_deps.sh's decision, with stand-ins for dpkg-query, apt-get and id on PATH
(and no sudo anywhere on it): as root it installs what is missing (CI), as anyone else it
names what is missing and how to install it and exits 0, T4WS_NO_INSTALL=1 never installs.
The Makefile's `run` does not call it; `deps` run as a real non-root user (nobody) goes on.
The summary line of fmu_test/skipped_tools.py names the tool, the tests and the install.
"""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from fmu_helpers import REPO_ROOT

SCRIPT = REPO_ROOT / "scripts" / "install_deps.sh"
PACKAGES = ("gcc-mingw-w64-x86-64", "wine64", "valgrind")


def _fake_system(tmp_path: Path, uid: int, installed=()):
    """A bin/ with dpkg-query (a package is installed when state/<name> exists), apt-get
    (logs its arguments, `install` creates the state files) and id (prints ``uid``)."""
    bin_dir, state = tmp_path / "bin", tmp_path / "state"
    bin_dir.mkdir()
    state.mkdir()
    for p in installed:
        (state / p).touch()
    log = tmp_path / "apt.log"
    scripts = {
        "dpkg-query": f'[ -e "{state}/${{@: -1}}" ] && echo "install ok installed" || exit 1',
        "apt-get": (f'echo "$@" >> "{log}"; if [ "$1" = install ]; then '
                    f'for a in "$@"; do case "$a" in -*|install) ;; *) touch "{state}/$a";; '
                    'esac; done; fi'),
        "id": f"echo {uid}",
    }
    for name, body in scripts.items():
        (bin_dir / name).write_text(f"#!/bin/bash\n{body}\n")
        (bin_dir / name).chmod(0o755)
    # bash, env, grep and the like, but no sudo: only what the script needs, from /usr/bin, /bin
    tools = tmp_path / "tools"
    tools.mkdir()
    for t in ("bash", "env", "grep", "cat", "touch", "rm", "dirname", "make", "sh"):
        found = shutil.which(t)
        if found:
            (tools / t).symlink_to(found)
    env = {"PATH": f"{bin_dir}:{tools}", "HOME": str(tmp_path)}
    assert shutil.which("sudo", path=env["PATH"]) is None
    return env, log


def _run(env, *args, extra=None):
    return subprocess.run(["bash", str(SCRIPT), *args], env={**env, **(extra or {})},
                          capture_output=True, text=True, timeout=60)


def test_as_a_user_it_installs_nothing_names_what_is_missing_and_goes_on(tmp_path):
    env, log = _fake_system(tmp_path, uid=1000, installed=("valgrind",))
    done = _run(env)
    assert done.returncode == 0, done.stderr
    assert not log.exists()
    assert "not root, not installing gcc-mingw-w64-x86-64 wine64" in done.stderr
    assert "as root: scripts/install_deps.sh" in done.stderr
    assert "sudo: command not found" not in done.stderr


def test_as_root_it_installs_what_is_missing(tmp_path):
    env, log = _fake_system(tmp_path, uid=0, installed=("wine64",))
    done = _run(env)
    assert done.returncode == 0, done.stderr
    calls = log.read_text().splitlines()
    assert calls[0] == "update -qq"
    assert calls[1].startswith("install -y") and calls[1].endswith("gcc-mingw-w64-x86-64 valgrind")
    assert _run(env).stdout == "" and len(log.read_text().splitlines()) == 2   # idempotent


def test_no_install_never_installs_even_as_root(tmp_path):
    env, log = _fake_system(tmp_path, uid=0)
    done = _run(env, extra={"T4WS_NO_INSTALL": "1"})
    assert done.returncode == 0 and not log.exists()
    assert "T4WS_NO_INSTALL is set, not installing " + " ".join(PACKAGES) in done.stderr


def test_check_lists_the_missing_and_fails(tmp_path):
    env, log = _fake_system(tmp_path, uid=1000, installed=("wine64",))
    done = _run(env, "--check")
    assert done.returncode == 1 and done.stdout.strip() == "missing: gcc-mingw-w64-x86-64 valgrind"
    (tmp_path / "all").mkdir()
    env, _ = _fake_system(tmp_path / "all", uid=1000, installed=PACKAGES)
    assert _run(env, "--check").returncode == 0


def _make_dry(target):
    return subprocess.run(["make", "-n", target], cwd=REPO_ROOT, capture_output=True,
                          text=True, timeout=120).stdout


def test_make_run_needs_no_system_package():
    dry = _make_dry("run")
    assert "t4ws turn" in dry
    for word in ("install_deps", "apt-get", "sudo"):
        assert word not in dry, word


def test_make_test_installs_as_ci_does_and_reports_its_skips():
    dry = _make_dry("test")
    assert "scripts/install_deps.sh" in dry
    assert "-p skipped_tools" in dry and "skipped-tools.txt" in dry


@pytest.mark.skipif(os.geteuid() != 0 or shutil.which("setpriv") is None,
                    reason="needs root to run a step as the user nobody (setpriv)")
def test_make_deps_as_the_user_nobody_without_sudo_goes_on():
    import tempfile
    tmp_path = Path(tempfile.mkdtemp(prefix="t4ws_nobody_"))   # pytest's tmp is root's alone
    env, log = _fake_system(tmp_path, uid=65534)
    for p in (tmp_path, *tmp_path.rglob("*")):
        p.chmod(0o777 if p.is_dir() else 0o755)
    done = subprocess.run([shutil.which("setpriv"), "--reuid=65534", "--regid=65534", "--clear-groups",
                           shutil.which("make"), "-s", "deps"], cwd=REPO_ROOT,
                          env=env,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "not root, not installing" in done.stderr
    assert not log.exists()
    shutil.rmtree(tmp_path)


def test_the_skip_line_names_the_tool_the_tests_and_the_install():
    import skipped_tools
    skips = [("fmu_test/test_win64.py", "Wine cannot run the win64 driver: no Wine (apt-get "
              "install wine64; scripts/install_deps.sh does it)")] * 3
    skips += [("fmu_test/test_cross_check.py", "Wine cannot run the win64 driver, so no win64 "
               "references: no Wine")]
    skips += [("fmu_test/test_x.py", "has no operating_points")]
    line = skipped_tools.summary_line(skips, valgrind_missing=True)
    assert "\n" not in line
    assert line.startswith("make test skipped 4 tests for want of Wine "
                           "(test_cross_check.py, test_win64.py")
    assert "no valgrind, which only `make valgrind` needs" in line
    assert "sudo apt-get install wine64 valgrind" in line
    assert skipped_tools.summary_line(skips[-1:], valgrind_missing=False) == ""
    mingw = [("fmu_test/test_win64.py", "no mingw-w64 cross compiler (x86_64-w64-mingw32-gcc), "
              "so the FMUs carry no win64 binary")]
    assert "for want of mingw-w64" in skipped_tools.summary_line(mingw, False)


def test_the_plugin_writes_the_line_from_a_real_pytest_run(tmp_path):
    """`make test`'s way: pytest -p skipped_tools with T4WS_SKIP_REPORT, on tests that skip
    as test_win64.py does without Wine."""
    import sys
    (tmp_path / "test_fake_win64.py").write_text(
        "import pytest\n"
        "@pytest.fixture\n"
        "def wine():\n"
        "    pytest.skip('Wine cannot run the win64 driver: no Wine (apt-get install wine64)')\n"
        "def test_a(wine): pass\n"
        "def test_b(wine): pass\n"
        "def test_c(): pass\n")
    report = tmp_path / "skipped-tools.txt"
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "skipped_tools",
                           "-p", "no:cacheprovider", "--rootdir", str(tmp_path),
                           "-c", "/dev/null", str(tmp_path / "test_fake_win64.py")],
                          env={**os.environ, "T4WS_SKIP_REPORT": str(report),
                               "PYTHONPATH": str(REPO_ROOT / "fmu_test")},
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    (line,) = report.read_text().splitlines()
    assert line.startswith("make test skipped 2 tests for want of Wine (test_fake_win64.py")
    assert "sudo apt-get install wine64" in line
