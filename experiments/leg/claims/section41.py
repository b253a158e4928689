"""§4.1 of Bolotnik & Kumakshev (1997): γ = +1, κ < 1 (Fig. 3 and Fig. 2).

F*(x*) below the bound (3.12) (it equals κ times it, (3.21)); F* rising from x* to the touch
point x1 ≥ 0; x1, x2 moving with M2⁰ and x1 → x* as M2⁰ → M1⁰l2/(l1+l2); no touch with (3.12)
at x < −μh; F*(−x*) → M1⁰μ/|μh − x*|; the local max–min pair left of x1 and its merging as μ
and h grow; the point x̃ left of which F* decreases in l2; F*(x, l2) increasing in l2 on
∩[x1, x*] (Fig. 2) and the panels where the l2-trend changes with x.
"""

from __future__ import annotations

import numpy as np

from legval.experiments.common.ledger import ClaimResult, Ledger, verdict
from legval.experiments.leg.cases import L1, L2_ATLAS, leg
from legval.experiments.leg.claims.oracles import (
    LIMIT_RTOL,
    N_RANDOM,
    PAPER,
    SEED,
    check_sweeps,
    cps,
    end_ratio,
    failures,
    info,
    m2_crit,
    monotone_seq,
    panels,
    paper_legs,
    random_legs,
)
from legval.theory.static_atlas import END_GAP, curve, family, l2_trend, local_extrema, x_tilde
from legval.theory.static_force import LegParams

CLAIMS = Ledger(f"{PAPER}, §4.1")


def _legs_41() -> list[LegParams]:
    return paper_legs(10.0) + random_legs(N_RANDOM, "lt1", SEED + 41)


@CLAIMS.claim("§4.1 F*(x*)", "«При x = x* имеем F*(x*) < M1⁰μ/(x* + μh)» (γ = 1, κ < 1)")
def below_at_forward_end() -> ClaimResult:
    legs = _legs_41()
    r = np.array([end_ratio(p, 1, 1) for p in legs])
    k = np.array([p.kappa for p in legs])
    return verdict(bool(np.all(r < 1 - LIMIT_RTOL)),
                   f"F*(x*)/(3.12) in [{r.min():.4f}, {r.max():.4f}] < 1 on {len(legs)} legs (Fig. 3 "
                   f"grid + random kappa < 1); it equals kappa to {np.max(np.abs(r - k)):.1e}",
                   ratio=r.tolist(), kappa=k.tolist())


@CLAIMS.claim("§4.1 x1", "«Функция F*(x), начиная от точки x*, монотонно возрастает с уменьшением x и при "
                         "некотором значении x1 ≥ 0 достигает верхней границы (3.12)»")
def rises_to_x1() -> ClaimResult:
    legs = _legs_41()
    x1s, layers = [], []

    def bad(p: LegParams) -> dict:
        c = cps(p, 1)
        if c.x1 is None:
            return {"leg": info(p), "why": "F* never reaches (3.12) at x >= 0",
                    "intervals": [[i.lo, i.hi] for i in c.intervals]}
        x1s.append(c.x1)
        x = np.linspace(c.x1, p.x_star * (1 - END_GAP), 2000)[1:]
        F = curve(p, x, 1)
        up = np.flatnonzero(np.diff(F) >= 0)  # F* not increasing as x decreases
        if up.size:
            layers.append((p.x_star - x[up[0]]) / p.x_star)
            return {"leg": info(p), "why": "F* rises with x next to x*", "x1": c.x1,
                    "from_x": float(x[up[0]]), "rise_N": float(F[-1] - F[up[0]])}
        return {}

    fails = failures(legs, bad)
    never = [f for f in fails if f["why"].startswith("F* never")]
    summary = (f"x1 >= 0 exists on {len(x1s)}/{len(legs)} legs (Fig. 3 grid + random kappa < 1; x1 from "
               f"{min(x1s, default=np.nan):.4f} to {max(x1s, default=np.nan):.4f} m, x1 = 0 being the "
               f"single-point touch F* = M1⁰/h); F* decreasing in x on (x1, x*) on "
               f"{len(legs) - len(fails)} legs")
    if fails and not never:
        big = max(fails, key=lambda f: f["rise_N"])
        summary += (f"; on {len(fails)} legs (all with mu >= {min(f['leg']['mu'] for f in fails):.2f}) F* "
                    "has a "
                    f"local minimum next to x* and rises towards x* over up to {max(layers):.1%} of x*, by "
                    "up to "
                    f"{big['rise_N']:.3f} N (leg {big['leg']}, from x = {big['from_x']:.4f} m)")
    return verdict(not fails, summary, x1=x1s, layer_fraction_max=max(layers, default=0.0),
                   counterexamples=sorted(fails, key=lambda f: -f.get("rise_N", 0.0))[:3])


