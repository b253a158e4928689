"""Builder of the spatial point-mass biped (Beletsky & Golubitskaya, §5, last paragraph):
``BipedParams -> mujoco.MjModel``.

The canonical MJCF is ``models/biped_3d.xml`` (read its header for the frames). :func:`build` loads
it into a :class:`mujoco.MjSpec` and edits the masses, the body's inertia, H, the leg geometry, the
leg length limits and the contact settings; it never edits XML text.

Frame mapping (paper <-> MuJoCo): paper (X, Y, Z) = world (x, y, z); the torso frame's origin is
the hip O and its z axis points along OC; with the torso turned only about world x,
θ = atan2(−(C − O)_y, (C − O)_z) is the paper's angle. The support foot's lowest point is S.
:func:`leg_joints` / :func:`foot_direction` are the one place that converts between a foot point
relative to O and the universal-joint angles.

The body's inertia about C is diag(Ixx, Iyy, Izz) in the torso frame: Ixx, the lateral inertia,
is the paper's J_C (j = 1 + Ixx/(Mρ²)); Iyy = Izz hold the orientation about the line S→C, which no
hip or leg actuator can reach (docs/contact-model.md, "Spatial biped").
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from legval.models import biped as planar
from legval.models import load_spec
from legval.models.binding import cached, dof_address
from legval.models.biped import qpos_index as qpos_index  # the same joints API for both bipeds
from legval.models.biped import set_legs
from legval.models.contact import ContactSettings
from legval.theory.errors import InvalidParameterError, ModelError

#: Ixx/(Mρ²) used when params.J_C = 0 (MuJoCo needs positive inertia); docs/contact-model.md
#: "Spatial biped" measures its effect
POINT_INERTIA = 1e-6
#: Iyy/(Mρ²) = Izz/(Mρ²) of the body (the inertia that holds its orientation about S→C)
ORIENTATION_INERTIA = 0.1
#: share of each leg's mass at its foot (the rest at the hip O); see :func:`build`
FOOT_MASS_SHARE = 0.5
#: longest leg over the nominal in-place length L0 = |O − (0, d, r)| (the slide's upper limit)
LEG_STRETCH = 1.5
#: shortest leg over L0 (the slide's lower limit; the swing leg retracts a few cm)
LEG_SHRINK = 0.5
#: foot-sphere radius of the spatial biped (m). The sphere is fixed to the shin, so it rolls by r
#: per radian of leg pitch and the contact point S creeps forward by r·Δβ over a stance at speed
#: (measured: −5.5 % of the mean speed at r = 1 cm, 0.5 m/s; docs/contact-model.md "Spatial biped")
SPATIAL_FOOT_RADIUS = 5e-4
#: solimp dmax = dmin of the spatial biped's contact. MuJoCo's constraint dynamics leave out the
#: term J̇q̇: the support foot, a point of a leg pivoting about the moving hip, has a centripetal
#: acceleration ≈ v²H/L² upwards (v the hip's speed relative to the foot, L the leg length),
#: which only the soft contact's leak (1 − dmax)·N/m_foot can hold down. At 0.9999 (the planar
#: biped's) the leak is 1.9 m/s² and the foot floats off at the start of any walk faster than
#: 0.85 m/s (measured J̇q̇ on the normal 2.5 m/s² at 1 m/s, 11.8 at 2.5 m/s); 0.999 holds it to
#: 18.8 m/s², past the legs' length limit (docs/contact-model.md, "Spatial biped")
SPATIAL_DMAX = 0.999
#: the spatial biped's contact settings: the planar biped's chosen ones with the small foot and
#: :data:`SPATIAL_DMAX`
SPATIAL_CONTACT = ContactSettings(name="spatial", foot_radius=SPATIAL_FOOT_RADIUS,
                                  solimp=(SPATIAL_DMAX, SPATIAL_DMAX, 5e-4, 0.5, 2.0))

#: joint names in qpos order after the freejoint "root" (7 qpos, 6 dof)
LEG_JOINTS = ("hip1_x", "hip1_y", "knee1", "hip2_x", "hip2_y", "knee2")
#: actuator names in ctrl order
ACTUATORS = ("hip1_x", "hip1_y", "knee1", "hip2_x", "hip2_y", "knee2")


def nominal_leg_length(params: Any, foot_radius: float = SPATIAL_FOOT_RADIUS) -> float:
    """L0 = |O − (0, d, r)|: hip to foot-sphere centre with the foot just touching (0, d, 0) (m); the
    planar biped's formula (:func:`legval.models.biped.nominal_leg_length`) with the spatial foot."""
    return planar.nominal_leg_length(params, foot_radius)


