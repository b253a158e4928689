"""Shared legs and helpers of the ledger of Bolotnik & Kumakshev (1997) (``legval claims static``).

The paper's legs (4.1) — l1 = 0.15 m, M1⁰ = 43 N·m, massless uniform rods — on the panel grid of
Figs. 3–6 with l2 obeying (4.5); random legs of the paper's domain (4.2), (4.3), (4.5) drawn with
the fixed seed :data:`SEED`; the limits of F* at ±x* by Richardson extrapolation of the
square-root behaviour (3.20)–(3.21); the growth exponent of F* next to a singular end; the
characteristic points of :mod:`legval.theory.static_atlas` on the ledger's grid (cached: the
claims share legs); sweeps of the knee torque limit M2⁰. The resolutions :data:`N_GRID`,
:data:`LIMIT_RTOL` and :data:`POS_TOL` are explained in :mod:`legval.experiments.leg.claims`.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from legval.experiments.leg.cases import H_GRID, L1, L2_ATLAS, M1MAX, MU_GRID, admissible_l2, l2_range, leg
from legval.theory.static_atlas import ON_BOUND_RTOL, CharacteristicPoints, characteristic_points, curve
from legval.theory.static_force import LegParams, friction_bound

PAPER = "Bolotnik & Kumakshev (1997)"
SEED = 1997
N_RANDOM = 40  # random legs per claim
N_GRID = 2000
LIMIT_RTOL = 1e-4  # limits x → ±x* from ±x*(1 − 1e-10): O(1e-5) truncation, see the package doc
POS_TOL = 1e-8  # m: "moves left/right" compares touch points refined to ~1e-9 m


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
        l2 = rng.uniform(l2_range(h)[0] + 0.005, h)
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


def legs_ge1(seed: int) -> list[LegParams]:
    """The κ ≥ 1 legs of §4.2 and §4.4: the Fig. 4/6 panel legs (M2⁰ = 30 N·m) and random κ ≥ 1 legs."""
    return paper_legs(30.0) + random_legs(N_RANDOM, "ge1", seed)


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
