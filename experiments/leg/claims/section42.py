"""§4.2 of Bolotnik & Kumakshev (1997): γ = +1, κ ≥ 1 (Fig. 4).

F*(x*) = M1⁰μ/(μh + x*) on the bound (3.12) (x_* of the text read as x*); F* following (3.12)
from −x* up to x3 < −μh when μh < x*; x3 increasing as l2 decreases; x2 moving left to 0 and x3
right as M2⁰ grows; the sensitivity of F*(x, l2) to l2 growing with h.
"""

from __future__ import annotations

import numpy as np

from legval.experiments.common.ledger import ClaimResult, Ledger, Verdict, verdict
from legval.experiments.leg.cases import MU_GRID, leg
from legval.experiments.leg.claims.oracles import (
    LIMIT_RTOL,
    PAPER,
    SEED,
    check_sweeps,
    cps,
    end_ratio,
    failures,
    info,
    legs_ge1,
    m2_crit,
    panels,
    paper_legs,
)
from legval.theory.static_atlas import family
from legval.theory.static_force import LegParams

CLAIMS = Ledger(f"{PAPER}, §4.2")


def _ends_on_bound(gamma: int, seed: int) -> tuple[list, int]:
    legs = legs_ge1(seed)
    fails = []
    for p in legs:
        for s in ((1, -1) if p.mu * p.h < p.x_star else (1,)):
            r = end_ratio(p, gamma, s)
            if abs(r - 1) >= LIMIT_RTOL:
                fails.append({"leg": info(p), "side": s, "ratio": r})
    return fails, len(legs)


@CLAIMS.claim("§4.2 F*(x*)", "«в случае 4.2 имеет место равенство F*(x*) = M1⁰μ/(μh + x_*)» — read x* for "
                             "x_* (OCR; x_* of (3.14) does not exist under (4.3))")
def forward_end_on_bound_42() -> ClaimResult:
    fails, n = _ends_on_bound(1, SEED + 42)
    fwd = [f for f in fails if f["side"] == 1]
    return verdict(not fwd, f"F*(x*) = M1⁰mu/(mu h + x*) to {LIMIT_RTOL:g} on all {n} legs (Fig. 4 grid + "
                   "random kappa >= 1), gamma = 1; with x_* as printed the formula is undefined "
                   "(|l1-l2| < h for every leg of (4.3))", counterexample=fwd[:1])


@CLAIMS.claim("§4.2 x3", "«Если μh < x*, то ... F*(−x*) = M1⁰μ/(x* − μh). При возрастании x от −x* график "
                         "F*(x) следует кривой (3.12) до некоторой точки x = x3(l2) < −μh, а затем сходит с "
                         "этой кривой»")
def follows_bound_to_x3() -> ClaimResult:
    legs = [p for p in legs_ge1(SEED + 43) if p.mu * p.h < p.x_star]

    def bad(p: LegParams) -> dict:
        c = cps(p, 1)
        back = [i for i in c.intervals if i.hi < -p.mu * p.h]
        if not (c.touches_at(-1) and c.x3 < -p.mu * p.h and len(back) == 1):
            return {"leg": info(p), "intervals": [[i.lo, i.hi] for i in c.intervals]}
        return {}

    fail = failures(legs, bad)
    return verdict(not fail, f"on {len(legs) - len(fail)}/{len(legs)} legs with mu h < x* (Fig. 4 grid + "
                             "random kappa >= 1): "
                   "F* = (3.12) on [-x*, x3], x3 < -mu h, below it on (x3, -mu h)", counterexample=fail)


@CLAIMS.claim("§4.2 x3 vs l2", "«Значение x3(l2) возрастает с уменьшением l2»")
def x3_vs_l2() -> ClaimResult:
    rows = []
    for h, mu, l2s in panels():
        legs = [leg(v, h, mu, 30.0) for v in l2s]
        legs = [p for p in legs if p.mu * p.h < p.x_star]
        if len(legs) >= 2:
            rows.append({"h": h, "mu": mu, "l2": [p.l2 for p in legs],
                         "x3": [cps(p, 1).x3 for p in legs]})
    ok = all(None not in r["x3"] and np.all(np.diff(r["x3"]) < 0) for r in rows)
    return verdict(ok, f"x3 strictly decreasing in l2 on all {len(rows)} Fig. 4 panels with >= 2 curves "
                       "having "
                   "mu h < x*: " + "; ".join(f"h={r['h']}, mu={r['mu']}: "
                                             + ", ".join(f"{v:.4f}" for v in r["x3"] if v is not None)
                                             for r in rows), rows=rows)


