"""models.biped_3d: the spatial biped matches its parameters; frames and leg kinematics."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from legval.models.biped_3d import (
    POINT_INERTIA,
    build,
    foot_direction,
    leg_joints,
    leg_length_limits,
    nominal_leg_length,
    qpos_index,
)
from legval.theory.errors import InvalidParameterError
from legval.theory.standing import BipedParams

P = BipedParams(10.0, 0.4, 0.0, 0.2, 0.4, mu=2.5)


def test_model_matches_its_parameters() -> None:
    m = build(P)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("stand").id)
    mujoco.mj_forward(m, d)
    torso = m.body("torso").id
    # read back by name; exact (MjSpec stores the floats)
    assert m.body_mass[torso] == P.M
    assert m.body_ipos[torso][2] == P.rho
    assert m.body_inertia[torso][0] == pytest.approx(POINT_INERTIA * P.M * P.rho**2, rel=1e-12)
    assert m.body_pos[torso][2] == P.H
    for k in (1, 2):
        mass = m.body_mass[m.body(f"leg{k}").id] + m.body_mass[m.body(f"shin{k}").id]
        assert mass == pytest.approx(P.leg_mass_kg, rel=1e-12)
        assert m.geom_friction[m.geom(f"foot{k}").id][0] == P.mu
        lo, hi = leg_length_limits(P)
        L0 = nominal_leg_length(P)
        np.testing.assert_allclose(m.jnt_range[m.joint(f"knee{k}").id], (lo - L0, hi - L0), rtol=1e-12)
    assert m.geom_friction[m.geom("floor").id][0] == P.mu
    # C = O + ρ z at the keyframe; the support foot's lowest point at S = (0, d, 0) (1e-12 m: rounding)
    np.testing.assert_allclose(d.site_xpos[m.site("C").id], (0, 0, P.H + P.rho), atol=1e-12)
    foot = d.site_xpos[m.site("foot1").id] - (0, 0, m.geom("foot1").size[0])
    np.testing.assert_allclose(foot, (0, P.d, 0), atol=1e-12)


def test_body_is_free_in_space() -> None:
    m = build(P)
    root = m.joint("root")
    assert root.type == mujoco.mjtJoint.mjJNT_FREE
    assert m.body_parentid[m.body("torso").id] == 0       # child of the world, no other joint
    assert m.nu == 6 and m.nv == 12


def test_leg_joints_invert_the_kinematics() -> None:
    m = build(P)
    d = mujoco.MjData(m)
    d.qpos[0:7] = (0, 0, P.H, 1, 0, 0, 0)
    L0 = nominal_leg_length(P)
    for rel in ([0.1, 0.2, -0.35], [-0.15, -0.2, -0.3]):
        a, b, s = leg_joints(np.array(rel), L0)
        for n, v in (("hip1_x", a), ("hip1_y", b), ("knee1", s)):
            d.qpos[qpos_index(m, n)] = v
        mujoco.mj_kinematics(m, d)
        # 1e-12 m: a closed-form inverse, rounding only
        np.testing.assert_allclose(d.site_xpos[m.site("foot1").id] - (0, 0, P.H), rel, atol=1e-12)
        np.testing.assert_allclose(foot_direction(a, b) * (L0 + s), rel, atol=1e-12)


def test_build_refuses_nonphysical_parameters() -> None:
    with pytest.raises(InvalidParameterError, match="d > 0"):
        build(P.replace(d=0.0))
    with pytest.raises(InvalidParameterError, match="orientation_inertia"):
        build(P, orientation_inertia=-1.0)
    assert math.isfinite(build(P, orientation_inertia=1.0).body_inertia[1][1])
