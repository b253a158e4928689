"""The massless closed form (3.15)–(3.17) and the asymptotics (3.20)–(3.22) as x → ±x*,
checked against the exact optimum of Problem 2.1 (itself checked against linprog in
test_static_force.py) — never against themselves."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from legval.theory.errors import InvalidParameterError, SingularConfigurationError, UnreachableFootError
from legval.theory.static_asymptotics import (
    AsymptoticCase,
    asymptotic_case,
    asymptotic_coefficients,
    asymptotic_max_friction,
)
from legval.theory.static_force import (
    LegParams,
    Regime,
    force_coefficients,
    max_friction,
    max_friction_massless,
)

FIG2 = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)

#: distances ε = x* − |x| from the end, as fractions of x*: 1e-3 … 1e-7 (9 points). Closer,
#: the round-off of A² ∝ ε in (1.23) (≈ 1e-17/ε relative) starts to show in the exact optimum.
EPS = np.logspace(-3, -7, 9)


def _approach(p: LegParams, side: int) -> tuple[np.ndarray, np.ndarray]:
    """Feet x → side·x* and their exact distances ε = x* − |x| (after rounding x)."""
    x = side * (p.x_star - EPS * p.x_star)
    return x, p.x_star - np.abs(x)


def _slope(eps: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope of log|y| against log ε."""
    return float(np.polyfit(np.log(eps), np.log(np.abs(y)), 1)[0])


# ------------------------------------------------------------------------------------------
# (3.15)–(3.17)
# ------------------------------------------------------------------------------------------


@st.composite
def massless_legs(draw):
    l1, l2 = draw(st.floats(0.05, 1.0)), draw(st.floats(0.05, 1.0))
    h = (l1 + l2) * draw(st.floats(0.05, 0.95))
    p = LegParams.uniform_rods(l1=l1, l2=l2, h=h, mu=draw(st.floats(0.05, 2.0)),
                               M1max=draw(st.floats(0.5, 100.0)), M2max=draw(st.floats(0.5, 100.0)),
                               delta=draw(st.floats(-1.2, 1.2)))
    return p, draw(st.sampled_from([1, -1]))


@settings(max_examples=400, deadline=None, derandomize=True)
@given(leg=massless_legs())
def test_closed_form_3_15_equals_general_optimum(leg):
    p, gamma = leg
    lo = p.x_sub or 0.0
    x = np.concatenate([s * (lo + (p.x_star - lo) * np.linspace(1e-3, 1 - 1e-3, 41)) for s in (1, -1)])
    cf = max_friction_massless(p, x, gamma)
    ex = max_friction(p, x, gamma)
    scale = np.abs(ex.coefficients.f1) * p.M1max + np.abs(ex.coefficients.f2) * p.M2max
    # two formulas for the same vertex; 1/A amplifies round-off near the ends: 1e-10 of the terms
    assert_allclose(cf.F, ex.F, rtol=0, atol=1e-10 * scale.max(), err_msg="F* (3.15)")
    torque = 1e-9 * (p.M1max + p.M2max)
    assert_allclose(cf.M1, ex.M1, rtol=0, atol=torque, err_msg="M1* (3.16)/(3.17)")
    assert_allclose(cf.M2, ex.M2, rtol=0, atol=torque, err_msg="M2* (3.16)/(3.17)")
    # regimes agree except at exact ties (M1⁰|v1| = M2⁰|v2| or (2.5) = 0), where both apply
    k = ex.coefficients
    tie = np.isclose(p.M1max * np.abs(k.v1), p.M2max * np.abs(k.v2), rtol=1e-9)
    assert all(a is b for a, b, t in zip(cf.regime, ex.regime, tie, strict=True) if not t)


def test_closed_form_rejects_heavy_leg_and_flags_invalid_entries():
    with pytest.raises(InvalidParameterError, match=r"\(3.15\).*massless.*m1=1.0"):
        max_friction_massless(FIG2.replace(m1=1.0), 0.1, 1)
    x = [0.1, 0.5, FIG2.x_star]
    with pytest.raises(UnreachableFootError, match=r"\(1.24\)"):
        max_friction_massless(FIG2, x, 1)
    opt = max_friction_massless(FIG2, x, 1, errors="report")
    assert [r for r in opt.regime[1:]] == [Regime.UNREACHABLE, Regime.SINGULAR]
    assert np.isfinite(opt.F[0]) and np.all(np.isnan(opt.F[1:]))


