"""Every Real output of Tractor4WS checked at every step of a turn, against expectations that
do not come from the C code (independent.py, turn_check.py for the formulas and the bands):

- hitch velocity, PTO position, turning centre and radius from the CG motion (rigid body);
- steer angles from the Ackermann construction, tire side slip from eq. (24);
- normal loads from section 7 with the previous step's accelerations;
- every tire's sinkage, angles, forces and torque from the wheel law (docs/model.md §6) by
  adaptive quadrature on the tire's reported load, slip and side slip;
- the differential (25)-(30), the force sums (1)-(3), a = F / m and eq. (35);
- the transient: V, beta, omega, path and heading integrated by scipy (DOP853) from the
  initial values (31)-(33), with the reported force sums held through each step.

Cases: the paper's 4WS -250 deg turn at 1 m/s (where a sign error in the hitch velocity or
the PTO path shows: straight ahead they are 0 either way), 2WS, an asymmetric tractor
(unequal treads, a roll share, different tires, a hitch force) where a left/right or
front/rear mix-up shows, a right turn, values set between steps, the paper scheme's step
splitting. The reverse-gear and lift-off runs, checked the same way, are in
test_vehicle_motion.py (the home of those scenarios).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import independent as ind
import turn_check as tc
from fmu_slave import OK, WARNING, Slave

DEG = ind.DEG

ASYMMETRIC = {
    "vehicle.mass": 2300.0, "vehicle.yawInertia": 1850.0, "vehicle.wheelbase": 1.9,
    "vehicle.cgRatio": 0.40, "vehicle.cgHeight": 0.85, "vehicle.treadFront": 1.25,
    "vehicle.treadRear": 1.02, "vehicle.rollShareFront": 0.6, "vehicle.ptoOffset": 1.55,
    "hitch.offset": 1.05, "hitch.height": 0.5, "tire.front.radius": 0.45,
    "tire.front.width": 0.24, "tire.rear.radius": 0.62, "tire.rear.width": 0.33,
    "driveline.leadRatio": 1.05, "steering.ratio": 10.0, "steering.rearGain": 0.35,
}


@pytest.fixture(scope="module")
def turn_4ws(tractor_fmu):
    """The paper's 4WS -250 deg turn at 1 m/s, 3 s (300 steps of 0.01 s)."""
    return tc.record(tractor_fmu, {}, -250 * DEG, 1.0, 300)


def test_4ws_250_deg_turn_every_output_every_step(turn_4ws):
    c = tc.check_run(turn_4ws, {}, -250 * DEG, 1.0)   # also: no Real output left unchecked
    assert c.checked > 300 * 60


def test_4ws_250_deg_hitch_and_pto_are_not_the_straight_ahead_values(turn_4ws):
    """The turn must exercise the omega term of the hitch velocity and the heading term of the
    PTO position (else a sign error in them hides): both are a sizeable part of the value."""
    r = turn_4ws
    l_h, l_pto = ind.DEFAULTS["hitch.offset"], ind.DEFAULTS["vehicle.ptoOffset"]
    omega_term = np.abs(r["yawRate"] * l_h)
    assert np.all(omega_term[1:] > 0.1), "omega l_h is > 0.1 m/s through the turn"
    heading_term = np.abs(l_pto * np.sin(r["heading"]))
    assert heading_term[-1] > 0.5, "the heading has turned the PTO off the x axis"
    # the expected values by the rigid-body formula, spelled out once more at the end
    V, b, w = r["speed"][-1], r["sideSlipAngle"][-1], r["yawRate"][-1]
    assert r["hitch.velocityY"][-1] == pytest.approx(V * math.sin(b) - w * l_h, rel=1e-12)
    assert r["pto.y"][-1] == pytest.approx(
        r["position.y"][-1] - l_pto * math.sin(r["heading"][-1]), rel=1e-12)


