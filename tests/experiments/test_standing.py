"""simulate_standing (the public API) vs the theory of Beletsky & Golubitskaya §1–§3."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.experiments.biped.standing import measured_period, ode_trajectory
from legval.experiments.common.rows import Status, row_dict
from legval.sim.biped import StandingResult, lower_equilibrium, predicted_forces, simulate_standing
from legval.theory import standing
from legval.theory.errors import InvalidParameterError, LiftOffAtStartError, ModelError
from legval.theory.standing import BipedParams

#: portrait а (r < j, δ < 1), scaled small so that a period is 0.51 s
SMALL_A = BipedParams(10.0, 0.125, 0.15625, 0.03125, 0.1875)
#: portrait г (r > j, δ < 1, (2.6) holds), period 1.9 s
PORTRAIT_G = BipedParams(10.0, 0.5, 2.5, 0.475, 0.9)
AMPLITUDE = 0.2  # rad below theta1


@pytest.fixture(scope="module")
def oscillation() -> StandingResult:
    """Two periods about the lower equilibrium of SMALL_A (≈ 1.1 s simulated)."""
    j, delta, h = SMALL_A.nondimensional()
    period = standing.period_lower(j, delta, h, AMPLITUDE) * SMALL_A.time_scale
    return simulate_standing(SMALL_A, lower_equilibrium(SMALL_A) - AMPLITUDE, 0.0, 2.1 * period)


def test_portraits_of_the_parameter_sets() -> None:
    assert standing.classify(*SMALL_A.nondimensional()) is standing.Portrait.A
    assert standing.classify(*PORTRAIT_G.nondimensional()) is standing.Portrait.G


def test_normal_and_tangential_force_follow_the_theory(oscillation: StandingResult) -> None:
    rz, ry = predicted_forces(SMALL_A, oscillation.theta, oscillation.omega)
    # measured max |dR_z| = 6.1e-7, |dR_y| = 2.1e-6 over these 2 periods (leg_mass/M = 1e-3, the soft
    # contact of a light foot); 2e-5 bounds them 10x (the agreement target is 0.01)
    assert_allclose(oscillation.Rz, rz, atol=2e-5, err_msg="R_z (units Mg) vs (1.8) at the measured state")
    assert_allclose(oscillation.Ry, ry, atol=2e-5, err_msg="R_y (units Mg) vs theory at the measured state")
    assert oscillation.Rz.min() > 0.5, "the run stays well inside R_z > 0"
    # the printed (1.8), +θ'²(h + j cos θ), is off by 0.15 Mg on this run (docs/errata.md)
    j, delta, h = SMALL_A.nondimensional()
    w = oscillation.omega * SMALL_A.time_scale
    c = np.cos(oscillation.theta)
    printed = (j * (j - 1) + j * c * (h + c) + w**2 * (h + j * c)) / (
        j * np.asarray(standing.Phi(oscillation.theta, j, delta, h)))
    assert np.max(np.abs(oscillation.Rz - printed)) > 0.1, "the simulation tells the printed (1.8) apart"
    assert oscillation.liftoff_time is None and oscillation.slip_time is None


def test_theta_follows_the_equation_of_motion(oscillation: StandingResult) -> None:
    theta, _ = ode_trajectory(SMALL_A, oscillation.theta[0], 0.0, oscillation.t)
    # measured max |dtheta| = 0.07 % of the amplitude over these 2 periods (halves with dt: MuJoCo's
    # first-order integrator); 0.5 % bounds it 7x, the agreement target is 1 % over 5 periods
    assert_allclose(oscillation.theta, theta, atol=0.005 * AMPLITUDE, err_msg="theta(t) vs ODE (1.2) (rad)")


def test_period_matches_the_quadrature(oscillation: StandingResult) -> None:
    j, delta, h = SMALL_A.nondimensional()
    exact = standing.period_lower(j, delta, h, AMPLITUDE) * SMALL_A.time_scale
    sim, n = measured_period(oscillation.t, oscillation.theta, lower_equilibrium(SMALL_A))
    assert n >= 1
    # measured -2.6e-6 relative (portrait а); 1e-4 bounds it 40x (the agreement target is 0.5 %); the
    # linear period (2.3) is 1.0 % off at this amplitude, so the check resolves the amplitude effect
    assert_allclose(sim, exact, rtol=1e-4, err_msg="oscillation period (s) vs quadrature of (1.4)")
    linear = standing.period_lower_linear(j, delta, h) * SMALL_A.time_scale
    assert abs(sim - linear) > 5 * abs(sim - exact), "the amplitude effect (vs (2.3)) is resolved"


def test_feedback_share_and_hip_drift(oscillation: StandingResult) -> None:
    # measured 5.1e-6 (portrait а, leg_mass/M = 1e-3); 5e-5 flags a servo that fights the formula
    assert oscillation.feedback_share < 5e-5
    assert oscillation.hip_drift < 1e-12  # measured 5e-19 m
    assert oscillation.provenance["versions"]["mujoco"] != "not installed"


def test_liftoff_time_matches_the_first_zero_of_rz() -> None:
    params = SMALL_A.replace(mu=500.0)  # friction high enough not to slip before lifting off
    j, delta, h = params.nondimensional()
    theta0, w0 = -math.pi / 2, 0.5  # nondimensional start: R_z(0) = 0.46
    theory = standing.liftoff(j, delta, h, theta0, w0).to_si(params)
    assert theory.t is not None
    r = simulate_standing(params, theta0, float(standing.to_si(params, omega=w0).omega), theory.t + 0.01)
    assert r.liftoff_time is not None and r.separated
    # measured -0.08 ms (soft contact, time constant 0.5 ms); the agreement target is max(2 ms, 1 %)
    assert abs(r.liftoff_time - theory.t) < max(2e-3, 0.01 * theory.t), (r.liftoff_time, theory.t)


def test_runs_are_deterministic() -> None:
    a = simulate_standing(SMALL_A, -3.0, 0.4, 0.02)
    b = simulate_standing(SMALL_A, -3.0, 0.4, 0.02)
    for field in ("t", "theta", "omega", "Rz", "Ry"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field), err_msg=field)


def test_bad_input_is_refused_before_simulating() -> None:
    with pytest.raises(LiftOffAtStartError, match="R_z"):
        simulate_standing(SMALL_A, -math.pi / 2, 30.0, 0.1)          # R_z(0) = -9.3
    j, delta, h = PORTRAIT_G.nondimensional()
    critical = float(standing.critical_points(j, delta, h)[0])
    with pytest.raises(LiftOffAtStartError, match="Phi"):
        simulate_standing(PORTRAIT_G, critical, 0.0, 0.1)             # Phi(theta*) = 0 (2.1)
    with pytest.raises(InvalidParameterError, match="J_C"):
        simulate_standing(BipedParams(10.0, 0.5, -0.5, 0.1, 0.7), -3.0, 0.0, 0.1)   # j = 0.8 < 1
    with pytest.raises(InvalidParameterError, match="leg_mass"):
        simulate_standing(SMALL_A.replace(leg_mass=0.0), -3.0, 0.0, 0.1)
    with pytest.raises(InvalidParameterError, match="duration"):
        simulate_standing(SMALL_A, -3.0, 0.0, 0.0)
    with pytest.raises(ModelError, match="H="):
        simulate_standing(SMALL_A.replace(H=0.015), -3.0, 0.0, 0.1)  # the foot cannot reach the floor


@pytest.mark.slow
def test_five_periods_in_portraits_a_and_g(slow_scale: str) -> None:
    """The agreement targets over 5 periods: theta within 1 % of the amplitude, period 0.5 %, R_z 0.01."""
    cases = [SMALL_A] if slow_scale == "reduced" else [SMALL_A, PORTRAIT_G]
    for params in cases:
        j, delta, h = params.nondimensional()
        exact = standing.period_lower(j, delta, h, AMPLITUDE) * params.time_scale
        theta0 = lower_equilibrium(params) - AMPLITUDE
        r = simulate_standing(params, theta0, 0.0, 5.05 * exact)
        theta, _ = ode_trajectory(params, theta0, 0.0, r.t)
        rz, _ = predicted_forces(params, r.theta, r.omega)
        sim, n = measured_period(r.t, r.theta, lower_equilibrium(params))
        assert n >= 4
        assert_allclose(r.theta, theta, atol=0.01 * AMPLITUDE, err_msg="theta over 5 periods")
        assert_allclose(sim, exact, rtol=5e-3, err_msg="period")
        assert_allclose(r.Rz, rz, atol=0.01, err_msg="R_z over 5 periods")


def test_case_contact_refines_only_the_chosen_step_of_oscillation_runs() -> None:
    """Oscillation runs on the chosen step get the step that keeps MuJoCo's θ step error within
    STEP_ERROR_SHARE of the target; named steps (dt0.5ms) and lift-off runs keep theirs."""
    from legval.experiments.biped import standing as exp
    from legval.sim.discretization import step_error

    cases = {(c.name, c.amplitude, c.contact): c for c in exp.oscillation_cases(False)}
    assert exp.case_contact(cases["a-small", 0.2, "chosen"]).timestep == 1e-4   # 0.10 % at 0.1 ms
    assert exp.case_contact(cases["a-small", 0.2, "dt0.5ms"]).timestep == 5e-4
    narrow = cases["g-narrow", 0.1, "chosen"]
    contact = exp.case_contact(narrow)
    assert contact.timestep < 1e-4, "g-narrow's 2.2 % at 0.1 ms needs a finer step"
    assert contact.solref == exp.CONTACTS["chosen"].solref, "only the step changes"
    budget = exp.STEP_ERROR_SHARE * exp.THETA_TARGET * narrow.amplitude
    assert step_error(narrow.params, narrow.theta0, 0.0, narrow.duration, contact.timestep) <= budget
    lift = exp.liftoff_cases(False)[0]
    assert exp.case_contact(lift).timestep == 1e-4


@pytest.mark.slow
def test_five_periods_near_a_critical_angle(slow_scale: str) -> None:
    """g-narrow (portrait г, Φ(θ₁°) = 0.054), amplitude 0.1 rad, 5 periods on the refined step: the
    agreement targets (at the fixed 0.1 ms step θ is 2.2 % off, all of it MuJoCo's step error)."""
    from legval.experiments.biped import standing as exp

    case = next(c for c in exp.oscillation_cases(False) if c.name == "g-narrow" and c.contact == "chosen")
    row = exp.evaluate(case)
    assert isinstance(row, exp.OscillationRow)
    assert row.status is Status.OK and row.liftoff_time_s is None
    # measured at dt = 21 µs: θ 0.50 % (target 1 %), of which the predicted step error 0.49 % and
    # MuJoCo vs the scheme 0.024 %; period +1.1e-4 (target 5e-3); R_z 7.8e-4 Mg (target 0.01)
    assert row.theta_err_over_amplitude < exp.THETA_TARGET
    assert row.theta_err_vs_euler_over_amplitude < 0.1 * exp.THETA_TARGET
    assert abs(row.period_rel_err) < 5e-3 and row.Rz_err_max < 0.01
    assert row.theta_step_err_at_named_dt > exp.THETA_TARGET, "the fixed 0.1 ms step alone misses it"


def test_rows_are_frozen_and_write_only_the_fields_they_hold() -> None:
    """evaluate's rows are frozen; the writers get every field, except that a failed run's row leaves
    out the attempt fields it never reached (preloaded, mujoco_warnings, ...) and an ok row the
    error it does not have; the status is written as its text."""
    from legval.experiments.biped import standing as exp

    case = exp.liftoff_cases(False)[0]
    head = {"kind": case.kind, "runner": "loop", "set": case.name, "theta0_rad": case.theta0,
            "omega0_rad_s": case.omega0, "mu": case.params.mu, "leg_mass_ratio": 1e-3, "leg_weight": False,
            "amplitude_rad": math.nan, "j": 1.0, "delta": 0.1, "h": 0.5, "portrait": "a", "contact": "chosen",
            "timestep_s": 1e-4, "integrator": "implicitfast", "cone": "elliptic", "impratio": 1.0,
            "solref_timeconst_s": 5e-4}
    failed = exp.StandingRow(**head, status=Status.FAILED, error="no step meets the budget")
    with pytest.raises(dataclasses.FrozenInstanceError):
        failed.status = Status.OK  # type: ignore[misc]
    assert exp._as_dict(failed) == {**head, "status": "failed", "error": "no step meets the budget",
                                    "verdict": "failed"}  # a failed run fails, whatever its contact
    assert set(row_dict(failed)) == {f.name for f in dataclasses.fields(exp.StandingRow)}
    assert f"{failed.status}" == "failed" and json.dumps(failed.status) == '"failed"'
    ok = exp.SlipRow(**head, status=Status.OK, preloaded=True, mujoco_warnings=0, mujoco_warning="",
                     feedback_share=0.0, hip_drift_m=0.0, penetration0_m=0.0, max_penetration_m=0.0,
                     foot_slide_m=0.0, liftoff_time_s=None, slip_time_s=None, sim_end_s=0.1,
                     Rz_err_max=0.0, Ry_err_max=0.0, slip_theory_s=None, slip_err_s=None)
    written = exp._as_dict(ok)
    assert "error" not in written and "preload_error" not in written
    assert written["liftoff_time_s"] is None and written["slip_err_s"] is None, "None results stay"


def test_failed_runs_are_bare_rows(monkeypatch) -> None:
    """No contact step, or neither start simulates: evaluate returns a StandingRow with status
    failed and the error; the attempt's fields are in the row only once it got that far."""
    from legval.experiments.biped import standing as exp

    case = exp.liftoff_cases(False)[0]

    def refuse(*args, **kwargs):
        raise InvalidParameterError("refused")

    monkeypatch.setattr(exp, "case_contact", refuse)
    row = exp.evaluate(case)
    assert type(row) is exp.StandingRow and row.status is Status.FAILED and row.error == "refused"
    assert row.preloaded is None and "preloaded" not in exp._as_dict(row)
    monkeypatch.undo()
    monkeypatch.setattr(exp, "simulate_standing", refuse)
    row = exp.evaluate(case)
    assert type(row) is exp.StandingRow and row.status is Status.FAILED
    written = exp._as_dict(row)
    assert {k: written[k] for k in ("status", "error", "preloaded", "preload_error", "mujoco_warnings")} == {
        "status": "failed", "error": "refused", "preloaded": False, "preload_error": "refused",
        "mujoco_warnings": 0}
    assert exp.summarize([row])["chosen"]["failed_runs"] == 1


def test_cli_writes_tables_with_provenance(tmp_path, monkeypatch) -> None:
    """``legval standing`` end to end on two short cases (the case lists are cut down, the code
    path is the real one): CSVs, JSON with provenance and contact settings, figures."""
    import json

    from legval.experiments import commands as cli
    from legval.experiments.biped import standing as exp

    lift = exp.liftoff_cases(False)[:1]   # 24 ms lift-off run
    osc = [dataclasses.replace(c, duration=1.6 * c.duration / 5.05) for c in exp.oscillation_cases(False)[:1]]
    monkeypatch.setattr(exp, "oscillation_cases", lambda full: osc)
    monkeypatch.setattr(exp, "liftoff_cases", lambda full: lift)
    monkeypatch.setattr(exp, "slip_cases", lambda full: [])
    monkeypatch.setattr(exp, "legmass_cases", lambda full: [])
    assert cli.main(["standing", "--out", str(tmp_path), "--jobs", "1", "--quiet"]) == 0
    payload = json.loads((tmp_path / "standing.json").read_text())
    assert payload["provenance"]["versions"]["mujoco"] != "not installed"
    assert payload["provenance"]["contacts"]["chosen"]["timestep"] == 1e-4
    for name in ("oscillation.csv", "liftoff.csv", "theta_Rz.png", "phase_plane.png", "liftoff.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    # every row names its runner, and it is the loop: the lift-off row's time is that of
    # simulate_standing (sim.biped.run) on the same case, to the bit
    import csv

    for name in ("oscillation.csv", "liftoff.csv"):
        with open(tmp_path / name, newline="") as fh:
            rows = csv.DictReader(line for line in fh if not line.startswith("#"))  # past the provenance
            assert [r["runner"] for r in rows] == ["loop"], name
    case = lift[0]
    direct = exp.simulate_standing(case.params, case.theta0, case.omega0, case.duration,
                                   contact=exp.case_contact(case), leg_weight=case.leg_weight)
    (row,) = [r for r in payload["rows"] if r["kind"] == "liftoff"]
    assert row["liftoff_time_s"] == direct.liftoff_time, "the lift-off row was not made by the loop"
    chosen = payload["summary"]["chosen"]
    # the agreement targets (these cases over 5 periods in the quick run: theta 0.07 %, R_z 2.7e-7 Mg;
    # lift-off -0.03 ms)
    assert chosen["theta_err_over_amplitude_max"] < 0.01
    assert chosen["Rz_err_max"] < 0.01
    assert chosen["liftoff_within_tolerance"] is True


def test_a_caller_passes_its_own_cases_in(tmp_path) -> None:
    """The one batch path runs the cases it is given (no monkeypatching of the module): one slip case
    gives one row and one slip.csv row; cases that are not the experiment's are refused before any run."""
    from legval.experiments.biped import standing as exp
    from legval.theory.errors import InvalidParameterError

    one = exp.slip_cases(False)[:1]
    payload = exp.run_experiment(tmp_path, cases=one, workers=1, quiet=True)
    assert len(payload["rows"]) == 1 and payload["rows"][0]["kind"] == "slip"
    assert len((tmp_path / "slip.csv").read_text().strip().splitlines()) == 3  # provenance, header, row
    for bad in ([], ["a case"], 3):
        with pytest.raises(InvalidParameterError, match="cases"):
            exp.run_experiment(tmp_path / "bad", cases=bad)
    assert not (tmp_path / "bad").exists()
