"""One configure/run/CLI path for the experiments that evaluate a list of cases on a process pool
and write their tables (``legval standing``, ``walking``, ``spatial``): each declares a
:class:`BatchSpec` — its cases, its per-case evaluation, how it writes its rows — and this module
does the rest the same way for all: the ``--full``/``--jobs``/``--video`` options, the pool, the
summary printed, the video. A caller (a test) may pass its own cases instead of the spec's.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from legval.theory import validate
from legval.theory.errors import InvalidParameterError

#: the declared checks of a batch experiment's ``run_experiment(out, full, workers, quiet, cases)``
#: (the boundary: ``cases`` is checked by :func:`run`)
RUN_CHECKS = {"out": validate.Folder(), "full": validate.Flag(False), "workers": validate.Count(2, hi=256),
              "quiet": validate.Flag(), "cases": validate.Checked()}


@dataclass(frozen=True)
class BatchSpec:
    """An experiment over a list of cases.

    Attributes:
        name: its command word and the stem of its JSON file; also the report section whose
            measured time its ``--full`` help quotes.
        full_help: what ``--full`` runs (the help adds the measured times).
        cases: ``cases(full)`` → the cases of the quick or the full run.
        case_type: the type every case is (a caller's cases are checked against it).
        evaluate: one case → its row (a module-level function: it runs in worker processes).
        write: ``write(out, rows, full)`` → the JSON payload it wrote (tables, figures, summary,
            headline targets).
        video: its ``--video`` writer, ``video(path=, width=, height=, speed=)``
            (``legval.experiments.common.video.write_from_args``); a function of the experiment's
            module that imports the writer inside it, so the report's cache key holds its source.
    """

    name: str
    full_help: str
    cases: Callable[[bool], list[Any]]
    case_type: type
    evaluate: Callable[[Any], Any]
    write: Callable[[Path, list[Any], bool], dict[str, Any]]
    video: Callable[..., Any]


def configure(spec: BatchSpec, parser: argparse.ArgumentParser) -> None:
    """``--full`` (with the measured times), ``--jobs`` and ``--video``."""
    from legval.experiments.common.options import add_jobs, expected
    from legval.sim.render import add_video_argument

    parser.add_argument("--full", action="store_true", help=f"{spec.full_help}; {expected(spec.name)}")
    add_jobs(parser, 2, "worker processes")
    add_video_argument(parser)


def run(spec: BatchSpec, out: Any, full: bool = False, workers: int = 2, quiet: bool = False,
        cases: Sequence[Any] | None = None) -> dict[str, Any]:
    """Evaluate the spec's cases (or ``cases``) on ``workers`` processes, write them into ``out``;
    return the JSON payload.

    Raises:
        InvalidParameterError: ``cases`` is not a sequence of the spec's case type (checked before
            any run).
    """
    from legval.experiments.common.progress import parallel_map

    if cases is None:
        todo = spec.cases(full)
    else:
        if isinstance(cases, str | bytes) or not isinstance(cases, Sequence) or not cases \
                or not all(isinstance(c, spec.case_type) for c in cases):
            raise InvalidParameterError(f"cases must be a non-empty sequence of {spec.case_type.__name__}; "
                                        f"got {type(cases).__name__}")
        todo = list(cases)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = parallel_map(spec.evaluate, todo, spec.name, quiet, workers)
    return spec.write(out, rows, full)


def run_cli(spec: BatchSpec, args: argparse.Namespace) -> int:
    """The command: run, print the summary, write the ``--video`` if asked."""
    from legval.experiments.common.provenance import print_summary
    from legval.experiments.common.video import write_from_args

    payload = run(spec, args.out, full=args.full, workers=args.jobs, quiet=args.quiet)
    print_summary(payload, args.out, args.json)
    write_from_args(spec.video, args)
    return 0


__all__ = ["RUN_CHECKS", "BatchSpec", "configure", "run", "run_cli"]
