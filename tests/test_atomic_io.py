"""Outputs that survive anything: every file legval writes goes through one atomic writer
(``legval.sim.atomic``), so a concurrent reader and a rerun after a kill see the old file or the new
one, never part of one; two writers of one file never share a temporary name.

The structural test reads every source module of the package (listed from the package's folders,
not a hand-kept list) and finds each call that writes a file — ``write_text``, ``write_bytes``,
``savefig``/``save`` to a path, ``open(..., "w")``, ``write_table``, ``write_video`` of mediapy,
``os.replace``/``rename`` — outside the writer. The process tests write from several processes at
once, read while they write, and kill a writer with SIGKILL mid-write.
"""

from __future__ import annotations

import ast
import json
import multiprocessing
import re
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import legval
from legval.sim import atomic

#: the layers, whose folders are read (a source checkout's folders, or an install's)
LAYERS = ("legval.theory", "legval.models", "legval.controllers", "legval.sim", "legval.experiments")
WRITER = Path(atomic.__file__).resolve()
#: attribute calls that write a file given a path (the first argument, or the object a Path method is on)
WRITE_METHODS = {"write_text", "write_bytes", "savefig", "write_table", "write_video", "replace", "rename",
                 "to_csv", "tofile"}
#: a call ``x.save(...)`` writes a file unless its target is an in-memory buffer
SAVE = "save"


def _sources() -> list[Path]:
    import importlib

    out = {p.resolve() for p in Path(legval.__file__).parent.glob("*.py")}  # the face and the CLI
    for layer in LAYERS:
        out |= {p.resolve() for p in Path(importlib.import_module(layer).__file__).parent.rglob("*.py")}
    return sorted(p for p in out if p != WRITER)


def _is_buffer(node: ast.AST) -> bool:
    """An argument that is an in-memory buffer (``buf``, ``io.BytesIO()``): not a file."""
    text = ast.unparse(node)
    return "BytesIO" in text or "StringIO" in text or text in ("buf", "buffer", "fh", "stream")


