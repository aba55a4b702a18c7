"""The wheel-soil laws through the RigidWheelSoil FMU (docs/wheel_soil_laws.md):
continuity in slip (wheel.slipLaw), the Wong-Reece stress model against a public peer
(wheel.stressModel), slip sinkage (wheel.slipSinkage), and their parameters' validation.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from fmu_slave import ERROR, OK
from soils import SOILS
from t4ws.simulate import steady_turn

PEER_CSV = Path(__file__).parent / "reference" / "wong_reece_peer.csv"
DEG = math.pi / 180.0

QUANTITIES = ["thrust", "tractiveForce", "torque", "lateralForce"]


class Rig:
    """The FMU as a function: set inputs, step, read the outputs."""

    def __init__(self, slave, **params):
        self.s = slave
        self.t = 0.0
        slave.start(0.0, None, **params)

    def __call__(self, **inputs):
        assert self.s.set(**inputs) <= OK
        assert self.s.do_step(self.t, 0.1) == OK, self.s.logged()
        self.t += 0.1
        return self.s.get("sinkage", "entryAngle", "exitAngle", "rollingResistance",
                          *QUANTITIES)[1]


def worst_jump(f: np.ndarray, floor: float) -> tuple[float, int]:
    """Each step f[k+1] - f[k] against four times the larger neighbouring step (plus a
    round-off floor): > 1 is a jump the slopes on either side do not predict."""
    d = np.abs(np.diff(f))
    nb = np.maximum(d[:-2], d[2:])
    ratio = d[1:-1] / (4.0 * nb + floor)
    k = int(np.argmax(ratio))
    return float(ratio[k]), k + 1


def scan(rig, load, alpha, slips):
    rows = [rig(normalLoad=load, sideSlipAngle=alpha, slip=float(i)) for i in slips]
    out = {q: np.array([r[q] for r in rows]) for q in QUANTITIES}
    out["torque"] = out["torque"] / 0.55   # torque / r
    return out


COARSE = np.round(np.arange(-500, 901) * 1e-3, 12)   # [-0.5, 0.9] by 1e-3
FINE = np.arange(-100, 101) * 1e-7                    # +-1e-5 by 1e-7


def continuity(wheel, soil, extra):
    rig = Rig(wheel, **SOILS[soil], **extra)
    worst = (0.0, None)
    for load in (2000.0, 5000.0, 8000.0):
        for alpha in (0.0, 0.1, 0.3):
            for slips in (COARSE, FINE):
                res = scan(rig, load, alpha, slips)
                for q, f in res.items():
                    r, k = worst_jump(f, 1e-9 * load)
                    if r > worst[0]:
                        worst = (r, (q, load, alpha, float(slips[k]), f[k], f[k + 1]))
    return worst


@pytest.mark.parametrize("soil", list(SOILS))
def test_default_law_is_continuous_in_slip(wheel, soil):
    """Thrust, tractive force, torque/r and lateral force have no jump beyond what
    the neighbouring slopes predict, on four soils, 2-8 kN, side slip 0-0.3 rad, i over
    [-0.5, 0.9] by 1e-3 and around 0 by 1e-7 (the default wheel.slipLaw = continuous)."""
    ratio, where = continuity(wheel, soil, {})
    assert ratio <= 1.0, f"jump on {soil}: {where}"


@pytest.mark.parametrize("soil", ["default K = 3 mm", "dry sand"])
def test_the_papers_law_fails_the_same_scan(wheel, soil):
    """wheel.slipLaw = paper keeps eqs. (7)-(10) for i < 0: the scan finds its jump at 0."""
    ratio, where = continuity(wheel, soil, {"wheel__slipLaw": 2})
    assert ratio > 100.0
    assert abs(where[3]) < 1e-6, where   # at i = 0


def test_continuous_law_equals_the_paper_for_non_negative_slip(wheel):
    """For i >= 0 the two laws are the same formulas (eq. 6): bit for bit."""
    cont = Rig(wheel)
    a = [cont(slip=i, sideSlipAngle=al) for i in (0.0, 0.08, 0.3, 0.9) for al in (0.0, -0.1)]
    wheel.reset()
    paper = Rig(wheel, wheel__slipLaw=2)
    b = [paper(slip=i, sideSlipAngle=al) for i in (0.0, 0.08, 0.3, 0.9) for al in (0.0, -0.1)]
    assert a == b


def _peer_rows():
    with open(PEER_CSV, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("row", _peer_rows(), ids=lambda r: f"{r['soil']}-i{r['slip']}")
def test_wong_reece_matches_the_peer(wheel, row):
    """wheel.stressModel = wongReece against the public peer (theta2 = 0): sinkage, thrust,
    torque within 1 %, tractive force within 0.5 % of W."""
    rig = Rig(wheel, wheel__stressModel=2, soil__rutRecovery=0.5,
              soil__cohesion=float(row["cohesion_Pa"]),
              soil__frictionAngle=float(row["frictionAngle_deg"]) * DEG,
              soil__shearModulus=float(row["shearModulus_m"]), soil__kc=float(row["kc"]),
              soil__kphi=float(row["kphi"]), soil__n=float(row["n"]),
              wheel__maxStressC1=float(row["maxStressC1"]),
              wheel__maxStressC2=float(row["maxStressC2"]),
              tire__radius=float(row["radius_m"]), tire__width=float(row["width_m"]))
    W = float(row["normalLoad_N"])
    o = rig(normalLoad=W, slip=float(row["slip"]), sideSlipAngle=0.0)
    assert o["exitAngle"] == 0.0
    assert o["sinkage"] == pytest.approx(float(row["sinkage_m"]), rel=0.01)
    assert o["entryAngle"] == pytest.approx(float(row["entryAngle_rad"]), rel=0.01)
    assert o["thrust"] == pytest.approx(float(row["thrust_N"]), rel=0.01)
    assert o["torque"] == pytest.approx(float(row["torque_Nm"]), rel=0.01)
    assert abs(o["tractiveForce"] - float(row["tractiveForce_N"])) <= 0.005 * W


@pytest.mark.parametrize("law", [1, 2])
def test_wong_reece_polynomial_law_equals_bekker_when_it_is_the_same_law(wheel, law):
    """Both pressure-sinkage laws in the Wong-Reece model: p = k Z (poly1 = k) is Bekker n = 1."""
    k = 13190.0 / 0.28 + 692150.0
    a = Rig(wheel, wheel__stressModel=2, wheel__slipLaw=law, soil__n=1.0)
    ra = [a(slip=i, sideSlipAngle=0.05) for i in (-0.2, 0.0, 0.3)]
    wheel.reset()
    b = Rig(wheel, wheel__stressModel=2, wheel__slipLaw=law, soil__poly1=k, soil__sinkageModel=2)
    rb = [b(slip=i, sideSlipAngle=0.05) for i in (-0.2, 0.0, 0.3)]
    for x, y in zip(ra, rb):
        for q in x:
            assert y[q] == pytest.approx(x[q], rel=1e-9, abs=1e-9)


def test_wong_reece_sinks_deeper_than_the_static_sinkage(wheel):
    """The paper's static sinkage (average pressure, eqs. 22-23) is below the equilibrium one
    (by 38-45 % on clay and sand); the Wong-Reece sinkage also grows with slip."""
    paper = Rig(wheel)
    z_static = paper(slip=0.1)["sinkage"]
    wheel.reset()
    wr = Rig(wheel, wheel__stressModel=2)
    z = [wr(slip=i)["sinkage"] for i in (0.0, 0.1, 0.3, 0.6)]
    assert z[1] > 1.3 * z_static
    assert all(np.diff(z) > 0)


@pytest.mark.parametrize("model", [1, 2])
def test_lyasko_slip_sinkage(wheel, model):
    """wheel.slipSinkage = lyasko: Z = Z0 (1 + i)/(1 - 0.5 i) for i > 0, Z0 the zero-slip
    sinkage of the stress model; none below zero slip; the load stays carried."""
    rig = Rig(wheel, wheel__stressModel=model, wheel__slipSinkage=2)
    z0 = rig(slip=0.0)["sinkage"]
    for i in (0.1, 0.3, 0.6):
        assert rig(slip=i)["sinkage"] == pytest.approx(z0 * (1 + i) / (1 - 0.5 * i), rel=1e-12)
    assert rig(slip=-0.2)["sinkage"] == pytest.approx(z0, rel=1e-12)
    # a deeper rut at the same slip: more rolling resistance (and, on the longer contact, more
    # thrust: the net effect on the tractive force depends on the model, docs/wheel_soil_laws.md)
    ly = rig(slip=0.3)
    wheel.reset()
    plain = Rig(wheel, wheel__stressModel=model)(slip=0.3)
    assert ly["rollingResistance"] < plain["rollingResistance"] < 0.0
    assert ly["thrust"] > plain["thrust"]


def test_exit_angle_zero_is_accepted(wheel):
    """a_w = 0.5 (theta2 = 0) in both stress models."""
    for model in (1, 2):
        rig = Rig(wheel, soil__rutRecovery=0.5, wheel__stressModel=model)
        o = rig(slip=0.2)
        assert o["exitAngle"] == 0.0 and o["thrust"] > 0.0 and math.isfinite(o["torque"])
        wheel.reset()


@pytest.mark.parametrize("name,value,words", [
    ("wheel.slipLaw", 3, ["wheel.slipLaw", "3", "[1, 2]"]),
    ("wheel.stressModel", 0, ["wheel.stressModel", "0", "[1, 2]"]),
    ("wheel.slipSinkage", 5, ["wheel.slipSinkage", "5", "[1, 2]"]),
    ("wheel.maxStressC1", -0.1, ["wheel.maxStressC1", "-0.1", "[0, 0.67]"]),
    ("wheel.maxStressC2", 0.75, ["wheel.maxStressC2", "0.75", "[0, 0.56]"]),
])
def test_bad_law_parameters_are_rejected_by_name(wheel, name, value, words):
    """A single value out of its range is refused when set; a rule between values (c1 + c2 < 1)
    is checked once the set is complete, at the end of initialization (any set order works)."""
    wheel.setup()
    wheel.clear_log()
    assert wheel.enter_init() == OK
    status = wheel.set(**{name.replace(".", "__"): value})
    if status != ERROR:
        assert wheel.exit_init() == ERROR
    text = " ".join(wheel.logged())
    for w in words:
        assert w in text, text


# ---- the tractor: what the continuous law does to the differential ----------------------

@pytest.mark.parametrize("law,settles", [(1, True), (2, False)])
def test_tractor_turn_that_limit_cycles_under_the_papers_law_settles(tractor_fmu, law, settles):
    """4WS -350 deg at 1.92 m/s with the paper's measured K = 3 mm. Under the
    paper's law the front slip crosses zero every few steps and dV/dt swings (max |dV/dt| ~0.5
    m/s^2 in the last second of 30 s); under the continuous law (the default) the turn reaches
    a steady state with |dV/dt|, |dbeta/dt|, |domega/dt| < 1e-6 over the last second."""
    ss = steady_turn(-350.0, 1.92, "fourWheel", duration=30.0, fmu_path=tractor_fmu,
                     parameters={"soil.shearModulus": 0.003, "wheel.slipLaw": law}, tol=1e-6)
    assert ss["settled"] == settles, ss["reason"]
    if settles:
        assert max(ss["max_dV"], ss["max_dbeta"], ss["max_domega"]) < 1e-6
    else:
        assert ss["max_dV"] > 0.1
