"""Named choices of the FMUs' integer parameters (steeringMode, driveline.differential, ...).

The FMUs declare these as Integer variables of a SimpleType whose description lists the
items ("twoWheel = 1 (...), fourWheel = 2 (...)"), not as FMI Enumerations, because
libcosim (Open Simulation Platform) ignores Enumeration variables. This module reads the
items back from the modelDescription.xml, so that scripts can say "twoWheel" and the
names stay defined in the XML alone. Real FMI Enumerations are read the same way.
"""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

_ITEM = re.compile(r"\s*([A-Za-z_]\w*)\s*=\s*(-?\d+)\s*(?:\((.*)\))?\s*", re.S)


def _split_top_level(text: str, sep: str) -> list[str]:
    """text split at each `sep` outside parentheses."""
    parts, depth, start = [], 0, 0
    for i, c in enumerate(text):
        depth += (c == "(") - (c == ")")
        if c == sep and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return parts


def description_items(description: str) -> dict[str, int]:
    """The named choices a description lists: "name = value (meaning), name = value
    (meaning), ..." (after an optional "Label:"), split at the commas outside parentheses.
    Only that list counts: an "i = 0" inside a meaning or after the list is no item.
    {} when the description lists none. (scripts/gen_vars.py's choice_items, which the
    FMUs' C headers and FMI 3.0 Enumerations are made from, has the same rule.)"""
    for text in (description, ":".join(_split_top_level(description, ":")[1:])):
        items: dict[str, int] = {}
        for part in _split_top_level(text, ","):
            m = _ITEM.fullmatch(part)
            if m is None:
                break
            items[m[1]] = int(m[2])
        if items:
            return items
    return {}


def type_items(root: ET.Element) -> dict[str, dict[str, int]]:
    """SimpleType name -> {item name: value}."""
    out: dict[str, dict[str, int]] = {}
    for st in root.findall("TypeDefinitions/SimpleType"):
        elem = next(iter(st), None)
        if elem is None:
            continue
        if elem.tag == "Enumeration":
            out[st.get("name")] = {it.get("name"): int(it.get("value")) for it in elem.findall("Item")}
        elif elem.tag == "Integer":
            items = description_items(st.get("description", ""))
            if items:
                out[st.get("name")] = items
    return out


def variable_choices(xml_path: str | Path) -> dict[str, dict[str, int]]:
    """Variable name -> {item name: value} for every variable with named choices."""
    root = ET.parse(str(xml_path)).getroot()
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
                own = description_items(sv.get("description", ""))
                if len(own) >= 2:
                    out[sv.get("name")] = own
    return out
