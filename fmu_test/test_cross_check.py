"""The FMI cross-check tree of `make cross-check` (scripts/cross_check.py, docs/cross_check.md).

Built once into a temporary folder: every FMU for linux64 and win64 with its reference
results (computed by that platform's binary; win64 under Wine), and fmpy's import on this
platform. fmpy's own validation of a vendor repository must find no problem and no model may
be marked notCompliantWithLatestRules; the checks below also show that it is not vacuous.
"""
from __future__ import annotations

import shutil

import numpy as np
import pytest
from fmpy import read_model_description

from fmu_helpers import ALL_FMUS, script_module
from t4ws.devtools import platforms

cross_check = script_module("cross_check")

# fmpy's validate_result imports from scipy.ndimage.filters (deprecated, still there)
pytestmark = pytest.mark.filterwarnings("ignore:Please import:DeprecationWarning")

MODELS = ALL_FMUS   # every FMU of the registry: what `make cross-check` writes
PLATFORMS = ("linux64", "win64")


@pytest.fixture(scope="module")
def xc_tree(tmp_path_factory):
    ok, reason = platforms.wine_usable()
    if not ok:
        pytest.skip(f"Wine cannot run the win64 driver, so no win64 references: {reason}")
    out = tmp_path_factory.mktemp("xc") / "cross-check"
    assert cross_check.main(["--out", str(out)]) == 0
    return out


def fmu_dir(tree, platform, model):
    return tree / "fmus" / "2.0" / "cs" / platform / "Tractor4WS" / "0.1.0" / model


def result_dir(tree, model):
    import fmpy
    return (tree / "results" / "2.0" / "cs" / fmpy.platform / "FMPy" / fmpy.__version__
            / "Tractor4WS" / "0.1.0" / model)


def read(path):
    from fmpy.cross_check.validate_vendor_repo import read_csv
    return read_csv(str(path))


def test_fmpy_validation_of_the_tree_reports_no_problem(xc_tree):
    from fmpy.cross_check.validate_vendor_repo import validate_repo
    fmu_count, result_count, problems = validate_repo(str(xc_tree))
    assert (fmu_count, result_count, problems) == (len(MODELS) * len(PLATFORMS), len(MODELS), [])
    assert not list(xc_tree.rglob("notCompliantWithLatestRules"))
    for model in MODELS:
        assert (result_dir(xc_tree, model) / "passed").is_file()
        assert not (result_dir(xc_tree, model) / "failed").exists()


@pytest.mark.parametrize("platform", PLATFORMS)
@pytest.mark.parametrize("model", MODELS)
def test_every_model_folder_has_the_files_the_rules_ask_for(xc_tree, model, platform):
    d = fmu_dir(xc_tree, platform, model)
    names = {p.name for p in d.iterdir()}
    assert names == {f"{model}.fmu", f"{model}_ref.csv", f"{model}_in.csv", f"{model}_ref.opt",
                     "ReadMe.md", "LICENSE.txt"}
    ref = read(d / f"{model}_ref.csv")
    assert 2 <= len(ref.dtype.names) <= 11  # time + at most 10 variables
    assert ref["time"][0] == 0.0 and ref["time"][-1] == pytest.approx(
        cross_check.case_for(model, read_model_description(str(d / f"{model}.fmu")))["stop"])
    assert all(p.stat().st_size < 1e6 for p in d.iterdir() if p.suffix != ".fmu")
    with __import__("zipfile").ZipFile(d / f"{model}.fmu") as z:
        assert f"binaries/{platform}/{model}{platforms.SUFFIX[platform]}" in z.namelist()


def _peak_rel(a, b):
    return max(float(np.max(np.abs(a[n] - b[n])) / max(np.max(np.abs(a[n])), 1e-300))
               for n in a.dtype.names[1:])


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_import_equals_the_reference_not_just_within_the_band(xc_tree, model):
    """The cross-check passes a result inside a 10 % band; fmpy's run of the FMU with the
    same inputs and steps is in fact the same computation: equal to 1e-12 of each signal's
    peak (input interpolation is the only difference)."""
    import fmpy
    ref = read(fmu_dir(xc_tree, fmpy.platform, model) / f"{model}_ref.csv")
    out = read(result_dir(xc_tree, model) / f"{model}_out.csv")
    assert np.array_equal(ref["time"], out["time"])
    assert _peak_rel(ref, out) < 1e-12


@pytest.mark.parametrize("model", MODELS)
def test_win64_reference_equals_the_linux64_one(xc_tree, model):
    """To roundoff, except where the differential's iterative slip solve stops one iteration
    apart on the two platforms (a last-bit difference on either side of its tolerance): there
    Tractor4WS differs by up to the solve's accuracy (measured 2e-12 of the peak, one sample
    of tire.rl.slip; docs/platforms.md)."""
    lin = read(fmu_dir(xc_tree, "linux64", model) / f"{model}_ref.csv")
    win = read(fmu_dir(xc_tree, "win64", model) / f"{model}_ref.csv")
    assert np.array_equal(lin["time"], win["time"])
    rel = _peak_rel(lin, win)
    print(f"{model}: win64 vs linux64 reference, max |d| / peak = {rel:.2e}")
    assert rel < 1e-10


def test_fmpy_validation_is_not_vacuous(xc_tree, tmp_path):
    """A broken copy of the tree is reported: a reference with a variable the FMU lacks,
    an options file with the stop time before the start, a result outside the band."""
    from fmpy.cross_check.validate_vendor_repo import validate_repo
    broken = tmp_path / "broken"
    shutil.copytree(xc_tree, broken)
    d = fmu_dir(broken, "linux64", "Implement")
    text = (d / "Implement_ref.csv").read_text().splitlines()
    text[0] = text[0].replace('"draft"', '"draught"')
    (d / "Implement_ref.csv").write_text("\n".join(text) + "\n")
    opt = fmu_dir(broken, "win64", "Tractor4WS") / "Tractor4WS_ref.opt"
    opt.write_text(opt.read_text().replace("StopTime, 10.0", "StopTime, -1.0"))
    out = result_dir(broken, "RigidWheelSoil") / "RigidWheelSoil_out.csv"
    rows = out.read_text().splitlines()
    out.write_text("\n".join([rows[0]] + [",".join([r.split(",")[0]] + ["1e9"] * (len(
        r.split(",")) - 1)) for r in rows[1:]]) + "\n")
    _, _, problems = validate_repo(str(broken))
    text = "\n".join(problems)
    assert "draught" in text and "Tractor4WS_ref.opt" in text and "RigidWheelSoil_out.csv" in text
