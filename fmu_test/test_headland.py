"""The headland scenario: Tractor4WS + Implement + Driver coupled by the fmpy master
(t4ws.headland, the command line t4ws-headland; docs/headland.md).

- a turn completes, on the default soil and on a soft one, U-turn and three-point turn;
- on a firm soil at a walking pace (0.5 m/s) the U-turn's headland width is the kinematic
  (Ackermann) geometry's, computed independently in closed form
  (headland.kinematic_uturn_width), within 0.3 m (the steering rate and the slips make the
  real turn a little wider, never narrower than 5 cm below);
- the ordering of the findings: 4WS in opposite phase needs less headland and less time than
  2WS, and 2WS less than 4WS kept in phase (phaseChangeAngle beyond the lock);
- the implement is raised in the headland: its draft is 0 there and back on the next pass;
- fmpy's master and libcosim agree bit for bit on the system (systems/HeadlandTurn);
- the command line writes its CSV (one row per turn, the headland width in m), PNG and GIF,
  and refuses a bad option with a message naming it.
"""
from __future__ import annotations

import csv
import math
import subprocess
import sys

import numpy as np
import pytest

from fmu_slave import Slave
from t4ws import headland, headland_turn

KINEMATIC_TOLERANCE = 0.3   # m


@pytest.mark.parametrize("mode", ["2WS", "4WS"])
def test_u_turn_on_firm_soil_at_walking_pace_is_the_kinematic_one(mode):
    r = headland_turn(soil=headland.FIRM_SOIL, mode=mode, speed=0.5)
    assert r.completed, r.why
    assert -0.05 <= r.headland_width - r.kinematic_width <= KINEMATIC_TOLERANCE, \
        (r.headland_width, r.kinematic_width)


def test_kinematic_width_is_the_closed_form_geometry():
    """The 2WS omega loop: centre X0 + a, a = sqrt(4R^2 - (w/2 + R)^2); the turning centre of
    2WS on the rear axle line, y_c = R_rear; the farthest corner is the front outer tire's."""
    geom = dict(headland.TRACTOR_DEFAULTS)
    out = headland.outline_points({}, 1.5, 2.0)
    R = 3.0
    lr = 0.55 * 1.7
    y_c = math.sqrt(R ** 2 - lr ** 2)                       # the CG's radius about (−l_r, y_c)
    xf, yf = 0.45 * 1.7 + 0.4, -(1.1 + 0.2) / 2             # the right front tire's outer edge
    reach = math.hypot(xf + lr, yf - y_c)
    a = math.sqrt(4 * R ** 2 - (0.75 + R) ** 2)
    want = 3.0 + 2.0 + a + reach - 3.0
    got = headland.kinematic_uturn_width(geom, 1, R, 1.5, 3.0, 2.0, out)
    assert got == pytest.approx(want, rel=1e-9)


@pytest.mark.parametrize("manoeuvre", ["uTurn", "threePoint"])
@pytest.mark.parametrize("soil", [None, "clayey_soil_55"])
def test_turn_completes(manoeuvre, soil):
    r = headland_turn(soil=soil, mode="4WS", manoeuvre=manoeuvre, speed=1.0)
    assert r.completed, r.why
    assert abs(r.entry_lateral_error) < 0.1 and abs(r.entry_heading_error) < math.radians(3)
    assert 0.0 < r.peak_slip < 1.0
    if manoeuvre == "threePoint":     # the reverse leg was driven
        assert np.min(r.series["tractor.speed"]) < -0.3
        assert np.min(r.series["driver.nominalSpeed"]) < 0.0


def test_findings_ordering():
    """Headland width and time: 4WS opposite phase < 2WS < 4WS in phase (U-turn, the default
    soil, 1 m/s); the three-point turn needs less headland than the U-turn (width 1.5 m)."""
    opp = headland_turn(mode="4WS")
    two = headland_turn(mode="2WS")
    inp = headland_turn(mode="4WS", tractor={"steering.phaseChangeAngle": math.radians(500.0)})
    for r in (opp, two, inp):
        assert r.completed, r.why
    assert opp.headland_width < two.headland_width < inp.headland_width
    assert opp.turn_time < two.turn_time < inp.turn_time
    tp = headland_turn(mode="2WS", manoeuvre="threePoint")
    assert tp.completed and tp.headland_width < two.headland_width - 2.0


