"""``legval atlas static``: the "atlas" of F*(x) diagrams of Bolotnik & Kumakshev (1997), §4.

The paper (end of §4.1): varying M2⁰, δ, m1, m2, γ, h (and l2, μ) gives an atlas of diagrams like
Fig. 2, from which l2, M2⁰, γ, the step s and the stance position are chosen. This command sweeps
the Cartesian grid of those parameters (l1 and M1⁰ fixed at (4.1) unless given), evaluates the
closed-form optimum (2.10)–(2.21) (:func:`legval.theory.static_force.max_friction`, vectorized over x) at
``--points`` foot positions over the reach interval (4.4) of every leg, and simulates a chosen
subset of the (leg, x) cases in MuJoCo under the optimal torques, batched through
``mujoco.rollout`` (:func:`legval.sim.batch.simulate_static_batch`). Both run as resumable sweeps
(:mod:`legval.experiments.common.sweep`) on a local process pool or a Dask cluster (``--dask``).

Outputs in ``--out``: ``atlas_static.csv`` (one row per leg and foot position; the simulated
cases carry F_sim, N_sim, sticks), ``.parquet`` when pyarrow is installed, ``atlas_static.json``
(grid, summary, provenance), ``atlas_static_curves.png`` and ``atlas_static_sim.png``, plus the
``theory/`` and ``sim/`` chunk folders that make a rerun resume.
"""

from __future__ import annotations

import argparse
import itertools
import math
from dataclasses import dataclass, fields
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
from legval.experiments.leg.cases import L1, M1MAX
from legval.theory import validate
from legval.theory.errors import InvalidParameterError, LegvalError
from legval.theory.static_atlas import reach_grid
from legval.theory.static_force import LegParams, friction_bound, friction_bound_heavy, max_friction


@dataclass(frozen=True)
class StaticGrid:
    """The parameter grid of the atlas (SI units; every field a tuple of values).

    Attributes:
        M2max: knee torque limits M2⁰ (N·m). delta: plane inclinations δ (rad).
        m1, m2: link masses (kg; uniform rods). mu: friction coefficients. gamma: knee bends ±1.
        h: hip heights (m). l2: shank lengths (m). l1, M1max: the fixed (4.1) data.
    """

    M2max: tuple[float, ...]
    delta: tuple[float, ...]
    m1: tuple[float, ...]
    m2: tuple[float, ...]
    mu: tuple[float, ...]
    gamma: tuple[int, ...]
    h: tuple[float, ...]
    l2: tuple[float, ...]
    l1: float = L1
    M1max: float = M1MAX

    def legs(self) -> list[Row]:
        """Every combination as a task dict, in a fixed (lexicographic) order."""
        names = [f.name for f in fields(self) if f.name not in ("l1", "M1max")]
        return [dict(zip(names, combo, strict=True)) | {"l1": self.l1, "M1max": self.M1max}
                for combo in itertools.product(*(getattr(self, n) for n in names))]


#: quick default: 2⁸ = 256 legs around Fig. 2 (≈ seconds)
QUICK = StaticGrid(M2max=(8.6, 30.0), delta=(0.0, 0.1), m1=(0.0, 0.3), m2=(0.0, 0.3), mu=(0.2, 0.5),
                   gamma=(1, -1), h=(0.20, 0.24), l2=(0.15, 0.19))
#: --full: the ranges of Figs. 2-6 and heavy legs on inclined planes (5832 legs)
FULL = StaticGrid(M2max=(8.6, 10.0, 30.0), delta=(-0.1, 0.0, 0.1), m1=(0.0, 0.3, 1.0),
                  m2=(0.0, 0.3, 1.0), mu=(0.2, 0.5, 1.0), gamma=(1, -1), h=(0.20, 0.24, 0.28),
                  l2=(0.15, 0.17, 0.19, 0.21))


def leg_params(task: Row) -> LegParams:
    """The :class:`LegParams` of a task dict (uniform rods, g = 9.81 m/s²)."""
    return LegParams.uniform_rods(l1=task["l1"], l2=task["l2"], m1=task["m1"], m2=task["m2"],
                                  delta=task["delta"], mu=task["mu"], h=task["h"], M1max=task["M1max"],
                                  M2max=task["M2max"])


def theory_chunk(tasks: list[Row]) -> list[Row]:
    """Rows of F*(x) for each leg of the chunk: one per foot position (``task["points"]`` of them).

    Columns: the leg's parameters, ``leg`` (its index), x (m), F_star, N_star (N), M1, M2 (N·m),
    regime, bound — (3.12) for a massless leg, its heavy generalization otherwise (N) — and
    status (``ok`` or the error that made the leg invalid).
    """
    rows: list[Row] = []
    for task in tasks:
        base = dict(task)
        try:
            p = leg_params(task)
            x = reach_grid(p, task["points"])
            opt = max_friction(p, x, task["gamma"], errors="report")
            valid = opt.valid
            bound = np.full(x.shape, math.nan)
            if valid.any():
                bound[valid] = (friction_bound(p, x[valid]) if p.massless
                                else friction_bound_heavy(p, x[valid], task["gamma"]))
        except LegvalError as exc:
            rows.append(base | {"status": f"invalid: {exc}"})
            continue
        for i in range(x.size):
            rows.append(base | {"point": i, "x": float(x[i]), "F_star": float(opt.F[i]),
                                "N_star": float(opt.N[i]), "M1": float(opt.M1[i]), "M2": float(opt.M2[i]),
                                "regime": opt.regime[i].name, "bound": float(bound[i]), "status": "ok"})
    return rows


