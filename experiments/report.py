"""``legval report`` — the main job: run every experiment on its defaults, assemble one page.

Each section is an ordinary ``legval`` command run into ``report/<section>/`` (quick defaults;
``--full`` passes ``--full`` on; a command that takes ``--video`` is asked for
``report/<section>/video.mp4``). The report then *assembles* what the commands wrote —
figures (PNG/SVG), videos (MP4), tables (CSV), ledgers and results (JSON) — into
``report/index.html`` and ``report/results.json`` (every number on the page: each section's
JSON files and CSV rows, the docs ledgers and the provenance). It computes nothing itself. A section
whose command fails is shown as failed with its error, never silently dropped.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import html
import importlib
import json
import re
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from legval.experiments.common.equations import PAPERS, STATUSES, equation_counts
from legval.experiments.common.provenance import provenance, write_json

#: (section id, command words, title) in page order
SECTIONS: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("static-figures", ("figures", "static"),
     "Bolotnik & Kumakshev — the atlas of F*(x) (Figs. 2–6)"),
    ("static-claims", ("claims", "static"), "Bolotnik & Kumakshev — claims ledger"),
    ("friction", ("friction",), "Two-link leg in MuJoCo vs the analytic optimum"),
    ("standing-figures", ("figures", "standing"),
     "Beletsky & Golubitskaya — portraits and regions (Figs. 2–7)"),
    ("standing-claims", ("claims", "standing"), "Beletsky & Golubitskaya — claims ledger"),
    ("standing", ("standing",), "Biped on one leg in MuJoCo: balance, R_z, lift-off"),
    ("walking", ("walking",), "Walking in place in MuJoCo"),
    ("spatial", ("spatial",), "Spatial walk along NX in MuJoCo (j = 1): lateral motion vs walking in place"),
)

_DOCS = ("equations.md", "errata.md", "contact-model.md")

#: file name of the video a section's command is asked for (``--video``), when it takes one
VIDEO = "video.mp4"


@dataclass
class SectionResult:
    """What one section's command produced."""

    id: str
    title: str
    command: str
    status: str  # "ok", "failed", "not implemented"
    wall_s: float = 0.0
    error: str = ""
    files: list[str] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval report``."""
    parser.set_defaults(out="report")
    parser.add_argument("--full", action="store_true",
                        help="run every experiment at full size (the complete atlas; slow)")
    parser.add_argument("--only", nargs="+", metavar="SECTION", choices=[s[0] for s in SECTIONS],
                        help="run only these sections")


def run_cli(args: argparse.Namespace) -> int:
    """Run the sections, write ``index.html`` and ``results.json``; exit 1 if a section failed."""
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    # with --json, stdout carries the summary alone: the sections' own lines go to stderr
    with contextlib.redirect_stdout(sys.stderr) if args.json else contextlib.nullcontext():
        results = [_run_section(sid, words, title, out, args) for sid, words, title in SECTIONS
                   if not args.only or sid in args.only]
    wall = time.perf_counter() - t0
    docs = {name: _read_doc(name) for name in _DOCS}
    equations = equation_ledger_counts()
    prov = provenance({"full": bool(args.full), "sections": [r.id for r in results]},
                      wall_time_s=wall)
    write_json(out / "results.json", {"provenance": prov, "sections": results, "docs": docs,
                                      "equations": equations})
    (out / "index.html").write_text(render_html(results, docs, prov, out, equations))
    failed = [r.id for r in results if r.status == "failed"]
    summary = {"report": str(out / "index.html"), "wall_time_s": round(wall, 1),
               "sections": {r.id: r.status for r in results}}
    print(json.dumps(summary, indent=2) if args.json else
          f"wrote {out / 'index.html'} in {wall:.1f} s; "
          + ", ".join(f"{r.id}: {r.status}" for r in results))
    return 1 if failed else 0


def _run_section(sid: str, words: tuple[str, ...], title: str, out: Path,
                 args: argparse.Namespace) -> SectionResult:
    from legval.experiments import commands as cli

    folder = out / sid
    argv = [*words, "--out", str(folder)] + (["--quiet"] if args.quiet else [])
    if args.full:
        argv.append("--full")
    res = SectionResult(sid, title, "legval " + " ".join(argv), "ok")
    t0 = time.perf_counter()
    try:
        sub, unknown = cli.build_parser(argv).parse_known_args(argv + ["--video", str(folder / VIDEO)])
        if "--video" in unknown:  # the command writes no video: run it without the option
            sub, unknown = cli.build_parser(argv).parse_known_args(argv)
        else:
            res.command += f" --video {folder / VIDEO}"
        if getattr(sub, "_missing", False):
            res.status = "not implemented"
            return res
        if unknown:
            res.error = f"the command does not take {unknown}; ran without them"
        code = importlib.import_module(sub._module).run_cli(sub)
        if code:
            res.status, res.error = "failed", f"exit code {code}. {res.error}"
    except SystemExit as exc:  # argparse rejected an option (e.g. --full unsupported)
        res.status, res.error = "failed", f"argument error (exit {exc.code})"
    except Exception as exc:  # noqa: BLE001 - shown on the page, never hidden
        res.status, res.error = "failed", f"{type(exc).__name__}: {exc}"
    res.wall_s = time.perf_counter() - t0
    res.files = sorted(str(p.relative_to(out)) for p in folder.rglob("*") if p.is_file()) \
        if folder.exists() else []
    res.data = {f: json.loads((out / f).read_text()) for f in res.files if f.endswith(".json")}
    res.data |= {f: _csv_excerpt(out / f) for f in res.files if _is_table(f)}
    return res


#: rows of each CSV shown on the page (and copied into results.json; the CSV has them all)
TABLE_ROWS = 40
#: CSVs that hold plotted data (dense curves, grids): linked from the page, not tabulated
DATA_SUFFIXES = ("_curves.csv", "_regimes.csv")


def _is_table(f: str) -> bool:
    """True for a CSV the page shows as a table (an agreement/result table, not plot data)."""
    return f.endswith(".csv") and not f.endswith(DATA_SUFFIXES)


def _csv_excerpt(path: Path) -> list[list[str]]:
    """The header and the first :data:`TABLE_ROWS` rows of a CSV: exactly the cells the page shows
    (the full table stays in the CSV file, linked from the page)."""
    return _csv_rows(path)[:TABLE_ROWS + 1]


def _csv_rows(path: Path) -> list[list[str]]:
    """The rows of a CSV file (header first); ``#`` lines (e.g. ``# provenance: {...}``) are comments."""
    try:
        with open(path, newline="") as fh:
            return list(csv.reader(line for line in fh if not line.startswith("#")))
    except OSError:
        return []


