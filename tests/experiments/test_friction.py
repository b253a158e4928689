"""The simulate_static API (legval.sim.static), the maximality search and `legval friction`."""

from __future__ import annotations

import csv
import dataclasses
import json
import math

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose

import legval.experiments.leg.friction as friction
import legval.sim.static as static_sim
from legval.experiments.commands import main
from legval.experiments.common.rows import Status
from legval.experiments.leg.friction import AgreementRow, Curve, ThresholdRow, foot_positions
from legval.sim.static import StaticResult, find_threshold, simulate_static, torques_on_path
from legval.theory.errors import (
    InvalidParameterError,
    ModelError,
    SimulationDivergedError,
    SingularConfigurationError,
    UnreachableFootError,
)
from legval.theory.static_force import LegParams, Regime, contact_force, max_friction

FIG2 = LegParams.uniform_rods(0.15, 0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
FIG4 = LegParams.uniform_rods(0.15, 0.19, mu=1.0, h=0.28, M1max=43.0, M2max=30.0)
HEAVY = LegParams.uniform_rods(0.15, 0.17, 2.0, 1.5, mu=0.5, h=0.24, M1max=43.0, M2max=10.0, delta=0.3)

#: (id, params, x, gamma): a friction edge with M2 saturated, one with M1 saturated, box vertices
#: whose path fixes one torque (heavy) or moves both (FIG4, neither edge extension leaves the cone)
PATH_CASES = [("edgeM2-fig2", FIG2, -0.085, 1), ("edgeM1-fig2", FIG2, 0.127, 1),
              ("vertex-heavy-one-edge", HEAVY, 0.127, 1), ("vertex-fig4-both", FIG4, -0.154, -1)]


def test_simulate_static_contract() -> None:
    opt = max_friction(HEAVY, -0.042, 1)
    r = simulate_static(HEAVY, -0.042, 1, float(opt.M1), float(opt.M2))
    assert isinstance(r, StaticResult)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.F = 0.0  # type: ignore[misc]
    # the contract's fields, in newtons and m/s; agreement measured ≤ 2e-15 (tests/sim/test_static.py)
    assert_allclose([r.F, r.N], [float(opt.F), float(opt.N)], rtol=1e-9, err_msg="F, N at the optimum")
    assert r.sticks and r.slip_speed < 1e-9, "measured 0.0 m/s with the chosen settings"
    assert r.settings.name == "chosen"
    assert r.provenance["versions"]["mujoco"] == mujoco.__version__
    assert r.provenance["contact_settings"]["cone"] == "elliptic"
    assert r.provenance["parameters"]["mu"] == HEAVY.mu and r.provenance["x"] == -0.042
    assert "git_revision" in r.provenance


def test_default_settings_are_selectable_and_miss_the_optimum() -> None:
    """With MuJoCo's defaults the foot does not hold the friction-edge optimum (measured: it
    slides at 0.1-0.4 m/s and loses the load, docs/contact-model.md)."""
    opt = max_friction(FIG2, -0.1, 1)
    r = simulate_static(FIG2, -0.1, 1, float(opt.M1), float(opt.M2), settings="default")
    assert r.settings.name == "default" and r.settings.cone == "pyramidal"
    assert not r.sticks


@pytest.mark.parametrize(("name", "params", "x", "gamma"), PATH_CASES, ids=[c[0] for c in PATH_CASES])
def test_path_has_rigid_ratio_lambda_and_passes_the_optimum(name, params, x, gamma) -> None:
    opt = max_friction(params, x, gamma)
    lam_opt = float(opt.F / (params.mu * opt.N))
    # the path passes through the optimum at its own ratio (1 on an edge): round-off, 1e-9 N·m
    assert_allclose(torques_on_path(params, x, gamma, lam_opt), [float(opt.M1), float(opt.M2)], atol=1e-9,
                    err_msg=f"{name}: optimum on the path")
    for lam in (0.5, 0.99, 1.0, 1.01):
        M1, M2 = torques_on_path(params, x, gamma, lam)
        F, N = contact_force(params, x, gamma, M1, M2)
        # the rigid ratio along the path is λ by construction (linear algebra, 1e-12)
        assert_allclose(F / (params.mu * N), lam, rtol=1e-12, err_msg=f"{name}: F/(mu N) on the path")
    M1, M2 = torques_on_path(params, x, gamma, 1.01)
    regime = opt.regime[()]
    if regime is Regime.FRICTION_EDGE_M2:
        assert M2 == float(opt.M2), "saturated M2 stays on its limit"
    elif regime is Regime.FRICTION_EDGE_M1:
        assert M1 == float(opt.M1), "saturated M1 stays on its limit"
    else:
        assert lam_opt < 1 - 1e-3, "box vertex: friction to spare at the optimum (2.11)"
        assert abs(M1) > params.M1max or abs(M2) > params.M2max, "the threshold lies outside the box"
    assert contact_force(params, x, gamma, M1, M2)[0] > float(opt.F), "F grows past the optimum"


@pytest.mark.parametrize(("name", "params", "x", "gamma"), PATH_CASES, ids=[c[0] for c in PATH_CASES])
def test_sim_threshold_is_coulombs(name, params, x, gamma) -> None:
    th = find_threshold(params, x, gamma)
    # target 0.2 %; measured brackets [1, 1 + 7.8e-5] (MuJoCo 4.0/4.1, which hold λ = 1 exactly) and
    # [1 − 7.8e-5, 1] (4.2.0, which lets some λ = 1 cases slip) — the bisection resolution 1e-4
    assert 0.998 <= th.lam_stick <= 1.0 <= th.lam_slip <= 1.002, (th.lam_stick, th.lam_slip)
    assert abs(th.ratio - 1) <= 2e-3, f"{name}: F sustained / rigid threshold = {th.ratio}"
    assert th.held_sticks, f"{name}: the optimum slipped (λ = 1 − EDGE_MARGIN on a friction edge)"
    if th.regime == "BOX_VERTEX":
        # the foot holds at the corner with F/N < μ (measured F/(μN) equals the rigid ratio to 1e-13)
        assert_allclose(th.optimum_F_over_muN, th.lam_optimum, rtol=1e-9, err_msg="F/(mu N) at the vertex")
        assert th.optimum_F_over_muN < 1 and th.F_sustained > th.F_star
    else:
        assert_allclose(th.F_sustained, th.F_star, rtol=2e-3, err_msg="largest F the sim holds vs F*")


def _no_sim(*_a, **_k):
    raise AssertionError("a model was built or a simulation ran for bad input")


@pytest.mark.parametrize("case", ["unreachable", "singular", "knee-below", "box", "lifts-off", "no-settings"])
def test_bad_input_fails_before_any_simulation(case: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(static_sim, "run_static", _no_sim)
    monkeypatch.setattr(static_sim, "build", _no_sim)
    if case == "unreachable":
        with pytest.raises(UnreachableFootError):
            simulate_static(FIG2, 1.0, 1, 0.0, 0.0)
    elif case == "singular":
        with pytest.raises(SingularConfigurationError):
            simulate_static(FIG2, -FIG2.x_star, -1, 0.0, 0.0)
    elif case == "knee-below":
        # l1 = 0.3 m > h: at x = 0.3 m (gamma = +1) the knee is 0.2 m under the plane
        p = LegParams.uniform_rods(0.3, 0.15, mu=0.5, h=0.24, M1max=43.0, M2max=10.0)
        with pytest.raises(ModelError, match="knee"):
            simulate_static(p, 0.3, -1, 0.0, 0.0)
    elif case == "box":
        with pytest.raises(InvalidParameterError, match=r"\(2\.1\)"):
            simulate_static(FIG2, 0.0, 1, 1.01 * FIG2.M1max, 0.0, box=True)
    elif case == "lifts-off":
        opt = max_friction(FIG2, 0.0, 1)
        with pytest.raises(ModelError, match=r"\(1\.18\)"):  # reversed torques pull the foot up
            simulate_static(FIG2, 0.0, 1, -float(opt.M1), -float(opt.M2))
    else:
        with pytest.raises(InvalidParameterError, match="settings"):
            simulate_static(FIG2, 0.0, 1, 0.0, 1.0, settings="soft")


def test_knee_below_case_really_has_the_knee_below() -> None:
    """The geometry behind the 'knee-below' case above, from (1.22) directly."""
    from legval.theory.static_force import inverse_kinematics

    c = inverse_kinematics(LegParams.uniform_rods(0.3, 0.15, mu=0.5, h=0.24, M1max=43.0, M2max=10.0), 0.3, -1)
    assert -0.3 * math.cos(float(c.q1)) < -0.24


def test_cli_writes_tables_and_figures(tmp_path, capsys) -> None:
    out = tmp_path / "friction"
    rc = main(["friction", "--curves", r"heavy delta=\+0.3 g=\+1", "--points", "2", "--threshold-points", "1",
               "--out", str(out), "--quiet", "--json"])
    assert rc == 0
    summary = json.loads(capsys.readouterr().out)["summary"]
    # agreement measured ≤ 1e-13 over the quick sweep; the agreement target is 1e-4
    assert summary["chosen"]["max_abs_rel_err_F"] < 1e-9 and summary["chosen"]["max_abs_rel_err_N"] < 1e-9
    assert summary["chosen"]["stuck_at_optimum"] == summary["chosen"]["cases"] == 2
    assert summary["default"]["cases"] == 2, "MuJoCo's defaults reported beside the chosen settings"
    for name in ("friction.json", "agreement.csv", "thresholds.csv", "friction.png", "friction.svg"):
        assert (out / name).stat().st_size > 0, name
    # the page's grouped tables: CSVs the experiment wrote, the plain regrouping of the full CSVs
    _same_rows(_csv(out / "agreement_by_curve.csv"), _agreement_by_curve(_csv(out / "agreement.csv")))
    _same_rows(_csv(out / "thresholds_by_curve.csv"), _thresholds_by_curve(_csv(out / "thresholds.csv")))
    rows = list(csv.DictReader(line for line in (out / "agreement.csv").open() if not line.startswith("#")))
    assert len(rows) == 4
    for field in ("l1", "l2", "m1", "m2", "delta", "mu", "h", "M1max", "M2max", "cone", "impratio",
                  "timestep"):
        assert rows[0][field] != "", field
    assert float(rows[0]["delta"]) == 0.3 and {r["settings"] for r in rows} == {"chosen", "default"}
    assert all(r["status"] == "ok" for r in rows if r["settings"] == "chosen"), "the status column's text"
    payload = json.loads((out / "friction.json").read_text())
    assert set(payload["agreement"][0]) == set(friction._CSV_FIELDS), "JSON rows: the CSV columns, no more"
    assert payload["agreement"][0]["status"] == "ok" and payload["agreement"][0]["l2"] == 0.17
    assert {"curve", "settings", "lam_stick", "ratio", "runs"} <= set(payload["thresholds"][0])
    assert payload["provenance"]["versions"]["mujoco"] == mujoco.__version__
    assert set(payload["contact_settings"]) == {"chosen", "default"}


def test_agreement_row_is_a_frozen_typed_row() -> None:
    row = friction._agreement_row(Curve("heavy", HEAVY, 1), -0.042, "chosen")
    assert isinstance(row, AgreementRow) and row.status is Status.OK and row.message is None
    with pytest.raises(dataclasses.FrozenInstanceError):
        row.status = Status.DIVERGED  # type: ignore[misc]
    assert row.params == HEAVY and row.sticks
    d = row.to_dict()
    assert set(d) == set(friction._CSV_FIELDS), "the writers' dict: the leg's fields as columns"
    assert d["status"] == "ok" and d["l1"] == 0.15 and d["delta"] == 0.3 and d["F_star"] == row.F_star
    # agreement measured ≤ 1e-13 over the quick sweep (test_cli_writes_tables_and_figures)
    assert abs(row.rel_err_F) < 1e-9 and abs(row.rel_err_N) < 1e-9


@pytest.mark.parametrize(("exc", "status", "text"),
                         [(SimulationDivergedError("NaN in qacc"), Status.DIVERGED, "diverged: NaN in qacc"),
                          (ModelError("no pre-load reaches N*"), Status.NO_STATIC_START,
                           "no static start: no pre-load reaches N*")])
def test_failed_case_row_splits_status_and_message(exc, status, text, monkeypatch) -> None:
    def fail(*_a, **_k):
        raise exc

    monkeypatch.setattr(friction, "simulate_static", fail)
    row = friction._agreement_row(Curve("heavy", HEAVY, 1), -0.042, "default", friction.StaticRuns())
    assert row.status is status and row.message == str(exc)
    assert row.status_text == text and row.to_dict()["status"] == text, "the CSV/JSON text as before"
    assert not row.sticks and math.isnan(row.F_sim) and math.isnan(row.rel_err_N)
    ok = dataclasses.replace(row, status=Status.OK, message=None, sticks=True, F_sim=1.0, rel_err_F=0.5,
                             rel_err_N=-0.25)
    th = ThresholdRow("heavy", "default", _nan_threshold())
    s = friction._summarize([row, row, ok], [th], ["default"])["default"]
    assert (s["cases"], s["diverged"], s["no_static_start"], s["stuck_at_optimum"]) == (
        3, 2 * (status is Status.DIVERGED), 2 * (status is Status.NO_STATIC_START), 1), "counted by enum"
    assert s["max_abs_rel_err_F"] == 0.5 and s["max_abs_rel_err_N"] == 0.25, "over the ok rows only"
    assert s["threshold_cases"] == s["threshold_undetermined"] == 1 and math.isnan(s["min_lam_stick"])


#: (id, x, gamma) on FIG2's friction edges: at x = 0.05 the path's λ = 1 torques equal the optimum's
#: to the bit, at x = -0.085 they differ from it in the last bits (both measured)
REUSE_CASES = [("lambda1-is-optimum", 0.05, 1), ("lambda1-off-by-ulps", -0.085, 1)]


@pytest.mark.parametrize(("name", "x", "gamma"), REUSE_CASES, ids=[c[0] for c in REUSE_CASES])
def test_threshold_runs_each_torque_pair_once_and_equals_the_plain_search(name, x, gamma) -> None:
    # the bisection's first midpoint is λ = 1; where its torques are the optimum's to the bit, the
    # optimum's run is reused, not repeated. The result must equal the search with the default
    # simulation exactly (a repeated MuJoCo run with the same inputs gives the same bits), the
    # count of evaluated λ (runs) included
    calls: list[tuple[float, float]] = []

    def counting(p, x_, g, M1, M2, settings):
        calls.append((M1, M2))
        return simulate_static(p, x_, g, M1, M2, settings=settings, with_provenance=False)

    th = find_threshold(FIG2, x, gamma, simulate=counting)
    opt = max_friction(FIG2, x, gamma)
    same = (float(opt.M1), float(opt.M2)) == torques_on_path(FIG2, x, gamma, 1.0)
    assert same is (name == "lambda1-is-optimum"), "the case is what its id says"
    assert len(calls) == len(set(calls)), f"{name}: a torque pair was simulated twice"
    assert len(calls) == th.runs, f"{name}: runs counts the torque pairs simulated, each once"
    assert calls[0] == (float(opt.M1), float(opt.M2)), "the optimum is the first run"
    assert th == find_threshold(FIG2, x, gamma), "same threshold with the default simulation"


def test_section_runs_are_made_once_and_failures_replayed(monkeypatch: pytest.MonkeyPatch) -> None:
    made: list[float] = []
    real = friction.simulate_static

    def counted(p, x, gamma, M1, M2, **kw):
        made.append(x)
        if x > 0:
            raise ModelError("no pre-load reaches N*")
        return real(p, x, gamma, M1, M2, **kw)

    monkeypatch.setattr(friction, "simulate_static", counted)
    runs = friction.StaticRuns()
    curve = Curve("heavy", HEAVY, 1)
    first = friction._agreement_row(curve, -0.042, "chosen", runs)
    again = friction._agreement_row(curve, -0.042, "chosen", runs)
    assert first == again and first.status is Status.OK and made == [-0.042], "an equal run is reused"
    for _ in range(2):
        failed = friction._agreement_row(curve, 0.042, "chosen", runs)
        assert failed.status is Status.NO_STATIC_START and failed.message == "no pre-load reaches N*"
    assert made == [-0.042, 0.042], "a failed run is not retried"
    other = friction._agreement_row(curve, -0.042, "default", runs)
    assert made == [-0.042, 0.042, -0.042] and other.settings == "default", "other settings are another run"


def _nan_threshold() -> static_sim.Threshold:
    """An undetermined threshold (NaN bracket), as find_threshold reports one."""
    nan = math.nan
    return static_sim.Threshold(x=-0.042, gamma=1, regime="FRICTION_EDGE_M2", path="M1", F_star=1.0,
                                N_star=2.0, lam_optimum=1.0, lam_stick=nan, lam_slip=nan, F_sustained=nan,
                                F_threshold_rigid=1.0, ratio=nan, held_sticks=False, optimum_sticks=False,
                                optimum_F_over_muN=nan, runs=3)


def test_threshold_row_writes_non_finite_numbers_as_strings() -> None:
    d = ThresholdRow("heavy", "default", _nan_threshold()).to_dict()
    assert d["curve"] == "heavy" and d["settings"] == "default" and d["runs"] == 3
    assert d["ratio"] == d["lam_stick"] == "nan", "as to_jsonable writes them (JSON and CSV)"


def test_foot_positions_are_feasible_and_span_the_reach() -> None:
    xs = foot_positions(HEAVY, 1, 15)
    assert len(xs) == 15 and np.all(np.abs(xs) < HEAVY.x_star)
    assert xs[0] < -0.8 * HEAVY.x_star and xs[-1] > 0.8 * HEAVY.x_star, "across (-x*, x*)"


@pytest.mark.slow
def test_sweep_meets_the_agreement_targets(slow_scale: str) -> None:
    """The agreement targets: |F/F*-1|, |N/N*-1| <= 1e-4 at the optimum, threshold within 0.2 %."""
    kwargs = ({"full": True} if slow_scale == "full"
              else {"select": "heavy|Fig4", "threshold_points": 1, "with_default": False})
    result = friction.run(points=15, **kwargs)
    s = result["summary"]["chosen"]
    assert s["diverged"] == 0 and s["no_static_start"] == 0 and s["stuck_at_optimum"] == s["cases"] >= 60
    assert s["max_abs_rel_err_F"] <= 1e-4 and s["max_abs_rel_err_N"] <= 1e-4
    assert s["threshold_undetermined"] == 0
    assert 0.998 <= s["min_lam_stick"] and s["max_lam_slip"] <= 1.002
    assert s["box_vertex_cases"] >= 1 and s["box_vertex_all_stick"] and s["box_vertex_max_F_over_muN"] < 1


def _csv(path) -> list[dict[str, str]]:
    return list(csv.DictReader(line for line in path.open() if not line.startswith("#")))


def _f(v: str) -> float:
    try:
        return float(v)
    except ValueError:
        return math.nan


def _worst(values) -> float:
    finite = [abs(v) for v in values if math.isfinite(v)]
    return max(finite) if finite else math.nan


def _group_verdict(verdicts: set[str]) -> str:
    return "failed" if "failed" in verdicts else ("not judged" if verdicts <= {"not judged"} else "passed")


def _regroup(rows: list[dict[str, str]]) -> dict[tuple[str, str], list[dict[str, str]]]:
    groups: dict[tuple[str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["curve"], r["settings"]), []).append(r)
    return groups


def _agreement_by_curve(full: list[dict[str, str]]) -> list[dict[str, float | str]]:
    """agreement.csv grouped from its text alone, as the page grouped it before the experiment did."""
    out = []
    for (curve, settings), g in _regroup(full).items():
        ok = [r for r in g if r["status"] == "ok"]
        out.append({"curve": curve, "settings": settings, "feet": len(g),
                    "held": sum(r["sticks"] == "True" for r in ok),
                    "diverged": sum(r["status"].startswith("diverged") for r in g),
                    "F_star_max": max(_f(r["F_star"]) for r in g),
                    "worst_abs_rel_err_F": _worst(_f(r["rel_err_F"]) for r in ok),
                    "worst_abs_rel_err_N": _worst(_f(r["rel_err_N"]) for r in ok),
                    "max_slip_speed": _worst(_f(r["slip_speed"]) for r in ok),
                    "max_penetration": _worst(_f(r["penetration"]) for r in ok),
                    "verdict": _group_verdict({r["verdict"] for r in g})})
    return out


def _thresholds_by_curve(full: list[dict[str, str]]) -> list[dict[str, float | str]]:
    out = []
    for (curve, settings), g in _regroup(full).items():
        fin = [r for r in g if math.isfinite(_f(r["lam_stick"])) and math.isfinite(_f(r["lam_slip"]))]
        out.append({"curve": curve, "settings": settings, "cases": len(g), "undetermined": len(g) - len(fin),
                    "box_vertex_cases": sum(r["regime"] == "BOX_VERTEX" for r in g),
                    "min_lam_stick": min((_f(r["lam_stick"]) for r in fin), default=math.nan),
                    "max_lam_slip": max((_f(r["lam_slip"]) for r in fin), default=math.nan),
                    "worst_abs_ratio_err": _worst(_f(r["ratio"]) - 1 for r in g),
                    "verdict": _group_verdict({r["verdict"] for r in g})})
    return out


def _same_rows(written: list[dict[str, str]], expected: list[dict[str, float | str]]) -> None:
    """The written group CSV equals the recomputation: text cells equal, numbers equal to the bit
    (the CSV writes a float's repr, which reads back exactly), NaN where the recomputation has NaN."""
    assert [list(r) for r in written] == [list(e) for e in expected], "the same columns, in order"
    for w, e in zip(written, expected, strict=True):
        for k, v in e.items():
            if isinstance(v, str):
                assert w[k] == v, (k, w, e)
            else:
                got = float(w[k])
                assert got == v or (math.isnan(got) and math.isnan(v)), (k, w[k], v)


def _agreement(curve: str, settings: str, *, status=Status.OK, sticks=True, err=0.0, F_star=10.0,
               message=None) -> AgreementRow:
    nan = math.nan
    ran = status is Status.OK
    return AgreementRow(curve, settings, -0.042, 1, "FRICTION_EDGE_M2", HEAVY, 1.0, 2.0, 0.99, F_star, 5.0,
                        F_star, 5.0, F_star * (1 + err) if ran else nan, 5.0 if ran else nan,
                        err if ran else nan, -err / 2 if ran else nan, 0.0 if ran else nan, sticks and ran,
                        1e-9 if ran else nan, 2e-6 if ran else nan, status, message)


def test_group_csvs_are_the_plain_regrouping_of_the_full_csvs(tmp_path) -> None:
    # two curves × two settings with a failed row, a diverged and an unstarted run, groups whose
    # rows are all baselines, an undetermined threshold and a box vertex: the experiment's group
    # CSVs (written from its typed rows) equal a plain recomputation from the full CSVs' text
    from legval.experiments.common.provenance import provenance, write_csv

    bad = friction.TARGETS["rel_err_F"] * 10
    rows = [_agreement("a", "chosen"), _agreement("a", "chosen", err=bad, F_star=12.0),
            _agreement("a", "default", status=Status.DIVERGED, message="NaN in qacc"),
            _agreement("a", "default", sticks=False), _agreement("b", "chosen", err=1e-12),
            _agreement("b", "default", err=-3e-3),
            _agreement("b", "default", status=Status.NO_STATIC_START, message="no pre-load")]
    determined = dataclasses.replace(_nan_threshold(), lam_stick=0.9999, lam_slip=1.0003, ratio=1.00002)
    vertex = dataclasses.replace(determined, regime="BOX_VERTEX", lam_stick=1.2, lam_slip=1.4, ratio=0.9)
    ths = [ThresholdRow("a", "chosen", determined), ThresholdRow("a", "chosen", _nan_threshold()),
           ThresholdRow("b", "chosen", vertex), ThresholdRow("b", "default", determined)]
    prov = provenance({})
    write_csv(tmp_path / "agreement.csv", [r.to_dict() for r in rows], friction._CSV_FIELDS, prov, "f.json")
    th_fields = ["curve", "settings", *(f.name for f in dataclasses.fields(static_sim.Threshold)), "verdict"]
    write_csv(tmp_path / "thresholds.csv", [t.to_dict() for t in ths], th_fields, prov, "f.json")
    write_csv(tmp_path / "a.csv", friction.agreement_groups(rows), friction.AGREEMENT_GROUP_FIELDS, prov,
              "f.json")
    write_csv(tmp_path / "t.csv", friction.threshold_groups(ths), friction.THRESHOLD_GROUP_FIELDS, prov,
              "f.json")
    agreement = _agreement_by_curve(_csv(tmp_path / "agreement.csv"))
    _same_rows(_csv(tmp_path / "a.csv"), agreement)
    _same_rows(_csv(tmp_path / "t.csv"), _thresholds_by_curve(_csv(tmp_path / "thresholds.csv")))
    # the cases are what they say: a failed, a passed and a baseline group; counts by status
    assert [g["verdict"] for g in agreement] == ["failed", "not judged", "passed", "not judged"]
    assert [(g["feet"], g["held"], g["diverged"]) for g in agreement] == [(2, 2, 0), (2, 0, 1), (1, 1, 0),
                                                                           (2, 1, 0)]


def test_a_callers_curve_is_run_as_given() -> None:
    """``friction.run(cases=...)`` runs a caller's curve and nothing else: a leg not among the
    sweep's curves (μ = 0.35, h = 0.22 m), at the 3 feet ``foot_positions`` spreads, against that
    leg's own optimum; its feet held within the agreement target 1e-4 (measured ≤ 3e-10)."""
    mine = Curve("mine", LegParams.uniform_rods(0.15, 0.18, mu=0.35, h=0.22, M1max=43.0, M2max=9.0), 1)
    result = friction.run(points=3, threshold_points=0, with_default=False, cases=[mine])
    rows = result["agreement"]
    assert [r.curve for r in rows] == ["mine"] * 3 and [c["label"] for c in result["curves"]] == ["mine"]
    xs = foot_positions(mine.params, 1, 3)
    assert_allclose([r.x for r in rows], xs, rtol=0, atol=0)
    assert_allclose([r.F_star for r in rows], [float(max_friction(mine.params, x, 1).F) for x in xs],
                    rtol=1e-12)
    assert all(r.sticks and abs(r.rel_err_F) <= 1e-4 for r in rows)
    with pytest.raises(InvalidParameterError, match="cases must be a list of friction.Curve"):
        friction.run(points=3, cases=[mine.params])