def test_4ws_250_deg_path_against_scipy_over_8_s(tractor_fmu):
    """The path (section 5.4) over the 8 s of Fig. 12 integrated from the FMU's V, beta and
    omega samples alone (scipy's cumulative trapezoid), a second route to X, Y, psi and the
    PTO that needs no force at all. Bands: under the paper's scheme omega is linear within a
    step (the moment is held), so the trapezoid is exact for psi up to rounding (1e-11 rad);
    for X and Y its error is ~ h^2/12 T max|f''| ~ 2e-5 m over 8 s (measured 3e-6): 3e-5 m.
    A sign error in the PTO's heading term moves pto.y by metres."""
    from scipy.integrate import cumulative_trapezoid
    r = tc.record(tractor_fmu, {}, -250 * DEG, 1.0, 800)
    t = r["time"]
    psi = cumulative_trapezoid(r["yawRate"], x=t, initial=0.0)
    assert np.max(np.abs(psi - r["heading"])) < 1e-11
    course = r["heading"] + r["sideSlipAngle"]
    X = cumulative_trapezoid(r["speed"] * np.cos(course), x=t, initial=0.0)
    Y = cumulative_trapezoid(r["speed"] * np.sin(course), x=t, initial=0.0)
    assert np.max(np.abs(X - r["position.x"])) < 3e-5
    assert np.max(np.abs(Y - r["position.y"])) < 3e-5
    l_pto = ind.DEFAULTS["vehicle.ptoOffset"]
    assert np.max(np.abs(r["pto.x"] - (X - l_pto * np.cos(psi)))) < 3e-5
    assert np.max(np.abs(r["pto.y"] - (Y - l_pto * np.sin(psi)))) < 3e-5
    assert psi[-1] > 2.0, "the tractor has turned by more than 2 rad: the PTO terms matter"


def test_2ws_250_deg_turn_every_output_every_step(tractor_fmu):
    r = tc.record(tractor_fmu, {"steeringMode": 1}, -250 * DEG, 1.0, 150)
    tc.check_run(r, {"steeringMode": 1}, -250 * DEG, 1.0)


def test_asymmetric_tractor_with_hitch_force_every_output_every_step(tractor_fmu):
    """Unequal treads, a roll share of 0.6, different front and rear tires, a drawbar pull with
    a side force, 4WS -150 deg at 1.5 m/s: every output, every step, and the transient."""
    r = tc.record(tractor_fmu, ASYMMETRIC, -150 * DEG, 1.5, 150, fhx=-1200.0, fhy=250.0)
    tc.check_run(r, ASYMMETRIC, -150 * DEG, 1.5, fhx=-1200.0, fhy=250.0)
    # the asymmetry is really there: left and right, front and rear loads all differ
    W = {w: r[f"tire.{w}.normalLoad"][-1] for w in ind.WHEELS}
    assert abs(W["fl"] - W["fr"]) > 50.0 and abs(W["rl"] - W["rr"]) > 50.0


def test_right_turn_every_output_every_step(tractor_fmu):
    """The checker holds for a right turn too (the signs of eq. (24) and of the roll transfer).
    That it mirrors the left one wheel by wheel: test_tractor_fmu.py, the mirror's home."""
    r = tc.record(tractor_fmu, {}, 250 * DEG, 1.0, 100)
    tc.check_run(r, {}, 250 * DEG, 1.0)


def _outputs_now(s, names):
    st, v = s.get(*names)
    assert st == OK
    return v


@pytest.mark.parametrize("change", [
    {"steeringWheelAngle": -180 * DEG}, {"nominalSpeed": 1.3}, {"hitch.forceX": -700.0},
    {"hitch.forceY": 260.0}, {"soil.cohesion": 5200.0}, {"soil.frictionAngle": 16 * DEG},
    {"soil.shearModulus": 0.028}, {"soil.kc": 17000.0}, {"soil.kphi": 800000.0},
    {"soil.n": 0.6}, {"soil.rutRecovery": 0.78}], ids=lambda c: next(iter(c)))
