"""``legval atlas standing``: the theory of Beletsky & Golubitskaya swept over (j, δ, h) and initial states.

For every (j, δ, h) of the grid: the portrait type of Fig. 2/3 (:func:`legval.theory.standing.classify`),
whether the lower equilibrium θ°₁ is stable (2.6), its small-oscillation period (2.3); and for
every initial state — at rest or moving, θ0 = θ_ref − a with θ_ref = θ°₁ where it exists (δ < 1),
else 0, and θ'0 from the grid — the first loss of contact along (1.2) (:func:`legval.theory.standing.liftoff`:
R_z = 0, Φ = 0, or a bounded orbit that never lifts off) and, for bounded oscillations from rest
about a stable θ°₁, the exact period (:func:`legval.theory.standing.period_lower`). Everything is
nondimensional (τ units). A subset of the cases (``--sim N``) is simulated in MuJoCo
(:func:`legval.sim.biped.simulate_standing`, the biped scaled to M = 10 kg, ρ = 0.5 m, μ = 200):
the simulated lift-off time against τ·T. Both sweeps are resumable and run on any executor
(:mod:`legval.experiments.common.sweep`).

Outputs in ``--out``: ``atlas_standing.csv`` (one row per case; ``.parquet`` with pyarrow),
``atlas_standing.json`` (grid, counts, provenance), ``atlas_standing_map.png`` (portrait type over
(δ, h), one panel per j) and ``atlas_standing_liftoff.png`` (lift-off time against a).
"""

from __future__ import annotations

import argparse
import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from legval.experiments.common.provenance import provenance, write_json
from legval.experiments.common.sweep import (
    MAX_CHUNKS,
    Row,
    add_executor_arguments,
    executor_from_args,
    print_summary,
    run_sweep,
    save_figure,
    write_table,
)
from legval.theory import standing, validate
from legval.theory.errors import LegvalError
from legval.theory.standing import (
    classify,
    liftoff,
    lower_equilibrium_stable,
    period_lower,
    period_lower_linear,
    stationary_points,
)


@dataclass(frozen=True)
class StandingGrid:
    """Grid of the standing atlas (nondimensional, (1.1)).

    Attributes:
        j: inertia ratios j ≥ 1. delta: support shifts δ ≥ 0. h: hip heights h > 0.
        amplitude: offsets a of the start θ0 = θ_ref − a (rad). omega0: initial θ' (rad per τ).
        tau_max: integration horizon of :func:`legval.theory.standing.liftoff` (τ units).
    """

    j: tuple[float, ...]
    delta: tuple[float, ...]
    h: tuple[float, ...]
    amplitude: tuple[float, ...]
    omega0: tuple[float, ...]
    tau_max: float = 100.0

    def cases(self) -> list[Row]:
        """Every (j, δ, h, a, θ'0) as a task dict, in lexicographic order."""
        return [{"j": j, "delta": d, "h": h, "amplitude": a, "omega0": w, "tau_max": self.tau_max}
                for j, d, h, a, w in itertools.product(self.j, self.delta, self.h, self.amplitude,
                                                        self.omega0)]


#: quick default: 3·4·3·3·2 = 216 cases (≈ 20 s on 2 cores)
QUICK = StandingGrid(j=(1.5, 2.0, 3.0), delta=(0.0, 0.3, 0.6, 1.2), h=(0.3, 1.0, 2.0),
                     amplitude=(0.1, 0.5, 1.0), omega0=(0.0, 0.5))
#: --full: 5·8·6·5·3 = 3600 cases
FULL = StandingGrid(j=(1.2, 1.5, 2.0, 3.0, 5.0), delta=(0.0, 0.2, 0.4, 0.6, 0.8, 0.95, 1.2, 1.6),
                    h=(0.2, 0.5, 1.0, 1.5, 2.0, 3.0), amplitude=(0.05, 0.2, 0.5, 1.0, 1.5),
                    omega0=(0.0, 0.5, -0.5))


def _case(t: Row) -> Row:
    j, d, h, a, w = t["j"], t["delta"], t["h"], t["amplitude"], t["omega0"]
    portrait = classify(j, d, h)
    stable = d < 1 and lower_equilibrium_stable(j, d, h)
    ref = float(stationary_points(j, d)[0]) if d < 1 else 0.0
    theta0 = ref - a
    row = t | {"portrait": portrait.value, "lower_stable": stable, "theta_ref": ref, "theta0": theta0,
               "period_linear": period_lower_linear(j, d, h) if stable else math.nan}
    try:
        ev = liftoff(j, d, h, theta0, w, t["tau_max"])
    except LegvalError as exc:
        return row | {"reason": "", "tau_event": math.nan, "theta_event": math.nan,
                      "omega_event": math.nan, "period": math.nan, "status": f"{type(exc).__name__}: {exc}"}
    period = period_lower(j, d, h, a) if stable and w == 0 and ev.reason.name == "BOUNDED" else math.nan
    return row | {"reason": ev.reason.name, "tau_event": math.nan if ev.tau is None else ev.tau,
                  "theta_event": math.nan if ev.theta is None else ev.theta,
                  "omega_event": math.nan if ev.omega is None else ev.omega, "period": period,
                  "status": "ok"}


