"""Every declared min and max of every parameter of the three FMUs is accepted by the command
lines' checks and by the sweep's, and a value just beyond it is refused, naming the bound.
A value equal to its bound is inside the declared range (FMI: min <= value <= max)."""
from __future__ import annotations

import argparse
import math
import subprocess
import sys

import pytest

from t4ws import paths
from t4ws.cli import common
from t4ws.simulate import _declared, load_fmu

FMUS = ("Tractor4WS", "RigidWheelSoil", "Implement")


def bounds(fmu: str) -> list[tuple[str, str, float, float]]:
    """(variable, "min"/"max", the bound, a value just beyond it) of every bounded parameter."""
    loaded = load_fmu(paths.ensure_built(fmu))
    out = []
    for v in loaded.variables.values():
        if v.causality != "parameter":
            continue
        for side in ("min", "max"):
            bound = _declared(v, side)
            if bound is None:
                continue
            sign = -1.0 if side == "min" else 1.0
            if v.type in ("Integer", "Enumeration"):
                beyond = bound + sign
            else:
                beyond = bound + sign * max(abs(bound) * 1e-9, 1e-12)
            out.append((v.name, side, bound, beyond))
    return out


def _text(value: float, integer: bool) -> str:
    return str(int(value)) if integer else repr(float(value))


def _is_integer(fmu: str, name: str) -> bool:
    return load_fmu(paths.ensure_built(fmu)).variables[name].type in ("Integer", "Enumeration")


def _turn_check(items):
    from t4ws.cli import turn
    return turn._parameters(argparse.Namespace(set=items, soil=None))


def _wheel_check(items):
    from t4ws.cli import wheel
    return wheel._parameters(items)


def _system_check(items, slave):
    from t4ws.cli import system
    return system.start_values([f"{slave}.{i}" for i in items])


#: FMU -> the command line checks that take its parameters through --set
CHECKS = {
    "Tractor4WS": [("t4ws-turn", _turn_check), ("t4ws-system", lambda i: _system_check(i, "tractor"))],
    "RigidWheelSoil": [("t4ws-wheel", _wheel_check)],
    "Implement": [("t4ws-system", lambda i: _system_check(i, "implement"))],
}


@pytest.mark.parametrize("fmu", FMUS)
def test_every_declared_bound_is_accepted_and_just_beyond_refused_by_the_command_lines(fmu):
    cases = bounds(fmu)
    assert cases, f"{fmu} declares no bounds"
    for cli, check in CHECKS[fmu]:
        for name, side, bound, beyond in cases:
            integer = _is_integer(fmu, name)
            check([f"{name}={_text(bound, integer)}"])          # the bound itself: accepted
            with pytest.raises(common.UserError) as err:
                check([f"{name}={_text(beyond, integer)}"])
            text = str(err.value)
            assert name in text, (cli, name, text)
            if not integer:
                word = "below its minimum" if side == "min" else "above its maximum"
                assert word in text and f"{bound:g}" in text, (cli, name, text)


def test_every_declared_bound_is_accepted_and_just_beyond_refused_by_the_sweep(tractor_fmu):
    from t4ws.sweep import CaseError, check_cases
    cases = bounds("Tractor4WS")
    at_bounds = [{name: int(bound) if _is_integer("Tractor4WS", name) else bound}
                 for name, _, bound, _ in cases]
    check_cases(at_bounds, tractor_fmu)                          # no raise: all inside
    for name, side, bound, beyond in cases:
        value = int(beyond) if _is_integer("Tractor4WS", name) else beyond
        with pytest.raises(CaseError) as err:
            check_cases([{name: value}], tractor_fmu)
        assert name in str(err.value)


def test_the_sweep_command_line_takes_the_bounds_as_written(tmp_path, tractor_fmu):
    """Through the command line's --set grammar (repr of the bound), case keys included."""
    from t4ws.cli import sweep as sweep_cli
    from t4ws.sweep import check_cases, grid_cases
    for name, side, bound, beyond in bounds("Tractor4WS"):
        integer = _is_integer("Tractor4WS", name)
        axes = sweep_cli.parse_set([f"{name}={_text(bound, integer)}"], tractor_fmu)
        check_cases(grid_cases(axes), tractor_fmu)
        assert axes[name] == [bound] and (not integer or isinstance(axes[name][0], int))


def test_a_bound_given_to_the_main_job_runs(tmp_path, tractor_fmu):
    """End to end: the main job run at a few bounds (vehicle.mass at its minimum and maximum,
    soil.cohesion at 0) is not refused by the range check."""
    for item in ("vehicle.mass=100.0", "vehicle.mass=100000.0", "soil.cohesion=0.0"):
        done = subprocess.run([sys.executable, "-m", "t4ws", "turn", "--duration", "0.05",
                               "--mode", "4WS", "--set", item, "--out", str(tmp_path)],
                              capture_output=True, text=True, timeout=300, cwd=tmp_path)
        text = done.stdout + done.stderr
        assert "below its minimum" not in text and "above its maximum" not in text, text
        assert done.returncode in (0, 1) or "the FMU refused" in done.stderr, text
