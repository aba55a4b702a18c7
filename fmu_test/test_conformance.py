"""FMI 2.0 co-simulation conformance and robustness of every FMU of the project (issue #5).

This is the one home of the shared FMI 2.0 layer's behaviour (the per-model files check a
model's interface and physics). Each test runs on each FMU (the ``any_fmu`` fixture of
conftest.py) through fmpy's low-level FMU2Slave (fmu_slave.Slave returns every status and
collects the log): fmpy's validation, capability flags and exports, status inquiries,
unsupported functions, calls out of their state, the log and its categories, FMU state (also
across instances and processes, corrupt or foreign ones refused), reset, many instances
(also on threads), communication points, instantiation edge cases, bad values; then the same FMUs under libcosim (Open Simulation Platform) and
fmu-manipulation-toolbox's checker, and the C driver fmu_test/c/fmu_stress.c (threads, a
short fuzz; `make fuzz`, `make sanitize-test` and `make valgrind` run the long ones).

"Bitwise" below means: all Real variables after every step, compared as bytes.
"""
from __future__ import annotations

import math
import os
import struct
import subprocess
import sys
import threading
import time
import zipfile
from ctypes import POINTER, byref, c_double, c_int, c_size_t, c_uint, c_void_p
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.fmi2 import fmi2CoSimulation, fmi2ModelExchange

from conftest import ALL_FMUS, fmu_inputs
from fmu_helpers import FMI2_CS_API, built_fmu, source_fmu, state_value_offset, with_doubles
from fmu_slave import DISCARD, ERROR, OK, WARNING, Slave, status_of
from t4ws import paths
from t4ws.choices import variable_choices
from t4ws.model_description import load_model_description

DEG = math.pi / 180.0
FMU_TEST = Path(__file__).resolve().parent


DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED = 0, 1, 2, 3


# ---- a generic master's run: the same on every FMU ---------------------------------------

def identifier(s: Slave) -> str:
    return s.md.coSimulation.modelIdentifier


def real_vrs(s: Slave) -> list[int]:
    return [v.valueReference for v in s.md.modelVariables if v.type == "Real"]


def real_inputs(s: Slave):
    return [v for v in s.md.modelVariables if v.causality == "input" and v.type == "Real"]


def input_value(s: Slave, var, t: float, seed: int) -> float:
    """A smooth input signal per variable and seed, around the FMU's drive value (its
    test_inputs.toml) or the start."""
    base = fmu_inputs(identifier(s)).drive.get(var.name, float(var.start or 0.0))
    return base + 0.1 * (abs(base) + 0.1) * math.sin(0.7 * t + seed + var.valueReference)


def start(s: Slave, seed: int = 0, stop: float | None = None):
    assert s.setup(0.0, stop) == OK
    assert s.enter_init() == OK
    ins = real_inputs(s)
    assert s.set_real_vr([v.valueReference for v in ins],
                         [input_value(s, v, 0.0, seed) for v in ins]) <= WARNING
    assert s.exit_init() <= WARNING


def run(s: Slave, seed: int = 0, steps: int = 10, h: float = 0.05, t0: float = 0.0) -> bytes:
    """Step with varying inputs; all Reals after every step, as bytes."""
    ins = real_inputs(s)
    vrs = real_vrs(s)
    out = []
    for k in range(steps):
        t = t0 + k * h
        assert s.set_real_vr([v.valueReference for v in ins],
                             [input_value(s, v, t, seed) for v in ins]) <= WARNING
        assert s.do_step(t, h) <= WARNING, s.logged()
        st, values = s.get_real_vr(vrs)
        assert st <= WARNING
        assert all(math.isfinite(x) for x in values)
        out.append(struct.pack(f"{len(values)}d", *values))
    return b"".join(out)


def state_bytes(s: Slave) -> bytes:
    """The instance's whole mutable data (its serialized FMU state)."""
    st, state = s.get_state()
    assert st == OK
    st, data = s.serialize(state)
    assert st == OK
    s.free_state(state)
    return data


def new_slave(fmu, unzipdir, name="instance", **kw) -> Slave:
    return Slave(fmu, unzipdir=str(unzipdir), instance_name=name, **kw)


@pytest.fixture
def slave(any_fmu, any_fmu_dir):
    s = new_slave(any_fmu, any_fmu_dir)
    yield s
    s.free()


# ---- capability flags and exports ---------------------------------------------------------

def test_the_source_fmu_compiles_through_fmpy_and_gives_identical_outputs(any_fmu, tmp_path):
    """Binaries removed, the FMU's own sources/ (listed in <SourceFiles>) rebuilt by fmpy's
    build_platform_binary: a source FMU for any platform. Outputs equal the shipped binary's."""
    import numpy as np
    from fmpy import simulate_fmu

    src_dir = source_fmu(any_fmu, tmp_path)
    assert (src_dir / "binaries" / "linux64" / f"{any_fmu.stem}.so").is_file()
    start = fmu_inputs(any_fmu.stem).typical_start   # a typical run
    a = simulate_fmu(str(any_fmu), start_values=start, stop_time=1.0, output_interval=0.05)
    b = simulate_fmu(str(src_dir), start_values=start, stop_time=1.0, output_interval=0.05)
    assert a.dtype.names == b.dtype.names and len(a.dtype.names) > 1
    for name in a.dtype.names:
        np.testing.assert_allclose(b[name], a[name], rtol=1e-12, atol=1e-12, err_msg=name)


def test_fmpy_validation_is_clean(any_fmu):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(any_fmu)) == []


def test_capability_flags_are_set_and_true(any_fmu):
    with zipfile.ZipFile(any_fmu) as z:
        xml = z.read("modelDescription.xml").decode()
    for flag in ("canHandleVariableCommunicationStepSize", "canGetAndSetFMUstate",
                 "canSerializeFMUstate"):
        assert f'{flag}="true"' in xml, f"{flag} must be declared true"
    assert 'canBeInstantiatedOnlyOncePerProcess="false"' in xml
    cs = read_model_description(str(any_fmu)).coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate and not cs.canBeInstantiatedOnlyOncePerProcess
    assert not cs.providesDirectionalDerivative and not cs.canInterpolateInputs
    # the categories the shared layer logs in (fmi2SetDebugLogging knows exactly these)
    assert load_model_description(any_fmu)["log_categories"] == \
        ["logEvents", "logStatusWarning", "logStatusError", "logAll"]


