"""Choices and units without traps: a --set unit suffix must fit the variable's unit, the
command lines and the Python API take the same spellings of the steering mode, the mode is
given once (never silently overridden), a negative angle with a unit is a value, an angle that
looks like radians is warned about, and the README's phase-change example shows 4WS and 2WS
apart."""
from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def cli(tmp_path: Path, command: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "t4ws", command, *args], capture_output=True,
                          text=True, timeout=300, cwd=tmp_path)


def turn(tmp_path, *args):
    return cli(tmp_path, "turn", "--duration", "1", "--out", str(tmp_path / "o"), *args)


def table(stdout: str) -> dict[str, list[str]]:
    """label -> the cells of each mode column, from the steady-state table."""
    rows = {}
    for line in stdout.splitlines():
        m = re.match(r"^(\S.{27}) +(\S*) +((?:\S+ *)+)$", line)
        if m and not line.startswith(("Tractor4WS", "parameters")):
            rows[m.group(1).strip()] = m.group(3).split()
    return rows


# --------------------------------------------------------------------------- units

@pytest.mark.parametrize("item, needle", [
    ("vehicle.mass=2100deg", "the unit deg does not fit its unit kg"),
    ("vehicle.cgRatio=0.5m", "vehicle.cgRatio has no unit"),
    ("steering.lock=400kg", "does not fit its unit rad"),
    ("soil.cohesion=3deg", "does not fit its unit Pa"),
])
def test_a_unit_suffix_that_does_not_fit_is_refused(tmp_path, item, needle):
    done = turn(tmp_path, "--set", item)
    assert done.returncode == 2 and needle in done.stderr, done.stdout + done.stderr
    assert "Traceback" not in done.stderr


def test_a_fitting_unit_suffix_converts_to_si(tmp_path):
    done = turn(tmp_path, "--mode", "4WS", "--set", "vehicle.mass=2.1t", "--set", "soil.cohesion=3kPa",
                "--set", "steering.lock=400deg", "--set", "tire.rear.radius=55cm")
    assert done.returncode in (0, 1), done.stderr
    line = next(l for l in done.stdout.splitlines() if l.startswith("parameters:"))
    assert "vehicle.mass = 2100 kg" in line and "soil.cohesion = 3000 Pa" in line
    assert "steering.lock = 6.98132 rad (400 deg)" in line and "tire.rear.radius = 0.55 m" in line


def test_the_sweep_takes_the_same_grammar_with_lists(tmp_path):
    out = tmp_path / "r.csv"
    done = cli(tmp_path, "sweep", "--set", "steering_wheel_deg=-4.36332rad,-150deg",
               "--set", "mode=4ws,2WS", "--set", "duration=0.5", "--set", "vehicle.mass=2.1t",
               "--workers", "1", "--no-parquet", "--out", str(out))
    assert done.returncode == 0, done.stderr
    from t4ws.sweep import read_table
    rows = read_table(out)
    assert [(round(r["steering_wheel_deg"], 3), r["mode"]) for r in rows] == [
        (-250.0, "fourWheel"), (-250.0, "twoWheel"), (-150.0, "fourWheel"), (-150.0, "twoWheel")]
    assert all(r["vehicle.mass"] == 2100.0 for r in rows)
    bad = cli(tmp_path, "sweep", "--set", "vehicle.mass=2100deg", "--out", str(tmp_path / "b.csv"))
    assert bad.returncode == 2 and "does not fit its unit kg" in bad.stderr


# --------------------------------------------------------------------------- steering mode

@pytest.mark.parametrize("spelling", ["4WS", "4ws", "fourWheel", "FOURWHEEL", 2, "2"])
def test_the_api_takes_every_spelling_of_4ws(tractor_fmu, spelling):
    from t4ws.simulate import load_fmu, start_values_for
    values = start_values_for(load_fmu(tractor_fmu), -250.0, 1.0, spelling, None)
    assert values["steeringMode"] == 2


