"""Static runs of the leg in MuJoCo (sim/static.py) against the optimum of Problem 2.1.

Tolerances were measured with the chosen contact settings (docs/contact-model.md) on MuJoCo 4.0.1,
4.1.0 and 4.2.0: under the optimal torques as simulated (held_optimum: on a friction edge λ = 1 − 1e-10)
|F/F_rigid − 1| and |N/N_rigid − 1| ≤ 2e-15 and the foot did not move at all (displacement 0.0 m) on
every case below; stick at λ = 0.99, slip at λ = 1.01 of the rigid threshold.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.controllers.constant import ConstantTorques
from legval.models.leg import CHOSEN, build, leg_inertia, static_pose
from legval.sim.static import (
    EDGE_MARGIN,
    STICK_SPEED,
    contact_force_paper,
    fit_growth_rate,
    held_optimum,
    preload,
    quiet_mujoco_warnings,
    run_static,
    slip_growth,
    torques_on_path,
)
from legval.theory.errors import InvalidParameterError, ModelError, SimulationDivergedError
from legval.theory.static_force import LegParams, Regime, contact_force, force_coefficients, max_friction

FIG2 = LegParams.uniform_rods(0.15, 0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
FIG4 = LegParams.uniform_rods(0.15, 0.19, mu=1.0, h=0.28, M1max=43.0, M2max=30.0)
HEAVY_UP = LegParams.uniform_rods(0.15, 0.17, 2.0, 1.5, mu=0.5, h=0.24, M1max=43.0, M2max=10.0, delta=0.3)
HEAVY_FLAT = HEAVY_UP.replace(delta=0.0)
HEAVY_DOWN = LegParams(l1=0.15, l2=0.19, a1=0.06, b1=0.01, a2=0.11, b2=-0.02, m1=2.0, m2=1.5, delta=-0.25,
                       mu=0.8, h=0.24, M1max=43.0, M2max=10.0)
E2, E1, V = Regime.FRICTION_EDGE_M2, Regime.FRICTION_EDGE_M1, Regime.BOX_VERTEX

#: (id, params, x (m), gamma, expected regime): both γ, both regimes (edges M1/M2, box vertex),
#: massless and heavy rods, δ = 0 and δ ≠ 0, centre-of-mass offsets b_i ≠ 0
CASES = [
    ("fig2-g+1-x-0.085-edgeM2", FIG2, -0.085, 1, E2),
    ("fig2-g+1-x+0.127-edgeM1", FIG2, 0.127, 1, E1),
    ("fig2-g-1-x-0.169-edgeM1", FIG2, -0.169, -1, E1),
    ("fig2-g-1-x+0.085-edgeM2", FIG2, 0.085, -1, E2),
    ("fig4mu1-g+1-x-0.077-vertex", FIG4, -0.077, 1, V),
    ("fig4mu1-g-1-x-0.154-vertex", FIG4, -0.154, -1, V),
    ("fig4mu1-g+1-x+0.077-edgeM1", FIG4, 0.077, 1, E1),
    ("heavy-d+0.3-g+1-x+0.127-vertex", HEAVY_UP, 0.127, 1, V),
    ("heavy-d+0.3-g+1-x-0.042-edgeM2", HEAVY_UP, -0.042, 1, E2),
    ("heavy-d+0.3-g-1-x+0.085-edgeM2", HEAVY_UP, 0.085, -1, E2),
    ("heavy-d0-g-1-x-0.169-vertex", HEAVY_FLAT, -0.169, -1, V),
    ("heavy-d0-g+1-x+0.085-edgeM1", HEAVY_FLAT, 0.085, 1, E1),
    ("heavy-d-0.25-offsets-g+1-x+0.048-vertex", HEAVY_DOWN, 0.048, 1, V),
    ("heavy-d-0.25-offsets-g-1-x0-edgeM2", HEAVY_DOWN, 0.0, -1, E2),
]
IDS = [c[0] for c in CASES]


def _run(params: LegParams, x: float, gamma: int, M1: float, M2: float):
    model = build(params, x, gamma)
    pose = static_pose(params, x, gamma)
    N = float(contact_force(params, x, gamma, M1, M2)[1])
    return run_static(model, params, pose, ConstantTorques(M1, M2), N)


@pytest.mark.parametrize(("name", "params", "x", "gamma", "regime"), CASES, ids=IDS)
def test_optimal_torques_give_F_star_N_star(name, params, x, gamma, regime) -> None:
    held = held_optimum(params, x, gamma)
    opt = held.optimum
    assert opt.regime[()] is regime, "the case covers the regime it is named after"
    if regime is V:  # inside the cone already: the optimum itself is run
        assert (float(held.M1), float(held.M2)) == (float(opt.M1), float(opt.M2))
    else:  # on the friction edge: the free torque moved to λ = 1 − EDGE_MARGIN (linear algebra, 1e-12)
        assert_allclose(float(held.lam), 1 - EDGE_MARGIN, rtol=1e-12, err_msg=f"{name}: λ held")
        fixed = (held.M2, opt.M2) if regime is E2 else (held.M1, opt.M1)
        assert float(fixed[0]) == float(fixed[1]), "the saturated torque stays on its limit"
    # the rigid force moves by O(margin) from F*: measured ≤ 1.3 EDGE_MARGIN on these cases
    assert_allclose(float(held.F), float(opt.F), rtol=10 * EDGE_MARGIN, err_msg=f"{name}: F of λ vs F*")
    r = _run(params, x, gamma, float(held.M1), float(held.M2))
    # measured ≤ 2e-15; 1e-9 allows solver-tolerance (1e-12) effects, 5 decades below the 1e-4 target
    assert_allclose(r.F, float(held.F), rtol=1e-9, err_msg=f"{name}: simulated F vs the rigid (1.20)")
    assert_allclose(r.N, float(held.N), rtol=1e-9, err_msg=f"{name}: simulated N vs the rigid (1.20)")
    assert_allclose(r.F, float(opt.F), rtol=1e-4, err_msg=f"{name}: simulated F vs F* (the target)")
    assert r.sticks and r.slip_speed <= STICK_SPEED
    # measured 0.0 m: noslip holds the tangential velocity at zero to its 1e-12 tolerance
    assert abs(r.displacement) <= 1e-9, f"{name}: foot displacement {r.displacement} m"
    # the contact point is P by construction (models/leg.py): round-off only
    assert r.contact_offset <= 1e-12
    if regime is V:  # box vertex: the foot holds with friction to spare, F*/N* < μ (2.11)
        assert r.F / r.N < params.mu * (1 - 1e-3)


@pytest.mark.parametrize(("name", "params", "x", "gamma", "regime"), CASES, ids=IDS)
def test_sticks_at_99_and_slips_at_101_percent_of_threshold(name, params, x, gamma, regime) -> None:
    """On the path through the optimum along its active constraint (rigid threshold λ = 1)."""
    below = _run(params, x, gamma, *torques_on_path(params, x, gamma, 0.99))
    above = _run(params, x, gamma, *torques_on_path(params, x, gamma, 1.01))
    assert below.sticks, f"{name}: slipped at 99 % (slip speed {below.slip_speed} m/s)"
    assert not above.sticks, f"{name}: held at 101 % (slip speed {above.slip_speed} m/s)"
    # a slipping foot moves by far more than the stick limits (measured ≥ 2e-2 m/s or lost contact)
    assert (above.slip_speed > 1e3 * STICK_SPEED or not above.in_contact
            or abs(above.displacement) > 1e-3)


def test_contact_force_conversion_matches_joint_space_equilibrium() -> None:
    """F, N from mj_contactForce (geom order, frame rows) = the force whose generalized force
    J_Pᵀ (F, N) is MuJoCo's qfrc_constraint, J_P the foot-point Jacobian in O1xy."""
    params, x, gamma = HEAVY_UP, -0.042, 1
    opt = max_friction(params, x, gamma)
    model = build(params, x, gamma)
    data = mujoco.MjData(model)
    pose = static_pose(params, x, gamma)
    torques = ConstantTorques(float(opt.M1), float(opt.M2))
    preload(model, data, params, pose, torques, float(opt.N))
    mujoco.mj_step(model, data, nstep=200)
    F, N, point = contact_force_paper(model, data)
    jac = np.zeros((3, model.nv))
    c = data.contact[0]
    mujoco.mj_jac(model, data, jac, None, c.pos, model.body("foot").id)
    rot = data.xmat[model.body("plane_frame").id].reshape(3, 3)
    J = (rot.T @ jac)[1:, :2]  # d(paper x, y)/d(q1, q2)
    # linear algebra on O(1) quantities: 1e-9 relative to forces of ~100 N
    assert_allclose(J.T @ [F, N], data.qfrc_constraint[:2], rtol=1e-9, atol=1e-7,
                    err_msg="J_P^T (F, N) = qfrc_constraint")
    assert_allclose(point, [x, -params.h], atol=1e-9, err_msg="contact point stays at P")
    assert N > 0 and F > 0, "plane pushes the foot up and along +x at the optimum"


