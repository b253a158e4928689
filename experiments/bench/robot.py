"""Benchmarks of a robot's own leg (:class:`legval.sim.robot_leg.RobotLeg`) on legval's quadruped:
its traction limit vs one linear programme per point and vs the plain two-link leg's, and one
simulated hold vs the plain leg's static run."""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import linprog

from legval.experiments.bench.core import BENCHMARKS, BenchConfig, BenchResult, best_time, register
from legval.experiments.common.progress import track
from legval.models import model_path
from legval.sim.robot_leg import RobotLeg
from legval.sim.static import held_optimum, simulate_static
from legval.theory.robot_leg import leg_statics, sagittal_pose
from legval.theory.static_force import LegParams, max_friction

#: the plain two-link leg the robot leg is compared with: light uniform links, the Fig. 2 sizes
PLAIN = LegParams.uniform_rods(l1=0.15, l2=0.17, m1=0.3, m2=0.3, mu=0.6, h=0.24, M1max=43.0, M2max=8.6)
#: simulated positions of robot-leg-simulate (m)
SIM_X = (-0.1, 0.0, 0.1)


def quadruped() -> RobotLeg:
    return RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), foot="FR")


def _positions(leg: RobotLeg, n: int) -> np.ndarray:
    """``n`` contact positions over ±0.2 m (inside the quadruped's reach, 0.284 m at its hip height)."""
    return np.linspace(-0.2, 0.2, n)


def linprog_traction(leg: RobotLeg, x: np.ndarray, mu: float, progress: bool = False) -> np.ndarray:
    """F* (direction +1, no cap) by one ``scipy.optimize.linprog`` (HiGHS) per position, on the
    statics (1.20) of the robot leg's pose (computed beforehand, not timed as the baseline's)."""
    b = leg.binding
    k = leg_statics(b.leg, sagittal_pose(b.leg, x, b.hip_height, b.gamma, "report"), 0.0)
    box = leg.torque_box()
    bounds = [(box.lo1, box.hi1), (box.lo2, box.hi2)]
    F = np.full(x.size, np.nan)
    for i in track(range(x.size), "linprog per position", enabled=progress):
        f = np.array([k.f1[i], k.f2[i]])
        n = np.array([k.n1[i], k.n2[i]])
        if not np.all(np.isfinite(f)) or not np.all(np.isfinite(n)):
            continue
        res = linprog(-f, A_ub=[-f, f - mu * n], b_ub=[k.f0[i], mu * k.n0[i] - k.f0[i]], bounds=bounds,
                      method="highs")
        if res.status == 0:
            F[i] = -res.fun + k.f0[i]
    return F


@register("robot-leg-lp", "RobotLeg.max_friction (asymmetric box, round foot) vs one linprog per point")
def bench_robot_leg_lp(config: BenchConfig) -> BenchResult:
    leg = quadruped()
    x = _positions(leg, config.points)
    cand_s, opt = best_time(lambda: leg.max_friction(x, errors="report"), config.repeat)
    sub = np.unique(np.linspace(0, config.points - 1, config.baseline_points).round().astype(int))
    t0 = time.perf_counter()
    F_lp = linprog_traction(leg, x[sub], 0.6, progress=config.progress)
    base_sub_s = time.perf_counter() - t0
    F = np.asarray(opt.F, dtype=float)[sub]  # NaN where there is no optimum
    both = np.isfinite(F) & np.isfinite(F_lp)
    rel = np.abs(F[both] - F_lp[both]) / np.abs(F_lp[both])
    base_s = base_sub_s * config.points / sub.size
    return BenchResult(
        name="robot-leg-lp", description=BENCHMARKS["robot-leg-lp"].description,
        candidate=f"RobotLeg.max_friction on {config.points} positions (one vectorized call)",
        baseline="scipy.optimize.linprog(method='highs') per position on the same statics",
        points=config.points, baseline_points=int(sub.size), candidate_s=cand_s, baseline_s=base_s,
        baseline_extrapolated=sub.size < config.points, speedup=base_s / cand_s,
        max_rel_diff=float(rel.max(initial=0.0)),
        details={"candidate_per_point_s": cand_s / config.points,
                 "baseline_per_point_s": base_sub_s / sub.size,
                 "feasibility_agrees": f"{int((np.isnan(F) == np.isnan(F_lp)).sum())}/{sub.size}",
                 "repeat": config.repeat, "target_speedup": 100.0})


@register("robot-leg-plain", "RobotLeg.max_friction vs legval.max_friction on a plain leg, same count")
def bench_robot_leg_plain(config: BenchConfig) -> BenchResult:
    leg = quadruped()
    x = _positions(leg, config.points)
    xp = PLAIN.x_star * np.linspace(-0.9, 0.9, config.points)
    cand_s, _ = best_time(lambda: leg.max_friction(x, errors="report"), config.repeat)
    base_s, _ = best_time(lambda: max_friction(PLAIN, xp, 1, errors="report"), config.repeat)
    return BenchResult(
        name="robot-leg-plain", description=BENCHMARKS["robot-leg-plain"].description,
        candidate=f"RobotLeg.max_friction on {config.points} positions",
        baseline=f"legval.max_friction on {config.points} positions of a plain two-link leg",
        points=config.points, baseline_points=config.points, candidate_s=cand_s, baseline_s=base_s,
        baseline_extrapolated=False, speedup=base_s / cand_s, max_rel_diff=0.0,
        details={"ratio": cand_s / base_s, "target_ratio_at_most": 10.0, "repeat": config.repeat,
                 "compared": "time only (different legs)"})


@register("robot-leg-simulate",
          "RobotLeg.simulate (the robot's own MJCF, edited) vs simulate_static, per position")
def bench_robot_leg_simulate(config: BenchConfig) -> BenchResult:
    leg = quadruped()
    n = len(SIM_X)
    t0 = time.perf_counter()
    runs = [leg.simulate(x) for x in SIM_X]
    cand_s = time.perf_counter() - t0
    xp = [0.3 * PLAIN.x_star * s for s in (-1, 0, 1)]
    t0 = time.perf_counter()
    for x in xp:
        h = held_optimum(PLAIN, x, 1)
        simulate_static(PLAIN, x, 1, float(h.M1), float(h.M2), with_provenance=False)
    base_s = time.perf_counter() - t0
    rel = max(abs(r.F / r.F_rigid - 1) for r in runs)
    return BenchResult(
        name="robot-leg-simulate", description=BENCHMARKS["robot-leg-simulate"].description,
        candidate=f"RobotLeg.simulate at {n} positions (build, pre-load, 1.5 s simulated)",
        baseline=f"legval.sim.static.simulate_static at {n} positions of a plain two-link leg",
        points=n, baseline_points=n, candidate_s=cand_s, baseline_s=base_s, baseline_extrapolated=False,
        speedup=base_s / cand_s, max_rel_diff=float(rel),
        details={"candidate_per_point_s": cand_s / n, "baseline_per_point_s": base_s / n,
                 "target_per_point_s_at_most": 1.0, "held": f"{sum(r.sticks for r in runs)}/{n}"})