def test_every_co_simulation_function_is_exported_and_nothing_else(any_fmu, any_fmu_dir):
    so = any_fmu_dir / "binaries" / "linux64" / f"{any_fmu.stem}.so"
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True,
                         text=True, check=True).stdout
    symbols = {line.split()[-1] for line in out.splitlines() if line.strip()}
    assert set(FMI2_CS_API) <= symbols, sorted(set(FMI2_CS_API) - symbols)
    assert all(s.startswith("fmi2") for s in symbols), sorted(symbols)


# ---- status inquiries and what is not provided -------------------------------------------

@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
def test_status_inquiries_answer_as_the_standard_says(slave):
    from fmpy.fmi2 import fmi2Boolean, fmi2Integer, fmi2Real, fmi2Status, fmi2String
    f, c = slave.fmu, slave.c
    real, flag, integer, status, string = (fmi2Real(), fmi2Boolean(7), fmi2Integer(),
                                           fmi2Status(), fmi2String())
    # before any step: not allowed (instantiated), with a reason
    assert status_of(f.fmi2GetRealStatus, c, LAST_SUCCESSFUL_TIME, byref(real)) == ERROR
    assert any("not allowed" in m for m in slave.logged(ERROR))
    start(slave)
    run(slave, steps=3, h=0.1)
    assert status_of(f.fmi2GetRealStatus, c, LAST_SUCCESSFUL_TIME, byref(real)) == OK
    assert real.value == 2 * 0.1 + 0.1, "the master's last communication point + its step, exactly"
    assert status_of(f.fmi2GetBooleanStatus, c, TERMINATED, byref(flag)) == OK
    assert flag.value == 0, "the FMU never asks to end the simulation"
    # no asynchronous steps: every other kind is fmi2Discard (the standard's answer for a
    # status the slave cannot give), for every function
    for kind in (DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED):
        assert status_of(f.fmi2GetStatus, c, kind, byref(status)) == DISCARD
        assert status_of(f.fmi2GetIntegerStatus, c, kind, byref(integer)) == DISCARD
        assert status_of(f.fmi2GetStringStatus, c, kind, byref(string)) == DISCARD
    for kind in (DO_STEP_STATUS, PENDING_STATUS, TERMINATED):
        assert status_of(f.fmi2GetRealStatus, c, kind, byref(real)) == DISCARD
    for kind in (DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME):
        assert status_of(f.fmi2GetBooleanStatus, c, kind, byref(flag)) == DISCARD
    assert status_of(f.fmi2CancelStep, c) == ERROR, "no asynchronous step to cancel"
    assert slave.terminate() == OK
    assert status_of(f.fmi2GetRealStatus, c, LAST_SUCCESSFUL_TIME, byref(real)) == OK


@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
def test_unsupported_functions_are_logged_errors(slave):
    dll = slave.fmu.dll
    vr = (c_uint * 1)(0)
    x, dx = (c_double * 1)(1.0), (c_double * 1)()
    order = (c_int * 1)(1)
    start(slave)
    calls = {
        "fmi2GetDirectionalDerivative": (
            [c_void_p, POINTER(c_uint), c_int, POINTER(c_uint), c_int, POINTER(c_double),
             POINTER(c_double)], (slave.c, vr, 1, vr, 1, x, dx)),
        "fmi2SetRealInputDerivatives": (
            [c_void_p, POINTER(c_uint), c_int, POINTER(c_int), POINTER(c_double)],
            (slave.c, vr, 1, order, x)),
        "fmi2GetRealOutputDerivatives": (
            [c_void_p, POINTER(c_uint), c_int, POINTER(c_int), POINTER(c_double)],
            (slave.c, vr, 1, order, dx)),
    }
    for name, (argtypes, args) in calls.items():
        fn = getattr(dll, name)
        fn.argtypes, fn.restype = argtypes, c_int
        slave.clear_log()
        assert fn(*args) == ERROR, name
        assert any(name in m for m in slave.logged(ERROR)), (name, slave.messages)
    assert run(slave, steps=2), "the instance is still usable"


# ---- the state machine and the log -------------------------------------------------------------

def test_calls_out_of_their_state_are_errors_with_a_reason(slave):
    """Each call in a state where FMI 2.0 does not allow it: fmi2Error with a logged reason,
    the instance still usable; after terminate the outputs stay readable; reset starts over."""
    output = next(v.valueReference for v in slave.md.modelVariables
                  if v.causality == "output" and v.type == "Real")
    assert slave.do_step(0.0, 0.1) == ERROR
    assert any("not allowed in state instantiated" in m for m in slave.logged(ERROR))
    assert slave.get_real_vr([output])[0] == ERROR
    assert slave.exit_init() == ERROR
    start(slave, stop=1.0)
    assert slave.setup() == ERROR
    assert slave.enter_init() == ERROR
    assert slave.do_step(0.0, 0.5) <= WARNING
    assert slave.do_step(0.5 + 1e-12, 0.5) <= WARNING   # within the time tolerance, to the stop
    assert slave.terminate() == OK
    slave.clear_log()
    assert slave.do_step(1.0, 0.1) == ERROR
    assert any("not allowed" in m for m in slave.logged(ERROR)), slave.messages
    assert slave.get_real_vr([output])[0] <= WARNING     # outputs still readable
    assert slave.reset() == OK
    start(slave)
    assert slave.do_step(0.0, 0.1) <= WARNING


@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
def test_percent_signs_in_the_instance_name_are_not_format_strings(any_fmu, any_fmu_dir):
    s = new_slave(any_fmu, any_fmu_dir, "w%s%n%d")
    try:
        assert s.do_step(0.0, 0.1) == ERROR
        assert any("not allowed" in m for m in s.logged(ERROR))
    finally:
        s.free()


