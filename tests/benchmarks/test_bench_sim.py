"""Simulation benchmarks: correctness of what they time (never their speed)."""

from legval.experiments.bench.cli import run
from legval.experiments.bench.core import BENCHMARKS, BenchConfig


def test_static_rollout_bench_simulates_the_optimum():
    (r,) = run(BenchConfig(points=10, baseline_points=1, repeat=1, progress=False), ["static-rollout"])
    assert r.details["sticks"] == "8/8", "every foot under its optimal torques must hold"
    # static equilibrium makes F exact up to pose drift (~1e-5 relative, measured)
    assert r.max_rel_diff < 1e-5, f"batched F vs F*: {r.max_rel_diff}"
    assert r.candidate_s > 0 and r.baseline_s > 0


def test_servo_batch_bench_holds_the_servo_constraint():
    (r,) = run(BenchConfig(points=10, baseline_points=1, repeat=1, progress=False), ["servo-batch"])
    # the hip point O of every batched robot stays put (measured ~4e-9 m): 1e-7 m
    assert r.max_rel_diff < 1e-7, f"hip point drift {r.max_rel_diff} m"
    assert r.points == 8 and r.details["candidate_steps_per_s"] > 0  # K = 8 at points = 10


def test_servo_solve_bench_solves_the_same_systems():
    (r,) = run(BenchConfig(points=300, baseline_points=1, repeat=1, progress=False), ["servo-solve"])
    # both are LU with partial pivoting on well-conditioned systems (cond < 10 by the dominant
    # diagonal): 1e-12 relative allows any backward-stable solve's rounding (bit for bit measured)
    assert r.max_rel_diff <= 1e-12, f"scalar vs numpy solve: {r.max_rel_diff}"
    assert r.points == 600 and r.details["bit_equal"].endswith("/600")
    assert r.candidate_s > 0 and r.baseline_s > 0


def test_report_bench_is_registered_and_skippable():
    names = {"static-lp", "static-rollout", "servo-batch", "report-concurrent", "report-cache"}
    assert names <= set(BENCHMARKS)


def test_drake_static_bench_runs_the_same_held_cases():
    """Both engines hold the four λ = 0.9 cases; their F differ by Drake's creep alone: ~1e-8 m of slip
    times dλ/dx ≈ 30 /m ≈ 3e-7 (tests/sim/test_drake.py), so 1e-6."""
    import pytest

    from legval.sim import drake

    pytest.importorskip("pydrake", reason=f"Drake is the optional extra legval[drake]: {drake.INSTALL_HINT}")
    (r,) = run(BenchConfig(points=10, baseline_points=1, repeat=1, progress=False), ["drake-static"])
    assert r.details["held"] == "drake 4/4, mujoco 4/4"
    assert r.max_rel_diff < 1e-6, f"Drake vs MuJoCo F: {r.max_rel_diff}"
    assert r.candidate_s > 0 and r.baseline_s > 0


def test_default_bench_run_leaves_out_a_missing_extra(monkeypatch):
    """Without its extra the Drake bench is left out of the default run (and only it)."""
    from legval.experiments.bench import cli, core

    seen = []
    monkeypatch.setitem(core.NEEDS_EXTRA, "drake-static", lambda: False)
    for name, b in list(BENCHMARKS.items()):
        monkeypatch.setitem(BENCHMARKS, name, core.Benchmark(name, b.description,
                                                              lambda c, n=name: seen.append(n)))
    cli.run(BenchConfig(points=10, baseline_points=1, repeat=1, progress=False))
    assert seen == [n for n in BENCHMARKS if n != "drake-static"]
