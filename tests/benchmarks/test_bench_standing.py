"""Benchmark of 10⁴ lift-off predictions (``legval bench``, standing-liftoff entry).

pytest runs with ``--benchmark-disable``, so the benchmark executes once as a plain test; the
assertions are about agreeing results, never about speed.
"""

import numpy as np
from numpy.testing import assert_allclose

from legval.experiments.bench import cli as bench_cli
from legval.experiments.bench import core as bench
from legval.experiments.bench import theory as bench_theory
from legval.theory import standing

J, DELTA, H = bench_theory.STANDING_LIFTOFF_JDH


def test_bench_liftoff_many_10k(benchmark):
    """10⁴ predictions in one call: every state gets a reason, lift-off states a finite τ with
    R_z = 0 there (1e-6: RK4 error at step 0.01 plus the bisection's 2⁻⁵⁰ step), and 20 spread
    states agree with the scalar solve_ivp liftoff: same reason, τ to 1e-6 relative."""
    th, om = bench_theory.standing_liftoff_states(bench_theory.STANDING_LIFTOFF_POINTS)
    out = benchmark(standing.liftoff_many, J, DELTA, H, th, om)
    assert out.tau.shape == (10_000,)
    rz = out.reason_code == 0
    assert 0.1 < rz.mean() < 0.9                         # a mix of lift-offs and bounded orbits
    assert np.all(np.isfinite(out.tau[rz])) and np.all(np.isnan(out.tau[~rz & (out.reason_code != 1)]))
    assert_allclose(standing.vertical_reaction(out.theta[rz], out.omega[rz], J, DELTA, H), 0.0,
                    atol=1e-6, err_msg="R_z at the batch lift-off points")
    for i in np.linspace(0, th.size - 1, 20).astype(int):
        ref = standing.liftoff(J, DELTA, H, float(th[i]), float(om[i]))
        assert standing.REASON_CODES[out.reason_code[i]] is ref.reason, i
        if ref.tau is not None:
            assert_allclose(out.tau[i], ref.tau, rtol=1e-6, err_msg=f"tau of state {i}")


def test_bench_registry_entry_agrees():
    """The registered benchmark on a small size: reasons all agree and τ to 1e-6 (as above)."""
    (r,) = bench_cli.run(bench.BenchConfig(points=200, baseline_points=10, repeat=1, progress=False),
                     ["standing-liftoff"])
    assert r.points == 200 and r.details["reasons_agree"] == "10/10"
    assert r.max_rel_diff <= 1e-6
    assert_allclose(r.speedup, r.baseline_s / r.candidate_s, rtol=1e-12)
