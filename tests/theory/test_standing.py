"""Tests of theory/standing.py against an independent sympy derivation of the model.

The oracle: the body (mass M, centre of mass C, central inertia J_C) turns about the fixed hip
O = (0, H); the leg is massless with its foot fixed at S = (d, 0). The angular momentum of body +
leg about S changes only by gravity's torque about S (the ground force acts at S), which gives the
equation of motion without the unknown hip torque. Newton for the whole system gives the ground
force R_S = M(a_C − g); the body's angular momentum about O gives the hip torque on the body,
Q = J θ̈ − Mgρ sin θ. Nothing below uses the paper's formulas or the module's derivation path.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose

from theory import standing
from theory.errors import InvalidParameterError

# physical parameter sets (SI): (M kg, rho m, J_C kg m^2, d m, H m); readable ids
PARAMS = {
    "small-leg": standing.BipedParams(20.0, 0.3, 0.9, 0.05, 0.4),
    "long-leg": standing.BipedParams(35.0, 0.2, 0.3, 0.15, 0.9),
    "wide-support": standing.BipedParams(10.0, 0.25, 0.05, 0.4, 0.3),
    "point-mass": standing.BipedParams(5.0, 0.5, 0.0, 0.2, 0.6),
}


@functools.cache
def sympy_oracle():
    """Lambdified SI laws (θ̈, Q_body, R_y, R_z) as functions of (θ, θ̇, M, ρ, J_C, d, H, g)."""
    t = sp.symbols("t")
    M, rho, JC, d, H, g = sp.symbols("M rho J_C d H g", positive=True)
    th = sp.Function("theta")(t)
    O = sp.Matrix([0, H])
    S = sp.Matrix([d, 0])
    C = O + rho * sp.Matrix([-sp.sin(th), sp.cos(th)])
    vC = C.diff(t)
    aC = vC.diff(t)

    def cross(a, b):
        return a[0] * b[1] - a[1] * b[0]

    grav = sp.Matrix([0, -M * g])
    L_S = JC * th.diff(t) + M * cross(C - S, vC)          # angular momentum about S
    eom = sp.Eq(L_S.diff(t), cross(C - S, grav))           # only gravity has a torque about S
    thdd_sym = sp.solve(eom, th.diff(t, 2))[0]
    x, v, a = sp.symbols("x v a")
    subs = {th.diff(t, 2): a, th.diff(t): v}
    thdd = sp.simplify(thdd_sym.subs(subs).subs(th, x))
    R_S = (M * aC - grav).subs(subs).subs(th, x)           # Newton, massless leg
    R_S = R_S.subs(a, thdd)
    J = JC + M * rho**2
    Q_body = (J * a - cross(C - O, grav).subs(th, x)).subs(a, thdd)   # J θ̈ = τ_grav + Q
    args = (x, v, M, rho, JC, d, H, g)
    return {name: sp.lambdify(args, expr, "numpy")
            for name, expr in (("thdd", thdd), ("Q", Q_body), ("Ry", R_S[0]), ("Rz", R_S[1]))}


def _states(n: int = 40, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-2 * np.pi, 0.0, n), rng.uniform(-3.0, 3.0, n)  # θ (rad), θ' (per τ)


@pytest.mark.parametrize("name", PARAMS)
def test_pointwise_laws_match_sympy_newton_euler(name):
    """θ'', q (on the body), R_y, R_z of the module equal the sympy angular-momentum/Newton
    derivation, after converting SI ↔ (1.1) with the module's to_si/to_nondimensional."""
    p = PARAMS[name]
    j, delta, h = p.nondimensional()
    theta, omega = _states()
    phi = np.asarray(standing.Phi(theta, j, delta, h))
    keep = np.abs(phi) > 0.05          # away from the critical angles, where both sides blow up
    theta, omega = theta[keep], omega[keep]
    oracle = sympy_oracle()
    si = standing.to_si(p, omega=omega)
    args = (theta, si.omega, p.M, p.rho, p.J_C, p.d, p.H, p.g)
    T = p.time_scale
    # θ̈ (rad/s²) → θ'' = T² θ̈; Q (N m) → q; R_S (N) → R. rtol 1e-10: double round-off only.
    nd = standing.to_nondimensional(p, Q=oracle["Q"](*args), R_S=np.stack([oracle["Ry"](*args),
                                                                             oracle["Rz"](*args)]))
    assert_allclose(standing.theta_ddot(theta, omega, j, delta, h), oracle["thdd"](*args) * T**2,
                    rtol=1e-10, atol=1e-10, err_msg="theta'' of (1.2)")
    assert_allclose(standing.hip_torque(theta, omega, j, delta, h), nd.q, rtol=1e-10, atol=1e-10,
                    err_msg="hip torque q on the body")
    assert_allclose(standing.horizontal_reaction(theta, omega, j, delta, h), nd.R[0], rtol=1e-10,
                    atol=1e-10, err_msg="horizontal reaction R_y")
    assert_allclose(standing.vertical_reaction(theta, omega, j, delta, h), nd.R[1], rtol=1e-10,
                    atol=1e-10, err_msg="vertical reaction R_z")


