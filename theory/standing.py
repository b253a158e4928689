"""Standing on one unfixed leg — Beletsky & Golubitskaya (seed ``001_e61d58d1d54209be``).

A heavy rigid body (mass M, centre of mass C at distance ρ from the hip O, moment of inertia J
about O) stands on one massless leg whose hip O = (0, H) and foot S = (d, 0) are held fixed by
the servo-constraint hip torque Q. The body turns about O by the angle θ measured from the
vertical-up ray to OC, counter-clockwise in the (Y, Z) plane seen with Y to the right and Z up:
C = O + ρ(−sin θ, cos θ). The paper restricts θ to [−2π, 0].

Nondimensional variables (1.1): τ = √(Mρg/J)·t, j = J/(Mρ²) ≥ 1, δ = d/ρ, h = H/ρ,
q = Q/(Mgρ), R = R_S/(Mg); θ' = dθ/dτ. Every pointwise law below takes ``(theta, [omega,]
j, delta, h)`` — θ (rad) and θ' (rad per unit τ) as floats or broadcastable arrays, j, δ, h as
scalars — and returns an array of the broadcast shape (a float for scalar input).

Independent derivation (tests/theory/test_standing.py checks it with sympy): the massless leg is
in equilibrium, so the force of the leg on the body at O equals the ground force R_S, and the
hip torque on the body is Q = (S − O) × R_S (z-component); Newton for the body gives
R_S = M(a_C − g). The body's angular momentum about the fixed O gives J θ̈ = Mgρ sin θ + Q, and
eliminating Q yields (1.2). Printed disagreements are recorded in docs/errata.md.

At a critical angle Φ(θ) = 0 the laws that divide by Φ return ±inf (or NaN for 0/0) without a
warning; :func:`liftoff` stops before reaching such a point.

Contents: pointwise laws (Phi, dPhi, d2Phi, theta_ddot, F_potential, first_integral, hip_torque,
vertical_reaction, horizontal_reaction; SupportLaw, the last three fused for control loops);
parameters and units (BipedParams, to_si, to_nondimensional — every τ, θ', q, R result converts
through these two); §2 stationary_points, critical_points, stability_bound_h,
lower_equilibrium_stable, linear_coefficient, continuous_passage (2.8), omega_at_critical (2.9),
c_star, theta_ddot_at_critical, classify (Portrait); §3 kappa_f, kappa, kappa_poles,
kappa_roots, kappa_type (KappaType), rz_positive, stability_deltas, fig5_region (Fig5Region); §4
single_connected(_si); lift-off: liftoff (LiftoffResult), liftoff_many (LiftoffBatch); periods:
period_lower, period_lower_linear.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import KW_ONLY, dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from theory.errors import InvalidParameterError, LiftOffAtStartError, SimulationDivergedError

ArrayLike = float | np.ndarray

#: Gauss–Legendre nodes of the period quadrature (period_lower)
_PERIOD_NODES = 128
#: below this amplitude (rad) period_lower uses the Taylor series of F about θ°₁
_SERIES_MAX_AMPLITUDE = 0.1
#: |δ + sin θ0| below which a state with θ'0 = 0 is at rest at a stationary point (2.2)
_REST_TOL = 1e-12


def _check_jdh(j: float, delta: float, h: float) -> None:
    """Validate the nondimensional parameters of (1.1): j ≥ 1, δ ≥ 0, h > 0, all finite."""
    for name, value in (("j", j), ("delta", delta), ("h", h)):
        if not np.isscalar(value) or not math.isfinite(value):
            raise InvalidParameterError(f"{name} must be a finite scalar; got {value!r}")
    if j < 1:
        raise InvalidParameterError(
            f"(1.1) requires j = J/(M rho^2) = 1 + J_C/(M rho^2) >= 1; got j={j!r}")
    if delta < 0:
        raise InvalidParameterError(
            f"(1.1) requires the support shift delta = d/rho >= 0; got delta={delta!r}")
    if h <= 0:
        raise InvalidParameterError(
            f"(1.1) requires the hip height h = H/rho > 0; got h={h!r}")


def _out(x: np.ndarray) -> ArrayLike:
    """Return a Python float for 0-d results, the array otherwise."""
    return float(x) if np.ndim(x) == 0 else x


# --------------------------------------------------------------------------------------------
# Pointwise laws (nondimensional)
# --------------------------------------------------------------------------------------------
def Phi(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """Φ(θ) = j + h cos θ + δ sin θ of (1.3) — the effective inertia in (1.2).

    Args:
        theta: body angle θ (rad), any shape.
        j, delta, h: nondimensional parameters of (1.1).

    Returns:
        Φ(θ), dimensionless, shaped like ``theta``.
    """
    _check_jdh(j, delta, h)
    th = np.asarray(theta, dtype=float)
    return _out(j + h * np.cos(th) + delta * np.sin(th))


def dPhi(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """dΦ/dθ = −h sin θ + δ cos θ (from (1.3)); shaped like ``theta``."""
    _check_jdh(j, delta, h)
    th = np.asarray(theta, dtype=float)
    return _out(-h * np.sin(th) + delta * np.cos(th))


def d2Phi(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """d²Φ/dθ² = −h cos θ − δ sin θ = j − Φ(θ) (from (1.3)); shaped like ``theta``."""
    _check_jdh(j, delta, h)
    th = np.asarray(theta, dtype=float)
    return _out(-h * np.cos(th) - delta * np.sin(th))


def _theta_ddot(th: np.ndarray, om: np.ndarray, j: float, delta: float, h: float) -> np.ndarray:
    """θ'' of (1.2) without validation (internal, used inside ODE right-hand sides)."""
    s, c = np.sin(th), np.cos(th)
    phi = j + h * c + delta * s
    dphi = -h * s + delta * c
    with np.errstate(divide="ignore", invalid="ignore"):
        return (j * (delta + s) - dphi * om**2) / phi


def theta_ddot(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """θ'' = [j(δ + sin θ) − Φ'(θ) θ'²]/Φ(θ), the equation of motion (1.2) solved for θ''.

    Args:
        theta: θ (rad); omega: θ' (rad per unit τ); broadcastable arrays.
        j, delta, h: nondimensional parameters of (1.1).

    Returns:
        θ'' (rad per unit τ²), broadcast shape; ±inf where Φ(θ) = 0 (a critical angle (2.1)).
    """
    _check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    return _out(_theta_ddot(th, om, j, delta, h))


def F_potential(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """F(θ) = 2j ∫₀^θ Φ(u)(δ + sin u) du of (1.4), in closed form.

    The paper prints the prefactor as 2/j; differentiating (Φθ')² along (1.2) gives
    d(Φθ')²/dθ = 2jΦ(δ + sin θ), so the prefactor is 2j (docs/errata.md). Closed form:
    F = 2j[jδθ + (j + δ²)(1 − cos θ) + hδ sin θ + (h/2) sin²θ + δ(θ/2 − sin 2θ/4)].

    Returns:
        F(θ), dimensionless (units of θ'²), shaped like ``theta``; F(0) = 0.
    """
    _check_jdh(j, delta, h)
    th = np.asarray(theta, dtype=float)
    s, c = np.sin(th), np.cos(th)
    integral = (j * delta * th + (j + delta**2) * (1.0 - c) + h * delta * s + 0.5 * h * s**2
                + delta * (0.5 * th - 0.25 * np.sin(2.0 * th)))
    return _out(2.0 * j * integral)


def first_integral(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """The constant c = (Φ(θ) θ')² − F(θ) of the first integral (1.4); conserved along (1.2)."""
    _check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    s, c = np.sin(th), np.cos(th)
    phi = j + h * c + delta * s
    return _out((phi * om) ** 2 - np.asarray(F_potential(th, j, delta, h)))


def hip_torque(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """Servo-constraint hip torque q = Q/(Mgρ) ON THE BODY, counter-clockwise positive.

    Sign convention: the returned q is the torque the leg exerts on the body at O (the paper's
    text: "на корпус действует управляющий момент Q"); the leg receives −q. From the body's
    angular momentum about O, q = θ'' − sin θ, i.e. with (1.2)

        q = [j(δ + sin θ) − Φ'θ'²]/Φ − sin θ.

    The printed (1.5) and (1.7) equal −q, the torque on the LEG (docs/errata.md).

    Returns:
        q (units of Mgρ), broadcast shape; ±inf at a critical angle Φ = 0.
    """
    _check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    return _out(_theta_ddot(th, om, j, delta, h) - np.sin(th))


def vertical_reaction(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float
                      ) -> ArrayLike:
    """Vertical ground reaction R_z at S (units of Mg), (1.6) with θ'' eliminated by (1.2):

        R_z = [j(j − 1) + j cos θ (h + cos θ) − θ'²(h + j cos θ)] / (jΦ).

    The printed (1.8) has +θ'²(h + j cos θ); the sign is − (it must agree with (1.6) and (3.1);
    docs/errata.md). R_z = 1 at the stationary points (2.2).

    Returns:
        R_z, broadcast shape; ±inf at a critical angle Φ = 0.
    """
    _check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    c = np.cos(th)
    phi = j + h * c + delta * np.sin(th)
    with np.errstate(divide="ignore", invalid="ignore"):
        r_z = (j * (j - 1.0) + j * c * (h + c) - om**2 * (h + j * c)) / (j * phi)
    return _out(r_z)


def horizontal_reaction(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float
                        ) -> ArrayLike:
    """Horizontal ground reaction R_y at S along +Y (units of Mg); not printed in the paper.

    From R_S = M(a_C − g): R_y = (sin θ θ'² − cos θ θ'')/j, and with θ'' from (1.2)

        R_y = [θ'²(δ + j sin θ) − j cos θ (δ + sin θ)] / (jΦ).

    The friction the foot needs is |R_y|/R_z.

    Returns:
        R_y, broadcast shape; ±inf at a critical angle Φ = 0.
    """
    _check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    s, c = np.sin(th), np.cos(th)
    phi = j + h * c + delta * s
    with np.errstate(divide="ignore", invalid="ignore"):
        r_y = (om**2 * (delta + j * s) - j * c * (delta + s)) / (j * phi)
    return _out(r_y)


@dataclass(frozen=True)
class SupportLaw:
    """q, R_y and R_z of the servo constraint at one state, for control loops.

    The same laws as :func:`hip_torque`, :func:`horizontal_reaction` and
    :func:`vertical_reaction`, evaluated together on Python floats: (j, δ, h) are validated once,
    at construction, and a call costs about a microsecond (a servo calls it every step).

    Attributes:
        j, delta, h: nondimensional parameters of (1.1).
    """

    j: float
    delta: float
    h: float

    def __post_init__(self) -> None:
        _check_jdh(self.j, self.delta, self.h)

    def _phi(self, theta: float) -> tuple[float, float, float]:
        s, c = math.sin(theta), math.cos(theta)
        phi = self.j + self.h * c + self.delta * s
        if phi == 0.0:
            raise InvalidParameterError(f"the servo constraint needs Phi(theta) != 0 (2.1); theta={theta!r}")
        return s, c, phi

    def theta_ddot(self, theta: float, omega: float) -> float:
        """θ'' of (1.2) (rad per unit τ²) at θ (rad), θ' (rad per unit τ), as :func:`theta_ddot`.

        Raises:
            InvalidParameterError: Φ(θ) = 0 (a critical angle (2.1)).
        """
        s, c, phi = self._phi(theta)
        return self._acc(s, c, phi, omega)

    def _acc(self, s: float, c: float, phi: float, omega: float) -> float:
        """θ'' = [j(δ + sin θ) − Φ'θ'²]/Φ of (1.2) from sin θ, cos θ, Φ(θ)."""
        return (self.j * (self.delta + s) - (self.delta * c - self.h * s) * omega * omega) / phi

    def __call__(self, theta: float, omega: float) -> tuple[float, float, float]:
        """(q on the body (units Mgρ), R_y, R_z (units Mg)) at θ (rad), θ' (rad per unit τ).

        Raises:
            InvalidParameterError: Φ(θ) = 0 (a critical angle (2.1): the servo torque is unbounded).
        """
        j, delta, h = self.j, self.delta, self.h
        s, c, phi = self._phi(theta)
        w2 = omega * omega
        q = self._acc(s, c, phi, omega) - s                                  # θ'' − sin θ
        r_y = (w2 * (delta + j * s) - j * c * (delta + s)) / (j * phi)
        r_z = (j * (j - 1.0) + j * c * (h + c) - w2 * (h + j * c)) / (j * phi)
        return q, r_y, r_z


# --------------------------------------------------------------------------------------------
# Parameters and units
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BipedParams:
    """Physical parameters of the biped standing on one leg (SI). One source of truth for the
    theory and the MuJoCo model.

    Attributes:
        M: body mass (kg), > 0.
        rho: distance ρ = |OC| from the hip O to the body's centre of mass (m), > 0.
        J_C: the body's moment of inertia about C for rotation in the (Y, Z) plane (kg·m²), ≥ 0.
        d: support shift: the foot is at S = (d, 0) (m), ≥ 0.
        H: hip height: O = (0, H) (m), > 0.
        g: gravitational acceleration (m/s²), > 0.
        leg_mass: mass of each leg in the MuJoCo model (kg), ≥ 0; None → :attr:`leg_mass_kg`
            default 1e-3·M (the theory's legs are massless).
        mu: Coulomb friction coefficient of the foot in the MuJoCo model, > 0.
    """

    M: float
    rho: float
    J_C: float
    d: float
    H: float
    g: float = 9.81
    _: KW_ONLY
    leg_mass: float | None = None
    mu: float = 10.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name == "leg_mass" and value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer) \
                    or not math.isfinite(value):
                raise InvalidParameterError(f"BipedParams.{f.name} must be a finite number; got {value!r}")
        rules = {"M": ("body mass", "> 0"), "rho": ("hip-to-centre-of-mass distance", "> 0"),
                 "J_C": ("central moment of inertia", ">= 0"), "d": ("support shift", ">= 0"),
                 "H": ("hip height", "> 0"), "g": ("gravity", "> 0"),
                 "leg_mass": ("leg mass", ">= 0"), "mu": ("friction coefficient", "> 0")}
        for name, (what, cond) in rules.items():
            value = getattr(self, name)
            if value is None:
                continue
            if (cond == "> 0" and not value > 0) or (cond == ">= 0" and not value >= 0):
                raise InvalidParameterError(
                    f"BipedParams.{name} ({what}) must be {cond} (1.1); got {value!r}")

    @property
    def J(self) -> float:
        """Moment of inertia about the hip O, J = J_C + Mρ² (kg·m²)."""
        return self.J_C + self.M * self.rho**2

    @property
    def time_scale(self) -> float:
        """Seconds per unit of τ: t = τ·√(J/(Mρg)) (1.1)."""
        return math.sqrt(self.J / (self.M * self.rho * self.g))

    @property
    def leg_mass_kg(self) -> float:
        """The MuJoCo leg mass (kg): ``leg_mass`` or, when None, 1e-3·M."""
        return 1e-3 * self.M if self.leg_mass is None else float(self.leg_mass)

    def nondimensional(self) -> tuple[float, float, float]:
        """(j, δ, h) = (J/(Mρ²), d/ρ, H/ρ) of (1.1)."""
        return self.J / (self.M * self.rho**2), self.d / self.rho, self.H / self.rho

    def replace(self, **changes: float) -> BipedParams:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class SIValues:
    """Quantities in SI: time t (s), angular rate ω = dθ/dt (rad/s), hip torque Q (N·m), ground
    force R_S (N). Fields are None where not requested."""

    t: ArrayLike | None = None
    omega: ArrayLike | None = None
    Q: ArrayLike | None = None
    R_S: ArrayLike | None = None


@dataclass(frozen=True)
class NondimValues:
    """Quantities in the units (1.1): τ, θ' = dθ/dτ, q = Q/(Mgρ), R = R_S/(Mg); None where not
    requested."""

    tau: ArrayLike | None = None
    omega: ArrayLike | None = None
    q: ArrayLike | None = None
    R: ArrayLike | None = None


def _scaled(x: ArrayLike | None, factor: float) -> ArrayLike | None:
    return None if x is None else _out(np.asarray(x, dtype=float) * factor)


def to_si(params: BipedParams, tau: ArrayLike | None = None, omega: ArrayLike | None = None,
          q: ArrayLike | None = None, R: ArrayLike | None = None) -> SIValues:
    """Convert nondimensional τ, θ', q, R of (1.1) to SI t (s), dθ/dt (rad/s), Q (N·m), R_S (N).

    The one place for these conversions: t = τ·T with T = √(J/(Mρg)), dθ/dt = θ'/T,
    Q = q·Mgρ, R_S = R·Mg.
    """
    T = params.time_scale
    return SIValues(t=_scaled(tau, T), omega=_scaled(omega, 1.0 / T),
                    Q=_scaled(q, params.M * params.g * params.rho), R_S=_scaled(R, params.M * params.g))


def to_nondimensional(params: BipedParams, t: ArrayLike | None = None, omega: ArrayLike | None = None,
                      Q: ArrayLike | None = None, R_S: ArrayLike | None = None) -> NondimValues:
    """Inverse of :func:`to_si`: τ = t/T, θ' = T·dθ/dt, q = Q/(Mgρ), R = R_S/(Mg)."""
    T = params.time_scale
    return NondimValues(tau=_scaled(t, 1.0 / T), omega=_scaled(omega, T),
                        q=_scaled(Q, 1.0 / (params.M * params.g * params.rho)),
                        R=_scaled(R_S, 1.0 / (params.M * params.g)))


# --------------------------------------------------------------------------------------------
# Stationary and critical points, stability (§2)
# --------------------------------------------------------------------------------------------
def stationary_points(j: float, delta: float) -> np.ndarray:
    """Stationary solutions (2.2) of (1.2): sin θ° = −δ, cos θ°₁,₂ = ∓√(1 − δ²).

    Args:
        j: nondimensional inertia (1.1), ≥ 1 (the points do not depend on it).
        delta: support shift δ ≥ 0.

    Returns:
        array([θ°₁, θ°₂]) (rad) with the lower point θ°₁ = −π + arcsin δ ∈ [−π, −π/2] and the
        upper point θ°₂ = −arcsin δ ∈ [−π/2, 0]; one double point [−π/2] when δ = 1; empty
        (shape (0,)) when δ > 1.
    """
    _check_jdh(j, delta, 1.0)
    if delta > 1:
        return np.empty(0)
    if delta == 1:
        return np.array([-math.pi / 2])
    a = math.asin(delta)
    return np.array([-math.pi + a, -a])


def critical_points(j: float, delta: float, h: float) -> np.ndarray:
    """Critical angles (2.1), the roots of Φ(θ*) = 0 where the servo constraint breaks:

        sin θ*₁,₂ = (−jδ ± h√(r² − j²))/r²,  cos θ*₁,₂ = (−jh ∓ δ√(r² − j²))/r²,  r = √(δ² + h²).

    Returns:
        array([θ*₁, θ*₂]) (rad) with θ*₁ ∈ [−3π/2, −π/2] (where dΦ/dθ = −√(r² − j²) ≤ 0) and
        θ*₂ ∈ [−π, 0] (dΦ/dθ = +√(r² − j²)); one double root when r = j; empty when r < j.
    """
    _check_jdh(j, delta, h)
    r2 = delta**2 + h**2
    if r2 < j**2:
        return np.empty(0)
    w = math.sqrt(r2 - j**2)
    th1 = math.atan2((-j * delta + h * w) / r2, (-j * h - delta * w) / r2)   # in (−π, π]
    th2 = math.atan2((-j * delta - h * w) / r2, (-j * h + delta * w) / r2)
    th1 = th1 - 2 * math.pi if th1 > -math.pi / 2 else th1                   # → [−3π/2, −π/2]
    th2 = th2 - 2 * math.pi if th2 > 0 else th2                              # → [−π, 0]
    if w == 0:
        return np.array([th2])
    return np.array([th1, th2])


def stability_bound_h(j: float, delta: float) -> float:
    """h(δ) = (j − δ²)/√(1 − δ²) of (2.6)/(3.7): the lower equilibrium is stable iff h < h(δ).

    Returns +inf for δ ≥ 1 (no lower equilibrium to destabilise). For j < 2 the curve has its
    minimum h_min = 2√(j − 1) at δ = √(2 − j) (the printed "2√(1 − j)" is a slip; errata).
    """
    _check_jdh(j, delta, 1.0)
    if delta >= 1:
        return math.inf
    return (j - delta**2) / math.sqrt(1 - delta**2)


def lower_equilibrium_stable(j: float, delta: float, h: float) -> bool:
    """Stability (2.4) ⇔ (2.6) of the lower equilibrium θ°₁: Φ(θ°₁) > 0 ⇔ h < (j − δ²)/√(1 − δ²).

    The linearization (2.3) φ'' = [j cos θ°/Φ(θ°)] φ has cos θ°₁ < 0, so it is a centre iff
    Φ(θ°₁) > 0. False when there is no lower equilibrium (δ ≥ 1).
    """
    _check_jdh(j, delta, h)
    return delta < 1 and h < stability_bound_h(j, delta)


def linear_coefficient(j: float, delta: float, h: float) -> np.ndarray:
    """λ² = j cos θ°/Φ(θ°) of the linearization (2.3) at each stationary point (order of
    :func:`stationary_points`): λ² < 0 is a centre (stable), λ² > 0 a saddle; ±inf if Φ(θ°) = 0."""
    th = stationary_points(j, delta)
    phi = j + h * np.cos(th) + delta * np.sin(th)
    with np.errstate(divide="ignore"):
        return j * np.cos(th) / phi


def stability_deltas(j: float, h: float) -> np.ndarray:
    """The roots δ₁ < δ₂ in [0, 1) of h = (j − δ²)/√(1 − δ²) (3.7) for a fixed h (Fig. 5).

    Squaring gives u² + (h² − 2j)u + j² − h² = 0 for u = δ², so
    u = [2j − h² ∓ h√(h² − 4(j − 1))]/2: real iff h ≥ 2√(j − 1).

    Returns:
        the roots in [0, 1), ascending (0, 1 or 2 of them).
    """
    _check_jdh(j, 0.0, h)
    disc = h**2 - 4 * (j - 1)
    if disc < 0:
        return np.empty(0)
    u = np.array([(2 * j - h**2 - h * math.sqrt(disc)) / 2, (2 * j - h**2 + h * math.sqrt(disc)) / 2])
    u = u[(u >= 0) & (u < 1)]
    return np.unique(np.sqrt(u))


def continuous_passage(j: float, delta: float, h: float) -> bool:
    """Condition (2.8): δ + sin θ*₂ > 0, i.e. a phase curve θ'(c*₂, θ) crosses θ*₂ with finite speed.

    From (2.1), r²(δ + sin θ*₂) = δ(r² − j) − h√(r² − j²), and
    δ²(r² − j)² − h²(r² − j²) = r²[(j − δ²)² − h²(1 − δ²)], so for r > j

        δ + sin θ*₂ > 0  ⇔  h²(1 − δ²) < (j − δ²)².

    The printed (2.8) has ">" — the opposite, which would contradict the paper's own statement
    "finite speed through θ*₂ ⇔ the lower equilibrium is stable" (errata). Always true for δ > 1.
    False when there are no critical points (r ≤ j).
    """
    _check_jdh(j, delta, h)
    if delta**2 + h**2 <= j**2:
        return False
    return h**2 * (1 - delta**2) < (j - delta**2) ** 2


def omega_at_critical(j: float, delta: float, h: float) -> float | None:
    """θ'(c*₂, θ*₂) of (2.7)/(2.9), the finite speed (≥ 0; the curve has both signs) at θ*₂:

        θ'² = j(δ + sin θ*₂)/Φ'(θ*₂) = j[δ(r² − j) − h√(r² − j²)] / (r²√(r² − j²)).

    Returns None when (2.8) fails (no real finite speed) or r ≤ j. In rad/s:
    ``to_si(params, omega=value).omega``.
    """
    if not continuous_passage(j, delta, h):
        return None
    r2 = delta**2 + h**2
    w = math.sqrt(r2 - j**2)
    return math.sqrt(j * (delta * (r2 - j) - h * w) / (r2 * w))


def c_star(j: float, delta: float, h: float) -> float | None:
    """c*₂: the first-integral constant (1.4) of the curve through θ*₂ with finite speed.

    At Φ = 0, c = (Φθ')² − F = −F(θ*₂). None when (2.8) fails or r ≤ j.
    """
    if not continuous_passage(j, delta, h):
        return None
    return -float(F_potential(critical_points(j, delta, h)[-1], j, delta, h))


def theta_ddot_at_critical(j: float, delta: float, h: float) -> float | None:
    """θ''(c*₂, θ*₂): the finite acceleration on the continuous curve at θ*₂.

    θ'' = N/Φ with N = j(δ + sin θ) − Φ'θ'² is 0/0 there; l'Hôpital along the motion gives
    3Φ'θ'' = j cos θ*₂ − Φ''θ'², and Φ''(θ*) = j, Φ'(θ*₂) = √(r² − j²), so

        θ''(c*₂, θ*₂) = jδ(1 − j)/(3(r² − j²)).

    The printed text has 3√(r² − j²) in the denominator (errata). None when (2.8) fails.
    """
    if not continuous_passage(j, delta, h):
        return None
    return j * delta * (1 - j) / (3 * (delta**2 + h**2 - j**2))


# --------------------------------------------------------------------------------------------
# Classification (Fig. 2/3) and κ-curve strips (Fig. 4/5)
# --------------------------------------------------------------------------------------------
class Portrait(enum.Enum):
    """Phase-portrait type of Fig. 2/3 (Latin transliteration of а б в г д).

    а: r < j, δ ≤ 1 — stable lower, unstable upper equilibrium, no critical points.
    б: r < j, δ > 1 — no stationary and no critical points: unbounded spin.
    в: r ≥ j, δ > 1 — critical points only.
    г: r ≥ j, δ ≤ 1, h < (j − δ²)/√(1 − δ²) — stable lower equilibrium and critical points.
    д: h ≥ (j − δ²)/√(1 − δ²) (implies r ≥ j) — both equilibria unstable, critical points.
    """

    A = "a"
    B = "b"
    V = "v"
    G = "g"
    D = "d"

    @property
    def cyrillic(self) -> str:
        """The paper's letter: а, б, в, г, д."""
        return {"a": "а", "b": "б", "v": "в", "g": "г", "d": "д"}[self.value]


def classify(j: float, delta: float, h: float) -> Portrait:
    """Portrait type of (j, δ, h) by the surfaces δ = 1, h = (j − δ²)/√(1 − δ²), r = j (§2, Fig. 2).

    Boundary convention (the paper's open/closed choices, cf. θ_v in §5): δ = 1 counts with δ < 1
    (a double stationary point), r = j with r > j (a double critical point), h on the curve (2.6)
    as unstable (д).
    """
    _check_jdh(j, delta, h)
    critical = delta**2 + h**2 >= j**2
    if delta > 1:
        return Portrait.V if critical else Portrait.B
    if h >= stability_bound_h(j, delta):
        return Portrait.D
    return Portrait.G if critical else Portrait.A


class KappaType(enum.Enum):
    """Shape of the curve κ(θ) = ±√f(θ) (Fig. 4), the strips 1°–3° of Fig. 5.

    1°: h < 2√(j − 1) for j < 2, h < j for j ≥ 2 — f has no roots, poles θ_h1, θ_h2;
    2°: 2√(j − 1) ≤ h < j, j < 2 — poles and four roots θ1..θ4;
    3°: h ≥ j — no poles (h = j: a removable point at −π), roots θ1, θ4.

    j = 1 (a point-mass body) is counted as 3°: then f = cos θ identically (the pole cancels),
    continuous with the two roots −3π/2, −π/2.
    """

    ONE = "1°"
    TWO = "2°"
    THREE = "3°"


def kappa_type(j: float, h: float) -> KappaType:
    """Strip of Fig. 5 / κ-curve variant of Fig. 4 for (j, h) (independent of δ, by (3.4))."""
    _check_jdh(j, 0.0, h)
    if h >= j or j == 1:
        return KappaType.THREE
    if j >= 2 or h < 2 * math.sqrt(j - 1):     # j ≥ 2: the real roots have |cos θ| > 1
        return KappaType.ONE
    return KappaType.TWO


def kappa_f(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """f(θ) of (3.2) ⇔ (3.4): f = j(cos²θ + h cos θ + j − 1)/(h + j cos θ) (independent of δ).

    Along a phase curve R_z = (f − θ'²)(h + j cos θ)/(jΦ) (3.1), so R_z changes sign on
    θ'² = f(θ) and on the critical lines Φ = 0. ±inf at the poles θ_h1, θ_h2.
    """
    _check_jdh(j, delta, h)
    c = np.cos(np.asarray(theta, dtype=float))
    if j == 1:                  # (c² + hc)/(h + c) = c: the pole is removable
        return _out(c)
    with np.errstate(divide="ignore", invalid="ignore"):
        return _out(j * (c**2 + h * c + j - 1) / (h + j * c))


def kappa(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """The upper branch κ(θ) = +√f(θ) of (3.3) (the lower is −κ); NaN where f(θ) < 0, i.e.
    where the curve does not exist (a plotting-friendly gap). κ(0) = √j (3.5)."""
    f = np.asarray(kappa_f(theta, j, delta, h))
    with np.errstate(invalid="ignore"):
        return _out(np.where(f >= 0, np.sqrt(np.where(f >= 0, f, 0.0)), np.nan))


def kappa_poles(j: float, h: float) -> np.ndarray:
    """Poles of f (3.4), h + j cos θ = 0: [θ_h1, θ_h2] with θ_h2 = −arccos(−h/j), θ_h1 = −2π − θ_h2;
    empty when h ≥ j, or j = 1 (where the pole cancels: f = cos θ)."""
    _check_jdh(j, 0.0, h)
    if h >= j or j == 1:
        return np.empty(0)
    th2 = -math.acos(-h / j)
    return np.array([-2 * math.pi - th2, th2])


def kappa_roots(j: float, h: float) -> np.ndarray:
    """Roots of f (3.4) on [−2π, 0]: cos θ = x with x² + hx + j − 1 = 0, |x| ≤ 1.

    cos θ_3,4 = (−h ∓ √(h² − 4j + 4))/2, θ_3,4 = −arccos(·), θ_1 = −2π − θ_4, θ_2 = −2π − θ_3.
    (The printed "−arccos[½(∓h − √(h² − 4j + 4))]" is a slip; errata.)

    Returns:
        ascending [θ1, θ2, θ3, θ4] in strip 2°, [θ1, θ4] in strip 3°, empty in strip 1°.
    """
    _check_jdh(j, 0.0, h)
    disc = h**2 - 4 * (j - 1)
    if disc < 0:
        return np.empty(0)
    xs = np.array([(-h - math.sqrt(disc)) / 2, (-h + math.sqrt(disc)) / 2])
    if j == 1:                  # x = −h is the cancelled pole: f = cos θ has only x = 0
        xs = np.array([0.0])
    xs = xs[(xs >= -1) & (xs <= 1)]
    right = -np.arccos(xs)          # θ3, θ4 ∈ [−π, 0]
    return np.sort(np.concatenate([-2 * math.pi - right, right]))


def rz_positive(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> np.ndarray:
    """Mask of the region of bound motion R_z > 0 (§3) on (θ, θ') arrays (broadcast), from (1.8)
    corrected; False on the critical lines Φ = 0. Equivalent to (3.6) off the critical strip and
    its opposite inside (θ*₁, θ*₂)."""
    rz = np.asarray(vertical_reaction(theta, omega, j, delta, h))
    return np.isfinite(rz) & (rz > 0)


@dataclass(frozen=True)
class Fig5Region:
    """Where (j, δ, h) lies on Fig. 5: the strip (κ type), the phase-portrait type, and the
    paper's sub-region letter inside the strip (its own labelling: e.g. "2°в" is the part of
    strip 2° between δ₁ and δ₂, whose portrait is of type д)."""

    strip: KappaType
    portrait: Portrait
    sector: str

    @property
    def label(self) -> str:
        """The paper's label, e.g. "1°г", "2°в", "3°а"."""
        return f"{self.strip.value}{self.sector}"


def fig5_region(j: float, delta: float, h: float) -> Fig5Region:
    """Label (j, δ, h) with its Fig. 5 strip and sub-region (§3).

    Strip 1°: sub-regions а, б, в, г are the portrait types. Strip 2° (j < 2): а (r < j),
    б (r ≥ j, δ ≤ δ₁: type г with δ < √(2 − j)), в (δ₁ < δ < δ₂: type д), г (δ₂ ≤ δ ≤ 1: type г
    with δ > √(2 − j)), д (δ > 1: type в). Strip 3°: а (δ ≤ δ₂: type д), б (δ₂ < δ ≤ 1: type г),
    в (δ > 1: type в). j = 1 (outside the paper's Fig. 5) is labelled by the portrait letter.
    """
    strip, portrait = kappa_type(j, h), classify(j, delta, h)
    p = portrait.cyrillic
    if strip is KappaType.TWO:
        sector = {"а": "а", "д": "в", "в": "д"}.get(p) or ("б" if delta < math.sqrt(2 - j) else "г")
    elif strip is KappaType.THREE and j > 1:
        sector = {"д": "а", "г": "б", "в": "в"}[p]
    else:
        sector = p
    return Fig5Region(strip=strip, portrait=portrait, sector=sector)


def single_connected(j: float, delta: float, h: float) -> bool:
    """Condition of §4 for a connected region R_z > 0 (long unbounded spin possible):
    r < j and, when j < 2, h < 2√(j − 1) (strip 1°, portrait а or б).

    In SI with K² = J_C/M: r < j ⇔ ρ√(d² + H²) < ρ² + K², and h < 2√(j − 1) ⇔ H < 2K. The
    printed (4.1) "d² + H² < K²" is only sufficient for the first (errata); see
    :func:`single_connected_si`.
    """
    _check_jdh(j, delta, h)
    return delta**2 + h**2 < j**2 and kappa_type(j, h) is KappaType.ONE


def single_connected_si(params: BipedParams) -> bool:
    """:func:`single_connected` of ``params.nondimensional()`` (the dimensional (4.1))."""
    return single_connected(*params.nondimensional())


# --------------------------------------------------------------------------------------------
# Lift-off (§3–§4)
# --------------------------------------------------------------------------------------------
class LiftoffReason(enum.Enum):
    """Why :func:`liftoff` stopped."""

    RZ_ZERO = "R_z = 0"              #: the vertical reaction vanished: the foot lifts off
    PHI_ZERO = "Phi = 0"             #: a critical angle (2.1): the servo torque is unbounded
    BOUNDED = "bounded"              #: a closed orbit with R_z > 0 on all of it: never lifts off
    TAU_MAX = "tau_max"              #: neither before tau_max


@dataclass(frozen=True)
class LiftoffResultSI:
    """:class:`LiftoffResult` in SI: t (s), theta (rad), omega = dθ/dt (rad/s)."""

    t: float | None
    theta: float | None
    omega: float | None
    reason: LiftoffReason


@dataclass(frozen=True)
class LiftoffResult:
    """First loss of the unilateral contact or of the servo constraint along (1.2).

    Attributes:
        tau: nondimensional time of the event, or None (reason BOUNDED or TAU_MAX).
        theta: θ at the event (rad, continuous along the motion — not wrapped into [−2π, 0]),
            or None.
        omega: θ' at the event (rad per unit τ), or None (also None at Φ = 0, where θ' = ±inf
            unless the orbit is the continuous one through θ*₂).
        reason: :class:`LiftoffReason`.
    """

    tau: float | None
    theta: float | None
    omega: float | None
    reason: LiftoffReason

    def to_si(self, params: BipedParams) -> LiftoffResultSI:
        """The same event in SI units of ``params`` (via :func:`to_si`)."""
        si = to_si(params, tau=self.tau, omega=self.omega)
        return LiftoffResultSI(t=si.t, theta=self.theta, omega=si.omega, reason=self.reason)


def _rz_numerator_p(th: np.ndarray, p: np.ndarray, j: float, delta: float, h: float) -> np.ndarray:
    """E = Φ²[j(j − 1) + j cos θ(h + cos θ)] − p²(h + j cos θ) with p = Φθ', so R_z = E/(jΦ³)."""
    s, c = np.sin(th), np.cos(th)
    phi = j + h * c + delta * s
    return phi**2 * (j * (j - 1) + j * c * (h + c)) - p**2 * (h + j * c)


def _rz_numerator_rate(th: ArrayLike, p: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """d(s₀E)/dσ along the regularized flow of :func:`liftoff` (s₀² = 1):
    p[2ΦΦ'A + Φ²A' − p²B'] − 2jpBΦ(δ + sin θ) with A = j(j − 1) + j cos θ(h + cos θ),
    B = h + j cos θ. Its zeros (− → +) are the minima of s₀E, i.e. of R_z·Φ²·sign Φ."""
    s, c = np.sin(th), np.cos(th)
    phi, dphi = j + h * c + delta * s, -h * s + delta * c
    A, dA = j * (j - 1) + j * c * (h + c), -j * s * (h + 2 * c)
    B, dB = h + j * c, -j * s
    return p * (2 * phi * dphi * A + phi**2 * dA - 2 * j * B * phi * (delta + s) - p**2 * dB)


def _check_start(theta0: float, omega0: float, j: float, delta: float, h: float) -> float:
    """Validate the initial state (§4); return Φ(θ0)."""
    for name, v in (("theta0", theta0), ("omega0", omega0)):
        if not np.isscalar(v) or not math.isfinite(v):
            raise InvalidParameterError(f"{name} must be a finite scalar; got {v!r}")
    phi0 = float(Phi(theta0, j, delta, h))
    if abs(phi0) < 1e-12:
        raise LiftOffAtStartError(
            f"the servo constraint needs Phi(theta0) != 0 ((1.3), (2.1)); got Phi={phi0:.3g} at "
            f"theta0={theta0!r} for j={j}, delta={delta}, h={h}")
    rz0 = float(vertical_reaction(theta0, omega0, j, delta, h))
    if not rz0 > 0:
        raise LiftOffAtStartError(
            f"the unilateral contact needs R_z > 0 at tau = 0 ((1.8), §3); got R_z={rz0:.6g} at "
            f"theta0={theta0!r}, omega0={omega0!r} for j={j}, delta={delta}, h={h}")
    return phi0


def liftoff(j: float, delta: float, h: float, theta0: float, omega0: float, tau_max: float = 100.0,
            *, rtol: float = 1e-10, max_step: float = 0.05) -> LiftoffResult:
    """Integrate (1.2) from (θ0, θ'0) with the support fixed at +δ until R_z = 0 or Φ = 0.

    Method. (1.2) is integrated in the regularized form of its first integral: with p = Φθ'
    (so p' = j(δ + sin θ), from (1.2)) and a new time σ, dτ = |Φ| dσ,

        dθ/dσ = s₀p,  dp/dσ = s₀jΦ(δ + sin θ),  dτ/dσ = s₀Φ,  s₀ = sign Φ(θ0),

    which is smooth through the critical angles where θ' = p/Φ blows up, so Φ = 0 is reached in
    finite σ and located exactly. R_z = E/(jΦ³) with the smooth E = Φ²A(θ) − p²(h + j cos θ);
    the events are E = 0 and Φ = 0 (DOP853, dense output, Brent refinement).

    Tangential dips. An event is found where its function changes sign between steps; a dip of
    R_z below zero and back within one step would be missed. Two guards: the step is bounded
    (``max_step`` in σ), and the minima of s₀E (zeros of its analytic σ-derivative) are events
    too — if one of them has E ≤ 0 before the first detected event, the lift-off is the first
    zero of E before that minimum (a tangential touch E = 0 is reported at the touch).

    Closed orbits. Along a phase curve θ'² = (F(θ) + c)/Φ², so R_z is a function of θ alone;
    after the second turning point (θ' = 0) the whole θ-range of the orbit has been visited with
    R_z > 0, so the foot never lifts off: reason BOUNDED, tau None. A state at rest at a
    stationary point (2.2) (θ'0 = 0, |δ + sin θ0| ≤ 1e-12) is BOUNDED at once (R_z = 1).

    Args:
        j, delta, h: nondimensional parameters (1.1).
        theta0: initial angle (rad); omega0: initial θ' (rad per unit τ).
        tau_max: horizon (τ units), > 0.
        rtol: relative tolerance of the integrator (atol = rtol·1e-2).
        max_step: largest step in σ (σ ≈ τ/Φ; Φ ≤ j + r).

    Returns:
        :class:`LiftoffResult`.

    Raises:
        InvalidParameterError: bad j, δ, h, tau_max or state.
        LiftOffAtStartError: R_z(θ0, θ'0) ≤ 0 or Φ(θ0) = 0 — the constraint does not hold at τ = 0.
    """
    _check_jdh(j, delta, h)
    if not (isinstance(tau_max, int | float) and math.isfinite(tau_max) and tau_max > 0):
        raise InvalidParameterError(f"tau_max must be a finite number > 0; got {tau_max!r}")
    phi0 = _check_start(theta0, omega0, j, delta, h)
    s0 = 1.0 if phi0 > 0 else -1.0

    def rhs(_s, y):
        th, p = y[0], y[1]
        phi = j + h * math.cos(th) + delta * math.sin(th)
        return [s0 * p, s0 * j * phi * (delta + math.sin(th)), s0 * phi]

    def ev_phi(_s, y):
        return j + h * math.cos(y[0]) + delta * math.sin(y[0])

    def ev_rz(_s, y):
        return s0 * float(_rz_numerator_p(y[0], y[1], j, delta, h))

    def ev_dip(_s, y):           # d(s0·E)/dσ: zero at each extremum of E along the motion
        return float(_rz_numerator_rate(y[0], y[1], j, delta, h))

    def ev_tau(_s, y):
        return y[2] - tau_max

    def ev_turn(_s, y):
        return y[1]

    ev_phi.terminal = ev_rz.terminal = ev_tau.terminal = True
    ev_rz.direction = -1.0
    ev_dip.direction = 1.0
    if omega0 == 0:
        # a turning point at σ = 0: count only later ones, via p/σ (→ dp/dσ(0) ≠ 0 as σ → 0)
        dp0 = s0 * j * phi0 * (delta + math.sin(theta0))
        if abs(delta + math.sin(theta0)) <= _REST_TOL:   # at rest at (2.2): R_z = 1 for ever
            return LiftoffResult(tau=None, theta=None, omega=None, reason=LiftoffReason.BOUNDED)

        def ev_turn(s, y):      # noqa: F811 — replaces the plain p event
            return y[1] / s if s > 0 else dp0

    ev_turn.terminal = 2 if omega0 != 0 else 1
    sigma_max = 1e3 * (tau_max + 1.0)
    sol = solve_ivp(rhs, (0.0, sigma_max), [theta0, phi0 * omega0, 0.0], method="DOP853",
                    rtol=rtol, atol=rtol * 1e-2, max_step=max_step, dense_output=True,
                    events=[ev_phi, ev_rz, ev_tau, ev_turn, ev_dip])
    t_phi, t_rz, t_tau, t_turn, t_dip = (np.asarray(e) for e in sol.t_events)
    ends = [(float(t[0]), reason) for t, reason in ((t_phi, LiftoffReason.PHI_ZERO),
                                                   (t_rz, LiftoffReason.RZ_ZERO),
                                                   (t_tau, LiftoffReason.TAU_MAX)) if t.size]
    if t_turn.size >= ev_turn.terminal:     # the orbit's whole θ-range visited with R_z > 0
        ends.append((float(t_turn[ev_turn.terminal - 1]), LiftoffReason.BOUNDED))
    if not ends:
        raise SimulationDivergedError(f"liftoff: integration of (1.2) failed: {sol.message}")
    sigma_end, reason = min(ends, key=lambda e: e[0])
    # guard against an undetected dip: a minimum of s0·E at or below zero before sigma_end
    for sd in t_dip[t_dip < sigma_end]:
        if ev_rz(sd, sol.sol(sd)) <= 0:
            lo = float(sol.t[max(np.searchsorted(sol.t, sd) - 1, 0)])
            lo = lo if ev_rz(lo, sol.sol(lo)) > 0 else 0.0
            if ev_rz(sd, sol.sol(sd)) == 0:
                sigma_end = float(sd)
            else:
                sigma_end = brentq(lambda s: ev_rz(s, sol.sol(s)), lo, float(sd), xtol=1e-14)
            reason = LiftoffReason.RZ_ZERO
            break
    if reason in (LiftoffReason.BOUNDED, LiftoffReason.TAU_MAX):
        return LiftoffResult(tau=None, theta=None, omega=None, reason=reason)
    th, p, tau = (float(v) for v in sol.sol(sigma_end))
    phi = float(Phi(th, j, delta, h))
    omega = None if reason is LiftoffReason.PHI_ZERO else p / phi
    return LiftoffResult(tau=tau, theta=th, omega=omega, reason=reason)


# --------------------------------------------------------------------------------------------
# Periods of the oscillation about the stable lower equilibrium (§2)
# --------------------------------------------------------------------------------------------
def _F_diff(x: ArrayLike, xa: float, base: float, j: float, delta: float, h: float) -> ArrayLike:
    """F(base + x) − F(base + xa) of (1.4), from the offsets x, xa (rad) about ``base``.

    Every term carries a factor (x − xa) or sin((x − xa)/2), computed from the offsets, so the
    difference keeps full relative accuracy for tiny oscillations about base = θ°₁.
    """
    x = np.asarray(x, dtype=float)
    dm, sm = 0.5 * (x - xa), base + 0.5 * (x + xa)
    diff = ((j * delta + 0.5 * delta) * (x - xa)
            + (j + delta**2) * 2 * np.sin(sm) * np.sin(dm)
            + h * delta * 2 * np.cos(sm) * np.sin(dm)
            + 0.5 * h * np.sin(2 * sm) * np.sin(2 * dm)
            - 0.5 * delta * np.cos(2 * sm) * np.sin(2 * dm))
    return 2 * j * diff


def _F_diff_series(x: ArrayLike, xa: float, j: float, delta: float, h: float, n_terms: int = 40
                   ) -> ArrayLike:
    """F(θ°₁ + x) − F(θ°₁ + xa) by the Taylor series of F about the lower equilibrium θ°₁, where
    F' = 2jΦ(δ + sin θ) vanishes exactly; used for small offsets (|x|, |xa| ≤ 0.3), where the
    closed-form difference loses relative accuracy near the turning points.

    F'(θ) = 2j[jδ + δ/2 + (j + δ²) sin θ + hδ cos θ + (h/2) sin 2θ − (δ/2) cos 2θ], so
    F^(n+1)(θ°₁) follows from sin θ°₁ = −δ, cos θ°₁ = −√(1 − δ²) (2.2), without round-off in θ°₁.
    """
    x = np.asarray(x, dtype=float)
    s1, c1 = -delta, -math.sqrt(1 - delta**2)
    s2, c2 = 2 * s1 * c1, c1**2 - s1**2
    total = np.zeros_like(x)
    xn, xan, fact = x.copy(), float(xa), 1.0
    for n in range(1, n_terms):          # F^(n+1)(θ°₁)/(n+1)! · (x^(n+1) − xa^(n+1))
        k = n % 4                        # derivative of order n of sin/cos at θ°₁
        dsin = (s1, c1, -s1, -c1)[k]
        dcos = (c1, -s1, -c1, s1)[k]
        dsin2 = 2**n * (s2, c2, -s2, -c2)[k]
        dcos2 = 2**n * (c2, -s2, -c2, s2)[k]
        deriv = 2 * j * ((j + delta**2) * dsin + h * delta * dcos + 0.5 * h * dsin2 - 0.5 * delta * dcos2)
        xn, xan, fact = xn * x, xan * xa, fact * (n + 1)
        total = total + deriv / fact * (xn - xan)
    return total


def _require_stable_lower(j: float, delta: float, h: float) -> float:
    """θ°₁ when it is stable (2.6), else a typed error naming the condition."""
    if delta >= 1:
        raise InvalidParameterError(
            f"(2.2) requires delta < 1 for a lower equilibrium; got delta={delta!r}")
    if not lower_equilibrium_stable(j, delta, h):
        raise InvalidParameterError(
            f"(2.6) requires h < (j - delta^2)/sqrt(1 - delta^2) = {stability_bound_h(j, delta):.6g} "
            f"for a stable lower equilibrium; got j={j}, delta={delta}, h={h}")
    return float(stationary_points(j, delta)[0])


def period_lower_linear(j: float, delta: float, h: float) -> float:
    """Small-oscillation period about θ°₁ from (2.3): T = 2π√(Φ(θ°₁)/(j√(1 − δ²))) (τ units).

    In seconds: ``to_si(params, tau=T).t``.

    Raises:
        InvalidParameterError: δ ≥ 1 or the lower equilibrium is unstable ((2.6) fails).
    """
    _check_jdh(j, delta, h)
    th1 = _require_stable_lower(j, delta, h)
    return 2 * math.pi * math.sqrt(float(Phi(th1, j, delta, h)) / (j * math.sqrt(1 - delta**2)))


def period_lower(j: float, delta: float, h: float, amplitude: float) -> float:
    """Exact period (τ units) of the oscillation about the stable lower equilibrium θ°₁ whose
    turning point on the smaller-θ side is θa = θ°₁ − amplitude.

    From (1.4), c = −F(θa) (θ' = 0 there); the other turning point θb > θ°₁ is the next root of F(θ) + c, and
    T = 2∫_{θa}^{θb} Φ dθ/√(F(θ) + c). The substitution θ = θa + (θb − θa)(1 − cos u)/2 removes
    the inverse-square-root end singularities (the turning points are simple roots), leaving a
    smooth integrand on [0, π] (F + c is evaluated as a difference from the nearer turning point,
    so it keeps its relative accuracy at both ends), integrated by Gauss–Legendre with ``_PERIOD_NODES`` nodes
    (exponential convergence; the test compares with twice the nodes).

    Args:
        amplitude: θ°₁ − θa (rad), > 0.

    Returns:
        T in τ units (in seconds: ``to_si(params, tau=T).t``); accurate to ~1e-11 relative.

    Raises:
        InvalidParameterError: δ ≥ 1, (2.6) fails, amplitude ≤ 0, or the motion from θa is not an
            oscillation about θ°₁ with Φ > 0 (it reaches a critical angle or passes over the upper
            equilibrium θ°₂).
    """
    _check_jdh(j, delta, h)
    th1 = _require_stable_lower(j, delta, h)
    if not (math.isfinite(amplitude) and amplitude > 0):
        raise InvalidParameterError(f"amplitude must be a finite number > 0; got {amplitude!r}")
    tha = th1 - amplitude
    upper = float(stationary_points(j, delta)[-1])
    lower_upper = upper - 2 * math.pi          # the upper equilibrium on the smaller-θ side

    crit = critical_points(j, delta, h)
    crit_in = [t for t in np.concatenate([crit, crit - 2 * np.pi, crit + 2 * np.pi])
               if tha - 1e-12 <= t <= upper]
    if tha <= lower_upper or crit_in:
        raise InvalidParameterError(
            f"period_lower: the turning point theta1 - amplitude = {tha:.6g} is not inside the "
            f"oscillation region about theta1 = {th1:.6g} (it must lie above the upper equilibrium "
            f"{lower_upper:.6g} with Phi > 0, (2.2)-(2.3)); got amplitude={amplitude}")
    grid = np.linspace(0.0, upper - th1, 2001)                  # offsets from θ°₁
    vals = np.asarray(_F_diff(grid, -amplitude, th1, j, delta, h))
    neg = np.nonzero(vals <= 0)[0]
    if neg.size == 0 or neg[0] == 0:
        raise InvalidParameterError(
            f"period_lower: the motion from theta1 - amplitude = {tha:.6g} passes over the upper "
            f"equilibrium {upper:.6g} (no second turning point): not an oscillation; "
            f"got amplitude={amplitude}")
    def fdiff(x, x_ref=-amplitude):
        """F(θ°₁ + x) − F(θ°₁ + x_ref) (x_ref a turning point, where F + c = 0)."""
        if amplitude <= _SERIES_MAX_AMPLITUDE:
            return _F_diff_series(x, x_ref, j, delta, h)
        return _F_diff(x, x_ref, th1, j, delta, h)

    xb = brentq(lambda x: float(fdiff(x)), grid[neg[0] - 1], grid[neg[0]], xtol=1e-300,
                rtol=4 * np.finfo(float).eps)
    thb = th1 + xb
    half = 0.5 * (xb + amplitude)

    u, w = np.polynomial.legendre.leggauss(_PERIOD_NODES)
    u = 0.5 * math.pi * (u + 1.0)                      # nodes on (0, π), never at the ends
    x = -amplitude + half * (1.0 - np.cos(u))                  # offsets from θ°₁
    t = th1 + x
    # F + c from the nearer turning point: full relative accuracy at both ends
    val = np.where(u < 0.5 * math.pi, fdiff(x), fdiff(x, xb))
    if np.any(val <= 0):
        raise InvalidParameterError(
            f"period_lower: F(theta) + c must be > 0 between the turning points {tha:.6g} and "
            f"{thb:.6g} (1.4); the amplitude {amplitude} is too close to the separatrix")
    value = 0.5 * math.pi * float(np.sum(w * np.asarray(Phi(t, j, delta, h)) * half * np.sin(u)
                                         / np.sqrt(val)))
    return 2 * value


# --------------------------------------------------------------------------------------------
# Many lift-off predictions at once (vectorized fixed-step integrator)
# --------------------------------------------------------------------------------------------
#: LiftoffReason of each integer code of :class:`LiftoffBatch`.reason_code
REASON_CODES = (LiftoffReason.RZ_ZERO, LiftoffReason.PHI_ZERO, LiftoffReason.BOUNDED,
                LiftoffReason.TAU_MAX)
_RZ, _PHI, _BOUNDED, _TAU = range(4)
#: interior sample fractions of each step at which the events are also checked (dip guard)
_SUBSAMPLES = np.linspace(0.0, 1.0, 5)


@dataclass(frozen=True)
class LiftoffBatch:
    """Lift-off predictions for N initial states (arrays of shape (N,)).

    Attributes:
        tau, theta, omega: as :class:`LiftoffResult`, with NaN where the scalar result has None
            (no event before tau_max, a bounded orbit, or θ' at Φ = 0).
        reason_code: int index into :data:`REASON_CODES`.
    """

    tau: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    reason_code: np.ndarray

    @property
    def reasons(self) -> list[LiftoffReason]:
        """The :class:`LiftoffReason` of each state."""
        return [REASON_CODES[k] for k in self.reason_code]

    def to_si(self, params: BipedParams) -> LiftoffBatch:
        """The same predictions with tau → t (s) and omega → dθ/dt (rad/s) (via :func:`to_si`)."""
        si = to_si(params, tau=self.tau, omega=self.omega)
        return LiftoffBatch(tau=np.asarray(si.t), theta=self.theta, omega=np.asarray(si.omega),
                            reason_code=self.reason_code)


def _batch_rhs(y: np.ndarray, s0: np.ndarray, j: float, delta: float, h: float) -> np.ndarray:
    """Regularized (1.2) (see :func:`liftoff`) for states y of shape (3, n): (θ, p, τ)."""
    th, p = y[0], y[1]
    sn = np.sin(th)
    phi = j + h * np.cos(th) + delta * sn
    return np.stack([s0 * p, s0 * j * phi * (delta + sn), s0 * phi])


def _hermite(y0, f0, y1, f1, u, step):
    """Cubic Hermite interpolant of the step (y0, f0) → (y1, f1) at fraction u ∈ [0, 1]."""
    u2, u3 = u * u, u * u * u
    return ((2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * step * f0
            + (-2 * u3 + 3 * u2) * y1 + (u3 - u2) * step * f1)


def liftoff_many(j: float, delta: float, h: float, theta0: ArrayLike, omega0: ArrayLike,
                 tau_max: float = 100.0, *, step: float = 0.01) -> LiftoffBatch:
    """:func:`liftoff` for many initial states at once (vectorized numpy; for sweeps).

    The same regularized system and the same stopping rules as :func:`liftoff` (R_z = 0, Φ = 0,
    second turning point ⇒ bounded, τ = tau_max), integrated by classical RK4 with a fixed step
    ``step`` in σ for all states together. Events are checked at the step ends and at three
    interior points of every step on the cubic Hermite interpolant, and located by 50 bisections
    on that interpolant. Tangential dips: as in :func:`liftoff`, the minima of s₀E (sign changes
    of its analytic σ-rate between samples) are located too, and E ≤ 0 at a minimum is a lift-off
    at the first zero before it. Accuracy: global RK4 error O(step⁴), about
    1e-8 in τ at the default step (tests compare with :func:`liftoff` on samples).

    Args:
        j, delta, h: nondimensional parameters (1.1).
        theta0, omega0: initial states (rad, rad per unit τ), broadcast to shape (N,).
        tau_max: horizon (τ units), > 0.
        step: RK4 step in σ, 0 < step ≤ 0.1.

    Raises:
        InvalidParameterError: bad parameters, non-finite states, or a bad step/tau_max.
        LiftOffAtStartError: some state has R_z ≤ 0 or Φ = 0 at τ = 0 (the first one is named).
    """
    _check_jdh(j, delta, h)
    if not (isinstance(tau_max, int | float) and math.isfinite(tau_max) and tau_max > 0):
        raise InvalidParameterError(f"tau_max must be a finite number > 0; got {tau_max!r}")
    if not (isinstance(step, int | float) and 0 < step <= 0.1):
        raise InvalidParameterError(f"step must satisfy 0 < step <= 0.1; got {step!r}")
    th0, om0 = (np.ravel(a).astype(float) for a in np.broadcast_arrays(theta0, omega0))
    if not (np.all(np.isfinite(th0)) and np.all(np.isfinite(om0))):
        raise InvalidParameterError("theta0 and omega0 must be finite")
    phi0 = np.asarray(Phi(th0, j, delta, h))
    rz0 = np.asarray(vertical_reaction(th0, om0, j, delta, h))
    bad = np.nonzero((np.abs(phi0) < 1e-12) | ~(rz0 > 0))[0]
    if bad.size:
        k = int(bad[0])
        _check_start(float(th0[k]), float(om0[k]), j, delta, h)   # raises with the message
    n = th0.size
    s0 = np.where(phi0 > 0, 1.0, -1.0)
    p0 = phi0 * om0
    dp0 = s0 * j * phi0 * (delta + np.sin(th0))
    # sign of p just after the start, and how many turning points close the orbit
    p_sign = np.where(p0 != 0, np.sign(p0), np.sign(dp0))
    turns_needed = np.where(p0 != 0, 2, 1)
    turns = np.zeros(n, dtype=int)

    tau = np.full(n, np.nan)
    theta = np.full(n, np.nan)
    omega = np.full(n, np.nan)
    code = np.full(n, _TAU)
    stationary = (p0 == 0) & (np.abs(delta + np.sin(th0)) <= _REST_TOL)   # at rest at (2.2)
    code[stationary] = _BOUNDED
    active = np.nonzero(~stationary)[0]
    y = np.stack([th0, p0, np.zeros(n)])[:, active]
    s0a, p_sign_a = s0[active], p_sign[active]

    def events(ys, sub=slice(None)):           # (4, m) event functions, all > 0 while running
        th, p, t = ys[0], ys[1], ys[2]
        return np.stack([s0a[sub] * _rz_numerator_p(th, p, j, delta, h),
                         s0a[sub] * (j + h * np.cos(th) + delta * np.sin(th)),
                         p * p_sign_a[sub], tau_max - t])

    def bisect(fun, ends, m_idx, lo, hi):
        """u in [lo, hi] where fun(state(u)) turns from > 0 to ≤ 0 (50 halvings)."""
        ya, fa, yb, fb = (a[:, m_idx] for a in ends)
        for _it in range(50):
            mid = 0.5 * (lo + hi)
            pos = fun(_hermite(ya, fa, yb, fb, mid, step), m_idx) > 0
            lo, hi = np.where(pos, mid, lo), np.where(pos, hi, mid)
        return hi

    def dip(ys, sub):                          # −d(s0·E)/dσ: turns ≤ 0 at a minimum of s0·E
        return -_rz_numerator_rate(ys[0], ys[1], j, delta, h)

    max_steps = int(math.ceil(1e3 * (tau_max + 1.0) / step))
    n_sub = len(_SUBSAMPLES)
    for _ in range(max_steps):
        if active.size == 0:
            break
        f0 = _batch_rhs(y, s0a, j, delta, h)
        k2 = _batch_rhs(y + 0.5 * step * f0, s0a, j, delta, h)
        k3 = _batch_rhs(y + 0.5 * step * k2, s0a, j, delta, h)
        k4 = _batch_rhs(y + step * k3, s0a, j, delta, h)
        y1 = y + step / 6 * (f0 + 2 * k2 + 2 * k3 + k4)
        f1 = _batch_rhs(y1, s0a, j, delta, h)
        ends = (y, f0, y1, f1)
        samples = [_hermite(y, f0, y1, f1, u, step) for u in _SUBSAMPLES]
        g = np.stack([events(ys) for ys in samples[1:]])          # (sample, event, m)
        hit = g <= 0
        first = np.where(hit.any(axis=0), hit.argmax(axis=0), n_sub)   # (event, m)
        # dip guard: a minimum of s0·E inside a sample interval, with E ≤ 0 there
        dv = np.stack([dip(ys, slice(None)) for ys in samples])  # (n_sub, m)
        turn_up = (dv[:-1] > 0) & (dv[1:] <= 0)                   # −rate: + → − is a minimum
        k_dip = np.where(turn_up.any(axis=0), turn_up.argmax(axis=0), n_sub)
        cand = np.nonzero((k_dip < first[0]) & (k_dip < n_sub))[0]
        u_dip_e = np.full(active.size, np.inf)
        if cand.size:
            lo, hi = _SUBSAMPLES[k_dip[cand]], _SUBSAMPLES[k_dip[cand] + 1]
            u_min = bisect(dip, ends, cand, lo, hi)
            e_min = events(_hermite(*(a[:, cand] for a in ends), u_min, step), cand)[0]
            below = np.nonzero(e_min <= 0)[0]
            if below.size:
                c2 = cand[below]
                u_dip_e[c2] = bisect(lambda ys, sub: events(ys, sub)[0], ends, c2,
                                     _SUBSAMPLES[k_dip[c2]], u_min[below])
        if not hit.any() and not np.isfinite(u_dip_e).any():
            y = y1
            continue
        # locate each event that occurs in this step by bisection on the interpolant
        u_ev = np.full(first.shape, np.inf)
        for e in range(4):
            m_idx = np.nonzero(first[e] < n_sub - 1)[0]
            if m_idx.size:
                u_ev[e, m_idx] = bisect(lambda ys, sub, e=e: events(ys, sub)[e], ends, m_idx,
                                        _SUBSAMPLES[first[e, m_idx]], _SUBSAMPLES[first[e, m_idx] + 1])
        u_ev[0] = np.minimum(u_ev[0], u_dip_e)
        # turning points: count, flip the expected sign; the orbit is closed at the needed count
        turn_here = np.isfinite(u_ev[2])
        turns_a = turns[active] + turn_here
        closes = turn_here & (turns_a >= turns_needed[active])
        u_close = np.where(closes, u_ev[2], np.inf)
        u_stop = np.stack([u_ev[0], u_ev[1], u_close, u_ev[3]])
        which = np.argmin(u_stop, axis=0)
        u_first = u_stop[which, np.arange(active.size)]
        done = np.isfinite(u_first)
        if done.any():
            d = np.nonzero(done)[0]
            yd = _hermite(y[:, d], f0[:, d], y1[:, d], f1[:, d], u_first[d], step)
            gi = active[d]
            code[gi] = which[d]
            lifted = which[d] <= _PHI
            tau[gi] = np.where(lifted, yd[2], np.nan)
            theta[gi] = np.where(lifted, yd[0], np.nan)
            phi_d = j + h * np.cos(yd[0]) + delta * np.sin(yd[0])
            with np.errstate(divide="ignore", invalid="ignore"):
                omega[gi] = np.where(which[d] == _RZ, yd[1] / phi_d, np.nan)
        turns[active] = turns_a
        p_sign_a = np.where(turn_here, -p_sign_a, p_sign_a)
        keep = ~done
        active, y, s0a, p_sign_a = active[keep], y1[:, keep], s0a[keep], p_sign_a[keep]
    return LiftoffBatch(tau=tau, theta=theta, omega=omega, reason_code=code)