@CLAIMS.claim("§4.2 x2, x3 vs M2⁰", "«при увеличении M2⁰ точка x2(l2) ... смещается влево, достигая значения "
                                    "x = 0 при некотором M2⁰ ... точка x3(l2) смещается вправо ... при "
                                    "достаточно "
                                    "больших M2⁰ равенство F*(x) = M1⁰μ/(μh + x) имеет место для всех x ≥ 0»")
def x2_x3_move_with_m2() -> ClaimResult:
    legs = paper_legs(30.0)
    u = np.geomspace(1.0, 40.0, 8)
    ok, ev = check_sweeps(legs, 1, u, {"x2": -1, "x3": 1})
    zero = [float(cps(p.replace(M2max=u[-1] * m2_crit(p.l2)), 1).x2) for p in legs]
    reach0 = max(abs(z) for z in zero) < 1e-8
    return verdict(ok and reach0, f"M2⁰ = (1..40) M1⁰l2/(l1+l2) on the {len(legs)} Fig. 4 grid legs: x2 "
                   f"non-increasing, x3 non-decreasing ({'yes' if ok else 'NO'}); at 40x: max |x2| = "
                   f"{max(abs(z) for z in zero):.1e} m, i.e. F* = (3.12) on all of [0, x*]",
                   x2_at_largest=zero, **ev)


def _sensitivity(h: float, mu: float, M2: float, l2s: list[float]) -> tuple[float, float]:
    """(median, mean) over the common reach of the l2-spread (max − min)/min of F*(x, l2), γ = 1."""
    xs = min(leg(v, h, mu, M2).x_star for v in l2s) * (1 - 1e-6)
    x = np.linspace(-xs, xs, 801)
    F = family(leg(l2s[0], h, mu, M2), l2s, x, 1)
    spread = (F.max(axis=0) - F.min(axis=0)) / F.min(axis=0)
    return float(np.median(spread)), float(np.mean(spread))


@CLAIMS.claim("§4.2 sensitivity vs h", "«в случае γ = 1 с увеличением h (при фиксированных μ и M2⁰) "
                                       "возрастает "
                                       "чувствительность силы F*(x, l2) к изменению длины l2» — "
                                       "sensitivity = "
                                       "median (and mean) over x of the relative l2-spread (max−min)/min "
                                       "of F*")
def sensitivity_grows_with_h() -> ClaimResult:
    hs = np.linspace(0.2, 0.29, 6)  # l1 + l2 > h (4.2) for l2 = 0.15 m
    l2s = [0.15, 0.17, 0.19]  # obey (4.5) for every h here
    rows = []
    for M2 in (10.0, 30.0):
        for mu in MU_GRID:
            s = [_sensitivity(float(h), mu, M2, l2s) for h in hs]
            rows.append({"M2max": M2, "mu": mu, "median": [a for a, _ in s], "mean": [b for _, b in s]})
    up = {k: [bool(np.all(np.diff(r[k]) > 0)) for r in rows] for k in ("median", "mean")}
    both_fail = [r for r, a, b in zip(rows, up["median"], up["mean"], strict=True) if not a and not b]
    one_fail = [r for r, a, b in zip(rows, up["median"], up["mean"], strict=True) if a != b]
    summary = (f"h = {np.round(hs, 3).tolist()} m, l2 in {{0.15, 0.17, 0.19}} m; median spread: "
               + "; ".join(f"M2⁰={r['M2max']:g}, mu={r['mu']}: " + ", ".join(f"{v:.3f}" for v in r["median"])
                           for r in rows)
               + f" — increasing in h for {sum(up['median'])}/{len(rows)} (median) and {sum(up['mean'])}/"
                 f"{len(rows)} (mean) of the (M2⁰, mu) pairs")
    if not both_fail and one_fail:
        return ClaimResult(Verdict.QUALIFIED, summary + " (depends on the measure)", {"rows": rows})
    return verdict(not both_fail, summary, rows=rows, not_increasing_by_both=both_fail)
