"""The Python side is an installed package (pyproject.toml, editable in .venv): it imports from
any folder, its command lines exist, and no file of the repository edits sys.path."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from fmu_helpers import REPO_ROOT

COMMANDS = ("t4ws", "t4ws-turn", "t4ws-wheel", "t4ws-system", "t4ws-sweep", "t4ws-paper")


def test_simulate_turn_imports_from_any_folder(tmp_path):
    done = subprocess.run([sys.executable, "-c",
                           "from t4ws import simulate_turn, steady_state; import t4ws; "
                           "print(t4ws.__file__)"],
                          cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert Path(done.stdout.strip()).is_relative_to(REPO_ROOT / "src"), done.stdout


@pytest.mark.parametrize("command", COMMANDS)
def test_entry_points_are_installed_and_answer_help(command, tmp_path):
    exe = Path(sys.executable).parent / command
    assert exe.is_file(), f"{exe} missing: is the package installed (make)?"
    done = subprocess.run([str(exe), "--help"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert "usage" in done.stdout.lower()


def test_python_m_t4ws_lists_the_commands_and_refuses_an_unknown_one(tmp_path):
    ok = subprocess.run([sys.executable, "-m", "t4ws"], cwd=tmp_path, capture_output=True,
                        text=True)
    assert ok.returncode == 0 and all(c in ok.stdout for c in ("turn", "sweep", "paper"))
    bad = subprocess.run([sys.executable, "-m", "t4ws", "trun"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "unknown command 'trun'" in bad.stderr


def test_no_file_edits_sys_path():
    pattern = re.compile(r"sys\.path\s*(\.insert|\.append|\[|\+=|=)")
    offenders = []
    for path in REPO_ROOT.rglob("*.py"):
        rel = path.relative_to(REPO_ROOT)
        if rel.parts[0] in (".venv", "build", "out", ".git"):
            continue
        if rel == Path(__file__).relative_to(REPO_ROOT):
            continue
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if pattern.search(line):
                offenders.append(f"{rel}:{n}: {line.strip()}")
    assert not offenders, "sys.path edits:\n" + "\n".join(offenders)
    ini = (REPO_ROOT / "pytest.ini").read_text()
    assert "pythonpath" not in ini
