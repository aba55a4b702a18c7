"""The Implement FMU on its own: ASABE D497 draft by hand, direction, standstill, bad
parameters, interface and fmpy validation.

D497 (ASAE D497.4, eq. 8): D = F_i [A + B S + C S^2] w d, S in km/h, w in m, d in cm; the
force on the tractor is -D v/|v| (exactly D497 from draft.smoothingSpeed up, faded to 0 below).
"""
from __future__ import annotations

import math

import pytest

from fmu_slave import ERROR, OK, WARNING, Slave
from t4ws.model_description import load_model_description

#: docs/variables.md, "The implement FMU": name -> causality (none may be renamed).
INTERFACE = {
    "hitch.velocityX": "input", "hitch.velocityY": "input",
    "hitch.forceX": "output", "hitch.forceY": "output", "draft": "output",
    "draft.A": "parameter", "draft.B": "parameter", "draft.C": "parameter",
    "draft.soilFactor": "parameter", "draft.width": "parameter", "draft.depth": "parameter",
}

#: The defaults: single-gang disk harrow, secondary tillage, fine soil (ASAE D497.4 Table 1).
DEFAULTS = {"draft.A": 86.0, "draft.B": 4.5, "draft.C": 0.0, "draft.soilFactor": 1.0,
            "draft.width": 1.5, "draft.depth": 0.05}


def d497(speed_mps, A, B, C, F, w, d):
    """D497 by hand: d in m at the FMU, in cm in the standard's formula."""
    S = 3.6 * speed_mps
    return F * (A + B * S + C * S * S) * w * (100.0 * d)


@pytest.fixture
def implement(implement_fmu):
    """An Implement instance in stepComplete (caller sets parameters via its own start)."""
    slaves = []

    def make(**values):
        s = Slave(implement_fmu, instance_name=f"implement{len(slaves)}")
        slaves.append(s)
        s.start(**values)
        return s

    yield make
    for s in slaves:
        s.terminate()
        s.free()


def force_at(slave, vx, vy):
    assert slave.set(hitch__velocityX=vx, hitch__velocityY=vy) == OK
    st, out = slave.get("hitch.forceX", "hitch.forceY", "draft", "power")
    assert st == OK
    return out


# ------------------------------------------------------------------------------ interface

def test_interface_names_and_flags(implement_fmu):
    md = load_model_description(implement_fmu)
    variables = md["by_name"]
    for name, causality in INTERFACE.items():
        assert name in variables, f"{name} missing"
        assert variables[name].causality == causality
    for name, v in variables.items():
        if v.kind == "Real" and name != "draft.soilFactor":
            assert v.unit, f"{name} has no unit"
    assert md["identifier"] == "Implement"
    for name, value in DEFAULTS.items():
        assert variables[name].start == value


# ------------------------------------------------------------------------------ D497 draft

@pytest.mark.parametrize("speed", [0.41, 0.91, 1.0, 1.92, 3.0])
def test_default_draft_matches_d497_by_hand(implement, speed):
    s = implement()
    out = force_at(s, speed, 0.0)
    want = d497(speed, *DEFAULTS.values())
    assert out["draft"] == pytest.approx(want, rel=1e-14)
    assert out["hitch.forceX"] == pytest.approx(-want, rel=1e-14)
    assert out["hitch.forceY"] == 0.0
    assert out["power"] == pytest.approx(want * speed, rel=1e-14)


def test_default_is_a_light_implement(implement):
    """766.5 N at 1 m/s: well inside the 1-3 kN the tractor's four wheels give on this soil."""
    out = force_at(implement(), 1.0, 0.0)
    assert out["draft"] == pytest.approx((86.0 + 4.5 * 3.6) * 1.5 * 5.0, rel=1e-14)
    assert 500.0 < out["draft"] < 1000.0


@pytest.mark.parametrize("params", [
    dict(A=652.0, B=0.0, C=5.1, F=0.7, w=0.9, d=0.15),    # moldboard plow, medium soil
    dict(A=46.0, B=2.8, C=0.0, F=0.85, w=7.0, d=0.08),     # field cultivator, 7 tools
    dict(A=600.0, B=0.0, C=0.0, F=1.0, w=1.2, d=0.01),     # spike-tooth harrow (no depth term)
    dict(A=10.0, B=-1.0, C=0.05, F=1.0, w=1.0, d=0.01),    # B < 0 but A + B S + C S^2 > 0
])
@pytest.mark.parametrize("speed", [0.5, 1.5, 2.5])
def test_other_coefficients_match_d497_by_hand(implement, params, speed):
    s = implement(draft__A=params["A"], draft__B=params["B"], draft__C=params["C"],
                  draft__soilFactor=params["F"], draft__width=params["w"], draft__depth=params["d"])
    out = force_at(s, speed, 0.0)
    assert out["draft"] == pytest.approx(d497(speed, *params.values()), rel=1e-13)


# ------------------------------------------------------------------------------ direction

