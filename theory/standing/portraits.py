"""Stationary and critical points, stability, portraits and R_z regions (Beletsky & Golubitskaya, §2-§4).

stationary_points (2.2), critical_points (2.1), stability_bound_h, lower_equilibrium_stable,
linear_coefficient, continuous_passage (2.8), omega_at_critical (2.9), c_star,
theta_ddot_at_critical, classify (Portrait); kappa_f, kappa, kappa_poles, kappa_roots,
kappa_type (KappaType), rz_positive, stability_deltas, fig5_region (Fig5Region);
single_connected(_si).
"""


from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from legval.theory import validate
from legval.theory.standing.law import (
    BIPED,
    DELTA,
    OMEGA,
    THETA,
    ArrayLike,
    BipedParams,
    F_potential,
    H,
    J,
    as_output,
    check_jdh,
    vertical_reaction,
)


# --------------------------------------------------------------------------------------------
# Stationary and critical points, stability (§2)
# --------------------------------------------------------------------------------------------
@validate.declare(j=J, delta=DELTA)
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
    check_jdh(j, delta, 1.0)
    if delta > 1:
        return np.empty(0)
    if delta == 1:
        return np.array([-math.pi / 2])
    a = math.asin(delta)
    return np.array([-math.pi + a, -a])


@validate.declare(j=J, delta=DELTA, h=H)
def critical_points(j: float, delta: float, h: float) -> np.ndarray:
    """Critical angles (2.1), the roots of Φ(θ*) = 0 where the servo constraint breaks:

        sin θ*₁,₂ = (−jδ ± h√(r² − j²))/r²,  cos θ*₁,₂ = (−jh ∓ δ√(r² − j²))/r²,  r = √(δ² + h²).

    Returns:
        array([θ*₁, θ*₂]) (rad) with θ*₁ ∈ [−3π/2, −π/2] (where dΦ/dθ = −√(r² − j²) ≤ 0) and
        θ*₂ ∈ [−π, 0] (dΦ/dθ = +√(r² − j²)); one double root when r = j; empty when r < j.
    """
    check_jdh(j, delta, h)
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


@validate.declare(j=J, delta=DELTA)
def stability_bound_h(j: float, delta: float) -> float:
    """h(δ) = (j − δ²)/√(1 − δ²) of (2.6)/(3.7): the lower equilibrium is stable iff h < h(δ).

    Returns +inf for δ ≥ 1 (no lower equilibrium to destabilise). For j < 2 the curve has its
    minimum h_min = 2√(j − 1) at δ = √(2 − j) (the printed "2√(1 − j)" is a slip; errata).
    """
    check_jdh(j, delta, 1.0)
    if delta >= 1:
        return math.inf
    return (j - delta**2) / math.sqrt(1 - delta**2)


@validate.declare(j=J, delta=DELTA, h=H)
def lower_equilibrium_stable(j: float, delta: float, h: float) -> bool:
    """Stability (2.4) ⇔ (2.6) of the lower equilibrium θ°₁: Φ(θ°₁) > 0 ⇔ h < (j − δ²)/√(1 − δ²).

    The linearization (2.3) φ'' = [j cos θ°/Φ(θ°)] φ has cos θ°₁ < 0, so it is a centre iff
    Φ(θ°₁) > 0. False when there is no lower equilibrium (δ ≥ 1).
    """
    check_jdh(j, delta, h)
    return delta < 1 and h < stability_bound_h(j, delta)


@validate.declare(j=J, delta=DELTA, h=H)
def linear_coefficient(j: float, delta: float, h: float) -> np.ndarray:
    """λ² = j cos θ°/Φ(θ°) of the linearization (2.3) at each stationary point (order of
    :func:`stationary_points`): λ² < 0 is a centre (stable), λ² > 0 a saddle; ±inf if Φ(θ°) = 0."""
    th = stationary_points(j, delta)
    phi = j + h * np.cos(th) + delta * np.sin(th)
    with np.errstate(divide="ignore"):
        return j * np.cos(th) / phi


