"""The runners' options, generated over the simulation layer: every public ``legval.sim`` function
that checks its own arguments (``validate.self_checked``), listed from the package, is called with
valid required arguments (from :data:`VALID`, by parameter name) and

* each optional numeric option set to a value no option takes — NaN, a bool, a string, an integer
  beyond the float range, ±1e300 (a duration, a count or a tolerance that cannot fit in memory or
  time) — must be refused with a typed error naming the option, within :data:`BUDGET_S`, before
  any simulation (the classes: the batch runners' skipped checks, the environments' options checked
  only at reset, the spatial walk's NaN options, the sizes without a cap);
* the valid arguments as numpy scalars (float32, int64) must give the same result as the Python
  numbers those scalars hold (short runs: the durations and step counts of :data:`SHORT`).

A runner whose required arguments are not all in :data:`VALID` fails
:func:`test_every_runner_is_covered`: a new runner gets a valid call here or the test says so.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import math
import signal

import numpy as np
import pytest

import legval.sim
from legval import BipedParams, LegParams, LegvalError, max_friction
from legval.theory import spatial_walking, walking
from legval.theory.standing.law import BIPED

from ..test_fuzz_surface import public_callables

#: a refusal is a few checks (~1 ms measured); 10 s is far below a simulation at any of the bad
#: values (a run of 1e300 s, or one that never ends)
BUDGET_S = 10
LEG = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
OPT = max_friction(LEG, 0.05, 1)
POINT_MASS = spatial_walking.POINT_MASS.example
#: a walker (j > 1, as the planar model needs) at 0.4 of its largest switching speed (as
#: tests/experiments/test_walking.py)
WALKER = BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875)


def _walk_speed(p: BipedParams) -> float:
    j, delta, h = p.nondimensional()
    return 0.4 * walking.boundary(j, delta, h).omega_switch / p.time_scale


@functools.cache
def _robot_leg():
    """legval's quadruped leg (its own MJCF), bound once."""
    from legval.models import model_path
    from legval.sim.robot_leg import RobotLeg

    return RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), foot="FR")


def _robot_torque(k: int) -> float:
    """The held optimum's hip (k = 0) or knee (k = 1) torque of :func:`_robot_leg` at x = 0.05 m (N·m)."""
    return _robot_leg().held_torques(0.05)[k]


def _cases():
    from legval.sim.batch import StaticCase

    return [StaticCase(LEG, 0.05, 1, float(OPT.M1), float(OPT.M2))]


#: valid required arguments by name, per module where they differ (callables: built on use)
def _params(mod: str):
    if mod in ("static", "envs.leg", "drake"):  # the two-link leg, in MuJoCo or in Drake
        return LEG
    if mod == "spatial_walking":
        return POINT_MASS
    return WALKER if mod in ("walking", "envs.walking") else BIPED.example


def _omega0(mod: str) -> float:
    if mod in ("walking", "envs.walking"):
        return _walk_speed(WALKER)
    return 2.0 if mod == "spatial_walking" else 0.0


VALID = {
    "params": _params, "omega0": _omega0,
    "x": lambda mod: 0.05, "gamma": lambda mod: 1, "M1": lambda mod: float(OPT.M1),
    "M2": lambda mod: float(OPT.M2), "settle_time": lambda mod: 0.0, "hold_time": lambda mod: 0.01,
    "lam": lambda mod: 1.0, "theta0": lambda mod: -0.05,
    "duration": lambda mod: 0.01, "n_steps": lambda mod: 1, "speed": lambda mod: 0.05,
    "cases": lambda mod: _cases(),
    "leg": lambda mod: _robot_leg(), "hip_torque": lambda mod: _robot_torque(0),
    "knee_torque": lambda mod: _robot_torque(1),
}
#: short runs for the numpy-scalar comparison (the defaults of these options run for seconds)
SHORT = {"settle_time": 0.0, "hold_time": 0.01, "time_limit": 0.01, "duration": 0.01}
#: runners not called here, and why
ELSEWHERE = {
    "start_batch": "takes a MuJoCo model built by the batch (tests/sim/test_biped_batch.py)",
    "run_batch": "takes MuJoCo models and data built by start_batch (tests/sim/test_biped_batch.py)",
    "provenance": "records any keyword arguments: no option to refuse",
    "write_video": "a path and frames (tests/sim/test_render.py)", "read_video": "a path",
    "parse_video_size": "a string option of the CLI (tests/sim/test_render.py)",
}
BAD = [math.nan, True, "1", 10**400, 1e300, -1e300]


