"""The MuJoCo two-link leg (models/leg.py, models/two_link_leg.xml) against LegParams and the paper's §1."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.models import model_path
from legval.models.leg import (
    CHOSEN,
    DEFAULT,
    DYNAMIC_MASS,
    build,
    resolve_settings,
    set_penetration,
    static_pose,
)
from legval.theory.errors import (
    InvalidParameterError,
    LegvalError,
    ModelError,
    SingularConfigurationError,
    UnreachableFootError,
)
from legval.theory.static_force import LegParams, inverse_kinematics

HEAVY = LegParams(l1=0.15, l2=0.19, a1=0.06, b1=0.01, a2=0.11, b2=-0.02, m1=2.0, m2=1.5, delta=0.3,
                  mu=0.5, h=0.24, M1max=43.0, M2max=10.0)
MASSLESS = LegParams.uniform_rods(0.15, 0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
ONE_MASSLESS = LegParams.uniform_rods(0.15, 0.17, 0.0, 1.5, mu=0.5, h=0.24, M1max=43.0, M2max=10.0,
                                      delta=-0.2)


def _plane_frame(model: mujoco.MjModel, data: mujoco.MjData, point: np.ndarray) -> np.ndarray:
    """A world point in the paper's O1xy (x = plane_frame y, y = plane_frame z), m."""
    b = model.body("plane_frame").id
    local = data.xmat[b].reshape(3, 3).T @ (point - data.xpos[b])
    return local[1:]


def _at(model: mujoco.MjModel, q1: float, q2: float) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("static_start").id)
    data.qpos[:2] = q1, q2
    mujoco.mj_forward(model, data)
    return data


@pytest.mark.parametrize("params", [HEAVY, MASSLESS, ONE_MASSLESS], ids=["heavy", "massless", "one-massless"])
def test_compiled_model_matches_params(params: LegParams) -> None:
    model = build(params, 0.05, 1)
    l1_body, l2_body = model.body("link1").id, model.body("link2").id
    # geometry is copied, not computed: round-off only (1e-15 m)
    assert_allclose(model.body_pos[l2_body], [0, 0, -params.l1], atol=1e-15, err_msg="knee O2 at l1")
    assert_allclose(model.site_pos[model.site("P").id], [0, 0, -params.l2], atol=1e-15,
                    err_msg="foot P at l2")
    plane_z = model.geom_pos[model.geom("plane").id][2]
    assert_allclose(plane_z, -params.h, atol=1e-15, err_msg="plane at y = -h (no pre-load yet)")
    for body, m, length, a, b in ((l1_body, params.m1, params.l1, params.a1, params.b1),
                                  (l2_body, params.m2, params.l2, params.a2, params.b2)):
        expect_m = m if m > 0 else DYNAMIC_MASS
        assert_allclose(model.body_mass[body], expect_m, rtol=1e-15, err_msg="link mass")
        assert_allclose(model.body_ipos[body], [0, b, -a], atol=1e-15, err_msg="centre of mass (a, b)")
        # rod inertia about the hinge axis through the centre of mass, m l^2/12 (the compiler may
        # reorder the principal axes, so compare the sorted triple)
        i = expect_m * length**2 / 12
        assert_allclose(np.sort(model.body_inertia[body]), np.sort([i, i, expect_m * length**2 * 1e-4]),
                        rtol=1e-12, err_msg="rod inertia")
        assert model.body_gravcomp[body] == (1.0 if (m == 0 and not params.massless) else 0.0)
    # δ: the plane frame is a rotation by δ about the hinge axis x (quaternion, round-off only)
    q = model.body_quat[model.body("plane_frame").id]
    assert_allclose(q, [math.cos(params.delta / 2), math.sin(params.delta / 2), 0, 0], atol=1e-15,
                    err_msg="plane_frame quaternion = rotation by delta")
    g = np.zeros(3) if params.massless else np.array([0, 0, -params.g])
    assert_allclose(model.opt.gravity, g, err_msg="gravity vertical (off for the massless leg)")
    foot, plane = model.geom("foot").id, model.geom("plane").id
    assert model.geom_friction[foot][0] == params.mu and model.geom_friction[plane][0] == params.mu
    assert model.geom_condim[foot] == 3, "sliding friction only (point contact)"


