"""The vehicle's motion, the one home of these scenarios: a differential that finds true
roots or falls back to equal torque (and says so), motion in any direction (reverse gear,
dragged backward, side slip through +-180 deg), kinetic energy that never grows without
drive, lift-off of a wheel or an axle with loads that still sum to m g.
docs/vehicle_motion.md has the rules.

Everything goes through the built Tractor4WS FMU (fmu_slave.Slave), as a user drives it; the
reverse and lift-off runs also check every output at every step against independent
expectations (turn_check.py, as the turns of test_turn_outputs.py).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import independent as ind
import turn_check as tc
from fmu_helpers import non_finite_outputs
from fmu_slave import OK, WARNING, Slave, status_of

DEG = math.pi / 180.0
G = 9.80665
MASS = 1900.0            # vehicle.mass (default)
YAW_INERTIA = 1500.0     # vehicle.yawInertia (default)
RADIUS_FRONT = 0.40      # tire.front.radius (default)
RADIUS_REAR = 0.55
WHEELS = ("fl", "fr", "rl", "rr")
MODE = {"twoWheel": 1, "fourWheel": 2}
#: A nearly frictionless soil (soil.frictionAngle must be > 0): c = 0 and the smallest friction
#: angle the FMU declares (0.01 rad)
WEAK_SOIL = {"soil.cohesion": 0.0, "soil.frictionAngle": 0.01}


def start(fmu, steering_deg, speed, mode="fourWheel", **params):
    s = Slave(fmu)
    values = {"steeringWheelAngle": steering_deg * DEG, "nominalSpeed": speed,
              "steeringMode": MODE[mode]}
    values.update({k.replace("__", "."): v for k, v in params.items()})
    s.start(**values)
    return s


def record(s, names, duration, h=0.01, t0=0.0):
    """Outputs before the first step and after every step: dict name -> array (Booleans as
    0.0 / 1.0)."""
    rows = {n: [] for n in names}
    reals = [n for n in names if s.var[n].type == "Real"]
    bools = [n for n in names if s.var[n].type == "Boolean"]
    t = t0
    for k in range(int(round(duration / h)) + 1):
        _, v = s.get(*reals)
        if bools:
            v.update(zip(bools, s.fmu.getBoolean([s.vr[n] for n in bools])))
        for n in names:
            rows[n].append(float(v[n]))
        if k * h < duration - 1e-12:
            s.do_step(t, h)
            t += h
    return {n: np.array(x) for n, x in rows.items()}


def kinetic_energy(r):
    return 0.5 * MASS * r["speed"] ** 2 + 0.5 * YAW_INERTIA * r["yawRate"] ** 2


def power(r):
    """Power of all forces on the rigid body: F . v_CG + M_z omega (vehicle axes; eqs. (1)-(3))."""
    V, b = r["speed"], r["sideSlipAngle"]
    return (r["force.x"] * V * np.cos(b) + r["force.y"] * V * np.sin(b)
            + r["moment.z"] * r["yawRate"])


# ---- the differential: equal thrust, or the equal-torque fallback -----------------------

AXLES = (("fl", "fr", RADIUS_FRONT), ("rl", "rr", RADIUS_REAR))
LOADS = [f"tire.{w}.{q}" for w in WHEELS for q in ("thrust", "normalLoad", "slip")]


def test_equal_thrust_is_a_true_root_or_the_axle_says_it_fell_back(tractor_fmu):
    """K = 3 mm (the paper's measured soil), 4WS -350 deg at 1.92 m/s. The
    wheel law jumps at i = 0 (thrust 172 -> 534 N); the front slip crossed zero every 6 steps
    and the solve took the jump as the root (H_l != H_r). Now every step either has
    |H_l - H_r| <= 1e-6 W on each axle, or the fallback flag is set."""
    s = start(tractor_fmu, -350.0, 1.92, **{"soil.shearModulus": 0.003})
    r = record(s, LOADS + ["status.equalTorqueFallback"], 10.0)
    s.free()
    bad = []
    for left, right, _ in AXLES:
        dH = np.abs(r[f"tire.{left}.thrust"] - r[f"tire.{right}.thrust"])
        W = 0.5 * (r[f"tire.{left}.normalLoad"] + r[f"tire.{right}.normalLoad"])
        wrong = (dH > 1e-6 * W) & (r["status.equalTorqueFallback"] < 0.5)
        if np.any(wrong):
            k = int(np.argmax(wrong))
            bad.append(f"{left}/{right}: {int(np.sum(wrong))} steps, first at step {k}: "
                       f"H {r[f'tire.{left}.thrust'][k]:.3f}/{r[f'tire.{right}.thrust'][k]:.3f} N, "
                       f"slips {r[f'tire.{left}.slip'][k]:.3g}/{r[f'tire.{right}.slip'][k]:.3g}")
    assert not bad, "equal thrust taken at a jump, no fallback flagged: " + "; ".join(bad)

def _fallback_kind(k, v, flags, l, r):
    """How the axle l/r met the differential at step k (outputs v, flags equalTorqueFallback and
    slipSaturated): None (equal thrusts, or the root on H's jump at i = 0), "equal torque"
    (the fallback's rule T_l = T_r) or "domain end" (no equal-torque root either), each
    asserted to be flagged."""
    # the slip solve's residual band: 1e-8 (|X_l| + |X_r|) (driveline.h), 10x margin
    band = lambda q: 1e-7 * (abs(v[f"tire.{l}.{q}"]) + abs(v[f"tire.{r}.{q}"])) + 1e-9
    if abs(v[f"tire.{l}.thrust"] - v[f"tire.{r}.thrust"]) <= band("thrust"):
        return None                           # the paper's rule held on this axle
    if min(abs(v[f"tire.{l}.slip"]), abs(v[f"tire.{r}.slip"])) < 1e-6:
        return None                           # the root on H's jump at i = 0 (section 5):
                                              # test_rear_axle_alone_... checks that bracket
    assert flags[0], f"step {k}: axle {l}/{r} has unequal thrusts, no fallback flagged"
    dT = abs(v[f"tire.{l}.torque"] - v[f"tire.{r}.torque"])
    if dT <= band("torque"):
        return "equal torque"
    # no equal-torque root either (docs/model.md §5): a slip at the domain end, and the step
    # says so: a rim spinning in place (i = 1), a wheel dragged against its rotation
    # (V_c > 0, V_f < 0), which takes the law's spin-in-place limit i = 1, or a locked wheel
    # sliding (i = -50) (docs/vehicle_motion.md §2)
    assert flags[1], f"step {k}: axle {l}/{r}: torques {dT:g} N m apart, not saturated"
    ends = [w for w in (l, r) if v[f"tire.{w}.slip"] == pytest.approx(1.0, abs=1e-9)
            or v[f"tire.{w}.slip"] == -50.0]
    assert ends, f"step {k}: axle {l}/{r}: no slip at the end of the range"
    for w in ends:
        if v[f"tire.{w}.slip"] == -50.0:
            # that wheel really travels backward: eq. (24) from the CG motion
            g = ind.geometry(ind.DEFAULTS)
            _, vf = ind.wheel_kinematics(v["speed"], v["sideSlipAngle"], v["yawRate"],
                                         g["x"][w], g["y"][w], v[f"tire.{w}.steerAngle"])
            assert vf < 0.0, f"step {k}: {w} at slip -50 while rolling forward"
    return "domain end"


@pytest.mark.parametrize("slip_law", (1, 2), ids=("continuous", "paper"))
def test_no_thrust_root_falls_back_to_equal_torque(tractor_fmu, slip_law):
    """Tight 4WS turn from the kinematic start: pushed wheels, equal-thrust rule without root.
    Under the paper's slip law the rear thrust jumps at i = 0 and the refused jump leaves the
    axle to equal torque (equal torques asserted); under both laws the inner front wheel is
    later dragged against its rotation (slip at the end of the range). The fallback is
    logged once per episode, the outputs stay finite."""
    from fmpy.fmi2 import fmi2Boolean, fmi2ValueReference
    s = Slave(tractor_fmu)
    s.start(steeringWheelAngle=-450 * DEG, nominalSpeed=3.0, wheel__slipLaw=slip_law)
    flag_vr = (fmi2ValueReference * 2)(s.vr["status.equalTorqueFallback"],
                                       s.vr["status.slipSaturated"])
    names = [f"tire.{w}.{q}" for w in WHEELS for q in ("thrust", "torque", "slip", "steerAngle")]
    names += ["speed", "sideSlipAngle", "yawRate"]
    kinds = []
    for k in range(100):
        assert s.do_step(k * 0.01, 0.01) <= WARNING
        flags = (fmi2Boolean * 2)()
        assert status_of(s.fmu.fmi2GetBoolean, s.c, flag_vr, 2, flags) == OK
        _, v = s.get(*names)
        kinds += [_fallback_kind(k, v, flags, l, r) for l, r in (("fl", "fr"), ("rl", "rr"))]
    equal_torque, at_domain_end = kinds.count("equal torque"), kinds.count("domain end")
    assert at_domain_end > 0, "no axle left the equal-thrust rule at the end of the range"
    if slip_law == 2:
        assert equal_torque > 0, "the paper's jump at i = 0 left no axle to equal torque"
    print(f"fallback steps: {equal_torque} with equal torques, {at_domain_end} at the domain end")
    msgs = [m for m in s.logged(WARNING) if "equal torque" in m]
    st, bad = non_finite_outputs(s)
    assert bad == []
    if not msgs:
        pytest.fail("expected the equal-torque fallback to be logged in a -450 deg, 3 m/s 4WS turn")
    # 8 episodes (front and rear): besides the spin at 0.8 s, the start transient's rear slips
    # cross the wheel law's jump at i = 0 (t = 0.03-0.56 s), which is refused as a root
    assert len(msgs) <= 8, "the fallback is logged once per episode, not every step"
    s.free()


def test_rear_axle_alone_in_the_equal_torque_fallback_is_flagged(tractor_fmu):
    """4WS -350 deg at 3 m/s with a rear gain of 0.6 and the CG forward (cgRatio 0.3), under the
    paper's slip law (wheel.slipLaw = paper: the thrust jumps at i = 0): the rear wheels'
    equal-thrust residual changes sign only across that jump, which is refused as a root
    (docs/vehicle_motion.md §1), while the front keeps a true root. Those steps must raise
    status.equalTorqueFallback, and the rear torques are then equal (the fallback's rule)
    while the rear thrusts are not. (Under the default continuous law this turn has true
    roots on both axles: no fallback.)"""
    over = {"steering.rearGain": 0.6, "vehicle.cgRatio": 0.3, "wheel.slipLaw": 2}
    r = tc.record(tractor_fmu, over, -350 * DEG, 3.0, 60)

    def apart(k, l, rgt, q, rel, floor=1e-9):
        a, b = r[f"tire.{l}.{q}"][k], r[f"tire.{rgt}.{q}"][k]
        return abs(a - b) > rel * (abs(a) + abs(b)) + floor

    # a fallback's thrusts differ grossly (e.g. 0.14 vs 34.6 N); 1e-3 keeps the slip solve's
    # own stopping band (1e-8 of the residual, or a bracket of 1e-10 in u) out of it
    rear_only = [k for k in range(len(r["time"]))
                 if apart(k, "rl", "rr", "thrust", 1e-3) and not apart(k, "fl", "fr", "thrust", 1e-3)
                 and min(abs(r["tire.rl.slip"][k]), abs(r["tire.rr.slip"][k])) > 1e-6]
    assert len(rear_only) >= 3, "the case no longer puts the rear axle alone in the fallback"
    for k in rear_only:
        assert r["fallback"][k] == 1.0, f"step {k}: rear axle by equal torque, flag not set"
        # equal torque to the solve's band: 1e-8 of the residual, or a bracket of ~1e-10 in u
        # times dT/du ~ 1e4 N m, i.e. ~1e-6 N m (these torques are as small as 0.01 N m)
        assert not apart(k, "rl", "rr", "torque", 1e-6, 1e-5), f"step {k}: rear torques differ"


# ---- any direction: reverse gear, dragged backward ---------------------------------------

KIN = ["speed", "sideSlipAngle", "yawRate", "turningRadius", "turningCentre.x",
       "turningCentre.y", "position.x", "position.y", "heading"]


def test_reverse_gear_starts_as_the_kinematic_mirror_of_the_forward_turn(tractor_fmu):
    """Eq. (33) in reverse: same side slip angle and turning centre, yaw rate and speed negated:
    rigid-body kinematics of the same steering with the velocity reversed."""
    for mode in MODE:
        got = {}
        for v in (1.0, -1.0):
            s = start(tractor_fmu, -250.0, v, mode)
            _, got[v] = s.get(*KIN)
            s.free()
        f, b = got[1.0], got[-1.0]
        assert b["speed"] == pytest.approx(-f["speed"], rel=1e-12)
        assert b["yawRate"] == pytest.approx(-f["yawRate"], rel=1e-12)
        assert b["sideSlipAngle"] == pytest.approx(f["sideSlipAngle"], rel=1e-12, abs=1e-15)
        for k in ("turningRadius", "turningCentre.x", "turningCentre.y"):
            assert b[k] == pytest.approx(f[k], rel=1e-12, abs=1e-12), (mode, k)


@pytest.mark.parametrize("mode", list(MODE))
def test_reverse_turn_runs_backward_around_a_centre_on_the_steered_side(tractor_fmu, mode):
    """A left steer (theta_sw < 0) in reverse: the tractor backs around a centre on its left
    (y_c > 0), its heading turns clockwise (omega < 0), and the CG path is a circle about the
    reported turning centre (eqs. (36)-(37) in ground axes) of the reported radius."""
    s = start(tractor_fmu, -250.0, -1.0, mode)
    r = record(s, KIN + ["status.slipSaturated"], 20.0)
    s.free()
    last = slice(-100, None)          # the last second
    assert np.all(r["speed"][last] < 0.0), "moves backward"
    assert np.all(r["yawRate"][last] < 0.0), "heading turns clockwise when backing a left steer"
    assert np.all(r["turningCentre.y"][last] > 0.0), "centre on the left (the steered side)"
    psi = r["heading"]
    xc = r["position.x"] + r["turningCentre.x"] * np.cos(psi) - r["turningCentre.y"] * np.sin(psi)
    yc = r["position.y"] + r["turningCentre.x"] * np.sin(psi) + r["turningCentre.y"] * np.cos(psi)
    # steady: the ground-frame centre stands still, the CG keeps the radius from it
    assert np.ptp(xc[last]) < 1e-3 and np.ptp(yc[last]) < 1e-3
    dist = np.hypot(r["position.x"] - xc, r["position.y"] - yc)
    assert np.allclose(dist[last], r["turningRadius"][last], rtol=1e-6)
    # backing travels the circle the other way round: the CG's angle about the centre turns
    # clockwise, like the heading
    ang = np.unwrap(np.arctan2(r["position.y"] - yc[-1], r["position.x"] - xc[-1]))
    assert ang[-1] - ang[-100] < 0.0
    assert not np.any(r["status.slipSaturated"][last] > 0.5)


def test_reverse_turn_of_a_fore_aft_symmetric_tractor_is_the_mirror_of_its_forward_turn(
        tractor_fmu):
    """A tractor that is its own fore-aft mirror image (cgRatio 0.5, equal tires and treads,
    roll shared equally, lead ratio 1, 4WS whose rear mean angle is minus the front's:
    rearGain 1, phaseChangeAngle 75 deg, at -150 deg). Its reverse turn is then the forward
    turn reflected in x -> -x: V and omega change sign, and so do beta and the centre's x,
    the radius and the centre's y stay. Exact for rigid-body kinematics and a wheel law
    mapped by that symmetry; the old code clamped V >= 0 and had no reverse gear."""
    sym = {"vehicle.cgRatio": 0.5, "tire.rear.radius": 0.40, "tire.rear.width": 0.20,
           "vehicle.treadRear": 1.10, "vehicle.rollShareFront": 0.5,
           "steering.rearGain": 1.0, "steering.phaseChangeAngle": 75.0 * DEG,
           "driveline.leadRatio": 1.0}
    got = {}
    for v in (1.0, -1.0):
        s = start(tractor_fmu, -150.0, v, "fourWheel", **sym)
        r = record(s, KIN, 10.0)
        s.free()
        got[v] = {k: r[k][-1] for k in KIN}
    f, b = got[1.0], got[-1.0]
    assert f["speed"] > 0.5 and b["speed"] < -0.5
    assert b["speed"] == pytest.approx(-f["speed"], rel=1e-9)
    assert b["yawRate"] == pytest.approx(-f["yawRate"], rel=1e-9)
    assert b["sideSlipAngle"] == pytest.approx(-f["sideSlipAngle"], rel=1e-7, abs=1e-12)
    assert b["turningRadius"] == pytest.approx(f["turningRadius"], rel=1e-9)
    assert b["turningCentre.y"] == pytest.approx(f["turningCentre.y"], rel=1e-9)
    assert b["turningCentre.x"] == pytest.approx(-f["turningCentre.x"], rel=1e-7, abs=1e-9)


def test_a_pull_larger_than_the_traction_drags_the_tractor_backward(tractor_fmu):
    """Straight ahead, driven forward at 1 m/s, a rearward hitch pull of 30 kN (far beyond the
    traction): the tractor is dragged backward, not held at rest (it was held at V = 0)."""
    s = start(tractor_fmu, 0.0, 1.0, "fourWheel")
    s.set(**{"hitch.forceX": -30000.0})
    r = record(s, ["speed", "position.x", "force.x"], 5.0)
    s.free()
    assert r["speed"][-1] < -0.5, f"V = {r['speed'][-1]:.3f} m/s after 5 s"
    assert r["position.x"][-1] < -0.5
    # the wheels resist: their force (force.x minus the pull) points forward while dragged
    tires = r["force.x"] - (-30000.0)
    assert np.all(tires[r["speed"] < -0.01] > 0.0)


def test_a_pull_smaller_than_the_traction_does_not_drag_it_back(tractor_fmu):
    s = start(tractor_fmu, 0.0, 1.0, "fourWheel")
    s.set(**{"hitch.forceX": -1500.0})
    r = record(s, ["speed"], 5.0)
    s.free()
    assert r["speed"][-1] > 0.3


def test_reverse_gear_every_output_every_step(tractor_fmu):
    """Reverse gear (nominalSpeed -1 m/s, 4WS -250 deg, 1.5 s): eq. (25)'s axle speeds are
    negative and every wheel travels backward, so each is evaluated as its mirror image
    (docs/vehicle_motion.md §2: side slip atan2(V_l, |V_f|), H, R, F, T with their sign
    changed, S kept). Every output checked as forward, with the signed V in eq. (35), the
    path, the hitch and PTO and RAD = |V| / |omega|; the initial omega is the forward one
    negated (eqs. (31)-(33) with V = v_n)."""
    r = tc.record(tractor_fmu, {}, -250 * DEG, -1.0, 150)
    assert np.all(r["speed"] < 0.0), "the tractor backs"
    tc.check_run(r, {}, -250 * DEG, -1.0)
    fwd = ind.initial_state(ind.params_with(), -250 * DEG, 1.0)
    assert r["yawRate"][0] == pytest.approx(-fwd[2], rel=1e-12)
    assert r["sideSlipAngle"][0] == pytest.approx(fwd[1], rel=1e-12)


# ---- energy ------------------------------------------------------------------------------

#: wheel-centre positions of the default tractor (docs/model.md §1): x = l_f or -l_r, y = +-t/2
WHEEL_XY = {"fl": (0.45 * 1.70, 0.55), "fr": (0.45 * 1.70, -0.55),
            "rl": (-0.55 * 1.70, 0.55), "rr": (-0.55 * 1.70, -0.55)}
TIRE_FORCES = [f"tire.{w}.{q}" for w in WHEELS
               for q in ("steerAngle", "tractiveForce", "lateralForce")]


def wheel_power(r, w):
    """Power of wheel w's force at its centre: F V_f + S V_l (eq. (24) kinematics)."""
    x, y = WHEEL_XY[w]
    V, b, om = r["speed"], r["sideSlipAngle"], r["yawRate"]
    vx, vy = V * np.cos(b) - om * y, V * np.sin(b) + om * x
    d = r[f"tire.{w}.steerAngle"]
    v_long = vx * np.cos(d) - vy * np.sin(d)
    v_lat = vx * np.sin(d) + vy * np.cos(d)
    return r[f"tire.{w}.tractiveForce"] * v_long + r[f"tire.{w}.lateralForce"] * v_lat


def test_kinetic_energy_never_grows_without_drive_or_pull(tractor_fmu):
    """A sliding turn on a nearly frictionless soil: 4WS -450 deg, started at 3 m/s, then
    nominalSpeed = 0 (axles locked, no drive) and no hitch force. The side slip passes 90 deg
    (the tractor slides backward). The power of all forces never exceeds 0 and the kinetic
    energy (translation + yaw) never grows; on the old code the resisting forces drove the
    tractor backward and the energy rose from 13.4 kJ to 101 kJ in 20 s."""
    s = start(tractor_fmu, -450.0, 3.0, "fourWheel", **WEAK_SOIL)
    s.set(nominalSpeed=0.0)
    r = record(s, ["speed", "sideSlipAngle", "yawRate", "force.x", "force.y", "moment.z"]
               + TIRE_FORCES, 20.0)
    s.free()
    assert np.max(np.abs(r["sideSlipAngle"])) > 150 * DEG, "the case must slide past 90 deg"
    E = kinetic_energy(r)
    P = power(r)
    assert np.max(P) <= 1e-9 * np.max(np.abs(P)), f"power up to {np.max(P):.4g} W"
    for w in WHEELS:   # every wheel resists its own motion, whatever its direction
        Pw = wheel_power(r, w)
        assert np.max(Pw) <= 1e-9 * np.max(np.abs(P)), f"{w}: power up to {np.max(Pw):.4g} W"
    rise = np.diff(E)
    assert np.max(rise) <= 1e-12 * E[0], (f"kinetic energy grew by {np.max(rise):.4g} J at step "
                                         f"{int(np.argmax(rise))} (E0 = {E[0]:.1f} J)")
    assert E[-1] < 1e-3 * E[0]
    # the energy balance: the integrated power is the kinetic energy lost (eqs. (1)-(3))
    work = np.sum(0.5 * (P[1:] + P[:-1]) * 0.01)
    assert work == pytest.approx(E[-1] - E[0], rel=5e-3)


def test_energy_balance_of_a_driven_slide_on_a_frictionless_soil(tractor_fmu):
    """Driven at 3 m/s on the nearly frictionless soil the wheels cannot pass on the drive
    (shear stress ~ 0): the tractor must slow down, not be driven backward up to 4.3 m/s. It
    ends creeping at a few mm/s, where the little thrust of the spinning wheels balances the
    rolling resistance, which fades to 0 with the travel speed (docs/vehicle_motion.md,
    "Standstill and V = 0"): there the power is 0 up to rounding."""
    s = start(tractor_fmu, -450.0, 3.0, "fourWheel", **WEAK_SOIL)
    r = record(s, ["speed", "sideSlipAngle", "yawRate", "force.x", "force.y", "moment.z"], 20.0)
    s.free()
    E = kinetic_energy(r)
    P = power(r)
    assert np.max(P) <= 1e-12 * np.max(np.abs(P)), f"power up to {np.max(P):.4g} W"
    assert abs(r["speed"][-1]) < 0.01
    assert np.max(E) <= E[0] * (1 + 1e-12)
    assert np.max(np.abs(r["speed"])) <= 3.0


# ---- lift-off: a wheel, an axle ----------------------------------------------------------

@pytest.mark.parametrize("case", ["fast sharp turn, high CG", "lateral hitch force"])
def test_lifted_wheel_loads_still_sum_to_m_g(tractor_fmu, case):
    if case.startswith("fast"):
        s = start(tractor_fmu, -450.0, 3.0, "fourWheel", **{"vehicle.cgHeight": 3.0})
    else:
        s = start(tractor_fmu, -100.0, 1.0, "fourWheel")
        s.set(**{"hitch.forceY": -15000.0})
    names = [f"tire.{w}.normalLoad" for w in WHEELS] + ["status.wheelLiftOff"]
    r = record(s, names, 3.0)
    st, bad = non_finite_outputs(s)
    logged = [m for m in s.logged(WARNING) if "lifted off" in m]
    s.free()
    assert bad == []
    assert logged, "lift-off must be logged"
    W = np.array([r[f"tire.{w}.normalLoad"] for w in WHEELS])
    lifted = np.any(W <= 0.0, axis=0)
    assert np.any(lifted), "the case must lift a wheel"
    assert np.all(W >= 0.0)
    total = W.sum(axis=0)
    assert np.max(np.abs(total / (MASS * G) - 1.0)) <= 1e-9
    assert np.all(r["status.wheelLiftOff"][lifted] > 0.5), "the flag says so"


def test_lift_off_every_output_every_step(tractor_fmu):
    """A high CG (1.6 m) in a fast turn (4WS -250 deg, 3 m/s, 1.5 s): the inner wheels lift
    (docs/vehicle_motion.md §3). Every output is checked as in the other turns, with the loads
    of the lift-off rules (independent.normal_loads: the capped transfer leaves the inner
    wheel exactly 0 and its partner the whole axle load, the four summing to m g to 1e-12),
    status.wheelLiftOff equal to whether a rule acted, and a lifted wheel without forces."""
    over = {"vehicle.cgHeight": 1.6}
    r = tc.record(tractor_fmu, over, -250 * DEG, 3.0, 150)
    tc.check_run(r, over, -250 * DEG, 3.0)
    lifted = np.flatnonzero(r["liftoff"])
    assert len(lifted) >= 20, "the case no longer lifts a wheel"
    zero = [k for k in lifted if min(r[f"tire.{w}.normalLoad"][k] for w in ind.WHEELS) == 0.0]
    assert len(zero) >= 20, "lift-off flagged but no wheel carries exactly 0"


def test_axle_lift_off_under_a_high_pull_every_output(tractor_fmu):
    """A 20 kN rearward pull on a 1.2 m high hitch (4WS -100 deg, 1 m/s): the pitch moment
    takes more than the front axle's static load, so the front axle carries 0 and the rear
    the whole m g (docs/vehicle_motion.md §3, rule 1) at the start; every output checked over
    the 9 steps before the pull drags a wheel against its rotation. Not the transient: the
    deceleration of 11 m/s2 makes beta' ~ F / (m V) reach 35 1/s, where a 4th-order step of
    0.01 s is off the exact held-force solution by 6e-9 (step 1) to 6e-6 m/s (step 9), as
    classical RK4 is (measured): the transient band of 1e-9 is for the turns' slow dynamics."""
    over = {"hitch.height": 1.2}
    r = tc.record(tractor_fmu, over, -100 * DEG, 1.0, 9, fhx=-20000.0)
    tc.check_run(r, over, -100 * DEG, 1.0, fhx=-20000.0, transient=False)
    mg = ind.DEFAULTS["vehicle.mass"] * ind.G
    assert r["tire.fl.normalLoad"][0] == r["tire.fr.normalLoad"][0] == 0.0
    assert r["tire.rl.normalLoad"][0] + r["tire.rr.normalLoad"][0] == pytest.approx(mg, rel=1e-12)
