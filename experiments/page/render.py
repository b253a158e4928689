"""The report page ``report/index.html``: a headline panel, then one section per command with its
figures (captioned), videos and summary tables, the errata digest, the equation ledger, the
contact model (static documentation) and the provenance.

The page only arranges what the commands wrote; every link is relative to the report folder.
"""

from __future__ import annotations

import csv
import enum
import html
import json
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from legval.experiments.common import registry
from legval.experiments.common.equations import PAPERS, STATUSES
from legval.experiments.page import captions, headline, markdown, tables

#: the marker before the MuJoCo version matrix in docs/contact-model.md (scripts/version_matrix.py writes it)
VERSION_MATRIX = "<!-- version-matrix: begin -->"
#: docs shown on the page: file -> (anchor, whether it is static documentation measured once)
DOCS = {"errata.md": ("errata", False), "equations.md": ("equations", False),
        "contact-model.md": ("contact-model", True)}


class SectionStatus(enum.StrEnum):
    """A section's state on the page (a string enum: written to results.json as its value)."""

    OK = "ok"
    FAILED = "failed"
    NOT_IMPLEMENTED = "not implemented"
    SKIPPED = "skipped"  #: an optional extra it needs is not installed
    RUNNING = "running"  #: the report is still being written
    PENDING = "pending"  #: not started yet


@dataclass(frozen=True)
class SectionResult:
    """What one section's command produced."""

    id: str
    title: str
    command: str
    status: SectionStatus
    wall_s: float = 0.0
    error: str = ""
    note: str = ""  # how it ran, not an error: e.g. the options its command does not take
    files: list[str] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    reused: bool = False  # taken from the report folder's cache, not rerun
    computed_at: str = ""  # ISO 8601 UTC time the results were computed
    cache: str = ""  # why the section was (re)computed, e.g. "changed: sources:legval.sim.biped"


def esc(s: Any) -> str:
    return html.escape(str(s), quote=True)


def csv_rows(path: Path) -> list[list[str]]:
    """The rows of a CSV file (header first); ``#`` lines are comments; [] if unreadable."""
    try:
        with open(path, newline="") as fh:
            return list(csv.reader(line for line in fh if not line.startswith("#")))
    except OSError:
        return []


# --------------------------------------------------------------------------------------------
# Headline
# --------------------------------------------------------------------------------------------

def _shown(f: headline.Figure) -> str:
    vals = [tables.num(v * f.scale, f.digits) if f.count is None else str(int(v)) for v in f.values]
    text = " … ".join(vals) if len(vals) > 1 else vals[0]
    if f.count is not None:
        text += f"/{f.count}"
    return text + (f" {f.unit}" if f.unit else "")


def _mark(passed: bool | None) -> str:
    if passed is None:
        return "<span class='mark base' title='baseline for comparison'>baseline</span>"
    return ("<span class='mark pass' title='target met'>✓ pass</span>" if passed
            else "<span class='mark fail' title='target missed'>✗ fail</span>")


def _plural(n: int, word: str) -> str:
    """``word`` for one, ``word + "s"`` otherwise."""
    return word if n == 1 else word + "s"