@validate.declare(j=J, h=H)
def stability_deltas(j: float, h: float) -> np.ndarray:
    """The roots δ₁ < δ₂ in [0, 1) of h = (j − δ²)/√(1 − δ²) (3.7) for a fixed h (Fig. 5).

    Squaring gives u² + (h² − 2j)u + j² − h² = 0 for u = δ², so
    u = [2j − h² ∓ h√(h² − 4(j − 1))]/2: real iff h ≥ 2√(j − 1).

    Returns:
        the roots in [0, 1), ascending (0, 1 or 2 of them).
    """
    check_jdh(j, 0.0, h)
    disc = h**2 - 4 * (j - 1)
    if disc < 0:
        return np.empty(0)
    u = np.array([(2 * j - h**2 - h * math.sqrt(disc)) / 2, (2 * j - h**2 + h * math.sqrt(disc)) / 2])
    u = u[(u >= 0) & (u < 1)]
    return np.unique(np.sqrt(u))


@validate.declare(j=J, delta=DELTA, h=H)
def continuous_passage(j: float, delta: float, h: float) -> bool:
    """Condition (2.8): δ + sin θ*₂ > 0, i.e. a phase curve θ'(c*₂, θ) crosses θ*₂ with finite speed.

    From (2.1), r²(δ + sin θ*₂) = δ(r² − j) − h√(r² − j²), and
    δ²(r² − j)² − h²(r² − j²) = r²[(j − δ²)² − h²(1 − δ²)], so for r > j

        δ + sin θ*₂ > 0  ⇔  h²(1 − δ²) < (j − δ²)².

    The printed (2.8) has ">" — the opposite, which would contradict the paper's own statement
    "finite speed through θ*₂ ⇔ the lower equilibrium is stable" (errata). Always true for δ > 1.
    False when there are no critical points (r ≤ j).
    """
    check_jdh(j, delta, h)
    if delta**2 + h**2 <= j**2:
        return False
    return h**2 * (1 - delta**2) < (j - delta**2) ** 2


@validate.declare(j=J, delta=DELTA, h=H)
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


@validate.declare(j=J, delta=DELTA, h=H)
def c_star(j: float, delta: float, h: float) -> float | None:
    """c*₂: the first-integral constant (1.4) of the curve through θ*₂ with finite speed.

    At Φ = 0, c = (Φθ')² − F = −F(θ*₂). None when (2.8) fails or r ≤ j.
    """
    if not continuous_passage(j, delta, h):
        return None
    return -float(F_potential(critical_points(j, delta, h)[-1], j, delta, h))


@validate.declare(j=J, delta=DELTA, h=H)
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


@validate.declare(j=J, delta=DELTA, h=H)
def classify(j: float, delta: float, h: float) -> Portrait:
    """Portrait type of (j, δ, h) by the surfaces δ = 1, h = (j − δ²)/√(1 − δ²), r = j (§2, Fig. 2).

    Boundary convention (the paper's open/closed choices, cf. θ_v in §5): δ = 1 counts with δ < 1
    (a double stationary point), r = j with r > j (a double critical point), h on the curve (2.6)
    as unstable (д).
    """
    check_jdh(j, delta, h)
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


@validate.declare(j=J, h=H)
def kappa_type(j: float, h: float) -> KappaType:
    """Strip of Fig. 5 / κ-curve variant of Fig. 4 for (j, h) (independent of δ, by (3.4))."""
    check_jdh(j, 0.0, h)
    if h >= j or j == 1:
        return KappaType.THREE
    if j >= 2 or h < 2 * math.sqrt(j - 1):     # j ≥ 2: the real roots have |cos θ| > 1
        return KappaType.ONE
    return KappaType.TWO


