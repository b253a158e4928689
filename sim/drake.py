"""Static runs of the two-link leg in Drake, judged by the same rules as the MuJoCo runs.

A second engine for the stick/slip verdict of :mod:`legval.sim.static`: the leg is a discrete
``MultibodyPlant`` (two revolute joints about the hinge axis, a sphere foot on link 2, a
half-space ground), the torques M1, M2 act through the actuation input port from t = 0, the
incline is gravity tilted by δ in the paper's frame. The verdict uses the constants and the torque
path of :mod:`legval.sim.static` (:data:`~legval.sim.static.SETTLE_TIME`,
:data:`~legval.sim.static.HOLD_TIME`, :data:`~legval.sim.static.STICK_SPEED`,
:data:`~legval.sim.static.STICK_DISPLACEMENT`, :func:`~legval.sim.static.torques_on_path`), and the
threshold is bisected by :func:`legval.sim.static.find_threshold` itself with this module's run.

Frames: Drake's world is the paper's frame O1xy as :mod:`legval.models.leg` lays it out: world x
is the hinge axis, world y the paper's x (along the plane), world z the paper's y (from the plane
towards O1); gravity is g·(0, −sin δ, −cos δ), so the joint angles are the paper's q1, q2.

Masses as :mod:`legval.models.leg` has them: a massless leg runs with gravity off and links of
:data:`~legval.models.leg.DYNAMIC_MASS`; a massless link of a heavy leg gets that mass and a
constant upward force m·g at its centre of mass (Drake has no per-body gravity compensation, and
a constant world force at a body point is exactly that compensation).

Pre-load: as for MuJoCo, the plane is put at y = −h + ε/2 and the sphere centre at
P + (r − ε/2)·n, so the overlap is ε and its middle is P; ε is solved so that the first step's
contact normal force equals the rigid N of (1.20). Drake (``pydrake``) is an optional extra
(``pip install 'legval[drake]'``) imported only inside this module's functions.

A robot's own leg (:class:`legval.sim.robot_leg.RobotLeg`): :func:`simulate_robot_leg` and
:func:`robot_leg_threshold` run the hold of :meth:`RobotLeg.simulate_torques` on the robot's MJCF
as Drake's MJCF parser reads it (:class:`_RobotPlant`), checked against MuJoCo's model of the same
file first; a file Drake reads differently (a site foot, a ``<frame>`` it ignores) is a
:class:`DrakeModelError` naming the element and the reason (docs/robot-leg.md, "On Drake").

Contact forces: ``PointPairContactInfo.contact_force`` is the force on body B,
``HydroelasticContactInfo.F_Ac_W`` the spatial force on body A; both are turned into the force on
the foot in one place, :func:`_foot_force`.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from legval.models.leg import CHOSEN, DYNAMIC_MASS, static_pose
from legval.sim import static as mujoco_static
from legval.sim.provenance import provenance
from legval.sim.robot_leg import RobotLeg
from legval.sim.static import (
    HOLD_TIME,
    LAM_MAX_CAP,
    SETTLE_TIME,
    STICK_DISPLACEMENT,
    STICK_SPEED,
    RigidComparison,
    Threshold,
    check_durations,
    check_static_inputs,
    require_pressing,
)
from legval.theory import validate
from legval.theory.errors import InvalidParameterError, LegvalError, ModelError, SimulationDivergedError
from legval.theory.static_force import GAMMA, LEG, LegParams, contact_force

#: how to install the extra this module needs
INSTALL_HINT = "pip install 'legval[drake]'"


class DrakeNotInstalledError(LegvalError):
    """Drake (``pydrake``) is not installed; it is the optional extra ``legval[drake]``."""


class _OncePerProcess:
    """A filter on the ``drake`` logger: each distinct message once per process. Drake logs the same
    notice at every plant it builds (TAMSI's deprecation, "half spaces are not supported for
    deformable contact"); a table of hundreds of runs would repeat it hundreds of times."""

    def __init__(self) -> None:
        self.seen: set[str] = set()

    def filter(self, record: Any) -> bool:
        message = record.getMessage()
        if message in self.seen:
            return False
        self.seen.add(message)
        return True


_ONCE = _OncePerProcess()


def _pydrake() -> Any:
    """Import pydrake (its multibody, geometry and systems modules), or raise a typed error."""
    import logging

    logger = logging.getLogger("drake")
    if _ONCE not in logger.filters:
        logger.addFilter(_ONCE)
    try:
        import pydrake.geometry
        import pydrake.math
        import pydrake.multibody.plant
        import pydrake.multibody.tree
        import pydrake.systems.analysis
        import pydrake.systems.framework
    except ImportError as exc:
        raise DrakeNotInstalledError(f"the Drake engine needs pydrake: {INSTALL_HINT} ({exc})") from None
    return pydrake


def available() -> bool:
    """Whether pydrake can be imported (found on the path; nothing is imported)."""
    import importlib.util

    try:
        return importlib.util.find_spec("pydrake") is not None
    except (ImportError, ValueError):  # a None entry in sys.modules: imports of it are blocked
        return False


def drake_version() -> str:
    """The installed Drake version (raises :class:`DrakeNotInstalledError` without it). Imports nothing
    of pydrake, so that a process pool forked after it starts clean."""
    if not available():
        raise DrakeNotInstalledError(f"the Drake engine needs pydrake: {INSTALL_HINT} (pydrake not found)")
    from importlib import metadata

    try:
        return metadata.version("drake")
    except metadata.PackageNotFoundError:  # a source build of pydrake
        return "unknown"


#: the values Drake accepts for DrakeSettings.approximation and .contact_model
APPROXIMATIONS = ("tamsi", "sap", "lagged", "similar")
CONTACT_MODELS = ("point", "hydroelastic", "hydroelastic_with_fallback")


@validate.declare(s=validate.Checked())
def check_settings(s: DrakeSettings) -> DrakeSettings:
    """Typed errors for a hand-made :class:`DrakeSettings`, before Drake sees it."""
    if not isinstance(s, DrakeSettings):
        raise InvalidParameterError(f"s must be a DrakeSettings; got {type(s).__name__}")
    if s.approximation not in APPROXIMATIONS:
        raise InvalidParameterError(f"DrakeSettings.approximation must be one of {APPROXIMATIONS}; "
                                    f"got {s.approximation!r}")
    if s.contact_model not in CONTACT_MODELS:
        raise InvalidParameterError(f"DrakeSettings.contact_model must be one of {CONTACT_MODELS}; "
                                    f"got {s.contact_model!r}")
    for name in ("time_step", "stiction_tolerance", "foot_radius", "penetration_allowance"):
        validate.positive(f"DrakeSettings.{name}", getattr(s, name))
    optional = ("point_stiffness", "dissipation", "relaxation_time", "hydroelastic_modulus",
                "resolution_hint")
    for name in optional:
        if getattr(s, name) is not None:
            validate.real(f"DrakeSettings.{name}", getattr(s, name), lo=0.0)
    validate.real("DrakeSettings.rotor_inertia", s.rotor_inertia, lo=0.0, unit="kg·m²")
    validate.real("DrakeSettings.near_rigid_threshold", s.near_rigid_threshold, lo=0.0)
    if s.contact_model == "hydroelastic" and not (s.hydroelastic_modulus and s.resolution_hint):
        raise InvalidParameterError("a hydroelastic DrakeSettings needs hydroelastic_modulus > 0 (Pa) and "
                                    f"resolution_hint > 0 (m); got {s.hydroelastic_modulus!r}, "
                                    f"{s.resolution_hint!r}")
    return s


@validate.self_checked
@dataclass(frozen=True)
class DrakeSettings:
    """Drake contact and plant settings of one static run (SI units).

    Attributes:
        name: the preset's name. time_step: the discrete plant's step (s).
        approximation: ``discrete_contact_approximation`` (``"tamsi"``, ``"sap"``, ``"lagged"``,
            ``"similar"``). contact_model: ``"point"``, ``"hydroelastic"`` or
            ``"hydroelastic_with_fallback"``.
        stiction_tolerance: the regularized friction's stiction speed (m/s; TAMSI and the
            Lagged/Similar approximations; SAP ignores it).
        point_stiffness: point-contact stiffness of each geometry (N/m; the pair's is half of
            it), None for Drake's estimate from ``penetration_allowance``.
        dissipation: Hunt–Crossley dissipation (s/m), None for Drake's default.
        relaxation_time: SAP's linear dissipation time (s), None for Drake's default.
        near_rigid_threshold: SAP's near-rigid regime threshold (0 keeps a stiff contact as set).
        hydroelastic_modulus: the compliant sphere's modulus (Pa), with ``resolution_hint`` (m) of
            its mesh; the half-space is rigid. Used only by ``contact_model="hydroelastic"``.
        foot_radius: sphere radius (m). rotor_inertia: reflected rotor inertia of each joint (kg·m²).
        penetration_allowance: Drake's default-stiffness estimate parameter (m).
        description: one line for tables.
    """

    name: str
    time_step: float
    approximation: str
    contact_model: str = "point"
    stiction_tolerance: float = 1e-4
    point_stiffness: float | None = None
    dissipation: float | None = None
    relaxation_time: float | None = None
    near_rigid_threshold: float = 1.0
    hydroelastic_modulus: float | None = None
    resolution_hint: float | None = None
    foot_radius: float = CHOSEN.foot_radius
    rotor_inertia: float = 0.0
    penetration_allowance: float = 1e-3
    description: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise InvalidParameterError(f"DrakeSettings.name must be a string; got {self.name!r}")
        validate.positive("DrakeSettings.time_step", self.time_step, "s")
        for name in ("approximation", "contact_model"):
            if not isinstance(getattr(self, name), str):
                raise InvalidParameterError(f"DrakeSettings.{name} must be a string; got "
                                            f"{getattr(self, name)!r}")
        check_settings(self)


#: point-contact stiffness per geometry (N/m) of the tuned presets: the pair's 1e7 N/m gives a
#: pre-load ε = N/k of 7–50 µm at N = 70–500 N, the range of MuJoCo's chosen settings
_STIFFNESS = 2e7

#: the named presets of ``contact=``
CONTACTS: dict[str, DrakeSettings] = {
    "default": DrakeSettings(
        "default", 1e-3, "lagged", "hydroelastic_with_fallback",
        description="Drake's MultibodyPlantConfig defaults (Lagged, stiction 1e-4 m/s, dt 1 ms)"),
    "tamsi": DrakeSettings(
        "tamsi", 1e-3, "tamsi", "point", stiction_tolerance=1e-8, point_stiffness=_STIFFNESS,
        dissipation=10.0, description="TAMSI, stiction tolerance 1e-8 m/s, dt 1 ms, point contact 1e7 N/m"),
    # SAP ignores the stiction tolerance: its friction is regularized in proportion to the step and
    # the inverse effective mass at the contact, so a rotor inertia on each joint (it changes the
    # dynamics, not the statics) is what keeps its creep below the 1 µm/s verdict
    "sap": DrakeSettings(
        "sap", 1e-3, "sap", "point", point_stiffness=_STIFFNESS, dissipation=10.0, relaxation_time=1e-3,
        near_rigid_threshold=0.0, rotor_inertia=10.0,
        description="SAP, dt 1 ms, near-rigid threshold 0, rotor inertia 10 kg·m² per joint, point contact "
                    "1e7 N/m"),
    "hydroelastic": DrakeSettings(
        "hydroelastic", 1e-3, "tamsi", "hydroelastic", stiction_tolerance=1e-8, dissipation=10.0,
        hydroelastic_modulus=1e9, resolution_hint=5e-4,
        description="hydroelastic sphere (E = 1e9 Pa, mesh 0.5 mm) on a rigid half-space, TAMSI, "
                    "stiction 1e-8 m/s, dt 1 ms"),
}


@validate.declare(contact=validate.Checked("tamsi"))
def resolve_contact(contact: DrakeSettings | str) -> DrakeSettings:
    """A :class:`DrakeSettings` from itself (checked) or a preset name of :data:`CONTACTS`."""
    if isinstance(contact, DrakeSettings):
        return check_settings(contact)
    if not isinstance(contact, str) or contact not in CONTACTS:
        raise InvalidParameterError(f"contact must be a DrakeSettings or one of {sorted(CONTACTS)}; "
                                    f"got {contact!r}")
    return CONTACTS[contact]


# --------------------------------------------------------------------------------------------
# The plant
# --------------------------------------------------------------------------------------------


class DrakeSettingUnavailableError(InvalidParameterError):
    """The installed Drake cannot run a contact setting (e.g. a discrete contact approximation a
    release removed: Drake announced TAMSI's removal for a release on or after 2026-09-01)."""


@validate.internal("a DrakeSettings (a preset of CONTACTS or one checked by resolve_contact)")
@functools.cache
def unsupported(s: DrakeSettings) -> str | None:
    """Why the installed Drake cannot run the settings ``s``, or None: a one-sphere plant with the
    settings' configuration is built and advanced one step (once per process and setting)."""
    pd = _pydrake()
    from pydrake.multibody.plant import AddMultibodyPlant

    try:
        builder = pd.systems.framework.DiagramBuilder()
        plant, _ = AddMultibodyPlant(_config(s), builder)
        plant.AddRigidBody("probe", pd.multibody.tree.SpatialInertia.SolidSphereWithMass(1.0, 0.01))
        plant.Finalize()
        simulator = pd.systems.analysis.Simulator(builder.Build())
        simulator.AdvanceTo(s.time_step)
    except Exception as exc:  # noqa: BLE001 - any refusal of this Drake is the answer
        return f"{type(exc).__name__}: {_first_line(exc)}"
    return None


@validate.internal("a DrakeSettings (a preset of CONTACTS or one checked by resolve_contact)")
def plant_config(s: DrakeSettings) -> Any:
    """The ``MultibodyPlantConfig`` of the settings ``s``.

    Raises:
        DrakeSettingUnavailableError: the installed Drake cannot run them (:func:`unsupported`).
    """
    why = unsupported(s)
    if why is not None:
        raise DrakeSettingUnavailableError(
            f"Drake {drake_version()} cannot run the contact setting {s.name!r} (discrete contact "
            f"approximation {s.approximation!r}, contact model {s.contact_model!r}): {why}")
    return _config(s)


def _config(s: DrakeSettings) -> Any:
    from pydrake.multibody.plant import MultibodyPlantConfig

    return MultibodyPlantConfig(time_step=s.time_step, use_sampled_output_ports=False,
                                penetration_allowance=s.penetration_allowance,
                                stiction_tolerance=s.stiction_tolerance, contact_model=s.contact_model,
                                discrete_contact_approximation=s.approximation,
                                sap_near_rigid_threshold=s.near_rigid_threshold)


class _Leg:
    """The built diagram of one case: plant, scene graph, simulator and the foot geometry."""

    def __init__(self, params: LegParams, x: float, gamma: int, s: DrakeSettings) -> None:
        pd = _pydrake()
        from pydrake.geometry import (
            AddCompliantHydroelasticProperties,
            AddContactMaterial,
            AddRigidHydroelasticProperties,
            HalfSpace,
            ProximityProperties,
            Sphere,
        )
        from pydrake.math import RigidTransform
        from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction
        from pydrake.multibody.tree import FixedOffsetFrame, RevoluteJoint, RotationalInertia, SpatialInertia

        self.params, self.settings = params, s
        self.pose = static_pose(params, x, gamma)
        if s.foot_radius >= 0.5 * params.l2:
            raise ModelError(f"foot radius {s.foot_radius} m must be < l2/2 = {params.l2 / 2} m")
        config = plant_config(s)  # a typed error where this Drake lacks the setting
        builder = pd.systems.framework.DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(config, builder)
        self.comp: list[tuple[Any, np.ndarray, float]] = []  # (body, com in body, mass) gravity-compensated
        bodies = []
        for i, (m, length, a, b) in enumerate(((params.m1, params.l1, params.a1, params.b1),
                                               (params.m2, params.l2, params.a2, params.b2)), start=1):
            mass = m if m > 0 else DYNAMIC_MASS
            com = np.array([0.0, b, -a])  # link axes: x' along the body's -z, y' along +y
            rod = mass * length**2 / 12
            inertia = SpatialInertia.MakeFromCentralInertia(
                mass, com, RotationalInertia(rod, rod, mass * length**2 * 1e-4))
            body = plant.AddRigidBody(f"link{i}", inertia)
            bodies.append(body)
            if not params.massless and m == 0:
                self.comp.append((body, com, mass))
        link1, link2 = bodies
        hip = plant.AddJoint(RevoluteJoint("hip", plant.world_frame(), link1.body_frame(), [1.0, 0.0, 0.0]))
        knee_frame = plant.AddFrame(FixedOffsetFrame("O2", link1.body_frame(),
                                                     RigidTransform([0.0, 0.0, -params.l1])))
        knee = plant.AddJoint(RevoluteJoint("knee", knee_frame, link2.body_frame(), [1.0, 0.0, 0.0]))
        for joint in (hip, knee):
            act = plant.AddJointActuator(f"{joint.name()}_motor", joint)
            act.set_default_rotor_inertia(s.rotor_inertia)
        friction = CoulombFriction(params.mu, params.mu)
        foot_props, plane_props = ProximityProperties(), ProximityProperties()
        for props in (foot_props, plane_props):
            AddContactMaterial(dissipation=s.dissipation, point_stiffness=s.point_stiffness,
                               friction=friction, properties=props)
            if s.relaxation_time is not None:
                props.AddProperty("material", "relaxation_time", s.relaxation_time)
        if s.contact_model == "hydroelastic":
            AddCompliantHydroelasticProperties(s.resolution_hint, s.hydroelastic_modulus, foot_props)
            AddRigidHydroelasticProperties(plane_props)
        self.sphere, self.halfspace = Sphere(s.foot_radius), HalfSpace()
        self.foot_id = plant.RegisterCollisionGeometry(link2, RigidTransform(), self.sphere, "foot",
                                                       foot_props)
        # the plane on a body welded to the world: SceneGraph moves a geometry of a frame per context
        # (ChangeShape), which its proximity engine did not follow for a world-anchored half-space
        ground = plant.AddRigidBody("ground", SpatialInertia.SolidSphereWithMass(1.0, 0.01))
        plant.WeldFrames(plant.world_frame(), ground.body_frame())
        self.plane_id = plant.RegisterCollisionGeometry(ground, RigidTransform([0.0, 0.0, -params.h]),
                                                        self.halfspace, "plane", plane_props)
        self.plane_share = 0.0 if s.contact_model == "hydroelastic" else 0.5  # see set_penetration
        g = 0.0 if params.massless else params.g
        self.gravity = np.array([0.0, -g * math.sin(params.delta), -g * math.cos(params.delta)])
        plant.mutable_gravity_field().set_gravity_vector(self.gravity)
        plant.Finalize()
        self.plant, self.scene_graph, self.link2 = plant, scene_graph, link2
        self.diagram = builder.Build()
        self.simulator = pd.systems.analysis.Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        self.plant_context = plant.GetMyMutableContextFromRoot(self.context)
        self.sg_context = scene_graph.GetMyMutableContextFromRoot(self.context)
        self.eps = math.nan
        self.eps_cap = min(0.5 * params.h, s.foot_radius)  # the largest pre-load tried (m)
        self.lift_limit = 0.5 * s.foot_radius  # a lifted foot: its surface half a radius off the plane
        self._fix_inputs(0.0, 0.0)

    def _fix_inputs(self, M1: float, M2: float) -> None:
        from pydrake.multibody.math import SpatialForce
        from pydrake.multibody.plant import ExternallyAppliedSpatialForce

        plant = self.plant
        plant.get_actuation_input_port().FixValue(self.plant_context, np.array([M1, M2]))
        forces = []
        for body, com, mass in self.comp:
            f = ExternallyAppliedSpatialForce()
            f.body_index = body.index()
            f.p_BoBq_B = com
            f.F_Bq_W = SpatialForce(np.zeros(3), -mass * self.gravity)
            forces.append(f)
        plant.get_applied_spatial_force_input_port().FixValue(self.plant_context, forces)
        self.M = (M1, M2)

    def set_penetration(self, eps: float) -> None:
        """Overlap ε (m) with its contact point at P; the leg at its static pose at rest, t = 0.

        Point contact puts its contact point in the middle of the overlap: the plane goes to
        y = −h + ε/2 and the sphere centre to P + (r − ε/2)·n (link 2's frame), as in MuJoCo. A
        hydroelastic contact with a rigid half-space lies on the half-space's surface: the plane
        stays at y = −h and the centre goes to P + (r − ε)·n (the sphere's mesh is rebuilt).
        """
        from pydrake.math import RigidTransform

        p, pose, r = self.params, self.pose, self.settings.foot_radius
        share = self.plane_share
        lever = r - (1 - share) * eps
        nx, ny = pose.normal_link2  # along (x'', y''): body (-z, +y)
        centre = [0.0, lever * ny, -(p.l2 + lever * nx)]
        source = self.plant.get_source_id()
        self.scene_graph.ChangeShape(self.sg_context, source, self.foot_id, self.sphere,
                                     RigidTransform(centre))
        if share:
            self.scene_graph.ChangeShape(self.sg_context, source, self.plane_id, self.halfspace,
                                         RigidTransform([0.0, 0.0, -p.h + share * eps]))
        self.centre_B = np.array(centre)
        self.plane_y = -p.h + share * eps
        self.context.SetTime(0.0)
        self.plant.SetPositions(self.plant_context, [pose.q1, pose.q2])
        self.plant.SetVelocities(self.plant_context, [0.0, 0.0])
        self.eps = eps

    def eps_guess(self, N: float) -> float:
        """A first guess of the pre-load ε for the normal force N (m): :func:`_eps_guess`."""
        return _eps_guess(self.settings, N)

    def foot_force(self) -> tuple[float, float, np.ndarray, int]:
        """(F, N, contact point (x, y) in O1xy, contacts) of the plane on the foot over the next step."""
        results = self.plant.get_contact_results_output_port().Eval(self.plant_context)
        force, point, n = _foot_force(results, self.link2.index(), self.foot_id)
        return float(force[1]), float(force[2]), point[1:3].copy(), n

    def foot_x(self) -> float:
        """Paper x of the sphere centre (m), as :func:`legval.sim.static.foot_x`."""
        X = self.plant.EvalBodyPoseInWorld(self.plant_context, self.link2)
        return float((X.multiply(self.centre_B))[1])

    def gap(self) -> float:
        """Distance of the sphere's surface from the plane (m; < 0: penetrating)."""
        X = self.plant.EvalBodyPoseInWorld(self.plant_context, self.link2)
        return float(X.multiply(self.centre_B)[2] - self.settings.foot_radius - self.plane_y)


def _eps_guess(s: DrakeSettings, N: float) -> float:
    """A first guess of the pre-load ε for the normal force N (m): N/k of the point pair (its
    stiffness k/2 with k of each geometry), or N = πEε² of a compliant sphere with Drake's linear
    pressure field E·(depth/r) on a rigid plane (small ε); 1e-5 m for Drake's estimate."""
    if s.contact_model == "hydroelastic":
        return math.sqrt(N / (math.pi * s.hydroelastic_modulus))
    return 2 * N / s.point_stiffness if s.point_stiffness else 1e-5


def _foot_force(results: Any, foot_body: Any, foot_geometry: Any) -> tuple[np.ndarray, np.ndarray, int]:
    """The force on the foot in the world (N) and the contact point (m; NaN without contact) from
    Drake's ContactResults, and the number of contacts: point pairs give the force on body B
    (negated when the foot is body A), hydroelastic contacts the spatial force on body A at the patch
    centroid (negated when the foot is the surface's second geometry N)."""
    force, point, n = np.zeros(3), np.full(3, np.nan), 0
    for i in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(i)
        sign = 1.0 if info.bodyB_index() == foot_body else -1.0
        force += sign * np.asarray(info.contact_force())
        point = np.asarray(info.contact_point())
        n += 1
    for i in range(results.num_hydroelastic_contacts()):
        info = results.hydroelastic_contact_info(i)
        surface = info.contact_surface()
        sign = 1.0 if surface.id_M() == foot_geometry else -1.0
        force += sign * np.asarray(info.F_Ac_W().translational())
        point = np.asarray(surface.centroid())
        n += 1
    return force, point, n


@validate.declare(params=LEG, x=validate.Real(0.05, unit="m"), gamma=GAMMA)
def gravity_torques(params: LegParams, x: float, gamma: int) -> tuple[float, float]:
    """(G1, G2) of Drake's plant at the static pose (N·m): the joint torques that hold the leg at rest
    against gravity and the compensation forces (no contact, no actuation), from inverse dynamics."""
    from pydrake.multibody.tree import JacobianWrtVariable, MultibodyForces

    leg = _Leg(params, x, gamma, CONTACTS["tamsi"])
    leg.set_penetration(0.0)
    plant, ctx = leg.plant, leg.plant_context
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(ctx, forces)
    for body, com, mass in leg.comp:  # the compensation force's generalized force Jᵀ f
        J = plant.CalcJacobianTranslationalVelocity(ctx, JacobianWrtVariable.kV, body.body_frame(), com,
                                                    plant.world_frame(), plant.world_frame())
        forces.mutable_generalized_forces()[:] += J.T @ (-mass * leg.gravity)
    tau = plant.CalcInverseDynamics(ctx, np.zeros(2), forces)
    return float(tau[0]), float(tau[1])


# --------------------------------------------------------------------------------------------
# One static run
# --------------------------------------------------------------------------------------------


@validate.record
@dataclass(frozen=True)
class DrakeStaticResult(RigidComparison):
    """One static run of the leg in Drake under constant torques (SI units; forces of the plane on the
    foot in O1xy), judged as :mod:`legval.sim.static` judges MuJoCo's.

    Attributes:
        F, N: friction and normal force at the end of the run (N).
        sticks: the foot held (creep ≤ STICK_SPEED over the hold window, |slip| ≤ STICK_DISPLACEMENT
            from start to end, in contact at the end).
        slip_m: x-displacement of the foot centre from the start to the end of the run (m).
        creep_m_s: |Δx| of the foot centre over the hold window over its length (m/s).
        F_rigid, N_rigid: the rigid prediction (1.20) for the same torques (N).
        F_start, N_start: the first step's contact force after the pre-load (N).
        penetration: the pre-load ε (m). contact_offset: distance of the first step's contact point
            (hydroelastic: patch centroid) from P (m). in_contact: touching at the end.
        lost_contact_at: time the run was stopped because the foot left the plane (s; NaN if not).
        x, gamma, M1, M2: the case. settle_time, hold_time: s. wall_s: seconds the run took.
        settings: the Drake settings. provenance: parameters, versions (Drake's too), git revision.
    """

    F: float
    N: float
    sticks: bool
    slip_m: float
    creep_m_s: float
    F_rigid: float
    N_rigid: float
    F_start: float
    N_start: float
    penetration: float
    contact_offset: float
    in_contact: bool
    lost_contact_at: float
    x: float
    gamma: int
    M1: float
    M2: float
    settle_time: float
    hold_time: float
    wall_s: float
    settings: DrakeSettings
    provenance: dict[str, Any]

    @property
    def slip_speed(self) -> float:
        """The hold-window slip speed (m/s), named as in :class:`legval.sim.static.StaticResult`."""
        return self.creep_m_s


def _preload(leg: _Leg, N_target: float) -> float:
    """ε (m) with the first step's normal force equal to ``N_target`` (Brent, 1e-13 relative in N)."""
    from scipy.optimize import brentq

    def residual(eps: float) -> float:
        leg.set_penetration(eps)
        return leg.foot_force()[1] - N_target

    if residual(0.0) >= 0:
        return 0.0
    cap = leg.eps_cap
    lo, hi = 0.0, min(2 * leg.eps_guess(N_target), cap)
    if residual(0.5 * hi) < 0:
        lo = 0.5 * hi
    while residual(hi) < 0:
        lo, hi = hi, 2 * hi
        if hi > cap:
            raise ModelError(f"no penetration below the foot radius gives N = {N_target:.6g} N in Drake "
                             f"({leg.settings.name} settings): contact too soft")
    eps = brentq(residual, lo, hi, xtol=1e-16, rtol=1e-13, maxiter=200)
    residual(eps)
    return float(eps)


#: the run is advanced in chunks of this many seconds, and stopped after the first chunk that ends
#: with the foot off the plane (a Python monitor at every step doubled the cost of a run)
CHECK_INTERVAL = 0.01


def _run(leg: _Leg, settle_time: float, hold_time: float) -> dict[str, Any]:
    """Settle and hold from the pre-loaded start; stop when the foot has left the plane."""
    dt = leg.settings.time_step
    n_settle, n_hold = round(settle_time / dt), round(hold_time / dt)
    chunk = max(1, round(CHECK_INTERVAL / dt))
    limit = leg.lift_limit
    sim = leg.simulator
    sim.Initialize()
    lost = math.nan

    def advance(first: int, last: int) -> None:
        nonlocal lost
        for k in range(first, last, chunk):
            sim.AdvanceTo(min(k + chunk, last) * dt)
            if leg.gap() > limit:
                lost = leg.context.get_time()
                return

    x_start = leg.foot_x()
    try:
        advance(0, n_settle)
        x_hold = leg.foot_x()
        if math.isnan(lost):
            advance(n_settle, n_settle + n_hold)
        x_end = leg.foot_x()
    except RuntimeError as exc:  # SceneGraph's non-finite pose of a flailing leg, a failed solve
        raise SimulationDivergedError(f"the Drake static run failed at t = {leg.context.get_time():.4g} s "
                                      f"({leg.settings.name} settings): {exc}") from None
    if not (math.isfinite(x_hold) and math.isfinite(x_end)):
        raise SimulationDivergedError(f"the Drake static run diverged (non-finite foot position) at "
                                      f"t = {leg.context.get_time():.4g} s")
    F, N, _, n = leg.foot_force()
    in_contact = math.isnan(lost) and n > 0
    creep = abs(x_end - x_hold) / (n_hold * dt) if math.isnan(lost) else math.inf
    slip = x_end - x_start
    sticks = in_contact and creep <= STICK_SPEED and abs(slip) <= STICK_DISPLACEMENT
    return dict(F=F, N=N, sticks=bool(sticks), slip_m=slip, creep_m_s=creep, in_contact=in_contact,
                lost_contact_at=lost, settle_time=n_settle * dt, hold_time=n_hold * dt)


@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"),
                       M1=validate.Real(unit="N·m"), M2=validate.Real(unit="N·m"),
                       settle_time=validate.Real(unit="s"), hold_time=validate.Real(unit="s"))
