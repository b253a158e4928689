"""The papers' systems as dm_control environments (``dm_env`` API), with the analytic
controllers as baseline policies.

=================  =============================================  ==================================
environment        action (``action_spec``)                       observation
=================  =============================================  ==================================
:func:`static_leg`  joint torques (M1, M2), N·m, bounded by the     ``contact_force`` (F, N) of the
                    torque box (2.1)                                plane on the foot, O1xy, N;
                                                                    ``foot_slip`` (displacement along
                                                                    the plane since the start m,
                                                                    speed m/s); ``joint_angles``
                                                                    (q1, q2) rad
:func:`standing`    the biped's actuators in ``legval.models.biped``        ``theta`` rad, ``omega`` rad/s,
                    order: hip torques (hip1, hip2) N·m, leg-        ``contact_forces`` (2, 2): ground
                    length forces (knee1, knee2) N                  force on foot 1 and foot 2 in
                                                                    N(Y, Z), N; ``hip`` O − (0, H), m
:func:`walking`     as :func:`standing`                             as :func:`standing`
=================  =============================================  ==================================

Action specs are bounded and enforced: the leg's is the torque box (2.1), the biped's is
±:data:`ACTION_LIMIT` body weights per actuator (hips: the weight's moment at the arm H + ρ).
An action outside its spec — or of the wrong shape, or not finite — is rejected with
:class:`~legval.theory.errors.InvalidParameterError` naming the entry and the bound, before MuJoCo
steps; nothing is clipped, so no reward is ever paid for torques outside the box. Every value
the specs generate (``generate_value()``) steps, and the baselines work on a fresh env.

Time steps: one control step is one MuJoCo step (``n_sub_steps=1``), so a policy acts at the
model's timestep, exactly as the analytic controllers do in ``legval.experiments.leg.friction`` and
``legval.experiments.biped.standing``. ``contact_force``/``contact_forces`` are the forces MuJoCo solved
*during* the last step (at the state the action was applied in, after ``mj_step2``); the
other observations are the state after the step. The first observation (``reset``) reports
the pre-loaded static start.

Rewards: the static leg pays F (N) while the foot holds (slip speed ≤ ``legval.sim.static.STICK_SPEED``)
and 0 once it slides, so maximizing it is Problem 2.1 itself; the standing biped pays 1 per
step while its support foot is loaded (R_z > 0) and the episode ends at lift-off; the walking
biped pays 1 per step while a foot carries load and ends at a fall as the walking runs define it
(:func:`legval.sim.walking.fall`: the support foot's lift-off later than ``SWITCH_GRACE`` after a switch, or
the hip point O drifted ``HIP_DRIFT_FALL``).

Plugging in another policy: any callable ``policy(time_step) -> action`` (an array matching
``env.action_spec()``) works with :func:`run_episode`; or drive the loop yourself, handing the
policy the whole time step as :func:`run_episode` does::

    >>> import numpy as np
    >>> from legval import LegParams, envs
    >>> params = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
    >>> env = envs.static_leg(params, x=0.05, gamma=+1, time_limit=0.01)
    >>> def my_policy(time_step):                  # TimeStep -> action (M1, M2), N·m
    ...     F, N = time_step.observation["contact_force"]
    ...     return np.array([-20.0, 8.6])
    >>> ts = env.reset()
    >>> while not ts.last():
    ...     ts = env.step(my_policy(ts))
    >>> bool(ts.observation["contact_force"][1] > 0)   # the plane still pushes on the foot
    True

The baselines :func:`leg_baseline`, :func:`standing_baseline` and :func:`walking_baseline` are
the analytic controllers (constant optimal torques; the servo constraint (1.7) with hip-point
stabilization; support switching at θ = 0 with that servo on the support leg). The
servo baselines read the full MuJoCo state (``env.physics``), not only the observation, as the
controllers of ``legval.experiments.biped.standing`` and ``legval.experiments.biped.walking`` do.
"""

from __future__ import annotations

import collections
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import legval.sim  # noqa: F401  (sets MUJOCO_GL=egl, when unset, before mujoco and dm_control read it)

# isort: split
import dm_env
import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper
from dm_control.rl import control
from dm_env import specs

from legval.theory import validate
from legval.theory.errors import InvalidParameterError, ModelError, SimulationDivergedError
from legval.theory.static_force import LegParams, check_gamma, contact_force

