"""Static runs of the two-link leg: pre-loaded start, constant torques, settle, hold, verdict.

The contact wrench is converted into the paper's frame O1xy in exactly one place,
:func:`contact_force_paper`: F along x (the plane's line ω), N along y (from the plane towards
O1), both the force of the plane on the foot (Bolotnik & Kumakshev 1997, §1).

Public API (a contract): :func:`simulate_static` -> :class:`StaticResult`; the stick/slip
threshold past the optimum: :func:`find_threshold` -> :class:`Threshold`, on the torque path of
:func:`threshold_path` / :func:`torques_on_path`.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from legval.controllers.constant import ConstantTorques
from legval.models.contact import ContactSettings
from legval.models.leg import (
    StaticPose,
    bind,
    build,
    leg_inertia,
    resolve_settings,
    set_penetration,
    static_pose,
)
from legval.sim import MUJOCO_STATE
from legval.sim.provenance import provenance
from legval.theory import validate
from legval.theory.errors import InvalidParameterError, ModelError, SimulationDivergedError
from legval.theory.static_force import (
    LegParams,
    Optimum,
    Regime,
    check_gamma,
    contact_force,
    force_coefficients,
    max_friction,
)
from legval.theory.static_stability import slip_dynamics

#: slip-speed threshold (m/s) of the stick verdict: 1 µm/s. With the chosen contact settings a
#: holding foot creeps < 1e-9 m/s and a slipping one > 1e-3 m/s within the hold window
#: (docs/contact-model.md), so the verdict does not depend on this value within decades.
STICK_SPEED = 1e-6
#: displacement threshold (m) of the stick verdict over the whole run (start to end): 10 µm
STICK_DISPLACEMENT = 1e-5
#: settle time before the hold window (s)
SETTLE_TIME = 0.5
#: the most MuJoCo steps of one static run (settle + hold): 1e8 steps take hours (a step of the
#: leg costs ~10 µs); the experiments run 1.5e4
MAX_STATIC_STEPS = 10**8
#: hold window (s); gross slip can start 0.25-0.6 s after loading (measured with the chosen contact
#: settings), hence >= 1 s
HOLD_TIME = 1.0


#: how far inside the friction cone, in λ = F/(μN) of the rigid statics (1.20), a friction-edge optimum
#: (2.19)–(2.20) is simulated: λ = 1 − EDGE_MARGIN. At λ = 1 exactly the foot is in limiting equilibrium,
#: and for these legs an unstable one against slip (theory/static_stability.py): whether an engine holds
#: it is decided by its round-off (MuJoCo 4.0/4.1's noslip returned friction up to 9e-12 outside the
#: cone and held it; 4.2.0's stays on the cone and lets it slip, docs/contact-model.md). Every λ < 1
#: is a physically defined hold: measured holding on every supported release at margins down to 1e-14
#: (scripts/version_matrix.py); 1e-10 is four decades above the pre-load's 1e-13 relative residual and
#: moves F by under 2e-10 F*, six decades below the agreement target 1e-4.
EDGE_MARGIN = 1e-10


@validate.record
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
        settle_time, hold_time: the settle and hold windows actually run (s).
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


@validate.internal(MUJOCO_STATE)
def foot_contact(model: mujoco.MjModel, data: mujoco.MjData) -> int | None:
    b = bind(model)
    foot, plane = b.foot_geom, b.plane_geom
    for i in range(data.ncon):
        c = data.contact[i]
        if {int(c.geom1), int(c.geom2)} == {foot, plane}:
            return i
    return None


@validate.internal(MUJOCO_STATE)
def contact_force_paper(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float, np.ndarray]:
    """(F, N, contact point) of the plane on the foot in the paper's frame O1xy.

    ``mj_contactForce`` gives the force of geom1 on geom2 in the contact frame whose rows are
    (normal, tangent1, tangent2) in world coordinates; it is mapped to the world, turned into a
    force *on the foot* (negated when the foot is geom1) and expressed in ``plane_frame``, whose
    y and z axes are the paper's x and y.

    Returns:
        F (N), N (N), and the contact point (x, y) in O1xy (m), shape (2,). (0, 0, NaN) without contact.
    """
    i = foot_contact(model, data)
    if i is None:
        return 0.0, 0.0, np.full(2, np.nan)
    c = data.contact[i]
    f6 = np.zeros(6)
    mujoco.mj_contactForce(model, data, i, f6)
    frame = np.asarray(c.frame).reshape(3, 3)  # rows: normal, tangent1, tangent2 (world)
    f_world = frame.T @ f6[:3]
    b = bind(model)
    if int(c.geom1) == b.foot_geom:
        f_world = -f_world
    body = b.plane_frame
    rot = data.xmat[body].reshape(3, 3)  # plane_frame -> world
    f_paper = rot.T @ f_world
    p_paper = rot.T @ (np.asarray(c.pos) - data.xpos[body])
    return float(f_paper[1]), float(f_paper[2]), p_paper[1:3].copy()


@validate.internal(MUJOCO_STATE)
def penetration_depth(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    i = foot_contact(model, data)
    return 0.0 if i is None else float(-data.contact[i].dist)


def _reset(model: mujoco.MjModel, data: mujoco.MjData, controller: ConstantTorques) -> None:
    mujoco.mj_resetDataKeyframe(model, data, model.key("static_start").id)
    controller.control(model, data)
    mujoco.mj_forward(model, data)


@validate.declare(N=validate.Real(10.0, unit="N"))
def require_pressing(N: float) -> None:
    """Raise :class:`ModelError` unless the rigid normal force N (N) is positive, (1.18)."""
    if not N > 0:
        raise ModelError(f"the foot does not press on the plane: the rigid prediction N = {N:.6g} N "
                         f"violates (1.18) N > 0 (the torques would lift the foot off)")


@validate.internal(MUJOCO_STATE)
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


@validate.internal(MUJOCO_STATE)
def foot_x(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    """Paper x of the foot sphere's centre (m): it moves with the contact point when the foot slides
    (a rotation of link 2 by Δq at a 3 mm radius adds at most 3e-3·Δq m)."""
    b = bind(model)
    rot = data.xmat[b.plane_frame].reshape(3, 3)
    centre = rot.T @ (data.xpos[b.foot_body] - data.xpos[b.plane_frame])
    return float(centre[1])


@validate.internal(MUJOCO_STATE)
def run_static(model: mujoco.MjModel, params: LegParams, pose: StaticPose, controller: ConstantTorques,
               N_target: float, *, settle_time: float = SETTLE_TIME,
               hold_time: float = HOLD_TIME) -> StaticRun:
    """Pre-load the contact to ``N_target``, apply the torques from t = 0, settle and hold.

    Args:
        model: from :func:`legval.models.leg.build` (modified in place by the pre-load).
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
    x_start = foot_x(model, data)
    dt = model.opt.timestep
    n_settle, n_hold = round(settle_time / dt), round(hold_time / dt)
    _step(model, data, controller, n_settle)
    x_hold = foot_x(model, data)
    _step(model, data, controller, n_hold)
    x_end = foot_x(model, data)
    F, N, _ = contact_force_paper(model, data)
    slip_speed = abs(x_end - x_hold) / (n_hold * dt)
    displacement = x_end - x_start
    in_contact = foot_contact(model, data) is not None
    sticks = in_contact and slip_speed <= STICK_SPEED and abs(displacement) <= STICK_DISPLACEMENT
    return StaticRun(F=F, N=N, F_start=F0, N_start=N0, sticks=bool(sticks), slip_speed=slip_speed,
                     displacement=displacement, penetration=eps, depth_end=penetration_depth(model, data),
                     contact_offset=offset, in_contact=in_contact, settle_time=n_settle * dt,
                     hold_time=n_hold * dt)