def _atomic_names(tree: ast.AST) -> set[str]:
    """Names bound by ``with atomic.temporary(...) as NAME`` / ``atomic.open_text(...)``: the
    writer's temporary files, which any call may write."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.With):
            for item in node.items:
                ctx = ast.unparse(item.context_expr)
                if ctx.startswith(("atomic.temporary(", "atomic.open_text(")) \
                        and item.optional_vars is not None:
                    names.add(ast.unparse(item.optional_vars))
    return names


def _writes(tree: ast.AST) -> list[tuple[int, str]]:
    found = []
    atomic = _atomic_names(tree)
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        if ast.unparse(node.func).startswith("atomic.") \
                or any(ast.unparse(a) in atomic for a in node.args) \
                or (isinstance(node.func, ast.Attribute) and ast.unparse(node.func.value) in atomic):
            continue
        f = node.func
        name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else ""
        mode = node.args[1] if len(node.args) > 1 else None
        if name != "open" and isinstance(mode, ast.Constant) and isinstance(mode.value, str) \
                and re.fullmatch(r"[rwaxbt+]+", mode.value) and set(mode.value) & set("wa+"):
            found.append((node.lineno, ast.unparse(node)))  # opener(path, "wt"): gzip.open and the like
        elif name == "open":
            modes = [a for a in node.args[1:2] if isinstance(a, ast.Constant)]
            modes += [k.value for k in node.keywords if k.arg == "mode" and isinstance(k.value, ast.Constant)]
            if isinstance(f, ast.Attribute) and node.args and isinstance(node.args[0], ast.Constant):
                modes = [node.args[0]]  # Path.open("w")
            if any(isinstance(m.value, str) and set(m.value) & set("wa+") for m in modes):
                found.append((node.lineno, ast.unparse(node)))
        elif name in WRITE_METHODS and isinstance(f, ast.Attribute):
            if name in ("replace", "rename") and ast.unparse(f.value) not in ("os", "tmp") \
                    and not ast.unparse(f.value).endswith(("path", "tmp")):
                continue  # str.replace and the like
            if name == "savefig" and node.args and _is_buffer(node.args[0]):
                continue
            found.append((node.lineno, ast.unparse(node)))
        elif name == SAVE and isinstance(f, ast.Attribute) and node.args and not _is_buffer(node.args[0]):
            found.append((node.lineno, ast.unparse(node)))
    return found


def test_every_file_write_goes_through_the_atomic_writer():
    sources = _sources()
    assert len(sources) > 50  # the walk found the package
    offenders = []
    for path in sources:
        for line, call in _writes(ast.parse(path.read_text())):
            offenders.append(f"{path}:{line}: {call}")
    assert not offenders, "files written outside legval.sim.atomic:\n" + "\n".join(offenders)


def test_the_scan_finds_each_kind_of_write():
    # the scan is the test: each way of writing a file that the package uses is found, and the
    # writer's own forms are not
    bad = textwrap.dedent("""
        path.write_text("x")
        Path(p).write_bytes(b"x")
        fig.savefig(out / "a.png", dpi=110)
        img.save(path)
        open(p, "w")
        path.open("a")
        gzip.open(p, "wt")
        opener(p, "wt", newline="")
        pq.write_table(t, p)
        os.replace(tmp, path)
        mediapy.write_video(path, frames)
    """)
    good = textwrap.dedent("""
        atomic.write_text(p, "x")
        with atomic.temporary(p) as tmp:
            fig.savefig(tmp)
            pq.write_table(t, tmp)
            opener(tmp, "wt")
        fig.savefig(buf, format="png")
        img.save(io.BytesIO())
        open(p)
        path.open("r")
        text.replace("a", "b")
    """)
    assert len(_writes(ast.parse(bad))) == len(bad.strip().splitlines())
    assert _writes(ast.parse(good)) == []


# --------------------------------------------------------------------------------------------
# the writer under load: concurrent writers, a reader, a kill mid-write
# --------------------------------------------------------------------------------------------

#: each writer's payload: large enough (~200 kB) that a plain write is seen half-done by a reader
#: (the in-place write this replaced was caught truncated in 1024 of 17045 reads)
PAYLOAD_ITEMS = 20_000


def _writer(path: str, ident: int, times: int) -> None:
    for _ in range(times):
        atomic.write_text(path, json.dumps({"writer": ident, "items": list(range(PAYLOAD_ITEMS))}))


def test_concurrent_writers_and_a_reader_never_see_part_of_a_file(tmp_path):
    target = tmp_path / "results.json"
    atomic.write_text(target, json.dumps({"writer": -1, "items": list(range(PAYLOAD_ITEMS))}))
    ctx = multiprocessing.get_context("fork")
    procs = [ctx.Process(target=_writer, args=(str(target), i, 30)) for i in range(4)]
    for p in procs:
        p.start()
    reads = 0
    while any(p.is_alive() for p in procs) or reads < 50:
        payload = json.loads(target.read_text())  # a truncated file raises here
        assert len(payload["items"]) == PAYLOAD_ITEMS and payload["writer"] in range(-1, 4)
        reads += 1
    for p in procs:
        p.join()
        assert p.exitcode == 0  # no writer failed on another's temporary name (unique names)
    assert reads >= 50
    assert [f.name for f in tmp_path.iterdir()] == ["results.json"]  # no temporary file left


_SLOW_WRITER = """
import signal, sys, time
# Ctrl-C's default action, whatever the test runner inherited (a shell's background job starts with
# SIGINT ignored, and Python then keeps it ignored)
signal.signal(signal.SIGINT, signal.default_int_handler)
from legval.sim import atomic
with atomic.temporary(sys.argv[1]) as tmp, tmp.open("w") as fh:
    fh.write("new, half")
    fh.flush()
    print("writing", flush=True)
    time.sleep(60)
    fh.write(" and the rest")
"""


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM, signal.SIGINT])
def test_a_writer_killed_mid_write_leaves_the_old_file(tmp_path, sig):
    target = tmp_path / "index.html"
    target.write_text("old, whole")
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_WRITER, str(target)], stdout=subprocess.PIPE,
                            text=True)
    assert proc.stdout.readline().strip() == "writing"  # inside the write
    proc.send_signal(sig)
    proc.wait(timeout=30)
    assert target.read_text() == "old, whole"
    left = sorted(f.name for f in tmp_path.iterdir())
    if sig == signal.SIGINT:  # KeyboardInterrupt ends the block: the temporary is removed
        assert left == ["index.html"]
    else:  # nothing runs after SIGKILL or a default SIGTERM: at most the hidden temporary is left
        assert left[-1] == "index.html" and all(f.startswith(atomic.TEMP_PREFIX) for f in left[:-1])
