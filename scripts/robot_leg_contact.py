"""Which of a robot file's own contact settings make its foot creep at the traction limit.

On legval's quadruped (models/quadruped_leg.xml, foot FR, μ = 0.6, δ = 0) the optimum is held under
``contact="shipped"`` (everything as the file has it) and under variants that change one thing back
towards legval's settings: the noslip post-solver on (legval's iterations and tolerance), the hip and
knee made ideal (no friction loss, no damping), the foot's solref/solimp set to legval's. For each,
at a few λ = F/(μN) on the threshold path (the rigid statics (1.20)), it prints whether the foot held
and its slip speed over the hold window. The table in docs/contact-model.md ("A robot's own contact
settings") is this script's output:

    python scripts/robot_leg_contact.py [--x 0.0] [--direction 1]
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

import mujoco

from legval import RobotLeg
from legval.models import model_path
from legval.models.leg import CHOSEN


def _noslip(model: mujoco.MjModel) -> None:
    model.opt.noslip_iterations = CHOSEN.noslip_iterations
    model.opt.noslip_tolerance = CHOSEN.noslip_tolerance


def _ideal_joints(model: mujoco.MjModel) -> None:
    model.dof_frictionloss[:] = 0.0
    model.dof_damping[:] = 0.0


def _solref(model: mujoco.MjModel) -> None:
    model.geom_solref[:] = CHOSEN.solref
    model.geom_solimp[:] = CHOSEN.solimp


def _noslip_ideal(model: mujoco.MjModel) -> None:
    _noslip(model)
    _ideal_joints(model)


def _all(model: mujoco.MjModel) -> None:
    for f in (_noslip, _ideal_joints, _solref):
        f(model)


VARIANTS: dict[str, Callable[[mujoco.MjModel], None] | None] = {
    "shipped": None,
    "shipped + noslip": _noslip,
    "shipped, ideal joints": _ideal_joints,
    "shipped, legval solref/solimp": _solref,
    "shipped + noslip, ideal joints": _noslip_ideal,
    "shipped + all three": _all,
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--x", type=float, default=0.0, help="contact position (m)")
    ap.add_argument("--direction", type=int, default=1)
    args = ap.parse_args()
    leg = RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), foot="FR")
    print(f"{leg!r}; x = {args.x} m, direction {args.direction}; mujoco {mujoco.__version__}")
    print("| variant | " + " | ".join(f"λ = {lam}" for lam in (0.25, 0.5, 0.9, 0.99, 1.01)) + " |")
    print("|---" * 6 + "|")
    for name, edit in VARIANTS.items():
        cells = []
        for lam in (0.25, 0.5, 0.9, 0.99, 1.01):
            tau = leg.torques_at(args.x, lam, direction=args.direction)
            r = leg.simulate_torques(args.x, *tau, contact="shipped", direction=args.direction, edit=edit)
            cells.append(f"{'held' if r.sticks else 'crept'} {r.slip_speed:.2g} m/s")
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
