"""Every field of an FMU state is checked, on FMI 2.0 and FMI 3.0 (docs/conformance.md, "What
a state guarantees"):

- every field of Tractor4WS's working data forged alone in an intact-looking serialized state
  (checksum recomputed): the dynamic state, every warm start of every wheel and axle, the
  step-stability rate, its point, derivatives and inputs, the flags, the step counter near
  the 64-bit limit: refused with a reason, the instance unchanged;
- outputs stored in a state are never returned as they are: forged outputs of each of the
  six FMUs come back computed from the restored state (a 1e6 m/s speed, a 1 GN force);
  a cached evaluation that is not the one of its state is dropped;
- a state of another format version (older and newer), of another identifier or GUID of
  another length (longer, or a prefix) is refused;
- a state the FMU wrote is always accepted back: one saved between two sets of one
  consistent change (soil.sinkageModel = 2 before its coefficients);
- a repeated communication point is refused however large the time (t = 3.6e4 s with
  h = 1e-5 s, t = 1e7 s with h = 0.01 s).
"""
from __future__ import annotations

import math
import struct

import pytest

from fmu_helpers import ALL_FMUS, fmu_inputs
from either_version import MAGIC, VERSIONS, open_fmu
from fmu_helpers import POLYNOMIAL
from fmu_slave import ERROR, OK, WARNING
from state_layout import FORGERIES, STEER_FIELDS, forged, header, resealed, with_value

def stepped_tractor(version, steps=20, h=0.05, **values):
    f = open_fmu("Tractor4WS", version)
    f.start(0.0, steeringWheelAngle=-250 * math.pi / 180, **values)
    for k in range(steps):
        assert f.do_step(k * h, h) <= WARNING, f.errors()
    return f


# ---- every field of Tractor4WS's working data ------------------------------------------------



@pytest.mark.parametrize("version", VERSIONS)
def test_every_forged_field_of_the_tractor_state_is_refused(version):
    f = stepped_tractor(version)
    try:
        data = f.state_bytes()
        assert f.load(data) == OK   # the state as it was written is accepted
        accepted = []
        for field, value in FORGERIES:
            n = len(f.errors())
            st = f.load(forged(data, field, value))
            text = " ".join(f.errors()[n:])
            if st != ERROR or "Tractor4WS state" not in text:
                accepted.append(f"{field} = {value}: status {st}, {text!r}")
        assert not accepted, "forged fields accepted:\n  " + "\n  ".join(accepted)
        assert f.state_bytes() == data   # nothing of it reached the instance
        assert f.do_step(1.0, 0.05) <= WARNING
    finally:
        f.close()


@pytest.mark.parametrize("version", VERSIONS)
def test_a_rate_at_its_bound_and_a_counter_with_headroom_are_accepted_and_step(version):
    """The largest values the FMU writes itself (a rate of 1e7 1/s, 2^53 steps) go on."""
    f = stepped_tractor(version)
    try:
        data = forged(forged(f.state_bytes(), "stiffness", 1e7), "steps", 2**53)
        assert f.load(data) == OK, f.errors()
        assert f.do_step(1.0, 0.05) <= WARNING, f.errors()
        assert f.load(f.state_bytes()) == OK   # and its own state after it
    finally:
        f.close()


@pytest.mark.parametrize("version", VERSIONS)
def test_a_forged_cached_evaluation_is_dropped_not_returned(version):
    """A cached force of 1 GN (a thrust, a lateral force) in a state whose dynamic state is
    intact: the outputs after the restore are those of the state, within the solves'
    tolerance, and the next step the one from the true forces."""
    f = stepped_tractor(version)
    names = ["force.x", "force.y", "tire.fl.thrust", "tire.rr.lateralForce", "speed"]
    try:
        data = f.state_bytes()
        st, want = f.get(*names)
        assert st == OK
        assert f.do_step(1.0, 0.05) <= WARNING
        _, next_want = f.get(*names)
        for field in ("cache.force_x", "cache.tire[0].thrust", "cache.tire[3].lateral_force"):
            assert f.load(forged(data, field, 1e9)) == OK, f.errors()
            st, got = f.get(*names)
            assert st == OK
            for k in names:
                assert got[k] == pytest.approx(want[k], rel=1e-6, abs=1e-3), (field, k)
            assert f.do_step(1.0, 0.05) <= WARNING
            _, after = f.get(*names)
            for k in names:
                assert after[k] == pytest.approx(next_want[k], rel=1e-6, abs=1e-3), (field, k)
    finally:
        f.close()


