"""The soil library (systems/soils/*.ssv, t4ws.soils): measured soils as SSP parameter sets.

1. Every set is a valid SSP 1.0 parameter-value file, names only soil.* variables that both
   FMUs (Tractor4WS, RigidWheelSoil) have as parameters of the same type, within their
   declared ranges, and carries its source, moisture content and plate-size note.
2. Its SI values are the values printed in the source (kept beside them in the file's
   annotation) converted: kN -> N, kPa -> Pa, deg -> rad. The default set is the FMUs' own
   default soil, start value for start value.
3. RigidWheelSoil accepts every set and solves its sinkage equation (23) with the set's
   Bekker law: W = (kc/b + kphi) Z^n 2 a_w b r theta1, Z = r (1 - cos theta1).
4. Tractor4WS accepts every set and reaches a steady reference turn (-250 deg, 1 m/s, 4WS),
   except on the sets where today's wheel law, discontinuous in slip at i = 0, makes the
   inner front wheel's slip cycle across zero: those are expected failures.
5. By name from Python: the sweep's ``soil=dry_sand`` gives the numbers of the set's values.
"""
from __future__ import annotations

import math

import pytest

from fmu_slave import OK, Slave
from t4ws import paths, soils
from t4ws.model_description import load_model_description
from t4ws.simulate import steady_turn
from t4ws.sweep import CaseError, run_case, run_sweep

SETS = soils.names()

#: The sets on which the reference turn does not settle today, and why.
NOT_SETTLING = {
    "dry_sand": "limit cycle: the inner front wheel's slip cycles across i = 0 (-0.0023 ... "
                "+0.0036), where the wheel law switches branch",
    "snow_harrison": "limit cycle: the inner front wheel's slip cycles across i = 0 (-0.0057 ... "
                     "+0.0066), where the wheel law switches branch",
}

#: The literature's soil kinds the library must cover.
KINDS = ("dry_sand", "sandy_loam", "clayey_soil", "heavy_clay", "snow")


def _fmu_parameters(xml_path):
    """name -> (type, min, max, start) of every parameter of a modelDescription.xml (an
    unbounded side is infinite)."""
    return {v.name: (v.kind, v.min, v.max, v.start)
            for v in load_model_description(xml_path)["variables"] if v.causality == "parameter"}


@pytest.fixture(scope="module")
def fmu_parameters():
    return {"Tractor4WS": _fmu_parameters(paths.REPO_ROOT / "modelDescription.xml"),
            "RigidWheelSoil": _fmu_parameters(paths.REPO_ROOT / "sources" / "models" /
                                              "RigidWheelSoil" / "modelDescription.xml")}


def test_the_library_covers_the_kinds_of_soil_asked_for():
    for kind in KINDS:
        assert any(name.startswith(kind) for name in SETS), f"no {kind} set in {SETS}"
    assert soils.DEFAULT in SETS


@pytest.mark.parametrize("name", SETS)
def test_set_is_valid_ssv_with_its_source(name):
    assert soils.validate(name) == []
    meta = soils.info(name)
    assert meta["name"] == name
    for key in ("title", "origin", "moistureContent", "plateSize", "reference"):
        assert meta.get(key), f"{name}: no {key} in its annotation"
    assert "Wong" in meta["reference"] and "Table 2.3" in meta["reference"]


@pytest.mark.parametrize("name", SETS)
def test_set_names_parameters_both_fmus_share_within_their_ranges(name, fmu_parameters):
    values = soils.load(name)
    assert set(values) == {"soil.sinkageModel", "soil.n", "soil.kc", "soil.kphi", "soil.cohesion",
                           "soil.frictionAngle", "soil.shearModulus"}
    for fmu, params in fmu_parameters.items():
        for var, value in values.items():
            assert var in params, f"{name}: {fmu} has no parameter {var}"
            kind, lo, hi, _ = params[var]
            assert kind == ("Integer" if isinstance(value, int) else "Real"), (name, fmu, var, kind)
            assert lo <= value <= hi, (name, fmu, var, value, lo, hi)


@pytest.mark.parametrize("name", SETS)
def test_si_values_are_the_printed_values_converted(name):
    values, printed = soils.load(name), soils.info(name)
    assert values["soil.sinkageModel"] == 1                     # bekker
    assert values["soil.n"] == float(printed["n"])
    assert values["soil.kc"] == pytest.approx(1e3 * float(printed["kc_kN"]), rel=1e-15)
    assert values["soil.kphi"] == pytest.approx(1e3 * float(printed["kphi_kN"]), rel=1e-15)
    assert values["soil.cohesion"] == pytest.approx(1e3 * float(printed["cohesion_kPa"]), rel=1e-15)
    assert values["soil.frictionAngle"] == pytest.approx(math.radians(float(printed["frictionAngle_deg"])),
                                                         rel=1e-15)
    assert values["soil.shearModulus"] == 0.035                 # the paper's K (section 3.3)


