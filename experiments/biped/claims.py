"""``legval claims standing``: the stated results of Beletsky & Golubitskaya §2–§4 as a ledger.

Each claim is checked on random parameter samples (j, δ, h) drawn with the fixed seed
:data:`SEED` from the box j ∈ [1, 4], δ ∈ [0, 2.5], h ∈ [0.02, 4] (then restricted to the
claim's hypothesis: δ < 1, r > j, strip 2°, ...), plus stated grids where a claim is about a
region. The oracles are independent of the printed formulas: stability from the eigenvalues of
the numerically linearized (1.2); critical angles from a root solve of Φ = 0; the finite speed
and acceleration on θ'(c*₂, θ) from the first integral (1.4) evaluated beside θ*₂; the κ roots
by solving the quadratic numerator of (3.4); connectivity of R_z > 0 by labelling a grid mask.

Numerical resolution, stated once: orderings of angles are decided with a margin ANGLE_TOL
(1e-9 rad) and samples within BOUNDARY_TOL (1e-6) of a surface that changes the claim's
hypothesis are dropped (their number is reported); limits at θ*₂ use ε = 1e-3 with Richardson
extrapolation (≈1e-6 relative); the linearization uses central differences with step 1e-6
(≈1e-9 relative). A claim whose printed formula disagrees beyond these resolutions by orders of
magnitude is CONTRADICTED, with the counterexample and the corrected formula in the evidence.

Beyond the paper: the friction the foot needs, |R_y|/R_z, along lift-off trajectories
(:func:`legval.theory.standing_atlas.friction_demand`, :func:`legval.theory.standing_atlas.slip_or_liftoff`).
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

import numpy as np
from scipy.ndimage import label
from scipy.optimize import brentq

from legval.experiments.common.ledger import ClaimResult, Ledger, Verdict, ledger_cli, verdict
from legval.theory import standing
from legval.theory.standing_atlas import ContactLoss, friction_demand, phase_speed_sq, slip_or_liftoff

LEDGER = Ledger("Beletsky & Golubitskaya, standing on one unfixed leg (§2–§4) and the spatial walk (§5, end)")

SEED = 1989
N_SAMPLES = 3000        # random (j, δ, h) per claim before restricting to its hypothesis
ANGLE_TOL = 1e-9        # rad: margin of the angle orderings
BOUNDARY_TOL = 1e-6     # distance to a hypothesis-changing surface below which a sample is dropped
EPS_LIMIT = 1e-3        # rad: offset from θ*₂ of the first-integral limits (Richardson ε, 2ε)
FD_STEP = 1e-6          # step of the numerical linearization
BOX = {"j": (1.0, 4.0), "delta": (0.0, 2.5), "h": (0.02, 4.0)}


# --------------------------------------------------------------------------------------------
# samples and independent oracles
# --------------------------------------------------------------------------------------------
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


def _lower(delta: float) -> float:
    return -math.pi + math.asin(delta)


def _stable_by_eigs(j: float, delta: float, h: float) -> bool:
    return is_centre(jacobian_eigs(_lower(delta), j, delta, h))


def _count(pred: Callable[..., bool], rows: np.ndarray) -> list[tuple[float, float, float]]:
    """The rows where ``pred(j, δ, h)`` is False (the counterexamples)."""
    return [tuple(map(float, r)) for r in rows if not pred(*map(float, r))]


def _restrict(rows: np.ndarray, cond: Callable[[float, float, float], bool]) -> np.ndarray:
    return np.array([r for r in rows if cond(*map(float, r))]).reshape(-1, 3)


def _both(j: float, delta: float, h: float) -> bool:
    """Stationary and critical points exist, away from δ = 1, r = j and (2.6)."""
    return (delta < 1 - BOUNDARY_TOL and math.hypot(delta, h) > j + BOUNDARY_TOL
            and abs(h - h_curve(j, delta)) > BOUNDARY_TOL)


def _passing_rows(margin: float, n: int = N_SAMPLES) -> np.ndarray:
    """Samples with r > j + margin obeying the corrected (2.8) (a finite speed through θ*₂)."""
    return _restrict(samples(n=n), lambda j, d, h: math.hypot(d, h) > j + margin
                     and standing.continuous_passage(j, d, h))


def _report(rows: np.ndarray, bad: list, what: str, **extra) -> ClaimResult:
    ex = bad[0] if bad else None
    return verdict(not bad, f"{what}: {len(rows) - len(bad)}/{len(rows)} samples hold"
                   + (f"; counterexample (j, δ, h) = {tuple(round(v, 6) for v in ex)}" if ex else ""),
                   n=len(rows), failures=len(bad), counterexamples=bad[:5], seed=SEED, box=BOX, **extra)


# --------------------------------------------------------------------------------------------
# §2: stationary and critical points, stability
# --------------------------------------------------------------------------------------------
@LEDGER.claim("§2 (2.1)", "Φ(θ*₁,₂) = 0 with θ*₁ ∈ [−3π/2, −π/2], θ*₂ ∈ [−π, 0] and "
              "dΦ/dθ(θ*₁) < 0 < dΦ/dθ(θ*₂)")
def critical_formula() -> ClaimResult:
    rows = _restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + BOUNDARY_TOL)
    errs = []

    def ok(j, d, h):
        r2, w = d * d + h * h, math.sqrt(d * d + h * h - j * j)
        t1 = math.atan2((-j * d + h * w) / r2, (-j * h - d * w) / r2)   # printed (2.1), sign +
        t2 = math.atan2((-j * d - h * w) / r2, (-j * h + d * w) / r2)   # sign −
        t1 = t1 - 2 * math.pi if t1 > -math.pi / 2 else t1
        t2 = t2 - 2 * math.pi if t2 > 0 else t2
        n1, n2 = phi_roots(j, d, h)
        errs.append(max(abs(t1 - n1), abs(t2 - n2)))
        return (-1.5 * math.pi - ANGLE_TOL <= t1 <= -0.5 * math.pi + ANGLE_TOL
                and -math.pi - ANGLE_TOL <= t2 <= ANGLE_TOL and errs[-1] < 1e-9
                and -h * math.sin(t1) + d * math.cos(t1) < 0 < -h * math.sin(t2) + d * math.cos(t2))

    bad = _count(ok, rows)
    return _report(rows, bad, f"(2.1) vs brentq roots of Φ: max |Δθ*| = {max(errs):.2e} rad",
                   max_angle_error=max(errs))


@LEDGER.claim("§2 (2.2)–(2.3)", "the upper equilibrium θ°₂ is always unstable (Φ(θ°₂) > 0, saddle)")
def upper_unstable() -> ClaimResult:
    rows = samples(delta=(0.0, 1.0 - BOUNDARY_TOL))
    lam = []

    def ok(j, d, h):
        t = -math.asin(d)
        e = jacobian_eigs(t, j, d, h)
        lam.append(float(e.real.max()))
        return float(standing.Phi(t, j, d, h)) > 0 and e.real.max() > 0 and not is_centre(e)

    bad = _count(ok, rows)
    return _report(rows, bad, f"largest real eigenvalue at θ°₂ ≥ {min(lam):.3g} > 0", min_real_eig=min(lam))


def stability_criterion_check(bound: Callable[[float, float], float]) -> ClaimResult:
    """Lower equilibrium stable (linear centre) ⇔ h < bound(j, δ), on δ < 1 samples away from
    Φ(θ°₁) = 0. With ``bound`` = (2.6) this is the paper's claim; other bounds test the ledger."""
    rows = _restrict(samples(delta=(0.0, 0.999)),
                     lambda j, d, h: abs(float(standing.Phi(_lower(d), j, d, h))) > BOUNDARY_TOL)
    n_stable = sum(_stable_by_eigs(*r) for r in rows)
    bad = _count(lambda j, d, h: _stable_by_eigs(j, d, h) == (h < bound(j, d)), rows)
    return _report(rows, bad, f"eigenvalues of (2.3) vs the bound ({n_stable} stable samples)",
                   stable_samples=n_stable)


