"""System co-simulation: Tractor4WS pulls an Implement (ASABE D497 draft), with two masters.

    from t4ws.system import CASES, run_fmpy, run_libcosim
    r = run_fmpy(CASES["turn"])              # columns "tractor.speed", "implement.draft", ...

The command line is t4ws-system (t4ws.cli.system):

    t4ws-system                              # all cases, both masters -> out/system/
    t4ws-system --cases straight turn --duration 8 --out out/system

Connections (vehicle axes, SI):
    tractor.hitch.velocityX/Y  ->  implement.hitch.velocityX/Y
    implement.hitch.forceX/Y   ->  tractor.hitch.forceX/Y      (a drawbar pull is negative)

Masters
- ``run_fmpy``: written here on fmpy.fmi2.FMU2Slave, one instance per FMU.
- ``run_libcosim``: the Open Simulation Platform (libcosimpy) on
  systems/TractorImplement/OspSystemStructure.xml, the same connections and step.

Coupling algorithm, both masters: fixed communication step h (0.01 s by default, the
tractor's solver.stepSize), **Jacobi**. This is libcosim's fixed-step algorithm, and the fmpy
master (t4ws.master.run_jacobi, which t4ws.ssp runs too; its docstring lists the steps) copies
its data flow exactly so the two agree to rounding (in practice bit for bit).

Outputs are read right after each doStep, before the new inputs arrive, so a direct
feed-through FMU (the implement: force = f(velocity)) delays the signal by one more step:
the tractor integrates [t_k, t_k+1] with the force of the hitch velocity at t_k-1. At h =
0.01 s against the tractor's speed time constant (~ m / (d draft/d v) > 1 s) this is
immaterial; see docs/coupling.md.

Output: per case and master a CSV (``<case>_<master>.csv``, one column per
``<fmu>.<variable>``) and one PNG with the path, the drawbar pull, speed and slips.
"""
from __future__ import annotations

import csv
import dataclasses
import functools
import math
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from . import master, paths
from .simulate import load_fmu  # noqa: F401 - t4ws.system.load_fmu, used by the tests

REPO_ROOT = paths.REPO_ROOT
OSP_CONFIG = paths.SYSTEMS_DIR / "TractorImplement" / "OspSystemStructure.xml"
OUT_DIR = REPO_ROOT / "out" / "system" if paths.IN_CHECKOUT else Path("out") / "system"

#: Slave names (as in the OSP file) and the FMU each runs.
SLAVES = ("tractor", "implement")
FMU_NAMES = {"tractor": "Tractor4WS", "implement": "Implement"}

#: (source slave, output, target slave, input)
CONNECTIONS = (
    ("tractor", "hitch.velocityX", "implement", "hitch.velocityX"),
    ("tractor", "hitch.velocityY", "implement", "hitch.velocityY"),
    ("implement", "hitch.forceX", "tractor", "hitch.forceX"),
    ("implement", "hitch.forceY", "tractor", "hitch.forceY"),
)

WHEELS = ("fl", "fr", "rl", "rr")

#: Recorded variables (Real) per slave. The tractor's hitch.forceX/Y are the inputs as it saw them.
RECORD = {
    "tractor": ["speed", "sideSlipAngle", "yawRate", "position.x", "position.y", "heading",
                "hitch.velocityX", "hitch.velocityY", "hitch.forceX", "hitch.forceY",
                "force.x", "force.y", "derivative.speed"]
               + [f"tire.{w}.{q}" for w in WHEELS for q in ("slip", "normalLoad", "tractiveForce")],
    "implement": ["hitch.forceX", "hitch.forceY", "draft", "power"],
}