Policy = Callable[[dm_env.TimeStep], np.ndarray]
#: an action spec of this module's form (the static leg's torques), the declared example of check_action
ACTION_SPEC = specs.BoundedArray((2,), float, -np.ones(2), np.ones(2), name="M1,M2 (N m)")
#: an environment built by this module (or any dm_control environment)
ENV = validate.Instance(control.Environment)


@validate.internal("dm_control's Physics of a legval model")
class Physics(dm_mujoco.Physics):
    """dm_control physics that measures the contact forces inside each step.

    dm_control's (legacy) step is ``mj_step2`` then ``mj_step1``; ``mj_step1`` rebuilds the
    contact list of the new state before its forces are solved, so forces read after a step
    would pair the new contacts with the old solve. Here each sub-step calls ``measure(physics)``
    between the two halves, when the solved forces and the contacts belong to the same state.
    MuJoCo warnings (NaN, unstable state) raise :class:`~legval.theory.errors.SimulationDivergedError`.
    """

    measure: Callable[[Physics], None] | None = None

    @validate.internal("dm_control's stepping: the environment passes its own count")
    def step(self, nstep: int = 1) -> None:
        m, d = self.model.ptr, self.data.ptr
        if m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
            raise InvalidParameterError("envs: RK4 has no split step (mj_step1/mj_step2); use "
                                        "implicitfast, implicit or Euler")
        try:
            with self.check_invalid_state():
                for _ in range(nstep):
                    mujoco.mj_step2(m, d)
                    if self.measure is not None:
                        self.measure(self)
                    mujoco.mj_step1(m, d)
        except control.PhysicsError as exc:  # MuJoCo warnings (NaN, bad qacc ...): legval's error type
            raise SimulationDivergedError(f"envs: MuJoCo diverged at t = {d.time:.6g} s: {exc}") from exc


@validate.declare(action=validate.Checked(),
                  spec=validate.Instance(specs.BoundedArray, ACTION_SPEC))
def check_action(action: Any, spec: specs.BoundedArray) -> np.ndarray:
    """``action`` as a float array, after checking it against ``spec``: its shape, finite real
    entries, each within [minimum, maximum] exactly (no clipping: an action outside the spec is
    an error, not a silently changed command).

    Args:
        action: the policy's action (torques N·m or forces N, as the environment's spec says).
        spec: the environment's ``action_spec()``.

    Raises:
        InvalidParameterError: naming the entry, its value and the bound it violates.
    """
    try:  # real entries only: a complex action is not cast (its imaginary part dropped), nor a bool one
        a = np.asarray(validate.reals("envs: the action", action, finite=False), dtype=float)
    except InvalidParameterError as exc:
        raise InvalidParameterError(f"{exc}; it must be a real array of shape {spec.shape} ({spec.name})"
                                    ) from None
    if a.shape != spec.shape:
        raise InvalidParameterError(f"envs: the action must have shape {spec.shape} ({spec.name}); "
                                    f"got shape {a.shape}")
    bad = ~np.isfinite(a) | (a < spec.minimum) | (a > spec.maximum)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise InvalidParameterError(
            f"envs: action[{i}] = {float(a[i])!r} is outside the action spec [{spec.minimum[i]:.6g}, "
            f"{spec.maximum[i]:.6g}] ({spec.name}); actions are checked, not clipped")
    return a


#: the dm-control release made for each MuJoCo minor release: dm-control's generated bindings follow
#: MuJoCo's structs, so an older dm-control fails inside them on a newer MuJoCo (1.0.52 on 4.2.0:
#: ``'MjModel' object has no attribute 'efm0_L'``); dm-control states its own MuJoCo floor, not this
DM_CONTROL_FOR_MUJOCO = {"4.0": "1.0.52", "4.1": "1.0.53", "4.2": "1.0.54"}


def _release(version: str) -> tuple[int, ...]:
    return tuple(int(p) for p in version.split(".")[:3] if p.isdigit())


