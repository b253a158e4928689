"""Bad input at the boundaries: a typed error naming the parameter, its value and the condition,
raised before any long work — never a raw exception, a silent wrong answer or a hang.

One test per class of failure found by probing the API and the CLI as a careless user would;
each failed before the validation layer (``legval.theory.validate``) and passes with it. The
"before any long work" claims are checked by wall time with a bound 100x above the measured
cost of the check (~1 ms) and far below the work it prevents (seconds to hours).
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np
import pytest

from legval import BipedParams, LegParams, friction_bound, max_friction
from legval.experiments import commands as cli
from legval.theory import static_atlas, validate, walking
from legval.theory.errors import InvalidParameterError, LegvalError

FIG2 = dict(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
LEG = LegParams.uniform_rods(**FIG2)
SMALL_A = BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875, mu=10.0)
#: a refusal is a few checks (~1 ms measured); 0.5 s leaves room for a loaded machine
FAST = 0.5


def _refused(fn, *args, match: str, **kwargs) -> InvalidParameterError:
    t0 = time.perf_counter()
    with pytest.raises(InvalidParameterError, match=match) as info:
        fn(*args, **kwargs)
    dt = time.perf_counter() - t0
    assert dt < FAST, f"{getattr(fn, '__name__', fn)} refused only after {dt:.2f} s"
    return info.value


# --------------------------------------------------------------------------------------------
# numbers: finite reals, no bools, no strings
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("value, what", [(True, "bool"), ("0.15", "str"), (None, "NoneType"),
                                         (1j, "complex")])
def test_leg_params_refuse_bools_and_strings(value, what):
    with pytest.raises(InvalidParameterError, match=rf"LegParams.l1 must be a real number.*\({what}\)"):
        LegParams.uniform_rods(**{**FIG2, "l1": value})
    with pytest.raises(InvalidParameterError, match="LegParams.mu must be a real number"):
        LegParams.uniform_rods(**{**FIG2, "mu": value})


def test_nondimensional_laws_refuse_strings():
    from legval.theory import standing

    with pytest.raises(InvalidParameterError, match="j must be a real number"):
        standing.Phi(0.0, "2", 0.5, 1.0)
    with pytest.raises(InvalidParameterError, match="theta0 must be a real number"):
        standing.liftoff(1.5, 0.3, 0.8, "x", 0.0)


# --------------------------------------------------------------------------------------------
# durations, steps, counts: positive and bounded by memory
# --------------------------------------------------------------------------------------------

def test_static_run_refuses_nonpositive_times():
    from legval import simulate_static

    opt = max_friction(LEG, 0.05, 1)
    M = (float(opt.M1), float(opt.M2))
    # before: sticks=True without simulating (negative), ZeroDivisionError (hold_time = 0)
    _refused(simulate_static, LEG, 0.05, 1, *M, settle_time=-1.0, hold_time=-1.0,
             match="settle_time must be >= 0")
    _refused(simulate_static, LEG, 0.05, 1, *M, hold_time=0.0, match="hold_time must be > 0")
    _refused(simulate_static, LEG, 0.05, 1, *M, hold_time=1e-5, match="hold_time must be >= one time step")
    _refused(simulate_static, LEG, 0.05, 1, *M, hold_time=1e9, match="at most 1e\\+08 steps")


def test_standing_duration_bounded_by_memory():
    from legval import simulate_standing
    from legval.theory import validate

    # before: MemoryError after trying to allocate TiB
    _refused(simulate_standing, SMALL_A, -3.0, 0.0, 1e7, match=r"duration = 1.*must fit in .* GiB")
    assert validate.record_budget() <= validate.MAX_RECORD_BYTES


def test_walking_switch_count_bounded_by_memory():
    from legval import simulate_walking
    from legval.experiments.biped.cases import TYPE_SETS, si_params
    from legval.theory import walking

    j, delta, h = TYPE_SETS["4"]
    p = si_params(j, delta, h, rho=0.1)
    w = 0.4 * walking.boundary(j, delta, h).omega_switch / p.time_scale
    _refused(simulate_walking, p, w, 10**9, match=r"n_steps = 1000000000 switches.*must fit")
    _refused(simulate_walking, p, w, True, match="n_steps must be an integer")
    _refused(simulate_walking, p, "1", 2, match="omega0 must be a real number")


# --------------------------------------------------------------------------------------------
# tolerances and iteration counts
# --------------------------------------------------------------------------------------------

def test_liftoff_tolerance_is_bounded():
    from legval.theory import standing

    # before: rtol = 0 (atol = 0) stalls the integrator: a hang
    _refused(standing.liftoff, 1.5, 0.3, 0.8, -2.8, 0.0, rtol=0.0, match=r"rtol must be >= 2.2\d*e-14")
    _refused(standing.liftoff, 1.5, 0.3, 0.8, -2.8, 0.0, rtol=0.5, match="rtol must be <= 0.001")
    _refused(standing.liftoff, 1.5, 0.3, 0.8, -2.8, 0.0, tau_max=1e12, match="tau_max must be <= 10000")


@pytest.mark.parametrize("field, value", [("iterations", -5), ("iterations", 0), ("noslip_iterations", -3),
                                          ("iterations", 2.5), ("timestep", -1e-4), ("timestep", 1.0),
                                          ("solref", (0.02,)), ("solimp", (0.9, 0.95, "a", 0.5, 2.0))])
def test_contact_settings_refuse_bad_solver_options(field, value):
    from legval.models.contact import ContactSettings

    # before: negative iteration counts were accepted and a run returned a result
    with pytest.raises(InvalidParameterError, match=f"ContactSettings.{field}"):
        ContactSettings(**{field: value})


# --------------------------------------------------------------------------------------------
# leg-mass ratios the model can represent
# --------------------------------------------------------------------------------------------

def test_tiny_leg_mass_is_a_typed_error():
    from legval import simulate_standing

    # before: a raw MuJoCo ValueError ("mass and inertia of moving bodies must be larger than mjMINVAL")
    _refused(simulate_standing, SMALL_A.replace(leg_mass=1e-12), -3.0, 0.0, 0.01,
             match=r"leg_mass/M >= 1e-06.*got leg_mass=1e-12 kg")


# --------------------------------------------------------------------------------------------
# contracts: errors="report", massless-only functions, tiny theta'(0), delta_p at j = 1
# --------------------------------------------------------------------------------------------

def test_report_mode_flags_nan_element_wise():
    from legval.theory.static_force import Regime

    x = np.array([0.05, np.nan, 0.1, np.inf])
    # before: one NaN raised for the whole call
    opt = max_friction(LEG, x, 1, errors="report")
    ref = max_friction(LEG, np.array([0.05, 0.1]), 1)
    assert opt.regime[1] is Regime.UNREACHABLE and opt.regime[3] is Regime.UNREACHABLE
    assert np.isnan(opt.F[1]) and np.isnan(opt.F[3]) and np.isnan(opt.x[1]) and opt.x[3] == np.inf
    # the finite entries are exactly what they are alone (same arithmetic, element-wise)
    assert opt.F[0] == ref.F[0] and opt.F[2] == ref.F[1]
    with pytest.raises(InvalidParameterError, match="foot position x must be finite"):
        max_friction(LEG, x, 1)


def test_friction_bound_refuses_a_heavy_leg():
    from legval.theory.static_force import friction_bound_heavy

    heavy = LEG.replace(m1=0.6, m2=0.4)
    x = np.linspace(0.0, 0.9 * heavy.x_star, 200)
    F = max_friction(heavy, x, 1, errors="report").F
    # the massless bound (3.12) is no bound here: F* exceeds it (measured: by 2.1 % at x = 0.134 m) ...
    massless_bound = friction_bound(LEG, x)
    assert np.nanmax(F / massless_bound) > 1.02
    # ... so it is refused, and the heavy-leg bound holds (to round-off of (1.20), 1e-12)
    with pytest.raises(InvalidParameterError, match=r"\(3.12\) hold\(s\) only for the massless leg"):
        friction_bound(heavy, x)
    ok = np.isfinite(F)
    assert np.all(F[ok] <= friction_bound_heavy(heavy, x[ok], 1) * (1 + 1e-12))


@pytest.mark.parametrize("omega0", [1e-8, 1e-12, 1e-100])
def test_period_at_tiny_theta_dot_is_its_linear_limit(omega0):
    from legval.theory import walking

    j, delta, h = 1.5, 0.6, 1.2
    # near the switch θ'' ≈ jδ/(j + h) on either support (F ≈ 2j(j+h)δθ in (1.4)), so the glued
    # period is 4(j + h)|θ'(0)|/(jδ) with a relative correction O(θ'(0)); before: 0.0 at 1e-8
    limit = 4 * (j + h) * omega0 / (j * delta)
    assert walking.period(j, delta, h, omega0, unilateral=False) == pytest.approx(limit, rel=1e-7)
    with pytest.raises(InvalidParameterError, match="too small to resolve"):
        walking.period(j, delta, h, 1e-300, unilateral=False)


@pytest.mark.parametrize("h", [0.3, 0.5, 0.9])
def test_delta_p_at_j_one(h):
    from legval.theory import walking

    # j = 1: p(−h/j) = (j − 1)(h² − j²)/j = 0, so θ_p = θ_h2 and δ_p is the lower end √(1 − h²)
    # of the bracket itself; before: brentq raised (f(a), f(b) of one sign)
    assert walking.delta_p(1.0, h) == pytest.approx(math.sqrt(1 - h * h), rel=1e-12)
    assert walking.control_type(1.0, 1.5, h) is walking.ControlType.FOUR
    b = walking.boundary(1.0, 1.5, h, n=5)
    assert b.control_type is walking.ControlType.FOUR


# --------------------------------------------------------------------------------------------
# the CLI: one line "legval: error: ...", exit 2, before the work
# --------------------------------------------------------------------------------------------

def _cli_error(argv, capsys) -> tuple[str, float]:
    """(the one stderr line, seconds) of a command that must fail with exit code 2; argparse's
    usage errors leave main() as SystemExit(2), the others as its return value."""
    t0 = time.perf_counter()
    try:
        rc = cli.main(argv)
    except SystemExit as exc:
        rc = exc.code
    elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err.strip()
    assert rc == 2, f"{argv}: exit {rc}"
    assert err.startswith("legval: error:") and "\n" not in err and "Traceback" not in err, err
    return err, elapsed


def test_cli_out_that_is_a_file(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    err, dt = _cli_error(["friction", "--out", str(f), "--points", "1"], capsys)
    assert "--out" in err and "is a file" in err and dt < 5, (err, dt)
    err, _ = _cli_error(["atlas", "static", "--out", str(f / "sub"), "--points", "5"], capsys)
    assert "is a file" in err


def test_cli_out_under_an_unwritable_folder(capsys):
    # /proc refuses new files even for root: the probe file cannot be created
    err, _ = _cli_error(["design", "leg", "--out", "/proc/legval-out"], capsys)
    assert "--out" in err and "must be writable" in err


def test_cli_bad_curves_regex(tmp_path, capsys):
    err, dt = _cli_error(["friction", "--curves", "(", "--out", str(tmp_path)], capsys)
    assert "--curves must be a valid regular expression" in err and dt < 5


def test_cli_video_path_and_size_checked_before_the_run(tmp_path, capsys):
    # before: an unwritable --video failed after a 23 s render, --video-size abc after the run
    err, dt = _cli_error(["friction", "--video", str(tmp_path), "--out", str(tmp_path)], capsys)
    assert "--video" in err and "is a folder" in err and dt < 5
    err, dt = _cli_error(["friction", "--video", "/proc/x.mp4", "--out", str(tmp_path)], capsys)
    assert "must be writable" in err and dt < 5
    err, dt = _cli_error(["friction", "--video", str(tmp_path / "v.mp4"), "--video-size", "abc",
                          "--out", str(tmp_path)], capsys)
    assert "--video-size must be WxH" in err and dt < 5
    err, _ = _cli_error(["standing", "--video", str(tmp_path / "v.mp4"), "--video-size", "15x16",
                         "--out", str(tmp_path)], capsys)
    assert "even" in err


def test_cli_unreachable_dask_scheduler(tmp_path, capsys):
    pytest.importorskip("distributed", reason="needs the optional extra legval[distributed]")
    from legval.experiments.common.sweep import DASK_CONNECT_TIMEOUT

    # before: an OSError traceback after 30 s
    err, dt = _cli_error(["atlas", "standing", "--out", str(tmp_path), "--dask", "tcp://127.0.0.1:1",
                          "--quiet"], capsys)
    assert "no Dask scheduler answered" in err and dt < DASK_CONNECT_TIMEOUT + 10, (err, dt)


def test_cli_report_jobs_checked_before_any_section(tmp_path, capsys):
    # checked before the first section runs: no section folder, no page is written
    err, dt = _cli_error(["report", "--jobs", "0", "--out", str(tmp_path / "r")], capsys)
    assert "--jobs" in err and "[1, 256]" in err and "got 0" in err and dt < 5, (err, dt)
    assert not (tmp_path / "r").exists()


def test_cli_usage_errors_are_one_line(capsys):
    err, _ = _cli_error(["friction", "--points", "abc"], capsys)
    assert "--points" in err and "must be an integer" in err
    err, _ = _cli_error(["nonsense"], capsys)
    assert "invalid choice" in err


def test_cli_oserror_about_a_path_is_one_line(tmp_path, capsys, monkeypatch):
    from legval.experiments.leg import design

    def denied(args):
        raise PermissionError(13, "Permission denied", str(tmp_path / "design_leg.png"))

    monkeypatch.setattr(design, "run_cli", denied)
    err, _ = _cli_error(["design", "leg", "--out", str(tmp_path)], capsys)
    assert err == f"legval: error: Permission denied: {tmp_path / 'design_leg.png'}"


def test_legval_errors_are_value_errors():
    assert issubclass(LegvalError, ValueError) and issubclass(InvalidParameterError, LegvalError)


def test_bad_manifest_is_a_clear_error(tmp_path, capsys):
    # before: AttributeError / KeyError / JSONDecodeError tracebacks
    (tmp_path / "theory").mkdir()
    for text in ("[]", '{"name": "atlas-standing"}', "{corrupt"):
        (tmp_path / "theory" / "manifest.json").write_text(text)
        err, _ = _cli_error(["atlas", "standing", "--out", str(tmp_path), "--pool", "thread", "--max-chunks",
                             "1", "--quiet"], capsys)
        assert "is not a sweep manifest" in err and "--restart" in err, err


# ============================================================================================
# the second round, by class: numpy scalars and big integers (1), the public theory functions (2),
# sizes (3), the batch runners (4), the environments (5), the spatial walk (6)
# ============================================================================================

# --------------------------------------------------------------------------------------------
# class 1: numpy scalars, big integers, bools
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("dtype", [np.float16, np.float32, np.float64, np.longdouble])
def test_params_store_float64_whatever_the_input_width(dtype):
    p = LegParams.uniform_rods(**{k: dtype(v) for k, v in FIG2.items()})
    # every field a Python float (float64), so every derived number is computed in float64
    assert all(type(getattr(p, f)) is float for f in ("l1", "l2", "a1", "a2", "mu", "h", "M1max", "M2max"))
    ref = LegParams.uniform_rods(**{k: float(dtype(v)) for k, v in FIG2.items()})
    assert p == ref and p.x_star == ref.x_star
    # before: a float32 leg's x* was a float32 rounded outward, and its own reach grid's end
    # (x*(1 - 1e-10)) was called unreachable; now the grid's ends solve like any inner point
    x = static_atlas.reach_grid(p, 5)
    opt = max_friction(p, x, 1, errors="report")
    assert opt.valid[0] and opt.valid[-1], opt.regime
    b = BipedParams(*(dtype(v) for v in (10.0, 0.125, 0.15625, 0.03125, 0.1875)), mu=dtype(10.0))
    assert all(type(getattr(b, f)) is float for f in ("M", "rho", "J_C", "d", "H", "mu"))


@pytest.mark.parametrize("gamma", [np.int8(1), np.int16(1), np.int32(1), np.int64(1), np.uint8(1)])
def test_numpy_integer_counts_are_accepted_as_int(gamma):
    opt = max_friction(LEG, 0.05, gamma)
    assert opt.F == max_friction(LEG, 0.05, 1).F  # bitwise: the same arithmetic on int 1
    assert static_atlas.reach_grid(LEG, np.int64(7)).shape == (7,)


def test_numpy_torques_accepted_by_simulate_static():
    from legval import simulate_static

    opt = max_friction(LEG, 0.05, 1)
    kw = dict(settle_time=0.005, hold_time=0.005, with_provenance=False)
    # before: np.float32 torques raised "torque M1 must be a finite number"
    a = simulate_static(LEG, np.float32(0.05), np.int64(1), np.float32(opt.M1), np.float32(opt.M2), **kw)
    b = simulate_static(LEG, float(np.float32(0.05)), 1, float(np.float32(opt.M1)), float(np.float32(opt.M2)),
                        **kw)
    assert a.F == b.F and a.N == b.N  # the same run: float32 inputs became the same float64 values


@pytest.mark.parametrize("call, match", [
    (lambda: max_friction(LEG, 0.05, True), "gamma .* must be \\+1 or -1; got True"),
    (lambda: max_friction(LEG, 0.05, 1.0), "gamma .* must be \\+1 or -1; got 1.0"),
    (lambda: static_atlas.reach_grid(LEG, True), "n .* must be an integer; got True"),
    (lambda: static_atlas.reach_grid(LEG, np.bool_(True)), "must be an integer"),
    (lambda: LegParams.uniform_rods(**{**FIG2, "mu": np.bool_(True)}), "LegParams.mu must be a real number"),
])
def test_bools_refused_where_a_number_is_asked(call, match):
    _refused(call, match=match)


@pytest.mark.parametrize("call", [
    lambda: LegParams.uniform_rods(**{**FIG2, "l1": 10**400}),
    lambda: max_friction(LEG, 10**400, 1),
    lambda: BipedParams(10**400, 0.125, 0.15625, 0.03125, 0.1875),
    lambda: __import__("legval.theory.standing", fromlist=["Phi"]).Phi(0.0, 10**400, 0.3, 0.8),
])
def test_integers_beyond_the_float_range_are_typed_errors(call):
    # before: OverflowError ("int too large to convert to float"); the message does not echo 400 digits
    err = _refused(call, match="beyond the float range|must be a finite real")
    assert len(str(err)) < 300, str(err)


# --------------------------------------------------------------------------------------------
# class 2: every public theory function checks its arguments
# --------------------------------------------------------------------------------------------

def test_theory_functions_refuse_none_strings_and_bad_tolerances():
    from legval.theory import standing, walking

    # before: nan, the string taken as 1 rad, AttributeError, and "never" for rtol = -1
    _refused(standing.Phi, None, 1.5, 0.3, 0.8, match="theta must be a real number or an array")
    _refused(standing.Phi, ["1"], 1.5, 0.3, 0.8, match=r"theta must be .* \(dtype <U1\)")
    _refused(max_friction, None, 0.05, 1, match="p must be a LegParams; got None")
    _refused(static_atlas.on_bound, LEG, np.array([0.05]), 1, rtol=-1.0, match="rtol must be >= 0")
    _refused(standing.kappa, [1.0, "a"], 1.5, 0.3, 0.8, match="theta must be")
    _refused(walking.period, 1.5, 0.6, 1.2, 0.3, unilateral="yes", match="unilateral must be True or False")
    _refused(standing.to_si, None, tau=1.0, match="params must be a BipedParams")
    _refused(standing.Phi, 0.0, 1.5, 0.3, match=r"Phi\(\): missing argument")
    _refused(standing.liftoff_many, 1.5, 0.3, 0.8, np.zeros(3), np.zeros(4), match="must broadcast together")


def test_declared_kinds_keep_the_results():
    from legval.theory import standing

    # the wrapper only converts: a float in, the same float out as the undecorated law
    th = np.linspace(-3.0, 0.0, 7)
    assert np.array_equal(standing.Phi(th, 1.5, 0.3, 0.8), standing.Phi.__wrapped__(th, 1.5, 0.3, 0.8))
    assert type(standing.Phi(np.float32(-1.0), 1.5, 0.3, 0.8)) is float


# --------------------------------------------------------------------------------------------
# class 3: sizes checked before the work
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("call, match", [
    (lambda: static_atlas.reach_grid(LEG, 10**9),
     r"n \(number of grid points\) must be an integer in \[3, 1000000\]"),
    (lambda: static_atlas.family(LEG, np.linspace(0.1, 0.2, 100), np.zeros(10**6), 1), "at most 1e\\+07"),
    (lambda: max_friction(LEG, np.zeros(validate.MAX_POINTS + 1), 1), "at most 1e\\+07 entries"),
    (lambda: __import__("legval.theory.walking", fromlist=["boundary"]).boundary(1.5, 0.6, 1.2, n=10**9),
     "must be an integer in"),
])
def test_theory_sizes_are_capped(call, match):
    # before: MemoryError or minutes of work
    _refused(call, match=match)


# --------------------------------------------------------------------------------------------
# class 4: the batch runners check as the single runners do
# --------------------------------------------------------------------------------------------

def test_static_batch_refuses_what_simulate_static_refuses():
    from legval.sim.batch import StaticCase, simulate_static_batch

    opt = max_friction(LEG, 0.05, 1)
    case = StaticCase(LEG, 0.05, 1, float(opt.M1), float(opt.M2))
    # before: settle_time < 0 gave sticks=True, hold_time = 0 a ZeroDivisionError
    _refused(simulate_static_batch, [case], settle_time=-1.0, match="settle_time must be >= 0")
    _refused(simulate_static_batch, [case], hold_time=0.0, match="hold_time must be > 0")
    _refused(simulate_static_batch, [case], hold_time=1e-6, match="hold_time must be >= one time step")
    _refused(simulate_static_batch, [case], hold_time=math.inf, match="hold_time must be finite")
    _refused(simulate_static_batch, [case], hold_time=1e5, match="at most 1e\\+08 steps")
    _refused(simulate_static_batch, [case] * 1000, hold_time=5e3, match="must fit in")
    _refused(simulate_static_batch, [case], nthread=True, match="nthread must be an integer")
    _refused(simulate_static_batch, [case, "x"], match=r"cases\[1\] must be a StaticCase")
    _refused(StaticCase, LEG, 0.05, True, 1.0, 1.0, match="gamma")
    _refused(StaticCase, LEG, "0.05", 1, 1.0, 1.0, match="StaticCase.x must be a real number")
    assert type(StaticCase(LEG, np.float32(0.05), np.int64(1), 1, 2).x) is float


def test_run_batch_refuses_an_infinite_duration():
    import mujoco

    from legval.models.biped import build
    from legval.sim.biped_batch import run_batch

    model = build(SMALL_A)
    datas = [mujoco.MjData(model)]
    # before: duration = inf ran on (an allocation of inf steps); checked before the servo is used
    _refused(run_batch, model, datas, None, math.inf, match="duration must be finite")
    _refused(run_batch, model, datas, None, -1.0, match="duration must be > 0")
    _refused(run_batch, model, datas, None, 1e9, match="must fit in")
    _refused(run_batch, model, datas, None, 0.01, response_every=0, match="response_every must be an integer")
    _refused(run_batch, model, [], None, 0.01, match="datas must be a non-empty sequence of MjData")


# --------------------------------------------------------------------------------------------
# class 5: environments
# --------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def leg_env():
    from legval import envs

    env = envs.static_leg(LEG, 0.05, 1, time_limit=1e-3)
    env.reset()
    return env


@pytest.mark.parametrize("action, match", [
    (np.array([1.0 + 2.0j, 0.0]), "complex"),
    (np.array([True, False]), "bool"),
    ([1.0, "a"], "dtype <U"),
    (None, "NoneType"),
    ([0.0, True], "holds a bool"),  # before: np.asarray made it [0.0, 1.0], applied as 1 N·m
    ((np.False_, 0.0), "holds a bool"),
])
def test_env_actions_of_the_wrong_type_are_refused_not_cast(leg_env, action, match):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # before: a ComplexWarning and the imaginary part dropped
        _refused(leg_env.step, action, match=match)


def test_env_options_checked_at_construction():
    from legval import envs
    from legval.experiments.biped.cases import TYPE_SETS, si_params
    from legval.theory import walking

    # before: a preload of the wrong length failed at reset(), lead = nan ran on
    _refused(envs.static_leg, LEG, 0.05, 1, preload_torques=(1.0, 2.0, 3.0),
             match="preload_torques must be two")
    _refused(envs.static_leg, LEG, 0.05, True, match="gamma")
    _refused(envs.static_leg, LEG, 0.05, 1, time_limit=1e12,
             match=r"time_limit = 1000000000000.0 s is .* steps .* must fit in")
    _refused(envs.standing, SMALL_A, -3.0, 0.0, contact="chosen", match="contact must be a ContactSettings")
    _refused(envs.standing, SMALL_A, -3.0, 0.0, gains=1.0, match="gains must be a ServoGains")
    j, delta, h = TYPE_SETS["4"]
    p = si_params(j, delta, h, rho=0.1)
    w = 0.4 * walking.boundary(j, delta, h).omega_switch / p.time_scale
    _refused(envs.walking, p, w, lead=math.nan, match="lead must be finite")
    _refused(envs.walking, p, w, retract=-0.01, match="retract must be > 0")


# --------------------------------------------------------------------------------------------
# class 6: the spatial walk
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("option, value, match", [("clearance", math.nan, "clearance must be finite"),
                                                  ("lead", math.nan, "lead must be finite"),
                                                  ("lead", 0.0, "lead must be > 0"),
                                                  ("clearance", True, "clearance must be a real number")])
def test_spatial_walk_refuses_nan_swing_options(option, value, match):
    from legval import simulate_spatial_walking

    # before: nan ran the walk and reported a fall
    _refused(simulate_spatial_walking, BipedParams(10.0, 0.1, 0.0, 0.05, 0.1), 1.0, 0.25, 1,
             **{option: value}, match=match)


# --------------------------------------------------------------------------------------------
# the second probe's classes: across parameters and inside sequences
# --------------------------------------------------------------------------------------------

def _walker():
    from legval.theory import standing

    j, d, h = BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875).nondimensional()
    return standing, j, d, h


@pytest.mark.parametrize("call", [
    lambda: max_friction(LEG, [0.05, False], 1),  # before: computed at x = 0
    lambda: friction_bound(LEG, [0.05, np.True_]),  # before: at x = 1 m
    lambda: walking.eta([0.1, True], *_walker()[1:]),  # before: True as 1 rad
    lambda: max_friction(LEG, [[0.05], [np.bool_(True)]], 1),  # nested
])
def test_a_bool_inside_a_list_is_not_a_number(call):
    # the numbers rule holds inside sequences: np.asarray([0.05, True]) is float64 [0.05, 1.0]
    _refused(call, match="holds a bool")


def test_a_bool_scan_is_not_made_on_real_arrays():
    # the scan is for lists and tuples only: a float or int ndarray is taken as it is (a bool
    # ndarray has dtype bool and is refused by its dtype)
    a = np.linspace(0.0, 0.1, 11)
    assert np.array_equal(validate.reals("x", a), a)
    assert validate.reals("x", [0.05, 0.06]).tolist() == [0.05, 0.06]
    _refused(validate.reals, "x", np.array([True, False]), match="dtype bool")


def test_integrations_are_bounded_in_horizon_and_steps():
    from legval.theory import standing_atlas

    standing, j, d, h = _walker()
    rest = float(standing.stationary_points(j, d)[1])  # a bounded orbit: no event ever ends it
    # before: tau_max = 1e300 (slip_or_liftoff took any finite horizon) and steps of 1e-300 ran on
    _refused(standing_atlas.slip_or_liftoff, j, d, h, rest, 0.0, 1e6, tau_max=1e300,
             match="tau_max must be <= 10000")
    _refused(standing.liftoff, j, d, h, 0.1, 0.0, max_step=1e-300, match=r"at most 1e\+06 integration steps")
    _refused(standing.liftoff_many, j, d, h, [0.05], [0.0], step=1e-300,
             match=r"step >= tau_max/1e\+06")
    # before: max_step = 0 reached scipy's raw ValueError
    _refused(standing_atlas.slip_or_liftoff, j, d, h, 0.1, 0.0, 0.5, max_step=0.0,
             match="max_step must be > 0")
    # the cap holds at its end: tau_max = 1e4 at a step of 0.01 is 1e6 steps, accepted (checked only)
    validate.StepBound("tau_max", "step").check("f", {"tau_max": 1e4, "step": 0.01})


def test_stiffness_at_checks_its_arguments_and_the_servo_law_is_the_same_arithmetic():
    from legval.theory import spatial_walking

    _, _, d, h = _walker()
    # before: declared all Unchecked, so left out of the fuzzing; a string gave a raw ValueError
    _refused(spatial_walking.stiffness_at, "a", 0.0, d, h, match="theta must be a real number")
    _refused(spatial_walking.stiffness_at, 0.1, 0.0, -1.0, h, match="delta")
    law = spatial_walking.StiffnessLaw(d, h)  # the servo's per-step form: delta, h checked once
    for theta, omega in ((0.1, 0.0), (-0.3, 0.7), (1.2, -2.0)):
        assert law(theta, omega) == spatial_walking.stiffness_at(theta, omega, d, h) \
            == float(spatial_walking.stiffness(theta, omega, d, h))
    with pytest.raises(InvalidParameterError, match="delta"):
        spatial_walking.StiffnessLaw(-1.0, h)


def test_arrays_combined_entry_by_entry_must_broadcast():
    from legval.theory import static_force

    standing, j, d, h = _walker()
    # before: numpy's raw broadcast ValueError from inside the formula
    _refused(static_force.forward_kinematics, LEG, [0.1, 0.2], [0.1, 0.2, 0.3],
             match=r"q1 and q2 must broadcast together.*q1 \(2,\), q2 \(3,\)")
    _refused(standing.first_integral, [0.1, 0.2], [0.1, 0.2, 0.3], j, d, h,
             match="theta and omega must broadcast together")
    # before: each input under MAX_POINTS, their broadcast of 2.5e7 entries computed
    _refused(static_force.contact_force, LEG, 0.05, 1, np.zeros((5000, 1)), np.zeros((1, 5000)),
             match=r"broadcast to shape \(5000, 5000\), 2.5e\+07 entries; at most 1e\+07")
    # what broadcasts is computed as before
    x, z = static_force.forward_kinematics(LEG, [0.1, 0.2], 0.3)
    assert np.shape(x) == (2,) and np.shape(z) == (2,)


def test_an_empty_interval_is_refused():
    # before: an empty result, as if F* had no extrema
    _refused(static_atlas.local_extrema, LEG, 1, lo=0.2, hi=0.1, match="lo must be < hi")
    _refused(static_atlas.local_extrema, LEG, 1, lo=0.1, hi=0.1, match="lo must be < hi")
    # a window beyond the reach (|x| ≤ l1 + l2 = 0.32 m here) has no x to search either
    _refused(static_atlas.local_extrema, LEG, 1, lo=0.5, match="must overlap the reach interval")
    _refused(static_atlas.local_extrema, LEG, 1, hi=-0.5, match="must overlap the reach interval")


def test_a_nonfinite_entry_is_named_with_its_index():
    import legval

    # before: "x must be a 1-D array of finite reals; got shape (1,)"
    _refused(legval.plot_friction, LEG, x=[float("nan")], match=r"must be finite.*x\[0\] = nan")
    _refused(max_friction, LEG, [0.05, 0.06, math.inf], 1, match=r"x\[2\] = inf \(1 non-finite entry of 3\)")
    _refused(validate.reals, "q", [[0.0, 1.0], [math.nan, 2.0]], match=r"q\[1, 0\] = nan")
