"""Captions of the report's figures and videos, as the experiments wrote them (each section's JSON
``"captions"``: {file name: text}: what is plotted, which line is the simulation and which the theory,
and the key number). The page only looks them up; a file no section described gets a plain one.
Standard library only."""

from __future__ import annotations

from typing import Any

from legval.experiments.common.targets import CAPTIONS_KEY

Data = dict[str, Any]

#: the caption of a video whose section wrote none
VIDEO_FALLBACK = "A representative run of this section."


def _written(data: Data, file: str) -> str | None:
    """The caption a section's JSON holds for ``file``, or None."""
    for content in data.values():
        if isinstance(content, dict) and isinstance(content.get(CAPTIONS_KEY), dict):
            text = content[CAPTIONS_KEY].get(file)
            if isinstance(text, str) and text:
                return text
    return None


def figure_caption(section: str, file: str, data: Data) -> str:
    """The caption of a figure ``<section>/<file>``; a plain description when none was written."""
    plain = file.rsplit(".", 1)[0].replace("_", " ")
    return _written(data, file) or f"Figure of the {section} section ({plain})."


def video_caption(section: str, file: str, data: Data) -> str:
    """The caption of a section's video ``file``; :data:`VIDEO_FALLBACK` when none was written."""
    return _written(data, file) or VIDEO_FALLBACK


__all__ = ["VIDEO_FALLBACK", "figure_caption", "video_caption"]