def _step(model: mujoco.MjModel, data: mujoco.MjData, controller: ConstantTorques, n: int,
          chunk: int = 250) -> None:
    done = 0
    while done < n:
        k = min(chunk, n - done)
        controller.control(model, data)
        mujoco.mj_step(model, data, nstep=k)
        _check(model, data, "static run")
        done += k


# --------------------------------------------------------------------------------------------
# The public simulation API: one run, and the stick/slip threshold past the optimum
# --------------------------------------------------------------------------------------------


@validate.record
class RigidComparison:
    """``rel_error_F``, ``rel_error_N`` of a run that holds F, N and the rigid F_rigid, N_rigid (N)."""

    F: float
    N: float
    F_rigid: float
    N_rigid: float

    @property
    def rel_error_F(self) -> float:
        """F/F_rigid − 1 (NaN where the rigid F is 0)."""
        return self.F / self.F_rigid - 1 if self.F_rigid != 0 else math.nan

    @property
    def rel_error_N(self) -> float:
        """N/N_rigid − 1."""
        return self.N / self.N_rigid - 1


@validate.record
@dataclass(frozen=True)
class StaticResult(RigidComparison):
    """One static run of the leg under constant torques (SI units).

    Attributes:
        F, N: the plane's force on the foot in O1xy at equilibrium (N): along x and along y.
        sticks: the foot holds (see :mod:`legval.sim.static`). slip_speed: over the hold window (m/s).
        F_rigid, N_rigid: the rigid prediction (1.20) for the same torques (N).
        x, gamma, M1, M2: the case (m, ±1, N·m, N·m).
        run: the full measurement (pre-load, displacement, penetration, ...).
        settings: the contact settings used. provenance: parameters, versions, git revision.
    """

    F: float
    N: float
    sticks: bool
    slip_speed: float
    F_rigid: float
    N_rigid: float
    x: float
    gamma: int
    M1: float
    M2: float
    run: StaticRun
    settings: ContactSettings
    provenance: dict[str, Any]



