"""Simulation of the biped on one support leg: initial state, run loop, measurements.

Measured per step: θ, dθ/dt, the support foot's ground force in N(Y, Z) (converted from
MuJoCo's contact frame only in :func:`support_force`), the hip point O, the foot's gap and
slide speed. Events: lift-off (the normal force reaches zero), slip onset (|tangential| reaches
μ·normal). Divergence (NaN/Inf, a MuJoCo warning) raises SimulationDivergedError.

Public API (a contract)::

    from legval import simulate_standing
    r = simulate_standing(params, theta0, omega0, duration)
    r.t, r.theta, r.omega, r.Rz, r.Ry      # s, rad, rad/s; Rz, Ry: support force in units of Mg
    r.liftoff_time, r.slip_time            # s, or None

The pose and pre-load path (:func:`set_pose`, :func:`preload_pose`) serves standing and walking
(:mod:`legval.sim.walking`) alike.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import mujoco
import numpy as np
from scipy.optimize import brentq

from legval.controllers.servo import ServoGains, StandingServo, mirror_sign, predicted_support
from legval.models.biped import FOOT_RADIUS, bind, build, leg_joint_state, nominal_leg_length
from legval.models.contact import ContactSettings
from legval.sim import MUJOCO_STATE
from legval.sim.loop import step_loop
from legval.sim.provenance import provenance
from legval.theory import standing, validate
from legval.theory.errors import (
    InvalidParameterError,
    LiftOffAtStartError,
    ModelError,
)
from legval.theory.standing.law import BIPED

#: relative margin for slip onset: |F_t| >= (1 - SLIP_MARGIN)·mu·N. MuJoCo's elliptic-cone solve
#: saturates at mu·N to ~1e-6 relative, so 1e-4 separates "at the cone" from "inside" robustly.
SLIP_MARGIN = 1e-4

#: what the experiments' tables write in their ``runner`` column for a run stepped one robot at a
#: time with the servo solved at each step's own state: :func:`run` here, and the walking loop of
#: :mod:`legval.sim.walking`. The batched runner :func:`legval.sim.biped_batch.run_batch` (K
#: robots, the servo one step behind) makes no table row: docs/performance.md, "Why the batched
#: servo runner does not make table rows".
LOOP_RUNNER = "loop"


@validate.internal(MUJOCO_STATE)
def foot_forces(model: mujoco.MjModel, data: mujoco.MjData, geoms: tuple[int, ...]) -> np.ndarray:
    """Ground force on each of ``geoms`` in world coordinates (N), shape (len(geoms), 3); zero
    without contact. One pass over the contacts; the one place contact forces are converted.

    MuJoCo's contact frame rows are (normal, tangent1, tangent2) in world coordinates, the
    normal pointing from geom1 to geom2, and mj_contactForce returns the force of geom1 on
    geom2 in that frame, as the reaction: its normal component is positive when pushing
    the geoms apart. Hence the force on geom2 is +frame^T·f and on geom1 −frame^T·f.
    """
    return np.array(foot_force_lists(model, data, geoms)).reshape(len(geoms), 3)


@validate.internal(MUJOCO_STATE)
def foot_force_lists(model: mujoco.MjModel, data: mujoco.MjData, geoms: tuple[int, ...]
                     ) -> list[list[float]]:
    """:func:`foot_forces` as one list of three floats (N) per geom (for per-step loops)."""
    out = [[0.0, 0.0, 0.0] for _ in geoms]
    if not data.ncon:
        return out
    buf = np.zeros(6)
    contact = data.contact  # one struct-of-arrays view for all contacts
    frames = contact.frame
    for i, ((g1, g2), excluded, address) in enumerate(zip(
            contact.geom.tolist(), contact.exclude.tolist(), contact.efc_address.tolist(), strict=True)):
        if excluded != 0 or address < 0 or (g1 not in geoms and g2 not in geoms):
            continue
        mujoco.mj_contactForce(model, data, i, buf)
        f0, f1, f2, _, _, _ = buf.tolist()
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = frames[i].tolist()
        # frame^T·f, column by column (the order of numpy's frame.reshape(3, 3).T @ f)
        w0 = (r0 * f0 + r3 * f1) + r6 * f2
        w1 = (r1 * f0 + r4 * f1) + r7 * f2
        w2 = (r2 * f0 + r5 * f1) + r8 * f2
        for k, g in enumerate(geoms):
            if g2 == g:
                o = out[k]
                out[k] = [o[0] + w0, o[1] + w1, o[2] + w2]
            elif g1 == g:
                o = out[k]
                out[k] = [o[0] - w0, o[1] - w1, o[2] - w2]
    return out


@validate.internal(MUJOCO_STATE)
def support_force(model: mujoco.MjModel, data: mujoco.MjData, foot_geom: int) -> tuple[float, float]:
    """Ground force on the foot geom in the paper's frame N(Y, Z) (N); (0, 0) without contact
    (:func:`foot_forces`)."""
    _, f_y, f_z = foot_force_lists(model, data, (foot_geom,))[0]
    return f_y, f_z


@validate.record
@dataclasses.dataclass(frozen=True)
class Trajectory:
    """One servo run, sampled every step (SI).

    Attributes:
        t: time (s), shape (n,).
        theta: body angle (rad), shape (n,).
        omega: dθ/dt (rad/s), shape (n,).
        force: ground force on the support foot (F_Y, F_Z) (N), shape (n, 2).
        hip: hip point O displacement from (0, H) (m), shape (n, 2).
        foot_gap: support foot sphere's lowest point above the floor (m; negative = penetration), (n,).
        foot_speed: the support foot's horizontal velocity (m/s), shape (n,).
        hip_ff, hip_total: feedforward and total support-hip ctrl (N·m), shape (n,).
        liftoff_time: first time the normal force reaches 0 (s), linearly interpolated, or None.
        slip_time: first time |F_Y| reaches μ·F_Z (s), interpolated, or None.
        separated: the foot gap became positive after lift-off (the foot left the floor).
    """

    t: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    force: np.ndarray
    hip: np.ndarray
    foot_gap: np.ndarray
    foot_speed: np.ndarray
    hip_ff: np.ndarray
    hip_total: np.ndarray
    liftoff_time: float | None
    slip_time: float | None
    separated: bool


@validate.declare(t=validate.Reals(np.array([0.0, 1.0]), ndim=1, unit="s"),
                  y=validate.Reals(np.array([1.0, -1.0]), finite=False, ndim=1))
def crossing_time(t: np.ndarray, y: np.ndarray) -> float | None:
    """First time where y (positive at first) reaches <= 0, linearly interpolated."""
    idx = np.flatnonzero(y <= 0.0)
    if idx.size == 0:
        return None
    k = int(idx[0])
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (t[k] - t[k - 1]) * y[k - 1] / (y[k - 1] - y[k]))


#: memory a standing run takes per MuJoCo step (bytes), an upper estimate: the 9-column float64
#: record, the servo's two lists of Python floats and the result's arrays and their temporaries
BYTES_PER_STEP = 512


@validate.self_checked(theta0=validate.Real(unit="rad"), omega0=validate.Real(unit="rad/s"))
def check_start(params: standing.BipedParams, theta0: float, omega0: float) -> float:
    """R_z(0) of the start; raises LiftOffAtStartError when the servo constraint cannot hold.

    Raises:
        LiftOffAtStartError: Φ(θ0) = 0 (a critical angle (2.1)) or R_z(θ0, θ0') <= 0 ((1.8)).
    """
    if not isinstance(params, standing.BipedParams):
        raise InvalidParameterError(
            f"params must be a theory.standing.BipedParams; got {type(params).__name__}")
    for name, value in (("theta0", theta0), ("omega0", omega0)):
        validate.real(name, value)
    j, delta, h = params.nondimensional()
    phi = standing.Phi(theta0, j, delta, h)
    if abs(phi) < 1e-9:
        raise LiftOffAtStartError(
            f"Phi(theta0) = {phi:.3g} = 0 (1.3): theta0={theta0} rad is a critical angle (2.1) where the "
            "servo torque (1.7) is unbounded")
    _, _, r_z = predicted_support(params, theta0, omega0)
    if not r_z > 0:
        raise LiftOffAtStartError(
            f"R_z(theta0={theta0} rad, omega0={omega0} rad/s) = {r_z:.4g} <= 0 (1.8): the foot lifts off at "
            "t = 0; the unilateral constraint requires R_z > 0")
    return float(r_z)


@validate.internal(MUJOCO_STATE)
def set_pose(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams, theta0: float,
             omega0: float, support: int, penetration: float, swing_phi: float, swing_s: float) -> None:
    """Put the biped at (θ0, dθ/dt = ω0) with O = (0, H) at rest and the support foot pressed in.

    The support leg's foot-sphere centre is at (±d, r − ``penetration``) (leg 1 at +d, leg 2 at
    −d) and stays still while θ turns: the support hip turns at −ω0 and the leg length is
    constant. The swing leg holds the absolute angle ``swing_phi`` (rad) at extension
    ``swing_s`` (m), turning at −ω0 relative to the body. Ends with ``mj_forward``.
    """
    swing = 2 if support == 1 else 1
    b = bind(model)
    radius = float(model.geom_size[b.foot_geom[support]][0])
    length0 = nominal_leg_length(params, radius)
    data.qpos[:] = 0.0
    data.qvel[:] = 0.0
    foot = np.array([mirror_sign(support) * params.d, radius - penetration])
    alpha, s, alpha_dot, s_dot = leg_joint_state(theta0, omega0, np.array([0.0, params.H]), foot, length0)
    for name, value in (("theta", theta0), (f"hip{support}", alpha), (f"knee{support}", s),
                        (f"hip{swing}", swing_phi - theta0), (f"knee{swing}", swing_s)):
        data.qpos[b.qpos[name]] = value
    dof = b.dof
    data.qvel[dof["theta"]] = omega0
    data.qvel[dof[f"hip{support}"]] = alpha_dot
    data.qvel[dof[f"knee{support}"]] = s_dot
    data.qvel[dof[f"hip{swing}"]] = -omega0  # the swing leg keeps its absolute angle
    data.time = 0.0
    data.ctrl[:] = 0.0
    mujoco.mj_forward(model, data)


@validate.internal(MUJOCO_STATE)
def foot_normal_acc(model: mujoco.MjModel, data: mujoco.MjData, controller: Any, support: int) -> float:
    """Vertical acceleration (m/s²) of the support foot's centre under the controller's first control.

    ``controller`` is a :class:`legval.controllers.base.Controller` (a StandingServo or a
    WalkingController); the trial control is forgotten afterwards (its ``reset``).
    """
    controller.control(model, data)
    controller.reset()
    mujoco.mj_forwardSkip(model, data, mujoco.mjtStage.mjSTAGE_VEL, 1)
    mujoco.mj_rnePostConstraint(model, data)  # fills cacc for mj_objectAcceleration
    acc = np.zeros(6)
    site = bind(model).foot_site[support]
    mujoco.mj_objectAcceleration(model, data, mujoco.mjtObj.mjOBJ_SITE, site, acc, 0)
    # MuJoCo's RNE starts from the world accelerating at -gravity, so cacc is the accelerometer
    # reading a - g; the foot's true acceleration is acc + gravity
    return float(acc[5] + model.opt.gravity[2])


#: the pre-load search brackets the foot's penetration in [0, PRELOAD_SPAN·H]; generous so that
#: soft (default) contacts can be measured too
PRELOAD_SPAN = 0.2


@validate.internal(MUJOCO_STATE)
def preload_pose(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams, theta0: float,
                 omega0: float, controller: Any, servo: StandingServo, solve: bool = True) -> float:
    """:func:`set_pose` with the support foot's penetration solved (brentq) so that the foot
    centre's vertical acceleration under the controller's first control is zero: the soft contact
    then starts in equilibrium at the normal force the controller needs (no impact transient).
    ``solve=False`` starts with the foot just touching.

    ``servo`` is the support leg's servo: its ``support`` is the support leg and its current
    swing targets (``swing_phi``, ``swing_s``, which the controller may move as it runs) place
    the swing leg at every trial pose.

    Returns:
        The penetration (m).

    Raises:
        ModelError: no pre-load in [0, PRELOAD_SPAN·H] puts the foot in equilibrium.
    """
    def pose(pen: float) -> None:
        set_pose(model, data, params, theta0, omega0, servo.support, pen, servo.swing_phi, servo.swing_s)

    if not solve:
        pose(0.0)
        return 0.0

    def residual(pen: float) -> float:
        pose(pen)
        return foot_normal_acc(model, data, controller, servo.support)

    hi = PRELOAD_SPAN * params.H
    lo_val, hi_val = residual(0.0), residual(hi)
    if not lo_val * hi_val < 0:
        raise ModelError(
            f"no foot pre-load in [0, {hi} m] balances the contact "
            f"(foot acc {lo_val:.3g}, {hi_val:.3g} m/s^2)")
    pen = brentq(residual, 0.0, hi, xtol=1e-15, rtol=1e-14, maxiter=200)
    pose(pen)
    return float(pen)


@validate.internal(MUJOCO_STATE)
def initial_state(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams, theta0: float,
                  omega0: float, servo: StandingServo, solve: bool = True) -> float:
    """The standing start: :func:`preload_pose` on the servo's support leg, the swing leg at the
    servo's targets. Returns the penetration (m); raises ModelError as :func:`preload_pose`."""
    return preload_pose(model, data, params, theta0, omega0, servo, servo, solve=solve)


