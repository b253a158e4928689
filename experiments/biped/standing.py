"""Standing on one unfixed leg in MuJoCo vs the theory of Beletsky & Golubitskaya.

The simulation is :func:`legval.sim.biped.simulate_standing` (also ``legval.simulate_standing``).
``legval standing`` runs the comparisons (oscillations, periods, R_z, lift-off, slip, leg mass)
and writes CSV/JSON/PNG; see :func:`run_cli`.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math
from typing import Any

import numpy as np

from legval.controllers.servo import ServoGains
from legval.experiments.biped.cases import PARAMETER_SETS
from legval.experiments.common import batch
from legval.experiments.common.rows import Status, row_dict
from legval.experiments.common.tables import CellFormat, SummaryTable, col, text, with_runner
from legval.experiments.common.targets import Target, Verdict, number, target
from legval.models.biped import FOOT_RADIUS
from legval.models.contact import ContactSettings
from legval.sim.biped import (
    LOOP_RUNNER,
    StandingResult,
    lower_equilibrium,
    predicted_forces,
    simulate_standing,
)
from legval.sim.discretization import euler_trajectory, ode_trajectory, resolved_timestep, step_error
from legval.theory import standing, validate


def measured_period(t: np.ndarray, theta: np.ndarray, centre: float) -> tuple[float, int]:
    """Mean period (s) from the upward crossings of θ = centre (interpolated); and their count − 1."""
    x = np.asarray(theta) - centre
    k = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    times = t[k] - x[k] * (t[k + 1] - t[k]) / (x[k + 1] - x[k])
    if times.size < 2:
        return float("nan"), 0
    return float((times[-1] - times[0]) / (times.size - 1)), int(times.size - 1)


# --------------------------------------------------------------------------------------------
# legval standing: the experiment tables
# --------------------------------------------------------------------------------------------
#: contact settings compared: the chosen ones, one change at a time, and MuJoCo's defaults
CONTACTS: dict[str, ContactSettings] = {
    "chosen": ContactSettings(),
    "dt0.5ms": ContactSettings(timestep=5e-4, solref=(2e-3, 1.0)),
    "impedance0.999": ContactSettings(solimp=(0.99, 0.999, 5e-4, 0.5, 2.0)),
    "default-softness": ContactSettings(solref=ContactSettings.mujoco_default().solref,
                                        solimp=ContactSettings.mujoco_default().solimp),
    "pyramidal": ContactSettings(cone="pyramidal", impratio=1.0),
    "mujoco-default": ContactSettings.mujoco_default(),
}
#: lift-off start grid, nondimensional (θ0 rad, θ'0 per unit τ) on a-small; the starts with
#: R_z(0) > 0.05 whose orbit reaches R_z = 0 (standing.liftoff) within 1 s are used
LIFTOFF_GRID = (np.linspace(-2.4, -0.6, 7), np.array([-1.0, -0.5, 0.5, 1.0]))
LEG_MASS_RATIOS = (1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1)
#: the θ agreement target: max |θ_sim − θ_(1.2)| ≤ 1 % of the amplitude over the run (5 periods for
#: the oscillation table, 1.6 for the leg-mass table)
THETA_TARGET = 0.01
#: the share of THETA_TARGET left to MuJoCo's time-step error: oscillation and leg-mass runs on
#: settings that do not name their own step refine the chosen 0.1 ms step
#: (sim.discretization.resolved_timestep) until the step's predicted θ error is at most this
#: share, so the comparison measures the model, not the step
STEP_ERROR_SHARE = 0.5
#: the contact settings whose time step is part of what they test (never refined)
NAMED_STEP = ("dt0.5ms", "mujoco-default")
SLIP_MUS = (0.5, 1.0, 3.0, 10.0)


@dataclasses.dataclass(frozen=True)
class Case:
    """One run of the experiment: what to simulate and which comparison it feeds."""

    kind: str            # "oscillation", "liftoff", "slip", "legmass"
    name: str            # parameter-set name
    params: standing.BipedParams
    theta0: float        # rad
    omega0: float        # rad/s
    duration: float      # s
    contact: str = "chosen"
    amplitude: float = float("nan")
    t_theory: float | None = None   # predicted event time (s) for liftoff / slip cases
    leg_weight: bool = False


def _jdh(params: standing.BipedParams) -> tuple[float, float, float]:
    return params.nondimensional()


@functools.lru_cache(maxsize=256)
def _liftoff(j: float, delta: float, h: float, theta0: float, w0: float) -> standing.LiftoffResult:
    """standing.liftoff, memoized: the lift-off cases ask again for the events their starts were chosen by."""
    return standing.liftoff(j, delta, h, theta0, w0)


def oscillation_cases(full: bool) -> list[Case]:
    """Oscillations about θ₁° over 5 periods: every set, amplitude and contact setting (full) or,
    quick, four sets (portraits а and г) at their middle amplitude, every amplitude of a-small and
    every contact setting at a-small's middle amplitude."""
    cases = []
    for name, (params, amplitudes) in PARAMETER_SETS.items():
        if not full and name == "a-heavy":
            continue
        middle = amplitudes[len(amplitudes) // 2]
        amps = amplitudes if (full or name == "a-small") else (middle,)
        for amp in amps:
            period = standing.period_lower(*_jdh(params), amp) * params.time_scale
            contacts = CONTACTS if (full or (name == "a-small" and amp == middle)) else ("chosen",)
            for contact in contacts:
                cases.append(Case("oscillation", name, params, lower_equilibrium(params) - amp, 0.0,
                                  5.05 * period, contact=contact, amplitude=amp))
    return cases


def liftoff_starts(params: standing.BipedParams) -> list[tuple[float, float]]:
    """The starts of :data:`LIFTOFF_GRID` that leave R_z > 0: (θ0 rad, θ'0 per unit τ)."""
    j, delta, h = _jdh(params)
    starts = []
    for theta0 in LIFTOFF_GRID[0]:
        for w0 in LIFTOFF_GRID[1]:
            if not standing.vertical_reaction(theta0, w0, j, delta, h) > 0.05:
                continue
            event = _liftoff(j, delta, h, float(theta0), float(w0))
            if (event.reason is standing.LiftoffReason.RZ_ZERO
                    and event.to_si(params).t < 1.0):
                starts.append((float(theta0), float(w0)))
    return starts


def liftoff_cases(full: bool) -> list[Case]:
    """Starts that leave R_z > 0 (on a-small, μ = 500 so the foot does not slip first); quick: every
    4th start, all contact settings on the first two."""
    params = PARAMETER_SETS["a-small"][0].replace(mu=500.0)
    cases = []
    starts = liftoff_starts(params)[slice(None) if full else slice(0, None, 4)]
    for i, (theta0, w0) in enumerate(starts):
        event = _liftoff(*_jdh(params), theta0, w0).to_si(params)
        omega0 = float(standing.to_si(params, omega=w0).omega)
        for contact in (CONTACTS if (full or i < 2) else ("chosen", "dt0.5ms")):
            cases.append(Case("liftoff", "a-small", params, theta0, omega0, event.t + 0.01,
                              contact=contact, t_theory=event.t))
    return cases


def theory_slip_time(params: standing.BipedParams, theta0: float, omega0: float, horizon: float
                     ) -> float | None:
    """First time (s) the needed friction |R_y|/R_z along (1.2) reaches μ (sampled every 10 µs)."""
    t = np.arange(0.0, horizon, 1e-5)
    theta, omega = ode_trajectory(params, theta0, omega0, t)
    r_z, r_y = predicted_forces(params, theta, omega)
    need = np.where(r_z > 0, np.abs(r_y) - params.mu * r_z, np.inf)
    k = np.flatnonzero(need >= 0)
    if k.size == 0 or k[0] == 0:
        return None
    i = int(k[0])
    if not np.isfinite(need[i]):
        return float(t[i])
    return float(t[i - 1] - need[i - 1] * (t[i] - t[i - 1]) / (need[i] - need[i - 1]))


def slip_cases(full: bool) -> list[Case]:
    """Slip onset vs theory on a-small from the first lift-off start, for several μ."""
    base = PARAMETER_SETS["a-small"][0]
    theta0, w0 = -math.pi / 2, 0.5  # lifts off at tau = 1.61 (standing.liftoff)
    cases = []
    for mu in (SLIP_MUS if full else SLIP_MUS[:2]):
        params = base.replace(mu=mu)
        omega0 = float(standing.to_si(params, omega=w0).omega)
        lift = _liftoff(*_jdh(params), theta0, w0).to_si(params).t
        t_slip = theory_slip_time(params, theta0, omega0, lift)
        cases.append(Case("slip", "a-small", params, theta0, omega0, lift + 0.01, t_theory=t_slip))
    return cases


def legmass_cases(full: bool) -> list[Case]:
    """1.6 periods at amplitude 0.2 rad per leg_mass/M: a-small with weightless legs (quick); full
    adds weighted legs and the set g-wide (docs/contact-model.md, "Biped")."""
    cases = []
    for name in (("a-small", "g-wide") if full else ("a-small",)):
        base, amplitudes = PARAMETER_SETS[name]
        amp = amplitudes[1]
        period = standing.period_lower(*_jdh(base), amp) * base.time_scale
        for ratio in LEG_MASS_RATIOS:
            for weight in ((False, True) if full else (False,)):
                cases.append(Case("legmass", name, base.replace(leg_mass=ratio * base.M),
                                  lower_equilibrium(base) - amp, 0.0, 1.6 * period, amplitude=amp,
                                  leg_weight=weight))
    return cases


def case_contact(case: Case) -> ContactSettings:
    """The contact settings a case runs with: its named settings, with the time step refined by
    :data:`STEP_ERROR_SHARE` for oscillation and leg-mass runs on settings not in :data:`NAMED_STEP`.

    Raises:
        InvalidParameterError: no step meets the budget (sim.discretization.resolved_timestep).
    """
    c = CONTACTS[case.contact]
    if case.kind in ("oscillation", "legmass") and case.contact not in NAMED_STEP:
        tolerance = STEP_ERROR_SHARE * THETA_TARGET * case.amplitude
        dt = resolved_timestep(case.params, case.theta0, case.omega0, case.duration, tolerance, c.timestep)
        c = dataclasses.replace(c, timestep=dt)
    return c


def _settings_row(name: str, c: ContactSettings) -> dict[str, Any]:
    return {"contact": name, "timestep_s": c.timestep, "integrator": c.integrator, "cone": c.cone,
            "impratio": c.impratio, "solref_timeconst_s": c.solref[0]}


@dataclasses.dataclass(frozen=True, kw_only=True)
class StandingRow:
    """A row of every table: the case, its contact settings and status; alone, a run that failed.

    The fields after ``status`` are None where the run did not get that far (``error``: only a
    failed run has one; ``preload_error``: only a run whose pre-loaded start failed); such a None
    field is left out of the JSON row (:func:`_as_dict`), as it always was.
    """

    kind: str                    # Case.kind
    runner: str                  # what stepped the run: sim.biped.LOOP_RUNNER
    set: str                     # parameter-set name
    theta0_rad: float
    omega0_rad_s: float
    mu: float
    leg_mass_ratio: float        # leg_mass / M
    leg_weight: bool
    amplitude_rad: float         # NaN for lift-off and slip runs
    j: float
    delta: float
    h: float
    portrait: str                # standing.Portrait value
    contact: str                 # name in CONTACTS
    timestep_s: float
    integrator: str
    cone: str
    impratio: float
    solref_timeconst_s: float
    status: Status               # Status.OK or Status.FAILED
    preloaded: bool | None = None
    preload_error: str | None = None
    mujoco_warnings: int | None = None
    mujoco_warning: str | None = None
    error: str | None = None


#: the fields of :class:`StandingRow` that a row holds only when set (None: not in the JSON row)
_OMITTED_IF_NONE = ("preloaded", "preload_error", "mujoco_warnings", "mujoco_warning", "error")


@dataclasses.dataclass(frozen=True, kw_only=True)
class SimulatedRow(StandingRow):
    """A run that completed (status ok): what MuJoCo measured, and R_z, R_y vs theory (units Mg)."""

    feedback_share: float
    hip_drift_m: float
    penetration0_m: float
    max_penetration_m: float
    foot_slide_m: float
    liftoff_time_s: float | None
    slip_time_s: float | None
    sim_end_s: float
    Rz_err_max: float            # NaN if R_z > 0 nowhere
    Ry_err_max: float


@dataclasses.dataclass(frozen=True, kw_only=True)
class OscillationRow(SimulatedRow):
    """An oscillation or leg-mass run: θ vs (1.2) over the amplitude, the period vs (1.4) and (2.3)."""

    theta_step_err_over_amplitude: float
    theta_step_err_at_named_dt: float
    theta_err_vs_euler_over_amplitude: float
    theta_err_over_amplitude: float
    periods_measured: int
    period_sim_s: float          # NaN if fewer than two crossings
    period_quadrature_s: float
    period_linear_s: float
    period_rel_err: float
    period_linear_rel_err: float
    trace: dict[str, np.ndarray]  # plot data (every 20th sample); not written


@dataclasses.dataclass(frozen=True, kw_only=True)
class LiftoffRow(SimulatedRow):
    """A lift-off run: the sim's first R_z = 0 vs theory's."""

    liftoff_theory_s: float | None
    liftoff_err_s: float | None  # None if the sim did not lift off
    separated: bool
    liftoff_tolerance_s: float
    trace: dict[str, np.ndarray]  # plot data (every 10th sample); not written


@dataclasses.dataclass(frozen=True, kw_only=True)
class SlipRow(SimulatedRow):
    """A slip run: the sim's slip onset vs theory's |R_y| = μ R_z along (1.2)."""

    slip_theory_s: float | None
    slip_err_s: float | None     # None if either does not slip


def _as_dict(row: StandingRow) -> dict[str, Any]:
    """The dict the writers take (rows.row_dict), without the unset fields of :data:`_OMITTED_IF_NONE`,
    with the row's :func:`row_verdict`."""
    out = {k: v for k, v in row_dict(row).items() if not (v is None and k in _OMITTED_IF_NONE)}
    return out | {"verdict": row_verdict(row).value}


def row_verdict(row: StandingRow) -> Verdict:
    """One run against its table's target: an oscillation run whole (no lift-off) with θ within
    :data:`THETA_TARGET` of the ODE; a lift-off within its tolerance; a slip run or a leg-mass run that
    ran. A failed run fails whatever its contact; a run that met its target under settings other than
    the chosen ones is a baseline, not judged (the leg-mass runs, chosen settings only, are judged)."""
    ok = row.status is Status.OK
    if row.kind == "oscillation" and isinstance(row, OscillationRow):  # (a leg-mass row is one too)
        ok = ok and row.theta_err_over_amplitude <= THETA_TARGET and row.liftoff_time_s is None
    elif row.kind == "liftoff" and isinstance(row, LiftoffRow):
        ok = ok and row.liftoff_err_s is not None and abs(row.liftoff_err_s) <= row.liftoff_tolerance_s
    if not ok:
        return Verdict.FAILED
    return Verdict.PASSED if row.kind == "legmass" or row.contact == "chosen" else Verdict.NOT_JUDGED


def _step_error_row(case: Case, r: StandingResult, theta_ode: np.ndarray) -> dict[str, Any]:
    """θ error split into MuJoCo's step error (predicted) and the rest (the model's), / amplitude."""
    dt, dt_max = r.contact.timestep, CONTACTS[case.contact].timestep
    theta_euler, _ = euler_trajectory(case.params, case.theta0, case.omega0, dt, len(r.t) - 1)
    return {"theta_step_err_over_amplitude": float(np.max(np.abs(theta_euler - theta_ode))) / case.amplitude,
            "theta_step_err_at_named_dt": step_error(case.params, case.theta0, case.omega0, float(r.t[-1]),
                                                     dt_max) / case.amplitude,
            "theta_err_vs_euler_over_amplitude":
                float(np.max(np.abs(r.theta - theta_euler))) / case.amplitude}


def _simulate_case(case: Case, contact: ContactSettings) -> tuple[StandingResult | None, dict[str, Any]]:
    """Simulate pre-loaded, else from a just-touching foot; None if both fail. Also returns the
    attempt's row fields: preloaded, preload_error, mujoco_warnings, mujoco_warning, and error
    (the last failure) when both fail.

    MuJoCo's own warnings (the default settings diverge) are kept out of the terminal: the run
    raises on them anyway, and the row records how many there were and the first.
    """
    from legval.sim.static import quiet_mujoco_warnings
    from legval.theory.errors import LegvalError

    simulate = functools.partial(simulate_standing, case.params, case.theta0, case.omega0, case.duration,
                                 contact=contact, leg_weight=case.leg_weight)
    r: StandingResult | None = None
    preload_error = error = None
    with quiet_mujoco_warnings() as messages:
        try:
            r = simulate()
        except LegvalError as exc:
            preload_error = str(exc)
            try:
                r = simulate(preload=False)
            except LegvalError as exc2:
                error = str(exc2)
    return r, {"preloaded": preload_error is None, "preload_error": preload_error, "error": error,
               "mujoco_warnings": len(messages), "mujoco_warning": messages[0] if messages else ""}


def evaluate(case: Case) -> StandingRow:
    """Run one case and compare it with the theory; a failed run is a :class:`StandingRow` with
    its error, a completed one an :class:`OscillationRow`, :class:`LiftoffRow` or :class:`SlipRow`."""
    from legval.theory.errors import LegvalError

    j, delta, h = _jdh(case.params)
    head: dict[str, Any] = {"kind": case.kind, "runner": LOOP_RUNNER, "set": case.name,
                            "theta0_rad": case.theta0, "omega0_rad_s": case.omega0, "mu": case.params.mu,
                            "leg_mass_ratio": case.params.leg_mass_kg / case.params.M,
                            "leg_weight": case.leg_weight, "amplitude_rad": case.amplitude,
                            "j": j, "delta": delta, "h": h,
                            "portrait": standing.classify(j, delta, h).value}
    try:
        contact = case_contact(case)
    except LegvalError as exc:
        return StandingRow(**head, **_settings_row(case.contact, CONTACTS[case.contact]),
                           status=Status.FAILED, error=str(exc))
    head.update(_settings_row(case.contact, contact))
    r, attempt = _simulate_case(case, contact)
    if r is None:
        return StandingRow(**head, **attempt, status=Status.FAILED)
    r_z, r_y = predicted_forces(case.params, r.theta, r.omega)
    ok = r.Rz > 0
    sim: dict[str, Any] = {
        **head, **attempt, "status": Status.OK, "feedback_share": r.feedback_share,
        "hip_drift_m": r.hip_drift, "penetration0_m": r.penetration0, "max_penetration_m": r.max_penetration,
        "foot_slide_m": r.foot_slide, "liftoff_time_s": r.liftoff_time, "slip_time_s": r.slip_time,
        "sim_end_s": float(r.t[-1]),
        "Rz_err_max": float(np.max(np.abs(r.Rz - r_z)[ok])) if ok.any() else float("nan"),
        "Ry_err_max": float(np.max(np.abs(r.Ry - r_y)[ok])) if ok.any() else float("nan")}
    if case.kind in ("oscillation", "legmass"):
        theta, _ = ode_trajectory(case.params, case.theta0, case.omega0, r.t)
        centre = lower_equilibrium(case.params)
        t_sim, n = measured_period(r.t, r.theta, centre)
        t_quad = standing.period_lower(j, delta, h, case.amplitude) * case.params.time_scale
        t_lin = standing.period_lower_linear(j, delta, h) * case.params.time_scale
        return OscillationRow(
            **sim, **_step_error_row(case, r, theta),
            theta_err_over_amplitude=float(np.max(np.abs(r.theta - theta)) / case.amplitude),
            periods_measured=n, period_sim_s=t_sim, period_quadrature_s=t_quad, period_linear_s=t_lin,
            period_rel_err=t_sim / t_quad - 1.0, period_linear_rel_err=t_lin / t_quad - 1.0,
            trace={"t": r.t[::20], "theta": r.theta[::20], "omega": r.omega[::20], "Rz": r.Rz[::20],
                   "theta_ode": theta[::20], "Rz_theory": r_z[::20]})
    if case.kind == "liftoff":
        err = None if r.liftoff_time is None else r.liftoff_time - case.t_theory
        return LiftoffRow(**sim, liftoff_theory_s=case.t_theory, liftoff_err_s=err, separated=r.separated,
                          liftoff_tolerance_s=max(2e-3, 0.01 * case.t_theory),
                          trace={"t": r.t[::10], "Rz": r.Rz[::10], "Rz_theory": r_z[::10]})
    if case.kind == "slip":
        err = None if (r.slip_time is None or case.t_theory is None) else r.slip_time - case.t_theory
        return SlipRow(**sim, slip_theory_s=case.t_theory, slip_err_s=err)
    return SimulatedRow(**sim)


_CSV_FIELDS = {
    "oscillation": ("set", "portrait", "j", "delta", "h", "amplitude_rad", "contact", "timestep_s",
                    "solref_timeconst_s", "status", "preloaded", "periods_measured", "period_sim_s",
                    "period_quadrature_s", "period_linear_s", "period_rel_err", "period_linear_rel_err",
                    "theta_err_over_amplitude", "theta_step_err_over_amplitude",
                    "theta_err_vs_euler_over_amplitude", "theta_step_err_at_named_dt", "Rz_err_max",
                    "Ry_err_max", "feedback_share", "hip_drift_m",
                    "max_penetration_m", "foot_slide_m", "liftoff_time_s", "mujoco_warnings", "runner",
                    "error", "verdict"),
    "liftoff": ("set", "theta0_rad", "omega0_rad_s", "mu", "contact", "timestep_s", "solref_timeconst_s",
                "status", "preloaded", "liftoff_theory_s", "liftoff_time_s", "liftoff_err_s",
                "liftoff_tolerance_s", "separated", "slip_time_s", "Rz_err_max", "feedback_share",
                "mujoco_warnings", "runner", "error", "verdict"),
    "slip": ("set", "theta0_rad", "omega0_rad_s", "mu", "contact", "status", "slip_theory_s", "slip_time_s",
             "slip_err_s", "liftoff_time_s", "mujoco_warnings", "runner", "error", "verdict"),
    "legmass": ("set", "leg_mass_ratio", "leg_weight", "timestep_s", "status", "theta_err_over_amplitude",
                "theta_err_vs_euler_over_amplitude", "period_rel_err", "Rz_err_max", "Ry_err_max",
                "feedback_share", "max_penetration_m", "foot_slide_m", "mujoco_warnings", "runner", "error",
                "verdict"),
}


def summarize(rows: list[StandingRow]) -> dict[str, Any]:
    """Worst-case numbers per table and contact setting, against the agreement targets."""
    out: dict[str, Any] = {}
    for contact in CONTACTS:
        done = [r for r in rows if r.contact == contact and r.status is Status.OK]
        osc_all = [r for r in done if r.kind == "oscillation" and isinstance(r, OscillationRow)]
        osc = [r for r in osc_all if r.liftoff_time_s is None]  # ran the whole 5 periods
        lift = [r for r in done if r.kind == "liftoff" and isinstance(r, LiftoffRow)]
        entry: dict[str, Any] = {"oscillation_runs_lost_contact": len(osc_all) - len(osc)}
        if osc:
            entry.update(theta_err_over_amplitude_max=max(r.theta_err_over_amplitude for r in osc),
                         theta_err_vs_euler_over_amplitude_max=max(r.theta_err_vs_euler_over_amplitude
                                                                   for r in osc),
                         timestep_s=[min(r.timestep_s for r in osc), max(r.timestep_s for r in osc)],
                         period_rel_err_max=max(abs(r.period_rel_err) for r in osc),
                         Rz_err_max=max(r.Rz_err_max for r in osc),
                         feedback_share_max=max(r.feedback_share for r in osc),
                         runs=len(osc))
        if lift:
            missed = [r for r in lift if r.liftoff_err_s is None]
            found = [(r.liftoff_err_s, r.liftoff_tolerance_s) for r in lift if r.liftoff_err_s is not None]
            entry.update(liftoff_runs=len(lift), liftoff_missed=len(missed),
                         liftoff_err_s=[min(e for e, _ in found) if found else None,
                                        max(e for e, _ in found) if found else None],
                         liftoff_within_tolerance=all(abs(e) <= tol for e, tol in found) and not missed)
        failed = [r for r in rows if r.contact == contact and r.status is not Status.OK]
        entry["failed_runs"] = len(failed)
        out[contact] = entry
    out["targets"] = {"theta_err_over_amplitude": THETA_TARGET, "step_error_share": STEP_ERROR_SHARE,
                      "period_rel_err": 0.005, "Rz_err": 0.01,
                      "liftoff": "max(2 ms, 1 % of the time to lift-off)"}
    return out


def headline(summary: dict[str, Any]) -> list[Target]:
    """The key figures of the run (chosen settings judged against the summary's targets, MuJoCo's
    defaults shown); keys into standing.json."""
    t, c, pre = summary.get("targets", {}), summary.get("chosen", {}), "summary.chosen"
    out = []
    if "theta_err_over_amplitude_max" in c:
        tt, tp, tr = (number(t.get(k)) for k in ("theta_err_over_amplitude", "period_rel_err", "Rz_err"))
        out += [
            target("θ vs ODE (1.2), worst error / amplitude", f"{pre}.theta_err_over_amplitude_max",
                   f"≤ {100 * tt:g} %", c["theta_err_over_amplitude_max"] <= tt, scale=100.0, unit="%"),
            target("period vs quadrature (1.4), worst |T/T_th − 1|", f"{pre}.period_rel_err_max",
                   f"≤ {100 * tp:g} %", c["period_rel_err_max"] <= tp, scale=100.0, unit="%"),
            target("R_z vs corrected (1.8), worst |ΔR_z|", f"{pre}.Rz_err_max", f"≤ {tr:g} Mg",
                   c["Rz_err_max"] <= tr, unit="Mg"),
        ]
    if c.get("liftoff_err_s") and None not in c["liftoff_err_s"]:
        out.append(target("lift-off time vs first zero of R_z",
                          (f"{pre}.liftoff_err_s.0", f"{pre}.liftoff_err_s.1"), str(t.get("liftoff", "")),
                          bool(c["liftoff_within_tolerance"]), scale=1e3, unit="ms"))
    if "mujoco-default" in summary:
        out.append(target("MuJoCo defaults: oscillation runs that lost contact",
                          "summary.mujoco-default.oscillation_runs_lost_contact", "none", None))
    return out


def _period_figure(osc: list[OscillationRow], out: Any, plt: Any) -> list[str]:
    """Period vs amplitude: simulation, quadrature of (1.4), linearization (2.3), per set."""
    from legval.experiments.common.figstyle import fitted_legend, readable, save

    names = sorted({r.set for r in osc if sum(q.set == r.set for q in osc) > 1})
    if not names:
        return []
    fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 3.6), squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        params = PARAMETER_SETS[name][0]
        j, delta, h = params.nondimensional()
        mine = sorted((r for r in osc if r.set == name), key=lambda r: r.amplitude_rad)
        amp = np.linspace(0.02, max(r.amplitude_rad for r in mine), 40)
        quad = [standing.period_lower(j, delta, h, float(a)) * params.time_scale for a in amp]
        ax.plot(amp, quad, "k-", label="theory: quadrature (1.4)")
        ax.axhline(standing.period_lower_linear(j, delta, h) * params.time_scale, color="0.5", ls=":",
                   label="theory: linear (2.3)")
        ax.plot([r.amplitude_rad for r in mine], [r.period_sim_s for r in mine], "ro", label="MuJoCo")
        ax.set_xlabel("amplitude θ₁° − θ_min (rad)")
        ax.set_ylabel("period (s)")
        ax.set_title(name)
    readable(fig)
    legend_rows = fitted_legend(fig, *axes[0][0].get_legend_handles_labels(), ncol=3)
    fig.tight_layout(rect=(0, (0.2 + 0.3 * legend_rows) / fig.get_figheight(), 1, 1))
    save(fig, out / "period_amplitude.png")
    plt.close(fig)
    return ["period_amplitude.png"]


