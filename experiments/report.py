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
import dataclasses
import importlib
import json
import sys
import time
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from legval.experiments.common.equations import equation_counts
from legval.experiments.common.provenance import provenance, write_json
from legval.experiments.page.render import SectionResult, csv_rows, render_html

__all__ = ["SECTIONS", "SectionResult", "configure", "equation_ledger_counts", "render_html", "run_cli"]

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
    started = datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    selected = [s for s in SECTIONS if not args.only or s[0] in args.only]
    results: list[SectionResult] = []
    write_page(out, results, selected, args, started, t0)
    # with --json, stdout carries the summary alone: the sections' own lines go to stderr
    with contextlib.redirect_stdout(sys.stderr) if args.json else contextlib.nullcontext():
        for sid, words, title in selected:
            results.append(_run_section(sid, words, title, out, args))
            write_page(out, results, selected, args, started, t0)
    wall = time.perf_counter() - t0
    failed = [r.id for r in results if r.status == "failed"]
    summary = {"report": str(out / "index.html"), "wall_time_s": round(wall, 1),
               "sections": {r.id: r.status for r in results}}
    print(json.dumps(summary, indent=2) if args.json else
          f"wrote {out / 'index.html'} in {wall:.1f} s; "
          + ", ".join(f"{r.id}: {r.status}" for r in results))
    return 1 if failed else 0


def write_page(out: Path, results: list[SectionResult], selected: Sequence[tuple[str, tuple[str, ...], str]],
               args: argparse.Namespace, started: str, t0: float) -> None:
    """Write ``index.html`` and ``results.json`` for the sections finished so far; a section not
    finished is shown as "running" (the first) or "pending", so the page can be read during the run."""
    done = {r.id for r in results}
    waiting = [(sid, words, title) for sid, words, title in selected if sid not in done]
    shown = list(results) + [SectionResult(sid, title, "legval " + " ".join(words),
                                           "running" if k == 0 else "pending")
                             for k, (sid, words, title) in enumerate(waiting)]
    order = [s[0] for s in selected]
    shown.sort(key=lambda r: order.index(r.id))
    docs = {name: _read_doc(name) for name in _DOCS}
    equations = equation_ledger_counts()
    prov = provenance({"full": bool(args.full), "sections": [r.id for r in shown]},
                      wall_time_s=time.perf_counter() - t0, date=started)
    write_json(out / "results.json", {"provenance": prov, "sections": [_slim(r) for r in shown],
                                      "docs": docs, "equations": equations})
    tmp = out / "index.html.tmp"
    tmp.write_text(render_html(shown, docs, prov, out, equations))
    tmp.replace(out / "index.html")  # a reader never sees a half-written page


#: a list longer than this in a section's JSON (its per-run rows) is named, not copied, in results.json
LONG_LIST = 60


def _slim(r: SectionResult) -> SectionResult:
    """``r`` with its JSON files' long row lists replaced by a pointer to the file that holds them
    (the summaries, claims and targets stay: the page's numbers)."""
    def slim(f: str, payload: Any) -> Any:
        if not isinstance(payload, dict):
            return payload
        return {k: (f"{len(v)} rows: see {f}" if isinstance(v, list) and len(v) > LONG_LIST else v)
                for k, v in payload.items()}

    return dataclasses.replace(r, data={f: slim(f, v) if f.endswith(".json") else v
                                        for f, v in r.data.items()})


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
    return csv_rows(path)[:TABLE_ROWS + 1]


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
