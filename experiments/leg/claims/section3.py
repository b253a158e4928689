"""§3 of Bolotnik & Kumakshev (1997), items 1°–4°: where the maximal friction force F* is finite.

1° F* finite for every forward foot 0 < x ≤ x*; 2° finite also on −x* ≤ x < 0 when μh < x* (and
the folded leg outside (4.3) whose second singular end x = −x_* of (3.14) breaks it); 3° F* → ∞
as x → −x* + 0 when μh ≥ x*, with the printed growth law (3.22) against the measured
(x* − |x|)^(−1/2); 4° F* on the bound (3.12) at ±x* when κ ≥ 1, and the limit (3.21) (κ times
the bound) for κ < 1.
"""

from __future__ import annotations

import numpy as np

from legval.experiments.common.ledger import ClaimResult, Ledger, Verdict, verdict
from legval.experiments.leg.cases import L1, M1MAX
from legval.experiments.leg.claims.oracles import (
    LIMIT_RTOL,
    N_GRID,
    N_RANDOM,
    PAPER,
    SEED,
    both,
    cps,
    end_ratio,
    growth,
    info,
    random_legs,
)
from legval.theory.static_atlas import curve, reach_grid
from legval.theory.static_force import LegParams, friction_bound, max_friction

CLAIMS = Ledger(f"{PAPER}, §3")


@CLAIMS.claim("§3 1°", "«Для всех 0 < x ≤ x* ... сила F* конечна, независимо от коэффициента трения "
                       "и расстояния h»: F* is finite for every forward foot position 0 < x ≤ x*")
def finite_forward() -> ClaimResult:
    legs = random_legs(N_RANDOM)
    worst, n = 0.0, 0
    for p, g in both(legs):
        x = reach_grid(p, N_GRID)
        x = x[x > 0]
        F = curve(p, x, g)
        if not np.all(np.isfinite(F)):
            return verdict(False, "F* not finite", counterexample={"leg": info(p), "gamma": g})
        worst = max(worst, float(np.max(F / friction_bound(p, x))))
        n += x.size
    return verdict(worst <= 1 + 1e-9,
                   f"finite at all {n} feet x in (0, x*(1-1e-10)] of {len(legs)} random legs x both "
                   f"gamma (mu 0.05..2, h 0.16..0.32 m); max F*/(3.12) = {worst:.6f} <= 1, so "
                   "F* <= M1⁰/h there; x = x* itself is the straight knee, F* is its finite limit",
                   feet=n, max_ratio_to_bound=worst)


@CLAIMS.claim("§3 2°", "«Если μh < x*, то сила F* конечна также и для всех −x* ≤ x < 0»")
def finite_backward() -> ClaimResult:
    legs = [p for p in random_legs(2 * N_RANDOM, seed=SEED + 2) if p.mu * p.h < p.x_star]
    for p, g in both(legs):
        x = reach_grid(p, N_GRID)
        F = curve(p, x[x < 0], g)
        _, slope = growth(p, g, -p.x_star, +1)
        if not np.all(np.isfinite(F)) or slope < -0.1:
            return verdict(False, "F* unbounded at x < 0", counterexample={"leg": info(p), "gamma": g,
                                                                           "slope": slope})
    # outside (4.3): a leg whose folded foot reaches the plane (|l1 − l2| > h) has a second
    # singular end x = −x_* of (3.14)
    fold = LegParams.uniform_rods(L1, 0.45, 0.0, 0.0, mu=1.5, h=0.2, M1max=M1MAX, M2max=20.0)
    F_fold, s_fold = growth(fold, 1, -fold.x_sub, -1)
    diverges = s_fold < -0.4
    summary = (f"finite on x in [-x*, 0) (grid + limit x -> -x*) for all {len(legs)} random legs with "
               "mu h < x* of the paper's domain (4.3), both gamma")
    if diverges:
        return ClaimResult(
            Verdict.QUALIFIED,
            summary + f"; but not for legs with |l1-l2| > h (excluded by (4.3)): l1=0.15, l2=0.45, "
            f"h=0.2, mu=1.5 has mu h=0.3 < x*={fold.x_star:.3f} m yet F* -> inf at x -> -x_*="
            f"{-fold.x_sub:.4f} m (F*={F_fold:.3g} N at 1e-10 relative, d ln F/d ln d = {s_fold:.3f})",
            {"legs": len(legs), "folded_counterexample": {"l1": 0.15, "l2": 0.45, "h": 0.2, "mu": 1.5,
                                                          "x_sub": fold.x_sub, "F": F_fold,
                                                          "slope": s_fold}})
    return verdict(True, summary, legs=len(legs))


def _divergent_legs(n: int) -> list[LegParams]:
    """Random legs with μh ≥ x* (μ raised to 1.3 x*/h where needed)."""
    return [p if p.mu * p.h >= p.x_star else p.replace(mu=1.3 * p.x_star / p.h)
            for p in random_legs(n, seed=SEED + 3)]


