#!/usr/bin/env python3
"""Generate <modelIdentifier>_vars.h from an FMI 2.0 modelDescription.xml (stdlib only).

The header gives the C side its variable table (see sources/fmi2/fmu_model.h):

    enum { VR_<name with non-identifier characters as '_'> = <vr>, ..., FMU_NVARS = <n> };
    #define FMU_GUID "..."            #define FMU_MODEL_IDENTIFIER "..."
    static const FmuVarInfo FMU_VARS[FMU_NVARS] = { ... };   /* indexed by value reference */

It refuses (exit status 1, a message per problem) an XML whose value references are not
unique and contiguous from 0, whose ModelStructure/Outputs or InitialUnknowns do not list
exactly the outputs (1-based indices into ModelVariables), or whose start values lie outside
their declared ranges: the XML and the C cannot drift apart.

Usage: gen_vars.py modelDescription.xml --out-dir DIR   (writes DIR/<modelIdentifier>_vars.h)
The parsing functions are reused by package_fmu.py and gen_readme_tables.py.
"""
import argparse
import math
import re
import sys
import xml.etree.ElementTree as ET

TYPES = ("Real", "Integer", "Enumeration", "Boolean", "String")
# one item of an Integer type's description: "twoWheel = 1 (2WS ...), fourWheel = 2 (...)"
CHOICE_ITEM = re.compile(r"\s*([A-Za-z_]\w*)\s*=\s*(-?\d+)\s*(?:\((.*)\))?\s*", re.S)


def _split_top_level(text, sep):
    """text split at each `sep` outside parentheses."""
    parts, depth, start = [], 0, 0
    for i, c in enumerate(text):
        depth += (c == "(") - (c == ")")
        if c == sep and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return parts


def choice_items(description):
    """The named choices listed by a description: its list "name = value (meaning), name =
    value (meaning), ..." (after an optional "Label:"), split at the commas outside
    parentheses. Only that list counts: an "i = 0" inside a meaning's parentheses or in
    text after the list is no item. [(name, value, meaning)], [] when there is no list.
    (src/t4ws/choices.py has the same rule; fmu_test/test_choice_items.py holds them equal.)"""
    for text in (description, ":".join(_split_top_level(description, ":")[1:])):
        items = []
        for part in _split_top_level(text, ","):
            m = CHOICE_ITEM.fullmatch(part)
            if m is None:
                break
            items.append((m[1], int(m[2]), (m[3] or "").strip()))
        if items:
            return items
    return []
CAUSALITIES = ("parameter", "calculatedParameter", "input", "output", "local", "independent")
VARIABILITIES = ("constant", "fixed", "tunable", "discrete", "continuous")


class ModelDescriptionError(Exception):
    """The XML is not one the project's FMI layer can serve."""


class Variable:
    def __init__(self, **kw):
        self.__dict__.update(kw)


def _float(text, what):
    try:
        return float(text)
    except (TypeError, ValueError):
        raise ModelDescriptionError(f"{what}: {text!r} is not a number")


def _parse_start(kind, text, name):
    if text is None:
        return None
    if kind == "Boolean":
        if text not in ("true", "false", "1", "0"):
            raise ModelDescriptionError(f"{name}: Boolean start {text!r}")
        return 1.0 if text in ("true", "1") else 0.0
    if kind == "String":
        return None
    return _float(text, f"{name} start")


def load_model_description(path):
    """Parse and check the XML; returns a dict with identifier, guid, variables (sorted by
    value reference), units, types, source_files, log_categories, default_experiment.
    Every problem found is reported at once (ModelDescriptionError, one line each)."""
    root = _fmi2_root(path)
    problems = []
    guid, identifier, source_files = _co_simulation(root, path, problems)
    simple_types = _simple_types(root)
    problems += _choice_problems(simple_types)
    units = _units(root)
    variables = []
    for index, sv in enumerate(root.findall("ModelVariables/ScalarVariable"), start=1):
        v = _variable(index, sv, simple_types, problems)
        if v is not None:
            variables.append(v)
    problems += _value_reference_problems(variables)
    problems += _structure_problems(root, variables)
    problems += _dependency_problems(root, variables)
    if problems:
        raise ModelDescriptionError(f"{path}:\n  " + "\n  ".join(problems))

    de = root.find("DefaultExperiment")
    return {
        "identifier": identifier,
        "guid": guid,
        "model_name": root.get("modelName", identifier),
        "description": root.get("description", ""),
        "variables": sorted(variables, key=lambda v: v.vr),
        "simple_types": simple_types,
        "units": units,
        "source_files": source_files,
        "log_categories": [c.get("name") for c in root.findall("LogCategories/Category")],
        "default_experiment": dict(de.attrib) if de is not None else {},
    }


