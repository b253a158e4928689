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
import math

import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

from legval.theory import standing
from legval.theory.errors import InvalidParameterError, LiftOffAtStartError
from legval.theory.standing import orbits as orbits_module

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
    thdd = thdd_sym.subs(subs).subs(th, x)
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


# ============================================================================================
# §2: stationary and critical points, stability, (2.8), (2.9) — against direct numerics
# ============================================================================================
TWO_PI = 2 * np.pi


def _roots_on_grid(fun, lo=-TWO_PI, hi=0.0, n=19997):
    """All sign changes of fun on [lo, hi], refined by brentq (the numerical oracle)."""
    x = np.linspace(lo, hi, n)
    y = fun(x)
    idx = np.nonzero(np.sign(y[:-1]) * np.sign(y[1:]) < 0)[0]
    return np.array([brentq(fun, x[i], x[i + 1], xtol=1e-14) for i in idx])


def _lambda2_fd(theta, j, delta, h, eps=1e-6):
    """∂θ''/∂θ at (θ, 0) by central differences: the linearization eigenvalue squared."""
    return (standing.theta_ddot(theta + eps, 0.0, j, delta, h)
            - standing.theta_ddot(theta - eps, 0.0, j, delta, h)) / (2 * eps)


JDH = {"a-small": (1.5, 0.3, 0.8), "b-spin": (2.0, 1.3, 0.6), "v-crit": (1.2, 1.5, 1.0),
       "g-stable": (1.2, 0.5, 1.1), "d-unstable": (1.2, 0.3, 1.6), "j1-d": (1.0, 0.4, 1.2)}


@pytest.mark.parametrize("name", JDH)
def test_stationary_points_are_roots_of_the_rhs(name):
    """(2.2): θ'' = 0 at rest, in the stated intervals; one lower (cos < 0) and one upper point.
    The numerical roots of δ + sin θ on [−2π, 0] are the same points (mod 2π). 1e-12: round-off."""
    j, delta, h = JDH[name]
    pts = standing.stationary_points(j, delta)
    roots = _roots_on_grid(lambda t: delta + np.sin(t))
    if delta > 1:
        assert pts.size == 0 and roots.size == 0
        return
    assert_allclose(standing.theta_ddot(pts, 0.0, j, delta, h), 0.0, atol=1e-12, err_msg="theta''")
    assert -np.pi <= pts[0] <= -np.pi / 2 and -np.pi / 2 <= pts[1] <= 0
    assert_allclose(np.sort(np.mod(pts, TWO_PI)), np.sort(np.mod(roots, TWO_PI)), atol=1e-10,
                    err_msg="stationary points vs numerical roots")


@pytest.mark.parametrize("name", JDH)
def test_critical_points_are_roots_of_phi(name):
    """(2.1): Φ(θ*) = 0 (1e-12), θ*₁ ∈ [−3π/2, −π/2] with Φ' < 0, θ*₂ ∈ [−π, 0] with Φ' > 0, and
    they are all the numerical roots of Φ on a period."""
    j, delta, h = JDH[name]
    crit = standing.critical_points(j, delta, h)
    roots = _roots_on_grid(lambda t: np.asarray(standing.Phi(t, j, delta, h)))
    assert crit.size == roots.size
    if crit.size == 0:
        assert np.hypot(delta, h) < j
        return
    assert_allclose(standing.Phi(crit, j, delta, h), 0.0, atol=1e-12, err_msg="Phi(theta*)")
    assert -1.5 * np.pi <= crit[0] <= -0.5 * np.pi and -np.pi <= crit[1] <= 0
    assert standing.dPhi(crit[0], j, delta, h) < 0 < standing.dPhi(crit[1], j, delta, h)
    assert_allclose(np.sort(np.mod(crit, TWO_PI)), np.sort(np.mod(roots, TWO_PI)), atol=1e-10,
                    err_msg="critical points vs numerical roots of Phi")


def _numeric_portrait(j, delta, h):
    """Portrait letter from numerics only: roots of δ + sin θ and of Φ on a grid, and the sign of
    the finite-difference linearization at the lower stationary point."""
    stat = _roots_on_grid(lambda t: delta + np.sin(t), n=4001)
    phi_min = minimize_scalar(lambda t: float(standing.Phi(t, j, delta, h)), bounds=(-TWO_PI, 0),
                              method="bounded", options={"xatol": 1e-12}).fun
    phi_min = min(phi_min, float(np.min(standing.Phi(np.linspace(-TWO_PI, 0, 4001), j, delta, h))))
    crit = phi_min <= 0
    if stat.size == 0:
        return "v" if crit else "b"
    lower = [t for t in stat if np.cos(t) < 0][0]
    stable = _lambda2_fd(lower, j, delta, h) < 0
    if not stable:
        return "d"
    return "g" if crit else "a"


@pytest.mark.parametrize("j", [1.0, 1.3, 1.9, 3.0])
def test_classification_matches_numerics_on_a_grid(j):
    """classify() equals the portrait read off direct numerics on a (δ, h) grid; grid points
    within 2e-3 of a boundary surface (δ = 1, r = j, (2.6)) are skipped (grid resolution)."""
    checked = 0
    for delta in np.linspace(0.02, 2.0, 23):
        for h in np.linspace(0.05, 3.0, 23):
            near = (abs(delta - 1) < 2e-3 or abs(np.hypot(delta, h) - j) < 2e-3
                    or (delta < 1 and abs(h - standing.stability_bound_h(j, delta)) < 2e-3))
            if near:
                continue
            checked += 1
            assert standing.classify(j, delta, h).value == _numeric_portrait(j, delta, h), (j, delta, h)
    assert checked > 400


