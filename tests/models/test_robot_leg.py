"""The robot-leg binding (models/robot_leg.py): how the leg is found, and each bad input refused with a
typed error before any simulation. Bad models are the shipped quadruped edited with MjSpec."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np
import pytest

from legval import RobotLeg
from legval.models import model_path
from legval.models.robot_leg import bind_leg
from legval.theory.errors import InvalidParameterError, ModelError, UnreachableFootError
from legval.theory.robot_leg import TractionRegime

QUAD = model_path("quadruped_leg.xml")
ROBOTS = Path(__file__).resolve().parent / "robots"


def edited(tmp_path: Path, edit: Callable[[mujoco.MjSpec], None]) -> Path:
    """The shipped quadruped with ``edit`` applied, written to a file."""
    spec = mujoco.MjSpec.from_file(QUAD)
    edit(spec)
    spec.compile()
    out = tmp_path / "edited.xml"
    out.write_text(spec.to_xml())
    return out


def test_foot_by_geom_body_or_site_gives_the_same_leg(tmp_path: Path) -> None:
    """The foot named by its geom or by its body (then the sphere farthest from the knee axis) binds
    the same leg; a site at the sphere's centre gives the same l2 with r = 0 (its contact point is
    the centre, so its hip height is r less)."""
    by_geom = RobotLeg.from_mjcf(QUAD, foot="FR")
    by_body = RobotLeg.from_mjcf(QUAD, foot="FR_calf")
    assert by_body.binding.foot_geom == by_geom.binding.foot_geom
    assert (by_body.l2, by_body.foot_radius) == (by_geom.l2, by_geom.foot_radius)

    def add_site(spec: mujoco.MjSpec) -> None:
        spec.body("FR_calf").add_site(name="FR_tip", pos=[0, 0, -0.213])

    site = RobotLeg.from_mjcf(edited(tmp_path, add_site), foot="FR_tip")
    assert site.foot_radius == 0.0 and abs(site.l2 - by_geom.l2) <= 1e-12
    assert abs(site.hip_height - (by_geom.hip_height - 0.023)) <= 1e-12


def test_trunk_is_taken_level() -> None:
    """The offset model's keyframe pitches the trunk by 10 deg; the binding levels it (identity
    quaternion), so l1 is the thigh's true length in the trunk's sagittal plane: the knee 0.03 m
    forward and 0.22 m down of the hip axis."""
    leg = RobotLeg.from_mjcf(ROBOTS / "quadruped_offset.xml", foot="LF_toe")
    b = leg.binding
    assert list(b.qpos_ref[b.trunk_qadr + 3:b.trunk_qadr + 7]) == [1.0, 0.0, 0.0, 0.0]
    assert abs(leg.l1 - math.hypot(0.03, 0.22)) <= 1e-12


def test_overrides_pick_the_named_joints() -> None:
    leg = RobotLeg.from_mjcf(QUAD, foot="FR", hip="FR_thigh_joint", knee="FR_calf_joint")
    assert (leg.hip_joint, leg.knee_joint) == ("FR_thigh_joint", "FR_calf_joint")
    with pytest.raises(ModelError, match=r"FR_hip_joint.*FR_calf_joint.*90 deg"):
        RobotLeg.from_mjcf(QUAD, foot="FR", hip="FR_hip_joint")
    with pytest.raises(ModelError, match="not above"):
        RobotLeg.from_mjcf(QUAD, foot="FR", hip="FL_thigh_joint")
    with pytest.raises(InvalidParameterError, match="not a joint"):
        RobotLeg.from_mjcf(QUAD, foot="FR", knee="FR_nothing")


def test_no_such_foot_or_file() -> None:
    with pytest.raises(InvalidParameterError, match=r"foot 'XX' is no geom, site or body.*'FR'"):
        RobotLeg.from_mjcf(QUAD, foot="XX")
    with pytest.raises(InvalidParameterError, match="existing file"):
        RobotLeg.from_mjcf("/nonexistent/robot.xml", foot="FR")


def _tilt_knee(spec: mujoco.MjSpec) -> None:
    spec.joint("FR_calf_joint").axis = [0.0, 1.0, 0.2]


def _slide_knee(spec: mujoco.MjSpec) -> None:
    spec.joint("FR_calf_joint").type = mujoco.mjtJoint.mjJNT_SLIDE


def _no_trunk(spec: mujoco.MjSpec) -> None:
    spec.delete(spec.joint("root"))
    spec.key("home").qpos = list(spec.key("home").qpos)[7:]


def _no_limit(spec: mujoco.MjSpec) -> None:
    spec.actuator("FR_thigh").forcelimited = mujoco.mjtLimited.mjLIMITED_FALSE


def _straight_knee(spec: mujoco.MjSpec) -> None:
    spec.joint("FR_calf_joint").range = [-2.7, 0.5]
    q = np.array(spec.key("home").qpos)
    q[7 + 1:7 + 3] = 0.0  # FR thigh and calf
    spec.key("home").qpos = q


@pytest.mark.parametrize(("edit", "error", "match"), [
    (_tilt_knee, ModelError, r"'FR_thigh_joint', is at 11.3099 deg to it"),  # atan(0.2)
    (_slide_knee, ModelError, r"'FR_calf_joint', is a slide joint"),
    (_no_trunk, ModelError, "no trunk"),
    (_straight_knee, ModelError, "straight"),
], ids=["axes not parallel", "slide knee", "no trunk", "straight knee"])
def test_bad_models(tmp_path: Path, edit: Callable, error: type, match: str) -> None:
    path = edited(tmp_path, edit)
    with pytest.raises(error, match=match):
        bind_leg(path, "FR")


def test_joint_without_torque_limit(tmp_path: Path) -> None:
    """A hip actuator without forcerange leaves the hip torque unbounded: binding works (the limits
    are reported as ±inf), the traction limit is refused by name."""
    leg = RobotLeg.from_mjcf(edited(tmp_path, _no_limit), foot="FR")
    assert leg.hip_torque == (-math.inf, math.inf)
    with pytest.raises(ModelError, match="'FR_thigh_joint' has no torque limit"):
        leg.max_friction(0.0)


@pytest.mark.parametrize(("pose", "match"), [
    ({"FR_calf_joint": 0.0}, r"pose\['FR_calf_joint'\] = 0.0 is outside the joint's range \[-2.7, -0.85\]"),
    ("crouch", "not a keyframe"),
    ({"FR_ankle": 0.1}, "does not have"),
    ({"root": 0.1}, "free joint"),
    ({"FR_calf_joint": math.nan}, "finite"),
    (3, "pose must be"),
])
def test_bad_poses(pose: object, match: str) -> None:
    with pytest.raises(InvalidParameterError, match=match):
        RobotLeg.from_mjcf(QUAD, foot="FR", pose=pose)


def test_hip_axis_tilted_by_the_pose() -> None:
    """A hip abduction of 0.3 rad tilts the pitch axis out of the trunk's y: the sagittal plane would
    not hold the trunk's x and z."""
    with pytest.raises(ModelError, match=r"17.188\d* deg to the trunk's y"):
        RobotLeg.from_mjcf(QUAD, foot="FR", pose={"FR_hip_joint": 0.3})


