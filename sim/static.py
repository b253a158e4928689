"""Static runs of the two-link leg: pre-loaded start, constant torques, settle, hold, verdict.

The contact wrench is converted into the paper's frame O1xy in exactly one place,
:func:`contact_force_paper`: F along x (the plane's line ω), N along y (from the plane towards
O1), both the force of the plane on the foot (Bolotnik & Kumakshev 1997, §1).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from dataclasses import dataclass

import mujoco
import numpy as np

from controllers.constant import ConstantTorques
from models.leg import StaticPose, set_penetration
from theory.errors import ModelError, SimulationDivergedError
from theory.static_force import LegParams

#: slip-speed threshold (m/s) of the stick verdict: 1 µm/s. With the chosen contact settings a
#: holding foot creeps < 1e-9 m/s and a slipping one > 1e-3 m/s within the hold window
#: (docs/contact-model.md), so the verdict does not depend on this value within decades.
STICK_SPEED = 1e-6
#: displacement threshold (m) of the stick verdict over the whole run (start to end): 10 µm
STICK_DISPLACEMENT = 1e-5
#: settle time before the hold window (s)
SETTLE_TIME = 0.5
#: hold window (s); gross slip can start 0.25-0.6 s after loading (MUJOCO-NOTES), hence >= 1 s
HOLD_TIME = 1.0


@dataclass(frozen=True)
class StaticRun:
    """Result of one static run (SI units; forces of the plane on the foot in O1xy).

    Attributes:
        F, N: friction and normal force at the end of the run (N).
        F_start, N_start: the same at t = 0 (after the pre-load) (N).
        sticks: the foot held (slip speed ≤ STICK_SPEED and displacement ≤ STICK_DISPLACEMENT).
        slip_speed: |Δx| of the foot over the hold window divided by its length (m/s).
        displacement: x-displacement of the foot from the start to the end of the run (m).
        penetration: the pre-load penetration ε (m). depth_end: penetration at the end (m).
        contact_offset: distance of the t = 0 contact point from the paper's P (m).
        in_contact: the foot touched the plane at the end of the run.
        settle_time, hold_time: s.
    """

    F: float
    N: float
    F_start: float
    N_start: float
    sticks: bool
    slip_speed: float
    displacement: float
    penetration: float
    depth_end: float
    contact_offset: float
    in_contact: bool
    settle_time: float
    hold_time: float


@contextlib.contextmanager
def quiet_mujoco_warnings() -> Iterator[list[str]]:
    """Collect MuJoCo's warning messages instead of printing them (and writing MUJOCO_LOG.TXT).

    Divergence is still detected from ``data.warning`` by every run; this only keeps sweeps that
    probe diverging settings (MuJoCo's defaults) readable. The hook is process-wide: use it
    around a whole sweep, not inside worker threads.
    """
    messages: list[str] = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(messages.append)
    try:
        yield messages
    finally:
        mujoco.set_mju_user_warning(previous)


def _foot_contact(model: mujoco.MjModel, data: mujoco.MjData) -> int | None:
    foot, plane = model.geom("foot").id, model.geom("plane").id
    for i in range(data.ncon):
        c = data.contact[i]
        if {int(c.geom1), int(c.geom2)} == {foot, plane}:
            return i
    return None


def contact_force_paper(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float, np.ndarray]:
    """(F, N, contact point) of the plane on the foot in the paper's frame O1xy.

    ``mj_contactForce`` gives the force of geom1 on geom2 in the contact frame whose rows are
    (normal, tangent1, tangent2) in world coordinates; it is mapped to the world, turned into a
    force *on the foot* (negated when the foot is geom1) and expressed in ``plane_frame``, whose
    y and z axes are the paper's x and y.

    Returns:
        F (N), N (N), and the contact point (x, y) in O1xy (m), shape (2,). (0, 0, NaN) without contact.
    """
    i = _foot_contact(model, data)
    if i is None:
        return 0.0, 0.0, np.full(2, np.nan)
    c = data.contact[i]
    f6 = np.zeros(6)
    mujoco.mj_contactForce(model, data, i, f6)
    frame = np.asarray(c.frame).reshape(3, 3)  # rows: normal, tangent1, tangent2 (world)
    f_world = frame.T @ f6[:3]
    if int(c.geom1) == model.geom("foot").id:
        f_world = -f_world
    body = model.body("plane_frame").id
    rot = data.xmat[body].reshape(3, 3)  # plane_frame -> world
    f_paper = rot.T @ f_world
    p_paper = rot.T @ (np.asarray(c.pos) - data.xpos[body])
    return float(f_paper[1]), float(f_paper[2]), p_paper[1:3].copy()


def _depth(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    i = _foot_contact(model, data)
    return 0.0 if i is None else float(-data.contact[i].dist)


def _reset(model: mujoco.MjModel, data: mujoco.MjData, controller: ConstantTorques) -> None:
    mujoco.mj_resetDataKeyframe(model, data, model.key("static_start").id)
    controller.apply(model, data)
    mujoco.mj_forward(model, data)


def require_pressing(N: float) -> None:
    """Raise :class:`ModelError` unless the rigid normal force N (N) is positive, (1.18)."""
    if not N > 0:
        raise ModelError(f"the foot does not press on the plane: the rigid prediction N = {N:.6g} N "
                         f"violates (1.18) N > 0 (the torques would lift the foot off)")


def preload(model: mujoco.MjModel, data: mujoco.MjData, params: LegParams, pose: StaticPose,
            controller: ConstantTorques, N_target: float) -> float:
    """Solve the penetration ε so that the first contact normal force equals ``N_target``.

    The normal force at the static start grows monotonically with ε; ε is bracketed by
    doubling and found by Brent's method to 1e-13 relative in N. If the just-touching contact
    (ε = 0) already pushes harder than ``N_target`` — MuJoCo's default pyramidal cone does, as it
    splits the load over its edges — ε = 0 is used and the mismatch shows in ``N_start``.

    Returns:
        ε (m); the model and data are left at the pre-loaded static start.
    """
    require_pressing(N_target)

    def residual(eps: float) -> float:
        set_penetration(model, params, pose, eps)
        _reset(model, data, controller)
        return contact_force_paper(model, data)[1] - N_target

    if residual(0.0) >= 0:
        return 0.0
    lo, hi = 0.0, 1e-7  # m
    while residual(hi) < 0:
        lo, hi = hi, 2 * hi
        if hi > 0.5 * params.h:
            raise ModelError(f"no penetration below h/2 gives N = {N_target:.6g} N: contact too soft")
    from scipy.optimize import brentq

    eps = brentq(residual, lo, hi, xtol=1e-16, rtol=1e-13, maxiter=200)
    residual(eps)
    return float(eps)


def _check(model: mujoco.MjModel, data: mujoco.MjData, what: str) -> None:
    warn = [mujoco.mjtWarning(i).name for i in range(len(data.warning)) if data.warning[i].number > 0]
    if warn or not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qacc))):
        raise SimulationDivergedError(
            f"the {what} diverged at t = {data.time:.4g} s: MuJoCo warnings {warn}, finite qpos/qacc: "
            f"{bool(np.all(np.isfinite(data.qpos)))}/{bool(np.all(np.isfinite(data.qacc)))}")


def _foot_x(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    """Paper x of the foot sphere's centre (m): it moves with the contact point when the foot slides
    (a rotation of link 2 by Δq at a 3 mm radius adds at most 3e-3·Δq m)."""
    body = model.body("plane_frame").id
    rot = data.xmat[body].reshape(3, 3)
    centre = rot.T @ (data.xpos[model.body("foot").id] - data.xpos[body])
    return float(centre[1])


def run_static(model: mujoco.MjModel, params: LegParams, pose: StaticPose, controller: ConstantTorques,
               N_target: float, *, settle_time: float = SETTLE_TIME,
               hold_time: float = HOLD_TIME) -> StaticRun:
    """Pre-load the contact to ``N_target``, apply the torques from t = 0, settle and hold.

    Args:
        model: from :func:`models.leg.build` (modified in place by the pre-load).
        params, pose: the leg and its static start. controller: the constant torques.
        N_target: the rigid normal force (N) the contact is pre-loaded to (1.20).
        settle_time, hold_time: s; the verdict is taken over the hold window.

    Raises:
        ModelError: N_target ≤ 0. SimulationDivergedError: NaN, MuJoCo warnings.
    """
    data = mujoco.MjData(model)
    eps = preload(model, data, params, pose, controller, N_target)
    F0, N0, p0 = contact_force_paper(model, data)
    offset = float(math.hypot(p0[0] - pose.x, p0[1] + params.h))
    x_start = _foot_x(model, data)
    dt = model.opt.timestep
    n_settle, n_hold = round(settle_time / dt), round(hold_time / dt)
    _step(model, data, controller, n_settle)
    x_hold = _foot_x(model, data)
    _step(model, data, controller, n_hold)
    x_end = _foot_x(model, data)
    F, N, _ = contact_force_paper(model, data)
    slip_speed = abs(x_end - x_hold) / (n_hold * dt)
    displacement = x_end - x_start
    in_contact = _foot_contact(model, data) is not None
    sticks = in_contact and slip_speed <= STICK_SPEED and abs(displacement) <= STICK_DISPLACEMENT
    return StaticRun(F=F, N=N, F_start=F0, N_start=N0, sticks=bool(sticks), slip_speed=slip_speed,
                     displacement=displacement, penetration=eps, depth_end=_depth(model, data),
                     contact_offset=offset, in_contact=in_contact, settle_time=n_settle * dt,
                     hold_time=n_hold * dt)


def _step(model: mujoco.MjModel, data: mujoco.MjData, controller: ConstantTorques, n: int,
          chunk: int = 250) -> None:
    done = 0
    while done < n:
        k = min(chunk, n - done)
        controller.apply(model, data)
        mujoco.mj_step(model, data, nstep=k)
        _check(model, data, "static run")
        done += k
