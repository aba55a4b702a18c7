#!/usr/bin/env python3
"""Compare every output of the FMUs of two source trees, bit for bit, on a grid of cases.

A refactor must not move a single result. This script runs the same grid of cases on the
built FMUs of two checkouts (each tree's build/*.fmu and build/fmi3/*.fmu, built by `make`
in that tree) and compares every output at every communication point as the exact bits of
the IEEE double (float.hex), matched by variable name, so a value reference that moved is no
difference but a value that moved is.

    python scripts/compare_trees.py OLD_TREE NEW_TREE          # dump both, compare, exit 0/1
    python scripts/compare_trees.py dump TREE --out a.json     # one tree's results
    python scripts/compare_trees.py diff a.json b.json         # compare two dumps
    python scripts/compare_trees.py diff a.json b.json --rel 1e-9   # within a tolerance

With --rel TOL (diff, or the two-tree form) a series may differ by up to TOL relative: at
every point |new - old| <= TOL * max|old| over that series (its own scale, so a force that
crosses zero is compared against its magnitude, not against the zero). The report names the
series with the largest relative difference; an error that appears or goes, or a series that
changes length, still counts. Without --rel every bit counts.

Each tree is simulated in a child process of its own (the two trees' binaries have the same
names), with the Python interpreter this script runs under (it needs fmpy). Outputs that
exist in only one tree are listed, not counted as differences (a new output is allowed, a
changed one is not); a case that fails in one tree and not in the other is a difference.

The grid: Tractor4WS under every wheel option, both time schemes, reverse, a low shear
modulus, Bekker soil, hitch forces, the equal-torque differential, standstill and 2WS;
RigidWheelSoil on a load x slip x side-slip grid under both stress models, both slip laws
and slip-sinkage; Implement at several hitch speeds. FMI 2.0 and FMI 3.0 FMUs alike.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

DEG = math.pi / 180.0

# (case name, start values, stop time, output interval)
TRACTOR_CASES = [
    ("default", {}, 6.0, 0.05),
    ("twoWheel", {"steeringMode": 1}, 6.0, 0.05),
    ("slipLaw_paper", {"wheel.slipLaw": 2}, 6.0, 0.05),
    ("lyasko", {"wheel.slipSinkage": 2}, 6.0, 0.05),
    ("wongReece", {"wheel.stressModel": 2}, 1.0, 0.05),
    ("wongReece_turn", {"wheel.stressModel": 2, "steeringWheelAngle": -250 * DEG}, 6.0, 0.05),
    ("wongReece_c1c2", {"wheel.stressModel": 2, "wheel.maxStressC1": 0.3,
                        "wheel.maxStressC2": 0.4}, 0.5, 0.05),
    ("consistent", {"solver.scheme": 2}, 4.0, 0.05),
    ("consistent_2WS", {"solver.scheme": 2, "steeringMode": 1}, 3.0, 0.05),
    ("reverse", {"nominalSpeed": -1.0}, 6.0, 0.05),
    ("reverse_2WS", {"nominalSpeed": -0.8, "steeringMode": 1}, 4.0, 0.05),
    ("K_3mm", {"soil.shearModulus": 0.003}, 4.0, 0.05),
    ("bekker", {"soil.sinkageModel": 1}, 4.0, 0.05),
    ("bekker_wongReece", {"soil.sinkageModel": 1, "wheel.stressModel": 2}, 0.5, 0.05),
    ("hitch_pull", {"hitch.forceX": -1500.0, "hitch.forceY": 200.0}, 6.0, 0.05),
    ("equalTorque", {"driveline.differential": 2}, 6.0, 0.05),
    ("equalTorque_hitch", {"driveline.differential": 2, "hitch.forceX": -2500.0}, 4.0, 0.05),
    ("standstill", {"nominalSpeed": 0.0}, 2.0, 0.05),
    ("standstill_pull", {"nominalSpeed": 0.0, "hitch.forceX": -3000.0}, 2.0, 0.05),
    ("fast_tight", {"nominalSpeed": 2.0, "steeringWheelAngle": -450 * DEG}, 5.0, 0.05),
    ("straight", {"steeringWheelAngle": 0.0}, 4.0, 0.05),
    ("heavy_cg", {"vehicle.mass": 3000.0, "vehicle.cgRatio": 0.6,
                  "vehicle.cgHeight": 0.9}, 4.0, 0.05),
    ("phase_change", {"steering.phaseChangeAngle": 250 * DEG,
                      "steeringWheelAngle": -300 * DEG}, 4.0, 0.05),
    ("large_step", {"solver.stepSize": 0.05}, 6.0, 0.1),
]

RIGID_GRID = [(load, slip, alpha)
              for load in (1500.0, 5000.0, 12000.0)
              for slip in (-0.9, -0.3, -0.02, 0.0, 0.05, 0.3, 0.9)
              for alpha in (0.0, 10 * DEG, 40 * DEG)]
RIGID_OPTIONS = [
    ("paper", {}),
    ("slipLaw_paper", {"wheel.slipLaw": 2}),
    ("wongReece", {"wheel.stressModel": 2}),
    ("lyasko", {"wheel.slipSinkage": 2}),
    ("bekker", {"soil.sinkageModel": 1}),
]

IMPLEMENT_CASES = [
    ("default", {"hitch.velocityX": 1.0}, 1.0, 0.1),
    ("fast", {"hitch.velocityX": 3.5, "hitch.velocityY": 0.4}, 1.0, 0.1),
    ("slow", {"hitch.velocityX": 0.01}, 1.0, 0.1),
    ("reverse", {"hitch.velocityX": -0.5}, 1.0, 0.1),
    ("lifted", {"hitch.velocityX": 1.0, "draft.engaged": False}, 1.0, 0.1),
]


def _cases(model):
    if model == "Tractor4WS":
        return TRACTOR_CASES
    if model == "RigidWheelSoil":
        out = []
        for oname, opts in RIGID_OPTIONS:
            for load, slip, alpha in RIGID_GRID:
                values = dict(opts, normalLoad=load, slip=slip, sideSlipAngle=alpha)
                out.append((f"{oname}_W{load:g}_i{slip:g}_a{alpha / DEG:g}", values, 0.1, 0.1))
        return out
    if model == "Implement":
        return IMPLEMENT_CASES
    return [("default", {}, 1.0, 0.1)]


def _hex_list(values):
    return [float(v).hex() for v in values]


def _tree_fmus(tree):
    """[(FMI version label, path)] of the FMUs a tree built (the container is left out)."""
    fmus = []
    for sub, label in (("build", "fmi2"), (os.path.join("build", "fmi3"), "fmi3")):
        d = os.path.join(tree, sub)
        if os.path.isdir(d):
            fmus += [(label, os.path.join(d, f)) for f in sorted(os.listdir(d))
                     if f.endswith(".fmu") and f != "TractorImplement.fmu"]
    if not fmus:
        raise SystemExit(f"error: no FMUs in {tree}/build (run make there first)")
    return fmus


def _run_case(path, outputs, values, stop, dt):
    """{var: [hex]} of one case (time included), or {"error": text} when it failed."""
    from fmpy import simulate_fmu
    try:
        res = simulate_fmu(path, start_values=values, stop_time=stop, output_interval=dt,
                           output=outputs, validate=False, logger=lambda *args: None)
    except Exception as exc:   # a failing case is a result too
        return {"error": f"{type(exc).__name__}: {exc}"}
    entry = {"time": _hex_list(res["time"])}
    for name in outputs:
        entry[name] = _hex_list(res[name])
    return entry


def dump_tree(tree):
    """Simulate every case on every FMU of tree; {fmu label: {case: {var: [hex]}}}."""
    from fmpy import read_model_description
    results = {}
    for label, path in _tree_fmus(tree):
        md = read_model_description(path)
        model = md.coSimulation.modelIdentifier
        outputs = [v.name for v in md.modelVariables if v.causality == "output"]
        names = {v.name for v in md.modelVariables}
        results[f"{label}/{model}"] = {
            case: _run_case(path, outputs, {k: v for k, v in values.items() if k in names},
                            stop, dt)
            for case, values, stop, dt in _cases(model)}
    return results


def _first_difference(xs, ys):
    """(index, old value, new value) of the first point where two hex series differ."""
    k = next((j for j, (x, y) in enumerate(zip(xs, ys)) if x != y), min(len(xs), len(ys)))
    old = float.fromhex(xs[k]) if k < len(xs) else None
    new = float.fromhex(ys[k]) if k < len(ys) else None
    return k, old, new


def _diff_case(where, ca, cb, lines, max_report, count):
    """Compare one case of two dumps; returns the running count of differing series."""
    if ca is None or cb is None:
        lines.append(f"{where}: case only in one tree")
        return count + 1
    if "error" in ca or "error" in cb:
        if ca.get("error") != cb.get("error"):
            lines.append(f"{where}: {ca.get('error', 'ok')} -> {cb.get('error', 'ok')}")
            return count + 1
        return count
    for var in sorted(set(ca) & set(cb)):
        if ca[var] != cb[var]:
            count += 1
            if count <= max_report:
                k, old, new = _first_difference(ca[var], cb[var])
                lines.append(f"{where} {var}: first differs at point {k}: {old!r} -> {new!r}")
    return count


def _series_rel(xs, ys):
    """max |y - x| / max|x| of two hex series of one length (0 when both are all zero; inf
    when a value turns non-finite or the scale is 0 but a value moved)."""
    old = [float.fromhex(v) for v in xs]
    new = [float.fromhex(v) for v in ys]
    scale = max((abs(v) for v in old), default=0.0)
    worst = 0.0
    for x, y in zip(old, new):
        if x == y or (x != x and y != y):
            continue
        d = abs(y - x)
        if not math.isfinite(d):
            return math.inf
        worst = max(worst, d / scale if scale > 0.0 else math.inf)
    return worst


def rel_diff(a, b, tol, max_report=20):
    """Differences beyond the relative tolerance tol: (count of series beyond it, report lines,
    (largest relative difference, where))."""
    lines, count, worst = [], 0, (0.0, "")
    for fmu in sorted(set(a) & set(b)):
        for case in sorted(set(a[fmu]) | set(b[fmu])):
            ca, cb = a[fmu].get(case), b[fmu].get(case)
            where = f"{fmu} {case}"
            if ca is None or cb is None or ("error" in ca) != ("error" in cb):
                count += 1
                lines.append(f"{where}: case only in one tree or failing in one")
                continue
            if "error" in ca:
                continue
            for var in sorted(set(ca) & set(cb)):
                if len(ca[var]) != len(cb[var]):
                    count += 1
                    lines.append(f"{where} {var}: {len(ca[var])} -> {len(cb[var])} points")
                    continue
                r = _series_rel(ca[var], cb[var])
                if r > worst[0]:
                    worst = (r, f"{where} {var}")
                if r > tol:
                    count += 1
                    if count <= max_report:
                        lines.append(f"{where} {var}: relative difference {r:.3g} > {tol:g}")
    for fmu in sorted(set(a) ^ set(b)):
        lines.append(f"{fmu}: only in {'the new' if fmu in b else 'the old'} tree")
    return count, lines, worst


def diff(a, b, max_report=20):
    """Differences between two dumps: (count of differing series, report lines). Outputs
    that only one tree has are listed in the lines but not counted."""
    lines, count = [], 0
    for fmu in sorted(set(a) | set(b)):
        if fmu not in a or fmu not in b:
            lines.append(f"{fmu}: only in {'the new' if fmu in b else 'the old'} tree")
            continue
        only_old, only_new = set(), set()
        for case in sorted(set(a[fmu]) | set(b[fmu])):
            ca, cb = a[fmu].get(case), b[fmu].get(case)
            count = _diff_case(f"{fmu} {case}", ca, cb, lines, max_report, count)
            if ca and cb and "error" not in ca and "error" not in cb:
                only_old |= set(ca) - set(cb)
                only_new |= set(cb) - set(ca)
        if only_old:
            lines.append(f"{fmu}: outputs only in the old tree: {', '.join(sorted(only_old))}")
        if only_new:
            lines.append(f"{fmu}: outputs only in the new tree: {', '.join(sorted(only_new))}")
    return count, lines


def _summary(d):
    series = sum(len(c) - 1 for f in d.values() for c in f.values() if "error" not in c)
    cases = sum(len(f) for f in d.values())
    return f"{len(d)} FMUs, {cases} cases, {series} output series"


def _dump_in_child(tree, out):
    subprocess.run([sys.executable, os.path.abspath(__file__), "dump", tree, "--out", out],
                   check=True)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "dump":
        p = argparse.ArgumentParser(prog="compare_trees.py dump")
        p.add_argument("tree")
        p.add_argument("--out", required=True)
        args = p.parse_args(argv[1:])
        with open(args.out, "w") as f:
            json.dump(dump_tree(args.tree), f)
        return 0
    if argv and argv[0] == "diff":
        p = argparse.ArgumentParser(prog="compare_trees.py diff")
        p.add_argument("old")
        p.add_argument("new")
        p.add_argument("--rel", type=float, default=None,
                       help="relative tolerance per series (default: bit for bit)")
        args = p.parse_args(argv[1:])
        with open(args.old) as f:
            a = json.load(f)
        with open(args.new) as f:
            b = json.load(f)
    else:
        p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
        p.add_argument("old_tree")
        p.add_argument("new_tree")
        p.add_argument("--keep", help="folder to keep the two dumps in (old.json, new.json)")
        p.add_argument("--rel", type=float, default=None,
                       help="relative tolerance per series (default: bit for bit)")
        args = p.parse_args(argv)
        tmp = args.keep or tempfile.mkdtemp(prefix="compare_trees_")
        os.makedirs(tmp, exist_ok=True)
        _dump_in_child(args.old_tree, os.path.join(tmp, "old.json"))
        _dump_in_child(args.new_tree, os.path.join(tmp, "new.json"))
        with open(os.path.join(tmp, "old.json")) as f:
            a = json.load(f)
        with open(os.path.join(tmp, "new.json")) as f:
            b = json.load(f)
    if args.rel is not None:
        count, lines, (worst, where) = rel_diff(a, b, args.rel)
        for line in lines:
            print(line)
        print(f"old: {_summary(a)}; new: {_summary(b)}")
        print(f"largest relative difference {worst:.3g}" + (f" ({where})" if where else ""))
        print(f"within {args.rel:g} relative" if count == 0
              else f"{count} output series beyond {args.rel:g} relative")
        return 0 if count == 0 else 1
    count, lines = diff(a, b)
    for line in lines:
        print(line)
    print(f"old: {_summary(a)}; new: {_summary(b)}")
    print("bitwise identical" if count == 0 else f"{count} output series differ")
    return 0 if count == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
