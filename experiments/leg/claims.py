"""``legval claims static``: the stated results of Bolotnik & Kumakshev (1997) as a ledger.

One claim function per stated result of §3 (items 1°–4°), §4.1–§4.4 (the characteristic points
x1, x2, x̃, x3, x⁽¹⁾, x⁽²⁾, x⁽³⁾ and how they move) and §5 (conclusions). Each is checked on the
paper's own parameters (4.1) — l1 = 0.15 m, M1⁰ = 43 N·m, massless uniform rods — on the
panel grid of ``legval figures static`` (h ∈ {0.20, 0.24, 0.28} m × μ ∈ {0.2, 0.5, 1.0},
l2 ∈ {0.15, 0.17, 0.19, 0.21} m obeying (4.5)) and on random legs of the paper's domain
(4.2), (4.3), (4.5) drawn with a fixed seed. l1 and M1⁰ are fixed without loss of generality
(§4: they have independent dimensions).

Numerical resolution, stated once: curves are sampled at N_GRID = 2000 feet over [−x*, x*];
touch points of F* with (3.12) are refined by bisection to ~1e-9 m; "F* on (3.12)" means equal
to 1e-9 relative; limits x → ±x* are evaluated at ±x*(1 − 1e-10), where F* is within
O(√1e-10) = 1e-5 relative of its limit, so limit comparisons use 1e-4. A monotonicity
statement is checked between grid points with differences below 1e-9·F* counted as equal.
"""

from __future__ import annotations

import argparse
import functools
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from legval.experiments.common.ledger import ClaimResult, Ledger, Verdict, ledger_cli, verdict
from legval.experiments.leg.cases import H_GRID, L1, L2_ATLAS, M1MAX, MU_GRID, admissible_l2, leg
from legval.experiments.leg.claims_en import ENGLISH
from legval.theory.static_atlas import (
    END_GAP,
    ON_BOUND_RTOL,
    CharacteristicPoints,
    characteristic_points,
    curve,
    family,
    l2_trend,
    local_extrema,
    reach_grid,
    x_tilde,
)
from legval.theory.static_force import LegParams, friction_bound, max_friction

LEDGER = Ledger("Bolotnik & Kumakshev (1997)", english=ENGLISH)

SEED = 1997
N_RANDOM = 40  # random legs per claim
N_GRID = 2000
LIMIT_RTOL = 1e-4  # limits x → ±x* from ±x*(1 − 1e-10): O(1e-5) truncation, see module doc
POS_TOL = 1e-8  # m: "moves left/right" compares touch points refined to ~1e-9 m


# --------------------------------------------------------------------------------------------
# legs and small helpers
# --------------------------------------------------------------------------------------------


def m2_crit(l2: float) -> float:
    """M1⁰ l2/(l1 + l2): the knee torque limit at which κ = 1 (cases 4.1/4.2, 4.3/4.4) (N·m)."""
    return M1MAX * l2 / (L1 + l2)


