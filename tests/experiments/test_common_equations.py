"""experiments/common/equations.py: the parser and the status counts of the equation ledger."""

from __future__ import annotations

import ast
import json
import sys
from pathlib import Path

import pytest

from legval.experiments.common import equations
from legval.experiments.common.equations import (
    STATUSES,
    equation_counts,
    equation_numbers,
    errata_entries,
    parse_ledger,
    read_ledger,
)

ROOT = Path(__file__).resolve().parents[2]

SMALL = """# Ledger

Some text with a number (9.9) outside any table.

## Bolotnik & Kumakshev, first paper

| eq. | what it is | status | evidence |
|---|---|---|---|
| (1.1) | \\|x\\| ≤ 1 | confirmed | `tests/a.py::test_a`, `tests/b.py::test_b[case-1]` |
| (1.2) | a rule | definition | definition of the rule |
| (1.10) | a law | corrected | errata «(1.10), sign»: `tests/a.py::test_c` |

## Beletsky & Golubitskaya, second paper

| eq. | what it is | status | evidence |
|---|---|---|---|
| (2.1) | a law | not checked | needs a model we do not have |
| (2.2) | a law | corrected | errata «§2 text» and errata «(2.2)» |
"""


def test_parse_ledger_reads_rows_in_order(tmp_path):
    ledger = parse_ledger(SMALL)
    assert list(ledger) == ["bolotnik-kumakshev", "beletsky-golubitskaya"]
    first = ledger["bolotnik-kumakshev"]
    assert first.title == "Bolotnik & Kumakshev, first paper"
    assert [r.number for r in first.rows] == ["1.1", "1.2", "1.10"]
    assert first.rows[0].what == "\\|x\\| ≤ 1", "an escaped pipe stays inside its cell"
    assert first.rows[0].tests == [("tests/a.py", "test_a"), ("tests/b.py", "test_b")]
    assert first.rows[2].errata == ["(1.10), sign"] and first.rows[2].line == 11
    assert ledger["beletsky-golubitskaya"].rows[1].errata == ["§2 text", "(2.2)"]
    path = tmp_path / "ledger.md"
    path.write_text(SMALL, encoding="utf-8")
    assert read_ledger(path) == ledger


def test_equation_counts_per_paper_and_status(tmp_path):
    path = tmp_path / "ledger.md"
    path.write_text(SMALL, encoding="utf-8")
    counts = equation_counts(path)
    assert counts == {
        "bolotnik-kumakshev": {"confirmed": 1, "corrected": 1, "definition": 1, "not checked": 0},
        "beletsky-golubitskaya": {"confirmed": 0, "corrected": 1, "definition": 0, "not checked": 1}}
    assert all(list(c) == list(STATUSES) for c in counts.values()), "every status, in order"


def test_equation_counts_of_the_repository_ledger():
    counts = equation_counts(ROOT / "docs" / "equations.md")
    numbers = json.loads((ROOT / "tests" / "data" / "equation_numbers.json").read_text(encoding="utf-8"))
    assert {s: sum(c.values()) for s, c in counts.items()} == {s: len(v) for s, v in numbers.items()}


@pytest.mark.parametrize("bad, match", [
    ("| (1.1) | a | confirmed | x |", "before any paper"),
    ("## Bolotnik & Kumakshev P\n| (1.1) | a | done | x |", "status must be one of"),
    ("## Bolotnik & Kumakshev P\n| 1.1 | a | confirmed | x |", "equation number like"),
    ("## Bolotnik & Kumakshev P\n| (1.1) | a | confirmed |", "4 cells"),
    ("## Some paper\n| (1.1) | a | confirmed | x |",
     r"line 1: a paper's heading must open with its authors, one of Bolotnik & Kumakshev, "
     r"Beletsky & Golubitskaya; got '## Some paper'"),
    ("## Bolotnik & Kumakshev P\n| (1.1) | a | confirmed | x |\n## Beletsky & Golubitskaya Q\n"
     "## Bolotnik & Kumakshev again", "line 4: a second section for paper bolotnik-kumakshev"),
], ids=["no-heading", "status", "number", "cells", "unknown-paper-heading", "two-sections"])
def test_malformed_ledger_raises_naming_the_line(bad, match, tmp_path):
    with pytest.raises(ValueError, match=match):
        parse_ledger(bad)
    path = tmp_path / "bad.md"
    path.write_text(bad, encoding="utf-8")
    with pytest.raises(ValueError, match=r"line \d+"):
        equation_counts(path)


def test_equation_numbers_are_unique_and_in_numeric_order():
    text = "$$ a = b \\quad (1.10) $$ see (1.2) and (1.2); (2.1) (1.9) (0,15 м) (фиг. 5,1) (3.1.2)"
    # (3.1.2) is no equation number: "(3.1" is not closed; "1.2)" is not opened
    assert equation_numbers(text) == ["1.2", "1.9", "1.10", "2.1"]


def test_errata_entries_by_paper(tmp_path):
    entries = errata_entries(ROOT / "docs" / "errata.md")
    assert set(entries) == {"bolotnik-kumakshev", "beletsky-golubitskaya"}
    assert "(3.19), f1" in entries["bolotnik-kumakshev"] and "(2.8)" in entries["beletsky-golubitskaya"]
    assert "(2.8)" not in entries["bolotnik-kumakshev"], "each row belongs to its own paper"
    assert "eq." not in entries["bolotnik-kumakshev"], "the header row is not an entry"
    bad = tmp_path / "errata.md"
    bad.write_text("# E\n| eq. | a |\n|---|---|\n| (1.1) | b |\n", encoding="utf-8")
    with pytest.raises(ValueError, match="line 4: an errata row outside a paper"):
        errata_entries(bad)
    # a section whose heading names no known paper is outside every paper, too
    bad.write_text("# E\n## Bolotnik & Kumakshev\n| (1.1) | b |\n## Some paper\n| (2.1) | c |\n",
                   encoding="utf-8")
    with pytest.raises(ValueError, match="line 5: an errata row outside a paper"):
        errata_entries(bad)


def test_module_depends_only_on_the_standard_library():
    tree = ast.parse(Path(equations.__file__).read_text(encoding="utf-8"))
    imported = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    imported |= {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert imported and imported <= set(sys.stdlib_module_names) | {"__future__"}, imported


def test_the_readers_take_the_packaged_docs_by_default():
    """Without a path, the readers read the docs the package ships (legval.docs, here the checkout's
    docs/ itself): the same text, the same counts and rows as the repository's files."""
    for name in ("equations.md", "errata.md", "contact-model.md"):
        assert equations.doc_text(name) == (ROOT / "docs" / name).read_text(encoding="utf-8"), name
    assert set(equations.doc_names()) == {p.name for p in (ROOT / "docs").glob("*.md")}
    assert equation_counts() == equation_counts(ROOT / "docs" / "equations.md")
    assert read_ledger() == read_ledger(ROOT / "docs" / "equations.md")
    assert errata_entries() == errata_entries(ROOT / "docs" / "errata.md")
    with pytest.raises(FileNotFoundError, match="ships no 'nothing.md'.*equations.md"):
        equations.doc_text("nothing.md")
