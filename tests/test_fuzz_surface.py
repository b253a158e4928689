"""The generated boundary test: every public callable of ``legval.theory`` (listed from the package
itself, not from a hand-kept list) is declared, and holds under random, mostly bad, arguments.

Listing: the modules of the ``legval.theory`` subpackage, walked from its own ``__path__`` (the
theory folder), less the validation layer itself
(``validate``, ``errors``). A public callable is a function or class defined in its module whose
name has no leading underscore. Each must be one of:

* a function with declared parameter kinds (``legval.theory.validate.declare``);
* a parameter class with declared field kinds (``validate.params``);
* a result record (``validate.record``), an enum, or an exception.

A new public function without a declaration fails :func:`test_every_public_callable_is_declared`.

Fuzzing: each declared callable is called with its declared kinds' examples, some arguments
replaced by bad values (wrong types, numpy scalars of every width, bools, NaN/inf, huge and
negative numbers and sizes, empty and mis-shaped arrays). Each call must end, within
:data:`BUDGET_S` seconds, in a :class:`~legval.LegvalError` with a message, or in a result whose
numbers are finite — unless the declaration documents where a result may hold ±inf or NaN
(``declare("...", ...)``). With the examples alone a call must succeed (the examples are valid),
so that the fuzzing starts from a working call.

Size: :data:`EXAMPLES` per callable (6; 60 with LEGVAL_SLOW_SCALE=full).

Numpy scalars (:func:`test_numpy_scalars_are_the_python_numbers_they_hold`): each declared theory
callable called with its examples as numpy scalars of several widths gives, bit for bit, the result
of the call with the Python numbers those scalars hold.

Relations across parameters, over every declared theory function: each with two or more array
parameters declares how they combine (``validate.Broadcast`` or ``validate.Separate``); for each
Broadcast, shapes (2,) and (3,) and a (4000, 1) × (1, 4000) broadcast are typed errors; each
horizon/step pair (``validate.StepBound``) refuses more than 1e6 steps, a horizon beyond 1e4 and a
step ≤ 0; each ``lo``/``hi`` pair an empty interval. Every array parameter refuses a bool inside a
list or tuple, and names a non-finite entry by its index. No public theory parameter is
``Unchecked`` (such a function was left out of the fuzzing).

The simulation layer (``legval.sim``, listed the same way): every public function is declared —
with kinds, as checking its own arguments (``validate.self_checked``), or as a step-loop building
block of MuJoCo state (``validate.internal``, not checked: legval builds its arguments) — and every
function that is not internal refuses garbage in its required arguments with a typed error within
the budget, before any simulation (:func:`test_sim_refuses_garbage`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import importlib
import inspect
import math
import os
import pkgutil
import signal

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import legval.theory
from legval import LegvalError
from legval.theory import validate

#: seconds a single call may take: the slowest valid example (an ODE integration such as
#: slip_or_liftoff or stance) takes ~0.2 s measured; a refusal ~1 ms
BUDGET_S = 10
EXAMPLES = 60 if os.environ.get("LEGVAL_SLOW_SCALE") == "full" else 6
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                suppress_health_check=list(HealthCheck))
#: the validation layer itself: its functions take (name, value) and are the checks
LAYER = {"legval.theory.validate", "legval.theory.errors"}


def modules_of(package) -> list:
    mods = [package]
    for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
        if info.name not in LAYER:
            mods.append(importlib.import_module(info.name))
    return mods


def public_callables(package=legval.theory) -> list[tuple[str, object]]:
    out = []
    for mod in modules_of(package):
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj) or inspect.isclass(obj):
                out.append((f"{mod.__name__}.{name}", obj))
    return sorted(out, key=lambda t: t[0])


def kinds_of(obj) -> dict | None:
    return getattr(obj, "__legval_kinds__", None)


def is_exempt(obj) -> bool:
    return inspect.isclass(obj) and (issubclass(obj, enum.Enum | BaseException)
                                     or getattr(obj, "__legval_record__", False))


CALLABLES = public_callables()
FUZZED = [(n, o) for n, o in CALLABLES if kinds_of(o) is not None
          and not all(isinstance(k, validate.Unchecked) for k in kinds_of(o).values())]


def test_the_listing_finds_the_surface():
    names = {n for n, _ in CALLABLES}
    # a few names of each module: the walk reached the subpackage and its modules
    for expected in ("legval.theory.static_force.max_friction", "legval.theory.standing.law.Phi",
                     "legval.theory.standing.orbits.liftoff", "legval.theory.walking.boundary",
                     "legval.theory.spatial_walking.gait", "legval.theory.static_atlas.reach_grid"):
        assert expected in names
    assert len(FUZZED) >= 90, len(FUZZED)


def test_every_public_callable_is_declared():
    undeclared = [n for n, o in CALLABLES if kinds_of(o) is None and not is_exempt(o)]
    assert not undeclared, f"public callables without declared parameter kinds: {undeclared}"


# --------------------------------------------------------------------------------------------
# bad values
# --------------------------------------------------------------------------------------------

NUMPY_SCALARS = [t(v) for t in (np.float16, np.float32, np.float64, np.longdouble)
                 for v in (1.5, -2.0, np.nan, np.inf)]
NUMPY_SCALARS += [t(v) for t in (np.int8, np.int16, np.int32, np.int64) for v in (3, -1, 0)]
NUMPY_SCALARS += [np.uint8(2), np.uint64(2**63), np.bool_(True), np.complex64(1 + 1j)]
BAD = [math.nan, math.inf, -math.inf, -1.0, 0.0, -0.0, 1e308, -1e308, 1e-320, True, False, 0, -1, -(10**9),
       10**9, 10**400, -(10**400), "1", "", None, 1j, [1.0], [], (), {}, object(), [[1.0], [2.0, 3.0]],
       np.array([]), np.zeros((0, 3)), np.zeros((2, 3)), np.full(3, np.nan), np.array([1 + 1j]),
       np.array([True, False]), np.array(["a"]), np.array([1.0, np.inf]), np.zeros(10**6 + 1, dtype=np.int8)]


def bad_value():
    return st.sampled_from(BAD + NUMPY_SCALARS)


def _timeout(signum, frame):
    raise TimeoutError(f"no answer within {BUDGET_S} s")


@contextlib.contextmanager
def budget():
    old = signal.signal(signal.SIGALRM, _timeout)
    signal.alarm(BUDGET_S)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def numbers_in(value, depth: int = 0):
    """Every float (and float array) in a result: a number, an array, a dataclass's fields,
    a tuple/list's items."""
    if depth > 4:
        return
    if isinstance(value, bool | np.bool_ | enum.Enum | str) or value is None:
        return
    if isinstance(value, float | np.floating):
        yield float(value)
    elif isinstance(value, np.ndarray) and value.dtype.kind == "f":
        yield value
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            yield from numbers_in(getattr(value, f.name), depth + 1)
    elif isinstance(value, tuple | list):
        for v in value:
            yield from numbers_in(v, depth + 1)


