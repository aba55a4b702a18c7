"""Sweeps of steady turns: many cases, on local processes or a Dask cluster.

A *case* is a dict. Its keys are the keywords of ``steady_turn``
(``steering_wheel_deg``, ``speed``, ``mode``, ``duration``, ``output_interval``,
``window``, ``tol``) and any FMU variable name (``vehicle.cgRatio``,
``soil.cohesion``, ...), which becomes an FMU parameter, in SI. A nested
``parameters`` dict works too. ``soil`` names a soil set of systems/soils (t4ws.soils:
``soil="dry_sand"``): its soil.* values, under any soil.* keys the case gives itself.

    from t4ws.sweep import grid_cases, run_sweep, write_table
    cases = grid_cases({"steering_wheel_deg": [-150, -250], "mode": ["twoWheel", "fourWheel"]},
                       fixed={"speed": 1.0, "duration": 8.0})
    rows = run_sweep(cases, workers=2)                          # local processes
    rows = run_sweep(cases, scheduler="tcp://10.0.0.5:8786")    # a Dask cluster
    write_table(rows, "out/sweep/result.csv")                   # + .parquet if pyarrow is there

Each result row holds the case's inputs, the steady-state outputs of
``t4ws.simulate.steady_state`` (V, beta_deg, omega_deg_s, radius, per-tire values,
flags), ``reached``, ``reason`` and ``elapsed_s``; rows come back in case order.

Shipping the FMU to Dask workers: the FMU file's bytes are scattered once to every
worker (``client.scatter(..., broadcast=True)``); each task gets that in-memory
copy, and the first task in a worker process writes it to the worker's local
directory under its SHA-256 and extracts it (once per process). Workers thus need
no shared file system and no access to the repository, only this package
(shipped with ``client.upload_file`` of a zip of ``t4ws`` when the workers cannot
import it) and fmpy + numpy.
"""
from __future__ import annotations

import csv
import hashlib
import io
import itertools
import math
import os
import sys
import tempfile
import threading
import time
import zipfile
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

from . import paths, soils
from .simulate import _close, check_parameters, load_fmu, normalize_mode, steady_turn

#: Case keys that are keywords of steady_turn (all other keys are FMU variables).
RUN_KEYS = ("steering_wheel_deg", "speed", "mode", "duration", "output_interval", "window", "tol")

#: The unit of each run key (a --set suffix converts to it) and whether it must be > 0.
RUN_KEY_UNITS = {"steering_wheel_deg": "deg", "speed": "m/s", "duration": "s",
                 "output_interval": "s", "window": "s"}
POSITIVE_RUN_KEYS = ("duration", "output_interval", "window")

#: Defaults of a case (those of steady_turn, but a shorter duration).
CASE_DEFAULTS = {"steering_wheel_deg": -250.0, "speed": 1.0, "mode": "fourWheel",
                 "duration": 10.0, "output_interval": 0.01}


# --------------------------------------------------------------------------- cases

def _expand(value: Any) -> list:
    """A grid axis: a list, a scalar, or {start, stop, step} (stop included)."""
    if isinstance(value, Mapping) and {"start", "stop"} <= set(value):
        try:
            start, stop = float(value["start"]), float(value["stop"])
            step = float(value.get("step", 1.0 if stop >= start else -1.0))
        except (TypeError, ValueError):
            raise ValueError(f"grid axis {dict(value)}: start, stop and step must be numbers") from None
        if not all(math.isfinite(x) for x in (start, stop, step)) or step == 0.0:
            raise ValueError(f"grid axis {dict(value)}: start, stop and step must be finite and "
                             "step non-zero")
        n = int(math.floor((stop - start) / step + 1e-9)) + 1
        return [round(start + k * step, 12) for k in range(max(n, 0))]
    if isinstance(value, (list, tuple)):
        return list(value)
    return [value]


def grid_cases(grid: Mapping[str, Any], fixed: Mapping[str, Any] | None = None) -> list[dict]:
    """Cartesian product of the grid's axes (the first key varies slowest), plus ``fixed``."""
    keys = list(grid)
    axes = [_expand(grid[k]) for k in keys]
    return [{**(fixed or {}), **dict(zip(keys, combo))} for combo in itertools.product(*axes)]


def _number(text: str) -> Any:
    text = text.strip()
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return text


