"""Where things are: the repository, the build directory, the FMUs.

``ensure_built()`` runs ``make`` at the top level when an FMU is missing, so a
script or test can start from a fresh checkout.

Installed from a wheel (``make wheel``, scripts/build_wheel.py) there is no checkout: the
wheel carries the built FMUs and the system files in the package's ``_data/`` folder, and
BUILD_DIR and SYSTEMS_DIR point there (nothing is built then; no compiler is needed).
"""
from __future__ import annotations

import os
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

#: The repository root (src/t4ws/paths.py -> two levels up from src/t4ws/; the package is
#: installed in editable mode, so this is the checkout).
REPO_ROOT = Path(__file__).resolve().parents[2]

#: What a wheel of t4ws carries: _data/fmus/ (the FMUs as in build/: <FMU>.fmu, fmi3/,
#: TractorImplement.fmu) and _data/systems/ (as systems/ of the checkout).
PACKAGED_DIR = Path(__file__).resolve().parent / "_data"

#: True when this package is the checkout's (src/t4ws of a repository with its CMakeLists.txt)
#: rather than an installed wheel's.
IN_CHECKOUT = (REPO_ROOT / "CMakeLists.txt").is_file() and (REPO_ROOT / "src" / "t4ws").is_dir()

#: Where ``make`` puts the FMUs (a wheel's own FMUs when installed from one).
BUILD_DIR = REPO_ROOT / "build" if IN_CHECKOUT else PACKAGED_DIR / "fmus"

#: The soil sets and the tractor + implement system description (systems/).
SYSTEMS_DIR = REPO_ROOT / "systems" if IN_CHECKOUT else PACKAGED_DIR / "systems"

#: Environment variable that points at another Tractor4WS FMU (e.g. a CI artefact).
FMU_ENV = "TRACTOR4WS_FMU"

#: What a first build costs, said before it starts (measured: `make fmus` from a fresh
#: checkout, 2 cores; the venv is not part of it).
BUILD_TIME = "about 2-4 minutes"


def fmu_path(name: str = "Tractor4WS") -> Path:
    """Path of the FMU ``name`` in the build directory (it may not exist yet).

    For ``Tractor4WS`` the environment variable ``TRACTOR4WS_FMU`` overrides it.
    """
    if name == "Tractor4WS" and os.environ.get(FMU_ENV):
        return Path(os.environ[FMU_ENV]).resolve()
    return BUILD_DIR / f"{name}.fmu"


def ensure_built(name: str = "Tractor4WS") -> Path:
    """Return the FMU's path, running ``make fmus`` (or plain ``make``) first if it is missing.

    A lock file in the build directory keeps parallel callers (pytest workers,
    sweep processes) from running make at the same time.
    """
    return ensure_made(fmu_path(name))


def ensure_made(path: Path) -> Path:
    """Return ``path`` (a file that ``make`` makes), running ``make fmus`` (or plain ``make``)
    first if it is missing, under the build directory's lock. Says on stderr that it builds
    and roughly how long that takes, before it starts."""
    if path.is_file():
        return path
    if not IN_CHECKOUT:
        raise FileNotFoundError(
            f"{path} is missing: this t4ws is installed from a wheel, which carries the FMUs "
            f"{', '.join(sorted(p.name for p in BUILD_DIR.glob('*.fmu'))) or '(none)'} in "
            f"{BUILD_DIR} and builds nothing; build it in a checkout of Tractor4WS (`make`)")
    BUILD_DIR.mkdir(parents=True, exist_ok=True)
    with _build_lock(BUILD_DIR / ".ensure_built.lock"):
        if path.is_file():  # another process built it while we waited
            return path
        print(f"t4ws: {path.name} is not built yet: building the FMUs with `make fmus` in "
              f"{REPO_ROOT} ({BUILD_TIME} the first time; later runs start at once)",
              file=sys.stderr, flush=True)
        for target in (["fmus"], []):
            done = subprocess.run(["make", *target], cwd=REPO_ROOT,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if done.returncode == 0 and path.is_file():
                print(f"t4ws: built {path}", file=sys.stderr, flush=True)
                return path
        raise FileNotFoundError(
            f"{path} is missing and `make fmus` / `make` in {REPO_ROOT} did not build it:\n"
            f"{done.stdout[-3000:]}")


@contextmanager
def _build_lock(path: Path):
    """An exclusive lock on ``path`` among processes: fcntl on POSIX, msvcrt on Windows, none
    where neither exists (the library itself never needs fcntl: only a build does)."""
    with open(path, "a+") as handle:
        try:
            import fcntl
        except ImportError:
            fcntl = None
        if fcntl is not None:
            fcntl.flock(handle, fcntl.LOCK_EX)
        else:
            try:
                import msvcrt
                handle.seek(0)
                msvcrt.locking(handle.fileno(), msvcrt.LK_LOCK, 1)
            except (ImportError, OSError):
                pass
        yield handle
