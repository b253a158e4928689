"""Walking in place in MuJoCo (legval.experiments.biped.walking) vs the glued portrait of theory.walking (§5).

One short walk per type 1°–4° of the region of controllability (ρ = 0.1 m keeps the periods
short): no fall, period and switch times vs the quadrature, the normal force at each switch vs
R_z = 1 − θ'²/j, the servo feedback's share. Determinism, a start outside the region (lift-off
where theory predicts) and bad input. The ≥ 20-step target is a slow test.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.controllers.servo import predicted_support
from legval.experiments.biped.cases import TYPE_SETS, si_params
from legval.experiments.biped.walking import liftoff_theory
from legval.sim.walking import simulate_walking
from legval.theory import standing, walking
from legval.theory.errors import InvalidParameterError, LiftOffAtStartError

#: the walks of the regression tests: 0.4 of each type's largest switching speed, ρ = 0.1 m
FRACTION = 0.4
N_SWITCHES = 4


def _omega0(t: str, fraction: float = FRACTION, **kw) -> tuple[standing.BipedParams, float]:
    j, delta, h = TYPE_SETS[t]
    params = si_params(j, delta, h, rho=0.1, **kw)
    return params, fraction * walking.boundary(j, delta, h).omega_switch / params.time_scale


@functools.cache
def walk(t: str):
    params, w = _omega0(t)
    return params, w, simulate_walking(params, w, N_SWITCHES)


TYPES = list(TYPE_SETS)


@pytest.mark.parametrize("t", TYPES, ids=[f"type{t}" for t in TYPES])
def test_walks_without_falling(t):
    """Every type walks its N_SWITCHES support changes; the hip point O stays put (the Cartesian
    servo holds it to round-off: < 1 µm) and the servo's feedback is < 1 % of the hip torque, i.e.
    the feedforward (1.7) of the massless-leg theory carries the walk (measured 0.1–0.3 %)."""
    _p, _w, r = walk(t)
    assert not r.fell, r.fall_reason
    assert r.n_switches == N_SWITCHES
    assert r.hip_drift < 1e-6
    assert r.feedback_share < 0.01


@pytest.mark.parametrize("t", TYPES, ids=[f"type{t}" for t in TYPES])
def test_period_and_switch_times_match_the_quadrature(t):
    """Mean measured period within 0.5 % of the quadrature (the walking target; measured 0.1–0.3 % at
    ρ = 0.1 m: the soft contact and the 1e-3·M legs), and each switch k (k = 1, 2, ...) at k·τ_k·T
    from the start within 0.5 % of the elapsed time + 2 steps of dt (the hand-over happens on the
    control step after the crossing; switch times are interpolated to θ = 0)."""
    params, w, r = walk(t)
    j, delta, h = params.nondimensional()
    step = walking.step_time(j, delta, h, w * params.time_scale) * params.time_scale
    assert_allclose(r.period, 2 * step, rtol=5e-3, err_msg="mean period (s)")
    assert_allclose(r.period_theory, 2 * step, rtol=1e-12, err_msg="theory period in the result")
    k = np.arange(1, r.n_switches + 1)
    tol = 5e-3 * k * step + 2 * r.contact.timestep
    assert np.all(np.abs(r.switch_times - k * step) <= tol), (r.switch_times, k * step)


@pytest.mark.parametrize("t", TYPES, ids=[f"type{t}" for t in TYPES])
def test_contact_forces_at_the_switch(t):
    """The old support's normal force just before each switch is R_z(0, θ') = 1 − θ'²/j ((1.8)
    corrected) at the measured switching speed, within 3e-3 Mg (the legs carry 2e-3 M and the
    soft contact lags the load by ~1 time constant; measured ≤ 1e-3). After the hand-over the new
    support carries the same load (mirror symmetry) within 0.01 Mg once SWITCH_GRACE has passed."""
    params, _w, r = walk(t)
    j = params.nondimensional()[0]
    w_sw = np.abs(r.switch_omega) * params.time_scale
    assert_allclose(r.switch_rz, 1 - w_sw**2 / j, atol=3e-3, err_msg="R_z at the switch (Mg)")
    for ts in r.switch_times[:-1]:
        k = int(np.searchsorted(r.t, ts + 5e-3))
        new = int(r.support[k])
        _q, _ry, rz = predicted_support(params, r.theta[k], r.omega[k], new)   # theory at the measured state
        assert_allclose(r.force[k, new - 1, 1], rz, atol=0.01, err_msg="new support's R_z after the switch")


def test_determinism():
    """Same inputs, same numbers: two runs of the same walk are identical to the bit."""
    params, w = _omega0("4")
    a = simulate_walking(params, w, 2)
    b = simulate_walking(params, w, 2)
    for name in ("t", "theta", "omega", "force", "switch_times"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_start_outside_the_region_lifts_off_where_theory_predicts():
    """Type 3 between the boundary's switching speed and √j: theory (standing.liftoff on the first
    support) puts R_z = 0 inside the first step; the sim (μ = 500, so the foot does not slip first)
    reports a fall by lift-off within the lift-off tolerance max(2 ms, 1 %) (measured +0.35 ms:
    the soft contact's lag)."""
    j, delta, h = TYPE_SETS["3"]
    b = walking.boundary(j, delta, h)
    params = si_params(j, delta, h, rho=0.1, mu=500.0)
    w = (b.omega_switch + 0.5 * (math.sqrt(j) - b.omega_switch)) / params.time_scale
    with pytest.raises(LiftOffAtStartError):
        walking.period(j, delta, h, w * params.time_scale)        # theory: not a controllable walk
    th = liftoff_theory(params, w)
    r = simulate_walking(params, w, 2)
    assert r.fell and "lifted off" in r.fall_reason
    assert abs(r.fall_time - th.t) <= max(2e-3, 0.01 * th.t), (r.fall_time, th.t)
    assert_allclose(r.fall_theta, th.theta, atol=0.01, err_msg="lift-off angle (rad)")


@pytest.mark.parametrize("case,exc,match", [
    ("omega0=0", InvalidParameterError, "nonzero"),
    ("omega0=nan", InvalidParameterError, "finite"),
    ("n_steps=0", InvalidParameterError, "n_steps"),
    ("d=0", InvalidParameterError, "delta > 0"),
    ("beyond-separatrix", InvalidParameterError, "oscillation region"),
    ("omega0>=sqrt(j)", LiftOffAtStartError, "R_z"),
    ("not-params", InvalidParameterError, "BipedParams"),
])
def test_bad_input_is_a_typed_error(case, exc, match):
    """Bad starts fail before any MuJoCo call with a typed error naming the condition."""
    params, w = _omega0("1")
    args = {"omega0=0": (params, 0.0, 2), "omega0=nan": (params, float("nan"), 2),
            "n_steps=0": (params, w, 0), "d=0": (params.replace(d=0.0), w, 2),
            "beyond-separatrix": (params, 1.01 * w / FRACTION, 2),
            "omega0>=sqrt(j)": (_omega0("2")[0], math.sqrt(10.0) / _omega0("2")[0].time_scale, 2),
            "not-params": ((1.0, 2.0), w, 2)}[case]
    with pytest.raises(exc, match=match):
        simulate_walking(*args)


@pytest.mark.parametrize("t", TYPES, ids=[f"type{t}" for t in TYPES])
def test_regulator_moves_the_switching_angle_only_slightly(t):
    """The amplitude regulator (default) holds the first integral c (1.4) of every step within 2 %
    of its start value (measured: ≤ 1.1 %, the worst in type 4's first steps, before the one-step
    correction catches up with the contact's energy loss; the switching angle's dt-quantization
    adds ~±0.4 % of noise) with switching-angle offsets ≤ 1e-3 rad (its bound; measured ≤ 5e-4);
    it adds no torque."""
    params, w, r = walk(t)
    j, delta, h = params.nondimensional()
    c0 = ((j + h) * w * params.time_scale) ** 2
    assert r.regulated
    assert_allclose(r.switch_c / c0, 1.0, atol=0.02, err_msg="first integral at each switch / start value")
    assert np.max(np.abs(r.switch_offsets)) <= 1e-3


@pytest.mark.slow
def test_twenty_steps_without_falling(slow_scale):
    """The walking target: ≥ 20 consecutive support changes without a fall, period within 0.5 % of the
    quadrature (regulated). Without the regulator the same walk drifts: c changes by > 1 % over 20
    switches (measured −3.3 % for type 4 at 0.6; the soft contact's load transfer loses energy),
    so the regulator is needed for the 0.5 % target. Reduced: type 4 (the shortest step); full:
    every type."""
    for t in (["4"] if slow_scale == "reduced" else TYPES):
        params, w = _omega0(t, fraction=0.6)
        j, delta, h = params.nondimensional()
        c0 = ((j + h) * w * params.time_scale) ** 2
        r = simulate_walking(params, w, 20)
        assert not r.fell and r.n_switches == 20, (t, r.fall_reason)
        assert_allclose(r.period, r.period_theory, rtol=5e-3, err_msg=f"type {t} period")
        assert abs(r.switch_c[-1] / c0 - 1) < 0.01
        free = simulate_walking(params, w, 20, regulate=False)
        assert not free.fell
        assert abs(free.switch_c[-1] / c0 - 1) > 0.01, f"type {t}: unregulated drift"


def test_a_run_that_raised_is_a_bare_row_the_summary_counts():
    """evaluate turns an error into a frozen WalkingRow (status "error", the message in error) that
    the summary counts as a walk with 0 switches and no period; its dict has only the common fields."""
    import dataclasses

    from legval.experiments.biped import walking as exp
    from legval.experiments.common.rows import Status, row_dict

    case = exp.Case("walk", "1", 0.6, "quick", 0)        # n_steps = 0: refused before any MuJoCo call
    row = exp.evaluate(case)
    assert type(row) is exp.WalkingRow and row.status is Status.ERROR
    assert row.error.startswith("InvalidParameterError") and "n_steps" in row.error
    with pytest.raises(dataclasses.FrozenInstanceError):
        row.error = ""  # type: ignore[misc]
    assert set(row_dict(row)) == {f.name for f in dataclasses.fields(exp.WalkingRow)}
    assert row_dict(row)["status"] == "error" and row.runner == "loop", "an error row still names its runner"
    summary = exp.summarize([row])
    assert summary["walks"] == 1 and summary["walked_without_fall"] == 0 and summary["min_switches"] == 0
    assert math.isnan(summary["max_abs_period_rel_err"]) and summary["period_within_0.5pct"] is False
    assert math.isnan(summary["max_feedback_share"]) and summary["outside"] == 0