def call(obj, kwargs):
    with budget():
        try:
            return obj(**kwargs), None
        except LegvalError as exc:
            assert str(exc), "a typed error without a message"
            return None, exc


def check_result(name, obj, result, kwargs):
    nonfinite = getattr(obj, "__legval_nonfinite__", None)
    if nonfinite is not None or inspect.isclass(obj):
        return
    for v in numbers_in(result):
        assert np.all(np.isfinite(v)), f"{name}({kwargs!r}) returned a non-finite number: {v!r}"


@pytest.mark.parametrize("name, obj", FUZZED, ids=[n.removeprefix("legval.theory.") for n, _ in FUZZED])
def test_examples_are_valid(name, obj):
    kwargs = {k: kind.example for k, kind in kinds_of(obj).items()}
    result, err = call(obj, kwargs)
    assert err is None, f"{name} with its declared examples {kwargs!r}: {err}"
    check_result(name, obj, result, kwargs)


@pytest.mark.parametrize("name, obj", FUZZED, ids=[n.removeprefix("legval.theory.") for n, _ in FUZZED])
@FUZZ
@given(data=st.data())
def test_fuzz(name, obj, data):
    kinds = kinds_of(obj)
    kwargs = {}
    for k, kind in kinds.items():
        values = st.one_of(st.just(kind.example), bad_value()) if len(kinds) > 1 else bad_value()
        kwargs[k] = data.draw(values, label=k)
    result, err = call(obj, kwargs)
    if err is None:
        check_result(name, obj, result, kwargs)


