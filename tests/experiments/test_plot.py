"""``legval.plot_friction``: the figure draws the leg's optimum, its regimes and its bound; bad
input is refused before anything is drawn."""

from __future__ import annotations

import numpy as np
import pytest

import legval
from legval.theory.static_force import Regime

LEG = legval.LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
X = np.linspace(-0.3, 0.3, 601)


def _line(ax, label):
    return next(line for line in ax.get_lines() if line.get_label() == label)


@pytest.mark.parametrize("leg", [LEG, LEG.replace(m1=0.3, m2=0.3)], ids=["massless", "heavy"])
def test_curves_are_the_optimum_under_its_bound(leg):
    fig = legval.plot_friction(leg, X, gamma=+1)
    ax_F, ax_N = fig.axes
    opt = legval.max_friction(leg, X, 1, errors="report")
    F, N = _line(ax_F, "F*").get_ydata(), _line(ax_N, "N*").get_ydata()
    np.testing.assert_array_equal(np.isnan(F), ~np.isfinite(opt.F))  # gaps where no optimum exists
    ok = np.isfinite(opt.F)
    np.testing.assert_allclose(F[ok], opt.F[ok], rtol=0)
    np.testing.assert_allclose(N[ok], opt.N[ok], rtol=0)
    # the reachable foot positions of (1.24) for this leg: |x| <= x* = sqrt((l1+l2)^2 - h^2)
    assert np.all(np.abs(X[ok]) <= leg.x_star * (1 + 1e-12)) and ok.sum() > 400
    label = "bound (3.12)" if leg.massless else "bound (3.12) with weight"
    bound = _line(ax_F, label).get_ydata()
    drawn = np.isfinite(bound)
    # none on the jamming interval -mu h <= x < 0, where (3.12) gives no finite bound
    assert not np.any(drawn & (X >= -leg.mu * leg.h) & (X < 0))
    # F* never exceeds the bound; 1e-12 relative: both are closed forms in double precision
    assert np.all(F[drawn] <= bound[drawn] * (1 + 1e-12))
    assert drawn.sum() > 300


def test_regime_bands_cover_exactly_their_positions():
    fig = legval.plot_friction(LEG, X, gamma=-1)
    ax_F = fig.axes[0]
    regimes = np.asarray(legval.max_friction(LEG, X, -1, errors="report").regime)
    from matplotlib.patches import Rectangle

    spans = [p for p in ax_F.patches if isinstance(p, Rectangle)]  # the axvspan bands
    covered = np.zeros(X.shape, dtype=object)
    for patch in spans:
        x0, x1 = sorted(patch.get_x() + np.array([0.0, patch.get_width()]))
        inside = (X >= x0) & (X <= x1)
        covered[np.flatnonzero(inside)] = [tuple(patch.get_facecolor())] * int(inside.sum())
    from matplotlib.colors import to_rgba

    for regime, color in legval.experiments.leg.plot.REGIME_COLORS.items():
        at = regimes == regime
        assert at.any() and all(c == to_rgba(color) for c in covered[at]), regime
    # no band where the foot cannot reach: the unreachable positions stay uncovered
    unreachable = regimes == Regime.UNREACHABLE
    assert unreachable.any() and all(c == 0 for c in covered[unreachable])


def test_simulated_points_are_drawn():
    fig = legval.plot_friction(LEG, X, simulated=([0.05, 0.1], [60.0, 40.0]))
    line = _line(fig.axes[0], "simulated F")
    np.testing.assert_array_equal(line.get_xdata(), [0.05, 0.1])
    np.testing.assert_array_equal(line.get_ydata(), [60.0, 40.0])


@pytest.mark.parametrize("kwargs, words", [
    ({"x": [0.1]}, "at least 2"), ({"x": [0.1, 0.0]}, "increasing"), ({"x": [0.0, np.nan]}, "finite"),
    ({"x": ["a", "b"]}, "real"), ({"gamma": 0}, "gamma"), ({"simulated": ([0.1], [1.0, 2.0])}, "one length"),
])
def test_bad_input_is_a_typed_error(kwargs, words):
    args = {"x": X, **kwargs}
    with pytest.raises(legval.InvalidParameterError, match=words):
        legval.plot_friction(LEG, args.pop("x"), **args)
