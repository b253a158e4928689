"""Builder of the biped of Beletsky & Golubitskaya: ``BipedParams -> mujoco.MjModel``.

The canonical MJCF is ``models/biped.xml`` (read its header for the frames). :func:`build` loads
it into a :class:`mujoco.MjSpec` and edits masses, inertia, the hip height H, the leg geometry
and the contact settings; it never edits XML text.

Frame mapping (paper <-> MuJoCo, one-to-one): paper (X, Y, Z) = world (x, y, z); paper theta =
qpos of the hinge ``theta`` (about +x); O = (qpos body_y, H + qpos body_z); leg k's absolute
angle phi_k = theta + alpha_k and its foot-sphere centre is O + (L0 + s_k)(sin phi_k, -cos phi_k).
:func:`leg_joint_state` / :func:`leg_absolute` are the one place that converts between
(O, foot point) and the joint coordinates.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from legval.models import load_spec
from legval.models.binding import cached, qpos_address
from legval.models.contact import ContactSettings
from legval.theory.errors import InvalidParameterError, ModelError

#: radius of the foot spheres (m) of the chosen settings; the contact point (the sphere's lowest
#: point) is the paper's S
FOOT_RADIUS = ContactSettings().foot_radius
#: semi-axes of the body's see-through visual ellipsoid per unit rho (the MJCF's 0.1 0.15 0.25 m at
#: rho = 0.4 m); it has no mass or contact
TORSO_SHAPE_PER_RHO = (0.25, 0.375, 0.625)
#: radius (m) of the small spheres that carry each half of a leg's mass (for their inertia)
_MASS_SPHERE_RADIUS = 0.01

#: MuJoCo's mjMINVAL: moving bodies need mass and inertia above it (kg, kg·m²)
MJ_MINVAL = 1e-15
#: the lightest legs the model represents, as leg_mass/M: the mass matrix then spans at most 1e6,
#: which leaves ~10 significant digits of the legs' accelerations in double precision; the
#: experiments use 1e-4 to 1e-1 (MuJoCo itself refuses a leg mass below ~5e-11 kg)
MIN_LEG_MASS_RATIO = 1e-6

#: qpos / dof addresses of the joints (the model's joint order is fixed by biped.xml)
JOINTS = ("body_y", "body_z", "theta", "hip1", "knee1", "hip2", "knee2")
#: actuator names in ctrl order
ACTUATORS = ("hip1", "hip2", "knee1", "knee2")


def nominal_leg_length(params: Any, foot_radius: float = FOOT_RADIUS) -> float:
    """L0 = |O - (d, r)|: hip point to foot-sphere centre when the foot just touches S (m)."""
    return math.hypot(params.d, params.H - foot_radius)


def _check(params: Any, foot_radius: float) -> None:
    if not (np.isfinite(params.d) and params.d >= 0):
        raise InvalidParameterError(f"biped model requires d >= 0 (1.1); got d={params.d!r}")
    for name in ("M", "rho", "H", "g", "leg_mass_kg", "mu"):
        value = getattr(params, name)
        if not (np.isfinite(value) and value > 0):
            raise InvalidParameterError(
                f"biped model requires {name} > 0 (finite; massless legs are the theory's limit, "
                f"not a model); got {name}={value!r}")
    ratio = params.leg_mass_kg / params.M
    half_inertia = 0.4 * 0.5 * params.leg_mass_kg * _MASS_SPHERE_RADIUS ** 2
    if not (ratio >= MIN_LEG_MASS_RATIO and half_inertia > MJ_MINVAL):
        raise InvalidParameterError(
            f"biped model requires leg_mass/M >= {MIN_LEG_MASS_RATIO:g} and each leg's half-mass inertia "
            f"0.4 (leg_mass/2) ({_MASS_SPHERE_RADIUS} m)^2 > {MJ_MINVAL:g} kg m^2 (MuJoCo's smallest); got "
            f"leg_mass={params.leg_mass_kg!r} kg, M={params.M!r} kg (ratio {ratio:.3g})")
    if not params.J_C > 0:
        raise ModelError(
            f"biped model requires J_C > 0, i.e. j > 1 in (1.1) (MuJoCo needs positive inertia); "
            f"got J_C={params.J_C!r}")
    if params.H <= 2 * foot_radius:
        raise ModelError(f"hip height H={params.H} m must exceed the foot diameter {2 * foot_radius} m")


def set_point_mass(body: Any, mass: float, pos: tuple[float, float, float]) -> None:
    """Give the spec body ``mass`` (kg) at ``pos`` (m, body frame) with the inertia of a small solid
    sphere (radius 0.01 m, kg·m²): a point mass MuJoCo accepts."""
    inertia = 0.4 * mass * _MASS_SPHERE_RADIUS ** 2  # solid sphere, kg*m^2
    body.mass = mass
    body.ipos = pos
    body.inertia = (inertia, inertia, inertia)


def set_legs(spec: mujoco.MjSpec, params: Any, length: float, contact: ContactSettings, *,
             foot_share: float = 0.5, gravcomp: float = 1.0) -> None:
    """Edit both legs of ``spec`` in place (planar and spatial biped, same names): the leg mass
    ``params.leg_mass_kg`` (kg) split as point masses, ``1 − foot_share`` at the hip and
    ``foot_share`` at the foot, a nominal ``length`` (m, hip to foot centre), MuJoCo's gravity
    compensation ``gravcomp`` on the leg bodies (1: weightless legs, inertia stays), and the friction
    μ and contact settings of the floor and both feet."""
    foot_radius = contact.foot_radius
    for k in (1, 2):
        set_point_mass(spec.body(f"leg{k}"), (1.0 - foot_share) * params.leg_mass_kg, (0.0, 0.0, 0.0))
        set_point_mass(spec.body(f"shin{k}"), foot_share * params.leg_mass_kg, (0.0, 0.0, -length))
        for body in (f"leg{k}", f"shin{k}"):
            spec.body(body).gravcomp = gravcomp
        spec.geom(f"thigh{k}").fromto = (0.0, 0.0, 0.0, 0.0, 0.0, -0.5 * length)
        spec.geom(f"shank{k}").fromto = (0.0, 0.0, -0.4 * length, 0.0, 0.0, -length)
        spec.site(f"foot{k}").pos = (0.0, 0.0, -length)
        foot = spec.geom(f"foot{k}")
        foot.pos = (0.0, 0.0, -length)
        foot.size = (foot_radius, 0.0, 0.0)
    for name in ("floor", "foot1", "foot2"):
        geom = spec.geom(name)
        geom.friction = (params.mu, 0.0, 0.0)
        geom.solref = contact.solref
        geom.solimp = contact.solimp


def build_spec(params: Any, contact: ContactSettings | None = None,
               leg_weight: bool = False) -> mujoco.MjSpec:
    """The edited :class:`mujoco.MjSpec` of the biped for ``params`` (see :func:`build`)."""
    contact = ContactSettings() if contact is None else contact
    foot_radius = contact.foot_radius
    _check(params, foot_radius)
    spec = load_spec("biped.xml")
    contact.apply(spec)
    spec.option.gravity = (0.0, 0.0, -params.g)

    torso = spec.body("torso")
    torso.pos = (0.0, 0.0, params.H)
    torso.mass = params.M
    torso.ipos = (0.0, 0.0, params.rho)
    torso.inertia = (params.J_C, params.J_C, params.J_C)
    spec.site("C").pos = (0.0, 0.0, params.rho)
    shape = spec.geom("torso_shape")   # visual only: the MJCF's proportions, scaled with rho
    shape.pos = (0.0, 0.0, params.rho)
    shape.size = tuple(k * params.rho for k in TORSO_SHAPE_PER_RHO)
    spec.geom("torso_strut").fromto = (0.0, 0.0, 0.0, 0.0, 0.0, params.rho)
    spec.site("S_nominal").pos = (0.0, params.d, 0.0)

    length = nominal_leg_length(params, foot_radius)
    # gravcomp 1: the legs' weight is cancelled (the theory's weightless legs), inertia stays
    set_legs(spec, params, length, contact, gravcomp=0.0 if leg_weight else 1.0)
    phi = math.atan2(params.d, params.H - foot_radius)
    theta = -3.0
    spec.key("stand").qpos = [0.0, 0.0, theta, phi - theta, 0.0, -phi - theta, -0.03]
    return spec


def build(params: Any, contact: ContactSettings | None = None, leg_weight: bool = False) -> mujoco.MjModel:
    """Compile the biped for ``params``.

    Args:
        params: a :class:`legval.theory.standing.BipedParams` (SI): body mass M (kg), CoM distance rho
            from the hip O (m), central inertia J_C (kg*m^2), support offset d (m), hip height H
            (m), g (m/s^2), leg_mass_kg (kg per leg), friction coefficient mu (-).
        contact: the contact/integration settings (default: the chosen ones, see
            docs/contact-model.md, "Biped"); ``contact.foot_radius`` is the foot-sphere radius r
            (m), whose lowest point is the paper's S.
        leg_weight: False (default): the legs' weight is cancelled by MuJoCo's gravity
            compensation (``gravcomp = 1``), so they are weightless as in the theory and only
            their small inertia remains; True: the legs have weight (a real leg-mass effect:
            their weight at O adds a torque d·m·g on the body through the support leg).

    Returns:
        The compiled model; autoreset on NaN is disabled (a divergence stays visible).

    Raises:
        InvalidParameterError: a mass, length, inertia or mu that is not positive.
        ModelError: H too small for the foot.
    """
    return build_spec(params, contact, leg_weight).compile()


def qpos_index(model: mujoco.MjModel, joint: str) -> int:
    """qpos address of a named joint (all joints of the biped are 1-DOF)."""
    return qpos_address(model, joint)


@dataclass(frozen=True)
class BipedBinding:
    """The ids of the planar biped's model (:func:`build`), looked up once (:func:`bind`).

    Attributes:
        qpos, dof: {joint of :data:`JOINTS`: its qpos / dof address}.
        actuator: {actuator of :data:`ACTUATORS`: its id} (motors of gear 1).
        foot_geom, foot_site, leg_body, shin_body: {leg 1 or 2: the foot sphere's geom, the site at
            its centre, the leg's (hip) body, the shin's body}.
    """

    qpos: Mapping[str, int]
    dof: Mapping[str, int]
    actuator: Mapping[str, int]
    foot_geom: Mapping[int, int]
    foot_site: Mapping[int, int]
    leg_body: Mapping[int, int]
    shin_body: Mapping[int, int]


def _bind(model: mujoco.MjModel) -> BipedBinding:
    joints = {name: model.joint(name).id for name in JOINTS}
    return BipedBinding(qpos={n: int(model.jnt_qposadr[j]) for n, j in joints.items()},
                        dof={n: int(model.jnt_dofadr[j]) for n, j in joints.items()},
                        actuator={n: model.actuator(n).id for n in ACTUATORS},
                        foot_geom={k: model.geom(f"foot{k}").id for k in (1, 2)},
                        foot_site={k: model.site(f"foot{k}").id for k in (1, 2)},
                        leg_body={k: model.body(f"leg{k}").id for k in (1, 2)},
                        shin_body={k: model.body(f"shin{k}").id for k in (1, 2)})


def bind(model: mujoco.MjModel) -> BipedBinding:
    """The planar biped's :class:`BipedBinding` (made once per model)."""
    return cached(model, _bind)


