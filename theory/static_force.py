"""Maximal static friction force of a two-link leg — Bolotnik & Kumakshev (1997).

A planar two-link leg hangs from a fixed hip hinge O1; its foot P touches a rough plane Π,
inclined at δ to the horizontal, at distance h from O1. Joint torques are bounded,
|M1| ≤ M1⁰, |M2| ≤ M2⁰ (2.1). Problem 2.1: find the torques that maximize the friction force
F ≥ 0 (2.2) subject to Coulomb's law F ≤ μN (2.3).

Conventions (the paper's, §1): frame O1xy with x along the plane's line ω and y from the plane
towards O1, so the foot is at (x, −h); q1 is the angle from the negative y ray to O1O2, q2 from
O1O2 to O2P, counter-clockwise positive; γ = +1 ⇔ sin q2 = −γA/(2 l1 l2) < 0 (1.22). F and N
are the components along x and y of the plane's force on the foot. The plane rises along +x for
δ > 0 (gravity in O1xy is g·(−sin δ, −cos δ), from Γ1 of (1.8)). SI units throughout.

Contents: kinematics (1.13), (1.22)–(1.24); statics (1.16), (1.20), (2.5); Problem 2.1 in
general (:func:`max_friction`, (2.10)–(2.21)) and for the massless leg in closed form
(:func:`max_friction_massless`, (3.15)–(3.17)); solvability (2.6), (2.7), (2.9); the bound (3.12)
and jamming. The asymptotics as x → ±x*, (3.20)–(3.22), are in :mod:`legval.theory.static_asymptotics`.
Where the printed paper is wrong the code follows the derivation (docs/errata.md).

Every function accepts a float or an array of foot positions ``x`` and returns arrays shaped
like ``x``. Invalid entries raise a typed :mod:`legval.theory.errors` error naming the condition, or —
with ``errors="report"`` — are flagged per element in ``regime`` (and hold NaN).
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from legval.theory import validate
from legval.theory.errors import (
    InfeasibleTorqueLimitsError,
    InvalidParameterError,
    SingularConfigurationError,
    UnreachableFootError,
)

ArrayLike = float | np.ndarray
ErrorMode = Literal["raise", "report"]

#: relative round-off allowance when testing whether a friction-edge endpoint lies in the box
_BOX_RTOL = 1e-12


@validate.params(l1=validate.Real(0.15), l2=validate.Real(0.17), a1=validate.Real(0.075),
                 b1=validate.Real(0.0), a2=validate.Real(0.085), b2=validate.Real(0.0),
                 m1=validate.Real(0.0), m2=validate.Real(0.0), g=validate.Real(9.81),
                 delta=validate.Real(0.0), mu=validate.Real(0.2), h=validate.Real(0.24),
                 M1max=validate.Real(43.0), M2max=validate.Real(8.6))
@dataclass(frozen=True, kw_only=True)
class LegParams:
    """Parameters of the two-link leg (SI units; angles in rad). One source of truth for theory
    and the MuJoCo model.

    Attributes:
        l1, l2: link lengths |O1O2|, |O2P| (m), > 0.
        a1, b1: x'- and y'-coordinates of link 1's centre of mass C1 in O1x'y' (m).
        a2, b2: x''- and y''-coordinates of link 2's centre of mass C2 in O2x''y'' (m).
        m1, m2: link masses (kg), ≥ 0 (0 = the massless leg of §3).
        g: gravitational acceleration (m/s²), ≥ 0.
        delta: inclination δ of the plane Π to the horizontal (rad), |δ| < π/2.
        mu: Coulomb friction coefficient μ (dimensionless), > 0.
        h: distance from the hip O1 to the plane (m), > 0.
        M1max, M2max: torque limits M1⁰, M2⁰ of (2.1) (N·m), > 0.
    """

    l1: float
    l2: float
    a1: float
    b1: float
    a2: float
    b2: float
    m1: float
    m2: float
    g: float = 9.81
    delta: float = 0.0
    mu: float
    h: float
    M1max: float
    M2max: float

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):  # finite reals: no bools (True is not 1 m), no strings
            validate.store(self, f.name, validate.real(f"LegParams.{f.name}", getattr(self, f.name),
                                                       physical=True, divisor=f.name in ("l1", "l2", "h")))
        positive = {"l1": "link length", "l2": "link length", "h": "hip height above the plane",
                    "mu": "friction coefficient", "M1max": "torque limit M1⁰ of (2.1)",
                    "M2max": "torque limit M2⁰ of (2.1)"}
        for name, what in positive.items():
            if getattr(self, name) <= 0:
                raise InvalidParameterError(
                    f"LegParams.{name} ({what}) must be > 0; got {getattr(self, name)!r}")
        for name in ("m1", "m2", "g"):
            if getattr(self, name) < 0:
                raise InvalidParameterError(
                    f"LegParams.{name} must be >= 0; got {getattr(self, name)!r}")
        if not abs(self.delta) < math.pi / 2:
            raise InvalidParameterError(
                f"LegParams.delta (plane inclination) must satisfy |delta| < pi/2; got {self.delta!r}")

    @classmethod
    @validate.self_checked
    def uniform_rods(cls, l1: float, l2: float, m1: float = 0.0, m2: float = 0.0, *, mu: float, h: float,
                     M1max: float, M2max: float, delta: float = 0.0, g: float = 9.81) -> LegParams:
        """Links that are uniform rods: a_i = l_i/2, b_i = 0 (the case of §4).

        Args:
            l1, l2: thigh and shank lengths (m), > 0. m1, m2: their masses (kg), ≥ 0 (0: the
                massless leg of §3). mu: Coulomb friction coefficient μ (dimensionless), > 0.
            h: hip height above the plane Π (m), > 0. M1max, M2max: hip and knee torque limits
                M1⁰, M2⁰ of (2.1) (N·m), > 0. delta: plane inclination δ (rad), |δ| < π/2.
            g: gravitational acceleration (m/s²), ≥ 0.

        Example::

            >>> from legval import LegParams
            >>> p = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
            >>> round(p.x_star, 6), round(p.kappa, 6)   # reach end (3.13) m, κ of §5
            (0.21166, 0.376471)
        """
        l1 = validate.real("LegParams.l1", l1)
        l2 = validate.real("LegParams.l2", l2)
        return cls(l1=l1, l2=l2, a1=l1 / 2, b1=0.0, a2=l2 / 2, b2=0.0, m1=m1, m2=m2, mu=mu, h=h,
                   M1max=M1max, M2max=M2max, delta=delta, g=g)

    @validate.self_checked
    def replace(self, **changes: float) -> LegParams:
        """A copy with some fields changed (validated again)."""
        return validate.replaced(self, changes)

    @property
    def massless(self) -> bool:
        """True when G1 = G2 = 0 identically (m1 = m2 = 0 or g = 0): the case of §3."""
        return self.g == 0 or (self.m1 == 0 and self.m2 == 0)

    @property
    def kappa(self) -> float:
        """κ = M2⁰(l1 + l2)/(M1⁰ l2) of §5; κ ≥ 1 ⇔ M2⁰ ≥ M1⁰ l2/(l1 + l2) (cases 4.2, 4.4)."""
        return self.M2max * (self.l1 + self.l2) / (self.M1max * self.l2)

    @property
    def x_star(self) -> float:
        """x* = √((l1 + l2)² − h²) of (3.13): the straight-leg reach; raises if the foot cannot
        reach the plane (l1 + l2 ≤ h)."""
        s = (self.l1 + self.l2) ** 2 - self.h**2
        if s <= 0:
            raise UnreachableFootError(
                f"(4.2) requires l1 + l2 > h for the foot to reach the plane; got l1={self.l1} m, "
                f"l2={self.l2} m, h={self.h} m")
        return math.sqrt(s)

    @property
    def x_sub(self) -> float | None:
        """x_* = √((l1 − l2)² − h²) of (3.14) (folded leg), or None when |l1 − l2| ≤ h, i.e. the
        folded configuration never touches the plane."""
        s = (self.l1 - self.l2) ** 2 - self.h**2
        return math.sqrt(s) if s > 0 else None

    def reach_interval(self) -> tuple[float, float]:
        """The outer reach interval [−x*, x*] of (4.4); feet with |x| < x_* are also unreachable."""
        return -self.x_star, self.x_star


def _fig2_leg() -> LegParams:
    return LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)


#: the declared kinds of this module's arguments (legval.theory.validate.declare): a leg (its
#: example the massless leg of Fig. 2), foot positions and angles (arrays of finite reals; x
#: non-finite only where ``errors="report"`` flags it), the knee bend γ = ±1
LEG = validate.Instance(LegParams, _fig2_leg)
X = validate.Reals(0.05, unit="m")
X_REPORT = validate.Reals(0.05, finite=False, unit="m")
ANGLES = validate.Reals(0.3, unit="rad")
GAMMA = validate.Sign("knee bend, eq. 1.23")
TORQUES = validate.Reals(1.0, unit="N·m")
ERRORS = validate.Choice("raise", "report")


# --------------------------------------------------------------------------------------------
# Kinematics (1.13), (1.22)–(1.24)
# --------------------------------------------------------------------------------------------


@validate.record
@dataclass(frozen=True)
class Configuration:
    """Leg configuration for foot positions x (arrays shaped like x).

    Attributes:
        x: foot positions (m). gamma: +1 or −1.
        A: the radical of (1.23) (m²), ≥ 0.
        q1, q2: joint angles (rad) of §1, q1 ∈ (−π, π], q2 ∈ (−π, π].
        s1, c1, s12, c12, s2, c2: sin/cos of q1, q1 + q2 and q2 from (1.22).
    """

    x: np.ndarray
    gamma: int
    A: np.ndarray
    q1: np.ndarray
    q2: np.ndarray
    s1: np.ndarray
    c1: np.ndarray
    s12: np.ndarray
    c12: np.ndarray
    s2: np.ndarray
    c2: np.ndarray


@validate.declare(gamma=validate.Checked(1))
def check_gamma(gamma: int) -> int:
    """The knee bend γ as a Python int, +1 or −1 (an integer: not True, not 1.0)."""
    return validate.sign("gamma", gamma, "knee bend, eq. 1.23")


@validate.declare(p=LEG, x=X)
def radical_A(p: LegParams, x: ArrayLike) -> np.ndarray:
    """A² of (1.23) — may be negative (unreachable foot); shape of x, m⁴."""
    r2 = np.asarray(x, dtype=float) ** 2 + p.h**2
    return 2 * (p.l1**2 + p.l2**2) * r2 - r2**2 - (p.l1**2 - p.l2**2) ** 2


@validate.declare(p=LEG, x=X)
def reachable(p: LegParams, x: ArrayLike) -> np.ndarray:
    """Boolean mask of (1.24): |l1 − l2| ≤ √(x² + h²) ≤ l1 + l2."""
    r = np.hypot(np.asarray(x, dtype=float), p.h)
    return (abs(p.l1 - p.l2) <= r) & (r <= p.l1 + p.l2)


@validate.declare("NaN and inf pass through (validate_x flags them)", x=validate.Checked(0.05))
def foot_positions(x: ArrayLike) -> np.ndarray:
    """``x`` as a float array: real numbers only (no bools — not inside a list either —, strings or
    complex), any shape (m), at most :data:`~legval.theory.validate.MAX_POINTS` entries."""
    return np.asarray(validate.reals("foot position x", x, finite=False, unit="m"), dtype=float)


@validate.declare(p=LEG, x=validate.Checked(0.05), errors=ERRORS)
def validate_x(p: LegParams, x: ArrayLike, errors: str = "raise"
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x array, unreachable mask, singular mask).

    A non-finite x raises with ``errors="raise"``; with ``"report"`` it is flagged unreachable
    (no NaN or infinite position satisfies (1.24)) and its entry of the returned array is 0.0, so
    that the arithmetic on it stays quiet — the callers mask it out.
    """
    xa = foot_positions(x)
    bad = ~np.isfinite(xa)
    if np.any(bad):
        if errors == "raise":
            raise validate.nonfinite_error("foot position x", xa, "m")
        xa = np.where(bad, 0.0, xa)
    unreachable = ~reachable(p, xa) | bad
    # A² only where (1.24) holds: far outside the reach x⁴ overflows (x = 1e308), and those entries
    # are flagged unreachable anyway
    a2 = radical_A(p, np.where(unreachable, 0.0, xa))
    # sin q2 = 0 (straight or folded knee, x = ±x*, ±x_*): relative tolerance on A²
    scale = 4 * (p.l1 * p.l2) ** 2
    singular = ~unreachable & (a2 <= 1e-14 * scale)
    return xa, unreachable, singular


