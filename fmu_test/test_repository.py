"""The repository stands alone and may be reused: a licence, the licence and copyright in every
FMU's model description, a deterministic generationDateAndTime, a citation of the paper."""
from __future__ import annotations

import datetime

import yaml

from fmu_helpers import REPO_ROOT
from t4ws.model_description import fmu_xmls, load_model_description

XMLS = fmu_xmls(REPO_ROOT)


def test_licence_is_bsd_2_clause():
    text = (REPO_ROOT / "LICENSE").read_text()
    assert text.startswith("BSD 2-Clause License")
    assert "Copyright (c)" in text and "Redistributions in binary form" in text


def test_every_model_description_carries_licence_copyright_and_date():
    assert len(XMLS) >= 3
    for xml in XMLS:
        root = load_model_description(xml)["attributes"]
        name = xml.relative_to(REPO_ROOT)
        assert "BSD-2-Clause" in root.get("license", ""), name
        assert root.get("copyright", "").startswith("Copyright (c)"), name
        stamp = root.get("generationDateAndTime")
        assert stamp and stamp.endswith("Z"), f"{name}: generationDateAndTime {stamp!r}"
        when = datetime.datetime.fromisoformat(stamp.replace("Z", "+00:00"))
        assert when.year >= 2026, name


def test_built_fmus_carry_the_licence(any_fmu):
    import zipfile
    root = load_model_description(any_fmu)["attributes"]
    with zipfile.ZipFile(any_fmu) as z:
        licence = z.read("documentation/LICENSE.txt").decode()
    assert "BSD-2-Clause" in root.get("license", "")
    assert root.get("generationDateAndTime")
    assert licence == (REPO_ROOT / "LICENSE").read_text()


def test_citation_cites_the_paper():
    cff = yaml.safe_load((REPO_ROOT / "CITATION.cff").read_text())
    paper = cff["preferred-citation"]
    assert paper["journal"] == "Journal of Terramechanics" and paper["year"] == 1999
    assert [a["family-names"] for a in paper["authors"]] == ["Itoh", "Oida", "Yamazaki"]
    assert cff["license"] == "BSD-2-Clause"


def test_reference_data_have_their_provenance():
    ref = REPO_ROOT / "fmu_test" / "reference"
    csvs = sorted(ref.glob("*.csv"))
    assert csvs
    for csv in csvs:
        assert csv.with_suffix(".md").is_file(), f"{csv.name} has no provenance note"


#: What would point outside the repository: the specification documents that are not shipped,
#: the folder beside the clone, absolute machine paths.
OUTSIDE = [r"(?<![\w/.])MODEL\.md", r"(?<![\w/.])INTERFACE\.md", r"(?<![\w/.])STYLE\.md",
           r"\.\./shared\b", r"(?<![\w.])shared/(reference|seed)\b", r"/work/", r"/home/\w",
           r"/tmp/\w"]


def test_no_file_refers_outside_the_repository():
    """Every tracked file (and every file a merge adds) cites only what the repository holds:
    the model is docs/model.md, the variables docs/variables.md, the reference data
    fmu_test/reference/."""
    import re
    import subprocess
    files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"],
                           cwd=REPO_ROOT, capture_output=True, text=True, check=True).stdout.split()
    pattern = re.compile("|".join(OUTSIDE))
    me = {"fmu_test/test_repository.py"}
    offenders = []
    for name in files:
        path = REPO_ROOT / name
        if name in me or not path.is_file():
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for n, line in enumerate(text.splitlines(), 1):
            if pattern.search(line):
                offenders.append(f"{name}:{n}: {line.strip()[:120]}")
    assert not offenders, ("files refer outside the repository (cite docs/model.md, "
                           "docs/variables.md or fmu_test/reference/ instead):\n"
                           + "\n".join(offenders))
