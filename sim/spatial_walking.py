"""Spatial walk of the point-mass biped in MuJoCo (Beletsky & Golubitskaya, §5, last
paragraph): walking in place carried along NX by foot placement.

Public API (a contract)::

    from legval import simulate_spatial_walking
    r = simulate_spatial_walking(params, omega0, speed, n_steps)
    r.t, r.theta, r.theta_dot, r.hip, r.force, r.switch_times, r.period, r.forward_speed, r.fell

The walk starts at a switch: θ = 0, dθ/dt = ω0, the hip O = (0, 0, H) moving at the gait's entry
speed along +X, the support foot pre-loaded a ahead of the hip (theory.spatial_walking.gait), the
swing foot just lifted a behind. The fall rules (lift-off after :data:`legval.sim.walking.SWITCH_GRACE`,
the hip drifting more than :data:`legval.sim.walking.HIP_DRIFT_FALL`, the torso's yaw beyond
:data:`legval.sim.walking.YAW_FALL`: :func:`legval.sim.walking.fall`) and the divergence check
(:class:`legval.sim.loop.DivergenceCheck`) are the planar walk's: one loop, :func:`legval.sim.loop.step_loop`.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import mujoco
import numpy as np
from scipy.optimize import brentq

from legval.controllers.servo import ServoGains, mirror_sign
from legval.controllers.spatial_walking import SpatialWalkingController
from legval.controllers.walking import check_swing
from legval.models.biped_3d import (
    SPATIAL_CONTACT,
    bind,
    build,
    leg_joints,
    leg_length_limits,
    nominal_leg_length,
)
from legval.models.contact import ContactSettings
from legval.sim import MUJOCO_STATE
from legval.sim.biped import foot_force_lists
from legval.sim.loop import step_loop
from legval.sim.provenance import provenance
from legval.sim.walking import Fall, fall
from legval.theory import spatial_walking, standing, validate, walking
from legval.theory.errors import (
    InvalidParameterError,
    ModelError,
    UnreachableFootError,
)

#: the support leg at the switches, and the swing leg at touchdown, stay this much (m) shorter than
#: the model's slide limit
REACH_MARGIN = 0.01
#: largest n_steps accepted (a run of ~10⁶ MuJoCo steps per 20 switches at ρ = 0.4 m)
MAX_STEPS = 1000


@validate.record
@dataclasses.dataclass(frozen=True)
class SpatialWalkResult:
    """One simulated spatial walk (SI).

    Attributes:
        t: time (s), shape (K,).
        theta: θ (rad), the torso's OC direction projected on Y-Z, shape (K,).
        theta_dot: dθ/dt (rad/s), shape (K,).
        hip: hip point O (X, Y, Z) (m), shape (K, 3).
        force: ground force on each foot (world X, Y, Z) (N), shape (K, 2, 3): [:, 0] leg 1 (+d side),
            [:, 1] leg 2.
        support: support leg (1 or 2) at each sample, shape (K,).
        support_ctrl: the support leg's actuator ctrl (hip_x N·m, hip_y N·m, knee N), shape (K, 3);
            support_ctrl_ff: its feedforward part (the massless theory's −J_Sᵀ R), shape (K, 3).
        yaw: angle of the torso's x axis from NX (rad), shape (K,) — the unactuated orientation.
        qpos: MuJoCo's generalized positions at each sample, shape (K, nq) (for rendering).
        switch_times: times of the support changes θ = 0 (s), shape (m,).
        switch_omega: dθ/dt at each switch (rad/s), shape (m,).
        placements: the foot offset ahead of the hip planned at each switch (m), shape (m + 1,)
            (the first is the start's).
        period: mean lateral period over the full cycles between the first and the last switch
            (s); nan with fewer than 3 switches.
        forward_speed: mean dX_O/dt over the same whole cycles (m/s); nan likewise.
        period_theory: theory.walking.period(1, δ, h, ω0·T) in s.
        gait: the theory's :class:`theory.spatial_walking.Gait` for (ω0, speed).
        fell: the walk ended early (lift-off of the support foot, O drifting, yaw, servo lost).
        fall_time (s), fall_reason: when and why, or None / "".
        feedback_share: rms share of the feedback in the support actuators' ctrl (-).
        friction_used: max |F_XY|/F_Z of the support foot over the single-support samples (-).
        min_normal: min F_Z of the support foot over the single-support samples (N).
        hip_drift: max distance of O from the line Y = 0, Z = H (m).
        params, contact, provenance: what was run.
    """

    t: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    hip: np.ndarray
    force: np.ndarray
    support: np.ndarray
    support_ctrl: np.ndarray
    support_ctrl_ff: np.ndarray
    yaw: np.ndarray
    qpos: np.ndarray
    switch_times: np.ndarray
    switch_omega: np.ndarray
    placements: np.ndarray
    period: float
    forward_speed: float
    period_theory: float
    gait: spatial_walking.Gait
    fell: bool
    fall_time: float | None
    fall_reason: str
    feedback_share: float
    friction_used: float
    min_normal: float
    hip_drift: float
    params: standing.BipedParams
    contact: ContactSettings
    provenance: dict[str, Any]

    @property
    def n_switches(self) -> int:
        """Number of support changes completed."""
        return int(self.switch_times.size)


@validate.self_checked(omega0=validate.Real(unit="rad/s"), speed=validate.Real(unit="m/s"),
                       n_steps=validate.Count(1))
def check_inputs(params: Any, omega0: Any, speed: Any, n_steps: Any) -> None:
    """Typed errors before any MuJoCo call.

    Raises:
        InvalidParameterError: params not a BipedParams; j ≠ 1 (J_C ≠ 0); omega0 or speed
            non-finite, bool or not a real number; speed < 0; omega0 = 0; n_steps not an int in
            [1, MAX_STEPS]; an orbit outside the oscillation region.
        LiftOffAtStartError: omega0 outside the region of controllability for j = 1.
    """
    if not isinstance(params, standing.BipedParams):
        raise InvalidParameterError(
            f"params must be a theory.standing.BipedParams; got {type(params).__name__}")
    spatial_walking.check_point_mass(params.nondimensional()[0])
    validate.real("omega0", omega0, unit="rad/s")
    validate.real("speed (m/s along +NX)", speed, lo=0.0)
    validate.count("n_steps (support switches)", n_steps, lo=1, hi=MAX_STEPS)


def _set_state(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams, omega0: float,
               g: spatial_walking.Gait, support: int, penetration: float, lift: float) -> None:
    """θ = 0, dθ/dt = ω0, O = (0, 0, H) moving at the entry speed; support foot a ahead pressed
    ``penetration`` (m) into the floor and still; swing foot a behind, ``lift`` (m) up, still."""
    b = bind(model)
    radius = float(model.geom_size[b.foot_geom[1]][0])
    length0 = nominal_leg_length(params, radius)
    swing = 2 if support == 1 else 1
    a = g.foot_offset
    data.qpos[:] = 0.0
    data.qvel[:] = 0.0
    data.qpos[0:3] = (0.0, 0.0, params.H)
    data.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
    feet = {support: np.array([a, mirror_sign(support) * params.d, radius - penetration - params.H]),
            swing: np.array([-a, mirror_sign(swing) * params.d, radius + lift - params.H])}
    for leg, rel in feet.items():
        ja, jb, s = leg_joints(rel, length0)
        for adr, value in zip(b.leg_qpos[leg], (ja, jb, s), strict=True):  # hip_x, hip_y, knee
            data.qpos[adr] = value
    data.qvel[0] = g.entry_speed
    data.qvel[3] = omega0                     # body-frame angular velocity about x = NX at θ = 0
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    jac = np.zeros((3, model.nv))
    for leg in (1, 2):                       # each foot's lowest point still: J_leg q̇_leg = −J_root q̇_root
        point = data.site_xpos[b.foot_site[leg]] - np.array([0.0, 0.0, radius])
        mujoco.mj_jac(model, data, jac, None, point, b.shin_body[leg])
        dofs = list(b.leg_dofs[leg])
        data.qvel[dofs] = np.linalg.solve(jac[:, dofs], -jac[:, 0:6] @ data.qvel[0:6])
    data.time = 0.0
    data.ctrl[:] = 0.0
    mujoco.mj_forward(model, data)


@validate.internal(MUJOCO_STATE)
def foot_normal_acceleration(model: mujoco.MjModel, data: mujoco.MjData, ctrl: SpatialWalkingController
                             ) -> tuple[float, float]:
    """(a_n, a_Jdot) of the support foot's contact point under the controller's first control (m/s²).

    a_n = n·(J q̈ + J̇ q̇) is the point's true normal acceleration (n = +Z): the quantity the soft
    contact drives to zero in steady contact. a_Jdot = n·J̇ q̇ is its velocity-product part, which
    MuJoCo's constraint dynamics leave out: for a leg pivoting about a moving hip it is the foot's
    centripetal acceleration ≈ v²H/L² upwards, and only the contact's leak (1 − dmax)·N/m_foot
    holds the foot down against it. NaN, NaN without a contact on the support foot."""
    ctrl.control(model, data)
    ctrl.reset()
    mujoco.mj_forwardSkip(model, data, mujoco.mjtStage.mjSTAGE_VEL, 1)
    b = bind(model)
    geom, body = b.foot_geom[ctrl.support], b.shin_body[ctrl.support]
    jac = np.zeros((3, model.nv))
    jdot = np.zeros((3, model.nv))
    for i in range(data.ncon):
        con = data.contact[i]
        if geom in (con.geom1, con.geom2) and con.exclude == 0 and con.efc_address >= 0:
            mujoco.mj_jac(model, data, jac, None, con.pos, body)
            mujoco.mj_jacDot(model, data, jdot, None, con.pos, body)
            a_jdot = float((jdot @ data.qvel)[2])
            return float((jac @ data.qacc)[2]) + a_jdot, a_jdot
    return float("nan"), float("nan")


@validate.internal(MUJOCO_STATE)
def initial_state(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams, omega0: float,
                  g: spatial_walking.Gait, ctrl: SpatialWalkingController, lift: float = 2e-3) -> float:
    """Pre-load the support foot (Brent on the penetration) so that its contact point's true normal
    acceleration under the first control is zero (:func:`foot_normal_acceleration`): the soft
    contact starts in its steady state, as the planar walk's pre-load. Returns the penetration (m).

    Raises:
        ModelError: no penetration in (0, 0.05 H] holds the foot: its centripetal acceleration
            exceeds the contact's leak (the walk is too fast for these contact settings; the
            message gives both).
    """
    def residual(pen: float) -> float:
        _set_state(model, data, params, omega0, g, ctrl.support, pen, lift)
        return foot_normal_acceleration(model, data, ctrl)[0]

    lo, hi = 1e-12, 0.05 * params.H
    lo_v, hi_v = residual(lo), residual(hi)
    if not lo_v * hi_v < 0:
        _set_state(model, data, params, omega0, g, ctrl.support, lo, lift)
        _, a_jdot = foot_normal_acceleration(model, data, ctrl)
        raise ModelError(
            f"no support-foot pre-load in [{lo:g}, {hi:g}] m holds the foot at the start: its normal "
            f"acceleration is {lo_v:.4g} .. {hi_v:.4g} m/s^2, of which J'q' = {a_jdot:.4g} m/s^2 (the "
            "foot's centripetal acceleration about the moving hip, which MuJoCo's soft contact holds "
            "only up to (1 - dmax) N/m_foot: lower solimp dmax or the speed)")
    pen = brentq(residual, lo, hi, xtol=1e-15, rtol=1e-12, maxiter=200)
    _set_state(model, data, params, omega0, g, ctrl.support, pen, lift)
    return float(pen)


@validate.self_checked(omega0=validate.Real(unit="rad/s"), speed=validate.Real(unit="m/s"),
                       n_steps=validate.Count(1), lead=validate.Real(unit="s"),
                       clearance=validate.Real(unit="m"))
def simulate_spatial_walking(params: standing.BipedParams, omega0: float, speed: float, n_steps: int, *,
                             contact: ContactSettings | None = None, gains: ServoGains | None = None,
                             lead: float = 0.1, clearance: float = 0.03, regulate: bool = True,
                             orientation_inertia: float | None = None, foot_share: float | None = None,
                             allow_inertia: bool = False) -> SpatialWalkResult:
    """Simulate the spatial walk for ``n_steps`` support switches.

    Args:
        params: the biped (SI) with J_C = 0 (j = 1); legs weightless, mass params.leg_mass_kg.
        omega0: dθ/dt at the start θ = 0 (rad/s), nonzero, inside the region of controllability.
        speed: the asked mean forward speed of the hip (m/s), ≥ 0 (0: walking in place).
        n_steps: support switches to simulate, an int in [1, MAX_STEPS].
        contact: MuJoCo settings (default :data:`legval.models.biped_3d.SPATIAL_CONTACT`: the planar
            biped's chosen ones with a 0.5 mm foot). The foot sphere (radius
            ``contact.foot_radius``) is fixed to the shin, so it rolls by r per radian of leg
            rotation: over a stance at speed the contact point S creeps forward by r·Δ(leg pitch)
            (docs/contact-model.md, "Spatial biped").
        gains: servo gains (kp, kd of the hip point and rod tilt; swing_omega).
        lead: the swing foot is down this long before the predicted crossing (s).
        clearance: swing foot lift (m).
        regulate: hold the first integral (1.4) by switching-angle offsets (≤ 1e-3 rad).
        orientation_inertia: Iyy/(Mρ²) = Izz/(Mρ²) of the body (dimensionless; models.biped_3d default).
        foot_share: the share of each leg's mass at its foot (dimensionless, 0..1;
            models.biped_3d.FOOT_MASS_SHARE).
        allow_inertia: run a body with J_C > 0 too (j > 1, outside the paper's spatial model; the
            controller still uses the j = 1 laws) — to measure how far independence breaks.

    Returns:
        SpatialWalkResult.

    Raises:
        InvalidParameterError: bad inputs (see :func:`check_inputs`).
        LiftOffAtStartError: ω0 outside the region of controllability (j = 1).
        UnreachableFootError: the speed needs a leg longer than the model's limit.
        ModelError, SimulationDivergedError: the model cannot be built/pre-loaded, or MuJoCo diverged.
    """
    if allow_inertia and isinstance(params, standing.BipedParams):
        law_params = params.replace(J_C=0.0)
    else:
        law_params = params
    check_inputs(law_params, omega0, speed, n_steps)
    lead, clearance = check_swing(lead, clearance, "clearance")  # nan would run on and report a fall
    if omega0 == 0:
        raise InvalidParameterError("omega0 = dtheta/dt at the switch must be nonzero (§5); got omega0=0")
    contact = SPATIAL_CONTACT if contact is None else contact
    foot_radius = contact.foot_radius
    _, delta, h = law_params.nondimensional()
    T = law_params.time_scale
    w0 = float(omega0) * T
    lo, hi = leg_length_limits(params, foot_radius)
    g = spatial_walking.gait(law_params, float(omega0), float(speed), leg_length_max=hi - REACH_MARGIN)
    if g.leg_length_max - clearance < lo:
        raise UnreachableFootError(f"clearance={clearance!r} m: the swing leg cannot lift its foot that far, "
                                   f"its length {g.leg_length_max:.4g} m less the clearance is below its "
                                   f"limit {lo:.4g} m")
    model = build(params, contact, orientation_inertia=orientation_inertia, foot_share=foot_share)
    data = mujoco.MjData(model)
    ctrl = SpatialWalkingController(model, law_params, support=2 if omega0 > 0 else 1,
                                    entry_speed=g.entry_speed, gains=gains, lead=lead, clearance=clearance,
                                    c_target=((1.0 + h) * w0) ** 2 if regulate else None,
                                    reach=hi - REACH_MARGIN)
    initial_state(model, data, params, float(omega0), g, ctrl)
    ctrl.reset()
    ctrl.start(data, float(omega0))
    step = g.step_time
    if allow_inertia:                 # the body's own j sets its period (longer than the j = 1 laws')
        j_own, _, _ = params.nondimensional()
        step = max(step, walking.step_time(j_own, delta, h, float(omega0) * params.time_scale,
                                           unilateral=False) * params.time_scale)
    t_max = (n_steps + 0.5) * step
    n = int(math.ceil(t_max / model.opt.timestep))
    b = bind(model)
    geoms = (b.foot_geom[1], b.foot_geom[2])
    tid = b.torso
    out = np.full((n + 1, 7), np.nan)
    force = np.full((n + 1, 2, 3), np.nan)
    sup_hist = np.zeros(n + 1, dtype=int)
    u_hist = np.full((n + 1, 2, 3), np.nan)
    q_hist = np.full((n + 1, model.nq), np.nan)
    single = np.zeros(n + 1, dtype=bool)
    drift = 0.0
    fell, fall_time, reason = False, None, ""
    qpos, torso_xmat = data.qpos, data.xmat[tid]           # views, made once
    t, yaw, hip = 0.0, 0.0, qpos[0:3].copy()

    def before(k: int) -> None:
        nonlocal t, yaw, hip
        t = data.time
        yaw = math.atan2(torso_xmat[3], torso_xmat[0])   # torso x axis in the X-Y plane
        hip = qpos[0:3].copy()
        q_hist[k] = qpos

    def after(k: int) -> bool:  # the control measured (θ, dθ/dt) as body_angle does
        nonlocal drift, fell, fall_time, reason
        u_hist[k] = (ctrl.u_total[-1], ctrl.u_ff[-1])
        out[k] = (t, ctrl.theta, ctrl.theta_dot, *hip, yaw)
        force[k] = foot_force_lists(model, data, geoms)
        sup_hist[k] = ctrl.support
        other = 1 if ctrl.support == 1 else 0
        single[k] = force[k, other, 2] == 0.0
        drift = max(drift, math.hypot(hip[1], hip[2] - params.H))
        why = fall(force[k, ctrl.support - 1, 2], t, ctrl.switch_times, drift, yaw)
        if why is not None:
            fell, fall_time = True, t
            reason = {Fall.LIFT_OFF: "the support foot lifted off (R_z = 0)",
                      Fall.HIP_DRIFT: f"the hip point O drifted {drift:.3g} m from Y = 0, Z = H",
                      Fall.YAW: f"the torso turned {yaw:.3g} rad about the vertical"}[why]
        return fell or len(ctrl.switch_times) >= n_steps

    end = step_loop(model, data, ctrl, n, before=before, after=after, controller_errors_end=True)
    if end.controller_error is not None:
        fell, fall_time, reason = True, t, f"servo lost its support: {end.controller_error}"
    m = end.last + 1
    keep = np.isfinite(out[:m, 0])
    out, force, sup_hist, single = out[:m][keep], force[:m][keep], sup_hist[:m][keep], single[:m][keep]
    u_hist, q_hist = u_hist[:m][keep], q_hist[:m][keep]
    sw = np.asarray(ctrl.switch_times)
    period = speed_mean = float("nan")
    if sw.size >= 3:
        n_cyc = (sw.size - 1) // 2
        t0, t1 = sw[0], sw[2 * n_cyc]
        period = float((t1 - t0) / n_cyc)
        x0, x1 = np.interp([t0, t1], out[:, 0], out[:, 3])
        speed_mean = float((x1 - x0) / (t1 - t0))
    idx = np.arange(out.shape[0])
    f_sup = force[idx, sup_hist - 1]
    sel = single & (f_sup[:, 2] > 0)
    fr = float(np.max(np.hypot(f_sup[sel, 0], f_sup[sel, 1]) / f_sup[sel, 2])) if sel.any() else float("nan")
    min_n = float(np.min(f_sup[single, 2])) if single.any() else float("nan")
    return SpatialWalkResult(
        t=out[:, 0], theta=out[:, 1], theta_dot=out[:, 2], hip=out[:, 3:6], force=force, support=sup_hist,
        support_ctrl=u_hist[:, 0], support_ctrl_ff=u_hist[:, 1],
        yaw=out[:, 6], qpos=q_hist, switch_times=sw, switch_omega=np.asarray(ctrl.switch_omega),
        placements=np.asarray(ctrl.placements) * law_params.rho, period=period, forward_speed=speed_mean,
        period_theory=walking.period(1.0, delta, h, w0, unilateral=False) * T, gait=g, fell=fell,
        fall_time=fall_time, fall_reason=reason, feedback_share=ctrl.feedback_share(), friction_used=fr,
        min_normal=min_n, hip_drift=drift, params=params, contact=contact,
        provenance=provenance(params, omega0=omega0, speed=speed, n_steps=n_steps, contact=contact,
                              gains=gains, lead=lead, clearance=clearance, regulate=regulate,
                              orientation_inertia=orientation_inertia, foot_share=foot_share,
                              allow_inertia=allow_inertia))