def _doc_path(name: str) -> Path | None:
    for root in (Path.cwd(), Path(__file__).resolve().parent.parent):
        path = root / "docs" / name
        if path.exists():
            return path
    return None


def _read_doc(name: str) -> str:
    path = _doc_path(name)
    return path.read_text() if path is not None else f"(docs/{name} not found)"


def equation_ledger_counts() -> dict[str, dict[str, int]]:
    """Per paper, how many equations of ``docs/equations.md`` are confirmed, corrected, definitions
    or not checked ({} when the ledger is not found)."""
    path = _doc_path("equations.md")
    return equation_counts(path) if path is not None else {}


def _equations_table(counts: dict[str, dict[str, int]]) -> str:
    if not counts:
        return ""
    head = "".join(f"<th>{html.escape(s)}</th>" for s in STATUSES)
    rows = "".join(f"<tr><td>{html.escape(PAPERS.get(k, k))}</td>"
                   + "".join(f"<td>{c[s]}</td>" for s in STATUSES) + f"<td>{sum(c.values())}</td></tr>"
                   for k, c in counts.items())
    return ("<p>Numbered equations of each paper by status (<a href='#equations.md'>the equation "
            "ledger</a>):</p>"
            f"<table><tr><th>paper</th>{head}<th>all</th></tr>{rows}</table>")


# --------------------------------------------------------------------------------------------
# HTML assembly
# --------------------------------------------------------------------------------------------

_CSS = """
body{font-family:system-ui,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}
h1{border-bottom:2px solid #444} h2{margin-top:2em;border-bottom:1px solid #aaa}
table{border-collapse:collapse;margin:1em 0;font-size:0.9em} td,th{border:1px solid #ccc;padding:3px 6px}
th{background:#eee} .ok{color:#070} .failed{color:#b00} .confirmed{background:#e6f6e6}
.contradicted{background:#fbe3e3} .qualified{background:#fff5d6} .error{background:#eee}
img{max-width:100%;border:1px solid #ddd;margin:0.5em 0} video{max-width:100%}
pre{background:#f6f6f6;padding:0.5em;overflow-x:auto;font-size:0.85em}
"""


def render_html(results: list[SectionResult], docs: dict[str, str], prov: dict[str, Any],
                out: Path, equations: dict[str, dict[str, int]] | None = None) -> str:
    """The report page; links (relative to ``out``) the files each section wrote."""
    body = ["<h1>legval report</h1>",
            "<p>Two classic analytic results of walking-robot mechanics checked in MuJoCo. "
            "Every number below was produced by the command shown in its section.</p>",
            _toc(results), _equations_table(equations or {})]
    for r in results:
        body.append(_section_html(r, out))
    for name, text in docs.items():
        body.append(f"<h2 id='{name}'>docs/{html.escape(name)}</h2>{markdown_to_html(text)}")
    body.append("<h2 id='provenance'>Provenance</h2><pre>"
                + html.escape(json.dumps(prov, indent=2, sort_keys=True)) + "</pre>")
    return ("<!doctype html><html><head><meta charset='utf-8'><title>legval report</title>"
            f"<style>{_CSS}</style></head><body>" + "\n".join(body) + "</body></html>\n")


