"""The tractor with a load at its hitch, and the system Tractor4WS + Implement.

1. A constant drawbar pull (hitch.forceX < 0) straight ahead: the steady speed and slips are
   those the wheel law (evaluated independently, fmu_test/independent.py) predicts for the straight-ahead
   force balance with the hitch load transfer of docs/model.md §7, the slips rise and V
   falls against the free-running tractor, and the force balance closes with the pull.
2. The system run (t4ws.system): the fmpy master and libcosim (OSP) agree to
   1e-9, the draft is D497 at the hitch speed, and the CSV/PNG are written.
"""
from __future__ import annotations

import csv
import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from t4ws import system as system_sim
from fmu_slave import OK, Slave
from t4ws.simulate import load_fmu, simulate_turn

WHEELS = ("fl", "fr", "rl", "rr")
G = 9.80665                      # TRACTOR_GRAVITY of tractor.h
PULLS = (766.5, 1500.0)          # the default implement at 1 m/s, and about twice that
SPEED = 1.0                      # nominal speed v_n [m/s]
DURATION = 10.0                  # s: the speed settles in well under a second (m / dF/dV ~ 0.3 s)
AGREE = 1e-9                     # fmpy master vs libcosim, largest |difference| of any output


@pytest.fixture(scope="module")
def tractor_params(tractor_fmu):
    """The tractor's default parameters, from its model description."""
    loaded = load_fmu(tractor_fmu)
    return {v.name: float(v.start) for v in loaded.model_description.modelVariables
            if v.causality == "parameter" and v.type == "Real"}


def steady_straight(tractor_fmu, pull):
    outputs = ["speed", "force.x", "force.y", "moment.z", "derivative.speed",
               "derivative.sideSlipAngle", "derivative.yawRate", "hitch.velocityX"] + \
              [f"tire.{w}.{q}" for w in WHEELS
               for q in ("slip", "normalLoad", "tractiveForce", "lateralForce")]
    r = simulate_turn(0.0, speed=SPEED, duration=DURATION, output_interval=0.05,
                      parameters={"hitch.forceX": -pull}, fmu_path=tractor_fmu, outputs=outputs)
    return {k: float(r[k][-1]) for k in r.dtype.names}


@pytest.fixture(scope="module")
def free_running(tractor_fmu):
    return steady_straight(tractor_fmu, 0.0)


@pytest.fixture(scope="module")
def pulled(tractor_fmu):
    return {p: steady_straight(tractor_fmu, p) for p in PULLS}


class WheelModel:
    """Tractive force of one front and one rear wheel from the wheel law of docs/model.md §6
    evaluated independently (independent.py: scipy quadrature), not from the RigidWheelSoil
    FMU, which is built from the same wheel_soil.c as the tractor (a wheel bug would cancel)."""

    def __init__(self, params):
        import independent as ind
        self._wheel = ind.wheel
        self.soil = ind.Soil.from_params({**ind.DEFAULTS, **params})
        self.tire = {axle: (params[f"tire.{axle}.radius"], params[f"tire.{axle}.width"])
                     for axle in ("front", "rear")}

    def tractive_force(self, axle, load, slip):
        r, b = self.tire[axle]
        return self._wheel(load, slip, 0.0, r, b, self.soil)["F"]

    def close(self):
        pass


@pytest.fixture(scope="module")
def wheel_model(tractor_params):
    w = WheelModel(tractor_params)
    yield w
    w.close()


