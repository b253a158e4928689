"""The two-link leg in MuJoCo against the analytic optimum F* of Bolotnik & Kumakshev (1997).

``legval friction`` checks, for the parameter sets of Figs. 2–6 and for heavy rods on inclined
planes, at ≥ 15 foot positions per curve across (−x*, x*) and both knee bends γ:

- agreement: the simulated F, N under the optimal torques against F*, N* (2.19)–(2.21): M1*, M2* at
  a box vertex, and on a friction edge the optimum moved :data:`~legval.sim.static.EDGE_MARGIN`
  inside the cone (λ = 1 − 1e-10): F = μN exactly is a limiting equilibrium, unstable against slip,
  which an engine holds or not by its round-off (:func:`legval.sim.static.held_optimum`);
- maximality: the torques pushed past the optimum along the active constraint, the sim's
  stick/slip threshold bisected and the largest F it sustains compared with F*;

with the chosen contact settings and with MuJoCo's defaults side by side (CSV, JSON, PNG, SVG).

The simulation itself is :func:`legval.sim.static.simulate_static`; the threshold search is
:func:`legval.sim.static.find_threshold`.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from legval.experiments.common.progress import parallel_map
from legval.experiments.common.provenance import provenance, to_jsonable, write_csv, write_json
from legval.experiments.common.rows import Status, row_dict
from legval.experiments.common.tables import TABLES_KEY, SummaryTable, col, text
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
from legval.experiments.leg.cases import admissible_l2, leg
from legval.models.contact import ContactSettings
from legval.models.leg import resolve_settings
from legval.sim.static import (
    EDGE_MARGIN,
    GROWTH_LAMBDA,
    GROWTH_WINDOW,
    SlipGrowth,
    StaticResult,
    Threshold,
    find_threshold,
    held_optimum,
    quiet_mujoco_warnings,
    simulate_static,
    slip_growth,
)
from legval.theory import validate
from legval.theory.errors import InvalidParameterError, ModelError, SimulationDivergedError
from legval.theory.static_force import LegParams, Regime, max_friction

# --------------------------------------------------------------------------------------------
# The sweep of `legval friction`
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Curve:
    """One F*(x) curve: a parameter set and a knee bend."""

    label: str
    params: LegParams
    gamma: int


#: most foot positions per curve (each is a MuJoCo run of ~0.1 s; the default is 15)
MAX_POINTS = 10_000
#: (h, μ) panels used for Figs. 3–6 (the paper does not print its grid): μh < x* and μh ≥ x*
FIG36_PANELS: tuple[tuple[float, float], ...] = ((0.2, 0.2), (0.24, 0.5), (0.28, 1.0))
#: the agreement targets: |F/F* − 1| and |N/N* − 1| under the optimal torques, and how far the
#: sim's stick/slip threshold λ (F/(μN) of the rigid statics at which the foot starts to slip) may
#: lie from 1 (the bisection resolves it to 1e-4)
#: the contact settings the targets judge (the others, MuJoCo's defaults, are shown beside them)
JUDGED = "chosen"
TARGETS = {"rel_err_F": 1e-4, "rel_err_N": 1e-4, "threshold_lambda": (0.998, 1.002),
           # the statics alone: F_sim against (1.20) under the simulated torques (measured <= 3e-13;
           # 1e-9 leaves the solver tolerance 1e-12 three decades)
           "rel_err_F_rigid": 1e-9}
#: heavy rods (kg) on inclined planes (rad)
HEAVY = {"m1": 2.0, "m2": 1.5, "deltas": (-0.3, 0.3)}


def curves(full: bool) -> list[Curve]:
    """The curves of the sweep: Fig. 2, Figs. 3–6, heavy rods on δ ≠ 0 (a subset unless ``full``)."""
    out: list[Curve] = []
    fig2_l2 = [0.15 + 0.01 * i for i in range(8)] if full else [0.15, 0.22]
    for gamma in (1, -1):
        out += [Curve(f"Fig2 l2={l2:.2f} g={gamma:+d}", leg(l2, 0.24, 0.2, 8.6), gamma) for l2 in fig2_l2]
    panels = FIG36_PANELS if full else FIG36_PANELS[1:]
    l2s = (0.15, 0.17, 0.19, 0.21) if full else (0.17,)
    for fig, gamma, M2max in ((3, 1, 10.0), (4, 1, 30.0), (5, -1, 10.0), (6, -1, 30.0)):
        for h, mu in panels:
            for l2 in l2s:
                if admissible_l2(l2, h):
                    out.append(Curve(f"Fig{fig} h={h} mu={mu} l2={l2}", leg(l2, h, mu, M2max), gamma))
    for delta in HEAVY["deltas"]:
        for gamma in (1, -1):
            p = leg(0.17, 0.24, 0.5, 10.0, HEAVY["m1"], HEAVY["m2"], delta)
            out.append(Curve(f"heavy delta={delta:+.1f} g={gamma:+d}", p, gamma))
    return out


def foot_positions(params: LegParams, gamma: int, n: int) -> np.ndarray:
    """n feasible foot positions across (−x*, x*), evenly spaced, avoiding |x| ≤ x_* and the
    ends where sin q2 → 0 (m)."""
    xs = params.x_star
    grid = np.linspace(-xs, xs, n + 2)[1:-1]
    ok = max_friction(params, grid, gamma, errors="report").valid
    return grid[ok]


def _threshold_positions(curve: Curve, points: int, n: int) -> list[float]:
    """n of the curve's foot positions, evenly spread, plus its first box-vertex one if any."""
    xs = foot_positions(curve.params, curve.gamma, points)
    picked = list(xs[np.linspace(0, len(xs) - 1, min(n, len(xs))).round().astype(int)]) if len(xs) else []
    regimes = max_friction(curve.params, xs, curve.gamma).regime if len(xs) else []
    vertex = [x for x, r in zip(xs, regimes, strict=True) if r is Regime.BOX_VERTEX and x not in picked]
    return [float(x) for x in picked + vertex[:1]]


