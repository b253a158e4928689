"""``legval robot-leg`` on the shipped quadruped and on a test MJCF: its files carry the numbers of
:meth:`RobotLeg.max_friction` and of the simulation, and bad input is one typed line, exit code 2."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from legval import RobotLeg
from legval.experiments.commands import main
from legval.models import model_path

ROBOTS = Path(__file__).resolve().parents[1] / "models" / "robots"


def _rows(path: Path) -> list[dict[str, str]]:
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# provenance: git ")
    return list(csv.DictReader(lines[1:]))


def test_robot_leg_on_the_shipped_quadruped(tmp_path: Path) -> None:
    xml = model_path("quadruped_leg.xml")
    code = main(["robot-leg", xml, "--foot", "FR", "--points", "21", "--sim-points", "2", "--out",
                 str(tmp_path), "--quiet"])
    assert code == 0
    payload = json.loads((tmp_path / "robot_leg.json").read_text())
    for name in ("traction_curves.csv", "simulated.csv", "thresholds.csv", "robot_leg.png", "robot_leg.svg"):
        assert (tmp_path / name).stat().st_size > 0, name
    assert payload["provenance"]["versions"]["mujoco"] and len(payload["provenance"]["mjcf_sha256"]) == 64
    leg = RobotLeg.from_mjcf(xml, foot="FR")
    assert payload["leg"]["hip_joint"] == leg.hip_joint and payload["leg"]["mass"] == leg.mass
    # the curve is max_friction's, both directions, with and without the weight cap (same code: exact
    # up to the decimal text of the CSV, repr round-trips floats)
    curve = _rows(tmp_path / "traction_curves.csv")
    assert len(curve) == 21 * 4
    for r in curve[:: 7]:
        nm = leg.mass * leg.binding.gravity if r["cap"] == "weight" else None
        o = leg.max_friction(float(r["x_m"]), direction=int(r["direction"]), n_max=nm, errors="report")
        F = float(r["F_N"])
        assert (math.isnan(F) and math.isnan(float(o.F))) or F == float(o.F)
        if r["cap"] == "weight" and r["feasible"] == "True":
            assert float(r["N_N"]) <= nm * (1 + 1e-12)
    sims = _rows(tmp_path / "simulated.csv")
    assert {(r["direction"], r["contact"]) for r in sims} == {(d, c) for d in ("1", "-1")
                                                              for c in ("legval", "shipped")}
    legval = [r for r in sims if r["contact"] == "legval"]
    assert len(legval) == 4 and all(r["sticks"] == "True" for r in legval)
    # held at λ = 1 − 1e-10 on a friction edge: F within 1e-9 of F* (see tests/sim/test_robot_leg_hold.py)
    assert max(abs(float(r["F_rel_err"])) for r in legval) <= 1e-9
    ths = _rows(tmp_path / "thresholds.csv")
    lv = [t for t in ths if t["contact"] == "legval"]
    assert len(lv) == 2 and all(float(t["lam_stick"]) <= 1 <= float(t["lam_slip"]) for t in lv)


def test_robot_leg_json_and_a_site_foot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A site foot has its point-foot curve; its simulated points and thresholds are the small sphere's
    (SITE_RADIUS, centred at the site) against that round foot's own optimum, held to the tolerances
    of tests/sim/test_robot_leg_site.py (F within 1e-9 of F*: λ = 1 − 1e-10 on a friction edge)."""
    from legval.sim.robot_leg import SITE_RADIUS

    xml = ROBOTS / "quadruped_offset.xml"
    code = main(["robot-leg", str(xml), "--foot", "LF_toe", "--points", "5", "--sim-points", "1",
                 "--x-range=-0.05,0.05", "--json", "--out", str(tmp_path)])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["leg"]["foot_radius"] == 0.0
    payload = json.loads((tmp_path / "robot_leg.json").read_text())
    assert payload["case"]["simulated_foot_radius_m"] == SITE_RADIUS
    xs = np.array([float(r["x_m"]) for r in _rows(tmp_path / "traction_curves.csv")])
    assert xs.min() == -0.05 and xs.max() == 0.05
    sphere = RobotLeg.from_mjcf(xml, foot="LF_toe").sphere_foot(SITE_RADIUS)
    sims = _rows(tmp_path / "simulated.csv")
    legval = [r for r in sims if r["contact"] == "legval"]
    assert len(legval) == 2 and all(r["status"] == "ok" and r["sticks"] == "True" for r in legval)
    for r in legval:
        F_star = float(sphere.max_friction(float(r["x_m"]), direction=int(r["direction"])).F)
        assert float(r["F_star_N"]) == F_star, "F* of the row is the sphere foot's"
        assert abs(float(r["F_N"]) / F_star - 1) <= 1e-9
    ths = [t for t in _rows(tmp_path / "thresholds.csv") if t["contact"] == "legval"]
    assert len(ths) == 2 and all(float(t["foot_radius"]) == SITE_RADIUS for t in ths)
    assert all(float(t["lam_stick"]) <= 1 <= float(t["lam_slip"]) for t in ths)