def test_preload_sets_first_contact_force_to_the_rigid_prediction() -> None:
    params, x, gamma = FIG2, 0.127, 1
    opt = max_friction(params, x, gamma)
    model = build(params, x, gamma)
    data = mujoco.MjData(model)
    eps = preload(model, data, params, static_pose(params, x, gamma),
                  ConstantTorques(float(opt.M1), float(opt.M2)), float(opt.N))
    F, N, _ = contact_force_paper(model, data)
    # Brent's method to 1e-13 relative in N; F follows from the same solve (measured 1e-14)
    assert_allclose(N, float(opt.N), rtol=1e-11, err_msg="pre-loaded N at t = 0")
    assert_allclose(F, float(opt.F), rtol=1e-9, err_msg="F at t = 0")
    # stiff contact (solref 2 ms): penetration of tens of µm at ~100 N, well inside the solimp width 0.5 mm
    assert 0 < eps < 5e-4


def test_run_is_deterministic() -> None:
    params, x, gamma = HEAVY_DOWN, 0.0, -1
    opt = max_friction(params, x, gamma)
    a = _run(params, x, gamma, float(opt.M1), float(opt.M2))
    b = _run(params, x, gamma, float(opt.M1), float(opt.M2))
    assert a == b, "same input, same numbers (bitwise)"