@validate.declare(mujoco_version=validate.Text("3.3.7"), dm_control_version=validate.Text("1.0.34"))
def check_dm_control(mujoco_version: str, dm_control_version: str) -> None:
    """Raise :class:`~legval.theory.errors.ModelError` when ``dm_control_version`` predates the
    dm-control made for ``mujoco_version`` (:data:`DM_CONTROL_FOR_MUJOCO`; a MuJoCo release it does not
    list is not checked).

    Args:
        mujoco_version, dm_control_version: release strings, e.g. ``"4.2.0"`` and ``"1.0.54"``.
    """
    need = DM_CONTROL_FOR_MUJOCO.get(".".join(mujoco_version.split(".")[:2]))
    if need is not None and _release(dm_control_version) < _release(need):
        raise ModelError(f"dm-control {dm_control_version} does not match mujoco {mujoco_version}: its "
                         f"bindings need dm-control >= {need} (pip install 'dm-control>={need}')")


def _physics(model: mujoco.MjModel) -> Physics:
    from importlib.metadata import version

    check_dm_control(mujoco.__version__, version("dm_control"))
    return Physics.from_model(wrapper.MjModel(model))


#: bytes one time step of an episode's record takes in :func:`run_episode` (observations, action,
#: reward, discount, time: a few tens of floats), for the cap on ``time_limit``
EPISODE_BYTES_PER_STEP = 512


def _time_limit(time_limit: object, timestep: float) -> float:
    """A finite episode length > 0 whose steps' records fit in the record budget (checked when
    the environment is built, before its model)."""
    validate.steps("envs: time_limit", time_limit, timestep, EPISODE_BYTES_PER_STEP)
    return float(time_limit)  # type: ignore[arg-type]


def _contact(contact: object) -> Any:
    from legval.models.contact import ContactSettings

    if contact is None:
        return ContactSettings()
    if not isinstance(contact, ContactSettings):
        raise InvalidParameterError(f"envs: contact must be a ContactSettings or None; got "
                                    f"{validate.typed(contact)}")
    return contact


def _gains(gains: object) -> Any:
    from legval.controllers.servo import ServoGains

    if gains is not None and not isinstance(gains, ServoGains):
        raise InvalidParameterError(f"envs: gains must be a ServoGains or None; got {validate.typed(gains)}")
    return gains


@validate.record
@dataclass(frozen=True)
class Episode:
    """The observations, actions and rewards of one episode (arrays stacked over time).

    ``observations[k]`` is the k-th time step's observation (k = 0 is ``reset``);
    ``actions[k]`` and ``rewards[k]`` belong to the step from k to k + 1.

    Attributes:
        observations: {name: array (n_steps + 1, ...)} (mixed units: m, rad, m/s, N — each key's
            own, as documented by the environment's observation spec).
        actions: (n_steps, n_actions), in the action spec's units (N·m, N).
        rewards, discounts: (n_steps,) (dimensionless).
        time: simulated time of each observation (s), (n_steps + 1,).
    """

    observations: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray
    discounts: np.ndarray
    time: np.ndarray  # s, of each observation


@validate.declare(env=ENV, policy=validate.Instance(Callable))
def run_episode(env: control.Environment, policy: Policy) -> Episode:
    """Run one episode of ``env`` under ``policy(time_step) -> action``; return its record.

    Args:
        env: a legval environment (:func:`static_leg`, :func:`standing`, :func:`walking`).
        policy: called with each ``dm_env.TimeStep``; returns the action.
    """
    ts = env.reset()
    obs, acts, rews, disc, times = [ts.observation], [], [], [], [env.physics.data.time]
    while not ts.last():
        a = np.asarray(policy(ts), float)
        ts = env.step(a)
        acts.append(a)
        rews.append(ts.reward)
        disc.append(ts.discount)
        obs.append(ts.observation)
        times.append(env.physics.data.time)
    stacked = {k: np.stack([o[k] for o in obs]) for k in obs[0]}
    return Episode(stacked, np.array(acts), np.array(rews, float), np.array(disc, float), np.array(times))


# --------------------------------------------------------------------------------------------
# The static leg (Bolotnik & Kumakshev 1997)
# --------------------------------------------------------------------------------------------

