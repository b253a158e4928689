"""Asymptotics of the massless optimum as the leg straightens, x → ±x* — Bolotnik & Kumakshev
(1997), §3, eqs. (3.20)–(3.22), derived afresh (the printed (3.21) torques and (3.22) are
wrong; see docs/errata.md).

Write ε = x* − |x| > 0, σ = sign x, L = l2/(l1 + l2) and s = 1/√(2 l1 l2 x* ε). Since
A = √((x* − |x|)(x* + |x|)(x² + h² − (l1 − l2)²)) = 2√(2 l1 l2 x* ε)(1 + O(ε)), the exact
coefficients (3.19) expand as (3.20):

    f1 = −h/(l1 + l2)² + σγ x* L s,   f2 = −σγ x* s,
    n1 = −σ x*/(l1 + l2)² − γ h L s,  n2 = γ h s,            each + O(√ε),

so v1 = −γ L s (μh + σx*) + O(1) and v2 = γ s (μh + σx*) + O(1). Substituting into the closed
form (3.15)–(3.17):

* x → x*, or x → −x* with μh < x*: the box vertex violates (2.5), the optimum is on the friction
  line and F* = μ M1⁰ M2⁰ / ((x* ± μh) max(M1⁰ L, M2⁰)) + O(√ε) ("+" at +x*, "−" at −x*), i.e.
  min(1, κ) times the bound (3.12). The torques are σ times the printed (3.21): M1 = −σ M2⁰/L,
  M2 = −σ M2⁰ if M1⁰ L ≥ M2⁰ (M2 saturated), else M1 = −σ M1⁰, M2 = −σ L M1⁰.
* x → −x* with μh > x*: the vertex M1 = −γ M1⁰, M2 = γ M2⁰ is optimal and
  F* = √(x*/(2 l1 l2 ε)) (M1⁰ L + M2⁰) + γ M1⁰ h/(l1 + l2)² + O(√ε): F* grows like ε^(−1/2),
  not like the printed ε^(−1).
* x → −x* with μh = x* exactly (not distinguished in the paper): v2 = O(√ε), v1 → (μx* + h)/
  (l1 + l2)². For γ = −1 the vertex is still optimal (as above); for γ = +1 it is not, and
  F* = μ M2⁰ (l1 + l2)² / ((μx* + h) √(2 l1 l2 x* ε)) + O(1) with M1 → 0, M2 = M2⁰.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from legval.theory import validate
from legval.theory.static_force import (
    GAMMA,
    LEG,
    ArrayLike,
    LegParams,
    Regime,
    X,
    check_gamma,
    raise_invalid,
    require_massless,
    validate_x,
)

#: relative tolerance of the test μh = x* that selects the critical case
_CRITICAL_RTOL = 1e-12


class AsymptoticCase(enum.Enum):
    """Which leading-order law of F* applies as x → ±x* (massless leg)."""

    FORWARD = "x -> x*: finite limit (3.21)"
    BACKWARD_FINITE = "x -> -x*, mu h < x*: finite limit (3.21)"
    BACKWARD_UNBOUNDED = "x -> -x*, mu h > x*: F* ~ (x*-|x|)^(-1/2) ((3.22), corrected)"
    BACKWARD_CRITICAL = "x -> -x*, mu h = x*: F* ~ (x*-|x|)^(-1/2)"

    @property
    def finite(self) -> bool:
        """True when F* has a finite limit at the end of the reach interval."""
        return self in (AsymptoticCase.FORWARD, AsymptoticCase.BACKWARD_FINITE)

    @property
    def leading_exponent(self) -> float:
        """p of the leading term F* ∝ (x* − |x|)^p: 0 (finite) or −1/2 (unbounded)."""
        return 0.0 if self.finite else -0.5

    @property
    def remainder_exponent(self) -> float:
        """r of the error of the leading term, O((x* − |x|)^r): 1/2 (finite) or 0."""
        return 0.5 if self.finite else 0.0


@validate.record
@dataclass(frozen=True)
class AsymptoticCoefficients:
    """Leading terms (3.20) of f1, f2, n1, n2 of (1.20) near x = ±x* (1/m; arrays like x).

    Attributes:
        x: foot positions (m). gamma: knee bend. eps: x* − |x| (m).
        f1, f2, n1, n2: the regular + singular (∝ ε^(−1/2)) parts; error O(√ε).
    """

    x: np.ndarray
    gamma: int
    eps: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    n1: np.ndarray
    n2: np.ndarray


@validate.record
@dataclass(frozen=True)
class AsymptoticOptimum:
    """Leading-order solution of Problem 2.1 (massless leg) as x → ±x* (arrays like x).

    Attributes:
        x: foot positions (m). gamma: knee bend. eps: x* − |x| (m).
        case: object array of :class:`AsymptoticCase`.
        regime: object array of :class:`legval.theory.static_force.Regime` that the exact optimum has
            near the end.
        F: leading term of F* (N). M1, M2: limits of the optimal torques (N·m), error O(√ε).
    """

    x: np.ndarray
    gamma: int
    eps: np.ndarray
    case: np.ndarray
    regime: np.ndarray
    F: np.ndarray
    M1: np.ndarray
    M2: np.ndarray


def _interior(p: LegParams, x: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, ε = x* − |x|, σ = ±1), raising unless 0 < ε and the foot is reachable (1.24)."""
    xa, unreachable, singular = validate_x(p, x)
    raise_invalid(p, xa, unreachable, singular)
    return xa, p.x_star - np.abs(xa), np.where(xa >= 0, 1.0, -1.0)


