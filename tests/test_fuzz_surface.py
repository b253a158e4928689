"""The generated boundary test: every public callable of ``legval.theory`` (listed from the package
itself, not from a hand-kept list) is declared, and holds under random, mostly bad, arguments.

Listing: the modules of the ``legval.theory`` subpackage, walked from its own ``__path__`` (the
theory folder; ``legval.__path__`` of a source checkout holds the repository root too, which
``pkgutil.walk_packages`` would recurse through), less the validation layer itself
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


def theory_modules() -> list:
    mods = [legval.theory]
    for info in pkgutil.walk_packages(legval.theory.__path__, "legval.theory."):
        if info.name not in LAYER:
            mods.append(importlib.import_module(info.name))
    return mods


def public_callables() -> list[tuple[str, object]]:
    out = []
    for mod in theory_modules():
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
