"""Benchmarks of the robot leg (``legval bench``, robot-leg-* entries): what they compare agrees;
speed is never asserted."""

import json

import numpy as np
from numpy.testing import assert_allclose

from legval.experiments import commands as cli
from legval.experiments.bench import robot as bench_robot


def test_linprog_baseline_equals_max_friction() -> None:
    leg = bench_robot.quadruped()
    x = np.linspace(-0.2, 0.2, 25)
    F_lp = bench_robot.linprog_traction(leg, x, 0.6)
    F = leg.max_friction(x, errors="report").F
    assert np.array_equal(np.isnan(F), np.isnan(F_lp)), "feasibility differs from linprog"
    # the same LP vertex in floating point: 1e-9 relative (HiGHS's 1e-7 feasibility on O(1) torque
    # coefficients gives exact vertices here; seen: 0)
    ok = ~np.isnan(F)
    assert ok.sum() >= 20
    assert_allclose(F[ok], F_lp[ok], rtol=1e-9)


def test_bench_cli_robot_entries(tmp_path, capsys) -> None:
    argv = ["bench", "--only", "robot-leg-lp", "robot-leg-plain", "robot-leg-simulate", "--points", "500",
            "--baseline-points", "10", "--repeat", "1", "--json", "--quiet", "--out", str(tmp_path)]
    assert cli.main(argv) == 0
    results = {r["name"]: r for r in json.loads(capsys.readouterr().out)["benchmarks"]}
    lp = results["robot-leg-lp"]
    assert lp["details"]["feasibility_agrees"] == "10/10" and lp["max_rel_diff"] <= 1e-9
    plain = results["robot-leg-plain"]
    assert_allclose(plain["details"]["ratio"], plain["candidate_s"] / plain["baseline_s"], rtol=1e-12)
    sim = results["robot-leg-simulate"]
    # every simulated position held with the rigid force (tests/sim/test_robot_leg_hold.py: 1e-9)
    assert sim["details"]["held"] == "3/3" and sim["max_rel_diff"] <= 1e-9
