"""The package and its command lines without POSIX: run in a Python where ``fcntl`` (which
Windows lacks) cannot be imported, ``import t4ws``, every library module and the command lines
that need no build work; only a build's lock would want fcntl, and it falls back."""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

LIBRARY = ["t4ws", "t4ws.paths", "t4ws.simulate", "t4ws.sweep", "t4ws.system", "t4ws.ssp",
           "t4ws.soils", "t4ws.master", "t4ws.container", "t4ws.choices", "t4ws.units",
           "t4ws.style", "t4ws.cli", "t4ws.cli.common", "t4ws.cli.turn", "t4ws.cli.sweep",
           "t4ws.cli.system", "t4ws.cli.wheel", "t4ws.cli.paper", "t4ws.cli.report"]


@pytest.fixture(scope="module")
def no_fcntl_env(tmp_path_factory):
    """An environment whose sitecustomize makes fcntl unimportable (as on Windows)."""
    site = tmp_path_factory.mktemp("no_fcntl_site")
    (site / "sitecustomize.py").write_text("import sys\nsys.modules['fcntl'] = None\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(site), *filter(None, [env.get("PYTHONPATH")])])
    return env


def run(env, *args, cwd=None):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env,
                          timeout=300, cwd=cwd)


def test_fcntl_is_really_unimportable_there(no_fcntl_env):
    done = run(no_fcntl_env, "-c", "import fcntl")
    assert done.returncode != 0 and "import of fcntl halted" in done.stderr


def test_import_t4ws_and_every_library_module_without_fcntl(no_fcntl_env):
    code = textwrap.dedent(f"""
        import importlib
        for name in {LIBRARY!r}:
            importlib.import_module(name)
        from t4ws import simulate_turn, steady_state, steady_turn
        print("imported")
    """)
    done = run(no_fcntl_env, "-c", code)
    assert done.returncode == 0 and "imported" in done.stdout, done.stderr


@pytest.mark.parametrize("command", ["turn", "sweep", "system", "wheel", "paper"])
def test_every_command_line_s_help_without_fcntl(no_fcntl_env, command):
    done = run(no_fcntl_env, "-m", "t4ws", command, "--help")
    assert done.returncode == 0 and "usage:" in done.stdout, done.stderr


def test_the_main_job_runs_without_fcntl(no_fcntl_env, tmp_path, tractor_fmu):
    done = run(no_fcntl_env, "-m", "t4ws", "turn", "--duration", "0.5", "--mode", "4WS",
               "--out", str(tmp_path), cwd=tmp_path)
    assert done.returncode in (0, 1), done.stderr
    assert (tmp_path / "tractor_turn.csv").is_file() and (tmp_path / "tractor_turn_paths.png").is_file()


def test_the_build_lock_falls_back_without_fcntl(no_fcntl_env, tmp_path):
    code = textwrap.dedent(f"""
        from pathlib import Path
        from t4ws import paths
        with paths._build_lock(Path({str(tmp_path / 'lock')!r})):
            print("locked")
    """)
    done = run(no_fcntl_env, "-c", code)
    assert done.returncode == 0 and "locked" in done.stdout, done.stderr