@LEDGER.claim("§2 (2.4)/(2.6)", "the lower equilibrium θ°₁ is stable iff h < (j − δ²)/√(1 − δ²)")
def stability_criterion() -> ClaimResult:
    return stability_criterion_check(h_curve)


@LEDGER.claim("§2 (2.5)", "sin θ*₁,₂ + δ = [±h√(r² − j) + δ(r² − j²)]/r² (as printed)")
def printed_2_5() -> ClaimResult:
    rows = _restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + BOUNDARY_TOL)
    err_p, err_c = [], []
    for j, d, h in rows:
        r2 = d * d + h * h
        for sgn, t in zip((1, -1), phi_roots(j, d, h), strict=True):
            direct = math.sin(t) + d
            err_p.append(abs((sgn * h * math.sqrt(r2 - j) + d * (r2 - j * j)) / r2 - direct))
            err_c.append(abs((sgn * h * math.sqrt(r2 - j * j) + d * (r2 - j)) / r2 - direct))
    k = int(np.argmax(err_p))
    return verdict(max(err_p) < 1e-9,
                   f"printed (2.5) is off by up to {max(err_p):.3g} (sample (j, δ, h) = "
                   f"{tuple(round(float(v), 6) for v in rows[k // 2])}); "
                   f"corrected [±h√(r² − j²) + δ(r² − j)]/r² agrees to {max(err_c):.1e}",
                   n=len(rows), max_error_printed=max(err_p), max_error_corrected=max(err_c),
                   corrected="sin θ*₁,₂ + δ = [±h√(r² − j²) + δ(r² − j)]/r²", seed=SEED)


@LEDGER.claim("§2 after (2.5)", "always θ*₁ < θ°₁ (when δ < 1, r > j)")
def theta1_star_below() -> ClaimResult:
    rows = _restrict(samples(delta=(0.0, 1.0)), _both)
    gaps = [_lower(d) - phi_roots(j, d, h)[0] for j, d, h in rows]
    bad = [tuple(map(float, r)) for r, g in zip(rows, gaps, strict=True) if not g > ANGLE_TOL]
    return _report(rows, bad, f"min(θ°₁ − θ*₁) = {min(gaps):.3g} rad", min_gap=min(gaps))


@LEDGER.claim("§2 after (2.5)", "θ°₁ is unstable iff θ°₁ ∈ (θ*₁, θ*₂]")
def unstable_between() -> ClaimResult:
    rows = _restrict(samples(delta=(0.0, 1.0)), _both)

    def ok(j, d, h):
        t1, t2 = phi_roots(j, d, h)
        return (not _stable_by_eigs(j, d, h)) == (t1 < _lower(d) <= t2)

    return _report(rows, _count(ok, rows), "eigenvalue stability vs position between the critical lines")


@LEDGER.claim("§2 (2.8)", "δ + sin θ*₂ > 0 (a finite speed at θ*₂) iff h²(1 − δ²) > (j − δ²)² (as printed)")
def printed_2_8() -> ClaimResult:
    rows = _restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + BOUNDARY_TOL
                     and abs(h * h * (1 - d * d) - (j - d * d) ** 2) > BOUNDARY_TOL)
    direct = [math.sin(phi_roots(j, d, h)[1]) + d > 0 for j, d, h in rows]
    printed = [h * h * (1 - d * d) > (j - d * d) ** 2 for j, d, h in rows]
    agree_p = sum(a == b for a, b in zip(direct, printed, strict=True))
    agree_c = sum(a == (not b) for a, b in zip(direct, printed, strict=True))
    k = next((i for i, (a, b) in enumerate(zip(direct, printed, strict=True)) if a != b), None)
    ex = None if k is None else tuple(float(v) for v in rows[k])
    return verdict(agree_p == len(rows),
                   f"printed (2.8) agrees with the sign of δ + sin θ*₂ on {agree_p}/{len(rows)} samples, "
                   f"the reversed inequality h²(1 − δ²) < (j − δ²)² on {agree_c}/{len(rows)}"
                   + (f"; counterexample (j, δ, h) = {tuple(round(v, 6) for v in ex)}" if ex else ""),
                   n=len(rows), agree_printed=agree_p, agree_reversed=agree_c, counterexample=ex,
                   corrected="h²(1 − δ²) < (j − δ²)²", seed=SEED)


@LEDGER.claim("§2 (2.9)", "θ'(c*₂, θ*₂) = ±{j[δ(r² − j) − h√(r² − j²)]/(r²√(r² − j²))}^½")
def speed_at_critical() -> ClaimResult:
    rows = _passing_rows(1e-3)
    errs = []
    for j, d, h in rows:
        r2 = d * d + h * h
        w = math.sqrt(r2 - j * j)
        printed = j * (d * (r2 - j) - h * w) / (r2 * w)
        errs.append(abs(speed_sq_at_theta2(j, d, h) - printed) / printed)
    return verdict(max(errs) < 1e-5, f"printed θ'² vs the first-integral limit at θ*₂: max relative "
                   f"difference {max(errs):.2e} over {len(rows)} samples (resolution ~1e-6)",
                   n=len(rows), max_rel_error=max(errs), eps=EPS_LIMIT, seed=SEED)


def accel_formula_check(formula: Callable[[float, float, float], float]) -> ClaimResult:
    """θ''(c*₂, θ*₂) from the first integral vs ``formula(j, δ, h)`` on samples obeying (2.8)."""
    rows = _restrict(_passing_rows(1e-2), lambda j, d, h: d > 1e-2)
    # relative error, floored at |θ''| = 1e-2 (the finite-difference resolution is ~1e-7 absolute)
    errs = [abs(accel_at_theta2(j, d, h) - formula(j, d, h)) / max(abs(formula(j, d, h)), 1e-2)
            for j, d, h in rows]
    k = int(np.argmax(errs))
    j, d, h = map(float, rows[k])
    return verdict(max(errs) < 1e-4,
                   f"max relative difference {max(errs):.3g} over {len(rows)} samples (resolution ~1e-6, "
                   f"floor 1e-2); worst "
                   f"(j, δ, h) = ({j:.4g}, {d:.4g}, {h:.4g}): numeric {accel_at_theta2(j, d, h):.6g}, "
                   f"formula {formula(j, d, h):.6g}",
                   n=len(rows), max_rel_error=max(errs), eps=EPS_LIMIT, seed=SEED)


@LEDGER.claim("§2 after (2.9)", "θ''(c*₂, θ*₂) = jδ(1 − j)/(3√(r² − j²)) (as printed)")
def accel_printed() -> ClaimResult:
    res = accel_formula_check(lambda j, d, h: j * d * (1 - j) / (3 * math.sqrt(d * d + h * h - j * j)))
    corr = accel_formula_check(lambda j, d, h: j * d * (1 - j) / (3 * (d * d + h * h - j * j)))
    return ClaimResult(res.verdict, res.summary + f"; corrected jδ(1 − j)/(3(r² − j²)): {corr.summary}",
                       {**res.evidence, "corrected": "jδ(1 − j)/(3(r² − j²))",
                        "corrected_max_rel_error": corr.evidence["max_rel_error"]})