def load_cases(source: str | os.PathLike) -> list[dict]:
    """Cases from a CSV (one case a row, header = keys) or a YAML file.

    YAML forms: a list of case dicts; or a mapping with optional ``grid`` (axes,
    cartesian product), ``fixed`` (added to every case) and ``cases`` (an explicit
    list, each merged over ``fixed``); or a plain mapping, read as a grid whose
    scalar values are fixed. An axis is a list, a scalar or {start, stop, step}.
    A file that cannot be read as one of these is a ValueError naming the file (and the
    line, for malformed YAML).
    """
    path = Path(source)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    if path.suffix.lower() == ".csv":
        with open(path, newline="") as f:
            return [{k: _number(v) for k, v in row.items() if k and v is not None and v.strip() != ""}
                    for row in csv.DictReader(f)]
    return _yaml_cases(path)


def _read_yaml(path: Path) -> Any:
    import yaml

    try:
        return yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark is not None else str(path)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ValueError(f"{where}: malformed YAML: {problem}") from None
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a text (YAML) file") from None


def _yaml_cases(path: Path) -> list[dict]:
    data = _read_yaml(path)
    if data is None:
        return []
    if isinstance(data, list):
        bad = [k for k, c in enumerate(data, 1) if not isinstance(c, Mapping)]
        if bad:
            raise ValueError(f"{path}: case {bad[0]} is {data[bad[0] - 1]!r}, not a mapping of keys to values")
        return [dict(c) for c in data]
    if not isinstance(data, Mapping):
        raise ValueError(f"{path}: expected a list of cases or a mapping, got {type(data).__name__}")
    try:
        return _mapping_cases(data)
    except (TypeError, ValueError, AttributeError) as exc:
        raise ValueError(f"{path}: {exc}") from None


def _mapping_cases(data: Mapping) -> list[dict]:
    if not {"grid", "fixed", "cases"} & set(data):
        return grid_cases(data)
    fixed = dict(data.get("fixed") or {})
    cases = grid_cases(data["grid"], fixed) if data.get("grid") else []
    return cases + [{**fixed, **c} for c in (data.get("cases") or [])]


#: Case key naming a soil set (t4ws.soils); not an FMU variable.
SOIL_KEY = "soil"


def soil_of(case: Mapping[str, Any]) -> tuple[str | None, dict]:
    """(name, FMU values) of the case's soil set: ``soil`` is a set name or path, or, once
    run_sweep has resolved it for remote workers, {"name": ..., "parameters": {...}}."""
    soil = case.get(SOIL_KEY)
    if soil is None or soil == "":
        return None, {}
    if isinstance(soil, Mapping):
        return str(soil.get("name")), dict(soil.get("parameters") or {})
    return str(soil), soils.load(soil)


def resolve_soils(cases: Iterable[Mapping[str, Any]]) -> list[dict]:
    """The cases with each soil set name replaced by its values (read here, once per set), so
    that workers without the repository's systems/soils folder can run them."""
    cache: dict[str, dict] = {}
    out = []
    for case in cases:
        case = dict(case)
        soil = case.get(SOIL_KEY)
        if soil is not None and soil != "" and not isinstance(soil, Mapping):
            if str(soil) not in cache:
                try:
                    cache[str(soil)] = soils.load(soil)
                except KeyError:    # left as named: run_case reports it in the case's row
                    cache[str(soil)] = None
            if cache[str(soil)] is not None:
                case[SOIL_KEY] = {"name": str(soil), "parameters": cache[str(soil)]}
        out.append(case)
    return out


def split_case(case: Mapping[str, Any]) -> tuple[dict, dict]:
    """(steady_turn keywords, FMU parameters) of a case."""
    run = dict(CASE_DEFAULTS)
    params = {**soil_of(case)[1], **dict(case.get("parameters") or {})}
    for key, value in case.items():
        if key in ("parameters", SOIL_KEY):
            continue
        if key in RUN_KEYS:
            run[key] = value
        else:
            params[key] = value
    if "steeringMode" in params:       # the FMU's name for the mode: one of the two, or equal
        from .simulate import steering_mode
        run["mode"] = steering_mode(case.get("mode"), {"steeringMode": params.pop("steeringMode")})
    run["mode"] = normalize_mode(run["mode"])
    for key in RUN_KEY_UNITS:
        if key in run:
            run[key] = float(run[key])
    return run, params


def case_inputs(case: Mapping[str, Any]) -> dict:
    """The input columns of a result row: the case with defaults filled in, flattened."""
    run, params = split_case(case)
    row = {k: run[k] for k in RUN_KEYS if k in run and k != "tol"}
    if "tol" in run:
        row["tol"] = str(run["tol"])
    name, _ = soil_of(case)
    if name is not None:
        row[SOIL_KEY] = name
    row.update(params)
    return row