def test_logging_categories_can_be_switched(slave):
    """fmi2SetDebugLogging: all categories off (nCategories = 0) silences the log while the
    statuses still tell; a category switched on lets its messages through, and only them;
    an unknown category is an error."""
    from ctypes import c_char_p

    def debug_logging(on, *categories):
        names = (c_char_p * len(categories))(*categories) if categories else None
        return status_of(slave.fmu.fmi2SetDebugLogging, slave.c, on, len(categories), names)

    def categories():
        return [c for _, c, _ in slave.messages]

    start(slave)
    ins = real_inputs(slave)
    refused = ins[0].valueReference          # a non-finite input: fmi2Error
    clamped = [v for v in ins if v.max is not None and math.isfinite(float(v.max))]
    assert debug_logging(0) == OK                        # all off
    slave.clear_log()
    assert slave.set_real_vr([refused], [math.nan]) == ERROR
    for v in clamped[:1]:                    # an input beyond its range: fmi2Warning
        assert slave.set_real_vr([v.valueReference], [float(v.max) + 1.0]) == WARNING
    assert slave.messages == []
    assert debug_logging(1, b"logStatusWarning") == OK
    assert slave.set_real_vr([refused], [math.nan]) == ERROR
    assert slave.messages == [], "an error is not in the warning category"
    for v in clamped[:1]:
        assert slave.set_real_vr([v.valueReference], [float(v.max) + 1.0]) == WARNING
        assert categories() == ["logStatusWarning"]
    slave.clear_log()
    assert debug_logging(1, b"logStatusError") == OK
    assert slave.set_real_vr([refused], [math.nan]) == ERROR
    assert categories() == ["logStatusError"]
    slave.clear_log()
    assert debug_logging(1, b"noSuchCategory") == ERROR
    assert any("unknown log category" in m for m in slave.logged(ERROR)), slave.messages


# ---- FMU state -------------------------------------------------------------------------------

def test_restoring_a_state_and_stepping_again_is_bitwise_identical(slave):
    start(slave, seed=1)
    run(slave, seed=1, steps=5)
    st, state = slave.get_state()
    assert st == OK
    first = run(slave, seed=1, steps=8, t0=0.25)
    assert slave.set_state(state) == OK
    assert run(slave, seed=1, steps=8, t0=0.25) == first
    # fmi2GetFMUstate into an existing state overwrites it; free sets it to NULL
    assert slave.fmu.fmi2GetFMUstate(slave.c, byref(state)) == OK
    again = run(slave, seed=1, steps=3, t0=0.65)
    assert slave.set_state(state) == OK
    assert run(slave, seed=1, steps=3, t0=0.65) == again
    assert slave.free_state(state) == OK and not state.value


def test_a_state_restores_the_state_machine_too(slave):
    start(slave, stop=1.0)
    run(slave, steps=2)
    _, state = slave.get_state()
    expected = run(slave, steps=4, t0=0.1)
    assert slave.terminate() == OK
    assert slave.do_step(0.3, 0.05) == ERROR                 # terminated
    assert slave.set_state(state) == OK                      # back to stepComplete at 0.1
    assert run(slave, steps=4, t0=0.1) == expected
    slave.free_state(state)


def test_a_serialized_state_continues_in_another_instance(any_fmu, any_fmu_dir, slave):
    start(slave, seed=2)
    run(slave, seed=2, steps=4)
    _, state = slave.get_state()
    _, data = slave.serialize(state)
    expected = run(slave, seed=2, steps=6, t0=0.2)
    other = new_slave(any_fmu, any_fmu_dir, "other")
    try:
        st, copy = other.deserialize(data)
        assert st == OK and other.set_state(copy) == OK
        assert run(other, seed=2, steps=6, t0=0.2) == expected
        other.free_state(copy)
    finally:
        other.free()
    slave.free_state(state)


@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
def test_a_corrupt_serialized_state_is_refused(slave):
    """Truncated, one byte too long, one bit flipped, garbage, another FMU's name: refused
    with a reason, no state made."""
    start(slave)
    run(slave, steps=2)
    data = state_bytes(slave)
    assert data[:7] == b"T4WSFMU"
    ident = identifier(slave).encode()
    for bad in (data[:-1], data + b"\0", data[:20] + bytes([data[20] ^ 1]) + data[21:],
                b"garbage" * 40, data.replace(ident, ident[:-1] + bytes([ident[-1] ^ 1]))):
        slave.clear_log()
        st, state = slave.deserialize(bad)
        assert st == ERROR and not state.value
        assert any("rejected" in m for m in slave.logged(ERROR)), slave.messages


def produce_state_file(fmu: str, out_dir: str) -> None:
    """(Run in a separate Python process.) Start, step, serialize the state to state.bin and
    the continuation's outputs to expected.bin."""
    from fmpy import extract
    s = Slave(fmu, unzipdir=extract(fmu, str(Path(out_dir, "fmu"))), instance_name="producer")
    start(s, seed=3)
    run(s, seed=3, steps=4)
    _, state = s.get_state()
    _, data = s.serialize(state)
    Path(out_dir, "state.bin").write_bytes(data)
    Path(out_dir, "expected.bin").write_bytes(run(s, seed=3, steps=6, t0=0.2))
    s.free_state(state)
    s.free()


