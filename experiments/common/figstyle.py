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


def legend_overflow(fig: Any) -> float:
    """How far (px at the figure's dpi) the widest-reaching legend of ``fig`` (figure legends and
    axes legends) extends past the figure's edges; 0 when every legend lies inside."""
    canvas = fig.canvas
    if not hasattr(canvas, "get_renderer"):  # a Figure made without pyplot has no drawing canvas
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    worst = 0.0
    for legend in legends:
        b, f = legend.get_window_extent(renderer), fig.bbox
        worst = max(worst, f.x0 - b.x0, b.x1 - f.x1, f.y0 - b.y0, b.y1 - f.y1)
    return worst


def fitted_legend(fig: Any, handles: list, labels: list[str] | None = None, *, ncol: int,
                  **kwargs: Any) -> int:
    """A figure legend under the axes (``loc="lower center"``) with at most ``ncol`` columns:
    the most that fit the figure's width (fewer columns, more rows, when the entries are long).
    Call after :func:`readable`, which sets the font sizes the widths depend on; returns its
    rows, for the space ``tight_layout`` leaves under the axes."""
    import math

    labels = [h.get_label() for h in handles] if labels is None else list(labels)
    for n in range(max(1, min(ncol, len(labels))), 0, -1):
        legend = fig.legend(handles, labels, loc="lower center", ncol=n, frameon=False, **kwargs)
        low = min_points(fig)
        for text in legend.get_texts():
            if text.get_fontsize() < low:
                text.set_fontsize(low)
        if n == 1 or legend_overflow(fig) <= 0:
            return math.ceil(len(labels) / n)
        legend.remove()
    return len(labels)  # pragma: no cover - n == 1 returned above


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
