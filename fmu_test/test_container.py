"""The tractor with its implement as one FMU: build/TractorImplement.fmu (t4ws.container).

1. fmu_manipulation_toolbox's fmucontainer (the pinned version) builds it from
   systems/TractorImplement/container.json; fmpy's validation finds nothing; it carries the
   toolbox's container binary, which runs here, and the two FMUs unchanged.
2. Every variable container.json exposes is there with its FMU's causality, type and start.
3. Its numbers: it initializes the tractor before the implement (so without the implement's
   force) and then steps both with 0.01 s, Jacobi. The two-FMU master run in that order
   (t4ws.ssp.run(order="fmucontainer") on the SSP of the same FMUs) gives its numbers bit for
   bit; the libcosim-order master of src/t4ws/master.py differs by the initial exchange
   only: 1e-12 straight ahead, 1e-9 of each quantity's scale in the 16 s turn.
4. It runs through t4ws: with the implement raised, its steady turn is the tractor's alone;
   a soil set applies to it as to the tractor.
"""
from __future__ import annotations

import json
import math
import zipfile

import numpy as np
import pytest

from t4ws import system as system_sim
from fmu_slave import OK, WARNING, Slave
from t4ws import container, master, paths, soils, ssp
from t4ws.simulate import steady_turn

AGREE = 1e-9
#: What the toolbox's container binary (fmu_manipulation_toolbox 2.0) logs at fmi2Error status
#: while nothing fails.
SPURIOUS_ERRORS = ["Solver configure...."]


@pytest.fixture(scope="module")
def container_fmu(tmp_path_factory):
    return container.build(tmp_path_factory.mktemp("container") / "TractorImplement.fmu")


@pytest.fixture(scope="module")
def ssp_path(tmp_path_factory):
    return ssp.build(tmp_path_factory.mktemp("ssp") / "TractorImplement.ssp")


@pytest.fixture(scope="module")
def description():
    return json.loads(container.DESCRIPTION.read_text())


def _columns():
    """SSP/system_sim column -> the container's variable of the same quantity."""
    system = ssp.read_system(ssp.ensure_built())
    out = {}
    for c, comp in system.components.items():
        for name in comp.outputs:
            if c == "tractor" or name in ("hitch.forceX", "hitch.forceY", "draft", "power"):
                out[f"{c}.{name}"] = name
    return out


def run_container(fmu, case: system_sim.SystemCase, start=None):
    """The container driven like the Jacobi master (t4ws.master) drives the two FMUs (its time
    points)."""
    cols = _columns()
    s = Slave(fmu, logging_on=False)
    try:
        values = {"steeringWheelAngle": math.radians(case.steering_wheel_deg),
                  "nominalSpeed": case.nominal_speed, **case.implement, **(start or {})}
        assert s.set(**{k.replace(".", "__"): v for k, v in values.items()}) == OK
        assert s.setup() == OK and s.enter_init() == OK and s.exit_init() == OK, s.messages
        names = list(cols.values())
        rows = [s.get(*names)[1]]
        for k in range(case.steps):
            t, t_next = master.time_point(k, case.step), master.time_point(k + 1, case.step)
            assert s.do_step(t, t_next - t) == OK, s.messages[-3:]
            rows.append(s.get(*names)[1])
        assert s.terminate() == OK
        messages = list(s.messages)
    finally:
        s.free()
    return {key: np.array([r[name] for r in rows]) for key, name in cols.items()}, messages


def test_container_builds_validates_and_carries_the_toolbox_binary(container_fmu):
    from importlib.resources import files

    from fmpy.validation import validate_fmu

    assert container.toolbox_version() == "2.0"
    assert validate_fmu(str(container_fmu)) == []
    with zipfile.ZipFile(container_fmu) as z:
        names = set(z.namelist())
        binary = z.read("binaries/linux64/TractorImplement.so")
        embedded = {n: z.read(n) for n in names if n.startswith("resources/0") and n.endswith(".so")}
    toolbox = files("fmu_manipulation_toolbox") / "resources" / "linux64" / "container.so"
    assert binary == toolbox.read_bytes()
    for name in container.FMUS:
        with zipfile.ZipFile(paths.ensure_built(name)) as z:
            so = z.read(f"binaries/linux64/{name}.so")
        assert so in embedded.values(), f"{name}'s binary is not in the container unchanged"
    assert "resources/container.txt" in names
    # and the toolbox's own checker (fmutool -check) finds it compliant
    import subprocess
    import sys
    from pathlib import Path
    fmutool = Path(sys.executable).with_name("fmutool")
    done = subprocess.run([str(fmutool), "-input", str(container_fmu), "-check"],
                          capture_output=True, text=True, timeout=120)
    out = done.stdout + done.stderr
    assert done.returncode == 0 and "compliant with FMI-2.0" in out and "No semantic error" in out, out


