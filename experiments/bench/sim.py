"""Simulation benchmarks of ``legval bench`` (registered in
:data:`~legval.experiments.bench.core.BENCHMARKS`).

- ``static-rollout``: the project's batched static sweep (:func:`legval.sim.batch.simulate_static_batch`,
  end to end: validation, model build/copy, contact pre-load, rollout, verdicts) against a bare
  ``mujoco.rollout`` of the same models, initial states and controls, timed in the same run;
  compared in steps per second (target ≥ 80 % of the bare rollout).
- ``servo-batch``: the servo-controlled biped batched over K MjData with one vectorized controller
  evaluation per step (:func:`legval.sim.biped_batch.run_batch`) against bare ``mj_step`` on the same
  model replaying the batched run's controls open-loop (same states, no controller), in robot-steps
  per second (target ≥ 50 %); for reference also the per-robot Python servo
  (:func:`legval.sim.biped.run` with :class:`legval.controllers.servo.StandingServo`) on one robot.
- ``servo-solve``: the servos' per-step linear solves in scalars
  (:func:`legval.controllers.servo.solve_2x2`, :func:`~legval.controllers.servo.solve_3x3`)
  against ``numpy.linalg.solve`` on the same systems, one system per call as in a servo step.
- ``drake-static``: one static run of the leg in Drake (:func:`legval.sim.drake.simulate_static`,
  the TAMSI preset) against MuJoCo's (:func:`legval.sim.static.simulate_static`, chosen settings) on
  the same cases and torques, as a ratio of times per run; needs the extra legval[drake] (left out
  of the default run without it).

The report's benchmarks are in :mod:`legval.experiments.bench.report`.
"""

from __future__ import annotations

import time

import mujoco
import mujoco.rollout
import numpy as np

from legval.experiments.bench.core import (
    BENCHMARKS,
    NEEDS_EXTRA,
    BenchConfig,
    BenchResult,
    best_time,
    register,
)
from legval.experiments.bench.theory import STATIC_LP_LEG
from legval.models.leg import resolve_settings
from legval.sim import drake
from legval.sim.batch import StaticCase, prepare, simulate_static_batch
from legval.sim.static import (
    HOLD_TIME,
    SETTLE_TIME,
    held_optimum,
    quiet_mujoco_warnings,
    simulate_static,
    torques_on_path,
)

#: the target: batched sweep ≥ 80 % of the bare rollout's steps/s
STATIC_ROLLOUT_TARGET = 0.8


def static_cases(n: int) -> list[StaticCase]:
    """n cases of the bench leg under its optimal torques (:func:`legval.sim.static.held_optimum`) at foot
    positions across the reach (γ = +1)."""
    p = STATIC_LP_LEG
    x = p.x_star * np.linspace(-0.8, 0.8, n)
    held = held_optimum(p, x, 1)
    return [StaticCase(p, float(x[i]), 1, float(held.M1[i]), float(held.M2[i])) for i in range(n)]


@register("static-rollout", "batched static sweep (sim.batch) vs a bare mujoco.rollout, steps/s")
def bench_static_rollout(config: BenchConfig) -> BenchResult:
    """simulate_static_batch on n cases vs mujoco.rollout on the same prepared models (2 threads)."""
    n = 8 if config.points <= 10_000 else 32
    nthread = 2
    cases = static_cases(n)
    s = resolve_settings("chosen")
    nstep = round(SETTLE_TIME / s.timestep) + round(HOLD_TIME / s.timestep)
    with quiet_mujoco_warnings():
        cand_s, runs = best_time(lambda: simulate_static_batch(cases, nthread=nthread), config.repeat)
        cache: dict = {}
        prepared = [prepare(c, s, cache) for c in cases]
        models = [pr.model for pr in prepared]
        state0 = np.stack([pr.state0 for pr in prepared])
        ctrl = np.stack([pr.ctrl for pr in prepared])[:, None, :]
        warm = np.stack([pr.warmstart for pr in prepared])

        def bare() -> np.ndarray:
            datas = [mujoco.MjData(models[0]) for _ in range(nthread)]
            with mujoco.rollout.Rollout(nthread=nthread) as r:
                return r.rollout(models, datas, state0, ctrl, nstep=nstep, initial_warmstart=warm)[0]

        base_s, _ = best_time(bare, config.repeat)
    steps = n * nstep
    F_star = np.array([float(held_optimum(c.params, c.x, 1).optimum.F) for c in cases])
    rel = np.abs(np.array([r.F for r in runs]) / F_star - 1)
    return BenchResult(
        name="static-rollout", description=BENCHMARKS["static-rollout"].description,
        candidate=f"simulate_static_batch: {n} cases x {nstep} steps, {nthread} threads, end to end",
        baseline=f"bare mujoco.rollout.Rollout(nthread={nthread}) of the same models and states",
        points=n, baseline_points=n, candidate_s=cand_s, baseline_s=base_s, baseline_extrapolated=False,
        speedup=base_s / cand_s, max_rel_diff=float(rel.max()),
        details={"candidate_steps_per_s": steps / cand_s, "baseline_steps_per_s": steps / base_s,
                 "fraction_of_bare": base_s / cand_s, "target_fraction": STATIC_ROLLOUT_TARGET,
                 "sticks": f"{sum(r.sticks for r in runs)}/{n}", "repeat": config.repeat,
                 "compared": "max |F_sim/F* - 1| over the cases"})


