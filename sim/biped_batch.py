"""The servo-controlled biped batched over K independent ``MjData``, one vectorized controller per step.

:class:`legval.controllers.servo.StandingServo` evaluates, per robot and step, the feedforward of (1.7)
(theory.standing at the measured θ, θ'), the swing-leg PD, and the Cartesian stabilization of the
hip point O solved from MuJoCo's constrained response (two extra acceleration-stage evaluations per
step). :func:`run_batch` runs K robots (same model, different initial states) and evaluates that
controller for all K at once with numpy:

* feedforward and swing PD: the same formulas as ``StandingServo``, vectorized over K;
* hip-point feedback: the support actuators u must give Ö = −kp·ΔO − kd·Ȯ. MuJoCo's response is
  affine in u, Ö = a(state) + R(state)·u, so u = u_prev + R⁻¹(target − Ö_prev) uses the
  acceleration Ö_prev that the previous step actually produced under u_prev (read from
  ``qacc`` after ``mj_step2``), instead of two extra evaluations at the current state; the 2×2
  response R is re-measured every ``response_every`` steps (three acceleration-stage evaluations,
  as in ``StandingServo``). The price is a one-step (dt) lag in a: on the same starts the body
  angle agrees with ``StandingServo`` to ~1e-8 rad, the support force trails it by about one step
  (2e-5 relative at θ'0 = 0.3 rad/s), lift-off within one step (tests/sim/test_biped_batch.py).

The ground force on the support foot is read from ``qfrc_constraint`` of the root slides
body_y/body_z: the model's joints are unlimited and only the support foot touches the floor, so
the constraint force on the root translation equals that contact force in world axes (N).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from legval.controllers.servo import StandingServo
from legval.controllers.servo_batch import BatchServo
from legval.sim.biped import crossing_time, initial_state
from legval.theory import standing, validate
from legval.theory.errors import InvalidParameterError, SimulationDivergedError


@validate.record
@dataclass(frozen=True)
class BatchTrajectory:
    """K servo runs sampled every step (SI).

    Attributes:
        t: time (s), shape (n,). theta, omega: body angle (rad) and rate (rad/s), shape (K, n).
        force: ground force on the support foot (F_Y, F_Z) (N), shape (K, n, 2).
        hip: hip point O displacement from (0, H) (m), shape (K, n, 2).
        hip_ff, hip_total: feedforward and total support-hip ctrl (N·m), shape (K, n).
        ctrl: every actuator's ctrl at each step, shape (K, n, nu) (to replay the run open-loop).
        liftoff_time: per robot, the first time F_Z reaches 0 (s, interpolated) or None.
        steps: robot-steps integrated (K·n).
    """

    t: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    force: np.ndarray
    hip: np.ndarray
    hip_ff: np.ndarray
    hip_total: np.ndarray
    ctrl: np.ndarray
    liftoff_time: list[float | None]
    steps: int


def _response(model: mujoco.MjModel, data: mujoco.MjData, sup: np.ndarray,
              rows: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """(Ö under the current ctrl (2,), 2×2 response d(Ö)/du to the support actuators) at the current state."""
    mujoco.mj_forwardSkip(model, data, mujoco.mjtStage.mjSTAGE_VEL, 1)
    a0 = data.qacc[rows].copy()
    R = np.empty((2, 2))
    for col, act in enumerate(sup):
        data.ctrl[act] += 1.0
        mujoco.mj_forwardSkip(model, data, mujoco.mjtStage.mjSTAGE_VEL, 1)
        R[:, col] = data.qacc[rows] - a0
        data.ctrl[act] -= 1.0
    return a0, R


@validate.self_checked
def start_batch(model: mujoco.MjModel, params: standing.BipedParams, theta0: Sequence[float],
                omega0: Sequence[float], servo: StandingServo) -> list[mujoco.MjData]:
    """K MjData at the pre-loaded starts of :func:`legval.sim.biped.initial_state`."""
    theta0 = validate.reals("theta0", theta0, ndim=1, min_size=1, unit="rad")
    omega0 = validate.reals("omega0", omega0, ndim=1, min_size=1, unit="rad/s")
    if len(theta0) != len(omega0) or len(theta0) == 0:
        raise InvalidParameterError(f"theta0 and omega0 must be non-empty and equally long; got "
                                    f"{len(theta0)} and {len(omega0)}")
    datas = []
    for th, w in zip(theta0, omega0, strict=True):
        d = mujoco.MjData(model)
        initial_state(model, d, params, float(th), float(w), servo)
        datas.append(d)
    servo.reset()
    return datas


@validate.self_checked
def run_batch(model: mujoco.MjModel, datas: Sequence[mujoco.MjData], ctrl: BatchServo, duration: float,
              response_every: int = 100, stop_after_liftoff: float = 2e-3) -> BatchTrajectory:
    """Step K robots for ``duration`` s under the batched servo (see the module docstring).

    A robot whose support force F_Z reaches 0 is stepped ``stop_after_liftoff`` s more (as in
    :func:`legval.sim.biped.run`) and then left alone; its later samples are NaN.

    Raises:
        InvalidParameterError: duration ≤ 0, response_every < 1.
        SimulationDivergedError: a non-finite state, or a singular response (no support contact).
    """
    if not (isinstance(datas, Sequence) and len(datas) >= 1
            and all(isinstance(d, mujoco.MjData) for d in datas)):
        raise InvalidParameterError(f"datas must be a non-empty sequence of MjData; got "
                                    f"{validate.typed(datas)}")
    K = len(datas)
    # the same checks as sim.biped.simulate_standing: a finite duration > 0 whose K records (theta,
    # omega, F, hip, u_ff, u: 10 floats, U: nu floats per robot and step) fit in the record budget
    n = validate.steps("duration", duration, model.opt.timestep, K * 8 * (10 + model.nu)) + 1
    response_every = validate.count("response_every", response_every, lo=1)
    stop_after_liftoff = validate.real("stop_after_liftoff", stop_after_liftoff, lo=0.0, unit="s")
    rows = [ctrl.dof["body_y"], ctrl.dof["body_z"]]
    if rows[1] != rows[0] + 1:
        raise InvalidParameterError("run_batch expects the root slides body_y, body_z as adjacent dofs")
    root = slice(rows[0], rows[0] + 2)
    nq, nv = model.nq, model.nv
    # one mj_getState per robot after each step gathers (qpos, qvel, qacc_warmstart): the next
    # state and the acceleration the step produced (MuJoCo copies qacc into the warm start)
    spec = mujoco.mjtState.mjSTATE_QPOS | mujoco.mjtState.mjSTATE_QVEL | mujoco.mjtState.mjSTATE_WARMSTART
    S = np.empty((K, mujoco.mj_stateSize(model, spec)))
    get_state, step1, step2 = mujoco.mj_getState, mujoco.mj_step1, mujoco.mj_step2
    for i, d in enumerate(datas):
        get_state(model, d, S[i], spec)
    B = np.empty((K, nv))
    Fc = np.empty((K, 2))
    # numpy views of MjData fields, made once (each attribute access builds a new view)
    ctrls = [d.ctrl for d in datas]
    bias = [d.qfrc_bias for d in datas]
    gcomp = [d.qfrc_gravcomp for d in datas]
    qcon = [d.qfrc_constraint[root] for d in datas]
    t = datas[0].time + model.opt.timestep * np.arange(n)
    theta, omega = np.empty((K, n)), np.empty((K, n))
    force, hip = np.empty((K, n, 2)), np.empty((K, n, 2))
    u_ff_log, u_log = np.empty((K, n)), np.empty((K, n))
    U_log = np.empty((K, n, model.nu))
    R_inv = np.empty((K, 2, 2))
    u_prev = None
    U = np.zeros((K, model.nu))
    for a in (theta, omega, force, hip, u_ff_log, u_log, U_log):
        a.fill(np.nan)
    lift_k = np.full(K, -1)
    n_stop = int(round(stop_after_liftoff / model.opt.timestep))
    live = list(range(K))
    for k in range(n):
        live = [i for i in live if lift_k[i] < 0 or k <= lift_k[i] + n_stop]
        if not live:
            break
        for i in live:
            d = datas[i]
            step1(model, d)
            np.subtract(bias[i], gcomp[i], out=B[i])
        Q, V, acc_prev = S[:, :nq], S[:, nq:nq + nv], S[:, nq + nv:][:, root]
        ff = ctrl.feedforward(Q, V)
        sw = ctrl.swing_ctrl(Q, V, B)
        target = ctrl.target(Q, V)
        if k % response_every == 0 or u_prev is None:
            for i in live:
                d = datas[i]
                d.ctrl[ctrl.swing] = sw[i]
                d.ctrl[ctrl.sup] = ff[i] if u_prev is None else u_prev[i]
                try:
                    a0, R = _response(model, d, ctrl.sup, rows)
                    R_inv[i] = np.linalg.inv(R)
                except np.linalg.LinAlgError as exc:
                    raise SimulationDivergedError(
                        f"batched servo: singular hip-point response of robot {i} at t={d.time:.6f} s "
                        "(the support foot has no contact?)") from exc
                if u_prev is None:  # first step: the exact solve of StandingServo
                    U[i, ctrl.sup] = ff[i] + R_inv[i] @ (target[i] - a0)
        if u_prev is None:
            u = U[:, ctrl.sup].copy()
        else:
            u = u_prev + np.einsum("kij,kj->ki", R_inv, target - acc_prev)
        U[:, ctrl.swing], U[:, ctrl.sup] = sw, u
        # log the state of this step before the step (Q, V are views of S, refreshed below)
        theta[live, k], omega[live, k] = Q[live, ctrl.q["theta"]], V[live, ctrl.dof["theta"]]
        hip[live, k] = Q[live][:, [ctrl.q["body_y"], ctrl.q["body_z"]]]
        u_ff_log[live, k], u_log[live, k] = ff[live, 0], u[live, 0]
        U_log[live, k] = U[live]
        for i in live:
            d = datas[i]
            ctrls[i][:] = U[i]
            step2(model, d)
            Fc[i] = qcon[i]
            get_state(model, d, S[i], spec)
        force[live, k] = Fc[live]
        lift_k[(lift_k < 0) & (Fc[:, 1] <= 0)] = k
        u_prev = u
        if not np.all(np.isfinite(S[live])):
            bad = int(np.flatnonzero(~np.isfinite(S).all(axis=1))[0])
            raise SimulationDivergedError(f"batched servo: robot {bad} diverged at t={t[k]:.6f} s")
    lift = [crossing_time(t, np.nan_to_num(force[i, :, 1], nan=-1.0)) if lift_k[i] >= 0 else None
            for i in range(K)]
    return BatchTrajectory(t=t, theta=theta, omega=omega, force=force, hip=hip, hip_ff=u_ff_log,
                           hip_total=u_log, ctrl=U_log, liftoff_time=lift,
                           steps=int(np.isfinite(theta).sum()))
