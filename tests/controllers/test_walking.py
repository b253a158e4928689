"""The walking controller's timing and hand-over logic (controllers/walking.py)."""

from __future__ import annotations

import math

import mujoco
import pytest
from numpy.testing import assert_allclose

from legval.controllers.walking import WalkingController
from legval.experiments.biped.cases import TYPE_SETS, si_params
from legval.models.biped import build, qpos_index
from legval.theory import walking


@pytest.mark.parametrize("t", list(TYPE_SETS), ids=[f"type{t}" for t in TYPE_SETS])
def test_predicted_crossing_is_one_step_of_the_glued_orbit(t):
    """predict_next puts the next crossing one step time τ_k·T after the switch (quadrature of
    theory.walking, to round-off 1e-12), whichever the sign of dθ/dt."""
    j, delta, h = TYPE_SETS[t]
    params = si_params(j, delta, h, rho=0.1)
    ctrl = WalkingController(build(params), params, support=1)
    w = 0.5 * walking.boundary(j, delta, h).omega_switch
    for sign in (1.0, -1.0):
        ctrl.predict_next(0.25, sign * w / params.time_scale)
        assert_allclose(ctrl.t_next - 0.25, walking.step_time(j, delta, h, w) * params.time_scale,
                        rtol=1e-12, err_msg="predicted step time (s)")


def test_no_prediction_outside_the_oscillation_region():
    """Beyond the separatrix (type 1) there is no next crossing on the glued orbit: t_next = inf,
    so the swing leg stays retracted (the simulation then shows the fall)."""
    j, delta, h = TYPE_SETS["1"]
    params = si_params(j, delta, h, rho=0.1)
    ctrl = WalkingController(build(params), params, support=1)
    ctrl.predict_next(0.0, 1.1 * walking.boundary(j, delta, h).omega_switch / params.time_scale)
    assert math.isinf(ctrl.t_next)


@pytest.mark.parametrize("support,theta,expected", [(1, 1e-4, 2), (1, -1e-4, 1), (2, -1e-4, 1), (2, 1e-4, 2)],
                         ids=["1->2", "1-stays", "2->1", "2-stays"])
def test_hand_over_when_theta_crosses_zero(support, theta, expected):
    """The support follows y_s = −δ sign θ: leg 1 (+d) while θ ≤ 0, leg 2 (−d) while θ ≥ 0,
    handed over on the step nearest the crossing (θ + ω·dt/2 past 0); a change is recorded once,
    with the time of θ = 0 extrapolated linearly from the step (exact here: 1e-12)."""
    j, delta, h = TYPE_SETS["4"]
    params = si_params(j, delta, h, rho=0.1)
    model = build(params)
    data = mujoco.MjData(model)
    ctrl = WalkingController(model, params, support=support)
    ith = qpos_index(model, "theta")
    data.qpos[ith] = theta
    data.qvel[int(model.jnt_dofadr[model.joint("theta").id])] = theta / 5e-5      # θ = 0 at t = 1 + 5e-5 s
    data.time = 1.0 + 1e-4
    mujoco.mj_forward(model, data)
    ctrl.control(model, data)
    assert ctrl.support == expected
    if expected != support:
        assert len(ctrl.switch_times) == 1
        assert_allclose(ctrl.switch_times[0], 1.0 + 5e-5, rtol=1e-12, err_msg="interpolated switch time")
    else:
        assert ctrl.switch_times == []
