"""pytest plugin of `make test` (-p skipped_tools): what was skipped for want of a system tool.

The tests that need Wine (the win64 binaries run under it: test_win64.py, the win64 half of
test_cross_check.py) or the mingw-w64 cross compiler skip when it is missing, which is how a
user without root runs `make test`. This plugin writes ONE line naming what was skipped for
want of which tool and how to install it to the file T4WS_SKIP_REPORT names; the Makefile
prints it after pytest's own summary. Nothing is written when nothing was skipped for a tool.
"""
from __future__ import annotations

import os
import shutil

#: tool -> (words of a skip reason that name it, the Debian package, what needs it)
TOOLS = {
    "Wine": (("wine",), "wine64", "the win64 binaries run under Wine"),
    "mingw-w64": (("mingw", "win64 build is off", "not built (no mingw"),
                  "gcc-mingw-w64-x86-64", "the win64 binaries"),
}
#: valgrind: no test of `make test` uses it; `make valgrind` (CI) does.
VALGRIND = ("valgrind", "make valgrind")


def tool_of(reason: str) -> str | None:
    low = reason.lower()
    for tool in ("mingw-w64", "Wine"):   # "no mingw-w64 cross compiler" names Wine's driver too
        if any(w in low for w in TOOLS[tool][0]):
            return tool
    return None


def summary_line(skips: list[tuple[str, str]], valgrind_missing: bool) -> str:
    """skips: (test file, skip reason) of every skipped test. "" when nothing is to be said."""
    by_tool: dict[str, list[str]] = {}
    for path, reason in skips:
        tool = tool_of(reason)
        if tool:
            by_tool.setdefault(tool, []).append(os.path.basename(path))
    parts, packages = [], []
    for tool, files in by_tool.items():
        names = ", ".join(sorted(set(files)))
        parts.append(f"{len(files)} test{'s' if len(files) != 1 else ''} for want of {tool} "
                     f"({names}: {TOOLS[tool][2]})")
        packages.append(TOOLS[tool][1])
    if valgrind_missing:
        parts.append(f"no valgrind, which only `{VALGRIND[1]}` needs")
        packages.append(VALGRIND[0])
    if not parts:
        return ""
    return (f"make test skipped {'; '.join(parts)}. To run them: as root `scripts/install_deps.sh` "
            f"(or `sudo apt-get install {' '.join(packages)}`), then `make test` again.")


def pytest_terminal_summary(terminalreporter):
    out = os.environ.get("T4WS_SKIP_REPORT")
    if not out:
        return
    skips = []
    for rep in terminalreporter.stats.get("skipped", []):
        longrepr = rep.longrepr
        reason = longrepr[2] if isinstance(longrepr, tuple) and len(longrepr) == 3 else str(longrepr)
        skips.append((rep.nodeid.split("::")[0], reason))
    line = summary_line(skips, shutil.which("valgrind") is None)
    with open(out, "w", encoding="utf-8") as f:
        f.write(line + "\n" if line else "")
