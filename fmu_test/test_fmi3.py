"""The FMI 3.0 variants of the FMUs (build/fmi3/*.fmu, docs/fmi3.md).

- each validates with fmpy and describes the same variables as its FMI 2.0 twin (names,
  value references, causality, variability, units, starts, ranges; named choices as FMI 3.0
  Enumerations with the FMI 2.0 items), generated from the FMI 2.0 XML, so additions flow in;
- the reference turn (-250 deg, 1 m/s, 4WS and the 2WS twin), the wheel table and an
  implement run give bitwise the FMI 2.0 FMUs' outputs;
- FMU state get/set/serialize round trips are bitwise, foreign and corrupt states refused;
- the FMI 3 state machine: Reset, EnterStepMode / event mode refused with a reason, DoStep's
  eventHandlingNeeded / terminateSimulation / earlyReturn / lastSuccessfulTime, bad input,
  every error with a logged reason;
- a second FMI 3.0 master (ecos, the ecospy package) agrees bitwise with fmpy;
- the FMI 3 fuzz and threads driver (fmu_test/c/fmu3_stress.c) passes on each binary.
"""
from __future__ import annotations

import ctypes
import math
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import (FMU3Slave, fmi3Boolean, fmi3Float64, fmi3Int32, fmi3Int64,
                       fmi3ValueReference)
from fmpy.validation import validate_fmu

from conftest import ALL_FMUS, REGISTRY_DIR, REPO_ROOT, fmu_inputs, script_module
from fmu_helpers import source_fmu
from fmu_slave import OK, WARNING, status_of
from t4ws import paths, registry
from t4ws.choices import variable_choices

script_module("gen_vars")
gen_fmi3 = script_module("gen_fmi3")

#: Each FMU's FMI 2.0 modelDescription.xml (the registry add_fmu() writes).
FMI2_XML = {name: registry.xml(name, REGISTRY_DIR) for name in ALL_FMUS}
FMI3_DIR = Path(os.environ.get("T4WS_FMU_DIR", paths.BUILD_DIR)) / "fmi3"
FMI2_DIR = Path(os.environ.get("T4WS_FMU_DIR", paths.BUILD_DIR))


def fmi3_fmu(name: str) -> Path:
    path = FMI3_DIR / f"{name}.fmu"
    if not path.is_file():
        paths.ensure_built(name)   # `make` builds both versions
    assert path.is_file(), f"{path} not built by `make`"
    return path


def fmi2_fmu(name: str) -> Path:
    path = FMI2_DIR / f"{name}.fmu"
    if not path.is_file():
        paths.ensure_built(name)
    return path


# ------------------------------------------------------------------ description

@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmi3_fmu_validates_with_fmpy(name):
    path = fmi3_fmu(name)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path), validate=True)
    assert md.fmiVersion == "3.0"
    cs = md.coSimulation
    assert cs is not None and md.modelExchange is None
    assert cs.modelIdentifier == name
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
    assert f"binaries/x86_64-linux/{name}.so" in names
    assert "sources/buildDescription.xml" in names and "sources/fmi3_framework.c" in names
    assert "sources/fmu_framework.c" not in names   # one FMI layer per binary
    assert "sources/fmu_core.c" in names and "sources/fmu_core.h" in names   # and the core


def _unit(v):
    return v.unit or (v.declaredType.unit if v.declaredType is not None else None)


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmi3_variables_are_the_fmi2_ones(name):
    md2 = read_model_description(str(fmi2_fmu(name)))
    md3 = read_model_description(str(fmi3_fmu(name)))
    assert md3.guid == md2.guid   # instantiationToken
    v3 = {v.name: v for v in md3.modelVariables}
    choices = variable_choices(FMI2_XML[name])
    type_map = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
    for v in md2.modelVariables:
        w = v3.pop(v.name)
        assert (w.valueReference, w.causality, w.variability, w.initial, w.description) == \
            (v.valueReference, v.causality, v.variability, v.initial, v.description), v.name
        assert _unit(w) == _unit(v), v.name
        assert w.start == v.start and w.min == v.min and w.max == v.max, v.name
        if v.name in choices:
            assert w.type == "Enumeration", v.name
            items = {it.name: int(it.value) for it in w.declaredType.items}
            assert items == choices[v.name], v.name
        else:
            assert w.type == type_map[v.type], v.name
    # the only FMI 3 extra: the independent variable, past the highest value reference
    assert list(v3) == ["time"]
    t = v3["time"]
    assert t.causality == "independent" and t.type == "Float64"
    assert t.valueReference == max(v.valueReference for v in md2.modelVariables) + 1
    assert [u.variable.name for u in md3.outputs] == [u.variable.name for u in md2.outputs]
    if name == "Tractor4WS":
        types = {v.name: v.type for v in md3.modelVariables}
        for choice in ("steeringMode", "driveline.differential", "soil.sinkageModel",
                       "solver.scheme"):
            assert types[choice] == "Enumeration", choice