@validate.internal(MUJOCO_STATE)
def run(model: mujoco.MjModel, data: mujoco.MjData, servo: StandingServo, duration: float,
        stop_after_liftoff: float = 2e-3) -> Trajectory:
    """Step the servo-controlled biped from its current state for ``duration`` seconds.

    The run stops ``stop_after_liftoff`` seconds after lift-off (the servo has no meaning
    without support).

    Raises:
        SimulationDivergedError: NaN/Inf or a MuJoCo warning, or a singular servo solve.
    """
    n = int(round(duration / model.opt.timestep))
    b = bind(model)
    foot = b.foot_geom[1]
    radius = float(model.geom_size[foot][0])
    mu = float(model.geom_friction[foot][0])
    iy, iz, ith = (b.qpos[n_] for n_ in ("body_y", "body_z", "theta"))
    site = b.foot_site[1]
    out = np.full((n + 1, 9), np.nan)
    liftoff_k = None
    k_end = n
    vel = np.zeros(6)
    qpos, qvel, site_xpos = data.qpos, data.qvel, data.site_xpos  # views, made once
    object_velocity, site_type = mujoco.mj_objectVelocity, mujoco.mjtObj.mjOBJ_SITE
    state: tuple[float, ...] = ()

    def before(k: int) -> None:
        nonlocal state
        state = (data.time, qpos[ith], qvel[ith], qpos[iy], qpos[iz], site_xpos[site, 2] - radius)
        object_velocity(model, data, site_type, site, vel, 0)

    def after(k: int) -> bool:
        nonlocal liftoff_k, k_end
        f_y, f_z = support_force(model, data, foot)
        out[k] = (*state, vel[4], f_y, f_z)
        if liftoff_k is None and f_z <= 0.0:
            liftoff_k = k
            k_end = min(n, k + int(round(stop_after_liftoff / model.opt.timestep)))
        return k >= k_end

    k = step_loop(model, data, servo, n, before=before, after=after).last
    out = out[:k + 1]
    t = out[:, 0]
    force = out[:, 7:9]
    liftoff = crossing_time(t, force[:, 1])
    slip = crossing_time(t, (1.0 - SLIP_MARGIN) * mu * force[:, 1] - np.abs(force[:, 0]))
    if liftoff is not None and slip is not None and slip >= liftoff:
        slip = None  # the zero of F_Z itself is not a slip
    separated = bool(liftoff_k is not None and np.any(out[liftoff_k:, 5] > 0.0))
    m = len(t)
    return Trajectory(t=t, theta=out[:, 1], omega=out[:, 2], force=force, hip=out[:, 3:5],
                      foot_gap=out[:, 5], foot_speed=out[:, 6],
                      hip_ff=np.asarray(servo.u_ff[-m:]), hip_total=np.asarray(servo.u_total[-m:]),
                      liftoff_time=liftoff, slip_time=slip, separated=separated)


