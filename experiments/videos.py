"""Videos of the experiments (``--video PATH`` on the experiment commands).

Each ``*_video`` function simulates one representative case with the owners' public models,
controllers and read-outs and renders it headless with :mod:`sim.render`; it computes no
comparison of its own (the numbers on screen are the theory's and the simulation's, side by
side). An experiment command gets the option with two lines::

    from sim.render import add_video_argument       # in configure(parser)
    add_video_argument(parser)
    from experiments.videos import write_from_args  # at the end of run_cli(args)
    write_from_args("friction", args)               # no-op unless --video PATH was given
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from sim.render import Arrow, FrictionCone, Overlay, VideoRecorder, frame_camera, video_options
from theory.errors import InvalidParameterError, LegvalError
from theory.static_force import LegParams, max_friction

#: arrow length of the largest force drawn (m)
ARROW_LENGTH = 0.12
#: foot displacement (m) after which the slip phase of the leg video stops, and its longest sim time (s)
SLIP_SHOWN = 0.03
SLIP_TIME = 0.2


@dataclass(frozen=True)
class VideoInfo:
    """What a video shows: its file, frames, sim time covered and playback settings."""

    path: Path
    frames: int
    sim_time: float  # s
    fps: float
    summary: str
    numbers: tuple[dict[str, float], ...] = ()  # per phase: what the sim measured at its end


# --------------------------------------------------------------------------------------------
# The two-link leg (Bolotnik & Kumakshev): the optimum holds, just past it the foot slips
# --------------------------------------------------------------------------------------------

def fig2_leg() -> LegParams:
    """The Fig. 2 leg with l2 = 0.17 m (i = 3): massless, μ = 0.2, h = 0.24 m, M⁰ = (43, 8.6) N·m."""
    return LegParams.uniform_rods(l1=0.15, l2=0.17, m1=0.0, m2=0.0, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)


def leg_video(path: str | Path, params: LegParams | None = None, x: float = 0.05, gamma: int = 1, *,
              overshoot: float = 1.03, hold: float = 1.0, width: int = 640, height: int = 480,
              fps: float = 30.0, speed: float = 0.5, slip_speed: float = 0.05) -> VideoInfo:
    """The leg pressing on the plane at the optimum (M1*, M2*), then with torques just past it.

    Phase 1 applies the optimal torques of Problem 2.1 from an exact static start (the contact
    pre-loaded to the rigid N*); the foot holds with F = F*. Phase 2 moves the free torque
    along the active constraint until the rigid ratio F/(μN) of (1.20) is ``overshoot``
    (``experiments.friction.torques_on_path``): the force leaves the friction cone and the
    foot slides. On screen: the contact force (arrow, plane on foot), the friction cone
    (half-angle arctan μ about the plane normal), F*, N*, the simulated F, N, F/(μN) and the
    foot's displacement along the plane. Phase 2 ends when the foot has slid ``SLIP_SHOWN``, or
    after ``SLIP_TIME`` (a light leg under unbalanced torques slides off within ~0.1 s), and
    plays in slow motion (``slip_speed``).

    Args:
        path: MP4 file to write. params: the leg (default :func:`fig2_leg`). x: foot position
            (m). gamma: knee bend ±1. overshoot: F/(μN) of phase 2 (> 1). hold: sim time per
            phase (s). width, height: px. fps: playback rate. speed: sim s per video s of
            phase 1; slip_speed: the same for phase 2.
    """
    from controllers.constant import ConstantTorques
    from experiments.friction import torques_on_path
    from models.leg import build, static_pose
    from sim.static import contact_force_paper, preload
    from theory.static_force import contact_force

    p = fig2_leg() if params is None else params
    if not overshoot > 1:
        raise InvalidParameterError(f"leg_video: overshoot F/(mu N) must be > 1; got {overshoot}")
    opt = max_friction(p, x, gamma)
    F_star, N_star = float(opt.F), float(opt.N)
    phases = [("optimum M1*, M2*", float(opt.M1), float(opt.M2))]
    try:
        phases.append((f"past the optimum: rigid F/(mu N) = {overshoot:g}",
                       *torques_on_path(p, x, gamma, overshoot)))
    except InvalidParameterError:
        pass  # box vertex without an edge into the cone: only the optimum is shown
    rec: VideoRecorder | None = None
    sim_time = 0.0
    scale = ARROW_LENGTH / max(math.hypot(F_star, N_star), 1e-9)  # m/N
    lines: list[str] = []
    numbers: list[dict[str, float]] = []
    for k, (label, M1, M2) in enumerate(phases):
        torques = ConstantTorques(M1, M2)
        pose = static_pose(p, x, gamma)
        model = build(p, x, gamma)
        data = mujoco.MjData(model)
        _, N_rig = (float(v) for v in contact_force(p, x, gamma, M1, M2))
        preload(model, data, p, pose, torques, N_rig)
        if rec is None:
            rec = _leg_recorder(model, data, p, scale, width, height, fps, speed)
        rec.new_segment(model, speed=speed if k == 0 else slip_speed)
        _, _, p0 = contact_force_paper(model, data)
        t0 = data.time
        header = (f"Bolotnik & Kumakshev leg: x = {x:g} m, gamma = {gamma:+d}, mu = {p.mu:g}, h = {p.h:g} m",
                  f"theory: F* = {F_star:.4g} N, N* = {N_star:.4g} N, regime {opt.regime[()].name}",
                  f"{label}: M1 = {M1:.4g} N m, M2 = {M2:.4g} N m")

        def overlay(d: mujoco.MjData, model=model, p0=p0, t0=t0, header=header) -> Overlay:
            return _leg_overlay(model, d, p, scale, p0, d.time - t0, header)

        rec.capture(data, overlay)
        duration = hold if k == 0 else min(hold, SLIP_TIME)
        while data.time - t0 < duration - 1e-12:
            torques.apply(model, data)
            mujoco.mj_step(model, data)
            if not np.all(np.isfinite(data.qpos)):
                break
            rec.capture(data, overlay)
            _, N, pc = contact_force_paper(model, data)
            if N > 0 and abs(pc[0] - p0[0]) >= SLIP_SHOWN:
                rec.new_segment()  # show the last state
                rec.capture(data, overlay)
                break
        sim_time += data.time - t0
        F, N, pc = contact_force_paper(model, data)
        moved = f"foot moved {1e3 * (pc[0] - p0[0]):.3g} mm" if N > 0 else "foot lost contact"
        lines.append(f"{label}: after {data.time - t0:.3g} s F = {F:.5g} N, N = {N:.5g} N, {moved}")
        numbers.append({"t": data.time - t0, "F": F, "N": N, "F_star": F_star, "N_star": N_star,
                        "displacement": float(pc[0] - p0[0]) if N > 0 else math.nan, "M1": M1, "M2": M2})
    return _finish(rec, path, fps, sim_time, "; ".join(lines), tuple(numbers))


def _leg_recorder(model: mujoco.MjModel, data: mujoco.MjData, p: LegParams, scale: float,
                  width: int, height: int, fps: float, speed: float) -> VideoRecorder:
    mujoco.mj_forward(model, data)
    frame = model.body("plane_frame").id
    rot, o1 = data.xmat[frame].reshape(3, 3), data.xpos[frame]
    reach = p.l1 + p.l2
    # keep the hip, the plane under the reachable feet and the arrows' room in view
    pts = [o1 + rot @ np.array([0.0, s * reach, -p.h]) for s in (-0.7, 0.7)]
    pts += [o1 + rot @ np.array([0.0, 0.0, 0.05]), o1 + rot @ np.array([0.0, 0.0, -p.h - 0.03])]
    cam = frame_camera(model, data.qpos.copy(), aspect=width / height, points=np.array(pts), margin=1.15)
    return VideoRecorder(model, width, height, fps=fps, speed=speed, camera=cam)


def _leg_overlay(model: mujoco.MjModel, d: mujoco.MjData, p: LegParams, scale: float, p0: np.ndarray,
                 t: float, header: tuple[str, ...]) -> Overlay:
    from sim.static import contact_force_paper

    F, N, pc = contact_force_paper(model, d)
    frame = model.body("plane_frame").id
    rot, o1 = d.xmat[frame].reshape(3, 3), d.xpos[frame]
    text = [*header, f"t = {t:.3f} s   sim: F = {F:.4g} N, N = {N:.4g} N",
            f"F/(mu N) = {F / (p.mu * N):.4f}" if N > 0 else "no contact",
            f"foot displacement along the plane: {1e3 * (pc[0] - p0[0]):+.3f} mm" if N > 0 else ""]
    if not N > 0:
        return Overlay(text=text)
    apex = o1 + rot @ np.array([0.0, pc[0], pc[1]])
    normal, tangent = rot @ np.array([0.0, 0.0, 1.0]), rot @ np.array([0.0, 1.0, 0.0])
    force = rot @ np.array([0.0, F, N])  # plane on foot, world (N)
    return Overlay(text=text, arrows=(Arrow(apex, force * scale, width=0.005),),
                   cones=(FrictionCone(apex, normal, tangent, p.mu, length=1.1 * ARROW_LENGTH),),
                   highlight=("foot",))


def _finish(rec: VideoRecorder | None, path: str | Path, fps: float, sim_time: float,
            summary: str, numbers: tuple[dict[str, float], ...]) -> VideoInfo:
    if rec is None or not rec.frames:
        raise InvalidParameterError("video: the run produced no frame")
    n = len(rec.frames)
    return VideoInfo(path=rec.write(path), frames=n, sim_time=sim_time, fps=fps, summary=summary,
                     numbers=numbers)


# --------------------------------------------------------------------------------------------
# The biped on one leg (Beletsky & Golubitskaya): balancing, then lifting off
# --------------------------------------------------------------------------------------------

def small_a_biped(mu: float = 10.0) -> Any:
    """Portrait а (r < j, δ < 1), small: M = 10 kg, ρ = 0.125 m, J_C = 0.15625 kg m², d = 0.03125 m,
    H = 0.1875 m; the lower equilibrium's period is 0.51 s."""
    from theory.standing import BipedParams

    return BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875, mu=mu)