def test_printed_3_15_condition_fails_where_f1_vanishes():
    # f1 = 0 where link 2 is vertical (foot straight below the knee): x0 = √(l1² − (h − l2)²).
    # The printed test "f1 f2 ≥ 0 and f1(M1⁰v1 + M2⁰v2) ≥ 0" is then 0 ≥ 0, true, and selects
    # the vertex F = |f2| M2⁰; but neither sign of M1 satisfies (2.5) there.
    p = FIG2
    x0 = np.sqrt(p.l1**2 - (p.h - p.l2) ** 2)
    k = force_coefficients(p, x0, 1)
    assert abs(k.f1) < 1e-12, "f1 vanishes at x0 for gamma = +1"
    printed_vertex = (k.f1 * k.f2 >= 0 and k.f1 * (p.M1max * k.v1 + p.M2max * k.v2) >= 0)
    assert printed_vertex
    vertex_ok = [s1 * k.v1 * p.M1max + np.sign(k.f2) * k.v2 * p.M2max >= 0 for s1 in (1, -1)]
    assert not any(vertex_ok), "(2.5) fails at both vertices with M2 = M2⁰ sign f2"
    opt, cf = max_friction(p, x0, 1), max_friction_massless(p, x0, 1)
    assert opt.regime[()] is not Regime.BOX_VERTEX and cf.regime[()] is opt.regime[()]
    # the printed choice overestimates F* by 6 %; the closed form as written here is exact
    assert abs(k.f2) * p.M2max > 1.05 * opt.F
    assert_allclose(cf.F, opt.F, rtol=1e-12, err_msg="(3.15) with sign(0) resolved by (2.5)")


# ------------------------------------------------------------------------------------------
# (3.20)
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("gamma", [1, -1], ids=["gamma+1", "gamma-1"])
@pytest.mark.parametrize("side", [1, -1], ids=["x->+x*", "x->-x*"])
def test_3_20_coefficient_expansions(gamma, side):
    p = FIG2.replace(m1=0.8, m2=0.4)  # f1..n2 do not depend on the masses
    x, eps = _approach(p, side)
    ex, asy = force_coefficients(p, x, gamma), asymptotic_coefficients(p, x, gamma)
    for name in ("f1", "f2", "n1", "n2"):
        err = getattr(ex, name) - getattr(asy, name)
        # the printed remainder O(√ε): the error's log-log slope is ≥ 1/2 (0.45 for the fit)
        assert _slope(eps, err) > 0.45, f"{name}: remainder of (3.20) is not O(sqrt(eps))"
        # and it is a remainder: ≤ 1e-3 of the coefficient already at ε = 1e-7 x*
        assert abs(err[-1]) < 1e-3 * abs(getattr(ex, name)[-1]), f"{name} (3.20) at eps=1e-7 x*"


# ------------------------------------------------------------------------------------------
# (3.21): finite limits at x* and, if μh < x*, at −x*
# ------------------------------------------------------------------------------------------

FINITE = {"kappa<1": FIG2, "kappa>1": FIG2.replace(M2max=30.0), "kappa<1,h=0.2": FIG2.replace(h=0.2)}


@pytest.mark.parametrize("gamma", [1, -1], ids=["gamma+1", "gamma-1"])
@pytest.mark.parametrize("side", [1, -1], ids=["x->+x*", "x->-x*"])
@pytest.mark.parametrize("name", list(FINITE))
def test_3_21_finite_limit_and_its_remainder(name, side, gamma):
    p = FINITE[name]
    assert p.mu * p.h < p.x_star
    x, eps = _approach(p, side)
    ex, asy = max_friction(p, x, gamma), asymptotic_max_friction(p, x, gamma)
    assert all(c is (AsymptoticCase.FORWARD if side > 0 else AsymptoticCase.BACKWARD_FINITE)
               for c in asy.case)
    # the limit is min(1, κ) × the bound (3.12) at ±x*: an independent closed form of (3.21)
    bound = p.M1max * p.mu / abs(side * p.x_star + p.mu * p.h)
    assert_allclose(asy.F, min(1.0, p.kappa) * bound, rtol=1e-14, err_msg="(3.21) = min(1,k)(3.12)")
    err = ex.F - asy.F
    # O(√ε) remainder: log-log slope ≥ 1/2 (0.45 for the fit; it is 1 where the √ε term vanishes)
    assert _slope(eps, err) > 0.45, "remainder of (3.21) F* is not O(sqrt(eps))"
    assert abs(err[-1]) < 1e-3 * asy.F[-1], "F* at eps = 1e-7 x* within 1e-3 of (3.21)"
    for t in ("M1", "M2"):
        # torques converge like √ε too: 1e-3 of the torque limit at ε = 1e-7 x*
        assert abs(getattr(ex, t)[-1] - getattr(asy, t)[-1]) < 1e-3 * p.M1max, f"{t}* limit (3.21)"
    assert all(a is b for a, b in zip(ex.regime, asy.regime, strict=True)), "regime near the end"


