"""Measure what the spatial biped's model choices do to the walk (not a timed test).

    python scripts/spatial_walk_study.py --out out/spatial_mechanism.json [--jobs 2]

The type-1° body of ``legval spatial`` (M = 10 kg, ρ = 0.4 m, d = 0.2 m, H = 0.4 m: j = 1, δ = 0.5,
h = 1; θ'(0) = 0.2 per unit τ) walks 6 switches at 0.5 m/s with one thing changed at a time from
:data:`legval.models.biped_3d.SPATIAL_CONTACT` and the builder's defaults: the foot radius
(1 cm vs 0.5 mm), the lateral inertia Ixx/(Mρ²) (1e-8, 1e-4 vs 1e-6), the orientation inertia
Iyy = Izz (0.01, 1 vs 0.1 Mρ²), the leg mass (1e-4 vs 1e-3 M), the share of the leg mass at the foot
(0.1 vs 0.5), the time step (50 µs vs 0.1 ms) and solimp dmax (0.9995 vs 0.999). The speeds, the
types and the j = 1.1 body are ``legval spatial``'s.
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from legval.experiments.biped.cases import spatial_body
from legval.models.biped_3d import SPATIAL_CONTACT
from legval.sim.spatial_walking import simulate_spatial_walking

SPEED, N = 0.5, 6
M, RHO = 10.0, 0.4
VARIANTS = [
    ("reference", {}, {}),
    ("foot r = 1 cm", {"contact": SPATIAL_CONTACT.replace(foot_radius=0.01)}, {}),
    ("Ixx = 1e-8 M rho^2", {"allow_inertia": True}, {"J_C": 1e-8 * M * RHO**2}),
    ("Ixx = 1e-4 M rho^2", {"allow_inertia": True}, {"J_C": 1e-4 * M * RHO**2}),
    ("Iyy = Izz = 0.01 M rho^2", {"orientation_inertia": 0.01}, {}),
    ("Iyy = Izz = 1 M rho^2", {"orientation_inertia": 1.0}, {}),
    ("leg mass 1e-4 M", {}, {"leg_mass": 1e-4 * M}),
    ("foot share 0.1", {"foot_share": 0.1}, {}),
    ("dt 50 us", {"contact": SPATIAL_CONTACT.replace(timestep=5e-5, solref=(2.5e-4, 1.0))}, {}),
    ("dmax 0.9995", {"contact": SPATIAL_CONTACT.replace(solimp=(0.9995, 0.9995, 5e-4, 0.5, 2.0))}, {}),
]


def run_case(variant: tuple[str, dict, dict]) -> dict:
    name, kw, change = variant
    params, omega0 = spatial_body("1")
    params = params.replace(**change)
    row = {"name": name}
    try:
        r = simulate_spatial_walking(params, omega0, SPEED, N, **kw)
    except ValueError as exc:
        return row | {"error": f"{type(exc).__name__}: {exc}"}
    return row | {
        "fell": r.fell, "n_switches": r.n_switches, "period_rel_err": r.period / r.period_theory - 1,
        "speed_rel_err": r.forward_speed / SPEED - 1, "max_abs_yaw_rad": float(np.max(np.abs(r.yaw))),
        "friction_used": r.friction_used, "friction_theory": r.gait.friction_at_speed,
        "feedback_share": r.feedback_share, "hip_drift_m": r.hip_drift,
        "max_abs_hip_x_Nm": float(np.nanmax(np.abs(r.support_ctrl[:, 0]))),
        "max_abs_hip_y_Nm": float(np.nanmax(np.abs(r.support_ctrl[:, 1]))),
        "max_knee_N": float(np.nanmax(r.support_ctrl[:, 2]))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/spatial_mechanism.json"))
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run_case, VARIANTS))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rows, indent=2, default=float))
    print(json.dumps(rows, indent=2, default=float))


if __name__ == "__main__":
    main()
