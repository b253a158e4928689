"""RobotLeg.max_friction against a linear programme built from MuJoCo's own Jacobian and gravity.

At the optimum's pose (trunk level, gravity (−g sin δ, 0, −g cos δ) in the trunk's frame) MuJoCo
gives the joints' gravity load qfrc_bias and the contact point's Jacobian J_C; a force f = (F, 0, N)
of the ground on the foot is held at rest by the joint torques τ = qfrc_bias − J_Cᵀ f. Maximizing
s·F over (F, N) with τ in the joints' torque limits, 0 ≤ s·F ≤ μN and N ≤ n_max is a linear
programme that knows nothing of the paper's frames, signs, link lengths or mass centres: it is
solved with ``scipy.optimize.linprog`` (HiGHS) and compared with the closed form on three
quadruped MJCFs of different geometry.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy.optimize import linprog

from legval import RobotLeg
from legval.models import model_path

ROBOTS = Path(__file__).resolve().parents[1] / "models" / "robots"
#: (file, foot, pose): the shipped quadruped (sphere foot geom, asymmetric knee limit, position
#: actuators); a knee offset from the thigh line with lateral offsets, a site foot, motors and a
#: binding actuatorfrcrange, knee axis −y; a forward-pointing knee, a capsule sole found from the
#: calf's body name, a fixed housing in link 1
MODELS = [
    (model_path("quadruped_leg.xml"), "FR", None),
    (str(ROBOTS / "quadruped_offset.xml"), "LF_toe", None),
    (str(ROBOTS / "quadruped_forward.xml"), "FL_calf", {"FL_hip": -0.5, "FL_knee": 1.0}),
]


def _state(leg: RobotLeg, q_hip: float, q_knee: float, delta: float) -> tuple[mujoco.MjModel, mujoco.MjData]:
    b = leg.binding
    model = mujoco.MjModel.from_xml_path(b.path)
    model.opt.gravity = [-b.gravity * math.sin(delta), 0.0, -b.gravity * math.cos(delta)]
    data = mujoco.MjData(model)
    data.qpos[:] = b.qpos_ref
    data.qpos[b.hip_qadr], data.qpos[b.knee_qadr] = q_hip, q_knee
    mujoco.mj_forward(model, data)
    return model, data


def _contact_point(leg: RobotLeg, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """The foot's lowest point in the world (the trunk is level): sphere centre − r z, or the site;
    for the capsule sole, the centre of its far end cap."""
    b = leg.binding
    if b.foot_geom is None:
        return data.site_xpos[b.foot_id].copy()
    g = b.foot_geom
    centre = data.geom_xpos[g].copy()
    if model.geom_type[g] == int(mujoco.mjtGeom.mjGEOM_CAPSULE):
        ax = data.geom_xmat[g].reshape(3, 3)[:, 2] * model.geom_size[g, 1]
        knee = data.xanchor[b.knee_id]
        centre = max((centre + ax, centre - ax), key=lambda p: np.linalg.norm((p - knee)[[0, 2]]))
    return centre - np.array([0.0, 0.0, model.geom_size[g, 0]])


def mujoco_lp(leg: RobotLeg, q_hip: float, q_knee: float, mu: float, delta: float, direction: int,
              n_max: float | None) -> tuple[float, float, np.ndarray, np.ndarray, np.ndarray]:
    """(F*, N* (one optimal point), qfrc_bias of (hip, knee), J_C rows of (hip, knee) for (F, N),
    the contact point) from MuJoCo at the pose."""
    b = leg.binding
    model, data = _state(leg, q_hip, q_knee, delta)
    C = _contact_point(leg, model, data)
    jacp = np.zeros((3, model.nv))
    mujoco.mj_jac(model, data, jacp, None, C, b.foot_body)
    dofs = [b.hip_dof, b.knee_dof]
    bias = data.qfrc_bias[dofs].copy()
    JT = jacp[[0, 2]][:, dofs].T  # τ = bias − JT @ (F, N)
    lim = [b.hip_torque, b.knee_torque]
    s = direction
    a_ub = [JT[0], -JT[0], JT[1], -JT[1], [-s, 0.0], [s, -mu]]
    b_ub = [bias[0] - lim[0][0], lim[0][1] - bias[0], bias[1] - lim[1][0], lim[1][1] - bias[1], 0.0, 0.0]
    if n_max is not None:
        a_ub.append([0.0, 1.0])
        b_ub.append(n_max)
    r = linprog([-s, 0.0], A_ub=a_ub, b_ub=b_ub, bounds=[(None, None), (None, None)], method="highs")
    assert r.status == 0, r.message
    return float(r.x[0]), float(r.x[1]), bias, JT, C


@pytest.mark.parametrize(("path", "foot", "pose"), MODELS, ids=["quadruped_leg", "offset", "forward"])
def test_max_friction_equals_the_lp_from_mujocos_jacobian(path: str, foot: str, pose: dict | None) -> None:
    """On each model, 5 contact positions × 2 slopes × 2 directions × with and without the weight
    cap: the contact point of the pose lies at (x, −h) from the hip axis in the trunk's frame to
    1e-12 m; F* (and N* where unique, else the LP's N lies in the reported segment) equals the LP's
    to 1e-7 of the joint-torque scale over a lever of 1 m (HiGHS solves to 1e-7 feasibility; the
    agreement seen is ~1e-15 relative); the reported torques hold the reported (F, N) in MuJoCo's own
    equilibrium τ = qfrc_bias − J_Cᵀ f to 1e-9 N·m (two computations of the same statics in
    double precision, conditioned by the leg's 1/sin q2)."""
    leg = RobotLeg.from_mjcf(path, foot=foot, pose=pose)
    b = leg.binding
    reach2 = (leg.l1 + leg.l2 - leg.foot_radius) ** 2 * 0.92 - (leg.hip_height - leg.foot_radius) ** 2
    xs = np.linspace(-0.6, 0.6, 5) * math.sqrt(max(reach2, 1e-4))
    scale = max(map(abs, (*b.hip_torque, *b.knee_torque)))
    checked = 0
    for delta, s, n_max in itertools.product((0.0, 0.2), (1, -1), (None, leg.mass * b.gravity)):
        opt = leg.max_friction(xs, mu=0.7, delta=delta, direction=s, n_max=n_max, errors="report")
        for i, x in enumerate(xs):
            if not opt.regime[i].solved:
                continue
            q = float(opt.q_hip[i]), float(opt.q_knee[i])
            F_lp, N_lp, bias, JT, C = mujoco_lp(leg, *q, 0.7, delta, s, n_max)
            model, data = _state(leg, *q, delta)
            rel = C - data.xanchor[b.hip_id]
            assert abs(rel[0] - x) <= 1e-12 and abs(rel[2] + opt.h) <= 1e-12, (rel, x, opt.h)
            assert abs(float(opt.F[i]) - F_lp) <= 1e-7 * scale, (x, delta, s, n_max, opt.F[i], F_lp)
            if opt.N_unique[i]:  # else HiGHS returns some point of the segment
                assert abs(float(opt.N[i]) - N_lp) <= 1e-7 * scale
            else:
                assert opt.N_min[i] - 1e-7 * scale <= N_lp <= opt.N_max[i] + 1e-7 * scale
            tau = bias - JT @ np.array([opt.F[i], opt.N[i]])
            assert abs(tau[0] - opt.hip_torque[i]) <= 1e-9 and abs(tau[1] - opt.knee_torque[i]) <= 1e-9
            checked += 1
    assert checked >= 30  # most cases are solvable: the check is not vacuous


def test_shipped_quadruped_numbers() -> None:
    """The shipped quadruped's leg as written in models/quadruped_leg.xml: the attributes read from
    the compiled model (exact to round-off: they are the file's own numbers), and its traction limit
    at x = 0, δ = 0, μ = 0.6 — the knee's weaker bound (+28 N·m) binds, on the friction edge."""
    leg = RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), foot="FR")
    assert (leg.hip_joint, leg.knee_joint) == ("FR_thigh_joint", "FR_calf_joint")
    for got, want in ((leg.l1, 0.213), (leg.l2, 0.213), (leg.foot_radius, 0.023), (leg.m1, 1.01),
                      (leg.m2, 0.196), (leg.mass, 12.744)):
        assert abs(got - want) <= 1e-12
    assert leg.hip_torque == (-23.7, 23.7) and leg.knee_torque == (-35.55, 28.0)
    assert leg.hip_range == (-1.05, 3.4) and leg.knee_range == (-2.7, -0.85)
    assert abs(leg.hip_height - (2 * 0.213 * math.cos(0.9) + 0.023)) <= 1e-12
    opt = leg.max_friction(0.0)
    assert opt.feasible and opt.regime[()].name == "FRICTION_EDGE_M2"
    assert opt.knee_torque == 28.0 and abs(float(opt.F) - 0.6 * float(opt.N)) <= 1e-12 * float(opt.N)
    assert abs(float(opt.q_hip) - 0.9) <= 1e-12 and abs(float(opt.q_knee) + 1.8) <= 1e-12


def test_other_models_limits_and_signs() -> None:
    """The test models' limits in their joints' own sign: motor ctrlrange × gear (hip, −3..2.5 × 8),
    a joint actuatorfrcrange binding a motor (knee: ±35 cut to −30..33); position forcerange
    (−30..25) and a motor's ctrlrange (±40)."""
    off = RobotLeg.from_mjcf(ROBOTS / "quadruped_offset.xml", foot="LF_toe")
    assert off.hip_torque == (-24.0, 20.0) and off.knee_torque == (-30.0, 33.0)
    assert off.foot_radius == 0.0 and off.binding.knee_sign == -off.binding.hip_sign
    fwd = RobotLeg.from_mjcf(ROBOTS / "quadruped_forward.xml", foot="FL_calf", pose=MODELS[2][2])
    assert fwd.hip_torque == (-30.0, 25.0) and fwd.knee_torque == (-40.0, 40.0)
    assert abs(fwd.m1 - 1.6) <= 1e-12  # thigh 1.2 kg and the fixed housing 0.4 kg
    assert fwd.binding.foot_kind == "geom" and fwd.foot_radius == 0.018
    assert fwd.binding.gamma == -off.binding.gamma  # the knees bend opposite ways
