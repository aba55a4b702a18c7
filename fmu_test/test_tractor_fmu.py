"""Tractor4WS as an FMU: the paper's turns (finite outputs, the independent reference, the
steady-state balances, 4WS = 2WS at the phase change angle, the left/right mirror, straight
ahead, the initial values of eq. (33), Ackermann angles), a doStep of any length, tunable
soil, bad input and extreme cases. The driveline's fallback, reverse gear and lift-off are in
test_vehicle_motion.py; libcosim against fmpy in test_conformance.py.

Everything here goes through the built FMU (fmpy's simulate_fmu, its FMU2Slave via
fmu_slave.Slave), never through the C functions directly, so it tests
what a user gets.
"""
from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from fmpy import simulate_fmu

import independent as ind
from fmu_helpers import non_finite_outputs
from fmu_slave import ERROR, OK, WARNING, Slave

DEG = math.pi / 180.0
G = 9.80665
MASS = 1900.0
WHEELS = ("fl", "fr", "rl", "rr")
MIRROR = {"fl": "fr", "fr": "fl", "rl": "rr", "rr": "rl"}
MODE = {"twoWheel": 1, "fourWheel": 2}


def run(fmu, steering_deg=-250.0, speed=1.0, mode="fourWheel", stop=8.0, interval=0.05,
        **params):
    start = {"steeringWheelAngle": steering_deg * DEG, "nominalSpeed": speed,
             "steeringMode": MODE[mode]}
    start.update({k.replace("__", "."): v for k, v in params.items()})
    return simulate_fmu(str(fmu), stop_time=stop, output_interval=interval, start_values=start)


def last(result, name):
    return float(result[name][-1])


# ---- conformance ------------------------------------------------------------------------

def test_outputs_are_finite_over_the_reference_turn(tractor_fmu):
    r = run(tractor_fmu, stop=10.0)
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name])), name


# ---- the independent reference ----------------------------------------------------------

def reference_rows(reference_dir):
    path = reference_dir / "tractor_reference.csv"
    if not path.is_file():
        pytest.skip(f"{path} not found")
    return list(csv.DictReader(path.open()))


def test_steady_turns_match_the_independent_reference(tractor_fmu, reference_dir):
    """Every column of tractor_reference.csv within 0.5 % (1e-3 absolute floor)."""
    worst = 0.0
    for row in reference_rows(reference_dir):
        r = run(tractor_fmu, float(row["steeringWheelAngle_deg"]), float(row["nominalSpeed_mps"]),
                row["steeringMode"], stop=6.0, interval=0.01,
                vehicle__cgRatio=float(row["cgRatio"]))
        got = {"speed_mps": last(r, "speed"),
               "sideSlipAngle_deg": last(r, "sideSlipAngle") / DEG,
               "yawRate_degps": last(r, "yawRate") / DEG}
        for w in WHEELS:
            got[f"{w}.normalLoad_N"] = last(r, f"tire.{w}.normalLoad")
            got[f"{w}.slip"] = last(r, f"tire.{w}.slip")
            got[f"{w}.sideSlipAngle_deg"] = last(r, f"tire.{w}.sideSlipAngle") / DEG
            got[f"{w}.tractiveForce_N"] = last(r, f"tire.{w}.tractiveForce")
            got[f"{w}.lateralForce_N"] = last(r, f"tire.{w}.lateralForce")
        for key, value in got.items():
            expected = float(row[key])
            err = abs(value - expected) / max(abs(expected), 1e-3)
            worst = max(worst, err)
            assert err < 5e-3, f"{row['steeringMode']} {row['steeringWheelAngle_deg']}: {key} " \
                               f"{value} vs reference {expected}"
    print(f"worst relative deviation from tractor_reference.csv: {worst:.2e}")


# ---- steady state -----------------------------------------------------------------------

@pytest.mark.parametrize("mode,steering", [("fourWheel", -250.0), ("twoWheel", -250.0),
                                           ("fourWheel", -450.0), ("twoWheel", 150.0)])