def simulate_static(params: LegParams, x: float, gamma: int, M1: float, M2: float,
                    contact: DrakeSettings | str = "tamsi", *, settle_time: float = SETTLE_TIME,
                    hold_time: float = HOLD_TIME, with_provenance: bool = True) -> DrakeStaticResult:
    """Simulate the leg in Drake with its foot at (x, −h) under constant torques M1, M2.

    As :func:`legval.sim.static.simulate_static`: the contact is pre-loaded to the rigid normal
    force of (1.20), the torques act from t = 0, the leg settles for ``settle_time`` and the verdict
    is taken over ``hold_time``. A run whose foot leaves the plane is stopped there (not holding).

    Args:
        contact: Drake settings or a preset name of :data:`CONTACTS` (``"default"``, ``"tamsi"``,
            ``"sap"``, ``"hydroelastic"``).

    Raises:
        InvalidParameterError (bad arguments or settings, too many steps), UnreachableFootError,
        SingularConfigurationError, ModelError (pose, N ≤ 0, contact too soft),
        SimulationDivergedError, DrakeNotInstalledError — before any long work where they can be.
    """
    check_static_inputs(params, x, gamma, M1, M2, settle_time, hold_time)
    s = resolve_contact(contact)
    check_durations(settle_time, hold_time, s.time_step)
    F_rig, N_rig = (float(v) for v in contact_force(params, x, gamma, M1, M2))
    require_pressing(N_rig)
    t0 = time.perf_counter()
    leg = _Leg(params, float(x), int(gamma), s)
    leg._fix_inputs(float(M1), float(M2))
    eps = _preload(leg, N_rig)
    F0, N0, p0, _ = leg.foot_force()
    offset = float(math.hypot(p0[0] - leg.pose.x, p0[1] + params.h))
    out = _run(leg, settle_time, hold_time)
    wall = time.perf_counter() - t0
    prov = provenance(params, x=x, gamma=gamma, M1=M1, M2=M2, drake_settings=s,
                      drake=drake_version()) if with_provenance else {}
    return DrakeStaticResult(**out, F_rigid=F_rig, N_rigid=N_rig, F_start=F0, N_start=N0, penetration=eps,
                             contact_offset=offset, x=float(x), gamma=int(gamma), M1=float(M1),
                             M2=float(M2), wall_s=wall, settings=s, provenance=prov)


