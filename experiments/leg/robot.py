"""``legval robot-leg``: a robot's own MJCF leg, its exact static traction limit, checked in MuJoCo.

For the leg of one foot of a robot's MJCF (:class:`legval.sim.robot_leg.RobotLeg`):

- the traction limit F*(x) in both directions along the trunk's x, with and without the
  weight-limited cap N ≤ m g (m: the whole robot; a free robot cannot press harder);
- simulated points on the robot's own model: the optimum held (λ = 1 − EDGE_MARGIN on a friction
  edge, :meth:`RobotLeg.held_torques`) under legval's contact settings and under the file's own
  (``shipped``), with the rigid prediction beside each;
- the simulation's stick/slip threshold λ on the path past the optimum at one position per
  direction, under both settings.

Outputs in ``--out``: ``robot_leg.json`` (everything, with provenance: the file's SHA-256, the
parameters, versions, git revision), ``traction_curves.csv``, ``simulated.csv``, ``thresholds.csv``,
``robot_leg.png``/``.svg``; ``--video PATH`` adds an MP4 of the hold and the slip just past it.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from legval.experiments.common.provenance import provenance, to_jsonable, write_csv, write_json
from legval.experiments.common.rows import Status, row_dict
from legval.experiments.common.tables import TABLES_KEY, CellFormat, SummaryTable, col, text
from legval.experiments.common.tables import as_json as tables_json
from legval.experiments.common.targets import (
    CAPTIONS_KEY,
    HEADLINE_KEY,
    Target,
    Verdict,
    as_json,
    number,
    target,
)
from legval.models import model_path
from legval.sim.robot_leg import CONTACTS, RobotLeg, RobotLegThreshold
from legval.sim.static import EDGE_MARGIN
from legval.theory import validate
from legval.theory.errors import InvalidParameterError, ModelError, SimulationDivergedError

#: the model of ``legval robot-leg`` without PATH (models/) and its foot
BUILTIN = "quadruped_leg.xml"
BUILTIN_FOOT = "FR"
#: the most positions of the F*(x) curve and of the simulated points
MAX_POINTS = 100_000
MAX_SIM_POINTS = 200
#: the agreement targets of the holds under legval's contact settings: |F/F* − 1| (the project's
#: 1e-4, as ``legval friction``) and the bracket the simulated stick/slip threshold λ must lie in
#: (the bisection resolves it to 1e-4; rigid statics: 1)
TARGETS = {"rel_err_F": 1e-4, "threshold_lambda": (0.998, 1.002)}
#: the engines of ``--engine``: MuJoCo alone, or MuJoCo and Drake (the optional extra legval[drake])
ENGINES = ("mujoco", "drake")


@dataclass(frozen=True)
class TractionRow:
    """One point of F*(x): direction ±1, cap "none" or "weight" (N ≤ m g). SI units, MJCF signs."""

    x_m: float
    direction: int
    cap: str
    F_N: float
    N_N: float
    N_min_N: float
    N_max_N: float
    N_unique: bool
    hip_torque_Nm: float
    knee_torque_Nm: float
    q_hip_rad: float
    q_knee_rad: float
    regime: str
    feasible: bool


@dataclass(frozen=True)
class SimRow:
    """One hold of the optimum in MuJoCo (see :meth:`RobotLeg.simulate`)."""

    x_m: float
    direction: int
    contact: str
    status: Status
    sticks: bool
    F_star_N: float
    lam: float
    F_N: float
    N_N: float
    F_rigid_N: float
    N_rigid_N: float
    F_rel_err: float
    slip_m: float
    slip_speed_m_s: float
    penetration_m: float
    hip_torque_Nm: float
    knee_torque_Nm: float
    error: str


_NAN = math.nan


def traction_rows(leg: RobotLeg, xs: np.ndarray, mu: float, delta: float, h: float | None,
                  n_max: float) -> list[TractionRow]:
    """F*(x) on ``xs`` in both directions, without and with the cap N ≤ ``n_max``."""
    rows = []
    for s in (1, -1):
        for cap, nm in (("none", None), ("weight", n_max)):
            o = leg.max_friction(xs, mu=mu, delta=delta, h=h, direction=s, n_max=nm, errors="report")
            for i, x in enumerate(xs):
                rows.append(TractionRow(
                    x_m=float(x), direction=s, cap=cap, F_N=float(o.F[i]), N_N=float(o.N[i]),
                    N_min_N=float(o.N_min[i]), N_max_N=float(o.N_max[i]), N_unique=bool(o.N_unique[i]),
                    hip_torque_Nm=float(o.hip_torque[i]), knee_torque_Nm=float(o.knee_torque[i]),
                    q_hip_rad=float(o.q_hip[i]), q_knee_rad=float(o.q_knee[i]), regime=o.regime[i].name,
                    feasible=bool(o.feasible[i])))
    return rows


def _sim_row(leg: RobotLeg, x: float, s: int, contact: str, mu: float, delta: float,
             h: float | None, simulate: Callable[[], Any] | None = None) -> SimRow:
    """One held optimum: MuJoCo's :meth:`RobotLeg.simulate` with ``contact``, or ``simulate()`` (a run
    with the same attributes, e.g. Drake's) labelled ``contact``."""
    # a site foot is simulated as a small sphere, against that round foot's own optimum
    F_star = float(leg.as_simulated().max_friction(x, mu=mu, delta=delta, h=h, direction=s).F)
    try:
        r = simulate() if simulate is not None else leg.simulate(x, mu=mu, delta=delta, h=h, contact=contact,
                                                                 direction=s)
    except (SimulationDivergedError, ModelError) as exc:
        status = Status.DIVERGED if isinstance(exc, SimulationDivergedError) else Status.FAILED
        return SimRow(x_m=x, direction=s, contact=contact, status=status, sticks=False, F_star_N=F_star,
                      lam=_NAN, F_N=_NAN, N_N=_NAN, F_rigid_N=_NAN, N_rigid_N=_NAN, F_rel_err=_NAN,
                      slip_m=_NAN, slip_speed_m_s=_NAN, penetration_m=_NAN, hip_torque_Nm=_NAN,
                      knee_torque_Nm=_NAN, error=str(exc))
    return SimRow(x_m=x, direction=s, contact=contact, status=Status.OK, sticks=r.sticks, F_star_N=F_star,
                  lam=r.lam, F_N=r.F, N_N=r.N, F_rigid_N=r.F_rigid, N_rigid_N=r.N_rigid,
                  F_rel_err=r.F / F_star - 1, slip_m=r.slip_m, slip_speed_m_s=r.slip_speed,
                  penetration_m=r.penetration, hip_torque_Nm=r.hip_torque, knee_torque_Nm=r.knee_torque,
                  error="")


