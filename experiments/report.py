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
import dataclasses
import importlib
import io
import json
import os
import sys
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from legval.experiments.common import registry
from legval.experiments.common.equations import doc_text, equation_counts
from legval.experiments.common.options import EXPECTED_FULL_S, EXPECTED_S, about, count
from legval.experiments.common.provenance import provenance, write_json
from legval.experiments.common.stopping import local_pool
from legval.experiments.page.render import SectionResult, SectionStatus, csv_rows, render_html
from legval.sim import atomic

__all__ = ["SECTIONS", "SectionResult", "configure", "equation_ledger_counts", "render_html", "run_cli"]

#: (section id, command words, title) in page order, as registered (legval.experiments.common.registry)
SECTIONS = registry.SECTIONS

_DOCS = ("equations.md", "errata.md", "contact-model.md")

#: sections that need an optional extra: id -> (install hint, whether it is installed). Without it the
#: section is shown as "skipped" with the hint, not run (and not failed)
NEEDS_EXTRA = registry.NEEDS_EXTRA

#: file name of the video a section's command is asked for (``--video``), when it takes one
VIDEO = "video.mp4"



def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval report``."""
    parser.set_defaults(out="report")
    quick, full = sum(EXPECTED_S.values()), sum(EXPECTED_FULL_S.values())
    parser.add_argument("--full", action="store_true",
                        help="run every experiment at full size (every section's --full; the sections' "
                             f"times add up to {about(full)} on 2 cores, against {about(quick)} quick)")
    names = [s[0] for s in SECTIONS]
    parser.add_argument("--only", nargs="+", metavar="SECTION", choices=names,
                        help=f"run only these sections, of: {', '.join(names)} (default: all)")
    parser.add_argument("--jobs", type=count(1, 256), default=default_jobs(), metavar="N",
                        help="sections run at once, each in its own process; 1 runs them one after another "
                             "in this process (default: %(default)s, from the cores this process may use)")
    parser.add_argument("--wait", action="store_true",
                        help="when another run holds --out, wait for it to end (default: stop with an error "
                             "naming it)")
    parser.add_argument("--no-cache", action="store_true",
                        help="recompute every section (default: reuse a section whose inputs are unchanged "
                             "since it last succeeded in this folder)")


def run_cli(args: argparse.Namespace) -> int:
    """Run the sections, write ``index.html`` and ``results.json``; exit 1 if a section failed."""
    from legval.theory.errors import InvalidParameterError

    out = Path(args.out)
    jobs = args.jobs
    if not (isinstance(jobs, int) and jobs >= 1):
        raise InvalidParameterError(f"--jobs must be >= 1; got {jobs}")
    with atomic.hold(out, wait=getattr(args, "wait", False)):
        try:
            return _run_locked(args, out, jobs)
        finally:  # stopped or failed: the temporaries of stopped workers go (each write is atomic)
            atomic.remove_temporaries(out)


def _run_locked(args: argparse.Namespace, out: Path, jobs: int) -> int:
    t0 = time.perf_counter()
    started = datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    selected = [s for s in SECTIONS if not args.only or s[0] in args.only]
    results: list[SectionResult] = []
    page = {"args": args, "started": started, "t0": t0, "jobs": jobs}
    write_page(out, results, selected, page, running=())
    # with --json, stdout carries the summary alone: the sections' own lines go to stderr
    with contextlib.redirect_stdout(sys.stderr) if args.json else contextlib.nullcontext():
        for res, running in run_sections(selected, out, args, jobs,
                                         use_cache=not getattr(args, "no_cache", False)):
            if res is not None:
                results.append(res)
            write_page(out, results, selected, page, running)
    wall = time.perf_counter() - t0
    order = [s[0] for s in selected]
    results.sort(key=lambda r: order.index(r.id))  # page order, not the order they ended in
    failed = [r.id for r in results if r.status is SectionStatus.FAILED]
    summary = {"report": str(out / "index.html"), "wall_time_s": round(wall, 1),
               "sections": {r.id: r.status for r in results},
               "reused": [r.id for r in results if r.reused]}
    print(json.dumps(summary, indent=2) if args.json else
          f"wrote {out / 'index.html'} in {wall:.1f} s; "
          + ", ".join(f"{r.id}: {r.status}" + (" (reused)" if r.reused else "") for r in results))
    return 1 if failed else 0


def write_page(out: Path, results: list[SectionResult], selected: Sequence[tuple[str, tuple[str, ...], str]],
               page: dict[str, Any], running: Sequence[str]) -> None:
    """Write ``index.html`` and ``results.json`` for the sections finished so far; a section not
    finished is shown as "running" (those in ``running``) or "pending", so the page can be read
    during the run. ``page`` holds the run's options, start date, start time and jobs."""
    done = {r.id for r in results}
    shown = list(results) + [SectionResult(sid, title, "legval " + " ".join(words),
                                           SectionStatus.RUNNING if sid in running else SectionStatus.PENDING)
                             for sid, words, title in selected if sid not in done]
    order = [s[0] for s in selected]
    shown.sort(key=lambda r: order.index(r.id))
    docs = {name: _read_doc(name) for name in _DOCS}
    equations = equation_ledger_counts()
    prov = provenance({"full": bool(page["args"].full), "sections": [r.id for r in shown]},
                      wall_time_s=time.perf_counter() - page["t0"], date=page["started"], jobs=page["jobs"],
                      reused=[r.id for r in results if r.reused])
    write_json(out / "results.json", {"provenance": prov, "sections": [_slim(r) for r in shown],
                                      "docs": docs, "equations": equations})
    atomic.write_text(out / "index.html", render_html(shown, docs, prov, out, equations))  # never half a page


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


