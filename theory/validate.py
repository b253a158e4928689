"""The one validation layer of legval's boundaries: public functions, environments and CLI commands.

Each check takes the parameter's name and its value, returns the value in canonical form (a
float, an int, a compiled regex, a path) and raises :class:`~legval.theory.errors.InvalidParameterError`
naming the parameter, the value and the violated condition. Boundaries call these once, before
any long work; internal helpers then trust their inputs.

Conditions:

* numbers (:func:`real`): real and finite — ``bool``, strings and other objects are refused
  (``True`` is not 1 m);
* durations, step and record counts (:func:`steps`, :func:`count`): positive, and no more steps
  than a run can record in memory (:data:`MAX_RECORD_BYTES`);
* tolerances (:func:`tolerance`): inside [:data:`MIN_RTOL`, :data:`MAX_RTOL`]; iteration counts
  (:func:`count`): integers in a stated range;
* arrays of reals (:func:`reals`): no bool array and no bool inside a list or tuple; a non-finite
  entry named by its index;
* several parameters together (:class:`Relation`, declared with :func:`declare`): arrays combined
  entry by entry broadcast together within :data:`MAX_POINTS` (:class:`Broadcast`), intervals
  ordered (:class:`Ordered`), integrations of at most :data:`MAX_INTEGRATION_STEPS` steps
  (:class:`StepBound`) over a horizon of at most :data:`MAX_HORIZON` (:class:`Horizon`);
* regular expressions (:func:`regex`) compiled, paths (:func:`writable_dir`, :func:`writable_file`)
  writable — probed by creating (and removing) a file, which is what a later write needs.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import math
import numbers
import os
import re
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from legval.theory.errors import InvalidParameterError

#: the most memory (bytes) a single run's records may take: 8 GiB, or a quarter of the physical
#: memory if that is less (a run recording more would die of MemoryError after a long start)
MAX_RECORD_BYTES = 8 * 2**30
#: relative tolerances of the ODE integrations: scipy raises anything below 100 machine epsilons
#: to that floor, and atol = rtol·1e-2 = 0 (rtol = 0) stalls its step-size control (measured: a
#: lift-off at rtol = 0 does not finish); above 1e-3 the events are located too coarsely
MIN_RTOL = 100 * float(np.finfo(float).eps)
MAX_RTOL = 1e-3


#: magnitudes of physical parameters (SI): at most 1e12, and scales that formulas divide by
#: (lengths, masses of the body, g) 0 or at least 1e-12; their fourth powers, as in (1.23), and
#: products of a few of them stay normal floating-point numbers (1e308 or 1e-320 overflow, or
#: lose all digits, in the first formula)
MIN_MAGNITUDE = 1e-12
MAX_MAGNITUDE = 1e12


def _memory_bytes() -> int:
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return 4 * MAX_RECORD_BYTES


def record_budget() -> int:
    """Bytes a run's records may take: min(:data:`MAX_RECORD_BYTES`, physical memory / 4)."""
    return min(MAX_RECORD_BYTES, _memory_bytes() // 4)


#: the most entries an array argument (foot positions, angles ...) and a grid size may have:
#: 1e7 float64 values are 80 MB, and a vectorized law keeps a few tens of such temporaries
MAX_POINTS = 10**7


def show(value: object, width: int = 60) -> str:
    """``repr(value)`` cut to ``width`` characters (an integer of 400 digits is not echoed whole)."""
    text = repr(value)
    return text if len(text) <= width else f"{text[:width - 5]}...{text[-2:]}"


def typed(value: object) -> str:
    """``value`` shown with its type, e.g. ``'1' (str)``."""
    return f"{show(value)} ({type(value).__name__})"


def is_real(value: object) -> bool:
    """True for a real number that is not a bool (Python or numpy of any width, or a 0-d numpy
    array of such; finite or not)."""
    if type(value) is float or type(value) is int:  # the common case without the ABC checks; a bool is not
        return True
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iuf"
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def to_float(name: str, value: object) -> float:
    """A real (:func:`is_real`) as a Python float (float64), with no range check; an integer too
    large for a float (``10**400``) is an :class:`InvalidParameterError`, not an OverflowError."""
    if not is_real(value):
        raise InvalidParameterError(f"{name} must be a real number; got {typed(value)}")
    try:
        return float(value)
    except OverflowError:
        raise InvalidParameterError(f"{name} must be a finite real number; got {show(value)}, an integer "
                                    f"beyond the float range (|x| < 1.8e308)") from None


def real(name: str, value: object, *, lo: float | None = None, hi: float | None = None,
         lo_open: bool = False, hi_open: bool = False, unit: str = "", physical: bool = False,
         divisor: bool = False) -> float:
    """``value`` as a float, after checking that it is a finite real in [lo, hi] (ends open if asked),
    if ``physical`` of magnitude at most :data:`MAX_MAGNITUDE`, and if ``divisor`` (a scale that
    formulas divide by) 0 or of magnitude at least :data:`MIN_MAGNITUDE`.

    Raises:
        InvalidParameterError: a bool, a string or another non-number, NaN/inf, or out of range.
    """
    u = f" {unit}" if unit else ""
    if not is_real(value):
        raise InvalidParameterError(f"{name} must be a real number{u}; got {show(value)} "
                                    f"({type(value).__name__})")
    v = to_float(name, value)
    if not math.isfinite(v):
        raise InvalidParameterError(f"{name} must be finite; got {value!r}")
    if lo is not None and not (v > lo if lo_open else v >= lo):
        raise InvalidParameterError(f"{name} must be {'>' if lo_open else '>='} {lo:g}{u}; got {value!r}")
    if hi is not None and not (v < hi if hi_open else v <= hi):
        raise InvalidParameterError(f"{name} must be {'<' if hi_open else '<='} {hi:g}{u}; got {value!r}")
    if (physical or divisor) and not abs(v) <= MAX_MAGNITUDE:
        raise InvalidParameterError(f"{name} must be of magnitude <= {MAX_MAGNITUDE:g}{u} (SI); "
                                    f"got {value!r}")
    if divisor and v != 0 and not abs(v) >= MIN_MAGNITUDE:
        raise InvalidParameterError(f"{name} must be 0 or of magnitude >= {MIN_MAGNITUDE:g}{u} (SI): "
                                    f"formulas divide by it; got {value!r}")
    return v


def positive(name: str, value: object, unit: str = "") -> float:
    """A finite real > 0 (a length, a mass, a duration ...)."""
    return real(name, value, lo=0.0, lo_open=True, unit=unit)


def is_integer(value: object) -> bool:
    """True for an integer that is not a bool (Python or numpy of any width, or a 0-d numpy array)."""
    if type(value) is int:
        return True
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iu"
    return isinstance(value, numbers.Integral) and not isinstance(value, bool | np.bool_)


def count(name: str, value: object, *, lo: int = 1, hi: int | None = None) -> int:
    """An integer (not a bool, not a float) in [lo, hi], as a Python int."""
    if not is_integer(value):
        raise InvalidParameterError(f"{name} must be an integer; got {typed(value)}")
    v = int(value)
    if v < lo or (hi is not None and v > hi):
        rng = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        raise InvalidParameterError(f"{name} must be an integer {rng}; got {show(value)}")
    return v


def sign(name: str, value: object, what: str = "") -> int:
    """+1 or −1 as a Python int (an integer, not a bool and not a float)."""
    if not is_integer(value) or int(value) not in (1, -1):
        w = f" ({what})" if what else ""
        raise InvalidParameterError(f"{name}{w} must be +1 or -1; got {typed(value)}")
    return int(value)


def flag(name: str, value: object) -> bool:
    """True or False (a Python or numpy bool; not 0/1, not a string)."""
    if not isinstance(value, bool | np.bool_):
        raise InvalidParameterError(f"{name} must be True or False; got {typed(value)}")
    return bool(value)


def choice(name: str, value: object, options: tuple) -> object:
    """One of ``options`` (compared by equality and type: ``1`` is not ``True``)."""
    for o in options:
        if type(value) is type(o) and value == o:
            return o
    raise InvalidParameterError(f"{name} must be one of {list(options)!r}; got {show(value)}")


def _holds_bool(seq: object, depth: int = 0) -> bool:
    """True if the list/tuple ``seq`` holds a bool or numpy bool at any depth (or a bool array):
    ``np.asarray([0.05, True])`` is a float array, so the bool must be found before converting."""
    if depth > 32:  # deeper than any array legval takes; np.asarray refuses it
        return False
    types = {type(v) for v in seq}  # type: ignore[attr-defined]
    if bool in types or np.bool_ in types:
        return True
    if not any(issubclass(t, list | tuple | np.ndarray) for t in types):  # flat: one pass only
        return False
    for v in seq:  # type: ignore[attr-defined]
        if isinstance(v, list | tuple) and _holds_bool(v, depth + 1):
            return True
        if isinstance(v, np.ndarray) and (v.dtype == np.bool_ or (v.dtype == object and _holds_bool(
                v.ravel().tolist(), depth + 1))):
            return True
    return False


def nonfinite_error(name: str, a: np.ndarray, unit: str = "") -> InvalidParameterError:
    """The error for a float array ``a`` with NaN or infinite entries: the first one's value and
    index, and how many there are."""
    u = f" ({unit})" if unit else ""
    bad = ~np.isfinite(a)
    first = np.unravel_index(int(np.flatnonzero(bad)[0]), a.shape)
    where = f"{name.split(' (')[0]}[{', '.join(str(int(i)) for i in first)}]"
    n = int(np.count_nonzero(bad))
    return InvalidParameterError(f"{name} must be finite{u} in every entry; {where} = {float(a[first])!r}"
                                 f" ({n} non-finite {'entry' if n == 1 else 'entries'} of {a.size})")


def reals(name: str, value: object, *, finite: bool = True, max_size: int = MAX_POINTS,
          ndim: int | None = None, min_size: int = 0, unit: str = "",
          shape: tuple[int, ...] | None = None) -> float | np.ndarray:
    """A real number or an array of them (any shape): a Python float for a scalar number, a
    float64 array for an array (a 0-d array stays one) or a sequence. Refused: None, strings,
    bools and bool arrays — and a bool anywhere inside a list or tuple (``[0.05, True]`` is not
    ``[0.05, 1.0]``) —, complex, objects, ragged sequences, more than ``max_size`` entries,
    fewer than ``min_size``, a number of dimensions other than ``ndim`` (when given), a shape
    other than ``shape`` (when given), and — if ``finite`` — NaN or infinite entries (the message
    names the first one's index). An ndarray of a real dtype is not scanned element by element."""
    u = f" ({unit})" if unit else ""
    if is_real(value) and not isinstance(value, np.ndarray) and ndim in (None, 0) and shape in (None, ()):
        v = to_float(name, value)
        if finite and not math.isfinite(v):
            raise InvalidParameterError(f"{name} must be finite{u}; got {value!r}")
        return v
    if value is None or isinstance(value, str | bytes | dict | set):
        raise InvalidParameterError(f"{name} must be a real number or an array of reals{u}; got "
                                    f"{typed(value)}")
    if isinstance(value, np.ndarray):
        size = value.size
    else:
        try:
            size = len(value)  # type: ignore[arg-type]
        except TypeError:
            raise InvalidParameterError(f"{name} must be a real number or an array of reals{u}; got "
                                        f"{typed(value)}") from None
    if size > max_size:  # before converting a huge sequence
        raise InvalidParameterError(f"{name} must have at most {max_size:.3g} entries; got {size:.3g}")
    if isinstance(value, list | tuple) and _holds_bool(value):
        raise InvalidParameterError(f"{name} must be an array of real numbers{u}; got {show(value)}, "
                                    f"which holds a bool (True is not 1)")
    try:
        a = np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameterError(f"{name} must be a real number or a rectangular array of reals{u}; "
                                    f"got {show(value)}") from None
    if a.dtype.kind not in "iuf":
        raise InvalidParameterError(f"{name} must be a real number or an array of reals{u}; got "
                                    f"{show(value)} (dtype {a.dtype})")
    if a.size > max_size:
        raise InvalidParameterError(f"{name} must have at most {max_size:.3g} entries; got {a.size:.3g}")
    if a.size < min_size:
        raise InvalidParameterError(f"{name} must have at least {min_size} entries; got {a.size}")
    if ndim is not None and a.ndim != ndim:
        raise InvalidParameterError(f"{name} must be a {ndim}-dimensional array; got shape {a.shape}")
    if shape is not None and a.shape != shape:
        raise InvalidParameterError(f"{name} must have shape {shape}; got {a.shape}")
    a = a.astype(np.float64)
    if finite and not np.all(np.isfinite(a)):
        raise nonfinite_error(name, a, unit)
    return a


def max_steps(bytes_per_step: int) -> int:
    """The most steps whose records (``bytes_per_step`` each) fit in :func:`record_budget`."""
    return max(1, record_budget() // bytes_per_step)


def steps(name: str, duration: object, dt: float, bytes_per_step: int) -> int:
    """The number of steps of length ``dt`` (s) in ``duration`` (s), checked: duration a finite
    real > 0 and the steps' records within :func:`record_budget`."""
    d = positive(name, duration, "s")
    n = d / dt
    cap = max_steps(bytes_per_step)
    if not n <= cap:
        raise InvalidParameterError(
            f"{name} = {duration!r} s is {n:.3g} steps of {dt:g} s; their records ({bytes_per_step} B "
            f"per step) must fit in {record_budget() / 2**30:.3g} GiB, i.e. {name} <= {cap * dt:.6g} s")
    return max(1, int(round(n)))


def tolerance(name: str, value: object, lo: float = MIN_RTOL, hi: float = MAX_RTOL) -> float:
    """A relative tolerance in [lo, hi] (default [:data:`MIN_RTOL`, :data:`MAX_RTOL`])."""
    return real(name, value, lo=lo, hi=hi)


def regex(name: str, pattern: object) -> re.Pattern[str]:
    """``pattern`` compiled (a string that is a valid Python regular expression)."""
    if not isinstance(pattern, str):
        raise InvalidParameterError(f"{name} must be a regular expression string; got {pattern!r}")
    try:
        return re.compile(pattern)
    except re.error as exc:
        raise InvalidParameterError(f"{name} must be a valid regular expression; got {pattern!r}: "
                                    f"{exc}") from None


def writable_dir(name: str, path: object) -> Path:
    """``path`` as a folder that is or can be made writable, checked without creating it.

    The folder itself, or its nearest existing parent when it does not exist yet, must be a
    folder in which a file can be created (probed with a temporary file, removed at once:
    permission bits alone say nothing for root or on a read-only mount).

    Raises:
        InvalidParameterError: it (or a parent) is a file, or no file can be created there.
    """
    if not isinstance(path, str | os.PathLike) or str(path) == "":
        raise InvalidParameterError(f"{name} must be a folder path; got {path!r}")
    p = Path(path)
    base = next((q for q in (p, *p.parents) if q.exists()), Path("."))
    if not base.is_dir():
        where = "it" if base == p else f"{str(base)!r}"
        raise InvalidParameterError(f"{name} {str(p)!r} must be a folder, but {where} is a file")
    try:
        with tempfile.NamedTemporaryFile(dir=base, prefix=".legval-write-probe-"):
            pass
    except OSError as exc:
        raise InvalidParameterError(f"{name} {str(p)!r} must be writable, but {str(base)!r} is not: "
                                    f"{exc.strerror or exc}") from None
    return p


def writable_file(name: str, path: object) -> Path:
    """``path`` as a file that can be written: not a folder, its folder writable (:func:`writable_dir`)."""
    if not isinstance(path, str | os.PathLike) or str(path) == "":
        raise InvalidParameterError(f"{name} must be a file path; got {path!r}")
    p = Path(path)
    if p.is_dir():
        raise InvalidParameterError(f"{name} {str(p)!r} must be a file, but it is a folder")
    writable_dir(f"the folder of {name}", p.parent if str(p.parent) else Path("."))
    if p.exists() and not os.access(p, os.W_OK):
        raise InvalidParameterError(f"{name} {str(p)!r} must be writable; it is read-only")
    return p


# --------------------------------------------------------------------------------------------
# Declared parameter kinds: one declaration per public function, checked once at entry
# --------------------------------------------------------------------------------------------

class Kind:
    """A parameter kind: :meth:`check` returns the value in canonical form or raises
    :class:`InvalidParameterError`; :attr:`example` is a valid value (the generated tests start
    from it)."""

    example: object = None

    def check(self, name: str, value: object) -> object:  # pragma: no cover - abstract
        raise NotImplementedError


class Real(Kind):
    """A finite real number (:func:`real`), returned as a Python float."""

    def __init__(self, example: float = 1.0, **limits: object) -> None:
        self.example, self.limits = example, limits

    def check(self, name: str, value: object) -> float:
        return real(name, value, **self.limits)  # type: ignore[arg-type]


class Tolerance(Kind):
    """A relative tolerance (:func:`tolerance`)."""

    def __init__(self, example: float = 1e-9, lo: float = MIN_RTOL, hi: float = MAX_RTOL) -> None:
        self.example, self.lo, self.hi = example, lo, hi

    def check(self, name: str, value: object) -> float:
        return tolerance(name, value, self.lo, self.hi)


class Count(Kind):
    """An integer in [lo, hi] (:func:`count`): grid sizes, steps, iterations; ``hi`` is the cap
    that keeps the work within memory and time."""

    def __init__(self, example: int = 5, lo: int = 1, hi: int | None = None, what: str = "") -> None:
        self.example, self.lo, self.hi, self.what = example, lo, hi, what

    def check(self, name: str, value: object) -> int:
        return count(f"{name} ({self.what})" if self.what else name, value, lo=self.lo, hi=self.hi)


class Sign(Kind):
    """+1 or −1 (:func:`sign`), e.g. the knee bend γ."""

    example = 1

    def __init__(self, what: str = "") -> None:
        self.what = what

    def check(self, name: str, value: object) -> int:
        return sign(name, value, self.what)


class Flag(Kind):
    """True or False (:func:`flag`)."""

    def __init__(self, example: bool = True) -> None:
        self.example = example

    def check(self, name: str, value: object) -> bool:
        return flag(name, value)


class Choice(Kind):
    """One of a few values (:func:`choice`)."""

    def __init__(self, *options: object) -> None:
        self.options, self.example = options, options[0]

    def check(self, name: str, value: object) -> object:
        return choice(name, value, self.options)


class Reals(Kind):
    """A real or an array of reals (:func:`reals`), returned as a float or a float64 array."""

    def __init__(self, example: object = 0.1, **options: object) -> None:
        self.example, self.options = example, options

    def check(self, name: str, value: object) -> float | np.ndarray:
        return reals(name, value, **self.options)  # type: ignore[arg-type]


class Instance(Kind):
    """An instance of a class (parameters such as LegParams, already validated when built);
    ``example`` is a function returning a valid one."""

    def __init__(self, cls: type | tuple[type, ...], example: object = None) -> None:
        self.cls, self._example = cls, example

    @property
    def example(self) -> object:  # type: ignore[override]
        return self._example() if callable(self._example) else self._example

    def check(self, name: str, value: object) -> object:
        if not isinstance(value, self.cls):
            classes = self.cls if isinstance(self.cls, tuple) else (self.cls,)
            names = " or ".join(c.__name__ for c in classes)
            raise InvalidParameterError(f"{name} must be a {names}; got {typed(value)}")
        return value


class Optional(Kind):
    """None, or a value of ``kind``."""

    def __init__(self, kind: Kind, example: object = None) -> None:
        self.kind, self.example = kind, example

    def check(self, name: str, value: object) -> object:
        return None if value is None else self.kind.check(name, value)


#: the longest horizon (τ units) of a theory integration (lift-off, slip): 100 times the default
#: horizon of a lift-off; a longer one (an orbit that neither closes nor lifts off) does not end in
#: reasonable time
MAX_HORIZON = 1e4
#: the most steps an integration may be asked for: horizon / step ≤ 1e6 (an adaptive integrator
#: with a step cap, or a fixed-step one, takes at least that many; measured, slip_or_liftoff on a
#: bounded orbit takes 1.4 s per 1e4 steps, so the cap is a few minutes at most). The horizon at its
#: cap (1e4) runs at steps down to 0.01.
MAX_INTEGRATION_STEPS = 10**6


class Horizon(Real):
    """An integration horizon (τ units): a :class:`Real` in (0, ``hi``], ``hi`` = :data:`MAX_HORIZON`."""

    def __init__(self, example: float = 5.0, hi: float = MAX_HORIZON) -> None:
        super().__init__(example, lo=0.0, lo_open=True, hi=hi)


class StepSize(Real):
    """An integration step (τ or σ units): a :class:`Real` > 0 (and ≤ ``hi`` when given); with its
    horizon it is bounded below by :class:`StepBound` (horizon / step ≤ :data:`MAX_INTEGRATION_STEPS`)."""

    def __init__(self, example: float = 0.01, hi: float | None = None) -> None:
        super().__init__(example, lo=0.0, lo_open=True, hi=hi)


class Relation:
    """A condition on several parameters together, checked at entry after each is converted by
    its kind (:func:`declare`'s positional arguments)."""

    names: tuple[str, ...] = ()

    def check(self, qual: str, values: dict[str, object]) -> None:  # pragma: no cover - abstract
        raise NotImplementedError


def _listing(names: list[str]) -> str:
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


class Broadcast(Relation):
    """Array parameters combined entry by entry: their shapes must broadcast together (numpy's
    rules) to at most ``max_size`` entries (default :data:`MAX_POINTS`) — each may be under the
    cap while their broadcast is not. None (an optional one left out) takes no part."""

    def __init__(self, *names: str, max_size: int = MAX_POINTS) -> None:
        self.names, self.max_size = names, max_size

    def check(self, qual: str, values: dict[str, object]) -> None:
        given = [(n, np.shape(values[n])) for n in self.names if values[n] is not None]
        listed = ", ".join(f"{n} {s}" for n, s in given)
        try:
            shape = np.broadcast_shapes(*(s for _, s in given))
        except ValueError:
            raise InvalidParameterError(f"{qual}(): {_listing([n for n, _ in given])} must broadcast "
                                        f"together (numpy's rules); got shapes {listed}") from None
        size = math.prod(shape)
        if size > self.max_size:
            raise InvalidParameterError(f"{qual}(): {_listing([n for n, _ in given])} broadcast to "
                                        f"shape {shape}, {size:.3g} entries; at most {self.max_size:.3g} "
                                        f"(shapes {listed})")


class Separate(Relation):
    """Array parameters that are not combined entry by entry (a family's members and its curve's
    points; values converted one by one): their shapes are independent. Declared so that every
    function with several array parameters says how they combine."""

    def __init__(self, *names: str, why: str) -> None:
        self.names, self.why = names, why

    def check(self, qual: str, values: dict[str, object]) -> None:
        return None


class Ordered(Relation):
    """Two ends of an interval: ``lo`` < ``hi`` when both are given (None: a default end)."""

    def __init__(self, lo: str, hi: str) -> None:
        self.names = (lo, hi)

    def check(self, qual: str, values: dict[str, object]) -> None:
        lo, hi = (values[n] for n in self.names)
        if lo is not None and hi is not None and not lo < hi:  # type: ignore[operator]
            raise InvalidParameterError(f"{qual}(): {self.names[0]} must be < {self.names[1]} (an interval); "
                                        f"got {self.names[0]}={lo!r}, {self.names[1]}={hi!r}")


class StepBound(Relation):
    """An integration's horizon and its step: horizon / step ≤ ``max_steps`` (default
    :data:`MAX_INTEGRATION_STEPS`), i.e. step ≥ horizon / max_steps."""

    def __init__(self, horizon: str, step: str, max_steps: int = MAX_INTEGRATION_STEPS) -> None:
        self.names, self.max_steps = (horizon, step), max_steps

    def check(self, qual: str, values: dict[str, object]) -> None:
        (hn, sn), (horizon, step) = self.names, (values[n] for n in self.names)
        if not horizon / step <= self.max_steps:  # type: ignore[operator]
            raise InvalidParameterError(
                f"{qual}(): {hn}/{sn} = {horizon!r}/{step!r} = {horizon / step:.3g} steps; at most "  # type: ignore[operator]
                f"{self.max_steps:.0e} integration steps, i.e. {sn} >= {hn}/{self.max_steps:.0e} = "
                f"{horizon / self.max_steps:.3g}")  # type: ignore[operator]


def declare(*notes: str | Relation | None, **kinds: Kind):
    """Decorator: check every argument of the function against its declared :class:`Kind` once,
    at entry, and call it with the canonical values (floats as Python floats, counts as ints,
    arrays as float64). Every parameter must be declared (checked when the module is imported);
    the kinds are kept as ``fn.__legval_kinds__``. A call with missing or unknown arguments is an
    :class:`InvalidParameterError` too.

    Positional ``notes``: a string documents where a result may hold ±inf or NaN for valid
    arguments (kept as ``fn.__legval_nonfinite__``; without it every number returned for valid
    arguments is finite); each :class:`Relation` (:class:`Broadcast`, :class:`Ordered`,
    :class:`StepBound`, :class:`Separate`) is a condition on several parameters, checked after
    their kinds (kept as ``fn.__legval_relations__``)."""
    texts = [n for n in notes if isinstance(n, str)]
    relations = tuple(n for n in notes if isinstance(n, Relation))
    if len(texts) > 1 or len(texts) + len(relations) + notes.count(None) != len(notes):
        raise TypeError(f"declare: positional notes are one string and Relations; got {notes!r}")
    nonfinite = texts[0] if texts else None

    def wrap(fn):
        sig = inspect.signature(fn)
        names = [n for n, p in sig.parameters.items() if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
        missing, extra = set(names) - set(kinds), set(kinds) - set(names)
        related = {n for r in relations for n in r.names} - set(names)
        if missing or extra or related:
            raise TypeError(f"declare({fn.__qualname__}): undeclared {sorted(missing)}, "
                            f"unknown {sorted(extra | related)}")
        qual = fn.__qualname__
        params_ = sig.parameters
        # the fast path: positional-or-keyword parameters only (no *args, keyword-only, positional-only)
        simple = all(p.kind is p.POSITIONAL_OR_KEYWORD for p in params_.values())
        order = [(n, kinds[n]) for n in names]
        required = {n for n, p in params_.items() if p.default is p.empty}
        defaults = {n: p.default for n, p in params_.items() if p.default is not p.empty}
        checks = {n: k for n, k in kinds.items() if not isinstance(k, Checked | Unchecked)}

        if not checks and not relations:  # nothing to check (the function checks, or a hot-loop helper)
            fn.__legval_kinds__, fn.__legval_nonfinite__, fn.__legval_relations__ = kinds, nonfinite, ()
            return fn

        def related_ok(values: dict[str, object]) -> None:
            if relations:
                full = {**defaults, **values}
                for r in relations:
                    r.check(qual, full)

        @functools.wraps(fn)
        def checked(*args, **kwargs):
            if simple and len(args) <= len(order) and all(k in kinds for k in kwargs):
                for i, (name, kind) in enumerate(order[:len(args)]):
                    if name in kwargs:
                        raise InvalidParameterError(f"{qual}(): multiple values for argument {name!r}")
                    if name in checks:
                        args = (*args[:i], kind.check(name, args[i]), *args[i + 1:])
                given = set(kwargs) | {n for n, _ in order[:len(args)]}
                if not required <= given:
                    raise InvalidParameterError(f"{qual}(): missing argument(s) {sorted(required - given)}")
                for name, value in kwargs.items():
                    if name in checks:
                        kwargs[name] = checks[name].check(name, value)
                if relations:
                    related_ok({**dict(zip(names, args, strict=False)), **kwargs})
                return fn(*args, **kwargs)
            try:
                bound = sig.bind(*args, **kwargs)
            except TypeError as exc:
                raise InvalidParameterError(f"{qual}(): {exc}") from None
            arguments = bound.arguments
            for name, value in arguments.items():
                kind = checks.get(name)  # *args, **kwargs are not declared: passed on as they are
                if kind is not None:
                    arguments[name] = kind.check(name, value)
            related_ok(dict(arguments))
            return fn(*bound.args, **bound.kwargs)

        checked.__legval_kinds__ = kinds
        checked.__legval_nonfinite__ = nonfinite
        checked.__legval_relations__ = relations
        return checked

    return wrap


def self_checked(fn=None, /, **kinds: Kind):
    """Decorator: the function checks its own arguments (a runner that validates them with this
    module before any work); those named in ``kinds`` are converted first, as :func:`declare` does
    (numbers to float64 and int, so numpy scalars run as the numbers they hold), the others are
    declared :class:`Checked` — except a parameter whose default is ``True`` or ``False``, which is
    a :class:`Flag`. ``@self_checked`` or ``@self_checked(x=Real(), ...)``. The generated
    boundary tests hold it to that: garbage in any required argument is a typed error."""

    def wrap(f):
        params_ = {n: p for n, p in inspect.signature(f).parameters.items()
                   if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}
        # a parameter whose default is True or False is a flag: checked as one unless declared
        checked = declare(**{n: kinds[n] if n in kinds else (Flag(p.default) if isinstance(p.default, bool)
                                                             else Checked())
                             for n, p in params_.items()})(f)
        checked.__legval_self_checked__ = True
        return checked

    return wrap if fn is None else wrap(fn)


def internal(reason: str):
    """Decorator: declare every parameter of ``fn`` :class:`Unchecked` for ``reason`` — a building
    block whose callers build and check its arguments (MuJoCo model and data in a step loop, where a
    check per call would cost more than the step); not wrapped, no cost."""

    def wrap(fn):
        names = [n for n, p in inspect.signature(fn).parameters.items()
                 if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
        return declare(**{n: Unchecked(reason) for n in names})(fn)

    return wrap


def replaced(obj: Any, changes: dict[str, Any]) -> Any:
    """``dataclasses.replace(obj, **changes)`` for a parameter dataclass: a name that is not one of
    its fields is an :class:`InvalidParameterError` naming it and the fields (the new values are
    checked by the class itself, as when it is built)."""
    fields = [f.name for f in dataclasses.fields(obj) if f.init]
    unknown = sorted(set(changes) - set(fields))
    if unknown:
        raise InvalidParameterError(f"{type(obj).__name__}.replace: unknown field(s) {unknown}; the fields "
                                    f"are {fields}")
    return dataclasses.replace(obj, **changes)


def record(cls):
    """Class decorator marking a result record: built by legval and returned, not a parameter
    set a user builds (the generated boundary tests do not fuzz its constructor)."""
    cls.__legval_record__ = True
    return cls


def params(**kinds: Kind):
    """Class decorator for a frozen parameter dataclass: ``__legval_kinds__`` declares its fields
    (the generated boundary tests build it from these kinds' examples, then with bad values)."""

    def wrap(cls):
        cls.__legval_kinds__ = kinds
        return cls

    return wrap


def store(obj: object, name: str, value: object) -> None:
    """Set a field of a frozen dataclass to its canonical value (in ``__post_init__``: a float32
    field is kept as a float64 Python float)."""
    object.__setattr__(obj, name, value)


class Checked(Kind):
    """Passed on as given: the function is itself a check of this argument (it raises
    :class:`InvalidParameterError` on a bad value), e.g. ``check_gamma(gamma)``."""

    def __init__(self, example: object = None) -> None:
        self.example = example

    def check(self, name: str, value: object) -> object:
        return value


class Bools(Kind):
    """A bool array (a mask), of at most :data:`MAX_POINTS` entries."""

    def __init__(self, example: object = None) -> None:
        self.example = np.zeros(1, dtype=bool) if example is None else example

    def check(self, name: str, value: object) -> np.ndarray:
        if isinstance(value, np.bool_):
            return np.asarray(value)
        if not (isinstance(value, np.ndarray) and value.dtype == np.bool_):
            raise InvalidParameterError(f"{name} must be a bool array; got {typed(value)}")
        if value.size > MAX_POINTS:
            raise InvalidParameterError(f"{name} must have at most {MAX_POINTS:.3g} entries; "
                                        f"got {value.size:.3g}")
        return value


class Text(Kind):
    """A non-empty string (a label used in a message)."""

    def __init__(self, example: str = "it") -> None:
        self.example = example

    def check(self, name: str, value: object) -> str:
        if not isinstance(value, str) or not value:
            raise InvalidParameterError(f"{name} must be a non-empty string; got {show(value)}")
        return value


class FilePath(Kind):
    """A file or folder path: a non-empty ``str`` or ``os.PathLike``, returned as a :class:`Path`."""

    def __init__(self, example: object = "out/file.txt") -> None:
        self.example = example

    def check(self, name: str, value: object) -> Path:
        if not isinstance(value, str | os.PathLike) or str(value) == "":
            raise InvalidParameterError(f"{name} must be a path; got {typed(value)}")
        return Path(value)


class Folder(Kind):
    """An output folder that is or can be made writable (:func:`writable_dir`), as a :class:`Path`."""

    def __init__(self, example: object = "out") -> None:
        self.example = example

    def check(self, name: str, value: object) -> Path:
        return writable_dir(name, value)


class OutFile(Kind):
    """A file to write (:func:`writable_file`), returned as a :class:`Path`."""

    def __init__(self, example: object = "out/file.txt") -> None:
        self.example = example

    def check(self, name: str, value: object) -> Path:
        return writable_file(name, value)


class Limit(Kind):
    """A real > ``lo`` (default 0) or +inf (no limit), returned as a Python float."""

    def __init__(self, example: float = math.inf, lo: float = 0.0, unit: str = "") -> None:
        self.example, self.lo, self.unit = example, lo, unit

    def check(self, name: str, value: object) -> float:
        if is_real(value) and to_float(name, value) == math.inf:
            return math.inf
        return real(name, value, lo=self.lo, lo_open=True, unit=self.unit)


class Unchecked(Kind):
    """Not checked: an internal hot-loop helper whose callers check (``reason`` says which); the
    generated boundary tests skip a function whose arguments are all unchecked."""

    def __init__(self, reason: str, example: object = None) -> None:
        self.reason, self.example = reason, example

    def check(self, name: str, value: object) -> object:
        return value