# --------------------------------------------------------------------------------------------
# class 1 over the declared surface: numpy scalars of every width are the Python numbers they hold
# --------------------------------------------------------------------------------------------

REAL_KINDS = (validate.Real, validate.Reals, validate.Limit, validate.Tolerance)
WIDTHS_F = (np.float16, np.float32, np.float64, np.longdouble)
WIDTHS_I = (np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint16, np.uint32, np.uint64)


def _as_numpy(kind, value, width_f, width_i):
    """``value`` as a numpy scalar of the given widths where ``kind`` takes a number, and the Python
    number that scalar holds (what the call must equal); other values as they are."""
    fits = type(value) is int and 0 <= value <= np.iinfo(width_i).max
    if isinstance(kind, validate.Count | validate.Sign) and fits:
        return width_i(value), value
    if isinstance(kind, REAL_KINDS) and type(value) is float:
        v = width_f(value)
        return v, float(v)
    return value, value


def _same(a, b) -> bool:
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        return all(_same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, tuple | list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray) and a.dtype.kind not in "fc":
        return type(b) is np.ndarray and a.dtype == b.dtype and np.array_equal(a, b)
    if isinstance(a, np.ndarray | float | np.floating):
        return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True) and type(a) is type(b)
    return a == b


def _numeric(obj) -> bool:
    """A callable with an example number to pass as a numpy scalar."""
    examples = [(k, k.example) for k in kinds_of(obj).values()]  # an Instance builds a new one each time
    return any(_as_numpy(k, e, np.float32, np.int64)[0] is not e for k, e in examples)


NUMERIC = [(n, o) for n, o in FUZZED if _numeric(o)]


@pytest.mark.parametrize("name, obj", NUMERIC, ids=[n.removeprefix("legval.theory.") for n, _ in NUMERIC])
@pytest.mark.parametrize("width_f, width_i", [(np.float16, np.uint8), (np.float32, np.int64),
                                              (np.longdouble, np.uint64)])
def test_numpy_scalars_are_the_python_numbers_they_hold(name, obj, width_f, width_i):
    # the rule: every real is converted once to a float64 Python float, every count to an int; so a
    # call with numpy scalars is the call with the Python numbers they hold, bit for bit and of the
    # same types (before: float32 kept, or refused)
    kinds = kinds_of(obj)
    pairs = {k: _as_numpy(kind, kind.example, width_f, width_i) for k, kind in kinds.items()}
    assert not all(a is b for a, b in pairs.values()), "no numeric example to convert"
    got, err = call(obj, {k: a for k, (a, _) in pairs.items()})
    want, err_want = call(obj, {k: b for k, (_, b) in pairs.items()})
    assert (err is None) == (err_want is None), (err, err_want)
    if err is None:
        assert _same(got, want), f"{name}: numpy scalars gave {got!r}, their Python numbers {want!r}"
    else:
        assert str(err).split(";")[0] == str(err_want).split(";")[0]


# --------------------------------------------------------------------------------------------
# the simulation layer: declared, and garbage refused at entry
# --------------------------------------------------------------------------------------------

def _sim_callables() -> list[tuple[str, object]]:
    import legval.sim

    return public_callables(legval.sim)


SIM_ALL = _sim_callables()
SIM = [(n, o) for n, o in SIM_ALL if inspect.isfunction(o)]
#: the classes a user builds (parameters, environments' tasks), checking their own arguments
SIM_CLASSES = [(n, o) for n, o in SIM_ALL
               if inspect.isclass(o) and getattr(o, "__legval_self_checked__", False)]
#: values no parameter of a sim function accepts (strings and bools are valid for some: a preset
#: name, a flag)
GARBAGE = [None, object(), math.nan, -math.inf, 10**400, 1j, [[1.0], [2.0, 3.0]], np.array(["a"])]


def _required(obj) -> list[str]:
    return [n for n, p in inspect.signature(obj).parameters.items()
            if p.default is p.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]


