"""The container FMU (build/TractorImplement.fmu) as a user meets it through t4ws and fmpy.

1. docs/systems.md's example, ``steady_turn(-250.0, 1.0, "fourWheel",
   fmu_path=<container>)``, settles and says "ok": the toolbox binary's "Solver configure...."
   at fmi2Error level is no FMU error of the run (t4ws.container.SPURIOUS_ERRORS), while a
   real error inside it still is.
2. Every variable of the container has the unit, declared type, min and max it has in its
   own FMU, with the unit and type definitions they use (t4ws.container.add_units), so fmpy's
   ``(-250, "deg")`` works on it as on the tractor and gives the same run as -250 deg in rad.
"""
from __future__ import annotations

import json
import math
import shutil
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from t4ws import container, paths
from t4ws.choices import variable_choices
from t4ws.simulate import load_fmu, simulate_turn, steady_turn


@pytest.fixture(scope="module")
def container_fmu(tmp_path_factory):
    return container.build(tmp_path_factory.mktemp("container_units") / "TractorImplement.fmu")


def _md(fmu) -> ET.Element:
    with zipfile.ZipFile(fmu) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def test_the_systems_example_settles_and_says_ok(container_fmu):
    ss = steady_turn(-250.0, 1.0, "fourWheel", fmu_path=container_fmu)
    assert ss["reached"], ss["reason"]
    assert ss["reason"] == "ok"
    assert "Solver configure" not in ss["messages"]


def test_the_container_still_reports_a_real_error(container_fmu):
    # the polynomial law without coefficients: the tractor inside refuses to initialize
    ss = steady_turn(-250.0, 1.0, "fourWheel", fmu_path=container_fmu,
                     parameters={"soil.sinkageModel": "polynomial"})
    assert not ss["reached"]
    assert ss["reason"].startswith("simulation error"), ss["reason"]


def test_only_the_known_message_is_demoted(container_fmu):
    log: list = []
    simulate_turn(duration=0.02, fmu_path=container_fmu, outputs=["speed"], log=log)
    assert ("OK", "", "t = 0 s: Solver configure....") in [(s, "", m) for s, _, m in log]
    assert not [m for s, _, m in log if s in ("ERROR", "FATAL")]
    assert load_fmu(container_fmu).model_description.generationTool in container.SPURIOUS_ERRORS


def test_every_variable_has_its_fmus_unit_and_type(container_fmu):
    description = json.loads(container.DESCRIPTION.read_text())
    root = _md(container_fmu)
    own = {n: _md(paths.ensure_built(n)) for n in container.FMUS}
    by_name = {sv.get("name"): sv for sv in root.findall("ModelVariables/ScalarVariable")}
    pairs = [(name, fmu, var) for name, fmu, var in description["input"]]
    pairs += [(name, fmu, var) for fmu, var, name in description["output"]]
    assert len(pairs) > 70
    with_unit = 0
    for name, fmu, var in pairs:
        src = own[fmu.removesuffix(".fmu")].find(f"ModelVariables/ScalarVariable[@name='{var}']")
        (want,) = [e for e in src if e.tag in ("Real", "Integer", "Boolean")]
        (got,) = [e for e in by_name[name] if e.tag == want.tag]
        for attr in ("unit", "declaredType", "min", "max", "displayUnit", "quantity"):
            assert got.get(attr) == want.get(attr), (name, attr)
        with_unit += bool(got.get("unit") or got.get("declaredType"))
    assert with_unit > 60
    units = {u.get("name"): u for u in root.findall("UnitDefinitions/Unit")}
    assert units["rad"].find("DisplayUnit[@name='deg']") is not None
    assert units["m/s"].find("DisplayUnit[@name='km/h']") is not None   # the implement's
    types = {st.get("name") for st in root.findall("TypeDefinitions/SimpleType")}
    assert "SteeringMode" in types and "SinkageModel" in types


def test_the_named_choices_come_from_the_declared_type(container_fmu, tmp_path):
    md = tmp_path / "modelDescription.xml"
    with zipfile.ZipFile(container_fmu) as z:
        md.write_bytes(z.read("modelDescription.xml"))
    root = ET.parse(md).getroot()
    sv = root.find("ModelVariables/ScalarVariable[@name='steeringMode']")
    assert sv.find("Integer").get("declaredType") == "SteeringMode"
    choices = variable_choices(md)
    assert choices["steeringMode"] == {"twoWheel": 1, "fourWheel": 2}
    assert choices["soil.sinkageModel"] == {"bekker": 1, "polynomial": 2}


def test_fmpy_takes_degrees_on_the_container(container_fmu):
    from fmpy import simulate_fmu
    runs = [simulate_fmu(str(container_fmu), stop_time=1.0, output_interval=0.01,
                         start_values={"steeringWheelAngle": angle}, output=["yawRate"])
            for angle in ((-250.0, "deg"), math.radians(-250.0))]
    assert np.array_equal(runs[0]["yawRate"], runs[1]["yawRate"])
    assert runs[0]["yawRate"][-1] > 0.05          # a left turn


def test_add_units_refuses_clashing_definitions(container_fmu, tmp_path):
    fmus = {}
    for n in container.FMUS:
        fmus[f"{n}.fmu"] = tmp_path / f"{n}.fmu"
        shutil.copyfile(paths.ensure_built(n), fmus[f"{n}.fmu"])
    # the implement's m/s made a different unit than the tractor's
    src = fmus["Implement.fmu"]
    with zipfile.ZipFile(src) as z:
        entries = [(i, z.read(i.filename)) for i in z.infolist()]
    with zipfile.ZipFile(src, "w") as z:
        for i, data in entries:
            if i.filename == "modelDescription.xml":
                data = data.replace(b'<Unit name="m/s"><BaseUnit m="1" s="-1"/>',
                                    b'<Unit name="m/s"><BaseUnit m="1" s="-2"/>')
                assert b's="-2"/><DisplayUnit name="km/h"' in data
            z.writestr(i, data)
    bare = tmp_path / "bare.fmu"
    with zipfile.ZipFile(container_fmu) as z, zipfile.ZipFile(bare, "w") as out:
        for i in z.infolist():
            data = z.read(i.filename)
            if i.filename == "modelDescription.xml":
                root = ET.fromstring(data)
                for tag in ("UnitDefinitions", "TypeDefinitions"):
                    root.remove(root.find(tag))
                data = ET.tostring(root)
            out.writestr(i, data)
    with pytest.raises(RuntimeError, match="unit 'm/s'"):
        container.add_units(bare, fmus, container._sources(container.DESCRIPTION, container.FMUS))
