"""Benchmarks of the analytic laws: the closed-form optimum vs linprog, batched lift-off vs one ODE
per start, the touch points of F* with (3.12) by tree bisection vs one halving per call."""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import linprog

from legval.experiments.bench.core import BENCHMARKS, BenchConfig, BenchResult, best_time, register
from legval.experiments.common.progress import track
from legval.experiments.leg.cases import H_GRID, L1, L2_ATLAS, M1MAX, MU_GRID, admissible_l2, leg
from legval.theory import standing, static_atlas
from legval.theory.static_force import LegParams, force_coefficients, max_friction

# --------------------------------------------------------------------------------------------
# static-lp: the closed-form optimum of Problem 2.1 vs linprog
# --------------------------------------------------------------------------------------------

#: the Fig. 2 leg of Bolotnik & Kumakshev with light uniform links on a slightly tilted plane
#: (so that f0, n0 ≠ 0 and the heavy-leg formulas are exercised)
STATIC_LP_LEG = LegParams.uniform_rods(l1=L1, l2=0.17, m1=0.3, m2=0.3, delta=0.05, mu=0.2,
                                       h=0.24, M1max=M1MAX, M2max=8.6)


def linprog_max_friction(p: LegParams, x: np.ndarray, gamma: int,
                         progress: bool = False) -> np.ndarray:
    """F* of Problem 2.1 by one ``scipy.optimize.linprog`` (HiGHS) call per foot position.

    The coefficients (1.20)/(2.5) are computed beforehand (vectorized) and are not timed as
    part of the baseline; infeasible points give NaN. Returns F* shaped like x (N).
    """
    k = force_coefficients(p, x, gamma)
    f1, f2, f0, v1, v2, v0 = (np.ravel(a) for a in (k.f1, k.f2, k.f0, k.v1, k.v2, k.v0))
    bounds = [(-p.M1max, p.M1max), (-p.M2max, p.M2max)]
    F = np.full(f1.size, np.nan)
    for i in track(range(f1.size), "linprog per point", enabled=progress):
        # max f·M + f0  s.t.  −f·M ≤ f0 (2.2),  −v·M ≤ v0 (2.5),  |M_i| ≤ M_i⁰ (2.1)
        res = linprog(-np.array([f1[i], f2[i]]),
                      A_ub=np.array([[-f1[i], -f2[i]], [-v1[i], -v2[i]]]),
                      b_ub=np.array([f0[i], v0[i]]), bounds=bounds, method="highs")
        if res.status == 0:
            F[i] = -res.fun + f0[i]
    return F.reshape(np.shape(x))


@register("static-lp", "vectorized max_friction (2.10)-(2.21) vs one linprog (HiGHS) per point")
def bench_static_lp(config: BenchConfig) -> BenchResult:
    """max_friction on ``points`` feet over the reach interval vs linprog on a subsample."""
    p, gamma = STATIC_LP_LEG, 1
    x = p.x_star * np.linspace(-1, 1, config.points + 2)[1:-1]  # interior: sin q2 ≠ 0
    cand_s, opt = best_time(lambda: max_friction(p, x, gamma, errors="report"), config.repeat)
    sub = np.unique(np.linspace(0, config.points - 1, config.baseline_points).round().astype(int))
    t0 = time.perf_counter()
    F_lp = linprog_max_friction(p, x[sub], gamma, progress=config.progress)
    base_sub_s = time.perf_counter() - t0
    F = opt.F[sub]
    same_feasibility = np.isnan(F) == np.isnan(F_lp)
    both = ~np.isnan(F) & ~np.isnan(F_lp)
    rel = np.abs(F[both] - F_lp[both]) / np.maximum(np.abs(F_lp[both]), 1e-300)
    base_s = base_sub_s * config.points / sub.size
    return BenchResult(
        name="static-lp", description=BENCHMARKS["static-lp"].description,
        candidate=f"max_friction on {config.points} foot positions (one vectorized call)",
        baseline="scipy.optimize.linprog(method='highs'), one call per foot position",
        points=config.points, baseline_points=int(sub.size), candidate_s=cand_s,
        baseline_s=base_s, baseline_extrapolated=sub.size < config.points,
        speedup=base_s / cand_s, max_rel_diff=float(rel.max(initial=0.0)),
        details={"candidate_per_point_s": cand_s / config.points,
                 "baseline_per_point_s": base_sub_s / sub.size,
                 "feasibility_agrees": f"{int(same_feasibility.sum())}/{sub.size}",
                 "compared_points": int(both.sum()), "repeat": config.repeat,
                 "leg": p, "gamma": gamma, "target_speedup": 1000.0})