# --------------------------------------------------------------------------------------------
# The public simulation API
# --------------------------------------------------------------------------------------------
@validate.record
@dataclasses.dataclass(frozen=True)
class StandingResult:
    """One simulated standing run (SI unless stated).

    Attributes:
        t: time (s), shape (n,).
        theta: body angle θ (rad, paper's convention), shape (n,).
        omega: dθ/dt (rad/s), shape (n,).
        Rz, Ry: ground force on the support foot along Z and Y, in units of Mg (the weight of
            the body alone; the legs' own weight is included in the measured force), shape (n,).
        liftoff_time: first time the normal force reaches zero (s, interpolated), or None.
        slip_time: first time |tangential| reaches μ·normal (s, interpolated), or None.
        separated: the foot left the floor after lift-off.
        feedback_share: rms(hip feedback) / rms(hip total torque) (-).
        hip_drift: max |O − (0, H)| (m).
        penetration0: the foot's initial pre-load penetration (m).
        max_penetration: the foot's largest penetration into the floor (m).
        foot_slide: the foot's largest horizontal displacement from its start (m): creep or slip.
        params: the BipedParams used.
        contact: the contact settings used.
        provenance: legval.experiments.common.provenance.provenance() record.
    """

    t: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    Rz: np.ndarray
    Ry: np.ndarray
    liftoff_time: float | None
    slip_time: float | None
    separated: bool
    feedback_share: float
    hip_drift: float
    penetration0: float
    max_penetration: float
    foot_slide: float
    params: standing.BipedParams
    contact: ContactSettings
    provenance: dict[str, Any]


