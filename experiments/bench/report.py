"""Report benchmarks of ``legval bench`` (registered in :data:`~legval.experiments.bench.core.BENCHMARKS`).

- ``report-concurrent``: ``legval report`` from scratch (``--no-cache``, the sections concurrent
  in worker processes) against the same sections run one after another in one process
  (``--jobs 1``), each end to end in a fresh subprocess, in the same call; the ratio is the
  speed-up. The two outputs are compared number by number (:func:`compare_reports`).
- ``report-cache``: an unchanged rerun of ``legval report`` into the same folder (every section
  reused from its cache) against the fresh run that filled the cache.

Sections: every section of the quick report; below 1000 ``--points`` (the tests) only
``standing-figures``, the cheapest. Nothing here asserts a speed.
"""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from legval.experiments.bench.core import BENCHMARKS, BenchConfig, BenchResult, register

#: the sections timed when ``points`` is below :data:`SMALL_POINTS` (tests)
SMALL_SECTIONS = ("standing-figures",)
SMALL_POINTS = 1000


def _sections(config: BenchConfig) -> list[str]:
    from legval.experiments.report import SECTIONS

    return list(SMALL_SECTIONS) if config.points < SMALL_POINTS else [s[0] for s in SECTIONS]


def run_report(out: Path, sections: list[str], *options: str) -> tuple[float, dict[str, Any], int]:
    """``python -m legval report --out OUT --quiet --only SECTIONS OPTIONS`` in a subprocess:
    (wall time s, its results.json, exit code)."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "legval", "report", "--out", str(out), "--quiet",
                           "--only", *sections, *options], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    try:
        results = json.loads((out / "results.json").read_text())
    except (OSError, ValueError):
        results = {"sections": []}
    return wall, results, proc.returncode


def _cells(path: Path) -> list[list[str]]:
    with open(path, newline="") as fh:
        return list(csv.reader(line for line in fh if not line.startswith("#")))


def _numbers(obj: Any, prefix: str = "") -> dict[str, Any]:
    """Leaves of a JSON document by path; ``provenance`` subtrees (times, revisions) left out."""
    if isinstance(obj, dict):
        out: dict[str, Any] = {}
        for k, v in obj.items():
            if k not in ("provenance", "wall_time_s", "wall_s"):
                out |= _numbers(v, f"{prefix}/{k}")
        return out
    if isinstance(obj, list):
        out = {}
        for i, v in enumerate(obj):
            out |= _numbers(v, f"{prefix}[{i}]")
        return out
    return {prefix: obj}


def _rel(a: Any, b: Any) -> float:
    """Relative difference of two cells (0 if equal; inf if they differ and are not both numbers)."""
    if a == b:
        return 0.0
    try:
        x, y = float(a), float(b)
    except (TypeError, ValueError):
        return math.inf
    if math.isnan(x) and math.isnan(y):
        return 0.0
    return abs(x - y) / max(abs(x), abs(y), 1e-300)


def compare_reports(a: Path, b: Path) -> dict[str, Any]:
    """Every CSV cell and JSON number the sections of two report folders wrote, compared.

    Returns ``{"files": n, "values": n, "max_rel_diff": x, "worst": [(file, where, rel), ...],
    "only_in_one": [...]}``; provenance records and wall times are not compared, nor the cache
    records (``.cache/``) and the figures and videos (their bytes carry dates and encoder state).
    """
    def files(root: Path) -> set[str]:  # the sections' folders (not the cache records)
        return {str(p.relative_to(root)) for p in root.glob("*/*")
                if p.suffix in (".csv", ".json") and not p.parent.name.startswith(".")}

    files_a, files_b = files(a), files(b)
    diffs: list[tuple[str, str, float]] = []
    values = 0
    for f in sorted(files_a & files_b):
        if f.endswith(".csv"):
            ra, rb = _cells(a / f), _cells(b / f)
            if len(ra) != len(rb) or (ra and ra[0] != rb[0]):
                diffs.append((f, "shape or header", math.inf))
                continue
            pairs = [(f"row {i} {ra[0][j]}", x, y) for i, (row_a, row_b) in enumerate(zip(ra[1:], rb[1:],
                                                                                         strict=True))
                     for j, (x, y) in enumerate(zip(row_a, row_b, strict=False))]
        else:
            na, nb = _numbers(json.loads((a / f).read_text())), _numbers(json.loads((b / f).read_text()))
            pairs = [(k, na.get(k), nb.get(k)) for k in sorted(set(na) | set(nb))]
        values += len(pairs)
        diffs += [(f, where, r) for where, x, y in pairs if (r := _rel(x, y)) > 0]
    diffs.sort(key=lambda d: -d[2])
    return {"files": len(files_a & files_b), "values": values,
            "max_rel_diff": diffs[0][2] if diffs else 0.0, "worst": diffs[:10],
            "only_in_one": sorted(files_a ^ files_b)}


#: the fresh concurrent run of ``report-concurrent`` (folder, wall s), reused by ``report-cache``
#: when both run in one call (the folder lives until the process ends)
_FRESH: dict[tuple[str, ...], tuple[Path, float, Any]] = {}


def _fresh(sections: list[str]) -> tuple[Path, float]:
    key = tuple(sections)
    if key not in _FRESH:
        tmp = tempfile.TemporaryDirectory(prefix="legval-bench-report-")
        out = Path(tmp.name) / "concurrent"
        wall, _, code = run_report(out, sections, "--no-cache")
        _FRESH[key] = (out, wall, tmp)
        if code:
            raise RuntimeError(f"legval report exited {code} in {out}")
    out, wall, _ = _FRESH[key]
    return out, wall


@register("report-concurrent", "legval report from scratch: sections concurrent vs one after another")
def bench_report_concurrent(config: BenchConfig) -> BenchResult:
    """The fresh report with its sections in concurrent worker processes vs ``--jobs 1``."""
    from legval.experiments.report import default_jobs

    sections = _sections(config)
    out, cand_s = _fresh(sections)
    seq = out.parent / "sequential"
    base_s, results, code = run_report(seq, sections, "--no-cache", "--jobs", "1")
    cmp = compare_reports(out, seq)
    return BenchResult(
        name="report-concurrent", description=BENCHMARKS["report-concurrent"].description,
        candidate=f"legval report --no-cache ({len(sections)} sections, {default_jobs()} at a time)",
        baseline="legval report --no-cache --jobs 1 (the same sections one after another in one process)",
        points=len(sections), baseline_points=len(sections), candidate_s=cand_s, baseline_s=base_s,
        baseline_extrapolated=False, speedup=base_s / cand_s, max_rel_diff=cmp["max_rel_diff"],
        details={"repeat": 1, "exit_code": code, "jobs": default_jobs(), "sections": sections,
                 "ratio": cand_s / base_s,
                 "compared": f"{cmp['values']} CSV cells and JSON values in {cmp['files']} files",
                 "worst": cmp["worst"][:3], "only_in_one": cmp["only_in_one"],
                 "section_wall_s": {r["id"]: r["wall_s"] for r in results.get("sections", [])}})


@register("report-cache", "legval report rerun unchanged (every section reused) vs the fresh run")
def bench_report_cache(config: BenchConfig) -> BenchResult:
    """An unchanged rerun into the folder of the fresh run (:func:`bench_report_concurrent`'s, or
    one of its own) against that fresh run."""
    sections = _sections(config)
    out, base_s = _fresh(sections)
    cand_s, results, code = run_report(out, sections)
    reused = [r["id"] for r in results.get("sections", []) if r.get("reused")]
    return BenchResult(
        name="report-cache", description=BENCHMARKS["report-cache"].description,
        candidate=f"legval report, rerun unchanged into the same folder ({len(sections)} sections)",
        baseline="legval report --no-cache, the fresh run that filled the cache",
        points=len(sections), baseline_points=len(sections), candidate_s=cand_s, baseline_s=base_s,
        baseline_extrapolated=False, speedup=base_s / cand_s, max_rel_diff=0.0 if len(reused) == len(sections)
        else math.inf,
        details={"repeat": 1, "exit_code": code, "ratio": cand_s / base_s, "reused": reused,
                 "compared": "every section reused (max_rel_diff 0), else inf"})
