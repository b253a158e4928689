"""Walking in place in MuJoCo (Beletsky & Golubitskaya, §5): support switching at θ = 0.

Public API (a contract)::

    from legval import simulate_walking
    r = simulate_walking(params, omega0, n_steps)  # starts at θ = 0 with dθ/dt = omega0 (rad/s)
    r.t, r.theta, r.omega, r.switch_times, r.period   # s, rad, rad/s, s, s (mean measured period)

The start uses the same pose and pre-load path as standing (:func:`legval.sim.biped.preload_pose`).
"""

from __future__ import annotations

import dataclasses
import enum
import math
from typing import Any

import mujoco
import numpy as np

from legval.controllers.servo import ServoGains
from legval.controllers.walking import WalkingController, check_swing
from legval.models.biped import bind, build
from legval.models.contact import ContactSettings
from legval.sim import MUJOCO_STATE
from legval.sim.biped import foot_force_lists, preload_pose
from legval.sim.loop import step_loop
from legval.sim.provenance import provenance
from legval.theory import standing, validate, walking
from legval.theory.errors import InvalidParameterError, LiftOffAtStartError

#: after a switch, the new support foot may still be taking up its load: a zero normal force
#: within this time (s) is not counted as a lift-off
SWITCH_GRACE = 5e-3
#: the hip point O wandering farther than this (m) from (0, H) counts as a fall
HIP_DRIFT_FALL = 0.02
#: the torso's x axis (the spatial biped's lateral hinge) turned farther than this (rad) from NX
#: about the vertical counts as a fall (the spatial walk; the planar walk has no yaw)
YAW_FALL = 0.2


class Fall(enum.Enum):
    """Why a walk ended early. One definition (:func:`fall`) for the planar walk, the spatial walk
    and the walking environment (``legval.sim.envs``)."""

    LIFT_OFF = "lift-off"      #: the support foot's R_z ≤ 0, later than SWITCH_GRACE after a switch
    HIP_DRIFT = "hip drift"    #: O farther than HIP_DRIFT_FALL from its place
    YAW = "yaw"                #: the torso turned more than YAW_FALL about the vertical


@validate.internal("a per-step test of the walking runs on their own numbers")
def lifted_off(normal_force: float, t: float, switch_times: list[float]) -> bool:
    """Whether a support foot's normal force ``normal_force`` (any unit) at time ``t`` (s) is a
    lift-off: zero or less, later than :data:`SWITCH_GRACE` after the last of ``switch_times``."""
    last = switch_times[-1] if switch_times else -math.inf
    return normal_force <= 0.0 and t - last > SWITCH_GRACE


@validate.internal("a per-step test of the walking runs on their own numbers")
def fall(normal_force: float, t: float, switch_times: list[float], drift: float,
         yaw: float = 0.0) -> Fall | None:
    """The fall a walk's state shows, or None: a lift-off of the support foot (:func:`lifted_off`:
    its normal force ``normal_force`` at time ``t`` (s) after the ``switch_times``), then the hip
    point's ``drift`` (m) beyond :data:`HIP_DRIFT_FALL`, then the torso's ``yaw`` (rad) beyond
    :data:`YAW_FALL` — checked in this order."""
    if lifted_off(normal_force, t, switch_times):
        return Fall.LIFT_OFF
    if drift > HIP_DRIFT_FALL:
        return Fall.HIP_DRIFT
    if abs(yaw) > YAW_FALL:
        return Fall.YAW
    return None


@validate.record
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


@validate.internal(MUJOCO_STATE)
def initial_walking_state(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams,
                          omega0: float, ctrl: WalkingController) -> float:
    """The walking start θ = 0, dθ/dt = ω0 on ``ctrl.support``, the foot pre-loaded
    (:func:`legval.sim.biped.preload_pose`); the swing leg retracted over the mirrored point.
    Returns the penetration (m)."""
    return preload_pose(model, data, params, 0.0, omega0, ctrl, ctrl.servos[ctrl.support])


#: memory a walk takes per MuJoCo step (bytes), an upper estimate: the (t, θ, θ') and two-foot
#: force records (7 float64), the support history and the controller's per-step lists
BYTES_PER_STEP = 256


@validate.self_checked(omega0=validate.Real(unit="rad/s"), n_steps=validate.Count(1))
def check_walking_inputs(params: standing.BipedParams, omega0: float, n_steps: int) -> None:
    """Typed errors (before any MuJoCo call) for a walk that cannot start: wrong types, n_steps < 1,
    or a start outside the oscillation/controllability region of §5."""
    if not isinstance(params, standing.BipedParams):
        raise InvalidParameterError(
            f"params must be a theory.standing.BipedParams; got {type(params).__name__}")
    validate.count("n_steps", n_steps, lo=1)
    validate.real("omega0", omega0, unit="rad/s")
    j, delta, h = params.nondimensional()
    w = float(standing.to_nondimensional(params, omega=omega0).omega)
    # validates δ > 0, ω0 ≠ 0 finite, and the oscillation region (two-sided): InvalidParameterError
    walking.period(j, delta, h, w, unilateral=False)
    if w * w >= j:
        raise LiftOffAtStartError(
            f"at the switch theta = 0 the support force R_z = 1 - theta'^2/j must be > 0 ((1.8)): "
            f"|omega0| < sqrt(j)/T = {math.sqrt(j) / params.time_scale:.6g} rad/s; got omega0={omega0!r}")


