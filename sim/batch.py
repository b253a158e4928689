"""Batched static runs of the two-link leg through ``mujoco.rollout`` (many cases, one call, threads).

:func:`simulate_static_batch` gives, for each case (leg, foot position, knee bend, constant
torques), the same measurement as :func:`legval.sim.static.run_static` inside
:func:`legval.sim.static.simulate_static` — pre-load to the rigid N of (1.20), torques from
t = 0, settle, hold, stick/slip verdict — but integrates all cases in one
``mujoco.rollout.Rollout.rollout`` call on ``nthread`` threads.

One compiled model per distinct (leg, γ, settings): the model of another foot position differs only
in the keyframe pose and in the foot/plane offsets of the pre-load (:func:`legval.models.leg.build` uses
the pose for nothing else), so each case gets a copy of that model with those fields rewritten.

Every quantity is read the way the plain ``mj_step`` loop of :func:`legval.sim.static.run_static` leaves
it: after a run of k ≥ 1 steps, ``data`` holds the kinematics, contacts and constraint forces
computed at the state *before* the last step (after k − 1 steps), so the foot positions of the
hold window and the end, the contact and F, N are all evaluated at those states (:func:`_verdict`).
The trajectories are the same computation (``Rollout.rollout`` steps with ``mj_step`` from the same
state, warm start and controls): the foot positions, hence displacement and slip speed, agree
bitwise. F, N re-solve the constraint at that state with another solver warm start: they agree to
the solver tolerance, not bitwise.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import mujoco.rollout
import numpy as np

from legval.controllers.constant import ConstantTorques
from legval.models.contact import ContactSettings
from legval.models.leg import StaticPose, build, resolve_settings, set_penetration, static_pose
from legval.sim.static import (
    HOLD_TIME,
    MAX_STATIC_STEPS,
    SETTLE_TIME,
    STICK_DISPLACEMENT,
    STICK_SPEED,
    RigidComparison,
    StaticRun,
    check_durations,
    contact_force_paper,
    foot_contact,
    foot_x,
    penetration_depth,
    preload,
    require_pressing,
)
from legval.theory import validate
from legval.theory.errors import InvalidParameterError, LegvalError, SimulationDivergedError
from legval.theory.static_force import LegParams, check_gamma, contact_force

_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
#: the most rollout threads (the machine's cores are far fewer; more only cost memory)
MAX_THREADS = 256


@validate.self_checked
@dataclass(frozen=True)
class StaticCase:
    """One static run of :func:`simulate_static_batch`.

    Attributes:
        params: the leg. x: foot position along the plane (m). gamma: knee bend, +1 or −1.
        M1, M2: constant hip and knee torques (N·m).
    """

    params: LegParams
    x: float
    gamma: int
    M1: float
    M2: float

    def __post_init__(self) -> None:
        """The checks of :func:`legval.sim.static.simulate_static` on its case arguments; the numbers
        are kept as Python floats (float64) and γ as an int."""
        if not isinstance(self.params, LegParams):
            raise InvalidParameterError(f"StaticCase.params must be a LegParams; got "
                                        f"{validate.typed(self.params)}")
        validate.store(self, "x", validate.real("StaticCase.x", self.x, unit="m"))
        validate.store(self, "gamma", check_gamma(self.gamma))
        validate.store(self, "M1", validate.real("StaticCase.M1", self.M1, unit="N·m"))
        validate.store(self, "M2", validate.real("StaticCase.M2", self.M2, unit="N·m"))


@dataclass(frozen=True)
class StaticBatchRun(StaticRun, RigidComparison):
    """One run of :func:`simulate_static_batch`: the measurement of :class:`~legval.sim.static.StaticRun`
    and, as :class:`~legval.sim.static.StaticResult` has them, the rigid prediction (1.20) for the
    case's torques.

    Attributes:
        F_rigid, N_rigid: the rigid friction and normal force for the same torques (N).
    """

    F_rigid: float
    N_rigid: float


@dataclass
class _Prepared:
    model: mujoco.MjModel
    pose: StaticPose
    state0: np.ndarray
    warmstart: np.ndarray
    ctrl: np.ndarray
    F0: float
    N0: float
    F_rigid: float
    N_rigid: float
    offset: float
    eps: float
    x_start: float


def _model_for(cache: dict, case: StaticCase, s: ContactSettings,
               pose: StaticPose) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """A copy of the case's compiled model (one build per leg, γ and settings) with its static pose,
    and a scratch MjData of that build (fully reset by :func:`legval.sim.static.preload` before use)."""
    key = (case.params, case.gamma, s)
    if key not in cache:
        built = build(case.params, case.x, case.gamma, s)
        cache[key] = (built, mujoco.MjData(built))
    built, scratch = cache[key]
    model = copy.copy(built)
    k = model.key("static_start").id
    model.key_qpos[k, :2] = [pose.q1, pose.q2]
    return model, scratch


@validate.declare(case=validate.Instance(StaticCase), settings=validate.Instance(ContactSettings),
                  cache=validate.Instance(dict))
def prepare(case: StaticCase, settings: ContactSettings, cache: dict) -> _Prepared:
    """Validate a case, build (or copy) its model and pre-load its contact
    (:func:`legval.sim.static.preload`)."""
    torques = ConstantTorques(case.M1, case.M2)
    pose = static_pose(case.params, case.x, case.gamma)
    F_rig, N_rig = (float(v) for v in contact_force(case.params, case.x, case.gamma, torques.M1, torques.M2))
    require_pressing(N_rig)
    model, data = _model_for(cache, case, settings, pose)
    set_penetration(model, case.params, pose, 0.0)
    eps = preload(model, data, case.params, pose, torques, N_rig)
    F0, N0, p0 = contact_force_paper(model, data)
    state0 = np.empty(mujoco.mj_stateSize(model, _STATE))
    mujoco.mj_getState(model, data, state0, _STATE)
    return _Prepared(model=model, pose=pose, state0=state0, warmstart=data.qacc_warmstart.copy(),
                     ctrl=data.ctrl.copy(), F0=F0, N0=N0, F_rigid=F_rig, N_rigid=N_rig,
                     offset=float(math.hypot(p0[0] - pose.x, p0[1] + case.params.h)), eps=eps,
                     x_start=foot_x(model, data))


def _verdict(case: StaticCase, p: _Prepared, states: np.ndarray, n_settle: int, n_hold: int,
             data: mujoco.MjData) -> StaticBatchRun:
    """Read a case's rollout states (``data``: scratch MjData of a model of the same sizes; every
    field read here is set from the state first).

    ``states[i]`` is the state after i + 1 steps. Each reading is taken at the state the loop's
    ``data`` shows after the same number of steps (see the module docstring): after k steps, the
    state after max(k − 1, 0) steps (k = 0: the pre-loaded start, which ``preload`` left forwarded).
    Reading the state after k steps instead shifts x_hold and x_end by one step (0.5 ms): a sliding
    foot moves by up to centimetres in that time.
    """
    model = p.model
    dt = model.opt.timestep
    if not np.all(np.isfinite(states)):
        raise SimulationDivergedError(f"the static run of case x={case.x} m, gamma={case.gamma}, "
                                      f"M1={case.M1}, M2={case.M2} diverged (non-finite rollout state)")
    traj = np.concatenate([p.state0[None, :], states])  # traj[k]: the state after k steps

    def after(k: int, forward: bool = False) -> None:
        """``data`` as the loop leaves it after k steps."""
        mujoco.mj_setState(model, data, traj[max(k - 1, 0)], _STATE)
        data.ctrl[:] = p.ctrl
        (mujoco.mj_forward if forward else mujoco.mj_kinematics)(model, data)

    after(n_settle)
    x_hold = foot_x(model, data)
    after(n_settle + n_hold, forward=True)
    x_end = foot_x(model, data)
    F, N, _ = contact_force_paper(model, data)
    slip_speed = abs(x_end - x_hold) / (n_hold * dt)
    displacement = x_end - p.x_start
    in_contact = foot_contact(model, data) is not None
    sticks = in_contact and slip_speed <= STICK_SPEED and abs(displacement) <= STICK_DISPLACEMENT
    return StaticBatchRun(F=F, N=N, F_start=p.F0, N_start=p.N0, sticks=bool(sticks), slip_speed=slip_speed,
                          displacement=displacement, penetration=p.eps,
                          depth_end=penetration_depth(model, data), contact_offset=p.offset,
                          in_contact=in_contact, settle_time=n_settle * dt, hold_time=n_hold * dt,
                          F_rigid=p.F_rigid, N_rigid=p.N_rigid)


@validate.declare(prepared=validate.Unchecked("the cases of prepare()"),
                  nstep=validate.Count(10, hi=MAX_STATIC_STEPS, what="steps"),
                  nthread=validate.Count(2, hi=1024, what="threads"))
def rollout_cases(prepared: Sequence[_Prepared], nstep: int, nthread: int = 2) -> np.ndarray:
    """One ``Rollout.rollout`` over the prepared cases: states (ncase, nstep, nstate)."""
    models = [p.model for p in prepared]
    datas = [mujoco.MjData(models[0]) for _ in range(nthread)]
    state0 = np.stack([p.state0 for p in prepared])
    ctrl = np.stack([p.ctrl for p in prepared])[:, None, :]
    warm = np.stack([p.warmstart for p in prepared])
    with mujoco.rollout.Rollout(nthread=nthread) as r:
        states, _ = r.rollout(models, datas, state0, ctrl, nstep=nstep, initial_warmstart=warm)
    return states


def _check_rollout_memory(n_cases: int, duration: float, s: ContactSettings) -> None:
    """The rollout returns every case's full state at every step: all of it must fit in the record
    budget (one leg model's state size, the same for every leg; checked before any case is built)."""
    from legval.models import load_spec

    model = load_spec("two_link_leg.xml").compile()
    per_step = n_cases * 8 * mujoco.mj_stateSize(model, _STATE)
    steps = round(duration / s.timestep)
    cap = validate.max_steps(per_step)
    if steps > cap:
        raise InvalidParameterError(
            f"settle_time + hold_time = {duration!r} s is {steps} steps of {n_cases} cases' states "
            f"({per_step} B per step); they must fit in {validate.record_budget() / 2**30:.3g} GiB, "
            f"i.e. <= {cap * s.timestep:.6g} s")


@validate.self_checked(settle_time=validate.Real(unit="s"), hold_time=validate.Real(unit="s"))
def simulate_static_batch(cases: Sequence[StaticCase], *, settings: ContactSettings | str = "chosen",
                          settle_time: float = SETTLE_TIME, hold_time: float = HOLD_TIME, nthread: int = 2,
                          errors: str = "raise") -> list[StaticBatchRun | LegvalError]:
    """Static runs of many cases in one threaded rollout; one :class:`StaticBatchRun` per case
    (the measurement, with the rigid F, N of (1.20) and ``rel_error_F``/``rel_error_N``).

    Args:
        cases: the runs (each validated as by ``simulate_static``; all with the same settings).
        settings: contact settings or preset name. settle_time, hold_time: s. nthread: ≥ 1.
        errors: ``"raise"`` (default) raises for the first bad case; ``"report"`` puts the
            exception in that case's place and runs the others.

    Raises:
        InvalidParameterError: no cases, nthread < 1, bad ``errors``. With ``errors="raise"``:
        UnreachableFootError, SingularConfigurationError, ModelError (pose, N ≤ 0 (1.18)) for the
        first bad case, before any stepping; SimulationDivergedError: a case's state became non-finite.
    """
    if not isinstance(cases, Sequence) or isinstance(cases, str) or not cases:
        raise InvalidParameterError(f"simulate_static_batch needs at least one case (a sequence of "
                                    f"StaticCase); got {validate.typed(cases)}")
    for i, c in enumerate(cases):
        if not isinstance(c, StaticCase):
            raise InvalidParameterError(f"cases[{i}] must be a StaticCase; got {validate.typed(c)}")
    nthread = validate.count("nthread", nthread, lo=1, hi=MAX_THREADS)
    errors = validate.choice("errors", errors, ("raise", "report"))
    # the same checks as simulate_static: settle >= 0, hold >= one step, at most MAX_STATIC_STEPS
    settle_time = validate.real("settle_time", settle_time, lo=0.0, unit="s")
    hold_time = validate.positive("hold_time", hold_time, "s")
    s = resolve_settings(settings)
    check_durations(settle_time, hold_time, s.timestep)
    _check_rollout_memory(len(cases), settle_time + hold_time, s)
    cache: dict = {}
    out: list[StaticBatchRun | LegvalError | None] = [None] * len(cases)
    prepared: dict[int, _Prepared] = {}
    for i, c in enumerate(cases):
        try:
            prepared[i] = prepare(c, s, cache)
        except LegvalError as exc:
            if errors == "raise":
                raise
            out[i] = exc
    dt = s.timestep
    n_settle, n_hold = round(settle_time / dt), round(hold_time / dt)
    idx = sorted(prepared)
    states = rollout_cases([prepared[i] for i in idx], n_settle + n_hold, nthread) if idx else []
    scratch = mujoco.MjData(prepared[idx[0]].model) if idx else None
    for k, i in enumerate(idx):
        try:
            out[i] = _verdict(cases[i], prepared[i], states[k], n_settle, n_hold, scratch)
        except SimulationDivergedError as exc:
            if errors == "raise":
                raise
            out[i] = exc
    return out  # type: ignore[return-value]