SIM_CHECKED = [(n, o) for n, o in SIM + SIM_CLASSES if kinds_of(o) is not None and _required(o)
               and not all(isinstance(kinds_of(o)[k], validate.Unchecked) for k in _required(o))]


def test_the_sim_listing_finds_the_surface():
    names = {n for n, _ in SIM}
    for expected in ("legval.sim.static.simulate_static", "legval.sim.static.held_optimum",
                     "legval.sim.static.slip_growth", "legval.sim.envs.check_dm_control",
                     "legval.sim.batch.simulate_static_batch",
                     "legval.sim.spatial_walking.simulate_spatial_walking"):
        assert expected in names
    assert len(SIM_CHECKED) >= 40, len(SIM_CHECKED)


def test_every_public_sim_function_is_declared():
    # a function without parameters has nothing to declare
    undeclared = [n for n, o in SIM if kinds_of(o) is None and inspect.signature(o).parameters]
    assert not undeclared, f"public sim functions without declared parameter kinds: {undeclared}"


def test_every_public_sim_class_is_declared():
    # a result record, an enum or an exception, or a class whose constructor is declared (the
    # environments' tasks, the batch's cases, the drawing specs)
    undeclared = [n for n, o in SIM_ALL if inspect.isclass(o) and kinds_of(o) is None and not is_exempt(o)]
    assert not undeclared, f"public sim classes without declared parameter kinds: {undeclared}"
    assert len(SIM_CLASSES) >= 4, SIM_CLASSES


@pytest.mark.parametrize("garbage", GARBAGE, ids=[type(g).__name__ for g in GARBAGE])
@pytest.mark.parametrize("name, obj", SIM_CHECKED,
                         ids=[n.removeprefix("legval.sim.") for n, _ in SIM_CHECKED])
def test_sim_refuses_garbage(name, obj, garbage):
    kinds = kinds_of(obj)
    args = {k: (kinds[k].example if isinstance(kinds[k], validate.Unchecked) else garbage)
            for k in _required(obj)}
    with budget(), pytest.raises(LegvalError) as info:
        obj(**args)
    assert str(info.value)


# --------------------------------------------------------------------------------------------
# the experiments' Python entry points: each command's function that a script calls
# --------------------------------------------------------------------------------------------

#: the names of a command module's Python entry points (what its ``run_cli`` calls)
ENTRY_NAMES = ("run", "run_experiment", "design_leg", "leg_video")


def _entry_points() -> list[tuple[str, object]]:
    from legval.experiments.commands import COMMANDS

    out = []
    for module, _ in COMMANDS.values():
        mod = importlib.import_module(module)
        for sub in modules_of(mod) if hasattr(mod, "__path__") else [mod]:
            found = [getattr(sub, n, None) for n in ENTRY_NAMES]
            out += [(f"{sub.__name__}.{f.__name__}", f) for f in found
                    if inspect.isfunction(f) and f.__module__ == sub.__name__]
    import legval.experiments.leg.video as video  # the friction command's video

    out.append(("legval.experiments.leg.video.leg_video", video.leg_video))
    return sorted(set(out), key=lambda t: t[0])


ENTRIES = _entry_points()
ENTRIES_REQUIRED = [(n, o) for n, o in ENTRIES if _required(o)]


def test_every_experiment_entry_point_is_declared():
    assert len(ENTRIES) >= 10, [n for n, _ in ENTRIES]
    undeclared = [n for n, o in ENTRIES if kinds_of(o) is None]
    assert not undeclared, f"experiment entry points without declared parameter kinds: {undeclared}"


@pytest.mark.parametrize("garbage", GARBAGE, ids=[type(g).__name__ for g in GARBAGE])
@pytest.mark.parametrize("name, obj", ENTRIES_REQUIRED,
                         ids=[n.removeprefix("legval.experiments.") for n, _ in ENTRIES_REQUIRED])
def test_experiment_entry_points_refuse_garbage(name, obj, garbage):
    with budget(), pytest.raises(LegvalError) as info:
        obj(**{k: garbage for k in _required(obj)})
    assert str(info.value)


# --------------------------------------------------------------------------------------------
# flags: a parameter that defaults to True or False takes only True or False
# --------------------------------------------------------------------------------------------