def _module(name: str, obj) -> str:
    mod = obj.__module__.removeprefix("legval.sim.")
    if mod == "envs":
        return {"static_leg": "envs.leg", "walking": "envs.walking"}.get(name, "envs.standing")
    return mod


RUNNERS = [(n, o) for n, o in public_callables(legval.sim) if inspect.isfunction(o)
           and getattr(o, "__legval_self_checked__", False) and n.rsplit(".", 1)[1] not in ELSEWHERE]


def _required(obj) -> list[str]:
    return [n for n, p in inspect.signature(obj).parameters.items()
            if p.default is p.empty and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


def _valid_args(name: str, obj) -> dict:
    mod = _module(name.rsplit(".", 1)[1], obj)
    return {k: VALID[k](mod) for k in _required(obj)}


def _numeric_options(obj) -> list[str]:
    return [n for n, p in inspect.signature(obj).parameters.items()
            if type(p.default) in (int, float)]


def test_every_runner_is_covered():
    assert len(RUNNERS) >= 15, [n for n, _ in RUNNERS]
    missing = {n: [k for k in _required(o) if k not in VALID] for n, o in RUNNERS}
    assert not {n: m for n, m in missing.items() if m}, missing


OPTION_CASES = [(n, o, opt) for n, o in RUNNERS for opt in _numeric_options(o)]


def _timeout(signum, frame):
    raise TimeoutError(f"no answer within {BUDGET_S} s")


@pytest.mark.parametrize("bad", BAD, ids=["nan", "bool", "str", "10**400", "1e300", "-1e300"])
@pytest.mark.parametrize("name, obj, option", OPTION_CASES,
                         ids=[f"{n.removeprefix('legval.sim.')}-{opt}" for n, _, opt in OPTION_CASES])
def test_a_bad_option_is_refused_before_the_run(name, obj, option, bad):
    args = _valid_args(name, obj)
    old = signal.signal(signal.SIGALRM, _timeout)
    signal.alarm(BUDGET_S)
    try:
        with pytest.raises(LegvalError) as info:
            obj(**args, **{option: bad})
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    assert option in str(info.value), f"the error does not name {option}: {info.value}"


def _numpy(value):
    if type(value) is float:
        return np.float32(value), float(np.float32(value))
    if type(value) is int:
        return np.int64(value), value
    return value, value


def _equal(a, b) -> bool:
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        return all(_equal(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a)
                   if f.name not in ("provenance", "wall_time_s", "wall_s"))  # timings differ
    if isinstance(a, tuple | list):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray) and a.dtype.kind not in "fc":
        return np.array_equal(a, b)
    if isinstance(a, np.ndarray | float | np.floating):
        return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)
    return a == b or type(a) is type(b)  # objects without equality (a MuJoCo model): same kind


@pytest.mark.parametrize("name, obj", RUNNERS, ids=[n.removeprefix("legval.sim.") for n, _ in RUNNERS])
def test_numpy_scalars_run_as_the_numbers_they_hold(name, obj):
    # before: np.float32 torques refused by simulate_static, float32 fields kept by the params
    short = {k: v for k, v in SHORT.items() if k in inspect.signature(obj).parameters}
    pairs = {k: _numpy(v) for k, v in {**_valid_args(name, obj), **short}.items()}
    assert not all(a is b for a, b in pairs.values()), "a runner without a number to convert"
    try:
        want = obj(**{k: b for k, (_, b) in pairs.items()})
    except LegvalError as exc:  # then the numpy call is refused the same way
        with pytest.raises(type(exc)):
            obj(**{k: a for k, (a, _) in pairs.items()})
        return
    got = obj(**{k: a for k, (a, _) in pairs.items()})
    assert _equal(got, want), f"{name}: numpy scalars gave another result"
