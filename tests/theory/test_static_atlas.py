"""Tests of theory/static_atlas.py: characteristic points of the F*(x) curves (Bolotnik & Kumakshev 1997, §4).

Oracle for the touch points: for the massless leg, F* equals the bound (3.12) exactly when the
unique maximizer of Problem 3.1 — M1 = −M1⁰ sign(x + μh), F = μN, N = M1⁰/|x + μh| — is
admissible for Problem 2.1, i.e. when the knee torque it requires by (1.17) satisfies
|M2| ≤ M2⁰. The ends of the touch intervals are therefore the roots of M2⁰ − |M2_req(x)|,
found here with brentq independently of the bisection inside static_atlas.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import brentq

from legval.theory import static_atlas as sa
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import LegParams, friction_bound, max_friction, torques_for_force


def leg(l2: float, M2: float, mu: float, h: float) -> LegParams:
    """The §4 leg (4.1): l1 = 0.15 m, M1⁰ = 43 N·m, massless uniform rods."""
    return LegParams.uniform_rods(0.15, l2, 0.0, 0.0, mu=mu, h=h, M1max=43.0, M2max=M2)


CASES = {
    "fig2-l2=0.15-g+1": (leg(0.15, 8.6, 0.2, 0.24), 1),
    "fig2-l2=0.19-g+1": (leg(0.19, 8.6, 0.2, 0.24), 1),
    "M2=30-g+1": (leg(0.17, 30.0, 0.2, 0.24), 1),
    "M2=10-g-1": (leg(0.17, 10.0, 0.5, 0.24), -1),
    "M2=30-g-1": (leg(0.19, 30.0, 0.2, 0.28), -1),
    "M2=30-mu=1-g-1": (leg(0.19, 30.0, 1.0, 0.28), -1),
}


def knee_slack(p: LegParams, x: np.ndarray, gamma: int) -> np.ndarray:
    """M2⁰ − |M2| of the torques realizing the bound (3.12) at x (N·m); NaN on jamming."""
    x = np.asarray(x, dtype=float)
    s = np.sign(x + p.mu * p.h)
    N = p.M1max / np.abs(x + p.mu * p.h)
    _, M2 = torques_for_force(p, x, gamma, p.mu * N, N)
    return np.where(s == 0, np.nan, p.M2max - np.abs(M2))


def oracle_touch_points(p: LegParams, gamma: int, n: int = 5001) -> list[float]:
    """Sign changes of knee_slack on x ≥ 0 and x < −μh, refined by brentq (m)."""
    xs = p.x_star * (1 - 1e-10)
    roots = []
    for lo, hi in ((-xs, -p.mu * p.h - 1e-9), (0.0, xs)):
        if hi <= lo:
            continue
        x = np.linspace(lo, hi, n)
        g = knee_slack(p, x, gamma)
        for i in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
            roots.append(brentq(lambda t: float(knee_slack(p, np.array([t]), gamma)[0]),
                                x[i], x[i + 1], xtol=1e-14))
    return sorted(roots)


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_touch_points_match_knee_torque_oracle(case):
    p, gamma = CASES[case]
    ivs = sa.bound_intervals(p, gamma)
    ends = sorted(e for iv in ivs for e in (iv.lo, iv.hi)
                  if abs(abs(e) - p.x_star) > 1e-9 and abs(e) > 1e-12)  # interior ends only
    # 1e-9 m: both methods resolve the kink to ~1e-12 m; 1e-9 allows the rtol of on_bound
    assert_allclose(ends, oracle_touch_points(p, gamma), atol=1e-9,
                    err_msg=f"interior ends of the touch intervals of F* with (3.12), {case}")


def plain_bisection(p: LegParams, gamma: int, a: float, b: float) -> float:
    """The reference: BISECT_STEPS halvings of [a, b], one on_bound call per halving (m)."""
    on_a = bool(sa.on_bound(p, np.array([a]), gamma)[0])
    for _ in range(sa.BISECT_STEPS):
        m = 0.5 * (a + b)
        if bool(sa.on_bound(p, np.array([m]), gamma)[0]) == on_a:
            a = m
        else:
            b = m
    return 0.5 * (a + b)


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_touch_points_equal_plain_bisection_bit_for_bit(case):
    """bound_intervals evaluates a tree of midpoints per call; the ends must be the plain loop's."""
    p, gamma = CASES[case]
    x = sa.bound_grid(p)
    on = sa.on_bound(p, x, gamma)
    brackets = np.flatnonzero(np.diff(on.astype(np.int8)) != 0)
    want = sorted(plain_bisection(p, gamma, x[i], x[i + 1]) for i in brackets)
    got = sorted(e for iv in sa.bound_intervals(p, gamma) for e in (iv.lo, iv.hi)
                 if abs(e) != p.x_star)
    assert brackets.size > 0, f"{case}: the curve must cross (3.12) somewhere for this check"
    # exact: both make the same midpoints with the same floating-point operations
    assert got == want, f"{case}: tree bisection {got} != plain bisection {want}"


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_on_bound_inside_and_below_outside(case):
    p, gamma = CASES[case]
    ivs = sa.bound_intervals(p, gamma)
    x = sa.reach_grid(p, 3001)
    inside = np.zeros(x.shape, bool)
    near = np.zeros(x.shape, bool)  # within 1e-9 m of a touch interval
    for iv in ivs:
        inside |= (x > iv.lo + 1e-9) & (x < iv.hi - 1e-9)
        near |= (x >= iv.lo - 1e-9) & (x <= iv.hi + 1e-9)
    F, b = max_friction(p, x, gamma, errors="report").F, friction_bound(p, x)
    # inside: F* is the bound to 1e-9 relative (round-off of (1.20) is ~1e-13)
    assert_allclose(F[inside], b[inside], rtol=1e-9, err_msg=f"F* on the touch intervals, {case}")
    outside = ~near & np.isfinite(b)
    gap = (b[outside] - F[outside]) / b[outside]
    # outside (and at least 1e-9 m from an end): strictly below; the kink is O(1) N/m steep
    assert np.all(gap > 0), f"F* not strictly below (3.12) off the touch intervals ({case})"


