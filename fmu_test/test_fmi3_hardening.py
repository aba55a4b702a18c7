"""Issue 11's guarantees on the FMI 3.0 FMUs (build/fmi3/, docs/fmi3.md), now that both FMI
layers are thin APIs over one core (sources/fmi2/fmu_core.c):

- a serialized FMU state is untrusted input: a forged one (checksum recomputed, as anyone
  can) with a value outside its declared type or range, a combination the model's validation
  refuses, or corrupt model working data is refused with a reason naming the variable, and
  the instance is unchanged;
- time belongs to the master: t = k h (and libcosim's integer nanoseconds) accepted for 5e7
  steps, and the step ends at the master's communication point + h;
- reading outputs and setting provisional inputs never change the trajectory (bitwise);
- start values in any order: the polynomial soil law selectable through fmpy's
  simulate_fmu; an inconsistent tunable set is refused at the next fmi3DoStep, naming the
  variables, with the instance unchanged;
- the work bound of one fmi3DoStep: fmi3Discard at once with a logged reason, the instance
  unchanged.
"""
from __future__ import annotations

import math
import struct
import subprocess
import time

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ALL_FMUS, fmu_inputs
from fmu_helpers import POLYNOMIAL, state_value_offset, with_doubles
from test_fmi3 import FMI3_DIR, Fmu3, fmi3_fmu

DEG = math.pi / 180.0



def float_inputs(f: Fmu3):
    return [v for v in f.md.modelVariables if v.causality == "input" and v.type == "Float64"]


def float_values(f: Fmu3):
    """Value references of every Float64 variable but the independent time."""
    return [v.valueReference for v in f.md.modelVariables
            if v.type == "Float64" and v.causality != "independent"]


def input_value(name: str, var, t: float, seed: int) -> float:
    base = fmu_inputs(name).drive.get(var.name, float(var.start or 0.0))
    return base + 0.1 * (abs(base) + 0.1) * math.sin(0.7 * t + seed + var.valueReference)


def set_inputs(f: Fmu3, name: str, t: float, seed: int, scale: float = 1.0, shift=0.0):
    ins = float_inputs(f)
    f.fmu.setFloat64([v.valueReference for v in ins],
                     [input_value(name, v, t, seed) * scale + shift for v in ins])


def stepped(name: str, instance: str = "t", steps: int = 3, h: float = 0.05) -> Fmu3:
    f = Fmu3(name, instance)
    f.fmu.enterInitializationMode(startTime=0.0)
    set_inputs(f, name, 0.0, 4)
    f.fmu.exitInitializationMode()
    for k in range(steps):
        set_inputs(f, name, k * h, 4)
        f.fmu.doStep(k * h, h)
    return f


def state_bytes(f: Fmu3) -> bytes:
    s = f.fmu.getFMUState()
    try:
        return bytes(f.fmu.serializeFMUState(s))
    finally:
        f.fmu.freeFMUState(s)


# ---- an FMU state is untrusted input ---------------------------------------------------------
# The FMI 3 serialized layout is the FMI 2 one (fmu_core.c) with its own opening "T4WSFM3".

def _value_offset(f: Fmu3, data: bytes) -> int:
    return state_value_offset(data, f.md.coSimulation.modelIdentifier, magic=b"T4WSFM3\0")


def forge(f: Fmu3, data: bytes, values: dict) -> bytes:
    """data with the given variables replaced and the checksum recomputed."""
    off = _value_offset(f, data)
    return with_doubles(data, {off + 8 * f.vr[name]: x for name, x in values.items()})


def refused_state(f: Fmu3, data: bytes, *words: str) -> None:
    n = len(f.errors())
    try:
        state = f.fmu.deserializeFMUState(data)
    except Exception as e:   # fmpy raises on fmi3Error
        assert getattr(e, "status", None) == 3, e
    else:
        f.fmu.freeFMUState(state)
        raise AssertionError(f"a forged state was accepted ({words})")
    text = " ".join(f.errors()[n:])
    assert all(w in text for w in words), (words, text)