_CSV_FIELDS = ("curve", "settings", "x", "gamma", "regime", "l1", "l2", "a1", "b1", "a2", "b2", "m1", "m2",
               "g", "delta", "mu", "h", "M1max", "M2max", "M1", "M2", "lam", "F_rigid", "N_rigid", "F_star",
               "N_star", "F_sim", "N_sim", "rel_err_F", "rel_err_N", "rel_err_F_rigid", "sticks",
               "slip_speed", "penetration", "status", "verdict")
#: contact-settings columns of every CSV row
_SETTINGS_FIELDS = ("cone", "impratio", "solref", "solimp", "noslip_iterations", "timestep", "integrator",
                    "lateral_slide", "foot_radius")


def _settings_columns(name: str) -> dict[str, Any]:
    s = resolve_settings(name)
    return {f: " ".join(map(str, v)) if isinstance(v, tuple) else v
            for f, v in dataclasses.asdict(s).items() if f in _SETTINGS_FIELDS}


@dataclass(frozen=True)
class AgreementRow:
    """One agreement case: the simulated F, N under the optimal torques against F*, N*.

    Attributes:
        curve, settings, x, gamma, regime: the case (``regime``: a :class:`Regime` name).
        params: the leg (written as its own columns l1 … M2max).
        M1, M2: the torques simulated (N·m): :func:`~legval.sim.static.held_optimum`'s, i.e. M1*, M2*
            at a box vertex and the optimum moved EDGE_MARGIN inside the cone on a friction edge.
        lam, F_rigid, N_rigid: the rigid F/(μN) and force (1.20) under M1, M2 (-, N, N).
        F_star, N_star: the optimum of Problem 2.1 (N).
        F_sim, N_sim, rel_err_F, rel_err_N (against F*, N*), rel_err_F_rigid (F_sim/F_rigid − 1), sticks,
            slip_speed, penetration: the simulation (NaN and ``sticks`` False when it did not run to
            the end).
        status: how the simulation ended. message: the error's text when it did not end ``ok``
            (None when it did).
    """

    curve: str
    settings: str
    x: float
    gamma: int
    regime: str
    params: LegParams
    M1: float
    M2: float
    lam: float
    F_rigid: float
    N_rigid: float
    F_star: float
    N_star: float
    F_sim: float
    N_sim: float
    rel_err_F: float
    rel_err_N: float
    rel_err_F_rigid: float
    sticks: bool
    slip_speed: float
    penetration: float
    status: Status
    message: str | None = None

    @property
    def status_text(self) -> str:
        """The ``status`` column: ``"ok"``, or e.g. ``"diverged: <the error's message>"``."""
        return self.status.value if self.message is None else f"{self.status.value}: {self.message}"

    @property
    def verdict(self) -> Verdict:
        """Held at the optimum with |F/F* − 1| ≤ the target; MuJoCo's default settings not judged."""
        if self.settings != JUDGED:
            return Verdict.NOT_JUDGED
        held = self.status is Status.OK and self.sticks
        return Verdict.of(held and abs(self.rel_err_F) <= TARGETS["rel_err_F"])

    def to_dict(self) -> dict[str, Any]:
        """The row as the writers take it: the leg's fields as columns, ``status`` as its text, and
        its :attr:`verdict`."""
        out: dict[str, Any] = {"verdict": self.verdict.value}
        for name, value in row_dict(self).items():
            if name == "params":
                out |= dataclasses.asdict(value)
            elif name == "status":
                out[name] = self.status_text
            elif name != "message":
                out[name] = value
        return out


@dataclass(frozen=True)
class ThresholdRow:
    """One threshold case: the sim's stick/slip threshold bisected at a foot position."""

    curve: str
    settings: str
    threshold: Threshold

    @property
    def verdict(self) -> Verdict:
        """The bisected threshold inside the target bracket; the default settings not judged."""
        if self.settings != JUDGED:
            return Verdict.NOT_JUDGED
        lo, hi = TARGETS["threshold_lambda"]
        return Verdict.of(lo <= self.threshold.lam_stick and self.threshold.lam_slip <= hi)

    def to_dict(self) -> dict[str, Any]:
        """The row as the writers take it: the :class:`Threshold` fields as columns, its :attr:`verdict`."""
        return {"curve": self.curve, "settings": self.settings, **to_jsonable(self.threshold),
                "verdict": self.verdict.value}