# --------------------------------------------------------------------------------------------
# standing-liftoff: vectorized lift-off predictions vs one event-located solve_ivp per state
# --------------------------------------------------------------------------------------------

#: (j, δ, h) of the lift-off benchmark: portrait а (stable lower equilibrium, no critical points),
#: where initial states give a mix of bounded orbits and lift-offs
STANDING_LIFTOFF_JDH = (1.5, 0.3, 0.8)
#: the benchmark's size: 10⁴ lift-off predictions (``--points`` caps it further)
STANDING_LIFTOFF_POINTS = 10_000


def standing_liftoff_states(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """n reproducible initial states (θ0 ∈ [−2π, 0], θ'0 ∈ [−2, 2]) with R_z > 0 at τ = 0."""
    j, delta, h = STANDING_LIFTOFF_JDH
    rng = np.random.default_rng(seed)
    th, om = np.empty(0), np.empty(0)
    while th.size < n:
        t, w = rng.uniform(-2 * np.pi, 0, 4 * n), rng.uniform(-2, 2, 4 * n)
        ok = np.asarray(standing.vertical_reaction(t, w, j, delta, h)) > 0
        th, om = np.concatenate([th, t[ok]]), np.concatenate([om, w[ok]])
    return th[:n], om[:n]


@register("standing-liftoff", "liftoff_many (vectorized RK4) vs liftoff (solve_ivp, events) per state")
def bench_standing_liftoff(config: BenchConfig) -> BenchResult:
    """min(points, 10⁴) lift-off predictions of Beletsky & Golubitskaya §3–4 in one vectorized
    call vs the scalar event-located :func:`legval.theory.standing.liftoff` on a subsample."""
    j, delta, h = STANDING_LIFTOFF_JDH
    n = min(config.points, STANDING_LIFTOFF_POINTS)
    th, om = standing_liftoff_states(n)
    cand_s, batch = best_time(lambda: standing.liftoff_many(j, delta, h, th, om), config.repeat)
    sub = np.unique(np.linspace(0, n - 1, min(config.baseline_points, n)).round().astype(int))
    t0 = time.perf_counter()
    ref = [standing.liftoff(j, delta, h, float(th[i]), float(om[i]))
           for i in track(sub, "liftoff per state", enabled=config.progress)]
    base_sub_s = time.perf_counter() - t0
    codes = np.array([standing.REASON_CODES.index(r.reason) for r in ref])
    same = codes == batch.reason_code[sub]
    tau_ref = np.array([np.nan if r.tau is None else r.tau for r in ref])
    both = same & np.isfinite(tau_ref)
    rel = np.abs(batch.tau[sub][both] - tau_ref[both]) / np.maximum(np.abs(tau_ref[both]), 1e-300)
    base_s = base_sub_s * n / sub.size
    return BenchResult(
        name="standing-liftoff", description=BENCHMARKS["standing-liftoff"].description,
        candidate=f"standing.liftoff_many on {n} initial states (one vectorized call)",
        baseline="standing.liftoff (DOP853, event location), one call per state",
        points=n, baseline_points=int(sub.size), candidate_s=cand_s, baseline_s=base_s,
        baseline_extrapolated=sub.size < n, speedup=base_s / cand_s,
        max_rel_diff=float(rel.max(initial=0.0)),
        details={"candidate_per_point_s": cand_s / n, "baseline_per_point_s": base_sub_s / sub.size,
                 "reasons_agree": f"{int(same.sum())}/{sub.size}",
                 "reason_counts": dict(zip([r.value for r in standing.REASON_CODES],
                                           np.bincount(batch.reason_code, minlength=4).tolist(),
                                           strict=True)),
                 "repeat": config.repeat, "j_delta_h": STANDING_LIFTOFF_JDH})


# --------------------------------------------------------------------------------------------
# static-touch-points: the ends of F* on (3.12), tree bisection vs one halving per call
# --------------------------------------------------------------------------------------------

def atlas_legs() -> list[tuple[LegParams, int]]:
    """The legs of the Figs. 3–6 panels (h, μ, l2, M2⁰ = 10 and 30 N·m) with both knee bends."""
    return [(leg(l2, h, mu, M2), gamma) for h in H_GRID for mu in MU_GRID for l2 in L2_ATLAS
            if admissible_l2(l2, h) for M2 in (10.0, 30.0) for gamma in (1, -1)]


def plain_touch_ends(p: LegParams, gamma: int) -> list[float]:
    """The baseline: the interior ends of the touch intervals of F* with (3.12) on the grid of
    :func:`legval.theory.static_atlas.bound_intervals` (:func:`~legval.theory.static_atlas.bound_grid`),
    each bracket halved BISECT_STEPS times with one :func:`~legval.theory.static_atlas.on_bound`
    call per halving (m), sorted."""
    x = static_atlas.bound_grid(p)
    on = static_atlas.on_bound(p, x, gamma)
    i = np.flatnonzero(np.diff(on.astype(np.int8)) != 0)
    a, b = x[i], x[i + 1]
    state_a = static_atlas.on_bound(p, a, gamma)
    for _ in range(static_atlas.BISECT_STEPS):
        m = 0.5 * (a + b)
        same = static_atlas.on_bound(p, m, gamma) == state_a
        a, b = np.where(same, m, a), np.where(same, b, m)
    return sorted((0.5 * (a + b)).tolist())


def tree_touch_ends(p: LegParams, gamma: int) -> list[float]:
    """The candidate: the same ends from :func:`legval.theory.static_atlas.bound_intervals` (m)."""
    return sorted(e for iv in static_atlas.bound_intervals(p, gamma) for e in (iv.lo, iv.hi)
                  if abs(e) != p.x_star)


@register("static-touch-points", "touch points of F* with (3.12): tree bisection vs one halving per call")
def bench_static_touch_points(config: BenchConfig) -> BenchResult:
    """The touch points of every Figs. 3–6 curve (``legval claims static`` spends most of its time
    finding such points): bound_intervals, five halvings per ``on_bound`` call, against the plain
    bisection with one call per halving, on all legs (quick: the first 16)."""
    legs = atlas_legs()
    if config.points <= 10_000:
        legs = legs[:16]
    cand_s, cand = best_time(lambda: [tree_touch_ends(p, g) for p, g in legs], config.repeat)
    base_s, base = best_time(lambda: [plain_touch_ends(p, g) for p, g in legs], config.repeat)
    ends = sum(len(e) for e in base)
    same_count = all(len(c) == len(b) for c, b in zip(cand, base, strict=True))
    diff = max((abs(c - b) / max(abs(b), 1e-300) for cl, bl in zip(cand, base, strict=True)
                for c, b in zip(cl, bl, strict=True)), default=0.0) if same_count else float("inf")
    return BenchResult(
        name="static-touch-points", description=BENCHMARKS["static-touch-points"].description,
        candidate=f"static_atlas.bound_intervals on {len(legs)} curves (grid + tree bisection)",
        baseline="the same grid, then one on_bound call per halving",
        points=len(legs), baseline_points=len(legs), candidate_s=cand_s, baseline_s=base_s,
        baseline_extrapolated=False, speedup=base_s / cand_s,
        max_rel_diff=diff,
        details={"interior_ends": ends, "halvings": static_atlas.BISECT_STEPS, "repeat": config.repeat,
                 "compared": "every interior end (m), relative; 0 = bit for bit"})
