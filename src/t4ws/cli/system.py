"""t4ws-system: Tractor4WS pulling the Implement (ASABE D497 draft), by the fmpy master and
by libcosim, which agree to the last bit (t4ws.system, docs/systems.md).

    t4ws-system                              # all cases, both masters -> out/system/
    t4ws-system --cases straight turn --duration 8 --out out/system
    t4ws-system --masters fmpy --set tractor.vehicle.mass=2500kg --set implement.draft.depth=8cm

Writes, per case and master, <case>_<master>.csv (one column per <slave>.<variable>, each
header with its unit) and one PNG of path, drawbar pull, speed and slips; all of them or,
after an error, none. A user error (a time that is not > 0 or not finite, a duration that is
no whole number of steps, a --set the FMUs refuse) is one line and exit status 2; exit status
1: the two masters differ by more than --tolerance.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Sequence

from .. import system
from . import common


def start_values(items: Sequence[str]) -> dict[str, dict]:
    """--set SLAVE.NAME=VALUE items -> {slave: {name: value}}, each checked against that
    slave's FMU (the grammar of t4ws.cli.common)."""
    from ..simulate import check_parameters, load_fmu
    raw = common.parse_set(items)
    out: dict[str, dict] = {s: {} for s in system.SLAVES}
    by_slave: dict[str, dict] = {s: {} for s in system.SLAVES}
    for name, values in raw.items():
        slave, _, var = name.partition(".")
        if slave not in system.SLAVES or not var:
            raise common.UserError(f"nothing was run: --set {name}: name a variable as "
                                   f"<slave>.<variable> with a slave of {', '.join(system.SLAVES)} "
                                   "(tractor.vehicle.mass=2100, implement.draft.depth=0.1)")
        by_slave[slave][var] = values
    problems = []
    for slave, raw_values in by_slave.items():
        if not raw_values:
            continue
        loaded = load_fmu(system.fmu_paths()[slave])
        out[slave] = common.single(common.resolve_parameters(raw_values, loaded.variables))
        found = check_parameters(loaded, out[slave])
        problems += [f"{slave}: {p}" for p in found]
        if not found:       # named choices as the FMU's integers
            out[slave] = {k: loaded.enum_value(k, v) if k in loaded.choices else v
                          for k, v in out[slave].items()}
    if problems:
        raise common.UserError("\n  ".join(["nothing was run:", *problems]))
    return out


def _arguments(argv):
    ap = common.parser("t4ws-system", __doc__)
    ap.add_argument("--cases", nargs="+", choices=list(system.CASES), default=list(system.CASES),
                    help="cases to run")
    ap.add_argument("--masters", nargs="+", choices=["fmpy", "libcosim"], default=["fmpy", "libcosim"],
                    help="co-simulation masters")
    ap.add_argument("--duration", type=common.number_type("s", positive=True), default=None,
                    help="simulated time per case, s (> 0; default: each case's own)")
    ap.add_argument("--step", type=common.number_type("s", positive=True), default=None,
                    help="communication step, s (> 0; default: 0.01)")
    ap.add_argument("--out", type=Path, default=system.OUT_DIR, help="output directory")
    ap.add_argument("--no-plot", action="store_true", help="no PNG")
    ap.add_argument("--tolerance", type=common.number_type(minimum=0.0), default=1e-9,
                    help="largest |fmpy - libcosim| accepted (exit status 1 beyond it)")
    common.add_set_option(ap, "a start value of one slave, <slave>.<variable>=VALUE "
                              "(tractor.vehicle.mass=2100, implement.draft.engaged=false)")
    return ap.parse_args(argv)


def _run(args, start):
    from ..simulate import DEFAULT_LOG
    DEFAULT_LOG.clear()
    try:
        return system.run_cases(args.cases, args.masters, args.out, args.duration, args.step,
                                not args.no_plot, start=start)
    except (ValueError, OSError) as exc:
        raise common.UserError(f"nothing was written: {exc}") from None
    except Exception as exc:  # noqa: BLE001 - an FMU's refusal, with its reason
        raise common.UserError(f"nothing was written: {common.fmu_refusal(exc, DEFAULT_LOG)}") from None


@common.command("t4ws-system")
def main(argv: Sequence[str] | None = None) -> int:
    args = _arguments(argv)
    run = _run(args, start_values(args.set))
    status = 0
    for name, by_master in run["results"].items():
        for m, r in by_master.items():
            print(f"{name:16s} {m:9s} t = {r['time'][-1]:.2f} s: {system.summary(r)}")
        if name in run["diffs"]:
            worst = max(run["diffs"][name].items(), key=lambda kv: kv[1])
            verdict = "ok" if worst[1] <= args.tolerance else "MISMATCH"
            print(f"{name:16s} max |fmpy - libcosim| = {worst[1]:.3e} ({worst[0]}): {verdict}")
            status |= worst[1] > args.tolerance
    for f in run["files"]:
        print(f"wrote {f}")
    return int(status)


if __name__ == "__main__":
    sys.exit(main())
