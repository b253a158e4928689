"""The servo-constraint controller: sign conventions (one place), mirror image, feedback share."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.controllers.servo import (
    StandingServo,
    hip_ctrl_from_body_torque,
    predicted_support,
    solve_2x2,
    solve_3x3,
)
from legval.models.biped import build, qpos_index
from legval.sim.biped import initial_state, run
from legval.theory import standing
from legval.theory.standing import BipedParams

PARAMS = BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875)  # portrait а, period 0.51 s
STATES = {"lower-left": (-3.0, 0.4), "horizontal": (-math.pi / 2, -1.0), "near-up": (-0.3, 2.0)}


def _printed_q_17(theta: float, w: float, j: float, delta: float, h: float) -> float:
    """(1.7) exactly as printed: q = sin θ − [j(δ + sin θ) − θ'² dΦ/dθ]/Φ (the torque on the LEG)."""
    phi = j + h * math.cos(theta) + delta * math.sin(theta)
    dphi = -h * math.sin(theta) + delta * math.cos(theta)
    return math.sin(theta) - (j * (delta + math.sin(theta)) - w * w * dphi) / phi


@pytest.mark.parametrize("state", STATES.values(), ids=STATES.keys())
def test_hip_ctrl_is_the_printed_q_in_newton_metres(state: tuple[float, float]) -> None:
    """u = −q_body·Mgρ = +q_printed(1.7)·Mgρ: MuJoCo's +u acts on the leg, the printed q is on the leg."""
    theta, w = state
    j, delta, h = PARAMS.nondimensional()
    q_body = standing.hip_torque(theta, w, j, delta, h)
    u = hip_ctrl_from_body_torque(q_body, PARAMS)
    expected = _printed_q_17(theta, w, j, delta, h) * PARAMS.M * PARAMS.g * PARAMS.rho
    assert_allclose(u, expected, rtol=1e-12, err_msg="hip ctrl (N*m) vs printed (1.7)")


def test_hip_actuator_turns_leg_forward_and_body_back() -> None:
    """MuJoCo's joint actuator: +u on the child (leg), −u on the parent (body) — the convention the
    controller's single conversion relies on. Gravity off, feet in the air: angular momentum about
    O is conserved, so J_body·θ̈ + I_leg·φ̈ = 0 with φ̈ > 0."""
    model = build(PARAMS)
    model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    data.qpos[qpos_index(model, "body_z")] = 1.0  # 1 m up: no contact
    data.ctrl[model.actuator("hip1").id] = 1.0
    mujoco.mj_forward(model, data)
    assert data.ncon == 0
    theta_dd = data.qacc[qpos_index(model, "theta")]
    leg_dd = theta_dd + data.qacc[qpos_index(model, "hip1")]
    assert theta_dd < 0 < leg_dd, f"body accel {theta_dd}, leg accel {leg_dd} (rad/s^2)"
    # the hinge actuator is internal to the chain: no generalized force on theta, so the theta row
    # of M·qacc (total angular momentum rate about O) vanishes; solver precision: 1e-9
    force = np.zeros(model.nv)
    mujoco.mj_mulM(model, data, force, data.qacc)
    assert_allclose(force[qpos_index(model, "theta")], 0.0, atol=1e-9,
                    err_msg="rate of angular momentum about O")


@pytest.mark.parametrize("state", STATES.values(), ids=STATES.keys())
def test_leg_2_support_is_the_mirror_image(state: tuple[float, float]) -> None:
    theta, omega = state
    q1, ry1, rz1 = predicted_support(PARAMS, -theta, -omega, support=1)
    q2, ry2, rz2 = predicted_support(PARAMS, theta, omega, support=2)
    # Y -> -Y reverses torques and horizontal forces, keeps vertical ones; same arithmetic: 1e-12
    assert_allclose([q2, ry2, rz2], [-q1, -ry1, rz1], rtol=1e-12, atol=1e-14,
                    err_msg="(q, R_y, R_z) on the foot at -d")


def test_feedback_is_a_small_share_and_hip_stays_put() -> None:
    model = build(PARAMS)
    data = mujoco.MjData(model)
    servo = StandingServo(model, PARAMS)
    initial_state(model, data, PARAMS, -3.0, 0.4, servo)
    traj = run(model, data, servo, 0.1)
    # measured 1.8e-6 over this run at leg_mass/M = 1e-3 (5e-6 over 2 periods): 5e-5 bounds it with
    # margin; a sign slip in the feedforward makes the feedback carry ~all of the torque (share ~1)
    assert servo.feedback_share() < 5e-5, servo.feedback_share()
    # Cartesian stabilization holds O to rounding (measured 1.6e-19 m); 1e-12 m is a failure
    assert np.max(np.abs(traj.hip)) < 1e-12
    # the swing leg is held retracted: its foot stays clear of the floor (measured 4.0 cm)
    assert data.site("foot2").xpos[2] > 0.01


def test_solve_2x2_is_numpy_solve() -> None:
    """The servo's scalar 2×2 solve against numpy.linalg.solve (LAPACK dgesv).

    Both are LU with partial pivoting; on the pinned numpy they agree bit for bit (measured on
    23,000 systems). The assertion allows what any backward-stable solve may differ by,
    a few ulp times the condition number, normwise: |x − y| ≤ 1e-12 |y| for condition numbers
    below 1e3 (OpenBLAS picks its kernels by CPU, so another host may round differently).
    """
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(2000):
        a = rng.normal(size=(2, 2)) * 10.0 ** rng.uniform(-3, 3, size=(2, 1))  # rows of any scale
        b = rng.normal(size=2)
        if np.linalg.cond(a) > 1e3:
            continue
        x, y = np.array(solve_2x2(a[0, 0], a[0, 1], a[1, 0], a[1, 1], b[0], b[1])), np.linalg.solve(a, b)
        assert np.linalg.norm(x - y) <= 1e-12 * np.linalg.norm(y), (
            f"scalar {x.tolist()} vs numpy.linalg.solve {y.tolist()} for A={a.tolist()}, b={b.tolist()}")
        checked += 1
    assert checked > 1000, "the random systems must mostly be well conditioned for this check"


@pytest.mark.parametrize("a", [((0.0, 1.0), (0.0, 2.0)), ((1.0, 2.0), (2.0, 4.0)), ((0.0, 0.0), (0.0, 0.0))],
                         ids=["zero-column", "dependent-rows", "zero"])
def test_solve_2x2_refuses_a_singular_matrix_as_numpy_does(a: tuple[tuple[float, float], ...]) -> None:
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.solve(np.array(a), np.ones(2))
    with pytest.raises(np.linalg.LinAlgError, match="Singular"):
        solve_2x2(a[0][0], a[0][1], a[1][0], a[1][1], 1.0, 1.0)


def test_solve_3x3_is_numpy_solve() -> None:
    """The spatial servo's scalar 3×3 solve against numpy.linalg.solve (LAPACK dgesv).

    On the pinned numpy they agreed bit for bit on the host first measured (100,000 systems, among
    them near-singular ones and ones with equal pivot candidates, and every step of two spatial
    walks). OpenBLAS picks its kernels by CPU: on an AVX-512 host 11,285 of 16,946 of these
    solutions differed from numpy's in the last bits, by at most 2.4e-14 of the solution's norm,
    and one small component by 4.5e-12 of itself. The assertion is what backward stability bounds
    for condition numbers below 1e3, normwise: |x − y| ≤ 1e-12 |y| (cond · n · eps ≈ 7e-13).
    Rounded entries make equal pivot candidates, so the first-of-equals pivot choice is exercised
    too.
    """
    rng = np.random.default_rng(11)
    checked = 0
    for i in range(3000):
        a = rng.normal(size=(3, 3)) * 10.0 ** rng.uniform(-1.5, 1.5, size=(3, 1))  # rows of any scale
        if i % 3 == 0:
            a = np.round(a, 1)
        b = rng.normal(size=3)
        if np.linalg.cond(a) > 1e3:
            continue
        x, y = np.array(solve_3x3(a, b)), np.linalg.solve(a, b)
        assert np.linalg.norm(x - y) <= 1e-12 * np.linalg.norm(y), (
            f"scalar {x.tolist()} vs numpy.linalg.solve {y.tolist()} for A={a.tolist()}, b={b.tolist()}")
        checked += 1
    assert checked > 1500, "the random systems must mostly be well conditioned for this check"


@pytest.mark.parametrize("a", [((0.0, 1.0, 2.0), (0.0, 2.0, 1.0), (0.0, 3.0, 5.0)),
                               ((1.0, 2.0, 3.0), (2.0, 4.0, 6.0), (0.0, 1.0, 1.0)),
                               ((1.0, 2.0, 3.0), (4.0, 5.0, 6.0), (7.0, 8.0, 9.0))],
                         ids=["zero-column", "dependent-rows", "rank-2"])
def test_solve_3x3_refuses_a_singular_matrix_as_numpy_does(a: tuple[tuple[float, ...], ...]) -> None:
    """Exactly singular in floating point: a zero pivot appears in both factorizations."""
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.solve(np.array(a), np.ones(3))
    with pytest.raises(np.linalg.LinAlgError, match="Singular"):
        solve_3x3(a, (1.0, 1.0, 1.0))
