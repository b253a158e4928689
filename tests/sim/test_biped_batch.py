"""sim.biped_batch: K robots under the vectorized servo reproduce controllers.servo.StandingServo
run one by one (sim.biped.run) on the same starts."""

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.controllers.servo import StandingServo
from legval.models.biped import build
from legval.models.contact import ContactSettings
from legval.sim.biped import initial_state, run
from legval.sim.biped_batch import BatchServo, run_batch, start_batch
from legval.theory import standing
from legval.theory.errors import InvalidParameterError

MEDIUM = standing.BipedParams(10.0, 0.5, 2.5, 0.125, 0.75)   # legval.experiments.biped.standing "a-medium"
SMALL = standing.BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875)  # "a-small"


def _pair(params, theta0, omega0, duration):
    model = build(params, ContactSettings())
    servo = StandingServo(model, params)
    datas = start_batch(model, params, theta0, omega0, servo)
    batch = run_batch(model, datas, BatchServo(model, params, servo), duration)
    single = []
    for th, w in zip(theta0, omega0, strict=True):
        d = mujoco.MjData(model)
        sv = StandingServo(model, params)
        initial_state(model, d, params, th, w, sv)
        single.append(run(model, d, sv, duration))
    return batch, single


@pytest.fixture(scope="module")
def standing_pair():
    return _pair(MEDIUM, [0.1, 0.25, 0.4], [0.0, 0.0, 0.3], 0.03)


def test_batched_servo_matches_standing_servo(standing_pair):
    batch, single = standing_pair
    for i, s in enumerate(single):
        n = len(s.t)
        assert_allclose(batch.t[:n], s.t, atol=1e-12, err_msg="sample times")
        # the batched law reuses the previous step's hip-point acceleration (one dt = 0.1 ms lag) and
        # refreshes the response every 100 steps; measured |Δθ| ≤ 1.3e-8 rad over 0.03 s: 1e-6 rad
        assert_allclose(batch.theta[i, :n], s.theta, atol=1e-6, err_msg=f"theta of robot {i}")
        # support force: the one-step lag makes F_Z trail by about one step; F_Z changes by ≤ 2e-5
        # relative per step here (θ'0 = 0.3 rad/s, measured 2.0e-5): 1e-4 relative, and 1e-3 N in F_Y
        assert_allclose(batch.force[i, :n, 1], s.force[:, 1], rtol=1e-4, err_msg=f"F_Z of robot {i}")
        assert_allclose(batch.force[i, :n, 0], s.force[:, 0], atol=1e-3, err_msg=f"F_Y of robot {i}")
        # the servo constraint: the hip point O stays put (measured ~6e-9 m); 1e-7 m
        assert np.abs(batch.hip[i, :n]).max() < 1e-7, f"hip point of robot {i} drifted"


def test_liftoff_time_matches_the_single_run():
    # theory.standing.liftoff gives t ≈ 0.1406 s for this start (a-small, θ0 = 0.8 rad, 2 rad/s)
    batch, (single,) = _pair(SMALL, [0.8], [2.0], 0.16)
    assert single.liftoff_time is not None and batch.liftoff_time[0] is not None
    # same law up to the one-step lag: the F_Z zero crossing within one step (1e-4 s)
    assert abs(batch.liftoff_time[0] - single.liftoff_time) < 1e-4, "lift-off time"
    stop = np.flatnonzero(np.isfinite(batch.theta[0]))[-1]
    assert batch.t[stop] <= single.t[-1] + 1e-9, "robot stepped longer than stop_after_liftoff"
    assert np.all(np.isnan(batch.theta[0, stop + 1:])), "samples after the stop must be NaN"


def test_bad_input():
    model = build(MEDIUM, ContactSettings())
    servo = StandingServo(model, MEDIUM)
    with pytest.raises(InvalidParameterError, match="equally long"):
        start_batch(model, MEDIUM, [0.1, 0.2], [0.0], servo)
    datas = start_batch(model, MEDIUM, [0.1], [0.0], servo)
    with pytest.raises(InvalidParameterError, match="duration"):
        run_batch(model, datas, BatchServo(model, MEDIUM, servo), 0.0)
    with pytest.raises(InvalidParameterError, match="response_every"):
        run_batch(model, datas, BatchServo(model, MEDIUM, servo), 0.01, response_every=0)
