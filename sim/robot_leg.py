"""A real robot's leg: its exact static traction limit from its own MJCF.

Public API (a contract)::

    from legval import RobotLeg
    leg = RobotLeg.from_mjcf(path, foot="FR", pose=None)
    opt = leg.max_friction(x, mu=0.6, delta=0.0, h=None, direction=+1, n_max=None)

The leg in its sagittal plane is the two-link leg of Bolotnik & Kumakshev (1997) with the hip held
(the trunk fixed and level), a round foot and an asymmetric torque box;
:mod:`legval.theory.robot_leg` solves it, :mod:`legval.models.robot_leg` reads it from the file.

Frames: the plane is normal to the trunk's z, x is the trunk's +x, and the plane rises toward +x at
δ: gravity in the trunk's frame is (−g sin δ, 0, −g cos δ). F and N are the ground's force on the
foot, F along +x and N along the plane's normal; torques and angles are in each MJCF joint's own
sign. The contact point lies at (x, −h) from the hip-pitch axis, so a sphere foot's centre is at
(x, −h + r).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from legval.models.robot_leg import LegBinding, bind_leg
from legval.theory import validate
from legval.theory.errors import InvalidParameterError, ModelError
from legval.theory.robot_leg import (
    TorqueBox,
    TractionRegime,
    check_direction,
    check_n_max,
    leg_max_friction,
)
from legval.theory.static_force import foot_positions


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


class RobotLeg:
    """One leg of a robot's MJCF, bound once (see :meth:`from_mjcf`).

    Attributes (read from the file at the reference pose, trunk level):
        hip_joint, knee_joint: joint names. l1: hip axis → knee axis (m). l2: knee axis → foot
        centre (m). m1, m2: link masses (kg). com1, com2: mass centres (a, b) in the paper's link
        frames (m; link 2's frame along knee → foot centre). foot_radius (m, 0 for a site).
        hip_range, knee_range (rad). hip_torque, knee_torque: (lo, hi) N·m in the MJCF sign.
        hip_height: hip axis → the plane tangent to the foot (m). mass: the whole robot (kg).
    """

    def __init__(self, binding: LegBinding) -> None:
        if not isinstance(binding, LegBinding):
            raise InvalidParameterError(f"RobotLeg needs a LegBinding (use RobotLeg.from_mjcf); got "
                                        f"{type(binding).__name__}")
        self.binding = binding

    @classmethod
    def from_mjcf(cls, path: str | Path, foot: str, pose: str | Mapping[str, float] | None = None, *,
                  hip: str | None = None, knee: str | None = None) -> RobotLeg:
        """Bind the leg of ``foot`` (a geom, site or body name) in the MJCF at ``path``.

        ``pose``: None (the first keyframe, else qpos0), a keyframe name, or {joint: angle} on top.
        ``hip``, ``knee``: joint names overriding the search from the foot up.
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

    def torque_box(self) -> TorqueBox:
        """The torque box in the paper's sign (hip → M1, knee → M2)."""
        b = self.binding
        for name, (lo, hi) in (("hip", b.hip_torque), ("knee", b.knee_torque)):
            if not (math.isfinite(lo) and math.isfinite(hi)):
                raise ModelError(f"the {name} joint {getattr(b, name + '_joint')!r} has no torque limit "
                                 f"(no actuator forcerange, motor ctrlrange or joint actuatorfrcrange): "
                                 f"the traction limit is unbounded")
        return TorqueBox(*b.hip_torque, *b.knee_torque).flipped(b.hip_sign, b.knee_sign)

    def max_friction(self, x: float | np.ndarray, mu: float = 0.6, delta: float = 0.0,
                     h: float | None = None, direction: int = 1, n_max: float | None = None,
                     errors: str = "raise") -> RobotLegOptimum:
        """The largest traction F (or −F, direction −1) the leg holds at rest with its contact point
        at (x, −h) from the hip axis, on the plane inclined at δ with friction μ, N ≤ n_max.

        Args:
            x: contact position(s) along the trunk's +x (m). mu: friction coefficient, > 0.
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

    def __repr__(self) -> str:
        b = self.binding
        return (f"RobotLeg({b.path!r}, foot={b.foot!r}: hip {b.hip_joint!r}, knee {b.knee_joint!r}, "
                f"l1={self.l1:.4g} m, l2={self.l2:.4g} m, r={self.foot_radius:.4g} m)")


__all__ = ["RobotLeg", "RobotLegOptimum", "TractionRegime"]
