"""One type for the MuJoCo contact and integration settings of every model (leg and biped).

The settings decide how closely MuJoCo's soft contacts reproduce the papers' rigid Coulomb
contacts; they are reported with every result and their effect is measured in
docs/contact-model.md. Integrators and cones are spelled as in MJCF: ``"Euler"``, ``"RK4"``,
``"implicit"``, ``"implicitfast"``; ``"elliptic"``, ``"pyramidal"``.

The defaults are the biped's chosen settings (``models/biped.xml``); the leg's presets are read
from ``models/two_link_leg.xml`` (:data:`legval.models.leg.CHOSEN`, :data:`legval.models.leg.DEFAULT`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco

from legval.theory import validate
from legval.theory.errors import InvalidParameterError

#: MJCF spelling -> MuJoCo enum
INTEGRATORS = {"Euler": mujoco.mjtIntegrator.mjINT_EULER, "RK4": mujoco.mjtIntegrator.mjINT_RK4,
               "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
               "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}
CONES = {"elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC, "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL}


#: largest accepted time step (s): MuJoCo's default 2 ms is the coarsest preset; 10 ms leaves room
#: for studies while refusing steps no contact of these models resolves
MAX_TIMESTEP = 0.01
#: largest accepted solver iteration count (per step); the presets use 100
MAX_ITERATIONS = 100_000


@dataclass(frozen=True)
class ContactSettings:
    """MuJoCo contact/integration settings of a model (reported with every result).

    Attributes:
        name: a label reported with the result (``"chosen"``, ``"default"``, ...).
        timestep: integration step (s).
        integrator: ``"Euler"``, ``"RK4"``, ``"implicit"`` or ``"implicitfast"``.
        cone: ``"elliptic"`` or ``"pyramidal"`` friction cone.
        impratio: friction-to-normal constraint impedance ratio (-).
        solref: (time constant s, damping ratio -) of the foot and floor/plane geoms.
        solimp: (dmin, dmax, width m, midpoint, power) impedance of those geoms.
        noslip_iterations: iterations of MuJoCo's noslip post-solver (0 = off).
        noslip_tolerance: noslip solver tolerance (-).
        tolerance: main solver tolerance (-). iterations: main solver iteration cap.
        foot_radius: radius r of the sphere foot (m); its lowest point is the paper's contact point.
        lateral_slide: (two-link leg) keep the foot's slide along the hinge axis, an extra DOF
            carrying no load that lets noslip enforce stiction in a planar model.
    """

    name: str = "chosen"
    timestep: float = 1e-4
    integrator: str = "implicitfast"
    cone: str = "elliptic"
    impratio: float = 100.0
    solref: tuple[float, float] = (5e-4, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.9999, 0.9999, 5e-4, 0.5, 2.0)
    noslip_iterations: int = 0
    noslip_tolerance: float = 1e-6
    tolerance: float = 1e-12
    iterations: int = 100
    foot_radius: float = 0.01
    lateral_slide: bool = False

    def __post_init__(self) -> None:
        if self.cone not in CONES:
            raise InvalidParameterError(
                f"ContactSettings.cone must be one of {sorted(CONES)}; got {self.cone!r}")
        if self.integrator not in INTEGRATORS:
            raise InvalidParameterError(
                f"ContactSettings.integrator must be one of {sorted(INTEGRATORS)}; got {self.integrator!r}")
        for name in ("impratio", "timestep", "foot_radius", "tolerance", "noslip_tolerance"):
            validate.store(self, name, validate.positive(f"ContactSettings.{name}", getattr(self, name)))
        if not self.timestep <= MAX_TIMESTEP:
            raise InvalidParameterError(
                f"ContactSettings.timestep must be <= {MAX_TIMESTEP} s; got {self.timestep!r}")
        validate.store(self, "iterations", validate.count("ContactSettings.iterations", self.iterations,
                                                          lo=1, hi=MAX_ITERATIONS))
        validate.store(self, "noslip_iterations", validate.count(
            "ContactSettings.noslip_iterations", self.noslip_iterations, lo=0, hi=MAX_ITERATIONS))
        for name, size in (("solref", 2), ("solimp", 5)):
            value = getattr(self, name)
            if not (isinstance(value, tuple | list) and len(value) == size):
                raise InvalidParameterError(
                    f"ContactSettings.{name} must be a sequence of {size} numbers; got {value!r}")
            validate.store(self, name, tuple(validate.real(f"ContactSettings.{name}[{i}]", v)
                                             for i, v in enumerate(value)))
        validate.store(self, "lateral_slide",
                       validate.flag("ContactSettings.lateral_slide", self.lateral_slide))

    def replace(self, **changes: object) -> ContactSettings:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def mujoco_default(cls) -> ContactSettings:
        """The biped with MuJoCo's own contact defaults (dt 2 ms, Euler, pyramidal cone, impratio 1,
        solref 0.02 1, solimp 0.9 0.95 0.001 0.5 2); solver tolerance and iterations stay the biped's."""
        return cls(name="mujoco-default", timestep=0.002, integrator="Euler", cone="pyramidal", impratio=1.0,
                   solref=(0.02, 1.0), solimp=(0.9, 0.95, 0.001, 0.5, 2.0))

    def apply(self, spec: mujoco.MjSpec) -> None:
        """Write the solver and integration options into ``spec.option`` (geoms are the builders')."""
        opt = spec.option
        opt.timestep = self.timestep
        opt.integrator = INTEGRATORS[self.integrator]
        opt.cone = CONES[self.cone]
        opt.impratio = self.impratio
        opt.noslip_iterations = self.noslip_iterations
        opt.noslip_tolerance = self.noslip_tolerance
        opt.tolerance = self.tolerance
        opt.iterations = self.iterations


def settings_from_spec(spec: mujoco.MjSpec, name: str, geom: str | None, lateral_slide: bool,
                       foot_radius: float) -> ContactSettings:
    """The settings a spec holds: its options and the solref/solimp of geom ``geom`` (None: a fresh
    geom, i.e. MuJoCo's defaults)."""
    opt = spec.option
    g = spec.geom(geom) if geom is not None else spec.worldbody.add_geom()
    integ = {v: k for k, v in INTEGRATORS.items()}[mujoco.mjtIntegrator(opt.integrator)]
    cone = {v: k for k, v in CONES.items()}[mujoco.mjtCone(opt.cone)]
    return ContactSettings(
        name=name, cone=cone, impratio=float(opt.impratio),
        solref=tuple(float(v) for v in g.solref), solimp=tuple(float(v) for v in g.solimp),
        noslip_iterations=int(opt.noslip_iterations), timestep=float(opt.timestep), integrator=integ,
        lateral_slide=lateral_slide, foot_radius=foot_radius, tolerance=float(opt.tolerance),
        iterations=int(opt.iterations), noslip_tolerance=float(opt.noslip_tolerance))