@CLAIMS.claim("§4.1 x1, x2 vs M2⁰", "«При любых h, μ, l2 значение x1 возрастает, а значение x2 уменьшается "
                                    "с ростом M2⁰ ... При M2⁰ → M1⁰l2/(l1+l2) имеем x1 → x*»")
def x1_x2_move_with_m2() -> ClaimResult:
    legs = paper_legs(10.0)
    ok, ev = check_sweeps(legs, 1, np.linspace(0.05, 0.95, 8), {"x1": 1, "x2": -1})
    us = (0.99, 0.9999, 1 - 1e-8)
    gaps = [[float(p.x_star - (cps(p.replace(M2max=u * m2_crit(p.l2)), 1).x1 or np.nan)) / p.x_star
             for u in us] for p in legs]
    worst = int(np.argmax([g[-1] for g in gaps]))
    conv = gaps[worst][-1] < 1e-3
    ev["x_star_minus_x1_over_x_star"] = {"M2_over_crit": us, "per_leg": gaps}
    w = legs[worst]
    return verdict(ok and conv, f"on the {len(legs)} Fig. 3 grid legs, M2⁰ = (0.05..0.95) M1⁰l2/(l1+l2): x1 "
                   f"non-decreasing, x2 non-increasing ({'yes' if ok else 'NO'}); (x* - x1)/x* at M2⁰/crit = "
                   f"{us[0]}, {us[1]}, 1-1e-8: worst leg (l2={w.l2}, h={w.h}, mu={w.mu}, x*={w.x_star:.4f} "
                   "m) "
                   + ", ".join(f"{v:.3g}" for v in gaps[worst])
                   + (" -> 0" if conv else ": x1 does not tend to x* (F* stays below (3.12) on (x1, x*))"),
                   counterexample=None if conv else {"leg": info(w), "gaps": gaps[worst]}, **ev)


@CLAIMS.claim("§4.1 x < −μh", "«при M2⁰ < M1⁰l2/(l1+l2) кривая F*(x) не соприкасается с кривой (3.12) в "
                              "области x < −μh»")
def no_touch_backward() -> ClaimResult:
    legs = _legs_41()
    fail = failures(legs, lambda p: {} if cps(p, 1).backward is None else
                    {"leg": info(p), "interval": [cps(p, 1).backward.lo, cps(p, 1).backward.hi]})
    return verdict(not fail, f"no touch interval in x < -mu h on all {len(legs)} legs (Fig. 3 grid + "
                   "random kappa < 1), gamma = 1", counterexamples=fail[:3])


@CLAIMS.claim("§4.1 F*(−x*) limit", "«Если μh < x*, то F*(−x*) → M1⁰μ/|μh − x*| при M2⁰ → M1⁰l2/(l1+l2)»")
def backward_end_tends_to_bound() -> ClaimResult:
    legs = [p for p in paper_legs(10.0) if p.mu * p.h < p.x_star]
    us = (0.9, 0.99, 0.999, 0.99999)
    rows = [[end_ratio(p.replace(M2max=u * m2_crit(p.l2)), 1, -1) for u in us] for p in legs]
    # 1e-3: the O(d) remainder of the extrapolated limit grows as x* − μh → 0 (down to 8e-4 m here)
    ok = all(1 - r[-1] < 1e-3 and monotone_seq(r, 1, 0.0) for r in rows)
    worst = int(np.argmin([r[-1] for r in rows]))
    return verdict(ok, f"F*(-x*)/bound for M2⁰/crit = {us}: min over {len(legs)} legs "
                   f"{[round(min(r[i] for r in rows), 6) for i in range(len(us))]} -> 1 ((3.21) gives "
                   "M2⁰/crit; "
                   f"worst leg has x* - mu h = {legs[worst].x_star - legs[worst].mu * legs[worst].h:.1e} m)",
                   ratios=rows)