def theory_chunk(tasks: list[Row]) -> list[Row]:
    """One row per case: portrait, stability, lift-off event (reason, τ, θ, θ'), periods, status."""
    return [_case(t) for t in tasks]


#: SI scale of the simulated biped: body mass (kg) and hip-to-centre distance ρ (m); J_C, d, H
#: follow from (j, δ, h) by (1.1): J_C = (j − 1)Mρ², d = δρ, H = hρ
SIM_M, SIM_RHO = 10.0, 0.5
#: foot friction of the simulated cases: high, so that the foot lifts off before it slips (as
#: R_z → 0, |R_y/R_z| → ∞: any finite μ slips first, measured)
SIM_MU = 200.0
#: simulated time after the predicted lift-off, and the horizon of cases that do not lift off (s)
SIM_MARGIN, SIM_HORIZON = 0.01, 0.1


def sim_params(j: float, delta: float, h: float) -> standing.BipedParams:
    """The SI biped of (j, δ, h) at the scale SIM_M, SIM_RHO, with μ = SIM_MU."""
    return standing.BipedParams(SIM_M, SIM_RHO, (j - 1) * SIM_M * SIM_RHO**2, delta * SIM_RHO, h * SIM_RHO,
                                mu=SIM_MU)


def sim_chunk(tasks: list[Row]) -> list[Row]:
    """MuJoCo runs (legval.sim.biped.simulate_standing) of the chunk's cases.

    Returns per task: ``row``, the predicted lift-off time t_liftoff_theory = τ·T (s, NaN if none
    within the run), the simulated liftoff time and slip time (s, NaN if none), hip drift (m),
    feedback share, and sim_status.
    """
    from legval.sim.biped import simulate_standing

    out: list[Row] = []
    for t in tasks:
        p = sim_params(t["j"], t["delta"], t["h"])
        T = p.time_scale
        lifts = t["reason"] == "RZ_ZERO"
        duration = t["tau_event"] * T + SIM_MARGIN if lifts else SIM_HORIZON
        base = {"row": t["row"], "t_liftoff_theory": t["tau_event"] * T if lifts else math.nan,
                "sim_duration": duration}
        try:
            r = simulate_standing(p, t["theta0"], t["omega0"] / T, duration)
        except LegvalError as exc:
            out.append(base | {"sim_status": f"{type(exc).__name__}: {exc}"})
            continue
        nan = math.nan
        out.append(base | {"t_liftoff_sim": nan if r.liftoff_time is None else r.liftoff_time,
                           "t_slip_sim": nan if r.slip_time is None else r.slip_time,
                           "hip_drift": r.hip_drift, "feedback_share": r.feedback_share, "sim_status": "ok"})
    return out


def sim_subset(rows: list[Row], n: int) -> list[int]:
    """``n`` rows spread evenly over the valid ones whose predicted lift-off is within 0.5 s
    (or that never lift off), with R_z(0) > 0.05 (a start not already at the edge of lift-off)."""
    ok = []
    for i, r in enumerate(rows):
        if r["status"] != "ok" or r["reason"] not in ("RZ_ZERO", "BOUNDED"):
            continue
        T = sim_params(r["j"], r["delta"], r["h"]).time_scale
        if r["reason"] == "RZ_ZERO" and not r["tau_event"] * T <= 0.5:
            continue
        if standing.vertical_reaction(r["theta0"], r["omega0"], r["j"], r["delta"], r["h"]) > 0.05:
            ok.append(i)
    if n <= 0 or not ok:
        return []
    return [ok[k] for k in np.unique(np.linspace(0, len(ok) - 1, min(n, len(ok))).round().astype(int))]


@validate.self_checked(grid=validate.Instance(StandingGrid), out=validate.Folder(),
                       sim_cases=validate.Count(4, lo=0), chunk_size=validate.Count(12),
                       max_chunks=MAX_CHUNKS, restart=validate.Flag(False),
                       progress=validate.Flag(False))