@dataclass
class SystemCase:
    """One system run: tractor inputs, implement parameters, time grid."""
    name: str
    steering_wheel_deg: float = 0.0
    nominal_speed: float = 1.0
    duration: float = 8.0
    step: float = 0.01
    tractor: Mapping[str, Any] = field(default_factory=dict)     # extra tractor start values (SI)
    implement: Mapping[str, Any] = field(default_factory=dict)   # implement parameters

    @property
    def steps(self) -> int:
        for name, x in (("duration", self.duration), ("step", self.step)):
            if not (math.isfinite(x) and x > 0):
                raise ValueError(f"{self.name}: {name} = {x:g} s is not allowed: give a finite time > 0 s")
        n = round(self.duration / self.step)
        if n < 1 or not math.isclose(n * self.step, self.duration, rel_tol=1e-9):
            raise ValueError(f"{self.name}: duration {self.duration:g} s is not a whole number "
                             f"of steps of {self.step:g} s")
        return n

    def start_values(self) -> dict[str, dict[str, Any]]:
        """slave -> {variable: value} set before initialization."""
        tractor = {"steeringWheelAngle": math.radians(self.steering_wheel_deg),
                   "nominalSpeed": float(self.nominal_speed)}
        tractor.update(self.tractor)
        return {"tractor": tractor, "implement": dict(self.implement)}


#: The cases the script runs by default.
CASES = {
    "straight": SystemCase("straight", steering_wheel_deg=0.0),
    "straight_raised": SystemCase("straight_raised", steering_wheel_deg=0.0,
                                  implement={"draft.engaged": False}),
    "turn": SystemCase("turn", steering_wheel_deg=-250.0, duration=16.0),
}


def fmu_paths() -> dict[str, Path]:
    """slave -> FMU path in build/ (``make`` runs first if one is missing)."""
    return {slave: Path(paths.ensure_built(FMU_NAMES[slave])) for slave in SLAVES}


# --------------------------------------------------------------------------- fmpy master

def run_fmpy(case: SystemCase, fmus: Mapping[str, Path] | None = None) -> dict[str, np.ndarray]:
    """Run ``case`` with the fmpy Jacobi master (module docstring, t4ws.master); columns
    '<slave>.<var>'."""
    fmus = fmus or fmu_paths()
    slaves: dict[str, master.Slave] = {}
    reads = {s: sorted(set(RECORD[s]) | {c[1] for c in CONNECTIONS if c[0] == s}) for s in SLAVES}
    try:
        for s in SLAVES:
            slaves[s] = master.Slave(s, Path(fmus[s]), reads[s])
        for s, values in case.start_values().items():
            slaves[s].set(values)
        rows = master.run_jacobi(slaves, CONNECTIONS, 0.0, case.steps, case.step, _row)
    finally:
        master.free(slaves)
    return master.columns(rows)


def _row(t: float, slaves: Mapping[str, master.Slave]) -> dict[str, float]:
    row = {"time": t}
    for s in SLAVES:
        for name in RECORD[s]:
            row[f"{s}.{name}"] = slaves[s].out[name]
    return row


# --------------------------------------------------------------------------- libcosim master

def osp_config_for(case: SystemCase, fmus: Mapping[str, Path] | None, workdir: str) -> Path:
    """The OSP file to run: the repository's own when its FMU paths and step fit ``case``,
    else a copy in ``workdir`` with this case's step and absolute FMU paths."""
    ns = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
    tree = ET.parse(OSP_CONFIG)
    root = tree.getroot()
    q = lambda tag: f"{{{ns}}}{tag}"  # noqa: E731
    base = root.find(q("BaseStepSize"))
    same_step = base is not None and math.isclose(float(base.text), case.step, rel_tol=1e-12)
    sims = {s.get("name"): s for s in root.iter(q("Simulator"))}
    same_fmus = fmus is None or all(
        (OSP_CONFIG.parent / sims[s].get("source")).resolve() == Path(fmus[s]).resolve()
        for s in SLAVES)
    if same_step and same_fmus:
        return OSP_CONFIG
    ET.register_namespace("", ns)
    base.text = repr(case.step)
    for s in SLAVES:
        sims[s].set("stepSize", repr(case.step))
        src = Path(fmus[s]) if fmus is not None else OSP_CONFIG.parent / sims[s].get("source")
        sims[s].set("source", str(src.resolve()))
    path = Path(workdir) / "OspSystemStructure.xml"
    tree.write(path, encoding="utf-8", xml_declaration=True)
    return path


