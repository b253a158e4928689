"""``legval design leg``: choose the leg from the F*(x) atlas, the purpose the paper gives it.

Bolotnik & Kumakshev (1997), end of §4.1: from the atlas one chooses l2, M2⁰, the knee bend γ, the
step s and the foot's position at the start of the stance. Here: given l1, M1⁰, μ, h, δ, the link
masses (uniform rods), a step length s and ranges for l2 and M2⁰, find γ, l2 (and M2⁰) and the
stance interval [x0, x0 + s] maximizing the traction the leg can guarantee over the whole stance,

    max over (γ, l2, M2⁰, x0) of  min over x ∈ [x0, x0 + s] of F*(x),

F* from the closed form of Problem 2.1 (:func:`legval.theory.static_force.max_friction`). Feasible stances
lie inside the reach interval (4.4) with the knee strictly above the plane at every x (so link 1
does not cross Π). F* cannot decrease as M2⁰ grows (a larger box (2.1) contains the smaller), so
without ``target_F`` the largest M2⁰ of the range wins; with ``target_F`` the design is the one
with the smallest M2⁰ on the grid whose best stance reaches the target (the cheapest knee motor).

Method: (1) grid — F* on a grid of spacing dx = s/m (m = ``stance_steps``) for every (γ, l2, M2⁰),
one vectorized call each; the stance minimum is a sliding-window minimum over m + 1 grid points.
(2) refinement of the winner — x0 is polished by bounded scalar maximization within one grid step,
with the stance minimum taken on ``refine_points`` points (kept only if it does not lower the
value). (3) confirmation in MuJoCo at a few stance points: under M1*, M2* the foot sticks with
F = F*, and 2 % past the rigid stick/slip threshold along the path of
:func:`legval.sim.static.torques_on_path` it slips.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import minimize_scalar

from legval.experiments.common.provenance import provenance, to_jsonable, write_json
from legval.experiments.common.sweep import save_figure, write_table
from legval.experiments.leg.cases import L1, M1MAX
from legval.theory import validate
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import LegParams, max_friction

#: relative gap kept from the straight-knee ends ±x* where (1.20) is singular
END_GAP = 1e-6
#: λ of the slip check: 2 % past the rigid stick/slip threshold (λ = 1) on the torque path; the
#: chosen contact settings resolve the threshold to ±0.1 % (docs/contact-model.md), so 2 % is far
#: outside the sim's band yet "just above" the Coulomb limit
SLIP_LAMBDA = 1.02


@dataclass(frozen=True)
class DesignSpec:
    """Inputs of the leg design (SI units).

    Attributes:
        l1: thigh length (m). M1max: hip torque limit M1⁰ (N·m).
        l2_range, M2max_range: (low, high) of the shank length (m) and knee torque limit (N·m).
        n_l2, n_M2: grid sizes over those ranges (≥ 1; 1 takes the low end).
        mu, h, delta: friction coefficient μ (dimensionless), hip height (m), plane inclination (rad).
        m1, m2: link masses (kg, uniform rods). step: stance length s (m), > 0.
        stance_steps: grid steps per stance (dx = s / stance_steps), ≥ 2.
        refine_points: stance samples of the refinement, ≥ 3.
        target_F: the traction (N) the cheapest M2⁰ must guarantee, or None (largest M2⁰).
    """

    l1: float = L1
    M1max: float = M1MAX
    l2_range: tuple[float, float] = (0.15, 0.23)
    M2max_range: tuple[float, float] = (8.6, 30.0)
    n_l2: int = 9
    n_M2: int = 5
    mu: float = 0.5
    h: float = 0.24
    delta: float = 0.0
    m1: float = 0.3
    m2: float = 0.3
    step: float = 0.1
    stance_steps: int = 50
    refine_points: int = 1001
    target_F: float | None = None

    def __post_init__(self) -> None:
        for name in ("l2_range", "M2max_range"):
            lo, hi = getattr(self, name)
            if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
                raise InvalidParameterError(f"DesignSpec.{name} must be (low, high) with 0 < low <= high; "
                                            f"got {(lo, hi)!r}")
        for name, least in (("n_l2", 1), ("n_M2", 1), ("stance_steps", 2), ("refine_points", 3)):
            v = getattr(self, name)
            if not (isinstance(v, int) and v >= least):
                raise InvalidParameterError(f"DesignSpec.{name} must be an integer >= {least}; got {v!r}")
        if not (math.isfinite(self.step) and self.step > 0):
            raise InvalidParameterError(f"DesignSpec.step (stance length s) must be > 0 m; got {self.step!r}")
        if self.target_F is not None and not self.target_F > 0:
            raise InvalidParameterError(f"DesignSpec.target_F must be > 0 N or None; got {self.target_F!r}")
        self.leg(self.l2_range[0], self.M2max_range[0])  # validates l1, M1max, mu, h, delta, masses

    def leg(self, l2: float, M2max: float) -> LegParams:
        """The spec's leg with another shank and knee limit.

        Args:
            l2: shank length (m). M2max: knee torque limit M2⁰ (N·m).
        """
        return LegParams.uniform_rods(l1=self.l1, l2=l2, m1=self.m1, m2=self.m2, delta=self.delta,
                                      mu=self.mu, h=self.h, M1max=self.M1max, M2max=M2max)

    def l2_grid(self) -> np.ndarray:
        """Shank lengths of the grid (m), shape (n_l2,)."""
        return np.linspace(*self.l2_range, self.n_l2)

    def M2_grid(self) -> np.ndarray:
        """Knee torque limits of the grid (N·m), shape (n_M2,)."""
        return np.linspace(*self.M2max_range, self.n_M2)


@dataclass(frozen=True)
class Design:
    """One design: the leg and its stance, and the traction it guarantees.

    Attributes:
        gamma, l2 (m), M2max (N·m): the leg. x0 (m): start of the stance [x0, x0 + step].
        step (m). min_F: min of F* over the stance (N). x_min: where that minimum is (m).
    """

    gamma: int
    l2: float
    M2max: float
    x0: float
    step: float
    min_F: float
    x_min: float


def feasible_F(p: LegParams, x: np.ndarray, gamma: int) -> np.ndarray:
    """F*(x) (N) where the stance is physically possible, −inf elsewhere.

    Possible: Problem 2.1 has a solution (reachable, non-singular, feasible) and the knee O2 is
    strictly above the plane, −l1 cos q1 > −h (link 1 must not cross Π; (4.3) guarantees it).
    """
    opt = max_friction(p, x, gamma, errors="report")
    with np.errstate(invalid="ignore"):
        ok = opt.valid & (-p.l1 * np.cos(opt.q1) > -p.h)
    return np.where(ok, opt.F, -np.inf)


def stance_minimum(p: LegParams, gamma: int, x0: float, step: float, n: int) -> tuple[float, float]:
    """(min F* (N), its x (m)) over n equally spaced points of [x0, x0 + step]; −inf if infeasible."""
    x = np.linspace(x0, x0 + step, n)
    F = feasible_F(p, x, gamma)
    i = int(np.argmin(F))
    return float(F[i]), float(x[i])


def grid_designs(spec: DesignSpec) -> list[Design]:
    """The best stance on the x grid for every (γ, l2, M2⁰) with a feasible stance.

    The x grid is −x*(1 − END_GAP) + k·dx with dx = step/stance_steps, so every candidate stance
    [x0, x0 + step] consists of exactly stance_steps + 1 grid points; ties in min F* go to the
    smallest x0.
    """
    m = spec.stance_steps
    dx = spec.step / m
    out = []
    for gamma in (1, -1):
        for l2 in spec.l2_grid():
            for M2 in spec.M2_grid():
                p = spec.leg(float(l2), float(M2))
                try:
                    xs = p.x_star * (1 - END_GAP)
                except InvalidParameterError:
                    continue
                x = -xs + dx * np.arange(int(np.floor(2 * xs / dx + 1e-9)) + 1)
                if x.size < m + 1:
                    continue  # the step is longer than the reach interval
                win = np.lib.stride_tricks.sliding_window_view(feasible_F(p, x, gamma), m + 1)
                mins = win.min(axis=1)
                k = int(np.argmax(mins))
                if not np.isfinite(mins[k]):
                    continue
                out.append(Design(gamma=gamma, l2=float(l2), M2max=float(M2), x0=float(x[k]), step=spec.step,
                                  min_F=float(mins[k]), x_min=float(x[k + int(np.argmin(win[k]))])))
    return out


def refine(spec: DesignSpec, d: Design) -> Design:
    """Polish x0 within one grid step by bounded maximization of the finely sampled stance minimum.

    The result is kept only if its fine minimum is not below the grid value's fine minimum.
    """
    p = spec.leg(d.l2, d.M2max)
    dx = spec.step / spec.stance_steps

    def neg(x0: float) -> float:
        return -stance_minimum(p, d.gamma, x0, spec.step, spec.refine_points)[0]

    res = minimize_scalar(neg, bounds=(d.x0 - dx, d.x0 + dx), method="bounded", options={"xatol": 1e-7})
    here = stance_minimum(p, d.gamma, d.x0, spec.step, spec.refine_points)
    x0, (F, xm) = (float(res.x), stance_minimum(p, d.gamma, float(res.x), spec.step, spec.refine_points)) \
        if np.isfinite(res.fun) and -res.fun >= here[0] else (d.x0, here)
    return Design(gamma=d.gamma, l2=d.l2, M2max=d.M2max, x0=x0, step=d.step, min_F=F, x_min=xm)


@dataclass(frozen=True)
class DesignResult:
    """The chosen design and the ranking it was chosen from.

    Attributes:
        best: the refined choice. grid_best: the choice on the grid (before refinement).
        ranking: best grid design per (γ, l2, M2⁰), sorted by min F* (descending).
        rule: how M2⁰ was chosen ("largest M2max" or "smallest M2max reaching target_F").
    """

    best: Design
    grid_best: Design
    ranking: list[Design]
    rule: str


@validate.self_checked(spec=validate.Instance(DesignSpec))
def design_leg(spec: DesignSpec) -> DesignResult:
    """Choose γ, l2, M2⁰ and [x0, x0 + s] maximizing min F* over the stance (see the module docstring).

    Args:
        spec: the design's inputs (SI units; :class:`DesignSpec`).

    Returns:
        :class:`DesignResult`: the chosen design and the grid's ranking.

    Raises:
        InvalidParameterError: no (γ, l2, M2⁰) of the grid has a feasible stance of length s, or no
            design reaches ``target_F``.
    """
    ranking = sorted(grid_designs(spec), key=lambda d: (-d.min_F, d.M2max, d.l2, -d.gamma))
    if not ranking:
        raise InvalidParameterError(
            f"no leg of the grid has a stance of length s = {spec.step} m inside its reach interval (4.4) "
            f"with the knee above the plane: shorten the step or widen l2_range {spec.l2_range}")
    if spec.target_F is None:
        M2 = max(d.M2max for d in ranking)
        rule = "largest M2max (F* is nondecreasing in M2max)"
    else:
        reach = [d.M2max for d in ranking if d.min_F >= spec.target_F]
        if not reach:
            raise InvalidParameterError(f"no design reaches target_F = {spec.target_F} N; the best gives "
                                        f"{ranking[0].min_F:.6g} N")
        M2 = min(reach)
        rule = f"smallest M2max whose best stance reaches target_F = {spec.target_F} N"
    grid_best = next(d for d in ranking if d.M2max == M2)
    return DesignResult(best=refine(spec, grid_best), grid_best=grid_best, ranking=ranking, rule=rule)


# --------------------------------------------------------------------------------------------
# Confirmation in MuJoCo
# --------------------------------------------------------------------------------------------


def confirm(spec: DesignSpec, d: Design, points: int = 3) -> list[dict[str, Any]]:
    """Simulate the design at ``points`` stance positions: under the optimal torques (those of
    :func:`legval.sim.static.held_optimum`: M1*, M2*, moved 1e-10 inside the friction cone on a friction
    edge) and at λ = SLIP_LAMBDA.

    Returns one row per position: x, regime, F_star, F_sim (N), sticks_at_optimum, the path's
    λ of the optimum, sticks_above (the run 2 % past the rigid threshold), F_above_rigid (N).
    """
    from legval.sim.static import (
        held_optimum,
        quiet_mujoco_warnings,
        simulate_static,
        threshold_path,
        torques_on_path,
    )

    p = spec.leg(d.l2, d.M2max)
    rows = []
    with quiet_mujoco_warnings():
        for x in np.linspace(d.x0, d.x0 + d.step, points):
            held = held_optimum(p, float(x), d.gamma)
            opt = held.optimum
            at = simulate_static(p, float(x), d.gamma, float(held.M1), float(held.M2), with_provenance=False)
            M1, M2 = torques_on_path(p, float(x), d.gamma, SLIP_LAMBDA)
            above = simulate_static(p, float(x), d.gamma, M1, M2, with_provenance=False)
            rows.append({"x": float(x), "regime": opt.regime[()].name, "F_star": float(opt.F),
                         "F_sim": at.F, "rel_err_F": at.F / float(opt.F) - 1, "sticks_at_optimum": at.sticks,
                         "lam_optimum": float(opt.F / (p.mu * opt.N)),
                         "path": threshold_path(p, float(x), d.gamma)[2],
                         "M1_above": M1, "M2_above": M2, "F_above_rigid": above.F_rigid,
                         "sticks_above": above.sticks})
    return rows


def _figure(spec: DesignSpec, res: DesignResult, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    b = res.best
    others = [r for r in res.ranking if r.M2max == b.M2max and r.gamma == b.gamma and r.l2 != b.l2]
    for d in [b] + others[:4]:
        p = spec.leg(d.l2, d.M2max)
        x = np.linspace(-p.x_star, p.x_star, 600)[1:-1]
        F = feasible_F(p, x, d.gamma)
        ax.plot(x, np.where(np.isfinite(F), F, np.nan), lw=2 if d is b else 0.8,
                label=f"l2={d.l2:.3g} m" + (" (chosen)" if d is b else ""))
    ax.axvspan(b.x0, b.x0 + b.step, color="tab:green", alpha=0.15, label="stance")
    ax.axhline(b.min_F, color="tab:green", ls="--", lw=0.8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("F* (N)")
    ax.set_title(f"γ={b.gamma}, M2⁰={b.M2max:.3g} N·m: min F* = {b.min_F:.4g} N", fontsize=9)
    ax.legend(fontsize=7)
    for gamma, marker in ((1, "o-"), (-1, "s--")):
        for M2 in spec.M2_grid():
            sel = sorted((r for r in res.ranking if r.gamma == gamma and r.M2max == M2), key=lambda r: r.l2)
            if sel:
                ax2.plot([r.l2 for r in sel], [r.min_F for r in sel], marker, ms=3,
                         label=f"γ={gamma:+d}, M2⁰={M2:.3g}")
    ax2.set_xlabel("l2 (m)")
    ax2.set_ylabel("best min F* over the stance (N)")
    ax2.legend(fontsize=6, ncol=2)
    return save_figure(fig, out / "design_leg.png")


#: the largest grid size along l2 or M2⁰, and the most stance points simulated, ``legval design leg``
#: takes (100 x 100 x 2 knee bends is 20 000 legs, each a stance grid and a refinement)
MAX_GRID = 100
MAX_SIM_POINTS = 50


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval design leg``."""
    from legval.experiments.common.options import count, real

    d = DesignSpec()
    for name, help_ in (("l1", "thigh length, m"), ("M1max", "hip torque limit M1⁰, N·m"),
                        ("mu", "friction coefficient, dimensionless"), ("h", "hip height, m"),
                        ("delta", "plane inclination, rad"), ("m1", "thigh mass, kg"),
                        ("m2", "shank mass, kg"), ("step", "stance length s, m")):
        parser.add_argument(f"--{name}", type=real, default=getattr(d, name), metavar="V",
                            help=f"{help_} (default: %(default)s)")
    parser.add_argument("--l2", type=real, nargs=2, default=d.l2_range, metavar=("LO", "HI"),
                        help="range of the shank length l2, m (default: {} {})".format(*d.l2_range))
    parser.add_argument("--M2max", type=real, nargs=2, default=d.M2max_range, metavar=("LO", "HI"),
                        help="range of the knee torque limit M2⁰, N·m (default: {} {})".format(
                            *d.M2max_range))
    parser.add_argument("--n-l2", type=count(1, MAX_GRID), default=d.n_l2, metavar="N",
                        help=f"l2 grid size, 1 to {MAX_GRID} (default: %(default)s)")
    parser.add_argument("--n-M2", type=count(1, MAX_GRID), default=d.n_M2, metavar="N",
                        help=f"M2⁰ grid size, 1 to {MAX_GRID} (default: %(default)s)")
    parser.add_argument("--target-F", type=real, default=None, metavar="F",
                        help="choose the smallest M2⁰ whose best stance guarantees this traction, N "
                             "(default: none, the largest M2⁰)")
    parser.add_argument("--sim-points", type=count(0, MAX_SIM_POINTS), default=3, metavar="N",
                        help=f"stance points simulated in MuJoCo, 0 (none) to {MAX_SIM_POINTS} "
                             "(default: %(default)s)")