@validate.declare(p=LEG, x=X, gamma=GAMMA)
def asymptotic_coefficients(p: LegParams, x: ArrayLike, gamma: int) -> AsymptoticCoefficients:
    """(3.20): f1, f2, n1, n2 to O(√(x* − |x|)) as x → ±x*; independent of the masses.

    Raises:
        UnreachableFootError: (1.24) violated. SingularConfigurationError: |x| = x* or x_*.
    """
    gamma = check_gamma(gamma)
    xa, eps, sig = _interior(p, x)
    l12, xs = p.l1 + p.l2, p.x_star
    s = 1.0 / np.sqrt(2 * p.l1 * p.l2 * xs * eps)
    L = p.l2 / l12
    return AsymptoticCoefficients(
        x=xa, gamma=gamma, eps=eps,
        f1=-p.h / l12**2 + sig * gamma * xs * L * s,
        f2=-sig * gamma * xs * s,
        n1=-sig * xs / l12**2 - gamma * p.h * L * s,
        n2=gamma * p.h * s)


@validate.declare(p=LEG, x=X)
def asymptotic_case(p: LegParams, x: ArrayLike) -> np.ndarray:
    """Object array of the :class:`AsymptoticCase` that applies at each x (by sign x, μh vs x*)."""
    xa = np.asarray(x, dtype=float)
    mu_h, xs = p.mu * p.h, p.x_star
    if math.isclose(mu_h, xs, rel_tol=_CRITICAL_RTOL):
        back = AsymptoticCase.BACKWARD_CRITICAL
    elif mu_h < xs:
        back = AsymptoticCase.BACKWARD_FINITE
    else:
        back = AsymptoticCase.BACKWARD_UNBOUNDED
    case = np.empty(xa.shape, dtype=object)
    case[...] = back
    case[xa >= 0] = AsymptoticCase.FORWARD
    return case


@validate.declare(p=LEG, x=X, gamma=GAMMA)
def asymptotic_max_friction(p: LegParams, x: ArrayLike, gamma: int) -> AsymptoticOptimum:
    """Leading term of F* and the limiting torques as x → ±x*, (3.21)–(3.22) corrected.

    Args:
        p: a massless leg. x: foot position(s), 0 < x* − |x| (m). gamma: knee bend ±1.

    Returns:
        :class:`AsymptoticOptimum`; ``case`` says which law applies, ``F`` its leading term.

    Raises:
        InvalidParameterError: the leg has mass (the expansions assume G1 = G2 = 0, §3).
        UnreachableFootError, SingularConfigurationError: as :func:`asymptotic_coefficients`.
    """
    require_massless(p, "(3.20)-(3.22)")
    gamma = check_gamma(gamma)
    xa, eps, sig = _interior(p, x)
    case = asymptotic_case(p, xa)
    M10, M20, l12, xs, mu_h = p.M1max, p.M2max, p.l1 + p.l2, p.x_star, p.mu * p.h
    L = p.l2 / l12

    F, M1, M2 = (np.empty(xa.shape) for _ in range(3))
    regime = np.empty(xa.shape, dtype=object)
    # (3.21): friction edge; the bound (3.12) at x = ±x* times min(1, κ)
    fin = np.vectorize(lambda c: c.finite, otypes=[bool])(case)
    m2_sat = M10 * L >= M20
    F[fin] = p.mu * M10 * M20 / ((xs + sig[fin] * mu_h) * max(M10 * L, M20))
    M1[fin] = -sig[fin] * (M20 / L if m2_sat else M10)
    M2[fin] = -sig[fin] * (M20 if m2_sat else L * M10)
    regime[fin] = Regime.FRICTION_EDGE_M2 if m2_sat else Regime.FRICTION_EDGE_M1
    # (3.22) corrected: the box vertex M1 = −γ M1⁰, M2 = γ M2⁰
    vertex = ~fin & ((case == AsymptoticCase.BACKWARD_UNBOUNDED) | (gamma == -1))
    F[vertex] = np.sqrt(xs / (2 * p.l1 * p.l2 * eps[vertex])) * (M10 * L + M20)
    M1[vertex], M2[vertex] = -gamma * M10, gamma * M20
    regime[vertex] = Regime.BOX_VERTEX
    # μh = x*, γ = +1: friction edge with M2 saturated, M1 → 0
    crit = ~fin & ~vertex
    root = np.sqrt(2 * p.l1 * p.l2 * xs * eps[crit])  # = A/2 to leading order
    F[crit] = p.mu * M20 * l12**2 / ((p.mu * xs + p.h) * root)
    M1[crit], M2[crit] = 0.0, M20
    regime[crit] = Regime.FRICTION_EDGE_M2
    return AsymptoticOptimum(x=xa, gamma=gamma, eps=eps, case=case, regime=regime, F=F, M1=M1,
                             M2=M2)
