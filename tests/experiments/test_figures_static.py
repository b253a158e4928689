"""``legval figures static`` (Bolotnik & Kumakshev 1997, Figs. 2–6): files written, curves right,
provenance kept."""

import csv
import gzip
import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.experiments.commands import main
from legval.experiments.leg import figures as fs
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import LegParams, friction_bound, max_friction


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    """One quick CLI run drawing Fig. 2 and Fig. 5 (~3 s)."""
    d = tmp_path_factory.mktemp("figures_static")
    rc = main(["figures", "static", "--quick", "--figures", "2", "5", "--quiet", "--out", str(d)])
    assert rc == 0
    return d


def read_curves(path):
    """(provenance dict, rows) of a gzip-compressed curves CSV."""
    with gzip.open(path, "rt", newline="") as fh:
        first = fh.readline()
        assert first.startswith("# provenance: ")
        rows = list(csv.DictReader(fh))
    return json.loads(first[len("# provenance: "):]), rows


@pytest.mark.parametrize("name", ["fig2", "fig5"])
def test_image_files_are_written(out, name):
    png, svg = out / f"{name}.png", out / f"{name}.svg"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
    assert png.stat().st_size > 20_000, "a PNG of several curves is tens of kB, not a blank image"
    assert b"<svg" in svg.read_bytes()[:2000], f"{svg} is not an SVG"


def test_fig2_curves_are_F_star_and_under_the_bound(out):
    prov, rows = read_curves(out / "fig2_curves.csv.gz")
    assert prov["versions"]["mujoco"] and prov["git_revision"], "provenance must name versions"
    assert prov["parameters"]["figure"]["M2max"] == 8.6
    labels = sorted({r["label"] for r in rows}, key=int)
    assert labels == [str(i) for i in range(1, 9)], "Fig. 2 has the eight curves i = 1..8"
    for i in labels:
        sel = [r for r in rows if r["label"] == i]
        l2 = float(sel[0]["l2_m"])
        # l2 = l1 + 0.01(i - 1) to the 6 digits written by %g
        assert_allclose(l2, 0.15 + 0.01 * (int(i) - 1), atol=1e-9, err_msg=f"l2 of curve {i}")
        x = np.array([float(r["x_m"]) for r in sel])
        F = np.array([float(r["F_N"]) for r in sel])
        p = LegParams.uniform_rods(0.15, l2, 0.0, 0.0, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
        # repr() round-trips floats exactly: the CSV holds max_friction's numbers to 1e-12
        assert_allclose(F, max_friction(p, x, 1).F, rtol=1e-12, err_msg=f"F* of curve {i}")
        b = friction_bound(p, x)
        ok = np.isfinite(b)  # (3.12) is a bound outside the jamming interval only
        # massless leg: F* <= (3.12) (Problem 3.1 relaxes Problem 2.1); 1e-9 relative is the
        # round-off allowance next to the singular ends +-x*
        assert np.all(F[ok] <= b[ok] * (1 + 1e-9)), f"curve {i} exceeds the bound (3.12)"
        assert x.min() >= -p.x_star and x.max() <= p.x_star, "feet within the reach (4.4)"


def test_fig5_drops_l2_violating_4_5(out):
    _, rows = read_curves(out / "fig5_curves.csv.gz")
    assert {r["gamma"] for r in rows} == {"-1"} and {r["M2max_Nm"] for r in rows} == {"10"}
    for h in ("0.2", "0.24", "0.28"):
        l2s = {r["l2_m"] for r in rows if r["h_m"] == h and r["mu"] == "0.5"}
        # (4.5) max(l1, h - l1) <= l2 < h: l2 = 0.21 m is dropped at h = 0.2 m only
        expect = {"0.15", "0.17", "0.19"} | (set() if h == "0.2" else {"0.21"})
        assert l2s == expect, f"l2 family at h = {h} m"


def test_summary_json_lists_files_and_touch_intervals(out):
    payload = json.loads((out / "figures_static.json").read_text())
    assert set(payload["files"]) == {"fig2.png", "fig2.svg", "fig2_curves.csv.gz", "fig5.png",
                                     "fig5.svg", "fig5_curves.csv.gz", "figures_static.json"}
    assert all((out / f).stat().st_size > 0 for f in payload["files"])
    fig2 = [c for c in payload["curves"] if c["figure"] == "fig2"]
    # Fig. 2 (case 4.1, kappa < 1): each curve touches (3.12) on one interval inside (0, x*)
    for c in fig2:
        assert c["kappa"] < 1 and len(c["touch_intervals"]) == 1
        lo, hi = c["touch_intervals"][0]
        assert 0 < lo < hi < c["x_star"]


def test_admissible_l2_is_4_5():
    assert fs.admissible_l2(0.15, 0.24) and not fs.admissible_l2(0.21, 0.2)
    assert not fs.admissible_l2(0.05, 0.28)  # h - l1 = 0.13 > l2: foot cannot reach (4.2)


def test_bad_arguments_raise(tmp_path):
    with pytest.raises(InvalidParameterError, match="figures among 2..6"):
        fs.run(tmp_path, points=100, figures=(7,))
    assert not any(tmp_path.iterdir()), "nothing is written before the arguments are checked"