def test_torques_lifting_the_foot_raise_before_simulation() -> None:
    params, x, gamma = FIG2, 0.0, 1
    # massless leg: N = n2 M2 at M1 = 0, so M2 = -5/n2 asks the plane to pull with 5 N
    M2 = -5.0 / float(force_coefficients(params, x, gamma).n2)
    assert_allclose(contact_force(params, x, gamma, 0.0, M2)[1], -5.0, err_msg="rigid N of the case")
    with pytest.raises(ModelError, match=r"\(1\.18\)"):
        _run(params, x, gamma, 0.0, M2)


def test_divergence_is_reported_as_typed_error() -> None:
    """MuJoCo's default settings blow up on this case (docs/contact-model.md, rung 1): the NaN
    must surface as SimulationDivergedError, not as a silent auto-reset."""
    params, x, gamma = FIG2, 0.1, 1
    opt = max_friction(params, x, gamma)
    model = build(params, x, gamma, "default")
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_AUTORESET
    with quiet_mujoco_warnings() as messages, pytest.raises(SimulationDivergedError, match="diverged"):
        run_static(model, params, static_pose(params, x, gamma),
                   ConstantTorques(float(opt.M1), float(opt.M2)), float(opt.N))
    assert messages, "MuJoCo's own warning was captured, not printed"


def test_held_optimum_is_the_threshold_path_at_one_minus_the_margin() -> None:
    xs = np.array([-0.085, 0.0, 0.127])
    held = held_optimum(FIG2, xs, 1)  # vectorized over x
    for i, x in enumerate(xs):
        # the same line as the threshold search, solved in closed form: linear algebra, 1e-12
        assert_allclose([held.M1[i], held.M2[i]], torques_on_path(FIG2, float(x), 1, 1 - EDGE_MARGIN),
                        rtol=1e-12, err_msg=f"x = {x}: held torques vs the path at λ = 1 − margin")
    exact = held_optimum(FIG2, xs, 1, margin=0.0)
    opt = max_friction(FIG2, xs, 1)
    assert_allclose(exact.M1, opt.M1, rtol=1e-13, err_msg="margin 0: the optimum itself")
    assert_allclose(exact.F, opt.F, rtol=1e-13)
    with pytest.raises(InvalidParameterError, match="margin"):
        held_optimum(FIG2, 0.0, 1, margin=1.0)
    with pytest.raises(InvalidParameterError, match="margin"):
        held_optimum(FIG2, 0.0, 1, margin=float("nan"))