@pytest.mark.parametrize("name", ALL_FMUS)
def test_shipped_fmi3_description_is_generated_from_the_fmi2_xml(name):
    text, _, _ = gen_fmi3.convert(str(FMI2_XML[name]))
    with zipfile.ZipFile(fmi3_fmu(name)) as z:
        assert z.read("modelDescription.xml").decode("utf-8") == text


def test_a_variable_added_to_the_fmi2_xml_reaches_the_fmi3_description(tmp_path):
    """What another engineer adds to an FMI 2.0 XML needs no FMI 3 edit."""
    src = FMI2_XML["RigidWheelSoil"].read_text(encoding="utf-8")
    root = ET.fromstring(src)
    new_vr = max(int(sv.get("valueReference")) for sv in root.iter("ScalarVariable")) + 1
    added = (f'<ScalarVariable name="soil.newParameter" valueReference="{new_vr}" '
             'causality="parameter" variability="tunable" description="added later">'
             '<Real unit="m" start="0.25" min="0" max="1"/></ScalarVariable>\n'
             '    <ScalarVariable name="soil.newChoice" '
             f'valueReference="{new_vr + 1}" causality="parameter" variability="fixed">'
             '<Integer declaredType="SinkageModel" start="2"/></ScalarVariable>\n  ')
    xml = tmp_path / "modelDescription.xml"
    xml.write_text(src.replace("</ModelVariables>", added + "</ModelVariables>"),
                   encoding="utf-8")
    assert subprocess.run([sys.executable, str(REPO_ROOT / "scripts/gen_fmi3.py"), str(xml),
                           "--out-dir", str(tmp_path)]).returncode == 0
    md3 = ET.parse(tmp_path / "RigidWheelSoil_fmi3.xml").getroot()
    by_name = {e.get("name"): e for e in md3.find("ModelVariables")}
    assert by_name["soil.newParameter"].tag == "Float64"
    assert by_name["soil.newParameter"].get("valueReference") == str(new_vr)
    assert by_name["soil.newParameter"].get("start") == "0.25"
    assert by_name["soil.newChoice"].tag == "Enumeration"
    assert by_name["soil.newChoice"].get("declaredType") == "SinkageModel"
    assert by_name["time"].get("valueReference") == str(new_vr + 2)
    header = (tmp_path / "fmi3_model_types.h").read_text()
    assert f"#define FMI3_TIME_VR {new_vr + 2}u" in header
    assert f"FMI3_T_ENUMERATION, /* vr {new_vr + 1} */" in header


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmi3_binary_exports_exactly_the_fmi3_api(name):
    header = (Path(subprocess.check_output(
        [sys.executable, "-c", "import fmpy, os; print(os.path.dirname(fmpy.__file__))"],
        text=True).strip()) / "c-code" / "fmi3Functions.h").read_text()
    api = set(re.findall(r"FMI3_Export\s+fmi3\w+TYPE\s+(fmi3\w+);", header))
    assert len(api) > 60
    so = FMI3_DIR / "lib" / f"{name}.so"
    out = subprocess.check_output(["nm", "-D", "--defined-only", str(so)], text=True)
    exported = {line.split()[-1] for line in out.splitlines() if " T " in line}
    assert exported == api


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmi3_source_fmu_compiles_through_fmpy_and_gives_identical_outputs(name, tmp_path):
    """Binaries removed, sources/ and its buildDescription.xml rebuilt by fmpy."""
    fmu = fmi3_fmu(name)
    src_dir = source_fmu(fmu, tmp_path)
    assert (src_dir / "binaries" / "x86_64-linux" / f"{name}.so").is_file()
    a = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.05)
    b = simulate_fmu(str(src_dir), stop_time=1.0, output_interval=0.05)
    assert len(a.dtype.names) > 1
    for field in a.dtype.names:
        np.testing.assert_allclose(b[field], a[field], rtol=1e-12, atol=1e-12, err_msg=field)