@LEDGER.claim("§2 after (2.9)", "on θ'(c*₂, θ) the hip torque q and the reaction R_z stay finite at θ*₂")
def finite_on_continuous_curve() -> ClaimResult:
    """q and R_z are 0/0 at θ*₂; on the curve they are evaluated at θ*₂ ± ε for ε = 1e-2, 1e-3
    (below ~1e-4 the cancellation in (F + c)/Φ² dominates). Finite and continuous means the jump
    across θ*₂ shrinks like ε: jump(1e-3) ≤ 0.2·jump(1e-2) (or below 1e-8)."""
    rows = _passing_rows(1e-2, n=600)
    ratios, sizes, rz_lim, bad = [], [], [], []
    for j, d, h in rows:
        t2 = phi_roots(j, d, h)[1]
        c = -float(standing.F_potential(t2, j, d, h))
        vals = []
        for e in (1e-2, 1e-3):
            th = np.array([t2 - e, t2 + e])
            om = np.sqrt(np.asarray(phase_speed_sq(th, c, j, d, h)))
            vals.append(np.concatenate([standing.hip_torque(th, om, j, d, h),
                                        standing.vertical_reaction(th, om, j, d, h)]))
        vals = np.array(vals)                          # rows ε; columns q−, q+, R_z−, R_z+
        jump = np.abs(vals[:, [0, 2]] - vals[:, [1, 3]]).max(axis=1)
        ratio = float(jump[1] / jump[0]) if jump[0] > 0 else 0.0
        ratios.append(ratio)
        sizes.append(float(np.abs(vals).max()))
        rz_lim.append(float((10 * vals[1, 2:].mean() - vals[0, 2:].mean()) / 9))   # O(ε²) extrapolation
        if not (math.isfinite(sizes[-1]) and (ratio <= 0.2 or jump[1] < 1e-8)):
            bad.append((float(j), float(d), float(h)))
    return _report(rows, bad, f"max |q|, |R_z| beside θ*₂ = {max(sizes):.3g}; jump(ε = 1e-3)/jump(ε = 1e-2) "
                   f"≤ {max(ratios):.3g} (0.1 for a continuous limit); R_z(θ*₂) on the curve ∈ "
                   f"[{min(rz_lim):.3g}, {max(rz_lim):.3g}] ({sum(v < 0 for v in rz_lim)} negative: the "
                   f"servo "
                   f"constraint holds there, the unilateral contact need not)", max_value=max(sizes),
                   max_jump_ratio=max(ratios),
                   rz_limit_range=[min(rz_lim), max(rz_lim)], rz_limit_negative=sum(v < 0 for v in rz_lim))


@LEDGER.claim("§2 after (2.9)", "for δ < 1, r > j: θ*₂ can be passed with finite speed iff θ°₁ is stable")
def passage_iff_stable() -> ClaimResult:
    rows = _restrict(samples(delta=(0.0, 1.0)), lambda j, d, h: _both(j, d, h)
                     and abs(h * h * (1 - d * d) - (j - d * d) ** 2) > 1e-4)
    bad = _count(lambda j, d, h: (speed_sq_at_theta2(j, d, h) > 0) == _stable_by_eigs(j, d, h), rows)
    return _report(rows, bad, "sign of lim θ'² at θ*₂ (first integral) vs eigenvalue stability of θ°₁")


@LEDGER.claim("§2 д", "for h > (j − δ²)/√(1 − δ²): θ*₁ < θ°₁ < θ*₂ < θ°₂")
def order_type_d() -> ClaimResult:
    rows = _restrict(samples(delta=(0.0, 1.0)), lambda j, d, h: _both(j, d, h) and h > h_curve(j, d))

    def ok(j, d, h):
        t1, t2 = phi_roots(j, d, h)
        return t1 + ANGLE_TOL < _lower(d) < t2 - ANGLE_TOL < -math.asin(d) - 2 * ANGLE_TOL

    return _report(rows, _count(ok, rows), "θ*₁ < θ°₁ < θ*₂ < θ°₂")


# --------------------------------------------------------------------------------------------
# §3: the regions R_z > 0
# --------------------------------------------------------------------------------------------
@LEDGER.claim("§3", "R_z = 1 at the stationary points (from (1.6))")
def rz_one_at_rest() -> ClaimResult:
    rows = samples(delta=(0.0, 1.0 - BOUNDARY_TOL))
    dev = []
    for j, d, h in rows:
        for t in standing.stationary_points(j, d):
            rz_16 = 1 - float(standing.theta_ddot(t, 0.0, j, d, h)) * math.sin(t) / j   # (1.6), θ' = 0
            dev.append(max(abs(float(standing.vertical_reaction(t, 0.0, j, d, h)) - 1), abs(rz_16 - 1)))
    return verdict(max(dev) < 1e-12, f"max |R_z − 1| at θ°₁,₂ = {max(dev):.1e} over {len(rows)} samples",
                   n=len(rows), max_deviation=max(dev), seed=SEED)


@LEDGER.claim("§3 (3.1)–(3.4)", "R_z = (f − θ'²)(Φ cos θ − Φ' sin θ)/(jΦ) with f of (3.2) = (3.4)")
def rz_factorization() -> ClaimResult:
    rows = samples(n=400)
    rng = np.random.default_rng(SEED + 1)
    worst = 0.0
    for j, d, h in rows:
        th, om = rng.uniform(-2 * math.pi, 0, 50), rng.uniform(-3, 3, 50)
        s, c = np.sin(th), np.cos(th)
        phi, dphi = j + h * c + d * s, -h * s + d * c
        keep = (np.abs(phi) > 1e-3) & (np.abs(h + j * c) > 1e-3)
        rz31 = (f_of(th, j, d, h) - om**2) * (phi * c - dphi * s) / (j * phi)
        f34 = j * (c**2 + h * c + j - 1) / (h + j * c)
        rz = np.asarray(standing.vertical_reaction(th, om, j, d, h))
        scale = 1 + np.abs(rz)
        worst = max(worst, float(np.max(np.abs(rz31 - rz)[keep] / scale[keep])),
                    float(np.max(np.abs(f_of(th, j, d, h) - f34)[keep] / (1 + np.abs(f34[keep])))))
    return verdict(worst < 1e-9, f"(3.1) with (3.2) vs corrected (1.8), and (3.2) vs (3.4): max relative "
                   f"difference {worst:.1e} (400 (j, δ, h) × 50 states, |Φ|, |h + j cos θ| > 1e-3)",
                   max_rel_difference=worst, seed=SEED)


@LEDGER.claim("§3 (3.5)", "κ(0) = ±√j and dκ/dθ(0) = 0")
def kappa_at_zero() -> ClaimResult:
    rows = samples(n=500)
    e = 1e-5
    dev0 = max(abs(math.sqrt(float(f_of(0.0, j, d, h))) - math.sqrt(j)) for j, d, h in rows)
    # (3.2) depends on δ through Φ; the slope at 0 by a central difference of (3.2) itself
    slope = max(abs(math.sqrt(float(f_of(e, j, d, h))) - math.sqrt(float(f_of(-e, j, d, h)))) / (2 * e)
                for j, d, h in rows)
    return verdict(dev0 < 1e-12 and slope < 1e-6,
                   f"max |κ(0) − √j| = {dev0:.1e}, max |dκ/dθ(0)| ≈ {slope:.1e} (central difference 1e-5; "
                   f"round-off ~1e-11)", n=len(rows), max_dev=dev0, max_slope=slope, seed=SEED)