@pytest.mark.parametrize("version", VERSIONS)
def test_forged_steer_angles_are_derived_again_not_used(version):
    """The steer angles a state keeps with their sin and cos (TractorState.steer, for the
    steering input whose bits it also keeps) are derived again from that key by the restore:
    forged angles, sines, cosines, a forged flag or key give every output of the next steps
    bitwise those of the honest state (a forged key: the angles of that key, which the next
    step's own input replaces)."""
    f = stepped_tractor(version)
    names = ["tire.fl.steerAngle", "tire.rr.steerAngle", "tire.fr.lateralForce",
             "tire.rl.tractiveForce", "force.y", "moment.z", "speed", "yawRate"]
    try:
        data = f.state_bytes()
        assert f.do_step(1.0, 0.05) <= WARNING
        assert f.do_step(1.05, 0.05) <= WARNING
        _, want = f.get(*names)
        forgeries = [("steer.delta[0]", 0.7), ("steer.delta[3]", -1.2), ("steer_sin[1]", 0.9),
                     ("steer_cos[2]", -0.3), ("steer_valid", 5), ("steer_key", 2.5),
                     ("steer_key", float("nan"))]
        assert {name for name, _ in forgeries} <= set(STEER_FIELDS)
        for field, value in forgeries:
            assert f.load(forged(data, field, value)) == OK, (field, f.errors())
            assert f.do_step(1.0, 0.05) <= WARNING
            assert f.do_step(1.05, 0.05) <= WARNING
            st, got = f.get(*names)
            assert st == OK
            for k in names:
                assert got[k] == want[k], (field, k, got[k], want[k])
    finally:
        f.close()


# ---- outputs stored in a state ---------------------------------------------------------------

#: an output of each FMU forged to an absurd value, and the outputs read back
FORGED_OUTPUT = {"Tractor4WS": ("speed", 1e6), "RigidWheelSoil": ("thrust", 1e9),
                 "Implement": ("hitch.forceX", 1e9), "Driver": ("nominalSpeed", 1e6)}


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ALL_FMUS)
def test_outputs_stored_in_a_state_are_computed_again_after_a_restore(name, version):
    f = open_fmu(name, version)
    try:
        f.start(0.0, **fmu_inputs(name).drive)
        for k in range(3):
            assert f.do_step(k * 0.05, 0.05) <= WARNING
        outputs = [v.name for v in f.md.modelVariables
                   if v.causality == "output" and v.type in ("Real", "Float64")]
        st, want = f.get(*outputs)
        assert st <= WARNING
        data = f.state_bytes()
        extra = {"Tractor4WS": ("position.x", 1e300), "RigidWheelSoil": ("torque", -1e9),
                 "Implement": ("draft", 1e9), "Driver": ("steeringWheelAngle", 1e300)}[name]
        for var, x in (FORGED_OUTPUT[name], extra):
            assert f.load(with_value(data, f.vr[var], x)) == OK, f.errors()
            st, got = f.get(*outputs)
            assert st <= WARNING
            assert got == want, (var, {k: (got[k], want[k]) for k in outputs
                                       if got[k] != want[k]})
    finally:
        f.close()


# ---- identity: format version, identifier, GUID ----------------------------------------------

def with_version(data: bytes, version: int) -> bytes:
    buf = bytearray(data)
    struct.pack_into("<I", buf, 8, version)
    return resealed(buf)


