"""RobotLeg.simulate on the robot's own MJCF: the traction limit held in MuJoCo.

The rules are those of :mod:`legval.sim.static` for legval's own leg: the optimum as simulated is
:meth:`RobotLeg.held_torques` (a box vertex's own torques; on a friction edge the bound torque kept
and the free one moved along the box edge to λ = 1 − EDGE_MARGIN, as an optimum exactly on the cone
is a limiting equilibrium); the foot must hold there and at λ = 0.99 on the path past the optimum,
and slip at λ = 1.01. Measured with legval's contact settings on MuJoCo 4.0.1 and 4.2.0: under the
held torques |F/F_rigid − 1|, |N/N_rigid − 1| ≤ 1e-15 and the foot did not move (0.0 m) on every
case below; the bisected threshold at x = 0.06 m forward was [1, 1 + 8e-5] on both.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from legval import RobotLeg
from legval.models import model_path
from legval.models.leg import CHOSEN
from legval.models.robot_leg import build_hold
from legval.sim.static import EDGE_MARGIN, STICK_SPEED
from legval.theory.errors import InvalidParameterError, ModelError
from legval.theory.robot_leg import TractionRegime

ROBOTS = Path(__file__).resolve().parents[1] / "models" / "robots"
E1, E2, V = TractionRegime.FRICTION_EDGE_M1, TractionRegime.FRICTION_EDGE_M2, TractionRegime.BOX_VERTEX


def _quadruped() -> RobotLeg:
    return RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), foot="FR")


def _forward() -> RobotLeg:
    return RobotLeg.from_mjcf(ROBOTS / "quadruped_forward.xml", foot="FL_calf",
                              pose={"FL_hip": -0.5, "FL_knee": 1.0})


#: (id, leg, x (m), direction, regime): the shipped quadruped (sphere foot) and a knee bent forward
#: with a capsule sole; both friction edges and the box vertex, both directions
CASES = [
    ("quadruped-x0-fwd-edgeM2", _quadruped, 0.0, 1, E2),
    ("quadruped-x+0.06-fwd-edgeM1", _quadruped, 0.06, 1, E1),
    ("quadruped-x-0.06-back-edgeM1", _quadruped, -0.06, -1, E1),
    ("quadruped-x+0.06-back-vertex", _quadruped, 0.06, -1, V),
    ("forward-x-0.06-fwd-vertex", _forward, -0.06, 1, V),
    ("forward-x+0.06-fwd-edgeM1", _forward, 0.06, 1, E1),
]
IDS = [c[0] for c in CASES]


@pytest.mark.parametrize(("name", "make", "x", "s", "regime"), CASES, ids=IDS)
def test_held_optimum_holds_with_the_rigid_force(name, make, x, s, regime) -> None:
    leg = make()
    opt = leg.max_friction(x, direction=s)
    assert opt.regime[()] is regime, "the case covers the regime it is named after"
    run = leg.simulate(x, direction=s)
    if regime is V:  # inside the cone already: the optimum itself is run
        assert (run.hip_torque, run.knee_torque) == (float(opt.hip_torque), float(opt.knee_torque))
        assert run.lam < 1 - 1e-3
    else:  # the free torque moved to λ = 1 − EDGE_MARGIN (linear algebra on O(100 N) forces: 1e-12)
        assert abs(run.lam - (1 - EDGE_MARGIN)) <= 1e-12, run.lam
        if regime is E1:
            assert run.hip_torque == float(opt.hip_torque), "the torque at its bound stays there"
        else:
            assert run.knee_torque == float(opt.knee_torque), "the torque at its bound stays there"
    # measured ≤ 1e-15; 1e-9 allows the solvers' tolerances, five decades below the 1e-4 target
    assert abs(run.F / run.F_rigid - 1) <= 1e-9, (name, run.F, run.F_rigid)
    assert abs(run.N / run.N_rigid - 1) <= 1e-9, (name, run.N, run.N_rigid)
    assert abs(run.F / float(opt.F) - 1) <= 1e-4, f"{name}: simulated F vs F* (the target)"
    assert run.sticks and run.slip_speed <= STICK_SPEED
    # measured 0.0 m: noslip holds the tangential velocity at zero to its tolerance
    assert abs(run.slip_m) <= 1e-9, (name, run.slip_m)


@pytest.mark.parametrize(("name", "make", "x", "s", "regime"), CASES, ids=IDS)
def test_holds_at_99_and_slips_at_101_percent(name, make, x, s, regime) -> None:
    leg = make()
    below = leg.simulate_torques(x, *leg.torques_at(x, 0.99, direction=s), direction=s)
    above = leg.simulate_torques(x, *leg.torques_at(x, 1.01, direction=s), direction=s)
    assert abs(below.lam - 0.99) <= 1e-12 and abs(above.lam - 1.01) <= 1e-12
    assert below.sticks, f"{name}: slipped at 99 % ({below.slip_speed} m/s)"
    assert not above.sticks, f"{name}: held at 101 % ({above.slip_speed} m/s)"
    # a slipping foot moves by far more than the stick limits: measured ≥ 3 mm over the run
    assert abs(above.slip_m) > 1e-3 or above.slip_speed > 1e3 * STICK_SPEED, (above.slip_m, above.slip_speed)


def test_threshold_is_coulombs_with_legval_contact() -> None:
    """The bisected threshold brackets the rigid λ = 1 within the bisection's resolution (1e-4)."""
    leg = _quadruped()
    th = leg.threshold(0.06, rel_tol=1e-4)
    assert th.held_sticks and th.regime is E1
    assert th.lam_slip - th.lam_stick <= 1e-4
    assert th.lam_stick <= 1.0 + 1e-12 and th.lam_slip >= 1.0 - 1e-12, (th.lam_stick, th.lam_slip)
    assert th.lam_slip <= 1 + 2e-4


