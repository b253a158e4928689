"""``legval bench``: run the registered benchmarks (theory and simulation), print them, write bench.json."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from legval.experiments.bench import report as _report_benchmarks  # noqa: F401  (registers its benchmarks)
from legval.experiments.bench import robot as _robot_benchmarks  # noqa: F401  (registers its benchmarks)
from legval.experiments.bench import sim as _sim_benchmarks  # noqa: F401  (registers its benchmarks)
from legval.experiments.bench import theory as _theory_benchmarks  # noqa: F401  (registers its benchmarks)
from legval.experiments.bench.core import BENCHMARKS, BenchConfig, BenchResult
from legval.experiments.common.provenance import provenance, to_jsonable, write_json
from legval.theory import validate
from legval.theory.errors import InvalidParameterError

# --------------------------------------------------------------------------------------------
# running and printing
# --------------------------------------------------------------------------------------------


@validate.self_checked(config=validate.Instance(BenchConfig))
def run(config: BenchConfig, only: list[str] | None = None) -> list[BenchResult]:
    """Run the named benchmarks (default: all, less those whose optional extra is not installed:
    :data:`~legval.experiments.bench.core.NEEDS_EXTRA`) in registration order; a named one whose extra
    is missing raises its typed error."""
    from legval.experiments.bench.core import NEEDS_EXTRA

    names = [n for n in BENCHMARKS if n not in NEEDS_EXTRA or NEEDS_EXTRA[n]()] if not only else only
    unknown = [n for n in names if n not in BENCHMARKS]
    if unknown:
        raise InvalidParameterError(
            f"unknown benchmark(s) {unknown}; registered: {', '.join(BENCHMARKS)}")
    return [BENCHMARKS[n].run(config) for n in names]


def format_result(r: BenchResult) -> str:
    """Human-readable lines for one result."""
    how = (f"measured on {r.baseline_points} of the points, extrapolated linearly to {r.points}"
           if r.baseline_extrapolated else f"measured on all {r.points} points")
    return "\n".join([
        f"{r.name}: {r.description}",
        f"  candidate: {r.candidate}: {r.candidate_s:.4g} s (best of {r.details.get('repeat', 1)})",
        f"  baseline:  {r.baseline}: {r.baseline_s:.4g} s ({how})",
        f"  speedup:   {r.speedup:.4g}x",
        f"  max relative difference on the {r.baseline_points} compared points: {r.max_rel_diff:.3g}",
    ] + [f"  {k.replace('_', ' ')}: {v}" for k, v in r.details.items()
         if k in ("candidate_per_point_s", "baseline_per_point_s", "feasibility_agrees",
                  "reasons_agree", "ratio", "reused", "compared")])


#: the largest problem size ``legval bench`` takes (a theory benchmark holds a few arrays of this many
#: points: 10^7 is a few hundred MB)
MAX_BENCH_POINTS = 10_000_000
#: what ``--quick`` sets, and the benchmarks it leaves out unless ``--only`` names them (each runs the
#: quick report twice, minutes rather than seconds)
QUICK_POINTS, QUICK_BASELINE_POINTS = 10_000, 50
SLOW = ("report-concurrent", "report-cache")


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval bench``."""
    from legval.experiments.common.options import add_full, add_sized, count

    d = BenchConfig()
    parser.add_argument("--only", nargs="+", metavar="NAME",
                        help=f"benchmarks to run, of: {', '.join(BENCHMARKS)} (default: all)")
    add_full(parser, f"a fast smoke run: {QUICK_POINTS} points, {QUICK_BASELINE_POINTS} baseline points, "
             f"and without {' and '.join(SLOW)} (each runs the quick report twice) unless --only names "
             "them", option="--quick")
    add_sized(parser, "--points", d.points, QUICK_POINTS, "problem size of the fast side", least=1,
              most=MAX_BENCH_POINTS, switch="--quick")
    add_sized(parser, "--baseline-points", d.baseline_points, QUICK_BASELINE_POINTS,
              "subsample timed for the slow baseline, at most --points", least=1, most=MAX_BENCH_POINTS,
              switch="--quick")
    parser.add_argument("--repeat", type=count(1, 100), default=d.repeat, metavar="N",
                        help="time the fast side this many times, keep the best (default: %(default)s)")


def run_cli(args: argparse.Namespace) -> int:
    """Entry point of ``legval bench``: print the results, write ``--out``/bench.json."""
    config = BenchConfig(points=int(args.points), baseline_points=int(args.baseline_points),
                         repeat=args.repeat, progress=not args.quiet)
    only = args.only or ([n for n in BENCHMARKS if n not in SLOW] if args.quick else None)
    results = run(config, only)
    payload = {"benchmarks": results, "provenance": provenance(config, only=only)}
    write_json(Path(args.out) / "bench.json", payload)
    if args.json:
        print(json.dumps(to_jsonable(payload), indent=2))
    else:
        print("\n\n".join(format_result(r) for r in results))
        print(f"\nwrote {Path(args.out) / 'bench.json'}")
    return 0
