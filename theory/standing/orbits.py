"""Lift-off and periods of standing on one unfixed leg (Beletsky & Golubitskaya, §3-§4).

liftoff (LiftoffResult), liftoff_many (LiftoffBatch): integrate (1.2) until R_z = 0 (1.8),
Phi = 0 (2.1) or a bounded orbit; period_lower, period_lower_linear: periods of oscillation
about the lower equilibrium.
"""


from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from legval.theory import validate
from legval.theory.errors import InvalidParameterError, LiftOffAtStartError, SimulationDivergedError
from legval.theory.standing.law import (
    DELTA,
    ArrayLike,
    BipedParams,
    H,
    J,
    Phi,
    check_jdh,
    to_si,
    vertical_reaction,
)
from legval.theory.standing.portraits import (
    critical_points,
    lower_equilibrium_stable,
    stability_bound_h,
    stationary_points,
)

#: Gauss–Legendre nodes of the period quadrature (period_lower)
PERIOD_NODES = 128
#: below this amplitude (rad) period_lower uses the Taylor series of F about θ°₁
_SERIES_MAX_AMPLITUDE = 0.1
#: |δ + sin θ0| below which a state with θ'0 = 0 is at rest at a stationary point (2.2)
_REST_TOL = 1e-12


# --------------------------------------------------------------------------------------------
class LiftoffReason(enum.Enum):
    """Why :func:`liftoff` stopped."""

    RZ_ZERO = "R_z = 0"              #: the vertical reaction vanished: the foot lifts off
    PHI_ZERO = "Phi = 0"             #: a critical angle (2.1): the servo torque is unbounded
    BOUNDED = "bounded"              #: a closed orbit with R_z > 0 on all of it: never lifts off
    TAU_MAX = "tau_max"              #: neither before tau_max


@validate.record
@dataclass(frozen=True)
class LiftoffResultSI:
    """:class:`LiftoffResult` in SI: t (s), theta (rad), omega = dθ/dt (rad/s)."""

    t: float | None
    theta: float | None
    omega: float | None
    reason: LiftoffReason


@validate.record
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


#: the longest horizon (τ units) of a lift-off integration (validate.MAX_HORIZON): 100 times the
#: default; a longer one (an orbit that neither closes nor lifts off) would not end in reasonable time
TAU_MAX_LIMIT = validate.MAX_HORIZON
#: the declared horizon of an integration, and its bound with the step (horizon/step ≤ 1e6 steps)
TAU_MAX = validate.Horizon(5.0)


@validate.declare(theta0=validate.Checked(-2.8), omega0=validate.Checked(0.0), j=validate.Checked(1.5),
                  delta=validate.Checked(0.3), h=validate.Checked(0.8))
def check_start(theta0: float, omega0: float, j: float, delta: float, h: float) -> float:
    """Validate the initial state (§4); return Φ(θ0)."""
    for name, v in (("theta0", theta0), ("omega0", omega0)):
        validate.real(name, v)  # a finite real scalar: no bool, string or array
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


@validate.declare(validate.StepBound("tau_max", "max_step"), j=J, delta=DELTA, h=H,
                  theta0=validate.Real(-2.8), omega0=validate.Real(0.0), tau_max=TAU_MAX,
                  rtol=validate.Tolerance(1e-10), max_step=validate.StepSize(0.05))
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
        tau_max: horizon (τ units), in (0, 1e4].
        rtol: relative tolerance of the integrator (atol = rtol·1e-2).
        max_step: largest step in σ (σ ≈ τ/Φ; Φ ≤ j + r), > 0 and ≥ tau_max/1e6
            (:data:`~legval.theory.validate.MAX_INTEGRATION_STEPS`).

    Returns:
        :class:`LiftoffResult`.

    Raises:
        InvalidParameterError: bad j, δ, h, tau_max or state.
        LiftOffAtStartError: R_z(θ0, θ'0) ≤ 0 or Φ(θ0) = 0 — the constraint does not hold at τ = 0.
    """
    check_jdh(j, delta, h)
    phi0 = check_start(theta0, omega0, j, delta, h)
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


@validate.declare(j=J, delta=DELTA, h=H)
def period_lower_linear(j: float, delta: float, h: float) -> float:
    """Small-oscillation period about θ°₁ from (2.3): T = 2π√(Φ(θ°₁)/(j√(1 − δ²))) (τ units).

    In seconds: ``to_si(params, tau=T).t``.

    Raises:
        InvalidParameterError: δ ≥ 1 or the lower equilibrium is unstable ((2.6) fails).
    """
    check_jdh(j, delta, h)
    th1 = _require_stable_lower(j, delta, h)
    return 2 * math.pi * math.sqrt(float(Phi(th1, j, delta, h)) / (j * math.sqrt(1 - delta**2)))


@validate.declare(j=J, delta=DELTA, h=H, amplitude=validate.Real(0.3))
def period_lower(j: float, delta: float, h: float, amplitude: float) -> float:
    """Exact period (τ units) of the oscillation about the stable lower equilibrium θ°₁ whose
    turning point on the smaller-θ side is θa = θ°₁ − amplitude.

    From (1.4), c = −F(θa) (θ' = 0 there); the other turning point θb > θ°₁ is the next root of F(θ) + c, and
    T = 2∫_{θa}^{θb} Φ dθ/√(F(θ) + c). The substitution θ = θa + (θb − θa)(1 − cos u)/2 removes
    the inverse-square-root end singularities (the turning points are simple roots), leaving a
    smooth integrand on [0, π] (F + c is evaluated as a difference from the nearer turning point,
    so it keeps its relative accuracy at both ends), integrated by Gauss–Legendre with ``PERIOD_NODES`` nodes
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
    check_jdh(j, delta, h)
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

    u, w = np.polynomial.legendre.leggauss(PERIOD_NODES)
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


@validate.record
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


@validate.declare("NaN where the scalar liftoff has None (no event, a bounded orbit)",
                  validate.Broadcast("theta0", "omega0"), validate.StepBound("tau_max", "step"),
                  j=J, delta=DELTA, h=H, theta0=validate.Reals(np.array([-2.8, -2.9])),
                  omega0=validate.Reals(0.0), tau_max=TAU_MAX, step=validate.StepSize(0.01, hi=0.1))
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
        tau_max: horizon (τ units), in (0, 1e4].
        step: RK4 step in σ, 0 < step ≤ 0.1 and step ≥ tau_max/1e6.

    Raises:
        InvalidParameterError: bad parameters, non-finite states, or a bad step/tau_max.
        LiftOffAtStartError: some state has R_z ≤ 0 or Φ = 0 at τ = 0 (the first one is named).
    """
    check_jdh(j, delta, h)
    # finite, broadcast together to at most MAX_POINTS states, the step bounded with tau_max (declared)
    th0, om0 = (np.ravel(a).astype(float) for a in np.broadcast_arrays(theta0, omega0))
    phi0 = np.asarray(Phi(th0, j, delta, h))
    rz0 = np.asarray(vertical_reaction(th0, om0, j, delta, h))
    bad = np.nonzero((np.abs(phi0) < 1e-12) | ~(rz0 > 0))[0]
    if bad.size:
        k = int(bad[0])
        check_start(float(th0[k]), float(om0[k]), j, delta, h)   # raises with the message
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
