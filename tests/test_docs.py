"""docs/: every piece of evidence the errata ledger and the contact-model study cite exists."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ("errata.md", "contact-model.md")
#: `tests/…/test_x.py::test_name` (optionally [param]) inside backticks
CITED_TEST = re.compile(r"`(tests/[\w/]+\.py)::(\w+)(?:\[[^\]`]*\])?`")
#: a file of the repository cited alone: `tests/….py`, `scripts/….py`, `models/….xml`, …
CITED_FILE = re.compile(r"`((?:tests|scripts|models|sim|theory|controllers|experiments)/[\w/]+\.(?:py|xml))`")


def _citations() -> list[tuple[str, str, str]]:
    found = []
    for doc in DOCS:
        text = (ROOT / "docs" / doc).read_text(encoding="utf-8")
        found += [(doc, path, name) for path, name in CITED_TEST.findall(text)]
    return found


def test_the_docs_cite_tests() -> None:
    # the ledger has about 45 rows, most with a test id; a regex that stopped matching would make
    # the check below vacuous
    assert len(_citations()) >= 30


@pytest.mark.parametrize("doc, path, name", _citations(), ids=lambda v: str(v))
def test_cited_test_exists(doc: str, path: str, name: str) -> None:
    source = ROOT / path
    assert source.is_file(), f"{doc} cites {path}, which does not exist"
    assert re.search(rf"^\s*def {name}\(", source.read_text(encoding="utf-8"), re.M), \
        f"{doc} cites {path}::{name}, which is not defined there"


def test_cited_files_exist() -> None:
    cited = [(doc, path) for doc in DOCS
             for path in CITED_FILE.findall((ROOT / "docs" / doc).read_text(encoding="utf-8"))]
    assert cited, "the docs cite files (models/biped.xml, scripts/contact_study.py, ...): the regex matches"
    missing = [c for c in cited if not (ROOT / c[1]).is_file()]
    assert not missing, f"cited files that do not exist: {missing}"


def _ladder_rows(text: str) -> dict[tuple[str, str], list[str]]:
    """(settings, case) -> cells of the contact study's table rows in ``text``."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 12 and cells[0][:1] in "12345678" and " x=" in cells[1]:
            rows[(cells[0], cells[1])] = cells[2:]
    return rows


#: the heading of the ladder table made on mujoco 4.2.0; the table before it is 4.0.1's
LADDER_420 = "#### The ladder on mujoco 4.2.0"


def _documented_ladders() -> dict[str, dict[tuple[str, str], list[str]]]:
    """mujoco version -> the contact study's table docs/contact-model.md prints for it."""
    text = (ROOT / "docs" / "contact-model.md").read_text(encoding="utf-8")
    before, after = text.split(LADDER_420, 1)
    return {"4.0.1": _ladder_rows(before), "4.2.0": _ladder_rows(after.split("\n## ", 1)[0])}


@pytest.mark.slow
def test_contact_study_regenerates_the_documented_table(tmp_path) -> None:
    # the script on the installed release (about 10-20 s on 2 cores), against the table the doc
    # prints for that release: the rows where the foot holds at λ = 0.5 reproduce to the printed
    # digit; the rows where it slips from the start or the run diverges run away (the doc says so)
    # and reproduce their verdicts, H or S per λ
    import subprocess
    import sys

    import mujoco

    tables = _documented_ladders()
    assert all(len(t) == 32 for t in tables.values()), {v: len(t) for v, t in tables.items()}
    if mujoco.__version__ not in tables:
        pytest.skip(f"docs/contact-model.md has the ladder for mujoco {sorted(tables)}; installed "
                    f"{mujoco.__version__}")
    doc = tables[mujoco.__version__]
    subprocess.run([sys.executable, str(ROOT / "scripts" / "contact_study.py"), "--out", str(tmp_path)],
                   check=True, capture_output=True, timeout=600)
    new = _ladder_rows((tmp_path / "contact_study.md").read_text(encoding="utf-8"))
    assert doc.keys() == new.keys()
    for key, cells in doc.items():
        verdicts = [c[-1] for c in cells[4:9]]
        assert verdicts == [c[-1] for c in new[key][4:9]], key
        if verdicts[0] == "H":  # the foot holds at λ = 0.5: a settled run, every digit reproduces
            assert cells == new[key], key
    assert sum(cells[4].endswith("H") for cells in doc.values()) >= 4, \
        "the chosen settings hold at λ = 0.5 in its 4 cases: the digit-for-digit branch runs"