#: the Fig. 2 friction-edge optima whose λ = 1 run slips on MuJoCo 4.2.0 (and holds on 4.0.1/4.1.0)
EDGE_CASES = [("fig2-g+1-x+0.127", 0.127, 1), ("fig2-g+1-x0", 0.0, 1), ("fig2-g-1-x-0.1", -0.1, -1)]


@pytest.mark.parametrize(("name", "x", "gamma"), EDGE_CASES, ids=[c[0] for c in EDGE_CASES])
def test_feet_hold_at_every_margin_inside_the_cone(name, x, gamma) -> None:
    """Inside the cone the hold is physically defined: measured holding with the same F to the last
    digit on mujoco 4.0.1, 4.1.0 and 4.2.0 down to λ = 1 − 1e-14."""
    for k in (4, 8, 12):
        lam = 1 - 10.0**-k
        M1, M2 = torques_on_path(FIG2, x, gamma, lam)
        r = _run(FIG2, x, gamma, M1, M2)
        F = float(contact_force(FIG2, x, gamma, M1, M2)[0])
        assert r.sticks, f"{name}: slipped at λ = 1 − 1e-{k}"
        # noslip holds the tangential velocity at zero: measured 0.0 m on all three releases
        assert abs(r.displacement) <= 1e-12, f"{name}: moved {r.displacement} m at λ = 1 − 1e-{k}"
        assert_allclose(r.F, F, rtol=1e-9, err_msg=f"{name}: F vs (1.20) at λ = 1 − 1e-{k}")


def test_leg_inertia_reads_the_compiled_model() -> None:
    """The masses MuJoCo integrates, in the theory's terms: uniform rods m l²/12 at (a_i, b_i), the foot
    body at the sphere's centre (model-building arithmetic: 1e-12)."""
    inertia = leg_inertia(build(HEAVY_DOWN, 0.0, -1))
    assert_allclose([inertia.m1, inertia.m2], [2.0, 1.5], rtol=1e-12)
    assert_allclose(inertia.com1, (0.06, 0.01), atol=1e-12)
    assert_allclose(inertia.com2, (0.11, -0.02), atol=1e-12)
    assert_allclose([inertia.I1, inertia.I2], [2.0 * 0.15**2 / 12, 1.5 * 0.19**2 / 12], rtol=1e-9)
    assert inertia.foot_mass > 0
    with pytest.raises(ModelError, match="MjModel"):
        leg_inertia("leg.xml")


def test_growth_rate_fit_recovers_a_known_exponential() -> None:
    """c + a e^(σt) + b e^(−σt) sampled as the slip is (0.5 ms, 1e-10…1e-5 m): σ back to 1e-6."""
    t = np.arange(0.0, 0.3, 5e-4)
    for sigma in (20.0, 85.0, 190.0):
        u = -1e-11 * (np.cosh(sigma * t) - 1) - 3e-12 * np.sinh(sigma * t)
        w = (np.abs(u) > 1e-10) & (np.abs(u) < 1e-5)
        assert fit_growth_rate(t[w], u[w]) == pytest.approx(sigma, rel=1e-6)
    with pytest.raises(InvalidParameterError, match="increasing"):
        fit_growth_rate([0.0, 1.0, 0.5, 2.0], [1.0, 2.0, 3.0, 4.0])


