"""The FMUs' platforms: their binaries, fmu_run scripts, and running win64 binaries under Wine.

``fmu_run`` (fmu_test/c/fmu_run.c) runs a script of FMI calls on one FMU binary and prints
every result bit-exactly. It is built natively (``build/fmu_run``) and for Windows by the
mingw-w64 cross build (``build/win64/fmu_run.exe``, run under Wine), so the linux64 and win64
binaries of one packed FMU can run the same script and be compared value by value.

    from t4ws.devtools import platforms
    bins = platforms.extract_binaries(fmu, tmp)           # {"linux64": .so, "win64": .dll}
    script = platforms.reference_turn(model_description)  # a Script
    linux = platforms.run(bins["linux64"], script)        # a Run
    win = platforms.run(bins["win64"], script)            # under Wine
"""
from __future__ import annotations

import math
import os
import random
import shutil
import struct
import subprocess
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from .. import paths

WIN64_BUILD_DIR = paths.BUILD_DIR / "win64"
NATIVE_DRIVER = paths.BUILD_DIR / "fmu_run"
WIN64_DRIVER = WIN64_BUILD_DIR / "fmu_run.exe"
#: Wine's prefix (its C: drive and registry) lives in the build tree, made on first use (~20 s)
WINE_PREFIX = paths.BUILD_DIR / "wine" / "prefix"

SUFFIX = {"linux64": ".so", "win64": ".dll", "darwin64": ".dylib"}


def bits(x: float) -> str:
    return "0x%016x" % struct.unpack("<Q", struct.pack("<d", float(x)))[0]


def from_bits(h: str) -> float:
    return struct.unpack("<d", struct.pack("<Q", int(h, 16)))[0]


def extract_binaries(fmu: Path, dest: Path) -> dict[str, Path]:
    """Every binaries/<platform>/<id>.<ext> of the packed FMU, extracted into dest/<platform>/."""
    out = {}
    with zipfile.ZipFile(fmu) as z:
        for name in z.namelist():
            parts = name.split("/")
            if len(parts) == 3 and parts[0] == "binaries" and parts[2]:
                target = Path(dest) / parts[1] / parts[2]
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(z.read(name))
                out[parts[1]] = target
    return out


# ---- Wine ----------------------------------------------------------------------------------

def find_wine() -> str | None:
    """Debian's wine64 package installs /usr/lib/wine/wine64 (the `wine` package adds
    /usr/bin/wine); either runs a 64-bit .exe."""
    for cand in (shutil.which("wine64"), "/usr/lib/wine/wine64", shutil.which("wine")):
        if cand and os.access(cand, os.X_OK):
            return cand
    return None


def wine_env() -> dict[str, str]:
    env = dict(os.environ)
    env["WINEPREFIX"] = str(WINE_PREFIX)
    env["WINEDEBUG"] = "-all"
    env.setdefault("WINEDLLOVERRIDES", "mscoree,mshtml=")  # no Mono/Gecko install prompts
    env.pop("DISPLAY", None)
    return env


