"""Summary tables of the report page: a few columns of each result CSV, numbers to 3–4
significant figures, units in the headers, failed runs and baselines marked.

A table is a :class:`TableSpec` over the rows of one CSV (read whole, header first). Where a CSV
holds one row per foot position (``friction/agreement.csv``, ``thresholds.csv``), the table groups
the rows of one curve and contact setting into one line (worst values, counts). The full CSV is
linked beside the table. Standard library only.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

Row = dict[str, str]

#: portrait values of the CSVs (theory.standing.Portrait) -> the papers' letters а–д
CYRILLIC = {"a": "а", "b": "б", "v": "в", "g": "г", "d": "д"}
#: the page's mark of a row from the verdict its experiment wrote in the CSV's ``verdict`` column
#: (legval.experiments.common.targets.Verdict); a row without one is shown unmarked
MARKS = {"failed": "fail", "not judged": "baseline", "passed": ""}
MAX_COLUMNS = 10


def num(v: float | str | None, digits: int = 4) -> str:
    """A number to ``digits`` significant figures (scientific below 1e-3 or from 1e5; 3 then);
    '—' for missing or NaN."""
    if v is None or v == "":
        return "—"
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v)
    if math.isnan(x):
        return "—"
    if math.isinf(x):
        return "∞" if x > 0 else "−∞"
    if x == 0:
        return "0"
    if abs(x) < 1e-3 or abs(x) >= 1e5:
        return f"{x:.{digits - 1}e}".replace("e-0", "e-").replace("e+0", "e").replace("e+", "e") \
            .replace("-", "−")
    return f"{x:.{digits}g}".replace("-", "−")


def _f(v: str) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


@dataclass(frozen=True)
class Column:
    """One column: header (with unit), and how a (grouped) row gives its cell."""

    header: str
    cell: Callable[[Row], str]


@dataclass(frozen=True)
class TableSpec:
    """A summary table of one CSV: its caption, columns, optional grouping, and how a row is marked
    (``"fail"``, ``"baseline"`` or ``""``)."""

    caption: str
    columns: tuple[Column, ...]
    mark: Callable[[Row], str]
    group: Callable[[list[Row]], list[Row]] | None = None


def col(header: str, key: str, scale: float = 1.0, digits: int = 4) -> Column:
    """A numeric column ``key`` shown × ``scale``."""
    return Column(header, lambda r: num(_f(r.get(key, "")) * scale if r.get(key, "") not in ("", None)
                                        else None, digits))


def text(header: str, key: str, fn: Callable[[str], str] = str) -> Column:
    return Column(header, lambda r: fn(r.get(key, "")))


def yes(v: str) -> str:
    return {"True": "✓ yes", "False": "✗ no"}.get(v, v or "—")


def verdict_mark(r: Row) -> str:
    """The mark of a (grouped) row: its experiment's verdict (:data:`MARKS`)."""
    return MARKS.get(r.get("verdict", ""), "")


def _group_verdict(g: list[Row]) -> str:
    """A group's verdict: failed if one row failed, not judged if none was judged, else passed."""
    vs = {r.get("verdict", "") for r in g}
    return "failed" if "failed" in vs else ("not judged" if vs <= {"not judged", ""} else "passed")


def _group(rows: list[Row], keys: tuple[str, str], agg: Callable[[list[Row]], Row]) -> list[Row]:
    groups: dict[tuple[str, str], list[Row]] = {}
    for r in rows:
        groups.setdefault((r[keys[0]], r[keys[1]]), []).append(r)
    return [agg(g) for g in groups.values()]


def _worst(rows: list[Row], key: str) -> float:
    vals = [abs(_f(r[key])) for r in rows if math.isfinite(_f(r.get(key, "")))]
    return max(vals) if vals else math.nan


def _agreement_group(g: list[Row]) -> Row:
    ok = [r for r in g if r["status"] == "ok"]
    return {"curve": g[0]["curve"], "settings": g[0]["settings"], "feet": str(len(g)),
            "held": str(sum(r["sticks"] == "True" for r in ok)),
            "diverged": str(sum(r["status"].startswith("diverged") for r in g)),
            "err_F": str(_worst(ok, "rel_err_F")), "err_N": str(_worst(ok, "rel_err_N")),
            "slip": str(_worst(ok, "slip_speed")), "pen": str(_worst(ok, "penetration")),
            "F_star_max": str(max(_f(r["F_star"]) for r in g)), "verdict": _group_verdict(g)}