def leg_joint_state(theta: float, omega: float, hip: np.ndarray, foot_center: np.ndarray,
                    leg_length0: float) -> tuple[float, float, float, float]:
    """Joint coordinates of a leg whose foot-sphere centre is fixed while O is at rest.

    Args:
        theta: body angle (rad, paper's convention).
        omega: body angular rate dtheta/dt (rad/s).
        hip: O = (Y, Z) (m), shape (2,).
        foot_center: foot-sphere centre (Y, Z) (m), shape (2,).
        leg_length0: the model's nominal leg length L0 (m).

    Returns:
        (alpha, s, alpha_dot, s_dot): hinge angle relative to the body (rad), slide extension (m)
        and their rates (rad/s, m/s) that keep the foot and O still while theta turns at omega.
    """
    dy, dz = np.asarray(foot_center, float) - np.asarray(hip, float)
    phi = math.atan2(dy, -dz)  # absolute leg angle: direction (sin phi, -cos phi)
    return phi - theta, math.hypot(dy, dz) - leg_length0, -omega, 0.0


def leg_absolute(theta: np.ndarray, alpha: np.ndarray, s: np.ndarray,
                 leg_length0: float) -> tuple[np.ndarray, np.ndarray]:
    """Absolute leg angle phi = theta + alpha (rad) and length L0 + s (m), vectorized."""
    return np.asarray(theta) + np.asarray(alpha), leg_length0 + np.asarray(s)