def leg_length_limits(params: Any, foot_radius: float = SPATIAL_FOOT_RADIUS) -> tuple[float, float]:
    """(shortest, longest) hip-to-foot-centre length of a leg (m): LEG_SHRINK·L0, LEG_STRETCH·L0."""
    length = nominal_leg_length(params, foot_radius)
    return LEG_SHRINK * length, LEG_STRETCH * length


def body_inertia(params: Any, orientation_inertia: float | None = None) -> tuple[float, float, float]:
    """The body's principal inertia about C in the torso frame (Ixx, Iyy, Izz) (kg·m²).

    Ixx = J_C, or POINT_INERTIA·Mρ² when J_C = 0; Iyy = Izz = max(ORIENTATION_INERTIA·Mρ², Ixx)
    (``orientation_inertia`` overrides the factor). Iyy = Izz ≥ Ixx keeps MuJoCo's triangle
    inequality."""
    m_rho2 = params.M * params.rho**2
    ixx = params.J_C if params.J_C > 0 else POINT_INERTIA * m_rho2
    factor = ORIENTATION_INERTIA if orientation_inertia is None else orientation_inertia
    if not (isinstance(factor, int | float) and math.isfinite(factor) and factor > 0):
        raise InvalidParameterError(f"orientation_inertia must be a positive number; got {factor!r}")
    iyy = max(factor * m_rho2, ixx)
    return ixx, iyy, iyy


def _check(params: Any, foot_radius: float) -> None:
    for name in ("M", "rho", "H", "g", "leg_mass_kg", "mu", "d"):
        value = getattr(params, name)
        if not (np.isfinite(value) and value > 0):
            raise InvalidParameterError(
                f"the spatial biped requires {name} > 0 (finite; massless legs are the theory's "
                f"limit, not a model); got {name}={value!r}")
    if params.H <= 2 * foot_radius:
        raise ModelError(f"hip height H={params.H} m must exceed the foot diameter {2 * foot_radius} m")


def build_spec(params: Any, contact: ContactSettings | None = None, *,
               orientation_inertia: float | None = None, foot_share: float | None = None) -> mujoco.MjSpec:
    """The edited :class:`mujoco.MjSpec` of the spatial biped for ``params`` (see :func:`build`)."""
    contact = SPATIAL_CONTACT if contact is None else contact
    foot_radius = contact.foot_radius
    _check(params, foot_radius)
    spec = load_spec("biped_3d.xml")
    contact.apply(spec)
    spec.option.gravity = (0.0, 0.0, -params.g)

    torso = spec.body("torso")
    torso.pos = (0.0, 0.0, params.H)
    torso.mass = params.M
    torso.ipos = (0.0, 0.0, params.rho)
    torso.inertia = body_inertia(params, orientation_inertia)
    spec.site("C").pos = (0.0, 0.0, params.rho)
    spec.geom("body_mass").pos = (0.0, 0.0, params.rho)
    spec.geom("body_mass").size = (0.125 * params.rho, 0.0, 0.0)
    spec.geom("rod").fromto = (0.0, 0.0, 0.0, 0.0, 0.0, params.rho)
    spec.site("S_nominal").pos = (0.0, params.d, 0.0)

    length = nominal_leg_length(params, foot_radius)
    lo, hi = leg_length_limits(params, foot_radius)
    share = FOOT_MASS_SHARE if foot_share is None else foot_share
    if not (isinstance(share, int | float) and not isinstance(share, bool) and 0 < share < 1):
        raise InvalidParameterError(f"foot_share must be a number in (0, 1); got foot_share={share!r}")
    set_legs(spec, params, length, contact, foot_share=share)  # weightless legs, small inertia stays
    for k in (1, 2):
        spec.joint(f"knee{k}").range = (lo - length, hi - length)
    a = math.atan2(params.d, params.H - foot_radius)
    spec.key("stand").qpos = [0.0, 0.0, params.H, 1.0, 0.0, 0.0, 0.0, a, 0.0, 0.0, -a, 0.0, -0.03]
    return spec


