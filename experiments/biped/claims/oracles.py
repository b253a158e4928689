"""Samples and independent oracles of the ledger of Beletsky & Golubitskaya (``legval claims standing``).

Random (j, δ, h) from the box :data:`BOX` with the fixed seed :data:`SEED`; the critical angles
θ*₁,₂ of (2.1) as root solves of Φ = 0; the eigenvalues of the numerically linearized (1.2)
(stability of the equilibria (2.2)–(2.3)); the speed (2.9) and acceleration on θ'(c*₂, θ) at θ*₂
from the first integral (1.4); the roots of f (3.4) from its quadratic numerator, f (3.2) from Φ,
the curve (3.7) h(δ) and its crossings δ₁, δ₂; and the plumbing that restricts samples to a claim's
hypothesis and reports its counterexamples. The resolutions (:data:`ANGLE_TOL`,
:data:`BOUNDARY_TOL`, :data:`EPS_LIMIT`, :data:`FD_STEP`) are explained in
:mod:`legval.experiments.biped.claims`.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.optimize import brentq

from legval.experiments.common.ledger import ClaimResult, verdict
from legval.theory import standing
from legval.theory.standing_atlas import phase_speed_sq

PAPER = "Beletsky & Golubitskaya, standing on one unfixed leg (§2–§4) and the spatial walk (§5, end)"
SEED = 1989
N_SAMPLES = 3000        # random (j, δ, h) per claim before restricting to its hypothesis
ANGLE_TOL = 1e-9        # rad: margin of the angle orderings
BOUNDARY_TOL = 1e-6     # distance to a hypothesis-changing surface below which a sample is dropped
EPS_LIMIT = 1e-3        # rad: offset from θ*₂ of the first-integral limits (Richardson ε, 2ε)
FD_STEP = 1e-6          # step of the numerical linearization
BOX = {"j": (1.0, 4.0), "delta": (0.0, 2.5), "h": (0.02, 4.0)}


def samples(n: int = N_SAMPLES, seed: int = SEED, **box: tuple[float, float]) -> np.ndarray:
    """(n, 3) array of (j, δ, h) uniform in :data:`BOX` (entries of ``box`` override it)."""
    rng = np.random.default_rng(seed)
    b = {**BOX, **box}
    return np.column_stack([rng.uniform(*b[k], n) for k in ("j", "delta", "h")])


def phi_roots(j: float, delta: float, h: float) -> tuple[float, float] | None:
    """(θ*₁, θ*₂) by brentq on Φ = j + h cos θ + δ sin θ: θ*₂ is the root in [−π, 0] where Φ
    rises, θ*₁ the one in [−2π, −π/2]... found on the circle as the falling root; None if r ≤ j."""
    if delta**2 + h**2 <= j**2:
        return None
    a = math.atan2(delta, h)                  # Φ = j + r cos(θ − a): min at θ = a − π
    r = math.hypot(delta, h)
    w = math.acos(-j / r)                     # roots at a ± w (independent of (2.1))
    t2 = a - w + 2 * math.pi * math.ceil((-math.pi - (a - w)) / (2 * math.pi))   # rising root
    t1 = a + w - 2 * math.pi * math.ceil((a + w + math.pi / 2) / (2 * math.pi))  # falling root

    def phi(t):
        return j + h * math.cos(t) + delta * math.sin(t)

    t1 = brentq(phi, t1 - 1e-3, t1 + 1e-3, xtol=1e-15) if abs(phi(t1)) > 1e-13 else t1
    t2 = brentq(phi, t2 - 1e-3, t2 + 1e-3, xtol=1e-15) if abs(phi(t2)) > 1e-13 else t2
    return t1, t2


def jacobian_eigs(theta: float, j: float, delta: float, h: float) -> np.ndarray:
    """Eigenvalues of the linearization of (θ, θ')' = (θ', θ''(θ, θ')) at (θ, 0), by central
    differences of (1.2) (step :data:`FD_STEP`)."""
    e = FD_STEP
    def acc(t, w):
        return float(standing.theta_ddot(t, w, j, delta, h))

    a = (acc(theta + e, 0.0) - acc(theta - e, 0.0)) / (2 * e)
    b = (acc(theta, e) - acc(theta, -e)) / (2 * e)
    return np.linalg.eigvals(np.array([[0.0, 1.0], [a, b]]))


def is_centre(eigs: np.ndarray) -> bool:
    """A (linear) centre: purely imaginary eigenvalues (|Re| ≤ 1e-6·|λ|)."""
    return bool(np.all(np.abs(eigs.real) <= 1e-6 * np.abs(eigs).max()) and np.all(eigs.imag != 0))


def speed_sq_at_theta2(j: float, delta: float, h: float) -> float:
    """lim θ'² on the level c = −F(θ*₂) of (1.4) at θ*₂: (F(θ) + c)/Φ² at θ*₂ ± ε, averaged and
    Richardson-extrapolated (ε, 2ε). Its sign says whether a real phase curve crosses θ*₂."""
    t2 = phi_roots(j, delta, h)[1]
    c = -float(standing.F_potential(t2, j, delta, h))

    def g(e):
        return float(np.mean(phase_speed_sq(np.array([t2 - e, t2 + e]), c, j, delta, h)))

    return (4 * g(EPS_LIMIT) - g(2 * EPS_LIMIT)) / 3


def accel_at_theta2(j: float, delta: float, h: float) -> float:
    """θ'' = ½ d(θ'²)/dθ on θ'(c*₂, θ) at θ*₂, by a central difference of the first integral
    across θ*₂ (ε, 2ε, Richardson)."""
    t2 = phi_roots(j, delta, h)[1]
    c = -float(standing.F_potential(t2, j, delta, h))

    def d(e):
        lo, hi = phase_speed_sq(np.array([t2 - e, t2 + e]), c, j, delta, h)
        return (hi - lo) / (4 * e)

    return (4 * d(EPS_LIMIT) - d(2 * EPS_LIMIT)) / 3


def f_roots(j: float, h: float) -> np.ndarray:
    """Roots of f (3.4) on [−π, 0], from its numerator cos²θ + h cos θ + j − 1 = 0 solved as a
    quadratic in x = cos θ (ascending θ: [θ3, θ4] in strip 2°, [θ4] in strip 3°)."""
    disc = h * h - 4 * (j - 1)
    if disc < 0:
        return np.empty(0)
    xs = np.array([(-h - math.sqrt(disc)) / 2, (-h + math.sqrt(disc)) / 2])
    return np.sort(-np.arccos(xs[np.abs(xs) <= 1]))


def f_of(theta: float | np.ndarray, j: float, delta: float, h: float) -> np.ndarray:
    """f(θ) of (3.2) as printed there (from Φ), not from the simplified (3.4)."""
    th = np.asarray(theta, float)
    s, c = np.sin(th), np.cos(th)
    phi, dphi = j + h * c + delta * s, -h * s + delta * c
    with np.errstate(divide="ignore", invalid="ignore"):
        return j * (phi - (delta + s) * s) / (phi * c - dphi * s)


def h_curve(j: float, delta: float) -> float:
    """(3.7) h(δ) = (j − δ²)/√(1 − δ²) (δ < 1)."""
    return (j - delta**2) / math.sqrt(1 - delta**2)


def deltas_12(j: float, h: float) -> tuple[float, float] | None:
    """δ₁ < √(2 − j) < δ₂: the crossings of the line h = const with (3.7), by brentq (j < 2)."""
    m = math.sqrt(2 - j)
    if h <= h_curve(j, m) or h >= j:
        return None
    return (brentq(lambda d: h_curve(j, d) - h, 0.0, m, xtol=1e-15),
            brentq(lambda d: h_curve(j, d) - h, m, 1 - 1e-12, xtol=1e-15))


def lower_equilibrium(delta: float) -> float:
    """θ°₁ = −π + arcsin δ: the lower equilibrium of (2.2) (δ ≤ 1)."""
    return -math.pi + math.asin(delta)


def failures(pred: Callable[..., bool], rows: np.ndarray) -> list[tuple[float, float, float]]:
    """The rows where ``pred(j, δ, h)`` is False (the counterexamples)."""
    return [tuple(map(float, r)) for r in rows if not pred(*map(float, r))]


def restrict(rows: np.ndarray, cond: Callable[[float, float, float], bool]) -> np.ndarray:
    """The rows (j, δ, h) where ``cond(j, δ, h)`` holds, as an (m, 3) array."""
    return np.array([r for r in rows if cond(*map(float, r))]).reshape(-1, 3)


def tally(rows: np.ndarray, bad: list, what: str, **extra) -> ClaimResult:
    """CONFIRMED iff no sample failed: "what: held/total samples hold", the first counterexample."""
    ex = bad[0] if bad else None
    return verdict(not bad, f"{what}: {len(rows) - len(bad)}/{len(rows)} samples hold"
                   + (f"; counterexample (j, δ, h) = {tuple(round(v, 6) for v in ex)}" if ex else ""),
                   n=len(rows), failures=len(bad), counterexamples=bad[:5], seed=SEED, box=BOX, **extra)
