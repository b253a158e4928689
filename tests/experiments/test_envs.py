"""dm_control environments (legval.sim.envs): with the analytic baselines an episode gives
the same numbers as the corresponding simulate_* function."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.sim import envs
from legval.sim.static import held_optimum, simulate_static, torques_on_path
from legval.theory.errors import InvalidParameterError, ModelError, UnreachableFootError
from legval.theory.static_force import LegParams

#: observed bit-identical (the env makes the same MuJoCo calls in the same order as
#: sim.static); 1e-12 relative leaves room only for a reordering of the same operations
SAME = 1e-12

LEGS = {
    "fig2-massless-gamma+": (LegParams.uniform_rods(l1=0.15, l2=0.17, m1=0.0, m2=0.0, mu=0.2, h=0.24,
                                                    M1max=43.0, M2max=8.6), 0.05, 1),
    "heavy-inclined-gamma-": (LegParams.uniform_rods(l1=0.15, l2=0.19, m1=0.6, m2=0.4, mu=0.5, h=0.24,
                                                     M1max=43.0, M2max=10.0, delta=0.1), -0.03, -1),
}


@pytest.mark.parametrize("case", LEGS, ids=list(LEGS))
def test_leg_episode_matches_simulate_static(case):
    p, x, gamma = LEGS[case]
    env = envs.static_leg(p, x, gamma)  # time limit = sim.static's settle + hold (1.5 s)
    ep = envs.run_episode(env, envs.leg_baseline(env))
    held = held_optimum(p, x, gamma)  # the baseline's torques: the optimum as every static run takes it
    r = simulate_static(p, x, gamma, float(held.M1), float(held.M2))
    dt = env.physics.model.ptr.opt.timestep
    n = round((r.run.settle_time + r.run.hold_time) / dt)
    assert len(ep.actions) == n, f"{len(ep.actions)} steps, simulate_static ran {n}"
    assert_allclose(ep.observations["contact_force"][-1], [r.F, r.N], rtol=SAME,
                    err_msg="final (F, N): env vs simulate_static")
    # the foot holds in both (true stiction: noslip + lateral DOF, docs/contact-model.md), and the
    # env pays F at the end; slip over the hold window agrees to 1e-12 m/s (both ~0)
    k_hold = round(r.run.settle_time / dt)
    dx = ep.observations["foot_slip"][:, 0]
    assert r.sticks and ep.rewards[-1] == ep.observations["contact_force"][-1, 0]
    assert abs(abs(dx[-1] - dx[k_hold]) / r.run.hold_time - r.slip_speed) <= 1e-12


def test_leg_past_the_optimum_slips_in_both():
    p, x, gamma = LEGS["fig2-massless-gamma+"]
    M = torques_on_path(p, x, gamma, 1.03)  # rigid F/(mu N) = 1.03: outside the cone (2.3)
    env = envs.static_leg(p, x, gamma, preload_torques=M)
    ep = envs.run_episode(env, lambda ts: np.array(M))  # a custom (constant) policy
    r = simulate_static(p, x, gamma, *M)
    assert not r.sticks
    # the env stops paying once the foot slides: most of the episode earns nothing
    assert np.mean(ep.rewards == 0.0) > 0.9, np.mean(ep.rewards == 0.0)


def test_leg_action_spec_is_the_torque_box():
    p, x, gamma = LEGS["fig2-massless-gamma+"]
    spec = envs.static_leg(p, x, gamma, time_limit=0.01).action_spec()
    assert_allclose(spec.maximum, [p.M1max, p.M2max], rtol=0, err_msg="torque box (2.1)")
    assert_allclose(spec.minimum, [-p.M1max, -p.M2max], rtol=0, err_msg="torque box (2.1)")


def test_divergence_is_a_typed_error():
    from legval.theory.errors import SimulationDivergedError

    p, x, gamma = LEGS["fig2-massless-gamma+"]
    env = envs.static_leg(p, x, gamma, time_limit=0.01)
    env.reset()
    # 1e12 N m is a "huge value" to MuJoCo (mjWARN_BADCTRL); set on the physics directly (the env's
    # step refuses it: outside the box), dm_control's PhysicsError becomes legval's
    env.physics.set_control(np.array([1e12, -1e12]))
    with pytest.raises(SimulationDivergedError, match="diverged"):
        env.physics.step()


def test_leg_action_outside_the_box_is_refused_not_rewarded():
    p, x, gamma = LEGS["fig2-massless-gamma+"]
    env = envs.static_leg(p, x, gamma, time_limit=0.01)
    env.reset()
    # twice the box (2.1): once applied, and paid more than the optimum of Problem 2.1
    with pytest.raises(InvalidParameterError, match=r"action\[0\] = 86.* outside the action spec"):
        env.step(np.array([2 * p.M1max, 2 * p.M2max]))
    with pytest.raises(InvalidParameterError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(InvalidParameterError, match=r"action\[1\] = nan"):
        env.step(np.array([0.0, np.nan]))
    # the corners of the box itself are admissible: a step, a finite reward
    ts = env.step(np.array([p.M1max, -p.M2max]))
    assert ts.reward is not None and math.isfinite(ts.reward)


def test_leg_bad_input_is_typed():
    p, _, gamma = LEGS["fig2-massless-gamma+"]
    with pytest.raises(UnreachableFootError):
        envs.static_leg(p, 1.0, gamma)  # 1 m > l1 + l2: (1.24)
    with pytest.raises(InvalidParameterError, match="time_limit"):
        envs.static_leg(p, 0.05, gamma, time_limit=-1.0)
    with pytest.raises(InvalidParameterError, match="time_limit"):
        envs.static_leg(p, 0.05, gamma, time_limit=math.inf)


# --------------------------------------------------------------------------------------------
# The standing biped
# --------------------------------------------------------------------------------------------

def _small_a(mu: float = 10.0):
    from legval.theory.standing import BipedParams

    return BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875, mu=mu)  # portrait а, period 0.51 s


def test_standing_episode_matches_simulate_standing():
    from legval.sim.biped import lower_equilibrium, simulate_standing

    p = _small_a()
    theta0 = lower_equilibrium(p) - 0.2  # rad: 0.2 rad below the stable lower equilibrium
    r = simulate_standing(p, theta0, 0.0, 0.05)
    env = envs.standing(p, theta0, 0.0, time_limit=0.05)
    ep = envs.run_episode(env, envs.standing_baseline(env))
    n = min(len(r.t), len(ep.time))
    assert n >= 499 and abs(len(r.t) - len(ep.time)) <= 1, (len(r.t), len(ep.time))  # 0.05 s / 0.1 ms
    assert_allclose(ep.time[:n], r.t[:n], rtol=SAME, atol=1e-15, err_msg="time")
    assert_allclose(ep.observations["theta"][:n], r.theta[:n], rtol=SAME, err_msg="theta(t)")
    assert_allclose(ep.observations["omega"][:n], r.omega[:n], rtol=SAME, err_msg="theta'(t)")
    # contact_forces at step k+1 are those solved at state k, as simulate_standing records them
    mg = p.M * p.g
    sup = ep.observations["contact_forces"][1:, 0] / mg
    assert_allclose(sup[:n - 1, 1], r.Rz[:n - 1], rtol=SAME, err_msg="R_z(t)")
    assert_allclose(sup[:n - 1, 0], r.Ry[:n - 1], rtol=SAME, atol=1e-15, err_msg="R_y(t)")
    assert np.all(ep.rewards == 1.0) and np.all(ep.observations["contact_forces"][:, 1] == 0.0), \
        "the support foot stays loaded and the swing foot never touches"


def test_standing_episode_ends_at_liftoff():
    from legval.sim.biped import simulate_standing
    from legval.theory import standing

    p = _small_a(mu=500.0)  # friction high enough not to slip before lifting off
    w0 = float(standing.to_si(p, omega=0.5).omega)  # rad/s: tau-units 0.5, R_z(0) = 0.46
    r = simulate_standing(p, -math.pi / 2, w0, 0.5)
    env = envs.standing(p, -math.pi / 2, w0, time_limit=0.5)
    ep = envs.run_episode(env, envs.standing_baseline(env))
    assert r.liftoff_time is not None and ep.discounts[-1] == 0.0, "no lift-off / the episode did not end"
    dt = env.physics.model.ptr.opt.timestep
    t_obs = ep.time[-1] - dt  # the state whose solved normal force was the first <= 0
    # simulate_standing interpolates the zero of F_Z between the last two samples: within one step
    assert t_obs - dt - 1e-12 <= r.liftoff_time <= t_obs + 1e-12, (r.liftoff_time, t_obs)


def test_standing_start_outside_the_servo_region_is_typed():
    from legval.theory.errors import LiftOffAtStartError

    with pytest.raises(LiftOffAtStartError):
        envs.standing(_small_a(), -math.pi / 2, 500.0)  # huge theta': R_z(0) <= 0 (1.8)


# --------------------------------------------------------------------------------------------
# The walking biped
# --------------------------------------------------------------------------------------------

def test_walking_episode_matches_simulate_walking():
    from legval.experiments.biped.cases import TYPE_SETS, si_params
    from legval.sim.walking import simulate_walking
    from legval.theory import walking

    j, delta, h = TYPE_SETS["4"]  # controllability type 4°, rho = 0.1 m keeps the steps short
    p = si_params(j, delta, h, rho=0.1)
    w = 0.4 * walking.boundary(j, delta, h).omega_switch / p.time_scale  # rad/s: 0.4 of the limit
    r = simulate_walking(p, w, 2)
    dt = 1e-4  # s: models.biped's chosen timestep
    env = envs.walking(p, w, time_limit=float(r.t[-1]) + dt)  # up to the step of the 2nd switch
    ep = envs.run_episode(env, envs.walking_baseline(env))
    assert not r.fell and np.all(ep.rewards == 1.0) and ep.discounts[-1] == 1.0, "a fall"
    n = len(r.t)
    assert len(ep.time) >= n, (len(ep.time), n)
    assert_allclose(ep.observations["theta"][:n], r.theta, rtol=SAME, atol=1e-15, err_msg="theta(t)")
    assert_allclose(ep.observations["contact_forces"][1:n + 1] / (p.M * p.g), r.force, rtol=SAME, atol=1e-15,
                    err_msg="both feet's contact forces")
    assert_allclose(env.task.controller.switch_times, r.switch_times, rtol=SAME, err_msg="switch times")


def test_walking_episode_ends_at_the_fall_simulate_walking_reports():
    # one definition of a fall (legval.sim.walking.fall): a start of type 3 beyond the switching
    # speed lifts off in the first step; the env's episode ends on the very step where
    # simulate_walking records the lift-off (the same MuJoCo steps: time to 1e-12 s, SAME's reason)
    from legval.experiments.biped.cases import TYPE_SETS, si_params
    from legval.sim.walking import simulate_walking
    from legval.theory import walking

    j, delta, h = TYPE_SETS["3"]
    b = walking.boundary(j, delta, h)
    p = si_params(j, delta, h, rho=0.1, mu=500.0)  # μ = 500: the foot does not slip before it lifts
    w = (b.omega_switch + 0.5 * (math.sqrt(j) - b.omega_switch)) / p.time_scale
    r = simulate_walking(p, w, 2)
    assert r.fell and "lifted off" in r.fall_reason
    env = envs.walking(p, w, time_limit=1.0)  # s: far past the fall
    ep = envs.run_episode(env, envs.walking_baseline(env))
    assert ep.discounts[-1] == 0.0, "the episode did not end at a fall"
    # r.t[k] is the time before step k; the env's last observation is after the step that fell
    assert_allclose(ep.time[-1], r.t[-1] + 1e-4, rtol=0, atol=1e-12, err_msg="the fall's step")


def test_walking_start_beyond_the_switch_limit_is_typed():
    from legval.experiments.biped.cases import TYPE_SETS, si_params
    from legval.theory.errors import LiftOffAtStartError

    j, delta, h = TYPE_SETS["2"]
    p = si_params(j, delta, h, rho=0.1)
    with pytest.raises(LiftOffAtStartError):  # |omega0| >= sqrt(j)/T: R_z = 1 - theta'^2/j <= 0 (1.8)
        envs.walking(p, 1.01 * math.sqrt(j) / p.time_scale)


# --------------------------------------------------------------------------------------------
# dm_env's own conformance suite on every environment
# --------------------------------------------------------------------------------------------

def _conformance_envs():
    from legval.experiments.biped.cases import TYPE_SETS, si_params
    from legval.sim.biped import lower_equilibrium
    from legval.theory import walking

    p, x, gamma = LEGS["fig2-massless-gamma+"]
    b = _small_a()
    j, delta, h = TYPE_SETS["4"]
    pw = si_params(j, delta, h, rho=0.1)
    w = 0.4 * walking.boundary(j, delta, h).omega_switch / pw.time_scale
    # 2 ms (20 steps): the suite's 20-action sequences reach the end of an episode
    return {
        "static_leg": lambda: envs.static_leg(p, x, gamma, time_limit=2e-3),
        "standing": lambda: envs.standing(b, lower_equilibrium(b) - 0.2, 0.0, time_limit=2e-3),
        "walking": lambda: envs.walking(pw, w, time_limit=2e-3),
    }


def _conformance_class(name, make):
    from absl.testing import absltest
    from dm_env import test_utils

    class Conformance(test_utils.EnvironmentTestMixin, absltest.TestCase):
        def make_object_under_test(self):
            return make()

        def test_every_generated_action_steps(self):
            """generate_value() (the spec's minimum corner), zeros and the maximum corner all step."""
            spec = self.environment.action_spec()
            self.reset_environment()
            for action in (spec.generate_value(), np.zeros(spec.shape), spec.maximum.copy()):
                ts = self.step_environment(action)
                if ts.last():
                    self.reset_environment()

        def test_baseline_on_a_fresh_environment(self):
            baseline = {"static_leg": envs.leg_baseline, "standing": envs.standing_baseline,
                        "walking": envs.walking_baseline}[name]
            env = self.environment
            policy = baseline(env)
            ts = env.step(policy(None))  # a fresh env: the first step resets
            self.assertTrue(ts.first())
            for _ in range(3):
                ts = env.step(policy(ts))
                self.assertValidStep(ts)

    Conformance.__name__ = Conformance.__qualname__ = f"TestConformance_{name}"
    return Conformance


for _name, _make in _conformance_envs().items():
    globals()[f"TestConformance_{_name}"] = _conformance_class(_name, _make)


def test_a_dm_control_older_than_the_one_made_for_mujoco_is_named() -> None:
    # dm-control 1.0.52's bindings fail inside on mujoco 4.2.0 ('efm0_L'): refused before any physics
    with pytest.raises(ModelError, match=r"dm-control 1\.0\.52 does not match mujoco 4\.2\.0.*>= 1\.0\.54"):
        envs.check_dm_control("4.2.0", "1.0.52")
    envs.check_dm_control("4.2.0", "1.0.54")  # the pair made together
    envs.check_dm_control("4.1.0", "1.0.54")  # a newer dm-control states its own MuJoCo floor
    envs.check_dm_control("9.9.0", "1.0.1")  # a release the table does not know is not judged
