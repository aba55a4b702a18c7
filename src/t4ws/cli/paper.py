"""Reproduce the simulations of section 5 of Itoh, Oida & Yamazaki (1999) with Tractor4WS.

Figures (PNG + CSV into --out, 2WS and 4WS side by side):

  fig11a  steady side slip beta and yaw rate omega vs steering wheel angle
          -50 ... -450 deg (step 50) at 1, 2, 3 m/s                     (paper 5.1)
  fig11b  the same vs forward speed 0.5 ... 3.0 m/s (step 0.5) at
          -150, -250, -350, -450 deg                                      (paper 5.2)
  fig11c  the same vs CG location ratio l_f/L 0.3 ... 0.8 at 1.5 m/s
          and the four angles                                             (paper 5.3)
  fig12   paths of the CG and the PTO shaft end over one full circle at
          -100 and -450 deg, 3.0 m/s                                      (paper 5.4)

Sections 3.3 and 4 (the right front and rear tires of steady turns; a negative steering
wheel angle is a left turn, so the right tires are the outside ones there and the inside
ones for a positive angle; the three speeds are the paper's 3rd, 5th and 7th gears):

  fig5    normal loads and thrusts of the right tires against the soil shear
          deformation modulus K (0.3 cm, the measured value, ... 5 cm), 4WS
          left turns                                                      (paper 3.3)
  fig6    normal loads of the right tires vs steering wheel angle
          -450 ... +450 deg at 0.41, 0.91, 1.92 m/s, 2WS and 4WS          (paper 4.1)
  fig7    rolling resistances, the same cases                            (paper 4.2)
  fig8    lateral forces and side slip angles, the same cases            (paper 4.3)
  fig9    thrusts and slips, the same cases                              (paper 4.4)
  fig10   turning radius of the CG, the same cases                       (paper 4.5)

Cases that reach no steady state (wheel lift-off, slip saturated, not settled,
simulation error) are listed in the CSV with their reason and left out of the
curves (a gap, and an x at the bottom of the axes where they would be).

    t4ws-paper all --out out/paper --workers 2
    t4ws-paper fig11a fig12 --scheduler tcp://host:8786
    t4ws-paper fig5 fig6 fig10 --out out/paper
"""
from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from .. import paths
from ..simulate import full_circle_duration, simulate_turn, steady_turn
from ..style import MODE_COLOUR
from ..sweep import CaseError, run_sweep, write_table
from . import common

MODES = ("twoWheel", "fourWheel")
MODE_LABEL = {"twoWheel": "2WS", "fourWheel": "4WS"}
ANGLES_11A = [-50.0 * k for k in range(1, 10)]          # -50 ... -450
SPEEDS_11A = [1.0, 2.0, 3.0]
SPEEDS_11B = [0.5 * k for k in range(1, 7)]             # 0.5 ... 3.0
ANGLES_11BC = [-150.0, -250.0, -350.0, -450.0]
CG_RATIOS_11C = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
SPEED_11C = 1.5
ANGLES_12 = [-100.0, -450.0]
SPEED_12 = 3.0
#: Sections 3.3-4: the paper's 3rd, 5th and 7th gears (m/s), steering wheel -450 ... +450 deg
GEAR_SPEEDS = {0.41: "3rd", 0.91: "5th", 1.92: "7th"}
ANGLES_6_10 = [a for a in range(-450, 451, 50) if a != 0]      # deg, left and right turns
#: Fig. 5: K in m (0.003 m is the paper's measured value, 0.035 m the one it adopted)
SHEAR_MODULI_5 = [0.003, 0.005, 0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.05]
#: Fig. 5 cases (4WS left turns): (steering wheel angle deg, speed m/s); the caption
#: names -350 deg / 0.91 m/s, the others cover the small-angle and fast ends.
CASES_5 = [(-150.0, 0.41), (-150.0, 0.91), (-350.0, 0.41), (-350.0, 0.91), (-350.0, 1.92),
           (-450.0, 1.92)]
