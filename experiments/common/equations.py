"""The equation ledger ``docs/equations.md``: read it and count its statuses.

The ledger has one section per paper, headed ``## <authors> ...`` where ``<authors>`` is one of
:data:`PAPERS` (``Bolotnik & Kumakshev``, ``Beletsky & Golubitskaya``), each with one table

    | eq. | what it is | status | evidence |

and one row per numbered equation of the paper, in order. The status is one of :data:`STATUSES`.
The evidence cites tests as ``tests/<path>.py::<test name>`` in backticks and links rows of
``docs/errata.md`` as ``errata «<eq. cell of that row>»`` (a row of the errata ledger is named by
its first cell, which is unique within its paper's table).

The docs (``docs/`` of the repository) are installed with the package as ``legval.docs``
(pyproject's ``package-dir`` mapping and ``package-data``): :func:`doc_text` reads them through
:mod:`importlib.resources`, so a wheel installed anywhere reads its own copy, and a checkout or an
editable install reads ``docs/`` itself. Every reader here takes the packaged copy by default.

Standard library only, so that the report can import it without the scientific stack.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

#: the package the docs are installed as (``docs/`` of the repository)
DOCS_PACKAGE = "legval.docs"
#: the equation ledger and the errata ledger, by their names in :data:`DOCS_PACKAGE`
LEDGER = "equations.md"
ERRATA = "errata.md"

#: the four statuses of a ledger row
STATUSES = ("confirmed", "corrected", "definition", "not checked")

#: paper key -> the authors that open its section headings (in the ledger and in docs/errata.md)
PAPERS = {"bolotnik-kumakshev": "Bolotnik & Kumakshev", "beletsky-golubitskaya": "Beletsky & Golubitskaya"}


def paper_of_heading(line: str) -> str | None:
    """The paper key of a ``## `` heading that opens with a paper's authors, else None."""
    for key, authors in PAPERS.items():
        if line[3:].startswith(authors):
            return key
    return None


#: an equation number in parentheses, e.g. ``(2.19)``
_NUMBER = re.compile(r"\((\d+)\.(\d+)\)")
#: a cited test: `tests/…/test_x.py::test_name` (optionally [param]) inside backticks
_CITED_TEST = re.compile(r"`(tests/[\w/]+\.py)::(\w+)(?:\[[^\]`]*\])?`")
#: a link to a row of docs/errata.md
_ERRATA_LINK = re.compile(r"errata «([^»]+)»")
#: a cell separator: a pipe not escaped as ``\|``
_PIPE = re.compile(r"(?<!\\)\|")


@dataclass(frozen=True)
class LedgerRow:
    """One row of the equation ledger.

    Attributes:
        number: the equation number without parentheses, e.g. ``"2.19"``.
        what: what the equation is, in a few words.
        status: one of :data:`STATUSES`.
        evidence: the evidence cell as written (Markdown).
        line: its line number in the file (1-based).
    """

    number: str
    what: str
    status: str
    evidence: str
    line: int

    @property
    def tests(self) -> list[tuple[str, str]]:
        """The tests the evidence cites, as (path, function name)."""
        return _CITED_TEST.findall(self.evidence)

    @property
    def errata(self) -> list[str]:
        """The errata rows the evidence links (their first cells)."""
        return [link.strip() for link in _ERRATA_LINK.findall(self.evidence)]


@dataclass(frozen=True)
class PaperLedger:
    """The table of one paper: its paper key, the section title and the rows in file order."""

    key: str
    title: str
    rows: tuple[LedgerRow, ...]


def _cells(line: str) -> list[str] | None:
    """The cells of a Markdown table row, or None when ``line`` is not one."""
    s = line.strip()
    if not (s.startswith("|") and s.endswith("|")):
        return None
    return [c.strip() for c in _PIPE.split(s[1:-1])]


def _is_header_or_rule(cells: list[str]) -> bool:
    return cells[0] == "eq." or all(set(c) <= set("-: ") for c in cells)


def parse_ledger(text: str) -> dict[str, PaperLedger]:
    """Parse the text of an equation ledger; keyed by paper (:data:`PAPERS`), in file order.

    Raises:
        ValueError: a table row outside a paper's section, a row without four cells, an equation
            cell that is not ``(N.M)``, an unknown status, or two sections for one paper — naming
            the line.
    """
    papers: dict[str, PaperLedger] = {}
    key, title, rows = None, "", []

    def close() -> None:
        if key is not None:
            papers[key] = PaperLedger(key, title, tuple(rows))

    for lineno, line in enumerate(text.splitlines(), start=1):
        if line.startswith("## "):
            close()
            key = paper_of_heading(line)
            if key is None:
                raise ValueError(f"line {lineno}: a paper's heading must open with its authors, one of "
                                 f"{', '.join(PAPERS.values())}; got {line!r}")
            title, rows = line[3:].strip(), []
            if key in papers:
                raise ValueError(f"line {lineno}: a second section for paper {key}")
            continue
        cells = _cells(line)
        if cells is None or _is_header_or_rule(cells):
            continue
        if key is None:
            raise ValueError(f"line {lineno}: a table row before any paper's heading")
        if len(cells) != 4:
            raise ValueError(f"line {lineno}: a ledger row has 4 cells (eq., what it is, status, "
                             f"evidence); got {len(cells)}")
        m = _NUMBER.fullmatch(cells[0])
        if not m:
            raise ValueError(f"line {lineno}: the eq. cell must be an equation number like (2.19); "
                             f"got {cells[0]!r}")
        if cells[2] not in STATUSES:
            raise ValueError(f"line {lineno}: status must be one of {', '.join(STATUSES)}; "
                             f"got {cells[2]!r}")
        rows.append(LedgerRow(f"{m.group(1)}.{m.group(2)}", cells[1], cells[2], cells[3], lineno))
    close()
    return papers