def test_steady_state_balances(tractor_fmu, mode, steering):
    r = run(tractor_fmu, steering, 1.0, mode, stop=10.0)
    V, beta, omega = last(r, "speed"), last(r, "sideSlipAngle"), last(r, "yawRate")
    # the derivatives of eq. (35) vanish
    assert abs(last(r, "derivative.speed")) < 1e-6
    assert abs(last(r, "derivative.sideSlipAngle")) < 1e-6
    assert abs(last(r, "derivative.yawRate")) < 1e-6
    fx, fy, mz = last(r, "force.x"), last(r, "force.y"), last(r, "moment.z")
    # summed forces: zero along the path, centripetal m V omega along the CG's normal
    along = fx * math.cos(beta) + fy * math.sin(beta)
    normal = -fx * math.sin(beta) + fy * math.cos(beta)
    centripetal = MASS * V * omega
    assert abs(along) < 1e-3 * abs(centripetal)
    assert normal == pytest.approx(centripetal, rel=1e-4)
    assert abs(mz) < 1e-3 * abs(centripetal)
    # the force sums are those of the tires (no hitch force here)
    tx = sum(last(r, f"tire.{w}.tractiveForce") * math.cos(last(r, f"tire.{w}.steerAngle"))
             + last(r, f"tire.{w}.lateralForce") * math.sin(last(r, f"tire.{w}.steerAngle"))
             for w in WHEELS)
    ty = sum(-last(r, f"tire.{w}.tractiveForce") * math.sin(last(r, f"tire.{w}.steerAngle"))
             + last(r, f"tire.{w}.lateralForce") * math.cos(last(r, f"tire.{w}.steerAngle"))
             for w in WHEELS)
    assert tx == pytest.approx(fx, abs=1e-6)
    assert ty == pytest.approx(fy, abs=1e-6)
    # turning radius and centre (eqs. (36)-(37) reduce to these)
    assert last(r, "turningRadius") == pytest.approx(V / abs(omega), rel=1e-12)
    assert last(r, "turningCentre.x") == pytest.approx(-V * math.sin(beta) / omega, rel=1e-12)
    assert last(r, "turningCentre.y") == pytest.approx(V * math.cos(beta) / omega, rel=1e-12)
    # the loads carry the weight
    loads = sum(last(r, f"tire.{w}.normalLoad") for w in WHEELS)
    assert loads == pytest.approx(MASS * G, rel=1e-9)
    # physical signs: a left turn (steering < 0) turns counter-clockwise
    assert math.copysign(1.0, omega) == -math.copysign(1.0, steering)
    for w in WHEELS:
        assert last(r, f"tire.{w}.rollingResistance") <= 0.0


def test_4ws_equals_2ws_at_the_phase_change_angle(tractor_fmu):
    """At |theta_sw| = theta_c the rear tires do not steer: 4WS and 2WS are identical."""
    theta_c_deg = 200.0
    a = run(tractor_fmu, -theta_c_deg, 1.5, "fourWheel", stop=4.0)
    b = run(tractor_fmu, -theta_c_deg, 1.5, "twoWheel", stop=4.0)
    assert last(a, "tire.rl.steerAngle") == 0.0 and last(a, "tire.rr.steerAngle") == 0.0
    for name in a.dtype.names:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@pytest.mark.parametrize("mode", ["fourWheel", "twoWheel"])
def test_right_turn_mirrors_left_turn(tractor_fmu, mode):
    left = run(tractor_fmu, -350.0, 1.0, mode, stop=5.0)
    right = run(tractor_fmu, 350.0, 1.0, mode, stop=5.0)
    # the slip solves iterate to a tolerance (1e-10 in the wheel speed share), not to the last
    # bit, so the mirror holds to that: forces and moments to well below 1e-4 N (N m) absolute,
    # kinematic quantities to 1e-8 relative
    for name in ("sideSlipAngle", "yawRate", "position.y", "heading", "pto.y",
                 "turningCentre.y", "acceleration.y"):
        np.testing.assert_allclose(right[name], -left[name], rtol=1e-8, atol=1e-9, err_msg=name)
    for name in ("force.y", "moment.z"):
        np.testing.assert_allclose(right[name], -left[name], rtol=1e-9, atol=1e-4, err_msg=name)
    for name in ("speed", "position.x", "pto.x", "turningRadius", "turningCentre.x"):
        np.testing.assert_allclose(right[name], left[name], rtol=1e-8, atol=1e-9, err_msg=name)
    for w in WHEELS:
        m = MIRROR[w]
        for q in ("normalLoad", "slip", "thrust", "tractiveForce", "sinkage", "torque"):
            np.testing.assert_allclose(right[f"tire.{w}.{q}"], left[f"tire.{m}.{q}"],
                                       rtol=1e-7, atol=1e-4, err_msg=f"{w}.{q}")
        for q in ("steerAngle", "sideSlipAngle", "lateralForce"):
            np.testing.assert_allclose(right[f"tire.{w}.{q}"], -left[f"tire.{m}.{q}"],
                                       rtol=1e-7, atol=1e-4, err_msg=f"{w}.{q}")


