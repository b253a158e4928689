"""Simulation of the biped on one support leg: initial state, run loop, measurements.

Measured per step: θ, dθ/dt, the support foot's ground force in N(Y, Z) (converted from
MuJoCo's contact frame only in :func:`support_force`), the hip point O, the foot's gap and
slide speed. Events: lift-off (the normal force reaches zero), slip onset (|tangential| reaches
μ·normal). Divergence (NaN/Inf, a MuJoCo warning) raises SimulationDivergedError.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
from scipy.optimize import brentq

from controllers.servo import StandingServo, predicted_support
from models.biped import leg_joint_state, nominal_leg_length, qpos_index
from theory import standing
from theory.errors import LiftOffAtStartError, ModelError, SimulationDivergedError

#: relative margin for slip onset: |F_t| >= (1 - SLIP_MARGIN)·mu·N. MuJoCo's elliptic-cone solve
#: saturates at mu·N to ~1e-6 relative, so 1e-4 separates "at the cone" from "inside" robustly.
SLIP_MARGIN = 1e-4


def support_force(model: mujoco.MjModel, data: mujoco.MjData, foot_geom: int) -> tuple[float, float]:
    """Ground force on the foot geom in the paper's frame N(Y, Z) (N); (0, 0) without contact.

    MuJoCo's contact frame rows are (normal, tangent1, tangent2) in world coordinates, the
    normal pointing from geom1 to geom2, and mj_contactForce returns the force of geom1 on
    geom2 in that frame, as the reaction: its normal component is positive when pushing
    the geoms apart. Hence the force on geom2 is +frame^T·f and on geom1 −frame^T·f.
    """
    total = np.zeros(3)
    buf = np.zeros(6)
    for i in range(data.ncon):
        con = data.contact[i]
        if foot_geom not in (con.geom1, con.geom2) or con.exclude != 0 or con.efc_address < 0:
            continue
        mujoco.mj_contactForce(model, data, i, buf)
        world = con.frame.reshape(3, 3).T @ buf[:3]
        total += world if con.geom2 == foot_geom else -world
    return float(total[1]), float(total[2])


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


def _crossing(t: np.ndarray, y: np.ndarray) -> float | None:
    """First time where y (positive at first) reaches <= 0, linearly interpolated."""
    idx = np.flatnonzero(y <= 0.0)
    if idx.size == 0:
        return None
    k = int(idx[0])
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (t[k] - t[k - 1]) * y[k - 1] / (y[k - 1] - y[k]))


def check_start(params: standing.BipedParams, theta0: float, omega0: float) -> float:
    """R_z(0) of the start; raises LiftOffAtStartError when the servo constraint cannot hold.

    Raises:
        LiftOffAtStartError: Φ(θ0) = 0 (a critical angle (2.1)) or R_z(θ0, θ0') <= 0 ((1.8)).
    """
    for name, value in (("theta0", theta0), ("omega0", omega0)):
        if not math.isfinite(value):
            raise LiftOffAtStartError(f"{name} must be finite; got {value!r}")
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


def _set_pose(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams, theta0: float,
              omega0: float, penetration: float, servo: StandingServo) -> None:
    radius = float(model.geom("foot1").size[0])
    length0 = nominal_leg_length(params, radius)
    data.qpos[:] = 0.0
    data.qvel[:] = 0.0
    hip = np.array([0.0, params.H])
    alpha, s, alpha_dot, s_dot = leg_joint_state(theta0, omega0, hip,
                                                 np.array([params.d, radius - penetration]), length0)
    for name, value in (("theta", theta0), ("hip1", alpha), ("knee1", s),
                        ("hip2", servo.swing_phi - theta0), ("knee2", servo.swing_s)):
        data.qpos[qpos_index(model, name)] = value
    qv = {n: int(model.jnt_dofadr[model.joint(n).id]) for n in ("theta", "hip1", "knee1", "hip2")}
    data.qvel[qv["theta"]] = omega0
    data.qvel[qv["hip1"]] = alpha_dot
    data.qvel[qv["knee1"]] = s_dot
    data.qvel[qv["hip2"]] = -omega0  # swing leg keeps its absolute angle
    data.time = 0.0
    data.ctrl[:] = 0.0
    mujoco.mj_forward(model, data)


def _foot_normal_acc(model: mujoco.MjModel, data: mujoco.MjData, servo: StandingServo) -> float:
    """Vertical acceleration (m/s^2) of the support foot's centre under the servo's ctrl."""
    servo.control(model, data)
    servo.u_ff.clear()
    servo.u_total.clear()
    mujoco.mj_forwardSkip(model, data, mujoco.mjtStage.mjSTAGE_VEL, 1)
    mujoco.mj_rnePostConstraint(model, data)  # fills cacc for mj_objectAcceleration
    acc = np.zeros(6)
    mujoco.mj_objectAcceleration(model, data, mujoco.mjtObj.mjOBJ_SITE, model.site("foot1").id, acc, 0)
    # MuJoCo's RNE starts from the world accelerating at -gravity, so cacc is the accelerometer
    # reading a - g; the foot's true acceleration is acc + gravity
    return float(acc[5] + model.opt.gravity[2])


def initial_state(model: mujoco.MjModel, data: mujoco.MjData, params: standing.BipedParams, theta0: float,
                  omega0: float, servo: StandingServo, solve: bool = True) -> float:
    """Put the biped at (θ0, dθ/dt = ω0) with O = (0, H) at rest, the support foot at S pre-loaded.

    The foot's penetration is solved (brentq) so that the foot centre's vertical acceleration
    under the servo's first control is zero: the soft contact then starts in equilibrium at the
    normal force the servo needs (no impact transient). Velocities: O and the foot at rest, the
    support hip turning at −ω0 (the leg's absolute angle is constant), the swing leg likewise.

    Returns:
        The penetration (m).

    Raises:
        ModelError: no pre-load in [0, 0.2 H] puts the foot in equilibrium.
    """
    if not solve:
        _set_pose(model, data, params, theta0, omega0, 0.0, servo)
        return 0.0

    def residual(pen: float) -> float:
        _set_pose(model, data, params, theta0, omega0, pen, servo)
        return _foot_normal_acc(model, data, servo)

    hi = 0.2 * params.H  # m; generous so that soft (default) contacts can be measured too
    lo_val, hi_val = residual(0.0), residual(hi)
    if not (lo_val < 0.0 < hi_val) and not (lo_val > 0.0 > hi_val):
        raise ModelError(
            f"no foot pre-load in [0, {hi} m] balances the contact "
            f"(foot acc {lo_val:.3g}, {hi_val:.3g} m/s^2)")
    pen = brentq(residual, 0.0, hi, xtol=1e-15, rtol=1e-14, maxiter=200)
    _set_pose(model, data, params, theta0, omega0, pen, servo)
    return float(pen)


def _check_finite(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    bad = [name for name, w in mujoco.mjtWarning.__members__.items()
           if name != "mjNWARNING" and data.warning[w].number > 0]
    if bad or not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
        raise SimulationDivergedError(
            f"MuJoCo diverged at t={data.time:.6f} s (warnings {bad}, "
            f"qpos finite={bool(np.all(np.isfinite(data.qpos)))}): check the timestep and contact settings")


def run(model: mujoco.MjModel, data: mujoco.MjData, servo: StandingServo, duration: float,
        stop_after_liftoff: float = 2e-3) -> Trajectory:
    """Step the servo-controlled biped from its current state for ``duration`` seconds.

    The run stops ``stop_after_liftoff`` seconds after lift-off (the servo has no meaning
    without support).

    Raises:
        SimulationDivergedError: NaN/Inf or a MuJoCo warning, or a singular servo solve.
    """
    n = int(round(duration / model.opt.timestep))
    foot = model.geom("foot1").id
    radius = float(model.geom_size[foot][0])
    mu = float(model.geom_friction[foot][0])
    iy, iz, ith = (qpos_index(model, n_) for n_ in ("body_y", "body_z", "theta"))
    site = model.site("foot1").id
    out = np.full((n + 1, 9), np.nan)
    liftoff_k = None
    k_end = n
    vel = np.zeros(6)
    for k in range(n + 1):
        mujoco.mj_step1(model, data)
        t = data.time
        state = (t, data.qpos[ith], data.qvel[ith], data.qpos[iy], data.qpos[iz],
                 data.site_xpos[site][2] - radius)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, site, vel, 0)
        servo.control(model, data)
        mujoco.mj_step2(model, data)
        _check_finite(model, data)
        f_y, f_z = support_force(model, data, foot)
        out[k] = (*state, vel[4], f_y, f_z)
        if liftoff_k is None and f_z <= 0.0:
            liftoff_k = k
            k_end = min(n, k + int(round(stop_after_liftoff / model.opt.timestep)))
        if k >= k_end:
            break
    out = out[:k + 1]
    t = out[:, 0]
    force = out[:, 7:9]
    liftoff = _crossing(t, force[:, 1])
    slip = _crossing(t, (1.0 - SLIP_MARGIN) * mu * force[:, 1] - np.abs(force[:, 0]))
    if liftoff is not None and slip is not None and slip >= liftoff:
        slip = None  # the zero of F_Z itself is not a slip
    separated = bool(liftoff_k is not None and np.any(out[liftoff_k:, 5] > 0.0))
    m = len(t)
    return Trajectory(t=t, theta=out[:, 1], omega=out[:, 2], force=force, hip=out[:, 3:5],
                      foot_gap=out[:, 5], foot_speed=out[:, 6],
                      hip_ff=np.asarray(servo.u_ff[-m:]), hip_total=np.asarray(servo.u_total[-m:]),
                      liftoff_time=liftoff, slip_time=slip, separated=separated)