@validate.self_checked(x=validate.Real(unit="m"), gamma=validate.Sign("knee bend"), rel_tol=validate.Real(),
                       span=validate.Real(), lam_min=validate.Real())
def find_threshold(params: LegParams, x: float, gamma: int, contact: DrakeSettings | str = "tamsi", *,
                   rel_tol: float = 1e-4, span: float = 0.01, lam_min: float = 0.25) -> Threshold:
    """The Drake run's stick/slip threshold λ on :func:`legval.sim.static.torques_on_path`, bisected by
    :func:`legval.sim.static.find_threshold` itself (same bracket, same rules) with Drake's runs.

    Returns the same :class:`~legval.sim.static.Threshold` (``lam_stick``, ``lam_slip``,
    ``F_sustained``, ``ratio`` = F_sustained / F at λ = 1, ``held_sticks``: the verdict at the optimum
    as the MuJoCo checks run it, :func:`legval.sim.static.held_optimum`; ``optimum_sticks``: at M1*, M2*
    exactly, the limiting case, reported). Drake's friction is regularized: with the ``"tamsi"`` preset
    the threshold on a friction edge lies below λ = 1 − EDGE_MARGIN, so ``held_sticks`` is False there
    (the other presets: docs/contact-model.md).
    """
    s = resolve_contact(contact)

    def run(p: LegParams, x_: float, g: int, M1: float, M2: float, _mujoco: Any) -> Any:
        return simulate_static(p, x_, g, M1, M2, s, with_provenance=False)

    return mujoco_static.find_threshold(params, x, gamma, rel_tol=rel_tol, span=span, lam_min=lam_min,
                                        simulate=run)