def test_robot_leg_site_foot_from_the_command_line(tmp_path: Path) -> None:
    """``python -m legval robot-leg PATH --foot SITE``, as a user types it: exit 0, the files written."""
    import os
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[2]
    env = {**os.environ, "PYTHONPATH": str(root)}
    done = subprocess.run([sys.executable, "-m", "legval", "robot-leg", str(ROBOTS / "quadruped_offset.xml"),
                           "--foot", "LF_toe", "--points", "5", "--sim-points", "1", "--no-threshold",
                           "--out", str(tmp_path)], capture_output=True, text=True, env=env, cwd=tmp_path,
                          timeout=600, check=False)
    assert done.returncode == 0, done.stderr
    assert "legval_held: 2/2" in done.stdout, done.stdout
    import json

    payload = json.loads((tmp_path / "robot_leg.json").read_text())
    # the captions and the tables name the robot that ran, not legval's quadruped
    words = [*payload["captions"].values(), *(t["caption"] for t in payload["tables"])]
    assert len(words) == 4 and all("the leg in quadruped_offset.xml (foot lf_toe)" in w.lower()
                                   for w in words), words
    assert not any("legval's quadruped" in w for w in words), words


@pytest.mark.parametrize(("args", "words"), [
    (["/nonexistent/robot.xml", "--foot", "FR"], "existing file"),
    ([model_path("quadruped_leg.xml"), "--foot", "nose"], "no geom, site or body"),
    ([model_path("quadruped_leg.xml"), "--foot", "FR", "--pose", "FR_calf_joint=abc"], "--pose"),
    ([model_path("quadruped_leg.xml"), "--foot", "FR", "--pose", "crouch"], "crouch"),
    ([model_path("quadruped_leg.xml"), "--foot", "FR", "--x-range", "0.1"], "--x-range"),
    ([model_path("quadruped_leg.xml"), "--foot", "FR", "--x-range", "0.1,-0.1"], "--x-range"),
    ([model_path("quadruped_leg.xml"), "--foot", "FR", "--mu", "-1"], "mu"),
    ([model_path("quadruped_leg.xml"), "--foot", "FR", "--delta", "2"], "delta"),
    ([model_path("quadruped_leg.xml"), "--foot", "FR", "--points", "1"], "--points"),
], ids=["no-file", "no-foot", "pose-angle", "pose-key", "range-one", "range-reversed", "mu", "delta",
        "points"])
def test_bad_input_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str],
                               words: str) -> None:
    try:  # a number the command line cannot read is argparse's usage error (exit 2) at parse time
        rc = main(["robot-leg", *args, "--out", str(tmp_path), "--quiet"])
    except SystemExit as stop:
        rc = stop.code
    assert rc == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("legval: error:") and "\n" not in err and words in err, err
    assert not (tmp_path / "robot_leg.json").exists(), "refused before any output"