def test_printed_3_21_torques_hold_only_at_plus_x_star():
    # printed: M1 → −M2⁰(l1+l2)/l2, M2 → −M2⁰ (κ < 1) for x → x* AND x → −x*. Statics (1.17)
    # at x = −x* with F = μN: M1 = −Fh + N x* = N (x* − μh) > 0, so the sign flips there.
    p = FIG2
    L = p.l2 / (p.l1 + p.l2)
    for side in (1, -1):
        opt = max_friction(p, side * p.x_star * (1 - 1e-10), 1)
        # √ε-convergence: at ε = 1e-10 x* the torques are within 1e-3 N·m of their limits
        assert_allclose([opt.M1, opt.M2], [-side * p.M2max / L, -side * p.M2max], atol=1e-3,
                        err_msg=f"(3.21) torques with sign -sign(x), x -> {side:+d} x*")


def test_3_21_on_random_legs():
    # 300 random massless legs away from the critical μh = x* (where the expansion is not uniform)
    rng = np.random.default_rng(5)
    legs = 0
    while legs < 300:
        l1, l2 = rng.uniform(0.05, 1.0, 2)
        p = LegParams.uniform_rods(l1=l1, l2=l2, h=(l1 + l2) * rng.uniform(0.05, 0.95),
                                   mu=rng.uniform(0.05, 2.0), M1max=rng.uniform(0.5, 100.0),
                                   M2max=rng.uniform(0.5, 100.0))
        if abs(p.mu * p.h - p.x_star) < 0.1 * p.x_star:
            continue
        legs += 1
        sides = [1, -1] if p.mu * p.h < p.x_star else [1]
        for side, gamma in ((s, g) for s in sides for g in (1, -1)):
            x = side * p.x_star * (1 - np.logspace(-4, -8, 9))
            eps = p.x_star - np.abs(x)
            ex = max_friction(p, x, gamma).F
            asy = asymptotic_max_friction(p, x, gamma).F[0]
            # remainder c√ε + c'ε: err/√ε = c + c'√ε stays bounded as ε drops 1e4×, so its
            # largest size over the closer half is ≤ 2.5× that over the farther half even if n
            # changes sign there (linear in √ε); a wrong leading term makes it grow 100×. The
            # floor 1e-4 F/√x* is 10× the round-off of F* (~1e-17/(ε/x*) relative).
            rem = np.abs(ex - asy) / np.sqrt(eps)
            floor = 1e-4 * asy / np.sqrt(p.x_star)
            assert rem[5:].max() <= 2.5 * rem[:5].max() + floor, f"(3.21) remainder, leg {p}"


