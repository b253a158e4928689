"""Constant joint torques for the two-link leg (Bolotnik & Kumakshev 1997, §2).

The torques are applied through the motors ``hip_motor`` (M1, on q1, exerted by the base) and
``knee_motor`` (M2, on q2, between the links) of ``models/two_link_leg.xml``, counter-clockwise
positive, from t = 0 of an exact static start (see :func:`legval.sim.static.preload`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from legval.models.leg import bind
from legval.theory import validate
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import LegParams, Optimum

#: relative allowance when checking a torque against its limit of the box (2.1): the optimum of
#: :func:`legval.theory.static_force.max_friction` lies on the box boundary up to round-off
BOX_RTOL = 1e-9


@dataclass(frozen=True)
class ConstantTorques:
    """Joint torques M1, M2 (N·m), constant in time."""

    M1: float
    M2: float

    def __post_init__(self) -> None:
        for name in ("M1", "M2"):  # finite reals of any numpy width, kept as float64
            validate.store(self, name, validate.real(f"torque {name}", getattr(self, name), unit="N·m"))

    @classmethod
    def in_box(cls, params: LegParams, M1: float, M2: float) -> ConstantTorques:
        """Torques checked against the box (2.1) |M1| ≤ M1⁰, |M2| ≤ M2⁰ (relative slack BOX_RTOL).

        Raises:
            InvalidParameterError: a torque lies outside the box.
        """
        for name, v, lim in (("M1", M1, params.M1max), ("M2", M2, params.M2max)):
            if not abs(v) <= lim * (1 + BOX_RTOL):
                raise InvalidParameterError(
                    f"(2.1) requires |{name}| <= {name}⁰ = {lim} N·m; got {name} = {v!r} N·m")
        return cls(float(M1), float(M2))

    @classmethod
    def optimal(cls, opt: Optimum, index: int = 0) -> ConstantTorques:
        """The optimum M1*, M2* of Problem 2.1 at entry ``index`` of a :class:`Optimum`."""
        return cls(float(opt.M1.ravel()[index]), float(opt.M2.ravel()[index]))

    def control(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Write the torques into ``data.ctrl`` (motors of gear 1: ctrl is the torque)."""
        b = bind(model)
        data.ctrl[b.hip_motor] = self.M1
        data.ctrl[b.knee_motor] = self.M2

    def reset(self) -> None:
        """Nothing to forget: the torques are constant and nothing is recorded."""

    def feedback_share(self) -> float:
        """0: constant torques have no feedback (dimensionless)."""
        return 0.0
