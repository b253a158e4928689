"""The one writer of every file legval writes: atomic, so a reader or a rerun after a kill sees the
old file or the new one, never part of one.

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
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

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


@contextlib.contextmanager
def open_text(path: str | os.PathLike, newline: str | None = None) -> Iterator[IO[str]]:
    """A text file object writing ``path`` atomically (:func:`temporary`)."""
    with temporary(path) as tmp, tmp.open("w", newline=newline) as fh:
        yield fh


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically; return the path."""
    with temporary(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; return the path."""
    with temporary(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)
