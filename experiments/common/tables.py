"""The summary tables an experiment declares for the report page, as plain data in its own JSON
(``"tables"``, :data:`TABLES_KEY`): for each table the CSV whose rows it shows (one line a row),
the CSV linked as the full table, the caption and the columns (header with unit, CSV key, how the
cell is written: :class:`CellFormat`, scale, significant figures). The page only renders what a
section's JSON declares (``legval.experiments.page.tables``); where an experiment shows groups of
rows (worst values and counts) it writes the grouped rows as a CSV of its own, with each group's
verdict (:func:`~legval.experiments.common.targets.Verdict.of_group`).

A declaration is checked where the experiment makes it: an unknown cell format, a column key or
header that is empty, a non-positive number of significant figures or a non-finite scale raises
:class:`~legval.theory.errors.InvalidParameterError` naming the field.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

from legval.theory.errors import InvalidParameterError

#: the JSON key under which an experiment writes its summary tables' declarations
TABLES_KEY = "tables"


def num(v: float | str | None, digits: int = 4) -> str:
    """A number to ``digits`` significant figures (scientific below 1e-3 or from 1e5; 3 then);
    '—' for missing or NaN."""
    if v is None or v == "":
        return "—"
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v)
    if math.isnan(x):
        return "—"
    if math.isinf(x):
        return "∞" if x > 0 else "−∞"
    if x == 0:
        return "0"
    if abs(x) < 1e-3 or abs(x) >= 1e5:
        return f"{x:.{digits - 1}e}".replace("e-0", "e-").replace("e+0", "e").replace("e+", "e") \
            .replace("-", "−")
    return f"{x:.{digits}g}".replace("-", "−")


class CellFormat(enum.Enum):
    """How a table cell shows its CSV value (the value is the name written to the JSON)."""

    NUMBER = "number"      #: the value × scale to ``digits`` significant figures ('—' when missing)
    TEXT = "text"          #: the CSV text as it is
    YES_NO = "yes-no"      #: ``True``/``False`` as ✓ yes / ✗ no
    PORTRAIT = "portrait"  #: a phase portrait (theory.standing.Portrait value) as the papers' letter а–д
    DEGREES = "degrees"    #: the CSV text followed by °


@dataclass(frozen=True)
class Column:
    """One column of a summary table.

    Attributes:
        header: its heading, with the unit (``"F* (N)"``).
        key: the CSV column it shows.
        format: :class:`CellFormat` (its value as text is accepted and checked).
        scale: a number is shown × scale (e.g. 1e3 for ms from s). digits: its significant figures.

    Raises:
        InvalidParameterError: an unknown format, an empty header or key, digits < 1 or a
            non-finite or zero scale.
    """

    header: str
    key: str
    format: CellFormat = CellFormat.NUMBER
    scale: float = 1.0
    digits: int = 4

    def __post_init__(self) -> None:
        if not isinstance(self.format, CellFormat):
            known = ", ".join(f.value for f in CellFormat)
            try:
                object.__setattr__(self, "format", CellFormat(self.format))
            except ValueError:
                raise InvalidParameterError(
                    f"a table column's format must be one of {known}; got format={self.format!r} "
                    f"(column {self.header!r})") from None
        for name in ("header", "key"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise InvalidParameterError(f"a table column's {name} must be a non-empty string; got "
                                            f"{name}={getattr(self, name)!r}")
        if isinstance(self.digits, bool) or not isinstance(self.digits, int) or self.digits < 1:
            raise InvalidParameterError(f"a table column's digits must be an integer >= 1; got "
                                        f"digits={self.digits!r} (column {self.header!r})")
        if not (isinstance(self.scale, int | float) and math.isfinite(self.scale) and self.scale != 0):
            raise InvalidParameterError(f"a table column's scale must be a finite non-zero number; got "
                                        f"scale={self.scale!r} (column {self.header!r})")

    def as_json(self) -> dict[str, Any]:
        """The column as the experiment writes it."""
        return {"header": self.header, "key": self.key, "format": self.format.value,
                "scale": self.scale, "digits": self.digits}

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> Column:
        """The inverse of :meth:`as_json` (checked as the constructor checks)."""
        return cls(header=d["header"], key=d["key"], format=d.get("format", CellFormat.NUMBER.value),
                   scale=d.get("scale", 1.0), digits=d.get("digits", 4))


def col(header: str, key: str, scale: float = 1.0, digits: int = 4) -> Column:
    """A numeric column ``key`` shown × ``scale`` to ``digits`` significant figures."""
    return Column(header, key, CellFormat.NUMBER, scale, digits)


def text(header: str, key: str, format: CellFormat = CellFormat.TEXT) -> Column:
    """A column that shows the CSV text of ``key`` (``format``: TEXT, YES_NO, PORTRAIT, DEGREES)."""
    return Column(header, key, format)


@dataclass(frozen=True)
class SummaryTable:
    """A summary table of a section: one line per row of the CSV ``rows``.

    Attributes:
        rows: the CSV file (in the section's folder, beside the JSON that declares it) whose rows
            the table shows, header first.
        caption: what the table shows (the page adds how many lines and the link).
        columns: :class:`Column` s, in order.
        source: the CSV linked as the full table, whose rows the page counts (a grouped table's
            ungrouped CSV); None: ``rows`` itself.

    Raises:
        InvalidParameterError: a file name that is empty or not a ``.csv``, an empty caption, no
            columns.
    """

    rows: str
    caption: str
    columns: tuple[Column, ...]
    source: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "columns", tuple(self.columns))
        for name in ("rows", "source"):
            v = getattr(self, name)
            if v is None and name == "source":
                continue
            if not isinstance(v, str) or not v.endswith(".csv") or v == ".csv":
                raise InvalidParameterError(f"a summary table's {name} must name a .csv file; got "
                                            f"{name}={v!r}")
        if not isinstance(self.caption, str) or not self.caption:
            raise InvalidParameterError(f"a summary table's caption must be a non-empty string; got "
                                        f"caption={self.caption!r} (rows {self.rows!r})")
        if not self.columns or not all(isinstance(c, Column) for c in self.columns):
            raise InvalidParameterError(f"a summary table needs at least one Column; got "
                                        f"columns={self.columns!r} (rows {self.rows!r})")

    @property
    def linked(self) -> str:
        """The CSV linked as the full table: :attr:`source`, else :attr:`rows`."""
        return self.source or self.rows

    def as_json(self) -> dict[str, Any]:
        """The declaration as the experiment writes it."""
        return {"rows": self.rows, "source": self.source, "caption": self.caption,
                "columns": [c.as_json() for c in self.columns]}

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> SummaryTable:
        """The inverse of :meth:`as_json` (checked as the constructor checks)."""
        return cls(rows=d["rows"], caption=d["caption"],
                   columns=tuple(Column.from_json(c) for c in d["columns"]), source=d.get("source"))


#: which runner stepped the row's MuJoCo run ("loop": one robot, the servo solved at each step's
#: own state; sim.biped.LOOP_RUNNER)
RUNNER = text("runner", "runner")
#: what a caption adds for a table with the :data:`RUNNER` column
RUNNER_NOTE = ("; runner: what stepped the row's MuJoCo run (loop: one robot at a time, the servo solved at "
               "each step's own state)")


def with_runner(table: SummaryTable) -> SummaryTable:
    """``table`` ending in the :data:`RUNNER` column, its caption saying what that column is."""
    return replace(table, caption=table.caption + RUNNER_NOTE, columns=(*table.columns, RUNNER))


def as_json(tables: Sequence[SummaryTable]) -> list[dict[str, Any]]:
    """The declarations as the experiment writes them under :data:`TABLES_KEY`."""
    return [t.as_json() for t in tables]


__all__ = ["RUNNER", "RUNNER_NOTE", "TABLES_KEY", "CellFormat", "Column", "SummaryTable", "as_json", "col",
           "text", "with_runner"]
