"""Every FMU's modelDescription.xml against the official FMI schemas (the XSDs fmpy ships).

FMI 2.0 FMUs (build/<FMU>.fmu and the container build/TractorImplement.fmu) against
fmi2ModelDescription.xsd, FMI 3.0 FMUs (build/fmi3/<FMU>.fmu) against
fmi3ModelDescription.xsd and the buildDescription.xml in their sources folder against
fmi3BuildDescription.xsd. The schemas state some rules only in words (xs:documentation);
those are checked here too: names unique (variables, types, units, display units, log
categories, enumeration items), item values unique in an enumeration, every declaredType
and unit a variable or type names defined. A parser that made two items "i" of a choice
fails here on both FMI versions.

(The FMI 3.0 schema allows ``unit`` on Float64 variables, fmi3Variable.xsd's fmi3Float64
with the attribute group fmi3RealBaseAttributes: a tool that refuses it is at fault.)
"""
from __future__ import annotations

import zipfile
from collections import Counter
from pathlib import Path

import pytest
from lxml import etree

from fmu_helpers import ALL_FMUS, REGISTRY_DIR
from t4ws import container
from t4ws.devtools import registry

SCHEMA_DIR = Path(__import__("fmpy").__file__).parent / "schema"


def _schema(version: str, name: str) -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(SCHEMA_DIR / version / name)))


FMI2 = _schema("fmi2", "fmi2ModelDescription.xsd")
FMI3 = _schema("fmi3", "fmi3ModelDescription.xsd")
FMI3_BUILD = _schema("fmi3", "fmi3BuildDescription.xsd")


def _fmus():
    out = []
    for name in ALL_FMUS:
        e = registry.entry(name, REGISTRY_DIR)
        out.append(pytest.param(Path(e["fmu"]), "2.0", id=f"{name}-fmi2"))
        if e.get("fmi3_fmu"):
            out.append(pytest.param(Path(e["fmi3_fmu"]), "3.0", id=f"{name}-fmi3"))
    return out


def _xml(fmu: Path, member: str = "modelDescription.xml") -> etree._Element:
    assert fmu.is_file(), f"{fmu} missing (make)"
    with zipfile.ZipFile(fmu) as z:
        return etree.fromstring(z.read(member))


def _errors(schema: etree.XMLSchema, root) -> list[str]:
    schema.validate(root)
    return [f"line {e.line}: {e.message}" for e in schema.error_log]


def _duplicates(names) -> list[str]:
    return sorted(n for n, k in Counter(names).items() if k > 1)


def _worded_rules(root, version: str) -> list[str]:
    """The rules the schemas give in their documentation only."""
    problems = []
    if version == "2.0":
        variables = root.findall("ModelVariables/ScalarVariable")
        types = root.findall("TypeDefinitions/SimpleType")
        enums = [(st.get("name"), st.find("Enumeration")) for st in types
                 if st.find("Enumeration") is not None]
        typed = [e for sv in variables for e in sv] + [e for st in types for e in st]
    else:
        variables = [v for v in root.find("ModelVariables")]
        types = list(root.find("TypeDefinitions") if root.find("TypeDefinitions") is not None
                     else [])
        enums = [(t.get("name"), t) for t in types if t.tag == "EnumerationType"]
        typed = variables + types
    type_names = [t.get("name") for t in types]
    units = root.findall("UnitDefinitions/Unit")
    unit_names = [u.get("name") for u in units]
    for what, names in (("variable", [v.get("name") for v in variables]),
                        ("type", type_names), ("unit", unit_names),
                        ("log category", [c.get("name") for c in root.findall(
                            "LogCategories/Category")])):
        for d in _duplicates(names):
            problems.append(f"two {what}s named {d!r}")
    for u in units:
        for d in _duplicates(du.get("name") for du in u.findall("DisplayUnit")):
            problems.append(f"unit {u.get('name')}: two display units {d!r}")
    for tname, enum in enums:
        items = enum.findall("Item")
        for d in _duplicates(i.get("name") for i in items):
            problems.append(f"enumeration {tname}: two items named {d!r}")
        for d in _duplicates(i.get("value") for i in items):
            problems.append(f"enumeration {tname}: two items of value {d}")
    for e in typed:
        if e.get("declaredType") and e.get("declaredType") not in type_names:
            problems.append(f"{e.get('name') or e.getparent().get('name')}: declaredType "
                            f"{e.get('declaredType')!r} is not defined")
        if e.get("unit") and e.get("unit") not in unit_names:
            problems.append(f"{e.get('name') or e.getparent().get('name')}: unit "
                            f"{e.get('unit')!r} is not defined")
    return problems


@pytest.mark.parametrize("fmu, version", _fmus())
def test_model_description_is_valid_against_the_fmi_schema(fmu, version):
    root = _xml(fmu)
    assert root.get("fmiVersion") == version
    assert _errors(FMI2 if version == "2.0" else FMI3, root) == []
    assert _worded_rules(root, version) == []


@pytest.mark.parametrize("fmu, version", [p for p in _fmus() if p.values[1] == "3.0"])
def test_fmi3_build_description_is_valid(fmu, version):
    assert _errors(FMI3_BUILD, _xml(fmu, "sources/buildDescription.xml")) == []


def test_the_container_is_valid_against_the_fmi2_schema():
    fmu = container.ensure_built()
    root = _xml(fmu)
    assert _errors(FMI2, root) == []
    assert _worded_rules(root, "2.0") == []


def test_the_fmi3_schema_allows_unit_on_float64_and_ours_use_it():
    """What a tool refusing ``unit`` in Float64 contradicts: the schema itself."""
    root = _xml(Path(registry.entry("Tractor4WS", REGISTRY_DIR)["fmi3_fmu"]))
    with_unit = [v for v in root.find("ModelVariables") if v.tag == "Float64" and v.get("unit")]
    assert with_unit, "no Float64 variable carries a unit"
    assert _errors(FMI3, root) == []
    bad = etree.fromstring(etree.tostring(root))
    next(v for v in bad.find("ModelVariables") if v.tag == "Float64").set("unitt", "m")
    assert _errors(FMI3, bad), "the schema accepts any attribute: this check proves nothing"


def test_the_worded_rules_catch_a_duplicate_item():
    root = _xml(Path(registry.entry("Tractor4WS", REGISTRY_DIR)["fmi3_fmu"]))
    enum = root.find("TypeDefinitions/EnumerationType[@name='SlipLaw']")
    for _ in range(2):
        enum.append(etree.fromstring('<Item name="i" value="0"/>'))
    assert _errors(FMI3, root) == []      # the schema alone does not see it
    assert _worded_rules(root, "3.0") == ["enumeration SlipLaw: two items named 'i'",
                                          "enumeration SlipLaw: two items of value 0"]
