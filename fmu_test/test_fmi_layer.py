"""The shared FMI layer at the C ABI, with what fmpy's own classes never pass: NULL callback
functions, a NULL logger, NULL memory callbacks, a NULL instance, NULL arrays with n = 0.
Raw ctypes on each FMU's binary (the any_fmu fixture): every FMU of the project has this layer.
"""
from __future__ import annotations

import ctypes
from ctypes import (CFUNCTYPE, POINTER, Structure, byref, c_char, c_char_p, c_double, c_int,
                    c_size_t, c_uint, c_void_p)

import pytest
from fmpy import read_model_description

from fmu_helpers import fmu_inputs

OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3
LOGGER = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p)
ALLOC = CFUNCTYPE(c_void_p, c_size_t, c_size_t)
FREE = CFUNCTYPE(None, c_void_p)
STEP_FINISHED = CFUNCTYPE(None, c_void_p, c_int)


class Callbacks(Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", ALLOC), ("freeMemory", FREE),
                ("stepFinished", STEP_FINISHED), ("componentEnvironment", c_void_p)]


@pytest.fixture
def lib_and_md(any_fmu, any_fmu_dir):
    md = read_model_description(str(any_fmu))
    lib = ctypes.CDLL(f"{any_fmu_dir}/binaries/linux64/{md.coSimulation.modelIdentifier}.so")
    lib.fmi2Instantiate.restype = c_void_p
    lib.fmi2Instantiate.argtypes = [c_char_p, c_int, c_char_p, c_char_p, POINTER(Callbacks),
                                    c_int, c_int]
    lib.fmi2GetTypesPlatform.restype = c_char_p
    lib.fmi2GetVersion.restype = c_char_p
    for name in ("fmi2SetupExperiment",):
        getattr(lib, name).argtypes = [c_void_p, c_int, c_double, c_double, c_int, c_double]
    for name in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
                 "fmi2Reset", "fmi2CancelStep"):
        getattr(lib, name).argtypes = [c_void_p]
    lib.fmi2FreeInstance.argtypes = [c_void_p]
    lib.fmi2FreeInstance.restype = None
    lib.fmi2DoStep.argtypes = [c_void_p, c_double, c_double, c_int]
    for name in ("fmi2GetReal", "fmi2SetReal", "fmi2GetInteger", "fmi2SetInteger",
                 "fmi2GetBoolean", "fmi2SetBoolean", "fmi2GetString", "fmi2SetString"):
        getattr(lib, name).argtypes = [c_void_p, POINTER(c_uint), c_size_t, c_void_p]
    lib.fmi2GetFMUstate.argtypes = [c_void_p, POINTER(c_void_p)]
    lib.fmi2SetFMUstate.argtypes = [c_void_p, c_void_p]
    lib.fmi2FreeFMUstate.argtypes = [c_void_p, POINTER(c_void_p)]
    lib.fmi2SerializedFMUstateSize.argtypes = [c_void_p, c_void_p, POINTER(c_size_t)]
    lib.fmi2SerializeFMUstate.argtypes = [c_void_p, c_void_p, POINTER(c_char), c_size_t]
    lib.fmi2DeSerializeFMUstate.argtypes = [c_void_p, POINTER(c_char), c_size_t,
                                            POINTER(c_void_p)]
    lib.fmi2SetDebugLogging.argtypes = [c_void_p, c_int, c_size_t, POINTER(c_char_p)]
    lib.fmi2GetRealStatus.argtypes = [c_void_p, c_int, POINTER(c_double)]
    return lib, md


def test_types_platform_and_version(lib_and_md):
    lib, _ = lib_and_md
    assert lib.fmi2GetTypesPlatform() == b"default"
    assert lib.fmi2GetVersion() == b"2.0"


def test_null_callbacks_pointer_gives_null_instance(lib_and_md):
    lib, md = lib_and_md
    assert not lib.fmi2Instantiate(b"x", 1, md.guid.encode(), None, None, 0, 0)