@validate.self_checked
class StaticLegTask(control.Task):
    """The two-link leg with its foot on the plane at (x, −h); the policy sets the joint torques.

    Each episode starts from the exact static start of ``legval.sim.static.simulate_static``:
    the IK pose with the contact pre-loaded to the rigid normal force (1.20) of the
    ``preload_torques`` (default the optimal torques of Problem 2.1 as every static run takes them,
    :func:`legval.sim.static.held_optimum`: M1*, M2*, moved 1e-10 inside the friction cone on a friction
    edge).

    Args:
        params: the leg (SI). x: foot position along the plane (m). gamma: knee bend, +1 or −1.
        preload_torques: (M1, M2) whose rigid normal force pre-loads the contact (N·m), or None.
        settings: contact settings or preset name of ``legval.models.leg``.
    """

    def __init__(self, params: LegParams, x: float, gamma: int,
                 preload_torques: tuple[float, float] | None = None, settings: Any = "chosen"):
        from legval.models.leg import resolve_settings, static_pose

        if not isinstance(params, LegParams):
            raise InvalidParameterError(f"envs: params must be a LegParams; got {validate.typed(params)}")
        x, gamma = validate.real("x", x, unit="m"), check_gamma(gamma)
        self.params, self.x, self.gamma = params, x, gamma
        self.pose = static_pose(params, x, gamma)  # validates the pose (typed errors)
        self.settings = resolve_settings(settings)
        if preload_torques is None:
            from legval.sim.static import held_optimum

            held = held_optimum(params, x, gamma)
            preload_torques = (float(held.M1), float(held.M2))
        if not (isinstance(preload_torques, tuple | list | np.ndarray) and len(preload_torques) == 2):
            raise InvalidParameterError(f"envs: preload_torques must be two torques (M1, M2) in N·m; got "
                                        f"{validate.typed(preload_torques)}")
        self.preload_torques = tuple(validate.real(f"preload_torques[{i}]", v, unit="N·m")
                                     for i, v in enumerate(preload_torques))
        self._force = np.zeros(2)
        self._x0 = math.nan

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def initialize_episode(self, physics: Physics) -> None:
        from legval.controllers.constant import ConstantTorques
        from legval.sim.static import contact_force_paper, preload

        m, d = physics.model.ptr, physics.data.ptr
        M1, M2 = self.preload_torques
        N_rigid = float(contact_force(self.params, self.x, self.gamma, M1, M2)[1])
        preload(m, d, self.params, self.pose, ConstantTorques(M1, M2), N_rigid)
        F, N, _ = contact_force_paper(m, d)
        self._force = np.array([F, N])
        self._x0 = self.foot_x(physics)
        physics.measure = self._measure

    def _measure(self, physics: Physics) -> None:
        from legval.sim.static import contact_force_paper

        F, N, _ = contact_force_paper(physics.model.ptr, physics.data.ptr)
        self._force = np.array([F, N])

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def foot_x(self, physics: Physics) -> float:
        """Paper x of the foot sphere's centre (m), as ``legval.sim.static`` measures slip."""
        from legval.sim.static import foot_x

        return foot_x(physics.model.ptr, physics.data.ptr)

    def _foot_speed(self, physics: Physics) -> float:
        from legval.models.leg import bind

        m, d = physics.model.ptr, physics.data.ptr
        b = bind(m)
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, b.foot_body, vel, 0)
        rot = d.xmat[b.plane_frame].reshape(3, 3)
        return float((rot.T @ vel[3:])[1])

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def action_spec(self, physics: Physics) -> specs.BoundedArray:
        lim = np.array([self.params.M1max, self.params.M2max])
        return specs.BoundedArray((2,), float, -lim, lim, name="M1,M2 (N m)")

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def before_step(self, action: np.ndarray, physics: Physics) -> None:
        physics.set_control(check_action(action, self.action_spec(physics)))

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def get_observation(self, physics: Physics) -> collections.OrderedDict:
        q = physics.data.ptr.qpos
        return collections.OrderedDict(
            contact_force=self._force.copy(),
            foot_slip=np.array([self.foot_x(physics) - self._x0, self._foot_speed(physics)]),
            joint_angles=np.array([q[0], q[1]]))

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def get_reward(self, physics: Physics) -> float:
        from legval.sim.static import STICK_SPEED

        held = self._force[1] > 0 and abs(self._foot_speed(physics)) <= STICK_SPEED
        return float(self._force[0]) if held else 0.0


@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"),
                       time_limit=validate.Real(unit="s"))
