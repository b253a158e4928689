"""The MuJoCo version matrix of docs/contact-model.md: the quick report on every supported release.

For each MuJoCo release (default: the ones legval supports) this script makes a venv with that release
and the dm-control made for it (the rest as constraints.txt locks it), installs legval from this
checkout into it, runs ``legval report --no-cache`` (quick sizes) into a folder of its own, and reads
the page's key figures from the sections' JSON: feet held at the optimum and the worst |F/F* − 1| (chosen
settings and MuJoCo's defaults), the threshold λ bracket, what happens at λ = 1 exactly, the standing
θ / R_z / lift-off errors, the walking and spatial period errors, and the report's wall time. It prints
the table as Markdown and, with ``--write-docs``, puts it into docs/contact-model.md between the
``version-matrix`` markers, so the next release is one command away:

    python scripts/version_matrix.py --write-docs                     # all supported releases
    python scripts/version_matrix.py --versions 4.2.0 --python 4.2.0=/path/to/venv/bin/python

Takes about 2-4 minutes per release on 2 cores (install, then the quick report).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: each MuJoCo release legval supports and the dm-control release made for it (dm-control's generated
#: bindings follow MuJoCo's structs: 1.0.52 does not import against 4.2.0)
RELEASES = {"4.0.1": "1.0.52", "4.1.0": "1.0.53", "4.2.0": "1.0.54"}
#: the MuJoCo packages pinned together
MUJOCO_PACKAGES = ("mujoco", "mujoco-core", "mujoco-studio", "mujoco-studio-wasm")
BEGIN, END = "<!-- version-matrix: begin -->", "<!-- version-matrix: end -->"


def constraints_for(version: str, folder: Path) -> Path:
    """constraints.txt with the MuJoCo packages and dm-control at ``version``'s releases."""
    pinned = {p.replace("-", "_").lower() for p in (*MUJOCO_PACKAGES, "dm-control")}
    lines = [ln for ln in (ROOT / "constraints.txt").read_text().splitlines()
             if ln.split("==")[0].replace("-", "_").lower() not in pinned]
    lines += [f"{p}=={version}" for p in MUJOCO_PACKAGES] + [f"dm_control=={RELEASES[version]}"]
    path = folder / f"constraints-{version}.txt"
    path.write_text("\n".join(lines) + "\n")
    return path


def python_for(version: str, venvs: Path, work: Path) -> Path:
    """A venv's python with legval and MuJoCo ``version`` (made, or reused when it has them)."""
    venv = venvs / f"mujoco-{version}"
    py = venv / "bin" / "python"
    if not py.exists():
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    have = subprocess.run([str(py), "-c", "import mujoco, legval; print(mujoco.__version__)"],
                          capture_output=True, text=True)
    if have.stdout.strip() != version:
        subprocess.run([str(py), "-m", "pip", "install", "-q", "-c", str(constraints_for(version, work)),
                        str(ROOT)], check=True)
    return py


def _get(d: dict, *keys: str) -> float:
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return math.nan
        d = d[k]
    try:
        return float(d)
    except (TypeError, ValueError):
        return math.nan


def figures(out: Path) -> dict[str, float]:
    """The matrix's numbers from one report folder."""
    def load(rel: str) -> dict:
        path = out / rel
        return json.loads(path.read_text()) if path.exists() else {}

    fr = load("friction/friction.json").get("summary", {})
    st = load("standing/standing.json").get("summary", {})
    wa = load("walking/walking.json").get("summary", {})
    sp = load("spatial/spatial.json").get("summary", {})
    row = {}
    for name in ("chosen", "default"):
        row[f"{name}_held"] = _get(fr, name, "stuck_at_optimum")
        row[f"{name}_cases"] = _get(fr, name, "cases")
        row[f"{name}_err_F"] = _get(fr, name, "max_abs_rel_err_F")
    row |= {"err_F_rigid": _get(fr, "chosen", "max_abs_rel_err_F_rigid"),
            "lam_stick": _get(fr, "chosen", "min_lam_stick"), "lam_slip": _get(fr, "chosen", "max_lam_slip"),
            "held_at_1": _get(fr, "chosen", "held_at_lambda_1"),
            "edge_cases": _get(fr, "chosen", "edge_threshold_cases"),
            "slipped": _get(fr, "chosen", "slipped_as_predicted"),
            "growth_cases": _get(fr, "chosen", "slip_growth_cases"),
            "growth_err": _get(fr, "chosen", "max_abs_rel_err_growth"),
            "theta_err": _get(st, "chosen", "theta_err_over_amplitude_max"),
            "Rz_err": _get(st, "chosen", "Rz_err_max"),
            "liftoff_err": max((abs(float(e)) for e in (st.get("chosen", {}).get("liftoff_err_s") or [])
                                if e is not None), default=math.nan),
            "walking_period_err": _get(wa, "max_abs_period_rel_err"),
            "spatial_period_err": _get(sp, "max_abs_period_rel_err")}
    report = load("results.json").get("provenance", {})
    row["wall_s"] = _get(report, "wall_time_s")
    row["mujoco"] = report.get("versions", {}).get("mujoco", "?") if isinstance(report, dict) else "?"
    return row


