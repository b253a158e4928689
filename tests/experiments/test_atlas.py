"""legval atlas static / standing: physical facts of the table, resumability, and the Dask executor
giving the same numbers as the local pool."""

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.experiments.biped import atlas as atlas_standing
from legval.experiments.commands import main
from legval.experiments.common.sweep import executor, read_table
from legval.experiments.leg import atlas as atlas_static
from legval.theory.errors import InvalidParameterError
from legval.theory.standing import first_integral, vertical_reaction

#: 2·1·1·2·1·2·1·2 = 16 legs: both masses, both knee bends, two M2⁰ and two l2
TINY = atlas_static.StaticGrid(M2max=(8.6, 30.0), delta=(0.05,), m1=(0.0,), m2=(0.0, 0.3), mu=(0.2,),
                               gamma=(1, -1), h=(0.24,), l2=(0.15, 0.19))
TINY_STANDING = atlas_standing.StandingGrid(j=(2.0,), delta=(0.3, 1.2), h=(0.5,), amplitude=(0.01, 0.8),
                                            omega0=(0.0, 0.3))


def _num(rows, key):
    return np.array([float(r[key]) if r[key] != "" else math.nan for r in rows])


@pytest.fixture(scope="module")
def static_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("atlas_static")
    with executor(2, "thread") as ex:
        summary = atlas_static.run(TINY, out, ex, points=21, sim_cases=2, chunk_size=4)
    return out, summary, read_table(out / "atlas_static.csv")


def test_static_table_covers_the_grid(static_run):
    out, summary, rows = static_run
    assert summary["complete"] and summary["legs"] == 16 and len(rows) == 16 * 21
    for name in ("atlas_static_curves.png", "atlas_static_sim.png", "atlas_static.json"):
        assert (out / name).stat().st_size > 0, name


def test_static_massless_F_star_below_bound_3_12(static_run):
    rows = [r for r in static_run[2] if float(r["m2"]) == 0]
    F, bound = _num(rows, "F_star"), _num(rows, "bound")
    # (3.12) bounds F for the massless leg; 1e-9 relative allows round-off in (2.12)/(2.19)
    assert np.all(F <= bound * (1 + 1e-9)), "F* exceeds the bound (3.12) of the massless leg"


def test_static_F_star_nondecreasing_in_M2max(static_run):
    rows = static_run[2]
    key = lambda r: (r["m2"], r["gamma"], r["l2"], r["point"])  # noqa: E731
    low = {key(r): float(r["F_star"]) for r in rows if float(r["M2max"]) == 8.6}
    high = {key(r): float(r["F_star"]) for r in rows if float(r["M2max"]) == 30.0}
    # a bigger torque box (2.1) contains the smaller one, so F* cannot drop; 1e-12 relative: round-off
    bad = [k for k in low if not high[k] >= low[k] * (1 - 1e-12) - 1e-12]
    assert not bad, f"F* dropped when M2⁰ grew at {bad[:3]}"


def test_static_simulated_cases_stick_at_F_star(static_run):
    sim = [r for r in static_run[2] if r.get("sim_status")]
    assert len(sim) == 2 and all(r["sim_status"] == "ok" and r["sticks"] == "True" for r in sim)
    # static equilibrium makes the contact force exact up to pose drift (~1e-5 relative, measured)
    assert_allclose(_num(sim, "F_sim"), _num(sim, "F_star"), rtol=1e-5, err_msg="simulated F vs F*")


def test_static_interrupted_then_resumed_gives_the_same_table(tmp_path, static_run):
    with ThreadPoolExecutor(2) as ex:
        part = atlas_static.run(TINY, tmp_path, ex, points=21, sim_cases=2, chunk_size=4, max_chunks=2)
        assert not part["complete"] and part["theory_computed"] == 2
        assert not (tmp_path / "atlas_static.csv").exists()
        full = atlas_static.run(TINY, tmp_path, ex, points=21, sim_cases=2, chunk_size=4)
    assert full["theory_reused"] == 2 and full["theory_computed"] == 2  # 16 legs / 4 = 4 chunks
    assert read_table(tmp_path / "atlas_static.csv") == static_run[2], "resumed table differs"


def test_static_bad_points(tmp_path):
    with pytest.raises(InvalidParameterError, match="points"), ThreadPoolExecutor(1) as ex:
        atlas_static.run(TINY, tmp_path, ex, points=2)


def test_static_cli(tmp_path):
    rc = main(["atlas", "static", "--out", str(tmp_path), "--points", "5", "--sim", "0", "--pool", "thread",
               "--quiet"])
    assert rc == 0 and len(read_table(tmp_path / "atlas_static.csv")) == len(atlas_static.QUICK.legs()) * 5