def standing_video(path: str | Path, *, width: int = 640, height: int = 480, fps: float = 30.0,
                   speed: float = 0.5, liftoff_speed: float = 0.1, balance: float = 0.6,
                   amplitude: float = 0.2) -> VideoInfo:
    """The biped balancing on leg 1 under the servo (1.7), then a start that lifts off.

    Phase 1: the small type-а biped started ``amplitude`` rad below its lower equilibrium θ₁°
    oscillates for ``balance`` s. Phase 2: the same biped with μ = 500 (so the foot does not
    slip first) started at θ = −π/2 with θ' = 0.5 (τ units) leaves the R_z > 0 region; the
    episode ends at the simulated lift-off, shown against the first zero of R_z of the theory
    (``theory.standing.liftoff``) and held for a second. On screen: the support foot
    highlighted, the ground force on it (arrow, R_y and R_z in units of Mg) and θ, θ', R_z of
    the sim beside R_z of the theory at the measured state. Runs as
    :func:`experiments.envs.standing` under its baseline, i.e. as ``simulate_standing``.
    """
    from experiments import envs
    from experiments.standing import lower_equilibrium, predicted_forces
    from theory import standing as st

    p1 = small_a_biped()
    p2 = small_a_biped(mu=500.0)
    j, delta, h = p2.nondimensional()
    lift = st.liftoff(j, delta, h, -math.pi / 2, 0.5).to_si(p2)
    w2 = float(st.to_si(p2, omega=0.5).omega)
    phases = [("balancing about the lower equilibrium", p1, lower_equilibrium(p1) - amplitude, 0.0, balance,
               speed),
              (f"lifting off (theory: R_z = 0 at t = {lift.t:.4f} s)", p2, -math.pi / 2, w2,
               (lift.t or 0.5) + 0.05, liftoff_speed)]
    rec: VideoRecorder | None = None
    numbers: list[dict[str, float]] = []
    lines: list[str] = []
    sim_time = 0.0
    for label, p, th0, w0, duration, spd in phases:
        env = envs.standing(p, th0, w0, time_limit=duration)
        policy = envs.standing_baseline(env)
        m, d = env.physics.model.ptr, env.physics.data.ptr
        ts = env.reset()
        mg = p.M * p.g
        scale = 0.4 * p.H  # m per Mg: the static load is an arrow of 0.4 H
        if rec is None:
            rec = _biped_recorder(env, p, scale, width, height, fps, spd)
        rec.new_segment(m, speed=spd)

        def overlay(dd: mujoco.MjData, p=p, task=env.task, label=label, mg=mg, scale=scale, m=m) -> Overlay:
            return _biped_overlay(m, dd, p, task.contact_forces / mg, scale, label)

        rec.capture(d, overlay)
        t_lift = None
        while not ts.last():
            ts = env.step(policy(ts))
            if ts.last():
                rec.new_segment()  # the final state is always shown
            rec.capture(d, overlay)
            if ts.discount == 0.0:
                t_lift = d.time - m.opt.timestep  # the last step's force was the first N <= 0
        sim_time += d.time
        rz_theory = float(predicted_forces(p, np.array(d.qpos[2]), np.array(d.qvel[2]))[0])
        numbers.append({"t_end": d.time, "liftoff_time": math.nan if t_lift is None else t_lift,
                        "liftoff_theory": math.nan if lift.t is None else lift.t,
                        "Rz_end": float(env.task.contact_forces[0, 1] / mg), "Rz_theory_end": rz_theory})
        lines.append(f"{label}: " + (f"sim lift-off at t = {t_lift:.4f} s" if t_lift is not None
                                     else f"stood {d.time:.3g} s"))
        if t_lift is not None:  # hold the lift-off frame for a second
            last = rec.frames[-1]
            rec.frames.extend(_stamp(last, f"LIFT-OFF: sim t = {t_lift:.4f} s, theory {lift.t:.4f} s")
                              for _ in range(int(fps)))
    return _finish(rec, path, fps, sim_time, "; ".join(lines), tuple(numbers))