def _fmi2_root(path):
    """The parsed XML's root element; ModelDescriptionError unless it is FMI 2.0."""
    root = ET.parse(path).getroot()
    if root.tag != "fmiModelDescription" or root.get("fmiVersion") != "2.0":
        raise ModelDescriptionError(f"{path}: not an FMI 2.0 modelDescription")
    return root


def _co_simulation(root, path, problems):
    """(guid, modelIdentifier, source files): the GUID present, a CoSimulation element whose
    modelIdentifier is a C identifier (the header's names are made from it)."""
    guid = root.get("guid")
    if not guid:
        problems.append("no guid attribute")
    cs = root.find("CoSimulation")
    if cs is None or not cs.get("modelIdentifier"):
        raise ModelDescriptionError(f"{path}: no CoSimulation element with a modelIdentifier")
    identifier = cs.get("modelIdentifier")
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", identifier):
        problems.append(f"modelIdentifier {identifier!r} is not a C identifier")
    return guid, identifier, [f.get("name") for f in cs.findall("SourceFiles/File")]


def _simple_types(root):
    """TypeDefinitions: name -> {kind, attrs, items [(name, value, description)]}."""
    simple_types = {}
    for st in root.findall("TypeDefinitions/SimpleType"):
        (elem,) = list(st)
        info = {"kind": elem.tag, "attrs": dict(elem.attrib), "items": []}
        if elem.tag == "Enumeration":
            info["items"] = [(it.get("name"), int(it.get("value")), it.get("description", ""))
                             for it in elem.findall("Item")]
        elif elem.tag == "Integer":
            # named choices declared as an Integer type (libcosim ignores Enumerations):
            # the items are listed in the type's description as "name = value (...)"
            info["items"] = choice_items(st.get("description", ""))
        simple_types[st.get("name")] = info
    return simple_types


def _choice_problems(simple_types):
    """The items of a named-choice type: names and values unique, every value inside the
    type's min/max (the range the FMU accepts), every value of that range named."""
    problems = []
    for tname, t in simple_types.items():
        items = t["items"]
        if not items:
            continue
        names = [n for n, _, _ in items]
        values = [v for _, v, _ in items]
        if len(set(names)) != len(names) or len(set(values)) != len(values):
            problems.append(f"type {tname}: items {names} = {values} are not unique")
        try:
            lo = int(t["attrs"].get("min", min(values)))
            hi = int(t["attrs"].get("max", max(values)))
        except ValueError:
            problems.append(f"type {tname}: min/max {t['attrs']} are not integers")
            continue
        if sorted(set(values)) != list(range(lo, hi + 1)):
            problems.append(f"type {tname}: items {dict(zip(names, values))} do not name "
                            f"exactly the values {lo}..{hi} of its min/max")
    return problems


def _units(root):
    """UnitDefinitions: unit -> {"display": {display unit: factor}}."""
    units = {}
    for u in root.findall("UnitDefinitions/Unit"):
        units[u.get("name")] = {
            "display": {d.get("name"): _float(d.get("factor", "1"), "factor")
                        for d in u.findall("DisplayUnit")}}
    return units


def _variable(index, sv, simple_types, problems):
    """One ScalarVariable (index: its 1-based position) as a Variable, its problems appended;
    None when it has no single type element or no integer value reference."""
    name = sv.get("name")
    elems = [e for e in sv if e.tag in TYPES]
    if len(elems) != 1:
        problems.append(f"{name}: needs exactly one type element")
        return None
    elem = elems[0]
    kind = elem.tag
    declared = simple_types.get(elem.get("declaredType"), {"attrs": {}, "items": []})
    attrs = dict(declared["attrs"])
    attrs.update(elem.attrib)
    causality = sv.get("causality", "local")
    variability = sv.get("variability", "continuous")
    if causality not in CAUSALITIES:
        problems.append(f"{name}: causality {causality!r}")
    if variability not in VARIABILITIES:
        problems.append(f"{name}: variability {variability!r}")
    try:
        vr = int(sv.get("valueReference"))
    except (TypeError, ValueError):
        problems.append(f"{name}: valueReference {sv.get('valueReference')!r}")
        return None
    lo, hi = _declared_range(name, kind, attrs, declared["items"])
    start = _parse_start(kind, elem.get("start"), name)
    problems += _start_problems(name, causality, start, lo, hi, declared["items"],
                                elem.get("declaredType"))
    return Variable(
        name=name, vr=vr, index=index, kind=kind, causality=causality,
        variability=variability, start=start if start is not None else 0.0,
        min=lo, max=hi, unit=attrs.get("unit", ""),
        display_unit=attrs.get("displayUnit", ""),
        declared_type=elem.get("declaredType", ""),
        initial=sv.get("initial"), description=sv.get("description", ""))