def test_a_serialized_state_crosses_a_process_boundary(any_fmu, any_fmu_dir, tmp_path):
    code = (f"import test_conformance as t; t.produce_state_file({str(any_fmu)!r}, "
            f"{str(tmp_path)!r})\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(FMU_TEST)] + ([os.environ["PYTHONPATH"]] if os.environ.get("PYTHONPATH") else [])))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=tmp_path, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    s = new_slave(any_fmu, any_fmu_dir, "consumer")
    try:
        st, state = s.deserialize((tmp_path / "state.bin").read_bytes())
        assert st == OK and s.set_state(state) == OK
        assert run(s, seed=3, steps=6, t0=0.2) == (tmp_path / "expected.bin").read_bytes()
        s.free_state(state)
    finally:
        s.free()


@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
def test_a_state_of_another_fmu_is_refused(any_fmu, any_fmu_dir, slave):
    """Every FMU has the same layer and serialization format: the serialized header, and for
    a live state the binary that made it, tell them apart (a state of another FMU given to
    fmi2SetFMUstate would read past its arrays)."""
    start(slave)
    for other_name in ALL_FMUS:
        if other_name == any_fmu.stem:
            continue
        other = Slave(paths.ensure_built(other_name), instance_name="other")
        try:
            start(other)
            data = state_bytes(other)
            _, foreign = other.get_state()    # a live state of the other binary, as a pointer
            size = c_size_t()
            for call in (lambda: slave.set_state(foreign),
                         lambda: status_of(slave.fmu.fmi2SerializedFMUstateSize, slave.c,
                                           foreign, byref(size)),
                         lambda: slave.free_state(foreign)):
                slave.clear_log()
                assert call() == ERROR
                assert any("not an FMU state of this FMU" in m for m in slave.logged(ERROR))
            assert other.free_state(foreign) == OK
        finally:
            other.free()
        slave.clear_log()
        st, state = slave.deserialize(data)
        assert st == ERROR and not state.value
        assert any("rejected" in m for m in slave.logged(ERROR)), slave.messages


# ---- reset and many instances ----------------------------------------------------------------

def runs_one_after_the_other(fmu, unzipdir, n: int, steps: int, h: float) -> list[bytes]:
    """The runs of seeds 0 .. n-1, each in its own instance, one after the other: what
    instances run side by side must give."""
    runs = []
    for i in range(n):
        s = new_slave(fmu, unzipdir, f"alone{i}")
        start(s, seed=i)
        runs.append(run(s, seed=i, steps=steps, h=h))
        s.free()
    return runs


def test_reset_gives_the_run_of_a_fresh_instance_bitwise(any_fmu, any_fmu_dir, slave):
    fresh = new_slave(any_fmu, any_fmu_dir, "fresh")
    try:
        start(fresh, seed=4)
        expected = run(fresh, seed=4, steps=12)
    finally:
        fresh.free()
    start(slave, seed=5)                      # something else first, then reset mid-run
    run(slave, seed=5, steps=7)
    assert slave.reset() == OK
    start(slave, seed=4)
    assert run(slave, seed=4, steps=12) == expected
    assert slave.terminate() == OK and slave.reset() == OK   # and after terminate
    start(slave, seed=4)
    assert run(slave, seed=4, steps=12) == expected


@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
def test_many_interleaved_instances_are_independent_bitwise(any_fmu, any_fmu_dir):
    n, steps, h = 6, 8, 0.05
    alone = runs_one_after_the_other(any_fmu, any_fmu_dir, n, steps, h)
    slaves = [new_slave(any_fmu, any_fmu_dir, f"mixed{i}") for i in range(n)]
    try:
        for i, s in enumerate(slaves):
            start(s, seed=i)
        mixed = [b""] * n
        for k in range(steps):                # round robin, one step each
            for i, s in enumerate(slaves):
                mixed[i] += run(s, seed=i, steps=1, h=h, t0=k * h)
        # run() with steps=1 and t0 = k h uses the same inputs as the k-th step of run()
        assert mixed == alone
    finally:
        for s in slaves:
            s.free()


def overlap(a: list, b: list) -> float:
    """Total time during which an interval of `a` and one of `b` both run."""
    total, j = 0.0, 0
    for start_a, end_a in a:
        while j < len(b) and b[j][1] <= start_a:
            j += 1
        k = j
        while k < len(b) and b[k][0] < end_a:
            total += max(0.0, min(end_a, b[k][1]) - max(start_a, b[k][0]))
            k += 1
    return total


def test_python_threads_give_the_sequential_runs_bitwise(any_fmu, any_fmu_dir):
    n, steps, h = 3, 60, 0.1
    sequential = runs_one_after_the_other(any_fmu, any_fmu_dir, n, steps, h)
    slaves = [new_slave(any_fmu, any_fmu_dir, f"thread{i}") for i in range(n)]
    results: list = [b""] * n

    def work(i):
        try:
            results[i] = run(slaves[i], seed=i, steps=steps, h=h)
        except Exception as e:   # noqa: BLE001 - compared (and so reported) below
            results[i] = e

    for i, s in enumerate(slaves):
        start(s, seed=i)
    threads = [threading.Thread(target=work, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in slaves:
        s.free()
    assert results == sequential


def python_runs_during_a_long_step(load_library, fmu, unzipdir, h=500.0) -> tuple[int, float]:
    """One thread makes a single long fmi2DoStep (Tractor4WS, h = 500 s: 5 10^4 internal
    steps) through the library as loaded by `load_library` (ctypes.CDLL or ctypes.PyDLL)
    while the main thread runs a Python loop. Returns how many loop iterations ran inside the
    call (leaving out 20 ms at either end, more than a GIL switch interval) and the call's
    duration. Were the GIL held through the call, the loop could not run at all.

    The window leaves out a fifth of the call at either end (at least 20 ms): between the
    time stamps and the C call the worker may be asked to hand the GIL over, and on a loaded
    machine (load 9 on 2 cores here) it may wait tens of ms to be scheduled again: with PyDLL
    the main thread's loop then ran some 10^3-10^4 iterations just before or after the call,
    not during it."""
    import ctypes
    s = new_slave(fmu, unzipdir, "long_step")
    start(s)
    so = Path(unzipdir) / "binaries" / "linux64" / f"{fmu.stem}.so"
    do_step = load_library(str(so)).fmi2DoStep   # the same loaded library, another binding
    do_step.argtypes = [c_void_p, c_double, c_double, c_int]
    do_step.restype = c_int
    call: dict = {}

    def step():
        call["enter"] = time.perf_counter()
        call["status"] = do_step(s.c, 0.0, h, 1)
        call["exit"] = time.perf_counter()

    worker = threading.Thread(target=step)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    s.free()
    assert call["status"] <= WARNING
    duration = call["exit"] - call["enter"]
    margin = max(0.02, 0.2 * duration)
    inside = [t for t in ticks if call["enter"] + margin < t < call["exit"] - margin]
    return len(inside), call["exit"] - call["enter"]


def test_python_threads_really_run_the_fmu_concurrently(tractor_fmu, tmp_path):
    """fmpy loads the FMU with ctypes.CDLL, which releases the GIL during each call: other
    Python threads run while one is inside fmi2DoStep (on another core, or preempted on a
    busy one: CPU/wall time ratios would depend on the machine's load, this does not). The
    control: the same call through ctypes.PyDLL, which keeps the GIL, lets nothing run."""
    import ctypes
    from fmpy import extract
    fmu, unzipdir = tractor_fmu, Path(extract(str(tractor_fmu), str(tmp_path / "tractor")))
    released, duration = python_runs_during_a_long_step(ctypes.CDLL, fmu, unzipdir)
    held, held_duration = python_runs_during_a_long_step(ctypes.PyDLL, fmu, unzipdir)
    print(f"Python loop iterations inside one {duration * 1e3:.0f} ms fmi2DoStep: {released} "
          f"with the GIL released (CDLL, as fmpy), {held} in {held_duration * 1e3:.0f} ms "
          f"with it held (PyDLL)")
    assert min(duration, held_duration) > 0.08, "the step is too short for the test"
    assert released > 100 and held == 0


def test_c_driver_pthreads_are_bitwise_the_sequential_runs(any_fmu):
    driver = paths.BUILD_DIR / f"fmu_stress_{any_fmu.stem}"
    so = paths.BUILD_DIR / "lib" / f"{any_fmu.stem}.so"
    if not driver.is_file():
        pytest.fail(f"{driver} missing: run `make`")
    done = subprocess.run([str(driver), "threads", str(so), "2", "1000", "0.1"],
                          capture_output=True, text=True, timeout=300)
    print(done.stdout)
    assert done.returncode == 0, done.stdout + done.stderr
    assert " 0 differ" in done.stdout


def test_c_driver_short_fuzz_finds_nothing(any_fmu):
    """A short run of the fuzz driver (`make fuzz` runs 5000 cases per FMU)."""
    driver = paths.BUILD_DIR / f"fmu_stress_{any_fmu.stem}"
    so = paths.BUILD_DIR / "lib" / f"{any_fmu.stem}.so"
    done = subprocess.run([str(driver), "fuzz", str(so), "500", "20261214"],
                          capture_output=True, text=True, timeout=300)
    print(done.stdout[-2000:])
    assert done.returncode == 0, done.stdout[-5000:] + done.stderr[-2000:]
    assert " 0 failures" in done.stdout


# ---- communication points ----------------------------------------------------------------------

def test_communication_points_are_compared_with_a_tolerance(slave):
    start(slave, stop=1.0)
    before = state_bytes(slave)
    for t, h, why in [(0.001, 0.1, "does not match"), (-0.1, 0.1, "does not match"),
                      (math.nan, 0.1, "does not match"), (0.0, 0.0, "positive"),
                      (0.0, -0.1, "positive"), (0.0, math.nan, "positive"),
                      (0.0, math.inf, "positive"), (0.0, 1.5, "stop time")]:
        slave.clear_log()
        assert slave.do_step(t, h) == ERROR, (t, h)
        assert any(why in m for m in slave.logged(ERROR)), (t, h, slave.messages)
        assert state_bytes(slave) == before, "a refused doStep changes nothing"
    # ten steps of 0.1 reach the stop time 1.0 although 0.1 + ... + 0.1 != 1.0 in binary;
    # the communication points are given as k/10, not as the FMU's accumulated time
    for k in range(10):
        assert slave.do_step(k / 10, 0.1) <= WARNING, (k, slave.logged(ERROR))
    assert slave.do_step(1.0, 1e-3) == ERROR     # past the stop time
    assert any("stop time" in m for m in slave.logged(ERROR))


@pytest.mark.parametrize("h", [1e12, 1e300])
def test_an_absurdly_long_step_returns_at_once(slave, h):
    """A stateless FMU just computes it; Tractor4WS, which integrates, discards it (with its
    state untouched) instead of running 1e14 or more internal steps."""
    start(slave)
    run(slave, steps=2)
    _, saved = slave.get_state()
    before = state_bytes(slave)
    t0 = time.perf_counter()
    st = slave.do_step(0.1, h)
    assert time.perf_counter() - t0 < 5.0
    if st == DISCARD:
        assert any("internal steps" in m for m in slave.logged(WARNING)), slave.messages
        assert slave.set_state(saved) == OK and state_bytes(slave) == before
        assert run(slave, steps=2, t0=0.1), "steps again after restoring its state"
    else:
        assert st <= WARNING
        assert all(math.isfinite(x) for x in slave.get_real_vr(real_vrs(slave))[1])
    slave.free_state(saved)


def test_variable_communication_step_sizes(slave):
    start(slave)
    t = 0.0
    for h in (0.01, 0.2, 0.003, 0.05, 1e-6, 0.1):
        assert slave.do_step(t, h) <= WARNING, h
        t += h
    from fmpy.fmi2 import fmi2Real
    value = fmi2Real()
    assert slave.fmu.fmi2GetRealStatus(slave.c, LAST_SUCCESSFUL_TIME, byref(value)) == OK
    assert value.value == pytest.approx(t, abs=1e-12)


# ---- instantiation -------------------------------------------------------------------------------

@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
def test_refused_instantiations_give_null_and_a_reason(any_fmu, any_fmu_dir):
    s = new_slave(any_fmu, any_fmu_dir, instantiate=False)
    guid = s.md.guid.encode()
    for name, kind, g, reason in [(b"x", fmi2CoSimulation, b"{not-the-guid}", "wrong GUID"),
                                  (b"x", fmi2CoSimulation, b"", "wrong GUID"),
                                  (b"x", fmi2ModelExchange, guid, "co-simulation only"),
                                  (b"", fmi2CoSimulation, guid, "non-empty")]:
        s.clear_log()
        assert not s.fmu.fmi2Instantiate(name, kind, g, b"file:///", s.callbacks, 0, 0)
        assert any(reason in m for m in s.logged(ERROR)), (reason, s.messages)
    assert not s.fmu.fmi2Instantiate(None, fmi2CoSimulation, guid, None, s.callbacks, 0, 0)
    assert not s.fmu.fmi2Instantiate(b"x", fmi2CoSimulation, None, None, s.callbacks, 0, 0)


@pytest.mark.parametrize("location", [None, b"", b"file:///", b"file:///no/such/dir",
                                      "resources", b"not a URI %s%n"])
@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
def test_any_resource_location_is_fine(any_fmu, any_fmu_dir, location):
    """No FMU of the project needs resources: NULL, empty, file:/// or anything else works."""
    if location == "resources":
        location = (any_fmu_dir / "resources").as_uri().encode()
    s = new_slave(any_fmu, any_fmu_dir, instantiate=False)
    c = s.fmu.fmi2Instantiate(b"where", fmi2CoSimulation, s.md.guid.encode(), location,
                              s.callbacks, 0, 0)
    assert c
    s.c = s.fmu.component = c
    try:
        start(s)
        run(s, steps=2)
    finally:
        s.fmu.fmi2FreeInstance(c)


# ---- bad values ----------------------------------------------------------------------------------

def settable_reals(s: Slave, phase: str):
    for v in s.md.modelVariables:
        if v.type != "Real":
            continue
        if v.causality == "input" or (v.causality == "parameter" and
                                      (phase == "init" or v.variability == "tunable")):
            yield v


def into(s: Slave, phase: str):
    assert s.setup(0.0, None) == OK and s.enter_init() == OK
    if phase == "step":
        assert s.exit_init() <= WARNING
        assert s.do_step(0.0, 0.05) <= WARNING


@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
@pytest.mark.parametrize("phase", ["init", "step"])
def test_non_finite_values_are_refused_with_a_reason_and_the_instance_untouched(slave, phase):
    into(slave, phase)
    before = state_bytes(slave)
    variables = list(settable_reals(slave, phase))
    assert variables
    for v in variables:
        for bad in (math.nan, math.inf, -math.inf):
            slave.clear_log()
            assert slave.set_real_vr([v.valueReference], [bad]) == ERROR, (v.name, bad)
            assert any(v.name in m and "not a finite number" in m
                       for m in slave.logged(ERROR)), (v.name, slave.messages)
            assert state_bytes(slave) == before, (v.name, bad)
    # one bad value refuses the whole call: the good ones before it are not applied either
    good = variables[0]
    assert slave.set_real_vr([good.valueReference, variables[-1].valueReference],
                             [float(good.start or 0.0) + 0.01, math.nan]) == ERROR
    assert state_bytes(slave) == before


@pytest.mark.isolated  # odd or random FMU calls: a crash fails this test only
@pytest.mark.parametrize("phase", ["init", "step"])
def test_parameters_outside_their_declared_range_are_refused(slave, phase):
    into(slave, phase)
    before = state_bytes(slave)
    checked = 0
    for v in settable_reals(slave, phase):
        if v.causality != "parameter":
            continue
        for bound, beyond in ((v.min, -1), (v.max, 1)):
            if bound is None or not math.isfinite(float(bound)):
                continue
            x = float(bound) + beyond * (abs(float(bound)) + 1.0)
            slave.clear_log()
            assert slave.set_real_vr([v.valueReference], [x]) == ERROR, (v.name, x)
            assert any("range" in m for m in slave.logged(ERROR)), slave.messages
            assert state_bytes(slave) == before
            checked += 1
    print(f"{checked} out-of-range parameter values refused")
    # every settable parameter with a finite bound was tried, and there were some
    bounded = sum(1 for v in settable_reals(slave, phase) if v.causality == "parameter"
                  for b in (v.min, v.max) if b is not None and math.isfinite(float(b)))
    assert checked == bounded
    if checked == 0:
        pytest.skip(f"{identifier(slave)} has no bounded parameter settable in {phase}")


def test_fixed_parameters_are_refused_after_initialization(slave):
    fixed = [v for v in slave.md.modelVariables
             if v.causality == "parameter" and v.variability == "fixed"]
    if not fixed:
        pytest.skip(f"{identifier(slave)} has no fixed parameter (all are tunable)")
    into(slave, "step")
    before = state_bytes(slave)
    for v in fixed:
        slave.clear_log()
        value = float(v.start or 0.0)   # even its own, valid value
        if v.type == "Real":
            st = slave.set_real_vr([v.valueReference], [value])
        else:
            st = slave.set_integer_vr([v.valueReference], [int(value)])
        assert st == ERROR, v.name
        assert any("fixed parameter" in m for m in slave.logged(ERROR)), slave.messages
        assert state_bytes(slave) == before


def test_unknown_references_outputs_constants_and_wrong_types_are_refused(slave):
    from fmpy.fmi2 import fmi2Boolean, fmi2ValueReference
    into(slave, "step")
    before = state_bytes(slave)
    n_vars = 1 + max(v.valueReference for v in slave.md.modelVariables)
    for vr in (n_vars, n_vars + 100, 2**32 - 1):
        for call in (lambda: slave.set_real_vr([vr], [1.0]),
                     lambda: slave.set_integer_vr([vr], [1]),
                     lambda: status_of(slave.fmu.fmi2SetBoolean, slave.c,
                                       (fmi2ValueReference * 1)(vr), 1, (fmi2Boolean * 1)(1)),
                     lambda: slave.get_real_vr([vr])[0]):
            slave.clear_log()
            assert call() == ERROR
            assert any("unknown value reference" in m for m in slave.logged(ERROR))
    refused = [v for v in slave.md.modelVariables
               if v.causality in ("output", "calculatedParameter", "local", "independent")
               or v.variability == "constant"]
    assert refused
    for v in refused:
        slave.clear_log()
        st = (slave.set_real_vr([v.valueReference], [1.0]) if v.type == "Real"
              else slave.set_integer_vr([v.valueReference], [1]))
        assert st == ERROR, v.name
        assert any(v.name in m for m in slave.logged(ERROR))
        if v.causality == "output" and v.type == "Real":
            assert any("it is an output" in m for m in slave.logged(ERROR)), slave.messages
    real = next(v for v in slave.md.modelVariables if v.type == "Real")
    assert slave.set_integer_vr([real.valueReference], [1]) == ERROR   # wrong type
    assert any("is of type Real" in m for m in slave.logged(ERROR))
    # a tunable choice (an Integer of named items): not by fmi2SetReal, nor beyond its items
    choices = variable_choices(Path(slave.unzipdir) / "modelDescription.xml")
    for v in slave.md.modelVariables:
        if v.name in choices and v.causality == "parameter" and v.variability == "tunable":
            slave.clear_log()
            assert slave.set_real_vr([v.valueReference], [1.0]) == ERROR, v.name
            assert slave.set_integer_vr([v.valueReference],
                                        [max(choices[v.name].values()) + 1]) == ERROR, v.name
            assert any(v.name in m for m in slave.logged(ERROR)), slave.messages
    assert state_bytes(slave) == before
    assert run(slave, steps=2, t0=0.05), "the instance still steps"


# ---- other masters and checkers --------------------------------------------------------------

def libcosim_last_values(fmu: Path, start_values: dict, names: list, stop: float, step: float):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    ex = CosimExecution.from_step_size(step_size=int(round(step * 1e9)))
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name="alone"))
    variables = {v.name.decode(): v for v in ex.slave_variables(idx)}
    for name, value in start_values.items():
        var = variables[name]
        assert var.type == CosimVariableType.REAL.value
        assert ex.real_initial_value(idx, var.reference, float(value))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    assert ex.simulate_until(int(round(stop * 1e9)))
    return dict(zip(names, obs.last_real_values(idx, [variables[n].reference for n in names])))


def test_libcosim_alone_gives_the_outputs_of_fmpy(any_fmu):
    from fmpy import simulate_fmu
    md = read_model_description(str(any_fmu))
    names = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    start_values = fmu_inputs(any_fmu.stem).drive
    stop, step = 2.0, 0.01
    r = simulate_fmu(str(any_fmu), stop_time=stop, output_interval=step,
                     start_values=start_values, output=names)
    c = libcosim_last_values(any_fmu, start_values, names, stop, step)
    worst = max(abs(c[n] - float(r[n][-1])) / max(1.0, abs(float(r[n][-1]))) for n in names)
    print(f"{any_fmu.stem}: {len(names)} outputs at t = {stop} s, worst relative difference "
          f"{worst:.3g}")
    for n in names:
        assert c[n] == pytest.approx(float(r[n][-1]), rel=1e-9, abs=1e-12), n


def fmutool(*args) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).parent / "fmutool"
    return subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True,
                          timeout=300)


