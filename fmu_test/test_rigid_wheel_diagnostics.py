"""Every output of RigidWheelSoil, the diagnostics too (sinkage, entryAngle, exitAngle,
transitionAngle, thrust, rollingResistance, tractiveForce, lateralForce, torque), against the
independent wheel law (independent.py) at braking slips: from -0.0005 down to the input's
declared minimum -50, under both slip laws and both stress models, with and without the
Lyasko slip sinkage.

Braking under the continuous law (eq. (6) for every slip) has three kinds of contact, and the
transition angle (where the shear turns from forward to backward) is reported differently in
each (docs/wheel_soil_laws.md):

- *all backward*: theta1 <= acos(1/(1 - i)) (large braking slips): j_t < 0 over the whole
  contact; transitionAngle = theta1;
- *sign change*: j_t changes sign inside the contact; transitionAngle is the front zero
  (twice, on a long contact: a_w = 1, theta2 = -theta1, where the rear zero is a kink of
  the shear stress the C splits its quadrature at);
- *all forward*: theta1 > acos(1/(1 - i)) and no zero (small braking slips on a deep
  contact): the shear does not change sign; transitionAngle = theta1 (not 0).

Under `wheel.slipLaw = paper` the transition angle at i < 0 is eq. (7)'s, inside (0, theta1)
for small braking slips and held at theta1 for large ones. Each test asserts that its grid
holds every one of these kinds (classified from the independent side), so a grid that drifts
away from one of them fails instead of passing vacuously.

Bands as in test_wheel_law_independent.py (measured there): angles and sinkage 1e-11
relative (2e-8 where the sinkage is Wong-Reece's root), forces and torque 1e-6, relative to
|expected| + 1e-3 W.
"""
from __future__ import annotations

import itertools
import math

import pytest

import independent as ind
import turn_check as tc
from fmu_slave import WARNING, Slave

R, B = 0.55, 0.28
SOILS = {
    "continuous": {},
    # a_w = 1 (its declared max): theta2 = -theta1, a contact long enough behind the bottom
    # dead centre for j_t to change sign twice (once in front of -acos(1/(1 - i)), once behind)
    "continuous-rut-recovery-1": {"soil.rutRecovery": 1.0},
    "paper-law": {"wheel.slipLaw": 2},
    "wong-reece": {"wheel.stressModel": 2},
    "wong-reece-paper-law": {"wheel.stressModel": 2, "wheel.slipLaw": 2},
    "lyasko": {"wheel.slipSinkage": 2},
    "wong-reece-lyasko": {"wheel.stressModel": 2, "wheel.slipSinkage": 2},
    "polynomial": {"soil.sinkageModel": 2, "soil.poly1": 2e6, "soil.poly2": 1e7},
}
SLOW = {"wong-reece", "wong-reece-paper-law", "wong-reece-lyasko"}   # a root per point
LOADS = (300.0, 3000.0, 9000.0, 20000.0)
SLIPS = (-0.0005, -0.002, -0.01, -0.03, -0.05, -0.1, -0.3, -1.0, -5.0, -50.0)
ALPHAS = (0.0, 0.2)
OUT = {"sinkage": "Z", "entryAngle": "theta1", "exitAngle": "theta2",
       "transitionAngle": "theta0", "thrust": "H", "rollingResistance": "R",
       "tractiveForce": "F", "lateralForce": "S", "torque": "T"}
ANGLES = ("sinkage", "entryAngle", "exitAngle", "transitionAngle")


def stiffness(want: dict, i: float, soil: ind.Soil) -> float:
    """r (1 - i) (theta1 - theta2) / K: the span of eq. (6)'s |j| over the contact in units
    of K. Beyond STIFF the mobilisation 1 - exp(-|j|/K) rises within a thin layer behind
    theta1 that the C's fixed Gauss nodes do not resolve (the stiff regime of
    test_wheel_law_independent.py): measured on this grid, the forces agree to 1e-8 up to a
    span of 25 and to 1.5e-3 at slip -50 (span 150-570), hence 3e-3 there. The angles and the
    sinkage keep their tight band, but where they are Wong-Reece's root of the vertical
    equilibrium (an integral of the same stiff mobilisation): there 1e-4 (measured 5.6e-6 at
    slip -50, 20 kN)."""
    return R * (1.0 - i) * (want["theta1"] - want["theta2"]) / soil.K


STIFF = 30.0


