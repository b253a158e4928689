"""The ``legval`` console script: parse the command line, run the command, print errors as one line.

The commands and their parser live in :mod:`legval.experiments.commands` (each command's module
is imported only when that command runs, so ``legval --help`` never imports MuJoCo). Every
:class:`~legval.theory.errors.LegvalError` is printed as ``legval: error: ...`` with exit code 2.
"""

from __future__ import annotations

import sys

from legval.experiments.commands import main as _run


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``legval`` console script and of ``python -m legval``."""
    from legval.experiments.common.stopping import exit_now_if_abandoned

    code = _run(sys.argv[1:] if argv is None else argv)
    exit_now_if_abandoned(code)  # a stop that left a pool ends the process here
    return code


if __name__ == "__main__":
    sys.exit(main())
