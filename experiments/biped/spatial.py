"""The spatial walk of Beletsky & Golubitskaya's point-mass biped in MuJoCo (§5, last paragraph).

The closing claim of the paper: with j = 1 (J_C = 0, the body a point mass on the massless rod
OC) walking in place is the basic regime of a walk along NX; the lateral oscillations do not
depend on the longitudinal motion and obey (1.2) with j = 1. ``legval spatial`` runs
:func:`legval.sim.spatial_walking.simulate_spatial_walking` for two j = 1 bodies (types 1° and 4°:
at j = 1 only these exist, :func:`legval.theory.spatial_walking.control_type`) at forward speeds
from 0 up to the legs' length limit, and one body with J_C > 0 (j = 1.1) beside them, and measures

* the lateral period against the planar glued period ``theory.walking.period(1, δ, h, ω0)`` and the
  spread of the periods over the speeds;
* the mean forward speed against the asked one, and the hip's speed swing within a step against
  the theory's (entry − mid-stance speed, :func:`legval.theory.spatial_walking.gait`);
* the smallest normal force R_Z of the support foot (units Mg) against the theory's;
* the friction the walk uses, max |R_XY|/R_Z, against the geometric law
  :func:`legval.theory.spatial_walking.friction_needed`.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from typing import Any

import numpy as np

from legval.experiments.biped.cases import SPATIAL_BODIES, SPATIAL_M, SPATIAL_RHO, spatial_body
from legval.experiments.common import batch
from legval.experiments.common.rows import Status, row_dict
from legval.experiments.common.targets import Target, number, target
from legval.sim import atomic
from legval.theory import spatial_walking, standing, validate, walking

#: asked forward speeds (m/s) per size; the type-1° legs reach 2.65 m/s (:func:`speed_limit`)
SPEEDS = {"quick": {"1": (0.0, 1.0), "4": (1.0,), "j=1.1": (0.5,)},
          "full": {"1": (0.0, 0.5, 1.0, 1.5, 2.0, 2.5), "4": (0.0, 0.5, 1.0, 1.5, 2.0, 2.5),
                   "j=1.1": (0.0, 0.5, 1.0)}}
#: support switches per walk (the j = 1.1 walks: fewer, they turn about the vertical)
STEPS = {"quick": {"1": 4, "4": 4, "j=1.1": 4}, "full": {"1": 22, "4": 22, "j=1.1": 10}}
#: the targets: lateral period vs theory, spread over speeds, mean speed vs asked, switches
TARGETS = {"period_rel": 5e-3, "spread_rel": 2e-3, "speed_rel": 1e-2, "min_switches": 20}
#: the targets hold at every speed up to at least this one (m/s)
TARGET_SPEED = 1.0
#: every n-th sample kept for the θ(t) figure
TRACE_EVERY = 20


def speed_limit(label: str) -> float:
    """The fastest mean speed (m/s) the legs reach: the support leg at its longest (the model's
    slide limit less the 1 cm margin simulate_spatial_walking keeps) at the switches, 4 a_max/T."""
    from legval.models.biped_3d import leg_length_limits
    from legval.sim.spatial_walking import REACH_MARGIN

    params, omega0 = spatial_body(label)
    law = params.replace(J_C=0.0)
    longest = leg_length_limits(params)[1] - REACH_MARGIN
    a_max = math.sqrt(longest**2 - params.d**2 - params.H**2)
    return 4.0 * a_max / spatial_walking.gait(law, omega0, 0.0).period


@dataclasses.dataclass(frozen=True)
class Case:
    body: str
    speed: float           # m/s asked
    n_steps: int


@dataclasses.dataclass(frozen=True, kw_only=True)
class SpatialRow:
    """One walk: the case, the theory's gait, and (unless ``status`` is ERROR) what MuJoCo did."""

    body: str                       # SPATIAL_BODIES key
    control_type: str               # "1" or "4" (of the j = 1 laws)
    j: float
    delta: float
    h: float
    rho_m: float
    d_m: float
    H_m: float
    mu: float
    omega0_tau: float               # θ'(0) per unit τ (τ of j = 1)
    speed_asked_m_s: float
    speed_limit_m_s: float          # the legs' limit for this body
    status: Status                  # WALKED, FELL or ERROR
    error: str
    foot_offset_m: float            # a = speed·T/4
    leg_length_max_m: float         # the support leg at the switches
    period_theory_s: float          # theory.walking.period(1, δ, h, ω0)
    period_planar_j_s: float        # theory.walking.period(j, δ, h, ω0) (= the above at j = 1)
    speed_swing_theory_m_s: float   # entry − mid-stance speed of the hip
    Rz_min_theory: float            # units Mg
    friction_theory: float          # max |R_XY|/R_Z over the stance
    friction_in_place_theory: float
    n_switches: int = 0
    fell: bool = False
    fall_reason: str = ""
    period_sim_s: float = math.nan
    period_rel_err: float = math.nan          # vs period_theory_s
    speed_sim_m_s: float = math.nan
    speed_rel_err: float = math.nan           # NaN in place
    speed_swing_sim_m_s: float = math.nan     # max − min of dX_O/dt over the whole cycles
    Rz_min_sim: float = math.nan              # units Mg, single support
    friction_sim: float = math.nan
    max_yaw_rad: float = math.nan
    hip_drift_m: float = math.nan
    feedback_share: float = math.nan
    trace: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)


