"""``legval figures standing``: Figs. 2–7 of Beletsky & Golubitskaya, from theory.standing.

* ``fig2`` — the regime map (Fig. 2): planes j = 1.5 and j = 3 on (δ, h) axes, coloured by
  :func:`legval.theory.standing.classify` on a grid, with the surfaces δ = 1, h = (j − δ²)/√(1 − δ²)
  (2.6) and r = j, regions labelled а–д.
* ``fig3`` — phase portraits of types а–д (Fig. 3) on θ ∈ [−2π, 0]: level sets of the first
  integral (1.4), the region R_z > 0 shaded (corrected (1.8)), critical lines θ*₁,₂ (2.1),
  stationary points (2.2), κ(θ) (3.3) dashed and the continuous curve θ'(c*₂, θ) bold.
* ``fig4`` — the κ-curve variants 1°–3° (Fig. 4) for j = 1.2: f(θ) (3.4), poles, roots.
* ``fig5`` — the strip map (Fig. 5) for j = 1.2 (< 2) and j = 2 (≥ 2): sub-regions labelled by
  :func:`legval.theory.standing.fig5_region` (strip 1°–3° + letter), strips solid, portraits dashed.
* ``fig6``, ``fig7`` — regions R_z > 0 in the strips 2°б, 2°в (Fig. 6) and 3°в (Fig. 7).

Every figure states its parameters. Outputs: ``figN.png``/``.svg``, ``fig2_regimes.csv.gz`` (the
plotted classification grid; line 1 ``# provenance: {json}``) and ``figures_standing.json`` (the
key numbers of every example: stationary/critical points, c*₂, θ'(c*₂, θ*₂), κ roots and poles,
δ₁, δ₂; provenance). Quick by default; ``--full`` uses dense grids.
"""

from __future__ import annotations

import argparse
import csv
import gzip
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from legval.experiments.common.figstyle import readable, save
from legval.experiments.common.progress import track
from legval.experiments.common.provenance import provenance, to_jsonable, write_json
from legval.experiments.common.targets import CAPTIONS_KEY
from legval.sim import atomic
from legval.theory import standing, validate
from legval.theory.errors import InvalidParameterError

#: (δ, h) window of the maps (dimensionless)
DELTA_MAX, H_MAX = 2.0, 3.5
#: planes j = const of Fig. 2: one with j < 2 (the curve (3.7) has a minimum), one with j ≥ 2
PLANES = (1.5, 3.0)
#: planes of Fig. 5: j < 2 and j = 2 (for j ≥ 2 strip 2° is empty: f has no roots, §3; j = 2 is
#: the plane where 2√(j − 1) = j, so no point of the window falls in the band 2√(j − 1) ≤ h < j)
FIG5_PLANES = (1.2, 2.0)
#: (δ, h) windows of the Fig. 5 panels: j = 1.2 zooms on the band 0.894 ≤ h < 1.2 of strip 2°
FIG5_WINDOWS = ((1.6, 2.0), (DELTA_MAX, H_MAX))
#: |θ'| window of the phase portraits (rad per unit τ)
OMEGA_MAX = 3.0


@dataclass(frozen=True)
class Grids:
    """Grid sizes: points per axis of the Fig. 2 map, of the phase planes, of the Fig. 5 map (whose
    sectors 2°б, 2°г are thin, so it needs more points than Fig. 2 to show them)."""

    map_n: int
    portrait_n: int
    strip_n: int


QUICK = Grids(map_n=120, portrait_n=241, strip_n=160)
FULL = Grids(map_n=400, portrait_n=801, strip_n=500)


@dataclass(frozen=True)
class Example:
    """One phase-plane panel: nondimensional (j, δ, h) of (1.1) and a caption."""

    name: str
    j: float
    delta: float
    h: float

    @property
    def params(self) -> tuple[float, float, float]:
        return self.j, self.delta, self.h


