"""Resumable parameter sweeps on any :class:`concurrent.futures.Executor`.

A sweep is a list of JSON-ready task dicts and a module-level (picklable) function
``fn(chunk: list[dict]) -> list[dict]`` turning a chunk of tasks into table rows. :func:`run_sweep`
cuts the tasks into fixed chunks, submits them to the executor it is given — a local process or
thread pool (:func:`executor`), or a Dask cluster through ``distributed.Client(addr).get_executor()``
(``--dask ADDRESS``) — and writes each finished chunk to ``chunks/chunk_NNNNN.json`` (atomically:
written to a temporary name, then renamed) next to a ``manifest.json`` that records what the sweep
is (a hash of its name, tasks and chunk size: its key) and the SHA-256 of every chunk file written.
Each chunk file records the sweep's key and its own index. Run again on the same folder, the sweep
reuses only the chunks that verify — content hash as recorded, same key, same index, rows of the
right count — and recomputes the others (missing, truncated, malformed, swapped between indices,
edited), naming each on stderr; so an interrupted sweep continues from what it wrote and a damaged
one repairs itself. A folder holding a different sweep, or a manifest that is not one (corrupt
JSON, wrong shape, missing fields), is refused (:class:`~legval.theory.errors.InvalidParameterError`)
unless ``restart=True``. No scheduling of our own: ordering, retries and placement are the
executor's.

Rows come back in task order whatever the completion order, so the table is the same on every
executor and after any interruption.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import enum
import hashlib
import json
import shutil
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from legval.experiments.common.progress import track
from legval.experiments.common.provenance import to_jsonable
from legval.experiments.common.stopping import local_pool
from legval.sim import atomic
from legval.theory import validate
from legval.theory.errors import InvalidParameterError

Row = dict[str, Any]
ChunkFn = Callable[[list[Row]], list[Row]]

MANIFEST = "manifest.json"
#: seconds a sweep waits for a Dask scheduler to answer before refusing ``--dask ADDRESS``
DASK_CONNECT_TIMEOUT = 5.0
#: the most chunks ``--max-chunks`` may ask for, and its kind at the sweeps' Python entry points
#: (the same range as the option: 0 stops before the first chunk)
MAX_CHUNKS_CAP = 10**9
MAX_CHUNKS = validate.Optional(validate.Count(2, lo=0, hi=MAX_CHUNKS_CAP,
                                              what="chunks computed before it stops; 0: none"))


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did.

    Attributes:
        rows: the table, in task order (only the finished chunks' rows if ``complete`` is False).
        chunks: number of chunks of the sweep. computed: chunks computed in this call.
        reused: chunks read back from an earlier (interrupted) call, each verified.
        complete: every chunk is on disk.
        rejected: chunk index -> why its file on disk was not reused (truncated, edited, swapped,
            malformed, ...); each of them was recomputed (within ``max_chunks``).
    """

    rows: list[Row]
    chunks: int
    computed: int
    reused: int
    complete: bool
    rejected: dict[int, str] = dataclasses.field(default_factory=dict)


def sweep_key(name: str, tasks: Sequence[Row], chunk_size: int) -> str:
    """SHA-256 of the sweep's identity (name, JSON of the tasks, chunk size)."""
    blob = json.dumps({"name": name, "tasks": to_jsonable(list(tasks)), "chunk_size": chunk_size},
                      sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


def _chunk_path(folder: Path, i: int) -> Path:
    return folder / "chunks" / f"chunk_{i:05d}.json"


def _plain(obj: Any) -> Any:
    """``json.dumps`` default: numpy scalars/arrays and enums to Python values."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, enum.Enum):
        return obj.value
    raise TypeError(f"a sweep row holds a {type(obj).__name__}, which a chunk file cannot store")


def _encode(payload: Any) -> str:
    """JSON of a chunk that reads back to equal Python values: non-finite floats stay floats
    (Python's NaN/Infinity tokens), numpy scalars become Python numbers."""
    return json.dumps(payload, default=_plain, sort_keys=True)


def content_hash(text: str) -> str:
    """SHA-256 of a chunk file's text: what the manifest records for it."""
    return hashlib.sha256(text.encode()).hexdigest()


def _bad_manifest(folder: Path, why: str) -> InvalidParameterError:
    return InvalidParameterError(
        f"{folder / MANIFEST} is not a sweep manifest ({why}): pass --restart (restart=True) to "
        f"discard the folder's chunks and rebuild it, or choose another --out")


def _read_manifest(folder: Path) -> dict[str, Any] | None:
    """The manifest as a dict (None when absent), its fields checked."""
    path = folder / MANIFEST
    if not path.exists():
        return None
    try:
        old = json.loads(atomic.read_text(path))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, InvalidParameterError) as exc:
        raise _bad_manifest(folder, f"unreadable JSON: {exc}") from None
    if not isinstance(old, dict):
        raise _bad_manifest(folder, f"a JSON {type(old).__name__}, not an object")
    missing = [k for k in ("name", "key", "chunks", "hashes") if k not in old]
    if missing:
        raise _bad_manifest(folder, f"no {', '.join(missing)}")
    if not isinstance(old["key"], str) or not isinstance(old["hashes"], dict) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in old["hashes"].items()):
        raise _bad_manifest(folder, "key or hashes of the wrong type")
    return old


