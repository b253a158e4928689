"""A binding to one leg of a robot's own MJCF: the leg's joints found from its foot, its geometry and
limits read from the compiled model once.

:func:`bind_leg` walks the kinematic tree from the foot up: the knee is the first hinge above the
foot, the hip pitch the next hinge above it whose axis is parallel to the knee's, the trunk the
first body above with a free joint. At the reference pose, with the trunk taken level (its free
joint's orientation set to identity), it reads in the trunk's frame:

* the sagittal plane, normal to the hip-pitch axis, which must be the trunk's y axis (the plane of
  contact is normal to the trunk's z, and forward is its +x);
* l1 = hip axis → knee axis and l2 = knee axis → foot centre (the sphere's centre, a capsule's far
  end, or the site), in that plane; the mass and mass centre of link 1 (the bodies moved by the hip
  pitch but not the knee) and link 2 (the knee's subtree), in the paper's link frames;
* the joint ranges and torque limits in the MJCF joint's own sign: whichever binds of the
  actuators' forcerange × gear, a motor's ctrlrange × gain × gear, and the joint's actuatorfrcrange.

Signs. The paper's angles and torques are counter-clockwise in the (x, z) plane of the trunk, i.e.
about the trunk's −y. A joint whose axis is +y therefore has paper angle −q (sign −1), one whose
axis is −y, +q; :class:`LegBinding` keeps both signs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from legval.models.contact import ContactSettings
from legval.theory.errors import InvalidParameterError, ModelError
from legval.theory.robot_leg import SagittalLeg

#: largest angle (rad) between the two pitch axes, or between the hip axis and the trunk's y, that is
#: taken as parallel: 1e-6 rad tilts the sagittal plane by less than a micrometre over a metre leg
AXIS_TOL = 1e-6
#: |sin q2| below which the knee counts as straight at the reference pose (no bend direction)
STRAIGHT_KNEE = 1e-6

# MuJoCo's enums as ints: the model's arrays hold ints
_HINGE = int(mujoco.mjtJoint.mjJNT_HINGE)
_SLIDE = int(mujoco.mjtJoint.mjJNT_SLIDE)
_FREE = int(mujoco.mjtJoint.mjJNT_FREE)
_JOINT_KIND = {_FREE: "free", int(mujoco.mjtJoint.mjJNT_BALL): "ball", _SLIDE: "slide", _HINGE: "hinge"}
_SPHERE = int(mujoco.mjtGeom.mjGEOM_SPHERE)
_CAPSULE = int(mujoco.mjtGeom.mjGEOM_CAPSULE)


@dataclass(frozen=True)
class LegBinding:
    """One leg of a robot's MJCF, looked up once (ids, signs, geometry, limits).

    Attributes:
        path: the MJCF file. foot: the name given; foot_kind: "geom" or "site"; foot_id: its id;
            foot_body: the body carrying it; foot_geom: the contact geom's id (None for a site).
        hip_joint, knee_joint: joint names; hip_id, knee_id: joint ids; hip_dof, knee_dof: their dof
            addresses; hip_qadr, knee_qadr: their qpos addresses.
        trunk: the trunk body's name; trunk_id; trunk_qadr: qpos address of its free joint.
        hip_actuators, knee_actuators: ids of the actuators acting on each joint.
        hip_sign, knee_sign: paper angle = sign × (MJCF angle − reference) + paper reference.
        qpos_ref: the reference pose, trunk level. q1_ref, q2_ref: its paper angles (rad).
        leg: the sagittal leg (paper frame). gamma: the knee bend of the reference pose (1.22).
        hip_range, knee_range: (lo, hi) rad, ±inf where unlimited.
        hip_torque, knee_torque: (lo, hi) N·m in the MJCF sign, ±inf where nothing limits it.
        hip_height: hip axis → the plane tangent to the foot at the reference pose (m).
        mass: the whole robot (kg). gravity: |g| of the file (m/s²).
    """

    path: str
    foot: str
    foot_kind: str
    foot_id: int
    foot_body: int
    foot_geom: int | None
    hip_joint: str
    knee_joint: str
    hip_id: int
    knee_id: int
    hip_dof: int
    knee_dof: int
    hip_qadr: int
    knee_qadr: int
    trunk: str
    trunk_id: int
    trunk_qadr: int
    hip_actuators: tuple[int, ...]
    knee_actuators: tuple[int, ...]
    hip_sign: int
    knee_sign: int
    qpos_ref: np.ndarray
    q1_ref: float
    q2_ref: float
    leg: SagittalLeg
    gamma: int
    hip_range: tuple[float, float]
    knee_range: tuple[float, float]
    hip_torque: tuple[float, float]
    knee_torque: tuple[float, float]
    hip_height: float
    mass: float
    gravity: float

    def joint_angles(self, q1: np.ndarray, q2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """MJCF (hip, knee) angles of the paper's (q1, q2) (rad), on the reference pose's branch."""
        d2 = np.angle(np.exp(1j * (np.asarray(q2) - self.q2_ref)))  # wrapped to (−π, π]
        q_hip = self.qpos_ref[self.hip_qadr] + self.hip_sign * (np.asarray(q1) - self.q1_ref)
        q_knee = self.qpos_ref[self.knee_qadr] + self.knee_sign * d2
        return q_hip, q_knee


def _name(model: mujoco.MjModel, obj: mujoco.mjtObj, i: int) -> str:
    return mujoco.mj_id2name(model, obj, i) or f"#{i}"


def _joint(model: mujoco.MjModel, j: int) -> str:
    return _name(model, mujoco.mjtObj.mjOBJ_JOINT, j)


def _body(model: mujoco.MjModel, b: int) -> str:
    return _name(model, mujoco.mjtObj.mjOBJ_BODY, b)


def load_model(path: str | Path) -> mujoco.MjModel:
    """Compile an MJCF file; a missing file or a compile error is a typed error."""
    p = Path(path)
    if not p.is_file():
        raise InvalidParameterError(f"path (the robot's MJCF) must be an existing file; got {str(path)!r}")
    try:
        return mujoco.MjModel.from_xml_path(str(p))
    except ValueError as exc:
        raise ModelError(f"MuJoCo cannot compile {str(path)!r}: {exc}") from exc


def _reference_qpos(model: mujoco.MjModel, pose: str | Mapping[str, float] | None) -> np.ndarray:
    """The reference pose: the first keyframe (else qpos0), a keyframe by name, or a dict of joint
    angles applied on top of the default."""
    if isinstance(pose, str):
        k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, pose)
        if k < 0:
            keys = [_name(model, mujoco.mjtObj.mjOBJ_KEY, i) for i in range(model.nkey)]
            raise InvalidParameterError(f"pose {pose!r} is not a keyframe of the model; its keyframes: "
                                        f"{keys}")
        return model.key_qpos[k].copy()
    q = model.key_qpos[0].copy() if model.nkey > 0 else model.qpos0.copy()
    if pose is None:
        return q
    if not isinstance(pose, Mapping):
        raise InvalidParameterError(f"pose must be None, a keyframe name or a dict {{joint: angle}}; "
                                    f"got {pose!r}")
    for name, value in pose.items():
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, str(name))
        if j < 0:
            raise InvalidParameterError(f"pose names joint {name!r}, which the model does not have")
        if int(model.jnt_type[j]) not in (_HINGE, _SLIDE):
            kind = _JOINT_KIND[int(model.jnt_type[j])]
            raise InvalidParameterError(f"pose sets joint {name!r}, a {kind} joint: "
                                        f"only hinge and slide joints take one angle")
        if not (isinstance(value, int | float | np.floating | np.integer) and not isinstance(value, bool)
                and math.isfinite(value)):
            raise InvalidParameterError(f"pose[{name!r}] must be a finite number (rad or m); got {value!r}")
        if model.jnt_limited[j]:
            lo, hi = model.jnt_range[j]
            if not lo <= value <= hi:
                raise InvalidParameterError(f"pose[{name!r}] = {value!r} is outside the joint's range "
                                            f"[{lo:g}, {hi:g}]")
        q[model.jnt_qposadr[j]] = float(value)
    return q


def _find_foot(model: mujoco.MjModel, foot: str) -> tuple[str, int, int]:
    """(kind, id, body) of the foot: a geom, a site, or a body (its geom resolved later: kind "body")."""
    if not isinstance(foot, str):
        raise InvalidParameterError(f"foot must be a geom, site or body name; got {foot!r}")
    g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, foot)
    if g >= 0:
        return "geom", g, int(model.geom_bodyid[g])
    s = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, foot)
    if s >= 0:
        return "site", s, int(model.site_bodyid[s])
    b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, foot)
    if b > 0:
        return "body", b, b
    spheres = [_name(model, mujoco.mjtObj.mjOBJ_GEOM, i) for i in range(model.ngeom)
               if model.geom_type[i] == _SPHERE]
    raise InvalidParameterError(f"foot {foot!r} is no geom, site or body of the model (its sphere geoms: "
                                f"{spheres[:12]})")


def _joints_above(model: mujoco.MjModel, body: int) -> list[int]:
    """The joints from ``body`` up to the world, the innermost first."""
    out: list[int] = []
    b = body
    while b > 0:
        adr, num = model.body_jntadr[b], model.body_jntnum[b]
        out += list(range(adr + num - 1, adr - 1, -1)) if num > 0 else []
        b = int(model.body_parentid[b])
    return out


def _override(model: mujoco.MjModel, name: str, what: str, chain: list[int], below: str) -> int:
    """The id of the hinge ``name`` passed as ``what=``, checked to be in ``chain`` (above ``below``)."""
    if not isinstance(name, str):
        raise InvalidParameterError(f"{what} must be a joint name; got {name!r}")
    j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
    if j < 0:
        raise InvalidParameterError(f"{what}={name!r} is not a joint of the model")
    if j not in chain:
        raise ModelError(f"{what}={name!r} is not above {below} in the kinematic tree")
    if int(model.jnt_type[j]) != _HINGE:
        kind = _JOINT_KIND[int(model.jnt_type[j])]
        raise ModelError(f"{what}={name!r} is a {kind} joint; it must be a hinge")
    return j


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    """The angle between two lines (rad, in [0, π/2])."""
    c = abs(float(np.dot(a, b))) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.acos(min(1.0, c))


def _pick_joints(model: mujoco.MjModel, data: mujoco.MjData, foot_body: int, hip: str | None,
                 knee: str | None) -> tuple[int, int, int]:
    """(knee, hip, trunk body) from the tree above the foot."""
    chain = _joints_above(model, foot_body)
    kinds = [int(t) for t in model.jnt_type]
    if knee is None:
        movable = [j for j in chain if kinds[j] != _FREE]
        if not movable:
            raise ModelError(f"no joint above the foot's body {_body(model, foot_body)!r}")
        k = movable[0]
        if kinds[k] != _HINGE:
            raise ModelError(f"the first joint above the foot, {_joint(model, k)!r}, is a "
                             f"{_JOINT_KIND[kinds[k]]} joint; the knee must be a hinge (or pass knee=)")
    else:
        k = _override(model, knee, "knee", chain, "the foot")
    above = chain[chain.index(k) + 1:]
    axis_k = data.xaxis[k]
    knee_name = _joint(model, k)
    if hip is None:
        hinges = [j for j in above if kinds[j] == _HINGE]
        parallel = [j for j in hinges if _angle(data.xaxis[j], axis_k) <= AXIS_TOL]
        if not parallel:
            if not hinges:
                raise ModelError(f"no hinge above the knee {knee_name!r}: no hip pitch")
            j = hinges[0]
            raise ModelError(
                f"the hinge above the knee {knee_name!r}, {_joint(model, j)!r}, is at "
                f"{math.degrees(_angle(data.xaxis[j], axis_k)):.6g} deg to it, and no hinge above has an "
                f"axis parallel to the knee's (within {AXIS_TOL:g} rad): no hip pitch (pass hip=)")
        h = parallel[0]
    else:
        h = _override(model, hip, "hip", above, f"the knee {knee_name!r}")
        ang = _angle(data.xaxis[h], axis_k)
        if ang > AXIS_TOL:
            raise ModelError(f"the axes of hip {hip!r} and knee {knee_name!r} are at "
                             f"{math.degrees(ang):.6g} deg; they must be parallel (within {AXIS_TOL:g} rad)")
    trunk_joints = [j for j in above[above.index(h) + 1:] if kinds[j] == _FREE]
    if not trunk_joints:
        raise ModelError(f"no trunk: no body above the hip {_joint(model, h)!r} has a "
                         f"free joint (the leg must hang from a free-floating trunk)")
    return k, h, int(model.jnt_bodyid[trunk_joints[0]])


def _torque_limits(model: mujoco.MjModel, j: int) -> tuple[tuple[float, float], tuple[int, ...]]:
    """(lo, hi) joint torque in the MJCF sign and the actuators acting on joint ``j``."""
    acts = tuple(a for a in range(model.nu)
                 if model.actuator_trntype[a] == int(mujoco.mjtTrn.mjTRN_JOINT)
                 and model.actuator_trnid[a, 0] == j)
    lo = hi = 0.0
    for a in acts:
        gear = float(model.actuator_gear[a, 0])
        bounds = [(-math.inf, math.inf)]
        if model.actuator_forcelimited[a]:
            bounds.append(tuple(model.actuator_forcerange[a]))
        motor = (model.actuator_gaintype[a] == int(mujoco.mjtGain.mjGAIN_FIXED)
                 and model.actuator_biastype[a] == int(mujoco.mjtBias.mjBIAS_NONE)
                 and model.actuator_dyntype[a] == int(mujoco.mjtDyn.mjDYN_NONE))
        if motor and model.actuator_ctrllimited[a]:
            gain = float(model.actuator_gainprm[a, 0])
            bounds.append(tuple(sorted(gain * c for c in model.actuator_ctrlrange[a])))
        flo = max(b[0] for b in bounds)
        fhi = min(b[1] for b in bounds)
        tlo, thi = sorted((gear * flo, gear * fhi)) if gear != 0 else (0.0, 0.0)
        lo, hi = lo + tlo, hi + thi
    if not acts:
        lo, hi = -math.inf, math.inf
    if model.jnt_actfrclimited[j]:
        flo, fhi = model.jnt_actfrcrange[j]
        lo, hi = max(lo, float(flo)), min(hi, float(fhi))
    return (float(lo), float(hi)), acts


def _foot_centre(model: mujoco.MjModel, data: mujoco.MjData, kind: str, fid: int, body: int,
                 knee_anchor: np.ndarray,
                 knee_axis: np.ndarray) -> tuple[str, int, np.ndarray, float, int | None]:
    """(kind, id, centre in the world, radius, contact geom) of the foot."""

    def ends(g: int) -> list[np.ndarray]:
        if model.geom_type[g] == _CAPSULE:
            half = float(model.geom_size[g, 1])
            ax = data.geom_xmat[g].reshape(3, 3)[:, 2]
            return [data.geom_xpos[g] + half * ax, data.geom_xpos[g] - half * ax]
        return [data.geom_xpos[g].copy()]

    def dist(p: np.ndarray) -> float:  # from the knee axis
        d = p - knee_anchor
        return float(np.linalg.norm(d - np.dot(d, knee_axis) * knee_axis))

    if kind == "site":
        return "site", fid, data.site_xpos[fid].copy(), 0.0, None
    round_types = (_SPHERE, _CAPSULE)
    if kind == "body":
        geoms = [g for g in range(model.ngeom)
                 if model.geom_bodyid[g] == body and int(model.geom_type[g]) in round_types]
        if not geoms:
            raise ModelError(f"foot body {_body(model, body)!r} has no sphere or capsule "
                             f"geom (name the foot's geom or site instead)")
        fid = max(geoms, key=lambda g: max(dist(p) for p in ends(g)))
    elif int(model.geom_type[fid]) not in round_types:
        raise ModelError(f"foot geom {_name(model, mujoco.mjtObj.mjOBJ_GEOM, fid)!r} is not a sphere or "
                         f"capsule "
                         f"(a round foot is needed; name a site for a point foot)")
    centre = max(ends(fid), key=dist)
    return "geom", fid, centre, float(model.geom_size[fid, 0]), fid


def bind_leg(path: str | Path, foot: str, pose: str | Mapping[str, float] | None = None, *,
             hip: str | None = None, knee: str | None = None) -> tuple[mujoco.MjModel, LegBinding]:
    """Compile the MJCF and bind the leg of ``foot`` (see the module docstring).

    Args:
        path: the robot's MJCF file. foot: a geom, site or body name.
        pose: None (the first keyframe, else qpos0), a keyframe name, or {joint: angle} on top of
            that default. hip, knee: joint names overriding the search.

    Raises:
        InvalidParameterError: no such file, foot, keyframe or joint; a pose outside a joint's range.
        ModelError: a slide (or ball) knee, axes not parallel, no trunk, a straight knee at the
            reference pose, a hip axis not along the trunk's y, a compile error.
    """
    model = load_model(path)
    data = mujoco.MjData(model)
    kind, fid, fbody = _find_foot(model, foot)
    qref = _reference_qpos(model, pose)
    data.qpos[:] = qref
    mujoco.mj_kinematics(model, data)
    k, h, trunk = _pick_joints(model, data, fbody, hip, knee)
    tq = int(model.jnt_qposadr[model.body_jntadr[trunk]])
    qref[tq + 3:tq + 7] = [1.0, 0.0, 0.0, 0.0]  # the trunk level
    for j, what in ((h, "hip"), (k, "knee")):
        lo, hi = model.jnt_range[j]
        q = qref[model.jnt_qposadr[j]]
        if model.jnt_limited[j] and not lo <= q <= hi:
            raise InvalidParameterError(
                f"the reference pose puts the {what} {_joint(model, j)!r} at {q:.6g} rad, "
                f"outside its range [{lo:g}, {hi:g}] (pass pose=)")
    data.qpos[:] = qref
    mujoco.mj_forward(model, data)
    rot = data.xmat[trunk].reshape(3, 3)  # trunk -> world
    origin = data.xanchor[h].copy()
    y_trunk = rot[:, 1]
    hip_name, knee_name = (_joint(model, j) for j in (h, k))
    tilt = _angle(data.xaxis[h], y_trunk)
    if tilt > AXIS_TOL:
        raise ModelError(f"the hip pitch axis of {hip_name!r} is at {math.degrees(tilt):.6g} deg to the "
                         f"trunk's y at the reference pose; the sagittal plane must hold the trunk's x and z "
                         f"(pass pose=)")
    kind, fid, centre, radius, fgeom = _foot_centre(model, data, kind, fid, fbody, data.xanchor[k],
                                                    data.xaxis[k])

    def plane(p: np.ndarray) -> np.ndarray:  # the paper's (x, y) = trunk (x, z) from the hip axis
        v = rot.T @ (p - origin)
        return np.array([v[0], v[2]])

    K = plane(data.xanchor[k])
    S = plane(centre) - K
    l1, l2 = float(np.hypot(*K)), float(np.hypot(*S))
    if l1 < 1e-9 or l2 < 1e-9:
        raise ModelError(f"link lengths l1 = {l1:.3g} m, l2 = {l2:.3g} m in the sagittal plane of "
                         f"{hip_name!r}: "
                         f"the hip, knee and foot must be apart")
    q1 = math.atan2(K[0], -K[1])
    q12 = math.atan2(S[0], -S[1])
    q2 = math.atan2(math.sin(q12 - q1), math.cos(q12 - q1))
    if abs(math.sin(q2)) < STRAIGHT_KNEE:
        raise ModelError(f"the knee {knee_name!r} is straight (or folded) at the reference pose "
                         f"(q2 = {q2:.3g} rad): "
                         f"its bend direction is undefined; pass pose= with the knee bent")
    hb, kb = int(model.jnt_bodyid[h]), int(model.jnt_bodyid[k])
    m_all, m2 = float(model.body_subtreemass[hb]), float(model.body_subtreemass[kb])
    m1 = m_all - m2
    c2 = plane(data.subtree_com[kb])
    c1 = plane((data.subtree_com[hb] * m_all - data.subtree_com[kb] * m2) / m1) if m1 > 1e-12 else K / 2

    def in_link(c: np.ndarray, start: np.ndarray, q: float) -> tuple[float, float]:
        ex, ey = np.array([math.sin(q), -math.cos(q)]), np.array([math.cos(q), math.sin(q)])
        d = c - start
        return float(d @ ex), float(d @ ey)

    a1, b1 = in_link(c1, np.zeros(2), q1)
    a2, b2 = in_link(c2, K, q12)
    g = float(np.linalg.norm(model.opt.gravity))
    leg = SagittalLeg(l1=l1, l2=l2, a1=a1, b1=b1, a2=a2, b2=b2, m1=max(m1, 0.0), m2=m2, foot_radius=radius,
                      g=g)
    sign = {j: (-1 if float(np.dot(data.xaxis[j], y_trunk)) > 0 else 1) for j in (h, k)}
    rng = {j: (tuple(float(v) for v in model.jnt_range[j]) if model.jnt_limited[j] else (-math.inf, math.inf))
           for j in (h, k)}
    (hip_t, hip_acts), (knee_t, knee_acts) = _torque_limits(model, h), _torque_limits(model, k)
    binding = LegBinding(
        path=str(path), foot=foot, foot_kind=kind, foot_id=fid, foot_body=fbody, foot_geom=fgeom,
        hip_joint=hip_name, knee_joint=knee_name, hip_id=h, knee_id=k,
        hip_dof=int(model.jnt_dofadr[h]), knee_dof=int(model.jnt_dofadr[k]),
        hip_qadr=int(model.jnt_qposadr[h]), knee_qadr=int(model.jnt_qposadr[k]),
        trunk=_body(model, trunk), trunk_id=trunk, trunk_qadr=tq,
        hip_actuators=hip_acts, knee_actuators=knee_acts, hip_sign=sign[h], knee_sign=sign[k],
        qpos_ref=qref, q1_ref=q1, q2_ref=q2, leg=leg, gamma=-1 if math.sin(q2) > 0 else 1,
        hip_range=rng[h], knee_range=rng[k], hip_torque=hip_t, knee_torque=knee_t,
        hip_height=float(-(K[1] + S[1]) + radius), mass=float(model.body_subtreemass[0]), gravity=g)
    return model, binding


# --------------------------------------------------------------------------------------------
# The static hold: the robot's own MJCF, trunk welded level, the leg on a plane
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HoldBinding:
    """Ids and geometry of a model built by :func:`build_hold`.

    Attributes:
        foot_geom, plane_geom: the contact pair's geoms. foot_body: the body carrying the foot.
        ground: the mocap body carrying the plane.
        hip_actuator, knee_actuator: the two motors (gear 1) that apply the joint torques.
        hip_dof, knee_dof, hip_qadr, knee_qadr: the two joints in the built model.
        qpos: the start pose. foot_pos: the foot geom's position in its body as built (m).
        down_in_foot_body: the plane's −normal (world −z) in the foot body's frame at the start.
        plane_z: the height of the plane's surface at zero penetration (world z, m).
    """

    foot_geom: int
    plane_geom: int
    foot_body: int
    ground: int
    hip_actuator: int
    knee_actuator: int
    hip_dof: int
    knee_dof: int
    hip_qadr: int
    knee_qadr: int
    qpos: np.ndarray
    foot_pos: np.ndarray
    down_in_foot_body: np.ndarray
    plane_z: float


def build_hold(b: LegBinding, q_hip: float, q_knee: float, h: float, delta: float, mu: float,
               settings: ContactSettings | None) -> tuple[mujoco.MjModel, HoldBinding]:
    """The robot's MJCF edited with MjSpec for a static hold of one leg.

    The trunk's free joint is removed and the trunk welded at its reference position, level;
    gravity is (−g sin δ, 0, −g cos δ) in that frame, so a plane normal to the trunk's z is the plane
    inclined at δ. Every joint but the leg's hip pitch and knee is held at the reference pose by a
    joint equality; the robot's actuators, sensors and contact pairs are removed and two motors of
    gear 1 act on the hip and knee (the joints' actuatorfrcrange is lifted). Only the foot and the
    new plane (friction μ, at distance h below the hip axis) collide.

    ``settings``: legval's contact settings (applied to the options and both geoms, the two joints
    made ideal: no friction loss, no damping), or None for the file's own (options, the foot's
    solref/solimp, given to the plane as well so that MuJoCo's mix is the foot's; joint friction
    loss and damping kept).

    A site foot whose binding has a radius r > 0 (:meth:`legval.sim.robot_leg.RobotLeg.sphere_foot`)
    is simulated as a massless sphere geom of radius r centred at the site (:func:`site_sphere`): a
    point cannot touch a plane in MuJoCo.

    Raises:
        ModelError: a site foot of radius 0 (no geom to touch the plane), or on an unnamed body.
    """
    spec = mujoco.MjSpec.from_file(b.path)
    if b.foot_geom is None:
        site_sphere(spec, b)
        try:
            model0 = spec.compile()
        except ValueError as exc:
            raise ModelError(f"{b.path!r} with the site foot's sphere does not compile: {exc}") from exc
        b = replace(b, foot_geom=model0.geom(SITE_SPHERE).id)
    else:
        model0 = mujoco.MjModel.from_xml_path(b.path)
    ref = {_joint(model0, j): float(b.qpos_ref[model0.jnt_qposadr[j]]) for j in range(model0.njnt)
           if int(model0.jnt_type[j]) in (_HINGE, _SLIDE)}
    ref[b.hip_joint], ref[b.knee_joint] = float(q_hip), float(q_knee)
    foot_name = _name(model0, mujoco.mjtObj.mjOBJ_GEOM, b.foot_geom)
    if mujoco.mj_id2name(model0, mujoco.mjtObj.mjOBJ_GEOM, b.foot_geom) is None:
        raise ModelError("the foot geom has no name: name it in the MJCF to simulate it")
    for group in (spec.actuators, spec.sensors, spec.pairs, spec.keys):
        for item in list(group):
            spec.delete(item)
    trunk = spec.body(b.trunk)
    free = [j for j in spec.joints if j.parent.name == b.trunk and j.type == mujoco.mjtJoint.mjJNT_FREE]
    for j in free:
        spec.delete(j)
    trunk.pos = list(b.qpos_ref[b.trunk_qadr:b.trunk_qadr + 3])
    trunk.quat = [1.0, 0.0, 0.0, 0.0]
    g = b.gravity
    spec.option.gravity = [-g * math.sin(delta), 0.0, -g * math.cos(delta)]
    if settings is not None:
        settings.apply(spec)
    spec.option.disableflags = spec.option.disableflags | mujoco.mjtDisableBit.mjDSBL_AUTORESET
    for geom in spec.geoms:
        geom.contype, geom.conaffinity = 0, 0
    foot = spec.geom(foot_name)
    if settings is not None and settings.lateral_slide:
        foot_name = _lateral_foot(spec, model0, b, foot)
        foot = spec.geom(foot_name)
    foot.contype, foot.conaffinity = 1, 0
    # on a mocap body: the pre-load moves the plane, and MuJoCo computes the positions of static
    # geoms once (a changed geom_pos of a joint-less body was not seen by mj_forward, mujoco 4.0.1);
    # a mocap body's position is read from data.mocap_pos (reset from body_pos) at every step
    ground = spec.worldbody.add_body(name="legval_ground", mocap=True)
    plane = ground.add_geom(name="legval_plane", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1],
                            contype=0, conaffinity=1, condim=3)
    # both geoms get the same friction, solref and solimp (below), so the pair's mix of them (solmix
    # up to mujoco 4.1, gone in 4.2.0) is that value whatever the file's weights
    for geom in (foot, plane):
        geom.friction = [mu, 0.0, 0.0]
        geom.priority = 0
        geom.margin = geom.gap = 0.0
    if settings is not None:
        for geom in (foot, plane):
            geom.solref, geom.solimp = list(settings.solref), list(settings.solimp)
    else:
        plane.solref, plane.solimp = list(foot.solref), list(foot.solimp)
    for name in (b.hip_joint, b.knee_joint):
        j = spec.joint(name)
        j.actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE
        if settings is not None:
            j.frictionloss = 0.0
            j.damping = np.zeros_like(np.asarray(j.damping, dtype=float))  # a scalar or a polynomial
        spec.add_actuator(name=f"legval_{name}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gear=[1, 0, 0, 0, 0, 0], ctrllimited=mujoco.mjtLimited.mjLIMITED_FALSE,
                          forcelimited=mujoco.mjtLimited.mjLIMITED_FALSE)
    frozen = _freeze_held(spec, model0, b)
    held = [n for n in ref if n not in (b.hip_joint, b.knee_joint) and n not in frozen]
    for name in held:
        eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, name1=name, objtype=mujoco.mjtObj.mjOBJ_JOINT)
        eq.data = [ref[name], 0, 0, 0, 0] + [0.0] * (len(eq.data) - 5)
        if settings is not None:
            eq.solref, eq.solimp = list(settings.solref), list(settings.solimp)
    try:
        model = spec.compile()
    except ValueError as exc:
        raise ModelError(f"the edited MJCF of {b.path!r} does not compile: {exc}") from exc
    data = mujoco.MjData(model)
    for name, q in ref.items():
        if name not in frozen:
            data.qpos[model.jnt_qposadr[model.joint(name).id]] = q
    mujoco.mj_kinematics(model, data)
    hip, knee = model.joint(b.hip_joint).id, model.joint(b.knee_joint).id
    fg = model.geom(foot_name).id
    fb = int(model.geom_bodyid[fg])
    hold = HoldBinding(
        foot_geom=fg, plane_geom=model.geom("legval_plane").id, foot_body=fb,
        ground=model.body("legval_ground").id,
        hip_actuator=model.actuator(f"legval_{b.hip_joint}").id,
        knee_actuator=model.actuator(f"legval_{b.knee_joint}").id,
        hip_dof=int(model.jnt_dofadr[hip]), knee_dof=int(model.jnt_dofadr[knee]),
        hip_qadr=int(model.jnt_qposadr[hip]), knee_qadr=int(model.jnt_qposadr[knee]),
        qpos=data.qpos.copy(), foot_pos=model.geom_pos[fg].copy(),
        down_in_foot_body=data.xmat[fb].reshape(3, 3).T @ np.array([0.0, 0.0, -1.0]),
        plane_z=float(data.xanchor[hip][2] - h))
    # the pre-load moves the foot geom in its body: MuJoCo copies the body's pose to a geom flagged as
    # in the body's frame (geom_sameframe) and would not see geom_pos change
    model.geom_sameframe[fg] = int(mujoco.mjtSameFrame.mjSAMEFRAME_NONE)
    set_penetration(model, hold, 0.0)
    return model, hold


#: name of the sphere geom :func:`site_sphere` adds at a site foot
SITE_SPHERE = "legval_site_foot"


def site_sphere(spec: mujoco.MjSpec, b: LegBinding) -> None:
    """Add to ``spec`` the sphere a site foot is simulated with: radius ``b.leg.foot_radius``, centred
    at the site, on the site's body, massless (``mass=0``: the links' masses and mass centres stay
    the file's, so the binding's leg is the simulated one), out of every collision (:func:`build_hold`
    enables it against the plane).

    Raises:
        ModelError: the foot is not a site, the radius is 0, or the site's body has no name.
    """
    r = b.leg.foot_radius
    if b.foot_kind != "site" or not r > 0:
        raise ModelError(f"foot {b.foot!r} is a site of radius {r:g} m: a point cannot touch a plane in "
                         f"MuJoCo; simulate it as a small sphere (RobotLeg.sphere_foot, or site_radius=)"
                         if b.foot_kind == "site" else f"foot {b.foot!r} is a {b.foot_kind}, not a site")
    base = mujoco.MjModel.from_xml_path(b.path)
    body_name = mujoco.mj_id2name(base, mujoco.mjtObj.mjOBJ_BODY, b.foot_body)
    if body_name is None:
        raise ModelError(f"the body carrying the site foot {b.foot!r} has no name: name it in the MJCF to "
                         f"simulate the foot")
    spec.body(body_name).add_geom(name=SITE_SPHERE, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0.0, 0.0],
                                  pos=list(base.site_pos[b.foot_id]), mass=0.0, contype=0, conaffinity=0)


def _freeze_held(spec: mujoco.MjSpec, model0: mujoco.MjModel, b: LegBinding) -> set[str]:
    """Make rigid, at the reference pose, every body whose joints are all held (neither the hip
    pitch nor the knee, not the trunk): its joints are deleted and its pose in its parent set to
    the one they give at the reference pose. A joint equality would hold them softly (its solref):
    under the contact's load the held joints would yield and move the leg off the theory's rigid
    trunk. A body carrying the hip or the knee as well, or placed in a ``frame``, keeps its held
    joints (held by joint equalities). Returns the names of the joints deleted."""
    data0 = mujoco.MjData(model0)
    data0.qpos[:] = b.qpos_ref
    mujoco.mj_kinematics(model0, data0)
    frozen: set[str] = set()
    leg_joints = {b.hip_joint, b.knee_joint}
    for body in range(1, model0.nbody):
        joints = [j for j in range(model0.njnt) if int(model0.jnt_bodyid[j]) == body]
        names = {_joint(model0, j) for j in joints}
        if not joints or body == b.trunk_id or names & leg_joints:
            continue
        sb = spec.body(_body(model0, body))
        if sb is None or sb.frame is not None or any(mujoco.mj_id2name(model0, mujoco.mjtObj.mjOBJ_JOINT, j)
                                                    is None for j in joints):
            continue
        parent = int(model0.body_parentid[body])
        rot_p = data0.xmat[parent].reshape(3, 3)
        pos = rot_p.T @ (data0.xpos[body] - data0.xpos[parent])
        quat = np.zeros(4)
        conj = np.zeros(4)
        mujoco.mju_negQuat(conj, data0.xquat[parent])
        mujoco.mju_mulQuat(quat, conj, data0.xquat[body])
        for j in [j for j in spec.joints if j.name in names]:
            spec.delete(j)
        sb.pos, sb.quat = list(pos), list(quat)
        sb.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
        frozen |= names
    return frozen


#: mass (kg) of the body carrying the lateral slide (gravity-compensated: it adds no load)
SLIDE_MASS = 0.01


def _lateral_foot(spec: mujoco.MjSpec, model0: mujoco.MjModel, b: LegBinding, foot: mujoco.MjsGeom) -> str:
    """Give the foot a slide along the knee axis, as legval's two-link leg has: a copy of the foot
    geom on a new gravity-compensated body that slides along the hinge axis, the original geom kept
    (its mass stays) but out of contact. In a planar problem no force acts along the slide; it is
    the extra degree of freedom with which noslip enforces stiction (docs/contact-model.md)."""
    g = b.foot_geom
    data0 = mujoco.MjData(model0)
    data0.qpos[:] = b.qpos_ref
    mujoco.mj_kinematics(model0, data0)
    rot_geom = data0.geom_xmat[g].reshape(3, 3)
    axis = rot_geom.T @ data0.xaxis[b.knee_id]  # the knee axis in the geom's frame (a fixed offset)
    parent = spec.body(_body(model0, b.foot_body))
    carrier = parent.add_body(name="legval_foot", pos=list(model0.geom_pos[g]),
                              quat=list(model0.geom_quat[g]), gravcomp=1.0, mass=SLIDE_MASS,
                              explicitinertial=True,
                              inertia=[0.4 * SLIDE_MASS * float(model0.geom_size[g, 0]) ** 2] * 3)
    # an ideal slide, whatever the file's joint defaults (friction loss there would hold the slide)
    carrier.add_joint(name="legval_foot_lateral", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis),
                      frictionloss=0.0, damping=0.0, stiffness=0.0, armature=0.0)
    carrier.add_geom(name="legval_foot_geom", type=mujoco.mjtGeom(int(model0.geom_type[g])),
                     size=list(model0.geom_size[g]), mass=0.0)
    foot.contype, foot.conaffinity = 0, 0
    return "legval_foot_geom"


def set_penetration(model: mujoco.MjModel, hold: HoldBinding, eps: float) -> None:
    """Pre-load the contact by a penetration ε (m), its contact point kept where it was at ε = 0:
    the plane raised by ε/2 (from the next mj_resetData on) and the foot geom moved by ε/2 along
    the plane's −normal (in its body), so that the middle of the overlap is the contact point of the pose."""
    model.body_pos[hold.ground] = [0.0, 0.0, hold.plane_z + eps / 2]  # mocap: read at mj_resetData
    model.geom_pos[hold.foot_geom] = hold.foot_pos + (eps / 2) * hold.down_in_foot_body
