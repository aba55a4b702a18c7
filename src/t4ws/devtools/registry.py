"""The FMUs of a build: the registry ``<build>/fmus.json`` that ``add_fmu()`` in CMakeLists.txt
writes at configure time, and each FMU's test inputs (``test_inputs.toml`` in its model
directory).

Nothing else lists the FMUs: the Makefile asks ``python -m t4ws.devtools.registry names <build dir>``,
fmu_test/conftest.py parametrizes every per-FMU test over :func:`names`.

    python -m t4ws.devtools.registry names [build dir]     # the FMU names, one line, space-separated
    python -m t4ws.devtools.registry show [build dir]      # the registry as JSON
"""
from __future__ import annotations

import json
import sys
import tomllib
from pathlib import Path

from t4ws import paths

#: The registry's file name inside a CMake build directory.
REGISTRY = "fmus.json"

#: The per-FMU test inputs, beside the FMU's model source.
TEST_INPUTS = "test_inputs.toml"


class RegistryError(RuntimeError):
    """The registry is missing or does not name the FMU asked for."""


def registry_path(build_dir: Path | str | None = None) -> Path:
    return Path(build_dir or paths.BUILD_DIR) / REGISTRY


def load(build_dir: Path | str | None = None, configure: bool = True) -> list[dict]:
    """The registry's entries, in add_fmu() order. A missing registry of the default build
    directory is made first (``make fmus``) when ``configure``; otherwise it is an error."""
    path = registry_path(build_dir)
    if not path.is_file() and configure and path.parent.resolve() == paths.BUILD_DIR.resolve():
        paths.ensure_made(path)
    if not path.is_file():
        raise RegistryError(f"{path} missing: CMake writes it when it configures the build "
                            "(run `make`)")
    return json.loads(path.read_text(encoding="utf-8"))["fmus"]


def names(build_dir: Path | str | None = None) -> tuple[str, ...]:
    return tuple(e["name"] for e in load(build_dir))


def entry(name: str, build_dir: Path | str | None = None) -> dict:
    for e in load(build_dir):
        if e["name"] == name:
            return e
    raise RegistryError(f"no FMU {name!r} in {registry_path(build_dir)} "
                        f"(registered: {', '.join(names(build_dir))}): add_fmu() it in "
                        "CMakeLists.txt")


def xml(name: str, build_dir: Path | str | None = None) -> Path:
    """The FMU's FMI 2.0 modelDescription.xml in the source tree."""
    return Path(entry(name, build_dir)["xml"])


def test_inputs_path(name: str, build_dir: Path | str | None = None) -> Path:
    return Path(entry(name, build_dir)["model_dir"]) / TEST_INPUTS


def test_inputs(name: str, build_dir: Path | str | None = None) -> dict:
    """The FMU's test_inputs.toml as a dict ({} when it has none: every test then falls back
    to the start values or says which table is missing)."""
    path = test_inputs_path(name, build_dir)
    if not path.is_file():
        return {}
    with open(path, "rb") as f:
        return tomllib.load(f)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] not in ("names", "show") or len(argv) > 2:
        print("usage: python -m t4ws.devtools.registry names|show [build dir]", file=sys.stderr)
        return 2
    try:
        entries = load(argv[1] if len(argv) > 1 else None, configure=False)
    except RegistryError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if argv[0] == "names":
        print(" ".join(e["name"] for e in entries))
    else:
        print(json.dumps(entries, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
