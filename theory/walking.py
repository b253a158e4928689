"""Walking in place on two legs — §5 of Beletsky & Golubitskaya.

The body of :mod:`legval.theory.standing` stands alternately on the foot at S = (+d, 0) and on its mirror
image (−d, 0). The support is always on the side the body leans to: with C = O + ρ(−sin θ, cos θ)
the body leans to +Y when θ < 0, so

    θ < 0: foot at y_s = +δ,   θ > 0: foot at y_s = −δ,   i.e.  y_s = −δ·sign θ,

and the support changes at θ = 0 (the paper's text "при y_s = δ θ < 0, при y_s = −δ θ > 0" —
its printed law "y_s = δ sign θ" has the opposite sign; docs/errata.md). On the foot at −δ the
motion is the mirror image (θ, θ') → (−θ, −θ') of the motion on +δ, so the glued portrait is
symmetric about both axes and one quarter of an orbit — from (0, −ω0) on the foot +δ to the
turning point θa < 0 — fixes everything: the step time is τ_k = 2·(quarter time), the period of
the glued oscillation is 2τ_k.

Along the half-plane θ < 0 the first integral (1.4) (prefactor 2j, errata) gives
(Φθ')² = F(θ) + c with c = ((j + h)ω0)² at θ = 0, the turning point solves F(θa) = −c, and

    τ_quarter = ∫_{θa}^{0} Φ(θ) dθ / √(F(θ) − F(θa)).

Regions (Fig. 8). The oscillation region is bounded by the orbit through θ_v (θ_v = θ°₂ for
δ ≤ 1; −∞ for δ > 1, r < j; θ*₂ for δ > 1, r ≥ j); the region of controllability is the part of
it where the unilateral contact holds, R_z > 0, on the whole orbit. Its type 1°–4° (Fig. 9) is
fixed by δ = 1, h = (j − 4)/3 and δ = δ_p(j, h) through the sign of p(cos θ) (5.3) on (θ_v, 0).

Every function takes the nondimensional (j, δ, h) of (1.1) (validated as in
:mod:`legval.theory.standing`); θ in rad, θ' in rad per unit τ, times in units of τ.
"""

from __future__ import annotations

import enum
import functools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

from legval.theory import standing, validate
from legval.theory.errors import InvalidParameterError, LiftOffAtStartError
from legval.theory.standing.law import DELTA, OMEGA, THETA, H, J

ArrayLike = float | np.ndarray


class ControlType(enum.StrEnum):
    """Type of the region of controllability (§5, Fig. 8/9); compares equal to "1".."4".

    1: δ ≤ 1 — the region is the oscillation region (bounded by the separatrix through θ°₂).
    2: δ > 1, j > 4, h ≤ (j − 4)/3 — p < 0 on (−π, 0): bounded by the orbit through (0, ±√j).
    3: δ > 1, h > (j − 4)/3, δ < δ_p(j, h) — bounded by the orbit tangent to κ at ±θ_p.
    4: δ > 1, h > (j − 4)/3, δ ≥ δ_p(j, h) — the region is the oscillation region (bounded by
       the orbit through θ*₂ and the segments of the critical lines ±θ*₂).
    """

    ONE = "1"
    TWO = "2"
    THREE = "3"
    FOUR = "4"


def _check(j: float, delta: float, h: float) -> None:
    """Validate (j, δ, h) as (1.1) does, and δ > 0 (with δ = 0 θ = 0 is the upright equilibrium
    θ°₂ itself: no oscillation about it, §5)."""
    standing.Phi(0.0, j, delta, h)          # raises InvalidParameterError on a bad j, δ, h
    if not delta > 0:
        raise InvalidParameterError(
            f"walking in place (§5) requires the support shift delta > 0 (at delta = 0 the upright "
            f"position is the upper equilibrium (2.2) and no orbit oscillates about it); got delta={delta!r}")


