"""Walking in place in MuJoCo vs the glued portrait of Beletsky & Golubitskaya (seed 001, §5).

Public API (contract of issue 6)::

    from experiments.walking import simulate_walking
    r = simulate_walking(params, omega0, n_steps)  # starts at θ = 0 with dθ/dt = omega0 (rad/s)
    r.t, r.theta, r.omega, r.switch_times, r.period   # s, rad, rad/s, s, s (mean measured period)

``legval walking`` runs one walk per type 1°–4° of the region of controllability (period vs
amplitude, sim vs quadrature), starts outside the region (lift-off where theory predicts), and
draws the trajectories over the region (Fig. 8) and the (δ, h) map of the types (Fig. 9).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from typing import Any

import mujoco
import numpy as np
from scipy.optimize import brentq

from controllers.servo import ServoGains, mirror_sign
from controllers.walking import WalkingController
from models.biped import ContactSettings, build, leg_joint_state, nominal_leg_length, qpos_index
from sim.biped import _check_finite, support_force
from theory import standing, walking
from theory.errors import InvalidParameterError, LiftOffAtStartError, ModelError, SimulationDivergedError

#: after a switch, the new support foot may still be taking up its load: a zero normal force
#: within this time (s) is not counted as a lift-off
SWITCH_GRACE = 5e-3
#: the hip point O wandering farther than this (m) from (0, H) counts as a fall
HIP_DRIFT_FALL = 0.02


@dataclasses.dataclass(frozen=True)
class WalkingResult:
    """One simulated walk in place (SI).

    Attributes:
        t: time (s), shape (n,).
        theta: body angle θ (rad), shape (n,).
        omega: dθ/dt (rad/s), shape (n,).
        force: ground force on each foot (leg 1 at +d, leg 2 at −d) in units of Mg, shape (n, 2, 2):
            [:, k-1, 0] along Y, [:, k-1, 1] along Z.
        support: the support leg (1 or 2) at each sample, shape (n,).
        switch_times: times of the support changes θ = 0 (s), shape (m,).
        switch_omega: dθ/dt at each switch (rad/s), shape (m,).
        switch_rz: normal force on the old support foot just before each switch (units Mg), (m,).
        switch_c: the first integral (1.4) of the old support's orbit at each switch (-), (m,).
        switch_offsets: the switching angle used at each switch in the old foot's frame (rad), (m,):
            0 without regulation.
        regulated: whether the amplitude regulator ran.
        period: mean measured period 2·(mean step time) from the switch times (s); nan if < 2 switches.
        period_theory: the quadrature period of the glued orbit through (0, omega0) (s), two-sided.
        amplitude: mean |θ| at the turning points (rad).
        fell: True if the walk ended early: a lift-off of the support foot, O drifting more than
            HIP_DRIFT_FALL, or the servo losing its support.
        fall_time: when it fell (s) or None; fall_theta: θ then (rad) or None; fall_reason: text.
        feedback_share: rms(hip feedback)/rms(hip total) of the servo (-).
        hip_drift: max |O − (0, H)| (m).
        params, contact, provenance: what was run.
    """

    t: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    force: np.ndarray
    support: np.ndarray
    switch_times: np.ndarray
    switch_omega: np.ndarray
    switch_rz: np.ndarray
    switch_c: np.ndarray
    switch_offsets: np.ndarray
    regulated: bool
    period: float
    period_theory: float
    amplitude: float
    fell: bool
    fall_time: float | None
    fall_theta: float | None
    fall_reason: str
    feedback_share: float
    hip_drift: float
    params: standing.BipedParams
    contact: ContactSettings
    provenance: dict[str, Any]

    @property
    def n_switches(self) -> int:
        """Number of support changes (steps completed)."""
        return int(self.switch_times.size)


def _set_pose(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams, omega0: float,
              ctrl: WalkingController, penetration: float) -> None:
    """θ = 0, dθ/dt = ω0, O = (0, H) at rest; support foot at its point pressed ``penetration`` (m)
    into the floor; swing leg retracted over the mirrored point, keeping its absolute angle."""
    radius = float(model.geom("foot1").size[0])
    length0 = nominal_leg_length(params, radius)
    sup = ctrl.support
    swing = 2 if sup == 1 else 1
    data.qpos[:] = 0.0
    data.qvel[:] = 0.0
    foot = np.array([mirror_sign(sup) * params.d, radius - penetration])
    alpha, s, alpha_dot, _ = leg_joint_state(0.0, omega0, np.array([0.0, params.H]), foot, length0)
    servo = ctrl.servos[sup]
    values = {"theta": 0.0, f"hip{sup}": alpha, f"knee{sup}": s,
              f"hip{swing}": servo.swing_phi, f"knee{swing}": servo.swing_s}
    for name, value in values.items():
        data.qpos[qpos_index(model, name)] = value
    dof = {n: int(model.jnt_dofadr[model.joint(n).id]) for n in ("theta", f"hip{sup}", f"hip{swing}")}
    data.qvel[dof["theta"]] = omega0
    data.qvel[dof[f"hip{sup}"]] = alpha_dot
    data.qvel[dof[f"hip{swing}"]] = -omega0
    data.time = 0.0
    data.ctrl[:] = 0.0
    mujoco.mj_forward(model, data)


def _foot_acc(model: mujoco.MjModel, data: mujoco.MjData, ctrl: WalkingController) -> float:
    """Vertical acceleration (m/s²) of the support foot's centre under the first control."""
    ctrl.control(model, data)
    for s in ctrl.servos.values():
        s.u_ff.clear()
        s.u_total.clear()
    mujoco.mj_forwardSkip(model, data, mujoco.mjtStage.mjSTAGE_VEL, 1)
    mujoco.mj_rnePostConstraint(model, data)
    acc = np.zeros(6)
    mujoco.mj_objectAcceleration(model, data, mujoco.mjtObj.mjOBJ_SITE,
                                 model.site(f"foot{ctrl.support}").id, acc, 0)
    return float(acc[5] + model.opt.gravity[2])      # cacc is a − g (accelerometer convention)


