"""``legval view``: one line and exit 2 without a display; bad parameters are one-line errors
before any window opens; the viewer's environment runs the analytic controller."""

from __future__ import annotations

import numpy as np
import pytest

from legval.experiments import commands as cli
from legval.experiments import view


def test_without_display_says_so_in_one_line(monkeypatch, capsys):
    monkeypatch.setattr(view.sys, "platform", "linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert cli.main(["view", "leg"]) == 2
    err = capsys.readouterr().err.strip()
    # the common one-line format of every command's errors
    assert len(err.splitlines()) == 1 and err.startswith("legval: error: ") and "display" in err, err


def test_unreachable_foot_is_reported_before_a_missing_display(monkeypatch, capsys):
    monkeypatch.setattr(view.sys, "platform", "linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert cli.main(["view", "leg", "--x", "1.0"]) == 2  # 1 m > l1 + l2: unreachable (1.24)
    err = capsys.readouterr().err.strip()
    assert err.startswith("legval: error: ") and "(1.24)" in err and "display" not in err, err


@pytest.mark.parametrize("episode", ["0", "-1", "nan"])
def test_episode_must_be_a_positive_time(episode, capsys):
    # 0 used to be replaced by the system's default episode (``x or default``)
    with pytest.raises(SystemExit) as exc:
        cli.main(["view", "leg", "--episode", episode])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "--episode" in err and err.startswith("legval: error:"), err


def test_bad_parameter_is_one_line_before_the_viewer(monkeypatch, capsys):
    monkeypatch.setenv("DISPLAY", ":0")  # pretend: the error must come before any window
    assert cli.main(["view", "leg", "--x", "1.0"]) == 2  # 1 m > l1 + l2: unreachable (1.24)
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "(1.24)" in err, err


def test_leg_viewer_environment_runs_the_optimum():
    args = cli.build_parser(["view", "leg"]).parse_args(["view", "leg", "--episode", "0.05"])
    env, policy = view.env_and_policy(args)
    ts = env.reset()
    while not ts.last():
        ts = env.step(policy(ts))
    F, N = ts.observation["contact_force"]
    # the default leg (Fig. 2, l2 = 0.17 m, x = 0.05 m) on the friction edge: F = mu N to the
    # solver's 1e-6 relative (elliptic cone saturation)
    np.testing.assert_allclose(F / N, 0.2, rtol=1e-6, err_msg="F/N at the optimum on the viewer's leg")


@pytest.mark.parametrize("argv", [["view"], ["view", "walking-robot"]], ids=["no-system", "unknown-system"])
def test_system_is_required_and_checked(argv):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2


@pytest.mark.parametrize("system", ["standing", "walking"])
def test_biped_viewer_environments_run_their_baseline(system):
    argv = ["view", system, "--episode", "0.01"]
    env, policy = view.env_and_policy(cli.build_parser(argv).parse_args(argv))
    ts = env.reset()
    while not ts.last():
        ts = env.step(policy(ts))
    # 0.01 s = 100 steps of 0.1 ms under the baseline: the support foot stays loaded (no fall)
    assert ts.discount == 1.0 and np.any(ts.observation["contact_forces"][:, 1] > 0), ts.observation