def test_default_set_is_both_fmus_default_soil(fmu_parameters):
    values = soils.load(soils.DEFAULT)
    for fmu, params in fmu_parameters.items():
        for var, value in values.items():
            assert params[var][3] == value, (fmu, var, params[var][3], value)


@pytest.mark.parametrize("name", SETS)
def test_rigid_wheel_accepts_the_set_and_solves_eq_23_with_it(name, rigid_wheel_fmu):
    values = soils.load(name)
    W = 5000.0                                     # about a tractor wheel's static load, N
    s = Slave(rigid_wheel_fmu)
    try:
        assert s.setup() == OK
        assert s.set(**{k.replace(".", "__"): v for k, v in values.items()},
                     normalLoad=W, slip=0.2, sideSlipAngle=0.0) == OK
        assert s.enter_init() == OK and s.exit_init() == OK, s.logged()
        assert s.do_step(0.0, 0.01) == OK, s.logged()
        st, o = s.get("sinkage", "entryAngle", "tractiveForce", "lateralForce", "torque",
                      "tire.radius", "tire.width", "soil.rutRecovery")
        assert st == OK
    finally:
        s.free()
    assert all(math.isfinite(v) for v in o.values()), o
    r, b, aw, th1, Z = (o["tire.radius"], o["tire.width"], o["soil.rutRecovery"], o["entryAngle"],
                        o["sinkage"])
    assert 0.0 < Z < r and Z == pytest.approx(r * (1.0 - math.cos(th1)), rel=1e-12)
    pressure = (values["soil.kc"] / b + values["soil.kphi"]) * Z ** values["soil.n"]   # Bekker
    assert pressure * 2.0 * aw * b * r * th1 == pytest.approx(W, rel=1e-9)            # eq. (23)
    assert o["tractiveForce"] > 0.0            # a driven wheel at 20 % slip pulls on every set


@pytest.mark.parametrize("name", SETS)
def test_tractor_accepts_the_set_and_reaches_a_steady_turn(name):
    ss = steady_turn(-250.0, 1.0, "fourWheel", duration=10.0, parameters=soils.load(name))
    print(f"{name}: {ss['reason']}, V {ss.get('V', math.nan):.4f} m/s, beta "
          f"{ss.get('beta_deg', math.nan):.3f} deg, omega {ss.get('omega_deg_s', math.nan):.3f} deg/s, "
          f"max |dV/dt| {ss.get('max_dV', math.nan):.1e}, front sinkage "
          f"{ss.get('tire.fl.sinkage', math.nan):.4f} m, warnings {ss.get('warnings')}")
    assert not ss["reason"].startswith("simulation error"), ss["reason"]   # accepted, no NaN
    # a left turn, moving; V may exceed v_n = 1 m/s (snow_sweden: 1.244 m/s, the wheels buried to
    # 0.96 r push forward at slip -0.33), paid by the drive: docs/vehicle_motion.md section 7,
    # fmu_test/test_speed_above_nominal.py
    assert ss["omega"] > 0.0 and 0.3 < ss["V"] < 1.5
    if name in NOT_SETTLING and not ss["reached"]:
        pytest.xfail(f"{name}: {ss['reason']}: {NOT_SETTLING[name]}")
    assert ss["reached"], f"{name}: {ss['reason']} (max |dV/dt| {ss['max_dV']:.2e})"


def test_sweep_takes_a_soil_by_name():
    cases = [{"soil": "heavy_clay_25", "duration": 4.0},
             {"soil": "heavy_clay_25", "soil.cohesion": 50e3, "duration": 4.0},
             {"soil": "no_such_soil", "duration": 4.0}]
    # an unknown set is a mistake caught before the first case runs ...
    with pytest.raises(CaseError, match=r"no soil set 'no_such_soil'.*\(case 3\)"):
        run_sweep(cases, workers=1, progress=False)
    # ... or, unchecked, the failure of its own row
    rows = run_sweep(cases, workers=1, progress=False, check=False)
    direct = steady_turn(-250.0, 1.0, "fourWheel", duration=4.0, parameters=soils.load("heavy_clay_25"))
    assert rows[0]["soil"] == "heavy_clay_25" and rows[0]["soil.kc"] == 12700.0
    assert rows[0]["V"] == direct["V"] and rows[0]["omega"] == direct["omega"]
    assert rows[1]["soil.cohesion"] == 50e3 and rows[1]["V"] != direct["V"]   # a key over the set
    assert not rows[2]["reached"] and "no soil set 'no_such_soil'" in rows[2]["reason"]
    assert run_case({"soil": "heavy_clay_25", "duration": 4.0})["V"] == direct["V"]