def run_libcosim(case: SystemCase, fmus: Mapping[str, Path] | None = None,
                 log_level: str = "ERROR") -> dict[str, np.ndarray]:
    """Run ``case`` with libcosim's fixed-step master from the OSP system structure file."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel[log_level])
    if fmus is None:
        fmu_paths()   # build if missing; the OSP file points at build/
    workdir = tempfile.mkdtemp(prefix="system_sim_osp_")
    try:
        execution = CosimExecution.from_osp_config_file(str(osp_config_for(case, fmus, workdir)))
        result = master.run_libcosim(execution, case.start_values(), lambda variables: RECORD,
                                     case.steps)
        del execution
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    return result


# --------------------------------------------------------------------------- comparison, output

def compare(fmpy_result: Mapping[str, np.ndarray], cosim_result: Mapping[str, np.ndarray]
            ) -> dict[str, float]:
    """Largest |fmpy - libcosim| per column over the common time points (libcosim records
    from the first step on, fmpy from t = 0)."""
    t_f, t_c = fmpy_result["time"], cosim_result["time"]
    offset = int(np.argmin(np.abs(t_f - t_c[0])))
    n = min(len(t_f) - offset, len(t_c))
    if not np.allclose(t_f[offset:offset + n], t_c[:n], rtol=0, atol=1e-9):
        raise ValueError("the two results are not on the same time grid")
    return {k: float(np.max(np.abs(fmpy_result[k][offset:offset + n] - cosim_result[k][:n])))
            for k in fmpy_result if k != "time"}


def column_units(keys: Sequence[str], fmus: Mapping[str, Path] | None = None) -> dict[str, str]:
    """``<slave>.<variable>`` -> the unit from that FMU's XML ("time": s)."""
    from .units import units_of
    fmus = fmus or fmu_paths()
    units = {"time": "s"}
    for slave, path in fmus.items():
        mine = [k for k in keys if k.startswith(slave + ".")]
        units.update(units_of(mine, path, prefix=slave + "."))
    return units


def write_csv(result: Mapping[str, np.ndarray], path: Path,
              fmus: Mapping[str, Path] | None = None) -> Path:
    """One column per ``<slave>.<variable>``, each header with its unit: "tractor.speed [m/s]";
    the CSV conventions of every file the command lines write (README, "Outputs")."""
    from .units import CSV_FORMAT, with_unit
    path.parent.mkdir(parents=True, exist_ok=True)
    keys = list(result)
    units = column_units(keys, fmus)
    with open(path, "w", newline="") as f:
        w = csv.writer(f, **CSV_FORMAT)
        w.writerow([with_unit(k, units.get(k, "1")) for k in keys])
        for i in range(len(result["time"])):
            w.writerow([repr(float(result[k][i])) for k in keys])
    return path


#: Line styles of the cases in order: a wide solid line first, then narrower dashed and
#: dotted ones drawn over it, so that cases on the same path (straight, straight_raised)
#: both stay visible.
CASE_LINES = ((3.2, "-"), (1.6, (0, (5, 3))), (1.2, (0, (1, 2))))