def test_phi_derivatives_match_sympy():
    """dPhi, d2Phi are the symbolic derivatives of (1.3); 1e-12: round-off of sin/cos."""
    x, j, dl, h = sp.symbols("x j delta h")
    phi = j + h * sp.cos(x) + dl * sp.sin(x)
    f1 = sp.lambdify((x, j, dl, h), phi.diff(x))
    f2 = sp.lambdify((x, j, dl, h), phi.diff(x, 2))
    theta, _ = _states()
    for j_, d_, h_ in [(1.0, 0.3, 0.8), (2.5, 1.4, 3.0)]:
        assert_allclose(standing.dPhi(theta, j_, d_, h_), f1(theta, j_, d_, h_), atol=1e-12,
                        err_msg="dPhi/dtheta")
        assert_allclose(standing.d2Phi(theta, j_, d_, h_), f2(theta, j_, d_, h_), atol=1e-12,
                        err_msg="d2Phi/dtheta2")


def test_F_potential_is_the_sympy_integral_with_2j_prefactor():
    """F(θ) = 2j ∫₀^θ Φ(δ + sin) equals sympy's integral (1e-12: round-off), and the first
    integral c = (Φθ')² − F is constant along (1.2): its symbolic τ-derivative vanishes."""
    x, u, j, dl, h, v = sp.symbols("x u j delta h v")
    phi = lambda y: j + h * sp.cos(y) + dl * sp.sin(y)  # noqa: E731
    F = 2 * j * sp.integrate(phi(u) * (dl + sp.sin(u)), (u, 0, x))
    fF = sp.lambdify((x, j, dl, h), F)
    theta, omega = _states()
    for j_, d_, h_ in [(1.0, 0.3, 0.8), (2.5, 1.4, 3.0), (1.7, 0.0, 1.2)]:
        assert_allclose(standing.F_potential(theta, j_, d_, h_), fF(theta, j_, d_, h_), atol=1e-11,
                        err_msg="F(theta) of (1.4)")
    # dc/dτ = ∂c/∂θ θ' + ∂c/∂θ' θ'' with θ'' from (1.2): must simplify to 0
    c = (phi(x) * v) ** 2 - F
    a = (j * (dl + sp.sin(x)) - phi(x).diff(x) * v**2) / phi(x)
    assert sp.simplify(c.diff(x) * v + c.diff(v) * a) == 0


@pytest.mark.parametrize("name", PARAMS)
def test_si_conversion_round_trip(name):
    """to_nondimensional(to_si(x)) = x (1e-14 relative: two multiplications), and τ=1 is
    √(J/(Mρg)) seconds by definition (1.1)."""
    p = PARAMS[name]
    tau, om, q, R = np.array([0.0, 1.5, 7.0]), np.array([-2.0, 0.1, 3.0]), np.array([0.3]), 1.25
    si = standing.to_si(p, tau=tau, omega=om, q=q, R=R)
    back = standing.to_nondimensional(p, t=si.t, omega=si.omega, Q=si.Q, R_S=si.R_S)
    for label, a, b in (("tau", back.tau, tau), ("omega", back.omega, om), ("q", back.q, q),
                        ("R", back.R, R)):
        assert_allclose(a, b, rtol=1e-14, err_msg=f"round trip of {label}")
    assert_allclose(standing.to_si(p, tau=1.0).t, np.sqrt(p.J / (p.M * p.rho * p.g)), rtol=1e-15,
                    err_msg="time scale")
    assert_allclose(standing.to_si(p, R=1.0).R_S, p.M * p.g, rtol=1e-15, err_msg="force scale Mg")
    assert standing.to_si(p).t is None


def test_params_nondimensional_and_J():
    """j = 1 + J_C/(Mρ²), δ = d/ρ, h = H/ρ (1.1); J = J_C + Mρ² (parallel axes)."""
    p = standing.BipedParams(20.0, 0.3, 0.9, 0.05, 0.4)
    assert_allclose(p.nondimensional(), (1 + 0.9 / (20 * 0.09), 0.05 / 0.3, 0.4 / 0.3), rtol=1e-15,
                    err_msg="(j, delta, h)")
    assert_allclose(p.J, 0.9 + 20 * 0.09, rtol=1e-15, err_msg="J about O")
    assert p.leg_mass_kg == pytest.approx(0.02)
    assert standing.BipedParams(20.0, 0.3, 0.9, 0.05, 0.4, leg_mass=0.5).leg_mass_kg == 0.5