@validate.self_checked(theta0=validate.Real(unit="rad"), omega0=validate.Real(unit="rad/s"),
                       duration=validate.Real(unit="s"), stop_after_liftoff=validate.Real(unit="s"))
def simulate_standing(params: standing.BipedParams, theta0: float, omega0: float, duration: float, *,
                      contact: ContactSettings | None = None, gains: ServoGains | None = None,
                      stop_after_liftoff: float = 2e-3, preload: bool = True,
                      leg_weight: bool = False) -> StandingResult:
    """Simulate the biped standing on leg 1 (foot at S = (d, 0)) under the servo constraint.

    Args:
        params: the biped (SI); ``params.leg_mass_kg`` and ``params.mu`` set the model's legs
            and friction.
        theta0: initial body angle θ (rad, paper's convention: from vertical-up to OC).
        omega0: initial dθ/dt (rad/s).
        duration: simulated time (s), > 0; the run ends earlier, ``stop_after_liftoff`` after
            a lift-off.
        contact: MuJoCo contact settings (default: the chosen ones, Δt = 0.1 ms). MuJoCo's step
            adds a θ error first order in Δt, largest near Φ = 0;
            ``legval.sim.discretization.resolved_timestep`` predicts the step that bounds it
            (docs/contact-model.md, "The time step").
        gains: servo feedback gains.
        stop_after_liftoff: how long to keep simulating after lift-off (s).
        preload: solve the foot's initial penetration so the contact starts in equilibrium (True);
            False starts with the foot just touching (to measure the transient it avoids).
        leg_weight: give the legs weight (see models.biped.build); default weightless legs.

    Returns:
        StandingResult.

    Raises:
        InvalidParameterError: a non-number argument, duration <= 0 or more steps than memory
            holds (:func:`legval.theory.validate.steps`), leg mass <= 0 or below what the model
            represents (models.biped), a non-BipedParams.
        LiftOffAtStartError: R_z(θ0, θ0') <= 0 or Φ(θ0) = 0 at the start ((1.8), (1.3)).
        ModelError: the model cannot be built (J_C = 0) or the foot cannot be pre-loaded.
        SimulationDivergedError: MuJoCo diverged.
    """
    if not isinstance(params, standing.BipedParams):
        raise InvalidParameterError(
            f"params must be a theory.standing.BipedParams; got {type(params).__name__}")
    if not params.leg_mass_kg > 0:
        raise InvalidParameterError(
            "leg_mass must be > 0 kg in the simulation (MuJoCo bodies need mass); "
            f"got {params.leg_mass_kg!r}")
    check_start(params, theta0, omega0)
    contact = ContactSettings() if contact is None else contact
    if not isinstance(contact, ContactSettings):
        raise InvalidParameterError(f"contact must be a ContactSettings; got {type(contact).__name__}")
    validate.steps("duration", duration, contact.timestep, BYTES_PER_STEP)
    validate.real("stop_after_liftoff", stop_after_liftoff, lo=0.0, hi=float(duration), unit="s")
    model = build(params, contact, leg_weight=leg_weight)
    data = mujoco.MjData(model)
    servo = StandingServo(model, params, support=1, gains=gains)
    pen = initial_state(model, data, params, theta0, omega0, servo, solve=preload)
    traj = run(model, data, servo, duration, stop_after_liftoff=stop_after_liftoff)
    mg = params.M * params.g
    slide = np.concatenate([[0.0], np.cumsum(0.5 * (traj.foot_speed[1:] + traj.foot_speed[:-1])
                                             * np.diff(traj.t))])
    return StandingResult(
        t=traj.t, theta=traj.theta, omega=traj.omega, Rz=traj.force[:, 1] / mg, Ry=traj.force[:, 0] / mg,
        liftoff_time=traj.liftoff_time, slip_time=traj.slip_time, separated=traj.separated,
        feedback_share=servo.feedback_share(), hip_drift=float(np.max(np.hypot(*traj.hip.T))),
        penetration0=pen, max_penetration=float(max(0.0, -traj.foot_gap.min())),
        foot_slide=float(np.max(np.abs(slide))), params=params, contact=contact,
        provenance=provenance(params, theta0=theta0, omega0=omega0, duration=duration, contact=contact,
                              gains=servo.gains, foot_radius=FOOT_RADIUS, preload=preload,
                              leg_weight=leg_weight))


