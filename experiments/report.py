"""``legval report`` — the main job: run every experiment on its defaults, assemble one page.

Each section is an ordinary ``legval`` command run into ``report/<section>/`` (quick defaults;
``--full`` passes ``--full`` on; a command that takes ``--video`` is asked for
``report/<section>/video.mp4``). The report then *assembles* what the commands wrote —
figures (PNG/SVG), videos (MP4), tables (CSV), ledgers and results (JSON) — into
``report/index.html`` and ``report/results.json`` (every number on the page: each section's
JSON files and CSV rows, the docs ledgers and the provenance). It computes nothing itself. A section
whose command fails is shown as failed with its error, never silently dropped.

The sections are independent: they run concurrently, ``--jobs`` at a time (default: the cores
this process may use), each in its own worker process, the longest first. A section whose inputs
are unchanged since it last succeeded in this folder is reused, not rerun: its cache key
(:mod:`legval.experiments.common.cache`) holds the command's options, the legval version, the
sources it can import, the MuJoCo/NumPy/SciPy/Matplotlib versions and the contact settings, and
the page says "reused, computed at <date>". ``--no-cache`` recomputes every section.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import html
import importlib
import io
import json
import os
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
    wall_s: float = 0.0  # the run's wall time (s); for a reused section, that of the run it reuses
    error: str = ""
    files: list[str] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    reused: bool = False  # taken from the cache (experiments.common.cache), not rerun
    computed_at: str = ""  # ISO 8601 UTC time the results were computed
    cache: str = ""  # why the section was (re)computed, e.g. "changed: sources:legval.sim.biped"


#: expected wall time (s) of each section of the quick report, measured on 2 cores: the order in
#: which the sections start (longest first) when no earlier run of this folder says better
EXPECTED_S = {"standing": 30.0, "walking": 25.0, "friction": 20.0, "static-claims": 20.0,
              "static-figures": 8.0, "standing-claims": 8.0, "standing-figures": 5.0}


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval report``."""
    parser.set_defaults(out="report")
    parser.add_argument("--full", action="store_true",
                        help="run every experiment at full size (the complete atlas; slow)")
    parser.add_argument("--only", nargs="+", metavar="SECTION", choices=[s[0] for s in SECTIONS],
                        help="run only these sections")
    parser.add_argument("--jobs", type=int, default=None, metavar="N",
                        help="sections run at once, each in its own process (default: the cores this "
                             "process may use); 1 runs them one after another in this process")
    parser.add_argument("--no-cache", action="store_true",
                        help="recompute every section (default: reuse a section whose inputs are unchanged "
                             "since it last succeeded in this folder)")


def run_cli(args: argparse.Namespace) -> int:
    """Run the sections, write ``index.html`` and ``results.json``; exit 1 if a section failed."""
    from legval.theory.errors import InvalidParameterError

    out = Path(args.out)
    jobs = default_jobs() if args.jobs is None else args.jobs
    if jobs < 1:
        raise InvalidParameterError(f"--jobs must be >= 1; got {jobs}")
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    chosen = [s for s in SECTIONS if not args.only or s[0] in args.only]
    results = run_sections(chosen, out, args, jobs, use_cache=not getattr(args, "no_cache", False))
    wall = time.perf_counter() - t0
    docs = {name: _read_doc(name) for name in _DOCS}
    equations = equation_ledger_counts()
    prov = provenance({"full": bool(args.full), "sections": [r.id for r in results]},
                      wall_time_s=wall, jobs=jobs, reused=[r.id for r in results if r.reused])
    write_json(out / "results.json", {"provenance": prov, "sections": results, "docs": docs,
                                      "equations": equations})
    (out / "index.html").write_text(render_html(results, docs, prov, out, equations))
    failed = [r.id for r in results if r.status == "failed"]
    summary = {"report": str(out / "index.html"), "wall_time_s": round(wall, 1),
               "sections": {r.id: r.status for r in results},
               "reused": [r.id for r in results if r.reused]}
    print(json.dumps(summary, indent=2) if args.json else
          f"wrote {out / 'index.html'} in {wall:.1f} s; "
          + ", ".join(f"{r.id}: {r.status}" + (" (reused)" if r.reused else "") for r in results))
    return 1 if failed else 0


def default_jobs() -> int:
    """The number of cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@dataclass(frozen=True)
class _Plan:
    """One section, parsed: what to run and its cache key."""

    sid: str
    title: str
    argv: list[str]
    module: str | None  # None: the command is not implemented
    note: str  # e.g. options the command does not take
    key: dict[str, Any]
    why: str = ""  # why it runs (not reused): experiments.common.cache.lookup's reason


def _plan(sid: str, words: tuple[str, ...], title: str, out: Path, args: argparse.Namespace) -> _Plan:
    """Parse the section's command line (adding ``--video`` where the command takes it) and key it."""
    from legval.experiments import commands as cli
    from legval.experiments.common import cache

    folder = out / sid
    argv = [*words, "--out", str(folder)] + (["--quiet"] if args.quiet else [])
    if args.full:
        argv.append("--full")
    sub, unknown = cli.build_parser(argv).parse_known_args(argv + ["--video", str(folder / VIDEO)])
    if "--video" in unknown:  # the command writes no video: run it without the option
        sub, unknown = cli.build_parser(argv).parse_known_args(argv)
    else:
        argv += ["--video", str(folder / VIDEO)]
    if getattr(sub, "_missing", False):
        return _Plan(sid, title, argv, None, "", {})
    note = f"the command does not take {unknown}; ran without them" if unknown else ""
    key = cache.section_key(argv, [cli.__name__, sub._module])
    return _Plan(sid, title, [a for a in argv if a not in unknown], sub._module, note, key)