def test_bad_mjcf_is_a_model_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body>")
    assert main(["robot-leg", str(bad), "--foot", "FR", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("legval: error: MuJoCo cannot compile")


def test_without_path_runs_the_builtin_quadruped(tmp_path: Path) -> None:
    assert main(["robot-leg", "--points", "5", "--sim-points", "0", "--no-threshold", "--quiet",
                 "--out", str(tmp_path)]) == 0
    payload = json.loads((tmp_path / "robot_leg.json").read_text())
    assert payload["case"]["path"] == str(Path(model_path("quadruped_leg.xml")).resolve())
    assert payload["case"]["foot"] == "FR" and payload["simulated"] == []


def test_path_needs_a_foot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot-leg", str(ROBOTS / "quadruped_offset.xml"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("legval: error: --foot is required with PATH") and "\n" not in err


def test_video_shows_the_hold_and_the_slip(tmp_path: Path) -> None:
    """--video: phase 1 (the held optimum) ends with the foot where it started and F = F* (to 1e-9,
    as the hold tests); phase 2 (3 % past the rigid threshold) moves the foot by the 30 mm the
    video shows of a slip (or it loses contact on the way)."""
    from legval.experiments.leg.robot_video import SLIP_SHOWN, robot_leg_video
    from legval.sim.render import read_video

    leg = RobotLeg.from_mjcf(model_path("quadruped_leg.xml"), foot="FR")
    info = robot_leg_video(tmp_path / "v.mp4", leg, 0.0, hold=0.2, width=160, height=120, fps=20)
    frames, fps = read_video(info.path)
    assert frames.shape == (info.frames, 120, 160, 3) and fps == 20.0
    assert frames.reshape(len(frames), -1).std(axis=1).min() > 10, "a frame is blank"
    held, past = info.numbers
    assert held["displacement"] == 0.0 or abs(held["displacement"]) <= 1e-9
    assert abs(held["F"] / held["F_star"] - 1) <= 1e-9
    assert abs(past["displacement"]) >= SLIP_SHOWN or past["N"] == 0.0
    out = tmp_path / "o"
    assert main(["robot-leg", "--points", "5", "--sim-points", "0", "--no-threshold", "--quiet", "--out",
                 str(out), "--video", str(out / "v.mp4"), "--video-size", "160x120"]) == 0
    assert (out / "v.mp4").stat().st_size > 0


def test_report_headline_rows_show_what_the_experiment_wrote(tmp_path: Path) -> None:
    """The report's robot-leg rows are the numbers and verdicts of robot_leg.json, read back from it:
    the held count, the worst |F/F* − 1| and the threshold bracket under legval's contact settings;
    the verdicts agree with the rows the experiment wrote (targets: 1e-4, λ in [0.998, 1.002]) and the
    page follows the verdict the file's headline holds (a flipped one shows as a fail)."""
    from legval.experiments.common.targets import HEADLINE_KEY
    from legval.experiments.page.headline import figures, lookup
    from legval.experiments.page.render import SectionResult, SectionStatus, headline_html

    assert main(["robot-leg", "--points", "21", "--sim-points", "2", "--out", str(tmp_path), "--quiet"]) == 0
    payload = json.loads((tmp_path / "robot_leg.json").read_text())
    s = payload["summary"]
    data = {"robot-leg/robot_leg.json": payload}
    rows = [f for f in figures({"robot-leg": data}) if f.section == "robot-leg"]
    assert len(rows) == 3
    held, err, lam = rows
    assert held.values == (s["legval_held_count"],) and held.count == s["legval_runs"] == 4
    assert err.values == (s["legval_max_abs_F_rel_err"],)
    assert lam.values == tuple(s["legval_threshold_lambda_range"])
    for f in rows:  # each number names where it was read
        assert f.values == tuple(float(lookup(data, src)) for src in f.sources)
    sims = [r for r in _rows(tmp_path / "simulated.csv") if r["contact"] == "legval"]
    assert s["legval_holds_F_star"] == all(r["sticks"] == "True" and abs(float(r["F_rel_err"])) <= 1e-4
                                           for r in sims)
    ths = [t for t in _rows(tmp_path / "thresholds.csv") if t["contact"] == "legval"]
    assert s["legval_threshold_within_target"] == all(
        0.998 <= float(t["lam_stick"]) <= 1 <= float(t["lam_slip"]) <= 1.002 for t in ths)
    assert held.passed is s["legval_holds_F_star"] and lam.passed is s["legval_threshold_within_target"]

    def page(targets: list) -> str:
        result = SectionResult("robot-leg", "robot leg", "legval robot-leg", SectionStatus.OK,
                               data={"robot-leg/robot_leg.json": {**payload, HEADLINE_KEY: targets}})
        return headline_html([result], "", {})

    html = page(payload[HEADLINE_KEY])
    assert f"{s['legval_held_count']}/{s['legval_runs']}" in html
    assert "robot-leg/robot_leg.json#summary.legval_threshold_lambda_range.1" in html
    # on legval's quadruped both verdicts hold (tests/sim/test_robot_leg_hold.py): the rows pass
    assert s["legval_holds_F_star"] and s["legval_threshold_within_target"]
    first = payload[HEADLINE_KEY][0]  # the held count's verdict, as the experiment wrote it
    flipped = page([{**first, "verdict": "failed" if first["verdict"] == "passed" else "passed"},
                    *payload[HEADLINE_KEY][1:]])
    assert flipped.count("✗ fail") == html.count("✗ fail") + (1 if s["legval_holds_F_star"] else -1)


def test_engine_drake_adds_drakes_rows(tmp_path: Path) -> None:
    """``--engine drake``: Drake's holds beside MuJoCo's at the same positions, one row per preset in
    drake.csv, Drake's version in the provenance; each Drake row's rigid F is the one MuJoCo's row at
    the same position and direction has (same torques: held_torques; 1e-12, round-off of (1.20))."""
    pytest.importorskip("pydrake", reason="Drake is the optional extra legval[drake]")
    from legval.experiments.leg.robot import DRAKE_CONTACTS

    assert main(["robot-leg", "--points", "11", "--sim-points", "1", "--no-threshold", "--engine", "drake",
                 "--quiet", "--out", str(tmp_path)]) == 0
    payload = json.loads((tmp_path / "robot_leg.json").read_text())
    assert payload["provenance"]["versions"]["drake"] and not payload["drake"]["unreadable"]
    table = _rows(tmp_path / "drake.csv")
    assert [r["settings"] for r in table] == ["legval", "shipped"] + [f"drake-{c}" for c in DRAKE_CONTACTS]
    drake_sims = _rows(tmp_path / "drake_simulated.csv")
    mujoco_sims = {(r["x_m"], r["direction"]): r for r in _rows(tmp_path / "simulated.csv")
                   if r["contact"] == "legval"}
    assert len(drake_sims) == 2 * len(DRAKE_CONTACTS)
    for r in drake_sims:
        m = mujoco_sims[(r["x_m"], r["direction"])]
        assert r["status"] == "ok"
        assert abs(float(r["F_rigid_N"]) / float(m["F_rigid_N"]) - 1) < 1e-12


def test_engine_drake_on_a_site_foot_says_why(tmp_path: Path) -> None:
    """A file Drake's parser cannot read as MuJoCo does (a site foot) gives its reason, no Drake rows."""
    pytest.importorskip("pydrake", reason="Drake is the optional extra legval[drake]")
    assert main(["robot-leg", str(ROBOTS / "quadruped_offset.xml"), "--foot", "LF_toe", "--points", "5",
                 "--sim-points", "1", "--no-threshold", "--engine", "drake", "--quiet", "--out",
                 str(tmp_path)]) == 0
    payload = json.loads((tmp_path / "robot_leg.json").read_text())
    assert "<site>" in payload["drake"]["unreadable"] and payload["drake"]["simulated"] == []


def test_engine_drake_without_drake_names_the_extra(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """Without pydrake, ``--engine drake`` is one typed line naming pip install 'legval[drake]', exit 2,
    before any work."""
    from legval.sim import drake

    monkeypatch.setattr(drake, "available", lambda: False)
    assert main(["robot-leg", "--engine", "drake", "--out", str(tmp_path)]) == 2
    assert "legval[drake]" in capsys.readouterr().err
    assert not (tmp_path / "robot_leg.json").exists()


def test_nothing_simulated_is_not_judged(tmp_path: Path) -> None:
    """``--sim-points 0 --no-threshold`` simulates nothing: the hold and threshold verdicts are
    null (JSON) and the headline's targets "not judged", not a failure after 0 runs."""
    import json

    from legval.experiments.commands import main

    assert main(["robot-leg", "--points", "5", "--sim-points", "0", "--no-threshold", "--quiet",
                 "--out", str(tmp_path)]) == 0
    payload = json.loads((tmp_path / "robot_leg.json").read_text())
    s = payload["summary"]
    assert s["legval_runs"] == 0 and s["legval_holds_F_star"] is None
    assert s["legval_thresholds"] == 0 and s["legval_threshold_within_target"] is None
    assert [t["verdict"] for t in payload["headline"]] == ["not judged", "not judged"]