@pytest.mark.parametrize("name", ALL_FMUS)
def test_a_forged_fmi3_state_out_of_type_or_range_is_refused_and_changes_nothing(name):
    """Every Float64 parameter/input beyond its declared min or max, and 1e10 / 1.5 in every
    Int32, Enumeration and Boolean slot, inside an intact-looking state: refused naming the
    variable (the old FMI 3 layer checked only that the values were finite)."""
    f = stepped(name)
    try:
        data = state_bytes(f)
        before = state_bytes(f)
        checked = 0
        for var in f.md.modelVariables:
            if var.causality not in ("parameter", "input"):
                continue
            if var.type == "Float64":
                for bound, beyond in ((var.min, -1.0), (var.max, 1.0)):
                    if bound is not None:
                        x = float(bound) + beyond * (abs(float(bound)) + 1.0)
                        refused_state(f, forge(f, data, {var.name: x}), var.name, "range")
                        checked += 1
            else:
                for x in (1e10, 1.5):
                    refused_state(f, forge(f, data, {var.name: x}), var.name)
                    checked += 1
        assert checked > 0
        assert state_bytes(f) == before, "a refused state changes nothing"
        set_inputs(f, name, 0.15, 4)
        f.fmu.doStep(0.15, 0.05)   # and the instance goes on
    finally:
        f.close()


@pytest.mark.parametrize("name", ALL_FMUS)
def test_a_forged_fmi3_state_never_smuggles_in_what_validation_refuses(name):
    """Each value in its range, the combination refused by the model's validation: the
    polynomial soil law with all coefficients 0, an implement whose draft overflows."""
    forged, words = fmu_inputs(name).refused_combination
    f = stepped(name)
    try:
        refused_state(f, forge(f, state_bytes(f), forged), *words, "validation")
    finally:
        f.close()


def test_a_forged_fmi3_implement_state_with_a_refused_parameter_is_refused():
    """fmi3SetFloat64(draft.A = -1e4) is refused; the same value inside a state is too."""
    f = stepped("Implement")
    try:
        data = state_bytes(f)
        f.expect_error(f.fmu.setFloat64, [f.vr["draft.A"]], [-1e4], fragment="draft.A")
        refused_state(f, forge(f, data, {"draft.A": -1e4}), "draft.A", "-10000")
        state = f.fmu.deserializeFMUState(forge(f, data, {"draft.A": 100.0}))   # legal: fine
        f.fmu.setFMUState(state)
        assert f.fmu.getFloat64([f.vr["draft.A"]]) == [100.0]
        f.fmu.freeFMUState(state)
    finally:
        f.close()


@pytest.mark.parametrize("step", [-0.01, -0.0, 0.0])
def test_a_forged_fmi3_tractor_state_with_a_bad_solver_step_is_refused(step):
    """A negative or zero solver.stepSize with steering.rearGain negated (which left the
    FNV-1a checksum unchanged): refused, the instance steps on."""
    f = stepped("Tractor4WS")
    try:
        data = state_bytes(f)
        refused_state(f, forge(f, data, {"solver.stepSize": step, "steering.rearGain": -0.25}),
                      "solver.stepSize")
        assert f.raw_step(0.15, 0.05)[0] <= 1
    finally:
        f.close()


@pytest.mark.parametrize("speed", [math.nan, -60.0, 1e6])   # V is signed (reverse gear)
def test_a_fmi3_state_with_corrupt_tractor_working_data_is_refused(speed):
    """The model's working data (its check_state hook): the tractor's CG speed, the first
    double of the model state after the values, non-finite or beyond 50 m/s either way."""
    f = stepped("Tractor4WS")
    try:
        data = state_bytes(f)
        nvars = len([v for v in f.md.modelVariables if v.causality != "independent"])
        off = _value_offset(f, data) + 8 * nvars
        (v,) = struct.unpack_from("<d", data, off)
        assert 0.5 < v < 1.5, "the CG speed of the stepped state"
        refused_state(f, with_doubles(data, {off: speed}), "Tractor4WS state", "speed")
    finally:
        f.close()


# ---- time belongs to the master --------------------------------------------------------------