def build(params: Any, contact: ContactSettings | None = None, *,
          orientation_inertia: float | None = None, foot_share: float | None = None) -> mujoco.MjModel:
    """Compile the spatial biped for ``params``.

    Args:
        params: a :class:`legval.theory.standing.BipedParams` (SI): body mass M (kg), CoM distance ρ
            from the hip O (m), lateral central inertia J_C (kg·m², 0 for the paper's point mass),
            the in-place support shift d (m), hip height H (m), g (m/s²), leg_mass_kg (kg per leg),
            friction coefficient mu (-).
        contact: contact/integration settings (default :data:`SPATIAL_CONTACT`: the planar biped's
            chosen ones with a 0.5 mm foot); ``contact.foot_radius`` is the foot-sphere radius r
            (m), whose lowest point is the paper's S.
        orientation_inertia: Iyy/(Mρ²) = Izz/(Mρ²) of the body (default ORIENTATION_INERTIA).

    Returns:
        The compiled model; autoreset on NaN disabled; legs weightless (gravcomp 1); the slides
        limited to the leg length limits :func:`leg_length_limits`.

    Raises:
        InvalidParameterError: a mass, length or mu that is not positive (d = 0 included: the
            walk needs a support shift).
        ModelError: H too small for the foot.
    """
    return build_spec(params, contact, orientation_inertia=orientation_inertia,
                      foot_share=foot_share).compile()


def foot_direction(a: float, b: float) -> np.ndarray:
    """Unit vector from O to the foot centre in the torso frame for hinge angles (a, b):
    Rx(a) Ry(b) (0, 0, −1) = (−sin b, cos b sin a, −cos b cos a)."""
    return np.array([-math.sin(b), math.cos(b) * math.sin(a), -math.cos(b) * math.cos(a)])


def leg_joints(v_torso: np.ndarray, leg_length0: float) -> tuple[float, float, float]:
    """(a, b, s): hinge angles (rad) and slide extension (m) that put the foot centre at
    ``v_torso`` (m, relative to O in the torso frame); inverse of :func:`foot_direction`."""
    v = np.asarray(v_torso, float)
    length = float(np.linalg.norm(v))
    if not length > 0:
        raise ModelError("the foot centre cannot be at the hip point O")
    b = math.asin(max(-1.0, min(1.0, -v[0] / length)))
    a = math.atan2(v[1], -v[2])
    return a, b, length - leg_length0


def dof_index(model: mujoco.MjModel, joint: str) -> int:
    """qvel/dof address of a named joint (the first dof of the freejoint "root")."""
    return dof_address(model, joint)


@dataclass(frozen=True)
class Biped3DBinding:
    """The ids of the spatial biped's model (:func:`build`), looked up once (:func:`bind`).

    Attributes:
        torso: the torso's body id (its free joint "root" holds qpos[0:7], qvel[0:6]).
        c_site: the site at the mass centre C.
        leg_qpos, leg_dofs, leg_actuators: {leg 1 or 2: (hip_x, hip_y, knee) qpos addresses, dof
            addresses, actuator ids}.
        knee_joint: {leg: the knee slide's joint id}.
        foot_geom, foot_site, shin_body: {leg: the foot sphere's geom, the site at its centre, the
            shin's body}.
    """

    torso: int
    c_site: int
    leg_qpos: Mapping[int, tuple[int, int, int]]
    leg_dofs: Mapping[int, tuple[int, int, int]]
    leg_actuators: Mapping[int, tuple[int, int, int]]
    knee_joint: Mapping[int, int]
    foot_geom: Mapping[int, int]
    foot_site: Mapping[int, int]
    shin_body: Mapping[int, int]


def _bind(model: mujoco.MjModel) -> Biped3DBinding:
    names = {k: (f"hip{k}_x", f"hip{k}_y", f"knee{k}") for k in (1, 2)}
    return Biped3DBinding(
        torso=model.body("torso").id, c_site=model.site("C").id,
        leg_qpos={k: tuple(qpos_index(model, n) for n in v) for k, v in names.items()},
        leg_dofs={k: tuple(dof_index(model, n) for n in v) for k, v in names.items()},
        leg_actuators={k: tuple(model.actuator(n).id for n in v) for k, v in names.items()},
        knee_joint={k: model.joint(f"knee{k}").id for k in (1, 2)},
        foot_geom={k: model.geom(f"foot{k}").id for k in (1, 2)},
        foot_site={k: model.site(f"foot{k}").id for k in (1, 2)},
        shin_body={k: model.body(f"shin{k}").id for k in (1, 2)})


def bind(model: mujoco.MjModel) -> Biped3DBinding:
    """The spatial biped's :class:`Biped3DBinding` (made once per model)."""
    return cached(model, _bind)