def _extrema_pairs(p: LegParams) -> tuple[float, float] | None:
    """(x of the rightmost local max, F* at the local min left of it) left of x1, or None."""
    c = cps(p, 1)
    hi = c.x1 if c.x1 is not None else p.x_star
    e = local_extrema(p, 1, None, hi - 1e-9, 1000)
    if e.x_max.size == 0 or e.x_min.size == 0:
        return None
    xm = e.x_max[-1]
    left = e.F_min[e.x_min < xm]
    return None if left.size == 0 else (float(xm), float(left[-1]))


def _merge_sweep(legs: list[LegParams], values: np.ndarray, name: str) -> tuple[dict, bool]:
    """Extrema left of x1 along a sweep of μ or h: (row, whether §4.1's description holds)."""
    seq = [_extrema_pairs(p) for p in legs]
    have = [s is not None for s in seq]
    pairs = [s for s in seq if s is not None]
    crit = next((float(v) for v, hv in zip(values, have, strict=True) if not hv), None)
    after = have[have.index(False):] if False in have else []
    row = {"l2": legs[0].l2, "sweep": name, "values": values.tolist(), "critical": crit,
           "x_max": [s[0] for s in pairs], "F_min": [s[1] for s in pairs]}
    good = (have[0] and crit is not None and not any(after)
            and monotone_seq(row["x_max"], -1, 1e-6) and monotone_seq(row["F_min"], 1, 1e-6))
    return row, good


@CLAIMS.claim("§4.1 extrema", "«При "'"небольших"'" μ и h ... F* сначала возрастает, затем, пройдя "
                                                  "(локальный) "
                              "максимум, убывает, и ... пройдя минимум, вновь возрастает. По мере "
                              "увеличения h и "
                              "μ точка максимума смещается влево, а значение F* в точке минимума "
                              "возрастает ... "
                              "минимум и максимум сливаются, и при μ и (или) h, больших этих критических "
                              "значений, "
                              "F* монотонно возрастает с уменьшением x во всей области»")
def extrema_merge() -> ClaimResult:
    mus = np.geomspace(0.1, 4.0, 14)
    rows, fails = [], []
    for l2 in L2_ATLAS:
        sweeps = [([leg(l2, h, float(m), 10.0) for m in mus], mus, f"mu at h={h}") for h in (0.24, 0.28)]
        hs = np.linspace(max(L1, l2) + 0.01, L1 + l2 - 0.01, 8)  # (4.2), (4.3)
        sweeps.append(([leg(l2, float(h), 0.5, 10.0) for h in hs], hs, "h at mu=0.5"))
        for legs, values, name in sweeps:
            row, good = _merge_sweep(legs, values, name)
            rows.append(row)
            if not good:
                fails.append(row)
    msg = "; ".join(f"l2={r['l2']}, {r['sweep']}: critical {r['critical']}" for r in rows)
    return verdict(not fails, f"gamma=1, M2⁰=10 N·m, sweeps of mu (0.1..4, 14 values) and h (8 values over "
                   "(4.2)-(4.3)): a max-min pair left of x1 at the smallest value, max moving left and min "
                   f"value rising, pair gone beyond the critical value: {msg}", rows=rows,
                   counterexamples=fails[:2])


@CLAIMS.claim("§4.1 x̃", "«имеется точка x̃ (зависящая от h, μ и M2⁰), левее которой функция F*(x, l2) "
                         "монотонно "
                        "убывает с ростом l2»")
