"""The command lines' error contract: a user's mistake (a NaN or infinite value, a time that
is not > 0, a malformed YAML or .ssv file, a negative --chunksize, a sweep with no case, a
value the FMU refuses) is one clear line on stderr naming the value and what is allowed, exit
status 2 and no traceback; no output file is left claiming success; Integer and choice values
are parsed strictly. And t4ws.ssp.run on a broken archive names the file and the element."""
from __future__ import annotations

import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

TIMEOUT = 300


def cli(tmp_path: Path, command: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "t4ws", command, *args], capture_output=True,
                          text=True, timeout=TIMEOUT, cwd=tmp_path)


def assert_user_error(done: subprocess.CompletedProcess, *needles: str) -> str:
    """Exit status 2, no traceback, the message on stderr naming every needle."""
    text = done.stdout + done.stderr
    assert done.returncode == 2, text
    assert "Traceback" not in text, text
    assert re.search(r"t4ws-\w+: error: ", done.stderr), done.stderr
    for needle in needles:
        assert needle in done.stderr, (needle, done.stderr)
    return done.stderr


# --------------------------------------------------------------------------- t4ws-turn

@pytest.mark.parametrize("args, needles", [
    (["--duration", "nan"], ["--duration", "NaN"]),
    (["--duration", "0"], ["--duration", "> 0"]),
    (["--duration", "-3"], ["--duration", "> 0"]),
    (["--interval", "0"], ["--interval", "> 0"]),
    (["--interval", "inf"], ["--interval"]),
    (["--speed", "inf"], ["--speed"]),
    (["--steering", "nan"], ["--steering"]),
    (["--set", "vehicle.mass=nan"], ["vehicle.mass", "finite"]),
    (["--set", "vehicle.mass=-inf"], ["vehicle.mass", "finite"]),
    (["--set", "soil.cohesion=inf"], ["soil.cohesion", "finite"]),
    (["--set", "vehicle.mass"], ["--set expects NAME=VALUE"]),
])
def test_turn_refuses_a_bad_number_in_one_line(tmp_path, args, needles):
    done = cli(tmp_path, "turn", "--out", str(tmp_path / "o"), *args)
    assert_user_error(done, *needles)
    assert not (tmp_path / "o" / "tractor_turn.csv").exists()


def test_turn_refuses_a_non_integer_choice_instead_of_running_it_rounded(tmp_path):
    err = assert_user_error(cli(tmp_path, "turn", "--set", "wheel.stressModel=2.9"),
                            "wheel.stressModel = 2.9", "paper = 1, wongReece = 2")
    assert "nothing was run" in err
    assert_user_error(cli(tmp_path, "turn", "--set", "solver.scheme=1.5"), "solver.scheme = 1.5")


def test_turn_quotes_the_fmu_s_reason_for_refusing_the_parameters(tmp_path):
    done = cli(tmp_path, "turn", "--duration", "1", "--out", str(tmp_path / "o"),
               "--set", "soil.sinkageModel=polynomial")
    err = assert_user_error(done, "the FMU refused the run", "soil.sinkageModel = polynomial",
                            "must be positive and increasing")
    assert len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_turn_refuses_a_malformed_soil_file(tmp_path):
    bad = tmp_path / "mud.ssv"
    bad.write_text("<ssv:ParameterSet xmlns:ssv='x'")
    assert_user_error(cli(tmp_path, "turn", "--soil", str(bad)), "mud.ssv")


def test_turn_leaves_no_csv_when_the_png_cannot_be_written(tmp_path):
    out = tmp_path / "o"
    (out / "tractor_turn_paths.png").mkdir(parents=True)     # the PNG's place is taken
    done = cli(tmp_path, "turn", "--duration", "1", "--mode", "4WS", "--out", str(out))
    assert_user_error(done, "tractor_turn_paths.png")
    assert sorted(p.name for p in out.iterdir()) == ["tractor_turn_paths.png"]


# --------------------------------------------------------------------------- t4ws-sweep

def test_sweep_refuses_malformed_yaml_naming_file_and_line(tmp_path):
    bad = tmp_path / "cases.yaml"
    bad.write_text("grid:\n  steering_wheel_deg: [-250\n  mode: x\n")
    assert_user_error(cli(tmp_path, "sweep", str(bad), "--out", str(tmp_path / "r.csv")),
                      "cases.yaml:", "malformed YAML")
    assert not (tmp_path / "r.csv").exists()


@pytest.mark.parametrize("text", ["[]\n", "grid:\n  steering_wheel_deg: []\n", ""])
def test_sweep_with_no_case_is_an_error_not_an_empty_table(tmp_path, text):
    cases = tmp_path / "none.yaml"
    cases.write_text(text)
    assert_user_error(cli(tmp_path, "sweep", str(cases), "--out", str(tmp_path / "r.csv")),
                      "no case")
    assert not (tmp_path / "r.csv").exists()


@pytest.mark.parametrize("row, needle", [("0", "duration = 0 s"), ("-1", "duration = -1 s"),
                                         ("nan", "duration = nan")])
def test_sweep_refuses_a_case_duration_that_is_not_positive_and_finite(tmp_path, row, needle):
    cases = tmp_path / "c.csv"
    cases.write_text(f"steering_wheel_deg,duration\n-250,{row}\n")
    assert_user_error(cli(tmp_path, "sweep", str(cases), "--workers", "1",
                          "--out", str(tmp_path / "r.csv")), needle, "nothing was run")