#: the target: batched closed loop ≥ 50 % of bare mj_step's steps/s
SERVO_BATCH_TARGET = 0.5


@register("servo-batch", "batched closed-loop biped (sim.biped_batch) vs bare mj_step replaying its controls")
def bench_servo_batch(config: BenchConfig) -> BenchResult:
    """K = points/150 robots, clamped to [8, 128] (quick: 66, default: 128), of the "a-medium" biped
    for 0.03 s (300 steps each). K matters: the controller's numpy evaluation is shared by all K."""
    from legval.controllers.servo import StandingServo
    from legval.models.biped import build
    from legval.models.contact import ContactSettings
    from legval.sim.biped import initial_state, run
    from legval.sim.biped_batch import BatchServo, run_batch, start_batch
    from legval.theory import standing

    params = standing.BipedParams(10.0, 0.5, 2.5, 0.125, 0.75)
    K = min(128, max(8, config.points // 150))
    duration = 0.03
    model = build(params, ContactSettings())
    servo = StandingServo(model, params)
    theta0, omega0 = np.linspace(0.1, 0.4, K), np.zeros(K)
    best_c = best_b = np.inf
    for _ in range(config.repeat):
        datas = start_batch(model, params, theta0, omega0, servo)
        t0 = time.perf_counter()
        traj = run_batch(model, datas, BatchServo(model, params, servo), duration)
        best_c = min(best_c, time.perf_counter() - t0)
        replay = start_batch(model, params, theta0, omega0, servo)
        n = traj.t.size
        t0 = time.perf_counter()
        for k in range(n):
            for i, d in enumerate(replay):
                d.ctrl[:] = traj.ctrl[i, k]
                mujoco.mj_step(model, d)
        best_b = min(best_b, time.perf_counter() - t0)
    d1 = mujoco.MjData(model)
    sv = StandingServo(model, params)
    initial_state(model, d1, params, float(theta0[0]), 0.0, sv)
    t0 = time.perf_counter()
    single = run(model, d1, sv, 0.01)
    single_rate = single.t.size / (time.perf_counter() - t0)
    steps = traj.steps
    hip = float(np.nanmax(np.abs(traj.hip)))
    return BenchResult(
        name="servo-batch", description=BENCHMARKS["servo-batch"].description,
        candidate=f"run_batch: {K} robots x {n} steps, vectorized servo",
        baseline=f"mj_step per robot ({K} MjData), replaying the batched controls open-loop",
        points=K, baseline_points=K, candidate_s=best_c, baseline_s=best_b, baseline_extrapolated=False,
        speedup=best_b / best_c, max_rel_diff=hip,
        details={"candidate_steps_per_s": steps / best_c, "baseline_steps_per_s": steps / best_b,
                 "fraction_of_bare": best_b / best_c, "target_fraction": SERVO_BATCH_TARGET,
                 "per_robot_python_servo_steps_per_s": single_rate, "repeat": config.repeat,
                 "compared": "max |hip point offset| (m) over the batched run (servo constraint)"})


@register("servo-solve", "the servos' scalar 2x2 and 3x3 solves vs numpy.linalg.solve, one system per call")
def bench_servo_solve(config: BenchConfig) -> BenchResult:
    """min(points, 20 000) random systems of each size, made well conditioned by a dominant
    diagonal (a standing or walking servo step solves one 2×2 system, a spatial one a 3×3):
    the scalar solves on nested lists (as the servos pass them) against ``numpy.linalg.solve``
    on arrays. ``max_rel_diff`` is over every component, relative to the solution's largest."""
    from legval.controllers.servo import solve_2x2, solve_3x3

    n = min(config.points, 20_000)
    rng = np.random.default_rng(0)
    a2, a3 = rng.normal(size=(n, 2, 2)) + 3 * np.eye(2), rng.normal(size=(n, 3, 3)) + 3 * np.eye(3)
    b2, b3 = rng.normal(size=(n, 2)), rng.normal(size=(n, 3))
    args2 = [(*a.ravel().tolist(), *b.tolist()) for a, b in zip(a2, b2, strict=True)]
    args3 = [(a.tolist(), b.tolist()) for a, b in zip(a3, b3, strict=True)]

    def scalar() -> list[tuple[float, ...]]:
        return [solve_2x2(*x) for x in args2] + [solve_3x3(a, b) for a, b in args3]

    def numpy_solve() -> list[np.ndarray]:
        return [np.linalg.solve(a, b) for a, b in zip(a2, b2, strict=True)] + \
               [np.linalg.solve(a, b) for a, b in zip(a3, b3, strict=True)]

    cand_s, cand = best_time(scalar, config.repeat)
    base_s, base = best_time(numpy_solve, config.repeat)
    rel = [float(np.max(np.abs(np.asarray(c) - b)) / np.max(np.abs(b)))
           for c, b in zip(cand, base, strict=True)]
    equal = sum(r == 0.0 for r in rel)
    return BenchResult(
        name="servo-solve", description=BENCHMARKS["servo-solve"].description,
        candidate=f"solve_2x2 and solve_3x3 on {n} systems each (scalars)",
        baseline="numpy.linalg.solve on the same systems, one call each",
        points=2 * n, baseline_points=2 * n, candidate_s=cand_s, baseline_s=base_s,
        baseline_extrapolated=False, speedup=base_s / cand_s, max_rel_diff=max(rel),
        details={"systems_per_size": n, "bit_equal": f"{equal}/{2 * n}",
                 "candidate_us_per_solve": 1e6 * cand_s / (2 * n),
                 "baseline_us_per_solve": 1e6 * base_s / (2 * n), "repeat": config.repeat,
                 "compared": "every solution component, relative to the solution's largest; 0 = bit for bit"})


#: λ of the Drake bench's runs on the threshold path: both engines hold there (Drake's regularized
#: friction cannot hold at the optimum itself, docs/contact-model.md), so both run the same 1.5 s
DRAKE_BENCH_LAMBDA = 0.9


@register("drake-static", "a Drake static run (sim.drake, TAMSI) vs a MuJoCo one (sim.static), time per run")
def bench_drake_static(config: BenchConfig) -> BenchResult:
    """Four cases of the bench leg (γ = +1, x across the reach) at λ = 0.9 on the threshold path: the
    whole run each (plant/model build, pre-load, 1.5 s simulated), Drake TAMSI against MuJoCo chosen.
    ``speedup`` is MuJoCo's time over Drake's (below 1: Drake is slower); ``max_rel_diff`` the largest
    |F_Drake/F_MuJoCo − 1| (both held: the rigid F at the foot's end position in each)."""
    drake.drake_version()  # the typed error naming the extra, before any run
    p = STATIC_LP_LEG
    xs = [float(v) for v in p.x_star * np.linspace(-0.6, 0.6, 4)]
    torques = [torques_on_path(p, x, 1, DRAKE_BENCH_LAMBDA) for x in xs]

    def drake_runs() -> list:
        return [drake.simulate_static(p, x, 1, *M, "tamsi", with_provenance=False)
                for x, M in zip(xs, torques, strict=True)]

    def mujoco_runs() -> list:
        with quiet_mujoco_warnings():
            return [simulate_static(p, x, 1, *M, with_provenance=False)
                    for x, M in zip(xs, torques, strict=True)]

    cand_s, cand = best_time(drake_runs, config.repeat)
    base_s, base = best_time(mujoco_runs, config.repeat)
    rel = max(abs(c.F / b.F - 1) for c, b in zip(cand, base, strict=True))
    n = len(xs)
    return BenchResult(
        name="drake-static", description=BENCHMARKS["drake-static"].description,
        candidate=f"legval.sim.drake.simulate_static, TAMSI preset: {n} runs of 1.5 s",
        baseline=f"legval.sim.static.simulate_static, chosen settings: the same {n} runs",
        points=n, baseline_points=n, candidate_s=cand_s, baseline_s=base_s, baseline_extrapolated=False,
        speedup=base_s / cand_s, max_rel_diff=float(rel),
        details={"drake_s_per_run": cand_s / n, "mujoco_s_per_run": base_s / n,
                 "drake_over_mujoco": cand_s / base_s, "lambda": DRAKE_BENCH_LAMBDA,
                 "held": f"drake {sum(r.sticks for r in cand)}/{n}, mujoco {sum(r.sticks for r in base)}/{n}",
                 "drake": drake.drake_version(), "repeat": config.repeat,
                 "compared": "max |F_Drake/F_MuJoCo - 1| over the cases"})


NEEDS_EXTRA["drake-static"] = drake.available
