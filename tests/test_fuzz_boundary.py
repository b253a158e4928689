"""Fuzz the boundary: the public API (the names of the ``legval`` facade) and the CLI argument
parser, called with random and mostly bad values.

Every call must end in one of two ways within :data:`BUDGET_S` seconds (a per-call SIGALRM
timeout): a :class:`~legval.LegvalError` (a typed error naming the parameter), or a documented
result whose promised numbers are finite where they are promised finite. A raw exception
(TypeError, ZeroDivisionError, MuJoCo's ValueError ...), a NaN where a number is promised or a
hang fails the test.

Size: 40 examples per target by default (the reduced size CI runs, ~1 min in all); 400 with
LEGVAL_SLOW_SCALE=full. Random simulations are kept short (durations ≤ 20 ms, ≤ 2 switches)
where a value is valid, since their cost is MuJoCo's, not the boundary's.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import legval
from legval import BipedParams, LegParams, LegvalError
from legval.experiments import commands as cli

#: seconds a single call may take: a refusal takes ~1 ms; a valid random simulation here at most
#: ~2 s measured (a 20 ms standing run, a 2-switch walk, a 1.5 s static run)
BUDGET_S = 20
EXAMPLES = 400 if os.environ.get("LEGVAL_SLOW_SCALE") == "full" else 40
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                       HealthCheck.function_scoped_fixture])


class _Hang(BaseException):
    pass


@contextlib.contextmanager
def budget(seconds: int = BUDGET_S):
    def on_alarm(signum, frame):
        raise _Hang(f"no answer within {seconds} s")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def outcome(fn, *args, **kwargs):
    """fn's result, or None for a LegvalError; anything else (or a hang) fails the test."""
    with budget():
        try:
            return fn(*args, **kwargs)
        except LegvalError as exc:
            assert str(exc), "a typed error without a message"
            return None


# --------------------------------------------------------------------------------------------
# values: mostly bad
# --------------------------------------------------------------------------------------------

BAD = st.sampled_from([math.nan, math.inf, -math.inf, -1.0, 0.0, -0.0, 1e308, -1e308, 1e-320, True, False,
                       "1", "abc", None, 1j, [1.0], (), np.nan, np.float32(np.inf)])


def num(lo: float, hi: float):
    """Mostly bad values, sometimes a float in [lo, hi]."""
    return st.one_of(BAD, st.floats(lo, hi, allow_nan=False), st.floats(allow_nan=True, allow_infinity=True))


