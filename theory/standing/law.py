"""The servo-constraint law of standing on one unfixed leg and its parameters (Beletsky & Golubitskaya, §1).

Pointwise laws (1.2)-(1.8): Phi, dPhi, d2Phi, theta_ddot, F_potential, first_integral, hip_torque,
vertical_reaction, horizontal_reaction; SupportLaw (the last three fused for control loops);
parameters and units: BipedParams, to_si, to_nondimensional. The frames, variables and the
derivation are described in :mod:`legval.theory.standing` (the package docstring).
"""


from __future__ import annotations

import dataclasses
import math
from dataclasses import KW_ONLY, dataclass

import numpy as np

from legval.theory import validate
from legval.theory.errors import InvalidParameterError

ArrayLike = float | np.ndarray

#: declared kinds (legval.theory.validate.declare): θ, θ' arrays of finite reals; j, δ, h finite
#: reals whose ranges (1.1) :func:`check_jdh` checks
THETA = validate.Reals(-2.8, unit="rad")
OMEGA = validate.Reals(0.1, unit="rad per unit tau")
J = validate.Real(1.5)
DELTA = validate.Real(0.3)
H = validate.Real(0.8)


@validate.declare(j=validate.Checked(1.5), delta=validate.Checked(0.3), h=validate.Checked(0.8))
def check_jdh(j: float, delta: float, h: float) -> None:
    """Validate the nondimensional parameters of (1.1): j ≥ 1, δ ≥ 0, h > 0, all finite."""
    for name, value in (("j", j), ("delta", delta), ("h", h)):
        validate.real(name, value, physical=True, divisor=name == "h")  # a finite real scalar
    if j < 1:
        raise InvalidParameterError(
            f"(1.1) requires j = J/(M rho^2) = 1 + J_C/(M rho^2) >= 1; got j={j!r}")
    if delta < 0:
        raise InvalidParameterError(
            f"(1.1) requires the support shift delta = d/rho >= 0; got delta={delta!r}")
    if h <= 0:
        raise InvalidParameterError(
            f"(1.1) requires the hip height h = H/rho > 0; got h={h!r}")


@validate.declare("NaN and inf pass through (a law's value at a critical angle)",
                  x=validate.Reals(finite=False))
def as_output(x: np.ndarray) -> ArrayLike:
    """Return a Python float for 0-d results (and for a number), the float64 array otherwise."""
    return _as_output(x)


def _as_output(x: np.ndarray) -> ArrayLike:
    """:func:`as_output` on a law's computed array (no check)."""
    return float(x) if np.ndim(x) == 0 else x