def random_legs(n: int, kappa: str | None = None, seed: int = SEED) -> list[LegParams]:
    """n massless legs of the paper's domain: l1 = 0.15 m, M1⁰ = 43 N·m, h ∈ U(0.16, 0.32) m,
    l2 ∈ U(max(l1, h − l1) + 5 mm, h) (4.5), μ log-uniform on [0.05, 2], M2⁰ = u·M1⁰l2/(l1+l2)
    with u ∈ U(0.05, 0.95) (kappa="lt1"), U(1.02, 4) ("ge1") or log-uniform [0.05, 4] (None)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        h = rng.uniform(0.16, 0.32)
        l2 = rng.uniform(max(L1, h - L1) + 0.005, h)
        mu = float(np.exp(rng.uniform(np.log(0.05), np.log(2.0))))
        u = {"lt1": rng.uniform(0.05, 0.95), "ge1": rng.uniform(1.02, 4.0),
             None: float(np.exp(rng.uniform(np.log(0.05), np.log(4.0))))}[kappa]
        out.append(leg(l2, h, mu, u * m2_crit(l2)))
    return out


def paper_legs(M2max: float) -> list[LegParams]:
    """The legs of the panels of Figs. 3–6 for one M2⁰ (l2 obeying (4.5))."""
    return [leg(l2, h, mu, M2max) for h in H_GRID for mu in MU_GRID for l2 in L2_ATLAS
            if admissible_l2(l2, h)]


def panels() -> Iterator[tuple[float, float, list[float]]]:
    """(h, μ, the l2 of Figs. 3–6 obeying (4.5)) for every panel of the figure grid."""
    for h in H_GRID:
        for mu in MU_GRID:
            yield h, mu, [v for v in L2_ATLAS if admissible_l2(v, h)]


def info(p: LegParams) -> dict:
    """The varying parameters of a §4 leg, for evidence."""
    return {"l2": p.l2, "h": p.h, "mu": p.mu, "M2max": p.M2max, "kappa": p.kappa,
            "x_star": p.x_star, "mu_h": p.mu * p.h}


def end_value(p: LegParams, gamma: int, side: int) -> float:
    """lim F* as x → side·x* (N), Richardson-extrapolated from x = side·x*(1 − d), d = 1e-8 and
    1e-10: F* = F*(±x*) + c√d + O(d) (3.20)–(3.21), so the error is O(1e-8) relative."""
    d = np.array([1e-8, 1e-10])
    F = curve(p, side * p.x_star * (1 - d), gamma)
    return float((10 * F[1] - F[0]) / 9)


def end_ratio(p: LegParams, gamma: int, side: int) -> float:
    """F*(±x*)/(3.12)(±x*) in the limit (the bound is finite at ±x* unless x* = μh)."""
    return end_value(p, gamma, side) / float(friction_bound(p, np.array([side * p.x_star]))[0])


def growth(p: LegParams, gamma: int, x_end: float, inward: int) -> tuple[float, float]:
    """(F*(x_end + inward·d1), slope d ln F*/d ln d) between d = 1e-6 and 1e-10 relative to
    |x_end| — slope −1/2 means F* → ∞ like d^(−1/2), slope ≈ 0 means a finite limit."""
    d = abs(x_end) * np.array([1e-6, 1e-10])
    F = curve(p, x_end + inward * d, gamma)
    return float(F[1]), float(np.log(F[1] / F[0]) / np.log(d[1] / d[0]))


def strictly_monotone(F: np.ndarray, sign: int) -> bool:
    """All successive differences of F have the sign ``sign`` beyond 1e-9·|F| (N)."""
    d = np.diff(F) * sign
    return bool(np.all(d > -ON_BOUND_RTOL * np.abs(F[1:])) and np.all(d > 0)) if F.size > 1 else True


def monotone_seq(v: Iterable[float], sign: int, tol: float = POS_TOL) -> bool:
    """A sequence non-decreasing (sign=+1) or non-increasing (sign=−1) to ``tol``."""
    a = np.asarray(list(v), dtype=float)
    return bool(np.all(sign * np.diff(a) >= -tol))


@functools.lru_cache(maxsize=4096)
def cps(p: LegParams, gamma: int) -> CharacteristicPoints:
    """Characteristic points on the ledger's grid (cached: claims share legs)."""
    return characteristic_points(p, gamma, N_GRID)


def failures(items: Iterable, test: Callable) -> list[dict]:
    """Evidence dicts of every item for which ``test(item)`` returns a non-empty dict."""
    return [bad for bad in map(test, items) if bad]


def both(legs: list[LegParams]) -> list[tuple[LegParams, int]]:
    """Every leg with both knee bends."""
    return [(p, g) for p in legs for g in (1, -1)]


@dataclass(frozen=True)
class Sweep:
    """Characteristic points of one leg as M2⁰ = u·M1⁰l2/(l1+l2) runs over ``u``."""

    base: LegParams
    u: np.ndarray
    points: tuple[CharacteristicPoints, ...]

    def get(self, name: str) -> np.ndarray:
        """The named point (x1, x2, x3, x_sup1, ...) along the sweep, NaN where absent (m)."""
        return np.array([np.nan if getattr(c, name) is None else getattr(c, name)
                         for c in self.points])


