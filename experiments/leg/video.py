"""The video of ``legval friction --video``: the leg holds at the optimum, just past it the foot slips."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from legval.experiments.common.video import VideoInfo, finish, speed_text
from legval.experiments.leg.cases import fig2_leg
from legval.models.leg import bind
from legval.sim.render import Arrow, FrictionCone, Overlay, VideoRecorder, frame_camera
from legval.theory import validate
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import LegParams

#: arrow length of the largest force drawn (m)
ARROW_LENGTH = 0.12
#: foot displacement (m) after which the slip phase of the leg video stops, and its longest sim time (s)
SLIP_SHOWN = 0.03
SLIP_TIME = 0.2



# --------------------------------------------------------------------------------------------
# The two-link leg (Bolotnik & Kumakshev): the optimum holds, just past it the foot slips
# --------------------------------------------------------------------------------------------

@validate.self_checked(path=validate.OutFile("leg.mp4"),
                       params=validate.Optional(validate.Instance(LegParams)), x=validate.Real(unit="m"),
                       gamma=validate.Sign("knee bend"), overshoot=validate.Real(),
                       hold=validate.Real(unit="s"),
                       width=validate.Count(640), height=validate.Count(480), fps=validate.Real(),
                       speed=validate.Real(), slip_speed=validate.Real(unit="m/s"))
def leg_video(path: str | Path, params: LegParams | None = None, x: float = 0.05, gamma: int = 1, *,
              overshoot: float = 1.03, hold: float = 1.0, width: int = 640, height: int = 480,
              fps: float = 30.0, speed: float = 0.5, slip_speed: float = 0.05) -> VideoInfo:
    """The leg pressing on the plane at the optimum (M1*, M2*), then with torques just past it.

    Phase 1 applies the optimal torques of Problem 2.1 from an exact static start (the contact
    pre-loaded to the rigid N*); the foot holds with F = F*. Phase 2 moves the free torque
    along the active constraint until the rigid ratio F/(μN) of (1.20) is ``overshoot``
    (``legval.sim.static.torques_on_path``): the force leaves the friction cone and the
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
    from legval.controllers.constant import ConstantTorques
    from legval.models.leg import build, static_pose
    from legval.sim.static import contact_force_paper, held_optimum, preload, torques_on_path
    from legval.theory.static_force import contact_force

    p = fig2_leg() if params is None else params
    if not overshoot > 1:
        raise InvalidParameterError(f"leg_video: overshoot F/(mu N) must be > 1; got {overshoot}")
    held = held_optimum(p, x, gamma)
    F_star, N_star = float(held.optimum.F), float(held.optimum.N)
    phases = [("optimum M1*, M2*", float(held.M1), float(held.M2))]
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
        spd = speed if k == 0 else slip_speed
        rec.new_segment(model, speed=spd)
        _, _, p0 = contact_force_paper(model, data)
        t0 = data.time
        header = (f"Bolotnik & Kumakshev leg: x = {x:g} m, gamma = {gamma:+d}, mu = {p.mu:g}, h = {p.h:g} m",
                  f"theory: F* = {F_star:.4g} N, N* = {N_star:.4g} N, regime {held.optimum.regime[()].name}",
                  f"{label}: M1 = {M1:.4g} N m, M2 = {M2:.4g} N m", speed_text(spd))

        def overlay(d: mujoco.MjData, model=model, p0=p0, t0=t0, header=header) -> Overlay:
            return _leg_overlay(model, d, p, scale, p0, d.time - t0, header)

        rec.capture(data, overlay)
        duration = hold if k == 0 else min(hold, SLIP_TIME)
        while data.time - t0 < duration - 1e-12:
            torques.control(model, data)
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
    return finish(rec, path, fps, sim_time, "; ".join(lines), tuple(numbers))


def _leg_recorder(model: mujoco.MjModel, data: mujoco.MjData, p: LegParams, scale: float,
                  width: int, height: int, fps: float, speed: float) -> VideoRecorder:
    mujoco.mj_forward(model, data)
    frame = bind(model).plane_frame
    rot, o1 = data.xmat[frame].reshape(3, 3), data.xpos[frame]
    reach = p.l1 + p.l2
    # keep the hip, the plane under the reachable feet and the arrows' room in view
    pts = [o1 + rot @ np.array([0.0, s * reach, -p.h]) for s in (-0.7, 0.7)]
    pts += [o1 + rot @ np.array([0.0, 0.0, 0.05]), o1 + rot @ np.array([0.0, 0.0, -p.h - 0.03])]
    cam = frame_camera(model, data.qpos.copy(), aspect=width / height, points=np.array(pts), margin=1.15)
    return VideoRecorder(model, width, height, fps=fps, speed=speed, camera=cam)


def _leg_overlay(model: mujoco.MjModel, d: mujoco.MjData, p: LegParams, scale: float, p0: np.ndarray,
                 t: float, header: tuple[str, ...]) -> Overlay:
    from legval.sim.static import contact_force_paper

    F, N, pc = contact_force_paper(model, d)
    frame = bind(model).plane_frame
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
