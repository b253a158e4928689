"""``legval figures standing`` (Beletsky & Golubitskaya, Figs. 2–7): files written, the plotted
classification is the paper's, every example lies where its label says, provenance kept."""

import csv
import gzip
import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.experiments.biped import figures as fs
from legval.experiments.commands import main
from legval.theory import standing
from legval.theory.errors import InvalidParameterError

SMALL = fs.Grids(map_n=40, portrait_n=61, strip_n=40)


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    """One CLI run on coarse grids (the quick grids are patched smaller to keep this ~5 s)."""
    d = tmp_path_factory.mktemp("figures_standing")
    mp = pytest.MonkeyPatch()
    mp.setattr(fs, "QUICK", SMALL)
    try:
        rc = main(["figures", "standing", "--quiet", "--out", str(d)])
    finally:
        mp.undo()
    assert rc == 0
    return d


@pytest.mark.parametrize("name", ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7"])
def test_image_files_are_written(out, name):
    png, svg = out / f"{name}.png", out / f"{name}.svg"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
    # not blank: ink on > 2 % of the pixels (the line art of Fig. 4: 4.9 %) in > 16 colours (a blank
    # canvas: 0 %, 1 colour)
    from PIL import Image

    a = np.asarray(Image.open(png).convert("RGB"))
    ink, colours = (a.min(axis=-1) < 240).mean(), len(np.unique(a.reshape(-1, 3), axis=0))
    assert ink > 0.02 and colours > 16, f"{png} looks blank: ink {ink:.1%}, {colours} colours"
    assert b"<svg" in svg.read_bytes()[:2000], f"{svg} is not an SVG"


def _paper_type(j, delta, h):
    """The paper's definition of the types а–д (§2, Fig. 2), written out independently."""
    r = math.hypot(delta, h)
    if delta < 1 and h >= (j - delta**2) / math.sqrt(1 - delta**2):
        return "d"
    if r < j:
        return "a" if delta <= 1 else "b"
    return "g" if delta <= 1 else "v"


def test_plotted_regime_map_is_the_classification(out):
    with gzip.open(out / "fig2_regimes.csv.gz", "rt", newline="") as fh:
        prov = json.loads(fh.readline()[len("# provenance: "):])
        rows = list(csv.DictReader(fh))
    assert prov["git_revision"] and prov["versions"]["numpy"], "provenance names the revision"
    assert {float(r["j"]) for r in rows} == set(fs.PLANES)
    assert len(rows) == len(fs.PLANES) * SMALL.map_n**2, "every grid point of both planes is written"
    rng = np.random.default_rng(4)
    sample = [rows[k] for k in rng.choice(len(rows), 400, replace=False)]
    for r in sample:
        j, d, h = float(r["j"]), float(r["delta"]), float(r["h"])
        assert r["portrait"] == standing.classify(j, d, h).value, f"classify at {(j, d, h)}"
        # exact: grid points on a boundary are resolved by the same closed/open convention; a
        # point within 1e-12 of a surface is skipped (round-off decides it either way)
        near = min(abs(d - 1), abs(math.hypot(d, h) - j),
                   abs(h - (j - d * d) / math.sqrt(1 - d * d)) if d < 1 else 1.0)
        if near > 1e-12:
            assert r["portrait"] == _paper_type(j, d, h), f"paper's definition at {(j, d, h)}"
    seen = {(float(r["j"]), r["portrait"]) for r in rows}
    assert {p for jj, p in seen if jj == 1.5} == {"a", "b", "v", "g", "d"}, "all five types at j = 1.5"


def test_examples_lie_where_their_labels_say():
    for ex in fs.FIG3:
        assert _paper_type(*ex.params) == {"а": "a", "б": "b", "в": "v", "г": "g", "д": "d"}[ex.name]
    for ex in fs.FIG6 + fs.FIG7:
        j, d, h = ex.params
        assert standing.fig5_region(j, d, h).label == ex.name
    # Fig. 6 sectors by the paper's own bounds: 2°б is √(j² − h²) < δ ≤ δ₁, 2°в is δ₁ < δ < δ₂, with
    # δ₁,₂ the roots of (3.7) h = (j − δ²)/√(1 − δ²), solved here by brentq on each side of √(2 − j)
    from scipy.optimize import brentq

    j, h = 1.2, 1.0
    g = lambda d: (j - d * d) / math.sqrt(1 - d * d) - h  # noqa: E731
    d1, d2 = brentq(g, 0.0, math.sqrt(2 - j)), brentq(g, math.sqrt(2 - j), 0.999999)
    assert math.sqrt(j * j - h * h) < fs.FIG6[0].delta <= d1 < fs.FIG6[1].delta < d2
    assert fs.FIG7[0].h >= fs.FIG7[0].j and fs.FIG7[0].delta > 1, "3°в: h ≥ j, δ > 1"
    for ex, strip in zip(fs.FIG4, ("1°", "2°", "3°"), strict=True):
        f = np.asarray(standing.kappa_f(np.linspace(-2 * np.pi, 0, 20001), *ex.params))
        n_roots = int(np.sum(np.diff(np.sign(f[np.isfinite(f)])) != 0))
        # sign changes of f: 1° only at the 2 poles, 2° at 2 poles + 4 roots, 3° at 2 roots
        assert n_roots == {"1°": 2, "2°": 6, "3°": 2}[strip], f"sign changes of f for {strip}"


def test_summary_json_has_key_numbers_with_provenance(out):
    payload = json.loads((out / "figures_standing.json").read_text())
    assert all((out / f).stat().st_size > 0 for f in payload["files"])
    assert payload["provenance"]["parameters"]["grids"] == {"map_n": 40, "portrait_n": 61, "strip_n": 40}
    for ex in payload["examples"]["fig3"] + payload["examples"]["fig6"] + payload["examples"]["fig7"]:
        j, d, h = ex["j"], ex["delta"], ex["h"]
        for th in ex["critical_points"]:
            # Φ(θ*) = 0 to round-off of the closed form (2.1) (terms of size ≤ j + r ~ 3)
            assert_allclose(j + h * math.cos(th) + d * math.sin(th), 0.0, atol=1e-12,
                            err_msg=f"Phi at theta* of {ex['name']}")
        for th in ex["stationary_points"]:
            assert_allclose(math.sin(th), -d, atol=1e-14, err_msg=f"sin theta° of {ex['name']} (2.2)")
        if ex["omega_at_theta2_star"] is not None:
            # θ'² = (F + c*₂)/Φ² on the level c*₂ at θ*₂ ± ε tends to (2.9). F − F(θ*₂) and Φ² are
            # both O(ε²); the mean of ±ε removes the O(ε) term and Richardson (ε, 2ε) the O(ε²)
            # one. ε = 1e-3: cancellation error ~1e-14·|F|/Φ² ~ 1e-7 relative: rtol 1e-5
            th2 = ex["critical_points"][-1]

            def w2(e, th2=th2, j=j, d=d, h=h, c=ex["c_star2"]):
                return np.mean([(standing.F_potential(th2 + s, j, d, h) + c)
                                / standing.Phi(th2 + s, j, d, h) ** 2 for s in (-e, e)])

            assert_allclose((4 * w2(1e-3) - w2(2e-3)) / 3, ex["omega_at_theta2_star"] ** 2, rtol=1e-5,
                            err_msg=f"theta'(c2*, theta2*)^2 of {ex['name']}")


def test_too_coarse_grid_is_a_typed_error(tmp_path):
    with pytest.raises(InvalidParameterError, match="too coarse"):
        fs.run(tmp_path, fs.Grids(map_n=5, portrait_n=61, strip_n=40), progress=False)