@validate.self_checked(omega0=validate.Real(unit="rad/s"), n_steps=validate.Count(1),
                       lead=validate.Real(unit="s"), retract=validate.Real(unit="m"))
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
        InvalidParameterError: bad params/n_steps (more switches than memory holds), ω0 = 0 or
            non-finite, δ = 0, or the orbit is outside the oscillation region (no periodic glued
            motion to compare with).
        LiftOffAtStartError: |ω0| ≥ √j/T: R_z ≤ 0 at the very first instant.
        ModelError: the model cannot be built or pre-loaded.
        SimulationDivergedError: MuJoCo diverged.
    """
    check_walking_inputs(params, omega0, n_steps)
    lead, retract = check_swing(lead, retract)  # as the walking environment checks them
    contact = ContactSettings() if contact is None else contact
    if not isinstance(contact, ContactSettings):
        raise InvalidParameterError(f"contact must be a ContactSettings; got {type(contact).__name__}")
    j, delta, h = params.nondimensional()
    T = params.time_scale
    w0 = omega0 * T
    step = walking.step_time(j, delta, h, w0, unilateral=False) * T
    cap = validate.max_steps(BYTES_PER_STEP)
    n_mj = (n_steps + 0.5) * step / contact.timestep
    if not n_mj <= cap:
        raise InvalidParameterError(
            f"n_steps = {n_steps!r} switches of {step:.4g} s are {n_mj:.3g} MuJoCo steps of "
            f"{contact.timestep:g} s; their records ({BYTES_PER_STEP} B per step) must fit in "
            f"{validate.record_budget() / 2**30:.3g} GiB: "
            f"n_steps <= {int(cap * contact.timestep / step - 0.5)}")
    model = build(params, contact)
    data = mujoco.MjData(model)
    ctrl = WalkingController(model, params, support=2 if omega0 > 0 else 1, gains=gains, lead=lead,
                             retract=retract, c_target=((j + h) * w0) ** 2 if regulate else None)
    ctrl.predict_next(0.0, omega0)
    initial_walking_state(model, data, params, omega0, ctrl)
    t_max = (n_steps + 0.5) * step
    n = int(math.ceil(t_max / model.opt.timestep))
    b = bind(model)
    feet = (b.foot_geom[1], b.foot_geom[2])
    ith, iy, iz = (b.qpos[q] for q in ("theta", "body_y", "body_z"))
    mg = params.M * params.g
    out = np.full((n + 1, 3), np.nan)
    force = np.full((n + 1, 2, 2), np.nan)
    sup_hist = np.zeros(n + 1, dtype=int)
    drift = 0.0
    switch_rz: list[float] = []
    fell, fall_time, fall_theta, reason = False, None, None, ""
    qpos, qvel = data.qpos, data.qvel                     # views, made once
    support, t, th, om = ctrl.support, 0.0, 0.0, 0.0

    def before(k: int) -> None:
        nonlocal support, t, th, om
        support, t, th, om = ctrl.support, data.time, float(qpos[ith]), float(qvel[ith])

    def after(k: int) -> bool:
        nonlocal drift, fell, fall_time, fall_theta, reason
        if ctrl.support != support and k > 0:
            switch_rz.append(float(force[k - 1, support - 1, 1]))
        out[k] = (t, th, om)
        force[k] = [[f_y / mg, f_z / mg] for _, f_y, f_z in foot_force_lists(model, data, feet)]
        sup_hist[k] = ctrl.support
        drift = max(drift, math.hypot(qpos[iy], qpos[iz]))
        fz = force[k, ctrl.support - 1, 1]
        why = fall(fz, t, ctrl.switch_times, drift)
        if why is Fall.LIFT_OFF:
            fz0 = force[k - 1, ctrl.support - 1, 1] if k > 0 else fz
            frac = fz0 / (fz0 - fz) if fz0 > fz else 1.0           # interpolate the zero of F_Z
            fall_time = out[k - 1, 0] + frac * (t - out[k - 1, 0]) if k > 0 else t
            fall_theta = out[k - 1, 1] + frac * (th - out[k - 1, 1]) if k > 0 else th
            fell, reason = True, "the support foot lifted off (R_z = 0)"
        elif why is Fall.HIP_DRIFT:
            fell, fall_time, fall_theta, reason = True, t, th, f"the hip point O drifted {drift:.3g} m"
        return fell or len(ctrl.switch_times) >= n_steps

    end = step_loop(model, data, ctrl, n, before=before, after=after, controller_errors_end=True)
    if end.controller_error is not None:
        fell, fall_time, fall_theta, reason = True, t, th, f"servo lost its support: {end.controller_error}"
    m = end.last + 1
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