#: Fig. 3 types а–д at j = 1.5 (checked by classify in the tests and at run time)
FIG3 = (Example("а", 1.5, 0.3, 0.8), Example("б", 1.5, 1.2, 0.5), Example("в", 1.5, 1.5, 1.0),
        Example("г", 1.5, 0.9, 1.4), Example("д", 1.5, 0.5, 2.0))
#: Fig. 4 κ variants at j = 1.2 (strip 2° is 2√(j − 1) = 0.894 ≤ h < j = 1.2); δ does not enter (3.4)
FIG4 = (Example("1°", 1.2, 0.0, 0.6), Example("2°", 1.2, 0.0, 1.0), Example("3°", 1.2, 0.0, 1.5))
#: Figs. 6–7: j = 1.2, strip 2° is 0.894 < h < 1.2; with h = 1.0, √(j² − h²) = 0.663,
#: δ₁ = 0.690, δ₂ = 0.961; strip 3° needs h ≥ j
FIG6 = (Example("2°б", 1.2, 0.68, 1.0), Example("2°в", 1.2, 0.83, 1.0))
FIG7 = (Example("3°в", 1.2, 1.5, 1.5),)

PORTRAIT_CODES = {p: k for k, p in enumerate(standing.Portrait)}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _map_axes(n: int, dmax: float, hmax: float) -> tuple[np.ndarray, np.ndarray]:
    """δ ∈ [0, dmax] and h ∈ (0, hmax] sample points of a map (h = 0 is excluded by (1.1))."""
    return np.linspace(0.0, dmax, n), np.linspace(hmax / n, hmax, n)


