"""sim/biped.py: contact force frame, pre-loaded start, slip onset, divergence."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.controllers.servo import StandingServo
from legval.models.biped import build
from legval.sim.biped import (
    check_start,
    foot_force_lists,
    foot_forces,
    initial_state,
    predicted_forces,
    run,
)
from legval.sim.discretization import ode_trajectory
from legval.sim.loop import DivergenceCheck, check_finite
from legval.theory import standing
from legval.theory.errors import LiftOffAtStartError, SimulationDivergedError
from legval.theory.standing import BipedParams

PARAMS = BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875)  # portrait а, period 0.51 s


def _run(params: BipedParams, theta0: float, omega0: float, duration: float):
    model = build(params)
    data = mujoco.MjData(model)
    servo = StandingServo(model, params)
    initial_state(model, data, params, theta0, omega0, servo)
    return run(model, data, servo, duration), params.M * params.g


def test_force_at_the_equilibrium_is_the_weight() -> None:
    """At θ°₁ (2.2) at rest the theory gives R_z = 1, R_y = 0: checks the contact-frame conversion's
    signs (upward normal, no spurious tangential) with weightless legs (gravcomp)."""
    j, delta, _ = PARAMS.nondimensional()
    theta1 = float(standing.stationary_points(j, delta)[0])
    traj, mg = _run(PARAMS, theta1, 0.0, 0.05)
    # measured |R_z - 1| = 6e-15 and |R_y| = 2e-15 (a static state is exact whatever the contact's
    # softness); 1e-9 leaves room for solver-tolerance changes but catches any sign or frame slip
    assert_allclose(traj.force[:, 1] / mg, 1.0, atol=1e-9, err_msg="R_z at the lower equilibrium")
    assert_allclose(traj.force[:, 0] / mg, 0.0, atol=1e-9, err_msg="R_y at the lower equilibrium")
    assert_allclose(traj.theta, theta1, atol=1e-9, err_msg="theta stays at the equilibrium (rad)")


def test_contact_point_is_the_papers_support_point() -> None:
    """MuJoCo's contact point (middle of the overlap) is S = (d, 0) up to half the pre-load."""
    model = build(PARAMS)
    data = mujoco.MjData(model)
    pen = initial_state(model, data, PARAMS, -3.0, 0.4, StandingServo(model, PARAMS))
    assert data.ncon == 1
    # geometry: the sphere's lowest point at depth pen, the contact point at -pen/2; 1e-12 m
    assert_allclose(data.contact[0].pos, [0.0, PARAMS.d, -0.5 * pen], atol=1e-12,
                    err_msg="contact point (m) vs S = (d, 0)")
    assert 0 < pen < 3e-6, f"pre-load penetration {pen} m (measured 3.4e-7 m)"


def test_preloaded_start_has_no_transient() -> None:
    """The first measured force equals the theory at the start (penetration solved), and stays on it."""
    traj, mg = _run(PARAMS, -3.0, 0.4, 0.02)
    rz, ry = predicted_forces(PARAMS, traj.theta, traj.omega)
    # measured |dR_z(0)| = 8.6e-8 (leg_mass/M = 1e-3); a zero-penetration start is off by O(1) (a 2 Mg
    # spike, measured): 1e-6 separates the two by far
    assert_allclose(traj.force[0, 1] / mg, rz[0], atol=1e-6, err_msg="R_z at t = 0")
    # over the first 20 ms: measured max 8.6e-8 for R_z, 6.1e-7 for R_y; 5e-6 bounds them 8x
    assert_allclose(traj.force[:, 1] / mg, rz, atol=5e-6, err_msg="R_z(t), first 20 ms")
    assert_allclose(traj.force[:, 0] / mg, ry, atol=5e-6, err_msg="R_y(t), first 20 ms")
    assert np.all(traj.foot_gap < 0), "the foot stays pressed into the floor"


