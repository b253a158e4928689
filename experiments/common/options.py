"""Command-line options the commands share, and the rule that makes their help true.

Every default lives in the parser, so ``--help`` prints the value a run uses (``%(default)s``, never
a number typed twice). A size that ``--full`` changes is a preset (:func:`add_sized`): the parser
holds the quick value, and ``--full`` replaces it unless the option was given, so the parsed
namespace already holds the value used, with or without ``--full``. Counts are refused below their
least value at parse time (:func:`count`), as one usage line naming the option. ``--jobs N`` is the
one name for a worker count in every command (:func:`add_jobs`).

The expected wall times the help quotes are the report's measured ones (:data:`EXPECTED_S`,
:data:`EXPECTED_FULL_S`), which also order the report's sections.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import Any

# the expected wall time (s) of each section, quick and --full, measured on the project's 2-core
# machine (as registered, legval.experiments.common.registry): the order in which the sections start
# (longest first) when no earlier run of the folder says better, and the times the help quotes
from legval.experiments.common.registry import EXPECTED_FULL_S, EXPECTED_S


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
    parse.least, parse.most = least, most  # type: ignore[attr-defined]  # the range, for the tests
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


def positive_real(text: str) -> float:
    """An argparse ``type`` for a finite real number > 0."""
    value = real(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0; got {text!r}")
    return value


class Preset(int):
    """A size the parser holds before ``--full``: an int that no user typed, so ``--full`` may
    replace it (a value typed on the command line is a plain int)."""

    __slots__ = ()

    def __reduce__(self) -> tuple[type, tuple[int]]:
        return int, (int(self),)


class _Full(argparse.Action):
    """A size switch (``--full``, ``--quick``): sets its flag and moves each preset size it governs
    to the switch's value."""

    def __init__(self, option_strings: list[str], dest: str, **kwargs: Any) -> None:
        self.sizes: dict[str, int] = {}
        super().__init__(option_strings, dest, nargs=0, default=False, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        setattr(namespace, self.dest, True)
        for dest, full in self.sizes.items():
            if type(getattr(namespace, dest, None)) is Preset:
                setattr(namespace, dest, Preset(full))


def add_full(parser: argparse.ArgumentParser, help: str, option: str = "--full") -> None:
    """``--full`` (or another size switch, ``option``); the :func:`add_sized` options registered
    after it with the same ``switch`` follow it."""
    parser.add_argument(option, action=_Full, help=help)


def add_sized(parser: argparse.ArgumentParser, option: str, quick: int, full: int, help: str,
              least: int = 0, most: int | None = None, metavar: str = "N", switch: str = "--full") -> None:
    """A count whose default is ``quick``, or ``full`` with the size switch ``switch`` (added
    before, by :func:`add_full`); its help states both. A value given on the command line wins
    over the switch, in either order."""
    action = parser.add_argument(option, type=count(least, most), default=Preset(quick), metavar=metavar,
                                 help=f"{help} (default: {quick}; with {switch}: {full})")
    parser._option_string_actions[switch].sizes[action.dest] = full


def settle(namespace: argparse.Namespace) -> argparse.Namespace:
    """Turn the parsed preset sizes into plain ints (the command sees the values it runs with)."""
    for key, value in vars(namespace).items():
        if type(value) is Preset:
            setattr(namespace, key, int(value))
    return namespace


def add_jobs(parser: argparse.ArgumentParser, default: int, what: str = "worker processes",
             most: int = 256) -> None:
    """``--jobs N``: the one name for a worker count, in every command."""
    parser.add_argument("--jobs", type=count(1, most), default=default, metavar="N",
                        help=f"{what} run at once, 1 to {most} (default: %(default)s)")