@LEDGER.claim("§3", "f(θ*₁) < 0 for any j, δ, h: κ never meets the line θ = θ*₁")
def f_negative_at_theta1() -> ClaimResult:
    rows = _restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + BOUNDARY_TOL)
    vals = [float(f_of(phi_roots(j, d, h)[0], j, d, h)) for j, d, h in rows]
    bad = [tuple(map(float, r)) for r, v in zip(rows, vals, strict=True) if not v < 0]
    return _report(rows, bad, f"max f(θ*₁) = {max(vals):.3g}", max_f=max(vals))


@LEDGER.claim("§3", "κ crosses θ = θ*₂ iff θ'(c*₂, θ) is continuous there, at the same point "
              "(f(θ*₂) = θ'²(c*₂, θ*₂))")
def kappa_meets_continuous_curve() -> ClaimResult:
    rows = _restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + 1e-3)
    errs, bad = [], []
    for j, d, h in rows:
        f2, w2 = float(f_of(phi_roots(j, d, h)[1], j, d, h)), speed_sq_at_theta2(j, d, h)
        if abs(f2) > 1e-6 and (f2 > 0) != (w2 > 0):
            bad.append((float(j), float(d), float(h)))
        errs.append(abs(f2 - w2) / max(1.0, abs(f2)))
    return _report(rows, bad, f"sign of f(θ*₂) vs real θ'(c*₂, θ*₂); max |f(θ*₂) − θ'²(c*₂, θ*₂)| = "
                   f"{max(errs):.1e} (relative)", max_rel_difference=max(errs))


@LEDGER.claim("§3 Fig. 4", "κ variants: 1° (h < 2√(j−1) or j ≥ 2, h < j): no roots, poles θ_h1,2; "
              "2° (2√(j−1) < h < j, j < 2): four roots, poles; 3° (h ≥ j): roots θ1, θ4, no poles")
def kappa_variants() -> ClaimResult:
    rows = samples(n=600, h=(0.02, 4.5))
    th = np.linspace(-2 * math.pi, 0, 40001)
    bad, lib = [], []
    for j, d, h in rows:
        num = np.cos(th) ** 2 + h * np.cos(th) + j - 1
        den = h + j * np.cos(th)
        n_roots = int(np.sum(np.diff(np.sign(num)) != 0))
        n_poles = int(np.sum(np.diff(np.sign(den)) != 0))
        if min(abs(h - j), abs(h - 2 * math.sqrt(j - 1))) < 1e-3:
            continue
        want = ((0, 2) if (h < 2 * math.sqrt(j - 1) or (j >= 2 and h < j)) else
                (4, 2) if h < j else (2, 0))
        if (n_roots, n_poles) != want:
            bad.append((float(j), float(d), float(h), n_roots, n_poles))
        named = {(0, 2): "1°", (4, 2): "2°", (2, 0): "3°"}.get((n_roots, n_poles))
        if named != standing.kappa_type(float(j), float(h)).value:   # the library's strip, for the record
            lib.append((float(j), float(h), named, standing.kappa_type(float(j), float(h)).value))
    return verdict(not bad, f"root/pole counts of f on a 40001-point θ grid match the stated variant on "
                   f"{len(rows) - len(bad)}/{len(rows)} samples (|h − j|, |h − 2√(j−1)| < 1e-3 skipped)"
                   + (f"; NOTE theory.standing.kappa_type disagrees with the counts on {len(lib)} samples, "
                      f"e.g. (j, h, counted, kappa_type) = {lib[0]}" if lib else ""),
                   n=len(rows), counterexamples=bad[:5], library_kappa_type_disagreements=lib[:5],
                   n_library_disagreements=len(lib), seed=SEED)


@LEDGER.claim("§3 2°", "θ3,4 = −arccos[½(∓h − √(h² − 4j + 4))] are the roots of f (as printed)")
def printed_kappa_roots() -> ClaimResult:
    rows = samples(n=400, j=(1.0, 2.0), h=(0.0, 2.0))
    rows = _restrict(rows, lambda j, d, h: 2 * math.sqrt(j - 1) + 1e-3 < h < j)
    res = []
    for j, _d, h in rows:
        disc = h * h - 4 * j + 4
        xs = [0.5 * (-h - math.sqrt(disc)), 0.5 * (h - math.sqrt(disc))]       # printed ∓h
        res.append(max(abs(x * x + h * x + j - 1) if abs(x) <= 1 else math.inf for x in xs))
    ok = [r < 1e-12 for r in res]
    return verdict(all(ok), f"|numerator of (3.4)| at the printed θ3,4: max {max(res):.3g} over {len(rows)} "
                   f"strip-2° samples (printed θ4 is a root of x² − hx + j − 1 instead); corrected "
                   f"cos θ3,4 = ½(−h ∓ √(h² − 4j + 4))", n=len(rows), max_residual=max(res),
                   corrected="θ3,4 = −arccos[½(−h ∓ √(h² − 4j + 4))]", seed=SEED)


def _strip2_rows(n: int = N_SAMPLES) -> np.ndarray:
    """Samples of strip 2°: j ∈ (1, 2), 2√(j − 1) < h < j, δ ∈ (0, 1), away from the boundaries."""
    rows = samples(n=n, j=(1.0, 2.0), delta=(0.0, 1.0), h=(0.0, 2.0))
    return _restrict(rows, lambda j, d, h: 2 * math.sqrt(j - 1) + 1e-4 < h < j - 1e-4
                     and abs(h - h_curve(j, d)) > BOUNDARY_TOL and abs(d - math.sqrt(2 - j)) > BOUNDARY_TOL)


@LEDGER.claim("§3 2°", "strip 2°, δ ≤ 1: θ°₂ > θ4; θ°₁ < θ3 if stable and δ < √(2−j); θ3 ≤ θ°₁ ≤ θ4 if "
              "unstable; θ°₁ > θ4 if stable and δ > √(2−j)")
def strip2_equilibria() -> ClaimResult:
    rows = _strip2_rows()

    def ok(j, d, h):
        t3, t4 = f_roots(j, h)
        lo, up = _lower(d), -math.asin(d)
        if not up > t4 + ANGLE_TOL:
            return False
        if h >= h_curve(j, d):
            return t3 - ANGLE_TOL <= lo <= t4 + ANGLE_TOL
        return lo < t3 - ANGLE_TOL if d < math.sqrt(2 - j) else lo > t4 + ANGLE_TOL

    return _report(rows, _count(ok, rows), "orderings of θ°₁,₂ and the roots θ3 < θ4 of f")


def _sector_rows(n: int = 400) -> list[tuple[float, float, float, str]]:
    """(j, δ, h, sector) in strip 2°: δ spread over 2°б, 2°в, 2°г, 2°д by the paper's bounds."""
    rng = np.random.default_rng(SEED + 2)
    out = []
    for _ in range(n):
        j = rng.uniform(1.05, 1.9)
        h = rng.uniform(2 * math.sqrt(j - 1) + 1e-3, j - 1e-3)
        d12 = deltas_12(j, h)
        if d12 is None:
            continue
        d0, (d1, d2) = math.sqrt(j * j - h * h), d12
        for sector, (a, b) in (("б", (d0, d1)), ("в", (d1, d2)), ("г", (d2, 1.0)), ("д", (1.0, 2.5))):
            if b - a > 1e-6:
                out.append((j, float(rng.uniform(a + 1e-7, b - 1e-7)), h, sector))
    return out