@pytest.mark.parametrize("params", [HEAVY, MASSLESS, ONE_MASSLESS],
                         ids=["heavy-delta0.3", "massless", "m1=0-delta-0.2"])
@pytest.mark.parametrize("q", [(0.3, -1.2), (-0.7, 1.9), (1.1, 0.4)], ids=["q-a", "q-b", "q-c"])
def test_qpos_are_the_paper_angles(params: LegParams, q: tuple[float, float]) -> None:
    """qpos = (q1, q2): the foot site is at (1.13) and the net gravity torque at rest
    (qfrc_bias minus MuJoCo's gravity compensation of the foot body and of massless links) is G of
    (1.16), both computed here from the paper's definitions (independent of theory/)."""
    model = build(params, 0.05, 1)
    data = _at(model, *q)
    q1, q2 = q
    P = [params.l1 * math.sin(q1) + params.l2 * math.sin(q1 + q2),
         -params.l1 * math.cos(q1) - params.l2 * math.cos(q1 + q2)]
    # kinematics in double precision: 1e-14 m
    assert_allclose(_plane_frame(model, data, data.site("P").xpos), P, atol=1e-14, err_msg="foot P (1.13)")
    gravity = data.qfrc_bias[:2] - data.qfrc_gravcomp[:2]  # at rest: no Coriolis terms
    if params.massless:
        assert_allclose(gravity, 0.0, atol=1e-14, err_msg="no gravity for the massless leg")
        return

    def potential(qq: np.ndarray) -> float:
        """U of (1.2) with the paper's masses: m_i g times the height of C_i (world z), J."""
        d = _at(model, *qq)
        return sum(m * params.g * d.xipos[model.body(b).id][2]
                   for m, b in ((params.m1, "link1"), (params.m2, "link2")))

    h = 1e-6
    grad = [(potential(np.add(q, e)) - potential(np.subtract(q, e))) / (2 * h) for e in np.eye(2) * h]
    # central differences of U: O(h^2) truncation ~1e-12 relative plus round-off ~1e-16/h ~1e-10 N·m
    assert_allclose(gravity, grad, atol=1e-8, err_msg="net gravity torque = dU/dq")
    # and the paper's (1.16) with delta: the rows that differ on a sign slip would differ by 2 G
    u1, u12 = q1 + params.delta, q1 + q2 + params.delta
    link2 = params.a2 * math.sin(u12) + params.b2 * math.cos(u12)
    G1 = params.g * (params.m1 * (params.a1 * math.sin(u1) + params.b1 * math.cos(u1))
                     + params.m2 * (params.l1 * math.sin(u1) + link2))
    G2 = params.g * params.m2 * link2
    # MuJoCo's RNE vs a closed form: round-off, 1e-12 N·m
    assert_allclose(gravity, [G1, G2], atol=1e-12, err_msg="net gravity torque = (G1, G2) of (1.16)")


@pytest.mark.parametrize("gamma", [1, -1], ids=["gamma+1", "gamma-1"])
@pytest.mark.parametrize("x", [-0.15, 0.0, 0.12], ids=["x-0.15", "x0", "x+0.12"])
def test_static_start_puts_contact_point_at_P(x: float, gamma: int) -> None:
    """The sphere foot's contact point is the paper's P, with the pre-load penetration ε."""
    model = build(HEAVY, x, gamma)
    pose = static_pose(HEAVY, x, gamma)
    for eps in (1e-5, 1e-4):
        set_penetration(model, HEAVY, pose, eps)
        data = _at(model, pose.q1, pose.q2)
        assert data.ncon == 1
        c = data.contact[0]
        # geometry only: round-off of 1e-15 m on lengths of 0.3 m
        assert_allclose(_plane_frame(model, data, c.pos), [x, -HEAVY.h], atol=1e-14,
                        err_msg="contact point = P = (x, -h)")
        assert_allclose(-c.dist, eps, rtol=1e-9, err_msg="penetration = eps")
        assert_allclose(_plane_frame(model, data, c.frame[:3] + data.xpos[model.body('plane_frame').id]),
                        [0, 1], atol=1e-14, err_msg="contact normal = paper's +y")