#: Per-tire quantities of Figs. 6-9: figure -> [(quantity, axis label, scale to plot units)]
TIRE_FIGURES = {
    "fig6": [("normalLoad", "normal load (kN)", 1e-3)],
    "fig7": [("rollingResistance", "rolling resistance (kN; < 0: against the travel)", 1e-3)],
    "fig8": [("lateralForce", "lateral force (kN)", 1e-3),
             ("sideSlipAngle", "side slip angle of the tire (deg)", 180.0 / math.pi)],
    "fig9": [("thrust", "thrust (kN)", 1e-3), ("slip", "slip", 1.0)],
}
TIRE_TITLES = {
    "fig6": "Fig. 6: normal loads of the right tires",
    "fig7": "Fig. 7: rolling resistances of the right tires",
    "fig8": "Fig. 8: lateral forces and side slip angles of the right tires",
    "fig9": "Fig. 9: thrusts and slips of the right tires",
}
RIGHT_TIRES = (("fr", "front right"), ("rr", "rear right"))

#: Compact columns of the figures' CSVs (the full steady-state row follows them).
SUMMARY = ["figure", "mode", "steering_wheel_deg", "speed", "vehicle.cgRatio", "V", "beta_deg",
           "omega_deg_s", "radius", "reached", "reason", "settled", "max_dV", "max_dbeta",
           "max_domega", "equalTorqueFallback", "wheelLiftOff", "slipSaturated"]


def _product(mode_values, outer, inner, make) -> list[dict]:
    return [make(mode, o, i) for mode in mode_values for o in outer for i in inner]


#: case set -> its cases (without the duration)
_CASE_SETS = {
    "fig11a": lambda: _product(MODES, SPEEDS_11A, ANGLES_11A,
                               lambda m, v, a: dict(mode=m, speed=v, steering_wheel_deg=a)),
    "fig11b": lambda: _product(MODES, ANGLES_11BC, SPEEDS_11B,
                               lambda m, a, v: dict(mode=m, speed=v, steering_wheel_deg=a)),
    "fig11c": lambda: _product(MODES, ANGLES_11BC, CG_RATIOS_11C,
                               lambda m, a, cg: {"mode": m, "speed": SPEED_11C,
                                                 "steering_wheel_deg": a, "vehicle.cgRatio": cg}),
    "fig5": lambda: _product(["fourWheel"], CASES_5, SHEAR_MODULI_5,
                             lambda m, av, k: {"mode": m, "speed": av[1], "steering_wheel_deg": av[0],
                                               "soil.shearModulus": k}),
    "grid6_10": lambda: _product(MODES, GEAR_SPEEDS, ANGLES_6_10,
                                 lambda m, v, a: dict(mode=m, speed=v, steering_wheel_deg=float(a))),
}


def figure_cases(figure: str, duration: float) -> list[dict]:
    """The steady-turn cases of one case set (fig11a-c, fig5, grid6_10)."""
    if figure not in _CASE_SETS:
        raise ValueError(figure)
    return [{**c, "duration": duration} for c in _CASE_SETS[figure]()]