def sweep_m2(p: LegParams, gamma: int, u: np.ndarray) -> Sweep:
    """Sweep of the knee torque limit M2⁰ (§4.1: "x1 grows and x2 falls as M2⁰ grows", ...)."""
    pts = tuple(characteristic_points(p.replace(M2max=float(k * m2_crit(p.l2))), gamma, 600)
                for k in u)
    return Sweep(p, np.asarray(u), pts)


def check_sweeps(legs: list[LegParams], gamma: int, u: np.ndarray,
                 rules: dict[str, int]) -> tuple[bool, dict]:
    """Whether each named point moves with M2⁰ in the direction of ``rules`` (+1 right, −1 left)
    on every leg; returns (ok, evidence with the first counterexample)."""
    moved = {k: 0 for k in rules}
    for p in legs:
        s = sweep_m2(p, gamma, u)
        for name, sign in rules.items():
            v = s.get(name)
            v = v[np.isfinite(v)]
            if not monotone_seq(v, sign):
                return False, {"counterexample": {"leg": info(p), "point": name,
                                                  "M2max": (u * m2_crit(p.l2)).tolist(),
                                                  "values_m": s.get(name).tolist()}}
            moved[name] += int(v.size > 1 and abs(v[-1] - v[0]) > POS_TOL)
    return True, {"legs": len(legs), "M2max_over_crit": u.tolist(), "legs_where_point_moved": moved}


# --------------------------------------------------------------------------------------------
# §3
# --------------------------------------------------------------------------------------------


