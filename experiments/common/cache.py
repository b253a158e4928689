"""Reuse of a report section's results while nothing that can change them has changed.

A section of ``legval report`` is one command writing into its own folder. After a run that
succeeded, :func:`store` writes ``<report>/.cache/<section>.json``: the section's **key** — every
input that can change what it writes — and a digest of each file it wrote. A later run computes
the key again (:func:`section_key`); :func:`lookup` returns the stored record only if the key is
equal and every file is still there with the same digest, otherwise the reason it is not.

The key (:func:`section_key`) holds:

* ``argv``: the command words and options (``--full``, the video file name; not ``--out`` and
  not ``--quiet``, which change where and how loudly, not what);
* ``package``: the legval version;
* ``sources``: SHA-256 of each legval source file the command's module can import, found
  statically (:func:`import_closure`: every ``import legval...`` / ``from legval... import``
  in the module, in its functions too, followed transitively, with the packages' ``__init__``
  files), so an edit recomputes only the sections whose code it touches;
* ``versions``: Python, MuJoCo, NumPy, SciPy, dm_control, Matplotlib (:func:`key_versions`);
* ``contact``: the chosen contact settings and MuJoCo's defaults
  (:class:`legval.models.contact.ContactSettings`);
* ``env``: ``MUJOCO_GL`` (the renderer of the videos).
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib.util
import json
import os
from collections.abc import Iterable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from legval.sim import atomic
from legval.sim.provenance import to_jsonable, versions

#: the cache folder, under the report's output folder
CACHE_DIR = ".cache"
#: distributions whose versions are part of the key (besides :func:`legval.sim.provenance.versions`)
EXTRA_DISTS = ("matplotlib", "drake")
#: options that do not change what a command writes
NEUTRAL_OPTIONS = ("--quiet",)
#: options whose value is a path under the section's folder: the key keeps only the file name
PATH_OPTIONS = ("--out", "--video")


@functools.lru_cache(maxsize=1024)
def _imported_names(text: str, filename: str, packages: tuple[str, ...], here: str) -> frozenset[str]:
    """Absolute module names imported anywhere in the module source ``text`` that lie in one of
    ``packages``; for ``from a.b import c`` both ``a.b`` and ``a.b.c`` (the latter kept only if it
    is a module). Memoized per process on the text: the sections' closures share most modules, and
    an edited file is parsed afresh."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(text, filename)):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative import: resolve against this module's package
                parts = here.split(".")[:len(here.split(".")) - node.level]
                base = ".".join([*parts, base] if base else parts)
            names.add(base)
            names.update(f"{base}.{a.name}" for a in node.names)
    return frozenset(n for n in names if n.split(".")[0] in packages)


def _origin(name: str, is_package: dict[str, bool]) -> Path | None:
    """The source file of module ``name``, or None when it is not a module (e.g. a function name).

    ``find_spec`` imports the parent packages (their ``__init__``), never ``name`` itself; it is
    asked only when the parent is known to be a package (``is_package``: name -> bool), so
    ``a.b.func`` never imports ``a.b``.
    """
    parent = name.rpartition(".")[0]
    if parent and not is_package.get(parent, False):
        return None
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.origin or not spec.origin.endswith(".py"):
        return None
    is_package[name] = spec.submodule_search_locations is not None
    return Path(spec.origin)


def import_closure(module: str, packages: tuple[str, ...] = ("legval",)) -> dict[str, Path]:
    """Every module of ``packages`` (top-level names) that ``module`` can import (``module`` and the
    ``__init__`` of each package on the way included): module name -> source file, sorted by name.

    Static: the imports are read from the source (:mod:`ast`), not executed, so lazy imports inside
    functions count and nothing is imported but the packages themselves (to locate the files).
    """
    seen: dict[str, Path] = {}
    is_package: dict[str, bool] = {}
    todo = [module]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        parts = name.split(".")
        parents = [".".join(parts[:i]) for i in range(1, len(parts))]
        missing = [p for p in parents if p not in seen]
        if missing:  # the parent packages first (they tell whether ``name`` can be a module)
            todo += [name, *reversed(missing)]
            continue
        path = _origin(name, is_package)
        if path is None:
            seen.setdefault(name, Path())  # not a module: remembered so that it is not looked up again
            continue
        seen[name] = path
        # a relative import counts from the module's package: a package's own name, a module's parent
        here = f"{name}.__init__" if path.name == "__init__.py" else name
        todo.extend(_imported_names(path.read_text(), str(path), packages, here))
    return {name: path for name, path in sorted(seen.items()) if path != Path()}


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


#: data files of a package the key hashes along with its modules (the MJCF models)
DATA_SUFFIXES = (".xml",)