def sim_chunk(tasks: list[Row]) -> list[Row]:
    """MuJoCo runs of the chunk's (leg, x) cases under their optimal torques, batched in one rollout
    (:func:`legval.sim.batch.simulate_static_batch`; the same F, N, verdicts as ``simulate_static``): M1*,
    M2* at a box vertex, moved 1e-10 inside the friction cone on a friction edge
    (:func:`legval.sim.static.held_optimum`: at F = μN exactly round-off decides).

    Returns one row per task: ``row`` (index into the theory table), F_sim, N_sim (N), sticks,
    in_contact, rel_err_F = F_sim/F* − 1, and sim_status.
    """
    from legval.sim.batch import StaticCase, simulate_static_batch
    from legval.sim.static import held_optimum, quiet_mujoco_warnings

    cases = []
    for t in tasks:
        held = held_optimum(leg_params(t), t["x"], t["gamma"])
        cases.append(StaticCase(leg_params(t), t["x"], t["gamma"], float(held.M1), float(held.M2)))
    with quiet_mujoco_warnings():
        runs = simulate_static_batch(cases, nthread=1, errors="report")
    out: list[Row] = []
    for t, r in zip(tasks, runs, strict=True):
        if isinstance(r, LegvalError):
            out.append({"row": t["row"], "F_sim": math.nan, "N_sim": math.nan, "sticks": False,
                        "rel_err_F": math.nan, "sim_status": f"{type(r).__name__}: {r}"})
            continue
        out.append({"row": t["row"], "F_sim": r.F, "N_sim": r.N, "sticks": r.sticks,
                    "in_contact": r.in_contact, "rel_err_F": r.F / t["F_star"] - 1, "sim_status": "ok"})
    return out


def sim_subset(rows: list[Row], n: int) -> list[int]:
    """Indices of ``n`` valid theory rows spread evenly over the table (deterministic).

    The two ends of each leg's reach grid are left out: there the knee is straight to within
    :data:`legval.theory.static_atlas.END_GAP` and (1.20) is nearly singular (sin q2 → 0), so N* and the
    torques are ill-conditioned (measured: the simulated foot lost contact at x = 0.9999 x*).
    """
    ends = {0, rows[0]["points"] - 1} if rows and "points" in rows[0] else set()
    ok = [i for i, r in enumerate(rows) if r.get("status") == "ok" and math.isfinite(r["F_star"])
          and r.get("point") not in ends]
    if n <= 0 or not ok:
        return []
    pick = np.unique(np.linspace(0, len(ok) - 1, min(n, len(ok))).round().astype(int))
    return [ok[i] for i in pick]


#: the most foot positions per leg and MuJoCo cases ``legval atlas static`` takes (the full grid
#: at 10 001 points per leg is 58 million optima)
MAX_POINTS_PER_LEG = 10_001


@validate.self_checked(grid=validate.Instance(StaticGrid), out=validate.Folder(),
                       points=validate.Count(41, lo=3, hi=MAX_POINTS_PER_LEG),
                       sim_cases=validate.Count(6, lo=0),
                       chunk_size=validate.Count(16), max_chunks=MAX_CHUNKS,
                       restart=validate.Flag(False), progress=validate.Flag(False))
