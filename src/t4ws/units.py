"""Units of the FMUs' variables, from their modelDescription.xml, for CSV headers and tables.

The CSV conventions of every file the command lines write (t4ws-turn, -wheel, -system,
-sweep, -paper; README, "Outputs"): comma-separated, one header row, "\n" line ends; each
header cell of a number carries its unit in brackets, "yawRate [rad/s]" ("[1]":
dimensionless, "[bool]": a flag), a text column (mode, reason, ...) is bare; numbers in SI
unless the unit says otherwise (beta_deg [deg]), written with repr (read back exactly);
flags as True / False.
"""
from __future__ import annotations

import re
from typing import Iterable, Mapping

#: csv.writer keywords of every CSV the package writes.
CSV_FORMAT = {"lineterminator": "\n"}

#: Units of the columns of a steady-state row (t4ws.simulate.steady_state, t4ws.sweep) that
#: are no FMU variable; text columns map to None (no bracket).
TABLE_UNITS = {
    "steering_wheel_deg": "deg", "speed": "m/s", "duration": "s", "output_interval": "s",
    "window": "s", "t_end": "s", "V": "m/s", "beta": "rad", "omega": "rad/s", "beta_deg": "deg",
    "omega_deg_s": "deg/s", "radius": "m", "max_dV": "m/s2", "max_dbeta": "rad/s",
    "max_domega": "rad/s2", "elapsed_s": "s", "warnings": "1", "reached": "bool",
    "settled": "bool", "wheelLiftOff": "bool", "slipSaturated": "bool",
    "equalTorqueFallback": "bool", "full_circle": "bool", "time": "s",
    "mode": None, "reason": None, "messages": None, "soil": None, "tol": None, "figure": None,
}

_BRACKET = re.compile(r"^(.*\S) \[[^\]]*\]$")


def variable_unit(variable) -> str:
    """The unit of an fmpy ScalarVariable: its own, its declared type's, "bool" for a Boolean,
    "1" when dimensionless or unstated."""
    if variable is None:
        return "1"
    if variable.type == "Boolean":
        return "bool"
    unit = getattr(variable, "unit", None)
    if not unit and getattr(variable, "declaredType", None) is not None:
        unit = getattr(variable.declaredType, "unit", None)
    return unit or "1"


def units_of(names: Iterable[str], fmu_path=None, prefix: str = "") -> dict[str, str]:
    """name -> unit for ``names`` of the FMU at ``fmu_path`` ("time" is s). With ``prefix``
    ("tractor."), names carry it and it is stripped before the look-up."""
    from .simulate import load_fmu
    variables = load_fmu(fmu_path).variables
    out = {}
    for name in names:
        bare = name[len(prefix):] if prefix and name.startswith(prefix) else name
        out[name] = "s" if bare == "time" else variable_unit(variables.get(bare))
    return out


def with_unit(name: str, unit: str) -> str:
    """The CSV header of a column: "yawRate [rad/s]"."""
    return f"{name} [{unit}]"


def _suffix_unit(name: str) -> str | None:
    """The unit a derived column's name says: *_deg, *_deg_s, *_s, *_N, x/y extents in m."""
    for suffix, unit in (("_deg_s", "deg/s"), ("_deg", "deg"), ("_s", "s"), ("_N", "N")):
        if name.endswith(suffix):
            return unit
    if re.search(r"(\.[xy]|_extent_[xy]|_(min|max)_[xy])$", name):
        return "m"
    return None


def table_header(columns: Iterable[str], fmu_path=None) -> list[str]:
    """Header cells of a table of cases (sweep, paper): "V [m/s]", "tire.fl.slip [1]", bare
    text columns; units from TABLE_UNITS, the Tractor4WS FMU's variables (``fmu_path``,
    default the built one) and the name's own suffix, else "1"."""
    from .simulate import load_fmu
    try:
        variables = load_fmu(fmu_path).variables
    except (OSError, FileNotFoundError):
        variables = {}
    cells = []
    for name in columns:
        if name in TABLE_UNITS:
            unit = TABLE_UNITS[name]
        elif name in variables:
            unit = variable_unit(variables[name])
        else:
            unit = _suffix_unit(name) or "1"
        cells.append(name if unit is None else with_unit(name, unit))
    return cells


def strip_unit(cell: str) -> str:
    """ "V [m/s]" -> "V" (a header cell without its unit)."""
    m = _BRACKET.match(cell)
    return m.group(1) if m else cell


def csv_cell(value) -> object:
    """A value as every CSV of the package writes it: floats by repr, flags True / False."""
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return value