def static_leg(params: LegParams, x: float, gamma: int, *, time_limit: float = 1.5,
               preload_torques: tuple[float, float] | None = None,
               settings: Any = "chosen") -> control.Environment:
    """The static two-link leg as a ``dm_control.rl.control.Environment``.

    Args:
        params: the leg (SI). x: foot position (m). gamma: knee bend ±1.
        time_limit: episode length (s); the default is ``legval.sim.static``'s settle + hold window.
        preload_torques: the torques (N·m) whose rigid normal force pre-loads the contact at
            reset (default: the optimum M1*, M2*, i.e. the baseline's).
        settings: contact settings or preset name of ``legval.models.leg``.

    Raises:
        UnreachableFootError, SingularConfigurationError, ModelError: bad pose (before MuJoCo).
    """
    from legval.models.leg import build

    task = StaticLegTask(params, x, gamma, preload_torques, settings)
    limit = _time_limit(time_limit, task.settings.timestep)
    physics = _physics(build(params, x, gamma, task.settings))
    return control.Environment(physics, task, time_limit=limit, n_sub_steps=1)


@validate.declare(env=ENV)
def leg_baseline(env: control.Environment) -> Policy:
    """The analytic baseline: the constant optimal torques of Problem 2.1 as every static run takes them
    (:func:`legval.sim.static.held_optimum`: M1*, M2*, on a friction edge moved 1e-10 inside the cone, where
    F = μN exactly is a limiting equilibrium that round-off decides).

    Args:
        env: an environment of :func:`static_leg`.
    """
    from legval.sim.static import held_optimum

    task: StaticLegTask = env.task
    held = held_optimum(task.params, task.x, task.gamma)
    action = np.array([float(held.M1), float(held.M2)])
    return lambda ts: action


# --------------------------------------------------------------------------------------------
# The standing biped (Beletsky & Golubitskaya)
# --------------------------------------------------------------------------------------------

#: bound of the biped's actions in body weights: each hip torque within ±ACTION_LIMIT·Mg(H + ρ)
#: (the weight's moment at the arm H + ρ), each leg force within ±ACTION_LIMIT·Mg. Measured, the
#: analytic baselines of the standing, lift-off and walking episodes use at most 0.34, 0.69 and
#: 1.09 of the hip unit and 0.99, 0.61 and 1.32 of the leg unit: ten leaves them a wide margin,
#: and an action beyond it is no command a body of that weight can carry out at rest
ACTION_LIMIT = 10.0


@validate.self_checked
class StandingTask(control.Task):
    """The biped on its support leg 1 (foot at S = (d, 0)), started at (θ0, ω0) as in
    ``legval.sim.biped.simulate_standing``: O = (0, H) at rest, the foot pre-loaded so the
    contact starts in equilibrium with the servo's first control.

    Args:
        params: ``legval.theory.standing.BipedParams`` (SI). theta0: initial θ (rad).
        omega0: initial dθ/dt (rad/s). gains: the baseline's servo gains.
        contact: ``legval.models.contact.ContactSettings`` (default: the chosen ones).
    """

    def __init__(self, params: Any, theta0: float, omega0: float, gains: Any = None, contact: Any = None):
        from legval.sim.biped import check_start

        check_start(params, theta0, omega0)  # LiftOffAtStartError before MuJoCo
        self.params, self.theta0, self.omega0 = params, float(theta0), float(omega0)
        self.gains = _gains(gains)
        self.contact = _contact(contact)
        self.servo = None
        self._forces = np.zeros((2, 2))

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def initialize_episode(self, physics: Physics) -> None:
        from legval.controllers.servo import StandingServo
        from legval.sim.biped import initial_state

        m, d = physics.model.ptr, physics.data.ptr
        self.servo = StandingServo(m, self.params, support=1, gains=self.gains)
        initial_state(m, d, self.params, self.theta0, self.omega0, self.servo)
        self._measure(physics)
        physics.measure = self._measure

    def _measure(self, physics: Physics) -> None:
        from legval.models.biped import bind
        from legval.sim.biped import support_force

        m, d = physics.model.ptr, physics.data.ptr
        feet = bind(m).foot_geom
        self._forces = np.array([support_force(m, d, feet[k]) for k in (1, 2)])

    @property
    def contact_forces(self) -> np.ndarray:
        """(2, 2): ground force on foot 1 and foot 2, (F_Y, F_Z) in N(Y, Z), N, of the last step."""
        return self._forces.copy()

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def action_spec(self, physics: Physics) -> specs.BoundedArray:
        """Hip torques within ±:data:`ACTION_LIMIT`·Mg(H + ρ) N·m, leg forces within
        ±:data:`ACTION_LIMIT`·Mg N, in the actuator order of ``legval.models.biped``."""
        m = physics.model.ptr
        names = [m.actuator(i).name for i in range(m.nu)]
        p = self.params
        weight = p.M * p.g
        lim = np.array([ACTION_LIMIT * weight * ((p.H + p.rho) if n.startswith("hip") else 1.0)
                        for n in names])
        return specs.BoundedArray((m.nu,), float, -lim, lim,
                                  name=f"{','.join(names)} (N m for hips, N for knees)")

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def before_step(self, action: np.ndarray, physics: Physics) -> None:
        physics.set_control(check_action(action, self.action_spec(physics)))

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def get_observation(self, physics: Physics) -> collections.OrderedDict:
        from legval.models.biped import bind

        m, d = physics.model.ptr, physics.data.ptr
        b = bind(m)
        ith = b.qpos["theta"]
        return collections.OrderedDict(
            theta=np.array(d.qpos[ith]), omega=np.array(d.qvel[b.dof["theta"]]),
            contact_forces=self._forces.copy(),
            hip=np.array([d.qpos[b.qpos["body_y"]], d.qpos[b.qpos["body_z"]]]))

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def get_reward(self, physics: Physics) -> float:
        return 1.0 if self._forces[0, 1] > 0 else 0.0

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def get_termination(self, physics: Physics) -> float | None:
        return 0.0 if not self._forces[0, 1] > 0 else None  # lift-off ends the episode