def _theory(params: standing.BipedParams, omega0: float, speed: float) -> dict[str, Any]:
    j, delta, h = params.nondimensional()
    law = params.replace(J_C=0.0)
    g = spatial_walking.gait(law, omega0, speed)
    st = g.stance
    rz = np.asarray(st.k) * (h + np.cos(st.theta))
    w = omega0 * law.time_scale
    return {"foot_offset_m": g.foot_offset, "leg_length_max_m": g.leg_length_max,
            "period_theory_s": g.period,
            "period_planar_j_s": walking.period(j, delta, h, omega0 * params.time_scale,
                                                unilateral=False) * params.time_scale,
            "speed_swing_theory_m_s": g.entry_speed - g.mid_speed, "Rz_min_theory": float(np.min(rz)),
            "friction_theory": g.friction_at_speed, "friction_in_place_theory": g.friction_in_place,
            "omega0_tau": w}


def evaluate(case: Case) -> SpatialRow:
    """Run one walk; a :class:`SpatialRow` (status ERROR with the message if it raised)."""
    from legval.sim.spatial_walking import simulate_spatial_walking

    params, omega0 = spatial_body(case.body)
    j, delta, h = params.nondimensional()
    head: dict[str, Any] = {
        "body": case.body, "control_type": str(int(spatial_walking.control_type(delta, h))), "j": j,
        "delta": delta, "h": h, "rho_m": params.rho, "d_m": params.d, "H_m": params.H, "mu": params.mu,
        "speed_asked_m_s": case.speed, "speed_limit_m_s": speed_limit(case.body),
        **_theory(params, omega0, case.speed)}
    inertia = j > 1.0 + spatial_walking.J_TOLERANCE
    try:
        r = simulate_spatial_walking(params, omega0, case.speed, case.n_steps, allow_inertia=inertia,
                                     regulate=not inertia)
    except (ValueError, ArithmeticError) as exc:          # LegvalError is a ValueError
        return SpatialRow(**head, status=Status.ERROR, error=f"{type(exc).__name__}: {exc}")
    mg = params.M * params.g
    sw = r.switch_times
    swing = math.nan
    if sw.size >= 3:
        n_cyc = (sw.size - 1) // 2
        sel = (r.t >= sw[0]) & (r.t <= sw[2 * n_cyc])
        vx = np.gradient(r.hip[:, 0], r.t)[sel]
        swing = float(np.max(vx) - np.min(vx))
    every = slice(None, None, TRACE_EVERY)
    return SpatialRow(
        **head, status=Status.FELL if r.fell else Status.WALKED, error="", n_switches=r.n_switches,
        fell=r.fell, fall_reason=r.fall_reason, period_sim_s=r.period,
        period_rel_err=r.period / head["period_theory_s"] - 1.0, speed_sim_m_s=r.forward_speed,
        speed_rel_err=r.forward_speed / case.speed - 1.0 if case.speed > 0 else math.nan,
        speed_swing_sim_m_s=swing, Rz_min_sim=r.min_normal / mg, friction_sim=r.friction_used,
        max_yaw_rad=float(np.max(np.abs(r.yaw))), hip_drift_m=r.hip_drift, feedback_share=r.feedback_share,
        trace={"t": r.t[every], "theta": r.theta[every], "x": r.hip[every, 0]})


def cases(full: bool) -> list[Case]:
    size = "full" if full else "quick"
    return [Case(b, v, STEPS[size][b]) for b in SPATIAL_BODIES for v in SPEEDS[size][b]]