def run(grid: StandingGrid, out: Path, executor: Any, *, sim_cases: int = 4, chunk_size: int = 12,
        max_chunks: int | None = None, restart: bool = False, progress: bool = False) -> dict[str, Any]:
    """The whole grid through :func:`theory_chunk`, ``sim_cases`` of its rows through
    :func:`sim_chunk`; table, figures and summary JSON when complete."""
    tasks = grid.cases()
    res = run_sweep("atlas-standing", theory_chunk, tasks, out / "theory", executor, chunk_size=chunk_size,
                    max_chunks=max_chunks, restart=restart, progress=progress)
    summary: dict[str, Any] = {"complete": res.complete, "chunks": res.chunks, "computed": res.computed,
                               "reused": res.reused}
    if not res.complete:
        return summary
    rows = res.rows
    sel = sim_subset(rows, sim_cases)
    sim_tasks = [{k: rows[i][k] for k in ("j", "delta", "h", "theta0", "omega0", "reason", "tau_event")}
                 | {"row": i} for i in sel]
    left = None if max_chunks is None else max(0, max_chunks - res.computed)
    sim = run_sweep("atlas-standing-sim", sim_chunk, sim_tasks, out / "sim", executor, chunk_size=1,
                    max_chunks=left, restart=restart, progress=progress)
    summary |= {"sim_chunks": sim.chunks, "sim_computed": sim.computed, "sim_reused": sim.reused}
    if not sim.complete:
        summary["complete"] = False
        return summary
    for r in sim.rows:
        rows[r["row"]] = rows[r["row"]] | {k: v for k, v in r.items() if k != "row"}
    prov = provenance(grid, chunk_size=chunk_size, sim_cases=sim_cases,
                      sim_scale={"M": SIM_M, "rho": SIM_RHO}, sim_mu=SIM_MU)
    files = write_table(rows, out / "atlas_standing", prov) + _figures(grid, rows, out)
    reasons: dict[str, int] = {}
    for r in rows:
        key = r["reason"] or r["status"].split(":")[0]
        reasons[key] = reasons.get(key, 0) + 1
    simulated = [r for r in rows if r.get("sim_status") == "ok"]
    dt_lift = [r["t_liftoff_sim"] - r["t_liftoff_theory"] for r in simulated
               if math.isfinite(r["t_liftoff_theory"]) and math.isfinite(r["t_liftoff_sim"])]
    summary |= {"simulated": len([r for r in rows if "sim_status" in r]), "simulated_ok": len(simulated),
                "liftoff_sim_minus_theory_s": dt_lift,
                "cases": len(rows), "outcomes": reasons,
                "portraits": {p: len({(r["j"], r["delta"], r["h"]) for r in rows if r["portrait"] == p})
                              for p in sorted({r["portrait"] for r in rows})},
                "files": [str(f) for f in files], "provenance": prov}
    write_json(out / "atlas_standing.json", summary)
    return summary


def _figures(grid: StandingGrid, rows: list[Row], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"a": "tab:blue", "b": "tab:red", "v": "tab:orange", "g": "tab:green", "d": "tab:purple"}
    letters = {"a": "а", "b": "б", "v": "в", "g": "г", "d": "д"}
    fig, axes = plt.subplots(1, len(grid.j), figsize=(3.2 * len(grid.j), 3.0), squeeze=False)
    for ax, j in zip(axes[0], grid.j, strict=True):
        seen = set()
        for r in rows:
            if r["j"] == j and (r["delta"], r["h"]) not in seen:
                seen.add((r["delta"], r["h"]))
                ax.scatter(r["delta"], r["h"], c=colors[r["portrait"]], s=40)
                ax.annotate(letters[r["portrait"]], (r["delta"], r["h"]), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
        ax.set_title(f"j = {j:g}", fontsize=9)
        ax.set_xlabel("δ")
        ax.set_ylabel("h")
    fig.suptitle("portrait type (Fig. 2/3) over the grid", fontsize=9)
    paths = [save_figure(fig, out / "atlas_standing_map.png")]
    fig, ax = plt.subplots(figsize=(4.8, 3.6))
    lifted = [r for r in rows if r["reason"] == "RZ_ZERO"]
    ax.scatter([r["amplitude"] for r in lifted], [r["tau_event"] for r in lifted],
               c=[colors[r["portrait"]] for r in lifted], s=14)
    ax.set_xlabel("a = θ_ref − θ0 (rad)")
    ax.set_ylabel("τ of lift-off (R_z = 0)")
    ax.set_title(f"{len(lifted)} of {len(rows)} cases lift off", fontsize=9)
    paths.append(save_figure(fig, out / "atlas_standing_liftoff.png"))
    return paths


#: the most MuJoCo cases ``legval atlas standing`` takes (each a standing run of seconds)
MAX_SIM_CASES = 1000


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval atlas standing``."""
    from legval.experiments.common.options import add_full, add_sized

    add_full(parser, f"the full grid: {len(FULL.cases())} cases (default: {len(QUICK.cases())})")
    add_sized(parser, "--sim", 4, 24, f"cases simulated in MuJoCo, 0 to {MAX_SIM_CASES}", most=MAX_SIM_CASES)
    add_executor_arguments(parser, chunk_size=12)


def run_cli(args: argparse.Namespace) -> int:
    """Entry point of ``legval atlas standing``."""
    grid = FULL if args.full else QUICK
    out = Path(args.out)
    with executor_from_args(args) as ex:
        summary = run(grid, out, ex, sim_cases=args.sim, chunk_size=args.chunk_size,
                      max_chunks=args.max_chunks, restart=args.restart, progress=not args.quiet)
    done = f"atlas standing: {summary.get('cases')} cases, outcomes {summary.get('outcomes')}"
    return print_summary(args, summary, "atlas standing", done)