def classify_grid(j: float, n: int, dmax: float = DELTA_MAX, hmax: float = H_MAX
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(δ, h, codes) on an n×n grid of [0, dmax] × (0, hmax]; codes index standing.Portrait."""
    deltas, hs = _map_axes(n, dmax, hmax)
    codes = np.array([[PORTRAIT_CODES[standing.classify(j, float(d), float(h))] for d in deltas]
                      for h in hs])
    return deltas, hs, codes


def fig5_grid(j: float, n: int, dmax: float = DELTA_MAX, hmax: float = H_MAX
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str]]:
    """(δ, h, codes, labels) of :func:`legval.theory.standing.fig5_region` on a map grid."""
    deltas, hs = _map_axes(n, dmax, hmax)
    names = [[standing.fig5_region(j, float(d), float(h)).label for d in deltas] for h in hs]
    labels = sorted({x for row in names for x in row})
    codes = np.array([[labels.index(x) for x in row] for row in names])
    return deltas, hs, codes, labels


def _label_regions(ax, deltas, hs, codes, text_of) -> None:
    """Write each region's label at its most interior grid point (max distance to the edge)."""
    from scipy.ndimage import distance_transform_edt, label

    for code in np.unique(codes):
        parts, n = label(codes == code)
        for k in range(1, n + 1):
            mask = parts == k
            if mask.sum() < 12:
                continue
            dist = distance_transform_edt(np.pad(mask, 1))[1:-1, 1:-1]
            i, jj = np.unravel_index(np.argmax(dist), dist.shape)
            ax.text(deltas[jj], hs[i], text_of(code), ha="center", va="center", fontsize=10,
                    fontweight="bold", bbox={"boxstyle": "round,pad=0.15", "fc": "white", "alpha": 0.7,
                                             "lw": 0})


def _boundaries(ax, j: float, style_portrait: str = "-", style_strip: str | None = None,
                window: tuple[float, float] = (DELTA_MAX, H_MAX)) -> None:
    """The portrait surfaces δ = 1, (2.6), r = j; and (optionally) the strips h = 2√(j−1), h = j."""
    d = np.linspace(0.0, 0.9999, 600)
    ax.plot(d, (j - d**2) / np.sqrt(1 - d**2), style_portrait, color="k", lw=1.4,
            label="h = (j − δ²)/√(1 − δ²)  (2.6)")
    t = np.linspace(0.0, math.pi / 2, 400)
    ax.plot(j * np.cos(t), j * np.sin(t), style_portrait, color="tab:red", lw=1.4, label="r = j")
    ax.axvline(1.0, ls=style_portrait, color="tab:blue", lw=1.4, label="δ = 1")
    if style_strip:
        if j < 2:
            ax.axhline(2 * math.sqrt(j - 1), ls=style_strip, color="tab:purple", lw=1.6,
                       label="h = 2√(j − 1)")
        ax.axhline(j, ls=style_strip, color="tab:green", lw=1.6, label="h = j")
    ax.set_xlim(0, window[0])
    ax.set_ylim(0, window[1])
    ax.set_xlabel("δ = d/ρ")
    ax.set_ylabel("h = H/ρ")


def draw_fig2(grids: Grids, out: Path) -> tuple[list[Path], list[tuple]]:
    """Fig. 2: the regime map; returns the files and the CSV rows (j, δ, h, portrait)."""
    from matplotlib.colors import ListedColormap

    plt = _plt()
    fig, axes = plt.subplots(1, len(PLANES), figsize=(11, 4.8))
    cmap = ListedColormap(["#cfe8cf", "#cfdcf2", "#f2dccf", "#f2f2c4", "#e8cfe8"])
    rows = []
    portraits = list(standing.Portrait)
    for ax, j in zip(axes, PLANES, strict=True):
        deltas, hs, codes = classify_grid(j, grids.map_n)
        ax.pcolormesh(deltas, hs, codes, cmap=cmap, vmin=-0.5, vmax=4.5, shading="nearest", rasterized=True)
        _boundaries(ax, j)
        _label_regions(ax, deltas, hs, codes, lambda c: portraits[c].cyrillic)
        ax.set_title(f"j = {j:g}", fontsize=10)
        rows += [(j, float(d), float(h), portraits[codes[i, k]].value)
                 for i, h in enumerate(hs) for k, d in enumerate(deltas)]
    _legend_below(fig, axes[0], 3)
    fig.suptitle("Beletsky & Golubitskaya, Fig. 2: phase-portrait types а–д in the plane j = const "
                 f"(grid {grids.map_n}×{grids.map_n}, standing.classify)", fontsize=10)
    readable(fig)
    fig.tight_layout(rect=(0, 0.9 / fig.get_figheight(), 1, 1))
    return _save(fig, out, "fig2"), rows


def zoom_window(ex: Example, margin: float = 0.5) -> tuple[float, float]:
    """A θ-window around the critical lines and the lower stationary point of ``ex`` (rad)."""
    pts = np.concatenate([standing.critical_points(*ex.params),
                          standing.stationary_points(ex.j, ex.delta)[:1]])
    if pts.size == 0:
        return -2 * math.pi, 0.0
    return max(float(pts.min()) - margin, -2 * math.pi), min(float(pts.max()) + margin, 0.0)


def draw_portrait(ax, ex: Example, n: int, *, curves: int = 14,
                  window: tuple[float, float] = (-2 * math.pi, 0.0)) -> dict:
    """One phase plane (θ ∈ ``window`` ⊂ [−2π, 0], |θ'| ≤ OMEGA_MAX) of ``ex``; returns its key
    numbers."""
    j, delta, h = ex.params
    th = np.linspace(*window, n)
    om = np.linspace(-OMEGA_MAX, OMEGA_MAX, n)
    T, W = np.meshgrid(th, om)
    pos = standing.rz_positive(T, W, j, delta, h)
    ax.contourf(T, W, pos.astype(float), levels=[0.5, 1.5], colors=["#9ecae1"], alpha=0.55)
    c = np.asarray(standing.first_integral(T, W, j, delta, h))
    lo, hi = np.percentile(c, [2, 70])
    ax.contour(T, W, c, levels=np.linspace(lo, hi, curves), colors="0.35", linewidths=0.6,
               negative_linestyles="solid")
    stat = standing.stationary_points(j, delta)
    seps = sorted({float(standing.first_integral(s, 0.0, j, delta, h)) for s in stat})
    if seps:
        ax.contour(T, W, c, levels=seps, colors="k", linewidths=1.1, negative_linestyles="solid")
    crit = standing.critical_points(j, delta, h)
    for k, tc in enumerate(crit):
        ax.axvline(tc, color="tab:red", lw=1.2, ls="-")
        ax.text(tc, OMEGA_MAX * (0.92 - 0.12 * k), f"θ*{k + 1}", color="tab:red", fontsize=8, ha="center",
                bbox={"fc": "white", "lw": 0, "alpha": 0.8, "pad": 0.5})
    cstar = standing.c_star(j, delta, h)
    if cstar is not None:
        ax.contour(T, W, c, levels=[cstar], colors="tab:orange", linewidths=2.2)
    with np.errstate(invalid="ignore"):
        kap = np.asarray(standing.kappa(th, j, delta, h))
    ax.plot(th, kap, "--", color="tab:green", lw=1.3)
    ax.plot(th, -kap, "--", color="tab:green", lw=1.3)
    for k, s in enumerate(stat):
        stable = k == 0 and standing.lower_equilibrium_stable(j, delta, h) and len(stat) == 2
        ax.plot(s, 0.0, "o", ms=6, mfc="k" if stable else "white", mec="k", zorder=5)
    ax.set_xlim(*window)
    ax.set_ylim(-OMEGA_MAX, OMEGA_MAX)
    if window == (-2 * math.pi, 0.0):
        ax.set_xticks(np.arange(-2, 0.01, 0.5) * math.pi)
        ax.set_xticklabels(["−2π", "−3π/2", "−π", "−π/2", "0"])
    ax.set_xlabel("θ (rad)")
    ax.set_ylabel("θ' (per unit τ)")
    region = standing.fig5_region(j, delta, h)
    zoom = "" if window == (-2 * math.pi, 0.0) else f"\nzoom θ ∈ [{window[0]:.2f}, {window[1]:.2f}]"
    ax.set_title(f"{ex.name}: j = {j:g}, δ = {delta:g}, h = {h:g}\n(r = {math.hypot(delta, h):.3f}; "
                 f"type {region.portrait.cyrillic}, {region.label}){zoom}", fontsize=8.5)
    return key_numbers(ex)


def key_numbers(ex: Example) -> dict:
    """The numbers behind one example (JSON-ready)."""
    j, delta, h = ex.params
    region = standing.fig5_region(j, delta, h)
    return {"name": ex.name, "j": j, "delta": delta, "h": h, "r": math.hypot(delta, h),
            "portrait": region.portrait.value, "fig5_label": region.label,
            "stationary_points": standing.stationary_points(j, delta),
            "lower_stable": standing.lower_equilibrium_stable(j, delta, h),
            "critical_points": standing.critical_points(j, delta, h),
            "c_star2": standing.c_star(j, delta, h),
            "omega_at_theta2_star": standing.omega_at_critical(j, delta, h),
            "theta_ddot_at_theta2_star": standing.theta_ddot_at_critical(j, delta, h),
            "kappa_type": standing.kappa_type(j, h).value,
            "kappa_roots": standing.kappa_roots(j, h), "kappa_poles": standing.kappa_poles(j, h),
            "stability_deltas": standing.stability_deltas(j, h)}


def _phase_legend(fig, ncol: int) -> None:
    """The key of the phase portraits (Figs. 3, 6, 7), under the panels."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Patch(fc="#9ecae1", alpha=0.55, label="R_z > 0 (corrected (1.8))"),
               Line2D([], [], color="0.35", lw=0.8, label="level sets of (1.4)"),
               Line2D([], [], color="k", lw=1.1, label="separatrices"),
               Line2D([], [], color="tab:orange", lw=2.2, label="θ'(c*₂, θ)"),
               Line2D([], [], color="tab:green", ls="--", lw=1.3, label="±κ(θ) (3.3)"),
               Line2D([], [], color="tab:red", lw=1.2, label="critical angles θ*₁,₂ (2.1)"),
               Line2D([], [], ls="", marker="o", mfc="k", mec="k", label="stable stationary point (2.2)"),
               Line2D([], [], ls="", marker="o", mfc="white", mec="k", label="unstable stationary point")]
    fig.legend(handles=handles, loc="lower center", ncol=ncol, frameon=False)


def draw_phase_figure(name: str, title: str, examples: tuple[Example, ...], grids: Grids, out: Path,
                      ncols: int, zoom: bool = False) -> tuple[list[Path], list[dict]]:
    """A figure of phase-plane panels (Figs. 3, 6, 7); ``zoom`` adds a row of panels zoomed on
    the critical lines (one column per example)."""
    plt = _plt()
    nrows = 2 if zoom else math.ceil(len(examples) / ncols)
    if zoom and len(examples) == 1:      # one example: full plane and zoom side by side
        nrows, ncols = 1, 2
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.7 * nrows + 1.7), squeeze=False)
    full_axes = list(axes.flat)[:len(examples)] if not zoom else axes[0][:len(examples)]
    numbers = [draw_portrait(ax, ex, grids.portrait_n) for ax, ex in zip(full_axes, examples, strict=True)]
    if zoom:
        zoom_axes = axes[0][1:] if len(examples) == 1 else axes[1]
        for ax, ex in zip(zoom_axes, examples, strict=True):
            draw_portrait(ax, ex, grids.portrait_n, window=zoom_window(ex))
    for ax in list(axes.flat)[len(examples) * (2 if zoom else 1):]:
        ax.axis("off")
    fig.suptitle(f"Beletsky & Golubitskaya, {title}")
    ncol_key = 4 if fig.get_figwidth() > 10 else 2
    _phase_legend(fig, ncol_key)
    readable(fig)
    fig.tight_layout(rect=(0, (0.25 + 0.32 * math.ceil(8 / ncol_key)) / fig.get_figheight(), 1, 1))
    return _save(fig, out, name), numbers


def draw_fig4(out: Path) -> tuple[list[Path], list[dict]]:
    """Fig. 4: κ(θ) = ±√f(θ) of (3.4) for the strips 1°–3° at j = 1.2 (δ does not enter)."""
    plt = _plt()
    fig, axes = plt.subplots(1, len(FIG4), figsize=(13, 4.4))
    th = np.linspace(-2 * math.pi, 0.0, 4001)
    numbers = []
    for ax, ex in zip(axes, FIG4, strict=True):
        j, _, h = ex.params
        with np.errstate(invalid="ignore"):
            kap = np.asarray(standing.kappa(th, j, 0.0, h))
        ax.plot(th, kap, color="tab:green", lw=1.6, label="κ(θ) = ±√f(θ)")
        ax.plot(th, -kap, color="tab:green", lw=1.6)
        for p in standing.kappa_poles(j, h):
            ax.axvline(p, ls=":", color="k", lw=1.0)
        roots = standing.kappa_roots(j, h)
        ax.plot(roots, np.zeros_like(roots), "s", color="tab:purple", ms=5, label="roots θ1…θ4 of f")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_xlim(-2 * math.pi, 0.0)
        ax.set_ylim(-3.0, 3.0)
        ax.set_xticks(np.arange(-2, 0.01, 0.5) * math.pi)
        ax.set_xticklabels(["−2π", "−3π/2", "−π", "−π/2", "0"])
        ax.set_xlabel("θ (rad)")
        ax.set_title(f"{ex.name}: j = {j:g}, h = {h:g} (κ type {standing.kappa_type(j, h).value})\n"
                     "dotted: poles θ_h", fontsize=9)
        numbers.append({"name": ex.name, "j": j, "h": h, "kappa_type": standing.kappa_type(j, h).value,
                        "roots": roots, "poles": standing.kappa_poles(j, h)})
    axes[0].set_ylabel("θ' (per unit τ)")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=2, frameon=False)
    fig.suptitle("Beletsky & Golubitskaya, Fig. 4: variants of the curve κ(θ) (3.3)–(3.4); "
                 "j = 1.2, 2√(j − 1) = 0.894", fontsize=10)
    readable(fig)
    fig.tight_layout(rect=(0, 0.6 / fig.get_figheight(), 1, 1))
    return _save(fig, out, "fig4"), numbers


def draw_fig5(grids: Grids, out: Path) -> list[Path]:
    """Fig. 5: strips 1°–3° (solid) × portrait sectors (dashed) for j < 2 and j ≥ 2."""
    plt = _plt()
    fig, axes = plt.subplots(1, len(FIG5_PLANES), figsize=(11, 4.8))
    for ax, j, win in zip(axes, FIG5_PLANES, FIG5_WINDOWS, strict=True):
        deltas, hs, codes, labels = fig5_grid(j, grids.strip_n, *win)
        ax.pcolormesh(deltas, hs, codes, cmap="tab20", vmin=-0.5, vmax=19.5, shading="nearest",
                      alpha=0.55, rasterized=True)
        _boundaries(ax, j, style_portrait="--", style_strip="-", window=win)
        _label_regions(ax, deltas, hs, codes, lambda c, labels=labels: labels[c])
        ax.set_title(f"j = {j:g} ({'j < 2' if j < 2 else 'j ≥ 2'})", fontsize=10)
    _legend_below(fig, axes[0], 5)
    fig.suptitle("Beletsky & Golubitskaya, Fig. 5: strips 1°–3° of the κ-curve (solid) and portrait "
                 f"sectors (dashed); labels from standing.fig5_region (grid {grids.strip_n}²)", fontsize=9.5)
    readable(fig)
    fig.tight_layout(rect=(0, 0.9 / fig.get_figheight(), 1, 1))
    return _save(fig, out, "fig5")


def _legend_below(fig, ax, ncol: int) -> None:
    """The boundary legend of a map figure, under the panels (so that it hides no label)."""
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, frameon=False)


def _save(fig, out: Path, name: str) -> list[Path]:
    plt = _plt()
    paths = [out / f"{name}.{ext}" for ext in ("png", "svg")]
    for path in paths:
        save(fig, path)
    plt.close(fig)
    return paths


def check_examples() -> None:
    """The examples lie where their names say (else the figure would mislabel the paper)."""
    for ex in FIG3:
        got = standing.classify(*ex.params).cyrillic
        if got != ex.name:
            raise InvalidParameterError(f"Fig. 3 example {ex.name} classifies as {got}: {ex}")
    for ex in FIG6 + FIG7:
        got = standing.fig5_region(*ex.params).label
        if got != ex.name:
            raise InvalidParameterError(f"Fig. 6/7 example {ex.name} lies in {got}: {ex}")
    for ex in FIG4:
        got = standing.kappa_type(ex.j, ex.h).value
        if got != ex.name:
            raise InvalidParameterError(f"Fig. 4 example {ex.name} is of κ type {got}: {ex}")


def write_regimes_csv(path: Path, rows: list[tuple], prov: dict) -> Path:
    """The Fig. 2 grid: j, δ, h, portrait value (a b v g d: theory.standing.Portrait); line 1 is
    provenance; a path ending in ``.gz`` is written gzip-compressed."""
    opener = gzip.open if path.suffix == ".gz" else open
    with atomic.temporary(path) as tmp, opener(tmp, "wt", newline="") as fh:
        fh.write("# provenance: " + json.dumps(to_jsonable(prov), sort_keys=True) + "\n")
        w = csv.writer(fh)
        w.writerow(["j", "delta", "h", "portrait"])
        w.writerows((f"{j:g}", repr(d), repr(h), p) for j, d, h, p in rows)
    return path


#: the captions of Figs. 2–7 (the report page shows them under the figures)
CAPTIONS = {
    "fig2.png": "Fig. 2 of Beletsky & Golubitskaya, from theory: the types а–д of the phase portrait in the "
                "planes j = 1.5 and j = 3 over (δ, h), with the surfaces δ = 1, (2.6) and r = j.",
    "fig3.png": "Fig. 3, from theory: phase portraits of types а–д on θ ∈ [−2π, 0]; shaded R_z > 0 "
                "(corrected "
                "(1.8)), grey level sets of (1.4), black separatrices, orange θ'(c*₂, θ), green dashed ±κ(θ) "
                "(3.3), red the critical angles θ*₁,₂ (2.1), dots the stationary points (filled: stable).",
    "fig4.png": "Fig. 4, from theory: the three variants 1°–3° of the curve κ(θ) = ±√f(θ) of (3.4) at j = "
                "1.2, "
                "with the poles (dotted) and the roots of f (squares).",
    "fig5.png": "Fig. 5, from theory: the strips 1°–3° of the κ-curve (solid lines) and the portrait sectors "
                "(dashed) for j = 1.2 and j = 2, each region labelled as in the paper.",
    "fig6.png": "Fig. 6, from theory: the regions R_z > 0 in the sectors 2°б and 2°в of strip 2° (top: whole "
                "plane, bottom: zoom on the critical angles); same key as Fig. 3.",
    "fig7.png": "Fig. 7, from theory: the region R_z > 0 in sector 3°в (left: whole plane, right: zoom); "
                "same key as Fig. 3.",
}


@validate.self_checked(out=validate.Folder(), grids=validate.Instance(Grids), progress=validate.Flag())
def run(out: Path, grids: Grids = QUICK, progress: bool = True) -> dict:
    """Draw Figs. 2–7 into ``out``; return the JSON summary (also ``out/figures_standing.json``)."""
    if min(grids.map_n, grids.strip_n) < 10 or grids.portrait_n < 21:
        raise InvalidParameterError(
            f"grids too coarse to draw (map_n, strip_n >= 10, portrait_n >= 21): {grids}")
    check_examples()
    out.mkdir(parents=True, exist_ok=True)
    params = {"grids": grids, "planes_j": PLANES, "delta_max": DELTA_MAX, "h_max": H_MAX,
              "omega_max": OMEGA_MAX, "fig3": FIG3, "fig4": FIG4, "fig6": FIG6, "fig7": FIG7}
    prov = provenance(params)
    files: list[Path] = []
    numbers: dict[str, list] = {}
    steps = ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7"]
    for step in track(steps, "figures standing", enabled=progress):
        if step == "fig2":
            paths, rows = draw_fig2(grids, out)
            files += paths + [write_regimes_csv(out / "fig2_regimes.csv.gz", rows, prov)]
        elif step == "fig3":
            paths, numbers["fig3"] = draw_phase_figure(
                "fig3", "Fig. 3: phase portraits of types а–д (support fixed at +δ)", FIG3, grids, out, 3)
            files += paths
        elif step == "fig4":
            paths, numbers["fig4"] = draw_fig4(out)
            files += paths
        elif step == "fig5":
            files += draw_fig5(grids, out)
        else:
            exs, title = ((FIG6, "Fig. 6: regions R_z > 0 in strip 2° (sectors 2°б, 2°в)") if step == "fig6"
                          else (FIG7, "Fig. 7: region R_z > 0 in strip 3°, sector 3°в"))
            paths, numbers[step] = draw_phase_figure(step, title, exs, grids, out, len(exs), zoom=True)
            files += paths
    files.append(out / "figures_standing.json")  # this summary, written last
    drawn = {f: c for f, c in CAPTIONS.items() if out.joinpath(f).exists()}
    payload = {"files": [f.name for f in files], "examples": numbers, CAPTIONS_KEY: drawn, "provenance": prov}
    write_json(out / "figures_standing.json", payload)
    return payload


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval figures standing``."""
    parser.add_argument("--full", action="store_true",
                        help=f"dense grids ({FULL.map_n}²/{FULL.strip_n}² maps, {FULL.portrait_n}² phase "
                             f"planes) instead of the quick {QUICK.map_n}²/{QUICK.strip_n}² / "
                             f"{QUICK.portrait_n}²")


def run_cli(args: argparse.Namespace) -> int:
    """Entry point of ``legval figures standing``."""
    payload = run(Path(args.out), FULL if args.full else QUICK, progress=not args.quiet)
    if args.json:
        print(json.dumps(to_jsonable(payload), indent=2))
    else:
        print(f"wrote {len(payload['files'])} files to {args.out}: {', '.join(payload['files'])}")
    return 0