# ------------------------------------------------------------------ same results as FMI 2

def _bitwise_equal(a, b):
    assert a.dtype.names == b.dtype.names
    for field in a.dtype.names:
        x, y = np.asarray(a[field]), np.asarray(b[field])
        if x.dtype.kind == "f":
            bad = np.flatnonzero(x.view(np.uint64) != y.view(np.uint64))
        else:
            bad = np.flatnonzero(x != y)
        assert bad.size == 0, (f"{field} differs first at row {bad[0]}: "
                               f"{x[bad[0]]!r} vs {y[bad[0]]!r}")


@pytest.mark.parametrize("mode", [2, 1], ids=["fourWheel", "twoWheel"])
def test_reference_turn_is_bitwise_the_fmi2_one(mode):
    start = {"steeringWheelAngle": math.radians(-250.0), "nominalSpeed": 1.0,
             "steeringMode": mode}
    runs = [simulate_fmu(str(p), stop_time=8.0, output_interval=0.01, start_values=start)
            for p in (fmi2_fmu("Tractor4WS"), fmi3_fmu("Tractor4WS"))]
    _bitwise_equal(*runs)
    r = runs[1]
    assert len(r) == 801 and abs(r["yawRate"][-1]) > 0.05   # it turned


def _wheel_table(slave_cls, path, sinkage_model):
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"
               and v.type in ("Real", "Float64")]
    unzip = extract(str(path))
    fmu = slave_cls(guid=md.guid, unzipDirectory=unzip, modelIdentifier="RigidWheelSoil",
                    instanceName="table")
    rows = []
    try:
        fmu.instantiate()
        if slave_cls is FMU2Slave:
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.setReal([vr["soil.poly1"], vr["soil.poly2"]], [2e6, 1e7])
            fmu.setInteger([vr["soil.sinkageModel"]], [sinkage_model])
            fmu.exitInitializationMode()
            get, set_real = fmu.getReal, fmu.setReal
        else:
            fmu.enterInitializationMode(startTime=0.0)
            fmu.setFloat64([vr["soil.poly1"], vr["soil.poly2"]], [2e6, 1e7])
            fmu.setInt64([vr["soil.sinkageModel"]], [sinkage_model])
            fmu.exitInitializationMode()
            get, set_real = fmu.getFloat64, fmu.setFloat64
        t = 0.0
        for load in (2000.0, 5000.0):
            for angle_deg in (0.0, 5.0, 15.0):
                for slip in (-0.4, -0.1, 0.0, 0.05, 0.1, 0.2, 0.4, 0.7, 0.9):
                    set_real([vr["normalLoad"], vr["slip"], vr["sideSlipAngle"]],
                             [load, slip, math.radians(angle_deg)])
                    rows.append(get(outputs))
                    fmu.doStep(t, 0.1)
                    t += 0.1
        fmu.terminate()
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzip, ignore_errors=True)
    return np.array(rows)


@pytest.mark.parametrize("sinkage_model", [1, 2], ids=["bekker", "polynomial"])
def test_wheel_table_is_bitwise_the_fmi2_one(sinkage_model):
    a = _wheel_table(FMU2Slave, fmi2_fmu("RigidWheelSoil"), sinkage_model)
    b = _wheel_table(FMU3Slave, fmi3_fmu("RigidWheelSoil"), sinkage_model)
    assert a.shape == b.shape == (54, 9)
    assert np.array_equal(a.view(np.uint64), b.view(np.uint64))
    assert np.ptp(a[:, 4]) > 100.0   # the thrust varies over the table


def test_implement_run_is_bitwise_the_fmi2_one():
    start = {"hitch.velocityX": 1.5, "hitch.velocityY": 0.1}
    runs = [simulate_fmu(str(p), stop_time=2.0, output_interval=0.05, start_values=start)
            for p in (fmi2_fmu("Implement"), fmi3_fmu("Implement"))]
    _bitwise_equal(*runs)


