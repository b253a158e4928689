"""The docs ledgers on the report page: Markdown rendered by markdown-it-py (CommonMark with
tables), the errata as a digest, the versions a static document was measured with.
"""

from __future__ import annotations

import html
import re
from functools import cache, lru_cache

from legval.experiments.common.equations import PAPERS, parse_errata


@cache
def _md():
    from markdown_it import MarkdownIt

    return MarkdownIt("commonmark", {"html": False, "typographer": False}).enable("table")


#: a word emphasized with single asterisks: *holds*
_EMPHASIS = re.compile(r"(?<![^\s(])\*[A-Za-z][^*\n]*?[A-Za-z]\*(?![\w*])")
#: bold text ending in a starred symbol: **x*** (bold x*)
_BOLD_STAR = re.compile(r"\*\*([^*\s][^*]*?)\*\*\*")
#: a lone asterisk after a symbol: x*, θ*₁, c*₂, x_*
_MATH_STAR = re.compile(r"(?<=[^\s*\\])\*(?!\*)")


def _escape_stars(part: str) -> str:
    """:func:`math_stars` on text outside code spans."""
    part = _BOLD_STAR.sub(lambda m: f"**{m.group(1)}\\***", part)
    kept = _EMPHASIS.findall(part)
    pieces = _EMPHASIS.split(part)
    pieces = [_MATH_STAR.sub(r"\\*", piece) for piece in pieces]
    return "".join(x for pair in zip(pieces, [*kept, ""], strict=True) for x in pair)


def math_stars(text: str) -> str:
    """Escape the asterisks of the papers' notation (x*, θ*₁, x_*, F*) so that Markdown does not
    read them as emphasis; ``**bold**``, ``*word*`` emphasis and code spans are kept."""
    parts = re.split(r"(`[^`\n]*`)", text)
    return "".join(part if k % 2 else _escape_stars(part) for k, part in enumerate(parts))


@lru_cache(maxsize=64)
def to_html(text: str, shift: int = 1) -> str:
    """Markdown -> HTML; headings are moved down ``shift`` levels (a doc's ``#`` becomes ``<h2>``
    when shift is 1) and the first heading is dropped (the page gives its own). Memoized per
    process (a pure function of its arguments): the report redraws its page, docs included, as
    each section ends."""
    out = _md().render(math_stars(text))
    out = re.sub(r"<h1>.*?</h1>\n?", "", out, count=1)

    def down(m: re.Match) -> str:
        level = min(int(m.group(2)) + shift, 6)
        return f"<{m.group(1)}h{level}>"

    return re.sub(r"<(/?)h([1-6])>", down, out)


def inline(text: str) -> str:
    """One cell of Markdown -> inline HTML (no paragraph)."""
    return _md().renderInline(math_stars(text))


def title(text: str, default: str) -> str:
    """The first ``# `` heading of a Markdown document (plain text)."""
    m = re.search(r"^# (.+)$", text, re.M)
    return m.group(1).strip() if m else default


def measured_versions(text: str) -> str:
    """The first paragraph of a ``## Versions …`` section ('' when there is none)."""
    m = re.search(r"^## Versions[^\n]*\n+(.+?)(?:\n\n|\n## |\Z)", text, re.S | re.M)
    return " ".join(m.group(1).split()) if m else ""


def measured_mujoco(text: str) -> str:
    """The mujoco version a static document states it was measured with ('' if none)."""
    m = re.search(r"mujoco (\d+\.\d+(?:\.\d+)?)", measured_versions(text))
    return m.group(1) if m else ""


_EVIDENCE = re.compile(r"`([^`]+)`")


def errata_digest(text: str) -> str:
    """The errata ledger as a digest: per paper one line per correction (equation, printed,
    corrected), notes apart, evidence as numbered footnotes (the test or command IDs)."""
    rows = parse_errata(text)
    notes: list[str] = []
    parts = []
    for key, authors in PAPERS.items():
        mine = [r for r in rows if r.paper == key]
        if not mine:
            continue
        for kind, head in (("correction", "Corrections (misprints and false statements)"),
                           ("note", "Notes (not misprints)"), ("evidence", "Simulation evidence for rows "
                                                                           "above")):
            sel = [r for r in mine if r.kind == kind]
            if not sel:
                continue
            body = []
            for r in sel:
                cited = _EVIDENCE.findall(r.evidence)
                notes.append(", ".join(f"<code>{html.escape(e)}</code>" for e in cited)
                             or inline(r.evidence))
                n = len(notes)
                body.append(f"<tr class='{kind}'><td "
                            f"class='eq'>{inline(r.eq)}</td><td>{inline(r.printed)}</td>"
                            f"<td>{inline(r.corrected)}</td><td class='fn'><a href='#ev{n}' "
                            f"id='evr{n}'>[{n}]</a>"
                            "</td></tr>")
            parts.append(f"<h3>{html.escape(authors)}: {head} ({len(sel)})</h3>"
                         "<table class='errata'><colgroup><col class='c-eq'><col class='c-pr'><col "
                         "class='c-co'>"
                         "<col class='c-fn'></colgroup><tr><th>eq. / place</th><th>printed</th>"
                         "<th>correct</th><th>ev.</th></tr>" + "".join(body) + "</table>")
    foot = "".join(f"<li id='ev{k}'><a href='#evr{k}'>↑</a> {n}</li>" for k, n in enumerate(notes, 1))
    return "\n".join(parts) + f"<h3>Evidence</h3><ol class='footnotes'>{foot}</ol>"
