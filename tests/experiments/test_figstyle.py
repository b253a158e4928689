"""experiments.common.figstyle.save: a PNG holds the figure's own pixels at the page's dpi,
quantized to a 256-colour palette, whatever the intermediate encoding."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
from numpy.testing import assert_array_equal
from PIL import Image

from legval.experiments.common.figstyle import DPI, save

matplotlib.use("Agg")


def test_a_png_is_the_figures_pixels_quantized(tmp_path: Path) -> None:
    """The figure drawn by Agg at DPI (raw RGBA, no encoding), quantized as save promises, equals
    the saved PNG pixel for pixel: the intermediate PNG must lose nothing."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    x = np.linspace(0.0, 10.0, 500)
    for k in range(6):
        ax.plot(x, np.sin(x + k) * (k + 1), label=f"curve {k}")
    ax.legend()
    path = save(fig, tmp_path / "f.png")
    fig.set_dpi(DPI)
    fig.canvas.draw()
    raw = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())).convert("RGB")
    plt.close(fig)
    expected = raw.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    saved = Image.open(path)
    assert saved.mode == "P" and saved.size == raw.size, (saved.mode, saved.size, raw.size)
    assert_array_equal(np.asarray(saved.convert("RGB")), np.asarray(expected.convert("RGB")),
                       err_msg="the saved PNG's pixels are not the figure's, quantized")