@pytest.mark.parametrize("mode", ["fourWheel", "twoWheel"])
def test_straight_ahead(tractor_fmu, mode):
    """theta_sw = 0: beta = omega = 0, left/right symmetric, slips from the lead ratio only."""
    speed, lead = 1.5, 1.02
    r = run(tractor_fmu, 0.0, speed, mode, stop=6.0)
    assert np.all(r["sideSlipAngle"] == 0.0) and np.all(r["yawRate"] == 0.0)
    assert np.all(r["position.y"] == 0.0)
    for a, b in (("fl", "fr"), ("rl", "rr")):
        for q in ("normalLoad", "slip", "tractiveForce", "sinkage"):
            np.testing.assert_array_equal(r[f"tire.{a}.{q}"], r[f"tire.{b}.{q}"])
    V = last(r, "speed")
    # eq. (25): the rear wheels turn at v_n, the front at kappa v_n; V_f = V straight ahead
    assert last(r, "tire.rl.slip") == pytest.approx(1.0 - V / speed, abs=1e-9)
    assert last(r, "tire.fl.slip") == pytest.approx(1.0 - V / (lead * speed), abs=1e-9)
    assert 0.0 < last(r, "tire.rl.slip") < 1.0
    assert last(r, "tire.fl.slip") > last(r, "tire.rl.slip")   # the front leads: more slip
    # driving resistance only: the net tractive force vanishes at steady state
    assert abs(last(r, "force.x")) < 1e-3


@pytest.mark.parametrize("mode,steering", [("fourWheel", -250.0), ("twoWheel", -450.0),
                                           ("fourWheel", 100.0)])
def test_initial_values_are_eq_33(tractor_fmu, mode, steering):
    """beta and omega at t = 0 equal eqs. (31)-(33) from the tire angles, V = v_n."""
    speed = 1.3
    s = Slave(tractor_fmu)
    s.start(steeringWheelAngle=steering * DEG, nominalSpeed=speed, steeringMode=MODE[mode])
    names = ["speed", "sideSlipAngle", "yawRate"] + [f"tire.{w}.steerAngle" for w in WHEELS]
    st, v = s.get(*names)
    assert st == OK
    lf, lr = 0.45 * 1.70, 0.55 * 1.70
    gamma_f = -(v["tire.fl.steerAngle"] + v["tire.fr.steerAngle"]) / 2.0
    gamma_r = -(v["tire.rl.steerAngle"] + v["tire.rr.steerAngle"]) / 2.0
    beta = math.atan((lf * math.tan(gamma_r) + lr * math.tan(gamma_f)) / (lf + lr))
    omega = speed * (math.tan(gamma_f) * math.cos(beta) - math.sin(beta)) / lf
    assert v["speed"] == speed
    assert v["sideSlipAngle"] == pytest.approx(beta, rel=1e-14, abs=1e-16)
    assert v["yawRate"] == pytest.approx(omega, rel=1e-14, abs=1e-16)
    s.free()