def test_slope_moves_the_held_force_with_the_theory() -> None:
    """On a slope δ = 0.2 the legs' own weight shifts F*; the simulation follows the rigid number."""
    leg = _quadruped()
    flat, up = leg.max_friction(0.03), leg.max_friction(0.03, delta=0.2)
    assert float(up.F) != float(flat.F)
    run = leg.simulate(0.03, delta=0.2)
    assert run.sticks and abs(run.F / float(up.F) - 1) <= 1e-4


def test_shipped_keeps_the_files_contact_and_joints() -> None:
    """contact="shipped": the file's option (elliptic cone, impratio 100, no noslip), the foot's
    solref and the joints' friction loss (0.2 N·m) and damping (2) are what MuJoCo runs."""
    leg = _quadruped()
    b = leg.binding
    opt = leg.max_friction(0.0)
    model, hold = build_hold(b, float(opt.q_hip), float(opt.q_knee), opt.h, opt.delta, opt.mu, None)
    src = mujoco.MjModel.from_xml_path(b.path)
    assert model.opt.cone == src.opt.cone and model.opt.impratio == src.opt.impratio
    assert model.opt.noslip_iterations == src.opt.noslip_iterations
    assert np.array_equal(model.geom_solref[hold.foot_geom], src.geom_solref[b.foot_geom])
    for name in (b.hip_joint, b.knee_joint):
        d_new, d_src = model.jnt_dofadr[model.joint(name).id], src.jnt_dofadr[src.joint(name).id]
        assert model.dof_frictionloss[d_new] == src.dof_frictionloss[d_src] > 0
        assert model.dof_damping[d_new] == src.dof_damping[d_src] > 0
    # the held joints are rigid: only the hip pitch and knee move
    assert model.nv == 2 and model.neq == 0


def test_legval_contact_leaves_only_the_leg_and_its_lateral_slide() -> None:
    leg = _quadruped()
    b = leg.binding
    opt = leg.max_friction(0.0)
    model, _ = build_hold(b, float(opt.q_hip), float(opt.q_knee), opt.h, opt.delta, opt.mu, CHOSEN)
    assert model.nv == 3 and model.neq == 0
    assert np.all(model.dof_frictionloss == 0) and np.all(model.dof_damping == 0)
    assert model.opt.noslip_iterations == CHOSEN.noslip_iterations > 0


@pytest.mark.parametrize(("kwargs", "error", "words"), [
    ({"contact": "soft"}, InvalidParameterError, "contact"),
    ({"scale": math.nan}, InvalidParameterError, "scale"),
    ({"margin": 1.0}, InvalidParameterError, "margin"),
    ({"mu": -0.1}, InvalidParameterError, "mu"),
    ({"direction": 0}, InvalidParameterError, "direction"),
    ({"hold_time": 0.0}, InvalidParameterError, "hold_time"),
    ({"scale": -1.0}, ModelError, "N > 0"),  # torques that lift the foot off
], ids=["contact", "scale-nan", "margin", "mu", "direction", "hold-time", "lifts-off"])
def test_bad_simulate_inputs(kwargs, error, words) -> None:
    with pytest.raises(error, match=words):
        _quadruped().simulate(0.0, **kwargs)


def test_pose_out_of_range_refused() -> None:
    """(A site foot is simulated as a small sphere: tests/sim/test_robot_leg_site.py.)"""
    leg = _quadruped()
    opt = leg.max_friction(np.linspace(-0.4, 0.4, 81), errors="report")
    solved = np.vectorize(lambda r: r.solved, otypes=[bool])(opt.regime)
    outside = np.flatnonzero(solved & ~opt.in_range)
    assert outside.size, "some reachable x leave the joint ranges: the check is not vacuous"
    with pytest.raises(InvalidParameterError, match="outside the joint ranges"):
        leg.simulate(float(opt.x[outside[0]]))