def doc_names() -> list[str]:
    """The names of the docs the package ships (``equations.md``, ``errata.md``, ...), sorted."""
    return sorted(f.name for f in resources.files(DOCS_PACKAGE).iterdir() if f.name.endswith(".md"))


def doc_text(name: str) -> str:
    """The text of the packaged doc ``name`` (e.g. ``"errata.md"``), UTF-8.

    Raises:
        FileNotFoundError: the package ships no doc of that name (:func:`doc_names` lists them).
    """
    doc = resources.files(DOCS_PACKAGE).joinpath(name)
    if not doc.is_file():
        raise FileNotFoundError(2, f"{DOCS_PACKAGE} ships no {name!r} (it has {', '.join(doc_names())})",
                                name)
    return doc.read_text(encoding="utf-8")


def _text(path: str | Path | None, default: str) -> str:
    """The text of the file at ``path``, or of the packaged doc ``default`` when ``path`` is None."""
    return doc_text(default) if path is None else Path(path).read_text(encoding="utf-8")


def read_ledger(path: str | Path | None = None) -> dict[str, PaperLedger]:
    """:func:`parse_ledger` of the file at ``path`` (UTF-8; default: the packaged ``equations.md``)."""
    return parse_ledger(_text(path, LEDGER))


def equation_counts(path: str | Path | None = None) -> dict[str, dict[str, int]]:
    """How many equations of each paper have each status: {paper key: {status: count}}, of the
    ledger at ``path`` (default: the packaged ``equations.md``).

    Every status of :data:`STATUSES` is present (0 where unused), in that order.

    Raises:
        ValueError: the ledger is malformed (see :func:`parse_ledger`).
    """
    counts = {}
    for key, paper in read_ledger(path).items():
        counts[key] = {s: sum(r.status == s for r in paper.rows) for s in STATUSES}
    return counts


def equation_numbers(text: str) -> list[str]:
    """The equation numbers of a paper's text, unique, in numeric order.

    Every parenthesized ``(N.M)`` counts: in these papers each number the text cites is one it
    tags, so the cited and the tagged numbers are the same set.
    """
    found = {(int(a), int(b)) for a, b in _NUMBER.findall(text)}
    return [f"{a}.{b}" for a, b in sorted(found)]


def errata_entries(path: str | Path | None = None) -> dict[str, set[str]]:
    """The rows of ``docs/errata.md`` (the file at ``path``; default: the packaged copy) by paper:
    {paper key: {first cells}}.

    Raises:
        ValueError: a table row outside a paper's section (before any heading, or under a
            ``## `` heading that names no paper of :data:`PAPERS`).
    """
    entries: dict[str, set[str]] = {}
    key = None
    for lineno, line in enumerate(_text(path, ERRATA).splitlines(), start=1):
        if line.startswith("## "):
            key = paper_of_heading(line)
            continue
        cells = _cells(line)
        if cells is None or _is_header_or_rule(cells):
            continue
        if key is None:
            raise ValueError(f"line {lineno}: an errata row outside a paper's section")
        entries.setdefault(key, set()).add(cells[0])
    return entries


#: kinds of an errata row, by the parenthesis that closes its first ("eq.") cell: a row marked
#: "(note, …)" or "(… note, …)" is a note; "(simulation evidence for …)" supports the row(s)
#: above it; any other row is a correction of the printed text (a misprint or a false statement)
ERRATA_KINDS = ("correction", "note", "evidence")
_ERRATA_KIND = re.compile(r"\(([^()]*\b(note|evidence)\b[^()]*)\)\s*$")


@dataclass(frozen=True)
class ErrataRow:
    """One row of ``docs/errata.md``.

    Attributes:
        paper: the paper key (:data:`PAPERS`). eq: the first cell (without the kind's
            parenthesis). kind: one of :data:`ERRATA_KINDS`. printed, corrected, evidence: the
            other cells as written (Markdown). line: its line number (1-based).
    """

    paper: str
    eq: str
    kind: str
    printed: str
    corrected: str
    evidence: str
    line: int


def parse_errata(text: str) -> list[ErrataRow]:
    """The rows of an errata ledger (four cells: eq. | printed | corrected | evidence), in file order.

    Raises:
        ValueError: a table row outside a paper's section or without four cells, naming the line.
    """
    rows: list[ErrataRow] = []
    key = None
    for lineno, line in enumerate(text.splitlines(), start=1):
        if line.startswith("## "):
            key = paper_of_heading(line)
            continue
        cells = _cells(line)
        if cells is None or _is_header_or_rule(cells):
            continue
        if key is None:
            raise ValueError(f"line {lineno}: an errata row outside a paper's section")
        if len(cells) != 4:
            raise ValueError(f"line {lineno}: an errata row has 4 cells (eq., printed, corrected, "
                             f"evidence); got {len(cells)}")
        m = _ERRATA_KIND.search(cells[0])
        kind = "correction" if m is None else m.group(2)
        eq = cells[0] if m is None else cells[0][:m.start()].strip()
        rows.append(ErrataRow(key, eq, kind, cells[1], cells[2], cells[3], lineno))
    return rows


def errata_counts(text: str) -> dict[str, dict[str, int]]:
    """Per paper, how many errata rows are of each kind of :data:`ERRATA_KINDS` (0 where none)."""
    counts = {key: dict.fromkeys(ERRATA_KINDS, 0) for key in PAPERS}
    for row in parse_errata(text):
        counts[row.paper][row.kind] += 1
    return counts
