"""``legval view SYSTEM``: MuJoCo's interactive viewer with the analytic controller running.

The system runs as its dm_control environment (:mod:`legval.sim.envs`) under the baseline
policy, in real time, inside ``mujoco.viewer.launch_passive``, with MuJoCo's contact-force
visualisation switched on; an episode that ends (time limit, lift-off) starts again. Without a
display it says so as ``legval: error: ...`` and exits with status 2 (use ``--video PATH`` on an
experiment command for a headless video instead); the parameters are checked first, so a bad
parameter is reported the same way with or without a display.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from legval.theory.errors import LegvalError

SYSTEMS = ("leg", "standing", "walking")
#: the episode length (s) of each system when ``--episode`` is not given
EPISODE_S = {"leg": 1.5, "standing": 5.0, "walking": 3.0}


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval view``."""
    from legval.experiments.common.options import positive_real, real

    parser.add_argument("system", choices=SYSTEMS,
                        help="leg: the two-link leg at the optimum M1*, M2* (Bolotnik & Kumakshev); "
                             "standing: the biped on one leg, servo (1.7) (Beletsky & Golubitskaya); "
                             "walking: walking in place, support switching at theta = 0 (§5)")
    from legval.experiments.leg.cases import fig2_leg

    leg = parser.add_argument_group("leg (defaults: the Fig. 2 leg with l2 = 0.17 m)")
    fig2 = fig2_leg()
    for name, what in (("l1", "thigh length, m"), ("l2", "shank length, m"), ("m1", "thigh mass, kg"),
                       ("m2", "shank mass, kg"), ("mu", "friction coefficient, dimensionless"),
                       ("h", "hip height above the plane, m"), ("M1max", "hip torque limit, N·m"),
                       ("M2max", "knee torque limit, N·m"), ("delta", "plane inclination, rad"),
                       ("x", "foot position, m")):
        default = 0.05 if name == "x" else getattr(fig2, name)
        leg.add_argument(f"--{name}", type=real, default=default, metavar="V",
                         help=f"{what} (default: %(default)s)")
    leg.add_argument("--gamma", type=int, choices=(-1, 1), default=1,
                     help="knee bend (1.22), +1 or -1 (default: %(default)s)")
    bip = parser.add_argument_group("standing (defaults: a type-a biped, started 0.1 rad off the lower "
                                    "equilibrium)")
    for name, default, what in (("M", 10.0, "body mass, kg"), ("rho", 0.125, "leg length, m"),
                                ("J_C", 0.15625, "body moment of inertia about C, kg·m²"),
                                ("d", 0.03125, "offset of the centre of mass, m"),
                                ("H", 0.1875, "hip height, m"),
                                ("omega0", 0.0, "initial angular velocity, rad/s")):
        bip.add_argument(f"--{name}", type=real, default=default, metavar="V",
                         help=f"{what} (default: %(default)s)")
    bip.add_argument("--theta0", type=real, default=None, metavar="RAD",
                     help="initial angle, rad (default: 0.1 rad above the lower equilibrium)")
    walk = parser.add_argument_group("walking (the standing biped's M, rho, J_C, d, H are not used)")
    walk.add_argument("--type", default="4", choices=("1", "2", "3", "4"),
                      help="controllability type of legval.experiments.biped.cases.TYPE_SETS (rho = 0.4 m) "
                           "(default: %(default)s)")
    walk.add_argument("--fraction", type=real, default=0.4, metavar="V",
                      help="theta' at the switch as a fraction of its largest value, dimensionless "
                           "(default: %(default)s)")
    parser.add_argument("--episode", type=positive_real, default=None, metavar="S",
                        help="episode length before it restarts, s (default: "
                             + ", ".join(f"{v:g} {k}" for k, v in EPISODE_S.items()) + ")")


class NoDisplayError(LegvalError):
    """The interactive viewer was asked for where no window can be opened."""


def has_display() -> bool:
    """Whether an interactive window can be opened (X11 or Wayland on Linux; always elsewhere)."""
    if sys.platform.startswith("linux"):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def _episode(args: argparse.Namespace) -> float:
    return EPISODE_S[args.system] if args.episode is None else args.episode


def env_and_policy(args: argparse.Namespace):
    from legval.sim import envs

    if args.system == "leg":
        from legval.theory.static_force import LegParams

        p = LegParams.uniform_rods(l1=args.l1, l2=args.l2, m1=args.m1, m2=args.m2, mu=args.mu, h=args.h,
                                   M1max=args.M1max, M2max=args.M2max, delta=args.delta)
        env = envs.static_leg(p, args.x, args.gamma, time_limit=_episode(args))
        return env, envs.leg_baseline(env)
    if args.system == "walking":
        from legval.experiments.biped.cases import TYPE_SETS, si_params
        from legval.theory import walking

        j, delta, h = TYPE_SETS[args.type]
        p = si_params(j, delta, h)
        w0 = args.fraction * walking.boundary(j, delta, h).omega_switch / p.time_scale
        env = envs.walking(p, w0, time_limit=_episode(args))
        return env, envs.walking_baseline(env)
    from legval.sim.biped import lower_equilibrium
    from legval.theory.standing import BipedParams

    p = BipedParams(args.M, args.rho, args.J_C, args.d, args.H)
    theta0 = lower_equilibrium(p) + 0.1 if args.theta0 is None else args.theta0
    env = envs.standing(p, theta0, args.omega0, time_limit=_episode(args))
    return env, envs.standing_baseline(env)


def run_cli(args: argparse.Namespace) -> int:
    """Open the viewer.

    Raises:
        LegvalError: a bad parameter (checked first), then :class:`NoDisplayError` without a display;
            the command line prints either as one ``legval: error:`` line, exit code 2.
    """
    env, policy = env_and_policy(args)  # bad parameters raise LegvalError: one line from the CLI
    if not has_display():
        raise NoDisplayError("legval view needs a display (DISPLAY and WAYLAND_DISPLAY are unset); for a "
                             "headless video use --video PATH on an experiment command")
    import mujoco
    import mujoco.viewer

    m, d = env.physics.model.ptr, env.physics.data.ptr
    ts = env.reset()
    with mujoco.viewer.launch_passive(m, d) as viewer:
        viewer.opt.flags[mujoco.mjtVisFlag.mjVIS_CONTACTPOINT] = True
        viewer.opt.flags[mujoco.mjtVisFlag.mjVIS_CONTACTFORCE] = True
        start, t0 = time.perf_counter(), d.time
        while viewer.is_running():
            ts = env.reset() if ts.last() else env.step(policy(ts))
            if ts.first():
                start, t0 = time.perf_counter(), d.time
            lag = (d.time - t0) - (time.perf_counter() - start)
            if lag > 0.01:  # real time: sync the window ~100 times per sim second
                viewer.sync()
                time.sleep(lag)
    return 0