def test_fmu_manipulation_toolbox_check_reports_no_error(any_fmu):
    done = fmutool("-input", any_fmu, "-check")
    out = done.stdout + done.stderr
    print(out)
    assert done.returncode == 0, out
    assert "This FMU seems to be compliant with FMI-2.0." in out
    assert "No semantic error against the FMI-2 standard." in out
    assert "ERROR" not in out and "WARNING" not in out


def test_fmu_manipulation_toolbox_check_does_catch_a_broken_fmu(rigid_wheel_fmu, tmp_path):
    """The checker's verdict means something: two variables with one name fail (FMI 2.0
    section 2.2.7; a shared value reference would be a legal alias in FMI 2.0)."""
    broken = tmp_path / "Broken.fmu"
    with zipfile.ZipFile(rigid_wheel_fmu) as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                data = data.replace(b'name="slip"', b'name="normalLoad"', 1)
            dst.writestr(item, data)
    out = (lambda d: d.stdout + d.stderr)(fmutool("-input", broken, "-check"))
    print(out)
    assert "ERROR" in out and "Name 'normalLoad' is used by several variables" in out
    assert "No semantic error" not in out


# ---- an FMU state is untrusted input (issue 11) ------------------------------------------------
# The serialized checksum is a plain FNV-1a anyone can recompute: it detects corruption, not
# forgery. So a state must pass the same checks as the values it carries would at fmi2SetXXX
# (declared type and range) and the model's own validation, whatever the state claims.