def _flag_parameters() -> list[tuple[str, object, str]]:
    out = []
    for name, obj in CALLABLES + SIM_ALL + ENTRIES:
        kinds = kinds_of(obj)
        if kinds is None:
            continue
        for p, param in inspect.signature(obj).parameters.items():
            if isinstance(param.default, bool) and not isinstance(kinds.get(p), validate.Unchecked):
                out.append((name, obj, p))
    return out


FLAGS = _flag_parameters()


def test_every_flag_is_declared_a_flag():
    """Every declared parameter whose default is a bool is checked as a flag (``"yes"``, 1 or NaN
    would otherwise be taken as true and run)."""
    assert len(FLAGS) >= 30, len(FLAGS)
    wrong = [f"{n}({p}): {type(kinds_of(o)[p]).__name__}" for n, o, p in FLAGS
             if not isinstance(kinds_of(o)[p], validate.Flag)]
    assert not wrong, "flags not declared validate.Flag: " + ", ".join(wrong)


@pytest.mark.parametrize("value", ["yes", 1, math.nan, None], ids=["str", "int", "nan", "None"])
def test_a_flag_refuses_what_is_not_a_bool(value):
    """The Flag kind itself: a typed error naming the parameter (numpy's bool_ is a bool)."""
    with pytest.raises(LegvalError, match="regulate"):
        validate.Flag().check("regulate", value)
    assert validate.Flag().check("regulate", np.bool_(False)) is False


# --------------------------------------------------------------------------------------------
# methods: every public method of a public class a user builds is declared too
# --------------------------------------------------------------------------------------------

def _methods() -> list[tuple[str, object, object]]:
    """(name, class, function) of every public method with parameters of the public classes of
    legval.theory and legval.sim (result records, enums, exceptions and the validation layer's
    kinds left out)."""
    out = []
    for name, cls in CALLABLES + SIM_ALL:
        if not inspect.isclass(cls) or is_exempt(cls) or issubclass(cls, validate.Kind):
            continue
        for m, f in vars(cls).items():
            fn = f.__func__ if isinstance(f, classmethod | staticmethod) else f
            if m.startswith("_") or not inspect.isfunction(fn):
                continue
            if [p for p in inspect.signature(fn).parameters if p not in ("self", "cls")]:
                out.append((f"{name}.{m}", cls, f))
    return out


METHODS = _methods()


def test_every_public_method_is_declared():
    """A public method checks its arguments like a function (``TorqueBox.symmetric("a", 1)``,
    ``RobotLeg.from_mjcf(b"...")`` and ``LegParams.replace(bogus=1)`` raised raw errors)."""
    names = {n for n, _, _ in METHODS}
    assert {"legval.sim.robot_leg.RobotLeg.from_mjcf", "legval.sim.robot_leg.RobotLeg.simulate",
            "legval.theory.robot_leg.TorqueBox.symmetric",
            "legval.theory.static_force.LegParams.replace"} <= names
    undeclared = [n for n, _, f in METHODS if kinds_of(_unbound(f)) is None]
    assert not undeclared, f"public methods without declared parameter kinds: {undeclared}"


def _robot_leg():
    from legval.models import model_path
    from legval.sim.robot_leg import RobotLeg

    return RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), "FR")


def _unbound(f):
    return f.__func__ if isinstance(f, classmethod | staticmethod) else f


#: RobotLeg's methods with a required argument (a method whose arguments all have valid defaults
#: has nothing to refuse here)
ROBOT_METHODS = [(n, f) for n, cls, f in METHODS if n.startswith("legval.sim.robot_leg.RobotLeg.")
                 and [p for p in _required(_unbound(f)) if p not in ("self", "cls")]]


@pytest.mark.parametrize("garbage", GARBAGE + [b"quadruped_leg.xml"],
                         ids=[type(g).__name__ for g in GARBAGE] + ["bytes"])
