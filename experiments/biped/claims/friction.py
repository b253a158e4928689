"""Beyond §3–§4 of Beletsky & Golubitskaya: the friction the foot needs before it lifts off.

Along the lift-off motions of type б (§4, Fig. 3б) the friction demand |R_y|/R_z grows without
bound as R_z → 0, so for any finite μ the foot slips first
(:func:`legval.theory.standing_atlas.friction_demand`,
:func:`legval.theory.standing_atlas.slip_or_liftoff`).
"""

from __future__ import annotations

import math

from legval.experiments.biped.claims.oracles import PAPER, SEED, restrict, samples
from legval.experiments.common.ledger import ClaimResult, Ledger, verdict
from legval.theory import standing
from legval.theory.standing_atlas import ContactLoss, friction_demand, slip_or_liftoff

CLAIMS = Ledger(f"{PAPER}, beyond §3–§4")


@CLAIMS.claim("beyond §3–§4", "the friction the foot needs, |R_y|/R_z, grows without bound as R_z → 0, so "
              "for any finite μ the foot slips before it lifts off")
def friction_before_liftoff() -> ClaimResult:
    rows = restrict(samples(n=400, delta=(1.05, 2.5)), lambda j, d, h: math.hypot(d, h) < j - 0.05)[:25]
    lead, ry_lift, growth, bad = {1.0: [], 10.0: [], 100.0: []}, [], [], []
    for j, d, h in rows:                       # type б: every motion lifts off (spins), Fig. 3б
        res = standing.liftoff(j, d, h, -0.5, 0.0, tau_max=100.0)
        if res.reason is not standing.LiftoffReason.RZ_ZERO:
            continue
        ry_lift.append(abs(float(standing.horizontal_reaction(res.theta, res.omega, j, d, h))))
        for mu in lead:
            s = slip_or_liftoff(j, d, h, -0.5, 0.0, mu, tau_max=res.tau + 1.0)
            if s.loss is not ContactLoss.SLIP or s.tau > res.tau:
                bad.append((float(j), float(d), float(h), mu, s.loss.value))
            else:
                lead[mu].append(res.tau - s.tau)
        # demand just before lift-off: R_z ~ (τ_l − τ), so demand·(τ_l − τ) tends to a finite limit
        sol = slip_or_liftoff(j, d, h, -0.5, 0.0, 1e6, tau_max=res.tau + 1.0)
        growth.append(float(friction_demand(sol.theta, sol.omega, j, d, h)))
    return verdict(not bad and min(ry_lift) > 1e-3,
                   f"{len(ry_lift)} type-б lift-offs (θ0 = −0.5, θ'0 = 0): |R_y| at lift-off ≥ "
                   f"{min(ry_lift):.3g} Mg, so |R_y|/R_z → ∞; demand at the μ = 1e6 slip point ≥ "
                   f"{min(growth):.3g}; slip leads lift-off by "
                   + ", ".join(f"≥ {min(v):.3g} τ (μ = {mu:g})" for mu, v in lead.items() if v),
                   n=len(ry_lift), min_abs_Ry_at_liftoff=min(ry_lift),
                   min_lead_tau={f"{mu:g}": min(v) if v else None for mu, v in lead.items()},
                   counterexamples=bad[:5], seed=SEED)