@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"),
                       M1=validate.Real(unit="N·m"), M2=validate.Real(unit="N·m"),
                       settle_time=validate.Real(unit="s"), hold_time=validate.Real(unit="s"))
def check_static_inputs(params: LegParams, x: float, gamma: int, M1: float, M2: float,
                        settle_time: float, hold_time: float) -> None:
    """Typed errors for the arguments of :func:`simulate_static`, before any MuJoCo call."""
    if not isinstance(params, LegParams):
        raise InvalidParameterError(f"params must be a LegParams; got {type(params).__name__}")
    validate.real("x", x, unit="m")
    check_gamma(gamma)
    validate.real("M1", M1, unit="N·m")
    validate.real("M2", M2, unit="N·m")
    validate.real("settle_time", settle_time, lo=0.0, unit="s")
    validate.positive("hold_time", hold_time, "s")


@validate.declare(settle_time=validate.Real(0.0, lo=0.0, unit="s"),
                  hold_time=validate.Real(0.01, lo=0.0, lo_open=True, unit="s"),
                  dt=validate.Real(1e-3, lo=0.0, lo_open=True, unit="s"))
def check_durations(settle_time: float, hold_time: float, dt: float) -> None:
    """The hold window spans at least one time step ``dt`` (the slip speed divides by it), and the
    whole run at most :data:`MAX_STATIC_STEPS` steps."""
    if not hold_time >= dt:
        raise InvalidParameterError(f"hold_time must be >= one time step ({dt:g} s): the slip speed is "
                                    f"measured over it; got {hold_time!r} s")
    total = (settle_time + hold_time) / dt
    if not total <= MAX_STATIC_STEPS:
        raise InvalidParameterError(
            f"settle_time + hold_time = {settle_time + hold_time!r} s is {total:.3g} steps of {dt:g} s; "
            f"at most {MAX_STATIC_STEPS:.0e} steps (<= {MAX_STATIC_STEPS * dt:.6g} s) are run")


@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"),
                       M1=validate.Real(unit="N·m"), M2=validate.Real(unit="N·m"),
                       settle_time=validate.Real(unit="s"), hold_time=validate.Real(unit="s"))
def simulate_static(params: LegParams, x: float, gamma: int, M1: float, M2: float, *,
                    settings: ContactSettings | str = "chosen", box: bool = False,
                    settle_time: float = SETTLE_TIME, hold_time: float = HOLD_TIME,
                    with_provenance: bool = True) -> StaticResult:
    """Simulate the leg with its foot at (x, −h) under constant torques M1, M2.

    The contact is pre-loaded to the rigid normal force of (1.20), the torques act from t = 0,
    the leg settles for ``settle_time`` and the stick/slip verdict is taken over ``hold_time``.

    Args:
        params: the leg. x: foot position (m). gamma: knee bend ±1. M1, M2: torques (N·m).
        settings: contact settings or preset name (``"chosen"``, ``"default"``).
        box: require |M1| ≤ M1⁰, |M2| ≤ M2⁰ (2.1). with_provenance: record provenance().
        settle_time: time the leg settles under the torques before the verdict (s), ≥ 0.
        hold_time: the window the verdict is taken over (s), at least one time step.

    Raises:
        UnreachableFootError, SingularConfigurationError, ModelError (pose, or N ≤ 0 (1.18)),
        InvalidParameterError (a non-number or non-finite argument, hold_time shorter than one
        step, settle_time < 0, more than MAX_STATIC_STEPS steps, torques outside the requested
        box, bad settings),
        SimulationDivergedError — all before or instead of a MuJoCo traceback.
    """
    check_static_inputs(params, x, gamma, M1, M2, settle_time, hold_time)
    s = resolve_settings(settings)
    check_durations(settle_time, hold_time, s.timestep)
    torques = ConstantTorques.in_box(params, M1, M2) if box else ConstantTorques(M1, M2)
    pose = static_pose(params, x, gamma)
    F_rig, N_rig = (float(v) for v in contact_force(params, x, gamma, torques.M1, torques.M2))
    require_pressing(N_rig)
    model = build(params, x, gamma, s)
    run = run_static(model, params, pose, torques, N_rig, settle_time=settle_time, hold_time=hold_time)
    prov = provenance(params, x=x, gamma=gamma, M1=M1, M2=M2, contact_settings=s) if with_provenance else {}
    return StaticResult(F=run.F, N=run.N, sticks=run.sticks, slip_speed=run.slip_speed, F_rigid=F_rig,
                        N_rigid=N_rig, x=float(x), gamma=int(gamma), M1=torques.M1, M2=torques.M2,
                        run=run, settings=s, provenance=prov)