def test_cli_dask_without_a_scheduler_is_a_clean_error(tmp_path, capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if the extra were not installed
    rc = main(["atlas", "standing", "--out", str(tmp_path), "--dask", "tcp://127.0.0.1:1", "--quiet"])
    assert rc == 2 and "legval[distributed]" in capsys.readouterr().err


@pytest.fixture(scope="module")
def standing_rows(tmp_path_factory):
    out = tmp_path_factory.mktemp("atlas_standing")
    with executor(2, "thread") as ex:
        summary = atlas_standing.run(TINY_STANDING, out, ex, sim_cases=2, chunk_size=3)
    assert summary["complete"] and summary["cases"] == 8 and summary["simulated_ok"] == 2
    return read_table(out / "atlas_standing.csv")


def test_standing_liftoff_events_have_zero_Rz_and_conserve_the_first_integral(standing_rows):
    lifted = [r for r in standing_rows if r["reason"] == "RZ_ZERO"]
    assert lifted, "the grid includes δ = 1.2 (type б), whose motion lifts off"
    for r in lifted:
        j, d, h = float(r["j"]), float(r["delta"]), float(r["h"])
        th, om = float(r["theta_event"]), float(r["omega_event"])
        # the event is located by Brent on E = 0 at rtol 1e-10: R_z = 0 to ~1e-8 (R_z is O(1))
        assert abs(vertical_reaction(th, om, j, d, h)) < 1e-7, f"R_z at lift-off for {r}"
        c0 = first_integral(float(r["theta0"]), float(r["omega0"]), j, d, h)
        # (1.4) is conserved along (1.2); the integrator's rtol 1e-10 over τ ≤ 100 gives ~1e-8
        assert_allclose(first_integral(th, om, j, d, h), c0, rtol=1e-6, atol=1e-8,
                        err_msg=f"first integral (1.4) at lift-off vs start for {r}")


def test_standing_small_amplitude_period_tends_to_the_linear_one(standing_rows):
    rows = [r for r in standing_rows if r["period"] != "nan" and float(r["amplitude"]) == 0.01]
    assert rows, "δ = 0.3, h = 0.5 has a stable lower equilibrium: a = 0.01 oscillates"
    # the period's amplitude correction is O(a²): a = 0.01 rad gives ~1e-4 relative
    assert_allclose(_num(rows, "period"), _num(rows, "period_linear"), rtol=1e-3,
                    err_msg="exact period at a = 0.01 vs the small-oscillation period (2.3)")


def test_standing_simulated_cases_lift_off_when_theory_says(standing_rows):
    sim = [r for r in standing_rows if r.get("sim_status") == "ok"]
    assert {r["reason"] for r in sim} == {"RZ_ZERO", "BOUNDED"}, "the subset holds both outcomes"
    for r in sim:
        if r["reason"] == "BOUNDED":  # R_z > 0 on the whole orbit: no lift-off within the horizon
            assert r["t_liftoff_sim"] == "nan", f"simulated lift-off where theory has none: {r}"
        else:
            # soft-contact lag (~2.5 time constants, measured) and slip onset as R_z -> 0 shift the
            # simulated zero of F_Z by ~0.5 ms (measured -0.48 ms at delta = 1.2, h = 2): 2 ms
            assert abs(float(r["t_liftoff_sim"]) - float(r["t_liftoff_theory"])) < 2e-3, f"lift-off time {r}"


def test_standing_cli(tmp_path):
    assert main(["atlas", "standing", "--out", str(tmp_path), "--pool", "thread", "--max-chunks", "1",
                 "--quiet"]) == 0
    assert not (tmp_path / "atlas_standing.csv").exists(), "stopped after one chunk: no table yet"


def test_dask_local_cluster_gives_the_same_numbers_as_the_local_pool(tmp_path, static_run, standing_rows):
    distributed = pytest.importorskip("distributed", reason="Dask test needs the optional extra "
                                      "legval[distributed] (pip install 'legval[distributed]')")
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=2,
                                  dashboard_address=None) as cluster:
        with executor(dask=cluster.scheduler_address) as ex:
            s = atlas_static.run(TINY, tmp_path / "static", ex, points=21, sim_cases=2, chunk_size=4)
            t = atlas_standing.run(TINY_STANDING, tmp_path / "standing", ex, sim_cases=2, chunk_size=3)
    assert s["complete"] and t["complete"]
    # same code, same inputs: the numbers must be identical, not merely close
    assert read_table(tmp_path / "static" / "atlas_static.csv") == static_run[2]
    assert read_table(tmp_path / "standing" / "atlas_standing.csv") == standing_rows