def _value_offset(s: Slave, data: bytes) -> int:
    """Byte offset of v[0] in a serialized state (layout in sources/fmu/fmu_core.c)."""
    return state_value_offset(data, identifier(s))


def forge(s: Slave, data: bytes, **values) -> bytes:
    """data with the given variables (use '__' for '.') replaced, checksum recomputed: what
    anyone can make of a serialized state without any forging skill."""
    off = _value_offset(s, data)
    return with_doubles(data, {off + 8 * s.vr[key.replace("__", ".")]: x
                               for key, x in values.items()})


def refused_state(s: Slave, data: bytes, *words: str) -> None:
    """The forged state is refused by fmi2DeSerializeFMUstate with a reason naming words."""
    s.clear_log()
    st, state = s.deserialize(data)
    if st == OK:
        s.free_state(state)
    assert st == ERROR, f"a forged state was accepted ({words})"
    text = " ".join(s.logged(ERROR))
    assert all(w in text for w in words), (words, s.messages)


def stepped_state(s: Slave) -> bytes:
    start(s, seed=4)
    run(s, seed=4, steps=3)
    return state_bytes(s)


def integer_variables(s: Slave):
    return [v for v in s.md.modelVariables if v.type in ("Integer", "Enumeration", "Boolean")
            and v.causality in ("parameter", "input")]