def test_canonical_xml_opens_and_its_keyframe_touches_the_plane() -> None:
    model = mujoco.MjModel.from_xml_path(model_path("two_link_leg.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("static_start").id)
    mujoco.mj_forward(model, data)
    # the XML's angles are printed to 7 digits: the foot is on the plane to ~1e-7 m
    assert_allclose(data.site("P").xpos[1:], [0.0, -0.24], atol=2e-7, err_msg="foot P at (0, -h)")
    assert data.ncon == 1 and abs(data.contact[0].dist) < 1e-6
    assert resolve_settings("chosen") == CHOSEN and CHOSEN.cone == "elliptic" and CHOSEN.lateral_slide


def test_default_settings_are_mujocos() -> None:
    spec = mujoco.MjSpec()
    assert DEFAULT.timestep == spec.option.timestep and DEFAULT.impratio == spec.option.impratio
    assert DEFAULT.cone == "pyramidal" and DEFAULT.integrator == "Euler" and DEFAULT.noslip_iterations == 0
    model = build(MASSLESS, 0.0, 1, "default")
    assert model.opt.timestep == 0.002 and model.nq == 2, "no lateral slide with default settings"
    assert_allclose(model.geom_solref[model.geom("foot").id], [0.02, 1.0], err_msg="default solref")


def test_build_is_deterministic() -> None:
    a, b = build(HEAVY, -0.07, -1), build(HEAVY, -0.07, -1)
    for field in ("body_pos", "body_quat", "body_mass", "body_inertia", "geom_pos", "geom_size", "key_qpos"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field


def _knee_below_case() -> tuple[LegParams, float, int]:
    """l1 > h: some feet reachable only with the knee under the plane (found by scanning x)."""
    p = LegParams.uniform_rods(0.3, 0.15, mu=0.5, h=0.24, M1max=43.0, M2max=10.0)
    for gamma in (1, -1):
        for x in np.linspace(-0.4, 0.4, 801):
            try:
                q1 = float(inverse_kinematics(p, x, gamma).q1)
            except LegvalError:
                continue
            if -p.l1 * math.cos(q1) < -p.h - 1e-3:
                return p, float(x), gamma
    raise AssertionError("no knee-below-plane pose found")


@pytest.mark.parametrize("case", ["unreachable", "singular", "knee-below-plane", "huge-foot", "bad-x",
                                  "bad-gamma", "bad-settings"])
def test_bad_input_raises_typed_error_before_mujoco(case: str) -> None:
    p = MASSLESS
    if case == "unreachable":
        with pytest.raises(UnreachableFootError, match=r"\(1\.24\)"):
            build(p, 0.5, 1)
    elif case == "singular":
        with pytest.raises(SingularConfigurationError, match="sin q2"):
            build(p, p.x_star, 1)
    elif case == "knee-below-plane":
        pk, x, gamma = _knee_below_case()
        with pytest.raises(ModelError, match="knee"):
            build(pk, x, gamma)
    elif case == "huge-foot":
        with pytest.raises(ModelError, match="foot radius"):
            build(p, 0.0, 1, CHOSEN.replace(foot_radius=0.1))
    elif case == "bad-x":
        with pytest.raises(InvalidParameterError, match="finite"):
            build(p, float("nan"), 1)
    elif case == "bad-gamma":
        with pytest.raises(InvalidParameterError, match="gamma"):
            build(p, 0.0, 0)
    else:
        with pytest.raises(InvalidParameterError, match="settings"):
            build(p, 0.0, 1, "stiff")
        with pytest.raises(InvalidParameterError, match="cone"):
            CHOSEN.replace(cone="round")