@pytest.mark.parametrize("angle_deg", [0, 30, 90, 135, 180, -60, -150])
def test_force_opposes_the_hitch_velocity(implement, angle_deg):
    s = implement()
    v = 1.3
    vx, vy = v * math.cos(math.radians(angle_deg)), v * math.sin(math.radians(angle_deg))
    out = force_at(s, vx, vy)
    fx, fy, D = out["hitch.forceX"], out["hitch.forceY"], out["draft"]
    assert D == pytest.approx(d497(v, *DEFAULTS.values()), rel=1e-13)
    assert math.hypot(fx, fy) == pytest.approx(D, rel=1e-13)
    assert fx * vx + fy * vy == pytest.approx(-D * v, rel=1e-13)   # antiparallel
    assert abs(fx * vy - fy * vx) <= 1e-10 * D * v                   # no sideways component


def test_standstill_gives_a_finite_zero_force(implement):
    out = force_at(implement(), 0.0, 0.0)
    assert all(math.isfinite(x) for x in out.values())
    assert out["hitch.forceX"] == 0.0 and out["hitch.forceY"] == 0.0 and out["draft"] == 0.0


def test_force_is_smooth_and_monotone_through_standstill(implement):
    """No chatter: the force is a continuous, non-increasing function of vx across 0, bounded
    by the D497 draft, and equal to it from the smoothing speed (0.1 m/s) up."""
    s = implement()
    vs = [k * 0.005 for k in range(-40, 41)]
    fx = [force_at(s, v, 0.0)["hitch.forceX"] for v in vs]
    assert all(math.isfinite(f) for f in fx)
    assert all(b <= a for a, b in zip(fx, fx[1:]))
    d0 = d497(0.0, *DEFAULTS.values())
    slope_bound = 2.0 * d497(0.2, *DEFAULTS.values()) / 0.1
    assert max(abs(b - a) for a, b in zip(fx, fx[1:])) <= slope_bound * 0.005 * 1.0001
    assert abs(fx[40]) == 0.0 and abs(fx[41]) < d0 and abs(fx[39]) < d0
    assert fx[-1] == pytest.approx(-d497(0.2, *DEFAULTS.values()), rel=1e-14)
    assert fx[0] == pytest.approx(d497(0.2, *DEFAULTS.values()), rel=1e-14)


def test_raised_implement_has_no_force(implement):
    s = implement(draft__engaged=False)
    out = force_at(s, 1.0, 0.2)
    assert out["hitch.forceX"] == 0.0 and out["hitch.forceY"] == 0.0 and out["draft"] == 0.0


def test_doStep_keeps_following_the_inputs(implement):
    s = implement()
    for k, v in enumerate([1.0, 0.5, 2.0]):
        assert s.set(hitch__velocityX=v) == OK
        assert s.do_step(k * 0.01, 0.01) == OK
        st, out = s.get("hitch.forceX")
        assert st == OK and out["hitch.forceX"] == pytest.approx(-d497(v, *DEFAULTS.values()))


# ------------------------------------------------------------------------------ bad parameters

BAD = [
    ("draft.width", -1.0), ("draft.depth", -2.0), ("draft.soilFactor", -0.1),
    ("draft.A", -5.0), ("draft.C", -0.5), ("draft.smoothingSpeed", 0.0),
    ("draft.smoothingSpeed", -1.0), ("draft.A", float("nan")), ("draft.B", float("inf")),
]


@pytest.mark.parametrize("name,value", BAD)
def test_bad_parameter_is_rejected_before_initialization(implement_fmu, name, value):
    s = Slave(implement_fmu)
    try:
        assert s.setup() == OK
        assert s.enter_init() == OK
        s.clear_log()
        assert s.set(**{name.replace(".", "__"): value}) == ERROR
        assert s.logged(ERROR), "the rejection must be logged with its reason"
        assert s.exit_init() <= WARNING        # the old (default) values were kept
    finally:
        s.free()


@pytest.mark.parametrize("name,value", BAD)
def test_bad_tunable_parameter_is_rejected_between_steps(implement, name, value):
    s = implement()
    s.clear_log()
    assert s.set(**{name.replace(".", "__"): value}) == ERROR
    assert s.logged(ERROR)
    out = force_at(s, 1.0, 0.0)              # still the default implement
    assert out["draft"] == pytest.approx(766.5, rel=1e-14)


def test_negative_draft_polynomial_is_rejected_with_reason(implement):
    s = implement()
    s.clear_log()
    # A + B S + C S^2 < 0 near S = 10: a cross-variable rule, checked at the next doStep
    # (any set order works), which is refused with the instance unchanged
    assert s.set(draft__B=-20.0, draft__C=1.0) == OK
    assert s.do_step(0.0, 0.1) == ERROR
    text = " ".join(s.logged(ERROR))
    assert all(n in text for n in ("draft.A", "draft.B", "draft.C")), text
    assert s.set(draft__B=4.5, draft__C=0.0) == OK
    assert s.do_step(0.0, 0.1) == OK


def test_fmu_state_round_trip(implement):
    s = implement(draft__width=2.0)
    st, state = s.get_state()
    assert st == OK
    st, data = s.serialize(state)
    assert st == OK
    assert s.set(draft__width=3.0) == OK
    st, restored = s.deserialize(data)
    assert st == OK and s.set_state(restored) == OK
    out = force_at(s, 1.0, 0.0)
    assert out["draft"] == pytest.approx(d497(1.0, 86.0, 4.5, 0.0, 1.0, 2.0, 0.05), rel=1e-14)
    s.free_state(state)
    s.free_state(restored)