@dataclass(frozen=True)
class GrowthRow:
    """One friction-edge threshold case run just outside the cone (λ =
    :data:`~legval.sim.static.GROWTH_LAMBDA`, chosen settings):
    the slip's fitted growth rate beside the linearized theory's
    (:func:`~legval.theory.static_stability.slip_dynamics`).

    ``slipped_as_predicted`` is the verdict: where the theory says the optimum is unstable the foot
    must slip, along −sign F*; the rate error is reported, not judged — MuJoCo's soft contact slows
    the slip, by a share that shrinks as the contact stiffens (docs/contact-model.md).
    """

    curve: str
    x: float
    gamma: int
    regime: str
    mu: float
    rate: float
    predicted: float
    rel_err: float
    direction: int
    predicted_direction: int
    slipped_as_predicted: bool

    @classmethod
    def of(cls, curve: Curve, regime: str, g: SlipGrowth) -> GrowthRow:
        unstable = g.predicted > 0
        if unstable:
            ok = g.direction == g.predicted_direction and math.isfinite(g.rate)
        else:  # the foot sticks again after a slip far below the fit window's upper end
            ok = bool(len(g.slip)) and float(np.max(np.abs(g.slip))) < GROWTH_WINDOW[1]
        return cls(curve=curve.label, x=g.x, gamma=g.gamma, regime=regime, mu=curve.params.mu, rate=g.rate,
                   predicted=g.predicted, rel_err=g.rel_err, direction=g.direction,
                   predicted_direction=g.predicted_direction, slipped_as_predicted=bool(ok))


class StaticRuns:
    """The section's static runs, each made once: the optimum of a threshold case is also an
    agreement row (the threshold positions are agreement positions), and a run with the same
    inputs repeats to the bit, so its result (or its failure) is kept and reused.

    Safe for the section's worker threads: two threads that start the same run at once both run
    it and store equal results.
    """

    def __init__(self) -> None:
        self._done: dict[tuple[Any, ...], StaticResult | Exception] = {}

    def __call__(self, params: LegParams, x: float, gamma: int, M1: float, M2: float,
                 settings: ContactSettings) -> StaticResult:
        """:func:`simulate_static` without provenance (see :data:`legval.sim.static.StaticSimulator`)."""
        key = (params, float(x), int(gamma), float(M1), float(M2), settings)
        if key not in self._done:
            try:
                self._done[key] = simulate_static(params, x, gamma, M1, M2, settings=settings,
                                                  with_provenance=False)
            except (SimulationDivergedError, ModelError) as exc:  # diverged, or no pre-load reaches N*
                self._done[key] = exc.with_traceback(None)  # keeps no frames (models, data) alive
        r = self._done[key]
        if isinstance(r, Exception):
            raise r
        return r


def _agreement_row(curve: Curve, x: float, settings: str, runs: StaticRuns | None = None) -> AgreementRow:
    p = curve.params
    runs = StaticRuns() if runs is None else runs
    held = held_optimum(p, x, curve.gamma)
    opt = held.optimum
    F_star, N_star = float(opt.F), float(opt.N)
    M1, M2 = float(held.M1), float(held.M2)
    case = {"curve": curve.label, "settings": settings, "x": float(x), "gamma": curve.gamma,
            "regime": opt.regime[()].name, "params": p, "M1": M1, "M2": M2, "lam": float(held.lam),
            "F_rigid": float(held.F), "N_rigid": float(held.N), "F_star": F_star, "N_star": N_star}
    try:
        r = runs(p, x, curve.gamma, M1, M2, resolve_settings(settings))
    except (SimulationDivergedError, ModelError) as exc:  # diverged, or no pre-load reaches N*
        nan = math.nan
        status = Status.DIVERGED if isinstance(exc, SimulationDivergedError) else Status.NO_STATIC_START
        return AgreementRow(**case, F_sim=nan, N_sim=nan, rel_err_F=nan, rel_err_N=nan, rel_err_F_rigid=nan,
                            sticks=False, slip_speed=nan, penetration=nan, status=status, message=str(exc))
    return AgreementRow(**case, F_sim=r.F, N_sim=r.N, rel_err_F=r.F / F_star - 1, rel_err_N=r.N / N_star - 1,
                        rel_err_F_rigid=r.F / r.F_rigid - 1, sticks=r.sticks, slip_speed=r.slip_speed,
                        penetration=r.run.penetration, status=Status.OK)