def x_tilde_exists() -> ClaimResult:
    rows = []
    for h, mu, l2s in panels():
        xt = x_tilde(leg(l2s[0], h, mu, 10.0), l2s, 1)
        xs = min(leg(v, h, mu, 10.0).x_star for v in l2s)
        rows.append({"h": h, "mu": mu, "x_tilde": xt, "x_star_min": xs})
    fig2 = [0.15 + 0.01 * i for i in range(8)]
    rows.append({"h": 0.24, "mu": 0.2, "fig": 2, "x_tilde": x_tilde(leg(0.15, 0.24, 0.2, 8.6), fig2, 1),
                 "x_star_min": leg(0.15, 0.24, 0.2, 8.6).x_star})
    ok = all(r["x_tilde"] is not None and r["x_tilde"] > -r["x_star_min"] for r in rows)
    return verdict(ok, "x~ exists on every Fig. 3 panel and Fig. 2: "
                   + ", ".join(f"(h={r['h']}, mu={r['mu']}): {r['x_tilde']:.4f}" if r["x_tilde"] is not None
                               else f"(h={r['h']}, mu={r['mu']}): none" for r in rows) + " m", rows=rows)


FIG2_L2 = tuple(round(0.15 + 0.01 * i, 10) for i in range(8))


@CLAIMS.claim("§4.1 Fig. 2 l2", "«функция F*(x, l2) монотонно возрастает по l2 при всех x ∈ ∩[x1, x*] "
                                "(см., например, "
                                "фиг. 2)» — on the Fig. 2 family l2 = 0.15 ... 0.22 m")
def fig2_increasing_in_l2() -> ClaimResult:
    legs = [leg(v, 0.24, 0.2, 8.6) for v in FIG2_L2]
    lo, hi = max(cps(p, 1).x1 for p in legs), min(p.x_star for p in legs) * (1 - END_GAP)
    x = np.linspace(lo, hi, 400)[1:-1]
    F = family(legs[0], FIG2_L2, x, 1)
    d = np.diff(F, axis=0)
    steps_down = [(FIG2_L2[i], FIG2_L2[i + 1]) for i in range(d.shape[0]) if np.any(d[i] <= 0)]
    j = x.size // 2
    return verdict(not steps_down, f"on the intersection [{lo:.4f}, {hi:.4f}] m of [x1, x*] over the 8 "
                                   "curves, "
                   f"F* increases with l2 except for the steps {steps_down}; e.g. x = {x[j]:.4f} m: F* = "
                   + ", ".join(f"{v:.3f}" for v in F[:, j]) + " N for l2 = 0.15 ... 0.22 m",
                   steps_not_increasing=steps_down, x=float(x[j]), F=F[:, j].tolist())


def _trend_on_forward_intersection(l2s: list[float], h: float, mu: float, M2: float) -> np.ndarray:
    """l2-trend of F* on ∩_l2 [x1(l2), x*(l2)] (γ = 1), excluding the ends."""
    legs = [leg(v, h, mu, M2) for v in l2s]
    x1 = [cps(p, 1).x1 for p in legs]
    if any(v is None for v in x1):
        return np.array([], dtype=int)
    lo, hi = max(x1), min(p.x_star for p in legs) * (1 - END_GAP)
    if hi <= lo:
        return np.array([], dtype=int)
    x = np.linspace(lo, hi, 400)[1:-1]
    return l2_trend(family(legs[0], l2s, x, 1))


@CLAIMS.claim("§4.1 l2 on [x1, x*]", "«при некоторых h и μ функция F*(x, l2) монотонно возрастает по l2 "
                                     "при всех "
                                     "x ∈ ∩[x1, x*] ... существуют и такие значения h и μ, при которых "
                                     "характер "
                                     "функции F*(x, l2) по l2 зависит от x» (existence of both, Fig. 3 "
                                     "panels)")
def l2_on_forward_interval() -> ClaimResult:
    up, mixed = [], []
    for h, mu, l2s in panels():
        t = _trend_on_forward_intersection(l2s, h, mu, 10.0)
        if t.size and np.all(t == 1):
            up.append((h, mu))
        elif np.unique(t).size > 1:
            mixed.append({"h": h, "mu": mu, "trend_counts": {int(k): int(n) for k, n in
                                                             zip(*np.unique(t, return_counts=True),
                                                                 strict=True)}})
    return verdict(bool(up) and bool(mixed), "Fig. 3 panels (gamma=1, M2⁰=10): F* strictly increasing in "
                                             "l2 on "
                   f"all of the intersection of [x1, x*] for (h, mu) = {up}; the l2-trend (+1 up, -1 down, 0 "
                   f"neither) changes with x for {[(m['h'], m['mu']) for m in mixed]}",
                   increasing=up, mixed=mixed)