#: Figures whose cases come from one sweep: figure -> name of its case set in figure_cases
FIGURES = ["fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "fig11a", "fig11b", "fig11c", "fig12"]
SWEEP_OF = {"fig11a": "fig11a", "fig11b": "fig11b", "fig11c": "fig11c", "fig5": "fig5",
            **{f: "grid6_10" for f in ("fig6", "fig7", "fig8", "fig9", "fig10")}}


def summary_rows(figure: str, rows: list[dict]) -> list[dict]:
    out = []
    for r in rows:
        row = {"figure": figure, **r}
        out.append({k: row.get(k) for k in SUMMARY} | {k: v for k, v in row.items() if k not in SUMMARY})
    return out


# --------------------------------------------------------------------------- plots

def _num(row: dict, key: str) -> float:
    value = row.get(key)
    return float(value) if isinstance(value, (int, float)) else math.nan


def _plot_series(ax, x, y, ok, label, style):
    y = np.where(ok, y, np.nan)
    line, = ax.plot(x, y, style, label=label)
    bad = ~ok
    if bad.any():
        # where a case had no steady state: an x on the bottom edge, not a number
        ax.plot(np.asarray(x)[bad], np.zeros(bad.sum()), "x", color=line.get_color(), ms=7,
                clip_on=False, transform=ax.get_xaxis_transform())


#: Fig. 11 a-c: (x key, series key, series, x label, series label, title)
FIG11_AXES = {
    "fig11a": ("steering_wheel_deg", "speed", SPEEDS_11A, "steering wheel angle θsw (deg)",
               lambda s: f"{s:g} m/s", "Fig. 11(a): effect of the steering wheel angle"),
    "fig11b": ("speed", "steering_wheel_deg", ANGLES_11BC, "forward speed (m/s)",
               lambda s: f"{s:g}°", "Fig. 11(b): effect of the forward speed"),
    "fig11c": ("vehicle.cgRatio", "steering_wheel_deg", ANGLES_11BC, "location of the CG  l_f / L",
               lambda s: f"{s:g}°", f"Fig. 11(c): effect of the CG location ({SPEED_11C:g} m/s)"),
}


def _fig11_series(axes, col: int, mode: str, rows, xkey, skey, series, slabel) -> None:
    styles = ["o-", "s-", "^-", "D-"]
    for k, s in enumerate(series):
        sel = sorted((r for r in rows if r["mode"] == mode and r[skey] == s), key=lambda r: r[xkey])
        x = np.array([r[xkey] for r in sel], dtype=float)
        ok = np.array([bool(r.get("reached")) for r in sel])
        _plot_series(axes[0, col], x, np.array([_num(r, "beta_deg") for r in sel]), ok, slabel(s),
                     styles[k % 4])
        _plot_series(axes[1, col], x, np.array([_num(r, "omega_deg_s") for r in sel]), ok, slabel(s),
                     styles[k % 4])


def plot_figure11(figure: str, rows: list[dict], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xkey, skey, series, xlabel, slabel, title = FIG11_AXES[figure]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True, sharey="row")
    for col, mode in enumerate(MODES):
        _fig11_series(axes, col, mode, rows, xkey, skey, series, slabel)
        axes[0, col].set_title(MODE_LABEL[mode])
        axes[1, col].set_xlabel(xlabel)
        for ax in axes[:, col]:
            ax.grid(True, alpha=0.3)
            ax.axhline(0.0, color="k", lw=0.6)
    axes[0, 0].set_ylabel("side slip angle β of the CG (deg)")
    axes[1, 0].set_ylabel("yaw rate ω (deg/s)")
    axes[0, 1].legend(loc="best", fontsize=8)
    if figure == "fig11a":
        axes[0, 0].invert_xaxis()  # the paper's axis runs from -50 to -450
    n_bad = sum(1 for r in rows if not r.get("reached"))
    fig.suptitle(title + (f"   (x: {n_bad} case(s) without steady state, see CSV)" if n_bad else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def markdown_table(figure: str, rows: list[dict]) -> str:
    """beta / omega of one figure as a markdown table: x down, (mode, series) across."""
    if figure == "fig11a":
        xkey, skey, series, xname, sfmt = "steering_wheel_deg", "speed", SPEEDS_11A, "θsw (deg)", "{:g} m/s"
    elif figure == "fig11b":
        xkey, skey, series, xname, sfmt = "speed", "steering_wheel_deg", ANGLES_11BC, "v (m/s)", "{:g}°"
    else:
        xkey, skey, series, xname, sfmt = "vehicle.cgRatio", "steering_wheel_deg", ANGLES_11BC, "l_f/L", "{:g}°"
    xs = sorted({r[xkey] for r in rows}, key=abs)
    by = {(r["mode"], r[skey], r[xkey]): r for r in rows}
    lines = []
    for key, unit in (("beta_deg", "β (deg)"), ("omega_deg_s", "ω (deg/s)")):
        head = [f"{unit} / {xname}"] + [f"{MODE_LABEL[m]} {sfmt.format(s)}" for m in MODES for s in series]
        lines += ["| " + " | ".join(head) + " |", "|" + "---:|" * len(head)]
        for x in xs:
            cells = [f"{x:g}"]
            for m in MODES:
                for s in series:
                    r = by.get((m, s, x))
                    cells.append(f"{r[key]:.2f}" if r and r.get("reached") else
                                 (f"— ({r['reason']})" if r else ""))
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


# --------------------------------------------------------------------------- figs 5-10

_SPEED_STYLE = {0.41: "o-", 0.91: "s--", 1.92: "^:"}


def _speed_label(v: float) -> str:
    return f"{v:g} m/s ({GEAR_SPEEDS.get(v, '?')} gear)"


def _select(rows, **match):
    sel = [r for r in rows if all(r.get(k) == v for k, v in match.items())]
    sel.sort(key=lambda r: r["steering_wheel_deg"])
    return sel


def _series(sel, key, scale=1.0):
    ok = np.array([bool(r.get("reached")) for r in sel])
    y = np.array([_num(r, key) * scale for r in sel])
    return ok, y


def plot_fig5(rows: list[dict], path: Path) -> None:
    """Normal loads and thrusts of the right tires against K, one line per case."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True)
    styles = ["o-", "s-", "^-", "D-", "v-", "P-"]
    for k, (angle, v) in enumerate(CASES_5):
        sel = [r for r in rows if r["steering_wheel_deg"] == angle and r["speed"] == v]
        sel.sort(key=lambda r: r["soil.shearModulus"])
        x = np.array([100.0 * r["soil.shearModulus"] for r in sel])
        for col, (w, wname) in enumerate(RIGHT_TIRES):
            for row_, (q, qlabel) in enumerate((("normalLoad", "normal load (kN)"),
                                                ("thrust", "thrust (kN)"))):
                ok, y = _series(sel, f"tire.{w}.{q}", 1e-3)
                _plot_series(axes[row_, col], x, y, ok, f"θsw {angle:g}°, {v:g} m/s",
                             styles[k % len(styles)])
                axes[row_, col].set_ylabel(qlabel)
            axes[0, col].set_title(f"4WS, {wname} tire (outside, left turns)")
            axes[1, col].set_xlabel("soil shear deformation modulus K (cm)")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.axvline(0.3, color="0.5", lw=0.8, ls=":")
        ax.axvline(3.5, color="0.5", lw=0.8, ls=":")
    axes[0, 1].legend(loc="best", fontsize=7)
    n_bad = sum(1 for r in rows if not r.get("reached"))
    fig.suptitle("Fig. 5: effect of K on the right tires (dotted: K = 0.3 cm measured, 3.5 cm adopted)"
                 + (f"\n(x: {n_bad} case(s) without steady state, see CSV)" if n_bad else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_tire_figure(figure: str, rows: list[dict], path: Path) -> None:
    """One of Figs. 6-9: a quantity of the right front and rear tires vs theta_sw."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    quantities = TIRE_FIGURES[figure]
    fig, axes = plt.subplots(len(quantities), 2, figsize=(11, 4.2 * len(quantities) + 0.6),
                             sharex=True, squeeze=False)
    for col, (w, wname) in enumerate(RIGHT_TIRES):
        for row_, (q, qlabel, scale) in enumerate(quantities):
            ax = axes[row_, col]
            for mode in MODES:
                for v in GEAR_SPEEDS:
                    sel = _select(rows, mode=mode, speed=v)
                    x = np.array([r["steering_wheel_deg"] for r in sel], dtype=float)
                    ok, y = _series(sel, f"tire.{w}.{q}", scale)
                    line_ok = np.where(ok, y, np.nan)
                    ax.plot(x, line_ok, _SPEED_STYLE[v], color=MODE_COLOUR[mode], ms=4,
                            label=f"{MODE_LABEL[mode]} {_speed_label(v)}")
                    bad = ~ok
                    if bad.any():
                        ax.plot(x[bad], np.zeros(bad.sum()), "x", color=MODE_COLOUR[mode], ms=7,
                                clip_on=False, transform=ax.get_xaxis_transform())
            ax.set_ylabel(qlabel)
            ax.grid(True, alpha=0.3)
            ax.axvline(0.0, color="k", lw=0.6)
            ax.axhline(0.0, color="k", lw=0.6)
        axes[0, col].set_title(f"{wname} tire (θsw < 0: left turn, outside tire; > 0: inside)")
        axes[-1, col].set_xlabel("steering wheel angle θsw (deg)")
    axes[0, 1].legend(loc="best", fontsize=7)
    n_bad = sum(1 for r in rows if not r.get("reached"))
    fig.suptitle(TIRE_TITLES[figure] + (f"   (x: {n_bad} case(s) without steady state, see CSV)"
                                        if n_bad else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_fig10(rows: list[dict], path: Path) -> None:
    """Turning radius of the CG vs theta_sw, left and right turns, 2WS and 4WS."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5.5))
    for mode in MODES:
        for v in GEAR_SPEEDS:
            sel = _select(rows, mode=mode, speed=v)
            x = np.array([r["steering_wheel_deg"] for r in sel], dtype=float)
            ok, y = _series(sel, "radius")
            ax.plot(x, np.where(ok, y, np.nan), _SPEED_STYLE[v], color=MODE_COLOUR[mode], ms=4,
                    label=f"{MODE_LABEL[mode]} {_speed_label(v)}")
            if (~ok).any():
                ax.plot(x[~ok], np.zeros((~ok).sum()), "x", color=MODE_COLOUR[mode], ms=7,
                        clip_on=False, transform=ax.get_xaxis_transform())
    ax.set_yscale("log")
    from matplotlib.ticker import FuncFormatter, LogLocator
    ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_minor_formatter(FuncFormatter(lambda y, _: ""))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda y, _: f"{y:g}"))
    ax.set_xlabel("steering wheel angle θsw (deg)   (< 0: left turn, > 0: right turn)")
    ax.set_ylabel("turning radius of the CG (m)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower center", ncol=2)
    n_bad = sum(1 for r in rows if not r.get("reached"))
    ax.set_title("Fig. 10: turning radius of the CG" + (f"   (x: {n_bad} without steady state)"
                                                        if n_bad else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


#: Columns of the CSVs of Figs. 5-10 (the full steady-state row is in <fig>_full.csv).
def tire_columns(figure: str) -> list[str]:
    base = ["figure", "mode", "steering_wheel_deg", "speed"]
    if figure == "fig5":
        base.append("soil.shearModulus")
        qs = ["normalLoad", "thrust"]
    elif figure == "fig10":
        return base + ["radius", "V", "beta_deg", "omega_deg_s", "reached", "reason"]
    else:
        qs = [q for q, _, _ in TIRE_FIGURES[figure]]
    return base + [f"tire.{w}.{q}" for w, _ in RIGHT_TIRES for q in qs] + ["reached", "reason"]


def _cell(r, key, scale, fmt_):
    if r is None:
        return ""
    if not r.get("reached"):
        return f"— ({r['reason']})"
    return fmt_.format(_num(r, key) * scale)


def _fig5_table(rows: list[dict]) -> str:
    lines = []
    by = {(r["steering_wheel_deg"], r["speed"], r["soil.shearModulus"]): r for r in rows}
    for w, wname in RIGHT_TIRES:
        for q, label in (("normalLoad", "normal load"), ("thrust", "thrust")):
            head = [f"{wname} {label} (kN) / K (cm)"] + [f"{a:g}° {v:g} m/s" for a, v in CASES_5]
            lines += ["| " + " | ".join(head) + " |", "|" + "---:|" * len(head)]
            for k in SHEAR_MODULI_5:
                lines.append("| " + " | ".join([f"{100 * k:g}"] + [
                    _cell(by.get((a, v, k)), f"tire.{w}.{q}", 1e-3, "{:.3f}") for a, v in CASES_5]) + " |")
            lines.append("")
    return "\n".join(lines)


def _table_specs(figure: str) -> list[tuple]:
    if figure == "fig10":
        return [("radius", "turning radius of the CG (m)", 1.0, "{:.2f}", None)]
    return [(q, label, scale, "{:.3f}" if scale != 1.0 or q != "slip" else "{:.4f}", w)
            for w, _ in RIGHT_TIRES for q, label, scale in TIRE_FIGURES[figure]]


def tire_table(figure: str, rows: list[dict]) -> str:
    """The numbers of one of Figs. 5-10 as markdown tables (unsettled: the reason)."""
    if figure == "fig5":
        return _fig5_table(rows)
    lines = []
    by = {(r["mode"], r["speed"], r["steering_wheel_deg"]): r for r in rows}
    for key, label, scale, fmt_, w in _table_specs(figure):
        name = f"tire.{w}.{key}" if w else key
        title = f"{dict(RIGHT_TIRES)[w]} {label}" if w else label
        head = [f"{title} / θsw (deg)"] + [f"{MODE_LABEL[m]} {v:g} m/s" for m in MODES for v in GEAR_SPEEDS]
        lines += ["| " + " | ".join(head) + " |", "|" + "---:|" * len(head)]
        for a in (a for a in ANGLES_6_10 if a % 100 == 50):   # every 100 deg; all in the CSV
            lines.append("| " + " | ".join([f"{a:g}"] + [
                _cell(by.get((m, v, float(a))), name, scale, fmt_) for m in MODES for v in GEAR_SPEEDS]) + " |")
        lines.append("")
    return "\n".join(lines)


# --------------------------------------------------------------------------- fig 12

def _one_circle(mode: str, angle: float, speed: float, duration: float, fmu_path) -> dict:
    """One full circle of the steady turn, moved so that it starts at the origin, heading 0.

    The paper draws the paths of the steady turn from its steady beta, omega and V, starting
    at the origin. Here the FMU runs ``duration`` s to settle (the start transient at 3 m/s
    lasts about 15 s), then one more circle (2 pi / |omega|); that last circle is rotated
    and shifted so that the CG starts at (0, 0) with heading 0.
    """
    first = steady_turn(angle, speed, mode, duration=duration, fmu_path=fmu_path)
    omega = first.get("omega", math.nan)
    circle = full_circle_duration(omega, settle=0.0, margin=1.05)
    res = simulate_turn(angle, speed, mode, duration=duration + circle, output_interval=0.01,
                        fmu_path=fmu_path,
                        outputs=["position.x", "position.y", "pto.x", "pto.y", "heading",
                                 "speed", "sideSlipAngle", "yawRate", "turningRadius"])
    start = int(np.searchsorted(res["time"], duration - 1e-9))
    seg = res[start:]
    psi0 = float(seg["heading"][0])
    x0, y0 = float(seg["position.x"][0]), float(seg["position.y"][0])
    turned = np.abs(np.asarray(seg["heading"]) - psi0)
    full = np.nonzero(turned >= 2.0 * math.pi)[0]
    end = int(full[0]) + 1 if full.size else len(seg)
    seg = seg[:end]
    c, s_ = math.cos(-psi0), math.sin(-psi0)

    def moved(xs, ys):
        dx, dy = np.asarray(xs) - x0, np.asarray(ys) - y0
        return c * dx - s_ * dy, s_ * dx + c * dy

    cg_x, cg_y = moved(seg["position.x"], seg["position.y"])
    pto_x, pto_y = moved(seg["pto.x"], seg["pto.y"])
    return {"mode": mode, "steering_wheel_deg": angle, "speed": speed, "steady": first,
            "time": np.asarray(seg["time"]) - float(seg["time"][0]), "cg": (cg_x, cg_y),
            "pto": (pto_x, pto_y), "heading": np.asarray(seg["heading"]) - psi0,
            "full_circle": bool(full.size)}


def run_fig12(duration: float, fmu_path, out: Path) -> list[dict]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = [_one_circle(m, a, SPEED_12, duration, fmu_path) for a in ANGLES_12 for m in MODES]
    # CSV of the paths
    path_rows, summary = [], []
    for run in runs:
        (cx, cy), (px, py) = run["cg"], run["pto"]
        for k in range(0, len(cx), 2):
            path_rows.append({"mode": run["mode"], "steering_wheel_deg": run["steering_wheel_deg"],
                              "speed": run["speed"], "time": float(run["time"][k]),
                              "cg.x": float(cx[k]), "cg.y": float(cy[k]),
                              "pto.x": float(px[k]), "pto.y": float(py[k]),
                              "heading_deg": math.degrees(float(run["heading"][k]))})
        st = run["steady"]
        summary.append({
            "mode": run["mode"], "steering_wheel_deg": run["steering_wheel_deg"], "speed": run["speed"],
            "reached": st.get("reached"), "reason": st.get("reason"),
            "steady_radius": st.get("radius"), "beta_deg": st.get("beta_deg"),
            "omega_deg_s": st.get("omega_deg_s"), "full_circle": run["full_circle"],
            "circle_time_s": float(run["time"][-1]),
            "cg_extent_x": float(np.max(cx) - np.min(cx)), "cg_extent_y": float(np.max(cy) - np.min(cy)),
            "cg_min_y": float(np.min(cy)), "cg_max_y": float(np.max(cy)),
            "pto_extent_x": float(np.max(px) - np.min(px)), "pto_extent_y": float(np.max(py) - np.min(py)),
            "pto_min_y": float(np.min(py)), "pto_max_y": float(np.max(py)),
        })
    write_table(path_rows, out / "fig12_paths.csv", parquet=False)
    write_table(summary, out / "fig12.csv", parquet=False)

    fig, axes = plt.subplots(1, 2, figsize=(11, 5.6))
    from ..style import MODE_COLOUR, mark_start, mode_label
    for ax, angle in zip(axes, ANGLES_12):
        for run in (r for r in runs if r["steering_wheel_deg"] == angle):
            m, c = run["mode"], MODE_COLOUR[run["mode"]]
            ax.plot(*run["cg"], "-", color=c, label=f"{mode_label(m, angle)}: CG")
            ax.plot(*run["pto"], "--", color=c, label=f"{mode_label(m, angle)}: PTO end")
            if not run["steady"].get("reached"):
                ax.text(0.02, 0.02 if m == "twoWheel" else 0.07,
                        f"{MODE_LABEL[m]}: {run['steady'].get('reason')}", transform=ax.transAxes,
                        color=c, fontsize=8)
        mark_start(ax)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel("X (m)")
        ax.set_ylabel("Y (m)")
        ax.set_title(f"θsw = {angle:g}°, {SPEED_12:g} m/s")
        ax.legend(fontsize=8, loc="upper right")
    fig.suptitle("Fig. 12: paths of the CG and the PTO shaft end over one full circle of the steady turn")
    fig.tight_layout()
    fig.savefig(out / "fig12.png", dpi=90)
    plt.close(fig)
    return summary


# --------------------------------------------------------------------------- main

def _arguments(argv):
    parser = common.parser("t4ws-paper", __doc__)
    parser.add_argument("figures", nargs="*", default=["all"],
                        choices=FIGURES + ["all", "section5", "sections3-4"],
                        help="figures to reproduce (section5 = fig11a-c and fig12, "
                             "sections3-4 = fig5-fig10)")
    parser.add_argument("--out", default="out/paper", help="output directory")
    parser.add_argument("--workers", type=common.number_type(integer=True, positive=True), default=None,
                        help="local worker processes (default: CPU count)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="Dask scheduler address for the sweeps (default: local processes)")
    parser.add_argument("--duration", type=common.number_type("s", positive=True), default=20.0,
                        help="simulated time of each steady turn, s (> 0)")
    parser.add_argument("--fmu", default=None, help="FMU (default: build/Tractor4WS.fmu, built if missing)")
    return parser.parse_args(argv)


def _write_figure(f: str, sel: list[dict], out: Path) -> str:
    """The CSVs and the PNG of one swept figure; returns its markdown table."""
    table = summary_rows(f, sel)
    if f.startswith("fig11"):
        write_table([{k: r[k] for k in SUMMARY} for r in table], out / f"{f}.csv", parquet=False)
        plot_figure11(f, sel, out / f"{f}.png")
        text = markdown_table(f, sel)
    else:
        write_table([{k: r.get(k) for k in tire_columns(f)} for r in table], out / f"{f}.csv",
                    parquet=False)
        {"fig5": lambda: plot_fig5(sel, out / "fig5.png"),
         "fig10": lambda: plot_fig10(sel, out / "fig10.png")}.get(
            f, lambda: plot_tire_figure(f, sel, out / f"{f}.png"))()
        text = tire_table(f, sel)
    write_table(table, out / f"{f}_full.csv", parquet=False)
    return f"### {f}\n\n" + text


def _print_figure(f: str, sel: list[dict], out: Path) -> None:
    bad = [r for r in sel if not r.get("reached")]
    print(f"{f}: {len(sel)} cases, {len(sel) - len(bad)} steady -> {out / (f + '.png')}")
    for r in bad:
        extra = "".join(f" {k} {r[k]:g}" for k in ("vehicle.cgRatio", "soil.shearModulus") if k in r)
        print(f"   no steady state: {MODE_LABEL[r['mode']]} {r['steering_wheel_deg']:g} deg "
              f"{r['speed']:g} m/s{extra}: {r['reason']}")


def run_sweeps(figures: list[str], args, fmu: Path, out: Path) -> None:
    """Every steady-turn case of the figures asked for, in one sweep (Figs. 6-10 share
    theirs); then each figure's files."""
    sweeps = list(dict.fromkeys(SWEEP_OF[f] for f in figures if f in SWEEP_OF))
    if not sweeps:
        return
    cases, owner = [], []
    for name in sweeps:
        fc = figure_cases(name, args.duration)
        cases += fc
        owner += [name] * len(fc)
    t0 = time.perf_counter()
    try:
        rows = run_sweep(cases, workers=args.workers, scheduler=args.scheduler, fmu_path=fmu)
    except CaseError as exc:
        raise common.UserError(str(exc)) from None
    print(f"{len(cases)} steady turns in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    tables = []
    for f in (f for f in figures if f in SWEEP_OF):
        sel = [r for r, o in zip(rows, owner) if o == SWEEP_OF[f]]
        tables.append(_write_figure(f, sel, out))
        _print_figure(f, sel, out)
    (out / "tables.md").write_text("\n".join(tables))


@common.command("t4ws-paper")
def main(argv: list[str] | None = None) -> int:
    args = _arguments(argv)
    groups = {"all": FIGURES, "section5": FIGURES[6:], "sections3-4": FIGURES[:6]}
    figures = list(dict.fromkeys(f for name in args.figures for f in groups.get(name, [name])))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fmu = Path(args.fmu).resolve() if args.fmu else paths.ensure_built()
    if not fmu.exists():
        raise common.UserError(f"--fmu {args.fmu}: no such file")
    run_sweeps(figures, args, fmu, out)
    if "fig12" in figures:
        summary = run_fig12(args.duration, fmu, out)
        print(f"fig12 -> {out / 'fig12.png'}")
        for s in summary:
            print(f"   {MODE_LABEL[s['mode']]} {s['steering_wheel_deg']:g} deg: steady radius "
                  f"{s['steady_radius']:.2f} m, CG extent {s['cg_extent_x']:.2f} x {s['cg_extent_y']:.2f} m, "
                  f"PTO min Y {s['pto_min_y']:.2f} m, {s['reason']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
