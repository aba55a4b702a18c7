"""Stop, start, shuttle and stall (docs/vehicle_motion.md, "Standstill and V = 0"): a resting
tractor with locked axles obeys friction bounded by its locked-wheel capacity, its outputs and
loads come from the accelerations it has, the forces are continuous through V = 0 (the
largest one-step change halves with the step), a stalled tractor settles, and a wheel
dragged against its rotation takes the law's spin-in-place limit."""
from __future__ import annotations

import numpy as np
import pytest

from fmu_slave import Slave

G = 9.80665
MASS = 1900.0
MG = MASS * G
WHEELBASE, CG_RATIO, HITCH_HEIGHT = 1.70, 0.45, 0.40
WHEELS = ("fl", "fr", "rl", "rr")
FORCES = ["force.x", "force.y", "moment.z"] + [
    f"tire.{w}.{q}" for w in WHEELS for q in ("tractiveForce", "thrust", "lateralForce")]
OUT = ["speed", "acceleration.x", "yawRate"] + FORCES + [f"tire.{w}.normalLoad" for w in WHEELS] \
    + [f"tire.{w}.slip" for w in WHEELS]


def run(fmu, T, h, schedule=None, **values):
    """Outputs before the first step and after every step (dict name -> array)."""
    s = Slave(fmu)
    v = {"nominalSpeed": 1.0, "steeringWheelAngle": 0.0, "solver.stepSize": h}
    v.update({k.replace("__", "."): x for k, x in values.items()})
    s.start(**v)
    rows = {n: [] for n in OUT}
    n = int(round(T / h))
    for k in range(n + 1):
        _, o = s.get(*OUT)
        for q in OUT:
            rows[q].append(o[q])
        if k == n:
            break
        if schedule and schedule(k * h):
            s.set(**schedule(k * h))
        s.do_step(k * h, h)
    s.free()
    return {q: np.array(x) for q, x in rows.items()}


def locked_capacity(fmu, pull):
    """The locked wheels' resistance when the pull moves the tractor off: at rest, the
    force sum is the pull minus the capacity (eq. (S4))."""
    r = run(fmu, 0.0, 0.01, nominalSpeed=0.0, hitch__forceX=pull)
    return abs(pull - r["force.x"][0])


def test_a_resting_tractor_under_half_its_locked_capacity_stays_at_rest(tractor_fmu):
    C = locked_capacity(tractor_fmu, -20000.0)
    assert 5000.0 < C < 9000.0, C
    pull = -0.5 * C
    r = run(tractor_fmu, 3.0, 0.01, nominalSpeed=0.0, hitch__forceX=pull)
    assert np.abs(r["speed"]).max() < 1e-6
    assert np.abs(r["acceleration.x"]).max() < 1e-6
    assert np.abs(r["force.x"]).max() < 1e-6
    # static loads plus the hitch moment only (docs/model.md section 7 with a_x = 0)
    dW = -pull * HITCH_HEIGHT / WHEELBASE
    front = 0.5 * (MG * (1 - CG_RATIO) - dW)
    rear = 0.5 * (MG * CG_RATIO + dW)
    for w, W in (("fl", front), ("fr", front), ("rl", rear), ("rr", rear)):
        assert r[f"tire.{w}.normalLoad"][-1] == pytest.approx(W, rel=1e-9)
    # the wheels carry the pull as reactions
    total = sum(r[f"tire.{w}.tractiveForce"][-1] for w in WHEELS)
    assert total == pytest.approx(-pull, rel=1e-9)


def test_a_resting_tractor_under_twice_its_locked_capacity_moves_off_continuously(tractor_fmu):
    C = locked_capacity(tractor_fmu, -20000.0)
    pull = -2.0 * C
    h = 0.01
    r = run(tractor_fmu, 2.0, h, nominalSpeed=0.0, hitch__forceX=pull)
    V = r["speed"]
    assert V[0] == 0.0 and V[-1] < -1.0
    assert np.all(np.diff(V) < 0.0)              # moves off at once, never held
    # continuous: V changes by at most a_max h per step, and the acceleration at rest is the
    # pull minus the capacity, not the full pull
    assert r["acceleration.x"][0] == pytest.approx((pull + C) / MASS, rel=0.05)
    assert np.abs(np.diff(V)).max() < 1.2 * abs(pull) / MASS * h
    a = r["acceleration.x"]
    assert np.abs(np.diff(a)).max() < 0.05 * G


