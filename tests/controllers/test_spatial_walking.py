"""controllers.spatial_walking: the angle read-out, the j = 1 feedforward, the stance symmetry of
the foot placement."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from legval.controllers.spatial_walking import SpatialWalkingController, body_angle, cross3
from legval.models.biped_3d import build
from legval.sim.spatial_walking import initial_state
from legval.theory import spatial_walking, standing
from legval.theory.standing import BipedParams

P = BipedParams(10.0, 0.4, 0.0, 0.2, 0.4)
W0 = 0.2 / P.time_scale


def _started(speed: float, support: int = 2):
    m = build(P)
    d = mujoco.MjData(m)
    g = spatial_walking.gait(P, W0, speed)
    ctrl = SpatialWalkingController(m, P, support, g.entry_speed)
    initial_state(m, d, P, W0 if support == 2 else -W0, g, ctrl)
    ctrl.placements.clear()
    ctrl.entries.clear()
    ctrl.start(d, W0)
    return m, d, g, ctrl


def test_body_angle_is_the_papers_theta() -> None:
    m = build(P)
    d = mujoco.MjData(m)
    th, om = -0.3, 0.7
    d.qpos[0:7] = (0, 0, P.H, math.cos(th / 2), math.sin(th / 2), 0, 0)
    d.qvel[3] = om
    mujoco.mj_kinematics(m, d)
    got = body_angle(m, d)
    assert got[0] == pytest.approx(th, abs=1e-12) and got[1] == pytest.approx(om, abs=1e-12)
    c = d.site_xpos[m.site("C").id]                       # C = O + ρ(0, −sin θ, cos θ)
    np.testing.assert_allclose(c, (0, -P.rho * math.sin(th), P.H + P.rho * math.cos(th)), atol=1e-12)


def test_control_measures_the_body_angle_as_body_angle() -> None:
    """The simulation loop records the angle the controller measured instead of measuring it a
    second time: both are the same function of the same state (equal bits)."""
    m, d, g, ctrl = _started(0.5)
    for _ in range(3):
        mujoco.mj_step1(m, d)
        ctrl.control(m, d)
        assert (ctrl.theta, ctrl.theta_dot) == body_angle(m, d)
        mujoco.mj_step2(m, d)


def test_lateral_feedforward_is_1_7_with_j_1() -> None:
    m, d, g, ctrl = _started(0.5)
    mujoco.mj_step1(m, d)
    ctrl.control(m, d)
    th, thd = body_angle(m, d)
    # leg 2 (foot −d) is the mirror image: q on the body for the foot +d at (−θ, −θ'), mirrored;
    # hip ctrl (+u on the leg) = −q_body·Mgρ (printed (1.7), errata); 1e-6 relative: the measured
    # foot point S vs the nominal (0, −d, 0) (the pre-load is < 1 µm)
    q_body = -float(standing.hip_torque(-th, -thd * P.time_scale, 1.0, 0.5, 1.0))
    assert ctrl.u_ff[-1][0] == pytest.approx(-q_body * P.M * P.g * P.rho, rel=1e-6)
    # the slide carries the massless leg's axial force −R·e_leg > 0
    assert ctrl.u_ff[-1][2] > 0


def test_placement_is_symmetric_at_the_periodic_gait() -> None:
    m, d, g, ctrl = _started(0.5)
    # the entry (ξ, ξ') = (−α, ξ'*) of the gait; the planned next offset is α again (exit speed =
    # entry speed): 1e-6 from the entry measured in MuJoCo's state (rounding, the pre-load)
    alpha = g.foot_offset / P.rho
    xi0, v0 = ctrl.entries[-1]
    assert xi0 == pytest.approx(-alpha, rel=1e-9)
    assert v0 == pytest.approx(g.entry_speed * P.time_scale / P.rho, rel=1e-9)
    assert ctrl.placements[-1] == pytest.approx(alpha, rel=1e-6)
    # the swing foot's target: a ahead of the hip's predicted exit, itself a ahead of the foot
    target = ctrl._path[1]
    assert target[0] == pytest.approx(g.foot_offset + 2 * g.foot_offset, rel=1e-6)
    assert target[1] == pytest.approx(P.d, rel=1e-12)        # leg 1 lands on its own side, +d


def test_cross3_is_numpy_cross_bit_for_bit() -> None:
    """The controller's scalar cross product makes numpy.cross's products and differences in
    the same order, so the result must be identical, not merely close (vectors of any scale)."""
    rng = np.random.default_rng(3)
    for _ in range(2000):
        a, b = (rng.normal(size=3) * 10.0 ** rng.uniform(-6, 6, size=3) for _ in range(2))
        got, want = cross3(a, b), np.cross(a, b)
        assert np.array_equal(got, want), f"cross3({a.tolist()}, {b.tolist()}) = {got} != {want}"
