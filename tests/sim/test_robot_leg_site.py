"""A site foot in MuJoCo: the point is simulated as a small massless sphere centred at the site, and
the run is judged against that round foot's own optimum (:meth:`RobotLeg.sphere_foot`).

The test quadruped tests/models/robots/quadruped_offset.xml has sites as feet (LF_toe). The
tolerances are those of tests/sim/test_robot_leg_hold.py, for the same reasons: F, N against the
rigid statics of the applied torques 1e-9 (measured ≤ 2e-15 here, as there), F against F* 1e-4 (the
project's target; on a friction edge the held torques are λ = 1 − EDGE_MARGIN, 2e-11 here), slip
≤ 1e-9 m (measured 0.0 m).
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from legval import RobotLeg
from legval.models.leg import CHOSEN
from legval.models.robot_leg import SITE_SPHERE, build_hold
from legval.sim.robot_leg import SITE_RADIUS, SITE_RADIUS_MAX
from legval.sim.static import STICK_SPEED
from legval.theory.errors import InvalidParameterError, ModelError
from legval.theory.robot_leg import TractionRegime

ROBOTS = Path(__file__).resolve().parents[1] / "models" / "robots"
E1, E2, V = TractionRegime.FRICTION_EDGE_M1, TractionRegime.FRICTION_EDGE_M2, TractionRegime.BOX_VERTEX


def _site_leg() -> RobotLeg:
    return RobotLeg.from_mjcf(ROBOTS / "quadruped_offset.xml", foot="LF_toe")


#: (x (m), direction, regime of the sphere foot's optimum): both friction edges and the box vertex
CASES = [(-0.1, 1, E2), (0.06, 1, E1), (-0.06, -1, E1), (0.06, -1, V), (-0.03, 1, V)]


@pytest.mark.parametrize(("x", "s", "regime"), CASES, ids=[f"x{x:+g}-s{s:+d}-{r.name}" for x, s, r in CASES])
def test_site_foot_holds_the_sphere_foot_optimum(x: float, s: int, regime: TractionRegime) -> None:
    leg = _site_leg()
    assert leg.foot_radius == 0.0
    sphere = leg.sphere_foot(SITE_RADIUS)
    opt = sphere.max_friction(x, direction=s)
    assert opt.regime[()] is regime, "the case covers the regime it is named after"
    run = leg.simulate(x, direction=s)
    assert run.foot_radius == SITE_RADIUS and run.optimum.F == opt.F, "the run says its foot and optimum"
    assert (run.hip_torque, run.knee_torque) == sphere.held_torques(x, direction=s)
    assert abs(run.F / run.F_rigid - 1) <= 1e-9, (run.F, run.F_rigid)
    assert abs(run.N / run.N_rigid - 1) <= 1e-9, (run.N, run.N_rigid)
    assert abs(run.F / float(opt.F) - 1) <= 1e-4
    assert run.sticks and run.slip_speed <= STICK_SPEED and abs(run.slip_m) <= 1e-9, run.slip_m
    # the comparison is with the round foot's optimum, not the point's: they differ by ~ r/h (0.3 %
    # here), thirty times the 1e-4 the run is judged to
    point = float(leg.max_friction(x, direction=s).F)
    assert abs(point / float(opt.F) - 1) > 3e-4, (point, float(opt.F))


def test_site_foot_holds_at_99_slips_at_101_percent_and_its_threshold_is_one() -> None:
    """On the sphere foot's threshold path (the reasons of tests/sim/test_robot_leg_hold.py)."""
    leg = _site_leg()
    sphere = leg.sphere_foot()
    below = leg.simulate_torques(0.06, *sphere.torques_at(0.06, 0.99))
    above = leg.simulate_torques(0.06, *sphere.torques_at(0.06, 1.01))
    assert abs(below.lam - 0.99) <= 1e-12 and abs(above.lam - 1.01) <= 1e-12
    assert below.sticks and not above.sticks
    assert abs(above.slip_m) > 1e-3 or above.slip_speed > 1e3 * STICK_SPEED
    th = leg.threshold(0.06, rel_tol=1e-4)
    assert th.foot_radius == SITE_RADIUS and th.held_sticks and th.regime is E1
    assert th.lam_stick <= 1.0 + 1e-12 <= th.lam_slip + 2e-12 and th.lam_slip - th.lam_stick <= 1e-4