def test_characteristic_point_names():
    p, _ = CASES["M2=30-g+1"]
    cp = sa.characteristic_points(p, 1)
    # case 4.2 with mu*h < x*: two touch intervals, [-x*, x3] and [x2, x*]
    assert len(cp.intervals) == 2
    assert cp.x1 == p.x_star and cp.backward.lo == -p.x_star, "touch intervals reach +-x*"
    assert cp.x3 < -p.mu * p.h and 0 <= cp.x2 < cp.x1
    assert cp.touches_at(1) and cp.touches_at(-1)
    q, _ = CASES["M2=10-g-1"]
    cq = sa.characteristic_points(q, -1)
    assert cq.forward is None and -q.x_star < cq.x_sup1 < cq.x_sup2 < -q.mu * q.h
    assert not cq.touches_at(1) and not cq.touches_at(-1)


@pytest.mark.parametrize("case", ["fig2-l2=0.15-g+1", "M2=10-g-1"])
def test_local_extrema_match_dense_grid(case):
    p, gamma = CASES[case]
    e = sa.local_extrema(p, gamma)
    x = np.linspace(-p.x_star, p.x_star, 200001)[1:-1]
    F = max_friction(p, x, gamma, errors="report").F
    i_max = [i for i in range(1, x.size - 1) if F[i] > F[i - 1] and F[i] > F[i + 1]]
    i_min = [i for i in range(1, x.size - 1) if F[i] < F[i - 1] and F[i] < F[i + 1]]
    step = x[1] - x[0]
    # the dense grid locates each extremum to one of its steps (~2e-6 m)
    assert_allclose(e.x_max, x[i_max], atol=step, err_msg=f"local maxima of F*, {case}")
    assert_allclose(e.x_min, x[i_min], atol=step, err_msg=f"local minima of F*, {case}")
    # Brent's value is at least the best dense-grid sample (it refines the same extremum)
    assert np.all(e.F_max >= F[i_max] - 1e-9) and np.all(e.F_min <= F[i_min] + 1e-9)


def test_l2_trend_on_synthetic_families():
    F = np.array([[1.0, 3.0, 1.0, 2.0, np.nan],
                  [2.0, 2.0, 1.0, 1.0, 1.0],
                  [3.0, 1.0, 1.0, 3.0, 1.0]])
    assert sa.l2_trend(F).tolist() == [1, -1, 0, 0, -2]


def test_x_tilde_left_of_it_decreasing_in_l2():
    p = leg(0.15, 8.6, 0.2, 0.24)
    l2s = [0.15, 0.17, 0.19, 0.21]
    xt = sa.x_tilde(p, l2s, 1)
    xs = min(p.replace(l2=v, a2=v / 2).x_star for v in l2s) * (1 - 1e-10)
    x = np.linspace(-xs, xs, 6001)
    trend = sa.l2_trend(sa.family(p, l2s, x, 1))
    coarse = 2 * xs / (sa.DEFAULT_N - 1)
    # independent 3x finer grid: decreasing everywhere left of x~ and not just right of it
    assert np.all(trend[x <= xt] == -1), "F*(x, l2) must decrease with l2 left of x~"
    assert np.any(trend[(x > xt) & (x <= xt + coarse)] != -1), "x~ must be the first failure"


def test_bad_input_raises_typed_errors():
    p = leg(0.17, 10.0, 0.2, 0.24)
    with pytest.raises(InvalidParameterError, match="n .number of grid points"):
        sa.reach_grid(p, 2)
    with pytest.raises(InvalidParameterError, match="end_gap"):
        sa.reach_grid(p, 10, end_gap=0.0)
    with pytest.raises(InvalidParameterError, match="gamma"):
        sa.bound_intervals(p, 0)


def test_single_point_touch_at_x0():
    # §4.1: x1 may be 0. At x = 0, (3.3) gives F = M1⁰/h with M1 = −M1⁰ for every N, so the bound
    # is reached iff some N ≥ F/μ needs an admissible knee torque; M2(N) is affine in N (1.17)
    p = leg(0.19, 2.0, 1.0, 0.28)
    F0 = p.M1max / p.h
    N0 = F0 / p.mu
    _, m2 = torques_for_force(p, np.zeros(2), 1, np.full(2, F0), np.array([N0, N0 + 1.0]))
    slope = m2[1] - m2[0]  # N·m per N
    n_best = max(N0, N0 - m2[0] / slope)  # N ≥ N0 minimizing |M2(N)|
    assert abs(m2[0] + slope * (n_best - N0)) <= p.M2max, "oracle: (3.12) admissible at x = 0"
    assert knee_slack(p, np.array([1e-6]), 1)[0] < 0, "oracle: not admissible just right of 0"
    ivs = sa.bound_intervals(p, 1)
    assert len(ivs) == 1
    # F* leaves M1⁰/h with a slope jump of O(100 N/m), so rtol = 1e-9 on F* (~1.5e-7 N) places
    # the end within ~1e-9 m of x = 0
    assert_allclose([ivs[0].lo, ivs[0].hi], [0.0, 0.0], atol=2e-9, err_msg="touch interval [x2, x1]")
    assert sa.characteristic_points(p, 1).x1 is not None