@CLAIMS.claim("§3 3°", "«Если μh ≥ x*, то сила F* стремится к бесконечности ... при x → −x* + 0 при "
                       "любых M1⁰ и M2⁰»")
def diverges_backward() -> ClaimResult:
    legs = _divergent_legs(N_RANDOM)
    slopes = []
    for p, g in both(legs):
        F, s = growth(p, g, -p.x_star, +1)
        slopes.append(s)
        if not s < -0.4:
            return verdict(False, "F* stays finite", counterexample={"leg": info(p), "gamma": g,
                                                                     "F": F, "slope": s})
    return verdict(True, f"F* -> inf as x -> -x*+0 on all {len(legs)} random legs with mu h >= x* "
                   f"(both gamma, M2⁰/M1⁰ from 0.02 to 2.4): d ln F*/d ln(x*-|x|) in "
                   f"[{min(slopes):.4f}, {max(slopes):.4f}]", slopes=slopes)


@CLAIMS.claim("§3 3° (3.22)", "«F* = x*/(2 l1 l2 (x* − |x|)) (M1⁰ l2/(l1+l2) + M2⁰) + O(1/√(x*−|x|)), "
                              "M1 = −M1⁰, M2 = M2⁰» as x → −x* + 0, μh ≥ x*")
def law_3_22() -> ClaimResult:
    legs = _divergent_legs(N_RANDOM // 2)
    rows = []
    for p, g in both(legs):
        d = p.x_star * 1e-10
        F, slope = growth(p, g, -p.x_star, +1)
        c = M1MAX * p.l2 / (L1 + p.l2) + p.M2max
        printed = p.x_star / (2 * L1 * p.l2 * d) * c
        root = p.x_star / np.sqrt(2 * L1 * p.l2 * p.x_star * d) * c
        o = max_friction(p, np.array([-p.x_star + d]), g)
        rows.append({"leg": info(p), "gamma": g, "slope": slope, "F_over_printed": F / printed,
                     "F_over_sqrt_law": F / root, "M1": float(o.M1[0]), "M2": float(o.M2[0])})
    sl = [r["slope"] for r in rows]
    ratio = [r["F_over_sqrt_law"] for r in rows]
    torques = {g: sorted({(round(r["M1"] / M1MAX), round(r["M2"] / r["leg"]["M2max"])) for r in rows
                          if r["gamma"] == g}) for g in (1, -1)}
    ok = all(abs(r["F_over_printed"] - 1) < 0.1 for r in rows)
    return verdict(ok, f"F* grows like (x*-|x|)^s with s in [{min(sl):.4f}, {max(sl):.4f}], not s = -1: "
                   f"F*/(3.22 printed) ~ {np.median([r['F_over_printed'] for r in rows]):.2e} at "
                   f"x*-|x| = 1e-10 x*; F* / [x*/sqrt(2 l1 l2 x*(x*-|x|)) (M1⁰l2/(l1+l2)+M2⁰)] in "
                   f"[{min(ratio):.6f}, {max(ratio):.6f}]; torques (M1/M1⁰, M2/M2⁰) = {torques[1]} "
                   f"for gamma=+1 but {torques[-1]} for gamma=-1", rows=rows)


@CLAIMS.claim("§3 4°", "«Если M1⁰ l2 ≤ M2⁰(l1 + l2), то при x = x* и при x = −x* в случае μh < x* сила "
                       "F* достигает верхней границы (3.12)»")
def reaches_bound_at_ends() -> ClaimResult:
    legs = random_legs(N_RANDOM, "ge1", SEED + 4)
    fails = []
    dev = 0.0
    for p, g in both(legs):
        sides = (1, -1) if p.mu * p.h < p.x_star else (1,)
        for s in sides:
            r = end_ratio(p, g, s)
            dev = max(dev, abs(r - 1))
            if not (cps(p, g).touches_at(s) and abs(r - 1) < LIMIT_RTOL):
                fails.append({"leg": info(p), "gamma": g, "side": s, "ratio": r})
    # oracle (3.21): for kappa < 1 the limit is kappa times the bound — the converse of 4°
    lt = [abs(end_ratio(p, g, 1) - p.kappa) for p, g in both(random_legs(N_RANDOM // 2, "lt1"))]
    return verdict(not fails and max(lt) < LIMIT_RTOL,
                   f"kappa >= 1: F*(±x*) = (3.12) on all {len(legs)} random legs x both gamma (max "
                   f"|F*/bound - 1| = {dev:.1e}); converse check, kappa < 1: F*(x*)/bound = kappa to "
                   f"{max(lt):.1e} (the limit (3.21))", failures=fails[:3], kappa_lt1_max_dev=max(lt))