def _stamp(frame: np.ndarray, line: str) -> np.ndarray:
    from sim.render import _draw_text

    return _draw_text(frame, [line], top=frame.shape[0] // 2)


def _biped_recorder(env: Any, p: Any, scale: float, width: int, height: int, fps: float,
                    speed: float) -> VideoRecorder:
    m, d = env.physics.model.ptr, env.physics.data.ptr
    mujoco.mj_forward(m, d)
    pts = np.array([[0.0, -1.5 * p.d - 0.05, 0.0], [0.0, 1.5 * p.d + 0.05, 0.0],
                    [0.0, 0.0, p.H + 1.3 * p.rho], [0.0, p.d, scale * 1.3]])
    cam = frame_camera(m, d.qpos.copy(), aspect=width / height, points=pts, margin=1.2)
    return VideoRecorder(m, width, height, fps=fps, speed=speed, camera=cam)


def _biped_overlay(m: mujoco.MjModel, d: mujoco.MjData, p: Any, forces_mg: np.ndarray, scale: float,
                   label: str) -> Overlay:
    from experiments.standing import predicted_forces
    from models.biped import qpos_index

    ith = qpos_index(m, "theta")
    th, om = float(d.qpos[ith]), float(d.qvel[m.jnt_dofadr[m.joint("theta").id]])
    rz_th, ry_th = (float(v) for v in predicted_forces(p, np.array(th), np.array(om)))
    ry, rz = forces_mg[0]
    foot = d.site_xpos[m.site("foot1").id] - np.array([0.0, 0.0, float(m.geom("foot1").size[0])])
    text = [f"Beletsky & Golubitskaya biped: {label}", f"t = {d.time:.4f} s, theta = {th:.4f} rad, "
            f"theta' = {om:.3f} rad/s", f"sim: R_z = {rz:.4f} Mg, R_y = {ry:+.4f} Mg",
            f"theory (1.8) at this state: R_z = {rz_th:.4f} Mg, R_y = {ry_th:+.4f} Mg"]
    arrows = (Arrow(foot, np.array([0.0, ry, rz]) * scale, width=0.004),) if rz > 0 else ()
    return Overlay(text=text, arrows=arrows, highlight=("foot1",))


# --------------------------------------------------------------------------------------------
# Walking in place (§5): the support foot highlighted
# --------------------------------------------------------------------------------------------

def walking_video(path: str | Path, *, kind: str = "4", fraction: float = 0.4, switches: int = 4,
                  width: int = 640, height: int = 480, fps: float = 30.0, speed: float = 0.25) -> VideoInfo:
    """The biped walking in place: support switching at θ = 0 (``controllers.walking``).

    The biped of controllability type ``kind`` (``experiments.walking.TYPE_SETS``, ρ = 0.4 m)
    starts at θ = 0 with θ' at ``fraction`` of the largest switching speed and walks for
    ``switches`` support changes, as :func:`experiments.envs.walking` under its baseline (i.e.
    as ``simulate_walking``). On screen: the support foot highlighted, the ground force on
    each loaded foot (arrows, in units of Mg), θ, θ', the switch count, and the measured half
    period (switch to switch) beside the quadrature's step time (``theory.walking.step_time``).
    """
    from experiments import envs
    from experiments.walking import TYPE_SETS, si_params
    from theory import walking as wk

    j, delta, h = TYPE_SETS[kind]
    p = si_params(j, delta, h)
    w0 = fraction * wk.boundary(j, delta, h).omega_switch / p.time_scale
    step = wk.step_time(j, delta, h, w0 * p.time_scale, unilateral=False) * p.time_scale
    env = envs.walking(p, w0, time_limit=(switches + 0.5) * step)
    policy = envs.walking_baseline(env)
    m, d = env.physics.model.ptr, env.physics.data.ptr
    ts = env.reset()
    mg, scale = p.M * p.g, 0.4 * p.H  # N; m per Mg
    pts = np.array([[0.0, -1.5 * p.d - 0.1, 0.0], [0.0, 1.5 * p.d + 0.1, 0.0],
                    [0.0, 0.0, p.H + 1.3 * p.rho], [0.0, 0.0, 1.3 * scale]])
    mujoco.mj_forward(m, d)
    cam = frame_camera(m, d.qpos.copy(), aspect=width / height, points=pts, margin=1.2)
    rec = VideoRecorder(m, width, height, fps=fps, speed=speed, camera=cam)
    task = env.task

    def overlay(dd: mujoco.MjData) -> Overlay:
        ctrl = task.controller
        th, om = float(dd.qpos[2]), float(dd.qvel[2])
        sw = ctrl.switch_times
        half = f"{sw[-1] - sw[-2]:.4f} s" if len(sw) >= 2 else "-"
        text = [f"Beletsky & Golubitskaya: walking in place, type {kind}, support leg {ctrl.support} "
                "(highlighted)", f"t = {dd.time:.4f} s, theta = {th:+.4f} rad, theta' = {om:+.3f} rad/s",
                f"switches {len(sw)}; last step {half}, quadrature step time {step:.4f} s"]
        arrows = []
        for k in (1, 2):
            fy, fz = task.contact_forces[k - 1] / mg
            if fz > 0:
                foot = dd.site_xpos[m.site(f"foot{k}").id] - [0.0, 0.0, float(m.geom(f"foot{k}").size[0])]
                arrows.append(Arrow(foot, np.array([0.0, fy, fz]) * scale, width=0.006))
        leg = ctrl.support  # the whole support leg is highlighted: its 1 cm foot alone is hard to see
        return Overlay(text=text, arrows=tuple(arrows),
                       highlight=(f"thigh{leg}", f"shank{leg}", f"foot{leg}"))

    rec.capture(d, overlay)
    while not ts.last():
        ts = env.step(policy(ts))
        rec.capture(d, overlay)
    sw = np.asarray(task.controller.switch_times)
    measured = float(np.mean(np.diff(sw))) if sw.size >= 2 else math.nan
    fell = ts.discount == 0.0
    numbers = ({"switches": float(sw.size), "step_time": measured, "step_time_theory": step,
                "fell": float(fell)},)
    summary = (f"type {kind}: {sw.size} switches, mean step {measured:.5g} s vs quadrature {step:.5g} s"
               + (" (fell)" if fell else ""))
    return _finish(rec, path, fps, float(d.time), summary, numbers)


# --------------------------------------------------------------------------------------------
# The command-line hook
# --------------------------------------------------------------------------------------------

#: command name -> video function taking (path, width=, height=, speed=)
VIDEOS: dict[str, Callable[..., VideoInfo]] = {"friction": leg_video, "standing": standing_video,
                                               "walking": walking_video}


def write_from_args(command: str, args: argparse.Namespace) -> VideoInfo | None:
    """Write the command's video if ``--video PATH`` was given (see :func:`sim.render.add_video_argument`).

    Prints one line naming the file (unless ``--quiet``/``--json``). A video that cannot be
    made raises its :class:`~theory.errors.LegvalError` (one line at the CLI).
    """
    opts = video_options(args)
    if opts is None:
        return None
    if command not in VIDEOS:
        raise InvalidParameterError(f"--video: no video for command {command!r}; have {sorted(VIDEOS)}")
    try:
        info = VIDEOS[command](**opts)
    except LegvalError:
        raise
    if not (getattr(args, "quiet", False) or getattr(args, "json", False)):
        print(f"wrote {info.path} ({info.frames} frames at {info.fps:g} fps, {info.sim_time:.3g} s of sim): "
              f"{info.summary}")
    return info
