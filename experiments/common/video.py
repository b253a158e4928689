"""Video plumbing of the experiment commands (``--video PATH``).

Each experiment owns its video function (``legval.experiments.leg.video.leg_video``,
``legval.experiments.biped.video.standing_video`` / ``walking_video``): it simulates one
representative case with the public models, controllers and read-outs and renders it headless
with :mod:`legval.sim.render`, and returns a :class:`VideoInfo`. A command gets the option with
two lines::

    from legval.sim.render import add_video_argument            # in configure(parser)
    add_video_argument(parser)
    from legval.experiments.common.video import write_from_args  # at the end of run_cli(args)
    write_from_args(leg_video, args)                            # no-op unless --video PATH was given
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from legval.sim.render import VideoRecorder, video_options
from legval.theory.errors import InvalidParameterError


@dataclass(frozen=True)
class VideoInfo:
    """What a video shows: its file, frames, sim time covered and playback settings."""

    path: Path
    frames: int
    sim_time: float  # s
    fps: float
    summary: str
    numbers: tuple[dict[str, float], ...] = ()  # per phase: what the sim measured at its end


def finish(rec: VideoRecorder | None, path: str | Path, fps: float, sim_time: float,
            summary: str, numbers: tuple[dict[str, float], ...]) -> VideoInfo:
    if rec is None or not rec.frames:
        raise InvalidParameterError("video: the run produced no frame")
    n = len(rec.frames)
    return VideoInfo(path=rec.write(path), frames=n, sim_time=sim_time, fps=fps, summary=summary,
                     numbers=numbers)


def speed_text(speed: float) -> str:
    """The playback speed as written on every frame, e.g. 'playback 0.1x real time (10x slow motion)'."""
    slow = f" ({1 / speed:.3g}x slow motion)" if speed < 1 else ""
    return f"playback {speed:.3g}x real time{slow}"


# --------------------------------------------------------------------------------------------
# The command-line hook
# --------------------------------------------------------------------------------------------

def write_from_args(make_video: Callable[..., VideoInfo], args: argparse.Namespace) -> VideoInfo | None:
    """Write a command's video with ``make_video`` if ``--video PATH`` was given.

    ``make_video(path, width=, height=, speed=)`` is the command's own video function (see
    :func:`legval.sim.render.add_video_argument` for the options). Prints one line naming the
    file (unless ``--quiet``/``--json``). A video that cannot be made raises its
    :class:`~legval.theory.errors.LegvalError` (one line at the CLI).
    """
    opts = video_options(args)
    if opts is None:
        return None
    info = make_video(**opts)
    if not (getattr(args, "quiet", False) or getattr(args, "json", False)):
        print(f"wrote {info.path} ({info.frames} frames at {info.fps:g} fps, {info.sim_time:.3g} s of sim): "
              f"{info.summary}")
    return info
