"""The four soils of the wheel-law checks (docs/wheel_soil_laws.md section 1), as RigidWheelSoil
parameters: the default, the default with K = 3 mm, and dry sand and heavy clay (25 % moisture)
from Wong, Theory of Ground Vehicles, the table of Bekker soil values (LLL data); K of the sand
as the Wong-Reece peer's, K of the clay (the table gives none) chosen as 1 cm.
"""
import math

DEG = math.pi / 180.0

SOILS = {
    "default": {},
    "default K = 3 mm": {"soil__shearModulus": 0.003},
    "dry sand": {"soil__cohesion": 1040.0, "soil__frictionAngle": 28.0 * DEG, "soil__n": 1.1,
                 "soil__kc": 990.0, "soil__kphi": 1528430.0, "soil__shearModulus": 0.025},
    "heavy clay": {"soil__cohesion": 68950.0, "soil__frictionAngle": 34.0 * DEG,
                   "soil__n": 0.13, "soil__kc": 12700.0, "soil__kphi": 1555950.0,
                   "soil__shearModulus": 0.01},
}
