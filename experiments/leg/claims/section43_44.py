"""§4.3–§4.4 of Bolotnik & Kumakshev (1997): γ = −1 (Figs. 5 and 6).

§4.3, κ < 1: the vertical asymptote at −x* when μh > x* (x_* of (3.14) read as x*, and the
literal reading off (4.3)); F* below (3.12) everywhere then; F* weakly dependent on x for x > 0;
F*(x, l2) decreasing in l2; for μh < x* the touch interval [x⁽¹⁾, x⁽²⁾] ⊂ (−x*, −μh) and how x⁽¹⁾,
x⁽²⁾ move with M2⁰ and l2. §4.4, κ ≥ 1: [x⁽³⁾, x*] and [−x*, x⁽²⁾] on (3.12), x⁽³⁾ moving left to 0
and x⁽²⁾ right as M2⁰ grows.
"""

from __future__ import annotations

import numpy as np

from legval.experiments.common.ledger import ClaimResult, Ledger, Verdict, verdict
from legval.experiments.leg.cases import L1, M1MAX, leg
from legval.experiments.leg.claims.oracles import (
    N_GRID,
    N_RANDOM,
    PAPER,
    SEED,
    check_sweeps,
    cps,
    failures,
    growth,
    info,
    legs_ge1,
    m2_crit,
    panels,
    paper_legs,
    random_legs,
    strictly_monotone,
)
from legval.theory.static_atlas import END_GAP, curve, family, l2_trend, reach_grid
from legval.theory.static_force import LegParams, friction_bound

CLAIMS = Ledger(f"{PAPER}, §4.3–§4.4")


def _legs_43() -> list[LegParams]:
    return paper_legs(10.0) + random_legs(N_RANDOM, "lt1", SEED + 430)


@CLAIMS.claim("§4.3 asymptote", "«Если μh > x_*, то кривая F*(x) имеет вертикальную асимптоту x = −x_*» (γ "
                                "= −1)")
def asymptote_43() -> ClaimResult:
    legs = [p for p in _legs_43() if p.mu * p.h > p.x_star]
    slopes = [growth(p, -1, -p.x_star, +1)[1] for p in legs]
    no_sub = all(p.x_sub is None for p in _legs_43())
    fold = LegParams.uniform_rods(L1, 0.45, 0.0, 0.0, mu=1.5, h=0.2, M1max=M1MAX, M2max=5.0)
    F_f, s_f = growth(fold, -1, -fold.x_sub, -1)
    ok = bool(legs) and max(slopes) < -0.4
    return ClaimResult(
        Verdict.QUALIFIED if ok and no_sub else Verdict.CONTRADICTED,
        f"x_* of (3.14) exists on none of the {len(_legs_43())} legs of (4.3) (|l1-l2| < h), so read x* "
        f"(as §3 3°): with mu h > x* F* -> inf at -x* on all {len(legs)} such legs (slopes "
        f"{min(slopes):.3f}..{max(slopes):.3f}); taken literally it holds only off (4.3): l2=0.45, h=0.2, "
        f"mu=1.5 (mu h > x_*={fold.x_sub:.4f}) diverges at -x_* (F*={F_f:.3g} N, slope {s_f:.3f})",
        {"legs": len(legs), "slopes": slopes, "folded": {"x_sub": fold.x_sub, "F": F_f, "slope": s_f}})


@CLAIMS.claim("§4.3 below bound", "«Кривые F*(x) при μh > x_* [x*] всюду лежат ниже ограничивающей кривой "
                                  "(3.12)»")
def below_everywhere_43() -> ClaimResult:
    legs = [p for p in _legs_43() if p.mu * p.h > p.x_star]
    fail = failures(legs, lambda p: {} if not cps(p, -1).intervals else
                    {"leg": info(p), "intervals": [[i.lo, i.hi] for i in cps(p, -1).intervals]})
    return verdict(not fail, f"gamma=-1, kappa<1, mu h > x*: no foot with F* = (3.12) (to 1e-9, grid incl. "
                   f"x = 0) on {len(legs)} legs", counterexamples=fail[:3])


@CLAIMS.claim("§4.3 weak in x", "«функция F*(x) довольно слабо зависит от x при x > 0» (γ = −1, κ < 1); "
                                "checked as: relative variation (max−min)/max of F* over (0, x*) smaller "
                                "than "
                                "that of the bound (3.12) and of F* for γ = +1")
