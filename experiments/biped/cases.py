"""The parameter sets of Beletsky & Golubitskaya, defined once for every biped experiment.

The standing sets (portraits а and г of Figs. 2/3, SI) with their oscillation amplitudes, the
a-small biped the videos and the viewer use, one (j, δ, h) per type 1°–4° of the region of
controllability (§5, Fig. 9), the conversion :func:`si_params` from (j, δ, h) to SI, and the
bodies of the spatial walk (§5, last paragraph; :func:`spatial_body`).
"""

from __future__ import annotations

from typing import Any

from legval.theory import standing, walking

#: parameter sets (SI) with the amplitudes (rad below θ₁°) of their oscillation runs; portraits
#: а and г of Fig. 2/3 (checked with standing.classify when the command runs)
PARAMETER_SETS: dict[str, tuple[standing.BipedParams, tuple[float, ...]]] = {
    "a-small": (standing.BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875), (0.1, 0.2, 0.4)),
    "a-medium": (standing.BipedParams(10.0, 0.5, 2.5, 0.125, 0.75), (0.1, 0.2, 0.4)),
    "a-heavy": (standing.BipedParams(60.0, 0.4, 4.8, 0.2, 0.48), (0.1, 0.2, 0.4)),
    "g-wide": (standing.BipedParams(10.0, 0.5, 2.5, 0.475, 0.9), (0.1, 0.2, 0.3)),
    "g-narrow": (standing.BipedParams(10.0, 0.25, 0.1875, 0.225, 0.25), (0.05, 0.1)),
}
#: one parameter set (j, δ, h) per type of the region of controllability (Fig. 9)
TYPE_SETS: dict[str, tuple[float, float, float]] = {
    "1": (2.0, 0.5, 1.0),
    "2": (10.0, 2.5, 1.5),
    "3": (2.0, 1.5, 1.0),
    "4": (2.0, 3.0, 1.0),
}


def si_params(j: float, delta: float, h: float, M: float = 10.0, rho: float = 0.4, **kw: Any
              ) -> standing.BipedParams:
    """BipedParams (SI) with the nondimensional (j, δ, h) of (1.1): J_C = (j − 1)Mρ², d = δρ, H = hρ."""
    return standing.BipedParams(M, rho, (j - 1) * M * rho**2, delta * rho, h * rho, **kw)


def small_a_biped(mu: float = 10.0) -> standing.BipedParams:
    """The set "a-small" (portrait а: r < j, δ < 1): M = 10 kg, ρ = 0.125 m, J_C = 0.15625 kg m²,
    d = 0.03125 m, H = 0.1875 m, with friction μ; the lower equilibrium's period is 0.51 s."""
    return PARAMETER_SETS["a-small"][0].replace(mu=mu)


# the spatial walk (§5, last paragraph): M = 10 kg, ρ = 0.4 m, H = ρ
SPATIAL_M, SPATIAL_RHO = 10.0, 0.4
#: the bodies: label -> (j, δ, h, ω0 as a fraction of the region's switching speed); M = 10 kg,
#: ρ = 0.4 m, H = ρ (h = 1). Type 1° is the body of the targets (d = 0.2 m); type 4° needs δ > 1
#: (d = 0.48 m); "j=1.1" is the type-1° body with J_C = 0.1 Mρ², walked with the j = 1 laws
SPATIAL_BODIES: dict[str, tuple[float, float, float, float]] = {
    "1": (1.0, 0.5, 1.0, 0.575),
    "4": (1.0, 1.2, 1.0, 0.6),
    "j=1.1": (1.1, 0.5, 1.0, 0.575),
}


def spatial_body(label: str) -> tuple[standing.BipedParams, float]:
    """(BipedParams, ω0 in rad/s) of a body of :data:`SPATIAL_BODIES`."""
    j, delta, h, frac = SPATIAL_BODIES[label]
    m, rho = SPATIAL_M, SPATIAL_RHO
    params = standing.BipedParams(m, rho, (j - 1.0) * m * rho**2, delta * rho, h * rho)
    law = params.replace(J_C=0.0)
    w = frac * walking.boundary(1.0, delta, h).omega_switch   # the j = 1 laws' region
    return params, w / law.time_scale