@pytest.mark.parametrize("clock", ["k*h", "ns"])
def test_fmi3_fixed_step_master_is_followed_for_5e7_steps(clock):
    """5e7 fmi3DoSteps of 1 ms at t = k h (or integer nanoseconds, as libcosim), from the C
    driver's clock mode (about 2 s). The old FMI 3 layer summed its own time and refused a step
    after about 4.9e7 ("does not match the FMU's time")."""
    exe = FMI3_DIR / "fmu3_stress_Implement"
    so = FMI3_DIR / "lib" / "Implement.so"
    args = [str(exe), "clock", str(so), "50000000", "0.001"] + (["ns"] if clock == "ns" else [])
    done = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert "50000000 of 50000000 fixed steps" in done.stdout


def test_the_fmi3_time_is_the_masters_communication_point():
    """Within the tolerance the master's point is the time: a step from a point 1e-12 s off
    ends at that point + h exactly (lastSuccessfulTime and the time variable)."""
    f = Fmu3("RigidWheelSoil")
    try:
        f.init()
        assert f.raw_step(1e-12, 0.1)[0] == 0
        t = 1e-12 + 0.1
        st, ev, term, early, last = f.raw_step(t, 0.1)
        assert st == 0 and last == t + 0.1
        assert f.fmu.getFloat64([f.vr["time"]]) == [t + 0.1]
    finally:
        f.close()


# ---- reading never changes the result --------------------------------------------------------

@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmi3_reading_outputs_and_provisional_inputs_never_change_the_trajectory(name):
    """Two runs with the same inputs at every doStep; between the steps one of them sets
    provisional inputs, reads every value, and sets the real inputs again (a master iterating
    a loop). Bitwise the same values after every step (the old FMI 3 layer refreshed the
    outputs on the integration state: the tractor's slip solve's warm start moved)."""
    plain, curious = Fmu3(name, "plain"), Fmu3(name, "curious")
    try:
        for f in (plain, curious):
            f.fmu.enterInitializationMode(startTime=0.0)
            set_inputs(f, name, 0.0, 5)
            f.fmu.exitInitializationMode()
        vrs = float_values(plain)
        names = {v.valueReference: v.name for v in plain.md.modelVariables}
        h = 0.1
        for k in range(60):
            t = k * h
            for f in (plain, curious):
                set_inputs(f, name, t, 5)
            for trial in (0.5, 2.0):
                set_inputs(curious, name, t, 5, scale=trial, shift=0.01)
                curious.fmu.getFloat64(vrs)
            set_inputs(curious, name, t, 5)
            curious.fmu.getFloat64(vrs)
            plain.fmu.doStep(t, h)
            curious.fmu.doStep(t, h)
            a = np.array(plain.fmu.getFloat64(vrs))
            b = np.array(curious.fmu.getFloat64(vrs))
            differ = [names[vrs[i]] for i in np.nonzero(a.view(np.uint64) !=
                                                         b.view(np.uint64))[0]]
            assert not differ, f"step {k}: {len(differ)} values differ: {differ[:8]}"
    finally:
        plain.close()
        curious.close()


# ---- set order --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["RigidWheelSoil", "Tractor4WS"])
def test_fmpy_simulate_fmu_selects_the_polynomial_soil_law_on_fmi3(name):
    """simulate_fmu sets start values one by one: soil.sinkageModel = polynomial came before
    its coefficients and the old FMI 3 layer refused it; it is checked at exit now."""
    fmu = str(fmi3_fmu(name))
    res = simulate_fmu(fmu, stop_time=0.5, output_interval=0.1, start_values=POLYNOMIAL)
    bekker = simulate_fmu(fmu, stop_time=0.5, output_interval=0.1)
    sinkage = "sinkage" if name == "RigidWheelSoil" else "tire.rr.sinkage"
    assert all(math.isfinite(x) and x > 0 for x in res[sinkage])
    assert res[sinkage][-1] != bekker[sinkage][-1]   # the law took effect


