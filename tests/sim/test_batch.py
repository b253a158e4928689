"""sim.batch: the batched rollout gives simulate_static's F, N, trajectory and stick/slip verdicts."""

import pytest
from numpy.testing import assert_allclose

from legval.sim.batch import StaticCase, simulate_static_batch
from legval.sim.static import simulate_static, torques_on_path
from legval.theory.errors import InvalidParameterError, ModelError
from legval.theory.static_force import LegParams, max_friction

HEAVY = LegParams.uniform_rods(l1=0.15, l2=0.19, m1=0.3, m2=0.3, delta=0.1, mu=0.5, h=0.24,
                               M1max=43.0, M2max=30.0)

#: the Fig. 2 leg (l2 = 0.17 m) with light uniform links on a slightly tilted plane (SI)
LIGHT = LegParams.uniform_rods(l1=0.15, l2=0.17, m1=0.3, m2=0.3, delta=0.05, mu=0.2, h=0.24, M1max=43.0,
                               M2max=8.6)


def _cases():
    out = []
    for p, gamma, x in ((LIGHT, 1, -0.1), (LIGHT, 1, 0.15), (HEAVY, -1, 0.05)):
        o = max_friction(p, x, gamma)
        out.append(StaticCase(p, x, gamma, float(o.M1), float(o.M2)))            # at the optimum: sticks
        out.append(StaticCase(p, x, gamma, *torques_on_path(p, x, gamma, 1.02)))  # 2 % past: slips
    return out


@pytest.fixture(scope="module")
def both():
    cases = _cases()
    batch = simulate_static_batch(cases, nthread=2)
    loop = [simulate_static(c.params, c.x, c.gamma, c.M1, c.M2, with_provenance=False).run for c in cases]
    return cases, batch, loop


def test_same_verdicts(both):
    cases, batch, loop = both
    assert [b.sticks for b in batch] == [r.sticks for r in loop], "stick/slip verdicts differ"
    assert [b.sticks for b in batch] == [True, False] * 3, "optimum sticks, 2 % past it slips"


def test_same_forces(both):
    """F, N at the end and the pre-load: the same up to a re-solve of the constraint.

    Tolerance 1e-9 relative + 1e-9 N: the batch reads F, N by ``mj_forward`` at the state where the
    loop's last ``mj_step`` solved them, but with another solver warm start, so they agree to the
    solver tolerance (1e-12) times the load, not bitwise. Measured (mujoco 4.0.1 and 4.1.0): at most
    8e-11 N (the whirling case x = 0.15, γ = 1, 2 % past the optimum, whose foot strikes the plane
    with F = 36 N at the end on 4.1.0), ≤ 3e-14 N in the other cases. The pre-load is the same
    bracketing and Brent solve on the same model on both paths: measured bitwise equal, rtol 1e-12.
    """
    cases, batch, loop = both
    for c, b, r in zip(cases, batch, loop, strict=True):
        ids = f"x={c.x}, gamma={c.gamma}, M=({c.M1:.4g}, {c.M2:.4g})"
        assert_allclose([b.F, b.N], [r.F, r.N], rtol=1e-9, atol=1e-9, err_msg=f"F, N for {ids}")
        assert_allclose([b.F_start, b.N_start, b.penetration], [r.F_start, r.N_start, r.penetration],
                        rtol=1e-12, err_msg=f"pre-load for {ids}")


def test_rigid_prediction_and_its_error_as_simulate_static_has_them(both):
    # the rigid F, N of (1.20) are one closed form on both paths: equal to the last bit; the
    # errors F/F_rigid - 1 then agree to the F tolerance of test_same_forces (1e-9 relative)
    cases, batch, _ = both
    for c, b in zip(cases, batch, strict=True):
        r = simulate_static(c.params, c.x, c.gamma, c.M1, c.M2, with_provenance=False)
        assert (b.F_rigid, b.N_rigid) == (r.F_rigid, r.N_rigid), c
        assert_allclose([b.rel_error_F, b.rel_error_N], [r.rel_error_F, r.rel_error_N], rtol=0,
                        atol=2e-9, err_msg=f"x={c.x}, gamma={c.gamma}")


def test_same_trajectory(both):
    """Slip distance, slip speed and the end contact: the batch steps the loop's trajectory.

    ``Rollout.rollout`` runs ``mj_step`` from the loop's pre-loaded state with its warm start and
    controls, and the batch reads each quantity at the state where the loop's ``data`` stands, so
    these agree to round-off of the read-out: rtol 1e-12, atol 1e-15 m (m/s). Measured: bitwise
    equal in all six cases on mujoco 4.0.1 and 4.1.0.

    No looser tolerance would measure anything physical. The slipping case x = 0.15, γ = 1 is not a
    foot sliding to a stop: the foot leaves the plane within 0.05 s and the leg whirls (the hip
    turns over 20 times in 1.5 s, striking the plane again and again), a chaotic motion. Measured
    with the loop alone, 1e-15 rad added to q1 at t = 0 changes its slip distance by 86 % (4.1.0)
    to 20× (4.0.1), and the loop's own slip distance is +0.021 m on 4.0.1 and −0.142 m on 4.1.0:
    any difference of the trajectories shows as O(1), so a per-cent tolerance would only pass by
    chance. What is robust about this case is its verdict (slip speed 0.01-0.5 m/s under those
    perturbations, against the 1e-6 m/s threshold), checked by test_same_verdicts.
    """
    cases, batch, loop = both
    for c, b, r in zip(cases, batch, loop, strict=True):
        ids = f"x={c.x}, gamma={c.gamma}, M=({c.M1:.4g}, {c.M2:.4g})"
        assert_allclose([b.displacement, b.slip_speed, b.depth_end],
                        [r.displacement, r.slip_speed, r.depth_end], rtol=1e-12, atol=1e-15,
                        err_msg=f"displacement, slip speed, end depth for {ids}")
        assert b.in_contact == r.in_contact, f"end contact for {ids}"
        assert (b.settle_time, b.hold_time) == (r.settle_time, r.hold_time), f"windows for {ids}"


def test_bad_input():
    with pytest.raises(InvalidParameterError, match="at least one case"):
        simulate_static_batch([])
    with pytest.raises(InvalidParameterError, match="nthread"):
        simulate_static_batch(_cases()[:1], nthread=0)
    p = LIGHT
    with pytest.raises(ModelError, match=r"\(1.18\)"):  # torques pulling the foot off the plane
        o = max_friction(p, 0.05, 1)
        simulate_static_batch([StaticCase(p, 0.05, 1, -float(o.M1) * 5, -float(o.M2) * 5)])


def test_errors_report_keeps_the_good_cases(both):
    cases, _, loop = both
    p = LIGHT
    o = max_friction(p, 0.05, 1)
    bad = StaticCase(p, 0.05, 1, -float(o.M1) * 5, -float(o.M2) * 5)  # lifts the foot: N < 0 (1.18)
    out = simulate_static_batch([cases[0], bad, cases[1]], errors="report")
    assert isinstance(out[1], ModelError), "the bad case carries its error"
    assert [out[0].sticks, out[2].sticks] == [loop[0].sticks, loop[1].sticks]
    # identical runs of the good cases: same 1e-9 N tolerance as test_same_forces
    assert_allclose([out[0].F, out[2].F], [loop[0].F, loop[1].F], rtol=1e-9, atol=1e-9,
                    err_msg="F of the good cases next to a bad one")
    with pytest.raises(InvalidParameterError, match="errors"):
        simulate_static_batch(cases[:1], errors="ignore")