@pytest.mark.parametrize("name, f", ROBOT_METHODS, ids=[n.rsplit(".", 1)[1] for n, _ in ROBOT_METHODS])
def test_robot_leg_methods_refuse_garbage(name, f, garbage):
    """Garbage in each required argument of a RobotLeg method (on legval's quadruped) is a typed
    error, before any simulation."""
    required = [p for p in _required(_unbound(f)) if p not in ("self", "cls")]
    target = (lambda **kw: f.__get__(None, _robot_leg().__class__)(**kw)) if isinstance(f, classmethod) \
        else getattr(_robot_leg(), name.rsplit(".", 1)[1])
    with budget(), pytest.raises(LegvalError) as info:
        target(**{p: garbage for p in required})
    assert str(info.value)


@pytest.mark.parametrize("call", [
    lambda: __import__("legval.theory.robot_leg", fromlist=["TorqueBox"]).TorqueBox.symmetric("a", 1.0),
    lambda: __import__("legval.theory.robot_leg", fromlist=["TorqueBox"]).TorqueBox.of(None),
    lambda: __import__("legval.theory.robot_leg", fromlist=["TorqueBox"]).TorqueBox.symmetric(1.0, 1.0)
    .flipped("x", 1),
    lambda: legval.theory.static_force.LegParams.uniform_rods(0.15, 0.17, mu=0.2, h=0.24, M1max=43.0,
                                                              M2max=8.6).replace(bogus=1.0),
], ids=["symmetric-str", "of-None", "flipped-str", "replace-unknown-field"])
def test_theory_methods_refuse_garbage(call):
    with pytest.raises(LegvalError):
        call()


# --------------------------------------------------------------------------------------------
# classes across parameters, over the declared surface: how arrays combine, integration steps,
# intervals, bools inside sequences, which entry is not finite, nothing public left unchecked
# --------------------------------------------------------------------------------------------

def _array_kind(kind) -> validate.Reals | None:
    """The :class:`validate.Reals` of an array parameter (also inside Optional), else None."""
    inner = kind.kind if isinstance(kind, validate.Optional) else kind
    return inner if isinstance(inner, validate.Reals) else None


def _relations(obj) -> tuple:
    return getattr(obj, "__legval_relations__", ())


def _scalar_example(kind) -> float:
    """A number the array parameter accepts: its example, or the example's first entry."""
    inner = _array_kind(kind)
    example = inner.example if inner is not None else kind.example
    return float(np.ravel(np.asarray(example, dtype=float))[0]) if example is not None else 1.0


FUNCTIONS = [(n, o) for n, o in FUZZED if inspect.isfunction(o)]
ARRAYS = [(n, o, p) for n, o in FUNCTIONS for p, k in kinds_of(o).items() if _array_kind(k) is not None]
BROADCASTS = [(n, o, r) for n, o in FUNCTIONS for r in _relations(o) if isinstance(r, validate.Broadcast)]
STEP_BOUNDS = [(n, o, r) for n, o in FUNCTIONS for r in _relations(o) if isinstance(r, validate.StepBound)]
ORDERED = [(n, o, r) for n, o in FUNCTIONS for r in _relations(o) if isinstance(r, validate.Ordered)]


def _ids(rows) -> list[str]:
    return [f"{n.removeprefix('legval.theory.')}-{'-'.join(getattr(r, 'names', (r,)))}" for n, _, r in rows]


def _examples(obj) -> dict:
    return {k: kind.example for k, kind in kinds_of(obj).items()}


def test_every_public_theory_callable_is_checked():
    # a theory function declared all Unchecked is left out of the fuzzing (FUZZED) and so was never
    # called with bad values (stiffness_at took a string to a raw ValueError); theory has no MuJoCo
    # step loop: a hot-loop form is private to its module or a method of a checked parameter class
    unchecked = [f"{n}({k})" for n, o in CALLABLES if kinds_of(o)
                 for k, kind in kinds_of(o).items() if isinstance(kind, validate.Unchecked)]
    assert not unchecked, f"public theory parameters declared Unchecked: {unchecked}"


