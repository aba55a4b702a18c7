#!/usr/bin/env python3
"""Run a sweep of steady turns of the Tractor4WS FMU; write one row per case.

Cases come from a YAML grid or list, a CSV (one case a row), and/or --set axes:

    t4ws-sweep cases.yaml --out out/sweep/result.csv --workers 4
    t4ws-sweep --set steering_wheel_deg=-150,-250,-350 --set mode=twoWheel,fourWheel \\
        --set speed=1.0 --set duration=8 --out out/sweep/small.csv
    t4ws-sweep cases.csv --scheduler tcp://10.0.0.5:8786

YAML example (a cartesian product of the grid's lists, plus fixed values):

    fixed: {speed: 1.5, duration: 8.0}
    grid:
      steering_wheel_deg: {start: -150, stop: -450, step: -100}
      mode: [twoWheel, fourWheel]
      vehicle.cgRatio: [0.3, 0.45, 0.6]

Case keys: steering_wheel_deg (deg), speed (m/s, nominal), mode (fourWheel/twoWheel, 4WS/2WS,
2/1), duration (s, > 0), output_interval (s, > 0), window (s, > 0), tol, soil (a soil set of systems/soils, e.g.
--set soil=dry_sand,snow_us; t4ws.soils) and any FMU parameter name in SI.
The table (CSV always, Parquet beside it if pyarrow is installed) holds the inputs,
V, beta_deg, omega_deg_s, radius, per-tire values, flags, reached and reason.
--set values follow the one grammar of every command line (t4ws.cli.common): a number may
carry a unit suffix that fits its key or variable (steering_wheel_deg=-4.36rad,
soil.cohesion=3kPa). Every case is checked before the first runs; a mistake (an unknown key,
a value out of range, NaN, a malformed file, no case at all) is one line per problem on stderr
and exit status 2, with nothing written.
"""
from __future__ import annotations

import os
import sys
import time

from ..sweep import CaseError, RUN_KEY_UNITS, grid_cases, load_cases, run_sweep, write_table
from . import common


def parse_set(items: list[str], fmu_path=None) -> dict:
    """--set axes (t4ws.cli.common's grammar, lists allowed): {key: [value, ...]}, each value
    in the unit of its case key or FMU variable (a suffix converted)."""
    from ..simulate import load_fmu
    raw = common.parse_set(items, lists=True)
    return common.resolve_parameters(raw, load_fmu(fmu_path).variables, RUN_KEY_UNITS)


def _arguments(argv):
    parser = common.parser("t4ws-sweep", __doc__)
    parser.add_argument("cases", nargs="?", help="YAML or CSV file of cases")
    common.add_set_option(parser, "a grid axis, combined with the file's cases as a product",
                          lists=True)
    parser.add_argument("--out", default="out/sweep/result.csv", help="CSV to write")
    parser.add_argument("--workers", type=common.number_type(integer=True, positive=True),
                        default=None, help="local worker processes (default: CPU count; 1 = in "
                                           "this process)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="Dask scheduler address, e.g. tcp://host:8786 (default: run locally)")
    parser.add_argument("--chunksize", type=common.number_type(integer=True, positive=True),
                        default=None, help="cases per task, >= 1 (default: about 8 tasks per "
                                           "worker, at most 16 cases each)")
    parser.add_argument("--fmu", default=None, help="FMU to run (default: build/Tractor4WS.fmu, built if missing)")
    parser.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    parser.add_argument("--no-parquet", action="store_true", help="CSV only, even if pyarrow is installed")
    args = parser.parse_args(argv)
    if not args.cases and not args.set:
        parser.error("give a cases file and/or --set axes")
    return args


def _cases(args) -> list[dict]:
    try:
        cases = load_cases(args.cases) if args.cases else [{}]
    except (ValueError, OSError) as exc:
        raise common.UserError(f"nothing was run: {exc}") from None
    if args.set:
        axes = grid_cases(parse_set(args.set, args.fmu))
        cases = [{**c, **a} for c in cases for a in axes]
    if not cases:
        where = args.cases or "the --set axes"
        raise common.UserError(f"nothing was run: {where} gives no case (an empty list, grid or "
                               "axis); a sweep needs at least one")
    return cases


def _report(rows, elapsed: float, args, written) -> None:
    steady = sum(1 for r in rows if r.get("reached"))
    where = (f"Dask cluster {args.scheduler}" if args.scheduler
             else f"{args.workers or os.cpu_count()} local worker(s)")
    print(f"{len(rows)} cases in {elapsed:.1f} s on {where}: {steady} steady, "
          f"{len(rows) - steady} not; wrote {', '.join(str(p) for p in written)}")
    reasons: dict[str, int] = {}
    for r in rows:
        if not r.get("reached"):
            reasons[str(r.get("reason"))] = reasons.get(str(r.get("reason")), 0) + 1
    for reason, count in sorted(reasons.items(), key=lambda kv: -kv[1]):
        print(f"  not steady ({count}): {reason}")


@common.command("t4ws-sweep")
def main(argv: list[str] | None = None) -> int:
    args = _arguments(argv)
    cases = _cases(args)
    t0 = time.perf_counter()
    try:
        rows = run_sweep(cases, workers=args.workers, scheduler=args.scheduler, fmu_path=args.fmu,
                         progress=False if args.no_progress else None, chunksize=args.chunksize)
    except CaseError as exc:
        raise common.UserError(str(exc)) from None
    written = write_table(rows, args.out, parquet=False if args.no_parquet else None,
                          fmu_path=args.fmu)
    _report(rows, time.perf_counter() - t0, args, written)
    return 0


if __name__ == "__main__":
    sys.exit(main())
