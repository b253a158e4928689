"""§5 of Bolotnik & Kumakshev (1997), the conclusions: which knee bend and which l2 give more force.

κ ≥ 1 ⇒ F* does not increase with l2 at any foot position; the maximum over the reach is larger
for γ = −1; the foot interval where γ = −1 gives more is shorter than the one where γ = +1 does;
a forward foot (x > 0) gets more with γ = +1; finiteness: finite for a bent knee and at +x*, at
−x* finite iff μh < √((l1+l2)² − h²) = x* (the divergence of §3 3°).
"""

from __future__ import annotations

import numpy as np

from legval.experiments.common.ledger import ClaimResult, Ledger, Verdict, verdict
from legval.experiments.leg.cases import l2_range, leg
from legval.experiments.leg.claims.oracles import (
    N_GRID,
    N_RANDOM,
    PAPER,
    SEED,
    both,
    growth,
    info,
    paper_legs,
    random_legs,
)
from legval.theory.static_atlas import END_GAP, ON_BOUND_RTOL, curve, reach_grid
from legval.theory.static_force import LegParams

CLAIMS = Ledger(f"{PAPER}, §5")


def _l2_pairs(kappa: str, seed: int) -> list[tuple[LegParams, LegParams]]:
    """Pairs of random legs differing only in l2 (l2 < l2'), both in (4.5) and both of ``kappa``."""
    out = []
    for p in random_legs(N_RANDOM, kappa, seed):
        lo = l2_range(p.h)[0] + 0.005
        l2b = min(p.h - 1e-4, p.l2 + 0.3 * (p.h - lo))
        q = p.replace(l2=l2b, a2=l2b / 2)
        if q.l2 > p.l2 and (q.kappa >= 1) == (p.kappa >= 1):
            out.append((p, q))
    return out


@CLAIMS.claim("§5 κ ≥ 1 ⇒ l2", "«Если κ ≥ 1, то при любых положениях стопы максимальная сила, развиваемая "
                               "ногой, не возрастает с увеличением длины второго звена»")
def kappa_ge1_nonincreasing() -> ClaimResult:
    pairs = _l2_pairs("ge1", SEED + 5)
    worst = None
    n = 0
    for p, q in pairs:
        xs = min(p.x_star, q.x_star) * (1 - END_GAP)
        x = np.linspace(-xs, xs, N_GRID)
        for g in (1, -1):
            Fp, Fq = curve(p, x, g), curve(q, x, g)
            ok = np.isfinite(Fp) & np.isfinite(Fq)
            excess = np.where(ok, (Fq - Fp) / np.where(ok, Fp, 1.0), -np.inf)
            i = int(np.argmax(excess))
            n += int(ok.sum())
            if worst is None or excess[i] > worst["rel_excess"]:
                worst = {"leg": info(p), "l2_longer": q.l2, "gamma": g, "x": float(x[i]),
                         "F_short": float(Fp[i]), "F_long": float(Fq[i]), "rel_excess": float(excess[i])}
    ok = worst["rel_excess"] <= ON_BOUND_RTOL
    return verdict(ok, f"{len(pairs)} random leg pairs (kappa >= 1 for both, l2 < l2'), both gamma, {n} "
                       "feet: "
                   f"max (F*(l2') - F*(l2))/F*(l2) = {worst['rel_excess']:.3e} at x = {worst['x']:.4f} m "
                   f"(gamma={worst['gamma']}, l2 = {worst['leg']['l2']:.4f} -> {worst['l2_longer']:.4f} m, "
                   f"h = {worst['leg']['h']:.4f} m, mu = {worst['leg']['mu']:.3f}, M2⁰ = "
                   f"{worst['leg']['M2max']:.3f} N·m: {worst['F_short']:.4f} -> {worst['F_long']:.4f} N)",
                   worst=worst)


def _sup(p: LegParams, gamma: int) -> float:
    """sup over the reach of F*(x), including the limits at ±x* (N)."""
    return float(np.max(curve(p, reach_grid(p, N_GRID), gamma)))


@CLAIMS.claim("§5 max γ = −1", "«Максимальное (по всем допустимым положениям стопы) значение силы больше, "
                               "если "
                               "нога согнута в колене в направлении, противоположном направлению движения "
                               "(γ = −1)»")
def max_larger_gamma_minus() -> ClaimResult:
    legs = [p for p in random_legs(2 * N_RANDOM, seed=SEED + 51) if p.mu * p.h < p.x_star]
    legs += [p for p in paper_legs(10.0) + paper_legs(30.0) if p.mu * p.h < p.x_star]
    rows = [{"leg": info(p), "sup_plus": _sup(p, 1), "sup_minus": _sup(p, -1)} for p in legs]
    bad = [r for r in rows if not r["sup_minus"] > r["sup_plus"] * (1 + ON_BOUND_RTOL)]
    tie = [r for r in bad if abs(r["sup_minus"] / r["sup_plus"] - 1) <= 1e-6]
    ratio = [r["sup_minus"] / r["sup_plus"] for r in rows]
    summary = (f"sup_x F*(gamma=-1)/sup_x F*(gamma=+1) on {len(rows)} legs with finite sup (mu h < x*; "
               f"both infinite otherwise) in [{min(ratio):.4f}, {max(ratio):.4f}]; {len(bad)} legs where "
               f"gamma=-1 is not larger ({len(tie)} of them ties, both maxima on (3.12) at -x*)")
    if bad and len(tie) == len(bad):
        return ClaimResult(Verdict.QUALIFIED, summary + ": larger or equal", {"rows": rows, "ties": tie[:3]})
    return verdict(not bad, summary, counterexamples=bad[:3], ratio_range=[min(ratio), max(ratio)])


