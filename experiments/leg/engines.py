"""The leg's stick/slip at F* in two engines: MuJoCo and Drake, on the same cases by the same rules.

``legval friction --engine drake`` runs the cases of :func:`cases` (the Fig. 2 leg, massless and
with 0.6/0.4 kg rods, x = −0.15 … 0.15 m, both knee bends, all on a friction edge at μ = 0.2,
h = 0.24 m) in MuJoCo (:func:`legval.sim.static.simulate_static`, chosen and default settings) and
in Drake (:func:`legval.sim.drake.simulate_static`, the presets of :data:`legval.sim.drake.CONTACTS`),
with the torques of :func:`legval.sim.static.torques_on_path` and the threshold bisected by
:func:`legval.sim.static.find_threshold`, and writes one row per engine × settings: held at the
optimum as the MuJoCo checks run it (:func:`legval.sim.static.held_optimum`, λ = 1 − EDGE_MARGIN on a
friction edge: the verdict) and the worst |F/F* − 1| there, held at λ = 1 exactly (a limiting
equilibrium, unstable against slip, that an engine holds or not by its round-off or its friction
law: reported, not judged), held at λ = 0.99, the threshold bracket, the worst |F_sustained/F* − 1|,
the creep at λ = 0.9 and 0.99, and the time per run (``engines.csv``, ``engines_cases.csv``,
``engines.json``, ``engines.md``).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from legval.experiments.common.progress import parallel_map
from legval.experiments.common.provenance import provenance, to_jsonable, write_csv, write_json
from legval.experiments.common.tables import TABLES_KEY, SummaryTable, col, text
from legval.experiments.common.tables import as_json as tables_json
from legval.experiments.common.targets import Verdict
from legval.sim import atomic, static
from legval.theory.errors import ModelError, SimulationDivergedError
from legval.theory.static_force import LegParams

#: the foot positions of every curve (m)
XS = (-0.15, -0.10, -0.05, 0.0, 0.05, 0.10, 0.15)
#: the legs: the Fig. 2 leg (l2 = 0.17 m, M2⁰ = 8.6 N·m) massless and with uniform rods of 0.6/0.4 kg
LEGS = {"massless": (0.0, 0.0), "rods 0.6/0.4 kg": (0.6, 0.4)}


@dataclass(frozen=True)
class EngineSetting:
    """One column of the table: an engine, its settings, the cases it runs and the bisection's
    resolution (the slow settings run a subset of the cases at a coarser resolution)."""

    engine: str
    settings: str
    every: int  # every n-th case
    rel_tol: float


#: the engine × settings rows. The slower Drake settings run every 4th (defaults: 7 cases) or 5th case
#: (SAP, hydroelastic: 6 cases, both legs, both γ, x from −0.15 to 0.1 m; every 7th would be x = −0.15
#: alone); measured per run on the shared 2-core machine: defaults 0.3 s, SAP 0.4 s, hydroelastic 1.7 s,
#: TAMSI 0.15 s, MuJoCo 0.07 s
SETTINGS = (EngineSetting("mujoco", "chosen", 1, 1e-7), EngineSetting("mujoco", "default", 1, 1e-4),
            EngineSetting("drake", "default", 4, 1e-4), EngineSetting("drake", "tamsi", 1, 1e-7),
            EngineSetting("drake", "sap", 5, 1e-6), EngineSetting("drake", "hydroelastic", 5, 1e-6))


@dataclass(frozen=True)
class Case:
    """A leg, a knee bend and a foot position."""

    leg: str
    params: LegParams
    gamma: int
    x: float

    @property
    def label(self) -> str:
        return f"{self.leg} g={self.gamma:+d} x={self.x:+.2f}"


def cases() -> list[Case]:
    """The 28 cases (2 legs × 2 knee bends × 7 foot positions), ordered by leg, γ, x."""
    out = []
    for leg, (m1, m2) in LEGS.items():
        p = LegParams.uniform_rods(0.15, 0.17, m1, m2, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
        out += [Case(leg, p, g, x) for g in (1, -1) for x in XS]
    return out


class Runs:
    """Static runs of one engine × settings, each made once, with the wall time of each."""

    def __init__(self, setting: EngineSetting) -> None:
        self.setting = setting
        self.done: dict[tuple[Any, ...], Any] = {}
        self.walls: list[float] = []

    def __call__(self, params: LegParams, x: float, gamma: int, M1: float, M2: float,
                 _settings: Any = None) -> Any:
        """The run (a StaticResult or DrakeStaticResult); raises what the run raised."""
        key = (params, float(x), int(gamma), float(M1), float(M2))
        if key not in self.done:
            t0 = time.perf_counter()
            try:
                if self.setting.engine == "mujoco":
                    r: Any = static.simulate_static(params, x, gamma, M1, M2, settings=self.setting.settings,
                                                    with_provenance=False)
                else:
                    from legval.sim import drake

                    r = drake.simulate_static(params, x, gamma, M1, M2, self.setting.settings,
                                              with_provenance=False)
            except (SimulationDivergedError, ModelError) as exc:
                r = exc.with_traceback(None)
            self.walls.append(time.perf_counter() - t0)
            self.done[key] = r
        r = self.done[key]
        if isinstance(r, Exception):
            raise r
        return r

    def at(self, case: Case, lam: float) -> Any:
        """The run at λ on the threshold path, or None when it diverged / could not start."""
        try:
            return self(case.params, case.x, case.gamma, *static.torques_on_path(case.params, case.x,
                                                                                  case.gamma, lam))
        except (SimulationDivergedError, ModelError):
            return None


def _creep(r: Any) -> float:
    return math.nan if r is None else float(r.slip_speed)


def case_row(setting: EngineSetting, case: Case) -> dict[str, Any]:
    """One case in one engine × settings: the threshold, the optimum as the MuJoCo checks run it
    (:func:`legval.sim.static.held_optimum`: λ = 1 − EDGE_MARGIN on these friction edges, judged), the
    optimum itself (λ = 1, the limiting equilibrium: reported) and the runs at λ = 0.9, 0.99."""
    runs = Runs(setting)
    with static.quiet_mujoco_warnings():
        th = static.find_threshold(case.params, case.x, case.gamma, rel_tol=setting.rel_tol, simulate=runs)
        at = {lam: runs.at(case, lam) for lam in (0.9, 0.99)}
        held = static.held_optimum(case.params, case.x, case.gamma)
        try:
            r_held = runs(case.params, case.x, case.gamma, float(held.M1), float(held.M2))
        except (SimulationDivergedError, ModelError):
            r_held = None
    F_held_err = r_held.F / th.F_star - 1 if r_held is not None and r_held.sticks else math.nan
    return {"engine": setting.engine, "settings": setting.settings, "case": case.label, "leg": case.leg,
            "gamma": case.gamma, "x": case.x, "regime": th.regime, "F_star": th.F_star,
            "lam_held": float(held.lam), "held_at_optimum": th.held_sticks,
            "F_held_over_F_star_minus_1": F_held_err, "held_at_1": th.optimum_sticks,
            "held_at_0.99": bool(at[0.99] is not None and at[0.99].sticks),
            "creep_0.9": _creep(at[0.9]), "creep_0.99": _creep(at[0.99]),
            "lam_stick": th.lam_stick, "lam_slip": th.lam_slip, "F_sustained": th.F_sustained,
            "F_sus_over_F_star_minus_1": th.ratio - 1, "rel_tol": setting.rel_tol, "runs": len(runs.walls),
            "wall_per_run_s": statistics.median(runs.walls), "wall_s": sum(runs.walls)}


def _case_job(job: tuple[EngineSetting, Case]) -> dict[str, Any]:
    """:func:`case_row` of one (setting, case) pair (a module-level function: picklable); for a Drake
    preset the installed Drake cannot run, ``{"engine", "settings", "case", "unavailable": why}``
    (checked in the worker: the parent imports nothing of pydrake before the pool forks)."""
    setting, case = job
    if setting.engine == "drake":
        from legval.sim import drake

        why = drake.unsupported(drake.CONTACTS[setting.settings])
        if why is not None:
            return {"engine": "drake", "settings": setting.settings, "case": case.label, "unavailable": why}
    return case_row(setting, case)


def unavailable(rows: list[dict[str, Any]]) -> dict[str, str]:
    """{settings: why} of the Drake presets the installed Drake could not run (none is left out silently)."""
    return {f"{r['engine']}-{r['settings']}": r["unavailable"] for r in rows if "unavailable" in r}


def _finite(values: Any) -> list[float]:
    return [v for v in map(float, values) if math.isfinite(v)]


def summarize(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per engine × settings (in :data:`SETTINGS` order)."""
    out = []
    for s in SETTINGS:
        rs = [r for r in rows if r["engine"] == s.engine and r["settings"] == s.settings]
        if not rs:
            continue
        found = [r for r in rs if math.isfinite(r["lam_stick"])]
        out.append({
            "engine": s.engine, "settings": s.settings, "cases": len(rs),
            "held_at_optimum": sum(r["held_at_optimum"] for r in rs),
            "worst_F_held_err": max((abs(r["F_held_over_F_star_minus_1"]) for r in rs
                                     if r["held_at_optimum"]), default=math.nan),
            "held_at_1": sum(r["held_at_1"] for r in rs), "held_at_0.99": sum(r["held_at_0.99"] for r in rs),
            "threshold_found": len(found),
            "lam_stick_min": min(_finite(r["lam_stick"] for r in rs), default=math.nan),
            "lam_slip_max": max(_finite(r["lam_slip"] for r in rs), default=math.nan),
            "worst_F_sus_err": max((abs(r["F_sus_over_F_star_minus_1"]) for r in found), default=math.nan),
            "creep_0.9_max": max(_measured(r["creep_0.9"] for r in rs), default=math.nan),
            "creep_0.99_max": max(_measured(r["creep_0.99"] for r in rs), default=math.nan),
            "rel_tol": s.rel_tol, "runs": sum(r["runs"] for r in rs),
            "wall_per_run_s": statistics.median(r["wall_per_run_s"] for r in rs),
            # nothing here is judged (a regularized friction cannot hold at F = μN); the engines'
            # defaults are marked as the baselines they are
            "verdict": Verdict.NOT_JUDGED.value if s.settings == "default" else "",
        })
    return out