def _pmap(fn: Callable[[Any], Any], items: Sequence[Any], label: str, quiet: bool, threads: int) -> list[Any]:
    """Map over items on a thread pool (MuJoCo releases the GIL in mj_step), with a progress bar."""
    with quiet_mujoco_warnings():
        return parallel_map(fn, items, label, quiet, threads, kind="thread")


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval friction``."""
    from legval.experiments.common.options import add_full, add_jobs, add_sized, count, expected

    add_full(parser, "every curve of Figs. 2-6 (default: a quick subset of them); "
             f"{expected('friction')}")
    parser.add_argument("--points", type=count(1, MAX_POINTS), default=15, metavar="N",
                        help="foot positions per curve (default: %(default)s)")
    add_sized(parser, "--threshold-points", 3, 5, "foot positions per curve whose stick/slip threshold "
              "is bisected, evenly spread (the first box-vertex position is always added)", most=MAX_POINTS)
    add_jobs(parser, 2, "worker threads")
    parser.add_argument("--curves", default=None, metavar="REGEX",
                        help="only the curves whose label matches REGEX, e.g. 'heavy' or 'Fig2' (default: "
                             "every curve of the run)")
    parser.add_argument("--engine", choices=("mujoco", "drake"), default="mujoco",
                        help="drake: the cross-engine table, MuJoCo and Drake on the same cases "
                             "(needs pip install 'legval[drake]'; default: %(default)s)")
    parser.add_argument("--no-default", action="store_true",
                        help="skip the comparison with MuJoCo's default contact settings")
    from legval.sim.render import add_video_argument  # --video PATH (legval.experiments.leg.video)

    add_video_argument(parser)


@validate.self_checked(full=validate.Flag(False), with_default=validate.Flag(), quiet=validate.Flag())
def run(full: bool = False, points: int = 15, threshold_points: int | None = None, threads: int = 2,
        with_default: bool = True, quiet: bool = True, select: str | None = None,
        cases: Sequence[Curve] | None = None) -> dict[str, Any]:
    """Run the agreement and maximality sweeps; returns a summary with all rows
    (``"agreement"``: :class:`AgreementRow`, ``"thresholds"``: :class:`ThresholdRow`).

    Args:
        full: every curve of :func:`curves` (else the quick subset). points: foot positions per
            curve. threshold_points: positions per curve bisected for the threshold (default 3,
            5 with ``full``). threads: worker threads. with_default: also run MuJoCo's
            default contact settings. quiet: no progress bar. select: regex on curve labels.
            cases: a caller's curves (:class:`Curve`) instead of :func:`curves` (``full`` then
            only sets the default of ``threshold_points``).

    Raises:
        InvalidParameterError: a bad count, regex or case, or no curve left to run.
    """
    validate.count("--points", points, lo=1, hi=MAX_POINTS)
    if threshold_points is not None:
        validate.count("--threshold-points", threshold_points, lo=0, hi=MAX_POINTS)
    validate.count("--jobs", threads, lo=1, hi=256)
    pattern = None if select is None else validate.regex("--curves", select)
    t0 = time.perf_counter()
    if cases is not None:
        cases = list(cases) if isinstance(cases, (list, tuple)) else cases
        if not isinstance(cases, list) or not all(isinstance(c, Curve) for c in cases):
            raise InvalidParameterError(f"cases must be a list of friction.Curve; got {cases!r:.80}")
    cs = [c for c in (curves(full) if cases is None else cases) if pattern is None or pattern.search(c.label)]
    if not cs:
        raise InvalidParameterError(f"--curves {select!r} matches none of the curves")
    cases = [(c, float(x)) for c in cs for x in foot_positions(c.params, c.gamma, points)]
    names = ["chosen", "default"] if with_default else ["chosen"]
    runs = StaticRuns()
    rows: list[AgreementRow] = []
    for name in names:
        rows += _pmap(lambda cx, name=name: _agreement_row(cx[0], cx[1], name, runs), cases,
                      f"agreement ({name} settings)", quiet, threads)
    n_thr = (5 if full else 3) if threshold_points is None else int(threshold_points)
    thr_cases = [(c, float(x)) for c in cs for x in _threshold_positions(c, points, n_thr)]
    thresholds: list[ThresholdRow] = []
    for name in names:
        res = _pmap(lambda cx, name=name: find_threshold(cx[0].params, cx[1], cx[0].gamma, name,
                                                         simulate=runs),
                    thr_cases, f"threshold ({name} settings)", quiet, threads)
        thresholds += [ThresholdRow(c.label, name, r) for (c, _), r in zip(thr_cases, res, strict=True)]
    chosen = [t for t in thresholds if t.settings == JUDGED]  # in the order of thr_cases
    edge_cases = [(c, x, t.threshold.regime) for (c, x), t in zip(thr_cases, chosen, strict=True)
                  if t.threshold.regime != "BOX_VERTEX"]
    growth = _pmap(lambda cxr: GrowthRow.of(cxr[0], cxr[2], slip_growth(cxr[0].params, cxr[1], cxr[0].gamma)),
                   edge_cases, "slip growth (chosen settings)", quiet, threads)
    summary = _summarize(rows, thresholds, names)
    summary["chosen"] |= _summarize_growth(growth)
    return {"summary": summary, "agreement": rows, "thresholds": thresholds, "slip_growth": growth,
            "curves": [{"label": c.label, "gamma": c.gamma, "params": c.params} for c in cs],
            "contact_settings": {n: resolve_settings(n) for n in names}, "targets": TARGETS,
            "threshold_points": n_thr,
            "wall_time_s": time.perf_counter() - t0}


def _summarize(rows: list[AgreementRow], thresholds: list[ThresholdRow], names: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name in names:
        rs = [r for r in rows if r.settings == name]
        ok = [r for r in rs if r.status is Status.OK]
        th = [t.threshold for t in thresholds if t.settings == name]
        edge = [t for t in th if t.regime != "BOX_VERTEX" and np.isfinite(float(t.ratio))]
        vert = [t for t in th if t.regime == "BOX_VERTEX"]
        out[name] = {
            "cases": len(rs), "diverged": sum(r.status is Status.DIVERGED for r in rs),
            "no_static_start": sum(r.status is Status.NO_STATIC_START for r in rs),
            "stuck_at_optimum": sum(r.sticks for r in ok),
            "max_abs_rel_err_F": max((abs(r.rel_err_F) for r in ok), default=math.nan),
            "max_abs_rel_err_N": max((abs(r.rel_err_N) for r in ok), default=math.nan),
            # the statics alone: F_sim against the rigid (1.20) under the same torques
            "max_abs_rel_err_F_rigid": max((abs(r.rel_err_F_rigid) for r in ok), default=math.nan),
            "edge_margin": EDGE_MARGIN,
            # λ = 1 exactly (the threshold cases' M1*, M2* on a friction edge): reported, not judged
            "held_at_lambda_1": sum(t.optimum_sticks for t in th if t.regime != "BOX_VERTEX"),
            "edge_threshold_cases": sum(t.regime != "BOX_VERTEX" for t in th),
            "threshold_cases": len(th),
            "threshold_undetermined": sum(1 for t in th if not np.isfinite(float(t.ratio))),
            "max_abs_threshold_err_edge": max((abs(float(t.ratio) - 1) for t in edge), default=math.nan),
            # the sim's threshold lies in [lam_stick, lam_slip] (rigid: 1); the widest bracket ends
            "min_lam_stick": min(_finite(t.lam_stick for t in th), default=math.nan),
            "max_lam_slip": max(_finite(t.lam_slip for t in th), default=math.nan),
            "box_vertex_cases": len(vert),
            "box_vertex_max_F_over_muN": max((float(t.optimum_F_over_muN) for t in vert), default=math.nan),
            "box_vertex_all_stick": all(t.optimum_sticks for t in vert),
        }
    return out


def _summarize_growth(growth: list[GrowthRow]) -> dict[str, Any]:
    errs = [abs(g.rel_err) for g in growth if math.isfinite(g.rel_err)]
    return {"slip_growth_cases": len(growth), "growth_lambda": GROWTH_LAMBDA,
            "slip_unstable_theory": sum(g.predicted > 0 for g in growth),
            "slipped_as_predicted": sum(g.slipped_as_predicted for g in growth),
            "max_abs_rel_err_growth": max(errs, default=math.nan),
            "max_predicted_growth_rate": max((g.predicted for g in growth), default=math.nan)}


def _finite(values: Any) -> list[float]:
    """The finite ones of some numbers, as floats."""
    return [v for v in map(float, values) if math.isfinite(v)]


def _paper_panels(result: dict[str, Any], out: Path, points: int = 400) -> list[Path]:
    """The panels of Figs. 2–6 that the sweep covers, drawn as ``legval figures static`` draws them
    (:func:`legval.experiments.leg.figures.draw_panel`), with the simulated F (chosen settings) on
    the curves; each panel states its worst |F/F* − 1|. Writes ``figs_sim.png`` and ``.svg``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from legval.experiments.common.figstyle import readable, save
    from legval.experiments.leg.figures import compute_curves, draw_panel, figure_specs, panel_title

    rows = [r for r in result["agreement"] if r.settings == "chosen" and r.status is Status.OK]
    by_label = {c["label"]: c for c in result["curves"]}
    panels = []  # (spec, h, mu, {l2: (x, F)}, worst error)
    for spec in figure_specs():
        tag = spec.name.replace("fig", "Fig")
        for h in spec.hs:
            for mu in spec.mus:
                sel = [r for r in rows if r.curve.startswith(tag + " ")
                       and by_label[r.curve]["gamma"] == spec.gamma
                       and math.isclose(r.params.h, h) and math.isclose(r.params.mu, mu)
                       and math.isclose(r.params.M2max, spec.M2max)]
                if not sel:
                    continue
                sim: dict[float, tuple[np.ndarray, np.ndarray]] = {}
                for r in sel:
                    xs, Fs = sim.get(r.params.l2, ((), ()))
                    sim[r.params.l2] = ((*xs, r.x), (*Fs, r.F_sim))
                panels.append((spec, h, mu, {k: (np.array(a), np.array(b)) for k, (a, b) in sim.items()},
                               max(abs(r.rel_err_F) for r in sel)))
    if not panels:
        return []
    figs = list(dict.fromkeys(p[0].name for p in panels))
    ncol = max(sum(p[0].name == f for p in panels) for f in figs)
    fig, axes = plt.subplots(len(figs), ncol, figsize=(4.2 * ncol + 0.4, 3.0 * len(figs) + 0.8),
                             squeeze=False)
    curves_of = {}
    for ax_row, name in zip(axes, figs, strict=True):
        mine = [p for p in panels if p[0].name == name]
        spec = mine[0][0]
        curves_of[name] = compute_curves(spec, points)
        for ax, (spec, h, mu, sim, err) in zip(ax_row, mine, strict=False):
            draw_panel(ax, spec, h, mu, curves_of[name], sim, err, annotate=False)
            knee = "γ = +1" if spec.gamma == 1 else "γ = −1"
            ax.set_title(f"{panel_title(spec, h, mu, with_figure=True)}\n{knee}, M2⁰ = {spec.M2max:g} N·m")
            ax.set_xlabel("foot position x (m)")
            ax.set_ylabel("F (N)")
        for ax in ax_row[len(mine):]:
            ax.axis("off")
        if spec.numbered and len(mine) < ncol:  # Fig. 2's curves i = 1…8: their key in the free cell
            hl = [(hh, ll) for hh, ll in zip(*ax_row[0].get_legend_handles_labels(), strict=True)
                  if ll.startswith("i = ")]
            ax_row[len(mine)].legend([h for h, _ in hl], [f"Fig. 2 curve {ll}" for _, ll in hl],
                                     loc="center left", frameon=False)
    handles, labels = [], []
    for ax in axes.ravel():
        for hnd, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels and not lab.startswith("i = "):
                handles.append(hnd)
                labels.append(lab)
    worst = max(p[4] for p in panels)
    fig.suptitle("Panels of Figs. 2–6: theory F*(x) (lines) and MuJoCo's F at M1*, M2* (circles, chosen "
                 f"settings)\nworst |F/F* − 1| = {worst:.2g}")
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 4), frameon=False)
    readable(fig)
    fig.tight_layout(rect=(0, 0.75 / fig.get_figheight(), 1, 1))
    paths = [out / "figs_sim.png", out / "figs_sim.svg"]
    for path in paths:
        save(fig, path)
    plt.close(fig)
    return paths


