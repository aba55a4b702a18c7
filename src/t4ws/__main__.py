"""``python -m t4ws <command> [options]``: the package's command lines in one place."""
from __future__ import annotations

import importlib
import sys

#: command -> (module, what it does); each module has main(argv) -> exit status.
COMMANDS = {
    "turn": ("t4ws.turn", "the main job: the reference turn, 4WS and 2WS (t4ws-turn)"),
    "wheel": ("t4ws.wheel_demo", "wheel forces against slip, RigidWheelSoil (t4ws-wheel)"),
    "system": ("t4ws.system", "the tractor pulling the implement, fmpy and libcosim (t4ws-system)"),
    "sweep": ("t4ws.sweep_cli", "a grid of steady turns, local or on Dask (t4ws-sweep)"),
    "paper": ("t4ws.reproduce_paper", "the paper's Figs. 11a-c and 12 (t4ws-paper)"),
    "headland": ("t4ws.headland_cli", "a headland turn driven by the Driver FMU (t4ws-headland)"),
}


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help") or argv[0] not in COMMANDS:
        print("usage: python -m t4ws <command> [options]   (<command> --help for its options)\n")
        for name, (_, what) in COMMANDS.items():
            print(f"  {name:8s} {what}")
        if argv and argv[0] not in ("-h", "--help"):
            print(f"\nunknown command {argv[0]!r}", file=sys.stderr)
            return 2
        return 0
    module = importlib.import_module(COMMANDS[argv[0]][0])
    return module.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
