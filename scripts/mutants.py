#!/usr/bin/env python3
"""Mutation testing of the suite (`make mutants`, docs/testing.md).

Each mutant of scripts/mutants.txt (an exact piece of source text and its replacement) is
applied alone to a scratch copy of the repository (a temporary directory beside the
venv, which it reuses), built, and run against the suite: the C unit tests and pytest, the
cheapest and most pointed test files first, stopping at the first failure (pytest -x). A
mutant is *killed* when the build of the FMUs and tests succeeds and a test fails (or the
run hangs past --timeout), *survived* when the whole suite passes. A mutant whose text is
no longer found exactly once in its file is *stale*: the run refuses to start (re-anchor it).

Prints each result as it comes, the score (killed / (killed + survived)) and every survivor
with the explanation given in the list (a line "= ..." in its block); writes the same to
out/mutants/results.txt.

    .venv/bin/python scripts/mutants.py              # all mutants
    .venv/bin/python scripts/mutants.py --check      # only check the anchors
    .venv/bin/python scripts/mutants.py --only hitch-vy-omega-sign,pto-y-heading-sign
    .venv/bin/python scripts/mutants.py --hint out/mutants/results.txt   # killers first

--hint FILE (repeatable) reads the results of earlier runs: a mutant an earlier run killed is
first tried against the test that killed it (that test alone, after the build); when it fails
the mutant is killed ("(hinted)" in the result), else the whole suite runs as without hints.
A hint only changes which failing test is found first, never whether one is: a mutant survives
only when the whole suite passes.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
LIST = REPO / "scripts" / "mutants.txt"

#: pytest files in the order they run: the pointed, fast ones first (a mutant stops at the
#: first failure); every other fmu_test/test_*.py follows in name order.
FIRST = ["test_c_units.py", "test_scalar_pairs.py", "test_rigid_wheel_second_pass.py", "test_state_fields.py",
         "test_terrain_fmu.py", "test_soil_map.py", "test_input_bounds.py",
         "test_work_bound.py", "test_driver.py", "test_turn_outputs.py", "test_vehicle_motion.py",
         "test_wheel_law_independent.py", "test_rigid_wheel_diagnostics.py",
         "test_validation_branches.py", "test_combined_slip.py", "test_standstill.py",
         "test_wong_reece_part2.py", "test_pneumatic_tire.py", "test_string_variables.py",
         "test_driver_path_file.py",
         "test_state_roundtrip.py",
         "test_parameter_wiring.py", "test_fmi_layer.py", "test_rigid_wheel_fmu.py",
         "test_implement.py", "test_tractor_fmu.py", "test_headland.py", "test_conformance.py",
         "test_system.py"]
#: Timing tests that measure the machine, not the code (they fail under load, whatever the
#: mutant): left out of the mutation runs.
DESELECT = ["fmu_test/test_conformance.py::test_python_threads_really_run_the_fmu_concurrently"]


@dataclass
class Mutant:
    id: str
    path: str
    old: str
    new: str
    note: str = ""
    result: str = ""
    detail: str = ""
    seconds: float = 0.0
    lines: list = field(default_factory=list)


def parse(text: str) -> list[Mutant]:
    mutants, cur = [], None
    for n, line in enumerate(text.splitlines(), 1):
        m = re.match(r"^\[([\w.-]+)\]\s+(\S+)\s*$", line)
        if m:
            cur = Mutant(m.group(1), m.group(2), "", "")
            cur.lines = [[], []]
            mutants.append(cur)
        elif line.startswith("-"):
            cur.lines[0].append(line[1:])
        elif line.startswith("+"):
            cur.lines[1].append(line[1:])
        elif line.startswith("= "):
            cur.note += (" " if cur.note else "") + line[2:].strip()
        elif line.strip() == "" or line.startswith("#"):
            continue
        else:
            raise SystemExit(f"{LIST.name}:{n}: cannot parse {line!r}")
    return _joined_and_checked(mutants)


def _joined_and_checked(mutants: list[Mutant]) -> list[Mutant]:
    """Each mutant's old and new text from its lines; refuse an empty or identical pair and
    a repeated id."""
    for m in mutants:
        m.old, m.new = "\n".join(m.lines[0]), "\n".join(m.lines[1])
        if not m.old or m.old == m.new:
            raise SystemExit(f"mutant {m.id}: empty or identical text")
    ids = [m.id for m in mutants]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise SystemExit(f"duplicate mutant ids: {sorted(dup)}")
    return mutants


def stale(mutants, root: Path) -> list[str]:
    bad = []
    for m in mutants:
        f = root / m.path
        n = f.read_text().count(m.old) if f.is_file() else -1
        if n != 1:
            bad.append(f"{m.id}: {m.path}: the text occurs {n} times (expected once)")
    return bad


def copy_repo(dest: Path):
    """The tracked and the untracked-but-not-ignored files, with their times (so the venv's
    requirements stamp stays newer than requirements.txt); the venv linked."""
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=REPO,
                           check=True, capture_output=True).stdout.decode().split("\0")
    for rel in filter(None, files):
        src = REPO / rel
        if src.is_file():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)
    os.symlink(REPO / ".venv", dest / ".venv")
    # a git repository of its own (the files staged, nothing committed): tests that list the
    # tracked files (test_repository.py) see the copy's; the venv link is not one of them
    subprocess.run(["git", "init", "-q"], cwd=dest, check=True)
    (dest / ".git" / "info").mkdir(parents=True, exist_ok=True)
    (dest / ".git" / "info" / "exclude").write_text("/.venv\n")
    subprocess.run(["git", "add", "-A"], cwd=dest, check=True)


def run(cmd, cwd, timeout, env=None):
    try:
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=timeout, env=env)
        return p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        return None, out


def test_command(root: Path, only=None) -> list[str]:
    tests = sorted(p.name for p in (root / "fmu_test").glob("test_*.py"))
    ordered = [t for t in FIRST if t in tests] + [t for t in tests if t not in FIRST]
    if only:
        missing = set(only) - set(tests)
        if missing:
            raise SystemExit(f"no such test files: {sorted(missing)}")
        ordered = [t for t in ordered if t in only]
    cmd = [str(REPO / ".venv" / "bin" / "python"), "-m", "pytest", "-x", "-q",
           "-p", "no:cacheprovider", "-o", "addopts="]
    for d in DESELECT:
        cmd += ["--deselect", d]
    return cmd + [f"fmu_test/{t}" for t in ordered]


def first_failure(out: str) -> str:
    for line in out.splitlines():
        if line.startswith(("FAILED ", "ERROR ")):
            return line.split(" - ")[0]
    return out.strip().splitlines()[-1] if out.strip() else "(no output)"


def _arguments(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="only check that every mutant applies")
    ap.add_argument("--only", help="comma-separated mutant ids")
    ap.add_argument("--timeout", type=float, default=1800.0, help="seconds per mutant's tests")
    ap.add_argument("--keep", action="store_true", help="keep the scratch copy")
    ap.add_argument("--no-baseline", action="store_true",
                    help="skip the run of the unmutated suite in the scratch copy")
    ap.add_argument("--tests-from", metavar="REV",
                    help="run the suite (fmu_test/) of git revision REV instead of the current "
                         "one: what an older suite catches of the same mutants")
    ap.add_argument("--tests", metavar="FILES",
                    help="comma-separated fmu_test/ file names: run only these (e.g. to see "
                         "what the new tests alone catch)")
    ap.add_argument("--out", default=str(REPO / "out" / "mutants" / "results.txt"))
    ap.add_argument("--hint", action="append", default=[], metavar="FILE",
                    help="results of an earlier run: try each mutant's earlier killer first")
    return ap.parse_args(argv)


def read_hints(paths: list) -> dict:
    """mutant id -> the test (pytest node id) that killed it, from earlier results files (the
    lines this script prints); of several, the one of the quickest kill."""
    hints, best = {}, {}
    for path in paths:
        for line in Path(path).read_text(errors="replace").splitlines():
            m = re.match(r"^\[\s*\d+/\d+\]\s+killed\s+(\S+)\s+(\d+) s\s+FAILED "
                         r"(fmu_test/\S.*?)(?: \(hinted\))?$", line)
            if m and int(m.group(2)) < best.get(m.group(1), 1 << 30):
                best[m.group(1)] = int(m.group(2))
                hints[m.group(1)] = m.group(3).strip()
    return hints


def selected(mutants: list, only: str | None) -> list:
    """The mutants of --only (comma-separated ids; SystemExit naming the unknown ones), else
    all."""
    if not only:
        return mutants
    want = set(only.split(","))
    unknown = want - {m.id for m in mutants}
    if unknown:
        raise SystemExit(f"unknown mutant ids: {sorted(unknown)}")
    return [m for m in mutants if m.id in want]


def prepare_copy(root: Path, args, env: dict, make: list, t_start: float, say) -> list:
    """The scratch copy at ``root``, with the suite of --tests-from, importing its own t4ws,
    built, its unmutated suite passed (unless --no-baseline). Returns the test command."""
    copy_repo(root)
    if args.tests_from:
        shutil.rmtree(root / "fmu_test")
        archive = subprocess.run(["git", "archive", args.tests_from, "fmu_test"], cwd=REPO,
                                 check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(root)], input=archive, check=True)
        say(f"the suite of {args.tests_from}")
    tests = test_command(root, args.tests.split(",") if args.tests else None)  # the copy's
    # The venv's t4ws is installed editable from this repository's src/, and
    # t4ws.paths.REPO_ROOT (so the build directory every test loads its FMUs from)
    # follows the package's location: without this the copy's tests would load this
    # repository's FMUs and miss every mutant of the C. PYTHONPATH comes before the
    # venv's .pth entry, so the copy imports its own t4ws.
    env["PYTHONPATH"] = os.pathsep.join(
        [str(root / "src")] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    rc, out = run([str(REPO / ".venv" / "bin" / "python"), "-c",
                   "import t4ws.paths as p; print(p.REPO_ROOT, p.BUILD_DIR)"], root, 60, env)
    if rc != 0 or Path(out.split()[0]).resolve() != root.resolve():
        raise SystemExit(f"the scratch copy does not import its own t4ws: {out.strip()}")
    say(f"the copy's tests load their FMUs from {out.split()[1]}")
    rc, out = run(make, root, 3600, env)
    if rc != 0:
        print(out[-4000:])
        raise SystemExit("the unmutated copy does not build")
    say(f"scratch copy {root} built in {time.time() - t_start:.0f} s")
    say("tests, in this order: " + " ".join(t for t in tests if t.startswith("fmu_test/")
                                            and "::" not in t))
    if not args.no_baseline:
        t0 = time.time()
        rc, out = run(tests, root, args.timeout, env)
        if rc != 0:
            print(out[-6000:])
            raise SystemExit("the unmutated suite fails in the scratch copy: no score")
        say(f"baseline (unmutated) suite passed in {time.time() - t0:.0f} s")
    return tests


def hinted_command(tests: list, node: str) -> list:
    """The test command with only the node id ``node`` to run: the same options (a
    --deselect keeps its argument), no test files."""
    cmd, k = [], 0
    while k < len(tests):
        if tests[k] == "--deselect":
            cmd += tests[k:k + 2]
            k += 2
            continue
        if not tests[k].startswith("fmu_test/"):
            cmd.append(tests[k])
        k += 1
    return cmd + [node]


def try_mutant(m, root: Path, make: list, tests: list, timeout: float, env: dict,
               hint: str | None = None) -> None:
    """Apply ``m`` in the copy, build, run the tests (its hinted killer alone first, when
    given), restore the source: m.result, m.detail, m.seconds."""
    f = root / m.path
    original = f.read_text()
    t0 = time.time()
    f.write_text(original.replace(m.old, m.new, 1))
    try:
        rc, out = run(make, root, 3600, env)
        if rc != 0:
            m.result, m.detail = "stillborn", "does not build: " + first_failure(out)
            return
        if hint:
            rc, out = run(hinted_command(tests, hint), root, timeout, env)
            if rc is not None and rc not in (0, 5) \
                    and first_failure(out).startswith(("FAILED ", "ERROR ")):
                m.result, m.detail = "killed", first_failure(out) + " (hinted)"
                return
        rc, out = run(tests, root, timeout, env)
        if rc is None:
            m.result, m.detail = "killed", f"timeout after {timeout:.0f} s"
        elif rc == 0:
            m.result, m.detail = "SURVIVED", m.note or "(no explanation given)"
        elif rc == 5 or "no tests ran" in out:
            m.result, m.detail = "stillborn", "no tests ran"
        else:
            m.result, m.detail = "killed", first_failure(out)
    finally:
        f.write_text(original)
        os.utime(f, None)   # newer than the mutant's objects: rebuilt next time
        m.seconds = time.time() - t0


def summary(mutants: list, t_start: float, say) -> int:
    """The score and the survivors and stillborn mutants; the exit status (1: a survivor
    without a note)."""
    killed = [m for m in mutants if m.result == "killed"]
    survived = [m for m in mutants if m.result == "SURVIVED"]
    stillborn = [m for m in mutants if m.result == "stillborn"]
    total = len(killed) + len(survived)
    say()
    say(f"mutation score: {len(killed)}/{total} killed = {100.0 * len(killed) / max(total, 1):.1f} %"
        f" ({len(stillborn)} not built, left out); {time.time() - t_start:.0f} s in all")
    for m in survived:
        say(f"  survivor {m.id} ({m.path}): {m.detail}")
    for m in stillborn:
        say(f"  not built {m.id}: {m.detail}")
    return 0 if not survived or all(m.note for m in survived) else 1


def main(argv=None) -> int:
    args = _arguments(argv)
    mutants = selected(parse(LIST.read_text()), args.only)
    bad = stale(mutants, REPO)
    if bad:
        print("STALE mutants (their source text changed; re-anchor them):", *bad, sep="\n  ")
        return 2
    print(f"{len(mutants)} mutants, every anchor found exactly once")
    if args.check:
        return 0

    t_start = time.time()
    scratch = Path(tempfile.mkdtemp(prefix="t4ws-mutants-"))
    root = scratch / "repo"
    root.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("TRACTOR4WS_FMU", "T4WS_FMU_DIR")}
    env["PATH"] = f"{REPO / '.venv' / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    make = ["make", "all", "JOBS=2"]
    lines = []
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))   # run the cleanup below

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    hints = read_hints(args.hint)
    if hints:
        say(f"hints: an earlier killer for {sum(m.id in hints for m in mutants)} of "
            f"{len(mutants)} mutants")
    try:
        tests = prepare_copy(root, args, env, make, t_start, say)
        for n, m in enumerate(mutants, 1):
            try_mutant(m, root, make, tests, args.timeout, env, hints.get(m.id))
            say(f"[{n:2d}/{len(mutants)}] {m.result:9s} {m.id:40s} {m.seconds:5.0f} s  {m.detail}")
        run(make, root, 3600, env)   # leave the copy built as the source is
    finally:
        if args.keep:
            print(f"scratch copy kept: {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)

    status = summary(mutants, t_start, say)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text("\n".join(lines) + "\n")
    return status


if __name__ == "__main__":
    sys.exit(main())
