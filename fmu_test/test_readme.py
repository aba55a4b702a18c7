"""The README's variable tables are generated from the XMLs and must be current, and the
README's commands are the ones CI and the Makefile run."""
from __future__ import annotations

import subprocess
import sys

from conftest import REPO_ROOT


def test_readme_variable_tables_match_the_xmls():
    done = subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "gen_readme_tables.py"),
                           "--check"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_readme_has_a_table_for_every_fmu_xml():
    sys.path.insert(0, str(REPO_ROOT / "scripts"))
    from gen_readme_tables import model_descriptions
    readme = (REPO_ROOT / "README.md").read_text()
    for ident in model_descriptions():
        assert f"<!-- BEGIN VARS {ident} -->" in readme, f"README lacks the table of {ident}"


def test_ci_runs_the_readme_test_command():
    readme = (REPO_ROOT / "README.md").read_text()
    ci = (REPO_ROOT / ".ci" / "run").read_text()
    assert "make test" in readme and "make run" in readme
    assert "make test" in ci