@validate.declare('±inf at the poles θ_h1, θ_h2', theta=THETA, j=J, delta=DELTA, h=H)
def kappa_f(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """f(θ) of (3.2) ⇔ (3.4): f = j(cos²θ + h cos θ + j − 1)/(h + j cos θ) (independent of δ).

    Along a phase curve R_z = (f − θ'²)(h + j cos θ)/(jΦ) (3.1), so R_z changes sign on
    θ'² = f(θ) and on the critical lines Φ = 0. ±inf at the poles θ_h1, θ_h2.
    """
    check_jdh(j, delta, h)
    c = np.cos(np.asarray(theta, dtype=float))
    if j == 1:                  # (c² + hc)/(h + c) = c: the pole is removable
        return as_output(c)
    with np.errstate(divide="ignore", invalid="ignore"):
        return as_output(j * (c**2 + h * c + j - 1) / (h + j * c))


@validate.declare('NaN where f(θ) < 0 (no curve), ±inf at the poles', theta=THETA, j=J, delta=DELTA, h=H)
def kappa(theta: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """The upper branch κ(θ) = +√f(θ) of (3.3) (the lower is −κ); NaN where f(θ) < 0, i.e.
    where the curve does not exist (a plotting-friendly gap). κ(0) = √j (3.5)."""
    f = np.asarray(kappa_f(theta, j, delta, h))
    with np.errstate(invalid="ignore"):
        return as_output(np.where(f >= 0, np.sqrt(np.where(f >= 0, f, 0.0)), np.nan))


@validate.declare(j=J, h=H)
def kappa_poles(j: float, h: float) -> np.ndarray:
    """Poles of f (3.4), h + j cos θ = 0: [θ_h1, θ_h2] with θ_h2 = −arccos(−h/j), θ_h1 = −2π − θ_h2;
    empty when h ≥ j, or j = 1 (where the pole cancels: f = cos θ)."""
    check_jdh(j, 0.0, h)
    if h >= j or j == 1:
        return np.empty(0)
    th2 = -math.acos(-h / j)
    return np.array([-2 * math.pi - th2, th2])


@validate.declare(j=J, h=H)
def kappa_roots(j: float, h: float) -> np.ndarray:
    """Roots of f (3.4) on [−2π, 0]: cos θ = x with x² + hx + j − 1 = 0, |x| ≤ 1.

    cos θ_3,4 = (−h ∓ √(h² − 4j + 4))/2, θ_3,4 = −arccos(·), θ_1 = −2π − θ_4, θ_2 = −2π − θ_3.
    (The printed "−arccos[½(∓h − √(h² − 4j + 4))]" is a slip; errata.)

    Returns:
        ascending [θ1, θ2, θ3, θ4] in strip 2°, [θ1, θ4] in strip 3°, empty in strip 1°.
    """
    check_jdh(j, 0.0, h)
    disc = h**2 - 4 * (j - 1)
    if disc < 0:
        return np.empty(0)
    xs = np.array([(-h - math.sqrt(disc)) / 2, (-h + math.sqrt(disc)) / 2])
    if j == 1:                  # x = −h is the cancelled pole: f = cos θ has only x = 0
        xs = np.array([0.0])
    xs = xs[(xs >= -1) & (xs <= 1)]
    right = -np.arccos(xs)          # θ3, θ4 ∈ [−π, 0]
    return np.sort(np.concatenate([-2 * math.pi - right, right]))


@validate.declare(validate.Broadcast("theta", "omega"), theta=THETA, omega=OMEGA, j=J, delta=DELTA, h=H)
def rz_positive(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> np.ndarray:
    """Mask of the region of bound motion R_z > 0 (§3) on (θ, θ') arrays (broadcast), from (1.8)
    corrected; False on the critical lines Φ = 0. Equivalent to (3.6) off the critical strip and
    its opposite inside (θ*₁, θ*₂)."""
    rz = np.asarray(vertical_reaction(theta, omega, j, delta, h))
    return np.isfinite(rz) & (rz > 0)


@validate.record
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


@validate.declare(j=J, delta=DELTA, h=H)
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


@validate.declare(j=J, delta=DELTA, h=H)
def single_connected(j: float, delta: float, h: float) -> bool:
    """Condition of §4 for a connected region R_z > 0 (long unbounded spin possible):
    r < j and, when j < 2, h < 2√(j − 1) (strip 1°, portrait а or б).

    In SI with K² = J_C/M: r < j ⇔ ρ√(d² + H²) < ρ² + K², and h < 2√(j − 1) ⇔ H < 2K. The
    printed (4.1) "d² + H² < K²" is only sufficient for the first (errata); see
    :func:`single_connected_si`.
    """
    check_jdh(j, delta, h)
    return delta**2 + h**2 < j**2 and kappa_type(j, h) is KappaType.ONE


@validate.declare(params=BIPED)
def single_connected_si(params: BipedParams) -> bool:
    """:func:`single_connected` of ``params.nondimensional()`` (the dimensional (4.1))."""
    return single_connected(*params.nondimensional())


# --------------------------------------------------------------------------------------------
# Lift-off (§3–§4)