def initial_walking_state(model, data, params, omega0, ctrl) -> float:
    """Pre-load the support foot so the contact starts in equilibrium (brentq on the penetration)."""
    def residual(pen: float) -> float:
        _set_pose(model, data, params, omega0, ctrl, pen)
        return _foot_acc(model, data, ctrl)

    hi = 0.05 * params.H
    lo_v, hi_v = residual(0.0), residual(hi)
    if not lo_v * hi_v < 0:
        raise ModelError(f"no support-foot pre-load in [0, {hi} m] balances the contact "
                         f"(foot acc {lo_v:.3g}, {hi_v:.3g} m/s^2)")
    pen = brentq(residual, 0.0, hi, xtol=1e-15, rtol=1e-14, maxiter=200)
    _set_pose(model, data, params, omega0, ctrl, pen)
    return float(pen)


def check_walking_inputs(params: standing.BipedParams, omega0: float, n_steps: int) -> None:
    """Typed errors (before any MuJoCo call) for a walk that cannot start: wrong types, n_steps < 1,
    or a start outside the oscillation/controllability region of §5."""
    if not isinstance(params, standing.BipedParams):
        raise InvalidParameterError(
            f"params must be a theory.standing.BipedParams; got {type(params).__name__}")
    if isinstance(n_steps, bool) or not isinstance(n_steps, int) or n_steps < 1:
        raise InvalidParameterError(f"n_steps must be an integer >= 1; got {n_steps!r}")
    j, delta, h = params.nondimensional()
    w = float(standing.to_nondimensional(params, omega=omega0).omega) if math.isfinite(omega0) else omega0
    # validates δ > 0, ω0 ≠ 0 finite, and the oscillation region (two-sided): InvalidParameterError
    walking.period(j, delta, h, w, unilateral=False)
    if w * w >= j:
        raise LiftOffAtStartError(
            f"at the switch theta = 0 the support force R_z = 1 - theta'^2/j must be > 0 ((1.8)): "
            f"|omega0| < sqrt(j)/T = {math.sqrt(j) / params.time_scale:.6g} rad/s; got omega0={omega0!r}")