_FIELDS = ("body", "control_type", "j", "delta", "h", "d_m", "H_m", "mu", "omega0_tau", "speed_asked_m_s",
           "speed_limit_m_s", "status", "n_switches", "period_sim_s", "period_theory_s", "period_rel_err",
           "period_planar_j_s", "speed_sim_m_s", "speed_rel_err", "speed_swing_sim_m_s",
           "speed_swing_theory_m_s", "Rz_min_sim", "Rz_min_theory", "friction_sim", "friction_theory",
           "friction_in_place_theory", "foot_offset_m", "leg_length_max_m", "max_yaw_rad", "hip_drift_m",
           "feedback_share", "fall_reason", "error")


def summarize(rows: list[SpatialRow], full: bool) -> dict[str, Any]:
    """The targets, measured on the j = 1 walks (the j = 1.1 walks reported beside them)."""
    nan = math.nan
    ones = [r for r in rows if r.j == 1.0]
    ok = [r for r in ones if r.status is Status.WALKED]
    per_body: dict[str, Any] = {}
    for b in sorted({r.body for r in ones}):
        sel = [r for r in ok if r.body == b]
        periods = [r.period_sim_s for r in sel]
        per_body[b] = {
            "speeds_walked_m_s": [r.speed_asked_m_s for r in sel],
            "speed_limit_m_s": next((r.speed_limit_m_s for r in ones if r.body == b), nan),
            "period_spread_rel": (max(periods) - min(periods)) / min(periods) if len(periods) > 1 else nan,
            "friction_in_place": next((r.friction_sim for r in sel if r.speed_asked_m_s == 0), nan),
            "friction_at_fastest": sel[-1].friction_sim if sel else nan,
            "fastest_walked_m_s": max((r.speed_asked_m_s for r in sel), default=nan),
            "fastest_within_targets_m_s": max(
                (v for v in (r.speed_asked_m_s for r in sel)
                 if _targets_met([r for r in ones if r.body == b and r.speed_asked_m_s <= v], full)),
                default=nan),
        }
    moving = [r for r in ok if r.speed_asked_m_s > 0]
    errs = [abs(r.period_rel_err) for r in ok]
    spreads = [v["period_spread_rel"] for v in per_body.values() if math.isfinite(v["period_spread_rel"])]
    inertia = [r for r in rows if r.j != 1.0]
    out = {
        "walks": len(ones), "walked_without_fall": len(ok),
        "min_switches": min((r.n_switches for r in ones), default=0),
        "max_abs_period_rel_err": max(errs, default=nan),
        "max_period_spread_rel": max(spreads, default=nan),
        "max_abs_speed_rel_err": max((abs(r.speed_rel_err) for r in moving), default=nan),
        "min_Rz_sim": min((r.Rz_min_sim for r in ok), default=nan),
        "max_friction_excess_rel": max((r.friction_sim / r.friction_theory - 1.0 for r in ok), default=nan),
        "bodies": per_body,
        "targets": TARGETS,
        "inertia_walks": [{"speed_m_s": r.speed_asked_m_s, "status": r.status, "n_switches": r.n_switches,
                           "period_rel_err_vs_j1": r.period_rel_err,
                           "period_rel_err_vs_planar_j": (r.period_sim_s / r.period_planar_j_s - 1.0),
                           "speed_rel_err": r.speed_rel_err, "max_yaw_rad": r.max_yaw_rad,
                           "fall_reason": r.fall_reason, "error": r.error} for r in inertia],
    }
    out["targets_met"] = _targets_met(ones, full)
    out["targets_met_to_1_m_s"] = _targets_met([r for r in ones if r.speed_asked_m_s <= TARGET_SPEED], full)
    return out


def _targets_met(walks: list[SpatialRow], full: bool) -> bool:
    """Every walk of ``walks`` walked (≥ 20 switches with --full) with R_Z > 0 throughout single
    support, its period within 0.5 % of theory.walking.period(1, δ, h, ω0), its mean speed within 1 %
    of the asked, and the periods of each body within 0.2 % of each other."""
    ok = [r for r in walks if r.status is Status.WALKED]
    if not walks or len(ok) < len(walks):
        return False
    for b in {r.body for r in ok}:
        periods = [r.period_sim_s for r in ok if r.body == b]
        if (max(periods) - min(periods)) / min(periods) > TARGETS["spread_rel"]:
            return False
    return all(abs(r.period_rel_err) <= TARGETS["period_rel"] and r.Rz_min_sim > 0
               and (r.speed_asked_m_s == 0 or abs(r.speed_rel_err) <= TARGETS["speed_rel"])
               and (not full or r.n_switches >= TARGETS["min_switches"]) for r in ok)


