"""scripts/compare_trees.py, the refactor check: two dumps of the same results compare equal,
a single flipped bit in one output at one point is a difference (named with its point and
values), a new output is listed but not counted, and a case that fails in only one tree counts."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "compare_trees.py"


def dump(speeds, extra=None, error=None):
    case = {"error": error} if error else {"time": [0.0.hex(), 0.1.hex()],
                                           "speed": [v.hex() for v in speeds]}
    if extra and not error:
        case.update(extra)
    return {"fmi2/Tractor4WS": {"default": case}}


def run_diff(tmp_path, old, new):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps(old))
    b.write_text(json.dumps(new))
    return subprocess.run([sys.executable, str(SCRIPT), "diff", str(a), str(b)],
                          capture_output=True, text=True)


def test_equal_dumps_are_bitwise_identical(tmp_path):
    r = run_diff(tmp_path, dump([1.0, 0.9]), dump([1.0, 0.9]))
    assert r.returncode == 0, r.stdout
    assert r.stdout.strip().endswith("bitwise identical")


def test_one_flipped_bit_is_a_difference(tmp_path):
    nudged = float.fromhex("0x1.cccccccccccccp-1")   # 0.9 = 0x1.ccccccccccccdp-1, last bit off
    assert nudged != 0.9 and abs(nudged - 0.9) < 1e-15
    r = run_diff(tmp_path, dump([1.0, 0.9]), dump([1.0, nudged]))
    assert r.returncode == 1
    assert "speed: first differs at point 1" in r.stdout
    assert "1 output series differ" in r.stdout


def test_a_new_output_is_listed_not_counted(tmp_path):
    r = run_diff(tmp_path, dump([1.0, 0.9]),
                 dump([1.0, 0.9], extra={"tire.fl.deflection": [0.0.hex(), 0.0.hex()]}))
    assert r.returncode == 0, r.stdout
    assert "outputs only in the new tree: tire.fl.deflection" in r.stdout


def test_a_case_failing_in_one_tree_counts(tmp_path):
    r = run_diff(tmp_path, dump([1.0, 0.9]), dump([], error="FMICallException: doStep"))
    assert r.returncode == 1
    assert "-> FMICallException: doStep" in r.stdout


def run_rel(tmp_path, old, new, tol):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps(old))
    b.write_text(json.dumps(new))
    return subprocess.run([sys.executable, str(SCRIPT), "diff", str(a), str(b), "--rel", str(tol)],
                          capture_output=True, text=True)


def test_rel_passes_a_change_within_the_tolerance(tmp_path):
    r = run_rel(tmp_path, dump([1.0, 0.9]), dump([1.0, 0.9 * (1 + 4e-10)]), 1e-9)
    assert r.returncode == 0, r.stdout
    assert "within 1e-09 relative" in r.stdout
    assert "largest relative difference 3.6e-10 (fmi2/Tractor4WS default speed)" in r.stdout


def test_rel_fails_a_change_beyond_the_tolerance(tmp_path):
    r = run_rel(tmp_path, dump([1.0, 0.9]), dump([1.0, 0.9 * (1 + 3e-9)]), 1e-9)
    assert r.returncode == 1
    assert "speed: relative difference 2.7e-09 > 1e-09" in r.stdout


def test_rel_scale_is_the_series_largest_value(tmp_path):
    # a value near zero in a series of magnitude 1 may move by 1e-10 absolute
    r = run_rel(tmp_path, dump([1.0, 1e-12]), dump([1.0, 1e-10]), 1e-9)
    assert r.returncode == 0, r.stdout
    r = run_rel(tmp_path, dump([1.0, 1e-12]), dump([1.0, 1e-8]), 1e-9)
    assert r.returncode == 1


def test_rel_still_counts_errors_and_nan(tmp_path):
    r = run_rel(tmp_path, dump([1.0, 0.9]), dump([], error="FMICallException: doStep"), 1e-9)
    assert r.returncode == 1
    r = run_rel(tmp_path, dump([1.0, 0.9]), dump([1.0, float("nan")]), 1e-9)
    assert r.returncode == 1