def _prepare_folder(folder: Path, key: str, name: str, n_chunks: int, chunk_size: int, n_tasks: int,
                    restart: bool) -> dict[str, Any]:
    """The manifest of the sweep in ``folder``: the existing one when it is this sweep's, else a
    new one (``restart``, or an empty folder). Raises on a foreign or malformed manifest."""
    old = None if restart else _read_manifest(folder)
    if old is not None:
        if old["key"] == key:
            return old
        raise InvalidParameterError(
            f"{folder} holds a different sweep ({old.get('name')!r}, key {str(old.get('key'))[:12]}…) "
            f"than the one requested ({name!r}, key {key[:12]}…): choose another --out or pass "
            f"--restart to discard it")
    if restart:
        shutil.rmtree(folder / "chunks", ignore_errors=True)
    (folder / "chunks").mkdir(parents=True, exist_ok=True)
    manifest = {"name": name, "key": key, "chunks": n_chunks, "chunk_size": chunk_size, "tasks": n_tasks,
                "hashes": {}}
    atomic.write_text(folder / MANIFEST, _encode(manifest))
    return manifest


def _read_chunk(path: Path, key: str, index: int,
                expected_hash: str | None) -> tuple[list[Row] | None, str]:
    """(rows, "") of a chunk file that verifies, or (None, why not).

    A chunk verifies when it parses to an object with this sweep's key, its own index and a list
    of row objects, and its text has the content hash the manifest recorded for it.
    """
    if not path.exists():
        return None, "missing"
    try:
        text = atomic.read_text(path)
    except (OSError, UnicodeDecodeError, InvalidParameterError) as exc:
        return None, f"unreadable ({exc})"
    try:
        payload = json.loads(text)
    except json.JSONDecodeError as exc:
        return None, f"truncated or malformed JSON ({exc})"
    if not isinstance(payload, dict) or not {"key", "chunk", "rows"} <= set(payload):
        return None, "malformed (not an object with key, chunk and rows)"
    if payload["key"] != key:
        return None, "from another sweep (its key differs)"
    if payload["chunk"] != index:
        return None, f"swapped (it holds chunk {payload['chunk']!r})"
    if expected_hash is None:
        return None, "not recorded in the manifest (written by a run that stopped before recording it)"
    if content_hash(text) != expected_hash:
        return None, "edited (its content hash differs from the one the manifest recorded)"
    rows = payload["rows"]
    if not (isinstance(rows, list) and all(isinstance(r, dict) for r in rows)):
        return None, "malformed (rows is not a list of objects)"
    return rows, ""