# ------------------------------------------------------------------------------------------
# (3.22): F* → ∞ as x → −x* when μh > x*
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("gamma", [1, -1], ids=["gamma+1", "gamma-1"])
@pytest.mark.parametrize("mu", [1.5, 3.0], ids=["mu=1.5", "mu=3"])
def test_3_22_growth_exponent_is_minus_one_half(mu, gamma):
    p = FIG2.replace(mu=mu)
    assert p.mu * p.h > p.x_star
    x, eps = _approach(p, -1)
    ex, asy = max_friction(p, x, gamma), asymptotic_max_friction(p, x, gamma)
    assert all(c is AsymptoticCase.BACKWARD_UNBOUNDED for c in asy.case)
    # log-log slope of F* over 4 decades: −1/2 (an O(1) term biases it by < 0.01); printed: −1
    slope = _slope(eps, ex.F)
    assert abs(slope + 0.5) < 0.01, f"growth exponent of F* is {slope:.4f}, expected -0.5"
    # the leading coefficient C = √(x*/(2 l1 l2)) (M1⁰ l2/(l1+l2) + M2⁰): F*√ε = C + O(√ε);
    # the O(1) remainder (~100 N here) times √ε = 1.5e-4 m^(1/2) bounds the error by ~2e-4 C
    L = p.l2 / (p.l1 + p.l2)
    lead = np.sqrt(p.x_star / (2 * p.l1 * p.l2)) * (p.M1max * L + p.M2max)
    assert_allclose(ex.F[-1] * np.sqrt(eps[-1]), lead, rtol=5e-4, err_msg="(3.22) coefficient")
    # the remainder is O(1) and tends to γ M1⁰ h/(l1+l2)² (from |f1| = γh/r² + ... in (3.19));
    # it converges like √ε (~0.05 N at ε = 1e-7 x*), plus round-off 1e-10 of F* (A² ∝ ε)
    rem = ex.F - asy.F
    assert_allclose(rem[-1], gamma * p.M1max * p.h / (p.l1 + p.l2) ** 2,
                    atol=0.05 + 1e-10 * ex.F[-1], err_msg="O(1) remainder of (3.22)")
    # the printed law x*/(2 l1 l2 ε)(...) would be 1/√ε times too large: off by > 10× here
    printed = p.x_star / (2 * p.l1 * p.l2 * eps) * (p.M1max * L + p.M2max)
    assert np.all(printed[-5:] > 10 * ex.F[-5:])
    # torques: the box vertex M1 = −γ M1⁰, M2 = γ M2⁰ (printed: −M1⁰, M2⁰ for either γ), exact
    assert np.all(ex.regime == Regime.BOX_VERTEX)
    assert_allclose([ex.M1[-1], ex.M2[-1]], [-gamma * p.M1max, gamma * p.M2max], rtol=0,
                    err_msg="(3.22) torques")
    assert_allclose([asy.M1[-1], asy.M2[-1]], [ex.M1[-1], ex.M2[-1]], rtol=0)


@pytest.mark.parametrize("gamma", [1, -1], ids=["gamma+1", "gamma-1"])
def test_critical_mu_h_equals_x_star(gamma):
    # μh = x* (to 1 ulp): F* still → ∞ like ε^(−1/2) (the paper's 3°), but for γ = +1 with a
    # different coefficient than (3.22): μ M2⁰ (l1+l2)²/((μx* + h)√(2 l1 l2 x* ε)), M1 → 0
    p = FIG2.replace(mu=FIG2.x_star / FIG2.h)
    x, eps = _approach(p, -1)
    ex, asy = max_friction(p, x, gamma), asymptotic_max_friction(p, x, gamma)
    assert all(c is AsymptoticCase.BACKWARD_CRITICAL for c in asy.case)
    assert abs(_slope(eps, ex.F) + 0.5) < 0.01, "growth exponent at mu h = x*"
    # relative error O(√ε): 1e-3 at ε = 1e-7 x*
    assert_allclose(ex.F[-1], asy.F[-1], rtol=1e-3, err_msg="critical leading term")
    assert all(a is b for a, b in zip(ex.regime, asy.regime, strict=True))
    assert abs(ex.M1[-1] - asy.M1[-1]) < 1e-3 * p.M1max and ex.M2[-1] == asy.M2[-1]


def test_asymptotic_case_selection_and_bad_input():
    assert asymptotic_case(FIG2, 0.1)[()] is AsymptoticCase.FORWARD
    assert asymptotic_case(FIG2, -0.1)[()] is AsymptoticCase.BACKWARD_FINITE
    assert asymptotic_case(FIG2.replace(mu=2.0), -0.1)[()] is AsymptoticCase.BACKWARD_UNBOUNDED
    assert AsymptoticCase.BACKWARD_UNBOUNDED.leading_exponent == -0.5
    with pytest.raises(InvalidParameterError, match=r"\(3.20\)-\(3.22\).*massless"):
        asymptotic_max_friction(FIG2.replace(m2=0.3), 0.2, 1)
    with pytest.raises(SingularConfigurationError, match="sin q2"):
        asymptotic_coefficients(FIG2, FIG2.x_star, 1)
    with pytest.raises(UnreachableFootError, match=r"\(1.24\)"):
        asymptotic_max_friction(FIG2, [0.2, 0.3], 1)
    with pytest.raises(InvalidParameterError, match="gamma"):
        asymptotic_max_friction(FIG2, 0.2, 0)