def _figure(result: dict[str, Any], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from legval.experiments.common.figstyle import readable, save

    cs = result["curves"]
    ncol = 4
    nrow = math.ceil(len(cs) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.4 * ncol, 2.7 * nrow + 0.8), squeeze=False)
    for ax, c in zip(axes.ravel(), cs, strict=False):
        p: LegParams = c["params"]
        xs = np.linspace(-p.x_star, p.x_star, 800)[1:-1]
        opt = max_friction(p, xs, c["gamma"], errors="report")
        ax.plot(xs, opt.F, "k-", lw=1, label="theory F*(x)")
        for name, mark in (("chosen", "o"), ("default", "x")):
            pts = [r for r in result["agreement"] if r.curve == c["label"] and r.settings == name]
            if pts:
                ax.plot([r.x for r in pts], [r.F_sim for r in pts], mark, ms=4, mfc="none",
                        label=f"MuJoCo, {name} settings" + (" (baseline)" if name == "default" else ""))
        ax.set_title(c["label"])
        ax.set_xlabel("x (m)")
        ax.set_ylabel("F (N)")
        top = np.nanmax(np.where(np.isfinite(opt.F), opt.F, np.nan))
        ax.set_ylim(0, min(top * 1.1, 3 * np.nanmedian(opt.F)) if np.isfinite(top) else None)
    for ax in axes.ravel()[len(cs):]:
        ax.axis("off")
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="lower center", ncol=3, frameon=False)
    fig.suptitle("Two-link leg in MuJoCo: simulated F at M1*, M2* on the theory F*(x), every curve of the "
                 "sweep")
    readable(fig)
    fig.tight_layout(rect=(0, 0.5 / (2.7 * nrow + 0.8), 1, 1))
    paths = [out / "friction.png", out / "friction.svg"]
    for path in paths:
        save(fig, path)
    plt.close(fig)
    return paths