def _threshold_group(g: list[Row]) -> Row:
    fin = [r for r in g if math.isfinite(_f(r["lam_stick"])) and math.isfinite(_f(r["lam_slip"]))]
    return {"curve": g[0]["curve"], "settings": g[0]["settings"], "cases": str(len(g)),
            "undetermined": str(len(g) - len(fin)),
            "lam_stick": str(min((_f(r["lam_stick"]) for r in fin), default=math.nan)),
            "lam_slip": str(max((_f(r["lam_slip"]) for r in fin), default=math.nan)),
            "ratio": str(_worst([{"d": str(_f(r["ratio"]) - 1)} for r in g], "d")),
            "vertex": str(sum(r["regime"] == "BOX_VERTEX" for r in g)), "verdict": _group_verdict(g)}


#: which runner stepped the row's MuJoCo run ("loop": one robot, the servo solved at each step's
#: own state; sim.biped.LOOP_RUNNER)
RUNNER = text("runner", "runner")
#: what a caption adds for a table with the :data:`RUNNER` column
RUNNER_NOTE = ("; runner: what stepped the row's MuJoCo run (loop: one robot at a time, the servo solved at "
               "each step's own state)")

SPECS: dict[str, TableSpec] = {
    "friction/agreement.csv": TableSpec(
        "Simulated F, N under the optimal torques M1*, M2* against F*, N* (2.19)–(2.21), one line per "
        "curve and contact setting (worst over its foot positions)",
        (text("curve", "curve"), text("contact", "settings"), col("feet", "feet"),
         col("held", "held"), col("diverged", "diverged"), col("max F* (N)", "F_star_max"),
         col("worst |F/F*−1|", "err_F", digits=3), col("worst |N/N*−1|", "err_N", digits=3),
         col("max slip speed (m/s)", "slip", digits=3), col("max penetration (m)", "pen", digits=3)),
        verdict_mark, lambda rows: _group(rows, ("curve", "settings"), _agreement_group)),
    "friction/thresholds.csv": TableSpec(
        "The sim's stick/slip threshold, bisected along the active constraint: the rigid ratio λ = F/(μN) "
        "at which the foot still sticks (λ_stick) and already slips (λ_slip); rigid statics: 1",
        (text("curve", "curve"), text("contact", "settings"), col("cases", "cases"),
         col("undetermined", "undetermined"), col("box-vertex cases", "vertex"),
         col("min λ_stick", "lam_stick", digits=7), col("max λ_slip", "lam_slip", digits=7),
         col("worst |F_sus/F_thr − 1|", "ratio", digits=3)),
        verdict_mark, lambda rows: _group(rows, ("curve", "settings"), _threshold_group)),
    "friction-engines/engines.csv": TableSpec(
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
         col("time per run (s)", "wall_per_run_s", digits=3)),
        verdict_mark),
    "robot-leg/simulated.csv": TableSpec(
        "legval's quadruped (models/quadruped_leg.xml, foot FR): the traction limit held on the robot's own "
        "model, under legval's contact settings and the file's own (shipped: a finding about the file, "
        "marked as a baseline); on a friction edge λ = 1 − 1e-10",
        (col("x (m)", "x_m"), text("direction", "direction"), text("contact", "contact"),
         text("held", "sticks", yes), col("F* (N)", "F_star_N"), col("λ = F/(μN)", "lam", digits=11),
         col("F sim (N)", "F_N"), col("|F/F* − 1|", "F_rel_err", digits=3),
         col("slip speed (m/s)", "slip_speed_m_s", digits=3), text("status", "status")),
        verdict_mark),
    "robot-leg/thresholds.csv": TableSpec(
        "The quadruped's stick/slip threshold, bisected on the line of torques past the optimum: λ_stick "
        "still held, λ_slip not (rigid statics: 1; undetermined, —, where the foot creeps at every load)",
        (col("x (m)", "x"), text("direction", "direction"), text("contact", "contact"),
         text("regime", "regime"), col("F* (N)", "F_star"), col("λ at the optimum", "lam_optimum", digits=6),
         col("λ_stick", "lam_stick", digits=7), col("λ_slip", "lam_slip", digits=7),
         text("optimum held", "held_sticks", yes), col("runs", "runs")),
        verdict_mark),
    "standing/oscillation.csv": TableSpec(
        "Oscillations about the lower equilibrium: θ against the ODE (1.2), the period against the "
        "quadrature of (1.4), R_z against the corrected (1.8)",
        (text("set", "set"), text("portrait", "portrait", lambda v: CYRILLIC.get(v, v)),
         col("amplitude (rad)", "amplitude_rad"), text("contact", "contact"),
         col("Δt (ms)", "timestep_s", 1e3),
         col("θ error / amplitude (%)", "theta_err_over_amplitude", 100, 3),
         col("period sim (s)", "period_sim_s"), col("period (1.4) (s)", "period_quadrature_s"),
         col("|ΔT|/T", "period_rel_err", digits=3), col("|ΔR_z| max (Mg)", "Rz_err_max", digits=3),
         RUNNER),
        verdict_mark),
    "standing/liftoff.csv": TableSpec(
        "Lift-off: the sim's first R_z = 0 against the theory's (1.8) along (1.2)",
        (text("set", "set"), col("θ₀ (rad)", "theta0_rad"), col("θ'₀ (rad/s)", "omega0_rad_s"),
         col("μ", "mu"), text("contact", "contact"), col("theory (ms)", "liftoff_theory_s", 1e3),
         col("sim (ms)", "liftoff_time_s", 1e3), col("error (ms)", "liftoff_err_s", 1e3, 3),
         col("tolerance (ms)", "liftoff_tolerance_s", 1e3, 3), col("slip onset (ms)", "slip_time_s", 1e3),
         RUNNER),
        verdict_mark),
    "standing/slip.csv": TableSpec(
        "Slip onset: the sim's first slip against the theory's |R_y| = μR_z along (1.2)",
        (text("set", "set"), col("θ₀ (rad)", "theta0_rad"), col("θ'₀ (rad/s)", "omega0_rad_s"),
         col("μ", "mu"), text("contact", "contact"), col("theory (ms)", "slip_theory_s", 1e3),
         col("sim (ms)", "slip_time_s", 1e3), col("error (ms)", "slip_err_s", 1e3, 3),
         col("lift-off (ms)", "liftoff_time_s", 1e3), RUNNER),
        verdict_mark),
    "standing/legmass.csv": TableSpec(
        "Leg mass: how far a leg of mass m (fraction of M, the theory's legs are massless) moves θ, "
        "the period and R_z",
        (text("set", "set"), col("leg mass / M", "leg_mass_ratio", digits=3),
         text("leg weight", "leg_weight", yes),
         col("Δt (ms)", "timestep_s", 1e3), col("θ error / amplitude "
                                                "(%)", "theta_err_over_amplitude", 100, 3),
         col("ΔT/T", "period_rel_err", digits=3), col("|ΔR_z| max (Mg)", "Rz_err_max", digits=3),
         col("|ΔR_y| max (Mg)", "Ry_err_max", digits=3), text("status", "status"), RUNNER),
        verdict_mark),
    "walking/walks.csv": TableSpec(
        "Walking in place: support switched at θ = 0; the sim's period and amplitude against the "
        "quadrature of the glued portrait",
        (text("type", "type", lambda v: f"{v}°"), col("j", "j"), col("δ", "delta"), col("h", "h"),
         text("status", "status"), col("switches", "n_switches"), col("period sim (s)", "period_sim_s"),
         col("period theory (s)", "period_quadrature_s"), col("ΔT/T", "period_rel_err", digits=3),
         col("amplitude sim (rad)", "amplitude_sim_rad"), RUNNER),
        verdict_mark),
    "walking/outside.csv": TableSpec(
        "Starts outside the region of controllability: the foot must lift off where R_z = 0",
        (text("type", "type", lambda v: f"{v}°"), col("j", "j"), col("δ", "delta"), col("h", "h"),
         col("μ", "mu"), text("status", "status"), col("lift-off theory (ms)", "liftoff_theory_s", 1e3),
         col("lift-off sim (ms)", "liftoff_time_s", 1e3), col("error (ms)", "liftoff_err_s", 1e3, 3),
         text("in tolerance", "liftoff_within_tolerance", yes), RUNNER),
        verdict_mark),
}


@dataclass(frozen=True)
class Table:
    """A rendered summary: caption, headers, cell rows and their marks, rows in the CSV."""

    caption: str
    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    marks: tuple[str, ...]
    csv_rows: int


def summarize(name: str, rows: list[list[str]]) -> Table | None:
    """The summary table of the CSV ``name`` (``<section>/<file>``) from its rows (header first);
    None when the page has no summary for it."""
    spec = SPECS.get(name)
    if spec is None or not rows:
        return None
    dicts = [dict(zip(rows[0], r, strict=False)) for r in rows[1:]]
    shown = spec.group(dicts) if spec.group else dicts
    caption = spec.caption + (RUNNER_NOTE if any(c is RUNNER for c in spec.columns) else "")
    return Table(caption, tuple(c.header for c in spec.columns),
                 tuple(tuple(c.cell(r) for c in spec.columns) for r in shown),
                 tuple(spec.mark(r) for r in shown), len(dicts))