@pytest.mark.parametrize("name", [n for n in JDH if JDH[n][1] < 1])
def test_upper_equilibrium_always_unstable_and_2_6_is_stability(name):
    """The linearization (2.3) coefficient equals the finite-difference one (1e-6: FD error);
    the upper point is a saddle; the lower is a centre iff (2.6)."""
    j, delta, h = JDH[name]
    pts = standing.stationary_points(j, delta)
    lam2 = standing.linear_coefficient(j, delta, h)
    assert_allclose(lam2, [_lambda2_fd(t, j, delta, h) for t in pts], rtol=1e-6,
                    err_msg="linearization (2.3)")
    assert lam2[1] > 0
    assert (lam2[0] < 0) == standing.lower_equilibrium_stable(j, delta, h)


def test_2_8_and_2_6_are_the_same_condition():
    """For δ < 1, r > j: δ + sin θ*₂ > 0 (finite passage, computed from the numerical root of Φ)
    ⇔ the lower equilibrium is stable; the printed (2.8) inequality h²(1−δ²) > (j−δ²)² gives the
    opposite (errata)."""
    rng = np.random.default_rng(3)
    agree, printed_agree, n = 0, 0, 0
    for _ in range(300):
        j, delta, h = rng.uniform(1, 3), rng.uniform(0, 1.5), rng.uniform(0.1, 4)
        if np.hypot(delta, h) <= j * 1.001 or abs(delta - 1) < 1e-3:
            continue
        roots = _roots_on_grid(lambda t, j=j, delta=delta, h=h: np.asarray(standing.Phi(t, j, delta, h)),
                               -np.pi, 0.0, 4001)
        th2 = [t for t in roots if standing.dPhi(t, j, delta, h) > 0][0]
        finite = delta + np.sin(th2) > 0
        if abs(delta + np.sin(th2)) < 1e-9:
            continue
        n += 1
        agree += finite == standing.continuous_passage(j, delta, h)
        if delta < 1:
            assert finite == standing.lower_equilibrium_stable(j, delta, h), (j, delta, h)
            printed_agree += finite == (h**2 * (1 - delta**2) > (j - delta**2) ** 2)
    assert n > 100 and agree == n and printed_agree == 0


def test_printed_2_5_is_wrong_and_corrected_form_holds():
    """sin θ*₁,₂ + δ = [±h√(r² − j²) + δ(r² − j)]/r² (1e-12); the printed [±h√(r² − j) + δ(r² − j²)]/r²
    is not."""
    j, delta, h = 1.3, 0.6, 1.7
    r2 = delta**2 + h**2
    crit = standing.critical_points(j, delta, h)
    corrected = (np.array([1, -1]) * h * np.sqrt(r2 - j**2) + delta * (r2 - j)) / r2
    printed = (np.array([1, -1]) * h * np.sqrt(r2 - j) + delta * (r2 - j**2)) / r2
    assert_allclose(np.sin(crit) + delta, corrected, atol=1e-12, err_msg="(2.5) corrected")
    assert np.max(np.abs(np.sin(crit) + delta - printed)) > 0.05


@pytest.mark.parametrize("jdh", [(1.2, 0.9, 0.85), (1.2, 1.5, 1.0), (2.0, 1.2, 2.5), (1.0, 1.3, 0.5)],
                         ids=lambda v: f"j{v[0]}-d{v[1]}-h{v[2]}")
def test_omega_and_acceleration_at_theta2_star(jdh):
    """On the curve c = c*₂ = −F(θ*₂): θ'² = (F + c)/Φ² → (2.9) as θ → θ*₂ (limit from ±e,
    e = 1e-4: error O(e²) after averaging, tolerance 1e-6), and θ'' → jδ(1 − j)/(3(r² − j²))
    (the printed 3√(r² − j²) denominator differs)."""
    j, delta, h = jdh
    assert standing.continuous_passage(j, delta, h)
    th2 = standing.critical_points(j, delta, h)[-1]
    c = standing.c_star(j, delta, h)
    def limits(e):
        th = np.array([th2 - e, th2 + e])
        w2 = (np.asarray(standing.F_potential(th, j, delta, h)) + c) / np.asarray(
            standing.Phi(th, j, delta, h)) ** 2
        return np.mean(w2), np.mean(standing.theta_ddot(th, np.sqrt(w2), j, delta, h))

    # Richardson on the symmetric means (error O(e^4)); e ≥ 2e-3 because F + c ~ e² is a
    # difference of O(10) numbers, and θ'' = N/Φ a ratio of O(e) differences (round-off ~1e-6)
    (w2_1, a_1), (w2_2, a_2) = limits(4e-3), limits(2e-3)
    w2_lim, a_lim = (4 * w2_2 - w2_1) / 3, (4 * a_2 - a_1) / 3
    assert_allclose(w2_lim, standing.omega_at_critical(j, delta, h) ** 2, rtol=1e-6,
                    err_msg="theta'^2 at theta2* (2.9)")
    expected = standing.theta_ddot_at_critical(j, delta, h)
    assert_allclose(a_lim, expected, rtol=1e-5, atol=1e-7, err_msg="theta'' at theta2*")
    r2 = delta**2 + h**2
    printed = j * delta * (1 - j) / (3 * np.sqrt(r2 - j**2))
    if j > 1:
        assert abs(printed - expected) > 1e-3 * abs(expected)


