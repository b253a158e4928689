"""sim.batch: the batched rollout gives the same F, N and stick/slip verdicts as simulate_static."""

import pytest
from numpy.testing import assert_allclose

from legval.experiments.bench.core import STATIC_LP_LEG
from legval.sim.batch import StaticCase, simulate_static_batch
from legval.sim.static import simulate_static, torques_on_path
from legval.theory.errors import InvalidParameterError, ModelError
from legval.theory.static_force import LegParams, max_friction

HEAVY = LegParams.uniform_rods(l1=0.15, l2=0.19, m1=0.3, m2=0.3, delta=0.1, mu=0.5, h=0.24,
                               M1max=43.0, M2max=30.0)


def _cases():
    out = []
    for p, gamma, x in ((STATIC_LP_LEG, 1, -0.1), (STATIC_LP_LEG, 1, 0.15), (HEAVY, -1, 0.05)):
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
    cases, batch, loop = both
    for c, b, r in zip(cases, batch, loop, strict=True):
        ids = f"x={c.x}, gamma={c.gamma}, M=({c.M1:.4g}, {c.M2:.4g})"
        # identical initial state and steps; the force read-out re-solves the constraint at the last
        # pre-step state with another warm start: equal to the solver tolerance (1e-12) — 1e-9 abs in N
        assert_allclose([b.F, b.N], [r.F, r.N], rtol=1e-9, atol=1e-9, err_msg=f"F, N for {ids}")
        assert_allclose([b.F_start, b.N_start, b.penetration], [r.F_start, r.N_start, r.penetration],
                        rtol=1e-12, err_msg=f"pre-load for {ids}")
        if r.sticks:  # a held foot: the same equilibrium to 1e-12 m
            assert_allclose(b.displacement, r.displacement, atol=1e-12, err_msg=f"displacement for {ids}")
        else:  # a sliding foot amplifies the warm-start difference (measured 0.3 % over 2 cm): 2 %
            assert_allclose(b.displacement, r.displacement, rtol=0.02, err_msg=f"slip distance for {ids}")


def test_bad_input():
    with pytest.raises(InvalidParameterError, match="at least one case"):
        simulate_static_batch([])
    with pytest.raises(InvalidParameterError, match="nthread"):
        simulate_static_batch(_cases()[:1], nthread=0)
    p = STATIC_LP_LEG
    with pytest.raises(ModelError, match=r"\(1.18\)"):  # torques pulling the foot off the plane
        o = max_friction(p, 0.05, 1)
        simulate_static_batch([StaticCase(p, 0.05, 1, -float(o.M1) * 5, -float(o.M2) * 5)])


def test_errors_report_keeps_the_good_cases(both):
    cases, _, loop = both
    p = STATIC_LP_LEG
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