def source_digests(modules: Iterable[str]) -> dict[str, str]:
    """Name -> SHA-256 over the union of the modules' import closures (in legval and in each module's
    own top-level package): each module's source, and the :data:`DATA_SUFFIXES` files in the folder
    of each package (as ``package/file.xml``)."""
    files: dict[str, Path] = {}
    for m in modules:
        files.update(import_closure(m, tuple(dict.fromkeys(("legval", m.split(".")[0])))))
    for name, path in list(files.items()):
        if path.name == "__init__.py":
            files.update({f"{name}/{p.name}": p for p in sorted(path.parent.iterdir())
                          if p.suffix in DATA_SUFFIXES and p.is_file()})
    return {name: _sha256(path) for name, path in sorted(files.items())}


def key_versions() -> dict[str, str]:
    """The versions in the key: :func:`legval.sim.provenance.versions` and :data:`EXTRA_DISTS`."""
    from importlib import metadata

    out = dict(versions())
    for dist in EXTRA_DISTS:
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = "not installed"
    return out


def key_argv(argv: list[str]) -> list[str]:
    """``argv`` without :data:`NEUTRAL_OPTIONS`, with the paths of :data:`PATH_OPTIONS` cut to their
    file name (``--out`` dropped): the same section run into another folder has the same key."""
    out: list[str] = []
    it = iter(argv)
    for a in it:
        if a in NEUTRAL_OPTIONS:
            continue
        if a in PATH_OPTIONS:
            value = next(it, "")
            if a != "--out":
                out += [a, Path(value).name]
            continue
        out.append(a)
    return out


def section_key(argv: list[str], modules: Iterable[str]) -> dict[str, Any]:
    """The cache key of a section run as ``legval <argv>`` whose code is ``modules`` (see the module
    docstring); a JSON-ready dict."""
    from legval.models.contact import ContactSettings

    vers = key_versions()
    return {"argv": key_argv(argv), "package": vers.pop("legval"),
            "sources": source_digests(modules), "versions": vers,
            "contact": to_jsonable({"chosen": ContactSettings(),
                                    "mujoco_default": ContactSettings.mujoco_default()}),
            "env": {"MUJOCO_GL": os.environ.get("MUJOCO_GL", "")}}


@dataclass(frozen=True)
class CacheRecord:
    """A stored section: its key, when it was computed, and what the run produced.

    Attributes:
        key: :func:`section_key` of the run. computed_at: ISO 8601 UTC time the run finished.
        result: the section's result fields (command, status, wall_s, error, files) as stored.
        digests: file (relative to the report folder) -> SHA-256 when it was stored.
    """

    key: dict[str, Any]
    computed_at: str
    result: dict[str, Any]
    digests: dict[str, str]


def _path(out: Path, sid: str) -> Path:
    return Path(out) / CACHE_DIR / f"{sid}.json"


def changed_parts(old: dict[str, Any], new: dict[str, Any]) -> list[str]:
    """The parts of two keys that differ (``sources`` names the modules: ``sources:legval.x``)."""
    parts = []
    for k in sorted(set(old) | set(new)):
        if old.get(k) == new.get(k):
            continue
        if k == "sources" and isinstance(old.get(k), dict) and isinstance(new.get(k), dict):
            o, n = old[k], new[k]
            parts += [f"sources:{m}" for m in sorted(set(o) | set(n)) if o.get(m) != n.get(m)]
        else:
            parts.append(k)
    return parts


def lookup(out: Path, sid: str, key: dict[str, Any]) -> tuple[CacheRecord | None, str]:
    """The stored record of section ``sid`` under report folder ``out`` if it can be reused, and
    why not otherwise: (record, "") or (None, reason)."""
    path = _path(out, sid)
    try:
        raw = json.loads(atomic.read_text(path))
        rec = CacheRecord(raw["key"], raw["computed_at"], raw["result"], raw["digests"])
    except FileNotFoundError:
        return None, "not computed before"
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return None, f"unreadable cache record ({type(exc).__name__})"
    diff = changed_parts(rec.key, key)
    if diff:
        return None, "changed: " + ", ".join(diff)
    for f, digest in rec.digests.items():
        p = Path(out) / f
        if not p.is_file() or _sha256(p) != digest:
            return None, f"output {f} missing or modified"
    return rec, ""


def store(out: Path, sid: str, key: dict[str, Any], result: dict[str, Any], files: list[str],
          computed_at: str | None = None) -> CacheRecord:
    """Write the record of a section that succeeded; ``files`` relative to ``out``."""
    rec = CacheRecord(key=key, computed_at=computed_at or now(), result=to_jsonable(result),
                      digests={f: _sha256(Path(out) / f) for f in files})
    path = _path(out, sid)
    atomic.write_text(path, json.dumps(to_jsonable(rec), indent=2, sort_keys=True) + "\n")
    return rec


def drop(out: Path, sid: str) -> None:
    """Forget section ``sid`` (before it is recomputed, so a failed run leaves no stale record)."""
    _path(out, sid).unlink(missing_ok=True)


def now() -> str:
    """The current UTC time, ISO 8601 to the second."""
    return datetime.now(UTC).replace(microsecond=0).isoformat()
