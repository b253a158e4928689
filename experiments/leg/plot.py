"""``legval.plot_friction``: one leg's F*(x) and N*(x) on a Matplotlib figure, for a designer.

The figure has F* and N* (N) against the foot position x (m) for one knee bend, the optimum's
regime as bands behind the curves (box vertex, friction edge with M2 or M1 saturated; no band
where the foot cannot reach or no admissible torques exist), the upper bound of F where one
exists (3.12 for the massless leg; :func:`~legval.theory.static_force.friction_bound_heavy`
with weight; nothing on the jamming interval −μh ≤ x < 0, where there is none) and, when given,
simulated points (x, F) such as those of :func:`legval.simulate_static`.

Example::

    >>> import numpy as np
    >>> import legval
    >>> p = legval.LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
    >>> fig = legval.plot_friction(p, np.linspace(-0.3, 0.3, 301), gamma=+1)
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['F* (N)', 'N* (N)']
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from legval.theory import validate
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import (
    LegParams,
    Regime,
    check_gamma,
    friction_bound,
    friction_bound_heavy,
    max_friction,
)

__all__ = ["REGIME_COLORS", "plot_friction"]

#: band colour of each regime with an optimum
REGIME_COLORS = {Regime.BOX_VERTEX: "#e8eef8", Regime.FRICTION_EDGE_M2: "#eaf5e6",
                 Regime.FRICTION_EDGE_M1: "#fbefe2"}


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True in ``mask``."""
    edges = np.flatnonzero(np.diff(np.r_[0, mask.astype(np.int8), 0]))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _finite_1d(name: str, values: Any) -> np.ndarray:
    # real numbers only (no bools, strings, complex), 1-D, finite: the message names the violation
    return np.asarray(validate.reals(name, values, ndim=1), dtype=float)


def plot_friction(p: LegParams, x: Any, gamma: int = 1, *,
                  simulated: tuple[Sequence[float], Sequence[float]] | None = None,
                  title: str | None = None) -> Any:
    """A figure of the leg's maximal traction F*(x) and normal force N*(x) (see the module docstring).

    Args:
        p: the leg (SI units). x: foot positions along the plane (m), a 1-D array of at least 2
            finite values, in increasing order. gamma: knee bend of (1.22), +1 or −1.
        simulated: optional ``(x_sim, F_sim)``: simulated foot positions (m) and tractions (N),
            drawn as open circles on the F* panel.
        title: the figure's title (default: the leg's l2, h, μ, M2⁰ and γ).

    Returns:
        a :class:`matplotlib.figure.Figure` with two axes (F*, N*), sharing x; the caller saves
        or shows it.

    Raises:
        InvalidParameterError: ``x`` not a finite increasing 1-D array of at least 2 values,
            ``gamma`` not ±1, or ``simulated`` not two equal-length arrays of finite reals.
    """
    from matplotlib.figure import Figure

    xs = _finite_1d("x (foot positions, m)", x)
    if xs.size < 2 or np.any(np.diff(xs) <= 0):
        raise InvalidParameterError(f"x must be at least 2 increasing foot positions (m); got {xs[:5]}")
    gamma = check_gamma(gamma)
    if simulated is not None:
        if len(simulated) != 2:
            raise InvalidParameterError(f"simulated must be (x_sim, F_sim); got {len(simulated)} arrays")
        x_sim = _finite_1d("simulated x (m)", simulated[0])
        F_sim = _finite_1d("simulated F (N)", simulated[1])
        if x_sim.shape != F_sim.shape:
            raise InvalidParameterError(f"simulated x and F must have one length; got {x_sim.size} and "
                                        f"{F_sim.size}")
    opt = max_friction(p, xs, gamma, errors="report")
    solved = np.isfinite(opt.F)  # where the bound is drawn: the reachable, solvable positions
    bound = np.full(xs.shape, np.nan)
    if np.any(solved):
        bound[solved] = (friction_bound(p, xs[solved]) if p.massless
                         else friction_bound_heavy(p, xs[solved], gamma))
    fig = Figure(figsize=(7.0, 5.6), layout="constrained")
    ax_F, ax_N = fig.subplots(2, 1, sharex=True)
    regimes = np.asarray(opt.regime)
    for ax in (ax_F, ax_N):
        for regime, color in REGIME_COLORS.items():
            for a, b in _runs(regimes == regime):
                lo = xs[a] if a == 0 else 0.5 * (xs[a - 1] + xs[a])
                hi = xs[b] if b == len(xs) - 1 else 0.5 * (xs[b] + xs[b + 1])
                ax.axvspan(lo, hi, color=color, lw=0, zorder=0)
        ax.grid(alpha=0.25)
    for regime, color in REGIME_COLORS.items():  # one legend entry per regime shown
        if np.any(regimes == regime):
            ax_F.fill_between([], [], color=color, label=regime.value)
    ax_F.plot(xs, np.where(np.isfinite(bound), bound, np.nan), "--", color="black", lw=1.2,
              label="bound (3.12)" if p.massless else "bound (3.12) with weight")
    ax_F.plot(xs, opt.F, "-", color="C0", lw=1.6, label="F*")
    ax_N.plot(xs, opt.N, "-", color="C1", lw=1.6, label="N*")
    if simulated is not None:
        ax_F.plot(x_sim, F_sim, "o", ms=5, mfc="none", mec="k", mew=1.2, label="simulated F")
    top = [np.nanmax(opt.F)] if np.any(np.isfinite(opt.F)) else []
    if simulated is not None and F_sim.size:
        top.append(float(np.max(F_sim)))
    if top:  # the bound runs to +inf at x = −μh: the window is set by F*, not by it
        ax_F.set_ylim(0.0, 1.6 * max(top))
    ax_F.set_ylabel("F* (N)")
    ax_N.set_ylabel("N* (N)")
    ax_N.set_xlabel("foot position x (m)")
    ax_F.legend(fontsize=8, loc="best")
    knee = "+1" if gamma == 1 else "−1"
    fig.suptitle(title or f"l2 = {p.l2:g} m, h = {p.h:g} m, μ = {p.mu:g}, M2⁰ = {p.M2max:g} N·m, γ = {knee}")
    return fig