def _portrait(value: str) -> str:
    """A portrait's letter as the papers write it (а–д)."""
    return standing.Portrait(value).cyrillic


def _theta_rz_figure(osc: list[OscillationRow], out: Any, plt: Any) -> str:
    """θ(t) and R_z(t) of each run, sim over theory, each with its residual panel below."""
    from legval.experiments.common.figstyle import fitted_legend, readable, save

    fig = plt.figure(figsize=(11, 3.0 * len(osc) + 0.8))
    grid = fig.add_gridspec(2 * len(osc), 2, height_ratios=[2, 1] * len(osc))
    for k, r in enumerate(osc):
        tr = r.trace
        t = np.asarray(tr["t"])
        for column, (sim, th, name, unit, theory) in enumerate(
                ((tr["theta"], tr["theta_ode"], "θ", "rad", "theory: ODE (1.2)"),
                 (tr["Rz"], tr["Rz_theory"], "R_z", "Mg", "theory: corrected (1.8)"))):
            top = fig.add_subplot(grid[2 * k, column])
            bot = fig.add_subplot(grid[2 * k + 1, column], sharex=top)
            top.plot(t, th, "k-", lw=2.2, label=theory)
            top.plot(t, sim, "r--", lw=1.0, label="MuJoCo")
            top.set_ylabel(f"{name} ({unit})")
            top.tick_params(labelbottom=False)
            res = np.asarray(sim) - np.asarray(th)
            bot.plot(t, res, "-", color="tab:purple", lw=0.9, label="residual sim − theory")
            bot.axhline(0.0, color="0.6", lw=0.6)
            bot.set_ylabel(f"Δ{name} ({unit})")
            bot.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
            if column == 0:
                top.set_title(f"{r.set} (portrait {_portrait(r.portrait)}), "
                              f"amplitude {r.amplitude_rad:g} rad",
                              loc="left")
                worst = f"max |Δθ| / amplitude = {100 * r.theta_err_over_amplitude:.2g} %"
            else:
                worst = f"max |ΔR_z| = {r.Rz_err_max:.2g} Mg"
            bot.text(0.01, 0.95, worst, transform=bot.transAxes, va="top",
                     bbox={"fc": "white", "ec": "none", "alpha": 0.8, "pad": 1})
            if k == len(osc) - 1:
                bot.set_xlabel("t (s)")
    handles_all, labels_all = [], []
    for ax in fig.axes[:4]:
        for h_, l_ in zip(*ax.get_legend_handles_labels(), strict=True):
            if l_ not in labels_all:
                handles_all.append(h_)
                labels_all.append(l_)
    readable(fig)
    legend_rows = fitted_legend(fig, handles_all, labels_all, ncol=4)
    fig.tight_layout(rect=(0, (0.2 + 0.3 * legend_rows) / fig.get_figheight(), 1, 1))
    save(fig, out / "theta_Rz.png")
    plt.close(fig)
    return "theta_Rz.png"