# --------------------------------------------------------------------------------------------
# Maximality: torques past the optimum along the active constraint, bisection of the threshold
# --------------------------------------------------------------------------------------------


@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"))
def threshold_path(params: LegParams, x: float, gamma: int) -> tuple[np.ndarray, np.ndarray, str]:
    """The line M* + t·d through the optimum that the threshold search follows.

    Returns (M* (2,), direction d (2,), description):

    - friction edge (2.19)–(2.20): the saturated torque fixed, d along the free one (the box edge);
    - box vertex (2.21): one torque fixed at its limit and the other moved beyond the box, the one
      whose move leaves the cone (v_i sign f_i < 0, (2.5)), the steeper if both do; if neither does,
      d = f̂ − v̂ (f = (f1, f2), v = (v1, v2)), which raises F (f·d > 0) and leaves the cone (v·d < 0)
      whenever f and v are not parallel.
    """
    opt = max_friction(params, x, gamma)
    regime = opt.regime[()]
    M = np.array([float(opt.M1), float(opt.M2)])
    if regime is Regime.FRICTION_EDGE_M2:
        return M, np.array([1.0, 0.0]), "M2 fixed at its limit, M1 along the box edge"
    if regime is Regime.FRICTION_EDGE_M1:
        return M, np.array([0.0, 1.0]), "M1 fixed at its limit, M2 along the box edge"
    k = force_coefficients(params, x, gamma)
    f = np.array([float(k.f1), float(k.f2)])
    v = np.array([float(k.v1), float(k.v2)])
    leave = -v * np.sign(f)
    if leave.max() > 0:
        free = int(np.argmax(leave))
        d = np.zeros(2)
        d[free] = np.sign(f[free])
        return M, d, f"M{2 - free} fixed at its limit, M{free + 1} beyond the box"
    d = f / np.linalg.norm(f) - v / np.linalg.norm(v)
    if np.linalg.norm(d) < 1e-12:
        raise InvalidParameterError(f"at x={x} m (gamma={gamma}) f and v of (2.5) are parallel: no torque "
                                    f"direction raises F and leaves the friction cone (2.3)")
    return M, d, "both torques beyond the box along f/|f| - v/|v|"


@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"), lam=validate.Real())
def torques_on_path(params: LegParams, x: float, gamma: int, lam: float) -> tuple[float, float]:
    """Torques on the line of :func:`threshold_path` through the optimum where the rigid ratio F/(μN) of
    (1.20) equals λ.

    On a friction edge λ = 1 is the optimum and λ > 1 leaves the cone (2.3) along the box edge;
    at a box vertex (2.21) the optimum sits at λ = F*/(μN*) < 1 and the torques leave the box
    (2.1) as λ grows to 1, so λ = 1 is the rigid stick/slip threshold on every path.

    Returns:
        (M1, M2) in N·m.
    """
    M, d, _ = threshold_path(params, x, gamma)
    k = force_coefficients(params, x, gamma)
    f = np.array([float(k.f1), float(k.f2)])
    n = np.array([float(k.n1), float(k.n2)])
    F0 = float(f @ M + k.f0)
    N0 = float(n @ M + k.n0)
    t = (lam * params.mu * N0 - F0) / (f @ d - lam * params.mu * (n @ d))
    return float(M[0] + t * d[0]), float(M[1] + t * d[1])


@validate.record
@dataclass(frozen=True)
class HeldOptimum:
    """The optimum of Problem 2.1 as it is simulated (arrays shaped like x).

    Attributes:
        M1, M2: torques (N·m): the optimum's at a box vertex (2.21), where it lies inside the friction
            cone already; on a friction edge (2.19)–(2.20) the saturated torque stays at its limit and
            the free one moves along the box edge to λ = 1 − margin.
        lam: the rigid F/(μN) of (1.20) under M1, M2 (F*/(μN*) < 1 at a box vertex).
        F, N: the rigid force (1.20) under M1, M2 (N); F*, N* to O(margin).
        margin: the margin used (-). optimum: the optimum itself.
    """

    M1: np.ndarray
    M2: np.ndarray
    lam: np.ndarray
    F: np.ndarray
    N: np.ndarray
    margin: float
    optimum: Optimum


@validate.self_checked(x=validate.Reals(0.05, unit="m"), gamma=validate.Sign("knee bend"),
                       margin=validate.Real())