def weak_dependence_43() -> ClaimResult:
    legs = _legs_43()
    rows = []
    for p in legs:
        x = reach_grid(p, N_GRID)
        x = x[x > 0]
        var = {k: float((v.max() - v.min()) / v.max()) for k, v in
               (("F_gamma-1", curve(p, x, -1)), ("F_gamma+1", curve(p, x, 1)),
                ("bound", friction_bound(p, x)))}
        rows.append({"leg": info(p), **var})
    bad = [r for r in rows if not (r["F_gamma-1"] < r["bound"] and r["F_gamma-1"] < r["F_gamma+1"])]
    med = {k: float(np.median([r[k] for r in rows])) for k in ("F_gamma-1", "F_gamma+1", "bound")}
    return verdict(not bad, f"median relative variation on (0, x*) over {len(legs)} legs: F*(gamma=-1) "
                   f"{med['F_gamma-1']:.3f}, F*(gamma=+1) {med['F_gamma+1']:.3f}, bound {med['bound']:.3f}; "
                   f"{len(bad)} legs where gamma=-1 is not the flattest",
                   medians=med, counterexamples=bad[:3])


@CLAIMS.claim("§4.3 l2 if μh > x*", "«Если μh > x_* [x*], то функция F*(x, l2) монотонно убывает с ростом "
                                    "l2 при "
                                    "всех допустимых x»")
def decreasing_in_l2_43() -> ClaimResult:
    rows, fails = [], []
    for h, mu, l2s in panels():
        l2s = [v for v in l2s if mu * h > leg(v, h, mu, 10.0).x_star]
        if len(l2s) < 2:
            continue
        xs = min(leg(v, h, mu, 10.0).x_star for v in l2s) * (1 - END_GAP)
        x = np.linspace(-xs, xs, N_GRID)
        t = l2_trend(family(leg(l2s[0], h, mu, 10.0), l2s, x, -1))
        row = {"h": h, "mu": mu, "l2": l2s, "decreasing": int((t == -1).sum()), "feet": int(t.size)}
        rows.append(row)
        if not np.all(t == -1):
            fails.append({**row, "x_not_decreasing": x[t != -1][:5].tolist()})
    return verdict(bool(rows) and not fails, "gamma=-1, M2⁰=10: F* strictly decreasing in l2 at "
                   + "; ".join(f"{r['decreasing']}/{r['feet']} feet (h={r['h']}, mu={r['mu']}, l2={r['l2']})"
                               for r in rows), rows=rows, counterexamples=fails)


@CLAIMS.claim("§4.3 x⁽¹⁾, x⁽²⁾", "«Если μh < x* ... (−x*, F*(−x*)) лежит ниже (3.12). При увеличении x F*(x) "
                                 "монотонно возрастает и при x = x⁽¹⁾ достигает (3.12). На x⁽¹⁾ ≤ x ≤ x⁽²⁾ "
                                 "< −μh "
                                 "совпадает с (3.12). В x = x⁽²⁾ достигает максимума. При x⁽²⁾ < x < −μh "
                                 "монотонно "
                                 "убывает»")
def shape_backward_43() -> ClaimResult:
    legs = [p for p in _legs_43() if p.mu * p.h < p.x_star]

    def bad(p: LegParams) -> dict:
        c = cps(p, -1)
        ev = {"leg": info(p), "intervals": [[i.lo, i.hi] for i in c.intervals]}
        if c.backward is None or c.touches_at(-1) or not c.x_sup2 < -p.mu * p.h:
            return {**ev, "why": "no touch interval [x(1), x(2)] inside (-x*, -mu h)"}
        up = np.linspace(-p.x_star * (1 - END_GAP), c.x_sup1, 300)[:-1]
        down = np.linspace(c.x_sup2, -p.mu * p.h, 302)[1:-1]
        if not strictly_monotone(curve(p, up, -1), 1):
            return {**ev, "why": "not increasing on [-x*, x(1)]"}
        if not strictly_monotone(curve(p, down, -1), -1):
            return {**ev, "why": "not decreasing on (x(2), -mu h)"}
        return {}

    fails = failures(legs, bad)
    summary = (f"gamma=-1, kappa<1, mu h < x*: on {len(legs) - len(fails)}/{len(legs)} legs (Fig. 5 grid + "
               "random) below (3.12) at -x*, increasing to x(1), on (3.12) on [x(1), x(2)], x(2) < -mu h the "
               "maximum, decreasing to -mu h")
    if fails:
        gap_bad = max(f["leg"]["x_star"] - f["leg"]["mu_h"] for f in fails)
        ok_legs = [p for p in legs if not any(f["leg"] == info(p) for f in fails)]
        gap_ok = min(p.x_star - p.mu * p.h for p in ok_legs) if ok_legs else np.inf
        if all(f["why"].startswith("no touch") for f in fails) and gap_bad < gap_ok:
            return ClaimResult(Verdict.QUALIFIED, summary + f"; it fails (no touch at all) exactly on the "
                               f"{len(fails)} legs with x* - mu h <= {gap_bad:.2e} m (all others have x* - "
                               "mu h >= "
                               f"{gap_ok:.2e} m), e.g. {fails[0]['leg']}", {"counterexamples": fails[:3]})
    return verdict(not fails, summary, counterexamples=fails[:3])