@LEDGER.claim("§3 2°б–2°д", "2°б: θ_h2 < θ*₂ < θ3, θ*₂ < θ°₁ < θ3; 2°в: θ3 < θ*₂ < θ4, θ3 < θ°₁ < θ4; "
              "2°г: θ*₂ > θ4 and θ°₁ > θ*₂; 2°д: θ*₂ > θ4")
def strip2_sectors() -> ClaimResult:
    rows = _sector_rows()
    bad = []
    for j, d, h, sector in rows:
        t3, t4 = f_roots(j, h)
        th2 = -math.acos(-h / j)
        _, c2 = phi_roots(j, d, h)
        lo = _lower(d) if d < 1 else math.nan
        tol = ANGLE_TOL
        ok = {"б": th2 + tol < c2 < t3 - tol and c2 + tol < lo < t3 - tol,
              "в": t3 + tol < c2 < t4 - tol and t3 + tol < lo < t4 - tol,
              "г": c2 > t4 + tol and lo > c2 + tol,
              "д": c2 > t4 + tol}[sector]
        if not ok:
            bad.append((j, d, h, sector))
    counts = {s: sum(r[3] == s for r in rows) for s in "бвгд"}
    return verdict(not bad, f"orderings hold on {len(rows) - len(bad)}/{len(rows)} samples {counts}"
                   + (f"; counterexample {bad[0]}" if bad else ""), n=len(rows), per_sector=counts,
                   counterexamples=bad[:5], seed=SEED + 2)


@LEDGER.claim("§3 2°в", "as δ grows from δ₁ to δ₂, θ*₂ moves monotonically from θ3 to θ4")
def strip2_monotone() -> ClaimResult:
    rng = np.random.default_rng(SEED + 3)
    worst_end, bad, n = 0.0, [], 0
    for _ in range(60):
        j = rng.uniform(1.05, 1.6)
        h = rng.uniform(2 * math.sqrt(j - 1) + 1e-2, j - 1e-2)
        d1, d2 = deltas_12(j, h)
        t3, t4 = f_roots(j, h)
        ds = np.linspace(d1, d2, 201)
        c2 = np.array([phi_roots(j, d, h)[1] for d in ds])
        n += 1
        worst_end = max(worst_end, abs(c2[0] - t3), abs(c2[-1] - t4))
        if not np.all(np.diff(c2) > 0):
            bad.append((j, h))
    return verdict(not bad and worst_end < 1e-6,
                   f"θ*₂(δ) increasing on 201 δ in [δ₁, δ₂] for {n - len(bad)}/{n} (j, h); "
                   f"max |θ*₂(δ₁) − θ3|, |θ*₂(δ₂) − θ4| = {worst_end:.1e}", n=n, max_end_error=worst_end,
                   counterexamples=bad[:5], seed=SEED + 3)


@LEDGER.claim("§3 1°в, 1°г", "strip 1°: at δ = √(j² − h²) θ*₁ = θ*₂ = θ_h2; for larger δ "
              "θ_h1 < θ*₁ < θ_h2 < θ*₂, with θ*₁ ↓ −π and θ*₂ ↑ 0 as δ → ∞")
def strip1_critical_lines() -> ClaimResult:
    rng = np.random.default_rng(SEED + 4)
    bad, worst, n = [], 0.0, 0
    for _ in range(80):
        j = rng.uniform(1.0, 4.0)
        h = rng.uniform(0.02, min(j, 2 * math.sqrt(j - 1)) - 1e-3) if j > 1.01 else rng.uniform(0.02, 0.1)
        if h >= min(j, 2 * math.sqrt(j - 1)):
            continue
        n += 1
        d0 = math.sqrt(j * j - h * h)
        th2 = -math.acos(-h / j)
        a1, a2 = phi_roots(j, d0 * (1 + 1e-12), h)
        worst = max(worst, abs(a1 - th2), abs(a2 - th2))
        ds = d0 + np.geomspace(1e-6, 1e4, 120)
        c = np.array([phi_roots(j, d, h) for d in ds])
        ok = (np.all(-2 * math.pi - th2 < c[:, 0]) and np.all(c[:, 0] < th2) and np.all(c[:, 1] > th2)
              and np.all(np.diff(c[:, 0]) < 0) and np.all(np.diff(c[:, 1]) > 0)
              and abs(c[-1, 0] + math.pi) < 1e-3 and abs(c[-1, 1]) < 1e-3)
        if not ok:
            bad.append((j, h))
    return verdict(not bad and worst < 1e-4,
                   f"{n - len(bad)}/{n} (j, h) of strip 1° hold on 120 δ from √(j² − h²) to +1e4; "
                   f"|θ*₁,₂ − θ_h2| at δ = √(j² − h²)(1 + 1e-12): {worst:.1e} (√ of the offset)",
                   n=n, counterexamples=bad[:5], max_merge_error=worst, seed=SEED + 4)


@LEDGER.claim("§3 3°а", "strip 3°, δ = 0: θ*₁ = −2π − θ*₂, θ*₂ = −arccos(−j/h), θ1 < θ*₁ < θ*₂ < θ4 "
              "(printed 'θ2 < θ*₁'; strip 3° has no θ2); at δ = δ₂, θ*₂ = θ4")
def strip3_at_zero() -> ClaimResult:
    rng = np.random.default_rng(SEED + 5)
    bad, worst, n = [], 0.0, 0
    for _ in range(200):
        j = rng.uniform(1.0, 4.0)
        h = rng.uniform(j + 1e-3, j + 3.0)
        n += 1
        c1, c2 = phi_roots(j, 0.0, h)
        (t4,) = f_roots(j, h)
        t1 = -2 * math.pi - t4
        worst = max(worst, abs(c1 + 2 * math.pi + c2), abs(c2 + math.acos(-j / h)))
        d2 = max(standing.stability_deltas(j, h), default=None)
        ok = t1 + ANGLE_TOL < c1 < c2 < t4 - ANGLE_TOL
        if d2 is not None:
            worst = max(worst, abs(phi_roots(j, float(d2), h)[1] - t4))
        if not ok:
            bad.append((j, h))
    return verdict(not bad and worst < 1e-7,
                   f"{n - len(bad)}/{n} (j, h) with h > j hold; max symmetry/closed-form/θ*₂(δ₂) − θ4 error "
                   f"{worst:.1e}", n=n, counterexamples=bad[:5], max_error=worst, seed=SEED + 5)


@LEDGER.claim("§3 (3.7)", "for j < 2, h(δ) = (j − δ²)/√(1 − δ²) has its minimum at δ = √(2 − j), "
              "h_min = 2√(1 − j) (as printed)")
def h_min_printed() -> ClaimResult:
    return h_min_check(lambda j: 2 * math.sqrt(1 - j) if j <= 1 else math.nan)


