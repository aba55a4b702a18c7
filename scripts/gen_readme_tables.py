#!/usr/bin/env python3
"""Rewrite README.md's variable tables from the FMUs' modelDescription.xml files (stdlib only).

Each table lives between the markers
    <!-- BEGIN VARS <modelIdentifier> -->   and   <!-- END VARS <modelIdentifier> -->
and is generated from that FMU's XML (the top-level modelDescription.xml or
sources/models/*/modelDescription.xml). With --check nothing is written; the exit status is 1
if the README is out of date (the test suite runs that).

    python3 scripts/gen_readme_tables.py [--check] [--readme README.md]
"""
import argparse
import math
import os
import re
import sys
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gen_vars import load_model_description  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
MARKER = re.compile(r"(<!-- BEGIN VARS (\w+) -->\n)(.*?)(<!-- END VARS \2 -->)", re.S)


def model_descriptions(repo=REPO):
    """modelIdentifier -> parsed XML, for every FMU XML of the repository."""
    found = {}
    for xml in [repo / "modelDescription.xml", *sorted(repo.glob("sources/models/*/modelDescription.xml"))]:
        if xml.is_file():
            md = load_model_description(str(xml))
            found[md["identifier"]] = (xml.relative_to(repo), md)
    return found


def _num(x):
    if x in (math.inf, -math.inf):
        return ""
    return f"{x:.10g}"


def _cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def render_table(xml_path, md):
    factors = {u: d for u, info in md["units"].items() for d in [info["display"]]}
    items = {name: {v: n for n, v, _ in t["items"]} for name, t in md["simple_types"].items()}
    lines = [f"Generated from `{xml_path}` by `scripts/gen_readme_tables.py`.", "",
             "| name | causality | variability | unit | start | min | max | description |",
             "|---|---|---|---|---|---|---|---|"]
    for v in md["variables"]:
        choices = items.get(v.declared_type, {})
        unit = v.unit or ("enum" if v.kind == "Enumeration" or choices else v.kind)
        start = _num(v.start) if v.causality in ("input", "parameter") else ""
        lo, hi = _num(v.min), _num(v.max)
        if choices and start:
            start = f"{int(v.start)} ({choices.get(int(v.start), '?')})"
        elif v.kind == "Boolean" and start:
            start, lo, hi = ("true" if v.start else "false"), "", ""
        factor = factors.get(v.unit, {}).get(v.display_unit)
        if factor and start:
            start += f" ({v.start * factor:.6g} {v.display_unit})"
        if factor:
            unit += f" (display {v.display_unit})"
        lines.append("| " + " | ".join(_cell(c) for c in (
            f"`{v.name}`", v.causality, v.variability, unit, start, lo, hi, v.description)) + " |")
    return "\n".join(lines) + "\n"


def update(text, found):
    problems = []

    def replace(m):
        ident = m.group(2)
        if ident not in found:
            problems.append(f"README has a table for {ident}, but no modelDescription.xml of it")
            return m.group(0)
        return m.group(1) + render_table(*found[ident]) + m.group(4)

    return MARKER.sub(replace, text), problems


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only report whether README is current")
    ap.add_argument("--readme", default=str(REPO / "README.md"))
    args = ap.parse_args(argv)
    readme = Path(args.readme)
    text = readme.read_text(encoding="utf-8")
    new, problems = update(text, model_descriptions())
    for p in problems:
        print(f"gen_readme_tables.py: error: {p}", file=sys.stderr)
    if problems:
        return 1
    if new == text:
        return 0
    if args.check:
        print(f"{readme} is out of date: run python3 scripts/gen_readme_tables.py",
              file=sys.stderr)
        return 1
    readme.write_text(new, encoding="utf-8")
    print(f"updated {readme}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