def simulate_walking(params: standing.BipedParams, omega0: float, n_steps: int, *,
                     contact: ContactSettings | None = None, gains: ServoGains | None = None,
                     lead: float = 0.1, retract: float = 0.03, regulate: bool = True) -> WalkingResult:
    """Simulate walking in place from θ = 0 with dθ/dt = ``omega0`` for ``n_steps`` support changes.

    The first support is leg 2 (foot at −d) for ω0 > 0, leg 1 (+d) for ω0 < 0 (y_s = −δ sign θ).
    A start inside the oscillation region but outside the region of controllability is simulated:
    the result then says ``fell`` (normally a lift-off during the first step, as theory predicts).

    Args:
        params: the biped (SI); legs weightless (MuJoCo gravcomp), mass params.leg_mass_kg.
        omega0: dθ/dt at θ = 0 (rad/s), nonzero.
        n_steps: support changes to simulate (≥ 1).
        contact: MuJoCo contact settings (default: the biped's chosen ones).
        gains: servo gains.
        lead: swing-leg extension lead before the predicted crossing (s).
        retract: swing-leg retraction (m).
        regulate: hold the first integral (1.4) at its start value by moving the switching angle
            (controllers.walking: no extra torque; offsets ≤ 1e-3 rad, reported per switch).

    Returns:
        WalkingResult.

    Raises:
        InvalidParameterError: bad params/n_steps, ω0 = 0 or non-finite, δ = 0, or the orbit is
            outside the oscillation region (no periodic glued motion to compare with).
        LiftOffAtStartError: |ω0| ≥ √j/T: R_z ≤ 0 at the very first instant.
        ModelError: the model cannot be built or pre-loaded.
        SimulationDivergedError: MuJoCo diverged.
    """
    from experiments.provenance import provenance

    check_walking_inputs(params, omega0, n_steps)
    if not (isinstance(lead, int | float) and lead > 0 and isinstance(retract, int | float) and retract > 0):
        raise InvalidParameterError(
            f"lead (s) and retract (m) must be > 0; got lead={lead!r}, retract={retract!r}")
    contact = ContactSettings() if contact is None else contact
    model = build(params, contact)
    data = mujoco.MjData(model)
    j, delta, h = params.nondimensional()
    T = params.time_scale
    w0 = omega0 * T
    ctrl = WalkingController(model, params, support=2 if omega0 > 0 else 1, gains=gains, lead=lead,
                             retract=retract, c_target=((j + h) * w0) ** 2 if regulate else None)
    ctrl.predict_next(0.0, omega0)
    initial_walking_state(model, data, params, omega0, ctrl)
    step = walking.step_time(j, delta, h, w0, unilateral=False) * T
    t_max = (n_steps + 0.5) * step
    n = int(math.ceil(t_max / model.opt.timestep))
    feet = (model.geom("foot1").id, model.geom("foot2").id)
    ith, iy, iz = (qpos_index(model, q) for q in ("theta", "body_y", "body_z"))
    mg = params.M * params.g
    out = np.full((n + 1, 3), np.nan)
    force = np.full((n + 1, 2, 2), np.nan)
    sup_hist = np.zeros(n + 1, dtype=int)
    drift = 0.0
    switch_rz: list[float] = []
    fell, fall_time, fall_theta, reason = False, None, None, ""
    k = 0
    for k in range(n + 1):
        mujoco.mj_step1(model, data)
        before = ctrl.support
        t, th, om = data.time, float(data.qpos[ith]), float(data.qvel[ith])
        try:
            ctrl.control(model, data)
        except SimulationDivergedError as exc:
            fell, fall_time, fall_theta, reason = True, t, th, f"servo lost its support: {exc}"
            break
        if ctrl.support != before and k > 0:
            switch_rz.append(float(force[k - 1, before - 1, 1]))
        mujoco.mj_step2(model, data)
        _check_finite(model, data)
        out[k] = (t, th, om)
        for i, g in enumerate(feet):
            force[k, i] = np.asarray(support_force(model, data, g)) / mg
        sup_hist[k] = ctrl.support
        drift = max(drift, math.hypot(data.qpos[iy], data.qpos[iz]))
        last = ctrl.switch_times[-1] if ctrl.switch_times else -math.inf
        fz = force[k, ctrl.support - 1, 1]
        if fz <= 0.0 and t - last > SWITCH_GRACE:
            fz0 = force[k - 1, ctrl.support - 1, 1] if k > 0 else fz
            frac = fz0 / (fz0 - fz) if fz0 > fz else 1.0           # interpolate the zero of F_Z
            fall_time = out[k - 1, 0] + frac * (t - out[k - 1, 0]) if k > 0 else t
            fall_theta = out[k - 1, 1] + frac * (th - out[k - 1, 1]) if k > 0 else th
            fell, reason = True, "the support foot lifted off (R_z = 0)"
            break
        if drift > HIP_DRIFT_FALL:
            fell, fall_time, fall_theta, reason = True, t, th, f"the hip point O drifted {drift:.3g} m"
            break
        if len(ctrl.switch_times) >= n_steps:
            break
    m = k + 1
    out, force, sup_hist = out[:m], force[:m], sup_hist[:m]
    keep = np.isfinite(out[:, 0])
    out, force, sup_hist = out[keep], force[keep], sup_hist[keep]
    sw = np.asarray(ctrl.switch_times)
    period = float(2 * (sw[-1] - sw[0]) / (sw.size - 1)) if sw.size >= 2 else float("nan")
    theta = out[:, 1]
    turn = np.flatnonzero(np.diff(np.sign(np.diff(theta))) != 0)
    amp = float(np.mean(np.abs(theta[turn + 1]))) if turn.size else float("nan")
    return WalkingResult(
        t=out[:, 0], theta=theta, omega=out[:, 2], force=force, support=sup_hist,
        switch_times=sw, switch_omega=np.asarray(ctrl.switch_omega), switch_rz=np.asarray(switch_rz),
        switch_c=np.asarray(ctrl.switch_c), switch_offsets=np.asarray(ctrl.offsets), regulated=regulate,
        period=period, period_theory=2 * step, amplitude=amp, fell=fell, fall_time=fall_time,
        fall_theta=fall_theta, fall_reason=reason, feedback_share=ctrl.feedback_share(), hip_drift=drift,
        params=params, contact=contact,
        provenance=provenance(params, omega0=omega0, n_steps=n_steps, contact=contact, gains=gains,
                              lead=lead, retract=retract, regulate=regulate))


