"""The Python harness: simulate_turn / steady_state, case grids, local and Dask sweeps.

The Dask test starts a real dask.distributed LocalCluster (2 worker processes) and
checks that it gives exactly the numbers of a local run.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from t4ws.simulate import load_fmu, normalize_mode, simulate_turn, steady_state, steady_turn
from t4ws.sweep import (case_inputs, grid_cases, load_cases, read_table, run_sweep, split_case,
                        write_table)


SMALL_SWEEP = grid_cases({"steering_wheel_deg": [-150.0, -300.0, -450.0],
                          "mode": ["twoWheel", "fourWheel"]},
                         fixed={"speed": 1.5, "duration": 4.0, "output_interval": 0.02})


def _numbers(row):
    return {k: v for k, v in row.items() if isinstance(v, (int, float)) and k != "elapsed_s"}


def _assert_same_rows(a, b, tol=1e-12):
    assert len(a) == len(b)
    for ra, rb in zip(a, b):
        assert ra["reason"] == rb["reason"]
        na, nb = _numbers(ra), _numbers(rb)
        assert na.keys() == nb.keys()
        for k in na:
            x, y = float(na[k]), float(nb[k])
            assert (math.isnan(x) and math.isnan(y)) or abs(x - y) <= tol * max(1.0, abs(x)), (k, x, y)


# --------------------------------------------------------------------------- no FMU needed

def test_grid_is_the_cartesian_product_first_key_slowest():
    cases = grid_cases({"speed": [1.0, 2.0], "mode": ["twoWheel", "fourWheel", "2WS"]},
                       fixed={"duration": 5.0})
    assert len(cases) == 6
    assert [c["speed"] for c in cases] == [1.0] * 3 + [2.0] * 3
    assert all(c["duration"] == 5.0 for c in cases)


def test_grid_axis_as_range_includes_stop():
    cases = grid_cases({"steering_wheel_deg": {"start": -50, "stop": -450, "step": -50}})
    assert [c["steering_wheel_deg"] for c in cases] == [-50.0 * k for k in range(1, 10)]


def test_cases_from_yaml_and_csv(tmp_path):
    y = tmp_path / "cases.yaml"
    y.write_text("fixed: {speed: 1.5}\n"
                 "grid:\n  steering_wheel_deg: [-150, -250]\n  vehicle.cgRatio: [0.3, 0.6]\n"
                 "cases:\n  - {steering_wheel_deg: -450, mode: twoWheel}\n")
    cases = load_cases(y)
    assert len(cases) == 5 and cases[-1] == {"speed": 1.5, "steering_wheel_deg": -450, "mode": "twoWheel"}
    plain = tmp_path / "plain.yaml"
    plain.write_text("speed: [1, 2]\nmode: twoWheel\n")
    assert load_cases(plain) == [{"speed": 1, "mode": "twoWheel"}, {"speed": 2, "mode": "twoWheel"}]
    c = tmp_path / "cases.csv"
    c.write_text("steering_wheel_deg,speed,mode,vehicle.cgRatio\n-250,1.0,fourWheel,0.6\n-50,2,2WS,\n")
    rows = load_cases(c)
    assert rows == [{"steering_wheel_deg": -250, "speed": 1.0, "mode": "fourWheel", "vehicle.cgRatio": 0.6},
                    {"steering_wheel_deg": -50, "speed": 2, "mode": "2WS"}]


def test_case_keys_split_into_run_options_and_fmu_parameters():
    run, params = split_case({"steering_wheel_deg": -100, "mode": "2WS", "vehicle.cgRatio": 0.6,
                              "parameters": {"soil.cohesion": 3000.0}})
    assert run["steering_wheel_deg"] == -100 and run["mode"] == "twoWheel" and run["speed"] == 1.0
    assert params == {"soil.cohesion": 3000.0, "vehicle.cgRatio": 0.6}
    assert case_inputs({"mode": 2})["mode"] == "fourWheel"
    assert normalize_mode("4WS") == "fourWheel" and normalize_mode(1) == "twoWheel"
    with pytest.raises(ValueError):
        normalize_mode("sixWheel")


def _synthetic(n=201, dt=0.05, omega=lambda t: 0.3 + 0 * t, flags=None):
    names = ["time", "speed", "sideSlipAngle", "yawRate", "turningRadius",
             "derivative.speed", "derivative.sideSlipAngle", "derivative.yawRate"]
    flag_names = ["status.wheelLiftOff", "status.slipSaturated", "status.equalTorqueFallback"]
    dtype = [(k, float) for k in names] + [(k, bool) for k in flag_names]
    r = np.zeros(n, dtype=dtype)
    t = np.arange(n) * dt
    r["time"], r["speed"], r["sideSlipAngle"] = t, 1.0, 0.05
    r["yawRate"] = omega(t)
    r["turningRadius"] = 1.0 / np.abs(r["yawRate"])
    r["derivative.yawRate"] = np.gradient(r["yawRate"], t)
    for k, v in (flags or {}).items():
        r[k][-3:] = v
    return r


def test_steady_state_of_a_constant_turn_is_reached():
    ss = steady_state(_synthetic())
    assert ss["reached"] and ss["reason"] == "ok"
    assert ss["omega_deg_s"] == pytest.approx(math.degrees(0.3))
    assert ss["radius"] == pytest.approx(1.0 / 0.3)


def test_steady_state_reasons():
    assert steady_state(_synthetic(omega=lambda t: 0.3 + 0.01 * t))["reason"] == "not settled"
    assert steady_state(_synthetic(omega=lambda t: 0.3 + 0.01 * t), tol=0.1)["reached"]
    lift = steady_state(_synthetic(flags={"status.wheelLiftOff": True}))
    assert lift["reason"] == "wheel lift-off" and not lift["reached"] and lift["settled"]
    assert steady_state(_synthetic(flags={"status.slipSaturated": True}))["reason"] == "slip saturated"
    fallback = steady_state(_synthetic(flags={"status.equalTorqueFallback": True}))
    assert fallback["reached"] and fallback["equalTorqueFallback"]
    nan = steady_state(_synthetic(omega=lambda t: np.where(t > 5, np.nan, 0.3)))
    assert nan["reason"].startswith("simulation error") and not nan["reached"]


def test_table_round_trip_is_exact(tmp_path):
    rows = [{"a": 0.1 + 0.2, "reached": True, "reason": "ok"},
            {"a": -1e-300, "b": 3, "reached": False, "reason": "not settled"}]
    written = write_table(rows, tmp_path / "t.csv", parquet=False)
    back = read_table(written[0])
    assert back[0]["a"] == 0.1 + 0.2 and back[1]["a"] == -1e-300 and back[0]["b"] is None
    assert back[0]["reached"] is True and back[1]["reason"] == "not settled"


# --------------------------------------------------------------------------- with the FMU

def test_simulate_turn_records_every_output(tractor_fmu):
    res = simulate_turn(-90.0, 1.0, "twoWheel", duration=0.5, output_interval=0.05, fmu_path=tractor_fmu)
    names = set(res.dtype.names)
    assert "time" in names and set(load_fmu(tractor_fmu).outputs) <= names
    assert res["time"][-1] == pytest.approx(0.5)
    assert len(res) == 11


def test_steering_angle_is_given_in_degrees(tractor_fmu):
    """-90 deg at the wheel, steering ratio 9: the front tires turn about 10 deg left (< 0)."""
    res = simulate_turn(-90.0, 1.0, "twoWheel", duration=0.1, output_interval=0.05, fmu_path=tractor_fmu,
                        outputs=["tire.fl.steerAngle", "tire.fr.steerAngle", "tire.rl.steerAngle"])
    front = np.degrees(0.5 * (res["tire.fl.steerAngle"][-1] + res["tire.fr.steerAngle"][-1]))
    assert -11.5 < front < -8.5
    assert res["tire.rl.steerAngle"][-1] == 0.0


def test_bad_parameter_is_a_reported_error_not_an_exception(tractor_fmu):
    ss = steady_turn(-250.0, 1.0, duration=0.5, parameters={"vehicle.noSuchThing": 1.0}, fmu_path=tractor_fmu)
    assert not ss["reached"] and ss["reason"].startswith("simulation error")


def test_two_local_workers_give_the_numbers_of_one(tractor_fmu):
    serial = run_sweep(SMALL_SWEEP, workers=1, fmu_path=tractor_fmu, progress=False)
    parallel = run_sweep(SMALL_SWEEP, workers=2, fmu_path=tractor_fmu, progress=False)
    _assert_same_rows(serial, parallel, tol=0.0)
    assert all(r["steering_wheel_deg"] == c["steering_wheel_deg"] for r, c in zip(serial, SMALL_SWEEP))


def test_dask_local_cluster_gives_the_numbers_of_a_local_run(tractor_fmu):
    distributed = pytest.importorskip("distributed")
    local = run_sweep(SMALL_SWEEP, workers=1, fmu_path=tractor_fmu, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  memory_limit="1GiB", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        on_dask = run_sweep(SMALL_SWEEP, scheduler=client, fmu_path=tractor_fmu, progress=False)
        workers_used = len(client.scheduler_info()["workers"])
    assert workers_used == 2
    _assert_same_rows(local, on_dask, tol=1e-12)


# --------------------------------------------------------------------------- the CLIs

def _module(name):
    """`python -m t4ws <command>`: the installed package's command line (old module names)."""
    return ["-m", "t4ws", {"sweep_cli": "sweep", "reproduce_paper": "paper"}[name]]