def captions(summary: dict[str, Any]) -> dict[str, str]:
    """The captions of the figures and the video (the report page shows them)."""
    from legval.experiments.common.tables import num

    c, d = summary.get("chosen", {}), summary.get("default", {})
    lam = c.get("growth_lambda")
    rate = c.get("max_abs_rel_err_growth")
    panels = (
        "The panels of Figs. 2–6 that the MuJoCo sweep covers, drawn as in the paper: lines are the "
        "theory F*(x) (one colour per l2), circles the simulated F at the optimal torques M1*, M2* "
        "(chosen contact settings; on a friction edge F = μN, moved "
        f"{num(c.get('edge_margin'), 1)} inside the cone: exactly on it the foot is in limiting "
        "equilibrium, unstable against slip, and round-off decides). "
        f"Worst |F/F* − 1| = {num(c.get('max_abs_rel_err_F'), 3)}, written on each panel. Just outside the "
        f"cone (λ = 1 + {num(lam - 1 if lam is not None else None, 1)}) "
        f"{num(c.get('slipped_as_predicted'))} of {num(c.get('slip_growth_cases'))} "
        "friction-edge threshold cases slipped along −sign F*, as the stability of the optimum predicts, "
        f"the slip growing as exp(σt), σ = √(k/m_eff) of the rigid leg, to within "
        f"{'—' if rate is None else num(100 * rate, 2)} % "
        "(MuJoCo's soft contact slows the fastest slips; the contact model doc has the theory and the "
        "convergence as the contact stiffens).")
    every = ("Every curve of the sweep, heavy rods on inclined planes included: black line the theory F*(x), "
             "circles the sim with the chosen contact settings, crosses the sim with MuJoCo's defaults "
             f"(baseline; {d.get('diverged', '—')} of {d.get('cases', '—')} runs diverged). Worst |F/F* − 1| "
             f"with the chosen settings: {num(c.get('max_abs_rel_err_F'), 3)}.")
    video = ("The two-link leg of Fig. 2 pressing on the plane at the optimum (M1*, M2*): watch the foot "
             "hold with F = F* (arrow inside the friction cone); then the torques are pushed 3 % past the "
             "optimum and the foot slips (slow motion, speed written on each frame).")
    return {"figs_sim.png": panels, "friction.png": every, "video.mp4": video}


def _worst(values: Any) -> float:
    """The largest |v| of the finite ``values``; NaN when none is finite."""
    return max((abs(v) for v in _finite(values)), default=math.nan)


def _by_curve_and_settings(rows: Sequence[Any]) -> list[list[Any]]:
    """``rows`` grouped by (curve, contact settings), groups in the order of their first row."""
    groups: dict[tuple[str, str], list[Any]] = {}
    for r in rows:
        groups.setdefault((r.curve, r.settings), []).append(r)
    return list(groups.values())


#: the columns of agreement_by_curve.csv (:func:`agreement_groups`)
AGREEMENT_GROUP_FIELDS = ("curve", "settings", "feet", "held", "diverged", "F_star_max",
                          "worst_abs_rel_err_F", "worst_abs_rel_err_N", "max_slip_speed", "max_penetration",
                          "verdict")
#: the columns of thresholds_by_curve.csv (:func:`threshold_groups`)
THRESHOLD_GROUP_FIELDS = ("curve", "settings", "cases", "undetermined", "box_vertex_cases", "min_lam_stick",
                          "max_lam_slip", "worst_abs_ratio_err", "verdict")


