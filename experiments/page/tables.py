"""Summary tables of the report page, as the experiments declared them: each section's JSON may hold
``"tables"`` (:mod:`legval.experiments.common.tables`): for each table the CSV whose rows it shows,
the CSV it links as the full table, its caption and its columns. The page renders those rows, numbers
to the declared significant figures, and marks each line by the verdict its experiment wrote in the
row's ``verdict`` column; it holds no experiment's file name, caption or grouping. A CSV no
declaration names is linked without a summary. Standard library and the declarations' types only.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import PurePosixPath
from typing import Any

from legval.experiments.common.tables import TABLES_KEY, CellFormat, Column, SummaryTable, num

Row = dict[str, str]

#: portrait values of the CSVs (theory.standing.Portrait) -> the papers' letters а–д
CYRILLIC = {"a": "а", "b": "б", "v": "в", "g": "г", "d": "д"}
#: the page's mark of a row from the verdict its experiment wrote in the CSV's ``verdict`` column
#: (legval.experiments.common.targets.Verdict); a row without one is shown unmarked
MARKS = {"failed": "fail", "not judged": "baseline", "passed": ""}


def _f(v: str) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _number(c: Column, v: str) -> str:
    return num(_f(v) * c.scale if v not in ("", None) else None, c.digits)


#: how a cell of each format shows its CSV text
_SHOW: dict[CellFormat, Callable[[Column, str], str]] = {
    CellFormat.NUMBER: _number,
    CellFormat.TEXT: lambda c, v: str(v),
    CellFormat.YES_NO: lambda c, v: {"True": "✓ yes", "False": "✗ no"}.get(v, v or "—"),
    CellFormat.PORTRAIT: lambda c, v: CYRILLIC.get(v, v),
    CellFormat.DEGREES: lambda c, v: f"{v}°",
}


def cell(c: Column, row: Row) -> str:
    """The cell of column ``c`` in a CSV row."""
    return _SHOW[c.format](c, row.get(c.key, ""))


def verdict_mark(r: Row) -> str:
    """The mark of a row: its experiment's verdict (:data:`MARKS`)."""
    return MARKS.get(r.get("verdict", ""), "")


@dataclass(frozen=True)
class Declared:
    """A section's summary table as its JSON declared it, with its CSVs' paths in the report
    folder (``<section>/<file>``): ``rows`` shown, ``link`` linked as the full table."""

    table: SummaryTable
    rows: str
    link: str


def declared(data: Mapping[str, Any]) -> dict[str, Declared]:
    """The summary tables a section's JSON files declare (``data``: {report path of the JSON: its
    content}), keyed by the report path of the CSV each links; the CSVs are beside their JSON.

    Raises:
        InvalidParameterError: a declaration that does not read back
            (:meth:`SummaryTable.from_json`).
    """
    out: dict[str, Declared] = {}
    for path, content in data.items():
        if not (isinstance(content, dict) and isinstance(content.get(TABLES_KEY), list)):
            continue
        folder = PurePosixPath(path).parent
        for d in content[TABLES_KEY]:
            t = SummaryTable.from_json(d)
            link = str(folder / t.linked)
            out[link] = Declared(t, str(folder / t.rows), link)
    return out


@dataclass(frozen=True)
class Table:
    """A rendered summary: caption, headers, cell rows and their marks, rows in the linked CSV."""

    caption: str
    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    marks: tuple[str, ...]
    csv_rows: int


def _dicts(rows: list[list[str]]) -> list[Row]:
    return [dict(zip(rows[0], r, strict=False)) for r in rows[1:]] if rows else []


def summarize(table: SummaryTable, rows: list[list[str]],
              linked: list[list[str]] | None = None) -> Table | None:
    """The summary of the CSV rows ``rows`` (header first) as ``table`` declares it; ``linked``: the
    rows of the CSV linked as the full table (None: ``rows`` itself), counted in the caption's note.
    None when ``rows`` is empty (the CSV is missing or unreadable)."""
    if not rows:
        return None
    shown = _dicts(rows)
    full = shown if linked is None else _dicts(linked)
    return Table(table.caption, tuple(c.header for c in table.columns),
                 tuple(tuple(cell(c, r) for c in table.columns) for r in shown),
                 tuple(verdict_mark(r) for r in shown), len(full))


__all__ = ["CYRILLIC", "MARKS", "Declared", "Table", "cell", "declared", "num", "summarize", "verdict_mark"]