def test_a_state_with_an_out_of_range_integer_is_refused(slave):
    """A double of 1e10 in an Integer slot was cast to int (undefined behaviour; fmi2GetInteger
    then returned -2147483648 with fmi2OK)."""
    data = stepped_state(slave)
    before = state_bytes(slave)
    for var in integer_variables(slave):
        for x in (1e10, -1e10, 1.5, float(2 ** 31)):
            refused_state(slave, forge(slave, data, **{var.name: x}), var.name)
    assert state_bytes(slave) == before, "a refused state changes nothing"
    assert run(slave, steps=2, t0=0.15)


def test_a_state_with_values_outside_their_declared_ranges_is_refused(slave):
    """Every parameter and input beyond its declared min or max inside a state is refused
    (before, all 2,990 value mutations of Tractor4WS states were accepted)."""
    data = stepped_state(slave)
    before = state_bytes(slave)
    checked = 0
    for var in slave.md.modelVariables:
        if var.causality not in ("parameter", "input") or var.type != "Real":
            continue
        for bound, beyond in ((var.min, -1.0), (var.max, 1.0)):
            if bound is None:
                continue
            x = float(bound) + beyond * (abs(float(bound)) + 1.0)
            refused_state(slave, forge(slave, data, **{var.name: x}), var.name, "range")
            checked += 1
    assert checked > 0
    assert state_bytes(slave) == before
    assert run(slave, steps=2, t0=0.15)


def test_a_state_with_a_refused_parameter_is_refused():
    """fmi2SetReal(draft.A = -1e4) is refused; the same value inside a state was accepted and
    the implement pushed the tractor at 74.9 kN with fmi2OK."""
    s = Slave(built_fmu("Implement"), instance_name="implement")
    try:
        data = stepped_state(s)
        assert s.set(draft__A=-1e4) == ERROR
        refused_state(s, forge(s, data, draft__A=-1e4), "draft.A", "-10000")
        st, state = s.deserialize(forge(s, data, draft__A=100.0))   # a legal value is fine
        assert st == OK and s.set_state(state) == OK
        assert s.get("draft.A")[1]["draft.A"] == 100.0
        s.free_state(state)
    finally:
        s.free()


