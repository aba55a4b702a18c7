"""One driver for a test that runs on both FMI versions of an FMU: `open_fmu(name, version)`
gives an object with the same status-returning calls (start, set, get, do_step, the
serialized FMU state, the log) over fmu_slave.Slave (FMI 2.0) or test_fmi3.Fmu3 (FMI 3.0).
"""
from __future__ import annotations

from ctypes import c_void_p

from fmpy.fmi1 import FMICallException

from fmu_helpers import built_fmu
from fmu_slave import ERROR, OK, Slave, status_of
from test_fmi3 import Fmu3

VERSIONS = (2, 3)
MAGIC = {2: b"T4WSFMU\0", 3: b"T4WSFM3\0"}


class Either:
    def __init__(self, name: str, version: int, instance: str = "t"):
        self.name, self.version = name, version
        self.f = Slave(built_fmu(name), instance_name=instance) if version == 2 \
            else Fmu3(name, instance)
        self.md, self.vr, self.var = self.f.md, self.f.vr, self.f.var

    # ---- lifecycle and values --------------------------------------------------------------
    def start(self, start: float = 0.0, **values):
        self.f.start(start, **values)

    def set(self, **values) -> int:
        return self.f.set(**values)

    def get(self, *names):
        return self.f.get(*names)

    def do_step(self, t: float, h: float) -> int:
        return self.f.do_step(t, h)

    def errors(self) -> list[str]:
        return self.f.logged(ERROR) if self.version == 2 else self.f.errors()

    def messages(self) -> list[str]:
        return self.f.logged() if self.version == 3 else self.f.logged()

    def close(self):
        self.f.free()

    # ---- FMU states ------------------------------------------------------------------------
    def get_state(self):
        if self.version == 2:
            st, s = self.f.get_state()
            assert st == OK
            return s
        return self.f.fmu.getFMUState()

    def set_state(self, s) -> int:
        if self.version == 2:
            return self.f.set_state(s)
        return status_of(self.f.fmu.fmi3SetFMUState, self.f.fmu.component, s)

    def free_state(self, s):
        if self.version == 2:
            self.f.free_state(s)
        else:
            self.f.fmu.freeFMUState(s)

    def state_bytes(self) -> bytes:
        s = self.get_state()
        try:
            if self.version == 2:
                st, data = self.f.serialize(s)
                assert st == OK
                return data
            return bytes(self.f.fmu.serializeFMUState(s))
        finally:
            self.free_state(s)

    def deserialize(self, data: bytes):
        """(status, state or None)."""
        if self.version == 2:
            st, s = self.f.deserialize(data)
            return st, (s if st == OK else None)
        try:
            return OK, self.f.fmu.deserializeFMUState(data)
        except FMICallException as e:
            return e.status, None

    def load(self, data: bytes) -> int:
        """Deserialize and set the state: the worst status (the state freed)."""
        st, s = self.deserialize(data)
        if st != OK:
            return st
        try:
            return self.set_state(s)
        finally:
            self.free_state(s)


def open_fmu(name: str, version: int, instance: str = "t") -> Either:
    return Either(name, version, instance)
