"""How a ``legval`` command ends when it is stopped: SIGINT (Ctrl-C) and SIGTERM end it with one
line on stderr and exit 130 and 143 (128 + the signal, as a shell reports it), after the ``with``
blocks and ``finally`` clauses on the way out have run — so a file being written is removed, not
left half (``legval.sim.atomic``), and a pool's workers are stopped (:func:`stop_workers`). A closed
stdout (``legval ... | head``) ends it quietly, exit 141 (128 + SIGPIPE).

Every local pool legval runs is made by :func:`local_pool`. A stop does not wait for such a pool: a
worker stopped while it was writing its result leaves half a message in the result pipe, and the
pool's manager thread then waits in ``recv`` for the rest forever (measured: 1 stop in 12 of an
atlas sweep on a loaded 2-core machine hung in ``ProcessPoolExecutor.shutdown``). So on a stop the
pool is abandoned (:func:`abandoned_pools`), and the console script ends the process with
``os._exit`` once the stop's line is printed (the interpreter's exit would join that thread).

The console script installs the handlers before it imports anything heavy (numpy, scipy, MuJoCo:
this module imports none of them, nor ``multiprocessing``) and keeps them until the process ends,
so a stop during the imports, or after the work while the process exits, ends it the same way.
The handler records the stop it raised: whatever follows it — the KeyboardInterrupt itself, an
error a library made of it (MuJoCo's initialization turns it into an ImportError), even a normal
return — ends as that stop. Only the first stop raises (the ``with`` blocks and ``finally``
clauses it unwinds are not interrupted again); a second one, or a stop after the work, prints the
line (once) and ends the process at once (``os._exit``).
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from concurrent.futures import Executor

#: exit status of a run stopped by SIGINT, SIGTERM, or a closed stdout (128 + the signal number)
EXIT_SIGINT, EXIT_SIGTERM, EXIT_PIPE = 128 + signal.SIGINT, 128 + signal.SIGTERM, 128 + signal.SIGPIPE


class Terminated(BaseException):
    """SIGTERM, raised in the main thread (a BaseException, like KeyboardInterrupt: no
    ``except Exception`` on the way out catches it)."""


#: the line a stop prints, by its signal
LINES = {signal.SIGINT: "legval: interrupted (SIGINT)", signal.SIGTERM: "legval: terminated (SIGTERM)"}


class _Stop:
    """This process's stop: the first SIGINT/SIGTERM the handler received (0: none yet), whether the
    command's work has ended (a stop then ends the process at once), whether its line was printed."""

    signum = 0
    done = False
    said = False
    #: the handlers stay until the process ends (its stop may end it at once, ``os._exit``)
    until_exit = False
    #: the status the command ended with (:func:`run_stoppable`), None while it runs or after an error
    exit_code: int | None = None


def _stopped(signum: int, frame: object) -> None:
    first = not _Stop.signum
    if first:
        _Stop.signum = signum
    if (first and not _Stop.done) or not _Stop.until_exit:
        # the pool workers first: a process pool's shutdown on the way out would wait for their tasks
        stop_workers()
        raise KeyboardInterrupt if signum == signal.SIGINT else Terminated
    # a second stop (the first one's unwinding is under way), or one after the work: end now
    with contextlib.suppress(Exception):
        stop_workers()
    _say_stop()
    os._exit(128 + _Stop.signum)


def received() -> int:
    """The signal that stopped this process (SIGINT or SIGTERM, as the handlers of
    :func:`signals_raise` recorded it), 0 when none did."""
    return _Stop.signum


@contextlib.contextmanager
def signals_raise(until_exit: bool = False) -> Iterator[None]:
    """In the block, SIGINT and SIGTERM stop this process's pool workers (:func:`stop_workers`), then
    raise KeyboardInterrupt and :class:`Terminated` (:func:`received` names the first stop). The
    previous handlers are restored after the block, unless ``until_exit`` (the process is the
    command's own and ends with it): then only the first stop in the block raises, and a second
    one, or one after the block, prints the stop's line (once) and ends the process at once.
    Outside the main thread nothing changes (Python lets only the main thread set handlers)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _Stop.signum, _Stop.done, _Stop.said, _Stop.until_exit = 0, False, False, until_exit
    old = {sig: signal.signal(sig, _stopped) for sig in LINES}
    try:
        yield
    finally:
        _Stop.done = True
        if not until_exit:
            for sig, handler in old.items():
                signal.signal(sig, handler)


def worker_signals() -> None:
    """A pool worker's initializer: SIGINT ignored (Ctrl-C reaches the whole process group; the parent
    decides), SIGTERM back to its default action (the parent stops its workers with it)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def stop_workers(timeout: float = 5.0) -> int:
    """SIGTERM each child process of this one (a pool's workers), then SIGKILL those still alive after
    ``timeout`` seconds; return how many were stopped."""
    # not imported (or still importing, when a stop comes during the imports): no pool was made here
    active_children = getattr(sys.modules.get("multiprocessing"), "active_children", None)
    if active_children is None:
        return 0
    children = active_children()
    for p in children:
        p.terminate()
    for p in children:
        p.join(timeout)
        if p.is_alive():  # pragma: no cover - a worker that ignores SIGTERM
            p.kill()
            p.join()
    return len(children)