@LEDGER.claim("§3 1°", "«Для всех 0 < x ≤ x* ... сила F* конечна, независимо от коэффициента трения "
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


@LEDGER.claim("§3 2°", "«Если μh < x*, то сила F* конечна также и для всех −x* ≤ x < 0»")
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


@LEDGER.claim("§3 3°", "«Если μh ≥ x*, то сила F* стремится к бесконечности ... при x → −x* + 0 при "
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


@LEDGER.claim("§3 3° (3.22)", "«F* = x*/(2 l1 l2 (x* − |x|)) (M1⁰ l2/(l1+l2) + M2⁰) + O(1/√(x*−|x|)), "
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


@LEDGER.claim("§3 4°", "«Если M1⁰ l2 ≤ M2⁰(l1 + l2), то при x = x* и при x = −x* в случае μh < x* сила "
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


# --------------------------------------------------------------------------------------------
# §4.1  γ = +1, κ < 1
# --------------------------------------------------------------------------------------------


def _legs_41() -> list[LegParams]:
    return paper_legs(10.0) + random_legs(N_RANDOM, "lt1", SEED + 41)


@LEDGER.claim("§4.1 F*(x*)", "«При x = x* имеем F*(x*) < M1⁰μ/(x* + μh)» (γ = 1, κ < 1)")
def below_at_forward_end() -> ClaimResult:
    legs = _legs_41()
    r = np.array([end_ratio(p, 1, 1) for p in legs])
    k = np.array([p.kappa for p in legs])
    return verdict(bool(np.all(r < 1 - LIMIT_RTOL)),
                   f"F*(x*)/(3.12) in [{r.min():.4f}, {r.max():.4f}] < 1 on {len(legs)} legs (Fig. 3 "
                   f"grid + random kappa < 1); it equals kappa to {np.max(np.abs(r - k)):.1e}",
                   ratio=r.tolist(), kappa=k.tolist())


@LEDGER.claim("§4.1 x1", "«Функция F*(x), начиная от точки x*, монотонно возрастает с уменьшением x и при "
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


@LEDGER.claim("§4.1 x1, x2 vs M2⁰", "«При любых h, μ, l2 значение x1 возрастает, а значение x2 уменьшается "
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


@LEDGER.claim("§4.1 x < −μh", "«при M2⁰ < M1⁰l2/(l1+l2) кривая F*(x) не соприкасается с кривой (3.12) в "
                              "области x < −μh»")
def no_touch_backward() -> ClaimResult:
    legs = _legs_41()
    fail = failures(legs, lambda p: {} if cps(p, 1).backward is None else
                    {"leg": info(p), "interval": [cps(p, 1).backward.lo, cps(p, 1).backward.hi]})
    return verdict(not fail, f"no touch interval in x < -mu h on all {len(legs)} legs (Fig. 3 grid + "
                   "random kappa < 1), gamma = 1", counterexamples=fail[:3])


@LEDGER.claim("§4.1 F*(−x*) limit", "«Если μh < x*, то F*(−x*) → M1⁰μ/|μh − x*| при M2⁰ → M1⁰l2/(l1+l2)»")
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


@LEDGER.claim("§4.1 extrema", "«При "'"небольших"'" μ и h ... F* сначала возрастает, затем, пройдя "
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


@LEDGER.claim("§4.1 x̃", "«имеется точка x̃ (зависящая от h, μ и M2⁰), левее которой функция F*(x, l2) "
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


@LEDGER.claim("§4.1 Fig. 2 l2", "«функция F*(x, l2) монотонно возрастает по l2 при всех x ∈ ∩[x1, x*] "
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


@LEDGER.claim("§4.1 l2 on [x1, x*]", "«при некоторых h и μ функция F*(x, l2) монотонно возрастает по l2 "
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


# --------------------------------------------------------------------------------------------
# §4.2  γ = +1, κ ≥ 1
# --------------------------------------------------------------------------------------------


def _legs_ge1(seed: int) -> list[LegParams]:
    return paper_legs(30.0) + random_legs(N_RANDOM, "ge1", seed)


def _ends_on_bound(gamma: int, seed: int) -> tuple[list, int]:
    legs = _legs_ge1(seed)
    fails = []
    for p in legs:
        for s in ((1, -1) if p.mu * p.h < p.x_star else (1,)):
            r = end_ratio(p, gamma, s)
            if abs(r - 1) >= LIMIT_RTOL:
                fails.append({"leg": info(p), "side": s, "ratio": r})
    return fails, len(legs)


@LEDGER.claim("§4.2 F*(x*)", "«в случае 4.2 имеет место равенство F*(x*) = M1⁰μ/(μh + x_*)» — read x* for "
                             "x_* (OCR; x_* of (3.14) does not exist under (4.3))")
def forward_end_on_bound_42() -> ClaimResult:
    fails, n = _ends_on_bound(1, SEED + 42)
    fwd = [f for f in fails if f["side"] == 1]
    return verdict(not fwd, f"F*(x*) = M1⁰mu/(mu h + x*) to {LIMIT_RTOL:g} on all {n} legs (Fig. 4 grid + "
                   "random kappa >= 1), gamma = 1; with x_* as printed the formula is undefined "
                   "(|l1-l2| < h for every leg of (4.3))", counterexample=fwd[:1])


@LEDGER.claim("§4.2 x3", "«Если μh < x*, то ... F*(−x*) = M1⁰μ/(x* − μh). При возрастании x от −x* график "
                         "F*(x) следует кривой (3.12) до некоторой точки x = x3(l2) < −μh, а затем сходит с "
                         "этой кривой»")
def follows_bound_to_x3() -> ClaimResult:
    legs = [p for p in _legs_ge1(SEED + 43) if p.mu * p.h < p.x_star]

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


@LEDGER.claim("§4.2 x3 vs l2", "«Значение x3(l2) возрастает с уменьшением l2»")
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


@LEDGER.claim("§4.2 x2, x3 vs M2⁰", "«при увеличении M2⁰ точка x2(l2) ... смещается влево, достигая значения "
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


@LEDGER.claim("§4.2 sensitivity vs h", "«в случае γ = 1 с увеличением h (при фиксированных μ и M2⁰) "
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


# --------------------------------------------------------------------------------------------
# §4.3  γ = −1, κ < 1
# --------------------------------------------------------------------------------------------


def _legs_43() -> list[LegParams]:
    return paper_legs(10.0) + random_legs(N_RANDOM, "lt1", SEED + 430)


@LEDGER.claim("§4.3 asymptote", "«Если μh > x_*, то кривая F*(x) имеет вертикальную асимптоту x = −x_*» (γ "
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


@LEDGER.claim("§4.3 below bound", "«Кривые F*(x) при μh > x_* [x*] всюду лежат ниже ограничивающей кривой "
                                  "(3.12)»")
def below_everywhere_43() -> ClaimResult:
    legs = [p for p in _legs_43() if p.mu * p.h > p.x_star]
    fail = failures(legs, lambda p: {} if not cps(p, -1).intervals else
                    {"leg": info(p), "intervals": [[i.lo, i.hi] for i in cps(p, -1).intervals]})
    return verdict(not fail, f"gamma=-1, kappa<1, mu h > x*: no foot with F* = (3.12) (to 1e-9, grid incl. "
                   f"x = 0) on {len(legs)} legs", counterexamples=fail[:3])


@LEDGER.claim("§4.3 weak in x", "«функция F*(x) довольно слабо зависит от x при x > 0» (γ = −1, κ < 1); "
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


@LEDGER.claim("§4.3 l2 if μh > x*", "«Если μh > x_* [x*], то функция F*(x, l2) монотонно убывает с ростом "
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


@LEDGER.claim("§4.3 x⁽¹⁾, x⁽²⁾", "«Если μh < x* ... (−x*, F*(−x*)) лежит ниже (3.12). При увеличении x F*(x) "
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


@LEDGER.claim("§4.3 x⁽¹⁾, x⁽²⁾ vs M2⁰, l2", "«С увеличением M2⁰ точка x⁽¹⁾ смещается влево, а x⁽²⁾ — "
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


@LEDGER.claim("§4.4 x⁽³⁾, x⁽²⁾", "«F*(x*) достигает (3.12). Если μh < x*, ... (−x*, F*(−x*)) лежит на "
                                 "(3.12). ... "
                                 "существует x⁽³⁾: при x ∈ [x⁽³⁾, x*] F* лежит на (3.12), а если x* > μh, "
                                 "то и при "
                                 "x ∈ [−x*, x⁽²⁾]»")
def intervals_44() -> ClaimResult:
    legs = _legs_ge1(SEED + 44)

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


@LEDGER.claim("§4.4 vs M2⁰", "«С ростом M2⁰ точка x⁽³⁾ смещается влево до положения x⁽³⁾ = 0, а точка x⁽²⁾ "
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


# --------------------------------------------------------------------------------------------
# §5
# --------------------------------------------------------------------------------------------


def _l2_pairs(kappa: str, seed: int) -> list[tuple[LegParams, LegParams]]:
    """Pairs of random legs differing only in l2 (l2 < l2'), both in (4.5) and both of ``kappa``."""
    out = []
    for p in random_legs(N_RANDOM, kappa, seed):
        lo = max(L1, p.h - L1) + 0.005
        l2b = min(p.h - 1e-4, p.l2 + 0.3 * (p.h - lo))
        q = p.replace(l2=l2b, a2=l2b / 2)
        if q.l2 > p.l2 and (q.kappa >= 1) == (p.kappa >= 1):
            out.append((p, q))
    return out


@LEDGER.claim("§5 κ ≥ 1 ⇒ l2", "«Если κ ≥ 1, то при любых положениях стопы максимальная сила, развиваемая "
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


@LEDGER.claim("§5 max γ = −1", "«Максимальное (по всем допустимым положениям стопы) значение силы больше, "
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


@LEDGER.claim("§5 intervals γ", "«интервал значений координаты стопы, на котором сила больше при γ = −1, "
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


@LEDGER.claim("§5 x > 0 ⇒ γ = +1", "«если стопа выставлена вперед ..., то большее значение силы "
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


@LEDGER.claim("§5 finiteness", "«Если нога не распрямлена, сила конечна ... Если нога распрямлена при "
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


# --------------------------------------------------------------------------------------------
# CLI
# --------------------------------------------------------------------------------------------


def configure(parser: argparse.ArgumentParser) -> None:
    """``legval claims static`` has only the common options (--out, --json, --quiet)."""


def run_cli(args: argparse.Namespace) -> int:
    """Run and print the ledger; write claims.json under --out."""
    return ledger_cli(LEDGER, args)
