#!/usr/bin/env python3
"""Build a wheel of the Python package t4ws that carries the built FMUs (`make wheel`).

    python scripts/build_wheel.py [--out dist]

The wheel holds src/t4ws and, in the package's _data/ folder, what a checkout's build/ and
systems/ give it: _data/fmus/<FMU>.fmu (FMI 2.0, linux64 and, where built, win64 binaries),
_data/fmus/fmi3/<FMU>.fmu, the container TractorImplement.fmu and the SSP archive
TractorImplement.ssp, and _data/systems/ (the soil sets, the system description). Installed
from it (`pip install dist/t4ws-*.whl`), t4ws finds its FMUs inside itself (t4ws.paths) and
needs no compiler, no CMake and no checkout: `python -m t4ws turn` runs at once. The FMUs'
binaries are inside the FMU archives, so the wheel itself is pure Python (py3-none-any);
the FMUs run on Linux x86-64 with glibc >= 2.17 and on 64-bit Windows (docs/platforms.md).

It is built from a staging copy in build/wheel/ (pyproject.toml, README.md, LICENSE,
src/t4ws plus _data) with this Python's pip and setuptools, so nothing is added to src/.
Every FMU the build registry lists must be built (`make all systems` first; the Makefile's
wheel target does that).
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"


def fmus_to_ship() -> dict[str, Path]:
    """wheel member under _data/fmus/ -> built file; SystemExit naming what is missing."""
    registry = BUILD / "fmus.json"
    if not registry.is_file():
        raise SystemExit(f"build_wheel.py: error: {registry} missing: run `make` first")
    out = {}
    for e in json.loads(registry.read_text())["fmus"]:
        out[f"{e['name']}.fmu"] = Path(e["fmu"])
        if e.get("fmi3_fmu"):
            out[f"fmi3/{e['name']}.fmu"] = Path(e["fmi3_fmu"])
    out["TractorImplement.fmu"] = BUILD / "TractorImplement.fmu"
    out["TractorImplement.ssp"] = BUILD / "TractorImplement.ssp"
    missing = [str(p) for p in out.values() if not p.is_file()]
    if missing:
        raise SystemExit("build_wheel.py: error: not built: " + ", ".join(missing) +
                         " (run `make all systems`)")
    return out


def stage(dest: Path) -> Path:
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for f in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(ROOT / f, dest / f)
    shutil.copytree(ROOT / "src" / "t4ws", dest / "src" / "t4ws",
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "_data"))
    data = dest / "src" / "t4ws" / "_data"
    for member, src in fmus_to_ship().items():
        (data / "fmus" / member).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, data / "fmus" / member)
    shutil.copytree(ROOT / "systems", data / "systems")
    return dest


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "dist", help="folder of the wheel")
    args = ap.parse_args(argv)
    src = stage(BUILD / "wheel" / "stage")
    args.out.mkdir(parents=True, exist_ok=True)
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                           "--no-build-isolation", "--disable-pip-version-check", "-q",
                           "--wheel-dir", str(args.out), str(src)])
    if done.returncode != 0:
        return done.returncode
    (wheel,) = sorted(args.out.glob("t4ws-*.whl"), key=lambda p: p.stat().st_mtime)[-1:]
    with zipfile.ZipFile(wheel) as z:
        fmus = [n for n in z.namelist() if n.startswith("t4ws/_data/fmus/")]
    print(f"wrote {wheel} ({wheel.stat().st_size / 1e6:.1f} MB, {len(fmus)} FMUs and "
          "archives inside: " + ", ".join(n.removeprefix("t4ws/_data/fmus/") for n in fmus) + ")")
    return 0


if __name__ == "__main__":
    sys.exit(main())