# ============================================================================================
# §3: f, κ, the region R_z > 0, strips of Fig. 4/5; §4: connectedness
# ============================================================================================
@pytest.mark.parametrize("name", JDH)
def test_3_1_factorization_of_R_z(name):
    """(3.1): R_z = (f − θ'²)(h + j cos θ)/(jΦ) with f of (3.2) ⇔ (3.4) (1e-9: round-off near
    the poles excluded)."""
    j, delta, h = JDH[name]
    theta, omega = _states(200, seed=4)
    c = np.cos(theta)
    keep = (np.abs(np.asarray(standing.Phi(theta, j, delta, h))) > 0.05) & (np.abs(h + j * c) > 0.05)
    theta, omega, c = theta[keep], omega[keep], c[keep]
    s = np.sin(theta)
    phi, dphi = standing.Phi(theta, j, delta, h), standing.dPhi(theta, j, delta, h)
    f32 = j * (phi - (delta + s) * s) / (phi * c - dphi * s)          # (3.2) as printed
    assert_allclose(standing.kappa_f(theta, j, delta, h), f32, rtol=1e-9, err_msg="f (3.4) vs (3.2)")
    rz31 = (f32 - omega**2) * (phi * c - dphi * s) / (j * phi)
    assert_allclose(standing.vertical_reaction(theta, omega, j, delta, h), rz31, rtol=1e-9, atol=1e-12,
                    err_msg="R_z vs (3.1)")


@pytest.mark.parametrize("jh", [(1.5, 0.5), (1.5, 1.45), (1.5, 2.0), (3.0, 1.0), (3.0, 2.9), (3.0, 3.5),
                                (1.0, 0.7)],
                         ids=lambda v: f"j{v[0]}-h{v[1]}")
def test_kappa_strips_roots_and_poles_match_numerics(jh):
    """kappa_type, kappa_roots, kappa_poles agree with the numerical sign changes of the
    numerator and denominator of (3.4) on [−2π, 0] (1e-10); κ(0) = √j and κ even about 0 (3.5)."""
    j, h = jh
    if j == 1:   # f = cos θ exactly: numerator and denominator share the factor h + cos θ
        roots, poles = _roots_on_grid(np.cos), np.empty(0)
    else:
        roots = _roots_on_grid(lambda t: np.cos(t) ** 2 + h * np.cos(t) + j - 1)
        poles = _roots_on_grid(lambda t: h + j * np.cos(t))
    assert_allclose(standing.kappa_roots(j, h), roots, atol=1e-10, err_msg="roots of f")
    assert_allclose(standing.kappa_poles(j, h), poles, atol=1e-10, err_msg="poles of f")
    expected = {(0, 2): standing.KappaType.ONE, (4, 2): standing.KappaType.TWO,
                (2, 0): standing.KappaType.THREE}[(roots.size, poles.size)]
    assert standing.kappa_type(j, h) is expected
    if j < 2 and roots.size == 4:        # printed θ_3,4 = −arccos[½(∓h − √(h² − 4j + 4))] (errata)
        printed = -np.arccos(np.clip(0.5 * (np.array([-h, h]) - np.sqrt(h**2 - 4 * j + 4)), -1, 1))
        assert np.max(np.abs(printed - roots[2:])) > 0.05
    assert_allclose(standing.kappa(0.0, j, 0.3, h), np.sqrt(j), rtol=1e-14, err_msg="kappa(0)")
    e = np.array([1e-3, 0.2])
    assert_allclose(standing.kappa_f(e, j, 0.3, h), standing.kappa_f(-e, j, 0.3, h), rtol=1e-13,
                    err_msg="f even")


def test_h_min_of_3_7_is_2_sqrt_j_minus_1():
    """(3.7) h(δ) has its minimum at δ = √(2 − j) equal to 2√(j − 1) for j < 2 (numerical
    minimization, 1e-7: xatol of the minimizer squared); the printed 2√(1 − j) is imaginary."""
    for j in (1.1, 1.5, 1.9):
        res = minimize_scalar(lambda d, j=j: standing.stability_bound_h(j, d), bounds=(0, 0.999),
                              method="bounded", options={"xatol": 1e-10})
        assert_allclose(res.x, np.sqrt(2 - j), atol=1e-5, err_msg="argmin delta")
        assert_allclose(res.fun, 2 * np.sqrt(j - 1), rtol=1e-9, err_msg="h_min")
        for d in standing.stability_deltas(j, 1.02 * 2 * np.sqrt(j - 1)):
            assert_allclose(standing.stability_bound_h(j, d), 1.02 * 2 * np.sqrt(j - 1), rtol=1e-12,
                            err_msg="delta_1,2 on (3.7)")