def default_jobs() -> int:
    """The number of cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@dataclass(frozen=True)
class SectionPlan:
    """One section, parsed: what to run and its cache key."""

    sid: str
    title: str
    argv: list[str]
    module: str | None  # None: the command is not implemented
    note: str  # e.g. options the command does not take
    key: dict[str, Any]
    why: str = ""  # why it runs (not reused): experiments.common.cache.lookup's reason


def plan_section(sid: str, words: tuple[str, ...], title: str, out: Path,
                 args: argparse.Namespace) -> SectionPlan:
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
        return SectionPlan(sid, title, argv, None, "", {})
    note = unknown_options_note(unknown)
    key = cache.section_key(argv, [cli.__name__, sub._module])
    return SectionPlan(sid, title, [a for a in argv if a not in unknown], sub._module, note, key)


def unknown_options_note(unknown: list[str]) -> str:
    """What the page says of report options a section's command does not take ("" for none)."""
    if not unknown:
        return ""
    if unknown == ["--full"]:
        return "This section has one size: its command takes no --full, so it ran as in the quick report."
    return f"Its command does not take {' '.join(unknown)}, so it ran without them."


def run_sections(sections: Sequence[tuple[str, tuple[str, ...], str]], out: Path, args: argparse.Namespace,
                 jobs: int, use_cache: bool = True) -> Iterator[tuple[SectionResult | None, tuple[str, ...]]]:
    """Run (or reuse) the sections; yield each result as it is ready, with the ids still running
    (and ``(None, first ids)`` once, when the runs start).

    Sections whose cache record matches their key are reused (``use_cache``); the others run
    ``jobs`` at a time in worker processes, the longest expected first (``jobs == 1``: one after
    another in this process, in page order). Each one's terminal output is printed when it ends,
    in one piece.
    """
    from legval.experiments.common import cache

    todo: list[SectionPlan] = []
    for sid, words, title in sections:
        try:
            plan = plan_section(sid, words, title, out, args)
        except SystemExit as exc:  # argparse rejected an option (e.g. --full unsupported)
            yield SectionResult(sid, title, "legval " + " ".join(words), SectionStatus.FAILED,
                                error=f"argument error (exit {exc.code})"), ()
            continue
        if plan.module is None:
            yield SectionResult(sid, title, "legval " + " ".join(plan.argv),
                                SectionStatus.NOT_IMPLEMENTED), ()
            continue
        if sid in NEEDS_EXTRA and not NEEDS_EXTRA[sid][1]():
            hint = NEEDS_EXTRA[sid][0]
            yield SectionResult(sid, title, "legval " + " ".join(plan.argv), SectionStatus.SKIPPED,
                                note=f"Needs an optional extra that is not installed: {hint}."), ()
            continue
        rec, why = cache.lookup(out, sid, plan.key) if use_cache else (None, "--no-cache")
        if rec is not None:
            yield collect(SectionResult(
                sid, title, rec.result["command"], SectionStatus(rec.result["status"]),
                float(rec.result["wall_s"]), rec.result.get("error", ""), rec.result.get("note", ""),
                reused=True, computed_at=rec.computed_at), out), ()
            continue
        cache.drop(out, sid)
        todo.append(dataclasses.replace(plan, why=why))
    if jobs > 1:
        todo.sort(key=lambda p: -expected_s(out, p.sid))
    if todo:
        yield None, tuple(p.sid for p in todo[:jobs])
    for plan, res, text, running in execute_all(todo, jobs):
        res = dataclasses.replace(collect(res, out), cache=plan.why)
        if text and not args.quiet:
            print(text, end="" if text.endswith("\n") else "\n", flush=True)
        if res.status is SectionStatus.OK:
            rec = cache.store(out, plan.sid, plan.key, {"command": res.command, "status": res.status.value,
                                                        "wall_s": res.wall_s, "error": res.error,
                                                        "note": res.note},
                              res.files)
            res = dataclasses.replace(res, computed_at=rec.computed_at)
        yield res, running