# --------------------------------------------------------------------------------------------
# A robot's own leg (legval.sim.robot_leg.RobotLeg) read by Drake's MJCF parser
# --------------------------------------------------------------------------------------------


class DrakeModelError(ModelError):
    """Drake's MJCF parser cannot read the robot's file as MuJoCo does, so that the leg it builds
    is not the leg :class:`legval.sim.robot_leg.RobotLeg` binds (the message names the element and
    the reason: an element Drake ignores, a foot it has no geometry for, a pose or mass that differs)."""


#: largest distance (m) between Drake's and MuJoCo's positions of the hip and knee axes and the
#: foot at the hold's pose that counts as the same model: both compose the file's own numbers in
#: double precision (~1e-16 m of round-off on a metre), while a misread element moves them by its
#: offset (mm or more)
POSE_TOL = 1e-9
#: largest relative difference of the leg's mass (Drake's bodies moved by the hip pitch vs MuJoCo's
#: subtree) that counts as the same model: the same sum of the file's masses, round-off only
MASS_TOL = 1e-12


def _capture_drake_warnings() -> tuple[Any, list[str]]:
    """A handler on the ``drake`` logger that collects the parser's warnings (text only)."""
    import logging

    messages: list[str] = []

    class _Collect(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            messages.append(record.getMessage())

    return _Collect(level=logging.WARNING), messages


def _first_line(exc: BaseException) -> str:
    """The first line of an exception's message (its type's name if empty)."""
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


@validate.internal("a MultibodyPlant being built and the path of a file MuJoCo has compiled (the caller's)")
def parse_mjcf(plant: Any, path: str) -> list[str]:
    """Add the MJCF at ``path`` to ``plant`` with Drake's parser; return the parser's warnings
    (the elements and attributes it ignores). A file Drake refuses is a :class:`DrakeModelError`
    with Drake's reason (its first line), never a raw pydrake traceback."""
    import logging

    from pydrake.multibody.parsing import Parser

    handler, messages = _capture_drake_warnings()
    logger = logging.getLogger("drake")
    propagate = logger.propagate
    logger.addHandler(handler)
    logger.propagate = False  # the warnings go to the result, not the console
    logger.removeFilter(_ONCE)  # every parse reports its own warnings
    try:
        Parser(plant).AddModels(path)
    except RuntimeError as exc:
        first = _first_line(exc)
        ignored = [m.split("warning: ", 1)[-1] for m in messages if "The tag '" in m]
        why = f" (it ignored: {ignored[:4]})" if ignored else ""
        raise DrakeModelError(f"Drake's MJCF parser refuses {path!r}: {first}{why}") from None
    finally:
        logger.removeHandler(handler)
        logger.propagate = propagate
        logger.addFilter(_ONCE)
    return [m.split("warning: ", 1)[-1] for m in messages]


def _relevant(warnings: list[str], words: tuple[str, ...]) -> list[str]:
    """The parser's warnings that mention one of ``words`` (names or tags)."""
    return [w for w in warnings if any(f"'{w_}'" in w or f" {w_} " in w for w_ in words)]


class _RobotPlant:
    """The robot's own MJCF in a Drake MultibodyPlant, edited for the static hold of one leg.

    As :func:`legval.models.robot_leg.build_hold` edits it for MuJoCo: the trunk welded level at its
    reference position; every joint but the hip pitch and the knee welded at the reference pose
    (removed and replaced by a weld: exactly rigid, as MuJoCo's hold makes the bodies whose joints
    are all held); the file's actuators removed and two of legval's (no effort limit, the settings'
    rotor inertia) on the hip and knee, whose damping is set to 0 (legval's ideal joints); gravity
    (−g sin δ, 0, −g cos δ) in the trunk's frame; a half-space ground normal to the trunk's z; every
    geometry but the foot's without its proximity role (nothing else touches anything), the foot's
    proximity properties replaced by the settings' (friction μ). Drake keeps the MJCF joint axes and
    angles (a revolute joint about the file's axis, q = 0 at the file's pose), so the MJCF angles and
    torques are Drake's positions and generalized forces with the same sign."""

    def __init__(self, leg: RobotLeg, q_hip: float, q_knee: float, h: float, delta: float, mu: float,
                 s: DrakeSettings) -> None:
        pd = _pydrake()
        from pydrake.common.eigen_geometry import AngleAxis
        from pydrake.geometry import (
            AddCompliantHydroelasticProperties,
            AddContactMaterial,
            AddRigidHydroelasticProperties,
            Capsule,
            HalfSpace,
            ProximityProperties,
            Role,
            RoleAssign,
            Sphere,
        )
        from pydrake.math import RigidTransform, RotationMatrix
        from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction
        from pydrake.multibody.tree import (
            JointActuatorIndex,
            JointIndex,
            PrismaticJoint,
            RevoluteJoint,
            SpatialInertia,
        )

        from legval.models.robot_leg import load_model

        b = leg.binding
        self.settings, self.binding = s, b
        if b.foot_kind == "site":
            raise DrakeModelError(f"foot {b.foot!r} of {b.path!r} is a <site>: Drake's MJCF parser ignores "
                                  f"<site> elements (and a site has no shape to touch the plane)")
        mj = load_model(b.path)

        def mj_name(obj: Any, i: int) -> str:
            return mujoco.mj_id2name(mj, obj, i) or ""

        foot_geom = mj_name(mujoco.mjtObj.mjOBJ_GEOM, b.foot_geom)
        foot_body = mj_name(mujoco.mjtObj.mjOBJ_BODY, b.foot_body)
        config = plant_config(s)  # a typed error where this Drake lacks the setting
        builder = pd.systems.framework.DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(config, builder)
        self.warnings = parse_mjcf(plant, b.path)

        def missing(what: str, name: str) -> DrakeModelError:
            said = _relevant(self.warnings, (name, "frame", "replicate", "include"))
            why = f"; Drake warned: {said}" if said else ""
            return DrakeModelError(f"Drake's MJCF parser did not build the {what} {name!r} of "
                                   f"{b.path!r}{why}")

        for what, name in (("trunk body", b.trunk), ("foot body", foot_body)):
            if not name or not plant.HasBodyNamed(name):
                raise missing(what, name)
        for what, name in (("hip joint", b.hip_joint), ("knee joint", b.knee_joint)):
            if not plant.HasJointNamed(name):
                raise missing(what, name)
        hip, knee = plant.GetJointByName(b.hip_joint), plant.GetJointByName(b.knee_joint)
        for j in (hip, knee):
            if not isinstance(j, RevoluteJoint):
                raise DrakeModelError(f"Drake reads joint {j.name()!r} of {b.path!r} as a {j.type_name()} "
                                      f"joint; MuJoCo's is a hinge")
        # the foot's geometry
        inspector = scene_graph.model_inspector()
        body = plant.GetBodyByName(foot_body)
        frame_id = plant.GetBodyFrameIdOrThrow(body.index())
        foot_ids = [g for g in inspector.GetGeometries(frame_id, Role.kProximity)
                    if inspector.GetName(g).split("::")[-1] == foot_geom]
        if len(foot_ids) != 1:
            said = _relevant(self.warnings, (foot_geom, "geom"))
            raise DrakeModelError(f"Drake's MJCF parser gave the foot geom {foot_geom!r} of {b.path!r} "
                                  f"{len(foot_ids)} collision geometries (one expected)"
                                  + (f"; Drake warned: {said}" if said else ""))
        self.foot_id = foot_ids[0]
        shape = inspector.GetShape(self.foot_id)
        if isinstance(shape, Sphere):
            self.radius, self.half_length = float(shape.radius()), 0.0
        elif isinstance(shape, Capsule):
            self.radius, self.half_length = float(shape.radius()), 0.5 * float(shape.length())
        else:
            raise DrakeModelError(f"Drake reads the foot geom {foot_geom!r} of {b.path!r} as a "
                                  f"{type(shape).__name__}; a sphere or capsule is needed")
        if abs(self.radius - b.leg.foot_radius) > POSE_TOL:
            raise DrakeModelError(f"Drake's foot radius {self.radius!r} m differs from MuJoCo's "
                                  f"{b.leg.foot_radius!r} m in {b.path!r}")
        self.shape = shape
        self.X_BG0 = inspector.GetPoseInFrame(self.foot_id)
        # the trunk welded level at its reference position; the file's actuators removed
        trunk = plant.GetBodyByName(b.trunk)
        p_trunk = np.asarray(b.qpos_ref[b.trunk_qadr:b.trunk_qadr + 3], dtype=float)
        for a in [plant.get_joint_actuator(JointActuatorIndex(i)) for i in range(plant.num_actuators())]:
            plant.RemoveJointActuator(a)
        for j in [plant.get_joint(JointIndex(i)) for i in range(plant.num_joints())]:
            if j.name() in (b.hip_joint, b.knee_joint) or j.num_velocities() == 0:
                continue
            jid = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, j.name())
            if jid < 0:
                raise DrakeModelError(f"Drake's joint {j.name()!r} of {b.path!r} is not a joint of MuJoCo's "
                                      f"model (an unnamed MJCF joint): it cannot be held at the reference "
                                      f"pose")
            q = float(b.qpos_ref[mj.jnt_qposadr[jid]])
            if isinstance(j, RevoluteJoint):
                X_FM = RigidTransform(RotationMatrix(AngleAxis(q, j.revolute_axis())), np.zeros(3))
            elif isinstance(j, PrismaticJoint):
                X_FM = RigidTransform(q * np.asarray(j.translation_axis()))
            else:
                raise DrakeModelError(f"joint {j.name()!r} of {b.path!r} is a {j.type_name()} joint in "
                                      f"Drake: "
                                      f"only hinge and slide joints can be held at the reference pose")
            F, M = j.frame_on_parent(), j.frame_on_child()
            plant.RemoveJoint(j)
            plant.WeldFrames(F, M, X_FM)
        if trunk.index() in [plant.get_joint(JointIndex(i)).child_body().index()
                             for i in plant.GetJointIndices()]:
            raise DrakeModelError(f"Drake gave the trunk {b.trunk!r} of {b.path!r} an explicit joint")
        plant.WeldFrames(plant.world_frame(), trunk.body_frame(), RigidTransform(p_trunk))
        for j in (hip, knee):
            j.set_default_damping(0.0)
            act = plant.AddJointActuator(f"legval_{j.name()}", j, math.inf)
            act.set_default_rotor_inertia(s.rotor_inertia)
        # contact: only the foot, with legval's properties, against the new ground
        source = plant.get_source_id()
        for g in inspector.GetAllGeometryIds(Role.kProximity):
            if g != self.foot_id:
                scene_graph.RemoveRole(source, g, Role.kProximity)
        friction = CoulombFriction(mu, mu)
        foot_props, plane_props = ProximityProperties(), ProximityProperties()
        for props in (foot_props, plane_props):
            AddContactMaterial(dissipation=s.dissipation, point_stiffness=s.point_stiffness,
                               friction=friction, properties=props)
            if s.relaxation_time is not None:
                props.AddProperty("material", "relaxation_time", s.relaxation_time)
        if s.contact_model == "hydroelastic":
            # the preset's mesh in foot radii (its resolution_hint is for its own foot_radius): the
            # same 0.5 mm on the quadruped's 23-mm sphere took 45–60 s a run, scaled 0.6–1.2 s
            hint = s.resolution_hint * self.radius / s.foot_radius
            AddCompliantHydroelasticProperties(hint, s.hydroelastic_modulus, foot_props)
            AddRigidHydroelasticProperties(plane_props)
        scene_graph.AssignRole(source, self.foot_id, foot_props, RoleAssign.kReplace)
        self.halfspace = HalfSpace()
        ground = plant.AddRigidBody("legval_ground", plant.AddModelInstance("legval"),
                                    SpatialInertia.SolidSphereWithMass(1.0, 0.01))
        plant.WeldFrames(plant.world_frame(), ground.body_frame())
        self.plane_id = plant.RegisterCollisionGeometry(ground, RigidTransform(), self.halfspace,
                                                        "legval_plane", plane_props)
        self.plane_share = 0.0 if s.contact_model == "hydroelastic" else 0.5
        g = b.gravity
        self.gravity = np.array([-g * math.sin(delta), 0.0, -g * math.cos(delta)])
        plant.mutable_gravity_field().set_gravity_vector(self.gravity)
        plant.Finalize()
        if plant.num_velocities() != 2:
            raise DrakeModelError(f"the held leg of {b.path!r} has {plant.num_velocities()} degrees of "
                                  f"freedom "
                                  f"in Drake (2 expected: hip and knee)")
        self.plant, self.scene_graph, self.hip, self.knee, self.body = plant, scene_graph, hip, knee, body
        self.diagram = builder.Build()
        self.simulator = pd.systems.analysis.Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        self.plant_context = plant.GetMyMutableContextFromRoot(self.context)
        self.sg_context = scene_graph.GetMyMutableContextFromRoot(self.context)
        self.q = (float(q_hip), float(q_knee))
        self._set_pose()
        ctx = self.plant_context
        X_WB = plant.EvalBodyPoseInWorld(ctx, body)
        self.down_B = X_WB.rotation().inverse().multiply(np.array([0.0, 0.0, -1.0]))
        self.plane_z = float(hip.frame_on_child().CalcPoseInWorld(ctx).translation()[2]) - float(h)
        self._check_against_mujoco(mj, q_hip, q_knee, foot_geom)
        self.eps = math.nan
        self.eps_cap = min(0.5 * h, self.radius)
        self.lift_limit = 0.5 * self.radius
        self.torques(0.0, 0.0)

    def _set_pose(self) -> None:
        self.context.SetTime(0.0)
        self.hip.set_angle(self.plant_context, self.q[0])
        self.knee.set_angle(self.plant_context, self.q[1])
        self.plant.SetVelocities(self.plant_context, np.zeros(2))

    def _check_against_mujoco(self, mj: Any, q_hip: float, q_knee: float, foot_geom: str) -> None:
        """Drake's hip and knee axes and foot centre at the pose, and the leg's mass, against MuJoCo's
        model of the same file (else a :class:`DrakeModelError` naming what differs and why)."""
        b = self.binding
        data = mujoco.MjData(mj)
        data.qpos[:] = b.qpos_ref
        data.qpos[b.hip_qadr], data.qpos[b.knee_qadr] = q_hip, q_knee
        mujoco.mj_kinematics(mj, data)
        ctx = self.plant_context
        X_WB = self.plant.EvalBodyPoseInWorld(ctx, self.body)
        ours = {"hip axis": self.hip.frame_on_child().CalcPoseInWorld(ctx).translation(),
                "knee axis": self.knee.frame_on_child().CalcPoseInWorld(ctx).translation(),
                f"foot {foot_geom!r}": X_WB.multiply(self.X_BG0.translation())}
        theirs = {"hip axis": data.xanchor[b.hip_id], "knee axis": data.xanchor[b.knee_id],
                  f"foot {foot_geom!r}": data.geom_xpos[b.foot_geom]}
        for what, p in ours.items():
            d = float(np.linalg.norm(np.asarray(p) - theirs[what]))
            if not d <= POSE_TOL:
                said = _relevant(self.warnings, ("frame", "replicate", "include", "body", "joint", "geom"))
                raise DrakeModelError(
                    f"Drake places the {what} of {b.path!r} {d:.3g} m from MuJoCo's at the same pose "
                    f"(> {POSE_TOL:g} m): its MJCF parser reads the file differently"
                    + (f"; Drake warned: {said[:6]}" if said else ""))
        moved = self.plant.GetBodiesKinematicallyAffectedBy([self.hip.index()])
        m_drake = sum(self.plant.get_body(i).default_mass() for i in moved)
        m_mj = b.leg.m1 + b.leg.m2
        if not abs(m_drake - m_mj) <= MASS_TOL * max(m_mj, 1e-12):
            raise DrakeModelError(f"Drake's leg below the hip {b.hip_joint!r} of {b.path!r} weighs "
                                  f"{m_drake:.9g} kg, MuJoCo's {m_mj:.9g} kg: the file's inertials are read "
                                  f"differently (e.g. a mass from geoms)")

    def torques(self, hip_torque: float, knee_torque: float) -> None:
        """The hip and knee torques (N·m, MJCF sign) on the actuation input from t = 0."""
        port = self.plant.get_actuation_input_port()
        port.FixValue(self.plant_context, np.array([hip_torque, knee_torque]))

    def set_penetration(self, eps: float) -> None:
        """Overlap ε (m), its middle kept at the pose's contact point: point contact moves the plane
        up by ε/2 and the foot by ε/2 along the plane's −normal in its body (as MuJoCo's hold);
        hydroelastic keeps the plane and moves the foot by ε (the patch lies on the rigid plane)."""
        from pydrake.math import RigidTransform

        share = self.plane_share
        shift = (1 - share) * eps * self.down_B
        self.X_BG = RigidTransform(self.X_BG0.rotation(), self.X_BG0.translation() + shift)
        source = self.plant.get_source_id()
        self.scene_graph.ChangeShape(self.sg_context, source, self.foot_id, self.shape, self.X_BG)
        self.plane_y = self.plane_z + share * eps
        self.scene_graph.ChangeShape(self.sg_context, source, self.plane_id, self.halfspace,
                                     RigidTransform([0.0, 0.0, self.plane_y]))
        self._set_pose()
        self.eps = eps

    def eps_guess(self, N: float) -> float:
        """A first guess of the pre-load ε for the normal force N (m): :func:`_eps_guess`."""
        return _eps_guess(self.settings, N)

    def foot_force(self) -> tuple[float, float, np.ndarray, int]:
        """(F along the trunk's x, N along z, contact point, contacts): the plane's force on the foot."""
        results = self.plant.get_contact_results_output_port().Eval(self.plant_context)
        force, point, n = _foot_force(results, self.body.index(), self.foot_id)
        return float(force[0]), float(force[2]), point, n

    def foot_x(self) -> float:
        """x of the foot geometry's centre in the world (m), as MuJoCo's hold reads geom_xpos."""
        X = self.plant.EvalBodyPoseInWorld(self.plant_context, self.body)
        return float(X.multiply(self.X_BG.translation())[0])

    def gap(self) -> float:
        """Distance of the foot's lowest point from the plane (m; < 0: penetrating)."""
        X = self.plant.EvalBodyPoseInWorld(self.plant_context, self.body).multiply(self.X_BG)
        axis = X.rotation().col(2)
        z = float(X.translation()[2]) - abs(float(axis[2])) * self.half_length
        return z - self.radius - self.plane_y

    def gravity_torques(self) -> tuple[float, float]:
        """(hip, knee) torques that hold the leg at rest against gravity at the current pose (N·m, MJCF
        sign): −(gravity's generalized force), the quantity MuJoCo's qfrc_bias is at rest."""
        tau = -np.asarray(self.plant.CalcGravityGeneralizedForces(self.plant_context))
        v = (self.hip.velocity_start(), self.knee.velocity_start())
        return float(tau[v[0]]), float(tau[v[1]])


