"""``legval figures static``: Figs. 2–6 of Bolotnik & Kumakshev (1997), the F*(x) atlas of §4.

Fig. 2: l1 = 0.15 m, M1⁰ = 43 N·m (4.1), M2⁰ = 8.6 N·m, m1 = m2 = 0, μ = 0.2, γ = +1,
h = 0.24 m, l2 = l1 + 0.01(i − 1), i = 1…8 (each curve labelled i), the bound (3.12) dashed.

Figs. 3–6: γ = +1 (Figs. 3, 4) and γ = −1 (Figs. 5, 6) with M2⁰ = 10 N·m (Figs. 3, 5) and
30 N·m (Figs. 4, 6); l2 ∈ {0.15, 0.17, 0.19, 0.21} m, dropping an l2 that violates (4.5)
max(l1, h − l1) ≤ l2 < h (so three curves at h = 0.2 m, as in the paper). The paper draws x = 0
dashed and (3.12) dotted in Figs. 3–6; here every figure uses one notation: (3.12) dashed black,
x = 0 dotted grey, x = −μh solid grey. The paper does not print its (h, μ) grid; ours is
h ∈ {0.20, 0.24, 0.28} m × μ ∈ {0.2, 0.5, 1.0}, chosen so that the panels show every behaviour
§4.1–§4.4 describes:

* μh < x* for every l2 (μ = 0.2: μh ≤ 0.056 m < x* ≥ 0.108 m): curves end at a finite F*(−x*);
* μh ≥ x* (μ = 1, h = 0.28: μh = 0.28 m ≥ x* for all l2; μ = 1, h = 0.24: for l2 ≤ 0.17 m):
  the vertical asymptote x = −x* of 3°;
* the local maximum and minimum left of x2 of §4.1 (μ = 0.2) moving together and merging as μ
  and h grow (gone at μ = 1, h = 0.28 m for l2 ≤ 0.19 m; l2 = 0.21 m needs μ ≈ 1.3, see
  ``legval claims static``, claim "§4.1 extrema");
* the touch intervals [x2, x1], [−x*, x3] (4.2), [x⁽¹⁾, x⁽²⁾] (4.3), [x⁽³⁾, x*] (4.4).

(μh > x_* of §4.3 cannot be shown: x_* of (3.14) exists only if |l1 − l2| > h, which (4.3)
excludes — see docs/errata.md.) Every curve is sampled at ``--points`` foot positions spread
over [−x*, x*] with ``errors="report"``, so unreachable feet are simply absent. Outputs:
``fig2.png/.svg`` … ``fig6.png/.svg``, one CSV of the plotted curves per figure (header line
``# provenance: {json}``), and ``figures_static.json`` (parameters, touch points, provenance).
"""

from __future__ import annotations

import argparse
import csv
import gzip
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from legval.experiments.common.progress import track
from legval.experiments.common.provenance import provenance, to_jsonable, write_json
from legval.experiments.common.targets import CAPTIONS_KEY
from legval.experiments.leg.cases import H_GRID, L1, L2_ATLAS, M1MAX, MU_GRID, admissible_l2, leg
from legval.sim import atomic
from legval.theory import validate
from legval.theory.errors import InvalidParameterError
from legval.theory.static_atlas import characteristic_points, reach_grid
from legval.theory.static_force import LegParams, friction_bound, max_friction

#: plot window: the paper's origin is x = −0.25 m, F* = 0; F* ticks every 100 N
X_LIM = (-0.25, 0.30)
DEFAULT_POINTS = 2000
#: the curves CSV holds every CSV_EVERY-th plotted point of each curve and its last one, as exact
#: doubles (rounding x moves a foot next to ±x* off the reach, or F* by 2.6× next to an asymptote);
#: all 2000 points of a curve are 1.7 MB of CSV per figure even gzip-compressed
CSV_EVERY = 8
QUICK_POINTS = 200


@dataclass(frozen=True)
class FigureSpec:
    """One figure: fixed (γ, M2⁰), a grid of (h, μ) panels, a family of l2 (SI units)."""

    name: str
    gamma: int
    M2max: float
    hs: tuple[float, ...]
    mus: tuple[float, ...]
    l2s: tuple[float, ...]
    bound_style: str
    numbered: bool  # label each curve i (Fig. 2) instead of a legend of l2
    F_top: float = 500.0  # top of the F* axis (N)


