"""Shared test configuration.

``LEGVAL_SLOW_SCALE`` sizes the experiment-scale tests marked ``slow``: ``reduced`` (CI's
default, a few cases per check) or ``full``.
"""

import os

import pytest


@pytest.fixture(scope="session")
def slow_scale() -> str:
    """``"reduced"`` or ``"full"`` (from LEGVAL_SLOW_SCALE; default reduced)."""
    scale = os.environ.get("LEGVAL_SLOW_SCALE", "reduced")
    if scale not in ("reduced", "full"):
        raise ValueError(f"LEGVAL_SLOW_SCALE must be 'reduced' or 'full'; got {scale!r}")
    return scale


#: how far (px at the saved dpi) a legend may reach past the figure's edge: half a pixel, the
#: rounding of the rendered extent
LEGEND_SLACK_PX = 0.5


def pytest_configure(config):
    """Every figure any test saves (in a test or in a fixture of any scope) has its legends inside
    the figure, at the dpi it is saved with: a legend cut off at the page's edge fails the test
    that drew it, for every figure the suite draws."""
    from matplotlib.figure import Figure

    from legval.experiments.common.figstyle import legend_overflow

    save = Figure.savefig

    def checked(self, fname, *args, **kwargs):
        dpi = kwargs.get("dpi")
        old = self.dpi
        if dpi not in (None, "figure"):
            self.set_dpi(dpi)
        try:
            over = legend_overflow(self)
        finally:
            self.set_dpi(old)
        assert over <= LEGEND_SLACK_PX, f"a legend of {fname} reaches {over:.1f} px past the figure's edge"
        return save(self, fname, *args, **kwargs)

    Figure.savefig = checked