def _compare_gamma(p: LegParams) -> tuple[float, float, np.ndarray, np.ndarray]:
    x = reach_grid(p, N_GRID)
    Fp, Fm = curve(p, x, 1), curve(p, x, -1)
    minus = float(np.mean(Fm > Fp * (1 + ON_BOUND_RTOL)))
    plus = float(np.mean(Fp > Fm * (1 + ON_BOUND_RTOL)))
    return minus, plus, x, Fp - Fm


@CLAIMS.claim("§5 intervals γ", "«интервал значений координаты стопы, на котором сила больше при γ = −1, "
                                "чем при "
                                "γ = 1, меньше интервала, на котором выполняется обратное соотношение»")
def interval_gamma_minus_shorter() -> ClaimResult:
    legs = random_legs(N_RANDOM, seed=SEED + 52) + paper_legs(10.0) + paper_legs(30.0)
    rows = []
    for p in legs:
        fm, fp, _, _ = _compare_gamma(p)
        rows.append({"leg": info(p), "frac_minus_larger": fm, "frac_plus_larger": fp})
    bad = [r for r in rows if not r["frac_minus_larger"] < r["frac_plus_larger"]]
    return verdict(not bad, f"fraction of [-x*, x*] where gamma=-1 gives more: median "
                   f"{np.median([r['frac_minus_larger'] for r in rows]):.3f} vs gamma=+1 "
                   f"{np.median([r['frac_plus_larger'] for r in rows]):.3f}; {len(bad)}/{len(rows)} legs "
                   "where "
                   "the gamma=-1 interval is not shorter", counterexamples=bad[:3])


@CLAIMS.claim("§5 x > 0 ⇒ γ = +1", "«если стопа выставлена вперед ..., то большее значение силы "
                                   "достигается при γ = 1»")
def forward_gamma_plus_larger() -> ClaimResult:
    legs = random_legs(N_RANDOM, seed=SEED + 53) + paper_legs(10.0) + paper_legs(30.0)
    worst = None
    for p in legs:
        x = reach_grid(p, N_GRID)
        x = x[x > 0]
        Fp, Fm = curve(p, x, 1), curve(p, x, -1)
        rel = (Fm - Fp) / Fp
        i = int(np.argmax(rel))
        if worst is None or rel[i] > worst["rel"]:
            worst = {"leg": info(p), "x": float(x[i]), "F_plus": float(Fp[i]), "F_minus": float(Fm[i]),
                     "rel": float(rel[i])}
    strict = worst["rel"] < -ON_BOUND_RTOL
    ok = worst["rel"] <= ON_BOUND_RTOL
    summary = (f"{len(legs)} legs, x in (0, x*): max (F*(-1) - F*(+1))/F*(+1) = {worst['rel']:.3e} at x = "
               f"{worst['x']:.4f} m (leg {({k: round(v, 4) for k, v in worst['leg'].items()})})")
    if ok and not strict:
        return ClaimResult(Verdict.QUALIFIED, summary + ": gamma=+1 gives at least as much; equal where "
                                                        "both lie "
                           "on (3.12) (kappa >= 1 near x*)", {"worst": worst})
    return verdict(ok, summary, worst=worst)


@CLAIMS.claim("§5 finiteness", "«Если нога не распрямлена, сила конечна ... Если нога распрямлена при "
                               "максимальном "
                               "выставлении стопы вперед, сила также конечна. При распрямлении с "
                               "выставлением назад сила "
                               "конечна, если μh < √((l1+l2)² − h²); если μh ≥ ..., то стремится к "
                               "бесконечности»")
def finiteness_conditions() -> ClaimResult:
    legs = random_legs(2 * N_RANDOM, seed=SEED + 54)
    edge = leg(0.17, 0.24, 1.0, 10.0)
    legs.append(edge.replace(mu=edge.x_star / edge.h))  # μh = x* exactly
    wrong = []
    for p, g in both(legs):
        interior = curve(p, reach_grid(p, N_GRID, 1e-6), g)
        _, s_fwd = growth(p, g, p.x_star, -1)
        _, s_bwd = growth(p, g, -p.x_star, +1)
        expect_div = p.mu * p.h >= p.x_star
        if not (np.all(np.isfinite(interior)) and s_fwd > -0.1 and (s_bwd < -0.4) == expect_div):
            wrong.append({"leg": info(p), "gamma": g, "slope_forward": s_fwd, "slope_backward": s_bwd})
    return verdict(not wrong, f"{len(legs)} legs (incl. mu h = x* exactly) x both gamma: finite inside, "
                              "finite "
                   "limit at +x*, at -x* finite iff mu h < x* (divergence = d ln F*/d ln(x*-|x|) < -0.4; "
                   "measured -1/2)", counterexamples=wrong[:3])
