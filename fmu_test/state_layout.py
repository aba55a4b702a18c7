"""Where each field of Tractor4WS's model state lies in a serialized FMU state.

The model state is `struct ModelState { TractorState tractor; unsigned logged; }`
(sources/models/Tractor4WS/Tractor4WS_model.c), written verbatim after the values. The byte
offset of every field is asked of the C compiler itself (offsetof on sources/physics/tractor.h),
so a test that forges one field writes exactly that field, whatever the layout becomes; and
the serialized layout around it (fmu_core.c): the header, a value, the checksum resealed.
"""
from __future__ import annotations

import json
import shutil
import struct
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

from fmu_helpers import fnv1a

REPO = Path(__file__).resolve().parent.parent

#: field name -> C expression of its offset within TractorState
FIELDS = {
    "V": "V", "beta": "beta", "omega": "omega", "X": "X", "Y": "Y", "psi": "psi",
    "ax": "ax", "ay": "ay",
    **{f"slip_guess[{k}]": f"slip_guess[{k}]" for k in range(2)},
    **{f"slip_slope[{k}]": f"slip_slope[{k}]" for k in range(2)},
    **{f"theta1_guess[{k}]": f"theta1_guess[{k}]" for k in range(4)},
    **{f"slip_equilibrium[{k}].{f}": f"slip_equilibrium[{k}].{f}" for k in range(4)
       for f in ("theta1", "i", "W", "slope", "dslip")},
    **{f"fallback_last[{k}]": f"fallback_last[{k}]" for k in range(2)},
    "steps": "steps", "cache_valid": "cache_valid",
    **{f"cache_key_inputs[{k}]": f"cache_key_inputs[{k}]" for k in range(4)},
    "cache.force_x": "cache.force_x", "cache.force_y": "cache.force_y",
    "cache.moment_z": "cache.moment_z",
    **{f"cache.tire[{w}].thrust": f"cache.tire[{w}].thrust" for w in range(4)},
    **{f"cache.tire[{w}].lateral_force": f"cache.tire[{w}].lateral_force" for w in range(4)},
    "rate_valid": "rate_valid",
    **{f"rate_y[{k}]": f"rate_y[{k}]" for k in range(3)},
    **{f"rate_f[{k}]": f"rate_f[{k}]" for k in range(3)},
    **{f"rate_inputs[{k}]": f"rate_inputs[{k}]" for k in range(4)},
    "stiffness": "stiffness", "configured": "configured",
}

#: the kept steer angles (TractorState.steer, derived again by every restore, never refused):
#: field name -> C expression of its offset
STEER_FIELDS = {
    "steer_valid": "steer_valid", "steer_key": "steer_key",
    **{f"steer.delta[{w}]": f"steer.delta[{w}]" for w in range(4)},
    **{f"steer_sin[{w}]": f"steer_sin[{w}]" for w in range(4)},
    **{f"steer_cos[{w}]": f"steer_cos[{w}]" for w in range(4)},
}


@lru_cache(maxsize=1)
def offsets() -> dict[str, int]:
    """field -> byte offset within the model state (TractorState is its first member)."""
    cc = shutil.which("cc") or shutil.which("gcc")
    assert cc, "no C compiler to ask for the state layout"
    lines = ["#include <stddef.h>", "#include <stdio.h>", '#include "tractor.h"',
             "int main(void) {", '    printf("{");']
    for k, (name, expr) in enumerate({**FIELDS, **STEER_FIELDS}.items()):
        sep = "," if k else ""
        lines.append(f'    printf("{sep}\\"{name}\\": %lu", '
                     f"(unsigned long)offsetof(TractorState, {expr}));")
    lines += ['    printf(", \\"size\\": %lu}", (unsigned long)sizeof(TractorState));',
              "    return 0;", "}"]
    with tempfile.TemporaryDirectory() as d:
        src, exe = Path(d) / "layout.c", Path(d) / "layout"
        src.write_text("\n".join(lines) + "\n")
        subprocess.run([cc, "-I", str(REPO / "sources" / "physics"), str(src), "-o", str(exe)],
                       check=True, capture_output=True)
        return json.loads(subprocess.run([str(exe)], check=True, capture_output=True,
                                         text=True).stdout)


