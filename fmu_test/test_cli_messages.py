"""Messages that do not mislead: steady_state names the outputs a run did not record, a
command line that has to build the FMUs first says so and roughly how long, a closed stdout
(``| head``) ends quietly, --help shows the defaults, and every CSV the command lines write
follows one convention (t4ws.units)."""
from __future__ import annotations

import csv
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest


def cli(tmp_path: Path, command: str, *args: str, env=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "t4ws", command, *args], capture_output=True,
                          text=True, timeout=300, cwd=tmp_path, env=env)


def test_steady_state_names_the_outputs_that_were_not_recorded(tractor_fmu):
    from t4ws import simulate_turn, steady_state
    r = simulate_turn(-250.0, 1.0, duration=0.5, fmu_path=tractor_fmu, outputs=["speed", "heading"])
    ss = steady_state(r)
    assert not ss["reached"]
    assert ss["reason"].startswith("outputs not recorded: sideSlipAngle, yawRate"), ss["reason"]
    assert "non-finite" not in ss["reason"]
    full = steady_state(simulate_turn(-250.0, 1.0, duration=0.5, fmu_path=tractor_fmu,
                                      outputs=["speed", "sideSlipAngle", "yawRate"]))
    assert "not recorded" not in full["reason"]


def test_a_command_line_that_builds_first_says_so_and_how_long(tmp_path, tractor_fmu):
    """The FMU is missing (TRACTOR4WS_FMU points at no file); a stand-in `make` puts it there.
    Before it starts, the command line says that it builds the FMUs and about how long."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    make = bin_dir / "make"
    make.write_text('#!/bin/sh\nsleep 1\ncp "$T4WS_TEST_BUILT" "$TRACTOR4WS_FMU"\n')
    make.chmod(make.stat().st_mode | stat.S_IXUSR)
    target = tmp_path / "fresh" / "Tractor4WS.fmu"
    target.parent.mkdir()
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}",
           "TRACTOR4WS_FMU": str(target), "T4WS_TEST_BUILT": str(tractor_fmu)}
    done = cli(tmp_path, "turn", "--duration", "0.5", "--mode", "4WS", "--out", str(tmp_path / "o"), env=env)
    assert done.returncode in (0, 1), done.stderr
    assert "is not built yet: building the FMUs with `make fmus`" in done.stderr, done.stderr
    assert "minutes" in done.stderr
    assert target.is_file()


@pytest.mark.parametrize("command, args", [
    ("turn", ["--duration", "1", "--mode", "4WS"]),
    ("sweep", ["--set", "steering_wheel_deg=-250,-150", "--set", "duration=0.5", "--workers", "1",
               "--no-parquet"]),
    ("wheel", []),
])
def test_a_closed_stdout_ends_quietly_and_the_files_are_written(tmp_path, command, args):
    out = ["--out", str(tmp_path / "r.csv" if command == "sweep" else tmp_path / "o")]
    p = subprocess.Popen([sys.executable, "-m", "t4ws", command, *args, *out], cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    p.stdout.close()                       # the reader has gone, as `| head -0` would
    err = p.stderr.read()
    p.wait(timeout=300)
    assert p.returncode in (0, 1), err
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
    written = [tmp_path / "r.csv"] if command == "sweep" else list((tmp_path / "o").glob("*.csv"))
    assert written and all(w.is_file() for w in written)


@pytest.mark.parametrize("command, shown", [
    ("turn", ["(default: -250.0)", "(default: 1.0)", "(default: 10.0)", "(default: 0.01)",
              "(default: out)"]),
    ("sweep", ["(default: out/sweep/result.csv)"]),
    ("wheel", ["(default: 5000.0)", "(default: [0.0, 5.0, 10.0])"]),
    ("system", ["(default: 1e-09)"]),
    ("paper", ["(default: 20.0)", "(default: out/paper)"]),
])
def test_help_shows_the_defaults(tmp_path, command, shown):
    done = cli(tmp_path, command, "--help")
    assert done.returncode == 0
    text = " ".join(done.stdout.split())
    for s in shown:
        assert s in text, (s, done.stdout)
    assert "(default: None)" not in text and "(default: False)" not in text


def _csv_files(tmp_path: Path, tractor_fmu) -> list[Path]:
    cli(tmp_path, "turn", "--duration", "0.5", "--out", str(tmp_path / "turn"))
    cli(tmp_path, "wheel", "--out", str(tmp_path / "wheel"))
    cli(tmp_path, "system", "--masters", "fmpy", "--cases", "straight", "--duration", "0.5",
        "--no-plot", "--out", str(tmp_path / "system"))
    cli(tmp_path, "sweep", "--set", "steering_wheel_deg=-250", "--set", "duration=0.5", "--workers", "1",
        "--no-parquet", "--out", str(tmp_path / "sweep" / "r.csv"))
    return sorted(tmp_path.rglob("*.csv"))


def test_every_csv_of_the_command_lines_follows_one_convention(tmp_path, tractor_fmu):
    files = _csv_files(tmp_path, tractor_fmu)
    assert {f.parent.name for f in files} == {"turn", "wheel", "system", "sweep"}, files
    text_columns = {"steeringMode", "mode", "reason", "messages", "soil", "tol", "figure"}
    for f in files:
        raw = f.read_bytes()
        assert b"\r\n" not in raw, f"{f}: line ends must be \\n"
        rows = list(csv.reader(raw.decode().splitlines()))
        header, body = rows[0], rows[1:]
        assert body, f
        for k, cell in enumerate(header):
            if cell in text_columns:
                continue
            assert cell.endswith("]") and " [" in cell, f"{f.name}: header {cell!r} has no unit"
            unit = cell[cell.rindex("[") + 1:-1]
            for row in body:
                if unit == "bool":
                    assert row[k] in ("True", "False"), (f.name, cell, row[k])
                elif row[k] != "":
                    float(row[k])                 # a number, written by repr