@pytest.mark.parametrize("draft", (0.0, -1500.0), ids=("no draft", "draft 1.5 kN"))
def test_a_shuttle_shift_has_forces_continuous_in_time(tractor_fmu, draft):
    """+1 -> -1 m/s nominal speed at t = 1 s: after the shift step (an input jump) the largest
    one-step change of any force halves (at least) with the step."""
    jumps = []
    for h in (0.01, 0.005, 0.0025):
        r = run(tractor_fmu, 4.0, h, schedule=lambda t: {"nominalSpeed": -1.0}
                if abs(t - 1.0) < 1e-9 else None, hitch__forceX=draft)
        k0 = int(round(1.0 / h)) + 1
        assert r["speed"][-1] < -0.5                  # it does reverse
        jumps.append(max(np.abs(np.diff(r[q][k0:])).max() for q in FORCES))
    assert jumps[1] <= 0.5 * jumps[0] * 1.05, jumps
    assert jumps[2] <= 0.5 * jumps[1] * 1.05, jumps
    assert jumps[0] < 0.05 * MG, jumps


@pytest.mark.parametrize("h", (0.01, 0.001))
def test_a_stalled_tractor_settles(tractor_fmu, h):
    """Driven at 1 m/s against a pull of 0.2 m g (beyond the traction at spin): after the
    transient every force and acceleration.x change by less than 1 % of m g per step."""
    r = run(tractor_fmu, 8.0, h, hitch__forceX=-0.2 * MG)
    k0 = int(round(6.0 / h))
    for q in FORCES:
        assert np.abs(np.diff(r[q][k0:])).max() < 0.01 * MG, q
    assert np.abs(np.diff(r["acceleration.x"][k0:])).max() * MASS < 0.01 * MG
    assert abs(r["speed"][-1]) < 0.1                  # stalled: the wheels spin
    assert all(r[f"tire.{w}.slip"][-1] > 0.9 for w in WHEELS)


def test_a_wheel_dragged_against_its_rotation_takes_the_spin_in_place_limit(tractor_fmu):
    """Driven forward, dragged backward by 30 kN: the slip is the law's spin-in-place limit
    i = 1 (not the mirror image's locked wheel at i = -50), and the thrust of a wheel that
    spins in place is what it keeps while dragged back (one law through V_f = 0)."""
    r = run(tractor_fmu, 3.0, 0.001, hitch__forceX=-30000.0)
    back = r["speed"] < -0.2
    assert back.any()
    for w in WHEELS:
        assert np.all(r[f"tire.{w}.slip"][back] == 1.0), w
        # through V = 0 (spin in place) the thrust and the tractive force move by a small
        # part of the wheel load per step (the mirror gave a jump of hundreds of N)
        k = int(np.argmax(r["speed"] < 0.0))
        W = r[f"tire.{w}.normalLoad"][k]
        for q in ("thrust", "tractiveForce"):
            x = r[f"tire.{w}.{q}"]
            assert abs(x[k + 1] - x[k - 1]) < 0.05 * W, (w, q, x[k - 1:k + 2])


@pytest.mark.parametrize("state,expect", [(1, "paper"), (2, "straight"), (3, "rest")])
def test_the_start_state_is_the_users_choice(tractor_fmu, state, expect):
    """initialState: the paper's steady start (eqs. (31)-(33), the default), straight ahead
    at the nominal speed, or at rest; from rest the driven tractor moves off."""
    s = Slave(tractor_fmu)
    s.start(nominalSpeed=1.5, steeringWheelAngle=-250.0 * np.pi / 180.0, initialState=state)
    _, o = s.get("speed", "sideSlipAngle", "yawRate")
    for k in range(100):
        s.do_step(k * 0.01, 0.01)
    _, o1 = s.get("speed", "yawRate")
    s.free()
    if expect == "paper":
        assert o["speed"] == 1.5 and o["sideSlipAngle"] > 0.1 and o["yawRate"] > 0.1
    else:
        assert o["sideSlipAngle"] == 0.0 and o["yawRate"] == 0.0
        assert o["speed"] == (1.5 if expect == "straight" else 0.0)
    assert o1["speed"] > 0.5 and o1["yawRate"] > 0.1     # it turns left either way


def test_a_start_state_out_of_range_is_refused_with_its_name(tractor_fmu):
    s = Slave(tractor_fmu)
    with pytest.raises(Exception):
        s.start(initialState=4)
    text = " ".join(s.logged())
    s.free()
    assert "initialState" in text


@pytest.mark.parametrize("aw,warned", [(0.7, True), (0.5, False)])
def test_wong_reece_with_a_non_standard_rut_recovery_is_said_at_initialisation(
        tractor_fmu, aw, warned):
    s = Slave(tractor_fmu)
    s.start(**{"wheel.stressModel": 2, "soil.rutRecovery": aw})
    notes = [m for m in s.logged() if "rutRecovery" in m]
    for k in range(3):
        s.do_step(k * 0.01, 0.01)
    later = [m for m in s.logged() if "rutRecovery" in m]
    s.free()
    assert len(notes) == (1 if warned else 0), notes
    assert later == notes                                    # once, at initialisation
    if warned:
        assert "0.7" in notes[0] and "0.5" in notes[0]