def held_optimum(params: LegParams, x: ArrayLike, gamma: int, margin: float = EDGE_MARGIN) -> HeldOptimum:
    """The torques a simulation of the optimum runs: the optimum moved ``margin`` inside the friction
    cone where it lies on the cone's edge (see :data:`EDGE_MARGIN`), on the line of
    :func:`threshold_path`; vectorized over x.

    Args:
        params: the leg. x: foot position(s) (m), each with a solution of Problem 2.1. gamma: ±1.
        margin: 1 − λ on a friction edge, 0 ≤ margin < 1 (0: the optimum itself).

    Raises:
        InvalidParameterError: a bad margin. UnreachableFootError, SingularConfigurationError,
        InfeasibleTorqueLimitsError: from :func:`max_friction`.
    """
    validate.real("margin", margin, lo=0.0, hi=1.0, hi_open=True)
    opt = max_friction(params, x, gamma)
    k = opt.coefficients
    lam = 1.0 - float(margin)
    mu = params.mu
    regime = opt.regime
    e2 = np.vectorize(lambda r: r is Regime.FRICTION_EDGE_M2, otypes=[bool])(regime)
    e1 = np.vectorize(lambda r: r is Regime.FRICTION_EDGE_M1, otypes=[bool])(regime)
    with np.errstate(divide="ignore", invalid="ignore"):  # a free torque's coefficient is nonzero on its edge
        # F = λμN on the box edge: f_free M_free + f_s M_s + f0 = λμ (n_free M_free + n_s M_s + n0)
        M1_edge = (lam * mu * (k.n2 * opt.M2 + k.n0) - k.f2 * opt.M2 - k.f0) / (k.f1 - lam * mu * k.n1)
        M2_edge = (lam * mu * (k.n1 * opt.M1 + k.n0) - k.f1 * opt.M1 - k.f0) / (k.f2 - lam * mu * k.n2)
    M1 = np.where(e2, M1_edge, opt.M1)
    M2 = np.where(e1, M2_edge, opt.M2)
    F = k.f1 * M1 + k.f2 * M2 + k.f0
    N = k.n1 * M1 + k.n2 * M2 + k.n0
    return HeldOptimum(M1=M1, M2=M2, lam=F / (mu * N), F=F, N=N, margin=float(margin), optimum=opt)


@validate.record
@dataclass(frozen=True)
class Threshold:
    """The sim's stick/slip threshold on the path of :func:`torques_on_path` (rigid threshold λ = 1).

    Attributes:
        x, gamma, regime: the case. F_star, N_star: the optimum of Problem 2.1 (N).
        path: how the torques move past the optimum (see :func:`threshold_path`).
        lam_optimum: λ = F*/(μN*) of the optimum (1 on a friction edge, < 1 at a box vertex).
        lam_stick, lam_slip: the bracket the bisection ended with (NaN if undetermined).
        F_sustained: the largest simulated F among the sticking runs (N).
        F_threshold_rigid: the rigid F at λ = 1 on the path (N); = F* on a friction edge.
        ratio: F_sustained / F_threshold_rigid (1 when the sim's threshold is Coulomb's).
        held_sticks: the foot held under :func:`held_optimum`'s torques (the optimum itself at a box
            vertex, λ = 1 − :data:`EDGE_MARGIN` on a friction edge): the verdict on the optimum.
        optimum_sticks: the foot held under M1*, M2* exactly. On a friction edge that is λ = 1, a
            limiting equilibrium that the engine's round-off decides (see :data:`EDGE_MARGIN`):
            reported, not judged.
        optimum_F_over_muN: the simulated F/(μN) under M1*, M2*.
        runs: simulations used.
    """

    x: float
    gamma: int
    regime: str
    path: str
    F_star: float
    N_star: float
    lam_optimum: float
    lam_stick: float
    lam_slip: float
    F_sustained: float
    F_threshold_rigid: float
    ratio: float
    held_sticks: bool
    optimum_sticks: bool
    optimum_F_over_muN: float
    runs: int


#: the simulation :func:`find_threshold` runs: (params, x, gamma, M1, M2, settings) -> StaticResult,
#: raising SimulationDivergedError or ModelError for a run that diverges or cannot start
StaticSimulator = Callable[[LegParams, float, int, float, float, ContactSettings], StaticResult]


#: the largest upper end a threshold search takes (λ = F/(μN) ten times the cone's: far past any
#: stick/slip question; the doubling search of :func:`bisect_threshold` stops there)
LAM_MAX_CAP = 10.0


@validate.internal("a holds(λ) function and the bracket's options, checked by the caller")
def bisect_threshold(holds: Callable[[float], bool], *, rel_tol: float, span: float, lam_min: float,
                     lam_max: float) -> tuple[float, float, bool]:
    """(lam_stick, lam_slip, found): the stick/slip threshold of ``holds(λ)`` bisected to ``rel_tol``.

    The bracket starts at 1 ± ``span``; a lower end that slips is moved down geometrically (to
    ``lam_min`` at most), an upper end that sticks up (to ``lam_max``); ``found`` is False when the
    ends do not bracket a threshold then. The arguments are the caller's, checked there."""
    lo, hi = 1.0 - span, 1.0 + span
    while not holds(lo) and lo > lam_min:
        lo = max(lam_min, 1.0 - 2.0 * (1.0 - lo))
    while holds(hi) and hi < lam_max:
        hi = min(lam_max, 1.0 + 2.0 * (hi - 1.0))
    found = holds(lo) and not holds(hi)
    if found:
        while hi - lo > rel_tol:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if holds(mid) else (lo, mid)
    return lo, hi, found


