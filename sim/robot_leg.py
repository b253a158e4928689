"""A real robot's leg: its exact static traction limit from its own MJCF.

Public API (a contract)::

    from legval import RobotLeg
    leg = RobotLeg.from_mjcf(path, foot="FR", pose=None)
    opt = leg.max_friction(x, mu=0.6, delta=0.0, h=None, direction=+1, n_max=None)
    run = leg.simulate(x, mu=0.6, delta=0.0, h=None, contact="legval", scale=1.0)

The leg in its sagittal plane is the two-link leg of Bolotnik & Kumakshev (1997) with the hip held
(the trunk fixed and level), a round foot and an asymmetric torque box;
:mod:`legval.theory.robot_leg` solves it, :mod:`legval.models.robot_leg` reads it from the file.

Frames: the plane is normal to the trunk's z, x is the trunk's +x, and the plane rises toward +x at
δ: gravity in the trunk's frame is (−g sin δ, 0, −g cos δ). F and N are the ground's force on the
foot, F along +x and N along the plane's normal; torques and angles are in each MJCF joint's own
sign. The contact point lies at (x, −h) from the hip-pitch axis, so a sphere foot's centre is at
(x, −h + r).

A site foot is a point: :meth:`RobotLeg.max_friction` gives its traction limit, but MuJoCo cannot
touch a plane with a point, so the simulations (``simulate``, ``simulate_torques``, ``threshold``,
``start_hold``) run it as a massless sphere of radius ``site_radius`` (default :data:`SITE_RADIUS`)
centred at the site (:meth:`RobotLeg.sphere_foot`) and compare with that round foot's own optimum
(the run's ``optimum`` and ``foot_radius`` say which). The sphere moves F* by first order in r: on
the test quadruped with a site foot (tests/models/robots/quadruped_offset.xml, foot LF_toe, μ = 0.6,
x ∈ [−0.1, 0.1] m) |F*_sphere/F*_point − 1| ≤ 0.32 % at r = 1 mm with the same joint pose (the
default h, the plane moved down by r), ≤ 0.47 % at the same h; ≈ 3.2 r/m in both directions, i.e. of
the order r/h (h = 0.351 m).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from legval.models.leg import CHOSEN
from legval.models.robot_leg import HoldBinding, LegBinding, bind_leg, build_hold, set_penetration
from legval.sim import MUJOCO_STATE
from legval.sim.static import (
    EDGE_MARGIN,
    HOLD_TIME,
    LAM_MAX_CAP,
    SETTLE_TIME,
    STICK_DISPLACEMENT,
    STICK_SPEED,
    bisect_threshold,
    check_durations,
    require_pressing,
)
from legval.theory import validate
from legval.theory.errors import InvalidParameterError, ModelError, SimulationDivergedError
from legval.theory.robot_leg import (
    LegStatics,
    TorqueBox,
    TractionPath,
    TractionRegime,
    check_direction,
    check_n_max,
    leg_max_friction,
    leg_statics,
    sagittal_pose,
    torques_on_path,
    traction_path,
)
from legval.theory.static_force import foot_positions

#: the default radius (m) of the sphere a site foot is simulated with: 1 mm, small against a robot's
#: shank (0.1–0.3 m) and its hip height, so F* moves by ~ r/h ≈ 0.3 % (see the module docstring)
SITE_RADIUS = 1e-3
#: the largest site_radius as a fraction of l2: the sphere stands for the site's point; a tenth of the
#: shank is already a different (round) foot, whose F* differs by several per cent
SITE_RADIUS_MAX = 0.1


@validate.record
@dataclass(frozen=True)
class RobotLegOptimum:
    """The traction limit at each contact position (arrays shaped like x; NaN where there is none).

    Attributes:
        x: contact positions along the trunk's x from the hip axis (m). h: hip height (m).
        F, N: the ground's force on the foot (N): F along +x (≤ 0 for direction −1), N normal.
        N_min, N_max, N_unique: the range of N* over the optimal set (N) and whether it is a point;
            where it is not (the normal force through the hip axis, x = 0), N is N_min.
        hip_torque, knee_torque: what the joints must give to hold (F, N) at rest (N·m, MJCF sign).
        q_hip, q_knee: the MJCF joint angles of the pose (rad).
        regime: object array of :class:`~legval.theory.robot_leg.TractionRegime`.
        in_range: the pose is inside both joints' ranges.
        feasible: an optimum exists and the pose is inside the ranges.
        mu, delta, direction, n_max: the case (n_max = inf without a cap).
    """

    x: np.ndarray
    h: float
    F: np.ndarray
    N: np.ndarray
    N_min: np.ndarray
    N_max: np.ndarray
    N_unique: np.ndarray
    hip_torque: np.ndarray
    knee_torque: np.ndarray
    q_hip: np.ndarray
    q_knee: np.ndarray
    regime: np.ndarray
    in_range: np.ndarray
    feasible: np.ndarray
    mu: float
    delta: float
    direction: int
    n_max: float


@validate.record
@dataclass(frozen=True)
class RobotLegRun:
    """One static hold of the robot's leg in MuJoCo (SI units).

    Attributes:
        sticks: the foot held (slip speed ≤ STICK_SPEED over the hold window, |slip_m| ≤
            STICK_DISPLACEMENT, in contact at the end).
        F, N: the ground's force on the foot at the end (N), F along the trunk's +x, N normal.
        slip_m: the foot's displacement along x from the start to the end (m).
        slip_speed: over the hold window (m/s).
        F_rigid, N_rigid: the rigid prediction (1.20) for the applied torques (N).
        lam: the rigid s·F/(μN) of the applied torques (1 on the friction cone).
        hip_torque, knee_torque: the torques applied (N·m, MJCF sign).
        penetration: the pre-load ε (m). contact: "legval" or "shipped". timestep: s.
        foot_radius: the simulated foot's radius (m): the file's sphere or capsule, or for a site
            foot the sphere it was simulated with (``site_radius``).
        optimum: the optimum the run started from (that foot's: a site foot's sphere-foot optimum).
    """

    sticks: bool
    F: float
    N: float
    slip_m: float
    slip_speed: float
    F_rigid: float
    N_rigid: float
    lam: float
    hip_torque: float
    knee_torque: float
    penetration: float
    contact: str
    timestep: float
    foot_radius: float
    optimum: RobotLegOptimum


@validate.record
@dataclass(frozen=True)
class HoldStart:
    """A built and pre-loaded static hold (see :meth:`RobotLeg.start_hold`): the model, its data at
    the static start (torques in ``data.ctrl``), its ids, the optimum whose pose it is, the rigid
    (F, N) of the torques (N), the pre-load's penetration (m) and the simulated foot's radius (m)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    hold: HoldBinding
    optimum: RobotLegOptimum
    F_rigid: float
    N_rigid: float
    penetration: float
    foot_radius: float