def test_null_logger_and_memory_callbacks_run_a_whole_simulation(lib_and_md):
    lib, md = lib_and_md
    cb = Callbacks()   # every function pointer NULL
    c = lib.fmi2Instantiate(b"bare", 1, md.guid.encode(), None, byref(cb), 0, 1)
    assert c
    vr = {v.name: v.valueReference for v in md.modelVariables}
    # an input, a value for it, and an output then positive (the FMU's test_inputs.toml)
    name_in, value_in, name_out = fmu_inputs(md.coSimulation.modelIdentifier).driven
    try:
        assert lib.fmi2DoStep(c, 0.0, 0.1, 1) == ERROR     # illegal, and no logger to tell
        assert lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0) == OK
        assert lib.fmi2EnterInitializationMode(c) == OK
        ref = (c_uint * 1)(vr[name_in])
        assert lib.fmi2SetReal(c, ref, 1, (c_double * 1)(float("nan"))) == ERROR
        assert lib.fmi2SetReal(c, ref, 1, (c_double * 1)(value_in)) == OK
        assert lib.fmi2ExitInitializationMode(c) <= WARNING
        assert lib.fmi2DoStep(c, 0.0, 0.5, 1) <= WARNING
        out = (c_double * 1)()
        assert lib.fmi2GetReal(c, (c_uint * 1)(vr[name_out]), 1, out) <= WARNING
        assert out[0] > 0, f"{name_in} = {value_in} gives a positive {name_out}"
        state = c_void_p()
        assert lib.fmi2GetFMUstate(c, byref(state)) == OK
        size = c_size_t()
        assert lib.fmi2SerializedFMUstateSize(c, state, byref(size)) == OK
        buf = (c_char * size.value)()
        assert lib.fmi2SerializeFMUstate(c, state, buf, size) == OK
        assert lib.fmi2SerializeFMUstate(c, state, buf, size.value - 1) == ERROR
        copy = c_void_p()
        assert lib.fmi2DeSerializeFMUstate(c, buf, size, byref(copy)) == OK
        assert lib.fmi2SetFMUstate(c, copy) == OK
        assert lib.fmi2SetFMUstate(c, None) == ERROR
        assert lib.fmi2FreeFMUstate(c, byref(copy)) == OK and not copy.value
        assert lib.fmi2FreeFMUstate(c, byref(state)) == OK
        assert lib.fmi2Terminate(c) == OK
    finally:
        lib.fmi2FreeInstance(c)


def test_null_instance_is_an_error_everywhere(lib_and_md):
    lib, _ = lib_and_md
    value = (c_double * 1)()
    ref = (c_uint * 1)(0)
    assert lib.fmi2SetupExperiment(None, 0, 0.0, 0.0, 0, 0.0) == ERROR
    for name in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
                 "fmi2Reset", "fmi2CancelStep"):
        assert getattr(lib, name)(None) == ERROR, name
    assert lib.fmi2DoStep(None, 0.0, 0.1, 1) == ERROR
    for name in ("fmi2GetReal", "fmi2SetReal", "fmi2GetInteger", "fmi2SetInteger",
                 "fmi2GetBoolean", "fmi2SetBoolean", "fmi2GetString", "fmi2SetString"):
        assert getattr(lib, name)(None, ref, 1, value) == ERROR, name
    state = c_void_p()
    assert lib.fmi2GetFMUstate(None, byref(state)) == ERROR
    assert lib.fmi2SetDebugLogging(None, 1, 0, None) == ERROR
    assert lib.fmi2GetRealStatus(None, 2, value) == ERROR
    lib.fmi2FreeInstance(None)   # a no-op, not a crash


def test_null_arrays_with_zero_length_are_fine(lib_and_md):
    lib, md = lib_and_md
    cb = Callbacks()
    c = lib.fmi2Instantiate(b"empty", 1, md.guid.encode(), b"file:///tmp", byref(cb), 0, 0)
    assert c
    try:
        for name in ("fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString"):
            assert getattr(lib, name)(c, None, 0, None) == OK, name
        assert lib.fmi2SetReal(c, None, 1, None) == ERROR   # n = 1 needs arrays
        assert lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
        assert lib.fmi2EnterInitializationMode(c) == OK
        for name in ("fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString"):
            assert getattr(lib, name)(c, None, 0, None) == OK, name
        assert lib.fmi2SetDebugLogging(c, 1, 0, None) == OK
        assert lib.fmi2SetDebugLogging(c, 1, 2, None) == ERROR
    finally:
        lib.fmi2FreeInstance(c)