def _simulate_unrecorded(params: LegParams, x: float, gamma: int, M1: float, M2: float,
                         settings: ContactSettings) -> StaticResult:
    return simulate_static(params, x, gamma, M1, M2, settings=settings, with_provenance=False)


@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"), rel_tol=validate.Real(),
                       span=validate.Real(), lam_min=validate.Real())
def find_threshold(params: LegParams, x: float, gamma: int, settings: ContactSettings | str = "chosen",
                   *, rel_tol: float = 1e-4, span: float = 0.01, lam_min: float = 0.25,
                   simulate: StaticSimulator | None = None) -> Threshold:
    """Bisect the sim's stick/slip threshold λ on :func:`torques_on_path` to ``rel_tol`` in λ.

    The bracket starts at 1 ± ``span``; a lower end that slips is moved down geometrically (not
    below ``lam_min``: the threshold is then undetermined, NaN), an upper end that sticks up (to
    2 at most). A diverged run, or torques whose rigid N ≤ 0, count as not holding. Each torque
    pair is simulated once: a λ whose torques equal those of an earlier run (the optimum's, at
    λ = 1 on a friction edge) reuses that run, which a simulation with the same inputs would
    repeat to the bit.

    Args:
        simulate: the simulation of one torque pair (default: :func:`simulate_static` without
            provenance). A caller that has already run some of the same cases (e.g. the optimum)
            may pass a function that returns those results instead of running them again; it
            must return what :func:`simulate_static` would.
        rel_tol: in [1e-12, 0.1] (at most ~40 bisection runs). span: in (0, 1) (the bracket's lower
            end 1 − span > 0). lam_min: in (0, 1).

    Raises:
        InvalidParameterError: an option out of its range, before any run; and as
        :func:`max_friction`.
    """
    validate.real("rel_tol", rel_tol, lo=1e-12, hi=0.1)
    validate.real("span", span, lo=0.0, lo_open=True, hi=1.0, hi_open=True)
    validate.real("lam_min", lam_min, lo=0.0, lo_open=True, hi=1.0, hi_open=True)
    if simulate is not None and not callable(simulate):
        raise InvalidParameterError(f"simulate must be None or a function like simulate_static; got "
                                    f"{validate.typed(simulate)}")
    opt = max_friction(params, x, gamma)
    s = resolve_settings(settings)
    run_one = _simulate_unrecorded if simulate is None else simulate
    nan = math.nan
    runs: dict[tuple[float, float], StaticResult | None] = {}  # by torque pair (N·m, N·m)
    tried: dict[float, tuple[float, float]] = {}  # the λ evaluated and their torques

    def sim(M1: float, M2: float) -> StaticResult | None:
        if (M1, M2) not in runs:
            try:
                runs[(M1, M2)] = run_one(params, x, gamma, M1, M2, s)
            except (SimulationDivergedError, ModelError):  # diverged, or torques that lift the foot (N ≤ 0)
                runs[(M1, M2)] = None
        return runs[(M1, M2)]

    def holds(lam: float) -> bool:
        if lam not in tried:
            tried[lam] = torques_on_path(params, x, gamma, lam)
        r = sim(*tried[lam])
        return r is not None and r.sticks

    r_opt = sim(float(opt.M1), float(opt.M2))
    ratio_opt = r_opt.F / (params.mu * r_opt.N) if r_opt is not None and r_opt.N > 0 else nan
    held = held_optimum(params, x, gamma)
    r_held = sim(float(held.M1), float(held.M2))
    base = dict(x=float(x), gamma=gamma, regime=opt.regime[()].name, path=threshold_path(params, x, gamma)[2],
                F_star=float(opt.F),
                N_star=float(opt.N), lam_optimum=float(opt.F / (params.mu * opt.N)),
                held_sticks=bool(r_held is not None and r_held.sticks),
                optimum_sticks=bool(r_opt is not None and r_opt.sticks), optimum_F_over_muN=ratio_opt)
    lo, hi = 1 - span, 1 + span
    while not holds(lo) and lo > lam_min:
        lo = 1 - 2 * (1 - lo)
    while holds(hi) and hi < 2:
        hi = 1 + 2 * (hi - 1)
    found = holds(lo) and not holds(hi)
    if found:
        while hi - lo > rel_tol:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if holds(mid) else (lo, mid)
    path_torques = set(tried.values())
    stick = [r for m, r in runs.items() if m in path_torques and r is not None and r.sticks]
    F_sus = max((r.F for r in stick), default=nan)
    F_thr = float(contact_force(params, x, gamma, *torques_on_path(params, x, gamma, 1.0))[0])
    return Threshold(**base, lam_stick=lo if found else nan, lam_slip=hi if found else nan,
                     F_sustained=F_sus if found else nan, F_threshold_rigid=F_thr,
                     ratio=F_sus / F_thr if found else nan, runs=len(runs))