@validate.record
@dataclass(frozen=True)
class RobotLegThreshold:
    """The simulation's stick/slip threshold on :meth:`RobotLeg.threshold_path` (rigid: λ = 1).

    Attributes:
        x, direction, contact: the case. regime: the optimum's. path: how the torques move past it.
        F_star, N_star: the optimum (N). lam_optimum: its rigid s·F/(μN) (1 on a friction edge).
        lam_stick, lam_slip: the bracket the bisection ended with (NaN if undetermined).
        held_sticks: the foot held under :meth:`RobotLeg.held_torques` (the verdict on the optimum).
        held: that run (None if it diverged or could not start).
        runs: simulations used. foot_radius: the simulated foot's radius (m; a site's sphere).
    """

    x: float
    direction: int
    contact: str
    regime: TractionRegime
    path: str
    F_star: float
    N_star: float
    lam_optimum: float
    lam_stick: float
    lam_slip: float
    held_sticks: bool
    held: RobotLegRun | None
    runs: int
    foot_radius: float


@validate.internal(MUJOCO_STATE)
def hold_contact_force(model: mujoco.MjModel, data: mujoco.MjData,
                   hold: HoldBinding) -> tuple[float, float, bool]:
    """(F, N, touching): the plane's force on the foot in the trunk's (= world) frame, summed over the
    foot–plane contacts."""
    total = np.zeros(3)
    found = False
    f6 = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        pair = {int(c.geom1), int(c.geom2)}
        if pair != {hold.foot_geom, hold.plane_geom}:
            continue
        found = True
        mujoco.mj_contactForce(model, data, i, f6)
        f = np.asarray(c.frame).reshape(3, 3).T @ f6[:3]  # force of geom1 on geom2, world
        total += -f if int(c.geom1) == hold.foot_geom else f
    return float(total[0]), float(total[2]), found


@validate.internal(MUJOCO_STATE)
def hold_foot_x(data: mujoco.MjData, hold: HoldBinding) -> float:
    return float(data.geom_xpos[hold.foot_geom][0])


def _reset(model: mujoco.MjModel, data: mujoco.MjData, hold: HoldBinding, tau: np.ndarray) -> None:
    mujoco.mj_resetData(model, data)
    data.qpos[:] = hold.qpos
    data.ctrl[hold.hip_actuator], data.ctrl[hold.knee_actuator] = tau
    mujoco.mj_forward(model, data)


def _preload(model: mujoco.MjModel, data: mujoco.MjData, hold: HoldBinding, tau: np.ndarray,
             N_target: float) -> float:
    """The penetration ε (m) whose first contact force has normal component ``N_target`` (Brent's
    method to 1e-13 relative, as :func:`legval.sim.static.preload`); 0 if touching already presses
    harder. Leaves the model and data at the pre-loaded start."""
    from scipy.optimize import brentq

    def residual(eps: float) -> float:
        set_penetration(model, hold, eps)
        _reset(model, data, hold, tau)
        return hold_contact_force(model, data, hold)[1] - N_target

    if residual(0.0) >= 0:
        return 0.0
    lo, hi = 0.0, 1e-7
    while residual(hi) < 0:
        lo, hi = hi, 2 * hi
        if hi > 0.05:
            raise ModelError(f"no penetration below 5 cm gives N = {N_target:.6g} N: the contact is too soft")
    eps = brentq(residual, lo, hi, xtol=1e-16, rtol=1e-13, maxiter=200)
    residual(eps)
    return float(eps)


