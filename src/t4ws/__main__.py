"""``python -m t4ws <command> [options]``: the package's command lines (t4ws.cli)."""
import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