@validate.declare(p=LEG, xa=validate.Reals(np.array([0.05]), finite=False), unreachable=validate.Bools(),
                  singular=validate.Bools())
def raise_invalid(p: LegParams, xa: np.ndarray, unreachable: np.ndarray,
                   singular: np.ndarray) -> None:
    if np.any(unreachable):
        bad = xa[unreachable].ravel()
        raise UnreachableFootError(
            f"(1.24) requires |l1-l2| <= sqrt(x^2+h^2) <= l1+l2; got x={bad[:5].tolist()} m "
            f"({bad.size} entries) with l1={p.l1} m, l2={p.l2} m, h={p.h} m")
    if np.any(singular):
        bad = xa[singular].ravel()
        raise SingularConfigurationError(
            f"(1.20) requires sin q2 != 0 (knee neither straight nor folded, x != ±x*, ±x_*); "
            f"got x={bad[:5].tolist()} m with l1={p.l1} m, l2={p.l2} m, h={p.h} m")


@validate.declare(p=LEG, x=X, gamma=GAMMA)
def inverse_kinematics(p: LegParams, x: ArrayLike, gamma: int) -> Configuration:
    """Joint angles placing the foot at (x, −h), eqs. (1.22)–(1.23).

    Args:
        p: leg parameters. x: foot position(s) along ω (m). gamma: knee bend ±1.

    Raises:
        UnreachableFootError: (1.24) is violated. SingularConfigurationError: sin q2 = 0.
    """
    gamma = check_gamma(gamma)
    xa, unreachable, singular = validate_x(p, x)
    raise_invalid(p, xa, unreachable, singular)
    return _ik(p, xa, gamma)