@pytest.mark.parametrize("name", JDH)
def test_rz_positive_is_3_6_outside_and_its_opposite_inside_critical_strip(name):
    """§3: off [θ*₁, θ*₂] the region R_z > 0 is (3.6) (f − θ'²)(h + j cos θ) > 0, inside it the
    opposite inequality; checked on a 200×200 grid away from the zero sets."""
    j, delta, h = JDH[name]
    th, om = np.meshgrid(np.linspace(-TWO_PI, 0, 200), np.linspace(-4, 4, 200))
    lhs = (np.asarray(standing.kappa_f(th, j, delta, h)) - om**2) * (h + j * np.cos(th))
    crit = standing.critical_points(j, delta, h)
    inside = np.zeros_like(th, dtype=bool)
    if crit.size == 2:
        for shift in (0.0, TWO_PI, -TWO_PI):
            inside |= (th > crit[0] + shift) & (th < crit[1] + shift)
    expected = np.where(inside, lhs < 0, lhs > 0)
    clear = (np.abs(lhs) > 1e-6) & (np.abs(np.asarray(standing.Phi(th, j, delta, h))) > 1e-6)
    got = standing.rz_positive(th, om, j, delta, h)
    assert np.array_equal(got[clear], expected[clear])
    assert 0 < got.mean() < 1


def _components_on_cylinder(mask):
    """Number of connected components of a (θ', θ) mask with θ periodic (first = last column)."""
    from scipy import ndimage
    lab, n = ndimage.label(mask)
    parent = list(range(n + 1))

    def find(a):
        while parent[a] != a:
            a = parent[a]
        return a
    for a, b in zip(lab[:, 0], lab[:, -1], strict=True):
        if a and b:
            parent[find(a)] = find(b)
    return len({find(k) for k in range(1, n + 1)})


@pytest.mark.parametrize("jdh", [(1.5, 0.3, 0.8), (1.5, 0.3, 1.2), (2.0, 1.3, 0.6), (1.5, 0.5, 1.45),
                                 (1.2, 1.5, 1.0), (3.0, 0.5, 2.5), (1.2, 0.3, 1.6)],
                         ids=lambda v: f"j{v[0]}-d{v[1]}-h{v[2]}")
def test_single_connected_matches_component_count(jdh):
    """§4: the region R_z > 0 on the cylinder θ ∈ [−2π, 0], |θ'| ≤ 6 is connected iff
    single_connected (r < j and, for j < 2, h < 2√(j − 1)); components counted on a 720×400 grid."""
    j, delta, h = jdh
    th, om = np.meshgrid(np.linspace(-TWO_PI, 0, 720), np.linspace(-6, 6, 400))
    n = _components_on_cylinder(standing.rz_positive(th, om, j, delta, h))
    assert (n == 1) == standing.single_connected(j, delta, h), n


def test_printed_4_1_is_not_the_condition():
    """The printed (4.1) d² + H² < K² fails for a body whose region R_z > 0 is connected
    (r < j, strip 1°), so it is not equivalent to the condition (errata)."""
    p = standing.BipedParams(M=10.0, rho=0.5, J_C=10.0 * 0.3**2, d=0.05, H=0.4)   # K = 0.3 m
    K2 = p.J_C / p.M
    assert standing.single_connected_si(p)
    assert not p.d**2 + p.H**2 < K2


def test_fig5_labels_follow_the_orderings_of_section_3():
    """Strip 2° (j = 1.5, h = 1.45): the sub-regions б, в, г of Fig. 5 are where the paper puts
    θ*₂ relative to the roots θ3, θ4 of f: б: θ*₂ < θ3, в: θ3 < θ*₂ < θ4, г: θ*₂ > θ4."""
    j, h = 1.5, 1.45
    _, _, th3, th4 = standing.kappa_roots(j, h)
    d1, d2 = standing.stability_deltas(j, h)
    seen = set()
    for delta in np.linspace(np.sqrt(j**2 - h**2) + 1e-3, 1.0, 60):
        if min(abs(delta - d1), abs(delta - d2)) < 1e-3:
            continue
        reg = standing.fig5_region(j, delta, h)
        th2 = standing.critical_points(j, delta, h)[-1]
        where = "б" if th2 < th3 else ("в" if th2 < th4 else "г")
        assert reg.label == "2°" + where, (delta, reg)
        seen.add(reg.label)
    assert seen == {"2°б", "2°в", "2°г"}
    assert standing.fig5_region(j, 0.1, h).label == "2°а"
    assert standing.fig5_region(j, 1.2, h).label == "2°д"
    assert standing.fig5_region(1.5, 0.2, 2.0).label == "3°а"
    assert standing.fig5_region(1.5, 0.2, 0.5).label == "1°а"


# ============================================================================================
# §3–§4: lift-off; first integral; periods
# ============================================================================================
def _rhs_tau(_t, y, j, delta, h):
    """(1.2) solved for θ'' in plain math (checked against sympy in the first test)."""
    s, c = np.sin(y[0]), np.cos(y[0])
    return [y[1], (j * (delta + s) - (delta * c - h * s) * y[1] ** 2) / (j + h * c + delta * s)]