@validate.record
@dataclass(frozen=True)
class DrakeRobotLegResult(RigidComparison):
    """One static hold of a robot's leg in Drake (SI units; the ground's force on the foot, F along the
    trunk's +x, N along the plane's normal), judged as :meth:`legval.sim.robot_leg.RobotLeg.simulate_torques`
    judges MuJoCo's.

    Attributes:
        F, N, sticks, slip_m, creep_m_s, F_rigid, N_rigid, F_start, N_start, penetration,
        in_contact, lost_contact_at, settle_time, hold_time, wall_s, settings: as
        :class:`DrakeStaticResult`. lam: the rigid s·F/(μN) of the torques.
        x, direction, hip_torque, knee_torque (N·m, MJCF sign), q_hip, q_knee (rad): the case.
        warnings: what Drake's MJCF parser ignored in the file. provenance: parameters, versions.
    """

    F: float
    N: float
    sticks: bool
    slip_m: float
    creep_m_s: float
    F_rigid: float
    N_rigid: float
    F_start: float
    N_start: float
    lam: float
    penetration: float
    in_contact: bool
    lost_contact_at: float
    x: float
    direction: int
    hip_torque: float
    knee_torque: float
    q_hip: float
    q_knee: float
    settle_time: float
    hold_time: float
    wall_s: float
    settings: DrakeSettings
    warnings: tuple[str, ...]
    provenance: dict[str, Any]

    @property
    def slip_speed(self) -> float:
        """The hold-window slip speed (m/s), named as in :class:`legval.sim.robot_leg.RobotLegRun`."""
        return self.creep_m_s