def _n(v: float, digits: int = 3) -> str:
    return "—" if not math.isfinite(v) else f"{v:.{digits}g}"


def table(rows: dict[str, dict[str, float]]) -> str:
    """The matrix as Markdown: one column per release."""
    vs = list(rows)
    lines = ["| | " + " | ".join(f"MuJoCo {v}" for v in vs) + " |", "|---|" + "---|" * len(vs)]

    def line(label: str, fmt) -> None:
        lines.append(f"| {label} | " + " | ".join(fmt(rows[v]) for v in vs) + " |")

    line("feet held at the optimum, chosen settings",
         lambda r: f"{_n(r['chosen_held'])}/{_n(r['chosen_cases'])}")
    line("worst \\|F/F* − 1\\|, chosen", lambda r: _n(r["chosen_err_F"]))
    line("worst \\|F/F_rigid − 1\\| (the statics alone), chosen", lambda r: _n(r["err_F_rigid"]))
    line("feet held, MuJoCo's defaults", lambda r: f"{_n(r['default_held'])}/{_n(r['default_cases'])}")
    line("worst \\|F/F* − 1\\|, defaults", lambda r: _n(r["default_err_F"]))
    line("threshold λ bracket (rigid: 1)", lambda r: f"[{_n(r['lam_stick'], 7)}, {_n(r['lam_slip'], 7)}]")
    line("held at λ = 1 exactly (not judged)", lambda r: f"{_n(r['held_at_1'])}/{_n(r['edge_cases'])}")
    line("slipped 1e-8 outside the cone as the stability theory predicts",
         lambda r: f"{_n(r['slipped'])}/{_n(r['growth_cases'])}")
    line("slip growth rate: worst \\|σ/σ_th − 1\\| (soft contact, not judged)", lambda r: _n(r["growth_err"]))
    line("standing: worst θ error / amplitude", lambda r: _n(r["theta_err"]))
    line("standing: worst \\|ΔR_z\\| (Mg)", lambda r: _n(r["Rz_err"]))
    line("standing: worst lift-off error (s)", lambda r: _n(r["liftoff_err"]))
    line("walking: worst period error", lambda r: _n(r["walking_period_err"]))
    line("spatial walk: worst period error", lambda r: _n(r["spatial_period_err"]))
    line("quick report, wall time (s)", lambda r: _n(r["wall_s"], 3))
    return "\n".join(lines)


def write_docs(text: str) -> None:
    """Put the table between the markers of docs/contact-model.md."""
    path = ROOT / "docs" / "contact-model.md"
    doc = path.read_text()
    if BEGIN not in doc or END not in doc:
        raise SystemExit(f"version_matrix: {path} has no {BEGIN} ... {END} markers")
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    path.write_text(f"{head}{BEGIN}\n{text}\n{END}{tail}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--versions", nargs="+", default=list(RELEASES), choices=list(RELEASES),
                        help=f"MuJoCo releases (default: {' '.join(RELEASES)})")
    parser.add_argument("--venvs", type=Path, default=ROOT / ".venv-matrix",
                        help="folder of the per-release venvs (default: .venv-matrix)")
    parser.add_argument("--python", action="append", default=[], metavar="VERSION=PATH",
                        help="use this interpreter (with legval and that MuJoCo) instead of a venv")
    parser.add_argument("--out", type=Path, default=None, help="report folders (default: a temporary one)")
    parser.add_argument("--write-docs", action="store_true", help="update docs/contact-model.md")
    args = parser.parse_args(argv)
    given = dict(item.split("=", 1) for item in args.python)
    work = Path(tempfile.mkdtemp(prefix="legval-matrix-"))
    out = args.out or work
    rows = {}
    for v in args.versions:
        py = Path(given[v]) if v in given else python_for(v, args.venvs, work)
        folder = out / f"report-{v}"
        t0 = time.perf_counter()
        cmd = [str(py), "-m", "legval", "report", "--no-cache", "--quiet", "--out", str(folder)]
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=work)
        print(f"MuJoCo {v}: report in {time.perf_counter() - t0:.0f} s (exit {proc.returncode})",
              file=sys.stderr)
        if proc.returncode not in (0, 1):
            print(proc.stderr[-2000:], file=sys.stderr)
        rows[v] = figures(folder)
        if rows[v]["mujoco"] not in ("?", v):
            raise SystemExit(f"version_matrix: {py} ran MuJoCo {rows[v]['mujoco']}, not {v}")
    text = table(rows)
    print(text)
    (out / "version_matrix.json").write_text(json.dumps(rows, indent=2))
    if args.write_docs:
        write_docs(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