def _brute_liftoff(j, delta, h, theta0, omega0, tau_max):
    """Reference: (1.2) integrated directly in τ (not regularized) with a tiny step bound, and
    the first sign change of R_z (or of Φ) searched on the dense output every 1e-3 τ (step bound
    0.05 τ, so that no dip shorter than a step hides between step ends)."""
    def ev_phi(_t, y, *_args):
        return float(standing.Phi(y[0], j, delta, h))
    ev_phi.terminal = True
    sol = solve_ivp(_rhs_tau, (0, tau_max), [theta0, omega0], args=(j, delta, h), method="DOP853",
                    rtol=1e-12, atol=1e-12, max_step=0.05, dense_output=True, events=[ev_phi])
    tt = np.arange(0.0, sol.t[-1], 1e-3)
    th, om = sol.sol(tt)
    rz = np.asarray(standing.vertical_reaction(th, om, j, delta, h))
    bad = np.nonzero(~(rz > 0))[0]
    if bad.size == 0:
        return None, sol
    k = bad[0]
    t_hit = brentq(lambda t: float(standing.vertical_reaction(*sol.sol(t), j, delta, h)), tt[k - 1], tt[k],
                   xtol=1e-13)
    return t_hit, sol


LIFTOFF_CASES = {  # (j, δ, h, θ0, θ'0): readable ids by portrait type
    "b-spin-back": (2.0, 1.3, 0.6, -2.251, -0.921),
    "b-spin-fwd": (2.0, 1.3, 0.6, -2.439, 0.918),
    "v-upper": (1.2, 1.5, 1.0, -0.848, 0.166),
    "v-lower": (1.2, 1.5, 1.0, -2.042, 0.589),
    "a-fast": (3.0, 0.5, 2.5, -0.409, -0.569),
    "a-over-top": (1.5, 0.3, 0.8, -2.9, 2.6),
}


@pytest.mark.parametrize("name", LIFTOFF_CASES)
def test_liftoff_matches_direct_integration(name):
    """liftoff's R_z = 0 time equals the first sign change of R_z along a direct τ-integration of
    (1.2) (rtol 1e-12, sampled every 1e-3 τ, Brent-refined): 1e-7 relative — both integrators'
    tolerances; θ, θ' there to 1e-6."""
    j, delta, h, th0, om0 = LIFTOFF_CASES[name]
    res = standing.liftoff(j, delta, h, th0, om0, tau_max=30.0)
    assert res.tau is not None
    t_ref, sol = _brute_liftoff(j, delta, h, th0, om0, 1.2 * res.tau + 0.5)   # horizon past the event
    assert res.reason is standing.LiftoffReason.RZ_ZERO and t_ref is not None
    assert_allclose(res.tau, t_ref, rtol=1e-7, err_msg="lift-off time")
    assert_allclose([res.theta, res.omega], sol.sol(t_ref), rtol=1e-6, atol=1e-8,
                    err_msg="state at lift-off")
    assert_allclose(standing.vertical_reaction(res.theta, res.omega, j, delta, h), 0.0, atol=1e-8,
                    err_msg="R_z at the reported lift-off")


def test_liftoff_at_a_critical_angle():
    """Type д, started inside (θ*₁, θ*₂): the body reaches θ*₂ (Φ = 0) in finite time (§4); the
    direct τ-integration approaches θ* ever more slowly, and reaches within 1e-3 of it by then."""
    j, delta, h = 1.2, 0.3, 1.6
    res = standing.liftoff(j, delta, h, -2.385, -0.465)
    assert res.reason is standing.LiftoffReason.PHI_ZERO and res.omega is None
    crit = standing.critical_points(j, delta, h)
    assert_allclose(np.min(np.abs(res.theta - np.concatenate([crit, crit - TWO_PI]))), 0.0, atol=1e-9,
                    err_msg="theta at Phi = 0")
    sol = solve_ivp(_rhs_tau, (0, res.tau), [-2.385, -0.465], args=(j, delta, h), method="DOP853",
                    rtol=1e-12, atol=1e-12)
    assert abs(sol.y[0, -1] - res.theta) < 1e-3


def test_small_oscillation_never_lifts_off():
    """About the stable lower equilibrium (portrait а) the foot stays down: BOUNDED, and a direct
    integration over τ = 100 keeps min R_z > 0.5 (R_z = 1 at the equilibrium, §3)."""
    j, delta, h = 1.5, 0.3, 0.8
    th1 = standing.stationary_points(j, delta)[0]
    res = standing.liftoff(j, delta, h, th1 - 0.3, 0.1)
    assert res.reason is standing.LiftoffReason.BOUNDED and res.tau is None
    t_ref, sol = _brute_liftoff(j, delta, h, th1 - 0.3, 0.1, 100.0)
    assert t_ref is None
    rz = standing.vertical_reaction(sol.y[0], sol.y[1], j, delta, h)
    assert np.min(rz) > 0.5