def wine_usable() -> tuple[bool, str]:
    """(True, "") when Wine runs fmu_run.exe (its usage message, exit code 2); else the reason."""
    wine = find_wine()
    if wine is None:
        return False, "no Wine (apt-get install wine64; scripts/install_deps.sh does it)"
    if not WIN64_DRIVER.is_file():
        return False, f"{WIN64_DRIVER} not built (no mingw-w64 cross compiler)"
    WINE_PREFIX.parent.mkdir(parents=True, exist_ok=True)
    try:
        done = subprocess.run([wine, str(WIN64_DRIVER)], env=wine_env(), capture_output=True,
                              text=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as e:
        return False, f"{wine} cannot run {WIN64_DRIVER}: {e}"
    if done.returncode != 2 or "usage: fmu_run" not in done.stderr:
        return False, (f"{wine} {WIN64_DRIVER} gave exit code {done.returncode}: "
                       f"{(done.stdout + done.stderr)[-800:]}")
    return True, ""


# ---- scripts -------------------------------------------------------------------------------

class Script:
    """A script for fmu_run (the command list is in fmu_test/c/fmu_run.c)."""

    def __init__(self, guid: str):
        self.lines = [f"guid {guid}"]

    def add(self, *words) -> "Script":
        self.lines.append(" ".join(str(w) for w in words))
        return self

    def real(self, vr: int, x: float) -> "Script":
        return self.add("r", vr, bits(x))

    def init(self, t0: float = 0.0) -> "Script":
        return self.add("setup", bits(t0)).add("enter").add("exit")

    def step(self, h: float, n: int, quiet: bool = False) -> "Script":
        return self.add("stepq" if quiet else "step", bits(h), n)

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"


@dataclass
class Run:
    """fmu_run's output, parsed."""
    records: list = field(default_factory=list)   # (instance, time, [values]) or status text
    statuses: list = field(default_factory=list)  # "S <line> <status> ..." lines
    states: list = field(default_factory=list)    # (slot, size, hash)
    logs: list = field(default_factory=list)      # (instance, status, category, message)
    marks: dict = field(default_factory=dict)     # mark text -> index into records
    raw: str = ""

    def segment(self, start: str, end: str) -> list:
        return self.records[self.marks[start]:self.marks[end]]


def parse(text: str) -> Run:
    run = Run(raw=text)
    for line in text.replace("\r", "").splitlines():
        kind, _, rest = line.partition(" ")
        if kind == "R":
            w = rest.split()
            if len(w) > 2 and w[2] == "status":
                run.records.append((int(w[0]), from_bits(w[1]), "status " + w[3]))
            else:
                run.records.append((int(w[0]), from_bits(w[1]), [from_bits(x) for x in w[2:]]))
        elif kind == "S":
            run.statuses.append(rest)
        elif kind == "Z":
            k, size, h = rest.split()
            run.states.append((int(k), int(size), h))
        elif kind == "L":
            inst, status, category, message = (rest.split(" ", 3) + [""])[:4]
            run.logs.append((int(inst), int(status), category, message))
        elif kind == "M":
            run.marks[rest] = len(run.records)
    return run


def run(binary: Path, script: Script, workdir: Path | None = None, timeout: float = 600) -> Run:
    """Run the script on a binary: natively for a .so/.dylib, under Wine for a .dll."""
    binary = Path(binary)
    workdir = Path(workdir or binary.parent)
    script_file = workdir / f"{binary.stem}.{binary.suffix[1:]}.fmu_run.txt"
    script_file.write_text(script.text())
    if binary.suffix == ".dll":
        wine = find_wine()
        if wine is None:
            raise RuntimeError("no Wine to run a .dll")
        cmd, env = [wine, str(WIN64_DRIVER), str(binary), str(script_file)], wine_env()
    else:
        cmd, env = [str(NATIVE_DRIVER), str(binary), str(script_file)], None
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit code {done.returncode}\n"
                           f"{done.stderr[-2000:]}\n{done.stdout[-2000:]}")
    return parse(done.stdout)


# ---- the scenarios -------------------------------------------------------------------------

def _vr(md, name):
    return next(v.valueReference for v in md.modelVariables if v.name == name)