def run_sweep(name: str, fn: ChunkFn, tasks: Sequence[Row], folder: str | Path, executor: Executor, *,
              chunk_size: int = 8, max_chunks: int | None = None, restart: bool = False,
              progress: bool = True) -> SweepResult:
    """Run ``fn`` over ``tasks`` in chunks on ``executor``, resumably (see the module docstring).

    Args:
        name: the sweep's name (part of its identity). fn: module-level ``chunk -> rows``.
        tasks: JSON-ready dicts. folder: where the manifest and chunk files live.
        executor: any :class:`concurrent.futures.Executor` (process/thread pool, Dask's).
        chunk_size: tasks per chunk, ≥ 1 (part of the sweep's identity: change it and the
            folder is a different sweep).
        max_chunks: compute at most this many missing chunks, then stop (an interruption on
            purpose: the result is incomplete and a later call continues). None: all.
        restart: discard what the folder holds. progress: show a progress bar.

    Returns:
        :class:`SweepResult`; rows in task order.

    Raises:
        InvalidParameterError: chunk_size < 1, max_chunks < 0, the folder holds another sweep,
            or its manifest is malformed.
        Exception: the first (lowest-numbered) chunk's error when chunks failed — raised after
            every chunk that did finish has been written, so a rerun recomputes only the failed ones.
    """
    if not (isinstance(chunk_size, int) and chunk_size >= 1):
        raise InvalidParameterError(f"chunk_size must be an integer >= 1; got {chunk_size!r}")
    if max_chunks is not None and max_chunks < 0:
        raise InvalidParameterError(f"max_chunks must be >= 0 or None; got {max_chunks!r}")
    folder = Path(folder)
    chunks = [list(tasks[i:i + chunk_size]) for i in range(0, len(tasks), chunk_size)]
    key = sweep_key(name, tasks, chunk_size)
    manifest = _prepare_folder(folder, key, name, len(chunks), chunk_size, len(tasks), restart)
    hashes: dict[str, str] = dict(manifest["hashes"])
    done: dict[int, list[Row]] = {}
    rejected: dict[int, str] = {}
    for i in range(len(chunks)):
        rows, why = _read_chunk(_chunk_path(folder, i), key, i, hashes.get(str(i)))
        if rows is not None:
            done[i] = rows
        elif why != "missing":
            rejected[i] = why
    for i, why in sorted(rejected.items()):
        hashes.pop(str(i), None)
        print(f"{name} sweep: recomputing chunk {i} ({_chunk_path(folder, i).name}): {why}", file=sys.stderr)
    reused = len(done)
    missing = [i for i in range(len(chunks)) if i not in done]
    if max_chunks is not None:
        missing = missing[:max_chunks]
    futures: dict[Future, int] = {executor.submit(fn, chunks[i]): i for i in missing}
    failed: list[tuple[int, BaseException]] = []
    for fut in track(as_completed(futures), f"{name} sweep", total=len(futures), enabled=progress):
        i = futures[fut]
        exc = fut.exception()
        if exc is not None:  # keep the other chunks' work; re-raise once they are written
            failed.append((i, exc))
            continue
        rows = fut.result()
        text = _encode({"key": key, "chunk": i, "rows": rows})
        atomic.write_text(_chunk_path(folder, i), text)
        hashes[str(i)] = content_hash(text)
        # the chunk file first, then its hash: a kill in between leaves a chunk the next run recomputes
        atomic.write_text(folder / MANIFEST, _encode({**manifest, "hashes": hashes}))
        done[i] = json.loads(text)["rows"]  # exactly what a resumed run reads back
    if failed:
        i, exc = min(failed, key=lambda f: f[0])
        raise exc
    table = [row for i in sorted(done) for row in done[i]]
    return SweepResult(rows=table, chunks=len(chunks), computed=len(futures), reused=reused,
                       complete=len(done) == len(chunks), rejected=dict(sorted(rejected.items())))


# --------------------------------------------------------------------------------------------
# Executors
# --------------------------------------------------------------------------------------------