def contact_kind(want: dict, i: float, soil: ind.Soil) -> str:
    """The kind of braking contact, from the independent side only."""
    th1, th2, q = want["theta1"], want["theta2"], 1.0 - i
    if soil.slip_law == 2:
        return "eq7-at-theta1" if want["theta0"] == th1 else "eq7-inside"
    zeros = ind._jt_zeros(th1, th2, q)
    if len(zeros) > 1:
        return "two-sign-changes"
    if zeros:
        return "sign-change"
    return "all-backward" if th1 <= math.acos(1.0 / q) else "all-forward"


KINDS = {1: {"all-backward", "sign-change", "all-forward"}, 2: {"eq7-inside", "eq7-at-theta1"}}


@pytest.mark.parametrize("soil", sorted(SOILS))
def test_every_output_at_braking_slips_is_the_independent_wheel_law(rigid_wheel_fmu, soil):
    params = {"tire.radius": R, "tire.width": B, **SOILS[soil]}
    s = Slave(rigid_wheel_fmu)
    s.start(**{k.replace(".", "__"): v for k, v in params.items()})
    sp = ind.Soil.from_params(ind.params_with(**SOILS[soil]))
    loads = (3000.0, 20000.0) if soil in SLOW else LOADS
    slips = (-0.0005, -0.01, -0.05, -0.1, -1.0, -50.0) if soil in SLOW else SLIPS
    wr_solve = sp.stress_model == 2 and sp.slip_sinkage == 1
    bad, kinds, n = [], set(), 0
    try:
        for W, i, a in itertools.product(loads, slips, ALPHAS):
            assert s.set(normalLoad=W, slip=i, sideSlipAngle=a) <= WARNING
            st, got = s.get(*OUT)
            assert st <= WARNING, s.logged()
            want = ind.wheel(W, i, a, R, B, sp)
            kind = contact_kind(want, i, sp)
            kinds.add(kind)
            stiff = stiffness(want, i, sp) > STIFF
            for name, key in OUT.items():
                rel = (((1e-4 if stiff else tc.REL_WR_SINKAGE) if wr_solve else 1e-11)
                       if name in ANGLES else 3e-3 if stiff else 1e-6)
                band = rel * (abs(want[key]) + 1e-3 * W)
                n += 1
                if not (math.isfinite(got[name]) and abs(got[name] - want[key]) <= band):
                    bad.append(f"W={W} i={i} alpha={a} [{kind}] {name}: got {got[name]!r}, "
                               f"want {want[key]!r}")
            # where the shear does not change sign (or eq. (7) is held at theta1) the C
            # reports theta1 itself as the transition angle
            if kind in ("all-backward", "all-forward", "eq7-at-theta1"):
                if got["transitionAngle"] != got["entryAngle"]:
                    bad.append(f"W={W} i={i} [{kind}]: transitionAngle "
                               f"{got['transitionAngle']!r} is not entryAngle {got['entryAngle']!r}")
            elif kind == "eq7-inside":
                if not 0.0 < got["transitionAngle"] < got["entryAngle"]:
                    bad.append(f"W={W} i={i} [{kind}]: transitionAngle outside (0, theta1)")
    finally:
        s.free()
    assert n == len(loads) * len(slips) * len(ALPHAS) * len(OUT)
    need = KINDS[sp.slip_law] | ({"two-sign-changes"} if sp.aw == 1.0 else set())
    assert kinds >= need, f"{soil}: the grid misses {need - kinds}"
    assert not bad, f"{len(bad)} of {n}:\n" + "\n".join(bad[:200])


def test_the_slip_input_at_its_declared_bounds_is_the_wheel_law(rigid_wheel_fmu):
    """slip = -50 and slip = 1 (the declared min and max, the physics' clamp) are taken as they
    are: no clamp warning, every output the independent law's at that slip."""
    s = Slave(rigid_wheel_fmu)
    s.start()
    sp = ind.Soil()
    try:
        for i in (-50.0, 1.0):
            s.clear_log()
            assert s.set(normalLoad=5000.0, slip=i, sideSlipAngle=0.1) == 0, s.logged()
            st, got = s.get(*OUT)
            assert st == 0, s.logged()
            want = ind.wheel(5000.0, i, 0.1, R, B, sp)
            stiff = stiffness(want, i, sp) > STIFF
            for name, key in OUT.items():
                rel = 1e-11 if name in ANGLES else 3e-3 if stiff else 1e-6
                assert abs(got[name] - want[key]) <= rel * (abs(want[key]) + 5.0), \
                    (i, name, got[name], want[key])
    finally:
        s.free()