@pytest.mark.parametrize("settings", [None, CHOSEN], ids=["shipped", "legval"])
def test_the_simulated_sphere_is_massless_and_centred_at_the_site(settings) -> None:
    """The sphere adds no mass (the binding's links are the simulated ones) and its centre is the
    site (kinematics of one model: round-off, 1e-12 m)."""
    leg = _site_leg().sphere_foot(2e-3)
    b = leg.binding
    opt = leg.max_friction(0.0)
    model, hold = build_hold(b, float(opt.q_hip), float(opt.q_knee), opt.h, opt.delta, opt.mu, settings)
    src = mujoco.MjModel.from_xml_path(b.path)
    assert model.geom_size[hold.foot_geom, 0] == 2e-3
    assert model.geom_type[hold.foot_geom] == mujoco.mjtGeom.mjGEOM_SPHERE
    name = src.body(b.foot_body).name
    assert model.body(name).mass[0] == src.body_mass[b.foot_body]
    assert model.body(name).subtreemass[0] == src.body_subtreemass[b.foot_body] + (
        0.0 if settings is None else float(model.body("legval_foot").mass[0]))  # the lateral slide's body
    data = mujoco.MjData(model)
    data.qpos[:] = hold.qpos
    mujoco.mj_kinematics(model, data)
    site = data.site_xpos[model.site(b.foot).id]
    assert np.max(np.abs(data.geom_xpos[hold.foot_geom] - site)) <= 1e-12
    # with legval's settings the contact geom is the lateral slide's copy; the added one is out of contact
    assert model.geom(SITE_SPHERE).contype == (1 if settings is None else 0)


def test_sphere_foot_optimum_converges_to_the_point_foot_at_first_order() -> None:
    """F*(r) − F*(0) = c r + O(r²): the order read from r = 1e-4 and 1e-5 m is 1 (to 0.01: the
    second-order term shifts the slope by ~3e-4 relative between these radii, measured), at the
    default h (the same joint pose) and at a fixed h; both directions, over ±0.1 m."""
    leg = _site_leg()
    xs = np.linspace(-0.1, 0.1, 9)
    for s in (1, -1):
        for h in (None, leg.hip_height):
            point = leg.max_friction(xs, direction=s, h=h).F
            dF = {r: np.abs(leg.sphere_foot(r).max_friction(xs, direction=s, h=h).F - point)
                  for r in (1e-4, 1e-5)}
            assert np.all(dF[1e-5] > 0), "the sphere moves F* at all (the check is not vacuous)"
            order = np.log10(dF[1e-4] / dF[1e-5])
            assert np.max(np.abs(order - 1)) <= 0.01, (s, h, order)
            assert np.max(dF[1e-5] / np.abs(point)) <= 1e-4, "10 µm moves F* by less than the sim target"


def test_sphere_foot_geometry() -> None:
    """l2, masses stay the site's; the hip height grows by r (the plane tangent to the sphere)."""
    leg = _site_leg()
    sphere = leg.sphere_foot(3e-3)
    assert sphere.foot_radius == 3e-3 and sphere.l2 == leg.l2 and sphere.m2 == leg.m2
    assert sphere.hip_height == leg.hip_height + 3e-3
    assert sphere.sphere_foot(1e-3).hip_height == pytest.approx(leg.hip_height + 1e-3, abs=1e-15)
    assert leg.as_simulated().foot_radius == SITE_RADIUS and leg.as_simulated(2e-3).foot_radius == 2e-3
    # at the default h the sphere's centre is where the point was: the same joint angles (the inverse
    # kinematics of one point, round-off 1e-12 rad)
    xs = np.linspace(-0.1, 0.1, 5)
    p, q = leg.max_friction(xs), sphere.max_friction(xs)
    assert np.max(np.abs(q.q_hip - p.q_hip)) <= 1e-12 and np.max(np.abs(q.q_knee - p.q_knee)) <= 1e-12


@pytest.mark.parametrize("r", [0.0, -1e-3, math.nan, math.inf, "1e-3", True, 0.5],
                         ids=["zero", "negative", "nan", "inf", "text", "bool", "half-l2"])
def test_bad_site_radius_is_refused(r) -> None:
    leg = _site_leg()
    with pytest.raises(InvalidParameterError, match="site_radius"):
        leg.simulate(0.06, site_radius=r)


def test_site_radius_is_checked_by_every_simulation_and_bounded_by_l2() -> None:
    leg = _site_leg()
    big = SITE_RADIUS_MAX * leg.l2 * (1 + 1e-9)
    tau = leg.sphere_foot().held_torques(0.06)
    for call in (lambda: leg.simulate_torques(0.06, *tau, site_radius=big),
                 lambda: leg.start_hold(0.06, *tau, site_radius=big),
                 lambda: leg.threshold(0.06, site_radius=big)):
        with pytest.raises(InvalidParameterError, match=r"site_radius.*at most 0.1 l2.*must be <="):
            call()
    leg.sphere_foot(SITE_RADIUS_MAX * leg.l2)  # the bound itself is allowed


def test_site_radius_for_a_round_foot_and_a_bare_point_are_refused() -> None:
    from legval.models import model_path

    round_leg = RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), foot="FR")
    with pytest.raises(InvalidParameterError, match="site_radius applies to a site foot"):
        round_leg.simulate(0.0, site_radius=1e-3)
    with pytest.raises(InvalidParameterError, match="site_radius applies to a site foot"):
        round_leg.sphere_foot(1e-3)
    point = _site_leg()
    opt = point.max_friction(0.0)
    with pytest.raises(ModelError, match="a point cannot touch a plane"):
        build_hold(point.binding, float(opt.q_hip), float(opt.q_knee), opt.h, opt.delta, opt.mu, None)