# --------------------------------------------------------------------------------------------
# Theory references along a run (SI in, SI out; conversions through theory.standing)
# --------------------------------------------------------------------------------------------
@validate.declare(params=BIPED, theta=validate.Reals(np.array([0.1]), finite=False, unit="rad"),
                  omega=validate.Reals(np.array([0.0]), finite=False, unit="rad/s"))
def predicted_forces(params: standing.BipedParams, theta: np.ndarray, omega: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """(R_z, R_y) of the massless-leg theory (units Mg) at measured θ (rad), dθ/dt (rad/s)."""
    j, delta, h = params.nondimensional()
    w = np.asarray(standing.to_nondimensional(params, omega=np.asarray(omega, float)).omega)
    return (np.asarray(standing.vertical_reaction(theta, w, j, delta, h)),
            np.asarray(standing.horizontal_reaction(theta, w, j, delta, h)))


@validate.declare(params=BIPED)
def lower_equilibrium(params: standing.BipedParams) -> float:
    """θ₁° of (2.2), the lower stationary point (:func:`legval.theory.standing.stationary_points`), in
    [−π, −π/2] (rad); raises InvalidParameterError when δ ≥ 1 (no isolated lower equilibrium)."""
    j, delta, _ = params.nondimensional()
    if delta >= 1:
        raise InvalidParameterError(f"(2.2) requires delta < 1 for a lower equilibrium; got delta={delta}")
    return float(standing.stationary_points(j, delta)[0])
