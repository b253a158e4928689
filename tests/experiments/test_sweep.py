"""Resumable sweeps (legval.experiments.common.sweep): interruption, resume, a foreign folder, Dask."""

import json
import threading
from concurrent.futures import ThreadPoolExecutor

import pytest

from legval.experiments.common.sweep import executor, read_table, run_sweep, write_table
from legval.theory.errors import InvalidParameterError

_calls: list[int] = []
_lock = threading.Lock()


def square_chunk(tasks):
    """A chunk function with a checkable answer (k -> k²) that counts its calls."""
    with _lock:
        _calls.append(len(tasks))
    return [{"k": t["k"], "k2": t["k"] ** 2} for t in tasks]


def failing_chunk(tasks):
    """Like square_chunk but dies on the chunk holding k = 13 (a crash mid-sweep)."""
    if any(t["k"] == 13 for t in tasks):
        raise RuntimeError("worker crashed")
    return square_chunk(tasks)


TASKS = [{"k": k} for k in range(20)]  # 20 tasks, chunks of 3 -> 7 chunks


@pytest.fixture
def pool():
    with ThreadPoolExecutor(max_workers=1) as ex:  # one worker: chunks finish in submission order
        yield ex


def test_uninterrupted_sweep_gives_every_row_in_task_order(tmp_path, pool):
    _calls.clear()
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.complete and res.chunks == 7 and res.computed == 7 and res.reused == 0
    assert [r["k2"] for r in res.rows] == [k * k for k in range(20)], "rows must be k² in task order"
    assert sorted(_calls) == [2] + [3] * 6, "each task computed exactly once"


def test_interrupted_after_k_chunks_resumes_without_recomputing(tmp_path, pool):
    _calls.clear()
    part = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, max_chunks=2, progress=False)
    assert not part.complete and part.computed == 2
    assert len(list((tmp_path / "chunks").glob("chunk_*.json"))) == 2, "two chunk files on disk"
    _calls.clear()
    rest = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert rest.complete and rest.reused == 2 and rest.computed == 5
    assert sum(_calls) == 20 - 6, "the resumed run computes only the 14 tasks not yet written"
    assert [r["k2"] for r in rest.rows] == [k * k for k in range(20)]


