"""The ``legval`` command line.

Each command lives in its own module, which provides::

    def configure(parser: argparse.ArgumentParser) -> None   # add the command's options
    def run_cli(args: argparse.Namespace) -> int              # run it; return an exit code

The registry (:mod:`legval.experiments.common.registry`) maps command words to those modules, so a
module is imported only when its command runs (``legval --help`` stays fast). Every command gets
``--out DIR`` and ``--json``.
Every :class:`legval.theory.errors.LegvalError`, every OSError about a path and every usage error is
printed as one line ``legval: error: ...`` with exit code 2; ``--out`` (and ``--video``) are
checked for writability before a command starts (:func:`check_common`).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import NoReturn

# the registered commands, and those that write no files (legval.experiments.common.registry)
from legval.experiments.common.registry import COMMANDS, NO_OUTPUT
from legval.theory import validate
from legval.theory.errors import LegvalError


class _Parser(argparse.ArgumentParser):
    """argparse with its usage errors as one line, ``legval: error: ...``, exit code 2."""

    def error(self, message: str) -> NoReturn:
        # an argument that holds a line break or another control character is quoted as Python would
        # (argparse puts arguments into its message as they are): the error stays one line
        one_line = "".join(c if c.isprintable() else repr(c)[1:-1] for c in message)
        self.exit(2, f"legval: error: {self.prog}: {one_line} (see '{self.prog} --help')\n")


def _add_common(parser: argparse.ArgumentParser, default_out: str) -> None:
    parser.add_argument("--out", default=default_out, metavar="DIR",
                        help="output folder (default: %(default)s)")
    parser.add_argument("--json", action="store_true",
                        help="print a machine-readable JSON summary on stdout")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser.

    Only the module of the command named in ``argv`` is imported (to add its options), so
    ``legval --help`` never imports MuJoCo. ``argv=None`` configures every command.
    """
    parser = _Parser(
        prog="legval", description="legval: walking-robot mechanics (two classic papers) checked in MuJoCo.")
    parser.add_argument("--version", action="version", version=f"legval {version()}",
                        help="print legval's version and exit")
    top = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    groups: dict[str, argparse._SubParsersAction] = {}
    for words, (module, help_) in COMMANDS.items():
        if len(words) == 1:
            sub = top.add_parser(words[0], help=help_, description=help_)
        else:
            if words[0] not in groups:
                g = top.add_parser(words[0], help=f"{words[0]}: "
                                   + ", ".join(w[1] for w in COMMANDS if w[0] == words[0]))
                groups[words[0]] = g.add_subparsers(dest="subcommand", required=True,
                                                    metavar="SYSTEM")
            sub = groups[words[0]].add_parser(words[1], help=help_, description=help_)
        sub.set_defaults(_module=module)
        if words not in NO_OUTPUT:
            _add_common(sub, "out/" + "-".join(words))
        if argv is None or list(words) == [a for a in argv if not a.startswith("-")][:len(words)]:
            _configure(module, sub)
    return parser


def version() -> str:
    """The installed distribution's version (``0+unknown`` in a source tree that was never installed)."""
    from importlib import metadata

    try:
        return metadata.version("legval")
    except metadata.PackageNotFoundError:  # pragma: no cover - a source tree without an install
        return "0+unknown"


def _configure(module: str, sub: argparse.ArgumentParser) -> None:
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name != module:
            raise
        sub.set_defaults(_missing=True)
        return
    mod.configure(sub)


def main(argv: list[str] | None = None) -> int:
    """The command line, in this process: a stop by SIGINT/SIGTERM or a closed stdout ends it with
    one line (or none) and exit 130/143/141 (:mod:`legval.experiments.common.stopping`). The
    console script is :func:`legval.cli.main`, which installs the stop handling before it imports
    this module."""
    from legval.experiments.common.stopping import run_stoppable

    argv = sys.argv[1:] if argv is None else argv
    return run_stoppable(lambda: run_command(argv))


def run_command(argv: list[str]) -> int:
    """Parse ``argv`` and run its command; its errors (:class:`LegvalError`, an OSError about a path)
    as one line and exit 2. No stop handling (:func:`main` adds it)."""
    from legval.experiments.common import stopping
    from legval.experiments.common.options import settle

    args = settle(build_parser(argv).parse_args(argv))
    if getattr(args, "_missing", False):
        print(f"legval: error: '{args._module}' is not implemented yet", file=sys.stderr)
        return 2
    try:
        check_common(args)
        rc = int(importlib.import_module(args._module).run_cli(args) or 0)
        sys.stdout.flush()  # a closed pipe shows here, inside the handler, not at exit
        return rc
    except LegvalError as exc:
        if stopping.received():  # an error that follows a stop is that stop (run_stoppable)
            raise
        print(f"legval: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        if exc.filename is None or stopping.received():
            raise
        where = exc.filename if exc.filename2 is None else f"{exc.filename} -> {exc.filename2}"
        print(f"legval: error: {exc.strerror or exc}: {where}", file=sys.stderr)
        return 2


def check_common(args: argparse.Namespace) -> None:
    """The checks every command needs before its work: ``--out`` a writable folder and, with
    ``--video PATH``, a writable file and a parsed ``--video-size``/``--video-speed``.

    Raises:
        InvalidParameterError: the first option that fails, named with its value.
    """
    if getattr(args, "out", None) is not None:
        validate.writable_dir("--out", args.out)
    if getattr(args, "video", None):
        from legval.sim.render import video_options

        video_options(args)
        validate.writable_file("--video", args.video)


if __name__ == "__main__":
    sys.exit(main())
