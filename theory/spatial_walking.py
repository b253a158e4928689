"""Spatial walk of a point-mass biped — the last paragraph of Beletsky & Golubitskaya
(§5): with j = 1 (j_C = 0, the body a point mass M at C on the massless rod
OC) walking in place is the basic regime of a walk along NX; the lateral oscillations of C do not
depend on the longitudinal motion and obey (1.2) with j = 1.

Mechanics (derived independently; ``tests/theory/test_spatial_walking.py`` checks it with sympy).
The legs and the rod are massless and the hip torques are internal, so the moment about the support
point S of everything but the point mass vanishes: the ground force R on the foot lies on the line
S → C,

    R = λ (C − S),   M C̈ = M g + R,   λ ≥ 0 a free multiplier (N/m).

With the servo constraint O = (X, 0, H) and the rod OC in the plane X = const (C = O + ρ(0, −sin θ,
cos θ)), the Y and Z components are the planar problem with λ as its multiplier: they give (1.2)
with j = 1 for θ whatever X does, and

    λ/M = g R_z / Z_C,   R_z = (h + cos θ)(cos θ − θ'²)/Φ(θ)   ((1.8) corrected, j = 1).

Along NX the body is a pendulum over the foot with that time-varying stiffness,

    Ẍ = (λ/M)(X − X_S),   i.e.  ξ'' = k(θ, θ') ξ,   k = (cos θ − θ'²)/Φ(θ),            (S1)

with ξ = (X − X_S)/ρ and ' = d/dτ (τ of (1.1), T = √(ρ/g) at j = 1). The forward motion is shaped by
the foot placement alone; it does not feed back on θ.

Foot placement. On one stance θ runs from 0 to the turning point θa and back (the glued orbit of
§5); k is even in time about mid-stance, so the stance's transfer matrix P (ξ, ξ')_exit =
P (ξ, ξ')_entry has P11 = P22, det P = 1. Entering at ξ = −α with speed ξ'_e, the stance is
symmetric (ξ = 0 at mid-stance, exit state (+α, ξ'_e)) iff

    α = r ξ'_e,   r = P12/(1 + P11) = (P22 − 1)/P21,                                      (S2)

so a gait with the foot put a = ρα ahead of the hip at every switch is periodic: exit speed =
entry speed, step length 2a per step time τ_k, mean forward speed V = 2a/(τ_k T) = 4a/T_period. r
is computed by quadrature (DOP853 on (1.2) and (S1), relative tolerance 1e-12). A foot placed at
any other α gives exit speed −P21 α + P22 ξ'_e; :func:`placement_for_speed` inverts that (one-step
speed correction by placement only).

Friction. R_XY/R_Z = (C − S)_XY/Z_C: the friction needed is purely geometric,
μ_needed = √(ξ_C² + (sin θ + δ)²)/(h + cos θ) on the foot +δ (:func:`friction_needed`).

Control types for j = 1 (theory.walking.control_type). p(cos θ) of (5.3) is 3(cos θ + h)² ≥ 0, so
type 2° (needs j > 4) is impossible and orbits never leave R_z > 0 through κ = √(cos θ) on
(θ_v, 0) except tangentially at cos θ = −h (θ_p), and δ_p(1, h) = √(1 − h²) ≤ 1: δ ≤ 1 gives
type 1°, δ > 1 type 4° (:func:`control_type`). The quadratures of legval.theory.walking are used for
h ≥ 1 or δ ≤ 1 (theory.walking.delta_p cannot bracket its root at j = 1, h < 1; :func:`stance`
refuses that corner with a typed error).

Every function takes the nondimensional δ, h of (1.1) (j = 1 is implied); θ in rad, θ' and ξ' per
unit τ, times in τ. :func:`gait` converts to SI for a :class:`theory.standing.BipedParams`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from legval.theory import standing, validate, walking
from legval.theory.errors import InvalidParameterError, UnreachableFootError
from legval.theory.standing.law import DELTA, OMEGA, THETA, H

ArrayLike = float | np.ndarray

#: relative tolerance of the stance quadrature (DOP853)
_RTOL = 1e-12
#: |j − 1| allowed by :func:`check_point_mass` (a BipedParams with J_C = 0 gives j = 1 to rounding)
J_TOLERANCE = 1e-12


def _point_mass_biped() -> standing.BipedParams:
    return standing.BipedParams(10.0, 0.1, 0.0, 0.05, 0.1)


#: a point-mass body (J_C = 0, j = 1), this module's example
POINT_MASS = validate.Instance(standing.BipedParams, _point_mass_biped)


@validate.declare(j=validate.Checked(1.0))
def check_point_mass(j: float) -> None:
    """Raise unless j = 1 (j_C = 0): the spatial model of §5's last paragraph.

    Raises:
        InvalidParameterError: j ≠ 1 (a body with its own inertia J_C > 0: its angular momentum
            J_C θ' about NX would need a moment about the line S→C that a point foot cannot give).
    """
    if isinstance(j, bool) or not np.isscalar(j) or not math.isfinite(j) or abs(j - 1.0) > J_TOLERANCE:
        raise InvalidParameterError(
            f"the spatial walk (§5, last paragraph) requires j = J/(M rho^2) = 1, i.e. J_C = 0 "
            f"(a point-mass body); got j={j!r}")


def _check(delta: float, h: float) -> None:
    control_type(delta, h)                     # validates δ > 0, h > 0, finite


@validate.declare('a critical angle (Phi = 0) gives ±inf or NaN', validate.Broadcast("theta", "omega"),
                  theta=THETA, omega=OMEGA, delta=DELTA, h=H)
def stiffness(theta: ArrayLike, omega: ArrayLike, delta: float, h: float) -> ArrayLike:
    """k = λT²/M = (cos θ − θ'²)/Φ(θ) of (S1) on the foot +δ (j = 1), = R_z/(h + cos θ).

    Args:
        theta: θ (rad); omega: θ' (per unit τ); broadcastable arrays.

    Returns:
        k (per unit τ²), broadcast shape; positive exactly where R_z > 0 (Φ > 0, h + cos θ > 0).
    """
    _check(delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    phi = 1.0 + h * np.cos(th) + delta * np.sin(th)
    with np.errstate(divide="ignore", invalid="ignore"):
        return _out((np.cos(th) - om**2) / phi)


def _stiffness_at(theta: float, omega: float, delta: float, h: float) -> float:
    """(cos θ − θ'²)/Φ(θ) on Python floats, the operations of :func:`stiffness` (±inf or nan at Φ = 0)."""
    cos, sin = float(np.cos(theta)), float(np.sin(theta))  # numpy's, as stiffness's
    phi = 1.0 + h * cos + delta * sin
    num = cos - omega * omega
    if phi == 0.0:
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(np.float64(num) / np.float64(phi))
    return num / phi


@validate.declare('a critical angle (Phi = 0) gives ±inf or NaN', theta=validate.Real(0.1),
                  omega=validate.Real(0.0), delta=DELTA, h=H)
def stiffness_at(theta: float, omega: float, delta: float, h: float) -> float:
    """:func:`stiffness` at one state (θ rad, θ' per unit τ), as a Python float. Its arguments are
    checked at each call; a per-step control loop uses :class:`StiffnessLaw` (δ and h checked once).
    Φ = 0 gives ±inf or nan, as :func:`stiffness`.

    Raises:
        InvalidParameterError: a bad θ, θ', δ or h (δ ≤ 0, h ≤ 0 or non-finite: :func:`control_type`).
    """
    _check(delta, h)
    return _stiffness_at(theta, omega, delta, h)


@validate.params(delta=DELTA, h=H)
@dataclass(frozen=True)
class StiffnessLaw:
    """k(θ, θ') of :func:`stiffness_at` for a per-step control loop: δ and h are checked once, at
    construction (:func:`control_type`), and a call on Python floats does only the arithmetic of
    :func:`stiffness` (a check per call would cost a simulated step more than the rest of it).

    Attributes:
        delta, h: nondimensional parameters of (1.1) (j = 1).
    """

    delta: float
    h: float

    def __post_init__(self) -> None:
        _check(self.delta, self.h)
        for name in ("delta", "h"):  # float64 Python floats (the loop's arithmetic)
            validate.store(self, name, float(getattr(self, name)))

    def __call__(self, theta: float, omega: float) -> float:
        """k (per unit τ²) at θ (rad), θ' (per unit τ), Python floats; ±inf or nan at Φ = 0."""
        return _stiffness_at(theta, omega, self.delta, self.h)


@validate.declare(validate.Broadcast("theta", "omega", "xi"), theta=THETA, omega=OMEGA,
                  xi=validate.Reals(0.0), delta=DELTA, h=H)
def ground_force(theta: ArrayLike, omega: ArrayLike, xi: ArrayLike, delta: float, h: float
                 ) -> tuple[ArrayLike, ArrayLike, ArrayLike]:
    """(R_X, R_Y, R_Z) on the foot +δ (units Mg): R = λ(C − S) with ξ = (X_C − X_S)/ρ.

    R_Z is (1.8) corrected with j = 1, R_Y the planar horizontal reaction (the same for any ξ),
    R_X = R_Z ξ/(h + cos θ).
    """
    _check(delta, h)
    th, om, x = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float),
                                    np.asarray(xi, float))
    k = np.asarray(stiffness(th, om, delta, h))
    return _out(k * x), _out(-k * (delta + np.sin(th))), _out(k * (h + np.cos(th)))


@validate.declare(validate.Broadcast("theta", "xi"), theta=THETA, xi=validate.Reals(0.0), delta=DELTA, h=H)
def friction_needed(theta: ArrayLike, xi: ArrayLike, delta: float, h: float) -> ArrayLike:
    """|R_XY|/R_Z = √(ξ² + (sin θ + δ)²)/(h + cos θ) on the foot +δ: the horizontal distance
    from S to C over the height of C (independent of θ')."""
    _check(delta, h)
    th, x = np.broadcast_arrays(np.asarray(theta, float), np.asarray(xi, float))
    return _out(np.hypot(x, np.sin(th) + delta) / (h + np.cos(th)))


@validate.record
@dataclass(frozen=True)
class Stance:
    """One stance of the spatial walk on the foot +δ from (θ, θ') = (0, −|ω0|) back to θ = 0.

    Attributes:
        omega0: |θ'| at the switches (per unit τ).
        step_time: τ_k (τ units), equal to theory.walking.step_time(1, δ, h, ω0).
        theta_a: the turning point θa < 0 (rad).
        transfer: P (2×2): (ξ, ξ')_exit = P (ξ, ξ')_entry for (S1).
        ratio: r = P12/(1 + P11) (τ units) of (S2): α = r ξ'_e makes the stance symmetric.
        friction_in_place: max over the stance of |R_Y|/R_Z at ξ = 0 (walking in place).
        tau, theta, omega, k: the stance sampled (τ, θ, θ', k), shape (n,).
        xi_odd, xi_odd_dot: the odd solution ξ_o of (S1) about mid-stance (ξ_o(mid) = 0,
            ξ_o'(mid) = 1) and ξ_o', shape (n,).
    """

    omega0: float
    step_time: float
    theta_a: float
    transfer: np.ndarray
    ratio: float
    friction_in_place: float
    tau: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    k: np.ndarray
    xi_odd: np.ndarray

    xi_odd_dot: np.ndarray

    def speed_profile(self, entry_speed: float) -> tuple[np.ndarray, np.ndarray]:
        """(ξ, ξ') along the symmetric stance entered at speed ``entry_speed`` (per unit τ)."""
        amp = entry_speed / float(self.xi_odd_dot[0])
        return amp * self.xi_odd, amp * self.xi_odd_dot


@validate.declare(delta=DELTA, h=H, omega0=validate.Real(0.1), n=validate.Count(801, lo=3, hi=10**6))
def stance(delta: float, h: float, omega0: float, n: int = 801) -> Stance:
    """Integrate one stance: (1.2) with j = 1 and (S1) with its two fundamental solutions.

    Args:
        delta, h: nondimensional (1.1), δ > 0, h > 0.
        omega0: θ'(0) at the switch (per unit τ), nonzero; must lie in the region of
            controllability of §5 for j = 1.
        n: samples of the returned stance (≥ 3).

    Raises:
        InvalidParameterError: bad δ, h, ω0 or an orbit outside the oscillation region.
        LiftOffAtStartError: the orbit leaves the region of controllability (R_z ≤ 0 somewhere).
    """
    if control_type(delta, h) is walking.ControlType.FOUR and h < 1:
        raise InvalidParameterError(
            f"stance: type 4 with h < 1 (delta={delta!r} > 1, h={h!r}) is outside what theory.walking's "
            "boundary can evaluate at j = 1 (its delta_p bracket degenerates); use h >= 1 or delta <= 1")
    tk = walking.step_time(1.0, delta, h, omega0)              # validates everything
    w = abs(float(omega0))

    def rhs(_t, y):
        th, om, x1, v1, x2, v2 = y
        s, c = math.sin(th), math.cos(th)
        phi = 1.0 + h * c + delta * s
        acc = ((delta + s) - (delta * c - h * s) * om * om) / phi
        k = (c - om * om) / phi
        return [om, acc, v1, k * x1, v2, k * x2]

    t_eval = np.linspace(0.0, tk, n)
    sol = solve_ivp(rhs, (0.0, tk), [0.0, -w, 1.0, 0.0, 0.0, 1.0], method="DOP853", rtol=_RTOL,
                    atol=1e-14, t_eval=t_eval, dense_output=True)
    th, om = sol.y[0], sol.y[1]
    P = np.array([[sol.y[2, -1], sol.y[4, -1]], [sol.y[3, -1], sol.y[5, -1]]])
    ratio = float(P[0, 1] / (1.0 + P[0, 0]))
    # odd solution about mid-stance: the combination with ξ(entry) = −r, ξ'(entry) = 1 passes ξ = 0 at
    # mid-stance; normalise to ξ'(mid) = 1
    xi = -ratio * sol.y[2] + sol.y[4]
    xi_dot = -ratio * sol.y[3] + sol.y[5]
    mid = sol.sol(0.5 * tk)
    vmid = float(-ratio * mid[3] + mid[5])
    k = np.asarray(stiffness(th, om, delta, h))
    fr = float(np.max(np.asarray(friction_needed(th, 0.0, delta, h))))
    return Stance(omega0=w, step_time=float(tk), theta_a=float(np.min(th)), transfer=P, ratio=ratio,
                  friction_in_place=fr, tau=t_eval, theta=th, omega=om, k=k, xi_odd=xi / vmid,
                  xi_odd_dot=xi_dot / vmid)


@validate.declare(transfer=validate.Reals(np.array([[1.0, 0.0], [-0.5, 1.0]]), shape=(2, 2)),
                  entry_speed=validate.Real(0.1), exit_speed=validate.Real(0.1))
def placement_for_speed(transfer: np.ndarray, entry_speed: float, exit_speed: float) -> float:
    """α (units ρ) ahead of the hip that turns entry speed ξ'_e into exit speed ξ'_x over a stance
    with transfer matrix P: ξ'_x = −P21 α + P22 ξ'_e ⇒ α = (P22 ξ'_e − ξ'_x)/P21; for ξ'_x = ξ'_e
    this is the symmetric placement (S2)."""
    if transfer[1, 0] == 0:
        raise InvalidParameterError(f"placement_for_speed needs a transfer matrix with P21 != 0 (the "
                                    f"placement moves the exit speed); got P = {transfer.tolist()}")
    return float((transfer[1, 1] * entry_speed - exit_speed) / transfer[1, 0])


@validate.declare(delta=DELTA, h=H)
def control_type(delta: float, h: float) -> walking.ControlType:
    """Type of the region of controllability (§5, Fig. 9) at j = 1: 1° for δ ≤ 1, 4° for δ > 1.

    At j = 1, p(cos θ) = 3(cos θ + h)² ≥ 0 (5.3), so type 2° (j > 4, p < 0) cannot occur, and (5.4)
    gives cos θ_p = −h. The critical angles (2.1) exist for r = √(δ² + h²) > 1 and, at r = 1,
    coincide at cos θ* = −h = cos θ_p: δ_p(1, h) = √(1 − h²) ≤ 1 for h < 1 (and 0 for h ≥ 1, as
    theory.walking.delta_p returns). Hence δ > 1 ≥ δ_p is always type 4°: for j = 1 only types 1°
    and 4° exist. (theory.walking.delta_p cannot bracket this root for j = 1, h < 1: its lower end
    is the root itself; this function gives the type in closed form.)

    Raises:
        InvalidParameterError: δ ≤ 0, h ≤ 0 or non-finite.
    """
    standing.Phi(0.0, 1.0, delta, h)
    if not delta > 0:
        raise InvalidParameterError(f"the walk (§5) requires delta > 0; got delta={delta!r}")
    return walking.ControlType.ONE if delta <= 1 else walking.ControlType.FOUR


@validate.record
@dataclass(frozen=True)
class Gait:
    """The periodic spatial gait in SI for a BipedParams with j = 1.

    Attributes:
        period: T = 2τ_k·T_s, theory.walking.period (s).
        step_time: τ_k·T_s (s).
        speed: mean forward speed of the hip 4a/T (m/s).
        foot_offset: a, the new foot's distance ahead of the hip at a switch (m).
        step_length: 2a (m).
        entry_speed: dX/dt of the hip at the switches (m/s) (the stance's fastest instants).
        mid_speed: dX/dt of the hip at mid-stance (m/s) (its slowest).
        leg_length_max: the support leg's largest length |S − O| = √(a² + d² + H²) (m), at the switches.
        friction_at_speed: max |R_XY|/R_Z over the stance.
        friction_in_place: the same at speed 0.
        stance: the nondimensional :class:`Stance`.
    """

    period: float
    step_time: float
    speed: float
    foot_offset: float
    step_length: float
    entry_speed: float
    mid_speed: float
    leg_length_max: float
    friction_at_speed: float
    friction_in_place: float
    stance: Stance


@validate.declare(params=POINT_MASS, omega0=validate.Real(2.0), speed=validate.Real(0.05),
                  leg_length_max=validate.Limit())
def gait(params: standing.BipedParams, omega0: float, speed: float, leg_length_max: float = math.inf
         ) -> Gait:
    """The periodic gait of mean forward speed ``speed`` (m/s) with θ'(0) = ``omega0`` (rad/s).

    a = speed·T/4 (T the glued period of theory.walking.period), entry speed a/(r T_s) by (S2).

    Raises:
        InvalidParameterError: j ≠ 1, bad ω0 or speed (non-finite, bool, negative).
        LiftOffAtStartError: ω0 outside the region of controllability (j = 1).
        UnreachableFootError: √(a² + d² + H²) > ``leg_length_max`` (the leg cannot reach the foot
            placement at this speed).
    """
    j, delta, h = params.nondimensional()
    check_point_mass(j)
    for name, value in (("omega0", omega0), ("speed", speed)):
        if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer) \
                or not math.isfinite(value):
            raise InvalidParameterError(f"{name} must be a finite real number; got {value!r}")
    if speed < 0:
        raise InvalidParameterError(f"speed (m/s, along +NX) must be >= 0; got speed={speed!r}")
    T_s = params.time_scale
    st = stance(delta, h, float(omega0) * T_s)
    period = 2.0 * st.step_time * T_s
    a = speed * period / 4.0
    reach = math.sqrt(a * a + params.d**2 + params.H**2)
    if reach > leg_length_max:
        a_max = math.sqrt(max(leg_length_max**2 - params.d**2 - params.H**2, 0.0))
        raise UnreachableFootError(
            f"at speed={speed!r} m/s the foot goes a = speed*T/4 = {a:.4g} m ahead of the hip and the "
            f"support leg must reach sqrt(a^2 + d^2 + H^2) = {reach:.4g} m > its length limit "
            f"{leg_length_max:.4g} m; the largest speed is 4 a_max/T = {4 * a_max / period:.4g} m/s "
            f"(d={params.d} m, H={params.H} m, T={period:.4g} s)")
    entry = a / (st.ratio * T_s)
    xi_e = entry * T_s / params.rho                               # per unit τ
    xi, _ = st.speed_profile(xi_e)
    mid_v = xi_e / float(st.xi_odd_dot[0]) * params.rho / T_s
    fr = float(np.max(np.asarray(friction_needed(st.theta, xi, delta, h))))
    return Gait(period=period, step_time=st.step_time * T_s, speed=float(speed), foot_offset=a,
                step_length=2 * a, entry_speed=entry, mid_speed=mid_v, leg_length_max=reach,
                friction_at_speed=fr, friction_in_place=st.friction_in_place, stance=st)


def _out(x: np.ndarray) -> ArrayLike:
    return float(x) if np.ndim(x) == 0 else x
