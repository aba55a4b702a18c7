"""The real input -> output structure of an FMU, measured on its binary, and the XML's
ModelStructure written from it.

measure(fmu) perturbs each known within the same instant and records which outputs move:

* Outputs (at communication points, stepComplete): the knowns are the inputs. After a few
  steps, each input in turn is moved by a small amount and all Real outputs are read (the
  FMU computes them from a copy of its state: reading changes nothing); an output that
  moves depends on that input.
* InitialUnknowns (initializationMode): the knowns are the inputs and the parameters
  (initial = exact). Each is moved in turn in initialization mode and the outputs read.

At a few operating points per FMU (inputs, and parameters that switch a coupling on, such as
vehicle.rollShareFront for the front axle's lateral load transfer, or wheel.stressModel =
wongReece, whose sinkage follows the slip), with a small and a large perturbation, so that an
input that happens to be clamped, or a change lost within a solver tolerance, at one point is
seen at another. A change below ROUNDING (relative) is not a dependency. Boolean outputs (status flags) cannot be seen moving by a small
perturbation: they are listed as depending on every known (the conservative FMI default),
and the check skips them.

    python fmu_test/model_structure.py            # print what each XML lacks or has wrong
    python fmu_test/model_structure.py --write    # rewrite the three XMLs' ModelStructure

(after --write: rebuild with `make`, then the test test_hardening.py checks it.)
"""
from __future__ import annotations

import math
import re
import sys
from pathlib import Path

from fmu_helpers import ALL_FMUS, fmu_inputs
from fmu_slave import ERROR, OK, WARNING, Slave

# The operating points (input values) per FMU: `operating_points` of its test_inputs.toml
# (fmu_helpers.fmu_inputs); unlisted inputs keep their start values.


def _deltas(var, x: float) -> list[float]:
    """A small and a large move of x, inside the declared range."""
    lo = float(var.min) if var.min is not None else -math.inf
    hi = float(var.max) if var.max is not None else math.inf
    out = []
    for rel in (1e-4, 1e-2):
        d = rel * (hi - lo) if math.isfinite(hi - lo) else max(10 * rel * abs(x), rel)
        d = max(d, rel * abs(x), 1e-6)
        out.append(-d if x + d > hi else d)
    return out


def _set(s: Slave, name: str, x) -> int:
    return s.set(**{name.replace(".", "__"): x})


def _reals(s: Slave):
    outs = [v for v in s.md.modelVariables if v.causality == "output" and v.type == "Real"]
    st, vals = s.get_real_vr([v.valueReference for v in outs])
    return st, dict(zip([v.name for v in outs], vals))


#: a change below this, relative to the value, is rounding, not a dependency: an output the
#: FMU computes by an iterative solve from a warm start (the sinkage, its angles) can land an
#: ulp apart when it is evaluated again, whatever moved (measured: 2.8e-17 on a 0.057 rad
#: exit angle); a real dependency moves the value by far more at either perturbation
ROUNDING = 1e-12


def _moved(a: dict, b: dict) -> set:
    return {n for n in a if a[n] != b[n] and not (math.isnan(a[n]) and math.isnan(b[n]))
            and not abs(a[n] - b[n]) <= ROUNDING * max(abs(a[n]), abs(b[n]))}


def _start(fmu, unzipdir, point, steps=5, h=0.1):
    s = Slave(fmu, unzipdir=unzipdir, instance_name="structure")
    assert s.setup(0.0) == OK and s.enter_init() == OK
    for n, x in point.items():
        assert _set(s, n, x) <= WARNING, (n, s.logged(ERROR))
    return s


def _trials(v, x):
    """(the value of v at the point, the other values tried): a real moved by _deltas, a
    Boolean negated, a choice another item."""
    if v.type == "Real":
        x = float(x)
        return x, [x + d for d in _deltas(v, x)]
    if v.type == "Boolean":
        x = x in (True, "true", "1", 1)
        return x, [not x]
    if v.type == "String":   # a file name: another one is another file, not tried here
        return x or "", []
    x = int(x)
    top = v.max if v.max is not None else getattr(v.declaredType, "max", None)
    return x, [x + 1 if top is None or x + 1 <= int(top) else x - 1]


def _output_dependencies(fmu, unzipdir, point, inputs, deps):
    """At a communication point after a few steps: perturb each input, add it to the
    dependencies of the outputs that move."""
    s = _start(fmu, unzipdir, point)
    assert s.exit_init() <= WARNING, s.logged(ERROR)
    for k in range(5):
        assert s.do_step(0.1 * k, 0.1) <= WARNING, s.logged(ERROR)
    st, base = _reals(s)
    assert st <= WARNING
    for u in inputs:
        x = point.get(u.name, float(u.start))
        for d in _deltas(u, x):
            assert _set(s, u.name, x + d) <= WARNING
            st, moved = _reals(s)
            assert st <= WARNING, s.logged(ERROR)
            for n in _moved(base, moved):
                deps[n].add(u.name)
        assert _set(s, u.name, x) <= WARNING
    s.free()


