"""Wheel forces against slip for the default wheel and soil, from the RigidWheelSoil FMU.

Prints a table, writes <out>/wheel_forces.csv and <out>/wheel_forces.png (matplotlib, Agg),
both or, after an error, neither. fmpy is the master: one FMU instance, inputs set and outputs
read in step mode. Signs are the FMU's: the rolling resistance R is a force on the wheel
against its travel, so it is <= 0, and the tractive force is F = H + R.

    t4ws-wheel [--out out] [--load 5000] [--alpha-deg 0 5 10] [--set soil.cohesion=3kPa]
"""
from __future__ import annotations

import csv
import math
import sys
from pathlib import Path

import numpy as np

from .. import paths
from . import common

OUTPUTS = ["sinkage", "entryAngle", "exitAngle", "transitionAngle", "thrust",
           "rollingResistance", "tractiveForce", "lateralForce", "torque"]


def wheel_forces(slips, alphas_rad, load=5000.0, fmu=None, parameters=None):
    """Rows (slip, alpha, outputs...) for every slip and side slip angle, one FMU instance;
    ``parameters``: start values of RigidWheelSoil (SI)."""
    from fmpy.fmi2 import FMU2Slave

    from ..simulate import keep_fmpy_logger_valid, load_fmu
    loaded = load_fmu(fmu or paths.ensure_built("RigidWheelSoil"))
    keep_fmpy_logger_valid()          # the FMU's messages through t4ws's logger (DEFAULT_LOG)
    md = loaded.model_description
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=loaded.unzipdir,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="demo")
    slave.instantiate()
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        _set(slave, loaded, {"normalLoad": load, **(parameters or {})})
        slave.exitInitializationMode()
        rows = []
        for alpha in alphas_rad:
            for i in slips:
                slave.setReal([vr["slip"], vr["sideSlipAngle"]], [float(i), float(alpha)])
                values = slave.getReal([vr[n] for n in OUTPUTS])
                rows.append({"normalLoad_N": load, "slip": float(i),
                             "sideSlipAngle_deg": math.degrees(alpha), **dict(zip(OUTPUTS, values))})
        slave.terminate()
    finally:
        slave.freeInstance()
    return rows


def _set(slave, loaded, values) -> None:
    for name, value in values.items():
        var = loaded.variables[name]
        if var.type == "Boolean":
            slave.setBoolean([var.valueReference], [bool(value)])
        elif var.type in ("Integer", "Enumeration"):
            slave.setInteger([var.valueReference], [loaded.enum_value(name, value)])
        else:
            slave.setReal([var.valueReference], [float(value)])


def _arguments(argv):
    ap = common.parser("t4ws-wheel", __doc__)
    ap.add_argument("--out", default="out", help="output directory")
    ap.add_argument("--load", type=common.number_type("N", positive=True), default=5000.0,
                    help="normal load W, N (> 0)")
    ap.add_argument("--alpha-deg", type=common.angle_deg, nargs="+", default=[0.0, 5.0, 10.0],
                    help="side slip angles, deg")
    common.add_set_option(ap, "a RigidWheelSoil parameter, e.g. soil.cohesion=3kPa, wheel.radius=0.6")
    return ap.parse_args(argv)


def _parameters(items) -> dict:
    from ..simulate import check_parameters, load_fmu
    loaded = load_fmu(paths.ensure_built("RigidWheelSoil"))
    values = common.single(common.resolve_parameters(common.parse_set(items), loaded.variables))
    problems = check_parameters(loaded, values)
    if problems:
        raise common.UserError("\n  ".join(["nothing was run:", *problems]))
    return values


def write_csv(path: Path, rows) -> None:
    from ..units import CSV_FORMAT, units_of, with_unit
    units = {"normalLoad_N": "N", "slip": "1", "sideSlipAngle_deg": "deg",
             **units_of(OUTPUTS, paths.ensure_built("RigidWheelSoil"))}
    with open(path, "w", newline="") as f:
        w = csv.writer(f, **CSV_FORMAT)
        w.writerow([with_unit(k.removesuffix("_N").removesuffix("_deg"), units[k]) for k in rows[0]])
        w.writerows([[repr(float(v)) for v in r.values()] for r in rows])


def plot(path: Path, rows, load: float, alphas) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    first = [r for r in rows if r["sideSlipAngle_deg"] == alphas[0]]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.6))
    for key, label in [("thrust", "thrust H"),
                       ("rollingResistance", "rolling resistance R (≤ 0: against the travel)"),
                       ("tractiveForce", "tractive force F = H + R")]:
        ax1.plot([r["slip"] for r in first], [r[key] for r in first], label=label)
    ax1.axhline(0.0, color="0.6", lw=0.8)
    r_mid = first[len(first) // 2]
    ax1.text(0.03, 0.96, f"R ≈ {r_mid['rollingResistance']:.0f} N is negative: the soil's\n"
             "resistance to the rut pushes the wheel\nback, against its travel (F = H + R)",
             transform=ax1.transAxes, va="top", fontsize=8, color="tab:orange")
    ax1.set(xlabel="slip i [-]", ylabel="force on the wheel, forward positive [N]",
            title=f"W = {load:g} N, alpha = {alphas[0]:g} deg")
    ax1.legend(fontsize=8)
    for a in alphas:
        sel = [r for r in rows if r["sideSlipAngle_deg"] == a]
        ax2.plot([r["slip"] for r in sel], [r["lateralForce"] for r in sel], label=f"alpha = {a:g} deg")
    ax2.set(xlabel="slip i [-]", ylabel="lateral force S [N]", title="lateral force")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")
    plt.close(fig)


def print_table(rows, load: float, alpha: float) -> None:
    first = [r for r in rows if r["sideSlipAngle_deg"] == alpha]
    print(f"RigidWheelSoil, default wheel (r 0.55 m, b 0.28 m) and soil, W = {load:g} N, "
          f"alpha = {alpha:g} deg (R <= 0: against the travel; F = H + R)")
    print(f"{'slip':>7} {'H [N]':>9} {'R [N]':>9} {'F [N]':>9} {'S [N]':>9} {'T [N m]':>9}")
    for r in first[::3]:
        print(f"{r['slip']:7.3f} {r['thrust']:9.1f} {r['rollingResistance']:9.1f} "
              f"{r['tractiveForce']:9.1f} {r['lateralForce']:9.1f} {r['torque']:9.1f}")


@common.command("t4ws-wheel")
def main(argv=None):
    args = _arguments(argv)
    parameters = _parameters(args.set)
    slips = np.round(np.concatenate([np.linspace(-0.5, 0.0, 11), np.linspace(0.02, 0.9, 45)]), 4)
    from ..simulate import DEFAULT_LOG
    DEFAULT_LOG.clear()
    try:
        rows = wheel_forces(slips, [math.radians(a) for a in args.alpha_deg], args.load,
                            parameters=parameters)
    except Exception as exc:  # noqa: BLE001 - the FMU's refusal, with its reason
        raise common.fmu_refusal(exc, DEFAULT_LOG) from None
    print_table(rows, args.load, args.alpha_deg[0])
    common.write_csv_and_png(Path(args.out) / "wheel_forces.csv",
                             Path(args.out) / "wheel_forces.png",
                             lambda p: write_csv(p, rows),
                             lambda p: plot(p, rows, args.load, args.alpha_deg))
    return 0


if __name__ == "__main__":
    sys.exit(main())