@validate.self_checked(theta0=validate.Real(unit="rad"), omega0=validate.Real(unit="rad/s"),
                       time_limit=validate.Real(unit="s"))
def standing(params: Any, theta0: float, omega0: float, *, time_limit: float = 1.0, gains: Any = None,
             contact: Any = None) -> control.Environment:
    """The biped standing on one leg as a ``dm_control.rl.control.Environment``.

    Args:
        params: ``legval.theory.standing.BipedParams`` (SI; ``leg_mass``, ``mu`` set the model).
        theta0: initial θ (rad, paper's convention). omega0: initial dθ/dt (rad/s).
        time_limit: episode length (s). gains: ``legval.controllers.servo.ServoGains`` of the baseline.
        contact: ``legval.models.contact.ContactSettings`` (default: the chosen ones).

    Raises:
        LiftOffAtStartError: R_z ≤ 0 or Φ = 0 at the start (1.8), (1.3), before MuJoCo.
    """
    from legval.models.biped import build

    task = StandingTask(params, theta0, omega0, gains, contact)
    limit = _time_limit(time_limit, task.contact.timestep)
    physics = _physics(build(params, task.contact))
    return control.Environment(physics, task, time_limit=limit, n_sub_steps=1)


@validate.declare(env=ENV)
def standing_baseline(env: control.Environment) -> Policy:
    """The analytic baseline: the servo constraint (1.7) feedforward with hip-point
    stabilization (``legval.controllers.servo.StandingServo``), evaluated on the env's MuJoCo state.

    Args:
        env: an environment of :func:`standing`.
    """
    return _state_policy(env, lambda: None if env.task.servo is None else env.task.servo.control)


def _state_policy(env: control.Environment,
                  controller: Callable[[], Callable[[mujoco.MjModel, mujoco.MjData], None] | None]
                  ) -> Policy:
    """A policy that runs ``controller()(model, data)`` (which sets ``data.ctrl``) on the env's
    MuJoCo state and returns the ctrl; ``controller`` is looked up at each call because the
    task builds its controller at every reset. Before the first reset there is no controller
    and no state: the policy returns zeros, which the fresh env's first ``step`` ignores (it
    resets, as dm_env specifies)."""
    physics = env.physics

    def policy(ts: dm_env.TimeStep) -> np.ndarray:
        d = physics.data.ptr
        ctrl = controller()
        if ctrl is None:  # a fresh env: its first step() resets it and ignores the action
            return np.zeros(physics.model.ptr.nu)
        ctrl(physics.model.ptr, d)
        return d.ctrl.copy()

    return policy