def test_container_exposes_the_described_variables(container_fmu, description):
    from fmpy import read_model_description

    md = {v.name: v for v in read_model_description(str(container_fmu)).modelVariables}
    fmus = {f"{n}.fmu": {v.name: v for v in read_model_description(str(paths.ensure_built(n))).modelVariables}
            for n in container.FMUS}
    exposed = [(name, fmu, port) for name, fmu, port in description["input"]] + \
              [(name, fmu, port) for fmu, port, name in description["output"]]
    for name, fmu, port in exposed:
        inner = fmus[fmu][port]
        assert name in md, f"{name} is not in the container"
        v = md[name]
        assert (v.causality, v.type) == (inner.causality, inner.type), name
        if inner.causality in ("input", "parameter"):
            assert v.start == inner.start, (name, v.start, inner.start)
    assert {"steeringWheelAngle", "nominalSpeed", "steeringMode", "draft.engaged", "soil.kc",
            "speed", "yawRate", "draft", "hitch.forceX"} <= set(md)
    links = {tuple(x) for x in description["link"]}
    assert links == {(f"{ {'tractor': 'Tractor4WS', 'implement': 'Implement'}[s]}.fmu", n,
                      f"{ {'tractor': 'Tractor4WS', 'implement': 'Implement'}[e]}.fmu", k)
                     for s, n, e, k in system_sim.CONNECTIONS}


@pytest.mark.parametrize("case_name", list(system_sim.CASES))
def test_container_equals_the_two_fmu_master_in_its_order(case_name, container_fmu, ssp_path):
    case = system_sim.CASES[case_name]
    r, messages = run_container(container_fmu, case)
    start = {"tractor.steeringWheelAngle": math.radians(case.steering_wheel_deg),
             "tractor.nominalSpeed": case.nominal_speed,
             **{f"implement.{k}": v for k, v in case.implement.items()}}
    e = ssp.run(ssp_path, stop_time=case.duration, start=start, order="fmucontainer")
    m = system_sim.run_fmpy(case)
    # the state at t = 0 is the same; the container's t = 0 row already has the implement's
    # force in the tractor's force sums and tire forces, the equivalent master's does not
    state = [k for k in r if k.split(".", 1)[1] in ("speed", "sideSlipAngle", "yawRate", "position.x",
                                                     "position.y", "heading", "hitch.velocityX",
                                                     "hitch.velocityY")]
    d_equiv = max(max(float(np.max(np.abs(r[k][1:] - e[k][1:]))) for k in r),
                  max(abs(r[k][0] - e[k][0]) for k in state))
    d_master = max((float(np.max(np.abs(r[k] - m[k]))), k) for k in r if k in m)
    rel_master = max((float(np.max(np.abs(r[k] - m[k])) / max(1e-300, np.max(np.abs(m[k])))), k)
                     for k in r if k in m)
    print(f"{case_name}: max |container - master in container order| = {d_equiv:.3e}; "
          f"max |container - system_sim master| = {d_master[0]:.3e} ({d_master[1]}), "
          f"relative to the quantity's largest value {rel_master[0]:.2e} ({rel_master[1]})")
    assert d_equiv <= AGREE
    assert rel_master[0] <= 1e-8            # the initial exchange only
    errors = [m for status, _, m in messages if status > WARNING]
    assert errors == SPURIOUS_ERRORS


def test_a_soil_set_applies_to_the_container(container_fmu, ssp_path):
    case = system_sim.SystemCase("lean", duration=3.0)
    soil = soils.load("lean_clay_22")
    r, _ = run_container(container_fmu, case, start=soil)
    e = ssp.run(ssp_path, stop_time=3.0, start={f"tractor.{k}": v for k, v in soil.items()},
                order="fmucontainer")
    default, _ = run_container(container_fmu, case)
    assert max(float(np.max(np.abs(r[k][1:] - e[k][1:]))) for k in r) <= AGREE
    assert abs(r["tractor.speed"][-1] - default["tractor.speed"][-1]) > 1e-3


def test_container_runs_through_t4ws_and_raised_it_is_the_tractor(container_fmu):
    raised = steady_turn(-250.0, 1.0, "twoWheel", duration=8.0, fmu_path=container_fmu,
                         parameters={"draft.engaged": False})
    alone = steady_turn(-250.0, 1.0, "twoWheel", duration=8.0)
    pulling = steady_turn(-250.0, 1.0, "fourWheel", duration=8.0, fmu_path=container_fmu)
    # the container tool logs "Solver configure...." with status fmi2Error at instantiation
    # although every call returns fmi2OK (docs/systems.md): t4ws does not count that one
    # (t4ws.container.SPURIOUS_ERRORS), so the container's runs are "ok" as the tractor's
    assert alone["reached"], alone["reason"]
    for run in (raised, pulling):
        assert run["reached"] and run["reason"] == "ok", run["reason"]
    for key in ("V", "beta", "omega", "radius", "tire.rl.slip", "tire.fl.normalLoad"):
        assert raised[key] == pytest.approx(alone[key], rel=1e-12, abs=1e-15), key
    assert pulling["V"] < alone["V"]          # the implement's draft slows the tractor
