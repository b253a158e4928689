"""``legval claims standing`` (Beletsky & Golubitskaya §2–§4): every claim runs, the verdicts agree with
independent analytic oracles (sympy), and the ledger can fail."""

import json
import math

import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose

from legval.experiments.biped import claims as cs
from legval.experiments.commands import main
from legval.experiments.common.ledger import Ledger, Verdict, verdict


@pytest.fixture(scope="module")
def ledger():
    """{function name: ClaimResult} of one full run of the ledger (~15 s of CPU)."""
    results = cs.LEDGER.run()
    return {fn.__name__: res for (_, _, fn), res in zip(cs.LEDGER.claims, results, strict=True)}


def test_every_claim_runs_without_error(ledger):
    errors = {k: r.summary for k, r in ledger.items() if r.verdict is Verdict.ERROR}
    assert not errors, f"claims that failed to run: {errors}"
    assert len(ledger) >= 25, "one claim per stated result of §2–§4"
    for name, r in ledger.items():
        assert r.summary and r.evidence, f"{name} must give a summary and its numbers"


def test_printed_2_8_is_reversed_by_the_sympy_identity(ledger):
    # oracle: from (2.1), r²(δ + sin θ*₂) = δ(r² − j) − h w with w = √(r² − j²); multiplying by the
    # positive δ(r² − j) + h w gives the identity below, so δ + sin θ*₂ > 0 ⇔ (j − δ²)² > h²(1 − δ²)
    j, d, h = sp.symbols("j delta h", positive=True)
    r2 = d**2 + h**2
    lhs = d**2 * (r2 - j) ** 2 - h**2 * (r2 - j**2)
    assert sp.expand(lhs - r2 * ((j - d**2) ** 2 - h**2 * (1 - d**2))) == 0
    res = ledger["printed_2_8"]
    assert res.verdict is Verdict.CONTRADICTED
    assert res.evidence["agree_reversed"] == res.evidence["n"] > 1000, \
        "the reversed inequality holds everywhere"


def test_h_min_of_3_7_by_sympy(ledger):
    j, d = sp.symbols("j delta", positive=True)
    hd = (j - d**2) / sp.sqrt(1 - d**2)
    crit = sp.solve(sp.Eq(sp.numer(sp.together(sp.diff(hd, d))), 0), d)
    assert sp.sqrt(2 - j) in crit, "dh/dδ = 0 at δ = √(2 − j)"
    assert sp.simplify(hd.subs(d, sp.sqrt(2 - j)) - 2 * sp.sqrt(j - 1)) == 0, "h_min = 2√(j − 1)"
    assert ledger["h_min_printed"].verdict is Verdict.CONTRADICTED, "printed 2√(1 − j) is imaginary for j > 1"
    # the corrected value passes the same check: minimize_scalar to xatol 1e-10 → value error ~1e-12
    fixed = cs.h_min_check(lambda jj: 2 * math.sqrt(jj - 1))
    assert fixed.verdict is Verdict.CONFIRMED, fixed.summary


def test_stationary_reaction_and_kappa_zero_by_sympy(ledger):
    th, w, j, d, h = sp.symbols("theta omega j delta h", real=True)
    c, s = sp.cos(th), sp.sin(th)
    phi = j + h * c + d * s
    acc = (j * (d + s) - sp.diff(phi, th) * w**2) / phi          # (1.2)
    rz = 1 - (w**2 * c + acc * s) / j                            # (1.6)
    at_rest = rz.subs(w, 0).subs({s: -d, c: -sp.sqrt(1 - d**2)})
    assert sp.simplify(at_rest - 1) == 0, "R_z = 1 at θ°₁ (sin = −δ)"
    f34 = j * (c**2 + h * c + j - 1) / (h + j * c)
    assert sp.simplify(f34.subs(th, 0) - j) == 0 and sp.diff(f34, th).subs(th, 0) == 0, "(3.5)"
    assert ledger["rz_one_at_rest"].verdict is Verdict.CONFIRMED
    assert ledger["kappa_at_zero"].verdict is Verdict.CONFIRMED


@pytest.mark.parametrize("name", ["printed_2_5", "accel_printed", "printed_kappa_roots", "printed_4_1"])
def test_printed_misprints_are_contradicted_and_corrections_hold(ledger, name):
    res = ledger[name]
    assert res.verdict is Verdict.CONTRADICTED, res.summary
    assert "corrected" in res.evidence, "a contradicted formula states its correction"
    if name == "printed_2_5":
        # the corrected (2.5) is an identity of (2.1): round-off only
        assert res.evidence["max_error_corrected"] < 1e-12
    if name == "accel_printed":
        # θ'' from the first integral by Richardson differences: resolution ~1e-6 relative
        assert res.evidence["corrected_max_rel_error"] < 1e-4


def test_4_1_counterexample_is_simply_connected():
    # ρ = K = 1 m (j = 2), d = 0, H = 1.2 m: r = 1.2 < j, yet d² + H² = 1.44 > K² = 1 violates (4.1)
    comps, holes = cs.rz_region_topology(2.0, 0.0, 1.2)
    assert (comps, holes) == (1, 0), "R_z > 0 is one piece without holes"
    comps, holes = cs.rz_region_topology(1.2, 0.68, 1.0)        # strip 2° (Fig. 6): many pieces
    assert comps > 1


def test_finite_speed_claim_matches_closed_form(ledger):
    # (2.9) is derived in theory/standing.py and in the ledger from the first integral; check the
    # ledger's limit at one point against the closed form to the stated resolution 1e-5
    j, d, h = 1.5, 0.9, 1.4
    r2 = d * d + h * h
    w = math.sqrt(r2 - j * j)
    assert_allclose(cs.speed_sq_at_theta2(j, d, h), j * (d * (r2 - j) - h * w) / (r2 * w), rtol=1e-5,
                    err_msg="theta'(c2*, theta2*)^2")
    assert ledger["speed_at_critical"].verdict is Verdict.CONFIRMED


def test_a_false_criterion_is_contradicted():
    res = cs.stability_criterion_check(lambda j, d: 1.1 * cs.h_curve(j, d))
    assert res.verdict is Verdict.CONTRADICTED and res.evidence["failures"] > 0, res.summary
    assert "counterexample" in res.summary
    j, d, h = res.evidence["counterexamples"][0]
    # the counterexample really lies between the true and the false bound
    assert cs.h_curve(j, d) <= h < 1.1 * cs.h_curve(j, d)


def test_cli_writes_the_ledger_json(tmp_path, monkeypatch):
    small = Ledger("test")
    small.claim("t1", "true")(lambda: verdict(True, "ok", x=1))
    small.claim("t2", "false")(lambda: verdict(False, "no", x=np.float64(2.0)))
    monkeypatch.setattr(cs, "LEDGER", small)
    assert main(["claims", "standing", "--quiet", "--out", str(tmp_path)]) == 0
    payload = json.loads((tmp_path / "claims.json").read_text())
    assert [c["verdict"] for c in payload["claims"]] == ["confirmed", "contradicted"]
    assert payload["provenance"]["git_revision"]
