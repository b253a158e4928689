"""The videos of ``legval standing --video`` (balancing, then lifting off) and ``legval walking --video``
(walking in place, the support leg highlighted)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from legval.experiments.biped.cases import small_a_biped
from legval.experiments.common.video import VideoInfo, finish, speed_text
from legval.sim.render import Arrow, Overlay, VideoRecorder, frame_camera

# --------------------------------------------------------------------------------------------
# The biped on one leg (Beletsky & Golubitskaya): balancing, then lifting off
# --------------------------------------------------------------------------------------------

def standing_video(path: str | Path, *, width: int = 640, height: int = 480, fps: float = 30.0,
                   speed: float = 0.5, liftoff_speed: float = 0.1, balance: float = 0.6,
                   amplitude: float = 0.2) -> VideoInfo:
    """The biped balancing on leg 1 under the servo (1.7), then a start that lifts off.

    Phase 1: the small type-а biped started ``amplitude`` rad below its lower equilibrium θ₁°
    oscillates for ``balance`` s. Phase 2: the same biped with μ = 500 (so the foot does not
    slip first) started at θ = −π/2 with θ' = 0.5 (τ units) leaves the R_z > 0 region; the
    episode ends at the simulated lift-off, shown against the first zero of R_z of the theory
    (``legval.theory.standing.liftoff``) and held for a second. On screen: the support foot
    highlighted, the ground force on it (arrow, R_y and R_z in units of Mg) and θ, θ', R_z of
    the sim beside R_z of the theory at the measured state. Runs as
    :func:`legval.sim.envs.standing` under its baseline, i.e. as ``simulate_standing``.
    """
    from legval.sim import envs
    from legval.sim.biped import lower_equilibrium, predicted_forces
    from legval.theory import standing as st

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

        def overlay(dd: mujoco.MjData, p=p, task=env.task, label=label, mg=mg, scale=scale, m=m,
                    spd=spd) -> Overlay:
            return _biped_overlay(m, dd, p, task.contact_forces / mg, scale, label, spd)

        # no frame at the reset: the contact force is read after a step (at the reset it is 0,
        # while the pre-loaded contact carries the static load from the first step on)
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
    return finish(rec, path, fps, sim_time, "; ".join(lines), tuple(numbers))


def _stamp(frame: np.ndarray, line: str) -> np.ndarray:
    from legval.sim.render import draw_text

    return draw_text(frame, [line], top=frame.shape[0] // 2)


def _biped_recorder(env: Any, p: Any, scale: float, width: int, height: int, fps: float,
                    speed: float) -> VideoRecorder:
    m, d = env.physics.model.ptr, env.physics.data.ptr
    mujoco.mj_forward(m, d)
    pts = np.array([[0.0, -1.5 * p.d - 0.05, 0.0], [0.0, 1.5 * p.d + 0.05, 0.0],
                    [0.0, 0.0, p.H + 1.3 * p.rho], [0.0, p.d, scale * 1.3]])
    cam = frame_camera(m, d.qpos.copy(), aspect=width / height, points=pts, margin=1.2)
    return VideoRecorder(m, width, height, fps=fps, speed=speed, camera=cam)


def _biped_overlay(m: mujoco.MjModel, d: mujoco.MjData, p: Any, forces_mg: np.ndarray, scale: float,
                   label: str, speed: float) -> Overlay:
    from legval.models.biped import bind
    from legval.sim.biped import predicted_forces

    b = bind(m)
    th, om = float(d.qpos[b.qpos["theta"]]), float(d.qvel[b.dof["theta"]])
    rz_th, ry_th = (float(v) for v in predicted_forces(p, np.array(th), np.array(om)))
    ry, rz = forces_mg[0]
    foot = d.site_xpos[b.foot_site[1]] - np.array([0.0, 0.0, float(m.geom_size[b.foot_geom[1]][0])])
    text = [f"Beletsky & Golubitskaya biped: {label}", f"t = {d.time:.4f} s, theta = {th:.4f} rad, "
            f"theta' = {om:.3f} rad/s", f"sim: R_z = {rz:.4f} Mg, R_y = {ry:+.4f} Mg",
            f"theory (1.8) at this state: R_z = {rz_th:.4f} Mg, R_y = {ry_th:+.4f} Mg", speed_text(speed)]
    arrows = (Arrow(foot, np.array([0.0, ry, rz]) * scale, width=0.004),) if rz > 0 else ()
    return Overlay(text=text, arrows=arrows, highlight=("foot1",))


# --------------------------------------------------------------------------------------------
# Walking in place (§5): the support foot highlighted
# --------------------------------------------------------------------------------------------

def walking_video(path: str | Path, *, kind: str = "1", fraction: float = 0.4, switches: int = 4,
                  width: int = 640, height: int = 480, fps: float = 30.0, speed: float = 0.25) -> VideoInfo:
    """The biped walking in place: support switching at θ = 0 (``legval.controllers.walking``).

    The biped of controllability type ``kind`` (``legval.experiments.biped.walking.TYPE_SETS``, ρ = 0.4 m)
    starts at θ = 0 with θ' at ``fraction`` of the largest switching speed and walks for
    ``switches`` support changes, as :func:`legval.sim.envs.walking` under its baseline (i.e.
    as ``simulate_walking``). On screen: the support foot highlighted, the ground force on
    each loaded foot (arrows, in units of Mg), θ, θ', the switch count, and the measured half
    period (switch to switch) beside the quadrature's step time (``legval.theory.walking.step_time``).
    """
    from legval.experiments.biped.cases import TYPE_SETS, si_params
    from legval.models.biped import bind
    from legval.sim import envs
    from legval.theory import walking as wk

    j, delta, h = TYPE_SETS[kind]
    p = si_params(j, delta, h)
    w0 = fraction * wk.boundary(j, delta, h).omega_switch / p.time_scale
    step = wk.step_time(j, delta, h, w0 * p.time_scale, unilateral=False) * p.time_scale
    env = envs.walking(p, w0, time_limit=(switches + 0.5) * step)
    policy = envs.walking_baseline(env)
    m, d = env.physics.model.ptr, env.physics.data.ptr
    ids = bind(m)
    ts = env.reset()
    mg, scale = p.M * p.g, 0.4 * p.H  # N; m per Mg
    # frame the biped itself (feet at ±d, the body up to H + ρ) and the force arrows, not the plane
    pts = np.array([[0.0, -p.d - 0.05, 0.0], [0.0, p.d + 0.05, 0.0],
                    [0.0, 0.0, p.H + 1.1 * p.rho], [0.0, 0.0, 1.1 * scale]])
    mujoco.mj_forward(m, d)
    cam = frame_camera(m, d.qpos.copy(), aspect=width / height, points=pts, margin=1.08)
    rec = VideoRecorder(m, width, height, fps=fps, speed=speed, camera=cam)
    task = env.task

    def overlay(dd: mujoco.MjData) -> Overlay:
        ctrl = task.controller
        th, om = float(dd.qpos[2]), float(dd.qvel[2])
        sw = ctrl.switch_times
        half = f"{sw[-1] - sw[-2]:.4f} s" if len(sw) >= 2 else "-"
        text = [f"Beletsky & Golubitskaya: walking in place, type {kind}°, support leg {ctrl.support} "
                "(highlighted)", f"t = {dd.time:.4f} s, theta = {th:+.4f} rad, theta' = {om:+.3f} rad/s",
                f"switches {len(sw)}; last step {half}, quadrature step time {step:.4f} s", speed_text(speed)]
        arrows = []
        for k in (1, 2):
            fy, fz = task.contact_forces[k - 1] / mg
            if fz > 0:
                foot = dd.site_xpos[ids.foot_site[k]] - [0.0, 0.0, float(m.geom_size[ids.foot_geom[k]][0])]
                arrows.append(Arrow(foot, np.array([0.0, fy, fz]) * scale, width=0.006))
        leg = ctrl.support  # the whole support leg is highlighted: its 1 cm foot alone is hard to see
        return Overlay(text=text, arrows=tuple(arrows),
                       highlight=(f"thigh{leg}", f"shank{leg}", f"foot{leg}"))

    while not ts.last():  # the first frame after the first step: the contact forces are read after a step
        ts = env.step(policy(ts))
        rec.capture(d, overlay)
    sw = np.asarray(task.controller.switch_times)
    measured = float(np.mean(np.diff(sw))) if sw.size >= 2 else math.nan
    fell = ts.discount == 0.0
    numbers = ({"switches": float(sw.size), "step_time": measured, "step_time_theory": step,
                "fell": float(fell)},)
    summary = (f"type {kind}: {sw.size} switches, mean step {measured:.5g} s vs quadrature {step:.5g} s"
               + (" (fell)" if fell else ""))
    return finish(rec, path, fps, float(d.time), summary, numbers)


# --------------------------------------------------------------------------------------------
# The spatial walk (§5, last paragraph): walking along NX, the support leg highlighted
# --------------------------------------------------------------------------------------------

def spatial_video(path: str | Path, *, body: str = "1", walk_speed: float = 1.0, switches: int = 4,
                  width: int = 640, height: int = 480, fps: float = 30.0, speed: float = 0.5) -> VideoInfo:
    """The point-mass biped walking along NX (``legval.sim.spatial_walking``).

    The body ``body`` of :data:`legval.experiments.biped.cases.SPATIAL_BODIES` walks ``switches``
    support changes at the asked mean speed ``walk_speed`` (m/s); the video plays at ``speed``
    sim seconds per video second. The camera follows the body from the side and a little behind;
    the support leg is highlighted and the ground force on each loaded foot drawn (units Mg). On
    screen: θ, the hip's X and dX/dt, the switch count, the measured mean speed so far and the
    lateral half period beside the theory's step time.
    """
    from legval.experiments.biped.cases import spatial_body
    from legval.models.biped_3d import bind, build
    from legval.sim.render import render_states
    from legval.sim.spatial_walking import simulate_spatial_walking

    params, omega0 = spatial_body(body)
    r = simulate_spatial_walking(params, omega0, walk_speed, switches)
    model = build(params, r.contact)
    step = 0.5 * r.period_theory
    idx = np.unique(np.searchsorted(r.t, np.arange(r.t[0], r.t[-1], speed / fps)))
    idx = idx[idx < r.t.size]
    vx = np.gradient(r.hip[:, 0], r.t)
    mg, scale = params.M * params.g, 0.3 * params.H      # N; m per Mg
    b = bind(model)
    radius = float(model.geom_size[b.foot_geom[1]][0])
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    cam.trackbodyid = b.torso
    cam.distance, cam.azimuth, cam.elevation = 2.2, -120.0, -15.0

    def overlay(k: int, dd: mujoco.MjData) -> Overlay:
        i = int(idx[k])
        leg = int(r.support[i])
        sw = r.switch_times[r.switch_times <= r.t[i]]
        half = f"{sw[-1] - sw[-2]:.4f} s" if sw.size >= 2 else "-"
        mean = (r.hip[i, 0] - r.hip[0, 0]) / (r.t[i] - r.t[0]) if r.t[i] > r.t[0] else 0.0
        text = [f"Beletsky & Golubitskaya spatial walk: body {body}, {walk_speed:g} m/s asked",
                f"support leg {leg} (highlighted); switches {sw.size}",
                f"t = {r.t[i]:.3f} s, theta = {r.theta[i]:+.4f} rad, X = {r.hip[i, 0]:.3f} m",
                f"dX/dt = {vx[i]:.3f} m/s, mean so far {mean:.3f} m/s",
                f"last half period {half}, theory {step:.4f} s"]
        arrows = []
        for k2 in (1, 2):
            f = r.force[i, k2 - 1] / mg
            if f[2] > 0:
                foot = dd.site_xpos[b.foot_site[k2]] - [0.0, 0.0, radius]
                arrows.append(Arrow(foot, f * scale, width=0.006))
        return Overlay(text=text, arrows=tuple(arrows),
                       highlight=(f"thigh{leg}", f"shank{leg}", f"foot{leg}"))

    frames = render_states(model, r.qpos[idx], overlay, width=width, height=height, camera=cam)
    rec = VideoRecorder(model, width, height, fps=fps, speed=speed)
    rec.frames.extend(frames)
    numbers = ({"switches": float(r.n_switches), "period": r.period, "period_theory": r.period_theory,
                "forward_speed": r.forward_speed, "asked_speed": walk_speed, "fell": float(r.fell)},)
    summary = (f"body {body} at {walk_speed:g} m/s: {r.n_switches} switches, period {r.period:.5g} s vs "
               f"theory {r.period_theory:.5g} s, mean speed {r.forward_speed:.4g} m/s"
               + (" (fell)" if r.fell else ""))
    return finish(rec, path, fps, float(r.t[-1]), summary, numbers)
