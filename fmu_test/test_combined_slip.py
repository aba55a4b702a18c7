"""Combined slip through the RigidWheelSoil FMU (docs/wheel_soil_laws.md section 4):
wheel.combinedSlip = paper (the paper's independent tangential and lateral shear, eqs. (13)-(14))
or resultant (one shear stress along the resultant shear displacement), the Mohr-Coulomb
capacity of the contact, and side slip up to 90 deg (a wheel sliding sideways).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from fmu_slave import ERROR, OK
from soils import SOILS

DEG = math.pi / 180.0
OUT = ("thrust", "tractiveForce", "lateralForce", "torque", "longitudinalShearForce",
       "contactNormalForce", "shearCapacity")


class Rig:
    def __init__(self, slave, **params):
        self.s, self.t = slave, 0.0
        slave.start(0.0, None, **params)

    def __call__(self, **inputs):
        assert self.s.set(**inputs) <= OK
        assert self.s.do_step(self.t, 0.1) == OK, self.s.logged()
        self.t += 0.1
        return self.s.get(*OUT)[1]


def worst_capacity_ratio(rig):
    """max |(Fx, S)| / (c A + N tan phi) over slip -1..1, alpha 0..90 deg, W 2, 5, 8 kN."""
    worst = 0.0
    for W in (2000.0, 5000.0, 8000.0):
        for i in np.linspace(-1.0, 1.0, 21):
            for a in np.linspace(0.0, 90.0, 19):
                o = rig(normalLoad=W, slip=float(i), sideSlipAngle=float(a * DEG))
                worst = max(worst, math.hypot(o["longitudinalShearForce"], o["lateralForce"])
                            / o["shearCapacity"])
    return worst


@pytest.mark.parametrize("soil", list(SOILS))
def test_resultant_shear_within_mohr_coulomb_capacity(wheel, soil):
    """resultant: the resultant horizontal shear force stays within the capacity (1 % slack)."""
    assert worst_capacity_ratio(Rig(wheel, wheel__combinedSlip=2, **SOILS[soil])) <= 1.01


@pytest.mark.parametrize("soil", ["default", "dry sand"])
def test_paper_shear_exceeds_the_capacity(wheel, soil):
    """paper: independent shear in two directions exceeds the capacity at large side slip
    (what the resultant option is for)."""
    assert worst_capacity_ratio(Rig(wheel, **SOILS[soil])) > 1.2


def worst_jump(f, floor):
    d = np.abs(np.diff(f))
    nb = np.maximum(d[:-2], d[2:])
    return float(np.max(d[1:-1] / (4.0 * nb + floor)))


@pytest.mark.parametrize("mode", [1, 2])
@pytest.mark.parametrize("soil", list(SOILS))
def test_lateral_force_continuous_up_to_90_deg(wheel, soil, mode):
    """Either setting: S(alpha) on 0..90 deg by 0.1 deg has no step larger than 4x its
    neighbours' (the slip-continuity criterion), is nonzero up to 90 deg and grows in
    magnitude towards full mobilisation."""
    rig = Rig(wheel, wheel__combinedSlip=mode, **SOILS[soil])
    alphas = np.linspace(0.0, 90.0, 901)
    for i in (-0.3, 0.1, 0.9):
        S = np.array([rig(normalLoad=5000.0, slip=i, sideSlipAngle=float(a * DEG))["lateralForce"]
                      for a in alphas])
        assert worst_jump(S, 1e-6 * np.max(np.abs(S))) < 1.0, (soil, mode, i)
        assert S[-1] < 0.0 and abs(S[-1]) >= 0.95 * np.max(np.abs(S)), (soil, mode, i)
        assert abs(S[-2] - S[-1]) < 0.01 * abs(S[-1])


def test_sliding_sideways_keeps_its_lateral_force(wheel):
    """alpha = 89.8 deg on the default wheel and soil: S within 1 % of its value at 90 deg and
    beyond its value at 85 deg (no clamp that holds or zeroes it)."""
    rig = Rig(wheel)
    s85, s898, s90 = (rig(sideSlipAngle=a * DEG)["lateralForce"] for a in (85.0, 89.8, 90.0))
    assert s90 < s898 < s85 < 0.0
    assert s898 == pytest.approx(s90, rel=0.01)


def test_thrust_falls_with_side_slip_under_resultant(wheel):
    """resultant: at a driving slip the thrust and torque fall steadily with side slip (the
    shear turns towards the side); paper: they do not depend on it."""
    rig = Rig(wheel, wheel__combinedSlip=2)
    H = [rig(slip=0.2, sideSlipAngle=a * DEG)["thrust"] for a in (0.0, 10.0, 30.0, 60.0, 85.0)]
    assert all(np.diff(H) < 0.0) and H[-1] < 0.25 * H[0]
    wheel.reset()
    rig = Rig(wheel, wheel__combinedSlip=1)
    Hp = [rig(slip=0.2, sideSlipAngle=a * DEG)["thrust"] for a in (0.0, 30.0, 85.0)]
    assert Hp[0] == Hp[1] == Hp[2] == H[0]


@pytest.mark.parametrize("soil", ["default", "dry sand"])
def test_resultant_equals_paper_without_side_slip(wheel, soil):
    """alpha = 0: both settings give the same bits (eq. (4) on |j_t|)."""
    out = {}
    for mode in (1, 2):
        rig = Rig(wheel, wheel__combinedSlip=mode, **SOILS[soil])
        out[mode] = [rig(slip=i, sideSlipAngle=0.0) for i in (-0.5, 0.0, 0.3)]
        wheel.reset()
    assert out[1] == out[2]


def test_capacity_outputs_are_consistent(wheel):
    """shearCapacity = c A + N tan phi with A = r b (theta1 - theta2); the lateral force of the
    capacity pass is the lateralForce output."""
    rig = Rig(wheel, wheel__combinedSlip=2)
    o = rig(slip=0.2, sideSlipAngle=0.3)
    th = wheel.get("entryAngle", "exitAngle")[1]
    A = 0.55 * 0.28 * (th["entryAngle"] - th["exitAngle"])
    assert o["shearCapacity"] == pytest.approx(4140.0 * A + o["contactNormalForce"]
                                               * math.tan(13.0 * DEG), rel=1e-9)


@pytest.mark.parametrize("name", ["wheel.combinedSlip", "wheel.brakedStress"])
def test_bad_option_is_rejected_by_name(wheel, name):
    """Out of its range: refused when set (or at the end of initialization), with the variable,
    the value and the range in the message."""
    wheel.setup()
    wheel.clear_log()
    assert wheel.enter_init() == OK
    status = wheel.set(**{name.replace(".", "__"): 3})
    if status != ERROR:
        assert wheel.exit_init() == ERROR
    text = " ".join(wheel.logged())
    for w in (name, "3", "[1, 2]"):
        assert w in text, text