def _toc(results: list[SectionResult]) -> str:
    rows = "".join(f"<tr><td><a href='#{r.id}'>{html.escape(r.title)}</a></td>"
                   f"<td class='{r.status.split()[0]}'>{r.status}</td><td>{r.wall_s:.1f} s</td></tr>"
                   for r in results)
    return f"<table><tr><th>section</th><th>status</th><th>wall time</th></tr>{rows}</table>"


def _section_html(r: SectionResult, out: Path) -> str:
    parts = [f"<h2 id='{r.id}'>{html.escape(r.title)}</h2>",
             f"<p><code>{html.escape(r.command)}</code> — <span class='{r.status.split()[0]}'>"
             f"{r.status}</span> in {r.wall_s:.1f} s</p>"]
    if r.error:
        parts.append(f"<pre>{html.escape(r.error)}</pre>")
    for f in r.files:
        if f.endswith(".png"):
            parts.append(f"<figure><img src='{html.escape(f)}' alt='{html.escape(f)}'>"
                         f"<figcaption>{html.escape(f)}</figcaption></figure>")
        elif f.endswith(".mp4"):
            parts.append(f"<figure><video controls muted preload='auto' src='{html.escape(f)}'></video>"
                         f"<figcaption>{html.escape(f)}</figcaption></figure>")
    for payload in r.data.values():
        if isinstance(payload, dict) and "claims" in payload:
            parts.append(_claims_table(payload["claims"]))
    for f in r.files:
        if _is_table(f):
            parts.append(f"<p><a href='{html.escape(f)}'>{html.escape(f)}</a></p>")
            parts.append(_csv_table(out / f))
    parts.append("<p>Files: " + ", ".join(f"<a href='{html.escape(f)}'>{html.escape(f)}</a>"
                                          for f in r.files) + "</p>")
    return "\n".join(parts)


def _claims_table(claims: list[dict[str, Any]]) -> str:
    rows = "".join(
        f"<tr class='{html.escape(str(c.get('verdict')))}'><td>{html.escape(str(c.get('ref')))}</td>"
        f"<td>{html.escape(str(c.get('statement')))}</td><td>{html.escape(str(c.get('verdict')))}</td>"
        f"<td>{html.escape(str(c.get('summary')))}</td></tr>" for c in claims)
    return ("<table><tr><th>ref</th><th>statement</th><th>verdict</th><th>evidence</th></tr>"
            f"{rows}</table>")


def _csv_table(path: Path, max_rows: int = TABLE_ROWS) -> str:
    rows = _csv_rows(path)
    if not rows:
        return ""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in rows[0])
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>"
                   for row in rows[1:max_rows + 1])
    more = f"<p>… {len(rows) - 1 - max_rows} more rows in the CSV</p>" if len(rows) - 1 > max_rows else ""
    return f"<table><tr>{head}</tr>{body}</table>{more}"


def markdown_to_html(text: str) -> str:
    r"""Minimal Markdown (headings, pipe tables with ``\|`` escapes, paragraphs, code spans, bold)
    for the docs ledgers."""
    out, table, para = [], [], []

    def flush() -> None:
        if table:
            cells = [[c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", row.strip().strip("|"))]
                     for row in table if not set(row.replace("|", "").strip()) <= set("-: ")]
            head = "".join(f"<th>{_inline(c)}</th>" for c in cells[0])
            body = "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>"
                           for r in cells[1:])
            out.append(f"<table><tr>{head}</tr>{body}</table>")
            table.clear()
        if para:
            out.append(f"<p>{_inline(' '.join(para))}</p>")
            para.clear()

    for line in text.splitlines():
        if line.startswith("|"):
            if para:
                flush()
            table.append(line)
            continue
        if table:
            flush()
        if line.startswith("#"):
            flush()
            level = min(len(line) - len(line.lstrip("#")) + 1, 6)
            out.append(f"<h{level}>{_inline(line.lstrip('#').strip())}</h{level}>")
        elif not line.strip():
            flush()
        else:
            para.append(line)
    flush()
    return "\n".join(out)


def _inline(s: str) -> str:
    s = html.escape(s)
    s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
    return re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", s)  # non-greedy: bold text may hold a lone *

