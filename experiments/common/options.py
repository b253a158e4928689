"""Command-line options the commands share, and the rule that makes their help true.

Every default lives in the parser, so ``--help`` prints the value a run uses (``%(default)s``, never
a number typed twice). A size that ``--full`` changes is a preset (:func:`add_sized`): the parser
holds the quick value, and ``--full`` replaces it unless the option was given, so the parsed
namespace already holds the value used, with or without ``--full``. Counts are refused below their
least value at parse time (:func:`count`), as one usage line naming the option. ``--jobs N`` is the
one name for a worker count (:func:`add_jobs`); the older ``--workers`` is a hidden alias that says
it is deprecated.

The expected wall times the help quotes are the report's measured ones (:data:`EXPECTED_S`,
:data:`EXPECTED_FULL_S`), which also order the report's sections.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import Any

#: expected wall time (s) of each section of the quick report, measured on the project's 2-core
#: machine: the order in which the sections start (longest first) when no earlier run of the
#: folder says better, and the times the commands' help quotes
EXPECTED_S = {"standing": 70.0, "spatial": 60.0, "walking": 40.0, "friction": 25.0, "static-claims": 20.0,
              "standing-claims": 12.0, "static-figures": 10.0, "standing-figures": 6.0}
#: the same for ``legval report --full``: the sections' wall times measured from a fresh clone on
#: the project's 2-core machine on 2026-12-24 (docs/performance.md, "Measured times")
EXPECTED_FULL_S = {"standing": 111.0, "friction": 105.0, "spatial": 94.0, "walking": 43.0,
                   "standing-figures": 19.0, "standing-claims": 12.0, "static-claims": 12.0,
                   "static-figures": 9.0}


def about(seconds: float) -> str:
    """A wall time in words: ``"about 40 s"``, ``"about 2 min"``."""
    if seconds < 90:
        return f"about {seconds:.0f} s"
    return f"about {math.ceil(seconds / 60 - 0.25):.0f} min"


def expected(section: str) -> str:
    """What a section's help says of its time: quick and ``--full``, from the measured tables."""
    return (f"{about(EXPECTED_S[section])}; with --full {about(EXPECTED_FULL_S[section])}, "
            "measured on 2 cores")


def count(least: int = 0, most: int | None = None) -> Callable[[str], int]:
    """An argparse ``type`` for a count: an integer in [least, most], else a usage error that names
    the option and the condition (argparse adds the option's name)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer; got {text!r}") from None
        if value < least or (most is not None and value > most):
            bound = f">= {least}" if most is None else f"in [{least}, {most}]"
            raise argparse.ArgumentTypeError(f"must be an integer {bound}; got {value}")
        return value

    parse.__name__ = "count"
    return parse


def real(text: str) -> float:
    """An argparse ``type`` for a finite real number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a real number; got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite; got {text!r}")
    return value


class Preset(int):
    """A size the parser holds before ``--full``: an int that no user typed, so ``--full`` may
    replace it (a value typed on the command line is a plain int)."""

    __slots__ = ()

    def __reduce__(self) -> tuple[type, tuple[int]]:
        return int, (int(self),)


class _Full(argparse.Action):
    """``--full``: sets ``full`` and moves each preset size to its full value."""

    def __init__(self, option_strings: list[str], dest: str, **kwargs: Any) -> None:
        self.sizes: dict[str, int] = {}
        super().__init__(option_strings, dest, nargs=0, default=False, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        setattr(namespace, self.dest, True)
        for dest, full in self.sizes.items():
            if type(getattr(namespace, dest, None)) is Preset:
                setattr(namespace, dest, Preset(full))


def add_full(parser: argparse.ArgumentParser, help: str) -> None:
    """``--full`` (a switch); :func:`add_sized` options registered after it follow it."""
    parser.add_argument("--full", action=_Full, help=help)


def add_sized(parser: argparse.ArgumentParser, option: str, quick: int, full: int, help: str,
              least: int = 0, most: int | None = None, metavar: str = "N") -> None:
    """A count whose default is ``quick``, or ``full`` with ``--full`` (added before, by
    :func:`add_full`); its help states both."""
    action = parser.add_argument(option, type=count(least, most), default=Preset(quick), metavar=metavar,
                                 help=f"{help} (default: {quick}; with --full: {full})")
    parser._option_string_actions["--full"].sizes[action.dest] = full


class _Deprecated(argparse.Action):
    """A hidden old name of an option: stores like it and says, on stderr, which name to use."""

    def __init__(self, option_strings: list[str], dest: str, new: str, const: Any = None,
                 **kwargs: Any) -> None:
        self.new = new
        kwargs.setdefault("nargs", None if const is None else 0)
        super().__init__(option_strings, dest, const=const, default=argparse.SUPPRESS,
                         help=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        print(f"legval: note: {option_string} is deprecated; use {self.new}", file=sys.stderr)
        setattr(namespace, self.dest, self.const if self.const is not None else values)


def add_jobs(parser: argparse.ArgumentParser, default: int, what: str = "worker processes",
             old: str | None = "--workers", most: int = 256) -> None:
    """``--jobs N``: the one name for a worker count (``old``: a hidden deprecated alias)."""
    parser.add_argument("--jobs", type=count(1, most), default=default, metavar="N",
                        help=f"{what} run at once (default: %(default)s)")
    if old:
        parser.add_argument(old, dest="jobs", type=count(1, most), metavar="N", action=_Deprecated,
                            new="--jobs N")


def add_deprecated_switch(parser: argparse.ArgumentParser, old: str, dest: str, const: Any, new: str) -> None:
    """A hidden old switch that sets ``dest`` to ``const`` and names ``new``."""
    parser.add_argument(old, dest=dest, action=_Deprecated, const=const, new=new)
