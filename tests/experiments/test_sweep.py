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