#: the friction-edge optima of CASES but the Fig. 4 μ = 1 one, whose soft-contact share is large enough
#: to be measured on its own (test_soft_contact_share_of_the_growth_rate_shrinks_as_the_contact_stiffens)
EDGE_ROWS = [c for c in CASES if c[4].friction_edge and c[1] is not FIG4]
#: |σ_sim/σ_th − 1| allowed with the chosen contact: measured ≤ 2.4 % on these 8 cases (the same digits
#: on mujoco 4.0.1 and 4.2.0); the share is the 2 ms soft contact's (≤ 0.84 % with a 0.4 ms one)
GROWTH_RTOL_CHOSEN = 0.03
#: the same with solref 0.4 ms, dt 0.1 ms: measured ≤ 0.84 %
GROWTH_RTOL_STIFF = 0.01
STIFF = dataclasses.replace(CHOSEN, timestep=1e-4, solref=(4e-4, 1.0))


@pytest.mark.parametrize(("name", "params", "x", "gamma", "regime"), EDGE_ROWS, ids=[c[0] for c in EDGE_ROWS])
def test_slip_grows_at_the_predicted_rate_just_outside_the_cone(name, params, x, gamma, regime) -> None:
    """At every friction-edge optimum here the theory says unstable against slip: 1e-9 outside the
    cone the foot must slip along −sign F*, growing as e^(σt), σ = √(k/m_eff) of the rigid leg."""
    for settings, rtol in ((CHOSEN, GROWTH_RTOL_CHOSEN), (STIFF, GROWTH_RTOL_STIFF)):
        g = slip_growth(params, x, gamma, duration=1.5, settings=settings)
        assert g.predicted > 0, f"{name}: the theory should call this optimum unstable"
        assert g.direction == g.predicted_direction, f"{name}: slipped along {g.direction:+d}"
        assert g.rate == pytest.approx(g.predicted, rel=rtol), (
            f"{name} ({settings.solref[0] * 1e3:g} ms contact): σ = {g.rate:.4f} vs {g.predicted:.4f} 1/s")


def test_soft_contact_share_of_the_growth_rate_shrinks_as_the_contact_stiffens() -> None:
    """Fig. 4 leg, μ = 1: the chosen 2 ms contact slows the slip by 20 %; the theory is the rigid limit,
    so the error must fall as the time constant τ does (measured 19.9, 16.8, 11.8, 8.1, 5.0 % at 2, 1,
    0.4, 0.2, 0.1 ms, dt = τ/4; ~τ^0.45) and stay of one sign; 6 % at 0.1 ms leaves 1 % for the fit."""
    errs = []
    for tc in (2e-3, 1e-3, 4e-4, 2e-4, 1e-4):
        s = dataclasses.replace(CHOSEN, timestep=tc / 4, solref=(tc, 1.0))
        errs.append(slip_growth(FIG4, 0.077, 1, duration=0.5, settings=s).rel_err)
    assert all(-0.25 < e < 0 for e in errs), errs
    assert all(b > a for a, b in zip(errs, errs[1:], strict=False)), f"not converging: {errs}"
    assert abs(errs[-1]) < 0.06, errs


def test_a_stable_optimum_sticks_again_after_a_slip() -> None:
    """A friction-edge optimum the theory calls stable (h = 0.24 m, μ = 1, l2 = 0.17 m, M2⁰ = 10 N·m,
    γ = +1, x = −0.195 m: d(F/(μN))/ds = +1.27 /m): 1e-8 outside the cone the foot slides until the
    demand falls back below μN, ~(λ − 1)/slope = 8e-9 m (twice that with the overshoot of a slide under
    kinetic friction), then holds. Measured: 3.3e-8 m, at rest for the last half second; 1e-6 m is
    thirty times that and far below the unstable cases' 1e-3 m."""
    from legval.theory.static_stability import SlipStability, slip_stability

    p = LegParams.uniform_rods(0.15, 0.17, mu=1.0, h=0.24, M1max=43.0, M2max=10.0)  # massless §4 leg
    assert slip_stability(p, -0.195, 1).verdict.item() is SlipStability.STABLE
    g = slip_growth(p, -0.195, 1, duration=1.0)
    assert g.predicted == 0.0 and g.t[-1] == pytest.approx(1.0, abs=1e-3), "ran to the end in contact"
    assert np.max(np.abs(g.slip)) < 1e-6
    half = g.t > 0.5
    assert np.ptp(g.slip[half]) < 1e-9, "at rest in the second half"