@validate.self_checked(leg=validate.Instance(RobotLeg), x=validate.Real(unit="m"))
def robot_leg_plant(leg: RobotLeg, x: float, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
                    contact: DrakeSettings | str = "tamsi", *, direction: int = 1) -> Any:
    """The Drake plant of the hold at the optimum's pose at x (for checks: its
    ``gravity_torques()``, ``warnings``, ``plant``), before any pre-load.

    Raises:
        DrakeModelError: the file as Drake reads it is not the leg MuJoCo binds. Errors of
        :meth:`RobotLeg.max_friction`; InvalidParameterError (the pose outside the joint ranges).
    """
    s = resolve_contact(contact)
    opt = leg.posable_optimum(x, mu, delta, h, direction)
    return _build_robot_plant(leg, opt, s)


def _build_robot_plant(leg: RobotLeg, opt: Any, s: DrakeSettings) -> _RobotPlant:
    """The hold's plant at the optimum's pose; a RuntimeError of Drake while editing the parsed model
    (a weld, a role, Finalize) becomes a :class:`DrakeModelError` with Drake's first line."""
    try:
        return _RobotPlant(leg, float(opt.q_hip), float(opt.q_knee), opt.h, opt.delta, opt.mu, s)
    except RuntimeError as exc:
        first = _first_line(exc)
        raise DrakeModelError(f"Drake cannot build the hold of {leg.binding.path!r}: {first}") from None


