"""The benchmark registry of ``legval bench``: each benchmark is timed against its baseline in the same run.

Benchmarks live in a small registry: a function ``(BenchConfig) -> BenchResult`` registered
with :func:`register` under a name. Later work adds entries (batched simulation, report wall
time) the same way; ``legval bench --only NAME`` runs a subset. Every result states what was
timed, how (best of ``repeat`` runs), whether the baseline was extrapolated from a subsample, and
how far the candidate's numbers are from the baseline's (they must agree: a fast wrong answer is
not a speed-up). These are benchmarks, not timed tests: nothing here asserts a speed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from legval.theory.errors import InvalidParameterError


@dataclass(frozen=True)
class BenchConfig:
    """Sizes of a benchmark run.

    Attributes:
        points: problem size of the candidate (e.g. foot positions), ≥ 1.
        baseline_points: size of the subsample the slow baseline runs on, 1 ≤ · ≤ points.
        repeat: the candidate is timed ``repeat`` times and the best is kept, ≥ 1.
        progress: show progress bars.
    """

    points: int = 100_000
    baseline_points: int = 300
    repeat: int = 3
    progress: bool = True

    def __post_init__(self) -> None:
        if self.points < 1 or self.repeat < 1 or not 1 <= self.baseline_points <= self.points:
            raise InvalidParameterError(
                "bench needs points >= 1, repeat >= 1 and 1 <= baseline_points <= points; got "
                f"points={self.points}, baseline_points={self.baseline_points}, repeat={self.repeat}")


@dataclass(frozen=True)
class BenchResult:
    """One benchmark's numbers (seconds; per-point times are ``*_s / points``).

    Attributes:
        name, description: registry name and one line on what is compared.
        candidate, baseline: what each side runs.
        points: candidate problem size; baseline_points: the baseline's (sub)sample size.
        candidate_s: best wall time of the candidate on all ``points``.
        baseline_s: the baseline's wall time for all ``points`` — measured on
            ``baseline_points`` and scaled linearly when ``baseline_extrapolated``.
        speedup: baseline_s / candidate_s.
        max_rel_diff: largest relative difference of the compared quantity on the subsample.
        details: further numbers (per-point times, agreement counts, parameters).
    """

    name: str
    description: str
    candidate: str
    baseline: str
    points: int
    baseline_points: int
    candidate_s: float
    baseline_s: float
    baseline_extrapolated: bool
    speedup: float
    max_rel_diff: float
    details: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Benchmark:
    """A registered benchmark."""

    name: str
    description: str
    run: Callable[[BenchConfig], BenchResult]


#: name -> whether the optional extra a benchmark needs is installed (the default run leaves it out
#: when not)
NEEDS_EXTRA: dict[str, Callable[[], bool]] = {}

#: name -> benchmark, in registration order
BENCHMARKS: dict[str, Benchmark] = {}


def register(name: str, description: str) -> Callable[[Callable[[BenchConfig], BenchResult]],
                                                      Callable[[BenchConfig], BenchResult]]:
    """Decorator adding ``fn(config) -> BenchResult`` to :data:`BENCHMARKS` under ``name``."""

    def deco(fn: Callable[[BenchConfig], BenchResult]) -> Callable[[BenchConfig], BenchResult]:
        if name in BENCHMARKS:
            raise ValueError(f"benchmark {name!r} is registered twice")
        BENCHMARKS[name] = Benchmark(name, description, fn)
        return fn

    return deco


def best_time(fn: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    """(best wall time in s over ``repeat`` calls, the last call's result)."""
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out