@pytest.mark.parametrize("order", [["soil.sinkageModel", "soil.poly1", "soil.poly2"],
                                   ["soil.poly1", "soil.sinkageModel", "soil.poly2"],
                                   ["soil.poly2", "soil.poly1", "soil.sinkageModel"]])
def test_fmi3_polynomial_soil_start_values_in_any_order(order):
    """One call per start value, in any order: accepted, and the law gives the same result."""
    results = []
    for seq in (order, list(reversed(order))):
        f = Fmu3("RigidWheelSoil")
        try:
            f.fmu.enterInitializationMode(startTime=0.0)
            for n in seq:
                if n == "soil.sinkageModel":
                    f.fmu.setInt64([f.vr[n]], [POLYNOMIAL[n]])
                else:
                    f.fmu.setFloat64([f.vr[n]], [POLYNOMIAL[n]])
            f.fmu.setFloat64([f.vr["slip"]], [0.2])
            f.fmu.exitInitializationMode()
            assert not f.errors(), f.errors()
            f.fmu.doStep(0.0, 0.1)
            results.append(f.fmu.getFloat64([f.vr["sinkage"]])[0])
        finally:
            f.close()
    assert results[0] == results[1] and results[0] > 0


def test_an_inconsistent_fmi3_set_is_refused_at_the_next_step_naming_every_variable():
    """In Step Mode a tunable cross-variable error (polynomial law, coefficients all zero) is
    accepted by the set and refused at the next fmi3DoStep with every variable named, the
    instance unchanged and stepping again once the values are consistent."""
    f = Fmu3("Tractor4WS")
    try:
        f.init()
        assert f.raw_step(0.0, 0.1)[0] <= 1
        f.fmu.setInt64([f.vr["soil.sinkageModel"]], [2])
        before = state_bytes(f)
        n = len(f.errors())
        st, ev, term, early, last = f.raw_step(0.1, 0.1)
        assert st == 3 and not term and last == pytest.approx(0.1)
        text = " ".join(f.errors()[n:])
        for var in ("soil.sinkageModel", "soil.poly0", "soil.poly6", "tire.front.radius",
                    "tire.rear.radius"):
            assert var in text, (var, text)
        assert state_bytes(f) == before
        f.fmu.setFloat64([f.vr["soil.poly1"], f.vr["soil.poly2"]], [2e6, 1e7])
        assert f.raw_step(0.1, 0.1)[0] <= 1, f.errors()[-3:]
    finally:
        f.close()


# ---- the work of one step ---------------------------------------------------------------------

def test_a_fmi3_step_beyond_its_work_bound_is_discarded_at_once_with_a_reason():
    """One fmi3DoStep of 1e4 internal steps of the smallest solver.stepSize: fmi3Discard in
    well under a second with a logged reason, terminateSimulation false, the FMU still at its
    time with bitwise the state it had, and a shorter step then computes."""
    f = Fmu3("Tractor4WS")
    try:
        f.fmu.enterInitializationMode(startTime=0.0)
        f.fmu.setFloat64([f.vr["solver.stepSize"]], [float(f.var["solver.stepSize"].min)])
        f.fmu.setInt64([f.vr["solver.scheme"]], [2])
        f.fmu.exitInitializationMode()
        before = state_bytes(f)
        t0 = time.perf_counter()
        st, ev, term, early, last = f.raw_step(0.0, 100.0)
        assert time.perf_counter() - t0 < 1.0
        assert (st, ev, term, early, last) == (2, False, False, False, 0.0)
        assert any(s == 1 and "more work than one doStep" in m for s, c, m in f.log)
        after = state_bytes(f)
        # bitwise the same: the instance state (Step Mode, the state before the call),
        # values, times and the model's working data are untouched
        at = _value_offset(f, before) - 4 * 8 - 3 * 4   # the instance state field
        assert struct.unpack_from("<I", after, at) == (4,)   # CS_STEP
        assert before == after
        saved = f.fmu.deserializeFMUState(before)
        f.fmu.setFMUState(saved)
        f.fmu.freeFMUState(saved)
        assert f.raw_step(0.0, 0.01)[0] <= 1
    finally:
        f.close()