@pytest.mark.parametrize("field,value", [("M", -1.0), ("rho", 0.0), ("J_C", -0.1), ("d", -0.05),
                                         ("H", 0.0), ("g", -9.81), ("mu", 0.0), ("leg_mass", -1.0),
                                         ("M", float("nan"))])
def test_bad_params_raise_typed_error_naming_field(field, value):
    base = dict(M=20.0, rho=0.3, J_C=0.9, d=0.05, H=0.4)
    base[field] = value
    with pytest.raises(InvalidParameterError, match=field):
        standing.BipedParams(**base)


@pytest.mark.parametrize("j,delta,h,name", [(0.9, 0.3, 1.0, "j"), (1.5, -0.1, 1.0, "delta"),
                                            (1.5, 0.3, 0.0, "h"), (1.5, float("inf"), 1.0, "delta")])
def test_bad_nondimensional_input_raises(j, delta, h, name):
    with pytest.raises(InvalidParameterError, match=name):
        standing.vertical_reaction(-1.0, 0.5, j, delta, h)


def test_reactions_at_stationary_points_equal_weight():
    """At rest at sin θ = −δ (2.2), θ'' = 0 so the ground carries the weight: R_z = 1, R_y = 0,
    and the hip torque on the body balances gravity, q = −sin θ = δ (1e-12: round-off)."""
    j, delta, h = 1.6, 0.4, 0.9
    th = np.array([-np.pi + np.arcsin(delta), -np.arcsin(delta)])
    assert_allclose(standing.vertical_reaction(th, 0.0, j, delta, h), 1.0, atol=1e-12, err_msg="R_z")
    assert_allclose(standing.horizontal_reaction(th, 0.0, j, delta, h), 0.0, atol=1e-12, err_msg="R_y")
    assert_allclose(standing.hip_torque(th, 0.0, j, delta, h), delta, atol=1e-12, err_msg="q")


def _printed_laws(theta, omega, j, delta, h):
    """The paper's printed (1.5), (1.7), (1.8) transcribed literally (for the errata evidence)."""
    s, c = np.sin(theta), np.cos(theta)
    phi, dphi, d2phi = j + h * c + delta * s, -h * s + delta * c, -h * c - delta * s
    tdd = (j * (delta + s) - dphi * omega**2) / phi
    q15 = -delta + (omega**2 * dphi - tdd * d2phi) / j
    q17 = s - (j * (delta + s) - omega**2 * dphi) / phi
    rz18 = (j * (j - 1) + j * c * (h + c) + omega**2 * (h + j * c)) / (j * phi)
    rz16 = 1 - (omega**2 * c + tdd * s) / j
    return q15, q17, rz16, rz18


@pytest.mark.parametrize("name", PARAMS)
def test_printed_q_is_the_torque_on_the_leg(name):
    """Printed (1.5) and (1.7) agree with each other and equal −q_body: they give the torque on
    the LEG, not on the body as the text says (errata). 1e-10: round-off."""
    j, delta, h = PARAMS[name].nondimensional()
    theta, omega = _states(seed=1)
    keep = np.abs(np.asarray(standing.Phi(theta, j, delta, h))) > 0.05
    theta, omega = theta[keep], omega[keep]
    q15, q17, _, _ = _printed_laws(theta, omega, j, delta, h)
    q = standing.hip_torque(theta, omega, j, delta, h)
    assert_allclose(q15, -q, rtol=1e-10, atol=1e-10, err_msg="printed (1.5) vs -q_body")
    assert_allclose(q17, -q, rtol=1e-10, atol=1e-10, err_msg="printed (1.7) vs -q_body")
    assert np.max(np.abs(q15 - q)) > 0.1    # and the body's torque is genuinely different


@pytest.mark.parametrize("name", PARAMS)
def test_printed_1_8_has_wrong_sign_of_omega_term(name):
    """(1.6) is right; (1.8) as printed (+θ'²(h + j cos θ)) is not (1.6) with (1.2) substituted,
    the module's (−θ'²) is. 1e-10: round-off."""
    j, delta, h = PARAMS[name].nondimensional()
    theta, omega = _states(seed=2)
    keep = np.abs(np.asarray(standing.Phi(theta, j, delta, h))) > 0.05
    theta, omega = theta[keep], omega[keep]
    _, _, rz16, rz18 = _printed_laws(theta, omega, j, delta, h)
    assert_allclose(standing.vertical_reaction(theta, omega, j, delta, h), rz16, rtol=1e-10, atol=1e-10,
                    err_msg="R_z vs printed (1.6)")
    assert np.max(np.abs(rz18 - rz16)) > 0.1