def _phase_plane_figure(osc: list[OscillationRow], out: Any, plt: Any) -> str:
    """The oscillation orbits in the (θ, θ') plane over the level sets of (1.4) and R_z ≤ 0, per set."""
    from matplotlib.ticker import MaxNLocator

    from legval.experiments.common.figstyle import fitted_legend, readable, save

    names = sorted({r.set for r in osc})
    fig, axes = plt.subplots(1, len(names), figsize=(3.8 * len(names), 3.9), squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        params = PARAMETER_SETS[name][0]
        j, delta, h = params.nondimensional()
        centre = lower_equilibrium(params)
        th = np.linspace(centre - 1.0, centre + 1.0, 301)
        w = np.linspace(-2.5, 2.5, 301)
        T, W = np.meshgrid(th, w)
        c = np.asarray(standing.first_integral(T, W, j, delta, h))
        rz = np.asarray(standing.vertical_reaction(T, W, j, delta, h))
        ax.contourf(T, W, np.where(rz > 0, 0.0, 1.0), levels=[0.5, 1.5], colors=["0.85"])
        ax.contour(T, W, c, levels=15, colors="0.5", linewidths=0.5)
        for r in (r for r in osc if r.set == name):
            tr = r.trace
            ax.plot(tr["theta"], np.asarray(tr["omega"]) * params.time_scale, "r-", lw=1)
        ax.set_title(name)
        ax.set_xlabel("θ (rad)")
        ax.set_ylabel("θ' (per unit τ)")
        ax.xaxis.set_major_locator(MaxNLocator(4))
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    readable(fig)
    key = [Line2D([], [], color="0.5", lw=0.8, label="theory: level sets of (1.4)"),
           Patch(fc="0.85", label="theory: R_z ≤ 0"), Line2D([], [], color="r", lw=1, label="MuJoCo orbits")]
    legend_rows = fitted_legend(fig, key, ncol=3)
    fig.tight_layout(rect=(0, (0.2 + 0.3 * legend_rows) / fig.get_figheight(), 1, 1))
    save(fig, out / "phase_plane.png")
    plt.close(fig)
    return "phase_plane.png"


def _figures(rows: list[StandingRow], out: Any) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from legval.experiments.common.figstyle import readable, save

    files = []
    osc = [r for r in rows if r.kind == "oscillation" and r.contact == "chosen" and r.status is Status.OK
           and isinstance(r, OscillationRow)]
    files += _period_figure(osc, out, plt)
    if osc:  # a caller's cases may hold no oscillation run
        files.append(_theta_rz_figure(osc, out, plt))
        files.append(_phase_plane_figure(osc, out, plt))

    lift = [r for r in rows if r.kind == "liftoff" and r.contact == "chosen" and r.status is Status.OK
            and isinstance(r, LiftoffRow)]
    if lift:
        from matplotlib.lines import Line2D

        fig, ax = plt.subplots(figsize=(9, 4.2))
        for r in lift:
            tr = r.trace
            line, = ax.plot(tr["t"], tr["Rz_theory"], "-", lw=2.2, alpha=0.55,
                            label=f"{r.set}: θ₀ = {r.theta0_rad:.2f} rad, θ'₀ = {r.omega0_rad_s:.2f} rad/s")
            ax.plot(tr["t"], tr["Rz"], "--", color=line.get_color(), lw=1)
            ax.axvline(r.liftoff_theory_s, color=line.get_color(), lw=0.6)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylim(-0.1, None)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("R_z (Mg)")
        style = [Line2D([], [], color="0.3", lw=2.2, alpha=0.55, label="theory (corrected (1.8))"),
                 Line2D([], [], color="0.3", ls="--", lw=1, label="MuJoCo"),
                 Line2D([], [], color="0.3", lw=0.6, label="predicted lift-off")]
        first = ax.legend(handles=style, loc="lower left", bbox_to_anchor=(1.01, 0.0), frameon=False)
        ax.add_artist(first)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, title="starts (colour)")
        readable(fig)
        fig.tight_layout()
        save(fig, out / "liftoff.png")
        plt.close(fig)
        files.append("liftoff.png")
    return files