@CLAIMS.claim("§4.3 x⁽¹⁾, x⁽²⁾ vs M2⁰, l2", "«С увеличением M2⁰ точка x⁽¹⁾ смещается влево, а x⁽²⁾ — "
                                            "вправо ... "
                                           "С увеличением l2 обе точки x⁽¹⁾ и x⁽²⁾ смещаются влево»")
def x_sup12_move_43() -> ClaimResult:
    legs = [p for p in paper_legs(10.0) if p.mu * p.h < p.x_star]
    ok_m, ev = check_sweeps(legs, -1, np.linspace(0.05, 0.95, 8), {"x_sup1": -1, "x_sup2": 1})
    rows = []
    for h, mu, l2s in panels():
        fam = [leg(v, h, mu, 10.0) for v in l2s]
        fam = [p for p in fam if p.mu * p.h < p.x_star]
        if len(fam) >= 2:
            c = [cps(p, -1) for p in fam]
            rows.append({"h": h, "mu": mu, "l2": [p.l2 for p in fam], "x_sup1": [k.x_sup1 for k in c],
                         "x_sup2": [k.x_sup2 for k in c]})
    for r in rows:  # legs without [x(1), x(2)] are reported by the shape claim
        keep = [i for i, v in enumerate(r["x_sup1"]) if v is not None]
        r.update({k: [r[k][i] for i in keep] for k in ("l2", "x_sup1", "x_sup2")})
    rows = [r for r in rows if len(r["l2"]) >= 2]
    ok_l = all(np.all(np.diff(r["x_sup1"]) < 0) and np.all(np.diff(r["x_sup2"]) < 0) for r in rows)
    return verdict(ok_m and ok_l, f"M2⁰ sweep on {len(legs)} Fig. 5 grid legs: x(1) non-increasing, x(2) "
                   f"non-decreasing ({'yes' if ok_m else 'NO'}); both strictly decreasing in l2 on "
                   f"{len(rows)} panels with >= 2 such curves ({'yes' if ok_l else 'NO'})",
                   l2_rows=rows, **ev)


# --------------------------------------------------------------------------------------------
# §4.4  γ = −1, κ ≥ 1
# --------------------------------------------------------------------------------------------


@CLAIMS.claim("§4.4 x⁽³⁾, x⁽²⁾", "«F*(x*) достигает (3.12). Если μh < x*, ... (−x*, F*(−x*)) лежит на "
                                 "(3.12). ... "
                                 "существует x⁽³⁾: при x ∈ [x⁽³⁾, x*] F* лежит на (3.12), а если x* > μh, "
                                 "то и при "
                                 "x ∈ [−x*, x⁽²⁾]»")
def intervals_44() -> ClaimResult:
    legs = legs_ge1(SEED + 44)

    def bad(p: LegParams) -> dict:
        c = cps(p, -1)
        need_back = p.mu * p.h < p.x_star
        if not c.touches_at(1) or (need_back and not c.touches_at(-1)):
            return {"leg": info(p), "intervals": [[i.lo, i.hi] for i in c.intervals]}
        return {}

    fail = failures(legs, bad)
    return verdict(not fail, "gamma=-1, kappa>=1: [x(3), x*] on (3.12) on "
                             f"{len(legs) - len(fail)}/{len(legs)} legs (Fig. 6 grid "
                   "+ random), and [-x*, x(2)] too wherever mu h < x*", counterexamples=fail[:3])


@CLAIMS.claim("§4.4 vs M2⁰", "«С ростом M2⁰ точка x⁽³⁾ смещается влево до положения x⁽³⁾ = 0, а точка x⁽²⁾ "
                             "смещается вправо при любом наборе параметров h, μ, l2»")
def x_sup3_x_sup2_move_44() -> ClaimResult:
    legs = paper_legs(30.0)
    u = np.geomspace(1.0, 40.0, 8)
    ok, ev = check_sweeps(legs, -1, u, {"x_sup3": -1, "x_sup2": 1})
    last = [cps(p.replace(M2max=u[-1] * m2_crit(p.l2)), -1).x_sup3 for p in legs]
    reach0 = all(v is not None and abs(v) < 1e-8 for v in last)
    return verdict(ok and reach0, f"M2⁰ = (1..40) M1⁰l2/(l1+l2) on {len(legs)} Fig. 6 grid legs: x(3) "
                   f"non-increasing, x(2) non-decreasing ({'yes' if ok else 'NO'}); x(3) at 40x: max "
                   "|x(3)| = "
                   f"{max(abs(v) if v is not None else np.inf for v in last):.1e} m",
                   x_sup3_at_largest=last, **ev)
