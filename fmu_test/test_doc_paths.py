"""The documentation points at files that exist, and reads as a description of the product.

1. Every repository path named in docs/*.md and README.md exists: a word that starts with a
   top-level folder of the repository (``sources/``, ``src/``, ``fmu_test/``, ...), anywhere in
   the text, and every backticked bare file name of a source kind (``fmu_core.c``,
   ``test_conformance.py``). ``<...>`` placeholders and ``*`` globs must match at least one
   file. Build outputs (``build/``, ``out/``, ``.venv/``) are not checked: make targets create
   them. A ``<file>.py::<test>`` reference must name a test function of that file.
2. The same for the backticked paths in the docstrings and comments of src/ and
   fmu_test/*.py, and for the paths they name without backticks.
3. No issue number (of a tracker the repository does not carry) and no commit hash outside
   CHANGELOG.md, which keeps the history: in docs/, README.md and every code folder.

The checkers are tested on made-up text too, so each of them is shown to fail.
"""
from __future__ import annotations

import ast
import functools
import io
import re
import tokenize
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

#: top-level folders that are not part of the product's tree: made by make, git, pytest
NOT_SOURCE = {"build", "out", ".venv", ".git", "__pycache__"}


def _skipped(name: str) -> bool:
    return name in NOT_SOURCE or name.endswith("cache")


@functools.lru_cache(maxsize=None)
def _top_folders() -> tuple[str, ...]:
    return tuple(sorted(p.name for p in REPO.iterdir() if p.is_dir() and not _skipped(p.name)))


def _files(folder: Path):
    """The files under folder (or the repository), without build outputs and caches."""
    for p in sorted(folder.iterdir()):
        if _skipped(p.name) or (folder == REPO and p.name.startswith(".git")
                                and p.name != ".gitignore"):
            continue
        if p.is_dir():
            yield from _files(p)
        elif p.is_file():
            yield p


#: a bare file name (no folder) of a kind that lives in the source tree; output kinds (.csv,
#: .md, .txt, .json, .xml, ...) are often files a run writes or files inside an FMU or archive
BARE_NAME = re.compile(r"^[\w.-]+\.(?:c|h|py|cmake|sh|toml|ssv|ssd|cff)$")
TICKS = re.compile(r"``(.+?)``|`([^`\n]+)`")
TEST_REF = re.compile(r"^(?P<file>[\w./-]*\.py)::(?P<name>\w+)")


@functools.lru_cache(maxsize=None)
def _basenames() -> frozenset[str]:
    return frozenset(p.name for p in _files(REPO))


def path_problems(text: str, *, backticked_only: bool = False) -> list[str]:
    """The repository paths named in text that do not exist, as readable problems."""
    tops = "|".join(re.escape(t) for t in _top_folders())
    path_re = re.compile(r"(?<![\w./<>*-])((?:%s)/[\w.\-/<>*]*(?:::\w+)?)" % tops)
    spans = [m.group(1) or m.group(2) for m in TICKS.finditer(text)]
    searched = spans if backticked_only else [text]
    named = {m.group(1).rstrip(".,:;") for s in searched for m in path_re.finditer(s)}
    for span in spans:
        for word in span.split():
            word = word.strip("\"'(),;:").split("::")[0]
            if "/" in word or not BARE_NAME.match(word):
                continue
            if word not in _basenames():
                named.add(word + "  (no file of that name in the repository)")
        for m in TEST_REF.finditer(span):
            named.add(m.group(0))
    problems = []
    for name in sorted(named):
        if name.endswith("(no file of that name in the repository)"):
            problems.append(name)
            continue
        path, _, test = name.partition("::")
        pattern = re.sub(r"<[^>]*>", "*", path)
        if "*" in pattern:
            if not any(REPO.glob(pattern.rstrip("/"))):
                problems.append(f"{name}  (matches no file)")
            continue
        target = REPO / pattern
        if "/" not in pattern:   # a test reference by file name alone
            hits = [p for p in (REPO / "fmu_test").glob(pattern)]
            target = hits[0] if hits else REPO / "fmu_test" / pattern
        if not target.exists():
            problems.append(f"{name}  (does not exist)")
        elif test and not re.search(r"^\s*(?:async\s+)?def %s\(" % re.escape(test),
                                    target.read_text(), re.M):
            problems.append(f"{name}  ({target.name} has no test {test})")
    return problems


def docs() -> list[Path]:
    return sorted((REPO / "docs").glob("*.md")) + [REPO / "README.md"]


def code_prose(path: Path) -> str:
    """The docstrings and comments of a Python file."""
    source = path.read_text()
    parts = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node, clean=False)
            if doc:
                parts.append(doc)
    parts += [t.string for t in tokenize.generate_tokens(io.StringIO(source).readline)
              if t.type == tokenize.COMMENT]
    return "\n".join(parts)


def python_files() -> list[Path]:
    return sorted((REPO / "src").rglob("*.py")) + sorted((REPO / "fmu_test").glob("*.py"))


def _rel(p: Path) -> str:
    return p.relative_to(REPO).as_posix()


@pytest.mark.parametrize("doc", docs(), ids=_rel)
def test_every_repository_path_a_document_names_exists(doc):
    problems = path_problems(doc.read_text())
    assert not problems, f"{_rel(doc)} names paths that are not in the repository:\n  " + \
        "\n  ".join(problems)


def test_every_backticked_path_in_the_code_docstrings_and_comments_exists():
    problems = [f"{_rel(f)}: {p}" for f in python_files()
                for p in path_problems(code_prose(f), backticked_only=True)]
    assert not problems, "backticked paths that are not in the repository:\n  " + \
        "\n  ".join(problems)


