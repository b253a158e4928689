"""theory.standing_atlas: phase curves of (1.4) and the friction the foot needs (beyond Beletsky &
Golubitskaya)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from legval.theory import standing
from legval.theory.errors import InvalidParameterError, LiftOffAtStartError
from legval.theory.standing_atlas import ContactLoss, friction_demand, phase_speed_sq, slip_or_liftoff

# type б (r < j, δ > 1): every motion spins up and lifts off (Fig. 3б)
J, D, H = 1.5, 1.2, 0.5


def _newton_reactions(theta, omega, j, delta, h):
    """R = a_C/g + e_z for C = O + ρ(−sin θ, cos θ), θ'' from (1.2); in τ units θ̇² = θ'² g/(ρj)."""
    acc = np.asarray(standing.theta_ddot(theta, omega, j, delta, h))
    ry = (np.sin(theta) * omega**2 - np.cos(theta) * acc) / j
    rz = 1 - (np.cos(theta) * omega**2 + np.sin(theta) * acc) / j
    return ry, rz


def test_phase_curve_is_an_ode_solution():
    # along a solution of (1.2), θ'² = (F + c)/Φ² with c fixed at τ = 0: drift ≤ 1e-8 (rtol 1e-11)
    th0, om0 = -2.0, 0.4
    c = float(standing.first_integral(th0, om0, J, D, H))
    sol = solve_ivp(lambda t, y: [y[1], float(standing.theta_ddot(y[0], y[1], J, D, H))], (0, 1.5),
                    [th0, om0], rtol=1e-11, atol=1e-12, dense_output=True)
    th, om = sol.sol(np.linspace(0, 1.5, 50))
    assert_allclose(phase_speed_sq(th, c, J, D, H), om**2, rtol=1e-8, err_msg="theta'^2 on the level c")


def test_friction_demand_is_the_newton_ratio():
    rng = np.random.default_rng(0)
    th, om = rng.uniform(-2 * np.pi, 0, 400), rng.uniform(-1.5, 1.5, 400)
    ry, rz = _newton_reactions(th, om, J, D, H)
    got = friction_demand(th, om, J, D, H)
    ok = rz > 1e-6
    # same physics two ways (Newton for C vs the closed forms of theory.standing): round-off
    assert_allclose(got[ok], np.abs(ry[ok]) / rz[ok], rtol=1e-9, err_msg="|R_y|/R_z")
    assert np.all(np.isinf(got[rz < 0])), "no friction holds a foot with R_z < 0"


def test_slip_precedes_liftoff_and_closes_in_as_mu_grows():
    lift = standing.liftoff(J, D, H, -0.5, 0.0)
    assert lift.reason is standing.LiftoffReason.RZ_ZERO
    taus = []
    for mu in (1.0, 10.0, 100.0, 1000.0):
        s = slip_or_liftoff(J, D, H, -0.5, 0.0, mu)
        assert s.loss is ContactLoss.SLIP, f"mu = {mu}"
        # at the slip event the demand equals μ (event located to rtol 1e-10)
        assert_allclose(friction_demand(s.theta, s.omega, J, D, H), mu, rtol=1e-6,
                        err_msg=f"demand at mu={mu}")
        # the independent lift-off time (standing.liftoff integrates the regularized (1.4)): 1e-7
        assert_allclose(s.tau_liftoff, lift.tau, rtol=1e-7, err_msg="lift-off time")
        taus.append(s.tau)
    assert np.all(np.diff(taus) > 0) and taus[-1] < lift.tau, "slip time rises towards lift-off with μ"
    # R_z vanishes linearly in time while R_y stays finite: lead time ∝ 1/μ, so μ·(τ_l − τ_s) levels off
    lead = [(lift.tau - t) * mu for t, mu in zip(taus, (1.0, 10.0, 100.0, 1000.0), strict=True)]
    assert_allclose(lead[-1], lead[-2], rtol=0.05, err_msg="mu * lead time tends to |R_y|/(dR_z/dtau)")
    ry_l = abs(float(standing.horizontal_reaction(lift.theta, lift.omega, J, D, H)))
    assert ry_l > 0.1, "|R_y| at lift-off is finite and nonzero, so |R_y|/R_z is unbounded"


@pytest.mark.parametrize(("kwargs", "err", "match"), [
    ({"mu": 0.0}, InvalidParameterError, "mu must be"),
    ({"mu": math.nan}, InvalidParameterError, "mu must be"),
    ({"tau_max": -1.0}, InvalidParameterError, "tau_max"),
    ({"omega0": 5.0}, LiftOffAtStartError, "R_z > 0"),
], ids=["mu-zero", "mu-nan", "tau-negative", "rz-negative-at-start"])
def test_bad_input_is_a_typed_error(kwargs, err, match):
    args = {"theta0": -0.5, "omega0": 0.0, "mu": 1.0, **kwargs}
    with pytest.raises(err, match=match):
        slip_or_liftoff(J, D, H, **args)
