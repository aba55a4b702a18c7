"""Named choices of the FMUs' integer parameters (steeringMode, driveline.differential, ...).

The FMUs declare these as Integer variables of a SimpleType whose description lists the
items ("twoWheel = 1 (...), fourWheel = 2 (...)"), not as FMI Enumerations, because
libcosim (Open Simulation Platform) ignores Enumeration variables. This module reads the
items back from the modelDescription.xml (through t4ws.model_description, which reads every
XML of the project), so that scripts can say "twoWheel" and the names stay defined in the
XML alone. Real FMI Enumerations are read the same way.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .model_description import choice_items, read_root, simple_types


def type_items(root: ET.Element) -> dict[str, dict[str, int]]:
    """SimpleType name -> {item name: value}, for the types with named choices."""
    return {name: {n: v for n, v, _ in t["items"]}
            for name, t in simple_types(root).items() if t["items"]}


def variable_choices(xml_path: str | Path) -> dict[str, dict[str, int]]:
    """Variable name -> {item name: value} for every variable with named choices."""
    root = read_root(xml_path, fmi_version=None)
    items = type_items(root)
    out = {}
    for sv in root.findall("ModelVariables/ScalarVariable"):
        for elem in sv:
            declared = elem.get("declaredType")
            if declared in items:
                out[sv.get("name")] = items[declared]
            elif declared is None and elem.tag == "Integer":
                # an FMU that copied the variable without its type (the FMU container of
                # t4ws.container): the items are in the variable's own description
                own = {n: v for n, v, _ in choice_items(sv.get("description"))}
                if len(own) >= 2:
                    out[sv.get("name")] = own
    return out
