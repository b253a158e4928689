"""docs/equations.md stays whole: one row per numbered equation of each paper, and its evidence exists.

The equation numbers come from ``tests/data/equation_numbers.json``: every ``(N.M)`` of each
paper's text, listed once with ``legval.experiments.common.equations.equation_numbers`` and keyed
by paper (``bolotnik-kumakshev``: 73 numbers, ``beletsky-golubitskaya``: 30).

Each check is a function that returns the problems it finds, so that it is also run on broken
ledgers below and shown to find them.
"""

from __future__ import annotations

import ast
import functools
import json
import re
from pathlib import Path

from legval.experiments.common.equations import (
    STATUSES,
    PaperLedger,
    errata_entries,
    parse_ledger,
    read_ledger,
)

ROOT = Path(__file__).resolve().parents[1]
LEDGER = ROOT / "docs" / "equations.md"
ERRATA = ROOT / "docs" / "errata.md"
NUMBERS = ROOT / "tests" / "data" / "equation_numbers.json"

#: how a definition row says which kind it is (the first words of its evidence)
DEFINITION_KINDS = ("definition", "restatement", "model assumption")
#: a cited experiment: `legval <command> ...`
CITED_COMMAND = re.compile(r"`legval [a-z][^`]*`")
_CITATION = re.compile(r"`[^`]*`|errata «[^»]*»")


def _numbers() -> dict[str, list[str]]:
    return json.loads(NUMBERS.read_text(encoding="utf-8"))


@functools.cache
def _functions(path: Path) -> frozenset[str]:
    """Names of the functions defined anywhere in a Python file (parsed with ast)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    return frozenset(n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef))


# ------------------------------------------------------------------------------------------
# The checks (each returns a list of problems)
# ------------------------------------------------------------------------------------------


def row_problems(ledger: dict[str, PaperLedger], numbers: dict[str, list[str]]) -> list[str]:
    """Each paper has its table, with exactly one row per equation number, in the paper's order."""
    problems = [f"no table for paper {s}" for s in numbers if s not in ledger]
    problems += [f"a table for paper {s}, which is not in the list" for s in ledger if s not in numbers]
    for paper in set(ledger) & set(numbers):
        got = [r.number for r in ledger[paper].rows]
        want = numbers[paper]
        missing = [n for n in want if n not in got]
        extra = [n for n in got if n not in want]
        doubled = sorted({n for n in got if got.count(n) > 1})
        problems += [f"{paper}: no row for ({n})" for n in missing]
        problems += [f"{paper}: a row for ({n}), which the paper does not number" for n in extra]
        problems += [f"{paper}: more than one row for ({n})" for n in doubled]
        if not (missing or extra or doubled) and got != want:
            problems.append(f"{paper}: rows out of the paper's order")
    return problems


def citation_problems(ledger: dict[str, PaperLedger], root: Path) -> list[str]:
    """Every cited `tests/…py::name` is a file of the repository defining a function ``name``."""
    problems = []
    for key, paper in ledger.items():
        for row in paper.rows:
            for path, name in row.tests:
                file = root / path
                if not file.is_file():
                    problems.append(f"{key} ({row.number}): cites {path}, which does not exist")
                elif name not in _functions(file):
                    problems.append(f"{key} ({row.number}): cites {path}::{name}, not defined there")
    return problems


def errata_problems(ledger: dict[str, PaperLedger], errata: dict[str, set[str]]) -> list[str]:
    """Every corrected row links an errata entry; every link names an entry of its paper."""
    problems = []
    for key, paper in ledger.items():
        entries = errata.get(key, set())
        for row in paper.rows:
            if row.status == "corrected" and not row.errata:
                problems.append(f"{key} ({row.number}): corrected, but links no errata entry")
            problems += [f"{key} ({row.number}): links errata «{e}», which docs/errata.md lacks"
                         for e in row.errata if e not in entries]
    return problems


def evidence_problems(ledger: dict[str, PaperLedger]) -> list[str]:
    """A confirmed row cites a test or an experiment; a not-checked row gives its reason; a
    definition row says which kind of definition it is; a corrected row cites a test."""
    problems = []
    for key, paper in ledger.items():
        for row in paper.rows:
            where = f"{key} ({row.number})"
            words = _CITATION.sub(" ", row.evidence).split()
            experiment = CITED_COMMAND.search(row.evidence)
            if row.status in ("confirmed", "corrected") and not (row.tests or experiment):
                problems.append(f"{where}: {row.status}, but cites no test or experiment")
            if row.status == "not checked" and len(words) < 3:
                problems.append(f"{where}: not checked, without a reason")
            if row.status == "definition" and not row.evidence.lower().startswith(DEFINITION_KINDS):
                problems.append(f"{where}: a definition row says which ({', '.join(DEFINITION_KINDS)})")
            if not row.what:
                problems.append(f"{where}: says nothing about what the equation is")
    return problems


# ------------------------------------------------------------------------------------------
# The ledger
# ------------------------------------------------------------------------------------------


def test_number_list_has_both_papers():
    numbers = _numbers()
    # the papers number 73 and 30 equations; a truncated or empty list would make the checks
    # below vacuous
    assert {s: len(v) for s, v in numbers.items()} == {"bolotnik-kumakshev": 73,
                                                       "beletsky-golubitskaya": 30}


