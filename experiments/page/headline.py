"""The headline of the report page: per paper the verdicts and errata, per experiment the key
agreement figures beside their targets.

Every number is read from what the run wrote (the sections' JSON files, as carried in
``results.json``) or from the docs ledgers; each :class:`Figure` names its source as
``<file>#<key>.<key>…`` so that a reader (and the browser test) can trace it.
Standard library only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from legval.experiments.common.equations import PAPERS, errata_counts

#: section id -> (paper key, claims file) of the claims ledgers
CLAIMS = {"static-claims": "bolotnik-kumakshev", "standing-claims": "beletsky-golubitskaya"}
VERDICTS = ("confirmed", "contradicted", "qualified", "error")


@dataclass(frozen=True)
class Figure:
    """One key figure: what it is, its value(s), the target and whether it is met.

    Attributes:
        section: the section id it links to. label: what it is (plain text).
        values: the number(s) as read (a range has two). sources: where each was read,
            ``<file>#<dotted keys>``. scale, unit: shown value = value × scale, in unit.
        target: the target as text (from the run's own ``targets``). passed: True/False, or None
            for a baseline shown for comparison (MuJoCo's default settings).
        count: for "n of m" figures, the total (values then holds n). digits: significant
            figures shown.
    """

    section: str
    label: str
    values: tuple[float, ...]
    sources: tuple[str, ...]
    target: str
    passed: bool | None
    scale: float = 1.0
    unit: str = ""
    count: int | None = None
    digits: int = 3  # significant figures shown


@dataclass(frozen=True)
class PaperHeadline:
    """One paper: claim verdict counts, errata counts by kind, equation-ledger counts."""

    key: str
    title: str
    claims: dict[str, int]
    claims_source: str
    errata: dict[str, int]
    equations: dict[str, int]


def lookup(data: dict[str, Any], source: str) -> Any:
    """The value at ``<file>#<k1>.<k2>…`` in a section's data (file -> parsed JSON)."""
    file, _, keys = source.partition("#")
    value: Any = data[file]
    for k in keys.split(".") if keys else ():
        value = value[int(k)] if isinstance(value, list) else value[k]
    return value


def _num(v: Any) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def papers(sections: dict[str, dict[str, Any]], errata_text: str,
           equations: dict[str, dict[str, int]]) -> list[PaperHeadline]:
    """Per paper: verdict counts (0 where its claims section has not run), errata kinds, equation
    statuses."""
    errata = errata_counts(errata_text) if errata_text else {}
    out = []
    for sid, key in CLAIMS.items():
        file = f"{sid}/claims.json"
        claims = sections.get(sid, {}).get(file, {}).get("claims", [])
        counts = {v: sum(c.get("verdict") == v for c in claims) for v in VERDICTS}
        out.append(PaperHeadline(key, PAPERS[key], counts, f"{file}#claims", errata.get(key, {}),
                                 equations.get(key, {})))
    return out


def _fig(data: dict[str, Any], section: str, label: str, keys: tuple[str, ...], target: str,
         passed: bool | None, **kw: Any) -> Figure:
    values = tuple(_num(lookup(data, k)) for k in keys)
    return Figure(section, label, values, keys, target, passed, **kw)


def _friction(data: dict[str, Any]) -> list[Figure]:
    f = "friction/friction.json"
    s, t = data[f]["summary"], data[f].get("targets", {})
    out = []
    for name, base in (("chosen", False), ("default", True)):
        if name not in s:
            continue
        e, pre = s[name], f"{f}#summary.{name}"
        who = "MuJoCo defaults: " if base else ""
        held = e["stuck_at_optimum"] == e["cases"]
        margin = _num(e.get("edge_margin"))
        # the margin is said once, on the chosen settings' row (the defaults' row follows it)
        at = f" (friction edges at λ = 1 − {margin:.0e})" if math.isfinite(margin) and not base else ""
        out.append(_fig(data, "friction", f"{who}feet held at the optimum F*{at}",
                        (f"{pre}.stuck_at_optimum",), "all", None if base else held, count=int(e["cases"])))
        err_target = _num(t.get("rel_err_F"))
        err = _num(e["max_abs_rel_err_F"])
        out.append(_fig(data, "friction", f"{who}worst |F/F* − 1|", (f"{pre}.max_abs_rel_err_F",),
                        f"≤ {err_target:g}", None if base else err <= err_target))
        if not base and "max_abs_rel_err_F_rigid" in e:
            rig_target = _num(t.get("rel_err_F_rigid"))
            out.append(_fig(data, "friction", "worst |F/F_rigid − 1|: the statics (1.20), same torques",
                            (f"{pre}.max_abs_rel_err_F_rigid",), f"≤ {rig_target:g}",
                            _num(e["max_abs_rel_err_F_rigid"]) <= rig_target))
        if not base and "held_at_lambda_1" in e:
            out.append(_fig(data, "friction", "held at λ = 1 exactly (round-off decides; not "
                            "judged)", (f"{pre}.held_at_lambda_1",), "—",
                            None, count=int(e["edge_threshold_cases"])))
        if not base and "slip_growth_cases" in e:
            n, lam = int(e["slip_growth_cases"]), _num(e.get("growth_lambda"))
            rate = _num(e.get("max_abs_rel_err_growth"))
            label = f"slips at λ = 1 + {lam - 1:.0e} as predicted (rate off by ≤ {100 * rate:.2g} %)"
            out.append(_fig(data, "friction", label,
                            (f"{pre}.slipped_as_predicted",), "all", int(e["slipped_as_predicted"]) == n,
                            count=n))
        if not base:
            lo, hi = (_num(v) for v in t.get("threshold_lambda", (math.nan, math.nan)))
            lam = (_num(e["min_lam_stick"]), _num(e["max_lam_slip"]))
            out.append(_fig(data, "friction", "stick/slip threshold λ (rigid: 1)",
                            (f"{pre}.min_lam_stick", f"{pre}.max_lam_slip"), f"within [{lo:g}, {hi:g}]",
                            lo <= lam[0] <= 1.0 <= lam[1] <= hi, digits=7))
        else:
            out.append(_fig(data, "friction", f"{who}runs diverged", (f"{pre}.diverged",), "none", None,
                            count=int(e["cases"])))
    return out


def _standing(data: dict[str, Any]) -> list[Figure]:
    f = "standing/standing.json"
    s = data[f]["summary"]
    t, c, pre = s.get("targets", {}), s.get("chosen", {}), f"{f}#summary.chosen"
    out = []
    if "theta_err_over_amplitude_max" in c:
        tt, tp, tr = (_num(t.get(k)) for k in ("theta_err_over_amplitude", "period_rel_err", "Rz_err"))
        out += [
            _fig(data, "standing", "θ vs ODE (1.2), worst error / amplitude",
                 (f"{pre}.theta_err_over_amplitude_max",), f"≤ {100 * tt:g} %",
                 c["theta_err_over_amplitude_max"] <= tt, scale=100.0, unit="%"),
            _fig(data, "standing", "period vs quadrature (1.4), worst |T/T_th − 1|",
                 (f"{pre}.period_rel_err_max",), f"≤ {100 * tp:g} %", c["period_rel_err_max"] <= tp,
                 scale=100.0, unit="%"),
            _fig(data, "standing", "R_z vs corrected (1.8), worst |ΔR_z|", (f"{pre}.Rz_err_max",),
                 f"≤ {tr:g} Mg", c["Rz_err_max"] <= tr, unit="Mg"),
        ]
    if c.get("liftoff_err_s") and None not in c["liftoff_err_s"]:
        out.append(_fig(data, "standing", "lift-off time vs first zero of R_z",
                        (f"{pre}.liftoff_err_s.0", f"{pre}.liftoff_err_s.1"), str(t.get("liftoff", "")),
                        bool(c["liftoff_within_tolerance"]), scale=1e3, unit="ms"))
    d = s.get("mujoco-default")
    if d is not None:
        out.append(_fig(data, "standing", "MuJoCo defaults: oscillation runs that lost contact",
                        ("standing/standing.json#summary.mujoco-default.oscillation_runs_lost_contact",),
                        "none", None))
    return out


def _walking(data: dict[str, Any]) -> list[Figure]:
    f = "walking/walking.json"
    s = data[f]["summary"]
    t, pre = s.get("targets", {}), f"{f}#summary"
    tp = _num(t.get("period_rel_err"))
    out = [_fig(data, "walking", "walks without a fall", (f"{pre}.walked_without_fall",), "all",
                s["walked_without_fall"] == s["walks"], count=int(s["walks"])),
           _fig(data, "walking", "period vs quadrature, worst |T/T_th − "
                                 "1|", (f"{pre}.max_abs_period_rel_err",),
                f"≤ {100 * tp:g} %", bool(s["period_within_0.5pct"]), scale=100.0, unit="%")]
    if s.get("outside"):
        out.append(_fig(data, "walking", "starts outside the region: lifted "
                                         "off", (f"{pre}.outside_lifted_off",),
                        f"all, in {t.get('liftoff', 'tolerance')}",
                        bool(s["outside_liftoff_within_tolerance"]),
                        count=int(s["outside"])))
    return out


def _spatial(data: dict[str, Any]) -> list[Figure]:
    f = "spatial/spatial.json"
    s = data[f]["summary"]
    t, pre = s.get("targets", {}), f"{f}#summary"
    tp, ts, tv = (_num(t.get(k)) for k in ("period_rel", "spread_rel", "speed_rel"))
    return [
        _fig(data, "spatial", "j = 1 walks along NX without a fall", (f"{pre}.walked_without_fall",), "all",
             s["walked_without_fall"] == s["walks"], count=int(s["walks"])),
        _fig(data, "spatial", "lateral period vs the planar glued period, worst |T/T_th − 1|",
             (f"{pre}.max_abs_period_rel_err",), f"≤ {100 * tp:g} %", _num(s["max_abs_period_rel_err"]) <= tp,
             scale=100.0, unit="%"),
        _fig(data, "spatial", "spread of the periods over the speeds", (f"{pre}.max_period_spread_rel",),
             f"≤ {100 * ts:g} %", _num(s["max_period_spread_rel"]) <= ts, scale=100.0, unit="%"),
        _fig(data, "spatial", "mean forward speed vs asked, worst |v/v_asked − 1|",
             (f"{pre}.max_abs_speed_rel_err",), f"≤ {100 * tv:g} %", _num(s["max_abs_speed_rel_err"]) <= tv,
             scale=100.0, unit="%"),
        _fig(data, "spatial", "smallest R_Z in single support", (f"{pre}.min_Rz_sim",), "> 0",
             _num(s["min_Rz_sim"]) > 0, unit="Mg"),
    ]


def _robot_leg(data: dict[str, Any]) -> list[Figure]:
    """A robot's own MJCF (legval's quadruped) under legval's contact settings: the experiment's
    verdicts as it wrote them."""
    f = "robot-leg/robot_leg.json"
    s = data[f]["summary"]
    if "legval_holds_F_star" not in s:  # written before the experiment gave its verdicts
        return []
    t, pre = s.get("targets", {}), f"{f}#summary"
    margin = _num(data[f].get("case", {}).get("edge_margin"))
    at = f" (friction edges at λ = 1 − {margin:.0e})" if math.isfinite(margin) else ""
    lo, hi = (_num(v) for v in t.get("threshold_lambda", (math.nan, math.nan)))
    err_target = _num(t.get("rel_err_F"))
    out = [_fig(data, "robot-leg", f"feet held at F* on the robot's own MJCF{at}",
                (f"{pre}.legval_held_count",), "all", bool(s["legval_holds_F_star"]),
                count=int(s["legval_runs"])),
           _fig(data, "robot-leg", "worst |F/F* − 1| there", (f"{pre}.legval_max_abs_F_rel_err",),
                f"≤ {err_target:g}", _num(s["legval_max_abs_F_rel_err"]) <= err_target)]
    if s.get("legval_thresholds"):
        out.append(_fig(data, "robot-leg", "stick/slip threshold λ there (rigid: 1)",
                        (f"{pre}.legval_threshold_lambda_range.0", f"{pre}.legval_threshold_lambda_range.1"),
                        f"within [{lo:g}, {hi:g}]", bool(s["legval_threshold_within_target"]), digits=7))
    return out


_EXPERIMENTS = {"friction": ("friction/friction.json", _friction),
                "standing": ("standing/standing.json", _standing),
                "walking": ("walking/walking.json", _walking),
                "spatial": ("spatial/spatial.json", _spatial),
                "robot-leg": ("robot-leg/robot_leg.json", _robot_leg)}


def figures(sections: dict[str, dict[str, Any]]) -> list[Figure]:
    """The key figures of every experiment section that ran and wrote its JSON."""
    out: list[Figure] = []
    for sid, (file, make) in _EXPERIMENTS.items():
        data = sections.get(sid, {})
        if file in data:
            out += make(data)
    return out