def test_ackermann_tire_angles_share_one_turning_centre(tractor_fmu):
    """Each wheel's axle line passes through one point (assumption 7)."""
    s = Slave(tractor_fmu)
    s.start(steeringWheelAngle=-300 * DEG)
    st, v = s.get(*[f"tire.{w}.steerAngle" for w in WHEELS])
    lf, lr, t = 0.45 * 1.70, 0.55 * 1.70, 1.10
    pos = {"fl": (lf, t / 2), "fr": (lf, -t / 2), "rl": (-lr, t / 2), "rr": (-lr, -t / 2)}
    # axle line of a wheel at (x, y) with steer angle delta (clockwise): direction (sin d, cos d)
    def line(w):
        d = v[f"tire.{w}.steerAngle"]
        return np.array(pos[w]), np.array([math.sin(d), math.cos(d)])
    p0, d0 = line("fl")
    p1, d1 = line("rl")
    k = np.linalg.solve(np.column_stack([d0, -d1]), p1 - p0)
    centre = p0 + k[0] * d0
    for w in WHEELS:
        p, d = line(w)
        cross = (centre - p)[0] * d[1] - (centre - p)[1] * d[0]
        assert abs(cross) < 1e-9, w
    assert centre[1] > 0   # a left turn turns about a point on the left
    # 4WS beyond theta_c: rear tires opposite in phase to the front
    assert v["tire.rl.steerAngle"] > 0 and v["tire.fl.steerAngle"] < 0
    s.free()


# ---- a doStep of any length, tunable soil ------------------------------------------------

def test_one_long_step_equals_many_short_ones(tractor_fmu):
    a, b = Slave(tractor_fmu), Slave(tractor_fmu)
    for s in (a, b):
        s.start(steeringWheelAngle=-250 * DEG)
    assert a.do_step(0.0, 1.0) == OK
    t = 0.0
    for _ in range(100):
        assert b.do_step(t, 0.01) == OK
        t += 0.01
    names = ["speed", "sideSlipAngle", "yawRate", "position.x", "tire.rr.slip"]
    _, va = a.get(*names)
    _, vb = b.get(*names)
    for n in names:
        assert va[n] == pytest.approx(vb[n], rel=1e-12, abs=1e-15), n
    # an interval that is not a multiple of the internal step: 0.015 = 0.01 + 0.005
    assert a.do_step(1.0, 0.015) == OK
    _, v = a.get("speed")
    assert math.isfinite(v["speed"])
    a.free()
    b.free()


def test_tunable_soil_takes_effect_at_the_next_step(tractor_fmu):
    """Driving from the reference soil onto a softer one (lower cohesion) mid-run."""
    s = Slave(tractor_fmu)
    s.start(steeringWheelAngle=0.0, nominalSpeed=1.0)
    t = 0.0
    for _ in range(300):
        assert s.do_step(t, 0.01) == OK
        t += 0.01
    _, before = s.get("speed", "tire.rr.slip")
    assert s.set(soil__cohesion=1000.0) == OK
    for _ in range(300):
        assert s.do_step(t, 0.01) == OK
        t += 0.01
    _, after = s.get("speed", "tire.rr.slip")
    # weaker soil: more slip for the same rolling resistance, so a lower speed
    assert after["tire.rr.slip"] > before["tire.rr.slip"] + 0.01
    assert after["speed"] < before["speed"]
    # a fixed parameter cannot change now
    assert s.set(vehicle__mass=2500.0) == ERROR
    s.free()


# ---- bad input and extreme cases ---------------------------------------------------------

def step_n(slave, n, h=0.01, t0=0.0):
    worst, t = OK, t0
    for _ in range(n):
        worst = max(worst, slave.do_step(t, h))
        t += h
    return worst, t


def test_standstill_gives_warning_and_finite_outputs(tractor_fmu):
    s = Slave(tractor_fmu)
    s.start(steeringWheelAngle=-250 * DEG, nominalSpeed=0.0)   # warns at initialization
    worst, _ = step_n(s, 50)
    assert worst <= WARNING
    assert any("speed" in m.lower() or "nominalspeed" in m.lower() for m in s.logged(WARNING))
    st, bad = non_finite_outputs(s)
    assert st == OK and bad == []
    s.free()


def test_steering_beyond_lock_is_clamped_with_one_warning(tractor_fmu):
    s = Slave(tractor_fmu)
    s.start(steeringWheelAngle=-600 * DEG)   # the warning comes at initialization
    worst, _ = step_n(s, 20)
    assert worst == OK, "the episode was reported already; later steps are clean"
    lock_msgs = [m for m in s.logged(WARNING) if "lock" in m]
    assert len(lock_msgs) == 1, "logged once per episode, not every step"
    _, v = s.get("tire.fl.steerAngle")
    s2 = Slave(tractor_fmu)
    s2.start(steeringWheelAngle=-450 * DEG)
    step_n(s2, 20)
    _, v2 = s2.get("tire.fl.steerAngle")
    assert v["tire.fl.steerAngle"] == v2["tire.fl.steerAngle"]
    s.free()
    s2.free()