def _orbit_min_rz(j, delta, h, th0, om0):
    """(min R_z, its θ) over the closed orbit through (θ0, θ'0) of a stable oscillation: along an
    orbit θ'² = (F + c)/Φ², so R_z is a function of θ alone; grid search over the orbit's
    θ-interval, then bounded refinement (xatol 1e-12)."""
    c = float(standing.first_integral(th0, om0, j, delta, h))

    def w2(t):
        return (np.asarray(standing.F_potential(t, j, delta, h)) + c) / np.asarray(
            standing.Phi(t, j, delta, h)) ** 2

    def rz(t):
        return np.asarray(standing.vertical_reaction(t, np.sqrt(np.maximum(w2(t), 0)), j, delta, h))
    grid = np.linspace(th0 - np.pi, th0 + np.pi, 4001)
    inside = w2(grid) >= 0
    i0 = 2000
    lo, hi = i0, i0
    while lo > 0 and inside[lo - 1]:
        lo -= 1
    while hi < grid.size - 1 and inside[hi + 1]:
        hi += 1
    k = lo + int(np.argmin(rz(grid[lo:hi + 1])))
    res = minimize_scalar(lambda t: float(rz(t)), bounds=(grid[max(k - 1, lo)], grid[min(k + 1, hi)]),
                          method="bounded", options={"xatol": 1e-12})
    return res.fun, res.x


def _predict(solver, j, delta, h, th0, w0):
    """(reason, θ) from liftoff (default or huge max_step) or liftoff_many."""
    if solver == "batch":
        b = standing.liftoff_many(j, delta, h, [th0], [w0])
        return b.reasons[0], b.theta[0]
    res = standing.liftoff(j, delta, h, th0, w0, max_step=0.05 if solver == "default-step" else 5.0)
    return res.reason, res.theta


@pytest.mark.parametrize("solver", ["default-step", "huge-step", "batch"])
def test_liftoff_catches_a_tangential_dip(solver):
    """An oscillation whose R_z just touches zero: ω0 is tuned (bisection on the orbit's min R_z,
    computed from the first integral on a θ grid) so that min R_z = −1e-7 — a shallow tangential
    dip. liftoff (also with a huge step) and liftoff_many must report R_z = 0 within 0.02 rad of
    the dip's angle (the minimum-of-E guard; without it even the default step misses this dip),
    and BOUNDED for the orbit with min R_z = +1e-7 just inside."""
    j, delta, h = 1.5, 0.3, 0.8
    th0 = standing.stationary_points(j, delta)[0]
    lo, hi = 0.5, 3.0          # ω0 at θ°₁: min R_z > 0 at lo, < 0 at hi

    def m(w):
        return _orbit_min_rz(j, delta, h, th0, w)[0]
    assert m(lo) > 0 > m(hi)
    for target, expect_lift in ((-1e-7, True), (1e-7, False)):
        a, b = lo, hi
        for _ in range(45):
            mid = 0.5 * (a + b)
            a, b = (mid, b) if m(mid) > target else (a, mid)
        w0 = 0.5 * (a + b)
        reason, theta = _predict(solver, j, delta, h, th0, w0)
        if expect_lift:
            assert reason is standing.LiftoffReason.RZ_ZERO, (reason, w0)
            th_dip = _orbit_min_rz(j, delta, h, th0, w0)[1]
            assert abs(np.mod(theta - th_dip + np.pi, TWO_PI) - np.pi) < 0.02
        else:
            assert reason is standing.LiftoffReason.BOUNDED, (reason, w0)


def test_liftoff_bad_start_and_si():
    """§4: R_z ≤ 0 or Φ = 0 at τ = 0 raise LiftOffAtStartError naming the condition; bad tau_max
    raises InvalidParameterError; to_si scales τ by √(J/(Mρg)) (1e-15)."""
    j, delta, h = 1.2, 0.3, 1.6
    with pytest.raises(LiftOffAtStartError, match="Phi"):
        standing.liftoff(j, delta, h, float(standing.critical_points(j, delta, h)[1]), 0.0)
    with pytest.raises(LiftOffAtStartError, match="R_z > 0"):
        standing.liftoff(1.5, 0.3, 0.8, -0.3, 5.0)
    with pytest.raises(InvalidParameterError, match="tau_max"):
        standing.liftoff(1.5, 0.3, 0.8, -2.8, 0.0, tau_max=-1.0)
    with pytest.raises(InvalidParameterError, match="j"):
        standing.liftoff(0.5, 0.3, 0.8, -2.8, 0.0)
    p = standing.BipedParams(20.0, 0.3, 0.9, 0.05, 0.4)
    res = standing.liftoff(*p.nondimensional(), -3.1, 3.0)
    assert res.reason is standing.LiftoffReason.RZ_ZERO
    si = res.to_si(p)
    assert si.reason is res.reason
    assert_allclose(si.t, res.tau * p.time_scale, rtol=1e-15, err_msg="t")
    assert_allclose(si.omega, res.omega / p.time_scale, rtol=1e-15, err_msg="omega")


@pytest.mark.parametrize("name", JDH)
def test_first_integral_is_conserved_along_the_ode(name):
    """c of (1.4) drifts < 1e-9 (relative to the scale 1 + |F|) along a DOP853 solution of
    (1.2) at rtol 1e-12 over τ = 5 away from critical angles."""
    j, delta, h = JDH[name]
    th0 = standing.stationary_points(j, min(delta, 0.99))[0] + 0.05 if delta < 1 else -0.5
    if abs(float(standing.Phi(th0, j, delta, h))) < 0.2:
        th0 = -0.2
    def ev(_t, y, *_args):
        return abs(float(standing.Phi(y[0], j, delta, h))) - 0.05
    ev.terminal = True
    sol = solve_ivp(_rhs_tau, (0, 5.0), [th0, 0.3], args=(j, delta, h), method="DOP853", rtol=1e-12,
                    atol=1e-12, events=[ev])
    c = np.asarray(standing.first_integral(sol.y[0], sol.y[1], j, delta, h))
    scale = 1 + np.max(np.abs(np.asarray(standing.F_potential(sol.y[0], j, delta, h))))
    assert sol.t[-1] > 0.5
    assert np.max(np.abs(c - c[0])) < 1e-9 * scale


