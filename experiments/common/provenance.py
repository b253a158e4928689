"""Writers of experiment outputs (JSON, CSV), each stamped with provenance.

Every JSON/CSV written by legval carries :func:`legval.sim.provenance.provenance` (re-exported
here) so a number can be traced to the inputs, the MuJoCo version and the source revision that
produced it.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from legval.experiments.common.tables import TABLES_KEY, SummaryTable
from legval.experiments.common.tables import as_json as tables_json
from legval.experiments.common.targets import CAPTIONS_KEY, HEADLINE_KEY, Target, as_json
from legval.sim import atomic
from legval.sim.provenance import git_revision, provenance, to_jsonable, versions

__all__ = ["git_revision", "print_summary", "provenance", "to_jsonable", "versions", "write_csv",
           "write_json", "write_results"]


def write_json(path: str | Path, payload: Any) -> Path:
    """Write ``payload`` (converted with :func:`to_jsonable`) as indented, key-sorted JSON."""
    return atomic.write_text(path, json.dumps(to_jsonable(payload), indent=2, sort_keys=True) + "\n")


def write_csv(path: str | Path, rows: Any, fields: Any, prov: dict[str, Any], details_in: str) -> Path:
    """Write one table as CSV whose first line is a ``# provenance:`` comment (git revision and
    MuJoCo version), naming the JSON file ``details_in`` that holds the full parameters.

    Args:
        path: the CSV file. rows: dicts (extra keys are ignored). fields: the column order.
        prov: a :func:`provenance` record. details_in: e.g. ``"friction.json"``.
    """
    import csv

    path = Path(path)
    with atomic.open_text(path, newline="") as fh:
        fh.write(f"# provenance: git {prov['git_revision']}, mujoco {prov['versions']['mujoco']}; "
                 f"parameters and contact settings in {details_in}\n")
        w = csv.DictWriter(fh, fieldnames=list(fields), extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    return path


def write_results(out: Path, stem: str, tables: dict[str, tuple[Any, Any]], figures: Callable[[], list[str]],
                  summary: dict[str, Any], rows: list[dict[str, Any]], prov: dict[str, Any],
                  headline: Sequence[Target] = (), captions: dict[str, str] | None = None,
                  summaries: Sequence[SummaryTable] = ()) -> dict[str, Any]:
    """Write an experiment's tables and ``<stem>.json``; return the JSON payload.

    Args:
        out: the output folder. stem: e.g. ``"standing"`` (the JSON file is ``<stem>.json``).
        tables: ``name -> (rows, fields)``, each written as ``<name>.csv`` (:func:`write_csv`).
        figures: called once the tables are on disk; returns the figure file names it wrote.
        summary: the summary entry. rows: every row; their ``"trace"`` (plot data) stays out.
        prov: the :func:`provenance` record.
        headline: the key figures the experiment judged (``legval.experiments.common.targets``),
            written under ``"headline"`` for the report page to display.
        captions: {figure or video file name: its caption}, written under ``"captions"``.
        summaries: the summary tables of the report page
            (:class:`~legval.experiments.common.tables.SummaryTable`), written under ``"tables"``.
    """
    details = f"{stem}.json"
    for name, (sel, fields) in tables.items():
        write_csv(out / f"{name}.csv", sel, fields, prov, details)
    files = [f"{name}.csv" for name in tables] + figures()
    payload = {"summary": summary, "rows": [{k: v for k, v in r.items() if k != "trace"} for r in rows],
               "files": files + [details], HEADLINE_KEY: as_json(headline),
               CAPTIONS_KEY: dict(captions or {}), TABLES_KEY: tables_json(summaries), "provenance": prov}
    write_json(out / details, payload)
    return payload


def print_summary(payload: dict[str, Any], out: str | Path, as_json: bool) -> None:
    """Print a :func:`write_results` payload's summary on stdout: JSON alone with ``as_json``, else
    one ``key: value`` line per entry and the files written to ``out``."""
    summary = to_jsonable(payload["summary"])
    lines = [f"{key}: {value}" for key, value in summary.items()]
    print(json.dumps(summary, indent=2) if as_json
          else "\n".join([*lines, f"wrote {', '.join(payload['files'])} to {out}"]))