# --------------------------------------------------------------------------------------------
# The optimum's stability: the slip just outside the friction cone
# --------------------------------------------------------------------------------------------

#: the slip window (m) in which :func:`slip_growth` fits the growth rate: above the pre-load's round-off
#: (the foot starts still to < 1e-15 m) and far below the leg's size (the linearized statics hold: a slip
#: of 1e-5 m moves the rigid F/(μN) by < 1e-3 on the legs of the sweep)
GROWTH_WINDOW = (1e-10, 1e-5)
#: the default λ of :func:`slip_growth`: 1e-8 outside the cone. MuJoCo 4.0/4.1's noslip holds some
#: friction-edge feet 1e-9 outside it (the cone slack its elliptic solver leaves: measured on the Fig. 2
#: leg at x = −0.085 m, γ = +1 and x = +0.085 m, γ = −1), none at 1e-8; the fitted rate moves by
#: < 0.1 % from 1e-9 to 1e-8 (linear regime) and 1e-8 is four decades below the threshold's resolution
GROWTH_LAMBDA = 1 + 1e-8


#: the most samples :func:`fit_growth_rate` fits (each σ tried solves a least-squares problem of that many
#: rows, ~70 in all): five times a :func:`slip_growth` run of its longest duration, 100 s at 0.5 ms
MAX_FIT_SAMPLES = 10**6


@validate.declare(t=validate.Reals(np.array([0.0, 0.1, 0.2, 0.3]), ndim=1, max_size=MAX_FIT_SAMPLES),
                  u=validate.Reals(np.array([1e-9, 3e-9, 1e-8, 3e-8]), ndim=1, max_size=MAX_FIT_SAMPLES),
                  bounds=validate.Checked((1e-2, 1e4)))
def fit_growth_rate(t: ArrayLike, u: ArrayLike, bounds: tuple[float, float] = (1e-2, 1e4)) -> float:
    """The growth rate σ (1/s) of u(t) = c + a e^(σt) + b e^(−σt), the general solution of the
    linearized slip m ü = k u + f (k > 0, constant forcing f), fitted by variable projection: for each
    σ the coefficients (c, a, b) are linear least squares in relative error (each sample weighted by
    1/|u|, since u spans decades), and σ minimizes the residual on ``bounds``. A straight line through
    log|u| would be biased by the constant and the decaying terms (by +10 % where σt ≈ 3).

    Raises:
        InvalidParameterError: t, u not 1-D of equal length ≥ 4, not finite, t not increasing, u = 0.
    """
    from scipy.optimize import minimize_scalar

    t = np.asarray(t, dtype=float)
    u = np.asarray(u, dtype=float)
    if t.ndim != 1 or u.shape != t.shape or t.size < 4:
        raise InvalidParameterError(f"t and u must be 1-D of equal length >= 4; got shapes {t.shape}, "
                                    f"{u.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(u)) and np.all(np.diff(t) > 0) and np.all(u != 0)):
        raise InvalidParameterError("t must be finite and increasing, u finite and nonzero")
    if not (isinstance(bounds, tuple | list) and len(bounds) == 2):
        raise InvalidParameterError(f"bounds must be (lo, hi) of the growth rate (1/s); got "
                                    f"{validate.typed(bounds)}")
    lo = validate.real("bounds[0]", bounds[0], lo=0.0, lo_open=True, unit="1/s")
    hi = validate.real("bounds[1]", bounds[1], lo=lo, lo_open=True, unit="1/s")
    w = 1 / np.abs(u)
    tau0, tau1 = t - t[0], t - t[-1]  # each exponential is 1 at its own end of the window: no overflow

    def residual(sig: float) -> float:
        A = np.stack([np.ones_like(t), np.exp(sig * tau1), np.exp(-sig * tau0)], axis=1) * w[:, None]
        coef = np.linalg.lstsq(A, u * w, rcond=None)[0]
        return float(np.sum((A @ coef - u * w) ** 2))

    # the residual is not unimodal over decades of σ: bracket the minimum on a log grid first
    grid = np.geomspace(lo, hi, 64)
    i = int(np.argmin([residual(g) for g in grid]))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    return float(minimize_scalar(residual, bounds=(a, b), method="bounded",
                                 options={"xatol": 1e-9 * b}).x)


@validate.record
@dataclass(frozen=True)
class SlipGrowth:
    """The foot's slip under constant torques on the threshold path at λ ≥ 1 (SI units).

    Attributes:
        x, gamma, lam: the case; the torques are :func:`torques_on_path` at ``lam``.
        t, slip: time (s) and the foot's x-displacement from the start (m), every step until the foot
            leaves the plane or ``duration`` ends.
        rate: the growth rate σ (1/s) fitted by :func:`fit_growth_rate` to the slip inside
            :data:`GROWTH_WINDOW` (NaN when the slip never crosses it: the foot held). window: the
            times (s) the fit used.
        direction: sign of the slip at the end (+1 along the paper's +x).
        predicted: the linearized theory's rate √(k/m_eff) (1/s) for the optimum at (x, γ)
            (:func:`~legval.theory.static_stability.slip_dynamics`, with the masses and inertias of the
            compiled model, :func:`~legval.models.leg.leg_inertia`, and its round foot); 0 where the
            theory says the optimum is not unstable.
        predicted_direction: −σ_F, the way friction lets the foot go (σ_F = sign F*).
        settings: the contact settings.
    """

    x: float
    gamma: int
    lam: float
    t: np.ndarray
    slip: np.ndarray
    rate: float
    window: tuple[float, float]
    direction: int
    predicted: float
    predicted_direction: int
    settings: ContactSettings

    @property
    def rel_err(self) -> float:
        """rate / predicted − 1 (NaN where either is missing)."""
        return self.rate / self.predicted - 1 if self.predicted > 0 else math.nan


@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"), lam=validate.Real(),
                       duration=validate.Real(unit="s"))