def test_one_row_per_equation():
    assert row_problems(read_ledger(LEDGER), _numbers()) == []


def test_cited_tests_exist():
    ledger = read_ledger(LEDGER)
    # most rows cite a test: a citation pattern that stopped matching would make this vacuous
    assert sum(len(r.tests) for p in ledger.values() for r in p.rows) >= 80
    assert citation_problems(ledger, ROOT) == []


def test_errata_links_exist():
    ledger = read_ledger(LEDGER)
    assert any(r.errata for p in ledger.values() for r in p.rows), "the ledger links errata"
    assert errata_problems(ledger, errata_entries(ERRATA)) == []


def test_every_row_gives_its_evidence():
    assert evidence_problems(read_ledger(LEDGER)) == []


def test_every_status_is_known():
    ledger = read_ledger(LEDGER)
    assert {r.status for p in ledger.values() for r in p.rows} <= set(STATUSES)


# ------------------------------------------------------------------------------------------
# The checks find what they are meant to find
# ------------------------------------------------------------------------------------------

BROKEN = """## Bolotnik & Kumakshev, a broken table

| eq. | what it is | status | evidence |
|---|---|---|---|
| (1.1) | a law | confirmed | `tests/test_equation_ledger.py::test_one_row_per_equation` |
| (1.3) | a law | confirmed | `tests/test_equation_ledger.py::no_such_test` |
| (1.3) | a law | confirmed | `tests/no_such_file.py::test_x` |
| (2.1) | a law | corrected | the printed sign is wrong |
| (2.2) | a law | corrected | errata «(9.9), no such row»: `tests/test_docs.py::test_cited_files_exist` |
| (2.3) | a law | not checked | `tests/test_equation_ledger.py::test_one_row_per_equation` |
| (2.4) | a law | definition | it is what it is |
| (2.5) | a law | confirmed | looks right |
"""
BROKEN_NUMBERS = {"bolotnik-kumakshev": ["1.1", "1.2", "1.3", "2.1", "2.2", "2.3", "2.4"],
                  "beletsky-golubitskaya": ["1.1"]}
BROKEN_ERRATA = {"bolotnik-kumakshev": {"(2.1)", "(3.19), f1"}}


def test_broken_ledger_is_keyed_by_paper():
    # the checks below are only meaningful if the broken ledger parses into the paper they expect
    assert list(parse_ledger(BROKEN)) == ["bolotnik-kumakshev"]


def test_checks_find_missing_doubled_and_extra_rows():
    problems = row_problems(parse_ledger(BROKEN), BROKEN_NUMBERS)
    assert set(problems) == {"no table for paper beletsky-golubitskaya",
                             "bolotnik-kumakshev: no row for (1.2)",
                             "bolotnik-kumakshev: more than one row for (1.3)",
                             "bolotnik-kumakshev: a row for (2.5), which the paper does not number"}
    assert row_problems(parse_ledger(BROKEN), {"beletsky-golubitskaya": ["1.1"]}) == [
        "no table for paper beletsky-golubitskaya",
        "a table for paper bolotnik-kumakshev, which is not in the list"]
    swapped = """## Bolotnik & Kumakshev, rows swapped
| (1.2) | a law | definition | definition of it |
| (1.1) | a law | definition | definition of it |
"""
    assert row_problems(parse_ledger(swapped), {"bolotnik-kumakshev": ["1.1", "1.2"]}) == [
        "bolotnik-kumakshev: rows out of the paper's order"]


def test_checks_find_missing_tests_and_errata():
    ledger = parse_ledger(BROKEN)
    assert citation_problems(ledger, ROOT) == [
        "bolotnik-kumakshev (1.3): cites tests/test_equation_ledger.py::no_such_test, not defined there",
        "bolotnik-kumakshev (1.3): cites tests/no_such_file.py, which does not exist"]
    assert errata_problems(ledger, BROKEN_ERRATA) == [
        "bolotnik-kumakshev (2.1): corrected, but links no errata entry",
        "bolotnik-kumakshev (2.2): links errata «(9.9), no such row», which docs/errata.md lacks"]
    # an entry of the other paper does not count: links are looked up in their own paper's table
    assert errata_problems(ledger, {"beletsky-golubitskaya": {"(9.9), no such row"}}) == [
        "bolotnik-kumakshev (2.1): corrected, but links no errata entry",
        "bolotnik-kumakshev (2.2): links errata «(9.9), no such row», which docs/errata.md lacks"]
    assert errata_problems(ledger, {"bolotnik-kumakshev": {"(9.9), no such row"}}) == [
        "bolotnik-kumakshev (2.1): corrected, but links no errata entry"]


def test_checks_find_rows_without_evidence_or_reason():
    assert evidence_problems(parse_ledger(BROKEN)) == [
        "bolotnik-kumakshev (2.1): corrected, but cites no test or experiment",
        "bolotnik-kumakshev (2.3): not checked, without a reason",
        "bolotnik-kumakshev (2.4): a definition row says which (definition, restatement, "
        "model assumption)",
        "bolotnik-kumakshev (2.5): confirmed, but cites no test or experiment"]