def _declared_range(name, kind, attrs, items):
    """[min, max] of a variable: its own or its type's min/max, else its type's items' range;
    a Boolean is [0, 1]; unbounded sides are infinite."""
    lo, hi = -math.inf, math.inf
    if "min" in attrs:
        lo = _float(attrs["min"], f"{name} min")
    elif items:
        lo = min(v for _, v, _ in items)
    if "max" in attrs:
        hi = _float(attrs["max"], f"{name} max")
    elif items:
        hi = max(v for _, v, _ in items)
    if kind == "Boolean":
        lo, hi = 0.0, 1.0
    return lo, hi


def _start_problems(name, causality, start, lo, hi, items, declared_type):
    """A start value in the declared range, an item of a choice type, present for a parameter
    or an input."""
    problems = []
    if start is not None and not lo <= start <= hi:
        problems.append(f"{name}: start {start} outside [{lo}, {hi}]")
    if start is not None and items and int(start) not in [v for _, v, _ in items]:
        problems.append(f"{name}: start {start} is not an item of {declared_type}")
    if causality in ("parameter", "input") and start is None:
        problems.append(f"{name}: a {causality} needs a start value")
    return problems


def _value_reference_problems(variables):
    """Value references unique and contiguous from 0 (the C table is indexed by them), and
    one C name VR_... per variable."""
    problems = []
    vrs = sorted(v.vr for v in variables)
    if vrs != list(range(len(variables))):
        dup = sorted({x for x in vrs if vrs.count(x) > 1})
        problems.append("value references must be unique and contiguous from 0: "
                        f"got {vrs}" + (f" (duplicates {dup})" if dup else ""))
    cnames = [c_name(v.name) for v in variables]
    if len(set(cnames)) != len(cnames):
        problems.append("two variable names map to the same C name VR_...")
    return problems


def _structure_problems(root, variables):
    """ModelStructure/Outputs lists exactly the outputs, InitialUnknowns exactly the
    calculated outputs and calculated parameters (1-based indices, ascending)."""
    problems = []
    outputs = [v.index for v in variables if v.causality == "output"]
    listed = [int(u.get("index")) for u in root.findall("ModelStructure/Outputs/Unknown")]
    if listed != outputs:
        problems.append(f"ModelStructure/Outputs lists indices {listed}, "
                        f"but the outputs are at indices {outputs} (1-based, ascending)")
    initial_unknowns = [v.index for v in variables
                        if (v.causality == "output" and v.initial in (None, "approx", "calculated"))
                        or v.causality == "calculatedParameter"]
    listed = [int(u.get("index")) for u in root.findall("ModelStructure/InitialUnknowns/Unknown")]
    if listed != initial_unknowns:
        problems.append(f"ModelStructure/InitialUnknowns lists indices {listed}, expected "
                        f"{initial_unknowns} (the calculated outputs and calculated parameters)")
    return problems


def _dependency_problems(root, variables):
    """ModelStructure dependencies (FMI 2.0 section 2.2.8): 1-based indices, ascending, no
    duplicates; an output depends on inputs (or the independent variable) only; an initial
    unknown on inputs, parameters (initial exact) or the independent variable;
    dependenciesKind, when present, as long as dependencies."""
    by_index = {v.index: v for v in variables}
    problems = []
    for section, allowed in (("Outputs", ("input", "independent")),
                             ("InitialUnknowns", ("input", "parameter", "independent"))):
        for u in root.findall(f"ModelStructure/{section}/Unknown"):
            if u.get("dependencies") is not None:
                problems += _unknown_dependency_problems(section, allowed, u, by_index)
    return problems