def si_params(j: float, delta: float, h: float, M: float = 10.0, rho: float = 0.4, **kw: Any
              ) -> standing.BipedParams:
    """BipedParams (SI) with the nondimensional (j, δ, h) of (1.1): J_C = (j − 1)Mρ², d = δρ, H = hρ."""
    return standing.BipedParams(M, rho, (j - 1) * M * rho**2, delta * rho, h * rho, **kw)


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
#: one parameter set (j, δ, h) per type of the region of controllability (Fig. 9)
TYPE_SETS: dict[str, tuple[float, float, float]] = {
    "1": (2.0, 0.5, 1.0),
    "2": (10.0, 2.5, 1.5),
    "3": (2.0, 1.5, 1.0),
    "4": (2.0, 3.0, 1.0),
}
#: the body of every run: M (kg), ρ (m) — a small ρ keeps the periods (and the runs) short; the
#: comparison is nondimensional, so ρ only sets the time scale and the contact's relative stiffness
BODY = {"quick": (10.0, 0.1), "full": (10.0, 0.1)}
#: walks at these fractions of the boundary's switching speed
FRACTIONS = {"quick": (0.6,), "full": (0.3, 0.6, 0.9)}
#: support changes per walk
STEPS = {"quick": 6, "full": 22}
#: outside-the-region starts: type 3, between the boundary's switching speed and √j (fraction of the gap)
OUTSIDE = {"quick": (0.5,), "full": (0.25, 0.5, 0.75)}
#: lift-off tolerance (the standing issue's): max(2 ms, 1 % of the predicted time)
LIFTOFF_TOL = (2e-3, 0.01)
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


