"""Benchmark of the closed-form optimum of Problem 2.1 (``legval bench``, static-lp entry).

pytest runs with ``--benchmark-disable``, so each benchmark executes once as a plain test; the
assertions are about identical results, never about speed.
"""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.experiments import commands as cli
from legval.experiments.bench import cli as bench_cli
from legval.experiments.bench import core as bench
from legval.experiments.bench import theory as bench_theory
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import max_friction

P = bench_theory.STATIC_LP_LEG


def test_bench_max_friction_vectorized(benchmark):
    x = P.x_star * np.linspace(-1, 1, 10_002)[1:-1]
    opt = benchmark(max_friction, P, x, 1, errors="report")
    sub = np.linspace(0, x.size - 1, 40).astype(int)
    F_lp = bench_theory.linprog_max_friction(P, x[sub], 1)
    assert np.array_equal(np.isnan(opt.F[sub]), np.isnan(F_lp)), "feasibility differs from linprog"
    # both are the same LP vertex computed in floating point: 1e-9 relative (the two must agree)
    assert_allclose(opt.F[sub], F_lp, rtol=1e-9, err_msg="F* vectorized vs linprog per point")


def test_bench_linprog_baseline(benchmark):
    x = P.x_star * np.linspace(-0.9, 0.9, 20)
    F_lp = benchmark(bench_theory.linprog_max_friction, P, x, -1)
    assert_allclose(F_lp, max_friction(P, x, -1).F, rtol=1e-9, err_msg="linprog baseline F*")


def test_bench_cli_json(tmp_path, capsys):
    argv = ["bench", "--only", "static-lp", "--points", "2000", "--baseline-points", "20",
            "--repeat", "1", "--json", "--quiet", "--out", str(tmp_path)]
    assert cli.main(argv) == 0
    payload = json.loads(capsys.readouterr().out)
    (r,) = payload["benchmarks"]
    assert r["name"] == "static-lp" and r["points"] == 2000 and r["baseline_points"] == 20
    assert r["baseline_extrapolated"] is True and r["details"]["feasibility_agrees"] == "20/20"
    # the benchmark's own agreement measure: same 1e-9 as above
    assert r["max_rel_diff"] <= 1e-9
    assert_allclose(r["speedup"], r["baseline_s"] / r["candidate_s"], rtol=1e-12)
    assert payload["provenance"]["versions"]["mujoco"]
    assert json.loads((tmp_path / "bench.json").read_text())["benchmarks"][0]["name"] == "static-lp"


def test_bench_rejects_bad_sizes_and_names():
    with pytest.raises(InvalidParameterError, match="baseline_points"):
        bench.BenchConfig(points=10, baseline_points=20)
    with pytest.raises(InvalidParameterError, match="unknown benchmark"):
        bench_cli.run(bench.BenchConfig(points=10, baseline_points=5), ["no-such"])


def test_touch_points_bench_finds_the_same_ends_bit_for_bit():
    """The static-touch-points entry on its quick size (16 curves): both sides find the same
    number of interior ends, equal bit for bit (the tree evaluates the plain bisection's own
    midpoints), and the curves do have ends to find."""
    (r,) = bench_cli.run(bench.BenchConfig(points=100, baseline_points=10, repeat=1, progress=False),
                         ["static-touch-points"])
    assert r.points == 16 and r.details["interior_ends"] > 10, r.details
    assert r.max_rel_diff == 0.0, f"tree vs plain bisection differ by {r.max_rel_diff}"
