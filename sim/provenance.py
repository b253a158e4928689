"""Provenance stamped on every result: parameters, package versions, git revision.

Every JSON/CSV written by legval carries :func:`provenance` so a number can be traced to the
inputs, the MuJoCo version and the source revision that produced it.
"""

from __future__ import annotations

import dataclasses
import enum
import platform
import subprocess
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from legval.theory import validate

_REPO = Path(__file__).resolve().parent.parent


def git_revision() -> str:
    """The git revision of the legval source tree (``"unknown"`` outside a checkout).

    Looks in the package's own folder (editable install), then in the working directory (a
    regular install run from a clone). A ``-dirty`` suffix marks uncommitted changes.
    """
    for where in (_REPO, Path.cwd()):
        rev = _git_revision_at(where)
        if rev != "unknown":
            return rev
    return "unknown"


def _git_revision_at(where: Path) -> str:
    try:
        rev = subprocess.run(
            ["git", "-C", str(where), "rev-parse", "HEAD"],
            capture_output=True, text=True, check=True, timeout=10,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(where), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True, text=True, check=True, timeout=10,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return rev + ("-dirty" if dirty else "")


def _version(dist: str) -> str:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "not installed"


def versions() -> dict[str, str]:
    """Versions of Python and of the packages whose behaviour affects legval's numbers."""
    out = {"python": platform.python_version()}
    for dist in ("legval", "mujoco", "numpy", "scipy", "dm-control"):
        out[dist] = _version(dist)
    return out


@validate.self_checked
def provenance(parameters: Any = None, **extra: Any) -> dict[str, Any]:
    """A JSON-ready provenance record.

    Args:
        parameters: the experiment's inputs (dataclass, dict, ...); converted with :func:`to_jsonable`.
        **extra: further named entries (contact settings, wall time, ...).

    Returns:
        ``{"parameters": ..., "versions": ..., "git_revision": ..., **extra}``.
    """
    rec = {"parameters": to_jsonable(parameters), "versions": versions(),
           "git_revision": git_revision()}
    rec.update({k: to_jsonable(v) for k, v in extra.items()})
    return rec


@validate.internal("any object: numbers, arrays, enums and dataclasses converted, the rest passed on")
def to_jsonable(obj: Any) -> Any:
    """Recursively convert dataclasses, enums, numpy scalars/arrays, paths to JSON types.

    Non-finite floats become the strings ``"inf"``, ``"-inf"``, ``"nan"`` so the output is strict JSON.
    """
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_jsonable(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, enum.Enum):
        return obj.value
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, float) and not np.isfinite(obj):
        return "nan" if np.isnan(obj) else ("inf" if obj > 0 else "-inf")
    if isinstance(obj, Path):
        return str(obj)
    return obj