def headline_html(results: Sequence[SectionResult], errata_text: str,
                  equations: dict[str, dict[str, int]]) -> str:
    """The panel at the top: per paper the verdicts, errata and equations; per experiment its key
    figures beside the targets with a pass/fail mark, each linking to its section."""
    data = {r.id: r.data for r in results}
    status = {r.id: r.status for r in results}
    cards = []
    for p in headline.papers(data, errata_text, equations):
        c, e, q = p.claims, p.errata, p.equations
        sid = p.section
        if status.get(sid) == "ok":
            verdicts = " · ".join(
                f"<b class='v-{v}' data-count='{v}' data-source='{esc(p.claims_source)}'>{c[v]}</b> {v}"
                for v in headline.VERDICTS if c[v] or v != "error")
        else:
            verdicts = f"<span class='running'>{esc(status.get(sid, 'not run'))}</span>"
        errata = (f"<b data-errata='{p.key}:correction'>{e.get('correction', 0)}</b> misprints/false "
                  f"statements · "
                  f"<b data-errata='{p.key}:note'>{e.get('note', 0)}</b> {_plural(e.get('note', 0), 'note')}"
                  + (f" · <b data-errata='{p.key}:evidence'>{e['evidence']}</b> simulation-evidence "
                     f"{_plural(e['evidence'], 'row')}"
                     if e.get("evidence") else "")) if e else "—"
        eqs = (" · ".join(f"<b data-equations='{p.key}:{s}'>{q[s]}</b> {s}" for s in STATUSES)
               + f" (of {sum(q.values())})") if q else "—"
        cards.append(f"<div class='card'><h3><a href='#{sid}'>{esc(p.title)}</a></h3>"
                     f"<p><span class='k'>claims</span> {verdicts}</p>"
                     f"<p><span class='k'><a href='#errata'>errata</a></span> {errata}</p>"
                     f"<p><span class='k'><a href='#equations'>equations</a></span> {eqs}</p></div>")
    rows = []
    for f in headline.figures(data):
        rows.append(f"<tr class='hl'><td><a "
                    f"href='#{f.section}'>{esc(f.section)}</a></td><td>{esc(f.label)}</td>"
                    f"<td class='num' data-source='{esc(' '.join(f.sources))}' data-scale='{f.scale:g}'"
                    f"{'' if f.count is None else ' data-int=1'}>{esc(_shown(f))}</td>"
                    f"<td>{esc(f.target)}</td><td>{_mark(f.passed)}</td></tr>")
    for sid in (s for s in registry.JUDGED if s in status):
        if status.get(sid) in ("running", "pending"):
            rows.append(f"<tr><td><a href='#{sid}'>{sid}</a></td><td colspan='4' class='running'>"
                        f"{status[sid]} — the figures appear when it has finished</td></tr>")
        elif status.get(sid) == "failed":
            rows.append(f"<tr><td><a href='#{sid}'>{sid}</a></td><td colspan='4' class='failed'>failed: "
                        "see its section</td></tr>")
    table = ("<table class='headline'><tr><th>experiment</th><th>key figure (chosen contact settings unless "
             "marked)</th><th>measured</th><th>target</th><th></th></tr>" + "".join(rows) + "</table>"
             if rows else "")
    return ("<section id='headline' class='panel'><div class='cards'>" + "".join(cards) + "</div>"
            + table + "</section>")


# --------------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------------

_NUMBER = re.compile(r"-?\d+\.\d{5,}(?:e-?\d+)?")
_DICT = re.compile(r"\{'[^{}]*\}")


def readable(text: str) -> str:
    """A claim's evidence for reading: ``{'k': v, …}`` as ``k = v, …`` and long floats to 4
    significant figures (the full numbers stay in claims.json)."""
    def dict_(m: re.Match) -> str:
        body = re.sub(r"'(\w+)': ", r"\1 = ", m.group(0)[1:-1])
        return "(" + body + ")"

    text = _DICT.sub(dict_, text)
    return _NUMBER.sub(lambda m: tables.num(float(m.group(0)), 4).replace("−", "-"), text)


def claims_html(payload: dict[str, Any]) -> str:
    """A claims ledger: reference, the statement in English with the paper's Russian quote beside
    it, the verdict and the evidence as a sentence."""
    rows = []
    for c in payload.get("claims", []):
        v = str(c.get("verdict"))
        en, st = c.get("english") or "", str(c.get("statement", ""))
        stmt = (f"{esc(en)}<div class='ru' lang='ru'>{esc(st)}</div>" if en else esc(st))
        rows.append(f"<tr class='{esc(v)}'><td class='ref'>{esc(c.get('ref'))}</td><td>{stmt}</td>"
                    f"<td class='verdict'>{esc(v)}</td><td "
                    f"class='evidence'>{esc(readable(str(c.get('summary'))))}"
                    "</td></tr>")
    return ("<table class='claims'><colgroup><col class='c-ref'><col class='c-st'><col class='c-v'>"
            "<col class='c-ev'></colgroup><tr><th>§</th><th>statement (English; the paper's words in "
            "grey)</th><th>verdict</th><th>evidence</th></tr>" + "".join(rows) + "</table>")


