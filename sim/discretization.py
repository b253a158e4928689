"""MuJoCo's time-step error on the servo-constrained biped, predicted from the theory alone.

Under the servo constraint the simulated body follows (1.2) exactly within a step: the servo
solves, at the step's state (θ_n, θ'_n), the support torques that keep O and S fixed, so the
step's acceleration is θ''(θ_n, θ'_n) of (1.2). MuJoCo then advances with its semi-implicit
Euler step (Euler and implicitfast alike, since the biped has no velocity-dependent passive
force; ``mj_step1``/``mj_step2`` never run RK4)::

    θ'_{n+1} = θ'_n + Δt·θ''(θ_n, θ'_n),    θ_{n+1} = θ_n + Δt·θ'_{n+1}.

That scheme is first order in (θ, θ') for (1.2), whose inertia Φ(θ) varies with θ; its error
grows linearly with Δt and with time, and is largest near a critical angle Φ = 0 (2.1), where
the velocity term Φ'θ'²/Φ is large. Applied to (1.2) in numpy it reproduces the MuJoCo runs'
θ error to about 1 % of itself (``tests/sim/test_discretization.py``), so it can choose a step
before simulating: :func:`resolved_timestep`.

Pure numpy (no MuJoCo); SI units (s, rad, rad/s) at the interface.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.integrate import solve_ivp

from legval.theory import standing, validate
from legval.theory.errors import InvalidParameterError, SimulationDivergedError
from legval.theory.standing.law import BIPED

#: how many times :func:`resolved_timestep` shrinks the step before it gives up
MAX_SHRINKS = 6
#: the smallest step :func:`resolved_timestep` returns, as a fraction of dt_max (1000x the cost)
MIN_STEP_RATIO = 1e-3
#: each shrink scales the step by SHRINK_MARGIN·tolerance/error (the error is first order in dt)
SHRINK_MARGIN = 0.95
#: the most steps :func:`euler_trajectory` takes (two float arrays of 160 MB, about 20 s)
MAX_STEPS = 20_000_000
#: results of :func:`euler_trajectory` and :func:`step_error` kept per process (each is a pure
#: function of its arguments: choosing a step and then reporting its error asks for the same
#: trajectories again, e.g. ``legval standing``'s oscillation rows)
MEMO_SIZE = 16


#: the declared kinds of this module's arguments (checked once at entry, legval.theory.validate)
START = validate.Real(0.3, unit="rad")
RATE = validate.Real(0.0, unit="rad/s")
POSITIVE = dict(lo=0.0, lo_open=True, unit="s")


@validate.declare(params=BIPED, theta0=START, omega0=RATE, t=validate.Reals(np.array([0.0, 0.01]), ndim=1,
                                                                         min_size=1, unit="s"))
def ode_trajectory(params: standing.BipedParams, theta0: float, omega0: float, t: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """θ(t) and dθ/dt(t) (rad, rad/s) of the equation of motion (1.2) at the times ``t`` (s).

    The converged reference: integrated in τ (DOP853, rtol 1e-11, atol 1e-12) with
    theory.standing.theta_ddot.

    Args:
        params: the biped (SI).
        theta0, omega0: the start (rad, rad/s), finite.
        t: increasing times (s), t[0] = 0, at least one.

    Raises:
        InvalidParameterError: a non-finite start, or ``t`` empty, not starting at 0 or decreasing.
        SimulationDivergedError: the integration fails (the orbit runs into Φ = 0 (2.1)).
    """
    if t[0] != 0.0 or np.any(np.diff(t) < 0):
        raise InvalidParameterError("t must be a non-empty 1-d array of increasing times starting at 0 s")
    j, delta, h = params.nondimensional()
    tau = np.asarray(standing.to_nondimensional(params, t=t).tau)
    w0 = float(standing.to_nondimensional(params, omega=omega0).omega)
    if tau[-1] == 0.0:
        return np.array([float(theta0)]), np.array([float(omega0)])

    law = standing.SupportLaw(j, delta, h)  # j, δ, h checked once

    def rhs(_tau: float, y: np.ndarray) -> list[float]:
        # theta_ddot's arithmetic on 0-d arrays, its checks made once above (DOP853 calls this
        # ~2,000 times per oscillation)
        return [y[1], float(law.acceleration(np.asarray(y[0]), np.asarray(y[1])))]

    sol = solve_ivp(rhs, (0.0, float(tau[-1])), [theta0, w0], t_eval=tau, rtol=1e-11, atol=1e-12,
                    method="DOP853")
    if not sol.success or sol.y.shape[1] != tau.size:
        raise SimulationDivergedError(f"ode_trajectory: (1.2) could not be integrated: {sol.message}")
    omega = np.asarray(standing.to_si(params, omega=sol.y[1]).omega)
    return sol.y[0], omega


@validate.declare(params=BIPED, theta0=START, omega0=RATE, dt=validate.Real(1e-3, **POSITIVE),
                  n=validate.Count(10, lo=0, hi=MAX_STEPS, what="number of steps"))
def euler_trajectory(params: standing.BipedParams, theta0: float, omega0: float, dt: float, n: int
                     ) -> tuple[np.ndarray, np.ndarray]:
    """(1.2) stepped as MuJoCo steps the servo-constrained biped (semi-implicit Euler).

    Args:
        params: the biped (SI).
        theta0: initial θ (rad, paper's convention).
        omega0: initial dθ/dt (rad/s).
        dt: time step (s), > 0.
        n: number of steps, 0 <= n <= MAX_STEPS.

    Returns:
        (θ, dθ/dt) at t = k·dt, k = 0..n (rad, rad/s), each shape (n + 1,).

    Raises:
        InvalidParameterError: a bad argument, or the steps cross Φ = 0 ((2.1): the servo
            constraint cannot be kept there; MuJoCo's run would diverge too).
    """
    theta, omega = _euler(params, theta0, omega0, dt, n)
    return theta.copy(), omega.copy()


@functools.lru_cache(maxsize=MEMO_SIZE)
def _euler(params: standing.BipedParams, theta0: float, omega0: float, dt: float, n: int
           ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`euler_trajectory` on checked arguments (memoized; callers get copies)."""
    law = standing.SupportLaw(*params.nondimensional())
    ts = params.time_scale
    step = dt / ts                        # the step in units of τ
    th, w = float(theta0), float(omega0) * ts
    theta, omega = np.empty(n + 1), np.empty(n + 1)
    theta[0], omega[0] = th, w
    for k in range(1, n + 1):
        w += step * law.theta_ddot(th, w)
        th += step * w
        if not math.isfinite(th):
            break
        theta[k], omega[k] = th, w
    else:
        phi = np.asarray(standing.Phi(theta, law.j, law.delta, law.h))
        if np.all(np.sign(phi) == np.sign(phi[0])):
            return theta, omega / ts
    raise InvalidParameterError(
        f"euler_trajectory: the steps from theta0={theta0!r} rad, omega0={omega0!r} rad/s cross Phi = 0 "
        "(a critical angle (2.1)), where the servo constraint cannot be kept")


@validate.declare(params=BIPED, theta0=START, omega0=RATE, duration=validate.Real(0.01, **POSITIVE),
                  dt=validate.Real(1e-3, **POSITIVE))
def step_error(params: standing.BipedParams, theta0: float, omega0: float, duration: float, dt: float
               ) -> float:
    """max |θ_Euler − θ_(1.2)| over ``duration`` (rad): the θ error MuJoCo's step ``dt`` adds.

    Args:
        params: the biped (SI).
        theta0, omega0: the start (rad, rad/s).
        duration: time span (s), > 0.
        dt: time step (s), > 0.

    Returns:
        The largest θ deviation (rad) of :func:`euler_trajectory` from :func:`ode_trajectory`
        at the step times.
    """
    n = int(round(duration / dt))
    if n > MAX_STEPS:
        raise InvalidParameterError(
            f"duration/dt = {duration!r}/{dt!r} asks for {n} steps, more than MAX_STEPS = {MAX_STEPS}")
    return _step_error(params, theta0, omega0, dt, n)


@functools.lru_cache(maxsize=MEMO_SIZE)
def _step_error(params: standing.BipedParams, theta0: float, omega0: float, dt: float, n: int) -> float:
    """:func:`step_error` of ``n`` steps (it depends on the duration only through n; memoized)."""
    theta, _ = euler_trajectory(params, theta0, omega0, dt, n)
    exact, _ = ode_trajectory(params, theta0, omega0, np.arange(n + 1) * dt)
    return float(np.max(np.abs(theta - exact)))


@validate.declare(params=BIPED, theta0=START, omega0=RATE, duration=validate.Real(0.01, **POSITIVE),
                  tolerance=validate.Real(1e-3, lo=0.0, lo_open=True, unit="rad"),
                  dt_max=validate.Real(1e-4, **POSITIVE))
def resolved_timestep(params: standing.BipedParams, theta0: float, omega0: float, duration: float,
                      tolerance: float, dt_max: float = 1e-4) -> float:
    """The largest step ≤ ``dt_max`` whose predicted θ error over ``duration`` is ≤ ``tolerance``.

    The error is first order in the step, so the step is scaled by 0.95·tolerance/error until
    :func:`step_error` confirms the tolerance (one or two scalings).

    Args:
        params: the biped (SI).
        theta0, omega0: the start (rad, rad/s).
        duration: simulated time (s), > 0.
        tolerance: allowed θ step error (rad), > 0.
        dt_max: the step to use where it is already fine enough (s), > 0.

    Returns:
        The time step (s).

    Raises:
        InvalidParameterError: a non-positive argument, or no step down to dt_max/1000 (six
            scalings at most) meets the tolerance (a start that runs into Φ = 0, or a tolerance far
            below what the orbit allows).
    """
    dt = dt_max
    first = err = step_error(params, theta0, omega0, duration, dt)
    for _ in range(MAX_SHRINKS):
        if err <= tolerance:
            return dt
        dt *= SHRINK_MARGIN * tolerance / err
        if dt < MIN_STEP_RATIO * dt_max:
            break
        err = step_error(params, theta0, omega0, duration, dt)
    else:
        if err <= tolerance:      # the last shrink's error, not checked inside the loop
            return dt
    raise InvalidParameterError(
        f"resolved_timestep: no step down to {max(dt, MIN_STEP_RATIO * dt_max):.3g} s keeps the theta "
        f"step error within tolerance={tolerance!r} rad over duration={duration!r} s "
        f"(error {first:.3g} rad at dt_max)")