def test_unreachable_and_out_of_range_per_element() -> None:
    """errors="report": an x beyond the reach (and a NaN) flagged UNREACHABLE, NaN numbers; x = ±0.3 m
    reachable but the knee leaves its range (q_knee > −0.85): solved, not feasible. errors="raise":
    the unreachable x raises (1.24)."""
    leg = RobotLeg.from_mjcf(QUAD, foot="FR")
    x = np.array([0.0, 0.3, -0.3, 0.6, np.nan])
    opt = leg.max_friction(x, errors="report")
    assert [r is TractionRegime.UNREACHABLE for r in opt.regime] == [False, False, False, True, True]
    assert list(opt.in_range) == [True, False, False, False, False]
    assert list(opt.feasible) == [True, False, False, False, False]
    assert np.all(opt.q_knee[1:3] > leg.knee_range[1]) and np.all(np.isnan(opt.F[3:]))
    with pytest.raises(UnreachableFootError, match="1.24"):
        leg.max_friction(x[:4])


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(mu=0.0), "mu"), (dict(delta=2.0), "delta"), (dict(h=0.01), "h"), (dict(direction=2), "direction"),
    (dict(n_max=-1.0), "n_max"), (dict(errors="ignore"), "errors"), (dict(x="a"), "foot position")])
def test_bad_arguments(kwargs: dict, match: str) -> None:
    leg = RobotLeg.from_mjcf(QUAD, foot="FR")
    args = dict(x=0.0)
    args.update(kwargs)
    with pytest.raises(InvalidParameterError, match=match):
        leg.max_friction(**args)
