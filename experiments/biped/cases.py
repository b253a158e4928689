"""The parameter sets of Beletsky & Golubitskaya, defined once for every biped experiment.

The standing sets (portraits а and г of Figs. 2/3, SI) with their oscillation amplitudes, the
a-small biped the videos and the viewer use, one (j, δ, h) per type 1°–4° of the region of
controllability (§5, Fig. 9), and the conversion :func:`si_params` from (j, δ, h) to SI.
"""

from __future__ import annotations

from typing import Any

from legval.theory import standing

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