@pytest.mark.parametrize("ratio", [0.0, 1.0, -0.2, 1.5, float("nan")])
def test_inconsistent_cg_ratio_is_an_error(tractor_fmu, ratio):
    s = Slave(tractor_fmu)
    assert s.setup() == OK and s.enter_init() == OK
    st = s.set(vehicle__cgRatio=ratio)
    if st == OK:   # inside the declared range [0, 1]: refused at initialization
        assert s.exit_init() == ERROR
    else:
        assert st == ERROR
        assert s.exit_init() == OK   # the bad value was not taken
        _, v = s.get("vehicle.cgRatio")
        assert v["vehicle.cgRatio"] == 0.45
    assert s.logged(ERROR), "the reason is logged"
    s.free()


def test_nan_input_is_refused_and_state_kept(tractor_fmu):
    s = Slave(tractor_fmu)
    s.start(steeringWheelAngle=-250 * DEG)
    step_n(s, 10)
    _, before = s.get("steeringWheelAngle", "speed")
    assert s.set(steeringWheelAngle=float("nan")) == ERROR
    assert s.set(nominalSpeed=float("inf")) == ERROR
    _, after = s.get("steeringWheelAngle", "speed")
    assert after == before
    worst, _ = step_n(s, 10, t0=0.1)
    assert worst == OK
    st, bad = non_finite_outputs(s)
    assert st == OK and bad == []
    s.free()


def test_polynomial_soil_must_rise_with_sinkage(tractor_fmu):
    """The soil rules are the wheel's (soil_check): a zero polynomial is refused with a reason;
    a rising one is accepted and changes the sinkage."""
    s = Slave(tractor_fmu)
    assert s.setup() == OK and s.enter_init() == OK
    assert s.set(soil__sinkageModel=2) == OK        # checked at exitInitializationMode
    assert s.exit_init() == ERROR
    assert any("polynomial" in m and "soil.sinkageModel" in m for m in s.logged(ERROR))
    s.free()
    s = Slave(tractor_fmu)
    assert s.setup() == OK and s.enter_init() == OK
    assert s.set(soil__sinkageModel=2) == OK        # the law before its coefficients is fine
    # p(Z) = 2e6 Z + 1e7 Z^2 [Pa]: stiffer than the default Bekker soil at these sinkages
    assert s.set(soil__poly1=2e6, soil__poly2=1e7) == OK
    assert s.exit_init() == OK
    _, v = s.get("tire.rr.sinkage", "tire.fl.sinkage", "tire.rr.normalLoad", "tire.fl.normalLoad")
    # the static loads of initialization (no acceleration yet): m g l_f / L / 2 at the rear,
    # m g l_r / L / 2 at the front, and eq. (23) solved independently for the sinkage
    import independent as ind
    soil = ind.Soil(model=2, poly=[0.0, 2e6, 1e7, 0.0, 0.0, 0.0, 0.0])
    for w, W, r, b in (("rr", MASS * G * 0.45 / 2, 0.55, 0.28), ("fl", MASS * G * 0.55 / 2, 0.40, 0.20)):
        assert v[f"tire.{w}.normalLoad"] == pytest.approx(W, rel=1e-12)
        Z = r * (1.0 - math.cos(ind.entry_angle(W, r, b, soil)))
        # 1e-9: both sides solve the same scalar equation to ~1e-15 (brentq, Newton)
        assert v[f"tire.{w}.sinkage"] == pytest.approx(Z, rel=1e-9), w
    s.free()


@pytest.mark.parametrize("name", ["vehicle.wheelbase", "vehicle.yawInertia", "vehicle.mass"])
def test_denormal_size_is_refused_when_set(tractor_fmu, name):
    """5e-324 passes "> 0" but overflows the equations of motion: refused at once, with a
    reason, and the old value kept."""
    s = Slave(tractor_fmu)
    assert s.setup() == OK and s.enter_init() == OK
    _, before = s.get(name)
    assert s.set(**{name.replace(".", "__"): 5e-324}) == ERROR
    assert any(name in m for m in s.logged(ERROR))
    assert s.get(name)[1] == before
    assert s.exit_init() == OK
    s.free()