def table_html(t: tables.Table, link: str) -> str:
    head = "".join(f"<th>{esc(h)}</th>" for h in t.headers)
    body = "".join(f"<tr class='{m}'>" + "".join(f"<td>{esc(c)}</td>" for c in row)
                   + (f"<td class='tag'>{m}</td>" if m else "<td></td>") + "</tr>"
                   for row, m in zip(t.rows, t.marks, strict=True))
    fails = sum(m == "fail" for m in t.marks)
    base = sum(m == "baseline" for m in t.marks)
    note = (f"{len(t.rows)} lines from {t.csv_rows} CSV rows"
            + (f"; {fails} marked fail" if fails else "") + (f"; {base} baseline (MuJoCo defaults or one "
                                                             "default restored)" if base else ""))
    return (f"<figure class='table'><figcaption>{esc(t.caption)}. {note}. Full table: "
            f"<a href='{esc(link)}'>{esc(link.rsplit('/', 1)[-1])}</a>.</figcaption>"
            f"<div class='tw'><table class='summary'><tr>{head}<th></th></tr>{body}</table></div></figure>")


def _command(r: SectionResult, out: Path) -> str:
    """The command line with the report folder's paths made relative (run from that folder)."""
    cmd = r.command.replace(str(out.resolve()) + "/", "").replace(str(out) + "/", "")
    return cmd.replace(str(out.resolve()), ".").replace(str(out), ".")


def section_html(r: SectionResult, out: Path) -> str:
    cls = r.status.split()[0]
    parts = [f"<section id='{esc(r.id)}'><h2>{esc(r.title)}</h2>",
             f"<p class='cmd'><code>{esc(_command(r, out))}</code> — <span "
             f"class='{cls}'>{esc(r.status)}</span>"
             + (f" in {r.wall_s:.1f} s" if r.status not in ("running", "pending") else "")
             + (f" — reused, computed at {esc(r.computed_at)}" if r.reused else "") + "</p>"]
    if r.status in ("running", "pending"):
        parts.append(f"<p class='running'>{'Running' if r.status == 'running' else 'Waiting to run'}: this "
                     "page is rewritten when the section has finished.</p></section>")
        return "\n".join(parts)
    if r.error:
        failed = SectionResult("", "", r.error, SectionStatus.FAILED)
        parts.append(f"<pre class='error'>{esc(_command(failed, out))}</pre>")
    if r.note:
        parts.append(f"<p class='note'>{esc(r.note)}</p>")
    for f in r.files:
        if f.endswith(".mp4"):
            cap = captions.video_caption(r.id, f.rsplit("/", 1)[-1], r.data)
            parts.append(f"<figure class='video'><video controls muted preload='metadata' src='{esc(f)}'>"
                         f"</video><figcaption>{esc(cap)}</figcaption></figure>")
    for f in r.files:
        if f.endswith(".png"):
            name = f.rsplit("/", 1)[-1]
            cap = captions.figure_caption(r.id, name, r.data)
            svg = f[:-4] + ".svg"
            alt = cap.split(":")[0]
            link = f" <a href='{esc(svg)}'>SVG</a>" if svg in r.files else ""
            parts.append(f"<figure class='fig'><img loading='lazy' src='{esc(f)}' alt='{esc(alt)}'>"
                         f"<figcaption>{esc(cap)}{link}</figcaption></figure>")
    for payload in r.data.values():
        if isinstance(payload, dict) and "claims" in payload:
            parts.append(claims_html(payload))
    summaries = tables.declared(r.data)
    for f in r.files:
        d = summaries.get(f)
        if d is not None:
            t = tables.summarize(d.table, csv_rows(out / d.rows), csv_rows(out / f) if d.rows != f else None)
            if t is not None:
                parts.append(table_html(t, f))
    data_files = [f for f in r.files if not f.endswith((".png", ".mp4"))]
    if data_files:
        parts.append("<p class='files'>Data: "
                     "" + ", ".join(f"<a href='{esc(f)}'>{esc(f.rsplit('/', 1)[-1])}</a>"
                                                          for f in data_files) + "</p>")
    parts.append("</section>")
    return "\n".join(parts)


# --------------------------------------------------------------------------------------------
# Docs, provenance, page
# --------------------------------------------------------------------------------------------

