"""scripts/gen_vars.py and scripts/package_fmu.py keep the XML and the C from drifting apart:
the generated header mirrors the XML, and an XML with broken value references or
ModelStructure, or whose <SourceFiles> disagree with the sources, stops the build."""
from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from fmu_helpers import REPO_ROOT
from t4ws.model_description import load_model_description

XML = REPO_ROOT / "sources" / "models" / "RigidWheelSoil" / "modelDescription.xml"
GEN = REPO_ROOT / "scripts" / "gen_vars.py"
PACKAGE = REPO_ROOT / "scripts" / "package_fmu.py"


def run_gen(xml_path, out_dir):
    return subprocess.run([sys.executable, str(GEN), str(xml_path), "--out-dir", str(out_dir)],
                          capture_output=True, text=True)


def test_header_mirrors_the_xml(tmp_path):
    assert run_gen(XML, tmp_path).returncode == 0
    header = (tmp_path / "RigidWheelSoil_vars.h").read_text()
    md = load_model_description(XML)
    for v in md["variables"]:
        cname = "VR_" + v.name.replace(".", "_")
        assert re.search(rf"\b{cname} = {v.vr},", header), cname
    assert f'#define FMU_GUID "{md["guid"]}"' in header
    assert f"FMU_NVARS = {len(md['variables'])}" in header
    assert "#define SINKAGEMODEL_POLYNOMIAL 2" in header


def _mutated(tmp_path, mutate):
    tree = ET.parse(XML)
    mutate(tree.getroot())
    path = tmp_path / "modelDescription.xml"
    tree.write(path, encoding="utf-8", xml_declaration=True)
    return path


def _set_vr(name, vr):
    def mutate(root):
        for sv in root.iter("ScalarVariable"):
            if sv.get("name") == name:
                sv.set("valueReference", str(vr))
    return mutate


def _drop_output(root):
    outputs = root.find("ModelStructure/Outputs")
    outputs.remove(outputs[-1])


def _shift_output(root):
    root.find("ModelStructure/Outputs")[0].set("index", "1")


def _start_outside(root):
    for sv in root.iter("ScalarVariable"):
        if sv.get("name") == "slip":
            sv[0].set("start", "2.0")


def _output_depends_on_output(root):
    root.find("ModelStructure/Outputs")[1].set("dependencies", "21")   # on sinkage


def _unsorted_dependencies(root):
    root.find("ModelStructure/Outputs")[1].set("dependencies", "2 1")


@pytest.mark.parametrize("mutate, message", [
    (_output_depends_on_output, "depends on sinkage (output)"),
    (_unsorted_dependencies, "ascending without duplicates"),
    (_set_vr("slip", 0), "unique and contiguous"),       # duplicate of normalLoad
    (_set_vr("torque", 40), "unique and contiguous"),    # a gap
    (_drop_output, "ModelStructure/Outputs"),
    (_shift_output, "ModelStructure/Outputs"),
    (_start_outside, "start 2.0 outside"),
], ids=["output-on-output", "unsorted-dependencies", "duplicate-vr", "gap", "missing-output", "wrong-index", "start-out-of-range"])
def test_broken_xml_stops_the_generator(tmp_path, mutate, message):
    done = run_gen(_mutated(tmp_path, mutate), tmp_path)
    assert done.returncode == 1
    assert message in done.stderr
    assert not (tmp_path / "RigidWheelSoil_vars.h").exists()


def test_packaging_refuses_sources_the_xml_does_not_list(tmp_path):
    binary = tmp_path / "RigidWheelSoil.so"
    binary.write_bytes(b"\0")
    sources = [REPO_ROOT / "sources" / "fmi2" / "fmi2_layer.c",
               REPO_ROOT / "sources" / "models" / "RigidWheelSoil" / "RigidWheelSoil_model.c"]
    done = subprocess.run([sys.executable, str(PACKAGE), "--xml", str(XML), "--binary",
                           str(binary), "--out", str(tmp_path / "x.fmu"),
                           *map(str, sources)], capture_output=True, text=True)
    assert done.returncode == 1
    assert "<SourceFiles>" in done.stderr
    assert not (tmp_path / "x.fmu").exists()
