"""``legval claims static``: the ledger of Bolotnik & Kumakshev (1997) runs, and its verdicts hold up against
independent oracles — scipy's linprog of Problem 2.1 (not theory.static_force's closed form) and
the closed-form bound (3.12)."""

import json
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import linprog

from legval.experiments.common.ledger import Ledger, Verdict, results_to_json, verdict
from legval.experiments.leg import claims as cs
from legval.theory.static_force import LegParams, force_coefficients, friction_bound


def lp_max_friction(p: LegParams, x: float, gamma: int) -> float:
    """F* of Problem 2.1 by linear programming over the box (2.1) with (2.2), (2.5) (N)."""
    k = force_coefficients(p, np.array([x]), gamma)
    f1, f2, f0, v1, v2, v0 = (float(getattr(k, n)[0]) for n in ("f1", "f2", "f0", "v1", "v2", "v0"))
    r = linprog([-f1, -f2], A_ub=[[-v1, -v2], [-f1, -f2]], b_ub=[v0, f0],
                bounds=[(-p.M1max, p.M1max), (-p.M2max, p.M2max)], method="highs")
    assert r.status == 0, f"linprog failed at x={x}: {r.message}"
    return -r.fun + f0


def leg_of(info: dict) -> LegParams:
    """The §4 leg described by a claim's evidence."""
    return cs.leg(info["l2"], info["h"], info["mu"], info["M2max"])


@pytest.fixture(scope="module")
def results():
    """The whole ledger, run once (~30 s on one core)."""
    return {r.ref: r for r in cs.LEDGER.run()}


def test_every_claim_runs_and_is_serializable(results):
    assert len(results) == len(cs.LEDGER.claims), "claim references must be unique"
    errors = {ref: r.summary for ref, r in results.items() if r.verdict is Verdict.ERROR}
    assert not errors, f"claims that failed to run: {errors}"
    for ref, r in results.items():
        assert r.statement and r.summary, f"{ref} must quote the paper and summarize its numbers"
        assert r.verdict is Verdict.CONFIRMED or r.evidence, f"{ref}: a non-confirmation needs evidence"
    json.dumps(results_to_json(cs.LEDGER.paper, list(results.values())))  # strict JSON, no NaN


def test_every_russian_quote_has_its_english_statement():
    """The report shows each claim in English beside the paper's Russian words: every statement that
    quotes Cyrillic text has a translation, and the translation itself is in Latin script."""
    cyrillic = re.compile("[а-яА-ЯёЁ]{3,}")  # a word of 3+ letters (the portrait letters а–д are single)
    for ref, statement, _ in cs.LEDGER.claims:
        if cyrillic.search(statement):
            en = cs.LEDGER.english.get(ref, "")
            assert en and not cyrillic.search(en), f"{ref}: no English statement beside the quote"
    assert set(cs.LEDGER.english) <= {ref for ref, _, _ in cs.LEDGER.claims}, "translations of unknown claims"


def test_4_degrees_against_closed_form_bound(results):
    assert results["§3 4°"].verdict is Verdict.CONFIRMED
    # oracle: for kappa >= 1 the curve lies on (3.12) next to +-x*, so linprog at x*(1 - 1e-6)
    # equals the closed form M1⁰mu/|x + mu h| to its 1e-9 optimality tolerance
    for p in cs.random_legs(5, "ge1", seed=7):
        for g in (1, -1):
            sides = (1, -1) if p.mu * p.h < p.x_star else (1,)
            for s in sides:
                x = s * p.x_star * (1 - 1e-6)
                assert_allclose(lp_max_friction(p, x, g), friction_bound(p, x), rtol=1e-8,
                                err_msg=f"F*(x -> {s:+d}x*) of a kappa>=1 leg vs (3.12), gamma={g}")


