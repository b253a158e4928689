"""MuJoCo model of the two-link leg of Bolotnik & Kumakshev (1997), built from LegParams.

:func:`build` loads the canonical ``two_link_leg.xml`` into a :class:`mujoco.MjSpec`, edits it for
the given :class:`~legval.theory.static_force.LegParams`, foot position x and knee bend γ, and compiles
it. The static body ``plane_frame`` is the paper's frame O1xy rotated by δ about the hinge axis,
so ``qpos[0:2] = (q1, q2)`` (§1, counter-clockwise positive) and gravity stays vertical.

Masses. MuJoCo bodies with joints need positive mass, so

- a massless leg (``params.massless``: m1 = m2 = 0 or g = 0) runs with gravity off and links of
  :data:`DYNAMIC_MASS` kg (G1 = G2 = 0 exactly; the masses only set the dynamics);
- a heavy leg with one massless link gives that link :data:`DYNAMIC_MASS` kg and
  ``gravcomp = 1`` (MuJoCo cancels its weight exactly), the other link has its real mass;
- the foot body (:data:`FOOT_MASS` kg) is always gravity-compensated.

Link inertias: each link is a uniform rod of its length about its centre of mass (the paper's
a_i, b_i place the centre of mass; inertia does not enter the statics).

The foot is a sphere of radius r whose centre is put at P + (r − ε/2)·n in link 2's frame (n:
the plane normal, the paper's +y) and the plane at y = −h + ε/2, so that at the static start the
sphere penetrates the plane by ε and MuJoCo's contact point (the middle of the penetration) is
exactly the paper's P. :func:`set_penetration` changes ε at run time (the contact pre-load).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from legval.models import load_spec
from legval.models.binding import cached
from legval.models.contact import ContactSettings, settings_from_spec
from legval.theory.errors import InvalidParameterError, ModelError
from legval.theory.static_force import LegParams, inverse_kinematics, knee_position
from legval.theory.static_stability import LegInertia

#: mass (kg) given to a massless link so that MuJoCo can integrate it (gravity off or gravcomp)
DYNAMIC_MASS = 0.5
#: mass (kg) of the gravity-compensated foot body carrying the lateral slide
FOOT_MASS = 0.05

def _chosen() -> ContactSettings:
    spec = load_spec("two_link_leg.xml")
    return settings_from_spec(spec, "chosen", "foot", True, float(spec.geom("foot").size[0]))


#: the settings of the canonical MJCF (chosen in docs/contact-model.md)
CHOSEN = _chosen()
#: MuJoCo's own defaults (a fresh MjSpec), with the same foot and no lateral slide
DEFAULT = settings_from_spec(mujoco.MjSpec(), "default", None, False, CHOSEN.foot_radius)
#: named presets for ``settings=`` arguments
SETTINGS = {"chosen": CHOSEN, "default": DEFAULT}


def resolve_settings(settings: ContactSettings | str) -> ContactSettings:
    """A :class:`ContactSettings` from itself or a preset name (``"chosen"``, ``"default"``)."""
    if isinstance(settings, ContactSettings):
        return settings
    if settings not in SETTINGS:
        raise InvalidParameterError(f"settings must be a ContactSettings or one of {sorted(SETTINGS)}; "
                                    f"got {settings!r}")
    return SETTINGS[settings]


@dataclass(frozen=True)
class StaticPose:
    """The static start of :func:`build`: the IK configuration and the foot-sphere geometry.

    Attributes:
        x, gamma: foot position (m) and knee bend. q1, q2: joint angles (rad), eq. (1.22).
        knee_y: y of the knee O2 in O1xy (m), > −h.
        normal_link2: the plane normal (paper's +y) in link 2's (x'', y'') axes, shape (2,).
    """

    x: float
    gamma: int
    q1: float
    q2: float
    knee_y: float
    normal_link2: tuple[float, float]


def static_pose(params: LegParams, x: float, gamma: int) -> StaticPose:
    """Validate the pose of the foot at (x, −h) and return it.

    Raises:
        UnreachableFootError, SingularConfigurationError: from (1.22)–(1.24).
        ModelError: the knee O2 is not strictly above the plane (link 1 would cross Π; the
            paper's (4.3) l1 < h rules this out for every x).
    """
    if not (isinstance(x, int | float | np.floating | np.integer) and math.isfinite(x)):
        raise InvalidParameterError(f"foot position x must be a finite number (m); got {x!r}")
    c = inverse_kinematics(params, float(x), gamma)
    q1, q2 = float(c.q1), float(c.q2)
    knee_y = float(knee_position(params, q1)[1])
    if knee_y <= -params.h:
        raise ModelError(
            f"the knee O2 is at y = {knee_y:.6g} m, not above the plane y = -h = {-params.h} m, so link 1 "
            f"would cross the plane (the paper's (4.3) requires l1 < h); got x={x} m, gamma={gamma}, "
            f"l1={params.l1} m, h={params.h} m")
    q12 = q1 + q2
    # paper's +y in link 2's axes: x'' = (sin q12, −cos q12), y'' = (cos q12, sin q12)
    return StaticPose(x=float(x), gamma=int(gamma), q1=q1, q2=q2, knee_y=knee_y,
                      normal_link2=(-math.cos(q12), math.sin(q12)))


def _paper_to_body(a: float, b: float) -> list[float]:
    """Link-frame coordinates (a along x', b along y') to MuJoCo body coordinates (m)."""
    return [0.0, b, -a]


def _rod_inertia(mass: float, length: float) -> list[float]:
    """Diagonal inertia (kg·m²) of a uniform rod along the body's z about its centre of mass."""
    i = mass * length**2 / 12
    return [i, i, mass * length**2 * 1e-4]


def _set_link(body: mujoco.MjsBody, mass: float, length: float, com: tuple[float, float],
              gravcomp: float) -> None:
    body.explicitinertial = True
    body.mass = mass
    body.ipos = _paper_to_body(*com)
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    body.inertia = _rod_inertia(mass, length)
    body.gravcomp = gravcomp


def _link_mass(params: LegParams, m: float) -> tuple[float, float]:
    """(MuJoCo mass kg, gravcomp) of a link whose paper mass is m."""
    if params.massless:
        return (m if m > 0 else DYNAMIC_MASS), 0.0  # gravity is off
    return (m, 0.0) if m > 0 else (DYNAMIC_MASS, 1.0)


def _apply_settings(spec: mujoco.MjSpec, s: ContactSettings) -> None:
    s.apply(spec)
    opt = spec.option
    # NaN must stay visible (SimulationDivergedError), not be hidden by MuJoCo's auto-reset
    opt.disableflags = opt.disableflags | mujoco.mjtDisableBit.mjDSBL_AUTORESET
    for name in ("plane", "foot"):
        spec.geom(name).solref = list(s.solref)
        spec.geom(name).solimp = list(s.solimp)


def build(params: LegParams, x: float, gamma: int,
          settings: ContactSettings | str = "chosen") -> mujoco.MjModel:
    """Compile the two-link leg with its foot at (x, −h) of the plane inclined at δ.

    Args:
        params: the leg (lengths, centres of mass, masses, g, δ, μ, h; SI units).
        x: foot position along the plane (m). gamma: knee bend ±1 (1.22).
        settings: contact settings or a preset name (``"chosen"``, the canonical MJCF; ``"default"``).

    Returns:
        The compiled model; its keyframe ``static_start`` holds the IK pose, and the contact is
        just touching (ε = 0) until :func:`set_penetration` pre-loads it.

    Raises:
        UnreachableFootError, SingularConfigurationError, ModelError: see :func:`static_pose`.
    """
    s = resolve_settings(settings)
    pose = static_pose(params, x, gamma)
    if s.foot_radius >= 0.5 * params.l2:
        raise ModelError(f"foot radius {s.foot_radius} m must be < l2/2 = {params.l2 / 2} m")
    spec = load_spec("two_link_leg.xml")
    _apply_settings(spec, s)
    d = params.delta
    spec.body("plane_frame").quat = [math.cos(d / 2), math.sin(d / 2), 0.0, 0.0]
    spec.option.gravity = [0.0, 0.0, 0.0 if params.massless else -params.g]

    _set_link(spec.body("link1"), *_mass_gravcomp(params, params.m1, params.l1, (params.a1, params.b1)))
    _set_link(spec.body("link2"), *_mass_gravcomp(params, params.m2, params.l2, (params.a2, params.b2)))
    spec.geom("link1_rod").fromto = [0, 0, 0, 0, 0, -params.l1]
    spec.geom("link2_rod").fromto = [0, 0, 0, 0, 0, -params.l2]
    spec.body("link2").pos = [0.0, 0.0, -params.l1]
    spec.site("P").pos = [0.0, 0.0, -params.l2]

    foot = spec.body("foot")
    foot.mass = FOOT_MASS
    foot.inertia = [0.4 * FOOT_MASS * s.foot_radius**2] * 3  # solid sphere, kg·m²
    foot.gravcomp = 1.0
    spec.geom("foot").size = [s.foot_radius, 0, 0]
    for name in ("plane", "foot"):
        spec.geom(name).friction = [params.mu, 0.0, 0.0]
    if not s.lateral_slide:
        spec.delete(spec.joint("foot_lateral"))
    key = spec.key("static_start")
    key.qpos = [pose.q1, pose.q2] + ([0.0] if s.lateral_slide else [])
    model = spec.compile()
    set_penetration(model, params, pose, 0.0, s.foot_radius)
    return model


def leg_inertia(model: mujoco.MjModel) -> LegInertia:
    """The mass distribution of a compiled leg (from :func:`build`) as the theory's
    :class:`~legval.theory.static_stability.LegInertia`: the links' masses, centres of mass (a, b) in
    the paper's link frames and moments of inertia about the hinge axis, and the foot body's mass and
    inertia at the sphere's centre — read from ``model`` itself, so that a prediction from it uses
    the dynamics MuJoCo integrates."""
    if not isinstance(model, mujoco.MjModel):
        raise ModelError(f"model must be a compiled mujoco.MjModel of the leg; got {type(model).__name__}")
    ids = {}
    for name in ("link1", "link2", "foot"):
        ids[name] = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        if ids[name] < 0:
            raise ModelError(f"model has no body {name!r}: it is not the two-link leg of build()")
    mass, ipos, inertia = model.body_mass, model.body_ipos, model.body_inertia

    def com(name: str) -> tuple[float, float]:  # inverse of _paper_to_body: [0, b, −a]
        return (-float(ipos[ids[name]][2]), float(ipos[ids[name]][1]))

    def about_hinge(name: str) -> float:  # the hinge axis is the body x; inertia is in the principal frame
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, model.body_iquat[ids[name]])
        axis = rot.reshape(3, 3).T @ np.array([1.0, 0.0, 0.0])
        return float(inertia[ids[name]] @ axis**2)

    return LegInertia(m1=float(mass[ids["link1"]]), com1=com("link1"), I1=about_hinge("link1"),
                      m2=float(mass[ids["link2"]]), com2=com("link2"), I2=about_hinge("link2"),
                      foot_mass=float(mass[ids["foot"]]), foot_inertia=about_hinge("foot"))


def _mass_gravcomp(params: LegParams, m: float, length: float,
                   com: tuple[float, float]) -> tuple[float, float, tuple[float, float], float]:
    mass, gravcomp = _link_mass(params, m)
    return mass, length, com, gravcomp


def set_penetration(model: mujoco.MjModel, params: LegParams, pose: StaticPose, eps: float,
                    radius: float | None = None) -> None:
    """Pre-load the contact: penetration ε (m) at the static start, contact point kept at P.

    The plane moves to y = −h + ε/2 and the sphere centre to P + (r − ε/2)·n, so the sphere
    penetrates by ε and the contact point (middle of the overlap) is P exactly.
    """
    r = float(model.geom_size[model.geom("foot").id, 0]) if radius is None else radius
    plane = model.geom("plane").id
    model.geom_pos[plane] = [0.0, 0.0, -params.h + eps / 2]
    nx, ny = pose.normal_link2
    lever = r - eps / 2
    # centre in link 2's axes: P + lever·n = (l2 + lever·nx, lever·ny) along (x'', y'')
    model.body_pos[model.body("foot").id] = _paper_to_body(params.l2 + lever * nx, lever * ny)


@dataclass(frozen=True)
class StaticLegBinding:
    """The ids of the two-link leg's model (:func:`build`), looked up once (:func:`bind`).

    Attributes:
        hip_motor, knee_motor: actuator ids (motors of gear 1: ctrl is the torque, N·m).
        foot_geom, plane_geom: the foot sphere's and the plane's geom ids.
        foot_body: the foot's body id (its frame's origin is the sphere's centre).
        plane_frame: the body whose y, z axes are the paper's x, y (origin O1, the hip axis).
    """

    hip_motor: int
    knee_motor: int
    foot_geom: int
    plane_geom: int
    foot_body: int
    plane_frame: int


def _bind(model: mujoco.MjModel) -> StaticLegBinding:
    return StaticLegBinding(hip_motor=model.actuator("hip_motor").id,
                            knee_motor=model.actuator("knee_motor").id,
                            foot_geom=model.geom("foot").id, plane_geom=model.geom("plane").id,
                            foot_body=model.body("foot").id, plane_frame=model.body("plane_frame").id)


def bind(model: mujoco.MjModel) -> StaticLegBinding:
    """The leg model's :class:`StaticLegBinding` (made once per model)."""
    return cached(model, _bind)