@validate.self_checked(leg=validate.Instance(RobotLeg), x=validate.Real(unit="m"),
                       hip_torque=validate.Real(unit="N·m"), knee_torque=validate.Real(unit="N·m"))
def simulate_robot_leg(leg: RobotLeg, x: float, hip_torque: float, knee_torque: float, mu: float = 0.6,
                       delta: float = 0.0, h: float | None = None, contact: DrakeSettings | str = "tamsi", *,
                       direction: int = 1, settle_time: float = SETTLE_TIME, hold_time: float = HOLD_TIME,
                       with_provenance: bool = True) -> DrakeRobotLegResult:
    """Hold a robot's leg in Drake, on its own MJCF read by Drake's parser, in the pose of the
    optimum at x under constant hip and knee torques (N·m, MJCF sign), and judge whether the foot
    sticks — the hold of :meth:`legval.sim.robot_leg.RobotLeg.simulate_torques` in MuJoCo (see
    :class:`_RobotPlant` for the edits), with the pre-load and the verdict of :func:`simulate_static`.

    Raises:
        InvalidParameterError (bad arguments, the pose outside the joint ranges), ModelError (the
        rigid N ≤ 0, contact too soft), DrakeModelError (a file Drake reads differently: a site foot,
        an element it ignores under the leg), SimulationDivergedError, DrakeNotInstalledError.
    """
    tau = (validate.real("hip_torque", hip_torque, unit="N·m"),
           validate.real("knee_torque", knee_torque, unit="N·m"))
    settle_time = validate.real("settle_time", settle_time, lo=0.0, unit="s")
    hold_time = validate.positive("hold_time", hold_time, "s")
    s = resolve_contact(contact)
    check_durations(settle_time, hold_time, s.time_step)
    opt = leg.posable_optimum(x, mu, delta, h, direction)
    F_rig, N_rig = leg.rigid_force(opt, *tau)
    require_pressing(N_rig)
    t0 = time.perf_counter()
    robot = _build_robot_plant(leg, opt, s)
    robot.torques(*tau)
    eps = _preload(robot, N_rig)
    F0, N0, _, _ = robot.foot_force()
    out = _run(robot, settle_time, hold_time)
    wall = time.perf_counter() - t0
    prov = provenance(x=x, hip_torque=tau[0], knee_torque=tau[1], mu=mu, delta=delta, h=opt.h,
                      direction=direction, mjcf=leg.binding.path, foot=leg.binding.foot, drake_settings=s,
                      drake=drake_version()) if with_provenance else {}
    return DrakeRobotLegResult(**out, F_rigid=F_rig, N_rigid=N_rig, F_start=F0, N_start=N0,
                               lam=opt.direction * F_rig / (opt.mu * N_rig), penetration=eps, x=float(x),
                               direction=opt.direction, hip_torque=tau[0], knee_torque=tau[1],
                               q_hip=float(opt.q_hip), q_knee=float(opt.q_knee), wall_s=wall, settings=s,
                               warnings=tuple(robot.warnings), provenance=prov)