@contextlib.contextmanager
def executor(workers: int = 2, kind: str = "process", dask: str | None = None) -> Iterator[Executor]:
    """The executor a sweep runs on.

    Args:
        workers: pool size of a local pool, ≥ 1 (ignored with ``dask``).
        kind: ``"process"`` (default; theory sweeps are Python-bound) or ``"thread"``.
        dask: address of a Dask scheduler (``tcp://host:8786``): the sweep runs on that cluster
            through ``distributed.Client(dask).get_executor()`` (needs ``legval[distributed]``).

    Raises:
        InvalidParameterError: bad workers/kind, ``dask`` given without ``distributed`` installed,
            or no scheduler answering at ``dask`` within :data:`DASK_CONNECT_TIMEOUT` s.
    """
    if dask is not None:
        try:
            import distributed
        except ImportError as exc:
            raise InvalidParameterError(
                f"--dask {dask} needs the optional 'distributed' package: pip install 'legval[distributed]'"
            ) from exc
        try:
            client = distributed.Client(dask, timeout=DASK_CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            raise InvalidParameterError(
                f"--dask {dask!r}: no Dask scheduler answered there within {DASK_CONNECT_TIMEOUT:g} s "
                f"({type(exc).__name__}: {exc}); start one (dask scheduler) or check the address") from None
        with client:
            yield client.get_executor()
        return
    if not (isinstance(workers, int) and workers >= 1):
        raise InvalidParameterError(f"workers must be an integer >= 1; got {workers!r}")
    if kind not in ("process", "thread"):
        raise InvalidParameterError(f"executor kind must be one of ['process', 'thread']; got {kind!r}")
    with local_pool(workers, kind) as pool:  # a stop ends it at once (common.stopping)
        yield pool


#: the most tasks in one chunk file: a chunk is rewritten whole, so it stays a small file
MAX_CHUNK_TASKS = 10_000


def add_executor_arguments(parser: argparse.ArgumentParser, chunk_size: int) -> None:
    """``--jobs N``, ``--pool process|thread``, ``--dask ADDRESS``, ``--chunk-size`` (default
    ``chunk_size``), ``--restart``, ``--max-chunks``."""
    from legval.experiments.common.options import add_jobs, count

    add_jobs(parser, 2, "local pool workers")
    parser.add_argument("--pool", choices=("process", "thread"), default="process",
                        help="the local pool's kind (default: %(default)s)")
    parser.add_argument("--dask", metavar="ADDRESS", default=None,
                        help="run on the Dask cluster at ADDRESS (tcp://host:8786; needs "
                             "legval[distributed]; default: none, the local pool)")
    parser.add_argument("--chunk-size", type=count(1, MAX_CHUNK_TASKS), default=chunk_size, metavar="N",
                        help=f"tasks per chunk file, 1 to {MAX_CHUNK_TASKS} (default: %(default)s)")
    parser.add_argument("--restart", action="store_true", help="discard the chunks already in --out")
    parser.add_argument("--max-chunks", type=count(0, MAX_CHUNKS_CAP), default=None, metavar="N",
                        help="stop after computing this many chunks, rerun to continue (default: no "
                             "limit)")


def executor_from_args(args: argparse.Namespace) -> contextlib.AbstractContextManager[Executor]:
    """:func:`executor` configured from :func:`add_executor_arguments`'s options."""
    return executor(args.jobs, args.pool, args.dask)


# --------------------------------------------------------------------------------------------
# The table
# --------------------------------------------------------------------------------------------


def write_table(rows: Sequence[Row], stem: str | Path, prov: dict[str, Any]) -> list[Path]:
    """Write the sweep's table as ``stem.csv`` (first line ``# provenance: {json}``) and, when
    ``pyarrow`` is importable, also ``stem.parquet`` (provenance in the schema metadata).

    Columns are the union of the rows' keys in first-seen order; missing cells are empty.
    """
    import csv

    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    fields: dict[str, None] = {}
    for r in rows:
        fields.update(dict.fromkeys(r))
    csv_path = stem.with_suffix(".csv")
    with atomic.open_text(csv_path, newline="") as fh:
        fh.write("# provenance: " + json.dumps(to_jsonable(prov), sort_keys=True) + "\n")
        w = csv.DictWriter(fh, fieldnames=list(fields), restval="")
        w.writeheader()
        w.writerows(to_jsonable(list(rows)))
    paths = [csv_path]
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return paths
    table = pa.Table.from_pylist([{k: r.get(k) for k in fields} for r in rows])
    table = table.replace_schema_metadata({"provenance": json.dumps(to_jsonable(prov), sort_keys=True)})
    with atomic.temporary(stem.with_suffix(".parquet")) as tmp:
        pq.write_table(table, tmp)
    return paths + [stem.with_suffix(".parquet")]


def read_table(path: str | Path) -> list[Row]:
    """Rows of a CSV written by :func:`write_table` (values as strings; comment lines skipped)."""
    import csv

    with Path(path).open(newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def save_figure(fig: Any, path: Path) -> Path:
    """``tight_layout``, save as PNG (110 dpi), close; return the path."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    with atomic.temporary(path) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    return path


def print_summary(args: argparse.Namespace, summary: dict[str, Any], label: str, done_line: str) -> int:
    """Print a sweep command's outcome (``--json``: the summary) and return the exit code 0.

    ``done_line`` is printed when the sweep is complete; otherwise how to continue it.
    """
    if args.json:
        print(json.dumps(to_jsonable(summary), indent=2))
    elif not summary["complete"]:
        print(f"{label}: stopped after {args.max_chunks} chunk(s); rerun with the same --out to continue")
    else:
        print(f"{done_line}\nwrote {args.out}")
    return 0
