"""The MuJoCo biped (models/biped.py, models/biped.xml) against BipedParams and the paper's frame (1.1)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.models import model_path
from legval.models.biped import FOOT_RADIUS, build, leg_joint_state, nominal_leg_length, qpos_index
from legval.theory.errors import InvalidParameterError, ModelError
from legval.theory.standing import BipedParams

CASES = {
    "portrait-a": BipedParams(10.0, 0.5, 2.5, 0.125, 0.75),
    "portrait-g": BipedParams(10.0, 0.5, 2.5, 0.475, 0.9, leg_mass=0.05, mu=3.0),
    "light-small": BipedParams(2.0, 0.125, 0.05, 0.03, 0.19, g=9.8, leg_mass=2e-4, mu=50.0),
}
#: the example written into biped.xml's header
XML_EXAMPLE = BipedParams(10.0, 0.4, 0.4, 0.1, 0.8, leg_mass=0.01, mu=10.0)


def _forward_at(model: mujoco.MjModel, qpos: dict[str, float]) -> mujoco.MjData:
    data = mujoco.MjData(model)
    for name, value in qpos.items():
        data.qpos[qpos_index(model, name)] = value
    mujoco.mj_forward(model, data)
    return data


@pytest.mark.parametrize("params", CASES.values(), ids=CASES.keys())
def test_compiled_model_matches_params(params: BipedParams) -> None:
    model = build(params)
    torso = model.body("torso").id
    # pure copies of the parameters: exact up to float32-free double storage -> 1e-12 relative
    assert_allclose(model.body_mass[torso], params.M, rtol=1e-12, err_msg="body mass M (kg)")
    assert_allclose(model.body_ipos[torso], [0, 0, params.rho], atol=1e-12, err_msg="CoM offset rho (m)")
    assert_allclose(model.body_inertia[torso][0], params.J_C, rtol=1e-12, err_msg="central inertia J_C")
    for k in (1, 2):
        legs = model.body_mass[model.body(f"leg{k}").id] + model.body_mass[model.body(f"shin{k}").id]
        assert_allclose(legs, params.leg_mass_kg, rtol=1e-12, err_msg=f"mass of leg {k} (kg)")
    assert_allclose(model.opt.gravity, [0, 0, -params.g], rtol=1e-12, err_msg="gravity")
    for geom in ("floor", "foot1", "foot2"):
        assert_allclose(model.geom(geom).friction[0], params.mu, rtol=1e-12, err_msg=f"mu of {geom}")
    # J about O (parallel axes from the body's own inertia and CoM offset)
    J = model.body_inertia[torso][0] + model.body_mass[torso] * model.body_ipos[torso][2] ** 2
    assert_allclose(J, params.J, rtol=1e-12, err_msg="J = J_C + M rho^2 about O (1.1)")


@pytest.mark.parametrize("params", CASES.values(), ids=CASES.keys())
def test_hip_and_support_point_at_the_paper_positions(params: BipedParams) -> None:
    model = build(params)
    theta = -2.5
    alpha, s, _, _ = leg_joint_state(theta, 0.0, np.array([0.0, params.H]),
                                     np.array([params.d, FOOT_RADIUS]), nominal_leg_length(params))
    data = _forward_at(model, {"theta": theta, "hip1": alpha, "knee1": s})
    # geometry only (sin/cos of doubles): 1e-12 m
    assert_allclose(data.site("O").xpos, [0, 0, params.H], atol=1e-12, err_msg="hip point O = (0, H)")
    lowest = data.site("foot1").xpos - [0, 0, FOOT_RADIUS]
    assert_allclose(lowest, [0, params.d, 0], atol=1e-12,
                    err_msg="support point S = lowest point of the foot sphere = (d, 0)")
    assert_allclose(s, 0.0, atol=1e-12, err_msg="L0 is the nominal leg length |O - (d, r)|")


@pytest.mark.parametrize("theta", [0.0, -0.7, -math.pi / 2, -2.9, -5.5])
def test_theta_is_the_papers_angle(theta: float) -> None:
    params = CASES["portrait-a"]
    data = _forward_at(build(params), {"theta": theta})
    expected = np.array([0.0, params.H]) + params.rho * np.array([-math.sin(theta), math.cos(theta)])
    # C = O + rho(-sin theta, cos theta) of the paper; geometry only: 1e-12 m
    assert_allclose(data.site("C").xpos[1:], expected, atol=1e-12, err_msg="centre of mass C (Y, Z)")
    assert_allclose(data.site("C").xpos[0], 0.0, atol=1e-15, err_msg="C stays in the sagittal plane")


def test_canonical_xml_is_the_documented_example() -> None:
    """biped.xml opens as is and equals build() of the example its header states."""
    raw = mujoco.MjModel.from_xml_path(model_path("biped.xml"))
    built = build(XML_EXAMPLE)
    # the XML carries 6-7 significant digits (L0 = 0.796304 m): 1e-6 relative
    assert_allclose(raw.body_mass, built.body_mass, rtol=1e-6, err_msg="body masses")
    assert_allclose(raw.body_ipos, built.body_ipos, atol=1e-6, err_msg="body CoM positions")
    assert_allclose(raw.geom_pos, built.geom_pos, atol=1e-6, err_msg="geom positions")
    assert_allclose(raw.key_qpos, built.key_qpos, atol=1e-6, err_msg="keyframe 'stand'")
    assert raw.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_AUTORESET, "NaN must not auto-reset"


def test_massless_legs_and_point_mass_body_are_refused() -> None:
    base = CASES["portrait-a"]
    with pytest.raises(InvalidParameterError, match="leg_mass"):
        build(base.replace(leg_mass=0.0))
    with pytest.raises(ModelError, match="J_C"):
        build(base.replace(J_C=0.0))
    with pytest.raises(ModelError, match="H="):
        build(base.replace(H=1.5 * FOOT_RADIUS))


@pytest.mark.parametrize("params", CASES.values(), ids=CASES.keys())
def test_body_shape_is_visual_and_scaled_with_rho(params: BipedParams) -> None:
    """The see-through ellipsoid keeps the MJCF's proportions per unit ρ, sits at C, and neither
    collides nor adds mass (the body's inertia is the inertial element's, checked above)."""
    from legval.models.biped import TORSO_SHAPE_PER_RHO

    model = build(params)
    shape = model.geom("torso_shape")
    assert_allclose(shape.size, np.multiply(TORSO_SHAPE_PER_RHO, params.rho), rtol=1e-12,
                    err_msg="semi-axes (m)")
    assert_allclose(shape.pos, [0.0, 0.0, params.rho], atol=1e-12, err_msg="ellipsoid centre = C (m)")
    assert shape.contype[0] == 0 and shape.conaffinity[0] == 0, "visual only"
    assert_allclose(np.multiply(TORSO_SHAPE_PER_RHO, XML_EXAMPLE.rho), [0.1, 0.15, 0.25], rtol=1e-12,
                    err_msg="the MJCF's own ellipsoid at its rho = 0.4 m")
