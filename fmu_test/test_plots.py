"""The plots show what they say: in the main job's path plot the 4WS PTO end's line is not
hidden under the CG's, every path has start and end markers and time markers; in the system
plot "straight" is not hidden under "straight_raised"; the rolling resistance is plotted with
its sign explained.

Each command line runs in a subprocess whose matplotlib records, at every savefig, what the
figure holds (lines with their colour, width, style, order and markers; texts; legends), so
the test reads the figure the user gets."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path


RECORDER = '''
import json, os
import matplotlib
matplotlib.use("Agg")
from matplotlib.figure import Figure
_save = Figure.savefig
def savefig(self, *args, **kw):
    axes = []
    for ax in self.axes:
        lines = [dict(label=l.get_label(), color=list(matplotlib.colors.to_rgba(l.get_color())),
                      lw=l.get_linewidth(), ls=str(l.get_linestyle()), zorder=l.get_zorder(),
                      marker=str(l.get_marker()), n=len(l.get_xdata()), alpha=l.get_alpha())
                 for l in ax.get_lines()]
        legend = ax.get_legend()
        axes.append(dict(title=ax.get_title(), ylabel=ax.get_ylabel(), lines=lines,
                         texts=[t.get_text() for t in ax.texts],
                         legend=[t.get_text() for t in legend.get_texts()] if legend else []))
    with open(os.environ["T4WS_FIG_DUMP"], "a") as f:
        f.write(json.dumps(dict(suptitle=self._suptitle.get_text() if self._suptitle else "",
                                axes=axes)) + "\\n")
    return _save(self, *args, **kw)
Figure.savefig = savefig
'''


def figures(tmp_path: Path, command: str, *args: str) -> list[dict]:
    site = tmp_path / "site"
    site.mkdir(exist_ok=True)
    (site / "sitecustomize.py").write_text(RECORDER)
    dump = tmp_path / "figures.jsonl"
    env = {**os.environ, "T4WS_FIG_DUMP": str(dump),
           "PYTHONPATH": os.pathsep.join([str(site), *filter(None, [os.environ.get("PYTHONPATH")])])}
    done = subprocess.run([sys.executable, "-m", "t4ws", command, *args], capture_output=True,
                          text=True, timeout=600, cwd=tmp_path, env=env)
    assert done.returncode in (0, 1), done.stdout + done.stderr
    return [json.loads(line) for line in dump.read_text().splitlines()]


def _line(ax: dict, label: str) -> dict:
    found = [l for l in ax["lines"] if l["label"] == label]
    assert found, (label, [l["label"] for l in ax["lines"]])
    return found[0]


def _shows_both(top: dict, under: dict) -> bool:
    """A line drawn over another on the same path leaves the other visible: it is narrower,
    or dashed, or of another colour."""
    return (top["lw"] < under["lw"] - 0.5 or top["ls"] not in ("-", "solid")
            or top["color"] != under["color"])


def _time_labels(texts):
    """The texts of a path plot that label a time mark ("2 s", "4.5 s")."""
    return [t for t in texts if t.endswith(" s") and t.split()[0].replace(".", "").isdigit()]


def test_path_plot_shows_the_4ws_pto_line_and_start_end_time_markers(tmp_path):
    fig = figures(tmp_path, "turn", "--duration", "6", "--out", str(tmp_path / "o"))[-1]
    ax = fig["axes"][0]
    labels = [l["label"] for l in ax["lines"]]
    cg = next(l for l in ax["lines"] if "4WS" in l["label"] and l["label"].endswith(": CG"))
    pto = next(l for l in ax["lines"] if "4WS" in l["label"] and "PTO" in l["label"])
    # the 4WS PTO end runs close to the 4WS CG: its line must be drawn over it, distinguishable
    assert pto["zorder"] > cg["zorder"], labels
    assert pto["color"] != cg["color"], "the PTO line has the CG line's colour: hidden under it"
    assert pto["lw"] < cg["lw"]
    # every other line drawn after the 4WS PTO line leaves it visible too
    for other in ax["lines"]:
        if other["n"] > 10 and other["zorder"] > pto["zorder"]:
            assert _shows_both(other, pto), other
    markers = {l["marker"] for l in ax["lines"]}
    assert {"s", "X"} <= markers, markers           # start and end markers
    legend = " ".join(ax["legend"])
    assert "start" in legend and "end" in legend and "every 2 s" in legend, legend
    assert {"2 s", "4 s", "6 s"} <= set(_time_labels(ax["texts"])), ax["texts"]


def test_system_plot_does_not_hide_straight_under_straight_raised(tmp_path):
    fig = figures(tmp_path, "system", "--masters", "fmpy", "--cases", "straight", "straight_raised",
                  "--duration", "2", "--out", str(tmp_path / "sys"))[-1]
    path_ax = fig["axes"][0]
    straight = _line(path_ax, "straight (fmpy)")
    raised = _line(path_ax, "straight_raised (fmpy)")
    top, under = (raised, straight) if raised["zorder"] >= straight["zorder"] else (straight, raised)
    # drawn in this order on the same straight line: the one on top must leave the other visible
    assert _shows_both(top, under) and top["lw"] < under["lw"], (top, under)


def test_rolling_resistance_is_plotted_with_its_sign_explained(tmp_path):
    fig = figures(tmp_path, "wheel", "--out", str(tmp_path / "w"))[-1]
    ax = fig["axes"][0]
    words = " ".join(ax["legend"] + ax["texts"] + [ax["ylabel"]]).lower()
    assert "rolling resistance" in words
    assert "against" in words and ("negative" in words or "≤ 0" in words), words