@pytest.mark.parametrize("jdh", [(1.5, 0.3, 0.8), (1.2, 0.5, 0.9), (3.0, 0.8, 2.0), (1.0, 0.2, 0.5)],
                         ids=lambda v: f"j{v[0]}-d{v[1]}-h{v[2]}")
@pytest.mark.parametrize("amplitude", [0.05, 0.5, 1.0])
def test_period_lower_matches_direct_integration(jdh, amplitude):
    """The quadrature period equals the time between the first and third zero of θ' along a DOP853
    solution (rtol 1e-12) from (θ°₁ − a, 0): 1e-9 relative; doubling the Gauss nodes changes it by
    < 1e-10 (quadrature converged)."""
    j, delta, h = jdh
    T = standing.period_lower(j, delta, h, amplitude)
    th1 = standing.stationary_points(j, delta)[0]

    def ev(_t, y, *_args):
        return y[1]
    sol = solve_ivp(_rhs_tau, (0, 1.05 * T), [th1 - amplitude, 0.0], args=(j, delta, h), method="DOP853",
                    rtol=1e-12, atol=1e-13, events=[ev])
    zeros = sol.t_events[0][sol.t_events[0] > 1e-9]
    assert_allclose(T, zeros[1], rtol=1e-9, err_msg="period vs ODE")
    nodes = orbits_module.PERIOD_NODES
    try:
        orbits_module.PERIOD_NODES = 2 * nodes
        assert_allclose(standing.period_lower(j, delta, h, amplitude), T, rtol=1e-10, err_msg="quadrature")
    finally:
        orbits_module.PERIOD_NODES = nodes


@pytest.mark.parametrize("jdh", [(1.5, 0.3, 0.8), (1.2, 0.5, 0.9), (3.0, 0.8, 2.0)],
                         ids=lambda v: f"j{v[0]}-d{v[1]}-h{v[2]}")
def test_linear_period_is_the_small_amplitude_limit(jdh):
    """(2.3): T_lin = 2π/√(−λ²) with λ² from a finite-difference linearization (1e-6: FD error);
    T(a)/T_lin − 1 = O(a²): its ratio to a² is the same at a = 1e-3 and 1e-2 (to 2%) and
    |T(1e-3)/T_lin − 1| < 1e-5."""
    j, delta, h = jdh
    T0 = standing.period_lower_linear(j, delta, h)
    th1 = standing.stationary_points(j, delta)[0]
    assert_allclose(T0, 2 * np.pi / np.sqrt(-_lambda2_fd(th1, j, delta, h)), rtol=1e-6, err_msg="T_lin")
    k3 = (standing.period_lower(j, delta, h, 1e-3) / T0 - 1) / 1e-6
    k2 = (standing.period_lower(j, delta, h, 1e-2) / T0 - 1) / 1e-4
    assert abs(k3 * 1e-6) < 1e-5
    assert_allclose(k3, k2, rtol=0.02, err_msg="a^2 coefficient")


def test_period_bad_input():
    """Unstable or missing lower equilibrium, non-positive amplitude, and an amplitude beyond the
    separatrix raise InvalidParameterError naming the condition."""
    with pytest.raises(InvalidParameterError, match=r"\(2.6\)"):
        standing.period_lower(1.2, 0.3, 1.6, 0.1)
    with pytest.raises(InvalidParameterError, match=r"\(2.2\)"):
        standing.period_lower_linear(2.0, 1.3, 0.6)
    with pytest.raises(InvalidParameterError, match="amplitude"):
        standing.period_lower(1.5, 0.3, 0.8, 0.0)
    with pytest.raises(InvalidParameterError, match="not an oscillation"):
        standing.period_lower(1.5, 0.3, 0.8, 2.0)


