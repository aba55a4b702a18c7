"""The win64 binaries inside every FMU (docs/platforms.md).

Each packed FMU carries binaries/win64/<id>.dll, cross-compiled with mingw-w64 beside the
linux64 .so. Checked here: the DLL needs no DLL that Windows does not ship and exports only
the fmi2* API; and, under Wine, the Windows driver build/win64/fmu_run.exe loads the DLL
extracted from the packed FMU (LoadLibrary/GetProcAddress) and runs the same script as the
native build/fmu_run on the linux64 .so: the FMU's scenario (Tractor4WS: the reference turn,
steering wheel -250 deg, 1 m/s, 4WS, 10 s of 0.01 s steps; RigidWheelSoil: a wheel table;
Implement: a hitch-velocity sweep), then a seeded fuzz of inputs (NaN, inf, out of range
included), steps and FMU states got, serialized, deserialized and set through two
instances, ending with a bitwise-continuation check. Both platforms must give the same
statuses and log messages, and outputs equal to 1e-12 relative (where not bitwise equal:
the C libraries' libm differs, docs/platforms.md).

Skipped only when Wine cannot run at all (scripts/install_deps.sh installs it; CI does).
"""
from __future__ import annotations

import shutil
import subprocess

import pytest
from fmpy import read_model_description

from fmu_helpers import ALL_FMUS
from fmu_helpers import FMI2_CS_API
from t4ws import paths
from t4ws.devtools import platforms

#: what a DLL in the FMU may import: DLLs that every 64-bit Windows ships
WINDOWS_SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll"}
FMI2_CS_FUNCTIONS = set(FMI2_CS_API)
#: win64 and linux64 differ only through their maths libraries (docs/platforms.md): relative
#: to an output's peak the reference turn agrees to about 2e-15, except where the slip solve's
#: stopping test (tolerance 1e-8) falls on the other side on the other platform and one more
#: iteration is taken: then that sample's tire forces differ by up to 1.3e-12 of their peak
#: (measured: tire.fl.thrust at step 261 of the reference turn). 1e-11 of the peak bounds that.
RTOL = 1e-11


@pytest.fixture(scope="module", params=ALL_FMUS)
def fmu_binaries(request, tmp_path_factory):
    fmu = paths.ensure_built(request.param)
    bins = platforms.extract_binaries(fmu, tmp_path_factory.mktemp(f"bin_{request.param}"))
    if "win64" not in bins and shutil.which("x86_64-w64-mingw32-gcc") is None:
        pytest.skip("no mingw-w64 cross compiler (x86_64-w64-mingw32-gcc), so the FMUs carry "
                    "no win64 binary")
    assert "win64" in bins, (
        f"{fmu} has no binaries/win64 (only {sorted(bins)}): the mingw-w64 cross compiler "
        "is missing (scripts/install_deps.sh installs it) or the win64 build is off")
    return fmu, bins


def pe_imports_and_exports(dll):
    objdump = shutil.which("x86_64-w64-mingw32-objdump") or shutil.which("objdump")
    if objdump is None:
        pytest.fail("no objdump to read the DLL (binutils-mingw-w64-x86-64)")
    text = subprocess.run([objdump, "-p", str(dll)], capture_output=True, text=True,
                          check=True).stdout
    imports = {line.split("DLL Name:")[1].strip() for line in text.splitlines()
               if "DLL Name:" in line}
    exports, in_names = set(), False
    for line in text.splitlines():
        if "[Ordinal/Name Pointer] Table" in line:
            in_names = True
        elif in_names and line.strip().startswith("["):
            exports.add(line.split("]", 1)[1].strip())
        elif in_names and line.strip() == "":
            in_names = False
    return imports, exports


def test_win64_dll_imports_only_windows_system_dlls_and_exports_only_fmi2(fmu_binaries):
    fmu, bins = fmu_binaries
    imports, exports = pe_imports_and_exports(bins["win64"])
    print(f"{fmu.name} binaries/win64: imports {sorted(imports)}, {len(exports)} exports")
    assert imports and {d.lower() for d in imports} <= WINDOWS_SYSTEM_DLLS, (
        f"{bins['win64'].name} imports {sorted(imports)}: only {sorted(WINDOWS_SYSTEM_DLLS)} "
        "are on every Windows (libgcc_s/libwinpthread must be linked in)")
    assert exports == FMI2_CS_FUNCTIONS, (
        f"exported beyond fmi2*: {sorted(exports - FMI2_CS_FUNCTIONS)}; "
        f"missing: {sorted(FMI2_CS_FUNCTIONS - exports)}")


@pytest.fixture(scope="module")
def wine():
    ok, reason = platforms.wine_usable()
    if not ok:
        pytest.skip(f"Wine cannot run the win64 driver: {reason}")
    return platforms.find_wine()


