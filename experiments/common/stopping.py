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
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from typing import Any

from legval.theory.errors import InvalidParameterError

#: exit status of a run stopped by SIGINT, SIGTERM, or a closed stdout (128 + the signal number)
EXIT_SIGINT, EXIT_SIGTERM, EXIT_PIPE = 128 + signal.SIGINT, 128 + signal.SIGTERM, 128 + signal.SIGPIPE


class Terminated(BaseException):
    """SIGTERM, raised in the main thread (a BaseException, like KeyboardInterrupt: no
    ``except Exception`` on the way out catches it)."""


def _stopped(signum: int, frame: object) -> None:
    # the pool workers first: a process pool's shutdown on the way out would wait for their tasks
    stop_workers()
    raise KeyboardInterrupt if signum == signal.SIGINT else Terminated


@contextlib.contextmanager
def signals_raise() -> Iterator[None]:
    """In the block, SIGINT and SIGTERM stop this process's pool workers (:func:`stop_workers`), then
    raise KeyboardInterrupt and :class:`Terminated`; the previous handlers are restored after.
    Outside the main thread nothing changes (Python lets only the main thread set handlers)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {sig: signal.signal(sig, _stopped) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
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
    children = multiprocessing.active_children()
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
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(OSError, ValueError):
                stream.flush()
        os._exit(code)


def run_stoppable(fn: Callable[[], int]) -> int:
    """``fn()`` with SIGTERM raising; a stop by signal or a closed stdout printed as one line (or
    nothing) and turned into its exit status."""
    try:
        with signals_raise():
            try:
                return fn()
            finally:  # inside the handlers: a closed stdout found by the last flush is quiet too
                sys.stdout.flush()
    except KeyboardInterrupt:
        _say("legval: interrupted (SIGINT)")
        return EXIT_SIGINT
    except Terminated:
        _say("legval: terminated (SIGTERM)")
        return EXIT_SIGTERM
    except BrokenPipeError:
        _quiet_stdout()
        return EXIT_PIPE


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
