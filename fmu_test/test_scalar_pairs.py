"""The two paths of the quadrature's node pairs give the same bits.

gcc and clang compute the two nodes m + y and m - y of a Gauss-Legendre pair in the two lanes
of one vector (numerics.h, T4Pair); other compilers, which build the FMUs' sources, compute
them one after the other. `make` builds fmu_test/c/wheel_dump.c both ways (build/wheel_dump
and build/wheel_dump_scalar, the physics compiled with -DT4WS_SCALAR_PAIRS), and each prints
every force of a grid of wheel options, soils, loads, slips, side slips and rules, and two
tractor runs, as exact bits."""
from __future__ import annotations

import subprocess

from t4ws import paths


def dump(name: str) -> list[str]:
    exe = paths.BUILD_DIR / name
    assert exe.is_file(), f"{exe} was not built (CMakeLists.txt builds it with the C tests)"
    done = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300, check=True)
    return done.stdout.splitlines()


def test_vector_and_scalar_pairs_give_the_same_bits(rigid_wheel_fmu):
    vector, scalar = dump("wheel_dump"), dump("wheel_dump_scalar")
    assert len(vector) == len(scalar) > 18000
    differ = [(a, b) for a, b in zip(vector, scalar) if a != b]
    assert not differ, f"{len(differ)} cases differ, first:\n{differ[0][0]}\n{differ[0][1]}"
    # the grid reaches both stress models' forces and the tractor under both
    assert any(" st2 " in line and "st=0" in line for line in vector)
    assert vector[-2].startswith("tractor1 ") and vector[-1].startswith("tractor2 ")
