"""theory.spatial_walking: the point-mass spatial walk (§5, last paragraph)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from legval.theory import spatial_walking as sw
from legval.theory import standing, walking
from legval.theory.errors import InvalidParameterError, UnreachableFootError

DELTA, H_ND, W = 0.5, 1.0, 0.2


def test_ground_force_on_S_to_C_gives_1_2_with_j_1_independent_of_X() -> None:
    """Point mass M at C = O + ρ(0, −sin θ, cos θ), O = (X, 0, H), foot S = (X_S, d, 0);
    M C̈ = M g + λ(C − S) (the moment balance about S of the massless legs and rod). In the units
    (1.1) with j = 1 (τ = t√(g/ρ), lengths in ρ, forces in Mg): C = (x, −sin θ, h + cos θ),
    C̈ = (x'', −cos θ θ'' + sin θ θ'², −sin θ θ'' − cos θ θ'²), g = (0, 0, −1)."""
    q, w, a, x, xs, xdd, lam = sp.symbols("theta omega alpha x x_S xdd lambda", real=True)
    delta, h = sp.symbols("delta h", positive=True)
    C = sp.Matrix([x, -sp.sin(q), h + sp.cos(q)])
    S = sp.Matrix([xs, delta, 0])
    acc = sp.Matrix([xdd, -sp.cos(q) * a + sp.sin(q) * w**2, -sp.sin(q) * a - sp.cos(q) * w**2])
    eqs = acc - sp.Matrix([0, 0, -1]) - lam * (C - S)
    # Z gives λ; Y then gives θ'' — neither involves x or x_S (independence of the lateral motion)
    lam_z = sp.solve(eqs[2], lam)[0]
    dd = sp.solve(eqs[1].subs(lam, lam_z), a)[0]
    assert not dd.has(x) and not dd.has(xs)
    phi = 1 + h * sp.cos(q) + delta * sp.sin(q)
    paper = ((delta + sp.sin(q)) - sp.diff(phi, q) * w**2) / phi            # (1.2), j = 1
    assert _is_zero(dd - paper, q)
    # the multiplier: λ = (cos θ − θ'²)/Φ (theory.spatial_walking.stiffness, (S1))
    assert _is_zero(lam_z.subs(a, dd) - (sp.cos(q) - w**2) / phi, q)
    # X: x'' = λ(x − x_S), a pendulum over the foot driven by the lateral λ only
    assert sp.expand(sp.solve(eqs[0], xdd)[0] - lam * (x - xs)) == 0


def _is_zero(expr: sp.Expr, q: sp.Symbol) -> bool:
    """Exact test of a rational expression in sin θ, cos θ: its numerator reduced modulo
    sin² + cos² − 1 vanishes (much faster than sympy.simplify)."""
    s, c = sp.symbols("s c")
    num = sp.numer(sp.together(expr.subs({sp.sin(q): s, sp.cos(q): c})))
    return sp.expand(sp.rem(sp.expand(num), s**2 + c**2 - 1, s)) == 0


@pytest.mark.parametrize("h", [0.5, 1.0, 1.5], ids=["h=0.5", "h=1", "h=1.5"])
def test_stiffness_at_one_state_is_stiffness(h: float) -> None:
    """The per-step form does the same operations as the vectorized one: equal bits, also where
    Φ is exactly 0 in floating point (δ = 1, θ = −π/2: 1 + h·cos θ rounds to 1), both giving −inf."""
    rng = np.random.default_rng(5)
    delta = 1.2
    theta = np.concatenate([rng.uniform(-math.pi, math.pi, 500), [0.0, -math.pi / 2]])
    omega = rng.normal(0.0, 1.5, theta.size)
    expected = sw.stiffness(theta, omega, delta, h)
    got = np.array([sw.stiffness_at(t, w, delta, h) for t, w in zip(theta, omega, strict=True)])
    np.testing.assert_array_equal(got, expected, err_msg="stiffness_at vs stiffness")
    assert sw.stiffness(-math.pi / 2, 0.3, 1.0, h) == -math.inf, "Φ = 0 exactly: k = −inf"
    assert sw.stiffness_at(-math.pi / 2, 0.3, 1.0, h) == -math.inf


def test_lateral_reactions_and_hip_torque_are_the_planar_laws_with_j_1() -> None:
    # numeric: R_Y, R_Z of R = λ(C − S) equal theory.standing's reactions at j = 1, and the hip
    # torque about X on the body, ((C − O) × R)_X/(Mgρ), equals standing.hip_torque (q = θ'' − sin θ)
    th = np.linspace(-0.5, 0.4, 7)
    om = np.linspace(-0.3, 0.35, 7)
    xi = np.linspace(-0.4, 0.4, 7)
    rx, ry, rz = sw.ground_force(th, om, xi, DELTA, H_ND)
    # 1e-12: the same closed forms rearranged, rounding only
    np.testing.assert_allclose(rz, standing.vertical_reaction(th, om, 1.0, DELTA, H_ND), rtol=1e-12)
    np.testing.assert_allclose(ry, standing.horizontal_reaction(th, om, 1.0, DELTA, H_ND),
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(rx, rz * xi / (H_ND + np.cos(th)), rtol=1e-12)
    q_body = (-np.sin(th)) * rz - np.cos(th) * ry                     # (C − O)/ρ = (0, −sin θ, cos θ)
    np.testing.assert_allclose(q_body, standing.hip_torque(th, om, 1.0, DELTA, H_ND), rtol=1e-10, atol=1e-12)


def test_stance_time_is_the_glued_step_time_and_transfer_is_symmetric() -> None:
    st = sw.stance(DELTA, H_ND, W)
    # 1e-9: two quadratures at relative tolerance 1e-12 (DOP853 vs Gauss–Kronrod)
    assert st.step_time == pytest.approx(walking.step_time(1.0, DELTA, H_ND, W), rel=1e-9)
    P = st.transfer
    # Liouville (trace-free system): det P = 1; k even about mid-stance: P11 = P22; 1e-9 from the
    # 1e-12 integration over a stance with |P| ~ 2
    assert np.linalg.det(P) == pytest.approx(1.0, abs=1e-9)
    assert P[0, 0] == pytest.approx(P[1, 1], rel=1e-9)
    assert st.ratio == pytest.approx((P[1, 1] - 1) / P[1, 0], rel=1e-9)


def test_symmetric_placement_gives_exit_speed_equal_to_entry_speed() -> None:
    st = sw.stance(DELTA, H_ND, W)
    v_e = 0.3
    alpha = st.ratio * v_e

    def rhs(_t, y):
        th, om, x, v = y
        k = float(sw.stiffness(th, om, DELTA, H_ND))
        return [om, float(standing.theta_ddot(th, om, 1.0, DELTA, H_ND)), v, k * x]

    sol = solve_ivp(rhs, (0.0, st.step_time), [0.0, -W, -alpha, v_e], method="DOP853", rtol=1e-12,
                    atol=1e-14, dense_output=True)
    # exit state (+α, ξ'_e) and ξ = 0 at mid-stance; 1e-8: an independent integration at 1e-12
    assert sol.y[2, -1] == pytest.approx(alpha, rel=1e-8)
    assert sol.y[3, -1] == pytest.approx(v_e, rel=1e-8)
    assert sol.sol(0.5 * st.step_time)[2] == pytest.approx(0.0, abs=1e-9)
    assert sw.placement_for_speed(st.transfer, v_e, v_e) == pytest.approx(alpha, rel=1e-12)
    xi, xid = st.speed_profile(v_e)
    assert xi[0] == pytest.approx(-alpha, rel=1e-9) and xid[-1] == pytest.approx(v_e, rel=1e-9)


def test_gait_mean_speed_is_4a_over_T() -> None:
    p = standing.BipedParams(10.0, 0.4, 0.0, 0.2, 0.4)
    g = sw.gait(p, W / p.time_scale, 1.0)
    # the definitions: a = V T/4 with T = theory.walking.period; exact up to rounding
    assert g.period == pytest.approx(walking.period(1.0, DELTA, H_ND, W) * p.time_scale, rel=1e-12)
    assert 4 * g.foot_offset / g.period == pytest.approx(1.0, rel=1e-12)
    assert g.step_length / g.step_time == pytest.approx(1.0, rel=1e-12)
    assert g.entry_speed > 1.0 > g.mid_speed        # fastest at the switches, slowest at mid-stance
    assert g.leg_length_max == pytest.approx(math.sqrt(g.foot_offset**2 + 0.2**2 + 0.4**2), rel=1e-12)
    # in place the friction needed is δ/(h + 1) at θ = 0 (C straight above O, S at d): 1e-9
    assert g.friction_in_place == pytest.approx(DELTA / (H_ND + 1.0), rel=1e-9)
    assert g.friction_at_speed > g.friction_in_place


def test_friction_needed_is_the_force_ratio() -> None:
    th, om, xi = 0.1, 0.2, 0.3
    rx, ry, rz = sw.ground_force(th, om, xi, DELTA, H_ND)
    assert sw.friction_needed(th, xi, DELTA, H_ND) == pytest.approx(math.hypot(rx, ry) / rz, rel=1e-12)


@pytest.mark.parametrize("delta, h", [(0.5, 1.0), (1.0, 0.5), (1.5, 1.0), (3.0, 2.0), (1.2, 0.7)])
def test_j_1_admits_only_types_1_and_4(delta: float, h: float) -> None:
    kind = sw.control_type(delta, h)
    assert kind in (walking.ControlType.ONE, walking.ControlType.FOUR)
    assert (kind is walking.ControlType.ONE) == (delta <= 1)
    # p(cos θ) of (5.3) is a perfect square at j = 1: never negative (type 2° impossible)
    th = np.linspace(-math.pi, 0, 101)
    np.testing.assert_allclose(walking.p_cos(th, 1.0, h), 3 * (np.cos(th) + h) ** 2, rtol=1e-12, atol=1e-12)
    if h >= 1 or delta <= 1:            # where theory.walking can bracket δ_p at j = 1
        assert walking.control_type(1.0, delta, h) is kind


@pytest.mark.parametrize("delta, h", [(0.5, 0.7), (1.2, 0.7), (0.5, 1.0), (1.2, 1.5)],
                         ids=["1-h0.7", "4-h0.7", "1-h1", "4-h1.5"])
def test_closed_form_type_at_j_1_is_the_planar_type(delta: float, h: float) -> None:
    """At j = 1 the closed form (1° for δ ≤ 1, 4° for δ > 1) agrees with theory.walking.control_type,
    whose δ_p(1, h) = √(1 − h²) lies on the end of its own bracket for h < 1."""
    assert sw.control_type(delta, h) is walking.control_type(1.0, delta, h)


def test_typed_errors() -> None:
    with pytest.raises(InvalidParameterError, match="j = J/"):
        sw.check_point_mass(1.1)
    p = standing.BipedParams(10.0, 0.4, 0.0, 0.2, 0.4)
    with pytest.raises(InvalidParameterError, match="j = J/"):
        sw.gait(p.replace(J_C=0.1), 1.0, 0.5)
    with pytest.raises(UnreachableFootError, match="length limit"):
        sw.gait(p, W / p.time_scale, 5.0, leg_length_max=0.6)
    with pytest.raises(InvalidParameterError, match="speed"):
        sw.gait(p, W / p.time_scale, True)
    with pytest.raises(InvalidParameterError, match="speed"):
        sw.gait(p, W / p.time_scale, -0.1)
    with pytest.raises(InvalidParameterError, match="omega0"):
        sw.gait(p, math.nan, 0.5)
    # j = 1 has types 1° and 4° only, whose region of controllability is the oscillation region:
    # an amplitude beyond it is refused as outside the oscillation region
    with pytest.raises(InvalidParameterError, match="oscillation region"):
        sw.stance(DELTA, H_ND, 0.9)
    with pytest.raises(InvalidParameterError, match="h < 1"):
        sw.stance(1.2, 0.7, 0.1)