def h_min_check(h_min: Callable[[float], float]) -> ClaimResult:
    """Minimum of (3.7) by bounded scalar minimisation vs δ = √(2 − j) and ``h_min(j)``."""
    from scipy.optimize import minimize_scalar

    js = np.linspace(1.02, 1.98, 49)
    arg_err, val_err, ex = 0.0, 0.0, None
    for j in js:
        m = minimize_scalar(lambda d, j=j: h_curve(j, d), bounds=(0.0, 0.999999), method="bounded",
                            options={"xatol": 1e-10})
        arg_err = max(arg_err, abs(m.x - math.sqrt(2 - j)))
        err = abs(m.fun - h_min(j)) if math.isfinite(h_min(j)) else math.inf
        if err > val_err:
            val_err, ex = err, (float(j), float(m.fun), h_min(j))
    return verdict(arg_err < 1e-4 and val_err < 1e-9,
                   f"argmin − √(2 − j): max {arg_err:.1e} (xatol 1e-10, flat minimum ⇒ ~1e-5); value vs "
                   f"formula: max error {val_err:.3g}" + (f" at j = {ex[0]:.3g} (min {ex[1]:.6g}, formula "
                                                           f"{ex[2]})" if val_err > 1e-9 else "")
                   + "; corrected h_min = 2√(j − 1)", n=len(js), max_arg_error=arg_err,
                   max_value_error=val_err, corrected="h_min = 2√(j − 1)")


@LEDGER.claim("§3 (3.6)", "r < j: R_z > 0 ⇔ (f − θ'²)(h + j cos θ) > 0; r ≥ j: the opposite inside "
              "(θ*₁, θ*₂), (3.6) outside")
def sign_rule_3_6() -> ClaimResult:
    rows = samples(n=300)
    rng = np.random.default_rng(SEED + 6)
    bad, n = [], 0
    for j, d, h in rows:
        th, om = rng.uniform(-2 * math.pi, 0, 200), rng.uniform(-4, 4, 200)
        c = np.cos(th)
        prod = (j * (c**2 + h * c + j - 1) / (h + j * c) - om**2) * (h + j * c)
        rz = np.asarray(standing.vertical_reaction(th, om, j, d, h))
        crit = phi_roots(j, d, h)
        inside = np.zeros_like(th, bool) if crit is None else (
            ((th > crit[0]) & (th < crit[1])) | ((th > crit[0] + 2 * math.pi) & (th < crit[1] + 2 * math.pi)))
        pred = np.where(inside, prod < 0, prod > 0)
        keep = (np.abs(rz) > 1e-9) & (np.abs(prod) > 1e-9)
        n += int(keep.sum())
        if np.any(pred[keep] != (rz[keep] > 0)):
            bad.append((float(j), float(d), float(h)))
    return verdict(not bad, f"sign rule vs corrected (1.8) on {n} states of {len(rows)} (j, δ, h)",
                   n_states=n, counterexamples=bad[:5], seed=SEED + 6)


# --------------------------------------------------------------------------------------------
# §4: long spin, simple connectedness
# --------------------------------------------------------------------------------------------
def rz_region_topology(j: float, delta: float, h: float, n: int = 361, omega_max: float = 4.0
                       ) -> tuple[int, int]:
    """(components, holes) of the mask R_z > 0 on an n×n grid of θ ∈ [−2π, 0], |θ'| ≤ omega_max
    (4-connectivity; a hole is a component of the complement not touching the window's edge)."""
    th, om = np.meshgrid(np.linspace(-2 * math.pi, 0, n), np.linspace(-omega_max, omega_max, n))
    mask = standing.rz_positive(th, om, j, delta, h)
    _, comps = label(mask)
    lab, k = label(~mask)
    edge = set(np.unique(np.concatenate([lab[0], lab[-1], lab[:, 0], lab[:, -1]]))) - {0}
    return comps, k - len(edge)


@LEDGER.claim("§4", "the region R_z > 0 is simply connected iff r < j and (for j < 2) h < 2√(j − 1)")
def simply_connected() -> ClaimResult:
    rows = samples(n=120, j=(1.0, 3.0), delta=(0.0, 2.0), h=(0.02, 3.0))
    rows = _restrict(rows, lambda j, d, h: abs(math.hypot(d, h) - j) > 0.05 and abs(d - 1) > 0.02
                     and abs(h - 2 * math.sqrt(j - 1)) > 0.05 and abs(h - j) > 0.05)
    bad, n_true = [], 0
    for j, d, h in rows:
        comps, holes = rz_region_topology(j, d, h)
        cond = math.hypot(d, h) < j and (j >= 2 or h < 2 * math.sqrt(j - 1))
        n_true += cond
        if (comps == 1 and holes == 0) != cond:
            bad.append((float(j), float(d), float(h), comps, holes))
    return _report(rows, bad, f"components/holes of R_z > 0 on a 361² grid (θ ∈ [−2π, 0], |θ'| ≤ 4) vs "
                   f"the condition ({n_true} samples satisfy it; 0.05 margins to the surfaces)",
                   condition_true=n_true)


@LEDGER.claim("§4 (4.1)", "in dimensional form the simple-connectedness conditions are d² + H² < K² "
              "(as printed)")
def printed_4_1() -> ClaimResult:
    rng = np.random.default_rng(SEED + 7)
    against, sufficient_fail = [], 0
    for _ in range(2000):
        rho, K = rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0)
        d, H = rng.uniform(0, 1.5), rng.uniform(0.01, 1.5)
        p = standing.BipedParams(M=1.0, rho=rho, J_C=K * K, d=d, H=H)
        j, dl, hh = p.nondimensional()
        true = math.hypot(dl, hh) < j and (j >= 2 or hh < 2 * math.sqrt(j - 1))
        printed = d * d + H * H < K * K
        if printed != true:
            against.append({"rho": rho, "K": K, "d": d, "H": H, "printed": printed, "condition": true})
        sufficient_fail += printed and not true
    ex = against[0] if against else None
    kind = ("(4.1) is sufficient, not equivalent" if against and not sufficient_fail else
            "(4.1) is not even sufficient" if sufficient_fail else "(4.1) is equivalent")
    return verdict(not against, f"(4.1) disagrees with r < j & (j < 2 ⇒ h < 2√(j − 1)) on "
                   f"{len(against)}/2000 random bodies ({len(against) - sufficient_fail} with the condition "
                   f"true and (4.1) false, "
                   f"{sufficient_fail} the other way): {kind}; the exact form is ρ√(d² + H²) < ρ² + K² and "
                   f"(K ≥ ρ or H < 2K)"
                   + (f"; counterexample ρ = {ex['rho']:.3g}, K = {ex['K']:.3g}, d = {ex['d']:.3g}, "
                      f"H = {ex['H']:.3g} (SI, m)" if ex else ""),
                   n=2000, disagreements=len(against), not_sufficient=sufficient_fail,
                   counterexamples=against[:3],
                   corrected="ρ√(d² + H²) < ρ² + K² and, when K < ρ, H < 2K", seed=SEED + 7)


@LEDGER.claim("§4", "starting between the critical angles, θ(0) ∈ (θ*₁, θ*₂), the motion reaches Φ = 0 "
              "or R_z = 0 in finite time")
def between_critical_ends() -> ClaimResult:
    rows = _restrict(samples(n=200), lambda j, d, h: math.hypot(d, h) > j + 1e-2)[:40]
    rng = np.random.default_rng(SEED + 8)
    bad, taus = [], []
    for j, d, h in rows:
        t1, t2 = phi_roots(j, d, h)
        for _ in range(3):
            th0 = rng.uniform(t1, t2)
            om0 = rng.uniform(-1, 1)
            if not float(standing.vertical_reaction(th0, om0, j, d, h)) > 1e-6:
                om0 = 0.0
                if not float(standing.vertical_reaction(th0, 0.0, j, d, h)) > 1e-6:
                    continue
            res = standing.liftoff(j, d, h, th0, om0, tau_max=200.0)
            if res.tau is None:
                bad.append((float(j), float(d), float(h), th0, om0, res.reason.value))
            else:
                taus.append(res.tau)
    return verdict(not bad, f"{len(taus)}/{len(taus) + len(bad)} motions started in (θ*₁, θ*₂) with R_z > 0 "
                   f"lose a constraint by τ = {max(taus):.3g} (standing.liftoff, tau_max 200)",
                   n=len(taus) + len(bad),
                   max_tau=max(taus), counterexamples=bad[:5], seed=SEED + 8)


