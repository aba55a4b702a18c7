"""Helpers the test modules share, each in this one home (fixtures are in conftest.py; the FMI
2.0 master of the tests is fmu_slave.Slave).

- ``built_fmu``: an FMU from where the ``any_fmu`` fixture takes them (build/ or T4WS_FMU_DIR);
- ``FMI2_CS_API``: every function of the FMI 2.0 co-simulation API;
- ``POLYNOMIAL``: a rising polynomial pressure-sinkage law;
- the serialized FMU state (layout in sources/fmu/fmu_core.c, the FMI 3 one the same with its
  own opening): ``fnv1a`` (its checksum), ``state_value_offset`` (where the values start),
  ``with_doubles`` (a state with some doubles replaced and the checksum recomputed: what anyone
  can make of a state without any forging skill);
- ``source_fmu``: an FMU with its binaries removed and rebuilt from its sources/ by fmpy;
- ``copy_repository``: a throwaway copy of the repository's git files, to change and build.
"""
from __future__ import annotations

import os
import shutil
import struct
import subprocess
from pathlib import Path
from typing import Mapping

from t4ws import paths

#: Every function of the FMI 2.0 co-simulation API (common + co-simulation sections).
FMI2_CS_API = (
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal",
    "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
)

#: A rising polynomial pressure-sinkage law p(Z) = 2e6 Z + 1e7 Z^2 [Pa].
POLYNOMIAL = {"soil.sinkageModel": 2, "soil.poly1": 2e6, "soil.poly2": 1e7}


def copy_repository(dst: Path) -> None:
    """Copy the repository's git files (tracked and untracked but not ignored, as they are in
    the working tree) into ``dst``: a tree to change and build without touching this one."""
    if shutil.which("git") is None or not (paths.REPO_ROOT / ".git").exists():
        raise RuntimeError("copying the repository needs git and a checkout")
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           cwd=paths.REPO_ROOT, capture_output=True, check=True).stdout.split(b"\0")
    for f in filter(None, files):
        src = paths.REPO_ROOT / os.fsdecode(f)
        if src.is_file():    # a file deleted in the working tree is not copied
            (dst / src.relative_to(paths.REPO_ROOT)).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / src.relative_to(paths.REPO_ROOT))


def built_fmu(name: str) -> Path:
    """The FMU `name` from where any_fmu takes them (build/, or T4WS_FMU_DIR)."""
    if os.environ.get("T4WS_FMU_DIR"):
        return Path(os.environ["T4WS_FMU_DIR"]).resolve() / f"{name}.fmu"
    return paths.ensure_built(name)


# ---- the serialized FMU state -----------------------------------------------------------------

def fnv1a(b: bytes) -> int:
    """The state's checksum: 32-bit FNV-1a."""
    h = 2166136261
    for x in b:
        h = ((h ^ x) * 16777619) & 0xFFFFFFFF
    return h


def state_value_offset(data: bytes, identifier: str, magic: bytes | None = None) -> int:
    """Byte offset of v[0] in a serialized state of the FMU `identifier` (its opening checked
    against `magic` when given)."""
    if magic is not None:
        assert data[:len(magic)] == magic
    off = 8 + 4 + 8
    (n,) = struct.unpack_from("<I", data, off)
    assert data[off + 4:off + 4 + n] == identifier.encode()
    off += 4 + n
    (n,) = struct.unpack_from("<I", data, off)
    off += 4 + n
    return off + 4 + 8 + 3 * 4 + 4 * 8


def with_doubles(data: bytes, at: Mapping[int, float]) -> bytes:
    """`data` with the doubles at the given byte offsets replaced, the checksum (the last four
    bytes, of all before them) recomputed."""
    buf = bytearray(data)
    for off, x in at.items():
        struct.pack_into("<d", buf, off, float(x))
    struct.pack_into("<I", buf, len(buf) - 4, fnv1a(bytes(buf[:-4])))
    return bytes(buf)


# ---- a source FMU ---------------------------------------------------------------------------

def source_fmu(fmu: Path, tmp_path: Path) -> Path:
    """`fmu` extracted into tmp_path/source_fmu, its binaries removed and rebuilt from the
    sources/ it ships (listed in its description) by fmpy's build_platform_binary: what a
    user on any platform does with it."""
    from fmpy import extract
    from fmpy.build import build_platform_binary

    src_dir = tmp_path / "source_fmu"
    extract(str(fmu), str(src_dir))
    shutil.rmtree(src_dir / "binaries")
    (tmp_path / "cmake").mkdir()
    build_platform_binary(str(src_dir), build_dir=str(tmp_path / "cmake"))
    return src_dir