def run_sections(sections: Any, out: Path, args: argparse.Namespace, jobs: int,
                 use_cache: bool = True) -> list[SectionResult]:
    """Run (or reuse) the sections; the results in the order given.

    Sections whose cache record matches their key are reused (``use_cache``); the others run
    ``jobs`` at a time in worker processes, the longest expected first (``jobs == 1``: one after
    another in this process). Each one's terminal output is printed when it ends, in one piece.
    """
    from legval.experiments.common import cache

    results: dict[str, SectionResult] = {}
    todo: list[_Plan] = []
    for sid, words, title in sections:
        try:
            plan = _plan(sid, words, title, out, args)
        except SystemExit as exc:  # argparse rejected an option (e.g. --full unsupported)
            results[sid] = SectionResult(sid, title, "legval " + " ".join(words), "failed",
                                         error=f"argument error (exit {exc.code})")
            continue
        if plan.module is None:
            results[sid] = SectionResult(sid, title, "legval " + " ".join(plan.argv), "not implemented")
            continue
        rec, why = cache.lookup(out, sid, plan.key) if use_cache else (None, "--no-cache")
        if rec is not None:
            results[sid] = _collect(SectionResult(
                sid, title, rec.result["command"], rec.result["status"], float(rec.result["wall_s"]),
                rec.result.get("error", ""), reused=True, computed_at=rec.computed_at), out)
            continue
        cache.drop(out, sid)
        todo.append(dataclasses.replace(plan, why=why))
    todo.sort(key=lambda p: -_expected_s(out, p.sid))
    for plan, res, text in _execute_all(todo, jobs):
        res = _collect(res, out)
        res.cache = plan.why
        if text and not args.quiet:
            print(text, end="" if text.endswith("\n") else "\n",
                  file=sys.stderr if args.json else sys.stdout, flush=True)
        if res.status == "ok":
            rec = cache.store(out, plan.sid, plan.key, {"command": res.command, "status": res.status,
                                                        "wall_s": res.wall_s, "error": res.error},
                              res.files)
            res.computed_at = rec.computed_at
        results[plan.sid] = res
    return [results[sid] for sid, _, _ in sections if sid in results]


def _expected_s(out: Path, sid: str) -> float:
    """The section's wall time in this folder's last results.json, else :data:`EXPECTED_S`."""
    try:
        last = json.loads((out / "results.json").read_text())
        return float(next(r["wall_s"] for r in last["sections"] if r["id"] == sid))
    except (OSError, ValueError, KeyError, TypeError, StopIteration):
        return EXPECTED_S.get(sid, 10.0)


def _execute_all(plans: list[_Plan], jobs: int) -> Any:
    """Yield (plan, result, terminal output) for each plan as it ends."""
    if jobs <= 1 or len(plans) <= 1:
        for plan in plans:
            yield (plan, *_execute(plan))
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(max_workers=min(jobs, len(plans)),
                             mp_context=multiprocessing.get_context("fork")) as pool:
        futures = {pool.submit(_execute, plan): plan for plan in plans}
        for fut in as_completed(futures):
            yield (futures[fut], *fut.result())


def _execute(plan: _Plan) -> tuple[SectionResult, str]:
    """Run one section's command; (its result without files/data, what it printed)."""
    from legval.experiments import commands as cli

    res = SectionResult(plan.sid, plan.title, "legval " + " ".join(plan.argv), "ok", error=plan.note)
    buf = io.StringIO()
    t0 = time.perf_counter()
    try:
        with contextlib.redirect_stdout(buf):
            sub = cli.build_parser(plan.argv).parse_args(plan.argv)
            code = importlib.import_module(sub._module).run_cli(sub)
        if code:
            res.status, res.error = "failed", f"exit code {code}. {res.error}"
    except SystemExit as exc:  # argparse rejected an option
        res.status, res.error = "failed", f"argument error (exit {exc.code})"
    except Exception as exc:  # noqa: BLE001 - shown on the page, never hidden
        res.status, res.error = "failed", f"{type(exc).__name__}: {exc}"
    res.wall_s = time.perf_counter() - t0
    return res, buf.getvalue()


def _collect(res: SectionResult, out: Path) -> SectionResult:
    """Fill in the files the section's folder holds and the data the page shows."""
    folder = out / res.id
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
                   f"<td class='{r.status.split()[0]}'>{r.status}{_reused(r)}</td>"
                   f"<td>{r.wall_s:.1f} s</td></tr>"
                   for r in results)
    return f"<table><tr><th>section</th><th>status</th><th>wall time</th></tr>{rows}</table>"


def _reused(r: SectionResult) -> str:
    """", reused, computed at <date>" for a section taken from the cache, else ""."""
    return f", reused, computed at {html.escape(r.computed_at)}" if r.reused else ""


def _section_html(r: SectionResult, out: Path) -> str:
    parts = [f"<h2 id='{r.id}'>{html.escape(r.title)}</h2>",
             f"<p><code>{html.escape(r.command)}</code> — <span class='{r.status.split()[0]}'>"
             f"{r.status}</span> in {r.wall_s:.1f} s{_reused(r)}</p>"]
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