@pytest.mark.parametrize("args, needle", [
    (["--chunksize", "-3"], "--chunksize"), (["--chunksize", "0"], "--chunksize"),
    (["--workers", "-1"], "--workers"), (["--set", "duration=0"], "duration = 0"),
    (["--set", "output_interval=-0.01"], "output_interval"), (["--set", "window=nan"], "window"),
    (["--set", "wheel.stressModel=2.9"], "wheel.stressModel = 2.9"),
    (["--set", "speed=inf"], "speed"),
])
def test_sweep_refuses_bad_options(tmp_path, args, needle):
    base = [] if args[0] == "--set" else ["--set", "steering_wheel_deg=-250"]
    assert_user_error(cli(tmp_path, "sweep", *base, *args, "--out", str(tmp_path / "r.csv")), needle)
    assert not (tmp_path / "r.csv").exists()


# --------------------------------------------------------------------------- t4ws-system, t4ws-wheel

@pytest.mark.parametrize("args, needle", [
    (["--duration", "0"], "--duration"), (["--step", "-0.01"], "--step"),
    (["--duration", "nan"], "--duration"),
    (["--duration", "1.005"], "not a whole number of steps"),
    (["--set", "tractor.vehicle.mass=nan"], "vehicle.mass"),
])
def test_system_refuses_bad_times_and_values(tmp_path, args, needle):
    out = tmp_path / "sys"
    assert_user_error(cli(tmp_path, "system", "--masters", "fmpy", "--out", str(out), *args), needle)
    assert not out.exists() or not any(out.iterdir())


def test_system_quotes_the_fmu_s_reason(tmp_path):
    out = tmp_path / "sys"
    done = cli(tmp_path, "system", "--masters", "fmpy", "--duration", "0.5", "--cases", "straight",
               "--out", str(out), "--set", "tractor.soil.sinkageModel=polynomial")
    assert_user_error(done, "must be positive and increasing")
    assert not out.exists() or not any(out.iterdir())


def test_wheel_refuses_a_negative_load_and_quotes_the_fmu(tmp_path):
    assert_user_error(cli(tmp_path, "wheel", "--load", "-5", "--out", str(tmp_path)), "--load")
    done = cli(tmp_path, "wheel", "--out", str(tmp_path / "w"), "--set", "soil.sinkageModel=polynomial")
    assert_user_error(done, "must be positive and increasing")
    assert not (tmp_path / "w").exists()


# --------------------------------------------------------------------------- t4ws.ssp.run

@pytest.fixture(scope="module")
def archive():
    from t4ws import ssp
    path = ssp.ensure_built()
    with zipfile.ZipFile(path) as z:
        return path, {n: z.read(n) for n in z.namelist()}


def _broken(tmp_path, archive, name, ssd=None, drop=(), replace=None) -> Path:
    _, members = archive
    out = tmp_path / name
    with zipfile.ZipFile(out, "w") as z:
        for member, data in members.items():
            if member in drop:
                continue
            if member == "SystemStructure.ssd" and ssd is not None:
                data = ssd(data.decode()).encode()
            if replace and member in replace:
                data = replace[member](data)
            z.writestr(member, data)
    return out


BROKEN = {
    "no_ssd": (dict(drop=("SystemStructure.ssd",)), ["SystemStructure.ssd"]),
    "half_ssd": (dict(ssd=lambda t: t[:len(t) // 2]), ["SystemStructure.ssd", "not well-formed"]),
    "no_fmu": (dict(drop=("resources/Implement.fmu",)), ["Component 'implement'", "resources/Implement.fmu"]),
    "bad_fmu": (dict(replace={"resources/Implement.fmu": lambda d: b"garbage"}),
                ["Component 'implement'", "resources/Implement.fmu"]),
    "unknown_connector": (dict(ssd=lambda t: t.replace('endConnector="hitch.forceX"',
                                                       'endConnector="hitch.forceZ"', 1)),
                          ["Connection", "hitch.forceZ"]),
    "unknown_element": (dict(ssd=lambda t: t.replace('startElement="implement"', 'startElement="plough"', 1)),
                        ["Connection", "'plough'"]),
    "zero_step": (dict(ssd=lambda t: re.sub(r'stepSize="[^"]*"', 'stepSize="0"', t)),
                  ["SystemStructure.ssd", "step = 0 s"]),
    "malformed_ssv": (dict(replace={"resources/disk_harrow.ssv": lambda d: b"<x"}),
                      ["resources/disk_harrow.ssv", "not well-formed"]),
    "unknown_parameter": (dict(replace={"resources/disk_harrow.ssv":
                                        lambda d: d.replace(b'name="draft.', b'name="drat.', 1)}),
                          ["'implement'", "drat."]),
}


@pytest.mark.parametrize("case", list(BROKEN))
def test_ssp_run_on_a_broken_archive_names_the_file_and_the_element(tmp_path, archive, case):
    from t4ws import ssp
    kw, needles = BROKEN[case]
    path = _broken(tmp_path, archive, f"{case}.ssp", **kw)
    with pytest.raises(ssp.SSPError) as err:
        ssp.run(path, stop_time=0.05)
    text = str(err.value)
    assert f"{case}.ssp" in text, text
    for needle in needles:
        assert needle in text, (needle, text)


def test_ssp_run_on_a_file_that_is_no_zip(tmp_path):
    from t4ws import ssp
    path = tmp_path / "plain.ssp"
    path.write_bytes(b"hello")
    with pytest.raises(ssp.SSPError, match="plain.ssp: not an SSP archive"):
        ssp.run(path, stop_time=0.05)