def test_implement_raised_in_the_headland():
    r = headland_turn(mode="4WS")
    s = r.series
    draft, low = s["implement.draft"], s["driver.implement.lowered"]
    # the implement sees the command one communication step later (Jacobi)
    assert np.all(draft[1:][low[:-1] == 0.0] == 0.0) and np.any(low == 0.0)
    assert draft[0] > 500.0 and draft[-1] > 100.0     # working on both passes
    # raised while any of it is past the field edge (the implement's rear corners)
    back = headland.world_corners(s, r.outline["implement"])[:, 2:, 0].max(axis=1)
    assert np.all(low[back > r.edge + 0.2] < 1.0)


def test_command_line_writes_csv_png_gif(tmp_path):
    out = tmp_path / "hl"
    done = subprocess.run([sys.executable, "-m", "t4ws", "headland", "--soil", "dry_sand",
                           "--mode", "4WS", "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    with (out / "headland.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1 and rows[0]["soil"] == "dry_sand" and rows[0]["mode"] == "4WS"
    assert 5.0 < float(rows[0]["headland width [m]"]) < 12.0
    assert rows[0]["completed"] == "True"
    assert (out / "headland.png").read_bytes()[:4] == b"\x89PNG"
    assert (out / "headland_4WS_uTurn.gif").read_bytes()[:3] == b"GIF"


@pytest.mark.parametrize("args,words", [
    (["--soil", "no_such_soil"], ["--soil", "no_such_soil", "dry_sand"]),
    (["--width", "0.01"], ["--width", "0.01", "[0.1, 50] m"]),
    (["--speed", "20"], ["--speed", "20", "m/s"]),
])
def test_command_line_refuses_bad_options(tmp_path, args, words):
    done = subprocess.run([sys.executable, "-m", "t4ws", "headland", "--out", str(tmp_path),
                           *args], capture_output=True, text=True)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    for w in words:
        assert w in done.stderr


@pytest.mark.parametrize("manoeuvre,steps", [("uTurn", 300), ("threePoint", 500)])
def test_fmpy_and_libcosim_agree_bit_for_bit(manoeuvre, steps):
    """The headland system (systems/HeadlandTurn/OspSystemStructure.xml) under libcosim and
    the package's fmpy master: the same numbers to the last bit, through the loop and (the
    three-point turn) the shuttle."""
    a = headland.run_fmpy(steps, manoeuvre=manoeuvre)
    b = headland.run_libcosim(steps, manoeuvre=manoeuvre)
    off = int(np.argmin(np.abs(a["time"] - b["time"][0])))
    assert len(b["time"]) == steps
    assert np.allclose(a["time"][off:off + steps], b["time"], rtol=1e-12, atol=0.0)
    for k in b:
        if k != "time":   # libcosim's clock is nanoseconds times 1e-9, the master's / 1e9
            assert np.array_equal(a[k][off:off + steps], b[k]), k
    if manoeuvre == "threePoint":
        assert np.min(b["tractor.speed"]) < -0.3      # the reverse leg is inside the run


def test_implement_lowered_input_scales_the_draft():
    """The Implement's input `lowered`: 1 (its default) the D497 draft at draft.depth, 0 none,
    between the draft at that fraction of the depth (D497's draft is linear in the depth)."""
    drafts = {}
    for lowered in (1.0, 0.5, 0.0):
        s = Slave(headland.paths.ensure_built("Implement"))
        s.start(hitch__velocityX=1.0, lowered=lowered)
        s.do_step(0.0, 0.01)
        drafts[lowered] = s.get("draft")[1]["draft"]
        s.free()
    assert drafts[1.0] == pytest.approx(766.5, rel=1e-12)      # the XML's stated default
    assert drafts[0.5] == pytest.approx(0.5 * drafts[1.0], rel=1e-12)
    assert drafts[0.0] == 0.0