def _step(model: mujoco.MjModel, data: mujoco.MjData, n: int, chunk: int = 250) -> None:
    done = 0
    while done < n:
        k = min(chunk, n - done)
        mujoco.mj_step(model, data, nstep=k)
        done += k
        bad = [mujoco.mjtWarning(i).name for i in range(len(data.warning)) if data.warning[i].number > 0]
        if bad or not np.all(np.isfinite(data.qpos)):
            finite = bool(np.all(np.isfinite(data.qpos)))
            raise SimulationDivergedError(f"the robot leg's hold diverged at t = {data.time:.4g} s: MuJoCo "
                                          f"warnings {bad}, finite qpos: {finite}")


CONTACTS = ("legval", "shipped")


@validate.declare(contact=validate.Checked(CONTACTS[0]))
def check_contact(contact: str) -> str:
    """``contact`` must be one of :data:`CONTACTS`."""
    return validate.choice("contact", contact, CONTACTS)


def _torques(hip_torque: float, knee_torque: float) -> np.ndarray:
    return np.array([validate.real("hip_torque", hip_torque, unit="N·m"),
                     validate.real("knee_torque", knee_torque, unit="N·m")])


@validate.self_checked
class RobotLeg:
    """One leg of a robot's MJCF, bound once (see :meth:`from_mjcf`).

    Attributes (read from the file at the reference pose, trunk level):
        hip_joint, knee_joint: joint names. l1: hip axis → knee axis (m). l2: knee axis → foot
        centre (m). m1, m2: link masses (kg). com1, com2: mass centres (a, b) in the paper's link
        frames (m; link 2's frame along knee → foot centre). foot_radius (m, 0 for a site).
        hip_range, knee_range (rad). hip_torque, knee_torque: (lo, hi) N·m in the MJCF sign.
        hip_height: hip axis → the plane tangent to the foot (m). mass: the whole robot (kg).

    Args:
        binding: the leg's :class:`~legval.models.robot_leg.LegBinding` (made by :meth:`from_mjcf`).
    """

    def __init__(self, binding: LegBinding) -> None:
        if not isinstance(binding, LegBinding):
            raise InvalidParameterError(f"RobotLeg needs a LegBinding (use RobotLeg.from_mjcf); got "
                                        f"{type(binding).__name__}")
        self.binding = binding

    @classmethod
    @validate.self_checked(path=validate.FilePath("quadruped_leg.xml"), foot=validate.Text("FR"))
    def from_mjcf(cls, path: str | Path, foot: str, pose: str | Mapping[str, float] | None = None, *,
                  hip: str | None = None, knee: str | None = None) -> RobotLeg:
        """Bind the leg of ``foot`` in the MJCF at ``path``.

        Args:
            path: the robot's MJCF file.
            foot: a geom, site or body name (a body: its sphere or capsule geom farthest from the knee).
            pose: the reference pose: None (the first keyframe, else qpos0), a keyframe name, or
                {joint: angle (rad, m for a slide)} applied on top.
            hip, knee: joint names overriding the search from the foot up (None: searched).
        """
        _, binding = bind_leg(path, foot, pose, hip=hip, knee=knee)
        return cls(binding)

    # the contract's attributes
    @property
    def hip_joint(self) -> str:
        return self.binding.hip_joint

    @property
    def knee_joint(self) -> str:
        return self.binding.knee_joint

    @property
    def l1(self) -> float:
        return self.binding.leg.l1

    @property
    def l2(self) -> float:
        return self.binding.leg.l2

    @property
    def m1(self) -> float:
        return self.binding.leg.m1

    @property
    def m2(self) -> float:
        return self.binding.leg.m2

    @property
    def com1(self) -> tuple[float, float]:
        return self.binding.leg.a1, self.binding.leg.b1

    @property
    def com2(self) -> tuple[float, float]:
        return self.binding.leg.a2, self.binding.leg.b2

    @property
    def foot_radius(self) -> float:
        return self.binding.leg.foot_radius

    @property
    def hip_range(self) -> tuple[float, float]:
        return self.binding.hip_range

    @property
    def knee_range(self) -> tuple[float, float]:
        return self.binding.knee_range

    @property
    def hip_torque(self) -> tuple[float, float]:
        return self.binding.hip_torque

    @property
    def knee_torque(self) -> tuple[float, float]:
        return self.binding.knee_torque

    @property
    def hip_height(self) -> float:
        return self.binding.hip_height

    @property
    def mass(self) -> float:
        return self.binding.mass

    @validate.self_checked
    def sphere_foot(self, site_radius: float = SITE_RADIUS) -> RobotLeg:
        """A site foot simulated as a sphere: the same leg with a massless sphere of radius
        ``site_radius`` (m) centred at the site, its contact point r below the centre. l2 (knee →
        site) and the masses are unchanged; :attr:`hip_height` becomes the site's + r (the plane
        tangent to the sphere at the reference pose), so at the default h the joint angles at a given
        x are the point foot's. Its :meth:`max_friction` is the round foot's optimum that the
        simulations of a site foot compare with.

        Args:
            site_radius: the sphere's radius (m), in (0, :data:`SITE_RADIUS_MAX` × l2].

        Raises:
            InvalidParameterError: the foot is not a site, or site_radius is not in
            (0, :data:`SITE_RADIUS_MAX` × l2].
        """
        b = self.binding
        if b.foot_kind != "site":
            raise InvalidParameterError(f"site_radius applies to a site foot (a point); foot {b.foot!r} is a "
                                        f"{b.foot_kind} of radius {b.leg.foot_radius:g} m")
        r = validate.real(f"site_radius (of the sphere a site foot is simulated with; at most "
                          f"{SITE_RADIUS_MAX:g} l2, small against the shank)", site_radius, lo=0.0,
                          lo_open=True, hi=SITE_RADIUS_MAX * b.leg.l2, unit="m")
        point_height = b.hip_height - b.leg.foot_radius
        leg = replace(b.leg, foot_radius=r)
        return RobotLeg(replace(b, leg=leg, hip_height=point_height + r))

    @validate.self_checked
    def as_simulated(self, site_radius: float | None = None) -> RobotLeg:
        """The leg as the simulations run it: itself for a round foot (a sphere or capsule geom, or a
        site already given its sphere), :meth:`sphere_foot` (``site_radius``, default
        :data:`SITE_RADIUS`) for a site foot.

        Args:
            site_radius: the sphere's radius for a site foot (m), or None (:data:`SITE_RADIUS`).

        Raises:
            InvalidParameterError: site_radius given for a foot that is round already; a bad
            site_radius.
        """
        b = self.binding
        if b.foot_kind == "site" and b.leg.foot_radius == 0.0:
            return self.sphere_foot(SITE_RADIUS if site_radius is None else site_radius)
        if site_radius is not None:
            raise InvalidParameterError(f"site_radius applies to a site foot (a point); foot {b.foot!r} is "
                                        f"round already (radius {b.leg.foot_radius:g} m)")
        return self

    def torque_box(self) -> TorqueBox:
        """The torque box in the paper's sign (hip → M1, knee → M2)."""
        b = self.binding
        for name, (lo, hi) in (("hip", b.hip_torque), ("knee", b.knee_torque)):
            if not (math.isfinite(lo) and math.isfinite(hi)):
                raise ModelError(f"the {name} joint {getattr(b, name + '_joint')!r} has no torque limit "
                                 f"(no actuator forcerange, motor ctrlrange or joint actuatorfrcrange): "
                                 f"the traction limit is unbounded")
        return TorqueBox(*b.hip_torque, *b.knee_torque).flipped(b.hip_sign, b.knee_sign)

    @validate.self_checked
    def max_friction(self, x: float | np.ndarray, mu: float = 0.6, delta: float = 0.0,
                     h: float | None = None, direction: int = 1, n_max: float | None = None,
                     errors: str = "raise") -> RobotLegOptimum:
        """The largest traction F (or −F, direction −1) the leg holds at rest with its contact point
        at (x, −h) from the hip axis, on the plane inclined at δ with friction μ, N ≤ n_max.

        Args:
            x: contact position(s) along the trunk's +x (m). mu: friction coefficient (dimensionless), > 0.
            delta: plane inclination (rad), |δ| < π/2. h: hip height (m), default :attr:`hip_height`.
            direction: +1 or −1. n_max: cap on N (N), e.g. the robot's weight; None for none.
            errors: ``"raise"`` raises on an unreachable or singular x or an infeasible box;
                ``"report"`` flags them per element in ``regime`` (NaN numbers). A pose outside
                the joint ranges is never an error: ``feasible`` is False there.

        Raises:
            InvalidParameterError, UnreachableFootError, SingularConfigurationError,
            InfeasibleTorqueLimitsError, ModelError (a joint without a torque limit).
        """
        b = self.binding
        mu = validate.positive("mu (friction coefficient)", mu)
        delta = validate.real("delta (plane inclination)", delta, lo=-math.pi / 2, hi=math.pi / 2,
                              lo_open=True, hi_open=True, unit="rad")
        if h is None:
            h = b.hip_height
        h = validate.real("h (hip height)", h, lo=b.leg.foot_radius, lo_open=True, unit="m")
        direction = check_direction(direction)
        cap = check_n_max(n_max)
        xa = foot_positions(x)
        pose, opt = leg_max_friction(b.leg, xa, h, b.gamma, delta=delta, mu=mu, box=self.torque_box(),
                                     n_max=n_max, direction=direction, errors=errors)
        q_hip, q_knee = b.joint_angles(pose.q1, pose.q2)
        with np.errstate(invalid="ignore"):
            in_range = ((q_hip >= b.hip_range[0]) & (q_hip <= b.hip_range[1])
                        & (q_knee >= b.knee_range[0]) & (q_knee <= b.knee_range[1]))
        feasible = opt.solved & in_range
        return RobotLegOptimum(
            x=xa, h=float(h), F=opt.F, N=opt.N, N_min=opt.N_min, N_max=opt.N_max, N_unique=opt.N_unique,
            hip_torque=b.hip_sign * opt.M1, knee_torque=b.knee_sign * opt.M2, q_hip=q_hip, q_knee=q_knee,
            regime=opt.regime, in_range=in_range, feasible=feasible, mu=mu, delta=delta, direction=direction,
            n_max=cap)

    def _pose_statics(self, opt: RobotLegOptimum) -> LegStatics:
        """The map (M1, M2) → (F, N) of (1.20) at the optimum's pose (paper sign)."""
        pose = sagittal_pose(self.binding.leg, float(opt.x), opt.h, self.binding.gamma)
        return leg_statics(self.binding.leg, pose, opt.delta)

    @validate.self_checked
    def threshold_path(self, x: float, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
                       direction: int = 1) -> tuple[RobotLegOptimum, TractionPath]:
        """The optimum at x (no cap on N) and the line of torques past it on which the rigid ratio
        λ = s·F/(μN) grows through 1 (:func:`legval.theory.robot_leg.traction_path`, paper sign).

        Args:
            x, mu, delta, h, direction: the optimum's contact position along the trunk's +x (m),
                friction coefficient (dimensionless), plane inclination (rad), hip height (m, None:
                :attr:`hip_height`) and direction ±1 — as :meth:`max_friction`.
        """
        validate.real("x", x, unit="m")
        opt = self.max_friction(float(x), mu=mu, delta=delta, h=h, direction=direction)
        b = self.binding
        M1, M2 = b.hip_sign * float(opt.hip_torque), b.knee_sign * float(opt.knee_torque)
        return opt, traction_path(self._pose_statics(opt), M1, M2, opt.regime[()], opt.mu, opt.direction)

    @validate.self_checked
    def torques_at(self, x: float, lam: float, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
                   direction: int = 1) -> tuple[float, float]:
        """(hip, knee) torques (N·m, MJCF sign) on :meth:`threshold_path` where the rigid s·F/(μN) is λ.

        Args:
            lam: the rigid ratio λ = s·F/(μN) asked (dimensionless), > 0.
            x, mu, delta, h, direction: the optimum's contact position along the trunk's +x (m),
                friction coefficient (dimensionless), plane inclination (rad), hip height (m, None:
                :attr:`hip_height`) and direction ±1 — as :meth:`max_friction`.
        """
        lam = validate.positive("lam (the rigid F/(mu N))", lam, "")
        opt, path = self.threshold_path(x, mu, delta, h, direction)
        M = torques_on_path(self._pose_statics(opt), path, lam, opt.mu, opt.direction)
        b = self.binding
        return float(b.hip_sign * M[0]), float(b.knee_sign * M[1])

    @validate.self_checked
    def held_torques(self, x: float, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
                     direction: int = 1, margin: float = EDGE_MARGIN) -> tuple[float, float]:
        """The torques a simulation of the optimum runs (N·m, MJCF sign), as
        :func:`legval.sim.static.held_optimum`: at a box vertex the optimum's own (inside the
        cone already); on a friction edge the bound torque kept and the free one moved along the
        box edge to λ = 1 − ``margin`` (an optimum exactly on the cone is a limiting equilibrium,
        unstable against slip: :data:`legval.sim.static.EDGE_MARGIN`).

        Args:
            x, mu, delta, h, direction: the optimum's contact position along the trunk's +x (m),
                friction coefficient (dimensionless), plane inclination (rad), hip height (m, None:
                :attr:`hip_height`) and direction ±1 — as :meth:`max_friction`.
            margin: how far inside the cone a friction-edge optimum is held (dimensionless), in [0, 1).
        """
        margin = validate.real("margin", margin, lo=0.0, hi=1.0, hi_open=True, unit="")
        opt, path = self.threshold_path(x, mu, delta, h, direction)
        if path.lam_optimum < 1.0:
            return float(opt.hip_torque), float(opt.knee_torque)
        return self.torques_at(x, 1.0 - margin, mu, delta, h, direction)

    @validate.self_checked
    def simulate(self, x: float, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
                 contact: str = "legval", scale: float = 1.0, *, direction: int = 1,
                 margin: float = EDGE_MARGIN, settle_time: float = SETTLE_TIME,
                 hold_time: float = HOLD_TIME, site_radius: float | None = None) -> RobotLegRun:
        """Hold the optimum in MuJoCo on the robot's own MJCF and judge whether the foot sticks: the
        torques of :meth:`held_torques` (the optimum, λ = 1 − ``margin`` on a friction edge) × ``scale``,
        run by :meth:`simulate_torques`. A site foot is simulated as a sphere of radius
        ``site_radius`` (m, default :data:`SITE_RADIUS`) centred at the site, against that round
        foot's own optimum (:meth:`sphere_foot`; the run's ``foot_radius`` and ``optimum``).

        Args:
            x, mu, delta, h, direction: the optimum's contact position along the trunk's +x (m),
                friction coefficient (dimensionless), plane inclination (rad), hip height (m, None:
                :attr:`hip_height`) and direction ±1 — as :meth:`max_friction`.
            contact: ``"legval"`` (legval's chosen contact settings, ideal hip and knee) or
                ``"shipped"`` (the file's own options, the foot's solref/solimp, joint friction
                loss and damping).
            scale: factor on the held torques (dimensionless; 1: the optimum).
            margin: as :meth:`held_torques` (dimensionless).
            settle_time, hold_time: the settle time and the window of the verdict (s), as
                :meth:`simulate_torques`.
            site_radius: a site foot's sphere radius (m), or None (:data:`SITE_RADIUS`).

        Raises:
            InvalidParameterError: bad arguments (site_radius for a round foot, or outside
            (0, SITE_RADIUS_MAX × l2]), or the pose at x outside the joint ranges.
            ModelError: the rigid N ≤ 0 for the scaled torques. Errors of :meth:`max_friction`.
            SimulationDivergedError.
        """
        scale = validate.real("scale (of the optimum's torques)", scale, unit="")
        check_contact(contact)
        leg = self.as_simulated(site_radius)
        tau = np.array(leg.held_torques(x, mu, delta, h, direction, margin)) * scale
        return leg.simulate_torques(x, float(tau[0]), float(tau[1]), mu, delta, h, contact,
                                    direction=direction, settle_time=settle_time, hold_time=hold_time)

    @validate.self_checked
    def simulate_torques(self, x: float, hip_torque: float, knee_torque: float, mu: float = 0.6,
                         delta: float = 0.0, h: float | None = None, contact: str = "legval", *,
                         direction: int = 1, settle_time: float = SETTLE_TIME,
                         hold_time: float = HOLD_TIME,
                         edit: Callable[[mujoco.MjModel], None] | None = None,
                         site_radius: float | None = None) -> RobotLegRun:
        """Hold the leg in the pose of the optimum at x under the given torques (N·m, MJCF sign) in
        MuJoCo on the robot's own MJCF and judge whether the foot sticks.

        The file is edited with MjSpec (:func:`legval.models.robot_leg.build_hold`): trunk welded
        level at height h over the plane inclined at δ, the other joints held at the reference
        pose, the leg in the optimum's pose, the torques at the two joints (the robot's actuators
        set aside), only this foot touching the plane, friction μ. The contact starts in static
        equilibrium: its penetration is solved so that the first contact force's normal component
        equals the rigid N for the applied torques; the torques act from t = 0, the leg settles for
        ``settle_time`` and the verdict is taken over ``hold_time`` with the thresholds of
        :mod:`legval.sim.static`.

        Args:
            x, mu, delta, h, direction: the optimum's contact position along the trunk's +x (m),
                friction coefficient (dimensionless), plane inclination (rad), hip height (m, None:
                :attr:`hip_height`) and direction ±1 — as :meth:`max_friction`.
            hip_torque, knee_torque: the torques applied at hip pitch and knee (N·m, MJCF sign).
            settle_time: time the leg settles under the torques before the verdict (s), ≥ 0.
            hold_time: the window the verdict is taken over (s), at least one time step.
            contact: ``"legval"`` (legval's chosen contact settings, ideal hip and knee) or
                ``"shipped"`` (the file's own options, the foot's solref/solimp, joint friction
                loss and damping).
            edit: called with the built model before the run (e.g. to vary one of the file's
                contact settings; scripts/robot_leg_contact.py).
            site_radius: for a site foot, the radius (m) of the sphere centred at the site that is
                simulated (default :data:`SITE_RADIUS`); the pose and the rigid prediction are that
                round foot's (:meth:`sphere_foot`). Not for a round foot.

        Raises:
            InvalidParameterError: bad arguments (site_radius as :meth:`simulate`), or the pose at
            x outside the joint ranges.
            ModelError: the rigid N ≤ 0 for the torques. Errors of :meth:`max_friction`.
            SimulationDivergedError.
        """
        check_contact(contact)
        tau = _torques(hip_torque, knee_torque)
        settle_time = validate.real("settle_time", settle_time, lo=0.0, unit="s")
        hold_time = validate.positive("hold_time", hold_time, "s")
        leg = self.as_simulated(site_radius)
        opt = leg.posable_optimum(x, mu, delta, h, direction)
        start = leg._start(opt, tau, contact, edit)
        model, data, hold = start.model, start.data, start.hold
        F_rig, N_rig, eps = start.F_rigid, start.N_rigid, start.penetration
        x0 = hold_foot_x(data, hold)
        dt = model.opt.timestep
        check_durations(settle_time, hold_time, dt)
        _step(model, data, round(settle_time / dt))
        x_hold = hold_foot_x(data, hold)
        n_hold = max(1, round(hold_time / dt))
        _step(model, data, n_hold)
        x_end = hold_foot_x(data, hold)
        F, N, touching = hold_contact_force(model, data, hold)
        slip_speed = abs(x_end - x_hold) / (n_hold * dt)
        slip = x_end - x0
        sticks = touching and slip_speed <= STICK_SPEED and abs(slip) <= STICK_DISPLACEMENT
        return RobotLegRun(sticks=bool(sticks), F=F, N=N, slip_m=float(slip), slip_speed=float(slip_speed),
                           F_rigid=F_rig, N_rigid=N_rig, lam=opt.direction * F_rig / (opt.mu * N_rig),
                           hip_torque=float(tau[0]), knee_torque=float(tau[1]), penetration=eps,
                           contact=contact, timestep=float(dt), foot_radius=start.foot_radius, optimum=opt)

    @validate.self_checked
    def start_hold(self, x: float, hip_torque: float, knee_torque: float, mu: float = 0.6, delta: float = 0.0,
                   h: float | None = None, contact: str = "legval", *, direction: int = 1,
                   site_radius: float | None = None) -> HoldStart:
        """The static start :meth:`simulate_torques` runs from (the model built, the contact
        pre-loaded, the torques in ``data.ctrl``): for a caller that steps it itself (a video). A
        site foot is the sphere of ``site_radius`` (as :meth:`simulate_torques`).

        Args:
            x, mu, delta, h, direction: the optimum's contact position along the trunk's +x (m),
                friction coefficient (dimensionless), plane inclination (rad), hip height (m, None:
                :attr:`hip_height`) and direction ±1 — as :meth:`max_friction`.
            hip_torque, knee_torque: the torques applied at hip pitch and knee (N·m, MJCF sign).
            contact: ``"legval"`` or ``"shipped"``, as :meth:`simulate_torques`.
            site_radius: a site foot's sphere radius (m), or None (:data:`SITE_RADIUS`).
        """
        check_contact(contact)
        leg = self.as_simulated(site_radius)
        opt = leg.posable_optimum(x, mu, delta, h, direction)
        return leg._start(opt, _torques(hip_torque, knee_torque), contact, None)

    @validate.self_checked
    def posable_optimum(self, x: float, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
                        direction: int = 1) -> RobotLegOptimum:
        """The optimum at one x whose pose is inside the joint ranges (the pose every simulation of it
        holds, in MuJoCo or in Drake).

        Args:
            x, mu, delta, h, direction: the contact position along the trunk's +x (m), friction
                coefficient (dimensionless), plane inclination (rad), hip height (m, None:
                :attr:`hip_height`) and direction ±1 — as :meth:`max_friction`.

        Raises:
            InvalidParameterError: the pose at x outside the joint ranges. Errors of :meth:`max_friction`.
        """
        validate.real("x", x, unit="m")
        opt = self.max_friction(float(x), mu=mu, delta=delta, h=h, direction=direction)
        if not bool(opt.in_range):
            raise InvalidParameterError(
                f"the pose at x={x} m (hip {float(opt.q_hip):.6g} rad, knee {float(opt.q_knee):.6g} rad) is "
                f"outside the joint ranges hip {self.hip_range}, knee {self.knee_range}")
        return opt

    @validate.self_checked
    def rigid_force(self, opt: RobotLegOptimum, hip_torque: float, knee_torque: float) -> tuple[float, float]:
        """The rigid (F, N) of (1.20) that the torques hold at the optimum's pose.

        Args:
            opt: an optimum of this leg (:meth:`max_friction` at one x; its pose is used).
            hip_torque, knee_torque: the torques at hip pitch and knee (N·m, MJCF sign).

        Returns:
            F along the trunk's +x and N along the plane's normal (N).
        """
        tau = _torques(hip_torque, knee_torque)
        b, k = self.binding, self._pose_statics(opt)
        M1, M2 = b.hip_sign * tau[0], b.knee_sign * tau[1]
        return float(k.f1 * M1 + k.f2 * M2 + k.f0), float(k.n1 * M1 + k.n2 * M2 + k.n0)

    def _start(self, opt: RobotLegOptimum, tau: np.ndarray, contact: str,
               edit: Callable[[mujoco.MjModel], None] | None) -> HoldStart:
        b = self.binding
        F_rig, N_rig = self.rigid_force(opt, float(tau[0]), float(tau[1]))
        require_pressing(N_rig)
        settings = CHOSEN if contact == "legval" else None
        model, hold = build_hold(b, float(opt.q_hip), float(opt.q_knee), opt.h, opt.delta, opt.mu, settings)
        if edit is not None:
            edit(model)
        data = mujoco.MjData(model)
        eps = _preload(model, data, hold, tau, N_rig)
        return HoldStart(model=model, data=data, hold=hold, optimum=opt, F_rigid=F_rig, N_rigid=N_rig,
                         penetration=eps, foot_radius=b.leg.foot_radius)

    @validate.self_checked
    def threshold(self, x: float, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
                  contact: str = "legval", *, direction: int = 1, rel_tol: float = 1e-4, span: float = 0.01,
                  lam_min: float = 0.25, lam_max: float = 2.0,
                  site_radius: float | None = None) -> RobotLegThreshold:
        """Bisect the simulation's stick/slip threshold λ on :meth:`threshold_path` to ``rel_tol``,
        as :func:`legval.sim.static.find_threshold` does for the two-link leg.

        The bracket starts at 1 ± ``span``; a lower end that slips is moved down geometrically (not
        below ``lam_min``: the threshold is then undetermined, NaN), an upper end that sticks up (to
        ``lam_max``). A diverged run, or torques whose rigid N ≤ 0, count as not holding. A site
        foot is the sphere of ``site_radius`` and λ that round foot's (as :meth:`simulate`).

        Args:
            x, mu, delta, h, direction: the optimum's contact position along the trunk's +x (m),
                friction coefficient (dimensionless), plane inclination (rad), hip height (m, None:
                :attr:`hip_height`) and direction ±1 — as :meth:`max_friction`.
            contact: ``"legval"`` or ``"shipped"``, as :meth:`simulate_torques`.
            site_radius: a site foot's sphere radius (m), or None (:data:`SITE_RADIUS`).
            rel_tol: the bracket's final width in λ (dimensionless), 0 < rel_tol < span.
            span: the first bracket's half width about λ = 1 (dimensionless), in (0, 1).
            lam_min, lam_max: how far the bracket's ends may move (dimensionless),
                0 < lam_min ≤ 1 − span and 1 + span ≤ lam_max ≤ :data:`~legval.sim.static.LAM_MAX_CAP`.

        Raises:
            InvalidParameterError: bad arguments (0 < rel_tol < span, 0 < lam_min < 1 < lam_max,
            site_radius as :meth:`simulate`), the pose outside the joint ranges. Errors of
            :meth:`max_friction`.
        """
        check_contact(contact)
        leg = self.as_simulated(site_radius)
        if leg is not self:
            return leg.threshold(x, mu, delta, h, contact, direction=direction, rel_tol=rel_tol, span=span,
                                 lam_min=lam_min, lam_max=lam_max)
        span = validate.real("span", span, lo=0.0, hi=1.0, lo_open=True, hi_open=True, unit="")
        rel_tol = validate.real("rel_tol", rel_tol, lo=0.0, hi=span, lo_open=True, unit="")
        lam_min = validate.real("lam_min", lam_min, lo=0.0, hi=1.0 - span, lo_open=True, unit="")
        lam_max = validate.real("lam_max", lam_max, lo=1.0 + span, hi=LAM_MAX_CAP, unit="")
        self.posable_optimum(x, mu, delta, h, direction)
        opt, path = self.threshold_path(x, mu, delta, h, direction)
        runs: dict[tuple[float, float], RobotLegRun | None] = {}

        def run(tau: tuple[float, float]) -> RobotLegRun | None:
            if tau not in runs:
                try:
                    runs[tau] = self.simulate_torques(x, *tau, mu, delta, h, contact, direction=direction)
                except (SimulationDivergedError, ModelError):
                    runs[tau] = None
            return runs[tau]

        def holds(lam: float) -> bool:
            r = run(self.torques_at(x, lam, mu, delta, h, direction))
            return r is not None and r.sticks

        held = run(self.held_torques(x, mu, delta, h, direction))
        lo, hi, found = bisect_threshold(holds, rel_tol=rel_tol, span=span, lam_min=lam_min, lam_max=lam_max)
        nan = math.nan
        return RobotLegThreshold(
            x=float(x), direction=opt.direction, contact=contact, regime=opt.regime[()],
            path=path.description, F_star=float(opt.F), N_star=float(opt.N), lam_optimum=path.lam_optimum,
            lam_stick=lo if found else nan, lam_slip=hi if found else nan,
            held_sticks=bool(held is not None and held.sticks), held=held, runs=len(runs),
            foot_radius=self.foot_radius)

    def __repr__(self) -> str:
        b = self.binding
        return (f"RobotLeg({b.path!r}, foot={b.foot!r}: hip {b.hip_joint!r}, knee {b.knee_joint!r}, "
                f"l1={self.l1:.4g} m, l2={self.l2:.4g} m, r={self.foot_radius:.4g} m)")


__all__ = ["CONTACTS", "SITE_RADIUS", "SITE_RADIUS_MAX", "HoldStart", "RobotLeg", "RobotLegOptimum",
           "RobotLegRun", "RobotLegThreshold", "TractionRegime", "check_contact", "hold_contact_force",
           "hold_foot_x"]