def test_several_arrays_declare_how_they_combine():
    # every function with two or more array parameters says how they combine: entry by entry
    # (Broadcast: shapes checked together, the broadcast capped) or not at all (Separate)
    missing = []
    for n, o in FUNCTIONS:
        arrays = {p for p, k in kinds_of(o).items() if _array_kind(k) is not None}
        if len(arrays) < 2:
            continue
        covered = {p for r in _relations(o) if isinstance(r, validate.Broadcast | validate.Separate)
                   for p in r.names}
        if arrays - covered:
            missing.append(f"{n}: {sorted(arrays - covered)}")
    assert not missing, f"array parameters without a Broadcast/Separate declaration: {missing}"
    assert len(BROADCASTS) >= 20, len(BROADCASTS)


def test_integration_parameters_are_declared_as_such():
    # every horizon is a Horizon (capped at MAX_HORIZON) and every step a StepSize bounded with its
    # horizon (StepBound), so that no integration can be asked for more than MAX_INTEGRATION_STEPS
    loose = []
    for n, o in FUNCTIONS:
        kinds, bound = kinds_of(o), {p for r in _relations(o) if isinstance(r, validate.StepBound)
                                     for p in r.names}
        for p, k in kinds.items():
            if p in ("tau_max", "t_max", "duration", "horizon") and not isinstance(k, validate.Horizon):
                loose.append(f"{n}({p}): {type(k).__name__}")
            if p in ("step", "max_step", "dt") and not isinstance(k, validate.StepSize):
                loose.append(f"{n}({p}): {type(k).__name__}")
            if isinstance(k, validate.StepSize | validate.Horizon) and p not in bound:
                loose.append(f"{n}({p}): no StepBound")
    assert not loose, loose
    assert len(STEP_BOUNDS) >= 3, STEP_BOUNDS


def test_intervals_are_declared_ordered():
    missing = [n for n, o in FUNCTIONS if {"lo", "hi"} <= set(kinds_of(o))
               and not any(isinstance(r, validate.Ordered) and r.names == ("lo", "hi")
                           for r in _relations(o))]
    assert not missing, missing
    assert ORDERED


@pytest.mark.parametrize("name, obj, rel", BROADCASTS, ids=_ids(BROADCASTS))
def test_arrays_that_do_not_broadcast_are_refused(name, obj, rel):
    # shapes (2,) and (3,) cannot broadcast: a typed error naming both (before: numpy's raw
    # ValueError from inside the formula)
    a, b = rel.names[:2]
    kinds = kinds_of(obj)
    args = {**_examples(obj), a: np.full(2, _scalar_example(kinds[a])),
            b: np.full(3, _scalar_example(kinds[b]))}
    for other in rel.names[2:]:
        args[other] = _scalar_example(kinds[other])
    with budget(), pytest.raises(validate.InvalidParameterError, match="must broadcast together") as info:
        obj(**args)
    assert f"{a} (2,)" in str(info.value) and f"{b} (3,)" in str(info.value)


@pytest.mark.parametrize("name, obj, rel", BROADCASTS, ids=_ids(BROADCASTS))
def test_a_broadcast_beyond_the_cap_is_refused(name, obj, rel):
    # each input of 4000 entries is far under MAX_POINTS, their broadcast (4000, 4000) = 1.6e7 is
    # over it: refused before the work (before: contact_force computed 2.5e7 entries)
    a, b = rel.names[:2]
    kinds = kinds_of(obj)
    n = 4000
    assert n < validate.MAX_POINTS < n * n
    args = {**_examples(obj), a: np.full((n, 1), _scalar_example(kinds[a])),
            b: np.full((1, n), _scalar_example(kinds[b]))}
    for other in rel.names[2:]:
        args[other] = _scalar_example(kinds[other])
    with budget(), pytest.raises(validate.InvalidParameterError, match=r"at most 1e\+07") as info:
        obj(**args)
    assert "broadcast to shape (4000, 4000)" in str(info.value)


@pytest.mark.parametrize("name, obj, rel", STEP_BOUNDS, ids=_ids(STEP_BOUNDS))
@pytest.mark.parametrize("step_factor", [1e-300, 0.5 / validate.MAX_INTEGRATION_STEPS])
def test_an_integration_of_too_many_steps_is_refused(name, obj, rel, step_factor):
    # horizon/step above MAX_INTEGRATION_STEPS (1e6): refused at entry, the cap in the message
    # (before: liftoff(max_step=1e-300) and liftoff_many(step=1e-300) ran on for ever)
    horizon, step = rel.names
    h = kinds_of(obj)[horizon].example
    with budget(), pytest.raises(validate.InvalidParameterError, match=r"at most 1e\+06 integration steps"):
        obj(**{**_examples(obj), step: h * step_factor})