# ------------------------------------------------------------------ an FMI 3 instance

class Fmu3:
    """An fmpy FMU3Slave with its log collected; raw doStep via ctypes (fmpy raises before
    one could read the output arguments of a refused step). `unzip`: an extracted copy of the
    FMU to use (kept on close), else one of its own (removed on close).

    It also answers the calls of fmu_slave.Slave that return a status (start, set, do_step,
    get, logged, free), so a test written against Slave drives either FMI version."""

    def __init__(self, name, instance="t", unzip=None, **instantiate_kw):
        self.path = fmi3_fmu(name)
        self.md = read_model_description(str(self.path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.var = {v.name: v for v in self.md.modelVariables}
        self._own_unzip = unzip is None
        self.unzip = str(unzip) if unzip else extract(str(self.path))
        self.log = []
        self.fmu = FMU3Slave(guid=self.md.guid, unzipDirectory=self.unzip,
                             modelIdentifier=name, instanceName=instance)
        self.fmu.instantiate(logMessage=self._log, **instantiate_kw)

    def _log(self, env, status, category, message):
        self.log.append((status, category.decode(), message.decode()))

    def errors(self):
        return [m for s, c, m in self.log if s >= 3]

    def init(self, **kw):
        self.fmu.enterInitializationMode(**kw)
        self.fmu.exitInitializationMode()

    def raw_step(self, t, h):
        f = self.fmu.dll.fmi3DoStep
        f.argtypes = [ctypes.c_void_p, fmi3Float64, fmi3Float64, fmi3Boolean,
                      ctypes.POINTER(fmi3Boolean), ctypes.POINTER(fmi3Boolean),
                      ctypes.POINTER(fmi3Boolean), ctypes.POINTER(fmi3Float64)]
        f.restype = ctypes.c_int
        ev, term, early, last = fmi3Boolean(True), fmi3Boolean(True), fmi3Boolean(True), \
            fmi3Float64(-1.0)
        st = f(self.fmu.component, t, h, True, ctypes.byref(ev), ctypes.byref(term),
               ctypes.byref(early), ctypes.byref(last))
        return st, ev.value, term.value, early.value, last.value

    def expect_error(self, call, *args, fragment=""):
        n = len(self.errors())
        with pytest.raises(FMICallException) as e:
            call(*args)
        assert e.value.status == 3
        new = self.errors()[n:]
        assert new, f"{call.__name__}: fmi3Error without a logged reason"
        assert fragment in " ".join(new), new
        return new

    def close(self):
        try:
            self.fmu.freeInstance()
        finally:
            if self._own_unzip:
                shutil.rmtree(self.unzip, ignore_errors=True)

    # ---- the status-returning calls of fmu_slave.Slave -----------------------------------
    #: the setter of each FMI 3 variable type the XMLs use (an Enumeration is set as Int64)
    _SETTERS = {"Float64": ("fmi3SetFloat64", fmi3Float64, float),
                "Int32": ("fmi3SetInt32", fmi3Int32, int),
                "Enumeration": ("fmi3SetInt64", fmi3Int64, int),
                "Boolean": ("fmi3SetBoolean", fmi3Boolean, bool)}

    def set(self, **values):
        """Set variables by name ('__' for '.'), one call per type; the worst status."""
        by_type = {}
        for key, x in values.items():
            var = self.var[key.replace("__", ".")]
            by_type.setdefault(var.type, {})[var.valueReference] = x
        st = OK
        for kind, vals in by_type.items():
            fname, ctype, conv = self._SETTERS[kind]
            n = len(vals)
            st = max(st, status_of(getattr(self.fmu, fname), self.fmu.component,
                                   (fmi3ValueReference * n)(*vals), n,
                                   (ctype * n)(*[conv(x) for x in vals.values()]), n))
        return st

    def start(self, start=0.0, stop=None, **values):
        """Enter initialization, set values, exit initialization: into Step Mode."""
        self.fmu.enterInitializationMode(startTime=start, stopTime=stop)
        if values:
            assert self.set(**values) <= WARNING, self.errors()
        self.fmu.exitInitializationMode()

    def do_step(self, t, h):
        return self.raw_step(t, h)[0]

    def get(self, *names):
        """(status, {name: value}) for Float64 variables."""
        n = len(names)
        out = (fmi3Float64 * n)()
        st = status_of(self.fmu.fmi3GetFloat64, self.fmu.component,
                       (fmi3ValueReference * n)(*[self.vr[k] for k in names]), n, out, n)
        return st, dict(zip(names, out))

    def logged(self):
        return [m for _, _, m in self.log]

    free = close


@pytest.fixture
def wheel3():
    f = Fmu3("RigidWheelSoil")
    yield f
    f.close()


def test_enter_step_mode_and_event_mode_are_refused_with_a_reason(wheel3):
    f = wheel3
    f.init()
    f.expect_error(f.fmu.enterStepMode, fragment="hasEventMode = false")
    f.expect_error(f.fmu.enterEventMode, fragment="event mode is not supported")
    f.expect_error(f.fmu.updateDiscreteStates, fragment="event mode")
    f.expect_error(f.fmu.enterConfigurationMode, fragment="structural parameters")
    # the instance is still fine: refused calls change nothing
    assert f.fmu.doStep(0.0, 0.1) == (False, False, False, 0.1)


@pytest.mark.parametrize("what", ["eventModeUsed", "wrong token", "empty name"])
def test_invalid_instantiation_is_refused_with_a_reason(what):
    path = fmi3_fmu("RigidWheelSoil")
    md = read_model_description(str(path))
    unzip = extract(str(path))
    log = []
    try:
        fmu = FMU3Slave(guid="{wrong}" if what == "wrong token" else md.guid,
                        unzipDirectory=unzip, modelIdentifier="RigidWheelSoil",
                        instanceName="" if what == "empty name" else "x")
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(eventModeUsed=what == "eventModeUsed",
                            logMessage=lambda e, s, c, m: log.append((s, m.decode())))
        expected = {"eventModeUsed": "hasEventMode = false",
                    "wrong token": "wrong instantiationToken \"{wrong}\"",
                    "empty name": "instanceName must be a non-empty string"}[what]
        assert [s for s, _ in log] == [3] and expected in log[0][1], log
    finally:
        shutil.rmtree(unzip, ignore_errors=True)


def test_do_step_outputs_and_last_successful_time(wheel3):
    f = wheel3
    f.init(startTime=1.0, stopTime=1.5)
    st, ev, term, early, last = f.raw_step(1.0, 0.25)
    assert (st, ev, term, early, last) == (0, False, False, False, 1.25)
    # beyond the stop time: refused, the FMU stays at 1.25 and says so
    st, ev, term, early, last = f.raw_step(1.25, 0.5)
    assert (st, ev, term, early, last) == (3, False, False, False, 1.25)
    assert "beyond the stop time" in f.errors()[-1]
    # a communication point that is not the FMU's time
    st, *_, last = f.raw_step(1.0, 0.1)
    assert st == 3 and last == 1.25 and "does not match the FMU's time" in f.errors()[-1]
    for h in (0.0, -0.1, float("nan"), float("inf")):
        st, *_ = f.raw_step(1.25, h)
        assert st == 3 and "must be positive and finite" in f.errors()[-1]
    # the time variable follows
    assert f.fmu.getFloat64([f.vr["time"]]) == [1.25]
    st, ev, term, early, last = f.raw_step(1.25, 0.25)
    assert (st, ev, term, early, last) == (0, False, False, False, 1.5)


def test_a_discarded_step_of_the_tractor_keeps_its_time_and_a_saved_state_resumes():
    """Tractor4WS discards a step of more than 1e7 internal steps (55 h here): fmi3Discard,
    terminateSimulation false (the master may retry), lastSuccessfulTime the old time."""
    f = Fmu3("Tractor4WS")
    try:
        f.init()
        assert f.raw_step(0.0, 0.5)[0] == 0
        saved = f.fmu.getFMUState()
        st, ev, term, early, last = f.raw_step(0.5, 2e5)
        assert (st, ev, term, early, last) == (2, False, False, False, 0.5)
        assert any(s == 1 and "discarded" in m for s, c, m in f.log)
        # Step Mode, the state before the call (FMI 3.0 section 2.2.3): the shorter retry
        assert f.raw_step(0.5, 0.1)[0] == 0 and f.fmu.getFloat64([f.vr["time"]]) == [0.6]
        f.fmu.setFMUState(saved)
        assert f.raw_step(0.5, 0.1)[0] == 0 and f.fmu.getFloat64([f.vr["time"]]) == [0.6]
        f.fmu.freeFMUState(saved)
    finally:
        f.close()


def test_bad_values_are_refused_and_change_nothing(wheel3):
    f = wheel3
    f.init()
    vr = f.vr
    before = f.fmu.serializeFMUState(f.fmu.getFMUState())
    f.expect_error(f.fmu.setFloat64, [vr["tire.radius"]], [0.6], fragment="tire.radius")
    f.expect_error(f.fmu.setInt64, [vr["soil.sinkageModel"]], [3],
                   fragment="not an item of its enumeration")
    f.expect_error(f.fmu.setInt32, [vr["soil.sinkageModel"]], [2],
                   fragment="is of type Enumeration")
    f.expect_error(f.fmu.setFloat64, [vr["soil.cohesion"]], [float("nan")],
                   fragment="not a finite number")
    f.expect_error(f.fmu.setFloat64, [vr["time"]], [3.0], fragment="independent variable")
    f.expect_error(f.fmu.setFloat64, [vr["sinkage"]], [0.1], fragment="it is an output")
    f.expect_error(f.fmu.setFloat64, [99999], [1.0], fragment="unknown value reference 99999")
    f.expect_error(f.fmu.getFloat64, [vr["slip"]], 2, fragment="nValues = 2")
    f.expect_error(f.fmu.getUInt8, [vr["slip"]], fragment="is of type Float64")
    f.expect_error(f.fmu.getDirectionalDerivative, [vr["sinkage"]], [vr["slip"]], [1.0],
                   fragment="not provided")
    after = f.fmu.serializeFMUState(f.fmu.getFMUState())
    assert bytes(after) == bytes(before)
    # an input out of range is clamped with a warning naming it (as in FMI 2)
    f.fmu.setFloat64([vr["slip"]], [5.0])
    assert f.fmu.getFloat64([vr["slip"]]) == [1.0]
    assert any(s == 1 and "slip = 5" in m and "clamped" in m for s, c, m in f.log)
    # a tunable enumeration in step mode: allowed, and it changes the result
    f.fmu.setFloat64([vr["slip"]], [0.2])
    f.fmu.setFloat64([vr["soil.poly1"], vr["soil.poly2"]], [2e6, 1e7])
    z_bekker = f.fmu.getFloat64([vr["sinkage"]])[0]
    f.fmu.setInt64([vr["soil.sinkageModel"]], [2])
    assert f.fmu.getInt64([vr["soil.sinkageModel"]]) == [2]
    assert f.fmu.getFloat64([vr["sinkage"]])[0] != z_bekker


def test_out_of_order_calls_are_refused_with_the_state(wheel3):
    f = wheel3
    f.expect_error(f.fmu.exitInitializationMode, fragment="not allowed in state Instantiated")
    f.expect_error(f.fmu.getFloat64, [f.vr["sinkage"]], fragment="Instantiated")
    f.expect_error(f.fmu.doStep, 0.0, 0.1, fragment="not allowed in state Instantiated")
    f.expect_error(f.fmu.terminate, fragment="Instantiated")
    f.init()
    f.expect_error(f.fmu.enterInitializationMode, fragment="not allowed in state Step Mode")
    f.fmu.terminate()
    f.expect_error(f.fmu.doStep, 0.0, 0.1, fragment="not allowed in state Terminated")
    f.expect_error(f.fmu.setFloat64, [f.vr["slip"]], [0.1], fragment="Terminated")
    f.fmu.getFloat64([f.vr["sinkage"]])   # get stays legal after terminate


def _run(f, steps, t0=0.0, h=0.05, vr_in="slip", outputs=None):
    outputs = outputs or [v.valueReference for v in f.md.modelVariables
                          if v.causality == "output" and v.type == "Float64"]
    rows = []
    t = t0
    for k in range(steps):
        f.fmu.setFloat64([f.vr[vr_in]], [0.05 + 0.01 * ((k + int(t0 / h)) % 11)])
        f.fmu.doStep(t, h)
        t += h
        rows.append(f.fmu.getFloat64(outputs))
    return np.array(rows)


def test_reset_gives_a_bitwise_rerun(wheel3):
    f = wheel3
    f.init()
    first = _run(f, 20)
    f.fmu.reset()
    f.init()
    assert np.array_equal(_run(f, 20).view(np.uint64), first.view(np.uint64))


# the input varied: the first of each FMU's drive inputs (its test_inputs.toml)
@pytest.mark.parametrize("name,vr_in", [(n, next(iter(fmu_inputs(n).drive), None))
                                        for n in ALL_FMUS])
def test_fmu_state_get_set_serialize_round_trips(name, vr_in):
    assert vr_in, f"{name}: no [drive] inputs in {fmu_inputs(name).path}"
    a = Fmu3(name, "a")
    b = Fmu3(name, "b")
    try:
        a.init()
        _run(a, 15, vr_in=vr_in)
        state = a.fmu.getFMUState()
        blob = a.fmu.serializeFMUState(state)
        t = a.fmu.getFloat64([a.vr["time"]])[0]
        assert t == pytest.approx(0.75)
        ahead = _run(a, 25, t0=t, vr_in=vr_in)
        # back in time on the same instance
        a.fmu.setFMUState(state)
        assert a.fmu.getFloat64([a.vr["time"]])[0] == t
        again = _run(a, 25, t0=t, vr_in=vr_in)
        assert np.array_equal(again.view(np.uint64), ahead.view(np.uint64))
        # into another, freshly instantiated instance through the serialized bytes
        restored = b.fmu.deserializeFMUState(blob)
        b.fmu.setFMUState(restored)
        other = _run(b, 25, t0=t, vr_in=vr_in)
        assert np.array_equal(other.view(np.uint64), ahead.view(np.uint64))
        b.fmu.freeFMUState(restored)
        # a corrupted buffer and an FMI 2.0 state of the same FMU are refused with a reason
        bad = bytearray(blob)
        bad[len(bad) // 2] ^= 0x40
        b.expect_error(b.fmu.deserializeFMUState, bytes(bad), fragment="checksum")
        b.expect_error(b.fmu.deserializeFMUState, bytes(blob[:-1]), fragment="rejected")
        fmi2_blob = _fmi2_serialized_state(name)
        b.expect_error(b.fmu.deserializeFMUState, fmi2_blob, fragment="magic")
        a.fmu.freeFMUState(state)
    finally:
        a.close()
        b.close()


def _fmi2_serialized_state(name):
    path = fmi2_fmu(name)
    md = read_model_description(str(path))
    unzip = extract(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=name,
                    instanceName="fmi2")
    try:
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        state = fmu.getFMUstate()
        blob = bytes(fmu.serializeFMUstate(state))
        fmu.freeFMUstate(state)
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    return blob


# ------------------------------------------------------------------ a second FMI 3 master

def _ecospy():
    """ecospy (the ecos co-simulation engine). Its Linux library needs libtbb.so.12, which
    the `tbb` wheel in requirements.txt puts into the venv's lib/: load it first."""
    tbb = Path(sys.prefix) / "lib" / "libtbb.so.12"
    if tbb.is_file():
        ctypes.CDLL(str(tbb), mode=ctypes.RTLD_GLOBAL)
    try:
        import ecospy
    except (ImportError, OSError) as e:
        pytest.fail(f"ecospy (requirements.txt) not importable: {e}")
    return ecospy


def _fmpy_turn(start, steps, every, names, h=0.01):
    """The FMI 3 Tractor4WS driven by fmpy with the communication points ecos uses (t += h;
    fmpy's simulate_fmu puts them on the grid k * h, whose step sizes differ from h in the
    last bit, and so do the results, by ~1e-16): {step: [values of names]}."""
    f = Fmu3("Tractor4WS")
    out = {}
    try:
        f.fmu.enterInitializationMode(startTime=0.0)
        reals = {k: v for k, v in start.items() if k != "steeringMode"}
        f.fmu.setFloat64([f.vr[k] for k in reals], list(reals.values()))
        if "steeringMode" in start:
            f.fmu.setInt64([f.vr["steeringMode"]], [start["steeringMode"]])
        f.fmu.exitInitializationMode()
        t = 0.0
        for k in range(1, steps + 1):
            f.fmu.doStep(t, h)
            t += h
            if k % every == 0:
                out[k] = f.fmu.getFloat64([f.vr[n] for n in names])
    finally:
        f.close()
    return out


def test_ecos_master_agrees_bitwise_with_fmpy_on_the_reference_turn(tmp_path):
    ecospy = _ecospy()
    fmu = fmi3_fmu("Tractor4WS")
    names = ("speed", "sideSlipAngle", "yawRate", "position.x", "position.y", "heading",
             "tire.fl.thrust", "tire.rr.lateralForce")
    start = {"steeringWheelAngle": math.radians(-250.0), "nominalSpeed": 1.0}
    ref = _fmpy_turn(start, 400, 50, names)
    structure = ecospy.EcosSimulationStructure()
    structure.add_model("tractor", str(fmu))
    structure.add_parameter_set("turn", {f"tractor::{k}": v for k, v in start.items()})
    rows = []
    with ecospy.EcosSimulation(structure=structure, step_size=0.01) as sim:
        sim.init(parameter_set="turn")
        for k in range(1, 401):
            sim.step(1)
            if k % 50 == 0:
                rows.append((k, [sim.get_real(f"tractor::{n}") for n in names]))
    assert len(rows) == 8
    for k, values in rows:
        assert values == ref[k], f"ecos and fmpy differ after {k} steps"
    assert abs(rows[-1][1][2]) > 0.05   # it turned


def test_ecos_skips_fmi3_enumerations_so_its_2ws_twin_needs_the_fmi2_fmu():
    """ecos 0.7.2 skips FMI 3 Enumeration variables (it logs "unsupported type"): the FMI 3
    steeringMode cannot be set there. Its FMI 2 import sets the Integer choice; its 2WS run
    agrees bitwise with fmpy's FMI 3 one. (docs/fmi3.md)"""
    ecospy = _ecospy()
    start = {"steeringWheelAngle": math.radians(-250.0), "nominalSpeed": 1.0}
    structure = ecospy.EcosSimulationStructure()
    structure.add_model("tractor", str(fmi3_fmu("Tractor4WS")))
    with ecospy.EcosSimulation(structure=structure, step_size=0.01) as sim:
        with pytest.raises(Exception):
            sim.get_integer("tractor::steeringMode")
    structure = ecospy.EcosSimulationStructure()
    structure.add_model("tractor", str(fmi2_fmu("Tractor4WS")))
    structure.add_parameter_set("turn", {"tractor::steeringWheelAngle": start["steeringWheelAngle"],
                                         "tractor::nominalSpeed": 1.0,
                                         "tractor::steeringMode": 1})
    with ecospy.EcosSimulation(structure=structure, step_size=0.01) as sim:
        sim.init(parameter_set="turn")
        sim.step(300)
        assert sim.get_integer("tractor::steeringMode") == 1
        got = [sim.get_real(f"tractor::{n}") for n in ("speed", "sideSlipAngle", "yawRate")]
    ref = _fmpy_turn({**start, "steeringMode": 1}, 300, 300,
                     ("speed", "sideSlipAngle", "yawRate"))
    assert got == ref[300]


# ------------------------------------------------------------------ the C driver

@pytest.mark.parametrize("name", ALL_FMUS)
def test_c_driver_fuzz_and_threads_on_the_fmi3_binary(name):
    exe = FMI3_DIR / f"fmu3_stress_{name}"
    so = FMI3_DIR / "lib" / f"{name}.so"
    assert exe.is_file() and so.is_file()
    fuzz = subprocess.run([str(exe), "fuzz", str(so), "400", "7"], capture_output=True,
                          text=True, timeout=300)
    assert fuzz.returncode == 0, fuzz.stdout[-3000:]
    m = re.search(r"(\d+) returned fmi3Error with a reason, (\d+) successful doSteps\), "
                  r"(\d+) failures", fuzz.stdout)
    assert m and int(m.group(1)) > 1000 and int(m.group(2)) > 1000 and m.group(3) == "0"
    threads = subprocess.run([str(exe), "threads", str(so), "2", "50"], capture_output=True,
                             text=True, timeout=300)
    assert threads.returncode == 0 and ", 0 differ;" in threads.stdout, threads.stdout