def test_a_state_never_smuggles_in_what_validation_refuses(any_fmu, any_fmu_dir):
    """Each value in its range, the combination refused by the model's validation (which the
    state's own "parameters validated" flag must not skip): the polynomial pressure-sinkage
    law with all coefficients 0, an implement whose draft overflows."""
    forged = fmu_inputs(any_fmu.stem).refused_combination
    s = new_slave(any_fmu, any_fmu_dir)
    try:
        data = stepped_state(s)
        refused_state(s, forge(s, data, **{k.replace(".", "__"): v for k, v in forged[0].items()}),
                      *forged[1], "validation")
    finally:
        s.free()


@pytest.mark.parametrize("speed", [math.nan, -60.0, 1e6])   # V is signed (reverse gear): |V| <= 50 m/s
def test_a_state_with_a_corrupt_tractor_state_is_refused(speed):
    """The model's working data is checked too: Tractor4WS's CG speed (the first double of
    its model state, right after the values) non-finite or beyond 50 m/s either way (V < 0
    is the reverse gear, a legal state: test_step_stability.py)."""
    s = Slave(built_fmu("Tractor4WS"), instance_name="tractor")
    try:
        data = stepped_state(s)
        off = _value_offset(s, data) + 8 * len(s.md.modelVariables)
        (v,) = struct.unpack_from("<d", data, off)
        assert 0.5 < v < 1.5, "the CG speed of the stepped state"
        refused_state(s, with_doubles(data, {off: speed}), "Tractor4WS state", "speed")
    finally:
        s.free()


@pytest.mark.parametrize("step", [-0.01, -0.0, 0.0, 1e-300, 5e-324])
def test_a_state_with_a_bad_solver_step_size_is_refused_and_never_hangs(step):
    """A negative or -0.0 solver.stepSize passed the old `h / stepSize > 1e7` guard and the
    split loop never ended; negating steering.rearGain with it left even the old checksum
    unchanged. The forged state is refused, so doStep is never reached with it."""
    s = Slave(built_fmu("Tractor4WS"), instance_name="tractor")
    try:
        data = stepped_state(s)
        refused_state(s, forge(s, data, solver__stepSize=step, steering__rearGain=-0.25),
                      "solver.stepSize")
        assert s.do_step(0.15, 0.05) <= WARNING   # the instance is unchanged and usable
    finally:
        s.free()


# ---- time belongs to the master ----------------------------------------------------------------

@pytest.mark.parametrize("clock", ["k*h", "ns"])
def test_c_driver_fixed_step_master_is_followed_for_5e7_steps(implement_fmu, clock):
    """5e7 doSteps of 1 ms with the communication point k * h (a fixed-step master) or in
    integer nanoseconds (libcosim), from the C driver (about 3 s): the FMU used to sum its own
    time and refused step 48,783,171 ("does not match the FMU's time"). Taking the master's
    point once it agrees within the tolerance keeps every step of any length of run."""
    driver = paths.BUILD_DIR / "fmu_stress_Implement"
    so = paths.BUILD_DIR / "lib" / "Implement.so"
    args = [str(driver), "clock", str(so), "50000000", "0.001"] + (["ns"] if clock == "ns" else [])
    done = subprocess.run(args, capture_output=True, text=True, timeout=300)
    print(done.stdout[-2000:])
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert "50000000 of 50000000 fixed steps" in done.stdout


def test_the_time_is_the_masters_communication_point(slave):
    """Within the tolerance the master's point is the time: after a step from a point 1e-12 s
    off, the next point is that point + h exactly."""
    start(slave)
    assert slave.do_step(1e-12, 0.1) <= WARNING
    t = 1e-12 + 0.1
    assert slave.do_step(t, 0.1) <= WARNING
    value = c_double()
    assert status_of(slave.fmu.fmi2GetRealStatus, slave.c, LAST_SUCCESSFUL_TIME,
                     byref(value)) == OK
    assert value.value == t + 0.1


# ---- reading never changes the result ----------------------------------------------------------

def test_reading_outputs_and_provisional_inputs_never_change_the_trajectory(any_fmu, any_fmu_dir):
    """Two runs with the same inputs at every doStep; between the steps one of them sets other
    (provisional) inputs, reads all outputs, and sets the real inputs again, as a master
    iterating a loop does. Bitwise the same values after every step (before, the output refresh
    overwrote the slip solve's warm start: 65 of 69 Tractor4WS outputs differed after 30 s)."""
    plain, curious = new_slave(any_fmu, any_fmu_dir, "plain"), new_slave(any_fmu, any_fmu_dir,
                                                                          "curious")
    try:
        start(plain, seed=5)
        start(curious, seed=5)
        ins = real_inputs(plain)
        vrs = real_vrs(plain)
        h = 0.1
        for k in range(60):
            t = k * h
            values = [input_value(plain, v, t, 5) for v in ins]
            for s in (plain, curious):
                assert s.set_real_vr([v.valueReference for v in ins], values) <= WARNING
            for trial in (0.5, 2.0):    # provisional inputs, read, then the real ones
                assert curious.set_real_vr([v.valueReference for v in ins],
                                           [x * trial + 0.01 for x in values]) <= WARNING
                assert curious.get_real_vr(vrs)[0] <= WARNING
            assert curious.set_real_vr([v.valueReference for v in ins], values) <= WARNING
            assert curious.get_real_vr(vrs)[0] <= WARNING
            assert plain.do_step(t, h) <= WARNING and curious.do_step(t, h) <= WARNING
            a, b = plain.get_real_vr(vrs)[1], curious.get_real_vr(vrs)[1]
            names = [v.name for v in plain.md.modelVariables if v.type == "Real"]
            differ = [names[i] for i, (x, y) in enumerate(zip(a, b))
                      if struct.pack("d", x) != struct.pack("d", y)]
            assert not differ, f"step {k}: {len(differ)} values differ: {differ[:8]}"
    finally:
        plain.free()
        curious.free()