def run(grid: StaticGrid, out: Path, executor: Any, *, points: int = 41, sim_cases: int = 6,
        chunk_size: int = 16, max_chunks: int | None = None, restart: bool = False,
        progress: bool = False) -> dict[str, Any]:
    """Theory on the whole grid, simulation on ``sim_cases`` rows; write the table and figures.

    Returns a summary dict (also written as ``atlas_static.json``); ``complete`` is False when
    ``max_chunks`` stopped a sweep early (nothing else is written then).
    """
    if not (isinstance(points, int) and points >= 3):
        raise InvalidParameterError(f"--points must be an integer >= 3; got {points!r}")
    tasks = [leg | {"points": points} for leg in grid.legs()]
    th = run_sweep("atlas-static-theory", theory_chunk, tasks, out / "theory", executor,
                   chunk_size=chunk_size, max_chunks=max_chunks, restart=restart, progress=progress)
    summary: dict[str, Any] = {"complete": False, "theory_chunks": th.chunks,
                               "theory_computed": th.computed, "theory_reused": th.reused}
    if not th.complete:
        return summary
    rows = th.rows
    sel = sim_subset(rows, sim_cases)
    sim_tasks = [{k: rows[i][k] for k in ("l1", "l2", "m1", "m2", "delta", "mu", "h", "M1max", "M2max",
                                          "gamma", "x", "M1", "M2", "F_star")} | {"row": i} for i in sel]
    left = None if max_chunks is None else max(0, max_chunks - th.computed)
    sim = run_sweep("atlas-static-sim", sim_chunk, sim_tasks, out / "sim", executor, chunk_size=4,
                    max_chunks=left, restart=restart, progress=progress)
    summary |= {"sim_chunks": sim.chunks, "sim_computed": sim.computed, "sim_reused": sim.reused}
    if not sim.complete:
        return summary
    for s in sim.rows:
        rows[s["row"]] = rows[s["row"]] | {k: v for k, v in s.items() if k != "row"}
    prov = provenance(grid, points=points, sim_cases=sim_cases, chunk_size=chunk_size)
    files = write_table(rows, out / "atlas_static", prov)
    files += _figures(grid, rows, out)
    valid = [r for r in rows if r.get("status") == "ok" and math.isfinite(r["F_star"])]
    simulated = [r for r in rows if "sim_status" in r]
    summary |= {"complete": True, "legs": len(tasks), "rows": len(rows), "valid_rows": len(valid),
                "simulated": len(simulated),
                "sim_sticks": sum(bool(r["sticks"]) for r in simulated),
                "sim_max_abs_rel_err_F": max((abs(r["rel_err_F"]) for r in simulated
                                              if math.isfinite(r["rel_err_F"])), default=math.nan),
                "F_star_max": max((r["F_star"] for r in valid), default=math.nan),
                "files": [str(f) for f in files], "provenance": prov}
    write_json(out / "atlas_static.json", summary)
    return summary


def _figures(grid: StaticGrid, rows: list[Row], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths: list[Path] = []
    # F*(x) panels by (h, mu) at the first value of the other parameters, one curve per l2
    first = {k: getattr(grid, k)[0] for k in ("M2max", "delta", "m1", "m2", "gamma")}
    fig, axes = plt.subplots(len(grid.h), len(grid.mu), figsize=(3.2 * len(grid.mu), 2.6 * len(grid.h)),
                             squeeze=False, sharex=True)
    for (i, h), (j, mu) in itertools.product(enumerate(grid.h), enumerate(grid.mu)):
        ax = axes[i][j]
        for l2 in grid.l2:
            sel = [r for r in rows if r.get("status") == "ok" and r["h"] == h and r["mu"] == mu
                   and r["l2"] == l2 and all(r[k] == v for k, v in first.items())]
            ax.plot([r["x"] for r in sel], [r["F_star"] for r in sel], label=f"l2={l2:g}")
        ax.set_title(f"h={h:g} m, μ={mu:g}", fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("F* (N)")
    axes[0][0].legend(fontsize=7)
    fig.suptitle("F*(x) atlas: " + ", ".join(f"{k}={v:g}" for k, v in first.items()), fontsize=9)
    paths.append(save_figure(fig, out / "atlas_static_curves.png"))
    simulated = [r for r in rows if r.get("sim_status") == "ok"]
    fig, ax = plt.subplots(figsize=(4.5, 4))
    if simulated:
        F = np.array([r["F_star"] for r in simulated])
        ax.plot(F, [r["F_sim"] for r in simulated], "o")
        ax.plot([0, F.max()], [0, F.max()], "k--", lw=0.8, label="F_sim = F*")
        ax.legend()
    ax.set_xlabel("F* theory (N)")
    ax.set_ylabel("F simulated (N)")
    ax.set_title(f"MuJoCo under M1*, M2*: {len(simulated)} cases", fontsize=9)
    paths.append(save_figure(fig, out / "atlas_static_sim.png"))
    return paths


MAX_SIM_CASES = 1000


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval atlas static``."""
    from legval.experiments.common.options import add_full, add_sized

    add_full(parser, f"the full grid: {len(FULL.legs())} legs (default: {len(QUICK.legs())})")
    add_sized(parser, "--points", 41, 201, f"foot positions per leg, 3 to {MAX_POINTS_PER_LEG}", least=3,
              most=MAX_POINTS_PER_LEG)
    add_sized(parser, "--sim", 6, 40, f"cases simulated in MuJoCo, 0 to {MAX_SIM_CASES}", most=MAX_SIM_CASES)
    add_executor_arguments(parser, chunk_size=16)


def run_cli(args: argparse.Namespace) -> int:
    """Entry point of ``legval atlas static``."""
    grid = FULL if args.full else QUICK
    out = Path(args.out)
    with executor_from_args(args) as ex:
        summary = run(grid, out, ex, points=args.points, sim_cases=args.sim, chunk_size=args.chunk_size,
                      max_chunks=args.max_chunks, restart=args.restart, progress=not args.quiet)
    if not summary["complete"]:
        return print_summary(args, summary, "atlas static", "")
    return print_summary(args, summary, "atlas static",
                         f"atlas static: {summary['legs']} legs, {summary['rows']} rows "
                         f"({summary['valid_rows']} valid); {summary['sim_sticks']}/{summary['simulated']} "
                         f"simulated feet stick, max |F_sim/F* - 1| = {summary['sim_max_abs_rel_err_F']:.3g}")