@pytest.mark.parametrize("spelling", ["4ws", "fourWheel", "2", "4WS"])
def test_the_cli_takes_the_api_s_spellings_of_the_mode(tmp_path, spelling):
    done = turn(tmp_path, "--mode", spelling)
    assert done.returncode in (0, 1), done.stderr
    header = next(l for l in done.stdout.splitlines() if l.split()[:1] == ["unit"])
    assert header.split() == ["unit", "4WS"], header


@pytest.mark.parametrize("spelling", ["2WS", "2ws", "twoWheel", "1"])
def test_set_steering_mode_takes_the_same_spellings(tmp_path, spelling):
    done = turn(tmp_path, "--set", f"steeringMode={spelling}")
    assert done.returncode in (0, 1), done.stderr
    header = next(l for l in done.stdout.splitlines() if l.split()[:1] == ["unit"])
    assert header.split() == ["unit", "2WS"], header


def test_mode_given_twice_and_different_is_an_error(tmp_path, tractor_fmu):
    from t4ws import simulate_turn
    with pytest.raises(ValueError, match="disagree"):
        simulate_turn(-250.0, 1.0, mode="fourWheel", duration=0.1, fmu_path=tractor_fmu,
                      parameters={"steeringMode": 1})
    done = turn(tmp_path, "--mode", "4WS", "--set", "steeringMode=2WS")
    assert done.returncode == 2 and "disagree" in done.stderr, done.stderr
    # given once, in either place, it is used
    r = simulate_turn(-250.0, 1.0, duration=0.2, fmu_path=tractor_fmu, parameters={"steeringMode": 1},
                      outputs=["tire.rl.steerAngle"])
    assert r["tire.rl.steerAngle"][-1] == 0.0        # 2WS: the rear tires do not steer
    r = simulate_turn(-250.0, 1.0, mode="fourWheel", duration=0.2, fmu_path=tractor_fmu,
                      parameters={"steeringMode": "4WS"}, outputs=["tire.rl.steerAngle"])
    assert r["tire.rl.steerAngle"][-1] != 0.0


def test_an_unknown_mode_is_refused_with_the_spellings(tmp_path):
    done = turn(tmp_path, "--mode", "3WS")
    assert done.returncode == 2 and "fourWheel (4WS, 2) or twoWheel (2WS, 1)" in done.stderr


# --------------------------------------------------------------------------- steering angle

def test_a_negative_steering_angle_with_a_unit_is_a_value(tmp_path):
    plain = turn(tmp_path, "--mode", "4WS", "--steering", "-250")
    deg = turn(tmp_path, "--mode", "4WS", "--steering", "-250deg")
    rad = turn(tmp_path, "--mode", "4WS", "--steering", f"{math.radians(-250):.12f}rad")
    assert deg.returncode in (0, 1) and rad.returncode in (0, 1), deg.stderr + rad.stderr
    assert table(plain.stdout)["yaw rate omega"] == table(deg.stdout)["yaw rate omega"]
    assert table(plain.stdout)["yaw rate omega"] == table(rad.stdout)["yaw rate omega"]


def test_a_steering_angle_that_looks_like_radians_is_warned_about(tmp_path):
    done = turn(tmp_path, "--mode", "4WS", "--steering", "-4.36")
    assert done.returncode in (0, 1), done.stderr
    assert "warning: --steering -4.36 is read in degrees" in done.stderr
    assert "-249.8 deg" in done.stderr and "-4.36rad" in done.stderr
    quiet = turn(tmp_path, "--mode", "4WS", "--steering", "-250")
    assert "warning" not in quiet.stderr


# --------------------------------------------------------------------------- README

def test_the_readme_phase_change_example_shows_4ws_and_2ws_apart(tmp_path):
    readme = (REPO / "README.md").read_text()
    line = next(l for l in readme.splitlines() if "t4ws-turn" in l and "phaseChangeAngle" in l)
    args = line.split("#")[0].split()[1:]
    done = cli(tmp_path, "turn", *args, "--out", str(tmp_path / "readme"))
    assert done.returncode == 0, done.stdout + done.stderr
    rows = table(done.stdout)
    four, two = (float(x) for x in rows["turning radius"])
    assert abs(four - two) > 0.1, rows["turning radius"]
    assert float(rows["rl steer angle"][0]) != 0.0