def test_sweep_cli_writes_one_row_per_case(tractor_fmu, tmp_path):
    import subprocess
    import sys

    out = tmp_path / "t.csv"
    done = subprocess.run([sys.executable, *_module("sweep_cli"), "--set", "steering_wheel_deg=-150,-450",
                           "--set", "mode=2WS,4WS", "--set", "duration=3", "--workers", "1",
                           "--fmu", str(tractor_fmu), "--out", str(out), "--no-parquet"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    rows = read_table(out)
    assert [(r["steering_wheel_deg"], r["mode"]) for r in rows] == [
        (-150, "twoWheel"), (-150, "fourWheel"), (-450, "twoWheel"), (-450, "fourWheel")]
    assert all("reason" in r and "omega_deg_s" in r for r in rows)


def test_reproduce_paper_cli_fig12(tractor_fmu, tmp_path):
    import subprocess
    import sys

    done = subprocess.run([sys.executable, *_module("reproduce_paper"), "fig12", "--duration", "12",
                           "--fmu", str(tractor_fmu), "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "fig12.png").stat().st_size > 10_000
    summary = read_table(tmp_path / "fig12.csv")
    assert len(summary) == 4 and all(r["full_circle"] for r in summary)


def test_reproduce_paper_cli_tire_figures(tractor_fmu, tmp_path):
    """Figs. 6-10 share one sweep: every case of the grid is in each CSV once, the per-tire
    columns are there, and the right tires mirror the left ones (left-right symmetric model)."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, *_module("reproduce_paper"), "fig7", "fig10",
                           "--duration", "8", "--workers", "2", "--fmu", str(tractor_fmu), "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "108 steady turns" in done.stderr
    for f in ("fig7", "fig10"):
        assert (tmp_path / f"{f}.png").stat().st_size > 10_000
    rows = read_table(tmp_path / "fig7_full.csv")
    assert len(rows) == 108
    assert {(r["mode"], r["speed"], r["steering_wheel_deg"]) for r in rows} == {
        (m, v, a) for m in ("twoWheel", "fourWheel") for v in (0.41, 0.91, 1.92)
        for a in range(-450, 451, 50) if a != 0}
    by = {(r["mode"], r["speed"], r["steering_wheel_deg"]): r for r in rows}
    for (m, v, a), r in by.items():
        if a < 0 and r["reached"] and by[(m, v, -a)]["reached"]:
            mirror = by[(m, v, -a)]
            # a right turn's right rear tire is the left turn's left rear tire
            assert abs(r["tire.rr.rollingResistance"] - mirror["tire.rl.rollingResistance"]) < 1e-6 * 1000
    assert set(read_table(tmp_path / "fig10.csv")[0]) >= {"radius", "reached", "reason"}