# --------------------------------------------------------------------------------------------
# Curves of §5: η (5.2), p and Δ_κ (5.3), θ_p (5.4), δ_p (5.5), θ_v
# --------------------------------------------------------------------------------------------
@validate.declare("NaN where the bracket of (5.2) is negative", theta=THETA, j=J, delta=DELTA, h=H)
def eta(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """Upper branch of η(θ) = ±[j(δ + sin θ)/Φ'(θ)]^{1/2} (5.2), where θ'' = 0 by (1.2):
    the phase curves have horizontal tangents there. NaN where the bracket is negative.

    Args:
        theta: θ (rad), any shape.

    Returns:
        η(θ) ≥ 0 (rad per unit τ), shaped like ``theta``.
    """
    _check(j, delta, h)
    th = np.asarray(theta, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        val = j * (delta + np.sin(th)) / (-h * np.sin(th) + delta * np.cos(th))
        return _float(np.where(val >= 0, np.sqrt(np.where(val >= 0, val, 0.0)), np.nan))


@validate.declare(theta=THETA, j=J, h=H)
def p_cos(theta: ArrayLike, j: float, h: float) -> ArrayLike:
    """p(cos θ) = 3j cos²θ + 2h(2 + j) cos θ + 3h² − j(j − 1) of (5.3) (independent of δ)."""
    standing.Phi(0.0, j, 0.0, h)
    c = np.cos(np.asarray(theta, dtype=float))
    return _float(3 * j * c**2 + 2 * h * (2 + j) * c + 3 * h**2 - j * (j - 1))


@validate.declare("NaN where kappa does not exist", theta=THETA, j=J, delta=DELTA, h=H)
def delta_kappa(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """Δ_κ = −jθ' p(cos θ) sin θ/(h + j cos θ)² of (5.3) on the upper branch θ' = κ(θ) > 0:
    the derivative of G = f(θ) − θ'² along the field (5.1) on the curve κ (> 0: the orbit enters
    the region R_z > 0; < 0: it leaves). NaN where κ does not exist.

    The printed (5.3) has the prefactor −2j; the Lie derivative is half of that (sympy in
    tests/theory/test_walking.py; docs/errata.md). Only its sign enters §5, and that is unchanged.
    """
    _check(j, delta, h)
    th = np.asarray(theta, dtype=float)
    k = np.asarray(standing.kappa(th, j, delta, h))
    with np.errstate(divide="ignore", invalid="ignore"):
        return _float(-j * k * np.asarray(p_cos(th, j, h)) * np.sin(th) / (h + j * np.cos(th)) ** 2)


@validate.declare(j=J, h=H)
def theta_p(j: float, h: float) -> float | None:
    """θ_p of (5.4): the largest root of p(cos θ) on [−π, 0],

        cos θ_p = (−h(j + 2) + {(j − 1)[h²(j − 4) + 3j²]}^{1/2})/(3j),

    with p > 0 on (θ_p, 0]. p(1) ≥ 0 ⇔ h ≥ (j − 4)/3 and p(−1) ≤ 0 ⇔ (4 − j)/3 ≤ h ≤ j, so a root
    exists in [−π, 0] iff h ≤ j and (j ≤ 4 or h ≥ (j − 4)/3).

    Returns:
        θ_p (rad) in [−π, 0], or None when p has no root on [−π, 0] (h > j: p > 0 everywhere;
        j > 4 and h < (j − 4)/3: p < 0 everywhere).
    """
    standing.Phi(0.0, j, 0.0, h)
    disc = (j - 1) * (h**2 * (j - 4) + 3 * j**2)
    if disc < 0:
        return None
    x = (-h * (j + 2) + math.sqrt(disc)) / (3 * j)
    if not -1.0 - 1e-12 <= x <= 1.0 + 1e-12:
        return None
    return -math.acos(min(1.0, max(-1.0, x)))


@validate.declare(j=J, delta=DELTA, h=H)
def theta_v(j: float, delta: float, h: float) -> float:
    """θ_v of §5, the left end of the oscillation region on θ < 0 (foot at +δ):
    θ°₂ = −arcsin δ for δ ≤ 1; −∞ for δ > 1, r < j; θ*₂ (2.1) for δ > 1, r ≥ j (r = √(δ² + h²))."""
    _check(j, delta, h)
    if delta <= 1:
        return float(standing.stationary_points(j, delta)[-1])
    if delta**2 + h**2 < j**2:
        return -math.inf
    return float(standing.critical_points(j, delta, h)[-1])


@validate.declare(j=J, h=H)
def delta_p(j: float, h: float) -> float:
    """δ_p(j, h) of (5.5): the support shift at which θ*₂ (2.1) reaches θ_p (5.4).

    θ*₂ exists for δ ≥ √(j² − h²) and rises monotonically from θ_h2 = −arccos(−h/j) to 0 as δ
    grows; p(−h/j) = (j − 1)(h² − j²)/j < 0 puts θ_p to the right of θ_h2, so (5.5) has one root
    δ_p > √(j² − h²) for (j − 4)/3 < h < j. For 1 < δ < δ_p: θ_p ∈ (θ_v, 0) (type 3°); for
    δ ≥ max(1, δ_p): θ_p ∉ (θ_v, 0) (type 4°). The printed text calls it "δ_q" in the second
    place (a typo; docs/errata.md).

    Returns:
        δ_p (-): +inf for h ≤ (j − 4)/3 (θ_p = 0, p ≤ 0: no type 4°); for h ≥ j (θ_p = −π or no root,
        p ≥ 0 on (θ_v, 0) for every δ > 1) the lower end √(j² − h²)→0, returned as 0.0.

    Memoized per process on (float(j), float(h)) (a pure function of them): the region plots of
    ``legval walking`` ask :func:`control_type` on grids whose rows share h, and each call needs
    this root.

    Raises:
        InvalidParameterError: bad j or h.
    """
    standing.Phi(0.0, j, 0.0, h)
    return _delta_p(float(j), float(h))


@functools.lru_cache(maxsize=4096)
def _delta_p(j: float, h: float) -> float:
    """:func:`delta_p` for j, h already checked."""
    if j > 4 and h <= (j - 4) / 3:
        return math.inf
    if h >= j:
        return 0.0
    tp = theta_p(j, h)
    lo = math.sqrt(j**2 - h**2)

    def gap(d):
        return float(standing.critical_points(j, d, h)[-1]) - tp

    hi = max(2 * lo, 1.0)
    while gap(hi) < 0:
        hi *= 2
        if hi > 1e12:
            return math.inf
    lo_eval = lo * (1 + 1e-12) + 1e-300
    if gap(lo_eval) >= 0:
        # the root is the lower end itself: at j = 1, p(−h/j) = 0 puts θ_p at θ_h2, so δ_p = √(1 − h²)
        return lo
    return brentq(gap, lo_eval, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps)


@validate.declare(j=J, delta=DELTA, h=H)
def control_type(j: float, delta: float, h: float) -> ControlType:
    """Type 1°–4° of the region of controllability (§5, Fig. 9), as :class:`ControlType`
    (a str enum equal to "1".."4").

    Surfaces: δ = 1 (δ = 1 belongs to 1°, "δ ≤ 1"), h = (j − 4)/3 for j > 4 (h = (j − 4)/3 belongs
    to 2°: there p ≤ 0 with its only zero at θ = 0), δ = δ_p(j, h) (δ = δ_p belongs to 4°).

    Raises:
        InvalidParameterError: j < 1, δ ≤ 0, h ≤ 0 or non-finite.
    """
    _check(j, delta, h)
    if delta <= 1:
        return ControlType.ONE
    if j > 4 and h <= (j - 4) / 3:
        return ControlType.TWO
    if delta < delta_p(j, h):
        return ControlType.THREE
    return ControlType.FOUR


# --------------------------------------------------------------------------------------------
# Orbits of the glued portrait
# --------------------------------------------------------------------------------------------
def _c_of(j: float, h: float, omega0: float) -> float:
    """First-integral constant (1.4) of the orbit through (0, ω0): c = ((j + h)ω0)² (F(0) = 0)."""
    return ((j + h) * omega0) ** 2


def _c_oscillation(j: float, delta: float, h: float) -> float:
    """c_v = −F(θ_v): the oscillation region is c < c_v (+inf when unbounded)."""
    tv = theta_v(j, delta, h)
    return math.inf if math.isinf(tv) else -float(standing.F_potential(tv, j, delta, h))


def _turning_point(c: float, j: float, delta: float, h: float) -> float:
    """θa < 0 with F(θa) = −c on (θ_v, 0), where F increases (F' = 2jΦ(δ + sin θ) > 0)."""
    tv = theta_v(j, delta, h)
    lo = tv if math.isfinite(tv) else -1.0
    while not math.isfinite(tv) and float(standing.F_potential(lo, j, delta, h)) > -c:
        lo *= 2
    # near θ = 0, F ≈ F'(0)θ with F'(0) = 2j(j + h)δ, so θa ≈ −c/F'(0); an absolute xtol of 1e-15
    # would swallow a tiny θa (θ'(0) = 1e-8 gives θa ~ 1e-16) and return 0: keep it below θa's size
    xtol = min(1e-15, 1e-6 * c / (2 * j * (j + h) * delta))
    return brentq(lambda t: float(standing.F_potential(t, j, delta, h)) + c, lo, 0.0,
                  xtol=xtol, rtol=4 * np.finfo(float).eps)


def _quarter_time(c: float, j: float, delta: float, h: float) -> float:
    """∫_{θa}^0 Φ dθ/√(F(θ) + c): the time from the turning point θa to the switch θ = 0."""
    tha = _turning_point(c, j, delta, h)
    return _partial_from_turning(tha, 0.0, j, delta, h)


def _check_omega(omega0: float) -> float:
    validate.real("omega0", omega0, lo=-validate.MAX_MAGNITUDE, hi=validate.MAX_MAGNITUDE)
    if omega0 == 0:
        raise InvalidParameterError(
            "omega0 = theta'(0) must be nonzero: the glued orbit through (0, 0) is the switching "
            "point itself (§5), no oscillation")
    return abs(float(omega0))


#: the smallest first-integral constant c = ((j + h)θ'(0))² resolved: the turning point θa ≈ −c/F'(0)
#: and the brentq tolerance 1e-6·|θa| stay normal floating-point numbers above it
_C_MIN = 1e-280


def _orbit_c(j: float, delta: float, h: float, omega0: float, unilateral: bool) -> float:
    """c of the glued orbit through (0, ω0), after checking that it is an oscillation (and, if
    ``unilateral``, a controllable one)."""
    _check(j, delta, h)
    w = _check_omega(omega0)
    c = _c_of(j, h, w)
    if not c >= _C_MIN:
        raise InvalidParameterError(
            f"|omega0| = {w!r} is too small to resolve: the first-integral constant c = ((j+h) omega0)^2 "
            f"= {c!r} must be >= {_C_MIN:g} (floating point underflows below it); got j={j}, h={h}")
    c_v = _c_oscillation(j, delta, h)
    if not c < c_v:
        raise InvalidParameterError(
            f"the orbit through (theta, theta') = (0, {omega0!r}) is outside the oscillation region "
            f"of §5 (Fig. 8): it needs c = ((j+h) omega0)^2 < c_v = -F(theta_v) = {c_v:.9g} "
            f"(|omega0| < {math.sqrt(c_v) / (j + h):.9g}; theta_v = {theta_v(j, delta, h):.9g}); "
            f"got j={j}, delta={delta}, h={h}")
    if unilateral:
        b = boundary(j, delta, h, n=3)
        if w**2 >= j:
            raise LiftOffAtStartError(
                f"at the switch theta = 0, R_z = 1 - theta'^2/j ((1.8) corrected) must be > 0: "
                f"|omega0| < sqrt(j) = {math.sqrt(j):.9g}; got omega0={omega0!r} "
                f"(j={j}, delta={delta}, h={h})")
        if not c < b.c:
            raise LiftOffAtStartError(
                f"the orbit through (0, {omega0!r}) leaves the region R_z > 0 during the step: it is "
                f"outside the region of controllability of type {b.control_type.value} (§5, Fig. 8), "
                f"|omega0| < {b.omega_switch:.9g}; got j={j}, delta={delta}, h={h} "
                "(pass unilateral=False for the two-sided constraint)")
    return c


@validate.declare(j=J, delta=DELTA, h=H, omega0=validate.Real(0.1), unilateral=validate.Flag())
def amplitude(j: float, delta: float, h: float, omega0: float, *, unilateral: bool = True) -> float:
    """Amplitude |θa| (rad) of the glued oscillation through (0, ω0): F(θa) = −((j + h)ω0)² (1.4).

    Raises: as :func:`period`.
    """
    return -_turning_point(_orbit_c(j, delta, h, omega0, unilateral), j, delta, h)


@validate.declare(j=J, delta=DELTA, h=H, amp=validate.Real(0.2))
def omega0_of_amplitude(j: float, delta: float, h: float, amp: float) -> float:
    """θ'(0) > 0 of the glued orbit with amplitude ``amp`` = |θa| (rad): (j + h)ω0 = √(−F(−amp)).

    Raises:
        InvalidParameterError: amp ≤ 0 or −amp outside (θ_v, 0) (not in the oscillation region).
    """
    _check(j, delta, h)
    tv = theta_v(j, delta, h)
    if not (isinstance(amp, int | float) and math.isfinite(amp) and 0 < amp < -tv):
        raise InvalidParameterError(
            f"the amplitude must satisfy 0 < amplitude < |theta_v| = {-tv:.9g} (the oscillation region, §5); "
            f"got amplitude={amp!r} for j={j}, delta={delta}, h={h}")
    return math.sqrt(-float(standing.F_potential(-amp, j, delta, h))) / (j + h)


@validate.declare(j=J, delta=DELTA, h=H, omega0=validate.Real(0.1), unilateral=validate.Flag())
def step_time(j: float, delta: float, h: float, omega0: float, *, unilateral: bool = True) -> float:
    """Step time τ_k (τ units): the time on one support between two switches, twice the time
    from θ = 0 to the turning point. Raises: as :func:`period`."""
    c = _orbit_c(j, delta, h, omega0, unilateral)
    return 2.0 * _quarter_time(c, j, delta, h)


@validate.declare(j=J, delta=DELTA, h=H, omega0=validate.Real(0.1), unilateral=validate.Flag())
def period(j: float, delta: float, h: float, omega0: float, *, unilateral: bool = True) -> float:
    """Period 2τ_k (τ units) of the glued oscillation through (θ, θ') = (0, ω0) (§5).

    By quadrature of the first integral (1.4): 4∫_{θa}^0 Φ dθ/√(F(θ) − F(θa)), the 1/√ turning-point
    singularity removed by θ = θa + |θa|(1 − cos u); adaptive Gauss–Kronrod (relative 1e-12).

    Args:
        j, delta, h: nondimensional parameters (1.1), δ > 0.
        omega0: θ'(0) (rad per unit τ), nonzero; its sign is irrelevant (the portrait is symmetric).
        unilateral: True (default): the orbit must lie in the region of controllability, i.e.
            keep R_z > 0 on the whole step; False: any orbit of the oscillation region (two-sided
            contact).

    Returns:
        the period (τ units); multiply by :attr:`BipedParams.time_scale` for seconds.

    Raises:
        InvalidParameterError: bad parameters, ω0 = 0 or non-finite, or the orbit is not in the
            oscillation region (it reaches θ_v: the upper equilibrium or a critical angle).
        LiftOffAtStartError: ``unilateral`` and R_z ≤ 0 at the switch (|ω0| ≥ √j) or somewhere
            on the step (outside the region of controllability): the foot would lift off.
    """
    return 2.0 * step_time(j, delta, h, omega0, unilateral=unilateral)


@validate.declare(j=J, delta=DELTA, h=H, amp=validate.Real(0.2), unilateral=validate.Flag())
def period_of_amplitude(j: float, delta: float, h: float, amp: float, *, unilateral: bool = True
                        ) -> float:
    """:func:`period` of the glued orbit with amplitude ``amp`` = |θa| (rad)."""
    return period(j, delta, h, omega0_of_amplitude(j, delta, h, amp), unilateral=unilateral)


@validate.declare(j=J, delta=DELTA, h=H, theta=validate.Real(-0.05), omega=validate.Real(0.1))
def time_to_switch(j: float, delta: float, h: float, theta: float, omega: float) -> float:
    """Time (τ units) from the state (θ, θ') to the next switch θ = 0 along the glued orbit.

    On θ < 0 with θ' > 0 (returning): ∫_θ^0 Φ du/√(F(u) + c); with θ' ≤ 0 the quarter to the
    turning point is added; θ > 0 is the mirror image. Inside the oscillation region only.

    Raises:
        InvalidParameterError: bad input or a state outside the oscillation region.
    """
    _check(j, delta, h)
    if not all(np.isscalar(v) and math.isfinite(v) for v in (theta, omega)):
        raise InvalidParameterError(f"theta and omega must be finite scalars; got {theta!r}, {omega!r}")
    th, om = (theta, omega) if theta <= 0 else (-theta, -omega)
    if th == 0:
        return 0.0
    if not th > theta_v(j, delta, h):
        raise InvalidParameterError(
            f"theta={theta!r} is outside the oscillation region |theta| < {-theta_v(j, delta, h)} (§5)")
    c = float(standing.first_integral(th, om, j, delta, h))
    if not 0 <= c < _c_oscillation(j, delta, h):
        raise InvalidParameterError(
            f"the state ({theta!r}, {omega!r}) is outside the oscillation region (c={c:.6g})")
    tha = _turning_point(c, j, delta, h) if c > 0 else th
    quarter = _partial_from_turning(tha, 0.0, j, delta, h)
    part = _partial_from_turning(tha, th, j, delta, h)       # turning point → θ
    return quarter - part if om > 0 else quarter + part


def _F_rise(theta_a: float, rise: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """F(θa + D) − F(θa) of (1.4) for D = ``rise`` ≥ 0, with every term carrying D, sin(D/2) or sin D
    (sum-to-product identities), so that it keeps full relative accuracy as D → 0 — a plain
    difference of F values loses ~1e-4 relative at D ~ 1e-6 and stalls the quadrature."""
    d = np.asarray(rise, dtype=float)
    s = 2 * theta_a + d                                    # θ + θa
    diff = ((j * delta + 0.5 * delta) * d
            + (j + delta**2) * 2 * np.sin(0.5 * s) * np.sin(0.5 * d)
            + h * delta * 2 * np.cos(0.5 * s) * np.sin(0.5 * d)
            + 0.5 * h * np.sin(s) * np.sin(d)
            - 0.5 * delta * np.cos(s) * np.sin(d))
    return _float(2 * j * diff)


def _partial_from_turning(tha: float, th: float, j: float, delta: float, h: float) -> float:
    """∫_{θa}^{θ} Φ du/√(F(u) − F(θa)) for θa ≤ θ ≤ 0, the time from the turning point θa < 0.

    The substitution u = θa + |θa|(1 − cos v), v ∈ [0, v_end], makes du = |θa| sin v dv cancel the
    1/√ singularity at the simple root θa (F'(θa) = 2jΦ(δ + sin θa) ≠ 0 inside the oscillation
    region); the rise u − θa = 2|θa| sin²(v/2) and F(u) − F(θa) are computed without cancellation
    (:func:`_F_rise`); adaptive Gauss–Kronrod, relative tolerance 1e-12.
    """
    if th <= tha:
        return 0.0
    amp = -tha
    v_end = math.acos(min(1.0, max(-1.0, 1.0 - (th - tha) / amp)))

    def integrand(v):
        rise = 2 * amp * math.sin(0.5 * v) ** 2
        val = float(_F_rise(tha, rise, j, delta, h))
        if val <= 0.0:      # v = 0: the limit Φ|θa| sin v/√(F'(θa)|θa|(1 − cos v))
            slope = 2 * j * float(standing.Phi(tha, j, delta, h)) * (delta + math.sin(tha))
            return float(standing.Phi(tha, j, delta, h)) * math.sqrt(2 * amp / slope) * math.cos(v / 2)
        return float(standing.Phi(tha + rise, j, delta, h)) * amp * math.sin(v) / math.sqrt(val)

    # near the separatrix of type 1° the turning point approaches the saddle θ°₂ and the integrand
    # grows a logarithmic peak at v = 0: geometric break points let the adaptive rule resolve it
    points = [v_end * 10.0**-k for k in range(1, 9)] if v_end > 0 else None
    value, _err = quad(integrand, 0.0, v_end, epsabs=0.0, epsrel=1e-12, limit=400, points=points)
    return value


@validate.declare(validate.Broadcast("theta", "omega"), theta=THETA, omega=OMEGA, j=J, delta=DELTA, h=H)
def glued_theta_ddot(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """θ'' of the glued system: (1.2) on the foot +δ for θ < 0, its mirror image
    −θ''(−θ, −θ') for θ > 0 (foot −δ); at θ = 0 the foot +δ (the value before an upward crossing)."""
    _check(j, delta, h)
    th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
    s = np.where(th > 0, -1.0, 1.0)
    return _float(s * np.asarray(standing.theta_ddot(s * th, s * om, j, delta, h)))


# --------------------------------------------------------------------------------------------
# The boundary of the region of controllability (Fig. 8)
# --------------------------------------------------------------------------------------------
@validate.record
@dataclass(frozen=True, eq=False)
class Boundary:
    """Boundary of the region of controllability in the glued (θ, θ') plane (Fig. 8, bold lines).

    The region is {|θ| < theta_max, c(θ, θ') < c} with c the first integral (1.4) of the state
    taken on the foot of its side; the boundary orbit is symmetric about both axes.

    Attributes:
        control_type: the type 1°–4°.
        c: first-integral constant of the boundary orbit (1.4).
        omega_switch: |θ'| at θ = 0 on it — the largest switching speed of a controllable walk
            (√j in type 2°, below it otherwise).
        theta_max: the largest |θ| on it (rad): |θ°₂| (1°), |θa| of the orbit (2°, 3°), |θ*₂| (4°).
        theta_touch: where the orbit touches κ (R_z = 0): 0.0 in 2° (the soft switch), −θ_p… i.e.
            θ_p < 0 in 3° (and its mirror −θ_p), None in 1° and 4°.
        omega_edge: |θ'| at θ = ±theta_max: 0 at a turning point (1°–3°), θ'(c*₂, θ*₂) of (2.9) in 4°
            (the boundary then includes the segments θ = ±θ*₂, |θ'| ≤ omega_edge).
        theta: (n,) ascending samples on [−theta_max, theta_max] (Chebyshev-spaced).
        omega: (n,) the upper branch θ'(θ) ≥ 0 on them; the lower branch is −omega.
    """

    control_type: ControlType
    c: float
    omega_switch: float
    theta_max: float
    theta_touch: float | None
    omega_edge: float
    theta: np.ndarray = field(repr=False)
    omega: np.ndarray = field(repr=False)

    def polygon(self) -> np.ndarray:
        """The closed boundary as a (2, 2n + 1) array of (θ, θ') points: the upper branch left to
        right, the lower branch right to left, back to the first point."""
        th = np.concatenate([self.theta, self.theta[::-1], self.theta[:1]])
        om = np.concatenate([self.omega, -self.omega[::-1], self.omega[:1]])
        return np.vstack([th, om])

    def contains(self, theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
        """True strictly inside the region (broadcast over θ, θ' arrays)."""
        th, om = np.broadcast_arrays(np.asarray(theta, float), np.asarray(omega, float))
        tm = -np.abs(th)
        c = np.asarray(standing.first_integral(tm, om, j, delta, h))
        inside = (np.abs(th) < self.theta_max) & (c < self.c)
        return bool(inside) if inside.ndim == 0 else inside


@validate.declare(j=J, delta=DELTA, h=H, n=validate.Count(401, lo=3, hi=validate.MAX_POINTS))
def boundary(j: float, delta: float, h: float, n: int = 401) -> Boundary:
    """The boundary of the region of controllability (§5, Fig. 8) for its type (Fig. 9):

    1° the separatrix through (±θ°₂, 0), c = −F(θ°₂);
    2° the orbit θ'(±c_j, θ) through (0, ±√j), c_j = j(j + h)²: R_z = 0 and q = 0 at θ = 0;
    3° the orbit through (θ_p, κ(θ_p)) (5.4), tangent to κ there: c = (Φκ)² − F at θ_p;
    4° the orbit θ'(c*₂, θ) through θ*₂ with finite speed (2.9), c = −F(θ*₂), closed by the
       critical segments.
    In 2° and 3° the boundary orbit is cut by the oscillation boundary c_v if that is smaller.

    Args:
        n: samples of the upper branch: 2(n // 2) + 1 points (≥ 3).

    Raises:
        InvalidParameterError: bad j, δ, h or n.
    """
    kind = control_type(j, delta, h)
    c_v = _c_oscillation(j, delta, h)
    touch = None
    if kind in (ControlType.ONE, ControlType.FOUR):
        c = c_v
    elif kind is ControlType.TWO:
        c, touch = j * (j + h) ** 2, 0.0
    else:
        tp = theta_p(j, h)
        k = float(standing.kappa(tp, j, delta, h))
        c = (float(standing.Phi(tp, j, delta, h)) * k) ** 2 - float(standing.F_potential(tp, j, delta, h))
        touch = tp
    c = min(c, c_v)
    edge = 0.0
    if c == c_v:
        th_max = -theta_v(j, delta, h)
        if kind is ControlType.FOUR:
            edge = float(standing.omega_at_critical(j, delta, h))
    else:
        th_max = -_turning_point(c, j, delta, h)
    tl = -np.cos(np.linspace(0.0, 0.5 * np.pi, n // 2 + 1)) * th_max          # −θ_max … 0
    # tl[0] = −θ_max may be a critical angle (Φ = 0, type 4°): its 0/0 or x/0 is replaced by the edge
    with np.errstate(invalid="ignore", divide="ignore"):
        rad = np.asarray(standing.F_potential(tl, j, delta, h)) + c
        om = np.sqrt(np.clip(rad, 0.0, None)) / np.asarray(standing.Phi(tl, j, delta, h))
    om[0] = edge
    theta = np.concatenate([tl, -tl[-2::-1]])
    omega = np.concatenate([om, om[-2::-1]])
    return Boundary(control_type=kind, c=float(c), omega_switch=math.sqrt(c) / (j + h),
                    theta_max=float(th_max), theta_touch=touch, omega_edge=edge,
                    theta=theta, omega=omega)


def _float(x: np.ndarray) -> ArrayLike:
    return float(x) if np.ndim(x) == 0 else x
