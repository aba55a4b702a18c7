"""Named choices (steeringMode, wheel.slipLaw, ...): exactly the items each type declares.

A named choice is an Integer SimpleType whose description lists its items ("continuous = 1
(meaning), paper = 2 (meaning)"), read by t4ws.model_description, the one reader behind the
C header, the FMI 3.0 Enumerations and t4ws.choices (the Python API and the CLI's --set).
Only that leading list counts: a phrase like "i = 0" inside an item's meaning is no item.
Checked on every FMU, FMI 2.0 and 3.0: the items name exactly the values min..max of the
type, the reader and t4ws.choices agree, the FMI 3.0 Enumeration has the same items, the CLI's refusal lists exactly them, and
every item runs in the FMU.
"""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET
import zipfile

import pytest

from fmu_helpers import ALL_FMUS, REGISTRY_DIR
from t4ws.devtools import registry
from t4ws import model_description
from t4ws.choices import type_items, variable_choices


#: The items the project's choice types declare (docs/variables.md), by type.
DECLARED = {
    "SteeringMode": {"twoWheel": 1, "fourWheel": 2},
    "Differential": {"equalThrust": 1, "equalTorque": 2},
    "SinkageModel": {"bekker": 1, "polynomial": 2},
    "Scheme": {"paper": 1, "consistent": 2},
    "SlipLaw": {"continuous": 1, "paper": 2},
    "StressModel": {"paper": 1, "wongReece": 2},
    "SlipSinkage": {"none": 1, "lyasko": 2},
}


def _fmi2_root(name):
    return ET.parse(registry.xml(name, REGISTRY_DIR)).getroot()


def _fmi3_root(name):
    with zipfile.ZipFile(registry.entry(name, REGISTRY_DIR)["fmi3_fmu"]) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def _integer_choice_types(root):
    """SimpleType name -> (min, max, description) of the Integer types with a description."""
    out = {}
    for st in root.findall("TypeDefinitions/SimpleType"):
        elem = next(iter(st))
        if elem.tag == "Integer" and st.get("description"):
            out[st.get("name")] = (int(elem.get("min")), int(elem.get("max")),
                                   st.get("description"))
    return out


@pytest.mark.parametrize(
    "text, items",
    [("twoWheel = 1 (2WS), fourWheel = 2 (4WS)", {"twoWheel": 1, "fourWheel": 2}),
     ("continuous = 1 (continuous through i = 0), paper = 2 (jumps at i = 0)",
      {"continuous": 1, "paper": 2}),
     ("bekker = 1 (p = (k_c/b + k_phi) Z^n), polynomial = 2 (p = sum, of k)",
      {"bekker": 1, "polynomial": 2}),
     ("Open differential rule: equalThrust = 1 (the paper; x = 3), equalTorque = 2",
      {"equalThrust": 1, "equalTorque": 2}),
     ("Slip sinkage: none = 1 (default), lyasko = 2", {"none": 1, "lyasko": 2}),
     ("a = 1, b = 2 (ok) and then i = 0", {"a": 1}),
     ("Shear modulus K, > 0 at i = 0", {}),
     ("Rut recovery a_w = (theta1 - theta2)/(2 theta1), in [0.5, 1]", {}),
     ("", {})])
def test_only_the_leading_list_is_items(text, items):
    assert {n: v for n, v, _ in model_description.choice_items(text)} == items


def test_an_item_keeps_its_meaning_for_the_fmi3_enumeration():
    assert model_description.choice_items("continuous = 1 (through i = 0), paper = 2") == [
        ("continuous", 1, "through i = 0"), ("paper", 2, "")]


@pytest.mark.parametrize("fmu", ALL_FMUS)
def test_every_choice_type_has_exactly_its_declared_items(fmu):
    root = _fmi2_root(fmu)
    types = _integer_choice_types(root)
    items = type_items(root)
    md = model_description.load_model_description(str(registry.xml(fmu, REGISTRY_DIR)))
    for tname, (lo, hi, description) in types.items():
        got = items.get(tname, {})
        if tname in DECLARED:
            assert got == DECLARED[tname], f"{fmu} {tname}: {got}"
        if got:
            assert sorted(got.values()) == list(range(lo, hi + 1)), f"{fmu} {tname}: {got}"
        # the C header's and the FMI 3.0 Enumeration's parser reads the same items
        assert {n: v for n, v, _ in md["simple_types"][tname]["items"]} == got, tname


@pytest.mark.parametrize("fmu", ALL_FMUS)
def test_the_fmi3_enumerations_have_the_same_items(fmu):
    fmi2 = type_items(_fmi2_root(fmu))
    root3 = _fmi3_root(fmu)
    enums = {e.get("name"): {i.get("name"): int(i.get("value")) for i in e.findall("Item")}
             for e in root3.findall("TypeDefinitions/EnumerationType")}
    assert enums == {t: v for t, v in fmi2.items()}
    for tname, its in enums.items():
        assert len(its) == len(root3.findall(f"TypeDefinitions/EnumerationType[@name='{tname}']"
                                             "/Item")), f"{tname}: duplicate item names"


@pytest.mark.parametrize("fmu", ALL_FMUS)
def test_the_c_header_defines_exactly_the_items(fmu, build_dir):
    header = (build_dir / "generated" / fmu / f"{fmu}_vars.h").read_text()
    defined = set(re.findall(r"#define ([A-Z0-9_]+) -?\d+", header))
    defined -= {d for d in defined if not any(d.startswith(t.upper() + "_")
                                              for t in type_items(_fmi2_root(fmu)))}
    want = {f"{t.upper()}_{n.upper()}" for t, its in type_items(_fmi2_root(fmu)).items()
            for n in its}
    assert defined == want


def test_the_cli_lists_exactly_the_declared_items():
    import subprocess
    import sys
    for wrong in ("foo", "i"):
        done = subprocess.run([sys.executable, "-m", "t4ws", "turn", "--set",
                               f"wheel.slipLaw={wrong}"], capture_output=True, text=True,
                              timeout=120)
        assert done.returncode != 0
        assert f"wheel.slipLaw: no choice '{wrong}' (choices: continuous, paper)" in done.stderr, \
            done.stderr
    assert variable_choices(registry.xml("Tractor4WS", REGISTRY_DIR))["wheel.slipLaw"] == \
        DECLARED["SlipLaw"]


def test_every_item_runs_in_the_fmu():
    from t4ws.simulate import load_fmu, simulate_turn
    loaded = load_fmu()
    for var, items in loaded.choices.items():
        if loaded.variables[var].causality != "parameter":
            continue
        for item in items:
            # the polynomial law needs its coefficients: p = 1e6 Pa/m Z, positive, increasing
            extra = {"soil.poly1": 1.0e6} if item == "polynomial" else {}
            r = simulate_turn(duration=0.05, parameters={var: item, **extra},
                              outputs=["speed"])
            assert r["speed"][-1] > 0, (var, item)


def test_the_reader_refuses_items_that_do_not_name_the_types_range(tmp_path):
    src = registry.xml("RigidWheelSoil", REGISTRY_DIR).read_text()
    bad = src.replace('name="SlipLaw" description="continuous = 1',
                      'name="SlipLaw" description="i = 0, continuous = 1', 1)
    assert bad != src
    (tmp_path / "md.xml").write_text(bad)
    with pytest.raises(model_description.ModelDescriptionError, match="SlipLaw.*1..2"):
        model_description.load_model_description(str(tmp_path / "md.xml"))