def agreement_groups(rows: Sequence[AgreementRow]) -> list[dict[str, Any]]:
    """One row per curve and contact setting of the agreement cases: its foot positions, how many
    held (of those that ran to the end) and diverged, the largest F*, the worst |F/F* − 1|,
    |N/N* − 1|, slip speed and penetration of the runs that ended ``ok``, and the group's verdict
    (:meth:`Verdict.of_group` of its rows')."""
    out = []
    for g in _by_curve_and_settings(rows):
        ok = [r for r in g if r.status is Status.OK]
        out.append({"curve": g[0].curve, "settings": g[0].settings, "feet": len(g),
                    "held": sum(bool(r.sticks) for r in ok),
                    "diverged": sum(r.status is Status.DIVERGED for r in g),
                    "F_star_max": max(float(r.F_star) for r in g),
                    "worst_abs_rel_err_F": _worst(r.rel_err_F for r in ok),
                    "worst_abs_rel_err_N": _worst(r.rel_err_N for r in ok),
                    "max_slip_speed": _worst(r.slip_speed for r in ok),
                    "max_penetration": _worst(r.penetration for r in ok),
                    "verdict": Verdict.of_group(r.verdict for r in g).value})
    return out


def threshold_groups(rows: Sequence[ThresholdRow]) -> list[dict[str, Any]]:
    """One row per curve and contact setting of the threshold cases: the cases, how many stayed
    undetermined (no finite bracket) and sit at a box vertex, the smallest λ_stick and largest
    λ_slip of the determined ones, the worst |F_sus/F_thr − 1|, and the group's verdict."""
    out = []
    for g in _by_curve_and_settings(rows):
        th = [r.threshold for r in g]
        fin = [t for t in th if math.isfinite(float(t.lam_stick)) and math.isfinite(float(t.lam_slip))]
        out.append({"curve": g[0].curve, "settings": g[0].settings, "cases": len(g),
                    "undetermined": len(g) - len(fin),
                    "box_vertex_cases": sum(t.regime == "BOX_VERTEX" for t in th),
                    "min_lam_stick": min((float(t.lam_stick) for t in fin), default=math.nan),
                    "max_lam_slip": max((float(t.lam_slip) for t in fin), default=math.nan),
                    "worst_abs_ratio_err": _worst(float(t.ratio) - 1 for t in th),
                    "verdict": Verdict.of_group(r.verdict for r in g).value})
    return out


def summary_tables() -> list[SummaryTable]:
    """The summary tables of the report page: the agreement and the threshold cases, one line per
    curve and contact setting (agreement_by_curve.csv, thresholds_by_curve.csv), each linking its
    full CSV."""
    group = (text("curve", "curve"), text("contact", "settings"))
    agreement = (
        *group, col("feet", "feet"), col("held", "held"), col("diverged", "diverged"),
        col("max F* (N)", "F_star_max"), col("worst |F/F*−1|", "worst_abs_rel_err_F", digits=3),
        col("worst |N/N*−1|", "worst_abs_rel_err_N", digits=3),
        col("max slip speed (m/s)", "max_slip_speed", digits=3),
        col("max penetration (m)", "max_penetration", digits=3))
    thresholds = (
        *group, col("cases", "cases"), col("undetermined", "undetermined"),
        col("box-vertex cases", "box_vertex_cases"), col("min λ_stick", "min_lam_stick", digits=7),
        col("max λ_slip", "max_lam_slip", digits=7),
        col("worst |F_sus/F_thr − 1|", "worst_abs_ratio_err", digits=3))
    return [
        SummaryTable("agreement_by_curve.csv", "Simulated F, N under the optimal torques M1*, M2* against "
                     "F*, N* (2.19)–(2.21), one line per curve and contact setting (worst over its foot "
                     "positions)", agreement, source="agreement.csv"),
        SummaryTable("thresholds_by_curve.csv", "The sim's stick/slip threshold, bisected along the active "
                     "constraint: the rigid ratio λ = F/(μN) at which the foot still sticks (λ_stick) and "
                     "already slips (λ_slip); rigid statics: 1", thresholds, source="thresholds.csv"),
    ]

def headline(summary: dict[str, Any]) -> list[Target]:
    """The key figures of the run, judged against :data:`TARGETS` (MuJoCo's default settings shown,
    not judged); keys into friction.json."""
    t, out = TARGETS, []
    for name, base in (("chosen", False), ("default", True)):
        if name not in summary:
            continue
        e, pre = summary[name], f"summary.{name}"
        who = "MuJoCo defaults: " if base else ""
        margin = number(e.get("edge_margin"))
        # the margin is said once, on the chosen settings' row (the defaults' row follows it)
        at = f" (friction edges at λ = 1 − {margin:.0e})" if math.isfinite(margin) and not base else ""
        out.append(target(f"{who}feet held at the optimum F*{at}", f"{pre}.stuck_at_optimum", "all",
                          None if base else e["stuck_at_optimum"] == e["cases"], count=int(e["cases"])))
        out.append(target(f"{who}worst |F/F* − 1|", f"{pre}.max_abs_rel_err_F", f"≤ {t['rel_err_F']:g}",
                          None if base else number(e["max_abs_rel_err_F"]) <= t["rel_err_F"]))
        if base:
            out.append(target(f"{who}runs diverged", f"{pre}.diverged", "none", None, count=int(e["cases"])))
            continue
        if "max_abs_rel_err_F_rigid" in e:
            out.append(target("worst |F/F_rigid − 1|: the statics (1.20), same torques",
                              f"{pre}.max_abs_rel_err_F_rigid", f"≤ {t['rel_err_F_rigid']:g}",
                              number(e["max_abs_rel_err_F_rigid"]) <= t["rel_err_F_rigid"]))
        if "held_at_lambda_1" in e:
            out.append(target("held at λ = 1 exactly (round-off decides; not judged)",
                              f"{pre}.held_at_lambda_1", "—", None, count=int(e["edge_threshold_cases"])))
        if "slip_growth_cases" in e:
            n, lam = int(e["slip_growth_cases"]), number(e.get("growth_lambda"))
            rate = number(e.get("max_abs_rel_err_growth"))
            label = f"slips at λ = 1 + {lam - 1:.0e} as predicted (rate off by ≤ {100 * rate:.2g} %)"
            held = int(e["slipped_as_predicted"]) == n
            out.append(target(label, f"{pre}.slipped_as_predicted", "all", held, count=n))
        lo, hi = t["threshold_lambda"]
        lam_lo, lam_hi = number(e["min_lam_stick"]), number(e["max_lam_slip"])
        out.append(target("stick/slip threshold λ (rigid: 1)",
                          (f"{pre}.min_lam_stick", f"{pre}.max_lam_slip"), f"within [{lo:g}, {hi:g}]",
                          lo <= lam_lo <= 1.0 <= lam_hi <= hi, digits=7))
    return out


