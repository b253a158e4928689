"""The parameter sets of Bolotnik & Kumakshev (1997), defined once for every leg experiment.

The paper's leg data (4.1) (l1, M1⁰), the (h, μ, l2) grid of the atlas Figs. 2–6, the range
(4.5) of the second link, and the Fig. 2 leg the videos, benchmarks and examples use. SI units.
"""

from __future__ import annotations

from legval.theory.static_force import LegParams

#: the paper's fixed leg data (4.1): l1 (m), M1⁰ (N·m)
L1, M1MAX = 0.15, 43.0
#: the (h, μ) grid of the panels of Figs. 3–6 (m, –): see the module docstring for the choice
H_GRID = (0.20, 0.24, 0.28)
MU_GRID = (0.2, 0.5, 1.0)
#: l2 of Figs. 3–6 (m)
L2_ATLAS = (0.15, 0.17, 0.19, 0.21)


def l2_range(h: float, l1: float = L1) -> tuple[float, float]:
    """The paper's range (4.5) of the second link, [max(l1, h − l1), h) (m): (low, high)."""
    return max(l1, h - l1), h


def admissible_l2(l2: float, h: float, l1: float = L1) -> bool:
    """l2 in the paper's range (4.5): max(l1, h − l1) ≤ l2 < h."""
    lo, hi = l2_range(h, l1)
    return lo <= l2 < hi


def leg(l2: float, h: float, mu: float, M2max: float, m1: float = 0.0, m2: float = 0.0,
        delta: float = 0.0) -> LegParams:
    """The §4 leg of uniform rods with (4.1) (l1 = 0.15 m, M1⁰ = 43 N·m): massless unless m1, m2 (kg)
    are given, on a plane inclined at δ (rad)."""
    return LegParams.uniform_rods(L1, l2, m1, m2, mu=mu, h=h, M1max=M1MAX, M2max=M2max, delta=delta)


def fig2_leg() -> LegParams:
    """The Fig. 2 leg with l2 = 0.17 m (i = 3): massless, μ = 0.2, h = 0.24 m, M⁰ = (43, 8.6) N·m."""
    return leg(0.17, 0.24, 0.2, 8.6)