def predicted_straight(wheel_model, p, pull):
    """Straight-ahead steady state from the wheel model alone.

    Loads (docs/model.md §7, a_x = 0, hitch force F_hx = -pull at height h_h):
    W_f = m g l_r/L + F_hx h_h/L, W_r = m g l_f/L - F_hx h_h/L, half per wheel.
    Slips (section 5): rear i_r = 1 - V/v_n, front i_f = 1 - V/(kappa v_n).
    V solves 2 F(i_f, W_f/2) + 2 F(i_r, W_r/2) + F_hx = 0."""
    m, L, rho = p["vehicle.mass"], p["vehicle.wheelbase"], p["vehicle.cgRatio"]
    lf, lr, hh, kappa = rho * L, (1.0 - rho) * L, p["hitch.height"], p["driveline.leadRatio"]
    fhx = -pull
    Wf = m * G * lr / L + fhx * hh / L
    Wr = m * G * lf / L - fhx * hh / L

    def slips(V):
        return 1.0 - V / (kappa * SPEED), 1.0 - V / SPEED

    def residual(V):
        i_f, i_r = slips(V)
        return (2.0 * wheel_model.tractive_force("front", Wf / 2, i_f)
                + 2.0 * wheel_model.tractive_force("rear", Wr / 2, i_r) + fhx)

    V = brentq(residual, 0.2 * SPEED, SPEED, xtol=1e-10)
    i_f, i_r = slips(V)
    return {"V": V, "slip_front": i_f, "slip_rear": i_r, "Wf": Wf, "Wr": Wr}


# ------------------------------------------------------------------------------ constant pull

@pytest.mark.parametrize("pull", PULLS)
def test_pull_raises_the_slips_and_lowers_the_speed(free_running, pulled, pull):
    loaded = pulled[pull]
    assert loaded["speed"] < free_running["speed"] - 0.01
    for w in WHEELS:
        assert loaded[f"tire.{w}.slip"] > free_running[f"tire.{w}.slip"] + 0.005, w


def test_more_pull_more_slip(pulled):
    a, b = (pulled[p] for p in PULLS)
    assert b["speed"] < a["speed"]
    assert all(b[f"tire.{w}.slip"] > a[f"tire.{w}.slip"] for w in WHEELS)


@pytest.mark.parametrize("pull", (0.0,) + PULLS)
def test_steady_pull_matches_the_wheel_model(free_running, pulled, wheel_model, tractor_params,
                                             pull):
    got = free_running if pull == 0.0 else pulled[pull]
    want = predicted_straight(wheel_model, tractor_params, pull)
    assert got["speed"] == pytest.approx(want["V"], rel=1e-4)
    for w in ("fl", "fr"):
        assert got[f"tire.{w}.slip"] == pytest.approx(want["slip_front"], abs=1e-4), w
        assert got[f"tire.{w}.normalLoad"] == pytest.approx(want["Wf"] / 2, rel=1e-6), w
    for w in ("rl", "rr"):
        assert got[f"tire.{w}.slip"] == pytest.approx(want["slip_rear"], abs=1e-4), w
        assert got[f"tire.{w}.normalLoad"] == pytest.approx(want["Wr"] / 2, rel=1e-6), w


@pytest.mark.parametrize("pull", (0.0,) + PULLS)
def test_steady_force_balance_includes_the_pull(free_running, pulled, pull):
    s = free_running if pull == 0.0 else pulled[pull]
    tires = sum(s[f"tire.{w}.tractiveForce"] for w in WHEELS)
    residual = tires - pull                     # sum of tractive forces + hitch.forceX
    assert abs(residual) < 1.0, f"sum F {tires:.3f} N against a pull of {pull} N"
    assert abs(s["force.x"]) < 1.0
    assert s["force.x"] == pytest.approx(residual, abs=1e-6)
    assert abs(s["force.y"]) < 1e-6 and abs(s["moment.z"]) < 1e-6
    assert all(abs(s[f"tire.{w}.lateralForce"]) < 1e-6 for w in WHEELS)
    assert abs(s["derivative.speed"]) < 1e-4
    assert abs(s["derivative.sideSlipAngle"]) < 1e-8
    assert abs(s["derivative.yawRate"]) < 1e-8


def test_pull_moves_load_from_front_to_rear(free_running, pulled, tractor_params):
    shift = PULLS[1] * tractor_params["hitch.height"] / tractor_params["vehicle.wheelbase"]
    front = lambda s: s["tire.fl.normalLoad"] + s["tire.fr.normalLoad"]  # noqa: E731
    assert front(free_running) - front(pulled[PULLS[1]]) == pytest.approx(shift, rel=1e-6)


