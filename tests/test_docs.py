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
