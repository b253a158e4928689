"""legval design leg: the grid choice against a brute-force oracle, the refinement, the M2⁰ rule,
bad input, and the chosen design confirmed in MuJoCo."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.experiments.commands import main
from legval.experiments.leg import design
from legval.theory.errors import LegvalError
from legval.theory.static_force import inverse_kinematics, max_friction

SMALL = design.DesignSpec(n_l2=3, n_M2=2, stance_steps=8, step=0.08, l2_range=(0.15, 0.21),
                          M2max_range=(8.6, 30.0), mu=0.5, m1=0.3, m2=0.3, refine_points=401)


def _oracle_stance_min(spec, gamma, l2, M2, xs):
    """min F* over the stance by one scalar max_friction per point; None if any point is impossible."""
    p = spec.leg(l2, M2)
    values = []
    for x in xs:
        try:
            F = float(max_friction(p, float(x), gamma).F)
            q1 = float(inverse_kinematics(p, float(x), gamma).q1)
        except LegvalError:
            return None
        if not -p.l1 * math.cos(q1) > -p.h:  # knee on or below the plane
            return None
        values.append(F)
    return min(values)


def test_grid_choice_matches_brute_force_oracle():
    res = design.design_leg(SMALL)
    best = None
    for gamma in (1, -1):
        for l2 in np.linspace(*SMALL.l2_range, SMALL.n_l2):
            M2 = SMALL.M2max_range[1]  # the rule without target_F: the largest M2⁰
            p = SMALL.leg(float(l2), M2)
            dx = SMALL.step / SMALL.stance_steps
            xs0 = -p.x_star * (1 - design.END_GAP)
            k = 0
            while xs0 + (k + SMALL.stance_steps) * dx <= -xs0 + 1e-12:
                pts = xs0 + dx * np.arange(k, k + SMALL.stance_steps + 1)
                v = _oracle_stance_min(SMALL, gamma, float(l2), M2, pts)
                if v is not None and (best is None or v > best[0]):
                    best = (v, gamma, float(l2), float(pts[0]))
                k += 1
    g = res.grid_best
    assert (g.gamma, g.l2) == (best[1], best[2]), "chosen (gamma, l2) differs from the brute force"
    # same grid point: x0 agrees to round-off of the grid construction
    assert_allclose(g.x0, best[3], atol=1e-12, err_msg="stance start x0")
    assert_allclose(g.min_F, best[0], rtol=1e-12, err_msg="min F* over the stance")


def test_refinement_never_lowers_the_guaranteed_traction():
    res = design.design_leg(SMALL)
    g, b = res.grid_best, res.best
    p = SMALL.leg(b.l2, b.M2max)
    fine_grid = design.stance_minimum(p, g.gamma, g.x0, SMALL.step, SMALL.refine_points)[0]
    assert b.min_F >= fine_grid, "refined stance guarantees less than the grid stance"
    assert abs(b.x0 - g.x0) <= SMALL.step / SMALL.stance_steps + 1e-12, "refinement stays within one step"
    # a 10x finer check of the refined stance: F* is Lipschitz in x, so its minimum on 4001 points
    # cannot lie more than ~1e-3 relative below the 401-point one (spacing 2e-4 m vs 2e-5 m)
    finer = design.stance_minimum(p, b.gamma, b.x0, SMALL.step, 4001)[0]
    assert_allclose(finer, b.min_F, rtol=1e-3, err_msg="stance minimum on a 10x finer sample")


def test_M2_rule_largest_and_target():
    res = design.design_leg(SMALL)
    per_M2 = {M2: max(d.min_F for d in res.ranking if d.M2max == M2) for M2 in SMALL.M2_grid()}
    low, high = per_M2[SMALL.M2max_range[0]], per_M2[SMALL.M2max_range[1]]
    # a bigger knee-torque box (2.1) contains the smaller: the best guarantee cannot drop
    assert high >= low and res.best.M2max == SMALL.M2max_range[1]
    cheap = design.design_leg(SMALL.__class__(**{**vars(SMALL), "target_F": low * 0.99}))
    assert cheap.best.M2max == SMALL.M2max_range[0] and cheap.best.min_F >= low * 0.99


@pytest.mark.parametrize("changes, match", [
    ({"step": 0.0}, "step"),
    ({"l2_range": (0.2, 0.15)}, "l2_range"),
    ({"n_l2": 0}, "n_l2"),
    ({"mu": -1.0}, "mu"),
], ids=["step_zero", "l2_range_reversed", "n_l2_zero", "mu_negative"])
def test_bad_spec(changes, match):
    with pytest.raises(LegvalError, match=match):
        design.DesignSpec(**changes)


def test_step_longer_than_the_reach_is_a_clear_error():
    with pytest.raises(LegvalError, match="no leg of the grid has a stance"):
        design.design_leg(design.DesignSpec(step=0.9, n_l2=2, n_M2=1))


def test_target_out_of_reach_is_a_clear_error():
    with pytest.raises(LegvalError, match="no design reaches target_F"):
        design.design_leg(SMALL.__class__(**{**vars(SMALL), "target_F": 1e6}))


@pytest.mark.slow
def test_chosen_design_confirmed_in_mujoco(slow_scale):
    res = design.design_leg(SMALL)
    rows = design.confirm(SMALL, res.best, points=2 if slow_scale == "reduced" else 3)
    for r in rows:
        assert r["sticks_at_optimum"], f"foot slipped under the optimal torques at x = {r['x']}"
        # static equilibrium: F exact up to pose drift (~1e-5 relative, measured)
        assert_allclose(r["F_sim"], r["F_star"], rtol=1e-5, err_msg=f"F at the optimum, x = {r['x']}")
        assert not r["sticks_above"], f"foot held 2 % past the Coulomb threshold at x = {r['x']}"


def test_cli(tmp_path, capsys):
    rc = main(["design", "leg", "--out", str(tmp_path), "--n-l2", "3", "--n-M2", "2", "--step", "0.08",
               "--sim-points", "0"])
    assert rc == 0 and "design: gamma=" in capsys.readouterr().out
    assert (tmp_path / "design_leg.png").stat().st_size > 0 and (tmp_path / "design_ranking.csv").exists()
    assert main(["design", "leg", "--out", str(tmp_path), "--step", "-1"]) == 2
