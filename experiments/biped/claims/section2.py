"""§2 of Beletsky & Golubitskaya: stationary and critical points of (1.2) and their stability.

The critical angles (2.1) and their sign conditions; the upper equilibrium θ°₂ always a saddle
(2.2)–(2.3); the stability criterion (2.4)/(2.6) of the lower equilibrium θ°₁; the printed (2.5)
and (2.8) against their corrections; θ*₁ < θ°₁ and θ°₁ unstable iff between the critical lines;
the finite speed (2.9) at θ*₂ and the acceleration after (2.9) (printed and corrected); q and R_z
finite on θ'(c*₂, θ); passage through θ*₂ iff θ°₁ is stable; the ordering of type д.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from legval.experiments.biped.claims.oracles import (
    ANGLE_TOL,
    BOUNDARY_TOL,
    EPS_LIMIT,
    N_SAMPLES,
    PAPER,
    SEED,
    accel_at_theta2,
    failures,
    h_curve,
    is_centre,
    jacobian_eigs,
    lower_equilibrium,
    phi_roots,
    restrict,
    samples,
    speed_sq_at_theta2,
    tally,
)
from legval.experiments.common.ledger import ClaimResult, Ledger, verdict
from legval.theory import standing
from legval.theory.standing_atlas import phase_speed_sq

CLAIMS = Ledger(f"{PAPER}, §2")


def _stable_by_eigs(j: float, delta: float, h: float) -> bool:
    """θ°₁ is a linear centre of (1.2) (the eigenvalues of the numerical linearization)."""
    return is_centre(jacobian_eigs(lower_equilibrium(delta), j, delta, h))


def _both(j: float, delta: float, h: float) -> bool:
    """Stationary and critical points exist, away from δ = 1, r = j and (2.6)."""
    return (delta < 1 - BOUNDARY_TOL and math.hypot(delta, h) > j + BOUNDARY_TOL
            and abs(h - h_curve(j, delta)) > BOUNDARY_TOL)


def _passing_rows(margin: float, n: int = N_SAMPLES) -> np.ndarray:
    """Samples with r > j + margin obeying the corrected (2.8) (a finite speed through θ*₂)."""
    return restrict(samples(n=n), lambda j, d, h: math.hypot(d, h) > j + margin
                    and standing.continuous_passage(j, d, h))


@CLAIMS.claim("§2 (2.1)", "Φ(θ*₁,₂) = 0 with θ*₁ ∈ [−3π/2, −π/2], θ*₂ ∈ [−π, 0] and "
              "dΦ/dθ(θ*₁) < 0 < dΦ/dθ(θ*₂)")
def critical_formula() -> ClaimResult:
    rows = restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + BOUNDARY_TOL)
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

    bad = failures(ok, rows)
    return tally(rows, bad, f"(2.1) vs brentq roots of Φ: max |Δθ*| = {max(errs):.2e} rad",
                 max_angle_error=max(errs))


@CLAIMS.claim("§2 (2.2)–(2.3)", "the upper equilibrium θ°₂ is always unstable (Φ(θ°₂) > 0, saddle)")
def upper_unstable() -> ClaimResult:
    rows = samples(delta=(0.0, 1.0 - BOUNDARY_TOL))
    lam = []

    def ok(j, d, h):
        t = -math.asin(d)
        e = jacobian_eigs(t, j, d, h)
        lam.append(float(e.real.max()))
        return float(standing.Phi(t, j, d, h)) > 0 and e.real.max() > 0 and not is_centre(e)

    bad = failures(ok, rows)
    return tally(rows, bad, f"largest real eigenvalue at θ°₂ ≥ {min(lam):.3g} > 0", min_real_eig=min(lam))


def stability_criterion_check(bound: Callable[[float, float], float]) -> ClaimResult:
    """Lower equilibrium stable (linear centre) ⇔ h < bound(j, δ), on δ < 1 samples away from
    Φ(θ°₁) = 0. With ``bound`` = (2.6) this is the paper's claim; other bounds test the ledger."""
    rows = restrict(samples(delta=(0.0, 0.999)),
                    lambda j, d, h: abs(float(standing.Phi(lower_equilibrium(d), j, d, h))) > BOUNDARY_TOL)
    n_stable = sum(_stable_by_eigs(*r) for r in rows)
    bad = failures(lambda j, d, h: _stable_by_eigs(j, d, h) == (h < bound(j, d)), rows)
    return tally(rows, bad, f"eigenvalues of (2.3) vs the bound ({n_stable} stable samples)",
                 stable_samples=n_stable)


@CLAIMS.claim("§2 (2.4)/(2.6)", "the lower equilibrium θ°₁ is stable iff h < (j − δ²)/√(1 − δ²)")
def stability_criterion() -> ClaimResult:
    return stability_criterion_check(h_curve)


@CLAIMS.claim("§2 (2.5)", "sin θ*₁,₂ + δ = [±h√(r² − j) + δ(r² − j²)]/r² (as printed)")
def printed_2_5() -> ClaimResult:
    rows = restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + BOUNDARY_TOL)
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