def test_3_22_growth_exponent_is_minus_half(results):
    assert results["§3 3° (3.22)"].verdict is Verdict.CONTRADICTED
    # oracle: linprog at x = -x* + d for d = 1e-5 and 1e-7 x*; F* ~ d^s with s = -1/2, where the
    # printed (3.22) says s = -1; 0.01 covers the O(sqrt d) correction at d = 1e-5
    p = cs.leg(0.15, 0.28, 1.0, 10.0)  # mu h = 0.28 m >= x* = 0.108 m
    d = p.x_star * np.array([1e-5, 1e-7])
    for g in (1, -1):
        F = [lp_max_friction(p, -p.x_star + di, g) for di in d]
        s = np.log(F[1] / F[0]) / np.log(d[1] / d[0])
        assert_allclose(s, -0.5, atol=0.01, err_msg=f"growth exponent of F* at -x*, gamma={g}")
        c = cs.M1MAX * p.l2 / (cs.L1 + p.l2) + p.M2max
        printed = p.x_star / (2 * cs.L1 * p.l2 * d[1]) * c
        assert F[1] < 0.01 * printed, "the printed (3.22) overestimates F* by orders of magnitude"


def test_forward_gamma_counterexample_reproduced_by_linprog(results):
    r = results["§5 x > 0 ⇒ γ = +1"]
    assert r.verdict is Verdict.CONTRADICTED
    w = r.evidence["worst"]
    p = leg_of(w["leg"])
    Fp, Fm = lp_max_friction(p, w["x"], 1), lp_max_friction(p, w["x"], -1)
    # linprog's optimum agrees with the closed form to its tolerance (1e-9 relative)
    assert_allclose([Fp, Fm], [w["F_plus"], w["F_minus"]], rtol=1e-8,
                    err_msg="F*(x, +-1) at the counterexample")
    assert w["x"] > 0 and Fm > 1.1 * Fp, "gamma = -1 gives >10% more force at a forward foot"


def test_kappa_ge1_counterexample_reproduced_by_linprog(results):
    r = results["§5 κ ≥ 1 ⇒ l2"]
    w = r.evidence["worst"]
    p = leg_of(w["leg"])
    q = p.replace(l2=w["l2_longer"], a2=w["l2_longer"] / 2)
    assert p.kappa >= 1 and q.kappa >= 1
    Fs, Fl = lp_max_friction(p, w["x"], w["gamma"]), lp_max_friction(q, w["x"], w["gamma"])
    assert_allclose([Fs, Fl], [w["F_short"], w["F_long"]], rtol=1e-8, err_msg="F* of the two legs")
    if r.verdict is Verdict.CONTRADICTED:
        # the excess is real, not round-off: linprog sees it too, 1e4 x its own tolerance
        assert (Fl - Fs) / Fs > 1e-5, "the longer leg's F* exceeds the shorter one's"
    else:
        assert Fl <= Fs * (1 + 1e-9)


def test_fig2_l2_counterexample_reproduced_by_linprog(results):
    r = results["§4.1 Fig. 2 l2"]
    x, F = r.evidence["x"], r.evidence["F"]
    lp = [lp_max_friction(cs.leg(v, 0.24, 0.2, 8.6), x, 1) for v in cs.FIG2_L2]
    assert_allclose(lp, F, rtol=1e-8, err_msg="Fig. 2 family F*(x, l2) at the reported x")
    down = [(a, b) for a, b, fa, fb in zip(cs.FIG2_L2, cs.FIG2_L2[1:], lp, lp[1:], strict=False) if fb <= fa]
    assert (r.verdict is Verdict.CONTRADICTED) == bool(down), "verdict must follow the linprog values"


def test_x1_does_not_reach_x_star_linprog(results):
    assert results["§4.1 x1, x2 vs M2⁰"].verdict is Verdict.CONTRADICTED
    # oracle: l2 = 0.15, h = 0.2, mu = 1, M2⁰ = (1 - 1e-8) M1⁰l2/(l1+l2): at x = 0.212 m (between
    # the reported x1 = 0.2 m and x* = 0.2236 m) linprog's F* is >0.5% below (3.12)
    p = cs.leg(0.15, 0.2, 1.0, (1 - 1e-8) * cs.m2_crit(0.15))
    x = 0.212
    assert lp_max_friction(p, x, 1) < 0.995 * float(friction_bound(p, x)), "F* leaves (3.12) before x*"


