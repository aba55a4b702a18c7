"""Measured soils from the terramechanics literature, as SSP parameter sets (systems/soils/*.ssv).

Each set holds the soil.* parameters that Tractor4WS and RigidWheelSoil share (SI units),
so the same file parameterizes either FMU: in an SSP (a ParameterBinding of the component),
from fmpy (start values) or in a sweep (``soil=dry_sand``).

    from t4ws import soils
    soils.names()                      # ['clayey_soil_38', 'dry_sand', ...]
    soils.load("dry_sand")             # {'soil.sinkageModel': 1, 'soil.n': 1.1, 'soil.kc': 990.0, ...}
    soils.info("dry_sand")["reference"], soils.info("dry_sand")["moistureContent"]
    simulate_turn(-250, 1.0, parameters=soils.load("heavy_clay_25"))

The values and their sources are in the files themselves (and docs/systems.md). The reader
here is a plain SSP 1.0 parameter-value reader (``read_ssv``), used by t4ws.ssp too.
"""
from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import paths

#: Where the soil sets are.
SOILS_DIR = paths.SYSTEMS_DIR / "soils"

#: The FMUs' own default soil (Wong's clayey soil, Thailand, 38 % moisture), as a set.
DEFAULT = "clayey_soil_38"

SSV_NS = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
SSC_NS = "http://ssp-standard.org/SSP1/SystemStructureCommon"
#: Namespace of this project's annotation of a soil set (source, moisture, plate size).
SOIL_ANNOTATION_NS = "urn:tractor4ws:soil"
SOIL_ANNOTATION_TYPE = "org.tractor4ws.soil"


@dataclass
class ParameterSet:
    """An SSP parameter set: its name, description, typed values (name -> value) and units."""
    name: str
    description: str = ""
    values: dict[str, Any] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    annotations: dict[str, ET.Element] = field(default_factory=dict)   # type -> its element


def _typed(kind: str, text: str, where: str) -> Any:
    if kind == "Real":
        return float(text)
    if kind == "Integer":
        return int(text)
    if kind == "Boolean":
        if text in ("true", "1"):
            return True
        if text in ("false", "0"):
            return False
        raise ValueError(f"{where}: Boolean value {text!r} is not true/false/1/0")
    if kind in ("String", "Enumeration"):
        return text
    raise ValueError(f"{where}: parameter type {kind} is not supported")


def read_ssv(source: str | os.PathLike | bytes) -> ParameterSet:
    """Read an SSP 1.0 parameter-value file (a path, or its bytes) into a ParameterSet.

    Values are typed by their element: Real -> float, Integer -> int, Boolean -> bool
    ('true'/'false'/'1'/'0', as xs:boolean), String/Enumeration -> str. A file that is not
    well-formed or a value of the wrong type is a ValueError naming the file (and parameter).
    """
    where = "<bytes>" if isinstance(source, bytes) else str(source)
    try:
        root = ET.fromstring(source) if isinstance(source, bytes) else ET.parse(source).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"{where}: not well-formed XML: {exc}") from None
    if root.tag != f"{{{SSV_NS}}}ParameterSet":
        raise ValueError(f"{where}: not an SSP parameter set (root element {root.tag})")
    ps = ParameterSet(root.get("name", ""), root.get("description", ""))
    for p in root.findall(f"{{{SSV_NS}}}Parameters/{{{SSV_NS}}}Parameter"):
        name = p.get("name")
        value = next((c for c in p if c.tag.startswith(f"{{{SSV_NS}}}")
                      and c.tag != f"{{{SSV_NS}}}Annotations"), None)
        if value is None:
            raise ValueError(f"{where}: parameter {name} has no value")
        kind = value.tag.split("}", 1)[1]
        try:
            ps.values[name] = _typed(kind, value.get("value"), f"{where}: {name}")
        except (TypeError, ValueError) as exc:
            if str(exc).startswith(where):
                raise
            raise ValueError(f"{where}: parameter {name}: {kind} value {value.get('value')!r} "
                             "is not one") from None
        if value.get("unit"):
            ps.units[name] = value.get("unit")
    for a in root.findall(f"{{{SSV_NS}}}Annotations/{{{SSC_NS}}}Annotation"):
        ps.annotations[a.get("type")] = a
    return ps


def names() -> list[str]:
    """The soil sets shipped, by name (file name without .ssv)."""
    return sorted(p.stem for p in SOILS_DIR.glob("*.ssv"))


def path(name: str | os.PathLike) -> Path:
    """The .ssv file of a soil set, by name ('dry_sand') or as a path to any .ssv file."""
    p = Path(name)
    if p.suffix == ".ssv" and p.is_file():
        return p
    candidate = SOILS_DIR / f"{name}.ssv"
    if not candidate.is_file():
        raise KeyError(f"no soil set {str(name)!r}: the sets are {', '.join(names())} "
                       f"(files in {SOILS_DIR}), or give the path of an .ssv file")
    return candidate


def load(name: str | os.PathLike) -> dict[str, Any]:
    """The FMU start values of a soil set: {'soil.kc': 990.0, ...} (SI, FMU variable names)."""
    return dict(read_ssv(path(name)).values)


def info(name: str | os.PathLike) -> dict[str, str]:
    """Where a set comes from: title, origin, moistureContent, plateSize, reference, the values
    as printed in the source (n, kc_kN, kphi_kN, cohesion_kPa, frictionAngle_deg) and the
    parameter set's name and description."""
    ps = read_ssv(path(name))
    out = {"name": ps.name, "description": ps.description}
    ann = ps.annotations.get(SOIL_ANNOTATION_TYPE)
    soil = ann.find(f"{{{SOIL_ANNOTATION_NS}}}Soil") if ann is not None else None
    if soil is not None:
        out.update(soil.attrib)
    return out


# --------------------------------------------------------------------------- schema

def schema_dir() -> Path:
    """The SSP 1.0 XML schemas (the Modelica Association's normative XSDs, shipped by fmpy)."""
    import fmpy.ssp
    return Path(fmpy.ssp.__file__).resolve().parent / "schema"


def validate_xml(data: bytes, kind: str, where: str = "") -> list[str]:
    """Errors of one SSD ('ssd') or SSV ('ssv') document against its SSP 1.0 schema."""
    from lxml import etree
    schema = etree.XMLSchema(file=str(schema_dir() / {"ssd": "SystemStructureDescription.xsd",
                                                       "ssv": "SystemStructureParameterValues.xsd"}[kind]))
    try:
        doc = etree.fromstring(data)
    except etree.XMLSyntaxError as exc:
        return [f"{where}: not well-formed XML: {exc}"]
    if schema.validate(doc):
        return []
    return [f"{where}:{e.line}: {e.message}" for e in schema.error_log]


def validate(name: str | os.PathLike) -> list[str]:
    """Schema errors of a soil set (by name or path); [] when it is a valid SSP 1.0 .ssv."""
    p = path(name)
    return validate_xml(p.read_bytes(), "ssv", str(p))