#: how many pools a stop abandoned in this process (:func:`local_pool`)
_ABANDONED = [0]


@contextlib.contextmanager
def local_pool(workers: int, kind: str = "process", mp_context: Any = None) -> Iterator[Executor]:
    """A local process or thread pool of ``workers`` that a stop ends at once.

    Process workers run :func:`worker_signals` first (the parent decides on SIGINT and stops them).
    An error in the block waits for the running tasks (cancelling the rest); a stop
    (KeyboardInterrupt, :class:`Terminated`, a closed generator: any BaseException that is not an
    Exception) cancels the queued tasks, stops the workers and does not wait for the pool.
    """
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    from legval.theory.errors import InvalidParameterError

    if kind == "process":
        pool: Executor = ProcessPoolExecutor(max_workers=workers, mp_context=mp_context,
                                             initializer=worker_signals)
    elif kind == "thread":
        pool = ThreadPoolExecutor(max_workers=workers)
    else:
        raise InvalidParameterError(f"pool kind must be 'process' or 'thread'; got {kind!r}")
    try:
        yield pool
    except Exception:
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        stop_workers()
        _ABANDONED[0] += 1
        raise
    pool.shutdown(wait=True)


def abandoned_pools() -> int:
    """How many pools a stop left without waiting for them in this process (:func:`local_pool`)."""
    return _ABANDONED[0]


def exit_now_if_abandoned(code: int) -> None:
    """After a stop that abandoned a pool: flush stdio and end the process with ``code`` at once
    (``os._exit``; the ``finally`` clauses have run, and the interpreter's exit would join the
    abandoned pool's manager thread, which may wait forever). Otherwise nothing."""
    if code in (EXIT_SIGINT, EXIT_SIGTERM) and abandoned_pools():
        _flush_and_exit(code)


def run_stoppable(fn: Callable[[], int], until_exit: bool = False) -> int:
    """``fn()`` with SIGINT and SIGTERM raising (:func:`signals_raise`, its handlers kept after it
    with ``until_exit``); a stop by signal or a closed stdout printed as one line (or nothing) and
    turned into its exit status. Whatever ends ``fn`` after a stop — an error a library made of the
    KeyboardInterrupt, or a normal return — is that stop. The status is kept for
    :func:`end_at_exit` (a SystemExit's too)."""
    _Stop.exit_code = None
    try:
        code = _run(fn, until_exit)
    except SystemExit as exc:  # argparse's --help and usage errors: the status sys.exit gives
        _Stop.exit_code = 0 if exc.code is None else exc.code if isinstance(exc.code, int) else 1
        raise
    _Stop.exit_code = code
    return code


def _run(fn: Callable[[], int], until_exit: bool) -> int:
    try:
        with signals_raise(until_exit):
            try:
                code = fn()
            finally:  # inside the handlers: a closed stdout found by the last flush is quiet too
                sys.stdout.flush()
    except BaseException as exc:
        stop = _Stop.signum or (signal.SIGINT if isinstance(exc, KeyboardInterrupt)
                                else signal.SIGTERM if isinstance(exc, Terminated) else 0)
        if stop:
            _Stop.signum = stop
            _say_stop()
            return 128 + stop
        if isinstance(exc, BrokenPipeError):
            _quiet_stdout()
            return EXIT_PIPE
        raise
    if _Stop.signum:  # a stop that something on the way swallowed
        _say_stop()
        return 128 + _Stop.signum
    return code


def end_at_exit() -> None:
    """End this process with ``os._exit`` once its exit callbacks have run (those registered after
    this call run before it), with the status :func:`run_stoppable` kept. The interpreter's own
    teardown after its exit callbacks runs with its signal handling off (a stop then kills the
    process by the signal, without its line); legval needs nothing of it (every file is written and
    closed by then, :mod:`legval.sim.atomic`). A command that ended in an error the interpreter
    reports (no status kept), or a process that went on to such an error, exits as usual."""
    import atexit

    atexit.register(_end_process)


def _end_process() -> None:
    # not after an error the interpreter reported once the command was over (a caller's program
    # going on after main() returned): its status is the interpreter's
    if _Stop.exit_code is not None and not hasattr(sys, "last_value"):
        _flush_and_exit(_Stop.exit_code)


def _flush_and_exit(code: int) -> None:
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):
            stream.flush()
    os._exit(code)


def _say_stop() -> None:
    """The recorded stop's line on stderr, once."""
    if not _Stop.said:
        _Stop.said = True
        _say(LINES[_Stop.signum])


def _say(line: str) -> None:
    with contextlib.suppress(OSError, ValueError):
        print(line, file=sys.stderr, flush=True)


def _quiet_stdout() -> None:
    """Point stdout at /dev/null so the interpreter's flush at exit does not fail on the closed pipe
    (Python would print "Exception ignored ... BrokenPipeError")."""
    with contextlib.suppress(OSError, ValueError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
