"""sim/discretization.py: MuJoCo's step error on the servo-constrained biped, predicted in numpy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.models.contact import ContactSettings
from legval.sim.biped import lower_equilibrium, simulate_standing
from legval.sim.discretization import euler_trajectory, ode_trajectory, resolved_timestep, step_error
from legval.theory import standing
from legval.theory.errors import InvalidParameterError

#: portrait г near a critical angle (Φ(θ₁°) = 0.054): the set with the largest step error (SI)
NARROW = standing.BipedParams(10.0, 0.25, 0.1875, 0.225, 0.25)
#: portrait а, far from Φ = 0 (SI)
SMALL_A = standing.BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875)
SETS = {"g-narrow": NARROW, "a-small": SMALL_A}


def _period(params: standing.BipedParams, amplitude: float) -> float:
    return standing.period_lower(*params.nondimensional(), amplitude) * params.time_scale


def test_one_step_is_mujocos_semi_implicit_euler() -> None:
    """θ'_1 = θ'_0 + Δt·θ''(θ_0, θ'_0), θ_1 = θ_0 + Δt·θ'_1, with θ'' from theory.standing."""
    theta0, omega0, dt = -2.5, 1.3, 1e-3
    j, delta, h = NARROW.nondimensional()
    ts = NARROW.time_scale
    acc = float(standing.theta_ddot(theta0, omega0 * ts, j, delta, h)) / ts**2   # rad/s^2
    theta, omega = euler_trajectory(NARROW, theta0, omega0, dt, 1)
    # the same arithmetic in another order: agreement to rounding (1e-13 relative)
    assert_allclose(omega[1], omega0 + dt * acc, rtol=1e-13, err_msg="theta' after one step (rad/s)")
    assert_allclose(theta[1], theta0 + dt * (omega0 + dt * acc), rtol=1e-13,
                    err_msg="theta after one step (rad)")


@pytest.mark.parametrize("name, amplitude", [("g-narrow", 0.1), ("a-small", 0.4)],
                         ids=["g-narrow", "a-small"])
def test_the_step_error_is_first_order(name: str, amplitude: float) -> None:
    """Halving Δt halves the error over 5 periods (the scheme is first order for (1.2))."""
    params = SETS[name]
    theta0, duration = lower_equilibrium(params) - amplitude, 5.05 * _period(params, amplitude)
    coarse = step_error(params, theta0, 0.0, duration, 1e-4)
    fine = step_error(params, theta0, 0.0, duration, 5e-5)
    # measured ratios 1.95 (g-narrow) and 2.00 (a-small); a second-order error would give 4, a
    # reference ODE error (rtol 1e-11) would give 1
    assert 1.85 < coarse / fine < 2.15, (coarse, fine)
    assert coarse > 1e-3 * amplitude, "the error is resolved above the reference ODE's accuracy"


def test_mujoco_has_the_predicted_step_error() -> None:
    """One period of g-narrow at 0.1 rad, Δt = 0.1 ms: MuJoCo's θ equals the Euler scheme on (1.2)
    to a small part of the scheme's own error, i.e. the θ error is MuJoCo's step and nothing else."""
    amplitude = 0.1
    theta0, duration = lower_equilibrium(NARROW) - amplitude, _period(NARROW, amplitude)
    r = simulate_standing(NARROW, theta0, 0.0, duration, contact=ContactSettings(timestep=1e-4))
    scheme, _ = euler_trajectory(NARROW, theta0, 0.0, 1e-4, len(r.t) - 1)
    exact, _ = ode_trajectory(NARROW, theta0, 0.0, r.t)
    step = np.max(np.abs(scheme - exact))
    # measured: step error 0.37 % of the amplitude, MuJoCo vs scheme 0.01 % (leg inertia, contact
    # softness); 0.1 leaves room for both and still fails if the error were not the step's
    assert np.max(np.abs(r.theta - scheme)) < 0.1 * step, "MuJoCo vs semi-implicit Euler on (1.2)"
    assert step > 2e-3 * amplitude, "a step error well above the reference ODE's accuracy is resolved"


def test_resolved_timestep_keeps_a_fine_step_and_refines_a_coarse_one() -> None:
    small = lower_equilibrium(SMALL_A) - 0.1
    assert resolved_timestep(SMALL_A, small, 0.0, 5.05 * _period(SMALL_A, 0.1), 5e-4) == 1e-4
    theta0, duration = lower_equilibrium(NARROW) - 0.1, 5.05 * _period(NARROW, 0.1)
    tolerance = 5e-4  # rad: half of 1 % of the amplitude
    dt = resolved_timestep(NARROW, theta0, 0.0, duration, tolerance)
    err = step_error(NARROW, theta0, 0.0, duration, dt)
    # the returned step meets the tolerance and is not needlessly small (each scaling aims at 95 %)
    assert 0.8 * tolerance < err <= tolerance, (dt, err)
    assert dt < 0.3e-4, "the 2.2 % error at 0.1 ms needs a step about 4x smaller"


@pytest.mark.parametrize("kwargs, match", [
    ({"tolerance": 0.0}, "tolerance"),
    ({"duration": -1.0}, "duration"),
    ({"dt_max": math.nan}, "dt_max"),
    ({"tolerance": 1e-14}, "no step"),
], ids=["tolerance-zero", "duration-negative", "dt_max-nan", "tolerance-unreachable"])
def test_resolved_timestep_refuses_bad_input(kwargs: dict, match: str) -> None:
    args = {"duration": 0.3, "tolerance": 1e-4, "dt_max": 1e-4} | kwargs
    with pytest.raises(InvalidParameterError, match=match):
        resolved_timestep(NARROW, lower_equilibrium(NARROW) - 0.1, 0.0, **args)


def test_resolved_timestep_accepts_the_last_shrink(monkeypatch) -> None:
    """The error after the last allowed shrink is checked too (a fake error sequence, in rad)."""
    import legval.sim.discretization as disc

    errors = iter([1.0] * disc.MAX_SHRINKS + [1e-5])   # dt_max, then one per shrink
    monkeypatch.setattr(disc, "step_error", lambda *args: next(errors))
    monkeypatch.setattr(disc, "SHRINK_MARGIN", 0.999)  # shrinks of 1e-4/1 ~ 1e-4 each would hit the floor
    monkeypatch.setattr(disc, "MIN_STEP_RATIO", 0.0)
    dt = disc.resolved_timestep(NARROW, -3.0, 0.0, 0.1, 1.0 - 1e-9)
    assert 0 < dt < 1e-4


@pytest.mark.parametrize("call, match", [
    (lambda: euler_trajectory(NARROW, -3.0, 0.0, 0.0, 10), "dt"),
    (lambda: euler_trajectory(NARROW, -3.0, 0.0, 1e-4, -1), "n "),
    (lambda: euler_trajectory(NARROW, -3.0, 0.0, 1e-4, True), "n "),
    (lambda: euler_trajectory(NARROW, math.nan, 0.0, 1e-4, 10), "theta0"),
    (lambda: euler_trajectory(NARROW, -3.0, math.inf, 1e-4, 10), "omega0"),
    (lambda: step_error(NARROW, -3.0, 0.0, 1e4, 1e-9), "MAX_STEPS"),
    (lambda: ode_trajectory(NARROW, -3.0, 0.0, np.array([0.1, 0.2])), "starting at 0"),
], ids=["dt-zero", "n-negative", "n-bool", "theta0-nan", "omega0-inf", "too-many-steps", "t-not-from-0"])
def test_bad_input_is_refused(call, match: str) -> None:
    with pytest.raises(InvalidParameterError, match=match):
        call()


def test_a_start_that_crosses_a_critical_angle_is_refused() -> None:
    """g-narrow from θ₁° = −2.02 rad at −5 rad/s runs down into the critical angle θ*₂ = −2.15 rad
    (Φ = 0, (2.1)): a clear error, not inf/NaN or a math-domain error."""
    with pytest.raises(InvalidParameterError, match="cross Phi = 0"):
        euler_trajectory(NARROW, lower_equilibrium(NARROW), -5.0, 1e-4, 5000)
    with pytest.raises(InvalidParameterError, match="cross Phi = 0"):
        resolved_timestep(NARROW, lower_equilibrium(NARROW), -5.0, 0.5, 1e-3)
