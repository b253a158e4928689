"""Walking in place in MuJoCo vs the glued portrait of Beletsky & Golubitskaya (§5).

The simulation is :func:`legval.sim.walking.simulate_walking` (also ``legval.simulate_walking``).
``legval walking`` runs one walk per type 1°–4° of the region of controllability (period vs
amplitude, sim vs quadrature), starts outside the region (lift-off where theory predicts), and
draws the trajectories over the region (Fig. 8) and the (δ, h) map of the types (Fig. 9).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from typing import Any

import numpy as np

from legval.controllers.servo import ServoGains
from legval.experiments.biped.cases import TYPE_SETS, si_params
from legval.experiments.common import batch
from legval.experiments.common.rows import Status, row_dict
from legval.experiments.common.tables import CellFormat, SummaryTable, col, text, with_runner
from legval.experiments.common.targets import Target, Verdict, number, target
from legval.models.contact import ContactSettings
from legval.sim.biped import LOOP_RUNNER
from legval.sim.walking import simulate_walking
from legval.theory import standing, validate, walking


def liftoff_theory(params: standing.BipedParams, omega0: float) -> standing.LiftoffResultSI:
    """Where theory puts the lift-off of a walk started at (θ = 0, dθ/dt = ω0) outside the region
    of controllability: (1.2) on the first support until R_z = 0 (standing.liftoff on the foot +δ
    from (0, −|ω0|), mirrored to the sim's first support for ω0 > 0), in SI."""
    j, delta, h = params.nondimensional()
    w = abs(float(standing.to_nondimensional(params, omega=omega0).omega))
    res = standing.liftoff(j, delta, h, 0.0, -w).to_si(params)
    sign = 1.0 if omega0 < 0 else -1.0
    theta = None if res.theta is None else sign * res.theta
    return dataclasses.replace(res, theta=theta, omega=None if res.omega is None else sign * res.omega)


# --------------------------------------------------------------------------------------------
# legval walking
# --------------------------------------------------------------------------------------------
#: the body of every run: M (kg), ρ (m) — a small ρ keeps the periods (and the runs) short; the
#: comparison is nondimensional, so ρ only sets the time scale and the contact's relative stiffness
BODY = {"quick": (10.0, 0.1), "full": (10.0, 0.1)}
#: walks at these fractions of the boundary's switching speed
FRACTIONS = {"quick": (0.6,), "full": (0.3, 0.6, 0.9)}
#: support changes per walk
STEPS = {"quick": 6, "full": 22}
#: outside-the-region starts: type 3, between the boundary's switching speed and √j (fraction of the gap)
OUTSIDE = {"quick": (0.5,), "full": (0.25, 0.5, 0.75)}
#: lift-off tolerance (as for standing): max(2 ms, 1 % of the predicted time)
LIFTOFF_TOL = (2e-3, 0.01)
#: the walking targets: |period/quadrature − 1|, and switches without a fall per walk (--full; the
#: quick run walks STEPS["quick"])
TARGETS = {"period_rel_err": 5e-3, "switches": 20, "liftoff": "max(2 ms, 1 % of the predicted time)"}
#: friction of the outside-the-region starts (high: with finite μ the foot slips as R_z → 0)
MU_LIFTOFF = 500.0


@dataclasses.dataclass(frozen=True)
class Case:
    kind: str                 # "walk" or "outside"
    type_: str
    fraction: float
    scale: str                # "quick" or "full"
    n_steps: int
    regulate: bool = True


def _case_params(case: Case) -> tuple[standing.BipedParams, float]:
    j, delta, h = TYPE_SETS[case.type_]
    M, rho = BODY[case.scale]
    mu = MU_LIFTOFF if case.kind == "outside" else 10.0
    params = si_params(j, delta, h, M=M, rho=rho, mu=mu)
    b = walking.boundary(j, delta, h)
    if case.kind == "walk":
        w = case.fraction * b.omega_switch
    else:
        w = b.omega_switch + case.fraction * (math.sqrt(j) - b.omega_switch)
    return params, w / params.time_scale


@dataclasses.dataclass(frozen=True, kw_only=True)
class WalkingRow:
    """A row of both tables: the case and its status; alone, a run refused or aborted with an error."""

    kind: str                    # Case.kind: "walk" or "outside"
    runner: str                  # what stepped the run: sim.biped.LOOP_RUNNER
    type: str                    # controllability type "1".."4" (TYPE_SETS)
    j: float
    delta: float
    h: float
    rho_m: float
    mu: float
    omega0_rad_s: float
    omega0_tau: float            # per unit τ
    fraction: float
    regulated: bool
    status: Status               # Status.WALKED, Status.FELL or Status.ERROR
    error: str                   # "" unless status is Status.ERROR


@dataclasses.dataclass(frozen=True, kw_only=True)
class SimulatedWalkRow(WalkingRow):
    """A run that completed (walked or fell)."""

    n_switches: int
    fell: bool
    fall_reason: str | None
    fall_time_s: float | None
    fall_theta_rad: float | None
    feedback_share: float
    hip_drift_m: float
    trace: dict[str, np.ndarray]  # θ and θ' (per unit τ), every 20th sample; not written


@dataclasses.dataclass(frozen=True, kw_only=True)
class WalkRow(SimulatedWalkRow):
    """A walk inside the region of controllability: period and amplitude vs the quadrature."""

    period_sim_s: float
    period_quadrature_s: float
    period_rel_err: float
    amplitude_sim_rad: float
    amplitude_quadrature_rad: float
    amplitude_rel_err: float
    switch_omega_drift: float    # NaN without a switch
    c_drift: float               # NaN without a switch
    max_offset_rad: float
    switch_Rz_sim: float         # units Mg; NaN without a switch
    switch_Rz_theory: float      # units Mg


@dataclasses.dataclass(frozen=True, kw_only=True)
class OutsideRow(SimulatedWalkRow):
    """A start outside the region: the sim's lift-off vs theory's."""

    liftoff_theory_s: float | None
    liftoff_theta_theory_rad: float | None
    liftoff_time_s: float | None
    liftoff_err_s: float          # NaN if either has no lift-off
    liftoff_tolerance_s: float
    liftoff_within_tolerance: bool


def evaluate(case: Case) -> WalkingRow:
    """Run one case; a row of the tables (a :class:`WalkRow` or :class:`OutsideRow`, with the
    trajectory under ``trace``; a bare :class:`WalkingRow` if the run raised)."""
    params, omega0 = _case_params(case)
    j, delta, h = params.nondimensional()
    w0 = omega0 * params.time_scale
    head: dict[str, Any] = {"kind": case.kind, "runner": LOOP_RUNNER, "type": case.type_,
                            "j": j, "delta": delta, "h": h,
                            "rho_m": params.rho, "mu": params.mu, "omega0_rad_s": omega0, "omega0_tau": w0,
                            "fraction": case.fraction, "regulated": case.regulate}
    try:
        r = simulate_walking(params, omega0, case.n_steps, regulate=case.regulate)
    except (ValueError, ArithmeticError) as exc:       # LegvalError is a ValueError
        return WalkingRow(**head, status=Status.ERROR, error=f"{type(exc).__name__}: {exc}")
    sim: dict[str, Any] = {
        **head, "status": Status.FELL if r.fell else Status.WALKED, "n_switches": r.n_switches,
        "fell": r.fell, "fall_reason": r.fall_reason, "fall_time_s": r.fall_time,
        "fall_theta_rad": r.fall_theta, "feedback_share": r.feedback_share, "hip_drift_m": r.hip_drift,
        "error": "", "trace": {"theta": r.theta[::20], "omega": r.omega[::20] * params.time_scale}}
    if case.kind == "walk":
        amp_th = walking.amplitude(j, delta, h, w0)
        rz_th = 1.0 - w0**2 / j
        sw_w = np.abs(r.switch_omega) * params.time_scale
        return WalkRow(
            **sim, period_sim_s=r.period, period_quadrature_s=r.period_theory,
            period_rel_err=r.period / r.period_theory - 1.0, amplitude_sim_rad=r.amplitude,
            amplitude_quadrature_rad=amp_th, amplitude_rel_err=r.amplitude / amp_th - 1.0,
            switch_omega_drift=float(sw_w[-1] / w0 - 1.0) if sw_w.size else float("nan"),
            c_drift=(float(r.switch_c[-1] / ((j + h) * w0) ** 2 - 1.0) if r.switch_c.size
                     else float("nan")),
            max_offset_rad=float(np.max(np.abs(r.switch_offsets))) if r.switch_offsets.size else 0.0,
            switch_Rz_sim=float(np.mean(r.switch_rz)) if r.switch_rz.size else float("nan"),
            switch_Rz_theory=rz_th)
    th = liftoff_theory(params, omega0)
    tol = max(LIFTOFF_TOL[0], LIFTOFF_TOL[1] * (th.t or 0.0))
    err = (r.fall_time - th.t) if (r.fall_time is not None and th.t is not None) else float("nan")
    return OutsideRow(**sim, liftoff_theory_s=th.t, liftoff_theta_theory_rad=th.theta,
                      liftoff_time_s=r.fall_time, liftoff_err_s=err, liftoff_tolerance_s=tol,
                      liftoff_within_tolerance=bool(abs(err) <= tol) if math.isfinite(err) else False)


def cases(full: bool) -> list[Case]:
    scale = "full" if full else "quick"
    out = [Case("walk", t, f, scale, STEPS[scale]) for t in TYPE_SETS for f in FRACTIONS[scale]]
    if full:        # the same walks without amplitude regulation: the drift it corrects
        out += [Case("walk", t, 0.6, scale, STEPS[scale], regulate=False) for t in TYPE_SETS]
    out += [Case("outside", "3", f, scale, 2) for f in OUTSIDE[scale]]
    return out


_FIELDS = {
    "walks": ("type", "j", "delta", "h", "rho_m", "fraction", "regulated", "omega0_rad_s", "omega0_tau",
              "status", "n_switches", "period_sim_s", "period_quadrature_s", "period_rel_err",
              "amplitude_sim_rad", "amplitude_quadrature_rad", "amplitude_rel_err", "switch_omega_drift",
              "switch_Rz_sim", "switch_Rz_theory", "c_drift", "max_offset_rad", "feedback_share",
              "hip_drift_m", "fall_reason", "runner", "error", "verdict"),
    "outside": ("type", "j", "delta", "h", "rho_m", "mu", "fraction", "omega0_rad_s", "omega0_tau", "status",
                "liftoff_theory_s", "liftoff_time_s", "liftoff_err_s", "liftoff_tolerance_s",
                "liftoff_within_tolerance", "liftoff_theta_theory_rad", "fall_theta_rad", "fall_reason",
                "runner", "error", "verdict"),
}


def row_verdict(r: WalkingRow) -> Verdict:
    """A walk against the period target (walked, |T/T_th − 1| ≤ :data:`TARGETS`' period_rel_err); a start
    outside the region against its lift-off tolerance."""
    if r.kind == "walk":
        err = getattr(r, "period_rel_err", math.nan)
        return Verdict.of(r.status is Status.WALKED and abs(err) <= TARGETS["period_rel_err"])
    return Verdict.of(bool(getattr(r, "liftoff_within_tolerance", False)))


def summarize(rows: list[WalkingRow]) -> dict[str, Any]:
    """The walking targets, measured: period within 0.5 % of the quadrature, ≥ 20 switches without a
    fall in every type (--full; the quick run walks fewer), lift-off outside the region in tolerance.
    The targets are judged on the regulated walks; the unregulated ones (--full) show the drift.
    A run that raised (a bare :class:`WalkingRow`) counts with 0 switches, NaN feedback share and
    period error, no lift-off."""
    nan = float("nan")
    walks = [r for r in rows if r.kind == "walk" and r.regulated]
    free = [r for r in rows if r.kind == "walk" and not r.regulated]
    outside = [r for r in rows if r.kind == "outside"]
    errs = [abs(r.period_rel_err) for r in walks if r.status is Status.WALKED and isinstance(r, WalkRow)]
    return {
        "walks": len(walks),
        "walked_without_fall": sum(r.status is Status.WALKED for r in walks),
        "min_switches": min((r.n_switches if isinstance(r, SimulatedWalkRow) else 0 for r in walks),
                            default=0),
        "max_abs_period_rel_err": max(errs) if errs else float("nan"),
        "period_within_0.5pct": bool(errs) and max(errs) <= TARGETS["period_rel_err"]
        and len(errs) == len(walks),
        "max_feedback_share": max((r.feedback_share if isinstance(r, SimulatedWalkRow) else nan
                                   for r in walks), default=float("nan")),
        "max_switching_offset_rad": max((r.max_offset_rad if isinstance(r, WalkRow) else 0.0 for r in walks),
                                        default=0.0),
        "unregulated_walks": len(free),
        "unregulated_max_abs_period_rel_err": max((abs(r.period_rel_err if isinstance(r, WalkRow) else nan)
                                                   for r in free), default=float("nan")),
        "unregulated_max_abs_c_drift": max((abs(r.c_drift if isinstance(r, WalkRow) else nan) for r in free),
                                           default=float("nan")),
        "outside_lifted_off": sum(isinstance(r, SimulatedWalkRow) and bool(r.fell) for r in outside),
        "outside_liftoff_within_tolerance": all(isinstance(r, OutsideRow) and r.liftoff_within_tolerance
                                                for r in outside),
        "outside": len(outside),
        "targets": TARGETS,
    }


def _figures(rows: list[WalkingRow], out: Any) -> list[str]:
    """Fig. 8 (trajectories over each type's region of controllability) and Fig. 9 (the (δ, h) map)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.ticker import MaxNLocator

    from legval.experiments.common.figstyle import readable, save

    files = []
    fig, axes = plt.subplots(1, len(TYPE_SETS), figsize=(3.3 * len(TYPE_SETS), 3.9))
    for ax, (t, (j, delta, h)) in zip(axes, TYPE_SETS.items(), strict=True):
        b = walking.boundary(j, delta, h)
        poly = b.polygon()
        ax.fill(poly[0], poly[1], color="0.9", label="region of controllability")
        ax.plot(poly[0], poly[1], "k-", lw=2)
        th = np.linspace(-1.3 * b.theta_max, 1.3 * b.theta_max, 801)
        k = np.asarray(standing.kappa(-np.abs(th), j, delta, h))
        ax.plot(th, k, "r--", lw=1, label="κ (R_z = 0)")
        ax.plot(th, -k, "r--", lw=1)
        for r in rows:
            if r.type == t and isinstance(r, SimulatedWalkRow):
                style = "-" if r.kind == "walk" else ":"
                ax.plot(r.trace["theta"], r.trace["omega"], style, lw=0.8)
                if r.kind == "outside" and r.fall_theta_rad is not None:
                    ax.plot(r.fall_theta_rad, r.trace["omega"][-1], "rx")
        ax.set_title(f"type {t}°: j = {j:g}, δ = {delta:g}, h = {h:g}")
        ax.set_xlabel("θ (rad)")
        ax.set_ylabel("θ' = dθ/dτ")
        ax.set_ylim(-1.6 * math.sqrt(j), 1.6 * math.sqrt(j))
        ax.xaxis.set_major_locator(MaxNLocator(5))
    key = [Patch(fc="0.9", ec="k", lw=2, label="theory: region of controllability"),
           Line2D([], [], color="r", ls="--", lw=1, label="theory: κ (R_z = 0)"),
           Line2D([], [], color="tab:blue", lw=0.8, label="MuJoCo: walks (one colour per walk)"),
           Line2D([], [], color="tab:blue", ls=":", lw=0.8, label="MuJoCo: start outside the region"),
           Line2D([], [], color="r", marker="x", ls="", label="MuJoCo: the foot lifted off")]
    fig.legend(handles=key, loc="lower center", ncol=3, frameon=False)
    readable(fig)
    fig.tight_layout(rect=(0, 0.75 / fig.get_figheight(), 1, 1))
    for ext in ("png", "svg"):
        save(fig, out / f"fig8_regions.{ext}")
        files.append(f"fig8_regions.{ext}")
    plt.close(fig)

    js = sorted({v[0] for v in TYPE_SETS.values()})
    fig, axes = plt.subplots(1, len(js), figsize=(5 * len(js), 4))
    colors = {"1": "#c6dbef", "2": "#fdd0a2", "3": "#c7e9c0", "4": "#dadaeb"}
    for ax, j in zip(np.atleast_1d(axes), js, strict=True):
        ds = np.linspace(0.05, 3 * j / 2 + 1, 220)
        hs = np.linspace(0.05, 1.5 * j, 200)
        grid = np.array([[int(walking.control_type(j, d, hh)) for d in ds] for hh in hs])
        from matplotlib.colors import ListedColormap

        ax.pcolormesh(ds, hs, grid, cmap=ListedColormap([colors[c] for c in "1234"]), vmin=0.5, vmax=4.5,
                      shading="auto", rasterized=True)  # a grid: raster keeps the SVG small
        ax.axvline(1.0, color="k", lw=1)
        if j > 4:
            ax.axhline((j - 4) / 3, color="k", lw=1)
        hp = hs[(hs < j) & ((j <= 4) | (hs > (j - 4) / 3))]
        ax.plot([walking.delta_p(j, hh) for hh in hp], hp, "k-", lw=1)
        for t, (jj, d, hh) in TYPE_SETS.items():
            if jj == j:
                ax.plot(d, hh, "ko")
                ax.annotate(f"{t}°", (d, hh), textcoords="offset points", xytext=(4, 4))
        ax.set_xlim(ds[0], ds[-1])
        ax.set_ylim(hs[0], hs[-1])
        ax.set_xlabel("δ")
        ax.set_ylabel("h")
        ax.set_title(f"j = {j:g}")
    key = [Patch(fc=colors[c], label=f"type {c}°") for c in "1234"]
    key += [Line2D([], [], color="k", lw=1, label="δ = 1 and δ = δ_p(j, h)"),
            Line2D([], [], color="k", marker="o", ls="", label="simulated parameter sets")]
    fig.legend(handles=key, loc="lower center", ncol=6, frameon=False)
    fig.suptitle("Types of the region of controllability over (δ, h) (theory)")
    readable(fig)
    fig.tight_layout(rect=(0, 0.55 / fig.get_figheight(), 1, 1))
    for ext in ("png", "svg"):
        save(fig, out / f"fig9_types.{ext}")
        files.append(f"fig9_types.{ext}")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7.5, 4.0))
    for t, (j, delta, h) in TYPE_SETS.items():
        b = walking.boundary(j, delta, h)
        fr = np.linspace(0.05, 0.995, 60)
        ax.plot([walking.amplitude(j, delta, h, f * b.omega_switch) for f in fr],
                [walking.period(j, delta, h, f * b.omega_switch) for f in fr], label=f"type {t}°: theory "
                                                                                     f"(quadrature)")
        pts = [r for r in rows if r.kind == "walk" and r.type == t and r.status is Status.WALKED
               and isinstance(r, WalkRow)]
        if pts:
            per = [r.period_sim_s / si_params(j, delta, h, rho=r.rho_m).time_scale for r in pts]
            ax.plot([r.amplitude_sim_rad for r in pts], per, "ko", ms=4,
                    label="MuJoCo" if "MuJoCo" not in ax.get_legend_handles_labels()[1] else None)
    ax.set_xlabel("amplitude |θ_a| (rad)")
    ax.set_ylabel("period (τ units)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    readable(fig)
    fig.tight_layout()
    for ext in ("png", "svg"):
        save(fig, out / f"period_amplitude.{ext}")
        files.append(f"period_amplitude.{ext}")
    plt.close(fig)
    return files


def headline(summary: dict[str, Any]) -> list[Target]:
    """The key figures of the run, judged against :data:`TARGETS`; keys into walking.json."""
    t = summary.get("targets", TARGETS)
    tp = number(t.get("period_rel_err"))
    out = [target("walks without a fall", "summary.walked_without_fall", "all",
                  summary["walked_without_fall"] == summary["walks"], count=int(summary["walks"])),
           target("period vs quadrature, worst |T/T_th − 1|", "summary.max_abs_period_rel_err",
                  f"≤ {100 * tp:g} %", bool(summary["period_within_0.5pct"]), scale=100.0, unit="%")]
    if summary.get("outside"):
        out.append(target("starts outside the region: lifted off", "summary.outside_lifted_off",
                          f"all, in {t.get('liftoff', 'tolerance')}",
                          bool(summary["outside_liftoff_within_tolerance"]), count=int(summary["outside"])))
    return out


def captions(summary: dict[str, Any]) -> dict[str, str]:
    """The captions of the figures and the video (the report page shows them)."""
    from legval.experiments.common.tables import num

    s = summary
    return {
        "fig8_regions.png": (
            "Fig. 8 of Beletsky & Golubitskaya with the simulation: the region of controllability "
            "of each type 1°–4° (grey, theory), the curve κ where R_z = 0 (red dashed, theory) and the "
            "simulated orbits (solid: walks, dotted: a start outside the region; × where the foot "
            f"lifted off). {s.get('walked_without_fall', '—')} of {s.get('walks', '—')} walks "
            "without a fall."),
        "fig9_types.png": (
            "Fig. 9, from theory: the types 1°–4° of the region of controllability over (δ, h) for "
            "each j (colour key in the legend), with δ = 1 and δ = δ_p(j, h); dots the simulated "
            "parameter sets."),
        "period_amplitude.png": (
            "Period against amplitude of walking in place: lines the quadrature of the glued portrait "
            "(theory), black dots MuJoCo. Worst |T/T_th − 1| = "
            f"{num(s.get('max_abs_period_rel_err'), 3)}."),
        "video.mp4": (
            "Walking in place, type 1°: the support leg (highlighted) switches at θ = 0; watch the measured "
            "half period beside the quadrature's step time and the ground-force arrows."),
    }


def summary_tables() -> list[SummaryTable]:
    """The summary tables of the report page: walks.csv and outside.csv, one line a row, each
    ending in the runner column."""
    case = (text("type", "type", CellFormat.DEGREES), col("j", "j"), col("δ", "delta"), col("h", "h"))
    walks = (*case, text("status", "status"), col("switches", "n_switches"),
             col("period sim (s)", "period_sim_s"), col("period theory (s)", "period_quadrature_s"),
             col("ΔT/T", "period_rel_err", digits=3), col("amplitude sim (rad)", "amplitude_sim_rad"))
    outside = (*case, col("μ", "mu"), text("status", "status"),
               col("lift-off theory (ms)", "liftoff_theory_s", 1e3),
               col("lift-off sim (ms)", "liftoff_time_s", 1e3),
               col("error (ms)", "liftoff_err_s", 1e3, 3),
               text("in tolerance", "liftoff_within_tolerance", CellFormat.YES_NO))
    return [with_runner(t) for t in (
        SummaryTable("walks.csv", "Walking in place: support switched at θ = 0; the sim's period and "
                     "amplitude against the quadrature of the glued portrait", walks),
        SummaryTable("outside.csv", "Starts outside the region of controllability: the foot must lift off "
                     "where R_z = 0", outside))]

def _write(out: Any, rows: list[WalkingRow], full: bool) -> dict[str, Any]:
    """walks.csv, outside.csv, walking.json and the figures of the rows; the JSON payload."""
    from legval.experiments.common.provenance import provenance, write_results

    prov = provenance({"type_sets": TYPE_SETS, "body": BODY["full" if full else "quick"]},
                      contact=ContactSettings(), gains=ServoGains(), full=full, lead_s=0.1,
                      retract_m=0.03, fractions=FRACTIONS, outside=OUTSIDE, mu_liftoff=MU_LIFTOFF,
                      liftoff_tolerance=LIFTOFF_TOL)
    dicts = [row_dict(r) | {"verdict": row_verdict(r).value} for r in rows]
    tables = {kind: ([d for d in dicts if d["kind"] == ("walk" if kind == "walks" else "outside")], fields)
              for kind, fields in _FIELDS.items()}
    summary = summarize(rows)
    return write_results(out, "walking", tables, lambda: _figures(rows, out), summary, dicts, prov,
                         headline(summary), captions(summary), summary_tables())


def _video(**options: Any) -> Any:
    """``--video``: walking in place, the support leg highlighted
    (:func:`legval.experiments.biped.video.walking_video`)."""
    from legval.experiments.biped.video import walking_video

    return walking_video(**options)


#: ``legval walking`` on the one batch path (legval.experiments.common.batch)
SPEC = batch.BatchSpec(
    "walking", "3 amplitudes per type, 22 switches each, plus unregulated walks at 0.6, 3 outside starts "
    "(default: one amplitude per type, 6 switches, 1 outside start)", cases, Case, evaluate, _write,
    _video)


@validate.self_checked(**batch.RUN_CHECKS)
def run_experiment(out: Any, full: bool = False, workers: int = 2, quiet: bool = False,
                   cases: list[Case] | None = None) -> dict[str, Any]:
    """Run ``legval walking`` into ``out`` (its cases, or ``cases``); return (and write) the JSON payload."""
    return batch.run(SPEC, out, full, workers, quiet, cases)


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval walking``."""
    batch.configure(SPEC, parser)


def run_cli(args: argparse.Namespace) -> int:
    """``legval walking``: walks.csv, outside.csv, walking.json, Fig. 8/9 and period-amplitude figures
    (and ``--video``: walking in place, the support leg highlighted)."""
    return batch.run_cli(SPEC, args)