def _case_style(index: int, master: str, colour: str, n: int) -> dict:
    if master != "fmpy":
        return dict(color=colour, lw=0, marker="o^s"[index % 3], ms=3, zorder=4 + index,
                    markevery=(index * max(1, n // 75), max(1, n // 25)))
    lw, ls = CASE_LINES[index % len(CASE_LINES)]
    return dict(color=colour, lw=lw, ls=ls, zorder=2 + index)


def plot(results: Mapping[str, Mapping[str, Mapping[str, np.ndarray]]], path: Path) -> Path:
    """results[case][master] -> one figure: path, drawbar pull, speed, slips."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 2, figsize=(12, 9))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for c, (case, by_master) in enumerate(results.items()):
        col = colours[c % len(colours)]
        for master, r in by_master.items():
            style = _case_style(c, master, col, len(r["time"]))
            label = f"{case} ({master})"
            t = r["time"]
            ax[0, 0].plot(r["tractor.position.x"], r["tractor.position.y"], label=label, **style)
            ax[0, 1].plot(t, -r["tractor.hitch.forceX"], label=label, **style)
            ax[1, 0].plot(t, r["tractor.speed"], label=label, **style)
            if master == "fmpy":
                ax[1, 1].plot(t, r["tractor.tire.rl.slip"], color=col, lw=1.8, label=f"{case} rear left")
                ax[1, 1].plot(t, r["tractor.tire.fl.slip"], color=col, lw=1.0, ls="--",
                              label=f"{case} front left")
    ax[0, 0].set(title="Path of the CG (cases on the same path: wide, dashed, dotted)",
                 xlabel="X [m]", ylabel="Y [m]")
    ax[0, 0].set_aspect("equal", adjustable="datalim")
    ax[0, 1].set(title="Drawbar pull (-hitch.forceX on the tractor)", xlabel="time [s]", ylabel="[N]")
    ax[1, 0].set(title="Speed V", xlabel="time [s]", ylabel="[m/s]")
    ax[1, 1].set(title="Tire slip", xlabel="time [s]", ylabel="i [1]")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle("Tractor4WS + Implement (ASABE D497): fmpy master (lines) vs libcosim (markers)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, format="png")
    plt.close(fig)
    return path


def run_cases(case_names: Sequence[str] = tuple(CASES), masters: Sequence[str] = ("fmpy", "libcosim"),
              out_dir: Path = OUT_DIR, duration: float | None = None, step: float | None = None,
              make_plot: bool = True, fmus: Mapping[str, Path] | None = None,
              start: Mapping[str, Mapping[str, Any]] | None = None) -> dict[str, Any]:
    """Run the cases with the masters, then write the CSVs (and the PNG), all or none: they
    are written to temporary files and put in place only when every one was written. Returns
    results, max differences per case and the written files. ``start``: slave -> extra start
    values over every case's own ({"tractor": {"vehicle.mass": 2100.0}})."""
    runners = {"fmpy": run_fmpy, "libcosim": run_libcosim}
    results: dict[str, dict[str, dict[str, np.ndarray]]] = {}
    diffs: dict[str, dict[str, float]] = {}
    for name in case_names:
        case = _case(name, duration, step, start or {})
        case.steps                                    # a bad time grid: before anything runs
        results[name] = {m: runners[m](case, fmus) for m in masters}
        if "fmpy" in results[name] and "libcosim" in results[name]:
            diffs[name] = compare(results[name]["fmpy"], results[name]["libcosim"])
    writers = [(Path(out_dir) / f"{name}_{m}.csv", functools.partial(write_csv, r, fmus=fmus))
               for name, by_master in results.items() for m, r in by_master.items()]
    if make_plot:
        writers.append((Path(out_dir) / "system_sim.png", functools.partial(plot, results)))
    return {"results": results, "diffs": diffs, "files": _write_all(writers)}


def _case(name: str, duration, step, start: Mapping[str, Mapping[str, Any]]) -> SystemCase:
    case = CASES[name]
    changes = {k: v for k, v in (("duration", duration), ("step", step)) if v is not None}
    for slave in SLAVES:
        if start.get(slave):
            changes[slave] = {**getattr(case, slave), **start[slave]}
    return dataclasses.replace(case, **changes)


def _write_all(writers) -> list[Path]:
    """Each (path, write(path)) to a temporary file beside path; all moved in place at the end,
    none after an error."""
    temps = [(p, p.with_name(f".{p.stem}.{os.getpid()}.tmp{p.suffix}")) for p, _ in writers]
    try:
        for (path, write), (_, tmp) in zip(writers, temps):
            write(path=tmp)
        blocked = [p for p, _ in temps if p.is_dir()]
        if blocked:
            raise IsADirectoryError(f"cannot write {blocked[0]}: it is a directory")
        for path, tmp in temps:
            os.replace(tmp, path)
    finally:
        for _, tmp in temps:
            if tmp.exists():
                tmp.unlink()
    return [p for p, _ in temps]


def summary(result: Mapping[str, np.ndarray]) -> str:
    last = {k: v[-1] for k, v in result.items()}
    return (f"V {last['tractor.speed']:.4f} m/s, draft {last['implement.draft']:.1f} N, "
            f"slip rl {last['tractor.tire.rl.slip']:.4f} fl {last['tractor.tire.fl.slip']:.4f}, "
            f"yaw rate {math.degrees(last['tractor.yawRate']):.2f} deg/s, "
            f"dV/dt {last['tractor.derivative.speed']:.2e} m/s2")
