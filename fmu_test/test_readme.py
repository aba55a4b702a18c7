"""docs/variables.md is generated from the XMLs and must be current, and the README's
commands are the ones CI and the Makefile run."""
from __future__ import annotations

import subprocess
import sys
from t4ws.model_description import fmu_xmls, load_model_description

from fmu_helpers import REPO_ROOT

GENERATOR = REPO_ROOT / "scripts" / "gen_readme_tables.py"
VARIABLES_MD = REPO_ROOT / "docs" / "variables.md"


def test_variable_tables_match_the_xmls():
    done = subprocess.run([sys.executable, str(GENERATOR), "--check"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_variables_md_has_a_table_for_every_fmu_xml():
    text = VARIABLES_MD.read_text(encoding="utf-8")
    for xml in fmu_xmls(REPO_ROOT):
        md = load_model_description(xml)
        ident = md["identifier"]
        assert f"<!-- BEGIN VARS {ident} -->" in text, f"docs/variables.md lacks {ident}"
        for v in md["variables"]:
            assert f"| `{v.name}` |" in text, f"{ident}.{v.name} not listed"


def test_the_generator_rewrites_a_stale_table(tmp_path):
    """--check fails on an out-of-date file and a run repairs it (the check can fail)."""
    stale = tmp_path / "stale.md"
    stale.write_text("x\n<!-- BEGIN VARS Implement -->\nold\n<!-- END VARS Implement -->\n")
    check = subprocess.run([sys.executable, str(GENERATOR), "--check", "--file", str(stale)],
                           capture_output=True, text=True)
    assert check.returncode == 1 and "out of date" in check.stderr
    subprocess.run([sys.executable, str(GENERATOR), "--file", str(stale)], check=True,
                   capture_output=True)
    assert "| `draft.depth` |" in stale.read_text()


def test_ci_runs_the_readme_test_command():
    readme = (REPO_ROOT / "README.md").read_text()
    ci = (REPO_ROOT / ".ci" / "run").read_text()
    assert "make test" in readme and "make run" in readme
    assert "make test" in ci
