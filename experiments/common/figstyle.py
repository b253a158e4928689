"""Figures that stay readable on the report page, and PNGs that stay small.

The report shows a figure at most :data:`DISPLAY_PX` px wide (its main column at a 1400 px window);
a figure W inches wide saved at ``dpi`` is shown at ``min(dpi/72, DISPLAY_PX/(72 W))`` px per
point. :func:`readable` raises every text of a figure to the size that gives at least
:data:`MIN_TEXT_PX` px there (call it before ``tight_layout``); :func:`save` writes PNG (quantized
to a 256-colour palette, which for line art loses nothing visible and shrinks the file ~3×) or SVG.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from legval.sim import atomic

#: widest a figure is shown on the report page (px)
DISPLAY_PX = 1130
#: smallest text on the page (px at the displayed size)
MIN_TEXT_PX = 10.5
#: the dpi of every PNG (a figure up to DISPLAY_PX/DPI = 9.4 in wide is shown at full resolution)
DPI = 120


def min_points(fig: Any, dpi: float = DPI) -> float:
    """The smallest font size (pt) that is :data:`MIN_TEXT_PX` px when ``fig`` is shown on the page."""
    width_in = float(fig.get_figwidth())
    px_per_pt = min(dpi / 72.0, DISPLAY_PX / (72.0 * width_in))
    return MIN_TEXT_PX / px_per_pt


def readable(fig: Any, dpi: float = DPI) -> None:
    """Raise every text of ``fig`` (titles, labels, ticks, legends, annotations) to
    :func:`min_points`."""
    from matplotlib.text import Text

    low = min_points(fig, dpi)
    for t in fig.findobj(Text):
        if t.get_text() and t.get_fontsize() < low:
            t.set_fontsize(low)


def save(fig: Any, path: str | Path, dpi: float = DPI) -> Path:
    """Save ``fig`` to ``path``: SVG as is, PNG at ``dpi`` quantized to 256 colours."""
    path = Path(path)
    if path.suffix != ".png":
        with atomic.temporary(path) as tmp:
            fig.savefig(tmp)
        return path
    import io

    from PIL import Image

    buf = io.BytesIO()
    # an uncompressed intermediate PNG: the same pixels, without deflating them only to inflate them
    fig.savefig(buf, format="png", dpi=dpi, pil_kwargs={"compress_level": 0})
    img = Image.open(io.BytesIO(buf.getvalue())).convert("RGB")
    img = img.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    with atomic.temporary(path) as tmp:
        img.save(tmp, optimize=True)
    return path
