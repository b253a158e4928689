"""Checks of theory/robot_leg.py: the generalized Problem 2.1 (asymmetric box, cap on N) against
``scipy.optimize.linprog`` (HiGHS), against ``max_friction`` on symmetric boxes, and the round-foot
statics against the paper's leg at each pose."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import linprog

from legval.theory.errors import InfeasibleTorqueLimitsError, InvalidParameterError, UnreachableFootError
from legval.theory.robot_leg import (
    LegStatics,
    SagittalLeg,
    TorqueBox,
    TractionRegime,
    equivalent_params,
    leg_max_friction,
    leg_statics,
    max_friction_box,
    sagittal_pose,
    solve_traction,
    torques_on_path,
    traction_path,
)
from legval.theory.static_force import LegParams, Regime, force_coefficients, max_friction

#: the leg of Fig. 2 (4.1) and a heavy variant with off-axis mass centres
FIG2 = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
HEAVY = LegParams(l1=0.2, l2=0.25, a1=0.08, b1=0.02, a2=0.1, b2=-0.015, m1=3.0, m2=2.0, mu=0.6,
                  h=0.3, M1max=20.0, M2max=12.0, delta=0.1)


def lp_oracle(c: dict, mu: float, box: TorqueBox, n_max: float | None,
              s: int) -> tuple[bool, float, float, float]:
    """(feasible, F*, N_min, N_max) from linprog: max s·F over the box with s·F ≥ 0, s·F ≤ μN,
    N ≤ n_max; then min and max N over {F = F*} (the optimal set)."""
    f = np.array([c["f1"], c["f2"]])
    n = np.array([c["n1"], c["n2"]])
    a_ub = [-s * f, s * f - mu * n]
    b_ub = [s * c["f0"], mu * c["n0"] - s * c["f0"]]
    if n_max is not None:
        a_ub.append(n)
        b_ub.append(n_max - c["n0"])
    bounds = [(box.lo1, box.hi1), (box.lo2, box.hi2)]
    r = linprog(-s * f, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
    if r.status == 2:
        return False, math.nan, math.nan, math.nan
    assert r.status == 0, r.message
    F = float(f @ r.x + c["f0"])
    # the optimal set, with F held to the optimum by an equality (within HiGHS's 1e-7 feasibility)
    out = []
    for sign in (1, -1):
        q = linprog(sign * n, A_ub=a_ub, b_ub=b_ub, A_eq=[f], b_eq=[F - c["f0"]], bounds=bounds,
                    method="highs")
        assert q.status == 0, q.message
        out.append(float(n @ q.x + c["n0"]))
    return True, F, out[0], out[1]


def random_case(rng: np.random.Generator) -> tuple[dict, float, TorqueBox, float | None, int]:
    c = {k: float(rng.normal(0, 5)) for k in ("f1", "f2", "n1", "n2")}
    c["f0"], c["n0"] = float(rng.normal(0, 20)), float(rng.normal(20, 20))
    if rng.random() < 0.2:  # the degenerate case of x = 0: F independent of M2
        c["f2"] = 0.0
    if rng.random() < 0.1:
        c["f1"] = 0.0
    lo1, lo2 = rng.uniform(-30, 5, 2)
    box = TorqueBox(float(lo1), float(lo1 + rng.uniform(1, 40)), float(lo2), float(lo2 + rng.uniform(1, 40)))
    n_max = None if rng.random() < 0.4 else float(rng.uniform(1, 150))
    return c, float(rng.uniform(0.1, 1.5)), box, n_max, int(rng.choice([1, -1]))


@pytest.mark.slow
def test_solve_traction_matches_linprog_on_random_cases(slow_scale: str) -> None:
    """800 random LPs (80 in reduced size; 20 % with f2 = 0, 10 % with f1 = 0, boxes not
    containing 0, caps, both directions): the same verdict as HiGHS, F* to 1e-7 of the problem's
    force scale, and the optimal set's N range to 1e-6 of it (HiGHS's own feasibility tolerance
    is 1e-7 per row, so its values are good to about that; the closed form is exact to
    round-off). Every returned point satisfies the constraints to 1e-12 of the scale."""
    rng = np.random.default_rng(20261224)
    n_feasible = n_degenerate = 0
    cases = 800 if slow_scale == "full" else 80
    for _ in range(cases):
        c, mu, box, n_max, s = random_case(rng)
        ok, F_lp, Nlo_lp, Nhi_lp = lp_oracle(c, mu, box, n_max, s)
        opt = solve_traction(**c, mu=mu, box=box, n_max=n_max, direction=s)
        w1, w2 = max(abs(box.lo1), abs(box.hi1)), max(abs(box.lo2), abs(box.hi2))
        scale_f = abs(c["f1"]) * w1 + abs(c["f2"]) * w2 + abs(c["f0"])
        scale_n = abs(c["n1"]) * w1 + abs(c["n2"]) * w2 + abs(c["n0"])
        scale = max(scale_f, scale_n, 1.0)
        assert bool(opt.solved) == ok, (c, mu, box, n_max, s, opt.regime)
        if not ok:
            assert opt.regime[()] is TractionRegime.INFEASIBLE and np.isnan(opt.F)
            continue
        n_feasible += 1
        F, N, M1, M2 = float(opt.F), float(opt.N), float(opt.M1), float(opt.M2)
        assert abs(F - F_lp) <= 1e-7 * scale, (F, F_lp)
        assert abs(float(opt.N_min) - Nlo_lp) <= 1e-6 * scale
        assert abs(float(opt.N_max) - Nhi_lp) <= 1e-6 * scale
        tol = 1e-12 * scale
        assert box.lo1 <= M1 <= box.hi1 and box.lo2 <= M2 <= box.hi2
        assert s * F >= -tol and s * F <= mu * N + tol
        assert n_max is None or N <= n_max + tol
        assert abs(N - float(opt.N_min)) <= tol  # the representative is the least N
        if not opt.N_unique:
            n_degenerate += 1
            assert Nhi_lp - Nlo_lp > 1e-6 * scale
    assert n_feasible > cases // 3 and n_degenerate > cases // 40  # the sample exercises both kinds


def test_symmetric_box_equals_max_friction() -> None:
    """On the box (2.1) without a cap, max_friction_box is the paper's closed form: F* equal to
    1e-12 relative and the same regime at every x; the torques equal where N* is unique. Not
    bitwise: the two choose among candidate points that coincide in exact arithmetic (a corner
    on the friction line) in a different order, and their F then differs in the last bits."""
    for p in (FIG2, HEAVY):
        lo, hi = p.reach_interval()
        x = np.linspace(lo, hi, 401)[1:-1]
        for gamma in (1, -1):
            ref = max_friction(p, x, gamma, errors="report")
            opt = max_friction_box(p, x, gamma, errors="report")
            ok = ref.valid
            assert np.array_equal(ok, opt.solved)
            assert_allclose(opt.F[ok], ref.F[ok], rtol=1e-12, atol=1e-12 * np.nanmax(np.abs(ref.F)))
            names = {TractionRegime.BOX_VERTEX: Regime.BOX_VERTEX,
                     TractionRegime.FRICTION_EDGE_M1: Regime.FRICTION_EDGE_M1,
                     TractionRegime.FRICTION_EDGE_M2: Regime.FRICTION_EDGE_M2}
            uniq = ok & opt.N_unique
            mapped = np.array([names.get(r) for r in opt.regime[uniq]], dtype=object)
            assert np.array_equal(mapped, ref.regime[uniq])
            for a, b in ((opt.M1, ref.M1), (opt.M2, ref.M2), (opt.N, ref.N)):
                assert_allclose(a[uniq], b[uniq], rtol=1e-10, atol=1e-10 * np.nanmax(np.abs(b)))
            bitwise = np.mean(opt.F[ok] == ref.F[ok])
            assert bitwise > 0.5  # most entries take the same arithmetic path


def test_normal_force_through_the_hip_axis_is_not_unique() -> None:
    """At x = 0 the line of action of the normal force passes through O1, f2 = 0 (1.20): F does not
    depend on M2 and N* is any value of a segment — reported, with F* = M1⁰/h there (massless
    leg, μ = 0.6: the hip at its bound, (3.12) at x = 0)."""
    opt = max_friction_box(FIG2.replace(mu=0.6), 0.0, 1)
    assert not opt.N_unique and float(opt.N_max) - float(opt.N_min) > 1.0
    assert_allclose(float(opt.F), FIG2.M1max / FIG2.h, rtol=1e-12)  # massless FIG2: (3.12) at x = 0
    near = max_friction_box(FIG2.replace(mu=0.6), 1e-3, 1)
    assert near.N_unique


def test_asymmetric_box_shifts_the_optimum() -> None:
    """Lowering only the upper knee bound below the optimum's M2 changes F*; changing the bound the
    optimum does not use (the lower one) changes nothing, to the bit."""
    x = 0.05
    base = max_friction_box(HEAVY, x, 1)
    M2 = float(base.M2)
    b = TorqueBox.of(HEAVY)
    used_hi = M2 > 0
    other = TorqueBox(b.lo1, b.hi1, b.lo2 * (1 if used_hi else 0.5), b.hi2 * (0.5 if not used_hi else 1))
    same = max_friction_box(HEAVY, x, 1, box=other)
    assert float(same.F) == float(base.F)
    cut = TorqueBox(b.lo1, b.hi1, b.lo2, 0.5 * M2) if used_hi else TorqueBox(b.lo1, b.hi1, 0.5 * M2, b.hi2)
    assert float(max_friction_box(HEAVY, x, 1, box=cut).F) < float(base.F)


def test_cap_on_n_binds_and_gives_mu_n_max_at_most() -> None:
    """With N ≤ n_max below the uncapped N*, F* ≤ μ n_max (2.3) and the cap is active."""
    x = np.linspace(0.02, 0.2, 10)
    free = max_friction_box(HEAVY, x, 1)
    cap = 0.5 * float(np.min(free.N))
    capped = max_friction_box(HEAVY, x, 1, n_max=cap)
    assert np.all(capped.F <= HEAVY.mu * cap * (1 + 1e-12))
    assert np.all(np.abs(capped.N - cap) <= 1e-9 * cap)
    assert all(r in (TractionRegime.FRICTION_CAP, TractionRegime.CAP_EDGE_M1, TractionRegime.CAP_EDGE_M2)
               for r in capped.regime)


def random_leg(rng: np.random.Generator) -> SagittalLeg:
    return SagittalLeg(l1=float(rng.uniform(0.15, 0.3)), l2=float(rng.uniform(0.15, 0.3)),
                       a1=float(rng.uniform(-0.05, 0.2)), b1=float(rng.uniform(-0.05, 0.05)),
                       a2=float(rng.uniform(-0.05, 0.2)), b2=float(rng.uniform(-0.05, 0.05)),
                       m1=float(rng.uniform(0, 2)), m2=float(rng.uniform(0, 1)),
                       foot_radius=float(rng.uniform(0, 0.04)))


def test_round_foot_statics_equal_the_papers_leg_at_each_pose() -> None:
    """The contact-point statics (moments at C) equal (1.20) of the paper's leg whose link 2 runs
    from the knee to C, with the calf's mass centre rotated into that link, at random legs, poses
    and slopes: to 1e-9 relative (two different formulas, conditioned by 1/sin q2)."""
    rng = np.random.default_rng(7)
    for _ in range(60):
        leg = random_leg(rng)
        h = float(rng.uniform(0.6, 0.9)) * (leg.l1 + leg.l2)
        x = float(rng.uniform(-0.5, 0.5)) * math.sqrt((leg.l1 + leg.l2 - leg.foot_radius) ** 2 - h**2 + 1e-9)
        gamma, delta, mu = int(rng.choice([1, -1])), float(rng.uniform(-0.3, 0.3)), 0.6
        pose = sagittal_pose(leg, x, h, gamma)
        if pose.invalid:
            continue
        k = leg_statics(leg, pose, delta)
        p, gc = equivalent_params(leg, x, h, gamma, delta, mu, TorqueBox.symmetric(10, 10))
        ref = force_coefficients(p, x, gc)
        for name in ("f1", "f2", "f0", "n1", "n2", "n0"):
            a, b = float(getattr(k, name)), float(getattr(ref, name))
            scale = max(abs(float(getattr(ref, n))) for n in ("f1", "f2", "n1", "n2"))
            scale *= 1 if name[1] != "0" else 50  # f0, n0: torques of ~50 N·m in N
            assert abs(a - b) <= 1e-9 * max(scale, 1.0), (name, a, b)
        # the equivalent leg's IK reproduces the hip angle
        assert_allclose(float(ref.config.q1), float(pose.q1), atol=1e-12)


def test_point_foot_is_the_papers_leg() -> None:
    """r = 0: the robot-leg optimum is max_friction of the same LegParams (F* to 1e-12)."""
    p = HEAVY
    leg = SagittalLeg(l1=p.l1, l2=p.l2, a1=p.a1, b1=p.b1, a2=p.a2, b2=p.b2, m1=p.m1, m2=p.m2, foot_radius=0.0)
    x = np.linspace(-0.2, 0.25, 37)
    _, opt = leg_max_friction(leg, x, p.h, 1, delta=p.delta, mu=p.mu, box=TorqueBox.of(p), errors="report")
    ref = max_friction(p, x, 1, errors="report")
    ok = ref.valid
    assert np.array_equal(ok, opt.solved)
    assert_allclose(opt.F[ok], ref.F[ok], rtol=1e-12)


def test_report_flags_per_element_and_raise_raises() -> None:
    leg = SagittalLeg(l1=0.2, l2=0.2, a1=0.1, b1=0.0, a2=0.1, b2=0.0, m1=1.0, m2=0.2, foot_radius=0.02)
    x = np.array([0.0, 0.5, np.nan, 0.05])
    _, opt = leg_max_friction(leg, x, 0.3, 1, mu=0.6, box=TorqueBox(-20, 15, -30, 25), errors="report")
    assert [r for r in opt.regime] == [opt.regime[0], TractionRegime.UNREACHABLE, TractionRegime.UNREACHABLE,
                                       opt.regime[3]]
    assert opt.solved[0] and opt.solved[3] and np.isnan(opt.F[1])
    with pytest.raises(UnreachableFootError, match="1.24"):
        leg_max_friction(leg, x[:2], 0.3, 1, mu=0.6, box=TorqueBox(-20, 15, -30, 25))
    with pytest.raises(InvalidParameterError, match="finite"):
        leg_max_friction(leg, x, 0.3, 1, mu=0.6, box=TorqueBox(-20, 15, -30, 25))
    # all entries unreachable: flagged, no stand-in needed
    _, none = leg_max_friction(leg, np.array([1.0, 2.0]), 0.3, 1, mu=0.6, box=TorqueBox(-1, 1, -1, 1),
                               errors="report")
    assert all(r is TractionRegime.UNREACHABLE for r in none.regime)
    with pytest.raises(InfeasibleTorqueLimitsError):  # a box far from the weight's torques
        leg_max_friction(leg, 0.05, 0.3, 1, mu=0.6, box=TorqueBox(50, 60, 50, 60))


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(box=(1, 2)), "TorqueBox"), (dict(direction=0), "direction"), (dict(n_max=0.0), "n_max"),
    (dict(mu=-1.0), "mu"), (dict(direction=True), "direction")])
def test_bad_arguments(kwargs: dict, match: str) -> None:
    args = dict(f1=1.0, f2=1.0, f0=0.0, n1=1.0, n2=-1.0, n0=5.0, mu=0.5, box=TorqueBox(-1, 1, -1, 1))
    args.update(kwargs)
    with pytest.raises(InvalidParameterError, match=match):
        solve_traction(**args)


@pytest.mark.parametrize("bounds", [(1, 1, -1, 1), (2, 1, -1, 1), (-1, 1, math.nan, 1), (-1, 1, True, 2)])
def test_bad_box(bounds: tuple) -> None:
    with pytest.raises(InvalidParameterError, match="TorqueBox"):
        TorqueBox(*bounds)


def _statics(c: dict) -> LegStatics:
    z = np.zeros(())
    return LegStatics(**{k: np.asarray(c[k]) for k in ("f1", "f2", "f0", "n1", "n2", "n0")}, G1=z, G2=z)


def test_traction_path_leaves_the_cone_at_lambda_one() -> None:
    """On random problems without a cap: along the path λ = s·F/(μN) takes the value asked to
    1e-12 (a 2×2 linear solve on forces of O(100 N)), grows with t past the optimum, starts at
    the optimum's λ; on a friction edge the bound torque stays put and λ(optimum) = 1; at a box
    vertex the torque moved past λ = 1 leaves the box."""
    rng = np.random.default_rng(29)
    seen: set[TractionRegime] = set()
    for _ in range(400):
        c, mu, box, _, s = random_case(rng)
        opt = solve_traction(c["f1"], c["f2"], c["f0"], c["n1"], c["n2"], c["n0"], mu, box, None, s)
        regime = opt.regime[()]
        if regime not in (TractionRegime.BOX_VERTEX, TractionRegime.FRICTION_EDGE_M1,
                          TractionRegime.FRICTION_EDGE_M2) or float(opt.N) <= 1e-6:
            continue
        k = _statics(c)
        path = traction_path(k, float(opt.M1), float(opt.M2), regime, mu, s)
        f, n = np.array([c["f1"], c["f2"]]), np.array([c["n1"], c["n2"]])

        def lam_of(M: np.ndarray) -> float:
            return s * (f @ M + c["f0"]) / (mu * (n @ M + c["n0"]))  # noqa: B023

        assert abs(lam_of(path.M) - path.lam_optimum) <= 1e-12
        scale = 1 + abs(float(opt.F))
        for lam in (0.99, 1.0, 1.01):
            if lam < path.lam_optimum:
                continue
            M = torques_on_path(k, path, lam, mu, s)
            N = n @ M + c["n0"]
            assert abs(s * (f @ M + c["f0"]) - lam * mu * N) <= 1e-12 * scale * 10, (regime, lam)
            t = (M - path.M) @ path.d
            assert t >= -1e-12 * scale, "λ grows along d from the optimum"
        past = torques_on_path(k, path, 1.01, mu, s)
        if regime is TractionRegime.BOX_VERTEX:
            assert path.lam_optimum <= 1 + 1e-12
            inside = box.lo1 <= past[0] <= box.hi1 and box.lo2 <= past[1] <= box.hi2
            assert not inside or path.lam_optimum > 1.01, "past the threshold the torques leave the box"
        else:
            assert path.lam_optimum == 1.0
            bound = 0 if regime is TractionRegime.FRICTION_EDGE_M1 else 1
            assert past[bound] == path.M[bound]
        seen.add(regime)
    assert len(seen) == 3, seen  # every regime was exercised


def test_traction_path_is_the_two_link_legs_on_a_symmetric_box() -> None:
    """For the paper's leg (symmetric box, direction +1) the path is the one legval.sim.static
    follows: the same line (legval.sim.static orients a box edge +M_i, here λ grows along d) and the
    same torques at λ = 1.01 (same algebra: round-off)."""
    from legval.sim.static import threshold_path
    from legval.sim.static import torques_on_path as paper_torques

    for params, x, gamma in ((FIG2, -0.085, 1), (FIG2, 0.127, 1), (HEAVY, 0.05, -1), (HEAVY, -0.1, 1)):
        opt = max_friction(params, x, gamma)
        kk = force_coefficients(params, x, gamma)
        k = LegStatics(f1=kk.f1, f2=kk.f2, f0=kk.f0, n1=kk.n1, n2=kk.n2, n0=kk.n0, G1=kk.f0, G2=kk.f0)
        regime = TractionRegime[opt.regime[()].name]
        path = traction_path(k, float(opt.M1), float(opt.M2), regime, params.mu, 1)
        _, d, _ = threshold_path(params, x, gamma)
        cos = path.d @ d / (np.linalg.norm(path.d) * np.linalg.norm(d))
        assert abs(abs(cos) - 1) <= 1e-12
        assert_allclose(torques_on_path(k, path, 1.01, params.mu, 1), paper_torques(params, x, gamma, 1.01),
                        rtol=1e-12, atol=1e-12)


def test_traction_path_refuses_a_capped_optimum() -> None:
    k = _statics({"f1": 1.0, "f2": 2.0, "f0": 0.0, "n1": -1.0, "n2": 3.0, "n0": 50.0})
    with pytest.raises(InvalidParameterError, match="cap"):
        traction_path(k, 1.0, 1.0, TractionRegime.CAP_EDGE_M1, 0.5, 1)