def with_strings(data: bytes, ident: str | None = None, guid: str | None = None) -> bytes:
    """data with the identifier and/or GUID replaced by strings of any length, the total size
    and checksum made to match."""
    old_ident, old_guid, _, _, _ = header(data)
    ident = old_ident if ident is None else ident
    guid = old_guid if guid is None else guid
    rest_at = 20 + 4 + len(old_ident) + 4 + len(old_guid)
    buf = bytearray(data[:20])
    for s in (ident, guid):
        buf += struct.pack("<I", len(s)) + s.encode()
    buf += data[rest_at:]
    return resealed(buf)


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ALL_FMUS)
def test_a_state_of_another_version_identifier_or_guid_is_refused(name, version):
    f = open_fmu(name, version)
    try:
        f.start(0.0)
        assert f.do_step(0.0, 0.05) <= WARNING
        data = f.state_bytes()
        assert data[:8] == MAGIC[version]
        (ver,) = struct.unpack_from("<I", data, 8)
        ident, guid, _, _, _ = header(data)
        assert f.load(with_strings(data)) == OK   # the rebuilt buffer itself is fine
        cases = {
            "older format": (with_version(data, ver - 1), "format version"),
            "newer format": (with_version(data, ver + 1), "format version"),
            "format 0": (with_version(data, 0), "format version"),
            # another length alone: refused (the total size no longer matches either)
            "identifier + 1 char": (with_strings(data, ident=ident + "X"), "rejected"),
            "identifier prefix": (with_strings(data, ident=ident[:-1]), "rejected"),
            "empty identifier": (with_strings(data, ident=""), "rejected"),
            "GUID + 1 char": (with_strings(data, guid=guid + "0"), "rejected"),
            "GUID prefix": (with_strings(data, guid=guid[:-1]), "rejected"),
            "GUID twice": (with_strings(data, guid=guid + guid), "rejected"),
            # another length with the total size kept (the other string one char shorter
            # or longer): only the comparison in full, length included, refuses it
            "identifier prefix, GUID longer": (
                with_strings(data, ident=ident[:-1], guid=guid + "0"), "another model"),
            "identifier longer, GUID prefix": (
                with_strings(data, ident=ident + "X", guid=guid[:-1]), "another model"),
            "identifier changed": (with_strings(data, ident=ident[:-1] + "X"), "another model"),
            "GUID one char changed": (with_strings(data, guid=guid[:-2] + (
                "0" if guid[-2] != "0" else "1") + guid[-1]), "another"),
        }
        accepted = []
        for what, (buf, words) in cases.items():
            n = len(f.errors())
            st, s = f.deserialize(buf)
            text = " ".join(f.errors()[n:])
            if st != ERROR or words not in text:
                accepted.append(f"{what}: {st} {text!r}")
            if s is not None:
                f.free_state(s)
        assert not accepted, accepted
    finally:
        f.close()


# ---- the FMU's own states ----------------------------------------------------------------------

def _half_set(name, version, instance="t"):
    """An instance one step in, with soil.sinkageModel = 2 set but not its coefficients."""
    f = open_fmu(name, version, instance)
    f.start(0.0, **fmu_inputs(name).drive)
    assert f.do_step(0.0, 0.05) <= WARNING
    assert f.set(soil__sinkageModel=2) == OK
    return f


COEFFS = {k.replace(".", "__"): v for k, v in POLYNOMIAL.items() if k != "soil.sinkageModel"}


@pytest.mark.parametrize("how", ["live", "serialized", "serialized into another instance"])
@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", ["Tractor4WS", "RigidWheelSoil"])
def test_a_state_saved_between_two_sets_of_one_change_is_accepted_back(name, version, how):
    """soil.sinkageModel = 2 set in Step Mode before its coefficients: the state saved between
    the two sets is one this FMU wrote: accepted back, and, as the instance that saved it, it
    refuses to step until the coefficients come, then steps exactly as it did."""
    f = _half_set(name, version)
    g = open_fmu(name, version, "g") if how.endswith("instance") else f
    try:
        if g is not f:
            g.start(0.0, **fmu_inputs(name).drive)
        half = f.state_bytes()
        live = f.get_state()
        assert f.set(**COEFFS) == OK
        assert f.do_step(0.05, 0.05) <= WARNING
        outputs = [v.name for v in f.md.modelVariables if v.causality == "output"
                   and v.type in ("Real", "Float64")]
        _, want = f.get(*outputs)
        st = g.set_state(live) if how == "live" else g.load(half)
        assert st == OK, g.errors()[-3:]
        assert g.set(**COEFFS) == OK
        assert g.do_step(0.05, 0.05) <= WARNING, g.errors()[-3:]
        _, got = g.get(*outputs)
        assert got == want
        # and before the coefficients: no step, as in the instance that saved it
        assert g.load(half) == OK
        assert g.do_step(0.05, 0.05) == ERROR
        assert "inconsistent" in " ".join(g.errors()[-3:])
        f.free_state(live)
    finally:
        f.close()
        if g is not f:
            g.close()


# ---- time points never repeat ------------------------------------------------------------------

@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name,t0,h", [("RigidWheelSoil", 3.6e4, 1e-5),
                                       ("Tractor4WS", 1e7, 0.01),
                                       ("Implement", 3.6e4, 1e-5)])
def test_a_repeated_communication_point_is_refused_however_large_the_time(name, version, t0, h):
    f = open_fmu(name, version)
    try:
        f.start(t0, **fmu_inputs(name).drive)
        t = t0
        for _ in range(5):
            assert f.do_step(t, h) <= WARNING
            t += h
        n = len(f.errors())
        assert f.do_step(t - h, h) == ERROR   # the last step's start again
        assert "does not match" in " ".join(f.errors()[n:])
        # a master's t = k h (rounding of a few units in the last place) is the time
        assert f.do_step(t0 + 5 * h, h) <= WARNING
    finally:
        f.close()