# --------------------------------------------------------------------------------------------
# The walking biped (Beletsky & Golubitskaya §5)
# --------------------------------------------------------------------------------------------

@validate.self_checked
class WalkingTask(StandingTask):
    """The biped walking in place, started as ``legval.sim.walking.simulate_walking``: θ = 0,
    θ' = ω0, the first support leg 2 for ω0 > 0 (leg 1 otherwise), its foot pre-loaded.

    Args:
        params: ``legval.theory.standing.BipedParams`` (SI). omega0: θ' at θ = 0 (rad/s).
        gains: the baseline's servo gains. contact: ``legval.models.contact.ContactSettings``.
        lead: swing-leg extension lead before the predicted crossing (s).
        retract: swing-leg retraction (m).
    """

    def __init__(self, params: Any, omega0: float, gains: Any = None, contact: Any = None,
                 lead: float = 0.1, retract: float = 0.03):
        from legval.controllers.walking import check_swing
        from legval.sim.walking import check_walking_inputs

        check_walking_inputs(params, omega0, 1)  # typed errors before MuJoCo
        self.params, self.omega0, self.gains = params, float(omega0), _gains(gains)
        self.lead, self.retract = check_swing(lead, retract)
        self.contact = _contact(contact)
        self.controller = None
        self._forces = np.zeros((2, 2))

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def initialize_episode(self, physics: Physics) -> None:
        from legval.controllers.walking import WalkingController
        from legval.sim.walking import initial_walking_state

        m, d = physics.model.ptr, physics.data.ptr
        self.controller = WalkingController(m, self.params, support=2 if self.omega0 > 0 else 1,
                                            gains=self.gains, lead=self.lead, retract=self.retract)
        self.controller.predict_next(0.0, self.omega0)
        initial_walking_state(m, d, self.params, self.omega0, self.controller)
        self._measure(physics)
        physics.measure = self._measure

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def get_reward(self, physics: Physics) -> float:
        return 1.0 if np.any(self._forces[:, 1] > 0) else 0.0

    @validate.internal("a dm_control Task hook: the environment calls it with its own physics")
    def get_termination(self, physics: Physics) -> float | None:
        from legval.models.biped import bind
        from legval.sim.walking import fall

        m, d, ctrl = physics.model.ptr, physics.data.ptr, self.controller
        q = bind(m).qpos
        drift = math.hypot(d.qpos[q["body_y"]], d.qpos[q["body_z"]])
        r_z = self._forces[ctrl.support - 1, 1]  # the support foot's normal force
        return 0.0 if fall(r_z, d.time, ctrl.switch_times, drift) is not None else None


@validate.self_checked(omega0=validate.Real(unit="rad/s"), time_limit=validate.Real(unit="s"),
                       lead=validate.Real(unit="s"), retract=validate.Real(unit="m"))
def walking(params: Any, omega0: float, *, time_limit: float = 2.0, gains: Any = None, contact: Any = None,
            lead: float = 0.1, retract: float = 0.03) -> control.Environment:
    """The biped walking in place as a ``dm_control.rl.control.Environment``.

    Args:
        params: ``legval.theory.standing.BipedParams`` (SI). omega0: θ' at the start θ = 0 (rad/s).
        time_limit: episode length (s). gains: the baseline's servo gains.
        lead: swing-leg extension lead before the predicted crossing (s).
        retract: swing-leg retraction (m) (both of the baseline, ``legval.controllers.walking``).
        contact: ``legval.models.contact.ContactSettings``.

    Raises:
        InvalidParameterError, LiftOffAtStartError: as ``simulate_walking``, before MuJoCo.
    """
    from legval.models.biped import build

    task = WalkingTask(params, omega0, gains=gains, contact=contact, lead=lead, retract=retract)
    limit = _time_limit(time_limit, task.contact.timestep)
    physics = _physics(build(params, task.contact))
    return control.Environment(physics, task, time_limit=limit, n_sub_steps=1)


@validate.declare(env=ENV)
def walking_baseline(env: control.Environment) -> Policy:
    """The analytic baseline: ``legval.controllers.walking.WalkingController`` (support switching at
    θ = 0, servo (1.7) on the support leg, timed swing leg), on the env's MuJoCo state.

    Args:
        env: an environment of :func:`walking`.
    """
    return _state_policy(env, lambda: None if env.task.controller is None else env.task.controller.control)