def _figures(rows: list[SpatialRow], out: Any) -> list[str]:
    """θ(t) at each speed over the in-place curve (one panel per j = 1 body), and the periods and
    the friction used against the speed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    bodies = [b for b in SPATIAL_BODIES if any(r.body == b and r.trace for r in rows)]
    n = max(len(bodies), 1)
    fig, axes = plt.subplots(2, n, figsize=(6 * n, 6.4), squeeze=False, sharex="col",
                             gridspec_kw={"height_ratios": (2, 1)})
    for ax, dax, b in zip(axes[0], axes[1], bodies, strict=False):
        sel = sorted((r for r in rows if r.body == b and r.trace), key=lambda r: r.speed_asked_m_s)
        still = next((r for r in sel if r.speed_asked_m_s == 0), None)
        for r in sel:
            st = r is still
            ax.plot(r.trace["t"], r.trace["theta"], "k-" if st else "--", lw=2.2 if st else 1.0,
                    label=f"{r.speed_asked_m_s:g} m/s" + (" (in place)" if st else ""), zorder=1 if st else 2)
            if still is not None and not st:
                end = min(r.trace["t"][-1], still.trace["t"][-1])
                keep = r.trace["t"] <= end
                dax.plot(r.trace["t"][keep], 1e3 * (r.trace["theta"][keep] - np.interp(
                    r.trace["t"][keep], still.trace["t"], still.trace["theta"])), lw=0.8,
                         label=f"{r.speed_asked_m_s:g} m/s")
        r0 = sel[0]
        ax.set_title(f"body {b}: j={r0.j:g}, δ={r0.delta:g}, h={r0.h:g}; θ(t) at each speed")
        ax.set_ylabel("θ (rad)")
        ax.legend(fontsize=7, loc="upper right")
        dax.set_xlabel("t (s)")
        dax.set_ylabel("θ − θ in place (mrad)")
        if still is None:
            dax.text(0.5, 0.5, "no in-place walk of this body", transform=dax.transAxes, ha="center")
    fig.tight_layout()
    for ext in ("png", "svg"):
        with atomic.temporary(out / f"spatial_theta.{ext}") as tmp:
            fig.savefig(tmp, dpi=110)
        files.append(f"spatial_theta.{ext}")
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
    for b in bodies:
        sel = sorted((r for r in rows if r.body == b and r.status is Status.WALKED),
                     key=lambda r: r.speed_asked_m_s)
        if not sel:
            continue
        v = [r.speed_asked_m_s for r in sel]
        a1.plot(v, [100 * r.period_rel_err for r in sel], "o-", label=f"body {b}")
        line = a2.plot(v, [r.friction_sim for r in sel], "o", label=f"body {b}: MuJoCo")[0]
        vv = np.linspace(0.0, max(v), 40)
        params, omega0 = spatial_body(b)
        law = params.replace(J_C=0.0)
        a2.plot(vv, [spatial_walking.gait(law, omega0, float(x)).friction_at_speed for x in vv], "-",
                color=line.get_color(), label=f"body {b}: |C − S|_XY/Z_C")
    a1.axhline(0.0, color="k", lw=0.5)
    a1.set_xlabel("asked speed (m/s)")
    a1.set_ylabel("lateral period vs theory.walking.period(1, δ, h, ω0) (%)")
    a1.legend(fontsize=7)
    a2.set_xlabel("asked speed (m/s)")
    a2.set_ylabel("friction needed max |R_XY|/R_Z")
    a2.legend(fontsize=7)
    fig.tight_layout()
    for ext in ("png", "svg"):
        with atomic.temporary(out / f"spatial_speed.{ext}") as tmp:
            fig.savefig(tmp, dpi=110)
        files.append(f"spatial_speed.{ext}")
    plt.close(fig)
    return files


def headline(summary: dict[str, Any]) -> list[Target]:
    """The key figures of the j = 1 walks, judged against :data:`TARGETS`; keys into spatial.json."""
    t = summary.get("targets", TARGETS)
    tp, ts, tv = (number(t.get(k)) for k in ("period_rel", "spread_rel", "speed_rel"))
    s = summary
    return [
        target("j = 1 walks along NX without a fall", "summary.walked_without_fall", "all",
               s["walked_without_fall"] == s["walks"], count=int(s["walks"])),
        target("lateral period vs the planar glued period, worst |T/T_th − 1|",
               "summary.max_abs_period_rel_err", f"≤ {100 * tp:g} %",
               number(s["max_abs_period_rel_err"]) <= tp, scale=100.0, unit="%"),
        target("spread of the periods over the speeds", "summary.max_period_spread_rel", f"≤ {100 * ts:g} %",
               number(s["max_period_spread_rel"]) <= ts, scale=100.0, unit="%"),
        target("mean forward speed vs asked, worst |v/v_asked − 1|", "summary.max_abs_speed_rel_err",
               f"≤ {100 * tv:g} %", number(s["max_abs_speed_rel_err"]) <= tv, scale=100.0, unit="%"),
        target("smallest R_Z in single support", "summary.min_Rz_sim", "> 0", number(s["min_Rz_sim"]) > 0,
               unit="Mg"),
    ]


def captions(summary: dict[str, Any]) -> dict[str, str]:
    """The captions of the figures and the video (the report page shows them)."""
    from legval.experiments.common.tables import num

    s = summary
    return {
        "spatial_theta.png": (
            "The spatial walk (point-mass body, j = 1) walking along NX: θ(t) of the lateral sway at "
            "several forward speeds (MuJoCo, coloured) over the walk in place (black), with the "
            "planar glued period (theory). Worst |T/T_th − 1| = "
            f"{num(s.get('max_abs_period_rel_err'), 3)}; spread of the periods between speeds "
            f"{num(s.get('max_period_spread_rel'), 3)}."),
        "spatial_speed.png": (
            "Mean forward speed of the hip against the asked speed (MuJoCo dots, the identity line "
            "the target) and its swing within a step; worst |v/v_asked − 1| = "
            f"{num(s.get('max_abs_speed_rel_err'), 3)}."),
        "video.mp4": (
            "The spatial biped (a point mass on a massless rod, j = 1) walking forward along NX, the "
            "camera following: watch the support leg (highlighted) switch at θ = 0 while the body "
            "sways sideways exactly as in the walk in place."),
    }


def _write(out: Any, rows: list[SpatialRow], full: bool) -> dict[str, Any]:
    """spatial.csv, spatial.json and the figures of the rows; the JSON payload."""
    from legval.controllers.servo import ServoGains
    from legval.experiments.common.provenance import provenance, write_results
    from legval.models.biped_3d import SPATIAL_CONTACT

    size = "full" if full else "quick"
    prov = provenance({"bodies": SPATIAL_BODIES, "M": SPATIAL_M, "rho": SPATIAL_RHO}, contact=SPATIAL_CONTACT,
                      gains=ServoGains(),
                      full=full, speeds=SPEEDS[size], steps=STEPS[size], targets=TARGETS)
    dicts = [row_dict(r) for r in rows]
    summary = summarize(rows, full)
    return write_results(out, "spatial", {"spatial": (dicts, _FIELDS)}, lambda: _figures(rows, out),
                         summary, dicts, prov, headline(summary),
                         captions(summary))


def _video(**options: Any) -> Any:
    """``--video``: the walk along NX, the camera following
    (:func:`legval.experiments.biped.video.spatial_video`)."""
    from legval.experiments.biped.video import spatial_video

    return spatial_video(**options)


#: ``legval spatial`` on the one batch path (legval.experiments.common.batch)
SPEC = batch.BatchSpec(
    "spatial", "types 1 and 4 at 0-2.5 m/s, 22 switches each, and the j = 1.1 body at 0-1 m/s, 10 switches "
    "(default: 4 walks of 4 switches)", cases, Case, evaluate, _write,
    _video)


@validate.self_checked(**batch.RUN_CHECKS)
def run_experiment(out: Any, full: bool = False, workers: int = 2, quiet: bool = False,
                   cases: list[Case] | None = None) -> dict[str, Any]:
    """Run ``legval spatial`` into ``out`` (its cases, or ``cases``); return (and write) the JSON payload."""
    return batch.run(SPEC, out, full, workers, quiet, cases)


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval spatial``."""
    batch.configure(SPEC, parser)


def run_cli(args: argparse.Namespace) -> int:
    """``legval spatial``: spatial.csv, spatial.json and the figures (and ``--video``)."""
    return batch.run_cli(SPEC, args)