@pytest.mark.parametrize("name, obj, rel", STEP_BOUNDS, ids=_ids(STEP_BOUNDS))
@pytest.mark.parametrize("horizon_value", [1e300, 2 * validate.MAX_HORIZON, 0.0, -1.0])
def test_an_integration_horizon_is_capped(name, obj, rel, horizon_value):
    # (before: slip_or_liftoff took tau_max = 1e300 and, on a bounded orbit, did not end)
    horizon, _ = rel.names
    with budget(), pytest.raises(validate.InvalidParameterError, match=horizon):
        obj(**{**_examples(obj), horizon: horizon_value})


@pytest.mark.parametrize("name, obj, rel", STEP_BOUNDS, ids=_ids(STEP_BOUNDS))
@pytest.mark.parametrize("step_value", [0.0, -0.01])
def test_an_integration_step_must_be_positive(name, obj, rel, step_value):
    # (before: slip_or_liftoff(max_step=0) reached scipy's raw ValueError)
    _, step = rel.names
    with budget(), pytest.raises(validate.InvalidParameterError, match=f"{step} must be > 0"):
        obj(**{**_examples(obj), step: step_value})


@pytest.mark.parametrize("name, obj, rel", ORDERED, ids=_ids(ORDERED))
def test_an_empty_interval_is_refused(name, obj, rel):
    # lo = hi (and lo > hi) is no interval: a typed error (before: local_extrema returned nothing)
    lo, hi = rel.names
    kinds = kinds_of(obj)
    v = _scalar_example(kinds[lo].kind if isinstance(kinds[lo], validate.Optional) else kinds[lo])
    for a, b in ((v, v), (v + 0.1, v)):
        with budget(), pytest.raises(validate.InvalidParameterError, match=f"{lo} must be < {hi}"):
            obj(**{**_examples(obj), lo: a, hi: b})


BOOLS_INSIDE = [lambda v: [v, True], lambda v: [v, np.bool_(False)], lambda v: ((v,), (np.True_,)),
                lambda v: [[v, v], [v, False]]]


@pytest.mark.parametrize("name, obj, param", ARRAYS, ids=[f"{n.removeprefix('legval.theory.')}-{p}"
                                                          for n, _, p in ARRAYS])
def test_a_bool_inside_a_sequence_is_refused(name, obj, param):
    # np.asarray([0.05, True]) is a float array: the bool became 1.0 (before: max_friction computed
    # at x = 0 for False, walking.eta took True as 1 rad); every array parameter refuses it
    v = _scalar_example(kinds_of(obj)[param])
    for make in BOOLS_INSIDE:
        with budget(), pytest.raises(validate.InvalidParameterError, match=f"{param}.*holds a bool"):
            obj(**{**_examples(obj), param: make(v)})


FINITE_ARRAYS = [(n, o, p) for n, o, p in ARRAYS if _array_kind(kinds_of(o)[p]).options.get("finite", True)]


@pytest.mark.parametrize("name, obj, param", FINITE_ARRAYS, ids=[f"{n.removeprefix('legval.theory.')}-{p}"
                                                                 for n, _, p in FINITE_ARRAYS])
@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_a_nonfinite_entry_is_named_by_its_index(name, obj, param, bad):
    # the message names the violation: which entry is not finite (before: "must be finite; got [nan]"
    # or, in plot_friction, only the shape)
    kind = kinds_of(obj)[param]
    example = np.asarray(_array_kind(kind).example, dtype=float)
    a = example.copy() if example.ndim else np.full(3, _scalar_example(kind))  # keeps a declared shape
    a.flat[-1] = bad
    where = ", ".join(str(int(i)) for i in np.unravel_index(a.size - 1, a.shape))
    with budget(), pytest.raises(validate.InvalidParameterError, match="must be finite") as info:
        obj(**{**_examples(obj), param: a.tolist()})
    assert f"{param}[{where}] = {bad!r}" in str(info.value), str(info.value)