def expected_s(out: Path, sid: str) -> float:
    """The section's wall time in this folder's last results.json, else :data:`EXPECTED_S`."""
    try:
        last = json.loads((out / "results.json").read_text())
        return float(next(r["wall_s"] for r in last["sections"] if r["id"] == sid and r["wall_s"] > 0))
    except (OSError, ValueError, KeyError, TypeError, StopIteration):
        return EXPECTED_S.get(sid, 10.0)


def execute_all(plans: list[SectionPlan], jobs: int) -> Iterator[tuple[SectionPlan, SectionResult, str,
                                                                      tuple[str, ...]]]:
    """Yield (plan, result, terminal output, ids still running) for each plan as it ends."""
    if jobs <= 1 or len(plans) <= 1:
        for k, plan in enumerate(plans):
            nxt = (plans[k + 1].sid,) if k + 1 < len(plans) else ()
            yield (plan, *execute(plan), nxt)
        return
    import multiprocessing
    from concurrent.futures import as_completed

    fork = multiprocessing.get_context("fork")
    # SIGINT/SIGTERM, or the caller stopped: no worker runs on (common.stopping.local_pool)
    with local_pool(min(jobs, len(plans)), "process", mp_context=fork) as pool:
        futures = {pool.submit(execute, plan): plan for plan in plans}
        ended: set[str] = set()
        for fut in as_completed(futures):
            plan = futures[fut]
            ended.add(plan.sid)
            waiting = [p.sid for p in plans if p.sid not in ended]
            yield (plan, *fut.result(), tuple(waiting[:jobs]))


def execute(plan: SectionPlan) -> tuple[SectionResult, str]:
    """Run one section's command; (its result without files/data, what it printed)."""
    from legval.experiments import commands as cli

    error = ""
    buf = io.StringIO()
    t0 = time.perf_counter()
    try:
        with contextlib.redirect_stdout(buf):
            sub = cli.build_parser(plan.argv).parse_args(plan.argv)
            code = importlib.import_module(sub._module).run_cli(sub)
        if code:
            error = f"exit code {code}"
    except SystemExit as exc:  # argparse rejected an option
        error = f"argument error (exit {exc.code})"
    except Exception as exc:  # noqa: BLE001 - shown on the page, never hidden
        error = f"{type(exc).__name__}: {exc}"
    status = SectionStatus.FAILED if error else SectionStatus.OK
    return SectionResult(plan.sid, plan.title, "legval " + " ".join(plan.argv), status,
                         wall_s=time.perf_counter() - t0, error=error, note=plan.note), buf.getvalue()


def collect(res: SectionResult, out: Path) -> SectionResult:
    """Fill in the files the section's folder holds and the data the page shows."""
    folder = out / res.id
    files = sorted(str(p.relative_to(out)) for p in folder.rglob("*") if p.is_file()) \
        if folder.exists() else []
    data = {f: json.loads((out / f).read_text()) for f in files if f.endswith(".json")}
    data |= {f: _csv_excerpt(out / f) for f in files if _is_table(f)}
    return dataclasses.replace(res, files=files, data=data)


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


def _read_doc(name: str) -> str:
    """The packaged doc ``name`` (:func:`~legval.experiments.common.equations.doc_text`); a broken
    install that lacks it is said on the page, not hidden."""
    try:
        return doc_text(name)
    except FileNotFoundError:
        return f"(docs/{name} not found)"


def equation_ledger_counts() -> dict[str, dict[str, int]]:
    """Per paper, how many equations of the packaged ``docs/equations.md`` are confirmed, corrected,
    definitions or not checked ({} when the install lacks the ledger)."""
    try:
        return equation_counts()
    except FileNotFoundError:
        return {}