def hits_critical(j: float, delta: float, h: float, theta0: float, omega0: float, tau_max: float
                  ) -> tuple[float | None, float]:
    """Foot hinged (no R_z condition): integrate (1.2) in the regularized form p = Φθ', dτ = |Φ|dσ
    (smooth through Φ = 0) until Φ = 0. Returns (τ at Φ = 0 or None before tau_max, |p| there);
    |p| > 0 at Φ = 0 means θ' = p/Φ is unbounded: the phase curve is broken there."""
    from scipy.integrate import solve_ivp

    phi0 = float(standing.Phi(theta0, j, delta, h))
    s0 = 1.0 if phi0 > 0 else -1.0

    def rhs(_s, y):
        phi = j + h * math.cos(y[0]) + delta * math.sin(y[0])
        return [s0 * y[1], s0 * j * phi * (delta + math.sin(y[0])), s0 * phi]

    def ev_phi(_s, y):
        return j + h * math.cos(y[0]) + delta * math.sin(y[0])

    def ev_tau(_s, y):
        return y[2] - tau_max

    ev_phi.terminal = ev_tau.terminal = True
    sol = solve_ivp(rhs, (0.0, 1e3 * (tau_max + 1)), [theta0, phi0 * omega0, 0.0], method="DOP853",
                    rtol=1e-10, atol=1e-12, max_step=0.05, events=[ev_phi, ev_tau])
    if sol.t_events[0].size:
        y = sol.y_events[0][0]
        return float(y[2]), abs(float(y[1]))
    return None, math.nan


@LEDGER.claim("§2 в", "type в (r > j, δ > 1), foot hinged: from any state the body reaches a critical angle "
              "with unbounded speed in finite time (all phase curves are broken)")
def type_v_all_broken() -> ClaimResult:
    rows = _restrict(samples(n=400, delta=(1.0 + 1e-3, 2.5)),
                     lambda j, d, h: math.hypot(d, h) > j + 1e-2)[:40]
    rng = np.random.default_rng(SEED + 9)
    bad, taus, ps = [], [], []
    for j, d, h in rows:
        for _ in range(3):
            th0, om0 = rng.uniform(-2 * math.pi, 0), rng.uniform(-2, 2)
            if abs(float(standing.Phi(th0, j, d, h))) < 1e-3:
                continue
            tau, p = hits_critical(j, d, h, th0, om0, tau_max=200.0)
            if tau is None or not p > 1e-6:
                bad.append((float(j), float(d), float(h), th0, om0))
            else:
                taus.append(tau)
                ps.append(p)
    return verdict(not bad, f"{len(taus)}/{len(taus) + len(bad)} random states reach Φ = 0 by "
                   f"τ = {max(taus):.3g} with |Φθ'| ≥ {min(ps):.3g} there (θ' unbounded)",
                   n=len(taus) + len(bad), max_tau=max(taus), min_abs_p=min(ps), counterexamples=bad[:5],
                   seed=SEED + 9)


@LEDGER.claim("§3", "small oscillations about a stable θ°₁ keep R_z > 0 for ever: the machine stands on one "
              "leg indefinitely, balancing about θ°₁")
def small_oscillations_keep_contact() -> ClaimResult:
    rows = _restrict(samples(n=300, delta=(0.0, 0.95)), lambda j, d, h: h < h_curve(j, d) - 1e-2)[:60]
    bad, amps = [], []
    for j, d, h in rows:
        lo = _lower(d)
        crit = phi_roots(j, d, h)
        room = min([abs(lo - c) for c in crit] if crit else [math.inf])
        a = min(0.05, 0.2 * room)
        res = standing.liftoff(j, d, h, lo - a, 0.0, tau_max=500.0)
        amps.append(a)
        if res.reason is not standing.LiftoffReason.BOUNDED:
            bad.append((float(j), float(d), float(h), a, res.reason.value))
    return verdict(not bad, f"{len(rows) - len(bad)}/{len(rows)} oscillations of amplitude "
                   f"min(0.05, 0.2·distance to θ*) rad (≥ {min(amps):.2g}) about a stable θ°₁ are closed "
                   f"orbits with R_z > 0 (standing.liftoff: BOUNDED)", n=len(rows), min_amplitude=min(amps),
                   counterexamples=bad[:5], seed=SEED)


@LEDGER.claim("§4 Fig. 3б", "type б (r < j, δ > 1): every motion lifts off (R_z → 0) in finite time")
def type_b_lifts_off() -> ClaimResult:
    rows = _restrict(samples(n=400, delta=(1.0 + 1e-3, 2.5)),
                     lambda j, d, h: math.hypot(d, h) < j - 1e-2)[:40]
    rng = np.random.default_rng(SEED + 10)
    bad, taus = [], []
    for j, d, h in rows:
        for _ in range(3):
            th0, om0 = rng.uniform(-2 * math.pi, 0), rng.uniform(-1, 1)
            if not float(standing.vertical_reaction(th0, om0, j, d, h)) > 1e-6:
                continue
            res = standing.liftoff(j, d, h, th0, om0, tau_max=200.0)
            if res.reason is standing.LiftoffReason.RZ_ZERO:
                taus.append(res.tau)
            else:
                bad.append((float(j), float(d), float(h), th0, om0, res.reason.value))
    return verdict(not bad, f"{len(taus)}/{len(taus) + len(bad)} random states with R_z > 0 lift off by "
                   f"τ = {max(taus):.3g} (standing.liftoff, tau_max 200)", n=len(taus) + len(bad),
                   max_tau=max(taus), counterexamples=bad[:5], seed=SEED + 10)


@LEDGER.claim("§4", "as j → ∞ the region R_z > 0 covers the whole phase plane")
def large_j_covers_plane() -> ClaimResult:
    js = (2.0, 8.0, 32.0, 128.0, 512.0)
    th, om = np.meshgrid(np.linspace(-2 * math.pi, 0, 301), np.linspace(-3, 3, 301))
    fracs = {}
    for d, h in ((0.5, 0.5), (1.5, 1.0), (0.8, 3.0)):
        fracs[f"δ={d:g}, h={h:g}"] = [float(standing.rz_positive(th, om, j, d, h).mean()) for j in js]
    ok = all(np.all(np.diff(v) >= -1e-3) and v[-1] > 0.99 for v in fracs.values())
    return verdict(ok, "share of θ ∈ [−2π, 0], |θ'| ≤ 3 with R_z > 0 (301² grid) for j = "
                   + "/".join(f"{j:g}" for j in js) + ": "
                   + "; ".join(f"{k}: " + "/".join(f"{x:.3f}" for x in v) for k, v in fracs.items()),
                   j=js, shares=fracs)


# --------------------------------------------------------------------------------------------
# beyond the paper: friction
# --------------------------------------------------------------------------------------------
@LEDGER.claim("beyond §3–§4", "the friction the foot needs, |R_y|/R_z, grows without bound as R_z → 0, so "
              "for any finite μ the foot slips before it lifts off")