@dataclass(frozen=True)
class CurveData:
    """One plotted curve F*(x) (m, N); x holds only the feet where Problem 2.1 is solvable."""

    figure: str
    h: float
    mu: float
    l2: float
    label: str
    params: LegParams
    gamma: int
    x: np.ndarray
    F: np.ndarray


def figure_specs() -> tuple[FigureSpec, ...]:
    """Figs. 2–6 as stated in §4 (Fig. 2) and chosen here (the panel grid of Figs. 3–6)."""
    fig2 = FigureSpec("fig2", 1, 8.6, (0.24,), (0.2,),
                      tuple(round(L1 + 0.01 * (i - 1), 10) for i in range(1, 9)), "--", True, 200.0)
    atlas = [FigureSpec(f"fig{n}", g, m2, H_GRID, MU_GRID, L2_ATLAS, "--", False)
             for n, g, m2 in ((3, 1, 10.0), (4, 1, 30.0), (5, -1, 10.0), (6, -1, 30.0))]
    return (fig2, *atlas)


def compute_curves(spec: FigureSpec, points: int) -> list[CurveData]:
    """Every curve of a figure: F*(x) on ``points`` feet over [−x*, x*] (NaNs dropped)."""
    out = []
    for h in spec.hs:
        for mu in spec.mus:
            for i, l2 in enumerate(spec.l2s, start=1):
                if not admissible_l2(l2, h):
                    continue
                p = leg(l2, h, mu, spec.M2max)
                x = reach_grid(p, points)
                F = max_friction(p, x, spec.gamma, errors="report").F
                keep = np.isfinite(F)
                label = str(i) if spec.numbered else f"l2={l2:.2f}"
                out.append(CurveData(spec.name, h, mu, l2, label, p, spec.gamma, x[keep], F[keep]))
    return out


def _bound_curve(h: float, mu: float) -> tuple[np.ndarray, np.ndarray]:
    """(3.12) on the plot window, NaN (a gap) on the jamming interval −μh ≤ x < 0."""
    x = np.linspace(*X_LIM, 2201)
    b = friction_bound(leg(L2_ATLAS[0], h, mu, 1.0), x)
    return x, np.where(np.isfinite(b), b, np.nan)


#: the line styles of every panel (one notation for Figs. 2–6): the bound (3.12) dashed black,
#: x = 0 dotted grey, x = −μh solid grey
BOUND_STYLE, ZERO_STYLE, MU_H_STYLE = "--", ":", "-"


def draw_panel(ax, spec: FigureSpec, h: float, mu: float, curves: list[CurveData],
               sim: dict[float, tuple[np.ndarray, np.ndarray]] | None = None,
               sim_error: float | None = None, annotate: bool = True) -> None:
    """One (h, μ) panel of a figure: the bound (3.12), the lines x = 0 and x = −μh, the curves F*(x)
    of ``curves`` on that panel (one colour per l2 of ``spec``) and, if given, simulated points
    ``sim[l2] = (x, F)`` (m, N) in the colour of their curve, with ``sim_error`` written on the panel."""
    import matplotlib.pyplot as plt

    colors = plt.get_cmap("viridis")(np.linspace(0, 0.9, len(spec.l2s)))
    xb, b = _bound_curve(h, mu)
    ax.plot(xb, b, BOUND_STYLE, color="black", lw=1.4, label="bound (3.12)")
    ax.axvline(0.0, ls=ZERO_STYLE, color="gray", lw=1.0, label="x = 0")
    ax.axvline(-mu * h, ls=MU_H_STYLE, color="gray", lw=0.8, label="x = −μh")
    for cd in (cd for cd in curves if cd.h == h and cd.mu == mu):
        k = spec.l2s.index(cd.l2)
        label = f"i = {cd.label} (l2 = {cd.l2:.2f} m)" if spec.numbered else f"l2 = {cd.l2:.2f} m"
        ax.plot(cd.x, cd.F, "-", color=colors[k], lw=1.3, label=label)
        if spec.numbered and annotate:
            ax.annotate(cd.label, (cd.x[-1], cd.F[-1]), textcoords="offset points",
                        xytext=(3, -2 + 3 * (k % 2)), color=colors[k])
    for l2, (xs, Fs) in (sim or {}).items():
        k = spec.l2s.index(min(spec.l2s, key=lambda v: abs(v - l2)))
        ax.plot(xs, Fs, "o", ms=5, mfc="none", mec=colors[k], mew=1.3, zorder=5)
    if sim:
        ax.plot([], [], "o", ms=5, mfc="none", mec="k", label="MuJoCo F at M1*, M2*")
        if sim_error is not None:
            ax.text(0.03, 0.96, f"sim: worst |F/F* − 1| = {sim_error:.2g}", transform=ax.transAxes,
                    va="top", bbox={"fc": "white", "ec": "0.7", "pad": 2})
    ax.set_xlim(*X_LIM)
    ax.set_ylim(0.0, spec.F_top)
    ax.set_yticks(np.arange(0.0, spec.F_top + 1, 100.0))
    ax.grid(alpha=0.25)


