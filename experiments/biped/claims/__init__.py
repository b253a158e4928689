"""``legval claims standing``: the stated results of Beletsky & Golubitskaya §2–§4 as a ledger,
with the closing claim of §5 on the spatial walk.

Each claim is checked on random parameter samples (j, δ, h) drawn with the fixed seed
:data:`SEED` from the box j ∈ [1, 4], δ ∈ [0, 2.5], h ∈ [0.02, 4] (then restricted to the
claim's hypothesis: δ < 1, r > j, strip 2°, ...), plus stated grids where a claim is about a
region. The oracles are independent of the printed formulas: stability from the eigenvalues of
the numerically linearized (1.2); critical angles from a root solve of Φ = 0; the finite speed
and acceleration on θ'(c*₂, θ) from the first integral (1.4) evaluated beside θ*₂; the κ roots
by solving the quadratic numerator of (3.4); connectivity of R_z > 0 by labelling a grid mask.

Numerical resolution, stated once: orderings of angles are decided with a margin ANGLE_TOL
(1e-9 rad) and samples within BOUNDARY_TOL (1e-6) of a surface that changes the claim's
hypothesis are dropped (their number is reported); limits at θ*₂ use ε = 1e-3 with Richardson
extrapolation (≈1e-6 relative); the linearization uses central differences with step 1e-6
(≈1e-9 relative). A claim whose printed formula disagrees beyond these resolutions by orders of
magnitude is CONTRADICTED, with the counterexample and the corrected formula in the evidence.

Beyond the paper: the friction the foot needs, |R_y|/R_z, along lift-off trajectories
(:func:`legval.theory.standing_atlas.friction_demand`,
:func:`legval.theory.standing_atlas.slip_or_liftoff`).

The claims live in one module per section of the paper, registered in the paper's order by
:data:`SECTIONS`: :mod:`.section2`, :mod:`.section3`, :mod:`.section4` (with the two claims of §2
and §3 that integrate (1.2) in time), :mod:`.friction` (beyond the paper), :mod:`.section5` (the
spatial walk); the samples and oracles they share are in :mod:`.oracles`.
"""

from __future__ import annotations

import argparse

from legval.experiments.biped.claims import friction, section2, section3, section4, section5
from legval.experiments.biped.claims.oracles import (
    ANGLE_TOL,
    BOUNDARY_TOL,
    BOX,
    EPS_LIMIT,
    FD_STEP,
    N_SAMPLES,
    PAPER,
    SEED,
    accel_at_theta2,
    deltas_12,
    f_of,
    f_roots,
    failures,
    h_curve,
    is_centre,
    jacobian_eigs,
    lower_equilibrium,
    phi_roots,
    restrict,
    samples,
    speed_sq_at_theta2,
    tally,
)
from legval.experiments.biped.claims.section2 import accel_formula_check, stability_criterion_check
from legval.experiments.biped.claims.section3 import h_min_check
from legval.experiments.biped.claims.section4 import hits_critical, rz_region_topology
from legval.experiments.biped.claims.section5 import SPATIAL_CASES, SPATIAL_PLACEMENTS
from legval.experiments.common.ledger import Ledger, Verdict, ledger_cli

#: the sections in the paper's order: the ledger lists their claims in this order
SECTIONS = (section2, section3, section4, friction, section5)

LEDGER = Ledger(PAPER, [c for s in SECTIONS for c in s.CLAIMS.claims])


def configure(parser: argparse.ArgumentParser) -> None:
    """``legval claims standing`` has no options of its own (samples are fixed by SEED)."""


def run_cli(args: argparse.Namespace) -> int:
    """Entry point of ``legval claims standing``."""
    return ledger_cli(LEDGER, args)


__all__ = ["ANGLE_TOL", "BOUNDARY_TOL", "BOX", "EPS_LIMIT", "FD_STEP", "LEDGER", "N_SAMPLES", "PAPER",
           "SECTIONS", "SEED", "SPATIAL_CASES", "SPATIAL_PLACEMENTS", "Verdict", "accel_at_theta2",
           "accel_formula_check", "configure", "deltas_12", "f_of", "f_roots", "failures", "h_curve",
           "h_min_check", "hits_critical", "is_centre", "jacobian_eigs", "lower_equilibrium", "phi_roots",
           "restrict", "run_cli", "rz_region_topology", "samples", "speed_sq_at_theta2",
           "stability_criterion_check", "tally"]
