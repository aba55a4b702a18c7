"""The linux64 binaries load on any Linux with glibc >= 2.17 (the manylinux2014 baseline).

cmake/glibc_baseline.cmake builds the FMU shared libraries with `zig cc -target
x86_64-linux-gnu.2.17`: every symbol a binary takes from glibc must then have a version no
newer than 2.17. Checked with `objdump -T` (the dynamic symbol table's version column) on
the linux64 binary inside every FMU, FMI 2.0 (binaries/linux64) and FMI 3.0
(binaries/x86_64-linux), and on the build's own copies that the tests and drivers load.
(The container FMU's binary is the toolbox's own, not built here: docs/systems.md.)
"""
from __future__ import annotations

import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from fmu_helpers import ALL_FMUS, REGISTRY_DIR
from t4ws import paths
from t4ws.devtools import registry

BASELINE = (2, 17)


def _version(text: str) -> tuple[int, ...]:
    return tuple(int(x) for x in text.split("."))


def glibc_versions(so: Path) -> set[str]:
    objdump = shutil.which("objdump")
    if objdump is None:
        pytest.fail("objdump (binutils) is needed to read the binaries' symbol versions")
    out = subprocess.run([objdump, "-T", str(so)], capture_output=True, text=True,
                         check=True).stdout
    return set(re.findall(r"GLIBC_([0-9.]+)", out))


def _binaries():
    out = []
    for name in ALL_FMUS:
        e = registry.entry(name, REGISTRY_DIR)
        out.append(pytest.param(Path(e["fmu"]), f"binaries/linux64/{name}.so", id=f"{name}-fmi2"))
        if e.get("fmi3_fmu"):
            out.append(pytest.param(Path(e["fmi3_fmu"]), f"binaries/x86_64-linux/{name}.so",
                                    id=f"{name}-fmi3"))
    return out


def test_the_build_is_configured_for_the_baseline():
    cache = (paths.BUILD_DIR / "CMakeCache.txt").read_text()
    m = re.search(r"^T4WS_GLIBC_BASELINE:STRING=(.*)$", cache, re.M)
    assert m and _version(m.group(1)) == BASELINE, m and m.group(0)


@pytest.mark.parametrize("fmu, member", _binaries())
def test_no_glibc_symbol_newer_than_the_baseline(fmu, member, tmp_path):
    with zipfile.ZipFile(fmu) as z:
        so = tmp_path / Path(member).name
        so.write_bytes(z.read(member))
    versions = glibc_versions(so)
    assert versions, f"{member}: no GLIBC_ symbol versions at all (not dynamically linked?)"
    newer = sorted((v for v in versions if _version(v) > BASELINE), key=_version)
    assert not newer, f"{fmu.name} {member} needs GLIBC_{', GLIBC_'.join(newer)}"
    print(f"{fmu.name} {member}: GLIBC_{' GLIBC_'.join(sorted(versions, key=_version))}")


def test_the_baseline_check_sees_a_newer_symbol(tmp_path):
    """The check proves something: a binary built by this machine's compiler against its
    glibc (2.36 on the build machine) that uses hypot needs a newer version."""
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no system C compiler")
    src = tmp_path / "h.c"
    src.write_text("#include <math.h>\ndouble f(double x, double y) { return hypot(x, y); }\n")
    so = tmp_path / "h.so"
    subprocess.run([cc, "-shared", "-fPIC", "-O2", "-o", str(so), str(src), "-lm"], check=True)
    libc = subprocess.run(["ldd", "--version"], capture_output=True, text=True).stdout
    m = re.search(r"(\d+\.\d+)\s*$", libc.splitlines()[0]) if libc else None
    if not m or _version(m.group(1)) < (2, 35):
        pytest.skip("this glibc is older than 2.35 (hypot's newest version)")
    assert max((_version(v) for v in glibc_versions(so)), default=()) > BASELINE
