"""Tests of theory/walking.py (§5 of Beletsky & Golubitskaya) against independent oracles.

The oracle is a sympy Newton–Euler model of the body on a massless leg whose foot is at an
arbitrary S = (y_s, 0) (y_s may be negative): units M = ρ = g = 1, J_C = j − 1, H = h, so the
physical time t relates to the paper's τ by τ = t/√j (θ' = √j θ̇, θ'' = jθ̈). From it: the sign of
the switching law, direct integration of the glued ODE with switching at θ = 0 (periods), a
numeric search for the largest controllable switching speed (boundaries), and the Lie derivative
of G = f − θ'² along the field (Δ_κ of (5.3)). Nothing below uses the module's formulas.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from legval.theory import standing, walking
from legval.theory.errors import InvalidParameterError, LiftOffAtStartError

# one parameter set (j, δ, h) per type of the region of controllability, plus variants
TYPE_SETS = {
    "type1-j2": (2.0, 0.5, 1.0),
    "type1-delta1": (3.0, 1.0, 0.8),
    "type2-j6": (6.0, 1.5, 0.3),
    "type2-j10": (10.0, 2.5, 1.5),
    "type3-r<j": (2.0, 1.5, 1.0),
    "type3-j6": (6.0, 4.0, 2.0),
    "type4-h<j": (2.0, 3.0, 1.0),
    "type4-h>j": (1.5, 2.0, 3.0),
    "type3-p-two-roots": (2.0, 1.5, 0.5),     # j < 4, h < (4 − j)/3: p has a second root near −π
    "type2-j5": (5.0, 1.5, 0.2),
    "type4-j1.2": (1.2, 1.1, 1.5),
}
EXPECTED_TYPE = {k: k[4] for k in TYPE_SETS}


@functools.cache
def oracle():
    """Lambdified (θ̈, R_z, R_y) in t-units as functions of (θ, θ̇, j, y_s, h)."""
    t = sp.symbols("t")
    j, h = sp.symbols("j h", positive=True)
    ys = sp.symbols("y_s", real=True)
    th = sp.Function("theta")(t)
    O = sp.Matrix([0, h])
    S = sp.Matrix([ys, 0])
    C = O + sp.Matrix([-sp.sin(th), sp.cos(th)])
    vC = C.diff(t)
    aC = vC.diff(t)

    def cross(a, b):
        return a[0] * b[1] - a[1] * b[0]

    L_S = (j - 1) * th.diff(t) + cross(C - S, vC)         # M = 1, J_C = j − 1
    eom = sp.Eq(L_S.diff(t), cross(C - S, sp.Matrix([0, -1])))
    thdd = sp.solve(eom, th.diff(t, 2))[0]
    x, v = sp.symbols("x v")
    thdd = sp.simplify(thdd.subs(th.diff(t), v).subs(th, x))
    a = sp.symbols("a")
    R = (aC - sp.Matrix([0, -1])).subs(th.diff(t, 2), a).subs(th.diff(t), v).subs(th, x).subs(a, thdd)
    args = (x, v, j, ys, h)
    return (sp.lambdify(args, thdd, "math"), sp.lambdify(args, R[1], "numpy"),
            sp.lambdify(args, R[0], "numpy"))


def glued_half(j, delta, h, w0_tau, tau_max=400.0, rtol=1e-12):
    """Integrate the oracle on the foot +δ from (θ, θ') = (0, −ω0) until θ returns to 0.

    Returns (solution, returned) in τ units: the state is (θ, θ')."""
    thdd, _rz, _ry = oracle()

    def rhs(_tau, y):
        return [y[1], j * thdd(y[0], y[1] / math.sqrt(j), j, delta, h)]    # θ'' = jθ̈, θ̇ = θ'/√j

    def back(_tau, y):
        return y[0]

    def crit(_tau, y):           # Φ → 0: the servo torque is unbounded (θ' blows up)
        return abs(j + h * math.cos(y[0]) + delta * math.sin(y[0])) - 1e-6

    def turn(_tau, y):
        return y[1]

    back.terminal, back.direction = True, 1.0
    crit.terminal = True
    sol = solve_ivp(rhs, (0.0, tau_max), [0.0, -w0_tau], method="DOP853", rtol=rtol, atol=1e-14,
                    events=[back, crit, turn], dense_output=True)
    returned = sol.status == 1 and sol.t_events[0].size > 0 and sol.t_events[0][-1] > 1e-9
    return sol, returned


def oracle_period(j, delta, h, w0_tau):
    """Period of the glued motion by direct integration: foot +δ while θ < 0, foot −δ while θ > 0.

    The oracle's θ̈ in t-units is (θ'' in τ-units)/j; τ = t/√j. One segment per foot, switching at
    the θ = 0 events; the period is the sum of the two step times."""
    thdd, _rz, _ry = oracle()
    total = 0.0
    state = [0.0, -w0_tau]
    for ys, direction in ((delta, 1.0), (-delta, -1.0)):
        def rhs_tau(_tau, y, ys=ys):
            # θ'' (τ) = j·θ̈(t) with θ̇ = θ'/√j
            return [y[1], j * thdd(y[0], y[1] / math.sqrt(j), j, ys, h)]

        def cross(_tau, y):
            return y[0]

        cross.terminal, cross.direction = True, direction
        sol = solve_ivp(rhs_tau, (0.0, 1e3), state, method="DOP853", rtol=1e-12, atol=1e-14,
                        events=[cross])
        t_ev = [t for t in sol.t_events[0] if t > 1e-9]
        assert t_ev, "the oracle orbit did not return to theta = 0"
        total += t_ev[0]
        state = [0.0, float(sol.y_events[0][-1][1])]
    return total, state[1]


# --------------------------------------------------------------------------------------------
# The switching law
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_support_on_the_leaning_side_returns_the_body(j, delta, h):
    """At rest slightly left of upright (θ = −0.01 < 0, C on the +Y side), standing on the foot
    +δ pushes θ back to 0 (θ̈ > 0) while the foot −δ lets it fall further (θ̈ < 0): the support
    that makes walking in place possible is y_s = +δ for θ < 0, i.e. y_s = −δ·sign θ, not the
    printed δ·sign θ (docs/errata.md). Exact signs: no tolerance needed."""
    thdd, _rz, _ry = oracle()
    assert thdd(-0.01, 0.0, j, delta, h) > 0, "foot +delta must restore theta<0 towards 0"
    assert thdd(-0.01, 0.0, j, -delta, h) < 0, "foot -delta lets theta<0 fall away"
    assert thdd(0.01, 0.0, j, -delta, h) < 0, "mirror foot -delta must restore theta>0"


@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_glued_field_is_the_oracle_with_y_s_minus_delta_sign_theta(j, delta, h):
    """glued_theta_ddot (τ units) equals j·θ̈ of the oracle with y_s = −δ·sign θ at random states
    (rtol 1e-12: the same closed form evaluated two ways, round-off only)."""
    thdd, _rz, _ry = oracle()
    rng = np.random.default_rng(1)
    th = rng.uniform(-0.5, 0.5, 50)
    om = rng.uniform(-1.0, 1.0, 50)
    got = walking.glued_theta_ddot(th, om, j, delta, h)
    want = [j * thdd(a, b / math.sqrt(j), j, -delta * math.copysign(1.0, a), h)
            for a, b in zip(th, om, strict=True)]
    assert_allclose(got, want, rtol=1e-12, atol=1e-13, err_msg="glued theta''")


# --------------------------------------------------------------------------------------------
# Periods
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fraction", [0.2, 0.6, 0.95], ids=lambda f: f"omega={f}*switch")
@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_period_matches_direct_integration_of_the_glued_ode(j, delta, h, fraction):
    """Quadrature period (1.4) vs direct DOP853 integration of the oracle with switching events
    (rtol 1e-12 both): agreement to 1e-8 relative covers the integrator's accumulated error; the
    orbit also returns with the same speed (energy-like invariant of the glued system, 1e-8)."""
    w0 = fraction * walking.boundary(j, delta, h).omega_switch
    want, w_end = oracle_period(j, delta, h, w0)
    assert_allclose(walking.period(j, delta, h, w0), want, rtol=1e-8, err_msg="period (tau units)")
    assert_allclose(abs(w_end), w0, rtol=1e-8, err_msg="theta' after one period")
    assert_allclose(walking.step_time(j, delta, h, w0), want / 2, rtol=1e-8, err_msg="step time")


@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_small_amplitude_limit_is_the_bang_bang_oscillation(j, delta, h):
    """As ω0 → 0 the body oscillates about θ = 0 under the nearly constant θ'' = ∓jδ/(j + h)
    ((1.2) at θ = 0), so the period tends to 4ω0(j + h)/(jδ). At ω0 = 1e-4 the next correction is
    O(θ) = O(ω0²): relative agreement 1e-5."""
    w0 = 1e-4
    assert_allclose(walking.period(j, delta, h, w0), 4 * w0 * (j + h) / (j * delta), rtol=1e-5,
                    err_msg="small-amplitude period")


@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_amplitude_and_omega0_are_inverse(j, delta, h):
    """omega0_of_amplitude inverts amplitude (brentq to 4 ulp: 1e-12), and the amplitude is a turning
    point of the oracle orbit (its θ at θ' = 0; the integration at rtol 1e-12 gives 1e-9)."""
    w0 = 0.7 * walking.boundary(j, delta, h).omega_switch
    amp = walking.amplitude(j, delta, h, w0)
    assert_allclose(walking.omega0_of_amplitude(j, delta, h, amp), w0, rtol=1e-12,
                    err_msg="omega0(amplitude)")
    assert_allclose(walking.period_of_amplitude(j, delta, h, amp), walking.period(j, delta, h, w0),
                    rtol=1e-10, err_msg="period(amplitude)")
    sol, returned = glued_half(j, delta, h, w0)
    assert returned
    assert_allclose(-sol.y_events[2][0][0], amp, rtol=1e-9, err_msg="turning point")


@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_time_to_switch_along_the_orbit(j, delta, h):
    """time_to_switch from states on the oracle orbit: the remaining time to θ = 0 equals the
    integration time still to go (1e-7 relative: DOP853's dense-output interpolation error, ~1e-8
    measured, dominates)."""
    w0 = 0.6 * walking.boundary(j, delta, h).omega_switch
    sol, returned = glued_half(j, delta, h, w0)
    t_end = float(sol.t_events[0][-1])
    for frac in (0.1, 0.5, 0.9):
        tau = frac * t_end
        th, om = sol.sol(tau)
        assert_allclose(walking.time_to_switch(j, delta, h, th, om), t_end - tau, rtol=1e-7,
                        err_msg=f"time to switch at {frac} of the step")
        # mirrored state on the other foot: the same time
        assert_allclose(walking.time_to_switch(j, delta, h, -th, -om), t_end - tau, rtol=1e-7,
                        err_msg="mirrored time to switch")


def test_type1_step_time_unbounded_types234_bounded():
    """§5 1°: the step time is unbounded as the orbit approaches the separatrix through the saddle
    θ°₂; 2°–4°: bounded. Near a saddle with rate λ (λ² = j cos θ°₂/Φ(θ°₂), (2.3)) the turning point
    sits at a distance ε ∝ √Δc from θ°₂ and each quarter period takes (1/λ)ln(1/ε) + O(1), so the
    period is (2/λ)ln(1/Δc) + O(1): from ω0 = (1 − 1e-4)ω_sw to (1 − 1e-8)ω_sw it grows by
    (2/λ)ln(1e4) — to 2 % (the O(Δc) remainder). Types 2°–4° change by < 1 % over the same range."""
    j, d, h = TYPE_SETS["type1-j2"]
    w = walking.boundary(j, d, h).omega_switch
    grow = walking.period(j, d, h, w * (1 - 1e-8)) - walking.period(j, d, h, w * (1 - 1e-4))
    tv = walking.theta_v(j, d, h)
    lam = math.sqrt(j * math.cos(tv) / float(standing.Phi(tv, j, d, h)))
    assert_allclose(grow, 2 * math.log(1e4) / lam, rtol=0.02, err_msg="log growth of the type-1 period")
    for key in ("type2-j6", "type3-r<j", "type4-h<j"):
        j, d, h = TYPE_SETS[key]
        w = walking.boundary(j, d, h).omega_switch
        p1, p2 = walking.period(j, d, h, w * (1 - 1e-4)), walking.period(j, d, h, w * (1 - 1e-8))
        assert abs(p2 - p1) < 0.01 * p1, f"{key}: period must stay bounded at the boundary"


# --------------------------------------------------------------------------------------------
# Curves of §5
# --------------------------------------------------------------------------------------------
@functools.cache
def delta_lie_oracle():
    """Δ(θ, θ') = w·grad G for G = f(θ) − θ'², w of (5.1), f of (3.2) — by sympy from (1.2)."""
    x, v, j, d, h = sp.symbols("x v j delta h", real=True)
    phi = j + h * sp.cos(x) + d * sp.sin(x)
    dphi = sp.diff(phi, x)
    f = j * (phi - (d + sp.sin(x)) * sp.sin(x)) / (phi * sp.cos(x) - dphi * sp.sin(x))     # (3.2)
    G = f - v**2
    w_v = (j * (d + sp.sin(x)) - dphi * v**2) / phi                                         # (5.1)
    lie = sp.diff(G, x) * v + sp.diff(G, v) * w_v
    return sp.lambdify((x, v, j, d, h), lie, "numpy"), sp.lambdify((x, j, d, h), f, "numpy")


@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_delta_kappa_is_the_lie_derivative_of_G_on_kappa(j, delta, h):
    """(5.3) corrected: Δ_κ = −jθ'p(cos θ) sin θ/(h + j cos θ)² equals the sympy Lie derivative of
    G = f − θ'² along (5.1) on θ' = κ(θ) (rtol 1e-8: the two forms differ only by round-off
    amplified near the poles of f, avoided here). The printed prefactor −2j is twice too large
    (docs/errata.md; the sign, which is what §5 uses, is right)."""
    lie, f = delta_lie_oracle()
    th = np.linspace(-3.0, -0.05, 300)
    fv = f(th, j, delta, h)
    ok = (fv > 1e-6) & (np.abs(h + j * np.cos(th)) > 0.05)
    th = th[ok]
    want = lie(th, np.sqrt(f(th, j, delta, h)), j, delta, h)
    assert_allclose(walking.delta_kappa(th, j, delta, h), want, rtol=1e-8, atol=1e-10, err_msg="Delta_kappa")


@pytest.mark.parametrize("j,h", [(2.0, 1.0), (6.0, 2.0), (6.0, 5.0), (3.0, 0.2), (10.0, 3.0)],
                         ids=lambda v: str(v))
def test_theta_p_is_the_largest_root_of_p(j, h):
    """(5.4): p(cos θ_p) = 0 (to 1e-12 of the scale j²) and p > 0 on (θ_p, 0] (grid), and no
    larger root: a dense grid finds the largest sign change at θ_p (within the grid step)."""
    tp = walking.theta_p(j, h)
    assert tp is not None
    assert abs(walking.p_cos(tp, j, h)) < 1e-12 * j**2
    grid = np.linspace(-math.pi, 0.0, 200001)
    vals = np.asarray(walking.p_cos(grid, j, h))
    changes = np.nonzero(np.diff(np.sign(vals)) != 0)[0]
    assert_allclose(grid[changes[-1]], tp, atol=2 * math.pi / 200000, err_msg="largest root of p")
    assert np.all(vals[grid > tp + 1e-6] > 0)


@pytest.mark.parametrize("j,h,expected", [(6.0, 0.5, "negative"), (10.0, 1.5, "negative"),
                                          (2.0, 2.5, "positive"), (6.0, 7.0, "positive")])
def test_p_has_one_sign_outside_the_strip(j, h, expected):
    """§5: h < (j − 4)/3, j > 4 → p < 0 for all θ; h > j → p > 0 for all θ (dense grid, exact
    signs); θ_p is None there."""
    vals = np.asarray(walking.p_cos(np.linspace(-math.pi, math.pi, 10001), j, h))
    assert np.all(vals < 0) if expected == "negative" else np.all(vals > 0)
    assert walking.theta_p(j, h) is None


@pytest.mark.parametrize("j,h", [(2.0, 1.0), (6.0, 2.0), (6.0, 5.0), (3.0, 0.2), (10.0, 3.0)],
                         ids=lambda v: str(v))
def test_delta_p_solves_5_5(j, h):
    """(5.5): cos θ*₂(j, δ_p, h) = cos θ_p (1e-10), and θ*₂ < θ_p just below δ_p, > just above."""
    dp = walking.delta_p(j, h)
    t2 = standing.critical_points(j, dp, h)[-1]
    assert_allclose(math.cos(t2), math.cos(walking.theta_p(j, h)), atol=1e-10, err_msg="(5.5)")
    assert standing.critical_points(j, dp * (1 - 1e-6), h)[-1] < walking.theta_p(j, h)
    assert standing.critical_points(j, dp * (1 + 1e-6), h)[-1] > walking.theta_p(j, h)


def test_delta_p_is_one_value_for_equal_arguments_and_checks_each_call():
    """δ_p is memoized on float(j), float(h): an int, a float and a numpy float of one value give
    the same bits (the root itself is checked above), and a bad argument raises even after a valid
    call with the other one."""
    values = {walking.delta_p(j, h) for j, h in [(6, 2), (6.0, 2.0), (np.float64(6), np.float64(2)),
                                                 (6.0, 2)]}
    assert len(values) == 1, values
    for j, h in [(0.5, 2.0), (6.0, -1.0), (6.0, math.nan), (math.inf, 2.0)]:
        with pytest.raises(InvalidParameterError):
            walking.delta_p(j, h)


def numeric_type(j, delta, h):
    """Type from the definitions: δ ≤ 1 → 1; else the sign of the sympy Lie derivative Δ on κ
    (θ' > 0 branch) over (θ_v, 0) ∩ (−π, 0), where κ exists: all negative → 2, a sign change → 3,
    all positive → 4."""
    if delta <= 1:
        return "1"
    lie, f = delta_lie_oracle()
    # θ_v from the oracle: the largest root of Φ below 0 (or −∞)
    th = np.linspace(-math.pi, 0.0, 40001)[1:-1]
    phi = j + h * np.cos(th) + delta * np.sin(th)
    neg = np.nonzero(phi <= 0)[0]
    th = th[neg[-1] + 1:] if neg.size else th
    fv = f(th, j, delta, h)
    th = th[fv > 0]
    s = np.sign(lie(th, np.sqrt(f(th, j, delta, h)), j, delta, h))
    s = s[s != 0]
    if np.all(s < 0):
        return "2"
    if np.all(s > 0):
        return "4"
    return "3"


def _grid_cases():
    cases = []
    for j in (2.0, 6.0, 10.0):
        for delta in (0.5, 1.2, 2.0, 4.0, 8.0):
            for h in (0.3, 1.0, 2.0, 4.0, 12.0):
                cases.append((j, delta, h))
    return cases


@pytest.mark.parametrize("j,delta,h", _grid_cases(), ids=lambda v: f"{v}")
def test_control_type_matches_the_sign_of_delta_on_kappa(j, delta, h):
    """control_type by the surfaces δ = 1, h = (j − 4)/3, δ = δ_p vs the type read off the sign of
    the Lie derivative Δ on κ over (θ_v, 0) (exact classification on a 4e4-point grid)."""
    assert walking.control_type(j, delta, h) == numeric_type(j, delta, h)


@pytest.mark.parametrize("side", [-1, 1], ids=["below", "above"])
@pytest.mark.parametrize("surface", ["delta=1", "h=(j-4)/3", "delta=delta_p"])
def test_control_type_changes_across_each_surface(surface, side):
    """Points 1e-3 (relative) on either side of each surface of Fig. 9 (j = 6) change type as the
    numeric classification does."""
    j = 6.0
    eps = 1e-3 * side
    if surface == "delta=1":
        j, delta, h = 6.0, 1.0 + eps, 3.0
    elif surface == "h=(j-4)/3":
        delta, h = 3.0, (j - 4) / 3 * (1 + eps)
    else:
        h = 2.0
        delta = walking.delta_p(j, h) * (1 + eps)
    assert walking.control_type(j, delta, h) == numeric_type(j, delta, h)


def test_control_type_edges_follow_the_paper():
    """δ = 1 is type 1 ("δ ≤ 1"), δ = δ_p type 4 ("δ ≥ max{1, δ_p}"), h = (j − 4)/3 type 2
    (p ≤ 0 with its only zero at θ = 0: no entry into R_z > 0). Exact."""
    assert walking.control_type(6.0, 1.0, 3.0) == "1"
    assert walking.control_type(6.0, walking.delta_p(6.0, 2.0), 2.0) == "4"
    assert walking.control_type(7.0, 3.0, 1.0) == "2"


@pytest.mark.parametrize("j,delta,h", [v for k, v in TYPE_SETS.items() if k.startswith("type1")],
                         ids=[k for k in TYPE_SETS if k.startswith("type1")])
def test_eta_and_the_inequalities_of_5_2(j, delta, h):
    """(5.2): θ'' = 0 on η (oracle θ̈, atol 1e-12); on (θ_v, −θ_v): |η| < |κ|, and for δ ≤ 1 the
    separatrix |θ'(c_v, θ)| < |η| (strict on an interior grid)."""
    thdd, _rz, _ry = oracle()
    tv = walking.theta_v(j, delta, h)
    th = np.linspace(tv, 0.0, 400)[1:-1]
    e = np.asarray(walking.eta(th, j, delta, h))
    assert np.all(np.isfinite(e))
    assert max(abs(thdd(a, b / math.sqrt(j), j, delta, h)) for a, b in zip(th, e, strict=True)) < 1e-12
    assert np.all(e < np.asarray(standing.kappa(th, j, delta, h)))
    b = walking.boundary(j, delta, h, n=801)
    inner = (b.theta < 0) & (b.theta > tv * 0.999) & (b.theta < -1e-3)
    assert np.all(b.omega[inner] < np.asarray(walking.eta(b.theta[inner], j, delta, h)))


# --------------------------------------------------------------------------------------------
# Boundaries of the region of controllability
# --------------------------------------------------------------------------------------------
def upper_equilibrium(j, delta, h):
    """The oracle's upright equilibrium on the foot +δ: the root of θ̈(θ, 0) in (−π/2, 0), or −inf."""
    thdd, _rz, _ry = oracle()
    if thdd(-math.pi / 2, 0.0, j, delta, h) > 1e-12:        # δ > 1: no equilibrium
        return -math.inf
    grid = np.linspace(-math.pi / 2, 0.0, 20001)
    vals = np.array([thdd(t, 0.0, j, delta, h) for t in grid])
    return float(grid[np.nonzero(vals <= 1e-12)[0][-1]])     # δ = 1: the double point −π/2


def controllable(j, delta, h, w0, oscillation_only=True):
    """From the oracle alone: the half-orbit from (0, −ω0) on the foot +δ returns to θ = 0 without
    Φ → 0, and R_z > 0 on all of it (min over the dense output, refined by a bounded minimizer).
    With ``oscillation_only`` the orbit must also turn before the upright equilibrium θ°₂ (the
    paper's oscillation region contains no stationary point, §5)."""
    if w0**2 >= j:
        return False
    sol, returned = glued_half(j, delta, h, w0)
    if not returned:
        return False
    if oscillation_only and sol.y_events[2][0][0] <= upper_equilibrium(j, delta, h):
        return False
    _thdd, rz, _ry = oracle()
    t_end = float(sol.t_events[0][-1])
    taus = np.linspace(0.0, t_end, 3001)

    def rz_at(tau):
        th, om = sol.sol(tau)
        return float(rz(th, om / math.sqrt(j), j, delta, h))

    th, om = sol.sol(taus)
    vals = rz(th, om / math.sqrt(j), j, delta, h)
    k = int(np.argmin(vals))
    res = minimize_scalar(rz_at, bounds=(taus[max(k - 1, 0)], taus[min(k + 1, taus.size - 1)]),
                          method="bounded", options={"xatol": 1e-12})
    return min(vals[k], res.fun) > 0


@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_boundary_switch_speed_brackets_the_numeric_controllability(j, delta, h):
    """The boundary's switching speed ω_sw separates controllable from uncontrollable orbits of the
    oracle: ω_sw(1 − 1e-4) is controllable, ω_sw(1 + 1e-4) is not (R_z ≤ 0 somewhere, Φ → 0, no
    return, or a passage over θ°₂). Margin 1e-4: the minimum of R_z along the orbit moves linearly
    with c (also at the type-3 tangency), and the oracle resolves it to ~1e-10, far inside."""
    b = walking.boundary(j, delta, h)
    assert b.control_type == EXPECTED_TYPE[[k for k, v in TYPE_SETS.items() if v == (j, delta, h)][0]]
    assert controllable(j, delta, h, b.omega_switch * (1 - 1e-4)), "just inside must be controllable"
    assert not controllable(j, delta, h, b.omega_switch * (1 + 1e-4)), "just outside must not be"


@pytest.mark.parametrize("key,w_big", [("type1-j2", 0.55), ("type1-delta1", 1.4)])
def test_type1_walks_beyond_the_separatrix_through_the_hanging_position(key, w_big):
    """Finding (docs/errata.md, §5 1°): beyond the separatrix the orbit passes over θ°₂, swings
    through the hanging position and turns before θ°₂ − 2π (F(θ − 2π) = F(θ) − 4πjδ(j + ½), so
    the second saddle is lower); it returns to θ = 0 with R_z > 0 throughout — a controllable walk
    outside the paper's region (whose definition excludes stationary points). The module keeps the
    paper's region and says so: period() raises InvalidParameterError for it."""
    j, delta, h = TYPE_SETS[key]
    b = walking.boundary(j, delta, h)
    assert w_big > b.omega_switch
    assert controllable(j, delta, h, w_big, oscillation_only=False)
    assert not controllable(j, delta, h, w_big, oscillation_only=True)
    with pytest.raises(InvalidParameterError, match="oscillation region"):
        walking.period(j, delta, h, w_big)


@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_max_switch_speed_is_sqrt_j_only_in_type2(j, delta, h):
    """§5 2°: the bound √j of the switching speed (R_z = 1 − θ'²/j at θ = 0) is reached only on the
    c_j orbit of type 2 (equal to 1e-15); types 1, 3, 4 switch strictly slower (by > 1e-3)."""
    b = walking.boundary(j, delta, h)
    if b.control_type == "2":
        assert_allclose(b.omega_switch, math.sqrt(j), rtol=1e-15, err_msg="type-2 switching speed")
    else:
        assert b.omega_switch < math.sqrt(j) * (1 - 1e-3)


@pytest.mark.parametrize("key", ["type2-j6", "type2-j10"])
def test_soft_switch_on_the_cj_orbit(key):
    """§5 2°: on the boundary orbit (θ = 0, θ' = √j) the servo torque q and R_z vanish at the switch
    (standing.hip_torque / vertical_reaction, 1e-12 of their scales 1), and q is continuous across
    the switch (the mirrored foot gives −q = 0). Inside (θ' < √j) q jumps by 2δ(j − θ'²)/(j + h)."""
    j, delta, h = TYPE_SETS[key]
    w = walking.boundary(j, delta, h).omega_switch
    assert abs(standing.hip_torque(0.0, w, j, delta, h)) < 1e-12
    assert abs(standing.vertical_reaction(0.0, w, j, delta, h)) < 1e-12
    w1 = 0.5 * w
    jump = standing.hip_torque(0.0, w1, j, delta, h) - (-standing.hip_torque(0.0, w1, j, delta, h))
    assert_allclose(jump, 2 * delta * (j - w1**2) / (j + h), rtol=1e-12, err_msg="q jump at the switch")


@pytest.mark.parametrize("key", ["type3-r<j", "type3-j6"])
def test_type3_boundary_is_tangent_to_kappa_at_theta_p(key):
    """§5 3°: the boundary orbit passes through (θ_p, κ(θ_p)) with the slope of κ there:
    dθ'/dθ = θ''/θ' on the orbit equals dκ/dθ (central difference, h = 1e-5: error 1e-9) to 1e-6."""
    j, delta, h = TYPE_SETS[key]
    b = walking.boundary(j, delta, h)
    tp = walking.theta_p(j, h)
    assert b.theta_touch == tp
    k = float(standing.kappa(tp, j, delta, h))
    w_orbit = (math.sqrt(float(standing.F_potential(tp, j, delta, h)) + b.c)
               / float(standing.Phi(tp, j, delta, h)))
    assert_allclose(w_orbit, k, rtol=1e-12, err_msg="boundary orbit through (theta_p, kappa)")
    thdd, _rz, _ry = oracle()
    slope_orbit = j * thdd(tp, k / math.sqrt(j), j, delta, h) / k
    dk = (float(standing.kappa(tp + 1e-5, j, delta, h))
          - float(standing.kappa(tp - 1e-5, j, delta, h))) / 2e-5
    assert_allclose(slope_orbit, dk, rtol=1e-6, atol=1e-8, err_msg="tangency slope")


@pytest.mark.parametrize("j,h", [(6.0, 4.0), (6.0, 5.0), (6.0, 5.9), (2.0, 1.0), (2.0, 1.5), (3.0, 2.0)],
                         ids=lambda v: str(v))
def test_type4_amplitude_exceeds_pi_over_2(j, h):
    """§5 4°: for max(1, δ_p) < δ < j, |θ_v| = |θ*₂| > π/2 (δ at the midpoint): exact inequality."""
    delta = 0.5 * (max(1.0, walking.delta_p(j, h)) + j)
    b = walking.boundary(j, delta, h)
    assert b.control_type == "4" and b.theta_max > math.pi / 2
    assert_allclose(b.omega_edge, standing.omega_at_critical(j, delta, h), rtol=1e-15, err_msg="edge speed")


@pytest.mark.parametrize("j,delta,h", list(TYPE_SETS.values()), ids=list(TYPE_SETS))
def test_boundary_polygon_is_closed_and_symmetric(j, delta, h):
    """The sampled boundary: closed polygon, symmetric in θ (1e-15), reaching ±theta_max with
    speed omega_edge, and contains() agrees with points just inside/outside at θ = 0."""
    b = walking.boundary(j, delta, h, n=101)
    poly = b.polygon()
    assert_allclose(poly[:, 0], poly[:, -1], atol=0, err_msg="closed")
    assert_allclose(b.theta, -b.theta[::-1], atol=1e-15, err_msg="theta symmetry")
    assert_allclose(b.omega, b.omega[::-1], atol=1e-15, err_msg="omega symmetry")
    assert_allclose(b.theta[[0, -1]], [-b.theta_max, b.theta_max], rtol=1e-15, err_msg="ends")
    assert b.contains(0.0, b.omega_switch * (1 - 1e-6), j, delta, h)
    assert not b.contains(0.0, b.omega_switch * (1 + 1e-6), j, delta, h)


# --------------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("args,match", [
    ((2.0, 0.0, 1.0, 0.3), "delta > 0"),
    ((0.5, 0.5, 1.0, 0.3), "j"),
    ((2.0, 0.5, -1.0, 0.3), "h"),
    ((2.0, 0.5, 1.0, 0.0), "nonzero"),
    ((2.0, 0.5, 1.0, float("nan")), "finite"),
    ((2.0, 0.5, 1.0, 0.41), "oscillation region"),          # beyond the separatrix (ω_sw ≈ 0.405)
], ids=["delta=0", "j<1", "h<0", "omega0=0", "omega0=nan", "outside-oscillation"])
def test_bad_input_raises_invalid_parameter(args, match):
    with pytest.raises(InvalidParameterError, match=match):
        walking.period(*args)


def test_beyond_the_switch_limit_raises_liftoff():
    """|ω0| ≥ √j: R_z ≤ 0 at the switch; type 3 between ω_sw and √j: R_z < 0 during the step. Both
    LiftOffAtStartError unless unilateral=False, which then returns the two-sided period."""
    j, d, h = TYPE_SETS["type2-j6"]
    with pytest.raises(LiftOffAtStartError, match="sqrt"):
        walking.period(j, d, h, 1.01 * math.sqrt(j))
    j, d, h = TYPE_SETS["type3-r<j"]
    w = 0.5 * (walking.boundary(j, d, h).omega_switch + math.sqrt(j))
    with pytest.raises(LiftOffAtStartError, match="controllability"):
        walking.period(j, d, h, w)
    assert_allclose(walking.period(j, d, h, w, unilateral=False), oracle_period(j, d, h, w)[0], rtol=1e-8,
                    err_msg="two-sided period outside the controllability region")