def all_cases(full: bool) -> list[Case]:
    """The cases of every table: oscillations, lift-offs, slips, leg masses."""
    return oscillation_cases(full) + liftoff_cases(full) + slip_cases(full) + legmass_cases(full)


def captions(summary: dict[str, Any]) -> dict[str, str]:
    """The captions of the figures and the video (the report page shows them)."""
    from legval.experiments.common.tables import num

    c = summary.get("chosen", {})
    e = c.get("liftoff_err_s") or [None, None]
    return {
        "theta_Rz.png": (
            "θ(t) and R_z(t) of each oscillation run with the chosen settings: thick black the theory "
            "(ODE (1.2), corrected (1.8)), thin red dashed MuJoCo; the lower panels of each pair show "
            "the residual sim − theory, which the upper panels cannot resolve. Worst θ error "
            f"{num(100 * (c.get('theta_err_over_amplitude_max') or float('nan')), 3)} % of the "
            f"amplitude, worst |ΔR_z| {num(c.get('Rz_err_max'), 3)} Mg."),
        "period_amplitude.png": (
            "Period against amplitude, per parameter set: black the quadrature of (1.4), grey dotted "
            "the linearization (2.3), red dots MuJoCo. Worst |T/T_(1.4) − 1| = "
            f"{num(c.get('period_rel_err_max'), 3)}."),
        "phase_plane.png": (
            "The simulated orbits (red) on the theory's phase plane: grey level sets of the first "
            "integral (1.4), shaded where R_z ≤ 0; one panel per parameter set."),
        "liftoff.png": (
            "R_z(t) up to lift-off for each lift-off start: solid the theory (corrected (1.8) along "
            "(1.2)), dashed MuJoCo, one colour per start (legend); vertical lines the predicted "
            f"lift-off. Sim minus theory: {num(1e3 * e[0] if e[0] is not None else None, 3)} … "
            f"{num(1e3 * e[1] if e[1] is not None else None, 3)} ms."),
        "video.mp4": (
            "The biped balancing on one leg under the servo (1.7): watch the sim's R_z beside the theory's "
            "at the same state (both ≈ 1 Mg at rest); then a start that leaves the R_z > 0 region: the "
            "foot lifts off within a fraction of a millisecond of the predicted time (slow motion)."),
    }