def test_slip_onset_where_the_needed_friction_reaches_mu() -> None:
    """Slip onset vs theory: first time |R_y|/R_z (theory, along (1.2)) reaches μ."""
    mu = 1.0
    params = PARAMS.replace(mu=mu)
    theta0, omega0 = -math.pi / 2, 0.5 / params.time_scale  # lifts off at tau = 1.61 (theory)
    t = np.linspace(0.0, 0.3, 30001)
    th, om = ode_trajectory(params, theta0, omega0, t)
    rz, ry = predicted_forces(params, th, om)
    need = np.abs(ry) - mu * rz
    k = int(np.flatnonzero(need >= 0)[0])
    t_slip = t[k - 1] - need[k - 1] * (t[k] - t[k - 1]) / (need[k] - need[k - 1])
    traj, _ = _run(params, theta0, omega0, t_slip + 0.02)
    assert traj.slip_time is not None
    # the foot is still at rest up to the slip: friction saturates within the contact's time
    # constant (0.5 ms); measured dt = -0.05 ms -> 1 ms bound (the lift-off target is 2 ms)
    assert abs(traj.slip_time - t_slip) < 1e-3, (traj.slip_time, t_slip)


@pytest.mark.parametrize("start", [(-math.pi / 2, 30.0), (-2.0, 40.0)], ids=["fast-horizontal", "fast-low"])
def test_start_with_negative_rz_is_refused(start: tuple[float, float]) -> None:
    with pytest.raises(LiftOffAtStartError, match=r"R_z"):
        check_start(PARAMS, *start)


def test_divergence_is_an_error_not_an_auto_reset() -> None:
    model = build(PARAMS)
    data = mujoco.MjData(model)
    data.qpos[0] = np.nan
    mujoco.mj_step(model, data)
    assert not np.all(np.isfinite(data.qpos)), "autoreset is disabled: the NaN stays visible"
    with pytest.raises(SimulationDivergedError, match="diverged"):
        check_finite(model, data)


@pytest.mark.parametrize("spoil", ["nan-qpos", "inf-qvel", "warning"])
def test_divergence_check_made_once_sees_later_changes(spoil: str) -> None:
    """A run makes its DivergenceCheck before the first step: its views must follow MjData."""
    model = build(PARAMS)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    check = DivergenceCheck(model, data)
    check()  # a clean state passes
    if spoil == "nan-qpos":
        data.qpos[1] = np.nan
    elif spoil == "inf-qvel":
        data.qvel[0] = np.inf
    else:
        data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number += 1
    with pytest.raises(SimulationDivergedError, match="diverged"):
        check()


def test_divergence_check_passes_huge_finite_states() -> None:
    """The fast test (the sum of qpos and qvel finite) overflows for entries near 1e308; such a
    state is finite and carries no warning, so it must pass, as it did before the fast test."""
    model = build(PARAMS)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    data.qpos[0], data.qpos[1], data.qvel[0] = 1.7e308, 1.7e308, -1e300
    DivergenceCheck(model, data)()
    check_finite(model, data)


def test_foot_forces_are_the_contact_frame_transposed_times_the_force() -> None:
    """The scalar conversion against the matrix form frame^T·f of every contact on the foot.

    The scalar sums are numpy's order (the bits agreed on every step of the trajectories compared
    on the project machine); 1e-14 of the force's size allows another BLAS's rounding."""
    model = build(PARAMS)
    data = mujoco.MjData(model)
    initial_state(model, data, PARAMS, -2.0, 0.6, StandingServo(model, PARAMS))  # ends in mj_forward
    foot = model.geom("foot1").id
    assert data.ncon == 1 and foot in (data.contact[0].geom1, data.contact[0].geom2)
    f = np.zeros(6)
    mujoco.mj_contactForce(model, data, 0, f)
    sign = 1.0 if data.contact[0].geom2 == foot else -1.0
    expected = sign * (data.contact[0].frame.reshape(3, 3).T @ f[:3])
    got = foot_forces(model, data, (foot, model.geom("foot2").id))
    assert_allclose(got[0], expected, rtol=0, atol=1e-14 * np.linalg.norm(expected),
                    err_msg="ground force on foot 1 (N, world)")
    assert_allclose(got[1], 0.0, atol=0, err_msg="foot 2 has no contact: zero force")
    assert foot_force_lists(model, data, (foot,)) == [got[0].tolist()]
    assert expected[2] > 0, "the floor pushes the foot up"