def slip_growth(params: LegParams, x: float, gamma: int, lam: float = GROWTH_LAMBDA, *, duration: float = 1.0,
                settings: ContactSettings | str = "chosen") -> SlipGrowth:
    """Run the leg from its pre-loaded static start under the torques of :func:`torques_on_path` at
    ``lam`` and fit the exponential growth of the foot's slip; beside it, the theory's prediction.

    Just outside the cone the friction is saturated at μN and the demand exceeds it by (λ − 1)μN; where
    the demand F/(μN) rises with the slip (theory/static_stability.py) the slip grows as
    c + a e^(σt) + b e^(−σt) (:func:`fit_growth_rate`). λ = 1 exactly fits the same σ from round-off
    where the engine lets the foot go.

    Raises:
        InvalidParameterError: λ < 1, a bad duration (> 100 s or < one step). The errors of
        :func:`simulate_static` and of :func:`~legval.theory.static_stability.slip_dynamics`.
    """
    validate.real("lam", lam, lo=1.0, hi=2.0)
    validate.real("duration", duration, lo=0.0, lo_open=True, hi=100.0, unit="s")
    s = resolve_settings(settings)
    check_durations(0.0, duration, s.timestep)
    M1, M2 = torques_on_path(params, x, gamma, lam)
    torques = ConstantTorques(M1, M2)
    N = float(contact_force(params, x, gamma, M1, M2)[1])
    pose = static_pose(params, x, gamma)
    model = build(params, x, gamma, s)
    theory = slip_dynamics(params, leg_inertia(model), x, gamma, foot_radius=s.foot_radius)
    data = mujoco.MjData(model)
    preload(model, data, params, pose, torques, N)
    x0 = foot_x(model, data)
    n = round(duration / s.timestep)
    t, slip = np.empty(n), np.empty(n)
    k = 0
    for k in range(n):
        torques.control(model, data)
        mujoco.mj_step(model, data)
        if foot_contact(model, data) is None or not math.isfinite(data.qpos[0]):
            break
        t[k], slip[k] = data.time, foot_x(model, data) - x0
    else:
        k = n
    t, slip = t[:k].copy(), slip[:k].copy()
    lo, hi = GROWTH_WINDOW
    w = (np.abs(slip) > lo) & (np.abs(slip) < hi)
    # the first crossing of the window onwards, while it stays inside (a later exit ends the fit)
    if w.sum() >= 4:
        i0 = int(np.argmax(w))
        i1 = i0 + (int(np.argmin(w[i0:])) if not w[i0:].all() else w.size - i0)
        rate = fit_growth_rate(t[i0:i1], slip[i0:i1]) if i1 - i0 >= 4 else math.nan
        window = (float(t[i0]), float(t[i1 - 1]))
    else:
        rate, window = math.nan, (math.nan, math.nan)
    direction = int(np.sign(slip[-1])) if len(slip) else 0
    return SlipGrowth(x=float(x), gamma=int(gamma), lam=float(lam), t=t, slip=slip, rate=rate, window=window,
                      direction=direction, predicted=float(theory.growth_rate),
                      predicted_direction=-int(theory.stability.friction_sign), settings=s)