# --------------------------------------------------------------------------------------------
# Pointwise laws (nondimensional)
# --------------------------------------------------------------------------------------------
@validate.declare(theta=THETA, j=J, delta=DELTA, h=H)
def Phi(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """Φ(θ) = j + h cos θ + δ sin θ of (1.3) — the effective inertia in (1.2).

    Args:
        theta: body angle θ (rad), any shape.
        j, delta, h: nondimensional parameters of (1.1).

    Returns:
        Φ(θ), dimensionless, shaped like ``theta``.
    """
    check_jdh(j, delta, h)
    th = np.asarray(theta, dtype=float)
    return _as_output(j + h * np.cos(th) + delta * np.sin(th))


@validate.declare(theta=THETA, j=J, delta=DELTA, h=H)
def dPhi(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """dΦ/dθ = −h sin θ + δ cos θ (from (1.3)); shaped like ``theta``."""
    check_jdh(j, delta, h)
    th = np.asarray(theta, dtype=float)
    return _as_output(-h * np.sin(th) + delta * np.cos(th))


@validate.declare(theta=THETA, j=J, delta=DELTA, h=H)
def d2Phi(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """d²Φ/dθ² = −h cos θ − δ sin θ = j − Φ(θ) (from (1.3)); shaped like ``theta``."""
    check_jdh(j, delta, h)
    th = np.asarray(theta, dtype=float)
    return _as_output(-h * np.cos(th) - delta * np.sin(th))


def _theta_ddot_raw(th: np.ndarray, om: np.ndarray, j: float, delta: float, h: float) -> np.ndarray:
    """θ'' of (1.2) without validation (:func:`theta_ddot`, :meth:`SupportLaw.acceleration`)."""
    s, c = np.sin(th), np.cos(th)
    phi = j + h * c + delta * s
    dphi = -h * s + delta * c
    with np.errstate(divide="ignore", invalid="ignore"):
        return (j * (delta + s) - dphi * om**2) / phi


@validate.declare("a critical angle (Phi = 0) gives +-inf or NaN (0/0), as the module says",
                  validate.Broadcast("theta", "omega"), theta=THETA,
                  omega=OMEGA, j=J, delta=DELTA, h=H)
def theta_ddot(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """θ'' = [j(δ + sin θ) − Φ'(θ) θ'²]/Φ(θ), the equation of motion (1.2) solved for θ''.

    Args:
        theta: θ (rad); omega: θ' (rad per unit τ); broadcastable arrays.
        j, delta, h: nondimensional parameters of (1.1).

    Returns:
        θ'' (rad per unit τ²), broadcast shape; ±inf where Φ(θ) = 0 (a critical angle (2.1)).
    """
    check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    return _as_output(_theta_ddot_raw(th, om, j, delta, h))


@validate.declare(theta=THETA, j=J, delta=DELTA, h=H)
def F_potential(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """F(θ) = 2j ∫₀^θ Φ(u)(δ + sin u) du of (1.4), in closed form.

    The paper prints the prefactor as 2/j; differentiating (Φθ')² along (1.2) gives
    d(Φθ')²/dθ = 2jΦ(δ + sin θ), so the prefactor is 2j (docs/errata.md). Closed form:
    F = 2j[jδθ + (j + δ²)(1 − cos θ) + hδ sin θ + (h/2) sin²θ + δ(θ/2 − sin 2θ/4)].

    Returns:
        F(θ), dimensionless (units of θ'²), shaped like ``theta``; F(0) = 0.
    """
    check_jdh(j, delta, h)
    th = np.asarray(theta, dtype=float)
    s, c = np.sin(th), np.cos(th)
    integral = (j * delta * th + (j + delta**2) * (1.0 - c) + h * delta * s + 0.5 * h * s**2
                + delta * (0.5 * th - 0.25 * np.sin(2.0 * th)))
    return _as_output(2.0 * j * integral)


@validate.declare("a critical angle (Phi = 0) gives +-inf or NaN (0/0), as the module says",
                  validate.Broadcast("theta", "omega"), theta=THETA,
                  omega=OMEGA, j=J, delta=DELTA, h=H)
def first_integral(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """The constant c = (Φ(θ) θ')² − F(θ) of the first integral (1.4); conserved along (1.2)."""
    check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    s, c = np.sin(th), np.cos(th)
    phi = j + h * c + delta * s
    return _as_output((phi * om) ** 2 - np.asarray(F_potential(th, j, delta, h)))


@validate.declare("a critical angle (Phi = 0) gives +-inf or NaN (0/0), as the module says",
                  validate.Broadcast("theta", "omega"), theta=THETA,
                  omega=OMEGA, j=J, delta=DELTA, h=H)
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
    check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    return _as_output(_theta_ddot_raw(th, om, j, delta, h) - np.sin(th))


@validate.declare("a critical angle (Phi = 0) gives +-inf or NaN (0/0), as the module says",
                  validate.Broadcast("theta", "omega"), theta=THETA,
                  omega=OMEGA, j=J, delta=DELTA, h=H)
def vertical_reaction(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float
                      ) -> ArrayLike:
    """Vertical ground reaction R_z at S (units of Mg), (1.6) with θ'' eliminated by (1.2):

        R_z = [j(j − 1) + j cos θ (h + cos θ) − θ'²(h + j cos θ)] / (jΦ).

    The printed (1.8) has +θ'²(h + j cos θ); the sign is − (it must agree with (1.6) and (3.1);
    docs/errata.md). R_z = 1 at the stationary points (2.2).

    Returns:
        R_z, broadcast shape; ±inf at a critical angle Φ = 0.
    """
    check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    c = np.cos(th)
    phi = j + h * c + delta * np.sin(th)
    with np.errstate(divide="ignore", invalid="ignore"):
        r_z = (j * (j - 1.0) + j * c * (h + c) - om**2 * (h + j * c)) / (j * phi)
    return _as_output(r_z)


@validate.declare("a critical angle (Phi = 0) gives +-inf or NaN (0/0), as the module says",
                  validate.Broadcast("theta", "omega"), theta=THETA,
                  omega=OMEGA, j=J, delta=DELTA, h=H)
def horizontal_reaction(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float
                        ) -> ArrayLike:
    """Horizontal ground reaction R_y at S along +Y (units of Mg); not printed in the paper.

    From R_S = M(a_C − g): R_y = (sin θ θ'² − cos θ θ'')/j, and with θ'' from (1.2)

        R_y = [θ'²(δ + j sin θ) − j cos θ (δ + sin θ)] / (jΦ).

    The friction the foot needs is |R_y|/R_z.

    Returns:
        R_y, broadcast shape; ±inf at a critical angle Φ = 0.
    """
    check_jdh(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    s, c = np.sin(th), np.cos(th)
    phi = j + h * c + delta * s
    with np.errstate(divide="ignore", invalid="ignore"):
        r_y = (om**2 * (delta + j * s) - j * c * (delta + s)) / (j * phi)
    return _as_output(r_y)


@validate.params(j=J, delta=DELTA, h=H)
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
        check_jdh(self.j, self.delta, self.h)
        for name in ("j", "delta", "h"):  # float64 Python floats (the loop's arithmetic)
            validate.store(self, name, float(getattr(self, name)))

    def _phi(self, theta: float) -> tuple[float, float, float]:
        s, c = math.sin(theta), math.cos(theta)
        phi = self.j + self.h * c + self.delta * s
        if phi == 0.0:
            raise InvalidParameterError(f"the servo constraint needs Phi(theta) != 0 (2.1); theta={theta!r}")
        return s, c, phi

    @validate.declare(self=validate.Unchecked("the law"), theta=validate.Real(unit="rad"),
                      omega=validate.Real(unit="rad per unit time"))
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

    @validate.internal("an ODE right-hand side: its integrators check the start, the law its parameters")
    def acceleration(self, theta: ArrayLike, omega: ArrayLike) -> np.ndarray:
        """θ'' of (1.2) (rad per unit τ²) at θ (rad), θ' (rad per unit τ), float arrays (0-d ones
        for an ODE's right-hand side): the arithmetic of :func:`theta_ddot`, unchecked, ±inf or NaN
        at a critical angle (the integrators stop there on an event)."""
        return _theta_ddot_raw(theta, omega, self.j, self.delta, self.h)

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
@validate.params(M=validate.Real(10.0), rho=validate.Real(0.125), J_C=validate.Real(0.15625),
                 d=validate.Real(0.03125), H=validate.Real(0.1875), g=validate.Real(9.81),
                 leg_mass=validate.Optional(validate.Real(0.01)), mu=validate.Real(10.0))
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
        mu: Coulomb friction coefficient of the foot in the MuJoCo model (dimensionless), > 0.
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
            validate.store(self, f.name, validate.real(  # finite real, SI magnitude, kept as float64
                f"BipedParams.{f.name}", value, physical=True, divisor=f.name in ("M", "rho", "H", "g")))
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

    @validate.self_checked
    def replace(self, **changes: float) -> BipedParams:
        """A copy with some fields changed (validated again)."""
        return validate.replaced(self, changes)


@validate.record
@dataclass(frozen=True)
class SIValues:
    """Quantities in SI: time t (s), angular rate ω = dθ/dt (rad/s), hip torque Q (N·m), ground
    force R_S (N). Fields are None where not requested."""

    t: ArrayLike | None = None
    omega: ArrayLike | None = None
    Q: ArrayLike | None = None
    R_S: ArrayLike | None = None


@validate.record
@dataclass(frozen=True)
class NondimValues:
    """Quantities in the units (1.1): τ, θ' = dθ/dτ, q = Q/(Mgρ), R = R_S/(Mg); None where not
    requested."""

    tau: ArrayLike | None = None
    omega: ArrayLike | None = None
    q: ArrayLike | None = None
    R: ArrayLike | None = None


def _example_biped() -> BipedParams:
    return BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875, mu=10.0)


BIPED = validate.Instance(BipedParams, _example_biped)
_ANY = validate.Optional(validate.Reals(finite=False), 1.0)  # a trajectory's NaN entries convert to NaN
_SEPARATE = "each quantity is scaled on its own (a trajectory's times, rates, torques, reactions)"


def _scaled(x: ArrayLike | None, factor: float) -> ArrayLike | None:
    return None if x is None else _as_output(np.asarray(x, dtype=float) * factor)


@validate.declare("NaN entries convert to NaN", validate.Separate("tau", "omega", "q", "R", why=_SEPARATE),
                  params=BIPED, tau=_ANY, omega=_ANY, q=_ANY, R=_ANY)
def to_si(params: BipedParams, tau: ArrayLike | None = None, omega: ArrayLike | None = None,
          q: ArrayLike | None = None, R: ArrayLike | None = None) -> SIValues:
    """Convert nondimensional τ, θ', q, R of (1.1) to SI t (s), dθ/dt (rad/s), Q (N·m), R_S (N).

    The one place for these conversions: t = τ·T with T = √(J/(Mρg)), dθ/dt = θ'/T,
    Q = q·Mgρ, R_S = R·Mg.
    """
    T = params.time_scale
    return SIValues(t=_scaled(tau, T), omega=_scaled(omega, 1.0 / T),
                    Q=_scaled(q, params.M * params.g * params.rho), R_S=_scaled(R, params.M * params.g))


@validate.declare("NaN entries convert to NaN", validate.Separate("t", "omega", "Q", "R_S", why=_SEPARATE),
                  params=BIPED, t=_ANY, omega=_ANY, Q=_ANY, R_S=_ANY)
def to_nondimensional(params: BipedParams, t: ArrayLike | None = None, omega: ArrayLike | None = None,
                      Q: ArrayLike | None = None, R_S: ArrayLike | None = None) -> NondimValues:
    """Inverse of :func:`to_si`: τ = t/T, θ' = T·dθ/dt, q = Q/(Mgρ), R = R_S/(Mg)."""
    T = params.time_scale
    return NondimValues(tau=_scaled(t, 1.0 / T), omega=_scaled(omega, T),
                        q=_scaled(Q, 1.0 / (params.M * params.g * params.rho)),
                        R=_scaled(R_S, 1.0 / (params.M * params.g)))