def _g(v: float, fmt: str = ".1e") -> str:
    if math.isnan(v):
        return "— (diverged)"
    return "∞ (slid off)" if math.isinf(v) else format(v, fmt)


def _measured(values: Any) -> list[float]:
    """The values that are not NaN (a run that diverged); ∞ (a foot that slid off) is kept."""
    return [v for v in map(float, values) if not math.isnan(v)]


def markdown(summary: list[dict[str, Any]], missing: dict[str, str] | None = None) -> str:
    """The summary as a markdown table (and a line per setting the installed Drake cannot run)."""
    head = (f"| engine | settings | cases | held at the optimum (λ = 1 − {static.EDGE_MARGIN:.0e}) "
            "| worst \\|F/F* − 1\\| there | held at λ = 1 (limiting) | held at λ = 0.99 "
            "| threshold λ (stick, slip) | worst \\|F_sus/F* − 1\\| | creep at λ = 0.9 (m/s) "
            "| creep at λ = 0.99 (m/s) | time per run (s) |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    lines = []
    for s in summary:
        bracket = (f"[{s['lam_stick_min']:.7f}, {s['lam_slip_max']:.7f}] ({s['threshold_found']} found)"
                   if s["threshold_found"] else f"none found (0 of {s['cases']})")
        worst = _g(s["worst_F_sus_err"]) if s["threshold_found"] else "—"
        worst_held = _g(s["worst_F_held_err"]) if s["held_at_optimum"] else "—"
        lines.append(f"| {s['engine']} | {s['settings']} | {s['cases']} | {s['held_at_optimum']} | "
                     f"{worst_held} | {s['held_at_1']} | {s['held_at_0.99']} | {bracket} | {worst} | "
                     f"{_g(s['creep_0.9_max'])} | {_g(s['creep_0.99_max'])} | {s['wall_per_run_s']:.3f} |")
    gone = [f"\nNot run: {name}: the installed Drake cannot run it ({why})."
            for name, why in (missing or {}).items()]
    return head + "\n".join(lines) + "\n" + "\n".join(gone) + ("\n" if gone else "")


def run(threads: int = 2, quiet: bool = True, settings: tuple[EngineSetting, ...] = SETTINGS,
        stride: int = 1) -> dict[str, Any]:
    """Every engine × settings on its cases (every ``stride``-th of them in addition); returns
    ``{"summary", "rows", "settings", "wall_time_s"}``. Raises DrakeNotInstalledError without Drake."""
    from legval.sim import drake

    drake.drake_version()  # a typed error naming the extra before any long work
    t0 = time.perf_counter()
    cs = cases()
    jobs = [(s, c) for s in settings for c in cs[::s.every * stride]]
    # processes, not threads: two threads running Drake deadlocked once in a full table (every thread
    # waiting on a lock, no CPU used for 20 min; pydrake's bridge of Drake's C++ log messages into
    # Python's logging is the likely lock); processes share nothing of pydrake
    done = parallel_map(_case_job, jobs, "friction engines", quiet, threads, kind="process")
    rows = [r for r in done if "unavailable" not in r]
    return {"summary": summarize(rows), "rows": rows, "unavailable": unavailable(done), "settings": {
        "drake": {k: v for k, v in drake.CONTACTS.items()},
        "mujoco": {n: static.resolve_settings(n) for n in ("chosen", "default")}},
        "wall_time_s": time.perf_counter() - t0}


_CASE_FIELDS = ("engine", "settings", "case", "leg", "gamma", "x", "regime", "F_star", "lam_held",
               "held_at_optimum", "F_held_over_F_star_minus_1", "held_at_1", "held_at_0.99", "creep_0.9",
               "creep_0.99", "lam_stick", "lam_slip", "F_sustained", "F_sus_over_F_star_minus_1", "rel_tol",
               "runs", "wall_per_run_s", "wall_s")
_SUMMARY_FIELDS = ("engine", "settings", "cases", "held_at_optimum", "worst_F_held_err", "held_at_1",
                   "held_at_0.99", "threshold_found", "lam_stick_min", "lam_slip_max", "worst_F_sus_err",
                   "creep_0.9_max", "creep_0.99_max", "rel_tol", "runs", "wall_per_run_s", "verdict")


def summary_tables() -> list[SummaryTable]:
    """The summary table of the report page: engines.csv, one line per engine and contact setting."""
    return [SummaryTable(
        "engines.csv",
        "The same friction-edge cases in two engines by the same rules: held at the optimum as the MuJoCo "
        "checks run it (λ = 1 − 1e-10), held at λ = 1 exactly (a limiting equilibrium, unstable against "
        "slip: reported, not judged), the stick/slip threshold λ and the creep at λ = 0.99 (the verdict "
        "holds a foot at ≤ 1e-6 m/s); a regularized friction (Drake's) needs a sliding speed for any "
        "friction force, so it cannot hold at F = μN",
        (text("engine", "engine"), text("settings", "settings"), col("cases", "cases"),
         col("held at the optimum", "held_at_optimum"),
         col("worst |F/F*−1| there", "worst_F_held_err", digits=3), col("held at λ = 1", "held_at_1"),
         col("min λ_stick", "lam_stick_min", digits=7), col("max λ_slip", "lam_slip_max", digits=7),
         col("max creep at λ = 0.99 (m/s)", "creep_0.99_max", digits=3),
         col("time per run (s)", "wall_per_run_s", digits=3)))]


#: the quick table's stride over the cases (``--full``: 1, every case): 4 of the 28 for MuJoCo and
#: Drake TAMSI (both legs, both γ, x = −0.15, −0.05, 0.05, 0.15 m), one for the slower settings
QUICK_STRIDE = 9


def run_cli(args: argparse.Namespace) -> int:
    """``legval friction --engine drake``: the cross-engine table (every case with ``--full``)."""
    from legval.sim import drake

    stride = 1 if args.full else QUICK_STRIDE
    result = run(threads=args.jobs, quiet=args.quiet, stride=stride)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    prov = provenance({"cases": [c.label for c in cases()], "settings": SETTINGS, "stride": stride},
                      drake=drake.drake_version(), contact_settings=result["settings"])
    write_json(out / "engines.json",
               {**result, TABLES_KEY: tables_json(summary_tables()), "provenance": prov})
    write_csv(out / "engines.csv", result["summary"], _SUMMARY_FIELDS, prov, "engines.json")
    write_csv(out / "engines_cases.csv", result["rows"], _CASE_FIELDS, prov, "engines.json")
    table = markdown(result["summary"], result["unavailable"])
    atomic.write_text(out / "engines.md",
                      f"<!-- legval friction --engine drake; git {prov['git_revision']}, "
                      f"mujoco {prov['versions']['mujoco']}, drake {prov['drake']} -->\n" + table)
    if args.json:
        import json

        print(json.dumps(to_jsonable({"summary": result["summary"]}), indent=2))
    else:
        print(table)
        print(f"wrote {out}/engines.json, engines.csv, engines_cases.csv, engines.md "
              f"({result['wall_time_s']:.1f} s)")
    return 0


__all__ = ["QUICK_STRIDE", "SETTINGS", "Case", "EngineSetting", "Runs", "case_row", "cases", "markdown",
           "run", "run_cli", "summarize", "unavailable"]
