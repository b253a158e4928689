"""A robot's own leg in Drake (legval.sim.drake.simulate_robot_leg): the file read by Drake's MJCF
parser, the hold of RobotLeg.simulate_torques rebuilt there, against MuJoCo's.

Measured with Drake 1.51.1 on legval's quadruped (foot FR, μ = 0.6), TAMSI preset (stiction
tolerance 1e-8 m/s, dt 1 ms, point contact 1e7 N/m): gravity torques equal MuJoCo's to ≤ 2e-15
relative; at λ = 0.9 … 0.9999 the foot holds with creep 6–9e-9 m/s and |F/F_rigid − 1| ≤ 1e-7; at
λ = 1.01 it slides off; the threshold at x = 0.06 m forward is λ ∈ [0.9999988, 0.9999989], so the
held optimum (λ = 1 − 1e-10 on a friction edge) slips. A run takes 0.04–0.1 s. The tests skip, with
the reason, where pydrake is not installed.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from legval import RobotLeg
from legval.models import model_path
from legval.models.robot_leg import load_model
from legval.sim import drake
from legval.sim.static import STICK_DISPLACEMENT, STICK_SPEED
from legval.theory.errors import InvalidParameterError, ModelError, UnreachableFootError
from legval.theory.robot_leg import leg_statics, sagittal_pose

ROBOTS = Path(__file__).resolve().parents[1] / "models" / "robots"


@pytest.fixture
def pydrake() -> None:
    pytest.importorskip("pydrake", reason=f"Drake is the optional extra legval[drake]: {drake.INSTALL_HINT}")


def _quadruped() -> RobotLeg:
    return RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), foot="FR")


def _forward() -> RobotLeg:
    return RobotLeg.from_mjcf(ROBOTS / "quadruped_forward.xml", foot="FL_calf",
                              pose={"FL_hip": -0.5, "FL_knee": 1.0})


@pytest.mark.parametrize(("make", "x", "s", "delta"), [
    (_quadruped, 0.06, 1, 0.0), (_quadruped, 0.0, 1, 0.2), (_quadruped, -0.06, -1, -0.3),
    (_forward, -0.06, 1, 0.1),  # capsule sole, knee bent the other way, a body welded to the thigh
], ids=["quadruped-fwd", "quadruped-delta+0.2", "quadruped-back-delta-0.3", "forward-capsule"])
def test_gravity_torques_are_mujocos(pydrake: None, make, x: float, s: int, delta: float) -> None:
    """Drake's torques holding the leg at rest against the tilted gravity at the optimum's pose equal
    MuJoCo's qfrc_bias (at rest: gravity alone) at the hip and knee of the same file at the same
    angles: the parser's masses, mass centres, joint axes and signs, and the weld of the held joints
    are MuJoCo's. 1e-12 relative: both sum the file's numbers in double precision (measured ≤ 2e-15);
    a mass centre misread by a micrometre would change them by ~1e-5."""
    leg = make()
    b = leg.binding
    opt = leg.max_friction(x, direction=s, delta=delta)
    got = np.array(drake.robot_leg_plant(leg, x, delta=delta, direction=s).gravity_torques())
    mj = load_model(b.path)
    mj.opt.gravity[:] = [-b.gravity * math.sin(delta), 0.0, -b.gravity * math.cos(delta)]
    data = mujoco.MjData(mj)
    data.qpos[:] = b.qpos_ref
    data.qpos[b.hip_qadr], data.qpos[b.knee_qadr] = float(opt.q_hip), float(opt.q_knee)
    mujoco.mj_forward(mj, data)
    expected = np.array([data.qfrc_bias[b.hip_dof], data.qfrc_bias[b.knee_dof]])
    assert np.all(np.abs(expected) > 1e-3), "the case has gravity torques to compare"
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=0)


@pytest.mark.parametrize(("x", "s", "delta"), [(0.06, 1, 0.0), (-0.06, -1, 0.0), (0.06, 1, 0.2)],
                         ids=["fwd", "back", "fwd-delta+0.2"])
def test_held_force_is_the_rigid_one_and_mujocos(pydrake: None, x: float, s: int, delta: float) -> None:
    """At λ = 0.9 on the path past the optimum the foot holds; the pre-load gives the rigid N at the
    first step (1e-12: Brent to 1e-13); at the end F and N are the rigid (1.20) of the torques at the
    pose and MuJoCo's run of the same torques within 1e-6 relative: TAMSI's regularized friction
    creeps (~1e-8 m over the run, measured 6–7e-8 relative in F), MuJoCo's chosen settings hold F to
    1e-13."""
    leg = _quadruped()
    tau = leg.torques_at(x, 0.9, delta=delta, direction=s)
    r = drake.simulate_robot_leg(leg, x, *tau, delta=delta, direction=s)
    assert abs(r.N_start / r.N_rigid - 1) < 1e-12
    assert r.sticks and r.in_contact and r.creep_m_s <= STICK_SPEED and abs(r.slip_m) <= STICK_DISPLACEMENT
    b = leg.binding
    k = leg_statics(b.leg, sagittal_pose(b.leg, x, leg.hip_height, b.gamma), delta)
    M1, M2 = b.hip_sign * tau[0], b.knee_sign * tau[1]
    F_rig, N_rig = k.f1 * M1 + k.f2 * M2 + k.f0, k.n1 * M1 + k.n2 * M2 + k.n0
    assert abs(r.F_rigid / F_rig - 1) < 1e-12 and abs(r.N_rigid / N_rig - 1) < 1e-12
    assert s * r.F > 0, "F along the direction of traction"
    mj = leg.simulate_torques(x, *tau, delta=delta, direction=s)
    for value, rigid, other in ((r.F, F_rig, mj.F), (r.N, N_rig, mj.N)):
        assert abs(value / rigid - 1) < 1e-6 and abs(value / other - 1) < 1e-6
    assert r.provenance["drake"] == drake.drake_version()
    assert any("keyframe" in w for w in r.warnings), "the parser's warnings are kept (it ignores <keyframe>)"


@pytest.mark.parametrize(("x", "s"), [(0.06, 1), (0.0, 1), (-0.06, -1)], ids=["fwd", "fwd-x0", "back"])
def test_tamsi_holds_just_inside_the_cone_and_slips_outside(pydrake: None, x: float, s: int) -> None:
    """TAMSI with the 1e-8 m/s stiction tolerance holds the built-in leg at λ = 0.99 and the foot
    slides off at λ = 1.01 (all three friction-edge cases: two on the hip edge, one on the knee's)."""
    leg = _quadruped()
    held = drake.simulate_robot_leg(leg, x, *leg.torques_at(x, 0.99, direction=s), direction=s,
                                    with_provenance=False)
    slid = drake.simulate_robot_leg(leg, x, *leg.torques_at(x, 1.01, direction=s), direction=s,
                                    with_provenance=False)
    assert held.sticks and not slid.sticks
    assert not slid.in_contact and abs(slid.slip_m) > 1e-3


def test_threshold_is_just_below_coulombs(pydrake: None) -> None:
    """A regularized friction cannot hold at exactly μN: Drake's threshold on the robot's path lies
    below λ = 1 and within 1e-4 of it (measured [0.9999988, 0.9999989]), so the held optimum
    (λ = 1 − 1e-10) slips; the largest sustained F is F* within 1e-4 (measured 5e-7 above it: the
    creep's displacement moves the foot where F/(μN) at fixed torques is larger)."""
    th = drake.robot_leg_threshold(_quadruped(), 0.06, rel_tol=1e-6, span=1e-4)
    assert 1 - 1e-4 < th.lam_stick < th.lam_slip <= 1.0
    assert th.lam_slip - th.lam_stick <= 1e-6
    assert not th.held_sticks
    assert abs(th.ratio - 1) < 1e-4


def test_site_foot_is_a_typed_error(pydrake: None) -> None:
    """Drake's MJCF parser ignores <site>: a leg whose foot is a site has nothing to touch the plane."""
    leg = RobotLeg.from_mjcf(ROBOTS / "quadruped_offset.xml", foot="LF_toe")
    with pytest.raises(drake.DrakeModelError, match="<site>"):
        drake.robot_leg_plant(leg, 0.0)


LEG_IN_FRAME = """<mujoco model="leg_in_frame">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <body name="trunk" pos="0 0 0.5">
      <freejoint/>
      <inertial pos="0 0 0" mass="5" diaginertia="0.1 0.1 0.1"/>
      <frame pos="0.05 0 0">
        <body name="thigh">
          <inertial pos="0 0 -0.1" mass="1" diaginertia="0.01 0.01 0.001"/>
          <joint name="hip" axis="0 1 0" range="-2 2" actuatorfrcrange="-20 20"/>
          <body name="calf" pos="0 0 -0.2">
            <inertial pos="0 0 -0.1" mass="0.3" diaginertia="0.001 0.001 0.0001"/>
            <joint name="knee" axis="0 1 0" range="-2.5 -0.2" actuatorfrcrange="-20 20"/>
            <geom name="foot" type="sphere" size="0.02" pos="0 0 -0.2" mass="0"/>
          </body>
        </body>
      </frame>
    </body>
  </worldbody>
  <actuator>
    <motor joint="hip" ctrlrange="-20 20"/>
    <motor joint="knee" ctrlrange="-20 20"/>
  </actuator>
  <keyframe><key qpos="0 0 0.5 1 0 0 0 0.6 -1.2"/></keyframe>
</mujoco>
"""


@pytest.mark.parametrize("motors", [True, False], ids=["with-motors", "without"])
def test_leg_inside_a_frame_is_a_typed_error(pydrake: None, tmp_path: Path, motors: bool) -> None:
    """Drake's parser ignores a <frame> element and all it holds: the leg in it is missing in Drake (here
    the parser then refuses the motors of its joints; without them the leg's bodies are missing), a
    DrakeModelError naming the ignored element (not a pydrake traceback)."""
    path = tmp_path / "leg_in_frame.xml"
    text = LEG_IN_FRAME
    if not motors:
        text = text[:text.index("  <actuator>")] + text[text.index("  <keyframe>"):]
    path.write_text(text)
    leg = RobotLeg.from_mjcf(path, foot="foot")
    with pytest.raises(drake.DrakeModelError, match="'frame'"):
        drake.robot_leg_plant(leg, 0.05)


def test_file_drake_cannot_parse_is_a_typed_error(pydrake: None, tmp_path: Path) -> None:
    """A file Drake's parser refuses (not XML) gives DrakeModelError with Drake's reason."""
    from pydrake.multibody.plant import MultibodyPlant

    path = tmp_path / "broken.xml"
    path.write_text("<mujoco><worldbody>")
    with pytest.raises(drake.DrakeModelError, match="refuses"):
        drake.parse_mjcf(MultibodyPlant(1e-3), str(path))


@pytest.mark.parametrize(("kwargs", "error", "words"), [
    ({"hip_torque": float("nan")}, InvalidParameterError, "hip_torque"),
    ({"contact": "bogus"}, InvalidParameterError, "contact must be"),
    ({"x": 0.5}, UnreachableFootError, "1.24"),
    ({"hold_time": 0.0}, InvalidParameterError, "hold_time"),
    ({"knee_torque": -200.0}, ModelError, "does not press"),
])
def test_bad_input(kwargs: dict, error: type, words: str) -> None:
    """Typed errors naming the parameter, before Drake is imported or any run (no pydrake needed)."""
    args = {"x": 0.06, "hip_torque": 23.7, "knee_torque": 26.0} | kwargs
    with pytest.raises(error, match=words):
        drake.simulate_robot_leg(_quadruped(), **args)
