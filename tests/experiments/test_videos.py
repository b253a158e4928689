"""Videos of the experiments (experiments/leg/video.py, experiments/biped/video.py): what they show
is what the sim measured."""

from __future__ import annotations

import argparse
import math

import numpy as np
import pytest

from legval.experiments.common.video import write_from_args
from legval.experiments.leg.cases import fig2_leg
from legval.experiments.leg.video import SLIP_SHOWN, leg_video
from legval.sim.render import add_video_argument, read_video
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import max_friction

W, H = 160, 120  # px: small frames keep the test fast


@pytest.fixture(scope="module")
def leg(tmp_path_factory):
    path = tmp_path_factory.mktemp("videos") / "leg.mp4"
    return leg_video(path, hold=0.2, width=W, height=H, fps=20, speed=0.5, slip_speed=0.2)


def test_leg_video_decodes_to_its_frames(leg):
    frames, fps = read_video(leg.path)
    assert frames.shape == (leg.frames, H, W, 3) and fps == 20.0
    # phase 1: 0.2 s at 0.5 sim-s per video-s and 20 fps = 8 frames + the first; phase 2 adds more
    assert leg.frames > 9, f"{leg.frames} frames"
    stds = frames.reshape(len(frames), -1).std(axis=1)
    assert np.all(stds > 10), "a frame is blank (pixel std <= 10 grey levels)"
    # the text overlay changes every frame (t = ...), the leg moves in phase 2
    assert np.any(frames[0] != frames[-1]), "first and last frames are identical"


def test_leg_video_shows_the_optimum_holding_and_the_overshoot_slipping(leg):
    p = fig2_leg()
    opt = max_friction(p, 0.05, 1)
    hold, slip = leg.numbers
    # phase 1 is the optimum: the sim's F, N equal F*, N* to the friction target 1e-4 (same static start
    # as legval.experiments.leg.friction) and the foot holds to < 10 um (sim.static's stick displacement)
    np.testing.assert_allclose([hold["F"], hold["N"]], [float(opt.F), float(opt.N)], rtol=1e-4,
                               err_msg="F, N shown at the optimum")
    assert abs(hold["displacement"]) < 1e-5, hold
    # phase 2 (rigid F/(mu N) = 1.03): the foot slides SLIP_SHOWN or loses contact
    assert not abs(slip["displacement"]) < SLIP_SHOWN, slip


def test_video_option_is_a_no_op_without_video(tmp_path):
    parser = argparse.ArgumentParser()
    add_video_argument(parser)
    assert write_from_args(leg_video, parser.parse_args([])) is None
    args = parser.parse_args(["--video", str(tmp_path / "v.mp4"), "--video-size", "161x120"])
    with pytest.raises(InvalidParameterError, match="even"):
        write_from_args(leg_video, args)


@pytest.mark.parametrize("command", ["friction", "standing", "walking", "spatial"])
def test_experiment_command_takes_video_option(command):
    from legval.experiments import commands as cli

    argv = [command, "--video", "v.mp4", "--video-speed", "0.1", "--video-size", "320x240"]
    args = cli.build_parser(argv).parse_args(argv)
    assert (args.video, args.video_speed, args.video_size) == ("v.mp4", 0.1, "320x240")


def test_standing_video_shows_balance_and_the_predicted_liftoff(tmp_path):
    from legval.experiments.biped.video import standing_video

    info = standing_video(tmp_path / "biped.mp4", width=W, height=H, fps=10, speed=0.5, liftoff_speed=0.5,
                          balance=0.1)
    frames, _ = read_video(info.path)
    assert len(frames) == info.frames and np.all(frames.reshape(len(frames), -1).std(axis=1) > 10)
    balance, lift = info.numbers
    assert math.isnan(balance["liftoff_time"]), "the balancing phase lifted off"
    # the lift-off target: within max(2 ms, 1 % of the time to lift-off) of the theory
    assert abs(lift["liftoff_time"] - lift["liftoff_theory"]) < max(2e-3, 0.01 * lift["liftoff_theory"]), lift


def test_walking_video_shows_the_walk_at_the_quadrature_step_time(tmp_path):
    from legval.experiments.biped.video import walking_video

    info = walking_video(tmp_path / "walk.mp4", switches=2, width=W, height=H, fps=10, speed=0.5)
    frames, _ = read_video(info.path)
    assert len(frames) == info.frames and np.all(frames.reshape(len(frames), -1).std(axis=1) > 10)
    (walk,) = info.numbers
    assert walk["fell"] == 0.0 and walk["switches"] >= 2, walk
    # the walking target: the period (here one step, switch to switch) within 0.5 % of the quadrature
    assert abs(walk["step_time"] / walk["step_time_theory"] - 1) < 5e-3, walk


def test_spatial_video_follows_the_walk_forward(tmp_path):
    from legval.experiments.biped.video import spatial_video

    info = spatial_video(tmp_path / "spatial.mp4", switches=1, width=W, height=H, fps=10, speed=0.5)
    frames, _ = read_video(info.path)
    assert len(frames) == info.frames and np.all(frames.reshape(len(frames), -1).std(axis=1) > 10)
    (walk,) = info.numbers
    assert walk["fell"] == 0.0 and walk["switches"] == 1, walk