def run_key_problems(run: Mapping[str, Any]) -> list[str]:
    """What is wrong with a case's run keys: NaN or infinite, a time that is not > 0."""
    problems = []
    for key, unit in RUN_KEY_UNITS.items():
        x = run.get(key)
        if x is None:
            continue
        if not math.isfinite(x):
            problems.append(f"{key} = {x:g} is not allowed: give a finite number ({unit})")
        elif key in POSITIVE_RUN_KEYS and x <= 0:
            problems.append(f"{key} = {x:g} {unit} is not allowed: it must be > 0 {unit}")
    return problems


class CaseError(ValueError):
    """Cases that cannot run as written (unknown keys, bad values), found before any runs."""


def check_cases(cases: Sequence[Mapping[str, Any]], fmu_path=None) -> None:
    """Check every key and value of every case against the FMU's XML before anything runs.

    Raises CaseError listing each problem once, with the cases it occurs in and, for an
    unknown key, the close matches among the run keys and the FMU's variables.
    """
    loaded = load_fmu(fmu_path)
    known = [*RUN_KEYS, "parameters", SOIL_KEY, *loaded.variables]   # soil: a set of systems/soils
    found: dict[str, list[int]] = {}
    for number, case in enumerate(cases, 1):
        problems = []
        for key in case:
            if key not in known:
                problems.append(f"unknown key {key!r}{_close(key, known)}")
        try:
            run, params = split_case({k: v for k, v in case.items() if k in known})
        except Exception as exc:  # noqa: BLE001 - reported with the others
            problems.append(f"bad case: {exc}")
        else:
            problems += run_key_problems(run) + check_parameters(loaded, params)
        for problem in problems:
            found.setdefault(problem, []).append(number)
    if found:
        def where(numbers):
            if len(numbers) == len(cases) and len(cases) > 1:
                return "every case"
            shown = ", ".join(map(str, numbers[:8])) + (", ..." if len(numbers) > 8 else "")
            return f"case{'s' if len(numbers) > 1 else ''} {shown}"
        lines = [f"  {problem} ({where(numbers)})" for problem, numbers in found.items()]
        raise CaseError(f"{len(found)} problem(s) in {len(cases)} case(s), nothing was run:\n"
                        + "\n".join(lines))


def run_case(case: Mapping[str, Any], fmu_path=None) -> dict:
    """Run one case; never raises (errors are in the row's ``reason``)."""
    t0 = time.perf_counter()
    try:
        run, params = split_case(case)
        inputs = case_inputs(case)
    except Exception as exc:  # noqa: BLE001
        return {**{k: v for k, v in case.items() if k not in ("parameters", SOIL_KEY)},
                **({SOIL_KEY: str(case[SOIL_KEY])} if SOIL_KEY in case else {}), "reached": False,
                "reason": f"simulation error: bad case: {exc}", "elapsed_s": 0.0}
    result = steady_turn(parameters=params, fmu_path=fmu_path, **run)
    row = {**inputs, **result}
    row["elapsed_s"] = time.perf_counter() - t0
    return row


# --------------------------------------------------------------------------- progress

class Progress:
    """A one-line progress report on stderr (rewritten in place on a terminal)."""

    def __init__(self, total: int, label: str = "sweep", enabled: bool = True,
                 stream=None, min_interval: float = 0.5):
        self.total, self.label, self.enabled = total, label, enabled and total > 0
        self.stream = stream or sys.stderr
        self.tty = getattr(self.stream, "isatty", lambda: False)()
        self.done = self.failed = 0
        self.t0 = time.perf_counter()
        self._last = -1e9
        self._last_tenth = -1
        self.min_interval = min_interval

    def update(self, row: Mapping[str, Any] | None = None) -> None:
        self.done += 1
        if row is not None and not row.get("reached", False):
            self.failed += 1
        if not self.enabled:
            return
        now = time.perf_counter()
        tenth = (10 * self.done) // self.total
        final = self.done == self.total
        if self.tty and (now - self._last >= self.min_interval or final):
            self._last = now
            self.stream.write("\r" + self._line(now) + ("\n" if final else ""))
            self.stream.flush()
        elif not self.tty and (tenth != self._last_tenth or final):
            self._last_tenth = tenth
            self.stream.write(self._line(now) + "\n")
            self.stream.flush()

    def _line(self, now: float) -> str:
        elapsed = now - self.t0
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        pct = 100.0 * self.done / self.total
        return (f"[{self.label}] {self.done}/{self.total} ({pct:5.1f} %) "
                f"{elapsed:7.1f} s elapsed, ETA {eta:6.1f} s, {self.failed} not steady")


