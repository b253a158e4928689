"""§3 of Beletsky & Golubitskaya: the regions R_z > 0 of the phase plane.

R_z = 1 at rest (1.6); the factorization (3.1) with f of (3.2) = (3.4); κ(0) = ±√j (3.5); f < 0 at
θ*₁ and κ meeting θ*₂ where θ'(c*₂, θ) is continuous; the κ variants of Fig. 4 (strips 1°–3°);
the printed roots θ3,4 of strip 2° and their correction; the orderings of θ°₁,₂, θ*₂, θ3, θ4 in
strip 2° and its sectors 2°б–2°д, θ*₂(δ) from θ3 to θ4 (2°в); the critical lines of strip 1°
(1°в, 1°г) and strip 3° at δ = 0 (3°а); the minimum of (3.7); the sign rule (3.6).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from legval.experiments.biped.claims.oracles import (
    ANGLE_TOL,
    BOUNDARY_TOL,
    N_SAMPLES,
    PAPER,
    SEED,
    deltas_12,
    f_of,
    f_roots,
    failures,
    h_curve,
    lower_equilibrium,
    phi_roots,
    restrict,
    samples,
    speed_sq_at_theta2,
    tally,
)
from legval.experiments.common.ledger import ClaimResult, Ledger, verdict
from legval.theory import standing

CLAIMS = Ledger(f"{PAPER}, §3")


@CLAIMS.claim("§3", "R_z = 1 at the stationary points (from (1.6))")
def rz_one_at_rest() -> ClaimResult:
    rows = samples(delta=(0.0, 1.0 - BOUNDARY_TOL))
    dev = []
    for j, d, h in rows:
        for t in standing.stationary_points(j, d):
            rz_16 = 1 - float(standing.theta_ddot(t, 0.0, j, d, h)) * math.sin(t) / j   # (1.6), θ' = 0
            dev.append(max(abs(float(standing.vertical_reaction(t, 0.0, j, d, h)) - 1), abs(rz_16 - 1)))
    return verdict(max(dev) < 1e-12, f"max |R_z − 1| at θ°₁,₂ = {max(dev):.1e} over {len(rows)} samples",
                   n=len(rows), max_deviation=max(dev), seed=SEED)


@CLAIMS.claim("§3 (3.1)–(3.4)", "R_z = (f − θ'²)(Φ cos θ − Φ' sin θ)/(jΦ) with f of (3.2) = (3.4)")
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


@CLAIMS.claim("§3 (3.5)", "κ(0) = ±√j and dκ/dθ(0) = 0")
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


@CLAIMS.claim("§3", "f(θ*₁) < 0 for any j, δ, h: κ never meets the line θ = θ*₁")
def f_negative_at_theta1() -> ClaimResult:
    rows = restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + BOUNDARY_TOL)
    vals = [float(f_of(phi_roots(j, d, h)[0], j, d, h)) for j, d, h in rows]
    bad = [tuple(map(float, r)) for r, v in zip(rows, vals, strict=True) if not v < 0]
    return tally(rows, bad, f"max f(θ*₁) = {max(vals):.3g}", max_f=max(vals))


@CLAIMS.claim("§3", "κ crosses θ = θ*₂ iff θ'(c*₂, θ) is continuous there, at the same point "
              "(f(θ*₂) = θ'²(c*₂, θ*₂))")
def kappa_meets_continuous_curve() -> ClaimResult:
    rows = restrict(samples(), lambda j, d, h: math.hypot(d, h) > j + 1e-3)
    errs, bad = [], []
    for j, d, h in rows:
        f2, w2 = float(f_of(phi_roots(j, d, h)[1], j, d, h)), speed_sq_at_theta2(j, d, h)
        if abs(f2) > 1e-6 and (f2 > 0) != (w2 > 0):
            bad.append((float(j), float(d), float(h)))
        errs.append(abs(f2 - w2) / max(1.0, abs(f2)))
    return tally(rows, bad, f"sign of f(θ*₂) vs real θ'(c*₂, θ*₂); max |f(θ*₂) − θ'²(c*₂, θ*₂)| = "
                 f"{max(errs):.1e} (relative)", max_rel_difference=max(errs))


@CLAIMS.claim("§3 Fig. 4", "κ variants: 1° (h < 2√(j−1) or j ≥ 2, h < j): no roots, poles θ_h1,2; "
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


@CLAIMS.claim("§3 2°", "θ3,4 = −arccos[½(∓h − √(h² − 4j + 4))] are the roots of f (as printed)")
def printed_kappa_roots() -> ClaimResult:
    rows = samples(n=400, j=(1.0, 2.0), h=(0.0, 2.0))
    rows = restrict(rows, lambda j, d, h: 2 * math.sqrt(j - 1) + 1e-3 < h < j)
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
    return restrict(rows, lambda j, d, h: 2 * math.sqrt(j - 1) + 1e-4 < h < j - 1e-4
                    and abs(h - h_curve(j, d)) > BOUNDARY_TOL and abs(d - math.sqrt(2 - j)) > BOUNDARY_TOL)


@CLAIMS.claim("§3 2°", "strip 2°, δ ≤ 1: θ°₂ > θ4; θ°₁ < θ3 if stable and δ < √(2−j); θ3 ≤ θ°₁ ≤ θ4 if "
              "unstable; θ°₁ > θ4 if stable and δ > √(2−j)")
def strip2_equilibria() -> ClaimResult:
    rows = _strip2_rows()

    def ok(j, d, h):
        t3, t4 = f_roots(j, h)
        lo, up = lower_equilibrium(d), -math.asin(d)
        if not up > t4 + ANGLE_TOL:
            return False
        if h >= h_curve(j, d):
            return t3 - ANGLE_TOL <= lo <= t4 + ANGLE_TOL
        return lo < t3 - ANGLE_TOL if d < math.sqrt(2 - j) else lo > t4 + ANGLE_TOL

    return tally(rows, failures(ok, rows), "orderings of θ°₁,₂ and the roots θ3 < θ4 of f")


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


@CLAIMS.claim("§3 2°б–2°д", "2°б: θ_h2 < θ*₂ < θ3, θ*₂ < θ°₁ < θ3; 2°в: θ3 < θ*₂ < θ4, θ3 < θ°₁ < θ4; "
              "2°г: θ*₂ > θ4 and θ°₁ > θ*₂; 2°д: θ*₂ > θ4")
def strip2_sectors() -> ClaimResult:
    rows = _sector_rows()
    bad = []
    for j, d, h, sector in rows:
        t3, t4 = f_roots(j, h)
        th2 = -math.acos(-h / j)
        _, c2 = phi_roots(j, d, h)
        lo = lower_equilibrium(d) if d < 1 else math.nan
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


@CLAIMS.claim("§3 2°в", "as δ grows from δ₁ to δ₂, θ*₂ moves monotonically from θ3 to θ4")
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


@CLAIMS.claim("§3 1°в, 1°г", "strip 1°: at δ = √(j² − h²) θ*₁ = θ*₂ = θ_h2; for larger δ "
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


@CLAIMS.claim("§3 3°а", "strip 3°, δ = 0: θ*₁ = −2π − θ*₂, θ*₂ = −arccos(−j/h), θ1 < θ*₁ < θ*₂ < θ4 "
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


@CLAIMS.claim("§3 (3.7)", "for j < 2, h(δ) = (j − δ²)/√(1 − δ²) has its minimum at δ = √(2 − j), "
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


@CLAIMS.claim("§3 (3.6)", "r < j: R_z > 0 ⇔ (f − θ'²)(h + j cos θ) > 0; r ≥ j: the opposite inside "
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