def test_input_or_tunable_set_between_steps_reaches_the_outputs_at_once(tractor_fmu, change):
    """An input or a tunable soil parameter set in step mode, outputs read without a step:
    they are the evaluation at the same state with the new value (the model's evaluation
    cache must not serve the old one), checked like every sample of a turn."""
    s = Slave(tractor_fmu)
    s.start(steeringWheelAngle=-250 * DEG, nominalSpeed=1.0, hitch__forceX=-400.0,
            hitch__forceY=90.0)
    names = tc.real_outputs(s)
    rows = []
    for k in range(12):
        assert s.do_step(k * 0.01, 0.01) == OK
        rows.append(_outputs_now(s, names))
    assert s.set(**{k.replace(".", "__"): v for k, v in change.items()}) <= WARNING
    rows.append(_outputs_now(s, names))
    s.free()
    inputs = {"steeringWheelAngle": -250 * DEG, "nominalSpeed": 1.0, "hitch.forceX": -400.0,
              "hitch.forceY": 90.0}
    params = {k: v for k, v in change.items() if k not in inputs}
    inputs.update({k: v for k, v in change.items() if k in inputs})
    # samples 10 (the accelerations the state's loads follow) and 12 (after the change)
    r = {n: np.array([rows[10][n], rows[12][n]]) for n in names}
    r["fallback"] = np.zeros(2)
    r["liftoff"] = np.zeros(2)   # no lift-off at 1 m/s: the check asserts the model agrees
    c = tc.Checker(params, inputs["steeringWheelAngle"], inputs["nominalSpeed"],
                   inputs["hitch.forceX"], inputs["hitch.forceY"])
    c.sample(r, 1)
    c.report()
    assert rows[12] != rows[11], "the change shows in the outputs"


def test_paper_scheme_splits_the_steps_its_rate_rule_names(tractor_fmu):
    """docs/vehicle_motion.md §6: the paper scheme splits a step into ceil(h rho) sub-steps when
    h rho > 1, rho = |f_n - f_(n-1)| / |y_n - y_(n-1)| from two step starts. The stiff tyres
    of K = 3 mm in 4WS -150 deg at 0.41 m/s reach h rho ~ 2 (the rule evaluated here on the
    outputs, turn_check.Checker.substepped; the violent start of 4WS -400 deg at 3 m/s on the
    default soil, which reached 1.26 while a dragged wheel's forces jumped at V_f = 0, now
    stays at 0.72). A split step shows as a state that leaves the single
    held-force step (DOP853 from the reported state with the reported forces) by far more
    than the 1e-9 an unsplit step agrees to (measured: ~8e-4 against ~1e-11). Asserted: the
    rule names steps, each is followed within one step by a split step (the C measures the
    rate in the step and applies it from the next one: a lag of one step, reported), and no
    step is split that the rule does not name (within that lag)."""
    over = {"soil.shearModulus": 0.003}
    r = tc.record(tractor_fmu, over, -150 * DEG, 0.41, 160)
    c = tc.Checker(over, -150 * DEG, 0.41)
    named = c.substepped(r)
    assert len(named) >= 3, "the case no longer reaches h rho > 1"
    p = ind.params_with(**over)
    names = ("speed", "sideSlipAngle", "yawRate", "position.x", "position.y", "heading")

    def left_single_step(k):
        y0 = tuple(float(r[n][k]) for n in names)
        ys = ind.integrate_held_forces(p, y0, r["time"][k:k + 2], r["force.x"][k:k + 2],
                                       r["force.y"][k:k + 2], r["moment.z"][k:k + 2])
        return max(abs(ys[-1][j] - r[n][k + 1]) for j, n in enumerate(names))

    split = {k for k in range(1, 159) if left_single_step(k) > 1e-6}
    assert split, "no step was split"
    # a split shows only while the state moves: the turn settles within some 10 steps, after
    # which the sub-steps and the single step agree to below 1e-6
    moving = {k for k in range(1, 159)
              if max(abs(r[n][k + 1] - r[n][k]) for n in names[:3]) > 1e-3}
    assert moving & set(named), "no named step while the state moves"
    for k in set(named) & moving:
        assert {k, k + 1} & split, f"rule names step {k}, neither it nor the next is split"
    for k in split:
        assert {k, k - 1} & set(named), f"step {k} split though the rule names neither it nor the one before"