def test_liftoff_many_agrees_with_liftoff_and_rejects_bad_input():
    """The vectorized predictor on mixed cases (lift-off, critical angle, rest at θ°₁, a closed
    orbit): same reasons as liftoff, τ to 1e-6 relative (RK4 at step 0.01); a bad state is named
    by LiftOffAtStartError; to_si scales τ like to_si (1e-15)."""
    j, delta, h = 1.2, 0.3, 1.6                       # type д: lift-offs and critical angles
    th = np.array([-2.385, -3.1, -0.2, -2.0])
    om = np.array([-0.465, 3.0, 0.3, 1.0])
    ok = np.asarray(standing.vertical_reaction(th, om, j, delta, h)) > 0
    th, om = th[ok], om[ok]
    batch = standing.liftoff_many(j, delta, h, th, om)
    for i in range(th.size):
        ref = standing.liftoff(j, delta, h, float(th[i]), float(om[i]))
        assert batch.reasons[i] is ref.reason
        if ref.tau is not None:
            assert_allclose(batch.tau[i], ref.tau, rtol=1e-6, err_msg=f"tau {i}")
    j, delta, h = 1.5, 0.3, 0.8                       # type а: rest and small oscillation
    th1 = float(standing.stationary_points(j, delta)[0])
    rest = standing.liftoff_many(j, delta, h, [th1 - 0.2, -np.pi + np.arcsin(delta)], [0.1, 0.0])
    assert rest.reasons == [standing.LiftoffReason.BOUNDED, standing.LiftoffReason.BOUNDED]
    with pytest.raises(LiftOffAtStartError, match="R_z > 0"):
        standing.liftoff_many(j, delta, h, [th1, -0.3], [0.0, 5.0])
    with pytest.raises(InvalidParameterError, match="step"):
        standing.liftoff_many(j, delta, h, [th1], [0.0], step=1.0)
    p = standing.BipedParams(20.0, 0.3, 0.9, 0.05, 0.4)
    b = standing.liftoff_many(*p.nondimensional(), [-3.1], [3.0])
    assert_allclose(b.to_si(p).tau, b.tau * p.time_scale, rtol=1e-15, err_msg="t (s)")


def test_fig5_region_covers_the_parameter_space():
    """Every (j, δ, h) gets a label whose strip and portrait are kappa_type and classify, and the
    sector letters are the paper's: strip 3° never has а/б portraits (r ≥ h ≥ j), strip 2°
    never б (r < j with δ > 1 needs h² < j² − 1 < 4(j − 1) for 1 < j < 2)."""
    rng = np.random.default_rng(5)
    for _ in range(2000):
        j = 1.0 if rng.random() < 0.1 else rng.uniform(1, 4)
        delta, h = rng.uniform(0, 2.5), rng.uniform(0.01, 4)
        reg = standing.fig5_region(j, delta, h)
        assert reg.strip is standing.kappa_type(j, h) and reg.portrait is standing.classify(j, delta, h)
        assert reg.sector in "абвгд" and reg.label.startswith(reg.strip.value)
        if reg.strip is standing.KappaType.THREE and j > 1:
            assert reg.portrait.cyrillic not in "аб"
        if reg.strip is standing.KappaType.TWO:
            assert reg.portrait is not standing.Portrait.B


@pytest.mark.parametrize("jh", [(1.5, 0.8), (1.2, 1.0), (3.0, 2.0)], ids=lambda v: f"j{v[0]}-h{v[1]}")
def test_double_critical_point_at_r_equal_j_is_the_right_pole(jh):
    """§3 1°в/1°г: at δ = √(j² − h²) (r = j) the critical lines merge, θ*₁ = θ*₂ = θ_h2, the right
    asymptote of f (1e-7: a one-ulp δ opens the double root by √(r² − j²) ~ 1e-8); just above, they separate
    to either side of θ_h2 (θ*₁ moves left, θ*₂ right)."""
    j, h = jh
    d0 = np.nextafter(np.sqrt(j**2 - h**2), np.inf)   # r ≥ j in floating point
    crit = standing.critical_points(j, d0, h)          # one or two roots ~√(r² − j²) ≲ 1e-7 apart
    th_h2 = standing.kappa_poles(j, h)[1]
    assert crit.size in (1, 2)
    assert_allclose(crit, th_h2, atol=1e-7, err_msg="theta* at r = j")
    c1, c2 = standing.critical_points(j, d0 + 1e-3, h)
    assert c1 < th_h2 < c2


@pytest.mark.parametrize("name", JDH)
def test_support_law_is_the_three_pointwise_laws(name):
    """SupportLaw (the servo's fused scalar path) equals hip_torque, horizontal_reaction and
    vertical_reaction, which the sympy derivations above check."""
    j, delta, h = JDH[name]
    law = standing.SupportLaw(j, delta, h)
    rng = np.random.default_rng(7)
    for theta, omega in zip(rng.uniform(-2 * np.pi, 0.0, 200), rng.uniform(-2.0, 2.0, 200), strict=True):
        if abs(float(standing.Phi(theta, j, delta, h))) < 1e-3:
            continue   # near a critical angle both are huge; the formulas are the same
        got = (*law(float(theta), float(omega)), law.theta_ddot(float(theta), float(omega)))
        want = (standing.hip_torque(theta, omega, j, delta, h),
                standing.horizontal_reaction(theta, omega, j, delta, h),
                standing.vertical_reaction(theta, omega, j, delta, h),
                standing.theta_ddot(theta, omega, j, delta, h))
        # the same formulas on math instead of numpy floats: equal to an ulp or two (1e-14 relative
        # leaves room for a platform's sin/cos differing in the last bit)
        assert_allclose(got, want, rtol=1e-14, atol=1e-15,
                        err_msg=f"(q, R_y, R_z, θ'') at θ={theta}, θ'={omega}")


def test_support_law_refuses_bad_parameters_and_critical_angles():
    with pytest.raises(InvalidParameterError, match="j"):
        standing.SupportLaw(0.5, 0.2, 1.0)
    law = standing.SupportLaw(1.0, 0.0, 1.0)      # Φ = 1 + cos θ is exactly 0.0 at θ = −π in floats
    with pytest.raises(InvalidParameterError, match="Phi"):
        law(-math.pi, 0.0)