def real_outputs(md) -> list:
    return [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


def reference_turn(md, steering_deg=-250.0, speed=1.0, mode=2, t_stop=10.0, h=0.01) -> Script:
    """Tractor4WS: steering wheel -250 deg, 1 m/s, 4WS (steeringMode 2), 10 s of 0.01 s."""
    s = Script(md.guid).add("new", 0, "turn")
    s.add("i", _vr(md, "steeringMode"), mode)
    s.real(_vr(md, "steeringWheelAngle"), math.radians(steering_deg))
    s.real(_vr(md, "nominalSpeed"), speed)
    s.add("out", *[v.valueReference for v in real_outputs(md)])
    s.init().add("get").step(h, int(round(t_stop / h)))
    return s.add("terminate").add("free")


def wheel_table(md) -> Script:
    """RigidWheelSoil: forces over loads x slips x side slip angles, one step each."""
    s = Script(md.guid).add("new", 0, "table")
    s.add("out", *[v.valueReference for v in real_outputs(md)]).init().add("get")
    for load in (1000.0, 5000.0, 12000.0):
        for k in range(15):
            slip = -0.5 + 0.1 * k
            for alpha in (0.0, 0.15, -0.4):
                s.real(_vr(md, "normalLoad"), load).real(_vr(md, "slip"), slip)
                s.real(_vr(md, "sideSlipAngle"), alpha).step(0.1, 1)
    return s.add("terminate").add("free")


def implement_run(md, n=1000, h=0.01) -> Script:
    """Implement: the hitch velocity swept through standstill, reverse and a turn."""
    s = Script(md.guid).add("new", 0, "implement")
    s.add("out", *[v.valueReference for v in real_outputs(md)]).init().add("get")
    for k in range(n):
        t = k * h
        s.real(_vr(md, "hitch.velocityX"), 2.5 * math.sin(0.7 * t) + 0.4)
        s.real(_vr(md, "hitch.velocityY"), 0.3 * math.cos(1.3 * t))
        s.step(h, 1)
    return s.add("terminate").add("free")


def _input_range(v):
    lo = float(v.min) if v.min is not None else -10.0
    hi = float(v.max) if v.max is not None else 10.0
    return max(lo, -1e4), min(hi, 1e4)


def _fuzz_input(s: Script, rng: random.Random, inputs) -> None:
    """A random input value: now and then NaN, infinite or beyond its range."""
    v = rng.choice(inputs)
    lo, hi = _input_range(v)
    r = rng.random()
    x = (float("nan") if r < 0.03 else float("inf") if r < 0.05 else
         hi + abs(hi - lo) + 1.0 if r < 0.08 else rng.uniform(lo, hi))
    s.real(v.valueReference, x)


def _fuzz_op(s: Script, rng: random.Random, inputs, h_base: float, held: dict) -> None:
    """One random operation of fuzz_state; ``held``: the instance in use and the state slots
    and buffers that hold something."""
    op = rng.random()
    if op < 0.35 and inputs:
        _fuzz_input(s, rng, inputs)
    elif op < 0.7:
        s.step(h_base * rng.choice((1, 1, 2, 5)), rng.randint(1, 5))
    elif op < 0.78:
        k = rng.randrange(3)
        s.add("getstate", k)
        held["state"].add(k)
    elif op < 0.84 and held["state"]:
        k = rng.choice(sorted(held["state"]))
        s.add("serialize", k)
        held["buffer"].add(k)
    elif op < 0.88 and held["buffer"]:
        k = rng.choice(sorted(held["buffer"]))
        s.add("deserialize", k)
        held["state"].add(k)
    elif op < 0.96 and held["state"]:
        s.add("setstate", rng.choice(sorted(held["state"])))
    else:
        held["cur"] = 1 - held["cur"]
        s.add("use", held["cur"])


def fuzz_state(md, seed: int, n_ops: int = 300) -> Script:
    """Random inputs (now and then NaN, infinite or out of range: refused), steps of random
    size, FMU states got, serialized, deserialized and set through either of two instances;
    ends with the bitwise-continuation check: segments A (continue), B (the deserialized state
    set back) and C (set into the other instance) must be the same bits."""
    rng = random.Random(seed)
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    h_base = 0.01 if md.defaultExperiment is None or md.defaultExperiment.stepSize is None \
        else float(md.defaultExperiment.stepSize)
    s = Script(md.guid)
    outs = [v.valueReference for v in real_outputs(md)]
    for inst in (0, 1):
        s.add("new", inst, f"fuzz{inst}").add("use", inst).add("out", *outs).init().add("get")
    held = {"cur": 0, "state": set(), "buffer": set()}
    for _ in range(n_ops):
        _fuzz_op(s, rng, inputs, h_base, held)
    # bitwise continuation, through instance 0
    s.add("use", 0).add("getstate", 5).add("serialize", 5)
    s.add("mark", "A").step(h_base, 50)
    s.add("deserialize", 5).add("setstate", 5).add("mark", "B").step(h_base, 50)
    s.add("use", 1).add("setstate", 5).add("mark", "C").step(h_base, 50).add("mark", "end")
    return s.add("use", 0).add("free").add("use", 1).add("free")


def input_sweep(md, n=500) -> Script:
    """Any FMU (one without a scenario of its own): each Real input swung around its start
    value within its declared range, at its DefaultExperiment's step size."""
    h = 0.01 if md.defaultExperiment is None or md.defaultExperiment.stepSize is None \
        else float(md.defaultExperiment.stepSize)
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    s = Script(md.guid).add("new", 0, "sweep")
    s.add("out", *[v.valueReference for v in real_outputs(md)]).init().add("get")
    for k in range(n):
        for j, v in enumerate(inputs):
            lo, hi = _input_range(v)
            x0 = min(max(float(v.start or 0.0), lo), hi)
            x = x0 + 0.25 * (hi - lo) * math.sin(0.05 * k + j)
            s.real(v.valueReference, min(max(x, lo), hi))
        s.step(h, 1)
    return s.add("terminate").add("free")


SCENARIOS = {"Tractor4WS": reference_turn, "RigidWheelSoil": wheel_table,
             "Implement": implement_run}


def scenario(md) -> Script:
    """The FMU's scenario of SCENARIOS, input_sweep for any other FMU."""
    return SCENARIOS.get(md.coSimulation.modelIdentifier, input_sweep)(md)


def platform_check(md, seed: int = 1) -> Script:
    """The FMU's scenario (marks "scenario" .. "fuzz") then fuzz_state (marks A, B, C, end)."""
    s = Script(md.guid).add("mark", "scenario")
    s.lines += scenario(md).lines[1:]
    s.add("mark", "fuzz")
    s.lines += fuzz_state(md, seed).lines[1:]
    return s


# ---- comparison ----------------------------------------------------------------------------

def _peaks(run: Run, names: list[str]) -> dict[str, float]:
    """Largest finite |value| of every output over the run."""
    peak = {n: 0.0 for n in names}
    for _, _, va in run.records:
        if not isinstance(va, str):
            for n, x in zip(names, va):
                if math.isfinite(x):
                    peak[n] = max(peak[n], abs(x))
    return peak


def _worse(w: list, x: float, y: float, peak: float) -> None:
    """Fold one pair that is not bitwise equal into [relative, of peak, count]."""
    d = abs(x - y)
    w[2] += 1
    if not math.isfinite(d):
        w[0] = w[1] = math.inf
        return
    w[0] = max(w[0], d / max(abs(x), abs(y)))
    w[1] = max(w[1], d / peak if peak > 0 else math.inf)


def differences(a: Run, b: Run, names: list[str], scale: Run | None = None
                ) -> dict[str, tuple[float, float, int]]:
    """Per output: (largest |x - y| / max(|x|, |y|), largest |x - y| / peak, number of values
    not bitwise equal), where peak is the output's largest |value| over run a (or over the
    run ``scale``, e.g. the whole run that a is a segment of). The second
    measure is the one that makes sense for a residual that settles to ~0 (dV/dt at a steady
    state, the moment sum), whose last bits are all that is left of it."""
    peak = _peaks(scale or a, names)
    worst = {n: [0.0, 0.0, 0] for n in names}
    for (_, _, va), (_, _, vb) in zip(a.records, b.records):
        if isinstance(va, str) or isinstance(vb, str):
            continue
        for n, x, y in zip(names, va, vb):
            if bits(x) != bits(y):
                _worse(worst[n], x, y, peak[n])
    return {n: tuple(w) for n, w in worst.items()}