def test_a_false_claim_is_contradicted_with_counterexample():
    # the negation of §3 4° (kappa >= 1 legs claimed to stay below the bound at x*): must fail
    ledger = Ledger("test")

    @ledger.claim("false 4°", "kappa >= 1 => F*(x*) < (3.12)")
    def false_claim():
        legs = cs.random_legs(4, "ge1", seed=3)
        r = [cs.end_ratio(p, 1, 1) for p in legs]
        bad = [cs.info(p) for p, v in zip(legs, r, strict=True) if not v < 1 - cs.LIMIT_RTOL]
        return verdict(not bad, f"F*(x*)/bound = {r}", counterexample=bad[:1])

    (res,) = ledger.run()
    assert res.verdict is Verdict.CONTRADICTED
    assert res.evidence["counterexample"][0]["kappa"] >= 1, "the counterexample names the leg"


def test_random_legs_obey_the_paper_domain():
    for kind, test in (("lt1", lambda k: k < 1), ("ge1", lambda k: k >= 1)):
        for p in cs.random_legs(50, kind, seed=11):
            # (4.2) reach, (4.3) l1, l2 < h, (4.5) max(l1, h - l1) <= l2
            assert p.l1 + p.l2 > p.h and p.l1 < p.h and p.l2 < p.h and max(p.l1, p.h - p.l1) <= p.l2
            assert test(p.kappa), f"kappa class {kind}"


def test_cli_writes_claims_json(tmp_path, monkeypatch):
    small = Ledger(cs.LEDGER.paper, cs.LEDGER.claims[:2])
    monkeypatch.setattr(cs, "LEDGER", small)
    from legval.experiments.commands import main

    assert main(["claims", "static", "--out", str(tmp_path), "--quiet"]) == 0
    payload = json.loads((tmp_path / "claims.json").read_text())
    assert [c["ref"] for c in payload["claims"]] == [ref for ref, _, _ in small.claims]
    assert payload["provenance"]["versions"]["mujoco"], "provenance names the MuJoCo version"


def test_unstable_optimum_example_slides_by_finite_differences(results):
    """The §1 ledger's unstable example, checked without theory.static_stability: move the foot by
    ±1e-6 m along the plane at the optimum's torques and recompute (1.20); the demand σF/(μN) must rise
    for a slip along −σ (the way friction lets the foot go). Central differences of a smooth function:
    the slope agrees with the ledger's to 1e-5 relative (truncation ~(1e-6/0.1)², round-off ~1e-10/1e-6)."""
    from legval.theory.static_force import contact_force, max_friction

    r = results["§1 equilibrium (1.15)–(1.19)"]
    assert r.verdict is Verdict.QUALIFIED
    ex = r.evidence["example"]
    p, x, g = leg_of(ex["leg"]), ex["x"], ex["gamma"]
    assert abs(x) < 0.9 * p.x_star, "the example lies away from the reach ends"
    opt = max_friction(p, x, g)
    ds = 1e-6

    def demand(s: float) -> float:
        F, N = contact_force(p, x + s, g, float(opt.M1), float(opt.M2))
        return float(F) / (p.mu * float(N))

    slope = (demand(ds) - demand(-ds)) / (2 * ds)
    assert slope == pytest.approx(ex["slope"], rel=1e-5)
    sigma = 1.0 if float(opt.F) >= 0 else -1.0
    assert sigma * demand(-sigma * ds) > sigma * demand(0.0), "a slip along −σ raises the demand"
    counts = r.evidence["counts"]
    assert counts["UNSTABLE"] > counts["STABLE"] > 0, counts
