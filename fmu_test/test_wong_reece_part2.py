"""Wong & Reece 1967 Part II (towed and braked rigid wheels) under wheel.stressModel =
wongReece, wheel.brakedStress = partII, through the RigidWheelSoil FMU, against a public
implementation of Part II (fmu_test/reference/wong_reece_part2_peer.csv and its .md), and the
option's behaviour: Part I's extrapolation stays the default, driven wheels are unaffected.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

from fmu_slave import OK

PEER_CSV = Path(__file__).parent / "reference" / "wong_reece_part2_peer.csv"
OUT = ("sinkage", "entryAngle", "transitionAngle", "tractiveForce", "torque", "thrust",
       "rollingResistance")


def _rows():
    with PEER_CSV.open(newline="") as f:
        return list(csv.DictReader(f))


def _run(wheel, params, **inputs):
    wheel.start(0.0, None, **params)
    assert wheel.set(**inputs) <= OK
    assert wheel.do_step(0.0, 0.1) == OK, wheel.logged()
    return wheel.get(*OUT)[1]


def _params(row, braked):
    return {"soil__cohesion": float(row["c"]), "soil__frictionAngle": float(row["phi"]),
            "soil__n": float(row["n"]), "soil__kc": float(row["kc"]),
            "soil__kphi": float(row["kphi"]), "soil__shearModulus": float(row["K"]),
            "tire__radius": float(row["r"]), "tire__width": float(row["b"]),
            "soil__rutRecovery": 0.5, "wheel__stressModel": 2, "wheel__brakedStress": braked}


def test_peer_has_enough_cases():
    rows = _rows()
    assert len(rows) >= 8 and len({r["soil"] for r in rows}) >= 2
    assert all(float(r["slip"]) < 0 for r in rows)


@pytest.mark.parametrize("k", range(len(_rows())))
def test_part2_matches_the_peer(wheel, k):
    """Drawbar pull within 2 % of W of the peer; sinkage within 1 %, transition angle (the
    angle of maximum stress) within 1e-6 rad."""
    row = _rows()[k]
    W, i = float(row["W"]), float(row["slip"])
    o = _run(wheel, _params(row, 2), normalLoad=W, slip=i, sideSlipAngle=0.0)
    assert o["transitionAngle"] == pytest.approx(float(row["theta0"]), abs=1e-6)
    assert o["sinkage"] == pytest.approx(float(row["sinkage"]), rel=1e-2)
    assert abs(o["tractiveForce"] - float(row["drawbarPull"])) <= 0.02 * W, (
        row["soil"], W, i, o["tractiveForce"], row["drawbarPull"])


def test_part1_extrapolation_differs_from_the_peer(wheel):
    """The default (Part I's theta_m for every slip) is not Part II: on the peer's cases it is
    off by more than 2 % of W somewhere (what the option is for)."""
    worst = 0.0
    for row in _rows():
        wheel.reset()
        W, i = float(row["W"]), float(row["slip"])
        o = _run(wheel, _params(row, 1), normalLoad=W, slip=i, sideSlipAngle=0.0)
        worst = max(worst, abs(o["tractiveForce"] - float(row["drawbarPull"])) / W)
    assert worst > 0.02


def test_part2_leaves_driven_wheels_alone(wheel):
    """wheel.brakedStress acts at i < 0 only: at i >= 0 every output is Part I's, bit for
    bit."""
    row = _rows()[0]
    for i in (0.0, 0.2):
        wheel.reset()
        a = _run(wheel, _params(row, 1), normalLoad=5000.0, slip=i, sideSlipAngle=0.1)
        wheel.reset()
        b = _run(wheel, _params(row, 2), normalLoad=5000.0, slip=i, sideSlipAngle=0.1)
        assert a == b
