"""The ``legval`` console script: parse the command line, run the command, print errors as one line.

The commands and their parser live in :mod:`legval.experiments.commands` (each command's module
is imported only when that command runs, so ``legval --help`` never imports MuJoCo). Every
:class:`~legval.theory.errors.LegvalError` is printed as ``legval: error: ...`` with exit code 2.

SIGINT and SIGTERM end a command with one line and exit 130/143
(:mod:`legval.experiments.common.stopping`). The handlers are installed first, before anything
heavy is imported (this module and ``legval`` itself import no numpy, scipy or MuJoCo), and, for
the process's own command line, kept until the process ends: a stop during the imports or while
the process exits after its work ends the same way; the process then ends once its exit callbacks
have run (``os._exit``: the interpreter's teardown after them has its signal handling off). Only
the interpreter's own start-up, before this module runs, is outside the handling.
"""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``legval`` console script and of ``python -m legval``.

    ``argv=None``: this process's command line; the stop handling is kept until the process ends,
    and the process ends with the returned status once its exit callbacks have run (unless an error
    ends it first). With ``argv``: one command run in the caller's process, the caller's signal
    handlers restored after it and its exit left alone."""
    # the stop handling first (a light module), then the commands' imports inside it
    from legval.experiments.common import stopping

    if argv is None:  # the process ends with its command: after its exit callbacks, by os._exit
        stopping.end_at_exit()

    def command() -> int:
        from legval.experiments.commands import run_command

        return run_command(sys.argv[1:] if argv is None else argv)

    code = stopping.run_stoppable(command, until_exit=argv is None)
    stopping.exit_now_if_abandoned(code)  # a stop that left a pool ends the process here
    return code


if __name__ == "__main__":
    sys.exit(main())
