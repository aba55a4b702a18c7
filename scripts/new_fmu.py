#!/usr/bin/env python3
"""Add a new FMU to the project from the template scripts/fmu_template/ (docs/development.md,
"Adding an FMU").

    .venv/bin/python scripts/new_fmu.py <Name>

writes sources/models/<Name>/ (modelDescription.xml with a fresh GUID, <Name>_model.c, a
first-order lag to replace with the model, and test_inputs.toml, the values the tests drive
it with), adds its add_fmu() call to CMakeLists.txt and regenerates docs/variables.md. The
next `make` builds it (FMI 2.0 and 3.0 FMUs, win64 DLL, stress drivers, registry entry) and
`make test` runs every per-FMU check on it. Standard library only.
"""
import argparse
import re
import subprocess
import sys
import uuid
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TEMPLATE = Path(__file__).resolve().parent / "fmu_template"

#: The line of CMakeLists.txt above which the add_fmu() call goes.
MARKER = "# (scripts/new_fmu.py adds a new FMU's add_fmu() call above this line)"

#: template file -> file name in sources/models/<Name>/
FILES = {"modelDescription.xml": "modelDescription.xml", "model.c": "{name}_model.c",
         "test_inputs.toml": "test_inputs.toml"}


def add_fmu_call(name: str) -> str:
    return (f"add_fmu({name}\n"
            f"  XML sources/models/{name}/modelDescription.xml\n"
            f"  MODEL_SOURCE sources/models/{name}/{name}_model.c)\n\n")


def new_fmu(name: str, repo: Path = REPO) -> Path:
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
        raise ValueError(f"{name!r}: an FMU name is a C identifier (letters, digits, _), "
                         "starting with a letter")
    cmake = repo / "CMakeLists.txt"
    text = cmake.read_text(encoding="utf-8")
    if re.search(rf"^\s*add_fmu\({re.escape(name)}\b", text, re.M):
        raise ValueError(f"CMakeLists.txt already has add_fmu({name} ...)")
    if MARKER not in text:
        raise ValueError(f"CMakeLists.txt has no line {MARKER!r}")
    model_dir = repo / "sources" / "models" / name
    if model_dir.exists():
        raise ValueError(f"{model_dir} exists already")
    model_dir.mkdir(parents=True)
    guid = str(uuid.uuid4())
    for src, dst in FILES.items():
        body = (TEMPLATE / src).read_text(encoding="utf-8")
        body = body.replace("@NAME@", name).replace("@GUID@", guid)
        (model_dir / dst.format(name=name)).write_text(body, encoding="utf-8")
    cmake.write_text(text.replace(MARKER, add_fmu_call(name) + MARKER), encoding="utf-8")
    done = subprocess.run([sys.executable, str(repo / "scripts" / "gen_readme_tables.py")],
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"gen_readme_tables.py failed:\n{done.stdout}{done.stderr}")
    return model_dir


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("name", help="the FMU's modelIdentifier (a C identifier)")
    args = ap.parse_args(argv)
    try:
        model_dir = new_fmu(args.name)
    except (ValueError, RuntimeError) as e:
        print(f"new_fmu.py: error: {e}", file=sys.stderr)
        return 1
    rel = model_dir.relative_to(REPO)
    print(f"added {rel}/ (modelDescription.xml, {args.name}_model.c, test_inputs.toml), its "
          f"add_fmu() in CMakeLists.txt, its table in docs/variables.md.\n"
          f"Next: write the model (physics in sources/physics/, listed in add_fmu's "
          f"PHYSICS_SOURCES and the XML's <SourceFiles>), then `make test`.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