def test_crash_mid_sweep_keeps_finished_chunks(tmp_path, pool):
    with pytest.raises(RuntimeError, match="worker crashed"):
        run_sweep("sq", failing_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    written = sorted(p.name for p in (tmp_path / "chunks").glob("chunk_*.json"))
    assert written == [f"chunk_{i:05d}.json" for i in (0, 1, 2, 3, 5, 6)], \
        "every chunk but the crashed one (chunk 4: k = 12..14) is on disk"
    _calls.clear()
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.reused == 6 and res.computed == 1 and [r["k2"] for r in res.rows] == [k * k for k in range(20)]


def test_a_half_written_chunk_is_recomputed(tmp_path, pool):
    run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    (tmp_path / "chunks" / "chunk_00002.json").write_text('{"key": "trunc')  # torn write
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.computed == 1 and res.reused == 6


def test_folder_of_another_sweep_is_refused_unless_restart(tmp_path, pool):
    run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    with pytest.raises(InvalidParameterError, match="different sweep"):
        run_sweep("sq", square_chunk, TASKS[:5], tmp_path, pool, chunk_size=3, progress=False)
    res = run_sweep("sq", square_chunk, TASKS[:5], tmp_path, pool, chunk_size=3, restart=True, progress=False)
    assert res.computed == 2 and json.loads((tmp_path / "manifest.json").read_text())["tasks"] == 5


@pytest.mark.parametrize("kwargs, match",
                         [({"chunk_size": 0}, "chunk_size"), ({"max_chunks": -1}, "max_chunks")],
                         ids=["chunk_size_0", "max_chunks_negative"])
def test_bad_sweep_arguments(tmp_path, pool, kwargs, match):
    with pytest.raises(InvalidParameterError, match=match):
        run_sweep("sq", square_chunk, TASKS, tmp_path, pool, progress=False, **kwargs)


def test_bad_executor_arguments():
    with pytest.raises(InvalidParameterError, match="workers"), executor(0):
        pass
    with pytest.raises(InvalidParameterError, match="kind"), executor(1, "fibers"):
        pass


def test_table_round_trip_with_provenance(tmp_path):
    rows = [{"a": 1, "b": 0.5}, {"a": 2, "c": "x"}]
    paths = write_table(rows, tmp_path / "t", {"git_revision": "abc"})
    first = paths[0].read_text().splitlines()[0]
    assert first.startswith("# provenance: ") and json.loads(first[14:])["git_revision"] == "abc"
    back = read_table(paths[0])
    assert back == [{"a": "1", "b": "0.5", "c": ""}, {"a": "2", "b": "", "c": "x"}]


def test_parquet_table_matches_the_csv(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet", reason="Parquet output needs the optional pyarrow")
    rows = [{"a": 1, "b": 0.5, "s": "ok"}, {"a": 2, "b": float("nan"), "s": "x"}]
    paths = write_table(rows, tmp_path / "t", {"git_revision": "abc"})
    assert [p.suffix for p in paths] == [".csv", ".parquet"]
    table = pq.read_table(paths[1])
    assert json.loads(table.schema.metadata[b"provenance"])["git_revision"] == "abc"
    back = table.to_pylist()
    assert back[0] == rows[0] and back[1]["a"] == 2 and back[1]["s"] == "x"
    assert back[1]["b"] != back[1]["b"], "NaN survives as NaN (not a string)"


def nonfinite_chunk(tasks):
    """Rows with numpy scalars and non-finite floats."""
    import numpy as np

    return [{"k": t["k"], "v": np.float64(t["k"]) if t["k"] % 3 else float("nan"), "w": float("inf")}
            for t in tasks]


def test_resumed_rows_equal_fresh_rows_with_nan_and_numpy(tmp_path, pool):
    fresh = run_sweep("nf", nonfinite_chunk, TASKS, tmp_path / "a", pool, chunk_size=3, progress=False)
    run_sweep("nf", nonfinite_chunk, TASKS, tmp_path / "b", pool, chunk_size=3, max_chunks=3, progress=False)
    resumed = run_sweep("nf", nonfinite_chunk, TASKS, tmp_path / "b", pool, chunk_size=3, progress=False)
    for a, b in zip(fresh.rows, resumed.rows, strict=True):
        assert type(a["v"]) is float and type(b["v"]) is float, "numpy scalars and NaN come back as floats"
        assert a["w"] == b["w"] == float("inf")
        assert (a["v"] == b["v"]) or (a["v"] != a["v"] and b["v"] != b["v"]), f"{a} vs {b}"


# --------------------------------------------------------------------------------------------
# A resume verifies what it reuses
# --------------------------------------------------------------------------------------------

def _fresh(tmp_path, pool):
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.complete and not res.rejected
    return res


def test_manifest_records_each_chunks_hash_and_chunks_their_index_and_key(tmp_path, pool):
    import hashlib

    _fresh(tmp_path, pool)
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert sorted(manifest["hashes"], key=int) == [str(i) for i in range(7)]
    for i in range(7):
        text = (tmp_path / "chunks" / f"chunk_{i:05d}.json").read_text()
        assert manifest["hashes"][str(i)] == hashlib.sha256(text.encode()).hexdigest()
        payload = json.loads(text)
        assert payload["chunk"] == i and payload["key"] == manifest["key"]


def test_a_swapped_chunk_is_recomputed(tmp_path, pool, capsys):
    _fresh(tmp_path, pool)
    c = tmp_path / "chunks"
    (c / "chunk_00001.json").write_text((c / "chunk_00004.json").read_text())  # copied over another
    _calls.clear()
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    # before: the copy was reused, rows 3..5 held 12..14 squared, exit 0
    assert res.computed == 1 and res.reused == 6
    assert list(res.rejected) == [1] and "swapped" in res.rejected[1]
    assert [r["k2"] for r in res.rows] == [k * k for k in range(20)]
    assert "recomputing chunk 1" in capsys.readouterr().err


def test_an_edited_value_is_recomputed(tmp_path, pool):
    _fresh(tmp_path, pool)
    path = tmp_path / "chunks" / "chunk_00003.json"
    payload = json.loads(path.read_text())
    payload["rows"][0]["k2"] += 1  # one value edited, the file still well-formed
    path.write_text(json.dumps(payload, sort_keys=True))
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.computed == 1 and "edited" in res.rejected[3]
    assert [r["k2"] for r in res.rows] == [k * k for k in range(20)]


@pytest.mark.parametrize("text", ["[]", '{"key": "x", "rows": []}', "{corrupt", '{"key": "trunc', "",
                                  '{"chunk": 2, "key": null, "rows": 5}'],
                         ids=["list", "missing-chunk", "corrupt", "truncated", "empty", "wrong-types"])
def test_a_malformed_chunk_is_recomputed(tmp_path, pool, text):
    _fresh(tmp_path, pool)
    (tmp_path / "chunks" / "chunk_00002.json").write_text(text)
    # before: AttributeError ('list' has no 'get') or KeyError tracebacks
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.computed == 1 and list(res.rejected) == [2]
    assert [r["k2"] for r in res.rows] == [k * k for k in range(20)]


@pytest.mark.parametrize("text", ["[]", '{"name": "sq", "key": 3}', "{corrupt", '{"key": "abc"}'],
                         ids=["list", "key-not-a-string", "corrupt", "missing-fields"])
def test_a_bad_manifest_is_refused_unless_restart(tmp_path, pool, text):
    _fresh(tmp_path, pool)
    (tmp_path / "manifest.json").write_text(text)
    with pytest.raises(InvalidParameterError, match=r"is not a sweep manifest .*--restart"):
        run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, restart=True, progress=False)
    assert res.computed == 7 and [r["k2"] for r in res.rows] == [k * k for k in range(20)]


class _Killed(BaseException):
    """Stands for SIGKILL: nothing after it runs (not an Exception, so nothing catches it)."""


def test_a_kill_mid_write_leaves_no_half_file(tmp_path, pool, monkeypatch):
    import legval.sim.atomic as sweep_mod  # the one writer of every file: os.replace is its rename

    real_replace = sweep_mod.os.replace
    renames: list[str] = []

    def replace(src, dst):
        renames.append(str(dst))
        if str(dst).endswith("chunk_00002.json"):  # killed after the temp file, before its rename
            raise _Killed
        real_replace(src, dst)

    monkeypatch.setattr(sweep_mod.os, "replace", replace)
    with pytest.raises(_Killed):
        run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    monkeypatch.setattr(sweep_mod.os, "replace", real_replace)
    assert not (tmp_path / "chunks" / "chunk_00002.json").exists(), "a half-written chunk under its name"
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.reused == 2 and res.computed == 5 and not res.rejected
    assert [r["k2"] for r in res.rows] == [k * k for k in range(20)]


def test_a_kill_between_chunk_and_manifest_recomputes_that_chunk(tmp_path, pool, monkeypatch):
    import legval.sim.atomic as sweep_mod  # the one writer of every file: os.replace is its rename

    real_replace = sweep_mod.os.replace
    seen = {"chunk": False}

    def replace(src, dst):
        if seen["chunk"] and str(dst).endswith("manifest.json"):  # chunk 0 renamed, its hash not yet
            raise _Killed
        seen["chunk"] |= str(dst).endswith("chunk_00000.json")
        real_replace(src, dst)

    monkeypatch.setattr(sweep_mod.os, "replace", replace)
    with pytest.raises(_Killed):
        run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    monkeypatch.setattr(sweep_mod.os, "replace", real_replace)
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.computed == 7 and "not recorded in the manifest" in res.rejected[0]


def _not_a_small_file(path, kind):
    """Replace ``path`` with a FIFO (a read would block forever), a sparse file past the read cap (a
    read would take its whole size in memory) or a link to /dev/zero (a read never ends)."""
    import os

    from legval.sim import atomic

    path.unlink()
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "huge":
        with open(path, "wb") as fh:  # sparse: no disk used
            fh.truncate(atomic.MAX_READ_BYTES + 1)
    else:
        path.symlink_to("/dev/zero")


KINDS = ["fifo", "huge", "dev-zero"]


@pytest.mark.parametrize("kind", KINDS)
def test_a_chunk_that_is_not_a_small_file_is_recomputed_not_read(tmp_path, pool, kind):
    # before: a FIFO or /dev/zero hung the resume, a huge file was read whole
    _fresh(tmp_path, pool)
    _not_a_small_file(tmp_path / "chunks" / "chunk_00002.json", kind)
    res = run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)
    assert res.computed == 1 and list(res.rejected) == [2]
    assert [r["k2"] for r in res.rows] == [k * k for k in range(20)]


@pytest.mark.parametrize("kind", KINDS)
def test_a_manifest_that_is_not_a_small_file_is_refused(tmp_path, pool, kind):
    _fresh(tmp_path, pool)
    _not_a_small_file(tmp_path / "manifest.json", kind)
    with pytest.raises(InvalidParameterError, match=r"is not a sweep manifest .*(regular file|bytes)"):
        run_sweep("sq", square_chunk, TASKS, tmp_path, pool, chunk_size=3, progress=False)


@pytest.mark.parametrize("kind", KINDS)
def test_a_cache_record_that_is_not_a_small_file_is_not_reused(tmp_path, kind):
    from legval.experiments.common import cache

    key = {"section": "s", "version": 1}
    cache.store(tmp_path, "s", key, {"ok": True}, [])
    assert cache.lookup(tmp_path, "s", key)[0] is not None
    _not_a_small_file(tmp_path / cache.CACHE_DIR / "s.json", kind)
    rec, why = cache.lookup(tmp_path, "s", key)
    assert rec is None and "unreadable cache record (InvalidParameterError)" in why