def summary_tables() -> list[SummaryTable]:
    """The summary tables of the report page: the four CSVs, one line a row, each ending in the
    runner column."""
    oscillation = (
        text("set", "set"), text("portrait", "portrait", CellFormat.PORTRAIT),
        col("amplitude (rad)", "amplitude_rad"), text("contact", "contact"),
        col("Δt (ms)", "timestep_s", 1e3),
        col("θ error / amplitude (%)", "theta_err_over_amplitude", 100, 3),
        col("period sim (s)", "period_sim_s"), col("period (1.4) (s)", "period_quadrature_s"),
        col("|ΔT|/T", "period_rel_err", digits=3), col("|ΔR_z| max (Mg)", "Rz_err_max", digits=3))
    start = (text("set", "set"), col("θ₀ (rad)", "theta0_rad"), col("θ'₀ (rad/s)", "omega0_rad_s"),
             col("μ", "mu"), text("contact", "contact"))
    liftoff = (*start, col("theory (ms)", "liftoff_theory_s", 1e3), col("sim (ms)", "liftoff_time_s", 1e3),
               col("error (ms)", "liftoff_err_s", 1e3, 3),
               col("tolerance (ms)", "liftoff_tolerance_s", 1e3, 3),
               col("slip onset (ms)", "slip_time_s", 1e3))
    slip = (*start, col("theory (ms)", "slip_theory_s", 1e3), col("sim (ms)", "slip_time_s", 1e3),
            col("error (ms)", "slip_err_s", 1e3, 3), col("lift-off (ms)", "liftoff_time_s", 1e3))
    legmass = (
        text("set", "set"), col("leg mass / M", "leg_mass_ratio", digits=3),
        text("leg weight", "leg_weight", CellFormat.YES_NO), col("Δt (ms)", "timestep_s", 1e3),
        col("θ error / amplitude (%)", "theta_err_over_amplitude", 100, 3),
        col("ΔT/T", "period_rel_err", digits=3), col("|ΔR_z| max (Mg)", "Rz_err_max", digits=3),
        col("|ΔR_y| max (Mg)", "Ry_err_max", digits=3), text("status", "status"))
    return [with_runner(t) for t in (
        SummaryTable("oscillation.csv", "Oscillations about the lower equilibrium: θ against the ODE (1.2), "
                     "the period against the quadrature of (1.4), R_z against the corrected (1.8)",
                     oscillation),
        SummaryTable("liftoff.csv", "Lift-off: the sim's first R_z = 0 against the theory's (1.8) along "
                     "(1.2)", liftoff),
        SummaryTable("slip.csv", "Slip onset: the sim's first slip against the theory's |R_y| = μR_z along "
                     "(1.2)", slip),
        SummaryTable("legmass.csv", "Leg mass: how far a leg of mass m (fraction of M, the theory's legs are "
                     "massless) moves θ, the period and R_z", legmass))]

