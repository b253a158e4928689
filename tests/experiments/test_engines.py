"""The cross-engine table (legval.experiments.leg.engines, `legval friction --engine drake`).

The runs need Drake, the optional extra legval[drake]; those tests skip, saying so, without it.
The bad-input and missing-extra tests run everywhere.
"""

from __future__ import annotations

import math
import sys

import pytest

from legval.experiments.commands import main
from legval.experiments.leg import engines
from legval.experiments.leg.friction import TARGETS
from legval.sim import drake
from legval.sim.static import EDGE_MARGIN, STICK_SPEED

#: MuJoCo chosen and Drake TAMSI, the two settings that resolve the threshold to 1e-7
PAIR = (engines.EngineSetting("mujoco", "chosen", 1, 1e-7), engines.EngineSetting("drake", "tamsi", 1, 1e-7))


@pytest.fixture(scope="module")
def pair() -> dict:
    """Both settings on one case (the massless leg, γ = +1, x = −0.15: the first of the 28)."""
    pytest.importorskip("pydrake", reason=f"Drake is the optional extra legval[drake]: {drake.INSTALL_HINT}")
    return engines.run(threads=1, quiet=True, settings=PAIR, stride=len(engines.cases()))


def test_cases_are_all_on_a_friction_edge() -> None:
    """The table's 28 cases are friction edges: there the held optimum (λ = 1 − EDGE_MARGIN) and the
    optimum itself (λ = 1, limiting) differ, which is what the table's two columns separate."""
    from legval.theory.static_force import Regime, max_friction

    cs = engines.cases()
    assert len(cs) == 28 and len({c.label for c in cs}) == 28
    for c in cs:
        assert max_friction(c.params, c.x, c.gamma).regime[()] is not Regime.BOX_VERTEX, c.label


def test_mujoco_holds_the_optimum_and_drake_creeps_off_it(pair: dict) -> None:
    """Same case, same torques, same rules. MuJoCo (chosen) holds the optimum run EDGE_MARGIN inside the
    cone with |F/F* − 1| within the friction target 1e-4 and finds the threshold within its band.
    Drake's friction is regularized (a sliding speed is needed for any friction force), so at
    F = (1 − 1e-10)μN its foot creeps at ≈ the stiction tolerance 1e-8 m/s and the slip grows the
    demand (F/(μN) rises with it): not held; its threshold lies below 1 but within 1e-4 of it
    (measured 1 − 2.7e-6), held at λ = 0.99 with creep below the 1 µm/s verdict, slower at 0.9."""
    rows = {r["engine"]: r for r in pair["rows"]}
    mj, dr = rows["mujoco"], rows["drake"]
    assert mj["lam_held"] == pytest.approx(1 - EDGE_MARGIN, abs=1e-13)
    assert mj["held_at_optimum"] and abs(mj["F_held_over_F_star_minus_1"]) < TARGETS["rel_err_F"]
    lo, hi = TARGETS["threshold_lambda"]
    assert lo <= mj["lam_stick"] < mj["lam_slip"] <= hi
    assert not dr["held_at_optimum"] and math.isnan(dr["F_held_over_F_star_minus_1"])
    assert not dr["held_at_1"]
    assert 1 - 1e-4 < dr["lam_stick"] < dr["lam_slip"] < 1 - EDGE_MARGIN
    assert abs(dr["F_sus_over_F_star_minus_1"]) < 1e-4
    assert dr["held_at_0.99"] and dr["creep_0.9"] < dr["creep_0.99"] <= STICK_SPEED


def test_summary_and_markdown(pair: dict) -> None:
    """One summary row per setting, in SETTINGS order; the markdown table has a row per setting with
    as many cells as its header, and the counts are the rows' counts."""
    summary = pair["summary"]
    assert [(s["engine"], s["settings"]) for s in summary] == [("mujoco", "chosen"), ("drake", "tamsi")]
    assert [s["held_at_optimum"] for s in summary] == [1, 0]
    lines = engines.markdown(summary).strip().splitlines()
    assert len(lines) == 2 + len(summary)
    cells = [len(line.replace("\\|", "").split("|")) for line in lines]
    assert len(set(cells)) == 1, cells
    assert "mujoco | chosen | 1 | 1 |" in lines[2] and "drake | tamsi | 1 | 0 | — |" in lines[3]


def test_missing_drake_is_a_clear_cli_error(monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture[str], tmp_path) -> None:
    """Without pydrake `legval friction --engine drake` exits 2 naming pip install 'legval[drake]',
    before any run, and writes nothing."""
    monkeypatch.setitem(sys.modules, "pydrake", None)  # import pydrake now raises ImportError
    assert main(["friction", "--engine", "drake", "--quiet", "--out", str(tmp_path / "e")]) == 2
    err = capsys.readouterr().err
    assert "legval[drake]" in err and "Traceback" not in err
    assert not (tmp_path / "e").exists()


def test_every_preset_runs_on_the_installed_drake() -> None:
    """The installed Drake runs every preset (the probe builds and steps a one-sphere plant); TAMSI is
    deprecated upstream, so the day a release removes it this names the preset and Drake's reason."""
    pytest.importorskip("pydrake", reason=f"Drake is the optional extra legval[drake]: {drake.INSTALL_HINT}")
    assert {name: drake.unsupported(s) for name, s in drake.CONTACTS.items()} == dict.fromkeys(drake.CONTACTS)


def test_a_preset_drake_cannot_run_is_named_not_run(monkeypatch: pytest.MonkeyPatch) -> None:
    """A preset the installed Drake refuses (as a release without TAMSI would) is left out of the table
    with its reason, the other settings run, and a direct run of it is a typed error (not pydrake's)."""
    pytest.importorskip("pydrake", reason=f"Drake is the optional extra legval[drake]: {drake.INSTALL_HINT}")
    real = drake.unsupported
    monkeypatch.setattr(drake, "unsupported",
                        lambda s: "RuntimeError: no such approximation" if s.name == "tamsi" else real(s))
    res = engines.run(threads=1, quiet=True, settings=PAIR, stride=len(engines.cases()))
    assert res["unavailable"] == {"drake-tamsi": "RuntimeError: no such approximation"}
    assert [(r["engine"], r["settings"]) for r in res["summary"]] == [("mujoco", "chosen")]
    assert "Not run: drake-tamsi" in engines.markdown(res["summary"], res["unavailable"])
    c = engines.cases()[0]
    with pytest.raises(drake.DrakeSettingUnavailableError, match="'tamsi'.*no such approximation"):
        drake.simulate_static(c.params, c.x, c.gamma, 1.0, 1.0, contact="tamsi")
