"""The one exception family of legval.

Every error is a :class:`ValueError` subclass whose message names the offending parameter
values and the condition of the paper that they violate, e.g.
``"(1.24) requires |l1-l2| <= sqrt(x^2+h^2) <= l1+l2; got x=0.5 m, h=0.24 m, l1=0.15 m ..."``.
"""

from __future__ import annotations


class LegvalError(ValueError):
    """Base class of every legval error (bad input or a failed simulation)."""


class InvalidParameterError(LegvalError):
    """A non-physical parameter: negative length, mass, friction coefficient, torque limit ..."""


class UnreachableFootError(LegvalError):
    """The foot position violates the reach condition (1.24) of Bolotnik & Kumakshev."""


class SingularConfigurationError(LegvalError):
    """The knee is straight or folded (sin q2 = 0): (1.20) is undefined."""


class InfeasibleTorqueLimitsError(LegvalError):
    """No torques in the box (2.1) satisfy (2.2)-(2.3): conditions (2.6)/(2.7) of Problem 2.1."""


class LiftOffAtStartError(LegvalError):
    """The initial state is outside the region where the servo constraint holds (R_z <= 0 or Phi = 0)."""


class SimulationDivergedError(LegvalError):
    """MuJoCo produced NaN/Inf, a warning, or an auto-reset."""


class ModelError(LegvalError):
    """A model cannot be built for the requested parameters (a link crosses the plane, a foot
    does not touch the floor, ...)."""


class OutputBusyError(LegvalError):
    """An output folder is held by another legval run (its lock names the holder)."""
