"""The one writer of every file legval writes, and the lock on an output folder. Writes are atomic,
so a reader or a rerun after a kill sees the old file or the new one, never part of one.

:func:`temporary` yields a temporary path next to the target — a unique name (``mkstemp`` in the
same folder, so two processes writing the same file never share one) with the target's suffix (so
a writer that picks the format from the suffix, matplotlib, PIL, ffmpeg, pyarrow, picks the right
one) — and, when the block ends without an exception, flushes the file to disk (``fsync``) and
renames it over the target (``os.replace``: atomic on POSIX and Windows within a folder). On an
exception, or a signal that ends the block, the temporary file is removed and the target is
untouched. :func:`write_text` and :func:`write_bytes` are the common cases; :func:`open_text`
writes through a file object (a CSV writer).

The generated test ``tests/test_atomic_io.py`` holds every module of the package to it: no
file-writing call outside this module.

:func:`hold` locks an output folder for one run (``fcntl.flock`` on ``<folder>/.legval.lock``, which
records the holder's pid, command and start time): a second run into the same folder gets an
:class:`~legval.theory.errors.OutputBusyError` naming the holder, or waits for it. The lock is the
kernel's: it ends with the holder's process, however that ends (a kill leaves no stale lock).
:func:`remove_temporaries` clears the temporaries of writers that were killed (SIGKILL runs no
clean-up).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import stat
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from legval.theory import validate
from legval.theory.errors import InvalidParameterError, OutputBusyError

#: the prefix of the temporary files (hidden; a folder listing during a write shows the target only)
TEMP_PREFIX = ".legval-tmp-"


def _umask() -> int:
    mask = os.umask(0)  # read once, at import (setting it is process-wide)
    os.umask(mask)
    return mask


_UMASK = _umask()


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(folder: Path) -> None:
    """Flush the folder's entry of the renamed file (POSIX; a no-op where folders cannot be opened)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - Windows
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover - file systems without folder fsync
        pass
    finally:
        os.close(fd)


PATH = validate.FilePath()


@validate.declare(path=PATH)
@contextlib.contextmanager
def temporary(path: str | os.PathLike) -> Iterator[Path]:
    """A temporary path to write ``path``'s new content to; renamed over ``path`` when the block ends
    normally, removed when it raises (the folder is created if missing)."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=target.parent, prefix=f"{TEMP_PREFIX}{target.stem}-",
                                suffix=target.suffix)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        _fsync(tmp)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp's 0600 would make outputs private
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _fsync_dir(target.parent)


@validate.declare(path=PATH, newline=validate.Optional(validate.Instance(str)))
@contextlib.contextmanager
def open_text(path: str | os.PathLike, newline: str | None = None) -> Iterator[IO[str]]:
    """A text file object writing ``path`` atomically (:func:`temporary`)."""
    with temporary(path) as tmp, tmp.open("w", newline=newline) as fh:
        yield fh


@validate.declare(path=PATH, text=validate.Instance(str, ""))
def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically; return the path."""
    with temporary(path) as tmp:
        tmp.write_text(text)
    return Path(path)


@validate.declare(path=PATH, data=validate.Instance(bytes, b""))
def write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; return the path."""
    with temporary(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


#: the most bytes :func:`read_text` reads: a manifest, a sweep chunk or a cache record is kilobytes to
#: a few megabytes; a larger file there is not one legval wrote
MAX_READ_BYTES = 64 * 2**20


@validate.declare(path=PATH, limit=validate.Count(MAX_READ_BYTES, what="bytes"))
def read_text(path: str | os.PathLike, limit: int = MAX_READ_BYTES) -> str:
    """The text of a file legval wrote and reads back (a manifest, a chunk, a cache record), checked
    first: a regular file (a FIFO or a device would block or never end) of at most ``limit`` bytes.

    Raises:
        FileNotFoundError: it does not exist. InvalidParameterError: not a regular file, or too large.
        UnicodeDecodeError, OSError: unreadable.
    """
    with open(path, "rb", opener=lambda p, flags: os.open(p, flags | os.O_NONBLOCK)) as fh:
        st = os.fstat(fh.fileno())
        if not stat.S_ISREG(st.st_mode):
            raise InvalidParameterError(f"{os.fspath(path)!r} is not a regular file")
        if st.st_size > limit:
            raise InvalidParameterError(f"{os.fspath(path)!r} is {st.st_size} bytes; at most {limit} are "
                                        "read")
        data = fh.read(limit + 1)
    if len(data) > limit:  # it grew while read
        raise InvalidParameterError(f"{os.fspath(path)!r} is over {limit} bytes; at most {limit} are read")
    return data.decode()


#: the lock file of an output folder (:func:`hold`)
LOCK_NAME = ".legval.lock"


@validate.declare(folder=PATH, wait=validate.Flag(False), what=validate.Text("--out"))
@contextlib.contextmanager
def hold(folder: str | os.PathLike, *, wait: bool = False, what: str = "--out") -> Iterator[Path]:
    """Hold the lock of ``folder`` (created if missing) for the block.

    Raises:
        OutputBusyError: another process holds it and ``wait`` is False; the message names the
            holder (pid, command, start time) read from the lock file.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK_NAME
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            if not wait:
                holder = os.pread(fd, 4096, 0).decode(errors="replace").strip() or "another legval run"
                raise OutputBusyError(f"{what} {str(folder)!r} is in use by {holder}; wait for it to end, "
                                      f"pass --wait, or choose another {what}") from None
            fcntl.flock(fd, fcntl.LOCK_EX)
        os.ftruncate(fd, 0)
        stamp = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
        holder = f"pid {os.getpid()} ({' '.join(['legval', *sys.argv[1:]])}, since {stamp})"
        os.pwrite(fd, (holder + "\n").encode(), 0)
        yield path
    finally:
        os.close(fd)  # releases the lock


@validate.declare(folder=PATH)
def remove_temporaries(folder: str | os.PathLike) -> int:
    """Remove the temporaries (:data:`TEMP_PREFIX`) under ``folder`` left by killed writers; return
    how many. Only for a folder this process holds (:func:`hold`): no other writer is at work."""
    n = 0
    for p in Path(folder).rglob(f"{TEMP_PREFIX}*"):
        with contextlib.suppress(FileNotFoundError):
            p.unlink()
            n += 1
    return n