def _write(out: Any, rows: list[StandingRow], full: bool) -> dict[str, Any]:
    """oscillation/liftoff/slip/legmass CSVs, standing.json and the figures of the rows; the payload."""
    from legval.experiments.common.provenance import provenance, write_results

    prov = provenance({name: {"params": p, "amplitudes": a} for name, (p, a) in PARAMETER_SETS.items()},
                      contacts=CONTACTS, gains=ServoGains(), foot_radius=FOOT_RADIUS, full=full,
                      step_rule={"theta_target": THETA_TARGET, "step_error_share": STEP_ERROR_SHARE,
                                 "method": "sim.discretization.resolved_timestep"})
    dicts = [_as_dict(r) for r in rows]
    tables = {kind: ([d for d in dicts if d["kind"] == kind], fields) for kind, fields in _CSV_FIELDS.items()}
    summary = summarize(rows)
    return write_results(out, "standing", tables, lambda: _figures(rows, out), summary, dicts, prov,
                         headline(summary), captions(summary), summary_tables())


def _video(**options: Any) -> Any:
    """``--video``: balancing, then a lift-off (:func:`legval.experiments.biped.video.standing_video`)."""
    from legval.experiments.biped.video import standing_video

    return standing_video(**options)


#: ``legval standing`` on the one batch path (legval.experiments.common.batch)
SPEC = batch.BatchSpec(
    "standing", "every parameter set x amplitude x contact setting, all lift-off starts, leg-mass runs with "
    "and without leg weight on two sets (default: the quick subset)", all_cases, Case, evaluate, _write,
    _video)


@validate.self_checked(**batch.RUN_CHECKS)
def run_experiment(out: Any, full: bool = False, workers: int = 2, quiet: bool = False,
                   cases: list[Case] | None = None) -> dict[str, Any]:
    """Run every table of ``legval standing`` into ``out`` (its cases, or ``cases``); return (and
    write) the JSON payload."""
    return batch.run(SPEC, out, full, workers, quiet, cases)


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval standing``."""
    batch.configure(SPEC, parser)


def run_cli(args: argparse.Namespace) -> int:
    """``legval standing``: oscillation/liftoff/slip/legmass CSVs, standing.json and figures
    (and ``--video``: balancing, then a lift-off)."""
    return batch.run_cli(SPEC, args)