# --------------------------------------------------------------------------- local

def _init_worker(fmu_path: str) -> None:
    load_fmu(fmu_path)  # extract once per worker process


def _run_chunk(chunk: list[tuple[int, dict]], fmu_path: str) -> list[tuple[int, dict]]:
    return [(index, run_case(case, fmu_path)) for index, case in chunk]


def _chunks(cases: list[dict], size: int) -> list[list[tuple[int, dict]]]:
    indexed = list(enumerate(cases))
    return [indexed[k:k + size] for k in range(0, len(indexed), max(1, size))]


def _auto_chunksize(n_cases: int, workers: int) -> int:
    """About 8 tasks per worker, at most 16 cases a task: little overhead, fair balance."""
    return max(1, min(16, n_cases // max(1, 8 * workers)))


def _run_local(cases: list[dict], fmu_path: str, workers: int, progress: Progress,
               chunksize: int | None = None) -> list[dict]:
    rows: list[dict | None] = [None] * len(cases)
    if workers <= 1:
        for i, case in enumerate(cases):
            rows[i] = run_case(case, fmu_path)
            progress.update(rows[i])
        return rows  # type: ignore[return-value]
    size = chunksize or _auto_chunksize(len(cases), workers)
    with ProcessPoolExecutor(max_workers=workers, initializer=_init_worker,
                             initargs=(fmu_path,)) as pool:
        futures = [pool.submit(_run_chunk, chunk, fmu_path) for chunk in _chunks(cases, size)]
        for fut in as_completed(futures):
            for i, row in fut.result():
                rows[i] = row
                progress.update(row)
    return rows  # type: ignore[return-value]


# --------------------------------------------------------------------------- Dask

_worker_fmus: dict[str, str] = {}
_worker_lock = threading.Lock()


def _worker_fmu_file(fmu_bytes: bytes, digest: str, name: str) -> str:
    """Write the shipped FMU into this worker's local directory, once per process."""
    with _worker_lock:
        path = _worker_fmus.get(digest)
        if path and os.path.isfile(path):
            return path
        try:
            from distributed import get_worker
            base = get_worker().local_directory
        except Exception:  # noqa: BLE001 - not inside a Dask worker
            base = tempfile.gettempdir()
        folder = os.path.join(base, f"t4ws-fmu-{digest[:16]}")
        os.makedirs(folder, exist_ok=True)
        path = os.path.join(folder, name)
        if not os.path.isfile(path):
            tmp = f"{path}.{os.getpid()}.tmp"
            with open(tmp, "wb") as f:
                f.write(fmu_bytes)
            os.replace(tmp, path)  # atomic: workers sharing a directory never see half a file
        _worker_fmus[digest] = path
        return path


def _dask_task(chunk: list[tuple[int, dict]], fmu_bytes: bytes, digest: str,
               name: str) -> list[tuple[int, dict]]:
    return _run_chunk(chunk, _worker_fmu_file(fmu_bytes, digest, name))


def package_zip() -> bytes:
    """This package (t4ws) as a zip, for ``client.upload_file`` on workers that lack it."""
    buf = io.BytesIO()
    root = Path(__file__).resolve().parent
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for py in sorted(root.rglob("*.py")):      # the library and its subpackages
            z.write(py, f"t4ws/{py.relative_to(root).as_posix()}")
    return buf.getvalue()


def _ensure_package_on_workers(client) -> None:
    def has_t4ws() -> bool:
        import importlib.util
        return importlib.util.find_spec("t4ws") is not None

    if all(client.run(has_t4ws).values()):
        return
    with tempfile.TemporaryDirectory(prefix="t4ws_pkg_") as folder:
        egg = os.path.join(folder, "t4ws_pkg.zip")
        with open(egg, "wb") as f:
            f.write(package_zip())
        client.upload_file(egg)


def _run_dask(cases: list[dict], fmu_path: str, scheduler, progress: Progress,
              chunksize: int | None = None) -> list[dict]:
    from distributed import Client, as_completed as dask_as_completed

    own_client = not hasattr(scheduler, "submit")
    client = Client(scheduler) if own_client else scheduler
    try:
        _ensure_package_on_workers(client)
        data = Path(fmu_path).read_bytes()
        digest = hashlib.sha256(data).hexdigest()
        shipped = client.scatter(data, broadcast=True, hash=False)
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        size = chunksize or _auto_chunksize(len(cases), n_workers)
        stamp = time.time_ns()
        futures = [client.submit(_dask_task, chunk, shipped, digest, Path(fmu_path).name,
                                 pure=False, key=f"t4ws-cases-{digest[:8]}-{stamp}-{chunk[0][0]}")
                   for chunk in _chunks(cases, size)]
        rows: list[dict | None] = [None] * len(cases)
        for fut in dask_as_completed(futures):
            for i, row in fut.result():
                rows[i] = row
                progress.update(row)
            fut.release()
        return rows  # type: ignore[return-value]
    finally:
        if own_client:
            client.close()


# --------------------------------------------------------------------------- API

def run_sweep(cases: Iterable[Mapping[str, Any]], workers: int | None = None, scheduler=None,
              fmu_path=None, progress: bool | None = None, chunksize: int | None = None,
              check: bool = True) -> list[dict]:
    """Run all cases; return one row per case, in case order.

    workers : local processes (default: os.cpu_count(); 1 runs in this process).
    scheduler : a Dask scheduler address ("tcp://host:8786") or a distributed.Client;
        when given, the cases run on that cluster and ``workers`` is ignored.
    fmu_path : the FMU (default: build/Tractor4WS.fmu, built if missing).
    progress : a progress line on stderr (default: for sweeps of 20 cases or more).
    chunksize : cases per task (default: about 8 tasks per worker, at most 16 cases each).
    check : check every case against the FMU's XML first (check_cases) and raise CaseError
        before anything runs; False lets each bad case fail in its own row.

    Each row's ``messages`` holds the text of the FMU's warnings and errors of that case.
    """
    cases = resolve_soils(cases)
    fmu = str(Path(fmu_path).resolve()) if fmu_path is not None else str(paths.ensure_built())
    if check:
        check_cases(cases, fmu)
    bar = Progress(len(cases), enabled=(len(cases) >= 20) if progress is None else progress)
    if scheduler:
        return _run_dask(cases, fmu, scheduler, bar, chunksize)
    return _run_local(cases, fmu, workers or os.cpu_count() or 1, bar, chunksize)


def table_columns(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """Union of the rows' keys, in order of first appearance."""
    cols: dict[str, None] = {}
    for row in rows:
        for key in row:
            cols.setdefault(key, None)
    return list(cols)


def write_table(rows: Sequence[Mapping[str, Any]], path: str | os.PathLike,
                parquet: bool | None = None, fmu_path=None) -> list[Path]:
    """Write the rows as CSV at ``path`` (and ``.parquet`` beside it if pyarrow is available),
    in the CSV conventions of t4ws.units (header cells with units, "V [m/s]"; the Parquet
    columns keep the bare names). Returns the files written, which appear only when all were
    written. ``parquet=True`` demands Parquet, False skips it. ``fmu_path``: the FMU whose
    variables give the units of FMU columns (default: the built Tractor4WS)."""
    from .units import CSV_FORMAT, table_header
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    cols = table_columns(rows)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        with open(tmp, "w", newline="") as f:
            writer = csv.writer(f, **CSV_FORMAT)
            writer.writerow(table_header(cols, fmu_path))
            for row in rows:
                writer.writerow([_csv_value(row.get(k)) for k in cols])
        written = [path]
        if parquet is not False:
            written += _write_parquet(rows, cols, path.with_suffix(".parquet"), demanded=bool(parquet))
        os.replace(tmp, path)       # the CSV appears only when every file was written
    finally:
        if tmp.exists():
            tmp.unlink()
    return written


def _write_parquet(rows, cols, path: Path, demanded: bool) -> list[Path]:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        if demanded:
            raise
        return []
    columns = {c: [_parquet_value(r.get(c)) for r in rows] for c in cols}
    pq.write_table(pa.table(columns), path)
    return [path]


def _csv_value(value: Any) -> Any:
    from .units import csv_cell
    return csv_cell(value)   # floats by repr: round-trips exactly


def _parquet_value(value: Any) -> Any:
    if isinstance(value, (dict, list, tuple)):
        return str(value)
    return value


def read_table(path: str | os.PathLike) -> list[dict]:
    """Read a table written by write_table back (keys without their units, numbers parsed,
    booleans as bool)."""
    from .units import strip_unit
    with open(path, newline="") as f:
        rows = []
        reader = csv.reader(f)
        header = [strip_unit(c) for c in next(reader, [])]
        for cells in reader:
            parsed = {}
            for k, v in zip(header, cells):
                if v == "":
                    parsed[k] = None
                elif v in ("True", "False"):
                    parsed[k] = v == "True"
                else:
                    parsed[k] = _number(v)
            rows.append(parsed)
        return rows