def panel_title(spec: FigureSpec, h: float, mu: float, with_figure: bool = False) -> str:
    """'h = 0.24 m, μ = 0.5 (μh = 0.120 m)', prefixed by the figure when ``with_figure``."""
    head = f"{spec.name.replace('fig', 'Fig. ')}, " if with_figure else ""
    return f"{head}h = {h:.2f} m, μ = {mu:g} (μh = {mu * h:.3f} m)"


def draw(spec: FigureSpec, curves: list[CurveData], out: Path) -> list[Path]:
    """Render one figure to ``out/<name>.png`` and ``.svg`` (legend under the panels)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from legval.experiments.common.figstyle import fitted_legend, readable, save

    nr, nc = len(spec.hs), len(spec.mus)
    size = (8.0, 5.2) if nr * nc == 1 else (3.9 * nc + 0.6, 3.0 * nr + 1.4)
    fig, axes = plt.subplots(nr, nc, figsize=size, squeeze=False, sharex=True, sharey=True)
    for r, h in enumerate(spec.hs):
        for c, mu in enumerate(spec.mus):
            ax = axes[r][c]
            draw_panel(ax, spec, h, mu, curves)
            ax.set_title(panel_title(spec, h, mu))
            if r == nr - 1:
                ax.set_xlabel("foot position x (m)")
            if c == 0:
                ax.set_ylabel("F* (N)")
    full = max(range(nr * nc), key=lambda k: len(axes[k // nc][k % nc].get_lines()))  # most curves
    handles, labels = axes[full // nc][full % nc].get_legend_handles_labels()
    knee = "γ = +1 (knee forward)" if spec.gamma == 1 else "γ = −1 (knee backward)"
    fig.suptitle(f"Bolotnik & Kumakshev {spec.name.replace('fig', 'Fig. ')}: F*(x), {knee}, "
                 f"M2⁰ = {spec.M2max:g} N·m (theory)")
    readable(fig)
    rows = fitted_legend(fig, handles, labels, ncol=6)  # as many columns as fit the width
    fig.tight_layout(rect=(0, (0.2 + 0.3 * rows) / size[1], 1, 1))
    paths = [out / f"{spec.name}.{ext}" for ext in ("png", "svg")]
    for path in paths:
        save(fig, path)
    plt.close(fig)
    return paths


def write_csv(path: Path, curves: list[CurveData], prov: dict) -> Path:
    """Long-format CSV of the plotted curves with bound (3.12) per point; line 1 is provenance.
    Every :data:`CSV_EVERY`-th point of each curve and its last (exact doubles); a path ending in
    ``.gz`` is written gzip-compressed."""
    opener = gzip.open if path.suffix == ".gz" else open
    with atomic.temporary(path) as tmp, opener(tmp, "wt", newline="") as fh:
        fh.write("# provenance: " + json.dumps(to_jsonable(prov), sort_keys=True) + "\n")
        w = csv.writer(fh)
        w.writerow(["figure", "gamma", "M2max_Nm", "h_m", "mu", "l2_m", "label", "x_m", "F_N",
                    "bound_N"])
        for cd in curves:
            keep = np.unique(np.r_[np.arange(0, len(cd.x), CSV_EVERY), len(cd.x) - 1]) if len(cd.x) else []
            x, F = cd.x[keep], cd.F[keep]
            b = friction_bound(cd.params, x)
            for xi, Fi, bi in zip(x, F, b, strict=True):
                w.writerow([cd.figure, cd.gamma, f"{cd.params.M2max:g}", f"{cd.h:g}", f"{cd.mu:g}",
                            f"{cd.l2:g}", cd.label, repr(float(xi)), repr(float(Fi)),
                            repr(float(bi)) if np.isfinite(bi) else "inf"])
    return path


def _touch_summary(cd: CurveData) -> dict:
    cp = characteristic_points(cd.params, cd.gamma)
    return {"figure": cd.figure, "h": cd.h, "mu": cd.mu, "l2": cd.l2, "x_star": cd.params.x_star,
            "kappa": cd.params.kappa, "touch_intervals": [[iv.lo, iv.hi] for iv in cp.intervals]}


def figure_caption(n: int, curves: list[dict]) -> str:
    """The caption of Fig. ``n`` as drawn (the report page shows it under the figure)."""
    drawn = [c for c in curves if c.get("figure") == f"fig{n}"]
    if n == 2:
        what = ("F*(x), the largest friction force of Problem 2.1, against the foot position x for "
                "l2 = l1 + 0.01(i − 1), i = 1…8 (curve labels), γ = +1, h = 0.24 m, μ = 0.2")
    else:
        knee = "γ = +1 (knee forward)" if n in (3, 4) else "γ = −1 (knee backward)"
        m2 = 10 if n in (3, 5) else 30
        what = (f"F*(x) for {knee}, M2⁰ = {m2} N·m, one panel per (h, μ) and one coloured line per l2 "
                "(legend under the panels)")
    return (f"Fig. {n} of Bolotnik & Kumakshev, from theory only: {what}; black: the bound (3.12), "
            "grey: x = 0 (dotted) and x = −μh (solid)." + (f" {len(drawn)} curves." if drawn else "")
            + " The simulated points on these panels are in the friction section.")


@validate.self_checked(out=validate.Folder(), points=validate.Count(3, lo=3), progress=validate.Flag())
def run(out: Path, points: int = DEFAULT_POINTS, figures: tuple[int, ...] = (2, 3, 4, 5, 6),
        progress: bool = True) -> dict:
    """Compute and draw the given figures (numbers 2–6) into ``out``; return the JSON summary
    (also written to ``out/figures_static.json``)."""
    if points < 3 or not set(figures) <= {2, 3, 4, 5, 6} or not figures:
        raise InvalidParameterError(
            f"figures static needs points >= 3 and figures among 2..6; got points={points}, "
            f"figures={figures}")
    out.mkdir(parents=True, exist_ok=True)
    specs = tuple(s for s in figure_specs() if int(s.name[3:]) in figures)
    files: list[Path] = []
    summary = []
    params = {"l1": L1, "M1max": M1MAX, "m1": 0.0, "m2": 0.0, "delta": 0.0, "points": points,
              "x_lim": X_LIM}
    for spec in track(specs, "figures static", enabled=progress):
        curves = compute_curves(spec, points)
        prov = provenance({**params, "figure": spec})
        files += draw(spec, curves, out)
        files.append(write_csv(out / f"{spec.name}_curves.csv.gz", curves, prov))
        summary += [_touch_summary(cd) for cd in curves]
    files.append(out / "figures_static.json")  # this summary, written last
    payload = {"files": [f.name for f in files], "curves": summary,
               CAPTIONS_KEY: {f"fig{n}.png": figure_caption(n, summary) for n in figures},
               "provenance": provenance({**params, "figures": specs})}
    write_json(out / "figures_static.json", payload)
    return payload


#: the most foot positions per curve ``legval figures static`` takes (each curve is a vectorized
#: solve over its points: 10^6 of them is about 100 MB of arrays per curve)
MAX_FIGURE_POINTS = 1_000_000


def configure(parser: argparse.ArgumentParser) -> None:
    """Options of ``legval figures static``."""
    from legval.experiments.common.options import add_full, add_sized

    add_full(parser, f"{QUICK_POINTS} points per curve (a fast smoke run)", option="--quick")
    add_sized(parser, "--points", DEFAULT_POINTS, QUICK_POINTS, "foot positions per curve", least=3,
              most=MAX_FIGURE_POINTS, switch="--quick")
    parser.add_argument("--figures", type=int, nargs="+", default=[2, 3, 4, 5, 6], metavar="N",
                        choices=(2, 3, 4, 5, 6), help="which figures to draw, of 2 3 4 5 6 (default: all)")


def run_cli(args: argparse.Namespace) -> int:
    """Entry point of ``legval figures static``."""
    payload = run(Path(args.out), args.points, tuple(args.figures), progress=not args.quiet)
    if args.json:
        print(json.dumps(to_jsonable(payload), indent=2))
    else:
        print(f"wrote {len(payload['files'])} files to {args.out}: {', '.join(payload['files'])}")
    return 0