# ------------------------------------------------------------------------------ the system

@pytest.fixture(scope="module")
def system_fmus(tractor_fmu, implement_fmu):
    return {"tractor": tractor_fmu, "implement": implement_fmu}


@pytest.mark.parametrize("case", ["straight", "turn"])
def test_fmpy_master_and_libcosim_agree(system_fmus, case):
    c = dataclasses.replace(system_sim.CASES[case], duration=3.0)
    a = system_sim.run_fmpy(c, system_fmus)
    b = system_sim.run_libcosim(c, system_fmus)
    assert len(b["time"]) == c.steps and len(a["time"]) == c.steps + 1
    diff = system_sim.compare(a, b)
    worst = max(diff, key=diff.get)
    assert diff[worst] <= AGREE, f"{worst}: {diff[worst]:.3e}"
    assert np.all(np.isfinite(a["tractor.speed"]))


@pytest.fixture(scope="module")
def straight_system(system_fmus):
    return system_sim.run_fmpy(dataclasses.replace(system_sim.CASES["straight"], duration=8.0),
                               system_fmus)


def test_system_steady_draft_is_d497_and_balanced(straight_system):
    r = {k: v[-1] for k, v in straight_system.items()}
    v = math.hypot(r["tractor.hitch.velocityX"], r["tractor.hitch.velocityY"])
    d497 = (86.0 + 4.5 * 3.6 * v) * 1.5 * 5.0
    assert r["implement.draft"] == pytest.approx(d497, rel=1e-9)
    assert r["tractor.hitch.forceX"] == pytest.approx(-r["implement.draft"], rel=1e-6)
    tires = sum(r[f"tractor.tire.{w}.tractiveForce"] for w in WHEELS)
    assert abs(tires + r["tractor.hitch.forceX"]) < 1.0
    assert abs(r["tractor.derivative.speed"]) < 1e-4
    assert abs(r["tractor.position.y"]) < 1e-9


def test_system_implement_slows_the_tractor(system_fmus, straight_system):
    raised = system_sim.run_fmpy(
        dataclasses.replace(system_sim.CASES["straight_raised"], duration=8.0), system_fmus)
    assert raised["implement.draft"][-1] == 0.0
    assert straight_system["tractor.speed"][-1] < raised["tractor.speed"][-1] - 0.01
    assert straight_system["tractor.tire.rl.slip"][-1] > raised["tractor.tire.rl.slip"][-1]


def test_system_turn_goes_left_with_a_draft(system_fmus):
    r = system_sim.run_fmpy(dataclasses.replace(system_sim.CASES["turn"], duration=4.0),
                            system_fmus)
    assert r["tractor.yawRate"][-1] > 0.0 and r["tractor.position.y"][-1] > 0.0
    assert np.all(r["implement.draft"][1:] > 0.0)
    # the force on the tractor points against the hitch velocity
    dot = (r["implement.hitch.forceX"] * r["tractor.hitch.velocityX"]
           + r["implement.hitch.forceY"] * r["tractor.hitch.velocityY"])
    assert np.all(dot[1:] < 0.0)


def test_script_writes_csv_and_png(system_fmus, tmp_path):
    run = system_sim.run_cases(["straight"], out_dir=tmp_path, duration=0.5, fmus=system_fmus)
    names = {f.name for f in run["files"]}
    assert names == {"straight_fmpy.csv", "straight_libcosim.csv", "system_sim.png"}
    with open(tmp_path / "straight_fmpy.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0][0] == "time [s]" and "implement.draft [N]" in rows[0]
    assert "tractor.speed [m/s]" in rows[0] and "tractor.yawRate [rad/s]" in rows[0]
    assert len(rows) == 1 + 51
    assert (tmp_path / "system_sim.png").stat().st_size > 10_000
    assert max(run["diffs"]["straight"].values()) <= AGREE