def docs_html(docs: dict[str, str], prov: dict[str, Any]) -> list[str]:
    out = []
    for name, (anchor, static) in DOCS.items():
        text = docs.get(name)
        if text is None:
            continue
        head = markdown.title(text, name)
        if name == "errata.md":
            body = ("<p>Every disagreement between the printed papers, independent derivations and the "
                    "simulation, one line each; the evidence (a test or a command anyone can rerun) is in "
                    "the numbered notes.</p>" + markdown.errata_digest(text))
        else:
            if VERSION_MATRIX in text:  # the page's own release, beside the table of releases
                now = prov.get("versions", {}).get("mujoco", "?")
                text = text.replace(VERSION_MATRIX, f"**This page was made with mujoco {now}**; the table "
                                    "was measured by `scripts/version_matrix.py`:\n\n" + VERSION_MATRIX)
            body = markdown.to_html(text)
        banner = ""
        if static:
            measured = markdown.measured_mujoco(text)
            now = prov.get("versions", {}).get("mujoco", "?")
            banner = ("<p class='static'>Static documentation, not produced by this run: its numbers were "
                      f"measured with mujoco {esc(measured or '(not stated)')}; this run used mujoco "
                      f"{esc(now)}. {markdown.inline(markdown.measured_versions(text))}</p>")
        out.append(f"<section id='{anchor}'><h2>{esc(head)}</h2>{banner}{body}</section>")
    return out


def provenance_html(prov: dict[str, Any]) -> str:
    rows = [("date", prov.get("date", "—")), ("git revision", prov.get("git_revision", "—")),
            ("wall time", f"{prov['wall_time_s']:.1f} s" if "wall_time_s" in prov else "—")]
    rows += [(k, v) for k, v in sorted(prov.get("versions", {}).items())]
    rows += [(f"parameter {k}", json.dumps(v) if not isinstance(v, str) else v)
             for k, v in sorted(prov.get("parameters", {}).items())]
    body = "".join(f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in rows)
    return (f"<section id='provenance'><h2>Provenance</h2><table class='prov'>{body}</table>"
            "<p>Every number on this page, with the section files it came from: "
            "<a href='results.json'>results.json</a>.</p></section>")


def _equations_table(counts: dict[str, dict[str, int]]) -> str:
    if not counts:
        return ""
    head = "".join(f"<th>{esc(s)}</th>" for s in STATUSES)
    rows = "".join(f"<tr><td>{esc(PAPERS.get(k, k))}</td>" + "".join(f"<td>{c[s]}</td>" for s in STATUSES)
                   + f"<td>{sum(c.values())}</td></tr>" for k, c in counts.items())
    return ("<p>Numbered equations of each paper by status:</p>"
            f"<table><tr><th>paper</th>{head}<th>all</th></tr>{rows}</table>")


_CSS = """
*{box-sizing:border-box} html{scroll-behavior:smooth}
body{font-family:system-ui,sans-serif;margin:0;color:#1d1d1d;font-size:15px;line-height:1.45}
nav{position:fixed;top:0;left:0;width:210px;height:100vh;overflow-y:auto;padding:14px 12px;
 background:#f4f5f7;border-right:1px solid #ddd;font-size:13px}
nav a{display:block;color:#234;text-decoration:none;
 padding:2px 0} nav a:hover{text-decoration:underline}
nav .st{font-size:11px;color:#666} nav b{display:block;margin-top:8px}
main{margin-left:210px;padding:8px 26px 40px;max-width:1190px}
h1{font-size:22px;margin:6px 0 2px} h2{margin-top:1.8em;border-bottom:1px solid #aaa;font-size:20px}
h3{font-size:16px;margin:1.2em 0 .4em} .lead{margin:0 0 8px;color:#333}
.panel{border:1px solid #bbb;border-radius:6px;padding:8px 12px;background:#fbfbfd}
.cards{display:flex;gap:12px} .card{flex:1;border:1px solid #ddd;border-radius:5px;padding:4px 10px;
 background:#fff}
.card h3{margin:2px 0 4px;font-size:15px} .card p{margin:2px 0;
 font-size:14px} .k{display:inline-block;width:74px;color:#555}
.v-confirmed{color:#176b17} .v-contradicted{color:#b00} .v-qualified{color:#8a6400}
 .v-error{color:#555}
table{border-collapse:collapse;margin:.6em 0;font-size:13.5px} td,th{border:1px solid #ccc;
 padding:3px 6px;
 vertical-align:top;text-align:left} th{background:#eee}
table.headline{width:100%;
 margin:8px 0 2px} table.headline td{padding:1px 6px} td.num{font-variant-numeric:tabular-nums;
 white-space:nowrap;font-weight:600}
.mark{font-weight:600;
 white-space:nowrap} .pass{color:#176b17} .fail,.failed{color:#b00} .base{color:#666}
.ok{color:#176b17} .skipped{color:#666} .running{color:#8a6400;font-style:italic}
p.note{color:#444;font-style:italic}
tr.fail td{background:#fbe3e3} tr.baseline td{background:#f1f1f1;color:#555} td.tag{font-size:11px;
 color:#777}
tr.confirmed td.verdict{background:#e6f6e6} tr.contradicted td.verdict{background:#fbe3e3}
tr.qualified td.verdict{background:#fff5d6} tr.error td.verdict{background:#ddd}
table.claims{width:100%;
 table-layout:fixed} .c-ref{width:9%} .c-st{width:38%} .c-v{width:8.5%} .c-ev{width:44.5%}
.ru{color:#666;font-size:12px;margin-top:3px} td.evidence{font-size:12.5px;overflow-wrap:anywhere}
table.errata{width:100%;
 table-layout:fixed} .c-eq{width:17%} .c-pr{width:32%} .c-co{width:46%} .c-fn{width:5%}
table.errata td{overflow-wrap:anywhere} tr.note td{background:#f6f6ff} ol.footnotes{font-size:12px;
 overflow-wrap:anywhere} ol.footnotes li{margin:1px 0}
.tw{max-width:100%;overflow-x:auto} table.summary td{white-space:nowrap;
 font-variant-numeric:tabular-nums}
figure{margin:14px 0} figure.fig img{max-width:100%;height:auto;border:1px solid #ddd;display:block}
figcaption{font-size:13.5px;color:#333;max-width:1000px;margin-top:4px}
video{max-width:720px;width:100%;display:block;border:1px solid #ddd}
pre,code{overflow-wrap:anywhere;white-space:pre-wrap} pre{background:#f6f6f6;padding:6px;
 font-size:13px}
.cmd code{font-size:13px} p.static{background:#fff6dd;border:1px solid #e0c66a;padding:6px 8px}
table.prov th{width:200px} .files{font-size:13px;color:#444}
section main table{max-width:100%}
"""