def evaluate(case: Case) -> dict[str, Any]:
    """Run one case; a row of the tables (with the trajectory under "trace")."""
    params, omega0 = _case_params(case)
    j, delta, h = params.nondimensional()
    w0 = omega0 * params.time_scale
    row: dict[str, Any] = {"kind": case.kind, "type": case.type_, "j": j, "delta": delta, "h": h,
                           "rho_m": params.rho, "mu": params.mu, "omega0_rad_s": omega0, "omega0_tau": w0,
                           "fraction": case.fraction, "regulated": case.regulate}
    try:
        r = simulate_walking(params, omega0, case.n_steps, regulate=case.regulate)
    except (ValueError, ArithmeticError) as exc:       # LegvalError is a ValueError
        row.update(status="error", error=f"{type(exc).__name__}: {exc}")
        return row
    row.update(status="fell" if r.fell else "walked", n_switches=r.n_switches, fell=r.fell,
               fall_reason=r.fall_reason, fall_time_s=r.fall_time, fall_theta_rad=r.fall_theta,
               feedback_share=r.feedback_share, hip_drift_m=r.hip_drift, error="",
               trace={"theta": r.theta[::20], "omega": r.omega[::20] * params.time_scale})
    if case.kind == "walk":
        amp_th = walking.amplitude(j, delta, h, w0)
        rz_th = 1.0 - w0**2 / j
        sw_w = np.abs(r.switch_omega) * params.time_scale
        row.update(period_sim_s=r.period, period_quadrature_s=r.period_theory,
                   period_rel_err=r.period / r.period_theory - 1.0, amplitude_sim_rad=r.amplitude,
                   amplitude_quadrature_rad=amp_th, amplitude_rel_err=r.amplitude / amp_th - 1.0,
                   switch_omega_drift=float(sw_w[-1] / w0 - 1.0) if sw_w.size else float("nan"),
                   c_drift=(float(r.switch_c[-1] / ((j + h) * w0) ** 2 - 1.0) if r.switch_c.size
                            else float("nan")),
                   max_offset_rad=float(np.max(np.abs(r.switch_offsets))) if r.switch_offsets.size else 0.0,
                   switch_Rz_sim=float(np.mean(r.switch_rz)) if r.switch_rz.size else float("nan"),
                   switch_Rz_theory=rz_th)
    else:
        th = liftoff_theory(params, omega0)
        tol = max(LIFTOFF_TOL[0], LIFTOFF_TOL[1] * (th.t or 0.0))
        err = (r.fall_time - th.t) if (r.fall_time is not None and th.t is not None) else float("nan")
        row.update(liftoff_theory_s=th.t, liftoff_theta_theory_rad=th.theta, liftoff_time_s=r.fall_time,
                   liftoff_err_s=err, liftoff_tolerance_s=tol,
                   liftoff_within_tolerance=bool(abs(err) <= tol) if math.isfinite(err) else False)
    return row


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
              "hip_drift_m", "fall_reason", "error"),
    "outside": ("type", "j", "delta", "h", "rho_m", "mu", "fraction", "omega0_rad_s", "omega0_tau", "status",
                "liftoff_theory_s", "liftoff_time_s", "liftoff_err_s", "liftoff_tolerance_s",
                "liftoff_within_tolerance", "liftoff_theta_theory_rad", "fall_theta_rad", "fall_reason",
                "error"),
}