def _initial_dependencies(fmu, unzipdir, point, knowns, init):
    """In initializationMode: perturb each input and parameter, add it to the initial
    dependencies of the outputs that move (a value the FMU refuses is skipped)."""
    s = _start(fmu, unzipdir, point)
    st, base = _reals(s)
    assert st <= WARNING, s.logged(ERROR)
    for v in knowns:
        x, trials = _trials(v, point.get(v.name, v.start))
        for trial in trials:
            if _set(s, v.name, trial) > WARNING:
                continue
            st, moved = _reals(s)
            if st <= WARNING:
                for n in _moved(base, moved):
                    init[n].add(v.name)
        assert _set(s, v.name, x) <= WARNING
    s.free()


def _variables(s, causality, type_=None):
    """The instance's variables of a causality (and a type, when given)."""
    return [v for v in s.md.modelVariables
            if v.causality == causality and type_ in (None, v.type)]


def measure(fmu, unzipdir=None) -> dict:
    """{'outputs': {output: set(inputs)}, 'initial': {output: set(knowns)},
    'booleans': [names], 'inputs': [...], 'parameters': [...]} observed on the binary."""
    if unzipdir is None:
        import tempfile
        from fmpy import extract
        with tempfile.TemporaryDirectory() as d:
            return measure(fmu, extract(str(fmu), d))
    probe = Slave(fmu, unzipdir=unzipdir, instantiate=False)
    ident = probe.md.coSimulation.modelIdentifier
    inputs = _variables(probe, "input", "Real")
    params = _variables(probe, "parameter")
    outputs = [v.name for v in _variables(probe, "output")]
    booleans = [v.name for v in _variables(probe, "output", "Boolean")]
    deps = {n: set() for n in outputs}
    init = {n: set() for n in outputs}
    for point in fmu_inputs(ident).operating_points:
        _output_dependencies(fmu, unzipdir, point, inputs, deps)
        _initial_dependencies(fmu, unzipdir, point, inputs + params, init)
    return {"outputs": deps, "initial": init, "booleans": booleans,
            "inputs": [v.name for v in inputs], "parameters": [v.name for v in params]}


def declared(fmu) -> dict:
    """{'outputs': {name: set or None}, 'initial': {name: set or None}} from the FMU's XML."""
    probe = Slave(fmu, instantiate=False)
    md = probe.md

    def table(unknowns):
        out = {}
        for u in unknowns:
            out[u.variable.name] = (None if u.dependencies is None
                                    else {d.name for d in u.dependencies})
        return out
    return {"outputs": table(md.outputs), "initial": table(md.initialUnknowns)}


def differences(fmu, measured=None) -> list[str]:
    """What the XML's ModelStructure lacks or lists wrongly, one line per output."""
    m = measured or measure(fmu)
    d = declared(fmu)
    lines = []
    for kind, label in (("outputs", "Outputs"), ("initial", "InitialUnknowns")):
        for name, seen in m[kind].items():
            listed = d[kind].get(name, "absent")
            if listed == "absent":
                lines.append(f"{label}: {name} is not listed")
                continue
            if listed is None:
                lines.append(f"{label}: {name} has no dependencies attribute "
                             f"(measured: {sorted(seen)})")
                continue
            if name in m["booleans"]:
                continue    # flags: not measurable by perturbation
            lacks = seen - listed
            if lacks:
                lines.append(f"{label}: {name} lacks dependencies on {sorted(lacks)}")
            # an input listed for an output that never moved with it is a false loop
            extra = {k for k in listed - seen if k in m["inputs"]}
            if extra:
                lines.append(f"{label}: {name} lists {sorted(extra)} but does not move with "
                             "them within the same instant")
    return lines


def write_structure(xml_path: Path, m: dict) -> None:
    """Rewrite the <ModelStructure> of xml_path from the measurement m."""
    text = xml_path.read_text()
    names = re.findall(r'<ScalarVariable name="([^"]+)"', text)
    index = {n: i + 1 for i, n in enumerate(names)}
    every_input = sorted(index[n] for n in m["inputs"])
    every_known = sorted(index[n] for n in m["inputs"] + m["parameters"])

    def unknowns(kind, all_known):
        rows = []
        for name in names:
            if name not in m[kind]:
                continue
            ks = all_known if name in m["booleans"] else sorted(index[k] for k in m[kind][name])
            rows.append(f'      <Unknown index="{index[name]}" dependencies="'
                        f'{" ".join(map(str, ks))}"/>')
        return "\n".join(rows)
    block = ("  <ModelStructure>\n    <Outputs>\n" + unknowns("outputs", every_input) +
             "\n    </Outputs>\n    <InitialUnknowns>\n" + unknowns("initial", every_known) +
             "\n    </InitialUnknowns>\n  </ModelStructure>")
    new, n = re.subn(r"  <ModelStructure>.*?</ModelStructure>", block, text, flags=re.S)
    assert n == 1, xml_path
    xml_path.write_text(new)


def main(argv):
    from t4ws import paths
    from t4ws.devtools import registry
    write = "--write" in argv
    rc = 0
    for ident in ALL_FMUS:
        xml = registry.xml(ident)
        fmu = paths.ensure_built(ident)
        m = measure(fmu)
        if write:
            write_structure(xml, m)
            print(f"{xml}: ModelStructure rewritten from the measurement (now run make)")
        else:
            diff = differences(fmu, m)
            print(f"{ident}: " + ("ModelStructure agrees with the binary" if not diff
                                  else "\n  " + "\n  ".join(diff)))
            rc |= bool(diff)
    return rc


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