#: the Drake settings of ``--engine drake`` (legval.sim.drake.CONTACTS), each labelled "drake-NAME"
DRAKE_CONTACTS = ("default", "tamsi", "sap", "hydroelastic")


def drake_rows(leg: RobotLeg, positions: dict[int, list[float]], mu: float, delta: float, h: float | None,
               thresholds: bool) -> dict[str, Any]:
    """Drake's holds (:func:`legval.sim.drake.simulate_robot_leg` under :meth:`RobotLeg.held_torques`) at
    the positions of each direction, and its thresholds (:func:`legval.sim.drake.robot_leg_threshold`)
    at the middle one, per preset of :data:`DRAKE_CONTACTS`. A file Drake's parser does not read as
    MuJoCo does gives no rows and its reason (``unreadable``)."""
    from legval.sim import drake

    first = next((xs[0] for xs in positions.values() if xs), None)
    out: dict[str, Any] = {"simulated": [], "thresholds": [], "unreadable": "", "warnings": [],
                           "unavailable": {}, "version": drake.drake_version()}
    if first is None:
        return out
    try:
        direction = next(s for s, xs in positions.items() if xs)
        plant = drake.robot_leg_plant(leg, first, mu, delta, h, direction=direction)
    except drake.DrakeModelError as exc:
        out["unreadable"] = str(exc)
        return out
    out["warnings"] = list(plant.warnings)
    # a preset the installed Drake cannot run (a removed contact approximation) is named, not run
    out["unavailable"] = {p: why for p in DRAKE_CONTACTS
                          if (why := drake.unsupported(drake.CONTACTS[p])) is not None}
    for s, xs in positions.items():
        for preset in (p for p in DRAKE_CONTACTS if p not in out["unavailable"]):
            label = f"drake-{preset}"

            def held(x: float = 0.0, preset: str = preset, s: int = s) -> Any:
                tau = leg.held_torques(x, mu, delta, h, s)
                return drake.simulate_robot_leg(leg, x, *tau, mu, delta, h, preset, direction=s,
                                                with_provenance=False)

            out["simulated"] += [_sim_row(leg, x, s, label, mu, delta, h, lambda x=x, f=held: f(x))
                                 for x in xs]
            if thresholds and xs:
                mid = xs[len(xs) // 2]
                th = drake.robot_leg_threshold(leg, mid, mu, delta, h, preset, direction=s)
                out["thresholds"].append(th)
    return out


def drake_table(result: dict[str, Any]) -> list[dict[str, Any]]:
    """Per Drake preset: held at λ = 1 − margin (:meth:`RobotLeg.held_torques`), the worst |F/F* − 1|
    there, the threshold brackets, the worst |F_sustained/F* − 1|, the mean time per run (s); MuJoCo's
    settings beside them from the same positions."""
    rows = []
    d = result.get("drake") or {}
    labels = list(CONTACTS) + [f"drake-{c}" for c in DRAKE_CONTACTS]
    for label in labels:
        sims = [r for r in result["simulated"] + d.get("simulated", []) if r.contact == label]
        if not sims:
            continue
        ok = [r for r in sims if r.status is Status.OK]
        ths = [t for t in result["thresholds"] if t.contact == label] + \
              [t for t in d.get("thresholds", []) if f"drake-{t.contact}" == label]
        ratios = [abs(t.ratio - 1) for t in ths if hasattr(t, "ratio") and math.isfinite(t.ratio)]
        walls = [t.wall_s for t in ths if hasattr(t, "wall_s") and math.isfinite(t.wall_s)]
        rows.append({"settings": label, "held": f"{sum(r.sticks for r in ok)}/{len(sims)}",
                     "max_abs_F_rel_err": max((abs(r.F_rel_err) for r in ok if r.sticks), default=_NAN),
                     "thresholds": "; ".join(f"{'fwd' if t.direction == 1 else 'back'} x={t.x:.4g}: "
                                             f"[{t.lam_stick:.7g}, {t.lam_slip:.7g}]" for t in ths),
                     "max_abs_F_sustained_rel_err": max(ratios, default=_NAN),
                     "s_per_run": statistics.fmean(walls) if walls else _NAN})
    return rows


def feasible_positions(leg: RobotLeg, x_range: tuple[float, float] | None, points: int, mu: float,
                       delta: float, h: float | None) -> np.ndarray:
    """``points`` positions over ``x_range`` (default: the span of x where some direction has a
    feasible optimum, on a 2001-point grid over ±(l1 + l2))."""
    if x_range is None:
        reach = leg.l1 + leg.l2
        grid = np.linspace(-reach, reach, 2001)
        ok = np.zeros(grid.shape, bool)
        for s in (1, -1):
            ok |= leg.max_friction(grid, mu=mu, delta=delta, h=h, direction=s, errors="report").feasible
        if not ok.any():
            raise ModelError(f"no contact position within ±(l1 + l2) = ±{reach:.4g} m has a feasible optimum "
                             f"at h = {leg.hip_height if h is None else h:.4g} m (joint ranges hip "
                             f"{leg.hip_range}, knee {leg.knee_range}): pass --h or --pose")
        x_range = (float(grid[ok].min()), float(grid[ok].max()))
    return np.linspace(x_range[0], x_range[1], points)


def _sim_positions(xs: np.ndarray, feasible: np.ndarray, n: int) -> list[float]:
    """``n`` feasible positions spread over the feasible ones (evenly by index, ends inset)."""
    cand = xs[feasible]
    if n == 0 or cand.size == 0:
        return []
    idx = np.unique(np.round(np.linspace(0.1, 0.9, n) * (cand.size - 1)).astype(int)) if n > 1 else \
        np.array([cand.size // 2])
    return [float(cand[i]) for i in idx]


@validate.self_checked(path=validate.FilePath(BUILTIN), foot=validate.Text(BUILTIN_FOOT),
                       hip=validate.Optional(validate.Text()), knee=validate.Optional(validate.Text()),
                       mu=validate.Real(0.6), delta=validate.Real(0.0),
                       h=validate.Optional(validate.Real(unit="m")),
                       points=validate.Count(201, lo=2, hi=MAX_POINTS, what="--points"),
                       sim_points=validate.Count(5, lo=0, hi=MAX_SIM_POINTS, what="--sim-points"),
                       thresholds=validate.Flag(), engine=validate.Choice(*ENGINES))
def run(path: str | Path, foot: str, pose: str | dict[str, float] | None = None, *, hip: str | None = None,
        knee: str | None = None, mu: float = 0.6, delta: float = 0.0, h: float | None = None,
        x_range: tuple[float, float] | None = None, points: int = 201, sim_points: int = 5,
        thresholds: bool = True, engine: str = "mujoco") -> dict[str, Any]:
    """Bind the leg and compute everything ``legval robot-leg`` writes (see the module docstring).

    Raises:
        InvalidParameterError, ModelError: from the binding and :meth:`RobotLeg.max_friction`
        (checked before any simulation).
    """
    t0 = time.perf_counter()
    leg = RobotLeg.from_mjcf(path, foot=foot, pose=pose, hip=hip, knee=knee)
    leg.max_friction(0.0, mu=mu, delta=delta, h=h, errors="report")  # the arguments, checked once
    if x_range is not None:
        if not (isinstance(x_range, tuple | list) and len(x_range) == 2):
            raise InvalidParameterError(f"--x-range must be two positions (low, high) in m; got "
                                        f"{validate.typed(x_range)}")
        lo = validate.real("--x-range low end", x_range[0], unit="m")
        hi = validate.real("--x-range high end", x_range[1], lo=lo, lo_open=True, unit="m")
        x_range = (lo, hi)
    n_max = leg.mass * leg.binding.gravity
    xs = feasible_positions(leg, x_range, points, mu, delta, h)
    curve = traction_rows(leg, xs, mu, delta, h, n_max)
    sims: list[SimRow] = []
    ths: list[RobotLegThreshold] = []
    positions: dict[int, list[float]] = {}
    for s in (1, -1):
        feas = np.array([r.feasible for r in curve if r.direction == s and r.cap == "none"])
        xs_sim = _sim_positions(xs, feas, sim_points)
        positions[s] = xs_sim
        for contact in CONTACTS:
            sims += [_sim_row(leg, x, s, contact, mu, delta, h) for x in xs_sim]
        if thresholds and xs_sim:
            mid = xs_sim[len(xs_sim) // 2]
            ths += [leg.threshold(mid, mu=mu, delta=delta, h=h, contact=c, direction=s) for c in CONTACTS]
    d = drake_rows(leg, positions, mu, delta, h, thresholds) if engine == "drake" else None
    return {"leg": leg, "curve": curve, "simulated": sims, "thresholds": ths, "n_max": n_max, "drake": d,
            "case": {"path": str(Path(path).resolve()), "foot": foot, "pose": pose, "mu": mu, "delta": delta,
                     "h": leg.hip_height if h is None else h, "x_range": (float(xs[0]), float(xs[-1])),
                     "points": points, "sim_points": sim_points, "edge_margin": EDGE_MARGIN,
                     "simulated_foot_radius_m": leg.as_simulated().foot_radius, "engine": engine},
            "wall_time_s": time.perf_counter() - t0}


def drake_threshold_fields() -> list[str]:
    """The columns of drake_thresholds.csv (:class:`legval.sim.drake.DrakeRobotLegThreshold`)."""
    from legval.sim.drake import DrakeRobotLegThreshold

    return list(DrakeRobotLegThreshold.__dataclass_fields__)


def leg_summary(leg: RobotLeg) -> dict[str, Any]:
    """The binding's attributes (the contract's names)."""
    names = ("hip_joint", "knee_joint", "l1", "l2", "m1", "m2", "com1", "com2", "foot_radius", "hip_range",
             "knee_range", "hip_torque", "knee_torque", "hip_height", "mass")
    return {n: getattr(leg, n) for n in names}


def summarize(result: dict[str, Any]) -> dict[str, Any]:
    """Headline numbers: F* at x = 0 and the largest F* per direction (with and without the cap),
    the simulated holds per contact setting, the thresholds."""
    out: dict[str, Any] = {}
    for s, word in ((1, "forward"), (-1, "backward")):
        for cap in ("none", "weight"):
            rows = [r for r in result["curve"] if r.direction == s and r.cap == cap and r.feasible]
            key = f"{word}{'' if cap == 'none' else '_weight_limited'}"
            if not rows:
                out[f"{key}_max_F_N"] = _NAN
                continue
            best = max(rows, key=lambda r: s * r.F_N)
            out[f"{key}_max_F_N"] = best.F_N
            out[f"{key}_max_F_at_x_m"] = best.x_m
    for contact in CONTACTS:
        rs = [r for r in result["simulated"] if r.contact == contact]
        ok = [r for r in rs if r.status is Status.OK]
        out[f"{contact}_held"] = f"{sum(r.sticks for r in ok)}/{len(rs)}"
        out[f"{contact}_max_abs_F_rel_err"] = max((abs(r.F_rel_err) for r in ok), default=_NAN)
        out[f"{contact}_max_slip_speed_m_s"] = max((r.slip_speed_m_s for r in ok), default=_NAN)
    for t in result["thresholds"]:
        word = "forward" if t.direction == 1 else "backward"
        out[f"{t.contact}_{word}_threshold_lambda"] = [t.lam_stick, t.lam_slip]
    d = result.get("drake")
    if d is not None:
        if d["unreadable"]:
            out["drake_unreadable"] = d["unreadable"]
        for row in drake_table(result):
            if row["settings"].startswith("drake-"):
                out[f"{row['settings']}_held"] = row["held"]
                out[f"{row['settings']}_max_abs_F_sustained_rel_err"] = row["max_abs_F_sustained_rel_err"]
        for t in d["thresholds"]:
            word = "forward" if t.direction == 1 else "backward"
            out[f"drake-{t.contact}_{word}_threshold_lambda"] = [t.lam_stick, t.lam_slip]
    out["weight_limit_N"] = result["n_max"]
    out.update(verdicts(result))
    return out


def verdicts(result: dict[str, Any]) -> dict[str, Any]:
    """The experiment's verdicts on legval's contact settings against :data:`TARGETS` (the report's
    headline shows these): every simulated optimum held with |F/F* − 1| ≤ the target, and every
    bisected threshold bracket inside the target's. The file's own settings are a finding, counted
    but not judged."""
    lo, hi = TARGETS["threshold_lambda"]
    out: dict[str, Any] = {"targets": TARGETS}
    for contact in CONTACTS:
        rs = [r for r in result["simulated"] if r.contact == contact]
        out[f"{contact}_runs"] = len(rs)
        out[f"{contact}_held_count"] = sum(r.status is Status.OK and r.sticks for r in rs)
    rs = [r for r in result["simulated"] if r.contact == "legval"]
    # None (JSON null): nothing was run (--sim-points 0, --no-threshold), so nothing to judge
    out["legval_holds_F_star"] = all(sim_verdict(r) is Verdict.PASSED for r in rs) if rs else None
    ths = [t for t in result["thresholds"] if t.contact == "legval"]
    out["legval_thresholds"] = len(ths)
    # np.min/np.max: an undetermined bracket (NaN) shows as NaN
    lams = (np.array([[t.lam_stick, t.lam_slip] for t in ths]) if ths else np.full((1, 2), _NAN))
    out["legval_threshold_lambda_range"] = [float(np.min(lams[:, 0])), float(np.max(lams[:, 1]))]
    out["legval_threshold_within_target"] = all(
        threshold_verdict(t) is Verdict.PASSED for t in ths) if ths else None
    return out


def sim_verdict(r: SimRow) -> Verdict:
    """A hold under legval's settings: held with |F/F* − 1| ≤ the target. The file's own settings and
    Drake's are findings, not judged."""
    if r.contact != "legval":
        return Verdict.NOT_JUDGED
    return Verdict.of(r.status is Status.OK and r.sticks and abs(r.F_rel_err) <= TARGETS["rel_err_F"])


def threshold_verdict(t: Any) -> Verdict:
    """A threshold under legval's settings: the optimum held and the bracket inside the target's."""
    if t.contact != "legval":
        return Verdict.NOT_JUDGED
    lo, hi = TARGETS["threshold_lambda"]
    return Verdict.of(bool(t.held_sticks) and lo <= t.lam_stick <= 1.0 <= t.lam_slip <= hi)


def robot_name(case: dict[str, Any]) -> str | None:
    """What the captions call a robot's leg other than legval's quadruped: "the leg in FILE (foot
    NAME)" for the run's ``case``; None for legval's own model (its captions describe it)."""
    path, foot = Path(str(case.get("path", ""))), str(case.get("foot", ""))
    if path.name == BUILTIN and path.resolve() == Path(model_path(BUILTIN)).resolve():
        return None
    return f"the leg in {path.name} (foot {foot})"


def captions(summary: dict[str, Any], case: dict[str, Any]) -> dict[str, str]:
    """The captions of the figure and the video (the report page shows them), naming the run's robot."""
    from legval.experiments.common.tables import num

    s, name = summary, robot_name(case)
    leg = name or ("legval's quadruped leg read from its own MJCF (round foot, off-axis mass centres, the "
                   "knee's asymmetric limit)")
    figure = (f"The traction limit F*(x) of {leg}{' read from its own MJCF' if name else ''}, forward and "
              f"backward, with the weight-limited line N ≤ m g = {num(s.get('weight_limit_N'), 4)} N; "
              f"circles: held in MuJoCo on the robot's own model (legval's contact settings "
              f"{s.get('legval_held', '—')}, the file's own {s.get('shipped_held', '—')}), crosses: crept or "
              "slipped.")
    who = (f"{name[0].upper()}{name[1:]}, its own MJCF with the trunk held level: the leg" if name else
           "legval's quadruped, its own MJCF with the trunk held level: the front right leg")
    video = (f"{who} pushes at its traction limit F* (arrow inside the friction cone) and the foot holds; "
             "then the torques are pushed 3 % past the limit and the foot slips (slow motion, speed written "
             "on each frame).")
    return {"robot_leg.png": figure, "video.mp4": video}


def summary_tables(case: dict[str, Any]) -> list[SummaryTable]:
    """The summary tables of the report page: simulated.csv and thresholds.csv, one line a row."""
    name = robot_name(case)
    yes = CellFormat.YES_NO
    simulated = (
        col("x (m)", "x_m"), text("direction", "direction"), text("contact", "contact"),
        text("held", "sticks", yes), col("F* (N)", "F_star_N"), col("λ = F/(μN)", "lam", digits=11),
        col("F sim (N)", "F_N"), col("|F/F* − 1|", "F_rel_err", digits=3),
        col("slip speed (m/s)", "slip_speed_m_s", digits=3), text("status", "status"))
    thresholds = (
        col("x (m)", "x"), text("direction", "direction"), text("contact", "contact"),
        text("regime", "regime"), col("F* (N)", "F_star"), col("λ at the optimum", "lam_optimum", digits=6),
        col("λ_stick", "lam_stick", digits=7), col("λ_slip", "lam_slip", digits=7),
        text("optimum held", "held_sticks", yes), col("runs", "runs"))
    who = f"{name[0].upper()}{name[1:]}" if name else "legval's quadruped (models/quadruped_leg.xml, foot FR)"
    whose = f"The stick/slip threshold of {name}" if name else "The quadruped's stick/slip threshold"
    return [
        SummaryTable("simulated.csv", f"{who}: the "
                     "traction limit held on the robot's own model, under legval's contact settings and the "
                     "file's own (shipped: a finding about the file, marked as a baseline); on a friction "
                     "edge λ = 1 − 1e-10", simulated),
        SummaryTable("thresholds.csv", f"{whose}, bisected on the line of "
                     "torques past the optimum: λ_stick still held, λ_slip not (rigid statics: 1; "
                     "undetermined, —, where the foot creeps at every load)", thresholds),
    ]


def headline(summary: dict[str, Any], case: dict[str, Any]) -> list[Target]:
    """The key figures of the robot's own MJCF under legval's contact settings, as
    :func:`verdicts` judged them; keys into robot_leg.json."""
    t, s = TARGETS, summary
    margin = number(case.get("edge_margin"))
    at = f" (friction edges at λ = 1 − {margin:.0e})" if math.isfinite(margin) else ""
    lo, hi = t["threshold_lambda"]
    ran = bool(s["legval_runs"])  # a run with no simulation (--sim-points 0) judges nothing
    out = [target(f"feet held at F* on the robot's own MJCF{at}", "summary.legval_held_count", "all",
                  s["legval_holds_F_star"], count=int(s["legval_runs"])),
           target("worst |F/F* − 1| there", "summary.legval_max_abs_F_rel_err", f"≤ {t['rel_err_F']:g}",
                  number(s["legval_max_abs_F_rel_err"]) <= t["rel_err_F"] if ran else None)]
    if s.get("legval_thresholds"):
        keys = ("summary.legval_threshold_lambda_range.0", "summary.legval_threshold_lambda_range.1")
        out.append(target("stick/slip threshold λ there (rigid: 1)", keys, f"within [{lo:g}, {hi:g}]",
                          s["legval_threshold_within_target"], digits=7))
    return out


def _figure(result: dict[str, Any], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from legval.experiments.common.figstyle import readable, save

    leg: RobotLeg = result["leg"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, s, word in ((axes[0], 1, "forward (+x)"), (axes[1], -1, "backward (-x)")):
        for cap, style, label in (("none", "k-", "F*(x), hip held"),
                                  ("weight", "C0--", "N <= m g (weight-limited)")):
            rows = [r for r in result["curve"] if r.direction == s and r.cap == cap]
            ax.plot([r.x_m for r in rows], [s * r.F_N if r.feasible else np.nan for r in rows], style, lw=1.2,
                    label=label)
        for contact, mark, color in (("legval", "o", "C2"), ("shipped", "s", "C3")):
            pts = [r for r in result["simulated"] if r.direction == s and r.contact == contact
                   and r.status is Status.OK]
            held = [r for r in pts if r.sticks]
            slid = [r for r in pts if not r.sticks]
            if held:
                ax.plot([r.x_m for r in held], [s * r.F_N for r in held], mark, color=color, ms=6, mfc="none",
                        label=f"MuJoCo, {contact} contact: held")
            if slid:  # at the rigid F of the torques applied
                ax.plot([r.x_m for r in slid], [s * r.F_rigid_N for r in slid], "x", color=color, ms=7,
                        label=f"MuJoCo, {contact} contact: crept or slipped")
        ax.set_title(f"traction {word}")
        ax.set_xlabel("contact point x from the hip axis (m)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("|F| (N)")
    handles = {lab: h for ax in axes for h, lab in zip(*ax.get_legend_handles_labels(), strict=True)}
    axes[1].legend(handles.values(), handles.keys(), fontsize=8, loc="best")
    case = result["case"]
    fig.suptitle(f"{Path(case['path']).name}, foot {case['foot']!r}: {leg.hip_joint} + {leg.knee_joint}, "
                 f"mu = {case['mu']}, delta = {case['delta']} rad, h = {case['h']:.4g} m")
    readable(fig)
    fig.tight_layout()
    paths = [out / "robot_leg.png", out / "robot_leg.svg"]
    for p in paths:
        save(fig, p)
    plt.close(fig)
    return paths


def parse_pose(text: str | None) -> str | dict[str, float] | None:
    """``--pose``: a keyframe name, or ``JOINT=ANGLE[,JOINT=ANGLE...]`` (rad)."""
    if text is None or "=" not in text:
        return text
    pose: dict[str, float] = {}
    for item in text.split(","):
        name, sep, value = item.partition("=")
        try:
            pose[name.strip()] = float(value)
        except ValueError:
            raise InvalidParameterError(f"--pose must be a keyframe name or JOINT=ANGLE[,JOINT=ANGLE...] "
                                        f"(rad); got {item!r} in {text!r}") from None
        if not sep or not name.strip():
            raise InvalidParameterError(f"--pose: {item!r} names no joint")
    return pose


def parse_range(text: str | None) -> tuple[float, float] | None:
    """``--x-range LO,HI`` (m)."""
    if text is None:
        return None
    parts = text.split(",")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise InvalidParameterError(f"--x-range must be LO,HI in metres, e.g. -0.1,0.1; "
                                    f"got {text!r}") from None
    return lo, hi


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval robot-leg``."""
    from legval.experiments.common.options import count, positive_real, real

    parser.add_argument("path", metavar="PATH", nargs="?", default=None,
                        help=f"the robot's MJCF file (default: legval's own {BUILTIN})")
    parser.add_argument("--foot", default=None,
                        help=f"a geom, site or body name of the foot, required with PATH (default: "
                             f"{BUILTIN_FOOT} on {BUILTIN})")
    parser.add_argument("--pose", default=None, metavar="KEY|JOINT=ANGLE,...",
                        help="reference pose: a keyframe name or joint angles (rad) (default: the first "
                             "keyframe, else qpos0)")
    parser.add_argument("--hip", default=None, help="hip-pitch joint (default: found from the foot up)")
    parser.add_argument("--knee", default=None, help="knee joint (default: the first hinge above the foot)")
    parser.add_argument("--mu", type=positive_real, default=0.6,
                        help="friction coefficient μ (dimensionless) (default: %(default)s)")
    parser.add_argument("--delta", type=real, default=0.0,
                        help="plane inclination δ (rad) (default: %(default)s)")
    parser.add_argument("--h", type=positive_real, default=None,
                        help="hip height h (m) (default: at the reference pose)")
    parser.add_argument("--x-range", default=None, metavar="LO,HI",
                        help="contact positions along the trunk's x, m; write --x-range=-0.1,0.1 "
                             "when LO < 0 (default: where an optimum is feasible)")
    parser.add_argument("--points", type=count(2, MAX_POINTS), default=201,
                        help="positions of the F*(x) curve (default: %(default)s)")
    parser.add_argument("--sim-points", type=count(0, MAX_SIM_POINTS), default=5,
                        help="simulated positions per direction and contact setting (default: %(default)s)")
    parser.add_argument("--no-threshold", action="store_true", help="skip the stick/slip threshold bisection")
    parser.add_argument("--engine", choices=ENGINES, default="mujoco",
                        help="drake: Drake's rows beside MuJoCo's, on the robot's own MJCF read by Drake's "
                             f"parser, settings {', '.join(DRAKE_CONTACTS)} (drake.csv, drake_simulated.csv, "
                             "drake_thresholds.csv; needs pip install 'legval[drake]') "
                             "(default: %(default)s)")
    from legval.sim.render import add_video_argument  # --video PATH (legval.experiments.leg.robot_video)

    add_video_argument(parser)


def resolve_model(path: str | None, foot: str | None) -> tuple[Path, str]:
    """(file, foot) of the command line: PATH and --foot, or legval's quadruped and its FR foot."""
    if path is None:
        return Path(model_path(BUILTIN)), BUILTIN_FOOT if foot is None else foot
    if foot is None:
        raise InvalidParameterError(f"--foot is required with PATH {path!r}: the name of the foot's geom, "
                                    f"site or body in that file")
    return Path(path), foot


def run_cli(args: argparse.Namespace) -> int:
    """``legval robot-leg``: run, write robot_leg.json, the CSVs and the figure."""
    path, foot = resolve_model(args.path, args.foot)
    engine = getattr(args, "engine", "mujoco")
    if engine == "drake":
        from legval.sim import drake

        drake.drake_version()  # a typed error without the extra, before any work
    result = run(path, foot, parse_pose(args.pose), hip=args.hip, knee=args.knee, mu=args.mu,
                 delta=args.delta, h=args.h, x_range=parse_range(args.x_range), points=args.points,
                 sim_points=args.sim_points, thresholds=not args.no_threshold, engine=engine)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sha = hashlib.sha256(path.read_bytes()).hexdigest()
    prov = provenance(result["case"], mjcf_sha256=sha)
    summary = summarize(result)
    curve = [row_dict(r) for r in result["curve"]]
    sims = [row_dict(r) | {"verdict": sim_verdict(r).value} for r in result["simulated"]]
    ths = [{k: v for k, v in row_dict(t).items() if k != "held"} | {"verdict": threshold_verdict(t).value}
           for t in result["thresholds"]]
    write_csv(out / "traction_curves.csv", curve, list(curve[0]), prov, "robot_leg.json")
    sim_fields = [*SimRow.__dataclass_fields__, "verdict"]
    write_csv(out / "simulated.csv", sims, sim_fields, prov, "robot_leg.json")
    th_fields = [*(f for f in RobotLegThreshold.__dataclass_fields__ if f != "held"), "verdict"]
    write_csv(out / "thresholds.csv", ths, th_fields, prov, "robot_leg.json")
    figs = _figure(result, out)
    files = ["traction_curves.csv", "simulated.csv", "thresholds.csv"]
    d = result.get("drake")
    if d is not None:
        prov["versions"]["drake"] = d["version"]
        d_sims = [row_dict(r) | {"verdict": sim_verdict(r).value} for r in d["simulated"]]
        d_ths = [{k: v for k, v in row_dict(t).items() if k != "held"} for t in d["thresholds"]]
        table = drake_table(result)
        columns = ["settings", "held", "max_abs_F_rel_err", "thresholds", "max_abs_F_sustained_rel_err",
                   "s_per_run"]
        write_csv(out / "drake.csv", table, columns, prov, "robot_leg.json")
        write_csv(out / "drake_simulated.csv", d_sims, sim_fields, prov, "robot_leg.json")
        d_fields = [f for f in drake_threshold_fields() if f != "held"]
        write_csv(out / "drake_thresholds.csv", d_ths, d_fields, prov, "robot_leg.json")
        files += ["drake.csv", "drake_simulated.csv", "drake_thresholds.csv"]
        d_payload = {"table": table, "simulated": d_sims, "thresholds": d_ths, "unreadable": d["unreadable"],
                     "parser_warnings": d["warnings"], "unavailable_settings": d["unavailable"]}
    payload = {"summary": summary, "leg": leg_summary(result["leg"]), "case": result["case"],
               "simulated": sims, "thresholds": ths, "traction": curve, "provenance": prov,
               "files": files + [p.name for p in figs],
               HEADLINE_KEY: as_json(headline(summary, result["case"])),
               CAPTIONS_KEY: captions(summary, result["case"]),
               TABLES_KEY: tables_json(summary_tables(result["case"])), "wall_time_s": result["wall_time_s"]}
    if d is not None:
        payload["drake"] = d_payload
    write_json(out / "robot_leg.json", payload)
    if args.json:
        import json

        print(json.dumps(to_jsonable({"summary": summary, "leg": leg_summary(result["leg"])}), indent=2))
    else:
        leg = result["leg"]
        print(repr(leg))
        for key, value in to_jsonable(summary).items():
            print(f"{key}: {value}")
        print(f"wrote robot_leg.json, {', '.join(files)}, robot_leg.png/svg to {out} "
              f"({result['wall_time_s']:.1f} s)")
    if getattr(args, "video", None):
        from legval.experiments.common.video import write_from_args
        from legval.experiments.leg.robot_video import robot_leg_video

        x = video_position(result)
        write_from_args(lambda path, **kw: robot_leg_video(path, result["leg"], x, mu=args.mu,
                                                           delta=args.delta, h=args.h, **kw), args)
    return 0


def video_position(result: dict[str, Any]) -> float:
    """The video's contact position: the feasible forward optimum nearest x = 0."""
    rows = [r for r in result["curve"] if r.direction == 1 and r.cap == "none" and r.feasible]
    if not rows:
        raise ModelError("--video: no feasible forward optimum in --x-range")
    return min(rows, key=lambda r: abs(r.x_m)).x_m