def run_cli(args: argparse.Namespace) -> int:
    """``legval friction``: run, write friction.json / agreement.csv / thresholds.csv / figures
    (``--engine drake``: the cross-engine table of :mod:`legval.experiments.leg.engines`)."""
    if getattr(args, "engine", "mujoco") == "drake":
        from legval.experiments.leg.engines import run_cli as engines_cli

        return engines_cli(args)
    result = run(full=args.full, points=args.points, threshold_points=args.threshold_points,
                 threads=args.jobs, with_default=not args.no_default, quiet=args.quiet,
                 select=args.curves)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    prov = provenance({"full": args.full, "points": args.points,
                       "threshold_points": result["threshold_points"], "jobs": args.jobs,
                       "curves": args.curves}, contact_settings=result["contact_settings"])
    agreement = [r.to_dict() for r in result["agreement"]]  # the writers take dicts
    thresholds = [t.to_dict() for t in result["thresholds"]]
    write_json(out / "friction.json", {**result, "agreement": agreement, "thresholds": thresholds,
                                       "slip_growth": [dataclasses.asdict(g) for g in result["slip_growth"]],
                                       HEADLINE_KEY: as_json(headline(result["summary"])),
                                       CAPTIONS_KEY: captions(result["summary"]),
                                       TABLES_KEY: tables_json(summary_tables()), "provenance": prov})
    with_settings = [r | _settings_columns(r["settings"]) for r in agreement]
    write_csv(out / "agreement.csv", with_settings, _CSV_FIELDS + _SETTINGS_FIELDS, prov, "friction.json")
    params = {c["label"]: dataclasses.asdict(c["params"]) for c in result["curves"]}
    th_rows = [t | params[t["curve"]] | _settings_columns(t["settings"]) for t in thresholds]
    th_fields = (["curve", "settings"] + [f.name for f in dataclasses.fields(LegParams)]
                 + [f.name for f in dataclasses.fields(Threshold)] + ["verdict"] + list(_SETTINGS_FIELDS))
    write_csv(out / "thresholds.csv", th_rows, th_fields, prov, "friction.json")
    write_csv(out / "agreement_by_curve.csv", agreement_groups(result["agreement"]), AGREEMENT_GROUP_FIELDS,
              prov, "friction.json")
    write_csv(out / "thresholds_by_curve.csv", threshold_groups(result["thresholds"]), THRESHOLD_GROUP_FIELDS,
              prov, "friction.json")
    growth = [dataclasses.asdict(g) for g in result["slip_growth"]]
    write_csv(out / "slip_growth.csv", growth, [f.name for f in dataclasses.fields(GrowthRow)], prov,
              "friction.json")
    figs = _paper_panels(result, out) + _figure(result, out)
    outputs = [out / "friction.json", out / "agreement.csv", out / "thresholds.csv", out / "slip_growth.csv",
               out / "agreement_by_curve.csv", out / "thresholds_by_curve.csv", *figs]
    if args.video:
        outputs.append(Path(args.video))
    summary = result["summary"]
    if args.json:
        import json

        print(json.dumps(to_jsonable({"summary": summary, "outputs": [str(p) for p in outputs]}), indent=2))
    else:
        for name, s in summary.items():
            print(f"[{name}] {s['cases']} cases ({s['diverged']} diverged, {s['no_static_start']} without a "
                  f"static start, {s['stuck_at_optimum']} held): "
                  f"max |F/F*-1| = {s['max_abs_rel_err_F']:.3g}, "
                  f"max |N/N*-1| = {s['max_abs_rel_err_N']:.3g}; "
                  f"threshold: max |F_sus/F_thr-1| = {s['max_abs_threshold_err_edge']:.3g}, lambda in "
                  f"[{s['min_lam_stick']:.6f}, {s['max_lam_slip']:.6f}] over "
                  f"{s['threshold_cases']} cases ({s['threshold_undetermined']} undetermined); box vertex "
                  f"max F/(mu N) = {s['box_vertex_max_F_over_muN']:.4g}")
        c = summary["chosen"]
        print(f"[chosen] slip just outside the cone: {c['slipped_as_predicted']}/{c['slip_growth_cases']} "
              f"friction-edge cases as predicted ({c['slip_unstable_theory']} unstable in theory); "
              f"growth rate "
              f"vs theory max |err| = {c['max_abs_rel_err_growth']:.3g} (rates up to "
              f"{c['max_predicted_growth_rate']:.4g} 1/s)")
        print(f"wrote {', '.join(str(p) for p in outputs)} ({result['wall_time_s']:.1f} s)")
    from legval.experiments.common.video import write_from_args
    from legval.experiments.leg.video import leg_video  # --video PATH: the leg at and past the optimum

    write_from_args(leg_video, args)
    return 0
