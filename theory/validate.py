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
* regular expressions (:func:`regex`) compiled, paths (:func:`writable_dir`, :func:`writable_file`)
  writable — probed by creating (and removing) a file, which is what a later write needs.
"""

from __future__ import annotations

import math
import numbers
import os
import re
import tempfile
from pathlib import Path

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


def is_real(value: object) -> bool:
    """True for a real number that is not a bool (Python or numpy; finite or not)."""
    if type(value) is float or type(value) is int:  # the common case without the ABC checks; a bool is not
        return True
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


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
        raise InvalidParameterError(f"{name} must be a real number{u}; got {value!r} "
                                    f"({type(value).__name__})")
    v = float(value)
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


def count(name: str, value: object, *, lo: int = 1, hi: int | None = None) -> int:
    """An integer (not a bool, not a float) in [lo, hi]."""
    if not isinstance(value, numbers.Integral) or isinstance(value, bool | np.bool_):
        raise InvalidParameterError(f"{name} must be an integer; got {value!r} ({type(value).__name__})")
    v = int(value)
    if v < lo or (hi is not None and v > hi):
        rng = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        raise InvalidParameterError(f"{name} must be an integer {rng}; got {value!r}")
    return v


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


def step_count(name: str, value: object, cap: int) -> int:
    """An integer count of steps/switches in [1, cap] (cap from what memory allows)."""
    return count(name, value, lo=1, hi=cap)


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