def _toc(results: Sequence[SectionResult], docs: dict[str, str]) -> str:
    links = ["<a href='#headline'>Headline</a>", "<b>Sections</b>"]
    for r in results:
        links.append(f"<a href='#{esc(r.id)}'>{esc(r.title)} <span class='st {r.status.split()[0]}'>"
                     f"{esc(r.status)}{' (reused)' if r.reused else ''}</span></a>")
    links.append("<b>Ledgers and model</b>")
    titles = {"errata.md": "Errata", "equations.md": "Equation ledger", "contact-model.md": "Contact model"}
    links += [f"<a href='#{DOCS[n][0]}'>{titles[n]}</a>" for n in DOCS if n in docs]
    links.append("<a href='#provenance'>Provenance</a>")
    links.append("<a href='results.json'>results.json</a>")
    return "<nav>" + "".join(links) + "</nav>"


def render_html(results: Sequence[SectionResult], docs: dict[str, str], prov: dict[str, Any], out: Path,
                equations: dict[str, dict[str, int]] | None = None) -> str:
    """The report page; links (relative to ``out``) the files each section wrote."""
    eq = equations or {}
    done = sum(r.status not in ("running", "pending") for r in results)
    state = ("" if done == len(results) else
             f" — <span class='running'>in progress: {done} of {len(results)} sections done; reload to "
             "update</span>")
    body = [_toc(results, docs), "<main>", "<h1>legval report: two classic walking-robot papers checked in "
            "MuJoCo</h1>",
            "<p class='lead'>Bolotnik &amp; Kumakshev (1997), static force of a two-link leg; Beletsky "
            "&amp; Golubitskaya, standing, walking in place and walking along NX of a biped. "
            f"Run {esc(prov.get('date', ''))}, mujoco "
            f"{esc(prov.get('versions', {}).get('mujoco', '?'))}, git "
            f"{esc(str(prov.get('git_revision', ''))[:10])}"
            f"{state}.</p>",
            headline_html(results, docs.get("errata.md", ""), eq)]
    body += [section_html(r, out) for r in results]
    docs_parts = docs_html(docs, prov)
    if docs_parts and eq:
        docs_parts = [p.replace("</h2>", "</h2>" + _equations_table(eq), 1)
                      if p.startswith("<section id='equations'")
                      else p for p in docs_parts]
    body += docs_parts
    body.append(provenance_html(prov))
    body.append("</main>")
    return ("<!doctype html><html lang='en'><head><meta charset='utf-8'>"
            "<meta name='viewport' content='width=device-width'><title>legval report</title>"
            f"<style>{_CSS}</style></head><body>" + "\n".join(body) + "</body></html>\n")
