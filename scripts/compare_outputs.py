"""Compare two output folders of legval (e.g. ``legval report --out A`` before a change and
``--out B`` after it) value by value: every CSV cell and every JSON leaf of the same relative path.

Run-specific values are left out: provenance (git revision, versions, host, timestamps) and wall
times. Numbers are compared exactly and, where they differ, by their relative difference; text
exactly. Prints one line per differing file and key (the largest difference first) and a summary;
exit status 1 if anything differs beyond ``--rtol`` (default 0: bitwise)::

    python scripts/compare_outputs.py before/ after/ [--rtol 1e-12]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

#: keys (JSON) and columns (CSV) whose values belong to one run, not to the physics
RUN_KEYS = ("provenance", "git", "revision", "timestamp", "created", "wall", "elapsed", "host", "python",
            "platform", "versions", "seconds", "_s_wall", "duration_s_run", "started", "finished", "when",
            "command", "computed_at", "digests", "sources")


def _run_specific(key: str) -> bool:
    k = key.lower()
    return any(r in k for r in RUN_KEYS)


def _number(v: object) -> float | None:
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return None
    return None


def _diff(a: object, b: object) -> float | None:
    """None if equal; else the relative difference of two numbers (inf for text or type changes)."""
    if a == b:
        return None
    x, y = _number(a), _number(b)
    if x is None or y is None:
        return math.inf
    if math.isnan(x) and math.isnan(y):
        return None
    if x == y:
        return None
    scale = max(abs(x), abs(y))
    return abs(x - y) / scale if scale > 0 and math.isfinite(scale) else math.inf


def _leaves(obj: object, path: str = "") -> dict[str, object]:
    out: dict[str, object] = {}
    if isinstance(obj, dict):
        for k, v in obj.items():
            # the page's results.json repeats each section's files under "data": compared as files
            if not _run_specific(str(k)) and not (k == "data" and path.startswith("sections[")):
                out.update(_leaves(v, f"{path}.{k}" if path else str(k)))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            out.update(_leaves(v, f"{path}[{i}]"))
    else:
        out[path] = obj
    return out


def _csv_leaves(path: Path) -> dict[str, object]:
    with path.open(newline="") as f:  # a leading "# provenance: ..." line is not data
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {f"row {i}.{k}": v for i, r in enumerate(rows) for k, v in r.items() if not _run_specific(str(k))}


def _outputs(folder: Path) -> set[Path]:
    """The CSV and JSON files under ``folder``, relative to it (hidden folders, e.g. a cache, left out)."""
    return {p.relative_to(folder) for p in folder.rglob("*") if p.suffix in (".csv", ".json")
            and not any(part.startswith(".") for part in p.relative_to(folder).parts)}


def compare(a: Path, b: Path) -> list[tuple[str, str, float, object, object]]:
    """[(file, key, relative difference, value in a, value in b)] over the CSV and JSON files."""
    found = []
    files = sorted(_outputs(a) | _outputs(b))
    for rel in files:
        pa, pb = a / rel, b / rel
        if not (pa.exists() and pb.exists()):
            found.append((str(rel), "(file)", math.inf, pa.exists(), pb.exists()))
            continue
        read = _csv_leaves if rel.suffix == ".csv" else (lambda p: _leaves(json.loads(p.read_text())))
        la, lb = read(pa), read(pb)
        for key in sorted(la.keys() | lb.keys()):
            va, vb = la.get(key, "(missing)"), lb.get(key, "(missing)")
            d = _diff(va, vb)
            if d is not None:
                found.append((str(rel), key, d, va, vb))
    return found


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--rtol", type=float, default=0.0, help="relative differences that pass (default 0)")
    ap.add_argument("--show", type=int, default=40, help="differences printed (default 40)")
    args = ap.parse_args(argv)
    diffs = compare(args.before, args.after)
    n_files = len(_outputs(args.before) | _outputs(args.after))
    over = [d for d in diffs if d[2] > args.rtol]
    for file, key, rel, va, vb in sorted(over, key=lambda d: -d[2])[:args.show]:
        print(f"{file}: {key}: {va!r} -> {vb!r} (rel {rel:.3g})")
    print(f"{n_files} files compared; {len(diffs)} values differ, "
          f"{len(over)} by more than rtol={args.rtol:g}")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