@CLAIMS.claim("§2 after (2.5)", "always θ*₁ < θ°₁ (when δ < 1, r > j)")
def theta1_star_below() -> ClaimResult:
    rows = restrict(samples(delta=(0.0, 1.0)), _both)
    gaps = [lower_equilibrium(d) - phi_roots(j, d, h)[0] for j, d, h in rows]
    bad = [tuple(map(float, r)) for r, g in zip(rows, gaps, strict=True) if not g > ANGLE_TOL]
    return tally(rows, bad, f"min(θ°₁ − θ*₁) = {min(gaps):.3g} rad", min_gap=min(gaps))


@CLAIMS.claim("§2 after (2.5)", "θ°₁ is unstable iff θ°₁ ∈ (θ*₁, θ*₂]")
def unstable_between() -> ClaimResult:
    rows = restrict(samples(delta=(0.0, 1.0)), _both)

    def ok(j, d, h):
        t1, t2 = phi_roots(j, d, h)
        return (not _stable_by_eigs(j, d, h)) == (t1 < lower_equilibrium(d) <= t2)

    return tally(rows, failures(ok, rows), "eigenvalue stability vs position between the critical lines")


@CLAIMS.claim("§2 (2.8)", "δ + sin θ*₂ > 0 (a finite speed at θ*₂) iff h²(1 − δ²) > (j − δ²)² (as printed)")
def printed_2_8() -> ClaimResult:
    rows = restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + BOUNDARY_TOL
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


@CLAIMS.claim("§2 (2.9)", "θ'(c*₂, θ*₂) = ±{j[δ(r² − j) − h√(r² − j²)]/(r²√(r² − j²))}^½")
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
    rows = restrict(_passing_rows(1e-2), lambda j, d, h: d > 1e-2)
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


@CLAIMS.claim("§2 after (2.9)", "θ''(c*₂, θ*₂) = jδ(1 − j)/(3√(r² − j²)) (as printed)")
def accel_printed() -> ClaimResult:
    res = accel_formula_check(lambda j, d, h: j * d * (1 - j) / (3 * math.sqrt(d * d + h * h - j * j)))
    corr = accel_formula_check(lambda j, d, h: j * d * (1 - j) / (3 * (d * d + h * h - j * j)))
    return ClaimResult(res.verdict, res.summary + f"; corrected jδ(1 − j)/(3(r² − j²)): {corr.summary}",
                       {**res.evidence, "corrected": "jδ(1 − j)/(3(r² − j²))",
                        "corrected_max_rel_error": corr.evidence["max_rel_error"]})


@CLAIMS.claim("§2 after (2.9)", "on θ'(c*₂, θ) the hip torque q and the reaction R_z stay finite at θ*₂")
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
    return tally(rows, bad, f"max |q|, |R_z| beside θ*₂ = {max(sizes):.3g}; jump(ε = 1e-3)/jump(ε = 1e-2) "
                 f"≤ {max(ratios):.3g} (0.1 for a continuous limit); R_z(θ*₂) on the curve ∈ "
                 f"[{min(rz_lim):.3g}, {max(rz_lim):.3g}] ({sum(v < 0 for v in rz_lim)} negative: the "
                 f"servo "
                 f"constraint holds there, the unilateral contact need not)", max_value=max(sizes),
                 max_jump_ratio=max(ratios),
                 rz_limit_range=[min(rz_lim), max(rz_lim)], rz_limit_negative=sum(v < 0 for v in rz_lim))


@CLAIMS.claim("§2 after (2.9)", "for δ < 1, r > j: θ*₂ can be passed with finite speed iff θ°₁ is stable")
def passage_iff_stable() -> ClaimResult:
    rows = restrict(samples(delta=(0.0, 1.0)), lambda j, d, h: _both(j, d, h)
                    and abs(h * h * (1 - d * d) - (j - d * d) ** 2) > 1e-4)
    bad = failures(lambda j, d, h: (speed_sq_at_theta2(j, d, h) > 0) == _stable_by_eigs(j, d, h), rows)
    return tally(rows, bad, "sign of lim θ'² at θ*₂ (first integral) vs eigenvalue stability of θ°₁")


@CLAIMS.claim("§2 д", "for h > (j − δ²)/√(1 − δ²): θ*₁ < θ°₁ < θ*₂ < θ°₂")
def order_type_d() -> ClaimResult:
    rows = restrict(samples(delta=(0.0, 1.0)), lambda j, d, h: _both(j, d, h) and h > h_curve(j, d))

    def ok(j, d, h):
        t1, t2 = phi_roots(j, d, h)
        return t1 + ANGLE_TOL < lower_equilibrium(d) < t2 - ANGLE_TOL < -math.asin(d) - 2 * ANGLE_TOL

    return tally(rows, failures(ok, rows), "θ*₁ < θ°₁ < θ*₂ < θ°₂")