def _unknown_dependency_problems(section, allowed, u, by_index):
    """The problems of one <Unknown> with a dependencies attribute (_dependency_problems)."""
    text = u.get("dependencies")
    who = by_index.get(int(u.get("index"))) if u.get("index", "").isdigit() else None
    label = f"ModelStructure/{section} {who.name if who else u.get('index')}"
    try:
        deps = [int(x) for x in text.split()]
    except ValueError:
        return [f"{label}: dependencies {text!r} are not indices"]
    problems = []
    if deps != sorted(set(deps)):
        problems.append(f"{label}: dependencies must be ascending without duplicates")
    for d in deps:
        known = by_index.get(d)
        if known is None:
            problems.append(f"{label}: dependency index {d} is no variable")
        elif known.causality not in allowed or (known.causality == "parameter" and
                                                known.initial not in (None, "exact")):
            problems.append(f"{label}: depends on {known.name} ({known.causality}), "
                            f"but only on {' or '.join(allowed)} variables")
    kind = u.get("dependenciesKind")
    if kind is not None and len(kind.split()) != len(deps):
        problems.append(f"{label}: dependenciesKind and dependencies differ in length")
    return problems


def c_name(name):
    """VR_ name of a variable: '.' and other non-identifier characters become '_'."""
    return "VR_" + re.sub(r"[^A-Za-z0-9_]", "_", name)


def c_double(x):
    if x == math.inf:
        return "HUGE_VAL"
    if x == -math.inf:
        return "-HUGE_VAL"
    return repr(float(x))


def c_string(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


_C_TYPE = {"Real": "FMU_REAL", "Integer": "FMU_INTEGER", "Enumeration": "FMU_ENUMERATION",
           "Boolean": "FMU_BOOLEAN", "String": "FMU_STRING"}
_C_CAUSALITY = {"parameter": "FMU_PARAMETER", "calculatedParameter": "FMU_CALCULATED_PARAMETER",
                "input": "FMU_INPUT", "output": "FMU_OUTPUT", "local": "FMU_LOCAL",
                "independent": "FMU_INDEPENDENT"}
_C_VARIABILITY = {"constant": "FMU_CONSTANT", "fixed": "FMU_FIXED", "tunable": "FMU_TUNABLE",
                  "discrete": "FMU_DISCRETE", "continuous": "FMU_CONTINUOUS"}


def render_header(md, xml_name="modelDescription.xml"):
    ident = md["identifier"]
    guard = f"{ident.upper()}_VARS_H"
    lines = [
        f"/* {ident}_vars.h: generated by scripts/gen_vars.py from {xml_name}. Do not edit:",
        " * change the XML and rebuild. */",
        f"#ifndef {guard}",
        f"#define {guard}",
        "",
        "#include <math.h>",
        '#include "fmu_model.h"',
        "",
        f"#define FMU_GUID {c_string(md['guid'])}",
        f"#define FMU_MODEL_IDENTIFIER {c_string(ident)}",
        "",
        "enum {",
    ]
    for v in md["variables"]:
        unit = f", {v.unit}" if v.unit else ""
        lines.append(f"    {c_name(v.name)} = {v.vr}, /* {v.causality}, {v.variability}{unit} */")
    lines += [f"    FMU_NVARS = {len(md['variables'])}", "};", ""]
    for tname, t in sorted(md["simple_types"].items()):
        for item, value, _ in t["items"]:
            lines.append(f"#define {re.sub(r'[^A-Za-z0-9_]', '_', tname).upper()}_"
                         f"{re.sub(r'[^A-Za-z0-9_]', '_', item).upper()} {value}")
    lines += ["", "static const FmuVarInfo FMU_VARS[FMU_NVARS] = {"]
    for v in md["variables"]:
        lines.append(f"    {{ {c_string(v.name)}, {c_name(v.name)}, {_C_TYPE[v.kind]}, "
                     f"{_C_CAUSALITY[v.causality]}, {_C_VARIABILITY[v.variability]}, "
                     f"{c_double(v.start)}, {c_double(v.min)}, {c_double(v.max)}, "
                     f"{c_string(v.unit)} }},")
    lines += ["};", "", "#endif", ""]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("xml")
    ap.add_argument("--out-dir", required=True)
    args = ap.parse_args(argv)
    try:
        md = load_model_description(args.xml)
    except (ModelDescriptionError, ET.ParseError) as e:
        print(f"gen_vars.py: error: {e}", file=sys.stderr)
        return 1
    out = f"{args.out_dir}/{md['identifier']}_vars.h"
    text = render_header(md)
    try:
        with open(out, encoding="utf-8") as f:
            if f.read() == text:
                return 0   # unchanged: keep the timestamp, no rebuild
    except OSError:
        pass
    with open(out, "w", encoding="utf-8") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