def _ik(p: LegParams, xa: np.ndarray, gamma: int) -> Configuration:
    """(1.22) without validation (entries with A² < 0 get A = 0)."""
    l1, l2, h = p.l1, p.l2, p.h
    r2 = xa**2 + h**2
    A = np.sqrt(np.maximum(radical_A(p, xa), 0.0))
    s1 = (xa * (r2 + l1**2 - l2**2) + gamma * h * A) / (2 * l1 * r2)
    c1 = (h * (r2 + l1**2 - l2**2) - gamma * xa * A) / (2 * l1 * r2)
    s12 = (xa * (r2 + l2**2 - l1**2) - gamma * h * A) / (2 * l2 * r2)
    c12 = (h * (r2 + l2**2 - l1**2) + gamma * xa * A) / (2 * l2 * r2)
    s2 = -gamma * A / (2 * l1 * l2)
    c2 = (r2 - l1**2 - l2**2) / (2 * l1 * l2)
    return Configuration(x=xa, gamma=gamma, A=A, q1=np.arctan2(s1, c1), q2=np.arctan2(s2, c2),
                         s1=s1, c1=c1, s12=s12, c12=c12, s2=s2, c2=c2)


@validate.declare(validate.Broadcast("q1", "q2"), p=LEG, q1=ANGLES, q2=ANGLES)
def forward_kinematics(p: LegParams, q1: ArrayLike, q2: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Foot position (x, y) in O1xy from the joint angles, eq. (1.13) (m)."""
    q1, q2 = np.asarray(q1, dtype=float), np.asarray(q2, dtype=float)
    x = p.l1 * np.sin(q1) + p.l2 * np.sin(q1 + q2)
    y = -p.l1 * np.cos(q1) - p.l2 * np.cos(q1 + q2)
    return x, y


@validate.declare(p=LEG, q1=ANGLES)
def knee_position(p: LegParams, q1: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Knee O2 in O1xy: l1·(sin q1, −cos q1) (m)."""
    q1 = np.asarray(q1, dtype=float)
    return p.l1 * np.sin(q1), -p.l1 * np.cos(q1)


# --------------------------------------------------------------------------------------------
# Statics: (1.16), (1.20), (2.5)
# --------------------------------------------------------------------------------------------


@validate.declare(validate.Broadcast("q1", "q2"), p=LEG, q1=ANGLES, q2=ANGLES)
def gravity_torques(p: LegParams, q1: ArrayLike, q2: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """G1, G2 of (1.16): ∂U/∂q1, ∂U/∂q2 of the potential energy (1.10) (N·m)."""
    q1, q2 = np.asarray(q1, dtype=float), np.asarray(q2, dtype=float)
    u1, u12 = q1 + p.delta, q1 + q2 + p.delta
    link2 = p.a2 * np.sin(u12) + p.b2 * np.cos(u12)
    G1 = p.g * (p.m1 * (p.a1 * np.sin(u1) + p.b1 * np.cos(u1)) + p.m2 * (p.l1 * np.sin(u1) + link2))
    G2 = p.g * p.m2 * link2
    return G1, G2


@validate.record
@dataclass(frozen=True)
class ForceCoefficients:
    """F = f1 M1 + f2 M2 + f0, N = n1 M1 + n2 M2 + n0 (1.20); v_i = μ n_i − f_i (2.5).

    f1, n1, f2, n2 in 1/m; f0, n0, v0 in N; G1, G2 in N·m. Arrays shaped like x.
    """

    config: Configuration
    G1: np.ndarray
    G2: np.ndarray
    f0: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    n0: np.ndarray
    n1: np.ndarray
    n2: np.ndarray
    v0: np.ndarray
    v1: np.ndarray
    v2: np.ndarray


@validate.declare(p=LEG, x=X, gamma=GAMMA)
def force_coefficients(p: LegParams, x: ArrayLike, gamma: int) -> ForceCoefficients:
    """The linear map (M1, M2) → (F, N) of (1.20) at foot position(s) x, and v of (2.5).

    Raises:
        UnreachableFootError, SingularConfigurationError: as :func:`inverse_kinematics`.
    """
    return _coefficients(p, inverse_kinematics(p, x, gamma))


def _coefficients(p: LegParams, c: Configuration) -> ForceCoefficients:
    G1, G2 = gravity_torques(p, c.q1, c.q2)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = p.l1 * p.l2 * c.s2  # determinant of (1.15): l1 l2 sin q2
        f1 = -p.l2 * c.s12 / d
        f2 = c.x / d
        n1 = p.l2 * c.c12 / d
        n2 = -p.h / d
        f0 = (p.l2 * G1 * c.s12 - G2 * c.x) / d
        n0 = (-p.l2 * G1 * c.c12 + G2 * p.h) / d
        # on a singular or unreachable entry (flagged by the callers, NaN in their results) the
        # coefficients are ±inf/NaN, and so are these differences
        mu = p.mu
        v0, v1, v2 = mu * n0 - f0, mu * n1 - f1, mu * n2 - f2
    return ForceCoefficients(config=c, G1=G1, G2=G2, f0=f0, f1=f1, f2=f2, n0=n0, n1=n1, n2=n2,
                             v0=v0, v1=v1, v2=v2)


@validate.declare(validate.Broadcast("x", "M1", "M2"), p=LEG, x=X, gamma=GAMMA, M1=TORQUES, M2=TORQUES)
def contact_force(p: LegParams, x: ArrayLike, gamma: int, M1: ArrayLike,
                  M2: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """(F, N) of the plane on the foot for given joint torques, eq. (1.20) (N)."""
    k = force_coefficients(p, x, gamma)
    M1, M2 = np.asarray(M1, dtype=float), np.asarray(M2, dtype=float)
    return k.f1 * M1 + k.f2 * M2 + k.f0, k.n1 * M1 + k.n2 * M2 + k.n0


@validate.declare(validate.Broadcast("x", "F", "N"), p=LEG, x=X, gamma=GAMMA, F=validate.Reals(1.0, unit="N"),
                  N=validate.Reals(1.0, unit="N"))
def torques_for_force(p: LegParams, x: ArrayLike, gamma: int, F: ArrayLike,
                      N: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Joint torques (M1, M2) that hold the foot in equilibrium under (F, N), eq. (1.17) (N·m)."""
    c = inverse_kinematics(p, x, gamma)
    G1, G2 = gravity_torques(p, c.q1, c.q2)
    F, N = np.asarray(F, dtype=float), np.asarray(N, dtype=float)
    M1 = G1 - F * p.h - N * c.x
    M2 = G2 - F * (p.h - p.l1 * c.c1) - N * (c.x - p.l1 * c.s1)
    return M1, M2


# --------------------------------------------------------------------------------------------
# Problem 2.1: the optimum over the torque box (2.10)–(2.21)
# --------------------------------------------------------------------------------------------


class Regime(enum.Enum):
    """Which constraint set is active at the optimum of Problem 2.1 (or why there is none)."""

    BOX_VERTEX = "box vertex"  # (2.10)–(2.12), (2.21): both torques saturated, F < μN possible
    FRICTION_EDGE_M2 = "friction edge, M2 saturated"  # first case of (2.19)–(2.20)
    FRICTION_EDGE_M1 = "friction edge, M1 saturated"  # second case of (2.19)–(2.20)
    UNREACHABLE = "unreachable foot (1.24)"
    SINGULAR = "singular knee (sin q2 = 0)"
    INFEASIBLE = "no admissible torques (2.6)/(2.7)"

    @property
    def friction_edge(self) -> bool:
        """True for the regimes on the friction line (2.13), where F = μN."""
        return self in (Regime.FRICTION_EDGE_M1, Regime.FRICTION_EDGE_M2)


@validate.record
@dataclass(frozen=True)
class Optimum:
    """The solution of Problem 2.1 at each foot position (arrays shaped like x).

    Attributes:
        x: foot positions (m). gamma: knee bend.
        F, N: maximal friction force F* and the normal force at the optimum (N).
        M1, M2: optimal torques (N·m).
        q1, q2: the configuration (rad).
        regime: object array of :class:`Regime`.
        coefficients: the (1.20)/(2.5) coefficients used.
    """

    x: np.ndarray
    gamma: int
    F: np.ndarray
    N: np.ndarray
    M1: np.ndarray
    M2: np.ndarray
    q1: np.ndarray
    q2: np.ndarray
    regime: np.ndarray
    coefficients: ForceCoefficients

    @property
    def valid(self) -> np.ndarray:
        """Boolean mask of entries with a solution."""
        bad = (Regime.UNREACHABLE, Regime.SINGULAR, Regime.INFEASIBLE)
        return np.vectorize(lambda r: r not in bad, otypes=[bool])(self.regime)


def _sign(a: np.ndarray, tie: np.ndarray | float = 1.0) -> np.ndarray:
    """sign(a) with sign(0) replaced by ``tie``."""
    return np.where(a > 0, 1.0, np.where(a < 0, -1.0, tie))


def _box_vertex(p: LegParams, k: ForceCoefficients) -> tuple[np.ndarray, ...]:
    """The vertex (2.21) maximizing F over the box and whether it satisfies (2.5) — (2.11)."""
    # where f_i = 0 either sign gives the same F: take the one that helps (2.5)
    M1 = p.M1max * _sign(k.f1, _sign(k.v1))
    M2 = p.M2max * _sign(k.f2, _sign(k.v2))
    F = k.f1 * M1 + k.f2 * M2 + k.f0  # = |f1| M1⁰ + |f2| M2⁰ + f0, (2.12)
    ok = k.v1 * M1 + k.v2 * M2 + k.v0 >= 0
    return M1, M2, F, ok


def _friction_edge(p: LegParams, k: ForceCoefficients) -> tuple[np.ndarray, ...]:
    """Best endpoint of the segment of the line (2.13) inside the box, (2.16)–(2.20)."""
    g = k.config.gamma
    with np.errstate(divide="ignore", invalid="ignore"):
        # case 1: M2 = M2⁰ sign(γ v1), M1 from the line (2.16); needs v1 ≠ 0, |M1| ≤ M1⁰
        M2a = p.M2max * _sign(g * k.v1)
        M1a = -(k.v2 * M2a + k.v0) / k.v1
        ok_a = (k.v1 != 0) & (np.abs(M1a) <= p.M1max * (1 + _BOX_RTOL))
        # case 2: M1 = −M1⁰ sign(γ v2), M2 from the line (2.17); needs v2 ≠ 0, |M2| ≤ M2⁰
        M1b = -p.M1max * _sign(g * k.v2)
        M2b = -(k.v1 * M1b + k.v0) / k.v2
        ok_b = (k.v2 != 0) & (np.abs(M2b) <= p.M2max * (1 + _BOX_RTOL))
    M1a, M2b = np.clip(M1a, -p.M1max, p.M1max), np.clip(M2b, -p.M2max, p.M2max)  # round-off only
    Fa = np.where(ok_a, k.f1 * M1a + k.f2 * M2a + k.f0, -np.inf)
    Fb = np.where(ok_b, k.f1 * M1b + k.f2 * M2b + k.f0, -np.inf)
    use_a = Fa >= Fb
    return (np.where(use_a, M1a, M1b), np.where(use_a, M2a, M2b), np.maximum(Fa, Fb),
            use_a, ok_a | ok_b)


@validate.declare("NaN on the entries errors=\"report\" flags", p=LEG, x=X_REPORT, gamma=GAMMA, errors=ERRORS)
def max_friction(p: LegParams, x: ArrayLike, gamma: int,
                 errors: ErrorMode = "raise") -> Optimum:
    """Solve Problem 2.1: the torques in the box (2.1) maximizing F subject to (2.2), (2.3).

    The maximum is at the box vertex (2.21) when the conditions (2.11) hold (F from (2.12));
    otherwise on the friction line v1 M1 + v2 M2 + v0 = 0 (2.13) at the end of its segment inside
    the box where F is largest, (2.19)–(2.20).

    Args:
        p: leg parameters. x: foot position(s) (m). gamma: knee bend, +1 or −1.
        errors: ``"raise"`` (default) raises on the first invalid entry; ``"report"`` marks it
            in ``regime`` (UNREACHABLE — also for a NaN or infinite x —, SINGULAR, INFEASIBLE)
            and fills its numbers with NaN, element by element.

    Returns:
        :class:`Optimum` with arrays shaped like x.

    Raises:
        UnreachableFootError: (1.24) violated. SingularConfigurationError: sin q2 = 0.
        InfeasibleTorqueLimitsError: no torques in the box satisfy (2.2)–(2.3), e.g. (2.6)/(2.7).
    """
    k, unreachable, singular = _prepare(p, x, gamma, errors)
    xa = k.config.x
    # the unreachable and singular entries' coefficients are meaningless (NaN with weight) and
    # are masked below: their arithmetic stays quiet
    with np.errstate(invalid="ignore"):
        M1v, M2v, Fv, vertex_ok = _box_vertex(p, k)
        M1e, M2e, Fe, edge_a, edge_ok = _friction_edge(p, k)
    M1 = np.where(vertex_ok, M1v, M1e)
    M2 = np.where(vertex_ok, M2v, M2e)
    F = np.where(vertex_ok, Fv, Fe)
    infeasible = (~(vertex_ok | edge_ok) | (F < 0)) & ~(unreachable | singular)
    if errors == "raise" and np.any(infeasible):
        _raise_infeasible(p, k, xa, infeasible)
    return _assemble(k, M1, M2, F, vertex_ok, edge_a, infeasible, unreachable, singular)


def _prepare(p: LegParams, x: ArrayLike, gamma: int,
             errors: str) -> tuple[ForceCoefficients, np.ndarray, np.ndarray]:
    """Validate the arguments of Problem 2.1 and compute (1.20) at every x.

    Returns the coefficients and the masks of unreachable and singular entries (whose
    coefficients are meaningless); raises on them when ``errors == "raise"``.
    """
    gamma = check_gamma(gamma)
    if errors not in ("raise", "report"):
        raise InvalidParameterError(f"errors must be 'raise' or 'report'; got {errors!r}")
    xa, unreachable, singular = validate_x(p, x, errors)
    if errors == "raise":
        raise_invalid(p, xa, unreachable, singular)
    k = _coefficients(p, _ik(p, xa, gamma))
    if np.any(unreachable):  # report the positions as given (NaN, inf), not the 0.0 computed on
        k = dataclasses.replace(k, config=dataclasses.replace(k.config, x=foot_positions(x)))
    return k, unreachable, singular


def _assemble(k: ForceCoefficients, M1: np.ndarray, M2: np.ndarray, F: np.ndarray,
              vertex: np.ndarray, edge_m2: np.ndarray, infeasible: np.ndarray,
              unreachable: np.ndarray, singular: np.ndarray) -> Optimum:
    """The :class:`Optimum` with its regime per element; invalid entries hold NaN."""
    c = k.config
    regime = np.empty(c.x.shape, dtype=object)
    regime[...] = Regime.BOX_VERTEX
    regime[~vertex & edge_m2] = Regime.FRICTION_EDGE_M2
    regime[~vertex & ~edge_m2] = Regime.FRICTION_EDGE_M1
    regime[infeasible] = Regime.INFEASIBLE
    regime[singular] = Regime.SINGULAR
    regime[unreachable] = Regime.UNREACHABLE
    invalid = unreachable | singular
    bad = infeasible | invalid
    M1, M2, F = (np.where(bad, np.nan, a) for a in (M1, M2, F))
    N = k.n1 * M1 + k.n2 * M2 + k.n0
    q1, q2 = (np.where(invalid, np.nan, a) for a in (c.q1, c.q2))
    return Optimum(x=c.x, gamma=c.gamma, F=F, N=N, M1=M1, M2=M2, q1=q1, q2=q2, regime=regime,
                   coefficients=k)


@validate.declare("NaN on the entries errors=\"report\" flags", p=LEG, x=X_REPORT, gamma=GAMMA, errors=ERRORS)
def max_friction_massless(p: LegParams, x: ArrayLike, gamma: int,
                          errors: ErrorMode = "raise") -> Optimum:
    """Closed-form solution (3.15)–(3.17) of Problem 2.1 for the massless leg (G1 = G2 = 0).

    With f0 = n0 = v0 = 0 the box vertex M_i = M_i⁰ sign f_i (3.16) is optimal, F* = |f1| M1⁰ +
    |f2| M2⁰, when it satisfies (2.5): sign(f1) v1 M1⁰ + sign(f2) v2 M2⁰ ≥ 0 (the printed
    condition of (3.15), written so that it also holds where f1 = 0). Otherwise the optimum is
    on the friction line, F* = 2 M1⁰ M2⁰ μ / (A max(M1⁰|v1|, M2⁰|v2|)), with the torques (3.17):
    M2 saturated if M1⁰|v1| ≥ M2⁰|v2|, else M1 saturated. The massless problem is always
    solvable (M = 0 gives F = N = 0), so no entry is INFEASIBLE.

    Args:
        p: a massless leg (``p.massless``). x: foot position(s) (m). gamma: knee bend ±1.
        errors: as :func:`max_friction`.

    Returns:
        :class:`Optimum` shaped like x; equal to :func:`max_friction` to round-off.

    Raises:
        InvalidParameterError: the leg has mass (G1, G2 ≠ 0): (3.15) does not apply.
        UnreachableFootError, SingularConfigurationError: as :func:`max_friction`.
    """
    require_massless(p, "(3.15)-(3.17)")
    k, unreachable, singular = _prepare(p, x, gamma, errors)
    gamma, xa = k.config.gamma, k.config.x
    M10, M20, A = p.M1max, p.M2max, k.config.A
    with np.errstate(divide="ignore", invalid="ignore"):  # A = 0 only on invalid entries
        sf1, sf2 = _sign(k.f1, _sign(k.v1)), _sign(k.f2, _sign(k.v2))
        vertex = sf1 * k.v1 * M10 + sf2 * k.v2 * M20 >= 0  # (3.15), first case
        w1, w2 = M10 * np.abs(k.v1), M20 * np.abs(k.v2)
        m2_saturated = w1 >= w2  # (3.17), first case
        F_edge = 2 * M10 * M20 * p.mu / (A * np.maximum(w1, w2))
        M1_edge = np.where(m2_saturated, -gamma * M20 * k.v2 / np.abs(k.v1),
                           -M10 * _sign(gamma * k.v2))
        M2_edge = np.where(m2_saturated, M20 * _sign(gamma * k.v1),
                           gamma * M10 * k.v1 / np.abs(k.v2))
        F = np.where(vertex, np.abs(k.f1) * M10 + np.abs(k.f2) * M20, F_edge)
    M1 = np.where(vertex, M10 * sf1, M1_edge)
    M2 = np.where(vertex, M20 * sf2, M2_edge)
    none = np.zeros(xa.shape, dtype=bool)
    return _assemble(k, M1, M2, F, vertex, m2_saturated, none, unreachable, singular)


@validate.declare(p=LEG, what=validate.Text())
def require_massless(p: LegParams, what: str) -> None:
    """Raise unless G1 = G2 = 0 identically (the case of §3 that ``what`` assumes)."""
    if not p.massless:
        raise InvalidParameterError(
            f"{what} hold(s) only for the massless leg G1 = G2 = 0 of §3; got m1={p.m1} kg, "
            f"m2={p.m2} kg, g={p.g} m/s^2 (use legval.max_friction or "
            f"legval.friction_bound_heavy, or p.replace(m1=0, m2=0))")


def _raise_infeasible(p: LegParams, k: ForceCoefficients, xa: np.ndarray,
                      infeasible: np.ndarray) -> None:
    i = np.flatnonzero(infeasible.ravel())[0]
    pick = {n: float(np.ravel(getattr(k, n))[i]) for n in ("f0", "f1", "f2", "n0", "n1", "n2",
                                                           "G1", "G2")}
    x0 = float(xa.ravel()[i])
    n_max = abs(pick["n1"]) * p.M1max + abs(pick["n2"]) * p.M2max + pick["n0"]
    f_max = abs(pick["f1"]) * p.M1max + abs(pick["f2"]) * p.M2max + pick["f0"]
    if n_max < 0:
        why = f"(2.6) holds: |n1|M1⁰+|n2|M2⁰+n0 = {n_max:.6g} N < 0, so N < 0 for all torques"
    elif f_max < 0:
        why = f"(2.7) holds: |f1|M1⁰+|f2|M2⁰+f0 = {f_max:.6g} N < 0, so F < 0 for all torques"
    else:
        why = "no torque pair in the box satisfies both F >= 0 (2.2) and F <= mu N (2.3)"
    raise InfeasibleTorqueLimitsError(
        f"Problem 2.1 has no solution at x={x0} m (gamma={k.config.gamma}): {why}; the "
        f"sufficient condition (2.9) |G1| <= M1⁰, |G2| <= M2⁰ reads |{pick['G1']:.6g}| <= "
        f"{p.M1max}, |{pick['G2']:.6g}| <= {p.M2max} N·m ({int(infeasible.sum())} entries infeasible)")


@validate.declare(p=LEG, x=X, gamma=GAMMA)
def sufficient_condition(p: LegParams, x: ArrayLike, gamma: int) -> np.ndarray:
    """Boolean mask of the sufficient solvability condition (2.9): |G1| ≤ M1⁰, |G2| ≤ M2⁰."""
    c = inverse_kinematics(p, x, gamma)
    G1, G2 = gravity_torques(p, c.q1, c.q2)
    return (np.abs(G1) <= p.M1max) & (np.abs(G2) <= p.M2max)


@validate.declare(p=LEG, x=X, gamma=GAMMA)
def no_solution_conditions(p: LegParams, x: ArrayLike, gamma: int) -> tuple[np.ndarray, np.ndarray]:
    """Masks of the no-solution conditions (2.6) (N < 0 always) and (2.7) (F < 0 always)."""
    k = force_coefficients(p, x, gamma)
    c26 = np.abs(k.n1) * p.M1max + np.abs(k.n2) * p.M2max + k.n0 < 0
    c27 = np.abs(k.f1) * p.M1max + np.abs(k.f2) * p.M2max + k.f0 < 0
    return c26, c27


# --------------------------------------------------------------------------------------------
# §3: the upper bound (3.12) and jamming
# --------------------------------------------------------------------------------------------


@validate.declare("+inf on the jamming interval -mu h <= x < 0", p=LEG, x=X)
def friction_bound(p: LegParams, x: ArrayLike) -> np.ndarray:
    """The upper bound (3.12) of F for the massless leg: M1⁰ μ / |x + μh| where x ≥ 0 or
    x < −μh; +inf on the jamming interval −μh ≤ x < 0, where (3.3)–(3.5) give no finite bound.

    It depends on neither l1, l2, γ nor M2⁰. It holds for the massless leg only: a heavy leg
    (G1 ≠ 0) is refused, because F* can exceed it there (the weight adds G1 to the hip torque);
    use :func:`friction_bound_heavy`, the true bound for G1 ≠ 0.

    Args:
        p: the massless leg. x: foot position(s) along the plane (m).

    Returns:
        the bound (N), shaped like x.

    Raises:
        InvalidParameterError: the leg has mass (not ``p.massless``), or x is not finite.
    """
    require_massless(p, "the bound (3.12)")
    xa = foot_positions(x)
    if not np.all(np.isfinite(xa)):
        raise validate.nonfinite_error("foot position x", xa, "m")
    jam = jamming(p, xa)
    with np.errstate(divide="ignore"):
        return np.where(jam, np.inf, p.M1max * p.mu / np.abs(np.where(jam, 1.0, xa + p.mu * p.h)))


@validate.declare(p=LEG, x=X, gamma=GAMMA)
def friction_bound_heavy(p: LegParams, x: ArrayLike, gamma: int) -> np.ndarray:
    """(3.12) generalized to G1 ≠ 0 (not in the paper): Problem 3.1 with −M1 + G1 in place of
    −M1 gives (M1⁰ + G1) μ/(x + μh) for x ≥ 0 and (M1⁰ − G1) μ/|x + μh| for x < −μh (N).

    Args:
        p: the leg (any mass). x: foot position(s) along the plane (m). gamma: knee bend, +1 or −1
            (G1 depends on the pose).

    Returns:
        the bound (N), shaped like x; +inf on the jamming interval.

    Raises:
        UnreachableFootError: (1.24) violated for some x.
    """
    c = inverse_kinematics(p, x, gamma)
    G1, _ = gravity_torques(p, c.q1, c.q2)
    xa = c.x
    jam = jamming(p, xa)
    with np.errstate(divide="ignore"):
        denom = np.abs(np.where(jam, 1.0, xa + p.mu * p.h))
        bound = np.where(xa >= 0, p.M1max + G1, p.M1max - G1) * p.mu / denom
    return np.where(jam, np.inf, bound)


@validate.declare(p=LEG, x=X)
def jamming(p: LegParams, x: ArrayLike) -> np.ndarray:
    """Mask of the jamming interval −μh ≤ x < 0 of §3 ("заклинивание"), where (3.12) is void."""
    xa = np.asarray(x, dtype=float)
    return (xa >= -p.mu * p.h) & (xa < 0)