def test_every_path_the_code_docstrings_and_comments_name_exists():
    problems = [f"{_rel(f)}: {p}" for f in python_files() for p in path_problems(code_prose(f))]
    assert not problems, "paths that are not in the repository:\n  " + "\n  ".join(problems)


def test_the_path_check_finds_a_missing_path():
    text = ("See `sources/physics/wheel_soil.c`, `sources/physics/no_such_law.c`, "
            "`systems/soils/<name>.ssv`, `systems/soils/<name>.xyz`, `no_such_module.py`, "
            "`fmu_test/test_doc_paths.py::test_the_path_check_finds_a_missing_path`, "
            "`fmu_test/test_doc_paths.py::test_no_such_thing`, `build/not_built_yet.fmu`, "
            "`out/any.csv`, and in prose docs/no_such_page.md.")
    problems = path_problems(text)
    assert problems == [
        "docs/no_such_page.md  (does not exist)",
        "fmu_test/test_doc_paths.py::test_no_such_thing  (test_doc_paths.py has no test "
        "test_no_such_thing)",
        "no_such_module.py  (no file of that name in the repository)",
        "sources/physics/no_such_law.c  (does not exist)",
        "systems/soils/<name>.xyz  (matches no file)",
    ]
    assert path_problems("in prose docs/no_such_page.md", backticked_only=True) == []


# ---- no issue numbers, no commit hashes ---------------------------------------------------

# An issue number: the word issue (or PR, pull request) followed by a number, or a hash sign
# followed by one (the examples are in test_the_history_check_finds_issue_numbers_and_hashes).
ISSUE = re.compile(r"\bissue[s]?\s*#?\s*\d+|(?<![\w&#])#\d+\b|\bPR\s*#?\d+\b"
                   r"|\bpull request\s*#?\d+", re.I)
UUID = re.compile(r"\b[0-9a-fA-F]{8}(?:-[0-9a-fA-F]{4}){3}-[0-9a-fA-F]{12}\b")
HEX_WORD = re.compile(r"(?<![\w.-])[0-9a-f]{7,40}(?![\w-])")


def _is_hash(word: str) -> bool:
    """A commit hash (abbreviated or not): hex with a digit and a letter, and not a number in
    exponent notation that a double can hold (1000e10 is a number, 2e999 is no double)."""
    if not (re.search(r"[a-f]", word) and re.search(r"\d", word)):
        return False
    number = re.fullmatch(r"\d+e(\d+)", word)
    return not (number and int(number.group(1)) <= 308)


def history_marks(text: str) -> list[str]:
    """The issue numbers and commit hashes in text, with their line numbers."""
    found = []
    for n, line in enumerate(UUID.sub("", text).splitlines(), 1):
        found += [f"line {n}: {m.group(0)!r}" for m in ISSUE.finditer(line)]
        found += [f"line {n}: {m.group(0)!r} (a commit hash?)" for m in HEX_WORD.finditer(line)
                  if _is_hash(m.group(0))]
    return found


def _text_files(paths):
    for p in paths:
        try:
            yield p, p.read_text()
        except (UnicodeDecodeError, OSError):   # binary: figures, archives
            continue


#: Provenance notes of reference data name the commit of the OUTSIDE code that computed
#: them (what anyone needs to run it again): a hash there is no history of this repository.
PROVENANCE_DIR = Path(__file__).resolve().parent / "reference"


def _marks_in(paths) -> list[str]:
    """The history marks of the files, but this file's own (its checks' examples) and the
    commit hashes of the reference data's provenance notes (issue numbers count there too)."""
    here = Path(__file__).resolve()
    found = []
    for p, text in _text_files(paths):
        if p.resolve() == here:
            continue
        marks = history_marks(text)
        if p.resolve().parent == PROVENANCE_DIR and p.suffix == ".md":
            marks = [m for m in marks if not m.endswith("(a commit hash?)")]
        found += [f"{_rel(p)} {m}" for m in marks]
    return found


def test_the_history_check_finds_issue_numbers_and_hashes():
    text = ("fixed in iss" "ue 14, see Iss" "ue #5 and #" "12; also 9" "39adec and 250e7" "74.\n"
            "not these: 1e-12, 1000000, 8c4e810f-3df3-4a00-8276-176fa3c9f000, 0x9e3779b9, "
            "colour #1f77b4, section 3, 1000e10, deadbeef, fig12\n")
    # the expected marks split like the text, so that this file names no issue number itself
    assert history_marks(text) == ["line 1: 'iss" "ue 14'", "line 1: 'Iss" "ue #5'",
                                   "line 1: '#" "12'",
                                   "line 1: '939adec' (a commit hash?)",
                                   "line 1: '250e774' (a commit hash?)"]


def test_docs_and_readme_name_no_issue_numbers_or_commit_hashes():
    marks = _marks_in(docs() + sorted((REPO / "docs").rglob("*.txt")))
    assert not marks, "history belongs in CHANGELOG.md:\n  " + "\n  ".join(marks)


def _rest_of_repository() -> list[Path]:
    """Every file outside the folders checked on their own, CHANGELOG.md, docs/, README.md."""
    own = set(CODE_FOLDERS) | {"docs"}
    return [p for p in _files(REPO) if p.relative_to(REPO).parts[0] not in own
            and p.name not in ("CHANGELOG.md", "README.md")]


#: the code folders checked one by one (the rest of the repository is one more case)
CODE_FOLDERS = ["sources", "src", "scripts", "cmake", "fmu_test"]


@pytest.mark.parametrize("folder", CODE_FOLDERS + [pytest.param(None, id="rest")])
def test_the_code_names_no_issue_numbers_or_commit_hashes(folder):
    files = list(_files(REPO / folder)) if folder else _rest_of_repository()
    marks = _marks_in(files)
    assert not marks, "history belongs in CHANGELOG.md:\n  " + "\n  ".join(marks)