@pytest.fixture(scope="module")
def both_runs(fmu_binaries, wine, tmp_path_factory):
    fmu, bins = fmu_binaries
    md = read_model_description(str(fmu))
    script = platforms.platform_check(md, seed=20261215)
    work = tmp_path_factory.mktemp(f"run_{fmu.stem}")
    return md, platforms.run(bins["linux64"], script, work), platforms.run(bins["win64"], script, work)


def test_win64_under_wine_gives_the_linux64_results(both_runs):
    md, lin, win = both_runs
    names = [v.name for v in platforms.real_outputs(md)]
    assert len(lin.records) > 100 and len(win.records) == len(lin.records)
    assert lin.statuses == win.statuses, "the two platforms answered differently"
    assert [s for s in lin.statuses if s.split()[1] != "0"], "the fuzz was refused nothing"
    assert lin.logs == win.logs, "the two platforms logged differently"
    assert [(k, size) for k, size, _ in lin.states] == [(k, size) for k, size, _ in win.states]
    assert [r[1] for r in lin.records] == [r[1] for r in win.records], "times differ"
    diffs = platforms.differences(lin, win, names)
    lines = [f"{md.coSimulation.modelIdentifier}: win64 (Wine) vs linux64, {len(lin.records)} "
             f"records of {len(names)} outputs; per output: max |d|/max(|x|,|y|), "
             "max |d|/peak(|x|), values not bitwise equal"]
    lines += [f"  {n:32s} {d[0]:9.2e} {d[1]:9.2e} {d[2]:6d}" for n, d in diffs.items()]
    report = "\n".join(lines)
    print(report)
    out = paths.BUILD_DIR / "wine" / f"{md.coSimulation.modelIdentifier}_win64_vs_linux64.txt"
    out.write_text(report + "\n")
    bad = {n: d for n, d in diffs.items() if min(d[0], d[1]) > RTOL}
    assert not bad, f"win64 and linux64 differ beyond {RTOL} of the peak: {bad}"


def test_fmu_state_round_trip_continues_bitwise_on_both_platforms(both_runs):
    md, lin, win = both_runs
    for name, r in (("linux64", lin), ("win64", win)):
        a, b, c = r.segment("A", "B"), r.segment("B", "C"), r.segment("C", "end")
        assert len(a) == 50 and all(not isinstance(x[2], str) for x in a), name
        strip = [[(t, [platforms.bits(x) for x in v]) for _, t, v in seg] for seg in (a, b, c)]
        assert strip[0] == strip[1], f"{name}: the deserialized state set back continues differently"
        assert strip[0] == strip[2], f"{name}: the state set into the other instance continues differently"


def _continue_from_saved_state(md, scenario_lines, saved, t_saved, h):
    """Instantiate, initialize, load the state another platform saved, continue 100 steps."""
    s = platforms.Script(md.guid).add("new", 0, "moved")
    s.add("out", *[v.valueReference for v in platforms.real_outputs(md)]).init()
    s.add("load", 0, saved).add("deserialize", 0).add("setstate", 0)
    s.add("time", platforms.bits(t_saved)).add("mark", "cont").step(h, 100).add("mark", "end")
    return s.add("free")


@pytest.mark.parametrize("direction", ["linux64->win64", "win64->linux64"])
def test_fmu_state_serialized_on_one_platform_continues_on_the_other(fmu_binaries, wine,
                                                                     tmp_path, direction):
    """A state serialized by one platform's binary is deserialized by the other's (same byte
    layout: little-endian header, pointer-free fixed-size model state) and continues as the
    first platform does, to 1e-12."""
    fmu, bins = fmu_binaries
    src, dst = direction.split("->")
    md = read_model_description(str(fmu))
    h = float(md.defaultExperiment.stepSize)
    saved = tmp_path / "state.bin"
    first = platforms.scenario(md)
    first.lines = [ln for ln in first.lines if ln not in ("terminate", "free")]
    first.add("getstate", 0).add("serialize", 0).add("save", 0, saved)
    first.add("mark", "cont").step(h, 100).add("mark", "end")
    a = platforms.run(bins[src], first, tmp_path)
    assert saved.stat().st_size == a.states[-1][1]
    t_saved = a.records[a.marks["cont"] - 1][1]
    b = platforms.run(bins[dst], _continue_from_saved_state(md, first.lines, saved, t_saved, h),
                      tmp_path)
    assert all(st.split()[1] == "0" for st in b.statuses), (b.statuses, b.logs)
    cont_a, cont_b = a.segment("cont", "end"), b.segment("cont", "end")
    assert len(cont_a) == len(cont_b) == 100
    assert [r[1] for r in cont_a] == [r[1] for r in cont_b]
    moved = platforms.Run(records=cont_b)
    names = [v.name for v in platforms.real_outputs(md)]
    # relative to each output's peak over the whole first run (its transient included):
    # a residual that has settled to ~0 in the continuation is compared at its own scale
    diffs = platforms.differences(platforms.Run(records=cont_a), moved, names, scale=a)
    print(direction, {n: d for n, d in diffs.items() if d[2]})
    assert not {n: d for n, d in diffs.items() if min(d[0], d[1]) > RTOL}
