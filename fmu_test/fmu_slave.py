"""A thin FMI 2.0 co-simulation master for conformance tests, on fmpy's FMU2Slave.

Unlike fmpy's convenience methods, every call returns the fmi2Status (fmpy raises on
fmi2Error/fmi2Fatal; that is caught and turned back into the status), and the logger
collects the FMU's messages, formatted by fmpy's native logger proxy.
"""
from __future__ import annotations

import itertools
import weakref
from ctypes import byref, c_char, c_size_t, c_void_p, cast, POINTER

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, defaultCallbacks, fmi2Boolean, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE, fmi2Integer, fmi2Real, fmi2ValueReference)
from fmpy.logging import addLoggerProxy

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4


# fmpy's native logger proxy (addLoggerProxy) formats the variadic message, then calls one
# process-wide Python logger: the one registered last. So there is exactly one logger here,
# alive for the whole process, and it hands each message to the Slave whose
# componentEnvironment the FMU passes back (a Slave registered last no longer collects the
# messages of all instances, and no freed callback is ever called).
_SLAVES: "weakref.WeakValueDictionary[int, Slave]" = weakref.WeakValueDictionary()
_next_env = itertools.count(1)


def _dispatch(env, name, status, category, message):
    slave = _SLAVES.get(env or 0)
    if slave is not None:
        slave.messages.append((status, (category or b"").decode(), (message or b"").decode()))


_LOGGER = fmi2CallbackLoggerTYPE(_dispatch)


def status_of(call, *args):
    """Run a raw fmi2* call, returning its status instead of raising."""
    try:
        return call(*args)
    except FMICallException as e:
        return e.status


class Slave:
    def __init__(self, fmu_path, unzipdir=None, instance_name="instance", logging_on=True,
                 instantiate=True):
        self.md = read_model_description(str(fmu_path))
        self.unzipdir = unzipdir or extract(str(fmu_path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.var = {v.name: v for v in self.md.modelVariables}
        self.messages = []   # (status, category, message)
        self._env = next(_next_env)
        _SLAVES[self._env] = self
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = _LOGGER
        self.callbacks.allocateMemory = defaultCallbacks.allocateMemory
        self.callbacks.freeMemory = defaultCallbacks.freeMemory
        self.callbacks.componentEnvironment = self._env
        addLoggerProxy(byref(self.callbacks))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        if instantiate:
            self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)
        self.c = self.fmu.component

    def logged(self, status=None):
        return [m for s, _, m in self.messages if status is None or s == status]

    def clear_log(self):
        self.messages.clear()

    # ---- lifecycle -------------------------------------------------------------------
    def setup(self, start=0.0, stop=None):
        return status_of(self.fmu.fmi2SetupExperiment, self.c, 0, 0.0, start,
                         1 if stop is not None else 0, stop if stop is not None else 0.0)

    def enter_init(self):
        return status_of(self.fmu.fmi2EnterInitializationMode, self.c)

    def exit_init(self):
        return status_of(self.fmu.fmi2ExitInitializationMode, self.c)

    def start(self, start=0.0, stop=None, **values):
        """setup, enter initialization, set values, exit initialization: into stepComplete."""
        assert self.setup(start, stop) == OK
        assert self.enter_init() == OK
        if values:
            assert self.set(**values) <= WARNING
        assert self.exit_init() <= WARNING

    def do_step(self, t, h):
        return status_of(self.fmu.fmi2DoStep, self.c, t, h, 1)

    def reset(self):
        return status_of(self.fmu.fmi2Reset, self.c)

    def terminate(self):
        return status_of(self.fmu.fmi2Terminate, self.c)

    def free(self):
        self.fmu.freeInstance()

    # ---- values ----------------------------------------------------------------------
    def _kind(self, name):
        return self.var[name].type

    def set_real_vr(self, vrs, values):
        n = len(vrs)
        return status_of(self.fmu.fmi2SetReal, self.c, (fmi2ValueReference * n)(*vrs), n,
                         (fmi2Real * n)(*values))

    def set_integer_vr(self, vrs, values):
        n = len(vrs)
        return status_of(self.fmu.fmi2SetInteger, self.c, (fmi2ValueReference * n)(*vrs), n,
                         (fmi2Integer * n)(*values))

    def get_real_vr(self, vrs):
        n = len(vrs)
        out = (fmi2Real * n)()
        st = status_of(self.fmu.fmi2GetReal, self.c, (fmi2ValueReference * n)(*vrs), n, out)
        return st, list(out)

    def set(self, **values):
        """Set variables by name (use '__' for '.'), all in one call per type; worst status."""
        reals, ints, bools = {}, {}, {}
        for key, x in values.items():
            name = key.replace("__", ".")
            kind = self._kind(name)
            (reals if kind == "Real" else bools if kind == "Boolean" else ints)[self.vr[name]] = x
        st = OK
        if reals:
            st = max(st, self.set_real_vr(list(reals), list(reals.values())))
        if ints:
            st = max(st, self.set_integer_vr(list(ints), [int(v) for v in ints.values()]))
        if bools:
            n = len(bools)
            st = max(st, status_of(self.fmu.fmi2SetBoolean, self.c,
                                   (fmi2ValueReference * n)(*bools), n,
                                   (fmi2Boolean * n)(*[int(bool(b)) for b in bools.values()])))
        return st

    def get(self, *names):
        """(status, {name: value}) for Real variables."""
        st, vals = self.get_real_vr([self.vr[n] for n in names])
        return st, dict(zip(names, vals))

    def get_integer(self, name):
        out = (fmi2Integer * 1)()
        st = status_of(self.fmu.fmi2GetInteger, self.c, (fmi2ValueReference * 1)(self.vr[name]),
                       1, out)
        return st, out[0]

    # ---- FMU state -------------------------------------------------------------------
    def get_state(self):
        state = c_void_p()
        st = status_of(self.fmu.fmi2GetFMUstate, self.c, byref(state))
        return st, state

    def set_state(self, state):
        return status_of(self.fmu.fmi2SetFMUstate, self.c, state)

    def free_state(self, state):
        return status_of(self.fmu.fmi2FreeFMUstate, self.c, byref(state))

    def serialize(self, state):
        size = c_size_t()
        assert status_of(self.fmu.fmi2SerializedFMUstateSize, self.c, state, byref(size)) == OK
        buf = (c_char * size.value)()
        st = status_of(self.fmu.fmi2SerializeFMUstate, self.c, state, buf, size)
        return st, bytes(buf)

    def deserialize(self, data: bytes):
        state = c_void_p()
        buf = (c_char * len(data)).from_buffer_copy(data)
        st = status_of(self.fmu.fmi2DeSerializeFMUstate, self.c, cast(buf, POINTER(c_char)),
                       len(data), byref(state))
        return st, state
