"""V above the nominal speed is not energy from nowhere (docs/vehicle_motion.md section 7).

At a steady turn the vehicle's power balance is zero, so every watt the wheels dissipate comes
from the drive. Per wheel, from the FMU's outputs: the drive's power P_in = T V_c / r
(V_c = V_f / (1 - i), eq. (27)), the power the soil's forces deliver to the vehicle
P_veh = F V_f + S V_l (V_f, V_l: the wheel centre's velocity along and across the wheel plane,
eq. (24)), and the dissipation D = P_in - P_veh, which a soil cannot make negative.
"""
import math

import pytest

from t4ws import soils
from t4ws.simulate import steady_turn

# default tractor geometry (docs/variables.md): cgRatio 0.45, wheelbase 1.70 m, treads 1.10 m
LF, LR, HALF_TREAD = 0.45 * 1.70, 0.55 * 1.70, 0.55
POS = {"fl": (LF, HALF_TREAD), "fr": (LF, -HALF_TREAD),
       "rl": (-LR, HALF_TREAD), "rr": (-LR, -HALF_TREAD)}
RADIUS = {"fl": 0.40, "fr": 0.40, "rl": 0.55, "rr": 0.55}


def wheel_powers(ss):
    V, beta, omega = ss["V"], ss["beta"], ss["omega"]
    out = {}
    for w, (x, y) in POS.items():
        d = ss[f"tire.{w}.steerAngle"]
        vx, vy = V * math.cos(beta) - omega * y, V * math.sin(beta) + omega * x
        vf = vx * math.cos(d) - vy * math.sin(d)
        vl = vx * math.sin(d) + vy * math.cos(d)
        vc = vf / (1.0 - ss[f"tire.{w}.slip"])
        p_in = ss[f"tire.{w}.torque"] * vc / RADIUS[w]
        p_veh = ss[f"tire.{w}.tractiveForce"] * vf + ss[f"tire.{w}.lateralForce"] * vl
        out[w] = (p_in, p_veh)
    return out


@pytest.mark.parametrize("case", [
    dict(angle=-150, speed=0.41, parameters={"soil.shearModulus": 0.003}),
    dict(angle=-250, speed=1.0, parameters="snow_sweden"),
])
def test_speed_above_nominal_is_paid_by_the_drive(case):
    pars = case["parameters"]
    if isinstance(pars, str):
        pars = soils.load(pars)
    ss = steady_turn(case["angle"], case["speed"], "fourWheel", duration=20, parameters=pars)
    assert ss["reached"], ss["reason"]
    assert ss["V"] > case["speed"]            # the case: faster than v_n
    powers = wheel_powers(ss)
    total_veh = sum(p for _, p in powers.values())
    total_in = sum(p for p, _ in powers.values())
    # steady state: the forces' power on the vehicle balances (it is F . v of the CG + M omega)
    assert abs(total_veh) < 1e-6 * total_in
    for w, (p_in, p_veh) in powers.items():
        assert p_in > 0.0, w                   # every wheel is driven
        assert p_in - p_veh > 0.0, (w, p_in, p_veh)   # and dissipates