def leg_fields():
    good = dict(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
    return st.fixed_dictionaries({k: st.one_of(st.just(v), num(0.01 * v, 3 * v)) for k, v in good.items()})


def _finite(*values) -> None:
    for v in values:
        assert np.all(np.isfinite(np.asarray(v, dtype=float))), f"a promised number is not finite: {v!r}"


# --------------------------------------------------------------------------------------------
# the analytic API
# --------------------------------------------------------------------------------------------

@FUZZ
@given(fields=leg_fields(), x=num(-0.4, 0.4), gamma=st.sampled_from([1, -1, 0, 2, True, "1", 1.0]),
       errors=st.sampled_from(["raise", "report", "ignore", None]))
def test_leg_theory(fields, x, gamma, errors):
    p = outcome(LegParams.uniform_rods, **fields)
    if p is None:
        return
    opt = outcome(legval.max_friction, p, x, gamma, errors)
    if opt is not None:
        # documented: F* finite on the valid entries, NaN exactly on the flagged ones
        valid = opt.valid
        _finite(opt.F[valid], opt.M1[valid], opt.M2[valid])
        assert np.all(np.isnan(opt.F[~valid]))
    b = outcome(legval.friction_bound, p, x)
    if b is not None:
        assert np.all(np.asarray(b) > 0), "(3.12) is a positive bound (+inf on the jamming interval)"


@FUZZ
@given(M=num(0.1, 50.0), rho=num(0.05, 1.0), J_C=num(0.0, 5.0), d=num(0.0, 0.5), H=num(0.05, 2.0),
       leg_mass=st.one_of(st.none(), num(1e-14, 1.0)), mu=num(0.1, 50.0))
def test_biped_params(M, rho, J_C, d, H, leg_mass, mu):
    p = outcome(BipedParams, M, rho, J_C, d, H, leg_mass=leg_mass, mu=mu)
    if p is not None:
        _finite(p.J, p.time_scale, *p.nondimensional())


@FUZZ
@given(j=num(1.0, 5.0), delta=num(0.0, 3.0), h=num(0.1, 4.0), omega0=num(-3.0, 3.0),
       unilateral=st.booleans())
def test_walking_period(j, delta, h, omega0, unilateral):
    from legval.theory import walking

    T = outcome(walking.period, j, delta, h, omega0, unilateral=unilateral)
    if T is not None:
        _finite(T)
        assert T > 0, f"period {T} at omega0={omega0}"


@FUZZ
@given(j=num(1.0, 5.0), delta=num(0.0, 3.0), h=num(0.1, 4.0), theta0=num(-6.3, 0.0), omega0=num(-3.0, 3.0),
       tau_max=num(0.1, 50.0), rtol=st.one_of(num(1e-13, 1e-4), st.just(0.0)))
def test_liftoff(j, delta, h, theta0, omega0, tau_max, rtol):
    from legval.theory import standing

    res = outcome(standing.liftoff, j, delta, h, theta0, omega0, tau_max, rtol=rtol)
    if res is not None and res.tau is not None:
        _finite(res.tau, res.theta)


# --------------------------------------------------------------------------------------------
# the simulation API (MuJoCo)
# --------------------------------------------------------------------------------------------

SIM = settings(FUZZ, max_examples=max(10, EXAMPLES // 4))
SMALL_A = BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875, mu=10.0)


@SIM
@given(x=num(-0.3, 0.3), M1=num(-43.0, 43.0), M2=num(-8.6, 8.6), settle=num(0.0, 0.05),
       hold=num(1e-4, 0.05), gamma=st.sampled_from([1, -1, 3]))
def test_simulate_static(x, M1, M2, settle, hold, gamma):
    p = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
    r = outcome(legval.simulate_static, p, x, gamma, M1, M2, settle_time=settle, hold_time=hold,
                with_provenance=False)
    if r is not None:
        _finite(r.F, r.N, r.slip_speed)


@SIM
@given(theta0=num(-3.3, -2.5), omega0=num(-1.0, 1.0), duration=num(1e-4, 0.02),
       leg_mass=st.one_of(st.none(), num(1e-14, 0.1)))
def test_simulate_standing(theta0, omega0, duration, leg_mass):
    p = outcome(SMALL_A.replace, leg_mass=leg_mass)
    if p is None:
        return
    r = outcome(legval.simulate_standing, p, theta0, omega0, duration)
    if r is not None:
        _finite(r.t, r.theta, r.omega)


@SIM
@given(omega0=num(-2.0, 2.0), n_steps=st.one_of(st.integers(-3, 2), st.sampled_from([10**9, 2.0, True, "2"])))
def test_simulate_walking(omega0, n_steps):
    from legval.experiments.biped.cases import TYPE_SETS, si_params

    p = si_params(*TYPE_SETS["4"], rho=0.1)
    r = outcome(legval.simulate_walking, p, omega0, n_steps)
    if r is not None:
        _finite(r.t, r.theta)


@SIM
@given(data=st.data())
def test_environment_actions(data):
    env = legval.envs.static_leg(LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0,
                                                        M2max=8.6), 0.05, 1, time_limit=1e-3)
    env.reset()
    for _ in range(3):
        action = data.draw(st.one_of(
            st.lists(num(-50.0, 50.0), min_size=0, max_size=3),
            st.tuples(st.floats(-43.0, 43.0), st.floats(-8.6, 8.6)).map(np.array)))
        ts = outcome(env.step, action)
        if ts is not None and ts.reward is not None:
            _finite(ts.reward)


# --------------------------------------------------------------------------------------------
# the CLI argument parser
# --------------------------------------------------------------------------------------------

WORDS = [list(w) for w in cli.COMMANDS]
OPTIONS = ["--out", "--json", "--quiet", "--points", "--curves", "--video", "--video-size", "--video-speed",
           "--jobs", "--pool", "--dask", "--chunk-size", "--max-chunks", "--full", "--quick", "--only",
           "--figures", "--step", "--x", "--restart", "--sim", "--repeat"]
TOKENS = st.one_of(st.sampled_from(OPTIONS), st.sampled_from(["-1", "0", "abc", "nan", "(", "640x480", "3x",
                                                              "1e9", "/proc/x", ""]),
                   st.text(max_size=6))


@FUZZ
@given(words=st.sampled_from(WORDS), rest=st.lists(TOKENS, max_size=6))
def test_cli_parser(words, rest, capsys):
    argv = [*words, *rest]
    capsys.readouterr()  # the fixture outlives the examples: start each one empty
    with budget():
        try:
            args = cli.build_parser(argv).parse_args(argv)
        except SystemExit as exc:  # a usage error: exit 2, one line on stderr
            err = capsys.readouterr().err.strip()
            assert exc.code in (0, 2), exc.code
            if exc.code == 2:
                assert err.startswith("legval: error:") and "\n" not in err, err
            return
        try:
            cli.check_common(args)  # the checks a command runs before its work
        except LegvalError:
            pass


def test_budget_stops_a_hang():
    import time

    with pytest.raises(_Hang), budget(1):
        time.sleep(5)