def friction_before_liftoff() -> ClaimResult:
    rows = _restrict(samples(n=400, delta=(1.05, 2.5)), lambda j, d, h: math.hypot(d, h) < j - 0.05)[:25]
    lead, ry_lift, growth, bad = {1.0: [], 10.0: [], 100.0: []}, [], [], []
    for j, d, h in rows:                       # type б: every motion lifts off (spins), Fig. 3б
        res = standing.liftoff(j, d, h, -0.5, 0.0, tau_max=100.0)
        if res.reason is not standing.LiftoffReason.RZ_ZERO:
            continue
        ry_lift.append(abs(float(standing.horizontal_reaction(res.theta, res.omega, j, d, h))))
        for mu in lead:
            s = slip_or_liftoff(j, d, h, -0.5, 0.0, mu, tau_max=res.tau + 1.0)
            if s.loss is not ContactLoss.SLIP or s.tau > res.tau:
                bad.append((float(j), float(d), float(h), mu, s.loss.value))
            else:
                lead[mu].append(res.tau - s.tau)
        # demand just before lift-off: R_z ~ (τ_l − τ), so demand·(τ_l − τ) tends to a finite limit
        sol = slip_or_liftoff(j, d, h, -0.5, 0.0, 1e6, tau_max=res.tau + 1.0)
        growth.append(float(friction_demand(sol.theta, sol.omega, j, d, h)))
    return verdict(not bad and min(ry_lift) > 1e-3,
                   f"{len(ry_lift)} type-б lift-offs (θ0 = −0.5, θ'0 = 0): |R_y| at lift-off ≥ "
                   f"{min(ry_lift):.3g} Mg, so |R_y|/R_z → ∞; demand at the μ = 1e6 slip point ≥ "
                   f"{min(growth):.3g}; slip leads lift-off by "
                   + ", ".join(f"≥ {min(v):.3g} τ (μ = {mu:g})" for mu, v in lead.items() if v),
                   n=len(ry_lift), min_abs_Ry_at_liftoff=min(ry_lift),
                   min_lead_tau={f"{mu:g}": min(v) if v else None for mu, v in lead.items()},
                   counterexamples=bad[:5], seed=SEED)


# --------------------------------------------------------------------------------------------
# §5, last paragraph: the spatial walk of the point-mass biped
# --------------------------------------------------------------------------------------------
#: (δ, h, θ'(0)) of the spatial claim's theory check, and the foot placements (ξ, ξ') at the switch
SPATIAL_CASES = ((0.5, 1.0, 0.2), (1.2, 1.0, 0.44), (0.3, 2.0, 0.12))
SPATIAL_PLACEMENTS = ((0.0, 0.0), (-0.2, 0.6), (-0.6, 2.0), (0.3, -0.5))


def _spatial_stance(delta: float, h: float, w: float, xi: float, xi_dot: float, tau: np.ndarray
                    ) -> np.ndarray:
    """θ(τ) of a point mass at C = (x, −sin θ, h + cos θ) (units ρ; O held at Y = 0, Z = h) under
    gravity and a ground force λ(C − S) from the foot S = (0, δ, 0), solved as Newton's three
    equations for (x'', θ'', λ) at every instant (no reduced formula), from θ = 0, θ' = −w,
    x = ξ, x' = ξ'."""
    from scipy.integrate import solve_ivp

    def rhs(_t, y):
        th, om, x, v = y
        s, c = math.sin(th), math.cos(th)
        cs_ = np.array([x, -s, h + c]) - np.array([0.0, delta, 0.0])
        # C'' = (x'', −c θ'' + s θ'², −s θ'' − c θ'²) = (0, 0, −1) + λ (C − S)
        a = np.array([[1.0, 0.0, -cs_[0]], [0.0, -c, -cs_[1]], [0.0, -s, -cs_[2]]])
        b = np.array([0.0, -s * om * om, -1.0 + c * om * om])
        xdd, thdd, _ = np.linalg.solve(a, b)
        return [om, thdd, v, xdd]

    sol = solve_ivp(rhs, (0.0, float(tau[-1])), [0.0, -w, xi, xi_dot], method="DOP853", rtol=1e-11,
                    atol=1e-13, t_eval=tau)
    return sol.y[0]


@LEDGER.claim("§5, last paragraph", "with j = 1 walking in place is the basic regime of a spatial walk "
              "along NX: the lateral oscillations of C do not depend on the longitudinal motion and obey "
              "(1.2) with j = 1")
def spatial_walk_independence() -> ClaimResult:
    from legval.models.biped_3d import SPATIAL_CONTACT
    from legval.sim.spatial_walking import simulate_spatial_walking
    from legval.theory import walking

    worst = 0.0
    for delta, h, w in SPATIAL_CASES:
        tau = np.linspace(0.0, walking.step_time(1.0, delta, h, w), 201)
        ref = _spatial_stance(delta, h, w, 0.0, 0.0, tau)
        worst = max(worst, max(float(np.max(np.abs(_spatial_stance(delta, h, w, xi, v, tau) - ref)))
                               for xi, v in SPATIAL_PLACEMENTS[1:]))
        # ... and that θ(τ) is (1.2) with j = 1: the glued step time of theory.walking
        worst = max(worst, abs(float(ref[-1])))
    # MuJoCo: the type-1° body scaled to ρ = 0.1 m (δ = 0.5, h = 1) at 0.5 m/s (the Froude number of
    # 1 m/s at ρ = 0.4 m), one full cycle after the start; dt and the foot scaled with ρ (the per-τ
    # step error of the ρ = 0.4 m runs of ``legval spatial``, which also walks in place and j = 1.1)
    p = standing.BipedParams(10.0, 0.1, 0.0, 0.05, 0.1)
    contact = SPATIAL_CONTACT.replace(timestep=5e-5, solref=(2.5e-4, 1.0), foot_radius=1.25e-4)
    r = simulate_spatial_walking(p, 0.2 / p.time_scale, 0.5, 3, contact=contact)
    per = r.period / r.period_theory - 1.0
    spd = r.forward_speed / 0.5 - 1.0
    ok = worst < 1e-8 and not r.fell and abs(per) < 5e-3 and abs(spd) < 1e-2
    return verdict(ok, f"theory: θ(τ) of the 3-D point mass under R on S→C is the same for foot placements "
                   f"ξ ∈ [−0.6, 0.3], ξ' ∈ [−0.5, 2] to {worst:.1g} rad and returns to θ = 0 at (1.2)'s "
                   f"glued step time, for 3 (δ, h); MuJoCo (δ = 0.5, h = 1, ρ = 0.1 m, 0.5 m/s, one "
                   f"cycle): period {100 * per:+.3f} % vs theory.walking.period(1, δ, h, ω0), mean speed "
                   f"{100 * spd:+.2f} % of the asked (ρ = 0.4 m at 0–2.5 m/s, types 1° and 4°, and "
                   "j = 1.1: legval spatial)",
                   theory_max_theta_difference_rad=worst, cases=SPATIAL_CASES, placements=SPATIAL_PLACEMENTS,
                   period_rel_err=per, speed_rel_err=spd, switches=r.n_switches)


def configure(parser: argparse.ArgumentParser) -> None:
    """``legval claims standing`` has no options of its own (samples are fixed by SEED)."""


def run_cli(args: argparse.Namespace) -> int:
    """Entry point of ``legval claims standing``."""
    return ledger_cli(LEDGER, args)


__all__ = ["LEDGER", "Verdict", "accel_formula_check", "h_min_check", "stability_criterion_check"]