def run_cli(args: argparse.Namespace) -> int:
    """Entry point of ``legval design leg``."""
    spec = DesignSpec(l1=args.l1, M1max=args.M1max, l2_range=tuple(args.l2), M2max_range=tuple(args.M2max),
                      n_l2=args.n_l2, n_M2=args.n_M2, mu=args.mu, h=args.h, delta=args.delta, m1=args.m1,
                      m2=args.m2, step=args.step, target_F=args.target_F)
    res = design_leg(spec)
    sim = confirm(spec, res.best, args.sim_points) if args.sim_points > 0 else []
    out = Path(args.out)
    prov = provenance(spec)
    table = [vars(d) | {"rank": i + 1} for i, d in enumerate(res.ranking)]
    files = write_table(table, out / "design_ranking", prov)
    files.append(_figure(spec, res, out))
    summary = {"best": res.best, "grid_best": res.grid_best, "rule": res.rule, "runners_up": res.ranking[1:6],
               "confirmation": sim, "files": files, "provenance": prov}
    write_json(out / "design_leg.json", summary)
    if args.json:
        print(json.dumps(to_jsonable(summary), indent=2))
        return 0
    b = res.best
    print(f"design: gamma={b.gamma:+d}, l2={b.l2:.4g} m, M2max={b.M2max:.4g} N·m, stance [{b.x0:.5g}, "
          f"{b.x0 + b.step:.5g}] m: min F* = {b.min_F:.5g} N at x = {b.x_min:.5g} m ({res.rule})")
    for i, d in enumerate(res.ranking[1:6], 2):
        print(f"  #{i}: gamma={d.gamma:+d}, l2={d.l2:.4g}, M2max={d.M2max:.4g}, x0={d.x0:.5g}: "
              f"{d.min_F:.5g} N")
    for r in sim:
        print(f"  sim x={r['x']:.4g} m: F={r['F_sim']:.6g} N vs F*={r['F_star']:.6g} N, "
              f"sticks={r['sticks_at_optimum']}; "
              f"{100 * (SLIP_LAMBDA - 1):.0f}% past the threshold sticks={r['sticks_above']}")
    print(f"wrote {out}")
    return 0