def summarize(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Targets of issue 6, measured: period within 0.5 % of the quadrature, ≥ 20 switches without a
    fall in every type (--full; the quick run walks fewer), lift-off outside the region in tolerance.
    The targets are judged on the regulated walks; the unregulated ones (--full) show the drift."""
    walks = [r for r in rows if r["kind"] == "walk" and r["regulated"]]
    free = [r for r in rows if r["kind"] == "walk" and not r["regulated"]]
    outside = [r for r in rows if r["kind"] == "outside"]
    errs = [abs(r["period_rel_err"]) for r in walks if r["status"] == "walked"]
    return {
        "walks": len(walks),
        "walked_without_fall": sum(r["status"] == "walked" for r in walks),
        "min_switches": min((r.get("n_switches", 0) for r in walks), default=0),
        "max_abs_period_rel_err": max(errs) if errs else float("nan"),
        "period_within_0.5pct": bool(errs) and max(errs) <= 5e-3 and len(errs) == len(walks),
        "max_feedback_share": max((r.get("feedback_share", float("nan")) for r in walks),
                                  default=float("nan")),
        "max_switching_offset_rad": max((r.get("max_offset_rad", 0.0) for r in walks), default=0.0),
        "unregulated_walks": len(free),
        "unregulated_max_abs_period_rel_err": max((abs(r.get("period_rel_err", float("nan"))) for r in free),
                                                  default=float("nan")),
        "unregulated_max_abs_c_drift": max((abs(r.get("c_drift", float("nan"))) for r in free),
                                           default=float("nan")),
        "outside_lifted_off": sum(bool(r.get("fell")) for r in outside),
        "outside_liftoff_within_tolerance": all(r.get("liftoff_within_tolerance", False) for r in outside),
        "outside": len(outside),
    }


def _figures(rows: list[dict[str, Any]], out: Any) -> list[str]:
    """Fig. 8 (trajectories over each type's region of controllability) and Fig. 9 (the (δ, h) map)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    fig, axes = plt.subplots(1, len(TYPE_SETS), figsize=(4.2 * len(TYPE_SETS), 3.8))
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
            if r["type"] == t and "trace" in r:
                style = "-" if r["kind"] == "walk" else ":"
                ax.plot(r["trace"]["theta"], r["trace"]["omega"], style, lw=0.8)
                if r["kind"] == "outside" and r.get("fall_theta_rad") is not None:
                    ax.plot(r["fall_theta_rad"], r["trace"]["omega"][-1], "rx")
        ax.set_title(f"type {t}: j={j:g}, δ={delta:g}, h={h:g}")
        ax.set_xlabel("θ (rad)")
        ax.set_ylabel("θ' = dθ/dτ")
        ax.set_ylim(-1.6 * math.sqrt(j), 1.6 * math.sqrt(j))
    axes[0].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(out / f"fig8_regions.{ext}", dpi=110)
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
        ax.plot([walking.delta_p(j, hh) for hh in hp], hp, "k-", lw=1, label="δ = δ_p(j, h)")
        for t, (jj, d, hh) in TYPE_SETS.items():
            if jj == j:
                ax.plot(d, hh, "ko")
                ax.annotate(f"{t}°", (d, hh), textcoords="offset points", xytext=(4, 4))
        ax.set_xlim(ds[0], ds[-1])
        ax.set_ylim(hs[0], hs[-1])
        ax.set_xlabel("δ")
        ax.set_ylabel("h")
        ax.set_title(f"types of the region of controllability, j = {j:g}")
        ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(out / f"fig9_types.{ext}", dpi=110)
        files.append(f"fig9_types.{ext}")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 3.8))
    for t, (j, delta, h) in TYPE_SETS.items():
        b = walking.boundary(j, delta, h)
        fr = np.linspace(0.05, 0.995, 60)
        ax.plot([walking.amplitude(j, delta, h, f * b.omega_switch) for f in fr],
                [walking.period(j, delta, h, f * b.omega_switch) for f in fr], label=f"type {t} (quadrature)")
        pts = [r for r in rows if r["kind"] == "walk" and r["type"] == t and r["status"] == "walked"]
        if pts:
            per = [r["period_sim_s"] / si_params(j, delta, h, rho=r["rho_m"]).time_scale for r in pts]
            ax.plot([r["amplitude_sim_rad"] for r in pts], per, "ko", ms=4)
    ax.set_xlabel("amplitude |θ_a| (rad)")
    ax.set_ylabel("period (τ units)")
    ax.set_title("period vs amplitude: quadrature (lines), MuJoCo (dots)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(out / f"period_amplitude.{ext}", dpi=110)
        files.append(f"period_amplitude.{ext}")
    plt.close(fig)
    return files


def run_experiment(out: Any, full: bool = False, workers: int = 2, quiet: bool = False) -> dict[str, Any]:
    """Run ``legval walking`` into ``out``; return (and write) the JSON payload."""
    from pathlib import Path

    from experiments.progress import parallel_map
    from experiments.provenance import provenance, write_results

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = parallel_map(evaluate, cases(full), "walking", quiet, workers)
    prov = provenance({"type_sets": TYPE_SETS, "body": BODY["full" if full else "quick"]},
                      contact=ContactSettings(), gains=ServoGains(), full=full, lead_s=0.1,
                      retract_m=0.03, fractions=FRACTIONS, outside=OUTSIDE, mu_liftoff=MU_LIFTOFF,
                      liftoff_tolerance=LIFTOFF_TOL)
    tables = {kind: ([r for r in rows if r["kind"] == ("walk" if kind == "walks" else "outside")], fields)
              for kind, fields in _FIELDS.items()}
    return write_results(out, "walking", tables, lambda: _figures(rows, out), summarize(rows), rows, prov)


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval walking``."""
    parser.add_argument("--full", action="store_true",
                        help="3 amplitudes per type, 22 switches each, plus unregulated walks at 0.6, "
                             "3 outside starts (~10-20 min); "
                             "default: one amplitude per type, 6 switches, 1 outside start (~1-2 min)")
    parser.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    from sim.render import add_video_argument  # --video PATH (experiments/videos.py)

    add_video_argument(parser)


def run_cli(args: argparse.Namespace) -> int:
    """``legval walking``: walks.csv, outside.csv, walking.json, Fig. 8/9 and period-amplitude figures."""
    import json

    from experiments.provenance import to_jsonable

    payload = run_experiment(args.out, full=args.full, workers=args.workers, quiet=args.quiet)
    summary = to_jsonable(payload["summary"])
    lines = [f"{key}: {value}" for key, value in summary.items()]
    print(json.dumps(summary, indent=2) if args.json
          else "\n".join([*lines, f"wrote {', '.join(payload['files'])} to {args.out}"]))
    from experiments.videos import write_from_args  # --video PATH: walking in place, support highlighted

    write_from_args("walking", args)
    return 0