# ---- the serialized layout (fmu_core.c) ------------------------------------------------------

def header(data: bytes):
    """(identifier, guid, nvars, model state size, offset of v[0])."""
    off = 8 + 4 + 8
    (n,) = struct.unpack_from("<I", data, off)
    ident = data[off + 4:off + 4 + n].decode()
    off += 4 + n
    (n,) = struct.unpack_from("<I", data, off)
    guid = data[off + 4:off + 4 + n].decode()
    off += 4 + n
    nvars, msize = struct.unpack_from("<IQ", data, off)
    off += 4 + 8 + 3 * 4 + 4 * 8
    return ident, guid, nvars, msize, off


def resealed(buf: bytearray) -> bytes:
    struct.pack_into("<Q", buf, 12, len(buf))
    struct.pack_into("<I", buf, len(buf) - 4, fnv1a(bytes(buf[:-4])))
    return bytes(buf)


def model_offset(data: bytes) -> int:
    _, _, nvars, _, v0 = header(data)
    return v0 + 8 * nvars


def forged(data: bytes, field: str, value) -> bytes:
    """data with one field of Tractor4WS's model state replaced (checksum recomputed)."""
    buf = bytearray(data)
    at = model_offset(data) + offsets()[field]
    if isinstance(value, float):
        struct.pack_into("<d", buf, at, value)
    elif field == "steps":
        struct.pack_into("<q", buf, at, value)
    else:
        struct.pack_into("<i", buf, at, value)
    return resealed(buf)


def with_value(data: bytes, vr: int, x: float) -> bytes:
    """data with the value of value reference vr replaced (checksum recomputed)."""
    buf = bytearray(data)
    struct.pack_into("<d", buf, header(data)[4] + 8 * vr, x)
    return resealed(buf)


INT64_MAX = 2**63 - 1
NAN, INF = float("nan"), float("inf")
#: every field of Tractor4WS's working data forged alone: (field, value)
FORGERIES = [
    ("V", 1e6), ("V", NAN), ("omega", -INF), ("ax", 1e300),
    *[(f"slip_guess[{k}]", x) for k in range(2) for x in (5.0, -1e3, INF)],
    *[(f"slip_slope[{k}]", x) for k in range(2) for x in (-1.0, NAN, INF)],
    *[(f"fallback_last[{k}]", x) for k in range(2) for x in (2, -1)],
    *[(f"theta1_guess[{w}]", x) for w in range(4) for x in (-1.0, 4.0, NAN)],
    *[(f"slip_equilibrium[{w}].theta1", x) for w in range(4) for x in (-1.0, 4.0, NAN)],
    *[(f"slip_equilibrium[{w}].i", x) for w in range(4) for x in (1.5, -51.0, NAN)],
    *[(f"slip_equilibrium[{w}].W", x) for w in range(4) for x in (-1.0, INF, NAN)],
    *[(f"slip_equilibrium[{w}].slope", x) for w in range(4) for x in (-1.0, 51.0, NAN)],
    *[(f"slip_equilibrium[{w}].dslip", x) for w in range(4) for x in (101.0, -INF, NAN)],
    ("stiffness", NAN), ("stiffness", -INF), ("stiffness", -1.0), ("stiffness", 1e300),
    ("stiffness", 2e7), ("rate_valid", 2),
    *[(f"rate_y[{k}]", x) for k in range(3) for x in (1e300, NAN)],
    *[(f"rate_f[{k}]", x) for k in range(3) for x in (1e300, NAN)],
    *[(f"rate_inputs[{k}]", INF) for k in range(4)],
    ("steps", INT64_MAX), ("steps", INT64_MAX - 1), ("steps", 2**60), ("steps", -1),
    ("cache_valid", 7), ("configured", 3),
]