@validate.record
@dataclass(frozen=True)
class DrakeRobotLegThreshold:
    """Drake's stick/slip threshold on :meth:`RobotLeg.threshold_path` (rigid: λ = 1), as
    :class:`legval.sim.robot_leg.RobotLegThreshold` has MuJoCo's.

    Attributes:
        x, direction, contact (the Drake preset's name), regime, path, F_star, N_star, lam_optimum,
        lam_stick, lam_slip, held_sticks, runs: as :class:`~legval.sim.robot_leg.RobotLegThreshold`.
        held: the run at :meth:`RobotLeg.held_torques` (None if it diverged or could not start).
        F_sustained: the largest |F| of a holding run on the path (N; NaN if none);
            ratio: F_sustained / |F*|. wall_s: seconds per run (mean).
    """

    x: float
    direction: int
    contact: str
    regime: Any
    path: str
    F_star: float
    N_star: float
    lam_optimum: float
    lam_stick: float
    lam_slip: float
    held_sticks: bool
    held: DrakeRobotLegResult | None
    F_sustained: float
    ratio: float
    wall_s: float
    runs: int


@validate.self_checked(leg=validate.Instance(RobotLeg), x=validate.Real(unit="m"))
def robot_leg_threshold(leg: RobotLeg, x: float, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
                        contact: DrakeSettings | str = "tamsi", *, direction: int = 1, rel_tol: float = 1e-4,
                        span: float = 0.01, lam_min: float = 0.25,
                        lam_max: float = 2.0) -> DrakeRobotLegThreshold:
    """Bisect Drake's stick/slip threshold λ on the torque path of :meth:`RobotLeg.torques_at` to
    ``rel_tol``, by the rules of :meth:`RobotLeg.threshold` (:func:`legval.sim.static.bisect_threshold`:
    the bracket from 1 ± ``span``, moved out geometrically to ``lam_min``/``lam_max``; a diverged run
    or torques with rigid N ≤ 0 count as not holding).

    Raises:
        InvalidParameterError: bad arguments (0 < rel_tol < span < 1, 0 < lam_min < 1 − span,
        1 + span ≤ lam_max ≤ LAM_MAX_CAP), the pose outside the joint ranges. DrakeModelError (the
        file), errors of :meth:`RobotLeg.max_friction`.
    """
    s = resolve_contact(contact)
    span = validate.real("span", span, lo=0.0, hi=1.0, lo_open=True, hi_open=True, unit="")
    rel_tol = validate.real("rel_tol", rel_tol, lo=0.0, hi=span, lo_open=True, unit="")
    lam_min = validate.real("lam_min", lam_min, lo=0.0, hi=1.0 - span, lo_open=True, unit="")
    lam_max = validate.real("lam_max", lam_max, lo=1.0 + span, hi=LAM_MAX_CAP, unit="")
    leg.posable_optimum(x, mu, delta, h, direction)
    opt, path = leg.threshold_path(x, mu, delta, h, direction)
    runs: dict[tuple[float, float], DrakeRobotLegResult | None] = {}
    on_path: set[tuple[float, float]] = set()

    def run(tau: tuple[float, float]) -> DrakeRobotLegResult | None:
        if tau not in runs:
            try:
                runs[tau] = simulate_robot_leg(leg, x, *tau, mu, delta, h, s, direction=direction,
                                               with_provenance=False)
            except (SimulationDivergedError, ModelError) as exc:
                if isinstance(exc, DrakeModelError):
                    raise
                runs[tau] = None
        return runs[tau]

    def holds(lam: float) -> bool:
        tau = leg.torques_at(x, lam, mu, delta, h, direction)
        on_path.add(tau)
        r = run(tau)
        return r is not None and r.sticks

    held = run(leg.held_torques(x, mu, delta, h, direction))
    lo, hi, found = mujoco_static.bisect_threshold(holds, rel_tol=rel_tol, span=span, lam_min=lam_min,
                                                   lam_max=lam_max)
    stick = [r for tau, r in runs.items() if tau in on_path and r is not None and r.sticks]
    F_sus = max((opt.direction * r.F for r in stick), default=math.nan) * opt.direction
    done = [r for r in runs.values() if r is not None]
    nan = math.nan
    return DrakeRobotLegThreshold(
        x=float(x), direction=opt.direction, contact=s.name, regime=opt.regime[()], path=path.description,
        F_star=float(opt.F), N_star=float(opt.N), lam_optimum=path.lam_optimum,
        lam_stick=lo if found else nan, lam_slip=hi if found else nan,
        held_sticks=bool(held is not None and held.sticks), held=held,
        F_sustained=F_sus if found else nan, ratio=F_sus / float(opt.F) if found else nan,
        wall_s=sum(r.wall_s for r in done) / len(done) if done else nan, runs=len(runs))
