"""The video of ``legval robot-leg --video``: the robot's own leg holds at its traction limit, just
past it the foot slips."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from legval.experiments.common.video import VideoInfo, finish, speed_text
from legval.sim.render import Arrow, FrictionCone, Overlay, VideoRecorder, frame_camera
from legval.sim.robot_leg import RobotLeg, hold_contact_force, hold_foot_x
from legval.theory.errors import InvalidParameterError

#: arrow length of the largest force drawn (m)
ARROW_LENGTH = 0.15
#: foot displacement (m) after which the slip phase stops, and its longest sim time (s)
SLIP_SHOWN = 0.03
SLIP_TIME = 0.4


def robot_leg_video(path: str | Path, leg: RobotLeg, x: float = 0.0, *, mu: float = 0.6, delta: float = 0.0,
                    h: float | None = None, direction: int = 1, overshoot: float = 1.03, hold: float = 1.0,
                    width: int = 640, height: int = 480, fps: float = 30.0, speed: float = 0.5,
                    slip_speed: float = 0.1) -> VideoInfo:
    """The robot's leg on the plane (legval's contact settings) under the held optimum's torques
    (:meth:`RobotLeg.held_torques`; a site foot as the sphere of :meth:`RobotLeg.as_simulated`),
    then under the torques on the threshold path where the rigid F/(μN) is ``overshoot``: the foot
    holds, then slips. On screen: the plane's force on the foot
    (arrow), the friction cone, F*, the simulated F, N, F/(μN) and the foot's displacement.

    Args:
        path: MP4 file. leg: the robot's leg. x, mu, delta, h, direction: the case. overshoot: F/(μN)
            of the second phase (> 1). hold: sim time per phase (s; the slip phase at most
            ``SLIP_TIME``). width, height: px. fps: playback rate. speed, slip_speed: sim s per
            video s of each phase.
    """
    if not overshoot > 1:
        raise InvalidParameterError(f"robot_leg_video: overshoot F/(mu N) must be > 1; got {overshoot}")
    leg = leg.as_simulated()  # a site foot: the small sphere it is simulated with, and its optimum
    opt = leg.max_friction(x, mu=mu, delta=delta, h=h, direction=direction)
    F_star = float(opt.F)
    phases = [("held optimum (1e-10 inside the cone)",
               leg.held_torques(x, mu, delta, h, direction)),
              (f"past it: rigid F/(mu N) = {overshoot:g}",
               leg.torques_at(x, overshoot, mu, delta, h, direction))]
    scale = ARROW_LENGTH / max(math.hypot(F_star, float(opt.N)), 1e-9)  # m/N
    rec: VideoRecorder | None = None
    sim_time = 0.0
    lines: list[str] = []
    numbers: list[dict[str, float]] = []
    for k, (label, tau) in enumerate(phases):
        start = leg.start_hold(x, *tau, mu=mu, delta=delta, h=h, direction=direction)
        model, data, hb = start.model, start.data, start.hold
        if rec is None:
            foot = data.geom_xpos[hb.foot_geom]
            reach = leg.l1 + leg.l2
            pts = np.array([foot + [s * 0.6 * reach, 0.0, 0.0] for s in (-1, 1)]
                           + [foot + [0.0, 0.0, leg.binding.hip_height + 0.08]])
            cam = frame_camera(model, data.qpos.copy(), aspect=width / height, azimuth=90.0, points=pts,
                               margin=1.2)
            rec = VideoRecorder(model, width, height, fps=fps, speed=speed, camera=cam)
        spd = speed if k == 0 else slip_speed
        rec.new_segment(model, speed=spd)
        x0, t0 = hold_foot_x(data, hb), data.time
        header = (f"{Path(leg.binding.path).name}, foot {leg.binding.foot!r}: x = {x:g} m, mu = {mu:g}, "
                  f"delta = {delta:g} rad",
                  f"theory: F* = {F_star:.4g} N ({opt.regime[()].name}); {label}",
                  f"hip {tau[0]:.4g} N m, knee {tau[1]:.4g} N m (MJCF sign); {speed_text(spd)}")

        def overlay(d: mujoco.MjData, model=model, hb=hb, x0=x0, t0=t0, header=header) -> Overlay:
            F, N, touching = hold_contact_force(model, d, hb)
            text = [*header, f"t = {d.time - t0:.3f} s   sim: F = {F:.4g} N, N = {N:.4g} N",
                    f"F/(mu N) = {F / (mu * N):.4f}" if N > 0 else "no contact",
                    f"foot displacement along x: {1e3 * (hold_foot_x(d, hb) - x0):+.3f} mm"]
            if not (touching and N > 0):
                return Overlay(text=text)
            apex = d.geom_xpos[hb.foot_geom] - np.array([0.0, 0.0, leg.foot_radius])
            return Overlay(text=text, arrows=(Arrow(apex, np.array([F, 0.0, N]) * scale, width=0.005),),
                           cones=(FrictionCone(apex, (0.0, 0.0, 1.0), (1.0, 0.0, 0.0), mu,
                                               length=1.1 * ARROW_LENGTH),),
                           highlight=(hb.foot_geom,))

        rec.capture(data, overlay)
        duration = hold if k == 0 else min(hold, SLIP_TIME)
        while data.time - t0 < duration - 1e-12:
            mujoco.mj_step(model, data)
            if not np.all(np.isfinite(data.qpos)):
                break
            rec.capture(data, overlay)
            if abs(hold_foot_x(data, hb) - x0) >= SLIP_SHOWN:
                rec.new_segment()  # show the last state
                rec.capture(data, overlay)
                break
        sim_time += data.time - t0
        F, N, _ = hold_contact_force(model, data, hb)
        moved = hold_foot_x(data, hb) - x0
        lines.append(f"{label}: after {data.time - t0:.3g} s F = {F:.5g} N, N = {N:.5g} N, foot moved "
                     f"{1e3 * moved:.3g} mm")
        numbers.append({"t": data.time - t0, "F": F, "N": N, "F_star": F_star, "displacement": moved,
                        "hip_torque": tau[0], "knee_torque": tau[1]})
    return finish(rec, path, fps, sim_time, "; ".join(lines), tuple(numbers))
